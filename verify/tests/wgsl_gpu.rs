//! The WGSL output run on a GPU: every function of both layouts, in a compute shader per
//! function, on the f32 test vectors' inputs, its results within the tolerance each case
//! states, except in the subnormal regime, where WGSL lets the GPU flush ([`FLUSHED`]). It runs on the adapter wgpu finds (Mesa's lavapipe, `mesa-vulkan-drivers`, on a
//! machine without a GPU) with `cargo test -p quatspec-verify --features gpu --test wgsl_gpu`.
//!
//! The functions with Jacobians, which the vectors do not hold, run on the regimes of the
//! audit's Jacobian checks against the f64 Jacobians.
//!
//! Where no adapter exists the test fails and says so: it never passes without a GPU run.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use quatspec_codegen::{generate_wgsl, wgsl_prefix, Provenance, Selection};
use quatspec_core::model::{Entry, EntryKind, Type};
use quatspec_core::Layout;
use quatspec_verify::code::SvF64;
use quatspec_verify::jacobians;
use quatspec_verify::vectors::{self, error_ulp, Num, Precision, Value, Vectors};
use wgpu::util::DeviceExt;

fn components(ty: Type) -> usize {
    match ty {
        Type::Scalar | Type::Bool => 1,
        Type::Vec3 | Type::Row3 => 3,
        Type::Quat => 4,
        Type::Mat3 => 9,
        Type::Mat4 => 16,
    }
}

/// The WGSL expression of a parameter of type `ty` read from `input` at offset `at`.
fn read(ty: Type, at: usize) -> String {
    let f = |k: usize| format!("bitcast<f32>(input[b + {}u])", at + k);
    match ty {
        Type::Scalar => f(0),
        Type::Bool => format!("input[b + {at}u] != 0u"),
        Type::Vec3 | Type::Row3 => format!("vec3<f32>({}, {}, {})", f(0), f(1), f(2)),
        Type::Quat => format!("vec4<f32>({}, {}, {}, {})", f(0), f(1), f(2), f(3)),
        Type::Mat3 | Type::Mat4 => {
            let n = if ty == Type::Mat3 { 3 } else { 4 };
            // The input is row-major; WGSL's constructor takes the columns in turn.
            let by_columns: Vec<String> = (0..n)
                .flat_map(|c| (0..n).map(move |r| r * n + c))
                .map(f)
                .collect();
            format!("mat{n}x{n}<f32>({})", by_columns.join(", "))
        }
    }
}

/// The statements writing a result `r` of type `ty` to `output` from offset `at`.
fn write(ty: Type, r: &str, at: usize) -> String {
    let put = |k: usize, e: String| format!("    output[o + {}u] = bitcast<u32>({e});\n", at + k);
    match ty {
        Type::Scalar => put(0, r.to_string()),
        Type::Bool => format!("    output[o + {at}u] = select(0u, 1u, {r});\n"),
        Type::Vec3 | Type::Row3 | Type::Quat => (0..components(ty))
            .map(|k| put(k, format!("{r}.{}", ["x", "y", "z", "w"][k])))
            .collect(),
        Type::Mat3 | Type::Mat4 => {
            let n = if ty == Type::Mat3 { 3 } else { 4 };
            (0..n * n)
                .map(|k| put(k, format!("{r}[{}][{}]", k % n, k / n)))
                .collect()
        }
    }
}

/// The compute shader calling `name` (entry `e`'s function or its checked variant) once per
/// invocation: the library, then the entry point `main`.
fn kernel(
    library: &str,
    prefix: &str,
    e: &Entry,
    name: &str,
    checked: bool,
) -> (String, usize, usize) {
    let outputs = if checked {
        vec![
            ("r.ok".to_string(), Type::Bool),
            ("r.value".to_string(), e.ret),
        ]
    } else {
        vec![("r".to_string(), e.ret)]
    };
    kernel_of(library, prefix, e, name, &outputs)
}

