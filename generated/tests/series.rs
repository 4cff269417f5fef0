//! The series arms of `exp`, `from_rotation_vector`, `integrate` and `step` (the spec's
//! `cos_of_root` and `sinc_of_root`: cos √u and sin √u / √u as truncated series in u = angle²,
//! for u <= 1) against cos and sin summed in double-double arithmetic; and the angle of `log`
//! and `slerp` (the spec's `atan2_upper`, a minimax polynomial) against atan2 in double-double,
//! at the end of the file.
//!
//! First where x² is exact in the type (x = k 2^-26 in f64, k 2^-12 in f32), so that u is the
//! exact square and the error is the series' own. Bounds, in ulps of the exact value:
//! - the cosine, 0.75: c = 1 - u/2 rounds once, its error is recovered exactly ((1 - c) - u/2,
//!   Fast2Sum) and added to u² P(u), whose own error is below 0.21 ulp of the result (P <=
//!   1/24, five roundings of 2^-53), then the last sum rounds once (0.5); the series'
//!   remainder is 1/270 of an ulp;
//! - the sine, sinc √u times x, 1.6: sinc √u within 1.1 ulp of its scale, the product 0.5 more.
//!
//! Then at any angle and direction, where u itself is rounded: the public function's value
//! against cos and sin of the exact angle. Rounding u = fl(‖v‖²) by at most 3 units of 2^-53
//! (three products and two sums) moves cos √u by at most 3 · 0.42 of them (|d cos √u / du| =
//! sinc √u / 2 <= 0.5 · 0.84) and sinc √u by 3 · 0.15: bounds 0.75 + 0.43 and 1.6 + 0.36 for
//! one nonzero component (its square rounds once), 0.75 + 1.26 and 1.6 + 1.08 for any v.

use quatspec::sv::f32 as s32;
use quatspec::sv::f64 as s;

mod common;
use common::Rng;

/// A double-double number hi + lo, |lo| <= ulp(hi)/2.
#[derive(Clone, Copy)]
struct Dd(f64, f64);

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd(s, (a - (s - bb)) + (b - bb))
}

fn add(a: Dd, b: Dd) -> Dd {
    let s = two_sum(a.0, b.0);
    two_sum(s.0, s.1 + a.1 + b.1)
}

fn mul(a: Dd, b: Dd) -> Dd {
    let p = a.0 * b.0;
    let e = a.0.mul_add(b.0, -p) + (a.0 * b.1 + a.1 * b.0);
    two_sum(p, e)
}

fn div_small_int(a: Dd, d: f64) -> Dd {
    let q = a.0 / d;
    let r = mul(Dd(q, 0.0), Dd(d, 0.0));
    let rem = add(a, Dd(-r.0, -r.1));
    two_sum(q, rem.0 / d)
}

/// cos √u and sin √u / √u for 0 <= u <= 1 (u in double-double), to about 2^-100: their series
/// to u^20.
fn cos_sinc_of_square(u: Dd) -> (Dd, Dd) {
    cos_sinc_series(u, 20)
}

/// The series of cos √u and sin √u / √u to u^terms.
fn cos_sinc_series(u: Dd, terms: usize) -> (Dd, Dd) {
    let neg = Dd(-u.0, -u.1);
    let (mut c, mut sc) = (Dd(1.0, 0.0), Dd(1.0, 0.0));
    let (mut ct, mut st) = (Dd(1.0, 0.0), Dd(1.0, 0.0));
    for k in 1..=terms {
        ct = div_small_int(mul(ct, neg), ((2 * k - 1) * (2 * k)) as f64);
        st = div_small_int(mul(st, neg), ((2 * k) * (2 * k + 1)) as f64);
        c = add(c, ct);
        sc = add(sc, st);
    }
    (c, sc)
}

/// ‖v‖² in double-double (exact to about 2^-104).
fn norm2(v: [f64; 3]) -> Dd {
    v.iter().fold(Dd(0.0, 0.0), |acc, &x| {
        add(acc, mul(Dd(x, 0.0), Dd(x, 0.0)))
    })
}

