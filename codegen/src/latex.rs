//! LaTeX rendering of the typed model, for the conventions document.
//!
//! Every formula comes from an entry's checked body ([`TExpr`]), rendered for one storage layout:
//!
//! - a quaternion `(s, v)` is a column in the layout's order: `(s; v)` in `sv`, `(v; s)` in `vs`;
//! - a block matrix `[[a, r], [c, M]]` is a `bmatrix` with its blocks in the layout's order
//!   (`vs`: `[[M, c], [r, a]]`); a zero vector literal is **0**, a scalar added to a matrix that is
//!   the number 1 is the identity **1**;
//! - calls of the entries `mul`, `conjugate`, `inverse`, `norm`, `norm_squared`, `dot`, `cross`,
//!   `exp`, `log`, `pow`, `to_rotation_matrix` and `omega_matrix` (with the signatures of the
//!   project's spec) take the table's notation: `a ⊗ b`, `q^*`, `q^{-1}`, `‖q‖`, `‖q‖²`, `a · b`,
//!   `a × b`, `exp(q)`, `log(q)`, `q^t`, **R**(q), **Ω**(ω); any other call is `name(..)`;
//! - built-ins: `skew(v)` is `[v×]`, `transpose(x)` is `x^⊤`, `norm(v)` is `‖v‖`, `abs(x)` is
//!   `|x|` (as `\lvert x \rvert`), `is_finite(x)` is `x ∈ ℝ`, `eps()` is `ε`;
//! - names: vectors bold (`\mathbf{v}`, `\boldsymbol{\omega}`), matrices bold capitals (`m` is
//!   **M**), greek names as greek letters, trailing digits as subscripts (`q1` is `q_1`), `x_dot`
//!   and a one-letter name followed by `d` (`sd`, `vd`) as a dotted letter, the table's unit axis
//!   `z`/`axis` as `\hat{\mathbf{z}}` and `angle` as `\theta` (each only where no other name of
//!   the entry renders the same); the parts of a quaternion `q`: `q.s` is `s`, `q.v` is **v**
//!   (`a.s` is `s_a`);
//! - `let` chains as the table writes them: the bindings, then the result; `let (s, v) = q` is
//!   `q = (s; v)` in the layout's order; a `let` inside an expression is `x with a = ..`;
//! - `if` is a `cases` environment, `else if` chains flattened.
//!
//! The output never contains `|`, so that it can stand in a Markdown table cell, and it is meant
//! for GitHub's inline math (the `` $`..`$ `` form, whose content Markdown leaves alone).

use std::collections::BTreeMap;

use quatspec_core::layout::Layout;
use quatspec_core::model::{
    Builtin, CmpOp, Field, Func, LetPat, Spec, TExpr, TKind, Type, TypeConst,
};
use quatspec_core::rational::Rational;

// Precedence levels of rendered expressions, loosest first.
const OR: u8 = 1;
const AND: u8 = 2;
const REL: u8 = 3;
const SUM: u8 = 4;
/// Binary products written with an operator: `×`, `·`, `⊗`.
const OPER: u8 = 5;
/// Juxtaposition: scalar multiples and matrix products.
const PROD: u8 = 6;
/// Postfix superscripts: `^\top`, `^*`, `^{-1}`, powers.
const POST: u8 = 7;
const ATOM: u8 = 8;

/// A rendered expression and what its context needs to know about it.
#[derive(Clone, Debug)]
struct R {
    s: String,
    prec: u8,
    /// The text starts with a minus sign.
    neg: bool,
}

impl R {
    fn new(s: String, prec: u8) -> R {
        R {
            s,
            prec,
            neg: false,
        }
    }

    fn atom(s: String) -> R {
        R::new(s, ATOM)
    }
}

/// `(x)`, sized with `\left( \right)` when the content is tall.
fn paren_text(s: &str) -> String {
    if is_tall(s) {
        format!("\\left({s}\\right)")
    } else {
        format!("({s})")
    }
}

fn is_tall(s: &str) -> bool {
    s.contains("\\frac") || s.contains("\\begin") || s.contains("\\sqrt")
}

fn paren(r: R) -> R {
    R::atom(paren_text(&r.s))
}

/// `r` at precedence `p` or tighter, with parentheses if needed; `neg_ok` allows a leading minus.
fn at(r: R, p: u8, neg_ok: bool) -> String {
    if r.prec < p || (r.neg && !neg_ok) {
        paren(r).s
    } else {
        r.s
    }
}

/// `r` as the base of a superscript: an atom, else in parentheses (`(q^*)^{-1}`).
fn base(r: R) -> String {
    if r.prec < ATOM || r.neg {
        paren(r).s
    } else {
        r.s
    }
}

fn escape(name: &str) -> String {
    name.replace('_', "\\_")
}

const GREEK: [&str; 24] = [
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "omicron", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi",
    "psi", "omega",
];

/// The letter of a name: a single letter, a greek letter, or a word in `\mathit`/`\mathbf`.
#[derive(Clone, Debug, PartialEq)]
enum Core {
    Letter(char),
    Greek(&'static str),
    Word(String),
}

/// How a local variable is written: its letter, subscript and accent.
#[derive(Clone, Debug, PartialEq)]
struct Sym {
    core: Core,
    sub: Option<String>,
    dot: bool,
    hat: bool,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Style {
    /// Scalars, quaternions and booleans.
    Plain,
    /// Vectors.
    Bold,
    /// Matrices: bold capitals.
    Matrix,
}

fn style_of(ty: Type) -> Style {
    match ty {
        Type::Vec3 | Type::Row3 => Style::Bold,
        Type::Mat3 | Type::Mat4 => Style::Matrix,
        _ => Style::Plain,
    }
}

impl Sym {
    fn letter(c: char) -> Sym {
        Sym {
            core: Core::Letter(c),
            sub: None,
            dot: false,
            hat: false,
        }
    }

