//! Numeric checks of the generated functions themselves: the four modules `sv::f64`, `sv::f32`,
//! `vs::f64` and `vs::f32` of the crate `quatspec`, called as compiled.
//!
//! Each check states a property of the mathematics (norm preservation, an identity between two
//! functions, a derivative, an inverse), evaluates both sides with the generated code on hard
//! cases and on random cases drawn with proptest from a deterministic seed, and compares them
//! against a tolerance derived from the scalar type's machine epsilon ε and the inputs. Where a
//! random case fails, proptest's shrinking (`ValueTree::simplify`/`complicate`) looks for a
//! simpler failing input, and the counterexample shows that one.
//!
//! # The error model behind every tolerance
//!
//! `u = ε/2` is the unit roundoff of the scalar type T (`f32` or `f64`). A sum of n products
//! computed left to right carries a relative error of at most `γ(n) = n u / (1 - n u)` on each
//! term (Higham, *Accuracy and Stability of Numerical Algorithms*, §3.1). The float functions
//! `sqrt` are correctly rounded (error ≤ u); `sin`, `cos`, `exp`, `ln`, `atan2`, `powf` are
//! taken to be within 1 ulp (≤ 2u relative). That is an assumption about the platform's libm
//! (glibc's documented aim for these functions), not something IEEE 754 guarantees; a libm
//! that errs by more would show here as failures of the checks that use these functions.
//! Every bound below is a first-order bound: terms in ε² are far below ε and left out.
//!
//! The inputs are made in `f64` and rounded to T, so a "unit" quaternion of the check is unit
//! only to within rounding. That deviation is not guessed: `η = |q|² - 1` is measured exactly
//! (in double-double arithmetic) on the stored value and enters the tolerance with the factor
//! the mathematics gives it. Norms of outputs are measured in double-double too, so that the
//! measurement itself adds no error to an `f64` check.
//!
//! The bounds follow the operations of the generated code as it is (read with
//! `QUATSPEC_DUMP_DIR`); where the code changes, the derivation beside the check says what it
//! assumed. Most inputs keep |q|² inside (ε², 1/ε²); the checks "over the whole range" take
//! |q| from 10^-30 to 10^30 (f32) or 10^-300 to 10^300 (f64), where the squares of the
//! components underflow or overflow and only a scaled computation stays accurate.
//!
//! Reference computations with faer run in `f64` on the values the generated code returned,
//! so for `f32` they are exact to far below the `f32` tolerance; for `f64` their own rounding
//! (in units of `f64::EPSILON`, written `ε₆₄`) is part of the tolerance.

use std::f64::consts::PI;
use std::fmt::Debug;

use faer::{Col, Mat};
use proptest::prelude::*;
use proptest::strategy::{BoxedStrategy, ValueTree};
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use quatspec_core::{Layout, Type};

use crate::{Check, Counterexample, Input, Options, Scalar, Status};

/// A quaternion `[T; 4]` in a module's storage order, held in `f64` (exactly the T value).
pub type Q = [f64; 4];
/// A 3-vector.
pub type V = [f64; 3];
type M3 = [[f64; 3]; 3];
type M4 = [[f64; 4]; 4];

const EPS64: f64 = f64::EPSILON;
const U64: f64 = f64::EPSILON / 2.0;
const SQRT3: f64 = 1.732_050_807_568_877_2;

// ---------------------------------------------------------------------------------------------
// The generated modules behind one interface

/// A float type of the generated code.
trait Float: Copy {
    fn from64(x: f64) -> Self;
    fn to64(self) -> f64;
}

impl Float for f32 {
    fn from64(x: f64) -> f32 {
        x as f32
    }
    fn to64(self) -> f64 {
        self as f64
    }
}

impl Float for f64 {
    fn from64(x: f64) -> f64 {
        x
    }
    fn to64(self) -> f64 {
        self
    }
}

fn dn<T: Float, const N: usize>(v: [f64; N]) -> [T; N] {
    v.map(T::from64)
}

fn up<T: Float, const N: usize>(v: [T; N]) -> [f64; N] {
    v.map(T::to64)
}

fn dn3x3<T: Float>(m: M3) -> [[T; 3]; 3] {
    m.map(dn)
}

fn up3x3<T: Float>(m: [[T; 3]; 3]) -> M3 {
    m.map(up)
}

fn up4x4<T: Float>(m: [[T; 4]; 4]) -> M4 {
    m.map(up)
}

/// One generated module (`sv::f64`, ...), with values passed in `f64` and in storage order.
/// Arguments are converted to T, which is exact for the values the checks make (they are
/// rounded to T when they are made).
pub trait Api: 'static {
    const SCALAR: Scalar;
    const LAYOUT: Layout;
    /// `T::EPSILON`.
    const EPS: f64;
    /// Rounds an `f64` to the nearest T.
    fn round(x: f64) -> f64;
    fn identity() -> Q;
    fn dot(a: Q, b: Q) -> f64;
    fn inverse(q: Q) -> Q;
    fn mul(a: Q, b: Q) -> Q;
    fn left_matrix(a: Q) -> M4;
    fn right_matrix(b: Q) -> M4;
    fn rotate(q: Q, p: V) -> V;
    fn rotate_inverse(q: Q, p: V) -> V;
    fn normalize(q: Q) -> Q;
    fn try_normalize(q: Q) -> Option<Q>;
    fn try_inverse(q: Q) -> Option<Q>;
    fn from_rotation_vector(phi: V) -> Q;
    fn to_rotation_vector(q: Q) -> V;
    fn norm(q: Q) -> f64;
    fn norm_squared(q: Q) -> f64;
    fn conjugate(q: Q) -> Q;
    fn unit_inverse(q: Q) -> Q;
    fn cross(a: Q, b: Q) -> Q;
    fn from_axis_angle(axis: V, angle: f64) -> Q;
    fn try_from_rotation_matrix(m: M3) -> Option<Q>;
    fn to_rotation_matrix(q: Q) -> M3;
    fn from_rotation_matrix(m: M3) -> Q;
    fn derivative(q: Q, omega: V) -> Q;
    fn omega_matrix(omega: V) -> M4;
    fn angular_velocity(q: Q, q_dot: Q) -> V;
    fn step(q: Q, omega: V, h: f64) -> Q;
    fn integrate(q0: Q, omega: V, t: f64) -> Q;
    fn pow(q: Q, t: f64) -> Q;
    fn exp(q: Q) -> Q;
    fn log(q: Q) -> Q;
    fn slerp(q1: Q, q2: Q, lambda: f64) -> Q;
    fn slerp_shortest(q1: Q, q2: Q, lambda: f64) -> Q;
}

macro_rules! api {
    ($name:ident, $t:ident, $scalar:ident, $layout:expr, $l:ident) => {
        #[doc = concat!("The generated module `quatspec::", stringify!($l), "::", stringify!($t), "`.")]
        pub struct $name;
        impl Api for $name {
            const SCALAR: Scalar = Scalar::$scalar;
            const LAYOUT: Layout = $layout;
            const EPS: f64 = <$t>::EPSILON as f64;
            fn round(x: f64) -> f64 {
                <$t as Float>::from64(x).to64()
            }
            fn identity() -> Q {
                up(quatspec::$l::$t::identity())
            }
            fn dot(a: Q, b: Q) -> f64 {
                quatspec::$l::$t::dot(dn(a), dn(b)).to64()
            }
            fn inverse(q: Q) -> Q {
                up(quatspec::$l::$t::inverse(dn(q)))
            }
            fn mul(a: Q, b: Q) -> Q {
                up(quatspec::$l::$t::mul(dn(a), dn(b)))
            }
            fn left_matrix(a: Q) -> M4 {
                up4x4(quatspec::$l::$t::left_matrix(dn(a)))
            }
            fn right_matrix(b: Q) -> M4 {
                up4x4(quatspec::$l::$t::right_matrix(dn(b)))
            }
            fn rotate(q: Q, p: V) -> V {
                up(quatspec::$l::$t::rotate(dn(q), dn(p)))
            }
            fn rotate_inverse(q: Q, p: V) -> V {
                up(quatspec::$l::$t::rotate_inverse(dn(q), dn(p)))
            }
            fn normalize(q: Q) -> Q {
                up(quatspec::$l::$t::normalize(dn(q)))
            }
            fn try_normalize(q: Q) -> Option<Q> {
                quatspec::$l::$t::try_normalize(dn(q)).map(up)
            }
            fn try_inverse(q: Q) -> Option<Q> {
                quatspec::$l::$t::try_inverse(dn(q)).map(up)
            }
            fn from_rotation_vector(phi: V) -> Q {
                up(quatspec::$l::$t::from_rotation_vector(dn(phi)))
            }
            fn to_rotation_vector(q: Q) -> V {
                up(quatspec::$l::$t::to_rotation_vector(dn(q)))
            }
            fn norm(q: Q) -> f64 {
                quatspec::$l::$t::norm(dn(q)).to64()
            }
            fn norm_squared(q: Q) -> f64 {
                quatspec::$l::$t::norm_squared(dn(q)).to64()
            }
            fn conjugate(q: Q) -> Q {
                up(quatspec::$l::$t::conjugate(dn(q)))
            }
            fn unit_inverse(q: Q) -> Q {
                up(quatspec::$l::$t::unit_inverse(dn(q)))
            }
            fn cross(a: Q, b: Q) -> Q {
                up(quatspec::$l::$t::cross(dn(a), dn(b)))
            }
            fn from_axis_angle(axis: V, angle: f64) -> Q {
                up(quatspec::$l::$t::from_axis_angle(
                    dn(axis),
                    <$t>::from64(angle),
                ))
            }
            fn try_from_rotation_matrix(m: M3) -> Option<Q> {
                quatspec::$l::$t::try_from_rotation_matrix(dn3x3(m)).map(up)
            }
            fn to_rotation_matrix(q: Q) -> M3 {
                up3x3(quatspec::$l::$t::to_rotation_matrix(dn(q)))
            }
            fn from_rotation_matrix(m: M3) -> Q {
                up(quatspec::$l::$t::from_rotation_matrix(dn3x3(m)))
            }
            fn derivative(q: Q, omega: V) -> Q {
                up(quatspec::$l::$t::derivative(dn(q), dn(omega)))
            }
            fn omega_matrix(omega: V) -> M4 {
                up4x4(quatspec::$l::$t::omega_matrix(dn(omega)))
            }
            fn angular_velocity(q: Q, q_dot: Q) -> V {
                up(quatspec::$l::$t::angular_velocity(dn(q), dn(q_dot)))
            }
            fn step(q: Q, omega: V, h: f64) -> Q {
                up(quatspec::$l::$t::step(dn(q), dn(omega), <$t>::from64(h)))
            }
            fn integrate(q0: Q, omega: V, t: f64) -> Q {
                up(quatspec::$l::$t::integrate(
                    dn(q0),
                    dn(omega),
                    <$t>::from64(t),
                ))
            }
            fn pow(q: Q, t: f64) -> Q {
                up(quatspec::$l::$t::pow(dn(q), <$t>::from64(t)))
            }
            fn exp(q: Q) -> Q {
                up(quatspec::$l::$t::exp(dn(q)))
            }
            fn log(q: Q) -> Q {
                up(quatspec::$l::$t::log(dn(q)))
            }
            fn slerp(q1: Q, q2: Q, lambda: f64) -> Q {
                up(quatspec::$l::$t::slerp(
                    dn(q1),
                    dn(q2),
                    <$t>::from64(lambda),
                ))
            }
            fn slerp_shortest(q1: Q, q2: Q, lambda: f64) -> Q {
                up(quatspec::$l::$t::slerp_shortest(
                    dn(q1),
                    dn(q2),
                    <$t>::from64(lambda),
                ))
            }
        }
    };
}

api!(SvF64, f64, F64, Layout::Sv, sv);
api!(SvF32, f32, F32, Layout::Sv, sv);
api!(VsF64, f64, F64, Layout::Vs, vs);
api!(VsF32, f32, F32, Layout::Vs, vs);

/// A generated module, by name, for callers outside this file (the tests).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Module {
    SvF64,
    SvF32,
    VsF64,
    VsF32,
}

impl Module {
    pub const ALL: [Module; 4] = [Module::SvF64, Module::SvF32, Module::VsF64, Module::VsF32];
}

/// The quaternion stored in `A`'s layout, given in mathematical order `[s, x, y, z]`, each
/// component rounded to A's scalar type.
pub fn store<A: Api>(m: Q) -> Q {
    let mut q = [0.0; 4];
    for (c, x) in m.iter().enumerate() {
        q[A::LAYOUT.storage_of(c)] = A::round(*x);
    }
    q
}

/// The mathematical components `[s, x, y, z]` of a quaternion stored in `A`'s layout.
fn math<A: Api>(q: &Q) -> Q {
    let l = A::LAYOUT;
    [
        q[l.storage_of(0)],
        q[l.storage_of(1)],
        q[l.storage_of(2)],
        q[l.storage_of(3)],
    ]
}

fn round3<A: Api>(v: V) -> V {
    v.map(A::round)
}

fn vector_part<A: Api>(q: &Q) -> V {
    let m = math::<A>(q);
    [m[1], m[2], m[3]]
}

// ---------------------------------------------------------------------------------------------
// Error model and exact measurements

/// γ(n) = n u / (1 - n u) with u = ε/2: the relative error bound of n roundings.
fn gamma(n: f64, eps: f64) -> f64 {
    let u = eps / 2.0;
    n * u / (1.0 - n * u)
}

/// A double-double number hi + lo, |lo| <= ulp(hi)/2.
#[derive(Clone, Copy, Debug)]
struct Dd {
    hi: f64,
    lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

impl Dd {
    const ONE: Dd = Dd { hi: 1.0, lo: 0.0 };

    fn norm(self) -> Dd {
        let (hi, lo) = two_sum(self.hi, self.lo);
        Dd { hi, lo }
    }

    fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        Dd {
            hi: s,
            lo: e + self.lo + o.lo,
        }
        .norm()
    }

    fn sub(self, o: Dd) -> Dd {
        self.add(Dd {
            hi: -o.hi,
            lo: -o.lo,
        })
    }

    fn mul(self, o: Dd) -> Dd {
        let p = self.hi * o.hi;
        let e = self.hi.mul_add(o.hi, -p);
        Dd {
            hi: p,
            lo: e + self.hi * o.lo + self.lo * o.hi,
        }
        .norm()
    }

    fn value(self) -> f64 {
        self.hi + self.lo
    }
}

/// Σ xᵢ², accurate to a few units in the last place of f64 (relative ~2⁻¹⁰⁴).
fn sumsq(v: &[f64]) -> Dd {
    v.iter().fold(Dd { hi: 0.0, lo: 0.0 }, |acc, &x| {
        let p = x * x;
        acc.add(Dd {
            hi: p,
            lo: x.mul_add(x, -p),
        })
    })
}

/// The power of two nearest below max|vᵢ| (1 for a zero or non-finite v): dividing by it is
/// exact, and keeps the squares of the harness's measurements inside f64's range.
fn pow2_scale(v: &[f64]) -> f64 {
    let m = v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    if !(m > 0.0 && m.is_finite()) {
        1.0
    } else if m < f64::MIN_POSITIVE {
        // Subnormal: dividing by 2^-1022 is exact and makes it normal.
        f64::MIN_POSITIVE
    } else {
        // m's exponent with a zero significand (2f64.powi would underflow to 0 below 2^-1023).
        f64::from_bits(m.to_bits() & 0x7FF0_0000_0000_0000)
    }
}

/// The Euclidean norm, for any finite v (the squares are taken of v scaled by a power of two).
fn norm(v: &[f64]) -> f64 {
    let k = pow2_scale(v);
    let w: Vec<f64> = v.iter().map(|x| x / k).collect();
    k * sumsq(&w).value().sqrt()
}

/// η = |q|² - 1, exactly up to f64 rounding of the result.
fn eta(q: &[f64]) -> f64 {
    sumsq(q).sub(Dd::ONE).value()
}

/// |a| - sqrt(target²) for the squared target given exactly: (|a|² - target²)/(|a| + target).
fn norm_minus(a: &[f64], target_sq: Dd) -> f64 {
    let sa = sumsq(a);
    sa.sub(target_sq).value() / (sa.value().sqrt() + target_sq.value().sqrt())
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    norm(&d)
}

/// max(a, b), NaN if either is (`f64::max` would drop a NaN and hide a non-finite side).
fn nmax(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// min(a, b), NaN if either is.
fn nmin(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.min(b)
    }
}

/// `out` equals `want` bit for bit (up to the sign of zero): tolerance 0.
fn exactly(out: &[f64], want: &[f64]) -> Compared {
    Compared::new(max_abs_diff(out, want), 0.0, out, want)
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, nmax)
}

