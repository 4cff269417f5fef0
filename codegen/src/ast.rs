//! Builders of syn's syntax tree for the code the generator writes.
//!
//! The renderers build the tree of every item directly, as syn would parse it from the same
//! text, instead of writing tokens that syn then parses again for prettyplease: in a build
//! script, which runs unoptimized, that parse was 40% of the generation time. Each builder
//! gives the node that syn's parser gives for the code in its doc, so that prettyplease prints
//! the same text either way; the tests `each_builder_gives_what_syn_parses` hold them to that.

use proc_macro2::{Ident, Span, TokenStream};
use syn::{
    AngleBracketedGenericArguments, AttrStyle, Attribute, BinOp, Block, Expr, ExprArray,
    ExprBinary, ExprBlock, ExprCall, ExprField, ExprIf, ExprIndex, ExprLit, ExprMethodCall,
    ExprParen, ExprPath, ExprRepeat, ExprReturn, ExprTuple, ExprUnary, ExprUnsafe, FnArg,
    GenericArgument, Index, Item, ItemFn, ItemMod, ItemUse, Lit, LitBool, LitFloat, LitInt, LitStr,
    Local, LocalInit, MacroDelimiter, Member, Meta, MetaList, MetaNameValue, Pat, PatIdent,
    PatSlice, PatTuple, PatType, PatWild, Path, PathArguments, PathSegment, ReturnType, Stmt, Type,
    TypeArray, TypePath, TypeTuple, UnOp, UseGlob, UseName, UsePath, UseTree, Visibility,
};

/// `#[doc = "text"]`, which prettyplease prints as `///text`.
pub fn doc(text: &str) -> Attribute {
    outer(Meta::NameValue(MetaNameValue {
        path: path_of(&["doc"]),
        eq_token: Default::default(),
        value: lit(Lit::Str(LitStr::new(text, Span::call_site()))),
    }))
}

/// `name`, a variable.
pub fn var(name: &str) -> Expr {
    path(&[name])
}

/// `a::b::c`.
pub fn path(segments: &[&str]) -> Expr {
    Expr::Path(ExprPath {
        attrs: Vec::new(),
        qself: None,
        path: path_of(segments),
    })
}

/// The identifier `name`.
pub fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// The path `a::b::c`.
fn path_of(segments: &[&str]) -> Path {
    Path {
        leading_colon: None,
        segments: segments
            .iter()
            .map(|s| PathSegment::from(ident(s)))
            .collect(),
    }
}

/// A float literal as written (`0.5`, `2.0`).
pub fn float(text: &str) -> Expr {
    lit(Lit::Float(LitFloat::new(text, Span::call_site())))
}

