//! The audit of other implementations (`quatspec_verify::adapters`, `--impl`): the conventions
//! probe names the conventions of the generated modules, of glam and nalgebra and of a JPL and a
//! passive fixture; the checks catch wrong implementations; functions left out make checks not
//! applicable; and what the README says of each library is what the audit finds.

use quatspec_core::Layout;
use quatspec_verify::adapters::{self, GlamF32, GlamF64, NalgebraF32, NalgebraF64};
use quatspec_verify::code::{self, Api, SvF64, VsF64, M3, M4, Q, V};
use quatspec_verify::convention::detect;
use quatspec_verify::{
    Check, Convention, Frame, MatrixSide, Options, Product, Report, Scalar, Sense, Status,
};

fn options(cases: usize) -> Options {
    Options {
        cases,
        ..Options::default()
    }
}

fn convention(
    layout: Layout,
    product: Product,
    rotation: Sense,
    omega_frame: Option<Frame>,
    matrix: MatrixSide,
) -> Convention {
    Convention {
        layout: Some(layout),
        product: Some(product),
        rotation: Some(rotation),
        omega_frame,
        matrix: Some(matrix),
    }
}

/// `vs::f64` under the JPL conventions: the product in the other order (a ⊗ b of JPL is b ⊗ a
/// of Hamilton), a passive rotation, ω in the body frame (q̇ = ½ (0, ω) ⊗ q in JPL's product),
/// and the passive rotation's matrix.
struct JplFixture;

/// `vs::f64` with a passive rotation: rotate is the generated rotate_inverse, and its matrix is
/// the generated one, which then acts on rows.
struct PassiveFixture;

fn transpose(m: M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i]))
}

impl Api for JplFixture {
    const NAME: &'static str = "JPL fixture";
    const SCALAR: Scalar = Scalar::F64;
    const LAYOUT: Layout = Layout::Vs;
    fn identity() -> Q {
        VsF64::identity()
    }
    fn mul(a: Q, b: Q) -> Q {
        VsF64::mul(b, a)
    }
    fn rotate(q: Q, p: V) -> V {
        VsF64::rotate_inverse(q, p)
    }
    fn derivative(q: Q, omega: V) -> Q {
        VsF64::mul(q, [omega[0], omega[1], omega[2], 0.0]).map(|x| 0.5 * x)
    }
    fn to_rotation_matrix(q: Q) -> M3 {
        transpose(VsF64::to_rotation_matrix(q))
    }
}

impl Api for PassiveFixture {
    const NAME: &'static str = "passive fixture";
    const SCALAR: Scalar = Scalar::F64;
    const LAYOUT: Layout = Layout::Vs;
    fn identity() -> Q {
        VsF64::identity()
    }
    fn mul(a: Q, b: Q) -> Q {
        VsF64::mul(a, b)
    }
    fn rotate(q: Q, p: V) -> V {
        VsF64::rotate_inverse(q, p)
    }
    fn derivative(q: Q, omega: V) -> Q {
        VsF64::derivative(q, omega)
    }
    fn to_rotation_matrix(q: Q) -> M3 {
        VsF64::to_rotation_matrix(q)
    }
}

#[test]
fn the_probe_names_each_implementations_conventions() {
    use Layout::*;
    use MatrixSide::*;
    use Product::*;
    use Sense::*;
    let ours = |l| convention(l, Hamilton, Active, Some(Frame::Fixed), Column);
    assert_eq!(detect::<SvF64>(), ours(Sv));
    assert_eq!(detect::<VsF64>(), ours(Vs));
    assert_eq!(detect::<code::SvF32>(), ours(Sv));
    // The peers have no derivative, so they cannot show the frame of ω.
    let peer = convention(Vs, Hamilton, Active, None, Column);
    assert_eq!(detect::<GlamF32>(), peer);
    assert_eq!(detect::<GlamF64>(), peer);
    assert_eq!(detect::<NalgebraF32>(), peer);
    assert_eq!(detect::<NalgebraF64>(), peer);
    assert_eq!(
        detect::<JplFixture>(),
        convention(Vs, Jpl, Passive, Some(Frame::Body), Column)
    );
    assert_eq!(
        detect::<PassiveFixture>(),
        convention(Vs, Hamilton, Passive, Some(Frame::Fixed), Row)
    );
}

