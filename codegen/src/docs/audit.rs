//! The audit's report in the documents: reading it, and rendering each row's checks and
//! findings.

use std::fmt::Write;

use quatspec_core::model::Spec;
use quatspec_core::report::{Check, Report, Status};

use super::markdown::cell;
use super::AUDIT_COMMAND;
use crate::sha256_hex;

/// One check of the audit report.
#[derive(Clone, Debug, PartialEq)]
pub struct AuditCheck {
    pub row: u32,
    pub layout: String,
    pub scalar: String,
    /// The entry the check is about.
    pub name: String,
    pub claim: String,
    /// `proved`, `passed`, `failed` or `finding`.
    pub status: String,
    pub cases: u64,
    pub undefined: u64,
    pub max_error: String,
    pub tolerance: String,
    /// For a finding: where it is false and its first counterexample.
    pub finding: Option<AuditFinding>,
}

/// A finding of the audit: a statement of the table that is false, with a counterexample.
#[derive(Clone, Debug, PartialEq)]
pub struct AuditFinding {
    pub row: u32,
    pub layout: String,
    pub claim: String,
    pub false_on: String,
    /// `(name, values)` of the inputs, then `left` and `right`.
    pub counterexample: Vec<(String, String)>,
    /// Where the statement holds, as the audit found by restricting the inputs (empty where
    /// no restriction of its catalogue made it hold).
    pub holds_when: String,
}

/// The audit's JSON report (`quatspec-verify --json FILE`).
#[derive(Clone, Debug, PartialEq)]
pub struct Audit {
    pub spec_sha256: String,
    pub checks: Vec<AuditCheck>,
}

impl Audit {
    /// Reads the report ([`Report::from_json`]); an error names the line and column.
    pub fn parse(text: &str) -> Result<Audit, String> {
        let report = Report::from_json(text).map_err(|e| {
            format!("{e} (rerun `{AUDIT_COMMAND}` for a report this version reads)")
        })?;
        Ok(Audit {
            checks: report.checks.iter().map(AuditCheck::of).collect(),
            spec_sha256: report.spec_sha256,
        })
    }

    /// An error unless the report is of this spec.
    pub fn check_spec(&self, spec: &Spec) -> Result<(), String> {
        let hash = sha256_hex(spec.source.as_bytes());
        if self.spec_sha256 == hash {
            Ok(())
        } else {
            Err(format!(
                "the audit report is of a spec with sha256 {}, but {} has sha256 {hash}: rerun `{AUDIT_COMMAND}`",
                self.spec_sha256, spec.file
            ))
        }
    }
}

impl AuditCheck {
    /// A check of the report as the document shows it.
    fn of(c: &Check) -> AuditCheck {
        AuditCheck {
            row: c.row,
            layout: c.layout.name().into(),
            scalar: c.scalar.name().into(),
            name: c.name.clone(),
            claim: c.claim.clone(),
            status: c.status.name().into(),
            cases: c.cases as u64,
            undefined: c.undefined as u64,
            max_error: number(c.max_error),
            tolerance: number(c.tolerance),
            finding: (c.status == Status::Finding).then(|| AuditFinding::of(c)),
        }
    }
}

impl AuditFinding {
    /// A finding of the report as the document shows it.
    fn of(c: &Check) -> AuditFinding {
        let mut counterexample = Vec::new();
        if let Some(x) = &c.counterexample {
            counterexample.extend(x.inputs.iter().map(|i| (i.name.clone(), values(&i.values))));
            counterexample.push(("left".into(), values(&x.lhs)));
            counterexample.push(("right".into(), values(&x.rhs)));
        }
        AuditFinding {
            row: c.row,
            layout: c.layout.name().into(),
            claim: c.claim.clone(),
            false_on: format!("{} of {} cases", c.failures, c.cases),
            counterexample,
            holds_when: c.holds_when.clone().unwrap_or_default(),
        }
    }
}

/// A number of the report, short: `2.2e-16`, `0`, or `NaN`, `inf` and `-inf` as the report
/// spells them.
fn number(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        format!("{x:.1e}")
    }
}

/// A list of values of a counterexample, as `[1, 0, 0, 0]`.
fn values(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("[{}]", parts.join(", "))
}

/// The lines of row `row`'s audit: a table of its checks by claim and layout, then its
/// findings with their first counterexamples.
pub(super) fn row_lines(a: &Audit, row: u32) -> Vec<String> {
    let mut out = Vec::new();
    // Checks grouped by (entry, claim), in the report's order.
    let mut groups: Vec<((String, String), Vec<&AuditCheck>)> = Vec::new();
    for c in a.checks.iter().filter(|c| c.row == row) {
        let key = (c.name.clone(), c.claim.clone());
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(c),
            None => groups.push((key, vec![c])),
        }
    }
    if groups.is_empty() {
        out.push("The audit report has no checks for this row.".into());
        out.push(String::new());
        return out;
    }
    out.push("The audit:".into());
    out.push(String::new());
    out.push("| check | `sv` | `vs` |".into());
    out.push("|---|---|---|".into());
    let mut findings = Vec::new();
    for ((_, claim), checks) in &groups {
        let status = |layout: &str| -> String {
            let parts: Vec<String> = checks
                .iter()
                .filter(|c| c.layout == layout)
                .map(|c| status_text(c))
                .collect();
            if parts.is_empty() {
                "—".into()
            } else {
                parts.join("; ")
            }
        };
        out.push(format!(
            "| `{}` | {} | {} |",
            cell(claim),
            cell(&status("sv")),
            cell(&status("vs"))
        ));
        for c in checks {
            if let Some(f) = &c.finding {
                findings.push((c.scalar.clone(), f.clone()));
            }
        }
    }
    out.push(String::new());
    if !findings.is_empty() {
        out.push("Findings (statements of the table that are false), each with its first counterexample:".into());
        out.push(String::new());
        for (scalar, f) in findings {
            let inputs: Vec<String> = f
                .counterexample
                .iter()
                .filter(|(k, _)| k != "left" && k != "right")
                .map(|(k, v)| format!("`{k} = {v}`"))
                .collect();
            let side = |name: &str| {
                f.counterexample
                    .iter()
                    .find(|(k, _)| k == name)
                    .map(|(_, v)| v.clone())
                    .unwrap_or_default()
            };
            let on = if scalar == "exact" || f.false_on.is_empty() {
                String::new()
            } else {
                format!(", false on {}", f.false_on)
            };
            let holds = if f.holds_when.is_empty() {
                String::new()
            } else {
                format!(" It holds where {}.", f.holds_when)
            };
            out.push(format!(
                "- `{}` (`{}`, {scalar}{on}): at {}, the left side is `{}` and the right side `{}`.{holds}",
                f.claim,
                f.layout,
                inputs.join(", "),
                side("left"),
                side("right")
            ));
        }
        out.push(String::new());
    }
    out
}

