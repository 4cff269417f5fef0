//! quatspec-codegen: expands the quaternion spec into Rust source.
//!
//! spec -> [`quatspec_core`] expansion per layout -> a plan of each body ([`plan`]) -> syn's
//! syntax tree ([`render`], through [`ast`]) -> text with `prettyplease`. The output depends on nothing but
//! the spec text and the generator version: no paths, no timestamps, no hash-map order, no
//! thread count.

pub mod ast;
pub mod doc;
pub mod lanes;
pub mod latex;
pub mod plan;
pub mod render;

use std::collections::BTreeSet;

use proc_macro2::{Ident, Span, TokenStream};
use quote::{format_ident, quote, ToTokens};

use quatspec_core::expand::{expand_entry, expand_with, Expanded};
use quatspec_core::layout::Layout;
use quatspec_core::model::{Entry, EntryKind, Func, Spec, Type};

pub use plan::OpCount;
pub use quatspec_core::sha256::sha256_hex;

/// The generator's version, written into every header.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The environment variable that makes the build also write the generated sources to a folder.
pub const DUMP_DIR_VAR: &str = "QUATSPEC_DUMP_DIR";

/// The scalar type of a generated module.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Scalar {
    F32,
    F64,
}

impl Scalar {
    pub const ALL: [Scalar; 2] = [Scalar::F64, Scalar::F32];

    pub fn name(self) -> &'static str {
        match self {
            Scalar::F32 => "f32",
            Scalar::F64 => "f64",
        }
    }

    pub fn ident(self) -> Ident {
        Ident::new(self.name(), Span::call_site())
    }
}

/// Where the float functions of generated code come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MathBackend {
    /// The `quatspec` crate: the standard library with feature `std`, else the `libm` crate.
    CrateFeatures,
    /// A standalone file: the standard library only.
    Std,
}

/// How a generated file says where it came from.
#[derive(Clone, Debug)]
pub struct Provenance {
    /// The spec file as named in the header (never a machine path).
    pub spec_file: String,
    /// The command that regenerates the file.
    pub command: String,
}

impl Provenance {
    /// The provenance of the `quatspec` crate's own modules.
    pub fn crate_build() -> Provenance {
        Provenance {
            spec_file: quatspec_core::SPEC_FILE.to_string(),
            command: format!(
                "cargo build -p quatspec (with {DUMP_DIR_VAR}=DIR it also writes a copy to DIR)"
            ),
        }
    }
}

/// One generated function: its name, its syntax tree, its operation count and the float
/// functions it calls.
pub struct Function {
    pub name: String,
    pub item: syn::Item,
    pub ops: OpCount,
    pub funcs: BTreeSet<Func>,
}

/// The Rust type of a value of type `ty` in `scalar`'s code.
fn rust_type(ty: Type, scalar: Scalar) -> syn::Type {
    let t = || ast::ty(scalar.name());
    match ty {
        Type::Scalar => t(),
        Type::Bool => ast::ty("bool"),
        Type::Vec3 | Type::Row3 => ast::ty_array(t(), 3),
        Type::Quat => ast::ty_array(t(), 4),
        Type::Mat3 => ast::ty_array(ast::ty_array(t(), 3), 3),
        Type::Mat4 => ast::ty_array(ast::ty_array(t(), 4), 4),
    }
}

/// `#[doc = " line"]` for each line (`///` comments).
fn doc_attrs(lines: &[String]) -> Vec<syn::Attribute> {
    lines
        .iter()
        .map(|l| {
            if l.is_empty() {
                ast::doc("")
            } else {
                ast::doc(&format!(" {l}"))
            }
        })
        .collect()
}

fn layout_doc(layout: Layout) -> String {
    format!(
        "Layout `{}`: a quaternion is stored `{}` (index map {:?} into `(s, x, y, z)`); 4x4 \
         matrices are row-major with rows and columns in that order; 3x3 matrices are row-major \
         and act on column vectors.",
        layout.name(),
        layout.describe(),
        layout.index_map()
    )
}

