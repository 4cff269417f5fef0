//! Examples of the pipeline, in the style of Cranelift ISLE's `isle_examples/{pass,fail,run}`:
//!
//! - `examples/pass/*.qspec` must parse and type-check, and generate a module that is valid Rust
//!   for every layout and scalar type;
//! - `examples/fail/*.qspec` must be rejected with the error their leading comment lines give:
//!   `// error: <part of the message>` and `// at: <line>:<col>`;
//! - `examples/run/<name>.qspec` is generated for every layout and scalar type with
//!   [`MathBackend::Std`], compiled by `rustc` (`$RUSTC` if set) together with `<name>_main.rs`,
//!   and run: the main file's assertions decide. It sees `mod generated`, `mod scalar_only` (the
//!   same spec generated with `Selection::scalar_only`: no SSE2 bodies), `type T` (the scalar
//!   type) and `const LAYOUT: &str` (`"sv"` or `"vs"`).
//!
//! The empty file and non-UTF-8 input cannot carry a comment header, so they are tested here
//! directly. Files are taken in sorted order, and every failure of a folder is reported, not just
//! the first.

use std::ffi::OsString;
use std::fs;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::process::Command;

use quatspec_codegen::{
    generate_crate, generate_measured_module, generate_module, project_accuracy, MathBackend,
    Module, Provenance, Scalar, Selection,
};
use quatspec_core::{parse_spec, parse_spec_bytes, Layout, Pos, Spec, SpecError};

fn examples_dir(kind: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/examples")
        .join(kind)
}

/// The files of `examples/<kind>` whose names end in `suffix`, sorted.
fn example_files(kind: &str, suffix: &str) -> Vec<PathBuf> {
    let dir = examples_dir(kind);
    let mut files: Vec<PathBuf> = fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|entry| {
            entry
                .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
                .path()
        })
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.ends_with(suffix))
        })
        .collect();
    files.sort();
    assert!(
        !files.is_empty(),
        "no `*{suffix}` files in {}",
        dir.display()
    );
    files
}

/// The name an example has in errors and headers: `pass/let_bindings.qspec`.
fn example_name(kind: &str, path: &Path) -> String {
    let file = path.file_name().unwrap_or_default().to_string_lossy();
    format!("{kind}/{file}")
}

/// Reads and checks a spec; a panic of the checker is an error of the example too.
fn check(name: &str, bytes: &[u8]) -> Result<std::result::Result<Spec, SpecError>, String> {
    catch_unwind(|| parse_spec_bytes(name, bytes)).map_err(|p| panic_text(p.as_ref()))
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    let msg = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into());
    format!("panicked: {msg}")
}

fn selection(scalar_only: bool) -> Selection {
    Selection {
        functions: None,
        table: true,
        scalar_only,
        batch: false,
    }
}

fn provenance(name: &str) -> Provenance {
    Provenance {
        spec_file: name.to_string(),
        command: "cargo test -p quatspec-codegen --test examples".into(),
    }
}

fn generate(spec: &Spec, name: &str, layout: Layout, scalar: Scalar) -> Result<Module, String> {
    generate_with(spec, name, layout, scalar, false)
}

fn generate_with(
    spec: &Spec,
    name: &str,
    layout: Layout,
    scalar: Scalar,
    scalar_only: bool,
) -> Result<Module, String> {
    catch_unwind(AssertUnwindSafe(|| {
        generate_module(
            spec,
            layout,
            scalar,
            MathBackend::Std,
            &selection(scalar_only),
            &provenance(name),
        )
    }))
    .map_err(|p| format!("generation {}", panic_text(p.as_ref())))
}

fn report(kind: &str, failures: &[String], total: usize) {
    assert!(
        failures.is_empty(),
        "{} of {total} {kind} examples failed:\n\n{}\n",
        failures.len(),
        failures.join("\n\n")
    );
}

#[test]
fn pass_examples_check_and_generate_valid_rust() {
    let files = example_files("pass", ".qspec");
    let mut failures = Vec::new();
    for path in &files {
        let name = example_name("pass", path);
        let bytes = fs::read(path).unwrap_or_else(|e| panic!("cannot read {name}: {e}"));
        let spec = match check(&name, &bytes) {
            Ok(Ok(spec)) => spec,
            Ok(Err(e)) => {
                failures.push(format!("{name}: expected to check, but:\n  {e}"));
                continue;
            }
            Err(p) => {
                failures.push(format!("{name}: the checker {p}"));
                continue;
            }
        };
        for layout in Layout::ALL {
            for scalar in Scalar::ALL {
                let config = format!("{name} ({}, {})", layout.name(), scalar.name());
                match generate(&spec, &name, layout, scalar) {
                    Ok(m) => {
                        if let Err(e) = syn::parse_file(&m.text) {
                            failures.push(format!("{config}: the module is not valid Rust: {e}"));
                        }
                    }
                    Err(e) => failures.push(format!("{config}: {e}")),
                }
            }
        }
    }
    report("pass", &failures, files.len());
}

