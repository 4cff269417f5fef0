//! Row 5 of the table, the cross product: cross as the table writes it.

use crate::code::api::{Api, Q};
use crate::code::error_model::{dd, dist, exactly, gamma, norm, Compared, Dd};
use crate::code::inputs::general_pair;
use crate::code::reference::{hamilton_dd, math_dd, DD_REFERENCE_ERROR};
use crate::code::runner::{Def, Suite};

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(cross_as_the_table::<A>());
}

/// cross(a, b) = ½(a ⊗ b - b* ⊗ a*), the table's row 5 as written, against the same expression
/// with [`hamilton_dd`]. Each generated product errs per component by ≤ γ(4)|a||b| (as in
/// [`mul_norm`](super::multiplication::mul_norm)), their difference rounds once more (≤ u 2|a||b|), the ½ is exact: per component
/// (γ(4) + u)|a||b|, over 4 components 2(γ(4) + u)|a||b|; the reference adds
/// [`DD_REFERENCE_ERROR`] of |a||b|.
fn cross_as_the_table<A: Api>() -> Def<(Q, Q)> {
    Def {
        id: "cross_as_the_table",
        accuracy: true,
        row: 5,
        name: "cross",
        claim: "cross(a, b) = ½(a ⊗ b - b* ⊗ a*) (double-double), relative to |a||b|; \
                tol 2(γ(4) + u)",
        params: &["a", "b"],
        inputs: general_pair::<A>,
        eval: |&(a, b)| {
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
        },
    }
}
