//! The data of the plots: each singular function's error against the distance to its singular
//! point, the table's literal form beside the public function, and each public function's
//! error distribution in ulp on the test vectors' inputs.
//!
//! Everything is computed in layout `sv` (whose storage order is the math order; `vs` is the
//! same code permuted, as the layout proofs show) from fixed inputs, so the data are the same
//! on every run. The reference of every point is the vectors' (`crate::vectors::functions`):
//! the formula in exact rationals or at 384 bits, rounded once. Errors are in ulps of the
//! largest expected component (`crate::vectors::error_ulp`), ∞ where a result is not finite.

use quatspec_core::Layout;

use crate::code::rotation_matrix_of;
use crate::vectors::functions::{self, Arg, Env};
use crate::vectors::{error_ulp, generate_with, Generated, Implementation, Precision, Value};

/// The axis of every sweep: exactly unit (0.36² + 0.48² + 0.8² = 1).
const AXIS: [f64; 3] = [0.36, -0.48, 0.8];
/// The unit quaternion q, q₁ or q₀ of the sweeps that take one: exactly unit.
const Q1: [f64; 4] = [0.5, 0.5, 0.5, 0.5];
/// The parameter t or λ of pow and slerp.
const T: f64 = 0.3;
/// Points per series, log-spaced from [`FAR`] down to the series' least distance.
const POINTS: usize = 29;
/// The largest distance of every sweep.
pub const FAR: f64 = 1e-1;

/// How close a sweep goes: where the literal form loses digits by cancellation, to about ε of
/// the type; where it is 0/0 only at the point itself, down to where squares underflow and
/// beyond.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reach {
    Epsilon,
    Underflow,
}

impl Reach {
    fn nearest(self, p: Precision) -> f64 {
        match (self, p) {
            (Reach::Epsilon, Precision::F64) => 1e-15,
            (Reach::Epsilon, Precision::F32) => 1e-7,
            (Reach::Underflow, Precision::F64) => 1e-300,
            (Reach::Underflow, Precision::F32) => 1e-40,
        }
    }
}

/// One sweep: which function, towards which point, and how its inputs are made from the
/// distance d.
#[derive(Clone, Copy, Debug)]
struct Plan {
    id: &'static str,
    row: u32,
    function: &'static str,
    literal: &'static str,
    toward: &'static str,
    inputs: &'static str,
    reach: Reach,
}

const PLANS: [Plan; 9] = [
    Plan {
        id: "sweep-from-rotation-matrix",
        row: 9,
        function: "from_rotation_matrix",
        literal: "table::from_rotation_matrix_as_written",
        toward: "a half turn",
        inputs: "M = R(q) rounded, q = (d, √(1 − d²) a): d is s, 0 at a half turn",
        reach: Reach::Epsilon,
    },
    Plan {
        id: "sweep-from-rotation-vector",
        row: 1,
        function: "from_rotation_vector",
        literal: "table::from_rotation_vector_as_written",
        toward: "φ = 0",
        inputs: "φ = d a",
        reach: Reach::Underflow,
    },
    Plan {
        id: "sweep-step",
        row: 12,
        function: "step",
        literal: "table::step_as_written",
        toward: "ω = 0",
        inputs: "q = (½, ½, ½, ½), ω = d a, h = 1",
        reach: Reach::Underflow,
    },
    Plan {
        id: "sweep-exp",
        row: 13,
        function: "exp",
        literal: "table::exp_as_written",
        toward: "v = 0",
        inputs: "q = (0, d a)",
        reach: Reach::Underflow,
    },
    Plan {
        id: "sweep-pow",
        row: 13,
        function: "pow",
        literal: "table::pow_as_written",
        toward: "the identity (φ = 0)",
        inputs: "q = (√(1 − d²), d a), t = 0.3",
        reach: Reach::Underflow,
    },
    Plan {
        id: "sweep-to-rotation-vector",
        row: 13,
        function: "to_rotation_vector",
        literal: "2 log(q)ᵥ, the table's φ = 2 log q (the generated log)",
        toward: "a half turn (|φ| = π)",
        inputs: "q = (−d, √(1 − d²) a): the angle just past π",
        reach: Reach::Epsilon,
    },
    Plan {
        id: "sweep-slerp-same",
        row: 14,
        function: "slerp",
        literal: "table::slerp_as_written",
        toward: "q₂ = q₁",
        inputs: "q₁ = (½, ½, ½, ½), q₂ = q₁ ⊗ (√(1 − d²), d a) rounded, λ = 0.3",
        reach: Reach::Epsilon,
    },
    Plan {
        id: "sweep-slerp-opposite",
        row: 14,
        function: "slerp",
        literal: "table::slerp_as_written",
        toward: "q₂ = −q₁",
        inputs: "q₁ = (½, ½, ½, ½), q₂ = −q₁ ⊗ (√(1 − d²), d a) rounded, λ = 0.3",
        reach: Reach::Epsilon,
    },
    Plan {
        id: "sweep-integrate",
        row: 14,
        function: "integrate",
        literal: "table::integrate_as_written",
        toward: "ω = 0",
        inputs: "q₀ = (½, ½, ½, ½), ω = d a, t = 1",
        reach: Reach::Underflow,
    },
];

