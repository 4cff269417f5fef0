//! The batch functions of a module (`mul_slice`, `rotate_many`, ...): for every element, the
//! result of a generated function, bit for bit, or of another entry of the spec that computes
//! it (`rotate_many`'s R(q) p). Which exist, and the shape of their parameters, is data
//! (`BATCHES`); what they compute comes from the spec.
//!
//! Where the element function's plan has a vector form ([`crate::render::wide`]), the batch
//! function runs it on x86-64 over as many elements as a register holds, in a structure of
//! arrays: one vector per component, loaded from L elements at once. With `std` and a
//! processor that has AVX, eight `f32` or four `f64` at a time; then four or two with SSE2. The
//! lanes that take an `unlikely` arm, and the elements of the tail, are computed by the element
//! function itself. Elsewhere, and for the other functions, it is a loop over the element
//! function. AVX's operations round as SSE2's, and there is no fused multiply-add, so each
//! result is the same on every path.

use quote::{format_ident, quote};

use quatspec_core::layout::Layout;
use quatspec_core::model::{Entry, Param, Spec, Type};

use crate::function::EntryGraphs;
use crate::plan::{self, Plan, Unpack};
use crate::render::{rust_type, wide::Kernel};
use crate::wide::Isa;
use crate::{ast, render, MathBackend, Scalar};

/// How a batch function takes a parameter of its element function.
#[derive(Clone, Copy)]
enum Takes {
    /// One value per element, from a slice of the same length as `out`.
    Each,
    /// One value for every element.
    Once,
}

/// A batch function: its name, the function it stands for and how it takes each of that
/// function's parameters, and what it says beside its loop. With `via`, an entry of the same
/// signature that computes the element otherwise (where the spec has it), the batch function
/// computes that entry instead, and says `via.1`.
struct Batch {
    name: &'static str,
    element: &'static str,
    takes: &'static [Takes],
    note: &'static str,
    via: Option<(&'static str, &'static str)>,
}

/// The batch functions of `../shared/API.md`'s section "Batch functions".
const BATCHES: [Batch; 6] = [
    Batch {
        name: "mul_slice",
        element: "mul",
        takes: &[Takes::Each, Takes::Each],
        note: "",
        via: None,
    },
    Batch {
        name: "rotate_slice",
        element: "rotate",
        takes: &[Takes::Each, Takes::Each],
        note: "",
        via: None,
    },
    Batch {
        name: "rotate_many",
        element: "rotate",
        takes: &[Takes::Once, Takes::Each],
        note: "One rotation, many points: `rotate` for every point, with `q` in every lane, so \
               that each result is `rotate(q, p[i])` bit for bit.",
        // R(q) p, which the audit proves equal to rotate(q, p) as polynomials. The bound adds
        // the audit's bounds (verify/src/code/rows/rotation*.rs), u = ε/2: R's entries err by
        // ≤ 5u each, 15u|p| for R p; the float product R p adds √3 γ(3)|p| (3 products and 2
        // sums per component, over rows of norm 1); rotate errs by √3 (4γ(3) + 5γ(2))|p|.
        // 7.5ε + 2.6ε + 19.1ε < 30ε.
        via: Some((
            "rotation_matrix_rotates",
            "One rotation, many points: R(q) p for every point, with the entries of R(q) computed \
             once (the entry `rotation_matrix_rotates`, which the audit proves equal to \
             `rotate(q, p)` as polynomials). For unit `q` and finite `p[i]` each result is within \
             30 ε `|p[i]|` of `rotate(q, p[i])`, ε the type's epsilon: the two round differently.",
        )),
    },
    Batch {
        name: "normalize_slice",
        element: "normalize",
        takes: &[Takes::Each],
        note: "",
        via: None,
    },
    Batch {
        name: "to_rotation_matrix_slice",
        element: "to_rotation_matrix",
        takes: &[Takes::Each],
        note: "",
        via: None,
    },
    Batch {
        name: "slerp_shortest_slice",
        element: "slerp_shortest",
        takes: &[Takes::Each, Takes::Each, Takes::Each],
        note: "",
        via: None,
    },
];

