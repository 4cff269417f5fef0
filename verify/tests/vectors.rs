//! The test vectors (`quatspec_verify::vectors`): the generated code passes every case of its
//! files; exact cases recomputed here with exact rationals, by formulas written again from the
//! API's definitions, are the correctly rounded values of the file; wrong implementations fail
//! the comparison; and a file is the same on every run and reads back as written.

use std::collections::BTreeMap;

use num_bigint::BigInt;
use num_rational::BigRational as R;
use num_traits::{One, Signed, Zero};
use quatspec_core::Layout;
use quatspec_verify::vectors::exact::{is_correctly_rounded, rational};
use quatspec_verify::vectors::{
    self, check, generate_with, load, store, Generated, Implementation, Num, Precision, Value,
    Vectors,
};

/// The four files, generated once per test binary (a fixed hash: these tests do not read the
/// spec).
fn files() -> &'static Vec<Vectors> {
    static FILES: std::sync::OnceLock<Vec<Vectors>> = std::sync::OnceLock::new();
    FILES.get_or_init(|| {
        let mut out = Vec::new();
        for layout in Layout::ALL {
            for p in [Precision::F64, Precision::F32] {
                out.push(generate_with(layout, p, "test".into()));
            }
        }
        out
    })
}

fn layout_of(v: &Vectors) -> Layout {
    Layout::ALL
        .into_iter()
        .find(|l| l.name() == v.layout)
        .expect("a layout")
}

fn precision_of(v: &Vectors) -> Precision {
    v.precision().expect("a scalar type")
}

#[test]
fn the_generated_code_passes_every_case() {
    for v in files() {
        let imp = Generated {
            layout: layout_of(v),
            p: precision_of(v),
        };
        let tallies = check(&imp, v);
        assert_eq!(tallies.len(), v.functions.len(), "every function is run");
        let failed: Vec<String> = tallies
            .iter()
            .filter(|(_, t)| t.passed < t.cases)
            .map(|(f, t)| {
                let i = t.first_failure.unwrap_or_default();
                format!(
                    "{f}: {} of {} failed, first {:?}",
                    t.cases - t.passed,
                    t.cases,
                    v.cases[i]
                )
            })
            .collect();
        assert!(
            failed.is_empty(),
            "{} {}:\n{}",
            v.layout,
            v.scalar,
            failed.join("\n")
        );
    }
}

#[test]
fn every_function_of_the_api_has_cases_of_its_regimes() {
    let v = &files()[0];
    let names = [
        "identity",
        "from_axis_angle",
        "from_rotation_vector",
        "norm",
        "norm_squared",
        "normalize",
        "try_normalize",
        "conjugate",
        "inverse",
        "unit_inverse",
        "try_inverse",
        "dot",
        "cross",
        "mul",
        "left_matrix",
        "right_matrix",
        "rotate",
        "rotate_inverse",
        "to_rotation_matrix",
        "from_rotation_matrix",
        "try_from_rotation_matrix",
        "derivative",
        "omega_matrix",
        "angular_velocity",
        "step",
        "pow",
        "exp",
        "log",
        "to_rotation_vector",
        "slerp",
        "slerp_shortest",
        "integrate",
    ];
    for n in names {
        assert!(v.functions.contains_key(n), "{n} has no entry");
        assert!(v.cases.iter().any(|c| c.function == n), "{n} has no case");
    }
    assert_eq!(v.functions.len(), names.len());
    for regime in [
        "random",
        "identity",
        "tiny_angle",
        "near_half_turn",
        "half_turn",
        "antiparallel",
        "non_unit",
        "subnormal",
        "huge",
        "zero",
    ] {
        assert!(
            v.cases
                .iter()
                .any(|c| c.regimes.iter().any(|r| r == regime)),
            "no case of {regime}"
        );
    }
    assert!(v.cases.len() < 5000, "{} cases", v.cases.len());
}

