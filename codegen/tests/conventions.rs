//! `CONVENTIONS.md` at the repository root is the rendering of the spec without an audit report:
//! regenerated in memory here, it must be the committed file byte for byte.

use std::path::{Path, PathBuf};
use std::process::Command;

use quatspec_codegen::docs::{conventions, read_audit, DOC_COMMAND};
use quatspec_codegen::sha256_hex;
use quatspec_core::layout::Layout;
use quatspec_core::EntryKind;

fn committed_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../CONVENTIONS.md")
}

fn rendering() -> String {
    let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
    conventions(&spec, None)
}

/// Where two texts first differ, as `line N` with both lines.
fn first_difference(committed: &str, fresh: &str) -> String {
    let mut a = committed.lines();
    let mut b = fresh.lines();
    let mut n = 1;
    loop {
        match (a.next(), b.next()) {
            (Some(x), Some(y)) if x == y => n += 1,
            (None, None) => return "the files differ only in their line endings".into(),
            (x, y) => {
                let cut = |s: Option<&str>| match s {
                    Some(s) if s.chars().count() > 300 => {
                        format!("{}...", s.chars().take(300).collect::<String>())
                    }
                    Some(s) => s.to_string(),
                    None => "(end of file)".into(),
                };
                return format!(
                    "first difference at line {n}:\n  committed: {}\n  generated: {}",
                    cut(x),
                    cut(y)
                );
            }
        }
    }
}

#[test]
fn committed_conventions_md_is_up_to_date() {
    let fresh = rendering();
    let path = committed_path();
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != fresh {
        let detail = if committed.is_empty() {
            format!("{} is missing or empty", path.display())
        } else {
            first_difference(&committed, &fresh)
        };
        panic!("CONVENTIONS.md is stale: run {DOC_COMMAND}\n{detail}");
    }
}

fn gen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_quatspec-gen"))
}

fn scratch(name: &str) -> PathBuf {
    let dir =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("conventions-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir.join(name)
}

#[test]
fn the_doc_command_writes_the_same_bytes() {
    let out = scratch("CONVENTIONS.md");
    let status = gen()
        .args(["doc", "--out"])
        .arg(&out)
        .status()
        .expect("run quatspec-gen");
    assert!(status.success());
    let written = std::fs::read_to_string(&out).expect("written");
    assert!(
        written == rendering(),
        "quatspec-gen doc differs from the library's rendering"
    );
    // Without --out it writes the same to standard output.
    let stdout = gen().arg("doc").output().expect("run quatspec-gen");
    assert!(stdout.status.success());
    assert!(stdout.stdout == written.as_bytes());
}

#[test]
fn the_doc_has_both_tables_and_says_how_it_is_made() {
    let doc = rendering();
    assert!(doc.contains(DOC_COMMAND));
    assert!(doc.contains("**without** the audit report"));
    for layout in ["sv", "vs"] {
        let start = doc
            .find(&format!("layout `{layout}`\n"))
            .unwrap_or_else(|| panic!("no table for {layout}"));
        let table = &doc[start..];
        assert!(table.contains("| Step | Description | Expression |"));
        for row in 1..=14 {
            assert!(
                table.contains(&format!("\n| {row} | ")),
                "{layout}: row {row}"
            );
        }
    }
    for lib in ["glam", "nalgebra", "Eigen", "scipy", "ROS"] {
        assert!(doc.contains(&format!("| {lib} |")), "{lib}");
    }
}

#[test]
fn doc_with_an_audit_report_adds_statuses() {
    let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
    let hash = sha256_hex(spec.source.as_bytes());
    let report = format!(
        r#"{{ "spec_sha256": "{hash}",
  "checks": [
    {{"row": 6, "layout": "sv", "scalar": "exact", "subject": "spec", "name": "mul_associative", "claim": "mul_associative equals mul(mul(a, b), c)", "status": "proved", "cases": 1, "undefined": 0, "failures": 0, "max_error": 0.0, "tolerance": 0.0}},
    {{"row": 8, "layout": "vs", "scalar": "f64", "subject": "spec", "name": "scalar_from_rotation_matrix_recovers", "claim": "scalar_from_rotation_matrix_recovers equals q.s", "status": "finding", "cases": 10009, "undefined": 0, "failures": 4961, "max_error": "NaN", "tolerance": 1e-14, "counterexample": {{"inputs": [{{"name": "q", "type": "Quat", "values": [0.0, 0.0, 0.0, 1.0]}}], "left": ["NaN"], "right": [1.0]}}, "holds_when": "q.s ≥ 0.01 and ‖q.v‖ ≥ 0.01"}}
  ] }}
"#
    );
    let path = scratch("audit.json");
    std::fs::write(&path, report).expect("write");
    let out = gen()
        .args(["doc", "--audit"])
        .arg(&path)
        .output()
        .expect("run quatspec-gen");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc = String::from_utf8(out.stdout).expect("UTF-8");
    assert!(doc.contains("proved (exact)"));
    assert!(doc.contains("**finding** (f64, false on 4961 of 10009 cases)"));
    assert!(doc.contains("`q = [0, 0, 0, 1]`"));
    assert!(
        doc.contains("It holds where q.s ≥ 0.01 and ‖q.v‖ ≥ 0.01."),
        "{doc}"
    );
    assert!(doc != rendering());

    // A report of another spec is refused.
    std::fs::write(&path, r#"{ "spec_sha256": "0", "checks": [] }"#).expect("write");
    let out = gen()
        .args(["doc", "--audit"])
        .arg(&path)
        .output()
        .expect("run quatspec-gen");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("rerun"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// The document renders for any valid spec (here the pipeline's `pass` and `run` examples),
/// with well-formed tables and closed math.
#[test]
fn doc_renders_for_other_specs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/examples");
    let mut files = Vec::new();
    for kind in ["pass", "run"] {
        let dir = root.join(kind);
        let entries = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()));
        files.extend(
            entries
                .map(|e| {
                    e.unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
                        .path()
                })
                .filter(|p| p.extension().is_some_and(|x| x == "qspec")),
        );
    }
    files.sort();
    assert!(files.len() >= 2, "{} example specs", files.len());
    for path in files {
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let name = path.display().to_string();
        // The pass and run examples are valid specs: one that stops parsing is an error here.
        let spec = quatspec_core::parse_spec_bytes(&name, &bytes)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let doc = conventions(&spec, None);
        for piece in doc.split("$`").skip(1) {
            let end = piece
                .find("`$")
                .unwrap_or_else(|| panic!("{name}: unclosed math"));
            assert!(!piece[..end].contains('|'), "{name}: {}", &piece[..end]);
        }
        // Every line of a table has as many cells as the table's header.
        let mut width = None;
        for line in doc.lines() {
            if !line.starts_with('|') {
                width = None;
                continue;
            }
            let cells = line.matches('|').count() - line.matches("\\|").count();
            assert_eq!(*width.get_or_insert(cells), cells, "{name}: {line}");
        }
    }
}

