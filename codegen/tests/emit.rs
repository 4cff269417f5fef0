//! `quatspec-gen emit`: standalone Rust files that compile alone with `rustc` (`$RUSTC` if set),
//! hold exactly the requested functions, say where they come from, and compute the right thing.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use quatspec_codegen::{sha256_hex, VERSION};

fn gen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_quatspec-gen"))
}

fn rustc() -> OsString {
    std::env::var_os("RUSTC")
        .filter(|r| !r.is_empty())
        .unwrap_or_else(|| "rustc".into())
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("emit-{}", std::process::id()))
        .join(name);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

fn run(cmd: &mut Command) -> Output {
    cmd.output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"))
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Emits into `dir/file` with `args`, and returns the file's text.
fn emit(dir: &Path, file: &str, args: &[&str]) -> String {
    let path = dir.join(file);
    let out = run(gen().arg("emit").args(args).arg("--out").arg(&path));
    assert!(
        out.status.success(),
        "quatspec-gen emit {args:?} failed:\n{}",
        text(&out.stderr)
    );
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Compiles `file` in `dir` with warnings denied; `lib` or `bin`.
fn compile(dir: &Path, file: &str, crate_type: &str) {
    let out = run(Command::new(rustc())
        .current_dir(dir)
        .args([
            "--edition",
            "2021",
            "--crate-type",
            crate_type,
            "-D",
            "warnings",
        ])
        .args(["-C", "debug-assertions=on", "--out-dir", "."])
        .arg(file));
    assert!(
        out.status.success(),
        "rustc {file} failed in {}:\n{}",
        dir.display(),
        text(&out.stderr)
    );
}

/// Writes `main` to `dir/main.rs`, compiles it, runs it and returns what it printed; `what`
/// names the program in a failure.
fn build_and_run(dir: &Path, main: &str, what: &str) -> String {
    std::fs::write(dir.join("main.rs"), main).expect("write main.rs");
    compile(dir, "main.rs", "bin");
    let exe = dir.join(format!("main{}", std::env::consts::EXE_SUFFIX));
    let out = run(&mut Command::new(&exe));
    assert!(
        out.status.success(),
        "{what}: the program failed:\n{}",
        text(&out.stderr)
    );
    text(&out.stdout)
}

/// The names of the `pub fn`s at the top level of a generated file.
fn public_functions(src: &str) -> Vec<String> {
    src.lines()
        .filter_map(|l| l.strip_prefix("pub fn "))
        .map(|l| l.split('(').next().unwrap_or("").to_string())
        .collect()
}

/// The text of the top-level `pub fn function` of a generated file, through its closing brace.
fn function_body(src: &str, function: &str) -> String {
    let start = src
        .find(&format!("\npub fn {function}("))
        .unwrap_or_else(|| panic!("{function} is not in:\n{src}"));
    let body = &src[start..];
    let body = &body[..body.find("\n}\n").map_or(body.len(), |e| e + 3)];
    // An f64 function that passes its components to a local function of them: that function,
    // dedented and under the function's name, is the code.
    match body.find("\n    fn components(") {
        Some(inner) => {
            let inner =
                &body[inner..].replacen("fn components(", &format!("pub fn {function}("), 1);
            let inner = &inner[..inner.find("\n    }\n").map_or(inner.len(), |e| e + 7)];
            inner
                .lines()
                .map(|l| l.strip_prefix("    ").unwrap_or(l))
                .collect::<Vec<_>>()
                .join("\n")
                + "\n"
        }
        None => body.to_string(),
    }
}

/// Writes the project's spec with `probes` appended to `dir/file` and returns its path, for
/// `--spec`.
fn spec_with(dir: &Path, file: &str, probes: &str) -> String {
    let path = dir.join(file);
    std::fs::write(&path, format!("{}\n{probes}", quatspec_core::SPEC_SOURCE))
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    path.to_string_lossy().into_owned()
}

/// Emits `functions` of the spec file `spec` into `dir/probe.rs` (sv layout) and returns its text.
fn emit_probes(dir: &Path, scalar: &str, spec: &str, functions: &str) -> String {
    emit(
        dir,
        "probe.rs",
        &[
            "--layout",
            "sv",
            "--scalar",
            scalar,
            "--spec",
            spec,
            "--functions",
            functions,
        ],
    )
}

#[test]
fn every_layout_and_scalar_compiles_alone() {
    let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
    let hash = sha256_hex(spec.source.as_bytes());
    for layout in ["sv", "vs"] {
        for scalar in ["f32", "f64"] {
            let dir = scratch(&format!("all_{layout}_{scalar}"));
            let file = format!("quat_{layout}_{scalar}.rs");
            let src = emit(&dir, &file, &["--layout", layout, "--scalar", scalar]);
            // The header: spec hash, generator version, the command line.
            let header: Vec<&str> = src.lines().take(5).collect();
            let header = header.join("\n");
            assert!(header.contains(&format!("spec sha256: {hash}")), "{header}");
            assert!(
                header.contains(&format!("quatspec-codegen {VERSION}")),
                "{header}"
            );
            assert!(
                header.contains(&format!(
                    "regenerate: quatspec-gen emit --layout {layout} --scalar {scalar} --out "
                )),
                "{header}"
            );
            // Every public function, checked variant and function with Jacobians, each with
            // its rustdoc; no table.
            let fns = public_functions(&src);
            for e in &spec.entries {
                if e.kind == quatspec_core::EntryKind::Public {
                    assert!(fns.contains(&e.name), "{layout} {scalar}: no {}", e.name);
                    if let Some(c) = &e.checked {
                        assert!(fns.contains(&c.name), "{layout} {scalar}: no {}", c.name);
                    }
                    if !e.jacobians.is_empty() {
                        let j = quatspec_core::check::jacobians_name(&e.name, e.jacobians.len());
                        assert!(fns.contains(&j), "{layout} {scalar}: no {j}");
                    }
                }
            }
            assert!(!src.contains("mod table"));
            assert!(!src.contains("libm"));
            // One line of operations for each function and function with Jacobians, and one
            // for each checked variant's guard.
            let public = spec
                .entries
                .iter()
                .filter(|e| e.kind == quatspec_core::EntryKind::Public);
            let ops = src.lines().filter(|l| l.starts_with("/// Operations: "));
            let (guards, functions): (Vec<&str>, Vec<&str>) =
                ops.partition(|l| l.contains(" for the guard, then those of `"));
            let with_jacobians = public.clone().filter(|e| !e.jacobians.is_empty()).count();
            assert_eq!(functions.len(), public.clone().count() + with_jacobians);
            assert_eq!(guards.len(), public.filter(|e| e.checked.is_some()).count());
            compile(&dir, &file, "lib");
        }
    }
}

const MAIN: &str = r#"
mod quat;

fn close(a: &[T], b: &[T], tol: T) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

fn main() {
    // Hamilton: i j = k, j i = -k.
    let (i, j, k) = (q(0.0, 1.0, 0.0, 0.0), q(0.0, 0.0, 1.0, 0.0), q(0.0, 0.0, 0.0, 1.0));
    assert_eq!(quat::mul(i, j), k);
    assert_eq!(quat::mul(j, i), q(-0.0, 0.0, 0.0, -1.0));
    // A quarter turn about z maps x to y, and two of them map x to -x.
    let h = core::f64::consts::FRAC_PI_4 as T;
    let quarter = q(h.cos(), 0.0, 0.0, h.sin());
    let p = quat::rotate(quarter, [1.0, 0.0, 0.0]);
    assert!(close(&p, &[0.0, 1.0, 0.0], TOL), "{p:?}");
    let half = quat::mul(quarter, quarter);
    let p = quat::rotate(half, [1.0, 0.0, 0.0]);
    assert!(close(&p, &[-1.0, 0.0, 0.0], TOL), "{p:?}");
    // The active rotation of y about x is z.
    let about_x = q(h.cos(), h.sin(), 0.0, 0.0);
    let p = quat::rotate(about_x, [0.0, 1.0, 0.0]);
    assert!(close(&p, &[0.0, 0.0, 1.0], TOL), "{p:?}");
    println!("ok {LAYOUT}");
}
"#;

/// The quaternion constructor of the test program for a layout: `q(s, x, y, z)`.
fn constructor(layout: &str) -> &'static str {
    match layout {
        "sv" => "fn q(s: T, x: T, y: T, z: T) -> [T; 4] { [s, x, y, z] }\n",
        _ => "fn q(s: T, x: T, y: T, z: T) -> [T; 4] { [x, y, z, s] }\n",
    }
}

#[test]
fn an_emitted_subset_compiles_into_a_program_that_runs() {
    for layout in ["sv", "vs"] {
        for scalar in ["f32", "f64"] {
            let dir = scratch(&format!("subset_{layout}_{scalar}"));
            let src = emit(
                &dir,
                "quat.rs",
                &[
                    "--layout",
                    layout,
                    "--scalar",
                    scalar,
                    "--functions",
                    "mul,rotate",
                ],
            );
            assert_eq!(public_functions(&src), ["mul", "rotate"], "{src}");
            assert!(src.contains("regenerate: quatspec-gen emit --layout"));
            assert!(src.contains("--functions mul,rotate --out"));
            let tol = if scalar == "f32" { "1e-6" } else { "1e-14" };
            let main = format!(
                "type T = {scalar};\nconst TOL: T = {tol};\nconst LAYOUT: &str = \"{layout}\";\n{}{MAIN}",
                constructor(layout)
            );
            let out = build_and_run(&dir, &main, &format!("{layout} {scalar}"));
            assert_eq!(out.trim(), format!("ok {layout}"));
        }
    }
}

const SAME_MAIN: &str = r#"
#[path = "lanes.rs"]
mod lanes;
#[path = "scalar.rs"]
mod scalar;

fn main() {
    // Every bit pattern is a component: all exponents, signed zeros, subnormals, infinities,
    // NaNs; and small integers, whose products cancel exactly.
    let mut x: u64 = 0x2545_F491_4F6C_DD1D;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let mut component = move || {
        let r = next();
        if r & 1 == 0 {
            f32::from_bits((r >> 32) as u32)
        } else {
            ((r >> 8) % 9) as f32 - 4.0
        }
    };
    let same = |a: [f32; 4], b: [f32; 4]| {
        a.iter()
            .zip(&b)
            .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()))
    };
    for n in 0..200_000 {
        let a = [component(), component(), component(), component()];
        let b = [component(), component(), component(), component()];
        let w = [component(), component(), component()];
        let t = component();
        // Unit quaternions too: the interpolations assume them.
        let unit = |q: [f32; 4]| {
            let n = q.iter().map(|x| x * x).sum::<f32>().sqrt();
            q.map(|x| x / n)
        };
        let (ua, ub, ut) = (unit(a), unit(b), (t / 4.0).fract());
        let results = [
            ("mul", lanes::mul(a, b), scalar::mul(a, b)),
            ("normalize", lanes::normalize(a), scalar::normalize(a)),
            ("step", lanes::step(a, w, t), scalar::step(a, w, t)),
            ("integrate", lanes::integrate(a, w, t), scalar::integrate(a, w, t)),
            ("slerp", lanes::slerp(a, b, t), scalar::slerp(a, b, t)),
            ("slerp unit", lanes::slerp(ua, ub, ut), scalar::slerp(ua, ub, ut)),
            (
                "slerp_shortest",
                lanes::slerp_shortest(ua, ub, ut),
                scalar::slerp_shortest(ua, ub, ut),
            ),
        ];
        for (name, got, want) in results {
            assert!(
                same(got, want),
                "case {n}: {name}({a:?}, {b:?}, {w:?}, {t:?}) = {got:?}, scalar {want:?}"
            );
        }
        // Three lanes of four: the fourth is padded so that the same comparison applies.
        let pad = |v: [f32; 3]| [v[0], v[1], v[2], 0.0];
        let results = [
            ("rotate", lanes::rotate(a, w), scalar::rotate(a, w)),
            ("rotate unit", lanes::rotate(ua, w), scalar::rotate(ua, w)),
            ("rotate_inverse", lanes::rotate_inverse(a, w), scalar::rotate_inverse(a, w)),
        ];
        for (name, got, want) in results {
            assert!(
                same(pad(got), pad(want)),
                "case {n}: {name}({a:?}, {w:?}) = {got:?}, scalar {want:?}"
            );
        }
    }
    println!("ok");
}
"#;

