//! The crate-level rustdoc of `quatspec` (`docs::crate_doc`): every function under its table
//! row, the conventions, what each function's rustdoc states, and no path that leads out of
//! the repository or to nothing in it.

use std::path::Path;

use quatspec_codegen::docs::{conventions, crate_doc, legend, DOC_COMMAND};
use quatspec_codegen::generate_crate;
use quatspec_core::{EntryKind, Layout, Spec};

fn project() -> Spec {
    quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"))
}

/// The sections of a Markdown text by heading (`## ..`), with their text.
fn sections(doc: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for line in doc.lines() {
        if let Some(h) = line.strip_prefix("## ") {
            out.push((h.to_string(), String::new()));
        } else if line.starts_with("# ") {
            out.push((String::new(), String::new()));
        } else if let Some((_, text)) = out.last_mut() {
            text.push_str(line);
            text.push('\n');
        }
    }
    out
}

#[test]
fn every_function_is_listed_under_its_row() {
    let spec = project();
    let doc = crate_doc(&spec);
    let sections = sections(&doc);
    let mut listed = 0;
    for e in &spec.entries {
        let names: Vec<String> = match e.kind {
            EntryKind::Public => std::iter::once(e.name.clone())
                .chain(e.checked.as_ref().map(|c| c.name.clone()))
                .collect(),
            EntryKind::Literal => vec![format!("table::{}", e.name)],
            _ => continue,
        };
        let row = e.row.unwrap_or_else(|| panic!("{} has a row", e.name));
        let title = e
            .row_title
            .unwrap_or_else(|| panic!("row {row} has a title"));
        let heading = format!("Row {row}: {title}");
        let (_, text) = sections
            .iter()
            .find(|(h, _)| *h == heading)
            .unwrap_or_else(|| panic!("no section {heading}"));
        for name in names {
            let item = format!("- [`{name}`](sv::f64::{name}): ");
            assert!(text.contains(&item), "{item} not under {heading}:\n{text}");
            listed += 1;
        }
        if e.kind == EntryKind::Public && !e.doc.is_empty() {
            // Its meaning: the doc's first words.
            let words: String = e.doc[0]
                .chars()
                .take_while(|c| !"[]*_<\\`".contains(*c))
                .take(12)
                .collect();
            assert!(text.contains(&words), "{}: {words}", e.name);
        }
    }
    assert_eq!(
        doc.matches("\n- [`").count(),
        listed,
        "nothing else is listed"
    );
    assert_eq!(doc, crate_doc(&spec), "deterministic");
}

#[test]
fn the_conventions_and_the_legend_are_stated() {
    let spec = project();
    let doc = crate_doc(&spec);
    for layout in Layout::ALL {
        let row = format!("`{}` | `{:?}` |", layout.describe(), layout.index_map());
        assert!(doc.contains(&row), "{row}");
    }
    for part in [
        "`i j = k`",
        "`p' = q p q*`",
        "`q̇ = ½ (0, ω) ⊗ q`",
        "acts on column vectors",
        "row-major with rows and columns in the module's layout order",
        "`λ = 0` gives `q1`, `λ = 1` gives `q2`",
        "**The `table` module**",
        "(`try_normalize`, `try_inverse`, `try_from_rotation_matrix`)",
        "`std` (default)",
        "`libm`",
        "the `f32` arc cosine is an inline kernel",
        "`CONVENTIONS.md`",
        DOC_COMMAND,
        "cargo run --release -p quatspec-verify",
    ] {
        assert!(doc.contains(part), "{part}");
    }
    for line in legend(true) {
        assert!(doc.contains(&line), "{line}");
    }
    // Said once here, not in each function.
    assert_eq!(doc.matches("the costlier arm").count(), 1);
}

#[test]
fn a_function_without_a_row_is_listed_apart() {
    let spec = quatspec_core::parse_spec(
        "own.qspec",
        "/// Twice x.\npub fn twice(x: Scalar) -> Scalar {\n    2 * x\n}\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let doc = crate_doc(&spec);
    let sections = sections(&doc);
    let (_, text) = sections
        .iter()
        .find(|(h, _)| h == "Without a row")
        .unwrap_or_else(|| panic!("{doc}"));
    assert!(
        text.contains("- [`twice`](sv::f64::twice): Twice x."),
        "{text}"
    );
    assert!(!doc.contains("## Row "), "{doc}");
}

/// The paths a text names in code spans (`dir/file.ext`, `dir/`) that are not in the
/// repository at `root`, or that lead out of it.
fn missing_paths(text: &str, root: &Path) -> Vec<String> {
    let mut out = Vec::new();
    for (i, span) in text.split('`').enumerate() {
        let word = i % 2 == 1
            && span.contains('/')
            && !span.contains("::")
            && span.chars().all(|c| c.is_ascii_graphic());
        let outside = span.starts_with('/') || span.starts_with('~') || span.contains("..");
        // A file has an extension, a folder a trailing `/`; `geometry_msgs/Quaternion` is a
        // type.
        let last = span.rsplit('/').next().unwrap_or_default();
        if !word || !(outside || span.ends_with('/') || last.contains('.')) {
            continue;
        }
        if outside || !root.join(span).exists() {
            out.push(span.to_string());
        }
    }
    out
}

#[test]
fn the_path_checker_catches_paths_out_of_the_repository_and_to_nothing() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = "`core/spec/quaternions.qspec`, `codegen/src/lanes/`, `a b/c.d`, `sv::f64`, \
                `geometry_msgs/Quaternion`";
    assert!(missing_paths(text, &root).is_empty());
    // Mutants: a file that is not there (the lane forms' old path), an absolute path, one
    // that climbs out.
    let mutants = "`codegen/src/lanes.rs` `/tmp/quatspec-src` `../other/README.md`";
    assert_eq!(missing_paths(mutants, &root).len(), 3);
}

#[test]
fn the_documents_name_only_paths_of_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let spec = project();
    let mut texts = vec![
        ("crate doc".to_string(), crate_doc(&spec)),
        ("CONVENTIONS.md".to_string(), conventions(&spec, None)),
    ];
    texts.extend(generate_crate(&spec).into_iter().map(|(n, m)| (n, m.text)));
    for (name, text) in texts {
        let missing = missing_paths(&text, &root);
        assert!(missing.is_empty(), "{name}: {missing:?}");
    }
}
