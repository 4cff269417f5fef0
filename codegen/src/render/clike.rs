//! C and WGSL code of a plan ([`crate::plan::Plan`]): the same statements, in the same order,
//! with the same operations as the Rust code, printed as text for a language with C's
//! expressions. A [`Dialect`] says how each language declares values, names its types and
//! writes constants, calls and bit tests; the rest is shared.
//!
//! The out-of-line arm of an `unlikely` branch is written in place: neither language has
//! nested functions, and the arm's operations and their order are the same either way.

use std::collections::BTreeMap;
use std::fmt::Write;

use quatspec_core::model::{CmpOp, Func, Type, TypeConst};

use crate::plan::{Arith, Logic, Name, PExpr, PStmt, Plan, Region, Unpack, ValType, Written};
use crate::Scalar;

use super::prec::{ADD, AND, ATOM, CMP, MUL, OR, UNARY};

/// The target language of a printer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dialect {
    /// C99 (and C++): `const double t0 = ..;`, math.h's functions, bits through a union.
    C,
    /// WGSL: `let t0: f32 = ..;`, its built-in functions, `bitcast<u32>`.
    Wgsl,
}

/// The name of the C helper that reads a float's bits (defined in the header, after the
/// file's prefix).
pub const C_BITS: &str = "bits";

/// The name of the f32 arc cosine kernel of the C header (after the file's prefix).
pub const C_ACOS_F32: &str = "acos_f32";

/// The names of the WGSL file's arc cosine, exponential and atan2 kernels (after the file's
/// prefix): WGSL lets a GPU's built-ins be far less accurate (atan2 to 4096 ulp), so the file
/// has its own.
pub const WGSL_KERNELS: [(Func, &str); 3] = [
    (Func::Acos, "f32_acos"),
    (Func::Exp, "f32_exp"),
    (Func::Atan2, "f32_atan2"),
];

/// A plan's body as statements of `dialect`, ending in the values of its outputs.
pub struct Body {
    /// The statements, one a line, indented by four spaces.
    pub lines: Vec<String>,
    /// The output values, in order.
    pub values: Vec<String>,
}

/// The body of `plan` in `dialect`, for `scalar`; `prefix` names the C helpers it calls.
pub fn body(plan: &Plan, dialect: Dialect, scalar: Scalar, prefix: &str) -> Body {
    let mut p = Printer {
        dialect,
        scalar,
        prefix: prefix.to_string(),
        types: BTreeMap::new(),
        lines: Vec::new(),
        depth: 1,
    };
    p.unpack(plan);
    p.collect_types(&plan.body);
    for s in &plan.body.stmts {
        p.stmt(s);
    }
    let values = plan.body.values.iter().map(|v| p.expr(v).0).collect();
    Body {
        lines: p.lines,
        values,
    }
}

/// The C type of a scalar value.
pub fn c_float(scalar: Scalar) -> &'static str {
    match scalar {
        Scalar::F64 => "double",
        Scalar::F32 => "float",
    }
}

/// How many components a value of type `ty` has, and its rows (for a matrix).
pub fn shape(ty: Type) -> (usize, Option<usize>) {
    match ty {
        Type::Scalar | Type::Bool => (1, None),
        Type::Vec3 | Type::Row3 => (3, None),
        Type::Quat => (4, None),
        Type::Mat3 => (9, Some(3)),
        Type::Mat4 => (16, Some(4)),
    }
}

struct Printer {
    dialect: Dialect,
    scalar: Scalar,
    prefix: String,
    /// The type of each name the plan binds or reads.
    types: BTreeMap<Name, ValType>,
    lines: Vec<String>,
    depth: usize,
}

impl Printer {
    fn line(&mut self, text: String) {
        self.lines
            .push(format!("{}{text}", "    ".repeat(self.depth)));
    }

