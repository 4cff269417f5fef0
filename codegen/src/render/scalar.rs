//! Rust code of a plan ([`crate::plan::Plan`]) as syn's syntax tree: the unpacking of
//! parameters, the statements, and the values in the shape the function returns them
//! (a trailing branch returns them from each arm).

use std::collections::BTreeSet;

use quote::quote;
use syn::{BinOp, Expr, Pat, UnOp};

use quatspec_core::model::{CmpOp, Type};

use crate::ast;
use crate::plan::{Branch, Logic, Name, PExpr, PStmt, Plan, Region, Unpack, ValType, Written};
use crate::Scalar;

use super::prec::{ADD, AND, ATOM, CMP, MUL, OR, UNARY};

/// The statements and the value of a function's result of type `ty`, with a trailing binding
/// folded (a trailing branch returns the result from each arm).
pub fn result(plan: &Plan, ty: Type, scalar: Scalar) -> (Vec<syn::Stmt>, Expr) {
    let r = Renderer { scalar };
    let (s, v) = r.tail(&plan.body, Shape::Result(ty));
    (r.unpack(plan, true).into_iter().chain(s).collect(), v)
}

/// The unpacking of the parameters (`let [q_s, q_x, ..] = q;`), as [`result`] begins.
pub fn unpack(plan: &Plan, scalar: Scalar) -> Vec<syn::Stmt> {
    Renderer { scalar }.unpack(plan, true)
}

/// [`result`] without the unpacking of parameters: the body of a function that takes the
/// components the plan reads ([`components`]) as parameters of their own.
pub fn result_of_components(plan: &Plan, ty: Type, scalar: Scalar) -> (Vec<syn::Stmt>, Expr) {
    Renderer { scalar }.tail(&plan.body, Shape::Result(ty))
}

/// The names of the components the plan reads of each parameter it unpacks, and of the scalar
/// parameters `params` it reads, in parameter order, each of type `scalar`.
pub fn components(plan: &Plan, params: &[quatspec_core::model::Param]) -> Vec<Name> {
    let mut out = Vec::new();
    for p in params {
        let unpacked = plan.unpack.iter().find_map(|u| match u {
            Unpack::Components { param, names, .. } if **param == *p.name => Some(names),
            _ => None,
        });
        match unpacked {
            Some(names) => out.extend(names.iter().flatten().cloned()),
            None if p.ty == Type::Scalar && reads(plan, &p.name) => {
                out.push(p.name.as_str().into())
            }
            None => {}
        }
    }
    out
}

/// Whether the plan reads the name `name`, bound or as an input.
fn reads(plan: &Plan, name: &str) -> bool {
    let mut any = false;
    plan.body.walk(&mut |e| {
        any |= e.as_name().is_some_and(|n| &**n == name);
    });
    any
}

/// The statements and the value of a plan of one value (a condition), with a trailing binding
/// folded, without the discards of parameters it does not read (the caller reads them).
pub fn condition(plan: &Plan, scalar: Scalar) -> (Vec<syn::Stmt>, Expr) {
    assert!(
        plan.body.values.len() == 1,
        "quatspec-codegen: a condition planned with {} values",
        plan.body.values.len()
    );
    let r = Renderer { scalar };
    let (s, v) = r.tail(&plan.body, Shape::Tuple);
    (r.unpack(plan, false).into_iter().chain(s).collect(), v)
}

/// The statements and the values of the outputs, in order.
pub fn parts(plan: &Plan, scalar: Scalar) -> (Vec<syn::Stmt>, Vec<Expr>) {
    let r = Renderer { scalar };
    let mut stmts = r.unpack(plan, true);
    for s in &plan.body.stmts {
        r.stmt(s, &mut stmts);
    }
    let values = plan.body.values.iter().map(|v| r.expr(v).0).collect();
    (stmts, values)
}

/// The statements and the value of a plan of several results, one after another in its
/// outputs: the tuple of them, each of its type in `types` (a function with its Jacobians).
pub fn results(plan: &Plan, types: &[Type], scalar: Scalar) -> (Vec<syn::Stmt>, Expr) {
    let (stmts, values) = parts(plan, scalar);
    (stmts, tuple_of(types, values))
}

