//! The generated functions against glam and nalgebra, on the same inputs in the same run.
//!
//! Four kinds of group, each over 1024 elements per pass (criterion reports the time per 1024;
//! ratios between rows of a group are what matters), small enough to stay in L2:
//!
//! - `<op>` (`mul`, `rotate`, ...): one call per element, each input read through an opaque
//!   reference, so that no one hoists or vectorizes across elements.
//! - `loop/<op>`: the same operations in a plain loop over slices, as a user writes it, with
//!   nothing opaque but the output after the loop: the compiler may vectorize and interleave.
//! - `batch/<function>`: the modules' batch functions (`mul_slice`, `rotate_many`, ...) against
//!   the peers' plain loops for the same operation, and for `rotate_many` also against the
//!   matrix built once and applied to every point.
//!
//! - `jacobians/<function>`: the functions with Jacobians, one call per element, against the
//!   value and the textbook closed form of the Jacobians written with glam's or nalgebra's
//!   matrices, what a user of them pays today.
//!
//! `throughput_1m` runs plain loops over slices of 1,000,000 quaternions. `python3
//! generated/benches/ratios.py` turns the results in `target/criterion` into the ratio tables of
//! BENCHMARKS.md.
//!
//! With `QUATSPEC_INTERLEAVED` set (to `all`, or to a comma-separated list of groups), the same
//! contenders run without criterion, interleaved: in each of at least 12 rounds, spread over 3 s
//! or more per group, every contender of the group is timed in turn (five timings of about
//! 2 ms), and each keeps its fastest time per element.
//! On a shared host whose speed drifts, criterion measures one contender after the other and a
//! drift between them moves their ratio; interleaving spreads every contender over the whole
//! measurement, and the minimum keeps what other work did not slow. The results go to
//! `target/interleaved` in criterion's layout (a `/` in a group's name becomes `_` there, as
//! criterion writes it): `python3 generated/benches/ratios.py target/interleaved`. Groups left
//! out of the list keep the results of earlier runs there, as they do under criterion.
//!
//! With `QUATSPEC_PROCESSES=n` as well, the interleaved measurement runs in n processes one
//! after the other, and `target/interleaved` keeps each contender's fastest time over them: a
//! contender's time is steady within a process but moves between processes with where the
//! loader places the code.
//!
//! `ops_shifted.rs` is this file again in a second binary whose code lands at other addresses;
//! it writes to `target/interleaved-shifted` (and `target/criterion-shifted`), and `ratios.py`
//! given both roots prints how far each contender's time moved between the two binaries.

// `ours!` writes a one-operand tuple as `(a)`.
#![allow(unused_parens)]

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, Throughput};
use glam::{DMat3, DQuat, DVec3, Mat3, Quat, Vec3};
use nalgebra::{Quaternion, Rotation3, Unit, UnitQuaternion, Vector3};
use quatspec::{sv, vs};

const N: usize = 1024;

// The tests' deterministic random numbers (splitmix64).
#[path = "../tests/common/mod.rs"]
mod common;
use common::Rng;

/// Inputs in scalar-vector order and f64; every other form is converted from these.
struct Inputs {
    a: Vec<[f64; 4]>,
    b: Vec<[f64; 4]>,
    p: Vec<[f64; 3]>,
    w: Vec<[f64; 3]>,
    m: Vec<[[f64; 3]; 3]>,
    t: Vec<f64>,
}

fn inputs(n: usize, seed: u64) -> Inputs {
    let mut r = Rng(seed);
    let unit = |r: &mut Rng| {
        sv::f64::normalize([r.symmetric(), r.symmetric(), r.symmetric(), r.symmetric()])
    };
    let a: Vec<[f64; 4]> = (0..n).map(|_| unit(&mut r)).collect();
    let b: Vec<[f64; 4]> = (0..n).map(|_| unit(&mut r)).collect();
    let p = (0..n)
        .map(|_| [r.symmetric(), r.symmetric(), r.symmetric()])
        .collect();
    let w = (0..n)
        .map(|_| [r.symmetric(), r.symmetric(), r.symmetric()])
        .collect();
    let m = b.iter().map(|q| sv::f64::to_rotation_matrix(*q)).collect();
    let t = (0..n).map(|_| 0.5 + 0.5 * r.symmetric()).collect();
    Inputs { a, b, p, w, m, t }
}

fn to_vs<T: Copy>(q: [T; 4]) -> [T; 4] {
    [q[1], q[2], q[3], q[0]]
}

fn f32q(q: [f64; 4]) -> [f32; 4] {
    q.map(|x| x as f32)
}

fn f32v(v: [f64; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}

fn f32m(m: [[f64; 3]; 3]) -> [[f32; 3]; 3] {
    m.map(f32v)
}

/// The same inputs in every form the contenders take.
struct Forms {
    sv64: (Vec<[f64; 4]>, Vec<[f64; 4]>),
    vs64: (Vec<[f64; 4]>, Vec<[f64; 4]>),
    sv32: (Vec<[f32; 4]>, Vec<[f32; 4]>),
    vs32: (Vec<[f32; 4]>, Vec<[f32; 4]>),
    p64: Vec<[f64; 3]>,
    p32: Vec<[f32; 3]>,
    w64: Vec<[f64; 3]>,
    w32: Vec<[f32; 3]>,
    m64: Vec<[[f64; 3]; 3]>,
    m32: Vec<[[f32; 3]; 3]>,
    t64: Vec<f64>,
    t32: Vec<f32>,
    glam32: Peer<Quat, Vec3, Mat3>,
    glam64: Peer<DQuat, DVec3, DMat3>,
    na: Peer<UnitQuaternion<f64>, Vector3<f64>, Rotation3<f64>>,
    na32: Peer<UnitQuaternion<f32>, Vector3<f32>, Rotation3<f32>>,
}

/// A peer library's forms of the inputs: a, b, p, ω and the matrices.
type Peer<Q, V, M> = (Vec<Q>, Vec<Q>, Vec<V>, Vec<V>, Vec<M>);

fn forms(x: &Inputs) -> Forms {
    let gq = |q: &[f64; 4]| Quat::from_xyzw(q[1] as f32, q[2] as f32, q[3] as f32, q[0] as f32);
    let gdq = |q: &[f64; 4]| DQuat::from_xyzw(q[1], q[2], q[3], q[0]);
    let gv = |v: &[f64; 3]| Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32);
    let gdv = |v: &[f64; 3]| DVec3::new(v[0], v[1], v[2]);
    // glam matrices are column-major: column j holds m[.][j].
    let gm = |m: &[[f64; 3]; 3]| {
        Mat3::from_cols_array_2d(&[0, 1, 2].map(|j| [0, 1, 2].map(|i| m[i][j] as f32)))
    };
    let gdm = |m: &[[f64; 3]; 3]| {
        DMat3::from_cols_array_2d(&[0, 1, 2].map(|j| [0, 1, 2].map(|i| m[i][j])))
    };
    let nq = |q: &[f64; 4]| UnitQuaternion::new_unchecked(Quaternion::new(q[0], q[1], q[2], q[3]));
    let nv = |v: &[f64; 3]| Vector3::new(v[0], v[1], v[2]);
    let nm = |m: &[[f64; 3]; 3]| {
        Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_fn(|i, j| m[i][j]))
    };
    let nq32 = |q: &[f64; 4]| nq(q).cast::<f32>();
    let nv32 = |v: &[f64; 3]| nv(v).cast::<f32>();
    let nm32 = |m: &[[f64; 3]; 3]| {
        Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_fn(|i, j| m[i][j] as f32))
    };
    Forms {
        sv64: (x.a.clone(), x.b.clone()),
        vs64: (
            x.a.iter().map(|q| to_vs(*q)).collect(),
            x.b.iter().map(|q| to_vs(*q)).collect(),
        ),
        sv32: (
            x.a.iter().map(|q| f32q(*q)).collect(),
            x.b.iter().map(|q| f32q(*q)).collect(),
        ),
        vs32: (
            x.a.iter().map(|q| to_vs(f32q(*q))).collect(),
            x.b.iter().map(|q| to_vs(f32q(*q))).collect(),
        ),
        p64: x.p.clone(),
        p32: x.p.iter().map(|v| f32v(*v)).collect(),
        w64: x.w.clone(),
        w32: x.w.iter().map(|v| f32v(*v)).collect(),
        m64: x.m.clone(),
        m32: x.m.iter().map(|m| f32m(*m)).collect(),
        t64: x.t.clone(),
        t32: x.t.iter().map(|t| *t as f32).collect(),
        glam32: (
            x.a.iter().map(gq).collect(),
            x.b.iter().map(gq).collect(),
            x.p.iter().map(gv).collect(),
            x.w.iter().map(gv).collect(),
            x.m.iter().map(gm).collect(),
        ),
        glam64: (
            x.a.iter().map(gdq).collect(),
            x.b.iter().map(gdq).collect(),
            x.p.iter().map(gdv).collect(),
            x.w.iter().map(gdv).collect(),
            x.m.iter().map(gdm).collect(),
        ),
        na: (
            x.a.iter().map(nq).collect(),
            x.b.iter().map(nq).collect(),
            x.p.iter().map(nv).collect(),
            x.w.iter().map(nv).collect(),
            x.m.iter().map(nm).collect(),
        ),
        na32: (
            x.a.iter().map(nq32).collect(),
            x.b.iter().map(nq32).collect(),
            x.p.iter().map(nv32).collect(),
            x.w.iter().map(nv32).collect(),
            x.m.iter().map(nm32).collect(),
        ),
    }
}

