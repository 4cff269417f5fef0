//! Behaviour at degenerate inputs (README, "Degenerate inputs"): zero and non-finite
//! quaternions, tiny and huge ones, matrices that are not rotations, ω = 0, h = 0, huge ω·h,
//! exact half turns, λ outside [0, 1], q₂ = ±q₁, and long integration.

use quatspec::sv::f32 as s32;
use quatspec::sv::f64 as s;

const NAN: f64 = f64::NAN;
const INF: f64 = f64::INFINITY;

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

fn has_nan(a: &[f64]) -> bool {
    a.iter().any(|x| x.is_nan())
}

#[test]
fn zero_quaternion() {
    let z = [0.0; 4];
    assert_eq!(s::try_normalize(z), None);
    assert_eq!(s::try_inverse(z), None);
    assert!(
        has_nan(&s::normalize(z)),
        "normalize(0) must be NaN, not a plausible unit"
    );
    assert!(has_nan(&s::inverse(z)));
    assert_eq!(s::norm(z), 0.0);
    assert_eq!(s::norm_squared(z), 0.0);
    assert!(has_nan(&s::to_rotation_vector(z)));
    // 0^t = 0 for t > 0, log 0 has scalar part -inf.
    assert_eq!(s::pow(z, 0.5), [0.0; 4]);
    assert_eq!(s::log(z)[0], -INF);
}

#[test]
fn non_finite_quaternions() {
    for bad in [
        [NAN, 0.0, 0.0, 0.0],
        [1.0, INF, 0.0, 0.0],
        [0.0, 0.0, -INF, 1.0],
        [NAN; 4],
    ] {
        assert_eq!(s::try_normalize(bad), None, "{bad:?}");
        assert_eq!(s::try_inverse(bad), None, "{bad:?}");
        assert!(has_nan(&s::normalize(bad)), "{bad:?}");
        let r = s::mul(bad, [0.5, 0.5, 0.5, 0.5]);
        assert!(r.iter().any(|x| !x.is_finite()), "{bad:?} -> {r:?}");
        let p = s::rotate(bad, [1.0, 2.0, 3.0]);
        assert!(p.iter().any(|x| !x.is_finite()), "{bad:?} -> {p:?}");
    }
}

/// 2^e exactly, subnormal ones included (`powi` overflows on the way to 2^-1070).
fn pow2(e: i32) -> f64 {
    if e >= -1022 {
        f64::from_bits(((e + 1023) as u64) << 52)
    } else {
        f64::from_bits(1u64 << (e + 1074))
    }
}

fn pow2_32(e: i32) -> f32 {
    if e >= -126 {
        f32::from_bits(((e + 127) as u32) << 23)
    } else {
        f32::from_bits(1u32 << (e + 149))
    }
}

