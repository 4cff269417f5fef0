//! The language-neutral test vectors: for every function of the API, cases with inputs, the
//! expected output computed independently of the generated code, the allowed error in ulp and
//! regime tags, written as one JSON file per layout and scalar type.
//!
//! `cargo run --release -p quatspec-verify -- vectors --layout sv|vs --scalar f32|f64 --out
//! FILE.json` writes a file ([`command`]); [`generate`] makes one, [`Vectors::from_json`] reads
//! one back, and [`check`] runs an implementation (the generated code, [`Generated`], or any
//! other) against one with the file's own comparison rule ([`format::COMPARISON`]).
//!
//! - `exact.rs`: correct rounding of exact rationals and of square roots of rationals;
//! - `precise.rs`: the high-precision evaluator (astro-float) of the transcendental references;
//! - `functions.rs`: each function's formula, reference and tolerance bound;
//! - `cases.rs`: the inputs by regime;
//! - `format.rs`: the file's types, its JSON text and the comparison rule;
//! - `generated.rs`: the generated modules as an [`Implementation`].

pub mod cases;
pub mod exact;
pub mod format;
pub mod functions;
pub mod generated;
pub mod precise;

use std::collections::BTreeMap;
use std::process::ExitCode;

use quatspec_core::Layout;

pub use exact::Precision;
pub use format::{error_ulp, Case, FunctionInfo, Num, Value, Vectors, COMPARISON};
pub use functions::{Arg, Kind, Out};
pub use generated::Generated;

use functions::{Env, Expect};

/// The vectors of one layout and scalar type.
pub fn generate(layout: Layout, p: Precision) -> Vectors {
    let spec_sha256 = quatspec_core::project_spec()
        .map(|s| quatspec_core::sha256::sha256_hex(s.source.as_bytes()))
        .unwrap_or_default();
    generate_with(layout, p, spec_sha256)
}

/// [`generate`] with the spec's hash given.
pub fn generate_with(layout: Layout, p: Precision, spec_sha256: String) -> Vectors {
    let Some(ctx) = precise::Ctx::new() else {
        unreachable!("astro-float's constants cache allocates")
    };
    let mut env = Env { p, ctx, unit: true };
    let mut infos = BTreeMap::new();
    let mut out = Vec::new();
    for f in functions::all() {
        infos.insert(
            f.name.to_string(),
            FunctionInfo {
                params: f.params.iter().map(|(n, _)| n.to_string()).collect(),
                formula: f.formula.into(),
                exact: f.exact,
                reference: f.reference.into(),
                tolerance: f.tolerance.into(),
            },
        );
        for mut input in cases::inputs(f.name, p) {
            // Every input is a float of T (the cases round most of theirs already).
            input.args = input.args.iter().map(|a| round_arg(a, p)).collect();
            env.unit = input.unit;
            let want = (f.eval)(&mut env, &input.args);
            let inputs = f
                .params
                .iter()
                .zip(&input.args)
                .map(|((n, _), a)| (n.to_string(), arg_value(a, layout)))
                .collect();
            out.push(Case {
                function: f.name.into(),
                regimes: input.regimes.iter().map(|s| s.to_string()).collect(),
                inputs,
                expected: out_value(&want.out, layout),
                tolerance_ulp: tolerance(&want, p),
            });
        }
    }
    Vectors {
        layout: layout.name().into(),
        scalar: cases::precision_name(p).into(),
        spec_sha256,
        generator: format!(
            "cargo run --release -p quatspec-verify -- vectors --layout {} --scalar {} --out FILE",
            layout.name(),
            cases::precision_name(p)
        ),
        comparison: COMPARISON.into(),
        functions: infos,
        cases: out,
    }
}

