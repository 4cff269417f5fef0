//! `cargo run --release -p quatspec-verify [-- --impl NAME] [--cases N] [--json FILE]
//! [--junit FILE] [--accuracy FILE] [--html FILE]`: the audit of the generated code, or of another
//! implementation; `quatspec-verify vectors ...`: the test vectors.

use std::process::ExitCode;

use quatspec_core::accuracy::Accuracy;
use quatspec_verify::{adapters, html, junit, report, Options, Report, Status};

const USAGE: &str = "\
usage: quatspec-verify [--impl NAME] [--cases N] [--json FILE] [--junit FILE] [--accuracy FILE]
                       [--html FILE]
       quatspec-verify vectors --layout sv|vs --scalar f32|f64 --out FILE.json

  --impl NAME      audit another implementation with the checks of the generated code:
                   glam-f32, glam-f64, nalgebra-f32 or nalgebra-f64
  --cases N        random cases per numeric check, after the hard ones (default 10000)
  --json FILE      the report: every check with its status, cases, worst error and tolerance
  --junit FILE     the same checks as JUnit XML, for a CI system to show
  --accuracy FILE  each generated function's worst error in ulp (the project keeps the run
                   with the default options in core/spec/accuracy.json)
  --html FILE      the audit as one self-contained HTML page: each row's formulas, checks
                   and findings in both layouts, and the plots of the errors

`vectors` writes the language-neutral test vectors of one layout and scalar type (see
`quatspec-verify vectors --help`).

Exits with 1 when a check of the code audited fails; a finding of the table alone does not.";

/// What the command line asks for.
struct Args {
    opts: Options,
    implementation: Option<String>,
    json: Option<String>,
    junit: Option<String>,
    accuracy: Option<String>,
    html: Option<String>,
}

fn args() -> Result<Option<Args>, String> {
    let mut out = Args {
        opts: Options::default(),
        implementation: None,
        json: None,
        junit: None,
        accuracy: None,
        html: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |what: &str| args.next().ok_or(format!("{a} takes {what}"));
        match a.as_str() {
            "--cases" => {
                let n = value("a number")?;
                out.opts.cases = n
                    .parse()
                    .map_err(|_| format!("--cases takes a number, not `{n}`"))?;
            }
            "--impl" => {
                let name = value("a name")?;
                if !adapters::NAMES.contains(&name.as_str()) {
                    return Err(format!(
                        "--impl takes one of {}, not `{name}`",
                        adapters::NAMES.join(", ")
                    ));
                }
                out.implementation = Some(name);
            }
            "--json" => out.json = Some(value("a file name")?),
            "--junit" => out.junit = Some(value("a file name")?),
            "--accuracy" => out.accuracy = Some(value("a file name")?),
            "--html" => out.html = Some(value("a file name")?),
            "-h" | "--help" => return Ok(None),
            other => return Err(format!("unknown argument `{other}` (try --help)")),
        }
    }
    if out.implementation.is_some() && out.accuracy.is_some() {
        return Err("--accuracy is the generated code's; it does not go with --impl".into());
    }
    Ok(Some(out))
}

fn main() -> ExitCode {
    // `vectors ...`: the test vectors (quatspec_verify::vectors), not the audit.
    let rest: Vec<String> = std::env::args().skip(1).collect();
    if rest.first().map(String::as_str) == Some("vectors") {
        return quatspec_verify::vectors::command(&rest[1..]);
    }
    let args = match args() {
        Ok(Some(a)) => a,
        Ok(None) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let spec = match quatspec_core::project_spec() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let start = std::time::Instant::now();
    let spec_sha256 = quatspec_core::sha256::sha256_hex(spec.source.as_bytes());
    // The page is built from the checks as the audit produced them (`quatspec_verify::html`).
    let mut page = None;
    let report = match &args.implementation {
        None => {
            let report = Report {
                spec_sha256,
                implementation: None,
                convention: None,
                checks: quatspec_verify::audit(&spec, &args.opts),
            };
            println!(
                "quatspec audit of {} (sha256 {})",
                spec.file, report.spec_sha256
            );
            // The generated code's float functions (its `math` module takes std where both
            // are on).
            let math = if cfg!(feature = "std") {
                "the standard library"
            } else {
                "libm, as in the no_std build"
            };
            println!(
                "Float functions of the generated code: {math}. Each numeric check takes its hard \
                 cases ({} for a check of the spec), then {} random ones.",
                quatspec_verify::cases::Cases::SPECIAL,
                args.opts.cases
            );
            println!();
            print!("{}", report::table(&report.checks));
            if args.html.is_some() {
                page = Some(html::build(&spec, &report.checks, None));
            }
            report
        }
        Some(name) => {
            let Some(a) = adapters::audit_named(name, &args.opts) else {
                unreachable!("--impl names are checked when they are read");
            };
            let layout = a.checks.first().map(|c| c.layout.name()).unwrap_or("?");
            println!(
                "quatspec audit of {} (as --impl {name}, layout {layout}) with the checks of the \
                 generated code from {} (sha256 {spec_sha256})",
                a.name, spec.file
            );
            println!(
                "Each check takes its hard cases, then {} random ones: the same inputs as the \
                 generated module of the same layout and scalar type, shown as \"ours\".",
                args.opts.cases
            );
            println!();
            print!("{}", report::convention(&a.convention));
            println!();
            print!("{}", report::comparison(&a.checks, &a.ours));
            println!();
            print!("{}", report::not_applicable(&a.checks));
            if args.html.is_some() {
                page = Some(html::build(&spec, &[], Some(&a)));
            }
            Report {
                spec_sha256,
                implementation: Some(a.name.to_string()),
                convention: Some(a.convention),
                checks: a.checks,
            }
        }
    };
    let checks = &report.checks;
    println!();
    print!("{}", report::findings(checks));
    let count = |s: Status| checks.iter().filter(|c| c.status == s).count();
    println!(
        "\n{} checks: {} proved, {} passed, {} failed, {} findings of the table, {} not \
         applicable ({:.2} s)",
        checks.len(),
        count(Status::Proved),
        count(Status::Passed),
        count(Status::Failed),
        count(Status::Finding),
        count(Status::NotApplicable),
        start.elapsed().as_secs_f64()
    );
    let suite = report.implementation.as_deref().unwrap_or("quatspec");
    let files = [
        (args.json, Some(report.to_json())),
        (args.junit, Some(junit::junit(suite, checks))),
        (
            args.accuracy,
            report
                .implementation
                .is_none()
                .then(|| Accuracy::of(checks).to_json()),
        ),
    ];
    let wrote = args.html.as_ref().zip(page.as_ref()).map(|(f, p)| {
        format!(
            "wrote {f}: {} bytes, {} plots, {} formulas ({} shown as LaTeX source), {:.2} s in \
             all",
            p.html.len(),
            p.plots,
            p.formulas,
            p.unrendered,
            start.elapsed().as_secs_f64()
        )
    });
    let files = files.into_iter().chain([(args.html, page.map(|p| p.html))]);
    for (file, text) in files {
        if let (Some(f), Some(text)) = (file, text) {
            if let Err(e) = std::fs::write(&f, text) {
                eprintln!("error: cannot write {f}: {e}");
                return ExitCode::from(2);
            }
        }
    }
    if let Some(w) = wrote {
        println!("{w}");
    }
    if quatspec_verify::any_failed(checks) {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