fn neg(q: Q) -> Q {
    q.map(|x| -x)
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The angle between two nonzero 4-vectors, 2 atan2(|â - b̂|, |â + b̂|): accurate at 0 and π.
fn angle(a: &Q, b: &Q) -> f64 {
    let (na, nb) = (norm(a), norm(b));
    let ah = a.map(|x| x / na);
    let bh = b.map(|x| x / nb);
    let d: Vec<f64> = ah.iter().zip(&bh).map(|(x, y)| x - y).collect();
    let s: Vec<f64> = ah.iter().zip(&bh).map(|(x, y)| x + y).collect();
    2.0 * norm(&d).atan2(norm(&s))
}

/// The distance in [0, π] of two points at arc length x apart on a great circle.
fn wrap(x: f64) -> f64 {
    let r = x.abs().rem_euclid(2.0 * PI);
    r.min(2.0 * PI - r)
}

fn mat4(m: &M4) -> Mat<f64> {
    Mat::from_fn(4, 4, |i, j| m[i][j])
}

fn mat3(m: &M3) -> Mat<f64> {
    Mat::from_fn(3, 3, |i, j| m[i][j])
}

fn col4(q: &Q) -> Col<f64> {
    Col::from_fn(4, |i| q[i])
}

fn col_to_q(c: &Col<f64>) -> Q {
    [c[0], c[1], c[2], c[3]]
}

// ---------------------------------------------------------------------------------------------
// Comparison

/// Both sides of one case of a check, the error between them and the tolerance it must meet.
#[derive(Clone, Debug, PartialEq)]
pub struct Compared {
    pub error: f64,
    pub tolerance: f64,
    pub lhs: Vec<f64>,
    pub rhs: Vec<f64>,
}

impl Compared {
    fn new(error: f64, tolerance: f64, lhs: &[f64], rhs: &[f64]) -> Compared {
        // A NaN error (a side not finite) is as bad as an infinite one.
        let error = if error.is_nan() { f64::INFINITY } else { error };
        Compared {
            error,
            tolerance,
            lhs: lhs.to_vec(),
            rhs: rhs.to_vec(),
        }
    }

    /// Within tolerance (a NaN or infinite error never is).
    pub fn ok(&self) -> bool {
        self.error <= self.tolerance
    }
}

// ---------------------------------------------------------------------------------------------
// The properties, one function each, on inputs already stored in A's layout and scalar

/// |mul(a, b)| = |a| |b|.
///
/// Each output component is a sum of 4 products aᵢ b_π(i) over a permutation π, computed with
/// at most 4 roundings per term, so its error is ≤ γ(4) Σ|aᵢ b_π(i)| ≤ γ(4) |a||b|
/// (Cauchy-Schwarz); the error vector over 4 components is ≤ 2 γ(4) |a||b|, and the norm moves
/// by at most that. |a||b| is measured exactly, so unit inputs rounded to T need no extra term.
fn mul_norm<A: Api>(&(a, b): &(Q, Q)) -> Option<Compared> {
    let out = A::mul(a, b);
    let target_sq = sumsq(&a).mul(sumsq(&b));
    let target = target_sq.value().sqrt();
    let err = norm_minus(&out, target_sq).abs() / target;
    let tol = 2.0 * gamma(4.0, A::EPS);
    Some(Compared::new(err, tol, &[norm(&out)], &[target]))
}

/// left_matrix(a)·b = mul(a, b), the product taken by faer in f64 in layout order.
///
/// The matrix entries are copies and negations of a (exact). Each component of either side is a
/// sum of 4 products over a permutation: ≤ γ(4)|a||b| for the generated mul in T and
/// ≤ γ(4)|a||b| in f64 for faer (at most 4 roundings per term, fewer with FMA).
fn left_matrix_product<A: Api>(&(a, b): &(Q, Q)) -> Option<Compared> {
    let lhs = col_to_q(&(mat4(&A::left_matrix(a)) * col4(&b)));
    let rhs = A::mul(a, b);
    let err = max_abs_diff(&lhs, &rhs) / (norm(&a) * norm(&b));
    let tol = gamma(4.0, A::EPS) + gamma(4.0, EPS64);
    Some(Compared::new(err, tol, &lhs, &rhs))
}

/// right_matrix(b)·a = mul(a, b): the same bound as for left_matrix.
fn right_matrix_product<A: Api>(&(a, b): &(Q, Q)) -> Option<Compared> {
    let lhs = col_to_q(&(mat4(&A::right_matrix(b)) * col4(&a)));
    let rhs = A::mul(a, b);
    let err = max_abs_diff(&lhs, &rhs) / (norm(&a) * norm(&b));
    let tol = gamma(4.0, A::EPS) + gamma(4.0, EPS64);
    Some(Compared::new(err, tol, &lhs, &rhs))
}

/// |rotate(q, p)| = |p| for unit q.
///
/// The code computes t = 2(v × p) as (v + v) × p (each component 2 products of a doubled
/// component and a subtraction: error ≤ γ(2)·2|v||p|) and p + s t + v × t: per component 4
/// terms of total size ≤ |p| + 2|s||v||p| + 2|v|²|p| ≤ 4|p|, each with ≤ 3 roundings
/// (≤ 4γ(3)|p|), plus t's error carried by |s| + 2|v| (≤ 5γ(2)|p|). Over 3 components:
/// √3 (4γ(3) + 5γ(2)) |p|.
/// For a non-unit q the formula is q p q* + (1 - |q|²) p, whose norm is within 2|η||p| of |p|.
fn rotate_norm<A: Api>(&(q, p): &(Q, V)) -> Option<Compared> {
    let out = A::rotate(q, p);
    let np = norm(&p);
    let err = if np > 0.0 {
        norm_minus(&out, sumsq(&p)).abs() / np
    } else {
        norm(&out)
    };
    let tol = SQRT3 * (4.0 * gamma(3.0, A::EPS) + 5.0 * gamma(2.0, A::EPS)) + 2.0 * eta(&q).abs();
    Some(Compared::new(err, tol, &[norm(&out)], &[np]))
}

/// A double-double number from an f64, exactly.
fn dd(x: f64) -> Dd {
    Dd { hi: x, lo: 0.0 }
}

/// A bound on the error of the double-double references below and of the distance taken to
/// them, relative to the sizes they combine: the double-double steps (at most 50, each ≤ 2ε₆₄²
/// of its operands' size) are far below the reference's rounding to f64 (ε₆₄/2 per component)
/// and the f64 distance (a difference and the norm, ε₆₄ more): 2ε₆₄ in all.
const DD_REFERENCE_ERROR: f64 = 2.0 * EPS64 + 100.0 * EPS64 * EPS64;

/// The Hamilton product (i j = k) in double-double, on components in math order (s, x, y, z),
/// written out here from its definition, independently of the spec and the generated code.
fn hamilton_dd(a: [Dd; 4], b: [Dd; 4]) -> [Dd; 4] {
    let t = |i: usize, j: usize| a[i].mul(b[j]);
    [
        t(0, 0).sub(t(1, 1)).sub(t(2, 2)).sub(t(3, 3)),
        t(0, 1).add(t(1, 0)).add(t(2, 3)).sub(t(3, 2)),
        t(0, 2).sub(t(1, 3)).add(t(2, 0)).add(t(3, 1)),
        t(0, 3).add(t(1, 2)).sub(t(2, 1)).add(t(3, 0)),
    ]
}

/// A quaternion stored in A's layout, as double-double components in math order.
fn math_dd<A: Api>(q: &Q) -> [Dd; 4] {
    std::array::from_fn(|c| dd(q[A::LAYOUT.storage_of(c)]))
}

/// q ⊗ (0, p) ⊗ q* + (1 - |q|²) p in double-double, from [`hamilton_dd`]: the rotation of p
/// for a unit q, and for a q that is unit only to rounding (|q|² = 1 + η) what the generated
/// formula p + 2s(v × p) + 2v × (v × p) means exactly (it is q p q* + (1 - |q|²) p).
fn rotation_reference<A: Api>(q: &Q, p: &V) -> V {
    let qm = math_dd::<A>(q);
    let conj = [
        qm[0],
        dd(0.0).sub(qm[1]),
        dd(0.0).sub(qm[2]),
        dd(0.0).sub(qm[3]),
    ];
    let pure = [dd(0.0), dd(p[0]), dd(p[1]), dd(p[2])];
    let r = hamilton_dd(hamilton_dd(qm, pure), conj);
    let n2 = qm.iter().fold(dd(0.0), |a, c| a.add(c.mul(*c)));
    let k = Dd::ONE.sub(n2);
    std::array::from_fn(|i| r[i + 1].add(k.mul(dd(p[i]))).value())
}

/// rotate(q, p) = q ⊗ (0, p) ⊗ q*, the sandwich taken with the Hamilton product written out
/// in double-double ([`rotation_reference`]): the rotation's direction, not only its norm.
///
/// The generated error is that of [`rotate_norm`]'s derivation, per component 4γ(3) + 5γ(2)
/// relative to |p| over terms of total size ≤ |p|(1 + 3|q|²) ≤ 4|p|(1 + |η|): over 3
/// components √3(4γ(3) + 5γ(2))(1 + |η|)|p|; the reference adds [`DD_REFERENCE_ERROR`].
fn rotate_sandwich<A: Api>(&(q, p): &(Q, V)) -> Option<Compared> {
    sandwich::<A>(A::rotate(q, p), rotation_reference::<A>(&q, &p), &q, &p)
}

/// A rotated vector against its reference, relative to |p|, with rotate's bound.
fn sandwich<A: Api>(out: V, want: V, q: &Q, p: &V) -> Option<Compared> {
    let np = norm(p);
    let err = if np > 0.0 {
        dist(&out, &want) / np
    } else {
        norm(&out)
    };
    let tol = SQRT3 * (4.0 * gamma(3.0, A::EPS) + 5.0 * gamma(2.0, A::EPS)) * (1.0 + eta(q).abs())
        + DD_REFERENCE_ERROR;
    Some(Compared::new(err, tol, &out, &want))
}

/// to_rotation_matrix(q)·p (in double-double) = q ⊗ (0, p) ⊗ q* ([`rotation_reference`]):
/// R, not Rᵀ, acting on column vectors.
///
/// For a q that is unit only to rounding the formula is exactly R = (1 + η)R̂ - ηI, so R p is
/// the reference. Each entry errs by ≤ δ = 5u over terms scaled by ≤ 1 + 2|η|
/// ([`rotation_matrix_entry_error`]); a component of R p by ≤ δ Σⱼ|pⱼ| ≤ √3 δ |p|, the vector by
/// ≤ 3δ|p| = 15u(1 + 2|η|)|p|; the reference adds [`DD_REFERENCE_ERROR`].
fn rotation_matrix_applies_the_rotation<A: Api>(&(q, p): &(Q, V)) -> Option<Compared> {
    let r = A::to_rotation_matrix(q);
    let rp: V = std::array::from_fn(|i| {
        (0..3)
            .fold(dd(0.0), |a, j| a.add(dd(r[i][j]).mul(dd(p[j]))))
            .value()
    });
    let want = rotation_reference::<A>(&q, &p);
    let np = norm(&p);
    let err = if np > 0.0 {
        dist(&rp, &want) / np
    } else {
        norm(&rp)
    };
    let tol = 3.0 * rotation_matrix_entry_error(A::EPS) * (1.0 + 2.0 * eta(&q).abs())
        + DD_REFERENCE_ERROR;
    Some(Compared::new(err, tol, &rp, &want))
}

/// inverse(q) ⊗ q = 1, the product taken with [`hamilton_dd`], for q of every magnitude the
/// type holds with its inverse (undefined where 1/|q| overflows T).
///
/// In the safe range each component is q*ᵢ/|q|² with |q|² to γ(4) and one division: relative
/// error ≤ γ(5). Outside it r = q/m, (r*/|r|²)/m: one rounding for r, γ(4) for |r|², one for
/// each division: ≤ γ(7). With inverse = q*/|q|² (1 + θᵢ), |θᵢ| ≤ γ(7), the product is
/// 1 + E ⊗ q with |E| ≤ γ(7)/|q|, so |inverse(q) ⊗ q - 1| ≤ γ(7). Where q⁻¹ is subnormal (|q|
/// above half T's largest number) each component is off by up to half the least subnormal
/// more, |E| by up to the least subnormal, and the product by that times |q|; the reference
/// adds [`DD_REFERENCE_ERROR`].
fn inverse_times_q<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let inv = A::inverse(q);
    if A::round(1.0 / norm(&q)).is_infinite() {
        return None;
    }
    let prod = hamilton_dd(math_dd::<A>(&inv), math_dd::<A>(&q));
    let tol = gamma(7.0, A::EPS) + subnormal_floor::<A>(&q) + DD_REFERENCE_ERROR;
    Some(against_one(prod, tol))
}

/// A product in math order, rounded to f64, against the identity (1, 0, 0, 0).
fn against_one(prod: [Dd; 4], tol: f64) -> Compared {
    let got: Q = std::array::from_fn(|c| prod[c].value());
    let one = [1.0, 0.0, 0.0, 0.0];
    Compared::new(dist(&got, &one), tol, &got, &one)
}

/// T's least subnormal times |q|, |q| taken of q scaled by a power of two (it may overflow).
fn subnormal_floor<A: Api>(q: &Q) -> f64 {
    let k = pow2_scale(q);
    t_limits::<A>().1 * k * norm(&q.map(|c| c / k))
}

/// pow(q, -2) ⊗ q ⊗ q = 1, the products taken with [`hamilton_dd`] of pow(q, -2) k² and q/k
/// twice (k a power of two near |q|: exact, and no square of |q| overflows f64), for q of
/// every magnitude whose |q|⁻² is a normal number of T: outside the safe range the negative
/// power's magnitude is k' (k' (|q/m|^-2 unit)) with k' = m⁻¹, which stays finite where m⁻²
/// alone overflows. pow(q, -2) is q⁻² to P(2) relative ([`pow_error`]), so the product is 1 to
/// P(2); the reference adds [`DD_REFERENCE_ERROR`].
fn pow_minus_two<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let k = pow2_scale(&q);
    let w = q.map(|c| c / k);
    let n = norm(&w);
    // |q|⁻² = (k n)⁻², a normal number of T or not.
    let inv2 = 1.0 / (k * n) / (k * n);
    if !(inv2 >= t_limits::<A>().2 && A::round(inv2).is_finite()) {
        return None;
    }
    let p = A::pow(q, -2.0).map(|c| c * k * k);
    let ww = hamilton_dd(math_dd::<A>(&w), math_dd::<A>(&w));
    let prod = hamilton_dd(math_dd::<A>(&p), ww);
    Some(against_one(
        prod,
        pow_error(2.0, A::EPS) + DD_REFERENCE_ERROR,
    ))
}

/// The quaternion conjugate of one stored in A's layout: its vector components negated.
fn conjugate_stored<A: Api>(q: &Q) -> Q {
    let mut c = *q;
    for k in 1..4 {
        let i = A::LAYOUT.storage_of(k);
        c[i] = -c[i];
    }
    c
}

/// rotate_inverse(q, p) = q* ⊗ (0, p) ⊗ q ([`rotation_reference`] of the conjugate). The code is
/// p - s t + v × t with t = 2(v × p): rotate's steps with s, v of q* (negations are exact), so
/// the bound of [`rotate_sandwich`].
fn rotate_inverse_sandwich<A: Api>(&(q, p): &(Q, V)) -> Option<Compared> {
    let want = rotation_reference::<A>(&conjugate_stored::<A>(&q), &p);
    sandwich::<A>(A::rotate_inverse(q, p), want, &q, &p)
}

/// normalize(q) = q/|q| for q of every magnitude the type holds, subnormal components and
/// |q|² past the largest finite number included (|q| measured exactly, [`norm`]).
///
/// Inside the safe range each component is qᵢ (1/√n2) with n2 = |q|²(1 + θ), |θ| ≤ γ(4) (four
/// squares and three sums of positive terms): √ halves θ and adds u, the reciprocal and the
/// product a u each, so the relative error per component, and of the vector against |q̂| = 1,
/// is ≤ γ(4)/2 + γ(3). Outside it q is first scaled by a power of two k, exactly but for
/// components that fall below the smallest normal number when k < 1, each off by at most
/// 2^-150 (f32) or 2^-1075 (f64) against |k q| ≥ 2^-42 (f32) or 2^-461 (f64), which is below u²;
/// then the same steps. The reference w/|w| with w = q/2^k exact (f64, |w| to 1.5 ε₆₄, the
/// quotient to ε₆₄/2) adds 2 ε₆₄.
fn normalize_direction<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let out = A::normalize(q);
    if !(norm(&q) > 0.0 && finite(&q)) {
        // Zero and non-finite q have no direction (normalize gives NaN there, as documented).
        return None;
    }
    // q scaled exactly by a power of two first: |q| itself may be a subnormal of few bits.
    let k = pow2_scale(&q);
    let w: Q = q.map(|x| x / k);
    let n = norm(&w);
    let want: Q = w.map(|x| x / n);
    let err = dist(&out, &want);
    let u = A::EPS / 2.0;
    let tol = gamma(4.0, A::EPS) / 2.0 + gamma(3.0, A::EPS) + u * u + 2.0 * EPS64;
    Some(Compared::new(err, tol, &out, &want))
}

/// try_normalize(q) is `None` exactly where |q| is 0 or not finite in T (|q| measured exactly
/// and rounded to T), and `Some(normalize(q))` bit for bit elsewhere.
fn try_normalize_guard<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    guarded::<A>(A::try_normalize(q), A::normalize(q), &q)
}

/// try_inverse(q): `None` exactly where |q| is 0 or not finite in T, else `Some(inverse(q))` bit
/// for bit.
fn try_inverse_guard<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    guarded::<A>(A::try_inverse(q), A::inverse(q), &q)
}

/// A checked function's result against its guard "|q| finite and nonzero" and its unchecked
/// function: error 0 or ∞. Within 3ε of T's largest finite number, where the generated norm
/// may round either way: undefined.
fn guarded<A: Api>(got: Option<Q>, unchecked: Q, q: &Q) -> Option<Compared> {
    let n = norm(q);
    let in_t = A::round(n);
    // The generated norm is within 5u = 2.5ε of |q| ([`norm_error`]): within 3ε of T's largest
    // number either side it may round either way.
    let above = !A::round(n * (1.0 + 3.0 * A::EPS)).is_finite();
    let below = !A::round(n * (1.0 - 3.0 * A::EPS)).is_finite();
    if above != below {
        return None;
    }
    let want_some = in_t.is_finite() && n > 0.0;
    Some(checked_answer(
        got,
        &unchecked,
        want_some,
        !want_some,
        &[],
        &[],
    ))
}

/// A checked function's answer against the expected one: `Some` of the unchecked function's
/// result bit for bit where `want_some`, `None` where `want_none`; error 0 or ∞. The sides
/// shown are 1 for `Some` and 0 for `None`, then `extra`.
fn checked_answer(
    got: Option<Q>,
    unchecked: &Q,
    want_some: bool,
    want_none: bool,
    extra_got: &[f64],
    extra_want: &[f64],
) -> Compared {
    let ok = match got {
        Some(r) => {
            want_some
                && r.iter()
                    .zip(unchecked)
                    .all(|(a, b)| a.to_bits() == b.to_bits())
        }
        None => want_none,
    };
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    let lhs: Vec<f64> = [flag(got.is_some())]
        .iter()
        .chain(extra_got)
        .copied()
        .collect();
    let rhs: Vec<f64> = [flag(want_some)]
        .iter()
        .chain(extra_want)
        .copied()
        .collect();
    Compared::new(if ok { 0.0 } else { f64::INFINITY }, 0.0, &lhs, &rhs)
}

/// to_rotation_vector(q) = to_rotation_vector(-q), bit for bit up to the sign of zero: the
/// code's sign and direction both flip with q.
fn rotation_vector_of_minus_q<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let a = A::to_rotation_vector(q);
    let b = A::to_rotation_vector(neg(q));
    Some(exactly(&a, &b))
}

/// |to_rotation_vector(q)| ≤ π, and from_rotation_vector(to_rotation_vector(q)) = ±q, for unit q.
///
/// Write q = ±(cos α, sin α û), α = atan2(|v|, |s|) in [0, π/2]. |v| comes with relative
/// error ≤ 2.5u (√ of a sum of three squares), which moves α by ≤ |s||v| 2.5u ≤ 1.25u; atan2
/// adds ≤ 1 ulp ≤ 2u α; the direction û ≤ 3.5u, the product θ û one u more. So |φ| ≤ 2α̂(1 + 4.5u)
/// ≤ π + 2(1.25u + πu) + 4.5πu = π + (2.5 + 6.5π)u < π + 23u, the first claim's tolerance.
/// Back, |φ| gains 2.5u relative (≤ 2.5πu/2 in the half angle), cos and sin ≤ 1 ulp each (2u),
/// the quotient and the product 2u: the half angle is off by ≤ e = 1.25u + πu + 4.5πu/2 +
/// 2.5πu/2 = (1.25 + 4.5π)u < 15.4u, the scalar part by ≤ e + 2u, the vector part by
/// ≤ e + 2u + 3.5u + 2u, in all ≤ √(17.4² + 22.9²) u < 29u;
/// a q that is unit only to rounding adds |η|/2, and the result's distance to q is measured
/// exactly up to ε₆₄.
fn rotation_vector_round_trip<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let phi = A::to_rotation_vector(q);
    let back = A::from_rotation_vector(phi);
    let u = A::EPS / 2.0;
    let over = norm(&phi) - std::f64::consts::PI;
    let err = nmin(dist(&back, &q), dist(&back, &neg(q)));
    let tol = 29.0 * u + eta(&q).abs() / 2.0 + 2.0 * EPS64;
    // Both claims in one error: the round trip's distance, and any excess of |φ| over π + 23u
    // (which would make the error infinite).
    let err = if over > 23.0 * u { f64::INFINITY } else { err };
    Some(Compared::new(err, tol, &back, &q))
}

/// norm(q) = |q| for q of every magnitude, the ends of T included (|q| measured of q scaled
/// exactly): 5u relative ([`norm_error`]) plus half T's least subnormal where |q| is one; the
/// reference 2ε₆₄. Undefined where |q| is within that of T's largest number or past it.
fn norm_of_q<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    if !(finite(&q) && norm(&q) > 0.0) {
        return None;
    }
    let k = pow2_scale(&q);
    let nw = norm(&q.map(|c| c / k));
    let tol = norm_error(A::EPS) + 2.0 * EPS64;
    if overflows_within::<A>(k * nw, tol) {
        return None;
    }
    let got = A::norm(q);
    // In the scaled units, where nothing rounds (k is a power of two): the reference k |w| is
    // not formed, since for f64 T it would itself round to the subnormal grid.
    let grid = t_limits::<A>().1 / k * 0.5;
    let err = ((got / k - nw).abs() - grid).max(0.0) / nw;
    Some(Compared::new(err, tol, &[got], &[k * nw]))
}

/// norm_squared(q) = s² + |v|², the polynomial as written, where it and every nonzero square
/// are normal numbers of T: four squares and three sums of positive terms, γ(4) relative;
/// the reference is the double-double sum of the squares (f64 holds them for these q).
fn norm_squared_of_q<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let (max, _, min_normal) = t_limits::<A>();
    let want = sumsq(&q).value();
    let squares_normal = q.iter().all(|c| *c == 0.0 || c * c >= min_normal);
    if !(squares_normal && want >= min_normal && want * (1.0 + A::EPS) <= max) {
        return None;
    }
    let got = A::norm_squared(q);
    let err = (got - want).abs() / want;
    Some(Compared::new(
        err,
        gamma(4.0, A::EPS) + EPS64,
        &[got],
        &[want],
    ))
}

