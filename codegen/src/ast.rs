//! Builders of syn's syntax tree for the code the emitter writes.
//!
//! The emitter builds the tree of each function body directly, as syn would parse it from the
//! same text, instead of writing tokens that syn then parses again for prettyplease: in a
//! build script, which runs unoptimized, that parse was 40% of the generation time
//! (BENCHMARKS.md, 38). Each builder gives the node that syn's parser gives for the code in
//! its doc, so that prettyplease prints the same text either way; the tests
//! `each_builder_gives_what_syn_parses` hold them to that.

use proc_macro2::{Ident, Span, TokenStream};
use syn::punctuated::Punctuated;
use syn::{
    AttrStyle, Attribute, BinOp, Block, Expr, ExprArray, ExprBinary, ExprBlock, ExprCall,
    ExprField, ExprIf, ExprLit, ExprMethodCall, ExprParen, ExprPath, ExprTuple, ExprUnary, Index,
    Item, ItemFn, Lit, LitBool, LitFloat, LitInt, LitStr, Local, LocalInit, Member, Meta,
    MetaNameValue, Pat, PatIdent, PatSlice, PatTuple, PatWild, Path, PathSegment, Stmt, UnOp,
};

/// The item `tokens` declare, parsed; if they do not parse (a bug of the generator), a
/// `compile_error!` that says so in its place.
pub fn item(tokens: TokenStream) -> Item {
    syn::parse2(tokens).unwrap_or_else(|e| compile_error(&e))
}

/// The function `tokens` declare (attributes and signature, with an empty body `{}`), with
/// the attributes `first` before theirs and the body `stmts`: only the small part around the
/// body is parsed.
pub fn item_fn(first: Vec<Attribute>, tokens: TokenStream, stmts: Vec<Stmt>) -> Item {
    match syn::parse2::<ItemFn>(tokens) {
        Ok(mut f) => {
            f.attrs.splice(0..0, first);
            f.block.stmts = stmts;
            Item::Fn(f)
        }
        Err(e) => compile_error(&e),
    }
}

/// `#[doc = "text"]`, which prettyplease prints as `///text`.
pub fn doc(text: &str) -> Attribute {
    Attribute {
        pound_token: Default::default(),
        style: AttrStyle::Outer,
        bracket_token: Default::default(),
        meta: Meta::NameValue(MetaNameValue {
            path: Path::from(Ident::new("doc", Span::call_site())),
            eq_token: Default::default(),
            value: lit(Lit::Str(LitStr::new(text, Span::call_site()))),
        }),
    }
}

