//! Row 12 of the table, the quaternion step: its norm, its agreement with integrate, its
//! derivative.

use crate::code::api::{Api, Q, V};
use crate::code::error_model::{dist, gamma, max_abs_diff, norm, norm_minus, sumsq, Compared};
use crate::code::inputs::{fd_inputs, motion_inputs, rotation_motion_inputs};
use crate::code::runner::{Def, Suite};

use super::integral::{
    finite_difference, half_angle_relative_error, motion_reference, motion_reference_error,
    rotation_factor_deviation,
};

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(step_norm::<A>());
    s.add(step_equals_integrate::<A>());
    s.add(step_reference::<A>());
    s.add(step_derivative::<A>());
}

/// step computes the factor r̃ = (1 - â, v̂) from one sincos of the quarter angle ŷ = fl(¼|ω|h)
/// = x̂/2 (exactly half of integrate's x̂: the same rounding, scaled by a power of two):
/// â = 2 sin²ŷ = 1 - cos x̂ without cancellation and v̂ = 2 cos ŷ sin ŷ · û = sin x̂ · û with
/// û = ω/n̂ (integrate's, [`rotation_factor_deviation`]); and then q + (r̃ - 1) ⊗ q, never
/// forming 1 - â.
///
/// Its deviation from a unit factor: with A = 1 - cos x̂, â = A(1 + δa), |δa| ≤ 5u (sin's 2u
/// twice and the product), and K = |v̂|² = sin²x̂ (1 + δK), |δK| ≤ 2·11.5u = 23u (v̂'s
/// components: sin's and cos's 2u each, their product, the product by û: 6u, the doubling
/// exact; and |û| - 1 within 3.5u, 5.5u where ω is scaled first). Since (1 - A)² + sin²x̂ = 1 exactly,
/// |r̃|² - 1 = â² - 2â + K = -2A cos x̂ δa + sin²x̂ δK to first order, and sin²x̂ = A(2 - A) ≤ 2A:
/// ||r̃|² - 1| ≤ 56u A, so ||r̃| - 1| ≤ 28u A = 14u |r(x̂) - 1|² (|r - 1|² = 2A): at most
/// 14u m², m a bound on |r̃ - 1| ([`step_delta_bound`]), which is at most 56u (A ≤ 2).
fn step_factor_deviation(m: f64, eps: f64) -> f64 {
    14.0 * eps / 2.0 * (m * m).min(4.0)
}

/// A bound on |r̃ - 1| for step's factor at x = ½ h|ω| (exact): |r(x̂) - 1| = 2|sin(x̂/2)| ≤
/// 2|sin(x/2)| + ρx with the half angle's error ρ = 3.5u, at most 2; and |r̃ - r(x̂)| ≤ 16u
/// (the scalar part A δa ≤ 10u, the vector part sin x̂ · 11.5u ([`step_factor_deviation`]):
/// √(10² + 11.5²) < 16).
fn step_delta_bound(x: f64, eps: f64) -> f64 {
    let u = eps / 2.0;
    (2.0 * (x / 2.0).sin().abs() + half_angle_relative_error(eps) * x).min(2.0)
        + STEP_FACTOR_ERROR * u
}

/// |r̃ - r(x̂)| for step's factor, in units of u ([`step_delta_bound`]).
const STEP_FACTOR_ERROR: f64 = 16.0;

/// The rounding of step's last stage, relative to |q|: each component of (r̃ - 1) ⊗ q is a sum
/// of 4 products over a permutation with ≤ 3 roundings per term (γ(3) |r̃ - 1||q|, 2γ(3) m |q|
/// over 4 components), and adding it to q rounds once more (u |q + D|).
fn step_rounding(m: f64, eps: f64) -> f64 {
    2.0 * gamma(3.0, eps) * m + eps / 2.0 * (1.0 + step_factor_deviation(m, eps))
}

/// |step(q, ω, h)| = |q| (q any nonzero quaternion): ||r̃| - 1| ≤ 14u m² and the last
/// stage's rounding 2γ(3) m + u(1 + ...) ([`step_factor_deviation`], [`step_rounding`]).
fn step_norm<A: Api>() -> Def<(Q, V, f64)> {
    Def {
        id: "step_norm",
        accuracy: false,
        row: 12,
        name: "step",
        claim: "|step(q, ω, h)| = |q|, ω h from 0 to 1e9; tol 14u·m² + 2γ(3)m + u, \
                m = min(2, 2|sin(x/2)| + 3.5u·x) + 16u, x = h|ω|/2",
        params: &["q", "omega", "h"],
        inputs: motion_inputs::<A>,
        eval: |&(q, omega, h)| {
            let out = A::step(q, omega, h);
            let nq = norm(&q);
            let err = norm_minus(&out, sumsq(&q)).abs() / nq;
            let m = step_delta_bound(0.5 * h.abs() * norm(&omega), A::EPS);
            let tol = step_factor_deviation(m, A::EPS) + step_rounding(m, A::EPS);
            Some(Compared::new(err, tol, &[norm(&out)], &[nq]))
        },
    }
}

