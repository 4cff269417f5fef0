//! The audit's report for people: a line per check, and the findings and failures in words.
//! The JSON for machines is [`crate::Report::to_json`].

use std::fmt::Write;

use crate::{Check, Input, Scalar, Status};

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

/// The findings, each with its first counterexample.
pub fn findings(checks: &[Check]) -> String {
    let mut s = String::new();
    for c in checks
        .iter()
        .filter(|c| matches!(c.status, Status::Failed | Status::Finding))
    {
        let how = if c.scalar == Scalar::Exact {
            "the two sides differ as polynomials (exact)".to_string()
        } else {
            format!(
                "false on {} of {} cases ({})",
                c.failures,
                c.cases,
                c.scalar.name()
            )
        };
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
