//! Function assembly: a generated function's signature, attributes and body (with its SSE2
//! form, if it has one), and its checked `try_` variant; the rustdoc lines come from
//! [`crate::docs`].

use quote::quote;

use quatspec_core::accuracy::Accuracy;
use quatspec_core::expand::{expand_entry, expand_with, expand_with_jacobians, Expanded};
use quatspec_core::layout::Layout;
use quatspec_core::model::{Entry, Func, Spec, Type};

use crate::render::{self, negated_comparison_allow, rust_type};
use crate::{ast, docs, jacobians, lanes, plan, Function, OpCount, Scalar};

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

/// Generates one function from entry `idx` (with its checked variant, if it has one). With
/// `lanes`, an `f32` function whose results are a lane form ([`lanes`]) also gets its SSE2
/// body, used on x86-64. It runs on the caller's thread (its result holds syn's trees, which
/// cannot cross threads): for specs near the spec's depth limits, call it from a thread with
/// [`quatspec_core::stack::STACK`], as [`crate::docs::conventions`] does.
pub fn generate_function(
    spec: &Spec,
    idx: usize,
    layout: Layout,
    scalar: Scalar,
    lanes: bool,
) -> Vec<Function> {
    let graphs = EntryGraphs::of(spec, idx, layout);
    function_from(spec, idx, layout, scalar, None, lanes, &graphs)
}

/// An entry's expansions in one layout: its body and its checked variant's guard. They do not
/// depend on the scalar type, so the two modules of a layout share them.
pub(crate) struct EntryGraphs {
    pub(crate) body: Expanded,
    pub(crate) guard: Option<Expanded>,
    /// With `#[jacobians(..)]`: the value and its Jacobians, with the type of each.
    pub(crate) jacobians: Option<(Expanded, Vec<Type>)>,
}

impl EntryGraphs {
    pub(crate) fn of(spec: &Spec, idx: usize, layout: Layout) -> EntryGraphs {
        let e = &spec.entries[idx];
        EntryGraphs {
            body: expand_entry(spec, idx, layout),
            guard: e
                .checked
                .as_ref()
                .map(|c| expand_with(spec, idx, layout, &c.guard)),
            jacobians: (!e.jacobians.is_empty()).then(|| expand_with_jacobians(spec, idx, layout)),
        }
    }
}

/// [`generate_function`] from the entry's expansions, with the rustdoc quoting the measured
/// error of each function from `accuracy`.
pub(crate) fn function_from(
    spec: &Spec,
    idx: usize,
    layout: Layout,
    scalar: Scalar,
    accuracy: Option<&Accuracy>,
    lanes: bool,
    graphs: &EntryGraphs,
) -> Vec<Function> {
    let e = &spec.entries[idx];
    let x = &graphs.body;
    let body = plan::plan(&x.graph, &x.outputs, &e.params, layout, scalar);
    let lane_form = (lanes && scalar == Scalar::F32 && matches!(e.ret, Type::Quat | Type::Vec3))
        .then(|| lanes::recognize(&x.graph, &x.outputs, &e.params))
        .flatten();
    let ops = body.ops();
    let (stmts, result) = render::scalar::result(&body, e.ret, scalar);
    let target = docs::Target {
        layout,
        scalar,
        accuracy,
    };
    let mut doc = docs::function_doc(spec, e, ops, target);
    let by_components = || render::scalar::result_of_components(&body, e.ret, scalar);
    let scalar_body = match by_registers(&body, e, scalar, rust_type(e.ret, scalar), by_components)
    {
        Some((stmts, call)) => ast::block(stmts, call),
        None => ast::block(stmts, result),
    };
    let fn_body = match lane_form {
        None if lanes && scalar == Scalar::F32 && e.ret == Type::Quat && is_long(&body) => {
            stored_whole(scalar_body)
        }
        None => scalar_body.stmts,
        Some(form) => {
            let (sse2, lops) = form.sse2_body(&x.graph, &e.params, layout);
            doc.push(String::new());
            doc.push(lops.doc(form.is_guarded(), e.ret == Type::Vec3));
            on_sse2(sse2, scalar_body.stmts)
        }
    };
    let ret = rust_type(e.ret, scalar);
    let mut out = vec![Function {
        name: e.name.clone(),
        item: item(
            &doc,
            &body,
            signature(e, &e.name, ret.clone(), scalar),
            fn_body,
        ),
        ops,
        funcs: body.funcs(),
    }];
    if let (Some(c), Some(g)) = (&e.checked, &graphs.guard) {
        let guard = plan::plan(&g.graph, &g.outputs, &e.params, layout, scalar);
        let ops = guard.ops();
        let doc = docs::checked_doc(e, c, ops, target);
        // The guard reads only some parameters; the call reads them all.
        let (stmts, cond) = render::scalar::condition(&guard, scalar);
        // if guard { Some(name(args..)) } else { None }
        let args = e.params.iter().map(|p| ast::var(&p.name)).collect();
        let call = ast::call(ast::var(&e.name), args);
        let value = ast::if_else(
            cond,
            ast::block(Vec::new(), ast::call(ast::path(&["Some"]), vec![call])),
            ast::block(Vec::new(), ast::path(&["None"])),
        );
        let sig = signature(e, &c.name, ast::ty_generic("Option", ret), scalar);
        out.push(Function {
            name: c.name.clone(),
            item: item(&doc, &guard, sig, ast::block(stmts, value).stmts),
            ops,
            funcs: guard.funcs(),
        });
    }
    if let Some((x, types)) = &graphs.jacobians {
        out.push(jacobians::function(spec, e, x, types, layout, scalar));
    }
    out
}

