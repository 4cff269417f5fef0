//! Row 13 of the table, powers: pow, exp, log and the rotation vector, over the whole range of
//! the scalar type.

use proptest::prelude::*;
use std::f64::consts::PI;

use crate::code::api::{math, store, store_exact, t_limits, Api, Q};
use crate::code::error_model::{
    dist, eta, exactly, finite, gamma, neg, nmax, nmin, norm, norm_minus, overflows_within,
    pow2_scale, relative_dist, Compared, Dd, EPS64,
};
use crate::code::inputs::{
    ends_one, nonzero_one, nonzero_s, pairs, scalars_s, square_range_one, triples, unit_one, unit_s,
};
use crate::code::reference::{against_one, hamilton_dd, math_dd, DD_REFERENCE_ERROR};
use crate::code::runner::{Def, Suite};
use crate::code::strategies::{nonzero_quat, scalar, unit_quat};

use super::magnitude::norm_error;

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(pow_minus_two::<A>());
    s.add(rotation_vector_of_minus_q::<A>());
    s.add(rotation_vector_round_trip::<A>());
    s.add(pow_zero::<A>());
    s.add(pow_one::<A>());
    s.add(exp_of_log::<A>());
    s.add(pow_zero_whole_range::<A>());
    s.add(pow_one_whole_range::<A>());
    s.add(exp_of_log_whole_range::<A>());
    s.add(log_reference::<A>());
    s.add(pow_norm::<A>());
    s.add(pow_add::<A>());
}

/// pow(q, -2) ⊗ q ⊗ q = 1, the products taken with [`hamilton_dd`] of pow(q, -2) k² and q/k
/// twice (k a power of two near |q|: exact, and no square of |q| overflows f64), for q of
/// every magnitude whose |q|⁻² is a normal number of T: outside the safe range the negative
/// power's magnitude is k' (k' (|q/m|^-2 unit)) with k' = m⁻¹, which stays finite where m⁻²
/// alone overflows. pow(q, -2) is q⁻² to P(2) relative ([`pow_error`]), so the product is 1 to
/// P(2); the reference adds [`DD_REFERENCE_ERROR`].
fn pow_minus_two<A: Api>() -> Def<(Q,)> {
    Def {
        id: "pow_minus_two",
        accuracy: true,
        row: 13,
        name: "pow",
        claim: "pow(q, -2) ⊗ q ⊗ q = 1 (double-double products), q of every magnitude whose \
                |q|⁻² T holds, |q|² at the least normal number included; tol P(2)",
        params: &["q"],
        inputs: square_range_one::<A>,
        eval: |&(q,)| {
            let k = pow2_scale(&q);
            let w = q.map(|c| c / k);
            let n = norm(&w);
            // |q|⁻² = (k n)⁻², a normal number of T or not.
            let inv2 = 1.0 / (k * n) / (k * n);
            if !(inv2 >= t_limits::<A>().2 && A::round(inv2).is_finite()) {
                return None;
            }
            let p = A::pow(q, -2.0).map(|c| c * k * k);
            let ww = hamilton_dd(math_dd::<A>(&w), math_dd::<A>(&w));
            let prod = hamilton_dd(math_dd::<A>(&p), ww);
            Some(against_one(
                prod,
                pow_error(2.0, A::EPS) + DD_REFERENCE_ERROR,
            ))
        },
    }
}

/// to_rotation_vector(q) = to_rotation_vector(-q), bit for bit up to the sign of zero: the
/// code's sign and direction both flip with q.
fn rotation_vector_of_minus_q<A: Api>() -> Def<(Q,)> {
    Def {
        id: "rotation_vector_of_minus_q",
        accuracy: false,
        row: 13,
        name: "to_rotation_vector",
        claim: "to_rotation_vector(q) = to_rotation_vector(-q) bit for bit",
        params: &["q"],
        inputs: unit_one::<A>,
        eval: |&(q,)| {
            let a = A::to_rotation_vector(q);
            let b = A::to_rotation_vector(neg(q));
            Some(exactly(&a, &b))
        },
    }
}

