//! quatspec-core: the quaternion spec, its typed model and its symbolic expansion.
//!
//! Pipeline: spec text -> [`parse`] (syn) -> [`check`] (signatures, types, limits) ->
//! [`model::Spec`] -> [`expand::expand_entry`] for a [`layout::Layout`] -> a hash-consed
//! [`graph::Graph`] of scalar expressions, one output per stored component.

pub mod accuracy;
pub mod check;
pub mod diff;
pub mod error;
pub mod eval;
pub mod expand;
pub mod graph;
pub mod hash;
pub mod layout;
pub mod model;
pub mod parse;
pub mod rational;
pub mod report;
pub mod sha256;
pub mod stack;
pub mod table;

pub use error::{Pos, SpecError};
pub use layout::Layout;
pub use model::{Entry, EntryKind, Spec, Type};

/// The project's spec, as the file name reported in errors and generated headers.
pub const SPEC_FILE: &str = "core/spec/quaternions.qspec";

/// The project's spec text.
pub const SPEC_SOURCE: &str = include_str!("../spec/quaternions.qspec");

/// Where the project's spec lies on this machine (for `rerun-if-changed`).
pub const SPEC_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/spec/quaternions.qspec");

/// The project's accuracy file, as named in documents: what the audit measured of each generated
/// function ([`accuracy`]).
pub const ACCURACY_FILE: &str = "core/spec/accuracy.json";

/// The project's accuracy file's text.
pub const ACCURACY_SOURCE: &str = include_str!("../spec/accuracy.json");

/// Parses and checks a spec, on a thread with room for its recursion ([`stack`]).
pub fn parse_spec(file: &str, source: &str) -> Result<Spec, SpecError> {
    stack::on_big_stack(|| {
        let items = parse::parse(file, source)?;
        check::check(file, source, &items)
    })
}

/// [`parse_spec`] of raw bytes, which must be UTF-8.
pub fn parse_spec_bytes(file: &str, bytes: &[u8]) -> Result<Spec, SpecError> {
    parse_spec(file, parse::text_of(file, bytes)?)
}

/// Parses the project's own spec.
pub fn project_spec() -> Result<Spec, SpecError> {
    parse_spec(SPEC_FILE, SPEC_SOURCE)
}