#[test]
fn tiny_and_huge_quaternions_normalize_accurately() {
    for scale in [1e-300, 1e-200, 1e-160, 1e160, 1e200, 1e300] {
        let q = [3.0 * scale, 4.0 * scale, 0.0, 12.0 * scale];
        let n = s::normalize(q);
        let want = [3.0 / 13.0, 4.0 / 13.0, 0.0, 12.0 / 13.0];
        assert!(close(&n, &want, 4.0 * f64::EPSILON), "{scale}: {n:?}");
        assert_eq!(s::try_normalize(q), Some(n));
        let r = s::norm(q) / (13.0 * scale);
        assert!(
            (r - 1.0).abs() <= 4.0 * f64::EPSILON,
            "norm at {scale}: {r}"
        );
        let inv = s::inverse(q);
        let one = s::mul(q, inv);
        assert!(
            close(&one, &[1.0, 0.0, 0.0, 0.0], 8.0 * f64::EPSILON),
            "{scale}: {one:?}"
        );
    }
    // In f32 too, where ‖q‖² underflows already at 1e-20.
    let q = [3e-30f32, 4e-30, 0.0, 12e-30];
    let n = s32::normalize(q);
    let want32 = [3.0f32 / 13.0, 4.0 / 13.0, 0.0, 12.0 / 13.0];
    for (got, want) in n.iter().zip(want32) {
        assert!((got - want).abs() <= 4.0 * f32::EPSILON, "{n:?}");
    }
    // Subnormal components and components near the largest finite number, exactly
    // (3, 4, 0, 12) times a power of two, so the input has all its bits: the scaled path must
    // give the same unit quaternion.
    let want = [3.0 / 13.0, 4.0 / 13.0, 0.0, 12.0 / 13.0];
    for e in [-1070, -1060, -1030, -1000, -600, 900, 1015, 1019] {
        let k = pow2(e);
        let q = [3.0 * k, 4.0 * k, 0.0, 12.0 * k];
        let n = s::normalize(q);
        assert!(close(&n, &want, 4.0 * f64::EPSILON), "2^{e}: {n:?}");
        assert_eq!(s::try_normalize(q), Some(n));
    }
    for e in [-145, -135, -127, -100, -70, 60, 110, 123] {
        let k = pow2_32(e);
        let q = [3.0 * k, 4.0 * k, 0.0, 12.0 * k];
        let n = s32::normalize(q);
        let want32 = want.map(|x| x as f32);
        assert!(
            n.iter()
                .zip(&want32)
                .all(|(a, b)| (a - b).abs() <= 4.0 * f32::EPSILON),
            "2^{e}: {n:?}"
        );
    }
}

#[test]
fn matrices_that_are_not_rotations() {
    let r = s::to_rotation_matrix(s::normalize([0.3, -0.4, 0.5, 0.6]));
    assert!(s::try_from_rotation_matrix(r).is_some());
    let scaled = r.map(|row| row.map(|x| 2.0 * x));
    let reflected = [r[0], r[1], r[2].map(|x| -x)];
    let mut sheared = r;
    sheared[0][1] += 1e-3;
    let mut nan = r;
    nan[1][1] = NAN;
    let mut inf = r;
    inf[2][0] = INF;
    for (what, m) in [
        ("scaled", scaled),
        ("reflection", reflected),
        ("sheared", sheared),
        ("NaN", nan),
        ("inf", inf),
        ("zero", [[0.0; 3]; 3]),
    ] {
        assert_eq!(s::try_from_rotation_matrix(m), None, "{what}");
    }
    // Within the documented tolerance (entries of m mᵀ - 1 within sqrt(ε)) it is a rotation.
    let mut nudged = r;
    nudged[0][0] += 1e-10;
    assert!(s::try_from_rotation_matrix(nudged).is_some());
    assert!(has_nan(&s::from_rotation_matrix(nan)));
}

#[test]
fn zero_rate_zero_step_and_huge_steps() {
    let q = s::normalize([0.2, 0.4, -0.4, 0.8]);
    assert_eq!(s::step(q, [0.0; 3], 0.1), q, "ω = 0 leaves q as it is");
    assert_eq!(
        s::step(q, [1.0, 2.0, 3.0], 0.0),
        q,
        "h = 0 leaves q as it is"
    );
    assert_eq!(s::integrate(q, [0.0; 3], 5.0), q);
    assert_eq!(s::from_rotation_vector([0.0; 3]), [1.0, 0.0, 0.0, 0.0]);
    assert_eq!(s::exp([0.0; 4]), [1.0, 0.0, 0.0, 0.0]);
    assert_eq!(s::log([1.0, 0.0, 0.0, 0.0]), [0.0; 4]);
    assert_eq!(s::to_rotation_vector([1.0, 0.0, 0.0, 0.0]), [0.0; 3]);
    for wh in [1e3, 1e6, 1e9, 1e12] {
        let next = s::step(q, [wh, 0.0, 0.0], 1.0);
        assert!(
            (s::norm(next) - 1.0).abs() <= 4.0 * f64::EPSILON,
            "ω h = {wh}"
        );
    }
    // Tiny rates are exact to first order: the increment is (1, ω h / 2).
    let next = s::step([1.0, 0.0, 0.0, 0.0], [1e-20, 0.0, 0.0], 1.0);
    assert_eq!(next, [1.0, 5e-21, 0.0, 0.0]);
}

