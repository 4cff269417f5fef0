//! Signatures: an entry's name, parameters, return type and attributes, checked before any
//! body is, so that bodies can call entries defined after them.

use syn::punctuated::Punctuated;
use syn::spanned::Spanned;

use crate::check::names::{
    component_names, ident_name, is_reserved_entry_name, is_reserved_param_name, parse_type,
};
use crate::error::{Pos, SpecError};
use crate::model::{EntryKind, Param, Type};
use crate::parse::{err_at, syn_error};

type Result<T> = std::result::Result<T, SpecError>;

/// An entry's signature and attributes, before its body is checked.
pub(crate) struct Sig {
    pub name: String,
    pub pos: Pos,
    pub row: Option<u32>,
    pub doc: Vec<String>,
    pub kind: EntryKind,
    pub unit: Vec<usize>,
    pub claims: Vec<syn::Expr>,
    pub checked: Option<(String, Pos, syn::Expr)>,
    /// `#[implements(name)]`: the definition this entry implements, and where it is named.
    pub implements: Option<(String, Pos)>,
    /// `#[jacobians(..)]`: the parameters to differentiate by, and where the attribute is.
    pub jacobians: Option<(Vec<usize>, Pos)>,
    /// `#[implements_jacobian(f, p)]`: the entry and parameter whose Jacobian this entry
    /// computes, and where the attribute is; its claim `jacobian(f(..), p)` is in `claims`.
    pub implements_jacobian: Option<(String, String, Pos)>,
    /// `#[jacobians_value(f)]`: the entry whose `f_with_jacobians` returns this entry's value
    /// (its claim `f(..)` is in `claims`), and where the attribute is.
    pub jacobians_value: Option<(String, Pos)>,
    pub params: Vec<Param>,
    pub ret: Type,
}