/// |to_rotation_vector(q)| ≤ π, and from_rotation_vector(to_rotation_vector(q)) = ±q, for unit q.
///
/// Write q = ±(cos α, sin α û), α = atan2(|v|, |s|) in [0, π/2]. |v| comes with relative
/// error ≤ 2.5u (√ of a sum of three squares), which moves α by ≤ |s||v| 2.5u ≤ 1.25u; the angle
/// adds ≤ 2.4 ulp ≤ 4.8u α (`atan2_upper`, the polynomial of the common arm; the out-of-line
/// arm's atan2, 1 ulp); the direction, (1/|v|) v, ≤ 3.5u for the reciprocal of |v| and a u for
/// each of the two products (the other arm's v/|v| 3.5u and θ û one u more). So |φ| ≤
/// 2α̂(1 + 5.5u) ≤ π + 2(1.25u + 2.4πu) + 5.5πu = π + (2.5 + 10.3π)u < π + 35u, the first claim's
/// tolerance. Back, |φ| gains 2.5u relative (≤ 2.5πu/2 in the half angle), cos ≤ 1 ulp (2u) and
/// sin ≤ 1.6 ulp (3.2u, the series arm's sinc times φ), the quotient and the product 2u: the half
/// angle is off by ≤ e = 1.25u + 2.4πu + 5.5πu/2 + 2.5πu/2 = (1.25 + 6.4π)u < 21.4u, the scalar
/// part by ≤ e + 2u, the vector part by ≤ e + 3.2u + 3.5u + 2u, in all ≤ √(23.4² + 30.1²) u <
/// 39u; a q that is unit only to rounding adds |η|/2, and the result's distance to q is measured
/// exactly up to ε₆₄.
fn rotation_vector_round_trip<A: Api>() -> Def<(Q,)> {
    Def {
        id: "rotation_vector_round_trip",
        accuracy: true,
        row: 13,
        name: "to_rotation_vector",
        claim: "|to_rotation_vector(q)| ≤ π + 35u and from_rotation_vector(to_rotation_vector(q)) \
                = ±q, unit q; tol 39u + |η|/2",
        params: &["q"],
        inputs: unit_one::<A>,
        eval: |&(q,)| {
            let phi = A::to_rotation_vector(q);
            let back = A::from_rotation_vector(phi);
            let u = A::EPS / 2.0;
            let over = norm(&phi) - std::f64::consts::PI;
            let err = nmin(dist(&back, &q), dist(&back, &neg(q)));
            let tol = 39.0 * u + eta(&q).abs() / 2.0 + 2.0 * EPS64;
            // Both claims in one error: the round trip's distance, and any excess of |φ| over π + 35u
            // (which would make the error infinite).
            let err = if over > 35.0 * u { f64::INFINITY } else { err };
            Some(Compared::new(err, tol, &back, &q))
        },
    }
}

/// The relative error bound P(t) of pow(q, t), relative to |q|^t.
///
/// |q| is computed to 5u ([`norm_error`]), so powf(|q|, t) is off by 5u|t| + 2u (powf's
/// ulp). The half angle A = atan2(n̂, s) with n̂ = |v| to 2.5u: the perturbation of n̂ turns the
/// angle by ≤ 1.25u, atan2 errs by ≤ 2u·A ≤ 2πu, and t·Â rounds by ≤ u|t|A ≤ π u|t|: the
/// angle tA is off by ≤ |t|(1.25 + 3π)u. cos to 2u; the vector part sin(tÂ)/n̂ · v to
/// 2u + 3.5u + 2u = 7.5u. Total |t|(6.25 + 3π)u + 9.5u.
///
/// Outside the safe range of |q|², q is scaled by its largest component m (one rounding per
/// component): the angle is that of (s/m, |v/m|), perturbed by ≤ ½(u + 3.5u) = 2.25u instead
/// of 1.25u, and the magnitude is k (k (|q/m|^t (unit part))) with k = m^(t/2): powf(m, t/2)
/// to 2u, applied twice, |q/m| to 4u so its power to 4u|t| + 2u, and the three products u
/// each, 4u|t| + 9u instead of 5u|t| + 2u. Over both paths P(t) = |t|(6.25 + 3π)u + 16.5u.
///
/// The fast path (|v|² and |q|² inside the safe range) stays inside P(t) term by term: the
/// magnitude powf(fl(s² + |v|²), t/2), t/2 exact, the sum of four squares to γ(4) ≈ 4u, so
/// 2u|t| + 2u; the half angle from `atan2_upper` (`slerp_angle_error` of row 14, (1.25 + π)u
/// absolute) plus n̂'s 1.25u, and t·Â's rounding πu|t|: |t|(2.5 + 2π)u, below |t|(1.25 + 3π)u;
/// the vector part sin(tÂ)·(1/n̂)·v: sin 2u, n̂ 2.5u, the reciprocal and two products 3u, 7.5u
/// as above.
fn pow_error(t: f64, eps: f64) -> f64 {
    let u = eps / 2.0;
    t.abs() * (1.25 + 3.0 * PI) * u + t.abs() * norm_error(eps) + 16.5 * u
}