#[test]
fn exact_half_turns() {
    let cases: [([[f64; 3]; 3], [f64; 4]); 4] = [
        (
            [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]],
            [0.0, 1.0, 0.0, 0.0],
        ),
        (
            [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]],
            [0.0, 0.0, 1.0, 0.0],
        ),
        (
            [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]],
            [0.0, 0.0, 0.0, 1.0],
        ),
        // About (1, 1, 0)/√2: R = 2 n nᵀ - 1.
        (
            [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]],
            [
                0.0,
                std::f64::consts::FRAC_1_SQRT_2,
                std::f64::consts::FRAC_1_SQRT_2,
                0.0,
            ],
        ),
    ];
    for (m, q) in cases {
        let got = s::from_rotation_matrix(m);
        assert!(close(&got, &q, f64::EPSILON), "{m:?}: {got:?}");
        assert!(s::try_from_rotation_matrix(m).is_some());
        let phi = s::to_rotation_vector(got);
        let angle = (phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]).sqrt();
        assert!((angle - std::f64::consts::PI).abs() <= 4.0 * f64::EPSILON);
        // q and -q give the same rotation vector, also at a half turn.
        assert_eq!(s::to_rotation_vector(got.map(|x| -x)), phi);
    }
}

#[test]
fn lambda_outside_the_unit_interval_extrapolates_on_the_arc() {
    let q1 = s::from_axis_angle([0.0, 0.0, 1.0], 0.2);
    let q2 = s::from_axis_angle([0.0, 0.0, 1.0], 0.6);
    for (lambda, angle) in [(-1.0, -0.2), (2.0, 1.0), (3.5, 1.6)] {
        let got = s::slerp(q1, q2, lambda);
        let want = s::from_axis_angle([0.0, 0.0, 1.0], angle);
        assert!(close(&got, &want, 8.0 * f64::EPSILON), "{lambda}: {got:?}");
        // slerp_shortest takes the weight form: the same point, to rounding.
        let shortest = s::slerp_shortest(q1, q2, lambda);
        assert!(
            close(&shortest, &want, 8.0 * f64::EPSILON),
            "{lambda}: {shortest:?}"
        );
    }
}

#[test]
fn slerp_shortest_with_equal_and_opposite_ends() {
    let q = s::normalize([0.1, 0.7, -0.2, 0.4]);
    let minus = q.map(|x| -x);
    for lambda in [0.0, 0.25, 0.5, 1.0, 1.5] {
        for other in [q, minus] {
            let got = s::slerp_shortest(q, other, lambda);
            assert!(
                close(&got, &q, 4.0 * f64::EPSILON),
                "λ = {lambda}, q2 = {other:?}: {got:?}"
            );
        }
        // slerp itself, following the arc from q to q, stays at q.
        assert!(close(&s::slerp(q, q, lambda), &q, 4.0 * f64::EPSILON));
    }
}

#[test]
fn a_million_steps_keep_the_norm() {
    let w = [0.3, -1.1, 0.7];
    let mut q = s::normalize([0.5, 0.5, -0.5, 0.5]);
    let mut q32 = s32::normalize([0.5, 0.5, -0.5, 0.5]);
    let w32 = w.map(|x| x as f32);
    for _ in 0..1_000_000 {
        q = s::step(q, w, 1e-3);
        q32 = s32::step(q32, w32, 1e-3);
    }
    let drift = (s::norm(q) - 1.0).abs();
    assert!(drift <= 1e-12, "f64 norm drifted by {drift:e}");
    // f32 achieves 1e-5 or so over a million steps (measured and written in the README); the
    // bound below is its rounding random walk, sqrt(1e6) steps of about ε, times a margin of 10.
    let drift32 = (s32::norm(q32) - 1.0).abs();
    println!("norm drift after 1e6 steps: f64 {drift:e}, f32 {drift32:e}");
    assert!(
        f64::from(drift32) <= 10.0 * 1e3 * f64::from(f32::EPSILON),
        "f32 drift {drift32:e}"
    );
}