/// [`results`] without the unpacking of parameters, as [`result_of_components`].
pub fn results_of_components(
    plan: &Plan,
    types: &[Type],
    scalar: Scalar,
) -> (Vec<syn::Stmt>, Expr) {
    let r = Renderer { scalar };
    let mut stmts = Vec::new();
    for s in &plan.body.stmts {
        r.stmt(s, &mut stmts);
    }
    let values = plan.body.values.iter().map(|v| r.expr(v).0).collect();
    (stmts, tuple_of(types, values))
}

/// The tuple of results of the types `types` from their components, in order.
fn tuple_of(types: &[Type], values: Vec<Expr>) -> Expr {
    let mut rest = values.into_iter();
    let parts = types
        .iter()
        .map(|t| result_expr(*t, rest.by_ref().take(t.components()).collect()))
        .collect();
    ast::tuple(parts)
}

/// A constant of the plan (a literal, or a constant of the scalar type) as the scalar code
/// writes it.
pub fn constant(e: &PExpr, scalar: Scalar) -> Expr {
    assert!(
        matches!(e, PExpr::Lit { .. } | PExpr::TypeConst(_)),
        "quatspec-codegen: {e:?} is no constant"
    );
    Renderer { scalar }.expr(e).0
}

/// The syn type of a value of the plan in `scalar`'s code.
pub fn val_type(t: ValType, scalar: Scalar) -> syn::Type {
    match t {
        ValType::Float => ast::ty(scalar.name()),
        ValType::Bool => ast::ty("bool"),
    }
}

/// How a region's values are returned: as a tuple (or the one value), or as a function's
/// result of type `Type` (`[a, b, c, d]` for a quaternion).
#[derive(Clone, Copy)]
enum Shape {
    Tuple,
    Result(Type),
}

impl Shape {
    fn wrap(self, mut exprs: Vec<Expr>) -> Expr {
        match self {
            Shape::Tuple if exprs.len() == 1 => exprs.remove(0),
            Shape::Tuple => ast::tuple(exprs),
            Shape::Result(ty) => result_expr(ty, exprs),
        }
    }
}

/// A function's result of type `ty` from its component values, in order.
fn result_expr(ty: Type, mut exprs: Vec<Expr>) -> Expr {
    match ty {
        Type::Scalar | Type::Bool => exprs.remove(0),
        Type::Vec3 | Type::Row3 | Type::Quat => ast::array(exprs),
        Type::Mat3 | Type::Mat4 => {
            let n = if ty == Type::Mat3 { 3 } else { 4 };
            let mut rows = Vec::new();
            let mut it = exprs.into_iter();
            loop {
                let row: Vec<Expr> = it.by_ref().take(n).collect();
                if row.is_empty() {
                    break;
                }
                rows.push(ast::array(row));
            }
            ast::array(rows)
        }
    }
}

/// Whether `order` takes every value where it is.
fn is_identity(order: &[usize]) -> bool {
    order.iter().enumerate().all(|(k, &i)| k == i)
}

/// The pattern binding `names` (`_` for `None`): the one name, or a tuple.
fn pattern(names: &[Option<Name>]) -> Pat {
    let mut pats: Vec<Pat> = names
        .iter()
        .map(|n| match n {
            Some(n) => ast::pat_var(n),
            None => ast::pat_wild(),
        })
        .collect();
    if pats.len() == 1 {
        pats.remove(0)
    } else {
        ast::pat_tuple(pats)
    }
}

struct Renderer {
    scalar: Scalar,
}