/// `vs::f64` with one plausible bug each: `SIGN` flips one component of the product, `HALF`
/// takes the angle for the half angle in from_axis_angle, `TRANSPOSED` returns the rotation
/// matrix transposed, `LONG` makes slerp_shortest take the long way (the plain slerp).
struct Wrong<const BUG: u8>;

const SIGN: u8 = 0;
const HALF: u8 = 1;
const TRANSPOSED: u8 = 2;
const LONG: u8 = 3;

macro_rules! forward {
    ($($f:ident($($a:ident: $t:ty),*) -> $r:ty;)*) => {
        $(fn $f($($a: $t),*) -> $r { VsF64::$f($($a),*) })*
    };
}

impl<const BUG: u8> Api for Wrong<BUG> {
    const NAME: &'static str = "a wrong vs::f64";
    const SCALAR: Scalar = Scalar::F64;
    const LAYOUT: Layout = Layout::Vs;
    fn mul(a: Q, b: Q) -> Q {
        let mut m = VsF64::mul(a, b);
        if BUG == SIGN {
            m[1] = -m[1];
        }
        m
    }
    fn from_axis_angle(axis: V, angle: f64) -> Q {
        let angle = if BUG == HALF { 2.0 * angle } else { angle };
        VsF64::from_axis_angle(axis, angle)
    }
    fn to_rotation_matrix(q: Q) -> M3 {
        let m = VsF64::to_rotation_matrix(q);
        if BUG == TRANSPOSED {
            transpose(m)
        } else {
            m
        }
    }
    fn slerp_shortest(q1: Q, q2: Q, lambda: f64) -> Q {
        if BUG == LONG {
            VsF64::slerp(q1, q2, lambda)
        } else {
            VsF64::slerp_shortest(q1, q2, lambda)
        }
    }
    forward! {
        identity() -> Q;
        dot(a: Q, b: Q) -> f64;
        inverse(q: Q) -> Q;
        left_matrix(a: Q) -> M4;
        right_matrix(b: Q) -> M4;
        rotate(q: Q, p: V) -> V;
        rotate_inverse(q: Q, p: V) -> V;
        normalize(q: Q) -> Q;
        try_normalize(q: Q) -> Option<Q>;
        try_inverse(q: Q) -> Option<Q>;
        from_rotation_vector(phi: V) -> Q;
        to_rotation_vector(q: Q) -> V;
        norm(q: Q) -> f64;
        norm_squared(q: Q) -> f64;
        conjugate(q: Q) -> Q;
        unit_inverse(q: Q) -> Q;
        cross(a: Q, b: Q) -> Q;
        try_from_rotation_matrix(m: M3) -> Option<Q>;
        from_rotation_matrix(m: M3) -> Q;
        derivative(q: Q, omega: V) -> Q;
        omega_matrix(omega: V) -> M4;
        angular_velocity(q: Q, q_dot: Q) -> V;
        step(q: Q, omega: V, h: f64) -> Q;
        integrate(q0: Q, omega: V, t: f64) -> Q;
        pow(q: Q, t: f64) -> Q;
        exp(q: Q) -> Q;
        log(q: Q) -> Q;
        slerp(q1: Q, q2: Q, lambda: f64) -> Q;
    }
}

/// The statuses of `checks` for the function `name`, by claim.
fn failed(checks: &[Check], name: &str) -> Vec<String> {
    checks
        .iter()
        .filter(|c| c.name == name && c.status == Status::Failed)
        .map(|c| c.claim.clone())
        .collect()
}

fn starts(claims: &[String], prefix: &str) -> bool {
    claims.iter().any(|c| c.starts_with(prefix))
}