fn entry_doc(spec: &Spec, e: &Entry, layout: Layout, ops: OpCount) -> Vec<String> {
    let mut lines = Vec::new();
    let row = e
        .row
        .map(|r| format!("Table row {r}"))
        .unwrap_or_else(|| "Helper".into());
    let mut doc = e.doc.iter();
    match doc.next() {
        Some(first) => lines.push(format!("{row}: {first}")),
        None => lines.push(format!("{row}.")),
    }
    lines.extend(doc.cloned());
    lines.push(String::new());
    if !e.unit.is_empty() {
        let names: Vec<String> = e
            .unit
            .iter()
            .map(|&i| format!("`{}`", e.params[i].name))
            .collect();
        lines.push(format!("Assumes unit {}.", names.join(", ")));
        lines.push(String::new());
    }
    lines.push(format!(
        "Spec formula (`{}`, entry `{}`, line {}):",
        spec.file, e.name, e.pos.line
    ));
    lines.push(String::new());
    lines.push("```text".into());
    lines.extend(e.formula.lines().map(|l| l.to_string()));
    lines.push("```".into());
    lines.push(String::new());
    lines.push(layout_doc(layout));
    lines.push(String::new());
    lines.push(format!(
        "Operations after CSE: {ops} (at a branch, the costlier arm, except for an `unlikely` one, which runs out of line; constants excluded)."
    ));
    lines
}

/// Generates one function from entry `idx` (with its checked variant, if it has one). With
/// `lanes`, an `f32` function whose results are a lane form ([`lanes`]) also gets its SSE2
/// body, used on x86-64. It runs on the caller's thread (its result holds syn's trees, which
/// cannot cross threads): for specs near the spec's depth limits, call it from a thread with
/// [`quatspec_core::stack::STACK`], as [`doc::conventions`] does.
pub fn generate_function(
    spec: &Spec,
    idx: usize,
    layout: Layout,
    scalar: Scalar,
    lanes: bool,
) -> Vec<Function> {
    function_from(
        spec,
        idx,
        layout,
        scalar,
        lanes,
        &EntryGraphs::of(spec, idx, layout),
    )
}

/// An entry's expansions in one layout: its body and its checked variant's guard. They do not
/// depend on the scalar type, so the two modules of a layout share them.
struct EntryGraphs {
    body: Expanded,
    guard: Option<Expanded>,
}

impl EntryGraphs {
    fn of(spec: &Spec, idx: usize, layout: Layout) -> EntryGraphs {
        let e = &spec.entries[idx];
        EntryGraphs {
            body: expand_entry(spec, idx, layout),
            guard: e
                .checked
                .as_ref()
                .map(|c| expand_with(spec, idx, layout, &c.guard)),
        }
    }
}

