//! Row 3 of the table, transformations: conjugate, unit_inverse, inverse and try_inverse.

use crate::code::api::{conjugate_stored, t_limits, Api, Q};
use crate::code::error_model::{gamma, norm, pow2_scale, Compared};
use crate::code::inputs::{ends_one, extreme_one};
use crate::code::reference::{against_one, hamilton_dd, math_dd, DD_REFERENCE_ERROR};
use crate::code::runner::{Def, Suite};

use super::magnitude::guarded;

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(conjugate_exactly::<A>());
    s.add(unit_inverse_exactly::<A>());
    s.add(inverse_times_q::<A>());
    s.add(try_inverse_guard::<A>());
}

/// conjugate(q) negates the vector part and keeps s, bit for bit: negation is exact.
fn conjugate_exactly<A: Api>() -> Def<(Q,)> {
    Def {
        id: "conjugate_exactly",
        accuracy: true,
        row: 3,
        name: "conjugate",
        claim: "conjugate(q) is (s, -v) bit for bit, NaN and infinite components included",
        params: &["q"],
        inputs: extreme_one::<A>,
        eval: |&(q,)| Some(negates_the_vector_part::<A>(A::conjugate(q), &q)),
    }
}

/// unit_inverse(q) is q*, bit for bit, whatever q's norm (its `#[unit]` is what makes it q⁻¹).
fn unit_inverse_exactly<A: Api>() -> Def<(Q,)> {
    Def {
        id: "unit_inverse_exactly",
        accuracy: true,
        row: 3,
        name: "unit_inverse",
        claim: "unit_inverse(q) is (s, -v) bit for bit, NaN and infinite components included",
        params: &["q"],
        inputs: extreme_one::<A>,
        eval: |&(q,)| Some(negates_the_vector_part::<A>(A::unit_inverse(q), &q)),
    }
}

/// `got` is q with its vector part negated, bit for bit: error 0, else infinite.
fn negates_the_vector_part<A: Api>(got: Q, q: &Q) -> Compared {
    let want = conjugate_stored::<A>(q);
    let same = got
        .iter()
        .zip(&want)
        .all(|(a, b)| a.to_bits() == b.to_bits());
    Compared::new(if same { 0.0 } else { f64::INFINITY }, 0.0, &got, &want)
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
fn inverse_times_q<A: Api>() -> Def<(Q,)> {
    Def {
        id: "inverse_times_q",
        accuracy: true,
        row: 3,
        name: "inverse",
        claim: "inverse(q) ⊗ q = 1 (double-double product), q of every magnitude and at the \
                ends of the range; tol γ(7) + (least subnormal)|q|",
        params: &["q"],
        inputs: ends_one::<A>,
        eval: |&(q,)| {
            let inv = A::inverse(q);
            if A::round(1.0 / norm(&q)).is_infinite() {
                return None;
            }
            let prod = hamilton_dd(math_dd::<A>(&inv), math_dd::<A>(&q));
            let tol = gamma(7.0, A::EPS) + subnormal_floor::<A>(&q) + DD_REFERENCE_ERROR;
            Some(against_one(prod, tol))
        },
    }
}

/// T's least subnormal times |q|, |q| taken of q scaled by a power of two (it may overflow).
fn subnormal_floor<A: Api>(q: &Q) -> f64 {
    let k = pow2_scale(q);
    t_limits::<A>().1 * k * norm(&q.map(|c| c / k))
}

/// try_inverse(q): `None` exactly where |q| is 0 or not finite in T, else `Some(inverse(q))` bit
/// for bit.
fn try_inverse_guard<A: Api>() -> Def<(Q,)> {
    Def {
        id: "try_inverse_guard",
        accuracy: false,
        row: 3,
        name: "try_inverse",
        claim: "try_inverse(q) is None exactly where |q| is 0 or not finite in T, else \
                Some(inverse(q)) bit for bit",
        params: &["q"],
        inputs: extreme_one::<A>,
        eval: |&(q,)| guarded::<A>(A::try_inverse(q), A::inverse(q), &q),
    }
}
