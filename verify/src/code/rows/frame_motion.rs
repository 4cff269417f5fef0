//! Row 11 of the table, frame motion: angular_velocity inverts derivative.

use crate::code::api::{math, Api, Q, V};
use crate::code::error_model::{dist, gamma, norm, Compared, SQRT3};
use crate::code::inputs::velocity_inputs;
use crate::code::runner::{Def, Suite};

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(angular_velocity_round_trip::<A>());
    s.add(angular_velocity_scalar_zero::<A>());
}

/// angular_velocity(q, derivative(q, ω)) = ω for any nonzero q.
///
/// derivative: each component ≤ ½ γ(3)|ω||q|, so |Δq̇| ≤ γ(3)|ω||q|, which the map
/// q̇ ↦ vec(2 q̇ q⁻¹) turns into ≤ 2γ(3)|ω|. angular_velocity divides by |q|² (γ(4) for the
/// sum, one more rounding for the quotient: q⁻¹ to γ(5)) and sums 4 products over a
/// permutation (γ(3) per term), times 2 (exact): per component ≤ 2γ(8)|q̇||q⁻¹| = γ(8)|ω|,
/// over 3 components √3 γ(8)|ω|. Measured relative to |ω|.
pub(in crate::code) fn angular_velocity_round_trip<A: Api>() -> Def<(Q, V)> {
    Def {
        id: "angular_velocity_round_trip",
        accuracy: true,
        row: 11,
        name: "angular_velocity",
        claim: "angular_velocity(q, derivative(q, ω)) = ω for nonzero q, relative to |ω|; \
                tol √3γ(8) + 2γ(3)",
        params: &["q", "omega"],
        inputs: velocity_inputs::<A>,
        eval: |&(q, omega)| {
            let out = A::angular_velocity(q, A::derivative(q, omega));
            let nw = norm(&omega);
            let d = dist(&out, &omega);
            let err = if nw > 0.0 { d / nw } else { d };
            let tol = SQRT3 * gamma(8.0, A::EPS) + 2.0 * gamma(3.0, A::EPS);
            Some(Compared::new(err, tol, &out, &omega))
        },
    }
}

/// The scalar part of 2 q̇ q⁻¹ is 0, with q̇ = derivative(q, ω) and the generated mul and
/// inverse.
///
/// Exactly it is 2(ṡ s + v̇·v)/|q|² = 0. Computed: mul's scalar part is a sum of 4 products
/// (γ(4)|q̇||q⁻¹| = ½γ(4)|ω|, times 2); q̇'s error |Δq̇| ≤ γ(3)|ω||q| enters as 2|Δq̇|/|q|;
/// inverse's components q/|q|² carry γ(5), entering as 2|q̇|γ(5)/|q| = γ(5)|ω|.
/// Total ≤ (γ(4) + 2γ(3) + γ(5)) |ω|, measured relative to |ω|.
fn angular_velocity_scalar_zero<A: Api>() -> Def<(Q, V)> {
    Def {
        id: "angular_velocity_scalar_zero",
        accuracy: false,
        row: 11,
        name: "angular_velocity",
        claim: "scalar part of 2·mul(derivative(q, ω), inverse(q)) = 0, relative to |ω|; \
                tol γ(4) + 2γ(3) + γ(5)",
        params: &["q", "omega"],
        inputs: velocity_inputs::<A>,
        eval: |&(q, omega)| {
            let p = A::mul(A::derivative(q, omega), A::inverse(q)).map(|x| 2.0 * x);
            let s = math::<A>(&p)[0];
            let nw = norm(&omega);
            let err = if nw > 0.0 { s.abs() / nw } else { s.abs() };
            let tol = gamma(4.0, A::EPS) + 2.0 * gamma(3.0, A::EPS) + gamma(5.0, A::EPS);
            Some(Compared::new(err, tol, &[s], &[0.0]))
        },
    }
}
