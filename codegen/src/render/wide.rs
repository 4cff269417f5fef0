//! Rust code of a plan over lanes (the `W` of the generated modules `wide` and `wide_avx`,
//! `codegen/src/wide.rs`): the body of a batch kernel, which computes several elements at once
//! with the scalar code's operations in the scalar code's order, so that each lane's result is
//! the scalar function's bit for bit.
//!
//! Each value of the plan becomes a vector, each condition a lane mask. An `unlikely` branch
//! becomes its likely arm, computed in every lane, and the mask of the lanes that take the
//! other one: the caller computes those elements again with the scalar function. A plan that
//! has another branch, or calls a float function other than the square root and `abs`, has no
//! kernel: its lanes would take different paths, and no vector form of `sin` or `atan2` rounds
//! as the scalar one does.

use syn::{BinOp, Expr, UnOp};

use quatspec_core::model::{CmpOp, Func};

use crate::ast;
use std::collections::BTreeSet;

use crate::plan::{Logic, Name, PExpr, PStmt, Plan};
use crate::Scalar;

use super::prec::{AND, ATOM, OR, UNARY};

/// The vector code of a plan, after its parameters' components are bound, each as a vector
/// under the name the plan unpacks it to.
pub struct Kernel {
    /// The statements that read only parameters the same for every element (`once`), which the
    /// caller runs once, before its loop.
    pub pre: Vec<syn::Stmt>,
    pub stmts: Vec<syn::Stmt>,
    /// The values of the plan's outputs, in order.
    pub values: Vec<Expr>,
    /// The masks of the lanes that take an `unlikely` arm, whose values are not computed.
    pub cold: Vec<Name>,
}

/// The kernel of `plan`, if it has one (see the file's head), where the parameters of indices
/// `once` are the same for every element, over the vector type `W` of module `module`.
pub fn kernel(plan: &Plan, scalar: Scalar, once: &[u16], module: &'static str) -> Option<Kernel> {
    let mut r = Renderer {
        scalar,
        module,
        cold: Vec::new(),
    };
    // The top-level bindings that read only `once` parameters and such bindings.
    let mut invariant: BTreeSet<Name> = BTreeSet::new();
    let mut pre = Vec::new();
    let mut rest = Vec::new();
    for s in &plan.body.stmts {
        if let PStmt::Let { name, value } = s {
            let mut fixed = true;
            value.walk(&mut |e| match e {
                PExpr::Input { param, .. } => fixed &= once.contains(param),
                PExpr::Var(n) => fixed &= invariant.contains(n),
                _ => {}
            });
            if fixed {
                invariant.insert(name.clone());
                pre.push(ast::let_stmt(ast::pat_var(name), r.expr(value)?.0));
                continue;
            }
        }
        rest.push(s);
    }
    let mut stmts = Vec::new();
    for s in rest {
        r.stmt(s, &mut stmts)?;
    }
    let values = plan
        .body
        .values
        .iter()
        .map(|v| r.expr(v).map(|(e, _)| e))
        .collect::<Option<_>>()?;
    Some(Kernel {
        pre,
        stmts,
        values,
        cold: r.cold,
    })
}

struct Renderer {
    scalar: Scalar,
    module: &'static str,
    cold: Vec<Name>,
}

impl Renderer {
    /// The statements of `s`.
    fn stmt(&mut self, s: &PStmt, out: &mut Vec<syn::Stmt>) -> Option<()> {
        match s {
            PStmt::Let { name, value } => {
                out.push(ast::let_stmt(ast::pat_var(name), self.expr(value)?.0));
            }
            PStmt::Branch(b) => {
                b.cold.as_ref()?;
                let mask: Name = format!("cold{}", self.cold.len()).into();
                out.push(ast::let_stmt(ast::pat_var(&mask), self.expr(&b.cond)?.0));
                self.cold.push(mask);
                for s in &b.els.stmts {
                    self.stmt(s, out)?;
                }
                for (name, value) in b.names.iter().zip(&b.els.values) {
                    if let Some(name) = name {
                        out.push(ast::let_stmt(ast::pat_var(name), self.expr(value)?.0));
                    }
                }
            }
        }
        Some(())
    }

    fn wrap(&self, e: &PExpr, need: u8) -> Option<Expr> {
        let (t, p) = self.expr(e)?;
        Some(if p < need { ast::paren(t) } else { t })
    }

    /// `wide::name(args..)`.
    fn call(&self, name: &str, args: &[&PExpr]) -> Option<(Expr, u8)> {
        let xs = args
            .iter()
            .map(|a| self.expr(a).map(|(e, _)| e))
            .collect::<Option<_>>()?;
        Some((ast::call(ast::path(&[self.module, name]), xs), ATOM))
    }

    /// The vector (or, for a condition, the lane mask) of `e` and its precedence.
    fn expr(&self, e: &PExpr) -> Option<(Expr, u8)> {
        Some(match e {
            PExpr::Var(n) | PExpr::Input { name: n, .. } => (ast::var(n), ATOM),
            PExpr::Lit { .. } | PExpr::TypeConst(_) => {
                let x = super::scalar::constant(e, self.scalar);
                (
                    ast::call(ast::path(&[self.module, "W", "splat"]), vec![x]),
                    ATOM,
                )
            }
            PExpr::Bool(_) => return None,
            PExpr::Neg(x) => (
                ast::unary(UnOp::Neg(Default::default()), self.wrap(x, UNARY)?),
                UNARY,
            ),
            PExpr::Not { x, .. } => self.call("not", &[x])?,
            PExpr::Arith(op, a, b) => {
                let (prec, op) = super::arith(*op);
                (
                    ast::binary(self.wrap(a, prec)?, op, self.wrap(b, prec + 1)?),
                    prec,
                )
            }
            PExpr::Cmp(op, a, b) => {
                let name = match op {
                    CmpOp::Lt => "lt",
                    CmpOp::Le => "le",
                    CmpOp::Gt => "gt",
                    CmpOp::Ge => "ge",
                    CmpOp::Eq => "eq",
                    CmpOp::Ne => "ne",
                };
                self.call(name, &[a, b])?
            }
            PExpr::Logic(op, a, b) => {
                let (prec, op) = match op {
                    Logic::And => (AND, BinOp::BitAnd(Default::default())),
                    Logic::Or => (OR, BinOp::BitOr(Default::default())),
                };
                (
                    ast::binary(self.wrap(a, prec)?, op, self.wrap(b, prec + 1)?),
                    prec,
                )
            }
            PExpr::Call(f, args) => {
                let method = match f {
                    Func::Sqrt => "sqrt",
                    Func::Abs => "abs",
                    _ => return None,
                };
                let [x] = args.as_slice() else { return None };
                (ast::method(self.wrap(x, ATOM)?, method, Vec::new()), ATOM)
            }
            PExpr::IsFinite { x, .. } => self.call("is_finite", &[x])?,
            PExpr::IsNan { x, negated, .. } => {
                let (nan, p) = self.call("is_nan", &[x])?;
                if *negated {
                    (ast::call(ast::path(&[self.module, "not"]), vec![nan]), ATOM)
                } else {
                    (nan, p)
                }
            }
            PExpr::InRange {
                x, lo, hi, inside, ..
            } => self.call(if *inside { "inside" } else { "outside" }, &[x, lo, hi])?,
            PExpr::Folded(x) => self.expr(x)?,
        })
    }
}