/// conjugate(q) and unit_inverse(q) negate the vector part and keep s, bit for bit (both
/// results in one: conjugate's components, then unit_inverse's).
fn conjugate_exactly<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let want = conjugate_stored::<A>(&q);
    let (c, u) = (A::conjugate(q), A::unit_inverse(q));
    let got: Vec<f64> = c.iter().chain(&u).copied().collect();
    let want: Vec<f64> = want.iter().chain(&want).copied().collect();
    let same = got
        .iter()
        .zip(&want)
        .all(|(a, b)| a.to_bits() == b.to_bits());
    Some(Compared::new(
        if same { 0.0 } else { f64::INFINITY },
        0.0,
        &got,
        &want,
    ))
}

/// cross(a, b) = ½(a ⊗ b - b* ⊗ a*), the table's row 5 as written, against the same expression
/// with [`hamilton_dd`]. Each generated product errs per component by ≤ γ(4)|a||b| (as in
/// [`mul_norm`]), their difference rounds once more (≤ u 2|a||b|), the ½ is exact: per component
/// (γ(4) + u)|a||b|, over 4 components 2(γ(4) + u)|a||b|; the reference adds
/// [`DD_REFERENCE_ERROR`] of |a||b|.
fn cross_as_the_table<A: Api>(&(a, b): &(Q, Q)) -> Option<Compared> {
    let (am, bm) = (math_dd::<A>(&a), math_dd::<A>(&b));
    let conj = |q: [Dd; 4]| {
        [
            q[0],
            dd(0.0).sub(q[1]),
            dd(0.0).sub(q[2]),
            dd(0.0).sub(q[3]),
        ]
    };
    let ab = hamilton_dd(am, bm);
    let ba = hamilton_dd(conj(bm), conj(am));
    let want: Q = std::array::from_fn(|c| {
        let i = A::LAYOUT.component_at(c);
        ab[i].sub(ba[i]).mul(dd(0.5)).value()
    });
    let got = A::cross(a, b);
    let scale = norm(&a) * norm(&b);
    if scale == 0.0 {
        return Some(exactly(&got, &want));
    }
    let err = dist(&got, &want) / scale;
    let tol = 2.0 * (gamma(4.0, A::EPS) + A::EPS / 2.0) + DD_REFERENCE_ERROR;
    Some(Compared::new(err, tol, &got, &want))
}

/// from_axis_angle(axis, θ) = (cos(θ/2), axis sin(θ/2)) against the same in f64: θ/2 is exact;
/// cos and sin ≤ 1 ulp (2u) each, the products by the axis u more, so ≤ √((2u)² + (3u)²) <
/// 3.7u (|axis| = 1 + O(u)); the f64 reference the same with ε₆₄ (its cos and sin for f64 T
/// are the very calls of the code, so there it agrees exactly).
fn axis_angle_reference<A: Api>(&(axis, angle): &(V, f64)) -> Option<Compared> {
    let h = angle / 2.0;
    let (sn, c) = h.sin_cos();
    let want = store_exact::<A>([c, axis[0] * sn, axis[1] * sn, axis[2] * sn]);
    let got = A::from_axis_angle(axis, angle);
    let err = dist(&got, &want);
    let tol = 3.7 * A::EPS / 2.0 + 2.0 * EPS64;
    Some(Compared::new(err, tol, &got, &want))
}

/// A quaternion given in math order, laid out in A's storage order without rounding.
fn store_exact<A: Api>(m: Q) -> Q {
    let mut q = [0.0; 4];
    for (c, x) in m.iter().enumerate() {
        q[A::LAYOUT.storage_of(c)] = *x;
    }
    q
}

/// try_from_rotation_matrix(m) against its guard, decided in double-double: every entry of
/// m mᵀ - 1 within sqrt(ε) and det m > 0 gives `Some(from_rotation_matrix(m))` bit for bit,
/// anything else `None`. The generated test forms m mᵀ to a few u, so within 1% of sqrt(ε)
/// (and for |det| < 0.01) either answer is allowed: undefined.
fn try_from_rotation_matrix_guard<A: Api>(&(m,): &(M3,)) -> Option<Compared> {
    let tol = A::EPS.sqrt();
    let mut worst = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let e = (0..3)
                .fold(dd(0.0), |a, k| a.add(dd(m[i][k]).mul(dd(m[j][k]))))
                .sub(dd(if i == j { 1.0 } else { 0.0 }))
                .value();
            worst = nmax(worst, e.abs());
        }
    }
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    let want_some = worst < 0.99 * tol && det > 0.01;
    let want_none = worst.is_nan() || worst > 1.01 * tol || det < -0.01;
    if !(want_some || want_none) {
        return None;
    }
    let got = A::try_from_rotation_matrix(m);
    let unchecked = A::from_rotation_matrix(m);
    Some(checked_answer(
        got,
        &unchecked,
        want_some,
        want_none,
        &[worst],
        &[tol],
    ))
}

/// The rotation matrix of a unit q (math order), R = I + 2s[v]ₓ + 2[v]ₓ², in f64.
fn rotation_matrix_of(q: &Q) -> M3 {
    let [s, x, y, z] = *q;
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - s * z),
            2.0 * (x * z + s * y),
        ],
        [
            2.0 * (x * y + s * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - s * x),
        ],
        [
            2.0 * (x * z - s * y),
            2.0 * (y * z + s * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// The entry error of to_rotation_matrix(q) for unit q: a diagonal entry 1 - ((2z)z + (2y)y)
/// has 2 product roundings on terms of total ≤ 2, one for their sum and one for 1 - sum: ≤ 5u;
/// an off-diagonal (2y)x ∓ (2z)s has terms of total ≤ 1 and 3 roundings: ≤ 3u.
fn rotation_matrix_entry_error(eps: f64) -> f64 {
    5.0 * eps / 2.0
}

/// R Rᵀ = I for R = to_rotation_matrix(q), q unit; R Rᵀ computed by faer in f64.
///
/// With entry errors ≤ δ = 5u, an entry Σₖ RᵢₖRⱼₖ moves by ≤ 2δ Σₖ|Rⱼₖ| ≤ 2√3 δ (rows of norm 1);
/// faer's f64 product adds ≤ γ₆₄(3) (Σₖ|RᵢₖRⱼₖ| ≤ 1). For non-unit q the formula gives exactly
/// R = (1 + η) R̂ - η I (R̂ the rotation of q/|q|), so R Rᵀ - I has entries ≤ 4|η|(1 + |η|).
fn rotation_matrix_orthogonal<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let r = mat3(&A::to_rotation_matrix(q));
    let p = &r * r.transpose();
    let mut err = 0.0f64;
    let mut lhs = Vec::with_capacity(9);
    for i in 0..3 {
        for j in 0..3 {
            let target = if i == j { 1.0 } else { 0.0 };
            err = nmax(err, (p[(i, j)] - target).abs());
            lhs.push(p[(i, j)]);
        }
    }
    let e = eta(&q).abs();
    let tol =
        2.0 * SQRT3 * rotation_matrix_entry_error(A::EPS) + gamma(3.0, EPS64) + 4.0 * e * (1.0 + e);
    let rhs = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    Some(Compared::new(err, tol, &lhs, &rhs))
}

/// det R = 1 for R = to_rotation_matrix(q), q unit; det by faer (LU with partial pivoting).
///
/// det moves by ≤ Σ|Cᵢⱼ| δ with cofactors C = R for a rotation: ≤ 3√3 δ, δ = 5u. faer's LU is
/// the exact LU of R + E with |E| ≤ γ₆₄(3)|L||U| (Higham Thm 9.3), |L| ≤ 1 and |U| ≤ 4 max|R|
/// (growth ≤ 2ⁿ⁻¹ for n = 3), so |E| ≤ 12 γ₆₄(3) entrywise, moving det by ≤ 3√3·12 γ₆₄(3);
/// the product of the 3 pivots adds γ₆₄(2). For non-unit q, R = (1 + η) R̂ - η I has
/// det = 1 + 2η(1 + η)(1 - cos θ): within 4|η|(1 + |η|) of 1.
fn rotation_matrix_determinant<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let r = mat3(&A::to_rotation_matrix(q));
    let det = r.determinant();
    let e = eta(&q).abs();
    let tol = 3.0 * SQRT3 * rotation_matrix_entry_error(A::EPS)
        + 3.0 * SQRT3 * 12.0 * gamma(3.0, EPS64)
        + gamma(2.0, EPS64)
        + 4.0 * e * (1.0 + e);
    Some(Compared::new((det - 1.0).abs(), tol, &[det], &[1.0]))
}

/// Rotations with |v| below this (angles below 2 asin(10⁻³) ≈ 0.11°) are not checked for
/// their axis: there the eigenvalue 1 is within 2·10⁻³ of the other two.
const AXIS_MIN_V: f64 = 1e-3;

/// The eigenvector of R = to_rotation_matrix(q) for the eigenvalue 1 is ±v/|v|, by faer's
/// eigendecomposition in f64.
///
/// R v = v holds exactly for the formula, unit q or not, and R = (1 + η) R̂ - η I has the
/// eigenvectors of R̂. The computed eigenvector is that of R + E with ‖E‖₂ ≤ ‖E‖_F ≤ 3δ = 15u
/// from the rounding of R's entries, plus faer's backward error, taken as 10 n² u₆₄ = 90 u₆₄
/// (Francis QR and the triangular eigenvector solve are backward stable with a small multiple
/// of n² u). R is normal with eigenvalues 1, e^(±iθ), so the eigenvalue 1 is separated by
/// gap = |1 - e^(iθ)| = 2|v|/|q|, and the eigenvector turns by at most
/// sin α ≤ ‖E‖/(gap - 2‖E‖); the chord between unit vectors is ≤ α ≤ (π/2) sin α. The
/// reference axis v/|v| and the normalization of the eigenvector add ≤ 3 ε₆₄.
fn rotation_matrix_axis<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let v = vector_part::<A>(&q);
    let (nv, nq) = (norm(&v), norm(&q));
    if nv < AXIS_MIN_V * nq {
        return None;
    }
    let axis = v.map(|x| x / nv);
    let r = mat3(&A::to_rotation_matrix(q));
    let evd = match r.eigen() {
        Ok(evd) => evd,
        Err(_) => return Some(Compared::new(f64::INFINITY, 0.0, &[], &axis)),
    };
    let s = evd.S().column_vector();
    let u = evd.U();
    let dist_to_one = |j: usize| (s[j].re - 1.0).hypot(s[j].im);
    let j = (0..3)
        .min_by(|&a, &b| dist_to_one(a).total_cmp(&dist_to_one(b)))
        .unwrap_or(0);
    // The eigenvector up to a complex factor: turn its largest entry real and positive.
    let k = (0..3)
        .max_by(|&a, &b| {
            u[(a, j)]
                .re
                .hypot(u[(a, j)].im)
                .total_cmp(&u[(b, j)].re.hypot(u[(b, j)].im))
        })
        .unwrap_or(0);
    let (pr, pi) = (u[(k, j)].re, u[(k, j)].im);
    let pn = pr.hypot(pi);
    let w: V = std::array::from_fn(|i| (u[(i, j)].re * pr + u[(i, j)].im * pi) / pn);
    let nw = norm(&w);
    let w = w.map(|x| x / nw);
    let err = nmin(dist(&w, &axis), dist(&w, &axis.map(|x| -x)));
    let e_norm = 3.0 * rotation_matrix_entry_error(A::EPS) + 90.0 * U64;
    let gap = 2.0 * nv / nq;
    let tol = PI / 2.0 * e_norm / (gap - 2.0 * e_norm) + 3.0 * EPS64;
    Some(Compared::new(err, tol, &w, &axis))
}

/// from_rotation_matrix(to_rotation_matrix(q)) = ±q, with s >= 0.
///
/// The arm takes r = sqrt(4c²) ≥ 1 for the component c it solves for (c² ≥ ¼: the larger of
/// the pair, x and y or z and s, with the larger sum of squares); its sensitivity to entry
/// errors ΔR is ≤ 0.75 ΔR for that component (3 entries, /4r) and
/// ≤ 2.5 ΔR for the others (k = 0.5/r ≤ 1/2 times a difference of 2 entries, plus that
/// difference, ≤ 2r|x|, times Δk): |Δq| ≤ √(0.75² + 3·2.5²) ΔR ≤ 4.4 ΔR. The input matrix is
/// R̂ + η(R̂ - I) + rounding: ΔR ≤ 5u + 2|η|. The method's own rounding: r has relative error
/// ≤ 7u (3 additions of entries of total ≤ 4, (1 ∓ R₃₃) ∓ (R₂₂ ∓ R₁₁), relative to r² ≥ 1,
/// halved by the square root, plus the root's rounding), c = 0.5 r so ≤ 7u, the others
/// k·(difference). f32's k = h/r: ≤ 7u + 1u, times the difference (1u) with its rounding (1u),
/// ≤ 10u. f64's k = (h/r²)·r (`over_root` in the spec): r² has relative error δ ≤ 12u, which
/// h/r² takes as -δ and r as δ/2, so k ≤ 6u + 3u (the division, the root, the product) and
/// k·(difference) ≤ 11u. Over 4 components ≤ √(7² + 3·11²) u ≤ 21u. And q differs from q/|q|
/// by |η|/2.
fn rotation_matrix_round_trip<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let out = A::from_rotation_matrix(A::to_rotation_matrix(q));
    let u = A::EPS / 2.0;
    let e = eta(&q).abs();
    let mut err = nmin(dist(&out, &q), dist(&out, &neg(q)));
    if math::<A>(&out)[0] < 0.0 {
        // The documented sign is s >= 0.
        err = f64::INFINITY;
    }
    let tol = 4.4 * (5.0 * u + 2.0 * e) + 0.5 * e + 21.0 * u;
    Some(Compared::new(err, tol, &out, &q))
}

/// 0.5·omega_matrix(ω)·q (faer, f64) = derivative(q, ω).
///
/// Each component of derivative is ½ times a sum of 3 products ω_a q_b with distinct b, so
/// ≤ ½ γ(3) |ω||q| (Cauchy-Schwarz; the factor ½ is exact); faer's f64 product sums 4 terms
/// (one a zero entry): ≤ ½ γ₆₄(4) |ω||q|. The error is measured relative to |ω||q|.
fn omega_matrix_product<A: Api>(&(q, omega): &(Q, V)) -> Option<Compared> {
    let lhs = col_to_q(&(mat4(&A::omega_matrix(omega)) * col4(&q))).map(|x| 0.5 * x);
    let rhs = A::derivative(q, omega);
    let scale = norm(&omega) * norm(&q);
    let d = max_abs_diff(&lhs, &rhs);
    let err = if scale > 0.0 { d / scale } else { d };
    let tol = 0.5 * (gamma(3.0, A::EPS) + gamma(4.0, EPS64));
    Some(Compared::new(err, tol, &lhs, &rhs))
}

/// angular_velocity(q, derivative(q, ω)) = ω for any nonzero q.
///
/// derivative: each component ≤ ½ γ(3)|ω||q|, so |Δq̇| ≤ γ(3)|ω||q|, which the map
/// q̇ ↦ vec(2 q̇ q⁻¹) turns into ≤ 2γ(3)|ω|. angular_velocity divides by |q|² (γ(4) for the
/// sum, one more rounding for the quotient: q⁻¹ to γ(5)) and sums 4 products over a
/// permutation (γ(3) per term), times 2 (exact): per component ≤ 2γ(8)|q̇||q⁻¹| = γ(8)|ω|,
/// over 3 components √3 γ(8)|ω|. Measured relative to |ω|.
fn angular_velocity_round_trip<A: Api>(&(q, omega): &(Q, V)) -> Option<Compared> {
    let out = A::angular_velocity(q, A::derivative(q, omega));
    let nw = norm(&omega);
    let d = dist(&out, &omega);
    let err = if nw > 0.0 { d / nw } else { d };
    let tol = SQRT3 * gamma(8.0, A::EPS) + 2.0 * gamma(3.0, A::EPS);
    Some(Compared::new(err, tol, &out, &omega))
}

/// The scalar part of 2 q̇ q⁻¹ is 0, with q̇ = derivative(q, ω) and the generated mul and
/// inverse.
///
/// Exactly it is 2(ṡ s + v̇·v)/|q|² = 0. Computed: mul's scalar part is a sum of 4 products
/// (γ(4)|q̇||q⁻¹| = ½γ(4)|ω|, times 2); q̇'s error |Δq̇| ≤ γ(3)|ω||q| enters as 2|Δq̇|/|q|;
/// inverse's components q/|q|² carry γ(5), entering as 2|q̇|γ(5)/|q| = γ(5)|ω|.
/// Total ≤ (γ(4) + 2γ(3) + γ(5)) |ω|, measured relative to |ω|.
fn angular_velocity_scalar_zero<A: Api>(&(q, omega): &(Q, V)) -> Option<Compared> {
    let p = A::mul(A::derivative(q, omega), A::inverse(q)).map(|x| 2.0 * x);
    let s = math::<A>(&p)[0];
    let nw = norm(&omega);
    let err = if nw > 0.0 { s.abs() / nw } else { s.abs() };
    let tol = gamma(4.0, A::EPS) + 2.0 * gamma(3.0, A::EPS) + gamma(5.0, A::EPS);
    Some(Compared::new(err, tol, &[s], &[0.0]))
}

/// The bound on ||r| - 1| for the rotation factor r = (cos x, sin(x) ẑ) that integrate builds,
/// x = ½ h |ω|, and on |r̂ - r(x̂)|.
///
/// x is computed as 0.5·n̂·h with n̂ = sqrt(Σω²): relative error ρ ≤ γ(3)/2 + 2u = 3.5u
/// ([`half_angle_relative_error`]). cos x̂ to 2u; the vector part sin(x̂)·û with û = ω/n̂ (the
/// spec's `unit_or_zero`, the same n̂) to σ ≤ 2u (sin) + u (the product) + u (the quotient) +
/// 2.5u (n̂ = |ω|(1 + 2.5u): γ(3)/2 and the square root's u), that is 6.5u; where ω is scaled by
/// its largest component first (`length_scaled`, for |ω|² outside the safe range), n̂ is within
/// 4.5u (the three quotients by m, γ(3)/2, the square root and the product by m) and σ within
/// 8.5u. So |r̂|² = cos² x̂ (1 + 2u)² + sin² x̂ (1 + σ)² is within 2·8.5u of 1, whatever the size
/// of x, and r̂ within 8.5u of r(x̂) in norm and direction (each û component's own quotient
/// rounding is in the u above). At ω = 0 the vector part is 0 exactly (sin x̂ times 0/(0 + 1)).
fn rotation_factor_deviation(eps: f64) -> f64 {
    8.5 * eps / 2.0
}

/// The relative error 3.5u of the computed half angle x = ½ h|ω|.
fn half_angle_relative_error(eps: f64) -> f64 {
    3.5 * eps / 2.0
}

