//! The batch functions of a module (`mul_slice`, `rotate_many`, ...): each a loop over slices
//! that calls a generated function for every element, so that each result is that function's
//! bit for bit. Which exist, and the shape of their parameters, is data (`BATCHES`); their
//! element functions come from the spec.

use quote::{format_ident, quote};

use quatspec_core::model::Spec;

use crate::render::rust_type;
use crate::{ast, Scalar};

/// How a batch function takes a parameter of its element function.
#[derive(Clone, Copy)]
enum Takes {
    /// One value per element, from a slice of the same length as `out`.
    Each,
    /// One value for every element.
    Once,
}

/// A batch function: its name, the function it calls and how it takes each of that function's
/// parameters, and what it says beside its loop.
struct Batch {
    name: &'static str,
    element: &'static str,
    takes: &'static [Takes],
    note: &'static str,
}

/// The batch functions of `../shared/API.md`'s section "Batch functions".
const BATCHES: [Batch; 6] = [
    Batch {
        name: "mul_slice",
        element: "mul",
        takes: &[Takes::Each, Takes::Each],
        note: "",
    },
    Batch {
        name: "rotate_slice",
        element: "rotate",
        takes: &[Takes::Each, Takes::Each],
        note: "",
    },
    Batch {
        name: "rotate_many",
        element: "rotate",
        takes: &[Takes::Once, Takes::Each],
        note: "One rotation, many points. The API allows building the matrix once, within a \
               documented bound of `rotate`; this calls `rotate` for every point, so the bound \
               is 0: each result is `rotate(q, p[i])` bit for bit.",
    },
    Batch {
        name: "normalize_slice",
        element: "normalize",
        takes: &[Takes::Each],
        note: "",
    },
    Batch {
        name: "to_rotation_matrix_slice",
        element: "to_rotation_matrix",
        takes: &[Takes::Each],
        note: "",
    },
    Batch {
        name: "slerp_shortest_slice",
        element: "slerp_shortest",
        takes: &[Takes::Each, Takes::Each, Takes::Each],
        note: "",
    },
];

/// The batch functions whose element function is in `generated`, in [`BATCHES`]' order.
pub(crate) fn items(spec: &Spec, scalar: Scalar, generated: &[String]) -> Vec<syn::Item> {
    BATCHES
        .iter()
        .filter(|b| generated.iter().any(|g| g == b.element))
        .filter_map(|b| item(spec, scalar, b))
        .collect()
}

fn item(spec: &Spec, scalar: Scalar, b: &Batch) -> Option<syn::Item> {
    let e = spec.entry(b.element)?;
    if e.params.len() != b.takes.len() {
        return None;
    }
    let name = format_ident!("{}", b.name);
    let element = format_ident!("{}", b.element);
    let out_ty = rust_type(e.ret, scalar);
    let mut params = Vec::new();
    let mut args = Vec::new();
    let mut slices = Vec::new();
    for (p, takes) in e.params.iter().zip(b.takes) {
        let n = format_ident!("{}", p.name);
        let ty = rust_type(p.ty, scalar);
        match takes {
            Takes::Each => {
                params.push(quote! { #n: &[#ty] });
                args.push(quote! { #n[i] });
                slices.push(p.name.clone());
            }
            Takes::Once => {
                params.push(quote! { #n: #ty });
                args.push(quote! { #n });
            }
        }
    }
    // a.len() == out.len() && b.len() == out.len(), and the message naming every length.
    let checks: Vec<_> = slices
        .iter()
        .map(|s| {
            let s = format_ident!("{s}");
            quote! { #s.len() == out.len() }
        })
        .collect();
    let message = format!(
        "{}: the lengths differ: {}, out has {{}}",
        b.name,
        slices
            .iter()
            .map(|s| format!("{s} has {{}}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let lens: Vec<_> = slices
        .iter()
        .map(|s| {
            let s = format_ident!("{s}");
            quote! { #s.len() }
        })
        .collect();
    let call_args: Vec<String> = e
        .params
        .iter()
        .zip(b.takes)
        .map(|(p, t)| match t {
            Takes::Each => format!("{}[i]", p.name),
            Takes::Once => p.name.clone(),
        })
        .collect();
    let mut doc = vec![
        format!(
            " `out[i] = {}({})` for every i: a loop over `{}`, each result bit for bit its own.",
            b.element,
            call_args.join(", "),
            b.element
        ),
        String::new(),
        format!(
            " Panics when the lengths of {} and `out` differ, naming each (as \
             `copy_from_slice` does).",
            slices
                .iter()
                .map(|s| format!("`{s}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    ];
    if !b.note.is_empty() {
        doc.push(String::new());
        doc.push(format!(" {}", b.note));
    }
    let doc_attrs = doc.iter().map(|l| ast::doc(l));
    let tokens = quote! {
        #(#doc_attrs)*
        #[inline]
        pub fn #name(#(#params,)* out: &mut [#out_ty]) {
            assert!(#(#checks)&&*, #message, #(#lens,)* out.len());
            for (i, o) in out.iter_mut().enumerate() {
                *o = #element(#(#args),*);
            }
        }
    };
    Some(syn::parse2(tokens).unwrap_or_else(|e| panic!("quatspec-codegen: batch {}: {e}", b.name)))
}
