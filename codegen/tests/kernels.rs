//! The f32 arc cosine of generated code (`src/kernels_f32.rs`, copied into every f32 module that
//! calls acos) against the f64 acos of the standard library.
//!
//! The error of a result y for the exact value v is |y - v| / ulp(v) in f32 ulps; the f64
//! reference is within 2^-29 f32 ulps of v. The default test takes every 61st f32 of [-1, 1]
//! (and the special inputs); `-- --ignored` (with `--release`) takes every one of them.

mod math {
    mod fallback {
        pub fn sqrt(x: f64) -> f64 {
            x.sqrt()
        }
    }
    include!("../src/kernels_f32.rs");
}

/// The error bound the kernel's source states: 0.5 ulp plus 2^-7 ulp.
const BOUND: f64 = 0.5 + 1.0 / 128.0;

/// |y - v| in units of the last place of v as an f32 (subnormal spacing below 2^-126).
fn ulps(y: f32, v: f64) -> f64 {
    if y as f64 == v {
        return 0.0;
    }
    let a = v.abs().max(f32::MIN_POSITIVE as f64);
    let e = a.log2().floor();
    let ulp = 2f64.powf(e - 23.0);
    (y as f64 - v).abs() / ulp
}

/// The worst error over the f32 with bit patterns `from..to` in steps of `step`, both signs,
/// and how many results were not the f32 nearest to the reference.
struct Worst {
    max: f64,
    at: f32,
    not_nearest: u64,
    count: u64,
}

fn sweep(from: u32, to: u32, step: usize, f: fn(f32) -> f32, reference: fn(f64) -> f64) -> Worst {
    let mut w = Worst {
        max: 0.0,
        at: 0.0,
        not_nearest: 0,
        count: 0,
    };
    for bits in (from..to).step_by(step) {
        for x in [f32::from_bits(bits), -f32::from_bits(bits)] {
            let y = f(x);
            let v = reference(x as f64);
            let e = ulps(y, v);
            w.count += 1;
            if y != v as f32 {
                w.not_nearest += 1;
            }
            if e > w.max || e.is_nan() {
                w.max = e;
                w.at = x;
            }
        }
    }
    w
}

fn check(name: &str, w: Worst) {
    eprintln!(
        "{name}: {} inputs, max error {:.6} ulp at {:e} ({:?}), {} not the nearest f32",
        w.count, w.max, w.at, w.at, w.not_nearest
    );
    assert!(
        w.max <= BOUND,
        "{name}: error {} ulp at {:e} ({:?}) exceeds {BOUND}",
        w.max,
        w.at,
        w.at
    );
}

// acos: |x| <= 1 (bit pattern of 1.0 is 0x3f80_0000).
const ACOS_END: u32 = 0x3f80_0001;

#[test]
fn acos_within_bound_on_a_sample_of_its_domain() {
    check("acos", sweep(0, ACOS_END, 61, math::acos, f64::acos));
}

#[test]
#[ignore = "every f32: cargo test --release -p quatspec-codegen --test kernels -- --ignored"]
fn acos_within_bound_on_every_f32_of_its_domain() {
    check("acos", sweep(0, ACOS_END, 1, math::acos, f64::acos));
}

#[test]
fn special_inputs() {
    assert_eq!(math::acos(1.0), 0.0);
    assert_eq!(math::acos(-1.0), std::f32::consts::PI);
    assert_eq!(math::acos(0.0), std::f32::consts::FRAC_PI_2);
    assert_eq!(math::acos(-0.0), std::f32::consts::FRAC_PI_2);
    // Where glibc's acosf switches between its two formulas, and the ends of [-1, 1].
    for x in [
        0.5f32,
        -0.5,
        f32::from_bits(0x3eff_ffff),
        -f32::from_bits(0x3eff_ffff),
        f32::from_bits(0x3f7f_ffff),
        -f32::from_bits(0x3f7f_ffff),
        f32::from_bits(1),
        -f32::from_bits(1),
    ] {
        assert_eq!(math::acos(x), (x as f64).acos() as f32, "acos({x:e})");
    }
    let above = f32::from_bits(0x3f80_0001);
    for x in [
        above,
        -above,
        2.0,
        -1e30,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
    ] {
        assert!(math::acos(x).is_nan(), "acos({x:e}) is not NaN");
    }
}
