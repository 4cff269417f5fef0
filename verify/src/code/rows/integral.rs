//! Row 14 of the table, the integral: integrate's norm and derivative, and the bounds of the
//! rotation factor that step (row 12) shares.

use crate::code::api::{store_exact, Api, Q, V};
use crate::code::error_model::{dd, dist, gamma, norm, norm_minus, sumsq, Compared, EPS64, U64};
use crate::code::inputs::{fd_inputs, motion_inputs, rotation_motion_inputs};
use crate::code::reference::{hamilton_dd, math_dd, DD_REFERENCE_ERROR};
use crate::code::runner::{Def, Suite};

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(integrate_norm::<A>());
    s.add(integrate_reference::<A>());
    s.add(integrate_derivative::<A>());
}

/// exp(t/2 Ω(ω)) q0 = (cos x, sin x ω/|ω|) ⊗ q0 with x = |ω||t|/2, the factor in f64 and the
/// product in double-double ([`hamilton_dd`]), in A's storage order.
pub(super) fn motion_reference<A: Api>(q0: &Q, omega: &V, t: f64) -> Q {
    let n = norm(omega);
    let x = 0.5 * n * t.abs();
    let (sn, c) = x.sin_cos();
    let k = if n > 0.0 { t.signum() * sn / n } else { 0.0 };
    let r = [dd(c), dd(k * omega[0]), dd(k * omega[1]), dd(k * omega[2])];
    let p = hamilton_dd(r, math_dd::<A>(q0));
    store_exact::<A>(std::array::from_fn(|i| p[i].value()))
}

/// The error of [`motion_reference`] relative to |q0|: |ω| is within 1.5u₆₄ (the double-double
/// sum of squares rounded, then its square root), so the half angle x = (½|ω|)|t| within
/// 2.5u₆₄ x; cos and sin add 1 ulp (2u₆₄) each, the direction ω/|ω| 3.5u₆₄ (|ω|, the quotient
/// and the product): the factor is within √2 (5.5 + 2.5x)u₆₄ ≤ (8 + 3.6x)u₆₄ of r(x), and the
/// product adds [`DD_REFERENCE_ERROR`].
pub(super) fn motion_reference_error(x: f64) -> f64 {
    (8.0 + 3.6 * x) * U64 + DD_REFERENCE_ERROR
}

/// integrate's error relative to |q0| at the half angle x = |ω||t|/2: the factor is within R
/// of r(x̂) ([`rotation_factor_deviation`]), x̂ within ρx of x ([`half_angle_relative_error`]),
/// and the product adds 2γ(4)(1 + R) ([`integrate_norm`]).
pub(super) fn integrate_error(x: f64, eps: f64) -> f64 {
    let r = rotation_factor_deviation(eps);
    r + half_angle_relative_error(eps) * x + 2.0 * gamma(4.0, eps) * (1.0 + r)
}

/// integrate(q0, ω, t) = exp(t/2 Ω(ω)) q0 against [`motion_reference`], distance relative to
/// |q0|, |ωt| up to 20: within [`integrate_error`] and the reference's own error.
fn integrate_reference<A: Api>() -> Def<(Q, V, f64)> {
    Def {
        id: "integrate_reference",
        accuracy: true,
        row: 14,
        name: "integrate",
        claim: "integrate(q0, ω, t) = (cos x, sin x ω/|ω|) ⊗ q0, x = |ωt|/2 (f64 factor, \
                double-double product), relative to |q0|, |ωt| up to 20; \
                tol 8.5u + 5.5u·x + 2γ(4) + (8 + 3.6x)u₆₄ + 2ε₆₄",
        params: &["q0", "omega", "t"],
        inputs: rotation_motion_inputs::<A>,
        eval: |&(q0, omega, t)| {
            let want = motion_reference::<A>(&q0, &omega, t);
            let got = A::integrate(q0, omega, t);
            let x = 0.5 * norm(&omega) * t.abs();
            let tol = integrate_error(x, A::EPS) + motion_reference_error(x);
            Some(Compared::new(
                dist(&got, &want) / norm(&q0),
                tol,
                &got,
                &want,
            ))
        },
    }
}

