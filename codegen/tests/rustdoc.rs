//! The rustdoc of the generated functions: rustdoc reads none of its text as a link, a
//! function without a row has no row label, and each function states its row, definition,
//! operation count and, for the project's spec, the error the audit measured of it.

use quatspec_codegen::{
    generate_crate, generate_module, MathBackend, Provenance, Scalar, Selection,
};
use quatspec_core::accuracy::Accuracy;
use quatspec_core::report;
use quatspec_core::{EntryKind, Layout};

/// The paragraphs of the doc comments (`///`) of a generated file, outside fenced code blocks.
fn doc_paragraphs(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut paragraph: Vec<&str> = Vec::new();
    let mut fenced = false;
    for line in text.lines() {
        let doc = line
            .trim_start()
            .strip_prefix("///")
            .map(|d| d.strip_prefix(' ').unwrap_or(d));
        match doc {
            Some(d) if d.starts_with("```") => fenced = !fenced,
            Some(d) if !fenced && !d.trim().is_empty() => {
                paragraph.push(d);
                continue;
            }
            _ => {}
        }
        if !paragraph.is_empty() {
            out.push(paragraph.join("\n"));
            paragraph.clear();
        }
    }
    if !paragraph.is_empty() {
        out.push(paragraph.join("\n"));
    }
    out
}

/// The brackets of `paragraph` that rustdoc would read as part of a link: outside a code span
/// (between single backticks) and not escaped with `\`.
fn unescaped_brackets(paragraph: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut code = false;
    let mut prev = ' ';
    for (i, c) in paragraph.char_indices() {
        match c {
            '`' => code = !code,
            '[' | ']' if !code && prev != '\\' => {
                let from = paragraph[..i]
                    .char_indices()
                    .rev()
                    .nth(20)
                    .map_or(0, |(j, _)| j);
                found.push(paragraph[from..].chars().take(50).collect());
            }
            _ => {}
        }
        prev = c;
    }
    found
}

fn brackets_of(text: &str) -> Vec<String> {
    doc_paragraphs(text)
        .iter()
        .flat_map(|p| unescaped_brackets(p))
        .collect()
}

#[test]
fn the_bracket_checker_catches_what_rustdoc_would_read_as_a_link() {
    // Mutants: an unescaped `[v×]`, one between two code spans, one after a code span that
    // closed on the line before.
    assert_eq!(brackets_of("/// R = 1 + 2s[v×]\nfn f() {}").len(), 2);
    assert_eq!(brackets_of("/// `a` [b] `c`\n").len(), 2);
    assert_eq!(brackets_of("/// `a\n/// b` [c]\n").len(), 2);
    assert_eq!(brackets_of("/// a\n///\n/// [b]\n").len(), 2);
    // Not links: escaped, in a code span (over two lines too), in a fenced block.
    assert!(brackets_of("/// 2s\\[v×\\] and `[v×]` and `[x,\n/// y]`\n").is_empty());
    assert!(brackets_of("/// ```text\n/// [[1, 0], [0, 1]]\n/// ```\n").is_empty());
}

#[test]
fn no_doc_text_of_the_crate_reads_as_a_link() {
    let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
    for (name, module) in generate_crate(&spec) {
        let found = brackets_of(&module.text);
        assert!(found.is_empty(), "{name}: {found:#?}");
        // The table's `[v×]` is there, escaped.
        assert!(
            module
                .text
                .contains("R = 1 + 2s\\[v×\\] + 2\\[v×\\]\\[v×\\]"),
            "{name}"
        );
    }
}

/// The doc comment lines of the top-level function `name` of a generated file.
fn rustdoc_of(text: &str, name: &str) -> Vec<String> {
    let head = format!("pub fn {name}(");
    let end = text
        .lines()
        .position(|l| l.starts_with(&head))
        .unwrap_or_else(|| panic!("no function {name}"));
    let lines: Vec<&str> = text.lines().take(end).collect();
    let start = lines
        .iter()
        .rposition(|l| !l.starts_with("///") && !l.starts_with("#["))
        .map_or(0, |i| i + 1);
    lines[start..end]
        .iter()
        .filter_map(|l| l.strip_prefix("///"))
        .map(|l| l.strip_prefix(' ').unwrap_or(l).to_string())
        .collect()
}

#[test]
fn a_function_states_its_row_definition_implementation_and_operations() {
    let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
    let modules = generate_crate(&spec);
    let (_, sv_f32) = modules
        .iter()
        .find(|(n, _)| n == "sv_f32.rs")
        .unwrap_or_else(|| panic!("no sv_f32.rs"));
    let doc = rustdoc_of(&sv_f32.text, "mul");
    let mul = spec.entry("mul").unwrap_or_else(|| panic!("mul"));
    assert_eq!(
        doc[0],
        format!("Table row 6 (Multiplication): {}", mul.doc[0])
    );
    let text = doc.join("\n");
    for part in [
        format!(
            "Definition (`core/spec/quaternions.qspec`, entry `mul`, line {}):\n\n```text\n{}\n```",
            mul.pos.line, mul.formula
        ),
        "Computed as `mul_paired`, which the audit proves equal to the definition".into(),
        "Layout `sv`: a quaternion is stored `[s, x, y, z]`".into(),
    ] {
        assert!(text.contains(&part), "{part}\nnot in\n{text}");
    }
    let ops: Vec<&String> = doc.iter().filter(|l| l.starts_with("Operations")).collect();
    assert_eq!(ops.len(), 1, "{text}");
    assert!(
        ops[0].chars().count() < 80 && ops[0].ends_with('.'),
        "{}",
        ops[0]
    );
    assert!(
        !text.contains("costlier"),
        "the long explanation is the crate doc's"
    );
    // The lane form's sentence stays.
    assert!(text.contains("On x86-64 the four components are computed at once with SSE2"));
}

