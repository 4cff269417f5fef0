//! Reference tests: the `f32` functions of both layouts against glam's `Quat` (SIMD on x86_64),
//! `Vec3` and `Mat3`, and, since the macro makes it free, the `f64` functions against `DQuat`,
//! `DVec3` and `DMat3`.
//!
//! Inputs: deterministic random cases (splitmix64, fixed seeds) plus hard cases (identity, near
//! identity, exact half turns, angles near π, tiny and zero rotation vectors, q2 = ±q1). Unit
//! quaternions are made in f64 and rounded to the scalar type, so |q|² - 1 is of the order of
//! the unit roundoff; where a check depends on |q| = 1, this deviation (`dev`) is measured per
//! case and added to the bound.
//!
//! # Tolerances
//!
//! Each bound is a first-order rounding-error bound: with u = EPS/2 the unit roundoff of the
//! scalar type, every rounded operation adds at most u times the size of its result; an inner
//! product of n terms is within n u Σ|terms| (Higham's γ_n). The bound on |ours - glam| is the
//! sum of the two implementations' bounds. Per function (u = EPS/2, sizes for unit inputs):
//!
//! | function | bound (per component) | reason |
//! |---|---|---|
//! | conjugate, unit_inverse | 0 | negation is exact (glam's `inverse` is the conjugate) |
//! | from_axis_angle | 2 EPS | the same formula: sin/cos within 1 ulp (<= u) and one product, each side |
//! | mul, dot, norm_squared | 4 EPS |a||b| | inner products of 4 terms, γ_4 Σ|terms| <= 4u |a||b| each side |
//! | norm | 3 EPS |q| | γ_4 under a square root (2u) plus the root (u), each side |
//! | normalize | 4.5 EPS | glam: norm (3u) and a division (u); ours q (1/|q|): norm, reciprocal and product, 5u (q / |q| would be 4u) |
//! | inverse, unit q | 2.5 EPS + dev | glam gives q*; ours q*/|q|² with |q|² = 1 + dev within γ_4 (4u), and a division (u) |
//! | inverse, any q | 5 EPS / |q| | against glam's q* / |q|²: 4u + u each side |
//! | to_rotation_matrix | 5 EPS | the same formula; diagonal 1 - (2y² + 2z²): 5u each side, off-diagonal 2u |
//! | from_rotation_matrix | 8.5 EPS | exact rotation matrices; ours 8.5u (glam's choice of arm, with s made nonnegative), DirectXMath (glam) 8u |
//! | rotate, rotate_inverse | (15.5 EPS + dev) |p| | see `rotate_bound` |
//! | from_rotation_vector | (5.5 + 1.5 |phi|) EPS | see `from_rotation_vector_bound` |
//! | to_rotation_vector | 6.5 EPS |phi| | see `to_rotation_vector_matches_glam_to_scaled_axis` |
//! | slerp_shortest | 24 EPS + 2.5 dev | see `slerp_bound` |
//!
//! These bounds are worst cases; typical errors are a fraction of them. Any wrong sign, term or
//! index gives differences of order 1, far above every bound.

use glam::{DMat3, DQuat, DVec3, Mat3, Quat, Vec3};
use std::f64::consts::PI;

/// Random cases per check.
const N: usize = 2000;

// ---------------------------------------------------------------------------------------------
// Deterministic random numbers (`common::Rng`, splitmix64) and this file's samplers.

mod common;
use common::Rng;

impl Rng {
    /// Uniform on the unit sphere S².
    fn unit_vec3(&mut self) -> [f64; 3] {
        loop {
            let v = [
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            ];
            let n2 = dot3(v, v);
            if n2 > 1e-4 && n2 <= 1.0 {
                let n = n2.sqrt();
                return v.map(|x| x / n);
            }
        }
    }

    /// Uniform on S³, as (s, x, y, z).
    fn unit_quat(&mut self) -> [f64; 4] {
        loop {
            let q = [
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            ];
            let n2 = dot4(q, q);
            if n2 > 1e-4 && n2 <= 1.0 {
                let n = n2.sqrt();
                return q.map(|x| x / n);
            }
        }
    }
}

fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn dot4(a: [f64; 4], b: [f64; 4]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

fn norm3(a: [f64; 3]) -> f64 {
    dot3(a, a).sqrt()
}

fn norm4(a: [f64; 4]) -> f64 {
    dot4(a, a).sqrt()
}

fn neg4(a: [f64; 4]) -> [f64; 4] {
    a.map(|x| -x)
}

/// (s, x, y, z) of the rotation by `angle` about the unit `axis`, in f64.
fn axis_angle(axis: [f64; 3], angle: f64) -> [f64; 4] {
    let (s, c) = (0.5 * angle).sin_cos();
    [c, axis[0] * s, axis[1] * s, axis[2] * s]
}

/// Hamilton product of (s, x, y, z) integer quaternions.
fn imul(a: [i64; 4], b: [i64; 4]) -> [i64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] + a[2] * b[0] + a[3] * b[1] - a[1] * b[3],
        a[0] * b[3] + a[3] * b[0] + a[1] * b[2] - a[2] * b[1],
    ]
}

/// An exactly representable rotation matrix and its quaternion: n is a product of `k` random
/// integer quaternions of the form ±1 ± 1 on two of the four parts (|.|² = 2), so |n|² = 2^k,
/// q = n / 2^(k/2) and R(q) has entries (integer < 2^(k+1)) / 2^k, exact in f32 and f64 for
/// k <= 22. For even k, q is exact too (and the square roots in the conversions are exact);
/// for odd k, q = n / (2^((k-1)/2) √2) is irrational and its f64 value here is within 2 f64
/// roundings.
fn exact_rotation(rng: &mut Rng, k: u32) -> ([f64; 4], [[f64; 3]; 3]) {
    let mut n = [1i64, 0, 0, 0];
    for _ in 0..k {
        let pairs = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];
        let (i, j) = pairs[(rng.next_u64() % 6) as usize];
        let bits = rng.next_u64();
        let mut f = [0i64; 4];
        f[i] = if bits & 1 == 0 { 1 } else { -1 };
        f[j] = if bits & 2 == 0 { 1 } else { -1 };
        n = imul(n, f);
    }
    let big = 1i64 << k;
    assert_eq!(n.iter().map(|x| x * x).sum::<i64>(), big);
    let [s, x, y, z] = n;
    let e = |num: i64| num as f64 / big as f64;
    let m = [
        [
            e(big - 2 * (y * y + z * z)),
            e(2 * (x * y - s * z)),
            e(2 * (x * z + s * y)),
        ],
        [
            e(2 * (x * y + s * z)),
            e(big - 2 * (x * x + z * z)),
            e(2 * (y * z - s * x)),
        ],
        [
            e(2 * (x * z - s * y)),
            e(2 * (y * z + s * x)),
            e(big - 2 * (x * x + y * y)),
        ],
    ];
    let scale = if k % 2 == 0 {
        1.0 / (1i64 << (k / 2)) as f64
    } else {
        std::f64::consts::FRAC_1_SQRT_2 / (1i64 << (k / 2)) as f64
    };
    (n.map(|c| c as f64 * scale), m)
}

/// The hard unit quaternions, (s, x, y, z) in f64: identity, near identity, exact half turns
/// about coordinate and random axes, angles near π on both sides, and the negatives of all.
fn hard_unit_quats() -> Vec<[f64; 4]> {
    let mut rng = Rng::new(0x6a1a_3a11);
    let s3 = 1.0 / 3f64.sqrt();
    let mut axes = vec![
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
        [s3, s3, s3],
    ];
    for _ in 0..4 {
        axes.push(rng.unit_vec3());
    }
    let angles = [
        0.0,
        1e-8,
        -1e-8,
        1e-12,
        1e-4,
        0.5,
        PI / 2.0,
        PI - 1e-3,
        PI - 1e-6,
        PI,
        PI + 1e-6,
        -PI,
        2.0 * PI - 1e-4,
    ];
    let mut out = Vec::new();
    for &a in &axes {
        for &t in &angles {
            out.push(axis_angle(a, t));
        }
        out.push([0.0, a[0], a[1], a[2]]); // exact half turn, s = 0
    }
    let negs: Vec<_> = out.iter().map(|q| neg4(*q)).collect();
    out.extend(negs);
    out
}

fn unit_cases(seed: u64) -> Vec<[f64; 4]> {
    let mut rng = Rng::new(seed);
    let mut v = hard_unit_quats();
    v.extend((0..N).map(|_| rng.unit_quat()));
    v
}

