//! Correct rounding of exact values to f32 and f64: a rational, or the square root of a
//! nonnegative rational, rounded once to the nearest float, ties to even, with gradual underflow
//! to the subnormals and overflow to infinity as IEEE 754 rounds.
//!
//! Every expected value of the vectors passes through here exactly once: the exact (rational)
//! references hand over their exact value, the high-precision ones their 300-bit value as the
//! rational it is.

use num_bigint::{BigInt, Sign};
use num_integer::{Integer, Roots};
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// The scalar type of a vectors file: its precision and exponent range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Precision {
    F32,
    F64,
}

impl Precision {
    /// Significand bits, the implicit one included.
    pub fn bits(self) -> u32 {
        match self {
            Precision::F32 => 24,
            Precision::F64 => 53,
        }
    }

    /// The exponent of the least normal number.
    pub fn emin(self) -> i64 {
        match self {
            Precision::F32 => -126,
            Precision::F64 => -1022,
        }
    }

    /// The exponent of the largest finite number.
    pub fn emax(self) -> i64 {
        match self {
            Precision::F32 => 127,
            Precision::F64 => 1023,
        }
    }

    /// Machine epsilon, 2^(1 - bits).
    pub fn eps(self) -> f64 {
        match self {
            Precision::F32 => f32::EPSILON as f64,
            Precision::F64 => f64::EPSILON,
        }
    }

    /// The least positive subnormal number.
    pub fn least(self) -> f64 {
        match self {
            Precision::F32 => f32::from_bits(1) as f64,
            Precision::F64 => f64::from_bits(1),
        }
    }

    /// The least positive normal number.
    pub fn min_normal(self) -> f64 {
        match self {
            Precision::F32 => f32::MIN_POSITIVE as f64,
            Precision::F64 => f64::MIN_POSITIVE,
        }
    }

    /// The largest finite number.
    pub fn max(self) -> f64 {
        match self {
            Precision::F32 => f32::MAX as f64,
            Precision::F64 => f64::MAX,
        }
    }

    /// x rounded to this type (exact for f64; for f32 the nearest f32, held in an f64).
    pub fn round(self, x: f64) -> f64 {
        match self {
            Precision::F32 => x as f32 as f64,
            Precision::F64 => x,
        }
    }

    /// The spacing of this type's floats at x: 2^(e + 1 - bits) for 2^e ≤ |x| < 2^(e + 1), and
    /// the least subnormal below the least normal number (at 0 too). The unit of `tolerance_ulp`.
    pub fn ulp(self, x: f64) -> f64 {
        let a = x.abs();
        if !a.is_finite() {
            return f64::NAN;
        }
        if a < self.min_normal() {
            return self.least();
        }
        // 2^e for 2^e <= a < 2^(e+1): a's exponent bits with a zero significand (a is an f64,
        // normal in f64 since it is at least f32's least normal number).
        let e2 = f64::from_bits(a.to_bits() & 0x7FF0_0000_0000_0000);
        e2 * self.eps()
    }
}

/// An f64 as the exact rational it is; `None` for NaN and infinities.
pub fn rational(x: f64) -> Option<BigRational> {
    if !x.is_finite() {
        return None;
    }
    if x == 0.0 {
        return Some(BigRational::zero());
    }
    let bits = x.to_bits();
    let sign = if bits >> 63 == 1 { -1 } else { 1 };
    let exp = ((bits >> 52) & 0x7FF) as i64;
    let frac = bits & ((1u64 << 52) - 1);
    let (m, e) = if exp == 0 {
        (frac, -1074)
    } else {
        (frac | (1u64 << 52), exp - 1075)
    };
    let m = BigInt::from(m) * sign;
    Some(scale2(BigRational::from_integer(m), e))
}

/// r · 2^k, exactly.
pub fn scale2(r: BigRational, k: i64) -> BigRational {
    let p = BigInt::one() << k.unsigned_abs();
    if k >= 0 {
        r * BigRational::from_integer(p)
    } else {
        r / BigRational::from_integer(p)
    }
}

/// floor(log2(n/d)) for n, d > 0.
fn floor_log2(n: &BigInt, d: &BigInt) -> i64 {
    let k = n.bits() as i64 - d.bits() as i64;
    let at_least = if k >= 0 {
        *n >= d << (k as u64)
    } else {
        n << ((-k) as u64) >= *d
    };
    if at_least {
        k
    } else {
        k - 1
    }
}

