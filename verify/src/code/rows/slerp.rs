//! Row 14 of the table, interpolation: slerp and slerp_shortest.

use std::f64::consts::PI;

use crate::code::api::{Api, Q};
use crate::code::error_model::{
    dist, eta, exactly, finite, gamma, neg, nmax, norm, norm_minus, Compared, Dd, EPS64,
};
use crate::code::inputs::{plus_minus_inputs, rate_inputs, slerp_inputs, unit_pair_inputs};
use crate::code::runner::{Def, Suite};

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(slerp_norm::<A>());
    s.add(slerp_shortest_norm::<A>());
    s.add(slerp_start::<A>());
    s.add(slerp_end::<A>());
    s.add(slerp_constant_rate::<A>());
    s.add(slerp_at_plus_minus::<A>());
    s.add(slerp_shortest_at_plus_minus::<A>());
    s.add(slerp_shortest_start::<A>());
    s.add(slerp_shortest_end::<A>());
    s.add(slerp_shortest_rate::<A>());
    s.add(slerp_shortest_close::<A>());
}

/// The angle between two nonzero 4-vectors, 2 atan2(|â - b̂|, |â + b̂|): accurate at 0 and π.
fn angle(a: &Q, b: &Q) -> f64 {
    let (na, nb) = (norm(a), norm(b));
    let ah = a.map(|x| x / na);
    let bh = b.map(|x| x / nb);
    let d: Vec<f64> = ah.iter().zip(&bh).map(|(x, y)| x - y).collect();
    let s: Vec<f64> = ah.iter().zip(&bh).map(|(x, y)| x + y).collect();
    2.0 * norm(&d).atan2(norm(&s))
}

/// The distance in [0, π] of two points at arc length x apart on a great circle.
fn wrap(x: f64) -> f64 {
    let r = x.abs().rem_euclid(2.0 * PI);
    r.min(2.0 * PI - r)
}

/// |slerp(q1, q2, λ)| = 1, q1 and q2 unit.
///
/// The arc: slerp is q1 ⊗ p with p = (cos a, k v), d = q1* q2 = (c, v), n = |v| (to 2.5u, either
/// branch of the length), a = λ atan2(n, c) and k = sin(a)/n: the vector part k v is v/n sin a
/// with sin's 2u, n's 2.5u, the division's and the product's 0.5u each, so 5.5u; the scalar cos
/// a to 2u; so |p| = 1 to 5.5u, whatever the errors of d and of a (p depends on d only through
/// v/n and a). At v = 0, p = (cos a, 0) or (cos a, sin a, 0, 0): 2u. |d| does not enter (no
/// power of it is taken). The product by q1 (|q1| = 1 + η1/2) adds 2γ(4).
///
/// Where the weight form may apply ([`slerp_may_take_weights`]), the larger of that bound and
/// the weight form's ([`weight_norm_tol`] with [`LONG`]).
fn slerp_norm<A: Api>() -> Def<(Q, Q, f64)> {
    Def {
        id: "slerp_norm",
        accuracy: false,
        row: 14,
        name: "slerp",
        claim: "|slerp(q1, q2, λ)| = 1 for unit q1, q2, λ in [-3, 4); \
                tol |η1|/2 + 5.5u + 2γ(4) (the arc), where the weight form may apply at most \
                (W₁²|η1| + W₂²|η2|)/2 + |W₁W₂|γ(4) + (9.5 + 2(|W₁| + |W₂|))u, W the exact weights",
        params: &["q1", "q2", "lambda"],
        inputs: slerp_inputs::<A>,
        eval: |&(q1, q2, lambda)| {
            let out = A::slerp(q1, q2, lambda);
            let err = norm_minus(&out, Dd::ONE).abs();
            let e1 = eta(&q1).abs();
            let eps = A::EPS;
            let u = eps / 2.0;
            let arc = e1 / 2.0 + 5.5 * u + 2.0 * gamma(4.0, eps);
            let tol = if may_take_weights::<A>(&q1, &q2) {
                arc.max(weight_norm_tol(&LONG, &q1, &q2, lambda, eps))
            } else {
                arc
            };
            Some(Compared::new(err, tol, &[norm(&out)], &[1.0]))
        },
    }
}

