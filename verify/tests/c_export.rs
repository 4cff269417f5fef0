//! The C export (`quatspec-gen emit --lang c`) against the test vectors and against the Rust
//! functions: each of the four headers compiles without a warning under the three compilers'
//! flags of the issue, and a driver compiled with gcc at -O2 (with -ffp-contract=off) and at
//! -O0 passes every case of the matching vectors file and returns the Rust function's result
//! bit for bit.
//!
//! The test needs gcc and g++. Where they are missing it fails and says so: it never passes
//! without having compiled the C.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use quatspec_codegen::{c_prefix, generate_c, Provenance, Scalar, Selection};
use quatspec_core::model::{EntryKind, Spec, Type};
use quatspec_core::Layout;
use quatspec_verify::vectors::{
    self, error_ulp, Generated, Implementation, Precision, Value, Vectors,
};

/// A folder of the test's own under the target directory.
fn work_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("cannot make {}: {e}", dir.display()));
    dir
}

/// Runs a compiler; a missing one fails the test with what to install.
fn compile(compiler: &str, args: &[&str]) {
    let out = Command::new(compiler)
        .args(args)
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "the C export's test needs `{compiler}` and cannot run it ({e}): install it \
             (Debian: apt-get install gcc g++); this test does not pass without a C compiler"
            )
        });
    assert!(
        out.status.success(),
        "{compiler} {}\n{}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn scalar_of(p: Precision) -> Scalar {
    match p {
        Precision::F64 => Scalar::F64,
        Precision::F32 => Scalar::F32,
    }
}

fn components(ty: Type) -> usize {
    match ty {
        Type::Scalar | Type::Bool => 1,
        Type::Vec3 | Type::Row3 => 3,
        Type::Quat => 4,
        Type::Mat3 => 9,
        Type::Mat4 => 16,
    }
}

/// The C declaration of a local array (or scalar) for a value of type `ty`.
fn decl(t: &str, name: &str, ty: Type) -> String {
    match ty {
        Type::Scalar | Type::Bool => format!("{t} {name}[1]"),
        Type::Mat3 => format!("{t} {name}[3][3]"),
        Type::Mat4 => format!("{t} {name}[4][4]"),
        _ => format!("{t} {name}[{}]", components(ty)),
    }
}

/// How a value of type `ty` declared by [`decl`] is passed.
fn pass(name: &str, ty: Type) -> String {
    match ty {
        Type::Scalar | Type::Bool => format!("{name}[0]"),
        Type::Mat3 | Type::Mat4 => format!("(const T (*)[{}]){name}", components(ty).isqrt()),
        _ => name.to_string(),
    }
}

