//! The plan's expressions ([`PExpr`]): a small language-neutral tree, and how a node of the
//! graph becomes one where the code being planned runs.

use quatspec_core::graph::{Id, Node};
use quatspec_core::model::{CmpOp, Func, TypeConst};
use quatspec_core::rational::Rational;

use super::constants::{written, Written};
use super::{Name, Planner};

/// An expression of the plan.
#[derive(Clone, Debug, PartialEq)]
pub enum PExpr {
    /// A value bound by name.
    Var(Name),
    /// Storage index `index` of parameter `param`, under the name it is unpacked to.
    Input {
        param: u16,
        index: u16,
        name: Name,
    },
    /// A rational constant: negated (`neg`), and its magnitude as written.
    Lit {
        neg: bool,
        written: Written,
    },
    /// A constant of the scalar type.
    TypeConst(TypeConst),
    Bool(bool),
    Neg(Box<PExpr>),
    /// `!x`; `comparison`: x is a comparison (perhaps bound by name), so that the code negates
    /// one.
    Not {
        x: Box<PExpr>,
        comparison: bool,
    },
    Arith(Arith, Box<PExpr>, Box<PExpr>),
    Cmp(CmpOp, Box<PExpr>, Box<PExpr>),
    /// `&` or `|` of two conditions, both evaluated (no short-circuit: see [`Logic`]).
    Logic(Logic, Box<PExpr>, Box<PExpr>),
    /// A float function (the `math` module's).
    Call(Func, Vec<PExpr>),
    /// Whether x is finite; `untyped`: x is formed of literals only, so that its float type is
    /// not written.
    IsFinite {
        x: Box<PExpr>,
        untyped: bool,
    },
    /// Whether x is NaN (negated: whether it is a number, x == x), `untyped` as for
    /// [`PExpr::IsFinite`].
    IsNan {
        x: Box<PExpr>,
        untyped: bool,
        negated: bool,
    },
    /// The open range `lo < x < hi` tested on the bits (negated where `inside` is false), in
    /// place of `comparisons` comparisons and logical operations.
    InRange {
        x: Box<PExpr>,
        lo: Box<PExpr>,
        hi: Box<PExpr>,
        inside: bool,
        comparisons: usize,
    },
    /// An expression that depends on no input: the compiler folds it, so it costs no
    /// operation.
    Folded(Box<PExpr>),
}

/// An arithmetic operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arith {
    Add,
    Sub,
    Mul,
    Div,
}

/// `&` and `|` of conditions, not `&&` and `||`: both sides are comparisons without side
/// effects, and a short-circuit is a branch, which splits the code into blocks: the compiler
/// then fuses sin(x) and cos(x) into `sincos` only where both fall in one block, and it cannot
/// turn the branch into a selection of values (measured in slerp). (An operand an enclosing arm
/// decides to be true in `&`, false in `|`, leaves the other one: `resolve`.)
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Logic {
    And,
    Or,
}

impl PExpr {
    /// Calls `f` on the expression and on each of its subexpressions.
    pub fn walk(&self, f: &mut impl FnMut(&PExpr)) {
        f(self);
        match self {
            PExpr::Var(_)
            | PExpr::Input { .. }
            | PExpr::Lit { .. }
            | PExpr::TypeConst(_)
            | PExpr::Bool(_) => {}
            PExpr::Neg(x)
            | PExpr::Not { x, .. }
            | PExpr::IsFinite { x, .. }
            | PExpr::IsNan { x, .. }
            | PExpr::Folded(x) => x.walk(f),
            PExpr::Arith(_, a, b) | PExpr::Cmp(_, a, b) | PExpr::Logic(_, a, b) => {
                a.walk(f);
                b.walk(f);
            }
            PExpr::Call(_, args) => args.iter().for_each(|a| a.walk(f)),
            PExpr::InRange { x, lo, hi, .. } => {
                x.walk(f);
                lo.walk(f);
                hi.walk(f);
            }
        }
    }

    /// The name the expression reads, if it is one.
    pub fn as_name(&self) -> Option<&Name> {
        match self {
            PExpr::Var(n) | PExpr::Input { name: n, .. } => Some(n),
            _ => None,
        }
    }
}

