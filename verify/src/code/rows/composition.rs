//! Row 1 of the table, composition: identity, from_axis_angle and from_rotation_vector against
//! their definitions.

use proptest::prelude::*;
use std::f64::consts::PI;

use crate::code::api::{round3, store_exact, Api, Q, V};
use crate::code::error_model::{dist, exactly, norm, Compared, EPS64, U64};
use crate::code::inputs::{pairs, scalars_s, unit_one};
use crate::code::runner::{Def, Suite};
use crate::code::strategies::{hard_vec, scalar, unit_vec};

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(identity_exactly::<A>());
    s.add(axis_angle_reference::<A>());
    s.add(rotation_vector_reference::<A>());
}

/// identity() is (1, 0) in storage order, and mul(identity(), q) = q exactly: 1·c and 0·c are
/// exact, and so is adding a zero (up to the sign of a zero component).
fn identity_exactly<A: Api>() -> Def<(Q,)> {
    Def {
        id: "identity_exactly",
        accuracy: true,
        row: 1,
        name: "identity",
        claim: "identity() is (1, 0) in storage order, and mul(identity(), q) = q exactly, \
                unit q",
        params: &["q"],
        inputs: unit_one::<A>,
        eval: |&(q,)| {
            let one = A::identity();
            let got: Vec<f64> = one.iter().chain(&A::mul(one, q)).copied().collect();
            let want: Vec<f64> = store_exact::<A>([1.0, 0.0, 0.0, 0.0])
                .iter()
                .chain(&q)
                .copied()
                .collect();
            Some(exactly(&got, &want))
        },
    }
}

/// from_axis_angle(axis, θ) = (cos(θ/2), axis sin(θ/2)) against the same in f64: θ/2 is exact;
/// cos and sin ≤ 1 ulp (2u) each, the products by the axis u more, so ≤ √((2u)² + (3u)²) <
/// 3.7u (|axis| = 1 + O(u)); the f64 reference the same with ε₆₄ (its cos and sin for f64 T
/// are the very calls of the code, so there it agrees exactly).
fn axis_angle_reference<A: Api>() -> Def<(V, f64)> {
    Def {
        id: "axis_angle_reference",
        accuracy: true,
        row: 1,
        name: "from_axis_angle",
        claim: "from_axis_angle(axis, θ) = (cos(θ/2), axis sin(θ/2)) (f64), unit axis; \
                tol 3.7u + 2ε₆₄",
        params: &["axis", "angle"],
        inputs: || {
            let axes: Vec<V> = [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.6, -0.8]]
                .into_iter()
                .map(round3::<A>)
                .collect();
            let angles = scalars_s::<A>(&[0.0, PI, 2.0 * PI, -PI, 1e-9, 1e6]);
            let random = (unit_vec(), scalar(-20.0, 20.0, vec![0.0, PI, 1e-9]))
                .prop_map(|(a, t)| (round3::<A>(a), A::round(t)))
                .boxed();
            (pairs(&axes, &angles), random)
        },
        eval: |&(axis, angle)| {
            let h = angle / 2.0;
            let (sn, c) = h.sin_cos();
            let want = store_exact::<A>([c, axis[0] * sn, axis[1] * sn, axis[2] * sn]);
            let got = A::from_axis_angle(axis, angle);
            let err = dist(&got, &want);
            let tol = 3.7 * A::EPS / 2.0 + 2.0 * EPS64;
            Some(Compared::new(err, tol, &got, &want))
        },
    }
}

/// from_rotation_vector(phi) = (cos(|phi|/2), sin(|phi|/2) phi/|phi|) against the same in f64
/// ((1, phi/2) at phi = 0), distance relative to 1 (both sides are unit).
///
/// With u = ε/2 of T. For |phi| ≤ 2 the code sums series in u = |phi|²/4: |phi|² is a sum of
/// three squares, relative error γ(3), which moves cos √u by at most γ(3)/2 and sinc √u by at
/// most γ(3)/6; cos_of_root is within 0.75 ulp of cos √u (≤ 0.75ε absolute, the value ≤ 1),
/// sinc_of_root within 1.1 ulp of sinc √u ≥ 0.84 (≤ 2.7u relative), and the product by phi
/// rounds once more: the scalar part is within 3u, the vector part (of norm ≤ 1) within 4.3u.
/// For |phi| > 2, n = √|phi|² has relative error 2.5u, so the half angle h = n/2 is off by
/// 2.5u·h; cos and sin add 1 ulp (2u) each; sin(h)/n is divided by n (2.5u + u) and multiplied
/// by phi (u): the scalar part within (2 + 1.25|phi|)u, the vector part within (6.5 + 1.25|phi|)u.
/// Both parts together: within √2 (6.5 + 1.25|phi|)u ≤ (9.2 + 1.8|phi|)u, which covers the first
/// arm too. The f64 reference follows the second arm's steps in f64: the same bound in u₆₄.
fn rotation_vector_reference<A: Api>() -> Def<(V,)> {
    Def {
        id: "rotation_vector_reference",
        accuracy: true,
        row: 1,
        name: "from_rotation_vector",
        claim: "from_rotation_vector(phi) = (cos(|phi|/2), sin(|phi|/2) phi/|phi|) (f64), \
                |phi| up to 20 and tiny; tol (9.2 + 1.8|phi|)(u + u₆₄)",
        params: &["phi"],
        inputs: || {
            let mut hard: Vec<(V,)> = hard_vec()
                .into_iter()
                .filter(|v| norm(v) <= 20.0)
                .map(|v| (round3::<A>(v),))
                .collect();
            let tiny = [1e-30, -2e-30, 1e-31];
            hard.extend(
                [[PI, 0.0, 0.0], [0.0, 2.0 * PI, 0.0], [2.0, 0.0, 0.0], tiny]
                    .map(|v| (round3::<A>(v),)),
            );
            let random = (unit_vec(), scalar(-20.0, 20.0, vec![0.0, 2.0, PI, 1e-9]))
                .prop_map(|(a, t)| (round3::<A>(a.map(|x| x * t)),))
                .boxed();
            (hard, random)
        },
        eval: |&(phi,)| {
            let n = norm(&phi);
            let (sn, c) = (n / 2.0).sin_cos();
            let k = if n > 0.0 { sn / n } else { 0.5 };
            let want = store_exact::<A>([c, k * phi[0], k * phi[1], k * phi[2]]);
            let got = A::from_rotation_vector(phi);
            let tol = (9.2 + 1.8 * n) * (A::EPS / 2.0 + U64);
            Some(Compared::new(dist(&got, &want), tol, &got, &want))
        },
    }
}
