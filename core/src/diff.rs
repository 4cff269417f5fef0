//! Forward differentiation of the expression graph: the value and the derivatives of nodes at
//! the origin of a few variables, built as nodes of the same graph.
//!
//! The variables are inputs of a parameter of their own ([`VARIABLES`] and below), which
//! expansion adds where it differentiates (`jacobian(e, p)`): `p` is perturbed by them, `e` is
//! expanded over the perturbed `p`, and [`at_origin`] gives `e` and its derivatives with every
//! variable 0. Seeding leaves of their own, rather than the nodes of `p`, keeps the rule of each
//! node apart from hash-consing: a node of `e` that happens to equal a node inside `p` is still
//! differentiated by its own operands.
//!
//! Each rule is the derivative of the operation on the values it was built from, at the same
//! rounding as any other node. Branches are differentiated arm by arm under the same condition
//! (and mark), so a derivative is that of the arm the value takes: a series arm gives the
//! series' derivative. `abs`, `min` and `max` take the derivative of the operand they return.

use crate::graph::{Graph, Id, Node};
use crate::model::{CmpOp, Func};
use crate::rational::Rational;

/// The parameter index of the first variable set: nested differentiation takes the ones below.
pub const VARIABLES: u16 = u16::MAX;

/// `roots` with variables `Input { param: vars, index: 0..n }` set to 0: their values, and for
/// each variable k the derivatives of the roots with respect to it.
pub fn at_origin(g: &mut Graph, roots: &[Id], vars: u16, n: usize) -> Outputs {
    let reach = g.reachable(roots);
    let zero = g.int(0);
    let one = g.int(1);
    let mut d = Diff {
        value: vec![None; reach.len()],
        tangent: vec![Vec::new(); reach.len()],
        branch: vec![None; reach.len()],
        zero,
        n,
    };
    // Operands are built before the nodes that read them, so ascending ids visit them first.
    for (i, _) in reach.iter().enumerate().filter(|(_, r)| **r) {
        let id = Id(i as u32);
        match g.node(id).clone() {
            Node::Input { param, index } if param == vars => {
                d.value[i] = Some(zero);
                d.tangent[i] = (0..n)
                    .map(|k| if k == index as usize { one } else { zero })
                    .collect();
            }
            node => d.visit(g, id, &node),
        }
    }
    let values = roots.iter().map(|r| d.val(*r)).collect();
    let tangents = (0..n)
        .map(|k| roots.iter().map(|r| d.tan(*r, k)).collect())
        .collect();
    (values, tangents)
}

/// Values at the origin and, for each variable, derivatives: of a branch's outputs.
pub type Outputs = (Vec<Id>, Vec<Vec<Id>>);

struct Diff {
    /// The node at the origin, for the nodes that read a variable (`None`: the node itself).
    value: Vec<Option<Id>>,
    /// The derivatives, for the nodes that read a variable (empty: all zero).
    tangent: Vec<Vec<Id>>,
    /// Of a branch that reads a variable: its outputs at the origin and their derivatives.
    branch: Vec<Option<Outputs>>,
    zero: Id,
    n: usize,
}

impl Diff {
    fn val(&self, id: Id) -> Id {
        self.value[id.0 as usize].unwrap_or(id)
    }

    fn tan(&self, id: Id, k: usize) -> Id {
        self.tangent[id.0 as usize]
            .get(k)
            .copied()
            .unwrap_or(self.zero)
    }

    fn moves(&self, id: Id) -> bool {
        self.value[id.0 as usize].is_some()
    }

    fn visit(&mut self, g: &mut Graph, id: Id, node: &Node) {
        if !node.all_operands().iter().any(|o| self.moves(*o)) {
            return;
        }
        let i = id.0 as usize;
        if let Node::Branch {
            cond,
            then,
            els,
            cold,
        } = node
        {
            let arm = |d: &Diff, ids: &[Id]| {
                let mut all: Vec<Id> = ids.iter().map(|x| d.val(*x)).collect();
                for k in 0..d.n {
                    all.extend(ids.iter().map(|x| d.tan(*x, k)));
                }
                all
            };
            let (t, e) = (arm(self, then), arm(self, els));
            let outs = g.branch_marked(self.val(*cond), t, e, *cold);
            let m = then.len();
            let tangents = (0..self.n)
                .map(|k| outs[m * (k + 1)..m * (k + 2)].to_vec())
                .collect();
            self.branch[i] = Some((outs[..m].to_vec(), tangents));
            // The branch node itself has no value; its projections read this.
            self.value[i] = Some(id);
            return;
        }
        if let Node::Proj(b, j) = node {
            let (vals, tans) = self.branch[b.0 as usize]
                .as_ref()
                .expect("a projection of a branch visited before it");
            let j = *j as usize;
            self.value[i] = Some(vals[j]);
            self.tangent[i] = tans.iter().map(|t| t[j]).collect();
            return;
        }
        let v = self.rebuild(g, node);
        self.value[i] = Some(v);
        self.tangent[i] = (0..self.n).map(|k| self.rule(g, node, v, k)).collect();
    }

