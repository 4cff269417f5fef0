//! Row 9 of the table, the quaternion from a rotation matrix: the checked and the unchecked
//! function.

use proptest::prelude::*;

use crate::code::api::{math, Api, M3, Q};
use crate::code::error_model::{checked_answer, dd, dist, eta, neg, nmax, nmin, Compared};
use crate::code::inputs::{unit_one, unit_s};
use crate::code::reference::rotation_matrix_of;
use crate::code::runner::{Def, Inputs, Suite};
use crate::code::strategies::unit_quat;

/// The row's checks, in the report's order.
pub(super) fn register<A: Api>(s: &mut Suite<A>) {
    s.add(try_from_rotation_matrix_guard::<A>());
    s.add(rotation_matrix_round_trip::<A>());
}

/// try_from_rotation_matrix(m) against its guard, decided in double-double: every entry of
/// m mᵀ - 1 within sqrt(ε) and det m > 0 gives `Some(from_rotation_matrix(m))` bit for bit,
/// anything else `None`. The generated test forms m mᵀ to a few u, so within 1% of sqrt(ε)
/// (and for |det| < 0.01) either answer is allowed: undefined.
fn try_from_rotation_matrix_guard<A: Api>() -> Def<(M3,)> {
    Def {
        id: "try_from_rotation_matrix_guard",
        accuracy: false,
        row: 9,
        name: "try_from_rotation_matrix",
        claim: "try_from_rotation_matrix(m) is Some(from_rotation_matrix(m)) bit for bit \
                exactly where every entry of m mᵀ - 1 is within sqrt(ε) and det m > 0 \
                (double-double), None elsewhere",
        params: &["m"],
        inputs: rotation_matrices::<A>,
        eval: |&(m,)| {
            let tol = A::EPS.sqrt();
            let mut worst = 0.0f64;
            for i in 0..3 {
                for j in 0..3 {
                    let e = (0..3)
                        .fold(dd(0.0), |a, k| a.add(dd(m[i][k]).mul(dd(m[j][k]))))
                        .sub(dd(if i == j { 1.0 } else { 0.0 }))
                        .value();
                    worst = nmax(worst, e.abs());
                }
            }
            let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
            let want_some = worst < 0.99 * tol && det > 0.01;
            let want_none = worst.is_nan() || worst > 1.01 * tol || det < -0.01;
            if !(want_some || want_none) {
                return None;
            }
            let got = A::try_from_rotation_matrix(m);
            let unchecked = A::from_rotation_matrix(m);
            Some(checked_answer(
                got,
                &unchecked,
                want_some,
                want_none,
                &[worst],
                &[tol],
            ))
        },
    }
}

/// The inputs of [`try_from_rotation_matrix_guard`]: the rotation matrices of the hard unit
/// quaternions, -I, I grown by 2 sqrt(ε), zero and a NaN entry; then rotation matrices of
/// either sign moved by 10^-12..1 in every entry.
fn rotation_matrices<A: Api>() -> Inputs<(M3,)> {
    let mut hard: Vec<(M3,)> = unit_s::<A>()
        .iter()
        .map(|q| (rotation_matrix_of(&math::<A>(q)).map(|r| r.map(A::round)),))
        .collect();
    let id = rotation_matrix_of(&[1.0, 0.0, 0.0, 0.0]);
    let grow = 1.0 + 2.0 * A::EPS.sqrt();
    hard.extend([
        (id.map(|r| r.map(|x| -x)),),
        (id.map(|r| r.map(|x| A::round(x * grow))),),
        ([[0.0; 3]; 3],),
        ([[1.0, 0.0, 0.0], [0.0, f64::NAN, 0.0], [0.0, 0.0, 1.0]],),
    ]);
    let random = (
        unit_quat(),
        proptest::array::uniform9(-1.0f64..1.0),
        -12.0f64..0.0,
        any::<bool>(),
    )
        .prop_map(|(q, e, k, flip)| {
            let r = rotation_matrix_of(&q);
            let scale = 10f64.powf(k);
            let sign = if flip { -1.0 } else { 1.0 };
            let m: M3 = std::array::from_fn(|i| {
                std::array::from_fn(|j| A::round(sign * (r[i][j] + scale * e[i * 3 + j])))
            });
            (m,)
        })
        .boxed();
    (hard, random)
}

/// from_rotation_matrix(to_rotation_matrix(q)) = ±q, with s >= 0.
///
/// The arm takes r = sqrt(4c²) ≥ 1 for the component c it solves for (c² ≥ ¼: the larger of
/// the pair, x and y or z and s, with the larger sum of squares); its sensitivity to entry
/// errors ΔR is ≤ 0.75 ΔR for that component (3 entries, /4r) and
/// ≤ 2.5 ΔR for the others (k = 0.5/r ≤ 1/2 times a difference of 2 entries, plus that
/// difference, ≤ 2r|x|, times Δk): |Δq| ≤ √(0.75² + 3·2.5²) ΔR ≤ 4.4 ΔR. The input matrix is
/// R̂ + η(R̂ - I) + rounding: ΔR ≤ 5u + 2|η|. The method's own rounding: r has relative error
/// ≤ 7u (3 additions of entries of total ≤ 4, (1 ∓ R₃₃) ∓ (R₂₂ ∓ R₁₁), relative to r² ≥ 1,
/// halved by the square root, plus the root's rounding), c = 0.5 r so ≤ 7u, the others
/// k·(difference). f32's k = h/r: ≤ 7u + 1u, times the difference (1u) with its rounding (1u),
/// ≤ 10u. f64's k = (h/r²)·r (`over_root` in the spec): r² has relative error δ ≤ 12u, which
/// h/r² takes as -δ and r as δ/2, so k ≤ 6u + 3u (the division, the root, the product) and
/// k·(difference) ≤ 11u. Over 4 components ≤ √(7² + 3·11²) u ≤ 21u. And q differs from q/|q|
/// by |η|/2.
pub(in crate::code) fn rotation_matrix_round_trip<A: Api>() -> Def<(Q,)> {
    Def {
        id: "rotation_matrix_round_trip",
        accuracy: true,
        row: 9,
        name: "from_rotation_matrix",
        claim: "from_rotation_matrix(to_rotation_matrix(q)) = ±q with s >= 0, unit q; \
                tol 4.4(5u + 2|η|) + |η|/2 + 21u",
        params: &["q"],
        inputs: unit_one::<A>,
        eval: |&(q,)| {
            let out = A::from_rotation_matrix(A::to_rotation_matrix(q));
            let u = A::EPS / 2.0;
            let e = eta(&q).abs();
            let mut err = nmin(dist(&out, &q), dist(&out, &neg(q)));
            if math::<A>(&out)[0] < 0.0 {
                // The documented sign is s >= 0.
                err = f64::INFINITY;
            }
            let tol = 4.4 * (5.0 * u + 2.0 * e) + 0.5 * e + 21.0 * u;
            Some(Compared::new(err, tol, &out, &q))
        },
    }
}