/// slerp(q1, q2, 0) = q1 exactly: a = 0 · atan2(n, c) = 0, so p = (cos 0, k v) with k = sin(0)/n
/// or 0, p = (1, 0, 0, 0) bit for bit, and the product by it adds zeros to q1's components
/// times 1. In the weight form â = 0 · acos ĉ = 0, Ŵ₂ = sin(0)·r̂ = 0 and Ŵ₁ = cos 0 - ĉ·0 = 1.
fn slerp_start<A: Api>() -> Def<(Q, Q)> {
    Def {
        id: "slerp_start",
        accuracy: true,
        row: 14,
        name: "slerp",
        claim: "slerp(q1, q2, 0) = q1 exactly; tol 0",
        params: &["q1", "q2"],
        inputs: unit_pair_inputs::<A>,
        eval: |&(q1, q2)| {
            let out = A::slerp(q1, q2, 0.0);
            Some(exactly(&out, &q1))
        },
    }
}

/// slerp(q1, q2, 1) = q2.
///
/// With d = q1* q2 exact, p = d/|d| and q1 ⊗ p = |q1|² q2/(|q1||q2|) = q2 |q1|/|q2|, off from q2
/// by (|η1| + |η2|)/2. d is computed to 2γ(4); p = (cos Â, v/n sin Â) with Â = atan2(n, c)
/// taken from `atan2_upper` to (1.25 + π)u ([`slerp_angle_error`]), n's 2.5u turns it by 1.25u, cos and sin
/// 2u, the vector part 5.5u (see [`slerp_norm`]); the product by q1 2γ(4) more.
///
/// The weight form at λ = 1: â = θa(1 + α), θa = acos ĉ, |α| ≤ 2u. At x = θa exactly the weights
/// are W₂ = 1 and W₁ = 0 whatever ĉ's error, and r would be q2 itself. At â: W₂ - 1 = αθa cot θa
/// and W₁ = -αθa/sin θa; Ŵ₂'s roundings 6.5u, Ŵ₁'s 2u + u + 6.5u (cos, the product, Ŵ₂'s error
/// times ĉ), the final products and sum 2u: (20 + 2|Θ cot Θ| + 2Θ/sin Θ)u times max(|q1|, |q2|),
/// Θ for θa (they differ in the second order). Where it may apply, the larger of the two bounds.
fn slerp_end<A: Api>() -> Def<(Q, Q)> {
    Def {
        id: "slerp_end",
        accuracy: true,
        row: 14,
        name: "slerp",
        claim: "slerp(q1, q2, 1) = q2; tol (|η1| + |η2|)/2 + 4γ(4) + (8 + π)u (the arc), where \
                the weight form may apply at most (20 + 2|Θ cot Θ| + 2Θ/sin Θ)u·max(|q1|, |q2|)",
        params: &["q1", "q2"],
        inputs: unit_pair_inputs::<A>,
        eval: |&(q1, q2)| {
            let out = A::slerp(q1, q2, 1.0);
            let eps = A::EPS;
            let u = eps / 2.0;
            let arc = (eta(&q1).abs() + eta(&q2).abs()) / 2.0
                + 4.0 * gamma(4.0, eps)
                + (slerp_angle_error(eps) / u + 1.25 + 5.5) * u;
            let tol = if may_take_weights::<A>(&q1, &q2) {
                let th = angle(&q1, &q2);
                let weights = (20.0 + 2.0 * (th / th.tan()).abs() + 2.0 * th / th.sin())
                    * u
                    * norm(&q1).max(norm(&q2));
                arc.max(weights)
            } else {
                arc
            };
            Some(Compared::new(dist(&out, &q2), tol, &out, &q2))
        },
    }
}

/// The absolute error of slerp's angle Â = atan2(n, c) (n ≥ 0), computed by the spec's
/// `atan2_upper`: Â = kπ/4 + atan t, t = num/den with |t| ≤ 1/2, atan t = t + t·w·P(w) (w = t²,
/// P a minimax polynomial, its own error below 0.0353ε of |atan t|), kπ/4 = kH + kL. Near the x
/// axis with c > 0 (k = 0, Â ≤ atan(1/2) = 0.46): t = n/c rounds once, moving atan t by ≤ u·Â;
/// t·w·P (≤ |t|/12) to six roundings, 0.54u·Â; the polynomial 0.07u·Â; the sum u·Â: ≤ 2.6u·Â ≤
/// 1.21u. Elsewhere (k ≥ 1): num exact (Sterbenz between the axes), den and the quotient one
/// rounding each, 2u·|atan t| ≤ 0.64u; t·w·P 0.17u, the polynomial 0.035u, the small sums 0.1u;
/// the last sum u·Â: ≤ 0.95u + u·Â. In all ≤ (1.25 + π)u (atan2 itself: 2u·Â ≤ 2πu). Measured
/// within 1.6 ulp of Â in both types (generated/tests/series.rs, whose header has the bound in
/// ulps).
fn slerp_angle_error(eps: f64) -> f64 {
    (1.25 + PI) * eps / 2.0
}