/// pow(q, 0) = identity(), exactly: powf(x, 0) = 1, cos(0) = 1 and sin(0) = 0 in every
/// branch, so nothing is rounded. The identity is the constant (1, 0) in storage order, not
/// the module's `identity`, which has a check of its own.
fn pow_zero<A: Api>() -> Def<(Q,)> {
    Def {
        id: "pow_zero",
        accuracy: true,
        row: 13,
        name: "pow",
        claim: "pow(q, 0) = identity() exactly, nonzero q; tol 0",
        params: &["q"],
        inputs: nonzero_one::<A>,
        eval: |&(q,)| {
            let out = A::pow(q, 0.0);
            let id = store_exact::<A>([1.0, 0.0, 0.0, 0.0]);
            Some(exactly(&out, &id))
        },
    }
}

/// pow(q, 1) = q for nonzero q, within P(1)|q| (see [`pow_error`]).
fn pow_one<A: Api>() -> Def<(Q,)> {
    Def {
        id: "pow_one",
        accuracy: true,
        row: 13,
        name: "pow",
        claim: "pow(q, 1) = q, nonzero q, relative to |q|; tol P(1) = (22.75 + 3π)u",
        params: &["q"],
        inputs: nonzero_one::<A>,
        eval: |&(q,)| {
            let tol = pow_error(1.0, A::EPS);
            if overflows_within::<A>(q.iter().fold(0.0, |a, x| nmax(a, x.abs())), tol) {
                // A component within the tolerance of T's largest number may round past it.
                return None;
            }
            let out = A::pow(q, 1.0);
            let err = relative_dist::<A>(&out, &q, &q);
            Some(Compared::new(err, tol, &out, &q))
        },
    }
}

/// exp(log q) = q for nonzero q.
///
/// log: ln|q̂| with |q̂| to 5u ([`norm_error`]), so the scalar part is off by 5u + 2u|ln|q||
/// (ln's ulp); the
/// vector part Â v/n̂ has length A to (1.25 + 2π)u (as in pow) plus 4.5u·A ≤ 4.5πu (n̂ to
/// 2.5u, the division and the product) and direction to u. exp: exp(s') multiplies by
/// 1 + (scalar error) + 2u; |v'| to 2.5u, i.e. the angle to 2.5πu; cos to 2u, the vector part
/// sin/n·v to 5u. Total, relative to |q|: (16.25 + 9π + 2|ln|q||) u.
///
/// Where |q|² is outside the safe range too, ln|q| is ln m + ½ ln |q/m|² (m the largest
/// component): ln m to 2u|ln m| ≤ 2u(|ln|q|| + ln 2), |q/m|² to γ(4) + 2u ≤ 6u (the quotients),
/// so its half logarithm to 3u + u·ln 4, and the sum one rounding u|ln|q||: (3|ln|q|| + 5.8)u
/// instead of 5u + 2u|ln|q||; and the angle is that of (s/m, |v/m|), (2.25 + 2π)u instead of
/// (1.25 + 2π)u ([`pow_error`]). Total over the paths: (18.25 + 9π + 3|ln|q||) u.
///
/// That is log's scaled path. Its fast path (|v|² and |q|² inside the safe range) takes
/// ½ ln fl(s² + |v|²): the sum of four squares to γ(4), halved by the ½, so 2u + 2u|ln|q||
/// (3u less); the angle from `atan2_upper` (`slerp_angle_error` of row 14, (1.25 + π)u instead of
/// atan2's 2πu); the vector part Â·(1/n̂)·v with n̂ to 2.5u, the reciprocal and two products:
/// 5u·A, 0.5u·A more than above (A ≤ π: at most 1.57u more, against the 1.94u the angle gives
/// back). It stays inside the same tolerance.
fn exp_of_log<A: Api>() -> Def<(Q,)> {
    Def {
        id: "exp_of_log",
        accuracy: true,
        row: 13,
        name: "exp",
        claim: "exp(log(q)) = q, nonzero q, relative to |q|; tol (18.25 + 9π + 3|ln|q||)u",
        params: &["q"],
        inputs: nonzero_one::<A>,
        eval: |&(q,)| {
            let nq = norm(&q);
            let u = A::EPS / 2.0;
            let tol = (18.25 + 9.0 * PI + 3.0 * nq.ln().abs()) * u;
            if overflows_within::<A>(nq, tol) {
                // exp(log q) = e^(ln |q|) (…): e^s itself may overflow T there, whatever log gives.
                return None;
            }
            let out = A::exp(A::log(q));
            let err = relative_dist::<A>(&out, &q, &q);
            Some(Compared::new(err, tol, &out, &q))
        },
    }
}

