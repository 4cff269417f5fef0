//! Row 8 of the table, the rotation matrix: it rotates, is orthogonal with determinant 1, and
//! has the quaternion's axis.

use std::f64::consts::PI;

use crate::code::api::{vector_part, Api, Q, V};
use crate::code::error_model::{
    dd, dist, eta, gamma, nmax, nmin, norm, Compared, EPS64, SQRT3, U64,
};
use crate::code::inputs::{rotation_inputs, unit_one};
use crate::code::reference::{mat3, rotation_reference, DD_REFERENCE_ERROR};
use crate::code::runner::{Def, Suite};

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(rotation_matrix_applies_the_rotation::<A>());
    s.add(rotation_matrix_orthogonal::<A>());
    s.add(rotation_matrix_determinant::<A>());
    s.add(rotation_matrix_axis::<A>());
}

/// The entry error of to_rotation_matrix(q) for unit q: a diagonal entry 1 - ((2z)z + (2y)y)
/// has 2 product roundings on terms of total ≤ 2, one for their sum and one for 1 - sum: ≤ 5u;
/// an off-diagonal (2y)x ∓ (2z)s has terms of total ≤ 1 and 3 roundings: ≤ 3u.
fn rotation_matrix_entry_error(eps: f64) -> f64 {
    5.0 * eps / 2.0
}

/// to_rotation_matrix(q)·p (in double-double) = q ⊗ (0, p) ⊗ q* ([`rotation_reference`]):
/// R, not Rᵀ, acting on column vectors.
///
/// For a q that is unit only to rounding the formula is exactly R = (1 + η)R̂ - ηI, so R p is
/// the reference. Each entry errs by ≤ δ = 5u over terms scaled by ≤ 1 + 2|η|
/// ([`rotation_matrix_entry_error`]); a component of R p by ≤ δ Σⱼ|pⱼ| ≤ √3 δ |p|, the vector by
/// ≤ 3δ|p| = 15u(1 + 2|η|)|p|; the reference adds [`DD_REFERENCE_ERROR`].
fn rotation_matrix_applies_the_rotation<A: Api>() -> Def<(Q, V)> {
    Def {
        id: "rotation_matrix_applies_the_rotation",
        accuracy: true,
        row: 8,
        name: "to_rotation_matrix",
        claim: "to_rotation_matrix(q)·p = q ⊗ (0, p) ⊗ q* (double-double), relative to |p|; \
                tol 15u(1 + 2|η|)",
        params: &["q", "p"],
        inputs: rotation_inputs::<A>,
        eval: |&(q, p)| {
            let r = A::to_rotation_matrix(q);
            let rp: V = std::array::from_fn(|i| {
                (0..3)
                    .fold(dd(0.0), |a, j| a.add(dd(r[i][j]).mul(dd(p[j]))))
                    .value()
            });
            let want = rotation_reference::<A>(&q, &p);
            let np = norm(&p);
            let err = if np > 0.0 {
                dist(&rp, &want) / np
            } else {
                norm(&rp)
            };
            let tol = 3.0 * rotation_matrix_entry_error(A::EPS) * (1.0 + 2.0 * eta(&q).abs())
                + DD_REFERENCE_ERROR;
            Some(Compared::new(err, tol, &rp, &want))
        },
    }
}

/// R Rᵀ = I for R = to_rotation_matrix(q), q unit; R Rᵀ computed by faer in f64.
///
/// With entry errors ≤ δ = 5u, an entry Σₖ RᵢₖRⱼₖ moves by ≤ 2δ Σₖ|Rⱼₖ| ≤ 2√3 δ (rows of norm 1);
/// faer's f64 product adds ≤ γ₆₄(3) (Σₖ|RᵢₖRⱼₖ| ≤ 1). For non-unit q the formula gives exactly
/// R = (1 + η) R̂ - η I (R̂ the rotation of q/|q|), so R Rᵀ - I has entries ≤ 4|η|(1 + |η|).
fn rotation_matrix_orthogonal<A: Api>() -> Def<(Q,)> {
    Def {
        id: "rotation_matrix_orthogonal",
        accuracy: false,
        row: 8,
        name: "to_rotation_matrix",
        claim: "R Rᵀ = I for R = to_rotation_matrix(q), unit q (faer, f64), max entry; \
                tol 2√3·5u + γ₆₄(3) + 4|η|",
        params: &["q"],
        inputs: unit_one::<A>,
        eval: |&(q,)| {
            let r = mat3(&A::to_rotation_matrix(q));
            let p = &r * r.transpose();
            let mut err = 0.0f64;
            let mut lhs = Vec::with_capacity(9);
            for i in 0..3 {
                for j in 0..3 {
                    let target = if i == j { 1.0 } else { 0.0 };
                    err = nmax(err, (p[(i, j)] - target).abs());
                    lhs.push(p[(i, j)]);
                }
            }
            let e = eta(&q).abs();
            let tol = 2.0 * SQRT3 * rotation_matrix_entry_error(A::EPS)
                + gamma(3.0, EPS64)
                + 4.0 * e * (1.0 + e);
            let rhs = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
            Some(Compared::new(err, tol, &lhs, &rhs))
        },
    }
}

