//! `cargo run --release -p quatspec-verify [-- --cases N] [--json FILE]`: the audit.

use std::process::ExitCode;

fn main() -> ExitCode {
    let mut opts = quatspec_verify::Options::default();
    let mut json_out: Option<String> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--cases" => match args.next().and_then(|n| n.parse().ok()) {
                Some(n) => opts.cases = n,
                None => {
                    eprintln!("error: --cases takes a number");
                    return ExitCode::from(2);
                }
            },
            "--json" => match args.next() {
                Some(f) => json_out = Some(f),
                None => {
                    eprintln!("error: --json takes a file name");
                    return ExitCode::from(2);
                }
            },
            "-h" | "--help" => {
                println!("usage: quatspec-verify [--cases N] [--json FILE]");
                return ExitCode::SUCCESS;
            }
            other => {
                eprintln!("error: unknown argument `{other}` (try --help)");
                return ExitCode::from(2);
            }
        }
    }
    let spec = match quatspec_core::project_spec() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let start = std::time::Instant::now();
    let report = quatspec_verify::Report {
        spec_sha256: quatspec_core::sha256::sha256_hex(spec.source.as_bytes()),
        checks: quatspec_verify::audit(&spec, &opts),
    };
    let (hash, checks) = (&report.spec_sha256, &report.checks);
    println!("quatspec audit of {} (sha256 {hash})", spec.file);
    // The generated code's float functions (its `math` module takes std where both are on).
    let math = if cfg!(feature = "std") {
        "the standard library"
    } else {
        "libm, as in the no_std build"
    };
    println!("Float functions of the generated code: {math}.");
    println!(
        "Checks so far: every #[equals] claim of the spec and every literal form against its \
         generated function, numerically in f64 on both layouts ({} hard + {} random cases each).",
        quatspec_verify::cases::Cases::SPECIAL,
        opts.cases
    );
    println!();
    print!("{}", quatspec_verify::report::table(checks));
    println!();
    print!("{}", quatspec_verify::report::findings(checks));
    let failed = checks
        .iter()
        .filter(|c| c.status == quatspec_verify::Status::Failed)
        .count();
    let finding = checks
        .iter()
        .filter(|c| c.status == quatspec_verify::Status::Finding)
        .count();
    println!(
        "\n{} checks: {} passed, {} failed, {} findings of the table ({:.2} s)",
        checks.len(),
        checks.len() - failed - finding,
        failed,
        finding,
        start.elapsed().as_secs_f64()
    );
    if let Some(f) = json_out {
        if let Err(e) = std::fs::write(&f, report.to_json()) {
            eprintln!("error: cannot write {f}: {e}");
            return ExitCode::from(2);
        }
    }
    if quatspec_verify::any_failed(checks) {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
