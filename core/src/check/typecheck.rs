//! The type check of bodies: names resolved to parameters, `let`s and entries, operators and
//! built-ins resolved by the types of their operands.

use syn::spanned::Spanned;

use crate::check::limits::MAX_DEPTH;
use crate::check::names::{ident_name, parse_type};
use crate::check::signature::Sig;
use crate::error::{Pos, SpecError};
use crate::model::{Builtin, CmpOp, Field, Func, LetPat, Local, TExpr, TKind, Type, TypeConst};
use crate::parse::err_at;
use crate::rational::Rational;

type Result<T> = std::result::Result<T, SpecError>;

/// The check of one entry's body, claims and guard: its scope of names and what it calls.
pub(crate) struct Checker<'a> {
    file: &'a str,
    sigs: &'a [Sig],
    pub(crate) locals: Vec<Local>,
    scope: Vec<(String, usize)>,
    /// The entries called so far, with the place of each call.
    pub(crate) calls: Vec<(usize, Pos)>,
    /// How deep in an expression the check is ([`MAX_DEPTH`]).
    depth: usize,
    /// The number of parameters: the first slots of `locals`.
    params: usize,
}

fn b(e: TExpr) -> Box<TExpr> {
    Box::new(e)
}

impl<'a> Checker<'a> {
    pub(crate) fn new(file: &'a str, sigs: &'a [Sig], sig: &Sig) -> Checker<'a> {
        let mut ck = Checker {
            file,
            sigs,
            locals: Vec::new(),
            scope: Vec::new(),
            calls: Vec::new(),
            depth: 0,
            params: sig.params.len(),
        };
        for p in &sig.params {
            ck.bind(&p.name, p.ty);
        }
        ck
    }

    fn bind(&mut self, name: &str, ty: Type) -> usize {
        let slot = self.locals.len();
        self.locals.push(Local {
            name: name.to_string(),
            ty,
        });
        self.scope.push((name.to_string(), slot));
        slot
    }

    fn err(&self, pos: Pos, msg: impl Into<String>) -> SpecError {
        SpecError::new(self.file, pos, msg)
    }

    /// A block: its `let`s, then its value.
    pub(crate) fn block(&mut self, blk: &syn::Block) -> Result<TExpr> {
        let mark = self.scope.len();
        let mut lets: Vec<(LetPat, TExpr)> = Vec::new();
        let mut result = None;
        let n = blk.stmts.len();
        for (i, st) in blk.stmts.iter().enumerate() {
            match st {
                syn::Stmt::Local(local) => {
                    if i + 1 == n {
                        return Err(err_at(
                            self.file,
                            local.span(),
                            "a block ends with its value, not with `let`",
                        ));
                    }
                    if let Some(attr) = local.attrs.first() {
                        return Err(err_at(
                            self.file,
                            attr.span(),
                            "attributes are not part of the spec language here",
                        ));
                    }
                    let Some(init) = &local.init else {
                        return Err(err_at(
                            self.file,
                            local.span(),
                            "`let` needs a value: `let x = ..;`",
                        ));
                    };
                    if let Some((else_tok, _)) = &init.diverge {
                        return Err(err_at(
                            self.file,
                            else_tok.span,
                            "`let .. else` is not part of the spec language",
                        ));
                    }
                    let value = self.expr(&init.expr)?;
                    let pat = self.let_pattern(&local.pat, &value)?;
                    lets.push((pat, value));
                }
                syn::Stmt::Expr(e, None) if i + 1 == n => {
                    result = Some(self.expr(e)?);
                }
                syn::Stmt::Expr(e, Some(semi)) if i + 1 == n => {
                    let _ = e;
                    return Err(err_at(
                        self.file,
                        semi.span,
                        "remove this `;`: a block ends with its value",
                    ));
                }
                other => {
                    return Err(err_at(
                        self.file,
                        other.span(),
                        "expected `let name = ..;` or the block's final value",
                    ))
                }
            }
        }
        self.scope.truncate(mark);
        let Some(mut out) = result else {
            return Err(self.err(
                Pos::of(blk.brace_token.span.close()),
                "the block has no value: expected an expression before `}`",
            ));
        };
        for (pat, value) in lets.into_iter().rev() {
            // The value of the block is its final expression: errors about it point there.
            let pos = out.pos;
            out = TExpr {
                ty: out.ty,
                pos,
                kind: TKind::Let(pat, b(value), b(out)),
            };
        }
        Ok(out)
    }

    fn let_pattern(&mut self, pat: &syn::Pat, value: &TExpr) -> Result<LetPat> {
        match pat {
            syn::Pat::Ident(pi)
                if pi.by_ref.is_none() && pi.mutability.is_none() && pi.subpat.is_none() =>
            {
                let name = ident_name(self.file, &pi.ident)?;
                Ok(LetPat::Bind(self.bind(&name, value.ty)))
            }
            syn::Pat::Type(pt) => {
                let ty = parse_type(self.file, &pt.ty)?;
                if ty != value.ty {
                    return Err(err_at(
                        self.file,
                        pt.ty.span(),
                        format!("the value has type {}, not {}", value.ty.name(), ty.name()),
                    ));
                }
                self.let_pattern(&pt.pat, value)
            }
            syn::Pat::Tuple(t) if t.elems.len() == 2 => {
                if value.ty != Type::Quat {
                    return Err(err_at(
                        self.file,
                        t.span(),
                        format!(
                            "`let (s, v) = ..` takes a Quat apart, found {}",
                            value.ty.name()
                        ),
                    ));
                }
                let mut names = Vec::new();
                for p in &t.elems {
                    match p {
                        syn::Pat::Ident(pi)
                            if pi.by_ref.is_none()
                                && pi.mutability.is_none()
                                && pi.subpat.is_none() =>
                        {
                            names.push(ident_name(self.file, &pi.ident)?)
                        }
                        _ => return Err(err_at(self.file, p.span(), "expected a name")),
                    }
                }
                let s = self.bind(&names[0], Type::Scalar);
                let v = self.bind(&names[1], Type::Vec3);
                Ok(LetPat::Parts(s, v))
            }
            other => Err(err_at(
                self.file,
                other.span(),
                "expected `let name = ..` or `let (s, v) = ..`",
            )),
        }
    }

    /// An expression, no deeper than [`MAX_DEPTH`].
    pub(crate) fn expr(&mut self, e: &syn::Expr) -> Result<TExpr> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(err_at(
                self.file,
                e.span(),
                format!(
                    "this expression is more than {MAX_DEPTH} operations deep: the generator \
                     recurses through each level; bind parts of it with `let`"
                ),
            ));
        }
        let out = self.expr_at(e);
        self.depth -= 1;
        out
    }

    fn expr_at(&mut self, e: &syn::Expr) -> Result<TExpr> {
        let pos = Pos::of(e.span());
        let mk = |ty, kind| TExpr { ty, pos, kind };
        match e {
            syn::Expr::Lit(l) => {
                let (digits, suffix, span) = match &l.lit {
                    syn::Lit::Int(i) => (i.base10_digits().to_string(), i.suffix().to_string(), i.span()),
                    syn::Lit::Float(f) => (f.base10_digits().to_string(), f.suffix().to_string(), f.span()),
                    _ => return Err(err_at(self.file, l.span(), "expected a number")),
                };
                if !suffix.is_empty() {
                    return Err(err_at(self.file, span, "numbers in a spec take no type suffix"));
                }
                let r = Rational::parse_decimal(&digits)
                    .ok_or_else(|| err_at(self.file, span, "this number is too large or too precise for an exact constant"))?;
                Ok(mk(Type::Scalar, TKind::Num(r)))
            }
            syn::Expr::Path(p) => {
                let Some(id) = p.path.get_ident().filter(|_| p.qself.is_none()) else {
                    return Err(err_at(self.file, p.span(), "expected a name"));
                };
                let name = id.to_string();
                if let Some(&(_, slot)) = self.scope.iter().rev().find(|(n, _)| *n == name) {
                    return Ok(mk(self.locals[slot].ty, TKind::Local(slot)));
                }
                if self.sigs.iter().any(|s| s.name == name) {
                    return Err(self.err(pos, format!("`{name}` is an entry: call it as `{name}(..)`")));
                }
                Err(self.err(pos, format!("unknown name `{name}`")))
            }
            syn::Expr::Paren(p) => {
                let mut inner = self.expr(&p.expr)?;
                inner.pos = pos;
                Ok(inner)
            }
            syn::Expr::Group(g) => self.expr(&g.expr),
            syn::Expr::Unary(u) => {
                let x = self.expr(&u.expr)?;
                match u.op {
                    syn::UnOp::Neg(_) if x.ty.is_numeric() => Ok(mk(x.ty, TKind::Neg(b(x)))),
                    syn::UnOp::Not(_) if x.ty == Type::Bool => Ok(mk(Type::Bool, TKind::Not(b(x)))),
                    syn::UnOp::Neg(_) => Err(self.err(pos, "cannot negate a Bool: use `!`")),
                    syn::UnOp::Not(_) => Err(self.err(pos, format!("`!` takes a Bool, found {}", x.ty.name()))),
                    _ => Err(self.err(pos, "`*` dereference is not part of the spec language")),
                }
            }
            syn::Expr::Binary(bin) => self.binary(bin),
            syn::Expr::Call(c) => self.call(c),
            syn::Expr::Field(f) => self.field(f),
            syn::Expr::Tuple(t) => {
                if t.elems.len() != 2 {
                    return Err(self.err(pos, "a tuple is a quaternion `(s, v)`: expected two elements"));
                }
                let s = self.expr(&t.elems[0])?;
                let v = self.expr(&t.elems[1])?;
                if s.ty != Type::Scalar || v.ty != Type::Vec3 {
                    return Err(self.err(
                        pos,
                        format!(
                            "a quaternion `(s, v)` takes a Scalar and a Vec3, found ({}, {})",
                            s.ty.name(),
                            v.ty.name()
                        ),
                    ));
                }
                Ok(mk(Type::Quat, TKind::MakeQuat(b(s), b(v))))
            }
            syn::Expr::Array(a) => self.array(a),
            syn::Expr::If(i) => self.if_expr(i),
            syn::Expr::Block(bl) => {
                if bl.label.is_some() {
                    return Err(self.err(pos, "labels are not part of the spec language"));
                }
                self.block(&bl.block)
            }
            syn::Expr::MethodCall(m) => Err(err_at(
                self.file,
                m.method.span(),
                format!("method calls are not part of the spec language: write `{}(x, ..)`", m.method),
            )),
            _ => Err(self.err(pos, "unsupported expression: the spec language has numbers, names, operators, calls, fields, `(s, v)`, `[..]`, `if` and blocks")),
        }
    }

    fn binary(&mut self, bin: &syn::ExprBinary) -> Result<TExpr> {
        use syn::BinOp as B;
        let pos = Pos::of(bin.span());
        let op_pos = Pos::of(bin.op.span());
        let a = self.expr(&bin.left)?;
        let c = self.expr(&bin.right)?;
        let (ta, tc) = (a.ty, c.ty);
        let mk = |ty, kind| Ok(TExpr { ty, pos, kind });
        let names = format!("{} and {}", ta.name(), tc.name());
        match bin.op {
            B::Add(_) | B::Sub(_) => {
                let sub = matches!(bin.op, B::Sub(_));
                let verb = if sub { "subtract" } else { "add" };
                if ta == tc && ta.is_numeric() {
                    return mk(
                        ta,
                        if sub {
                            TKind::Sub(b(a), b(c))
                        } else {
                            TKind::Add(b(a), b(c))
                        },
                    );
                }
                let is_mat = |t: Type| matches!(t, Type::Mat3 | Type::Mat4);
                if ta == Type::Scalar && is_mat(tc) {
                    return mk(
                        tc,
                        TKind::ScalarMat {
                            sub,
                            scalar_left: true,
                            s: b(a),
                            m: b(c),
                        },
                    );
                }
                if is_mat(ta) && tc == Type::Scalar {
                    return mk(
                        ta,
                        TKind::ScalarMat {
                            sub,
                            scalar_left: false,
                            s: b(c),
                            m: b(a),
                        },
                    );
                }
                Err(self.err(op_pos, format!("cannot {verb} {names}")))
            }
            B::Mul(_) => {
                if ta == Type::Scalar && tc.is_numeric() {
                    return mk(
                        tc,
                        TKind::Scale {
                            scalar_left: true,
                            s: b(a),
                            x: b(c),
                        },
                    );
                }
                if tc == Type::Scalar && ta.is_numeric() {
                    return mk(
                        ta,
                        TKind::Scale {
                            scalar_left: false,
                            s: b(c),
                            x: b(a),
                        },
                    );
                }
                let out = match (ta, tc) {
                    (Type::Mat3, Type::Vec3) => Some(Type::Vec3),
                    (Type::Mat3, Type::Mat3) => Some(Type::Mat3),
                    (Type::Row3, Type::Vec3) => Some(Type::Scalar),
                    (Type::Vec3, Type::Row3) => Some(Type::Mat3),
                    (Type::Row3, Type::Mat3) => Some(Type::Row3),
                    (Type::Mat4, Type::Quat) => Some(Type::Quat),
                    (Type::Mat4, Type::Mat4) => Some(Type::Mat4),
                    _ => None,
                };
                match out {
                    Some(t) => mk(t, TKind::Product(b(a), b(c))),
                    None if ta == Type::Quat && tc == Type::Quat => Err(self.err(
                        op_pos,
                        "cannot multiply Quat by Quat with `*`: write `mul(a, b)` for the Hamilton product",
                    )),
                    None => Err(self.err(op_pos, format!("cannot multiply {names}"))),
                }
            }
            B::Div(_) => {
                if tc == Type::Scalar && ta.is_numeric() {
                    return mk(ta, TKind::Div(b(a), b(c)));
                }
                Err(self.err(
                    op_pos,
                    format!(
                        "cannot divide {} by {}: the divisor must be a Scalar",
                        ta.name(),
                        tc.name()
                    ),
                ))
            }
            B::Lt(_) | B::Le(_) | B::Gt(_) | B::Ge(_) | B::Eq(_) | B::Ne(_) => {
                let op = match bin.op {
                    B::Lt(_) => CmpOp::Lt,
                    B::Le(_) => CmpOp::Le,
                    B::Gt(_) => CmpOp::Gt,
                    B::Ge(_) => CmpOp::Ge,
                    B::Eq(_) => CmpOp::Eq,
                    _ => CmpOp::Ne,
                };
                if ta == Type::Scalar && tc == Type::Scalar {
                    return mk(Type::Bool, TKind::Cmp(op, b(a), b(c)));
                }
                Err(self.err(
                    op_pos,
                    format!("`{}` compares two Scalars, found {names}", op.symbol()),
                ))
            }
            B::And(_) | B::Or(_) => {
                if ta == Type::Bool && tc == Type::Bool {
                    let and = matches!(bin.op, B::And(_));
                    return mk(
                        Type::Bool,
                        if and {
                            TKind::And(b(a), b(c))
                        } else {
                            TKind::Or(b(a), b(c))
                        },
                    );
                }
                Err(self.err(
                    op_pos,
                    format!("`&&` and `||` take two Bools, found {names}"),
                ))
            }
            _ => Err(self.err(
                op_pos,
                "this operator is not part of the spec language: use + - * / comparisons && || !",
            )),
        }
    }

    /// `jacobian(e, p)`: `p` a parameter, `e` an expression of the parameters (a `let` bound
    /// before would not move with `p`), both a Scalar, Vec3 or Quat; the result has a row for
    /// each of `e`'s coordinates and a column for each of `p`'s (3 for a quaternion).
    fn jacobian(&mut self, pos: Pos, args: Vec<TExpr>) -> Result<TExpr> {
        let [e, p] = <[TExpr; 2]>::try_from(args).map_err(|a| {
            self.err(
                pos,
                format!(
                    "`jacobian` takes an expression and a parameter, found {} arguments",
                    a.len()
                ),
            )
        })?;
        let TKind::Local(slot) = p.kind else {
            return Err(self.err(
                p.pos,
                "the second argument of `jacobian` must be a parameter",
            ));
        };
        if slot >= self.params {
            return Err(self.err(
                p.pos,
                format!(
                    "`{}` is a `let` binding: `jacobian` differentiates with respect to a \
                     parameter",
                    self.locals[slot].name
                ),
            ));
        }
        if let Some(l) = first_let_read(&e, self.params) {
            return Err(self.err(
                l.pos,
                format!(
                    "`jacobian` differentiates an expression of the parameters, and `{}` is a \
                     `let` binding: write its value in place",
                    match l.kind {
                        TKind::Local(s) => self.locals[s].name.as_str(),
                        _ => "",
                    }
                ),
            ));
        }
        let Some(ty) = e.ty.jacobian(p.ty) else {
            let bad = if e.ty.jacobian(Type::Scalar).is_none() {
                &e
            } else {
                &p
            };
            return Err(self.err(
                bad.pos,
                format!(
                    "`jacobian` differentiates a Scalar, Vec3 or Quat with respect to a \
                     Scalar, Vec3 or Quat, found {}",
                    bad.ty.name()
                ),
            ));
        };
        Ok(TExpr {
            ty,
            pos,
            kind: TKind::Builtin(Builtin::Jacobian, vec![e, p]),
        })
    }

    fn call(&mut self, c: &syn::ExprCall) -> Result<TExpr> {
        let pos = Pos::of(c.span());
        let name = match &*c.func {
            syn::Expr::Path(p) if p.qself.is_none() && p.path.get_ident().is_some() => p
                .path
                .get_ident()
                .map(|i| i.to_string())
                .unwrap_or_default(),
            other => return Err(err_at(self.file, other.span(), "expected a function name")),
        };
        let mut args = Vec::new();
        for a in &c.args {
            args.push(self.expr(a)?);
        }
        if name == "jacobian" && !self.sigs.iter().any(|s| s.name == name) {
            return self.jacobian(pos, args);
        }
        let tys: Vec<Type> = args.iter().map(|a| a.ty).collect();
        let found = tys.iter().map(|t| t.name()).collect::<Vec<_>>().join(", ");
        if let Some(idx) = self.sigs.iter().position(|s| s.name == name) {
            let sig = &self.sigs[idx];
            let want: Vec<Type> = sig.params.iter().map(|p| p.ty).collect();
            if want == tys {
                self.calls.push((idx, pos));
                return Ok(TExpr {
                    ty: sig.ret,
                    pos,
                    kind: TKind::Call(idx, args),
                });
            }
            if let Some((bi, ty)) = builtin(&name, &tys) {
                return Ok(TExpr {
                    ty,
                    pos,
                    kind: TKind::Builtin(bi, args),
                });
            }
            let expected = want.iter().map(|t| t.name()).collect::<Vec<_>>().join(", ");
            return Err(self.err(
                pos,
                format!("wrong arguments for `{name}`: expected ({expected}), found ({found})"),
            ));
        }
        if let Some((bi, ty)) = builtin(&name, &tys) {
            return Ok(TExpr {
                ty,
                pos,
                kind: TKind::Builtin(bi, args),
            });
        }
        if let Some(f) = Func::ALL.iter().find(|f| f.name() == name) {
            return Err(self.err(
                pos,
                format!(
                    "`{name}` takes {} Scalar argument{}, found ({found})",
                    f.arity(),
                    if f.arity() == 1 { "" } else { "s" }
                ),
            ));
        }
        if let Some(sig) = BUILTIN_SIGNATURES.iter().find(|(n, _)| *n == name) {
            return Err(self.err(
                pos,
                format!(
                    "wrong arguments for `{name}`: expected {}, found ({found})",
                    sig.1
                ),
            ));
        }
        Err(self.err(pos, format!("unknown function `{name}`")))
    }

    fn field(&mut self, f: &syn::ExprField) -> Result<TExpr> {
        let pos = Pos::of(f.member.span());
        let base = self.expr(&f.base)?;
        let syn::Member::Named(id) = &f.member else {
            return Err(self.err(pos, "expected a named field: .s .v .x .y .z or .rIJ"));
        };
        let name = id.to_string();
        let (field, ty) = match (base.ty, name.as_str()) {
            (Type::Quat, "s") => (Field::S, Type::Scalar),
            (Type::Quat, "v") => (Field::V, Type::Vec3),
            (Type::Vec3 | Type::Row3, "x") => (Field::Comp(0), Type::Scalar),
            (Type::Vec3 | Type::Row3, "y") => (Field::Comp(1), Type::Scalar),
            (Type::Vec3 | Type::Row3, "z") => (Field::Comp(2), Type::Scalar),
            (Type::Mat3, n) if n.len() == 3 && n.starts_with('r') => {
                let d: Vec<u32> = n[1..].chars().filter_map(|c| c.to_digit(10)).collect();
                if d.len() == 2 && (1..=3).contains(&d[0]) && (1..=3).contains(&d[1]) {
                    (
                        Field::Entry(d[0] as usize - 1, d[1] as usize - 1),
                        Type::Scalar,
                    )
                } else {
                    return Err(self.err(
                        pos,
                        format!("no field `{n}` on Mat3: entries are .r11 to .r33"),
                    ));
                }
            }
            (t, n) => {
                let have = match t {
                    Type::Quat => ".s and .v",
                    Type::Vec3 | Type::Row3 => ".x, .y and .z",
                    Type::Mat3 => ".r11 to .r33",
                    _ => "no fields",
                };
                return Err(self.err(
                    pos,
                    format!("no field `{n}` on {}: it has {have}", t.name()),
                ));
            }
        };
        Ok(TExpr {
            ty,
            pos: Pos::of(f.span()),
            kind: TKind::Field(b(base), field),
        })
    }

    fn array(&mut self, a: &syn::ExprArray) -> Result<TExpr> {
        let pos = Pos::of(a.span());
        let rows: Vec<&syn::ExprArray> = a
            .elems
            .iter()
            .filter_map(|e| match e {
                syn::Expr::Array(r) => Some(r),
                _ => None,
            })
            .collect();
        if rows.len() == a.elems.len() && !rows.is_empty() {
            if rows.len() == 3 && rows.iter().all(|r| r.elems.len() == 3) {
                let mut out = Vec::new();
                for r in &rows {
                    for e in &r.elems {
                        let t = self.expr(e)?;
                        if t.ty != Type::Scalar {
                            return Err(self.err(
                                t.pos,
                                format!("a 3x3 matrix holds Scalars, found {}", t.ty.name()),
                            ));
                        }
                        out.push(t);
                    }
                }
                return Ok(TExpr {
                    ty: Type::Mat3,
                    pos,
                    kind: TKind::MakeMat3(out),
                });
            }
            if rows.len() == 2 && rows.iter().all(|r| r.elems.len() == 2) {
                let want = [Type::Scalar, Type::Row3, Type::Vec3, Type::Mat3];
                let what = [
                    "the scalar block",
                    "the row block",
                    "the column block",
                    "the 3x3 block",
                ];
                let mut blocks = Vec::new();
                for (k, e) in rows.iter().flat_map(|r| r.elems.iter()).enumerate() {
                    let t = self.expr(e)?;
                    if t.ty != want[k] {
                        return Err(self.err(
                            t.pos,
                            format!(
                                "in a block matrix [[a, r], [c, M]], {} must be {}, found {}",
                                what[k],
                                want[k].name(),
                                t.ty.name()
                            ),
                        ));
                    }
                    blocks.push(t);
                }
                let mut it = blocks.into_iter();
                let (s, r, c, m) = match (it.next(), it.next(), it.next(), it.next()) {
                    (Some(s), Some(r), Some(c), Some(m)) => (s, r, c, m),
                    _ => return Err(self.err(pos, "expected four blocks")),
                };
                return Ok(TExpr {
                    ty: Type::Mat4,
                    pos,
                    kind: TKind::MakeMat4(b(s), b(r), b(c), b(m)),
                });
            }
            return Err(self.err(
                pos,
                "a nested array is a 3x3 matrix [[..; 3]; 3] or a block matrix [[a, r], [c, M]]",
            ));
        }
        if a.elems.len() != 3 {
            return Err(self.err(
                pos,
                format!("a vector has 3 components, found {}", a.elems.len()),
            ));
        }
        let mut out = Vec::new();
        for e in &a.elems {
            let t = self.expr(e)?;
            if t.ty != Type::Scalar {
                return Err(self.err(
                    t.pos,
                    format!("a vector holds Scalars, found {}", t.ty.name()),
                ));
            }
            out.push(t);
        }
        Ok(TExpr {
            ty: Type::Vec3,
            pos,
            kind: TKind::MakeVec(out),
        })
    }

    fn if_expr(&mut self, i: &syn::ExprIf) -> Result<TExpr> {
        let pos = Pos::of(i.if_token.span);
        let cond = self.expr(&i.cond)?;
        if cond.ty != Type::Bool {
            return Err(self.err(
                cond.pos,
                format!("an `if` condition must be Bool, found {}", cond.ty.name()),
            ));
        }
        let then = self.block(&i.then_branch)?;
        let Some((_, els)) = &i.else_branch else {
            return Err(self.err(pos, "an `if` needs an `else`: both branches give the value"));
        };
        let els = self.expr(els)?;
        if then.ty != els.ty {
            return Err(self.err(
                els.pos,
                format!(
                    "the branches of `if` differ in type: {} and {}",
                    then.ty.name(),
                    els.ty.name()
                ),
            ));
        }
        Ok(TExpr {
            ty: then.ty,
            pos,
            kind: TKind::If(b(cond), b(then), b(els)),
        })
    }
}

