//! From spec text to the typed model: parsing with syn, name resolution and type checking.
//!
//! The spec is a file of Rust-syntax `fn` items. Every error is a [`SpecError`] with the file,
//! line and column; nothing here panics on bad input.

use proc_macro2::Span;
use syn::punctuated::Punctuated;
use syn::spanned::Spanned;

use crate::error::{Pos, SpecError};
use crate::model::*;
use crate::rational::Rational;

type Result<T> = std::result::Result<T, SpecError>;

/// Names the generator uses itself, which entries may not take.
const RESERVED_ENTRY_NAMES: &[&str] = &["math", "table", "sv", "vs", "f32", "f64", "Some", "None"];

/// Names parameters may not take: generated code uses them (`Some` and `None` cannot be bound).
const RESERVED_PARAM_NAMES: &[&str] = &["math", "Some", "None"];

/// Parses a spec from raw bytes (reporting invalid UTF-8 with its position).
pub fn parse_spec_bytes(file: &str, bytes: &[u8]) -> Result<Spec> {
    match std::str::from_utf8(bytes) {
        Ok(text) => parse_spec(file, text),
        Err(e) => {
            let good = &bytes[..e.valid_up_to()];
            // The prefix is valid UTF-8 by construction.
            let text = std::str::from_utf8(good).unwrap_or("");
            let line = text.matches('\n').count() + 1;
            let col = text.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            Err(SpecError::new(
                file,
                Pos::new(line, col),
                "the spec is not valid UTF-8 here",
            ))
        }
    }
}

/// The deepest nesting of brackets the spec may have: syn's parse recurses through each.
pub const MAX_NESTING: usize = 256;

/// The deepest an expression of the spec may be, counted in operations from its root (a sum of
/// n terms is n deep): the check, the expansion, the emitter and prettyplease recurse through
/// each level.
pub const MAX_DEPTH: usize = 1000;

/// Parses and checks a spec (on a thread with room for its recursion: [`crate::stack`]).
pub fn parse_spec(file: &str, source: &str) -> Result<Spec> {
    crate::stack::on_big_stack(|| parse_spec_here(file, source))
}

/// The line and column of the first bracket that opens deeper than [`MAX_NESTING`], outside
/// comments, strings and character literals.
fn too_deep_bracket(source: &str) -> Option<Pos> {
    let chars: Vec<char> = source.chars().collect();
    let (mut line, mut col, mut depth) = (1, 1, 0usize);
    let mut i = 0;
    let advance = |i: &mut usize, line: &mut usize, col: &mut usize| {
        if chars.get(*i) == Some(&'\n') {
            *line += 1;
            *col = 1;
        } else {
            *col += 1;
        }
        *i += 1;
    };
    while i < chars.len() {
        let (c, next) = (chars[i], chars.get(i + 1).copied());
        match (c, next) {
            ('/', Some('/')) => {
                while i < chars.len() && chars[i] != '\n' {
                    advance(&mut i, &mut line, &mut col);
                }
                continue;
            }
            ('/', Some('*')) => {
                // Block comments nest in Rust.
                let mut open = 0usize;
                while i < chars.len() {
                    match (chars[i], chars.get(i + 1).copied()) {
                        ('/', Some('*')) => {
                            open += 1;
                            advance(&mut i, &mut line, &mut col);
                        }
                        ('*', Some('/')) => {
                            open -= 1;
                            advance(&mut i, &mut line, &mut col);
                            if open == 0 {
                                advance(&mut i, &mut line, &mut col);
                                break;
                            }
                        }
                        _ => {}
                    }
                    advance(&mut i, &mut line, &mut col);
                }
                continue;
            }
            ('"', _) => {
                advance(&mut i, &mut line, &mut col);
                while i < chars.len() && chars[i] != '"' {
                    if chars[i] == '\\' {
                        advance(&mut i, &mut line, &mut col);
                    }
                    advance(&mut i, &mut line, &mut col);
                }
            }
            ('(' | '[' | '{', _) => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Some(Pos::new(line, col));
                }
            }
            (')' | ']' | '}', _) => depth = depth.saturating_sub(1),
            _ => {}
        }
        advance(&mut i, &mut line, &mut col);
    }
    None
}