#[test]
fn the_checks_catch_a_wrong_implementation() {
    let opts = options(200);
    // Every bug is caught by its function's checks, with a counterexample, while the
    // functions left as generated pass.
    let sign = code::checks_of::<Wrong<SIGN>>(&opts);
    assert!(
        starts(&failed(&sign, "mul"), "mul(a, b) = a ⊗ b"),
        "{:?}",
        failed(&sign, "mul")
    );
    let half = code::checks_of::<Wrong<HALF>>(&opts);
    assert!(!failed(&half, "from_axis_angle").is_empty());
    let transposed = code::checks_of::<Wrong<TRANSPOSED>>(&opts);
    assert!(starts(
        &failed(&transposed, "to_rotation_matrix"),
        "to_rotation_matrix(q)·p = q ⊗ (0, p) ⊗ q*"
    ));
    let long = code::checks_of::<Wrong<LONG>>(&opts);
    assert!(starts(
        &failed(&long, "slerp_shortest"),
        "slerp_shortest(q1, q2, 1) = σq2"
    ));
    for (checks, bug) in [
        (&sign, "mul"),
        (&half, "from_axis_angle"),
        (&transposed, "to_rotation_matrix"),
        (&long, "slerp_shortest"),
    ] {
        for c in checks
            .iter()
            .filter(|c| c.name == bug && c.status == Status::Failed)
        {
            assert!(c.counterexample.is_some(), "{}", c.claim);
        }
        for c in checks
            .iter()
            .filter(|c| ["rotate", "normalize", "step"].contains(&c.name.as_str()))
        {
            assert_eq!(c.status, Status::Passed, "{bug}: {}", c.claim);
        }
        assert!(checks.iter().all(|c| c.status != Status::NotApplicable));
    }
}

