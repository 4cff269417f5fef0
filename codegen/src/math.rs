//! The `math` module of generated code: the float functions its functions call, from the
//! standard library or `libm`, and the f32 kernels of `kernels_f32.rs`.

use std::collections::BTreeSet;

use quote::quote;
use syn::{Expr, Item};

use quatspec_core::model::Func;

use crate::{ast, MathBackend, Scalar};

/// The f32 arc cosine, an inline kernel evaluated in f64 (see the file's head).
const F32_KERNELS: &str = include_str!("kernels_f32.rs");

/// The module `math` with the functions `funcs` of `scalar` (none if there are none).
pub(crate) fn module(funcs: &BTreeSet<Func>, scalar: Scalar, backend: MathBackend) -> Option<Item> {
    let mut items: Vec<Item> = funcs
        .iter()
        .filter(|f| !is_kernel(**f, scalar))
        .flat_map(|f| math_fn(*f, scalar, backend))
        .collect();
    let kernel_names: Vec<&str> = funcs
        .iter()
        .filter(|f| is_kernel(**f, scalar))
        .map(|f| f.name())
        .collect();
    if !kernel_names.is_empty() {
        items.extend(f32_kernels(&kernel_names, backend));
    }
    if items.is_empty() {
        return None;
    }
    let kernel_doc = if kernel_names.is_empty() {
        String::new()
    } else {
        format!(
            " {} from inline kernels (`codegen/src/kernels_f32.rs`).",
            kernel_names.join(", ")
        )
    };
    let source = match backend {
        MathBackend::CrateFeatures => "from `std` or `libm`",
        MathBackend::Std => "from the standard library",
    };
    let doc = format!(" Float functions of generated code, {source}.{kernel_doc}");
    Some(ast::item_mod(vec![ast::doc(&doc)], false, "math", items))
}

/// Whether generated code of this scalar type takes `f` from [`F32_KERNELS`].
fn is_kernel(f: Func, scalar: Scalar) -> bool {
    scalar == Scalar::F32 && f == Func::Acos
}

/// The items of [`F32_KERNELS`] named `names`, and the module `fallback` with the std/libm
/// function they call (the f64 square root).
fn f32_kernels(names: &[&str], backend: MathBackend) -> Vec<Item> {
    let file = syn::parse_file(F32_KERNELS)
        .unwrap_or_else(|e| panic!("quatspec-codegen: kernels_f32.rs does not parse: {e}"));
    let mut items: Vec<Item> = file
        .items
        .into_iter()
        .filter(|item| matches!(item, Item::Fn(f) if names.iter().any(|n| f.sig.ident == n)))
        .collect();
    let sqrt = math_fn(Func::Sqrt, Scalar::F64, backend);
    let doc = vec![ast::doc(" What the kernels call.")];
    items.push(ast::item_mod(doc, false, "fallback", sqrt));
    items
}

/// The std/libm function `f` of `scalar`: one function, or with the crate's features, one
/// for `std` and one for `libm`.
fn math_fn(f: Func, scalar: Scalar, backend: MathBackend) -> Vec<Item> {
    let args: Vec<&str> = if f.arity() == 2 {
        vec!["x", "y"]
    } else {
        vec!["x"]
    };
    let vars = || args.iter().map(|a| ast::var(a)).collect::<Vec<Expr>>();
    let f_of = |body: Expr, cfg: Option<proc_macro2::TokenStream>| {
        let mut attrs: Vec<_> = cfg.map(|c| ast::attr_list("cfg", c)).into_iter().collect();
        attrs.push(ast::attr_list("inline", quote! { always }));
        let sig = ast::Signature {
            public: true,
            name: f.name(),
            params: args
                .iter()
                .map(|a| (a.to_string(), ast::ty(scalar.name())))
                .collect(),
            ret: ast::ty(scalar.name()),
        };
        ast::item_fn(attrs, sig, vec![ast::expr_stmt(body)])
    };
    // x.sqrt(), x.atan2(y): the std methods have the names of the spec's functions.
    let std_body = || {
        let mut xs = vars();
        let x = xs.remove(0);
        ast::method(x, f.name(), xs)
    };
    match backend {
        MathBackend::Std => vec![f_of(std_body(), None)],
        MathBackend::CrateFeatures => {
            let libm = ast::call(ast::path(&["libm", &libm_name(f, scalar)]), vars());
            vec![
                f_of(std_body(), Some(quote! { feature = "std" })),
                f_of(libm, Some(quote! { not(feature = "std") })),
            ]
        }
    }
}

/// The name of `f` of `scalar` in `libm`, which are C's names (`log`, `fabs`, `sqrtf`): the C
/// back end calls them by these names too.
pub(crate) fn libm_name(f: Func, scalar: Scalar) -> String {
    let base = match f {
        Func::Sqrt => "sqrt",
        Func::Sin => "sin",
        Func::Cos => "cos",
        Func::Exp => "exp",
        Func::Ln => "log",
        Func::Abs => "fabs",
        Func::Acos => "acos",
        Func::Atan => "atan",
        Func::Atan2 => "atan2",
        Func::Powf => "pow",
        Func::Min => "fmin",
        Func::Max => "fmax",
    };
    match scalar {
        Scalar::F64 => base.to_string(),
        Scalar::F32 => format!("{base}f"),
    }
}