#[test]
fn sse2_bodies_compute_what_the_scalar_code_computes_bit_for_bit() {
    // Elsewhere the generated code takes its scalar bodies, and the comparison would be of the
    // scalar code with itself: say so instead of passing.
    if !cfg!(all(target_arch = "x86_64", target_feature = "sse2")) {
        eprintln!("skipped: the SSE2 bodies are compiled only on x86-64");
        return;
    }
    for layout in ["sv", "vs"] {
        let dir = scratch(&format!("lanes_{layout}"));
        let functions = "mul,normalize,step,integrate,slerp,slerp_shortest,rotate,rotate_inverse";
        let args = [
            "--layout",
            layout,
            "--scalar",
            "f32",
            "--functions",
            functions,
        ];
        let lanes = emit(&dir, "lanes.rs", &args);
        let scalar = emit(&dir, "scalar.rs", &[&args[..], &["--scalar-only"]].concat());
        // One store of the result in each function, two in slerp (its weight form and its arc).
        assert_eq!(lanes.matches("_mm_storeu_ps").count(), 9, "{lanes}");
        // rotate in two stages of lanes: v + v, then t = (v + v) × p, then p + s t + v × t.
        for f in ["rotate", "rotate_inverse"] {
            let body = function_body(&lanes, f);
            assert_eq!(body.matches("_mm_shuffle_ps").count(), 7, "{body}");
            assert_eq!(body.matches("_mm_mul_ps").count(), 5, "{body}");
            assert!(
                body.contains("_mm_set_ps(p[2], p[2], p[1], p[0])"),
                "{body}"
            );
            assert!(body.contains("[out[0], out[1], out[2]]"), "{body}");
        }
        assert!(!scalar.contains("_mm_"), "{scalar}");
        assert!(
            scalar.contains("--scalar-only"),
            "the command line in the header"
        );
        assert_eq!(build_and_run(&dir, SAME_MAIN, layout).trim(), "ok");
    }
}

/// A guarded lane form: the likely arm of an `unlikely` branch in lanes, with the sum of four
/// lanes the condition reads formed by two shuffles (normalize, and the examples of
/// `examples/run/lanes.qspec`, which `cargo test --test examples` checks bit for bit); a sum
/// of three terms and one is not one.
/// The f32 code of `functions` of `examples/run/lanes.qspec` in `layout`, written into `dir`.
fn lanes_example(dir: &Path, layout: &str, functions: &str) -> String {
    let spec = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/examples/run/lanes.qspec"
    );
    emit(
        dir,
        &format!("lanes_example_{layout}.rs"),
        &[
            "--layout",
            layout,
            "--scalar",
            "f32",
            "--spec",
            spec,
            "--functions",
            functions,
        ],
    )
}

#[test]
fn an_unlikely_branch_takes_a_lane_form_for_its_likely_arm() {
    let dir = scratch("guarded");
    for layout in ["sv", "vs"] {
        let src = lanes_example(
            &dir,
            layout,
            "guarded_unit,guarded_scaled,guarded_uneven,guarded_conj,guarded_cross,\
             guarded_double,guarded_tenth,guarded_large,guarded_named",
        );
        for f in ["guarded_unit", "guarded_scaled", "guarded_conj"] {
            let body = function_body(&src, f);
            assert_eq!(body.matches("_mm_shuffle_ps").count(), 2, "{body}");
            assert_eq!(body.matches("_mm_sqrt_ps").count(), 1, "{body}");
            assert_eq!(body.matches("_mm_div_ps").count(), 1, "{body}");
            assert!(body.contains("= cold_arm("), "{body}");
        }
        // The sum's terms take b shuffled (one more shuffle); the constant ½ is a splat.
        let cross = function_body(&src, "guarded_cross");
        assert_eq!(cross.matches("_mm_shuffle_ps").count(), 3, "{cross}");
        assert!(cross.contains("_mm_set1_ps(0.5)"), "{cross}");
        assert!(cross.contains("_mm_sub_ps"), "{cross}");
        let conj = function_body(&src, "guarded_conj");
        assert!(conj.contains("_mm_set1_ps(-2.0)"), "{conj}");
        // No sum of four lanes: the doc does not speak of one.
        let double = function_body(&src, "guarded_double");
        assert!(double.contains("_mm_set1_ps(2.0)"), "{double}");
        let doc = &src[..src.find("pub fn guarded_double").unwrap_or(0)];
        let doc = &doc[doc.rfind("pub fn ").unwrap_or(0)..];
        assert!(
            doc.contains("(0 shuffles, 1 product, 0 sums and differences"),
            "{doc}"
        );
        assert!(!doc.contains("four terms"), "{doc}");
        for f in [
            "guarded_uneven",
            "guarded_tenth",
            "guarded_large",
            "guarded_named",
        ] {
            let body = function_body(&src, f);
            assert!(!body.contains("_mm_"), "{f}: {body}");
        }
        let project = emit(
            &dir,
            &format!("normalize_{layout}.rs"),
            &[
                "--layout",
                layout,
                "--scalar",
                "f32",
                "--functions",
                "normalize",
            ],
        );
        let body = function_body(&project, "normalize");
        let vector = &body[body.find("unsafe {").unwrap_or(0)..];
        let ops: Vec<&str> = vector
            .split("_mm_")
            .skip(1)
            .map(|w| w.split(['(', ':']).next().unwrap_or(""))
            .collect();
        assert_eq!(
            ops,
            [
                "loadu_ps",
                "mul_ps",
                "shuffle_ps",
                "add_ps",
                "shuffle_ps",
                "add_ps",
                "cvtss_f32",
                "sqrt_ps",
                "div_ps",
                "storeu_ps"
            ],
            "{body}"
        );
    }
}

