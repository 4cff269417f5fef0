//! Strategies for the inputs, in mathematical order `[s, x, y, z]` and in `f64`; the checks
//! round and store them for each module.

use super::api::{Q, V};
use super::error_model::norm;
use proptest::array::{uniform3, uniform4};
use proptest::prelude::*;
use proptest::sample::select;
use proptest::strategy::BoxedStrategy;
use std::f64::consts::FRAC_1_SQRT_2;

fn normalized<const N: usize>(v: [f64; N], fallback: [f64; N]) -> [f64; N] {
    let n = norm(&v);
    if n < 1e-6 {
        fallback
    } else {
        v.map(|x| x / n)
    }
}

fn axis_angle(a: V, angle: f64) -> Q {
    let (s, c) = (angle / 2.0).sin_cos();
    [c, a[0] * s, a[1] * s, a[2] * s]
}

/// The unit quaternions every check tries first: the identity and its negative, the
/// half turns about the axes and about a skew axis, near-identity and near-half-turn
/// rotations, and ordinary ones.
pub fn hard_unit() -> Vec<Q> {
    let h = FRAC_1_SQRT_2;
    let near = 1e-7f64;
    vec![
        [1.0, 0.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.0, 0.0, 0.6, 0.8],
        [h, 0.0, 0.0, -h],
        axis_angle([1.0, 0.0, 0.0], 1e-9),
        axis_angle([0.0, 0.6, -0.8], 1e-4),
        [
            near,
            (1.0 - near * near).sqrt() * 0.6,
            0.0,
            (1.0 - near * near).sqrt() * 0.8,
        ],
        [-near, 0.0, (1.0 - near * near).sqrt(), 0.0],
        [-0.5, 0.5, -0.5, 0.5],
        [0.5, 0.5, 0.5, 0.5],
    ]
}

/// The hard unit quaternions and non-unit ones: scaled, with v = 0 and s > 0 or s < 0 (the
/// special branches of pow and log), tiny and large.
pub fn hard_nonzero() -> Vec<Q> {
    let mut v = hard_unit();
    v.extend([
        [2.0, 0.0, 0.0, 0.0],
        [-2.0, 0.0, 0.0, 0.0],
        [0.5, 0.0, 0.0, 0.0],
        [0.5, -1.0, 2.0, 0.25],
        [0.0, 0.0, 3.0, 0.0],
        [1e-3, 0.0, -1e-3, 0.0],
        [-1e-3 * 0.6, 0.0, 0.0, 1e-3 * 0.8],
        [-7.0, 1e-6, 0.0, 0.0],
        [100.0, -200.0, 50.0, 300.0],
    ]);
    v
}

/// Angular velocities and rotated points: zero, tiny, unit, large.
pub fn hard_vec() -> Vec<V> {
    vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1e-9, 0.0, 0.0],
        [0.0, 2.0, -1.0],
        [0.0, 0.0, 1e3],
        [3.0, -4.0, 12.0],
    ]
}

/// A unit 3-vector: random directions and the coordinate axes.
pub fn unit_vec() -> BoxedStrategy<V> {
    prop_oneof![
        4 => uniform3(-1.0f64..1.0).prop_map(|v| normalized(v, [0.0, 0.0, 1.0])),
        1 => (0usize..6).prop_map(|i| {
            let mut v = [0.0; 3];
            v[i % 3] = if i < 3 { 1.0 } else { -1.0 };
            v
        }),
    ]
    .boxed()
}

/// A unit quaternion: random rotations, rotations by 10⁻¹²..10⁻¹ (near the identity), by
/// π - 10⁻¹²..π - 10⁻¹ (near a half turn: s tiny), exact half turns (s = 0), the hard
/// cases; each with either sign.
pub fn unit_quat() -> BoxedStrategy<Q> {
    let random = uniform4(-1.0f64..1.0).prop_map(|q| normalized(q, [1.0, 0.0, 0.0, 0.0]));
    let near_identity =
        (unit_vec(), -12.0f64..-1.0).prop_map(|(a, e)| axis_angle(a, 10f64.powf(e)));
    let near_half = (unit_vec(), -12.0f64..-1.0).prop_map(|(a, e)| {
        let (s, c) = (10f64.powf(e) / 2.0).sin_cos();
        [s, a[0] * c, a[1] * c, a[2] * c]
    });
    let half = unit_vec().prop_map(|a| [0.0, a[0], a[1], a[2]]);
    (
        prop_oneof![
            4 => random,
            1 => near_identity,
            1 => near_half,
            1 => half,
            1 => select(hard_unit()),
        ],
        any::<bool>(),
    )
        .prop_map(|(q, negate)| if negate { q.map(|x| -x) } else { q })
        .boxed()
}