/// The angle between slerp(q1, q2, λ1) and slerp(q1, q2, λ2) is |λ1 - λ2| Θ (on the circle:
/// taken modulo 2π into [0, π]), Θ the angle between q1 and q2.
///
/// Both points are q1 ⊗ (cos λÂ, ẑ sin λÂ) with the same computed d = q1* q2 = (c, v), so the
/// same half angle Â = atan2(n, c) and axis ẑ = v/n: they lie on one great circle and their
/// angle is |λ1 - λ2| Â, whatever ẑ's error. Â is off from Θ by ≤ 2γ(4) (d's error turns it by at most that) +
/// (1.25 + π)u (the angle from `atan2_upper`, [`slerp_angle_error`]) + 1.25u (n̂): times |λ1 - λ2|. Each point's own error: cos and sin 2u each (the
/// larger counts, 2u), λÂ rounded by ≤ |λ|πu, the vector part v sin(λÂ)/n: its length off by
/// 3.5u (n 2.5u, the division and the product 0.5u each), which turns the point by at most
/// half that, under 2u; the product by q1 2γ(4). The reference Θ and the measured angle are computed in f64 from normalized vectors:
/// ≤ 2 ε₆₄ for Θ, times |λ1 - λ2|, and 2 ε₆₄ for the measurement.
///
/// Where the weight form may apply, the larger of that bound and the weight form's
/// ([`weight_rate_tol`] with [`LONG`]; sin²Θ ≥ 0.03 there, far above 64δ).
pub(in crate::code) fn slerp_constant_rate<A: Api>() -> Def<(Q, Q, f64, f64)> {
    Def {
        id: "slerp_constant_rate",
        accuracy: false,
        row: 14,
        name: "slerp",
        claim: "angle(slerp(λ1), slerp(λ2)) = |λ1 - λ2|·angle(q1, q2) (mod 2π into [0, π]), \
                λ in [-2, 3); tol |λ1-λ2|(2γ(4) + (2.5 + π)u + 2ε₆₄) \
                + Σ(4u + |λi|πu + 2γ(4)) + 2ε₆₄ (the arc), where the weight form may apply at \
                most that of slerp_shortest_rate with 8.5u|W₂| for 7.5u|W₂|",
        params: &["q1", "q2", "lambda1", "lambda2"],
        inputs: rate_inputs::<A>,
        eval: |&(q1, q2, l1, l2)| {
            let p1 = A::slerp(q1, q2, l1);
            let p2 = A::slerp(q1, q2, l2);
            let measured = angle(&p1, &p2);
            let theta = angle(&q1, &q2);
            let expected = wrap((l1 - l2) * theta);
            let eps = A::EPS;
            let u = eps / 2.0;
            let g4 = gamma(4.0, eps);
            let point = |l: f64| 4.0 * u + l.abs() * PI * u + 2.0 * g4;
            let arc = (l1 - l2).abs()
                * (2.0 * g4 + slerp_angle_error(eps) + 1.25 * u + 2.0 * EPS64)
                + point(l1)
                + point(l2)
                + 2.0 * EPS64;
            let weights = may_take_weights::<A>(&q1, &q2)
                .then(|| weight_rate_tol(&LONG, &q1, &q2, l1, l2, eps))
                .flatten();
            let tol = weights.map_or(arc, |w| arc.max(w));
            Some(Compared::new(
                (measured - expected).abs(),
                tol,
                &[measured],
                &[expected],
            ))
        },
    }
}

/// slerp is finite for q2 = ±q1, and slerp(q1, q1, λ) = q1.
///
/// With q2 = q1 the vector part of d = q1* q1 cancels exactly and d = (|q1|², 0), so n = 0,
/// a = λ atan2(0, c) = 0 and p = (1, 0): the result is q1 exactly (tol 0).
/// slerp(q1, -q1, λ) goes round the long way (d = (-|q1|², 0), the documented x axis): only its
/// finiteness is checked. Both pairs are outside the weight form's range of ĉ (±|q1|² rounded).
fn slerp_at_plus_minus<A: Api>() -> Def<(Q, f64)> {
    Def {
        id: "slerp_at_plus_minus",
        accuracy: true,
        row: 14,
        name: "slerp",
        claim: "slerp is finite for q2 = ±q1, and slerp(q1, q1, λ) = q1 exactly; tol 0",
        params: &["q1", "lambda"],
        inputs: plus_minus_inputs::<A>,
        eval: |&(q1, lambda)| {
            let a = A::slerp(q1, q1, lambda);
            let d = A::slerp(q1, neg(q1), lambda);
            let mut err = dist(&a, &q1);
            if !finite(&d) {
                err = f64::INFINITY;
            }
            let lhs: Vec<f64> = a.iter().chain(&d).copied().collect();
            Some(Compared::new(err, 0.0, &lhs, &q1))
        },
    }
}