/// cos x and sin x for |x| <= 1, to about 2^-100: their Taylor series to x^40.
fn cos_sin(x: f64) -> (Dd, Dd) {
    let mut c = Dd(1.0, 0.0);
    let mut sn = Dd(x, 0.0);
    let mut term = Dd(1.0, 0.0);
    let x2 = mul(Dd(x, 0.0), Dd(x, 0.0));
    let mut sterm = Dd(x, 0.0);
    for k in 1..=20 {
        let neg = Dd(-x2.0, -x2.1);
        term = div_small_int(mul(term, neg), ((2 * k - 1) * (2 * k)) as f64);
        sterm = div_small_int(mul(sterm, neg), ((2 * k) * (2 * k + 1)) as f64);
        c = add(c, term);
        sn = add(sn, sterm);
    }
    (c, sn)
}

/// |got - want| in ulps of want in a type with `bits` significant bits.
fn ulps(got: f64, want: Dd, bits: i32) -> f64 {
    if want.0 == 0.0 {
        return if got == 0.0 { 0.0 } else { f64::INFINITY };
    }
    let e = want.0.abs().log2().floor() as i32;
    let ulp = 2f64.powi(e - (bits - 1));
    ((got - want.0) - want.1).abs() / ulp
}

const COS_BOUND: f64 = 0.75;
const SIN_BOUND: f64 = 1.6;

/// The f64 angles: x = k 2^-26 for k from 0 to 2^26 (x from 0 to 1), both ends, the first
/// thousand, and 200,000 more at random.
fn f64_angles() -> Vec<f64> {
    let mut ks: Vec<u64> = (0..1000).collect();
    ks.push(1 << 26);
    ks.push((1 << 26) - 1);
    let mut r = Rng::new(0x5e41e5);
    ks.extend((0..200_000).map(|_| r.next_u64() % ((1 << 26) + 1)));
    ks.into_iter()
        .map(|k| k as f64 / (1u64 << 26) as f64)
        .collect()
}

/// Every error within its bound (cos, sin), and the largest of each kind.
fn check_within(
    what: &str,
    results: impl Iterator<Item = (f64, f64, f64)>,
    bits: i32,
    bounds: (f64, f64),
) -> (f64, f64) {
    let mut worst = (0.0f64, 0.0f64);
    for (x, c, sn) in results {
        let (want_c, want_s) = cos_sin(x);
        let ec = ulps(c, want_c, bits);
        let es = ulps(sn, want_s, bits);
        assert!(ec <= bounds.0, "{what}: cos at x = {x:e}: {c:e}, {ec} ulp");
        assert!(es <= bounds.1, "{what}: sin at x = {x:e}: {sn:e}, {es} ulp");
        worst = (worst.0.max(ec), worst.1.max(es));
    }
    worst
}

/// `check_within` the bounds of the series itself.
fn check(what: &str, results: impl Iterator<Item = (f64, f64, f64)>, bits: i32) -> (f64, f64) {
    check_within(what, results, bits, (COS_BOUND, SIN_BOUND))
}

#[test]
fn cos_and_sinc_of_a_root_are_within_their_bounds() {
    let xs = f64_angles();
    let exp = check(
        "exp f64",
        xs.iter().map(|&x| {
            let q = s::exp([0.0, x, 0.0, 0.0]);
            (x, q[0], q[1])
        }),
        53,
    );
    let frv = check(
        "from_rotation_vector f64",
        xs.iter().map(|&x| {
            let q = s::from_rotation_vector([0.0, 2.0 * x, 0.0]);
            (x, q[0], q[2])
        }),
        53,
    );
    let int = check(
        "integrate f64",
        xs.iter().map(|&x| {
            let q = s::integrate([1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 4.0 * x], 0.5);
            (x, q[0], q[3])
        }),
        53,
    );
    eprintln!("largest errors (cos, sin) in ulps: exp {exp:?}, from_rotation_vector {frv:?}, integrate {int:?}");
}

