//! The vectors file: its serde types, its JSON text (written by hand, a case a line, numbers in
//! the shortest decimal form that reads back as the same float of the file's scalar type), and
//! the comparison rule every runner applies.
//!
//! Numbers that are not finite are the strings "NaN", "inf" and "-inf", as in the audit's
//! report (`core/src/report.rs`); a `None` is `null`; -0 is written `-0.0` so that it reads back
//! as a float in every JSON reader.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::exact::Precision;

/// The comparison rule, as the file states it.
pub const COMPARISON: &str = "A case passes when the result has the expected shape (null for \
    null, the same nesting of arrays otherwise) and error <= tolerance_ulp. Where an expected \
    component is \"NaN\" the result's must be NaN, where it is \"inf\" or \"-inf\" the same \
    infinity; the other components must be finite, and error = max |got - expected| / ulp(scale) \
    over them, where scale is the largest |expected| of those components of the result and \
    ulp(x) is the spacing of the file's scalar type at x: 2^(e+1-p) for 2^e <= x < 2^(e+1), p = \
    24 (f32) or 53 (f64), and the least subnormal (2^-149, 2^-1074) below the least normal \
    number, so also where the scale is 0. The sign of a zero is not compared. tolerance_ulp 0 \
    means exactly the expected value. Quaternions are in the file's layout order (sv: [s, x, y, \
    z], vs: [x, y, z, s]); 3x3 matrices are arrays of rows, row-major, acting on column vectors; \
    4x4 matrices are arrays of rows with rows and columns in the layout's order.";

/// A value of the file: a number (maybe not finite), an array, or `null`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Value {
    Null,
    Number(Num),
    List(Vec<Value>),
}

/// A number that may be "NaN", "inf" or "-inf", as the audit's report writes it.
pub use quatspec_core::report::Float as Num;

impl Value {
    /// Every number, in order.
    pub fn flat(&self) -> Vec<f64> {
        let mut out = Vec::new();
        self.collect(&mut out);
        out
    }

    fn collect(&self, out: &mut Vec<f64>) {
        match self {
            Value::Null => {}
            Value::Number(n) => out.push(n.0),
            Value::List(l) => l.iter().for_each(|v| v.collect(out)),
        }
    }

    /// The nesting of arrays and their lengths (numbers as 0), to compare shapes.
    fn shape(&self) -> String {
        match self {
            Value::Null => "null".into(),
            Value::Number(_) => "n".into(),
            Value::List(l) => {
                let inner: Vec<String> = l.iter().map(Value::shape).collect();
                format!("[{}]", inner.join(","))
            }
        }
    }

    /// Every number rounded to p.
    fn round(&mut self, p: Precision) {
        match self {
            Value::Null => {}
            Value::Number(n) => n.0 = p.round(n.0),
            Value::List(l) => l.iter_mut().for_each(|v| v.round(p)),
        }
    }

    /// The value as a number, if it is one.
    pub fn number(&self) -> Option<f64> {
        match self {
            Value::Number(n) => Some(n.0),
            _ => None,
        }
    }

    /// The value as an array of N numbers.
    pub fn array<const N: usize>(&self) -> Option<[f64; N]> {
        match self {
            Value::List(l) if l.len() == N => {
                let v: Option<Vec<f64>> = l.iter().map(Value::number).collect();
                v.and_then(|v| v.try_into().ok())
            }
            _ => None,
        }
    }

    /// The value as an N x N matrix of rows.
    pub fn matrix<const N: usize>(&self) -> Option<[[f64; N]; N]> {
        match self {
            Value::List(l) if l.len() == N => {
                let rows: Option<Vec<[f64; N]>> = l.iter().map(Value::array::<N>).collect();
                rows.and_then(|v| v.try_into().ok())
            }
            _ => None,
        }
    }

    pub fn of_slice(v: &[f64]) -> Value {
        Value::List(v.iter().map(|x| Value::Number(Num(*x))).collect())
    }

    pub fn of_rows<const N: usize>(m: &[[f64; N]]) -> Value {
        Value::List(m.iter().map(|r| Value::of_slice(r)).collect())
    }
}

