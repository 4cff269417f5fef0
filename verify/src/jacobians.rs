//! The functions with Jacobians (`name_with_jacobians`) of an implementation of the API (the
//! four generated modules, a peer's adapter, a user's own; `Api`'s optional functions): each
//! Jacobian against central differences on the manifold in f64, in the regimes where Jacobians
//! go wrong (the identity and its negation, 1e-8 from it, random unit inputs, within 1e-6 of a
//! half turn, and each function's singular arguments: φ = 0 and tiny φ, ω = 0, q₂ = ±q₁, λ = 0
//! and 1); the value against the plain function; and the f32 Jacobians against the f64 ones.
//!
//! The differences use the convention of `CONVENTIONS.md` with maps of their own, written here
//! apart from the generated code: q ⊕ δ = q ⊗ exp(δ/2) and y' ⊖ y = 2 log(y* ⊗ y') for
//! quaternions, coordinates for vectors and scalars.

use quatspec_core::{Layout, Type};

use crate::cases::Rng;
use crate::code::{self, Api, SvF32, SvF64, VsF32, VsF64};
use crate::{Check, Counterexample, Input, Options, Scalar, Status, Subject};

/// A value's kind: how it is perturbed and compared.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// A quaternion (s, x, y, z): `q ⊕ δ = q ⊗ exp(δ/2)`, `y' ⊖ y = log(y* ⊗ y')` doubled.
    Q,
    V,
    S,
}

impl Kind {
    fn dims(self) -> usize {
        if self == Kind::S {
            1
        } else {
            3
        }
    }
}

type Q = [f64; 4];

fn qmul(a: Q, b: Q) -> Q {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// exp(φ/2), the rotation by |φ| about φ.
fn exp_half(phi: [f64; 3]) -> Q {
    let n = (phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]).sqrt();
    let k = if n == 0.0 { 0.5 } else { (n / 2.0).sin() / n };
    [(n / 2.0).cos(), k * phi[0], k * phi[1], k * phi[2]]
}

