//! The WGSL output (`quatspec-gen emit --lang wgsl`) parses and validates with naga, the
//! WebGPU project's shader translator, in both layouts, every function of the API in it; an
//! output with a type error in one function does not.

use naga::valid::{Capabilities, ValidationFlags, Validator};
use quatspec_codegen::{generate_wgsl, wgsl_prefix, Provenance, Selection};
use quatspec_core::model::EntryKind;
use quatspec_core::Layout;

fn wgsl(layout: Layout) -> String {
    let spec = quatspec_core::project_spec().expect("the project's spec");
    let provenance = Provenance {
        spec_file: spec.file.clone(),
        command: format!("quatspec-gen emit --lang wgsl --layout {}", layout.name()),
    };
    generate_wgsl(
        &spec,
        layout,
        &Selection::default(),
        &provenance,
        &wgsl_prefix(layout),
    )
}

/// The module naga makes of `text`, validated, or the error it reports.
fn validate(text: &str) -> Result<naga::Module, String> {
    let module = naga::front::wgsl::parse_str(text).map_err(|e| e.emit_to_string(text))?;
    Validator::new(ValidationFlags::all(), Capabilities::all())
        .validate(&module)
        .map_err(|e| e.emit_to_string(text))?;
    Ok(module)
}

#[test]
fn the_wgsl_output_validates_with_naga_with_every_function() {
    let spec = quatspec_core::project_spec().expect("the project's spec");
    for layout in Layout::ALL {
        let text = wgsl(layout);
        let module = validate(&text).unwrap_or_else(|e| panic!("{}: {e}", layout.name()));
        let names: Vec<&str> = module
            .functions
            .iter()
            .filter_map(|(_, f)| f.name.as_deref())
            .collect();
        let prefix = wgsl_prefix(layout);
        for e in spec.entries.iter().filter(|e| e.kind == EntryKind::Public) {
            let mut wanted = vec![e.name.clone()];
            wanted.extend(e.checked.as_ref().map(|c| c.name.clone()));
            if !e.jacobians.is_empty() {
                wanted.push(quatspec_core::check::jacobians_name(
                    &e.name,
                    e.jacobians.len(),
                ));
            }
            for w in wanted {
                let n = format!("{prefix}{w}");
                assert!(names.contains(&n.as_str()), "{} lacks {n}", layout.name());
            }
        }
        // Deterministic: the same text on every run.
        assert_eq!(wgsl(layout), text);
    }
}

#[test]
fn a_type_error_in_one_function_fails_validation() {
    let text = wgsl(Layout::Vs);
    let start = text.find("fn quatspec_vs_rotate(").expect("rotate");
    let ret = start
        + text[start..]
            .find("return vec3<f32>(")
            .expect("rotate's result");
    let wrong = format!(
        "{}return vec4<f32>({}",
        &text[..ret],
        &text[ret + "return vec3<f32>(".len()..]
    );
    let e = validate(&wrong).expect_err("a vec4 returned as a vec3");
    assert!(
        e.contains("quatspec_vs_rotate") || e.contains("return"),
        "{e}"
    );
}

/// The WGSL snippet of `codegen/EXPORT.md` validates with the file it calls.
#[test]
fn the_documented_wgsl_snippet_validates() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/EXPORT.md"))
        .expect("codegen/EXPORT.md");
    let start = readme
        .find("```wgsl\n")
        .expect("a WGSL snippet in codegen/EXPORT.md")
        + 8;
    let snippet = &readme[start..start + readme[start..].find("```").expect("its end")];
    let text = format!("{}\n{snippet}", wgsl(Layout::Vs));
    validate(&text).unwrap_or_else(|e| panic!("{e}"));
}