/// A case's tolerance in ulps of its scale: the bound over the ulp of the largest finite
/// expected component, plus half an ulp where the expected value was rounded; rounded up to
/// two decimals.
fn tolerance(want: &Expect, p: Precision) -> f64 {
    let scale = want
        .out
        .flat()
        .iter()
        .filter(|x| x.is_finite())
        .fold(0.0f64, |a, x| a.max(x.abs()));
    let t = want.bound / p.ulp(scale) + if want.rounded { 0.5 } else { 0.0 };
    if t < 1e12 {
        (t * 100.0).ceil() / 100.0
    } else if t.is_finite() {
        t
    } else {
        // A bound of a result past T's range: the expected value is ∞ there, and its
        // components are compared as such; the tolerance stays a number.
        0.0
    }
}

/// The storage index's math component: storage i holds component `math_of(l, i)`.
fn math_of(l: Layout, i: usize) -> usize {
    (0..4).find(|&c| l.storage_of(c) == i).unwrap_or(i)
}

/// A math-order quaternion in the layout's order.
pub fn store(l: Layout, q: &[f64; 4]) -> [f64; 4] {
    std::array::from_fn(|i| q[math_of(l, i)])
}

/// A stored quaternion back in math order.
pub fn load(l: Layout, q: &[f64; 4]) -> [f64; 4] {
    std::array::from_fn(|c| q[l.storage_of(c)])
}

fn round_arg(a: &Arg, p: Precision) -> Arg {
    let r = |x: f64| p.round(x);
    match a {
        Arg::S(x) => Arg::S(r(*x)),
        Arg::V(v) => Arg::V(v.map(r)),
        Arg::Q(q) => Arg::Q(q.map(r)),
        Arg::M3(m) => Arg::M3(m.map(|row| row.map(r))),
    }
}

fn arg_value(a: &Arg, l: Layout) -> Value {
    match a {
        Arg::S(x) => Value::Number(Num(*x)),
        Arg::V(v) => Value::of_slice(v),
        Arg::Q(q) => Value::of_slice(&store(l, q)),
        Arg::M3(m) => Value::of_rows(m),
    }
}

fn out_value(o: &Out, l: Layout) -> Value {
    match o {
        Out::S(x) => Value::Number(Num(*x)),
        Out::V(v) => Value::of_slice(v),
        Out::Q(q) => Value::of_slice(&store(l, q)),
        Out::M3(m) => Value::of_rows(m),
        Out::M4(m) => {
            let rows: Vec<[f64; 4]> = (0..4)
                .map(|i| std::array::from_fn(|j| m[math_of(l, i)][math_of(l, j)]))
                .collect();
            Value::of_rows(&rows)
        }
        Out::Nothing => Value::Null,
    }
}

/// An implementation of the API to run the vectors against: it evaluates one function on a
/// case's inputs (in the file's layout and scalar type) and returns its result as the file
/// writes it, or `None` where it has no such function.
pub trait Implementation {
    fn call(&self, function: &str, inputs: &BTreeMap<String, Value>) -> Option<Value>;
}

/// One function's results against a file.
#[derive(Clone, Debug, Default)]
pub struct Tally {
    pub cases: usize,
    pub passed: usize,
    /// The largest error in ulp, and the tolerance of that case.
    pub worst: f64,
    pub worst_tolerance: f64,
    /// The largest error / tolerance over the cases with a nonzero tolerance.
    pub worst_ratio: f64,
    /// The index of the first failing case.
    pub first_failure: Option<usize>,
}

/// Runs an implementation against every case of a file, by the file's comparison rule: a tally
/// per function (functions it does not have are left out).
pub fn check(imp: &dyn Implementation, v: &Vectors) -> BTreeMap<String, Tally> {
    let p = v.precision().unwrap_or(Precision::F64);
    let mut out: BTreeMap<String, Tally> = BTreeMap::new();
    for (i, c) in v.cases.iter().enumerate() {
        let Some(got) = imp.call(&c.function, &c.inputs) else {
            continue;
        };
        let err = error_ulp(&got, &c.expected, p);
        let t = out.entry(c.function.clone()).or_default();
        t.cases += 1;
        if err <= c.tolerance_ulp {
            t.passed += 1;
        } else if t.first_failure.is_none() {
            t.first_failure = Some(i);
        }
        if err.is_nan() || err > t.worst {
            t.worst = err;
            t.worst_tolerance = c.tolerance_ulp;
        }
        if c.tolerance_ulp > 0.0 {
            t.worst_ratio = t.worst_ratio.max(err / c.tolerance_ulp);
        }
    }
    out
}

