//! The series arms of `exp`, `from_rotation_vector`, `integrate` and `step` (the spec's
//! `cos_of_root` and `sinc_of_root`: cos √u and sin √u / √u as truncated series in u = angle²,
//! for u <= 1) against cos and sin summed in double-double arithmetic.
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
