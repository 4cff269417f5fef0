//! Reference tests: the `f64` functions of both layouts (`sv::f64`, `vs::f64`) against nalgebra.
//!
//! Every check compares a generated function with an independent computation in nalgebra
//! (`Quaternion`, `UnitQuaternion`, `Vector3`, `Matrix3`, `Rotation3`), on deterministic random
//! inputs (a splitmix64 generator, fixed seeds) plus the hard cases: near the identity (angles
//! 1e-8, 1e-12), exact half turns (s = 0, about random and coordinate axes), angles near π,
//! tiny and zero rotation vectors and angular velocities, q2 = ±q1 for slerp.
//!
//! Tolerance: `TOL` = 1e-14 absolute on unit-scale quantities (unit quaternions, unit-scale
//! vectors, rotation matrices). A double rounding is 1.1e-16, so 1e-14 leaves room for the
//! ~10-40 roundings in each of the two computations and still catches any wrong sign, index or
//! term. Where a result scales with its inputs the bound is scaled with it (said at each place).
//!
//! nalgebra has a few inaccurate spots of its own; a comparison is restricted (or replaced by a
//! nalgebra-built exact reference) only where nalgebra itself cannot reach 1e-14, and the reason is
//! given there:
//! * `Quaternion::ln` / `powf` use `acos(s / |q|)`: error ≈ eps·|q|/|v|, so they are compared
//!   only for |v|/|q| >= 0.1.
//! * `Quaternion::exp` returns the identity for |v| <= eps, whatever the scalar part.
//! * `Unit::try_slerp` computes sin(θ) as sqrt(1 - c²): error ≈ eps/(1 - c²), so it is compared
//!   only for |q1·q2| <= 0.95.
//!
//! Both layouts run the same checks: the macro `layout_suite!` instantiates them for `sv` and for
//! `vs`, with `Layout` permuting between the storage order and nalgebra's quaternion.

use nalgebra::{Matrix3, Quaternion, Rotation3, Unit, UnitQuaternion, Vector3, Vector4};
use std::f64::consts::PI;

/// Absolute bound on unit-scale quantities; see the module documentation.
const TOL: f64 = 1e-14;
/// Random cases per check.
const N: usize = 2000;

// ---------------------------------------------------------------------------------------------
// Deterministic random numbers (`common::Rng`, splitmix64) and this file's samplers.

mod common;
use common::Rng;

impl Rng {
    /// Uniform on the unit sphere S².
    fn unit_vec3(&mut self) -> Vector3<f64> {
        loop {
            let v = Vector3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let n2 = v.norm_squared();
            if n2 > 1e-4 && n2 <= 1.0 {
                return v / n2.sqrt();
            }
        }
    }

    /// Random direction, norm uniform in [0, max_norm).
    fn vec3(&mut self, max_norm: f64) -> Vector3<f64> {
        self.unit_vec3() * self.range(0.0, max_norm)
    }

    /// Uniform on S³ (unit quaternions, both signs of s).
    fn unit_quat(&mut self) -> UnitQuaternion<f64> {
        loop {
            let q = Quaternion::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let n2 = q.norm_squared();
            if n2 > 1e-4 && n2 <= 1.0 {
                return UnitQuaternion::new_normalize(q);
            }
        }
    }

    /// Random direction on S³, norm log-uniform in [min_norm, max_norm).
    fn quat(&mut self, min_norm: f64, max_norm: f64) -> Quaternion<f64> {
        self.unit_quat().into_inner() * self.log_range(min_norm, max_norm)
    }
}

// ---------------------------------------------------------------------------------------------
// Layouts: where s, x, y, z sit in the stored `[f64; 4]`.

#[derive(Clone, Copy)]
struct Layout {
    s: usize,
    v: [usize; 3],
}

/// `[s, x, y, z]`
const SV: Layout = Layout { s: 0, v: [1, 2, 3] };
/// `[x, y, z, s]`
const VS: Layout = Layout { s: 3, v: [0, 1, 2] };

impl Layout {
    fn to_na(self, q: [f64; 4]) -> Quaternion<f64> {
        Quaternion::new(q[self.s], q[self.v[0]], q[self.v[1]], q[self.v[2]])
    }

    fn store_na(self, q: &Quaternion<f64>) -> [f64; 4] {
        let mut a = [0.0; 4];
        a[self.s] = q.w;
        a[self.v[0]] = q.i;
        a[self.v[1]] = q.j;
        a[self.v[2]] = q.k;
        a
    }

    fn store_unit(self, q: &UnitQuaternion<f64>) -> [f64; 4] {
        self.store_na(q.quaternion())
    }

    fn s(self, q: [f64; 4]) -> f64 {
        q[self.s]
    }

    fn neg(q: [f64; 4]) -> [f64; 4] {
        [-q[0], -q[1], -q[2], -q[3]]
    }
}

fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn vec3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn mat_to_arr(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    let mut a = [[0.0; 3]; 3];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            *e = m[(i, j)];
        }
    }
    a
}

/// 4x4 matrix (row-major, layout order) times a stored quaternion, as a 4-vector.
fn mat4_mul(m: [[f64; 4]; 4], q: [f64; 4]) -> [f64; 4] {
    let mut r = [0.0; 4];
    for (ri, row) in r.iter_mut().zip(m.iter()) {
        *ri = row.iter().zip(q.iter()).map(|(a, b)| a * b).sum();
    }
    r
}

// ---------------------------------------------------------------------------------------------
// Comparisons. Each returns the max abs componentwise difference; NaN or inf count as infinite.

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

