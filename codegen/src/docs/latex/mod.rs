//! The LaTeX of the typed model: each entry's definition, claims and guard, for one layout.
//!
//! Every formula comes from an entry's checked body ([`quatspec_core::model::TExpr`]), rendered for one storage layout:
//!
//! - a quaternion `(s, v)` is a column in the layout's order: `(s; v)` in `sv`, `(v; s)` in `vs`;
//! - a block matrix `[[a, r], [c, M]]` is a `bmatrix` with its blocks in the layout's order
//!   (`vs`: `[[M, c], [r, a]]`); a zero vector literal is **0**, a scalar added to a matrix that is
//!   the number 1 is the identity **1**;
//! - calls of the entries `mul`, `conjugate`, `inverse`, `norm`, `norm_squared`, `dot`, `cross`,
//!   `exp`, `log`, `pow`, `to_rotation_matrix` and `omega_matrix` (with the signatures of the
//!   project's spec) take the table's notation: `a ⊗ b`, `q^*`, `q^{-1}`, `‖q‖`, `‖q‖²`, `a · b`,
//!   `a × b`, `exp(q)`, `log(q)`, `q^t`, **R**(q), **Ω**(ω); any other call is `name(..)`;
//! - built-ins: `skew(v)` is `[v×]`, `transpose(x)` is `x^⊤`, `norm(v)` is `‖v‖`, `abs(x)` is
//!   `|x|` (as `\lvert x \rvert`), `is_finite(x)` is `x ∈ ℝ`, `eps()` is `ε`;
//! - names: vectors bold (`\mathbf{v}`, `\boldsymbol{\omega}`), matrices bold capitals (`m` is
//!   **M**), greek names as greek letters, trailing digits as subscripts (`q1` is `q_1`), `x_dot`
//!   and a one-letter name followed by `d` (`sd`, `vd`) as a dotted letter, the table's unit axis
//!   `z`/`axis` as `\hat{\mathbf{z}}` and `angle` as `\theta` (each only where no other name of
//!   the entry renders the same); the parts of a quaternion `q`: `q.s` is `s`, `q.v` is **v**
//!   (`a.s` is `s_a`);
//! - `let` chains as the table writes them: the bindings, then the result; `let (s, v) = q` is
//!   `q = (s; v)` in the layout's order; a `let` inside an expression is `x with a = ..`;
//! - `if` is a `cases` environment, `else if` chains flattened.
//!
//! The output never contains `|`, so that it can stand in a Markdown table cell, and it is meant
//! for GitHub's inline math (the `` $`..`$ `` form, whose content Markdown leaves alone).
//!
//! `symbols.rs` writes the names (locals, and the table's notation for calls of its entries),
//! `expr.rs` the expressions.

mod expr;
mod symbols;
#[cfg(test)]
mod tests;

use quatspec_core::layout::Layout;
use quatspec_core::model::Spec;

pub use expr::EntryRenderer;

/// A quaternion `(s, v)` as a column in the layout's order.
pub fn quat_column(layout: Layout, s: &str, v: &str) -> String {
    match layout {
        Layout::Sv => format!("\\begin{{pmatrix}} {s} \\\\ {v} \\end{{pmatrix}}"),
        Layout::Vs => format!("\\begin{{pmatrix}} {v} \\\\ {s} \\end{{pmatrix}}"),
    }
}

/// The block matrix `[[a, r], [c, M]]` (scalar, row, column and 3x3 blocks) in the layout's order.
pub fn block_matrix(layout: Layout, a: &str, r: &str, c: &str, m: &str) -> String {
    let body = match layout {
        Layout::Sv => format!("{a} & {r} \\\\ {c} & {m}"),
        Layout::Vs => format!("{m} & {c} \\\\ {r} & {a}"),
    };
    format!("\\begin{{bmatrix}} {body} \\end{{bmatrix}}")
}

/// The definition of entry `idx` for `layout`: its bindings, then `head = result`.
pub fn definition(spec: &Spec, idx: usize, layout: Layout) -> Vec<String> {
    EntryRenderer::new(spec, idx, layout).definition()
}

/// The claims of entry `idx` for `layout`, one list of equations each.
pub fn claims(spec: &Spec, idx: usize, layout: Layout) -> Vec<Vec<String>> {
    let r = EntryRenderer::new(spec, idx, layout);
    spec.entries[idx]
        .claims
        .iter()
        .map(|c| r.claim(&c.expr))
        .collect()
}

/// The guard of entry `idx`'s checked variant, if it has one.
pub fn guard(spec: &Spec, idx: usize, layout: Layout) -> Option<String> {
    let e = &spec.entries[idx];
    e.checked
        .as_ref()
        .map(|c| EntryRenderer::new(spec, idx, layout).render(&c.guard))
}