const USAGE: &str = "\
usage: quatspec-verify vectors --layout sv|vs --scalar f32|f64 --out FILE.json

Writes the test vectors of one layout and scalar type, then runs the generated module of that
layout and type against them and prints each function's worst error against its tolerance.
Exits with 1 when the generated code fails a case.";

/// The `vectors` subcommand: `args` are the arguments after `vectors`.
pub fn command(args: &[String]) -> ExitCode {
    let mut layout = None;
    let mut scalar = None;
    let mut file = None;
    let mut it = args.iter();
    let fail = |e: String| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    };
    while let Some(a) = it.next() {
        let mut value = |what: &str| it.next().cloned().ok_or(format!("{a} takes {what}"));
        match a.as_str() {
            "--layout" => match value("sv or vs") {
                Ok(v) => match Layout::ALL.into_iter().find(|l| l.name() == v) {
                    Some(l) => layout = Some(l),
                    None => return fail(format!("--layout takes sv or vs, not `{v}`")),
                },
                Err(e) => return fail(e),
            },
            "--scalar" => match value("f32 or f64").as_deref() {
                Ok("f32") => scalar = Some(Precision::F32),
                Ok("f64") => scalar = Some(Precision::F64),
                Ok(v) => return fail(format!("--scalar takes f32 or f64, not `{v}`")),
                Err(e) => return fail(e.clone()),
            },
            "--out" => match value("a file name") {
                Ok(f) => file = Some(f),
                Err(e) => return fail(e),
            },
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            other => {
                return fail(format!(
                    "unknown argument `{other}` of vectors (try --help)"
                ))
            }
        }
    }
    let (Some(layout), Some(p), Some(file)) = (layout, scalar, file.clone()) else {
        let missing = [
            (layout.is_none(), "--layout"),
            (scalar.is_none(), "--scalar"),
            (file.is_none(), "--out"),
        ]
        .iter()
        .filter(|(m, _)| *m)
        .map(|(_, n)| *n)
        .collect::<Vec<_>>()
        .join(", ");
        return fail(format!("vectors needs {missing} (try --help)"));
    };
    let start = std::time::Instant::now();
    let v = generate(layout, p);
    let text = v.to_json();
    let took = start.elapsed().as_secs_f64();
    if let Err(e) = std::fs::write(&file, &text) {
        return fail(format!("cannot write {file}: {e}"));
    }
    println!(
        "wrote {file}: {} cases of {} functions, {} bytes, in {took:.2} s",
        v.cases.len(),
        v.functions.len(),
        text.len()
    );
    let tallies = check(&Generated { layout, p }, &v);
    print!("{}", table(&tallies, &v));
    if tallies.values().any(|t| t.passed < t.cases) {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

/// A table of tallies: function, cases, passed, worst error (and that case's tolerance), the
/// worst error / tolerance, and the first failing case's number in the file.
pub fn table(tallies: &BTreeMap<String, Tally>, v: &Vectors) -> String {
    let mut out = format!(
        "{:<26} {:>5} {:>6} {:>12} {:>12} {:>9}  first failure\n",
        "function", "cases", "passed", "worst ulp", "its tol", "err/tol"
    );
    let order: Vec<&String> = {
        let mut seen = Vec::new();
        for c in &v.cases {
            if !seen.contains(&&c.function) {
                seen.push(&c.function);
            }
        }
        seen
    };
    for name in order {
        let Some(t) = tallies.get(name) else { continue };
        let first = t
            .first_failure
            .map(|i| format!("case {i}"))
            .unwrap_or_else(|| "-".into());
        out.push_str(&format!(
            "{:<26} {:>5} {:>6} {:>12} {:>12} {:>9.3}  {first}\n",
            name,
            t.cases,
            t.passed,
            short(t.worst),
            short(t.worst_tolerance),
            t.worst_ratio
        ));
    }
    out
}

fn short(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x:.3}")
    } else {
        format!("{x:.3e}")
    }
}