/// ln ‖q‖ for ‖q‖ near 1, where `log` replaces the call ½ ln ‖q‖² by the series of
/// ½ ln(1 + d) (d = ‖q‖² - 1, d² < ε): on quaternions (±1, 2^-k, 0, 0) whose ‖q‖² = 1 + 2^-2k
/// is exact (2k up to the mantissa's bits), against ½ ln_1p(2^-2k), within 2 ulp, on both
/// sides of the switch (d² = ε at k = 13 in f64, between k = 5 and 6 in f32).
#[test]
fn log_of_nearly_unit_quaternions_keeps_every_bit_of_ln_norm() {
    for k in 8..=26 {
        let x = pow2(-k);
        let want = 0.5 * (x * x).ln_1p();
        for q in [[1.0, x, 0.0, 0.0], [-1.0, 0.0, 0.0, x]] {
            let got = s::log(q)[0];
            assert!(
                (got - want).abs() <= 2.0 * f64::EPSILON * want,
                "log({q:?})[0] = {got:e}, ln|q| = {want:e}"
            );
        }
    }
    for k in 3..=11 {
        let x = pow2_32(-k);
        let want = (0.5 * ((x * x) as f64).ln_1p()) as f32;
        for q in [[1.0, x, 0.0, 0.0], [-1.0, 0.0, 0.0, x]] {
            let got = s32::log(q)[0];
            assert!(
                (got - want).abs() <= 2.0 * f32::EPSILON * want,
                "f32 log({q:?})[0] = {got:e}, ln|q| = {want:e}"
            );
        }
    }
}

