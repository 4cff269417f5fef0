//! The audit's checks as JUnit XML, the format CI systems show: a test suite per layout and
//! scalar type, a test case per check.
//!
//! A failed check is a `<failure>` with its counterexample; a check that is not applicable is
//! `<skipped>` with the functions it lacks; a finding of the table is a passing case whose
//! output says what is false and where it holds, since it is not a fault of the code.

use std::fmt::Write;

use crate::{Check, Scalar, Status};

/// `text` with the five characters XML reserves escaped, and the control characters XML 1.0
/// cannot hold dropped.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(ch),
            c if (c as u32) < 0x20 => {}
            c => out.push(c),
        }
    }
    out
}

/// What a check compared, and its counterexample, in words.
fn detail(c: &Check) -> String {
    let mut s = format!(
        "{} cases, {} undefined, {} false; worst error {:e} against tolerance {:e}",
        c.cases, c.undefined, c.failures, c.max_error, c.tolerance
    );
    if let Some(x) = &c.counterexample {
        for i in &x.inputs {
            let _ = write!(s, "\n{}: {} = {:?}", i.name, i.ty.name(), i.values);
        }
        let _ = write!(s, "\nleft:  {:?}\nright: {:?}", x.lhs, x.rhs);
    }
    if let Some(h) = &c.holds_when {
        let _ = write!(s, "\nholds when: {h}");
    }
    s
}

/// The JUnit XML of `checks`, the suites named after `name` (`quatspec`, or the implementation
/// audited).
pub fn junit(name: &str, checks: &[Check]) -> String {
    let mut suites: Vec<(String, Vec<&Check>)> = Vec::new();
    for c in checks {
        let key = format!("{name} {} {}", c.layout.name(), c.scalar.name());
        match suites.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(c),
            None => suites.push((key, vec![c])),
        }
    }
    let count = |s: Status| checks.iter().filter(|c| c.status == s).count();
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<testsuites name=\"{}\" tests=\"{}\" failures=\"{}\" skipped=\"{}\">",
        escape(name),
        checks.len(),
        count(Status::Failed),
        count(Status::NotApplicable)
    );
    for (suite, cs) in &suites {
        let n = |s: Status| cs.iter().filter(|c| c.status == s).count();
        let _ = writeln!(
            x,
            "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" skipped=\"{}\">",
            escape(suite),
            cs.len(),
            n(Status::Failed),
            n(Status::NotApplicable)
        );
        for c in cs {
            let class = match c.scalar {
                Scalar::Exact => format!("row{}.{}.exact", c.row, c.name),
                _ => format!("row{}.{}", c.row, c.name),
            };
            let _ = write!(
                x,
                "    <testcase classname=\"{}\" name=\"{}\"",
                escape(&class),
                escape(&c.claim)
            );
            match c.status {
                Status::Passed | Status::Proved => x.push_str("/>\n"),
                Status::Failed => {
                    let _ = write!(
                        x,
                        ">\n      <failure message=\"{}\">{}</failure>\n    </testcase>\n",
                        escape(&format!("{} of {} cases false", c.failures, c.cases)),
                        escape(&detail(c))
                    );
                }
                Status::NotApplicable => {
                    let _ = write!(
                        x,
                        ">\n      <skipped message=\"{}\"/>\n    </testcase>\n",
                        escape(&format!("not applicable: no {}", c.missing.join(", ")))
                    );
                }
                Status::Finding => {
                    let _ = write!(
                        x,
                        ">\n      <system-out>{}</system-out>\n    </testcase>\n",
                        escape(&format!("finding of the table: {}", detail(c)))
                    );
                }
            }
        }
        x.push_str("  </testsuite>\n");
    }
    x.push_str("</testsuites>\n");
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reserved_characters_are_escaped() {
        assert_eq!(
            escape("a < b && \"c\" > 'd'\u{1}"),
            "a &lt; b &amp;&amp; &quot;c&quot; &gt; &apos;d&apos;"
        );
    }
}