/// An integer literal as written (`0b11_10_01_00`).
pub fn int_written(text: &str) -> Expr {
    lit(Lit::Int(LitInt::new(text, Span::call_site())))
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
        method: ident(name),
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

/// The pattern `name`.
pub fn pat_var(name: &str) -> Pat {
    Pat::Ident(PatIdent {
        attrs: Vec::new(),
        by_ref: None,
        mutability: None,
        ident: ident(name),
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

/// `let mut name = e;`.
pub fn let_mut(name: &str, e: Expr) -> Stmt {
    let pat = Pat::Ident(PatIdent {
        attrs: Vec::new(),
        by_ref: None,
        mutability: Some(Default::default()),
        ident: ident(name),
        subpat: None,
    });
    let_stmt(pat, e)
}

/// `let name: ty = e;`.
pub fn let_typed(name: &str, ty: Type, e: Expr) -> Stmt {
    let pat = Pat::Type(PatType {
        attrs: Vec::new(),
        pat: Box::new(pat_var(name)),
        colon_token: Default::default(),
        ty: Box::new(ty),
    });
    let_stmt(pat, e)
}

/// `e;`.
pub fn semi(e: Expr) -> Stmt {
    Stmt::Expr(e, Some(Default::default()))
}

/// `e` as a statement without a semicolon (a block, an `if` or the tail).
pub fn expr_stmt(e: Expr) -> Stmt {
    Stmt::Expr(e, None)
}

/// `[e; n]`.
pub fn repeat(e: Expr, n: u64) -> Expr {
    Expr::Repeat(ExprRepeat {
        attrs: Vec::new(),
        bracket_token: Default::default(),
        expr: Box::new(e),
        semi_token: Default::default(),
        len: Box::new(int(n)),
    })
}

/// `e[i]`.
pub fn index(e: Expr, i: u64) -> Expr {
    Expr::Index(ExprIndex {
        attrs: Vec::new(),
        expr: Box::new(e),
        bracket_token: Default::default(),
        index: Box::new(int(i)),
    })
}

/// `name::<arg>(args..)`, with a constant generic argument.
pub fn call_generic(name: &str, arg: Expr, args: Vec<Expr>) -> Expr {
    let mut segment = PathSegment::from(ident(name));
    segment.arguments = PathArguments::AngleBracketed(AngleBracketedGenericArguments {
        colon2_token: Some(Default::default()),
        lt_token: Default::default(),
        args: std::iter::once(GenericArgument::Const(arg)).collect(),
        gt_token: Default::default(),
    });
    let func = Expr::Path(ExprPath {
        attrs: Vec::new(),
        qself: None,
        path: Path {
            leading_colon: None,
            segments: std::iter::once(segment).collect(),
        },
    });
    call(func, args)
}

/// `return e`.
pub fn ret(e: Expr) -> Expr {
    Expr::Return(ExprReturn {
        attrs: Vec::new(),
        return_token: Default::default(),
        expr: Some(Box::new(e)),
    })
}

/// `if cond { then.. }`.
pub fn if_then(cond: Expr, then: Vec<Stmt>) -> Expr {
    Expr::If(ExprIf {
        attrs: Vec::new(),
        if_token: Default::default(),
        cond: Box::new(cond),
        then_branch: Block {
            brace_token: Default::default(),
            stmts: then,
        },
        else_branch: None,
    })
}

/// `unsafe { stmts.. }`.
pub fn unsafe_block(stmts: Vec<Stmt>) -> Expr {
    Expr::Unsafe(ExprUnsafe {
        attrs: Vec::new(),
        unsafe_token: Default::default(),
        block: Block {
            brace_token: Default::default(),
            stmts,
        },
    })
}

/// `#[attrs..] { stmts.. }`, a block expression.
pub fn block_expr(attrs: Vec<Attribute>, stmts: Vec<Stmt>) -> Expr {
    Expr::Block(ExprBlock {
        attrs,
        label: None,
        block: Block {
            brace_token: Default::default(),
            stmts,
        },
    })
}

/// The type `name` (`f64`, `bool`).
pub fn ty(name: &str) -> Type {
    Type::Path(TypePath {
        qself: None,
        path: path_of(&[name]),
    })
}

/// The type `[elem; n]`.
pub fn ty_array(elem: Type, n: u64) -> Type {
    Type::Array(TypeArray {
        bracket_token: Default::default(),
        elem: Box::new(elem),
        semi_token: Default::default(),
        len: int(n),
    })
}

/// The type `(elems..)`, of two or more.
pub fn ty_tuple(elems: Vec<Type>) -> Type {
    Type::Tuple(TypeTuple {
        paren_token: Default::default(),
        elems: elems.into_iter().collect(),
    })
}

/// The type `name<arg>` (`Option<f64>`).
pub fn ty_generic(name: &str, arg: Type) -> Type {
    let mut segment = PathSegment::from(ident(name));
    segment.arguments = PathArguments::AngleBracketed(AngleBracketedGenericArguments {
        colon2_token: None,
        lt_token: Default::default(),
        args: std::iter::once(GenericArgument::Type(arg)).collect(),
        gt_token: Default::default(),
    });
    Type::Path(TypePath {
        qself: None,
        path: Path {
            leading_colon: None,
            segments: std::iter::once(segment).collect(),
        },
    })
}

/// `#[name]`.
pub fn attr(name: &str) -> Attribute {
    outer(Meta::Path(path_of(&[name])))
}

/// `#[name(tokens)]`: as syn's own tree, the arguments are tokens.
pub fn attr_list(name: &str, tokens: TokenStream) -> Attribute {
    outer(Meta::List(MetaList {
        path: path_of(&[name]),
        delimiter: MacroDelimiter::Paren(Default::default()),
        tokens,
    }))
}

fn outer(meta: Meta) -> Attribute {
    Attribute {
        pound_token: Default::default(),
        style: AttrStyle::Outer,
        bracket_token: Default::default(),
        meta,
    }
}

fn visibility(public: bool) -> Visibility {
    if public {
        Visibility::Public(Default::default())
    } else {
        Visibility::Inherited
    }
}

/// A function's signature: `pub fn name(params..) -> ret` (`pub` where `public`).
pub struct Signature<'a> {
    pub public: bool,
    pub name: &'a str,
    pub params: Vec<(String, Type)>,
    pub ret: Type,
}

/// The function `sig` with the attributes `attrs` and the body `stmts`.
pub fn item_fn(attrs: Vec<Attribute>, sig: Signature, stmts: Vec<Stmt>) -> Item {
    let inputs = sig
        .params
        .into_iter()
        .map(|(name, ty)| {
            FnArg::Typed(PatType {
                attrs: Vec::new(),
                pat: Box::new(pat_var(&name)),
                colon_token: Default::default(),
                ty: Box::new(ty),
            })
        })
        .collect();
    Item::Fn(ItemFn {
        attrs,
        vis: visibility(sig.public),
        sig: syn::Signature {
            constness: None,
            asyncness: None,
            unsafety: None,
            abi: None,
            fn_token: Default::default(),
            ident: ident(sig.name),
            generics: Default::default(),
            paren_token: Default::default(),
            inputs,
            variadic: None,
            output: ReturnType::Type(Default::default(), Box::new(sig.ret)),
        },
        block: Box::new(Block {
            brace_token: Default::default(),
            stmts,
        }),
    })
}

/// `mod name { items.. }` (`pub` where `public`), with the attributes `attrs`.
pub fn item_mod(attrs: Vec<Attribute>, public: bool, name: &str, items: Vec<Item>) -> Item {
    Item::Mod(ItemMod {
        attrs,
        vis: visibility(public),
        unsafety: None,
        mod_token: Default::default(),
        ident: ident(name),
        content: Some((Default::default(), items)),
        semi: None,
    })
}

/// `use a::b::c;`, or with `glob`, `use a::b::c::*;`.
pub fn item_use(segments: &[&str], glob: bool) -> Item {
    let (mut tree, prefix) = match segments.split_last() {
        Some((last, rest)) if !glob => (UseTree::Name(UseName { ident: ident(last) }), rest),
        _ => (
            UseTree::Glob(UseGlob {
                star_token: Default::default(),
            }),
            segments,
        ),
    };
    for s in prefix.iter().rev() {
        tree = UseTree::Path(UsePath {
            ident: ident(s),
            colon2_token: Default::default(),
            tree: Box::new(tree),
        });
    }
    Item::Use(ItemUse {
        attrs: Vec::new(),
        vis: Visibility::Inherited,
        use_token: Default::default(),
        leading_colon: None,
        tree,
        semi_token: Default::default(),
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
        let t = "t0";
        let x = || var(t);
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
            block(vec![let_stmt(pat_var(t), add.clone())], x()),
            block(Vec::new(), float("1.0")),
        );
        same_expr(
            branch.clone(),
            quote! { if t0 > 0.0 { let t0 = t0 + 1.0; t0 } else { 1.0 } },
        );
        let stmts = vec![
            let_stmt(pat_wild(), x()),
            let_stmt(pat_tuple(vec![pat_var(t), pat_wild()]), branch),
            let_stmt(
                pat_array(vec![pat_array(vec![pat_var(t)]), pat_wild()]),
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
    }

    #[test]
    fn each_item_builder_gives_what_syn_parses() {
        let same = |built: Item, text: proc_macro2::TokenStream| {
            let parsed: Item = syn::parse2(text.clone()).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert!(
                built == parsed,
                "{text}: built {built:?}\nparsed {parsed:?}"
            );
        };
        let q = ty_array(ty("f32"), 4);
        let stmts = vec![
            Stmt::Item(item_use(&["core", "arch", "x86_64"], true)),
            let_mut("out", repeat(float("0.0f32"), 4)),
            let_typed("c", q.clone(), array(vec![index(var("q"), 2)])),
            expr_stmt(if_then(
                boolean(true),
                vec![semi(ret(array(vec![field(var("v"), 0)])))],
            )),
            expr_stmt(block_expr(
                vec![attr_list("cfg", quote! { not(test) })],
                vec![semi(call_generic(
                    "_mm_shuffle_ps",
                    int(3),
                    vec![var("a"), var("a")],
                ))],
            )),
            expr_stmt(unsafe_block(vec![semi(call(var("f"), Vec::new()))])),
            expr_stmt(var("out")),
        ];
        let sig = Signature {
            public: true,
            name: "f",
            params: vec![("q".into(), q), ("t".into(), ty("f32"))],
            ret: ty_generic("Option", ty_tuple(vec![ty("f32"), ty("bool")])),
        };
        let attrs = vec![
            doc(" F."),
            attr("inline"),
            attr_list("allow", quote! { x::y }),
        ];
        same(
            item_fn(attrs, sig, stmts),
            quote! {
                #[doc = " F."]
                #[inline]
                #[allow(x::y)]
                pub fn f(q: [f32; 4], t: f32) -> Option<(f32, bool)> {
                    use core::arch::x86_64::*;
                    let mut out = [0.0f32; 4];
                    let c: [f32; 4] = [q[2]];
                    if true {
                        return [v.0];
                    }
                    #[cfg(not(test))]
                    {
                        _mm_shuffle_ps::<3>(a, a);
                    }
                    unsafe {
                        f();
                    }
                    out
                }
            },
        );
        let inner = vec![item_use(&["super", "math"], false)];
        same(
            item_mod(vec![doc(" M.")], true, "table", inner),
            quote! {
                #[doc = " M."]
                pub mod table {
                    use super::math;
                }
            },
        );
        same(
            item_mod(Vec::new(), false, "math", Vec::new()),
            quote! { mod math {} },
        );
    }
}
