//! The conventions probe: what an implementation's own functions show of its layout, product,
//! sense of rotation, frame of ω and matrix convention, before any check runs.
//!
//! Each probe calls functions of the implementation on a few exact inputs and names the
//! convention whose prediction the result matches; where the result matches neither, or a
//! function it needs is left out, the answer is `None`. The probes read the layout from
//! `identity()` and build their inputs in that layout, not in the one the adapter declares, so
//! a mis-declared adapter shows.

use quatspec_core::Layout;

use crate::code::{self, Api, Q, V};
use crate::{Convention, Frame, MatrixSide, Product, Sense};

/// Agreement within this, relative to the values' size of 1: far above the rounding of a few
/// operations in f32 (1e-6) and of the finite difference below (1e-6), far below the distance
/// of 1 or more between the two predictions of each probe.
const CLOSE: f64 = 1e-3;

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= CLOSE)
}

/// `Some(yes)` where `got` matches `yes`'s prediction, `Some(no)` where it matches `no`'s.
fn which<T>(got: &[f64], (yes, p): (T, &[f64]), (no, q): (T, &[f64])) -> Option<T> {
    if close(got, p) {
        Some(yes)
    } else if close(got, q) {
        Some(no)
    } else {
        None
    }
}

/// Runs `f` on the implementation; `None` where it calls a function the implementation left
/// out, or panics.
fn probe<R>(f: impl FnOnce() -> R) -> Option<R> {
    code::take_missing_calls();
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).ok();
    if code::take_missing_calls().is_empty() {
        r
    } else {
        None
    }
}

/// A quaternion given in math order (s, x, y, z), stored in `layout`.
fn stored(layout: Layout, m: Q) -> Q {
    let mut q = [0.0; 4];
    for (c, x) in m.into_iter().enumerate() {
        q[layout.storage_of(c)] = x;
    }
    q
}

fn cross(a: V, b: V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The conventions `A`'s functions show.
pub fn detect<A: Api>() -> Convention {
    let layout = probe(A::identity).and_then(|id| {
        which(
            &id,
            (Layout::Sv, &[1.0, 0.0, 0.0, 0.0]),
            (Layout::Vs, &[0.0, 0.0, 0.0, 1.0]),
        )
    });
    let Some(layout) = layout else {
        return Convention::default();
    };
    let q = |m: Q| stored(layout, m);
    let half = std::f64::consts::FRAC_1_SQRT_2;
    // i ⊗ j: k for Hamilton's product, -k for JPL's.
    let product =
        probe(|| A::mul(q([0.0, 1.0, 0.0, 0.0]), q([0.0, 0.0, 1.0, 0.0]))).and_then(|k| {
            which(
                &k,
                (Product::Hamilton, &q([0.0, 0.0, 0.0, 1.0])),
                (Product::Jpl, &q([0.0, 0.0, 0.0, -1.0])),
            )
        });
    // The quarter turn about z, as its components, applied to e_x.
    let quarter = q([half, 0.0, 0.0, half]);
    let e_x = [1.0, 0.0, 0.0];
    let rotation = probe(|| A::rotate(quarter, e_x)).and_then(|r| {
        which(
            &r,
            (Sense::Active, &[0.0, 1.0, 0.0]),
            (Sense::Passive, &[0.0, -1.0, 0.0]),
        )
    });
    // The matrix of a rotation with no symmetry, against rotate on the same vector.
    let (qm, p): (Q, V) = (q([0.5, 0.5, 0.5, 0.5]), [0.3, -0.5, 0.8]);
    let matrix = probe(|| (A::to_rotation_matrix(qm), A::rotate(qm, p))).and_then(|(m, r)| {
        let column: V = std::array::from_fn(|i| (0..3).map(|j| m[i][j] * p[j]).sum());
        let row: V = std::array::from_fn(|i| (0..3).map(|j| m[j][i] * p[j]).sum());
        which(&r, (MatrixSide::Column, &column), (MatrixSide::Row, &row))
    });
    // How r = rotate(q, p) moves along q + h derivative(q, ω). For an active rotation, by
    // h ω × r with ω in the fixed frame, by h rotate(q, ω × p) with ω in the body frame. For a
    // passive one (r holds p's coordinates in the moving frame), by -h rotate(q, ω × p) with ω
    // in the fixed frame, by -h ω × r in the body frame. The central difference's error is
    // O(h²) = 1e-6.
    let omega_frame = rotation.and_then(|sense| {
        probe(|| {
            let q0 = q([half, half, 0.0, 0.0]);
            let omega = [0.0, 0.0, 1.0];
            let d = A::derivative(q0, omega);
            let h = 1e-3;
            let at = |t: f64| -> V {
                let qt: Q = std::array::from_fn(|i| q0[i] + t * d[i]);
                let n = qt.iter().map(|x| x * x).sum::<f64>().sqrt();
                A::rotate(qt.map(|x| x / n), p)
            };
            let (plus, minus) = (at(h), at(-h));
            let rate: V = std::array::from_fn(|i| (plus[i] - minus[i]) / (2.0 * h));
            let spin = cross(omega, A::rotate(q0, p));
            let turned = A::rotate(q0, cross(omega, p));
            (rate, spin, turned)
        })
        .and_then(|(rate, spin, turned)| match sense {
            Sense::Active => which(&rate, (Frame::Fixed, &spin), (Frame::Body, &turned)),
            Sense::Passive => which(
                &rate,
                (Frame::Fixed, &turned.map(|x| -x)),
                (Frame::Body, &spin.map(|x| -x)),
            ),
        })
    });
    Convention {
        layout: Some(layout),
        product,
        rotation,
        omega_frame,
        matrix,
    }
}
