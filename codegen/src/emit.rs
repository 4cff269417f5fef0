//! From an expression graph to Rust statements: scheduling, naming and operation counts.
//!
//! Nodes used more than once are bound with `let` once (the CSE); nodes used once are written in
//! place. A branch becomes `let (..) = if c { .. } else { .. };` and the nodes only one of its
//! arms needs are computed inside that arm, so untaken work is not done; what both arms
//! compute, and a branch that both may compute on some of their paths, is computed once before
//! it (`region_nodes`), so that no branch is emitted twice, except in the out-of-line arm of an
//! `unlikely` branch, which keeps what it shares with the likely one rather than put it on the
//! likely path (so a chain of such branches still doubles its code per level). A function
//! whose result is a branch's values returns them from each arm (`if c { [..] } else { [..] }`).

use std::collections::hash_map::Entry;
use std::collections::BTreeSet;
use std::fmt;
use std::rc::Rc;

use proc_macro2::{Ident, Span, TokenStream};
use quote::{format_ident, quote};
use syn::{BinOp, Expr, Pat, UnOp};

use quatspec_core::check::names::component_names;
use quatspec_core::graph::{Graph, Id, Node};
use quatspec_core::hash::{FastMap, FastSet};
use quatspec_core::layout::Layout;
use quatspec_core::model::{CmpOp, Func, Param, Type, TypeConst};
use quatspec_core::rational::Rational;

use crate::ast;
use crate::Scalar;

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

const OR: u8 = 1;
const AND: u8 = 2;
const CMP: u8 = 3;
const ADD: u8 = 4;
const MUL: u8 = 5;
const UNARY: u8 = 6;
const ATOM: u8 = 7;

/// A statement of a region: `let` of a value or of a branch's values, with the names it binds
/// (`None` for `_`), or an out-of-line arm's function. A branch keeps its parts, rendered only
/// when the statement is final ([`Stmt::into_syn`]) or the region's tail (`tail`), in the shape
/// the tail takes: each is rendered once, without copies of its arms.
struct Stmt {
    names: Vec<Option<Ident>>,
    kind: StmtKind,
}

enum StmtKind {
    Let(Box<Expr>),
    Branch(Box<BranchParts>),
    /// An out-of-line arm's function.
    Item(Box<syn::Stmt>),
}

impl Stmt {
    /// The statement as syn's tree: `let t3 = ..;`, `let (t4, _) = if .. { .. } else { .. };`.
    fn into_syn(self) -> syn::Stmt {
        let pattern = || {
            let mut pats: Vec<Pat> = self
                .names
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
        };
        match self.kind {
            StmtKind::Let(e) => ast::let_stmt(pattern(), *e),
            StmtKind::Branch(b) => {
                let order: Vec<usize> = (0..self.names.len()).collect();
                let pat = pattern();
                ast::let_stmt(pat, render_branch(*b, Shape::Tuple, &order))
            }
            StmtKind::Item(s) => *s,
        }
    }
}

/// A branch's condition and arms.
struct BranchParts {
    cond: Expr,
    then: Arm,
    els: Arm,
}

/// A branch arm: its statements and values, or the call of the function it was outlined to
/// (which returns a tuple of its `n` values, or the one value).
enum Arm {
    Inline(Vec<Stmt>, Vec<Expr>),
    Call(Expr, usize),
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

/// `if c { .. } else { .. }` with each arm's values in `shape`, in the order `order` (the
/// indices of the branch's values: `0..n` for all of them as they come).
fn render_branch(b: BranchParts, shape: Shape, order: &[usize]) -> Expr {
    let identity = is_identity(order);
    let arm = |a: Arm| match a {
        Arm::Inline(stmts, exprs) => {
            let exprs: Vec<Expr> = if identity && order.len() == exprs.len() {
                exprs
            } else {
                order.iter().map(|&i| exprs[i].clone()).collect()
            };
            let (s, v) = tail(stmts, exprs, shape);
            ast::block(s, v)
        }
        Arm::Call(call, n) if identity && n == order.len() && matches!(shape, Shape::Tuple) => {
            ast::block(Vec::new(), call)
        }
        Arm::Call(call, n) => {
            let values = ident("values");
            let parts: Vec<Expr> = order
                .iter()
                .map(|&i| ast::field(ast::var(&values), i))
                .collect();
            let v = if n == 1 {
                shape.wrap(vec![ast::var(&values)])
            } else {
                shape.wrap(parts)
            };
            ast::block(vec![ast::let_stmt(ast::pat_var(&values), call)], v)
        }
    };
    let BranchParts { cond, then, els } = b;
    ast::if_else(cond, arm(then), arm(els))
}

/// Whether `order` takes every value where it is.
fn is_identity(order: &[usize]) -> bool {
    order.iter().enumerate().all(|(k, &i)| k == i)
}

/// The statements and the value of a region computing `exprs`, in `shape`. Statements ending in
/// `let (a, b) = e;` whose value is `(a, b)` end in `e` instead; for a branch, also when the
/// value takes the names in another order (the vs layout's `[x, y, z, s]` of a branch computing
/// s first), with each arm's values in `shape` and that order: a quaternion function that ends
/// in a branch returns `[..]` from each arm, which the compiler's vectorizer handles better
/// than a tuple assembled after the branch.
fn tail(mut stmts: Vec<Stmt>, exprs: Vec<Expr>, shape: Shape) -> (Vec<syn::Stmt>, Expr) {
    if let Some(last) = stmts.last() {
        // For each value, the index of the name of the last statement it is.
        let order: Option<Vec<usize>> = exprs
            .iter()
            .map(|e| {
                let e = ast::as_var(e)?;
                last.names.iter().position(|n| n.as_ref() == Some(e))
            })
            .collect();
        let order = order.filter(|o| {
            let distinct: BTreeSet<usize> = o.iter().copied().collect();
            o.len() == last.names.len() && distinct.len() == o.len()
        });
        if let Some(order) = order {
            let identity = is_identity(order.as_slice());
            let value = match stmts.pop() {
                Some(Stmt {
                    kind: StmtKind::Branch(b),
                    ..
                }) => render_branch(*b, shape, &order),
                Some(Stmt {
                    kind: StmtKind::Let(e),
                    ..
                }) if identity => shape.wrap(vec![*e]),
                other => {
                    stmts.extend(other);
                    shape.wrap(exprs)
                }
            };
            return (stmts.into_iter().map(Stmt::into_syn).collect(), value);
        }
    }
    (
        stmts.into_iter().map(Stmt::into_syn).collect(),
        shape.wrap(exprs),
    )
}

/// The emitted body of a function.
pub struct Body {
    pub ops: OpCount,
    pub funcs: BTreeSet<Func>,
    /// The code negates a comparison, `!(a >= b)`: true for a NaN operand as well, which is
    /// what the spec means by it, and which clippy's `neg_cmp_op_on_partial_ord` flags; the
    /// function then allows that lint.
    pub negated_comparison: bool,
    head: Vec<syn::Stmt>,
    body: Vec<Stmt>,
    exprs: Vec<Expr>,
}

impl Body {
    /// The statements and the value of the function's result of type `ty`, with a trailing
    /// binding folded (a trailing branch returns the result from each arm).
    pub fn into_result(self, ty: Type) -> (Vec<syn::Stmt>, Expr) {
        let (s, v) = tail(self.body, self.exprs, Shape::Result(ty));
        (self.head.into_iter().chain(s).collect(), v)
    }