#[test]
fn a_function_without_a_row_has_no_row_label() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/examples/run/own_spec.qspec"
    );
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let spec =
        quatspec_core::parse_spec_bytes("own_spec.qspec", &bytes).unwrap_or_else(|e| panic!("{e}"));
    let module = generate_module(
        &spec,
        Layout::Vs,
        Scalar::F64,
        MathBackend::Std,
        &Selection::default(),
        &Provenance {
            spec_file: "own_spec.qspec".into(),
            command: "test".into(),
        },
    );
    for name in ["midpoint", "length", "distance"] {
        let doc = rustdoc_of(&module.text, name);
        let e = spec.entry(name).unwrap_or_else(|| panic!("{name}"));
        assert_eq!(
            doc[0], e.doc[0],
            "{name}: the first line is the entry's own"
        );
        let text = doc.join("\n");
        assert!(
            !text.contains("Table row") && !text.contains("Helper"),
            "{text}"
        );
    }
    let length = rustdoc_of(&module.text, "length").join("\n");
    assert!(length.contains("Computed as `length_scaled`"), "{length}");
}

/// The rustdoc of every public function and checked variant of the project, in each module of
/// the crate, by (module file, function name).
fn crate_rustdoc() -> Vec<(String, String, Vec<String>)> {
    let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
    let mut out = Vec::new();
    for (file, module) in generate_crate(&spec) {
        for e in spec.entries.iter().filter(|e| e.kind == EntryKind::Public) {
            let names = std::iter::once(&e.name).chain(e.checked.as_ref().map(|c| &c.name));
            for name in names {
                out.push((file.clone(), name.clone(), rustdoc_of(&module.text, name)));
            }
        }
    }
    out
}

#[test]
fn each_function_quotes_its_committed_measured_error() {
    let accuracy =
        Accuracy::from_json(quatspec_core::ACCURACY_SOURCE).unwrap_or_else(|e| panic!("{e}"));
    let mut quoted = 0;
    for (file, name, doc) in crate_rustdoc() {
        let layout = if file.starts_with("sv") {
            Layout::Sv
        } else {
            Layout::Vs
        };
        let scalar = if file.contains("f32") {
            report::Scalar::F32
        } else {
            report::Scalar::F64
        };
        let lines: Vec<&String> = doc
            .iter()
            .filter(|l| l.starts_with("Measured error"))
            .collect();
        assert_eq!(lines.len(), 1, "{file} {name}: {doc:#?}");
        let want = match accuracy.of_function(&name, layout, scalar) {
            Some(m) => {
                quoted += 1;
                format!(
                    "Measured error: at most {} ulp (`{}`, `{}`; {} ",
                    m.worst_ulp,
                    scalar.name(),
                    layout.name(),
                    m.checks
                )
            }
            None => "Measured error: no check of the audit measures it yet.".into(),
        };
        assert!(
            lines[0].starts_with(&want),
            "{file} {name}: {} is not {want}",
            lines[0]
        );
    }
    // Every measurement of the file is quoted by the function it measures.
    assert_eq!(quoted, accuracy.functions.len());
    // One figure, read back: `mul` in `sv::f32`.
    let m = accuracy
        .of_function("mul", Layout::Sv, report::Scalar::F32)
        .unwrap_or_else(|| panic!("mul is measured"));
    let (_, _, doc) = crate_rustdoc()
        .into_iter()
        .find(|(f, n, _)| f == "sv_f32.rs" && n == "mul")
        .unwrap_or_else(|| panic!("no mul"));
    assert!(doc.contains(&format!(
        "Measured error: at most {} ulp (`f32`, `sv`; {} check{} of the audit).",
        m.worst_ulp,
        m.checks,
        if m.checks == 1 { "" } else { "s" }
    )));
}

#[test]
fn emit_quotes_the_measurements_of_the_projects_spec_only() {
    let gen = env!("CARGO_BIN_EXE_quatspec-gen");
    let emit = |extra: &[&str]| {
        let out = std::process::Command::new(gen)
            .args([
                "emit",
                "--layout",
                "vs",
                "--scalar",
                "f64",
                "--functions",
                "mul,try_normalize",
            ])
            .args(extra)
            .output()
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap_or_else(|e| panic!("{e}"))
    };
    let project = emit(&[]);
    assert_eq!(
        project.matches("\n/// Measured error: ").count(),
        3,
        "{project}"
    );
    assert!(project.contains("\n//! - *Measured error*: "));
    let spec = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../core/spec/quaternions.qspec"
    );
    let other = emit(&["--spec", spec]);
    assert!(!other.contains("Measured error"), "{other}");
    assert!(other.contains("\n//! - *Operations*: "));
}
