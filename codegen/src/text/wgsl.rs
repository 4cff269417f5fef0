//! Text of a WGSL file: its provenance and conventions, then each selected function with its
//! comment, in f32 over `vec4<f32>` (the layout's order), `vec3<f32>` and `mat3x3<f32>`, from
//! the same plans as the Rust module.

use std::collections::BTreeSet;
use std::fmt::Write;

use quatspec_core::layout::Layout;
use quatspec_core::model::{Entry, EntryKind, Func, Spec, Type};

use crate::docs::{checked_doc, function_doc, jacobians_doc, Target};
use crate::function::EntryGraphs;
use crate::plan::{self, Plan};
use crate::render::clike::{self, shape, Dialect};
use crate::{sha256_hex, Provenance, Scalar, Selection, VERSION};

/// The f32 arc cosine, exponential and atan2 of the file, `PREFIX` standing for its prefix.
/// WGSL lets a GPU's built-in acos and atan2 be off by up to 4096 ulp and exp by 3 + 2|x|, and
/// lavapipe's are off by hundreds near 0 and ±1; these take only multiplications, additions,
/// a division or a square root, comparisons and ldexp, which WGSL requires to be correctly
/// rounded (division to 2.5 ulp).
///
/// Their errors against the f64 functions, on a GPU, are what `cargo test -p quatspec-verify
/// --features gpu --test wgsl_gpu` measures and bounds (under 1, 1 and 2.5 ulp on lavapipe).
///
/// acos: musl's acosf (MIT licence), under 1 ulp: π/2 - asin x for |x| < 1/2, asin from x + x³R(x²), R a rational
/// function; 2 asin √((1 - |x|)/2) above, the square root split in two parts for x > 1/2, where
/// the result is small. Its divisions fall on correction terms, so WGSL's division (to 2.5 ulp)
/// moves the result by a fraction of an ulp. ±1 give 0 and π, |x| > 1 NaN.
///
/// exp: musl's expf (MIT licence), under 1 ulp: x = k ln 2 + r with ln 2 in two parts and
/// |r| ≤ ln 2 / 2, e^r from a rational approximation, then ldexp (exact in WGSL); overflow to
/// infinity at x ≥ 88.72, 0 at x ≤ -103.97. lavapipe's built-in exp is off by 48 ulp at
/// x = 88.9 (WGSL allows 3 + 2|x| ulp).
///
/// atan2: the point folded into the first octant (t = lo/hi in [0, 1]); above tan(π/8),
/// t = (lo - hi)/(lo + hi) from the components themselves and π/4 added; atan t by Cephes's
/// atanf polynomial (|t| ≤ tan(π/8)); then π/2 - r where |y| > |x|, π - r where x < 0 (or is
/// -0), each constant in two parts, and the sign of y. Zeros, infinities and NaN as C's atan2.
/// The kernels, each with the function it stands for (see above).
const KERNELS: [(Func, &str); 3] = [
    (
        Func::Acos,
        "\
// The f32 arc cosine, as musl's acosf computes it (see the generator's text/wgsl.rs).
fn PREFIXf32_acos_r(z: f32) -> f32 {
    let p = z * (1.6666586697e-1f + z * (-4.2743422091e-2f + z * -8.6563630030e-3f));
    let q = 1.0 + z * -7.0662963390e-1f;
    return p / q;
}

fn PREFIXf32_acos(x: f32) -> f32 {
    let a = abs(x);
    if a >= 1.0 {
        if a == 1.0 {
            return select(0.0f, 3.1415927f, x < 0.0);
        }
        return bitcast<f32>(0x7fc00000u | (bitcast<u32>(x) & 0u));
    }
    if a < 0.5 {
        return 1.5707962513f - (x - (7.5497894159e-8f - x * PREFIXf32_acos_r(x * x)));
    }
    if x < 0.0 {
        let z = (1.0 + x) * 0.5;
        let s = sqrt(z);
        let w = PREFIXf32_acos_r(z) * s - 7.5497894159e-8f;
        return 2.0 * (1.5707962513f - (s + w));
    }
    let z = (1.0 - x) * 0.5;
    let s = sqrt(z);
    let df = bitcast<f32>(bitcast<u32>(s) & 0xfffff000u);
    let c = (z - df * df) / (s + df);
    let w = PREFIXf32_acos_r(z) * s + c;
    return 2.0 * (df + w);
}
",
    ),
    (
        Func::Exp,
        "\
// The f32 exponential, as musl's expf computes it (see the generator's text/wgsl.rs).
fn PREFIXf32_exp(x: f32) -> f32 {
    let bx = bitcast<u32>(x);
    let negative = (bx >> 31u) == 1u;
    let hx = bx & 0x7fffffffu;
    if hx >= 0x42aeac50u {
        if hx > 0x7f800000u {
            return x;
        }
        if hx >= 0x42b17218u && !negative {
            return bitcast<f32>(0x7f800000u | (bx & 0u));
        }
        if negative && hx >= 0x42cff1b5u {
            return 0.0;
        }
    }
    var k = 0i;
    var hi = x;
    var lo = 0.0f;
    var r = x;
    if hx > 0x3eb17218u {
        if hx > 0x3f851592u {
            k = i32(1.4426950216f * x + select(0.5f, -0.5f, negative));
        } else {
            k = select(1i, -1i, negative);
        }
        let kf = f32(k);
        hi = x - kf * 6.9314575195e-1f;
        lo = kf * 1.4286067653e-6f;
        r = hi - lo;
    } else if hx <= 0x39000000u {
        return 1.0 + x;
    }
    let xx = r * r;
    let c = r - xx * (1.6666625440e-1f + xx * -2.7667332906e-3f);
    let y = 1.0 + (r * c / (2.0 - c) - lo + hi);
    if k == 0i {
        return y;
    }
    return ldexp(y, k);
}
",
    ),
    (
        Func::Atan2,
        "\
// The f32 atan2(y, x): the first octant's angle by Cephes's atanf, then unfolded (see the
// generator's text/wgsl.rs).
fn PREFIXf32_atan2(y: f32, x: f32) -> f32 {
    let bx = bitcast<u32>(x);
    let by = bitcast<u32>(y);
    if (bx & 0x7fffffffu) > 0x7f800000u || (by & 0x7fffffffu) > 0x7f800000u {
        return bitcast<f32>(0x7fc00000u | (bx & 0u));
    }
    let x_negative = (bx & 0x80000000u) != 0u;
    let ax = abs(x);
    let ay = abs(y);
    let hi = max(ax, ay);
    let lo = min(ax, ay);
    var r: f32;
    if hi == 0.0 {
        r = 0.0;
    } else if (bitcast<u32>(lo) & 0x7fffffffu) == 0x7f800000u {
        r = 0.7853982f + -2.1855694e-8f;
    } else {
        var t = lo / hi;
        var base_hi = 0.0f;
        var base_lo = 0.0f;
        if t > 0.41421357f {
            t = (lo - hi) / (lo + hi);
            base_hi = 0.7853982f;
            base_lo = -2.1855694e-8f;
        }
        let z = t * t;
        let p = (((0.0805374449538f * z - 0.138776856032f) * z + 0.199777106478f) * z
            - 0.333329491539f) * z * t + t;
        r = (base_hi + p) + base_lo;
    }
    if ay > ax {
        r = (1.5707964f - r) + -4.371139e-8f;
    }
    if x_negative {
        r = (3.1415927f - r) + -8.742278e-8f;
    }
    if (by & 0x80000000u) != 0u {
        return -r;
    }
    return r;
}
",
    ),
];