/// One group's contenders, each a pass over its inputs, and how criterion measures them.
struct Group<'a> {
    name: &'static str,
    elements: u64,
    warm_up: Duration,
    measurement: Duration,
    samples: usize,
    contenders: Vec<(String, Box<dyn FnMut() + 'a>)>,
}

impl<'a> Group<'a> {
    fn add(&mut self, name: &str, pass: impl FnMut() + 'a) {
        self.contenders.push((name.to_string(), Box::new(pass)));
    }

    /// Measures the contenders: with criterion, or interleaved (see the file's head).
    fn finish(self, c: &mut Criterion) {
        if let Ok(mut names) = GROUPS.lock() {
            names.push(self.name);
        }
        match std::env::var("QUATSPEC_INTERLEAVED") {
            Ok(groups) => {
                if groups == "all" || groups.split(',').any(|g| g == self.name) {
                    interleaved(self);
                }
            }
            Err(_) => {
                let mut g = c.benchmark_group(self.name);
                g.throughput(Throughput::Elements(self.elements));
                g.warm_up_time(self.warm_up);
                g.measurement_time(self.measurement);
                g.sample_size(self.samples);
                for (name, mut pass) in self.contenders {
                    g.bench_function(name, |b| b.iter(&mut pass));
                }
                g.finish();
            }
        }
    }
}

/// Rounds of the interleaved measurement (at least; more until the group has taken
/// SPREAD, so that a burst of other work on the host does not cover all of them), timings per
/// contender and round, and the length of one timing.
const ROUNDS: usize = 12;
const SPREAD: Duration = Duration::from_secs(3);
const TIMINGS: usize = 5;
const TIMING: Duration = Duration::from_millis(2);

/// The interleaved measurement of a group: the fastest time of each contender's pass, written
/// as `<target>/interleaved/<group>/<contender>/new/estimates.json` (`{"min": {"point_estimate":
/// ns}}`, ns per pass as criterion's estimates are) and printed.
fn interleaved(mut g: Group<'_>) {
    // Passes per timing, so that one timing takes about TIMING.
    let passes: Vec<u32> = g
        .contenders
        .iter_mut()
        .map(|(_, pass)| {
            pass();
            let start = Instant::now();
            let mut n = 0u32;
            while start.elapsed() < TIMING / 4 {
                pass();
                n += 1;
            }
            (n * 4).max(1)
        })
        .collect();
    let mut best = vec![f64::INFINITY; g.contenders.len()];
    let start = Instant::now();
    let mut rounds = 0;
    while rounds < ROUNDS || start.elapsed() < SPREAD {
        rounds += 1;
        for (k, (_, pass)) in g.contenders.iter_mut().enumerate() {
            for _ in 0..TIMINGS {
                let start = Instant::now();
                for _ in 0..passes[k] {
                    pass();
                }
                let ns = start.elapsed().as_secs_f64() * 1e9 / passes[k] as f64;
                best[k] = best[k].min(ns);
            }
        }
    }
    let root = interleaved_root();
    for ((name, _), ns) in g.contenders.iter().zip(&best) {
        let dir = root
            .join(g.name.replace('/', "_"))
            .join(name.replace('/', "_"))
            .join("new");
        if let Err(e) = std::fs::create_dir_all(&dir)
            .and_then(|()| std::fs::write(dir.join("estimates.json"), estimate_json(*ns)))
        {
            eprintln!("{}: {e}", dir.display());
        }
        let per = ns / g.elements as f64;
        println!(
            "{}/{name}: {per:.3} ns per element (fastest of {rounds} rounds)",
            g.name
        );
    }
}

/// Adds to `g` the pass of `f` over every input of `inputs`, writing into a buffer so no result
/// is optimized away. Every contender gets its inputs the same way: one slice of tuples holding
/// just the operands of the operation, read through an opaque reference (no bounds checks, no
/// hoisting or vectorizing across elements), and one store of the result.
fn run<'a, I: Copy, O: Copy + Default + 'a>(
    g: &mut Group<'a>,
    name: &str,
    inputs: impl AsRef<[I]> + 'a,
    f: impl Fn(I) -> O + 'a,
) {
    let mut out = vec![O::default(); inputs.as_ref().len()];
    g.add(name, move || {
        for (o, x) in out.iter_mut().zip(inputs.as_ref()) {
            *o = f(*black_box(x));
        }
        black_box(&mut out);
    });
}

/// Adds to `g` a plain loop of `f` over the slice `a`, as a user writes it: no opaque reads,
/// one store per element, and the output made opaque once after the loop.
fn loop1<'a, A: Copy, O: Copy + Default + 'a>(
    g: &mut Group<'a>,
    name: &str,
    a: &'a [A],
    f: impl Fn(A) -> O + 'a,
) {
    let mut out = vec![O::default(); a.len()];
    g.add(name, move || {
        for (o, a) in out.iter_mut().zip(a) {
            *o = f(*a);
        }
        black_box(&mut out);
    });
}

/// [`loop1`] over two slices.
fn loop2<'a, A: Copy, B: Copy, O: Copy + Default + 'a>(
    g: &mut Group<'a>,
    name: &str,
    a: &'a [A],
    b: &'a [B],
    f: impl Fn(A, B) -> O + 'a,
) {
    let mut out = vec![O::default(); a.len()];
    g.add(name, move || {
        for ((o, a), b) in out.iter_mut().zip(a).zip(b) {
            *o = f(*a, *b);
        }
        black_box(&mut out);
    });
}

/// [`loop1`] over three slices.
fn loop3<'a, A: Copy, B: Copy, C: Copy, O: Copy + Default + 'a>(
    g: &mut Group<'a>,
    name: &str,
    a: &'a [A],
    b: &'a [B],
    c: &'a [C],
    f: impl Fn(A, B, C) -> O + 'a,
) {
    let mut out = vec![O::default(); a.len()];
    g.add(name, move || {
        for (((o, a), b), c) in out.iter_mut().zip(a).zip(b).zip(c) {
            *o = f(*a, *b, *c);
        }
        black_box(&mut out);
    });
}

/// Adds to `g` the pass `f(out)`, a call of a batch function (or a loop) that fills the N
/// elements of `out`, made opaque after the pass.
fn batch<'a, O: Copy + Default + 'a>(g: &mut Group<'a>, name: &str, f: impl Fn(&mut [O]) + 'a) {
    let mut out = vec![O::default(); N];
    g.add(name, move || {
        f(&mut out);
        black_box(&mut out);
    });
}

/// A plain loop ([`loop1`], [`loop2`] or [`loop3`]) of `$body` over the operand slices named.
macro_rules! plain {
    ($g:expr, $name:expr, [$a:ident], $body:expr) => {
        loop1($g, $name, $a, move |$a| $body)
    };
    ($g:expr, $name:expr, [$a:ident, $b:ident], $body:expr) => {
        loop2($g, $name, $a, $b, move |$a, $b| $body)
    };
    ($g:expr, $name:expr, [$a:ident, $b:ident, $c:ident], $body:expr) => {
        loop3($g, $name, $a, $b, $c, move |$a, $b, $c| $body)
    };
}

/// The operands `f(i)` of each input index, as one slice.
fn take<I>(f: impl Fn(usize) -> I) -> Vec<I> {
    (0..N).map(f).collect()
}

/// A group of the per-operation benchmarks: 1024 elements per pass, 30 samples in 1.5 s after
/// 0.5 s of warm-up per contender under criterion.
fn group<'a>(name: &'static str) -> Group<'a> {
    Group {
        name,
        elements: N as u64,
        warm_up: Duration::from_millis(500),
        measurement: Duration::from_millis(1500),
        samples: 30,
        contenders: Vec::new(),
    }
}