    fn core_text(&self, style: Style) -> String {
        match (&self.core, style) {
            (Core::Letter(c), Style::Plain) => c.to_string(),
            (Core::Letter(c), Style::Bold) => format!("\\mathbf{{{c}}}"),
            (Core::Letter(c), Style::Matrix) => format!("\\mathbf{{{}}}", c.to_ascii_uppercase()),
            (Core::Greek(g), Style::Plain) => format!("\\{g}"),
            (Core::Greek(g), _) => format!("\\boldsymbol{{\\{g}}}"),
            (Core::Word(w), Style::Plain) => format!("\\mathit{{{}}}", escape(w)),
            (Core::Word(w), _) => format!("\\mathbf{{{}}}", escape(w)),
        }
    }

    fn accented(&self, style: Style) -> String {
        let mut s = self.core_text(style);
        if self.hat {
            s = format!("\\hat{{{s}}}");
        }
        if self.dot {
            s = format!("\\dot{{{s}}}");
        }
        s
    }

    /// The symbol with an extra subscript appended (a component or a matrix entry).
    fn render_sub(&self, style: Style, extra: Option<&str>) -> String {
        let s = self.accented(style);
        let sub = match (&self.sub, extra) {
            (Some(a), Some(b)) => Some(format!("{a},{b}")),
            (Some(a), None) => Some(a.clone()),
            (None, Some(b)) => Some(b.to_string()),
            (None, None) => None,
        };
        match sub {
            Some(sub) if sub.chars().count() == 1 => format!("{s}_{sub}"),
            Some(sub) => format!("{s}_{{{sub}}}"),
            None => s,
        }
    }

    fn render(&self, style: Style) -> String {
        self.render_sub(style, None)
    }
}

fn core_of(word: &str) -> Core {
    if let Some(g) = GREEK.iter().find(|g| **g == word) {
        return Core::Greek(g);
    }
    let mut chars = word.chars();
    match (chars.next(), chars.next()) {
        (Some(c), None) if c.is_ascii_alphabetic() => Core::Letter(c),
        _ => Core::Word(word.to_string()),
    }
}

/// The generic symbol of a name (no special names).
fn generic_sym(name: &str) -> Sym {
    let (stem, dot) = if let Some(b) = name.strip_suffix("_dot").filter(|b| !b.is_empty()) {
        (b, true)
    } else {
        let cs: Vec<char> = name.chars().collect();
        if cs.len() == 2 && cs[0].is_ascii_lowercase() && cs[1] == 'd' {
            (&name[..1], true)
        } else {
            (name, false)
        }
    };
    let digits = stem.len() - stem.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    let (head, sub) = if digits > 0 && digits < stem.len() {
        let (h, d) = stem.split_at(stem.len() - digits);
        (h.to_string(), Some(d.to_string()))
    } else if let Some((h, t)) = stem
        .split_once('_')
        .filter(|(h, t)| !h.is_empty() && !t.is_empty())
    {
        let sub = match core_of(t) {
            Core::Letter(c) => c.to_string(),
            Core::Greek(g) => format!("\\{g}"),
            Core::Word(w) => format!("\\mathrm{{{}}}", escape(&w)),
        };
        (h.to_string(), Some(sub))
    } else {
        (stem.to_string(), None)
    };
    Sym {
        core: core_of(&head),
        sub,
        dot,
        hat: false,
    }
}

/// The table's own names for some variables.
fn special_sym(name: &str, ty: Type) -> Option<Sym> {
    match (name, ty) {
        ("z" | "axis", Type::Vec3) => Some(Sym {
            hat: true,
            ..Sym::letter('z')
        }),
        ("angle", Type::Scalar) => Some(Sym {
            core: Core::Greek("theta"),
            sub: None,
            dot: false,
            hat: false,
        }),
        _ => None,
    }
}

/// The notation of a call of an entry, by name and signature.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Notation {
    Mul,
    Conjugate,
    Inverse,
    Norm,
    NormSquared,
    Dot,
    Cross,
    Exp,
    Log,
    Pow,
    RotationMatrix,
    OmegaMatrix,
}

fn notation(name: &str, params: &[Type], ret: Type) -> Option<Notation> {
    use Type::*;
    Some(match (name, params, ret) {
        ("mul", [Quat, Quat], Quat) => Notation::Mul,
        ("conjugate", [Quat], Quat) => Notation::Conjugate,
        ("inverse", [Quat], Quat) => Notation::Inverse,
        ("norm", [Quat], Scalar) => Notation::Norm,
        ("norm_squared", [Quat], Scalar) => Notation::NormSquared,
        ("dot", [Quat, Quat], Scalar) => Notation::Dot,
        ("cross", [Quat, Quat], Quat) => Notation::Cross,
        ("exp", [Quat], Quat) => Notation::Exp,
        ("log", [Quat], Quat) => Notation::Log,
        ("pow", [Quat, Scalar], Quat) => Notation::Pow,
        ("to_rotation_matrix", [Quat], Mat3) => Notation::RotationMatrix,
        ("omega_matrix", [Vec3], Mat4) => Notation::OmegaMatrix,
        _ => return None,
    })
}

/// Renders the expressions of one entry (its body, claims and guard) for one layout.
pub struct EntryRenderer<'a> {
    spec: &'a Spec,
    idx: usize,
    layout: Layout,
    syms: Vec<Sym>,
    /// Every rendering of a local of the entry (to avoid clashes of part names).
    taken: BTreeMap<String, usize>,
}

