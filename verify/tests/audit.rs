//! The audit in `cargo test`, with fewer random cases than the release command.

use quatspec_core::Layout;
use quatspec_verify::{audit, Options, Report, Status};

fn run() -> Vec<quatspec_verify::Check> {
    let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
    audit(
        &spec,
        &Options {
            cases: 300,
            ..Options::default()
        },
    )
}

#[test]
fn no_check_of_the_generated_code_fails() {
    let checks = run();
    let failed: Vec<String> = checks
        .iter()
        .filter(|c| c.status == Status::Failed)
        .map(|c| {
            format!(
                "row {} {}: {} ({:?})",
                c.row,
                c.layout.name(),
                c.claim,
                c.counterexample
            )
        })
        .collect();
    assert!(failed.is_empty(), "failed checks:\n{}", failed.join("\n"));
}

/// A numeric check counts only where enough of its cases were defined, and a passed one kept
/// within its tolerance.
#[test]
fn every_check_had_defined_cases_and_kept_its_tolerance() {
    for c in run() {
        assert!(
            quatspec_verify::enough_defined(c.cases, c.undefined),
            "{}: {} of {} undefined",
            c.claim,
            c.undefined,
            c.cases
        );
        if c.status == Status::Passed {
            assert!(c.max_error <= c.tolerance, "{}", c.claim);
        }
    }
}

#[test]
fn every_row_is_checked_on_both_layouts() {
    let checks = run();
    for row in 1..=14 {
        for layout in Layout::ALL {
            assert!(
                checks.iter().any(|c| c.row == row && c.layout == layout),
                "row {row} has no check for {}",
                layout.name()
            );
        }
    }
}

/// The table's false statements are found by the checks themselves (none is listed as expected
/// anywhere but here): if one of these stops being reported, the audit has lost its eyes.
#[test]
fn the_tables_false_statements_are_found() {
    let checks = run();
    let found = |name: &str, layout: Layout| {
        checks
            .iter()
            .any(|c| c.name == name && c.layout == layout && c.status == Status::Finding)
    };
    for layout in Layout::ALL {
        // Row 5: ½(q₀q₁ - q₁*q₀*) is not (0, v₀ × v₁) unless both are pure.
        assert!(found("cross_as_written", layout));
        // Row 6: the matrix form as written drops all but the cross term.
        assert!(found("mul_matrix_form", layout));
        // Row 8: s from R is |s| and 0/0 at the identity.
        assert!(found("scalar_from_rotation_matrix_recovers", layout));
        // Row 9: q from R divides by 4s = 0 at half turns and gives -q for s < 0.
        assert!(found("from_rotation_matrix_recovers", layout));
    }
    // Where the table's formula has no value (0/0) and the generated function has one.
    let undefined = |name: &str, layout: Layout| {
        checks.iter().find(|c| {
            c.name == name
                && c.layout == layout
                && c.status == Status::Finding
                && c.claim.contains("is finite wherever")
        })
    };
    for layout in Layout::ALL {
        for (name, holds) in [
            ("from_rotation_vector_as_written", "‖phi‖ ≥ 0.01"),
            ("step_as_written", "‖omega‖ ≥ 0.01"),
            ("integrate_as_written", "‖omega‖ ≥ 0.01"),
            ("pow_as_written", "‖q.v‖ ≥ 0.01"),
            ("exp_as_written", "‖q.v‖ ≥ 0.01"),
            ("slerp_as_written", "q2 not near ±q1 (|q̂·q̂| ≤ 1 - 0.01)"),
        ] {
            let c = undefined(name, layout).unwrap_or_else(|| panic!("{name}: no finding"));
            assert_eq!(c.holds_when.as_deref(), Some(holds), "{name}");
        }
        assert!(undefined("from_rotation_matrix_as_written", layout).is_some());
        // The table's rotation and product forms have values wherever the functions do.
        assert!(undefined("rotate_as_written", layout).is_none());
        assert!(undefined("inverse_as_written", layout).is_none());
    }
    // Where a statement holds is found by the checks too: row 5 for pure quaternions.
    let cross = checks
        .iter()
        .find(|c| c.name == "cross_as_written" && c.status == Status::Finding)
        .expect("row 5 finding");
    assert_eq!(cross.holds_when.as_deref(), Some("a and b pure (s = 0)"));
    // Each finding carries a counterexample whose two sides differ.
    for c in checks.iter().filter(|c| c.status == Status::Finding) {
        let x = c
            .counterexample
            .as_ref()
            .expect("a finding has a counterexample");
        assert!(
            quatspec_verify::error(&x.lhs, &x.rhs) > c.tolerance,
            "{}",
            c.claim
        );
    }
}

