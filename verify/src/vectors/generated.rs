//! The generated modules `quatspec::{sv,vs}::{f32,f64}` as an [`Implementation`] of the
//! vectors: a case's inputs converted to the module's types (exact: the file's numbers are
//! floats of its scalar type), the function called, its result written as the file writes it.

use std::collections::BTreeMap;

use quatspec_core::Layout;

use super::exact::Precision;
use super::format::{Num, Value};
use super::Implementation;

/// The generated module of a layout and scalar type.
#[derive(Clone, Copy, Debug)]
pub struct Generated {
    pub layout: Layout,
    pub p: Precision,
}

/// Converts values of the file to and from one scalar type.
trait Scalar: Copy {
    fn of(x: f64) -> Self;
    fn up(self) -> f64;
}

impl Scalar for f32 {
    fn of(x: f64) -> f32 {
        x as f32
    }
    fn up(self) -> f64 {
        self as f64
    }
}

impl Scalar for f64 {
    fn of(x: f64) -> f64 {
        x
    }
    fn up(self) -> f64 {
        self
    }
}

/// A case's inputs by name, converted to T; `None` where one is missing or of the wrong shape.
struct In<'a>(&'a BTreeMap<String, Value>);

impl In<'_> {
    fn s<T: Scalar>(&self, k: &str) -> Option<T> {
        self.0.get(k)?.number().map(T::of)
    }
    fn a<T: Scalar, const N: usize>(&self, k: &str) -> Option<[T; N]> {
        self.0.get(k)?.array::<N>().map(|a| a.map(T::of))
    }
    fn m<T: Scalar>(&self, k: &str) -> Option<[[T; 3]; 3]> {
        self.0
            .get(k)?
            .matrix::<3>()
            .map(|m| m.map(|r| r.map(T::of)))
    }
}

fn s<T: Scalar>(x: T) -> Value {
    Value::Number(Num(x.up()))
}

fn a<T: Scalar, const N: usize>(v: [T; N]) -> Value {
    Value::of_slice(&v.map(T::up))
}

fn m<T: Scalar, const N: usize>(m: [[T; N]; N]) -> Value {
    let rows: Vec<[f64; N]> = m.iter().map(|r| r.map(T::up)).collect();
    Value::of_rows(&rows)
}

fn opt<T: Scalar>(q: Option<[T; 4]>) -> Value {
    q.map(a).unwrap_or(Value::Null)
}

macro_rules! module {
    ($fname:ident, $l:ident, $t:ident) => {
        fn $fname(f: &str, i: &In) -> Option<Value> {
            use quatspec::$l::$t as g;
            Some(match f {
                "identity" => a(g::identity()),
                "from_axis_angle" => a(g::from_axis_angle(i.a("axis")?, i.s("angle")?)),
                "from_rotation_vector" => a(g::from_rotation_vector(i.a("phi")?)),
                "norm" => s(g::norm(i.a("q")?)),
                "norm_squared" => s(g::norm_squared(i.a("q")?)),
                "normalize" => a(g::normalize(i.a("q")?)),
                "try_normalize" => opt(g::try_normalize(i.a("q")?)),
                "conjugate" => a(g::conjugate(i.a("q")?)),
                "inverse" => a(g::inverse(i.a("q")?)),
                "unit_inverse" => a(g::unit_inverse(i.a("q")?)),
                "try_inverse" => opt(g::try_inverse(i.a("q")?)),
                "dot" => s(g::dot(i.a("a")?, i.a("b")?)),
                "cross" => a(g::cross(i.a("a")?, i.a("b")?)),
                "mul" => a(g::mul(i.a("a")?, i.a("b")?)),
                "left_matrix" => m(g::left_matrix(i.a("a")?)),
                "right_matrix" => m(g::right_matrix(i.a("b")?)),
                "rotate" => a(g::rotate(i.a("q")?, i.a("p")?)),
                "rotate_inverse" => a(g::rotate_inverse(i.a("q")?, i.a("p")?)),
                "to_rotation_matrix" => m(g::to_rotation_matrix(i.a("q")?)),
                "from_rotation_matrix" => a(g::from_rotation_matrix(i.m("m")?)),
                "try_from_rotation_matrix" => opt(g::try_from_rotation_matrix(i.m("m")?)),
                "derivative" => a(g::derivative(i.a("q")?, i.a("omega")?)),
                "omega_matrix" => m(g::omega_matrix(i.a("omega")?)),
                "angular_velocity" => a(g::angular_velocity(i.a("q")?, i.a("q_dot")?)),
                "step" => a(g::step(i.a("q")?, i.a("omega")?, i.s("h")?)),
                "pow" => a(g::pow(i.a("q")?, i.s("t")?)),
                "exp" => a(g::exp(i.a("q")?)),
                "log" => a(g::log(i.a("q")?)),
                "to_rotation_vector" => a(g::to_rotation_vector(i.a("q")?)),
                "slerp" => a(g::slerp(i.a("q1")?, i.a("q2")?, i.s("lambda")?)),
                "slerp_shortest" => a(g::slerp_shortest(i.a("q1")?, i.a("q2")?, i.s("lambda")?)),
                "integrate" => a(g::integrate(i.a("q0")?, i.a("omega")?, i.s("t")?)),
                _ => return None,
            })
        }
    };
}

module!(sv_f64, sv, f64);
module!(sv_f32, sv, f32);
module!(vs_f64, vs, f64);
module!(vs_f32, vs, f32);

impl Implementation for Generated {
    fn call(&self, function: &str, inputs: &BTreeMap<String, Value>) -> Option<Value> {
        let i = In(inputs);
        match (self.layout, self.p) {
            (Layout::Sv, Precision::F64) => sv_f64(function, &i),
            (Layout::Sv, Precision::F32) => sv_f32(function, &i),
            (Layout::Vs, Precision::F64) => vs_f64(function, &i),
            (Layout::Vs, Precision::F32) => vs_f32(function, &i),
        }
    }
}
