//! The series arms of `exp`, `from_rotation_vector` and `integrate` (the spec's `cos_of_root`
//! and `sinc_of_root`: cos √u and sin √u / √u as truncated series in u = angle², for
//! u <= 1) against cos and sin summed in double-double arithmetic.
//!
//! The angle x is taken where x² is exact in the type (x = k 2^-26 in f64, k 2^-12 in f32), so
//! that u is the exact square and the error is the series' own. Bounds, in ulps of the exact
//! value: the cosine 1.2 (its last sum, 1 + u (u P - 1/2), rounds once at the scale of the
//! result, and what it adds is below 0.7 ulp; the series' remainder is a thousandth of an ulp),
//! the sine, sinc √u times x, 1.6 (sinc √u within 1.1 ulp of the result's scale, the product
//! 0.5 more). Measured in f64 on the samples below: 1.08 and 1.35.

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

const COS_BOUND: f64 = 1.2;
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

/// Every error within its bound, and the largest of each kind.
fn check(what: &str, results: impl Iterator<Item = (f64, f64, f64)>, bits: i32) -> (f64, f64) {
    let mut worst = (0.0f64, 0.0f64);
    for (x, c, sn) in results {
        let (want_c, want_s) = cos_sin(x);
        let ec = ulps(c, want_c, bits);
        let es = ulps(sn, want_s, bits);
        assert!(ec <= COS_BOUND, "{what}: cos at x = {x:e}: {c:e}, {ec} ulp");
        assert!(
            es <= SIN_BOUND,
            "{what}: sin at x = {x:e}: {sn:e}, {es} ulp"
        );
        worst = (worst.0.max(ec), worst.1.max(es));
    }
    worst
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