/// exp((s, v)) for v = k (3, 4, 12), k every power of two from the subnormal range to where
/// ‖v‖² has long overflowed: |v| = 13k exactly, and ‖v‖² = 169k² is exact wherever it neither
/// underflows nor overflows; s from where e^s is near the bottom of the normal range to where
/// it is large. Everywhere: finite, |exp(q)| = e^s and the vector part along v, and the same
/// for from_rotation_vector(2v) = exp((0, v)). Where |v| < 2^-30 (so that cos|v| and
/// sin|v|/|v| round to 1), exp(q) = e^s (1, v); up to |v| = 2^20, exp(q) = e^s (cos 13k,
/// v sin(13k)/(13k)), with 13k exact. (Where e^s 3k is below the normal range, the vector part
/// has too few digits to compare and only the norm is.)
///
/// The bounds, in ε = 2^-52 (f64) or 2^-23 (f32), with libm's exp, sin and cos within 1 ulp:
/// the norm of exp(q)/e^s takes e^s in the function and in the test (1 each), sin and cos
/// (1: the norm weighs them by sin² and cos²), ‖v‖ where it is scaled (the quotients v/m, their
/// squares and sum, the root and the product by m: 2.5), the function's products and quotient
/// (1.5), and the test's quotient by e^s, squares, sum and root (2.25): 9.25, so 10ε. A
/// component of the vector part over its v, against another's: the quotients by ‖v‖ or the
/// products by v, and the test's quotients by 3, 4 or 12 (4ε). Against the reference (|v| <
/// 2^20, where ‖v‖ = 13k exactly), the function and the test call exp, sin and cos with the
/// same arguments, so libm's errors are the same on both sides: what differs are the
/// roundings, the function's quotient by n and products by e^s and v and the test's quotient
/// by 12 (2ε), and the test's product and quotient by 13 (1ε): 3ε for λ, so 4ε; the scalar
/// part is the same product on both sides (0, 4ε kept).
macro_rules! exp_over_the_range {
    ($t:ident, $m:ident, $pow2:ident, $lo:expr, $hi:expr, $ss:expr) => {{
        let u = $t::EPSILON;
        // |q/e|, so that no square underflows or overflows where e^s is far from 1.
        let norm = |q: [$t; 4], e: $t| (q.iter().map(|x| (x / e) * (x / e)).sum::<$t>()).sqrt();
        let along = |w: [$t; 3], what: &str| {
            let l = w[2] / 12.0;
            for (wi, ki) in w.iter().zip([3.0, 4.0, 12.0]) {
                assert!(
                    (wi - l * ki).abs() <= 4.0 * u * l.abs() * ki,
                    "along v: {what}"
                );
            }
            l
        };
        for s0 in $ss {
            let s0: $t = s0;
            let es = s0.exp();
            for e in $lo..=$hi {
                let k = $pow2(e);
                let v = [3.0 * k, 4.0 * k, 12.0 * k];
                let got = $m::exp([s0, v[0], v[1], v[2]]);
                let what = format!("exp(({s0}, 2^{e} (3, 4, 12))) = {got:?}");
                assert!(got.iter().all(|x| x.is_finite()), "{what}");
                let n = norm(got, es);
                assert!((n - 1.0).abs() <= 10.0 * u, "norm {n} e^s: {what}");
                if s0 == 0.0 && e < $hi {
                    let r = $m::from_rotation_vector(v.map(|x| 2.0 * x));
                    let what = format!("from_rotation_vector(2^{} (3, 4, 12)) = {r:?}", e + 1);
                    assert!((norm(r, 1.0) - 1.0).abs() <= 10.0 * u, "{what}");
                    if 3.0 * k >= $t::MIN_POSITIVE {
                        along([r[1], r[2], r[3]], &what);
                    }
                }
                if es * 3.0 * k < $t::MIN_POSITIVE {
                    // The vector part is subnormal or zero: its digits are too few to compare.
                    continue;
                }
                let (l, c) = (along([got[1], got[2], got[3]], &what), got[0]);
                let a = 13.0 * k;
                let (want_c, want_l) = if a < $pow2(-30) {
                    (es, es * k)
                } else {
                    (es * a.cos(), es * a.sin() / 13.0)
                };
                if a < $pow2(20) {
                    assert!((c - want_c).abs() <= 4.0 * u * es, "scalar part: {what}");
                    assert!((l - want_l).abs() <= 4.0 * u * want_l.abs(), "λ: {what}");
                }
            }
        }
    }};
}

#[test]
fn exp_is_right_for_every_size_of_v() {
    exp_over_the_range!(f64, s, pow2, -1074, 1019, [0.0, -3.0, 2.0, -700.0, 300.0]);
    exp_over_the_range!(
        f32,
        s32,
        pow2_32,
        -149,
        123,
        [0.0f32, -3.0, 2.0, -80.0, 40.0]
    );
}

/// The sampled form of the exhaustive test below, in every run: every 4099th f32 from the
/// least positive one to √(largest f32), the floats nearest kπ for k up to 10⁵ and their
/// neighbours (where sin n is smallest), and the exhaustive run's least value, at
/// n = 9.1696136e17 (|sin n / n| = 8.69e-26).
#[test]
fn sin_n_over_n_is_normal_on_a_sample_of_f32_n() {
    let top = f32::MAX.sqrt().to_bits();
    let mut ns: Vec<f32> = (1..=top).step_by(4099).map(f32::from_bits).collect();
    for k in 1..=100_000u32 {
        let n = (f64::from(k) * std::f64::consts::PI) as f32;
        ns.extend([n.next_down(), n, n.next_up()]);
    }
    ns.push(9.169_613_6e17);
    for n in ns {
        let q = (n.sin() / n).abs();
        assert!(q >= f32::MIN_POSITIVE, "sin n / n = {q:e} at n = {n:e}");
    }
}