// slerp_shortest is the weight form r = Ŵ₁ q1 + σŴ₂ q2 (σ = ±1 the sign of the generated dot),
// with ĉ = min(σ fl(q1 · q2), 1), ŝ = fl(sqrt((1 - ĉ)(1 + ĉ))), â = fl(λ fl(acos ĉ)),
// Ŵ₂ = fl(sin â / ŝ) and Ŵ₁ = fl(cos â - ĉ Ŵ₂) (at ĉ = 1: Ŵ₂ = λ, Ŵ₁ = fl(1 - λ)). slerp takes
// the same form with σ = 1, no clamp and Ŵ₂ = fl(sin â · fl(1/ŝ)) where q1, q2 are unit to 16ε
// and ĉ is in [-29/32, 63/64] ([`slerp_may_take_weights`]). The error terms of the checks
// below, each first order:
// - ĉ against c* = σ q1 · q2 (exact): the sum of 4 products, γ(4)|q1||q2|, and the clamp to 1,
//   which moves it by at most |q1||q2| - 1 ≤ (|η1| + |η2|)/2;
// - ŝ = sin(acos ĉ)(1 + β): 1 - ĉ is exact for ĉ ≥ ½ (Sterbenz) and rounded by u below, 1 + ĉ
//   and the product by u each, so the radicand by 3u, the root halves that and rounds: |β| ≤ 2.5u;
// - Ŵ₂ = (sin â/sin θa)(1 + e₂), θa = acos ĉ exactly: sin 2u, β, the division u: |e₂| ≤ 5.5u
//   (slerp: the reciprocal and the product, 6.5u);
// - Ŵ₁ = cos â - ĉ Ŵ₂ plus cos's 2u|cos â|, the product's u|ĉ Ŵ₂| and the subtraction's u|Ŵ₁|;
// - r: two products and a sum per component, an error vector ≤ u(|W₁||q1| + |W₂||q2| + |r|).
// The weights W₁, W₂ that scale these terms are computed in f64 from the exact angle Θ between
// q1 and σq2 ([`slerp_weights`]); the computed ones differ from them in the second order.

/// The roundings of a weight form that its bounds depend on (the comment above).
struct WeightForm {
    /// Ŵ₂'s relative error e₂, in units of u.
    e2: f64,
    /// ĉ is clamped to 1, which moves it by up to (|η1| + |η2|)/2.
    clamp: bool,
}

/// slerp_shortest's weight form: Ŵ₂ a division, ĉ clamped.
const SHORTEST: WeightForm = WeightForm {
    e2: 5.5,
    clamp: true,
};

/// slerp's weight form: Ŵ₂ the product by a reciprocal, ĉ not clamped.
const LONG: WeightForm = WeightForm {
    e2: 6.5,
    clamp: false,
};

/// The generated slerp may take its weight form for (q1, q2) in a type of machine epsilon `eps`:
/// the conditions of its fast path, |‖q1‖² - 1| + |‖q2‖² - 1| ≤ 16ε and ĉ in [-29/32, 63/64], on
/// the exact c = q1 · q2 and e = |η1| + |η2|, widened past the rounding of the generated ĉ
/// (γ(4)|q1||q2|) and of its norms, so that no pair it takes that way is held to the arc's bound
/// alone. The vectors' tolerance of slerp asks the same.
pub(crate) fn slerp_may_take_weights(c: f64, e: f64, eps: f64) -> bool {
    let m = 8.0 * eps + e;
    e <= 24.0 * eps && (c - 5.0 / 128.0).abs() <= 121.0 / 128.0 + m
}

/// [`slerp_may_take_weights`] for the stored inputs of module A.
fn may_take_weights<A: Api>(q1: &Q, q2: &Q) -> bool {
    let c: f64 = q1.iter().zip(q2).map(|(a, b)| a * b).sum();
    slerp_may_take_weights(c, eta(q1).abs() + eta(q2).abs(), A::EPS)
}

/// The norm bound of a weight form (see [`slerp_shortest_norm`]): (W₁²|η1| + W₂²|η2|)/2 +
/// |W₁W₂|(γ(4) + the clamp's (|η1| + |η2|)/2) + (e₂ + 3 + 2(|W₁| + |W₂|))u.
fn weight_norm_tol(f: &WeightForm, q1: &Q, q2s: &Q, lambda: f64, eps: f64) -> f64 {
    let (w1, w2, _, _) = slerp_weights(q1, q2s, lambda);
    let (e1, e2) = (eta(q1).abs(), eta(q2s).abs());
    let u = eps / 2.0;
    let clamp = if f.clamp { (e1 + e2) / 2.0 } else { 0.0 };
    (w1 * w1 * e1 + w2 * w2 * e2) / 2.0
        + (w1 * w2).abs() * (gamma(4.0, eps) + clamp)
        + (f.e2 + 3.0 + 2.0 * (w1.abs() + w2.abs())) * u
}

