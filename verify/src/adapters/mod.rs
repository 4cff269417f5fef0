//! The peer libraries behind [`crate::code::Api`]: glam's `Quat` and `DQuat`, and
//! nalgebra's `UnitQuaternion<f32>` and `<f64>`, each function mapped to the library's own
//! function of the same meaning, and the audit of an implementation by name (`--impl NAME`).

mod glam;
mod nalgebra;

pub use self::glam::{GlamF32, GlamF64};
pub use self::nalgebra::{NalgebraF32, NalgebraF64};

use crate::code::{self, Api};
use crate::jacobians;
use crate::{Check, Options};

/// The implementations `--impl` audits, by the name it takes.
pub const NAMES: [&str; 4] = ["glam-f32", "glam-f64", "nalgebra-f32", "nalgebra-f64"];

/// What the audit of one implementation found.
pub struct Audited {
    /// The implementation's name as the report gives it (`glam 0.34 Quat`, ...).
    pub name: &'static str,
    pub convention: crate::Convention,
    pub checks: Vec<Check>,
    /// The same checks of the generated module of the same layout and scalar type.
    pub ours: Vec<Check>,
}

/// The conventions probe, then every check of the code and of the functions with Jacobians,
/// on `A` and on the generated module of its layout and scalar type.
pub fn audit_impl<A: Api>(opts: &Options) -> Audited {
    use quatspec_core::report::Scalar;
    use quatspec_core::Layout;
    fn all<B: Api>(opts: &Options) -> Vec<Check> {
        let mut out = code::checks_of::<B>(opts);
        out.extend(jacobians::checks_for::<B>(opts));
        out
    }
    let ours = match (A::LAYOUT, A::SCALAR) {
        (Layout::Sv, Scalar::F32) => all::<code::SvF32>(opts),
        (Layout::Vs, Scalar::F32) => all::<code::VsF32>(opts),
        (Layout::Sv, _) => all::<code::SvF64>(opts),
        (Layout::Vs, _) => all::<code::VsF64>(opts),
    };
    Audited {
        name: A::NAME,
        convention: crate::convention::detect::<A>(),
        checks: all::<A>(opts),
        ours,
    }
}

/// The audit of the implementation `--impl` names, or `None` for a name it does not know.
pub fn audit_named(name: &str, opts: &Options) -> Option<Audited> {
    Some(match name {
        "glam-f32" => audit_impl::<GlamF32>(opts),
        "glam-f64" => audit_impl::<GlamF64>(opts),
        "nalgebra-f32" => audit_impl::<NalgebraF32>(opts),
        "nalgebra-f64" => audit_impl::<NalgebraF64>(opts),
        _ => return None,
    })
}