#[test]
fn cos_and_sinc_of_a_root_are_within_their_bounds_in_f32() {
    // Every x = k 2^-12 from 0 to 1, where x² is exact in f32.
    let xs: Vec<f32> = (0..=4096).map(|k| k as f32 / 4096.0).collect();
    let exp = check(
        "exp f32",
        xs.iter().map(|&x| {
            let q = s32::exp([0.0, x, 0.0, 0.0]);
            (f64::from(x), f64::from(q[0]), f64::from(q[1]))
        }),
        24,
    );
    let frv = check(
        "from_rotation_vector f32",
        xs.iter().map(|&x| {
            let q = s32::from_rotation_vector([2.0 * x, 0.0, 0.0]);
            (f64::from(x), f64::from(q[0]), f64::from(q[1]))
        }),
        24,
    );
    eprintln!("largest errors (cos, sin) in f32 ulps: exp {exp:?}, from_rotation_vector {frv:?}");
}

/// The series arm ends where the angle reaches 1 (exp: ‖v‖ = 1), and the arm of sin and cos
/// beyond it agrees with it there: no step in the values where the arms meet.
#[test]
fn the_arms_meet_where_the_angle_is_one() {
    let below = s::exp([0.0, 1.0, 0.0, 0.0]);
    let above = s::exp([0.0, 1f64.next_up(), 0.0, 0.0]);
    let (c, sn) = cos_sin(1.0);
    assert!(ulps(below[0], c, 53) <= COS_BOUND);
    assert!(ulps(below[1], sn, 53) <= SIN_BOUND);
    // cos and sin change by less than 2^-52 from 1 to its successor.
    assert!((above[0] - below[0]).abs() <= 2.0 * f64::EPSILON);
    assert!((above[1] - below[1]).abs() <= 2.0 * f64::EPSILON);
}

#[test]
fn the_functions_are_within_their_bounds_at_any_angle_and_direction() {
    let mut r = Rng::new(0xa11a9);
    // One nonzero component, x anywhere in [0, 1]: u = fl(x²) rounds once.
    let xs: Vec<f64> = (0..200_000).map(|_| r.unit()).collect();
    let one = check_within(
        "exp f64, one component",
        xs.iter().map(|&x| {
            let q = s::exp([0.0, 0.0, x, 0.0]);
            (x, q[0], q[2])
        }),
        53,
        (COS_BOUND + 0.43, SIN_BOUND + 0.36),
    );
    let int = check_within(
        "integrate f64, one component",
        xs.iter().map(|&x| {
            let q = s::integrate([1.0, 0.0, 0.0, 0.0], [2.0 * x, 0.0, 0.0], 1.0);
            (x, q[0], q[1])
        }),
        53,
        (COS_BOUND + 0.43, SIN_BOUND + 0.36),
    );
    // Any direction, ‖v‖ <= 1: against cos and sinc of the exact ‖v‖².
    let mut worst = (0.0f64, 0.0f64);
    for _ in 0..200_000 {
        let v = [r.symmetric(), r.symmetric(), r.symmetric()];
        let scale = r.unit() / norm2(v).0.sqrt();
        let v = v.map(|x| x * scale);
        let u = norm2(v);
        if u.0 > 1.0 {
            continue;
        }
        let (c, sc) = cos_sinc_of_square(u);
        for (what, got) in [
            ("exp", s::exp([0.0, v[0], v[1], v[2]])),
            // φ = 2v: (cos ‖v‖, sinc ‖v‖ v) as well.
            (
                "from_rotation_vector",
                s::from_rotation_vector(v.map(|x| 2.0 * x)),
            ),
        ] {
            let ec = ulps(got[0], c, 53);
            assert!(ec <= COS_BOUND + 1.26, "{what}: cos at v = {v:?}: {ec} ulp");
            worst.0 = worst.0.max(ec);
            for i in 0..3 {
                let want = mul(sc, Dd(v[i], 0.0));
                let es = ulps(got[i + 1], want, 53);
                assert!(
                    es <= SIN_BOUND + 1.08,
                    "{what}: sin {i} at v = {v:?}: {es} ulp"
                );
                worst.1 = worst.1.max(es);
            }
        }
    }
    eprintln!(
        "largest errors (cos, sin) in ulps: one component {one:?}, integrate {int:?}, any \
         direction {worst:?}"
    );
}

