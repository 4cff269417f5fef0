//! The error model of the checks: how a tolerance is built (γ(n) of the unit roundoff u), how
//! an error is measured (exactly, in double-double), and what one case's comparison is.
//!
//! `u = ε/2` is the unit roundoff of the scalar type T (`f32` or `f64`). A sum of n products
//! computed left to right carries a relative error of at most `γ(n) = n u / (1 - n u)` on each
//! term (Higham, *Accuracy and Stability of Numerical Algorithms*, §3.1). The float functions
//! `sqrt` are correctly rounded (error ≤ u); `sin`, `cos`, `exp`, `ln`, `atan2`, `powf` are
//! taken to be within 1 ulp (≤ 2u relative). That is an assumption about the platform's libm
//! (glibc's documented aim for these functions), not something IEEE 754 guarantees; a libm
//! that errs by more would show here as failures of the checks that use these functions.
//! Every bound of the checks is a first-order bound: terms in ε² are far below ε and left out.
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

use super::api::{t_limits, Api, Q};

pub(super) const EPS64: f64 = f64::EPSILON;

pub(super) const U64: f64 = f64::EPSILON / 2.0;

pub(super) const SQRT3: f64 = 1.732_050_807_568_877_2;

/// γ(n) = n u / (1 - n u) with u = ε/2: the relative error bound of n roundings.
pub(super) fn gamma(n: f64, eps: f64) -> f64 {
    let u = eps / 2.0;
    n * u / (1.0 - n * u)
}

/// A double-double number hi + lo, |lo| <= ulp(hi)/2.
#[derive(Clone, Copy, Debug)]
pub(super) struct Dd {
    hi: f64,
    lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

impl Dd {
    pub(super) const ONE: Dd = Dd { hi: 1.0, lo: 0.0 };

    pub(super) fn norm(self) -> Dd {
        let (hi, lo) = two_sum(self.hi, self.lo);
        Dd { hi, lo }
    }

    pub(super) fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        Dd {
            hi: s,
            lo: e + self.lo + o.lo,
        }
        .norm()
    }

    pub(super) fn sub(self, o: Dd) -> Dd {
        self.add(Dd {
            hi: -o.hi,
            lo: -o.lo,
        })
    }

    pub(super) fn mul(self, o: Dd) -> Dd {
        let p = self.hi * o.hi;
        let e = self.hi.mul_add(o.hi, -p);
        Dd {
            hi: p,
            lo: e + self.hi * o.lo + self.lo * o.hi,
        }
        .norm()
    }

    pub(super) fn value(self) -> f64 {
        self.hi + self.lo
    }
}

/// A double-double number from an f64, exactly.
pub(super) fn dd(x: f64) -> Dd {
    Dd { hi: x, lo: 0.0 }
}

/// Σ xᵢ², accurate to a few units in the last place of f64 (relative ~2⁻¹⁰⁴).
pub(super) fn sumsq(v: &[f64]) -> Dd {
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
pub(super) fn pow2_scale(v: &[f64]) -> f64 {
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
pub(super) fn norm(v: &[f64]) -> f64 {
    let k = pow2_scale(v);
    let w: Vec<f64> = v.iter().map(|x| x / k).collect();
    k * sumsq(&w).value().sqrt()
}

/// η = |q|² - 1, exactly up to f64 rounding of the result.
pub(super) fn eta(q: &[f64]) -> f64 {
    sumsq(q).sub(Dd::ONE).value()
}

/// |a| - sqrt(target²) for the squared target given exactly: (|a|² - target²)/(|a| + target).
pub(super) fn norm_minus(a: &[f64], target_sq: Dd) -> f64 {
    let sa = sumsq(a);
    sa.sub(target_sq).value() / (sa.value().sqrt() + target_sq.value().sqrt())
}

pub(super) fn dist(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    norm(&d)
}

/// max(a, b), NaN if either is (`f64::max` would drop a NaN and hide a non-finite side).
pub(super) fn nmax(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// min(a, b), NaN if either is.
pub(super) fn nmin(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.min(b)
    }
}

pub(super) fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, nmax)
}

pub(super) fn neg(q: Q) -> Q {
    q.map(|x| -x)
}

pub(super) fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Whether x, moved up by the relative amount `rel`, is past T's largest finite number: a
/// result that large may round to infinity within the tolerance.
pub(super) fn overflows_within<A: Api>(x: f64, rel: f64) -> bool {
    let y = x * (1.0 + rel);
    y.is_nan() || y > t_limits::<A>().0
}

/// |a - b| / |q|, all three scaled by the same power of two first, so that a subnormal |q| is
/// not formed, and each component's difference less half T's least subnormal (by which a
/// component on the subnormal grid may be off from the exact value, whatever its accuracy).
pub(super) fn relative_dist<A: Api>(a: &Q, b: &Q, q: &Q) -> f64 {
    let k = pow2_scale(q);
    let grid = t_limits::<A>().1 / k * 0.5;
    let d: Q = std::array::from_fn(|i| ((a[i] - b[i]).abs() / k - grid).max(0.0));
    norm(&d) / norm(&q.map(|c| c / k))
}

/// Both sides of one case of a check, the error between them and the tolerance it must meet.
#[derive(Clone, Debug, PartialEq)]
pub struct Compared {
    pub error: f64,
    pub tolerance: f64,
    pub lhs: Vec<f64>,
    pub rhs: Vec<f64>,
}

impl Compared {
    pub(super) fn new(error: f64, tolerance: f64, lhs: &[f64], rhs: &[f64]) -> Compared {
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

/// `out` equals `want` bit for bit (up to the sign of zero): tolerance 0.
pub(super) fn exactly(out: &[f64], want: &[f64]) -> Compared {
    Compared::new(max_abs_diff(out, want), 0.0, out, want)
}

/// A checked function's answer against the expected one: `Some` of the unchecked function's
/// result bit for bit where `want_some`, `None` where `want_none`; error 0 or ∞. The sides
/// shown are 1 for `Some` and 0 for `None`, then `extra`.
pub(super) fn checked_answer(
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