/// The JSON report reads back as it was written, and a finding has the status `finding` in it,
/// apart from the failures of the project's code.
#[test]
fn the_json_report_reads_back_and_tells_findings_from_failures() {
    let report = Report {
        spec_sha256: "ae6c".into(),
        implementation: None,
        convention: None,
        checks: run(),
    };
    let text = report.to_json();
    let back = Report::from_json(&text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(back.to_json(), text);
    assert_eq!(back.checks.len(), report.checks.len());
    for (a, b) in back.checks.iter().zip(&report.checks) {
        assert_eq!((a.status, &a.claim, a.cases), (b.status, &b.claim, b.cases));
        assert_eq!(a.counterexample.is_some(), b.counterexample.is_some());
    }
    let with = |status: &str| {
        text.lines()
            .filter(|l| l.contains(&format!("\"status\": \"{status}\"")))
            .count()
    };
    let findings = report.checks.iter().filter(|c| c.status == Status::Finding);
    assert_eq!(with("finding"), findings.count());
    assert!(with("finding") > 0);
    assert_eq!(with("failed"), 0);
}

/// The checks of an implementation against its definition: one that computes the definition's
/// value is proved (polynomial) or passes (elsewhere); one that does not (a mutant) fails, both
/// exactly and numerically, and one that loses the definition's value somewhere fails the
/// check of where it is finite.
#[test]
fn an_implementation_is_held_to_its_definition() {
    let checks_of = |source: &str| {
        let spec =
            quatspec_core::parse_spec("mutant.qspec", source).unwrap_or_else(|e| panic!("{e}"));
        let opts = Options {
            cases: 200,
            ..Options::default()
        };
        quatspec_verify::spec_checks(&spec, &opts)
            .into_iter()
            .filter(|c| c.claim.contains("as generated"))
            .map(|c| (c.scalar.name().to_string(), c.claim, c.status))
            .collect::<Vec<_>>()
    };
    let statuses = |checks: &[(String, String, Status)], scalar: &str, part: &str| -> Vec<Status> {
        checks
            .iter()
            .filter(|(s, claim, _)| s == scalar && claim.contains(part))
            .map(|(_, _, st)| *st)
            .collect()
    };
    let definition = "pub fn f(q: Quat) -> Scalar { q.s * q.s + dot(q.v, q.v) }";
    let right = format!("{definition}\n#[implements(f)] fn g(q: Quat) -> Scalar {{ (q.s * q.s + q.v.y * q.v.y) + (q.v.x * q.v.x + q.v.z * q.v.z) }}");
    let c = checks_of(&right);
    assert_eq!(
        statuses(&c, "exact", "equals"),
        vec![Status::Proved; 2],
        "{c:?}"
    );
    assert_eq!(
        statuses(&c, "f64", "equals"),
        vec![Status::Passed; 2],
        "{c:?}"
    );
    // The mutant drops a term.
    let wrong = format!("{definition}\n#[implements(f)] fn g(q: Quat) -> Scalar {{ q.s * q.s + q.v.x * q.v.x + q.v.y * q.v.y }}");
    let c = checks_of(&wrong);
    assert_eq!(
        statuses(&c, "exact", "equals"),
        vec![Status::Failed; 2],
        "{c:?}"
    );
    assert_eq!(
        statuses(&c, "f64", "equals"),
        vec![Status::Failed; 2],
        "{c:?}"
    );
    // This one is 0/0 at v = 0, where the definition is 0.
    let partial = "pub fn f(v: Vec3) -> Scalar { norm(v) }
        #[implements(f)] fn g(v: Vec3) -> Scalar { dot(v, v) / norm(v) }";
    let c = checks_of(partial);
    assert_eq!(
        statuses(&c, "f64", "finite wherever"),
        vec![Status::Failed; 2],
        "{c:?}"
    );
}