/// Non-unit quaternions with norms log-uniform in [lo, hi).
fn general_cases(seed: u64, lo: f64, hi: f64) -> Vec<[f64; 4]> {
    let mut rng = Rng::new(seed);
    (0..N)
        .map(|_| {
            let m = rng.log_range(lo, hi);
            rng.unit_quat().map(|x| x * m)
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Layouts and scalars.

#[derive(Clone, Copy)]
struct Layout {
    s: usize,
    v: [usize; 3],
}

/// `[s, x, y, z]`
const SV: Layout = Layout { s: 0, v: [1, 2, 3] };
/// `[x, y, z, s]`
const VS: Layout = Layout { s: 3, v: [0, 1, 2] };

/// The scalar types under test; conversions to and from f64 (to f64 is exact).
trait Scalar: Copy {
    fn of(x: f64) -> Self;
    fn f(self) -> f64;
}

impl Scalar for f32 {
    fn of(x: f64) -> Self {
        x as f32
    }
    fn f(self) -> f64 {
        self as f64
    }
}

impl Scalar for f64 {
    fn of(x: f64) -> Self {
        x
    }
    fn f(self) -> f64 {
        self
    }
}

// ---------------------------------------------------------------------------------------------
// Comparisons, in f64 (exact for both scalar types): max abs componentwise difference, with NaN
// and inf counted as infinite.

fn diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let d = (x - y).abs();
            if d.is_finite() {
                d
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max)
}

#[track_caller]
fn check(what: &str, got: &[f64], want: &[f64], tol: f64, eps: f64, input: &dyn Fn() -> String) {
    let d = diff(got, want);
    assert!(
        d <= tol,
        "{what}: max |got - want| = {d:e} = {:.2} EPS > bound {tol:e} = {:.2} EPS\n  input: {}\n  got:  {got:?}\n  want: {want:?}",
        d / eps,
        tol / eps,
        input()
    );
}

/// Up to the sign of the quaternion (q and -q are the same rotation).
#[track_caller]
fn check_pm(
    what: &str,
    got: &[f64; 4],
    want: &[f64; 4],
    tol: f64,
    eps: f64,
    input: &dyn Fn() -> String,
) {
    let d = diff(got, want).min(diff(got, &neg4(*want)));
    assert!(
        d <= tol,
        "{what}: max |got - (±want)| = {d:e} = {:.2} EPS > bound {tol:e} = {:.2} EPS\n  input: {}\n  got:  {got:?}\n  want: {want:?}",
        d / eps,
        tol / eps,
        input()
    );
}

// ---------------------------------------------------------------------------------------------
// The checks, instantiated per layout and scalar type.

macro_rules! glam_suite {
    ($name:ident, $layout:ident, $t:ident, $Q:ident, $V:ident, $M:ident, $L:expr) => {
        mod $name {
            use super::*;
            use quatspec::$layout::$t as qs;

            type T = $t;
            const L: Layout = $L;
            /// The scalar's machine epsilon (2u), as f64.
            const EPS: f64 = <$t>::EPSILON as f64;

            /// (s, x, y, z) in f64 -> stored quaternion, rounded to T.
            fn store(c: [f64; 4]) -> [T; 4] {
                let mut a = [T::of(0.0); 4];
                a[L.s] = T::of(c[0]);
                for k in 0..3 {
                    a[L.v[k]] = T::of(c[k + 1]);
                }
                a
            }

            /// Stored quaternion -> (s, x, y, z) in f64 (exact).
            fn canon(q: [T; 4]) -> [f64; 4] {
                [q[L.s].f(), q[L.v[0]].f(), q[L.v[1]].f(), q[L.v[2]].f()]
            }

            fn to_g(q: [T; 4]) -> $Q {
                $Q::from_xyzw(q[L.v[0]], q[L.v[1]], q[L.v[2]], q[L.s])
            }

            /// glam quaternion -> (s, x, y, z) in f64.
            fn from_g(g: $Q) -> [f64; 4] {
                [g.w.f(), g.x.f(), g.y.f(), g.z.f()]
            }

            fn v3(a: [T; 3]) -> $V {
                $V::new(a[0], a[1], a[2])
            }

            fn f3(a: [T; 3]) -> [f64; 3] {
                a.map(|x| x.f())
            }

            fn gv(v: $V) -> [f64; 3] {
                [v.x.f(), v.y.f(), v.z.f()]
            }

            fn t3(a: [f64; 3]) -> [T; 3] {
                a.map(T::of)
            }

            /// Our row-major m[i][j] as a glam (column-major) matrix: m[i][j] == col(j)[i].
            fn to_gm(m: [[T; 3]; 3]) -> $M {
                $M::from_cols(
                    $V::new(m[0][0], m[1][0], m[2][0]),
                    $V::new(m[0][1], m[1][1], m[2][1]),
                    $V::new(m[0][2], m[1][2], m[2][2]),
                )
            }

            /// | |q|² - 1 | of a stored quaternion, in f64 (plus 4 f64 roundings of that sum).
            fn dev(q: [T; 4]) -> f64 {
                let c = canon(q);
                (dot4(c, c) - 1.0).abs() + 4.0 * f64::EPSILON
            }

            fn units(seed: u64) -> Vec<[T; 4]> {
                unit_cases(seed).into_iter().map(store).collect()
            }

            fn generals(seed: u64, lo: f64, hi: f64) -> Vec<[T; 4]> {
                general_cases(seed, lo, hi).into_iter().map(store).collect()
            }

            #[test]
            fn mul_matches_glam() {
                let us = units(1);
                let mut pairs: Vec<([T; 4], [T; 4])> =
                    us.iter().enumerate().map(|(i, a)| (*a, us[(i * 7 + 3) % us.len()])).collect();
                let gs = generals(2, 0.1, 10.0);
                pairs.extend(gs.iter().zip(gs.iter().rev()).map(|(a, b)| (*a, *b)));
                for (a, b) in pairs {
                    let want = from_g(to_g(a) * to_g(b));
                    // γ_4 bound on each side: 4 EPS |a||b|.
                    let tol = 4.0 * EPS * norm4(canon(a)) * norm4(canon(b));
                    check("mul", &canon(qs::mul(a, b)), &want, tol, EPS, &|| format!("a = {a:?}, b = {b:?}"));
                }
            }

            #[test]
            fn dot_norm_norm_squared_match_glam() {
                let gs = generals(3, 0.1, 10.0);
                for (a, b) in gs.iter().zip(gs.iter().rev()) {
                    let (a, b) = (*a, *b);
                    let (na, nb) = (norm4(canon(a)), norm4(canon(b)));
                    let (ga, gb) = (to_g(a), to_g(b));
                    let inp = || format!("a = {a:?}, b = {b:?}");
                    check("dot", &[qs::dot(a, b).f()], &[ga.dot(gb).f()], 4.0 * EPS * na * nb, EPS, &inp);
                    check("norm", &[qs::norm(a).f()], &[ga.length().f()], 3.0 * EPS * na, EPS, &inp);
                    check("norm_squared", &[qs::norm_squared(a).f()], &[ga.length_squared().f()], 4.0 * EPS * na * na, EPS, &inp);
                }
            }

            #[test]
            fn normalize_matches_glam() {
                for q in generals(4, 1e-3, 1e3) {
                    let want = from_g(to_g(q).normalize());
                    check("normalize", &canon(qs::normalize(q)), &want, 4.5 * EPS, EPS, &|| format!("q = {q:?}"));
                }
            }

            #[test]
            fn conjugate_and_inverse_match_glam() {
                for q in units(5) {
                    let inp = || format!("q = {q:?}");
                    let g = to_g(q);
                    check("conjugate", &canon(qs::conjugate(q)), &from_g(g.conjugate()), 0.0, EPS, &inp);
                    // glam's inverse is the conjugate (it assumes a unit q).
                    check("unit_inverse", &canon(qs::unit_inverse(q)), &from_g(g.inverse()), 0.0, EPS, &inp);
                    check("inverse (unit q)", &canon(qs::inverse(q)), &from_g(g.inverse()), 2.5 * EPS + dev(q), EPS, &inp);
                }
                for q in generals(6, 0.1, 10.0) {
                    let g = to_g(q);
                    let want = from_g(g.conjugate() / g.length_squared());
                    // |q⁻¹| = 1/|q|: the bound scales with it.
                    let tol = 5.0 * EPS / norm4(canon(q));
                    check("inverse", &canon(qs::inverse(q)), &want, tol, EPS, &|| format!("q = {q:?}"));
                }
            }

            /// rotate against glam's mul_vec3, for |p| = 1, per component (u = EPS/2):
            /// ours, p + 2s (v × p) + 2 v × (v × p): the cross products are within 2u|v|,
            /// the 2s term within 6u|s||v|, the double cross within 9.7u|v|², the two sums
            /// within 2u + 2u|s||v|: at most 13.1u over s² + |v|² = 1.
            /// glam, p (s² - |v|²) + 2 v (p·v) + 2 s (v × p): (3|v|² + s² + 2)u, 8u|v|², 6u|s||v|
            /// and 2u + 2u|v|²: at most 17.7u. Sum 30.8u = 15.4 EPS. For |q|² = 1 + dev the two
            /// formulas differ by dev·p exactly.
            fn rotate_bound(q: [T; 4], p: [T; 3]) -> f64 {
                (15.5 * EPS + dev(q)) * norm3(f3(p))
            }

            #[test]
            fn rotate_and_rotate_inverse_match_glam() {
                let mut rng = Rng::new(7);
                for q in units(8) {
                    let g = to_g(q);
                    let p_rand = rng.unit_vec3().map(|x| x * rng.range(0.0, 10.0));
                    for p in [t3(p_rand), t3(rng.unit_vec3()), t3([1.0, 0.0, 0.0]), t3([0.0; 3])] {
                        let inp = || format!("q = {q:?}, p = {p:?}");
                        let tol = rotate_bound(q, p);
                        check("rotate", &f3(qs::rotate(q, p)), &gv(g.mul_vec3(v3(p))), tol, EPS, &inp);
                        check("rotate_inverse", &f3(qs::rotate_inverse(q, p)), &gv(g.inverse().mul_vec3(v3(p))), tol, EPS, &inp);
                    }
                }
            }

            #[test]
            fn to_rotation_matrix_matches_glam() {
                for q in units(9) {
                    let m = qs::to_rotation_matrix(q);
                    let gm = $M::from_quat(to_g(q));
                    let got: Vec<f64> = m.iter().flatten().map(|x| x.f()).collect();
                    let want: Vec<f64> = (0..3).flat_map(|i| (0..3).map(move |j| gm.col(j)[i].f())).collect();
                    // The same formula both sides: 5u on the diagonal, 2u off it, each side.
                    check("to_rotation_matrix", &got, &want, 5.0 * EPS, EPS, &|| format!("q = {q:?}"));
                }
            }

            #[test]
            fn from_rotation_matrix_matches_glam() {
                let mut rng = Rng::new(10);
                let mut cases: Vec<([f64; 4], [[f64; 3]; 3])> =
                    (0..N).map(|i| exact_rotation(&mut rng, 20 + (i % 2) as u32)).collect();
                // Identity, half turns about the axes, thirds of a turn.
                for q in [
                    [1.0, 0.0, 0.0, 0.0],
                    [0.0, 1.0, 0.0, 0.0],
                    [0.0, 0.0, 1.0, 0.0],
                    [0.0, 0.0, 0.0, 1.0],
                    [0.0, 0.0, -1.0, 0.0],
                    [0.5, 0.5, 0.5, 0.5],
                    [0.5, -0.5, 0.5, -0.5],
                ] {
                    let [s, x, y, z] = q;
                    let m = [
                        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - s * z), 2.0 * (x * z + s * y)],
                        [2.0 * (x * y + s * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - s * x)],
                        [2.0 * (x * z - s * y), 2.0 * (y * z + s * x), 1.0 - 2.0 * (x * x + y * y)],
                    ];
                    cases.push((q, m)); // exact: all parts are 0, ±1/2 or ±1
                }
                for (qe, me) in cases {
                    let m: [[T; 3]; 3] = me.map(|r| r.map(T::of));
                    let got = canon(qs::from_rotation_matrix(m));
                    let inp = || format!("m = {m:?} (the rotation of q = {qe:?})");
                    // Exact rotation matrices: ours is within 8.5u of ±q, glam
                    // (DirectXMath's XMQuaternionRotationMatrix) within 8u: 8.25 EPS together.
                    // Against q itself: 8.5u, and q's f64 value is within 2 f64 roundings.
                    let want = from_g($Q::from_mat3(&to_gm(m)));
                    check_pm("from_rotation_matrix vs glam", &got, &want, 8.5 * EPS, EPS, &inp);
                    check_pm("from_rotation_matrix vs exact q", &got, &qe, 4.25 * EPS + 2.0 * f64::EPSILON, EPS, &inp);
                    assert!(got[0] >= 0.0, "from_rotation_matrix: s < 0 (documented s >= 0): got {got:?}; {}", inp());
                }
            }

            #[test]
            fn from_axis_angle_matches_glam() {
                let mut rng = Rng::new(11);
                let mut cases: Vec<([T; 3], T)> =
                    (0..N).map(|_| (t3(rng.unit_vec3()), T::of(rng.range(-4.0 * PI, 4.0 * PI)))).collect();
                for &angle in &[0.0, 1e-12, 1e-8, PI, -PI, 2.0 * PI, 3.0 * PI] {
                    cases.push((t3([1.0, 0.0, 0.0]), T::of(angle)));
                    cases.push((t3(rng.unit_vec3()), T::of(angle)));
                }
                for (axis, angle) in cases {
                    let want = from_g($Q::from_axis_angle(v3(axis), angle));
                    // The same formula both sides: sin/cos within 1 ulp (<= u) and one product.
                    check("from_axis_angle", &canon(qs::from_axis_angle(axis, angle)), &want, 2.0 * EPS, EPS, &|| format!("axis = {axis:?}, angle = {angle:?}"));
                }
            }

            /// from_rotation_vector against glam's from_scaled_axis, with x = |phi|/2 computed
            /// within 2.5u relative on both sides (γ_3 under a root and the root), so cos and sin
            /// of it move by <= 2.5u x: scalar part (2.5x + 1)u each side; vector part, ours
            /// sinc(x) phi/2 within (1.1·2.5x + 4)u (|d sinc/dx| x <= 1.1 for x <= 5), glam's
            /// (phi/|phi|) sin(x) within (2.5x + 6.5)u. Sum <= (5.25x + 10.5)u
            /// = (1.31 |phi| + 5.25) EPS.
            fn from_rotation_vector_bound(phi: [T; 3]) -> f64 {
                (5.5 + 1.5 * norm3(f3(phi))) * EPS
            }

            #[test]
            fn from_rotation_vector_matches_glam_from_scaled_axis() {
                let mut rng = Rng::new(12);
                let mut cases: Vec<[T; 3]> =
                    (0..N).map(|_| t3(rng.unit_vec3().map(|x| x * 3.0 * PI * rng.unit()))).collect();
                for &m in &[0.0, 1e-30, 1e-20, 1e-12, 1e-8, 1e-4, PI, 2.0 * PI] {
                    cases.push(t3([m, 0.0, 0.0]));
                    cases.push(t3([0.0, 0.0, -m]));
                    cases.push(t3(rng.unit_vec3().map(|x| x * m)));
                }
                for phi in cases {
                    let want = from_g($Q::from_scaled_axis(v3(phi)));
                    let got = canon(qs::from_rotation_vector(phi));
                    check("from_rotation_vector", &got, &want, from_rotation_vector_bound(phi), EPS, &|| format!("phi = {phi:?}"));
                }
                let z = T::of(0.0);
                assert_eq!(canon(qs::from_rotation_vector([z; 3])), [1.0, 0.0, 0.0, 0.0], "from_rotation_vector(0) must be exactly the identity");
            }

            #[test]
            fn to_rotation_vector_matches_glam_to_scaled_axis() {
                for q in units(13) {
                    let c = canon(q);
                    let inp = || format!("q = {q:?}");
                    let got = f3(qs::to_rotation_vector(q));
                    // glam's to_axis_angle takes 2 atan2(|v|, s), in [0, 2π]; the documented
                    // rotation vector has |phi| <= π and is the same for q and -q: give glam the
                    // sign with s >= 0.
                    let g = if c[0] < 0.0 { -to_g(q) } else { to_g(q) };
                    let nv = norm3([c[1], c[2], c[3]]);
                    // Relative bound on both sides: |v| within 2.5u relative, atan2 within
                    // 1 ulp (2u), one division and one product (u each); the |v| error enters
                    // atan2(|v|, |s|)/|v| at most once (its log-derivative is in [-1, 0]):
                    // 6.5u each side, 6.5 EPS |phi| together.
                    let want = if nv >= 1e-8 {
                        gv(g.to_scaled_axis())
                    } else {
                        // glam returns 0 below |v| = 1e-8; there phi = 2 v/|s| up to a relative
                        // |v|²/3 (< 1e-16), with the sign of s.
                        let k = 2.0 / c[0].abs() * if c[0] < 0.0 { -1.0 } else { 1.0 };
                        [k * c[1], k * c[2], k * c[3]]
                    };
                    let tol = 6.5 * EPS * norm3(want);
                    if c[0] == 0.0 {
                        // Half turn: phi and -phi are the same rotation; glam's sign is +v.
                        let d = diff(&got, &want).min(diff(&got, &want.map(|x| -x)));
                        assert!(d <= tol, "to_rotation_vector (half turn): |got - (±want)| = {d:e} > {tol:e}; {}; got {got:?}, want ±{want:?}", inp());
                    } else {
                        check("to_rotation_vector", &got, &want, tol, EPS, &inp);
                    }
                    let n = norm3(got);
                    assert!(n <= PI * (1.0 + 4.0 * EPS), "to_rotation_vector: |phi| = {n:?} > π for {}", inp());
                    let qn = store(neg4(c));
                    assert_eq!(qs::to_rotation_vector(qn), qs::to_rotation_vector(q), "to_rotation_vector(-q) != to_rotation_vector(q) for {}", inp());
                }
            }

            /// slerp_shortest against glam's slerp (shortest path), λ in [0, 1], per component:
            /// ours, q1 (q1* q2)^λ: q1* q2 within 4u; the power is Lipschitz with constant
            /// <= π/2 on the short branch, so 12.6u from that, plus its own powf, atan2, sin, cos
            /// (1 ulp each) and a division and two products: 10u; the last product 4u: 27u.
            /// glam: θ = acos(q1·q2) (f32: a polynomial, 0.23 EPS off acos in exact arithmetic)
            /// moves the result by <= 0.5 per radian; sines within 3u (f32: a polynomial,
            /// 0.14 EPS off sin), their ratios within 7u, the weighted sum (weights <= √2 in
            /// total) within 2u: with θ's rounding about 20u. Sum about 47u: 24 EPS. For
            /// |q|² = 1 + dev the two results differ by at most 2.5 dev.
            fn slerp_bound(q1: [T; 4], q2: [T; 4]) -> f64 {
                24.0 * EPS + 2.5 * dev(q1).max(dev(q2))
            }

            #[test]
            fn slerp_shortest_matches_glam_slerp() {
                let mut rng = Rng::new(14);
                let us = units(15);
                let mut cases: Vec<([T; 4], [T; 4], T)> = us
                    .iter()
                    .enumerate()
                    .map(|(i, a)| (*a, us[(i * 11 + 5) % us.len()], T::of(rng.unit())))
                    .collect();
                // Close pairs (q2 = q1 exp(phi/2), small phi) and q2 = ±q1.
                for q1 in us.iter().step_by(8) {
                    let c1 = canon(*q1);
                    for &m in &[1e-8, 1e-6, 1e-4, 1e-2, 0.5] {
                        let a = rng.unit_vec3();
                        let r = axis_angle(a, m);
                        // q1 ⊗ r in f64, then rounded.
                        let q2 = [
                            c1[0] * r[0] - c1[1] * r[1] - c1[2] * r[2] - c1[3] * r[3],
                            c1[0] * r[1] + c1[1] * r[0] + c1[2] * r[3] - c1[3] * r[2],
                            c1[0] * r[2] + c1[2] * r[0] + c1[3] * r[1] - c1[1] * r[3],
                            c1[0] * r[3] + c1[3] * r[0] + c1[1] * r[2] - c1[2] * r[1],
                        ];
                        cases.push((*q1, store(q2), T::of(rng.unit())));
                        cases.push((*q1, store(neg4(q2)), T::of(rng.unit())));
                    }
                    for &t in &[0.0, 0.3, 0.5, 1.0] {
                        cases.push((*q1, *q1, T::of(t)));
                        cases.push((*q1, store(neg4(c1)), T::of(t)));
                    }
                }
                for (a, b, t) in cases {
                    let inp = || format!("q1 = {a:?}, q2 = {b:?}, lambda = {t:?}");
                    let got = canon(qs::slerp_shortest(a, b, t));
                    let want = from_g(to_g(a).slerp(to_g(b), t));
                    check("slerp_shortest", &got, &want, slerp_bound(a, b), EPS, &inp);
                }
            }
        }
    };
}

glam_suite!(sv_f32, sv, f32, Quat, Vec3, Mat3, SV);
glam_suite!(vs_f32, vs, f32, Quat, Vec3, Mat3, VS);
glam_suite!(sv_f64, sv, f64, DQuat, DVec3, DMat3, SV);
glam_suite!(vs_f64, vs, f64, DQuat, DVec3, DMat3, VS);
