//! Generates the four modules of `quatspec` from the spec into OUT_DIR, with the crate-level
//! doc (`crate_doc.md`).

use std::path::{Path, PathBuf};

fn main() {
    println!("cargo:rerun-if-changed={}", quatspec_core_path());
    println!("cargo:rerun-if-changed=build.rs");
    println!(
        "cargo:rerun-if-env-changed={}",
        quatspec_codegen::DUMP_DIR_VAR
    );
    let spec = match quatspec_codegen::project_spec() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_default());
    let dump = std::env::var_os(quatspec_codegen::DUMP_DIR_VAR).map(PathBuf::from);
    if let Some(d) = &dump {
        if let Err(e) = std::fs::create_dir_all(d) {
            eprintln!("cannot create {}: {e}", d.display());
            std::process::exit(1);
        }
    }
    let write = |name: &str, text: &str| {
        for dir in std::iter::once(&out_dir).chain(&dump) {
            let path = Path::new(dir).join(name);
            if let Err(e) = std::fs::write(&path, text) {
                eprintln!("cannot write {}: {e}", path.display());
                std::process::exit(1);
            }
        }
    };
    for (name, module) in quatspec_codegen::generate_crate(&spec) {
        write(&name, &module.text);
    }
    write(
        quatspec_codegen::CRATE_DOC_FILE,
        &quatspec_codegen::docs::crate_doc(&spec),
    );
}

fn quatspec_core_path() -> &'static str {
    quatspec_codegen::SPEC_PATH
}