fn status_text(c: &AuditCheck) -> String {
    let mut s = match c.status.as_str() {
        "finding" => "**finding**".to_string(),
        "failed" => "**FAILED**".to_string(),
        other => other.to_string(),
    };
    if c.scalar == "exact" {
        s.push_str(" (exact)");
    } else {
        let mut detail = vec![c.scalar.clone()];
        if let Some(f) = &c.finding {
            if !f.false_on.is_empty() {
                detail.push(format!("false on {}", f.false_on));
            }
        } else {
            detail.push(format!("{} cases", c.cases));
        }
        if c.undefined > 0 {
            detail.push(format!("{} undefined", c.undefined));
        }
        if !c.max_error.is_empty() && c.finding.is_none() {
            detail.push(format!("max error {}", c.max_error));
        }
        if !c.tolerance.is_empty() && c.finding.is_none() {
            detail.push(format!("tolerance {}", c.tolerance));
        }
        let _ = write!(s, " ({})", detail.join(", "));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    const REPORT: &str = r#"{ "spec_sha256": "abc",
  "checks": [
    {"row": 5, "layout": "sv", "scalar": "exact", "subject": "spec", "name": "cross_as_written", "claim": "cross_as_written equals (0, cross(a.v, b.v))", "status": "finding", "cases": 1, "undefined": 0, "failures": 1, "max_error": 0.0, "tolerance": 0.0, "counterexample": {"inputs": [{"name": "a", "type": "Quat", "values": [1.0, 0.0, 0.0, 0.0]}], "left": ["NaN"], "right": [1.0]}, "holds_when": "a and b pure (s = 0)"},
    {"row": 5, "layout": "sv", "scalar": "f64", "subject": "code", "name": "cross", "claim": "x \"quoted\" \u00e9", "status": "passed", "cases": 10009, "undefined": 2, "failures": 0, "max_error": 1.5e-16, "tolerance": "NaN"},
    {"row": 6, "layout": "vs", "scalar": "f64", "subject": "code", "name": "mul", "claim": "mul equals mul", "status": "failed", "cases": 9, "undefined": 0, "failures": 9, "max_error": 1e0, "tolerance": 1e-15, "counterexample": {"inputs": [], "left": [1.0], "right": ["-inf"]}}
  ] }
"#;

    #[test]
    fn reads_the_audit_report() {
        let a = Audit::parse(REPORT).expect("report");
        assert_eq!(a.spec_sha256, "abc");
        assert_eq!(a.checks.len(), 3);
        assert_eq!(a.checks[0].status, "finding");
        let f = a.checks[0].finding.as_ref().expect("finding");
        assert_eq!(
            f.counterexample,
            [
                ("a".to_string(), "[1, 0, 0, 0]".to_string()),
                ("left".to_string(), "[NaN]".to_string()),
                ("right".to_string(), "[1]".to_string())
            ]
        );
        assert_eq!(f.holds_when, "a and b pure (s = 0)");
        assert_eq!(f.false_on, "1 of 1 cases");
        assert_eq!(a.checks[1].claim, "x \"quoted\" é");
        assert_eq!(a.checks[1].undefined, 2);
        assert_eq!(a.checks[1].max_error, "1.5e-16");
        assert_eq!(a.checks[1].tolerance, "NaN");
        // A failed check is a failure of the project's code, not a finding, counterexample or
        // not.
        assert_eq!(a.checks[2].status, "failed");
        assert!(a.checks[2].finding.is_none());
    }

    #[test]
    fn rejects_broken_reports_with_a_position() {
        let e = Audit::parse("{ \"spec_sha256\": \"a\", \"checks\": [ { \"row\": 1 ").unwrap_err();
        assert!(e.contains("line 1"), "{e}");
        let e = Audit::parse("{ \"spec_sha256\": \"a\" }").unwrap_err();
        assert!(e.contains("missing field `checks`"), "{e}");
        let e =
            Audit::parse("{ \"spec_sha256\": \"a\", \"checks\": [ { \"row\": 1 } ] }").unwrap_err();
        assert!(e.contains("missing field `layout` at line 1"), "{e}");
        assert!(e.contains("rerun"), "{e}");
    }

    #[test]
    fn the_report_must_be_of_this_spec() {
        let spec = quatspec_core::project_spec().expect("spec");
        let a = Audit::parse(REPORT).expect("report");
        let e = a.check_spec(&spec).unwrap_err();
        assert!(e.contains("rerun"), "{e}");
    }
}