/// The signature and attributes of entry `f`.
pub(crate) fn signature(file: &str, f: &syn::ItemFn) -> Result<Sig> {
    let s = &f.sig;
    let name = ident_name(file, &s.ident)?;
    let pos = Pos::of(s.ident.span());
    if is_reserved_entry_name(&name) {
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
        if is_reserved_param_name(&pname) {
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
    let mut implements: Option<(String, Pos)> = None;
    let mut jacobians: Option<(Vec<usize>, Pos)> = None;
    let mut implements_jacobian: Option<(String, String, Pos)> = None;
    let mut jacobians_value: Option<(String, Pos)> = None;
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
                if crate::table::row_title(n).is_none() {
                    let msg = format!("a table row is a number from 1 to {}", crate::table::ROWS.len());
                    return Err(err_at(file, lit.span(), msg));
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
                if is_reserved_entry_name(&cname) {
                    return Err(err_at(file, id.span(), format!("`{cname}` is reserved for generated items")));
                }
                if checked.replace((cname, Pos::of(id.span()), guard)).is_some() {
                    return Err(err_at(file, attr.span(), "duplicate `#[checked]` attribute"));
                }
            }
            "jacobians" => {
                let apos = Pos::of(attr.span());
                let mut by = Vec::new();
                if matches!(attr.meta, syn::Meta::Path(_)) {
                    by.extend(0..params.len());
                } else {
                    let names = attr
                        .parse_args_with(Punctuated::<syn::Ident, syn::Token![,]>::parse_terminated)
                        .map_err(|e| syn_error(file, apos, &e))?;
                    for n in names {
                        let Some(i) = params.iter().position(|p| n == p.name) else {
                            return Err(err_at(file, n.span(), format!("`#[jacobians]` names `{n}`, which is not a parameter")));
                        };
                        if by.contains(&i) {
                            return Err(err_at(file, n.span(), format!("`#[jacobians]` names `{n}` twice")));
                        }
                        by.push(i);
                    }
                }
                if let Some(&i) = by.iter().find(|&&i| !differentiable(params[i].ty)) {
                    let p = &params[i];
                    return Err(SpecError::new(file, p.pos, format!("`#[jacobians]` differentiates by Scalar, Vec3 and Quat parameters, and `{}` is a {}", p.name, p.ty.name())));
                }
                if by.is_empty() {
                    return Err(SpecError::new(file, apos, "`#[jacobians]` needs a parameter to differentiate by"));
                }
                if jacobians.replace((by, apos)).is_some() {
                    return Err(SpecError::new(file, apos, "duplicate `#[jacobians]` attribute"));
                }
            }
            "implements_jacobian" => {
                let apos = Pos::of(attr.span());
                let (target, by) = attr
                    .parse_args_with(|input: syn::parse::ParseStream| {
                        let target: syn::Ident = input.parse()?;
                        input.parse::<syn::Token![,]>()?;
                        let by: syn::Ident = input.parse()?;
                        Ok((target, by))
                    })
                    .map_err(|e| syn_error(file, apos, &e))?;
                let (target, by) = (ident_name(file, &target)?, ident_name(file, &by)?);
                // The claim the audit proves: this entry is the derived Jacobian.
                let args: Vec<&str> = params.iter().map(|p| p.name.as_str()).collect();
                let claim = format!("jacobian({target}({}), {by})", args.join(", "));
                claims.push(syn::parse_str(&claim).map_err(|e| syn_error(file, apos, &e))?);
                if implements_jacobian.replace((target, by, apos)).is_some() {
                    return Err(SpecError::new(file, apos, "duplicate `#[implements_jacobian]` attribute"));
                }
            }
            "jacobians_value" => {
                let apos = Pos::of(attr.span());
                let id: syn::Ident = attr.parse_args().map_err(|e| syn_error(file, apos, &e))?;
                let target = ident_name(file, &id)?;
                // The claim the audit proves: this entry is the function's value.
                let args: Vec<&str> = params.iter().map(|p| p.name.as_str()).collect();
                let claim = format!("{target}({})", args.join(", "));
                claims.push(syn::parse_str(&claim).map_err(|e| syn_error(file, apos, &e))?);
                if jacobians_value.replace((target, apos)).is_some() {
                    return Err(SpecError::new(file, apos, "duplicate `#[jacobians_value]` attribute"));
                }
            }
            "implements" => {
                let id: syn::Ident = attr
                    .parse_args()
                    .map_err(|e| syn_error(file, Pos::of(attr.span()), &e))?;
                let target = ident_name(file, &id)?;
                if implements.replace((target, Pos::of(id.span()))).is_some() {
                    return Err(err_at(file, attr.span(), "duplicate `#[implements]` attribute"));
                }
            }
            _ => {
                return Err(err_at(
                    file,
                    attr.span(),
                    format!(
                        "unknown attribute `{}`: expected `#[row(N)]`, `#[literal]`, `#[unit(..)]`, `#[equals(..)]`, `#[checked(name, guard)]`, `#[implements(name)]`, `#[jacobians(..)]`, `#[implements_jacobian(name, parameter)]` or `#[jacobians_value(name)]`",
                        quote::ToTokens::to_token_stream(path).to_string().replace(' ', "")
                    ),
                ))
            }
        }
    }
    if let Some((target, _)) = &implements {
        let refused = if public {
            Some("is not `pub`: the definition it implements is the public function")
        } else if literal {
            Some("is not `#[literal]`: the table's form as written is an entry of its own")
        } else if checked.is_some() {
            Some("takes no `#[checked]`: the checked variant is that of its definition")
        } else if row.is_some() || !unit.is_empty() {
            Some("takes its row and its `#[unit]` assumptions from its definition")
        } else {
            None
        };
        if let Some(why) = refused {
            return Err(SpecError::new(
                file,
                pos,
                format!("`{name}` implements `{target}`, so it {why}"),
            ));
        }
    }
    let kind = if implements.is_some() {
        EntryKind::Implementation
    } else if public {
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
    let closed = implements_jacobian
        .as_ref()
        .map(|j| j.2)
        .or(jacobians_value.as_ref().map(|j| j.1));
    if let Some(apos) = &closed {
        if public || literal || implements.is_some() || checked.is_some() {
            return Err(SpecError::new(file, *apos, "`#[implements_jacobian]` and `#[jacobians_value]` make a plain `fn`: not `pub`, `#[literal]`, `#[implements]` or `#[checked]`"));
        }
    }
    if let Some((_, apos)) = &jacobians {
        if kind != EntryKind::Public {
            return Err(SpecError::new(
                file,
                *apos,
                "`#[jacobians]` applies to `pub` entries only",
            ));
        }
        if !differentiable(ret) {
            return Err(SpecError::new(file, pos, format!("`#[jacobians]` differentiates a Scalar, Vec3 or Quat result, and `{name}` returns a {}", ret.name())));
        }
    }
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
        implements,
        jacobians,
        implements_jacobian,
        jacobians_value,
        params,
        ret,
    })
}

/// Whether `jacobian(.., p)` takes a parameter or result of type `t`.
pub(crate) fn differentiable(t: Type) -> bool {
    t.jacobian(Type::Scalar).is_some()
}