/// One line of a sweep plot: a form in one scalar type, (distance, error in ulp) per point.
#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub p: Precision,
    /// The table's literal form (true) or the public function.
    pub literal: bool,
    pub points: Vec<(f64, f64)>,
    /// The error at the singular point itself (d = 0), which a log axis cannot show.
    pub at_point: f64,
}

/// The error of a function and its literal form against the distance to a singular point.
#[derive(Clone, Debug)]
pub struct Sweep {
    pub id: &'static str,
    pub row: u32,
    pub function: &'static str,
    pub literal: &'static str,
    pub toward: &'static str,
    pub inputs: &'static str,
    pub series: Vec<Series>,
}

/// Every sweep, each with four series: the literal form and the function, in f32 and f64.
pub fn sweeps() -> Vec<Sweep> {
    let Some(ctx) = crate::vectors::precise::Ctx::new() else {
        unreachable!("astro-float's constants cache allocates")
    };
    let mut env = Env {
        p: Precision::F64,
        ctx,
        unit: true,
    };
    let refs = functions::all();
    PLANS
        .iter()
        .map(|plan| {
            let Some(reference) = refs.iter().find(|f| f.name == plan.function) else {
                unreachable!("every swept function has a vector reference")
            };
            let mut series = Vec::new();
            for p in [Precision::F64, Precision::F32] {
                env.p = p;
                let nearest = plan.reach.nearest(p);
                let mut lit = Vec::new();
                let mut pub_ = Vec::new();
                let mut at = (0.0, 0.0);
                for k in 0..=POINTS {
                    // Log-spaced from FAR to `nearest`, then d = 0.
                    let d = if k == POINTS {
                        0.0
                    } else {
                        let f = k as f64 / (POINTS - 1) as f64;
                        FAR * (nearest / FAR).powf(f)
                    };
                    let args = inputs(plan.id, d, p);
                    let want = (reference.eval)(&mut env, &args);
                    let want = Value::of_slice(&want.out.flat());
                    let (l, r) = forms(plan.id, p, &args);
                    let el = error_ulp(&Value::of_slice(&l), &want, p);
                    let er = error_ulp(&Value::of_slice(&r), &want, p);
                    if k == POINTS {
                        at = (el, er);
                    } else {
                        lit.push((d, el));
                        pub_.push((d, er));
                    }
                }
                let name = super::scalar_name(p);
                series.push(Series {
                    label: format!("{} ({name})", plan.literal),
                    p,
                    literal: true,
                    points: lit,
                    at_point: at.0,
                });
                series.push(Series {
                    label: format!("{} ({name})", plan.function),
                    p,
                    literal: false,
                    points: pub_,
                    at_point: at.1,
                });
            }
            Sweep {
                id: plan.id,
                row: plan.row,
                function: plan.function,
                literal: plan.literal,
                toward: plan.toward,
                inputs: plan.inputs,
                series,
            }
        })
        .collect()
}

/// √(1 − d²), the scalar part of a unit quaternion whose vector part has norm d.
fn cosine(d: f64) -> f64 {
    (1.0 - d * d).sqrt()
}