/// The four generated modules on one operation: `[a, p]` names the operands it takes (of a, b,
/// p, w, mm, t), so that only those are stored in its input slice.
///
/// `ours!(loop ...)` is the same operation in a plain loop over the operands' slices ([`plain`]);
/// `ours!(batch g, x, |m, a, b, p, w, mm, t, out| body)` is a pass of `body` ([`batch`]), with
/// a, b, ... the whole slices and `out` the output slice.
macro_rules! ours {
    // The arms that begin with a word come first: `loop` would begin an expression.
    (loop $g:expr, $x:expr, [$($u:ident),*], |$m:ident, $a:ident, $b:ident, $p:ident, $w:ident, $mm:ident, $t:ident| $body:expr) => {
        ours!(@all loop, $g, $x, [$($u),*], |$m, $a, $b, $p, $w, $mm, $t| $body)
    };
    (batch $g:expr, $x:expr, |$m:ident, $a:ident, $b:ident, $p:ident, $w:ident, $mm:ident, $t:ident, $out:ident| $body:expr) => {
        ours!(@all batch, $g, $x, [$out], |$m, $a, $b, $p, $w, $mm, $t| $body)
    };
    ($g:expr, $x:expr, [$($u:ident),*], |$m:ident, $a:ident, $b:ident, $p:ident, $w:ident, $mm:ident, $t:ident| $body:expr) => {
        ours!(@all run, $g, $x, [$($u),*], |$m, $a, $b, $p, $w, $mm, $t| $body)
    };
    (@all $mode:ident, $g:expr, $x:expr, [$($u:ident),*], |$m:ident, $a:ident, $b:ident, $p:ident, $w:ident, $mm:ident, $t:ident| $body:expr) => {{
        ours!(@one $mode, $g, $x, sv64, p64, w64, m64, t64, "sv_f64", sv::f64, [$($u),*], |$m, $a, $b, $p, $w, $mm, $t| $body);
        ours!(@one $mode, $g, $x, vs64, p64, w64, m64, t64, "vs_f64", vs::f64, [$($u),*], |$m, $a, $b, $p, $w, $mm, $t| $body);
        ours!(@one $mode, $g, $x, sv32, p32, w32, m32, t32, "sv_f32", sv::f32, [$($u),*], |$m, $a, $b, $p, $w, $mm, $t| $body);
        ours!(@one $mode, $g, $x, vs32, p32, w32, m32, t32, "vs_f32", vs::f32, [$($u),*], |$m, $a, $b, $p, $w, $mm, $t| $body);
    }};
    (@one run, $g:expr, $x:expr, $q:ident, $pf:ident, $wf:ident, $mf:ident, $tf:ident, $name:expr, $module:path,
     [$($u:ident),*], |$m:ident, $a:ident, $b:ident, $p:ident, $w:ident, $mm:ident, $t:ident| $body:expr) => {{
        use $module as $m;
        let (qa, qb) = &$x.$q;
        let inputs = take(|i| {
            let ($a, $b, $p, $w, $mm, $t) =
                (qa[i], qb[i], $x.$pf[i], $x.$wf[i], $x.$mf[i], $x.$tf[i]);
            let _ = (&$a, &$b, &$p, &$w, &$mm, &$t);
            ($($u),*)
        });
        run(&mut $g, $name, inputs, |($($u),*)| $body);
    }};
    // The operands as whole slices, borrowed from the forms.
    (@one $mode:ident, $g:expr, $x:expr, $q:ident, $pf:ident, $wf:ident, $mf:ident, $tf:ident, $name:expr, $module:path,
     [$($u:ident),*], |$m:ident, $a:ident, $b:ident, $p:ident, $w:ident, $mm:ident, $t:ident| $body:expr) => {{
        use $module as $m;
        let (qa, qb) = &$x.$q;
        let ($a, $b, $p, $w, $mm, $t) = (
            &qa[..], &qb[..], &$x.$pf[..], &$x.$wf[..], &$x.$mf[..], &$x.$tf[..],
        );
        let _ = ($a, $b, $p, $w, $mm, $t);
        ours!(@pass $mode, &mut $g, $name, [$($u),*], $body);
    }};
    (@pass loop, $g:expr, $name:expr, [$($u:ident),*], $body:expr) => {
        plain!($g, $name, [$($u),*], $body)
    };
    (@pass batch, $g:expr, $name:expr, [$out:ident], $body:expr) => {
        batch($g, $name, move |$out| $body)
    };
}

fn bench_ops(c: &mut Criterion) {
    let x = forms(&inputs(N, 7));
    let (ga, gb, gp, gw, gm) = &x.glam32;
    let (da, db, dp, dw, dm) = &x.glam64;
    let (na, nb, np, nw, nm) = &x.na;
    // The peers' operands, built the same way as ours (`take`).
    let ab32 = take(|i| (ga[i], gb[i]));
    let ab64 = take(|i| (da[i], db[i]));
    let abn = take(|i| (na[i], nb[i]));
    let ap32 = take(|i| (ga[i], gp[i]));
    let ap64 = take(|i| (da[i], dp[i]));
    let apn = take(|i| (na[i], np[i]));
    let abt32 = take(|i| (ga[i], gb[i], x.t32[i]));
    let abt64 = take(|i| (da[i], db[i], x.t64[i]));
    let abtn = take(|i| (na[i], nb[i], x.t64[i]));
    let awt32 = take(|i| (ga[i], gw[i], x.t32[i]));
    let awt64 = take(|i| (da[i], dw[i], x.t64[i]));
    let awtn = take(|i| (na[i], nw[i], x.t64[i]));

    let mut g = group("mul");
    ours!(g, x, [a, b], |m, a, b, p, w, mm, t| m::mul(a, b));
    run(&mut g, "glam_f32", &ab32, |(a, b)| a * b);
    run(&mut g, "glam_f64", &ab64, |(a, b)| a * b);
    run(&mut g, "nalgebra_f64", &abn, |(a, b)| a * b);
    g.finish(c);

    let mut g = group("rotate");
    ours!(g, x, [a, p], |m, a, b, p, w, mm, t| m::rotate(a, p));
    run(&mut g, "glam_f32", &ap32, |(a, p)| a * p);
    run(&mut g, "glam_f64", &ap64, |(a, p)| a * p);
    run(&mut g, "nalgebra_f64", &apn, |(a, p)| a * p);
    g.finish(c);

    let mut g = group("rotate_inverse");
    ours!(g, x, [a, p], |m, a, b, p, w, mm, t| m::rotate_inverse(a, p));
    run(&mut g, "glam_f32", &ap32, |(a, p)| a.conjugate() * p);
    run(&mut g, "glam_f64", &ap64, |(a, p)| a.conjugate() * p);
    run(&mut g, "nalgebra_f64", &apn, |(a, p)| {
        a.inverse_transform_vector(&p)
    });
    g.finish(c);

    let mut g = group("to_rotation_matrix");
    ours!(g, x, [a], |m, a, b, p, w, mm, t| m::to_rotation_matrix(a));
    run(&mut g, "glam_f32", ga, Mat3::from_quat);
    run(&mut g, "glam_f64", da, DMat3::from_quat);
    run(&mut g, "nalgebra_f64", na, |a| a.to_rotation_matrix());
    g.finish(c);

    let mut g = group("from_rotation_matrix");
    ours!(g, x, [mm], |m, a, b, p, w, mm, t| m::from_rotation_matrix(
        mm
    ));
    run(&mut g, "glam_f32", gm, |m| Quat::from_mat3(&m));
    run(&mut g, "glam_f64", dm, |m| DQuat::from_mat3(&m));
    run(&mut g, "nalgebra_f64", nm, |m| {
        UnitQuaternion::from_rotation_matrix(&m)
    });
    g.finish(c);

    let mut g = group("normalize");
    ours!(g, x, [a], |m, a, b, p, w, mm, t| m::normalize(a));
    run(&mut g, "glam_f32", ga, |a| a.normalize());
    run(&mut g, "glam_f64", da, |a| a.normalize());
    run(&mut g, "nalgebra_f64", na, |a| {
        UnitQuaternion::new_normalize(*a.quaternion())
    });
    g.finish(c);

    let mut g = group("slerp_shortest");
    ours!(g, x, [a, b, t], |m, a, b, p, w, mm, t| m::slerp_shortest(
        a, b, t
    ));
    run(&mut g, "glam_f32", &abt32, |(a, b, t)| a.slerp(b, t));
    run(&mut g, "glam_f64", &abt64, |(a, b, t)| a.slerp(b, t));
    run(&mut g, "nalgebra_f64", &abtn, |(a, b, t)| a.slerp(&b, t));
    g.finish(c);

    let mut g = group("from_rotation_vector");
    ours!(g, x, [p], |m, a, b, p, w, mm, t| m::from_rotation_vector(p));
    run(&mut g, "glam_f32", gp, Quat::from_scaled_axis);
    run(&mut g, "glam_f64", dp, DQuat::from_scaled_axis);
    run(&mut g, "nalgebra_f64", np, UnitQuaternion::from_scaled_axis);
    g.finish(c);

    // A step of the ODE q̇ = ½ (0, ω) q: glam and nalgebra build the increment from ω h.
    let mut g = group("step");
    ours!(g, x, [a, w, t], |m, a, b, p, w, mm, t| m::step(a, w, t));
    run(&mut g, "glam_f32", &awt32, |(a, w, t)| {
        Quat::from_scaled_axis(w * t) * a
    });
    run(&mut g, "glam_f64", &awt64, |(a, w, t)| {
        DQuat::from_scaled_axis(w * t) * a
    });
    run(&mut g, "nalgebra_f64", &awtn, |(a, w, t)| {
        UnitQuaternion::from_scaled_axis(w * t) * a
    });
    g.finish(c);

    let mut g = group("integrate");
    ours!(g, x, [a, w, t], |m, a, b, p, w, mm, t| m::integrate(
        a, w, t
    ));
    run(&mut g, "glam_f32", &awt32, |(a, w, t)| {
        Quat::from_scaled_axis(w * t) * a
    });
    run(&mut g, "glam_f64", &awt64, |(a, w, t)| {
        DQuat::from_scaled_axis(w * t) * a
    });
    run(&mut g, "nalgebra_f64", &awtn, |(a, w, t)| {
        UnitQuaternion::from_scaled_axis(w * t) * a
    });
    g.finish(c);

    // glam has no quaternion exp or log.
    let mut g = group("exp");
    ours!(g, x, [a], |m, a, b, p, w, mm, t| m::exp(a));
    run(&mut g, "nalgebra_f64", na, |a| a.quaternion().exp());
    g.finish(c);

    let mut g = group("log");
    ours!(g, x, [a], |m, a, b, p, w, mm, t| m::log(a));
    run(&mut g, "nalgebra_f64", na, |a| a.quaternion().ln());
    g.finish(c);

    // The operations after exp and log have nalgebra's f32 too, for their f32 column.
    let (n32a, n32b, ..) = &x.na32;
    let atn32 = take(|i| (n32a[i], x.t32[i]));
    let atn = take(|i| (na[i], x.t64[i]));
    let abtn32 = take(|i| (n32a[i], n32b[i], x.t32[i]));

    // glam's angle is in [0, 2π), ours and nalgebra's in [0, π]; the work is the same.
    let mut g = group("to_rotation_vector");
    ours!(g, x, [a], |m, a, b, p, w, mm, t| m::to_rotation_vector(a));
    run(&mut g, "glam_f32", ga, |a| a.to_scaled_axis());
    run(&mut g, "glam_f64", da, |a| a.to_scaled_axis());
    run(&mut g, "nalgebra_f32", n32a, |a| a.scaled_axis());
    run(&mut g, "nalgebra_f64", na, |a| a.scaled_axis());
    g.finish(c);

    // glam has no power of a quaternion.
    let mut g = group("pow");
    ours!(g, x, [a, t], |m, a, b, p, w, mm, t| m::pow(a, t));
    run(&mut g, "nalgebra_f32", &atn32, |(a, t)| a.powf(t));
    run(&mut g, "nalgebra_f64", &atn, |(a, t)| a.powf(t));
    g.finish(c);

    // The table's slerp, which follows the arc from q1 to q2 even the long way round.
    let mut g = group("slerp");
    ours!(g, x, [a, b, t], |m, a, b, p, w, mm, t| m::slerp(a, b, t));
    run(&mut g, "glam_f32", &abt32, |(a, b, t)| a.slerp_long(b, t));
    run(&mut g, "glam_f64", &abt64, |(a, b, t)| a.slerp_long(b, t));
    run(&mut g, "nalgebra_f32", &abtn32, |(a, b, t)| {
        slerp_long(a, b, t)
    });
    run(&mut g, "nalgebra_f64", &abtn, |(a, b, t)| {
        slerp_long(a, b, t)
    });
    g.finish(c);
}

