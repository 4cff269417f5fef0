//! Row 10 of the table, the quaternion derivative: derivative against its definition and its
//! omega matrix.

use crate::code::api::store_exact;
use crate::code::api::{Api, Q, V};
use crate::code::error_model::{dd, gamma, max_abs_diff, norm, Compared, EPS64};
use crate::code::inputs::velocity_inputs;
use crate::code::reference::{col4, col_to_q, hamilton_dd, mat4, math_dd, DD_REFERENCE_ERROR};
use crate::code::runner::{Def, Suite};

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(derivative_reference::<A>());
    s.add(omega_matrix_product::<A>());
}

/// derivative(q, ω) = ½ (0, ω) ⊗ q, the product in double-double ([`hamilton_dd`]).
///
/// Each component of the code is ½ times a sum of three products ω_a q_b with distinct b (the
/// halving exact), within γ(3) of the sum of their magnitudes, which Cauchy-Schwarz bounds by
/// |ω||q|; the error is measured relative to |ω||q|, with [`DD_REFERENCE_ERROR`] for the
/// reference.
fn derivative_reference<A: Api>() -> Def<(Q, V)> {
    Def {
        id: "derivative_reference",
        accuracy: true,
        row: 10,
        name: "derivative",
        claim: "derivative(q, ω) = ½ (0, ω) ⊗ q (double-double), relative to |ω||q|; \
                tol γ(3)/2 + 2ε₆₄",
        params: &["q", "omega"],
        inputs: velocity_inputs::<A>,
        eval: |&(q, omega)| {
            let w = [dd(0.0), dd(omega[0]), dd(omega[1]), dd(omega[2])];
            let p = hamilton_dd(w, math_dd::<A>(&q));
            let want = store_exact::<A>(std::array::from_fn(|c| 0.5 * p[c].value()));
            let got = A::derivative(q, omega);
            let scale = norm(&omega) * norm(&q);
            let d = max_abs_diff(&got, &want);
            let err = if scale > 0.0 { d / scale } else { d };
            let tol = 0.5 * gamma(3.0, A::EPS) + DD_REFERENCE_ERROR;
            Some(Compared::new(err, tol, &got, &want))
        },
    }
}

/// 0.5·omega_matrix(ω)·q (faer, f64) = derivative(q, ω).
///
/// Each component of derivative is ½ times a sum of 3 products ω_a q_b with distinct b, so
/// ≤ ½ γ(3) |ω||q| (Cauchy-Schwarz; the factor ½ is exact); faer's f64 product sums 4 terms
/// (one a zero entry): ≤ ½ γ₆₄(4) |ω||q|. The error is measured relative to |ω||q|.
fn omega_matrix_product<A: Api>() -> Def<(Q, V)> {
    Def {
        id: "omega_matrix_product",
        accuracy: false,
        row: 10,
        name: "omega_matrix",
        claim: "0.5·omega_matrix(ω)·q (faer, f64) = derivative(q, ω), relative to |ω||q|; \
                tol (γ(3) + γ₆₄(4))/2",
        params: &["q", "omega"],
        inputs: velocity_inputs::<A>,
        eval: |&(q, omega)| {
            let lhs = col_to_q(&(mat4(&A::omega_matrix(omega)) * col4(&q))).map(|x| 0.5 * x);
            let rhs = A::derivative(q, omega);
            let scale = norm(&omega) * norm(&q);
            let d = max_abs_diff(&lhs, &rhs);
            let err = if scale > 0.0 { d / scale } else { d };
            let tol = 0.5 * (gamma(3.0, A::EPS) + gamma(4.0, EPS64));
            Some(Compared::new(err, tol, &lhs, &rhs))
        },
    }
}
