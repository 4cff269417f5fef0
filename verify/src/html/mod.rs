//! The audit as one self-contained HTML page (`--html FILE`): every row of both layouts with
//! its formulas, checks and findings, and the plots, built from the audit's own [`Check`]s.
//!
//! - `sweeps.rs` computes the plots' data: each singular function's error against the
//!   distance to its singular point, the table's literal form beside it, and each public
//!   function's error distribution on the test vectors' inputs;
//! - `plots.rs` draws them as SVG with plotters;
//! - `math.rs` turns the LaTeX of CONVENTIONS.md into MathML;
//! - `page.rs` writes the HTML text.
//!
//! The page needs no network and no script, and it is the same on every run of the same
//! audit: its data come from fixed inputs, never from the time.

mod math;
mod page;
mod plots;
mod sweeps;

use quatspec_core::Spec;

use crate::adapters::Audited;
use crate::vectors::Precision;
use crate::Check;

/// A page and what it holds.
pub struct Page {
    pub html: String,
    /// SVG plots drawn.
    pub plots: usize,
    /// Formulas on the page, and those shown as LaTeX source since they could not be
    /// converted to MathML.
    pub formulas: usize,
    pub unrendered: usize,
}

/// The page of an audit: the project's `checks`, or, given `other` (an implementation's
/// audit, `--impl`), that implementation's checks beside the generated code's.
pub fn page(spec: &Spec, checks: &[Check], other: Option<&Audited>) -> String {
    build(spec, checks, other).html
}

/// [`page`] with its counts.
pub fn build(spec: &Spec, checks: &[Check], other: Option<&Audited>) -> Page {
    let sweeps = sweeps::sweeps();
    let distributions = sweeps::distributions();
    let r = page::render(&page::Parts {
        spec,
        checks,
        other,
        sweeps: &sweeps,
        distributions: &distributions,
    });
    Page {
        html: r.html,
        plots: r.plots,
        formulas: r.formulas,
        unrendered: r.unrendered,
    }
}

fn scalar_name(p: Precision) -> &'static str {
    match p {
        Precision::F64 => "f64",
        Precision::F32 => "f32",
    }
}