/// det R = 1 for R = to_rotation_matrix(q), q unit; det by faer (LU with partial pivoting).
///
/// det moves by ≤ Σ|Cᵢⱼ| δ with cofactors C = R for a rotation: ≤ 3√3 δ, δ = 5u. faer's LU is
/// the exact LU of R + E with |E| ≤ γ₆₄(3)|L||U| (Higham Thm 9.3), |L| ≤ 1 and |U| ≤ 4 max|R|
/// (growth ≤ 2ⁿ⁻¹ for n = 3), so |E| ≤ 12 γ₆₄(3) entrywise, moving det by ≤ 3√3·12 γ₆₄(3);
/// the product of the 3 pivots adds γ₆₄(2). For non-unit q, R = (1 + η) R̂ - η I has
/// det = 1 + 2η(1 + η)(1 - cos θ): within 4|η|(1 + |η|) of 1.
fn rotation_matrix_determinant<A: Api>() -> Def<(Q,)> {
    Def {
        id: "rotation_matrix_determinant",
        accuracy: false,
        row: 8,
        name: "to_rotation_matrix",
        claim: "det R = 1 for R = to_rotation_matrix(q), unit q (faer LU, f64); \
                tol 3√3·5u + 36√3 γ₆₄(3) + γ₆₄(2) + 4|η|",
        params: &["q"],
        inputs: unit_one::<A>,
        eval: |&(q,)| {
            let r = mat3(&A::to_rotation_matrix(q));
            let det = r.determinant();
            let e = eta(&q).abs();
            let tol = 3.0 * SQRT3 * rotation_matrix_entry_error(A::EPS)
                + 3.0 * SQRT3 * 12.0 * gamma(3.0, EPS64)
                + gamma(2.0, EPS64)
                + 4.0 * e * (1.0 + e);
            Some(Compared::new((det - 1.0).abs(), tol, &[det], &[1.0]))
        },
    }
}

/// Rotations with |v| below this (angles below 2 asin(10⁻³) ≈ 0.11°) are not checked for
/// their axis: there the eigenvalue 1 is within 2·10⁻³ of the other two.
const AXIS_MIN_V: f64 = 1e-3;

/// The eigenvector of R = to_rotation_matrix(q) for the eigenvalue 1 is ±v/|v|, by faer's
/// eigendecomposition in f64.
///
/// R v = v holds exactly for the formula, unit q or not, and R = (1 + η) R̂ - η I has the
/// eigenvectors of R̂. The computed eigenvector is that of R + E with ‖E‖₂ ≤ ‖E‖_F ≤ 3δ = 15u
/// from the rounding of R's entries, plus faer's backward error, taken as 10 n² u₆₄ = 90 u₆₄
/// (Francis QR and the triangular eigenvector solve are backward stable with a small multiple
/// of n² u). R is normal with eigenvalues 1, e^(±iθ), so the eigenvalue 1 is separated by
/// gap = |1 - e^(iθ)| = 2|v|/|q|, and the eigenvector turns by at most
/// sin α ≤ ‖E‖/(gap - 2‖E‖); the chord between unit vectors is ≤ α ≤ (π/2) sin α. The
/// reference axis v/|v| and the normalization of the eigenvector add ≤ 3 ε₆₄.
fn rotation_matrix_axis<A: Api>() -> Def<(Q,)> {
    Def {
        id: "rotation_matrix_axis",
        accuracy: false,
        row: 8,
        name: "to_rotation_matrix",
        claim: "the eigenvector of R = to_rotation_matrix(q) for eigenvalue 1 (faer eigen, \
                f64) is ±v/|v|, unit q with |v| >= 1e-3 (smaller: undefined); \
                tol (π/2)‖E‖/(2|v| - 2‖E‖) + 3ε₆₄, ‖E‖ = 15u + 90u₆₄",
        params: &["q"],
        inputs: unit_one::<A>,
        eval: |&(q,)| {
            let v = vector_part::<A>(&q);
            let (nv, nq) = (norm(&v), norm(&q));
            if nv < AXIS_MIN_V * nq {
                return None;
            }
            let axis = v.map(|x| x / nv);
            let r = mat3(&A::to_rotation_matrix(q));
            let evd = match r.eigen() {
                Ok(evd) => evd,
                Err(_) => return Some(Compared::new(f64::INFINITY, 0.0, &[], &axis)),
            };
            let s = evd.S().column_vector();
            let u = evd.U();
            let dist_to_one = |j: usize| (s[j].re - 1.0).hypot(s[j].im);
            let j = (0..3)
                .min_by(|&a, &b| dist_to_one(a).total_cmp(&dist_to_one(b)))
                .unwrap_or(0);
            // The eigenvector up to a complex factor: turn its largest entry real and positive.
            let k = (0..3)
                .max_by(|&a, &b| {
                    u[(a, j)]
                        .re
                        .hypot(u[(a, j)].im)
                        .total_cmp(&u[(b, j)].re.hypot(u[(b, j)].im))
                })
                .unwrap_or(0);
            let (pr, pi) = (u[(k, j)].re, u[(k, j)].im);
            let pn = pr.hypot(pi);
            let w: V = std::array::from_fn(|i| (u[(i, j)].re * pr + u[(i, j)].im * pi) / pn);
            let nw = norm(&w);
            let w = w.map(|x| x / nw);
            let err = nmin(dist(&w, &axis), dist(&w, &axis.map(|x| -x)));
            let e_norm = 3.0 * rotation_matrix_entry_error(A::EPS) + 90.0 * U64;
            let gap = 2.0 * nv / nq;
            let tol = PI / 2.0 * e_norm / (gap - 2.0 * e_norm) + 3.0 * EPS64;
            Some(Compared::new(err, tol, &w, &axis))
        },
    }
}
