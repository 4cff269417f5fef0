//! quatspec-verify: the audit of the spec and of the generated code.
//!
//! What runs:
//! - the layout proofs ([`layout_proofs`]): every `vs` expansion is the `sv` one permuted;
//! - every `#[equals(..)]` claim of the spec, proved exactly where a proof is conclusive and
//!   checked numerically in f64 on both layouts, on hard and random inputs; every
//!   implementation against the definition it implements, the same way; and every literal
//!   form `name_as_written` against the public `name` where the literal form is defined
//!   (`claims.rs`, `numeric.rs`);
//! - the generated functions themselves, in both layouts and both scalar types ([`code`]), and
//!   their Jacobians against central differences on the manifold ([`jacobians`]).
//!
//! Beside the audit, [`vectors`] writes the language-neutral test vectors of the API.
//!
//! A claim that depends on a literal entry is a statement of the table: where it is false, the
//! audit records a finding with the first counterexample and where it does hold. Any other
//! claim is a promise of the generated code: where it is false, the check fails.

pub mod adapters;
pub mod cases;
mod claims;
pub mod code;
pub mod conditions;
pub mod convention;
pub mod exact;
pub mod html;
pub mod jacobians;
pub mod junit;
mod layout_proofs;
mod numeric;
pub mod report;
mod seed;
pub mod vectors;

use quatspec_core::Spec;

pub use layout_proofs::layout_proofs;
pub use quatspec_core::report::{
    Check, Convention, Counterexample, Frame, Input, MatrixSide, Product, Report, Scalar, Sense,
    Status, Subject,
};

/// Options of an audit run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Random cases per check (after the hard cases).
    pub cases: usize,
    pub seed: u64,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            cases: quatspec_core::accuracy::CASES,
            seed: 0x5EED,
        }
    }
}

/// Runs every check: the layout proofs, the spec's claims, implementations and literal forms,
/// and the generated functions.
pub fn audit(spec: &Spec, opts: &Options) -> Vec<Check> {
    let mut out = spec_checks(spec, opts);
    out.extend(code::checks(opts));
    out.extend(jacobians::checks(opts));
    out
}

/// The checks of a spec on its own expansions: the layout proofs, then each entry's claims,
/// implementation and literal form. They need no generated code, so they run on any spec.
pub fn spec_checks(spec: &Spec, opts: &Options) -> Vec<Check> {
    let mut out = layout_proofs(spec);
    out.extend(claims::checks(spec, opts));
    out
}

/// The error between two results: the largest componentwise difference relative to
/// max(1, |a|, |b|); infinite where exactly one side is not finite.
pub fn error(a: &[f64], b: &[f64]) -> f64 {
    let mut worst = 0.0f64;
    for (x, y) in a.iter().zip(b) {
        if x.is_nan() && y.is_nan() {
            continue;
        }
        if !(x.is_finite() && y.is_finite()) {
            if x == y {
                continue;
            }
            return f64::INFINITY;
        }
        let scale = 1.0f64.max(x.abs()).max(y.abs());
        worst = worst.max((x - y).abs() / scale);
    }
    worst
}

/// Whether enough of a check's cases were defined (both sides evaluated) for its passing to
/// mean something: at least one, and at least a tenth of them. A check below that fails.
pub fn enough_defined(cases: usize, undefined: usize) -> bool {
    let defined = cases.saturating_sub(undefined);
    defined > 0 && defined * 10 >= cases
}

/// The claim, with a note where too few of its cases were defined (the reason it failed).
pub fn with_defined_note(claim: String, cases: usize, undefined: usize) -> String {
    if enough_defined(cases, undefined) {
        claim
    } else {
        let defined = cases.saturating_sub(undefined);
        format!("{claim} [too few cases defined: {defined} of {cases}]")
    }
}

/// Whether any check of the generated code failed.
pub fn any_failed(checks: &[Check]) -> bool {
    checks.iter().any(|c| c.status == Status::Failed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_check_needs_a_tenth_of_its_cases_defined() {
        assert!(!enough_defined(10, 10));
        assert!(!enough_defined(0, 0));
        assert!(!enough_defined(100, 91));
        assert!(enough_defined(100, 90));
        assert_eq!(with_defined_note("c".into(), 100, 90), "c");
        assert_eq!(
            with_defined_note("c".into(), 100, 95),
            "c [too few cases defined: 5 of 100]"
        );
    }
}