/// The body of an `f64` function that calls a float function beyond the square root and
/// `abs`: its components unpacked, then passed to a local function of them, never inlined.
///
/// Such a function is too long for the compiler to inline, and an `[f64; 4]` (or `[f64; 3]`)
/// argument then goes through memory: the caller stores it as two 16-byte halves, and where the
/// callee loads two components that straddle them (q_x, q_y of the sv layout, at offset 8), the
/// load waits for both stores instead of being forwarded from one. `sv::f64::to_rotation_vector`
/// took 43 ns where `vs` took 19 in the benchmark. Scalars are passed in registers.
pub(crate) fn by_registers(
    plan: &plan::Plan,
    e: &Entry,
    scalar: Scalar,
    ret: syn::Type,
    result: impl Fn() -> (Vec<syn::Stmt>, syn::Expr),
) -> Option<(Vec<syn::Stmt>, syn::Expr)> {
    let in_memory = e.params.iter().any(|p| p.ty != Type::Scalar);
    if scalar != Scalar::F64 || !is_long(plan) || !in_memory {
        return None;
    }
    let (stmts, value) = result();
    let names = render::scalar::components(plan, &e.params);
    let sig = ast::Signature {
        public: false,
        name: "components",
        params: names
            .iter()
            .map(|n| (n.to_string(), ast::ty(scalar.name())))
            .collect(),
        ret,
    };
    let mut attrs = vec![ast::attr_list("inline", quote! { never })];
    attrs.extend(negated_comparison_allow(plan.negated_comparison()));
    if names.len() > 7 {
        attrs.push(ast::attr_list(
            "allow",
            quote! { clippy::too_many_arguments },
        ));
    }
    let inner = ast::item_fn(attrs, sig, ast::block(stmts, value).stmts);
    let mut stmts = vec![syn::Stmt::Item(inner)];
    stmts.extend(render::scalar::unpack(plan, scalar));
    let call = ast::call(
        ast::var("components"),
        names.iter().map(|n| ast::var(n)).collect(),
    );
    Some((stmts, call))
}

/// Whether a plan calls a float function beyond the square root, `abs`, `min` and `max`: its
/// function is too long for the compiler to inline into most callers.
fn is_long(plan: &plan::Plan) -> bool {
    plan.funcs()
        .iter()
        .any(|f| !matches!(f, Func::Sqrt | Func::Abs | Func::Min | Func::Max))
}