    /// The node with its operands at the origin.
    fn rebuild(&self, g: &mut Graph, node: &Node) -> Id {
        let v = |x: &Id| self.val(*x);
        match node {
            Node::Neg(a) => g.neg(v(a)),
            Node::Add(a, b) => g.add(v(a), v(b)),
            Node::Sub(a, b) => g.sub(v(a), v(b)),
            Node::Mul(a, b) => g.mul(v(a), v(b)),
            Node::Div(a, b) => g.div(v(a), v(b)),
            Node::Call(f, args) => g.call(*f, args.iter().map(v).collect()),
            Node::Cmp(op, a, b) => g.cmp(*op, v(a), v(b)),
            Node::And(a, b) => g.and(v(a), v(b)),
            Node::Or(a, b) => g.or(v(a), v(b)),
            Node::Not(a) => g.not(v(a)),
            Node::IsFinite(a) => g.is_finite(v(a)),
            Node::Const(_)
            | Node::TypeConst(_)
            | Node::BoolConst(_)
            | Node::Input { .. }
            | Node::Branch { .. }
            | Node::Proj(..) => unreachable!("a leaf reads no variable; branches are apart"),
        }
    }

    /// The derivative along variable `k` of `node`, whose value at the origin is `v`.
    fn rule(&self, g: &mut Graph, node: &Node, v: Id, k: usize) -> Id {
        let x = |a: &Id| self.val(*a);
        let t = |a: &Id| self.tan(*a, k);
        match node {
            Node::Neg(a) => g.neg(t(a)),
            Node::Add(a, b) => g.add(t(a), t(b)),
            Node::Sub(a, b) => g.sub(t(a), t(b)),
            Node::Mul(a, b) => {
                let l = g.mul(t(a), x(b));
                let r = g.mul(x(a), t(b));
                g.add(l, r)
            }
            // (a/b)' = (a' - (a/b) b')/b
            Node::Div(a, b) => {
                let vb = g.mul(v, t(b));
                let num = g.sub(t(a), vb);
                g.div(num, x(b))
            }
            Node::Call(f, args) => self.call_rule(g, *f, args, v, k),
            // Booleans have no derivative; a condition is read at the origin.
            _ => self.zero,
        }
    }

    fn call_rule(&self, g: &mut Graph, f: Func, args: &[Id], v: Id, k: usize) -> Id {
        let x = self.val(args[0]);
        let t = self.tan(args[0], k);
        let half = g.constant(Rational::new(1, 2).expect("1/2"));
        let one = g.int(1);
        match f {
            // (√x)' = x' / (2√x)
            Func::Sqrt => {
                let th = g.mul(half, t);
                g.div(th, v)
            }
            Func::Sin => {
                let c = g.call(Func::Cos, vec![x]);
                g.mul(c, t)
            }
            Func::Cos => {
                let s = g.call(Func::Sin, vec![x]);
                let st = g.mul(s, t);
                g.neg(st)
            }
            Func::Exp => g.mul(v, t),
            Func::Ln => g.div(t, x),
            Func::Abs => {
                let neg = g.cmp(CmpOp::Lt, x, self.zero);
                let nt = g.neg(t);
                g.branch(neg, vec![nt], vec![t])[0]
            }
            // acos' = -1/√(1 - x²)
            Func::Acos => {
                let xx = g.mul(x, x);
                let r = g.sub(one, xx);
                let s = g.call(Func::Sqrt, vec![r]);
                let q = g.div(t, s);
                g.neg(q)
            }
            Func::Atan => {
                let xx = g.mul(x, x);
                let r = g.add(one, xx);
                g.div(t, r)
            }
            // atan2(y, x)' = (x y' - y x') / (x² + y²)
            Func::Atan2 => {
                let (y, ty) = (x, t);
                let (xx, tx) = (self.val(args[1]), self.tan(args[1], k));
                let a = g.mul(xx, ty);
                let b = g.mul(y, tx);
                let num = g.sub(a, b);
                let x2 = g.mul(xx, xx);
                let y2 = g.mul(y, y);
                let den = g.add(x2, y2);
                g.div(num, den)
            }
            // (x^y)' = y x^(y-1) x' + ln(x) x^y y'
            Func::Powf => {
                let (e, te) = (self.val(args[1]), self.tan(args[1], k));
                let e1 = g.sub(e, one);
                let p = g.call(Func::Powf, vec![x, e1]);
                let ep = g.mul(e, p);
                let base = g.mul(ep, t);
                if g.as_const(te).is_some_and(|r| r.is_zero()) {
                    return base;
                }
                let ln = g.call(Func::Ln, vec![x]);
                let lv = g.mul(ln, v);
                let ex = g.mul(lv, te);
                g.add(base, ex)
            }
            Func::Min | Func::Max => {
                let other = self.val(args[1]);
                let op = if f == Func::Min { CmpOp::Le } else { CmpOp::Ge };
                let first = g.cmp(op, x, other);
                g.branch(first, vec![t], vec![self.tan(args[1], k)])[0]
            }
        }
    }
}