impl<'a> EntryRenderer<'a> {
    pub fn new(spec: &'a Spec, idx: usize, layout: Layout) -> EntryRenderer<'a> {
        let e = &spec.entries[idx];
        let generic: Vec<Sym> = e.locals.iter().map(|l| generic_sym(&l.name)).collect();
        let mut syms = generic.clone();
        for (i, l) in e.locals.iter().enumerate() {
            if let Some(sp) = special_sym(&l.name, l.ty) {
                let text = sp.render(style_of(l.ty));
                let clash = e.locals.iter().enumerate().any(|(j, o)| {
                    o.name != l.name
                        && (generic[j].render(style_of(o.ty)) == text
                            || special_sym(&o.name, o.ty)
                                .is_some_and(|s| s.render(style_of(o.ty)) == text))
                });
                if !clash {
                    syms[i] = sp;
                }
            }
        }
        let mut taken = BTreeMap::new();
        for (i, l) in e.locals.iter().enumerate() {
            taken.entry(syms[i].render(style_of(l.ty))).or_insert(i);
        }
        EntryRenderer {
            spec,
            idx,
            layout,
            syms,
            taken,
        }
    }

    fn local(&self, slot: usize) -> String {
        let ty = self.spec.entries[self.idx].locals[slot].ty;
        self.syms[slot].render(style_of(ty))
    }

    /// The entry as a call on its own parameters: the left side of its definition.
    pub fn head(&self) -> String {
        let e = &self.spec.entries[self.idx];
        let args: Vec<TExpr> = e
            .params
            .iter()
            .enumerate()
            .map(|(i, p)| TExpr {
                ty: p.ty,
                pos: p.pos,
                kind: TKind::Local(i),
            })
            .collect();
        self.call(self.idx, &args).s
    }

    /// The entry's definition: its bindings, then `head = result`.
    pub fn definition(&self) -> Vec<String> {
        let e = &self.spec.entries[self.idx];
        let (mut eqs, result) = self.top_level(&e.body);
        eqs.push(format!("{} = {}", self.head(), result));
        eqs
    }

    /// A claim `#[equals(c)]` of the entry: its bindings, then `result = c`.
    pub fn claim(&self, claim: &TExpr) -> Vec<String> {
        let e = &self.spec.entries[self.idx];
        let (mut eqs, result) = self.top_level(&e.body);
        eqs.push(format!("{} = {}", result, self.expr(claim).s));
        eqs
    }

    /// Any expression in the entry's scope (a guard, for instance).
    pub fn render(&self, x: &TExpr) -> String {
        self.expr(x).s
    }

    /// Splits the top-level `let` chain into equations and the rendered result.
    fn top_level(&self, body: &TExpr) -> (Vec<String>, String) {
        let mut eqs = Vec::new();
        let mut cur = body;
        while let TKind::Let(pat, value, rest) = &cur.kind {
            eqs.push(self.binding(pat, value));
            cur = rest;
        }
        (eqs, self.expr(cur).s)
    }

    fn binding(&self, pat: &LetPat, value: &TExpr) -> String {
        match pat {
            LetPat::Bind(slot) => format!("{} = {}", self.local(*slot), self.expr(value).s),
            LetPat::Parts(s, v) => {
                let parts = self.quat_column(&self.local(*s), &self.local(*v));
                if matches!(value.kind, TKind::Local(_)) {
                    format!("{} = {}", self.expr(value).s, parts)
                } else {
                    format!("{} = {}", parts, self.expr(value).s)
                }
            }
        }
    }

    fn quat_column(&self, s: &str, v: &str) -> String {
        quat_column(self.layout, s, v)
    }

    fn num(&self, r: Rational) -> R {
        let n = r.num();
        let d = r.den();
        let mag = if d == 1 {
            n.unsigned_abs().to_string()
        } else {
            format!("\\frac{{{}}}{{{d}}}", n.unsigned_abs())
        };
        if n < 0 {
            R {
                s: format!("-{mag}"),
                prec: PROD,
                neg: true,
            }
        } else {
            R::atom(mag)
        }
    }

    fn expr(&self, x: &TExpr) -> R {
        match &x.kind {
            TKind::Num(r) => self.num(*r),
            TKind::Local(slot) => R::atom(self.local(*slot)),
            TKind::Neg(a) => {
                let a = self.expr(a);
                R {
                    s: format!("-{}", at(a, PROD, false)),
                    prec: PROD,
                    neg: true,
                }
            }
            TKind::Add(a, b) => self.sum(self.expr(a), "+", self.expr(b)),
            TKind::Sub(a, b) => self.sum(self.expr(a), "-", self.expr(b)),
            TKind::ScalarMat {
                sub,
                scalar_left,
                s,
                m,
            } => {
                let sc = match &s.kind {
                    TKind::Num(r) if r.is_one() => R::atom("\\mathbf{1}".into()),
                    _ => self.expr(s),
                };
                let mm = self.expr(m);
                let op = if *sub { "-" } else { "+" };
                if *scalar_left {
                    self.sum(sc, op, mm)
                } else {
                    self.sum(mm, op, sc)
                }
            }
            TKind::Scale {
                scalar_left,
                s,
                x: v,
            } => {
                // Each operand rendered once: rendering them again for the product took time
                // doubling with every level of nesting (a Horner form 40 deep ran for minutes).
                let (rs, rv) = (self.expr(s), self.expr(v));
                if let Some(sq) = self.square(s, v, &rs, &rv) {
                    return sq;
                }
                let (a, b) = if *scalar_left { (rs, rv) } else { (rv, rs) };
                self.juxtapose(a, b)
            }
            TKind::Product(a, b) => self.juxtapose(self.expr(a), self.expr(b)),
            TKind::Div(a, b) => R::atom(format!(
                "\\frac{{{}}}{{{}}}",
                self.frac_part(a),
                self.frac_part(b)
            )),
            // x == x and x != x: the tests for a number and for NaN.
            TKind::Cmp(op @ (CmpOp::Eq | CmpOp::Ne), a, b) if a.kind == b.kind => {
                let sym = if *op == CmpOp::Eq { "\\ne" } else { "=" };
                R::new(
                    format!("{} {sym} \\mathrm{{NaN}}", at(self.expr(a), SUM, true)),
                    REL,
                )
            }
            TKind::Cmp(op, a, b) => {
                let sym = match op {
                    CmpOp::Lt => "<",
                    CmpOp::Le => "\\le",
                    CmpOp::Gt => ">",
                    CmpOp::Ge => "\\ge",
                    CmpOp::Eq => "=",
                    CmpOp::Ne => "\\ne",
                };
                R::new(
                    format!(
                        "{} {sym} {}",
                        at(self.expr(a), SUM, true),
                        at(self.expr(b), SUM, true)
                    ),
                    REL,
                )
            }
            TKind::And(a, b) => R::new(
                format!(
                    "{} \\land {}",
                    at(self.expr(a), AND, true),
                    at(self.expr(b), AND, true)
                ),
                AND,
            ),
            TKind::Or(a, b) => R::new(
                format!(
                    "{} \\lor {}",
                    at(self.expr(a), OR, true),
                    at(self.expr(b), OR, true)
                ),
                OR,
            ),
            TKind::Not(a) => R::new(format!("\\lnot {}", at(self.expr(a), ATOM, false)), PROD),
            TKind::Builtin(b, args) => self.builtin(*b, args),
            TKind::Call(idx, args) => self.call(*idx, args),
            TKind::Field(b, f) => self.field(b, *f),
            TKind::MakeQuat(s, v) => match &v.kind {
                // `(s, [x, y, z])`: one column of four, in the layout's order.
                TKind::MakeVec(xs) if !is_zero_vector(xs) => {
                    let parts: Vec<String> = xs.iter().map(|x| self.expr(x).s).collect();
                    R::atom(self.quat_column(&self.expr(s).s, &parts.join(" \\\\ ")))
                }
                _ => R::atom(self.quat_column(&self.expr(s).s, &self.expr(v).s)),
            },
            TKind::MakeVec(xs) => {
                if is_zero_vector(xs) {
                    R::atom("\\mathbf{0}".into())
                } else {
                    let parts: Vec<String> = xs.iter().map(|x| self.expr(x).s).collect();
                    R::atom(format!(
                        "\\begin{{pmatrix}} {} \\end{{pmatrix}}",
                        parts.join(" \\\\ ")
                    ))
                }
            }
            TKind::MakeMat3(xs) => {
                let rows: Vec<String> = xs
                    .chunks(3)
                    .map(|r| {
                        r.iter()
                            .map(|x| self.expr(x).s)
                            .collect::<Vec<_>>()
                            .join(" & ")
                    })
                    .collect();
                R::atom(format!(
                    "\\begin{{bmatrix}} {} \\end{{bmatrix}}",
                    rows.join(" \\\\ ")
                ))
            }
            TKind::MakeMat4(a, r, c, m) => {
                let (a, r, c, m) = (
                    self.expr(a).s,
                    self.expr(r).s,
                    self.expr(c).s,
                    self.expr(m).s,
                );
                R::atom(block_matrix(self.layout, &a, &r, &c, &m))
            }
            TKind::If(..) => {
                let mut arms = Vec::new();
                let mut cur = x;
                while let TKind::If(c, t, e) = &cur.kind {
                    arms.push(format!(
                        "{} & \\text{{if }} {}",
                        self.expr(t).s,
                        self.expr(c).s
                    ));
                    cur = e;
                }
                arms.push(format!("{} & \\text{{otherwise}}", self.expr(cur).s));
                R::atom(format!(
                    "\\begin{{cases}} {} \\end{{cases}}",
                    arms.join(" \\\\ ")
                ))
            }
            TKind::Let(..) => {
                let mut binds = Vec::new();
                let mut cur = x;
                while let TKind::Let(pat, value, rest) = &cur.kind {
                    binds.push(self.binding(pat, value));
                    cur = rest;
                }
                R::new(
                    format!(
                        "{} \\;\\text{{with}}\\; {}",
                        self.expr(cur).s,
                        binds.join(",\\; ")
                    ),
                    OR,
                )
            }
        }
    }

    /// The numerator or denominator of a fraction: a fraction of its own as `n/d`.
    fn frac_part(&self, x: &TExpr) -> String {
        match &x.kind {
            TKind::Num(r) if r.den() != 1 => format!("{}/{}", r.num(), r.den()),
            _ => self.expr(x).s,
        }
    }

    fn sum(&self, a: R, op: &str, b: R) -> R {
        let neg = a.neg;
        let left = at(a, SUM, true);
        // A sum on the right keeps its parentheses after `+` too: the code adds in the order
        // written, and c + ((1 - c) - h) is not (c + (1 - c)) - h in floating point.
        let right = at(b, OPER, false);
        R {
            s: format!("{left} {op} {right}"),
            prec: SUM,
            neg,
        }
    }

    /// `a b`: juxtaposition, a `\cdot` before a leading digit.
    fn juxtapose(&self, a: R, b: R) -> R {
        let neg = a.neg;
        let left = at(a, PROD, true);
        let right = at(b, PROD, false);
        let sep = if right.starts_with(|c: char| c.is_ascii_digit()) {
            " \\cdot "
        } else {
            " "
        };
        R {
            s: format!("{left}{sep}{right}"),
            prec: PROD,
            neg,
        }
    }

    /// `x * x` of one scalar as `x^2` (and `\cos^2(..)`), from the operands `a`, `b` and their
    /// renderings `ra`, `rb`.
    fn square(&self, a: &TExpr, b: &TExpr, ra: &R, rb: &R) -> Option<R> {
        if a.ty != Type::Scalar || b.ty != Type::Scalar {
            return None;
        }
        if ra.s != rb.s {
            return None;
        }
        if let TKind::Builtin(Builtin::Scalar(f @ (Func::Sin | Func::Cos)), _) = &a.kind {
            let name = format!("\\{}", f.name());
            let rest = ra.s.strip_prefix(&name)?;
            return Some(R::atom(format!("{name}^2{rest}")));
        }
        if ra.prec < POST || ra.neg {
            return None;
        }
        Some(R {
            s: format!("{}^2", base(ra.clone())),
            prec: POST,
            neg: false,
        })
    }

    fn postfix(&self, x: R, sup: &str) -> R {
        R {
            s: format!("{}^{sup}", base(x)),
            prec: POST,
            neg: false,
        }
    }

    fn apply(&self, f: &str, args: &[R]) -> R {
        let inner: Vec<&str> = args.iter().map(|a| a.s.as_str()).collect();
        R::atom(format!("{f}{}", paren_text(&inner.join(", "))))
    }

    fn builtin(&self, b: Builtin, args: &[TExpr]) -> R {
        let rs: Vec<R> = args.iter().map(|a| self.expr(a)).collect();
        let one = || rs[0].clone();
        match b {
            Builtin::Scalar(f) => match f {
                Func::Sqrt => R::atom(format!("\\sqrt{{{}}}", rs[0].s)),
                Func::Sin => self.apply("\\sin", &rs),
                Func::Cos => self.apply("\\cos", &rs),
                Func::Exp => self.apply("\\exp", &rs),
                Func::Ln => self.apply("\\ln", &rs),
                Func::Abs => R::atom(format!("\\lvert {} \\rvert", rs[0].s)),
                Func::Acos => self.apply("\\arccos", &rs),
                Func::Atan => self.apply("\\arctan", &rs),
                Func::Atan2 => self.apply("\\operatorname{atan2}", &rs),
                Func::Powf => {
                    let e = rs[1].s.clone();
                    self.postfix(one(), &format!("{{{e}}}"))
                }
                Func::Min => self.apply("\\min", &rs),
                Func::Max => self.apply("\\max", &rs),
            },
            Builtin::Dot => self.binop(rs[0].clone(), "\\cdot", rs[1].clone()),
            Builtin::Cross => self.binop(rs[0].clone(), "\\times", rs[1].clone()),
            Builtin::Skew => R::atom(format!("[{} \\times]", at(one(), PROD, true))),
            Builtin::Norm => R::atom(format!("\\lVert {} \\rVert", rs[0].s)),
            Builtin::Transpose => self.postfix(one(), "\\top"),
            // A hint for the generated code, not mathematics: the condition itself.
            Builtin::Unlikely => rs[0].clone(),
            Builtin::IsFinite => {
                R::new(format!("{} \\in \\mathbb{{R}}", at(one(), SUM, true)), REL)
            }
            Builtin::TypeConst(TypeConst::Eps) => R::atom("\\varepsilon".into()),
            Builtin::TypeConst(TypeConst::MinPositive) => R::atom("x_{\\min}".into()),
        }
    }

    /// `a op b` for `×`, `·`, `⊗`: left-associative.
    fn binop(&self, a: R, op: &str, b: R) -> R {
        let neg = a.neg;
        R {
            s: format!("{} {op} {}", at(a, OPER, true), at(b, PROD, false)),
            prec: OPER,
            neg,
        }
    }

    fn call(&self, idx: usize, args: &[TExpr]) -> R {
        let e = &self.spec.entries[idx];
        let tys: Vec<Type> = e.params.iter().map(|p| p.ty).collect();
        let rs: Vec<R> = args.iter().map(|a| self.expr(a)).collect();
        let arg = |i: usize| rs[i].clone();
        match notation(&e.name, &tys, e.ret) {
            Some(Notation::Mul) => self.binop(arg(0), "\\otimes", arg(1)),
            Some(Notation::Dot) => self.binop(arg(0), "\\cdot", arg(1)),
            Some(Notation::Cross) => self.binop(arg(0), "\\times", arg(1)),
            Some(Notation::Conjugate) => self.postfix(arg(0), "*"),
            Some(Notation::Inverse) => self.postfix(arg(0), "{-1}"),
            Some(Notation::Norm) => R::atom(format!("\\lVert {} \\rVert", rs[0].s)),
            Some(Notation::NormSquared) => R {
                s: format!("\\lVert {} \\rVert^2", rs[0].s),
                prec: POST,
                neg: false,
            },
            Some(Notation::Exp) => self.apply("\\exp", &rs),
            Some(Notation::Log) => self.apply("\\log", &rs),
            Some(Notation::Pow) => {
                let t = rs[1].s.clone();
                self.postfix(arg(0), &format!("{{{t}}}"))
            }
            Some(Notation::RotationMatrix) => self.apply("\\mathbf{R}", &rs),
            Some(Notation::OmegaMatrix) => self.apply("\\boldsymbol{\\Omega}", &rs),
            None => self.apply(&format!("\\operatorname{{{}}}", escape(&e.name)), &rs),
        }
    }

    fn field(&self, b: &TExpr, f: Field) -> R {
        let e = &self.spec.entries[self.idx];
        if let TKind::Local(slot) = b.kind {
            let sym = &self.syms[slot];
            let ty = e.locals[slot].ty;
            let own = self.local(slot);
            let free = |text: &str| self.taken.get(text).is_none_or(|&i| i == slot);
            match f {
                Field::S | Field::V => {
                    let (letter, style) = if f == Field::S {
                        ('s', Style::Plain)
                    } else {
                        ('v', Style::Bold)
                    };
                    if sym.core == Core::Letter('q') && !sym.hat {
                        let part = Sym {
                            core: Core::Letter(letter),
                            ..sym.clone()
                        }
                        .render(style);
                        if free(&part) {
                            return R::atom(part);
                        }
                    }
                    let part = Sym::letter(letter).render(style);
                    return R::atom(format!("{part}_{{{own}}}"));
                }
                Field::Comp(i) => {
                    let c = ["x", "y", "z"][i];
                    return R::atom(sym.render_sub(Style::Plain, Some(c)));
                }
                Field::Entry(i, j) => {
                    let ij = format!("{}{}", i + 1, j + 1);
                    return R::atom(sym.render_sub(style_of(ty), Some(&ij)));
                }
            }
        }
        let inner = paren(self.expr(b)).s;
        let sub = match f {
            Field::S => "s".to_string(),
            Field::V => "{\\mathbf{v}}".to_string(),
            Field::Comp(i) => ["x", "y", "z"][i].to_string(),
            Field::Entry(i, j) => format!("{{{}{}}}", i + 1, j + 1),
        };
        R::atom(format!("{inner}_{sub}"))
    }
}

fn is_zero_vector(xs: &[TExpr]) -> bool {
    xs.iter()
        .all(|x| matches!(&x.kind, TKind::Num(r) if r.is_zero()))
}

/// A quaternion `(s, v)` as a column in the layout's order.
pub fn quat_column(layout: Layout, s: &str, v: &str) -> String {
    match layout {
        Layout::Sv => format!("\\begin{{pmatrix}} {s} \\\\ {v} \\end{{pmatrix}}"),
        Layout::Vs => format!("\\begin{{pmatrix}} {v} \\\\ {s} \\end{{pmatrix}}"),
    }
}

/// The block matrix `[[a, r], [c, M]]` (scalar, row, column and 3x3 blocks) in the layout's order.
pub fn block_matrix(layout: Layout, a: &str, r: &str, c: &str, m: &str) -> String {
    let body = match layout {
        Layout::Sv => format!("{a} & {r} \\\\ {c} & {m}"),
        Layout::Vs => format!("{m} & {c} \\\\ {r} & {a}"),
    };
    format!("\\begin{{bmatrix}} {body} \\end{{bmatrix}}")
}

/// The definition of entry `idx` for `layout`: its bindings, then `head = result`.
pub fn definition(spec: &Spec, idx: usize, layout: Layout) -> Vec<String> {
    EntryRenderer::new(spec, idx, layout).definition()
}

/// The claims of entry `idx` for `layout`, one list of equations each.
pub fn claims(spec: &Spec, idx: usize, layout: Layout) -> Vec<Vec<String>> {
    let r = EntryRenderer::new(spec, idx, layout);
    spec.entries[idx]
        .claims
        .iter()
        .map(|c| r.claim(&c.expr))
        .collect()
}

/// The guard of entry `idx`'s checked variant, if it has one.
pub fn guard(spec: &Spec, idx: usize, layout: Layout) -> Option<String> {
    let e = &spec.entries[idx];
    e.checked
        .as_ref()
        .map(|c| EntryRenderer::new(spec, idx, layout).render(&c.guard))
}

#[cfg(test)]
mod tests {
    use super::*;
    use quatspec_core::parse_spec;

