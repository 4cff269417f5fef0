//! The audit's checks of the functions with Jacobians (`quatspec_verify::jacobians`), with fewer
//! cases: all pass on the four generated modules, and they fail on wrong Jacobians.

use quatspec_verify::jacobians::{
    arguments, checks, checks_for, checks_of, differences, modules, Case, WIDE,
};
use quatspec_verify::{Options, Status};

fn few() -> Options {
    Options {
        cases: 800,
        ..Options::default()
    }
}

#[test]
fn every_function_with_jacobians_passes_in_the_four_modules() {
    let found = checks(&few());
    // Eight functions, four modules.
    assert_eq!(found.len(), 32);
    for c in &found {
        assert_eq!(
            c.status,
            Status::Passed,
            "{} ({:?}, {:?}): {}",
            c.name,
            c.layout,
            c.scalar,
            c.claim
        );
        assert!(c.cases >= 26, "{}: {} cases", c.name, c.cases);
    }
}

/// A case whose Jacobians are those of `c` changed by `wrong`.
fn mutant(c: Case, wrong: fn(Vec<f64>) -> Vec<f64>) -> Case {
    let with = c.with;
    Case {
        with: Box::new(move |a| {
            let (y, js) = with(a);
            (y, js.into_iter().map(wrong).collect())
        }),
        ..c
    }
}

fn transposed(j: Vec<f64>) -> Vec<f64> {
    if j.len() == 9 {
        (0..9).map(|i| j[(i % 3) * 3 + i / 3]).collect()
    } else {
        j
    }
}

fn negated(j: Vec<f64>) -> Vec<f64> {
    j.into_iter().map(|x| -x).collect()
}

/// Off by 1e-5 of itself: what a series with a wrong coefficient or a constant rounded to f32
/// gives.
fn slightly_off(j: Vec<f64>) -> Vec<f64> {
    j.into_iter().map(|x| x * (1.0 + 1e-5)).collect()
}

#[test]
fn the_checks_fail_on_wrong_jacobians() {
    let opts = few();
    for wrong in [
        transposed as fn(Vec<f64>) -> Vec<f64>,
        negated,
        slightly_off,
    ] {
        let (layout, scalar, cases) = modules().remove(2);
        let cases: Vec<Case> = cases.into_iter().map(|c| mutant(c, wrong)).collect();
        for c in checks_of(layout, scalar, &cases, None, &opts) {
            assert_eq!(
                c.status,
                Status::Failed,
                "{} passed with a wrong Jacobian",
                c.name
            );
        }
    }
}

/// mul's Jacobians in the left (global) perturbation, ∂(a ⊗ b)/∂a = 1 and ∂(a ⊗ b)/∂b = R(a)
/// (J_left = R(y) J_right R(x)ᵀ), are rejected where the right ones are R(b)ᵀ and 1.
#[test]
fn the_left_perturbation_is_rejected() {
    let (_, _, cases) = modules().remove(2);
    let c = &cases[0];
    assert_eq!(c.name, "mul_with_jacobians");
    let mut tried = 0;
    for (regime, args, step) in arguments(c, 5, 4) {
        if !regime.starts_with("random") {
            continue;
        }
        let (_, jacs) = (c.with)(&args);
        assert!(differences(c, &args, &jacs, step).is_ok(), "{regime}");
        let a = &args[0];
        let r = quatspec::sv::f64::to_rotation_matrix([a[0], a[1], a[2], a[3]]);
        let one = vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let left = vec![one, r.iter().flatten().copied().collect()];
        assert!(differences(c, &args, &left, WIDE).is_err(), "{regime}");
        tried += 1;
    }
    assert_eq!(tried, 4);
}

/// A user's implementation: the generated `sv::f64` for `mul` and `unit_inverse`, with its
/// own ∂(a ⊗ b)/∂a, R(b) where R(b)ᵀ is right (a slip between the two perturbations), and no
/// other function with Jacobians.
struct Users;

impl quatspec_verify::code::Api for Users {
    const NAME: &'static str = "a user's implementation";
    const SCALAR: quatspec_verify::Scalar = quatspec_verify::Scalar::F64;
    const LAYOUT: quatspec_core::Layout = quatspec_core::Layout::Sv;
    fn mul(a: Q, b: Q) -> Q {
        quatspec::sv::f64::mul(a, b)
    }
    fn mul_with_jacobians(a: Q, b: Q) -> (Q, M3, M3) {
        let (y, _, jb) = quatspec::sv::f64::mul_with_jacobians(a, b);
        (y, quatspec::sv::f64::to_rotation_matrix(b), jb)
    }
    fn unit_inverse(q: Q) -> Q {
        quatspec::sv::f64::unit_inverse(q)
    }
    fn unit_inverse_with_jacobian(q: Q) -> (Q, M3) {
        quatspec::sv::f64::unit_inverse_with_jacobian(q)
    }
}

use quatspec_verify::code::{M3, Q};

#[test]
fn a_users_implementation_is_checked_and_what_it_leaves_out_is_not_applicable() {
    let found = checks_for::<Users>(&few());
    assert_eq!(found.len(), 8);
    let status = |name: &str| {
        let c = found.iter().find(|c| c.name == name).expect(name);
        (c.status, c.missing.clone())
    };
    assert_eq!(status("mul_with_jacobians").0, Status::Failed);
    assert_eq!(status("unit_inverse_with_jacobian").0, Status::Passed);
    let (s, missing) = status("rotate_with_jacobians");
    assert_eq!(s, Status::NotApplicable);
    assert!(
        missing.contains(&"rotate_with_jacobians".to_string()),
        "{missing:?}"
    );
}

#[test]
fn a_peer_without_jacobians_has_every_check_not_applicable() {
    let found = checks_for::<quatspec_verify::adapters::GlamF64>(&few());
    assert_eq!(found.len(), 8);
    for c in &found {
        assert_eq!(c.status, Status::NotApplicable, "{}", c.name);
        assert!(c.missing.contains(&c.name), "{}: {:?}", c.name, c.missing);
    }
}
