//! The audit's report for people: a line per check, and the findings and failures in words.
//! The JSON for machines is [`crate::Report::to_json`].

use std::fmt::Write;

use crate::{Check, Convention, Input, Scalar, Status};

/// One line per check: row, layout, status, cases, worst error against tolerance, name.
pub fn table(checks: &[Check]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:>3}  {:<6} {:<6} {:<14} {:>6} {:>6} {:>10} {:>10}  check",
        "row", "layout", "scalar", "status", "cases", "undef", "max error", "tolerance"
    );
    for c in checks {
        let _ = writeln!(
            s,
            "{:>3}  {:<6} {:<6} {:<14} {:>6} {:>6} {:>10.3e} {:>10.3e}  {}",
            c.row,
            c.layout.name(),
            c.scalar.name(),
            c.status.name(),
            c.cases,
            c.undefined,
            c.max_error,
            c.tolerance,
            c.claim
        );
    }
    s
}

/// How a failed check or a finding fails: as polynomials, or on how many of its cases.
pub(crate) fn how_it_fails(c: &Check) -> String {
    if c.scalar == Scalar::Exact {
        "the two sides differ as polynomials (exact)".to_string()
    } else {
        format!(
            "false on {} of {} cases ({})",
            c.failures,
            c.cases,
            c.scalar.name()
        )
    }
}

/// The findings, each with its first counterexample.
pub fn findings(checks: &[Check]) -> String {
    let mut s = String::new();
    for c in checks
        .iter()
        .filter(|c| matches!(c.status, Status::Failed | Status::Finding))
    {
        let how = how_it_fails(c);
        let verdict = if c.status == Status::Failed {
            "FAILED"
        } else {
            "finding"
        };
        let _ = writeln!(
            s,
            "{verdict} row {} ({}): {} — {how}",
            c.row,
            c.layout.name(),
            c.claim
        );
        if c.status == Status::Finding {
            match &c.holds_when {
                Some(h) => {
                    let _ = writeln!(s, "    holds when: {h}");
                }
                None => {
                    let _ = writeln!(
                        s,
                        "    holds when: no restriction of the catalogue makes it hold"
                    );
                }
            }
        }
        if let Some(x) = &c.counterexample {
            for Input { name, ty, values } in &x.inputs {
                let _ = writeln!(s, "    {name}: {} = {}", ty.name(), fmt_values(values));
            }
            let _ = writeln!(s, "    left:  {}", fmt_values(&x.lhs));
            let _ = writeln!(s, "    right: {}", fmt_values(&x.rhs));
        }
    }
    s
}

fn fmt_values(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("[{}]", parts.join(", "))
}

/// The conventions an implementation showed, a line each.
pub fn convention(c: &Convention) -> String {
    let name = |v: Option<&'static str>| {
        v.unwrap_or("not shown (a function it needs is left out, or neither prediction held)")
    };
    let mut s = String::from("Conventions its functions show:\n");
    for (what, value) in c.rows() {
        let value = name(value);
        let _ = writeln!(s, "  {what:<50} {value}");
    }
    s
}

/// The checks of an implementation beside the same checks of the generated module (on the
/// same inputs): a line per applicable check, then the accuracy checks where the
/// implementation's worst error is larger, in ulp.
pub fn comparison(checks: &[Check], ours: &[Check]) -> String {
    let same = |c: &Check| {
        ours.iter()
            .find(|o| o.row == c.row && o.name == c.name && o.claim == c.claim)
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:>3}  {:<6} {:<8} {:>6} {:>10} {:>10} {:>10}  check",
        "row", "scalar", "status", "cases", "max error", "ours", "tolerance"
    );
    let mut worse = Vec::new();
    for c in checks.iter().filter(|c| c.status != Status::NotApplicable) {
        let o = same(c);
        let ours = o.map_or("-".to_string(), |o| format!("{:.3e}", o.max_error));
        let _ = writeln!(
            s,
            "{:>3}  {:<6} {:<8} {:>6} {:>10.3e} {:>10} {:>10.3e}  {}",
            c.row,
            c.scalar.name(),
            c.status.name(),
            c.cases,
            c.max_error,
            ours,
            c.tolerance,
            c.claim
        );
        if let Some(o) = o.filter(|o| c.accuracy && c.max_error > o.max_error) {
            worse.push((c, o));
        }
    }
    if !worse.is_empty() {
        let _ = writeln!(
            s,
            "\nLess accurate than the generated code on the same inputs (worst error in ulp):"
        );
        for (c, o) in worse {
            let eps = c.scalar.epsilon();
            let _ = writeln!(
                s,
                "  row {:>2} {:<22} {:>12.2} against {:>8.2}  {}",
                c.row,
                c.name,
                c.max_error / eps,
                o.max_error / eps,
                c.claim
            );
        }
    }
    s
}

/// The checks an implementation cannot take, with the functions it lacks.
pub fn not_applicable(checks: &[Check]) -> String {
    let na: Vec<&Check> = checks
        .iter()
        .filter(|c| c.status == Status::NotApplicable)
        .collect();
    if na.is_empty() {
        return String::new();
    }
    let mut s = format!(
        "Not applicable ({} checks): the implementation has no function of the same meaning as\n",
        na.len()
    );
    let mut lacks: Vec<&str> = na
        .iter()
        .flat_map(|c| c.missing.iter().map(String::as_str))
        .collect();
    lacks.sort_unstable();
    lacks.dedup();
    let _ = writeln!(s, "  {}", lacks.join(", "));
    s
}