/// The compute shader calling `name`, a function of entry `e`'s parameters, once per
/// invocation and writing each of `outputs` (an expression of its result `r` and its type) in
/// turn: the library, then the entry point `main`.
fn kernel_of(
    library: &str,
    prefix: &str,
    e: &Entry,
    name: &str,
    outputs: &[(String, Type)],
) -> (String, usize, usize) {
    let n_in: usize = e.params.iter().map(|p| components(p.ty)).sum();
    let n_out: usize = outputs.iter().map(|(_, t)| components(*t)).sum();
    let mut s = format!(
        "{library}\n@group(0) @binding(0) var<storage, read> input: array<u32>;\n\
         @group(0) @binding(1) var<storage, read_write> output: array<u32>;\n\n\
         @compute @workgroup_size(64)\nfn main(@builtin(global_invocation_id) id: vec3<u32>) {{\n    \
         let i = id.x;\n    _ = arrayLength(&input);\n    if i >= arrayLength(&output) / {n_out}u {{\n        return;\n    }}\n    \
         let b = i * {}u;\n    let o = i * {n_out}u;\n",
        n_in.max(1)
    );
    let mut at = 0;
    let mut args = Vec::new();
    for p in &e.params {
        let _ = writeln!(s, "    let a_{} = {};", p.name, read(p.ty, at));
        args.push(format!("a_{}", p.name));
        at += components(p.ty);
    }
    let _ = writeln!(s, "    let r = {prefix}{name}({});", args.join(", "));
    let mut at = 0;
    for (r, ty) in outputs {
        s.push_str(&write(*ty, r, at));
        at += components(*ty);
    }
    s.push_str("}\n");
    (s, n_in, n_out)
}

fn bytes(words: &[u32]) -> Vec<u8> {
    words.iter().flat_map(|w| w.to_le_bytes()).collect()
}

/// The GPU: the adapter wgpu finds, or a failure that names what is missing.
fn gpu() -> (wgpu::Device, wgpu::Queue, String) {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
    let adapter =
        pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))
            .unwrap_or_else(|e| {
                panic!(
                    "NO GPU ADAPTER: wgpu found none ({e}). The WGSL test needs one: on a machine \
                 without a GPU, install Mesa's software Vulkan driver (Debian: apt-get install \
                 mesa-vulkan-drivers); this test does not pass without running the shaders"
                )
            });
    let info = adapter.get_info();
    let (device, queue) =
        pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor::default()))
            .unwrap_or_else(|e| panic!("the adapter {} gives no device: {e}", info.name));
    (
        device,
        queue,
        format!("{} ({:?}, {:?})", info.name, info.device_type, info.backend),
    )
}

