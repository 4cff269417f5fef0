//! Row 6 of the table, multiplication: the product against its definition, its norm, and its
//! left and right matrices.

use crate::code::api::store_exact;
use crate::code::api::{Api, Q};
use crate::code::error_model::dist;
use crate::code::error_model::{gamma, max_abs_diff, norm, norm_minus, sumsq, Compared, EPS64};
use crate::code::inputs::general_pair;
use crate::code::reference::{col4, col_to_q, hamilton_dd, mat4, math_dd, DD_REFERENCE_ERROR};
use crate::code::runner::{Def, Suite};

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(mul_reference::<A>());
    s.add(mul_norm::<A>());
    s.add(left_matrix_product::<A>());
    s.add(right_matrix_product::<A>());
}

/// mul(a, b) = a ⊗ b against the Hamilton product in double-double ([`hamilton_dd`]), relative
/// to |a||b|: each component within γ(4)|a||b| (as in [`mul_norm`]), so 2γ(4)|a||b| over the
/// four, and [`DD_REFERENCE_ERROR`] for the reference.
fn mul_reference<A: Api>() -> Def<(Q, Q)> {
    Def {
        id: "mul_reference",
        accuracy: true,
        row: 6,
        name: "mul",
        claim: "mul(a, b) = a ⊗ b (Hamilton product written out, double-double), relative to \
                |a||b|; tol 2γ(4) + 2ε₆₄",
        params: &["a", "b"],
        inputs: general_pair::<A>,
        eval: |&(a, b)| {
            let p = hamilton_dd(math_dd::<A>(&a), math_dd::<A>(&b));
            let want = store_exact::<A>(std::array::from_fn(|c| p[c].value()));
            let got = A::mul(a, b);
            let tol = 2.0 * gamma(4.0, A::EPS) + DD_REFERENCE_ERROR;
            Some(Compared::new(
                dist(&got, &want) / (norm(&a) * norm(&b)),
                tol,
                &got,
                &want,
            ))
        },
    }
}

/// |mul(a, b)| = |a| |b|.
///
/// Each output component is a sum of 4 products aᵢ b_π(i) over a permutation π, computed with
/// at most 4 roundings per term, so its error is ≤ γ(4) Σ|aᵢ b_π(i)| ≤ γ(4) |a||b|
/// (Cauchy-Schwarz); the error vector over 4 components is ≤ 2 γ(4) |a||b|, and the norm moves
/// by at most that. |a||b| is measured exactly, so unit inputs rounded to T need no extra term.
pub(in crate::code) fn mul_norm<A: Api>() -> Def<(Q, Q)> {
    Def {
        id: "mul_norm",
        accuracy: false,
        row: 6,
        name: "mul",
        claim: "|mul(a, b)| = |a||b| (unit and non-unit a, b); tol 2γ(4)",
        params: &["a", "b"],
        inputs: general_pair::<A>,
        eval: |&(a, b)| {
            let out = A::mul(a, b);
            let target_sq = sumsq(&a).mul(sumsq(&b));
            let target = target_sq.value().sqrt();
            let err = norm_minus(&out, target_sq).abs() / target;
            let tol = 2.0 * gamma(4.0, A::EPS);
            Some(Compared::new(err, tol, &[norm(&out)], &[target]))
        },
    }
}

/// left_matrix(a)·b = mul(a, b), the product taken by faer in f64 in layout order.
///
/// The matrix entries are copies and negations of a (exact). Each component of either side is a
/// sum of 4 products over a permutation: ≤ γ(4)|a||b| for the generated mul in T and
/// ≤ γ(4)|a||b| in f64 for faer (at most 4 roundings per term, fewer with FMA).
fn left_matrix_product<A: Api>() -> Def<(Q, Q)> {
    Def {
        id: "left_matrix_product",
        accuracy: false,
        row: 6,
        name: "left_matrix",
        claim: "left_matrix(a)·b (faer, f64) = mul(a, b), relative to |a||b|; tol γ(4) + γ₆₄(4)",
        params: &["a", "b"],
        inputs: general_pair::<A>,
        eval: |&(a, b)| {
            let lhs = col_to_q(&(mat4(&A::left_matrix(a)) * col4(&b)));
            let rhs = A::mul(a, b);
            let err = max_abs_diff(&lhs, &rhs) / (norm(&a) * norm(&b));
            let tol = gamma(4.0, A::EPS) + gamma(4.0, EPS64);
            Some(Compared::new(err, tol, &lhs, &rhs))
        },
    }
}

/// right_matrix(b)·a = mul(a, b): the same bound as for left_matrix.
fn right_matrix_product<A: Api>() -> Def<(Q, Q)> {
    Def {
        id: "right_matrix_product",
        accuracy: false,
        row: 6,
        name: "right_matrix",
        claim: "right_matrix(b)·a (faer, f64) = mul(a, b), relative to |a||b|; tol γ(4) + γ₆₄(4)",
        params: &["a", "b"],
        inputs: general_pair::<A>,
        eval: |&(a, b)| {
            let lhs = col_to_q(&(mat4(&A::right_matrix(b)) * col4(&a)));
            let rhs = A::mul(a, b);
            let err = max_abs_diff(&lhs, &rhs) / (norm(&a) * norm(&b));
            let tol = gamma(4.0, A::EPS) + gamma(4.0, EPS64);
            Some(Compared::new(err, tol, &lhs, &rhs))
        },
    }
}