/// The default prefix of the functions' names: `quatspec_vs_`.
pub fn default_prefix(layout: Layout) -> String {
    format!("quatspec_{}_", layout.name())
}

/// The WGSL file of `selection`'s public functions of `spec` in `layout`, each named `prefix`
/// + its name.
pub fn file(
    spec: &Spec,
    layout: Layout,
    selection: &Selection,
    provenance: &Provenance,
    prefix: &str,
) -> String {
    let mut out = format!(
        "// @generated by quatspec-codegen {VERSION} from {spec_file}. Do not edit by hand: edit the spec.\n\
         // spec sha256: {hash}\n\
         // layout: {layout} {map}, scalar: f32\n\
         // regenerate: {command}\n\
         // (quatspec-gen is `cargo run -p quatspec-codegen --bin quatspec-gen --` in the quatspec repository)\n\
         //\n\
         // WGSL functions in f32. A quaternion is a vec4<f32> in the layout's order ({map}: q.x is\n\
         // component 0 of that order, q.w component 3), a vector a vec3<f32>. A matrix is a\n\
         // mat3x3<f32>, which WGSL stores by columns: m[j] is column j, m[j][i] the entry in row i and\n\
         // column j, and m * p is the matrix acting on the column vector p, so\n\
         // to_rotation_matrix(q) * p is rotate(q, p). The Rust API's m[i][j] (row i, column j) is m[j][i]\n\
         // here, and a 4x4 matrix likewise. A try_ function returns a struct whose `ok` says whether\n\
         // `value` holds the result (Rust's Some).\n\
         //\n\
         // The operations are those of the Rust functions of quatspec::{layout}::f32, in the same order.\n\
         // WGSL lets a GPU's float functions (sqrt, sin, acos, ...) and its division be less accurate than\n\
         // the C library's, and lets an implementation contract a * b + c and ignore NaN and infinity,\n\
         // so the results agree with Rust's within tolerances, not bit for bit. Tests of NaN and of\n\
         // finiteness are made on the bits.\n\n",
        spec_file = provenance.spec_file,
        hash = sha256_hex(spec.source.as_bytes()),
        layout = layout.name(),
        map = layout.describe(),
        command = provenance.command,
    );
    let target = Target {
        layout,
        scalar: Scalar::F32,
        accuracy: None,
    };
    let mut structs: Vec<Type> = Vec::new();
    // The float functions the selected functions call: the kernels among them are written.
    let mut funcs: BTreeSet<Func> = BTreeSet::new();
    let mut functions = String::new();
    for (i, e) in spec.entries.iter().enumerate() {
        if e.kind != EntryKind::Public || !selection.holds(e) {
            continue;
        }
        let graphs = EntryGraphs::of(spec, i, layout);
        let x = &graphs.body;
        let body = plan::plan(&x.graph, &x.outputs, &e.params, layout, Scalar::F32);
        funcs.extend(body.funcs());
        let doc = wgsl_doc(function_doc(spec, e, body.ops(), target));
        functions.push_str(&function(e, &doc, &body, prefix));
        functions.push('\n');
        if let (Some(c), Some(g)) = (&e.checked, &graphs.guard) {
            if !selection.names(&c.name) {
                continue;
            }
            let guard = plan::plan(&g.graph, &g.outputs, &e.params, layout, Scalar::F32);
            funcs.extend(guard.funcs());
            let doc = wgsl_doc(checked_doc(e, c, guard.ops(), target));
            if !structs.contains(&e.ret) {
                structs.push(e.ret);
            }
            functions.push_str(&checked(e, &c.name, &doc, &guard, prefix));
            functions.push('\n');
        }
        if let Some((x, types)) = &graphs.jacobians {
            let name = quatspec_core::check::jacobians_name(&e.name, e.jacobians.len());
            if !selection.names(&name) {
                continue;
            }
            let body = plan::plan(&x.graph, &x.outputs, &e.params, layout, Scalar::F32);
            funcs.extend(body.funcs());
            let doc = wgsl_doc(jacobians_doc(spec, e, body.ops(), layout));
            functions.push_str(&with_jacobians(e, &name, types, &doc, &body, prefix));
            functions.push('\n');
        }
    }
    for ty in structs {
        let _ = writeln!(
            out,
            "struct {} {{\n    ok: bool,\n    value: {},\n}}\n",
            try_struct(prefix, ty),
            wgsl_type(ty)
        );
    }
    for (f, text) in KERNELS {
        if funcs.contains(&f) {
            out.push_str(&text.replace("PREFIX", prefix));
            out.push('\n');
        }
    }
    out.push_str(&functions);
    out
}