/// exp's choice of arm (the spec's `exp`) rests on sin n / n being a normal number wherever
/// ‖v‖² is finite, so that only a small e^s can make l = e^s (sin n / n) subnormal. For f32,
/// every positive n up to √(largest f32) (at most 2^64), computed as the generated code does
/// (`f32::sin`, then the quotient): about 1.6e9 values.
#[test]
#[ignore = "1.6e9 values: cargo test --release -p quatspec --test degenerate -- --ignored"]
fn sin_n_over_n_is_normal_for_every_f32_n_whose_square_is_finite() {
    let top = f32::MAX.sqrt().to_bits();
    let mut least = (f32::INFINITY, 0.0f32);
    for bits in 1..=top {
        let n = f32::from_bits(bits);
        let q = (n.sin() / n).abs();
        if q < least.0 {
            least = (q, n);
        }
    }
    eprintln!("least |sin n / n| = {:e} at n = {:e}", least.0, least.1);
    assert!(least.0 >= f32::MIN_POSITIVE, "{least:?}");
}

/// Within `ulps` units in the last place of the largest |want| (absolute below it).
fn near<T: Into<f64> + Copy>(got: &[T], want: &[f64], eps: f64, ulps: f64) -> bool {
    let scale = want.iter().fold(0.0f64, |a, w| a.max(w.abs()));
    got.iter()
        .zip(want)
        .all(|(g, w)| ((*g).into() - w).abs() <= ulps * eps * scale)
}

/// log, pow, to_rotation_vector and inverse where every component is subnormal and where ‖q‖
/// exceeds the largest finite number (components finite), with results known in closed form:
/// q = (3, 4, 0, 4) times the least subnormal (‖v‖ = 4√2 and ‖q‖ = √41 times it, neither
/// representable: formed as they are they keep a few bits), half angle atan2(4√2, 3) about
/// (1, 0, 1)/√2; and q = (1, 1, 1, 1) 2^e at the top exponent e (‖q‖ = 2^(e+1) overflows),
/// half angle π/3 about (1, 1, 1)/√3.
macro_rules! extremes {
    ($t:ident, $m:ident, $least:expr, $top:expr) => {{
        let eps = $t::EPSILON as f64;
        let least: f64 = $least;
        let top: i32 = $top;
        let ln2 = std::f64::consts::LN_2;
        let tiny = [3.0, 4.0, 0.0, 4.0].map(|x| (x * least) as $t);
        let a = (32.0f64).sqrt().atan2(3.0);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let ln_tiny = 0.5 * (41.0f64).ln() + least.log2() * ln2;
        let big = [pow2(top); 4].map(|x| x as $t);
        let b = std::f64::consts::FRAC_PI_3;
        let k = 1.0 / (3.0f64).sqrt();
        let ln_big = f64::from(top + 1) * ln2;
        // log q = (ln ‖q‖, half angle times the axis).
        // (the scalar and the vector part each to a few of their own ulp).
        let want = [ln_tiny, a * h, 0.0, a * h];
        let got = $m::log(tiny);
        assert!(
            near(&got[..1], &want[..1], eps, 4.0) && near(&got[1..], &want[1..], eps, 4.0),
            "log of subnormal q: {got:?}, want {want:?}"
        );
        let want = [ln_big, b * k, b * k, b * k];
        let got = $m::log(big);
        assert!(
            near(&got[..1], &want[..1], eps, 4.0) && near(&got[1..], &want[1..], eps, 4.0),
            "log of huge q: {got:?}, want {want:?}"
        );
        // The rotation vector: twice the half angle along the axis.
        let got = $m::to_rotation_vector(tiny);
        let want = [2.0 * a * h, 0.0, 2.0 * a * h];
        assert!(
            near(&got, &want, eps, 4.0),
            "rotation vector of subnormal q: {got:?}"
        );
        let got = $m::to_rotation_vector(big);
        let want = [2.0 * b * k; 3];
        assert!(
            near(&got, &want, eps, 4.0),
            "rotation vector of huge q: {got:?}"
        );
        // q^½ = ‖q‖^½ (cos ½θ, sin ½θ axis), θ/2 the half angle.
        let r = (41.0f64).powf(0.25) * least.sqrt();
        let (c, sn) = ((0.5 * a).cos(), (0.5 * a).sin());
        let want = [r * c, r * sn * h, 0.0, r * sn * h];
        let got = $m::pow(tiny, 0.5);
        assert!(
            near(&got, &want, eps, 8.0),
            "pow of subnormal q: {got:?}, want {want:?}"
        );
        let r = (2.0f64).powf(0.5 * f64::from(top + 1));
        let (c, sn) = ((0.5 * b).cos(), (0.5 * b).sin());
        let want = [r * c, r * sn * k, r * sn * k, r * sn * k];
        let got = $m::pow(big, 0.5);
        assert!(
            near(&got, &want, eps, 8.0),
            "pow of huge q: {got:?}, want {want:?}"
        );
        // q¹ = q, and q⁻¹, with the largest component's power taken last: the result is finite
        // where ‖q‖^t is not.
        let got = $m::pow(big, 1.0);
        assert!(
            near(&got, &big.map(f64::from), eps, 8.0),
            "pow(q, 1) of huge q: {got:?}"
        );
        let got = $m::pow(tiny, 1.0);
        assert!(
            near(&got, &tiny.map(f64::from), eps, 8.0),
            "pow(q, 1) of subnormal q: {got:?}"
        );
        // Negative powers where the largest component's power alone overflows: q = (1, 1, 1, 1)
        // times 2^(f/2) with 2^f below the least normal (f even), ‖q‖^-2 = 2^-(f+2), half angle
        // π/3, so q^-2 = 2^-(f+2) (-½, -½, -½, -½).
        let f: i32 = if top > 200 { -1024 } else { -128 };
        let low = [pow2(f / 2); 4].map(|x| x as $t);
        let w = -pow2(-f - 3);
        let got = $m::pow(low, -2.0);
        assert!(
            near(&got, &[w; 4], eps, 16.0),
            "pow(q, -2) of small q: {got:?}, want {w:e}"
        );
        // q⁻¹ = q*/‖q‖² = 2^-(e+2) (1, -1, -1, -1), a subnormal, exactly.
        let got = $m::inverse(big);
        let w = pow2(-top - 2);
        assert_eq!(got.map(f64::from), [w, -w, -w, -w], "inverse of huge q");
    }};
}