/// step computes the factor r̃ = (1 - â, v̂) from one sincos of the quarter angle ŷ = fl(¼|ω|h)
/// = x̂/2 (exactly half of integrate's x̂: the same rounding, scaled by a power of two):
/// â = 2 sin²ŷ = 1 - cos x̂ without cancellation and v̂ = 2 cos ŷ sin ŷ · û = sin x̂ · û with
/// û = ω/n̂ (integrate's, [`rotation_factor_deviation`]); and then q + (r̃ - 1) ⊗ q, never
/// forming 1 - â.
///
/// Its deviation from a unit factor: with A = 1 - cos x̂, â = A(1 + δa), |δa| ≤ 5u (sin's 2u
/// twice and the product), and K = |v̂|² = sin²x̂ (1 + δK), |δK| ≤ 2·11.5u = 23u (v̂'s
/// components: sin's and cos's 2u each, their product, the product by û: 6u, the doubling
/// exact; and |û| - 1 within 3.5u, 5.5u where ω is scaled first). Since (1 - A)² + sin²x̂ = 1 exactly,
/// |r̃|² - 1 = â² - 2â + K = -2A cos x̂ δa + sin²x̂ δK to first order, and sin²x̂ = A(2 - A) ≤ 2A:
/// ||r̃|² - 1| ≤ 56u A, so ||r̃| - 1| ≤ 28u A = 14u |r(x̂) - 1|² (|r - 1|² = 2A): at most
/// 14u m², m a bound on |r̃ - 1| ([`step_delta_bound`]), which is at most 56u (A ≤ 2).
fn step_factor_deviation(m: f64, eps: f64) -> f64 {
    14.0 * eps / 2.0 * (m * m).min(4.0)
}

/// A bound on |r̃ - 1| for step's factor at x = ½ h|ω| (exact): |r(x̂) - 1| = 2|sin(x̂/2)| ≤
/// 2|sin(x/2)| + ρx with the half angle's error ρ = 3.5u, at most 2; and |r̃ - r(x̂)| ≤ 16u
/// (the scalar part A δa ≤ 10u, the vector part sin x̂ · 11.5u ([`step_factor_deviation`]):
/// √(10² + 11.5²) < 16).
fn step_delta_bound(x: f64, eps: f64) -> f64 {
    let u = eps / 2.0;
    (2.0 * (x / 2.0).sin().abs() + half_angle_relative_error(eps) * x).min(2.0)
        + STEP_FACTOR_ERROR * u
}

/// |r̃ - r(x̂)| for step's factor, in units of u ([`step_delta_bound`]).
const STEP_FACTOR_ERROR: f64 = 16.0;

/// The rounding of step's last stage, relative to |q|: each component of (r̃ - 1) ⊗ q is a sum
/// of 4 products over a permutation with ≤ 3 roundings per term (γ(3) |r̃ - 1||q|, 2γ(3) m |q|
/// over 4 components), and adding it to q rounds once more (u |q + D|).
fn step_rounding(m: f64, eps: f64) -> f64 {
    2.0 * gamma(3.0, eps) * m + eps / 2.0 * (1.0 + step_factor_deviation(m, eps))
}

/// |step(q, ω, h)| = |q| (q any nonzero quaternion): ||r̃| - 1| ≤ 14u m² and the last
/// stage's rounding 2γ(3) m + u(1 + ...) ([`step_factor_deviation`], [`step_rounding`]).
fn step_norm<A: Api>(&(q, omega, h): &(Q, V, f64)) -> Option<Compared> {
    let out = A::step(q, omega, h);
    let nq = norm(&q);
    let err = norm_minus(&out, sumsq(&q)).abs() / nq;
    let m = step_delta_bound(0.5 * h.abs() * norm(&omega), A::EPS);
    let tol = step_factor_deviation(m, A::EPS) + step_rounding(m, A::EPS);
    Some(Compared::new(err, tol, &[norm(&out)], &[nq]))
}

/// |integrate(q0, ω, t)| = |q0|: integrate is the Hamilton product r ⊗ q0 with
/// r = (cos x, (t/2) sinc(x) ω), the matrix cos x + (t/2) sinc(x) Ω(ω) applied as the spec's
/// `mul`: each component a sum of 4 products with ≤ 3 roundings per term, within the γ(4) of
/// [`mul_norm`].
fn integrate_norm<A: Api>(&(q, omega, t): &(Q, V, f64)) -> Option<Compared> {
    let out = A::integrate(q, omega, t);
    let nq = norm(&q);
    let err = norm_minus(&out, sumsq(&q)).abs() / nq;
    let r = rotation_factor_deviation(A::EPS);
    let tol = r + 2.0 * gamma(4.0, A::EPS) * (1.0 + r);
    Some(Compared::new(err, tol, &[norm(&out)], &[nq]))
}

/// step(q, ω, h) = integrate(q, ω, h).
///
/// Both represent the same angle: step's quarter angle ŷ is exactly half of integrate's x̂
/// (the same length of ω, scaled by ¼ and ½), and both take the same û = ω/n̂. integrate
/// applies (ĉ, k) with ĉ = cos x̂ to 2u and k = sin x̂ · û to 3u (sin and the product), step
/// (1 - â, v̂) with â = (1 - cos x̂)(1 + 5u) and v̂ = sin x̂ · û to 6u
/// ([`step_factor_deviation`]): the scalar parts differ by ≤ 5u·2 + 2u = 12u, the vector parts
/// by ≤ 9u |û| (|û| within 5.5u of 1), so the factors by ≤ √(12² + 9²)u = 15u (to first
/// order; 15.1u with |û|), which moves a component by ≤ 15.1u|q|. Rounding per component:
/// integrate's products (as `mul`) ≤ γ(4)|r||q|; step's last stage ≤ γ(3) m |q| + u|q| (m from
/// [`step_delta_bound`]). Measured componentwise relative to |q|.
fn step_equals_integrate<A: Api>(&(q, omega, h): &(Q, V, f64)) -> Option<Compared> {
    let a = A::step(q, omega, h);
    let b = A::integrate(q, omega, h);
    let err = max_abs_diff(&a, &b) / norm(&q);
    let eps = A::EPS;
    let u = eps / 2.0;
    let m = step_delta_bound(0.5 * h.abs() * norm(&omega), eps);
    let tol = 15.1 * u
        + gamma(4.0, eps) * (1.0 + rotation_factor_deviation(eps))
        + gamma(3.0, eps) * m
        + u * (1.0 + step_factor_deviation(m, eps));
    Some(Compared::new(err, tol, &a, &b))
}

/// Central finite difference of f(q0, ω, ·) at t against derivative(f(q0, ω, t), ω).
///
/// The exact q(τ) = exp(τΩ/2) q0 has |q⁽ᵏ⁾| = wᵏ|q0| with w = |ω|/2 (Ω² = -|ω|²). All the
/// terms below are relative to |q0|:
/// - truncation of the central difference with half-width hh: hh² |q'''|/6 = hh² w³/6;
/// - evaluation error of f at τ, E(τ): the factor r is off by ρ x in angle (ρ = 3.5u,
///   x = w|τ|) and by a constant: for integrate R = 8.5u in norm and direction, and the
///   product adds 2γ(4)(1 + R); for step 16u ([`step_delta_bound`]), and the last stage adds
///   step_rounding(2 + 16u);
/// - the difference quotient turns the two evaluation errors into (E(τ₊) + E(τ₋))/(2 hh);
///   τ± are the T values nearest t ± h and the quotient divides by their actual difference;
/// - the derivative side: derivative is w-Lipschitz (|½(0, ω) ⊗ Δq| = w|Δq|), so the error
///   of the evaluated point gives w E(t), and its own rounding ≤ 2γ(3) w (1 + R);
/// - the f64 subtraction and division of the quotient: ≤ 2 ε₆₄ w.
///
/// Step: the error E/h + h² w³/6 is least at h = cbrt(3E/w³); for w < 1 the truncation is
/// smaller still, so h = cbrt(3 E(t)) / max(w, 1), of the order cbrt(ε) as it should be.
fn finite_difference<A: Api>(
    q0: Q,
    omega: V,
    t: f64,
    f: fn(Q, V, f64) -> Q,
    is_step: bool,
) -> Option<Compared> {
    let eps = A::EPS;
    let u = eps / 2.0;
    let w = norm(&omega) / 2.0;
    let r = rotation_factor_deviation(eps);
    let rho = half_angle_relative_error(eps);
    let constant = if is_step {
        STEP_FACTOR_ERROR * u + step_rounding(2.0 + STEP_FACTOR_ERROR * u, eps)
    } else {
        r + 2.0 * gamma(4.0, eps) * (1.0 + r)
    };
    let e_eval = |tau: f64| constant + rho * w * tau.abs();
    let h = (3.0 * e_eval(t)).cbrt() / w.max(1.0);
    let (tp, tm) = (A::round(t + h), A::round(t - h));
    let hh = (tp - tm) / 2.0;
    if hh <= 0.0 {
        return None;
    }
    let (qp, qm) = (f(q0, omega, tp), f(q0, omega, tm));
    let fd: Q = std::array::from_fn(|i| (qp[i] - qm[i]) / (tp - tm));
    let d = A::derivative(f(q0, omega, t), omega);
    let err = dist(&fd, &d) / norm(&q0);
    let tol = hh * hh * w * w * w / 6.0
        + (e_eval(tp) + e_eval(tm)) / (2.0 * hh)
        + w * e_eval(t)
        + 2.0 * gamma(3.0, eps) * w * (1.0 + r)
        + 2.0 * EPS64 * w;
    // Where the tolerance is not well below the derivative's own size w|q0|, the difference
    // quotient cannot tell the derivative from 0 (f32 with |ω| below about 1e-4): such a case
    // shows nothing and counts as undefined. At ω = 0 the case still shows that f does not move.
    if w > 0.0 && tol >= 0.5 * w {
        return None;
    }
    Some(Compared::new(err, tol, &fd, &d))
}

fn integrate_derivative<A: Api>(&(q0, omega, t): &(Q, V, f64)) -> Option<Compared> {
    finite_difference::<A>(q0, omega, t, A::integrate, false)
}

fn step_derivative<A: Api>(&(q, omega, h): &(Q, V, f64)) -> Option<Compared> {
    finite_difference::<A>(q, omega, h, A::step, true)
}

/// The relative error bound of the generated |q|: sqrt(s² + |v|²) to 3u (γ(4)/2 + u) where
/// |q|² is inside (ε², 1/ε²), and m·sqrt(Σ(qᵢ/m)²) with m = max|qᵢ| to 5u outside (one more
/// rounding for the quotients, one for the product by m).
fn norm_error(eps: f64) -> f64 {
    5.0 * eps / 2.0
}

/// The relative error bound P(t) of pow(q, t), relative to |q|^t.
///
/// |q| is computed to 5u ([`norm_error`]), so powf(|q|, t) is off by 5u|t| + 2u (powf's
/// ulp). The half angle A = atan2(n̂, s) with n̂ = |v| to 2.5u: the perturbation of n̂ turns the
/// angle by ≤ 1.25u, atan2 errs by ≤ 2u·A ≤ 2πu, and t·Â rounds by ≤ u|t|A ≤ π u|t|: the
/// angle tA is off by ≤ |t|(1.25 + 3π)u. cos to 2u; the vector part sin(tÂ)/n̂ · v to
/// 2u + 3.5u + 2u = 7.5u. Total |t|(6.25 + 3π)u + 9.5u.
///
/// Outside the safe range of |q|², q is scaled by its largest component m (one rounding per
/// component): the angle is that of (s/m, |v/m|), perturbed by ≤ ½(u + 3.5u) = 2.25u instead
/// of 1.25u, and the magnitude is k (k (|q/m|^t (unit part))) with k = m^(t/2): powf(m, t/2)
/// to 2u, applied twice, |q/m| to 4u so its power to 4u|t| + 2u, and the three products u
/// each, 4u|t| + 9u instead of 5u|t| + 2u. Over both paths P(t) = |t|(6.25 + 3π)u + 16.5u.
fn pow_error(t: f64, eps: f64) -> f64 {
    let u = eps / 2.0;
    t.abs() * (1.25 + 3.0 * PI) * u + t.abs() * norm_error(eps) + 16.5 * u
}

/// pow(q, 0) = identity(), exactly: powf(x, 0) = 1, cos(0) = 1 and sin(0) = 0 in every
/// branch, so nothing is rounded.
fn pow_zero<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let out = A::pow(q, 0.0);
    let id = A::identity();
    Some(exactly(&out, &id))
}

/// pow(q, 1) = q for nonzero q, within P(1)|q| (see [`pow_error`]).
fn pow_one<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let tol = pow_error(1.0, A::EPS);
    if overflows_within::<A>(q.iter().fold(0.0, |a, x| nmax(a, x.abs())), tol) {
        // A component within the tolerance of T's largest number may round past it.
        return None;
    }
    let out = A::pow(q, 1.0);
    let err = relative_dist::<A>(&out, &q, &q);
    Some(Compared::new(err, tol, &out, &q))
}

/// Whether x, moved up by the relative amount `rel`, is past T's largest finite number: a
/// result that large may round to infinity within the tolerance.
fn overflows_within<A: Api>(x: f64, rel: f64) -> bool {
    let y = x * (1.0 + rel);
    y.is_nan() || y > t_limits::<A>().0
}

/// |pow(q, t)| = 1 for unit q.
///
/// The exact |q|^t is within |t||η|/2 of 1. Of P(t) only the parts that change the norm
/// count: powf(|q̂|, t) to 5u|t| + 2u and the vector part's 7.5u (the angle's errors move the
/// point along the unit circle of (cos, sin)).
fn pow_norm<A: Api>(&(q, t): &(Q, f64)) -> Option<Compared> {
    let out = A::pow(q, t);
    let u = A::EPS / 2.0;
    let err = norm_minus(&out, Dd::ONE).abs();
    let tol = t.abs() * eta(&q).abs() / 2.0 + norm_error(A::EPS) * t.abs() + 9.5 * u;
    Some(Compared::new(err, tol, &[norm(&out)], &[1.0]))
}

/// mul(pow(q, a), pow(q, b)) = pow(q, a + b): the powers share q's axis, so their product adds
/// the angles and multiplies the magnitudes.
///
/// Relative to M = |q|^(a+b): the two factors carry P(a) and P(b), their product 2γ(4), the
/// right side P(a + b); a + b is rounded to T (by ≤ u|a + b|), which moves q^(a+b) by
/// ≤ M |Δ| |log q| ≤ M u|a + b| (|ln|q|| + π).
fn pow_add<A: Api>(&(q, a, b): &(Q, f64, f64)) -> Option<Compared> {
    let ab = A::round(a + b);
    let lhs = A::mul(A::pow(q, a), A::pow(q, b));
    let rhs = A::pow(q, ab);
    let nq = norm(&q);
    let m = nq.powf(a + b);
    let err = dist(&lhs, &rhs) / m;
    let eps = A::EPS;
    let tol = pow_error(a, eps)
        + pow_error(b, eps)
        + pow_error(a + b, eps)
        + 2.0 * gamma(4.0, eps)
        + eps / 2.0 * (a + b).abs() * (nq.ln().abs() + PI);
    Some(Compared::new(err, tol, &lhs, &rhs))
}

/// exp(log q) = q for nonzero q.
///
/// log: ln|q̂| with |q̂| to 5u ([`norm_error`]), so the scalar part is off by 5u + 2u|ln|q||
/// (ln's ulp); the
/// vector part Â v/n̂ has length A to (1.25 + 2π)u (as in pow) plus 4.5u·A ≤ 4.5πu (n̂ to
/// 2.5u, the division and the product) and direction to u. exp: exp(s') multiplies by
/// 1 + (scalar error) + 2u; |v'| to 2.5u, i.e. the angle to 2.5πu; cos to 2u, the vector part
/// sin/n·v to 5u. Total, relative to |q|: (16.25 + 9π + 2|ln|q||) u.
///
/// Where |q|² is outside the safe range too, ln|q| is ln m + ½ ln |q/m|² (m the largest
/// component): ln m to 2u|ln m| ≤ 2u(|ln|q|| + ln 2), |q/m|² to γ(4) + 2u ≤ 6u (the quotients),
/// so its half logarithm to 3u + u·ln 4, and the sum one rounding u|ln|q||: (3|ln|q|| + 5.8)u
/// instead of 5u + 2u|ln|q||; and the angle is that of (s/m, |v/m|), (2.25 + 2π)u instead of
/// (1.25 + 2π)u ([`pow_error`]). Total over the paths: (18.25 + 9π + 3|ln|q||) u.
///
/// That is log's scaled path. Its fast path (|v|² and |q|² inside the safe range) takes
/// ½ ln fl(s² + |v|²): the sum of four squares to γ(4), halved by the ½, so 2u + 2u|ln|q||
/// (3u less); the angle from `atan2_upper` ([`slerp_angle_error`], (1.25 + π)u instead of
/// atan2's 2πu); the vector part Â·(1/n̂)·v with n̂ to 2.5u, the reciprocal and two products:
/// 5u·A, 0.5u·A more than above (A ≤ π: at most 1.57u more, against the 1.94u the angle gives
/// back). It stays inside the same tolerance.
fn exp_of_log<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    let nq = norm(&q);
    let u = A::EPS / 2.0;
    let tol = (18.25 + 9.0 * PI + 3.0 * nq.ln().abs()) * u;
    if overflows_within::<A>(nq, tol) {
        // exp(log q) = e^(ln |q|) (…): e^s itself may overflow T there, whatever log gives.
        return None;
    }
    let out = A::exp(A::log(q));
    let err = relative_dist::<A>(&out, &q, &q);
    Some(Compared::new(err, tol, &out, &q))
}

/// log(q) against (ln|q|, atan2(|v|, s) v/|v|) taken in f64 of q scaled by a power of two
/// (exactly), so that neither |q| nor |v| is formed where it overflows or is a subnormal; at
/// v = 0 the documented (ln|q|, 0) for s > 0 and (ln|q|, (π, 0, 0)) for s < 0.
///
/// The generated scalar part is within (3|ln|q|| + 6)u of ln|q| on every path (see
/// [`exp_of_log`]); the vector part, of length A ≤ π, within 2.25u + the angle's error + the
/// length's and direction's: on the scaled path 2πu (atan2) + 4.5u·A + u·A ≤ (2.25 + 7.5π)u, on
/// the fast path (1.25 + π)u (`atan2_upper`) + 5u·A + u·A ≤ (3.5 + 7π)u; both ≤ (8.75 + 5.5π)u,
/// the tolerance. The reference:
/// ln of |w| (to 1.5 ε₆₄) plus the exact log2 of the scale times ln 2, two roundings: ≤
/// (2|ln|q|| + 3)ε₆₄; atan2 and the direction ≤ (2π + 3)ε₆₄. Error: the sum of the scalar
/// part's and the vector part's distances.
fn log_reference<A: Api>(&(q,): &(Q,)) -> Option<Compared> {
    if !(finite(&q) && norm(&q) > 0.0) {
        return None;
    }
    let k = pow2_scale(&q);
    let w = math::<A>(&q.map(|x| x / k));
    let v = [w[1], w[2], w[3]];
    let nv = norm(&v);
    let ln_q = norm(&w).ln() + k.log2() * std::f64::consts::LN_2;
    let angle = nv.atan2(w[0]);
    let axis = if nv > 0.0 {
        v.map(|x| x / nv * angle)
    } else if w[0] > 0.0 {
        [0.0; 3]
    } else {
        [PI, 0.0, 0.0]
    };
    let want = [ln_q, axis[0], axis[1], axis[2]];
    let got = math::<A>(&A::log(q));
    let err = (got[0] - want[0]).abs() + dist(&got[1..], &want[1..]);
    let u = A::EPS / 2.0;
    let l = ln_q.abs();
    let tol = (3.0 * l + 6.0) * u + (8.75 + 5.5 * PI) * u + (2.0 * l + 6.0 + 2.0 * PI) * EPS64;
    Some(Compared::new(err, tol, &got, &want))
}

/// |slerp(q1, q2, λ)| = 1, q1 and q2 unit.
///
/// slerp is q1 ⊗ p with p = (cos a, k v), d = q1* q2 = (c, v), n = |v| (to 2.5u, either branch
/// of the length), a = λ atan2(n, c) and k = sin(a)/n: the vector part k v is v/n sin a with
/// sin's 2u, n's 2.5u, the division's and the product's 0.5u each, so 5.5u; the scalar cos a
/// to 2u; so |p| = 1 to 5.5u, whatever the errors of d and of a (p depends on d only through
/// v/n and a). At v = 0, p = (cos a, 0) or (cos a, sin a, 0, 0): 2u. |d| does not enter (no
/// power of it is taken). The product by q1 (|q1| = 1 + η1/2) adds 2γ(4).
fn slerp_norm<A: Api>(&(q1, q2, lambda): &(Q, Q, f64)) -> Option<Compared> {
    let out = A::slerp(q1, q2, lambda);
    let err = norm_minus(&out, Dd::ONE).abs();
    let e1 = eta(&q1).abs();
    let eps = A::EPS;
    let u = eps / 2.0;
    let tol = e1 / 2.0 + 5.5 * u + 2.0 * gamma(4.0, eps);
    Some(Compared::new(err, tol, &[norm(&out)], &[1.0]))
}