/// What the file says about one function.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FunctionInfo {
    /// The parameters, in the order of the API's signature.
    pub params: Vec<String>,
    /// The formula the expected values are computed from.
    pub formula: String,
    /// Exact values rounded once (true) or high-precision values rounded once (false).
    pub exact: bool,
    /// How the reference is evaluated and rounded, and its own error.
    pub reference: String,
    /// The error bound the tolerances come from.
    pub tolerance: String,
}

/// One case.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Case {
    pub function: String,
    pub regimes: Vec<String>,
    pub inputs: BTreeMap<String, Value>,
    pub expected: Value,
    pub tolerance_ulp: f64,
}

/// A vectors file.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Vectors {
    pub layout: String,
    pub scalar: String,
    pub spec_sha256: String,
    /// The command that writes the file.
    pub generator: String,
    pub comparison: String,
    pub functions: BTreeMap<String, FunctionInfo>,
    pub cases: Vec<Case>,
}

impl Vectors {
    /// Reads a file; the error says what is wrong and where.
    /// Numbers are read as f64 and then rounded to the file's scalar type: the shortest digits
    /// of an f32 are that f32's, not an f64's.
    pub fn from_json(text: &str) -> Result<Vectors, serde_json::Error> {
        let mut v: Vectors = serde_json::from_str(text)?;
        if let Some(p) = v.precision() {
            for c in &mut v.cases {
                c.expected.round(p);
                c.inputs.values_mut().for_each(|x| x.round(p));
            }
        }
        Ok(v)
    }

    /// The scalar type of the file (`None` for a name other than f32 and f64).
    pub fn precision(&self) -> Option<Precision> {
        match self.scalar.as_str() {
            "f32" => Some(Precision::F32),
            "f64" => Some(Precision::F64),
            _ => None,
        }
    }

    /// The JSON text: the top fields a line each, every function and every case on a line of
    /// its own, inputs in the order of the parameters.
    pub fn to_json(&self) -> String {
        let p = self.precision().unwrap_or(Precision::F64);
        let mut out = String::new();
        out.push_str("{\n");
        for (k, v) in [
            ("layout", &self.layout),
            ("scalar", &self.scalar),
            ("spec_sha256", &self.spec_sha256),
            ("generator", &self.generator),
            ("comparison", &self.comparison),
        ] {
            let _ = writeln!(out, "{}: {},", string(k), string(v));
        }
        out.push_str("\"functions\": {\n");
        let n = self.functions.len();
        for (i, (name, f)) in self.functions.iter().enumerate() {
            let params: Vec<String> = f.params.iter().map(|s| string(s)).collect();
            let _ = write!(
                out,
                "{}: {{\"params\": [{}], \"formula\": {}, \"exact\": {}, \"reference\": {}, \
                 \"tolerance\": {}}}",
                string(name),
                params.join(", "),
                string(&f.formula),
                f.exact,
                string(&f.reference),
                string(&f.tolerance)
            );
            out.push_str(if i + 1 < n { ",\n" } else { "\n" });
        }
        out.push_str("},\n\"cases\": [\n");
        let n = self.cases.len();
        for (i, c) in self.cases.iter().enumerate() {
            let regimes: Vec<String> = c.regimes.iter().map(|s| string(s)).collect();
            let order = self
                .functions
                .get(&c.function)
                .map(|f| f.params.clone())
                .unwrap_or_else(|| c.inputs.keys().cloned().collect());
            let inputs: Vec<String> = order
                .iter()
                .filter_map(|k| {
                    c.inputs
                        .get(k)
                        .map(|v| format!("{}: {}", string(k), value(v, p)))
                })
                .collect();
            let _ = write!(
                out,
                "{{\"function\": {}, \"regimes\": [{}], \"inputs\": {{{}}}, \"expected\": {}, \
                 \"tolerance_ulp\": {}}}",
                string(&c.function),
                regimes.join(", "),
                inputs.join(", "),
                value(&c.expected, p),
                number(c.tolerance_ulp, Precision::F64)
            );
            out.push_str(if i + 1 < n { ",\n" } else { "\n" });
        }
        out.push_str("]\n}\n");
        out
    }
}