fn parse_spec_here(file: &str, source: &str) -> Result<Spec> {
    if let Some(pos) = too_deep_bracket(source) {
        return Err(SpecError::new(
            file,
            pos,
            format!(
                "brackets nest more than {MAX_NESTING} deep here: the generator parses each level \
                 by recursion; bind inner parts with `let`"
            ),
        ));
    }
    if source.trim().is_empty() {
        return Err(SpecError::new(
            file,
            Pos::new(1, 1),
            "the spec is empty: expected at least one entry `fn name(..) -> Type { .. }`",
        ));
    }
    let ast = syn::parse_file(source).map_err(|e| file_error(file, source, &e))?;
    let lines: Vec<&str> = source.lines().collect();
    if ast.items.is_empty() {
        return Err(SpecError::new(
            file,
            Pos::new(1, 1),
            "the spec has no entries: expected `fn name(..) -> Type { .. }`",
        ));
    }
    if let Some(attr) = ast.attrs.first() {
        return Err(err_at(
            file,
            attr.span(),
            "inner attributes are not part of the spec language",
        ));
    }

    // Pass 1: signatures and attributes.
    let mut sigs: Vec<Sig> = Vec::new();
    for item in &ast.items {
        let syn::Item::Fn(f) = item else {
            return Err(err_at(
                file,
                item.span(),
                "expected an entry `fn name(..) -> Type { .. }`",
            ));
        };
        let sig = signature(file, f)?;
        if let Some(prev) = sigs.iter().find(|s| s.name == sig.name) {
            return Err(SpecError::new(
                file,
                sig.pos,
                format!(
                    "duplicate entry `{}`: first defined at line {}",
                    sig.name, prev.pos.line
                ),
            ));
        }
        sigs.push(sig);
    }
    // Checked variants must not collide with entries or with each other.
    for (i, s) in sigs.iter().enumerate() {
        if let Some((name, pos, _)) = &s.checked {
            let clash = sigs.iter().any(|o| &o.name == name)
                || sigs[..i]
                    .iter()
                    .any(|o| o.checked.as_ref().is_some_and(|c| &c.0 == name));
            if clash {
                return Err(SpecError::new(
                    file,
                    *pos,
                    format!("`{name}` is already the name of another generated function"),
                ));
            }
        }
    }

    // Pass 2: bodies, claims and guards.
    let mut entries = Vec::new();
    let mut calls: Vec<Vec<(usize, Pos)>> = Vec::new();
    for (idx, (item, sig)) in ast.items.iter().zip(&sigs).enumerate() {
        let syn::Item::Fn(f) = item else {
            return Err(internal(file));
        };
        let mut ck = Checker::new(file, &sigs, idx, sig);
        let body = ck.block(&f.block)?;
        if body.ty != sig.ret {
            return Err(SpecError::new(
                file,
                body.pos,
                format!(
                    "the body of `{}` has type {}, but the entry returns {}",
                    sig.name,
                    body.ty.name(),
                    sig.ret.name()
                ),
            ));
        }
        let body_calls = std::mem::take(&mut ck.calls);
        let checked = match &sig.checked {
            Some((name, pos, guard)) => {
                let g = ck.expr(guard)?;
                if g.ty != Type::Bool {
                    return Err(SpecError::new(
                        file,
                        g.pos,
                        format!("the guard of `{name}` must be Bool, found {}", g.ty.name()),
                    ));
                }
                Some(Checked {
                    name: name.clone(),
                    pos: *pos,
                    guard: g,
                    text: source_text(guard),
                })
            }
            None => None,
        };
        let mut all_calls = body_calls;
        all_calls.append(&mut ck.calls);
        let mut claims = Vec::new();
        for c in &sig.claims {
            let t = ck.expr(c)?;
            if t.ty != sig.ret {
                return Err(SpecError::new(
                    file,
                    t.pos,
                    format!(
                        "`{}` returns {}, but the claim `#[equals(..)]` has type {}",
                        sig.name,
                        sig.ret.name(),
                        t.ty.name()
                    ),
                ));
            }
            claims.push(t);
        }
        ck.calls.clear();
        calls.push(all_calls);
        entries.push(Entry {
            name: sig.name.clone(),
            pos: sig.pos,
            row: sig.row,
            doc: sig.doc.clone(),
            kind: sig.kind,
            unit: sig.unit.clone(),
            claims,
            checked,
            params: sig.params.clone(),
            ret: sig.ret,
            locals: ck.locals,
            body,
            formula: formula_text(&lines, &f.block),
        });
    }
    check_cycles(file, &entries, &calls)?;
    check_expansion_size(file, &entries, &calls)?;
    check_inlined_depth(file, &entries, &calls)?;
    Ok(Spec {
        file: file.to_string(),
        source: source.to_string(),
        entries,
    })
}