/// The rotation vector of a unit quaternion within a quarter turn of the identity, as the
/// differences need it (they compare nearby rotations).
fn log_twice(q: Q) -> [f64; 3] {
    let n = (q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let k = if n == 0.0 {
        2.0
    } else {
        2.0 * n.atan2(q[0]) / n
    };
    [k * q[1], k * q[2], k * q[3]]
}

fn plus(kind: Kind, x: &[f64], d: &[f64]) -> Vec<f64> {
    match kind {
        Kind::Q => qmul([x[0], x[1], x[2], x[3]], exp_half([d[0], d[1], d[2]])).to_vec(),
        _ => x.iter().zip(d).map(|(a, b)| a + b).collect(),
    }
}

fn minus(kind: Kind, y1: &[f64], y: &[f64]) -> Vec<f64> {
    match kind {
        Kind::Q => {
            let conj = [y[0], -y[1], -y[2], -y[3]];
            log_twice(qmul(conj, [y1[0], y1[1], y1[2], y1[3]])).to_vec()
        }
        _ => y1.iter().zip(y).map(|(a, b)| a - b).collect(),
    }
}

/// Arguments in mathematical order, one vector per parameter.
pub type Args = [Vec<f64>];

/// A function of the arguments.
pub type Value = Box<dyn Fn(&Args) -> Vec<f64>>;

/// A function's value and its Jacobians, each row-major.
pub type WithJacobians = Box<dyn Fn(&Args) -> (Vec<f64>, Vec<Vec<f64>>)>;

/// A function with its Jacobians, in mathematical order (quaternions (s, x, y, z)), over f64.
pub struct Case {
    pub name: &'static str,
    pub params: Vec<Kind>,
    pub ret: Kind,
    /// The parameters the Jacobians are by, in the order returned.
    pub by: Vec<usize>,
    pub value: Value,
    pub with: WithJacobians,
}

/// The central differences: step `h` and tolerance relative to 1 + |J|. Their error is at most
/// h²/6 |f'''| (truncation) plus e/h, for e the absolute error of an evaluation of f, a few ulp
/// of |f| <= 4, so e <= 4e-15. At h = 1e-5 that is 1.7e-11 |f'''| + 4e-10, below 2e-9 for
/// |f'''| <= 100 (the functions' third derivatives are of the order of 1 on unit arguments):
/// 1e-7 leaves a factor of 50. Within 1e-6 of a half turn the step is 1e-7, so as not to cross
/// it, and the bound 1.7e-15 |f'''| + 4e-8: 1e-6. A wrong Jacobian misses by O(1).
#[derive(Clone, Copy)]
pub struct Step {
    pub h: f64,
    pub tol: f64,
}

pub const WIDE: Step = Step { h: 1e-5, tol: 1e-7 };
pub const NARROW: Step = Step { h: 1e-7, tol: 1e-6 };

/// `jacs[i]`, the Jacobian by parameter `by[i]`, against central differences of `value` at
/// `args`; `Err` names the first entry that misses.
pub fn differences(
    c: &Case,
    args: &[Vec<f64>],
    jacs: &[Vec<f64>],
    step: Step,
) -> Result<f64, String> {
    let y = (c.value)(args);
    let mut worst = 0.0f64;
    for (&p, jac) in c.by.iter().zip(jacs) {
        let (rows, cols) = (c.ret.dims(), c.params[p].dims());
        assert_eq!(jac.len(), rows * cols, "{}: the Jacobian by {p}", c.name);
        for k in 0..cols {
            let moved = |sign: f64| {
                let mut d = vec![0.0; cols];
                d[k] = sign * step.h;
                let mut a = args.to_vec();
                a[p] = plus(c.params[p], &args[p], &d);
                minus(c.ret, &(c.value)(&a), &y)
            };
            let (fwd, back) = (moved(1.0), moved(-1.0));
            for i in 0..rows {
                let fd = (fwd[i] - back[i]) / (2.0 * step.h);
                let j = jac[i * cols + k];
                // Written so that a NaN fails.
                let err = (j - fd).abs() / (1.0 + j.abs());
                worst = worst.max(err);
                let close = err <= step.tol;
                if !close {
                    return Err(format!(
                        "{} by parameter {p}, entry ({i}, {k}): {j}, differences {fd}",
                        c.name
                    ));
                }
            }
        }
    }
    Ok(worst)
}

/// The samplers of the regimes, over the audit's generator.
struct Draw(Rng);

impl Draw {
    fn symmetric(&mut self) -> f64 {
        self.0.uniform()
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        0.5 * (self.0.uniform() + 1.0)
    }

    fn unit_quat(&mut self) -> Vec<f64> {
        let q: Vec<f64> = (0..4).map(|_| self.symmetric()).collect();
        let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        q.iter().map(|x| x / n).collect()
    }

    fn direction(&mut self) -> [f64; 3] {
        let v = [self.symmetric(), self.symmetric(), self.symmetric()];
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        v.map(|x| x / n)
    }

    /// A rotation by `angle` about a random axis.
    fn rotation(&mut self, angle: f64) -> Vec<f64> {
        exp_half(self.direction().map(|x| x * angle)).to_vec()
    }

    fn vector(&mut self) -> Vec<f64> {
        (0..3).map(|_| 2.0 * self.symmetric()).collect()
    }
}

/// The regimes of a case: named argument lists, each with its step.
fn regimes(c: &Case, rng: &mut Draw, random: usize) -> Vec<(String, Vec<Vec<f64>>, Step)> {
    let mut out = Vec::new();
    let draw = |rng: &mut Draw, quat: &mut dyn FnMut(&mut Draw) -> Vec<f64>| -> Vec<Vec<f64>> {
        c.params
            .iter()
            .map(|k| match k {
                Kind::Q => quat(rng),
                Kind::V => rng.vector(),
                Kind::S => vec![rng.unit()],
            })
            .collect()
    };
    out.push((
        "the identity".into(),
        draw(rng, &mut |_| vec![1.0, 0.0, 0.0, 0.0]),
        WIDE,
    ));
    out.push((
        "the identity negated".into(),
        draw(rng, &mut |_| vec![-1.0, 0.0, 0.0, 0.0]),
        WIDE,
    ));
    for _ in 0..random {
        let a = draw(rng, &mut |r| {
            let angle = 1e-8 * (0.5 + r.unit());
            r.rotation(angle)
        });
        out.push(("1e-8 from the identity".into(), a, WIDE));
        let a = draw(rng, &mut |r| r.unit_quat());
        out.push(("random".into(), a, WIDE));
        let a = draw(rng, &mut |r| {
            let angle = std::f64::consts::PI - 1e-6 * (1.0 + r.unit());
            r.rotation(angle)
        });
        out.push(("within 1e-6 of a half turn".into(), a, NARROW));
    }
    out
}

/// The singular arguments of each function.
fn singular(c: &Case, rng: &mut Draw) -> Vec<(String, Vec<Vec<f64>>, Step)> {
    let mut out = Vec::new();
    match c.name {
        "from_rotation_vector_with_jacobian" => {
            for n in [0.0, 1e-300, 1e-20, 1e-10, 1e-4, 2.0 - 1e-12, 2.0 + 1e-12] {
                let phi = rng.direction().map(|x| x * n).to_vec();
                out.push((format!("|φ| = {n:e}"), vec![phi], WIDE));
            }
        }
        "step_with_jacobians" => {
            for h in [0.0, 0.01, 1.0] {
                out.push((
                    format!("ω = 0, h = {h}"),
                    vec![rng.unit_quat(), vec![0.0; 3], vec![h]],
                    WIDE,
                ));
            }
            let tiny = rng.direction().map(|x| x * 1e-12).to_vec();
            out.push((
                "|ω| = 1e-12".into(),
                vec![rng.unit_quat(), tiny, vec![0.1]],
                WIDE,
            ));
        }
        "slerp_shortest_with_jacobians" => {
            for lambda in [0.0, 0.3, 1.0] {
                let q = rng.unit_quat();
                let neg: Vec<f64> = q.iter().map(|x| -x).collect();
                let near: Vec<f64> = qmul(
                    [q[0], q[1], q[2], q[3]],
                    exp_half(rng.direction().map(|x| x * 1e-9)),
                )
                .to_vec();
                for (what, q2) in [("q₂ = q₁", q.clone()), ("q₂ = -q₁", neg), ("q₂ ≈ q₁", near)]
                {
                    out.push((
                        format!("{what}, λ = {lambda}"),
                        vec![q.clone(), q2, vec![lambda]],
                        WIDE,
                    ));
                }
                let other = rng.unit_quat();
                out.push((format!("λ = {lambda}"), vec![q, other, vec![lambda]], WIDE));
            }
        }
        _ => {}
    }
    out
}

/// The functions with Jacobians of implementation `A`, adapted to mathematical order: the
/// arguments stored in A's layout and rounded to its scalar type, the results read back.
pub fn cases<A: Api>() -> Vec<Case> {
    fn q<A: Api>(x: &[f64]) -> code::Q {
        code::store::<A>([x[0], x[1], x[2], x[3]])
    }
    fn uq<A: Api>(y: code::Q) -> Vec<f64> {
        code::math::<A>(&y).to_vec()
    }
    fn v<A: Api>(x: &[f64]) -> code::V {
        [x[0], x[1], x[2]].map(A::round)
    }
    fn s<A: Api>(x: &[f64]) -> f64 {
        A::round(x[0])
    }
    fn um(m: code::M3) -> Vec<f64> {
        m.iter().flatten().copied().collect()
    }
    use Kind::*;
    vec![
        Case {
            name: "mul_with_jacobians",
            params: vec![Q, Q],
            ret: Q,
            by: vec![0, 1],
            value: Box::new(|a| uq::<A>(A::mul(q::<A>(&a[0]), q::<A>(&a[1])))),
            with: Box::new(|a| {
                let (y, ja, jb) = A::mul_with_jacobians(q::<A>(&a[0]), q::<A>(&a[1]));
                (uq::<A>(y), vec![um(ja), um(jb)])
            }),
        },
        Case {
            name: "unit_inverse_with_jacobian",
            params: vec![Q],
            ret: Q,
            by: vec![0],
            value: Box::new(|a| uq::<A>(A::unit_inverse(q::<A>(&a[0])))),
            with: Box::new(|a| {
                let (y, j) = A::unit_inverse_with_jacobian(q::<A>(&a[0]));
                (uq::<A>(y), vec![um(j)])
            }),
        },
        Case {
            name: "rotate_with_jacobians",
            params: vec![Q, V],
            ret: V,
            by: vec![0, 1],
            value: Box::new(|a| A::rotate(q::<A>(&a[0]), v::<A>(&a[1])).to_vec()),
            with: Box::new(|a| {
                let (y, jq, jp) = A::rotate_with_jacobians(q::<A>(&a[0]), v::<A>(&a[1]));
                (y.to_vec(), vec![um(jq), um(jp)])
            }),
        },
        Case {
            name: "rotate_inverse_with_jacobians",
            params: vec![Q, V],
            ret: V,
            by: vec![0, 1],
            value: Box::new(|a| A::rotate_inverse(q::<A>(&a[0]), v::<A>(&a[1])).to_vec()),
            with: Box::new(|a| {
                let (y, jq, jp) = A::rotate_inverse_with_jacobians(q::<A>(&a[0]), v::<A>(&a[1]));
                (y.to_vec(), vec![um(jq), um(jp)])
            }),
        },
        Case {
            name: "from_rotation_vector_with_jacobian",
            params: vec![V],
            ret: Q,
            by: vec![0],
            value: Box::new(|a| uq::<A>(A::from_rotation_vector(v::<A>(&a[0])))),
            with: Box::new(|a| {
                let (y, j) = A::from_rotation_vector_with_jacobian(v::<A>(&a[0]));
                (uq::<A>(y), vec![um(j)])
            }),
        },
        Case {
            name: "to_rotation_vector_with_jacobian",
            params: vec![Q],
            ret: V,
            by: vec![0],
            value: Box::new(|a| A::to_rotation_vector(q::<A>(&a[0])).to_vec()),
            with: Box::new(|a| {
                let (y, j) = A::to_rotation_vector_with_jacobian(q::<A>(&a[0]));
                (y.to_vec(), vec![um(j)])
            }),
        },
        Case {
            name: "step_with_jacobians",
            params: vec![Q, V, S],
            ret: Q,
            by: vec![0, 1],
            value: Box::new(|a| uq::<A>(A::step(q::<A>(&a[0]), v::<A>(&a[1]), s::<A>(&a[2])))),
            with: Box::new(|a| {
                let (y, jq, jw) =
                    A::step_with_jacobians(q::<A>(&a[0]), v::<A>(&a[1]), s::<A>(&a[2]));
                (uq::<A>(y), vec![um(jq), um(jw)])
            }),
        },
        Case {
            name: "slerp_shortest_with_jacobians",
            params: vec![Q, Q, S],
            ret: Q,
            by: vec![0, 1, 2],
            value: Box::new(|a| {
                uq::<A>(A::slerp_shortest(
                    q::<A>(&a[0]),
                    q::<A>(&a[1]),
                    s::<A>(&a[2]),
                ))
            }),
            with: Box::new(|a| {
                let (y, j1, j2, jl) =
                    A::slerp_shortest_with_jacobians(q::<A>(&a[0]), q::<A>(&a[1]), s::<A>(&a[2]));
                (uq::<A>(y), vec![um(j1), um(j2), jl.to_vec()])
            }),
        },
    ]
}

/// The cases of the four modules, `(layout, scalar, cases)`.
pub fn modules() -> Vec<(Layout, Scalar, Vec<Case>)> {
    vec![
        (Layout::Sv, Scalar::F64, cases::<SvF64>()),
        (Layout::Sv, Scalar::F32, cases::<SvF32>()),
        (Layout::Vs, Scalar::F64, cases::<VsF64>()),
        (Layout::Vs, Scalar::F32, cases::<VsF32>()),
    ]
}

/// Every regime's arguments for case `c`, with `random` draws of each random regime.
pub fn arguments(c: &Case, seed: u64, random: usize) -> Vec<(String, Vec<Vec<f64>>, Step)> {
    let mut rng = Draw(Rng::new(seed));
    let mut all = regimes(c, &mut rng, random);
    all.extend(singular(c, &mut rng));
    all
}

/// The tolerance of f32 against f64, relative to 1 + |J|: 2^7 ε of f32 (1.5e-5). Each entry is a
/// sum of a few dozen rounded operations on components of magnitude at most 1, whose rounding
/// errors add (at most ~50 ε of f32) and which the f64 reference does not share; the factor 2.5
/// above that covers the conditioning of the angle functions on the arcs.
pub const F32_TOLERANCE: f64 = 128.0 * f32::EPSILON as f64;

/// The row of the table a function with Jacobians belongs to: that of its entry.
fn row(name: &str) -> u32 {
    let base = name
        .strip_suffix("_with_jacobians")
        .or_else(|| name.strip_suffix("_with_jacobian"))
        .unwrap_or(name);
    quatspec_core::project_spec()
        .ok()
        .and_then(|s| s.entry(base).and_then(|e| e.row))
        .unwrap_or(0)
}

fn counterexample(
    c: &Case,
    layout: Layout,
    args: &[Vec<f64>],
    lhs: Vec<f64>,
    rhs: Vec<f64>,
) -> Counterexample {
    let names = ["a", "b", "c"];
    Counterexample {
        inputs: args
            .iter()
            .zip(&c.params)
            .enumerate()
            .map(|(i, (a, k))| Input {
                name: names.get(i).unwrap_or(&"x").to_string(),
                ty: match k {
                    Kind::Q => Type::Quat,
                    Kind::V => Type::Vec3,
                    Kind::S => Type::Scalar,
                },
                values: match k {
                    Kind::Q => (0..4).map(|s| a[layout.index_map()[s]]).collect(),
                    _ => a.clone(),
                },
            })
            .collect(),
        lhs,
        rhs,
    }
}

/// The checks of one module's cases: each function's Jacobians against the differences (f64)
/// or against `reference`, the f64 module's cases of the same layout (f32).
pub fn checks_of(
    layout: Layout,
    scalar: Scalar,
    cases: &[Case],
    reference: Option<&[Case]>,
    opts: &Options,
) -> Vec<Check> {
    let random = (opts.cases / 100).max(8);
    let mut out = Vec::new();
    for (k, c) in cases.iter().enumerate() {
        let (mut n, mut failures, mut worst) = (0, 0, 0.0f64);
        let mut cex = None;
        let mut first: Option<String> = None;
        let all = arguments(c, opts.seed ^ (k as u64 + 1), random);
        // A function the implementation left out: the check says nothing of it.
        code::take_missing_calls();
        let _ = ((c.value)(&all[0].1), (c.with)(&all[0].1));
        let missing = code::take_missing_calls();
        let cases = all.len();
        let regimes = if missing.is_empty() { all } else { Vec::new() };
        for (regime, args, step) in regimes {
            n += 1;
            let (value, jacs) = (c.with)(&args);
            let miss = match reference {
                None => {
                    let plain = (c.value)(&args);
                    let same = match c.name {
                        // R(q) p, within 30 ε ‖p‖ of rotate (`rotation_matrix_rotates`).
                        "rotate_with_jacobians" => {
                            let p = args[1].iter().map(|x| x * x).sum::<f64>().sqrt();
                            let bound = 30.0 * f64::EPSILON * p;
                            value
                                .iter()
                                .zip(&plain)
                                .all(|(a, b)| (a - b).abs() <= bound)
                        }
                        _ => value
                            .iter()
                            .zip(&plain)
                            .all(|(a, b)| a.to_bits() == b.to_bits()),
                    };
                    if !same {
                        Some((
                            format!("{regime}: the value is not the plain function's"),
                            value,
                            plain,
                        ))
                    } else {
                        match differences(c, &args, &jacs, step) {
                            Ok(e) => {
                                worst = worst.max(e);
                                None
                            }
                            Err(m) => Some((format!("{regime}: {m}"), jacs.concat(), Vec::new())),
                        }
                    }
                }
                Some(r) => {
                    // The arguments as f32 holds them, so that both see the same inputs.
                    let args: Vec<Vec<f64>> = args
                        .iter()
                        .map(|x| x.iter().map(|v| *v as f32 as f64).collect())
                        .collect();
                    let (_, j32) = (c.with)(&args);
                    let (_, j64) = (r[k].with)(&args);
                    let (a, b) = (j32.concat(), j64.concat());
                    let e = a
                        .iter()
                        .zip(&b)
                        .map(|(x, y)| (x - y).abs() / (1.0 + y.abs()))
                        .fold(
                            0.0f64,
                            |m, e| if e.is_nan() { f64::INFINITY } else { m.max(e) },
                        );
                    worst = worst.max(e);
                    (e > F32_TOLERANCE).then(|| (format!("{regime}: f32 against f64"), a, b))
                }
            };
            if let Some((what, lhs, rhs)) = miss {
                failures += 1;
                if cex.is_none() {
                    first = Some(what);
                    cex = Some(counterexample(c, layout, &args, lhs, rhs));
                }
            }
        }
        let claim = match reference {
            None => format!(
                "{}: its value is the plain function's and every Jacobian agrees with central \
                 differences on the manifold (the identity, ±, 1e-8 from it, random, near half \
                 turns, the singular arguments){}",
                c.name,
                first
                    .map(|f| format!("; first miss: {f}"))
                    .unwrap_or_default()
            ),
            Some(_) => format!(
                "{}: the f32 Jacobians agree with the f64 ones within 2^7 ε{}",
                c.name,
                first
                    .map(|f| format!("; first miss: {f}"))
                    .unwrap_or_default()
            ),
        };
        out.push(Check {
            row: row(c.name),
            layout,
            scalar,
            subject: Subject::Code,
            name: c.name.to_string(),
            accuracy: false,
            claim,
            status: if !missing.is_empty() {
                Status::NotApplicable
            } else if failures == 0 {
                Status::Passed
            } else {
                Status::Failed
            },
            cases,
            undefined: cases - n,
            failures,
            max_error: worst,
            tolerance: match reference {
                None => NARROW.tol,
                Some(_) => F32_TOLERANCE,
            },
            counterexample: cex,
            holds_when: None,
            missing: missing.into_iter().map(String::from).collect(),
        });
    }
    out
}

/// The checks of implementation `A`: in f64 against the differences, in f32 against the
/// Jacobians of the generated f64 module (which do not depend on the layout). A function `A`
/// leaves out gives a check that is not applicable.
pub fn checks_for<A: Api>(opts: &Options) -> Vec<Check> {
    let reference = (A::SCALAR == Scalar::F32).then(cases::<SvF64>);
    checks_of(
        A::LAYOUT,
        A::SCALAR,
        &cases::<A>(),
        reference.as_deref(),
        opts,
    )
}

/// The checks of the four modules.
pub fn checks(opts: &Options) -> Vec<Check> {
    let mut out = checks_for::<SvF64>(opts);
    out.extend(checks_for::<SvF32>(opts));
    out.extend(checks_for::<VsF64>(opts));
    out.extend(checks_for::<VsF32>(opts));
    out
}
