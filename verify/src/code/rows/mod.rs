//! The checks of the generated code by row of the table: a file per row (row 14's interpolation
//! and integral apart), each with its checks defined beside their properties and registered
//! in the row's order.

mod composition;
mod cross_product;
mod derivative;
mod frame_motion;
mod from_rotation_matrix;
mod inner_product;
mod integral;
mod magnitude;
mod multiplication;
mod powers;
mod rotation;
mod rotation_matrix;
mod slerp;
mod step;
mod transformations;

pub(super) use frame_motion::angular_velocity_round_trip;
pub(super) use from_rotation_matrix::rotation_matrix_round_trip;
pub(super) use multiplication::mul_norm;
pub(super) use slerp::slerp_constant_rate;
pub(crate) use slerp::slerp_may_take_weights;

use super::api::Api;
use super::runner::Suite;

/// Every check of module A, row by row.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    composition::register(s);
    magnitude::register(s);
    transformations::register(s);
    inner_product::register(s);
    cross_product::register(s);
    multiplication::register(s);
    rotation::register(s);
    rotation_matrix::register(s);
    from_rotation_matrix::register(s);
    derivative::register(s);
    frame_motion::register(s);
    step::register(s);
    powers::register(s);
    integral::register(s);
    slerp::register(s);
}