// The same three over the whole range of the scalar type (|q| from 1e-30 to 1e30 in f32,
// 1e-300 to 1e300 in f64), where the squares of the components leave it, and at its ends:
// every component subnormal, and |q| past the largest finite number.

/// pow(q, 0) = identity() exactly as [`pow_zero`], over the whole range of T and at its ends.
fn pow_zero_whole_range<A: Api>() -> Def<(Q,)> {
    Def {
        id: "pow_zero_whole_range",
        accuracy: true,
        claim: "pow(q, 0) = identity() exactly, |q| over the whole range; tol 0",
        inputs: ends_one::<A>,
        ..pow_zero::<A>()
    }
}

/// pow(q, 1) = q within P(1) as [`pow_one`], over the whole range of T and at its ends.
fn pow_one_whole_range<A: Api>() -> Def<(Q,)> {
    Def {
        id: "pow_one_whole_range",
        accuracy: true,
        claim: "pow(q, 1) = q, |q| over the whole range, relative to |q|; tol P(1)",
        inputs: ends_one::<A>,
        ..pow_one::<A>()
    }
}

/// exp(log(q)) = q as [`exp_of_log`], over the whole range of T and at its ends: log's scaled
/// path.
fn exp_of_log_whole_range<A: Api>() -> Def<(Q,)> {
    Def {
        id: "exp_of_log_whole_range",
        accuracy: true,
        name: "log",
        claim: "exp(log(q)) = q, |q| over the whole range, relative to |q|; \
                tol (18.25 + 9π + 3|ln|q||)u",
        inputs: ends_one::<A>,
        ..exp_of_log::<A>()
    }
}

/// log(q) against (ln|q|, atan2(|v|, s) v/|v|) taken in f64 of q scaled by a power of two
/// (exactly), so that neither |q| nor |v| is formed where it overflows or is a subnormal; at
/// v = 0 the documented (ln|q|, 0) for s > 0 and (ln|q|, (π, 0, 0)) for s < 0.
///
/// The generated scalar part is within (3|ln|q|| + 6)u of ln|q| on every path (see
/// [`exp_of_log`]); the vector part, of length A ≤ π, within 2.25u + the angle's error + the
/// length's and direction's: on the scaled path 2πu (atan2) + 4.5u·A + u·A ≤ (2.25 + 7.5π)u, on
/// the fast path (1.25 + π)u (`atan2_upper`) + 5u·A + u·A ≤ (3.5 + 7π)u; both ≤ (8.75 + 5.5π)u,
/// the tolerance. The reference:
/// ln of |w| (to 1.5 ε₆₄) plus the exact log2 of the scale times ln 2, two roundings: ≤
/// (2|ln|q|| + 3)ε₆₄; atan2 and the direction ≤ (2π + 3)ε₆₄. Error: the sum of the scalar
/// part's and the vector part's distances.
fn log_reference<A: Api>() -> Def<(Q,)> {
    Def {
        id: "log_reference",
        accuracy: true,
        row: 13,
        name: "log",
        claim: "log(q) = (ln|q|, atan2(|v|, s) v/|v|) from q scaled exactly (f64), |q| over \
                the whole range and at its ends; tol (3|ln|q|| + 14.75 + 5.5π)u + reference",
        params: &["q"],
        inputs: ends_one::<A>,
        eval: |&(q,)| {
            if !(finite(&q) && norm(&q) > 0.0) {
                return None;
            }
            let k = pow2_scale(&q);
            let w = math::<A>(&q.map(|x| x / k));
            let v = [w[1], w[2], w[3]];
            let nv = norm(&v);
            let ln_q = norm(&w).ln() + k.log2() * std::f64::consts::LN_2;
            let angle = nv.atan2(w[0]);
            let axis = if nv > 0.0 {
                v.map(|x| x / nv * angle)
            } else if w[0] > 0.0 {
                [0.0; 3]
            } else {
                [PI, 0.0, 0.0]
            };
            let want = [ln_q, axis[0], axis[1], axis[2]];
            let got = math::<A>(&A::log(q));
            let err = (got[0] - want[0]).abs() + dist(&got[1..], &want[1..]);
            let u = A::EPS / 2.0;
            let l = ln_q.abs();
            let tol =
                (3.0 * l + 6.0) * u + (8.75 + 5.5 * PI) * u + (2.0 * l + 6.0 + 2.0 * PI) * EPS64;
            Some(Compared::new(err, tol, &got, &want))
        },
    }
}