/// The float m · 2^q of the precision p (m < 2^bits after the carry is folded in), or ±∞ past
/// the largest finite number.
fn compose(negative: bool, mut m: u64, mut q: i64, p: Precision) -> f64 {
    let bits = p.bits();
    if m == 1u64 << bits {
        m >>= 1;
        q += 1;
    }
    let magnitude = if m == 0 {
        0.0
    } else if q + bits as i64 - 1 > p.emax() {
        f64::INFINITY
    } else {
        // m · 2^q, exact: m has at most `bits` bits and q is at least emin - (bits - 1), so the
        // value is a float of p (and of f64); two factors keep each power of two in range.
        let half = q / 2;
        (m as f64) * pow2(half) * pow2(q - half)
    };
    let x = p.round(magnitude);
    if negative {
        -x
    } else {
        x
    }
}

/// 2^k as an f64, for -1074 <= k <= 1023 (0 below, ∞ above: not reached by `compose`).
fn pow2(k: i64) -> f64 {
    if k > 1023 {
        f64::INFINITY
    } else if k >= -1022 {
        f64::from_bits(((k + 1023) as u64) << 52)
    } else if k >= -1074 {
        f64::from_bits(1u64 << (k + 1074))
    } else {
        0.0
    }
}

/// m rounded to nearest from m + f, f the fraction given by the comparison of twice the
/// remainder with the divisor (`Less`: f < ½, `Equal`: f = ½, `Greater`: f > ½), ties to even.
fn round_half_even(m: BigInt, half: std::cmp::Ordering) -> BigInt {
    use std::cmp::Ordering::*;
    match half {
        Greater => m + 1,
        Equal if m.is_odd() => m + 1,
        _ => m,
    }
}

/// The exponent q of the unit in the last place for a value whose binary exponent is e.
fn quantum(e: i64, p: Precision) -> i64 {
    e.max(p.emin()) - (p.bits() as i64 - 1)
}

/// r rounded to the nearest float of precision p, ties to even (±∞ past the largest finite
/// number, 0 below half the least subnormal, with r's sign).
pub fn round(r: &BigRational, p: Precision) -> f64 {
    if r.is_zero() {
        return 0.0;
    }
    let negative = r.is_negative();
    let n = r.numer().abs();
    let d = r.denom().clone();
    let e = floor_log2(&n, &d);
    if e > p.emax() + 1 {
        return if negative {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        };
    }
    let q = quantum(e, p);
    // |r| / 2^q = nn / dd.
    let (nn, dd) = if q >= 0 {
        (n, d << (q as u64))
    } else {
        (n << ((-q) as u64), d)
    };
    let (m, rem) = nn.div_rem(&dd);
    let m = round_half_even(m, (rem << 1u32).cmp(&dd));
    compose(negative, small(&m), q, p)
}

/// sqrt(r) rounded to the nearest float of precision p, ties to even, for r ≥ 0 (NaN for r < 0).
pub fn round_sqrt(r: &BigRational, p: Precision) -> f64 {
    if r.is_negative() {
        return f64::NAN;
    }
    if r.is_zero() {
        return 0.0;
    }
    let n = r.numer().clone();
    let d = r.denom().clone();
    // 2^e <= sqrt(r) < 2^(e+1) for e = floor(floor(log2 r) / 2).
    let e = floor_log2(&n, &d).div_euclid(2);
    if e > p.emax() + 1 {
        return f64::INFINITY;
    }
    let q = quantum(e, p);
    // r / 4^q = nn / dd, and m = floor(sqrt(nn/dd)) = isqrt(floor(nn/dd)).
    let (nn, dd) = if q >= 0 {
        (n, d << (2 * q as u64))
    } else {
        (n << (2 * (-q) as u64), d)
    };
    let m = Roots::sqrt(&(&nn / &dd));
    // sqrt(nn/dd) against m + ½: 4 nn against (2m + 1)² dd, exactly.
    let twice = BigInt::from(2) * &m + 1;
    let half = (nn << 2u32).cmp(&(&twice * &twice * &dd));
    let m = round_half_even(m, half);
    compose(false, small(&m), q, p)
}

/// A significand that fits in 64 bits (at most 2^53 by construction).
fn small(m: &BigInt) -> u64 {
    match (m.sign(), m.to_u64()) {
        (Sign::Minus, _) | (_, None) => unreachable!("a rounded significand is below 2^54: {m}"),
        (_, Some(x)) => x,
    }
}