/// The project's spec with one more public entry, `probe`, whose body is `body`.
fn spec_with_probe(body: &str) -> quatspec_core::Spec {
    let text = format!(
        "{}\n/// A probe.\n#[row(1)]\npub fn probe(a: Scalar) -> Scalar {{\n    {body}\n}}\n",
        quatspec_core::SPEC_SOURCE
    );
    quatspec_core::parse_spec("probe.qspec", &text).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_long_sum_is_rendered_on_a_thread_with_room_for_it() {
    // 988 terms, within the spec's limit of 1,000 levels; on this test's thread (2 MiB) and on
    // `quatspec-gen`'s main thread (8 MiB) the rendering and the operation count overflowed it.
    let terms: Vec<String> = (2..990).map(|i| format!("a * {i}")).collect();
    let doc = conventions(&spec_with_probe(&terms.join(" + ")), None);
    assert!(doc.contains(r"+ a \cdot 989`"), "the last term is rendered");
}

#[test]
fn a_deep_formula_is_rendered_in_time_linear_in_its_depth() {
    // A Horner form 64 deep: the rendering of a product rendered both factors twice, so its
    // time doubled with every level (40 levels ran for minutes); now it takes a fraction of
    // a second. The bound below is a hundred times that, not a measurement of speed.
    let mut e = String::from("a");
    for _ in 0..64 {
        e = format!("({e} * a + 1)");
    }
    let spec = spec_with_probe(&e);
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(conventions(&spec, None));
    });
    let doc = rx
        .recv_timeout(std::time::Duration::from_secs(60))
        .expect("rendering a 64-deep Horner form took over a minute");
    assert!(doc.contains("`probe`"));
}

/// Cells of Markdown tables: the number of cells of every table line is its header's.
fn check_tables(doc: &str) {
    let mut width = None;
    for (n, line) in doc.lines().enumerate() {
        if !line.starts_with('|') {
            width = None;
            continue;
        }
        let mut cells = 0;
        let mut prev = ' ';
        for c in line.chars() {
            if c == '|' && prev != '\\' {
                cells += 1;
            }
            prev = c;
        }
        match width {
            None => width = Some(cells),
            Some(w) => assert_eq!(w, cells, "line {}: {line}", n + 1),
        }
    }
}