/// What a fail example expects: a part of the message and the position.
struct Expected {
    message: String,
    pos: Pos,
}

/// The `// error: ..` and `// at: line:col` lines of the comment block a fail example starts with.
fn expected(text: &str) -> Result<Expected, String> {
    let mut message = None;
    let mut pos = None;
    for line in text.lines().take_while(|l| l.starts_with("//")) {
        if let Some(m) = line.strip_prefix("// error:") {
            let m = m.trim();
            if m.is_empty() {
                return Err("`// error:` without a message".into());
            }
            message = Some(m.to_string());
        } else if let Some(at) = line.strip_prefix("// at:") {
            let parsed = at
                .trim()
                .split_once(':')
                .and_then(|(l, c)| Some(Pos::new(l.parse().ok()?, c.parse().ok()?)));
            match parsed {
                Some(p) => pos = Some(p),
                None => return Err(format!("cannot read `{line}`: expected `// at: line:col`")),
            }
        }
    }
    match (message, pos) {
        (Some(message), Some(pos)) => Ok(Expected { message, pos }),
        _ => Err("the file must start with `// error: <message>` and `// at: <line>:<col>`".into()),
    }
}

#[test]
fn fail_examples_report_their_error_at_its_place() {
    let files = example_files("fail", ".qspec");
    let mut failures = Vec::new();
    for path in &files {
        let name = example_name("fail", path);
        let bytes = fs::read(path).unwrap_or_else(|e| panic!("cannot read {name}: {e}"));
        let want = match expected(&String::from_utf8_lossy(&bytes)) {
            Ok(w) => w,
            Err(e) => {
                failures.push(format!("{name}: {e}"));
                continue;
            }
        };
        let err = match check(&name, &bytes) {
            Ok(Err(e)) => e,
            Ok(Ok(_)) => {
                failures.push(format!(
                    "{name}: accepted, but expected `{}` at {}:{}",
                    want.message, want.pos.line, want.pos.col
                ));
                continue;
            }
            Err(p) => {
                failures.push(format!("{name}: the checker {p}"));
                continue;
            }
        };
        let display = format!(
            "{name}:{}:{}: error: {}",
            err.pos.line, err.pos.col, err.message
        );
        if err.file != name
            || err.pos != want.pos
            || !err.message.contains(&want.message)
            || err.to_string() != display
        {
            failures.push(format!(
                "{name}: expected `{}` at {}:{}, got\n  {err}",
                want.message, want.pos.line, want.pos.col
            ));
        }
    }
    report("fail", &failures, files.len());
}

#[test]
fn an_empty_spec_is_rejected_at_its_start() {
    for text in ["", "\n", " \t\n\n  "] {
        let as_text = parse_spec("fail/empty.qspec", text);
        let as_bytes = parse_spec_bytes("fail/empty.qspec", text.as_bytes());
        for result in [as_text, as_bytes] {
            let e = result.expect_err("an empty spec must be rejected");
            assert_eq!(e.pos, Pos::new(1, 1), "{text:?}: {e}");
            assert!(e.message.contains("the spec is empty"), "{text:?}: {e}");
            assert!(
                e.to_string()
                    .starts_with("fail/empty.qspec:1:1: error: the spec is empty"),
                "{e}"
            );
        }
    }
}

#[test]
fn non_utf8_bytes_are_rejected_where_they_are() {
    let cases: [(&[u8], Pos); 4] = [
        // In a comment after a two-byte character: columns count characters, not bytes.
        (
            b"#[row(1)]\npub fn f(x: Scalar) -> Scalar {\n    x // \xcf\x89 \xff\n}\n",
            Pos::new(3, 12),
        ),
        // In an identifier, in a spec that is otherwise fine.
        (
            b"#[row(1)]\npub fn f(x: Scalar) -> Scalar {\n    x\n}\n\n#[row(2)]\npub fn g\xc0(x: Scalar) -> Scalar {\n    x\n}\n",
            Pos::new(7, 9),
        ),
        // A two-byte character cut off at the end of the file.
        (
            b"#[row(1)]\npub fn f(x: Scalar) -> Scalar {\n    x\n}\n// \xcf",
            Pos::new(5, 4),
        ),
        // The very first byte.
        (b"\xfe#[row(1)]\n", Pos::new(1, 1)),
    ];
    for (bytes, pos) in cases {
        let e = parse_spec_bytes("fail/non_utf8.qspec", bytes)
            .expect_err("non-UTF-8 input must be rejected");
        assert_eq!(e.pos, pos, "{e}");
        assert!(e.message.contains("not valid UTF-8"), "{e}");
        assert_eq!(e.file, "fail/non_utf8.qspec");
    }
}