    fn spec(src: &str) -> Spec {
        match parse_spec("test.qspec", src) {
            Ok(s) => s,
            Err(e) => panic!("{e}"),
        }
    }

    fn def(src: &str, name: &str, layout: Layout) -> Vec<String> {
        let s = spec(src);
        let i = s.index_of(name).expect("entry");
        definition(&s, i, layout)
    }

    const MUL: &str = r#"
        #[row(6)]
        pub fn mul(a: Quat, b: Quat) -> Quat {
            let (s0, v0) = a;
            let (s1, v1) = b;
            (s0 * s1 - dot(v0, v1), s0 * v1 + s1 * v0 + cross(v0, v1))
        }
        #[row(3)]
        pub fn conjugate(q: Quat) -> Quat {
            let (s, v) = q;
            (s, -v)
        }
    "#;

    #[test]
    fn quaternion_columns_follow_the_layout() {
        let sv = def(MUL, "conjugate", Layout::Sv);
        assert_eq!(
            sv,
            [
                "q = \\begin{pmatrix} s \\\\ \\mathbf{v} \\end{pmatrix}",
                "q^* = \\begin{pmatrix} s \\\\ -\\mathbf{v} \\end{pmatrix}",
            ]
        );
        let vs = def(MUL, "conjugate", Layout::Vs);
        assert_eq!(
            vs[1],
            "q^* = \\begin{pmatrix} -\\mathbf{v} \\\\ s \\end{pmatrix}"
        );
    }