#[test]
fn log_pow_rotation_vector_and_inverse_at_the_ends_of_the_range() {
    extremes!(f64, s, pow2(-1074), 1023);
    extremes!(f32, s32, pow2(-149), 127);
}

/// At h = 0 the step is q itself for every finite ω, also where ‖ω‖ is beyond the largest
/// finite number (hω = 0 picks the series arm); an infinite component gives NaN (0 · ∞).
#[test]
fn step_and_integrate_at_h_zero_are_q_for_every_finite_omega() {
    let q = [0.6, 0.0, 0.8, 0.0];
    for omega in [
        [0.0; 3],
        [1.0, -2.0, 3.0],
        [f64::MAX, f64::MAX, 0.0],
        [1e300, -1e300, 1e300],
    ] {
        assert_eq!(s::step(q, omega, 0.0), q, "step, ω = {omega:?}");
        assert_eq!(s::integrate(q, omega, 0.0), q, "integrate, ω = {omega:?}");
    }
    assert!(has_nan(&s::step(q, [INF, 0.0, 0.0], 0.0)));
    assert!(has_nan(&s::integrate(q, [INF, 0.0, 0.0], 0.0)));
}

/// exp's result is finite where e^s alone overflows but e^s cos ‖v‖ and e^s sin ‖v‖ do not: for
/// s just above ln(largest float), 709.78, against e^(s + ln cos ‖v‖) and e^(s + ln sin ‖v‖),
/// whose relative error is that of exp at 710 (its condition number |s|: 710 · 2^-53 = 8e-14
/// for the rounding of the shifted argument), so within 1e-12 relative.
#[test]
fn exp_is_finite_where_e_to_the_s_alone_overflows() {
    // ‖v‖ = 1: e^s sin 1 is finite up to s = 709.95.
    for s0 in [709.8, 709.9, 709.95] {
        let q = s::exp([s0, 1.0, 0.0, 0.0]);
        let want = [(s0 + 1f64.cos().ln()).exp(), (s0 + 1f64.sin().ln()).exp()];
        for (got, want) in [(q[0], want[0]), (q[1], want[1])] {
            assert!(got.is_finite() && want.is_finite(), "s = {s0}: {q:?}");
            assert!(
                (got - want).abs() <= 1e-12 * want,
                "s = {s0}: {got:e} against {want:e}"
            );
        }
        assert_eq!([q[2], q[3]], [0.0, 0.0], "s = {s0}");
    }
    // The arm beyond ‖v‖ = 1: e^711 cos 1.5 = 4.3e307, where e^711 sin 1.5 is beyond the
    // largest float.
    let q = s::exp([711.0, 1.5, 0.0, 0.0]);
    let want = (711.0 + 1.5f64.cos().ln()).exp();
    assert!((q[0] - want).abs() <= 1e-12 * want, "‖v‖ = 1.5: {q:?}");
    assert_eq!(q[1], INF);
    let q = s32::exp([88.9, 1.0, 0.0, 0.0]);
    let want = (88.9f64 + 1f64.cos().ln()).exp();
    // f32: 89 · 2^-24 = 5.3e-6 from the argument, within 1e-5.
    assert!(
        q[0].is_finite() && (f64::from(q[0]) - want).abs() <= 1e-5 * want,
        "{q:?}"
    );
    // Where the result is infinite, it is: e^800 cos 1.
    assert_eq!(s::exp([800.0, 1.0, 0.0, 0.0])[0], INF);
}

