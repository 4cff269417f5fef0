//! The function that returns an entry's value with its Jacobians (`#[jacobians(..)]`): the value
//! and each `jacobian(f(..), p)` expanded into one graph, so that the derivatives share the
//! value's nodes, and planned as one body.

use quatspec_core::expand::Expanded;
use quatspec_core::layout::Layout;
use quatspec_core::model::{Entry, Spec, Type};

use crate::render::{self, rust_type};
use crate::{ast, docs, function, plan, Function, Scalar};

/// `name_with_jacobians(params..) -> (value, ∂/∂p..)` of entry `e` from its expansion `x`
/// (value, then each Jacobian, of the types `types`).
pub(crate) fn function(
    spec: &Spec,
    e: &Entry,
    x: &Expanded,
    types: &[Type],
    layout: Layout,
    scalar: Scalar,
) -> Function {
    let name = quatspec_core::check::jacobians_name(&e.name, e.jacobians.len());
    let body = plan::plan(&x.graph, &x.outputs, &e.params, layout, scalar);
    let ops = body.ops();
    let ret = ast::ty_tuple(types.iter().map(|t| rust_type(*t, scalar)).collect());
    // Long f64 bodies take their components in registers, as the plain functions do.
    let by_components = || render::scalar::results_of_components(&body, types, scalar);
    let (stmts, value) = function::by_registers(&body, e, scalar, ret.clone(), by_components)
        .unwrap_or_else(|| render::scalar::results(&body, types, scalar));
    let doc = docs::jacobians_doc(spec, e, ops, layout);
    let sig = function::signature(e, &name, ret, scalar);
    let mut item = function::item(&doc, &body, sig, ast::block(stmts, value).stmts);
    // API.md fixes the tuple, (Q, M3, M3, V) for slerp_shortest.
    if types.len() > 3 {
        if let syn::Item::Fn(f) = &mut item {
            f.attrs.push(ast::attr_list(
                "allow",
                quote::quote! { clippy::type_complexity },
            ));
        }
    }
    Function {
        name: name.clone(),
        item,
        ops,
        funcs: body.funcs(),
    }
}