/// The constant-rate bound of a weight form (see [`slerp_shortest_rate`]), None for the close
/// pairs (sin²Θ < 64δ) where its first-order model does not hold.
fn weight_rate_tol(f: &WeightForm, q1: &Q, q2s: &Q, l1: f64, l2: f64, eps: f64) -> Option<f64> {
    let theta = angle(q1, q2s);
    let u = eps / 2.0;
    let (e1, e2) = (eta(q1), eta(q2s));
    let (s, c) = theta.sin_cos();
    let clamp = if f.clamp {
        (e1.abs() + e2.abs()) / 2.0
    } else {
        0.0
    };
    let delta = gamma(4.0, eps) + clamp + e1.abs() * c.abs();
    if s * s < 64.0 * delta {
        return None;
    }
    let (s1, c1) = (l1 * theta).sin_cos();
    let (s2, c2) = (l2 * theta).sin_cos();
    let b1 = s1 * c1 - s2 * c2 - (l1 - l2) * s * c;
    let b2 = s1 * s1 - s2 * s2 - (l1 - l2) * s * s;
    let g1 = ((e1 - e2).abs() / 2.0 + delta * c.abs()) / (s * s);
    let ge = delta / s;
    let point = |l: f64| {
        let (w1, w2, _, _) = slerp_weights(q1, q2s, l);
        3.0 * u + 2.0 * u * w1.abs() + (f.e2 + 2.0) * u * w2.abs()
    };
    Some(
        (l1 - l2).abs() * theta * 2.0 * u
            + (l1.abs() + l2.abs()) * theta * u
            + g1 * b1.abs()
            + ge * b2.abs()
            + point(l1)
            + point(l2)
            + 2.0 * EPS64 * (1.0 + (l1 - l2).abs()),
    )
}

/// The exact weights of slerp_shortest at λ: W₂ = sin(λΘ)/sin Θ, W₁ = cos(λΘ) - cos Θ · W₂, Θ the
/// angle between q1 and σq2 (their limits 1 - λ and λ at Θ = 0), and sin Θ, cos Θ.
fn slerp_weights(q1: &Q, q2s: &Q, lambda: f64) -> (f64, f64, f64, f64) {
    let th = angle(q1, q2s);
    let (st, ct) = th.sin_cos();
    let w2 = if st > 0.0 {
        (lambda * th).sin() / st
    } else {
        lambda
    };
    let w1 = (lambda * th).cos() - ct * w2;
    (w1, w2, st, ct)
}

/// q2 with the sign the generated slerp_shortest chooses: -q2 where its dot(q1, q2) < 0.
fn shortest_partner<A: Api>(q1: Q, q2: Q) -> Q {
    if A::dot(q1, q2) < 0.0 {
        neg(q2)
    } else {
        q2
    }
}

/// |slerp_shortest(q1, q2, λ)| = 1, q1 and q2 unit to rounding.
///
/// For any angle x, (W₁, W₂) = (cos x - ĉ S, S) with S = sin x/sin θa and cos θa = ĉ satisfy
/// W₁² + W₂² + 2W₁W₂ĉ = cos²x + S² sin²θa = 1, so |W₁q1 + W₂σq2|² = 1 + W₁²η1 + W₂²η2 +
/// 2W₁W₂(c* - ĉ): the errors of acos and of λθ do not enter the norm at all. To first order
/// |r| - 1 is then (W₁²|η1| + W₂²|η2|)/2 + |W₁W₂|(γ(4) + (|η1| + |η2|)/2) (the dot and its
/// clamp), e₂ sin²â ≤ 5.5u (Ŵ₂'s error enters as e₂ Ŵ₂ (σq2 - ĉ q1), of norm e₂ |sin â|),
/// cos â times Ŵ₁'s own roundings (2u + u|W₂| + u|W₁|), and the final products and sums
/// u(|W₁| + |W₂| + 1): in all 8.5u + 2u(|W₁| + |W₂|) beyond the η and dot terms.
fn slerp_shortest_norm<A: Api>() -> Def<(Q, Q, f64)> {
    Def {
        id: "slerp_shortest_norm",
        accuracy: false,
        row: 14,
        name: "slerp_shortest",
        claim: "|slerp_shortest(q1, q2, λ)| = 1 for unit q1, q2, λ in [-3, 4); tol \
                (W₁²|η1| + W₂²|η2|)/2 + |W₁W₂|(γ(4) + (|η1| + |η2|)/2) \
                + (8.5 + 2(|W₁| + |W₂|))u, W the exact weights",
        params: &["q1", "q2", "lambda"],
        inputs: slerp_inputs::<A>,
        eval: |&(q1, q2, lambda)| {
            let out = A::slerp_shortest(q1, q2, lambda);
            let q2s = shortest_partner::<A>(q1, q2);
            let tol = weight_norm_tol(&SHORTEST, &q1, &q2s, lambda, A::EPS);
            let err = norm_minus(&out, Dd::ONE).abs();
            Some(Compared::new(err, tol, &[norm(&out)], &[1.0]))
        },
    }
}