/// The documentation lines for WGSL: the layout line says how WGSL holds a matrix, and the
/// lines on the Jacobians' storage what WGSL types they have.
fn wgsl_doc(mut doc: Vec<String>) -> Vec<String> {
    if let Some(i) = doc
        .iter()
        .position(|l| l.starts_with("A 3x3 Jacobian is row-major"))
    {
        doc.splice(
            i..(i + 2).min(doc.len()),
            [
                "A 3x3 Jacobian is a mat3x3<f32> (J * δ is the first-order change of the result); by a"
                    .to_string(),
                "scalar it is a vec3<f32> (CONVENTIONS.md, \"Jacobians\").".to_string(),
            ],
        );
    }
    for l in &mut doc {
        if l.starts_with("Layout `") {
            if let Some((head, _)) = l.split_once("; 4x4 matrices") {
                *l = format!(
                    "{head}; a matrix is a WGSL matrix of the same entries, stored by columns \
                     (m[j][i] is row i, column j)."
                );
            }
        }
    }
    doc
}

/// The name of the struct a try_ function returns for a result of type `ty`.
fn try_struct(prefix: &str, ty: Type) -> String {
    let t = match ty {
        Type::Scalar => "f32",
        Type::Bool => "bool",
        Type::Vec3 | Type::Row3 => "vec3",
        Type::Quat => "vec4",
        Type::Mat3 => "mat3",
        Type::Mat4 => "mat4",
    };
    format!("{prefix}try_{t}")
}