/// The Hamilton product in f64, math order.
fn mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// A sweep's arguments at distance d, math order, rounded to the type.
fn inputs(id: &str, d: f64, p: Precision) -> Vec<Arg> {
    let r = |x: f64| p.round(x);
    let q = |a: [f64; 4]| Arg::Q(a.map(r));
    let v = |a: [f64; 3]| Arg::V(a.map(r));
    let s = |x: f64| Arg::S(r(x));
    let along = AXIS.map(|a| a * d);
    let near_one = [cosine(d), along[0], along[1], along[2]];
    match id {
        "sweep-from-rotation-matrix" => {
            let m = rotation_matrix_of(&[
                d,
                AXIS[0] * cosine(d),
                AXIS[1] * cosine(d),
                AXIS[2] * cosine(d),
            ]);
            vec![Arg::M3(m.map(|row| row.map(r)))]
        }
        "sweep-from-rotation-vector" => vec![v(along)],
        "sweep-step" => vec![q(Q1), v(along), s(1.0)],
        "sweep-exp" => vec![q([0.0, along[0], along[1], along[2]])],
        "sweep-pow" => vec![q(near_one), s(T)],
        "sweep-to-rotation-vector" => {
            let c = cosine(d);
            vec![q([-d, AXIS[0] * c, AXIS[1] * c, AXIS[2] * c])]
        }
        "sweep-slerp-same" => vec![q(Q1), q(mul(Q1, near_one)), s(T)],
        "sweep-slerp-opposite" => vec![q(Q1), q(mul(Q1, near_one).map(|x| -x)), s(T)],
        "sweep-integrate" => vec![q(Q1), v(along), s(1.0)],
        _ => unreachable!("a sweep of PLANS"),
    }
}

/// The literal form's and the public function's results (math order) on a sweep's arguments.
fn forms(id: &str, p: Precision, args: &[Arg]) -> (Vec<f64>, Vec<f64>) {
    match p {
        Precision::F64 => forms_f64(id, args),
        Precision::F32 => forms_f32(id, args),
    }
}

macro_rules! forms {
    ($fname:ident, $t:ident) => {
        fn $fname(id: &str, args: &[Arg]) -> (Vec<f64>, Vec<f64>) {
            use quatspec::sv::$t as g;
            let q = |i: usize| match &args[i] {
                Arg::Q(q) => q.map(|x| x as $t),
                _ => unreachable!("a quaternion argument"),
            };
            let v = |i: usize| match &args[i] {
                Arg::V(v) => v.map(|x| x as $t),
                _ => unreachable!("a vector argument"),
            };
            let s = |i: usize| match &args[i] {
                Arg::S(x) => *x as $t,
                _ => unreachable!("a scalar argument"),
            };
            let m = |i: usize| match &args[i] {
                Arg::M3(m) => m.map(|row| row.map(|x| x as $t)),
                _ => unreachable!("a matrix argument"),
            };
            let up = |x: &[$t]| x.iter().map(|&c| c as f64).collect::<Vec<f64>>();
            match id {
                "sweep-from-rotation-matrix" => (
                    up(&g::table::from_rotation_matrix_as_written(m(0))),
                    up(&g::from_rotation_matrix(m(0))),
                ),
                "sweep-from-rotation-vector" => (
                    up(&g::table::from_rotation_vector_as_written(v(0))),
                    up(&g::from_rotation_vector(v(0))),
                ),
                "sweep-step" => (
                    up(&g::table::step_as_written(q(0), v(1), s(2))),
                    up(&g::step(q(0), v(1), s(2))),
                ),
                "sweep-exp" => (up(&g::table::exp_as_written(q(0))), up(&g::exp(q(0)))),
                "sweep-pow" => (
                    up(&g::table::pow_as_written(q(0), s(1))),
                    up(&g::pow(q(0), s(1))),
                ),
                "sweep-to-rotation-vector" => {
                    let l = g::log(q(0));
                    (
                        up(&[2.0 * l[1], 2.0 * l[2], 2.0 * l[3]]),
                        up(&g::to_rotation_vector(q(0))),
                    )
                }
                "sweep-slerp-same" | "sweep-slerp-opposite" => (
                    up(&g::table::slerp_as_written(q(0), q(1), s(2))),
                    up(&g::slerp(q(0), q(1), s(2))),
                ),
                "sweep-integrate" => (
                    up(&g::table::integrate_as_written(q(0), v(1), s(2))),
                    up(&g::integrate(q(0), v(1), s(2))),
                ),
                _ => unreachable!("a sweep of PLANS"),
            }
        }
    };
}