/// slerp_shortest(q1, ±q1, λ) = q1, q1 unit to rounding.
///
/// σq2 = q1 (σ = -1 for -q1, exactly), so r = (Ŵ₁ + Ŵ₂) q1. ĉ = min(fl(|q1|²), 1) is 1 (then
/// the weights are fl(1 - λ) and λ, which sum to 1) or 1 - ĉ ≤ |η1| + γ(4), and then
/// W₁ + W₂ - 1 = tan(θa/2) sin x - 2 sin²(x/2) = -λ(λ - 1)θa²/2 (1 + O(λ²θa²)) with
/// θa² = 2(1 - ĉ)(1 + O(1 - ĉ)): at most |λ(λ - 1)|(|η1| + γ(4)) (1 + 10⁻³) (here θa² < 10⁻⁶).
/// The roundings: Ŵ₂'s error enters the sum as (1 - ĉ) times itself (Ŵ₁ subtracts ĉ times it),
/// Ŵ₁'s own 2u + u(|W₁| + |W₂|), the products and the sum u(|W₁| + |W₂| + 1): times |q1|.
fn slerp_shortest_at_plus_minus<A: Api>() -> Def<(Q, f64)> {
    Def {
        id: "slerp_shortest_at_plus_minus",
        accuracy: true,
        row: 14,
        name: "slerp_shortest",
        claim: "slerp_shortest(q1, ±q1, λ) = q1; tol (|λ(λ-1)|(|η1| + γ(4))·1.001 \
                + (3 + 2(|1-λ| + |λ|))u)|q1|",
        params: &["q1", "lambda"],
        inputs: plus_minus_inputs::<A>,
        eval: |&(q1, lambda)| {
            let b = A::slerp_shortest(q1, q1, lambda);
            let c = A::slerp_shortest(q1, neg(q1), lambda);
            let eps = A::EPS;
            let u = eps / 2.0;
            let (w1, w2) = (1.0 - lambda, lambda);
            let tol =
                ((lambda * (lambda - 1.0)).abs() * (eta(&q1).abs() + gamma(4.0, eps)) * 1.001
                    + (3.0 + 2.0 * (w1.abs() + w2.abs())) * u)
                    * norm(&q1);
            let err = nmax(dist(&b, &q1), dist(&c, &q1));
            let lhs: Vec<f64> = b.iter().chain(&c).copied().collect();
            Some(Compared::new(err, tol, &lhs, &q1))
        },
    }
}

/// slerp_shortest(q1, q2, 0) = q1 exactly: â = 0, so Ŵ₂ = 0/(ŝ + z) = 0 and Ŵ₁ = cos 0 - ĉ·0 = 1,
/// and r = 1·q1 + 0·q2.
fn slerp_shortest_start<A: Api>() -> Def<(Q, Q)> {
    Def {
        id: "slerp_shortest_start",
        accuracy: true,
        row: 14,
        name: "slerp_shortest",
        claim: "slerp_shortest(q1, q2, 0) = q1 exactly; tol 0",
        params: &["q1", "q2"],
        inputs: unit_pair_inputs::<A>,
        eval: |&(q1, q2)| {
            let out = A::slerp_shortest(q1, q2, 0.0);
            Some(exactly(&out, &q1))
        },
    }
}