fn internal(file: &str) -> SpecError {
    SpecError::new(
        file,
        Pos::new(1, 1),
        "internal error: an item changed between passes",
    )
}

/// Just after the last character of the spec that is not whitespace.
fn end_pos(source: &str) -> Pos {
    let text = source.trim_end();
    let line = text.matches('\n').count() + 1;
    let col = text.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Pos::new(line, col)
}

fn syn_error(file: &str, end: Pos, e: &syn::Error) -> SpecError {
    // syn reports the end of its whole input with the call-site span, which has no source text.
    let pos = if e.span().source_text().is_none() {
        end
    } else {
        Pos::of(e.span())
    };
    let mut msg = e.to_string();
    // The end of a bracket group: the span is its closing bracket.
    if let Some(rest) = msg.strip_prefix("unexpected end of input") {
        if let Some(close) = e
            .span()
            .source_text()
            .filter(|t| matches!(t.as_str(), ")" | "]" | "}"))
        {
            msg = format!("unexpected `{close}`{rest}");
        }
    }
    SpecError::new(file, pos, msg)
}

/// An error of `syn::parse_file`: lexer errors (unbalanced brackets, unterminated comments)
/// and the end of the file get messages of their own.
fn file_error(file: &str, source: &str, e: &syn::Error) -> SpecError {
    // syn drops a byte order mark before it reads the file.
    let text = source.trim_start_matches('\u{feff}');
    if let Err(lex) = text.parse::<proc_macro2::TokenStream>() {
        let pos = Pos::of(lex.span());
        let line = text.split('\n').nth(pos.line - 1).unwrap_or("");
        let mut rest = line.chars().skip(pos.col - 1);
        let msg = match (rest.next(), rest.next()) {
            (Some(c @ ('(' | '[' | '{')), _) => format!(
                "this `{c}` is never closed: the spec is truncated or a closing bracket is missing"
            ),
            (Some(c @ (')' | ']' | '}')), _) => {
                format!("unbalanced `{c}`: it does not match the innermost open bracket")
            }
            (Some('/'), Some('*')) => "this `/*` comment is never closed".to_string(),
            (Some(c), _) => format!(
                "cannot read the spec at {c:?}: an unterminated string or character, or a character that is not Rust syntax"
            ),
            (None, _) => "cannot read the spec here".to_string(),
        };
        return SpecError::new(file, pos, msg);
    }
    let mut err = syn_error(file, end_pos(source), e);
    if e.span().source_text().is_none() {
        if let Some(rest) = err.message.strip_prefix("unexpected end of input") {
            err.message = format!("unexpected end of input: the spec is truncated{rest}");
        }
    }
    err
}