    #[test]
    fn hamilton_product_with_subscripts_and_operators() {
        let sv = def(MUL, "mul", Layout::Sv);
        assert_eq!(
            sv[0],
            "a = \\begin{pmatrix} s_0 \\\\ \\mathbf{v}_0 \\end{pmatrix}"
        );
        assert_eq!(
            sv[2],
            "a \\otimes b = \\begin{pmatrix} s_0 s_1 - \\mathbf{v}_0 \\cdot \\mathbf{v}_1 \\\\ \
             s_0 \\mathbf{v}_1 + s_1 \\mathbf{v}_0 + \\mathbf{v}_0 \\times \\mathbf{v}_1 \\end{pmatrix}"
        );
    }

    #[test]
    fn block_matrices_follow_the_layout() {
        let src = r#"
            #[row(10)]
            pub fn omega_matrix(omega: Vec3) -> Mat4 {
                [[0, -transpose(omega)], [omega, skew(omega)]]
            }
        "#;
        let sv = def(src, "omega_matrix", Layout::Sv);
        assert_eq!(
            sv,
            ["\\boldsymbol{\\Omega}(\\boldsymbol{\\omega}) = \\begin{bmatrix} 0 & -\\boldsymbol{\\omega}^\\top \\\\ \
              \\boldsymbol{\\omega} & [\\boldsymbol{\\omega} \\times] \\end{bmatrix}"]
        );
        let vs = def(src, "omega_matrix", Layout::Vs);
        assert_eq!(
            vs,
            ["\\boldsymbol{\\Omega}(\\boldsymbol{\\omega}) = \\begin{bmatrix} [\\boldsymbol{\\omega} \\times] & \
              \\boldsymbol{\\omega} \\\\ -\\boldsymbol{\\omega}^\\top & 0 \\end{bmatrix}"]
        );
    }