/// [`generate_function`] from the entry's expansions.
fn function_from(
    spec: &Spec,
    idx: usize,
    layout: Layout,
    scalar: Scalar,
    lanes: bool,
    graphs: &EntryGraphs,
) -> Vec<Function> {
    let e = &spec.entries[idx];
    let x = &graphs.body;
    let body = plan::plan(&x.graph, &x.outputs, &e.params, layout, scalar);
    let lane_form = (lanes && scalar == Scalar::F32 && matches!(e.ret, Type::Quat | Type::Vec3))
        .then(|| lanes::recognize(&x.graph, &x.outputs, &e.params))
        .flatten();
    let params: Vec<(String, syn::Type)> = e
        .params
        .iter()
        .map(|p| (p.name.clone(), rust_type(p.ty, scalar)))
        .collect();
    let ret = rust_type(e.ret, scalar);
    let (ops, funcs) = (body.ops(), body.funcs());
    let (stmts, result) = render::scalar::result(&body, e.ret, scalar);
    let mut doc = entry_doc(spec, e, layout, ops);
    let scalar_body = ast::block(stmts, result);
    let fn_body = match lane_form {
        None => scalar_body.stmts,
        Some(form) => {
            let (sse2, lops) = form.sse2_body(&x.graph, &e.params, layout);
            doc.push(String::new());
            doc.push(lops.doc(form.is_guarded(), e.ret == Type::Vec3));
            let sse2_cfg = quote! { all(target_arch = "x86_64", target_feature = "sse2") };
            let on = ast::attr_list("cfg", sse2_cfg.clone());
            let off = ast::attr_list("cfg", quote! { not(#sse2_cfg) });
            vec![
                ast::expr_stmt(ast::block_expr(vec![on], sse2)),
                ast::expr_stmt(ast::block_expr(vec![off], scalar_body.stmts)),
            ]
        }
    };
    let mut attrs = doc_attrs(&doc);
    attrs.push(ast::attr("inline"));
    attrs.extend(negated_comparison_allow(body.negated_comparison()));
    let sig = ast::Signature {
        public: true,
        name: &e.name,
        params: params.clone(),
        ret: ret.clone(),
    };
    let mut out = vec![Function {
        name: e.name.clone(),
        item: ast::item_fn(attrs, sig, fn_body),
        ops,
        funcs,
    }];
    if let (Some(c), Some(g)) = (&e.checked, &graphs.guard) {
        let guard = plan::plan(&g.graph, &g.outputs, &e.params, layout, scalar);
        let args: Vec<syn::Expr> = e.params.iter().map(|p| ast::var(&p.name)).collect();
        let ops = guard.ops();
        let lines = vec![
            format!("Table row {}: `{}`, checked.", e.row.unwrap_or(0), e.name),
            String::new(),
            format!("`None` unless the guard holds: `{}`.", c.text),
            String::new(),
            layout_doc(layout),
            String::new(),
            format!(
                "Operations of the guard after CSE: {ops}; then those of `{}`.",
                e.name
            ),
        ];
        let mut attrs = doc_attrs(&lines);
        attrs.push(ast::attr("inline"));
        attrs.extend(negated_comparison_allow(guard.negated_comparison()));
        // The guard reads only some parameters; the call reads them all.
        let (stmts, gexpr) = render::scalar::condition(&guard, scalar);
        // if guard { Some(name(args..)) } else { None }
        let some = ast::call(
            ast::path(&["Some"]),
            vec![ast::call(ast::var(&e.name), args)],
        );
        let value = ast::if_else(
            gexpr,
            ast::block(Vec::new(), some),
            ast::block(Vec::new(), ast::path(&["None"])),
        );
        let sig = ast::Signature {
            public: true,
            name: &c.name,
            params,
            ret: ast::ty_generic("Option", ret),
        };
        out.push(Function {
            name: c.name.clone(),
            item: ast::item_fn(attrs, sig, ast::block(stmts, value).stmts),
            ops,
            funcs: guard.funcs(),
        });
    }
    out
}

/// For a function whose code negates a comparison (`!(a >= b)`, true for NaN as well, as the
/// spec means it): the allowance of clippy's lint against that form.
fn negated_comparison_allow(negated: bool) -> Option<syn::Attribute> {
    negated.then(|| ast::attr_list("allow", quote! { clippy::neg_cmp_op_on_partial_ord }))
}

/// The f32 arc cosine, an inline kernel evaluated in f64 (see the file's head).
const F32_KERNELS: &str = include_str!("kernels_f32.rs");

/// Whether generated code of this scalar type takes `f` from [`F32_KERNELS`].
fn is_kernel(f: Func, scalar: Scalar) -> bool {
    scalar == Scalar::F32 && f == Func::Acos
}

/// The items of [`F32_KERNELS`] that `funcs` need, and the module `fallback` with the std/libm
/// function they call (the f64 square root).
fn f32_kernels(funcs: &BTreeSet<Func>, backend: MathBackend) -> Vec<TokenStream> {
    let names: BTreeSet<&str> = funcs
        .iter()
        .filter(|f| is_kernel(**f, Scalar::F32))
        .map(|f| f.name())
        .collect();
    if names.is_empty() {
        return Vec::new();
    }
    let file = match syn::parse_file(F32_KERNELS) {
        Ok(file) => file,
        Err(e) => {
            let msg = format!("quatspec-codegen: kernels_f32.rs does not parse: {e}");
            return vec![quote! { compile_error!(#msg); }];
        }
    };
    let mut items: Vec<TokenStream> = file
        .items
        .into_iter()
        .filter(|item| {
            matches!(item, syn::Item::Fn(f) if names.contains(f.sig.ident.to_string().as_str()))
        })
        .map(|item| item.into_token_stream())
        .collect();
    let sqrt = math_fn(Func::Sqrt, Scalar::F64, backend);
    items.push(quote! {
        /// What the kernels call.
        mod fallback {
            #sqrt
        }
    });
    items
}

/// The std/libm function `f` of `scalar`.
fn math_fn(f: Func, scalar: Scalar, backend: MathBackend) -> TokenStream {
    let t = scalar.ident();
    let name = format_ident!("{}", f.name());
    let std_body = match f {
        Func::Sqrt => quote! { x.sqrt() },
        Func::Sin => quote! { x.sin() },
        Func::Cos => quote! { x.cos() },
        Func::Exp => quote! { x.exp() },
        Func::Ln => quote! { x.ln() },
        Func::Abs => quote! { x.abs() },
        Func::Acos => quote! { x.acos() },
        Func::Atan => quote! { x.atan() },
        Func::Atan2 => quote! { x.atan2(y) },
        Func::Powf => quote! { x.powf(y) },
        Func::Min => quote! { x.min(y) },
        Func::Max => quote! { x.max(y) },
    };
    let libm_name = {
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
            Scalar::F64 => format_ident!("{}", base),
            Scalar::F32 => format_ident!("{}f", base),
        }
    };
    let (sig, libm_args) = if f.arity() == 2 {
        (quote! { (x: #t, y: #t) -> #t }, quote! { (x, y) })
    } else {
        (quote! { (x: #t) -> #t }, quote! { (x) })
    };
    match backend {
        MathBackend::Std => quote! {
            #[inline(always)]
            pub fn #name #sig { #std_body }
        },
        MathBackend::CrateFeatures => quote! {
            #[cfg(feature = "std")]
            #[inline(always)]
            pub fn #name #sig { #std_body }
            #[cfg(not(feature = "std"))]
            #[inline(always)]
            pub fn #name #sig { libm::#libm_name #libm_args }
        },
    }
}

/// The functions of one layout and scalar type, as a module body.
pub struct Module {
    pub text: String,
    pub functions: Vec<(String, OpCount)>,
}

/// Which entries a module holds.
#[derive(Clone, Debug, Default)]
pub struct Selection {
    /// Only these functions, by generated name, `None` for all of them: a public entry's name
    /// selects that function; a checked variant's name (`try_normalize`) selects the variant and
    /// the function it calls (`normalize`).
    pub functions: Option<Vec<String>>,
    /// Whether to include the `table` module of literal forms.
    pub table: bool,
    /// Only the scalar form of every function: no SSE2 body for lane forms ([`lanes`]).
    pub scalar_only: bool,
}

/// Generates the text of one module: header, math shims, public functions, `table` module.
pub fn generate_module(
    spec: &Spec,
    layout: Layout,
    scalar: Scalar,
    backend: MathBackend,
    selection: &Selection,
    provenance: &Provenance,
) -> Module {
    quatspec_core::stack::on_big_stack(|| {
        let mut graphs = Vec::new();
        module_from(
            spec,
            layout,
            scalar,
            backend,
            selection,
            provenance,
            &mut graphs,
        )
    })
}

/// [`generate_module`], with the expansions of the layout's entries by index, filled as they
/// are first needed.
fn module_from(
    spec: &Spec,
    layout: Layout,
    scalar: Scalar,
    backend: MathBackend,
    selection: &Selection,
    provenance: &Provenance,
    graphs: &mut Vec<Option<EntryGraphs>>,
) -> Module {
    let (file, summary) = module_tree(spec, layout, scalar, backend, selection, graphs);
    let body = prettyplease::unparse(&file);
    let header = format!(
        "// @generated by quatspec-codegen {VERSION} from {spec_file}. Do not edit by hand: edit the spec.\n\
         // spec sha256: {hash}\n\
         // layout: {layout} {map}, scalar: {scalar}\n\
         // regenerate: {command}\n\n",
        spec_file = provenance.spec_file,
        hash = sha256_hex(spec.source.as_bytes()),
        layout = layout.name(),
        map = layout.describe(),
        scalar = scalar.name(),
        command = provenance.command,
    );
    Module {
        text: header + &body,
        functions: summary,
    }
}

/// The syntax tree of a module's body ([`module_from`]), and its functions' operation counts.
fn module_tree(
    spec: &Spec,
    layout: Layout,
    scalar: Scalar,
    backend: MathBackend,
    selection: &Selection,
    graphs: &mut Vec<Option<EntryGraphs>>,
) -> (syn::File, Vec<(String, OpCount)>) {
    graphs.resize_with(spec.entries.len(), || None);
    let mut funcs: BTreeSet<Func> = BTreeSet::new();
    let mut items: Vec<syn::Item> = Vec::new();
    let mut table_items: Vec<syn::Item> = Vec::new();
    let mut table_funcs = false;
    let mut summary = Vec::new();
    for (i, e) in spec.entries.iter().enumerate() {
        let wanted = match e.kind {
            EntryKind::Public => selection.functions.as_ref().is_none_or(|names| {
                names
                    .iter()
                    .any(|n| *n == e.name || e.checked.as_ref().is_some_and(|c| c.name == *n))
            }),
            EntryKind::Literal => selection.table,
            _ => false,
        };
        if !wanted {
            continue;
        }
        let entry_graphs = graphs[i].get_or_insert_with(|| EntryGraphs::of(spec, i, layout));
        for f in function_from(
            spec,
            i,
            layout,
            scalar,
            !selection.scalar_only,
            entry_graphs,
        ) {
            // A checked variant only when it is selected; its base always comes with it.
            let variant_unwanted = e.kind == EntryKind::Public
                && f.name != e.name
                && selection
                    .functions
                    .as_ref()
                    .is_some_and(|names| !names.contains(&f.name));
            if variant_unwanted {
                continue;
            }
            funcs.extend(f.funcs.iter().copied());
            summary.push((f.name.clone(), f.ops));
            if e.kind == EntryKind::Literal {
                table_funcs |= !f.funcs.is_empty();
                table_items.push(f.item);
            } else {
                items.push(f.item);
            }
        }
    }
    let mut math_fns: Vec<TokenStream> = funcs
        .iter()
        .filter(|f| !is_kernel(**f, scalar))
        .map(|f| math_fn(*f, scalar, backend))
        .collect();
    let kernels = if scalar == Scalar::F32 {
        f32_kernels(&funcs, backend)
    } else {
        Vec::new()
    };
    let kernel_names: Vec<&str> = funcs
        .iter()
        .filter(|f| is_kernel(**f, scalar))
        .map(|f| f.name())
        .collect();
    let kernel_doc = if kernel_names.is_empty() {
        String::new()
    } else {
        format!(
            " {} from inline kernels (`codegen/src/kernels_f32.rs`).",
            kernel_names.join(", ")
        )
    };
    math_fns.extend(kernels);
    let mut file_items: Vec<syn::Item> = Vec::new();
    if !math_fns.is_empty() {
        let math_doc = match backend {
            MathBackend::CrateFeatures => {
                format!(" Float functions of generated code, from `std` or `libm`.{kernel_doc}")
            }
            MathBackend::Std => {
                format!(
                    " Float functions of generated code, from the standard library.{kernel_doc}"
                )
            }
        };
        file_items.push(item_of(quote! {
            #[doc = #math_doc]
            mod math {
                #(#math_fns)*
            }
        }));
    }
    file_items.extend(items);
    if !table_items.is_empty() {
        let use_math = if table_funcs {
            quote! { use super::math; }
        } else {
            quote! {}
        };
        let mut table = item_of(quote! {
            /// The table's formulas exactly as written, for the audit: they fail where the table
            /// fails (division by zero at the identity, half turns, ω = 0). Use the functions of
            /// the parent module instead.
            pub mod table {
                #use_math
            }
        });
        if let syn::Item::Mod(syn::ItemMod {
            content: Some((_, content)),
            ..
        }) = &mut table
        {
            content.extend(table_items);
        }
        file_items.push(table);
    }
    // The functions are syn's trees already (`ast`): only the small parts around them were
    // parsed from tokens.
    let file = syn::File {
        shebang: None,
        attrs: Vec::new(),
        items: file_items,
    };
    (file, summary)
}

/// The file name of the crate module for a layout and scalar type (`sv_f64.rs`).
pub fn module_file_name(layout: Layout, scalar: Scalar) -> String {
    format!("{}_{}.rs", layout.name(), scalar.name())
}

/// All four modules of the `quatspec` crate, as (file name, text), in a fixed order.
///
/// Each layout's two modules are generated on a thread of their own (with
/// [`quatspec_core::stack::STACK`]), from expansions they share; the layouts share nothing. The text does not depend on the threads: each module is
/// generated as it would be alone, and the results are put in the order of [`Layout::ALL`]
/// and [`Scalar::ALL`].
pub fn generate_crate(spec: &Spec) -> Vec<(String, Module)> {
    let prov = Provenance::crate_build();
    let sel = Selection {
        functions: None,
        table: true,
        scalar_only: false,
    };
    let layout_modules = |layout: Layout| {
        let mut graphs = Vec::new();
        Scalar::ALL
            .iter()
            .map(|&scalar| {
                let module = module_from(
                    spec,
                    layout,
                    scalar,
                    MathBackend::CrateFeatures,
                    &sel,
                    &prov,
                    &mut graphs,
                );
                (module_file_name(layout, scalar), module)
            })
            .collect::<Vec<_>>()
    };
    std::thread::scope(|s| {
        // A layout whose thread cannot be made is generated on this one, after the others.
        let threads: Vec<_> = Layout::ALL
            .iter()
            .map(|&layout| {
                let thread = std::thread::Builder::new()
                    .stack_size(quatspec_core::stack::STACK)
                    .spawn_scoped(s, move || layout_modules(layout));
                (layout, thread.ok())
            })
            .collect();
        threads
            .into_iter()
            .flat_map(|(layout, t)| match t {
                Some(t) => t.join().unwrap_or_else(|p| std::panic::resume_unwind(p)),
                None => quatspec_core::stack::on_big_stack(|| layout_modules(layout)),
            })
            .collect()
    })
}

pub use quatspec_core::{project_spec, SPEC_PATH};

fn item_of(tokens: TokenStream) -> syn::Item {
    syn::parse2(tokens).unwrap_or_else(|e| panic!("{e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An item's tree as text (syn's `Debug`), without what printing and parsing again may
    /// change and the meaning of the code does not: spans, the trailing commas of the lists
    /// that prettyplease breaks over lines, and how a string literal is written (a doc
    /// comment in `quote!` is a raw string, printed and parsed again a plain one).
    fn tree_text(item: &syn::Item) -> String {
        let debug = format!("{item:#?}");
        let lines: Vec<&str> = debug
            .lines()
            .filter(|l| {
                let l = l.trim_start();
                !l.starts_with("span: ")
                    && !l.starts_with("token: \"")
                    && !l.starts_with("token: r")
            })
            .collect();
        let mut out = Vec::new();
        for (i, l) in lines.iter().enumerate() {
            let closes = lines
                .get(i + 1)
                .is_some_and(|n| n.trim_start().starts_with(']'));
            if !(l.trim() == "Comma," && closes) {
                out.push(*l);
            }
        }
        out.join("\n")
    }

    #[test]
    fn the_printed_text_parses_back_to_the_tree_it_was_printed_from() {
        // The function bodies are syn's trees built by the emitter (`ast`), not parsed from
        // text: a parenthesis it failed to put in would print as code that means something
        // else. The text parsed again must give the same tree.
        let spec = project_spec().unwrap_or_else(|e| panic!("{e}"));
        let sel = Selection {
            functions: None,
            table: true,
            scalar_only: false,
        };
        for layout in Layout::ALL {
            for scalar in Scalar::ALL {
                let backend = MathBackend::CrateFeatures;
                let (file, _) = module_tree(&spec, layout, scalar, backend, &sel, &mut Vec::new());
                let text = prettyplease::unparse(&file);
                let parsed = syn::parse_file(&text).unwrap_or_else(|e| panic!("{e}"));
                assert_eq!(parsed.items.len(), file.items.len());
                for (p, f) in parsed.items.iter().zip(&file.items) {
                    let (p, f) = (tree_text(p), tree_text(f));
                    assert!(
                        p == f,
                        "{layout:?} {scalar:?}: an item prints as code that parses otherwise, \
                         at line {} of its tree:\n{}",
                        p.lines().zip(f.lines()).take_while(|(a, b)| a == b).count() + 1,
                        f.lines().take(40).collect::<Vec<_>>().join("\n")
                    );
                }
            }
        }
    }
}