/// The source text of an expression as written (one line, spaces folded).
fn source_text(e: &syn::Expr) -> String {
    let text = e.span().source_text().unwrap_or_else(|| quote_free_text(e));
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn quote_free_text(e: &syn::Expr) -> String {
    use quote::ToTokens;
    e.to_token_stream().to_string()
}

fn err_at(file: &str, span: Span, msg: impl Into<String>) -> SpecError {
    SpecError::new(file, Pos::of(span), msg)
}

/// An entry's signature and attributes, before its body is checked.
struct Sig {
    name: String,
    pos: Pos,
    row: Option<u32>,
    doc: Vec<String>,
    kind: EntryKind,
    unit: Vec<usize>,
    claims: Vec<syn::Expr>,
    checked: Option<(String, Pos, syn::Expr)>,
    params: Vec<Param>,
    ret: Type,
}

fn ident_name(file: &str, id: &syn::Ident) -> Result<String> {
    let s = id.to_string();
    if s.starts_with("r#") {
        return Err(err_at(
            file,
            id.span(),
            format!("raw identifier `{s}` is not allowed in a spec"),
        ));
    }
    Ok(s)
}

fn parse_type(file: &str, ty: &syn::Type) -> Result<Type> {
    if let syn::Type::Path(p) = ty {
        if p.qself.is_none() {
            if let Some(id) = p.path.get_ident() {
                if let Some(t) = Type::from_name(&id.to_string()) {
                    return Ok(t);
                }
            }
        }
    }
    Err(err_at(
        file,
        ty.span(),
        "unknown type: expected one of Scalar, Vec3, Row3, Quat, Mat3, Mat4, Bool",
    ))
}

/// The names a parameter's components get in generated code.
pub fn component_names(name: &str, ty: Type) -> Vec<String> {
    let suffixes: Vec<String> = match ty {
        Type::Scalar | Type::Bool => return vec![name.to_string()],
        Type::Vec3 | Type::Row3 => ["x", "y", "z"].iter().map(|s| s.to_string()).collect(),
        Type::Quat => ["s", "x", "y", "z"].iter().map(|s| s.to_string()).collect(),
        Type::Mat3 => (1..=3)
            .flat_map(|i| (1..=3).map(move |j| format!("{i}{j}")))
            .collect(),
        Type::Mat4 => {
            let c = ["s", "x", "y", "z"];
            c.iter()
                .flat_map(|i| c.iter().map(move |j| format!("{i}{j}")))
                .collect()
        }
    };
    suffixes.iter().map(|s| format!("{name}_{s}")).collect()
}

/// A name the generated code gives values (`t0`, `t1`, ..) or out-of-line arms (`cold0`, ..) of
/// its own.
fn is_temp_name(s: &str) -> bool {
    ["t", "cold"].iter().any(|p| {
        s.strip_prefix(p)
            .is_some_and(|n| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()))
    })
}

