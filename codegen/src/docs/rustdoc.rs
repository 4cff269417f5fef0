//! The rustdoc of each generated function: its row, formula, layout map and operation count,
//! and the lines of its checked `try_` variant.

use quatspec_core::layout::Layout;
use quatspec_core::model::{Checked, Entry, Spec};

use crate::OpCount;

fn layout_doc(layout: Layout) -> String {
    format!(
        "Layout `{}`: a quaternion is stored `{}` (index map {:?} into `(s, x, y, z)`); 4x4 \
         matrices are row-major with rows and columns in that order; 3x3 matrices are row-major \
         and act on column vectors.",
        layout.name(),
        layout.describe(),
        layout.index_map()
    )
}

/// The rustdoc lines of entry `e`'s generated function in `layout`, whose code takes `ops`.
pub(crate) fn function_doc(spec: &Spec, e: &Entry, layout: Layout, ops: OpCount) -> Vec<String> {
    let mut lines = Vec::new();
    let row = e
        .row
        .map(|r| format!("Table row {r}"))
        .unwrap_or_else(|| "Helper".into());
    let mut doc = e.doc.iter();
    match doc.next() {
        Some(first) => lines.push(format!("{row}: {first}")),
        None => lines.push(format!("{row}.")),
    }
    lines.extend(doc.cloned());
    lines.push(String::new());
    if !e.unit.is_empty() {
        let names: Vec<String> = e
            .unit
            .iter()
            .map(|&i| format!("`{}`", e.params[i].name))
            .collect();
        lines.push(format!("Assumes unit {}.", names.join(", ")));
        lines.push(String::new());
    }
    lines.push(format!(
        "Spec formula (`{}`, entry `{}`, line {}):",
        spec.file, e.name, e.pos.line
    ));
    lines.push(String::new());
    lines.push("```text".into());
    lines.extend(e.formula.lines().map(|l| l.to_string()));
    lines.push("```".into());
    lines.push(String::new());
    lines.push(layout_doc(layout));
    lines.push(String::new());
    lines.push(format!(
        "Operations after CSE: {ops} (at a branch, the costlier arm, except for an `unlikely` one, which runs out of line; constants excluded)."
    ));
    lines
}

/// The rustdoc lines of the checked variant `c` of entry `e` in `layout`, whose guard takes
/// `ops`.
pub(crate) fn checked_doc(e: &Entry, c: &Checked, layout: Layout, ops: OpCount) -> Vec<String> {
    vec![
        format!("Table row {}: `{}`, checked.", e.row.unwrap_or(0), e.name),
        String::new(),
        format!("`None` unless the guard holds: `{}`.", c.text),
        String::new(),
        layout_doc(layout),
        String::new(),
        format!(
            "Operations of the guard after CSE: {ops}; then those of `{}`.",
            e.name
        ),
    ]
}
