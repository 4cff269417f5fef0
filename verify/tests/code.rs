//! The numeric checks of the generated functions (`quatspec_verify::code`) in `cargo test`: the
//! whole set with few cases, property tests of the most important properties (proptest keeps
//! any counterexample it finds in `proptest-regressions/`), and the checks run on the table's
//! literal formulas, which they must catch.

use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::FileFailurePersistence;
use quatspec_core::Layout;
use quatspec_verify::code::strategies::{lambda, nonzero_quat, unit_pair, unit_quat, vec3};
use quatspec_verify::code::{self, Api, Module, SvF64, Q, V};
use quatspec_verify::{Options, Scalar, Status};

fn options(cases: usize) -> Options {
    Options {
        cases,
        ..Options::default()
    }
}

#[test]
fn no_check_of_the_generated_functions_fails() {
    let checks = code::checks(&options(200));
    let failed: Vec<String> = checks
        .iter()
        .filter(|c| c.status != Status::Passed)
        .map(|c| {
            format!(
                "row {} {} {}: {} (max error {:e}, tolerance {:e}, {:?})",
                c.row,
                c.layout.name(),
                c.scalar.name(),
                c.claim,
                c.max_error,
                c.tolerance,
                c.counterexample
            )
        })
        .collect();
    assert!(failed.is_empty(), "failed checks:\n{}", failed.join("\n"));
}

#[test]
fn every_module_has_the_same_checks() {
    let checks = code::checks(&options(10));
    let claims = |layout: Layout, scalar: Scalar| -> Vec<String> {
        checks
            .iter()
            .filter(|c| c.layout == layout && c.scalar == scalar)
            .map(|c| c.claim.clone())
            .collect()
    };
    let reference = claims(Layout::Sv, Scalar::F64);
    assert!(reference.len() >= 28, "{} checks", reference.len());
    for layout in Layout::ALL {
        for scalar in [Scalar::F32, Scalar::F64] {
            assert_eq!(
                claims(layout, scalar),
                reference,
                "{} {}",
                layout.name(),
                scalar.name()
            );
        }
    }
    // Every check ran its hard cases as well as the random ones, most of them defined, and a
    // check that passed kept within its tolerance.
    for c in &checks {
        assert!(c.cases > 10, "{}", c.claim);
        assert!(
            quatspec_verify::enough_defined(c.cases, c.undefined),
            "{}",
            c.claim
        );
        if c.status == Status::Passed {
            assert!(c.max_error <= c.tolerance, "{}", c.claim);
        }
    }
}

#[test]
fn the_checks_are_deterministic() {
    let a = code::checks(&options(50));
    let b = code::checks(&options(50));
    assert_eq!(a, b);
}

/// `sv::f64` with some functions replaced (`LITERAL`) by the table's literal formulas, which
/// divide by zero at the identity, at half turns or at ω = 0, and others by plausible bugs
/// (another layout's identity, the JPL order of the derivative's product, a sign); with `JPL`
/// the product itself in JPL's order as well (a ⊗ b with the cross product's sign flipped);
/// with `ULPS` the generated functions with errors of a few ulp more than their checks allow
/// (8ε to 256ε relative). The checks must catch each.
struct Mutant<const KIND: u8>;

const LITERAL: u8 = 0;
const JPL: u8 = 1;
const ULPS: u8 = 2;

/// `v` with every component off by `k` ε, relative, in a [`Mutant`] of kind `ULPS`.
fn off<const N: usize>(kind: u8, v: [f64; N], k: f64) -> [f64; N] {
    if kind == ULPS {
        v.map(|x| x * (1.0 + k * f64::EPSILON))
    } else {
        v
    }
}

