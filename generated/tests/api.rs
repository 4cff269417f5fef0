//! Every function of the public API (the crate-level rustdoc of `quatspec` lists them by table
//! row) exists with its exact signature in all four modules. This file fails to compile when one
//! is missing or re-signed.

macro_rules! check_api {
    ($m:path, $t:ty) => {{
        use $m as m;
        type Q = [$t; 4];
        type V = [$t; 3];
        type M3 = [[$t; 3]; 3];
        type M4 = [[$t; 4]; 4];
        let _: fn() -> Q = m::identity;
        let _: fn(V, $t) -> Q = m::from_axis_angle;
        let _: fn(V) -> Q = m::from_rotation_vector;
        let _: fn(Q) -> $t = m::norm;
        let _: fn(Q) -> $t = m::norm_squared;
        let _: fn(Q) -> Q = m::normalize;
        let _: fn(Q) -> Option<Q> = m::try_normalize;
        let _: fn(Q) -> Q = m::conjugate;
        let _: fn(Q) -> Q = m::inverse;
        let _: fn(Q) -> Q = m::unit_inverse;
        let _: fn(Q) -> Option<Q> = m::try_inverse;
        let _: fn(Q, Q) -> $t = m::dot;
        let _: fn(Q, Q) -> Q = m::cross;
        let _: fn(Q, Q) -> Q = m::mul;
        let _: fn(Q) -> M4 = m::left_matrix;
        let _: fn(Q) -> M4 = m::right_matrix;
        let _: fn(Q, V) -> V = m::rotate;
        let _: fn(Q, V) -> V = m::rotate_inverse;
        let _: fn(Q) -> M3 = m::to_rotation_matrix;
        let _: fn(M3) -> Q = m::from_rotation_matrix;
        let _: fn(M3) -> Option<Q> = m::try_from_rotation_matrix;
        let _: fn(Q, V) -> Q = m::derivative;
        let _: fn(V) -> M4 = m::omega_matrix;
        let _: fn(Q, Q) -> V = m::angular_velocity;
        let _: fn(Q, V, $t) -> Q = m::step;
        let _: fn(Q, $t) -> Q = m::pow;
        let _: fn(Q) -> Q = m::exp;
        let _: fn(Q) -> Q = m::log;
        let _: fn(Q) -> V = m::to_rotation_vector;
        let _: fn(Q, Q, $t) -> Q = m::slerp;
        let _: fn(Q, Q, $t) -> Q = m::slerp_shortest;
        let _: fn(Q, V, $t) -> Q = m::integrate;
    }};
}

#[test]
fn every_module_has_the_whole_api() {
    check_api!(quatspec::sv::f64, f64);
    check_api!(quatspec::sv::f32, f32);
    check_api!(quatspec::vs::f64, f64);
    check_api!(quatspec::vs::f32, f32);
}

#[test]
fn identity_is_stored_in_layout_order() {
    assert_eq!(quatspec::sv::f64::identity(), [1.0, 0.0, 0.0, 0.0]);
    assert_eq!(quatspec::vs::f64::identity(), [0.0, 0.0, 0.0, 1.0]);
    assert_eq!(quatspec::sv::f32::identity(), [1.0, 0.0, 0.0, 0.0]);
    assert_eq!(quatspec::vs::f32::identity(), [0.0, 0.0, 0.0, 1.0]);
}
