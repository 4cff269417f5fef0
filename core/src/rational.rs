//! Exact rational constants of the spec (literals and folded constants).

use std::fmt;

/// A reduced fraction `num / den` with `den > 0`. Ordered by value (as the spec's comparisons
/// of constants are folded).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rational {
    num: i128,
    den: i128,
}

impl Ord for Rational {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        cmp_fractions(self.num, self.den, other.num, other.den)
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

/// a/b against c/d for b, d > 0, without products that could overflow: the integer parts
/// first, then the fractional parts through their reciprocals (Euclid's algorithm, so that
/// the numbers only shrink).
fn cmp_fractions(a: i128, b: i128, c: i128, d: i128) -> std::cmp::Ordering {
    use std::cmp::Ordering;
    let (p, q) = (a.div_euclid(b), c.div_euclid(d));
    if p != q {
        return p.cmp(&q);
    }
    let (r, s) = (a.rem_euclid(b), c.rem_euclid(d));
    match (r == 0, s == 0) {
        (true, true) => Ordering::Equal,
        (true, false) => Ordering::Less,
        (false, true) => Ordering::Greater,
        // r/b < s/d exactly where b/r > d/s.
        (false, false) => cmp_fractions(d, s, b, r),
    }
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Rational {
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    pub const ONE: Rational = Rational { num: 1, den: 1 };

    /// `num / den`, reduced; `None` when `den` is zero or the value does not fit.
    pub fn new(num: i128, den: i128) -> Option<Rational> {
        if den == 0 {
            return None;
        }
        let g = gcd(num, den);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = n.checked_neg()?;
            d = d.checked_neg()?;
        }
        Some(Rational { num: n, den: d })
    }

    pub fn int(n: i128) -> Rational {
        Rational { num: n, den: 1 }
    }

    pub fn num(self) -> i128 {
        self.num
    }

    pub fn den(self) -> i128 {
        self.den
    }

    pub fn is_zero(self) -> bool {
        self.num == 0
    }

    pub fn is_one(self) -> bool {
        self.num == 1 && self.den == 1
    }

    pub fn is_minus_one(self) -> bool {
        self.num == -1 && self.den == 1
    }

    pub fn checked_add(self, o: Rational) -> Option<Rational> {
        let n = self
            .num
            .checked_mul(o.den)?
            .checked_add(o.num.checked_mul(self.den)?)?;
        Rational::new(n, self.den.checked_mul(o.den)?)
    }

    pub fn checked_sub(self, o: Rational) -> Option<Rational> {
        self.checked_add(o.checked_neg()?)
    }

    pub fn checked_mul(self, o: Rational) -> Option<Rational> {
        Rational::new(self.num.checked_mul(o.num)?, self.den.checked_mul(o.den)?)
    }

    pub fn checked_div(self, o: Rational) -> Option<Rational> {
        Rational::new(self.num.checked_mul(o.den)?, self.den.checked_mul(o.num)?)
    }

    pub fn checked_neg(self) -> Option<Rational> {
        Some(Rational {
            num: self.num.checked_neg()?,
            den: self.den,
        })
    }

    /// The nearest `f64` (exact for the small constants a spec holds).
    pub fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }

    /// Whether the denominator is a power of two, so the value has an exact finite decimal form.
    pub fn is_dyadic(self) -> bool {
        self.den & (self.den - 1) == 0
    }

    /// Parses a Rust integer or float literal's digits (`12`, `0.5`, `1e-3`, `2.5E2`) exactly.
    pub fn parse_decimal(text: &str) -> Option<Rational> {
        let text: String = text.chars().filter(|c| *c != '_').collect();
        let (mantissa, exp) = match text.find(['e', 'E']) {
            Some(i) => (&text[..i], text[i + 1..].parse::<i32>().ok()?),
            None => (&text[..], 0),
        };
        let (int_part, frac_part) = match mantissa.find('.') {
            Some(i) => (&mantissa[..i], &mantissa[i + 1..]),
            None => (mantissa, ""),
        };
        if int_part.is_empty() && frac_part.is_empty() {
            return None;
        }
        if !int_part
            .chars()
            .chain(frac_part.chars())
            .all(|c| c.is_ascii_digit())
        {
            return None;
        }
        let digits = format!("{int_part}{frac_part}");
        let mut num: i128 = 0;
        for c in digits.chars() {
            num = num
                .checked_mul(10)?
                .checked_add(i128::from(c as u8 - b'0'))?;
        }
        let scale = exp.checked_sub(i32::try_from(frac_part.len()).ok()?)?;
        let ten = Rational::int(10);
        let mut r = Rational::int(num);
        for _ in 0..scale.unsigned_abs() {
            r = if scale > 0 {
                r.checked_mul(ten)?
            } else {
                r.checked_div(ten)?
            };
        }
        Some(r)
    }

    /// An exact decimal rendering, for dyadic values (`0.5`, `-0.125`, `2.0`).
    pub fn exact_decimal(self) -> Option<String> {
        if !self.is_dyadic() {
            return None;
        }
        let neg = self.num < 0;
        let mut n = self.num.unsigned_abs();
        let d = self.den.unsigned_abs();
        let int = n / d;
        n %= d;
        let mut frac = String::new();
        while n != 0 {
            n = n.checked_mul(10)?;
            frac.push(char::from(b'0' + (n / d) as u8));
            n %= d;
            if frac.len() > 60 {
                return None;
            }
        }
        if frac.is_empty() {
            frac.push('0');
        }
        Some(format!("{}{}.{}", if neg { "-" } else { "" }, int, frac))
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_decimals_exactly() {
        assert_eq!(Rational::parse_decimal("0.5"), Rational::new(1, 2));
        assert_eq!(Rational::parse_decimal("1e-3"), Rational::new(1, 1000));
        assert_eq!(Rational::parse_decimal("2.5E2"), Rational::new(250, 1));
        assert_eq!(Rational::parse_decimal("12"), Rational::new(12, 1));
        assert_eq!(Rational::parse_decimal("1_000"), Rational::new(1000, 1));
        assert_eq!(Rational::parse_decimal("x"), None);
    }

    #[test]
    fn orders_by_value() {
        let r = |n, d| Rational::new(n, d).unwrap();
        // Lexicographic order of (num, den) would put 1 below 1/2 and 1/3 below 1/2.
        assert!(r(1, 1) > r(1, 2));
        assert!(r(1, 3) < r(1, 2));
        assert!(r(-1, 2) < r(1, 3));
        assert!(r(-1, 2) < r(-1, 3));
        assert!(r(-7, 3) < r(-2, 1));
        assert_eq!(r(6, 4).cmp(&r(3, 2)), std::cmp::Ordering::Equal);
        // Where the cross products overflow i128.
        let big = i128::MAX / 3;
        // 1 + 1/(big - 1) against 1 + 1/(big - 2).
        assert!(r(big, big - 1) < r(big - 1, big - 2));
        assert!(r(i128::MAX, 2) > r(i128::MAX - 2, 2));
        assert!(r(1, i128::MAX) < r(1, i128::MAX - 1));
        assert!(r(-1, i128::MAX) > r(-1, i128::MAX - 1));
    }

    #[test]
    fn renders_dyadic_decimals() {
        assert_eq!(
            Rational::new(-1, 8).unwrap().exact_decimal().unwrap(),
            "-0.125"
        );
        assert_eq!(Rational::int(2).exact_decimal().unwrap(), "2.0");
        assert_eq!(Rational::new(1, 6).unwrap().exact_decimal(), None);
    }
}