fn signature(file: &str, f: &syn::ItemFn) -> Result<Sig> {
    let s = &f.sig;
    let name = ident_name(file, &s.ident)?;
    let pos = Pos::of(s.ident.span());
    if RESERVED_ENTRY_NAMES.contains(&name.as_str()) || is_temp_name(&name) {
        return Err(SpecError::new(
            file,
            pos,
            format!("`{name}` is reserved for generated items: choose another entry name"),
        ));
    }
    if s.constness.is_some() || s.asyncness.is_some() || s.unsafety.is_some() || s.abi.is_some() {
        return Err(err_at(
            file,
            s.fn_token.span,
            "an entry is a plain `fn`: no const, async, unsafe or extern",
        ));
    }
    if !s.generics.params.is_empty() || s.generics.where_clause.is_some() {
        return Err(err_at(
            file,
            s.generics.span(),
            "entries take no generic parameters",
        ));
    }
    if let Some(v) = &s.variadic {
        return Err(err_at(
            file,
            v.span(),
            "entries take no variadic parameters",
        ));
    }
    let public = match &f.vis {
        syn::Visibility::Public(_) => true,
        syn::Visibility::Inherited => false,
        other => {
            return Err(err_at(
                file,
                other.span(),
                "an entry is either `pub fn` or `fn`",
            ))
        }
    };

    let mut params: Vec<Param> = Vec::new();
    for arg in &s.inputs {
        let syn::FnArg::Typed(pt) = arg else {
            return Err(err_at(file, arg.span(), "entries take no `self`"));
        };
        if let Some(attr) = pt.attrs.first() {
            return Err(err_at(file, attr.span(), "parameters take no attributes"));
        }
        let syn::Pat::Ident(pi) = &*pt.pat else {
            return Err(err_at(
                file,
                pt.pat.span(),
                "a parameter is a plain name: `name: Type`",
            ));
        };
        if pi.by_ref.is_some() || pi.mutability.is_some() || pi.subpat.is_some() {
            return Err(err_at(
                file,
                pi.span(),
                "a parameter is a plain name: `name: Type`",
            ));
        }
        let pname = ident_name(file, &pi.ident)?;
        let ppos = Pos::of(pi.ident.span());
        if is_temp_name(&pname) || RESERVED_PARAM_NAMES.contains(&pname.as_str()) {
            return Err(SpecError::new(
                file,
                ppos,
                format!("parameter name `{pname}` is reserved for generated code"),
            ));
        }
        if params.iter().any(|p| p.name == pname) {
            return Err(SpecError::new(
                file,
                ppos,
                format!("duplicate parameter `{pname}`"),
            ));
        }
        let ty = parse_type(file, &pt.ty)?;
        params.push(Param {
            name: pname,
            ty,
            pos: ppos,
        });
    }
    // Parameter components become variables of generated code: they must not collide.
    for p in &params {
        for q in &params {
            if p.name != q.name && component_names(&q.name, q.ty).contains(&p.name) {
                return Err(SpecError::new(
                    file,
                    p.pos,
                    format!(
                        "parameter `{}` collides with a component of parameter `{}` in generated code",
                        p.name, q.name
                    ),
                ));
            }
        }
    }
    let ret = match &s.output {
        syn::ReturnType::Type(_, t) => parse_type(file, t)?,
        syn::ReturnType::Default => {
            return Err(SpecError::new(
                file,
                Pos::end_of(s.paren_token.span.close()),
                "expected a return type `-> Type`",
            ))
        }
    };

    let mut row = None;
    let mut doc = Vec::new();
    let mut literal = false;
    let mut unit = Vec::new();
    let mut claims = Vec::new();
    let mut checked = None;
    for attr in &f.attrs {
        let path = attr.path();
        let aname = path.get_ident().map(|i| i.to_string()).unwrap_or_default();
        match aname.as_str() {
            "doc" => {
                if let syn::Meta::NameValue(nv) = &attr.meta {
                    if let syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }) = &nv.value {
                        let text = s.value();
                        doc.push(text.strip_prefix(' ').unwrap_or(&text).trim_end().to_string());
                        continue;
                    }
                }
                return Err(err_at(file, attr.span(), "expected a `///` doc comment"));
            }
            "row" => {
                let lit: syn::LitInt = attr
                    .parse_args()
                    .map_err(|e| syn_error(file, Pos::of(attr.span()), &e))?;
                let n: u32 = lit.base10_parse().unwrap_or(0);
                if !(1..=14).contains(&n) {
                    return Err(err_at(file, lit.span(), "a table row is a number from 1 to 14"));
                }
                if row.replace(n).is_some() {
                    return Err(err_at(file, attr.span(), "duplicate `#[row]` attribute"));
                }
            }
            "literal" => {
                if !matches!(attr.meta, syn::Meta::Path(_)) {
                    return Err(err_at(file, attr.span(), "`#[literal]` takes no arguments"));
                }
                literal = true;
            }
            "unit" => {
                let names = attr
                    .parse_args_with(Punctuated::<syn::Ident, syn::Token![,]>::parse_terminated)
                    .map_err(|e| syn_error(file, Pos::of(attr.span()), &e))?;
                for n in names {
                    let Some(i) = params.iter().position(|p| n == p.name) else {
                        return Err(err_at(file, n.span(), format!("`#[unit]` names `{n}`, which is not a parameter")));
                    };
                    if !matches!(params[i].ty, Type::Quat | Type::Vec3) {
                        return Err(err_at(file, n.span(), "`#[unit]` applies to Quat and Vec3 parameters"));
                    }
                    unit.push(i);
                }
            }
            "equals" => {
                let e: syn::Expr = attr
                    .parse_args()
                    .map_err(|e| syn_error(file, Pos::of(attr.span()), &e))?;
                claims.push(e);
            }
            "checked" => {
                let (id, guard) = attr
                    .parse_args_with(|input: syn::parse::ParseStream| {
                        let id: syn::Ident = input.parse()?;
                        input.parse::<syn::Token![,]>()?;
                        let guard: syn::Expr = input.parse()?;
                        Ok((id, guard))
                    })
                    .map_err(|e| syn_error(file, Pos::of(attr.span()), &e))?;
                let cname = ident_name(file, &id)?;
                if RESERVED_ENTRY_NAMES.contains(&cname.as_str()) || is_temp_name(&cname) {
                    return Err(err_at(file, id.span(), format!("`{cname}` is reserved for generated items")));
                }
                if checked.replace((cname, Pos::of(id.span()), guard)).is_some() {
                    return Err(err_at(file, attr.span(), "duplicate `#[checked]` attribute"));
                }
            }
            _ => {
                return Err(err_at(
                    file,
                    attr.span(),
                    format!(
                        "unknown attribute `{}`: expected `#[row(N)]`, `#[literal]`, `#[unit(..)]`, `#[equals(..)]` or `#[checked(name, guard)]`",
                        quote::ToTokens::to_token_stream(path).to_string().replace(' ', "")
                    ),
                ))
            }
        }
    }
    let kind = if public {
        if literal {
            return Err(SpecError::new(
                file,
                pos,
                "a `#[literal]` entry is the table's form as written and cannot be `pub`",
            ));
        }
        EntryKind::Public
    } else if literal {
        EntryKind::Literal
    } else if !claims.is_empty() {
        EntryKind::Claim
    } else {
        EntryKind::Helper
    };
    if checked.is_some() && kind != EntryKind::Public {
        return Err(SpecError::new(
            file,
            pos,
            "`#[checked]` applies to `pub` entries only",
        ));
    }
    // The checked variant calls the entry by name, which a parameter of that name would hide.
    if let Some((cname, _, _)) = &checked {
        if let Some(p) = params
            .iter()
            .find(|p| component_names(&p.name, p.ty).contains(&name))
        {
            let what = if p.name == name {
                format!("parameter `{name}`")
            } else {
                format!("`{name}`, a component of parameter `{}`,", p.name)
            };
            return Err(SpecError::new(
                file,
                p.pos,
                format!(
                    "{what} hides the entry `{name}` from its checked variant `{cname}` in generated code: rename one of them"
                ),
            ));
        }
    }
    if matches!(kind, EntryKind::Public | EntryKind::Literal) {
        if row.is_none() {
            return Err(SpecError::new(
                file,
                pos,
                format!("entry `{name}` needs a table row: `#[row(N)]`"),
            ));
        }
        for p in &params {
            if !p.ty.is_storable() || p.ty == Type::Bool {
                return Err(SpecError::new(
                    file,
                    p.pos,
                    format!("a generated function cannot take a {}", p.ty.name()),
                ));
            }
        }
        if !ret.is_storable() || ret == Type::Bool {
            return Err(SpecError::new(
                file,
                pos,
                format!("a generated function cannot return a {}", ret.name()),
            ));
        }
    }
    Ok(Sig {
        name,
        pos,
        row,
        doc,
        kind,
        unit,
        claims,
        checked,
        params,
        ret,
    })
}

