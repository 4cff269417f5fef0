//! The references the checks compare against: the Hamilton product and the rotation in
//! double-double, written out from their definitions, and the values as faer's matrices.

use faer::{Col, Mat};

use super::api::{Api, M3, M4, Q, V};
use super::error_model::{dd, dist, Compared, Dd, EPS64};

/// A bound on the error of the double-double references below and of the distance taken to
/// them, relative to the sizes they combine: the double-double steps (at most 50, each ≤ 2ε₆₄²
/// of its operands' size) are far below the reference's rounding to f64 (ε₆₄/2 per component)
/// and the f64 distance (a difference and the norm, ε₆₄ more): 2ε₆₄ in all.
pub(super) const DD_REFERENCE_ERROR: f64 = 2.0 * EPS64 + 100.0 * EPS64 * EPS64;

/// The Hamilton product (i j = k) in double-double, on components in math order (s, x, y, z),
/// written out here from its definition, independently of the spec and the generated code.
pub(super) fn hamilton_dd(a: [Dd; 4], b: [Dd; 4]) -> [Dd; 4] {
    let t = |i: usize, j: usize| a[i].mul(b[j]);
    [
        t(0, 0).sub(t(1, 1)).sub(t(2, 2)).sub(t(3, 3)),
        t(0, 1).add(t(1, 0)).add(t(2, 3)).sub(t(3, 2)),
        t(0, 2).sub(t(1, 3)).add(t(2, 0)).add(t(3, 1)),
        t(0, 3).add(t(1, 2)).sub(t(2, 1)).add(t(3, 0)),
    ]
}

/// A quaternion stored in A's layout, as double-double components in math order.
pub(super) fn math_dd<A: Api>(q: &Q) -> [Dd; 4] {
    std::array::from_fn(|c| dd(q[A::LAYOUT.storage_of(c)]))
}

/// q ⊗ (0, p) ⊗ q* + (1 - |q|²) p in double-double, from [`hamilton_dd`]: the rotation of p
/// for a unit q, and for a q that is unit only to rounding (|q|² = 1 + η) what the generated
/// formula p + 2s(v × p) + 2v × (v × p) means exactly (it is q p q* + (1 - |q|²) p).
pub(super) fn rotation_reference<A: Api>(q: &Q, p: &V) -> V {
    let qm = math_dd::<A>(q);
    let conj = [
        qm[0],
        dd(0.0).sub(qm[1]),
        dd(0.0).sub(qm[2]),
        dd(0.0).sub(qm[3]),
    ];
    let pure = [dd(0.0), dd(p[0]), dd(p[1]), dd(p[2])];
    let r = hamilton_dd(hamilton_dd(qm, pure), conj);
    let n2 = qm.iter().fold(dd(0.0), |a, c| a.add(c.mul(*c)));
    let k = Dd::ONE.sub(n2);
    std::array::from_fn(|i| r[i + 1].add(k.mul(dd(p[i]))).value())
}

/// A product in math order, rounded to f64, against the identity (1, 0, 0, 0).
pub(super) fn against_one(prod: [Dd; 4], tol: f64) -> Compared {
    let got: Q = std::array::from_fn(|c| prod[c].value());
    let one = [1.0, 0.0, 0.0, 0.0];
    Compared::new(dist(&got, &one), tol, &got, &one)
}

pub(super) fn mat4(m: &M4) -> Mat<f64> {
    Mat::from_fn(4, 4, |i, j| m[i][j])
}

pub(super) fn mat3(m: &M3) -> Mat<f64> {
    Mat::from_fn(3, 3, |i, j| m[i][j])
}

pub(super) fn col4(q: &Q) -> Col<f64> {
    Col::from_fn(4, |i| q[i])
}

pub(super) fn col_to_q(c: &Col<f64>) -> Q {
    [c[0], c[1], c[2], c[3]]
}

/// The rotation matrix of a unit q (math order), R = I + 2s[v]ₓ + 2[v]ₓ², in f64: the inputs of
/// the checks of from_rotation_matrix and of the audit page's sweeps.
pub(crate) fn rotation_matrix_of(q: &Q) -> M3 {
    let [s, x, y, z] = *q;
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - s * z),
            2.0 * (x * z + s * y),
        ],
        [
            2.0 * (x * y + s * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - s * x),
        ],
        [
            2.0 * (x * z - s * y),
            2.0 * (y * z + s * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}