impl Planner<'_> {
    /// The expression of `id` where the code being planned runs: its name if bound, `true` or
    /// `false` if an enclosing arm decides it, else its node's expression.
    pub(super) fn expr(&self, id: Id) -> PExpr {
        let id = self.resolve(id);
        if let Some(name) = self.names.get(&id) {
            return PExpr::Var(name.clone());
        }
        let leaf = self.g.node(id).is_leaf();
        if let Some(v) = self.known(id).filter(|_| !leaf) {
            return PExpr::Bool(v);
        }
        if self.is_constant(id) && !leaf {
            return PExpr::Folded(Box::new(self.node_expr(id)));
        }
        self.node_expr(id)
    }

    fn sub(&self, id: Id) -> Box<PExpr> {
        Box::new(self.expr(id))
    }

    fn node_expr(&self, id: Id) -> PExpr {
        if let Some(range) = self.open_range(id) {
            return self.in_range(range, true, self.comparisons_of_range(id));
        }
        match self.g.node(id) {
            Node::Const(r) => {
                let (neg, written) = written(*r, self.scalar);
                PExpr::Lit { neg, written }
            }
            Node::TypeConst(c) => PExpr::TypeConst(*c),
            Node::BoolConst(b) => PExpr::Bool(*b),
            Node::Input { param, index } => match self.inputs.get(&(*param, *index)) {
                Some(n) => PExpr::Input {
                    param: *param,
                    index: *index,
                    name: n.clone(),
                },
                None => panic!(
                    "quatspec-codegen: node {} reads component {index} of parameter {param}, \
                     which the function has not unpacked",
                    id.0
                ),
            },
            Node::Neg(a) => PExpr::Neg(self.sub(*a)),
            Node::Not(a) => {
                let a = self.resolve(*a);
                if !self.bound(a) {
                    if let Some(range) = self.open_range(a) {
                        return self.in_range(range, false, 1 + self.comparisons_of_range(a));
                    }
                }
                PExpr::Not {
                    x: self.sub(a),
                    comparison: matches!(self.g.node(a), Node::Cmp(..)),
                }
            }
            Node::IsFinite(a) => PExpr::IsFinite {
                x: self.sub(*a),
                untyped: self.untyped(self.resolve(*a), 16),
            },
            Node::Add(a, b) => PExpr::Arith(Arith::Add, self.sub(*a), self.sub(*b)),
            Node::Sub(a, b) => PExpr::Arith(Arith::Sub, self.sub(*a), self.sub(*b)),
            Node::Mul(a, b) => match self.doubled(*a, *b) {
                Some(x) => PExpr::Arith(Arith::Add, Box::new(x.clone()), Box::new(x)),
                None => PExpr::Arith(Arith::Mul, self.sub(*a), self.sub(*b)),
            },
            Node::Div(a, b) => PExpr::Arith(Arith::Div, self.sub(*a), self.sub(*b)),
            // x == x and x != x, the tests for a number and for NaN.
            Node::Cmp(op @ (CmpOp::Eq | CmpOp::Ne), a, b) if a == b => PExpr::IsNan {
                x: self.sub(*a),
                untyped: self.untyped(self.resolve(*a), 16),
                negated: *op == CmpOp::Eq,
            },
            Node::Cmp(op, a, b) => PExpr::Cmp(*op, self.sub(*a), self.sub(*b)),
            Node::And(a, b) => PExpr::Logic(Logic::And, self.sub(*a), self.sub(*b)),
            Node::Or(a, b) => PExpr::Logic(Logic::Or, self.sub(*a), self.sub(*b)),
            Node::Call(f, args) => PExpr::Call(*f, args.iter().map(|a| self.expr(*a)).collect()),
            Node::Branch { .. } | Node::Proj(..) => panic!(
                "quatspec-codegen: node {} ({:?}) is read before the branch it belongs to is \
                 bound",
                id.0,
                self.g.node(id)
            ),
        }
    }

    /// For a product 2·x (either order) whose x is a name, x: the product is written x + x,
    /// which is exact as the product is (the same bits for every x, infinities and NaN
    /// included), needs no constant in a register, and lets the compiler pair the doublings
    /// with the sums around them in one vector operation.
    fn doubled(&self, a: Id, b: Id) -> Option<PExpr> {
        let two = |id: Id| matches!(self.g.node(self.resolve(id)), Node::Const(r) if *r == Rational::int(2));
        let x = match (two(a), two(b)) {
            (true, false) => b,
            (false, true) => a,
            _ => return None,
        };
        let x = self.expr(x);
        x.as_name().is_some().then_some(x)
    }

    /// The open-range test `(x, lo, hi)` (`open_range`), counted as `comparisons`.
    fn in_range(&self, (x, lo, hi): (Id, Id, Id), inside: bool, comparisons: usize) -> PExpr {
        PExpr::InRange {
            x: self.sub(x),
            lo: self.sub(lo),
            hi: self.sub(hi),
            inside,
            comparisons,
        }
    }

    /// Whether the code for `id` is formed of literals only, so that Rust does not know its
    /// float type: a constant (`1.0 / 0.0`), or a branch's value that is such in both arms (a
    /// `let t0 = if c { -0.5 } else { -2.0 };`), looked through `depth` branches at most.
    fn untyped(&self, id: Id, depth: u32) -> bool {
        if self.is_constant(id) {
            return true;
        }
        match self.g.node(id) {
            Node::Proj(b, i) if depth > 0 => match self.g.node(*b) {
                Node::Branch { then, els, .. } => {
                    let i = *i as usize;
                    self.untyped(then[i], depth - 1) && self.untyped(els[i], depth - 1)
                }
                _ => false,
            },
            _ => false,
        }
    }
}
