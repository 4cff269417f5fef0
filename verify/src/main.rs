//! `cargo run --release -p quatspec-verify [-- --cases N] [--json FILE] [--accuracy FILE]`: the
//! audit.

use std::process::ExitCode;

use quatspec_core::accuracy::Accuracy;
use quatspec_verify::{Options, Report, Status};

const USAGE: &str = "\
usage: quatspec-verify [--cases N] [--json FILE] [--accuracy FILE]

  --cases N        random cases per numeric check, after the hard ones (default 10000)
  --json FILE      the report: every check with its status, cases, worst error and tolerance
  --accuracy FILE  each generated function's worst error in ulp (the project keeps the run
                   with the default options in core/spec/accuracy.json)

Exits with 1 when a check of the project's code fails; a finding of the table alone does not.";

/// What the command line asks for.
struct Args {
    opts: Options,
    json: Option<String>,
    accuracy: Option<String>,
}

fn args() -> Result<Option<Args>, String> {
    let mut out = Args {
        opts: Options::default(),
        json: None,
        accuracy: None,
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
            "--json" => out.json = Some(value("a file name")?),
            "--accuracy" => out.accuracy = Some(value("a file name")?),
            "-h" | "--help" => return Ok(None),
            other => return Err(format!("unknown argument `{other}` (try --help)")),
        }
    }
    Ok(Some(out))
}

fn main() -> ExitCode {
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
    let report = Report {
        spec_sha256: quatspec_core::sha256::sha256_hex(spec.source.as_bytes()),
        implementation: None,
        convention: None,
        checks: quatspec_verify::audit(&spec, &args.opts),
    };
    let checks = &report.checks;
    println!(
        "quatspec audit of {} (sha256 {})",
        spec.file, report.spec_sha256
    );
    // The generated code's float functions (its `math` module takes std where both are on).
    let math = if cfg!(feature = "std") {
        "the standard library"
    } else {
        "libm, as in the no_std build"
    };
    println!(
        "Float functions of the generated code: {math}. Each numeric check takes its hard cases \
         ({} for a check of the spec), then {} random ones.",
        quatspec_verify::cases::Cases::SPECIAL,
        args.opts.cases
    );
    println!();
    print!("{}", quatspec_verify::report::table(checks));
    println!();
    print!("{}", quatspec_verify::report::findings(checks));
    let count = |s: Status| checks.iter().filter(|c| c.status == s).count();
    println!(
        "\n{} checks: {} proved, {} passed, {} failed, {} findings of the table ({:.2} s)",
        checks.len(),
        count(Status::Proved),
        count(Status::Passed),
        count(Status::Failed),
        count(Status::Finding),
        start.elapsed().as_secs_f64()
    );
    let files = [
        (args.json, report.to_json()),
        (args.accuracy, Accuracy::of(checks).to_json()),
    ];
    for (file, text) in files {
        if let Some(f) = file {
            if let Err(e) = std::fs::write(&f, text) {
                eprintln!("error: cannot write {f}: {e}");
                return ExitCode::from(2);
            }
        }
    }
    if quatspec_verify::any_failed(checks) {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