/// A driver for the header: each line of standard input is a function's name and its inputs'
/// bits (in the order of the parameters, matrices row by row); it prints the result's bits, or
/// `null` where a try_ function wrote nothing.
fn driver(spec: &Spec, header: &str, p: Precision, prefix: &str) -> String {
    let (t, bits, fmt, parse) = match p {
        Precision::F64 => ("double", "uint64_t", "PRIu64", "strtoull"),
        Precision::F32 => ("float", "uint32_t", "PRIu32", "strtoul"),
    };
    let mut s = format!(
        "#include <inttypes.h>\n#include <stdio.h>\n#include <stdlib.h>\n#include <string.h>\n\
         #include \"{header}\"\n\ntypedef {t} T;\ntypedef {bits} B;\n\
         static T get(char **at) {{ union {{ T f; B u; }} v; v.u = (B){parse}(*at, at, 10); return v.f; }}\n\
         static void put(const T *x, int n) {{ for (int i = 0; i < n; i++) {{ union {{ T f; B u; }} v; v.f = x[i]; \
         printf(i ? \" %\" {fmt} : \"%\" {fmt}, v.u); }} printf(\"\\n\"); }}\n\n\
         int main(void) {{\n    static char line[1 << 16];\n    while (fgets(line, sizeof line, stdin)) {{\n        \
         line[strcspn(line, \"\\n\")] = 0;\n        char *at = strchr(line, ' ');\n        if (at) *at++ = 0; else at = line + strlen(line);\n"
    );
    let mut first = true;
    for e in spec.entries.iter().filter(|e| e.kind == EntryKind::Public) {
        let mut names = vec![(e.name.clone(), false)];
        if let Some(c) = &e.checked {
            names.push((c.name.clone(), true));
        }
        for (name, checked) in names {
            let _ = writeln!(
                s,
                "        {}if (strcmp(line, \"{name}\") == 0) {{",
                if first { "" } else { "else " }
            );
            first = false;
            for prm in &e.params {
                let _ = writeln!(s, "            {};", decl("T", &prm.name, prm.ty));
                let _ = writeln!(
                    s,
                    "            for (int i = 0; i < {}; i++) ((T *){})[i] = get(&at);",
                    components(prm.ty),
                    prm.name
                );
            }
            let n = components(e.ret);
            let _ = writeln!(s, "            {};", decl("T", "out", e.ret));
            let mut args: Vec<String> = e.params.iter().map(|p| pass(&p.name, p.ty)).collect();
            let scalar_ret = matches!(e.ret, Type::Scalar | Type::Bool);
            let call = if checked {
                args.push(if scalar_ret {
                    "&out[0]".into()
                } else {
                    "out".into()
                });
                format!(
                    "if ({prefix}{name}({})) put((const T *)out, {n}); else printf(\"null\\n\");",
                    args.join(", ")
                )
            } else if scalar_ret {
                format!("out[0] = {prefix}{name}({}); put(out, 1);", args.join(", "))
            } else {
                args.push("out".into());
                format!(
                    "{prefix}{name}({}); put((const T *)out, {n});",
                    args.join(", ")
                )
            };
            let _ = writeln!(s, "            {call}\n        }}");
        }
    }
    s.push_str(
        "        else { fprintf(stderr, \"unknown function %s\\n\", line); return 2; }\n    }\n    return 0;\n}\n",
    );
    s
}

/// The bits of a file's number in its scalar type.
fn bits(x: f64, p: Precision) -> u64 {
    match p {
        Precision::F64 => x.to_bits(),
        Precision::F32 => (x as f32).to_bits() as u64,
    }
}

fn from_bits(b: u64, p: Precision) -> f64 {
    match p {
        Precision::F64 => f64::from_bits(b),
        Precision::F32 => f32::from_bits(b as u32) as f64,
    }
}

/// The flat values of a result in the shape of `like` (the expected value), or as a flat list
/// where that has another number of components.
fn shaped(flat: &[f64], like: &Value) -> Value {
    fn fill(it: &mut std::slice::Iter<f64>, like: &Value) -> Value {
        match like {
            Value::List(items) => Value::List(items.iter().map(|i| fill(it, i)).collect()),
            _ => Value::Number(vectors::Num(it.next().copied().unwrap_or(f64::NAN))),
        }
    }
    if like.flat().len() == flat.len() && !matches!(like, Value::Null) {
        fill(&mut flat.iter(), like)
    } else if flat.len() == 1 && !matches!(like, Value::List(_)) {
        Value::Number(vectors::Num(flat[0]))
    } else {
        Value::of_slice(flat)
    }
}

/// The results of the compiled driver `exe` on every case of `v`.
fn run_driver(exe: &Path, v: &Vectors, p: Precision) -> Vec<Value> {
    let mut input = String::new();
    for c in &v.cases {
        input.push_str(&c.function);
        let params = &v.functions[&c.function].params;
        for name in params {
            for x in c.inputs[name].flat() {
                let _ = write!(input, " {}", bits(x, p));
            }
        }
        input.push('\n');
    }
    let mut child = Command::new(exe)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", exe.display()));
    let mut stdin = child.stdin.take().expect("stdin");
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let out = child.wait_with_output().expect("the driver's output");
    assert!(
        out.status.success(),
        "{} failed: {}",
        exe.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    writer.join().expect("writer").expect("the driver's input");
    let text = String::from_utf8(out.stdout).expect("UTF-8");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), v.cases.len(), "one line per case");
    lines
        .iter()
        .zip(&v.cases)
        .map(|(l, c)| {
            if *l == "null" {
                return Value::Null;
            }
            let flat: Vec<f64> = l
                .split(' ')
                .map(|b| from_bits(b.parse().expect("bits"), p))
                .collect();
            shaped(&flat, &c.expected)
        })
        .collect()
}