    #[test]
    fn identity_matrix_squares_fractions_and_parentheses() {
        let src = r#"
            #[row(8)]
            pub fn to_rotation_matrix(q: Quat) -> Mat3 {
                let (s, v) = q;
                1 + 2 * s * skew(v) + 2 * skew(v) * skew(v)
            }
            #[row(7)]
            pub fn rotate(q: Quat, p: Vec3) -> Vec3 {
                let (s, v) = q;
                p + 2 * s * cross(v, p) + 2 * cross(v, cross(v, p))
            }
            #[row(2)]
            pub fn norm_squared(q: Quat) -> Scalar {
                q.s * q.s + dot(q.v, q.v) / 2 - 0.5
            }
        "#;
        let r = def(src, "to_rotation_matrix", Layout::Sv);
        assert_eq!(
            r[1],
            "\\mathbf{R}(q) = \\mathbf{1} + 2 s [\\mathbf{v} \\times] + 2 [\\mathbf{v} \\times] [\\mathbf{v} \\times]"
        );
        let p = def(src, "rotate", Layout::Sv);
        assert_eq!(
            p[1],
            "\\operatorname{rotate}(q, \\mathbf{p}) = \\mathbf{p} + 2 s (\\mathbf{v} \\times \\mathbf{p}) \
             + 2 (\\mathbf{v} \\times (\\mathbf{v} \\times \\mathbf{p}))"
        );
        let n = def(src, "norm_squared", Layout::Sv);
        assert_eq!(
            n,
            ["\\lVert q \\rVert^2 = s^2 + \\frac{\\mathbf{v} \\cdot \\mathbf{v}}{2} - \\frac{1}{2}"]
        );
    }