    /// For a single output, the statements and the value, with a trailing binding folded;
    /// else the statements and `None`.
    pub fn into_single(self) -> (Vec<syn::Stmt>, Option<Expr>) {
        if self.exprs.len() == 1 {
            let (s, v) = tail(self.body, self.exprs, Shape::Tuple);
            (self.head.into_iter().chain(s).collect(), Some(v))
        } else {
            let (stmts, _) = self.into_parts();
            (stmts, None)
        }
    }

    /// The statements and the values of the outputs, in order.
    pub fn into_parts(self) -> (Vec<syn::Stmt>, Vec<Expr>) {
        let stmts = self
            .head
            .into_iter()
            .chain(self.body.into_iter().map(Stmt::into_syn))
            .collect();
        (stmts, self.exprs)
    }
}

/// Emits the statements computing `outputs` from the parameters.
pub fn emit(g: &Graph, outputs: &[Id], params: &[Param], layout: Layout, scalar: Scalar) -> Body {
    emit_bound(g, outputs, params, layout, scalar, &[])
}

/// [`emit`], with the nodes of `bound` already computed, each in the variable named (the
/// code reads it and does not compute the node again).
pub fn emit_bound(
    g: &Graph,
    outputs: &[Id],
    params: &[Param],
    layout: Layout,
    scalar: Scalar,
    bound: &[(Id, Ident)],
) -> Body {
    let mut em = Emitter::new(g, scalar);
    em.names.extend(bound.iter().cloned());
    // Every component named first; once the body is emitted, those it reads are bound.
    em.destructure(params, layout, &|_| true);
    let (body, exprs, ops) = em.region(outputs);
    let read = std::mem::take(&mut em.inputs_read);
    let head = em.destructure(params, layout, &|component| read.contains(&component));
    Body {
        ops,
        funcs: em.funcs,
        negated_comparison: em.negated_comparison,
        head,
        body,
        exprs,
    }
}

/// The nodes that ids stand for in the code of a scalar type: through the outputs of branches
/// whose conditions the type decides (a formula chosen by type, `single_precision()`) and `&`
/// and `|` with an operand the type decides.
pub struct Resolver<'g>(Emitter<'g>);

impl<'g> Resolver<'g> {
    /// The resolver of `g`'s nodes in the code of `scalar`: the constants that decide its
    /// branches are found once, here.
    pub fn new(g: &'g Graph, scalar: Scalar) -> Resolver<'g> {
        Resolver(Emitter::new(g, scalar))
    }

    /// The node that `id` stands for.
    pub fn resolve(&self, id: Id) -> Id {
        self.0.resolve(id)
    }
}

struct Emitter<'g> {
    g: &'g Graph,
    scalar: Scalar,
    names: FastMap<Id, Ident>,
    inputs: FastMap<(u16, u16), Ident>,
    counter: usize,
    /// Cold arms emitted as functions so far (their names: `cold0`, `cold1`, ..).
    cold_count: usize,
    funcs: BTreeSet<Func>,
    negated_comparison: bool,
    /// The conditions known inside the arm being emitted (true in a `then` arm, false in an
    /// `else` arm, with what follows from them: `known`).
    facts: FastMap<Id, bool>,
    constants: Constants,
    /// The components of parameters (parameter, storage index) the code emitted so far reads.
    inputs_read: BTreeSet<(u16, u16)>,
    /// Per branch, the branches that both its arms reach through any operand, whatever the
    /// conditions and the regions: those a region may hoist for it (`region_nodes`), found
    /// once.
    shared_below: FastMap<Id, Rc<[Id]>>,
}