/// The crate root of a run example: the generated module, the same without SSE2 bodies, `T`,
/// `LAYOUT`, then the main file.
fn crate_root(
    spec_name: &str,
    main_name: &str,
    (module, scalar_only): (&str, &str),
    layout: Layout,
    scalar: Scalar,
    main: &str,
) -> String {
    format!(
        "// Test program of codegen/tests/examples.rs: {spec_name} for layout {layout}, scalar \
         {scalar}, with {main_name}.\n\n\
         #[allow(dead_code)]\n\
         mod generated {{\n{module}}}\n\n\
         #[allow(dead_code)]\n\
         mod scalar_only {{\n{scalar_only}}}\n\n\
         #[allow(dead_code)]\n\
         type T = {scalar};\n\
         #[allow(dead_code)]\n\
         const LAYOUT: &str = \"{layout}\";\n\n\
         {main}",
        layout = layout.name(),
        scalar = scalar.name(),
    )
}

fn rustc() -> OsString {
    std::env::var_os("RUSTC")
        .filter(|r| !r.is_empty())
        .unwrap_or_else(|| "rustc".into())
}

/// Compiles `source` in `dir` and runs the program.
fn build_and_run(rustc: &OsString, dir: &Path, source: &str) -> Result<(), String> {
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let main_rs = dir.join("main.rs");
    fs::write(&main_rs, source).map_err(|e| format!("cannot write {}: {e}", main_rs.display()))?;
    let exe = dir.join(format!("example{}", std::env::consts::EXE_SUFFIX));
    let out = Command::new(rustc)
        .args([
            "--edition",
            "2021",
            "--crate-type",
            "bin",
            "--crate-name",
            "example",
        ])
        .arg("-o")
        .arg(&exe)
        .arg(&main_rs)
        .output()
        .map_err(|e| format!("cannot run {}: {e}", rustc.to_string_lossy()))?;
    if !out.status.success() {
        return Err(format!(
            "rustc failed ({}) on {}:\n{}",
            out.status,
            main_rs.display(),
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let run = Command::new(&exe)
        .env("RUST_BACKTRACE", "0")
        .output()
        .map_err(|e| format!("cannot run {}: {e}", exe.display()))?;
    if !run.status.success() {
        return Err(format!(
            "the program failed ({}), source {}:\n{}{}",
            run.status,
            main_rs.display(),
            String::from_utf8_lossy(&run.stdout),
            String::from_utf8_lossy(&run.stderr)
        ));
    }
    Ok(())
}

#[test]
fn run_examples_compile_and_pass_their_asserts() {
    let rustc = rustc();
    let root = std::env::temp_dir().join(format!(
        "quatspec-codegen-examples-run-{}",
        std::process::id()
    ));
    let _ = fs::remove_dir_all(&root);
    let files = example_files("run", ".qspec");
    let mut failures = Vec::new();
    // Every main file belongs to a spec.
    for main in example_files("run", "_main.rs") {
        let file = main.file_name().unwrap_or_default().to_string_lossy();
        let spec = main.with_file_name(file.replace("_main.rs", ".qspec"));
        if !spec.exists() {
            failures.push(format!("run/{file}: no spec {}", spec.display()));
        }
    }
    let mut programs = 0;
    for path in &files {
        let name = example_name("run", path);
        let stem = path.file_stem().unwrap_or_default().to_string_lossy();
        let main_path = path.with_file_name(format!("{stem}_main.rs"));
        let main_name = example_name("run", &main_path);
        let main = match fs::read_to_string(&main_path) {
            Ok(m) => m,
            Err(e) => {
                failures.push(format!(
                    "{name}: cannot read its main file {main_name}: {e}"
                ));
                continue;
            }
        };
        let bytes = fs::read(path).unwrap_or_else(|e| panic!("cannot read {name}: {e}"));
        let spec = match check(&name, &bytes) {
            Ok(Ok(spec)) => spec,
            Ok(Err(e)) => {
                failures.push(format!("{name}: expected to check, but:\n  {e}"));
                continue;
            }
            Err(p) => {
                failures.push(format!("{name}: the checker {p}"));
                continue;
            }
        };
        for layout in Layout::ALL {
            for scalar in [Scalar::F32, Scalar::F64] {
                programs += 1;
                let config = format!("{name} ({}, {})", layout.name(), scalar.name());
                let modules = generate(&spec, &name, layout, scalar).and_then(|m| {
                    generate_with(&spec, &name, layout, scalar, true).map(|s| (m, s))
                });
                let (module, scalar_only) = match modules {
                    Ok(m) => m,
                    Err(e) => {
                        failures.push(format!("{config}: {e}"));
                        continue;
                    }
                };
                let dir = root.join(format!("{stem}_{}_{}", layout.name(), scalar.name()));
                let source = crate_root(
                    &name,
                    &main_name,
                    (&module.text, &scalar_only.text),
                    layout,
                    scalar,
                    &main,
                );
                if let Err(e) = build_and_run(&rustc, &dir, &source) {
                    failures.push(format!("{config}: {e}"));
                }
            }
        }
    }
    if failures.is_empty() {
        let _ = fs::remove_dir_all(&root);
    }
    report("run", &failures, programs);
}

/// The first line where two texts differ, for a readable failure.
fn first_difference(a: &str, b: &str) -> String {
    let mut lines_b = b.lines();
    for (i, la) in a.lines().enumerate() {
        match lines_b.next() {
            Some(lb) if lb == la => {}
            other => return format!("line {}: {la:?} vs {:?}", i + 1, other.unwrap_or("")),
        }
    }
    "one text is a prefix of the other".into()
}

#[test]
fn a_long_expression_is_generated_on_threads_with_room_for_it() {
    // 600 terms, each written in place: the emitter, syn's tree and prettyplease recurse once
    // per term. On a spawned thread's default 2 MiB stack 120 terms overflowed it, which
    // aborts the build script with no word of where.
    let terms: Vec<String> = (2..602).map(|i| format!("a * {i}")).collect();
    let text = format!(
        "{}\n/// A long sum.\n#[row(1)]\npub fn sum_probe(a: Scalar) -> Scalar {{\n    {}\n}}\n",
        quatspec_core::SPEC_SOURCE,
        terms.join(" + ")
    );
    let spec = parse_spec("long.qspec", &text).unwrap_or_else(|e| panic!("{e}"));
    let parsed = generate_crate(&spec);
    assert_eq!(parsed.len(), 4);
    for (name, m) in &parsed {
        assert!(m.text.contains("pub fn sum_probe("), "{name}");
        assert!(m.text.contains("a * 601.0"), "{name}");
    }
}

#[test]
fn generating_the_project_spec_twice_gives_identical_text() {
    let parse = || quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
    let first = generate_crate(&parse());
    // The second run parses again on another thread and generates each module alone, in
    // another order, without the threads and shared expansions of `generate_crate`: any
    // dependence of the text on those, or on state left by an earlier module, shows here.
    let second = std::thread::spawn(move || {
        let spec = parse();
        let accuracy = project_accuracy().unwrap_or_else(|e| panic!("{e}"));
        let prov = Provenance::crate_build();
        let sel = Selection {
            functions: None,
            table: true,
            scalar_only: false,
            batch: true,
        };
        let mut modules: Vec<(String, Module)> = Vec::new();
        for scalar in Scalar::ALL.iter().rev() {
            for layout in Layout::ALL.iter().rev() {
                let name = quatspec_codegen::module_file_name(*layout, *scalar);
                let m = generate_measured_module(
                    &spec,
                    *layout,
                    *scalar,
                    MathBackend::CrateFeatures,
                    &sel,
                    &prov,
                    Some(&accuracy),
                );
                modules.push((name, m));
            }
        }
        modules.sort_by_key(|(name, _)| {
            first
                .iter()
                .position(|(n, _)| n == name)
                .unwrap_or(usize::MAX)
        });
        (first, modules)
    });
    let (first, second) = second
        .join()
        .unwrap_or_else(|p| panic!("the second run {}", panic_text(p.as_ref())));
    assert_eq!(first.len(), 4);
    assert_eq!(first.len(), second.len());
    for ((name_a, a), (name_b, b)) in first.iter().zip(&second) {
        assert_eq!(name_a, name_b);
        assert!(
            a.text == b.text,
            "{name_a} differs between two runs at {}",
            first_difference(&a.text, &b.text)
        );
        assert_eq!(a.functions, b.functions, "{name_a}");
    }
}