/// The text of a block between its braces, dedented, from the spec's `lines`.
fn formula_text(lines: &[&str], block: &syn::Block) -> String {
    let open = block.brace_token.span.open().start();
    let close = block.brace_token.span.close().start();
    let mut body: Vec<String> = Vec::new();
    for l in open.line..=close.line {
        let Some(text) = lines.get(l.wrapping_sub(1)) else {
            continue;
        };
        let chars: Vec<char> = text.chars().collect();
        let from = if l == open.line {
            (open.column + 1).min(chars.len())
        } else {
            0
        };
        let to = if l == close.line {
            close.column.min(chars.len())
        } else {
            chars.len()
        };
        if from <= to {
            body.push(chars[from..to].iter().collect());
        }
    }
    while body.first().is_some_and(|l| l.trim().is_empty()) {
        body.remove(0);
    }
    while body.last().is_some_and(|l| l.trim().is_empty()) {
        body.pop();
    }
    let indent = body
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.len() - l.trim_start().len())
        .min()
        .unwrap_or(0);
    body.iter()
        .map(|l| {
            if l.len() >= indent {
                l[indent..].trim_end()
            } else {
                l.trim()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn check_cycles(file: &str, entries: &[Entry], calls: &[Vec<(usize, Pos)>]) -> Result<()> {
    // 0 = unvisited, 1 = on the stack, 2 = done.
    let mut state = vec![0u8; entries.len()];
    fn visit(
        i: usize,
        file: &str,
        entries: &[Entry],
        calls: &[Vec<(usize, Pos)>],
        state: &mut [u8],
        stack: &mut Vec<usize>,
    ) -> Result<()> {
        state[i] = 1;
        stack.push(i);
        for &(j, pos) in &calls[i] {
            if state[j] == 1 {
                let start = stack.iter().position(|&k| k == j).unwrap_or(0);
                let mut chain: Vec<&str> = stack[start..]
                    .iter()
                    .map(|&k| entries[k].name.as_str())
                    .collect();
                chain.push(&entries[j].name);
                return Err(SpecError::new(
                    file,
                    pos,
                    format!("recursive call: {}", chain.join(" -> ")),
                ));
            }
            if state[j] == 0 {
                visit(j, file, entries, calls, state, stack)?;
            }
        }
        stack.pop();
        state[i] = 2;
        Ok(())
    }
    for i in 0..entries.len() {
        if state[i] == 0 {
            visit(i, file, entries, calls, &mut state, &mut Vec::new())?;
        }
    }
    Ok(())
}

/// The most operations an entry may expand to, counting every call inlined in full: specs
/// whose calls nest into an exponential expansion are rejected here instead of hanging later.
pub const MAX_EXPANSION: u64 = 2_000_000;

fn expr_size(e: &TExpr) -> u64 {
    1 + e.children().into_iter().map(expr_size).sum::<u64>()
}

/// Rejects entries whose fully inlined expansion would exceed [`MAX_EXPANSION`] operations.
fn check_expansion_size(file: &str, entries: &[Entry], calls: &[Vec<(usize, Pos)>]) -> Result<()> {
    // Entries form a DAG (cycles were rejected): sizes by memoized recursion.
    fn size(
        i: usize,
        entries: &[Entry],
        calls: &[Vec<(usize, Pos)>],
        memo: &mut Vec<Option<u64>>,
    ) -> u64 {
        if let Some(s) = memo[i] {
            return s;
        }
        let e = &entries[i];
        let mut total = expr_size(&e.body);
        for &(j, _) in &calls[i] {
            total = total.saturating_add(size(j, entries, calls, memo));
        }
        memo[i] = Some(total);
        total
    }
    let mut memo = vec![None; entries.len()];
    for (i, e) in entries.iter().enumerate() {
        let n = size(i, entries, calls, &mut memo);
        if n > MAX_EXPANSION {
            return Err(SpecError::new(
                file,
                e.pos,
                format!(
                    "`{}` would expand to more than {MAX_EXPANSION} operations with every call inlined: \
                     its calls nest too deeply",
                    e.name
                ),
            ));
        }
    }
    Ok(())
}

/// The deepest an entry may be with every call expanded in place and every `let` written where
/// it is used, counted as [`MAX_DEPTH`] counts (an upper bound of the depth of the expression
/// the generator builds): the expansion, the emitter and prettyplease recurse through each
/// level. A chain of 20,000 entries, each calling the one before, overflowed the generator's
/// 64 MiB stack; 3,000 did not.
pub const MAX_INLINED_DEPTH: usize = 2000;

/// The depth of `e` with the entries it calls (`entry_depth`, their bodies' depths with their
/// parameters at depth 0) and its locals (`local_depth`, by slot) written in place.
fn inlined_depth(e: &TExpr, entry_depth: &[usize], local_depth: &mut [usize]) -> usize {
    match &e.kind {
        TKind::Num(_) => 1,
        TKind::Local(slot) => local_depth.get(*slot).copied().unwrap_or(0),
        TKind::Let(pat, value, body) => {
            let d = inlined_depth(value, entry_depth, local_depth);
            match pat {
                LetPat::Bind(slot) => set_depth(local_depth, *slot, d),
                LetPat::Parts(a, b) => {
                    set_depth(local_depth, *a, d + 1);
                    set_depth(local_depth, *b, d + 1);
                }
            }
            inlined_depth(body, entry_depth, local_depth)
        }
        TKind::Call(j, args) => {
            let args = args
                .iter()
                .map(|a| inlined_depth(a, entry_depth, local_depth))
                .max()
                .unwrap_or(0);
            1 + args + entry_depth.get(*j).copied().unwrap_or(0)
        }
        _ => {
            1 + e
                .children()
                .into_iter()
                .map(|c| inlined_depth(c, entry_depth, local_depth))
                .max()
                .unwrap_or(0)
        }
    }
}

fn set_depth(local_depth: &mut [usize], slot: usize, d: usize) {
    if let Some(x) = local_depth.get_mut(slot) {
        *x = d;
    }
}

/// Rejects entries deeper than [`MAX_INLINED_DEPTH`] with their calls and `let`s in place,
/// at the first such entry, callees before callers (taken in an order that needs no recursion
/// through the calls, which can chain as long as the spec is).
fn check_inlined_depth(file: &str, entries: &[Entry], calls: &[Vec<(usize, Pos)>]) -> Result<()> {
    // Kahn's order over the call graph (a DAG: cycles were rejected), callees first.
    let n = entries.len();
    let mut pending: Vec<usize> = calls.iter().map(|c| c.len()).collect();
    let mut callers: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, c) in calls.iter().enumerate() {
        for &(j, _) in c {
            callers[j].push(i);
        }
    }
    let mut ready: Vec<usize> = (0..n).rev().filter(|&i| pending[i] == 0).collect();
    let mut depth = vec![0usize; n];
    while let Some(i) = ready.pop() {
        let e = &entries[i];
        let mut local_depth = vec![0usize; e.locals.len()];
        depth[i] = inlined_depth(&e.body, &depth, &mut local_depth);
        if depth[i] > MAX_INLINED_DEPTH {
            return Err(SpecError::new(
                file,
                e.pos,
                format!(
                    "`{}` is more than {MAX_INLINED_DEPTH} operations deep with the entries it calls \
                     and its `let`s written in place: the generator recurses through each level; \
                     compute less in one chain of calls and `let`s",
                    e.name
                ),
            ));
        }
        for &k in &callers[i] {
            pending[k] -= 1;
            if pending[k] == 0 {
                ready.push(k);
            }
        }
    }
    Ok(())
}

struct Checker<'a> {
    file: &'a str,
    sigs: &'a [Sig],
    locals: Vec<Local>,
    scope: Vec<(String, usize)>,
    calls: Vec<(usize, Pos)>,
    /// How deep in an expression the check is ([`MAX_DEPTH`]).
    depth: usize,
}

fn b(e: TExpr) -> Box<TExpr> {
    Box::new(e)
}

impl<'a> Checker<'a> {
    fn new(file: &'a str, sigs: &'a [Sig], _idx: usize, sig: &Sig) -> Checker<'a> {
        let mut ck = Checker {
            file,
            sigs,
            locals: Vec::new(),
            scope: Vec::new(),
            calls: Vec::new(),
            depth: 0,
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

    fn block(&mut self, blk: &syn::Block) -> Result<TExpr> {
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

    fn expr(&mut self, e: &syn::Expr) -> Result<TExpr> {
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
];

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