/// Whether `x` (a float of precision p, held in f64) is the correctly rounded value of r: r lies
/// within half an ulp of x, and on a tie x is the one of the two neighbours with an even
/// significand. Tested independently of [`round`]: by the neighbours of x, not by rounding r.
pub fn is_correctly_rounded(x: f64, r: &BigRational, p: Precision) -> bool {
    let Some(xr) = rational(x) else {
        // ±∞ is right where r is at least the largest finite number plus half its ulp.
        let limit = rational(p.max()).unwrap_or_default()
            + rational(p.ulp(p.max())).unwrap_or_default() / BigRational::from_integer(2.into());
        return x.is_infinite() && if x > 0.0 { *r >= limit } else { *r <= -limit };
    };
    let ulp = rational(p.ulp(x)).unwrap_or_default();
    // The gap below a power of two is half the gap above it.
    let below = if x != 0.0 && p.ulp(x) > p.least() && is_power_of_two(x.abs()) {
        ulp.clone() / BigRational::from_integer(2.into())
    } else {
        ulp.clone()
    };
    let two = BigRational::from_integer(2.into());
    let diff = r - &xr;
    let (gap, toward) = if diff.is_negative() == (x >= 0.0) && x != 0.0 {
        (below, -diff.clone())
    } else {
        (ulp, diff.abs())
    };
    let half = gap / two;
    if toward < half {
        true
    } else if toward == half {
        significand_even(x, p)
    } else {
        false
    }
}

fn is_power_of_two(a: f64) -> bool {
    a.to_bits() & ((1u64 << 52) - 1) == 0
}

/// Whether x's significand in precision p is even (0 counts as even).
fn significand_even(x: f64, p: Precision) -> bool {
    match p {
        Precision::F64 => x.to_bits() & 1 == 0,
        Precision::F32 => (x as f32).to_bits() & 1 == 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn rationals_round_as_the_hardware_divides() {
        for (n, d) in [(1, 3), (2, 3), (-7, 10), (1, 1 << 40), (123456789, 1000)] {
            assert_eq!(round(&q(n, d), Precision::F64), n as f64 / d as f64);
            assert_eq!(
                round(&q(n, d), Precision::F32),
                (n as f64 / d as f64) as f32 as f64
            );
        }
    }

    #[test]
    fn ties_go_to_even_and_the_ends_of_the_range_hold() {
        // 1 + 2^-53 is a tie between 1 and 1 + 2^-52: 1 (even).
        let one = BigRational::one();
        let tie = &one + scale2(one.clone(), -53);
        assert_eq!(round(&tie, Precision::F64), 1.0);
        let tie_up = &one + scale2(one.clone(), -53) * BigRational::from_integer(3.into());
        assert_eq!(round(&tie_up, Precision::F64), 1.0 + 2.0 * f64::EPSILON);
        // Half the least subnormal rounds to 0 (even), just above it to the least subnormal.
        let half = scale2(one.clone(), -1075);
        assert_eq!(round(&half, Precision::F64), 0.0);
        let above = &half + scale2(one.clone(), -1200);
        assert_eq!(round(&above, Precision::F64), f64::from_bits(1));
        // The largest f64 plus half its ulp is a tie, rounded to the even: infinity.
        let max = rational(f64::MAX).unwrap() + scale2(one.clone(), 970);
        assert_eq!(round(&max, Precision::F64), f64::INFINITY);
        let below = rational(f64::MAX).unwrap() + scale2(one.clone(), 969);
        assert_eq!(round(&below, Precision::F64), f64::MAX);
        assert_eq!(round(&-max, Precision::F32), f64::NEG_INFINITY);
    }

    #[test]
    fn square_roots_are_correctly_rounded() {
        for x in [2.0f64, 3.0, 0.5, 1e-310, 1e300, 7.0e-45, 1.0 + f64::EPSILON] {
            let r = rational(x).unwrap();
            assert_eq!(round_sqrt(&r, Precision::F64), x.sqrt(), "{x}");
            let x32 = x as f32;
            if x32 > 0.0 && x32.is_finite() {
                let r32 = rational(x32 as f64).unwrap();
                assert_eq!(round_sqrt(&r32, Precision::F32), x32.sqrt() as f64, "{x}");
            }
        }
        assert_eq!(round_sqrt(&q(9, 4), Precision::F64), 1.5);
    }

    #[test]
    fn the_rounding_test_accepts_only_the_nearest() {
        let third = q(1, 3);
        let x = round(&third, Precision::F64);
        assert!(is_correctly_rounded(x, &third, Precision::F64));
        assert!(!is_correctly_rounded(
            x + x * f64::EPSILON,
            &third,
            Precision::F64
        ));
        let one = BigRational::one();
        let tie = &one + scale2(one.clone(), -53);
        assert!(is_correctly_rounded(1.0, &tie, Precision::F64));
        assert!(!is_correctly_rounded(
            1.0 + f64::EPSILON,
            &tie,
            Precision::F64
        ));
        // Just below 1 the spacing is half as wide.
        let below = &one - scale2(one.clone(), -54);
        assert!(!is_correctly_rounded(
            1.0,
            &(&one - scale2(one.clone(), -53)),
            Precision::F64
        ));
        assert!(is_correctly_rounded(1.0, &below, Precision::F64));
    }
}
