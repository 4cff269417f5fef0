//! quatspec-codegen: expands the quaternion spec into Rust source.
//!
//! spec -> [`quatspec_core`] expansion per layout -> a plan of each body ([`plan`]) -> syn's
//! syntax tree ([`render`], through [`ast`]) -> text with `prettyplease`. The output depends on
//! nothing but the spec text, the generator version and, for the project's spec, the audit's
//! committed measurements that the rustdoc quotes: no paths, no timestamps, no hash-map order,
//! no thread count.
//!
//! This file is the facade (the public types) and the driver; `function.rs` assembles one
//! function, `module.rs` a module (with `math.rs`'s `math` module), `text.rs` its text. The
//! documents, the rustdoc of each function among them, are [`docs`]'s.

pub mod ast;
pub mod batch;
pub mod docs;
mod function;
mod jacobians;
pub mod lanes;
mod math;
mod module;
pub mod plan;
pub mod render;
mod text;
mod wide;

use std::collections::BTreeSet;

use quatspec_core::accuracy::Accuracy;
use quatspec_core::layout::Layout;
use quatspec_core::model::{Func, Spec};

pub use function::{generate_function, op_counts};
pub use plan::OpCount;
pub use quatspec_core::sha256::sha256_hex;
pub use quatspec_core::{project_spec, SPEC_PATH};

/// The generator's version, written into every header.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The file the build of `quatspec` writes its crate-level doc to ([`docs::crate_doc`]).
pub const CRATE_DOC_FILE: &str = "crate_doc.md";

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
    /// Only the scalar form of every function: no SSE2 body for lane forms ([`lanes`]), and no
    /// SSE2 store of a long `f32` function's quaternion result.
    pub scalar_only: bool,
    /// The batch functions over slices ([`batch`]) of the functions the module holds.
    pub batch: bool,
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
    generate_measured_module(spec, layout, scalar, backend, selection, provenance, None)
}

/// [`generate_module`], with each function's rustdoc quoting its measured error from
/// `accuracy` (the audit's measurements of this spec's functions, [`project_accuracy`] for the
/// project's).
pub fn generate_measured_module(
    spec: &Spec,
    layout: Layout,
    scalar: Scalar,
    backend: MathBackend,
    selection: &Selection,
    provenance: &Provenance,
    accuracy: Option<&Accuracy>,
) -> Module {
    let job = Job {
        spec,
        layout,
        scalar,
        backend,
        selection,
        provenance,
        accuracy,
    };
    quatspec_core::stack::on_big_stack(|| module_from(&job, &mut Vec::new()))
}

/// What one module is generated from.
pub(crate) struct Job<'a> {
    pub spec: &'a Spec,
    pub layout: Layout,
    pub scalar: Scalar,
    pub backend: MathBackend,
    pub selection: &'a Selection,
    pub provenance: &'a Provenance,
    /// The measured error of each function, for its rustdoc.
    pub accuracy: Option<&'a Accuracy>,
}

/// The module of `job`, with the expansions of the layout's entries by index, filled as they
/// are first needed.
fn module_from(job: &Job, graphs: &mut Vec<Option<function::EntryGraphs>>) -> Module {
    let (file, functions) = module::tree(job, graphs);
    Module {
        text: text::module_text(job.spec, job.layout, job.scalar, job.provenance, &file),
        functions,
    }
}

/// The C99 header of `selection`'s functions in `layout` and `scalar`, each named `prefix` and
/// its name (`quatspec_vs_f64_mul` with the default prefix, [`c_prefix`]); from the same plans
/// as the Rust module, printed by [`render::clike`].
pub fn generate_c(
    spec: &Spec,
    layout: Layout,
    scalar: Scalar,
    selection: &Selection,
    provenance: &Provenance,
    prefix: &str,
) -> String {
    quatspec_core::stack::on_big_stack(|| {
        text::c::header(spec, layout, scalar, selection, provenance, prefix)
    })
}

