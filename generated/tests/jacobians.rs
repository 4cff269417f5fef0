//! The `_with_jacobian(s)` functions of all four modules: the value is the plain function's bit
//! for bit (`rotate_with_jacobians`'s is R(q) p, within 30 ε ‖p‖ of it), and every Jacobian
//! agrees with central differences on the manifold in f64, in the regimes of the issue: the
//! identity (and its negation), 1e-8 from it, random, within 1e-6 of a half turn, and the
//! singular arguments φ = 0, tiny φ, ω = 0, q₂ = ±q₁, λ = 0 and 1. f32 agrees with f64. The
//! checker is shown to reject wrong Jacobians.

mod common;

use common::Rng;

/// A value's kind: how it is perturbed and compared.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    /// A quaternion (s, x, y, z): `q ⊕ δ = q ⊗ exp(δ/2)`, `y' ⊖ y = log(y* ⊗ y')` doubled.
    Q,
    V,
    S,
}

impl Kind {
    fn dims(self) -> usize {
        if self == Kind::S {
            1
        } else {
            3
        }
    }
}

type Q = [f64; 4];

fn qmul(a: Q, b: Q) -> Q {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// exp(φ/2), the rotation by |φ| about φ.
fn exp_half(phi: [f64; 3]) -> Q {
    let n = (phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]).sqrt();
    let k = if n == 0.0 { 0.5 } else { (n / 2.0).sin() / n };
    [(n / 2.0).cos(), k * phi[0], k * phi[1], k * phi[2]]
}

