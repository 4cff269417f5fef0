//! Rendering: plans and lane forms as syn's syntax tree, built through [`crate::ast`], and
//! plans as C and WGSL text ([`clike`]).

pub mod clike;
pub mod lanes;
pub mod scalar;

use quote::quote;

use quatspec_core::model::Type;

use crate::{ast, Scalar};

pub use lanes::LaneOps;

/// The Rust type of a value of type `ty` in `scalar`'s code.
pub fn rust_type(ty: Type, scalar: Scalar) -> syn::Type {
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

/// `#[cold]` and `#[inline(never)]`: a function out of the hot path, which the compiler does not
/// merge back into it.
pub fn out_of_line() -> Vec<syn::Attribute> {
    vec![
        ast::attr("cold"),
        ast::attr_list("inline", quote! { never }),
    ]
}

/// For a function whose code negates a comparison (`!(a >= b)`, true for NaN as well, as the
/// spec means it): the allowance of clippy's lint against that form.
pub fn negated_comparison_allow(negated: bool) -> Option<syn::Attribute> {
    negated.then(|| ast::attr_list("allow", quote! { clippy::neg_cmp_op_on_partial_ord }))
}
