//! The audit's report in the documents: reading it, and rendering each row's checks and
//! findings from the report's own types ([`quatspec_core::report`]).

use std::fmt::Write;

use quatspec_core::layout::Layout;
use quatspec_core::model::{Entry, Spec};
use quatspec_core::report::{Check, Report, Scalar, Status};

use super::markdown::cell;
use super::AUDIT_COMMAND;
use crate::sha256_hex;

/// Reads the audit's JSON report (`quatspec-verify --json FILE`) of `spec`: an error names the
/// line and column of what is wrong, or says that the report is of another spec.
pub fn read_audit(text: &str, spec: &Spec) -> Result<Report, String> {
    let report = Report::from_json(text)
        .map_err(|e| format!("{e} (rerun `{AUDIT_COMMAND}` for a report this version reads)"))?;
    let hash = sha256_hex(spec.source.as_bytes());
    if report.spec_sha256 != hash {
        return Err(format!(
            "the audit report is of a spec with sha256 {}, but {} has sha256 {hash}: rerun `{AUDIT_COMMAND}`",
            report.spec_sha256, spec.file
        ));
    }
    Ok(report)
}

/// How many checks of the report have status `status`.
pub(super) fn count(report: &Report, status: Status) -> usize {
    report.checks.iter().filter(|c| c.status == status).count()
}

/// A number of the report, short: `2.2e-16`, `0`, or `NaN`, `inf` and `-inf`.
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

/// Where a finding is false, as `4961 of 10009 cases`; nothing for an exact check.
fn false_on(c: &Check) -> Option<String> {
    (c.scalar != Scalar::Exact).then(|| format!("{} of {} cases", c.failures, c.cases))
}