/// slerp of tiny and huge ends is the slerp of the unit ends times their scale: the result is
/// q₁ (cos λθ, ẑ sin λθ), and θ and ẑ do not change with the scale of d = q₁* q₂ (found in
/// review: with the sector of the angle told from ‖v‖² and c², both 0 or both ∞ at these
/// scales, the result was NaN). Within 16 ulps of the type, scale for scale (the scaled ends
/// are exact: powers of two).
#[test]
fn slerp_of_tiny_and_huge_ends_is_scaled_slerp() {
    let a = s::normalize([0.3, -0.5, 0.7, 0.2]);
    let b = s::normalize([-0.1, 0.4, 0.6, -0.8]);
    for lambda in [0.0, 0.25, 0.5, 1.0] {
        let want = s::slerp(a, b, lambda);
        for e in [-400, -340, -200, 200, 340, 500] {
            let k = pow2(e);
            let got = s::slerp(a.map(|x| x * k), b.map(|x| x * k), lambda);
            let back: Vec<f64> = got.iter().map(|x| x / k).collect();
            assert!(
                close(&back, &want, 16.0 * f64::EPSILON),
                "2^{e}, λ = {lambda}: {got:?} against {want:?} times 2^{e}"
            );
        }
        let a32 = a.map(|x| x as f32);
        let b32 = b.map(|x| x as f32);
        let want = s32::slerp(a32, b32, lambda as f32);
        for e in [-60, -40, 40, 60] {
            let k = pow2_32(e);
            let got = s32::slerp(a32.map(|x| x * k), b32.map(|x| x * k), lambda as f32);
            let back: Vec<f64> = got.iter().map(|x| f64::from(x / k)).collect();
            let want: Vec<f64> = want.iter().map(|x| f64::from(*x)).collect();
            assert!(
                close(&back, &want, 16.0 * f64::from(f32::EPSILON)),
                "f32 2^{e}, λ = {lambda}: {got:?}"
            );
        }
    }
}
