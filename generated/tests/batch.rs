//! The batch functions (`mul_slice`, `rotate_slice`, `rotate_many`, `normalize_slice`,
//! `to_rotation_matrix_slice`, `slerp_shortest_slice`) of all four modules: each element's
//! result is the scalar function's bit for bit (up to the sign of a NaN), on random and
//! degenerate inputs, for lengths 0, 1, 3, 4, 5, 31 and 1023; a length mismatch panics with
//! every length in the message.

mod common;

use common::Rng;

const LENGTHS: [usize; 7] = [0, 1, 3, 4, 5, 31, 1023];

/// Inputs that hit the branches and the ends of the range: zeros, the identity and its
/// negation, half turns, NaN, infinities, subnormal, tiny and huge components.
const SPECIAL: [[f64; 4]; 10] = [
    [0.0, 0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, -1.0],
    [0.0, 1.0, 0.0, 0.0],
    [f64::NAN, 0.5, 0.5, 0.5],
    [f64::INFINITY, 0.0, 1.0, 0.0],
    [5e-324, 1e-310, 0.0, 2e-320],
    [1e-30, -2e-30, 3e-30, 1e-30],
    [1e300, -1e300, 1e299, 3e300],
    [0.5, -0.5, 0.5, -0.5],
];

macro_rules! batch_tests {
    ($(#[$attr:meta])* $name:ident, $m:path, $t:ty) => {
        #[test]
        $(#[$attr])*
        fn $name() {
            use $m as g;
            let mut rng = Rng::new(0xBA7C4);
            let mut quat = |k: usize| -> [$t; 4] {
                if k % 5 == 0 {
                    SPECIAL[(k / 5) % SPECIAL.len()].map(|x| x as $t)
                } else {
                    let q = [
                        rng.symmetric(),
                        rng.symmetric(),
                        rng.symmetric(),
                        rng.symmetric(),
                    ];
                    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
                    // Unit most of the time, as the rotations take them; non-unit otherwise.
                    let s = if k % 7 == 0 { 3.0 } else { 1.0 / n };
                    q.map(|x| (x * s) as $t)
                }
            };
            // The bits, with every NaN as one: the sign of a NaN result is not defined (IEEE
            // 754 leaves it open), and the SSE2 code of an element function may flip a sign by
            // a product with -1, which keeps a NaN's, where its vector kernel flips it.
            let bits = |x: $t| {
                if x.is_nan() {
                    <$t>::NAN.to_bits()
                } else {
                    x.to_bits()
                }
            };
            let bits4 = |q: &[$t; 4]| q.map(bits);
            let bits3 = |p: &[$t; 3]| p.map(bits);
            for n in LENGTHS {
                let a: Vec<[$t; 4]> = (0..n).map(&mut quat).collect();
                // q2 = -q1 and q2 = q1 every few elements, for slerp.
                let b: Vec<[$t; 4]> = (0..n)
                    .map(|k| match k % 6 {
                        1 => a[k].map(|x| -x),
                        2 => a[k],
                        _ => quat(k + 3),
                    })
                    .collect();
                let p: Vec<[$t; 3]> = (0..n)
                    .map(|k| {
                        let q = quat(k + 1);
                        [q[0] * 4.0, q[1], q[2]]
                    })
                    .collect();
                let lambda: Vec<$t> = (0..n)
                    .map(|k| [0.0, 1.0, 0.25, -0.5, 1.5][k % 5] as $t)
                    .collect();

                let mut out4 = vec![[0.0 as $t; 4]; n];
                let mut out3 = vec![[0.0 as $t; 3]; n];
                let mut outm = vec![[[0.0 as $t; 3]; 3]; n];
                g::mul_slice(&a, &b, &mut out4);
                for i in 0..n {
                    assert_eq!(
                        bits4(&out4[i]),
                        bits4(&g::mul(a[i], b[i])),
                        "mul_slice {n} {i}"
                    );
                }
                g::normalize_slice(&a, &mut out4);
                for i in 0..n {
                    assert_eq!(
                        bits4(&out4[i]),
                        bits4(&g::normalize(a[i])),
                        "normalize_slice {n} {i}"
                    );
                }
                g::slerp_shortest_slice(&a, &b, &lambda, &mut out4);
                for i in 0..n {
                    let want = g::slerp_shortest(a[i], b[i], lambda[i]);
                    assert_eq!(
                        bits4(&out4[i]),
                        bits4(&want),
                        "slerp_shortest_slice {n} {i}"
                    );
                }
                g::rotate_slice(&a, &p, &mut out3);
                for i in 0..n {
                    assert_eq!(
                        bits3(&out3[i]),
                        bits3(&g::rotate(a[i], p[i])),
                        "rotate_slice {n} {i}"
                    );
                }
                // rotate_many computes R(q) p: within the bound its rustdoc states of rotate,
                // 30 ε |p| for unit q and finite p (a NaN or infinity in p gives one in the
                // result); a wrong rotation (the inverse one) is not.
                let q = quat(1);
                let within = |got: [$t; 3], p: [$t; 3]| {
                    if !p.iter().all(|x| x.is_finite()) {
                        return !got.iter().all(|x| x.is_finite());
                    }
                    let want = g::rotate(q, p);
                    let d = (0..3)
                        .map(|k| (got[k] as f64 - want[k] as f64).powi(2))
                        .sum::<f64>()
                        .sqrt();
                    let np = p.iter().map(|&x| (x as f64).powi(2)).sum::<f64>().sqrt();
                    d <= 30.0 * <$t>::EPSILON as f64 * np
                };
                g::rotate_many(q, &p, &mut out3);
                for i in 0..n {
                    assert!(within(out3[i], p[i]), "rotate_many {n} {i}");
                    // A slice of one is the tail's scalar code: the lanes compute its bits.
                    let mut one = [[0.0 as $t; 3]];
                    g::rotate_many(q, &p[i..i + 1], &mut one);
                    assert_eq!(bits3(&out3[i]), bits3(&one[0]), "rotate_many {n} {i} alone");
                }
                if n > 0 {
                    assert!(
                        !(0..n).all(|i| within(g::rotate_inverse(q, p[i]), p[i])),
                        "the bound of rotate_many cannot fail"
                    );
                }
                g::to_rotation_matrix_slice(&a, &mut outm);
                for i in 0..n {
                    let want = g::to_rotation_matrix(a[i]);
                    for r in 0..3 {
                        assert_eq!(
                            bits3(&outm[i][r]),
                            bits3(&want[r]),
                            "to_rotation_matrix_slice {n} {i}"
                        );
                    }
                }
            }
        }
    };
}

batch_tests!(
    sv_f64_batches_are_the_scalar_functions,
    quatspec::sv::f64,
    f64
);
batch_tests!(
    sv_f32_batches_are_the_scalar_functions,
    quatspec::sv::f32,
    f32
);
batch_tests!(
    vs_f64_batches_are_the_scalar_functions,
    quatspec::vs::f64,
    f64
);
batch_tests!(
    vs_f32_batches_are_the_scalar_functions,
    quatspec::vs::f32,
    f32
);

/// vs::f32 with two batch functions one bit off: in a kernel's lane (`mul_slice`'s element 2)
/// and in the tail (`normalize_slice`'s element 4 of 5), each where the test must see it.
mod one_bit_off {
    fn flip(x: &mut f32) {
        *x = f32::from_bits(x.to_bits() ^ 1);
    }

    pub fn mul_slice(a: &[[f32; 4]], b: &[[f32; 4]], out: &mut [[f32; 4]]) {
        quatspec::vs::f32::mul_slice(a, b, out);
        if let Some(o) = out.get_mut(2) {
            flip(&mut o[1]);
        }
    }

    pub fn normalize_slice(q: &[[f32; 4]], out: &mut [[f32; 4]]) {
        quatspec::vs::f32::normalize_slice(q, out);
        if out.len() == 5 {
            flip(&mut out[4][3]);
        }
    }
}

mod lane_off {
    pub use super::one_bit_off::mul_slice;
    pub use quatspec::vs::f32::*;
}

mod tail_off {
    pub use super::one_bit_off::normalize_slice;
    pub use quatspec::vs::f32::*;
}

batch_tests!(
    #[should_panic(expected = "mul_slice 3 2")]
    a_lane_one_bit_off_fails,
    lane_off,
    f32
);
batch_tests!(
    #[should_panic(expected = "normalize_slice 5 4")]
    a_tail_element_one_bit_off_fails,
    tail_off,
    f32
);

/// The message of a panic of `f`.
fn panic_message(f: impl FnOnce() + std::panic::UnwindSafe) -> String {
    let e = std::panic::catch_unwind(f).expect_err("a length mismatch panics");
    e.downcast_ref::<String>()
        .cloned()
        .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_default()
}

#[test]
fn a_length_mismatch_panics_naming_every_length() {
    use quatspec::vs::f64 as g;
    let q = [[0.0, 0.0, 0.0, 1.0]; 3];
    let p = [[1.0, 0.0, 0.0]; 4];
    let m = panic_message(|| g::mul_slice(&q, &q[..2], &mut [[0.0; 4]; 3]));
    assert_eq!(
        m,
        "mul_slice: the lengths differ: a has 3, b has 2, out has 3"
    );
    let m = panic_message(|| g::rotate_slice(&q, &p, &mut [[0.0; 3]; 4]));
    assert_eq!(
        m,
        "rotate_slice: the lengths differ: q has 3, p has 4, out has 4"
    );
    let m = panic_message(|| g::rotate_many(q[0], &p, &mut [[0.0; 3]; 3]));
    assert_eq!(m, "rotate_many: the lengths differ: p has 4, out has 3");
    let m = panic_message(|| g::normalize_slice(&q, &mut [[0.0; 4]; 2]));
    assert_eq!(m, "normalize_slice: the lengths differ: q has 3, out has 2");
    let m = panic_message(|| g::to_rotation_matrix_slice(&q, &mut [[[0.0; 3]; 3]; 5]));
    assert_eq!(
        m,
        "to_rotation_matrix_slice: the lengths differ: q has 3, out has 5"
    );
    let m = panic_message(|| g::slerp_shortest_slice(&q, &q, &[0.5; 2], &mut [[0.0; 4]; 3]));
    assert_eq!(
        m,
        "slerp_shortest_slice: the lengths differ: q1 has 3, q2 has 3, lambda has 2, out has 3"
    );
}