    #[test]
    fn names_greek_dots_hats_and_clashes() {
        let src = r#"
            #[row(11)]
            pub fn f(q_dot: Quat, omega: Vec3, theta: Scalar, m: Mat3, x2: Scalar) -> Scalar {
                let (sd, vd) = q_dot;
                sd * theta + dot(vd, omega) + m.r32 + omega.x + x2
            }
            #[row(1)]
            pub fn g(axis: Vec3, angle: Scalar) -> Vec3 {
                axis * sin(angle / 2)
            }
            #[row(1)]
            pub fn h(axis: Vec3, z: Vec3) -> Vec3 {
                axis + z
            }
        "#;
        let f = def(src, "f", Layout::Sv);
        assert_eq!(
            f[0],
            "\\dot{q} = \\begin{pmatrix} \\dot{s} \\\\ \\dot{\\mathbf{v}} \\end{pmatrix}"
        );
        assert_eq!(
            f[1],
            "\\operatorname{f}(\\dot{q}, \\boldsymbol{\\omega}, \\theta, \\mathbf{M}, x_2) = \\dot{s} \\theta + \
             \\dot{\\mathbf{v}} \\cdot \\boldsymbol{\\omega} + \\mathbf{M}_{32} + \\omega_x + x_2"
        );
        let g = def(src, "g", Layout::Sv);
        assert_eq!(
            g,
            ["\\operatorname{g}(\\hat{\\mathbf{z}}, \\theta) = \\hat{\\mathbf{z}} \\sin\\left(\\frac{\\theta}{2}\\right)"]
        );
        // `axis` and `z` would both be ẑ: neither takes the table's name.
        let h = def(src, "h", Layout::Sv);
        assert_eq!(
            h,
            ["\\operatorname{h}(\\mathbf{axis}, \\mathbf{z}) = \\mathbf{axis} + \\mathbf{z}"]
        );
    }