/// Whether two results are the same bit for bit (NaN payloads aside).
fn same_bits(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Null, Value::Null) => true,
        (Value::List(x), Value::List(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same_bits(a, b))
        }
        (Value::Number(x), Value::Number(y)) => {
            (x.0.is_nan() && y.0.is_nan()) || x.0.to_bits() == y.0.to_bits()
        }
        _ => false,
    }
}

/// What running a header's driver against the matching vectors found: the cases that fail the
/// file's comparison, and those whose result differs from the Rust function's bits.
struct Outcome {
    failures: Vec<String>,
    differ: Vec<String>,
    functions: usize,
}

/// The header `text` of `layout` and `p`, compiled into a driver at `opt`, on every case of
/// `v`.
fn run_header(
    name: &str,
    text: &str,
    layout: Layout,
    p: Precision,
    opt: &str,
    v: &Vectors,
) -> Outcome {
    let spec = quatspec_core::project_spec().expect("the project's spec");
    let dir = work_dir("c_export");
    let prefix = c_prefix(layout, scalar_of(p));
    let header = dir.join(format!("{name}.h"));
    std::fs::write(&header, text).expect("write the header");
    let src = dir.join(format!("{name}_driver.c"));
    std::fs::write(&src, driver(&spec, &format!("{name}.h"), p, &prefix)).expect("write");
    let exe = dir.join(format!("{name}{opt}"));
    let (s, e) = (src.to_str().expect("UTF-8"), exe.to_str().expect("UTF-8"));
    let strict = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"];
    compile(
        "gcc",
        &[&strict[..], &[opt, "-ffp-contract=off", s, "-o", e, "-lm"]].concat(),
    );
    let got = run_driver(&exe, v, p);
    let mut out = Outcome {
        failures: Vec::new(),
        differ: Vec::new(),
        functions: 0,
    };
    let mut functions = std::collections::BTreeSet::new();
    for (c, g) in v.cases.iter().zip(&got) {
        functions.insert(c.function.as_str());
        let err = error_ulp(g, &c.expected, p);
        // A NaN error (a result of the wrong kind) fails too.
        if err.is_nan() || err > c.tolerance_ulp {
            out.failures.push(format!(
                "{} {:?}: error {err} ulp > {}; got {g:?}, expected {:?}",
                c.function, c.inputs, c.tolerance_ulp, c.expected
            ));
        }
        match (Generated { layout, p }).call(&c.function, &c.inputs) {
            Some(r) if same_bits(g, &r) => {}
            r => out.differ.push(format!(
                "{} {:?}: C {g:?}, Rust {r:?}",
                c.function, c.inputs
            )),
        }
    }
    out.functions = functions.len();
    out
}

fn header_text(spec: &Spec, layout: Layout, scalar: Scalar) -> String {
    let provenance = Provenance {
        spec_file: spec.file.clone(),
        command: format!(
            "quatspec-gen emit --lang c --layout {} --scalar {}",
            layout.name(),
            scalar.name()
        ),
    };
    let prefix = c_prefix(layout, scalar);
    generate_c(
        spec,
        layout,
        scalar,
        &Selection::default(),
        &provenance,
        &prefix,
    )
}