/// slerp(q1, q2, 0) = q1 exactly: a = 0 · atan2(n, c) = 0, so p = (cos 0, k v) with k = sin(0)/n
/// or 0, p = (1, 0, 0, 0) bit for bit, and the product by it adds zeros to q1's components
/// times 1.
fn slerp_start<A: Api>(&(q1, q2): &(Q, Q)) -> Option<Compared> {
    let out = A::slerp(q1, q2, 0.0);
    Some(exactly(&out, &q1))
}

/// slerp(q1, q2, 1) = q2.
///
/// With d = q1* q2 exact, p = d/|d| and q1 ⊗ p = |q1|² q2/(|q1||q2|) = q2 |q1|/|q2|, off from q2
/// by (|η1| + |η2|)/2. d is computed to 2γ(4); p = (cos Â, v/n sin Â) with Â = atan2(n, c)
/// taken from `atan2_upper` to (1.25 + π)u ([`slerp_angle_error`]), n's 2.5u turns it by 1.25u, cos and sin
/// 2u, the vector part 5.5u (see [`slerp_norm`]); the product by q1 2γ(4) more.
fn slerp_end<A: Api>(&(q1, q2): &(Q, Q)) -> Option<Compared> {
    let out = A::slerp(q1, q2, 1.0);
    let eps = A::EPS;
    let u = eps / 2.0;
    let tol = (eta(&q1).abs() + eta(&q2).abs()) / 2.0
        + 4.0 * gamma(4.0, eps)
        + (slerp_angle_error(eps) / u + 1.25 + 5.5) * u;
    Some(Compared::new(dist(&out, &q2), tol, &out, &q2))
}

/// The absolute error of slerp's angle Â = atan2(n, c) (n ≥ 0), computed by the spec's
/// `atan2_upper`: Â = kπ/4 + atan t, t = num/den with |t| ≤ 1/2, atan t = t + t·w·P(w) (w = t²,
/// P a minimax polynomial, its own error below 0.0353ε of |atan t|), kπ/4 = kH + kL. Near the x
/// axis with c > 0 (k = 0, Â ≤ atan(1/2) = 0.46): t = n/c rounds once, moving atan t by ≤ u·Â;
/// t·w·P (≤ |t|/12) to six roundings, 0.54u·Â; the polynomial 0.07u·Â; the sum u·Â: ≤ 2.6u·Â ≤
/// 1.21u. Elsewhere (k ≥ 1): num exact (Sterbenz between the axes), den and the quotient one
/// rounding each, 2u·|atan t| ≤ 0.64u; t·w·P 0.17u, the polynomial 0.035u, the small sums 0.1u;
/// the last sum u·Â: ≤ 0.95u + u·Â. In all ≤ (1.25 + π)u (atan2 itself: 2u·Â ≤ 2πu). Measured
/// within 1.6 ulp of Â in both types (generated/tests/series.rs, whose header has the bound in
/// ulps).
fn slerp_angle_error(eps: f64) -> f64 {
    (1.25 + PI) * eps / 2.0
}

/// The angle between slerp(q1, q2, λ1) and slerp(q1, q2, λ2) is |λ1 - λ2| Θ (on the circle:
/// taken modulo 2π into [0, π]), Θ the angle between q1 and q2.
///
/// Both points are q1 ⊗ (cos λÂ, ẑ sin λÂ) with the same computed d = q1* q2 = (c, v), so the
/// same half angle Â = atan2(n, c) and axis ẑ = v/n: they lie on one great circle and their
/// angle is |λ1 - λ2| Â, whatever ẑ's error. Â is off from Θ by ≤ 2γ(4) (d's error turns it by at most that) +
/// (1.25 + π)u (the angle from `atan2_upper`, [`slerp_angle_error`]) + 1.25u (n̂): times |λ1 - λ2|. Each point's own error: cos and sin 2u each (the
/// larger counts, 2u), λÂ rounded by ≤ |λ|πu, the vector part v sin(λÂ)/n: its length off by
/// 3.5u (n 2.5u, the division and the product 0.5u each), which turns the point by at most
/// half that, under 2u; the product by q1 2γ(4). The reference Θ and the measured angle are computed in f64 from normalized vectors:
/// ≤ 2 ε₆₄ for Θ, times |λ1 - λ2|, and 2 ε₆₄ for the measurement.
fn slerp_constant_rate<A: Api>(&(q1, q2, l1, l2): &(Q, Q, f64, f64)) -> Option<Compared> {
    let p1 = A::slerp(q1, q2, l1);
    let p2 = A::slerp(q1, q2, l2);
    let measured = angle(&p1, &p2);
    let theta = angle(&q1, &q2);
    let expected = wrap((l1 - l2) * theta);
    let eps = A::EPS;
    let u = eps / 2.0;
    let g4 = gamma(4.0, eps);
    let point = |l: f64| 4.0 * u + l.abs() * PI * u + 2.0 * g4;
    let tol = (l1 - l2).abs() * (2.0 * g4 + slerp_angle_error(eps) + 1.25 * u + 2.0 * EPS64)
        + point(l1)
        + point(l2)
        + 2.0 * EPS64;
    Some(Compared::new(
        (measured - expected).abs(),
        tol,
        &[measured],
        &[expected],
    ))
}

// slerp_shortest is the weight form r = Ŵ₁ q1 + σŴ₂ q2 (σ = ±1 the sign of the generated dot),
// with ĉ = min(σ fl(q1 · q2), 1), ŝ = fl(sqrt((1 - ĉ)(1 + ĉ))), â = fl(λ fl(acos ĉ)),
// Ŵ₂ = fl(sin â / ŝ) and Ŵ₁ = fl(cos â - ĉ Ŵ₂) (at ĉ = 1: Ŵ₂ = λ, Ŵ₁ = fl(1 - λ)). The error
// terms of the checks below, each first order:
// - ĉ against c* = σ q1 · q2 (exact): the sum of 4 products, γ(4)|q1||q2|, and the clamp to 1,
//   which moves it by at most |q1||q2| - 1 ≤ (|η1| + |η2|)/2;
// - ŝ = sin(acos ĉ)(1 + β): 1 - ĉ is exact for ĉ ≥ ½ (Sterbenz) and rounded by u below, 1 + ĉ
//   and the product by u each, so the radicand by 3u, the root halves that and rounds: |β| ≤ 2.5u;
// - Ŵ₂ = (sin â/sin θa)(1 + e₂), θa = acos ĉ exactly: sin 2u, β, the division u: |e₂| ≤ 5.5u;
// - Ŵ₁ = cos â - ĉ Ŵ₂ plus cos's 2u|cos â|, the product's u|ĉ Ŵ₂| and the subtraction's u|Ŵ₁|;
// - r: two products and a sum per component, an error vector ≤ u(|W₁||q1| + |W₂||q2| + |r|).
// The weights W₁, W₂ that scale these terms are computed in f64 from the exact angle Θ between
// q1 and σq2 ([`slerp_weights`]); the computed ones differ from them in the second order.

/// The exact weights of slerp_shortest at λ: W₂ = sin(λΘ)/sin Θ, W₁ = cos(λΘ) - cos Θ · W₂, Θ the
/// angle between q1 and σq2 (their limits 1 - λ and λ at Θ = 0), and sin Θ, cos Θ.
fn slerp_weights(q1: &Q, q2s: &Q, lambda: f64) -> (f64, f64, f64, f64) {
    let th = angle(q1, q2s);
    let (st, ct) = th.sin_cos();
    let w2 = if st > 0.0 {
        (lambda * th).sin() / st
    } else {
        lambda
    };
    let w1 = (lambda * th).cos() - ct * w2;
    (w1, w2, st, ct)
}

/// q2 with the sign the generated slerp_shortest chooses: -q2 where its dot(q1, q2) < 0.
fn shortest_partner<A: Api>(q1: Q, q2: Q) -> Q {
    if A::dot(q1, q2) < 0.0 {
        neg(q2)
    } else {
        q2
    }
}

/// |slerp_shortest(q1, q2, λ)| = 1, q1 and q2 unit to rounding.
///
/// For any angle x, (W₁, W₂) = (cos x - ĉ S, S) with S = sin x/sin θa and cos θa = ĉ satisfy
/// W₁² + W₂² + 2W₁W₂ĉ = cos²x + S² sin²θa = 1, so |W₁q1 + W₂σq2|² = 1 + W₁²η1 + W₂²η2 +
/// 2W₁W₂(c* - ĉ): the errors of acos and of λθ do not enter the norm at all. To first order
/// |r| - 1 is then (W₁²|η1| + W₂²|η2|)/2 + |W₁W₂|(γ(4) + (|η1| + |η2|)/2) (the dot and its
/// clamp), e₂ sin²â ≤ 5.5u (Ŵ₂'s error enters as e₂ Ŵ₂ (σq2 - ĉ q1), of norm e₂ |sin â|),
/// cos â times Ŵ₁'s own roundings (2u + u|W₂| + u|W₁|), and the final products and sums
/// u(|W₁| + |W₂| + 1): in all 8.5u + 2u(|W₁| + |W₂|) beyond the η and dot terms.
fn slerp_shortest_norm<A: Api>(&(q1, q2, lambda): &(Q, Q, f64)) -> Option<Compared> {
    let out = A::slerp_shortest(q1, q2, lambda);
    let q2s = shortest_partner::<A>(q1, q2);
    let (w1, w2, _, _) = slerp_weights(&q1, &q2s, lambda);
    let (e1, e2) = (eta(&q1).abs(), eta(&q2).abs());
    let eps = A::EPS;
    let u = eps / 2.0;
    let tol = (w1 * w1 * e1 + w2 * w2 * e2) / 2.0
        + (w1 * w2).abs() * (gamma(4.0, eps) + (e1 + e2) / 2.0)
        + (8.5 + 2.0 * (w1.abs() + w2.abs())) * u;
    let err = norm_minus(&out, Dd::ONE).abs();
    Some(Compared::new(err, tol, &[norm(&out)], &[1.0]))
}

/// slerp_shortest(q1, q2, 0) = q1 exactly: â = 0, so Ŵ₂ = 0/(ŝ + z) = 0 and Ŵ₁ = cos 0 - ĉ·0 = 1,
/// and r = 1·q1 + 0·q2.
fn slerp_shortest_start<A: Api>(&(q1, q2): &(Q, Q)) -> Option<Compared> {
    let out = A::slerp_shortest(q1, q2, 0.0);
    Some(exactly(&out, &q1))
}

/// slerp_shortest(q1, q2, 1) = σq2.
///
/// At λ = 1, â = θ̂ = θa(1 + α) with acos's |α| ≤ 2u. At x = θa exactly the weights are W₂ = 1
/// and W₁ = cos θa - ĉ = 0, whatever ĉ's error: r would be σq2 itself. At θ̂: W₂ - 1 = α θ cot θ
/// (≤ 2u) and W₁ = -α θ/sin θ (≤ πu for θ ≤ π/2); Ŵ₂'s roundings 5.5u, Ŵ₁'s 2u + u + 5.5u
/// (cos, the product, Ŵ₂'s error times ĉ), the final products and sum 2u: (18 + π)u in all,
/// times |q| ≈ 1. At ĉ = 1, Ŵ₂ = 1 and Ŵ₁ = 1 - 1 = 0: r = σq2 exactly.
fn slerp_shortest_end<A: Api>(&(q1, q2): &(Q, Q)) -> Option<Compared> {
    let out = A::slerp_shortest(q1, q2, 1.0);
    let q2s = shortest_partner::<A>(q1, q2);
    let u = A::EPS / 2.0;
    let tol = (18.0 + PI) * u * norm(&q2s).max(norm(&q1));
    Some(Compared::new(dist(&out, &q2s), tol, &out, &q2s))
}

/// The angle between slerp_shortest(q1, q2, λ1) and slerp_shortest(q1, q2, λ2) is |λ1 - λ2| Θ,
/// Θ the angle between q1 and σq2, for pairs with sin²Θ ≥ 64 δ (δ below): closer pairs are lerped
/// in effect (ĉ rounds to within δ of 1), and the first-order model of this bound does not hold;
/// [`slerp_shortest_close`] checks them against the exact weights instead.
///
/// Both points lie in the plane of q1 and q2 (p1, p2 their directions, q1 = ρ1 p1, σq2 = ρ2 p2).
/// With the exact weights of x, tan φ(x) = g tan x/(1 + ε tan x) for the angle φ from p1, where
/// g = κ sin Θ/sin θa, ε = -δ/sin θa, κ = ρ2/ρ1 and δ = ĉ - κ cos Θ, and φ(θa) = Θ. To first
/// order φ(x) = x + (g - 1) sin x cos x - ε sin²x with Θ the same at x = θa, so φ(x1) - φ(x2) -
/// (λ1 - λ2)Θ = (x1 - x2 - (λ1 - λ2)θa) + (g - 1)B₁ - εB₂, B₁ = s1c1 - s2c2 - (λ1 - λ2) sc,
/// B₂ = s1² - s2² - (λ1 - λ2) s², sᵢ, cᵢ of λᵢΘ and s, c of Θ (f64). |δ| ≤ γ(4) +
/// (|η1| + |η2|)/2 + |η1| cos Θ (the dot, the clamp, ρ1² - 1), |g - 1| ≤ (|η1 - η2|/2 + δ cos Θ)/
/// sin²Θ, |ε| ≤ δ/sin Θ. The first term: acos's 2u on both, and xᵢ's rounding: |λ1 - λ2|Θ·2u +
/// (|λ1| + |λ2|)Θu. Each point's own error turns it by at most its displacement: Ŵ₂'s 5.5u|W₂|
/// (with its effect on Ŵ₁, a move along σq2 - ĉ q1), Ŵ₁'s 2u + u|W₁| + u|W₂|, the final
/// u(|W₁| + |W₂| + 1): 3u + 2u|W₁| + 7.5u|W₂|. The reference Θ and the measured angle in f64:
/// 2ε₆₄ |λ1 - λ2| and 2ε₆₄.
fn slerp_shortest_rate<A: Api>(&(q1, q2, l1, l2): &(Q, Q, f64, f64)) -> Option<Compared> {
    let q2s = shortest_partner::<A>(q1, q2);
    let theta = angle(&q1, &q2s);
    let eps = A::EPS;
    let u = eps / 2.0;
    let (e1, e2) = (eta(&q1), eta(&q2));
    let (s, c) = theta.sin_cos();
    let delta = gamma(4.0, eps) + (e1.abs() + e2.abs()) / 2.0 + e1.abs() * c;
    if s * s < 64.0 * delta {
        return None;
    }
    let p1 = A::slerp_shortest(q1, q2, l1);
    let p2 = A::slerp_shortest(q1, q2, l2);
    let measured = angle(&p1, &p2);
    let expected = wrap((l1 - l2) * theta);
    let (s1, c1) = (l1 * theta).sin_cos();
    let (s2, c2) = (l2 * theta).sin_cos();
    let b1 = s1 * c1 - s2 * c2 - (l1 - l2) * s * c;
    let b2 = s1 * s1 - s2 * s2 - (l1 - l2) * s * s;
    let g1 = ((e1 - e2).abs() / 2.0 + delta * c) / (s * s);
    let ge = delta / s;
    let point = |l: f64| {
        let (w1, w2, _, _) = slerp_weights(&q1, &q2s, l);
        3.0 * u + 2.0 * u * w1.abs() + 7.5 * u * w2.abs()
    };
    let tol = (l1 - l2).abs() * theta * 2.0 * u
        + (l1.abs() + l2.abs()) * theta * u
        + g1 * b1.abs()
        + ge * b2.abs()
        + point(l1)
        + point(l2)
        + 2.0 * EPS64 * (1.0 + (l1 - l2).abs());
    Some(Compared::new(
        (measured - expected).abs(),
        tol,
        &[measured],
        &[expected],
    ))
}

/// slerp_shortest(q1, q2, λ) = r* = W₁ q1 + W₂ σq2 (the exact weights at the angle Θ between
/// q1 and σq2) for the close pairs the constant-rate check leaves out, sin²Θ < 64δ.
///
/// There ĉ is within δ = γ(4) + (|η1| + |η2|)/2 + |η1| of cos Θ, or 1 (then the weights are
/// 1 - λ and λ, a lerp); θa = acos ĉ has θa² within 2δ of Θ² (d(θ²)/dc = -2θ/sin θ ≈ -2),
/// also where ĉ = 1 (1 - cos Θ ≤ δ there). Write σq2 = q1 + e, |e| ≤ Θ + (|η1| + |η2|)/2.
/// r - r* = (ΔW₁ + ΔW₂) q1 + ΔW₂ e + the final roundings u(|W₁| + |W₂| + 1), ΔW = Ŵ - W:
/// - Ŵ₂ = sin(x̂)/sin θa (1 + 5.5u) with x̂ = λθa(1 + 3u) (acos 2u, the product u), and
///   W₂(θ) = sin(λθ)/sin θ = λ(1 - (λ² - 1)θ²/6 + ..), so |ΔW₂| ≤ |λ(λ² - 1)|·2δ/6 + 8.5u|λ|;
/// - Ŵ₁ + Ŵ₂ = cos x̂ + (1 - ĉ)Ŵ₂ (Ŵ₂'s own error enters times 1 - ĉ ≈ 0) with cos's 2u, the
///   product's u|Ŵ₂| and the subtraction's u|Ŵ₁|; against cos(λΘ) + (1 - cos Θ)W₂:
///   cos x̂ - cos λΘ ≈ -λΘ·λ(θa - Θ), |θa - Θ| = |θa² - Θ²|/(θa + Θ), so ≤ 2λ²δ; and
///   (1 - ĉ)Ŵ₂ - (1 - cos Θ)W₂ ≤ δ|W₂| (1 - cos Θ < 32δ times a ΔW₂ of order δ is second order):
///   |ΔW₁ + ΔW₂| ≤ 2λ²δ + |λ|δ + (2 + |W₂| + |W₁|)u.
///
/// The reference in f64: 2ε₆₄(|W₁| + |W₂|).
fn slerp_shortest_close<A: Api>(&(q1, q2, lambda): &(Q, Q, f64)) -> Option<Compared> {
    let q2s = shortest_partner::<A>(q1, q2);
    let theta = angle(&q1, &q2s);
    let eps = A::EPS;
    let u = eps / 2.0;
    let (e1, e2) = (eta(&q1).abs(), eta(&q2).abs());
    let s = theta.sin();
    let delta = gamma(4.0, eps) + (e1 + e2) / 2.0 + e1;
    if s * s >= 64.0 * delta {
        return None;
    }
    let out = A::slerp_shortest(q1, q2, lambda);
    let (w1, w2, _, _) = slerp_weights(&q1, &q2s, lambda);
    let want: Q = std::array::from_fn(|i| w1 * q1[i] + w2 * q2s[i]);
    let l = lambda.abs();
    let sum = 2.0 * l * l * delta + l * delta + (2.0 + w1.abs() + w2.abs()) * u;
    let dw2 = (lambda * (lambda * lambda - 1.0)).abs() * delta / 3.0 + 8.5 * u * l;
    let tol = sum * norm(&q1)
        + dw2 * (theta + (e1 + e2) / 2.0)
        + u * (w1.abs() + w2.abs() + 1.0)
        + 2.0 * EPS64 * (w1.abs() + w2.abs());
    Some(Compared::new(dist(&out, &want), tol, &out, &want))
}