/// Runs `shader` on `cases` invocations with `input`, and returns `output`'s words.
fn run(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    shader: &str,
    input: &[u32],
    out_words: usize,
) -> Vec<u32> {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: None,
        source: wgpu::ShaderSource::Wgsl(shader.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: None,
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let mut words = input.to_vec();
    if words.is_empty() {
        words.push(0);
    }
    let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: None,
        contents: &bytes(&words),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let size = (out_words * 4) as u64;
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: input.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: output.as_entire_binding(),
            },
        ],
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
    {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.dispatch_workgroups(out_words.div_ceil(64) as u32, 1, 1);
    }
    encoder.copy_buffer_to_buffer(&output, 0, &staging, 0, size);
    queue.submit([encoder.finish()]);
    staging.map_async(wgpu::MapMode::Read, .., |r| r.expect("map the output"));
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("the GPU finishes");
    let view = staging.get_mapped_range(..).expect("the mapped output");
    view.chunks_exact(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

/// The flat values of a result in the shape of `like`, or a flat list where that has another
/// number of components.
fn shaped(flat: &[f64], like: &Value) -> Value {
    fn fill(it: &mut std::slice::Iter<f64>, like: &Value) -> Value {
        match like {
            Value::List(items) => Value::List(items.iter().map(|i| fill(it, i)).collect()),
            _ => Value::Number(Num(it.next().copied().unwrap_or(f64::NAN))),
        }
    }
    if like.flat().len() == flat.len() && !matches!(like, Value::Null) {
        fill(&mut flat.iter(), like)
    } else {
        Value::of_slice(flat)
    }
}

/// The regime the GPU is not held to: WGSL lets an implementation flush subnormal numbers to
/// zero (lavapipe does, for arguments and results), which the vectors' tolerances, derived for
/// gradual underflow, do not allow for. Those cases are run and counted, not asserted.
const FLUSHED: &str = "subnormal";

#[test]
fn the_wgsl_functions_match_the_vectors_on_the_gpu() {
    let spec = quatspec_core::project_spec().expect("the project's spec");
    let (device, queue, adapter) = gpu();
    eprintln!("WGSL on {adapter}");
    let mut report = String::new();
    let mut failures = Vec::new();
    let (mut flushed, mut flushed_passed) = (0usize, 0usize);
    for layout in Layout::ALL {
        let prefix = wgsl_prefix(layout);
        let library = wgsl_library(layout);
        let v: Vectors = vectors::generate(layout, Precision::F32);
        let mut by_function: BTreeMap<&str, Vec<&vectors::Case>> = BTreeMap::new();
        for c in &v.cases {
            by_function.entry(c.function.as_str()).or_default().push(c);
        }
        let mut ran = 0;
        for e in spec.entries.iter().filter(|e| e.kind == EntryKind::Public) {
            let mut names = vec![(e.name.clone(), false)];
            names.extend(e.checked.as_ref().map(|c| (c.name.clone(), true)));
            for (name, checked) in names {
                let Some(cases) = by_function.get(name.as_str()) else {
                    continue;
                };
                ran += 1;
                let (shader, _, n_out) = kernel(&library, &prefix, e, &name, checked);
                let mut input = Vec::new();
                for c in cases {
                    for p in &v.functions[&name].params {
                        input.extend(c.inputs[p].flat().iter().map(|x| (*x as f32).to_bits()));
                    }
                }
                let out = run(&device, &queue, &shader, &input, cases.len() * n_out);
                let (mut bad, mut worst) = (0, 0.0f64);
                for (k, c) in cases.iter().enumerate() {
                    let words = &out[k * n_out..(k + 1) * n_out];
                    let got = if checked && words[0] == 0 {
                        Value::Null
                    } else {
                        let vals = if checked { &words[1..] } else { words };
                        let flat: Vec<f64> =
                            vals.iter().map(|w| f32::from_bits(*w) as f64).collect();
                        shaped(&flat, &c.expected)
                    };
                    let err = error_ulp(&got, &c.expected, Precision::F32);
                    let within = !err.is_nan() && err <= c.tolerance_ulp;
                    if c.regimes.iter().any(|r| r == FLUSHED) {
                        flushed += 1;
                        flushed_passed += usize::from(within);
                        continue;
                    }
                    worst = worst.max(err);
                    if !within {
                        bad += 1;
                        if bad <= 3 {
                            failures.push(format!(
                                "{} {name} {:?} ({}): got {got:?}, expected {:?}, error {err} ulp > {}",
                                layout.name(),
                                c.inputs,
                                c.regimes.join(", "),
                                c.expected,
                                c.tolerance_ulp
                            ));
                        }
                    }
                }
                let _ = writeln!(
                    report,
                    "{} {name:<26} {:>4} cases {bad:>4} failed, worst {worst:.3e} ulp (subnormal ones aside)",
                    layout.name(),
                    cases.len()
                );
            }
        }
        assert!(ran >= 32, "{}: {ran} functions ran", layout.name());
    }
    eprintln!("{report}");
    eprintln!(
        "SUBNORMAL CASES, NOT ASSERTED (WGSL may flush subnormal numbers): {flushed_passed} of \
         {flushed} within the tolerance on {adapter}"
    );
    assert!(flushed > 0, "the vectors have subnormal cases");
    assert!(
        failures.is_empty(),
        "on {adapter}:\n{report}\nfirst failures:\n{}",
        failures.join("\n")
    );
}

/// The same run with one operation of mul wrong (a `+` made a `-`) fails mul's cases: the GPU
/// check catches a wrong WGSL function.
#[test]
fn a_wrong_wgsl_function_fails_on_the_gpu() {
    let spec = quatspec_core::project_spec().expect("the project's spec");
    let (device, queue, _) = gpu();
    let layout = Layout::Vs;
    let prefix = wgsl_prefix(layout);
    let library = wgsl_library(layout);
    let start = library.find("fn quatspec_vs_mul(").expect("mul");
    let plus = start + library[start..].find(" + ").expect("a sum in mul");
    let wrong = format!("{} - {}", &library[..plus], &library[plus + 3..]);
    let e = spec.entry("mul").expect("mul");
    let v = vectors::generate(layout, Precision::F32);
    let cases: Vec<&vectors::Case> = v.cases.iter().filter(|c| c.function == "mul").collect();
    let (shader, _, n_out) = kernel(&wrong, &prefix, e, "mul", false);
    let mut input = Vec::new();
    for c in &cases {
        for p in &v.functions["mul"].params {
            input.extend(c.inputs[p].flat().iter().map(|x| (*x as f32).to_bits()));
        }
    }
    let out = run(&device, &queue, &shader, &input, cases.len() * n_out);
    let failed = cases
        .iter()
        .enumerate()
        .filter(|(k, c)| {
            let flat: Vec<f64> = out[k * n_out..(k + 1) * n_out]
                .iter()
                .map(|w| f32::from_bits(*w) as f64)
                .collect();
            let err = error_ulp(&shaped(&flat, &c.expected), &c.expected, Precision::F32);
            err.is_nan() || err > c.tolerance_ulp
        })
        .count();
    assert!(
        failed > cases.len() / 2,
        "{failed} of {} cases fail",
        cases.len()
    );
}

/// The worst error in ulp of one of the WGSL file's kernels on the GPU against the f64 function,
/// over `args` (one or two f32 arguments per case).
fn kernel_error(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    library: &str,
    call: &str,
    arity: usize,
    args: &[f32],
    reference: impl Fn(&[f64]) -> f64,
) -> f64 {
    let read = |k: usize| format!("bitcast<f32>(input[i * {arity}u + {k}u])");
    let xs: Vec<String> = (0..arity).map(read).collect();
    let shader = format!(
        "{library}\n@group(0) @binding(0) var<storage, read> input: array<u32>;\n\
         @group(0) @binding(1) var<storage, read_write> output: array<u32>;\n\n\
         @compute @workgroup_size(64)\nfn main(@builtin(global_invocation_id) id: vec3<u32>) {{\n    \
         let i = id.x;\n    if i >= arrayLength(&output) {{\n        return;\n    }}\n    \
         output[i] = bitcast<u32>({call}({}));\n}}\n",
        xs.join(", ")
    );
    let input: Vec<u32> = args.iter().map(|x| x.to_bits()).collect();
    let out = run(device, queue, &shader, &input, args.len() / arity);
    let mut worst = 0.0f64;
    for (k, w) in out.iter().enumerate() {
        let a: Vec<f64> = args[k * arity..(k + 1) * arity]
            .iter()
            .map(|x| *x as f64)
            .collect();
        let want = reference(&a);
        let got = f32::from_bits(*w) as f64;
        let v = (want as f32).abs();
        // The spacing of f32 at the exact value (the least subnormal's below the normal range).
        let ulp = (f32::from_bits(v.to_bits() + 1) - v).max(f32::from_bits(1)) as f64;
        worst = worst.max((got - want).abs() / ulp);
    }
    worst
}

/// The WGSL file's own acos, exp and atan2 on the GPU: within 1, 1 and 2.5 ulp of the f64
/// functions on a sample spread over their domains (what the file's text/wgsl.rs states).
#[test]
fn the_wgsl_kernels_are_accurate_on_the_gpu() {
    let (device, queue, adapter) = gpu();
    let layout = Layout::Vs;
    let prefix = wgsl_prefix(layout);
    let library = wgsl_library(layout);
    let n = 1 << 18;
    // acos on [-1, 1], denser toward ±1 where it is steep.
    let acos_args: Vec<f32> = (0..n)
        .map(|k| {
            let t = k as f64 / (n - 1) as f64 * 2.0 - 1.0;
            (t.signum() * (1.0 - (1.0 - t.abs()).powi(3))) as f32
        })
        .collect();
    let acos = kernel_error(
        &device,
        &queue,
        &library,
        &format!("{prefix}f32_acos"),
        1,
        &acos_args,
        |a| a[0].acos(),
    );
    // exp from -87 to 88.7 (the normal results).
    let exp_args: Vec<f32> = (0..n)
        .map(|k| (-87.0 + 175.7 * k as f64 / (n - 1) as f64) as f32)
        .collect();
    let exp = kernel_error(
        &device,
        &queue,
        &library,
        &format!("{prefix}f32_exp"),
        1,
        &exp_args,
        |a| a[0].exp(),
    );
    // atan2 around the circle, over 24 orders of magnitude of radius.
    let atan2_args: Vec<f32> = (0..n)
        .flat_map(|k| {
            let angle = -std::f64::consts::PI + 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            let r = 10f64.powf(-12.0 + 24.0 * ((k * 7919) % n) as f64 / n as f64);
            [(r * angle.sin()) as f32, (r * angle.cos()) as f32]
        })
        .collect();
    let atan2 = kernel_error(
        &device,
        &queue,
        &library,
        &format!("{prefix}f32_atan2"),
        2,
        &atan2_args,
        |a| a[0].atan2(a[1]),
    );
    eprintln!("on {adapter}: acos {acos:.3} ulp, exp {exp:.3} ulp, atan2 {atan2:.3} ulp");
    assert!(
        acos <= 1.0 && exp <= 1.0 && atan2 <= 2.5,
        "acos {acos}, exp {exp}, atan2 {atan2}"
    );
}

/// The worst error of each WGSL function with Jacobians of `layout` on the GPU, over the
/// regimes of the audit's Jacobian checks, against the f64 Jacobians (and the f64 value),
/// relative to 1 + |x|: `(name, regime of each case, error of each case)`. `library` is the
/// WGSL file, or a mutant of it.
fn jacobian_errors(layout: Layout, library: &str) -> Vec<(String, Vec<String>, Vec<f64>)> {
    let spec = quatspec_core::project_spec().expect("the project's spec");
    let (device, queue, _) = gpu();
    let prefix = wgsl_prefix(layout);
    let reference = jacobians::cases::<SvF64>();
    let mut out = Vec::new();
    for (idx, e) in spec.entries.iter().enumerate() {
        if e.jacobians.is_empty() {
            continue;
        }
        let name = quatspec_core::check::jacobians_name(&e.name, e.jacobians.len());
        let (_, types) = quatspec_core::expand::expand_with_jacobians(&spec, idx, layout);
        let mut outputs = vec![("r.value".to_string(), types[0])];
        for (&p, t) in e.jacobians.iter().zip(&types[1..]) {
            outputs.push((format!("r.d_{}", e.params[p].name), *t));
        }
        let (shader, _, n_out) = kernel_of(library, &prefix, e, &name, &outputs);
        let case = reference.iter().find(|c| c.name == name).expect(&name);
        // The arguments in mathematical order, rounded to f32; the GPU takes them in storage
        // order.
        let all: Vec<(String, Vec<Vec<f64>>)> = jacobians::arguments(case, 7, 12)
            .into_iter()
            .map(|(regime, args, _)| {
                let args = args
                    .iter()
                    .map(|x| x.iter().map(|v| *v as f32 as f64).collect())
                    .collect();
                (regime, args)
            })
            .collect();
        let stored = |x: &[f64]| -> Vec<f64> {
            if x.len() == 4 {
                (0..4).map(|s| x[layout.index_map()[s]]).collect()
            } else {
                x.to_vec()
            }
        };
        let mut input = Vec::new();
        for (_, args) in &all {
            for a in args {
                input.extend(stored(a).iter().map(|x| (*x as f32).to_bits()));
            }
        }
        let words = run(&device, &queue, &shader, &input, all.len() * n_out);
        let (mut regimes, mut errors) = (Vec::new(), Vec::new());
        for (k, (regime, args)) in all.iter().enumerate() {
            let got: Vec<f64> = words[k * n_out..(k + 1) * n_out]
                .iter()
                .map(|w| f32::from_bits(*w) as f64)
                .collect();
            let n_value = components(types[0]);
            let mut value = got[..n_value].to_vec();
            if types[0] == Type::Quat {
                for s in 0..4 {
                    value[layout.index_map()[s]] = got[s];
                }
            }
            let (y, jacs) = (case.with)(args);
            let expected: Vec<f64> = y.into_iter().chain(jacs.concat()).collect();
            let got: Vec<f64> = value
                .into_iter()
                .chain(got[n_value..].iter().copied())
                .collect();
            assert_eq!(got.len(), expected.len(), "{name}");
            let err = got
                .iter()
                .zip(&expected)
                .map(|(g, x)| (g - x).abs() / (1.0 + x.abs()))
                .fold(
                    0.0f64,
                    |m, e| if e.is_nan() { f64::INFINITY } else { m.max(e) },
                );
            regimes.push(regime.clone());
            errors.push(err);
        }
        out.push((name, regimes, errors));
    }
    out
}

fn wgsl_library(layout: Layout) -> String {
    let spec = quatspec_core::project_spec().expect("the project's spec");
    let provenance = Provenance {
        spec_file: spec.file.clone(),
        command: String::new(),
    };
    generate_wgsl(
        &spec,
        layout,
        &Selection::default(),
        &provenance,
        &wgsl_prefix(layout),
    )
}

/// The WGSL functions with Jacobians of both layouts on the GPU agree with the f64 ones within
/// the audit's tolerance for f32 (`jacobians::F32_TOLERANCE`, 2^7 ε relative to 1 + |J|), in
/// every regime of the audit's Jacobian checks.
#[test]
fn the_wgsl_functions_with_jacobians_match_f64_on_the_gpu() {
    let mut failures = Vec::new();
    for layout in Layout::ALL {
        let found = jacobian_errors(layout, &wgsl_library(layout));
        assert_eq!(
            found.len(),
            8,
            "{}: eight functions with Jacobians",
            layout.name()
        );
        for (name, regimes, errors) in found {
            let worst = errors.iter().fold(0.0f64, |m, e| m.max(*e));
            eprintln!(
                "{} {name:<36} {:>3} cases, worst {worst:.2e}",
                layout.name(),
                errors.len()
            );
            for (r, e) in regimes.iter().zip(&errors) {
                // A NaN entry counts as an infinite error (`jacobian_errors`).
                if *e > jacobians::F32_TOLERANCE {
                    failures.push(format!("{} {name} ({r}): {e:.3e}", layout.name()));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The same run with `mul_with_jacobians`'s ∂/∂a transposed (R(b) where R(b)ᵀ is right) fails
/// on every random pair: the GPU check catches a wrong WGSL Jacobian.
#[test]
fn a_wrong_wgsl_jacobian_fails_on_the_gpu() {
    let layout = Layout::Vs;
    let library = wgsl_library(layout);
    let f = "quatspec_vs_mul_with_jacobians";
    let renamed = library.replace(&format!("fn {f}("), &format!("fn {f}_right("));
    assert_ne!(renamed, library, "{f} is in the WGSL file");
    let wrong = format!(
        "{renamed}\nfn {f}(a: vec4<f32>, b: vec4<f32>) -> {f}_result {{\n    \
         var r = {f}_right(a, b);\n    r.d_a = transpose(r.d_a);\n    return r;\n}}\n"
    );
    let found = jacobian_errors(layout, &wrong);
    let (_, regimes, errors) = found
        .iter()
        .find(|(n, _, _)| n == "mul_with_jacobians")
        .expect("mul_with_jacobians");
    let random: Vec<f64> = regimes
        .iter()
        .zip(errors)
        .filter(|(r, _)| *r == "random")
        .map(|(_, e)| *e)
        .collect();
    assert!(!random.is_empty());
    assert!(
        random.iter().all(|e| *e > jacobians::F32_TOLERANCE),
        "{random:?}"
    );
}