fn qa(q: &Quaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

#[track_caller]
fn check_q(
    what: &str,
    got: &Quaternion<f64>,
    want: &Quaternion<f64>,
    tol: f64,
    input: &dyn Fn() -> String,
) {
    let d = diff(&qa(got), &qa(want));
    assert!(
        d <= tol,
        "{what}: max |got - want| = {d:e} > {tol:e}\n  input: {}\n  got  (s,x,y,z): {:?}\n  want (s,x,y,z): {:?}",
        input(),
        qa(got),
        qa(want)
    );
}

/// Up to the sign of the quaternion (q and -q are the same rotation).
#[track_caller]
fn check_q_pm(
    what: &str,
    got: &Quaternion<f64>,
    want: &Quaternion<f64>,
    tol: f64,
    input: &dyn Fn() -> String,
) {
    let d = diff(&qa(got), &qa(want)).min(diff(&qa(got), &qa(&-want)));
    assert!(
        d <= tol,
        "{what}: max |got - (±want)| = {d:e} > {tol:e}\n  input: {}\n  got  (s,x,y,z): {:?}\n  want (s,x,y,z): {:?}",
        input(),
        qa(got),
        qa(want)
    );
}

#[track_caller]
fn check_v(what: &str, got: [f64; 3], want: &Vector3<f64>, tol: f64, input: &dyn Fn() -> String) {
    let d = diff(&got, &arr3(want));
    assert!(
        d <= tol,
        "{what}: max |got - want| = {d:e} > {tol:e}\n  input: {}\n  got:  {got:?}\n  want: {:?}",
        input(),
        arr3(want)
    );
}

#[track_caller]
fn check_s(what: &str, got: f64, want: f64, tol: f64, input: &dyn Fn() -> String) {
    let d = diff(&[got], &[want]);
    assert!(
        d <= tol,
        "{what}: |got - want| = {d:e} > {tol:e}\n  input: {}\n  got:  {got:?}\n  want: {want:?}",
        input()
    );
}

#[track_caller]
fn check_m(
    what: &str,
    got: [[f64; 3]; 3],
    want: &Matrix3<f64>,
    tol: f64,
    input: &dyn Fn() -> String,
) {
    let w = mat_to_arr(want);
    let d = diff(got.as_flattened(), w.as_flattened());
    assert!(
        d <= tol,
        "{what}: max |got - want| = {d:e} > {tol:e}\n  input: {}\n  got:  {got:?}\n  want: {w:?}",
        input()
    );
}

// ---------------------------------------------------------------------------------------------
// Inputs.

/// The hard unit quaternions: identity, near identity, exact half turns (s = 0) about coordinate
/// and random axes, angles near π (on both sides, so s of both signs), and the negatives of all.
fn hard_unit_quats() -> Vec<UnitQuaternion<f64>> {
    let mut rng = Rng::new(0x4a52_d00d);
    let mut axes: Vec<Vector3<f64>> = vec![
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        -Vector3::x(),
        -Vector3::z(),
        Vector3::new(1.0, 1.0, 1.0).normalize(),
    ];
    for _ in 0..4 {
        axes.push(rng.unit_vec3());
    }
    let angles = [
        0.0,
        1e-8,
        -1e-8,
        1e-12,
        -1e-12,
        1e-16,
        0.5,
        PI / 2.0,
        PI - 1e-6,
        PI - 1e-8,
        PI - 1e-12,
        PI,
        PI + 1e-12,
        PI + 1e-8,
        -PI,
        2.0 * PI - 1e-8,
        2.0 * PI,
    ];
    let mut out = Vec::new();
    for axis in &axes {
        for &angle in &angles {
            out.push(UnitQuaternion::from_axis_angle(
                &Unit::new_unchecked(*axis),
                angle,
            ));
        }
        // Exact half turn: s = 0 exactly (from_axis_angle(axis, π) has s = 6.1e-17).
        out.push(UnitQuaternion::new_unchecked(Quaternion::from_imag(*axis)));
    }
    out.push(UnitQuaternion::new_unchecked(Quaternion::from_imag(
        Vector3::new(
            std::f64::consts::FRAC_1_SQRT_2,
            std::f64::consts::FRAC_1_SQRT_2,
            0.0,
        ),
    )));
    let negs: Vec<_> = out
        .iter()
        .map(|q| UnitQuaternion::new_unchecked(-q.into_inner()))
        .collect();
    out.extend(negs);
    out
}

/// Hard cases followed by N random unit quaternions.
fn unit_cases(seed: u64) -> Vec<UnitQuaternion<f64>> {
    let mut rng = Rng::new(seed);
    let mut v = hard_unit_quats();
    v.extend((0..N).map(|_| rng.unit_quat()));
    v
}

/// Non-unit quaternions: N random ones with norms in [0.1, 10), and scaled hard cases.
fn general_cases(seed: u64) -> Vec<Quaternion<f64>> {
    let mut rng = Rng::new(seed);
    let mut v: Vec<Quaternion<f64>> = hard_unit_quats()
        .iter()
        .map(|q| q.into_inner() * 3.0)
        .collect();
    v.extend((0..N).map(|_| rng.quat(0.1, 10.0)));
    v
}

/// Rotation vectors: zero, tiny ones, and N random ones with norms up to 3π (past one turn).
fn rotation_vectors(seed: u64) -> Vec<Vector3<f64>> {
    let mut rng = Rng::new(seed);
    let mut v = vec![Vector3::zeros()];
    for &m in &[1e-300, 1e-20, 1e-12, 1e-8, 1e-6, PI, 2.0 * PI] {
        v.push(Vector3::x() * m);
        v.push(-Vector3::z() * m);
        v.push(rng.unit_vec3() * m);
    }
    v.extend((0..N).map(|_| rng.vec3(3.0 * PI)));
    v
}

/// A rotation matrix as stored by the crate, built by nalgebra from a unit quaternion.
fn rot_of(q: &UnitQuaternion<f64>) -> [[f64; 3]; 3] {
    mat_to_arr(q.to_rotation_matrix().matrix())
}

// ---------------------------------------------------------------------------------------------
// The checks, instantiated once per layout.

macro_rules! layout_suite {
    ($name:ident, $layout:ident, $L:expr) => {
        mod $name {
            use super::*;
            use quatspec::$layout::f64 as qs;

            const L: Layout = $L;

            fn na(q: [f64; 4]) -> Quaternion<f64> {
                L.to_na(q)
            }

            #[test]
            fn identity_is_exact() {
                assert_eq!(na(qs::identity()), Quaternion::identity());
            }

            #[test]
            fn mul_matches_nalgebra() {
                let mut rng = Rng::new(1);
                let us = unit_cases(2);
                let gs = general_cases(3);
                for (i, qa) in us.iter().enumerate() {
                    let qb = &us[(i * 7 + 3) % us.len()];
                    let (a, b) = (L.store_unit(qa), L.store_unit(qb));
                    let want = qa.quaternion() * qb.quaternion();
                    check_q("mul (unit)", &na(qs::mul(a, b)), &want, TOL, &|| format!("a = {a:?}, b = {b:?}"));
                }
                for qa in &gs {
                    let qb = rng.quat(0.1, 10.0);
                    let (a, b) = (L.store_na(qa), L.store_na(&qb));
                    // Each component of a b is bounded by |a||b| and computed from products of
                    // that size, so the rounding error scales with |a||b|.
                    let tol = TOL * qa.norm() * qb.norm();
                    check_q("mul", &na(qs::mul(a, b)), &(qa * qb), tol, &|| format!("a = {a:?}, b = {b:?}"));
                }
            }

            #[test]
            fn cross_matches_table_row_5_with_nalgebra() {
                let mut rng = Rng::new(4);
                for qa in general_cases(5) {
                    let qb = rng.quat(0.1, 10.0);
                    let (a, b) = (L.store_na(&qa), L.store_na(&qb));
                    // Row 5 as written: ½ (a b - b* a*).
                    let want = (qa * qb - qb.conjugate() * qa.conjugate()) * 0.5;
                    let tol = TOL * qa.norm() * qb.norm(); // products of size |a||b|, as for mul
                    check_q("cross", &na(qs::cross(a, b)), &want, tol, &|| format!("a = {a:?}, b = {b:?}"));
                }
            }

            #[test]
            fn dot_norm_norm_squared_match_nalgebra() {
                let mut rng = Rng::new(6);
                for qa in general_cases(7) {
                    let qb = rng.quat(0.1, 10.0);
                    let (a, b) = (L.store_na(&qa), L.store_na(&qb));
                    let inp = || format!("a = {a:?}, b = {b:?}");
                    // The results are of size |a||b|, |a|, |a|²: the bounds scale with them.
                    let (na_, nb) = (qa.norm(), qb.norm());
                    check_s("dot", qs::dot(a, b), qa.dot(&qb), TOL * na_ * nb, &inp);
                    check_s("norm", qs::norm(a), qa.norm(), TOL * na_, &inp);
                    check_s("norm_squared", qs::norm_squared(a), qa.norm_squared(), TOL * na_ * na_, &inp);
                }
            }

            #[test]
            fn normalize_and_try_normalize_match_nalgebra() {
                let mut rng = Rng::new(8);
                let mut cases = general_cases(9);
                cases.extend((0..N).map(|_| rng.quat(1e-3, 1e3)));
                for q in cases {
                    let a = L.store_na(&q);
                    let inp = || format!("q = {a:?}");
                    // The result is unit whatever |q| is, and its relative error does not depend
                    // on |q|: the unit-scale bound applies.
                    let got = qs::normalize(a);
                    check_q("normalize", &na(got), &q.normalize(), TOL, &inp);
                    assert_eq!(qs::try_normalize(a), Some(got), "try_normalize != Some(normalize) for q = {a:?}");
                }
                let mut bad = vec![[0.0; 4], [-0.0; 4]];
                for i in 0..4 {
                    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                        let mut q = L.store_na(&Quaternion::new(0.5, -0.5, 0.5, 0.5));
                        q[i] = x;
                        bad.push(q);
                    }
                }
                for q in bad {
                    assert_eq!(qs::try_normalize(q), None, "try_normalize({q:?}) must be None");
                }
            }

            #[test]
            fn conjugate_inverse_unit_inverse_match_nalgebra() {
                for q in general_cases(10) {
                    let a = L.store_na(&q);
                    let inp = || format!("q = {a:?}");
                    // Negation is exact.
                    check_q("conjugate", &na(qs::conjugate(a)), &q.conjugate(), 0.0, &inp);
                    // |q⁻¹| = 1/|q|: the bound scales with it.
                    let want = q.try_inverse().unwrap();
                    let got = qs::inverse(a);
                    check_q("inverse", &na(got), &want, TOL / q.norm(), &inp);
                    assert_eq!(qs::try_inverse(a), Some(got), "try_inverse != Some(inverse) for q = {a:?}");
                }
                for u in unit_cases(11) {
                    let a = L.store_unit(&u);
                    let inp = || format!("q = {a:?}");
                    check_q("unit_inverse", &na(qs::unit_inverse(a)), u.inverse().quaternion(), 0.0, &inp);
                    check_q("inverse (unit q)", &na(qs::inverse(a)), u.inverse().quaternion(), TOL, &inp);
                }
                let mut bad = vec![[0.0; 4], [-0.0; 4]];
                for i in 0..4 {
                    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                        let mut q = L.store_na(&Quaternion::new(0.5, -0.5, 0.5, 0.5));
                        q[i] = x;
                        bad.push(q);
                    }
                }
                for q in bad {
                    assert_eq!(qs::try_inverse(q), None, "try_inverse({q:?}) must be None");
                }
            }

            #[test]
            fn rotate_and_rotate_inverse_match_nalgebra() {
                let mut rng = Rng::new(12);
                for u in unit_cases(13) {
                    let a = L.store_unit(&u);
                    for p in [rng.vec3(10.0), rng.unit_vec3(), Vector3::x(), Vector3::zeros()] {
                        let pa = arr3(&p);
                        let inp = || format!("q = {a:?}, p = {pa:?}");
                        // Rotation is linear in p: the error scales with |p| (and is 0 at p = 0).
                        let tol = TOL * p.norm();
                        check_v("rotate", qs::rotate(a, pa), &(u * p), tol, &inp);
                        check_v("rotate_inverse", qs::rotate_inverse(a, pa), &u.inverse_transform_vector(&p), tol, &inp);
                    }
                }
            }

            #[test]
            fn to_rotation_matrix_matches_nalgebra() {
                for u in unit_cases(14) {
                    let a = L.store_unit(&u);
                    let want = u.to_rotation_matrix();
                    check_m("to_rotation_matrix", qs::to_rotation_matrix(a), want.matrix(), TOL, &|| format!("q = {a:?}"));
                }
                // Half turns about the coordinate axes: exact, trace -1.
                for (v, d) in [
                    (Vector3::x(), [1.0, -1.0, -1.0]),
                    (Vector3::y(), [-1.0, 1.0, -1.0]),
                    (Vector3::z(), [-1.0, -1.0, 1.0]),
                ] {
                    let a = L.store_na(&Quaternion::from_imag(v));
                    let want = Matrix3::from_diagonal(&Vector3::from(d));
                    check_m("to_rotation_matrix (half turn)", qs::to_rotation_matrix(a), &want, 0.0, &|| format!("q = {a:?}"));
                }
            }

            /// The documented sign: s >= 0, and at s = 0 z is positive where z² > x² + y²,
            /// otherwise the larger of x and y by magnitude (x on a tie). Read from q's own
            /// components; where the squares compare within 1e-12 (rounding could decide either
            /// way), either of the two is accepted.
            #[track_caller]
            fn check_sign_convention(q: [f64; 4], m: [[f64; 3]; 3]) {
                let s = L.s(q);
                assert!(s >= 0.0, "from_rotation_matrix: s = {s:e} < 0 for m = {m:?}, got q = {q:?}");
                if s == 0.0 {
                    let [x, y, z] = [q[L.v[0]], q[L.v[1]], q[L.v[2]]];
                    const CLOSE: f64 = 1e-12;
                    // The larger of x and y, or either of them if they are close.
                    let xy = x * x - y * y;
                    let xy_ok = if xy > CLOSE {
                        x > 0.0
                    } else if xy < -CLOSE {
                        y > 0.0
                    } else {
                        x > 0.0 || y > 0.0
                    };
                    let zz = z * z - (x * x + y * y);
                    let ok = if zz > CLOSE {
                        z > 0.0
                    } else if zz < -CLOSE {
                        xy_ok
                    } else {
                        z > 0.0 || xy_ok
                    };
                    assert!(
                        ok,
                        "from_rotation_matrix: at s = 0, z must be positive where z² > x² + y², else the larger of x and y; m = {m:?}, got q = {q:?}"
                    );
                }
            }

            #[test]
            fn from_rotation_matrix_matches_nalgebra_and_sign_convention() {
                let mut rng = Rng::new(15);
                let mut cases = unit_cases(16);
                // Half turns about random axes by nalgebra's Rotation3 (trace -1 up to rounding).
                for _ in 0..200 {
                    let axis = rng.unit_vec3();
                    cases.push(UnitQuaternion::new_unchecked(Quaternion::from_imag(axis)));
                }
                for u in &cases {
                    let m = rot_of(u);
                    let got = qs::from_rotation_matrix(m);
                    let inp = || format!("m = {m:?} (from q = {:?})", qa(u.quaternion()));
                    check_q_pm("from_rotation_matrix vs q", &na(got), u.quaternion(), TOL, &inp);
                    let rot = Rotation3::from_matrix_unchecked(Matrix3::from_fn(|i, j| m[i][j]));
                    let nq = UnitQuaternion::from_rotation_matrix(&rot);
                    check_q_pm("from_rotation_matrix vs nalgebra", &na(got), nq.quaternion(), TOL, &inp);
                    check_sign_convention(got, m);
                    // Round trip through to_rotation_matrix.
                    check_m("to_rotation_matrix(from_rotation_matrix(m))", qs::to_rotation_matrix(got), rot.matrix(), TOL, &inp);
                }
                for u in rng_axis_angles(&mut rng) {
                    let rot = Rotation3::from_axis_angle(&Unit::new_unchecked(u.0), u.1);
                    let m = mat_to_arr(rot.matrix());
                    let got = qs::from_rotation_matrix(m);
                    let inp = || format!("m = {m:?} (axis {:?}, angle {:?})", arr3(&u.0), u.1);
                    let want = UnitQuaternion::from_axis_angle(&Unit::new_unchecked(u.0), u.1);
                    check_q_pm("from_rotation_matrix (Rotation3::from_axis_angle)", &na(got), want.quaternion(), TOL, &inp);
                    check_sign_convention(got, m);
                }
                // Exact matrices with known exact answers.
                let exact = [
                    ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], Quaternion::new(1.0, 0.0, 0.0, 0.0)),
                    ([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]], Quaternion::new(0.0, 1.0, 0.0, 0.0)),
                    ([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]], Quaternion::new(0.0, 0.0, 1.0, 0.0)),
                    ([[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]], Quaternion::new(0.0, 0.0, 0.0, 1.0)),
                    // Half turn about (1, 1, 0)/√2 and about (0, 1, -1)/√2: R = 2 a aᵀ - 1.
                    (
                        [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]],
                        Quaternion::new(0.0, std::f64::consts::FRAC_1_SQRT_2, std::f64::consts::FRAC_1_SQRT_2, 0.0),
                    ),
                    (
                        [[-1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, -1.0, 0.0]],
                        Quaternion::new(0.0, 0.0, std::f64::consts::FRAC_1_SQRT_2, -std::f64::consts::FRAC_1_SQRT_2),
                    ),
                ];
                for (m, want) in exact {
                    let got = qs::from_rotation_matrix(m);
                    check_q_pm("from_rotation_matrix (exact matrix)", &na(got), &want, TOL, &|| format!("m = {m:?}"));
                    check_sign_convention(got, m);
                }
            }

            fn rng_axis_angles(rng: &mut Rng) -> Vec<(Vector3<f64>, f64)> {
                let mut v = Vec::new();
                for &angle in &[PI, PI - 1e-9, -PI + 1e-9, 1e-9, 0.0] {
                    for _ in 0..20 {
                        v.push((rng.unit_vec3(), angle));
                    }
                }
                v
            }

            #[test]
            fn try_from_rotation_matrix_some_and_none() {
                let mut rng = Rng::new(17);
                for u in unit_cases(18) {
                    let m = rot_of(&u);
                    let got = qs::try_from_rotation_matrix(m);
                    assert_eq!(got, Some(qs::from_rotation_matrix(m)), "try_from_rotation_matrix must be Some(from_rotation_matrix) for the rotation m = {m:?}");
                    // Within the documented tolerance (sqrt(eps) ≈ 1.5e-8 on m mᵀ - 1): still Some.
                    let near = m.map(|r| r.map(|e| e * (1.0 + 1e-10)));
                    assert!(qs::try_from_rotation_matrix(near).is_some(), "None for the near-rotation m = {near:?}");

                    let inp = format!("(from rotation {m:?})");
                    // Not orthonormal.
                    let scaled = m.map(|r| r.map(|e| e * (1.0 + 1e-6)));
                    let mut sheared = m;
                    sheared[0][1] += 1e-4;
                    // det = -1: orthonormal but improper.
                    let negated = m.map(|r| r.map(|e| -e));
                    let mut reflected = m;
                    reflected[2] = reflected[2].map(|e| -e);
                    let swapped = [m[1], m[0], m[2]];
                    for (what, bad) in [
                        ("scaled by 1 + 1e-6", scaled),
                        ("sheared by 1e-4", sheared),
                        ("negated (det -1)", negated),
                        ("last row negated (det -1)", reflected),
                        ("rows swapped (det -1)", swapped),
                    ] {
                        assert_eq!(qs::try_from_rotation_matrix(bad), None, "try_from_rotation_matrix must be None for {what}: {bad:?} {inp}");
                    }
                    // A non-finite entry anywhere.
                    let (i, j) = ((rng.next_u64() % 3) as usize, (rng.next_u64() % 3) as usize);
                    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                        let mut bad = m;
                        bad[i][j] = x;
                        assert_eq!(qs::try_from_rotation_matrix(bad), None, "try_from_rotation_matrix must be None for {bad:?}");
                    }
                }
                let diag = |a: f64, b: f64, c: f64| [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]];
                for bad in [
                    diag(0.0, 0.0, 0.0),
                    diag(1.0, 1.0, -1.0),
                    diag(-1.0, -1.0, -1.0),
                    diag(2.0, 1.0, 1.0),
                    diag(f64::NAN, 1.0, 1.0),
                    [[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                ] {
                    assert_eq!(qs::try_from_rotation_matrix(bad), None, "try_from_rotation_matrix must be None for {bad:?}");
                }
            }

            #[test]
            fn from_axis_angle_matches_nalgebra() {
                let mut rng = Rng::new(19);
                let mut cases: Vec<(Vector3<f64>, f64)> =
                    (0..N).map(|_| (rng.unit_vec3(), rng.range(-4.0 * PI, 4.0 * PI))).collect();
                for &angle in &[0.0, 1e-12, 1e-8, PI, -PI, 2.0 * PI, 3.0 * PI] {
                    cases.push((Vector3::x(), angle));
                    cases.push((rng.unit_vec3(), angle));
                }
                for (axis, angle) in cases {
                    let aa = arr3(&axis);
                    let want = UnitQuaternion::from_axis_angle(&Unit::new_unchecked(axis), angle);
                    check_q("from_axis_angle", &na(qs::from_axis_angle(aa, angle)), want.quaternion(), TOL, &|| format!("axis = {aa:?}, angle = {angle:?}"));
                }
            }

            #[test]
            fn from_rotation_vector_matches_nalgebra_from_scaled_axis() {
                for phi in rotation_vectors(20) {
                    let pa = arr3(&phi);
                    let got = na(qs::from_rotation_vector(pa));
                    let want = UnitQuaternion::from_scaled_axis(phi);
                    let inp = || format!("phi = {pa:?}");
                    check_q("from_rotation_vector", &got, want.quaternion(), TOL, &inp);
                    // For small phi the vector part is ≈ phi/2: hold it to a relative bound too.
                    // (nalgebra's exp drops the vector part when |phi/2| <= eps; there the exact
                    // value is phi/2 (1 - |phi|²/24 + ...) = phi/2 to far below the bound.)
                    let n = phi.norm();
                    if n < 1.0 {
                        let want_v = if 0.5 * n > f64::EPSILON { want.imag() } else { phi * 0.5 };
                        check_v("from_rotation_vector (vector part, relative)", arr3(&got.imag()), &want_v, TOL * n, &inp);
                    }
                }
                assert_eq!(na(qs::from_rotation_vector([0.0; 3])), Quaternion::identity(), "from_rotation_vector(0) must be exactly the identity");
                assert_eq!(na(qs::from_rotation_vector([-0.0; 3])), Quaternion::identity(), "from_rotation_vector(-0) must be exactly the identity");
            }

            #[test]
            fn to_rotation_vector_matches_nalgebra_scaled_axis() {
                for u in unit_cases(21) {
                    let a = L.store_unit(&u);
                    let inp = || format!("q = {a:?}");
                    let got = qs::to_rotation_vector(a);
                    let want = u.scaled_axis();
                    // Relative bound: both compute 2 atan2(|v|, |s|) v/|v|, accurate relative to |phi|
                    // (also for tiny phi; phi = 0 must be exact).
                    let tol = TOL * want.norm();
                    if L.s(a) == 0.0 {
                        // A half turn: phi and -phi are the same rotation, and nalgebra's sign
                        // choice (+v) differs from the documented one.
                        let d = diff(&got, &arr3(&want)).min(diff(&got, &arr3(&-want)));
                        assert!(d <= tol, "to_rotation_vector (half turn): |got - (±want)| = {d:e}; q = {a:?}, got {got:?}, want ±{:?}", arr3(&want));
                    } else {
                        check_v("to_rotation_vector", got, &want, tol, &inp);
                    }
                    let n = vec3(got).norm();
                    assert!(n <= PI + TOL, "to_rotation_vector: |phi| = {n:?} > π for q = {a:?}");
                    let gneg = qs::to_rotation_vector(Layout::neg(a));
                    assert_eq!(got, gneg, "to_rotation_vector(q) != to_rotation_vector(-q) for q = {a:?}");
                    // Round trip: from_rotation_vector(phi) is ±q.
                    check_q_pm("from_rotation_vector(to_rotation_vector(q))", &na(qs::from_rotation_vector(got)), u.quaternion(), TOL, &inp);
                }
            }

            #[test]
            fn exp_matches_nalgebra() {
                let mut rng = Rng::new(22);
                let mut cases: Vec<Quaternion<f64>> =
                    (0..N).map(|_| Quaternion::from_parts(rng.range(-2.0, 2.0), rng.vec3(4.0))).collect();
                for &s in &[0.0, 1.5, -1.0] {
                    for &m in &[0.0, 1e-300, 1e-20, 1e-12, 1e-8, 1e-6, PI / 2.0, PI] {
                        cases.push(Quaternion::from_parts(s, rng.unit_vec3() * m));
                    }
                }
                for q in cases {
                    let a = L.store_na(&q);
                    let inp = || format!("q = {a:?}");
                    let v = q.imag();
                    // nalgebra's exp gives the identity for |v| <= eps whatever s is; there use
                    // exp((s, v)) = e^s exp((0, v)) = e^s from_scaled_axis(2 v).
                    let want = if v.norm() > 1e-6 {
                        q.exp()
                    } else {
                        UnitQuaternion::from_scaled_axis(v * 2.0).into_inner() * q.scalar().exp()
                    };
                    // |exp(q)| = e^s: the bound scales with it.
                    check_q("exp", &na(qs::exp(a)), &want, TOL * q.scalar().exp(), &inp);
                }
            }

            /// (q = r · from_scaled_axis(phi), phi): a quaternion with a known log (ln r, phi/2) and
            /// power r^t from_scaled_axis(t phi), for |phi| < 2π; used where nalgebra's acos-based
            /// ln is inaccurate (|v| small against |q|).
            fn known_log_cases(rng: &mut Rng) -> Vec<(Quaternion<f64>, f64, Vector3<f64>)> {
                let mut v = Vec::new();
                for &r in &[1.0, 0.25, 4.0] {
                    for &m in &[0.0, 1e-300, 1e-20, 1e-12, 1e-8, 1e-4, 0.05, 2.0 * PI - 1e-4, 2.0 * PI - 1e-8] {
                        for axis in [Vector3::x(), -Vector3::y(), rng.unit_vec3()] {
                            let phi = axis * m;
                            v.push((UnitQuaternion::from_scaled_axis(phi).into_inner() * r, r, phi));
                        }
                    }
                }
                v
            }

            #[test]
            fn log_matches_nalgebra() {
                let mut rng = Rng::new(23);
                for q in general_cases(24) {
                    let a = L.store_na(&q);
                    let want = q.ln();
                    if q.imag().norm() < 0.1 * q.norm() {
                        continue; // nalgebra's acos(s/|q|) is not accurate to 1e-14 here
                    }
                    // Components of size up to max(|ln |q||, π): bound relative to that, at least 1.
                    let tol = TOL * qa(&want).iter().fold(1.0f64, |m, x| m.max(x.abs()));
                    check_q("log", &na(qs::log(a)), &want, tol, &|| format!("q = {a:?}"));
                }
                for (q, r, phi) in known_log_cases(&mut rng) {
                    let a = L.store_na(&q);
                    let want = Quaternion::from_parts(r.ln(), phi * 0.5);
                    let tol = TOL * qa(&want).iter().fold(1.0f64, |m, x| m.max(x.abs()));
                    check_q("log (q = r exp(phi/2))", &na(qs::log(a)), &want, tol, &|| format!("q = {a:?}"));
                }
                // Real quaternions: (ln s, 0) for s > 0; the documented (ln |s|, π x̂) for s < 0.
                for (q, want) in [
                    (Quaternion::new(2.0, 0.0, 0.0, 0.0), Quaternion::new(2f64.ln(), 0.0, 0.0, 0.0)),
                    (Quaternion::new(1.0, 0.0, 0.0, 0.0), Quaternion::new(0.0, 0.0, 0.0, 0.0)),
                    (Quaternion::new(-2.0, 0.0, 0.0, 0.0), Quaternion::new(2f64.ln(), PI, 0.0, 0.0)),
                ] {
                    let a = L.store_na(&q);
                    check_q("log (real q)", &na(qs::log(a)), &want, TOL, &|| format!("q = {a:?}"));
                }
            }

            #[test]
            fn pow_matches_nalgebra() {
                let mut rng = Rng::new(25);
                for _ in 0..N {
                    let q = rng.quat(0.5, 2.0);
                    let t = rng.range(-2.0, 2.0);
                    let a = L.store_na(&q);
                    if q.imag().norm() < 0.1 * q.norm() {
                        continue; // nalgebra's acos-based ln is not accurate to 1e-14 here
                    }
                    // |q^t| = |q|^t: the bound scales with it (at least unit scale).
                    let tol = TOL * q.norm().powf(t).max(1.0);
                    check_q("pow", &na(qs::pow(a, t)), &q.powf(t), tol, &|| format!("q = {a:?}, t = {t:?}"));
                }
                for (q, r, phi) in known_log_cases(&mut rng) {
                    let a = L.store_na(&q);
                    for &t in &[0.0, 0.5, 1.0, -1.0, 1.7] {
                        let want = UnitQuaternion::from_scaled_axis(phi * t).into_inner() * r.powf(t);
                        let tol = TOL * r.powf(t).max(1.0);
                        check_q("pow (q = r exp(phi/2))", &na(qs::pow(a, t)), &want, tol, &|| format!("q = {a:?}, t = {t:?}"));
                    }
                }
                for q in general_cases(26) {
                    let a = L.store_na(&q);
                    assert_eq!(na(qs::pow(a, 0.0)), Quaternion::identity(), "pow(q, 0) must be exactly 1 for q = {a:?}");
                    check_q("pow(q, 1)", &na(qs::pow(a, 1.0)), &q, TOL * q.norm(), &|| format!("q = {a:?}"));
                }
                // Negative real q: the documented x axis: |s|^t (cos tπ, sin tπ, 0, 0).
                let a = L.store_na(&Quaternion::new(-4.0, 0.0, 0.0, 0.0));
                for &t in &[0.25, 0.5, 1.0] {
                    let want = Quaternion::new((t * PI).cos(), (t * PI).sin(), 0.0, 0.0) * 4f64.powf(t);
                    check_q("pow (negative real)", &na(qs::pow(a, t)), &want, TOL * 4f64.powf(t), &|| format!("q = {a:?}, t = {t:?}"));
                }
            }

            #[test]
            fn left_and_right_matrix_give_nalgebra_product() {
                let mut rng = Rng::new(27);
                for qa_ in general_cases(28) {
                    let qb = rng.quat(0.1, 10.0);
                    let (a, b) = (L.store_na(&qa_), L.store_na(&qb));
                    let want = qa_ * qb;
                    let tol = TOL * qa_.norm() * qb.norm(); // products of size |a||b|, as for mul
                    let inp = || format!("a = {a:?}, b = {b:?}");
                    check_q("left_matrix(a)·b", &na(mat4_mul(qs::left_matrix(a), b)), &want, tol, &inp);
                    check_q("right_matrix(b)·a", &na(mat4_mul(qs::right_matrix(b), a)), &want, tol, &inp);
                }
            }

            #[test]
            fn derivative_and_omega_matrix_match_nalgebra() {
                let mut rng = Rng::new(29);
                for u in unit_cases(30) {
                    let a = L.store_unit(&u);
                    for w in [rng.vec3(10.0), Vector3::zeros(), Vector3::x() * 1e-12] {
                        let wa = arr3(&w);
                        let inp = || format!("q = {a:?}, omega = {wa:?}");
                        // q̇ = ½ (0, ω) ⊗ q, with nalgebra's product.
                        let want = (Quaternion::from_imag(w) * u.quaternion()) * 0.5;
                        // |q̇| = |ω|/2: the bound scales with |ω| (exact 0 at ω = 0).
                        let tol = TOL * w.norm();
                        check_q("derivative", &na(qs::derivative(a, wa)), &want, tol, &inp);
                        let om = mat4_mul(qs::omega_matrix(wa), a).map(|x| 0.5 * x);
                        check_q("½ omega_matrix(ω)·q", &na(om), &want, tol, &inp);
                    }
                }
            }

            #[test]
            fn angular_velocity_matches_nalgebra() {
                let mut rng = Rng::new(31);
                for q in general_cases(32) {
                    let qd = rng.quat(1e-3, 10.0);
                    let (a, d) = (L.store_na(&q), L.store_na(&qd));
                    let want = (qd * q.try_inverse().unwrap() * 2.0).imag();
                    // |ω| <= 2 |q̇| / |q|: the bound scales with that.
                    let tol = TOL * qd.norm() / q.norm();
                    check_v("angular_velocity", qs::angular_velocity(a, d), &want, tol, &|| format!("q = {a:?}, q_dot = {d:?}"));
                }
                for u in unit_cases(33) {
                    let w = rng.vec3(10.0);
                    let (a, wa) = (L.store_unit(&u), arr3(&w));
                    let qd = qs::derivative(a, wa);
                    check_v("angular_velocity(q, derivative(q, ω))", qs::angular_velocity(a, qd), &w, TOL * w.norm(), &|| format!("q = {a:?}, omega = {wa:?}"));
                }
            }

            #[test]
            fn step_and_integrate_match_nalgebra() {
                let mut rng = Rng::new(34);
                for u in unit_cases(35) {
                    let a = L.store_unit(&u);
                    let mut ws = vec![(rng.vec3(10.0), rng.range(-0.5, 1.0))];
                    for &m in &[1e-300, 1e-20, 1e-12, 1e-8] {
                        ws.push((rng.unit_vec3() * m, rng.range(-1.0, 1.0)));
                    }
                    for (w, h) in ws {
                        let wa = arr3(&w);
                        let inp = || format!("q = {a:?}, omega = {wa:?}, h = {h:?}");
                        let want = UnitQuaternion::from_scaled_axis(w * h) * u;
                        // The angle h|ω| reaches 10: sin and cos of it are accurate relative to it.
                        let tol = TOL * (0.5 * h.abs() * w.norm()).max(1.0);
                        check_q("step", &na(qs::step(a, wa, h)), want.quaternion(), tol, &inp);
                        check_q("integrate", &na(qs::integrate(a, wa, h)), want.quaternion(), tol, &inp);
                    }
                    // ω = 0 or h = 0: exactly q, finite.
                    for (w, h) in [([0.0; 3], 0.1), ([0.0; 3], 1e300), ([1.0, -2.0, 3.0], 0.0)] {
                        assert_eq!(qs::step(a, w, h), a, "step(q, {w:?}, {h:?}) must be exactly q = {a:?}");
                        assert_eq!(qs::integrate(a, w, h), a, "integrate(q, {w:?}, {h:?}) must be exactly q = {a:?}");
                    }
                }
            }

            /// nalgebra's slerp: |dot| <= 0.95, since it takes sin θ as sqrt(1 - c²).
            fn slerp_pairs(seed: u64) -> Vec<(UnitQuaternion<f64>, UnitQuaternion<f64>, f64)> {
                let mut rng = Rng::new(seed);
                let mut v = Vec::new();
                while v.len() < N {
                    let (q1, q2) = (rng.unit_quat(), rng.unit_quat());
                    if q1.dot(&q2).abs() <= 0.95 {
                        v.push((q1, q2, rng.range(-0.5, 1.5)));
                    }
                }
                v
            }

            #[test]
            fn slerp_shortest_matches_nalgebra_slerp() {
                for (q1, q2, t) in slerp_pairs(36) {
                    let (a, b) = (L.store_unit(&q1), L.store_unit(&q2));
                    // UnitQuaternion::try_slerp negates q2 when q1·q2 < 0: the shortest path.
                    let want = q1.try_slerp(&q2, t, f64::EPSILON).unwrap();
                    check_q("slerp_shortest", &na(qs::slerp_shortest(a, b, t)), want.quaternion(), TOL, &|| format!("q1 = {a:?}, q2 = {b:?}, lambda = {t:?}"));
                }
            }

            #[test]
            fn slerp_matches_nalgebra_slerp() {
                for (q1, q2, t) in slerp_pairs(37) {
                    let (a, b) = (L.store_unit(&q1), L.store_unit(&q2));
                    let inp = || format!("q1 = {a:?}, q2 = {b:?}, lambda = {t:?}");
                    let got = na(qs::slerp(a, b, t));
                    if q1.dot(&q2) >= 0.0 {
                        // Here the shortest path is the arc from q1 to q2 as given.
                        let want = q1.try_slerp(&q2, t, f64::EPSILON).unwrap();
                        check_q("slerp (q1·q2 >= 0)", &got, want.quaternion(), TOL, &inp);
                    } else {
                        // slerp follows the arc to q2 as given (the long way round): that is
                        // nalgebra's slerp of the unit 4-vectors, which does not negate q2.
                        let v1 = Unit::new_unchecked(q1.coords);
                        let v2 = Unit::new_unchecked(q2.coords);
                        let want: Vector4<f64> = v1.try_slerp(&v2, t, f64::EPSILON).unwrap().into_inner();
                        check_q("slerp (q1·q2 < 0, arc as given)", &got, &Quaternion::from(want), TOL, &inp);
                    }
                }
            }

            #[test]
            fn slerp_hard_cases() {
                let mut rng = Rng::new(38);
                let lambdas = [0.0, 1e-9, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0 - 1e-9, 1.0];
                for q1 in unit_cases(39).into_iter().step_by(4) {
                    let a = L.store_unit(&q1);
                    // Close pairs, where nalgebra's slerp is inaccurate: q2 = q1 exp(phi/2) with a
                    // known phi, so the exact path is q1 from_scaled_axis(λ phi). |phi| < π, so
                    // q1·q2 > 0 and slerp and slerp_shortest both take it.
                    for &m in &[1e-12, 1e-8, 1e-4, 0.1, 3.0] {
                        let phi = rng.unit_vec3() * m;
                        let q2 = q1 * UnitQuaternion::from_scaled_axis(phi);
                        let b = L.store_unit(&q2);
                        for &t in &lambdas {
                            let want = q1 * UnitQuaternion::from_scaled_axis(phi * t);
                            let inp = || format!("q1 = {a:?}, q2 = {b:?}, lambda = {t:?}");
                            check_q("slerp (close pair)", &na(qs::slerp(a, b, t)), want.quaternion(), TOL, &inp);
                            check_q("slerp_shortest (close pair)", &na(qs::slerp_shortest(a, b, t)), want.quaternion(), TOL, &inp);
                            // -q2 is the same rotation: the shortest path is the same.
                            let nb = Layout::neg(b);
                            check_q("slerp_shortest (q1, -q2)", &na(qs::slerp_shortest(a, nb, t)), want.quaternion(), TOL, &|| format!("q1 = {a:?}, q2 = {nb:?}, lambda = {t:?}"));
                        }
                    }
                    // q2 = q1 and q2 = -q1: finite, and q1 up to sign.
                    for &t in &lambdas {
                        let inp = || format!("q1 = {a:?}, lambda = {t:?}");
                        for (what, b) in [("q2 = q1", a), ("q2 = -q1", Layout::neg(a))] {
                            let got = qs::slerp_shortest(a, b, t);
                            assert!(got.iter().all(|x| x.is_finite()), "slerp_shortest ({what}) not finite: {got:?}; {}", inp());
                            check_q_pm(&format!("slerp_shortest ({what})"), &na(got), q1.quaternion(), TOL, &inp);
                        }
                        check_q("slerp (q2 = q1)", &na(qs::slerp(a, a, t)), q1.quaternion(), TOL, &inp);
                        // slerp to -q1 as given: a half great circle on S³; finite and unit, from q1 to -q1.
                        let got = qs::slerp(a, Layout::neg(a), t);
                        assert!(got.iter().all(|x| x.is_finite()), "slerp (q2 = -q1) not finite: {got:?}; {}", inp());
                        check_s("|slerp(q1, -q1, λ)|", na(got).norm(), 1.0, TOL, &inp);
                    }
                    check_q("slerp(q1, -q1, 0)", &na(qs::slerp(a, Layout::neg(a), 0.0)), q1.quaternion(), TOL, &|| format!("q1 = {a:?}"));
                    check_q("slerp(q1, -q1, 1)", &na(qs::slerp(a, Layout::neg(a), 1.0)), &-q1.into_inner(), TOL, &|| format!("q1 = {a:?}"));
                }
            }
        }
    };
}

layout_suite!(sv, sv, SV);
layout_suite!(vs, vs, VS);

/// The two layouts are the same mathematics: the functions agree after permuting storage.
#[test]
fn layouts_agree() {
    use quatspec::{sv::f64 as s, vs::f64 as v};
    let mut rng = Rng::new(40);
    for _ in 0..N {
        let (x, y) = (rng.quat(0.5, 2.0), rng.quat(0.5, 2.0));
        let p = arr3(&rng.vec3(2.0));
        let (sa, sb, va, vb) = (
            SV.store_na(&x),
            SV.store_na(&y),
            VS.store_na(&x),
            VS.store_na(&y),
        );
        let inp = || format!("a = {:?}, b = {:?}", qa(&x), qa(&y));
        check_q(
            "mul sv vs",
            &SV.to_na(s::mul(sa, sb)),
            &VS.to_na(v::mul(va, vb)),
            0.0,
            &inp,
        );
        check_v(
            "rotate sv vs",
            s::rotate(sa, p),
            &vec3(v::rotate(va, p)),
            0.0,
            &inp,
        );
        check_q(
            "log sv vs",
            &SV.to_na(s::log(sa)),
            &VS.to_na(v::log(va)),
            0.0,
            &inp,
        );
    }
}