/// |pow(q, t)| = 1 for unit q.
///
/// The exact |q|^t is within |t||η|/2 of 1. Of P(t) only the parts that change the norm
/// count: powf(|q̂|, t) to 5u|t| + 2u (on the fast path powf(fl(|q|²), t/2), to 2u|t| + 2u)
/// and the vector part's 7.5u (the angle's errors move the point along the unit circle of
/// (cos, sin)).
fn pow_norm<A: Api>() -> Def<(Q, f64)> {
    Def {
        id: "pow_norm",
        accuracy: false,
        row: 13,
        name: "pow",
        claim: "|pow(q, t)| = 1 for unit q, t in [-50, 50]; tol |t||η|/2 + 5u|t| + 9.5u",
        params: &["q", "t"],
        inputs: || {
            let hard = pairs(
                &unit_s::<A>(),
                &scalars_s::<A>(&[0.0, 1.0, -1.0, 0.5, 2.0, -3.5, 50.0]),
            );
            let random = (
                unit_quat(),
                scalar(-5.0, 5.0, vec![0.0, 1.0, -1.0, 50.0, -50.0]),
            )
                .prop_map(|(q, t)| (store::<A>(q), A::round(t)))
                .boxed();
            (hard, random)
        },
        eval: |&(q, t)| {
            let out = A::pow(q, t);
            let u = A::EPS / 2.0;
            let err = norm_minus(&out, Dd::ONE).abs();
            let tol = t.abs() * eta(&q).abs() / 2.0 + norm_error(A::EPS) * t.abs() + 9.5 * u;
            Some(Compared::new(err, tol, &[norm(&out)], &[1.0]))
        },
    }
}

/// mul(pow(q, a), pow(q, b)) = pow(q, a + b): the powers share q's axis, so their product adds
/// the angles and multiplies the magnitudes.
///
/// Relative to M = |q|^(a+b): the two factors carry P(a) and P(b), their product 2γ(4), the
/// right side P(a + b); a + b is rounded to T (by ≤ u|a + b|), which moves q^(a+b) by
/// ≤ M |Δ| |log q| ≤ M u|a + b| (|ln|q|| + π).
fn pow_add<A: Api>() -> Def<(Q, f64, f64)> {
    Def {
        id: "pow_add",
        accuracy: false,
        row: 13,
        name: "pow",
        claim: "mul(pow(q, a), pow(q, b)) = pow(q, a + b), nonzero q, relative to |q|^(a+b); \
                tol P(a) + P(b) + P(a+b) + 2γ(4) + u|a+b|(|ln|q|| + π), \
                P(t) = |t|(6.25 + 3π)u + 9.5u",
        params: &["q", "a", "b"],
        inputs: || {
            let hard = triples(
                &nonzero_s::<A>(),
                &scalars_s::<A>(&[0.0, 1.0, 0.5, -2.0]),
                &scalars_s::<A>(&[1.0, -0.25, 3.0]),
            );
            let random = (
                nonzero_quat(1.0),
                scalar(-3.0, 3.0, vec![0.0, 1.0, -1.0, 0.5]),
                scalar(-3.0, 3.0, vec![0.0, 1.0, 2.0, -0.5]),
            )
                .prop_map(|(q, a, b)| (store::<A>(q), A::round(a), A::round(b)))
                .boxed();
            (hard, random)
        },
        eval: |&(q, a, b)| {
            let ab = A::round(a + b);
            let lhs = A::mul(A::pow(q, a), A::pow(q, b));
            let rhs = A::pow(q, ab);
            let nq = norm(&q);
            let m = nq.powf(a + b);
            let err = dist(&lhs, &rhs) / m;
            let eps = A::EPS;
            let tol = pow_error(a, eps)
                + pow_error(b, eps)
                + pow_error(a + b, eps)
                + 2.0 * gamma(4.0, eps)
                + eps / 2.0 * (a + b).abs() * (nq.ln().abs() + PI);
            Some(Compared::new(err, tol, &lhs, &rhs))
        },
    }
}