/// slerp is finite for q2 = ±q1, and slerp(q1, q1, λ) = q1.
///
/// With q2 = q1 the vector part of d = q1* q1 cancels exactly and d = (|q1|², 0), so n = 0,
/// a = λ atan2(0, c) = 0 and p = (1, 0): the result is q1 exactly (tol 0).
/// slerp(q1, -q1, λ) goes round the long way (d = (-|q1|², 0), the documented x axis): only its
/// finiteness is checked.
fn slerp_at_plus_minus<A: Api>(&(q1, lambda): &(Q, f64)) -> Option<Compared> {
    let a = A::slerp(q1, q1, lambda);
    let d = A::slerp(q1, neg(q1), lambda);
    let mut err = dist(&a, &q1);
    if !finite(&d) {
        err = f64::INFINITY;
    }
    let lhs: Vec<f64> = a.iter().chain(&d).copied().collect();
    Some(Compared::new(err, 0.0, &lhs, &q1))
}

/// slerp_shortest(q1, ±q1, λ) = q1, q1 unit to rounding.
///
/// σq2 = q1 (σ = -1 for -q1, exactly), so r = (Ŵ₁ + Ŵ₂) q1. ĉ = min(fl(|q1|²), 1) is 1 (then
/// the weights are fl(1 - λ) and λ, which sum to 1) or 1 - ĉ ≤ |η1| + γ(4), and then
/// W₁ + W₂ - 1 = tan(θa/2) sin x - 2 sin²(x/2) = -λ(λ - 1)θa²/2 (1 + O(λ²θa²)) with
/// θa² = 2(1 - ĉ)(1 + O(1 - ĉ)): at most |λ(λ - 1)|(|η1| + γ(4)) (1 + 10⁻³) (here θa² < 10⁻⁶).
/// The roundings: Ŵ₂'s error enters the sum as (1 - ĉ) times itself (Ŵ₁ subtracts ĉ times it),
/// Ŵ₁'s own 2u + u(|W₁| + |W₂|), the products and the sum u(|W₁| + |W₂| + 1): times |q1|.
fn slerp_shortest_at_plus_minus<A: Api>(&(q1, lambda): &(Q, f64)) -> Option<Compared> {
    let b = A::slerp_shortest(q1, q1, lambda);
    let c = A::slerp_shortest(q1, neg(q1), lambda);
    let eps = A::EPS;
    let u = eps / 2.0;
    let (w1, w2) = (1.0 - lambda, lambda);
    let tol = ((lambda * (lambda - 1.0)).abs() * (eta(&q1).abs() + gamma(4.0, eps)) * 1.001
        + (3.0 + 2.0 * (w1.abs() + w2.abs())) * u)
        * norm(&q1);
    let err = nmax(dist(&b, &q1), dist(&c, &q1));
    let lhs: Vec<f64> = b.iter().chain(&c).copied().collect();
    Some(Compared::new(err, tol, &lhs, &q1))
}

// ---------------------------------------------------------------------------------------------
// Inputs

/// Strategies for the inputs, in mathematical order `[s, x, y, z]` and in `f64`; the checks
/// round and store them for each module.
pub mod strategies {
    use super::{norm, Q, V};
    use proptest::array::{uniform3, uniform4};
    use proptest::prelude::*;
    use proptest::sample::select;
    use proptest::strategy::BoxedStrategy;
    use std::f64::consts::FRAC_1_SQRT_2;

    fn normalized<const N: usize>(v: [f64; N], fallback: [f64; N]) -> [f64; N] {
        let n = norm(&v);
        if n < 1e-6 {
            fallback
        } else {
            v.map(|x| x / n)
        }
    }

    fn axis_angle(a: V, angle: f64) -> Q {
        let (s, c) = (angle / 2.0).sin_cos();
        [c, a[0] * s, a[1] * s, a[2] * s]
    }

    /// The unit quaternions every check tries first: the identity and its negative, the
    /// half turns about the axes and about a skew axis, near-identity and near-half-turn
    /// rotations, and ordinary ones.
    pub fn hard_unit() -> Vec<Q> {
        let h = FRAC_1_SQRT_2;
        let near = 1e-7f64;
        vec![
            [1.0, 0.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, 0.6, 0.8],
            [h, 0.0, 0.0, -h],
            axis_angle([1.0, 0.0, 0.0], 1e-9),
            axis_angle([0.0, 0.6, -0.8], 1e-4),
            [
                near,
                (1.0 - near * near).sqrt() * 0.6,
                0.0,
                (1.0 - near * near).sqrt() * 0.8,
            ],
            [-near, 0.0, (1.0 - near * near).sqrt(), 0.0],
            [-0.5, 0.5, -0.5, 0.5],
            [0.5, 0.5, 0.5, 0.5],
        ]
    }

    /// The hard unit quaternions and non-unit ones: scaled, with v = 0 and s > 0 or s < 0 (the
    /// special branches of pow and log), tiny and large.
    pub fn hard_nonzero() -> Vec<Q> {
        let mut v = hard_unit();
        v.extend([
            [2.0, 0.0, 0.0, 0.0],
            [-2.0, 0.0, 0.0, 0.0],
            [0.5, 0.0, 0.0, 0.0],
            [0.5, -1.0, 2.0, 0.25],
            [0.0, 0.0, 3.0, 0.0],
            [1e-3, 0.0, -1e-3, 0.0],
            [-1e-3 * 0.6, 0.0, 0.0, 1e-3 * 0.8],
            [-7.0, 1e-6, 0.0, 0.0],
            [100.0, -200.0, 50.0, 300.0],
        ]);
        v
    }

    /// Angular velocities and rotated points: zero, tiny, unit, large.
    pub fn hard_vec() -> Vec<V> {
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1e-9, 0.0, 0.0],
            [0.0, 2.0, -1.0],
            [0.0, 0.0, 1e3],
            [3.0, -4.0, 12.0],
        ]
    }

    /// A unit 3-vector: random directions and the coordinate axes.
    pub fn unit_vec() -> BoxedStrategy<V> {
        prop_oneof![
            4 => uniform3(-1.0f64..1.0).prop_map(|v| normalized(v, [0.0, 0.0, 1.0])),
            1 => (0usize..6).prop_map(|i| {
                let mut v = [0.0; 3];
                v[i % 3] = if i < 3 { 1.0 } else { -1.0 };
                v
            }),
        ]
        .boxed()
    }

    /// A unit quaternion: random rotations, rotations by 10⁻¹²..10⁻¹ (near the identity), by
    /// π - 10⁻¹²..π - 10⁻¹ (near a half turn: s tiny), exact half turns (s = 0), the hard
    /// cases; each with either sign.
    pub fn unit_quat() -> BoxedStrategy<Q> {
        let random = uniform4(-1.0f64..1.0).prop_map(|q| normalized(q, [1.0, 0.0, 0.0, 0.0]));
        let near_identity =
            (unit_vec(), -12.0f64..-1.0).prop_map(|(a, e)| axis_angle(a, 10f64.powf(e)));
        let near_half = (unit_vec(), -12.0f64..-1.0).prop_map(|(a, e)| {
            let (s, c) = (10f64.powf(e) / 2.0).sin_cos();
            [s, a[0] * c, a[1] * c, a[2] * c]
        });
        let half = unit_vec().prop_map(|a| [0.0, a[0], a[1], a[2]]);
        (
            prop_oneof![
                4 => random,
                1 => near_identity,
                1 => near_half,
                1 => half,
                1 => select(hard_unit()),
            ],
            any::<bool>(),
        )
            .prop_map(|(q, negate)| if negate { q.map(|x| -x) } else { q })
            .boxed()
    }

    /// A nonzero quaternion of magnitude 10^-max_exp..10^max_exp: unit ones scaled, raw
    /// random ones, and real ones (v = 0) of either sign.
    pub fn nonzero_quat(max_exp: f64) -> BoxedStrategy<Q> {
        prop_oneof![
            2 => unit_quat(),
            2 => (unit_quat(), -max_exp..max_exp)
                .prop_map(|(q, e)| q.map(|x| x * 10f64.powf(e))),
            1 => uniform4(-2.0f64..2.0).prop_map(|q| {
                if norm(&q) < 1e-3 { [1.0, 0.0, 0.0, 0.0] } else { q }
            }),
            1 => (-max_exp..max_exp, any::<bool>()).prop_map(|(e, negative)| {
                [if negative { -1.0 } else { 1.0 } * 10f64.powf(e), 0.0, 0.0, 0.0]
            }),
        ]
        .boxed()
    }

    /// A vector of magnitude 10^lo..10^hi, or zero.
    pub fn vec3(lo: f64, hi: f64) -> BoxedStrategy<V> {
        prop_oneof![
            6 => (unit_vec(), lo..hi).prop_map(|(a, e)| a.map(|x| x * 10f64.powf(e))),
            1 => Just([0.0; 3]),
        ]
        .boxed()
    }

    /// A scalar uniform in [lo, hi), or one of `special`.
    pub fn scalar(lo: f64, hi: f64, special: Vec<f64>) -> BoxedStrategy<f64> {
        prop_oneof![4 => lo..hi, 1 => select(special)].boxed()
    }

    /// A time step of any size: ±10⁻¹⁰..10⁶, uniform in [-3, 4), or 0, ±1, ½.
    pub fn any_step() -> BoxedStrategy<f64> {
        prop_oneof![
            2 => (-10.0f64..6.0, any::<bool>())
                .prop_map(|(e, negative)| if negative { -1.0 } else { 1.0 } * 10f64.powf(e)),
            2 => -3.0f64..4.0,
            1 => select(vec![0.0, 1.0, -1.0, 0.5]),
        ]
        .boxed()
    }

    /// λ for slerp, extrapolating on both sides: uniform in [-3, 4), or 0, 1, ½, -1, 2.
    pub fn lambda() -> BoxedStrategy<f64> {
        scalar(-3.0, 4.0, vec![0.0, 1.0, 0.5, -1.0, 2.0])
    }

    /// A partner q2 for q1: unrelated, near q1, near -q1, exactly ±q1, or at right angles.
    pub fn partner(q1: Q) -> BoxedStrategy<Q> {
        let nudged = move |q: Q, sign: f64| {
            let m = mul(q1, q);
            m.map(|x| sign * x)
        };
        prop_oneof![
            3 => unit_quat(),
            1 => (unit_vec(), -12.0f64..-1.0)
                .prop_map(move |(a, e)| nudged(axis_angle(a, 10f64.powf(e)), 1.0)),
            1 => (unit_vec(), -12.0f64..-1.0)
                .prop_map(move |(a, e)| nudged(axis_angle(a, 10f64.powf(e)), -1.0)),
            1 => any::<bool>().prop_map(move |n| if n { q1.map(|x| -x) } else { q1 }),
            1 => unit_vec().prop_map(move |a| nudged([0.0, a[0], a[1], a[2]], 1.0)),
        ]
        .boxed()
    }

    /// A pair (q1, q2) of unit quaternions, q2 from [`partner`].
    pub fn unit_pair() -> BoxedStrategy<(Q, Q)> {
        unit_quat()
            .prop_flat_map(|q1| (Just(q1), partner(q1)))
            .boxed()
    }

    fn mul(a: Q, b: Q) -> Q {
        let [s0, x0, y0, z0] = a;
        let [s1, x1, y1, z1] = b;
        [
            s0 * s1 - x0 * x1 - y0 * y1 - z0 * z1,
            s0 * x1 + x0 * s1 + y0 * z1 - z0 * y1,
            s0 * y1 + y0 * s1 + z0 * x1 - x0 * z1,
            s0 * z1 + z0 * s1 + x0 * y1 - y0 * x1,
        ]
    }
}

use strategies::{
    any_step, hard_nonzero, hard_unit, hard_vec, lambda, nonzero_quat, scalar, unit_pair,
    unit_quat, unit_vec, vec3,
};

/// An argument of a check, for the counterexample.
trait Arg {
    fn typed(&self) -> (Type, Vec<f64>);
}

impl Arg for [f64; 4] {
    fn typed(&self) -> (Type, Vec<f64>) {
        (Type::Quat, self.to_vec())
    }
}

impl Arg for [f64; 3] {
    fn typed(&self) -> (Type, Vec<f64>) {
        (Type::Vec3, self.to_vec())
    }
}

impl Arg for [[f64; 3]; 3] {
    fn typed(&self) -> (Type, Vec<f64>) {
        (Type::Mat3, self.iter().flatten().copied().collect())
    }
}

impl Arg for f64 {
    fn typed(&self) -> (Type, Vec<f64>) {
        (Type::Scalar, vec![*self])
    }
}

/// The arguments of a check.
trait Args: Clone + Debug + 'static {
    fn typed(&self) -> Vec<(Type, Vec<f64>)>;
}

impl<A: Arg + Clone + Debug + 'static> Args for (A,) {
    fn typed(&self) -> Vec<(Type, Vec<f64>)> {
        vec![self.0.typed()]
    }
}

impl<A: Arg + Clone + Debug + 'static, B: Arg + Clone + Debug + 'static> Args for (A, B) {
    fn typed(&self) -> Vec<(Type, Vec<f64>)> {
        vec![self.0.typed(), self.1.typed()]
    }
}

impl<
        A: Arg + Clone + Debug + 'static,
        B: Arg + Clone + Debug + 'static,
        C: Arg + Clone + Debug + 'static,
    > Args for (A, B, C)
{
    fn typed(&self) -> Vec<(Type, Vec<f64>)> {
        vec![self.0.typed(), self.1.typed(), self.2.typed()]
    }
}

impl<
        A: Arg + Clone + Debug + 'static,
        B: Arg + Clone + Debug + 'static,
        C: Arg + Clone + Debug + 'static,
        D: Arg + Clone + Debug + 'static,
    > Args for (A, B, C, D)
{
    fn typed(&self) -> Vec<(Type, Vec<f64>)> {
        vec![
            self.0.typed(),
            self.1.typed(),
            self.2.typed(),
            self.3.typed(),
        ]
    }
}

// ---------------------------------------------------------------------------------------------
// Running a check

/// One check: what it claims, its inputs and its comparison.
struct Def<T> {
    row: u32,
    /// The generated function under test.
    name: &'static str,
    claim: String,
    params: &'static [&'static str],
    /// Tried first, in order.
    hard: Vec<T>,
    /// Then `Options::cases` draws from this.
    random: BoxedStrategy<T>,
    /// `None`: the case is outside the check's domain (counted as undefined).
    eval: fn(&T) -> Option<Compared>,
}

/// The 32-byte ChaCha seed of a check, from the run's seed and the check's own salt.
fn seed_bytes(seed: u64, salt: u64) -> [u8; 32] {
    let mut x = seed ^ salt.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let mut out = [0u8; 32];
    for chunk in out.chunks_mut(8) {
        // splitmix64
        x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = x;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        chunk.copy_from_slice(&z.to_le_bytes());
    }
    out
}

fn fails(c: &Option<Compared>) -> bool {
    matches!(c, Some(c) if !c.ok())
}

/// Shrinking bound: simplification steps tried on a failing random case.
const MAX_SHRINK: usize = 4096;

fn run<A: Api, T: Args>(def: Def<T>, opts: &Options, salt: u64) -> Check {
    let config = Config {
        cases: opts.cases.min(u32::MAX as usize) as u32,
        rng_algorithm: RngAlgorithm::ChaCha,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes(opts.seed, salt));
    let mut runner = TestRunner::new_with_rng(config, rng);
    let (mut undefined, mut failures) = (0usize, 0usize);
    let (mut max_error, mut tolerance) = (0.0f64, 0.0f64);
    let mut cex: Option<(T, Compared)> = None;
    let mut record = |c: &Option<Compared>| match c {
        None => undefined += 1,
        Some(c) => {
            max_error = max_error.max(c.error);
            tolerance = tolerance.max(c.tolerance);
            if !c.ok() {
                failures += 1;
            }
        }
    };
    for v in &def.hard {
        let c = (def.eval)(v);
        record(&c);
        if cex.is_none() && fails(&c) {
            cex = c.map(|c| (v.clone(), c));
        }
    }
    for _ in 0..opts.cases {
        let mut tree = match def.random.new_tree(&mut runner) {
            Ok(t) => t,
            Err(e) => panic!("strategy of {} failed: {e}", def.name),
        };
        let v = tree.current();
        let c = (def.eval)(&v);
        record(&c);
        if cex.is_none() && fails(&c) {
            // Shrink: simplify while the case still fails, step back where it stops failing.
            let mut best = (v, c.unwrap_or_else(|| unreachable!()));
            let mut steps = 0;
            if tree.simplify() {
                while steps < MAX_SHRINK {
                    steps += 1;
                    let w = tree.current();
                    let cw = (def.eval)(&w);
                    let more = if fails(&cw) {
                        best = (w, cw.unwrap_or_else(|| unreachable!()));
                        tree.simplify()
                    } else {
                        tree.complicate()
                    };
                    if !more {
                        break;
                    }
                }
            }
            cex = Some(best);
        }
    }
    let cases = def.hard.len() + opts.cases;
    let counterexample = cex.map(|(v, c)| Counterexample {
        inputs: def
            .params
            .iter()
            .zip(v.typed())
            .map(|(n, (ty, values))| Input {
                name: n.to_string(),
                ty,
                values,
            })
            .collect(),
        lhs: c.lhs,
        rhs: c.rhs,
    });
    Check {
        row: def.row,
        layout: A::LAYOUT,
        name: def.name.to_string(),
        scalar: A::SCALAR,
        claim: crate::with_defined_note(def.claim, cases, undefined),
        status: if failures == 0 && crate::enough_defined(cases, undefined) {
            Status::Passed
        } else {
            Status::Failed
        },
        cases,
        undefined,
        failures,
        max_error,
        tolerance,
        counterexample,
        holds_when: None,
    }
}

/// The inputs of a check: hard cases, then a strategy for random ones.
type Inputs<T> = (Vec<T>, BoxedStrategy<T>);

fn pairs<X: Clone, Y: Clone>(xs: &[X], ys: &[Y]) -> Vec<(X, Y)> {
    xs.iter()
        .flat_map(|x| ys.iter().map(move |y| (x.clone(), y.clone())))
        .collect()
}

fn triples<X: Clone, Y: Clone, Z: Clone>(xs: &[X], ys: &[Y], zs: &[Z]) -> Vec<(X, Y, Z)> {
    pairs(&pairs(xs, ys), zs)
        .into_iter()
        .map(|((x, y), z)| (x, y, z))
        .collect()
}

fn unit_s<A: Api>() -> Vec<Q> {
    hard_unit().into_iter().map(store::<A>).collect()
}

fn nonzero_s<A: Api>() -> Vec<Q> {
    hard_nonzero().into_iter().map(store::<A>).collect()
}

fn vec_s<A: Api>() -> Vec<V> {
    hard_vec().into_iter().map(round3::<A>).collect()
}

fn scalars_s<A: Api>(xs: &[f64]) -> Vec<f64> {
    xs.iter().map(|x| A::round(*x)).collect()
}

/// (q, ω, τ) inputs for step and integrate: any nonzero q, ω of 10⁻¹⁰..10³, τ of any size,
/// so that ω τ ranges from 0 and 10⁻²⁰ to 10⁹.
fn motion_inputs<A: Api>() -> Inputs<(Q, V, f64)> {
    let hard = triples(
        &nonzero_s::<A>(),
        &vec_s::<A>(),
        &scalars_s::<A>(&[0.0, 1.0, -2.0, 1e-9, 1e4]),
    );
    let random = (nonzero_quat(3.0), vec3(-10.0, 3.0), any_step())
        .prop_map(|(q, w, h)| (store::<A>(q), round3::<A>(w), A::round(h)))
        .boxed();
    (hard, random)
}

/// (q0, ω, t) inputs for the finite differences: ω of 10⁻⁸..10^1.5 (w|t| up to ~100, where a
/// difference quotient in f32 still says something), t in [-2, 3).
fn fd_inputs<A: Api>() -> Inputs<(Q, V, f64)> {
    let hard = triples(
        &nonzero_s::<A>(),
        &vec_s::<A>()[..4],
        &scalars_s::<A>(&[0.0, 1.0, -2.0, 0.5, 3.0]),
    );
    let random = (
        nonzero_quat(1.0),
        vec3(-8.0, 1.5),
        scalar(-2.0, 3.0, vec![0.0, 1.0, -1.0]),
    )
        .prop_map(|(q, w, t)| (store::<A>(q), round3::<A>(w), A::round(t)))
        .boxed();
    (hard, random)
}