/// The bound on ||r| - 1| for the rotation factor r = (cos x, sin(x) ẑ) that integrate builds,
/// x = ½ h |ω|, and on |r̂ - r(x̂)|.
///
/// x is computed as 0.5·n̂·h with n̂ = sqrt(Σω²): relative error ρ ≤ γ(3)/2 + 2u = 3.5u
/// ([`half_angle_relative_error`]). cos x̂ to 2u; the vector part sin(x̂)·û with û = ω/n̂ (the
/// spec's `unit_or_zero`, the same n̂) to σ ≤ 2u (sin) + u (the product) + u (the quotient) +
/// 2.5u (n̂ = |ω|(1 + 2.5u): γ(3)/2 and the square root's u), that is 6.5u; where ω is scaled by
/// its largest component first (`length_scaled`, for |ω|² outside the safe range), n̂ is within
/// 4.5u (the three quotients by m, γ(3)/2, the square root and the product by m) and σ within
/// 8.5u. So |r̂|² = cos² x̂ (1 + 2u)² + sin² x̂ (1 + σ)² is within 2·8.5u of 1, whatever the size
/// of x, and r̂ within 8.5u of r(x̂) in norm and direction (each û component's own quotient
/// rounding is in the u above). At ω = 0 the vector part is 0 exactly (sin x̂ times 0/(0 + 1)).
pub(super) fn rotation_factor_deviation(eps: f64) -> f64 {
    8.5 * eps / 2.0
}

/// The relative error of the computed half angle x = ½ h|ω|: 3.5u where |ω|² is in the safe
/// range (n̂ to 2.5u, the product by h u); 5.5u where ω is scaled first (n̂ to 4.5u,
/// [`rotation_factor_deviation`]). 5.5u covers both.
pub(super) fn half_angle_relative_error(eps: f64) -> f64 {
    5.5 * eps / 2.0
}

/// |integrate(q0, ω, t)| = |q0|: integrate is the Hamilton product r ⊗ q0 with
/// r = (cos x, (t/2) sinc(x) ω), the matrix cos x + (t/2) sinc(x) Ω(ω) applied as the spec's
/// `mul`: each component a sum of 4 products with ≤ 3 roundings per term, within the γ(4) of
/// [`mul_norm`](super::multiplication::mul_norm).
fn integrate_norm<A: Api>() -> Def<(Q, V, f64)> {
    Def {
        id: "integrate_norm",
        accuracy: false,
        row: 14,
        name: "integrate",
        claim: "|integrate(q0, ω, t)| = |q0|, ω t from 0 to 1e9; tol 8.5u + 2γ(4)(1 + 8.5u)",
        params: &["q0", "omega", "t"],
        inputs: motion_inputs::<A>,
        eval: |&(q, omega, t)| {
            let out = A::integrate(q, omega, t);
            let nq = norm(&q);
            let err = norm_minus(&out, sumsq(&q)).abs() / nq;
            let r = rotation_factor_deviation(A::EPS);
            let tol = r + 2.0 * gamma(4.0, A::EPS) * (1.0 + r);
            Some(Compared::new(err, tol, &[norm(&out)], &[nq]))
        },
    }
}