#[test]
fn the_c_headers_compile_pass_the_vectors_and_equal_rust_bit_for_bit() {
    let spec = quatspec_core::project_spec().expect("the project's spec");
    let dir = work_dir("c_export");
    for layout in Layout::ALL {
        for p in [Precision::F64, Precision::F32] {
            let scalar = scalar_of(p);
            let text = header_text(&spec, layout, scalar);
            let name = format!("quatspec_{}_{}", layout.name(), scalar.name());
            let header = dir.join(format!("{name}_alone.h"));
            std::fs::write(&header, &text).expect("write the header");
            let h = header.to_str().expect("a UTF-8 path");
            // The header alone, under each of the issue's three compilers' flags.
            let strict = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"];
            let obj = dir.join(format!("{name}.o"));
            let o = obj.to_str().expect("a UTF-8 path");
            compile(
                "gcc",
                &[&strict[..], &["-x", "c", "-c", h, "-o", o]].concat(),
            );
            compile(
                "gcc",
                &[
                    &strict[..],
                    &["-ffp-contract=off", "-x", "c", "-c", h, "-o", o],
                ]
                .concat(),
            );
            compile(
                "g++",
                &[
                    "-std=c++17",
                    "-Wall",
                    "-Wextra",
                    "-Werror",
                    "-x",
                    "c++",
                    "-c",
                    h,
                    "-o",
                    o,
                ],
            );
            let v = vectors::generate(layout, p);
            for opt in ["-O2", "-O0"] {
                let what = format!("{name} at {opt}");
                let out = run_header(&name, &text, layout, p, opt, &v);
                assert!(
                    out.failures.is_empty(),
                    "{what}: {} cases fail:\n{}",
                    out.failures.len(),
                    out.failures.join("\n")
                );
                assert!(
                    out.differ.is_empty(),
                    "{what}: {} cases differ from Rust:\n{}",
                    out.differ.len(),
                    out.differ.join("\n")
                );
                // Every function of the API ran.
                assert!(out.functions >= 32, "{what}: {} functions", out.functions);
            }
        }
    }
}

/// A header with one operation wrong (a `+` of mul's made a `-`) fails mul's cases and differs
/// from Rust there, and only there: the test above would catch such a printer.
#[test]
fn a_header_with_one_wrong_operation_fails() {
    let spec = quatspec_core::project_spec().expect("the project's spec");
    let (layout, p) = (Layout::Sv, Precision::F64);
    let text = header_text(&spec, layout, Scalar::F64);
    let start = text
        .find("quatspec_sv_f64_mul(const")
        .expect("mul in the header");
    let plus = start + text[start..].find(" + ").expect("a sum in mul");
    let wrong = format!("{} - {}", &text[..plus], &text[plus + 3..]);
    let out = run_header(
        "quatspec_sv_f64_wrong",
        &wrong,
        layout,
        p,
        "-O2",
        &vectors::generate(layout, p),
    );
    assert!(!out.failures.is_empty() && !out.differ.is_empty());
    for f in out.failures.iter().chain(&out.differ) {
        assert!(f.starts_with("mul "), "{f}");
    }
}

/// The C example of `codegen/EXPORT.md`: the header its command writes, the program as it
/// shows it, and the output it says the program prints.
#[test]
fn the_documented_c_example_prints_what_the_document_says() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../codegen/EXPORT.md"))
            .expect("codegen/EXPORT.md");
    let start = readme
        .find("```c\n")
        .expect("a C example in codegen/EXPORT.md")
        + 5;
    let program = &readme[start..start + readme[start..].find("```").expect("its end")];
    let spec = quatspec_core::project_spec().expect("the project's spec");
    let selection = Selection {
        functions: Some(
            ["mul", "rotate", "to_rotation_matrix", "try_normalize"]
                .map(String::from)
                .to_vec(),
        ),
        ..Selection::default()
    };
    let command = "quatspec-gen emit --lang c --layout vs --scalar f64 --functions \
                   mul,rotate,to_rotation_matrix,try_normalize --out quat.h";
    assert!(readme.contains(&command.replace(
        "quatspec-gen",
        "cargo run -p quatspec-codegen --bin quatspec-gen --"
    )));
    let provenance = Provenance {
        spec_file: spec.file.clone(),
        command: command.into(),
    };
    let prefix = c_prefix(Layout::Vs, Scalar::F64);
    let dir = work_dir("c_readme");
    std::fs::write(
        dir.join("quat.h"),
        generate_c(
            &spec,
            Layout::Vs,
            Scalar::F64,
            &selection,
            &provenance,
            &prefix,
        ),
    )
    .expect("write");
    std::fs::write(dir.join("main.c"), program).expect("write");
    let (src, exe) = (dir.join("main.c"), dir.join("main"));
    let (s, e) = (src.to_str().expect("UTF-8"), exe.to_str().expect("UTF-8"));
    compile(
        "gcc",
        &[
            "-std=c99",
            "-O2",
            "-ffp-contract=off",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            s,
            "-o",
            e,
            "-lm",
        ],
    );
    let out = Command::new(&exe).output().expect("run the example");
    let printed = String::from_utf8(out.stdout).expect("UTF-8");
    let said = readme.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        said.contains(&format!("prints `{}`", printed.trim_end())),
        "codegen/EXPORT.md should say it prints `{}`",
        printed.trim_end()
    );
}