/// The body of a long `f32` function with a quaternion result: the value computed by `body`,
/// then, on x86-64, its four components gathered in one register and stored at once.
///
/// Left to itself, the compiler returns such a result through memory in pieces (a 4-byte, an
/// 8-byte and a 4-byte store, as it paired the components), and the caller reads the whole 16
/// bytes in one load, which cannot be forwarded from several stores and waits until they reach
/// the cache: `sv::f32::from_rotation_vector` took 1.3 times glam's time in the benchmark,
/// where the same code inlined took 0.75.
fn stored_whole(body: syn::Block) -> Vec<syn::Stmt> {
    let value = ast::let_typed(
        "value",
        ast::ty_array(ast::ty("f32"), 4),
        syn::Expr::Block(syn::ExprBlock {
            attrs: Vec::new(),
            label: None,
            block: body,
        }),
    );
    let sse2: syn::Block = syn::parse_quote! {{
        use core::arch::x86_64::{_mm_setr_ps, _mm_storeu_ps};
        let mut out = [0.0f32; 4];
        unsafe {
            _mm_storeu_ps(out.as_mut_ptr(), _mm_setr_ps(value[0], value[1], value[2], value[3]));
        }
        out
    }};
    let mut stmts = vec![value];
    stmts.extend(on_sse2(sse2.stmts, vec![ast::expr_stmt(ast::var("value"))]));
    stmts
}

/// The statements `sse2` on x86-64 with SSE2 and `other` elsewhere, each a block under its
/// `#[cfg]`: the tail of a function body.
fn on_sse2(sse2: Vec<syn::Stmt>, other: Vec<syn::Stmt>) -> Vec<syn::Stmt> {
    let sse2_cfg = quote! { all(target_arch = "x86_64", target_feature = "sse2") };
    let on = ast::attr_list("cfg", sse2_cfg.clone());
    let off = ast::attr_list("cfg", quote! { not(#sse2_cfg) });
    vec![
        ast::expr_stmt(ast::block_expr(vec![on], sse2)),
        ast::expr_stmt(ast::block_expr(vec![off], other)),
    ]
}

/// `pub fn name(params..) -> ret` for the parameters of entry `e`.
pub(crate) fn signature<'a>(
    e: &Entry,
    name: &'a str,
    ret: syn::Type,
    scalar: Scalar,
) -> ast::Signature<'a> {
    ast::Signature {
        public: true,
        name,
        params: e
            .params
            .iter()
            .map(|p| (p.name.clone(), rust_type(p.ty, scalar)))
            .collect(),
        ret,
    }
}

/// The public function `sig` with the rustdoc lines `doc` and the body `stmts`, computing
/// `plan`: `#[inline]`, and the allowance of a negated comparison where the plan has one.
pub(crate) fn item(
    doc: &[String],
    plan: &plan::Plan,
    sig: ast::Signature,
    stmts: Vec<syn::Stmt>,
) -> syn::Item {
    let mut attrs = doc_attrs(doc);
    attrs.push(ast::attr("inline"));
    attrs.extend(negated_comparison_allow(plan.negated_comparison()));
    ast::item_fn(attrs, sig, stmts)
}

/// The operation counts of entry `idx`'s function, of its checked variant and of its function
/// with Jacobians, where it has them:
/// from their plans, without writing their code. Like [`generate_function`], it recurses as
/// deep as the spec nests.
pub fn op_counts(
    spec: &Spec,
    idx: usize,
    layout: Layout,
    scalar: Scalar,
) -> Vec<(String, OpCount)> {
    let e = &spec.entries[idx];
    let graphs = EntryGraphs::of(spec, idx, layout);
    let ops = |x: &Expanded| plan::plan(&x.graph, &x.outputs, &e.params, layout, scalar).ops();
    let mut out = vec![(e.name.clone(), ops(&graphs.body))];
    if let (Some(c), Some(g)) = (&e.checked, &graphs.guard) {
        out.push((c.name.clone(), ops(g)));
    }
    if let Some((x, _)) = &graphs.jacobians {
        let name = quatspec_core::check::jacobians_name(&e.name, e.jacobians.len());
        out.push((name, ops(x)));
    }
    out
}