impl<const KIND: u8> Api for Mutant<KIND> {
    const NAME: &'static str = "a mutant of sv::f64";
    const SCALAR: Scalar = Scalar::F64;
    const LAYOUT: Layout = Layout::Sv;
    fn identity() -> Q {
        // The vs layout's identity, stored in an sv module.
        if KIND == ULPS {
            SvF64::identity()
        } else {
            [0.0, 0.0, 0.0, 1.0]
        }
    }
    fn dot(a: Q, b: Q) -> f64 {
        // The scalar term with the wrong sign (a Minkowski product).
        match KIND {
            ULPS => off(KIND, [SvF64::dot(a, b)], 8.0)[0],
            _ => SvF64::dot(a, b) - 2.0 * a[0] * b[0],
        }
    }
    fn inverse(q: Q) -> Q {
        SvF64::inverse(q)
    }
    fn mul(a: Q, b: Q) -> Q {
        match KIND {
            JPL => SvF64::mul(b, a),
            _ => off(KIND, SvF64::mul(a, b), 16.0),
        }
    }
    fn left_matrix(a: Q) -> [[f64; 4]; 4] {
        SvF64::left_matrix(a)
    }
    fn right_matrix(b: Q) -> [[f64; 4]; 4] {
        SvF64::right_matrix(b)
    }
    fn rotate(q: Q, p: V) -> V {
        SvF64::rotate(q, p)
    }
    fn rotate_inverse(q: Q, p: V) -> V {
        SvF64::rotate_inverse(q, p)
    }
    fn normalize(q: Q) -> Q {
        SvF64::normalize(q)
    }
    fn try_normalize(q: Q) -> Option<Q> {
        SvF64::try_normalize(q)
    }
    fn try_inverse(q: Q) -> Option<Q> {
        SvF64::try_inverse(q)
    }
    fn from_rotation_vector(phi: V) -> Q {
        match KIND {
            ULPS => off(KIND, SvF64::from_rotation_vector(phi), 64.0),
            _ => quatspec::sv::f64::table::from_rotation_vector_as_written(phi),
        }
    }
    fn to_rotation_vector(q: Q) -> V {
        SvF64::to_rotation_vector(q)
    }
    fn norm(q: Q) -> f64 {
        SvF64::norm(q)
    }
    fn norm_squared(q: Q) -> f64 {
        SvF64::norm_squared(q)
    }
    fn conjugate(q: Q) -> Q {
        SvF64::conjugate(q)
    }
    fn unit_inverse(q: Q) -> Q {
        // -q*: the same rotation, but not the conjugate the function promises.
        let c = SvF64::unit_inverse(q);
        match KIND {
            ULPS => c,
            _ => [-c[0], -c[1], -c[2], -c[3]],
        }
    }
    fn cross(a: Q, b: Q) -> Q {
        SvF64::cross(a, b)
    }
    fn from_axis_angle(axis: V, angle: f64) -> Q {
        SvF64::from_axis_angle(axis, angle)
    }
    fn try_from_rotation_matrix(m: [[f64; 3]; 3]) -> Option<Q> {
        SvF64::try_from_rotation_matrix(m)
    }
    fn to_rotation_matrix(q: Q) -> [[f64; 3]; 3] {
        SvF64::to_rotation_matrix(q)
    }
    fn from_rotation_matrix(m: [[f64; 3]; 3]) -> Q {
        match KIND {
            ULPS => SvF64::from_rotation_matrix(m),
            _ => quatspec::sv::f64::table::from_rotation_matrix_as_written(m),
        }
    }
    fn derivative(q: Q, omega: V) -> Q {
        // ½ q ⊗ (0, ω): ω in the body frame, the other convention.
        match KIND {
            ULPS => off(KIND, SvF64::derivative(q, omega), 16.0),
            _ => SvF64::mul(q, [0.0, omega[0], omega[1], omega[2]]).map(|x| 0.5 * x),
        }
    }
    fn omega_matrix(omega: V) -> [[f64; 4]; 4] {
        SvF64::omega_matrix(omega)
    }
    fn angular_velocity(q: Q, q_dot: Q) -> V {
        SvF64::angular_velocity(q, q_dot)
    }
    fn step(q: Q, omega: V, h: f64) -> Q {
        match KIND {
            ULPS => off(KIND, SvF64::step(q, omega, h), 256.0),
            _ => quatspec::sv::f64::table::step_as_written(q, omega, h),
        }
    }
    fn integrate(q0: Q, omega: V, t: f64) -> Q {
        off(KIND, SvF64::integrate(q0, omega, t), 256.0)
    }
    fn pow(q: Q, t: f64) -> Q {
        match KIND {
            ULPS => SvF64::pow(q, t),
            _ => quatspec::sv::f64::table::pow_as_written(q, t),
        }
    }
    fn exp(q: Q) -> Q {
        SvF64::exp(q)
    }
    fn log(q: Q) -> Q {
        SvF64::log(q)
    }
    fn slerp(q1: Q, q2: Q, lambda: f64) -> Q {
        match KIND {
            // Off by 32u where q1 · q2 ≥ 0, the pairs that the weight form takes.
            ULPS if SvF64::dot(q1, q2) >= 0.0 => off(KIND, SvF64::slerp(q1, q2, lambda), 16.0),
            ULPS => SvF64::slerp(q1, q2, lambda),
            _ => quatspec::sv::f64::table::slerp_as_written(q1, q2, lambda),
        }
    }
    fn slerp_shortest(q1: Q, q2: Q, lambda: f64) -> Q {
        SvF64::slerp_shortest(q1, q2, lambda)
    }
}