/// slerp_shortest(q1, q2, 1) = σq2.
///
/// At λ = 1, â = θ̂ = θa(1 + α) with acos's |α| ≤ 2u. At x = θa exactly the weights are W₂ = 1
/// and W₁ = cos θa - ĉ = 0, whatever ĉ's error: r would be σq2 itself. At θ̂: W₂ - 1 = α θ cot θ
/// (≤ 2u) and W₁ = -α θ/sin θ (≤ πu for θ ≤ π/2); Ŵ₂'s roundings 5.5u, Ŵ₁'s 2u + u + 5.5u
/// (cos, the product, Ŵ₂'s error times ĉ), the final products and sum 2u: (18 + π)u in all,
/// times |q| ≈ 1. At ĉ = 1, Ŵ₂ = 1 and Ŵ₁ = 1 - 1 = 0: r = σq2 exactly.
fn slerp_shortest_end<A: Api>() -> Def<(Q, Q)> {
    Def {
        id: "slerp_shortest_end",
        accuracy: true,
        row: 14,
        name: "slerp_shortest",
        claim: "slerp_shortest(q1, q2, 1) = σq2, σ = -1 where dot(q1, q2) < 0; \
                tol (18 + π)u·max(|q1|, |q2|)",
        params: &["q1", "q2"],
        inputs: unit_pair_inputs::<A>,
        eval: |&(q1, q2)| {
            let out = A::slerp_shortest(q1, q2, 1.0);
            let q2s = shortest_partner::<A>(q1, q2);
            let u = A::EPS / 2.0;
            let tol = (18.0 + PI) * u * norm(&q2s).max(norm(&q1));
            Some(Compared::new(dist(&out, &q2s), tol, &out, &q2s))
        },
    }
}

/// The angle between slerp_shortest(q1, q2, λ1) and slerp_shortest(q1, q2, λ2) is |λ1 - λ2| Θ,
/// Θ the angle between q1 and σq2, for pairs with sin²Θ ≥ 64 δ (δ below): closer pairs are lerped
/// in effect (ĉ rounds to within δ of 1), and the first-order model of this bound does not hold;
/// [`slerp_shortest_close`] checks them against the exact weights instead.
///
/// Both points lie in the plane of q1 and q2 (p1, p2 their directions, q1 = ρ1 p1, σq2 = ρ2 p2).
/// With the exact weights of x, tan φ(x) = g tan x/(1 + ε tan x) for the angle φ from p1, where
/// g = κ sin Θ/sin θa, ε = -δ/sin θa, κ = ρ2/ρ1 and δ = ĉ - κ cos Θ, and φ(θa) = Θ. To first
/// order φ(x) = x + (g - 1) sin x cos x - ε sin²x with Θ the same at x = θa, so φ(x1) - φ(x2) -
/// (λ1 - λ2)Θ = (x1 - x2 - (λ1 - λ2)θa) + (g - 1)B₁ - εB₂, B₁ = s1c1 - s2c2 - (λ1 - λ2) sc,
/// B₂ = s1² - s2² - (λ1 - λ2) s², sᵢ, cᵢ of λᵢΘ and s, c of Θ (f64). |δ| ≤ γ(4) +
/// (|η1| + |η2|)/2 + |η1| cos Θ (the dot, the clamp, ρ1² - 1), |g - 1| ≤ (|η1 - η2|/2 + δ cos Θ)/
/// sin²Θ, |ε| ≤ δ/sin Θ. The first term: acos's 2u on both, and xᵢ's rounding: |λ1 - λ2|Θ·2u +
/// (|λ1| + |λ2|)Θu. Each point's own error turns it by at most its displacement: Ŵ₂'s 5.5u|W₂|
/// (with its effect on Ŵ₁, a move along σq2 - ĉ q1), Ŵ₁'s 2u + u|W₁| + u|W₂|, the final
/// u(|W₁| + |W₂| + 1): 3u + 2u|W₁| + 7.5u|W₂|. The reference Θ and the measured angle in f64:
/// 2ε₆₄ |λ1 - λ2| and 2ε₆₄.
fn slerp_shortest_rate<A: Api>() -> Def<(Q, Q, f64, f64)> {
    Def {
        id: "slerp_shortest_rate",
        accuracy: false,
        row: 14,
        name: "slerp_shortest",
        claim: "angle(slerp_shortest(λ1), slerp_shortest(λ2)) = |λ1 - λ2|·angle(q1, σq2), \
                λ in [-2, 3), for sin²Θ ≥ 64δ; tol |λ1-λ2|Θ·2u + (|λ1|+|λ2|)Θu + \
                |g-1||B₁| + |ε||B₂| + Σ(3u + 2u|W₁| + 7.5u|W₂|) + 2ε₆₄(1 + |λ1-λ2|)",
        params: &["q1", "q2", "lambda1", "lambda2"],
        inputs: rate_inputs::<A>,
        eval: |&(q1, q2, l1, l2)| {
            let q2s = shortest_partner::<A>(q1, q2);
            let tol = weight_rate_tol(&SHORTEST, &q1, &q2s, l1, l2, A::EPS)?;
            let p1 = A::slerp_shortest(q1, q2, l1);
            let p2 = A::slerp_shortest(q1, q2, l2);
            let measured = angle(&p1, &p2);
            let expected = wrap((l1 - l2) * angle(&q1, &q2s));
            Some(Compared::new(
                (measured - expected).abs(),
                tol,
                &[measured],
                &[expected],
            ))
        },
    }
}

