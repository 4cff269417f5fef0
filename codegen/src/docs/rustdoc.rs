//! The rustdoc of each generated function: its row, its definition and the implementation the
//! code computes, the layout map, the operation count and the measured error, and the lines of
//! its checked `try_` variant and of the `table` module; and what these lines mean
//! ([`legend`]), which the crate-level doc of `quatspec` says once.

use quatspec_core::accuracy::{self, Accuracy};
use quatspec_core::layout::Layout;
use quatspec_core::model::{Checked, Entry, EntryKind, Spec};
use quatspec_core::report;

use super::markdown::escape_doc;
use crate::{OpCount, Scalar};

/// The module a function's rustdoc is written for, and the audit's measurements of its
/// functions, if the rustdoc is to quote them.
#[derive(Clone, Copy)]
pub(crate) struct Target<'a> {
    pub layout: Layout,
    pub scalar: Scalar,
    pub accuracy: Option<&'a Accuracy>,
}

impl Target<'_> {
    /// The line with the measured error of function `name` in this module, if there are
    /// measurements to quote: the figure, or that no check measures it yet.
    fn accuracy_line(&self, name: &str) -> Option<String> {
        let scalar = match self.scalar {
            Scalar::F32 => report::Scalar::F32,
            Scalar::F64 => report::Scalar::F64,
        };
        let measured = self.accuracy?.of_function(name, self.layout, scalar);
        Some(match measured {
            Some(m) => format!(
                "Measured error: at most {} ulp (`{}`, `{}`; {} {} of the audit).",
                m.worst_ulp,
                scalar.name(),
                self.layout.name(),
                m.checks,
                if m.checks == 1 { "check" } else { "checks" }
            ),
            None => "Measured error: no check of the audit measures it yet.".into(),
        })
    }
}

/// The layout's index map and matrix orders, in one line.
fn layout_doc(layout: Layout) -> String {
    format!(
        "Layout `{}`: a quaternion is stored `{}` (index map `{:?}` into `(s, x, y, z)`); 4x4 \
         matrices are row-major with rows and columns in that order; 3x3 matrices are row-major \
         and act on column vectors.",
        layout.name(),
        layout.describe(),
        layout.index_map()
    )
}

/// `Table row N (title)`, for an entry of a row.
fn row_label(e: &Entry) -> Option<String> {
    let row = e.row?;
    Some(match e.row_title {
        Some(title) => format!("Table row {row} ({title})"),
        None => format!("Table row {row}"),
    })
}

/// The entry's formula as a `text` block, under `what` (`Definition`, ..) with the spec file,
/// the entry and its line.
fn formula(spec: &Spec, e: &Entry, what: &str, lines: &mut Vec<String>) {
    lines.push(format!(
        "{what} (`{}`, entry `{}`, line {}):",
        spec.file, e.name, e.pos.line
    ));
    lines.push(String::new());
    lines.push("```text".into());
    lines.extend(e.formula.lines().map(str::to_string));
    lines.push("```".into());
    lines.push(String::new());
}

/// The rustdoc lines of entry `e`'s generated function in `layout`, whose code takes `ops`: the
/// entry's row and doc, its unit assumptions, its definition (a literal form's formula as the
/// table writes it), the implementation the code computes if it has one, the layout map and
/// the operation count.
pub(crate) fn function_doc(spec: &Spec, e: &Entry, ops: OpCount, target: Target) -> Vec<String> {
    let mut text = e.doc.clone();
    match (row_label(e), text.first_mut()) {
        (Some(label), Some(first)) => *first = format!("{label}: {first}"),
        (Some(label), None) => text.push(format!("{label}: `{}`.", e.name)),
        (None, None) => text.push(format!("`{}`.", e.name)),
        (None, Some(_)) => {}
    }
    let mut lines = escape_doc(&text);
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
    let what = match e.kind {
        EntryKind::Literal => "The table's formula as written",
        _ => "Definition",
    };
    formula(spec, e, what, &mut lines);
    if let Some(i) = e.implementation.map(|i| &spec.entries[i]) {
        lines.push(format!(
            "Computed as `{}`, which the audit proves equal to the definition where both are \
             polynomial and tests numerically elsewhere:",
            i.name
        ));
        lines.push(String::new());
        lines.extend(escape_doc(&i.doc));
        lines.push(String::new());
        formula(spec, i, "Implementation", &mut lines);
    }
    lines.push(layout_doc(target.layout));
    lines.push(String::new());
    lines.push(format!("Operations: {ops}."));
    // A literal form is the table's formula, audited against the function, not for accuracy.
    if e.kind != EntryKind::Literal {
        if let Some(line) = target.accuracy_line(&e.name) {
            lines.push(String::new());
            lines.push(line);
        }
    }
    lines
}