#[test]
fn a_file_is_the_same_on_every_run_and_reads_back_as_written() {
    let a = generate_with(Layout::Vs, Precision::F32, "x".into()).to_json();
    let b = generate_with(Layout::Vs, Precision::F32, "x".into()).to_json();
    assert!(a == b, "two generations differ");
    for v in files() {
        let text = v.to_json();
        let back = Vectors::from_json(&text).expect("the file reads back");
        assert_eq!(back.to_json(), text, "{} {} round trip", v.layout, v.scalar);
        // Every number of the file is a float of its scalar type.
        let p = precision_of(v);
        for c in &back.cases {
            for x in c
                .expected
                .flat()
                .into_iter()
                .chain(c.inputs.values().flat_map(Value::flat))
            {
                assert!(x.is_nan() || p.round(x) == x, "{x} is not a {}", v.scalar);
            }
        }
    }
    assert!(Vectors::from_json("{\"layout\": 1}").is_err());
}

#[test]
fn the_layouts_hold_the_same_cases_in_their_own_order() {
    let (sv, vs) = (&files()[0], &files()[2]);
    assert_eq!(sv.cases.len(), vs.cases.len());
    for (a, b) in sv.cases.iter().zip(&vs.cases) {
        assert_eq!(a.function, b.function);
        if a.function == "mul" {
            let qa = a.inputs["a"].array::<4>().unwrap();
            let qb = b.inputs["a"].array::<4>().unwrap();
            assert_eq!(
                qa.map(f64::to_bits),
                load(Layout::Vs, &qb).map(f64::to_bits)
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Exact cases recomputed with exact rationals, by formulas written here again

fn q_(x: f64) -> R {
    rational(x).expect("a finite input")
}

/// A quaternion input in math order [s, x, y, z], as exact rationals.
fn quat(v: &Vectors, c: &vectors::Case, k: &str) -> Option<[R; 4]> {
    let q = c.inputs.get(k)?.array::<4>()?;
    if !q.iter().all(|x| x.is_finite()) {
        return None;
    }
    Some(load(layout_of(v), &q).map(q_))
}

fn vec3(c: &vectors::Case, k: &str) -> Option<[R; 3]> {
    let p = c.inputs.get(k)?.array::<3>()?;
    if !p.iter().all(|x| x.is_finite()) {
        return None;
    }
    Some(p.map(q_))
}

/// The Hamilton product, i j = k, from i² = j² = k² = ijk = -1 written out.
fn hamilton(a: &[R; 4], b: &[R; 4]) -> [R; 4] {
    let (s0, x0, y0, z0) = (&a[0], &a[1], &a[2], &a[3]);
    let (s1, x1, y1, z1) = (&b[0], &b[1], &b[2], &b[3]);
    [
        s0 * s1 - x0 * x1 - y0 * y1 - z0 * z1,
        s0 * x1 + x0 * s1 + y0 * z1 - z0 * y1,
        s0 * y1 + y0 * s1 + z0 * x1 - x0 * z1,
        s0 * z1 + z0 * s1 + x0 * y1 - y0 * x1,
    ]
}

fn conj(q: &[R; 4]) -> [R; 4] {
    [q[0].clone(), -q[1].clone(), -q[2].clone(), -q[3].clone()]
}

/// The exact results of a case in the file's component order, where this test knows the
/// function: plain values, or squares of values under a root (with their signs).
enum Exact {
    Plain(Vec<R>),
    Roots(Vec<(R, bool)>),
}

fn exact_of(v: &Vectors, c: &vectors::Case) -> Option<Exact> {
    let l = layout_of(v);
    let in_layout = |m: [R; 4]| -> Vec<R> {
        let idx = store(l, &[0.0, 1.0, 2.0, 3.0]);
        idx.iter().map(|&i| m[i as usize].clone()).collect()
    };
    let sum2 = |q: &[R; 4]| -> R { q.iter().map(|x| x * x).sum() };
    Some(match c.function.as_str() {
        "mul" => Exact::Plain(in_layout(hamilton(&quat(v, c, "a")?, &quat(v, c, "b")?))),
        "dot" => {
            let (a, b) = (quat(v, c, "a")?, quat(v, c, "b")?);
            Exact::Plain(vec![a.iter().zip(&b).map(|(x, y)| x * y).sum()])
        }
        "norm_squared" => Exact::Plain(vec![sum2(&quat(v, c, "q")?)]),
        "inverse" => {
            let q = quat(v, c, "q")?;
            let n = sum2(&q);
            if n.is_zero() {
                return None;
            }
            Exact::Plain(in_layout(conj(&q).map(|x| x / &n)))
        }
        "cross" => {
            let (a, b) = (quat(v, c, "a")?, quat(v, c, "b")?);
            let ab = hamilton(&a, &b);
            let ba = hamilton(&conj(&b), &conj(&a));
            let half = R::new(BigInt::one(), BigInt::from(2));
            let d: [R; 4] = std::array::from_fn(|i| (&ab[i] - &ba[i]) * &half);
            Exact::Plain(in_layout(d))
        }
        "rotate" | "rotate_inverse" => {
            // p + 2s(v × p) + 2v × (v × p), the formula the API names; for rotate_inverse -s.
            let q = quat(v, c, "q")?;
            let p = vec3(c, "p")?;
            let s = if c.function == "rotate" {
                q[0].clone()
            } else {
                -q[0].clone()
            };
            let w = [q[1].clone(), q[2].clone(), q[3].clone()];
            let cr = |a: &[R; 3], b: &[R; 3]| -> [R; 3] {
                [
                    &a[1] * &b[2] - &a[2] * &b[1],
                    &a[2] * &b[0] - &a[0] * &b[2],
                    &a[0] * &b[1] - &a[1] * &b[0],
                ]
            };
            let t = cr(&w, &p);
            let tt = cr(&w, &t);
            let two = R::from_integer(BigInt::from(2));
            Exact::Plain(
                (0..3)
                    .map(|i| &p[i] + &two * &s * &t[i] + &two * &tt[i])
                    .collect(),
            )
        }
        "to_rotation_matrix" => {
            // R p = rotate(q, p) for the unit vectors: column j of R is the rotation of e_j.
            let q = quat(v, c, "q")?;
            let (s, w) = (&q[0], [&q[1], &q[2], &q[3]]);
            let two = R::from_integer(BigInt::from(2));
            let mut m = vec![R::zero(); 9];
            for j in 0..3 {
                let mut e = [R::zero(), R::zero(), R::zero()];
                e[j] = R::one();
                let vx = [
                    w[1] * &e[2] - w[2] * &e[1],
                    w[2] * &e[0] - w[0] * &e[2],
                    w[0] * &e[1] - w[1] * &e[0],
                ];
                let vvx = [
                    w[1] * &vx[2] - w[2] * &vx[1],
                    w[2] * &vx[0] - w[0] * &vx[2],
                    w[0] * &vx[1] - w[1] * &vx[0],
                ];
                for i in 0..3 {
                    m[3 * i + j] = &e[i] + &two * s * &vx[i] + &two * &vvx[i];
                }
            }
            Exact::Plain(m)
        }
        "norm" => Exact::Roots(vec![(sum2(&quat(v, c, "q")?), false)]),
        "normalize" => {
            let q = quat(v, c, "q")?;
            let n = sum2(&q);
            if n.is_zero() {
                return None;
            }
            let parts: Vec<(R, bool)> = q.iter().map(|x| (x * x / &n, x.is_negative())).collect();
            let idx = store(l, &[0.0, 1.0, 2.0, 3.0]);
            Exact::Roots(idx.iter().map(|&i| parts[i as usize].clone()).collect())
        }
        _ => return None,
    })
}

/// Whether x is sqrt(r2) (with the sign given) correctly rounded: the exact root lies within
/// half the gap to x's neighbours, compared by squares, and on a tie x's significand is even.
fn root_correctly_rounded(x: f64, r2: &R, negative: bool, p: Precision) -> bool {
    if negative != (x < 0.0) && x != 0.0 {
        return false;
    }
    let a = x.abs();
    if a.is_infinite() {
        // ∞ where the root is at least the largest finite number plus half its ulp.
        let m = q_(p.max()) + q_(p.ulp(p.max())) / R::from_integer(BigInt::from(2));
        return *r2 >= &m * &m;
    }
    if r2.is_zero() {
        return a == 0.0;
    }
    let ulp = p.ulp(a);
    let below = if a > p.min_normal() && p.ulp(a * (1.0 - p.eps() / 4.0)) < ulp {
        ulp / 2.0
    } else {
        ulp
    };
    let lo = q_(a) - q_(below) / R::from_integer(BigInt::from(2));
    let hi = q_(a) + q_(ulp) / R::from_integer(BigInt::from(2));
    let (lo2, hi2) = (&lo * &lo, &hi * &hi);
    let even = match p {
        Precision::F64 => a.to_bits() & 1 == 0,
        Precision::F32 => (a as f32).to_bits() & 1 == 0,
    };
    (lo2 < *r2 || (lo2 == *r2 && even)) && (*r2 < hi2 || (*r2 == hi2 && even))
}

#[test]
fn exact_cases_are_the_correctly_rounded_exact_values() {
    let mut checked = 0;
    for v in files() {
        let p = precision_of(v);
        for c in &v.cases {
            let Some(exact) = exact_of(v, c) else {
                continue;
            };
            let got = c.expected.flat();
            match exact {
                Exact::Plain(want) => {
                    assert_eq!(got.len(), want.len(), "{c:?}");
                    for (x, r) in got.iter().zip(&want) {
                        assert!(
                            is_correctly_rounded(*x, r, p),
                            "{x} is not {r} rounded: {c:?}"
                        );
                    }
                }
                Exact::Roots(want) => {
                    for (x, (r2, neg)) in got.iter().zip(&want) {
                        assert!(root_correctly_rounded(*x, r2, *neg, p), "{x}: {c:?}");
                    }
                }
            }
            checked += 1;
        }
    }
    assert!(checked > 2000, "{checked} cases recomputed");
}

#[test]
fn the_correct_rounding_test_rejects_a_neighbour() {
    // The sample's test is not vacuous: the next float up fails it.
    let v = &files()[0];
    let c = v
        .cases
        .iter()
        .find(|c| c.function == "mul")
        .expect("a mul case");
    let Some(Exact::Plain(want)) = exact_of(v, c) else {
        panic!("mul is recomputed")
    };
    let x = c.expected.flat()[0];
    assert!(is_correctly_rounded(x, &want[0], Precision::F64));
    let next = f64::from_bits(x.to_bits() + 1);
    assert!(!is_correctly_rounded(next, &want[0], Precision::F64));
    assert!(root_correctly_rounded(
        2f64.sqrt(),
        &R::from_integer(2.into()),
        false,
        Precision::F64
    ));
    let up = f64::from_bits(2f64.sqrt().to_bits() + 1);
    assert!(!root_correctly_rounded(
        up,
        &R::from_integer(2.into()),
        false,
        Precision::F64
    ));
}

// ---------------------------------------------------------------------------------------------
// Wrong implementations fail

/// The generated module with one function replaced.
struct Mutant {
    base: Generated,
    function: &'static str,
    wrong: fn(&Generated, &BTreeMap<String, Value>) -> Option<Value>,
}

impl Implementation for Mutant {
    fn call(&self, function: &str, inputs: &BTreeMap<String, Value>) -> Option<Value> {
        if function == self.function {
            (self.wrong)(&self.base, inputs)
        } else {
            self.base.call(function, inputs)
        }
    }
}

fn num(x: f64) -> Value {
    Value::Number(Num(x))
}

/// mul with the sign of one term flipped: z0 y1 added in the x component instead of taken.
fn mul_sign_flipped(g: &Generated, i: &BTreeMap<String, Value>) -> Option<Value> {
    let a = load(g.layout, &i["a"].array::<4>()?);
    let b = load(g.layout, &i["b"].array::<4>()?);
    let r = g.p.round(1.0);
    let m = [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] + a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
    .map(|x| g.p.round(x * r));
    Some(Value::of_slice(&store(g.layout, &m)))
}

fn transposed_matrix(g: &Generated, i: &BTreeMap<String, Value>) -> Option<Value> {
    let m = g.call("to_rotation_matrix", i)?.matrix::<3>()?;
    let t: [[f64; 3]; 3] = std::array::from_fn(|r| std::array::from_fn(|c| m[c][r]));
    Some(Value::of_rows(&t))
}

/// from_axis_angle with the half angle taken for the angle: (cos θ, axis sin θ).
fn whole_angle(g: &Generated, i: &BTreeMap<String, Value>) -> Option<Value> {
    let mut j = i.clone();
    let angle = i["angle"].number()?;
    j.insert("angle".into(), num(g.p.round(2.0 * angle)));
    g.call("from_axis_angle", &j)
}

/// slerp_shortest that never negates q₂: the long way where q₁·q₂ < 0.
fn long_way(g: &Generated, i: &BTreeMap<String, Value>) -> Option<Value> {
    g.call("slerp", i)
}

/// rotate by the conjugate: the inverse rotation.
fn inverse_rotation(g: &Generated, i: &BTreeMap<String, Value>) -> Option<Value> {
    g.call("rotate_inverse", i)
}

/// log with the vector part doubled (the angle θ for θ/2).
fn log_full_angle(g: &Generated, i: &BTreeMap<String, Value>) -> Option<Value> {
    let l = g.call("log", i)?.array::<4>()?;
    let m = load(g.layout, &l);
    let d = [m[0], 2.0 * m[1], 2.0 * m[2], 2.0 * m[3]];
    Some(Value::of_slice(&store(g.layout, &d)))
}

/// mul off by a few ulps: each component moved by 8 ulps of its size.
fn mul_off_by_ulps(g: &Generated, i: &BTreeMap<String, Value>) -> Option<Value> {
    let m = g.call("mul", i)?.array::<4>()?;
    let big = m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    Some(Value::of_slice(&m.map(|x| x + 8.0 * g.p.ulp(big))))
}

#[test]
fn wrong_implementations_fail_their_cases() {
    type Wrong = fn(&Generated, &BTreeMap<String, Value>) -> Option<Value>;
    let mutants: [(&str, &str, Wrong); 7] = [
        ("mul", "one sign flipped", mul_sign_flipped),
        ("to_rotation_matrix", "transposed", transposed_matrix),
        (
            "from_axis_angle",
            "the half angle taken for the angle",
            whole_angle,
        ),
        ("slerp_shortest", "the long way", long_way),
        ("rotate", "the inverse rotation", inverse_rotation),
        ("log", "the full angle for the half", log_full_angle),
        ("mul", "8 ulps off", mul_off_by_ulps),
    ];
    for v in files() {
        let base = Generated {
            layout: layout_of(v),
            p: precision_of(v),
        };
        for (function, what, wrong) in mutants {
            let m = Mutant {
                base,
                function,
                wrong,
            };
            let t = &check(&m, v)[function];
            let failed = t.cases - t.passed;
            // Every case where the mutant's answer differs in earnest: at least a tenth.
            assert!(
                failed * 10 >= t.cases,
                "{} {}: {function} {what} failed only {failed} of {} cases",
                v.layout,
                v.scalar,
                t.cases
            );
        }
    }
}