impl Renderer {
    /// `let [q_s, q_x, ..] = q;` for each parameter unpacked, `let _ = q;` for each that
    /// nothing reads (with `discards`).
    fn unpack(&self, plan: &Plan, discards: bool) -> Vec<syn::Stmt> {
        let mut stmts = Vec::new();
        for u in &plan.unpack {
            match u {
                Unpack::Discard(p) if discards => {
                    stmts.push(ast::let_stmt(ast::pat_wild(), ast::var(p)));
                }
                Unpack::Discard(_) => {}
                Unpack::Components { param, ty, names } => {
                    let pat = |i: usize| match &names[i] {
                        Some(n) => ast::pat_var(n),
                        None => ast::pat_wild(),
                    };
                    let pattern = match ty {
                        Type::Mat3 | Type::Mat4 => {
                            let n = if *ty == Type::Mat3 { 3 } else { 4 };
                            let rows: Vec<Pat> = (0..n)
                                .map(|i| ast::pat_array((0..n).map(|j| pat(i * n + j)).collect()))
                                .collect();
                            ast::pat_array(rows)
                        }
                        _ => ast::pat_array((0..names.len()).map(pat).collect()),
                    };
                    stmts.push(ast::let_stmt(pattern, ast::var(param)));
                }
            }
        }
        stmts
    }

    /// The statements of `s`: `let t3 = ..;`, `let (t4, _) = if .. { .. } else { .. };` (after
    /// the function an `unlikely` arm is outlined to).
    fn stmt(&self, s: &PStmt, out: &mut Vec<syn::Stmt>) {
        match s {
            PStmt::Let { name, value } => {
                out.push(ast::let_stmt(ast::pat_var(name), self.expr(value).0));
            }
            PStmt::Branch(b) => {
                out.extend(self.cold_fn(b));
                let order: Vec<usize> = (0..b.names.len()).collect();
                let value = self.branch(b, Shape::Tuple, &order);
                out.push(ast::let_stmt(pattern(&b.names), value));
            }
        }
    }

    /// The statements and the value of a region computing its values, in `shape`. Statements
    /// ending in `let (a, b) = e;` whose value is `(a, b)` end in `e` instead; for a branch,
    /// also when the value takes the names in another order (the vs layout's `[x, y, z, s]` of
    /// a branch computing s first), with each arm's values in `shape` and that order: a
    /// quaternion function that ends in a branch returns `[..]` from each arm, which the
    /// compiler's vectorizer handles better than a tuple assembled after the branch.
    fn tail(&self, r: &Region, shape: Shape) -> (Vec<syn::Stmt>, Expr) {
        let values: Vec<&PExpr> = r.values.iter().collect();
        self.tail_of(&r.stmts, &values, shape)
    }

    /// [`Renderer::tail`] of the statements `stmts` and the values `values`.
    fn tail_of(&self, stmts: &[PStmt], values: &[&PExpr], shape: Shape) -> (Vec<syn::Stmt>, Expr) {
        let mut out = Vec::new();
        let exprs = || values.iter().map(|v| self.expr(v).0).collect();
        if let Some((last, init)) = stmts.split_last() {
            let let_name;
            let names: &[Option<Name>] = match last {
                PStmt::Let { name, .. } => {
                    let_name = [Some(name.clone())];
                    &let_name
                }
                PStmt::Branch(b) => &b.names,
            };
            // For each value, the index of the name of the last statement it is.
            let order: Option<Vec<usize>> = values
                .iter()
                .map(|e| {
                    let e = e.as_name()?;
                    names.iter().position(|n| n.as_ref() == Some(e))
                })
                .collect();
            let order = order.filter(|o| {
                let distinct: BTreeSet<usize> = o.iter().copied().collect();
                o.len() == names.len() && distinct.len() == o.len()
            });
            match (last, order) {
                (PStmt::Branch(b), Some(order)) => {
                    init.iter().for_each(|s| self.stmt(s, &mut out));
                    out.extend(self.cold_fn(b));
                    let value = self.branch(b, shape, &order);
                    return (out, value);
                }
                (PStmt::Let { value, .. }, Some(order)) if is_identity(&order) => {
                    init.iter().for_each(|s| self.stmt(s, &mut out));
                    return (out, shape.wrap(vec![self.expr(value).0]));
                }
                _ => {}
            }
        }
        stmts.iter().for_each(|s| self.stmt(s, &mut out));
        (out, shape.wrap(exprs()))
    }

