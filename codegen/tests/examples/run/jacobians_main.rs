// Compiled with `mod generated` (from jacobians.qspec), `type T` and `const LAYOUT` in front.
//
// Each Jacobian against central differences in T, on the manifold for the quaternion: q moves to
// q ⊗ exp(δ/2). The step h = ε^(1/3) balances the truncation h²/6 |f'''| against the rounding
// ε|f|/h, both about ε^(2/3) for these functions of magnitude at most 4; 100 ε^(2/3)
// (f32: 2.4e-3, f64: 3.7e-9) leaves a factor of 25.

use generated::*;

/// q in the layout's storage order from (s, x, y, z).
fn store(q: [T; 4]) -> [T; 4] {
    if LAYOUT == "sv" {
        q
    } else {
        [q[1], q[2], q[3], q[0]]
    }
}

fn load(q: [T; 4]) -> [T; 4] {
    if LAYOUT == "sv" {
        q
    } else {
        [q[3], q[0], q[1], q[2]]
    }
}

/// q ⊗ exp(d/2) for a small d, to second order in d, which the differences cancel.
fn moved_q(q: [T; 4], d: [T; 3]) -> [T; 4] {
    let n2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let (c, k) = (1.0 - n2 / 8.0, 0.5 - n2 / 48.0);
    let e = [c, k * d[0], k * d[1], k * d[2]];
    let a = load(q);
    store([
        a[0] * e[0] - a[1] * e[1] - a[2] * e[2] - a[3] * e[3],
        a[0] * e[1] + a[1] * e[0] + a[2] * e[3] - a[3] * e[2],
        a[0] * e[2] - a[1] * e[3] + a[2] * e[0] + a[3] * e[1],
        a[0] * e[3] + a[1] * e[2] - a[2] * e[1] + a[3] * e[0],
    ])
}

fn close(j: T, fd: T, what: &str) {
    let tol = 100.0 * T::EPSILON.powf(2.0 / 3.0);
    assert!(
        (j - fd).abs() <= tol * (1.0 + j.abs()),
        "{what} ({LAYOUT}): jacobian {j}, differences {fd}"
    );
}

fn main() {
    let h = T::EPSILON.cbrt();
    let e = |k: usize, s: T| {
        let mut d = [0.0; 3];
        d[k] = s * h;
        d
    };
    let raw: [[T; 4]; 3] = [[0.9, 0.1, -0.3, 0.2], [0.2, 0.7, 0.1, -0.6], [1.0, 0.0, 0.0, 0.0]];
    for q in raw {
        let n = q.iter().map(|x| x * x).sum::<T>().sqrt();
        let q = store(q.map(|x| x / n));
        for r in [0.5, 2.0] {
            let (y, jq, jr) = arm_tip_with_jacobians(q, r);
            assert_eq!(y, arm_tip(q, r));
            for k in 0..3 {
                let (f, b) = (arm_tip(moved_q(q, e(k, 1.0)), r), arm_tip(moved_q(q, e(k, -1.0)), r));
                for i in 0..3 {
                    close(jq[i][k], (f[i] - b[i]) / (2.0 * h), "arm_tip by q");
                }
            }
            let (f, b) = (arm_tip(q, r + h), arm_tip(q, r - h));
            for i in 0..3 {
                close(jr[i], (f[i] - b[i]) / (2.0 * h), "arm_tip by r");
            }
        }
        let (y, j) = heading_with_jacobian(q);
        assert_eq!(y, heading(q));
        for k in 0..3 {
            let fd = (heading(moved_q(q, e(k, 1.0))) - heading(moved_q(q, e(k, -1.0)))) / (2.0 * h);
            close(j[k], fd, "heading by q");
        }
    }
    let (p, t) = ([0.3, -1.2, 0.7], 0.4);
    let (y, jp, jt) = moved_with_jacobians(p, t);
    assert_eq!(y, moved(p, t));
    for k in 0..3 {
        let (mut pf, mut pb) = (p, p);
        pf[k] += h;
        pb[k] -= h;
        let (f, b) = (moved(pf, t), moved(pb, t));
        for i in 0..3 {
            close(jp[i][k], (f[i] - b[i]) / (2.0 * h), "moved by p");
        }
    }
    let (f, b) = (moved(p, t + h), moved(p, t - h));
    for i in 0..3 {
        close(jt[i], (f[i] - b[i]) / (2.0 * h), "moved by t");
    }
}
