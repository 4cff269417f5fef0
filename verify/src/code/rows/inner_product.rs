//! Row 4 of the table, the inner product: dot against its definition.

use crate::code::api::{math, Api, Q};
use crate::code::error_model::{dd, Compared, EPS64};
use crate::code::inputs::general_pair;
use crate::code::runner::{Def, Suite};

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(dot_reference::<A>());
}

/// dot(a, b) = s₀ s₁ + v₀ᵀ v₁ against the sum in double-double, relative to Σ |aᵢ bᵢ|: four
/// products and three sums, in any order, are within γ(4) of it; the reference's rounding to
/// f64 and the difference add ε₆₄.
fn dot_reference<A: Api>() -> Def<(Q, Q)> {
    Def {
        id: "dot_reference",
        accuracy: true,
        row: 4,
        name: "dot",
        claim: "dot(a, b) = s₀ s₁ + v₀ᵀ v₁ (double-double), relative to Σ|aᵢ bᵢ|; tol γ(4) + ε₆₄",
        params: &["a", "b"],
        inputs: general_pair::<A>,
        eval: |&(a, b)| {
            let (ma, mb) = (math::<A>(&a), math::<A>(&b));
            let want = (0..4)
                .fold(dd(0.0), |acc, c| acc.add(dd(ma[c]).mul(dd(mb[c]))))
                .value();
            let scale: f64 = (0..4).map(|c| (ma[c] * mb[c]).abs()).sum();
            let got = A::dot(a, b);
            let d = (got - want).abs();
            let err = if scale > 0.0 { d / scale } else { d };
            let tol = crate::code::error_model::gamma(4.0, A::EPS) + EPS64;
            Some(Compared::new(err, tol, &[got], &[want]))
        },
    }
}
