//! Row 2 of the table, magnitude: norm, norm_squared, normalize and try_normalize, over the whole
//! range of the scalar type.

use crate::code::api::{t_limits, Api, Q};
use crate::code::error_model::{
    checked_answer, dist, finite, gamma, norm, overflows_within, pow2_scale, sumsq, Compared, EPS64,
};
use crate::code::inputs::{ends_one, extreme_one, nonzero_one};
use crate::code::runner::{Def, Suite};

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(norm_of_q::<A>());
    s.add(norm_squared_of_q::<A>());
    s.add(normalize_direction::<A>());
    s.add(try_normalize_guard::<A>());
}

/// The relative error bound of the generated |q|: sqrt(s² + |v|²) to 3u (γ(4)/2 + u) where
/// |q|² is inside (ε², 1/ε²), and m·sqrt(Σ(qᵢ/m)²) with m = max|qᵢ| to 5u outside (one more
/// rounding for the quotients, one for the product by m).
pub(super) fn norm_error(eps: f64) -> f64 {
    5.0 * eps / 2.0
}

/// norm(q) = |q| for q of every magnitude, the ends of T included (|q| measured of q scaled
/// exactly): 5u relative ([`norm_error`]) plus half T's least subnormal where |q| is one; the
/// reference 2ε₆₄. Undefined where |q| is within that of T's largest number or past it.
fn norm_of_q<A: Api>() -> Def<(Q,)> {
    Def {
        id: "norm_of_q",
        accuracy: true,
        row: 2,
        name: "norm",
        claim: "norm(q) = |q| for q of every magnitude and at the ends of the range; tol 5u",
        params: &["q"],
        inputs: ends_one::<A>,
        eval: |&(q,)| {
            if !(finite(&q) && norm(&q) > 0.0) {
                return None;
            }
            let k = pow2_scale(&q);
            let nw = norm(&q.map(|c| c / k));
            let tol = norm_error(A::EPS) + 2.0 * EPS64;
            if overflows_within::<A>(k * nw, tol) {
                return None;
            }
            let got = A::norm(q);
            // In the scaled units, where nothing rounds (k is a power of two): the reference k |w| is
            // not formed, since for f64 T it would itself round to the subnormal grid.
            let grid = t_limits::<A>().1 / k * 0.5;
            let err = ((got / k - nw).abs() - grid).max(0.0) / nw;
            Some(Compared::new(err, tol, &[got], &[k * nw]))
        },
    }
}

/// norm_squared(q) = s² + |v|², the polynomial as written, where it and every nonzero square
/// are normal numbers of T: four squares and three sums of positive terms, γ(4) relative;
/// the reference is the double-double sum of the squares (f64 holds them for these q).
fn norm_squared_of_q<A: Api>() -> Def<(Q,)> {
    Def {
        id: "norm_squared_of_q",
        accuracy: true,
        row: 2,
        name: "norm_squared",
        claim: "norm_squared(q) = s² + |v|² (double-double), where it and its squares are \
                normal; tol γ(4)",
        params: &["q"],
        inputs: nonzero_one::<A>,
        eval: |&(q,)| {
            let (max, _, min_normal) = t_limits::<A>();
            let want = sumsq(&q).value();
            let squares_normal = q.iter().all(|c| *c == 0.0 || c * c >= min_normal);
            if !(squares_normal && want >= min_normal && want * (1.0 + A::EPS) <= max) {
                return None;
            }
            let got = A::norm_squared(q);
            let err = (got - want).abs() / want;
            Some(Compared::new(
                err,
                gamma(4.0, A::EPS) + EPS64,
                &[got],
                &[want],
            ))
        },
    }
}

/// normalize(q) = q/|q| for q of every magnitude the type holds, subnormal components and
/// |q|² past the largest finite number included (|q| measured exactly, [`norm`]).
///
/// Inside the safe range each component is qᵢ (1/√n2) with n2 = |q|²(1 + θ), |θ| ≤ γ(4) (four
/// squares and three sums of positive terms): √ halves θ and adds u, the reciprocal and the
/// product a u each, so the relative error per component, and of the vector against |q̂| = 1,
/// is ≤ γ(4)/2 + γ(3). Outside it q is first scaled by a power of two k, exactly but for
/// components that fall below the smallest normal number when k < 1, each off by at most
/// 2^-150 (f32) or 2^-1075 (f64) against |k q| ≥ 2^-42 (f32) or 2^-461 (f64), which is below u²;
/// then the same steps. The reference w/|w| with w = q/2^k exact (f64, |w| to 1.5 ε₆₄, the
/// quotient to ε₆₄/2) adds 2 ε₆₄.
fn normalize_direction<A: Api>() -> Def<(Q,)> {
    Def {
        id: "normalize_direction",
        accuracy: true,
        row: 2,
        name: "normalize",
        claim: "normalize(q) = q/|q| for every finite nonzero q, subnormal and overflowing \
                |q|² included; tol γ(4)/2 + γ(3) + u² + 2ε₆₄",
        params: &["q"],
        inputs: extreme_one::<A>,
        eval: |&(q,)| {
            let out = A::normalize(q);
            if !(norm(&q) > 0.0 && finite(&q)) {
                // Zero and non-finite q have no direction (normalize gives NaN there, as documented).
                return None;
            }
            // q scaled exactly by a power of two first: |q| itself may be a subnormal of few bits.
            let k = pow2_scale(&q);
            let w: Q = q.map(|x| x / k);
            let n = norm(&w);
            let want: Q = w.map(|x| x / n);
            let err = dist(&out, &want);
            let u = A::EPS / 2.0;
            let tol = gamma(4.0, A::EPS) / 2.0 + gamma(3.0, A::EPS) + u * u + 2.0 * EPS64;
            Some(Compared::new(err, tol, &out, &want))
        },
    }
}

/// try_normalize(q) is `None` exactly where |q| is 0 or not finite in T (|q| measured exactly
/// and rounded to T), and `Some(normalize(q))` bit for bit elsewhere.
fn try_normalize_guard<A: Api>() -> Def<(Q,)> {
    Def {
        id: "try_normalize_guard",
        accuracy: false,
        row: 2,
        name: "try_normalize",
        claim: "try_normalize(q) is None exactly where |q| is 0 or not finite in T, else \
                Some(normalize(q)) bit for bit",
        params: &["q"],
        inputs: extreme_one::<A>,
        eval: |&(q,)| guarded::<A>(A::try_normalize(q), A::normalize(q), &q),
    }
}

/// A checked function's result against its guard "|q| finite and nonzero" and its unchecked
/// function: error 0 or ∞. Within 3ε of T's largest finite number, where the generated norm
/// may round either way: undefined.
pub(super) fn guarded<A: Api>(got: Option<Q>, unchecked: Q, q: &Q) -> Option<Compared> {
    let n = norm(q);
    let in_t = A::round(n);
    // The generated norm is within 5u = 2.5ε of |q| ([`norm_error`]): within 3ε of T's largest
    // number either side it may round either way.
    let above = !A::round(n * (1.0 + 3.0 * A::EPS)).is_finite();
    let below = !A::round(n * (1.0 - 3.0 * A::EPS)).is_finite();
    if above != below {
        return None;
    }
    let want_some = in_t.is_finite() && n > 0.0;
    Some(checked_answer(
        got,
        &unchecked,
        want_some,
        !want_some,
        &[],
        &[],
    ))
}