fn wgsl_type(ty: Type) -> &'static str {
    match ty {
        Type::Scalar => "f32",
        Type::Bool => "bool",
        Type::Vec3 | Type::Row3 => "vec3<f32>",
        Type::Quat => "vec4<f32>",
        Type::Mat3 => "mat3x3<f32>",
        Type::Mat4 => "mat4x4<f32>",
    }
}

fn comment(doc: &[String]) -> String {
    let mut s = String::new();
    for l in doc {
        if l.is_empty() {
            s.push_str("//\n");
        } else {
            let _ = writeln!(s, "// {l}");
        }
    }
    s
}

fn params(e: &Entry) -> String {
    e.params
        .iter()
        .map(|p| format!("{}: {}", p.name, wgsl_type(p.ty)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The value of type `ty` from its components in row-major order.
fn construct(ty: Type, values: &[String]) -> String {
    match shape(ty) {
        (1, _) => values[0].clone(),
        (_, None) => format!("{}({})", wgsl_type(ty), values.join(", ")),
        (_, Some(n)) => {
            // The constructor takes the columns in turn.
            let by_columns: Vec<&str> = (0..n)
                .flat_map(|c| (0..n).map(move |r| r * n + c))
                .map(|i| values[i].as_str())
                .collect();
            format!("{}({})", wgsl_type(ty), by_columns.join(", "))
        }
    }
}

fn function(e: &Entry, doc: &[String], body: &Plan, prefix: &str) -> String {
    let b = clike::body(body, Dialect::Wgsl, Scalar::F32, prefix);
    let mut s = comment(doc);
    let _ = writeln!(
        s,
        "fn {prefix}{}({}) -> {} {{",
        e.name,
        params(e),
        wgsl_type(e.ret)
    );
    s.push_str(&clike::join(&b.lines));
    let _ = writeln!(s, "    return {};", construct(e.ret, &b.values));
    s.push_str("}\n");
    s
}

/// `name`, entry `e`'s value and Jacobians (of the types `types`): a struct of its own, with
/// the fields `value` and `d_<p>` for each parameter `p` differentiated by, in the order of the
/// Rust tuple, then the function that returns it.
fn with_jacobians(
    e: &Entry,
    name: &str,
    types: &[Type],
    doc: &[String],
    body: &Plan,
    prefix: &str,
) -> String {
    let b = clike::body(body, Dialect::Wgsl, Scalar::F32, prefix);
    let fields = super::jacobian_results(e, "value");
    let st = format!("{prefix}{name}_result");
    let mut s = format!("// What `{prefix}{name}` returns.\nstruct {st} {{\n");
    for (f, t) in fields.iter().zip(types) {
        let _ = writeln!(s, "    {f}: {},", wgsl_type(*t));
    }
    s.push_str("}\n\n");
    s.push_str(&comment(doc));
    let _ = writeln!(s, "fn {prefix}{name}({}) -> {st} {{", params(e));
    s.push_str(&clike::join(&b.lines));
    let mut at = 0;
    let values: Vec<String> = types
        .iter()
        .map(|t| {
            let n = t.components();
            let v = construct(*t, &b.values[at..at + n]);
            at += n;
            v
        })
        .collect();
    let _ = writeln!(s, "    return {st}({});", values.join(", "));
    s.push_str("}\n");
    s
}

fn checked(e: &Entry, name: &str, doc: &[String], guard: &Plan, prefix: &str) -> String {
    let b = clike::body(guard, Dialect::Wgsl, Scalar::F32, prefix);
    let st = try_struct(prefix, e.ret);
    let mut s = comment(doc);
    let _ = writeln!(s, "fn {prefix}{name}({}) -> {st} {{", params(e));
    s.push_str(&clike::join(&b.lines));
    let args: Vec<&str> = e.params.iter().map(|p| p.name.as_str()).collect();
    let _ = write!(
        s,
        "    if {} {{\n        return {st}(true, {prefix}{}({}));\n    }}\n    return {st}(false, {}());\n}}\n",
        b.values[0],
        e.name,
        args.join(", "),
        wgsl_type(e.ret)
    );
    s
}