#[test]
fn renders_both_tables_with_every_row_and_entry() {
    let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
    let doc = conventions(&spec, None);
    check_tables(&doc);
    for layout in Layout::ALL {
        let head = format!("layout `{}`\n", layout.name());
        let start = doc.find(&head).expect("table section");
        let table = &doc[start..];
        for row in 1..=14 {
            assert!(table.contains(&format!("\n| {row} | ")), "row {row}");
        }
    }
    for e in &spec.entries {
        match e.kind {
            EntryKind::Public => assert!(doc.contains(&format!("`{}`: $`", e.name))),
            EntryKind::Literal => assert!(doc.contains(&format!("`table::{}`", e.name))),
            _ => {}
        }
        if let Some(c) = &e.checked {
            assert!(doc.contains(&format!("| `{}` | checked", c.name)));
        }
        if !e.jacobians.is_empty() {
            let name = quatspec_core::check::jacobians_name(&e.name, e.jacobians.len());
            let row = format!("| `{name}` | `{}` with its Jacobian", e.name);
            assert!(doc.contains(&row), "{row}");
        }
    }
    // No kind names an empty guard.
    assert!(!doc.contains("unless $``$"));
    // Deterministic.
    assert_eq!(doc, conventions(&spec, None));
    // Every math span is closed and holds no backtick or pipe.
    for piece in doc.split("$`").skip(1) {
        let end = piece.find("`$").expect("closed math");
        let tex = &piece[..end];
        assert!(!tex.contains('|'), "{tex}");
    }
}

#[test]
fn the_conventions_are_evaluated_from_the_spec() {
    let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
    let doc = conventions(&spec, None);
    assert!(doc.contains("i \\otimes j = k"), "Hamilton: i j = k");
    assert!(doc.contains("j \\otimes i = -k"));
    assert!(doc.contains("i \\otimes i = -1"));
    // A quarter turn about z maps x to y.
    assert!(doc.contains("to $`\\begin{pmatrix} 0 \\\\ 1 \\\\ 0 \\end{pmatrix}`$"));
}

#[test]
fn renders_the_audit_per_row() {
    let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
    let a = read_audit(&report_of(&sha256_hex(spec.source.as_bytes())), &spec)
        .unwrap_or_else(|e| panic!("{e}"));
    let doc = conventions(&spec, Some(&a));
    check_tables(&doc);
    assert!(doc.contains("**finding** (exact)"));
    assert!(doc.contains("passed (f64, 10009 cases, 2 undefined, max error 1.5e-16"));
    assert!(doc.contains("**FAILED** (f64"));
    assert!(doc.contains("`a = [1, 0, 0, 0]`"));
    assert!(
        doc.contains("| `x \"quoted\" \\| piped` |"),
        "the claim in its cell"
    );
    assert_ne!(doc, conventions(&spec, None));
}

/// A report of three checks of rows 5 and 6: a finding with a counterexample, a check passed
/// with a quoted claim, a failed check.
fn report_of(hash: &str) -> String {
    format!(
        r#"{{ "spec_sha256": "{hash}",
  "checks": [
    {{"row": 5, "layout": "sv", "scalar": "exact", "subject": "spec", "name": "cross_as_written", "claim": "cross_as_written equals (0, cross(a.v, b.v))", "status": "finding", "cases": 1, "undefined": 0, "failures": 1, "max_error": 0.0, "tolerance": 0.0, "counterexample": {{"inputs": [{{"name": "a", "type": "Quat", "values": [1.0, 0.0, 0.0, 0.0]}}], "left": ["NaN"], "right": [1.0]}}, "holds_when": "a and b pure (s = 0)"}},
    {{"row": 5, "layout": "sv", "scalar": "f64", "subject": "code", "name": "cross", "claim": "x \"quoted\" | piped", "status": "passed", "cases": 10009, "undefined": 2, "failures": 0, "max_error": 1.5e-16, "tolerance": "NaN"}},
    {{"row": 6, "layout": "vs", "scalar": "f64", "subject": "code", "name": "mul", "claim": "mul equals mul", "status": "failed", "cases": 9, "undefined": 0, "failures": 9, "max_error": 1e0, "tolerance": 1e-15, "counterexample": {{"inputs": [], "left": [1.0], "right": ["-inf"]}}}}
  ] }}
"#
    )
}