    /// `if c { .. } else { .. }` with each arm's values in `shape`, in the order `order` (the
    /// indices of the branch's values: `0..n` for all of them as they come); an outlined arm
    /// is the call of its function, which returns a tuple of its values (or the one value).
    fn branch(&self, b: &Branch, shape: Shape, order: &[usize]) -> Expr {
        let identity = is_identity(order);
        let inline = |r: &Region| {
            let (s, v) = if identity && order.len() == r.values.len() {
                self.tail(r, shape)
            } else {
                let values: Vec<&PExpr> = order.iter().map(|&i| &r.values[i]).collect();
                self.tail_of(&r.stmts, &values, shape)
            };
            ast::block(s, v)
        };
        let then = match &b.cold {
            None => inline(&b.then),
            Some(cold) => {
                let args: Vec<Expr> = cold.params.iter().map(|(n, _)| ast::var(n)).collect();
                let call = ast::call(ast::var(&cold.name), args);
                let n = b.then.values.len();
                if identity && n == order.len() && matches!(shape, Shape::Tuple) {
                    ast::block(Vec::new(), call)
                } else {
                    let values = "values";
                    let v = if n == 1 {
                        shape.wrap(vec![ast::var(values)])
                    } else {
                        shape.wrap(
                            order
                                .iter()
                                .map(|&i| ast::field(ast::var(values), i))
                                .collect(),
                        )
                    };
                    ast::block(vec![ast::let_stmt(ast::pat_var(values), call)], v)
                }
            }
        };
        ast::if_else(self.expr(&b.cond).0, then, inline(&b.els))
    }
}

impl Renderer {
    /// The function an `unlikely` arm is outlined to, if the branch has one: `#[cold]` and
    /// never inlined, returning a tuple of the arm's values (or the one value).
    fn cold_fn(&self, b: &Branch) -> Option<syn::Stmt> {
        let cold = b.cold.as_ref()?;
        let (stmts, value) = self.tail(&b.then, Shape::Tuple);
        let params = cold
            .params
            .iter()
            .map(|(n, t)| (n.to_string(), val_type(*t, self.scalar)))
            .collect();
        let mut results: Vec<syn::Type> = cold
            .results
            .iter()
            .map(|t| val_type(*t, self.scalar))
            .collect();
        let ret = if results.len() == 1 {
            results.remove(0)
        } else {
            ast::ty_tuple(results)
        };
        let mut attrs = super::out_of_line();
        attrs.push(ast::attr_list(
            "allow",
            quote! { clippy::too_many_arguments },
        ));
        let sig = ast::Signature {
            public: false,
            name: &cold.name,
            params,
            ret,
        };
        Some(syn::Stmt::Item(ast::item_fn(
            attrs,
            sig,
            ast::block(stmts, value).stmts,
        )))
    }

    fn wrap(&self, e: &PExpr, need: u8) -> Expr {
        let (t, p) = self.expr(e);
        if p < need {
            ast::paren(t)
        } else {
            t
        }
    }

