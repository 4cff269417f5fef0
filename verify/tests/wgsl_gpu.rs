//! The WGSL output run on a GPU: every function of both layouts, in a compute shader per
//! function, on the f32 test vectors' inputs, its results within the tolerance each case
//! states. It runs on the adapter wgpu finds (Mesa's lavapipe, `mesa-vulkan-drivers`, on a
//! machine without a GPU) with `cargo test -p quatspec-verify --features gpu --test wgsl_gpu`.
//!
//! Where no adapter exists the test fails and says so: it never passes without a GPU run.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use quatspec_codegen::{generate_wgsl, wgsl_prefix, Provenance, Selection};
use quatspec_core::model::{Entry, EntryKind, Type};
use quatspec_core::Layout;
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
    let n_in: usize = e.params.iter().map(|p| components(p.ty)).sum();
    let n_out = components(e.ret) + usize::from(checked);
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
    if checked {
        s.push_str("    output[o] = select(0u, 1u, r.ok);\n");
        s.push_str(&write(e.ret, "r.value", 1));
    } else {
        s.push_str(&write(e.ret, "r", 0));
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

/// The functions whose results the GPU may take outside the vectors' tolerances, and why: WGSL
/// lets an adapter's built-in functions be less accurate than the C library's (atan2 to 4096
/// ulp, exp and log to a few ulp or an absolute error) and lets it flush subnormal numbers to
/// zero, which the vectors' tolerances, derived for correctly rounded float functions and
/// gradual underflow, do not allow for. On lavapipe these fail some cases; every other function
/// must pass every case. A function of this list that passes every case fails the test too, so
/// that the list says what the adapter does.
const GPU_LIMITED: [(&str, &str); 5] = [
    (
        "exp",
        "the adapter's exp, and subnormal results flushed to zero",
    ),
    ("log", "a subnormal argument flushed to zero"),
    ("pow", "the adapter's atan2, exp and log"),
    ("to_rotation_vector", "the adapter's atan2"),
    (
        "slerp_shortest",
        "the adapter's acos (the Rust and C code have a kernel in f64)",
    ),
];

#[test]
fn the_wgsl_functions_match_the_vectors_on_the_gpu() {
    let spec = quatspec_core::project_spec().expect("the project's spec");
    let (device, queue, adapter) = gpu();
    eprintln!("WGSL on {adapter}");
    let mut report = String::new();
    let mut failures = Vec::new();
    let mut limited_failed: BTreeMap<&str, usize> = BTreeMap::new();
    for layout in Layout::ALL {
        let prefix = wgsl_prefix(layout);
        let provenance = Provenance {
            spec_file: spec.file.clone(),
            command: format!("quatspec-gen emit --lang wgsl --layout {}", layout.name()),
        };
        let library = generate_wgsl(&spec, layout, &Selection::default(), &provenance, &prefix);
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
                    worst = worst.max(err);
                    if err.is_nan() || err > c.tolerance_ulp {
                        bad += 1;
                        if let Some((f, _)) = GPU_LIMITED.iter().find(|(f, _)| *f == name) {
                            *limited_failed.entry(f).or_default() += 1;
                            continue;
                        }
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
                    "{} {name:<26} {:>4} cases {bad:>4} failed, worst {worst:.3e} ulp",
                    layout.name(),
                    cases.len()
                );
            }
        }
        assert!(ran >= 32, "{}: {ran} functions ran", layout.name());
    }
    eprintln!("{report}");
    for (f, why) in GPU_LIMITED {
        let n = limited_failed.get(f).copied().unwrap_or(0);
        eprintln!("LIMITED BY THE ADAPTER: {f}: {n} cases outside the tolerance ({why})");
    }
    assert!(
        failures.is_empty(),
        "on {adapter}:\n{report}\nfirst failures:\n{}",
        failures.join("\n")
    );
    let stale: Vec<&str> = GPU_LIMITED
        .iter()
        .map(|(f, _)| *f)
        .filter(|f| !limited_failed.contains_key(f))
        .collect();
    assert!(
        stale.is_empty(),
        "on {adapter}, {stale:?} pass every case: take them off GPU_LIMITED"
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
    let provenance = Provenance {
        spec_file: spec.file.clone(),
        command: String::new(),
    };
    let library = generate_wgsl(&spec, layout, &Selection::default(), &provenance, &prefix);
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