/// A report with the checks of `mul`'s implementation: proved exactly on `sv`, passed on `vs`,
/// and a failed finiteness check.
fn implementation_report(hash: &str) -> String {
    let check = |layout: &str, scalar: &str, claim: &str, status: &str| {
        format!(
            r#"{{"row": 6, "layout": "{layout}", "scalar": "{scalar}", "subject": "spec", "name": "mul", "claim": "{claim}", "status": "{status}", "cases": 10009, "undefined": 0, "failures": 0, "max_error": 0.0, "tolerance": 0.0}}"#
        )
    };
    let equal = "mul as generated (mul_paired) equals its definition";
    let checks = [
        check("sv", "exact", equal, "proved"),
        check(
            "vs",
            "f64",
            &format!("{equal} where the definition is finite"),
            "passed",
        ),
        check(
            "vs",
            "f64",
            "mul as generated is finite wherever its definition is",
            "failed",
        ),
        check("vs", "f64", "mul equals something else", "passed"),
    ];
    format!(
        r#"{{ "spec_sha256": "{hash}", "checks": [{}] }}"#,
        checks.join(",\n")
    )
}

#[test]
fn implementations_are_listed_with_the_audits_check() {
    let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
    // Without a report: each implementation, with its doc, and what the audit does for it.
    let doc = conventions(&spec, None);
    for e in spec.entries.iter().filter(|e| e.implementation.is_some()) {
        let imp = &spec.entries[e.implementation.unwrap_or_default()];
        let item = format!(
            "- `{}` computes `{}`: {} ",
            e.name,
            imp.name,
            imp.doc.join(" ")
        );
        assert!(doc.contains(&item), "{item}");
        assert!(doc.contains(&format!(
            "| `{}` | public, computed as `{}` |",
            e.name, imp.name
        )));
    }
    assert!(doc.contains("proved exactly where both are polynomial, and tested numerically"));
    let mul = doc
        .lines()
        .find(|l| l.starts_with("- `mul` computes `mul_paired`: "))
        .unwrap_or_else(|| panic!("no mul"));
    // Its formula, in both layouts' notation.
    assert!(
        mul.contains(r"\operatorname{mul\_paired}(a, b) = "),
        "{mul}"
    );
    assert!(
        !doc.contains("  - `mul as generated"),
        "no statuses without a report"
    );
    // With one: the statuses of the checks of the implementation against its definition.
    let hash = sha256_hex(spec.source.as_bytes());
    let report = read_audit(&implementation_report(&hash), &spec).unwrap_or_else(|e| panic!("{e}"));
    let doc = conventions(&spec, Some(&report));
    check_tables(&doc);
    let start = doc
        .find("\n- `mul` computes `mul_paired`: ")
        .unwrap_or_else(|| panic!("no mul"));
    let lines: Vec<&str> = doc[start + 1..].lines().skip(1).take(3).collect();
    assert_eq!(
        lines,
        [
            "  - `mul as generated (mul_paired) equals its definition`: `sv`: proved (exact); \
             `vs`: —",
            "  - `mul as generated (mul_paired) equals its definition where the definition is \
             finite`: `sv`: —; `vs`: passed (f64, 10009 cases, max error 0, tolerance 0)",
            "  - `mul as generated is finite wherever its definition is`: `sv`: —; `vs`: \
             **FAILED** (f64, 10009 cases, max error 0, tolerance 0)",
        ]
    );
    // An implementation the report has no check of says so.
    let rotate = doc
        .find("\n- `rotate` computes `rotate_factored`: ")
        .unwrap_or_else(|| panic!("no rotate"));
    let next = doc[rotate + 1..].lines().nth(1).unwrap_or_default();
    assert_eq!(
        next,
        "  - The audit report has no check of `rotate_factored` against the definition."
    );
}

#[test]
fn functions_without_a_row_have_a_section() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/examples/run/own_spec.qspec"
    );
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let spec =
        quatspec_core::parse_spec_bytes("own_spec.qspec", &bytes).unwrap_or_else(|e| panic!("{e}"));
    let doc = conventions(&spec, None);
    let start = doc
        .find("### Functions without a row\n")
        .unwrap_or_else(|| panic!("{doc}"));
    let section = &doc[start..doc[start..].find("\n## ").map_or(doc.len(), |i| start + i)];
    for name in ["midpoint", "length", "distance"] {
        assert!(
            section.contains(&format!("| `{name}` | public")),
            "{name}: {section}"
        );
    }
    assert!(
        section.contains("- `length` computes `length_scaled`: "),
        "{section}"
    );
    // An implementation is not a helper.
    assert!(!doc.contains("- `length_scaled`"), "{doc}");
}