/// The lines of row `row`'s audit: a table of its checks by claim and layout, then its
/// findings with their first counterexamples.
pub(super) fn row_lines(report: &Report, row: u32) -> Vec<String> {
    let mut out = Vec::new();
    // Checks grouped by (entry, claim), in the report's order.
    let mut groups: Vec<((&str, &str), Vec<&Check>)> = Vec::new();
    for c in report.checks.iter().filter(|c| c.row == row) {
        let key = (c.name.as_str(), c.claim.as_str());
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
    for ((_, claim), checks) in &groups {
        out.push(format!(
            "| `{}` | {} | {} |",
            cell(claim),
            cell(&statuses(checks, Layout::Sv)),
            cell(&statuses(checks, Layout::Vs))
        ));
    }
    out.push(String::new());
    let findings: Vec<&Check> = groups
        .iter()
        .flat_map(|(_, checks)| checks.iter().copied())
        .filter(|c| c.status == Status::Finding)
        .collect();
    if !findings.is_empty() {
        out.push(
            "Findings (statements of the table that are false), each with its first counterexample:"
                .into(),
        );
        out.push(String::new());
        out.extend(findings.into_iter().map(finding_line));
        out.push(String::new());
    }
    out
}

/// The statuses of `checks` in `layout`, `—` where there are none.
fn statuses(checks: &[&Check], layout: Layout) -> String {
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
}

/// The checks of the implementation `imp` of `def` against its definition (the claims the
/// audit words `"<def> as generated .."`), as list items under the implementation's, one for
/// each claim with its statuses in both layouts.
pub(super) fn implementation_lines(report: &Report, def: &Entry, imp: &Entry) -> Vec<String> {
    let prefix = format!("{} as generated ", def.name);
    let mut claims: Vec<(&str, Vec<&Check>)> = Vec::new();
    for c in report
        .checks
        .iter()
        .filter(|c| c.name == def.name && c.claim.starts_with(&prefix))
    {
        match claims.iter_mut().find(|(k, _)| *k == c.claim) {
            Some((_, v)) => v.push(c),
            None => claims.push((&c.claim, vec![c])),
        }
    }
    if claims.is_empty() {
        return vec![format!(
            "  - The audit report has no check of `{}` against the definition.",
            imp.name
        )];
    }
    claims
        .iter()
        .map(|(claim, checks)| {
            format!(
                "  - `{claim}`: `sv`: {}; `vs`: {}",
                statuses(checks, Layout::Sv),
                statuses(checks, Layout::Vs)
            )
        })
        .collect()
}

/// A finding as a list item: the claim, where it is false, its counterexample and where it
/// holds.
fn finding_line(c: &Check) -> String {
    let (inputs, left, right) = match &c.counterexample {
        Some(x) => (
            x.inputs
                .iter()
                .map(|i| format!("`{} = {}`", i.name, values(&i.values)))
                .collect(),
            values(&x.lhs),
            values(&x.rhs),
        ),
        None => (Vec::new(), String::new(), String::new()),
    };
    let on = false_on(c)
        .map(|f| format!(", false on {f}"))
        .unwrap_or_default();
    let holds = match c.holds_when.as_deref() {
        None | Some("") => String::new(),
        Some(h) => format!(" It holds where {h}."),
    };
    format!(
        "- `{}` (`{}`, {}{on}): at {}, the left side is `{left}` and the right side `{right}`.{holds}",
        c.claim,
        c.layout.name(),
        c.scalar.name(),
        inputs.join(", "),
    )
}

/// A check's status with its scalar type, cases and errors.
fn status_text(c: &Check) -> String {
    let mut s = match c.status {
        Status::Finding => "**finding**".to_string(),
        Status::Failed => "**FAILED**".to_string(),
        other => other.name().to_string(),
    };
    if c.scalar == Scalar::Exact {
        s.push_str(" (exact)");
        return s;
    }
    let mut detail = vec![c.scalar.name().to_string()];
    if c.status == Status::Finding {
        detail.extend(false_on(c).map(|f| format!("false on {f}")));
    } else {
        detail.push(format!("{} cases", c.cases));
    }
    if c.undefined > 0 {
        detail.push(format!("{} undefined", c.undefined));
    }
    if c.status != Status::Finding {
        detail.push(format!("max error {}", number(c.max_error)));
        detail.push(format!("tolerance {}", number(c.tolerance)));
    }
    let _ = write!(s, " ({})", detail.join(", "));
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

    fn report() -> Report {
        Report::from_json(REPORT).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn renders_checks_and_findings() {
        let r = report();
        let finding = finding_line(&r.checks[0]);
        assert_eq!(
            finding,
            "- `cross_as_written equals (0, cross(a.v, b.v))` (`sv`, exact): at `a = [1, 0, 0, 0]`, \
             the left side is `[NaN]` and the right side `[1]`. It holds where a and b pure (s = 0)."
        );
        assert_eq!(status_text(&r.checks[0]), "**finding** (exact)");
        assert_eq!(
            status_text(&r.checks[1]),
            "passed (f64, 10009 cases, 2 undefined, max error 1.5e-16, tolerance NaN)"
        );
        // A failed check is a failure of the project's code, not a finding, counterexample or
        // not: it is in the table, not among the findings.
        assert!(status_text(&r.checks[2]).starts_with("**FAILED** (f64, 9 cases"));
        let row6 = row_lines(&r, 6).join("\n");
        assert!(!row6.contains("Findings"), "{row6}");
        assert!(
            row6.contains("| `mul equals mul` | — | **FAILED**"),
            "{row6}"
        );
        let row5 = row_lines(&r, 5).join("\n");
        assert!(row5.contains("| `x \"quoted\" é` | passed (f64"), "{row5}");
        assert_eq!(
            row_lines(&r, 7)[0],
            "The audit report has no checks for this row."
        );
    }

    #[test]
    fn rejects_broken_reports_with_a_position() {
        let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
        let read = |text: &str| read_audit(text, &spec).unwrap_err();
        let e = read("{ \"spec_sha256\": \"a\", \"checks\": [ { \"row\": 1 ");
        assert!(e.contains("line 1"), "{e}");
        let e = read("{ \"spec_sha256\": \"a\" }");
        assert!(e.contains("missing field `checks`"), "{e}");
        let e = read("{ \"spec_sha256\": \"a\", \"checks\": [ { \"row\": 1 } ] }");
        assert!(e.contains("missing field `layout` at line 1"), "{e}");
        assert!(e.contains("rerun"), "{e}");
    }

    #[test]
    fn the_report_must_be_of_this_spec() {
        let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
        let e = read_audit(REPORT, &spec).unwrap_err();
        assert!(e.contains("sha256 abc") && e.contains("rerun"), "{e}");
        let same = REPORT.replace("abc", &sha256_hex(spec.source.as_bytes()));
        let read = read_audit(&same, &spec).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(read.checks.len(), 3);
    }
}