/// The rustdoc lines of the checked variant `c` of entry `e` in `layout`, whose guard takes
/// `ops`.
pub(crate) fn checked_doc(e: &Entry, c: &Checked, ops: OpCount, target: Target) -> Vec<String> {
    let what = format!(
        "`{}`, checked: `None` unless the guard holds, `{}`.",
        e.name, c.text
    );
    let first = match row_label(e) {
        Some(label) => format!("{label}: {what}"),
        None => what,
    };
    let mut lines = vec![
        escape_doc(&[first]).concat(),
        String::new(),
        layout_doc(target.layout),
        String::new(),
        format!(
            "Operations: {ops} for the guard, then those of `{}`.",
            e.name
        ),
    ];
    if let Some(line) = target.accuracy_line(&c.name) {
        lines.push(String::new());
        lines.push(line);
    }
    lines
}

/// The rustdoc lines of entry `e`'s function with its Jacobians (`#[jacobians(..)]`) in
/// `layout`, whose code takes `ops`: what it returns, the convention, the unit assumptions of
/// the entry and of the closed forms it computes, and how each Jacobian is obtained.
pub(crate) fn jacobians_doc(spec: &Spec, e: &Entry, ops: OpCount, layout: Layout) -> Vec<String> {
    let args: Vec<&str> = e.params.iter().map(|p| p.name.as_str()).collect();
    let by: Vec<String> = e
        .jacobians
        .iter()
        .map(|&i| format!("∂/∂{}", e.params[i].name))
        .collect();
    let first = format!(
        "`{}({})` with its Jacobians {}.",
        e.name,
        args.join(", "),
        by.join(", ")
    );
    let first = match row_label(e) {
        Some(label) => format!("{label}: {first}"),
        None => first,
    };
    let mut lines = vec![escape_doc(&[first]).concat(), String::new()];
    let closed: Vec<(usize, &Entry)> = e
        .jacobian_implementations
        .iter()
        .map(|&(p, j)| (p, &spec.entries[j]))
        .collect();
    let mut unit: Vec<usize> = e.unit.clone();
    for (_, c) in &closed {
        unit.extend(c.unit.iter().filter(|u| !e.unit.contains(u)));
    }
    unit.sort_unstable();
    unit.dedup();
    if !unit.is_empty() {
        let names: Vec<String> = unit
            .iter()
            .map(|&i| format!("`{}`", e.params[i].name))
            .collect();
        lines.push(format!("Assumes unit {}.", names.join(", ")));
        lines.push(String::new());
    }
    lines.extend([
        "Each Jacobian J is in the right (local) perturbation: a quaternion argument q moves to"
            .to_string(),
        "q ⊗ exp(δ/2), a quaternion result y is compared as y' ⊖ y = to_rotation_vector(y* ⊗ y'),"
            .to_string(),
        "vectors and scalars in ordinary coordinates, so that f(x ⊕ δ) ⊖ f(x) = J δ + O(|δ|²)."
            .to_string(),
        "A 3x3 Jacobian is row-major, a row for each coordinate of the result; by a scalar it is"
            .to_string(),
        "a column (CONVENTIONS.md, \"Jacobians\").".to_string(),
        String::new(),
    ]);
    if let Some(v) = e.jacobians_value.map(|v| &spec.entries[v]) {
        lines.push(format!(
            "The value is `{}`, which the audit proves equal to `{}`: {}",
            v.name,
            e.name,
            escape_doc(&[v.doc.join(" ")]).concat()
        ));
        lines.push(String::new());
    }
    for &p in &e.jacobians {
        let name = &e.params[p].name;
        match closed.iter().find(|(q, _)| *q == p) {
            Some((_, c)) => {
                let text: Vec<String> = c.doc.iter().map(|l| l.to_string()).collect();
                lines.push(format!(
                    "∂/∂{name} is `{}`, a closed form that the audit proves equal to the derived \
                     Jacobian: {}",
                    c.name,
                    escape_doc(&[text.join(" ")]).concat()
                ));
            }
            None => lines.push(format!(
                "∂/∂{name} is derived from the spec: forward differentiation of the expanded \
                 `{}`, each branch arm by arm, so that a series arm gives the series' derivative.",
                e.name
            )),
        }
        lines.push(String::new());
    }
    lines.push(layout_doc(layout));
    lines.push(String::new());
    lines.push(format!("Operations: {ops}."));
    lines
}

/// The doc of each module's `table` module, by line.
pub(crate) const TABLE_MODULE: [&str; 3] = [
    "The table's formulas exactly as written, for the audit: they fail where the table",
    "fails (division by zero at the identity, half turns, ω = 0). Use the functions of",
    "the parent module instead.",
];