/// How the generated code writes a rational constant: whether it is negative (then written
/// `-` and its magnitude), and its magnitude: where it has an exact decimal, the type's value
/// nearest to it (as the compiler rounds that decimal), written as the shortest decimal the
/// compiler reads back as that value, or as the standard library's constant where it is one
/// (clippy rejects a literal of more digits than the type holds, and one that spells such a
/// constant: `excessive_precision`, `approx_constant`); else as the quotient of two integers
/// (`n.0 / d.0`), which the code divides in the scalar type.
enum Written {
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

fn written(r: Rational, scalar: Scalar) -> (bool, Written) {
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
struct Constants {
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
    fn of(g: &Graph, scalar: Scalar) -> Constants {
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

/// Calls `f` on every identifier in `ts`, groups included.
fn collect_idents(ts: &TokenStream, f: &mut impl FnMut(&Ident)) {
    for t in ts.clone() {
        match t {
            proc_macro2::TokenTree::Ident(i) => f(&i),
            proc_macro2::TokenTree::Group(g) => collect_idents(&g.stream(), f),
            _ => {}
        }
    }
}

/// Whether generated code calls `f` in the math library, rather than computing it in a few
/// instructions (sqrt, abs, min, max). The f32 acos is an inline kernel, but a long computation
/// that everything after it waits for all the same.
fn is_library_call(f: Func) -> bool {
    match f {
        Func::Sin | Func::Cos | Func::Exp | Func::Ln | Func::Acos => true,
        Func::Atan | Func::Atan2 | Func::Powf => true,
        Func::Sqrt | Func::Abs | Func::Min | Func::Max => false,
    }
}

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

impl<'g> Emitter<'g> {
    fn new(g: &'g Graph, scalar: Scalar) -> Emitter<'g> {
        Emitter {
            g,
            scalar,
            names: FastMap::default(),
            inputs: FastMap::default(),
            counter: 0,
            cold_count: 0,
            funcs: BTreeSet::new(),
            negated_comparison: false,
            facts: FastMap::default(),
            constants: Constants::of(g, scalar),
            inputs_read: BTreeSet::new(),
            shared_below: FastMap::default(),
        }
    }

    /// `let [q_s, q_x, ..] = q;` for each parameter, naming the components that `read` accepts
    /// (as parameter and storage index; `_` for the others), and recording their names for the
    /// code that reads them.
    fn destructure(
        &mut self,
        params: &[Param],
        layout: Layout,
        read: &dyn Fn((u16, u16)) -> bool,
    ) -> Vec<syn::Stmt> {
        let mut stmts = Vec::new();
        for (pi, p) in params.iter().enumerate() {
            let pi16 = pi as u16;
            let pname = ident(&p.name);
            let names = component_names(&p.name, p.ty);
            // The mathematical component held at each storage index.
            let name_at = |index: usize| -> String {
                match p.ty {
                    Type::Quat => names[layout.component_at(index)].clone(),
                    Type::Mat4 => {
                        let (i, j) = (index / 4, index % 4);
                        names[layout.component_at(i) * 4 + layout.component_at(j)].clone()
                    }
                    _ => names[index].clone(),
                }
            };
            let count = match p.ty {
                Type::Mat3 => 9,
                Type::Mat4 => 16,
                _ => p.ty.components(),
            };
            let used: BTreeSet<usize> = (0..count).filter(|&i| read((pi16, i as u16))).collect();
            let any = !used.is_empty();
            match p.ty {
                Type::Scalar | Type::Bool => {
                    if any {
                        self.inputs.insert((pi16, 0), pname.clone());
                    } else {
                        stmts.push(ast::let_stmt(ast::pat_wild(), ast::var(&pname)));
                    }
                }
                _ if !any => stmts.push(ast::let_stmt(ast::pat_wild(), ast::var(&pname))),
                _ => {
                    let mut pat = |index: usize| -> Pat {
                        if used.contains(&index) {
                            let id = ident(&name_at(index));
                            self.inputs.insert((pi16, index as u16), id.clone());
                            ast::pat_var(&id)
                        } else {
                            ast::pat_wild()
                        }
                    };
                    let pattern = match p.ty {
                        Type::Vec3 | Type::Row3 | Type::Quat => {
                            ast::pat_array((0..p.ty.components()).map(&mut pat).collect())
                        }
                        _ => {
                            let n = if p.ty == Type::Mat3 { 3 } else { 4 };
                            let rows: Vec<Pat> = (0..n)
                                .map(|i| ast::pat_array((0..n).map(|j| pat(i * n + j)).collect()))
                                .collect();
                            ast::pat_array(rows)
                        }
                    };
                    stmts.push(ast::let_stmt(pattern, ast::var(&pname)));
                }
            }
        }
        stmts
    }

    fn fresh(&mut self) -> Ident {
        let id = format_ident!("t{}", self.counter);
        self.counter += 1;
        id
    }

    fn bound(&self, id: Id) -> bool {
        self.names.contains_key(&id) || self.g.node(id).is_leaf()
    }

    /// The nodes a region computing `roots` computes where the code runs now, in the order
    /// found: those the code reads, without entering branch arms, not past names bound or the
    /// nodes of the enclosing regions (`outer`), the nodes that both arms of one of its
    /// branches compute, and the branches that both may compute (except for an `unlikely`
    /// branch's arms).
    fn region_nodes(
        &mut self,
        roots: &[Id],
        outer: &[&FastMap<Id, usize>],
    ) -> (FastMap<Id, usize>, Vec<Id>) {
        let mut in_s: FastMap<Id, usize> = FastMap::default();
        let mut order_seen: Vec<Id> = Vec::new();
        let mut stack: Vec<Id> = roots.iter().rev().map(|&r| self.resolve(r)).collect();
        while let Some(id) = stack.pop() {
            if self.stops(id, &in_s, outer) {
                continue;
            }
            in_s.insert(id, order_seen.len());
            order_seen.push(id);
            for o in self.reads(id).into_iter().rev() {
                stack.push(o);
            }
        }
        // A node that both arms of a branch compute (outside their own nested branches) is
        // computed on every path through the branch: it is computed once, before it. Left in
        // the arms, it would be emitted twice and make both arms large, so that the compiler
        // keeps a jump (which mispredicts on random data, as slerp_shortest's sign choice did)
        // instead of selecting between cheap values.
        let mut k = 0;
        while k < order_seen.len() {
            let id = order_seen[k];
            k += 1;
            if let Node::Branch {
                cond,
                then,
                els,
                cold,
            } = self.g.node(id).clone()
            {
                let a = self.in_arm(cond, true, |em| em.eager_reach(&then, &in_s, outer));
                let b = self.in_arm(cond, false, |em| em.eager_reach(&els, &in_s, outer));
                let both: Vec<Id> = a.intersection(&b).copied().collect();
                self.hoist(&both, &mut in_s, &mut order_seen, outer);
                // And a branch that both arms may compute somewhere, each in a nested arm at
                // least: left there, it would be emitted in both arms, and a chain of such
                // branches, each reading the one before, doubles the code at every step
                // (`a_chain_of_branches_each_read_by_both_arms_is_emitted_once_each`). Hoisted,
                // it is computed on the paths that do not need it too. One at a time, the last
                // in the graph's order first (no other such branch reaches it): the branches
                // that both arms reach only through it are then inside it. A branch the
                // conditions here decide is left to the arms, which read its arm's values.
                // Not for an `unlikely` branch: its arm runs out of line, and what the arm
                // shares with the other stays there rather than run on the likely path.
                // Only where one of the branches both arms may reach is undecided here (the
                // walks below find none where what is known decides them all).
                let candidates = self.shared_below(id);
                let live = candidates.iter().any(|&c| self.known_branch(c).is_none());
                if cold || !live {
                    continue;
                }
                loop {
                    let deep_a =
                        self.in_arm(cond, true, |em| em.branches_read(&then, &in_s, outer));
                    let deep_b =
                        self.in_arm(cond, false, |em| em.branches_read(&els, &in_s, outer));
                    let shared = deep_a.intersection(&deep_b).copied().max();
                    match shared {
                        Some(c) => self.hoist(&[c], &mut in_s, &mut order_seen, outer),
                        None => break,
                    }
                }
            }
        }
        (in_s, order_seen)
    }

    /// Adds the nodes `hoisted` to a region (its nodes `in_s`, in the order found), with what
    /// they read there: the arms they come from may read less of them (what their conditions
    /// decide), and a hoisted node is computed where those conditions are not known.
    fn hoist(
        &self,
        hoisted: &[Id],
        in_s: &mut FastMap<Id, usize>,
        order_seen: &mut Vec<Id>,
        outer: &[&FastMap<Id, usize>],
    ) {
        let mut read: Vec<Id> = Vec::new();
        for &c in hoisted {
            if let Entry::Vacant(e) = in_s.entry(c) {
                e.insert(order_seen.len());
                order_seen.push(c);
                read.extend(self.reads(c));
            }
        }
        while let Some(c) = read.pop() {
            if self.bound(c) || outer.iter().any(|m| m.contains_key(&c)) {
                continue;
            }
            if let Entry::Vacant(e) = in_s.entry(c) {
                e.insert(order_seen.len());
                order_seen.push(c);
                read.extend(self.reads(c));
            }
        }
    }

    /// Emits the computation of `roots` given what is bound so far.
    fn region(&mut self, roots: &[Id]) -> (Vec<Stmt>, Vec<Expr>, OpCount) {
        let roots: Vec<Id> = roots.iter().map(|&r| self.resolve(r)).collect();
        let roots = &roots[..];
        let (mut in_s, mut order_seen) = self.region_nodes(roots, &[]);
        // The outputs of a branch this region computes are bound by its `let (..)` pattern, so
        // arms further on read them from there instead of computing the branch again.
        let mut arm_reads: Vec<(Id, BTreeSet<Id>)> = Vec::new();
        for &id in &order_seen {
            if let Node::Branch {
                cond, then, els, ..
            } = self.g.node(id).clone()
            {
                let mut reads = self.in_arm(cond, true, |em| em.reached(&then, &[&in_s]));
                reads.extend(self.in_arm(cond, false, |em| em.reached(&els, &[&in_s])));
                arm_reads.push((id, reads));
            }
        }
        let deep: BTreeSet<Id> = arm_reads.iter().flat_map(|(_, r)| r).copied().collect();
        for (i, n) in self.g.nodes().iter().enumerate() {
            if let Node::Proj(b, _) = n {
                let p = Id(i as u32);
                if deep.contains(&p)
                    && in_s.contains_key(b)
                    && !self.bound(p)
                    && !in_s.contains_key(&p)
                {
                    in_s.insert(p, order_seen.len());
                    order_seen.push(p);
                }
            }
        }
        // Nodes of this region that a branch arm uses must be computed before the branch.
        let mut extra: FastMap<Id, Vec<Id>> = FastMap::default();
        let mut force: BTreeSet<Id> = BTreeSet::new();
        for (id, reads) in &arm_reads {
            let deps: Vec<Id> = reads
                .iter()
                .copied()
                .filter(|n| in_s.contains_key(n))
                .collect();
            force.extend(deps.iter().copied());
            extra.insert(*id, deps);
        }
        let mut uses: FastMap<Id, usize> = FastMap::default();
        for &id in &order_seen {
            for o in self.reads(id) {
                if in_s.contains_key(&o) {
                    *uses.entry(o).or_default() += 1;
                }
            }
        }
        for r in roots {
            if in_s.contains_key(r) {
                *uses.entry(*r).or_default() += 1;
            }
        }
        // Topological order, deterministic: depth-first from the roots in order.
        let mut topo: Vec<Id> = Vec::new();
        let mut done: BTreeSet<Id> = BTreeSet::new();
        for &r in roots {
            self.topo(r, &in_s, &extra, &mut done, &mut topo);
        }
        // Then the work that waits for fewer library calls (sin, exp, ...) first: a node's
        // level is the number of calls on its longest path from the inputs, and the stable
        // sort by level keeps the order topological (an operand's level is at most its
        // user's, and equal levels keep their order). Every float register is caller-saved,
        // so the compiler keeps the code on each side of a call where it is written: the
        // n + z of from_rotation_vector's sin(n/2)/(n + z), written inside the expression
        // after the sincos, was added after it, on the way to the division (BENCHMARKS.md,
        // 26). The operands of a node at a higher level than theirs are bound by name, so
        // that they are computed before the call instead of inside the expression after it.
        let mut levels: FastMap<Id, u32> = FastMap::default();
        let mut calling: FastSet<Id> = FastSet::default();
        for &id in &topo {
            if self.level(id, &in_s, &extra, &mut levels) {
                calling.insert(id);
            }
        }
        if levels.values().any(|&l| l > 0) {
            for &id in &topo {
                for o in self.scheduled_operands(id, &extra) {
                    let below = levels.get(&o).is_some_and(|&l| l < levels[&id]);
                    if below && !self.g.node(o).is_leaf() && !self.is_constant(o) {
                        force.insert(o);
                    }
                }
            }
            // Work that no node of a higher level waits for goes after the calls, not before
            // them: in front of a call it only lengthens what is live across it, and the
            // compiler spills it there even where the call sits in a branch not taken (log's
            // atan, on the way to the output only, was computed before the branch of its ln
            // call, and its terms were stored around that branch: BENCHMARKS.md, 42). A node
            // feeds a higher level where one of its users is at a higher level or feeds one.
            let max_level = levels.values().copied().max().unwrap_or(0);
            let mut feeds_higher: FastSet<Id> = FastSet::default();
            for &id in topo.iter().rev() {
                let level = levels[&id];
                let above = feeds_higher.contains(&id);
                for o in self.scheduled_operands(id, &extra) {
                    if levels.get(&o).is_some_and(|&l| l < level) || above {
                        feeds_higher.insert(o);
                    }
                }
            }
            // Only work without a call of its own moves: a call (or a branch whose arm calls)
            // that feeds only the output keeps its level, so that the ln of log, at level 1,
            // stays before a call of level 2 (found in review: it moved after glibc's atan).
            let key = |id: &Id| {
                let level = levels[id];
                if level < max_level && !feeds_higher.contains(id) && !calling.contains(id) {
                    max_level + 1
                } else {
                    level
                }
            };
            topo.sort_by_cached_key(key);
        }

        let mut stmts = Vec::new();
        let mut ops = OpCount::default();
        for id in topo {
            let node = self.g.node(id).clone();
            match node {
                Node::Proj(..) => {}
                Node::Branch {
                    cond,
                    then,
                    els,
                    cold,
                } => {
                    let (c, _) = self.render(cond, &mut ops);
                    let saved = self.names.clone();
                    let facts = self.facts.clone();
                    self.learn(cond, true);
                    let before = std::mem::take(&mut self.inputs_read);
                    let (ts, te, to) = self.region(&then);
                    let then_inputs = std::mem::replace(&mut self.inputs_read, before);
                    self.inputs_read.extend(then_inputs.iter().copied());
                    self.facts = facts.clone();
                    self.names = saved.clone();
                    self.learn(cond, false);
                    let (es, ee, eo) = self.region(&els);
                    self.facts = facts;
                    self.names = saved.clone();
                    // An `unlikely` arm runs out of line, rarely: the count is the other one's.
                    ops = ops.plus(if cold { eo } else { to.costlier(eo) });
                    let names: Vec<Option<Ident>> = (0..then.len())
                        .map(|i| {
                            let proj = self
                                .g
                                .nodes()
                                .iter()
                                .position(|n| *n == Node::Proj(id, i as u16));
                            proj.map(|p| Id(p as u32))
                                .filter(|p| in_s.contains_key(p))
                                .map(|p| {
                                    let name = self.fresh();
                                    self.names.insert(p, name.clone());
                                    name
                                })
                        })
                        .collect();
                    let then_arm = if cold {
                        let (s, v) = tail(ts, te, Shape::Tuple);
                        let (item, call) = self.outline(&then, s, v, &saved, &then_inputs);
                        stmts.push(Stmt {
                            names: Vec::new(),
                            kind: StmtKind::Item(Box::new(item)),
                        });
                        Arm::Call(call, then.len())
                    } else {
                        Arm::Inline(ts, te)
                    };
                    let parts = BranchParts {
                        cond: c,
                        then: then_arm,
                        els: Arm::Inline(es, ee),
                    };
                    stmts.push(Stmt {
                        names,
                        kind: StmtKind::Branch(Box::new(parts)),
                    });
                }
                _ => {
                    if uses.get(&id).copied().unwrap_or(0) > 1 || force.contains(&id) {
                        let (e, _) = self.render(id, &mut ops);
                        self.bind(&mut stmts, id, e);
                    }
                }
            }
        }
        let exprs = roots.iter().map(|&r| self.render(r, &mut ops).0).collect();
        (stmts, exprs, ops)
    }

    /// `let tN = e;` for node `id`, which reads `tN` from then on.
    fn bind(&mut self, stmts: &mut Vec<Stmt>, id: Id, e: Expr) {
        let name = self.fresh();
        stmts.push(Stmt {
            names: vec![Some(name.clone())],
            kind: StmtKind::Let(Box::new(e)),
        });
        self.names.insert(id, name);
    }

    /// Records that `cond` is `value` where the code being emitted runs, with what follows:
    /// the operand of a negation, both sides of a true `&` and of a false `|`.
    fn learn(&mut self, cond: Id, value: bool) {
        // Once per fact: a chain of `c1 = c0 && c0` reaches c0 on every path.
        if self.facts.insert(cond, value) == Some(value) {
            return;
        }
        match self.g.node(cond) {
            Node::Not(a) => self.learn(*a, !value),
            Node::And(a, b) if value => {
                let (a, b) = (*a, *b);
                self.learn(a, true);
                self.learn(b, true);
            }
            Node::Or(a, b) if !value => {
                let (a, b) = (*a, *b);
                self.learn(a, false);
                self.learn(b, false);
            }
            _ => {}
        }
    }

    /// Runs `f` with `cond` known to be `value`, as inside that arm of a branch on it.
    fn in_arm<T>(&mut self, cond: Id, value: bool, f: impl FnOnce(&mut Self) -> T) -> T {
        let facts = self.facts.clone();
        self.learn(cond, value);
        let out = f(self);
        self.facts = facts;
        out
    }

    /// The node that `id` stands for where the code being emitted runs: the output of a branch
    /// that an enclosing arm decides is that of the arm that runs, and `&` (`|`) with an
    /// operand known to be true (false) is its other operand. A node bound by name stays.
    fn resolve(&self, mut id: Id) -> Id {
        while !self.names.contains_key(&id) {
            id = match self.g.node(id) {
                Node::Proj(b, i) => match (self.g.node(*b), self.known_branch(*b)) {
                    (Node::Branch { then, .. }, Some(true)) => then[*i as usize],
                    (Node::Branch { els, .. }, Some(false)) => els[*i as usize],
                    _ => return id,
                },
                Node::And(a, b) | Node::Or(a, b) => {
                    let neutral = matches!(self.g.node(id), Node::And(..));
                    if self.known(*a) == Some(neutral) {
                        *b
                    } else if self.known(*b) == Some(neutral) {
                        *a
                    } else {
                        return id;
                    }
                }
                _ => return id,
            };
        }
        id
    }

    /// The value of the condition of branch `b`, if an enclosing arm decides it.
    fn known_branch(&self, b: Id) -> Option<bool> {
        match self.g.node(b) {
            Node::Branch { cond, .. } => self.known(*cond),
            _ => None,
        }
    }

    /// The nodes the emitted code of `id` reads, each as it stands here (`resolve`): none for
    /// a condition an enclosing arm decides (written as `true` or `false`), x and the bounds
    /// for a range tested on the bits (`open_range`), else the node's eager operands.
    fn reads(&self, id: Id) -> Vec<Id> {
        let node = self.g.node(id);
        if !node.is_leaf() && self.known(id).is_some() {
            return Vec::new();
        }
        let operands = match self.open_range(id) {
            Some((x, lo, hi)) => vec![x, lo, hi],
            None => node.eager_operands(),
        };
        operands.into_iter().map(|o| self.resolve(o)).collect()
    }

    /// The nodes that the code computing `roots` reads where it runs now, as it will be
    /// emitted: the region's nodes (`region_nodes`), the nodes of the enclosing regions
    /// (`outer`) that they read, and the same for the arms of its branches, each arm with what
    /// its branch's condition tells there and inside the region, whose nodes it then reads.
    fn reached(&mut self, roots: &[Id], outer: &[&FastMap<Id, usize>]) -> BTreeSet<Id> {
        let (nodes, order) = self.region_nodes(roots, outer);
        let is_outer = |id: &Id| outer.iter().any(|m| m.contains_key(id));
        let mut out: BTreeSet<Id> = roots
            .iter()
            .map(|&r| self.resolve(r))
            .filter(|r| is_outer(r))
            .collect();
        for &id in &order {
            out.insert(id);
            out.extend(self.reads(id).into_iter().filter(|o| is_outer(o)));
        }
        let mut inner = outer.to_vec();
        inner.push(&nodes);
        for &id in &order {
            if let Node::Branch {
                cond, then, els, ..
            } = self.g.node(id).clone()
            {
                out.extend(self.in_arm(cond, true, |em| em.reached(&then, &inner)));
                out.extend(self.in_arm(cond, false, |em| em.reached(&els, &inner)));
            }
        }
        out
    }

    /// The value of `cond` where the code being emitted runs, if an enclosing arm decides it.
    fn known(&self, cond: Id) -> Option<bool> {
        self.known_within(cond, 8)
    }

    /// `known`, looking through at most `depth` negations, `&` and `|` (so that its time stays
    /// bounded where they share operands).
    fn known_within(&self, cond: Id, depth: u32) -> Option<bool> {
        if let Some(v) = self.facts.get(&cond) {
            return Some(*v);
        }
        if let Node::BoolConst(v) = self.g.node(cond) {
            return Some(*v);
        }
        // A comparison of constants whose values the generator knows in this scalar type, such
        // as `eps() > 1e-10`: the graph, shared by both types, keeps it, and each type's code
        // takes its own arm (a formula chosen by type).
        if let Node::Cmp(op, a, b) = self.g.node(cond) {
            if let (Some(x), Some(y)) = (self.constant_value(*a), self.constant_value(*b)) {
                return Some(op.apply(x, y));
            }
        }
        // `!`, `&` and `|` are looked through with no facts too: their operands may be
        // comparisons decided by type (`!single_precision()`, `single_precision() && x > 0`).
        if depth == 0 {
            return None;
        }
        let known = |a: Id| self.known_within(a, depth - 1);
        match self.g.node(cond) {
            Node::Not(a) => known(*a).map(|v| !v),
            // `&` is false if either side is, true if both are; `|` the other way round.
            Node::And(a, b) | Node::Or(a, b) => {
                let absorbing = matches!(self.g.node(cond), Node::Or(..));
                let (x, y) = (known(*a), known(*b));
                if x == Some(absorbing) || y == Some(absorbing) {
                    Some(absorbing)
                } else {
                    x.zip(y).map(|_| !absorbing)
                }
            }
            _ => None,
        }
    }

    /// The cold arm `body` (computing `outputs`) as a function of its own, `#[cold]` and never
    /// inlined, and its call: the compiler then keeps the arm out of the hot path, and a loop
    /// over the enclosing function is not vectorized with both arms computed for every element
    /// (which cost normalize's 1,000,000-element loop twice the time of the plain calls). Its
    /// parameters are the names bound before the branch that the arm reads and the components
    /// of parameters it reads (`inputs`), in name order.
    fn outline(
        &mut self,
        outputs: &[Id],
        stmts: Vec<syn::Stmt>,
        value: Expr,
        outer: &FastMap<Id, Ident>,
        inputs: &BTreeSet<(u16, u16)>,
    ) -> (syn::Stmt, Expr) {
        let float = self.scalar.ident();
        let mut known: FastMap<String, TokenStream> = FastMap::default();
        for (id, name) in outer {
            let ty = if self.is_bool(*id) {
                quote! { bool }
            } else {
                quote! { #float }
            };
            known.insert(name.to_string(), ty);
        }
        // The names bound before are the generator's own (`t0`, ..), which no spec name takes,
        // so that an identifier of the body with such a name is a read of it.
        let mut used: BTreeSet<String> = BTreeSet::new();
        let body = quote! { #(#stmts)* #value };
        collect_idents(&body, &mut |i| {
            let n = i.to_string();
            if known.contains_key(&n) {
                used.insert(n);
            }
        });
        for component in inputs {
            if let Some(name) = self.inputs.get(component) {
                used.insert(name.to_string());
                known.insert(name.to_string(), quote! { #float });
            }
        }
        let params: Vec<TokenStream> = used
            .iter()
            .map(|n| {
                let (i, t) = (ident(n), &known[n]);
                quote! { #i: #t }
            })
            .collect();
        let args: Vec<Expr> = used.iter().map(|n| ast::var(&ident(n))).collect();
        let types: Vec<TokenStream> = outputs
            .iter()
            .map(|o| {
                if self.is_bool(*o) {
                    quote! { bool }
                } else {
                    quote! { #float }
                }
            })
            .collect();
        let ret = if types.len() == 1 {
            types[0].clone()
        } else {
            quote! { (#(#types),*) }
        };
        let name = format_ident!("cold{}", self.cold_count);
        self.cold_count += 1;
        let item = ast::item_fn(
            Vec::new(),
            quote! {
                #[cold]
                #[inline(never)]
                #[allow(clippy::too_many_arguments)]
                fn #name(#(#params),*) -> #ret {}
            },
            ast::block(stmts, value).stmts,
        );
        (syn::Stmt::Item(item), ast::call(ast::var(&name), args))
    }

    /// Whether a node is a Bool (a comparison, a logical operation, a Bool constant or such a
    /// branch output) rather than a number.
    fn is_bool(&self, id: Id) -> bool {
        match self.g.node(id) {
            Node::BoolConst(_)
            | Node::Cmp(..)
            | Node::And(..)
            | Node::Or(..)
            | Node::Not(_)
            | Node::IsFinite(_) => true,
            Node::Proj(b, i) => match self.g.node(*b) {
                Node::Branch { then, .. } => self.is_bool(then[*i as usize]),
                _ => false,
            },
            _ => false,
        }
    }

    /// The branches that both arms of branch `b` reach through any operand, whatever the
    /// conditions and the regions (`shared_below`).
    fn shared_below(&mut self, b: Id) -> Rc<[Id]> {
        if let Some(v) = self.shared_below.get(&b) {
            return v.clone();
        }
        let v: Rc<[Id]> = match self.g.node(b) {
            Node::Branch { then, els, .. } => {
                let a = self.branches_reached(then);
                let e = self.branches_reached(els);
                a.intersection(&e).copied().collect()
            }
            _ => Rc::from(Vec::new()),
        };
        self.shared_below.insert(b, v.clone());
        v
    }

    /// Branches that the code computing `roots` reads where it runs now, at any depth: each
    /// node taken with what it reads (`reads`: a decided branch is its arm's value, a decided
    /// condition reads nothing), and the arms of the branches found each with what its
    /// condition tells, short of names bound and of the nodes of `region` and of the enclosing
    /// regions (`outer`). Each node is taken once, in the first arm it is found in, where it
    /// may read less than it does where it is emitted (which is that arm or a region around
    /// it, where less is known): so every branch found is read, though not every branch read
    /// is found, and the walk stays linear in the graph.
    fn branches_read(
        &mut self,
        roots: &[Id],
        region: &FastMap<Id, usize>,
        outer: &[&FastMap<Id, usize>],
    ) -> BTreeSet<Id> {
        let mut seen: FastSet<Id> = FastSet::default();
        let mut out = BTreeSet::new();
        self.branches_read_into(roots, region, outer, &mut seen, &mut out);
        out
    }

    fn branches_read_into(
        &mut self,
        roots: &[Id],
        region: &FastMap<Id, usize>,
        outer: &[&FastMap<Id, usize>],
        seen: &mut FastSet<Id>,
        out: &mut BTreeSet<Id>,
    ) {
        let mut found: Vec<Id> = Vec::new();
        let mut stack: Vec<Id> = roots.iter().map(|&r| self.resolve(r)).collect();
        while let Some(id) = stack.pop() {
            if self.stops(id, region, outer) || !seen.insert(id) {
                continue;
            }
            if matches!(self.g.node(id), Node::Branch { .. }) {
                out.insert(id);
                found.push(id);
            }
            stack.extend(self.reads(id));
        }
        for b in found {
            if let Node::Branch {
                cond, then, els, ..
            } = self.g.node(b).clone()
            {
                self.in_arm(cond, true, |em| {
                    em.branches_read_into(&then, region, outer, seen, out)
                });
                self.in_arm(cond, false, |em| {
                    em.branches_read_into(&els, region, outer, seen, out)
                });
            }
        }
    }

    /// The branches reached from `roots` through any operand and arm.
    fn branches_reached(&self, roots: &[Id]) -> BTreeSet<Id> {
        let mut seen: FastSet<Id> = FastSet::default();
        let mut out = BTreeSet::new();
        let mut stack: Vec<Id> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if !seen.insert(id) {
                continue;
            }
            let node = self.g.node(id);
            if matches!(node, Node::Branch { .. }) {
                out.insert(id);
            }
            stack.extend(node.all_operands());
        }
        out
    }

    /// Whether a walk of a region stops at `id`: a name bound, or a node of the region
    /// (`region`) or of those enclosing it (`outer`).
    fn stops(&self, id: Id, region: &FastMap<Id, usize>, outer: &[&FastMap<Id, usize>]) -> bool {
        self.bound(id) || region.contains_key(&id) || outer.iter().any(|m| m.contains_key(&id))
    }

    /// The nodes computed whenever `roots` are: reachable through eager operands, not bound
    /// and not in `region` already.
    fn eager_reach(
        &self,
        roots: &[Id],
        region: &FastMap<Id, usize>,
        outer: &[&FastMap<Id, usize>],
    ) -> BTreeSet<Id> {
        let mut seen = BTreeSet::new();
        let mut stack: Vec<Id> = roots.iter().map(|&r| self.resolve(r)).collect();
        while let Some(id) = stack.pop() {
            if self.stops(id, region, outer) || !seen.insert(id) {
                continue;
            }
            stack.extend(self.reads(id));
        }
        seen
    }

    /// The number of library calls on the longest path to `id` within the region `in_s`
    /// (nodes bound before it count 0); a branch whose arms call one counts as a call. Its
    /// operands' levels are in `levels` (the region's topological order). Whether `id` itself
    /// calls (`calls_itself`).
    fn level(
        &self,
        id: Id,
        in_s: &FastMap<Id, usize>,
        extra: &FastMap<Id, Vec<Id>>,
        levels: &mut FastMap<Id, u32>,
    ) -> bool {
        let below = self
            .scheduled_operands(id, extra)
            .iter()
            .filter_map(|o| levels.get(o))
            .max()
            .copied()
            .unwrap_or(0);
        let calls = self.calls_itself(id, in_s);
        levels.insert(id, below + u32::from(calls));
        calls
    }

    /// Whether `id` is a library call, or a branch whose arms call one (outside `in_s`).
    fn calls_itself(&self, id: Id, in_s: &FastMap<Id, usize>) -> bool {
        match self.g.node(id) {
            Node::Call(f, _) => is_library_call(*f),
            Node::Branch { then, els, .. } => {
                let mut arms = then.clone();
                arms.extend(els);
                self.calls_within(&arms, in_s)
            }
            _ => false,
        }
    }

    /// What must be computed before `id` in its region: its eager operands, and for a branch
    /// the region's nodes its arms read (`extra`).
    fn scheduled_operands(&self, id: Id, extra: &FastMap<Id, Vec<Id>>) -> Vec<Id> {
        let mut operands = self.reads(id);
        operands.extend(extra.get(&id).into_iter().flatten());
        operands
    }

    /// Whether computing `roots` (outside the region `in_s` and the names bound) calls a
    /// library function.
    fn calls_within(&self, roots: &[Id], in_s: &FastMap<Id, usize>) -> bool {
        let mut seen = BTreeSet::new();
        let mut stack: Vec<Id> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if self.bound(id) || in_s.contains_key(&id) || !seen.insert(id) {
                continue;
            }
            let node = self.g.node(id);
            if matches!(node, Node::Call(f, _) if is_library_call(*f)) {
                return true;
            }
            stack.extend(node.all_operands());
        }
        false
    }

    fn topo(
        &self,
        id: Id,
        in_s: &FastMap<Id, usize>,
        extra: &FastMap<Id, Vec<Id>>,
        done: &mut BTreeSet<Id>,
        out: &mut Vec<Id>,
    ) {
        if !in_s.contains_key(&id) || done.contains(&id) {
            return;
        }
        done.insert(id);
        for o in self.reads(id) {
            self.topo(o, in_s, extra, done, out);
        }
        if let Some(deps) = extra.get(&id) {
            for &d in deps {
                self.topo(d, in_s, extra, done, out);
            }
        }
        out.push(id);
    }

    fn wrap(&self, (t, p): (Expr, u8), need: u8) -> Expr {
        if p < need {
            ast::paren(t)
        } else {
            t
        }
    }

    fn literal(&self, r: Rational) -> (Expr, u8) {
        let (neg, written) = written(r, self.scalar);
        let (body, prec) = match written {
            Written::Decimal(d) => (ast::float(&d), ATOM),
            Written::Std(name, _) => (
                ast::path(&["core", self.scalar.name(), "consts", name]),
                ATOM,
            ),
            Written::Quotient(n, d) => (
                ast::binary(
                    ast::float(&n),
                    BinOp::Div(Default::default()),
                    ast::float(&d),
                ),
                MUL,
            ),
        };
        if neg {
            let inner = self.wrap((body, prec), UNARY);
            (ast::unary(UnOp::Neg(Default::default()), inner), UNARY)
        } else {
            (body, prec)
        }
    }

    /// Whether a node depends on no input: the compiler folds it, so it costs no operation.
    fn is_constant(&self, id: Id) -> bool {
        self.constants.constant[id.0 as usize]
    }

    /// The value of a constant node in the scalar type (`Constants`), if it has one here.
    fn constant_value(&self, id: Id) -> Option<f64> {
        self.constants.value[id.0 as usize]
    }

    /// `x > lo && x < hi` (either comparison written either way round, in either order) for a
    /// non-constant x and constants 0 <= lo < hi < ∞ of the scalar type: `(x, lo, hi)`.
    ///
    /// For such bounds the test is one unsigned comparison of the bits (`bits_in_range`), where
    /// two float comparisons take two comparisons and two jumps. Non-negative floats order as
    /// their bits do, and every other x (negative, -0, NaN of either sign) has bits outside the
    /// range: at least 0x8000_0000 (sign set) or above those of ∞. In the loop of a million
    /// `normalize` calls that is 3-4% (interleaved, BENCHMARKS.md, 34). The bounds are taken
    /// at the values the code computes (`Constants`): lo is +0 or positive, hi finite and at
    /// least two floats above lo (so that hi's bits less lo's, less one, is at least 1, and no
    /// subtraction of the test wraps).
    fn open_range(&self, id: Id) -> Option<(Id, Id, Id)> {
        let Node::And(a, b) = self.g.node(id) else {
            return None;
        };
        // A comparison of x with a constant as (x, bound, is a lower bound).
        let bound = |c: Id| -> Option<(Id, Id, bool)> {
            let (op, l, r) = match self.g.node(c) {
                Node::Cmp(op, l, r) => (*op, *l, *r),
                _ => return None,
            };
            match (op, self.is_constant(l), self.is_constant(r)) {
                (CmpOp::Gt, false, true) => Some((l, r, true)),
                (CmpOp::Lt, true, false) => Some((r, l, true)),
                (CmpOp::Lt, false, true) => Some((l, r, false)),
                (CmpOp::Gt, true, false) => Some((r, l, false)),
                _ => None,
            }
        };
        let ((x1, b1, low1), (x2, b2, low2)) = (bound(*a)?, bound(*b)?);
        if x1 != x2 || low1 == low2 {
            return None;
        }
        let (lo, hi) = if low1 { (b1, b2) } else { (b2, b1) };
        let (l, h) = (self.constant_value(lo)?, self.constant_value(hi)?);
        let bits = |v: f64| match self.scalar {
            Scalar::F32 => u64::from((v as f32).to_bits()),
            Scalar::F64 => v.to_bits(),
        };
        let non_negative = |v: f64| v.is_finite() && v.is_sign_positive();
        let apart = bits(h).checked_sub(bits(l)).is_some_and(|d| d >= 2);
        (non_negative(l) && non_negative(h) && apart).then_some((x1, lo, hi))
    }

    /// The comparisons an open-range test counts, as `&` of its two comparisons would: its
    /// own, and each comparison's not bound already.
    fn comparisons_of_range(&self, id: Id) -> usize {
        let Node::And(a, b) = self.g.node(id) else {
            return 0;
        };
        1 + usize::from(!self.bound(*a)) + usize::from(!self.bound(*b))
    }

    /// The open-range test `(x, lo, hi)` (`open_range`) on the bits: x's bits minus lo's, less
    /// one, below hi's minus lo's, less one, as unsigned integers (wrapping below lo); `inside`
    /// false gives its negation.
    fn bits_in_range(
        &mut self,
        (x, lo, hi): (Id, Id, Id),
        inside: bool,
        ops: &mut OpCount,
    ) -> Expr {
        // `f32::to_bits(..)`, not `.to_bits()`: a bound written as a literal has no type of
        // its own.
        let ty = self.scalar.name();
        let to_bits = |e: Expr| ast::call(ast::path(&[ty, "to_bits"]), vec![e]);
        let x = self.render(x, ops).0;
        let lo = self.render(lo, ops).0;
        let hi = self.render(hi, ops).0;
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

    /// `x.name()` for a float method of no arguments; `f64::name(x)` where x's type is not
    /// written (`untyped`), which the method form leaves ambiguous.
    fn float_method(&mut self, a: Id, name: &str, ops: &mut OpCount) -> Expr {
        let untyped = self.untyped(self.resolve(a), 16);
        let x = self.render(a, ops);
        if untyped {
            ast::call(ast::path(&[self.scalar.name(), name]), vec![x.0])
        } else {
            ast::method(self.wrap(x, ATOM), name, Vec::new())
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

    fn render(&mut self, id: Id, ops: &mut OpCount) -> (Expr, u8) {
        let id = self.resolve(id);
        if let Some(name) = self.names.get(&id) {
            return (ast::var(name), ATOM);
        }
        if let Some(v) = self.known(id).filter(|_| !self.g.node(id).is_leaf()) {
            return (ast::boolean(v), ATOM);
        }
        if self.is_constant(id) && !self.g.node(id).is_leaf() {
            let mut uncounted = OpCount::default();
            let mut saved = std::mem::take(&mut self.funcs);
            let out = self.render_node(id, &mut uncounted);
            saved.append(&mut self.funcs);
            self.funcs = saved;
            return out;
        }
        self.render_node(id, ops)
    }

    fn render_node(&mut self, id: Id, ops: &mut OpCount) -> (Expr, u8) {
        if let Some(range) = self.open_range(id) {
            ops.cmp += self.comparisons_of_range(id);
            return (self.bits_in_range(range, true, ops), CMP);
        }
        let node = self.g.node(id).clone();
        let ty = self.scalar.name();
        match node {
            Node::Const(r) => self.literal(r),
            Node::TypeConst(c) => (ast::path(&[ty, c.rust_const()]), ATOM),
            Node::BoolConst(b) => (ast::boolean(b), ATOM),
            Node::Input { param, index } => match self.inputs.get(&(param, index)) {
                Some(n) => {
                    self.inputs_read.insert((param, index));
                    (ast::var(n), ATOM)
                }
                None => (ast::path(&[ty, "NAN"]), ATOM),
            },
            Node::Neg(a) => {
                ops.neg += 1;
                let x = self.render(a, ops);
                let x = self.wrap(x, UNARY);
                (ast::unary(UnOp::Neg(Default::default()), x), UNARY)
            }
            Node::Not(a) => {
                ops.cmp += 1;
                let a = self.resolve(a);
                if !self.bound(a) {
                    if let Some(range) = self.open_range(a) {
                        ops.cmp += self.comparisons_of_range(a);
                        return (self.bits_in_range(range, false, ops), CMP);
                    }
                }
                self.negated_comparison |= matches!(self.g.node(a), Node::Cmp(..));
                let x = self.render(a, ops);
                let x = self.wrap(x, UNARY);
                (ast::unary(UnOp::Not(Default::default()), x), UNARY)
            }
            Node::IsFinite(a) => {
                ops.cmp += 1;
                (self.float_method(a, "is_finite", ops), ATOM)
            }
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                let (prec, op) = match node {
                    Node::Add(..) => {
                        ops.add += 1;
                        (ADD, BinOp::Add(Default::default()))
                    }
                    Node::Sub(..) => {
                        ops.add += 1;
                        (ADD, BinOp::Sub(Default::default()))
                    }
                    Node::Mul(..) => {
                        ops.mul += 1;
                        (MUL, BinOp::Mul(Default::default()))
                    }
                    _ => {
                        ops.div += 1;
                        (MUL, BinOp::Div(Default::default()))
                    }
                };
                let x = self.render(a, ops);
                let x = self.wrap(x, prec);
                let y = self.render(b, ops);
                let y = self.wrap(y, prec + 1);
                (ast::binary(x, op, y), prec)
            }
            // x == x and x != x, the tests for a number and for NaN, as `is_nan`.
            Node::Cmp(op @ (CmpOp::Eq | CmpOp::Ne), a, b) if a == b => {
                ops.cmp += 1;
                let is_nan = self.float_method(a, "is_nan", ops);
                if op == CmpOp::Eq {
                    (ast::unary(UnOp::Not(Default::default()), is_nan), UNARY)
                } else {
                    (is_nan, ATOM)
                }
            }
            Node::Cmp(op, a, b) => {
                ops.cmp += 1;
                let x = self.render(a, ops);
                let x = self.wrap(x, ADD);
                let y = self.render(b, ops);
                let y = self.wrap(y, ADD);
                let o = match op {
                    CmpOp::Lt => BinOp::Lt(Default::default()),
                    CmpOp::Le => BinOp::Le(Default::default()),
                    CmpOp::Gt => BinOp::Gt(Default::default()),
                    CmpOp::Ge => BinOp::Ge(Default::default()),
                    CmpOp::Eq => BinOp::Eq(Default::default()),
                    CmpOp::Ne => BinOp::Ne(Default::default()),
                };
                (ast::binary(x, o, y), CMP)
            }
            // `&` and `|`, not `&&` and `||`: both sides are comparisons without side effects,
            // and a short-circuit is a branch, which splits the code into blocks: the compiler
            // then fuses sin(x) and cos(x) into `sincos` only where both fall in one block, and
            // it cannot turn the branch into a selection of values (measured in slerp).
            // (An operand an enclosing arm decides to be true in `&`, false in `|`, leaves the
            // other one: `resolve`.)
            Node::And(a, b) | Node::Or(a, b) => {
                ops.cmp += 1;
                let (prec, op) = if matches!(node, Node::And(..)) {
                    (AND, BinOp::BitAnd(Default::default()))
                } else {
                    (OR, BinOp::BitOr(Default::default()))
                };
                // `&` and `|` bind more tightly than comparisons: parenthesize those.
                let x = self.render(a, ops);
                let x = self.wrap(x, ADD);
                let y = self.render(b, ops);
                let y = self.wrap(y, ADD);
                (ast::binary(x, op, y), prec)
            }
            Node::Call(f, args) => {
                ops.call += 1;
                self.funcs.insert(f);
                let xs: Vec<Expr> = args.iter().map(|a| self.render(*a, ops).0).collect();
                (ast::call(ast::path(&["math", f.name()]), xs), ATOM)
            }
            // Branches and their outputs are always bound before use.
            Node::Branch { .. } | Node::Proj(..) => (ast::path(&[ty, "NAN"]), ATOM),
        }
    }
}
