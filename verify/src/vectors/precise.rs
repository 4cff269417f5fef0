//! The high-precision evaluator of the transcendental references: real numbers held to
//! [`BITS`] bits with astro-float, whose operations (sums, products, quotients, sqrt, sin, cos,
//! atan, exp, ln) each return their exact value rounded to the working precision (astro-float
//! repeats an evaluation at a higher precision until its rounding is certain, Ziv's method, and
//! reduces trigonometric arguments with as many bits of π as the argument needs).
//!
//! Its own error: a reference formula takes at most a few dozen such operations, each within
//! 2^-(BITS-1) relative of its exact result, on arguments where no step cancels catastrophically
//! (the formulas of `functions.rs` are chosen so: limits at 0, no 1 - cos). So a reference value
//! is within about 2^-(BITS-8) relative of the exact one, 2^-(BITS-8-53) of an f64 ulp, and
//! rounding it once ([`Hp::round`], through `exact::round`) gives the correctly rounded value
//! except where the exact value lies that close to a midpoint between two floats.

use astro_float::{BigFloat, Consts, RoundingMode, Sign, WORD_BIT_SIZE};
use num_bigint::BigInt;
use num_rational::BigRational;

use super::exact::{self, Precision};

/// The working precision in bits.
pub const BITS: usize = 384;

const RM: RoundingMode = RoundingMode::ToEven;

/// A real number to [`BITS`] bits (or NaN / ±∞ where a formula meets one).
#[derive(Clone, Debug)]
pub struct Hp(BigFloat);

/// The constants cache astro-float's functions need, created once per generation.
pub struct Ctx {
    cc: Consts,
}

impl Ctx {
    /// A new cache; `None` only where astro-float cannot allocate it.
    pub fn new() -> Option<Ctx> {
        Consts::new().ok().map(|cc| Ctx { cc })
    }

    pub fn pi(&mut self) -> Hp {
        Hp(self.cc.pi(BITS, RM))
    }

    pub fn sin(&mut self, x: &Hp) -> Hp {
        Hp(x.0.sin(trig_bits(x), RM, &mut self.cc)).fit()
    }

    pub fn cos(&mut self, x: &Hp) -> Hp {
        Hp(x.0.cos(trig_bits(x), RM, &mut self.cc)).fit()
    }

    pub fn atan(&mut self, x: &Hp) -> Hp {
        Hp(x.0.atan(BITS, RM, &mut self.cc))
    }

    pub fn exp(&mut self, x: &Hp) -> Hp {
        Hp(x.0.exp(BITS, RM, &mut self.cc))
    }

    pub fn ln(&mut self, x: &Hp) -> Hp {
        Hp(x.0.ln(BITS, RM, &mut self.cc))
    }

    /// x^t = exp(t ln x) for x > 0.
    pub fn powf(&mut self, x: &Hp, t: &Hp) -> Hp {
        let l = self.ln(x);
        self.exp(&t.mul(&l))
    }

    /// atan2(y, x) for y ≥ 0, in [0, π]: atan(y/x) turned into the right half plane; π/2 at
    /// x = 0 (y > 0), 0 at y = x = 0 with x ≥ 0 and π with x < 0, as C's atan2 (+0 for y).
    pub fn atan2(&mut self, y: &Hp, x: &Hp) -> Hp {
        let pi = self.pi();
        if x.is_zero() {
            return if y.is_zero() {
                Hp::zero()
            } else {
                pi.mul(&Hp::from_f64(0.5))
            };
        }
        // |y/x| ≤ 1: atan of the quotient; else π/2 - atan(x/y), which keeps atan's argument
        // at most 1 (no loss either way: a quotient rounds once).
        let base = if y.abs().lt(&x.abs()) {
            self.atan(&y.div(&x.abs()))
        } else {
            pi.mul(&Hp::from_f64(0.5)).sub(&self.atan(&x.abs().div(y)))
        };
        if x.is_negative() {
            pi.sub(&base)
        } else {
            base
        }
    }

    /// sin(x)/x, 1 at x = 0 (the limit; sin of a nonzero x keeps its relative precision, so no
    /// series is needed off 0).
    pub fn sinc(&mut self, x: &Hp) -> Hp {
        if x.is_zero() {
            Hp::from_f64(1.0)
        } else {
            self.sin(x).div(x)
        }
    }
}

/// The precision to evaluate sin or cos of x at: BITS plus the bits of x's integer part, so
/// that the result keeps BITS bits wherever the argument is large (its reduction by 2π is done
/// by astro-float with π to that precision).
fn trig_bits(x: &Hp) -> usize {
    let e = x.0.exponent().unwrap_or(0).max(0) as usize;
    (BITS + e).div_ceil(WORD_BIT_SIZE) * WORD_BIT_SIZE
}

