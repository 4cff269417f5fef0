//! Expressions: the LaTeX of a checked expression of one entry, with the precedence that
//! decides its parentheses.

use std::collections::BTreeMap;

use quatspec_core::layout::Layout;
use quatspec_core::model::{
    Builtin, CmpOp, Field, Func, LetPat, Spec, TExpr, TKind, Type, TypeConst,
};
use quatspec_core::rational::Rational;

use super::symbols::{
    escape, generic_sym, notation, special_sym, style_of, Core, Notation, Style, Sym,
};
use super::{block_matrix, quat_column};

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
                self.infix(a, sym, b, SUM, REL)
            }
            TKind::And(a, b) => self.infix(a, "\\land", b, AND, AND),
            TKind::Or(a, b) => self.infix(a, "\\lor", b, OR, OR),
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

    /// `a op b` at precedence `prec`, each operand at `operand` or tighter.
    fn infix(&self, a: &TExpr, op: &str, b: &TExpr, operand: u8, prec: u8) -> R {
        let (a, b) = (
            at(self.expr(a), operand, true),
            at(self.expr(b), operand, true),
        );
        R::new(format!("{a} {op} {b}"), prec)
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
            Builtin::Jacobian => R::atom(format!(
                "\\frac{{\\partial {}}}{{\\partial {}}}",
                rs[0].s, rs[1].s
            )),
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