/// `out` may be the same array as an input: every input is read before a result is written.
#[test]
fn an_out_parameter_may_be_an_input() {
    let spec = quatspec_core::project_spec().expect("the project's spec");
    let dir = work_dir("c_alias");
    std::fs::write(dir.join("q.h"), header_text(&spec, Layout::Sv, Scalar::F64)).expect("write");
    let program = r#"
#include <stdio.h>
#include <string.h>
#include "q.h"
static int same(const double *a, const double *b, int n) { return memcmp(a, b, n * sizeof *a) == 0; }
int main(void) {
    const double a0[4] = {0.3, -0.5, 0.7, 0.41}, b[4] = {-0.2, 0.6, 0.1, 0.77};
    const double p0[3] = {1.5, -2.0, 0.25};
    double a[4], p[3], want[4], wantp[3];
    int bad = 0;
    memcpy(a, a0, sizeof a); quatspec_sv_f64_mul(a0, b, want); quatspec_sv_f64_mul(a, b, a);
    bad |= !same(a, want, 4);
    memcpy(a, b, sizeof a); quatspec_sv_f64_mul(a0, b, want); quatspec_sv_f64_mul(a0, a, a);
    bad |= !same(a, want, 4) << 1;
    memcpy(p, p0, sizeof p); quatspec_sv_f64_rotate(a0, p0, wantp); quatspec_sv_f64_rotate(a0, p, p);
    bad |= !same(p, wantp, 3) << 2;
    memcpy(a, a0, sizeof a); quatspec_sv_f64_normalize(a0, want); quatspec_sv_f64_normalize(a, a);
    bad |= !same(a, want, 4) << 3;
    memcpy(a, a0, sizeof a); quatspec_sv_f64_try_normalize(a0, want); quatspec_sv_f64_try_normalize(a, a);
    bad |= !same(a, want, 4) << 4;
    memcpy(a, a0, sizeof a); quatspec_sv_f64_slerp_shortest(a0, b, 0.3, want); quatspec_sv_f64_slerp_shortest(a, b, 0.3, a);
    bad |= !same(a, want, 4) << 5;
    printf("%d\n", bad);
    return 0;
}
"#;
    std::fs::write(dir.join("alias.c"), program).expect("write");
    let (src, exe) = (dir.join("alias.c"), dir.join("alias"));
    let (s, e) = (src.to_str().expect("UTF-8"), exe.to_str().expect("UTF-8"));
    compile(
        "gcc",
        &[
            "-std=c99",
            "-O2",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            s,
            "-o",
            e,
            "-lm",
        ],
    );
    let out = Command::new(&exe).output().expect("run");
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        "0",
        "bits of the results that differ"
    );
}