/// A nonzero quaternion of magnitude 10^-max_exp..10^max_exp: unit ones scaled, raw
/// random ones, and real ones (v = 0) of either sign.
pub fn nonzero_quat(max_exp: f64) -> BoxedStrategy<Q> {
    prop_oneof![
        2 => unit_quat(),
        2 => (unit_quat(), -max_exp..max_exp)
            .prop_map(|(q, e)| q.map(|x| x * 10f64.powf(e))),
        1 => uniform4(-2.0f64..2.0).prop_map(|q| {
            if norm(&q) < 1e-3 { [1.0, 0.0, 0.0, 0.0] } else { q }
        }),
        1 => (-max_exp..max_exp, any::<bool>()).prop_map(|(e, negative)| {
            [if negative { -1.0 } else { 1.0 } * 10f64.powf(e), 0.0, 0.0, 0.0]
        }),
    ]
    .boxed()
}

/// A vector of magnitude 10^lo..10^hi, or zero.
pub fn vec3(lo: f64, hi: f64) -> BoxedStrategy<V> {
    prop_oneof![
        6 => (unit_vec(), lo..hi).prop_map(|(a, e)| a.map(|x| x * 10f64.powf(e))),
        1 => Just([0.0; 3]),
    ]
    .boxed()
}

/// A scalar uniform in [lo, hi), or one of `special`.
pub fn scalar(lo: f64, hi: f64, special: Vec<f64>) -> BoxedStrategy<f64> {
    prop_oneof![4 => lo..hi, 1 => select(special)].boxed()
}

/// A time step of any size: ±10⁻¹⁰..10⁶, uniform in [-3, 4), or 0, ±1, ½.
pub fn any_step() -> BoxedStrategy<f64> {
    prop_oneof![
        2 => (-10.0f64..6.0, any::<bool>())
            .prop_map(|(e, negative)| if negative { -1.0 } else { 1.0 } * 10f64.powf(e)),
        2 => -3.0f64..4.0,
        1 => select(vec![0.0, 1.0, -1.0, 0.5]),
    ]
    .boxed()
}

/// λ for slerp, extrapolating on both sides: uniform in [-3, 4), or 0, 1, ½, -1, 2.
pub fn lambda() -> BoxedStrategy<f64> {
    scalar(-3.0, 4.0, vec![0.0, 1.0, 0.5, -1.0, 2.0])
}

/// A partner q2 for q1: unrelated, near q1, near -q1, exactly ±q1, or at right angles.
pub fn partner(q1: Q) -> BoxedStrategy<Q> {
    let nudged = move |q: Q, sign: f64| {
        let m = mul(q1, q);
        m.map(|x| sign * x)
    };
    prop_oneof![
        3 => unit_quat(),
        1 => (unit_vec(), -12.0f64..-1.0)
            .prop_map(move |(a, e)| nudged(axis_angle(a, 10f64.powf(e)), 1.0)),
        1 => (unit_vec(), -12.0f64..-1.0)
            .prop_map(move |(a, e)| nudged(axis_angle(a, 10f64.powf(e)), -1.0)),
        1 => any::<bool>().prop_map(move |n| if n { q1.map(|x| -x) } else { q1 }),
        1 => unit_vec().prop_map(move |a| nudged([0.0, a[0], a[1], a[2]], 1.0)),
    ]
    .boxed()
}

/// A pair (q1, q2) of unit quaternions, q2 from [`partner`].
pub fn unit_pair() -> BoxedStrategy<(Q, Q)> {
    unit_quat()
        .prop_flat_map(|q1| (Just(q1), partner(q1)))
        .boxed()
}

fn mul(a: Q, b: Q) -> Q {
    let [s0, x0, y0, z0] = a;
    let [s1, x1, y1, z1] = b;
    [
        s0 * s1 - x0 * x1 - y0 * y1 - z0 * z1,
        s0 * x1 + x0 * s1 + y0 * z1 - z0 * y1,
        s0 * y1 + y0 * s1 + z0 * x1 - x0 * z1,
        s0 * z1 + z0 * s1 + x0 * y1 - y0 * x1,
    ]
}
