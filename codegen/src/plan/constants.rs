//! Constants of a graph in one scalar type: which nodes depend on no input, the values the
//! generated code computes for them, and how a rational is written ([`Written`]).

use quatspec_core::graph::{Graph, Id, Node};
use quatspec_core::model::{Func, TypeConst};
use quatspec_core::rational::Rational;

use super::Planner;
use crate::Scalar;

/// How the generated code writes a rational constant: whether it is negative (then written
/// `-` and its magnitude), and its magnitude: where it has an exact decimal, the type's value
/// nearest to it (as the compiler rounds that decimal), written as the shortest decimal the
/// compiler reads back as that value, or as the standard library's constant where it is one
/// (clippy rejects a literal of more digits than the type holds, and one that spells such a
/// constant: `excessive_precision`, `approx_constant`); else as the quotient of two integers
/// (`n.0 / d.0`), which the code divides in the scalar type.
#[derive(Clone, Debug, PartialEq)]
pub enum Written {
    Decimal(String),
    Std(&'static str, f64),
    Quotient(String, String),
}

/// The constants of `core::f64::consts` (and `core::f32::consts`) that clippy's
/// `approx_constant` knows, by name, with the fewest digits at which it takes a literal for one.
const STD_CONSTANTS: [(&str, f64, usize); 19] = [
    ("E", std::f64::consts::E, 4),
    ("FRAC_1_PI", std::f64::consts::FRAC_1_PI, 4),
    ("FRAC_1_SQRT_2", std::f64::consts::FRAC_1_SQRT_2, 5),
    ("FRAC_2_PI", std::f64::consts::FRAC_2_PI, 5),
    ("FRAC_2_SQRT_PI", std::f64::consts::FRAC_2_SQRT_PI, 5),
    ("FRAC_PI_2", std::f64::consts::FRAC_PI_2, 5),
    ("FRAC_PI_3", std::f64::consts::FRAC_PI_3, 5),
    ("FRAC_PI_4", std::f64::consts::FRAC_PI_4, 5),
    ("FRAC_PI_6", std::f64::consts::FRAC_PI_6, 5),
    ("FRAC_PI_8", std::f64::consts::FRAC_PI_8, 5),
    ("LN_10", std::f64::consts::LN_10, 5),
    ("LN_2", std::f64::consts::LN_2, 5),
    ("LOG10_2", std::f64::consts::LOG10_2, 5),
    ("LOG10_E", std::f64::consts::LOG10_E, 5),
    ("LOG2_10", std::f64::consts::LOG2_10, 5),
    ("LOG2_E", std::f64::consts::LOG2_E, 5),
    ("PI", std::f64::consts::PI, 3),
    ("SQRT_2", std::f64::consts::SQRT_2, 5),
    ("TAU", std::f64::consts::TAU, 3),
];

/// Whether clippy's `approx_constant` takes the literal `text` for one of the constants: longer
/// than the constant's fewest digits, and a prefix of its decimal or that decimal rounded to as
/// many places (`0.785398` for π/4: the shortest f32 decimal of 1647099/2^21, π/4 to 21 bits).
fn spells_a_constant(text: &str) -> bool {
    STD_CONSTANTS.iter().any(|&(_, c, digits)| {
        text.len() > digits
            && (c.to_string().starts_with(text)
                || text.len() >= 2 && format!("{c:.*}", text.len() - 2) == text)
    })
}

pub fn written(r: Rational, scalar: Scalar) -> (bool, Written) {
    let a = Rational::new(r.num().abs(), r.den()).unwrap_or(r);
    let magnitude = match a.exact_decimal() {
        Some(d) => {
            // The type's value (correctly rounded by the parser, as the compiler rounds the
            // literal), its shortest decimal, and the constant it is, if it is one.
            let (value, shortest, is) = match scalar {
                Scalar::F64 => {
                    let v = d.parse::<f64>().unwrap_or(f64::NAN);
                    (v, format!("{v:?}"), STD_CONSTANTS.iter().find(|c| c.1 == v))
                }
                Scalar::F32 => {
                    let v = d.parse::<f32>().unwrap_or(f32::NAN);
                    let is = STD_CONSTANTS.iter().find(|c| c.1 as f32 == v);
                    (f64::from(v), format!("{v:?}"), is)
                }
            };
            match is {
                _ if !value.is_finite() => Written::Decimal(d),
                Some((name, _, _)) => Written::Std(name, value),
                // Close to a constant but not it: the exact quotient, which the lint does not
                // read (its integers are exact in either type, but for a numerator beyond the
                // type's digits, which rounds once before the division by a power of two).
                None if spells_a_constant(&shortest) => quotient(a),
                None => Written::Decimal(shortest),
            }
        }
        None => quotient(a),
    };
    (r.num() < 0, magnitude)
}

fn quotient(a: Rational) -> Written {
    Written::Quotient(format!("{}.0", a.num()), format!("{}.0", a.den()))
}

/// Which nodes depend on no input, and the values of those the generator can evaluate, for
/// every node of a graph: one pass in the order of the nodes, whose operands come before them,
/// where a recursion through shared operands would take exponential time (a chain of
/// `let k1 = k0 * k0 + k0;` forty deep).
pub(super) struct Constants {
    /// The node depends on no input: the compiler folds it, so it costs no operation.
    constant: Vec<bool>,
    /// Its value in the scalar type, where it is formed only of rationals, the type's
    /// constants, the four operations and square roots: the value the generated code computes.
    /// A rational is parsed from the literal the code writes (`Written`), as the compiler
    /// parses it (correctly rounded to the type, not through `f64`, which can round twice:
    /// 1 + 2^-24 + 2^-60 is 1 + 2^-23 in f32 and 1 through f64); the operations are correctly
    /// rounded, so that rounding the `f64` result of each step on `f32` values to `f32` gives
    /// the `f32` result (an `f64` carries more than 2·24 + 2 bits).
    value: Vec<Option<f64>>,
}

impl Constants {
    pub(super) fn of(g: &Graph, scalar: Scalar) -> Constants {
        let round = |v: f64| match scalar {
            Scalar::F32 => v as f32 as f64,
            Scalar::F64 => v,
        };
        let n = g.nodes().len();
        let mut c = Constants {
            constant: Vec::with_capacity(n),
            value: Vec::with_capacity(n),
        };
        for node in g.nodes() {
            let constant = match node {
                Node::Const(_) | Node::TypeConst(_) | Node::BoolConst(_) => true,
                Node::Input { .. } | Node::Branch { .. } | Node::Proj(..) => false,
                n => n
                    .eager_operands()
                    .iter()
                    .all(|o| c.constant.get(o.0 as usize).copied().unwrap_or(false)),
            };
            let v = |i: &Id| c.value.get(i.0 as usize).copied().flatten();
            let value = match node {
                Node::Const(r) => {
                    let parse = |t: &str| match scalar {
                        Scalar::F32 => t.parse::<f32>().ok().map(f64::from),
                        Scalar::F64 => t.parse::<f64>().ok(),
                    };
                    let (negative, written) = written(*r, scalar);
                    let magnitude = match written {
                        Written::Decimal(d) => parse(&d),
                        Written::Std(_, v) => Some(v),
                        Written::Quotient(n, d) => parse(&n).zip(parse(&d)).map(|(n, d)| n / d),
                    };
                    magnitude.map(|m| if negative { -m } else { m })
                }
                Node::TypeConst(t) => Some(match (scalar, t) {
                    (Scalar::F32, TypeConst::Eps) => f32::EPSILON as f64,
                    (Scalar::F32, TypeConst::MinPositive) => f32::MIN_POSITIVE as f64,
                    (Scalar::F64, t) => t.f64_value(),
                }),
                Node::Neg(a) => v(a).map(|a| -a),
                Node::Add(a, b) => v(a).zip(v(b)).map(|(a, b)| a + b),
                Node::Sub(a, b) => v(a).zip(v(b)).map(|(a, b)| a - b),
                Node::Mul(a, b) => v(a).zip(v(b)).map(|(a, b)| a * b),
                Node::Div(a, b) => v(a).zip(v(b)).map(|(a, b)| a / b),
                Node::Call(Func::Sqrt, args) => args.first().and_then(v).map(f64::sqrt),
                _ => None,
            };
            c.constant.push(constant);
            c.value.push(value.map(round));
        }
        c
    }
}

impl Planner<'_> {
    /// Whether a node depends on no input: the compiler folds it, so it costs no operation.
    pub(super) fn is_constant(&self, id: Id) -> bool {
        self.constants.constant[id.0 as usize]
    }

    /// The value of a constant node in the scalar type (`Constants`), if it has one here.
    pub(super) fn constant_value(&self, id: Id) -> Option<f64> {
        self.constants.value[id.0 as usize]
    }
}