#[test]
fn the_checks_catch_the_tables_literal_formulas_and_plausible_bugs() {
    let checks = code::checks_of::<Mutant<LITERAL>>(&options(200));
    let failed = |name: &str, claim_start: &str| {
        checks.iter().any(|c| {
            c.name == name
                && c.claim.starts_with(claim_start)
                && c.status == Status::Failed
                && c.counterexample.is_some()
        })
    };
    // q from R divides by 4s = 0 at half turns and gives -q for s < 0.
    assert!(failed(
        "from_rotation_matrix",
        "from_rotation_matrix(to_rotation_matrix(q))"
    ));
    // The step as written is 0/0 at ω = 0.
    assert!(failed("step", "|step(q, ω, h)| = |q|"));
    assert!(failed("step", "step(q, ω, h) = integrate(q, ω, h)"));
    // The power as written is 0/0 at v = 0.
    assert!(failed("pow", "pow(q, 0) = identity()"));
    assert!(failed("pow", "pow(q, 1) = q"));
    // The slerp as written is 0/0 at q2 = q1.
    assert!(failed("slerp", "slerp is finite for q2 = ±q1"));
    assert!(failed("slerp", "slerp(q1, q2, 1) = q2"));
    // The rotation vector's axis as written is 0/0 at phi = 0 (the identity's round trip).
    assert!(failed("to_rotation_vector", "|to_rotation_vector(q)| ≤ π"));
    assert!(failed(
        "from_rotation_vector",
        "from_rotation_vector(phi) = (cos"
    ));
    // The plausible bugs.
    assert!(failed("identity", "identity() is (1, 0)"));
    assert!(failed("dot", "dot(a, b) = s₀ s₁ + v₀ᵀ v₁"));
    assert!(failed("unit_inverse", "unit_inverse(q) is (s, -v)"));
    assert!(failed("derivative", "derivative(q, ω) = ½ (0, ω) ⊗ q"));
    // The product in the other order (JPL's), found against its definition.
    let jpl = code::checks_of::<Mutant<JPL>>(&options(200));
    assert!(jpl.iter().any(|c| c.name == "mul"
        && c.claim.starts_with("mul(a, b) = a ⊗ b")
        && c.status == Status::Failed));
    // The functions left as generated still pass.
    let kept: Vec<_> = checks
        .iter()
        .filter(|c| c.name == "mul" || c.name == "rotate")
        .collect();
    assert!(!kept.is_empty());
    for c in kept {
        assert_eq!(c.status, Status::Passed, "{}", c.claim);
    }
    // Errors of a few ulp more than the bounds allow, found against the references.
    let ulps = code::checks_of::<Mutant<ULPS>>(&options(200));
    for (name, claim) in [
        ("dot", "dot(a, b) = s₀ s₁ + v₀ᵀ v₁"),
        ("mul", "mul(a, b) = a ⊗ b"),
        ("derivative", "derivative(q, ω) = ½ (0, ω) ⊗ q"),
        ("from_rotation_vector", "from_rotation_vector(phi) = (cos"),
        ("step", "step(q, ω, h) = (cos x"),
        ("integrate", "integrate(q0, ω, t) = (cos x"),
        ("slerp", "|slerp(q1, q2, λ)| = 1"),
    ] {
        let c = ulps
            .iter()
            .find(|c| c.name == name && c.claim.starts_with(claim));
        assert_eq!(c.map(|c| c.status), Some(Status::Failed), "{name}: {claim}");
    }
    // Where nothing is off, the checks of the same run pass.
    for c in ulps
        .iter()
        .filter(|c| ["rotate", "normalize", "norm"].contains(&c.name.as_str()))
    {
        assert_eq!(c.status, Status::Passed, "{}", c.claim);
    }
    // A counterexample shows the inputs in storage order and both sides.
    let c = checks
        .iter()
        .find(|c| c.name == "from_rotation_matrix")
        .and_then(|c| c.counterexample.as_ref())
        .expect("a counterexample");
    assert_eq!(c.inputs.len(), 1);
    assert_eq!(c.inputs[0].values.len(), 4);
    assert_eq!((c.lhs.len(), c.rhs.len()), (4, 4));
}

/// An implementation with only a product (and the identity): the probe shows its layout and
/// product and nothing else, every check that needs more is not applicable, naming what it
/// lacks, and the product's own checks run.
struct OnlyMul;