/// The instruction sets of the kernels: AVX where the processor has it (asked at run time,
/// with `std`), then SSE2 for what is left of whole SSE2 vectors.
const ISAS: [Isa; 2] = [Isa::Avx, Isa::Sse2];

/// What a batch function is written for: its scalar type, and where its module gets `std`
/// (which asks the processor for AVX).
#[derive(Clone, Copy)]
struct Target {
    scalar: Scalar,
    backend: MathBackend,
}

/// The batch functions whose element function is in `generated`, in [`BATCHES`]' order, and
/// the modules `wide` and `wide_avx` if one of them runs vector kernels. `graphs` holds the expansions of the
/// layout's entries by index, as [`crate::module`] fills it.
pub(crate) fn items(
    spec: &Spec,
    layout: Layout,
    scalar: Scalar,
    backend: MathBackend,
    generated: &[String],
    graphs: &mut [Option<EntryGraphs>],
) -> Vec<syn::Item> {
    let mut items = Vec::new();
    let mut wide = false;
    for b in BATCHES
        .iter()
        .filter(|b| generated.iter().any(|g| g == b.element))
    {
        let Some(element) = spec.entry(b.element) else {
            continue;
        };
        if element.params.len() != b.takes.len() {
            continue;
        }
        // The entry computed: `via`'s where the spec has it with the element's signature.
        let via = b.via.filter(|(v, _)| {
            spec.entry(v).is_some_and(|e| {
                e.ret == element.ret
                    && e.params
                        .iter()
                        .map(|p| p.ty)
                        .eq(element.params.iter().map(|p| p.ty))
            })
        });
        let source = via.map_or(b.element, |(v, _)| v);
        let Some(idx) = spec.entries.iter().position(|e| e.name == source) else {
            continue;
        };
        let e = &spec.entries[idx];
        let x = &graphs[idx]
            .get_or_insert_with(|| EntryGraphs::of(spec, idx, layout))
            .body;
        let plan = plan::plan(&x.graph, &x.outputs, &e.params, layout, scalar);
        let once: Vec<u16> = (0..b.takes.len() as u16)
            .filter(|&k| matches!(b.takes[k as usize], Takes::Once))
            .collect();
        // One kernel per instruction set, or none.
        let kernels: Option<Vec<(Isa, Kernel)>> = ISAS
            .iter()
            .map(|&isa| {
                Some((
                    isa,
                    render::wide::kernel(&plan, scalar, &once, isa.module_name())?,
                ))
            })
            .collect();
        wide |= kernels.is_some();
        let local = via.map(|(_, note)| (note, local_fn(&plan, e, scalar)));
        let target = Target { scalar, backend };
        items.extend(item(e, target, b, kernels, &plan, local));
    }
    if wide {
        for (k, isa) in ISAS.iter().enumerate() {
            items.insert(k, crate::wide::module(scalar, *isa));
        }
    }
    items
}

/// The scalar code of `plan` (of entry `e`) as a function local to the batch function: for
/// the elements its kernel leaves, where the entry is not a function of the module.
fn local_fn(plan: &Plan, e: &Entry, scalar: Scalar) -> syn::Stmt {
    let (stmts, value) = render::scalar::result(plan, e.ret, scalar);
    let sig = ast::Signature {
        public: false,
        name: &e.name,
        params: e
            .params
            .iter()
            .map(|p| (p.name.clone(), rust_type(p.ty, scalar)))
            .collect(),
        ret: rust_type(e.ret, scalar),
    };
    let attrs = vec![ast::attr_list("inline", quote! { always })];
    syn::Stmt::Item(ast::item_fn(attrs, sig, ast::block(stmts, value).stmts))
}