const BUILTIN_SIGNATURES: &[(&str, &str)] = &[
    ("dot", "(Vec3, Vec3) or (Quat, Quat)"),
    ("cross", "(Vec3, Vec3)"),
    ("skew", "(Vec3)"),
    ("norm", "(Vec3) or (Quat)"),
    ("transpose", "(Vec3), (Row3), (Mat3) or (Mat4)"),
    ("is_finite", "(Scalar)"),
    ("eps", "()"),
    ("min_positive", "()"),
    ("unlikely", "(Bool)"),
    ("jacobian", "(expression, parameter)"),
];

/// The first read in `e` of a `let` binding (a slot from `params` on) bound outside `e`.
fn first_let_read(e: &TExpr, params: usize) -> Option<&TExpr> {
    fn bound(e: &TExpr, out: &mut Vec<usize>) {
        match &e.kind {
            TKind::Let(LetPat::Bind(s), ..) => out.push(*s),
            TKind::Let(LetPat::Parts(s, v), ..) => out.extend([*s, *v]),
            _ => {}
        }
        e.children().into_iter().for_each(|c| bound(c, out));
    }
    fn find<'e>(e: &'e TExpr, params: usize, inner: &[usize]) -> Option<&'e TExpr> {
        if matches!(e.kind, TKind::Local(s) if s >= params && !inner.contains(&s)) {
            return Some(e);
        }
        e.children()
            .into_iter()
            .find_map(|c| find(c, params, inner))
    }
    let mut inner = Vec::new();
    bound(e, &mut inner);
    find(e, params, &inner)
}

