//! `jacobian(e, p)` against central differences on the manifold, for every public entry of the
//! project's spec and each of its Scalar, Vec3 and Quat parameters, in both layouts; and the
//! checker against wrong Jacobians.

use quatspec_core::eval::eval;
use quatspec_core::expand::expand_body;
use quatspec_core::{parse_spec, EntryKind, Layout, Spec, Type, SPEC_SOURCE};

/// A small deterministic generator (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn sym(&mut self) -> f64 {
        2.0 * self.next() - 1.0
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

/// exp(phi/2): the rotation by |phi| about phi.
fn exp_half(phi: [f64; 3]) -> Q {
    let n = (phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]).sqrt();
    if n == 0.0 {
        return [1.0, 0.0, 0.0, 0.0];
    }
    let k = (n / 2.0).sin() / n;
    [(n / 2.0).cos(), k * phi[0], k * phi[1], k * phi[2]]
}

/// The rotation vector of a unit quaternion near the identity (|angle| < π).
fn log_twice(q: Q) -> [f64; 3] {
    let n = (q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    if n == 0.0 {
        return [0.0; 3];
    }
    let k = 2.0 * n.atan2(q[0]) / n;
    [k * q[1], k * q[2], k * q[3]]
}

fn conj(q: Q) -> Q {
    [q[0], -q[1], -q[2], -q[3]]
}

/// How a value of a type is stored, moved and compared, in mathematical order.
fn dims(t: Type) -> usize {
    if t == Type::Scalar {
        1
    } else {
        3
    }
}

/// Storage of a quaternion in mathematical order for `layout`.
fn store(layout: Layout, q: Q) -> Vec<f64> {
    let mut out = vec![0.0; 4];
    for (c, x) in q.iter().enumerate() {
        out[layout.storage_of(c)] = *x;
    }
    out
}

fn load(layout: Layout, s: &[f64]) -> Q {
    [0, 1, 2, 3].map(|c| s[layout.storage_of(c)])
}

/// `x ⊕ δ` for a parameter of type `t` in storage order.
fn plus(layout: Layout, t: Type, x: &[f64], d: &[f64]) -> Vec<f64> {
    match t {
        Type::Quat => store(layout, qmul(load(layout, x), exp_half([d[0], d[1], d[2]]))),
        _ => x.iter().zip(d).map(|(a, b)| a + b).collect(),
    }
}

/// `y' ⊖ y` for a result of type `t` in storage order.
fn minus(layout: Layout, t: Type, y1: &[f64], y: &[f64]) -> Vec<f64> {
    match t {
        Type::Quat => log_twice(qmul(conj(load(layout, y)), load(layout, y1))).to_vec(),
        _ => y1.iter().zip(y).map(|(a, b)| a - b).collect(),
    }
}

/// Step and tolerance of the central differences. The step h = 1e-5 is near ε^(1/3), where the
/// truncation error h²/6 |f'''| and the rounding error ~ε |f| / h are alike: for the entries'
/// unit and O(1) arguments, |f'''| below 10 and |f| below 10 give 2e-10 and 2e-10. The
/// tolerance 1e-7 (relative to 1 + |J|) leaves a factor of 250; a wrong Jacobian misses by
/// O(1).
const H: f64 = 1e-5;
const TOL: f64 = 1e-7;

/// The Jacobian `jac` (row-major, rows for the result's coordinates) of `f` with respect to
/// parameter `p` at `args`, checked against central differences; `Err` names the worst entry.
#[allow(clippy::too_many_arguments)]
fn check(
    layout: Layout,
    f: &dyn Fn(&[Vec<f64>]) -> Vec<f64>,
    ret: Type,
    params: &[Type],
    p: usize,
    args: &[Vec<f64>],
    jac: &[f64],
) -> Result<(), String> {
    let y = f(args);
    let (rows, cols) = (dims(ret), dims(params[p]));
    assert_eq!(jac.len(), rows * cols);
    for k in 0..cols {
        let step = |sign: f64| {
            let mut d = vec![0.0; cols];
            d[k] = sign * H;
            let mut a = args.to_vec();
            a[p] = plus(layout, params[p], &args[p], &d);
            minus(layout, ret, &f(&a), &y)
        };
        let (fwd, back) = (step(1.0), step(-1.0));
        for i in 0..rows {
            let fd = (fwd[i] - back[i]) / (2.0 * H);
            let j = jac[i * cols + k];
            // Written so that a NaN on either side fails.
            let close = (j - fd).abs() <= TOL * (1.0 + j.abs());
            if !close {
                return Err(format!("entry ({i}, {k}): jacobian {j}, differences {fd}"));
            }
        }
    }
    Ok(())
}

fn arg(layout: Layout, t: Type, rng: &mut Rng) -> Vec<f64> {
    match t {
        Type::Quat => {
            let q = [rng.sym(), rng.sym(), rng.sym(), rng.sym()];
            let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            store(layout, q.map(|x| x / n))
        }
        Type::Vec3 => vec![rng.sym(), rng.sym(), rng.sym()],
        _ => vec![rng.next()],
    }
}

fn differentiable(t: Type) -> bool {
    matches!(t, Type::Scalar | Type::Vec3 | Type::Quat)
}

/// The project's spec with an entry `jacobian(name(..), p)` for every public entry and
/// parameter that can be differentiated: (entry index, public entry index, parameter).
fn spec_with_jacobians() -> (Spec, Vec<(String, String, usize)>) {
    let spec = parse_spec("quaternions.qspec", SPEC_SOURCE).unwrap_or_else(|e| panic!("{e}"));
    let mut text = SPEC_SOURCE.to_string();
    let mut made = Vec::new();
    for e in &spec.entries {
        if e.kind != EntryKind::Public
            || !differentiable(e.ret)
            || !e.params.iter().all(|p| differentiable(p.ty))
        {
            continue;
        }
        let params: Vec<String> = e
            .params
            .iter()
            .map(|p| format!("{}: {}", p.name, p.ty.name()))
            .collect();
        let names: Vec<&str> = e.params.iter().map(|p| p.name.as_str()).collect();
        for (k, p) in e.params.iter().enumerate() {
            let ty = match (dims(e.ret), dims(p.ty)) {
                (3, 3) => "Mat3",
                (3, 1) => "Vec3",
                (1, 3) => "Row3",
                _ => "Scalar",
            };
            if ty == "Row3" {
                continue;
            }
            let j = format!("jacobian_of_{}_{}", e.name, p.name);
            text.push_str(&format!(
                "\nfn {j}({}) -> {ty} {{ jacobian({}({}), {}) }}\n",
                params.join(", "),
                e.name,
                names.join(", "),
                p.name
            ));
            made.push((j, e.name.clone(), k));
        }
    }
    let spec = parse_spec("with_jacobians.qspec", &text).unwrap_or_else(|e| panic!("{e}"));
    (spec, made)
}

/// The results that the right perturbation applies to: unit quaternions, vectors, scalars.
fn unit_result(layout: Layout, ret: Type, y: &[f64]) -> bool {
    ret != Type::Quat || {
        let q = load(layout, y);
        (q.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12
    }
}

#[test]
fn every_jacobian_agrees_with_central_differences_on_the_manifold() {
    let (spec, made) = spec_with_jacobians();
    let mut checked = Vec::new();
    let mut at_minus_one = Vec::new();
    for layout in Layout::ALL {
        for (j, name, p) in &made {
            let e = spec.entry(name).unwrap();
            let fx = expand_body(&spec, spec.effective(spec.index_of(name).unwrap()), layout);
            let jx = expand_body(&spec, spec.index_of(j).unwrap(), layout);
            let f = |a: &[Vec<f64>]| eval(&fx.graph, &fx.outputs, a);
            let types: Vec<Type> = e.params.iter().map(|p| p.ty).collect();
            let mut rng = Rng(7 + *p as u64);
            let mut points = 0;
            for k in 0..40 {
                let mut args: Vec<Vec<f64>> =
                    types.iter().map(|t| arg(layout, *t, &mut rng)).collect();
                // The identity and its negation first, where arms for v = 0 are taken.
                if k < 2 {
                    let one = if k == 0 { 1.0 } else { -1.0 };
                    for (a, t) in args.iter_mut().zip(&types) {
                        if *t == Type::Quat {
                            *a = store(layout, [one, 0.0, 0.0, 0.0]);
                        }
                    }
                }
                let y = f(&args);
                if !y.iter().all(|x| x.is_finite()) || !unit_result(layout, e.ret, &y) {
                    continue;
                }
                let jac = eval(&jx.graph, &jx.outputs, &args);
                // At the identity the derived Jacobians of the forms that divide by ‖v‖ (pow's
                // direction, slerp's acos) are 0/0: the generated functions take closed forms
                // there. A finite one must be right.
                if k < 2 && !jac.iter().all(|x| x.is_finite()) {
                    continue;
                }
                check(layout, &f, e.ret, &types, *p, &args, &jac)
                    .unwrap_or_else(|m| panic!("{j} ({layout:?}) at {args:?}: {m}"));
                points += 1;
                if k == 1 {
                    at_minus_one.push(j.clone());
                }
            }
            if points > 0 {
                checked.push(j.clone());
            }
        }
    }
    // Each of these is checked in both layouts; the rest have results off the manifold.
    for j in [
        "jacobian_of_mul_a",
        "jacobian_of_mul_b",
        "jacobian_of_rotate_q",
        "jacobian_of_rotate_p",
        "jacobian_of_rotate_inverse_q",
        "jacobian_of_unit_inverse_q",
        "jacobian_of_from_rotation_vector_phi",
        "jacobian_of_to_rotation_vector_q",
        "jacobian_of_step_q",
        "jacobian_of_step_omega",
        "jacobian_of_slerp_shortest_q1",
        "jacobian_of_slerp_shortest_q2",
        "jacobian_of_slerp_shortest_lambda",
    ] {
        assert_eq!(
            checked.iter().filter(|c| *c == j).count(),
            2,
            "{j} was not checked in both layouts"
        );
    }
    // The arm of to_rotation_vector at v = 0 is differentiated too: at q = -1 it is +1.
    for j in [
        "jacobian_of_to_rotation_vector_q",
        "jacobian_of_mul_a",
        "jacobian_of_rotate_q",
    ] {
        assert!(at_minus_one.contains(&j.to_string()), "{j} at -1");
    }
    println!("checked {} jacobians: {checked:?}", checked.len());
}

/// The checker rejects a transposed and a negated Jacobian of `mul` with respect to `a`
/// (R(b)ᵀ, where R(b) and -R(b)ᵀ are wrong).
#[test]
fn the_checker_rejects_wrong_jacobians() {
    let (spec, _) = spec_with_jacobians();
    let layout = Layout::Vs;
    let fx = expand_body(&spec, spec.effective(spec.index_of("mul").unwrap()), layout);
    let jx = expand_body(&spec, spec.index_of("jacobian_of_mul_a").unwrap(), layout);
    let f = |a: &[Vec<f64>]| eval(&fx.graph, &fx.outputs, a);
    let mut rng = Rng(3);
    let types = [Type::Quat, Type::Quat];
    let args: Vec<Vec<f64>> = types.iter().map(|t| arg(layout, *t, &mut rng)).collect();
    let jac = eval(&jx.graph, &jx.outputs, &args);
    assert_eq!(
        check(layout, &f, Type::Quat, &types, 0, &args, &jac),
        Ok(())
    );
    let transposed: Vec<f64> = (0..9).map(|i| jac[(i % 3) * 3 + i / 3]).collect();
    let negated: Vec<f64> = jac.iter().map(|x| -x).collect();
    for wrong in [transposed, negated] {
        assert!(check(layout, &f, Type::Quat, &types, 0, &args, &wrong).is_err());
    }
}