/// (q, ω) inputs for derivative and angular velocity: q nonzero of 10⁻³..10³, ω of
/// 10⁻⁶..10³ or zero.
fn velocity_inputs<A: Api>() -> Inputs<(Q, V)> {
    let hard = pairs(&nonzero_s::<A>(), &vec_s::<A>());
    let random = (nonzero_quat(3.0), vec3(-6.0, 3.0))
        .prop_map(|(q, w)| (store::<A>(q), round3::<A>(w)))
        .boxed();
    (hard, random)
}

fn unit_one<A: Api>() -> Inputs<(Q,)> {
    let hard = unit_s::<A>().into_iter().map(|q| (q,)).collect();
    let random = unit_quat().prop_map(|q| (store::<A>(q),)).boxed();
    (hard, random)
}

fn nonzero_one<A: Api>(max_exp: f64) -> Inputs<(Q,)> {
    let hard = nonzero_s::<A>().into_iter().map(|q| (q,)).collect();
    let random = nonzero_quat(max_exp).prop_map(|q| (store::<A>(q),)).boxed();
    (hard, random)
}

/// The decimal exponent range of [`wide_one`]: 30 for f32 (max 3.4e38), 300 for f64
/// (max 1.8e308), so that |q|, its powers 0 and 1, ln|q| and exp(ln|q|) are all representable,
/// and a component that rounds to a subnormal errs by far less than u|q|.
fn wide_exp10<A: Api>() -> f64 {
    if A::EPS > 1e-10 {
        30.0
    } else {
        300.0
    }
}

/// T's largest finite number, its least subnormal and its least normal number, as f64.
fn t_limits<A: Api>() -> (f64, f64, f64) {
    if A::EPS > 1e-10 {
        (
            f32::MAX as f64,
            f32::from_bits(1) as f64,
            f32::MIN_POSITIVE as f64,
        )
    } else {
        (f64::MAX, f64::from_bits(1), f64::MIN_POSITIVE)
    }
}

/// [`wide_one`]'s inputs and, as hard cases, the ends of T: subnormal components (the least
/// one alone, every component subnormal, and beside a normal one), components at the largest
/// finite number (one, and all four, where |q|² and |q| overflow T).
fn ends_one<A: Api>() -> Inputs<(Q,)> {
    let (hard, random) = wide_one::<A>();
    let (max, tiny, _) = t_limits::<A>();
    let mut hard = hard;
    hard.extend(
        [
            [tiny, 0.0, 0.0, 0.0],
            [0.0, -tiny, 0.0, 3.0 * tiny],
            [3.0 * tiny, 4.0 * tiny, 0.0, 4.0 * tiny],
            [tiny, 1e-30, 0.0, 0.0],
            [0.0, 0.0, max, 0.0],
            [max, -max, max, -max],
            [0.5 * max, 0.0, 0.0, -0.5 * max],
        ]
        .map(|q| (store::<A>(q),)),
    );
    (hard, random)
}

/// [`ends_one`] with zero and infinite and NaN components as hard cases too.
fn extreme_one<A: Api>() -> Inputs<(Q,)> {
    let (mut hard, random) = ends_one::<A>();
    hard.extend(
        [
            [0.0; 4],
            [f64::INFINITY, 0.0, 0.0, 0.0],
            [1.0, f64::NAN, 0.0, 0.0],
        ]
        .map(|q| (store::<A>(q),)),
    );
    (hard, random)
}

/// |a - b| / |q|, all three scaled by the same power of two first, so that a subnormal |q| is
/// not formed, and each component's difference less half T's least subnormal (by which a
/// component on the subnormal grid may be off from the exact value, whatever its accuracy).
fn relative_dist<A: Api>(a: &Q, b: &Q, q: &Q) -> f64 {
    let k = pow2_scale(q);
    let grid = t_limits::<A>().1 / k * 0.5;
    let d: Q = std::array::from_fn(|i| ((a[i] - b[i]).abs() / k - grid).max(0.0));
    norm(&d) / norm(&q.map(|c| c / k))
}

/// Nonzero q of magnitude 10^-wide..10^wide, with the hard cases scaled to both ends.
fn wide_one<A: Api>() -> Inputs<(Q,)> {
    let e = wide_exp10::<A>();
    let hard = hard_nonzero()
        .into_iter()
        .flat_map(|q| [q.map(|x| x * 10f64.powf(e)), q.map(|x| x * 10f64.powf(-e))])
        .map(|q| (store::<A>(q),))
        .collect();
    let random = (unit_quat(), -e..e)
        .prop_map(|(q, k)| (store::<A>(q.map(|x| x * 10f64.powf(k))),))
        .boxed();
    (hard, random)
}

/// Nonzero q whose |q|⁻² T holds: magnitudes 10^-e..10^e with e half of [`wide_exp10`] (less a
/// margin), the hard cases scaled to both ends, and (1, 1, 1, 1) times half the square root of
/// T's least normal number (|q|² is that number: m⁻² overflows, |q|⁻² does not).
fn square_range_one<A: Api>() -> Inputs<(Q,)> {
    let e = wide_exp10::<A>() / 2.0 - 3.0;
    let low = 0.5 * t_limits::<A>().2.sqrt();
    let mut hard: Vec<(Q,)> = hard_nonzero()
        .into_iter()
        .flat_map(|q| [q.map(|x| x * 10f64.powf(e)), q.map(|x| x * 10f64.powf(-e))])
        .map(|q| (store::<A>(q),))
        .collect();
    hard.push((store::<A>([low; 4]),));
    let random = (unit_quat(), -e..e)
        .prop_map(|(q, k)| (store::<A>(q.map(|x| x * 10f64.powf(k))),))
        .boxed();
    (hard, random)
}

fn general_pair<A: Api>() -> Inputs<(Q, Q)> {
    let hard = pairs(&nonzero_s::<A>(), &nonzero_s::<A>());
    let random = (nonzero_quat(3.0), nonzero_quat(3.0))
        .prop_map(|(a, b)| (store::<A>(a), store::<A>(b)))
        .boxed();
    (hard, random)
}

/// Hard pairs for slerp: every pair of hard unit quaternions, and each with itself negated.
fn unit_pairs_hard<A: Api>() -> Vec<(Q, Q)> {
    let u = unit_s::<A>();
    let mut v = pairs(&u, &u);
    v.extend(u.iter().map(|q| (*q, neg(*q))));
    v
}

fn unit_pair_s<A: Api>() -> BoxedStrategy<(Q, Q)> {
    unit_pair()
        .prop_map(|(a, b)| (store::<A>(a), store::<A>(b)))
        .boxed()
}

fn slerp_inputs<A: Api>() -> Inputs<(Q, Q, f64)> {
    let hard = triples(
        &unit_s::<A>(),
        &unit_s::<A>(),
        &scalars_s::<A>(&[0.0, 1.0, 0.5, -1.0, 2.5]),
    );
    let mut hard = hard;
    hard.extend(
        unit_s::<A>()
            .into_iter()
            .flat_map(|q| [(q, neg(q), 0.5), (q, neg(q), -1.5), (q, q, 3.0)]),
    );
    let random = (unit_pair(), lambda())
        .prop_map(|((a, b), l)| (store::<A>(a), store::<A>(b), A::round(l)))
        .boxed();
    (hard, random)
}

/// Inputs of the constant-rate checks: pairs with two values of λ in [-2, 3), the hard pairs
/// with four fixed ones.
fn rate_inputs<A: Api>(hard: &[(Q, Q)]) -> Inputs<(Q, Q, f64, f64)> {
    let fixed = pairs(hard, &[(0.0, 1.0), (0.25, 0.75), (-1.0, 2.0), (0.5, -2.0)])
        .into_iter()
        .map(|((a, b), (l1, l2))| (a, b, l1, l2))
        .collect();
    let random = (
        unit_pair(),
        scalar(-2.0, 3.0, vec![0.0, 1.0]),
        scalar(-2.0, 3.0, vec![0.5, 2.0]),
    )
        .prop_map(|((a, b), l1, l2)| (store::<A>(a), store::<A>(b), A::round(l1), A::round(l2)))
        .boxed();
    (fixed, random)
}