/// Central finite difference of f(q0, ω, ·) at t against derivative(f(q0, ω, t), ω).
///
/// The exact q(τ) = exp(τΩ/2) q0 has |q⁽ᵏ⁾| = wᵏ|q0| with w = |ω|/2 (Ω² = -|ω|²). All the
/// terms below are relative to |q0|:
/// - truncation of the central difference with half-width hh: hh² |q'''|/6 = hh² w³/6;
/// - evaluation error of f at τ, E(τ): the factor r is off by ρ x in angle (ρ = 3.5u,
///   x = w|τ|) and by a constant E₀, the caller's `constant`: for integrate R = 8.5u in norm
///   and direction, and the product adds 2γ(4)(1 + R) ([`integrate_derivative`]); for step 16u,
///   and the last stage adds step_rounding(2 + 16u) (`step_derivative` in row 12);
/// - the difference quotient turns the two evaluation errors into (E(τ₊) + E(τ₋))/(2 hh);
///   τ± are the T values nearest t ± h and the quotient divides by their actual difference;
/// - the derivative side: derivative is w-Lipschitz (|½(0, ω) ⊗ Δq| = w|Δq|), so the error
///   of the evaluated point gives w E(t), and its own rounding ≤ 2γ(3) w (1 + R);
/// - the f64 subtraction and division of the quotient: ≤ 2 ε₆₄ w.
///
/// Step: the error E/h + h² w³/6 is least at h = cbrt(3E/w³); for w < 1 the truncation is
/// smaller still, so h = cbrt(3 E(t)) / max(w, 1), of the order cbrt(ε) as it should be.
pub(super) fn finite_difference<A: Api>(
    (q0, omega, t): (Q, V, f64),
    f: fn(Q, V, f64) -> Q,
    constant: f64,
) -> Option<Compared> {
    let eps = A::EPS;
    let w = norm(&omega) / 2.0;
    let r = rotation_factor_deviation(eps);
    let rho = half_angle_relative_error(eps);
    let e_eval = |tau: f64| constant + rho * w * tau.abs();
    let h = (3.0 * e_eval(t)).cbrt() / w.max(1.0);
    let (tp, tm) = (A::round(t + h), A::round(t - h));
    let hh = (tp - tm) / 2.0;
    if hh <= 0.0 {
        return None;
    }
    let (qp, qm) = (f(q0, omega, tp), f(q0, omega, tm));
    let fd: Q = std::array::from_fn(|i| (qp[i] - qm[i]) / (tp - tm));
    let d = A::derivative(f(q0, omega, t), omega);
    let err = dist(&fd, &d) / norm(&q0);
    let tol = hh * hh * w * w * w / 6.0
        + (e_eval(tp) + e_eval(tm)) / (2.0 * hh)
        + w * e_eval(t)
        + 2.0 * gamma(3.0, eps) * w * (1.0 + r)
        + 2.0 * EPS64 * w;
    // Where the tolerance is not well below the derivative's own size w|q0|, the difference
    // quotient cannot tell the derivative from 0 (f32 with |ω| below about 1e-4): such a case
    // shows nothing and counts as undefined. At ω = 0 the case still shows that f does not move.
    if w > 0.0 && tol >= 0.5 * w {
        return None;
    }
    Some(Compared::new(err, tol, &fd, &d))
}

/// integrate's derivative by [`finite_difference`], with E₀ = R + 2γ(4)(1 + R), R =
/// [`rotation_factor_deviation`].
fn integrate_derivative<A: Api>() -> Def<(Q, V, f64)> {
    Def {
        id: "integrate_derivative",
        accuracy: false,
        row: 14,
        name: "integrate",
        claim:
            "central difference of integrate(q0, ω, ·) at t = derivative(integrate(q0, ω, t), ω), \
                h = cbrt(3E)/max(w, 1); tol h²w³/6 + (E₊ + E₋)/2h + wE + 2γ(3)w + 2ε₆₄w, \
                E = 8.5u + 2γ(4) + 3.5u·w|t|, w = |ω|/2",
        params: &["q0", "omega", "t"],
        inputs: fd_inputs::<A>,
        eval: |&args| {
            let r = rotation_factor_deviation(A::EPS);
            let constant = r + 2.0 * gamma(4.0, A::EPS) * (1.0 + r);
            finite_difference::<A>(args, A::integrate, constant)
        },
    }
}
