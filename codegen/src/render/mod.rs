//! Rendering: plans and lane forms as syn's syntax tree, built through [`crate::ast`], and
//! plans as C and WGSL text ([`clike`]).

pub mod clike;
pub mod lanes;
pub mod scalar;
pub mod wide;

use quote::quote;

use quatspec_core::model::Type;

use crate::plan::Arith;
use crate::{ast, Scalar};

pub use lanes::LaneOps;

/// The precedence levels of the expressions the renderers write, loosest first: Rust's, which
/// C's and WGSL's are where the renderers rely on them (both parenthesize a comparison beside
/// `&` and `|`).
pub(crate) mod prec {
    pub const OR: u8 = 1;
    pub const AND: u8 = 2;
    pub const CMP: u8 = 3;
    pub const ADD: u8 = 4;
    pub const MUL: u8 = 5;
    pub const UNARY: u8 = 6;
    pub const ATOM: u8 = 7;
}

/// The precedence level and the Rust operator of an arithmetic operation.
pub(crate) fn arith(op: Arith) -> (u8, syn::BinOp) {
    use syn::BinOp;
    match op {
        Arith::Add => (prec::ADD, BinOp::Add(Default::default())),
        Arith::Sub => (prec::ADD, BinOp::Sub(Default::default())),
        Arith::Mul => (prec::MUL, BinOp::Mul(Default::default())),
        Arith::Div => (prec::MUL, BinOp::Div(Default::default())),
    }
}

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
