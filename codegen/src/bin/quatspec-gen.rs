//! `quatspec-gen`: the conventions document and standalone Rust files from the spec.
//!
//! ```text
//! quatspec-gen doc [--out FILE] [--audit FILE] [--spec FILE]
//! quatspec-gen emit --layout sv|vs --scalar f32|f64 [--functions a,b,...] [--scalar-only] [--spec FILE] [--out FILE]
//! quatspec-gen emit --lang c --layout sv|vs --scalar f32|f64 [--functions a,b,...] [--prefix P] [--spec FILE] [--out FILE]
//! quatspec-gen emit --lang wgsl --layout sv|vs [--functions a,b,...] [--prefix P] [--spec FILE] [--out FILE]
//! ```
//!
//! Every error goes to stderr with a non-zero exit status: 2 for bad arguments, 1 for anything
//! else (an unreadable file, an error in the spec as `file:line:col: error: ..`).

use std::cell::RefCell;
use std::panic::{self, AssertUnwindSafe};
use std::process::ExitCode;

use quatspec_codegen::docs::{conventions, legend, read_audit};
use quatspec_codegen::{
    c_prefix, generate_c, generate_measured_module, generate_wgsl, project_accuracy, wgsl_prefix,
    MathBackend, Provenance, Scalar, Selection,
};
use quatspec_core::model::{EntryKind, Spec};
use quatspec_core::Layout;