/// A long `f32` function with a quaternion result (it calls sin, cos, atan2 or exp, and the
/// compiler does not inline it into a large caller) gathers its four components in one register
/// and stores them at once on x86-64, since a caller's 16-byte load of a result stored in pieces
/// waits for the stores to reach the cache. A function the compiler inlines
/// (`from_rotation_matrix`) and the `f64` functions store their components as the compiler
/// pairs them.
#[test]
fn a_long_f32_quaternion_result_leaves_in_one_store() {
    let dir = scratch("one_store");
    let whole = "_mm_setr_ps(value[0], value[1], value[2], value[3])";
    for layout in ["sv", "vs"] {
        for (scalar, stored_whole) in [("f32", true), ("f64", false)] {
            let src = emit(
                &dir,
                "stores.rs",
                &[
                    "--layout",
                    layout,
                    "--scalar",
                    scalar,
                    "--functions",
                    "from_rotation_vector,exp,log,pow,from_rotation_matrix",
                ],
            );
            for function in ["from_rotation_vector", "exp", "log", "pow"] {
                let body = function_body(&src, function);
                assert_eq!(
                    body.contains(whole),
                    stored_whole,
                    "{layout} {scalar} {function}:\n{body}"
                );
            }
            let inlined = function_body(&src, "from_rotation_matrix");
            assert!(!inlined.contains("_mm_"), "{layout} {scalar}:\n{inlined}");
            compile(&dir, "stores.rs", "lib");
        }
    }
}

/// A function whose result is a branch's values returns them from each arm: from_rotation_matrix
/// (four arms, nested) and normalize (an out-of-line arm) bind no tuple to assemble the result
/// after the branch, which costs shuffles the arrays do not; in the vs layout too, where the
/// result takes the branch's values in another order. The functions still compile and run in the other tests.
#[test]
fn a_result_that_is_a_branch_is_returned_from_its_arms() {
    let dir = scratch("branch_tail");
    // Arms returning `[..]`: four inline ones; normalize's two, one of them the call.
    for (function, arms, layout) in [
        ("from_rotation_matrix", 4, "sv"),
        ("normalize", 2, "sv"),
        ("from_rotation_matrix", 4, "vs"),
        ("normalize", 2, "vs"),
    ] {
        let src = emit(
            &dir,
            "tail.rs",
            &[
                "--layout",
                layout,
                "--scalar",
                "f32",
                "--functions",
                function,
            ],
        );
        let body = function_body(&src, function);
        assert!(
            !body.contains("let ("),
            "{layout} {function} binds a tuple:\n{body}"
        );
        let returned = body
            .lines()
            .map(str::trim)
            .filter(|l| l.starts_with('[') && l.ends_with(']'))
            .count();
        assert_eq!(
            returned, arms,
            "{layout} {function} should return an array from each of its {arms} arms:\n{body}"
        );
        compile(&dir, "tail.rs", "lib");
    }
}

#[test]
fn a_checked_variant_brings_the_function_it_calls() {
    let dir = scratch("checked");
    let src = emit(
        &dir,
        "quat.rs",
        &[
            "--layout",
            "vs",
            "--scalar",
            "f32",
            "--functions",
            "try_normalize",
        ],
    );
    assert_eq!(public_functions(&src), ["normalize", "try_normalize"]);
    compile(&dir, "quat.rs", "lib");
    // The base function alone comes without its variant.
    let src = emit(
        &dir,
        "base.rs",
        &[
            "--layout",
            "vs",
            "--scalar",
            "f32",
            "--functions",
            "normalize",
        ],
    );
    assert_eq!(public_functions(&src), ["normalize"]);
    compile(&dir, "base.rs", "lib");
}

#[test]
fn a_spec_of_ones_own_is_emitted_from_its_file() {
    let dir = scratch("own_spec");
    let spec_path = dir.join("mine.qspec");
    let own = format!(
        "{}\n/// Twice the rotation angle: q ⊗ q.\n#[row(6)]\n#[jacobians(q)]\npub fn square(q: Quat) -> Quat {{\n    mul(q, q)\n}}\n",
        quatspec_core::SPEC_SOURCE
    );
    std::fs::write(&spec_path, &own).expect("write spec");
    let spec_arg = spec_path.to_string_lossy().into_owned();
    let src = emit(
        &dir,
        "quat.rs",
        &[
            "--layout",
            "sv",
            "--scalar",
            "f64",
            "--spec",
            &spec_arg,
            "--functions",
            "square,square_with_jacobian,rotate",
        ],
    );
    // `#[jacobians(q)]` gives `square_with_jacobian`, derived from the spec.
    assert_eq!(
        public_functions(&src),
        ["rotate", "square", "square_with_jacobian"]
    );
    assert!(src.contains(&format!("spec sha256: {}", sha256_hex(own.as_bytes()))));
    assert!(src.contains(&format!("from {spec_arg}.")));
    assert!(src.contains("entry `square`"));
    compile(&dir, "quat.rs", "lib");
}