/// The rotation vector of a unit quaternion within a quarter turn of the identity, as the
/// differences need it (they compare nearby rotations).
fn log_twice(q: Q) -> [f64; 3] {
    let n = (q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let k = if n == 0.0 {
        2.0
    } else {
        2.0 * n.atan2(q[0]) / n
    };
    [k * q[1], k * q[2], k * q[3]]
}

fn plus(kind: Kind, x: &[f64], d: &[f64]) -> Vec<f64> {
    match kind {
        Kind::Q => qmul([x[0], x[1], x[2], x[3]], exp_half([d[0], d[1], d[2]])).to_vec(),
        _ => x.iter().zip(d).map(|(a, b)| a + b).collect(),
    }
}

fn minus(kind: Kind, y1: &[f64], y: &[f64]) -> Vec<f64> {
    match kind {
        Kind::Q => {
            let conj = [y[0], -y[1], -y[2], -y[3]];
            log_twice(qmul(conj, [y1[0], y1[1], y1[2], y1[3]])).to_vec()
        }
        _ => y1.iter().zip(y).map(|(a, b)| a - b).collect(),
    }
}

/// Arguments in mathematical order, one vector per parameter.
type Args = [Vec<f64>];

/// A function of the arguments.
type Value = Box<dyn Fn(&Args) -> Vec<f64>>;

/// A function's value and its Jacobians, each row-major.
type WithJacobians = Box<dyn Fn(&Args) -> (Vec<f64>, Vec<Vec<f64>>)>;

/// A function with its Jacobians, in mathematical order (quaternions (s, x, y, z)), over f64.
struct Case {
    name: &'static str,
    params: Vec<Kind>,
    ret: Kind,
    /// The parameters the Jacobians are by, in the order returned.
    by: Vec<usize>,
    value: Value,
    with: WithJacobians,
}

/// The central differences: step `h` and tolerance relative to 1 + |J|. Their error is at most
/// h²/6 |f'''| (truncation) plus e/h, for e the absolute error of an evaluation of f, a few ulp
/// of |f| <= 4, so e <= 4e-15. At h = 1e-5 that is 1.7e-11 |f'''| + 4e-10, below 2e-9 for
/// |f'''| <= 100 (the functions' third derivatives are of the order of 1 on unit arguments):
/// 1e-7 leaves a factor of 50. Within 1e-6 of a half turn the step is 1e-7, so as not to cross
/// it, and the bound 1.7e-15 |f'''| + 4e-8: 1e-6. A wrong Jacobian misses by O(1).
#[derive(Clone, Copy)]
struct Step {
    h: f64,
    tol: f64,
}

const WIDE: Step = Step { h: 1e-5, tol: 1e-7 };
const NARROW: Step = Step { h: 1e-7, tol: 1e-6 };

/// `jacs[i]`, the Jacobian by parameter `by[i]`, against central differences of `value` at
/// `args`; `Err` names the first entry that misses.
fn differences(c: &Case, args: &[Vec<f64>], jacs: &[Vec<f64>], step: Step) -> Result<(), String> {
    let y = (c.value)(args);
    for (&p, jac) in c.by.iter().zip(jacs) {
        let (rows, cols) = (c.ret.dims(), c.params[p].dims());
        assert_eq!(jac.len(), rows * cols, "{}: the Jacobian by {p}", c.name);
        for k in 0..cols {
            let moved = |sign: f64| {
                let mut d = vec![0.0; cols];
                d[k] = sign * step.h;
                let mut a = args.to_vec();
                a[p] = plus(c.params[p], &args[p], &d);
                minus(c.ret, &(c.value)(&a), &y)
            };
            let (fwd, back) = (moved(1.0), moved(-1.0));
            for i in 0..rows {
                let fd = (fwd[i] - back[i]) / (2.0 * step.h);
                let j = jac[i * cols + k];
                // Written so that a NaN fails.
                let close = (j - fd).abs() <= step.tol * (1.0 + j.abs());
                if !close {
                    return Err(format!(
                        "{} by parameter {p}, entry ({i}, {k}): {j}, differences {fd}",
                        c.name
                    ));
                }
            }
        }
    }
    Ok(())
}

impl Rng {
    fn unit_quat(&mut self) -> Vec<f64> {
        let q: Vec<f64> = (0..4).map(|_| self.symmetric()).collect();
        let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        q.iter().map(|x| x / n).collect()
    }

    fn direction(&mut self) -> [f64; 3] {
        let v = [self.symmetric(), self.symmetric(), self.symmetric()];
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        v.map(|x| x / n)
    }

    /// A rotation by `angle` about a random axis.
    fn rotation(&mut self, angle: f64) -> Vec<f64> {
        exp_half(self.direction().map(|x| x * angle)).to_vec()
    }

    fn vector(&mut self) -> Vec<f64> {
        (0..3).map(|_| 2.0 * self.symmetric()).collect()
    }
}

/// The regimes of a case: named argument lists, each with its step.
fn regimes(c: &Case, rng: &mut Rng) -> Vec<(String, Vec<Vec<f64>>, Step)> {
    let mut out = Vec::new();
    let draw = |rng: &mut Rng, quat: &mut dyn FnMut(&mut Rng) -> Vec<f64>| -> Vec<Vec<f64>> {
        c.params
            .iter()
            .map(|k| match k {
                Kind::Q => quat(rng),
                Kind::V => rng.vector(),
                Kind::S => vec![rng.unit()],
            })
            .collect()
    };
    out.push((
        "the identity".into(),
        draw(rng, &mut |_| vec![1.0, 0.0, 0.0, 0.0]),
        WIDE,
    ));
    out.push((
        "the identity negated".into(),
        draw(rng, &mut |_| vec![-1.0, 0.0, 0.0, 0.0]),
        WIDE,
    ));
    for _ in 0..8 {
        let a = draw(rng, &mut |r| {
            let angle = 1e-8 * (0.5 + r.unit());
            r.rotation(angle)
        });
        out.push(("1e-8 from the identity".into(), a, WIDE));
        let a = draw(rng, &mut |r| r.unit_quat());
        out.push(("random".into(), a, WIDE));
        let a = draw(rng, &mut |r| {
            let angle = std::f64::consts::PI - 1e-6 * (1.0 + r.unit());
            r.rotation(angle)
        });
        out.push(("within 1e-6 of a half turn".into(), a, NARROW));
    }
    out
}

/// The singular arguments of each function.
fn singular(c: &Case, rng: &mut Rng) -> Vec<(String, Vec<Vec<f64>>, Step)> {
    let mut out = Vec::new();
    match c.name {
        "from_rotation_vector_with_jacobian" => {
            for n in [0.0, 1e-300, 1e-20, 1e-10, 1e-4, 2.0 - 1e-12, 2.0 + 1e-12] {
                let phi = rng.direction().map(|x| x * n).to_vec();
                out.push((format!("|φ| = {n:e}"), vec![phi], WIDE));
            }
        }
        "step_with_jacobians" => {
            for h in [0.0, 0.01, 1.0] {
                out.push((
                    format!("ω = 0, h = {h}"),
                    vec![rng.unit_quat(), vec![0.0; 3], vec![h]],
                    WIDE,
                ));
            }
            let tiny = rng.direction().map(|x| x * 1e-12).to_vec();
            out.push((
                "|ω| = 1e-12".into(),
                vec![rng.unit_quat(), tiny, vec![0.1]],
                WIDE,
            ));
        }
        "slerp_shortest_with_jacobians" => {
            for lambda in [0.0, 0.3, 1.0] {
                let q = rng.unit_quat();
                let neg: Vec<f64> = q.iter().map(|x| -x).collect();
                let near: Vec<f64> = qmul(
                    [q[0], q[1], q[2], q[3]],
                    exp_half(rng.direction().map(|x| x * 1e-9)),
                )
                .to_vec();
                for (what, q2) in [("q₂ = q₁", q.clone()), ("q₂ = -q₁", neg), ("q₂ ≈ q₁", near)]
                {
                    out.push((
                        format!("{what}, λ = {lambda}"),
                        vec![q.clone(), q2, vec![lambda]],
                        WIDE,
                    ));
                }
                let other = rng.unit_quat();
                out.push((format!("λ = {lambda}"), vec![q, other, vec![lambda]], WIDE));
            }
        }
        _ => {}
    }
    out
}

/// Every regime of every case: the value is the plain function's, the Jacobians agree with the
/// differences.
fn check_all(cases: &[Case]) {
    let mut rng = Rng::new(0x1AC0B);
    for c in cases {
        let mut all = regimes(c, &mut rng);
        all.extend(singular(c, &mut rng));
        for (regime, args, step) in all {
            let (value, jacs) = (c.with)(&args);
            let plain = (c.value)(&args);
            let same = match c.name {
                // R(q) p, within 30 ε ‖p‖ of rotate (rotation_matrix_rotates in the spec).
                "rotate_with_jacobians" => {
                    let p = args[1].iter().map(|x| x * x).sum::<f64>().sqrt();
                    let bound = 30.0 * f64::EPSILON * p;
                    value
                        .iter()
                        .zip(&plain)
                        .all(|(a, b)| (a - b).abs() <= bound)
                }
                _ => value
                    .iter()
                    .zip(&plain)
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
            };
            assert!(
                same,
                "{} at {regime}: value {value:?}, plain function {plain:?}",
                c.name
            );
            differences(c, &args, &jacs, step)
                .unwrap_or_else(|m| panic!("{regime}, {args:?}: {m}"));
        }
    }
}

/// The cases of one module, adapted to mathematical order; `$sv` says the layout.
macro_rules! cases {
    ($m:path, $t:ty, $sv:expr) => {{
        use $m as g;
        fn q(x: &[f64]) -> [$t; 4] {
            let x = x.iter().map(|v| *v as $t).collect::<Vec<$t>>();
            if $sv {
                [x[0], x[1], x[2], x[3]]
            } else {
                [x[1], x[2], x[3], x[0]]
            }
        }
        fn uq(x: [$t; 4]) -> Vec<f64> {
            let x = x.map(f64::from);
            if $sv {
                x.to_vec()
            } else {
                vec![x[3], x[0], x[1], x[2]]
            }
        }
        fn v(x: &[f64]) -> [$t; 3] {
            [x[0] as $t, x[1] as $t, x[2] as $t]
        }
        fn uv(x: [$t; 3]) -> Vec<f64> {
            x.map(f64::from).to_vec()
        }
        fn um(m: [[$t; 3]; 3]) -> Vec<f64> {
            m.iter().flatten().map(|x| f64::from(*x)).collect()
        }
        use Kind::*;
        vec![
            Case {
                name: "mul_with_jacobians",
                params: vec![Q, Q],
                ret: Q,
                by: vec![0, 1],
                value: Box::new(|a| uq(g::mul(q(&a[0]), q(&a[1])))),
                with: Box::new(|a| {
                    let (y, ja, jb) = g::mul_with_jacobians(q(&a[0]), q(&a[1]));
                    (uq(y), vec![um(ja), um(jb)])
                }),
            },
            Case {
                name: "unit_inverse_with_jacobian",
                params: vec![Q],
                ret: Q,
                by: vec![0],
                value: Box::new(|a| uq(g::unit_inverse(q(&a[0])))),
                with: Box::new(|a| {
                    let (y, j) = g::unit_inverse_with_jacobian(q(&a[0]));
                    (uq(y), vec![um(j)])
                }),
            },
            Case {
                name: "rotate_with_jacobians",
                params: vec![Q, V],
                ret: V,
                by: vec![0, 1],
                value: Box::new(|a| uv(g::rotate(q(&a[0]), v(&a[1])))),
                with: Box::new(|a| {
                    let (y, jq, jp) = g::rotate_with_jacobians(q(&a[0]), v(&a[1]));
                    (uv(y), vec![um(jq), um(jp)])
                }),
            },
            Case {
                name: "rotate_inverse_with_jacobians",
                params: vec![Q, V],
                ret: V,
                by: vec![0, 1],
                value: Box::new(|a| uv(g::rotate_inverse(q(&a[0]), v(&a[1])))),
                with: Box::new(|a| {
                    let (y, jq, jp) = g::rotate_inverse_with_jacobians(q(&a[0]), v(&a[1]));
                    (uv(y), vec![um(jq), um(jp)])
                }),
            },
            Case {
                name: "from_rotation_vector_with_jacobian",
                params: vec![V],
                ret: Q,
                by: vec![0],
                value: Box::new(|a| uq(g::from_rotation_vector(v(&a[0])))),
                with: Box::new(|a| {
                    let (y, j) = g::from_rotation_vector_with_jacobian(v(&a[0]));
                    (uq(y), vec![um(j)])
                }),
            },
            Case {
                name: "to_rotation_vector_with_jacobian",
                params: vec![Q],
                ret: V,
                by: vec![0],
                value: Box::new(|a| uv(g::to_rotation_vector(q(&a[0])))),
                with: Box::new(|a| {
                    let (y, j) = g::to_rotation_vector_with_jacobian(q(&a[0]));
                    (uv(y), vec![um(j)])
                }),
            },
            Case {
                name: "step_with_jacobians",
                params: vec![Q, V, S],
                ret: Q,
                by: vec![0, 1],
                value: Box::new(|a| uq(g::step(q(&a[0]), v(&a[1]), a[2][0] as $t))),
                with: Box::new(|a| {
                    let (y, jq, jw) = g::step_with_jacobians(q(&a[0]), v(&a[1]), a[2][0] as $t);
                    (uq(y), vec![um(jq), um(jw)])
                }),
            },
            Case {
                name: "slerp_shortest_with_jacobians",
                params: vec![Q, Q, S],
                ret: Q,
                by: vec![0, 1, 2],
                value: Box::new(|a| uq(g::slerp_shortest(q(&a[0]), q(&a[1]), a[2][0] as $t))),
                with: Box::new(|a| {
                    let (y, j1, j2, jl) =
                        g::slerp_shortest_with_jacobians(q(&a[0]), q(&a[1]), a[2][0] as $t);
                    (uq(y), vec![um(j1), um(j2), uv(jl)])
                }),
            },
        ]
    }};
}

#[test]
fn sv_f64_jacobians_agree_with_differences() {
    check_all(&cases!(quatspec::sv::f64, f64, true));
}

#[test]
fn vs_f64_jacobians_agree_with_differences() {
    check_all(&cases!(quatspec::vs::f64, f64, false));
}

/// f32 against f64 at the same (f32) arguments, on random unit inputs and at the singular
/// ones. The tolerance is 2^7 ε of f32 (1.5e-5) relative to 1 + |J|: each entry is a sum of a
/// few dozen rounded operations on components of magnitude at most 1, whose rounding errors
/// add (at most ~50 ε) and which the f64 reference does not share; the factor 2.5 above that
/// covers the conditioning of the angle functions on the arcs.
#[test]
fn f32_jacobians_agree_with_f64() {
    let tol = 128.0 * f32::EPSILON as f64;
    for (c32, c64) in [
        (
            cases!(quatspec::sv::f32, f32, true),
            cases!(quatspec::sv::f64, f64, true),
        ),
        (
            cases!(quatspec::vs::f32, f32, false),
            cases!(quatspec::vs::f64, f64, false),
        ),
    ] {
        let mut rng = Rng::new(0xF32);
        for (a, b) in c32.iter().zip(&c64) {
            let mut all = regimes(a, &mut rng);
            all.extend(singular(a, &mut rng));
            for (regime, args, _) in all {
                // The arguments as f32 holds them, so that both see the same inputs.
                let args: Vec<Vec<f64>> = args
                    .iter()
                    .map(|x| x.iter().map(|v| *v as f32 as f64).collect())
                    .collect();
                let (_, j32) = (a.with)(&args);
                let (_, j64) = (b.with)(&args);
                for (x, y) in j32.iter().flatten().zip(j64.iter().flatten()) {
                    let close = (x - y).abs() <= tol * (1.0 + y.abs());
                    assert!(close, "{} at {regime} {args:?}: f32 {x}, f64 {y}", a.name);
                }
            }
        }
    }
}

/// The checker rejects the Jacobians of a wrong convention: transposed, the left perturbation's
/// (R(y) J R(x)ᵀ for mul by a), and one negated.
#[test]
fn the_checker_rejects_wrong_jacobians() {
    let cases = cases!(quatspec::vs::f64, f64, false);
    let mut rng = Rng::new(5);
    for c in &cases {
        let args: Vec<Vec<f64>> = c
            .params
            .iter()
            .map(|k| match k {
                Kind::Q => rng.unit_quat(),
                Kind::V => rng.vector(),
                Kind::S => vec![0.3],
            })
            .collect();
        let (_, jacs) = (c.with)(&args);
        assert_eq!(differences(c, &args, &jacs, WIDE), Ok(()), "{}", c.name);
        let negated: Vec<Vec<f64>> = jacs
            .iter()
            .map(|j| j.iter().map(|x| -x).collect())
            .collect();
        assert!(
            differences(c, &args, &negated, WIDE).is_err(),
            "{}: negated",
            c.name
        );
        let transposed: Vec<Vec<f64>> = jacs
            .iter()
            .map(|j| {
                if j.len() == 9 {
                    (0..9).map(|i| j[(i % 3) * 3 + i / 3]).collect()
                } else {
                    j.clone()
                }
            })
            .collect();
        if transposed != jacs {
            assert!(
                differences(c, &args, &transposed, WIDE).is_err(),
                "{}: transposed",
                c.name
            );
        }
    }
    // mul's Jacobian by a in the left perturbation, R(y) R(b)ᵀ R(a)ᵀ = R(a) (for y = a b),
    // where the right one is R(b)ᵀ.
    let c = &cases[0];
    let args = vec![rng.unit_quat(), rng.unit_quat()];
    let a = quatspec::vs::f64::to_rotation_matrix([args[0][1], args[0][2], args[0][3], args[0][0]]);
    let left = vec![
        a.iter().flatten().copied().collect(),
        vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    ];
    assert!(differences(c, &args, &left, WIDE).is_err());
}
