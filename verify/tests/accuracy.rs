//! The accuracy file that the rustdoc of each generated function quotes
//! (`core/spec/accuracy.json`) is what the audit of the generated code measures today, with the
//! audit's default options: a change of the code that changes an error fails here until the
//! file is written again.

use quatspec_core::accuracy::{self, Accuracy};
use quatspec_verify::{code, Options};

#[test]
#[cfg_attr(
    not(feature = "std"),
    ignore = "the file holds what the std build measures; the libm build's errors differ"
)]
fn the_accuracy_file_is_what_the_audit_measures() {
    let measured = Accuracy::of(&code::checks(&Options::default())).to_json();
    let committed = quatspec_core::ACCURACY_SOURCE;
    if measured != committed {
        let old = Accuracy::from_json(committed).unwrap_or_default();
        let new = Accuracy::from_json(&measured).unwrap_or_else(|e| panic!("{e}"));
        let changed: Vec<String> = new
            .functions
            .iter()
            .filter(|m| old.of_function(&m.name, m.layout, m.scalar) != Some(m))
            .map(|m| {
                format!(
                    "  {} {} {}: {} ulp over {} checks",
                    m.layout.name(),
                    m.scalar.name(),
                    m.name,
                    m.worst_ulp,
                    m.checks
                )
            })
            .collect();
        panic!(
            "{} is stale; write it again with `{}`. Now measured:\n{}",
            quatspec_core::ACCURACY_FILE,
            accuracy::COMMAND,
            changed.join("\n")
        );
    }
}

/// The file's figures come from the accuracy checks of the generated code that passed, per
/// function and module: a failed check, a check of a property, a check of the spec and a proof
/// do not count.
#[test]
fn only_passed_checks_of_the_code_count() {
    use quatspec_core::report::{Check, Scalar, Status, Subject};
    use quatspec_core::Layout;
    let check = |name: &str, subject, accuracy, status, max_error: f64| Check {
        row: 6,
        layout: Layout::Sv,
        scalar: Scalar::F32,
        subject,
        name: name.into(),
        accuracy,
        claim: String::new(),
        status,
        cases: 10,
        undefined: 0,
        failures: 0,
        max_error,
        tolerance: 1.0,
        counterexample: None,
        holds_when: None,
        missing: Vec::new(),
    };
    let eps = f64::from(f32::EPSILON);
    let a = Accuracy::of(&[
        check("mul", Subject::Code, true, Status::Passed, 0.5 * eps),
        check("mul", Subject::Code, true, Status::Passed, 1.25 * eps),
        check("mul", Subject::Code, true, Status::Failed, 99.0 * eps),
        check("mul", Subject::Code, false, Status::Passed, 20.0 * eps),
        check("mul", Subject::Spec, false, Status::Passed, 50.0 * eps),
    ]);
    let m = a
        .of_function("mul", Layout::Sv, Scalar::F32)
        .expect("measured");
    assert_eq!((m.worst_ulp, m.checks), (1.25, 2));
    assert_eq!(a.of_function("mul", Layout::Vs, Scalar::F32), None);
}