/// step from the identity is (cos(θ/2), sin(θ/2) ẑ) with θ = h‖ω‖, formed as (1 - a, v) with
/// a = 2u sinc²y and v = (cos y sinc y) p/2 (p = fl(hω), y = θ/4, u = fl(‖p‖²)/16): against
/// the exact values, in units of 2^-53 (|q| = 1, and cos(θ/2) may be near 0 here, where ulps
/// of the result mean nothing). With relative errors in those units: u within 5 (p, its
/// squares, their sums), sinc y within 2.2 (1.3 of its own, 0.9 from u), cos y within 4.5
/// (1.2 and 3.3 from u), so a = 2u sinc²y within 11.4 of a <= 1.5, and 1 - a within 18; v
/// within 4.5 + 2.2 + 3 = 9.7 of |v| <= 1: bounds 18 and 10.
#[test]
fn step_from_the_identity_is_the_rotation_by_h_omega() {
    let mut r = Rng::new(0x57e9);
    let unit = 2f64.powi(-53);
    let mut worst = (0.0f64, 0.0f64);
    for _ in 0..100_000 {
        let omega = [r.symmetric(), r.symmetric(), r.symmetric()];
        let h = r.range(0.0, 2.0);
        let q = s::step([1.0, 0.0, 0.0, 0.0], omega, h);
        // (θ/2)² = h²‖ω‖²/4 exactly (to 2^-104), at most 3 here (u <= 3/4: the series arm).
        let hh = mul(Dd(h, 0.0), Dd(h, 0.0));
        let half2 = mul(mul(hh, norm2(omega)), Dd(0.25, 0.0));
        let (c, sc) = cos_sinc_of_square_wide(half2);
        let ec = ((q[0] - c.0) - c.1).abs() / unit;
        assert!(ec <= 18.0, "step: cos at ω = {omega:?}, h = {h}: {ec}");
        worst.0 = worst.0.max(ec);
        for i in 0..3 {
            let want = mul(mul(sc, Dd(0.5 * h, 0.0)), Dd(omega[i], 0.0));
            let es = ((q[i + 1] - want.0) - want.1).abs() / unit;
            assert!(es <= 10.0, "step: sin {i} at ω = {omega:?}, h = {h}: {es}");
            worst.1 = worst.1.max(es);
        }
    }
    eprintln!("largest errors (cos, sin) of step in units of 2^-53: {worst:?}");
}

/// `cos_sinc_of_square` for 0 <= u <= 4: the series to u^30.
fn cos_sinc_of_square_wide(u: Dd) -> (Dd, Dd) {
    cos_sinc_series(u, 30)
}

/// atan2(y, x) for y > 0 in double-double, to about 2^-100: θ0 = atan2 of the library, and the
/// exact angle is θ0 + atan((y cos θ0 - x sin θ0)/(x cos θ0 + y sin θ0)), whose argument is
/// below 2^-50 and wants only its leading digits; the numerator in double-double from cos and
/// sin of θ0 (those of θ0/4 <= π/4 by the series, doubled twice).
fn atan2_dd(y: f64, x: f64) -> Dd {
    let t0 = y.atan2(x);
    let (mut c, mut sn) = cos_sin(t0 / 4.0);
    for _ in 0..2 {
        let two_sc = mul(mul(sn, c), Dd(2.0, 0.0));
        c = mul(add(c, Dd(-sn.0, -sn.1)), add(c, sn));
        sn = two_sc;
    }
    let xs = mul(Dd(x, 0.0), sn);
    let num = add(mul(Dd(y, 0.0), c), Dd(-xs.0, -xs.1));
    let den = x * c.0 + y * sn.0;
    two_sum(t0, num.0 / den)
}