/// The C functions with Jacobians (`name_with_jacobians`, results through out parameters in the
/// order of the Rust tuple) return what the Rust ones return, bit for bit, in the four headers.
#[test]
fn the_c_functions_with_jacobians_equal_rust_bit_for_bit() {
    use quatspec_verify::jacobians::{modules, Kind};
    let spec = quatspec_core::project_spec().expect("the project's spec");
    let dir = work_dir("c_jacobians");
    // Arguments in mathematical order: unit quaternions, a vector, a scalar.
    let quats = [
        [0.5, -0.5, 0.5, 0.5],
        [0.6, 0.0, 0.8, 0.0],
        [0.8, 0.36, -0.48, 0.0],
    ];
    let vector = [0.3, -1.2, 0.7];
    for (layout, scalar, cases) in modules() {
        let (t, bits) = match scalar {
            quatspec_verify::Scalar::F32 => ("float", 32),
            _ => ("double", 64),
        };
        let s = if bits == 32 { Scalar::F32 } else { Scalar::F64 };
        let name = format!("q_{}_{}", layout.name(), s.name());
        std::fs::write(dir.join(format!("{name}.h")), header_text(&spec, layout, s))
            .expect("write");
        let prefix = c_prefix(layout, s);
        let mut body = String::new();
        let mut expected: Vec<String> = Vec::new();
        for c in &cases {
            let mut args: Vec<Vec<f64>> = Vec::new();
            let mut call_args = Vec::new();
            let mut qi = 0;
            for (i, k) in c.params.iter().enumerate() {
                let a: Vec<f64> = match k {
                    Kind::Q => {
                        qi += 1;
                        quats[qi - 1].to_vec()
                    }
                    Kind::V => vector.to_vec(),
                    Kind::S => vec![0.3],
                };
                let stored: Vec<f64> = match k {
                    Kind::Q => (0..4).map(|s| a[layout.index_map()[s]]).collect(),
                    _ => a.clone(),
                };
                let lit: Vec<String> = stored.iter().map(|x| format!("{x:?}")).collect();
                match k {
                    Kind::S => call_args.push(lit[0].clone()),
                    _ => {
                        let _ = writeln!(
                            body,
                            "    {{ const {t} a{i}[{}] = {{{}}};",
                            lit.len(),
                            lit.join(", ")
                        );
                        call_args.push(format!("a{i}"));
                    }
                }
                args.push(a);
            }
            let opened = c.params.iter().filter(|k| **k != Kind::S).count();
            let (value, jacs) = (c.with)(&args);
            // The value in storage order, then each Jacobian row-major.
            let stored_value: Vec<f64> = if c.ret == Kind::Q {
                (0..4).map(|s| value[layout.index_map()[s]]).collect()
            } else {
                value.clone()
            };
            let mut outs = vec![stored_value];
            outs.extend(jacs);
            let mut names = Vec::new();
            for (k, o) in outs.iter().enumerate() {
                let _ = writeln!(body, "    {t} o{k}[{}];", o.len());
                names.push(format!("o{k}"));
            }
            let _ = writeln!(
                body,
                "    {prefix}{}({}, {});",
                c.name,
                call_args.join(", "),
                names
                    .iter()
                    .zip(&outs)
                    .map(|(n, o)| if o.len() == 9 {
                        format!("(void *){n}")
                    } else {
                        n.clone()
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            for (k, o) in outs.iter().enumerate() {
                for (i, x) in o.iter().enumerate() {
                    let _ = writeln!(body, "    put(o{k}[{i}]);");
                    expected.push(if bits == 32 {
                        format!("{:08x}", (*x as f32).to_bits())
                    } else {
                        format!("{:016x}", x.to_bits())
                    });
                }
            }
            body.push_str(&"    }\n".repeat(opened));
        }
        let put = if bits == 32 {
            "static void put(float x) { uint32_t b; memcpy(&b, &x, 4); printf(\"%08\" PRIx32 \"\\n\", b); }"
        } else {
            "static void put(double x) { uint64_t b; memcpy(&b, &x, 8); printf(\"%016\" PRIx64 \"\\n\", b); }"
        };
        let program = format!(
            "#include <inttypes.h>\n#include <stdio.h>\n#include <string.h>\n#include \"{name}.h\"\n{put}\nint main(void) {{\n{body}    return 0;\n}}\n"
        );
        let src = dir.join(format!("{name}.c"));
        std::fs::write(&src, program).expect("write");
        let exe = dir.join(&name);
        let (sp, ep) = (src.to_str().expect("UTF-8"), exe.to_str().expect("UTF-8"));
        compile(
            "gcc",
            &[
                "-std=c99",
                "-O2",
                "-ffp-contract=off",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-pedantic",
                sp,
                "-o",
                ep,
                "-lm",
            ],
        );
        let out = Command::new(&exe).output().expect("run the driver");
        let got: Vec<String> = String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(str::to_string)
            .collect();
        assert_eq!(got.len(), expected.len(), "{name}: the number of results");
        for (i, (g, e)) in got.iter().zip(&expected).enumerate() {
            assert_eq!(g, e, "{name}: result {i} differs from Rust");
        }
    }
}
