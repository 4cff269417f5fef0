//! The property the spec fuzzer checks, shared with the corpus test in
//! `codegen/tests/fuzz_corpus.rs`: any bytes either give a spec error whose position lies in the
//! file and whose message says something, or a spec whose four generated modules parse as Rust.
//! A panic anywhere is a failure too: the generator panics where it finds itself inconsistent
//! (it writes no `compile_error!` into the code).

use quatspec_codegen::{generate_module, MathBackend, Provenance, Scalar, Selection};
use quatspec_core::Layout;

/// Checks one input; `Err` says which property failed.
pub fn check(bytes: &[u8]) -> Result<(), String> {
    let spec = match quatspec_core::parse_spec_bytes("input.qspec", bytes) {
        Ok(spec) => spec,
        Err(e) => {
            let lines = bytes.split(|b| *b == b'\n').count();
            if e.pos.line == 0 || e.pos.line > lines + 1 || e.pos.col == 0 {
                return Err(format!(
                    "error position outside the file ({lines} lines): {e}"
                ));
            }
            if e.message.trim().is_empty() || e.file != "input.qspec" {
                return Err(format!("error without file or message: {e:?}"));
            }
            return Ok(());
        }
    };
    let provenance = Provenance {
        spec_file: "input.qspec".into(),
        command: "fuzz".into(),
    };
    let selection = Selection {
        functions: None,
        table: true,
        scalar_only: false,
        batch: false,
    };
    for layout in Layout::ALL {
        for scalar in Scalar::ALL {
            let m = generate_module(
                &spec,
                layout,
                scalar,
                MathBackend::Std,
                &selection,
                &provenance,
            );
            if let Err(e) = syn::parse_file(&m.text) {
                return Err(format!(
                    "{}/{}: generated code does not parse: {e}",
                    layout.name(),
                    scalar.name()
                ));
            }
        }
    }
    Ok(())
}