#[test]
fn errors_are_reported_not_panicked() {
    let dir = scratch("errors");
    let bad = dir.join("bad.qspec");
    std::fs::write(
        &bad,
        "#[row(1)]\npub fn f(q: Quat) -> Quat {\n    q + 1\n}\n",
    )
    .expect("write");
    let bad_arg = bad.to_string_lossy().into_owned();
    let cases: Vec<(Vec<&str>, i32, String)> = vec![
        (
            vec![
                "emit",
                "--layout",
                "sv",
                "--scalar",
                "f64",
                "--functions",
                "mul,nope",
            ],
            2,
            "unknown function `nope` in --functions".into(),
        ),
        (
            vec![
                "emit",
                "--layout",
                "sv",
                "--scalar",
                "f64",
                "--functions",
                "rotate_as_written",
            ],
            2,
            "is a literal form of the table".into(),
        ),
        (
            vec!["emit", "--scalar", "f64"],
            2,
            "needs `--layout sv`".into(),
        ),
        (
            vec!["emit", "--layout", "xyzw", "--scalar", "f64"],
            2,
            "not `xyzw`".into(),
        ),
        (
            vec!["emit", "--layout", "sv", "--scalar", "f16"],
            2,
            "not `f16`".into(),
        ),
        (vec!["emit", "--layout"], 2, "needs a value".into()),
        (
            vec!["doc", "--layout", "sv"],
            2,
            "has no option `--layout`".into(),
        ),
        (vec!["frobnicate"], 2, "unknown command".into()),
        (vec![], 2, "expected a command".into()),
        (
            vec![
                "emit",
                "--layout",
                "sv",
                "--scalar",
                "f64",
                "--spec",
                "/nonexistent/x.qspec",
            ],
            1,
            "cannot read /nonexistent/x.qspec".into(),
        ),
        (
            vec![
                "emit", "--layout", "sv", "--scalar", "f64", "--spec", &bad_arg,
            ],
            1,
            format!("{bad_arg}:3:"),
        ),
        (vec!["doc", "--spec", &bad_arg], 1, format!("{bad_arg}:3:")),
        (
            vec![
                "emit", "--lang", "glsl", "--layout", "sv", "--scalar", "f32",
            ],
            2,
            "`--lang` is `rust`, `c` or `wgsl`, not `glsl`".into(),
        ),
        (
            vec![
                "emit", "--lang", "wgsl", "--layout", "sv", "--scalar", "f64",
            ],
            2,
            "WGSL has no f64".into(),
        ),
        (
            vec![
                "emit", "--lang", "c", "--layout", "sv", "--scalar", "f64", "--prefix", "9q_",
            ],
            2,
            "`--prefix` is the start of an identifier".into(),
        ),
        (
            vec![
                "emit",
                "--lang",
                "c",
                "--layout",
                "sv",
                "--scalar",
                "f64",
                "--scalar-only",
            ],
            2,
            "`--scalar-only` is for Rust".into(),
        ),
        (
            vec![
                "emit", "--layout", "sv", "--scalar", "f64", "--prefix", "q_",
            ],
            2,
            "`--prefix` is for `--lang c` and `--lang wgsl`".into(),
        ),
        (
            vec![
                "emit", "--lang", "c", "--layout", "sv", "--scalar", "f64", "--spec", &bad_arg,
            ],
            1,
            format!("{bad_arg}:3:"),
        ),
    ];
    for (args, code, needle) in cases {
        let out = run(gen().args(&args));
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
        assert!(
            err.contains(&needle),
            "{args:?}: expected {needle:?} in:\n{err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    // A spec error is `file:line:col: error: message`.
    let out = run(gen().args(["doc", "--spec", &bad_arg]));
    let err = text(&out.stderr);
    let first = err.lines().next().unwrap_or("");
    assert!(
        first.starts_with(&format!("{bad_arg}:3:")) && first.contains(": error: "),
        "{first}"
    );
    // --help is not an error.
    let out = run(gen().arg("--help"));
    assert!(out.status.success());
    assert!(text(&out.stdout).contains("quatspec-gen emit --layout sv|vs"));
}

/// The identifiers of a line of Rust, in order.
fn identifiers(line: &str) -> Vec<&str> {
    line.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| w.starts_with(|c: char| c.is_alphabetic() || c == '_'))
        .collect()
}

/// Work that waits for no library call, and that a call's result waits for, is emitted before the
/// first call (work no call's result waits for comes after the calls: the test above): every float register
/// is caller-saved, so the compiler keeps code on its side of a call, and from_rotation_vector's
/// n + z written in the expression after the sincos was added after it, on the way to the
/// division. Checked on f64 bodies (the f32 ones end in lane forms) without
/// an out-of-line arm (log's has calls of its own, emitted before the hot path), region by
/// region: after the first line with a call in a region, every one-line `let` of it calls the
/// library or reads a name bound by such a line. An arm of an `if` is a region of its own, as
/// the emitter sorts it: its work cannot move before the branch, so a call before the `if` does
/// not count in the arm (exp calls exp(s) before the branch whose arms take the square root).
/// Work that no call's result waits for is emitted after the calls, not before them: before a
/// call it is live across it, and the compiler stored log's atan terms around the branch of its
/// ln call even where that branch was not taken. Work the call's arm reads
/// stays before it, and work after the call that reads an earlier value keeps that value bound
/// before the call (`work_that_waits_for_no_call_comes_before_the_first`).
/// A constant with an exact decimal is written as the shortest decimal that reads back as the
/// type's nearest value (the exact decimal of a polynomial's coefficient has 50 digits, which
/// clippy's `excessive_precision` rejects), and as the standard library's constant where it is
/// one (`approx_constant` rejects 0.7853981633974483 for π/4); the code computes the same.
#[test]
fn a_constant_is_written_in_the_fewest_digits_that_give_its_value() {
    let probe = "
/// π/4 as f64 holds it, and a coefficient of 53 bits.
#[row(1)]
pub fn literal_probe(a: Scalar) -> Scalar {
    a * (884279719003555 / 1125899906842624) + a * a * (-6004799503160633 / 18014398509481984)
}

/// π/4 to 21 bits, whose shortest f32 decimal is 0.785398: clippy's `approx_constant` takes it
/// for π/4 (found in review).
#[row(1)]
pub fn near_constant_probe(a: Scalar) -> Scalar {
    a * (1647099 / 2097152)
}
";
    let dir = scratch("literals");
    let spec = spec_with(&dir, "literals.qspec", probe);
    for (scalar, pi_4, third) in [
        ("f64", "core::f64::consts::FRAC_PI_4", "0.33333333333333176"),
        ("f32", "core::f32::consts::FRAC_PI_4", "0.33333334"),
    ] {
        let src = emit_probes(&dir, scalar, &spec, "literal_probe");
        let body = function_body(&src, "literal_probe");
        assert!(body.contains(pi_4), "{scalar}: π/4 as `{pi_4}`:\n{body}");
        assert!(
            body.contains(&format!("* {third}")),
            "{scalar}: `{third}`:\n{body}"
        );
        assert!(
            !body.contains("0.785398163397448"),
            "{scalar}: no digits of π/4:\n{body}"
        );
        let src_near = emit_probes(&dir, scalar, &spec, "near_constant_probe");
        let near = function_body(&src_near, "near_constant_probe");
        if scalar == "f32" {
            assert!(
                near.contains("1647099.0 / 2097152.0"),
                "f32: a quotient:\n{near}"
            );
        } else {
            assert!(
                near.contains("0.785398006439209"),
                "f64: its decimal:\n{near}"
            );
        }
        let file = format!("near_{scalar}.rs");
        std::fs::write(dir.join(&file), &src_near).unwrap_or_else(|e| panic!("{file}: {e}"));
        compile(&dir, &file, "lib");
        let file = format!("literals_{scalar}.rs");
        std::fs::write(dir.join(&file), &src).unwrap_or_else(|e| panic!("{file}: {e}"));
        compile(&dir, &file, "lib");
    }
}

#[test]
fn work_that_no_call_waits_for_comes_after_the_branch_of_a_call() {
    let probe = "
/// A call in one arm of a branch, work it reads, work only the output waits for, and calls
/// two deep.
#[row(1)]
pub fn call_order_probe(a: Scalar, b: Scalar) -> Quat {
    let f = b * b + a;
    let l = if a * a < 1 { a } else { ln(f) };
    let r = sqrt(b) * b + b;
    let t = atan(sin(b) * b);
    (l, [r, t * b, t + b])
}
";
    let dir = scratch("call_after");
    let spec = spec_with(&dir, "call_after.qspec", probe);
    let src = emit_probes(&dir, "f64", &spec, "call_order_probe");
    let body = function_body(&src, "call_order_probe");
    let at = |what: &str| {
        body.find(what)
            .unwrap_or_else(|| panic!("no `{what}` in:\n{body}"))
    };
    assert!(
        at("b * b + a") < at("math::ln("),
        "what the call's arm reads comes before it:\n{body}"
    );
    assert!(
        at("math::ln(") < at("math::sqrt("),
        "work no call waits for comes after the branch of the call:\n{body}"
    );
    // A call that feeds only the output keeps its level: the branch of ln (one call deep)
    // before the atan of a sine (two deep; found in review: the branch had moved after it).
    assert!(
        at("math::ln(") < at("math::atan("),
        "a call keeps its level:\n{body}"
    );
    // The project's log: its angle (from the square root of |v|², on to the output only) after
    // the branch of ln, in the hot path of each scalar type.
    for scalar in ["f64", "f32"] {
        let src = emit(
            &dir,
            &format!("log_{scalar}.rs"),
            &["--layout", "sv", "--scalar", scalar, "--functions", "log"],
        );
        let body = function_body(&src, "log");
        // The arm of the function's own `if` on the safe range, after the out-of-line one (in
        // f32, inside the block whose value is stored whole).
        let own_else = match scalar {
            "f32" => "\n        } else {\n",
            _ => "\n    } else {\n",
        };
        let hot = &body[body.rfind(own_else).unwrap_or(0)..];
        let ln = hot
            .find("math::ln(")
            .unwrap_or_else(|| panic!("no ln in:\n{hot}"));
        let sqrt = hot
            .find("math::sqrt(")
            .unwrap_or_else(|| panic!("no sqrt in:\n{hot}"));
        assert!(
            ln < sqrt,
            "log {scalar}: the angle before the branch of ln:\n{hot}"
        );
    }
}

#[test]
fn work_that_waits_for_no_call_comes_before_the_first() {
    let dir = scratch("call_order");
    let functions = [
        "from_rotation_vector",
        "exp",
        "step",
        "integrate",
        "slerp_shortest",
    ];
    let src = emit(
        &dir,
        "order.rs",
        &[
            "--layout",
            "sv",
            "--scalar",
            "f64",
            "--functions",
            &functions.join(","),
        ],
    );
    let calls = [
        "math::sin(",
        "math::cos(",
        "math::exp(",
        "math::ln(",
        "math::acos(",
        "math::atan(",
        "math::atan2(",
        "math::powf(",
    ];
    for function in functions {
        let body = function_body(&src, function);
        let mut waiting: Vec<&str> = Vec::new();
        let mut seen_call = false;
        // The `if`s open around the line: the brace depth inside them, whether a call came
        // before them in the enclosing region, whether one of their arms so far had one, and
        // whether it is the body of a cold arm's function (a region of its own, which runs
        // where it is called, not where it is written).
        let mut open: Vec<(usize, bool, bool, bool)> = Vec::new();
        let mut depth = 0usize;
        let mut pending_fn: Option<bool> = None;
        for line in body.lines().map(str::trim) {
            if line == "} else {" {
                if let Some((_, _, any_arm, _)) = open.last_mut() {
                    *any_arm |= seen_call;
                    seen_call = false;
                }
            }
            // A signature may span lines: the function's body opens at its first `{`.
            if line.starts_with("fn ") {
                pending_fn = Some(seen_call);
                seen_call = false;
            }
            depth += line.matches('{').count();
            depth -= line.matches('}').count().min(depth);
            while open.last().is_some_and(|&(d, _, _, _)| depth < d) {
                if let Some((_, before, any_arm, is_fn)) = open.pop() {
                    seen_call = if is_fn {
                        before
                    } else {
                        before || any_arm || seen_call
                    };
                }
            }
            if line.ends_with('{') {
                if let Some(before) = pending_fn.take() {
                    open.push((depth, before, false, true));
                    continue;
                }
            }
            if line.ends_with('{') && (line.starts_with("if ") || line.contains(" = if ")) {
                open.push((depth, seen_call, false, false));
                seen_call = false;
            }
            let calls_here = calls.iter().any(|c| line.contains(c));
            seen_call |= calls_here;
            let Some(rest) = line.strip_prefix("let ") else {
                continue;
            };
            if !seen_call || !line.ends_with(';') {
                continue;
            }
            let (name, value) = rest.split_once(" = ").unwrap_or((rest, ""));
            let waits = calls_here || identifiers(value).iter().any(|w| waiting.contains(w));
            assert!(
                waits,
                "{function}: `{line}` waits for no call but comes after one:\n{body}"
            );
            waiting.push(name.trim());
        }
        assert!(seen_call, "{function} calls no library function:\n{body}");
    }
}

/// In a lane form, a product's sign flip goes to a factor from a parameter, not to the product:
/// the parameter is loaded on entry, so its `xorps` runs while the computed values (step's
/// sincos) are still on their way, where a flip of the product sat on the path to the result.
/// Checked on the SSE2 bodies of
/// both layouts: no sign flip takes a product, and none in step or integrate takes a vector made
/// from the computed values. (A flip is an `xorps`, or in a form of parameters only a product by
/// ±1.)
#[test]
fn sign_flips_go_to_factors_that_are_ready_first() {
    for layout in ["sv", "vs"] {
        let dir = scratch(&format!("flips_{layout}"));
        let functions = ["mul", "step", "integrate"];
        let src = emit(
            &dir,
            "flips.rs",
            &[
                "--layout",
                layout,
                "--scalar",
                "f32",
                "--functions",
                &functions.join(","),
            ],
        );
        for function in functions {
            let body = function_body(&src, function);
            // What each vector is made from: a product, or the vectors it shuffles or flips.
            let mut products: Vec<&str> = Vec::new();
            let mut from_computed: Vec<&str> = vec!["computed_v"];
            let mut flips = 0;
            for line in body.lines().map(str::trim) {
                let Some((name, value)) =
                    line.strip_prefix("let ").and_then(|l| l.split_once(" = "))
                else {
                    continue;
                };
                let args = identifiers(value.split_once('(').map_or("", |(_, a)| a));
                // A sign flip: `xorps` with a mask, or a product by a vector of ±1.
                let flip = value.starts_with("_mm_xor_ps(") || value.contains(", _mm_set_ps(");
                if value.starts_with("_mm_mul_ps(") && !flip {
                    products.push(name);
                } else if flip {
                    flips += 1;
                    let flipped = args.first().copied().unwrap_or("");
                    assert!(
                        !products.contains(&flipped),
                        "{layout} {function}: `{line}` flips a product:\n{body}"
                    );
                    if function != "mul" {
                        assert!(
                            !from_computed.contains(&flipped),
                            "{layout} {function}: `{line}` flips a computed vector:\n{body}"
                        );
                    }
                }
                let derived = value.starts_with("_mm_shuffle_ps::<") || flip;
                if derived && args.iter().any(|a| from_computed.contains(a)) {
                    from_computed.push(name);
                }
            }
            assert!(flips > 0, "{layout} {function} flips no sign:\n{body}");
        }
    }
}

const RANGE_MAIN: &str = r#"
#[path = "probe.rs"]
mod probe;

fn main() {
    let lo: T = T::EPSILON * T::EPSILON;
    let hi: T = 1.0 / lo;
    // The bounds of the probes whose bounds the generator might evaluate otherwise than the
    // code does, as the emitted code computes them.
    let (tight_lo, tight_hi) = (probe::tight_lo(0.0), probe::tight_hi(0.0));
    let cancelled_lo = probe::cancelled_lo(0.0);
    // The bounds, their neighbours, every class of float, and random bit patterns.
    let mut xs: Vec<T> = vec![
        0.0, -0.0, T::MIN_POSITIVE, -T::MIN_POSITIVE, T::MIN_POSITIVE / 8.0, 1.0, -1.0,
        T::MAX, -T::MAX, T::INFINITY, -T::INFINITY, T::NAN, -T::NAN,
        T::from_bits(!0), T::from_bits(!0 >> 1), 0.5, 0.9999, -0.5, 2.0, 1e-15, -1e-15,
    ];
    for b in [lo, hi, -lo, -hi, tight_lo, tight_hi, cancelled_lo, T::EPSILON, 0.5, 2.0] {
        let bits = b.to_bits();
        for d in 0..4 {
            xs.push(T::from_bits(bits.wrapping_sub(d)));
            xs.push(T::from_bits(bits.wrapping_add(d)));
        }
    }
    let mut r: u64 = 0x9E37_79B9_7F4A_7C15;
    for _ in 0..1_000_000 {
        r ^= r << 13;
        r ^= r >> 7;
        r ^= r << 17;
        xs.push(T::from_bits(r as Bits));
    }
    for x in xs {
        let inside = x > lo && x < hi;
        let probes = [
            ("in_range_probe", probe::in_range_probe(x), inside),
            ("out_of_range_probe", probe::out_of_range_probe(x), !inside),
            ("signed_range_probe", probe::signed_range_probe(x), x > -1.0 && x < 1.0),
            ("negative_top_probe", probe::negative_top_probe(x), lo < x && x < -T::EPSILON),
            ("literal_range_probe", probe::literal_range_probe(x), x > 0.5 && x < 2.0),
            ("tight_range_probe", probe::tight_range_probe(x), x > tight_lo && x < tight_hi),
            ("cancelled_probe", probe::cancelled_probe(x), x > cancelled_lo && x < hi),
        ];
        for (name, got, want) in probes {
            assert_eq!(got, if want { 1.0 } else { 0.0 }, "{name}({x:e}), bits {:#x}", x.to_bits());
        }
    }
    println!("ok");
}
"#;

#[test]
fn a_range_of_constants_is_tested_on_the_bits_as_the_floats_would_be() {
    let probes = "
/// 1 inside (ε², 1/ε²).
#[row(2)]
pub fn in_range_probe(x: Scalar) -> Scalar {
    if x > eps() * eps() && x < 1 / (eps() * eps()) { 1 } else { 0 }
}

/// 1 outside it: the comparisons the other way round, in the other order, negated.
#[row(2)]
pub fn out_of_range_probe(x: Scalar) -> Scalar {
    if !(1 / (eps() * eps()) > x && eps() * eps() < x) { 1 } else { 0 }
}

/// A range reaching below zero, whose floats do not order as their bits.
#[row(2)]
pub fn signed_range_probe(x: Scalar) -> Scalar {
    if x > -1 && x < 1 { 1 } else { 0 }
}

/// An upper bound below zero: always 0.
#[row(2)]
pub fn negative_top_probe(x: Scalar) -> Scalar {
    if x > eps() * eps() && x < -eps() { 1 } else { 0 }
}

/// Bounds written as literals, whose type only the comparison with x gives.
#[row(2)]
pub fn literal_range_probe(x: Scalar) -> Scalar {
    if x > 0.5 && x < 2 { 1 } else { 0 }
}

/// 1 + 2^-24 + 2^-60, which rounds to 1 + 2^-23 in f32, but to 1 through f64.
#[row(2)]
pub fn tight_lo(x: Scalar) -> Scalar {
    1152921573326323713 / 1152921504606846976
}

/// 1 + 3 2^-24 - 2^-60, which rounds to 1 + 2^-23 in f32, but to 1 + 2^-22 through f64.
#[row(2)]
pub fn tight_hi(x: Scalar) -> Scalar {
    1152921710765277183 / 1152921504606846976
}

/// Between those two: no f32 at all, two floats apart through f64.
#[row(2)]
pub fn tight_range_probe(x: Scalar) -> Scalar {
    if x > 1152921573326323713 / 1152921504606846976 && x < 1152921710765277183 / 1152921504606846976 { 1 } else { 0 }
}

/// ε less a quotient near it, which cancels: 0 through f64, below 0 in f32.
#[row(2)]
pub fn cancelled_lo(x: Scalar) -> Scalar {
    eps() - 1152921573326323713 / 9671406556917033397649408
}

/// Above that lower bound and below 1/ε²: negative x inside in f32.
#[row(2)]
pub fn cancelled_probe(x: Scalar) -> Scalar {
    if x > eps() - 1152921573326323713 / 9671406556917033397649408 && x < 1 / (eps() * eps()) { 1 } else { 0 }
}
";
    for scalar in ["f32", "f64"] {
        let dir = scratch(&format!("range_{scalar}"));
        let spec = spec_with(&dir, "probe.qspec", probes);
        let src = emit_probes(
            &dir,
            scalar,
            &spec,
            "in_range_probe,out_of_range_probe,signed_range_probe,negative_top_probe,\
             literal_range_probe,tight_lo,tight_hi,tight_range_probe,cancelled_lo,cancelled_probe",
        );
        for (function, on_bits) in [
            ("in_range_probe", true),
            ("out_of_range_probe", true),
            ("signed_range_probe", false),
        ] {
            let body = function_body(&src, function);
            assert_eq!(
                body.contains("::to_bits("),
                on_bits,
                "{scalar} {function}, tested on the bits: {on_bits}?\n{body}"
            );
        }
        let bits = if scalar == "f32" { "u32" } else { "u64" };
        let main = format!("type T = {scalar};\ntype Bits = {bits};\n{RANGE_MAIN}");
        let out = build_and_run(&dir, &main, &format!("range {scalar}"));
        assert_eq!(out.trim(), "ok");
    }
}

#[test]
fn a_branch_that_an_enclosing_arm_decides_is_emitted_as_that_arm() {
    let probe = "
/// Each arm tests its own condition again, the else arm through a negation and a conjunction.
#[row(2)]
pub fn nested_probe(x: Scalar) -> Scalar {
    if x > 1 {
        if x > 1 { 2 * x } else { 3 * x }
    } else {
        if !(x > 1) && x < 5 { 4 * x } else { 5 * x }
    }
}
";
    let dir = scratch("nested_branch");
    let spec = spec_with(&dir, "nested.qspec", probe);
    let src = emit_probes(&dir, "f64", &spec, "nested_probe");
    let body = function_body(&src, "nested_probe");
    // The inner test of the else arm keeps only its second comparison, x < 5, which no arm
    // decides; the then arm's inner test is gone with its else arm.
    assert_eq!(body.matches("if ").count(), 2, "{body}");
    assert!(!body.contains("3.0 * x") && !body.contains('!'), "{body}");
    assert!(body.contains("if x < 5.0 {"), "{body}");
    let main = r#"
#[path = "probe.rs"]
mod probe;

fn main() {
    for (x, want) in [(2.0, 4.0), (1.0, 4.0), (0.5, 2.0), (-3.0, -12.0), (1e300, 2e300)] {
        assert_eq!(probe::nested_probe(x), want, "x = {x}");
    }
    // NaN: x > 1 is false, !(x > 1) true, x < 5 false: the last arm, 5 x.
    assert!(probe::nested_probe(f64::NAN).is_nan());
    println!("ok");
}
"#;
    assert_eq!(build_and_run(&dir, main, "nested branches").trim(), "ok");
}

#[test]
fn every_value_bound_is_read() {
    // Values bound for a use that the emitted code does not make: the comparisons of a range
    // tested on the bits, and the operands of an arm that an enclosing arm rules out. An
    // unread binding fails the build of the generated code under `-D warnings`.
    let probe = "
/// An arm that tests one side of its range again.
#[row(2)]
pub fn range_again_probe(x: Scalar) -> Scalar {
    if x > eps() && x < 1 / eps() {
        if x > eps() { 2 * x } else { 3 * x }
    } else {
        x
    }
}

/// Two ranges sharing their lower comparison.
#[row(2)]
pub fn two_ranges_probe(x: Scalar) -> Scalar {
    (if x > eps() && x < 1 / eps() { 1 } else { 0 }) + (if x > eps() && x < 2 / eps() { 1 } else { 0 })
}

/// A value that only the ruled-out arm of a decided branch reads.
#[row(2)]
pub fn ruled_out_probe(x: Scalar, y: Scalar) -> Scalar {
    if x > 1 {
        if x > 1 || y * y > 2 { x } else { y * y }
    } else {
        5
    }
}

/// A value both arms compute, computed before the branch, where x > 1 is not known: it reads
/// the branch p there, which each arm alone would have decided.
#[row(2)]
pub fn hoisted_probe(x: Scalar) -> Scalar {
    let p = if x > 1 { x + 1 } else { x + 2 };
    if x > 1 { p * p } else { p * p + 1 }
}

/// Unread parameters named as the generated code names things of its own.
#[row(2)]
pub fn names_probe(sqrt: Scalar, to_bits: Scalar, wrapping_sub: Scalar, y: Scalar) -> Scalar {
    if unlikely(y > 0.5 && y < 2) { sqrt(y) } else { 0 }
}
";
    for scalar in ["f32", "f64"] {
        let dir = scratch(&format!("bound_read_{scalar}"));
        let spec = spec_with(&dir, "probe.qspec", probe);
        emit_probes(
            &dir,
            scalar,
            &spec,
            "range_again_probe,two_ranges_probe,ruled_out_probe,hoisted_probe,names_probe",
        );
        let main = format!(
            r#"
type T = {scalar};
#[path = "probe.rs"]
mod probe;

fn main() {{
    let e = T::EPSILON;
    for x in [-1.0, 0.0, e, e * 1.5, 1.0, 3.0, 1.5 / e, 3.0 / e, T::INFINITY, T::NAN] {{
        let inside = x > e && x < 1.0 / e;
        let want = if inside {{ 2.0 * x }} else {{ x }};
        assert_eq!(probe::range_again_probe(x).to_bits(), want.to_bits(), "{{x}}");
        let want = T::from(u8::from(inside)) + T::from(u8::from(x > e && x < 2.0 / e));
        assert_eq!(probe::two_ranges_probe(x), want, "{{x}}");
        for y in [0.0, 2.0] {{
            let want = if x > 1.0 {{ x }} else {{ 5.0 }};
            assert_eq!(probe::ruled_out_probe(x, y).to_bits(), want.to_bits(), "{{x}} {{y}}");
        }}
        let p = if x > 1.0 {{ x + 1.0 }} else {{ x + 2.0 }};
        let want = if x > 1.0 {{ p * p }} else {{ p * p + 1.0 }};
        assert_eq!(probe::hoisted_probe(x).to_bits(), want.to_bits(), "{{x}}");
        let want = if x > 0.5 && x < 2.0 {{ x.sqrt() }} else {{ 0.0 }};
        assert_eq!(probe::names_probe(7.0, 7.0, 7.0, x).to_bits(), want.to_bits(), "{{x}}");
    }}
    println!("ok");
}}
"#
        );
        assert_eq!(
            build_and_run(&dir, &main, &format!("bound values {scalar}")).trim(),
            "ok"
        );
    }
}

#[test]
fn a_branch_computed_before_an_arm_is_read_there_not_computed_again() {
    // The arm of z > 3 reads p2 through b3 only where k && y > 1 is false, which an arm nested
    // in it decides: the walk that finds what the arms read has to see both of that arm's
    // paths, or the first branch is emitted again inside it.
    let probe = "
/// A value of an earlier branch that an arm reads on one of its nested paths only.
#[row(2)]
pub fn reread_probe(x: Scalar, y: Scalar, z: Scalar) -> Scalar {
    let w0 = if z > 1 { [x * x, x + y, 0] } else { [y * y, y - x, 0] };
    let p = w0.x;
    let p2 = w0.y;
    let k = x > 2;
    let b3 = if k { x + 1 } else { p2 * 3 };
    let n = y * b3;
    let r = if z > 3 { if k && y > 1 { n + 1 } else { n * 2 } } else { p };
    r + p
}
";
    let dir = scratch("reread");
    let spec = spec_with(&dir, "reread.qspec", probe);
    let src = emit_probes(&dir, "f64", &spec, "reread_probe");
    let body = function_body(&src, "reread_probe");
    assert_eq!(body.matches("if z > 1.0").count(), 1, "{body}");
    compile(&dir, "probe.rs", "lib");
}

#[test]
fn a_float_method_of_literals_names_its_type() {
    // `(1.0 / 0.0).is_finite()` and `t0.is_finite()` for `let t0 = if .. { -0.5 } else
    // { -2.0 };` do not compile: the literals' float type is ambiguous there.
    let probe = "
/// A finiteness test of a constant the generator does not fold.
#[row(1)]
pub fn finite_constant_probe(a: Scalar) -> Scalar {
    if is_finite(1 / 0) { a } else { -a }
}

/// A finiteness test of a branch of constants, and a NaN test of a parameter.
#[row(1)]
pub fn finite_branch_probe(a: Scalar) -> Scalar {
    let c = if a < min_positive() { -0.5 } else { -2 };
    if is_finite(c) && a == a { a } else { 2 * a }
}
";
    let dir = scratch("typed_methods");
    let spec = spec_with(&dir, "typed.qspec", probe);
    for scalar in ["f32", "f64"] {
        let src = emit_probes(
            &dir,
            scalar,
            &spec,
            "finite_constant_probe,finite_branch_probe",
        );
        assert!(
            src.contains(&format!("{scalar}::is_finite(1.0 / 0.0)")),
            "{src}"
        );
        assert!(src.contains(&format!("{scalar}::is_finite(t0)")), "{src}");
        assert!(src.contains("!a.is_nan()"), "{src}");
        compile(&dir, "probe.rs", "lib");
    }
}

#[test]
fn a_chain_of_branches_each_read_by_both_arms_is_emitted_once_each() {
    // a_i reads a_(i-1) in its then arm and in an arm nested in its else arm. With each such
    // branch left in the arms that read it, every level held two copies of the one before:
    // 2^12 copies of a1 here, 2.4 MB of code, where 12 branches do.
    let mut probe = String::from(
        "
/// A chain of branches, each read by both arms of the next.
#[row(2)]
pub fn chain_probe(x: Scalar) -> Scalar {
    let a0 = x * x;
",
    );
    for i in 1..=12 {
        probe += &format!(
            "    let a{i} = if x > {i} {{ a{j} * 2 }} else {{ if x < -{i} {{ a{j} + 1 }} else {{ x }} }};\n",
            j = i - 1
        );
    }
    probe += "    a12\n}\n";
    let dir = scratch("branch_chain");
    let spec = spec_with(&dir, "chain.qspec", &probe);
    let src = emit_probes(&dir, "f64", &spec, "chain_probe");
    let body = function_body(&src, "chain_probe");
    for i in 1..=12 {
        assert_eq!(
            body.matches(&format!("if x > {i}.0 {{")).count(),
            1,
            "level {i}:\n{body}"
        );
    }
    let main = r#"
#[path = "probe.rs"]
mod probe;

fn reference(x: f64) -> f64 {
    let mut a = x * x;
    for i in 1..=12 {
        let c = i as f64;
        a = if x > c { a * 2.0 } else if x < -c { a + 1.0 } else { x };
    }
    a
}

fn main() {
    for x in [-20.0, -12.5, -5.5, -1.5, -0.5, 0.0, 0.5, 1.5, 3.5, 11.5, 13.0, 1e10, f64::NAN] {
        let (got, want) = (probe::chain_probe(x), reference(x));
        assert!(got == want || (got.is_nan() && want.is_nan()), "x = {x}: {got} against {want}");
    }
    println!("ok");
}
"#;
    assert_eq!(
        build_and_run(&dir, main, "the chain of branches").trim(),
        "ok"
    );
}

#[test]
fn a_deep_chain_of_shared_values_is_emitted_promptly() {
    // Each binding uses the one before twice: 40 nodes, 2^40 paths. The generator's passes over
    // the graph visit each node once (a recursion through both operands took 5 s at 16 deep and
    // did not end at 20).
    // `name`0 = init, then `name`i = step with k standing for `name`(i - 1).
    let chain = |name: &str, init: &str, step: &str| -> String {
        let mut s = format!("    let {name}0 = {init};\n");
        for i in 1..=40 {
            s += &format!(
                "    let {name}{i} = {};\n",
                step.replace('k', &format!("{name}{}", i - 1))
            );
        }
        s
    };
    let probe = format!(
        "
/// Deep chains of shared constants, of shared values, and of shared conditions.
#[row(2)]
pub fn deep_probe(x: Scalar) -> Scalar {{
{}{}    let c0 = x > 0;
{}    if c40 && x < 1 / (eps() * eps()) {{ x * k40 + y40 }} else {{ x }}
}}

/// Deep chains of branches: on the value before, and reading it in both arms only.
#[row(2)]
pub fn deep_branches_probe(x: Scalar) -> Scalar {{
{}{}    a40 + b40
}}

/// A condition on a deep chain, which both arms of a branch read and the branch hoists.
#[row(2)]
pub fn deep_hoisted_probe(x: Scalar, y: Scalar) -> Scalar {{
{}    let d = !(x > 1 && z40 > 2);
    let w = if x > 1 {{ d || y < 0 }} else {{ d }};
    if w {{ 1 }} else {{ 0 }}
}}
",
        chain("k", "eps()", "k * k + k"),
        chain("y", "x", "k * k + k"),
        (1..=40)
            .map(|i| format!("    let c{i} = c{} && c{};\n", i - 1, i - 1))
            .collect::<String>(),
        chain("a", "x", "if k > 1 { sqrt(k) + k } else { k * k + k }"),
        chain("b", "x", "if x > 1 { k * k } else { k + 1 }"),
        chain("z", "y", "k * k + k"),
    );
    let dir = scratch("deep_chain");
    let spec = spec_with(&dir, "deep.qspec", &probe);
    let out = dir.join("deep.rs");
    let mut child = gen()
        .args(["emit", "--layout", "sv", "--scalar", "f64", "--spec"])
        .arg(&spec)
        .args([
            "--functions",
            "deep_probe,deep_branches_probe,deep_hoisted_probe",
            "--out",
        ])
        .arg(&out)
        .spawn()
        .expect("run quatspec-gen");
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait for quatspec-gen") {
            break status;
        }
        if start.elapsed() > std::time::Duration::from_secs(60) {
            let _ = child.kill();
            panic!("quatspec-gen emit took over 60 s on chains of 40 shared bindings");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    assert!(
        status.success(),
        "quatspec-gen emit failed on the deep chains"
    );
    compile(&dir, "deep.rs", "lib");
}

#[test]
fn a_comparison_of_the_types_constants_is_decided_for_each_type() {
    // The graph is shared by both types; each type's code takes the arm its constants choose,
    // and counts only that arm's operations.
    let probe = "
/// A formula chosen by type.
#[row(1)]
pub fn type_choice_probe(a: Scalar) -> Scalar {
    if eps() > 1 / 1000000000 { a * 3 } else { a * a * 5 }
}
";
    let dir = scratch("type_choice");
    let spec = spec_with(&dir, "choice.qspec", probe);
    // Through `!`, `&&` and `||`, at the top of a body and in a checked guard as well (found in
    // review: these were left as `!true` and `false & (a > 0.0)`, arms and operations of the
    // other type included, and clippy rejects `!true`).
    let logic = "
/// `&&` of a decision by type.
#[row(1)]
pub fn and_probe(a: Scalar) -> Scalar {
    if eps() > 1 / 1000000000 && a > 0 { sqrt(a) * a * 5 } else { a * 3 }
}

/// `!` of a decision by type.
#[row(1)]
pub fn not_probe(a: Scalar) -> Scalar {
    if !(eps() > 1 / 1000000000) { a * a * 7 } else { a * 3 }
}

/// A checked variant whose guard holds a decision by type.
#[row(1)]
#[checked(try_guard_probe, !(eps() > 1 / 1000000000) && a > 0)]
pub fn guard_probe(a: Scalar) -> Scalar {
    a * 3
}
";
    let logic_spec = spec_with(&dir, "logic.qspec", logic);
    for (scalar, and_body, not_body, guard_body) in [
        ("f32", "if a > 0.0 {", "a * 3.0", "if false {"),
        ("f64", "a * 3.0", "a * a * 7.0", "if a > 0.0 {"),
    ] {
        let src = emit_probes(
            &dir,
            scalar,
            &logic_spec,
            "and_probe,not_probe,guard_probe,try_guard_probe",
        );
        for (function, want) in [
            ("and_probe", and_body),
            ("not_probe", not_body),
            ("try_guard_probe", guard_body),
        ] {
            let body = function_body(&src, function);
            assert!(body.contains(want), "{scalar} {function}: {body}");
            assert!(
                !body.contains("true") && !body.contains("EPSILON"),
                "{scalar} {function}: {body}"
            );
        }
        for function in ["and_probe", "not_probe"] {
            let body = function_body(&src, function);
            assert!(!body.contains("false"), "{scalar} {function}: {body}");
        }
        assert!(!function_body(&src, "not_probe").contains("if "), "{src}");
        if scalar == "f64" {
            assert!(!function_body(&src, "and_probe").contains("if "), "{src}");
        }
        compile(&dir, "probe.rs", "lib");
    }
    for (scalar, taken, other, ops) in [
        ("f32", "a * 3.0", "5.0", "Operations: 1 (1 mul)."),
        ("f64", "a * a * 5.0", "3.0", "Operations: 2 (2 mul)."),
    ] {
        let src = emit_probes(&dir, scalar, &spec, "type_choice_probe");
        let body = function_body(&src, "type_choice_probe");
        assert!(body.contains(taken), "{scalar}: {body}");
        assert!(
            !body.contains(other) && !body.contains("if "),
            "{scalar}: {body}"
        );
        assert!(src.contains(ops), "{scalar}: {src}");
        compile(&dir, "probe.rs", "lib");
    }
}

/// Lane forms of 3-vectors: `turn` (the project's `rotate`) in two stages of lanes, `tilt`
/// with one lane adding where two subtract, `lifted` over values the scalar code computes.
#[test]
fn three_vector_results_take_three_lanes_of_four() {
    let dir = scratch("three_lanes");
    for layout in ["sv", "vs"] {
        let src = lanes_example(
            &dir,
            layout,
            "turn,tilt,lifted,spun,crossed,named_vector,deep",
        );
        let turn = function_body(&src, "turn");
        // v + v and the shuffles of v, t and p: no scalar code before the vectors.
        assert_eq!(turn.matches("_mm_shuffle_ps").count(), 7, "{turn}");
        assert_eq!(turn.matches("_mm_mul_ps").count(), 5, "{turn}");
        assert_eq!(turn.matches("_mm_add_ps").count(), 3, "{turn}");
        assert_eq!(turn.matches("_mm_sub_ps").count(), 2, "{turn}");
        assert!(!turn.contains("computed"), "{turn}");
        let tilt = function_body(&src, "tilt");
        // One sign flip, of lane 0 only (the free lane takes none), and one subtraction.
        assert_eq!(
            tilt.matches("_mm_set_ps(1.0, 1.0, 1.0, -1.0)").count(),
            1,
            "{tilt}"
        );
        assert_eq!(tilt.matches("_mm_sub_ps").count(), 1, "{tilt}");
        assert!(!tilt.contains("_mm_add_ps"), "{tilt}");
        let lifted = function_body(&src, "lifted");
        assert!(
            lifted.contains("let computed: [f32; 4] = [math::sqrt(k), k + 1.0, k, 0.0];"),
            "{lifted}"
        );
        for body in [turn, tilt, lifted] {
            assert!(body.contains("[out[0], out[1], out[2]]"), "{body}");
        }
        // A quaternion result over a 3-vector parameter; a stage of lanes over the scalar
        // stage; and a parameter named as the scalar stage's vector, which keeps scalar code.
        let spun = function_body(&src, "spun");
        assert!(
            spun.contains("_mm_set_ps(w[2], w[2], w[1], w[0])"),
            "{spun}"
        );
        assert!(!spun.contains("[out[0], out[1], out[2]]"), "{spun}");
        let crossed = function_body(&src, "crossed");
        assert!(crossed.contains("let computed: [f32; 4]"), "{crossed}");
        assert_eq!(crossed.matches("_mm_mul_ps").count(), 3, "{crossed}");
        let named = function_body(&src, "named_vector");
        assert!(!named.contains("_mm_"), "{named}");
        // Three stages would do; two of lanes are taken, the deepest (v + v) is scalar code.
        let deep = function_body(&src, "deep");
        assert!(deep.contains("let computed: [f32; 4]"), "{deep}");
        assert_eq!(deep.matches("_mm_sub_ps").count(), 3, "{deep}");
    }
}

/// `emit --lang c` and `--lang wgsl`: the provenance header, `--prefix` naming every function,
/// `--functions` choosing them, and the same bytes on every run.
#[test]
fn c_and_wgsl_files_carry_their_provenance_and_take_a_prefix() {
    let dir = scratch("c_wgsl");
    let c = emit(
        &dir,
        "q.h",
        &[
            "--lang",
            "c",
            "--layout",
            "vs",
            "--scalar",
            "f32",
            "--functions",
            "mul,try_normalize",
            "--prefix",
            "my_",
        ],
    );
    assert!(c.starts_with(&format!(
        "/* @generated by quatspec-codegen {VERSION} from core/spec/quaternions.qspec"
    )));
    let spec = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../core/spec/quaternions.qspec"
    ))
    .expect("spec");
    assert!(c.contains(&format!(" * spec sha256: {}", sha256_hex(spec.as_bytes()))));
    assert!(c.contains("regenerate: quatspec-gen emit --lang c --layout vs --scalar f32"));
    assert!(c.contains("-ffp-contract=off"));
    let functions: Vec<&str> = c
        .lines()
        .filter_map(|l| l.strip_prefix("static inline "))
        .filter_map(|l| {
            l.split_once('(')
                .map(|(head, _)| head.rsplit(' ').next().unwrap_or(""))
        })
        .collect();
    // In spec order, each checked variant after the function it calls.
    assert_eq!(
        functions,
        ["my_bits", "my_normalize", "my_try_normalize", "my_mul"]
    );
    assert!(c.contains("#ifndef MY_H") && c.trim_end().ends_with("#endif /* MY_H */"));
    assert!(c.contains("// Operations: 28 "), "mul's count");
    assert_eq!(
        emit(
            &dir,
            "q2.h",
            &[
                "--lang",
                "c",
                "--layout",
                "vs",
                "--scalar",
                "f32",
                "--functions",
                "mul,try_normalize",
                "--prefix",
                "my_"
            ]
        )
        .replace("q2.h", "q.h"),
        c
    );
    let w = emit(
        &dir,
        "q.wgsl",
        &["--lang", "wgsl", "--layout", "sv", "--functions", "rotate"],
    );
    assert!(w.contains("regenerate: quatspec-gen emit --lang wgsl --layout sv"));
    assert!(w.contains("fn quatspec_sv_rotate(q: vec4<f32>, p: vec3<f32>) -> vec3<f32> {"));
    assert_eq!(w.matches("\nfn ").count(), 1);
}
