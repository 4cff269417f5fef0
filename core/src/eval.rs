//! A reference interpreter of the expression graph in `f64`, evaluating branches lazily as the
//! generated code does. The audit uses it on entries that are not emitted (claims, helpers).

use crate::graph::{Graph, Id, Node};
use crate::model::Func;

/// Evaluates `outputs` of `g` with parameter storage `inputs[param][index]` in f64
/// (booleans come out as 1.0 and 0.0).
pub fn eval(g: &Graph, outputs: &[Id], inputs: &[Vec<f64>]) -> Vec<f64> {
    let mut cache: Vec<Option<f64>> = vec![None; g.len()];
    outputs
        .iter()
        .map(|&o| value(g, o, inputs, &mut cache))
        .collect()
}

fn value(g: &Graph, id: Id, inputs: &[Vec<f64>], cache: &mut Vec<Option<f64>>) -> f64 {
    if let Some(v) = cache[id.0 as usize] {
        return v;
    }
    let v = |i: Id, c: &mut Vec<Option<f64>>| value(g, i, inputs, c);
    let b = |x: bool| if x { 1.0 } else { 0.0 };
    let out = match g.node(id) {
        Node::Const(r) => r.to_f64(),
        Node::TypeConst(c) => c.f64_value(),
        Node::BoolConst(x) => b(*x),
        Node::Input { param, index } => inputs
            .get(*param as usize)
            .and_then(|p| p.get(*index as usize))
            .copied()
            .unwrap_or(f64::NAN),
        Node::Neg(a) => -v(*a, cache),
        Node::Add(a, c) => v(*a, cache) + v(*c, cache),
        Node::Sub(a, c) => v(*a, cache) - v(*c, cache),
        Node::Mul(a, c) => v(*a, cache) * v(*c, cache),
        Node::Div(a, c) => v(*a, cache) / v(*c, cache),
        Node::Call(f, args) => {
            let xs: Vec<f64> = args.iter().map(|a| v(*a, cache)).collect();
            match f {
                Func::Sqrt => xs[0].sqrt(),
                Func::Sin => xs[0].sin(),
                Func::Cos => xs[0].cos(),
                Func::Exp => xs[0].exp(),
                Func::Ln => xs[0].ln(),
                Func::Abs => xs[0].abs(),
                Func::Acos => xs[0].acos(),
                Func::Atan => xs[0].atan(),
                Func::Atan2 => xs[0].atan2(xs[1]),
                Func::Powf => xs[0].powf(xs[1]),
                Func::Min => xs[0].min(xs[1]),
                Func::Max => xs[0].max(xs[1]),
            }
        }
        Node::Cmp(op, a, c) => {
            let (x, y) = (v(*a, cache), v(*c, cache));
            b(op.apply(x, y))
        }
        Node::And(a, c) => b(v(*a, cache) != 0.0 && v(*c, cache) != 0.0),
        Node::Or(a, c) => b(v(*a, cache) != 0.0 || v(*c, cache) != 0.0),
        Node::Not(a) => b(v(*a, cache) == 0.0),
        Node::IsFinite(a) => b(v(*a, cache).is_finite()),
        Node::Branch { .. } => f64::NAN,
        Node::Proj(br, i) => {
            let Node::Branch {
                cond, then, els, ..
            } = g.node(*br)
            else {
                return f64::NAN;
            };
            let pick = if v(*cond, cache) != 0.0 { then } else { els };
            v(pick[*i as usize], cache)
        }
    };
    cache[id.0 as usize] = Some(out);
    out
}
