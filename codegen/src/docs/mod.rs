//! The documents, rendered from the model and the audit's types: `CONVENTIONS.md`, the
//! crate-level rustdoc of `quatspec` and the rustdoc of each generated function.
//!
//! The text depends only on the spec, the generator version, the committed measurements of the
//! audit (in the rustdoc) and the audit report if one is given: no paths, no dates, no hash-map
//! order. The committed `CONVENTIONS.md` is the rendering without an audit report, so that
//! anyone can reproduce it byte for byte.
//!
//! - [`conventions`] renders `CONVENTIONS.md` (`conventions.rs`), with the numeric examples of
//!   `evaluate.rs`, the LaTeX of [`latex`] and, given a report, each row's audit (`audit.rs`);
//! - [`crate_doc`] renders the crate-level doc of `quatspec` (`crate_doc.rs`);
//! - `rustdoc.rs` writes the rustdoc of each generated function and its [`legend`];
//! - `rules.rs` states the conventions both documents give, `markdown.rs` holds the Markdown
//!   pieces they share.

mod audit;
mod conventions;
mod crate_doc;
mod evaluate;
pub mod latex;
mod markdown;
mod rules;
mod rustdoc;

pub use audit::read_audit;
pub use conventions::conventions;
pub use crate_doc::crate_doc;
pub use rustdoc::legend;
pub(crate) use rustdoc::{checked_doc, function_doc, jacobians_doc, Target, TABLE_MODULE};

/// The command that regenerates the committed `CONVENTIONS.md`.
pub const DOC_COMMAND: &str =
    "cargo run -p quatspec-codegen --bin quatspec-gen -- doc --out CONVENTIONS.md";

/// The command that writes the audit report `doc --audit` reads.
pub const AUDIT_COMMAND: &str = "cargo run --release -p quatspec-verify -- --json FILE";