/// The default prefix of the C functions' names: `quatspec_vs_f64_`.
pub fn c_prefix(layout: Layout, scalar: Scalar) -> String {
    text::c::default_prefix(layout, scalar)
}

/// The WGSL file of `selection`'s functions in `layout` (f32: WGSL's float), each named
/// `prefix` and its name (`quatspec_vs_mul` with the default prefix, [`wgsl_prefix`]); from
/// the same plans as the Rust module, printed by [`render::clike`].
pub fn generate_wgsl(
    spec: &Spec,
    layout: Layout,
    selection: &Selection,
    provenance: &Provenance,
    prefix: &str,
) -> String {
    quatspec_core::stack::on_big_stack(|| {
        text::wgsl::file(spec, layout, selection, provenance, prefix)
    })
}

/// The default prefix of the WGSL functions' names: `quatspec_vs_`.
pub fn wgsl_prefix(layout: Layout) -> String {
    text::wgsl::default_prefix(layout)
}

/// The audit's measurements of the project's functions: the committed accuracy file
/// ([`quatspec_core::ACCURACY_FILE`]).
pub fn project_accuracy() -> Result<Accuracy, String> {
    Accuracy::from_json(quatspec_core::ACCURACY_SOURCE).map_err(|e| {
        format!(
            "{}: {e}: rerun `{}`",
            quatspec_core::ACCURACY_FILE,
            quatspec_core::accuracy::COMMAND
        )
    })
}

/// Whether `spec` is the project's own, which [`project_accuracy`] measures.
pub fn is_project_spec(spec: &Spec) -> bool {
    spec.file == quatspec_core::SPEC_FILE && spec.source == quatspec_core::SPEC_SOURCE
}

/// The file name of the crate module for a layout and scalar type (`sv_f64.rs`).
pub fn module_file_name(layout: Layout, scalar: Scalar) -> String {
    format!("{}_{}.rs", layout.name(), scalar.name())
}

/// All four modules of the `quatspec` crate, as (file name, text), in a fixed order.
///
/// Each layout's two modules are generated on a thread of their own (with
/// [`quatspec_core::stack::STACK`]), from expansions they share; the layouts share nothing.
/// The text does not depend on the threads: each module is generated as it would be alone,
/// and the results are put in the order of [`Layout::ALL`] and [`Scalar::ALL`].
pub fn generate_crate(spec: &Spec) -> Vec<(String, Module)> {
    let prov = Provenance::crate_build();
    let sel = Selection {
        functions: None,
        table: true,
        scalar_only: false,
        batch: true,
    };
    // The committed measurements are of the project's spec only.
    let accuracy = is_project_spec(spec)
        .then(|| project_accuracy().unwrap_or_else(|e| panic!("quatspec-codegen: {e}")));
    let layout_modules = |layout: Layout| {
        let mut graphs = Vec::new();
        Scalar::ALL
            .iter()
            .map(|&scalar| {
                let job = Job {
                    spec,
                    layout,
                    scalar,
                    backend: MathBackend::CrateFeatures,
                    selection: &sel,
                    provenance: &prov,
                    accuracy: accuracy.as_ref(),
                };
                (
                    module_file_name(layout, scalar),
                    module_from(&job, &mut graphs),
                )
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
        // The function bodies are syn's trees built by the renderers (`ast`), not parsed from
        // text: a parenthesis they failed to put in would print as code that means something
        // else. The text parsed again must give the same tree.
        let spec = project_spec().unwrap_or_else(|e| panic!("{e}"));
        let sel = Selection {
            functions: None,
            table: true,
            scalar_only: false,
            batch: true,
        };
        for layout in Layout::ALL {
            for scalar in Scalar::ALL {
                let job = Job {
                    spec: &spec,
                    layout,
                    scalar,
                    backend: MathBackend::CrateFeatures,
                    selection: &sel,
                    provenance: &Provenance::crate_build(),
                    accuracy: None,
                };
                let (file, _) = module::tree(&job, &mut Vec::new());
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