const USAGE: &str = "\
usage:
  quatspec-gen doc [--out FILE] [--audit FILE] [--spec FILE]
      renders CONVENTIONS.md from the spec: the conventions, the table of both layouts (rows 1
      to 14), the index maps, and each row's functions and claims; with --audit FILE (the report
      of `cargo run --release -p quatspec-verify -- --json FILE`), each row's audit results
  quatspec-gen emit --layout sv|vs --scalar f32|f64 [--functions a,b,...] [--scalar-only]
                   [--spec FILE] [--out FILE]
      writes one standalone Rust file (no dependency; `rustc --edition 2021 --crate-type lib`)
      with the requested functions (all public ones by default), each with its rustdoc; an f32
      function whose four results (or a 3-vector's three) are one tree of sums of products
      (`mul`, `rotate`), or whose likely arm of an `unlikely` branch is one (`normalize`), also
      gets an SSE2 body for x86-64, the same results bit for bit, and one that calls sin, cos,
      atan2 or exp stores a quaternion result in one SSE2 store; --scalar-only leaves both out
  quatspec-gen emit --lang c --layout sv|vs --scalar f32|f64 [--functions a,b,...] [--prefix P]
                   [--spec FILE] [--out FILE]
      writes one header-only C99 file of static inline functions named P<name> (default
      quatspec_<layout>_<scalar>_), needing <math.h> and <stdint.h> only: the same operations in
      the same order as the Rust functions, so the same results bit for bit with -ffp-contract=off
  quatspec-gen emit --lang wgsl --layout sv|vs [--functions a,b,...] [--prefix P] [--spec FILE]
                   [--out FILE]
      writes the functions in WGSL, f32 over vec4<f32>, vec3<f32> and mat3x3<f32> (default prefix
      quatspec_<layout>_)

  --spec FILE   a spec in the quatspec language (default: the project's core/spec/quaternions.qspec)
  --out FILE    where to write (default: standard output)
";

/// An error and the exit status it gives.
struct Failure {
    message: String,
    usage: bool,
}

fn usage(message: impl Into<String>) -> Failure {
    Failure {
        message: message.into(),
        usage: true,
    }
}

fn failure(message: impl Into<String>) -> Failure {
    Failure {
        message: message.into(),
        usage: false,
    }
}

/// Options common to both commands, and each command's own.
#[derive(Default)]
struct Options {
    out: Option<String>,
    spec: Option<String>,
    audit: Option<String>,
    layout: Option<Layout>,
    scalar: Option<Scalar>,
    functions: Option<Vec<String>>,
    scalar_only: bool,
    lang: Option<Lang>,
    prefix: Option<String>,
}

/// The language `emit` writes.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Lang {
    Rust,
    C,
    Wgsl,
}

fn main() -> ExitCode {
    let args: Vec<String> = match std::env::args_os()
        .skip(1)
        .map(|a| a.into_string())
        .collect::<Result<_, _>>()
    {
        Ok(a) => a,
        Err(a) => {
            eprintln!("error: argument {a:?} is not valid UTF-8");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            for line in f.message.lines() {
                if line.contains(": error: ")
                    || line.starts_with("error: ")
                    || line.starts_with("note: ")
                {
                    eprintln!("{line}");
                } else {
                    eprintln!("error: {line}");
                }
            }
            if f.usage {
                eprintln!("(try `quatspec-gen --help`)");
                ExitCode::from(2)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}

fn run(args: &[String]) -> Result<(), Failure> {
    let Some(command) = args.first() else {
        return Err(usage("expected a command: `doc` or `emit`"));
    };
    match command.as_str() {
        "-h" | "--help" | "help" => {
            print!("{USAGE}");
            Ok(())
        }
        "doc" => {
            let opts = options(command, &args[1..])?;
            doc(&opts)
        }
        "emit" => {
            let opts = options(command, &args[1..])?;
            emit(&opts, args)
        }
        other => Err(usage(format!(
            "unknown command `{other}`: expected `doc` or `emit`"
        ))),
    }
}

fn options(command: &str, args: &[String]) -> Result<Options, Failure> {
    let mut o = Options::default();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let (flag, inline) = match a.split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f, Some(v.to_string())),
            _ => (a.as_str(), None),
        };
        if matches!(flag, "-h" | "--help") {
            print!("{USAGE}");
            std::process::exit(0);
        }
        let allowed: &[&str] = match command {
            "doc" => &["--out", "--spec", "--audit"],
            _ => &[
                "--out",
                "--spec",
                "--layout",
                "--scalar",
                "--functions",
                "--scalar-only",
                "--lang",
                "--prefix",
            ],
        };
        if !allowed.contains(&flag) {
            return Err(usage(if flag.starts_with('-') {
                format!("`{command}` has no option `{flag}`")
            } else {
                format!("unexpected argument `{a}`")
            }));
        }
        if flag == "--scalar-only" {
            if inline.is_some() {
                return Err(usage("`--scalar-only` takes no value"));
            }
            if o.scalar_only {
                return Err(usage("`--scalar-only` is given twice"));
            }
            o.scalar_only = true;
            continue;
        }
        let value = match inline {
            Some(v) => v,
            None => it
                .next()
                .cloned()
                .ok_or_else(|| usage(format!("`{flag}` needs a value")))?,
        };
        let dup = |set: bool| -> Result<(), Failure> {
            if set {
                Err(usage(format!("`{flag}` is given twice")))
            } else {
                Ok(())
            }
        };
        match flag {
            "--out" => {
                dup(o.out.is_some())?;
                o.out = Some(value);
            }
            "--spec" => {
                dup(o.spec.is_some())?;
                o.spec = Some(value);
            }
            "--audit" => {
                dup(o.audit.is_some())?;
                o.audit = Some(value);
            }
            "--layout" => {
                dup(o.layout.is_some())?;
                o.layout = Some(match value.as_str() {
                    "sv" => Layout::Sv,
                    "vs" => Layout::Vs,
                    other => {
                        return Err(usage(format!(
                        "`--layout` is `sv` ([s, x, y, z]) or `vs` ([x, y, z, s]), not `{other}`"
                    )))
                    }
                });
            }
            "--scalar" => {
                dup(o.scalar.is_some())?;
                o.scalar = Some(match value.as_str() {
                    "f32" => Scalar::F32,
                    "f64" => Scalar::F64,
                    other => {
                        return Err(usage(format!(
                            "`--scalar` is `f32` or `f64`, not `{other}`"
                        )))
                    }
                });
            }
            "--lang" => {
                dup(o.lang.is_some())?;
                o.lang = Some(match value.as_str() {
                    "rust" => Lang::Rust,
                    "c" => Lang::C,
                    "wgsl" => Lang::Wgsl,
                    other => {
                        return Err(usage(format!(
                            "`--lang` is `rust`, `c` or `wgsl`, not `{other}`"
                        )))
                    }
                });
            }
            "--prefix" => {
                dup(o.prefix.is_some())?;
                let ok = value
                    .chars()
                    .next()
                    .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                    && value.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
                if !ok {
                    return Err(usage(format!(
                        "`--prefix` is the start of an identifier (letters, digits and `_`, not \
                         starting with a digit), not `{value}`"
                    )));
                }
                o.prefix = Some(value);
            }
            _ => {
                dup(o.functions.is_some())?;
                let names: Vec<String> = value
                    .split(',')
                    .map(|n| n.trim().to_string())
                    .filter(|n| !n.is_empty())
                    .collect();
                if names.is_empty() {
                    return Err(usage("`--functions` needs at least one function name"));
                }
                o.functions = Some(names);
            }
        }
    }
    Ok(o)
}

fn read(path: &str) -> Result<Vec<u8>, Failure> {
    std::fs::read(path).map_err(|e| failure(format!("cannot read {path}: {e}")))
}

fn load_spec(opts: &Options) -> Result<Spec, Failure> {
    let result = match &opts.spec {
        Some(path) => {
            let bytes = read(path)?;
            quatspec_core::parse_spec_bytes(path, &bytes)
        }
        None => quatspec_core::project_spec(),
    };
    result.map_err(|e| failure(e.to_string()))
}

fn write_out(opts: &Options, text: &str) -> Result<(), Failure> {
    match &opts.out {
        Some(path) => {
            std::fs::write(path, text).map_err(|e| failure(format!("cannot write {path}: {e}")))
        }
        None => {
            use std::io::Write;
            let mut out = std::io::stdout().lock();
            out.write_all(text.as_bytes())
                .and_then(|_| out.flush())
                .map_err(|e| failure(format!("cannot write to standard output: {e}")))
        }
    }
}

/// Runs the generator, turning a panic (a bug of the generator) into an error.
fn guarded<T>(what: &str, f: impl FnOnce() -> T) -> Result<T, Failure> {
    thread_local! {
        static PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
    }
    let previous = panic::take_hook();
    panic::set_hook(Box::new(|info| {
        PANIC.with(|p| *p.borrow_mut() = Some(info.to_string()));
    }));
    let result = panic::catch_unwind(AssertUnwindSafe(f));
    panic::set_hook(previous);
    result.map_err(|_| {
        let msg = PANIC
            .with(|p| p.borrow_mut().take())
            .unwrap_or_else(|| "no message".into());
        failure(format!(
            "internal error of the generator while {what} (please report it): {msg}"
        ))
    })
}

fn doc(opts: &Options) -> Result<(), Failure> {
    let spec = load_spec(opts)?;
    let audit = match &opts.audit {
        Some(path) => {
            let bytes = read(path)?;
            let text = String::from_utf8(bytes)
                .map_err(|_| failure(format!("{path}: the audit report is not UTF-8")))?;
            Some(read_audit(&text, &spec).map_err(|e| failure(format!("{path}: {e}")))?)
        }
        None => None,
    };
    let text = guarded("rendering the document", || {
        conventions(&spec, audit.as_ref())
    })?;
    write_out(opts, &text)
}

/// The names `--functions` may take: every public function and checked variant, in spec order.
fn function_names(spec: &Spec) -> Vec<String> {
    let mut names = Vec::new();
    for e in spec.entries.iter().filter(|e| e.kind == EntryKind::Public) {
        names.push(e.name.clone());
        if let Some(c) = &e.checked {
            names.push(c.name.clone());
        }
        if !e.jacobians.is_empty() {
            names.push(quatspec_core::check::jacobians_name(
                &e.name,
                e.jacobians.len(),
            ));
        }
    }
    names
}

/// An argument as a shell would need it written.
fn shell_word(a: &str) -> String {
    let plain = !a.is_empty()
        && a.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./,=:+@%".contains(c));
    if plain {
        a.to_string()
    } else {
        format!("'{}'", a.replace('\'', "'\\''"))
    }
}

fn emit(opts: &Options, args: &[String]) -> Result<(), Failure> {
    let lang = opts.lang.unwrap_or(Lang::Rust);
    let layout = opts
        .layout
        .ok_or_else(|| usage("`emit` needs `--layout sv` or `--layout vs`"))?;
    let scalar = match (lang, opts.scalar) {
        (Lang::Wgsl, Some(Scalar::F64)) => {
            return Err(usage(
                "`--lang wgsl` writes f32 (WGSL has no f64): leave out `--scalar`",
            ))
        }
        (Lang::Wgsl, _) => Scalar::F32,
        (_, Some(s)) => s,
        (_, None) => return Err(usage("`emit` needs `--scalar f32` or `--scalar f64`")),
    };
    if lang != Lang::Rust && opts.scalar_only {
        return Err(usage(
            "`--scalar-only` is for Rust: C and WGSL are scalar code",
        ));
    }
    if lang == Lang::Rust && opts.prefix.is_some() {
        return Err(usage("`--prefix` is for `--lang c` and `--lang wgsl`"));
    }
    let spec = load_spec(opts)?;
    let known = function_names(&spec);
    if let Some(wanted) = &opts.functions {
        let mut errors = Vec::new();
        for n in wanted {
            if known.contains(n) {
                continue;
            }
            let why = match spec.entry(n).map(|e| e.kind) {
                Some(EntryKind::Literal) => "is a literal form of the table, not a public function",
                Some(EntryKind::Claim) => "is a claim for the audit, not a public function",
                Some(EntryKind::Helper) => {
                    "is a helper, expanded where it is called, not a function"
                }
                _ => "is not a function of the spec",
            };
            errors.push(format!(
                "unknown function `{n}` in --functions: `{n}` {why}"
            ));
        }
        if !errors.is_empty() {
            errors.push(format!(
                "note: the functions of {} are: {}",
                spec.file,
                known.join(", ")
            ));
            return Err(usage(errors.join("\n")));
        }
    }
    let selection = Selection {
        functions: opts.functions.clone(),
        table: false,
        scalar_only: opts.scalar_only,
        batch: false,
    };
    let words: Vec<String> = args.iter().map(|a| shell_word(a)).collect();
    let provenance = Provenance {
        spec_file: spec.file.clone(),
        command: format!("quatspec-gen {}", words.join(" ")),
    };
    match lang {
        Lang::Rust => {}
        Lang::C => {
            let prefix = opts
                .prefix
                .clone()
                .unwrap_or_else(|| c_prefix(layout, scalar));
            let text = guarded("generating the code", || {
                generate_c(&spec, layout, scalar, &selection, &provenance, &prefix)
            })?;
            return write_out(opts, &text);
        }
        Lang::Wgsl => {
            let prefix = opts.prefix.clone().unwrap_or_else(|| wgsl_prefix(layout));
            let text = guarded("generating the code", || {
                generate_wgsl(&spec, layout, &selection, &provenance, &prefix)
            })?;
            return write_out(opts, &text);
        }
    }
    // The committed measurements are of the project's spec: `--spec FILE` quotes none.
    let accuracy = match opts.spec {
        None => Some(project_accuracy().map_err(failure)?),
        Some(_) => None,
    };
    let module = guarded("generating the code", || {
        generate_measured_module(
            &spec,
            layout,
            scalar,
            MathBackend::Std,
            &selection,
            &provenance,
            accuracy.as_ref(),
        )
    })?;
    // The header names the command; say where it comes from. The file's own doc says once what
    // each function's rustdoc states.
    let legend: String = legend(accuracy.is_some())
        .iter()
        .map(|l| format!("//!{}{l}\n", if l.is_empty() { "" } else { " " }))
        .collect();
    let text = match module.text.split_once("\n\n") {
        Some((header, body)) => format!(
            "{header}\n// (quatspec-gen is `cargo run -p quatspec-codegen --bin quatspec-gen --` in the quatspec repository)\n{legend}\n{body}"
        ),
        None => module.text,
    };
    write_out(opts, &text)
}