    #[test]
    fn conditionals_lets_claims_and_guards() {
        let src = r#"
            #[row(9)]
            #[checked(try_pick, is_finite(x) && x > 0)]
            #[equals(if q.s < 0 { -q } else { q })]
            pub fn pick(q: Quat, x: Scalar) -> Quat {
                let t = if x > 1 { let r = sqrt(x); r * r } else if x < -1 { 0 } else { x };
                t * q
            }
        "#;
        let s = spec(src);
        let i = s.index_of("pick").expect("entry");
        let d = definition(&s, i, Layout::Sv);
        assert_eq!(
            d[0],
            "t = \\begin{cases} r^2 \\;\\text{with}\\; r = \\sqrt{x} & \\text{if } x > 1 \\\\ \
             0 & \\text{if } x < -1 \\\\ x & \\text{otherwise} \\end{cases}"
        );
        assert_eq!(d[1], "\\operatorname{pick}(q, x) = t q");
        let c = claims(&s, i, Layout::Sv);
        assert_eq!(
            c[0][1],
            "t q = \\begin{cases} -q & \\text{if } s < 0 \\\\ q & \\text{otherwise} \\end{cases}"
        );
        assert_eq!(
            guard(&s, i, Layout::Sv).as_deref(),
            Some("x \\in \\mathbb{R} \\land x > 0")
        );
    }

    #[test]
    fn quaternions_of_components_are_one_column() {
        let src = r#"
            #[row(9)]
            pub fn f(x: Scalar) -> Quat {
                (0.5 / x, [x, 0, 1])
            }
        "#;
        assert_eq!(
            def(src, "f", Layout::Sv),
            ["\\operatorname{f}(x) = \\begin{pmatrix} \\frac{1/2}{x} \\\\ x \\\\ 0 \\\\ 1 \\end{pmatrix}"]
        );
        assert_eq!(
            def(src, "f", Layout::Vs),
            ["\\operatorname{f}(x) = \\begin{pmatrix} x \\\\ 0 \\\\ 1 \\\\ \\frac{1/2}{x} \\end{pmatrix}"]
        );
    }

    #[test]
    fn entry_notations_and_superscripts() {
        let src = r#"
            #[row(6)]
            pub fn mul(a: Quat, b: Quat) -> Quat { a }
            #[row(3)]
            pub fn conjugate(q: Quat) -> Quat { q }
            #[row(3)]
            pub fn inverse(q: Quat) -> Quat { q }
            #[row(2)]
            pub fn norm_squared(q: Quat) -> Scalar { q.s }
            #[row(6)]
            #[equals(mul(mul(a, b), c))]
            fn assoc(a: Quat, b: Quat, c: Quat) -> Quat {
                mul(a, mul(b, c))
            }
            #[row(6)]
            #[equals(conjugate(mul(a, b)))]
            fn conj(a: Quat, b: Quat) -> Quat {
                inverse(conjugate(a)) / norm_squared(b) - a
            }
        "#;
        let s = spec(src);
        let assoc = claims(&s, s.index_of("assoc").expect("entry"), Layout::Sv);
        assert_eq!(
            assoc[0],
            ["a \\otimes (b \\otimes c) = a \\otimes b \\otimes c"]
        );
        let conj = claims(&s, s.index_of("conj").expect("entry"), Layout::Sv);
        assert_eq!(
            conj[0],
            ["\\frac{(a^*)^{-1}}{\\lVert b \\rVert^2} - a = (a \\otimes b)^*"]
        );
    }

    #[test]
    fn the_project_spec_renders_without_pipes() {
        let s = quatspec_core::project_spec().expect("spec");
        for (i, e) in s.entries.iter().enumerate() {
            for layout in Layout::ALL {
                let mut all = definition(&s, i, layout);
                all.extend(claims(&s, i, layout).into_iter().flatten());
                all.extend(guard(&s, i, layout));
                for eq in all {
                    assert!(!eq.contains('|'), "{}: {eq}", e.name);
                    assert!(!eq.contains('`'), "{}: {eq}", e.name);
                    let opens = eq.matches('{').count() - eq.matches("\\{").count();
                    let closes = eq.matches('}').count() - eq.matches("\\}").count();
                    assert_eq!(opens, closes, "{}: unbalanced braces in {eq}", e.name);
                    assert_eq!(
                        eq.matches("\\begin").count(),
                        eq.matches("\\end").count(),
                        "{}: {eq}",
                        e.name
                    );
                }
            }
        }
    }
}