impl Api for OnlyMul {
    const NAME: &'static str = "only mul";
    const SCALAR: Scalar = Scalar::F64;
    const LAYOUT: Layout = Layout::Sv;
    fn identity() -> Q {
        SvF64::identity()
    }
    fn mul(a: Q, b: Q) -> Q {
        SvF64::mul(a, b)
    }
}

#[test]
fn a_function_left_out_makes_its_checks_not_applicable_never_passed() {
    let c = quatspec_verify::convention::detect::<OnlyMul>();
    assert_eq!(c.layout, Some(Layout::Sv));
    assert_eq!(c.product, Some(quatspec_verify::Product::Hamilton));
    assert_eq!((c.rotation, c.omega_frame, c.matrix), (None, None, None));
    let checks = code::checks_of::<OnlyMul>(&options(100));
    let mul_ref = checks
        .iter()
        .find(|c| c.claim.starts_with("mul(a, b) = a ⊗ b"))
        .expect("the product's reference check");
    assert_eq!(mul_ref.status, Status::Passed);
    for c in &checks {
        if c.status == Status::NotApplicable {
            assert!(!c.missing.is_empty(), "{}", c.claim);
            assert!(!c.missing.iter().any(|m| m == "mul" || m == "identity"));
        }
    }
    let step = checks
        .iter()
        .find(|c| c.name == "step")
        .expect("a step check");
    assert_eq!(step.status, Status::NotApplicable);
    assert!(
        step.missing.iter().any(|m| m == "step"),
        "{:?}",
        step.missing
    );
    let na = checks
        .iter()
        .filter(|c| c.status == Status::NotApplicable)
        .count();
    assert!(na > 40, "{na} not applicable");
}

/// An implementation whose product panics on some inputs (as nalgebra's `slerp` does at an
/// ambiguous pair): the case fails with its counterexample, and the audit goes on.
struct Panics;

impl Api for Panics {
    const NAME: &'static str = "panics";
    const SCALAR: Scalar = Scalar::F64;
    const LAYOUT: Layout = Layout::Sv;
    fn identity() -> Q {
        SvF64::identity()
    }
    fn mul(a: Q, b: Q) -> Q {
        assert!(a[0] <= 0.5, "no product for s > 0.5");
        SvF64::mul(a, b)
    }
    fn rotate(q: Q, p: V) -> V {
        SvF64::rotate(q, p)
    }
}

#[test]
fn a_panic_of_the_implementation_fails_its_case() {
    let checks = code::checks_of::<Panics>(&options(100));
    let mul = checks
        .iter()
        .find(|c| c.claim.starts_with("mul(a, b) = a ⊗ b"))
        .expect("the product's reference check");
    assert_eq!(mul.status, Status::Failed);
    let x = mul.counterexample.as_ref().expect("a counterexample");
    assert!(x.inputs[0].values[0] > 0.5, "{x:?}");
    let rotate = checks
        .iter()
        .find(|c| c.claim.starts_with("rotate(q, p) = q ⊗ (0, p) ⊗ q*"))
        .expect("the rotation's reference check");
    assert_eq!(rotate.status, Status::Passed);
}

fn module() -> impl Strategy<Value = Module> {
    select(Module::ALL.to_vec())
}

proptest! {
    // Counterexamples are kept in verify/proptest-regressions/code.txt (cargo runs the tests in
    // the package's folder), and replayed first on every later run.
    #![proptest_config(ProptestConfig {
        cases: 256,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/code.txt",
        ))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn mul_preserves_norm(m in module(), a in nonzero_quat(3.0), b in nonzero_quat(3.0)) {
        let c = code::mul_preserves_norm(m, a, b).expect("defined for nonzero a, b");
        prop_assert!(c.ok(), "{:?}", c);
    }

    #[test]
    fn angular_velocity_inverts_derivative(
        m in module(),
        q in nonzero_quat(3.0),
        omega in vec3(-6.0, 3.0),
    ) {
        let c = code::angular_velocity_inverts_derivative(m, q, omega)
            .expect("defined for nonzero q");
        prop_assert!(c.ok(), "{:?}", c);
    }

    #[test]
    fn rotation_matrix_round_trip(m in module(), q in unit_quat()) {
        let c = code::rotation_matrix_inverts(m, q).expect("defined for unit q");
        prop_assert!(c.ok(), "{:?}", c);
    }

    #[test]
    fn slerp_has_constant_rate(
        m in module(),
        (q1, q2) in unit_pair(),
        l1 in lambda(),
        l2 in lambda(),
    ) {
        let c = code::slerp_has_constant_rate(m, q1, q2, l1, l2).expect("defined for unit q1, q2");
        prop_assert!(c.ok(), "{:?}", c);
    }
}