/// nalgebra's slerp the long way: `UnitQuaternion` has none (its `slerp` and `try_slerp` take
/// the short way), but they call `Unit<Vector4>::slerp` of the coordinates after the choice of
/// sign, which follows the arc from q1 to q2 as ours does.
fn slerp_long<T: nalgebra::RealField + Copy>(
    a: UnitQuaternion<T>,
    b: UnitQuaternion<T>,
    t: T,
) -> UnitQuaternion<T> {
    let v = Unit::new_unchecked(a.coords).slerp(&Unit::new_unchecked(b.coords), t);
    UnitQuaternion::new_unchecked(Quaternion::from(v.into_inner()))
}

/// What a user of glam writes today for a function with Jacobians: the value, then the closed
/// form from the textbooks in glam's matrices, with the series' leading terms below a small
/// angle. The right perturbation, as ours.
macro_rules! glam_jacobians {
    ($name:ident, $q:ty, $v:ty, $m:ty, $t:ty, $small:expr) => {
        mod $name {
            use super::*;
            pub fn skew(v: $v) -> $m {
                <$m>::from_cols(
                    <$v>::new(0.0, v.z, -v.y),
                    <$v>::new(-v.z, 0.0, v.x),
                    <$v>::new(v.y, -v.x, 0.0),
                )
            }
            /// J_r(φ) = 1 - (1 - cos θ)/θ² [φ×] + (θ - sin θ)/θ³ [φ×]².
            pub fn jr(phi: $v) -> $m {
                let t2 = phi.length_squared();
                let k = skew(phi);
                let (a, b) = if t2 < $small {
                    (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
                } else {
                    let t = t2.sqrt();
                    ((1.0 - t.cos()) / t2, (t - t.sin()) / (t2 * t))
                };
                <$m>::IDENTITY - k * a + k * k * b
            }
            /// J_r(φ)⁻¹ = 1 + ½[φ×] + (1/θ² - (1 + cos θ)/(2θ sin θ)) [φ×]².
            pub fn jr_inv(phi: $v) -> $m {
                let t2 = phi.length_squared();
                let k = skew(phi);
                let c = if t2 < $small {
                    1.0 / 12.0 + t2 / 720.0
                } else {
                    let t = t2.sqrt();
                    1.0 / t2 - (1.0 + t.cos()) / (2.0 * t * t.sin())
                };
                <$m>::IDENTITY + k * 0.5 + k * k * c
            }
            pub fn mul(a: $q, b: $q) -> ($q, $m, $m) {
                (a * b, <$m>::from_quat(b).transpose(), <$m>::IDENTITY)
            }
            pub fn unit_inverse(a: $q) -> ($q, $m) {
                (a.conjugate(), -<$m>::from_quat(a))
            }
            pub fn rotate(a: $q, p: $v) -> ($v, $m, $m) {
                let r = <$m>::from_quat(a);
                (r * p, -(r * skew(p)), r)
            }
            pub fn rotate_inverse(a: $q, p: $v) -> ($v, $m, $m) {
                let rt = <$m>::from_quat(a).transpose();
                let y = rt * p;
                (y, skew(y), rt)
            }
            pub fn from_rotation_vector(p: $v) -> ($q, $m) {
                (<$q>::from_scaled_axis(p), jr(p))
            }
            pub fn to_rotation_vector(a: $q) -> ($v, $m) {
                let a = if a.w < 0.0 { -a } else { a };
                let phi = a.to_scaled_axis();
                (phi, jr_inv(phi))
            }
            pub fn step(a: $q, w: $v, t: $t) -> ($q, $m, $m) {
                let e = <$q>::from_scaled_axis(w * t);
                let jw = <$m>::from_quat(a).transpose() * jr(w * t) * t;
                (e * a, <$m>::IDENTITY, jw)
            }
            pub fn slerp_shortest(a: $q, b: $q, t: $t) -> ($q, $m, $m, $v) {
                let d = a.conjugate() * b;
                let d = if d.w < 0.0 { -d } else { d };
                let phi = d.to_scaled_axis();
                let jt = jr(phi * t);
                let j1 = <$m>::from_quat(<$q>::from_scaled_axis(phi * t)).transpose()
                    - jt * jr_inv(-phi) * t;
                let j2 = jt * jr_inv(phi) * t;
                (a.slerp(b, t), j1, j2, phi)
            }
        }
    };
}

glam_jacobians!(glam32_jacobians, Quat, Vec3, Mat3, f32, 1e-3);
glam_jacobians!(glam64_jacobians, DQuat, DVec3, DMat3, f64, 1e-6);

/// What a user of nalgebra writes today, as [`glam_jacobians`].
mod nalgebra_jacobians {
    use nalgebra::{Matrix3, RealField, UnitQuaternion, Vector3};

    fn small<T: RealField + Copy>() -> T {
        T::default_epsilon().sqrt() * nalgebra::convert::<f64, T>(1e-2)
    }

    fn c<T: RealField + Copy>(x: f64) -> T {
        nalgebra::convert(x)
    }

    pub fn jr<T: RealField + Copy>(phi: Vector3<T>) -> Matrix3<T> {
        let t2 = phi.norm_squared();
        let k = phi.cross_matrix();
        let (a, b) = if t2 < small() {
            (
                c::<T>(0.5) - t2 / c(24.0),
                c::<T>(1.0 / 6.0) - t2 / c(120.0),
            )
        } else {
            let t = t2.sqrt();
            ((T::one() - t.cos()) / t2, (t - t.sin()) / (t2 * t))
        };
        Matrix3::<T>::identity() - k * a + k * k * b
    }

    pub fn jr_inv<T: RealField + Copy>(phi: Vector3<T>) -> Matrix3<T> {
        let t2 = phi.norm_squared();
        let k = phi.cross_matrix();
        let g = if t2 < small() {
            c::<T>(1.0 / 12.0) + t2 / c(720.0)
        } else {
            let t = t2.sqrt();
            T::one() / t2 - (T::one() + t.cos()) / (c::<T>(2.0) * t * t.sin())
        };
        Matrix3::<T>::identity() + k * c::<T>(0.5) + k * k * g
    }

    type Q<T> = UnitQuaternion<T>;
    type M<T> = Matrix3<T>;
    type V<T> = Vector3<T>;

    pub fn mul<T: RealField + Copy>(a: Q<T>, b: Q<T>) -> (Q<T>, M<T>, M<T>) {
        (
            a * b,
            b.to_rotation_matrix().into_inner().transpose(),
            M::identity(),
        )
    }
    pub fn unit_inverse<T: RealField + Copy>(a: Q<T>) -> (Q<T>, M<T>) {
        (a.conjugate(), -a.to_rotation_matrix().into_inner())
    }
    pub fn rotate<T: RealField + Copy>(a: Q<T>, p: V<T>) -> (V<T>, M<T>, M<T>) {
        let r = a.to_rotation_matrix().into_inner();
        (r * p, -(r * p.cross_matrix()), r)
    }
    pub fn rotate_inverse<T: RealField + Copy>(a: Q<T>, p: V<T>) -> (V<T>, M<T>, M<T>) {
        let rt = a.to_rotation_matrix().into_inner().transpose();
        let y = rt * p;
        (y, y.cross_matrix(), rt)
    }
    pub fn from_rotation_vector<T: RealField + Copy>(p: V<T>) -> (Q<T>, M<T>) {
        (Q::from_scaled_axis(p), jr(p))
    }
    pub fn to_rotation_vector<T: RealField + Copy>(a: Q<T>) -> (V<T>, M<T>) {
        let phi = a.scaled_axis();
        (phi, jr_inv(phi))
    }
    pub fn step<T: RealField + Copy>(a: Q<T>, w: V<T>, t: T) -> (Q<T>, M<T>, M<T>) {
        let jw = a.to_rotation_matrix().into_inner().transpose() * jr(w * t) * t;
        (Q::from_scaled_axis(w * t) * a, M::identity(), jw)
    }
    pub fn slerp_shortest<T: RealField + Copy>(a: Q<T>, b: Q<T>, t: T) -> (Q<T>, M<T>, M<T>, V<T>) {
        let phi = (a.conjugate() * b).scaled_axis();
        let jt = jr(phi * t);
        let j1 = Q::from_scaled_axis(phi * t)
            .to_rotation_matrix()
            .into_inner()
            .transpose()
            - jt * jr_inv(-phi) * t;
        let j2 = jt * jr_inv(phi) * t;
        (a.slerp(&b, t), j1, j2, phi)
    }
}

/// Panics unless the peers' hand-written Jacobians ([`glam_jacobians`], [`nalgebra_jacobians`])
/// are ours within 1e-9 on the first inputs (f64, sv): the groups must compare the same work.
fn same_jacobians(x: &Forms) {
    use glam64_jacobians as g64;
    use nalgebra_jacobians as nj;
    let (sa, sb) = &x.sv64;
    let (da, db, dp, dw, _) = &x.glam64;
    let (na, nb, np, nw, _) = &x.na;
    let gm = |m: DMat3| -> Vec<f64> { (0..9).map(|k| m.col(k % 3)[k / 3]).collect() };
    let nm =
        |m: nalgebra::Matrix3<f64>| -> Vec<f64> { (0..9).map(|k| m[(k / 3, k % 3)]).collect() };
    let om = |m: [[f64; 3]; 3]| -> Vec<f64> { m.iter().flatten().copied().collect() };
    let ov = |v: [f64; 3]| -> Vec<f64> { v.to_vec() };
    let gv = |v: DVec3| -> Vec<f64> { v.to_array().to_vec() };
    let nv = |v: Vector3<f64>| -> Vec<f64> { v.iter().copied().collect() };
    let check = |what: &str, ours: Vec<Vec<f64>>, peers: [Vec<Vec<f64>>; 2]| {
        for (peer, theirs) in ["glam", "nalgebra"].iter().zip(peers) {
            for (a, b) in ours.iter().flatten().zip(theirs.iter().flatten()) {
                assert!(
                    (a - b).abs() <= 1e-9,
                    "{what}: {peer}'s Jacobians are not ours"
                );
            }
        }
    };
    for i in 0..16 {
        let (a, b, p, w, t) = (sa[i], sb[i], x.p64[i], x.w64[i], x.t64[i]);
        let (_, j1, j2) = sv::f64::mul_with_jacobians(a, b);
        let (_, g1, g2) = g64::mul(da[i], db[i]);
        let (_, n1, n2) = nj::mul(na[i], nb[i]);
        check(
            "mul",
            vec![om(j1), om(j2)],
            [vec![gm(g1), gm(g2)], vec![nm(n1), nm(n2)]],
        );
        let (_, j) = sv::f64::unit_inverse_with_jacobian(a);
        let (_, g) = g64::unit_inverse(da[i]);
        let (_, n) = nj::unit_inverse(na[i]);
        check("unit_inverse", vec![om(j)], [vec![gm(g)], vec![nm(n)]]);
        let (_, j1, j2) = sv::f64::rotate_with_jacobians(a, p);
        let (_, g1, g2) = g64::rotate(da[i], dp[i]);
        let (_, n1, n2) = nj::rotate(na[i], np[i]);
        check(
            "rotate",
            vec![om(j1), om(j2)],
            [vec![gm(g1), gm(g2)], vec![nm(n1), nm(n2)]],
        );
        let (_, j1, j2) = sv::f64::rotate_inverse_with_jacobians(a, p);
        let (_, g1, g2) = g64::rotate_inverse(da[i], dp[i]);
        let (_, n1, n2) = nj::rotate_inverse(na[i], np[i]);
        check(
            "rotate_inverse",
            vec![om(j1), om(j2)],
            [vec![gm(g1), gm(g2)], vec![nm(n1), nm(n2)]],
        );
        let (_, j) = sv::f64::from_rotation_vector_with_jacobian(p);
        let (_, g) = g64::from_rotation_vector(dp[i]);
        let (_, n) = nj::from_rotation_vector(np[i]);
        check(
            "from_rotation_vector",
            vec![om(j)],
            [vec![gm(g)], vec![nm(n)]],
        );
        let (_, j) = sv::f64::to_rotation_vector_with_jacobian(a);
        let (_, g) = g64::to_rotation_vector(da[i]);
        let (_, n) = nj::to_rotation_vector(na[i]);
        check(
            "to_rotation_vector",
            vec![om(j)],
            [vec![gm(g)], vec![nm(n)]],
        );
        let (_, j1, j2) = sv::f64::step_with_jacobians(a, w, t);
        let (_, g1, g2) = g64::step(da[i], dw[i], t);
        let (_, n1, n2) = nj::step(na[i], nw[i], t);
        check(
            "step",
            vec![om(j1), om(j2)],
            [vec![gm(g1), gm(g2)], vec![nm(n1), nm(n2)]],
        );
        let (_, j1, j2, jl) = sv::f64::slerp_shortest_with_jacobians(a, b, t);
        let (_, g1, g2, gl) = g64::slerp_shortest(da[i], db[i], t);
        let (_, n1, n2, nl) = nj::slerp_shortest(na[i], nb[i], t);
        check(
            "slerp_shortest",
            vec![om(j1), om(j2), ov(jl)],
            [vec![gm(g1), gm(g2), gv(gl)], vec![nm(n1), nm(n2), nv(nl)]],
        );
    }
}

/// The functions with Jacobians (`jacobians/<function>`), one call per element, against what a
/// glam or nalgebra user pays today: the value and the textbook closed form of the Jacobians
/// written with the library's matrices ([`glam_jacobians`], [`nalgebra_jacobians`]).
fn bench_jacobians(c: &mut Criterion) {
    use glam32_jacobians as g32;
    use glam64_jacobians as g64;
    use nalgebra_jacobians as nj;
    let x = forms(&inputs(N, 11));
    same_jacobians(&x);
    let (ga, gb, gp, gw, _) = &x.glam32;
    let (da, db, dp, dw, _) = &x.glam64;
    let (na, nb, np, nw, _) = &x.na;
    let (ma, mb, mp, mw, _) = &x.na32;

    let mut g = group("jacobians/mul");
    ours!(g, x, [a, b], |m, a, b, p, w, mm, t| m::mul_with_jacobians(
        a, b
    ));
    run(&mut g, "glam_f32", take(|i| (ga[i], gb[i])), |(a, b)| {
        g32::mul(a, b)
    });
    run(&mut g, "glam_f64", take(|i| (da[i], db[i])), |(a, b)| {
        g64::mul(a, b)
    });
    run(
        &mut g,
        "nalgebra_f32",
        take(|i| (ma[i], mb[i])),
        |(a, b)| nj::mul(a, b),
    );
    run(
        &mut g,
        "nalgebra_f64",
        take(|i| (na[i], nb[i])),
        |(a, b)| nj::mul(a, b),
    );
    g.finish(c);

    let mut g = group("jacobians/unit_inverse");
    ours!(g, x, [a], |m, a, b, p, w, mm, t| {
        m::unit_inverse_with_jacobian(a)
    });
    run(&mut g, "glam_f32", ga, g32::unit_inverse);
    run(&mut g, "glam_f64", da, g64::unit_inverse);
    run(&mut g, "nalgebra_f32", ma, nj::unit_inverse);
    run(&mut g, "nalgebra_f64", na, nj::unit_inverse);
    g.finish(c);

    for (name, inverse) in [
        ("jacobians/rotate", false),
        ("jacobians/rotate_inverse", true),
    ] {
        let mut g = group(name);
        if inverse {
            ours!(g, x, [a, p], |m, a, b, p, w, mm, t| {
                m::rotate_inverse_with_jacobians(a, p)
            });
        } else {
            ours!(g, x, [a, p], |m, a, b, p, w, mm, t| {
                m::rotate_with_jacobians(a, p)
            });
        }
        let (f32g, f64g) = if inverse {
            (
                g32::rotate_inverse as fn(Quat, Vec3) -> _,
                g64::rotate_inverse as fn(DQuat, DVec3) -> _,
            )
        } else {
            (
                g32::rotate as fn(Quat, Vec3) -> _,
                g64::rotate as fn(DQuat, DVec3) -> _,
            )
        };
        run(
            &mut g,
            "glam_f32",
            take(|i| (ga[i], gp[i])),
            move |(a, p)| f32g(a, p),
        );
        run(
            &mut g,
            "glam_f64",
            take(|i| (da[i], dp[i])),
            move |(a, p)| f64g(a, p),
        );
        if inverse {
            run(
                &mut g,
                "nalgebra_f32",
                take(|i| (ma[i], mp[i])),
                |(a, p)| nj::rotate_inverse(a, p),
            );
            run(
                &mut g,
                "nalgebra_f64",
                take(|i| (na[i], np[i])),
                |(a, p)| nj::rotate_inverse(a, p),
            );
        } else {
            run(
                &mut g,
                "nalgebra_f32",
                take(|i| (ma[i], mp[i])),
                |(a, p)| nj::rotate(a, p),
            );
            run(
                &mut g,
                "nalgebra_f64",
                take(|i| (na[i], np[i])),
                |(a, p)| nj::rotate(a, p),
            );
        }
        g.finish(c);
    }

    let mut g = group("jacobians/from_rotation_vector");
    ours!(g, x, [p], |m, a, b, p, w, mm, t| {
        m::from_rotation_vector_with_jacobian(p)
    });
    run(&mut g, "glam_f32", gp, g32::from_rotation_vector);
    run(&mut g, "glam_f64", dp, g64::from_rotation_vector);
    run(&mut g, "nalgebra_f32", mp, nj::from_rotation_vector);
    run(&mut g, "nalgebra_f64", np, nj::from_rotation_vector);
    g.finish(c);

    let mut g = group("jacobians/to_rotation_vector");
    ours!(g, x, [a], |m, a, b, p, w, mm, t| {
        m::to_rotation_vector_with_jacobian(a)
    });
    run(&mut g, "glam_f32", ga, g32::to_rotation_vector);
    run(&mut g, "glam_f64", da, g64::to_rotation_vector);
    run(&mut g, "nalgebra_f32", ma, nj::to_rotation_vector);
    run(&mut g, "nalgebra_f64", na, nj::to_rotation_vector);
    g.finish(c);

    let mut g = group("jacobians/step");
    ours!(g, x, [a, w, t], |m, a, b, p, w, mm, t| {
        m::step_with_jacobians(a, w, t)
    });
    run(
        &mut g,
        "glam_f32",
        take(|i| (ga[i], gw[i], x.t32[i])),
        |(a, w, t)| g32::step(a, w, t),
    );
    run(
        &mut g,
        "glam_f64",
        take(|i| (da[i], dw[i], x.t64[i])),
        |(a, w, t)| g64::step(a, w, t),
    );
    run(
        &mut g,
        "nalgebra_f32",
        take(|i| (ma[i], mw[i], x.t32[i])),
        |(a, w, t)| nj::step(a, w, t),
    );
    run(
        &mut g,
        "nalgebra_f64",
        take(|i| (na[i], nw[i], x.t64[i])),
        |(a, w, t)| nj::step(a, w, t),
    );
    g.finish(c);

    let mut g = group("jacobians/slerp_shortest");
    ours!(g, x, [a, b, t], |m, a, b, p, w, mm, t| {
        m::slerp_shortest_with_jacobians(a, b, t)
    });
    run(
        &mut g,
        "glam_f32",
        take(|i| (ga[i], gb[i], x.t32[i])),
        |(a, b, t)| g32::slerp_shortest(a, b, t),
    );
    run(
        &mut g,
        "glam_f64",
        take(|i| (da[i], db[i], x.t64[i])),
        |(a, b, t)| g64::slerp_shortest(a, b, t),
    );
    run(
        &mut g,
        "nalgebra_f32",
        take(|i| (ma[i], mb[i], x.t32[i])),
        |(a, b, t)| nj::slerp_shortest(a, b, t),
    );
    run(
        &mut g,
        "nalgebra_f64",
        take(|i| (na[i], nb[i], x.t64[i])),
        |(a, b, t)| nj::slerp_shortest(a, b, t),
    );
    g.finish(c);
}

/// The operations of [`bench_ops`] in plain loops over slices (`loop/<op>`): ours in the four
/// modules, the peers in f32 and f64 where they have the operation.
fn bench_loops(c: &mut Criterion) {
    let x = forms(&inputs(N, 7));
    let (ga, gb, gp, gw, gm) = &x.glam32;
    let (da, db, dp, dw, dm) = &x.glam64;
    let (na, nb, np, nw, nm) = &x.na;
    let (n32a, n32b, n32p, n32w, n32m) = &x.na32;
    let (t32, t64) = (&x.t32[..], &x.t64[..]);

    let mut g = group("loop/mul");
    ours!(loop g, x, [a, b], |m, a, b, p, w, mm, t| m::mul(a, b));
    loop2(&mut g, "glam_f32", ga, gb, |a, b| a * b);
    loop2(&mut g, "glam_f64", da, db, |a, b| a * b);
    loop2(&mut g, "nalgebra_f32", n32a, n32b, |a, b| a * b);
    loop2(&mut g, "nalgebra_f64", na, nb, |a, b| a * b);
    g.finish(c);

    let mut g = group("loop/rotate");
    ours!(loop g, x, [a, p], |m, a, b, p, w, mm, t| m::rotate(a, p));
    loop2(&mut g, "glam_f32", ga, gp, |a, p| a * p);
    loop2(&mut g, "glam_f64", da, dp, |a, p| a * p);
    loop2(&mut g, "nalgebra_f32", n32a, n32p, |a, p| a * p);
    loop2(&mut g, "nalgebra_f64", na, np, |a, p| a * p);
    g.finish(c);

    let mut g = group("loop/rotate_inverse");
    ours!(loop g, x, [a, p], |m, a, b, p, w, mm, t| m::rotate_inverse(a, p));
    loop2(&mut g, "glam_f32", ga, gp, |a, p| a.conjugate() * p);
    loop2(&mut g, "glam_f64", da, dp, |a, p| a.conjugate() * p);
    loop2(&mut g, "nalgebra_f32", n32a, n32p, |a, p| {
        a.inverse_transform_vector(&p)
    });
    loop2(&mut g, "nalgebra_f64", na, np, |a, p| {
        a.inverse_transform_vector(&p)
    });
    g.finish(c);

    let mut g = group("loop/to_rotation_matrix");
    ours!(loop g, x, [a], |m, a, b, p, w, mm, t| m::to_rotation_matrix(a));
    loop1(&mut g, "glam_f32", ga, Mat3::from_quat);
    loop1(&mut g, "glam_f64", da, DMat3::from_quat);
    loop1(&mut g, "nalgebra_f32", n32a, |a| a.to_rotation_matrix());
    loop1(&mut g, "nalgebra_f64", na, |a| a.to_rotation_matrix());
    g.finish(c);

    let mut g = group("loop/from_rotation_matrix");
    ours!(loop g, x, [mm], |m, a, b, p, w, mm, t| m::from_rotation_matrix(mm));
    loop1(&mut g, "glam_f32", gm, |m| Quat::from_mat3(&m));
    loop1(&mut g, "glam_f64", dm, |m| DQuat::from_mat3(&m));
    loop1(&mut g, "nalgebra_f32", n32m, |m| {
        UnitQuaternion::from_rotation_matrix(&m)
    });
    loop1(&mut g, "nalgebra_f64", nm, |m| {
        UnitQuaternion::from_rotation_matrix(&m)
    });
    g.finish(c);

    let mut g = group("loop/normalize");
    ours!(loop g, x, [a], |m, a, b, p, w, mm, t| m::normalize(a));
    loop1(&mut g, "glam_f32", ga, |a| a.normalize());
    loop1(&mut g, "glam_f64", da, |a| a.normalize());
    loop1(&mut g, "nalgebra_f32", n32a, |a| {
        UnitQuaternion::new_normalize(*a.quaternion())
    });
    loop1(&mut g, "nalgebra_f64", na, |a| {
        UnitQuaternion::new_normalize(*a.quaternion())
    });
    g.finish(c);

    let mut g = group("loop/slerp_shortest");
    ours!(loop g, x, [a, b, t], |m, a, b, p, w, mm, t| m::slerp_shortest(a, b, t));
    loop3(&mut g, "glam_f32", ga, gb, t32, |a, b, t| a.slerp(b, t));
    loop3(&mut g, "glam_f64", da, db, t64, |a, b, t| a.slerp(b, t));
    loop3(&mut g, "nalgebra_f32", n32a, n32b, t32, |a, b, t| {
        a.slerp(&b, t)
    });
    loop3(&mut g, "nalgebra_f64", na, nb, t64, |a, b, t| {
        a.slerp(&b, t)
    });
    g.finish(c);

    let mut g = group("loop/from_rotation_vector");
    ours!(loop g, x, [p], |m, a, b, p, w, mm, t| m::from_rotation_vector(p));
    loop1(&mut g, "glam_f32", gp, Quat::from_scaled_axis);
    loop1(&mut g, "glam_f64", dp, DQuat::from_scaled_axis);
    loop1(
        &mut g,
        "nalgebra_f32",
        n32p,
        UnitQuaternion::from_scaled_axis,
    );
    loop1(&mut g, "nalgebra_f64", np, UnitQuaternion::from_scaled_axis);
    g.finish(c);

    let mut g = group("loop/step");
    ours!(loop g, x, [a, w, t], |m, a, b, p, w, mm, t| m::step(a, w, t));
    loop3(&mut g, "glam_f32", ga, gw, t32, |a, w, t| {
        Quat::from_scaled_axis(w * t) * a
    });
    loop3(&mut g, "glam_f64", da, dw, t64, |a, w, t| {
        DQuat::from_scaled_axis(w * t) * a
    });
    loop3(&mut g, "nalgebra_f32", n32a, n32w, t32, |a, w, t| {
        UnitQuaternion::from_scaled_axis(w * t) * a
    });
    loop3(&mut g, "nalgebra_f64", na, nw, t64, |a, w, t| {
        UnitQuaternion::from_scaled_axis(w * t) * a
    });
    g.finish(c);

    let mut g = group("loop/integrate");
    ours!(loop g, x, [a, w, t], |m, a, b, p, w, mm, t| m::integrate(a, w, t));
    loop3(&mut g, "glam_f32", ga, gw, t32, |a, w, t| {
        Quat::from_scaled_axis(w * t) * a
    });
    loop3(&mut g, "glam_f64", da, dw, t64, |a, w, t| {
        DQuat::from_scaled_axis(w * t) * a
    });
    loop3(&mut g, "nalgebra_f32", n32a, n32w, t32, |a, w, t| {
        UnitQuaternion::from_scaled_axis(w * t) * a
    });
    loop3(&mut g, "nalgebra_f64", na, nw, t64, |a, w, t| {
        UnitQuaternion::from_scaled_axis(w * t) * a
    });
    g.finish(c);

    let mut g = group("loop/exp");
    ours!(loop g, x, [a], |m, a, b, p, w, mm, t| m::exp(a));
    loop1(&mut g, "nalgebra_f32", n32a, |a| a.quaternion().exp());
    loop1(&mut g, "nalgebra_f64", na, |a| a.quaternion().exp());
    g.finish(c);

    let mut g = group("loop/log");
    ours!(loop g, x, [a], |m, a, b, p, w, mm, t| m::log(a));
    loop1(&mut g, "nalgebra_f32", n32a, |a| a.quaternion().ln());
    loop1(&mut g, "nalgebra_f64", na, |a| a.quaternion().ln());
    g.finish(c);

    let mut g = group("loop/to_rotation_vector");
    ours!(loop g, x, [a], |m, a, b, p, w, mm, t| m::to_rotation_vector(a));
    loop1(&mut g, "glam_f32", ga, |a| a.to_scaled_axis());
    loop1(&mut g, "glam_f64", da, |a| a.to_scaled_axis());
    loop1(&mut g, "nalgebra_f32", n32a, |a| a.scaled_axis());
    loop1(&mut g, "nalgebra_f64", na, |a| a.scaled_axis());
    g.finish(c);

    let mut g = group("loop/pow");
    ours!(loop g, x, [a, t], |m, a, b, p, w, mm, t| m::pow(a, t));
    loop2(&mut g, "nalgebra_f32", n32a, t32, |a, t| a.powf(t));
    loop2(&mut g, "nalgebra_f64", na, t64, |a, t| a.powf(t));
    g.finish(c);

    let mut g = group("loop/slerp");
    ours!(loop g, x, [a, b, t], |m, a, b, p, w, mm, t| m::slerp(a, b, t));
    loop3(&mut g, "glam_f32", ga, gb, t32, |a, b, t| {
        a.slerp_long(b, t)
    });
    loop3(&mut g, "glam_f64", da, db, t64, |a, b, t| {
        a.slerp_long(b, t)
    });
    loop3(&mut g, "nalgebra_f32", n32a, n32b, t32, slerp_long);
    loop3(&mut g, "nalgebra_f64", na, nb, t64, slerp_long);
    g.finish(c);
}

/// The modules' batch functions (`batch/<function>`) against the peers' plain loops for the
/// same operation, as in [`bench_loops`]; for `rotate_many` also against the loop that builds
/// the rotation matrix once and multiplies every point by it.
fn bench_batch(c: &mut Criterion) {
    let x = forms(&inputs(N, 7));
    let (ga, gb, gp, ..) = &x.glam32;
    let (da, db, dp, ..) = &x.glam64;
    let (na, nb, np, ..) = &x.na;
    let (n32a, n32b, n32p, ..) = &x.na32;
    let (t32, t64) = (&x.t32[..], &x.t64[..]);

    let mut g = group("batch/mul_slice");
    ours!(batch g, x, |m, a, b, p, w, mm, t, out| m::mul_slice(a, b, out));
    loop2(&mut g, "glam_f32", ga, gb, |a, b| a * b);
    loop2(&mut g, "glam_f64", da, db, |a, b| a * b);
    loop2(&mut g, "nalgebra_f32", n32a, n32b, |a, b| a * b);
    loop2(&mut g, "nalgebra_f64", na, nb, |a, b| a * b);
    g.finish(c);

    let mut g = group("batch/rotate_slice");
    ours!(batch g, x, |m, a, b, p, w, mm, t, out| m::rotate_slice(a, p, out));
    loop2(&mut g, "glam_f32", ga, gp, |a, p| a * p);
    loop2(&mut g, "glam_f64", da, dp, |a, p| a * p);
    loop2(&mut g, "nalgebra_f32", n32a, n32p, |a, p| a * p);
    loop2(&mut g, "nalgebra_f64", na, np, |a, p| a * p);
    g.finish(c);

    // One rotation (the first of a) of every point.
    let mut g = group("batch/rotate_many");
    ours!(batch g, x, |m, a, b, p, w, mm, t, out| m::rotate_many(a[0], p, out));
    let (q32, q64, qn32, qn64) = (ga[0], da[0], n32a[0], na[0]);
    loop1(&mut g, "glam_f32", gp, move |p| q32 * p);
    loop1(&mut g, "glam_f64", dp, move |p| q64 * p);
    loop1(&mut g, "nalgebra_f32", n32p, move |p| qn32 * p);
    loop1(&mut g, "nalgebra_f64", np, move |p| qn64 * p);
    batch(&mut g, "glam_mat_f32", move |out: &mut [Vec3]| {
        let r = Mat3::from_quat(q32);
        for (o, p) in out.iter_mut().zip(gp) {
            *o = r * *p;
        }
    });
    batch(&mut g, "glam_mat_f64", move |out: &mut [DVec3]| {
        let r = DMat3::from_quat(q64);
        for (o, p) in out.iter_mut().zip(dp) {
            *o = r * *p;
        }
    });
    batch(
        &mut g,
        "nalgebra_mat_f32",
        move |out: &mut [Vector3<f32>]| {
            let r = qn32.to_rotation_matrix();
            for (o, p) in out.iter_mut().zip(n32p) {
                *o = r * p;
            }
        },
    );
    batch(
        &mut g,
        "nalgebra_mat_f64",
        move |out: &mut [Vector3<f64>]| {
            let r = qn64.to_rotation_matrix();
            for (o, p) in out.iter_mut().zip(np) {
                *o = r * p;
            }
        },
    );
    g.finish(c);

    let mut g = group("batch/normalize_slice");
    ours!(batch g, x, |m, a, b, p, w, mm, t, out| m::normalize_slice(a, out));
    loop1(&mut g, "glam_f32", ga, |a| a.normalize());
    loop1(&mut g, "glam_f64", da, |a| a.normalize());
    loop1(&mut g, "nalgebra_f32", n32a, |a| {
        UnitQuaternion::new_normalize(*a.quaternion())
    });
    loop1(&mut g, "nalgebra_f64", na, |a| {
        UnitQuaternion::new_normalize(*a.quaternion())
    });
    g.finish(c);

    let mut g = group("batch/to_rotation_matrix_slice");
    ours!(batch g, x, |m, a, b, p, w, mm, t, out| m::to_rotation_matrix_slice(a, out));
    loop1(&mut g, "glam_f32", ga, Mat3::from_quat);
    loop1(&mut g, "glam_f64", da, DMat3::from_quat);
    loop1(&mut g, "nalgebra_f32", n32a, |a| a.to_rotation_matrix());
    loop1(&mut g, "nalgebra_f64", na, |a| a.to_rotation_matrix());
    g.finish(c);

    let mut g = group("batch/slerp_shortest_slice");
    ours!(batch g, x, |m, a, b, p, w, mm, t, out| m::slerp_shortest_slice(a, b, t, out));
    loop3(&mut g, "glam_f32", ga, gb, t32, |a, b, t| a.slerp(b, t));
    loop3(&mut g, "glam_f64", da, db, t64, |a, b, t| a.slerp(b, t));
    loop3(&mut g, "nalgebra_f32", n32a, n32b, t32, |a, b, t| {
        a.slerp(&b, t)
    });
    loop3(&mut g, "nalgebra_f64", na, nb, t64, |a, b, t| {
        a.slerp(&b, t)
    });
    g.finish(c);
}

const BIG: usize = 1_000_000;

fn bench_throughput(c: &mut Criterion) {
    let x = inputs(BIG, 11);
    let a32: Vec<[f32; 4]> = x.a.iter().map(|q| to_vs(f32q(*q))).collect();
    let b32: Vec<[f32; 4]> = x.b.iter().map(|q| to_vs(f32q(*q))).collect();
    let p32: Vec<[f32; 3]> = x.p.iter().map(|v| f32v(*v)).collect();
    let ga: Vec<Quat> = a32.iter().map(|q| Quat::from_array(*q)).collect();
    let gb: Vec<Quat> = b32.iter().map(|q| Quat::from_array(*q)).collect();
    let gp: Vec<Vec3> = p32.iter().map(|v| Vec3::from_array(*v)).collect();
    let mut g = Group {
        name: "throughput_1m",
        elements: BIG as u64,
        warm_up: Duration::from_millis(300),
        measurement: Duration::from_secs(2),
        samples: 10,
        contenders: Vec::new(),
    };
    // Plain loops, which the compiler may vectorize; each contender with its own output.
    let (a32, b32, p32, ga, gb, gp) = (&a32, &b32, &p32, &ga, &gb, &gp);
    let mut out = vec![[0.0f32; 4]; BIG];
    g.add("mul/vs_f32", move || {
        for ((o, a), b) in out.iter_mut().zip(a32).zip(b32) {
            *o = vs::f32::mul(*a, *b);
        }
        black_box(&out);
    });
    let mut out = vec![Quat::IDENTITY; BIG];
    g.add("mul/glam_f32", move || {
        for ((o, a), b) in out.iter_mut().zip(ga).zip(gb) {
            *o = *a * *b;
        }
        black_box(&out);
    });
    let mut out = vec![[0.0f32; 3]; BIG];
    g.add("rotate/vs_f32", move || {
        for ((o, a), p) in out.iter_mut().zip(a32).zip(p32) {
            *o = vs::f32::rotate(*a, *p);
        }
        black_box(&out);
    });
    let mut out = vec![Vec3::ZERO; BIG];
    g.add("rotate/glam_f32", move || {
        for ((o, a), p) in out.iter_mut().zip(ga).zip(gp) {
            *o = *a * *p;
        }
        black_box(&out);
    });
    let mut out = vec![[0.0f32; 4]; BIG];
    g.add("normalize/vs_f32", move || {
        for (o, a) in out.iter_mut().zip(a32) {
            *o = vs::f32::normalize(*a);
        }
        black_box(&out);
    });
    let mut out = vec![Quat::IDENTITY; BIG];
    g.add("normalize/glam_f32", move || {
        for (o, a) in out.iter_mut().zip(ga) {
            *o = a.normalize();
        }
        black_box(&out);
    });
    g.finish(c);
}

/// The names of the groups, as they are measured (for the interleaved mode's check of its list).
static GROUPS: std::sync::Mutex<Vec<&'static str>> = std::sync::Mutex::new(Vec::new());

/// What the names of the directories the measurements write in the target directory end with:
/// `interleaved` and `criterion` here, `interleaved-shifted` and `criterion-shifted` for
/// ops_shifted.rs, the same benchmark from another binary.
static SUFFIX: std::sync::OnceLock<&'static str> = std::sync::OnceLock::new();

// Where ops_shifted.rs includes this file as a module, its own `main` calls `measure`.
#[allow(dead_code)]
fn main() {
    measure("");
}

/// The benchmark, its results in the directories named with `suffix` (see [`SUFFIX`]).
pub fn measure(suffix: &'static str) {
    let _ = SUFFIX.set(suffix);
    if let Some(n) = processes() {
        return in_processes(n);
    }
    let mut c = Criterion::default();
    if !suffix.is_empty() {
        c = c.output_directory(&target_dir().join(format!("criterion{suffix}")));
    }
    let mut c = c.configure_from_args();
    bench_ops(&mut c);
    bench_loops(&mut c);
    bench_batch(&mut c);
    bench_jacobians(&mut c);
    bench_throughput(&mut c);
    match std::env::var("QUATSPEC_INTERLEAVED") {
        Err(_) => c.final_summary(),
        Ok(list) if list != "all" => {
            // A name that is no group measured nothing: say so, since ratios.py would show
            // what an earlier run left in target/interleaved.
            let known = GROUPS.lock().map(|g| g.clone()).unwrap_or_default();
            for name in list.split(',').filter(|n| !known.contains(n)) {
                eprintln!(
                    "QUATSPEC_INTERLEAVED: no group `{name}` (the groups: all, {})",
                    known.join(", ")
                );
            }
        }
        Ok(_) => {}
    }
}

/// `QUATSPEC_PROCESSES`, where the interleaved measurement is asked for with it: the number of
/// processes (at least 2; 1 is the plain run).
fn processes() -> Option<usize> {
    std::env::var_os("QUATSPEC_INTERLEAVED")?;
    let n = std::env::var("QUATSPEC_PROCESSES").ok()?;
    match n.parse::<usize>() {
        Ok(n) if n > 1 => Some(n),
        Ok(_) => None,
        Err(_) => {
            eprintln!("QUATSPEC_PROCESSES: `{n}` is not a number of processes; running one");
            None
        }
    }
}

/// Runs this benchmark `n` times as child processes (the same arguments and environment, less
/// `QUATSPEC_PROCESSES`), and leaves in `target/interleaved` each contender's fastest time over
/// the children, for the contenders they measured (the files they wrote).
fn in_processes(n: usize) {
    let Ok(exe) = std::env::current_exe() else {
        eprintln!("QUATSPEC_PROCESSES: cannot find this benchmark's executable");
        std::process::exit(2);
    };
    let root = interleaved_root();
    let mut best: std::collections::BTreeMap<std::path::PathBuf, f64> = Default::default();
    for k in 1..=n {
        let started = std::time::SystemTime::now();
        eprintln!("QUATSPEC_PROCESSES: process {k} of {n}");
        let status = std::process::Command::new(&exe)
            .args(std::env::args_os().skip(1))
            .env_remove("QUATSPEC_PROCESSES")
            .status();
        match status {
            Ok(s) if s.success() => {}
            other => {
                eprintln!("QUATSPEC_PROCESSES: process {k} failed: {other:?}");
                std::process::exit(1);
            }
        }
        for path in estimates(&root) {
            let fresh = std::fs::metadata(&path)
                .and_then(|m| m.modified())
                .is_ok_and(|t| t >= started);
            let ns = std::fs::read_to_string(&path).ok().and_then(|t| min_ns(&t));
            if let (true, Some(ns)) = (fresh, ns) {
                let e = best.entry(path).or_insert(ns);
                *e = e.min(ns);
            }
        }
    }
    for (path, ns) in &best {
        if let Err(e) = std::fs::write(path, estimate_json(*ns)) {
            eprintln!("{}: {e}", path.display());
        }
    }
    println!(
        "QUATSPEC_PROCESSES: {} contenders, each its fastest of {n} processes, in {}",
        best.len(),
        root.display()
    );
}

/// The `<group>/<contender>/new/estimates.json` files under `root`.
fn estimates(root: &std::path::Path) -> Vec<std::path::PathBuf> {
    let dirs = |p: &std::path::Path| -> Vec<std::path::PathBuf> {
        std::fs::read_dir(p)
            .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
            .unwrap_or_default()
    };
    let mut out: Vec<std::path::PathBuf> = dirs(root)
        .iter()
        .flat_map(|g| dirs(g))
        .map(|c| c.join("new").join("estimates.json"))
        .filter(|p| p.is_file())
        .collect();
    out.sort();
    out
}

/// The target directory: the bench runs as `<target>/release/deps/ops-<hash>`.
fn target_dir() -> std::path::PathBuf {
    std::env::current_exe()
        .ok()
        .and_then(|exe| exe.ancestors().nth(3).map(|t| t.to_path_buf()))
        .unwrap_or_else(|| "target".into())
}

/// Where the interleaved measurement writes: `<target>/interleaved` (with [`SUFFIX`]).
fn interleaved_root() -> std::path::PathBuf {
    let suffix = SUFFIX.get().copied().unwrap_or("");
    target_dir().join(format!("interleaved{suffix}"))
}

/// A contender's fastest time per pass (ns) in criterion's layout of `estimates.json`.
fn estimate_json(ns: f64) -> String {
    format!("{{\"min\": {{\"point_estimate\": {ns}}}}}\n")
}

/// The time in `{"min": {"point_estimate": ns}}`, as [`estimate_json`] writes it.
fn min_ns(json: &str) -> Option<f64> {
    let rest = json.split("\"point_estimate\":").nth(1)?;
    rest.trim_start()
        .split(|c: char| c == '}' || c == ',' || c.is_whitespace())
        .next()?
        .parse()
        .ok()
}