/// Batch function `b`, computing entry `e` (its element function, or its `via`) with `kernel`,
/// one per instruction set (of `e`'s plan `plan`), where it has them; with `local`, the note to
/// say and the local function of `e`, which is not a function of the module.
fn item(
    e: &Entry,
    target: Target,
    b: &Batch,
    kernel: Option<Vec<(Isa, Kernel)>>,
    plan: &Plan,
    local: Option<(&str, syn::Stmt)>,
) -> Option<syn::Item> {
    let scalar = target.scalar;
    let name = format_ident!("{}", b.name);
    let element = format_ident!("{}", e.name);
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
    let how = match (&kernel, &local) {
        (Some(_), None) => format!(
            "on x86-64, {} elements at a time in one register per component ({} with AVX), each \
             result bit for bit `{}`'s (but for the sign of a NaN, which IEEE 754 leaves open)",
            Isa::Sse2.lanes(scalar),
            Isa::Avx.lanes(scalar),
            b.element
        ),
        (Some(_), Some(_)) => format!(
            "on x86-64, {} elements at a time in one register per component ({} with AVX)",
            Isa::Sse2.lanes(scalar),
            Isa::Avx.lanes(scalar),
        ),
        (None, None) => format!(
            "a loop over `{}`, each result bit for bit its own",
            b.element
        ),
        (None, Some(_)) => format!("a loop over `{}`", e.name),
    };
    let eq = if local.is_some() { "≈" } else { "=" };
    let mut doc = vec![
        format!(
            " `out[i] {eq} {}({})` for every i: {how}.",
            b.element,
            call_args.join(", "),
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
    let note = local.as_ref().map_or(b.note, |(note, _)| note);
    if !note.is_empty() {
        doc.push(String::new());
        doc.push(format!(" {note}"));
    }
    let doc_attrs = doc.iter().map(|l| ast::doc(l));
    let vector = match kernel {
        Some(ks) => {
            let signature = quote! { (#(#params,)* out: &mut [#out_ty]) };
            let names: Vec<_> = e
                .params
                .iter()
                .map(|p| format_ident!("{}", p.name))
                .collect();
            let mut stages = Vec::new();
            for (isa, k) in &ks {
                let stage = chunks(k, *isa, scalar, plan, &e.params, e.ret, b, &element, &args)?;
                stages.push(match isa {
                    Isa::Sse2 => stage,
                    Isa::Avx => avx_stage(stage, &signature, &names, target.backend),
                });
            }
            quote! {
                #[cfg(target_arch = "x86_64")]
                let done = {
                    let mut done = 0;
                    #(#stages)*
                    done
                };
                #[cfg(not(target_arch = "x86_64"))]
                let done = 0;
            }
        }
        None => quote! { let done = 0; },
    };
    let local = local.map(|(_, f)| f);
    let tokens = quote! {
        #(#doc_attrs)*
        #[inline]
        pub fn #name(#(#params,)* out: &mut [#out_ty]) {
            assert!(#(#checks)&&*, #message, #(#lens,)* out.len());
            #local
            #vector
            for (i, o) in out.iter_mut().enumerate().skip(done) {
                *o = #element(#(#args),*);
            }
        }
    };
    Some(syn::parse2(tokens).unwrap_or_else(|e| panic!("quatspec-codegen: batch {}: {e}", b.name)))
}

/// The AVX stage `stage` in a function of `signature` compiled for AVX, called with `names`
/// (and `out`) where the processor has AVX: it returns the elements it computed.
fn avx_stage(
    stage: proc_macro2::TokenStream,
    signature: &proc_macro2::TokenStream,
    names: &[syn::Ident],
    backend: MathBackend,
) -> proc_macro2::TokenStream {
    let cfg = match backend {
        MathBackend::CrateFeatures => quote! { #[cfg(feature = "std")] },
        MathBackend::Std => quote! {},
    };
    quote! {
        #cfg
        if std::is_x86_feature_detected!("avx") {
            #[target_feature(enable = "avx")]
            unsafe fn avx #signature -> usize {
                let mut done = 0;
                #stage
                done
            }
            // SAFETY: the processor has AVX.
            done = unsafe { avx(#(#names,)* out) };
        }
    }
}

/// The statements that run kernel `k` of instruction set `isa` (of the element function's plan
/// `plan`, of `params`, returning `ret`) over the whole vectors of `out` from element `done`
/// and advance `done` past them: each chunk's components are loaded as vectors, the kernel's
/// values stored, and the lanes that took an `unlikely` arm computed again by `element(args..)`
/// (`i` the element's index).
#[allow(clippy::too_many_arguments)]
fn chunks(
    k: &Kernel,
    isa: Isa,
    scalar: Scalar,
    plan: &Plan,
    params: &[Param],
    ret: Type,
    b: &Batch,
    element: &syn::Ident,
    args: &[proc_macro2::TokenStream],
) -> Option<proc_macro2::TokenStream> {
    let wide = format_ident!("{}", isa.module_name());
    // AVX's f32 kernels that load and store nothing but quaternions take the elements in the
    // lanes of `PAIRED_LANE`, with a whole 256-bit load per pair (`get4_paired`).
    let paired = isa == Isa::Avx
        && scalar == Scalar::F32
        && ret == Type::Quat
        && params
            .iter()
            .zip(b.takes)
            .all(|(p, t)| p.ty == Type::Quat || matches!(t, Takes::Once));
    let (get4, put4) = if paired {
        (format_ident!("get4_paired"), format_ident!("put4_paired"))
    } else {
        (format_ident!("get4"), format_ident!("put4"))
    };
    // The loads of parameters taken once, before the loop, and of the others, in it.
    let (mut fixed, mut loads) = (Vec::new(), Vec::new());
    for (param, takes) in params.iter().zip(b.takes) {
        let p = format_ident!("{}", param.name);
        if param.ty == Type::Scalar {
            match takes {
                Takes::Each => loads.push(quote! { let #p = #wide::get1(&#p[i..]); }),
                Takes::Once => fixed.push(quote! { let #p = #wide::W::splat(#p); }),
            }
            continue;
        }
        let names = plan.unpack.iter().find_map(|u| match u {
            Unpack::Components {
                param: n, names, ..
            } if **n == *param.name => Some(names),
            _ => None,
        });
        let Some(names) = names else {
            continue;
        };
        let pats: Vec<syn::Pat> = names
            .iter()
            .map(|n| match n {
                Some(n) => ast::pat_var(n),
                None => ast::pat_wild(),
            })
            .collect();
        match (takes, param.ty) {
            (Takes::Each, Type::Quat) => {
                loads.push(quote! { let [#(#pats),*] = #wide::#get4(&#p[i..]); })
            }
            (Takes::Each, Type::Vec3) => {
                loads.push(quote! { let [#(#pats),*] = #wide::get3(&#p[i..]); })
            }
            (Takes::Once, Type::Quat | Type::Vec3) => {
                // Each component on its own: a closure (`map`) would not be compiled for AVX.
                let idx = 0..names.len();
                fixed.push(quote! { let [#(#pats),*] = [#(#wide::W::splat(#p[#idx])),*]; })
            }
            _ => return None,
        }
    }
    let values = &k.values;
    let store = match ret {
        Type::Quat => quote! { #wide::#put4(o, [#(#values),*]); },
        Type::Vec3 => quote! { #wide::put3(o, [#(#values),*]); },
        Type::Mat3 => quote! { #wide::put_mat3(o, [#(#values),*]); },
        _ => return None,
    };
    let (pre, stmts) = (&k.pre, &k.stmts);
    let fixup = if k.cold.is_empty() {
        quote! {}
    } else {
        let masks = k.cold.iter().map(|m| format_ident!("{}", &**m));
        let lane = if paired {
            quote! { #wide::PAIRED_LANE[j] }
        } else {
            quote! { j }
        };
        quote! {
            let cold = #(#masks)|*;
            if cold != 0 {
                for (j, o) in o.iter_mut().enumerate() {
                    if cold >> #lane & 1 != 0 {
                        let i = i + j;
                        *o = #element(#(#args),*);
                    }
                }
            }
        }
    };
    Some(quote! {
        {
            let whole = done + (out.len() - done) / #wide::L * #wide::L;
            #(#fixed)*
            #(#pre)*
            for (c, o) in out[done..whole].chunks_exact_mut(#wide::L).enumerate() {
                let i = done + c * #wide::L;
                #(#loads)*
                #(#stmts)*
                #store
                #fixup
            }
            done = whole;
        }
    })
}