forms!(forms_f64, f64);
forms!(forms_f32, f32);

/// The bins of the error distributions, in ulp: exactly 0, then up to each bound; the last
/// bin holds everything larger, a non-finite mismatch included.
pub const BINS: [(&str, f64); 9] = [
    ("0", 0.0),
    ("≤ ½", 0.5),
    ("≤ 1", 1.0),
    ("≤ 2", 2.0),
    ("≤ 4", 4.0),
    ("≤ 8", 8.0),
    ("≤ 16", 16.0),
    ("≤ 64", 64.0),
    ("> 64", f64::INFINITY),
];

/// One public function's errors on the vectors of one scalar type: cases per bin, the
/// worst error, and the number of cases.
#[derive(Clone, Debug)]
pub struct Histogram {
    pub counts: [usize; BINS.len()],
    pub worst: f64,
    pub cases: usize,
}

/// A public function's error distribution in f64 and in f32.
#[derive(Clone, Debug)]
pub struct Distribution {
    pub function: String,
    pub f64: Histogram,
    pub f32: Histogram,
}

fn bin(err: f64) -> usize {
    BINS.iter()
        .position(|&(_, hi)| err <= hi)
        .unwrap_or(BINS.len() - 1)
}

/// The error distributions of every function of the vectors, in the vectors' order, with
/// the generated module of layout `sv` run on each case of the vectors of f64 and of f32.
pub fn distributions() -> Vec<Distribution> {
    let mut per = Vec::new();
    for p in [Precision::F64, Precision::F32] {
        let v = generate_with(Layout::Sv, p, String::new());
        let imp = Generated {
            layout: Layout::Sv,
            p,
        };
        let mut out: Vec<(String, Histogram)> = Vec::new();
        for c in &v.cases {
            let Some(got) = imp.call(&c.function, &c.inputs) else {
                continue;
            };
            let err = error_ulp(&got, &c.expected, p);
            let i = match out.iter().position(|(f, _)| *f == c.function) {
                Some(i) => i,
                None => {
                    out.push((
                        c.function.clone(),
                        Histogram {
                            counts: [0; BINS.len()],
                            worst: 0.0,
                            cases: 0,
                        },
                    ));
                    out.len() - 1
                }
            };
            let h = &mut out[i].1;
            h.counts[bin(err)] += 1;
            h.cases += 1;
            if err.is_nan() || err > h.worst {
                h.worst = err;
            }
        }
        per.push(out);
    }
    let (f32s, f64s) = (per.pop().unwrap_or_default(), per.pop().unwrap_or_default());
    f64s.into_iter()
        .filter_map(|(function, h64)| {
            let h32 = f32s.iter().find(|(f, _)| *f == function)?.1.clone();
            Some(Distribution {
                function,
                f64: h64,
                f32: h32,
            })
        })
        .collect()
}

/// The number of cases of the vectors of one type, for the page's text.
pub fn cases(d: &[Distribution], p: Precision) -> usize {
    d.iter()
        .map(|x| match p {
            Precision::F64 => x.f64.cases,
            Precision::F32 => x.f32.cases,
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_literal_form_of_row_9_blows_up_where_the_function_does_not() {
        let all = sweeps();
        let s = all
            .iter()
            .find(|s| s.id == "sweep-from-rotation-matrix")
            .expect("row 9's sweep");
        let f64s: Vec<&Series> = s.series.iter().filter(|x| x.p == Precision::F64).collect();
        let worst = |x: &Series| x.points.iter().map(|p| p.1).fold(0.0, f64::max);
        let lit = f64s.iter().find(|x| x.literal).expect("literal");
        let public = f64s.iter().find(|x| !x.literal).expect("public");
        assert!(worst(lit) > 1e6, "{:?}", lit.points);
        assert!(worst(public) < 16.0, "{:?}", public.points);
    }

    #[test]
    fn bins_take_each_error_once() {
        assert_eq!(bin(0.0), 0);
        assert_eq!(bin(0.25), 1);
        assert_eq!(bin(1.0), 2);
        assert_eq!(bin(100.0), 8);
        assert_eq!(bin(f64::INFINITY), 8);
        assert_eq!(bin(f64::NAN), 8);
    }
}