/// `compile_error!` with the message that the generator's tokens do not parse, and why.
pub fn compile_error(e: &syn::Error) -> Item {
    let msg = format!("quatspec-codegen produced tokens that do not parse: {e}");
    syn::parse_quote! { compile_error!(#msg); }
}

/// `name`, a variable.
pub fn var(name: &Ident) -> Expr {
    path_of(std::slice::from_ref(name))
}

/// `a::b::c`.
pub fn path(segments: &[&str]) -> Expr {
    let idents: Vec<Ident> = segments
        .iter()
        .map(|s| Ident::new(s, Span::call_site()))
        .collect();
    path_of(&idents)
}

fn path_of(segments: &[Ident]) -> Expr {
    let mut p = Punctuated::new();
    for s in segments {
        p.push(PathSegment::from(s.clone()));
    }
    Expr::Path(ExprPath {
        attrs: Vec::new(),
        qself: None,
        path: Path {
            leading_colon: None,
            segments: p,
        },
    })
}

/// The variable an expression is, if it is one.
pub fn as_var(e: &Expr) -> Option<&Ident> {
    match e {
        Expr::Path(p) if p.qself.is_none() && p.attrs.is_empty() => p.path.get_ident(),
        _ => None,
    }
}

/// A float literal as written (`0.5`, `2.0`).
pub fn float(text: &str) -> Expr {
    lit(Lit::Float(LitFloat::new(text, Span::call_site())))
}

/// An unsuffixed integer literal.
pub fn int(value: u64) -> Expr {
    lit(Lit::Int(LitInt::new(&value.to_string(), Span::call_site())))
}

/// `true` or `false`.
pub fn boolean(value: bool) -> Expr {
    lit(Lit::Bool(LitBool::new(value, Span::call_site())))
}

fn lit(lit: Lit) -> Expr {
    Expr::Lit(ExprLit {
        attrs: Vec::new(),
        lit,
    })
}

/// `l op r`, with the operands as given (parenthesized by the caller where they bind less
/// tightly than `op`).
pub fn binary(l: Expr, op: BinOp, r: Expr) -> Expr {
    Expr::Binary(ExprBinary {
        attrs: Vec::new(),
        left: Box::new(l),
        op,
        right: Box::new(r),
    })
}

/// `-e` or `!e`.
pub fn unary(op: UnOp, e: Expr) -> Expr {
    Expr::Unary(ExprUnary {
        attrs: Vec::new(),
        op,
        expr: Box::new(e),
    })
}

/// `(e)`.
pub fn paren(e: Expr) -> Expr {
    Expr::Paren(ExprParen {
        attrs: Vec::new(),
        paren_token: Default::default(),
        expr: Box::new(e),
    })
}

/// `f(args..)`.
pub fn call(f: Expr, args: Vec<Expr>) -> Expr {
    Expr::Call(ExprCall {
        attrs: Vec::new(),
        func: Box::new(f),
        paren_token: Default::default(),
        args: args.into_iter().collect(),
    })
}

/// `receiver.name(args..)`.
pub fn method(receiver: Expr, name: &str, args: Vec<Expr>) -> Expr {
    Expr::MethodCall(ExprMethodCall {
        attrs: Vec::new(),
        receiver: Box::new(receiver),
        dot_token: Default::default(),
        method: Ident::new(name, Span::call_site()),
        turbofish: None,
        paren_token: Default::default(),
        args: args.into_iter().collect(),
    })
}

/// `e.i`, a tuple's field.
pub fn field(e: Expr, i: usize) -> Expr {
    Expr::Field(ExprField {
        attrs: Vec::new(),
        base: Box::new(e),
        dot_token: Default::default(),
        member: Member::Unnamed(Index::from(i)),
    })
}

/// `[elems..]`.
pub fn array(elems: Vec<Expr>) -> Expr {
    Expr::Array(ExprArray {
        attrs: Vec::new(),
        bracket_token: Default::default(),
        elems: elems.into_iter().collect(),
    })
}

/// `(elems..)`, of two or more.
pub fn tuple(elems: Vec<Expr>) -> Expr {
    Expr::Tuple(ExprTuple {
        attrs: Vec::new(),
        paren_token: Default::default(),
        elems: elems.into_iter().collect(),
    })
}

/// `{ stmts.. tail }`.
pub fn block(mut stmts: Vec<Stmt>, tail: Expr) -> Block {
    stmts.push(Stmt::Expr(tail, None));
    Block {
        brace_token: Default::default(),
        stmts,
    }
}

/// `if cond { then } else { els }`.
pub fn if_else(cond: Expr, then: Block, els: Block) -> Expr {
    Expr::If(ExprIf {
        attrs: Vec::new(),
        if_token: Default::default(),
        cond: Box::new(cond),
        then_branch: then,
        else_branch: Some((
            Default::default(),
            Box::new(Expr::Block(ExprBlock {
                attrs: Vec::new(),
                label: None,
                block: els,
            })),
        )),
    })
}

/// `let pat = e;`.
pub fn let_stmt(pat: Pat, e: Expr) -> Stmt {
    Stmt::Local(Local {
        attrs: Vec::new(),
        let_token: Default::default(),
        pat,
        init: Some(LocalInit {
            eq_token: Default::default(),
            expr: Box::new(e),
            diverge: None,
        }),
        semi_token: Default::default(),
    })
}

/// Whether a statement is `let _ = ..;`.
pub fn is_discard(s: &Stmt) -> bool {
    matches!(s, Stmt::Local(l) if matches!(l.pat, Pat::Wild(_)))
}

/// The pattern `name`.
pub fn pat_var(name: &Ident) -> Pat {
    Pat::Ident(PatIdent {
        attrs: Vec::new(),
        by_ref: None,
        mutability: None,
        ident: name.clone(),
        subpat: None,
    })
}

/// The pattern `_`.
pub fn pat_wild() -> Pat {
    Pat::Wild(PatWild {
        attrs: Vec::new(),
        underscore_token: Default::default(),
    })
}

/// The pattern `(elems..)`, of two or more.
pub fn pat_tuple(elems: Vec<Pat>) -> Pat {
    Pat::Tuple(PatTuple {
        attrs: Vec::new(),
        paren_token: Default::default(),
        elems: elems.into_iter().collect(),
    })
}

/// The pattern `[elems..]`.
pub fn pat_array(elems: Vec<Pat>) -> Pat {
    Pat::Slice(PatSlice {
        attrs: Vec::new(),
        bracket_token: Default::default(),
        elems: elems.into_iter().collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    /// The expression `text` parsed, against `built`, compared by syn's own equality of trees
    /// (spans aside) and by the text prettyplease prints for `let x = <e>;`.
    fn same_expr(built: Expr, text: proc_macro2::TokenStream) {
        let parsed: Expr = syn::parse2(text.clone()).unwrap_or_else(|e| panic!("{text}: {e}"));
        assert!(
            built == parsed,
            "{text}: built {built:?}\nparsed {parsed:?}"
        );
        let f = |e: &Expr| {
            let file: syn::File = syn::parse_quote! { fn f() { let x = #e; } };
            prettyplease::unparse(&file)
        };
        assert_eq!(f(&built), f(&parsed));
    }

    #[test]
    fn each_builder_gives_what_syn_parses() {
        let t = Ident::new("t0", Span::call_site());
        let x = || var(&t);
        same_expr(x(), quote! { t0 });
        same_expr(path(&["f32", "NAN"]), quote! { f32::NAN });
        same_expr(float("0.5"), quote! { 0.5 });
        same_expr(int(1), quote! { 1 });
        same_expr(boolean(true), quote! { true });
        let add = binary(x(), BinOp::Add(Default::default()), float("1.0"));
        same_expr(add.clone(), quote! { t0 + 1.0 });
        let mul = binary(
            paren(add.clone()),
            BinOp::Mul(Default::default()),
            unary(UnOp::Neg(Default::default()), float("2.0")),
        );
        same_expr(mul.clone(), quote! { (t0 + 1.0) * -2.0 });
        same_expr(
            unary(UnOp::Not(Default::default()), method(x(), "is_nan", vec![])),
            quote! { !t0.is_nan() },
        );
        same_expr(
            call(path(&["math", "atan2"]), vec![x(), mul.clone()]),
            quote! { math::atan2(t0, (t0 + 1.0) * -2.0) },
        );
        same_expr(field(x(), 1), quote! { t0.1 });
        same_expr(array(vec![x(), add.clone()]), quote! { [t0, t0 + 1.0] });
        same_expr(tuple(vec![x(), add.clone()]), quote! { (t0, t0 + 1.0) });
        let branch = if_else(
            binary(x(), BinOp::Gt(Default::default()), float("0.0")),
            block(vec![let_stmt(pat_var(&t), add.clone())], x()),
            block(Vec::new(), float("1.0")),
        );
        same_expr(
            branch.clone(),
            quote! { if t0 > 0.0 { let t0 = t0 + 1.0; t0 } else { 1.0 } },
        );
        let stmts = vec![
            let_stmt(pat_wild(), x()),
            let_stmt(pat_tuple(vec![pat_var(&t), pat_wild()]), branch),
            let_stmt(
                pat_array(vec![pat_array(vec![pat_var(&t)]), pat_wild()]),
                x(),
            ),
        ];
        let built = Expr::Block(ExprBlock {
            attrs: Vec::new(),
            label: None,
            block: block(stmts, x()),
        });
        same_expr(
            built,
            quote! {{
                let _ = t0;
                let (t0, _) = if t0 > 0.0 { let t0 = t0 + 1.0; t0 } else { 1.0 };
                let [[t0], _] = t0;
                t0
            }},
        );
        let parsed: syn::ItemFn = syn::parse_quote! {
            #[doc = " A \"doc\" line, with ‖q‖."]
            #[doc = ""]
            fn f() {}
        };
        assert!(parsed.attrs == vec![doc(" A \"doc\" line, with ‖q‖."), doc("")]);
        assert_eq!(as_var(&x()).map(|i| i.to_string()), Some("t0".into()));
        assert_eq!(as_var(&add), None);
        assert!(is_discard(&let_stmt(pat_wild(), x())));
        assert!(!is_discard(&let_stmt(pat_var(&t), x())));
    }
}