/// The bound of `atan2_upper` in ulps of the angle θ, in either type (u = 2^-53 in f64, 2^-24
/// in f32, one rounding; the polynomial's own error below 0.0353 ε of |atan t|): θ = kπ/4 +
/// atan t with t = n/d, |t| <= 1/2.
/// - Near the x axis with x > 0 (k = 0): t = y/x rounds once, which moves atan t by at most u
///   |θ| <= 1 ulp (|t|/((1 + t²) atan t) <= 1); t w P (w = t², |t w P| <= |t|/12) is formed to
///   six roundings of its size, 0.54 ulp (|t| <= 1.08 θ); the polynomial 0.07; the sum, 0.5.
///   2.1 in all.
/// - Elsewhere (k >= 1, θ >= atan(1/2) = 0.46): t = n/d with n exact (-x, y, or y - |x| with
///   y/|x| in (1/2, 2), Sterbenz), d one rounding and the quotient one: 2u |atan t| <= 0.64u
///   (|t| <= 1/3 between the axes, 0.46u near them); t w P 0.17u, the polynomial 0.035u, the
///   sums of the small terms 0.1u (k π/4 is k H + k L, H exact times k and L to u of itself):
///   0.95u, plus half an ulp of θ for the last sum; ulp(θ) >= u/2 (θ >= 0.46 > 1/4, where it
///   is u/2 below θ = 1/2): 2.4.
///
/// Both within 2.4; measured 1.27 in f64 and 1.24 in f32 on these inputs (a wider sweep near
/// y = |x|/2 found 1.60 in f64).
const ATAN_BOUND: f64 = 2.4;

/// The angle's x values against y = 1: across five decades each way of x/y, and around the
/// sectors' edges (x/y = ±1/2, ±1, ±2) and the axes.
fn atan_x_values() -> Vec<f64> {
    let mut r = Rng::new(0xa7a2);
    let mut xs: Vec<f64> = (0..100_000)
        .map(|_| {
            let m = r.log_range(1e-5, 1e5);
            if r.unit() < 0.5 {
                m
            } else {
                -m
            }
        })
        .collect();
    for edge in [0.5, 1.0, 2.0, -0.5, -1.0, -2.0] {
        for k in -2000..=2000 {
            xs.push(edge * (1.0 + f64::from(k) * 2f64.powi(-50)));
        }
    }
    xs.extend([0.0, -0.0, 1e-300, -1e-300, 2f64.powi(40), -(2f64.powi(40))]);
    xs
}

/// log((x, (y, 0, 0))) = (½ ln(x² + y²), (atan2(y, x), 0, 0)) for y a power of two: n = y, its
/// reciprocal and the product by it are exact, so the vector part is `atan2_upper`'s angle as
/// it rounded, in both types and at three scales.
#[test]
fn the_angle_of_log_is_within_its_bound_of_atan2() {
    let mut worst = (0.0f64, 0.0f64);
    for y in [1.0, 2f64.powi(-20), 2f64.powi(20)] {
        for x in atan_x_values() {
            let x = x * y;
            let got = s::log([x, y, 0.0, 0.0])[1];
            let e = ulps(got, atan2_dd(y, x), 53);
            assert!(
                e <= ATAN_BOUND,
                "f64: atan2({y:e}, {x:e}): {got:e}, {e} ulp"
            );
            worst.0 = worst.0.max(e);
            let (x32, y32) = (x as f32, y as f32);
            let got = s32::log([x32, y32, 0.0, 0.0])[1];
            let e = ulps(f64::from(got), atan2_dd(f64::from(y32), f64::from(x32)), 24);
            assert!(
                e <= ATAN_BOUND,
                "f32: atan2({y32:e}, {x32:e}): {got:e}, {e} ulp"
            );
            worst.1 = worst.1.max(e);
        }
    }
    eprintln!("largest errors (f64, f32) of the angle in ulps: {worst:?}");
}

/// On the axes the angle is the type's nearest 0, π/2 and π: k H + k L rounds once.
#[test]
fn the_angle_of_log_on_the_axes_is_the_nearest() {
    let half_pi = s::log([0.0, 1.0, 0.0, 0.0])[1];
    assert_eq!(half_pi, std::f64::consts::FRAC_PI_2);
    assert_eq!(
        s32::log([0.0, 1.0, 0.0, 0.0])[1],
        std::f32::consts::FRAC_PI_2
    );
    // y tiny against x: the angle is y/x itself, and π less that for x < 0.
    assert_eq!(s::log([1.0, 2f64.powi(-40), 0.0, 0.0])[1], 2f64.powi(-40));
    assert_eq!(
        s::log([-1.0, 2f64.powi(-60), 0.0, 0.0])[1],
        std::f64::consts::PI
    );
    assert_eq!(
        s32::log([-1.0, 2f32.powi(-30), 0.0, 0.0])[1],
        std::f32::consts::PI
    );
}