/// What an --impl run finds of each library: the README's summary says these, and no more.
#[test]
fn what_the_readme_says_of_glam_and_nalgebra_holds() {
    let opts = options(300);
    let glam32 = adapters::audit_named("glam-f32", &opts).expect("glam-f32");
    let glam64 = adapters::audit_named("glam-f64", &opts).expect("glam-f64");
    let na32 = adapters::audit_named("nalgebra-f32", &opts).expect("nalgebra-f32");
    let na64 = adapters::audit_named("nalgebra-f64", &opts).expect("nalgebra-f64");
    for a in [&glam32, &glam64, &na32, &na64] {
        let f = |name: &str| failed(&a.checks, name);
        // The product and the rotation of a vector hold to the tolerance of the generated code.
        for name in ["mul", "rotate", "dot", "to_rotation_matrix"] {
            assert!(f(name).is_empty(), "{} {name}: {:?}", a.name, f(name));
        }
        // |q| overflows for large components (no scaling), and normalize with it.
        assert!(
            starts(&f("norm"), "norm(q) = |q| for q of every magnitude"),
            "{}",
            a.name
        );
        assert!(
            starts(&f("normalize"), "normalize(q) = q/|q|"),
            "{}",
            a.name
        );
        // from_rotation_matrix does not choose s ≥ 0 as the API does.
        assert!(starts(
            &f("from_rotation_matrix"),
            "from_rotation_matrix(to_rotation_matrix(q)) = ±q with s >= 0"
        ));
        // to_rotation_vector of q and -q differ.
        assert!(starts(
            &f("to_rotation_vector"),
            "to_rotation_vector(q) = to_rotation_vector(-q)"
        ));
        // slerp_shortest(q1, q2, 0) is not exactly q1.
        assert!(starts(
            &f("slerp_shortest"),
            "slerp_shortest(q1, q2, 0) = q1 exactly"
        ));
    }
    for a in [&glam32, &glam64] {
        let f = |name: &str| failed(&a.checks, name);
        // |φ| reaches 2π: glam's angle is 2 atan2(|v|, w) without choosing w ≥ 0.
        assert!(
            starts(&f("to_rotation_vector"), "|to_rotation_vector(q)| ≤ π"),
            "{}",
            a.name
        );
        // slerp_long (the slerp along q1 to q2) is NaN at q2 = -q1.
        assert!(
            starts(&f("slerp"), "slerp is finite for q2 = ±q1"),
            "{}",
            a.name
        );
        // slerp_shortest keeps its norm and its constant rate.
        assert!(
            !starts(&f("slerp_shortest"), "|slerp_shortest"),
            "{}",
            a.name
        );
    }
    for a in [&na32, &na64] {
        let f = |name: &str| failed(&a.checks, name);
        // Close pairs lose half the digits: the angle is acos(q1·q2) and its sine √(1 - c²).
        assert!(starts(
            &f("slerp_shortest"),
            "slerp_shortest(q1, q2, λ) = W₁q1 + W₂σq2 (exact weights) for close pairs"
        ));
        // A pair whose q1·q2 rounds to 1 gives q1, at λ = 1 too.
        assert!(starts(
            &f("slerp_shortest"),
            "slerp_shortest(q1, q2, 1) = σq2"
        ));
        // pow(q, 0) is NaN at the identity (powf is exp(t ln q), and ln's axis is 0/0 there);
        // exp(log(q)) loses a vector part of 5e-10.
        assert!(starts(&f("pow"), "pow(q, 0) = identity() exactly"));
        assert!(starts(&f("exp"), "exp(log(q)) = q"));
        // try_normalize is UnitQuaternion::try_new(q, 0): None for a tiny q whose |q|² underflows.
        assert!(starts(
            &f("try_normalize"),
            "try_normalize(q) is None exactly where"
        ));
    }
    // Its report reads back, conventions and all.
    let report = Report {
        spec_sha256: String::new(),
        implementation: Some(na64.name.to_string()),
        convention: Some(na64.convention.clone()),
        checks: na64.checks.clone(),
    };
    let text = report.to_json();
    for field in [
        r#""layout": "vs""#,
        r#""product": "hamilton""#,
        r#""rotation": "active""#,
        r#""omega_frame": null"#,
        r#""matrix": "column""#,
    ] {
        assert!(text.contains(field), "{field} in {text:.400}");
    }
    assert!(text.contains(r#""status": "not_applicable""#));
    // (Compared as text: a NaN in a counterexample is not equal to itself.)
    let back = Report::from_json(&text).expect("reads back");
    assert_eq!(back.convention, report.convention);
    assert_eq!(back.to_json(), text);
}

#[path = "../examples/own_type.rs"]
#[allow(dead_code)]
mod own_type;

/// The README's example adapter compiles, and its type passes the checks of what it has.
#[test]
fn the_example_adapter_passes_what_it_can_take() {
    let checks = code::checks_of::<own_type::Mine>(&options(200));
    let ran: Vec<&Check> = checks
        .iter()
        .filter(|c| c.status != Status::NotApplicable)
        .collect();
    assert!(ran.len() >= 8, "{} checks ran", ran.len());
    for c in ran {
        assert_eq!(c.status, Status::Passed, "{}", c.claim);
    }
}

/// The JUnit XML of an --impl run: a failure per failed check, a skipped case per check that
/// is not applicable, every element closed, and the reserved characters of the claims escaped.
#[test]
fn junit_shows_failures_and_checks_not_applicable() {
    let a = adapters::audit_named("nalgebra-f64", &options(100)).expect("nalgebra-f64");
    let xml = quatspec_verify::junit::junit(a.name, &a.checks);
    let count = |s: Status| a.checks.iter().filter(|c| c.status == s).count();
    assert!(count(Status::Failed) > 0 && count(Status::NotApplicable) > 0);
    assert_eq!(xml.matches("<failure ").count(), count(Status::Failed));
    assert_eq!(
        xml.matches("<skipped ").count(),
        count(Status::NotApplicable)
    );
    assert_eq!(xml.matches("<testcase ").count(), a.checks.len());
    assert_eq!(
        xml.matches("<testsuite ").count(),
        xml.matches("</testsuite>").count()
    );
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites "));
    assert!(xml.ends_with("</testsuites>\n"));
    // "|q| >= 1e-3" and "sin²Θ < 64δ" appear in claims: no raw < or > inside attribute values.
    for line in xml.lines().filter(|l| l.contains("name=\"")) {
        let inner = line
            .trim()
            .trim_start_matches('<')
            .trim_end_matches('>')
            .trim_end_matches('/');
        assert!(!inner.contains('<') && !inner.contains('>'), "{line}");
    }
}
