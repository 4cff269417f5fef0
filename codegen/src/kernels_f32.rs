// The f32 arc cosine of generated code: an inline kernel evaluated in f64, so that the one
// rounding to f32 at the end dominates its error. The generator copies it into the `math`
// module of every f32 module that calls acos, next to a `fallback` module with the f64 square
// root of std or libm (`f32_kernels` in math.rs). `cargo test -p quatspec-codegen --test
// kernels` checks it against the f64 acos of std on a sample of the f32 in [-1, 1];
// `cargo test --release -p quatspec-codegen --test kernels -- --ignored` on every one of them.
//
// Why a kernel: glibc's acosf branches on |x| < 1/2 (a branch that random inputs mispredict half
// of the time) and its long dependency chain delays everything after it; in slerp_shortest the
// acos is most of the time. This one has no branch, and its square root runs beside its
// polynomial instead of before it.
//
// Error: 0.5 ulp (the rounding to f32) plus the f64 part, under 2^-31 relative (P's fit
// 3.9e-10, 2^-31.3, relative to g; the f64 roundings of 1 - |x|, the square root, the
// polynomial, the product and π - r a few 2^-53 each): in f32 ulps under 2^-31 * 2^24 = 2^-7,
// so at most 0.5 + 2^-7 ulp, against glibc 2.36's 0.89.

/// The arc cosine, for every input (NaN outside `[-1, 1]` and for NaN): with a = |x|,
/// acos a = √(1 - a) P(a), P the degree-9 polynomial interpolating g(a) = acos(a)/√(1 - a) at
/// the Chebyshev nodes of `[0, 1]` (`codegen/tools/fit_acos.py`), evaluated in Estrin's scheme
/// (depth four, beside the square root); acos x = π - acos a for x < 0. For a > 1, 1 - a is
/// negative and the square root NaN.
#[inline(always)]
pub fn acos(x: f32) -> f32 {
    const C0: f64 = 1.570796326181796;
    const C1: f64 = -0.21460171347231013;
    const C2: f64 = 0.08904447358207648;
    const C3: f64 = -0.050737564317253715;
    const C4: f64 = 0.033298570345647246;
    const C5: f64 = -0.022798070726764763;
    const C6: f64 = 0.014498016497964273;
    const C7: f64 = -0.0073694462424100495;
    const C8: f64 = 0.0024783727218164135;
    const C9: f64 = -0.0003954025334678591;
    let x = x as f64;
    let a = f64::from_bits(x.to_bits() & !(1 << 63));
    let root = fallback::sqrt(1.0 - a);
    let a2 = a * a;
    let a4 = a2 * a2;
    let a8 = a4 * a4;
    let p = ((C0 + a * C1) + a2 * (C2 + a * C3))
        + a4 * ((C4 + a * C5) + a2 * (C6 + a * C7))
        + a8 * (C8 + a * C9);
    let r = root * p;
    (if x < 0.0 { core::f64::consts::PI - r } else { r }) as f32
}