/// The checks of one generated module.
fn module_checks<A: Api>(opts: &Options, module_salt: u64) -> Vec<Check> {
    let salt = |k: u64| module_salt << 32 | k;
    let mut out = Vec::new();

    // Row 6: the product and its matrices.
    let (hard, random) = general_pair::<A>();
    out.push(run::<A, _>(
        Def {
            row: 6,
            name: "mul",
            claim: "|mul(a, b)| = |a||b| (unit and non-unit a, b); tol 2γ(4)".into(),
            params: &["a", "b"],
            hard: hard.clone(),
            random: random.clone(),
            eval: mul_norm::<A>,
        },
        opts,
        salt(1),
    ));
    out.push(run::<A, _>(
        Def {
            row: 6,
            name: "left_matrix",
            claim:
                "left_matrix(a)·b (faer, f64) = mul(a, b), relative to |a||b|; tol γ(4) + γ₆₄(4)"
                    .into(),
            params: &["a", "b"],
            hard: hard.clone(),
            random: random.clone(),
            eval: left_matrix_product::<A>,
        },
        opts,
        salt(2),
    ));
    out.push(run::<A, _>(
        Def {
            row: 6,
            name: "right_matrix",
            claim:
                "right_matrix(b)·a (faer, f64) = mul(a, b), relative to |a||b|; tol γ(4) + γ₆₄(4)"
                    .into(),
            params: &["a", "b"],
            hard,
            random,
            eval: right_matrix_product::<A>,
        },
        opts,
        salt(3),
    ));

    // Row 7: rotation of a vector.
    out.push(run::<A, _>(
        Def {
            row: 7,
            name: "rotate",
            claim: "|rotate(q, p)| = |p| for unit q, relative to |p|; tol √3(4γ(3) + 5γ(2)) + 2|η|"
                .into(),
            params: &["q", "p"],
            hard: pairs(&unit_s::<A>(), &vec_s::<A>()),
            random: (unit_quat(), vec3(-6.0, 6.0))
                .prop_map(|(q, p)| (store::<A>(q), round3::<A>(p)))
                .boxed(),
            eval: rotate_norm::<A>,
        },
        opts,
        salt(4),
    ));
    let rotate_inputs = || -> Inputs<(Q, V)> {
        (
            pairs(&unit_s::<A>(), &vec_s::<A>()),
            (unit_quat(), vec3(-6.0, 6.0))
                .prop_map(|(q, p)| (store::<A>(q), round3::<A>(p)))
                .boxed(),
        )
    };
    let (hard, random) = rotate_inputs();
    out.push(run::<A, _>(
        Def {
            row: 7,
            name: "rotate",
            claim: "rotate(q, p) = q ⊗ (0, p) ⊗ q* (Hamilton product written out, double-double), \
                    relative to |p|; tol √3(4γ(3) + 5γ(2))(1 + |η|)"
                .into(),
            params: &["q", "p"],
            hard,
            random,
            eval: rotate_sandwich::<A>,
        },
        opts,
        salt(36),
    ));
    let (hard, random) = rotate_inputs();
    out.push(run::<A, _>(
        Def {
            row: 8,
            name: "to_rotation_matrix",
            claim: "to_rotation_matrix(q)·p = q ⊗ (0, p) ⊗ q* (double-double), relative to |p|; \
                    tol 15u(1 + 2|η|)"
                .into(),
            params: &["q", "p"],
            hard,
            random,
            eval: rotation_matrix_applies_the_rotation::<A>,
        },
        opts,
        salt(37),
    ));
    let (hard, random) = ends_one::<A>();
    out.push(run::<A, _>(
        Def {
            row: 2,
            name: "norm",
            claim: "norm(q) = |q| for q of every magnitude and at the ends of the range; tol 5u"
                .into(),
            params: &["q"],
            hard,
            random,
            eval: norm_of_q::<A>,
        },
        opts,
        salt(47),
    ));
    let (hard, random) = nonzero_one::<A>(3.0);
    out.push(run::<A, _>(
        Def {
            row: 2,
            name: "norm_squared",
            claim: "norm_squared(q) = s² + |v|² (double-double), where it and its squares are \
                    normal; tol γ(4)"
                .into(),
            params: &["q"],
            hard,
            random,
            eval: norm_squared_of_q::<A>,
        },
        opts,
        salt(48),
    ));
    let (hard, random) = extreme_one::<A>();
    out.push(run::<A, _>(
        Def {
            row: 3,
            name: "conjugate",
            claim: "conjugate(q) and unit_inverse(q) are (s, -v) bit for bit, NaN and infinite \
                    components included"
                .into(),
            params: &["q"],
            hard,
            random,
            eval: conjugate_exactly::<A>,
        },
        opts,
        salt(49),
    ));
    let (hard, random) = general_pair::<A>();
    out.push(run::<A, _>(
        Def {
            row: 5,
            name: "cross",
            claim: "cross(a, b) = ½(a ⊗ b - b* ⊗ a*) (double-double), relative to |a||b|; \
                    tol 2(γ(4) + u)"
                .into(),
            params: &["a", "b"],
            hard,
            random,
            eval: cross_as_the_table::<A>,
        },
        opts,
        salt(50),
    ));
    let axes: Vec<V> = [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.6, -0.8]]
        .into_iter()
        .map(round3::<A>)
        .collect();
    let angles = scalars_s::<A>(&[0.0, PI, 2.0 * PI, -PI, 1e-9, 1e6]);
    out.push(run::<A, _>(
        Def {
            row: 1,
            name: "from_axis_angle",
            claim: "from_axis_angle(axis, θ) = (cos(θ/2), axis sin(θ/2)) (f64), unit axis; \
                    tol 3.7u + 2ε₆₄"
                .into(),
            params: &["axis", "angle"],
            hard: pairs(&axes, &angles),
            random: (unit_vec(), scalar(-20.0, 20.0, vec![0.0, PI, 1e-9]))
                .prop_map(|(a, t)| (round3::<A>(a), A::round(t)))
                .boxed(),
            eval: axis_angle_reference::<A>,
        },
        opts,
        salt(51),
    ));
    let mut hard: Vec<(M3,)> = unit_s::<A>()
        .iter()
        .map(|q| (rotation_matrix_of(&math::<A>(q)).map(|r| r.map(A::round)),))
        .collect();
    let id = rotation_matrix_of(&[1.0, 0.0, 0.0, 0.0]);
    let grow = 1.0 + 2.0 * A::EPS.sqrt();
    hard.extend([
        (id.map(|r| r.map(|x| -x)),),
        (id.map(|r| r.map(|x| A::round(x * grow))),),
        ([[0.0; 3]; 3],),
        ([[1.0, 0.0, 0.0], [0.0, f64::NAN, 0.0], [0.0, 0.0, 1.0]],),
    ]);
    out.push(run::<A, _>(
        Def {
            row: 9,
            name: "try_from_rotation_matrix",
            claim: "try_from_rotation_matrix(m) is Some(from_rotation_matrix(m)) bit for bit \
                    exactly where every entry of m mᵀ - 1 is within sqrt(ε) and det m > 0 \
                    (double-double), None elsewhere"
                .into(),
            params: &["m"],
            hard,
            random: (
                unit_quat(),
                proptest::array::uniform9(-1.0f64..1.0),
                -12.0f64..0.0,
                any::<bool>(),
            )
                .prop_map(|(q, e, k, flip)| {
                    let r = rotation_matrix_of(&q);
                    let scale = 10f64.powf(k);
                    let sign = if flip { -1.0 } else { 1.0 };
                    let m: M3 = std::array::from_fn(|i| {
                        std::array::from_fn(|j| A::round(sign * (r[i][j] + scale * e[i * 3 + j])))
                    });
                    (m,)
                })
                .boxed(),
            eval: try_from_rotation_matrix_guard::<A>,
        },
        opts,
        salt(52),
    ));
    let (hard, random) = square_range_one::<A>();
    out.push(run::<A, _>(
        Def {
            row: 13,
            name: "pow",
            claim: "pow(q, -2) ⊗ q ⊗ q = 1 (double-double products), q of every magnitude whose \
                    |q|⁻² T holds, |q|² at the least normal number included; tol P(2)"
                .into(),
            params: &["q"],
            hard,
            random,
            eval: pow_minus_two::<A>,
        },
        opts,
        salt(46),
    ));
    let (hard, random) = ends_one::<A>();
    out.push(run::<A, _>(
        Def {
            row: 3,
            name: "inverse",
            claim: "inverse(q) ⊗ q = 1 (double-double product), q of every magnitude and at the \
                    ends of the range; tol γ(7) + (least subnormal)|q|"
                .into(),
            params: &["q"],
            hard,
            random,
            eval: inverse_times_q::<A>,
        },
        opts,
        salt(38),
    ));
    let (hard, random) = extreme_one::<A>();
    out.push(run::<A, _>(
        Def {
            row: 3,
            name: "try_inverse",
            claim: "try_inverse(q) is None exactly where |q| is 0 or not finite in T, else \
                    Some(inverse(q)) bit for bit"
                .into(),
            params: &["q"],
            hard: hard.clone(),
            random: random.clone(),
            eval: try_inverse_guard::<A>,
        },
        opts,
        salt(39),
    ));
    out.push(run::<A, _>(
        Def {
            row: 2,
            name: "normalize",
            claim: "normalize(q) = q/|q| for every finite nonzero q, subnormal and overflowing \
                    |q|² included; tol γ(4)/2 + γ(3) + u² + 2ε₆₄"
                .into(),
            params: &["q"],
            hard: hard.clone(),
            random: random.clone(),
            eval: normalize_direction::<A>,
        },
        opts,
        salt(40),
    ));
    out.push(run::<A, _>(
        Def {
            row: 2,
            name: "try_normalize",
            claim: "try_normalize(q) is None exactly where |q| is 0 or not finite in T, else \
                    Some(normalize(q)) bit for bit"
                .into(),
            params: &["q"],
            hard,
            random,
            eval: try_normalize_guard::<A>,
        },
        opts,
        salt(41),
    ));
    let (hard, random) = rotate_inputs();
    out.push(run::<A, _>(
        Def {
            row: 7,
            name: "rotate_inverse",
            claim: "rotate_inverse(q, p) = q* ⊗ (0, p) ⊗ q (double-double), relative to |p|; \
                    tol √3(4γ(3) + 5γ(2))(1 + |η|)"
                .into(),
            params: &["q", "p"],
            hard,
            random,
            eval: rotate_inverse_sandwich::<A>,
        },
        opts,
        salt(42),
    ));
    let (hard, random) = unit_one::<A>();
    out.push(run::<A, _>(
        Def {
            row: 13,
            name: "to_rotation_vector",
            claim: "to_rotation_vector(q) = to_rotation_vector(-q) bit for bit".into(),
            params: &["q"],
            hard: hard.clone(),
            random: random.clone(),
            eval: rotation_vector_of_minus_q::<A>,
        },
        opts,
        salt(43),
    ));
    out.push(run::<A, _>(
        Def {
            row: 13,
            name: "to_rotation_vector",
            claim:
                "|to_rotation_vector(q)| ≤ π + 23u and from_rotation_vector(to_rotation_vector(q)) \
                    = ±q, unit q; tol 29u + |η|/2"
                    .into(),
            params: &["q"],
            hard,
            random,
            eval: rotation_vector_round_trip::<A>,
        },
        opts,
        salt(44),
    ));

    // Row 8: the rotation matrix.
    let (hard, random) = unit_one::<A>();
    out.push(run::<A, _>(
        Def {
            row: 8,
            name: "to_rotation_matrix",
            claim: "R Rᵀ = I for R = to_rotation_matrix(q), unit q (faer, f64), max entry; \
                    tol 2√3·5u + γ₆₄(3) + 4|η|"
                .into(),
            params: &["q"],
            hard: hard.clone(),
            random: random.clone(),
            eval: rotation_matrix_orthogonal::<A>,
        },
        opts,
        salt(5),
    ));
    out.push(run::<A, _>(
        Def {
            row: 8,
            name: "to_rotation_matrix",
            claim: "det R = 1 for R = to_rotation_matrix(q), unit q (faer LU, f64); \
                    tol 3√3·5u + 36√3 γ₆₄(3) + γ₆₄(2) + 4|η|"
                .into(),
            params: &["q"],
            hard: hard.clone(),
            random: random.clone(),
            eval: rotation_matrix_determinant::<A>,
        },
        opts,
        salt(6),
    ));
    out.push(run::<A, _>(
        Def {
            row: 8,
            name: "to_rotation_matrix",
            claim: "the eigenvector of R = to_rotation_matrix(q) for eigenvalue 1 (faer eigen, \
                    f64) is ±v/|v|, unit q with |v| >= 1e-3 (smaller: undefined); \
                    tol (π/2)‖E‖/(2|v| - 2‖E‖) + 3ε₆₄, ‖E‖ = 15u + 90u₆₄"
                .into(),
            params: &["q"],
            hard: hard.clone(),
            random: random.clone(),
            eval: rotation_matrix_axis::<A>,
        },
        opts,
        salt(7),
    ));

    // Row 9: back from the matrix.
    out.push(run::<A, _>(
        Def {
            row: 9,
            name: "from_rotation_matrix",
            claim: "from_rotation_matrix(to_rotation_matrix(q)) = ±q with s >= 0, unit q; \
                    tol 4.4(5u + 2|η|) + |η|/2 + 21u"
                .into(),
            params: &["q"],
            hard,
            random,
            eval: rotation_matrix_round_trip::<A>,
        },
        opts,
        salt(8),
    ));

    // Row 10 and 11: derivative and angular velocity.
    let (hard, random) = velocity_inputs::<A>();
    out.push(run::<A, _>(
        Def {
            row: 10,
            name: "omega_matrix",
            claim: "0.5·omega_matrix(ω)·q (faer, f64) = derivative(q, ω), relative to |ω||q|; \
                    tol (γ(3) + γ₆₄(4))/2"
                .into(),
            params: &["q", "omega"],
            hard: hard.clone(),
            random: random.clone(),
            eval: omega_matrix_product::<A>,
        },
        opts,
        salt(9),
    ));
    out.push(run::<A, _>(
        Def {
            row: 11,
            name: "angular_velocity",
            claim: "angular_velocity(q, derivative(q, ω)) = ω for nonzero q, relative to |ω|; \
                    tol √3γ(8) + 2γ(3)"
                .into(),
            params: &["q", "omega"],
            hard: hard.clone(),
            random: random.clone(),
            eval: angular_velocity_round_trip::<A>,
        },
        opts,
        salt(10),
    ));
    out.push(run::<A, _>(
        Def {
            row: 11,
            name: "angular_velocity",
            claim: "scalar part of 2·mul(derivative(q, ω), inverse(q)) = 0, relative to |ω|; \
                    tol γ(4) + 2γ(3) + γ(5)"
                .into(),
            params: &["q", "omega"],
            hard,
            random,
            eval: angular_velocity_scalar_zero::<A>,
        },
        opts,
        salt(11),
    ));

    // Row 12 and 14: step and integrate.
    let (hard, random) = motion_inputs::<A>();
    out.push(run::<A, _>(
        Def {
            row: 12,
            name: "step",
            claim: "|step(q, ω, h)| = |q|, ω h from 0 to 1e9; tol 14u·m² + 2γ(3)m + u, \
                    m = min(2, 2|sin(x/2)| + 3.5u·x) + 16u, x = h|ω|/2"
                .into(),
            params: &["q", "omega", "h"],
            hard: hard.clone(),
            random: random.clone(),
            eval: step_norm::<A>,
        },
        opts,
        salt(12),
    ));
    out.push(run::<A, _>(
        Def {
            row: 14,
            name: "integrate",
            claim: "|integrate(q0, ω, t)| = |q0|, ω t from 0 to 1e9; tol 8.5u + 2γ(4)(1 + 8.5u)"
                .into(),
            params: &["q0", "omega", "t"],
            hard: hard.clone(),
            random: random.clone(),
            eval: integrate_norm::<A>,
        },
        opts,
        salt(13),
    ));
    out.push(run::<A, _>(
        Def {
            row: 12,
            name: "step",
            claim: "step(q, ω, h) = integrate(q, ω, h), componentwise relative to |q|; \
                    tol 15.1u + γ(4) + γ(3)m + u"
                .into(),
            params: &["q", "omega", "h"],
            hard,
            random,
            eval: step_equals_integrate::<A>,
        },
        opts,
        salt(14),
    ));
    let (hard, random) = fd_inputs::<A>();
    out.push(run::<A, _>(
        Def {
            row: 14,
            name: "integrate",
            claim: "central difference of integrate(q0, ω, ·) at t = derivative(integrate(q0, ω, t), ω), \
                    h = cbrt(3E)/max(w, 1); tol h²w³/6 + (E₊ + E₋)/2h + wE + 2γ(3)w + 2ε₆₄w, \
                    E = 8.5u + 2γ(4) + 3.5u·w|t|, w = |ω|/2"
                .into(),
            params: &["q0", "omega", "t"],
            hard: hard.clone(),
            random: random.clone(),
            eval: integrate_derivative::<A>,
        },
        opts,
        salt(15),
    ));
    out.push(run::<A, _>(
        Def {
            row: 12,
            name: "step",
            claim: "central difference of step(q, ω, ·) at h = derivative(step(q, ω, h), ω), \
                    the same step size and tolerance as for integrate, with \
                    E = 16u + 2γ(3)(2 + 16u) + u + 3.5u·w|h|"
                .into(),
            params: &["q", "omega", "h"],
            hard,
            random,
            eval: step_derivative::<A>,
        },
        opts,
        salt(16),
    ));

    // Row 13: powers, exp and log.
    let (hard, random) = nonzero_one::<A>(3.0);
    out.push(run::<A, _>(
        Def {
            row: 13,
            name: "pow",
            claim: "pow(q, 0) = identity() exactly, nonzero q; tol 0".into(),
            params: &["q"],
            hard: hard.clone(),
            random: random.clone(),
            eval: pow_zero::<A>,
        },
        opts,
        salt(17),
    ));
    out.push(run::<A, _>(
        Def {
            row: 13,
            name: "pow",
            claim: "pow(q, 1) = q, nonzero q, relative to |q|; tol P(1) = (22.75 + 3π)u".into(),
            params: &["q"],
            hard: hard.clone(),
            random: random.clone(),
            eval: pow_one::<A>,
        },
        opts,
        salt(18),
    ));
    out.push(run::<A, _>(
        Def {
            row: 13,
            name: "exp",
            claim: "exp(log(q)) = q, nonzero q, relative to |q|; tol (18.25 + 9π + 3|ln|q||)u"
                .into(),
            params: &["q"],
            hard,
            random,
            eval: exp_of_log::<A>,
        },
        opts,
        salt(19),
    ));
    // The same three over the whole range of the scalar type (|q| from 1e-30 to 1e30 in f32,
    // 1e-300 to 1e300 in f64), where the squares of the components leave it, and at its ends:
    // every component subnormal, and |q| past the largest finite number.
    let (hard, random) = ends_one::<A>();
    out.push(run::<A, _>(
        Def {
            row: 13,
            name: "pow",
            claim: "pow(q, 0) = identity() exactly, |q| over the whole range; tol 0".into(),
            params: &["q"],
            hard: hard.clone(),
            random: random.clone(),
            eval: pow_zero::<A>,
        },
        opts,
        salt(29),
    ));
    out.push(run::<A, _>(
        Def {
            row: 13,
            name: "pow",
            claim: "pow(q, 1) = q, |q| over the whole range, relative to |q|; tol P(1)".into(),
            params: &["q"],
            hard: hard.clone(),
            random: random.clone(),
            eval: pow_one::<A>,
        },
        opts,
        salt(30),
    ));
    out.push(run::<A, _>(
        Def {
            row: 13,
            name: "log",
            claim: "exp(log(q)) = q, |q| over the whole range, relative to |q|; \
                    tol (18.25 + 9π + 3|ln|q||)u"
                .into(),
            params: &["q"],
            hard,
            random,
            eval: exp_of_log::<A>,
        },
        opts,
        salt(31),
    ));
    let (hard, random) = ends_one::<A>();
    out.push(run::<A, _>(
        Def {
            row: 13,
            name: "log",
            claim: "log(q) = (ln|q|, atan2(|v|, s) v/|v|) from q scaled exactly (f64), |q| over \
                    the whole range and at its ends; tol (3|ln|q|| + 14.75 + 5.5π)u + reference"
                .into(),
            params: &["q"],
            hard,
            random,
            eval: log_reference::<A>,
        },
        opts,
        salt(45),
    ));
    out.push(run::<A, _>(
        Def {
            row: 13,
            name: "pow",
            claim: "|pow(q, t)| = 1 for unit q, t in [-50, 50]; tol |t||η|/2 + 5u|t| + 9.5u".into(),
            params: &["q", "t"],
            hard: pairs(
                &unit_s::<A>(),
                &scalars_s::<A>(&[0.0, 1.0, -1.0, 0.5, 2.0, -3.5, 50.0]),
            ),
            random: (
                unit_quat(),
                scalar(-5.0, 5.0, vec![0.0, 1.0, -1.0, 50.0, -50.0]),
            )
                .prop_map(|(q, t)| (store::<A>(q), A::round(t)))
                .boxed(),
            eval: pow_norm::<A>,
        },
        opts,
        salt(20),
    ));
    out.push(run::<A, _>(
        Def {
            row: 13,
            name: "pow",
            claim: "mul(pow(q, a), pow(q, b)) = pow(q, a + b), nonzero q, relative to |q|^(a+b); \
                    tol P(a) + P(b) + P(a+b) + 2γ(4) + u|a+b|(|ln|q|| + π), \
                    P(t) = |t|(6.25 + 3π)u + 9.5u"
                .into(),
            params: &["q", "a", "b"],
            hard: triples(
                &nonzero_s::<A>(),
                &scalars_s::<A>(&[0.0, 1.0, 0.5, -2.0]),
                &scalars_s::<A>(&[1.0, -0.25, 3.0]),
            ),
            random: (
                nonzero_quat(1.0),
                scalar(-3.0, 3.0, vec![0.0, 1.0, -1.0, 0.5]),
                scalar(-3.0, 3.0, vec![0.0, 1.0, 2.0, -0.5]),
            )
                .prop_map(|(q, a, b)| (store::<A>(q), A::round(a), A::round(b)))
                .boxed(),
            eval: pow_add::<A>,
        },
        opts,
        salt(21),
    ));

    // Row 14: slerp.
    let (hard, random) = slerp_inputs::<A>();
    out.push(run::<A, _>(
        Def {
            row: 14,
            name: "slerp",
            claim: "|slerp(q1, q2, λ)| = 1 for unit q1, q2, λ in [-3, 4); \
                    tol |η1|/2 + 5.5u + 2γ(4)"
                .into(),
            params: &["q1", "q2", "lambda"],
            hard: hard.clone(),
            random: random.clone(),
            eval: slerp_norm::<A>,
        },
        opts,
        salt(22),
    ));
    out.push(run::<A, _>(
        Def {
            row: 14,
            name: "slerp_shortest",
            claim: "|slerp_shortest(q1, q2, λ)| = 1 for unit q1, q2, λ in [-3, 4); tol \
                    (W₁²|η1| + W₂²|η2|)/2 + |W₁W₂|(γ(4) + (|η1| + |η2|)/2) \
                    + (8.5 + 2(|W₁| + |W₂|))u, W the exact weights"
                .into(),
            params: &["q1", "q2", "lambda"],
            hard,
            random,
            eval: slerp_shortest_norm::<A>,
        },
        opts,
        salt(23),
    ));
    let hard = unit_pairs_hard::<A>();
    out.push(run::<A, _>(
        Def {
            row: 14,
            name: "slerp",
            claim: "slerp(q1, q2, 0) = q1 exactly; tol 0".into(),
            params: &["q1", "q2"],
            hard: hard.clone(),
            random: unit_pair_s::<A>(),
            eval: slerp_start::<A>,
        },
        opts,
        salt(25),
    ));
    out.push(run::<A, _>(
        Def {
            row: 14,
            name: "slerp",
            claim: "slerp(q1, q2, 1) = q2; tol (|η1| + |η2|)/2 + 4γ(4) + (8 + π)u".into(),
            params: &["q1", "q2"],
            hard: hard.clone(),
            random: unit_pair_s::<A>(),
            eval: slerp_end::<A>,
        },
        opts,
        salt(26),
    ));
    let (rate_hard, rate_random) = rate_inputs::<A>(&hard);
    out.push(run::<A, _>(
        Def {
            row: 14,
            name: "slerp",
            claim: "angle(slerp(λ1), slerp(λ2)) = |λ1 - λ2|·angle(q1, q2) (mod 2π into [0, π]), \
                    λ in [-2, 3); tol |λ1-λ2|(2γ(4) + (2.5 + π)u + 2ε₆₄) \
                    + Σ(4u + |λi|πu + 2γ(4)) + 2ε₆₄"
                .into(),
            params: &["q1", "q2", "lambda1", "lambda2"],
            hard: rate_hard.clone(),
            random: rate_random.clone(),
            eval: slerp_constant_rate::<A>,
        },
        opts,
        salt(27),
    ));
    // q2 = ±q1: unit q1 and λ.
    let pm_hard = pairs(&unit_s::<A>(), &scalars_s::<A>(&[0.0, 1.0, 0.5, -1.0, 3.0]));
    let pm_random = (unit_quat(), lambda())
        .prop_map(|(q, l)| (store::<A>(q), A::round(l)))
        .boxed();
    out.push(run::<A, _>(
        Def {
            row: 14,
            name: "slerp",
            claim: "slerp is finite for q2 = ±q1, and slerp(q1, q1, λ) = q1 exactly; tol 0".into(),
            params: &["q1", "lambda"],
            hard: pm_hard.clone(),
            random: pm_random.clone(),
            eval: slerp_at_plus_minus::<A>,
        },
        opts,
        salt(28),
    ));
    out.push(run::<A, _>(
        Def {
            row: 14,
            name: "slerp_shortest",
            claim: "slerp_shortest(q1, ±q1, λ) = q1; tol (|λ(λ-1)|(|η1| + γ(4))·1.001 \
                    + (3 + 2(|1-λ| + |λ|))u)|q1|"
                .into(),
            params: &["q1", "lambda"],
            hard: pm_hard,
            random: pm_random,
            eval: slerp_shortest_at_plus_minus::<A>,
        },
        opts,
        salt(24),
    ));
    out.push(run::<A, _>(
        Def {
            row: 14,
            name: "slerp_shortest",
            claim: "slerp_shortest(q1, q2, 0) = q1 exactly; tol 0".into(),
            params: &["q1", "q2"],
            hard: hard.clone(),
            random: unit_pair_s::<A>(),
            eval: slerp_shortest_start::<A>,
        },
        opts,
        salt(32),
    ));
    out.push(run::<A, _>(
        Def {
            row: 14,
            name: "slerp_shortest",
            claim: "slerp_shortest(q1, q2, 1) = σq2, σ = -1 where dot(q1, q2) < 0; \
                    tol (18 + π)u·max(|q1|, |q2|)"
                .into(),
            params: &["q1", "q2"],
            hard: hard.clone(),
            random: unit_pair_s::<A>(),
            eval: slerp_shortest_end::<A>,
        },
        opts,
        salt(33),
    ));
    out.push(run::<A, _>(
        Def {
            row: 14,
            name: "slerp_shortest",
            claim: "angle(slerp_shortest(λ1), slerp_shortest(λ2)) = |λ1 - λ2|·angle(q1, σq2), \
                    λ in [-2, 3), for sin²Θ ≥ 64δ; tol |λ1-λ2|Θ·2u + (|λ1|+|λ2|)Θu + \
                    |g-1||B₁| + |ε||B₂| + Σ(3u + 2u|W₁| + 7.5u|W₂|) + 2ε₆₄(1 + |λ1-λ2|)"
                .into(),
            params: &["q1", "q2", "lambda1", "lambda2"],
            hard: rate_hard,
            random: rate_random,
            eval: slerp_shortest_rate::<A>,
        },
        opts,
        salt(34),
    ));
    let (hard, random) = slerp_inputs::<A>();
    out.push(run::<A, _>(
        Def {
            row: 14,
            name: "slerp_shortest",
            claim: "slerp_shortest(q1, q2, λ) = W₁q1 + W₂σq2 (exact weights) for close pairs, \
                    sin²Θ < 64δ; tol (2λ²δ + |λ|δ + (2 + |W₁| + |W₂|)u)|q1| \
                    + (|λ(λ²-1)|δ/3 + 8.5u|λ|)(Θ + (|η1| + |η2|)/2) + u(|W₁| + |W₂| + 1) \
                    + 2ε₆₄(|W₁| + |W₂|)"
                .into(),
            params: &["q1", "q2", "lambda"],
            hard,
            random,
            eval: slerp_shortest_close::<A>,
        },
        opts,
        salt(35),
    ));
    out
}

/// The numeric checks of the generated functions, for both layouts and both scalar types.
pub fn checks(opts: &Options) -> Vec<Check> {
    let mut out = Vec::new();
    out.extend(checks_of::<SvF64>(opts));
    out.extend(checks_of::<SvF32>(opts));
    out.extend(checks_of::<VsF64>(opts));
    out.extend(checks_of::<VsF32>(opts));
    out
}

/// The checks of one implementation of the API: a generated module, or (in the tests) a
/// deliberately wrong one, to show that the checks find what they should.
pub fn checks_of<A: Api>(opts: &Options) -> Vec<Check> {
    let module_salt = 2 * A::LAYOUT as u64 + u64::from(A::SCALAR == Scalar::F32);
    module_checks::<A>(opts, module_salt + 1)
}

// ---------------------------------------------------------------------------------------------
// Single properties for property tests (inputs in mathematical order, rounded to the module's
// scalar type)

macro_rules! dispatch {
    ($module:expr, $f:ident, $args:expr) => {
        match $module {
            Module::SvF64 => $f::<SvF64>($args),
            Module::SvF32 => $f::<SvF32>($args),
            Module::VsF64 => $f::<VsF64>($args),
            Module::VsF32 => $f::<VsF32>($args),
        }
    };
}

fn mul_norm_math<A: Api>((a, b): (Q, Q)) -> Option<Compared> {
    mul_norm::<A>(&(store::<A>(a), store::<A>(b)))
}

fn av_math<A: Api>((q, w): (Q, V)) -> Option<Compared> {
    angular_velocity_round_trip::<A>(&(store::<A>(q), round3::<A>(w)))
}

fn rate_math<A: Api>((q1, q2, l1, l2): (Q, Q, f64, f64)) -> Option<Compared> {
    slerp_constant_rate::<A>(&(store::<A>(q1), store::<A>(q2), A::round(l1), A::round(l2)))
}

fn round_trip_math<A: Api>(q: Q) -> Option<Compared> {
    rotation_matrix_round_trip::<A>(&(store::<A>(q),))
}

/// |mul(a, b)| = |a||b| in one module.
pub fn mul_preserves_norm(module: Module, a: Q, b: Q) -> Option<Compared> {
    dispatch!(module, mul_norm_math, (a, b))
}

/// angular_velocity(q, derivative(q, ω)) = ω in one module.
pub fn angular_velocity_inverts_derivative(module: Module, q: Q, omega: V) -> Option<Compared> {
    dispatch!(module, av_math, (q, omega))
}

/// The constant angular rate of slerp in one module.
pub fn slerp_has_constant_rate(
    module: Module,
    q1: Q,
    q2: Q,
    lambda1: f64,
    lambda2: f64,
) -> Option<Compared> {
    dispatch!(module, rate_math, (q1, q2, lambda1, lambda2))
}

/// from_rotation_matrix(to_rotation_matrix(q)) = ±q in one module.
pub fn rotation_matrix_inverts(module: Module, q: Q) -> Option<Compared> {
    dispatch!(module, round_trip_math, q)
}
