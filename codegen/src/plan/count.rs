//! Operation counts of a plan ([`OpCount`]): a pass over its expressions and branches.

use std::fmt;

use super::{Arith, PExpr, PStmt, Region};

/// Operation counts of generated code (for a branch, its costlier arm).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    pub mul: usize,
    pub div: usize,
    pub neg: usize,
    /// Calls of scalar functions (sqrt, sin, ...).
    pub call: usize,
    /// Comparisons, boolean operations and finiteness tests.
    pub cmp: usize,
}

impl OpCount {
    /// Arithmetic operations and calls (the figure quoted in docs).
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.neg + self.call + self.cmp
    }

    fn plus(self, o: OpCount) -> OpCount {
        OpCount {
            add: self.add + o.add,
            mul: self.mul + o.mul,
            div: self.div + o.div,
            neg: self.neg + o.neg,
            call: self.call + o.call,
            cmp: self.cmp + o.cmp,
        }
    }

    fn costlier(self, o: OpCount) -> OpCount {
        if o.total() > self.total() {
            o
        } else {
            self
        }
    }
}

impl fmt::Display for OpCount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = [
            (self.mul, "mul", "mul"),
            (self.add, "add/sub", "add/sub"),
            (self.div, "div", "div"),
            (self.neg, "neg", "neg"),
            (self.call, "function call", "function calls"),
            (self.cmp, "comparison", "comparisons"),
        ]
        .iter()
        .filter(|(n, _, _)| *n > 0)
        .map(|(n, one, many)| format!("{n} {}", if *n == 1 { one } else { many }))
        .collect();
        if parts.is_empty() {
            write!(f, "0")
        } else {
            write!(f, "{} ({})", self.total(), parts.join(", "))
        }
    }
}

impl Region {
    /// The operations of the region: at a branch, its costlier arm, except for an `unlikely`
    /// one, which runs out of line, rarely: the count is the other one's.
    pub fn ops(&self) -> OpCount {
        let mut ops = OpCount::default();
        for s in &self.stmts {
            match s {
                PStmt::Let { value, .. } => value.count(&mut ops),
                PStmt::Branch(b) => {
                    b.cond.count(&mut ops);
                    let (then, els) = (b.then.ops(), b.els.ops());
                    ops = ops.plus(if b.cold.is_some() {
                        els
                    } else {
                        then.costlier(els)
                    });
                }
            }
        }
        for v in &self.values {
            v.count(&mut ops);
        }
        ops
    }
}

impl PExpr {
    /// Adds the expression's operations to `ops` (none for a folded constant).
    fn count(&self, ops: &mut OpCount) {
        match self {
            PExpr::Var(_)
            | PExpr::Input { .. }
            | PExpr::Lit { .. }
            | PExpr::TypeConst(_)
            | PExpr::Bool(_)
            | PExpr::Folded(_) => {}
            PExpr::Neg(x) => {
                ops.neg += 1;
                x.count(ops);
            }
            PExpr::Not { x, .. } | PExpr::IsFinite { x, .. } | PExpr::IsNan { x, .. } => {
                ops.cmp += 1;
                x.count(ops);
            }
            PExpr::Arith(op, a, b) => {
                match op {
                    Arith::Add | Arith::Sub => ops.add += 1,
                    Arith::Mul => ops.mul += 1,
                    Arith::Div => ops.div += 1,
                }
                a.count(ops);
                b.count(ops);
            }
            PExpr::Cmp(_, a, b) | PExpr::Logic(_, a, b) => {
                ops.cmp += 1;
                a.count(ops);
                b.count(ops);
            }
            PExpr::Call(_, args) => {
                ops.call += 1;
                args.iter().for_each(|a| a.count(ops));
            }
            PExpr::InRange {
                x,
                lo,
                hi,
                comparisons,
                ..
            } => {
                ops.cmp += comparisons;
                x.count(ops);
                lo.count(ops);
                hi.count(ops);
            }
        }
    }
}
