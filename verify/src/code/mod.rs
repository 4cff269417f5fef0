//! Numeric checks of the generated functions themselves: the four modules `sv::f64`, `sv::f32`,
//! `vs::f64` and `vs::f32` of the crate `quatspec`, called as compiled.
//!
//! Each check states a property of the mathematics (norm preservation, an identity between two
//! functions, a derivative, an inverse), evaluates both sides with the generated code on hard
//! cases and on random cases drawn with proptest from a deterministic seed, and compares them
//! against a tolerance derived from the scalar type's machine epsilon ε and the inputs. Where a
//! random case fails, proptest's shrinking (`ValueTree::simplify`/`complicate`) looks for a
//! simpler failing input, and the counterexample shows that one.
//!
//! The tolerances follow the error model of `code/error_model.rs`; the checks are defined in
//! `code/rows/`, a file per row of the table, each beside the derivation of its tolerance.

mod api;
mod error_model;
mod inputs;
mod reference;
mod rows;
mod runner;
pub mod strategies;

pub(crate) use api::{math, store};
pub use api::{Absent, Api, Module, SvF32, SvF64, VsF32, VsF64, M3, M4, Q, V};
pub use error_model::Compared;
pub(crate) use reference::rotation_matrix_of;

/// The functions an implementation left out that were called on this thread since the last
/// call (the record is cleared): the conventions probe reads it as the runner does.
pub fn take_missing_calls() -> Vec<&'static str> {
    api::take_missing()
}

use crate::{Check, Options};
use api::round3;
pub(crate) use rows::slerp_may_take_weights;
use rows::{
    angular_velocity_round_trip, mul_norm, rotation_matrix_round_trip, slerp_constant_rate,
};
use runner::Suite;

/// The numeric checks of the generated functions, for both layouts and both scalar types.
pub fn checks(opts: &Options) -> Vec<Check> {
    let mut out = Vec::new();
    out.extend(checks_of::<SvF64>(opts));
    out.extend(checks_of::<SvF32>(opts));
    out.extend(checks_of::<VsF64>(opts));
    out.extend(checks_of::<VsF32>(opts));
    out
}

/// The checks of one implementation of the API: a generated module, or (in the tests) a
/// deliberately wrong one, to show that the checks find what they should.
pub fn checks_of<A: Api>(opts: &Options) -> Vec<Check> {
    let mut suite = Suite::<A>::new();
    rows::register(&mut suite);
    suite.run(opts)
}

// ---------------------------------------------------------------------------------------------
// Single properties for property tests (inputs in mathematical order, rounded to the module's
// scalar type)

macro_rules! dispatch {
    ($module:expr, $f:ident, $args:expr) => {
        match $module {
            Module::SvF64 => $f::<SvF64>($args),
            Module::SvF32 => $f::<SvF32>($args),
            Module::VsF64 => $f::<VsF64>($args),
            Module::VsF32 => $f::<VsF32>($args),
        }
    };
}

fn mul_norm_math<A: Api>((a, b): (Q, Q)) -> Option<Compared> {
    (mul_norm::<A>().eval)(&(store::<A>(a), store::<A>(b)))
}

fn av_math<A: Api>((q, w): (Q, V)) -> Option<Compared> {
    (angular_velocity_round_trip::<A>().eval)(&(store::<A>(q), round3::<A>(w)))
}

fn rate_math<A: Api>((q1, q2, l1, l2): (Q, Q, f64, f64)) -> Option<Compared> {
    (slerp_constant_rate::<A>().eval)(&(store::<A>(q1), store::<A>(q2), A::round(l1), A::round(l2)))
}

fn round_trip_math<A: Api>(q: Q) -> Option<Compared> {
    (rotation_matrix_round_trip::<A>().eval)(&(store::<A>(q),))
}

/// |mul(a, b)| = |a||b| in one module.
pub fn mul_preserves_norm(module: Module, a: Q, b: Q) -> Option<Compared> {
    dispatch!(module, mul_norm_math, (a, b))
}

/// angular_velocity(q, derivative(q, ω)) = ω in one module.
pub fn angular_velocity_inverts_derivative(module: Module, q: Q, omega: V) -> Option<Compared> {
    dispatch!(module, av_math, (q, omega))
}

/// The constant angular rate of slerp in one module.
pub fn slerp_has_constant_rate(
    module: Module,
    q1: Q,
    q2: Q,
    lambda1: f64,
    lambda2: f64,
) -> Option<Compared> {
    dispatch!(module, rate_math, (q1, q2, lambda1, lambda2))
}

/// from_rotation_matrix(to_rotation_matrix(q)) = ±q in one module.
pub fn rotation_matrix_inverts(module: Module, q: Q) -> Option<Compared> {
    dispatch!(module, round_trip_math, q)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every check has an id of its own: its random cases are drawn from a seed derived from it.
    #[test]
    fn no_two_checks_share_an_id() {
        let mut suite = Suite::<SvF64>::new();
        rows::register(&mut suite);
        let ids = suite.ids();
        assert_eq!(ids.len(), 60);
        let mut seen = std::collections::BTreeSet::new();
        let shared: Vec<_> = ids.iter().filter(|id| !seen.insert(**id)).collect();
        assert!(shared.is_empty(), "ids used twice: {shared:?}");
    }
}