    /// The expression `e` and its precedence.
    fn expr(&self, e: &PExpr) -> (Expr, u8) {
        let ty = self.scalar.name();
        match e {
            PExpr::Var(n) | PExpr::Input { name: n, .. } => (ast::var(n), ATOM),
            PExpr::Lit { neg, written } => self.literal(*neg, written),
            PExpr::TypeConst(c) => (ast::path(&[ty, c.rust_const()]), ATOM),
            PExpr::Bool(b) => (ast::boolean(*b), ATOM),
            PExpr::Neg(x) => (
                ast::unary(UnOp::Neg(Default::default()), self.wrap(x, UNARY)),
                UNARY,
            ),
            PExpr::Not { x, .. } => (
                ast::unary(UnOp::Not(Default::default()), self.wrap(x, UNARY)),
                UNARY,
            ),
            PExpr::IsFinite { x, untyped } => (self.float_method(x, *untyped, "is_finite"), ATOM),
            PExpr::IsNan {
                x,
                untyped,
                negated,
            } => {
                let is_nan = self.float_method(x, *untyped, "is_nan");
                if *negated {
                    (ast::unary(UnOp::Not(Default::default()), is_nan), UNARY)
                } else {
                    (is_nan, ATOM)
                }
            }
            PExpr::Arith(op, a, b) => {
                let (prec, op) = super::arith(*op);
                (
                    ast::binary(self.wrap(a, prec), op, self.wrap(b, prec + 1)),
                    prec,
                )
            }
            PExpr::Cmp(op, a, b) => {
                let o = match op {
                    CmpOp::Lt => BinOp::Lt(Default::default()),
                    CmpOp::Le => BinOp::Le(Default::default()),
                    CmpOp::Gt => BinOp::Gt(Default::default()),
                    CmpOp::Ge => BinOp::Ge(Default::default()),
                    CmpOp::Eq => BinOp::Eq(Default::default()),
                    CmpOp::Ne => BinOp::Ne(Default::default()),
                };
                (ast::binary(self.wrap(a, ADD), o, self.wrap(b, ADD)), CMP)
            }
            // `&` and `|` bind more tightly than comparisons: parenthesize those.
            PExpr::Logic(op, a, b) => {
                let (prec, op) = match op {
                    Logic::And => (AND, BinOp::BitAnd(Default::default())),
                    Logic::Or => (OR, BinOp::BitOr(Default::default())),
                };
                (ast::binary(self.wrap(a, ADD), op, self.wrap(b, ADD)), prec)
            }
            PExpr::Call(f, args) => {
                let xs: Vec<Expr> = args.iter().map(|a| self.expr(a).0).collect();
                (ast::call(ast::path(&["math", f.name()]), xs), ATOM)
            }
            PExpr::InRange {
                x, lo, hi, inside, ..
            } => (self.bits_in_range(x, lo, hi, *inside), CMP),
            PExpr::Folded(x) => self.expr(x),
        }
    }

    fn literal(&self, neg: bool, written: &Written) -> (Expr, u8) {
        let (body, prec) = match written {
            Written::Decimal(d) => (ast::float(d), ATOM),
            Written::Std(name, _) => (
                ast::path(&["core", self.scalar.name(), "consts", name]),
                ATOM,
            ),
            Written::Quotient(n, d) => (
                ast::binary(ast::float(n), BinOp::Div(Default::default()), ast::float(d)),
                MUL,
            ),
        };
        if neg {
            let inner = if prec < UNARY { ast::paren(body) } else { body };
            (ast::unary(UnOp::Neg(Default::default()), inner), UNARY)
        } else {
            (body, prec)
        }
    }

    /// `x.name()` for a float method of no arguments; `f64::name(x)` where x's type is not
    /// written (`untyped`), which the method form leaves ambiguous.
    fn float_method(&self, x: &PExpr, untyped: bool, name: &str) -> Expr {
        if untyped {
            ast::call(ast::path(&[self.scalar.name(), name]), vec![self.expr(x).0])
        } else {
            ast::method(self.wrap(x, ATOM), name, Vec::new())
        }
    }

    /// The open range lo < x < hi tested on the bits: x's bits minus lo's, less one, below
    /// hi's minus lo's, less one, as unsigned integers (wrapping below lo); `inside` false
    /// gives its negation.
    fn bits_in_range(&self, x: &PExpr, lo: &PExpr, hi: &PExpr, inside: bool) -> Expr {
        // `f32::to_bits(..)`, not `.to_bits()`: a bound written as a literal has no type of
        // its own.
        let ty = self.scalar.name();
        let to_bits = |e: Expr| ast::call(ast::path(&[ty, "to_bits"]), vec![e]);
        let (x, lo, hi) = (self.expr(x).0, self.expr(lo).0, self.expr(hi).0);
        let op = if inside {
            BinOp::Lt(Default::default())
        } else {
            BinOp::Ge(Default::default())
        };
        let sub = || BinOp::Sub(Default::default());
        // x.to_bits().wrapping_sub(lo.to_bits() + 1) op hi.to_bits() - lo.to_bits() - 1
        let above_lo = ast::method(
            to_bits(x),
            "wrapping_sub",
            vec![ast::binary(
                to_bits(lo.clone()),
                BinOp::Add(Default::default()),
                ast::int(1),
            )],
        );
        let width = ast::binary(
            ast::binary(to_bits(hi), sub(), to_bits(lo)),
            sub(),
            ast::int(1),
        );
        ast::binary(above_lo, op, width)
    }
}
