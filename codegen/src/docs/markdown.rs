//! Markdown pieces the documents share: inline math, table cells, per-layout alternatives.

/// Inline math for GitHub: `` $`..`$ ``, whose content Markdown leaves as it is.
pub(super) fn m(tex: &str) -> String {
    format!("$`{tex}`$")
}

/// Several equations, each its own inline math, so that a long cell can wrap between them.
pub(super) fn eqs(list: &[String]) -> String {
    list.iter().map(|e| m(e)).collect::<Vec<_>>().join(", ")
}

/// Text for a Markdown table cell: `|` escaped.
pub(super) fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// One rendering if both layouts agree, else both, labelled.
pub(super) fn per_layout(sv: &str, vs: &str, sep: &str) -> String {
    if sv == vs {
        sv.to_string()
    } else {
        format!("`sv`: {sv}{sep}`vs`: {vs}")
    }
}