/// Resolves a built-in function by name and argument types.
fn builtin(name: &str, tys: &[Type]) -> Option<(Builtin, Type)> {
    use Type::*;
    if let Some(f) = Func::ALL.iter().find(|f| f.name() == name) {
        return (tys.len() == f.arity() && tys.iter().all(|t| *t == Scalar))
            .then_some((Builtin::Scalar(*f), Scalar));
    }
    Some(match (name, tys) {
        ("dot", [Vec3, Vec3]) | ("dot", [Quat, Quat]) => (Builtin::Dot, Scalar),
        ("cross", [Vec3, Vec3]) => (Builtin::Cross, Vec3),
        ("skew", [Vec3]) => (Builtin::Skew, Mat3),
        ("norm", [Vec3]) | ("norm", [Quat]) => (Builtin::Norm, Scalar),
        ("transpose", [Vec3]) => (Builtin::Transpose, Row3),
        ("transpose", [Row3]) => (Builtin::Transpose, Vec3),
        ("transpose", [Mat3]) => (Builtin::Transpose, Mat3),
        ("transpose", [Mat4]) => (Builtin::Transpose, Mat4),
        ("is_finite", [Scalar]) => (Builtin::IsFinite, Bool),
        ("eps", []) => (Builtin::TypeConst(TypeConst::Eps), Scalar),
        ("min_positive", []) => (Builtin::TypeConst(TypeConst::MinPositive), Scalar),
        ("unlikely", [Bool]) => (Builtin::Unlikely, Bool),
        _ => return None,
    })
}
