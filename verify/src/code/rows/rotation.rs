//! Row 7 of the table, rotation by a unit quaternion: rotate and rotate_inverse against the
//! sandwich product.

use crate::code::api::{conjugate_stored, Api, Q, V};
use crate::code::error_model::{dist, eta, gamma, norm, norm_minus, sumsq, Compared, SQRT3};
use crate::code::inputs::rotation_inputs;
use crate::code::reference::{rotation_reference, DD_REFERENCE_ERROR};
use crate::code::runner::{Def, Suite};

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(rotate_norm::<A>());
    s.add(rotate_sandwich::<A>());
    s.add(rotate_inverse_sandwich::<A>());
}

/// |rotate(q, p)| = |p| for unit q.
///
/// The code computes t = 2(v × p) as (v + v) × p (each component 2 products of a doubled
/// component and a subtraction: error ≤ γ(2)·2|v||p|) and p + s t + v × t: per component 4
/// terms of total size ≤ |p| + 2|s||v||p| + 2|v|²|p| ≤ 4|p|, each with ≤ 3 roundings
/// (≤ 4γ(3)|p|), plus t's error carried by |s| + 2|v| (≤ 5γ(2)|p|). Over 3 components:
/// √3 (4γ(3) + 5γ(2)) |p|.
/// For a non-unit q the formula is q p q* + (1 - |q|²) p, whose norm is within 2|η||p| of |p|.
fn rotate_norm<A: Api>() -> Def<(Q, V)> {
    Def {
        id: "rotate_norm",
        accuracy: false,
        row: 7,
        name: "rotate",
        claim: "|rotate(q, p)| = |p| for unit q, relative to |p|; tol √3(4γ(3) + 5γ(2)) + 2|η|",
        params: &["q", "p"],
        inputs: rotation_inputs::<A>,
        eval: |&(q, p)| {
            let out = A::rotate(q, p);
            let np = norm(&p);
            let err = if np > 0.0 {
                norm_minus(&out, sumsq(&p)).abs() / np
            } else {
                norm(&out)
            };
            let tol =
                SQRT3 * (4.0 * gamma(3.0, A::EPS) + 5.0 * gamma(2.0, A::EPS)) + 2.0 * eta(&q).abs();
            Some(Compared::new(err, tol, &[norm(&out)], &[np]))
        },
    }
}

/// rotate(q, p) = q ⊗ (0, p) ⊗ q*, the sandwich taken with the Hamilton product written out
/// in double-double ([`rotation_reference`]): the rotation's direction, not only its norm.
///
/// The generated error is that of [`rotate_norm`]'s derivation, per component 4γ(3) + 5γ(2)
/// relative to |p| over terms of total size ≤ |p|(1 + 3|q|²) ≤ 4|p|(1 + |η|): over 3
/// components √3(4γ(3) + 5γ(2))(1 + |η|)|p|; the reference adds [`DD_REFERENCE_ERROR`].
fn rotate_sandwich<A: Api>() -> Def<(Q, V)> {
    Def {
        id: "rotate_sandwich",
        accuracy: true,
        row: 7,
        name: "rotate",
        claim: "rotate(q, p) = q ⊗ (0, p) ⊗ q* (Hamilton product written out, double-double), \
                relative to |p|; tol √3(4γ(3) + 5γ(2))(1 + |η|)",
        params: &["q", "p"],
        inputs: rotation_inputs::<A>,
        eval: |&(q, p)| sandwich::<A>(A::rotate(q, p), rotation_reference::<A>(&q, &p), &q, &p),
    }
}

/// A rotated vector against its reference, relative to |p|, with rotate's bound.
fn sandwich<A: Api>(out: V, want: V, q: &Q, p: &V) -> Option<Compared> {
    let np = norm(p);
    let err = if np > 0.0 {
        dist(&out, &want) / np
    } else {
        norm(&out)
    };
    let tol = SQRT3 * (4.0 * gamma(3.0, A::EPS) + 5.0 * gamma(2.0, A::EPS)) * (1.0 + eta(q).abs())
        + DD_REFERENCE_ERROR;
    Some(Compared::new(err, tol, &out, &want))
}

/// rotate_inverse(q, p) = q* ⊗ (0, p) ⊗ q ([`rotation_reference`] of the conjugate). The code is
/// p - s t + v × t with t = 2(v × p): rotate's steps with s, v of q* (negations are exact), so
/// the bound of [`rotate_sandwich`].
fn rotate_inverse_sandwich<A: Api>() -> Def<(Q, V)> {
    Def {
        id: "rotate_inverse_sandwich",
        accuracy: true,
        row: 7,
        name: "rotate_inverse",
        claim: "rotate_inverse(q, p) = q* ⊗ (0, p) ⊗ q (double-double), relative to |p|; \
                tol √3(4γ(3) + 5γ(2))(1 + |η|)",
        params: &["q", "p"],
        inputs: rotation_inputs::<A>,
        eval: |&(q, p)| {
            let want = rotation_reference::<A>(&conjugate_stored::<A>(&q), &p);
            sandwich::<A>(A::rotate_inverse(q, p), want, &q, &p)
        },
    }
}
