//! The spec fuzzer's property (fuzz/src/check.rs) on its corpus, and on mutations of the
//! project's spec (a bounded proptest): every malformed spec is an error with a position, every
//! accepted one generates code that parses.
//!
//! The corpus is derived, not copied: the project's spec, every example spec of
//! `codegen/tests/examples/{pass,fail,run}`, and every input a fuzzer found and that was kept in
//! `fuzz/regressions/`. `fuzz/seed-corpus.sh` writes the same files into `fuzz/corpus/spec` for
//! `cargo fuzz run spec`.

use proptest::prelude::*;

#[path = "../../fuzz/src/check.rs"]
mod check;

/// The files of `dir` (relative to the workspace) whose names end in `suffix`, sorted.
fn files(dir: &str, suffix: &str) -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(dir);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.to_string_lossy().ends_with(suffix))
        .collect();
    files.sort();
    files
}

fn corpus() -> Vec<(String, Vec<u8>)> {
    let mut paths = vec![std::path::Path::new(quatspec_core::SPEC_PATH).to_path_buf()];
    for kind in ["pass", "fail", "run"] {
        paths.extend(files(&format!("codegen/tests/examples/{kind}"), ".qspec"));
    }
    paths.extend(files("fuzz/regressions", ""));
    paths
        .into_iter()
        .filter(|p| p.file_name().is_some_and(|n| n != "README.md"))
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (p.display().to_string(), bytes)
        })
        .collect()
}

#[test]
fn the_fuzz_corpus_holds_the_property() {
    let files = corpus();
    assert!(
        files.len() >= 70,
        "the corpus is missing: {} files",
        files.len()
    );
    let failures: Vec<String> = files
        .iter()
        .filter_map(|(name, bytes)| check::check(bytes).err().map(|e| format!("{name}: {e}")))
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A mutation of the spec text: what an editor, a truncated download or a bad merge does.
#[derive(Clone, Debug)]
enum Mutation {
    Truncate(usize),
    DeleteLine(usize),
    DuplicateLine(usize),
    DeleteChar(usize),
    InsertChar(usize, char),
    SwapLines(usize, usize),
    ReplaceByte(usize, u8),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let chars = prop::sample::select(vec![
        '(', ')', '[', ']', '{', '}', ',', ';', '.', '*', '-', '!', '#', '0', 'x', 'q', ' ', '\n',
        '/', '"',
    ]);
    prop_oneof![
        any::<usize>().prop_map(Mutation::Truncate),
        any::<usize>().prop_map(Mutation::DeleteLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        any::<usize>().prop_map(Mutation::DeleteChar),
        (any::<usize>(), chars).prop_map(|(i, c)| Mutation::InsertChar(i, c)),
        (any::<usize>(), any::<usize>()).prop_map(|(i, j)| Mutation::SwapLines(i, j)),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::ReplaceByte(i, b)),
    ]
}

fn apply(text: &str, muts: &[Mutation]) -> Vec<u8> {
    let mut bytes = text.as_bytes().to_vec();
    for m in muts {
        let n = bytes.len().max(1);
        let mut lines: Vec<Vec<u8>> = bytes.split(|b| *b == b'\n').map(|l| l.to_vec()).collect();
        let nl = lines.len();
        match m {
            Mutation::Truncate(i) => bytes.truncate(i % n),
            Mutation::DeleteChar(i) if !bytes.is_empty() => {
                bytes.remove(i % n);
            }
            Mutation::InsertChar(i, c) => {
                let mut buf = [0u8; 4];
                let at = i % n;
                bytes.splice(at..at, c.encode_utf8(&mut buf).bytes());
            }
            Mutation::ReplaceByte(i, b) if !bytes.is_empty() => bytes[i % n] = *b,
            Mutation::DeleteLine(i) => {
                lines.remove(i % nl);
                bytes = lines.join(&b'\n');
            }
            Mutation::DuplicateLine(i) => {
                let l = lines[i % nl].clone();
                lines.insert(i % nl, l);
                bytes = lines.join(&b'\n');
            }
            Mutation::SwapLines(i, j) => {
                lines.swap(i % nl, j % nl);
                bytes = lines.join(&b'\n');
            }
            _ => {}
        }
    }
    bytes
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn mutated_specs_fail_cleanly_or_generate_parsing_code(muts in prop::collection::vec(mutation(), 1..4)) {
        let bytes = apply(quatspec_core::SPEC_SOURCE, &muts);
        if let Err(e) = check::check(&bytes) {
            return Err(TestCaseError::fail(e));
        }
    }
}

/// Mutants of the project's spec that the checker accepts and that change the generated code
/// must still compile: a few of them, found deterministically (one character deleted at a time
/// from the end of the file backwards), go through rustc.
#[test]
fn accepted_mutants_compile() {
    use quatspec_codegen::{generate_module, MathBackend, Provenance, Scalar, Selection};
    use quatspec_core::Layout;
    let source = quatspec_core::SPEC_SOURCE;
    let provenance = Provenance {
        spec_file: "mutant.qspec".into(),
        command: "test".into(),
    };
    let selection = Selection {
        functions: None,
        table: true,
        scalar_only: false,
        batch: false,
    };
    let generate = |spec: &quatspec_core::Spec| {
        generate_module(
            spec,
            Layout::Vs,
            Scalar::F32,
            MathBackend::Std,
            &selection,
            &provenance,
        )
        .text
    };
    let original =
        generate(&quatspec_core::parse_spec("mutant.qspec", source).expect("the spec parses"));
    let body = |t: &str| t.lines().skip(4).collect::<Vec<_>>().join("\n");
    let mut seen = std::collections::BTreeSet::new();
    let mut compiled = 0;
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("mutants-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let chars: Vec<(usize, char)> = source.char_indices().collect();
    for &(at, ch) in chars.iter().rev().step_by(7) {
        if compiled == 3 {
            break;
        }
        let mutant = format!("{}{}", &source[..at], &source[at + ch.len_utf8()..]);
        let Ok(spec) = quatspec_core::parse_spec("mutant.qspec", &mutant) else {
            continue;
        };
        let text = generate(&spec);
        if body(&text) == body(&original) || !seen.insert(body(&text)) {
            continue;
        }
        let file = dir.join(format!("mutant{compiled}.rs"));
        std::fs::write(&file, &text).expect("write");
        let rustc = std::env::var_os("RUSTC")
            .filter(|r| !r.is_empty())
            .unwrap_or_else(|| "rustc".into());
        let out = std::process::Command::new(rustc)
            .args([
                "--edition",
                "2021",
                "--crate-type",
                "lib",
                "--emit",
                "metadata",
                "-o",
            ])
            .arg(dir.join(format!("mutant{compiled}.rmeta")))
            .arg(&file)
            .output()
            .expect("run rustc");
        assert!(
            out.status.success(),
            "a spec with the character at byte {at} deleted is accepted but its code does not compile:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        compiled += 1;
    }
    assert_eq!(compiled, 3, "found fewer accepted mutants than expected");
    let _ = std::fs::remove_dir_all(&dir);
}