impl Hp {
    /// An f64, exactly.
    pub fn from_f64(x: f64) -> Hp {
        if x != 0.0 && x.abs() < f64::MIN_POSITIVE {
            // astro-float reads an f64 subnormal at twice its value: scale it into the normal
            // range first (exactly) and back by the same power of two (exactly).
            let k = 2f64.powi(64);
            return Hp(BigFloat::from_f64(x * k, BITS).div(&BigFloat::from_f64(k, BITS), BITS, RM));
        }
        Hp(BigFloat::from_f64(x, BITS))
    }

    pub fn zero() -> Hp {
        Hp::from_f64(0.0)
    }

    /// Back to the working precision (after a step taken at a higher one).
    fn fit(mut self) -> Hp {
        let _ = self.0.set_precision(BITS, RM);
        self
    }

    pub fn add(&self, o: &Hp) -> Hp {
        Hp(self.0.add(&o.0, BITS, RM))
    }

    pub fn sub(&self, o: &Hp) -> Hp {
        Hp(self.0.sub(&o.0, BITS, RM))
    }

    pub fn mul(&self, o: &Hp) -> Hp {
        Hp(self.0.mul(&o.0, BITS, RM))
    }

    pub fn div(&self, o: &Hp) -> Hp {
        Hp(self.0.div(&o.0, BITS, RM))
    }

    pub fn neg(&self) -> Hp {
        Hp(self.0.neg())
    }

    pub fn abs(&self) -> Hp {
        Hp(self.0.abs())
    }

    pub fn sqrt(&self) -> Hp {
        Hp(self.0.sqrt(BITS, RM))
    }

    pub fn is_zero(&self) -> bool {
        self.0.is_zero()
    }

    pub fn is_negative(&self) -> bool {
        !self.0.is_zero() && self.0.is_negative()
    }

    pub fn lt(&self, o: &Hp) -> bool {
        matches!(self.0.cmp(&o.0), Some(c) if c < 0)
    }

    /// The value as the exact rational it is; `None` for NaN and ±∞.
    pub fn rational(&self) -> Option<BigRational> {
        if self.0.is_zero() {
            return Some(BigRational::from_integer(0.into()));
        }
        let (words, _, sign, e, _) = self.0.as_raw_parts()?;
        // The significand is the words, least significant first, read as a fraction in [½, 1):
        // value = M · 2^(e - 64 · len).
        let mut m = BigInt::from(0);
        for w in words.iter().rev() {
            m = (m << WORD_BIT_SIZE) + BigInt::from(*w);
        }
        if sign == Sign::Neg {
            m = -m;
        }
        let shift = e as i64 - (WORD_BIT_SIZE * words.len()) as i64;
        Some(exact::scale2(BigRational::from_integer(m), shift))
    }

    /// Rounded once to the nearest float of precision p (NaN for NaN, ±∞ for ±∞).
    pub fn round(&self, p: Precision) -> f64 {
        match self.rational() {
            Some(r) => exact::round(&r, p),
            None if self.0.is_inf_pos() => f64::INFINITY,
            None if self.0.is_inf_neg() => f64::NEG_INFINITY,
            None => f64::NAN,
        }
    }

    /// An f64 approximation (for tolerances and case selection, never for expected values).
    pub fn approx(&self) -> f64 {
        self.round(Precision::F64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_come_back_exactly() {
        for x in [
            1.0,
            -0.75,
            1e-310,
            3.0e300,
            f64::MAX,
            f64::from_bits(1),
            0.1,
        ] {
            assert_eq!(Hp::from_f64(x).round(Precision::F64), x);
        }
        assert_eq!(Hp::from_f64(0.1).round(Precision::F32), 0.1f32 as f64);
    }

    #[test]
    fn functions_agree_with_the_platform_to_an_ulp() {
        let mut c = Ctx::new().expect("constants");
        let x = Hp::from_f64(0.7);
        let near = |a: f64, b: f64| (a - b).abs() <= 2.0 * f64::EPSILON * b.abs().max(1e-300);
        assert!(near(c.sin(&x).approx(), 0.7f64.sin()));
        assert!(near(c.cos(&x).approx(), 0.7f64.cos()));
        assert!(near(c.exp(&x).approx(), 0.7f64.exp()));
        assert!(near(c.ln(&x).approx(), 0.7f64.ln()));
        let y = Hp::from_f64(-0.3);
        assert!(near(c.atan2(&x, &y).approx(), 0.7f64.atan2(-0.3)));
        assert!(near(c.atan2(&y.abs(), &x).approx(), 0.3f64.atan2(0.7)));
        // A large argument: sin(1e22) = -0.8522008497671888 (a classic test value).
        let big = Hp::from_f64(1e22);
        assert_eq!(c.sin(&big).approx(), -0.852_200_849_767_188_8);
        assert_eq!(c.pi().approx(), std::f64::consts::PI);
    }
}