/// What the lines of each function's rustdoc state, as Markdown paragraphs: for the crate-level
/// doc of `quatspec` and the head of a file of `quatspec-gen emit`; `measured` where the
/// rustdoc quotes the audit's measured errors.
pub fn legend(measured: bool) -> Vec<String> {
    let mut lines = vec![
        "Each function's rustdoc gives its table row and what it computes, its definition as the \
         spec writes it and, where the generated code computes an implementation of it (a form \
         chosen for speed or accuracy), that implementation, which the audit proves equal to \
         the definition where both are polynomial and tests numerically elsewhere. Then the \
         layout's index map, and:"
            .to_string(),
        String::new(),
        "- *Operations*: the arithmetic operations and calls of the generated code after \
         common-subexpression elimination; at a branch, the costlier arm, except for an \
         `unlikely` one, which runs out of line; constants excluded."
            .to_string(),
    ];
    if measured {
        lines.push(format!(
            "- *Measured error*: the worst error of the generated function in the audit's checks \
             of the generated code, in units of its scalar type's machine epsilon ε relative to \
             the size of the values compared (the error in ulp of a value of that size), over \
             each check's {} random cases, the audit's default, plus its hard cases. The figures \
             are those of `{}`, which `{}` writes and a test of the audit keeps fresh; a function \
             no check measures yet says so.",
            thousands(accuracy::CASES),
            quatspec_core::ACCURACY_FILE,
            accuracy::COMMAND
        ));
    }
    lines
}

/// `10000` as `10,000`.
fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::OpCount;

    fn spec(src: &str) -> Spec {
        quatspec_core::parse_spec("test.qspec", src).unwrap_or_else(|e| panic!("{e}"))
    }

    const SPEC: &str = r#"
/// R = 1 + 2s[v×] + 2[v×][v×], `skew(v)` is `[v×]`.
/// The second line.
#[row(8)]
#[unit(q)]
pub fn to_matrix(q: Quat) -> Mat3 {
    let (s, v) = q;
    1 + 2 * s * skew(v) + 2 * skew(v) * skew(v)
}

/// A row-less function with an implementation.
#[checked(try_plain, is_finite(x))]
pub fn plain(x: Scalar) -> Scalar {
    x * 2
}

/// x + x, the same number.
#[implements(plain)]
fn plain_doubled(x: Scalar) -> Scalar {
    x + x
}

#[row(3)]
pub fn undocumented(x: Scalar) -> Scalar {
    x
}
"#;

    fn doc_of(s: &Spec, name: &str) -> Vec<String> {
        let e = s.entry(name).unwrap_or_else(|| panic!("{name}"));
        let target = Target {
            layout: Layout::Vs,
            scalar: Scalar::F32,
            accuracy: None,
        };
        function_doc(s, e, OpCount::default(), target)
    }

    #[test]
    fn a_function_of_a_row_has_its_row_definition_and_one_line_of_operations() {
        let s = spec(SPEC);
        let doc = doc_of(&s, "to_matrix");
        assert_eq!(
            doc[0],
            "Table row 8 (Rotation matrix): R = 1 + 2s\\[v×\\] + 2\\[v×\\]\\[v×\\], `skew(v)` is `[v×]`."
        );
        assert_eq!(doc[1], "The second line.");
        assert!(doc.contains(&"Assumes unit `q`.".to_string()));
        let at = doc
            .iter()
            .position(|l| l == "Definition (`test.qspec`, entry `to_matrix`, line 6):")
            .unwrap_or_else(|| panic!("{doc:#?}"));
        assert_eq!(
            doc[at + 2..at + 6],
            [
                "```text",
                "let (s, v) = q;",
                "1 + 2 * s * skew(v) + 2 * skew(v) * skew(v)",
                "```"
            ]
        );
        // The formula in its block keeps its brackets and stars as written.
        assert!(doc
            .iter()
            .any(|l| l.starts_with("Layout `vs`: a quaternion is stored `[x, y, z, s]`")));
        assert_eq!(doc.last().map(String::as_str), Some("Operations: 0."));
        assert!(!doc.iter().any(|l| l.contains("Computed as")));
    }

    #[test]
    fn an_entry_without_a_row_has_no_row_label() {
        let s = spec(SPEC);
        let doc = doc_of(&s, "plain");
        assert_eq!(doc[0], "A row-less function with an implementation.");
        let all = doc.join("\n");
        assert!(
            !all.contains("Table row") && !all.contains("Helper"),
            "{all}"
        );
        assert!(
            all.contains("Computed as `plain_doubled`, which the audit proves equal"),
            "{all}"
        );
        assert!(all.contains("\n\nx + x, the same number.\n\nImplementation (`test.qspec`, entry `plain_doubled`, line 19):\n\n```text\nx + x\n```"), "{all}");
        let e = s.entry("plain").unwrap_or_else(|| panic!("plain"));
        let checked = e.checked.as_ref().unwrap_or_else(|| panic!("checked"));
        let target = Target {
            layout: Layout::Sv,
            scalar: Scalar::F64,
            accuracy: None,
        };
        let doc = checked_doc(e, checked, OpCount::default(), target);
        assert_eq!(
            doc[0],
            "`plain`, checked: `None` unless the guard holds, `is_finite(x)`."
        );
        assert_eq!(
            doc[4],
            "Operations: 0 for the guard, then those of `plain`."
        );
        // Without a doc, the name stands for it.
        assert_eq!(
            doc_of(&s, "undocumented")[0],
            "Table row 3 (Transformations): `undocumented`."
        );
    }
}