/// A JSON string literal.
fn string(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

fn value(v: &Value, p: Precision) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Number(n) => number(n.0, p),
        Value::List(l) => {
            let parts: Vec<String> = l.iter().map(|x| value(x, p)).collect();
            format!("[{}]", parts.join(", "))
        }
    }
}

/// x in the shortest decimal form that reads back as the same float of p (Rust's formatting
/// of f32 and f64 gives the shortest digits), positional or with an exponent, whichever is
/// shorter; the strings "NaN", "inf", "-inf" where x is not finite.
pub fn number(x: f64, p: Precision) -> String {
    if x.is_nan() {
        return "\"NaN\"".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "\"inf\"" } else { "\"-inf\"" }.into();
    }
    if x == 0.0 {
        return if x.is_sign_negative() { "-0.0" } else { "0" }.into();
    }
    let (plain, sci) = match p {
        Precision::F32 => (format!("{}", x as f32), format!("{:e}", x as f32)),
        Precision::F64 => (format!("{x}"), format!("{x:e}")),
    };
    if sci.len() < plain.len() {
        sci
    } else {
        plain
    }
}

/// The error of a result against a case's expected value, by [`COMPARISON`]: in ulps of the
/// file's scalar type, ∞ where the shapes differ or a non-finite component is not matched.
pub fn error_ulp(got: &Value, expected: &Value, p: Precision) -> f64 {
    if got.shape() != expected.shape() {
        return f64::INFINITY;
    }
    let (g, e) = (got.flat(), expected.flat());
    let mut scale = 0.0f64;
    for (a, b) in g.iter().zip(&e) {
        if b.is_nan() {
            if !a.is_nan() {
                return f64::INFINITY;
            }
        } else if b.is_infinite() {
            if a != b {
                return f64::INFINITY;
            }
        } else if !a.is_finite() {
            return f64::INFINITY;
        } else {
            scale = scale.max(b.abs());
        }
    }
    let ulp = p.ulp(scale);
    let mut worst = 0.0f64;
    for (a, b) in g.iter().zip(&e) {
        if b.is_finite() {
            worst = worst.max((a - b).abs() / ulp);
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_shortest_and_read_back() {
        assert_eq!(number(0.5, Precision::F64), "0.5");
        assert_eq!(number(1e-300, Precision::F64), "1e-300");
        assert_eq!(number(0.1f32 as f64, Precision::F32), "0.1");
        assert_eq!(number(-0.0, Precision::F64), "-0.0");
        assert_eq!(number(f64::NAN, Precision::F64), "\"NaN\"");
        for x in [0.1, 1.0 / 3.0, 1e300, 5e-324, f64::MAX, 123456789.0, 2.5e-8] {
            let s = number(x, Precision::F64);
            assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
            let y = x as f32;
            if y.is_finite() && y != 0.0 {
                let s = number(y as f64, Precision::F32);
                assert_eq!(s.parse::<f64>().unwrap() as f32, y, "{s}");
            }
        }
    }

    #[test]
    fn the_comparison_measures_in_ulps_of_the_largest_component() {
        let p = Precision::F64;
        let e = Value::of_slice(&[1.0, 0.0]);
        let g = Value::of_slice(&[1.0, f64::EPSILON]);
        assert_eq!(error_ulp(&g, &e, p), 1.0);
        assert_eq!(error_ulp(&Value::Null, &e, p), f64::INFINITY);
        let nan = Value::of_slice(&[f64::NAN, 0.0]);
        assert_eq!(error_ulp(&nan, &nan, p), 0.0);
        assert_eq!(error_ulp(&g, &nan, p), f64::INFINITY);
        // A zero expected value: the unit is the least subnormal.
        let z = Value::of_slice(&[0.0]);
        assert_eq!(error_ulp(&Value::of_slice(&[5e-324]), &z, p), 1.0);
    }
}