/// slerp_shortest(q1, q2, λ) = r* = W₁ q1 + W₂ σq2 (the exact weights at the angle Θ between
/// q1 and σq2) for the close pairs the constant-rate check leaves out, sin²Θ < 64δ.
///
/// There ĉ is within δ = γ(4) + (|η1| + |η2|)/2 + |η1| of cos Θ, or 1 (then the weights are
/// 1 - λ and λ, a lerp); θa = acos ĉ has θa² within 2δ of Θ² (d(θ²)/dc = -2θ/sin θ ≈ -2),
/// also where ĉ = 1 (1 - cos Θ ≤ δ there). Write σq2 = q1 + e, |e| ≤ Θ + (|η1| + |η2|)/2.
/// r - r* = (ΔW₁ + ΔW₂) q1 + ΔW₂ e + the final roundings u(|W₁| + |W₂| + 1), ΔW = Ŵ - W:
/// - Ŵ₂ = sin(x̂)/sin θa (1 + 5.5u) with x̂ = λθa(1 + 3u) (acos 2u, the product u), and
///   W₂(θ) = sin(λθ)/sin θ = λ(1 - (λ² - 1)θ²/6 + ..), so |ΔW₂| ≤ |λ(λ² - 1)|·2δ/6 + 8.5u|λ|;
/// - Ŵ₁ + Ŵ₂ = cos x̂ + (1 - ĉ)Ŵ₂ (Ŵ₂'s own error enters times 1 - ĉ ≈ 0) with cos's 2u, the
///   product's u|Ŵ₂| and the subtraction's u|Ŵ₁|; against cos(λΘ) + (1 - cos Θ)W₂:
///   cos x̂ - cos λΘ ≈ -λΘ·λ(θa - Θ), |θa - Θ| = |θa² - Θ²|/(θa + Θ), so ≤ 2λ²δ; and
///   (1 - ĉ)Ŵ₂ - (1 - cos Θ)W₂ ≤ δ|W₂| (1 - cos Θ < 32δ times a ΔW₂ of order δ is second order):
///   |ΔW₁ + ΔW₂| ≤ 2λ²δ + |λ|δ + (2 + |W₂| + |W₁|)u.
///
/// The reference in f64: 2ε₆₄(|W₁| + |W₂|).
fn slerp_shortest_close<A: Api>() -> Def<(Q, Q, f64)> {
    Def {
        id: "slerp_shortest_close",
        accuracy: true,
        row: 14,
        name: "slerp_shortest",
        claim: "slerp_shortest(q1, q2, λ) = W₁q1 + W₂σq2 (exact weights) for close pairs, \
                sin²Θ < 64δ; tol (2λ²δ + |λ|δ + (2 + |W₁| + |W₂|)u)|q1| \
                + (|λ(λ²-1)|δ/3 + 8.5u|λ|)(Θ + (|η1| + |η2|)/2) + u(|W₁| + |W₂| + 1) \
                + 2ε₆₄(|W₁| + |W₂|)",
        params: &["q1", "q2", "lambda"],
        inputs: slerp_inputs::<A>,
        eval: |&(q1, q2, lambda)| {
            let q2s = shortest_partner::<A>(q1, q2);
            let theta = angle(&q1, &q2s);
            let eps = A::EPS;
            let u = eps / 2.0;
            let (e1, e2) = (eta(&q1).abs(), eta(&q2).abs());
            let s = theta.sin();
            let delta = gamma(4.0, eps) + (e1 + e2) / 2.0 + e1;
            if s * s >= 64.0 * delta {
                return None;
            }
            let out = A::slerp_shortest(q1, q2, lambda);
            let (w1, w2, _, _) = slerp_weights(&q1, &q2s, lambda);
            let want: Q = std::array::from_fn(|i| w1 * q1[i] + w2 * q2s[i]);
            let l = lambda.abs();
            let sum = 2.0 * l * l * delta + l * delta + (2.0 + w1.abs() + w2.abs()) * u;
            let dw2 = (lambda * (lambda * lambda - 1.0)).abs() * delta / 3.0 + 8.5 * u * l;
            let tol = sum * norm(&q1)
                + dw2 * (theta + (e1 + e2) / 2.0)
                + u * (w1.abs() + w2.abs() + 1.0)
                + 2.0 * EPS64 * (w1.abs() + w2.abs());
            Some(Compared::new(dist(&out, &want), tol, &out, &want))
        },
    }
}