/// step(q, ω, h) = integrate(q, ω, h).
///
/// Both represent the same angle: step's quarter angle ŷ is exactly half of integrate's x̂
/// (the same length of ω, scaled by ¼ and ½), and both take the same û = ω/n̂. integrate
/// applies (ĉ, k) with ĉ = cos x̂ to 2u and k = sin x̂ · û to 3u (sin and the product), step
/// (1 - â, v̂) with â = (1 - cos x̂)(1 + 5u) and v̂ = sin x̂ · û to 6u
/// ([`step_factor_deviation`]): the scalar parts differ by ≤ 5u·2 + 2u = 12u, the vector parts
/// by ≤ 9u |û| (|û| within 5.5u of 1), so the factors by ≤ √(12² + 9²)u = 15u (to first
/// order; 15.1u with |û|), which moves a component by ≤ 15.1u|q|. Rounding per component:
/// integrate's products (as `mul`) ≤ γ(4)|r||q|; step's last stage ≤ γ(3) m |q| + u|q| (m from
/// [`step_delta_bound`]). Measured componentwise relative to |q|.
fn step_equals_integrate<A: Api>() -> Def<(Q, V, f64)> {
    Def {
        id: "step_equals_integrate",
        accuracy: false,
        row: 12,
        name: "step",
        claim: "step(q, ω, h) = integrate(q, ω, h), componentwise relative to |q|; \
                tol 15.1u + γ(4) + γ(3)m + u",
        params: &["q", "omega", "h"],
        inputs: motion_inputs::<A>,
        eval: |&(q, omega, h)| {
            let a = A::step(q, omega, h);
            let b = A::integrate(q, omega, h);
            let err = max_abs_diff(&a, &b) / norm(&q);
            let tol = step_integrate_tolerance(0.5 * h.abs() * norm(&omega), A::EPS);
            Some(Compared::new(err, tol, &a, &b))
        },
    }
}

/// The tolerance of [`step_equals_integrate`] at the half angle x, componentwise relative to |q|.
///
/// Where |hω| is in (2, 4], step takes its series arm (‖hω‖²/16 ≤ 1) and integrate its sincos
/// arm (‖hω‖²/4 > 1): the angles are then computed apart, step's from |hω|² (2.5u relative)
/// and integrate's from n̂ ([`half_angle_relative_error`]), so they differ by up to 8u·x
/// more. Elsewhere both arms take the same angle: step's quarter angle is exactly half of
/// integrate's (the series at |hω| ≤ 2, or n̂ beyond 4). The window is taken a little wider,
/// since which arm the code takes is decided on rounded values.
fn step_integrate_tolerance(x: f64, eps: f64) -> f64 {
    let u = eps / 2.0;
    let m = step_delta_bound(x, eps);
    let apart = if (0.95..=2.05).contains(&x) {
        8.0 * u * x
    } else {
        0.0
    };
    15.1 * u
        + apart
        + gamma(4.0, eps) * (1.0 + rotation_factor_deviation(eps))
        + gamma(3.0, eps) * m
        + u * (1.0 + step_factor_deviation(m, eps))
}

/// step(q, ω, h) = (cos x, sin x ω/|ω|) ⊗ q, x = |ωh|/2, against the reference of integrate
/// (row 14), distance relative to |q|, |ωh| up to 20: step's factor within
/// [`STEP_FACTOR_ERROR`]u of r(x̂), x̂ within ρx of x ([`half_angle_relative_error`]), and its
/// last stage's rounding [`step_rounding`] (the bound `step_derivative` takes for one
/// evaluation), with the reference's own error.
fn step_reference<A: Api>() -> Def<(Q, V, f64)> {
    Def {
        id: "step_reference",
        accuracy: true,
        row: 12,
        name: "step",
        claim: "step(q, ω, h) = (cos x, sin x ω/|ω|) ⊗ q, x = |ωh|/2 (f64 factor, \
                double-double product), relative to |q|, |ωh| up to 20; \
                tol 16u + 5.5u·x + 2γ(3)m + u + (8 + 3.6x)u₆₄ + 2ε₆₄",
        params: &["q", "omega", "h"],
        inputs: rotation_motion_inputs::<A>,
        eval: |&(q, omega, h)| {
            let want = motion_reference::<A>(&q, &omega, h);
            let got = A::step(q, omega, h);
            let x = 0.5 * norm(&omega) * h.abs();
            let u = A::EPS / 2.0;
            let m = step_delta_bound(x, A::EPS);
            let tol = STEP_FACTOR_ERROR * u
                + half_angle_relative_error(A::EPS) * x
                + step_rounding(m, A::EPS)
                + motion_reference_error(x);
            Some(Compared::new(
                dist(&got, &want) / norm(&q),
                tol,
                &got,
                &want,
            ))
        },
    }
}

/// step's derivative by [`finite_difference`], with E₀ = 16u + step_rounding(2 + 16u) (the
/// factor's error [`STEP_FACTOR_ERROR`] and the last stage's rounding at |r̃ - 1| ≤ 2 + 16u).
fn step_derivative<A: Api>() -> Def<(Q, V, f64)> {
    Def {
        id: "step_derivative",
        accuracy: false,
        row: 12,
        name: "step",
        claim: "central difference of step(q, ω, ·) at h = derivative(step(q, ω, h), ω), \
                the same step size and tolerance as for integrate, with \
                E = 16u + 2γ(3)(2 + 16u) + u + 3.5u·w|h|",
        params: &["q", "omega", "h"],
        inputs: fd_inputs::<A>,
        eval: |&args| {
            let u = A::EPS / 2.0;
            let constant =
                STEP_FACTOR_ERROR * u + step_rounding(2.0 + STEP_FACTOR_ERROR * u, A::EPS);
            finite_difference::<A>(args, A::step, constant)
        },
    }
}
