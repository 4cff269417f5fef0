//! The crate-level rustdoc of `quatspec`: its modules and conventions, every function by table
//! row, and what each function's rustdoc states, from the model of the project's spec.

use std::fmt::Write;

use quatspec_core::layout::Layout;
use quatspec_core::model::{Entry, EntryKind, Spec};

use super::markdown::escape_doc;
use super::rustdoc::{legend, TABLE_MODULE};
use super::{rules, AUDIT_COMMAND, DOC_COMMAND};
use crate::Scalar;

/// The crate-level doc of `quatspec` for `spec` (the project's), as Markdown: the build script
/// writes it into `OUT_DIR` and the crate includes it. Functions link to their `sv::f64` form.
pub fn crate_doc(spec: &Spec) -> String {
    let mut out = String::new();
    let mut line = |s: &str| {
        out.push_str(s);
        out.push('\n');
    };
    for l in head(spec) {
        line(&l);
    }
    for l in conventions(spec) {
        line(&l);
    }
    for l in functions(spec) {
        line(&l);
    }
    line("# What each function's rustdoc states");
    line("");
    for l in legend(true) {
        line(&l);
    }
    line("");
    line("# The documents and the audit");
    line("");
    line(&format!(
        "`CONVENTIONS.md` in the repository renders every formula of the spec as LaTeX for \
         both layouts, row by row, with the claims the audit checks (`{DOC_COMMAND}`). The \
         audit proves the spec's claims where they are polynomial, tests them numerically \
         elsewhere, and tests the generated code: `{}`.",
        AUDIT_COMMAND.replace(" -- --json FILE", "")
    ));
    out
}

/// The first sentence of an entry's doc, for a list: escaped for Markdown.
fn meaning(e: &Entry) -> String {
    let text = e.doc.join(" ");
    let first = match text.find(". ") {
        Some(i) => &text[..=i],
        None => text.trim_end(),
    };
    escape_doc(&[first.to_string()]).concat()
}

/// The title line and the table of modules.
fn head(spec: &Spec) -> Vec<String> {
    let mut lines = vec![
        "quatspec: quaternion functions generated from an audited spec.".to_string(),
        String::new(),
        format!(
            "Every function here is generated at build time from `{}`, a transcription of the \
             quaternion table, for two storage layouts and two scalar types:",
            spec.file
        ),
        String::new(),
        "| module | storage of a quaternion `[T; 4]` | index map into `(s, x, y, z)` |".into(),
        "|---|---|---|".into(),
    ];
    for layout in Layout::ALL {
        let modules: Vec<String> = Scalar::ALL
            .iter()
            .map(|s| format!("[`{0}::{1}`]({0}::{1})", layout.name(), s.name()))
            .collect();
        let order = match layout {
            Layout::Sv => "scalar-vector",
            Layout::Vs => "vector-scalar",
        };
        lines.push(format!(
            "| {} | {order} `{}` | `{:?}` |",
            modules.join(", "),
            layout.describe(),
            layout.index_map()
        ));
    }
    lines.push(String::new());
    lines.push(
        "Both layouts compute the same mathematics; only the order of storage differs. The \
         index map gives the component held at each storage index."
            .into(),
    );
    lines.push(String::new());
    lines
}

/// The conventions, one item each.
fn conventions(spec: &Spec) -> Vec<String> {
    let mut items: Vec<String> = [
        &rules::HAMILTON,
        &rules::ROTATION,
        &rules::FRAME,
        &rules::MATRICES,
        &rules::FROM_ROTATION_MATRIX,
        &rules::TO_ROTATION_VECTOR,
    ]
    .iter()
    .map(|r| r.line())
    .collect();
    items.push(interpolation(spec));
    items.push(format!(
        "**The `table` module** of each module: {} Its functions are the table's formulas \
         with the names the spec gives them (`table::name_as_written`, ..); the audit checks \
         each against the functions and claims of its row and reports where the table is wrong \
         as a finding.",
        TABLE_MODULE.join(" ")
    ));
    let checked: Vec<String> = spec
        .entries
        .iter()
        .filter(|e| e.kind == EntryKind::Public)
        .filter_map(|e| e.checked.as_ref().map(|c| format!("`{}`", c.name)))
        .collect();
    items.push(format!(
        "**Checked functions** ({}): `try_name(..)` is `None` where the precondition of `name` \
         (its guard, in its rustdoc) is false, and `Some(name(..))` elsewhere.",
        checked.join(", ")
    ));
    items.push(
        "**Features**: `std` (default) takes the float functions from the standard library; \
         without it, `libm` provides them and the crate is `#![no_std]`. One exception in \
         either case: the `f32` arc cosine is an inline kernel of the generator, evaluated in \
         `f64` so that the one rounding to `f32` at its end dominates its error \
         (`codegen/src/kernels_f32.rs` derives its bound; `cargo test -p quatspec-codegen \
         --test kernels` checks it)."
            .into(),
    );
    let mut lines = vec!["# Conventions".to_string(), String::new()];
    lines.extend(items.into_iter().map(|i| format!("- {i}")));
    lines.push(String::new());
    lines
}

/// What `slerp` and `slerp_shortest` take λ to mean, with their spec's own words.
fn interpolation(spec: &Spec) -> String {
    let mut item = String::from(
        "**Interpolation**: `slerp(q1, q2, λ)` and `slerp_shortest(q1, q2, λ)` take unit \
         quaternions; `λ = 0` gives `q1`, `λ = 1` gives `q2`, and any other `λ` continues along \
         the same arc (λ is not clamped).",
    );
    for name in ["slerp", "slerp_shortest"] {
        if let Some(e) = spec.entry(name) {
            let _ = write!(item, " `{name}`: {}", meaning(e));
        }
    }
    item
}

/// Every public function, checked variant and literal form, by table row: a link to its
/// `sv::f64` form and its meaning.
fn functions(spec: &Spec) -> Vec<String> {
    let mut lines = vec![
        "# The functions by table row".to_string(),
        String::new(),
        "Each of the four modules has these functions (the links go to `sv::f64`); each \
         function's rustdoc has its row, definition, layout map, operation count and measured \
         error."
            .to_string(),
        String::new(),
    ];
    let mut rows: Vec<Option<u32>> = spec.entries.iter().map(|e| e.row).collect();
    rows.sort_unstable_by_key(|r| r.unwrap_or(u32::MAX));
    rows.dedup();
    for row in rows {
        let entries: Vec<&Entry> = spec
            .entries
            .iter()
            .filter(|e| e.row == row && matches!(e.kind, EntryKind::Public | EntryKind::Literal))
            .collect();
        if entries.is_empty() {
            continue;
        }
        let title = entries.iter().find_map(|e| e.row_title);
        lines.push(match (row, title) {
            (Some(n), Some(t)) => format!("## Row {n}: {t}"),
            (Some(n), None) => format!("## Row {n}"),
            (None, _) => "## Without a row".into(),
        });
        lines.push(String::new());
        for e in entries {
            let path = match e.kind {
                EntryKind::Literal => format!("table::{}", e.name),
                _ => e.name.clone(),
            };
            lines.push(format!("- [`{path}`](sv::f64::{path}): {}", meaning(e)));
            if let Some(c) = &e.checked {
                lines.push(format!(
                    "- [`{0}`](sv::f64::{0}): `{1}`, checked: `None` unless `{2}`.",
                    c.name, e.name, c.text
                ));
            }
        }
        lines.push(String::new());
    }
    lines
}
