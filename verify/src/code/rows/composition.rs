//! Row 1 of the table, composition: from_axis_angle against its definition.

use proptest::prelude::*;
use std::f64::consts::PI;

use crate::code::api::{round3, store_exact, Api, V};
use crate::code::error_model::{dist, Compared, EPS64};
use crate::code::inputs::{pairs, scalars_s};
use crate::code::runner::{Def, Suite};
use crate::code::strategies::{scalar, unit_vec};

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(axis_angle_reference::<A>());
}

/// from_axis_angle(axis, θ) = (cos(θ/2), axis sin(θ/2)) against the same in f64: θ/2 is exact;
/// cos and sin ≤ 1 ulp (2u) each, the products by the axis u more, so ≤ √((2u)² + (3u)²) <
/// 3.7u (|axis| = 1 + O(u)); the f64 reference the same with ε₆₄ (its cos and sin for f64 T
/// are the very calls of the code, so there it agrees exactly).
fn axis_angle_reference<A: Api>() -> Def<(V, f64)> {
    Def {
        id: "axis_angle_reference",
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