    fn float(&self) -> &'static str {
        match self.dialect {
            Dialect::C => c_float(self.scalar),
            Dialect::Wgsl => "f32",
        }
    }

    fn type_name(&self, t: ValType) -> &'static str {
        match (t, self.dialect) {
            (ValType::Float, _) => self.float(),
            (ValType::Bool, Dialect::C) => "int",
            (ValType::Bool, Dialect::Wgsl) => "bool",
        }
    }

    /// `const double q_s = q[0];` for each component read (WGSL: `let q_s: f32 = q.x;`), and
    /// `(void)q;` (WGSL: `_ = q;`) for a parameter nothing reads.
    fn unpack(&mut self, plan: &Plan) {
        for u in &plan.unpack {
            match u {
                Unpack::Discard(p) => match self.dialect {
                    Dialect::C => self.line(format!("(void){p};")),
                    Dialect::Wgsl => self.line(format!("_ = {p};")),
                },
                Unpack::Components { param, ty, names } => {
                    let rows = shape(*ty).1;
                    for (i, n) in names.iter().enumerate() {
                        let Some(n) = n else { continue };
                        self.types.insert(n.clone(), ValType::Float);
                        let at = self.component(param, *ty, i, rows);
                        self.declare_const(n, ValType::Float, &at);
                    }
                }
            }
        }
    }

    /// Component `i` (row-major for a matrix) of the parameter `param` of type `ty`.
    fn component(&self, param: &str, ty: Type, i: usize, rows: Option<usize>) -> String {
        match (self.dialect, rows) {
            (Dialect::C, None) => format!("{param}[{i}]"),
            (Dialect::C, Some(n)) => format!("{param}[{}][{}]", i / n, i % n),
            // WGSL's matrices are column-major: row r, column c is m[c][r].
            (Dialect::Wgsl, Some(n)) => format!("{param}[{}][{}]", i % n, i / n),
            (Dialect::Wgsl, None) if matches!(ty, Type::Quat | Type::Vec3 | Type::Row3) => {
                format!("{param}.{}", ["x", "y", "z", "w"][i])
            }
            (Dialect::Wgsl, None) => format!("{param}[{i}]"),
        }
    }

    fn declare_const(&mut self, name: &str, t: ValType, value: &str) {
        let ty = self.type_name(t);
        match self.dialect {
            Dialect::C => self.line(format!("const {ty} {name} = {value};")),
            Dialect::Wgsl => self.line(format!("let {name}: {ty} = {value};")),
        }
    }

    /// The types of the names bound in `r` and the regions inside it, in order.
    fn collect_types(&mut self, r: &Region) {
        for s in &r.stmts {
            match s {
                PStmt::Let { name, value } => {
                    let t = self.type_of(value);
                    self.types.insert(name.clone(), t);
                }
                PStmt::Branch(b) => {
                    self.collect_types(&b.then);
                    self.collect_types(&b.els);
                    for (n, v) in b.names.iter().zip(&b.then.values) {
                        if let Some(n) = n {
                            let t = self.type_of(v);
                            self.types.insert(n.clone(), t);
                        }
                    }
                }
            }
        }
    }

    fn type_of(&self, e: &PExpr) -> ValType {
        match e {
            PExpr::Var(n) => self.types.get(n).copied().unwrap_or(ValType::Float),
            PExpr::Bool(_)
            | PExpr::Not { .. }
            | PExpr::Cmp(..)
            | PExpr::Logic(..)
            | PExpr::IsFinite { .. }
            | PExpr::IsNan { .. }
            | PExpr::InRange { .. } => ValType::Bool,
            PExpr::Folded(x) => self.type_of(x),
            _ => ValType::Float,
        }
    }

    fn stmt(&mut self, s: &PStmt) {
        match s {
            PStmt::Let { name, value } => {
                let t = self.type_of(value);
                let v = self.expr(value).0;
                self.declare_const(name, t, &v);
            }
            PStmt::Branch(b) => {
                for n in b.names.iter().flatten() {
                    let t = self.types.get(n).copied().unwrap_or(ValType::Float);
                    let ty = self.type_name(t);
                    match self.dialect {
                        Dialect::C => self.line(format!("{ty} {n};")),
                        Dialect::Wgsl => self.line(format!("var {n}: {ty};")),
                    }
                }
                let cond = self.expr(&b.cond).0;
                match self.dialect {
                    Dialect::C => self.line(format!("if ({cond}) {{")),
                    Dialect::Wgsl => self.line(format!("if {cond} {{")),
                }
                self.arm(&b.names, &b.then);
                self.line("} else {".to_string());
                self.arm(&b.names, &b.els);
                self.line("}".to_string());
            }
        }
    }

    /// An arm of a branch: its statements, then its values assigned to the branch's names.
    fn arm(&mut self, names: &[Option<Name>], r: &Region) {
        self.depth += 1;
        for s in &r.stmts {
            self.stmt(s);
        }
        for (n, v) in names.iter().zip(&r.values) {
            if let Some(n) = n {
                let v = self.expr(v).0;
                self.line(format!("{n} = {v};"));
            }
        }
        self.depth -= 1;
    }

    fn wrap(&self, e: &PExpr, need: u8) -> String {
        let (t, p) = self.expr(e);
        if p < need {
            format!("({t})")
        } else {
            t
        }
    }

    /// The expression `e` and its precedence.
    fn expr(&self, e: &PExpr) -> (String, u8) {
        match e {
            PExpr::Var(n) | PExpr::Input { name: n, .. } => (n.to_string(), ATOM),
            PExpr::Lit { neg, written } => self.literal(*neg, written),
            PExpr::TypeConst(c) => (self.type_const(*c), ATOM),
            PExpr::Bool(b) => (
                match (self.dialect, b) {
                    (Dialect::C, true) => "1",
                    (Dialect::C, false) => "0",
                    (Dialect::Wgsl, true) => "true",
                    (Dialect::Wgsl, false) => "false",
                }
                .to_string(),
                ATOM,
            ),
            PExpr::Neg(x) => (format!("-{}", self.unary_operand(x)), UNARY),
            PExpr::Not { x, .. } => (format!("!{}", self.unary_operand(x)), UNARY),
            PExpr::IsFinite { x, .. } => (self.float_class(x, true), self.class_prec()),
            PExpr::IsNan { x, negated, .. } => {
                let nan = self.float_class(x, false);
                if *negated {
                    (format!("!({nan})"), UNARY)
                } else {
                    (nan, self.class_prec())
                }
            }
            PExpr::Arith(op, a, b) => {
                let (prec, op) = match op {
                    Arith::Add => (ADD, "+"),
                    Arith::Sub => (ADD, "-"),
                    Arith::Mul => (MUL, "*"),
                    Arith::Div => (MUL, "/"),
                };
                (
                    format!("{} {op} {}", self.wrap(a, prec), self.wrap(b, prec + 1)),
                    prec,
                )
            }
            PExpr::Cmp(op, a, b) => {
                let o = match op {
                    CmpOp::Lt => "<",
                    CmpOp::Le => "<=",
                    CmpOp::Gt => ">",
                    CmpOp::Ge => ">=",
                    CmpOp::Eq => "==",
                    CmpOp::Ne => "!=",
                };
                (
                    format!("{} {o} {}", self.wrap(a, ADD), self.wrap(b, ADD)),
                    CMP,
                )
            }
            PExpr::Logic(op, a, b) => {
                let (prec, op) = match op {
                    Logic::And => (AND, "&"),
                    Logic::Or => (OR, "|"),
                };
                // Every operand in parentheses unless it is a name or a constant: C warns of a
                // comparison beside `&`, and WGSL requires them around a mixed `&` and `|`.
                (
                    format!("{} {op} {}", self.wrap(a, ATOM), self.wrap(b, ATOM)),
                    prec,
                )
            }
            PExpr::Call(f, args) => {
                let xs: Vec<String> = args.iter().map(|a| self.expr(a).0).collect();
                (format!("{}({})", self.func(*f), xs.join(", ")), ATOM)
            }
            PExpr::InRange {
                x, lo, hi, inside, ..
            } => (self.bits_in_range(x, lo, hi, *inside), CMP),
            PExpr::Folded(x) => self.expr(x),
        }
    }

    /// The operand of a unary operator: in parentheses unless it is an atom that does not
    /// itself start with `-` (`--x` would be a decrement).
    fn unary_operand(&self, x: &PExpr) -> String {
        let (t, p) = self.expr(x);
        if p < UNARY || t.starts_with('-') {
            format!("({t})")
        } else {
            t
        }
    }

    fn literal(&self, neg: bool, written: &Written) -> (String, u8) {
        let (body, prec) = match written {
            Written::Decimal(d) => (self.decimal(d), ATOM),
            Written::Std(_, v) => (self.value(*v), ATOM),
            Written::Quotient(n, d) => (format!("{} / {}", self.decimal(n), self.decimal(d)), MUL),
        };
        if neg {
            let inner = if prec < UNARY {
                format!("({body})")
            } else {
                body
            };
            (format!("-{inner}"), UNARY)
        } else {
            (body, prec)
        }
    }

    /// A decimal literal as the scalar type's (`0.5f` in f32).
    fn decimal(&self, d: &str) -> String {
        let mut s = d.replace('_', "");
        if !s.contains(['.', 'e', 'E']) {
            s.push_str(".0");
        }
        match self.scalar_suffix() {
            Some(f) => s + f,
            None => s,
        }
    }

    /// `f` for a float literal of f32, none for f64.
    fn scalar_suffix(&self) -> Option<&'static str> {
        match (self.dialect, self.scalar) {
            (Dialect::C, Scalar::F64) => None,
            _ => Some("f"),
        }
    }

    /// A constant of the standard library, as the shortest decimal of its value in the scalar
    /// type (the value Rust's `core::f32::consts` holds is that of the f64 rounded to f32).
    fn value(&self, v: f64) -> String {
        match (self.dialect, self.scalar) {
            (Dialect::C, Scalar::F64) => format!("{v:?}"),
            _ => format!("{:?}f", v as f32),
        }
    }

    /// ε and the least normal number as exact hexadecimal literals.
    fn type_const(&self, c: TypeConst) -> String {
        let f32_type = self.dialect == Dialect::Wgsl || self.scalar == Scalar::F32;
        match (c, f32_type) {
            (TypeConst::Eps, false) => "0x1p-52".into(),
            (TypeConst::MinPositive, false) => "0x1p-1022".into(),
            (TypeConst::Eps, true) => "0x1p-23f".into(),
            (TypeConst::MinPositive, true) => "0x1p-126f".into(),
        }
    }

    /// The name of the float function `f`: math.h's (`sqrt`, `sqrtf`; the f32 arc cosine is
    /// the header's kernel, as in Rust) or WGSL's built-in.
    fn func(&self, f: Func) -> String {
        match (self.dialect, self.scalar) {
            (Dialect::Wgsl, _) => match WGSL_KERNELS.iter().find(|(k, _)| *k == f) {
                Some((_, name)) => format!("{}{name}", self.prefix),
                // WGSL's built-ins have the spec's names, but for ln and powf.
                None => match f {
                    Func::Ln => "log".to_string(),
                    Func::Powf => "pow".to_string(),
                    _ => f.name().to_string(),
                },
            },
            (Dialect::C, Scalar::F32) if f == Func::Acos => format!("{}{C_ACOS_F32}", self.prefix),
            (Dialect::C, _) => crate::math::libm_name(f, self.scalar),
        }
    }

    /// The precedence of a float class test as written.
    fn class_prec(&self) -> u8 {
        match self.dialect {
            Dialect::C => ATOM,
            Dialect::Wgsl => CMP,
        }
    }

    /// Whether x is finite (`finite`) or NaN: C's `isfinite` and `isnan`; in WGSL, which has
    /// neither, the bits below the sign against those of infinity.
    fn float_class(&self, x: &PExpr, finite: bool) -> String {
        match self.dialect {
            Dialect::C => {
                let name = if finite { "isfinite" } else { "isnan" };
                format!("{name}({})", self.expr(x).0)
            }
            Dialect::Wgsl => {
                let op = if finite { "<" } else { ">" };
                format!(
                    "(bitcast<u32>({}) & 0x7fffffffu) {op} 0x7f800000u",
                    self.expr(x).0
                )
            }
        }
    }

    /// The open range lo < x < hi tested on the bits, as the Rust code does: x's bits minus
    /// lo's, less one, below hi's minus lo's, less one, unsigned (wrapping below lo).
    fn bits_in_range(&self, x: &PExpr, lo: &PExpr, hi: &PExpr, inside: bool) -> String {
        let bits = |e: &PExpr| match self.dialect {
            Dialect::C => format!("{}{C_BITS}({})", self.prefix, self.expr(e).0),
            Dialect::Wgsl => format!("bitcast<u32>({})", self.expr(e).0),
        };
        let (x, lo, hi) = (bits(x), bits(lo), bits(hi));
        let op = if inside { "<" } else { ">=" };
        format!("{x} - ({lo} + 1u) {op} {hi} - {lo} - 1u")
    }
}

/// The text of `lines` joined, each ending in a newline.
pub fn join(lines: &[String]) -> String {
    let mut out = String::new();
    for l in lines {
        let _ = writeln!(out, "{l}");
    }
    out
}
