//! The numeric examples of the conventions: spec entries evaluated on chosen inputs (the basis
//! products of `mul`, a quarter turn by `rotate` and `to_rotation_matrix`, and the Jacobians of
//! `rotate` there).

use quatspec_core::eval::eval;
use quatspec_core::expand::{expand_entry, expand_with_jacobians};
use quatspec_core::layout::Layout;
use quatspec_core::model::{Spec, Type};

use super::markdown::{eqs, m};

/// The names of the basis quaternions, by component.
const COMPONENTS_BASIS: [&str; 4] = ["1", "i", "j", "k"];

/// Evaluates entry `name` in `sv` storage on `inputs` (f64), if the spec has it.
/// Only entries with the project's signature: a parameter takes as many values as its type has
/// components, and the result is of type `ret`.
fn run(spec: &Spec, name: &str, ret: Type, inputs: &[Vec<f64>]) -> Option<Vec<f64>> {
    let i = spec.index_of(name)?;
    let e = &spec.entries[i];
    let fits = e.ret == ret
        && e.params.len() == inputs.len()
        && e.params
            .iter()
            .zip(inputs)
            .all(|(p, x)| p.ty.components() == x.len() && p.ty != Type::Bool);
    if !fits {
        return None;
    }
    let x = expand_entry(spec, i, Layout::Sv);
    Some(eval(&x.graph, &x.outputs, inputs))
}

/// A number for the text, rounded: `0`, `-1`, `0.707107`.
fn short(x: f64) -> String {
    if (x - x.round()).abs() < 1e-9 {
        let r = x.round();
        if r == 0.0 {
            "0".into()
        } else {
            format!("{r}")
        }
    } else {
        format!("{x:.6}")
    }
}

fn column(xs: &[f64]) -> String {
    let parts: Vec<String> = xs.iter().map(|x| short(*x)).collect();
    format!(
        "\\begin{{pmatrix}} {} \\end{{pmatrix}}",
        parts.join(" \\\\ ")
    )
}

/// A quaternion of the text as `i`, `-k`, `1`, .. when it is a signed unit.
fn basis_name(q: &[f64]) -> String {
    let names = ["1", "i", "j", "k"];
    for (c, n) in names.iter().enumerate() {
        let rest_zero = (0..4).all(|d| d == c || q[d].abs() < 1e-12);
        if rest_zero && (q[c] - 1.0).abs() < 1e-12 {
            return n.to_string();
        }
        if rest_zero && (q[c] + 1.0).abs() < 1e-12 {
            return format!("-{n}");
        }
    }
    column(q)
}

/// The quarter turn about `z` of the examples, `(cos(π/4), 0, 0, sin(π/4))` in `sv` order.
fn quarter_turn() -> Vec<f64> {
    let half = std::f64::consts::FRAC_PI_4;
    vec![half.cos(), 0.0, 0.0, half.sin()]
}

/// The sentence with the spec's `mul` of basis quaternions (`i ⊗ j = k`, ..), if it has one.
pub(super) fn basis_products(spec: &Spec) -> Option<String> {
    let unit = |c: usize| {
        let mut q = vec![0.0; 4];
        q[c] = 1.0;
        q
    };
    let pairs = [(1, 2), (2, 3), (3, 1), (2, 1), (1, 1)];
    let mut products = Vec::new();
    for (a, b) in pairs {
        if let Some(p) = run(spec, "mul", Type::Quat, &[unit(a), unit(b)]) {
            products.push(format!(
                "{} \\otimes {} = {}",
                COMPONENTS_BASIS[a],
                COMPONENTS_BASIS[b],
                basis_name(&p)
            ));
        }
    }
    (!products.is_empty()).then(|| {
        format!(
            " Evaluated from the spec's `mul` on the basis: {}.",
            eqs(&products)
        )
    })
}

/// The sentence with the spec's `rotate` of the x axis by the quarter turn about `z`.
pub(super) fn quarter_turn_rotation(spec: &Spec) -> Option<String> {
    let quarter = quarter_turn();
    let p = run(
        spec,
        "rotate",
        Type::Vec3,
        &[quarter.clone(), vec![1.0, 0.0, 0.0]],
    )?;
    Some(format!(
        " Evaluated from the spec: a quarter turn about `z`, {} (`sv` order), maps {} to {}.",
        m(&format!("q = {}", column(&quarter))),
        m(&column(&[1.0, 0.0, 0.0])),
        m(&column(&p))
    ))
}

/// The sentence with the spec's `to_rotation_matrix` of the quarter turn about `z`.
pub(super) fn quarter_turn_matrix(spec: &Spec) -> Option<String> {
    let r = run(spec, "to_rotation_matrix", Type::Mat3, &[quarter_turn()])?;
    Some(format!(
        " Evaluated from the spec: the quarter turn about `z` above has {}.",
        m(&format!("\\mathbf{{R}}(q) = {}", matrix(&r)))
    ))
}

/// A 3x3 matrix, row-major `xs`, as a LaTeX `bmatrix`.
fn matrix(xs: &[f64]) -> String {
    let rows: Vec<String> = xs
        .chunks(3)
        .map(|row| {
            row.iter()
                .map(|x| short(*x))
                .collect::<Vec<_>>()
                .join(" & ")
        })
        .collect();
    format!(
        "\\begin{{bmatrix}} {} \\end{{bmatrix}}",
        rows.join(" \\\\ ")
    )
}

/// The worked example of the Jacobians: `rotate_with_jacobians` of the x axis by the quarter
/// turn about `z`, and the first-order check of its Jacobian by `q` with δ = 10⁻³ about `z`,
/// where `q ⊕ δ = mul(q, from_rotation_vector(δ))`: all evaluated from the spec.
pub(super) fn rotate_jacobians(spec: &Spec) -> Option<String> {
    let i = spec.index_of("rotate")?;
    let e = &spec.entries[i];
    if e.jacobians != [0, 1] || e.params.iter().map(|p| p.ty).ne([Type::Quat, Type::Vec3]) {
        return None;
    }
    let q = quarter_turn();
    let p = vec![1.0, 0.0, 0.0];
    let (x, _) = expand_with_jacobians(spec, i, Layout::Sv);
    let out = eval(&x.graph, &x.outputs, &[q.clone(), p.clone()]);
    let (y, jq, jp) = (&out[0..3], &out[3..12], &out[12..21]);
    let d = [0.0, 0.0, 1e-3];
    let step = run(spec, "from_rotation_vector", Type::Quat, &[d.to_vec()])?;
    let moved = run(spec, "mul", Type::Quat, &[q.clone(), step])?;
    let y1 = run(spec, "rotate", Type::Vec3, &[moved, p.clone()])?;
    let diff: Vec<f64> = y1.iter().zip(y).map(|(a, b)| a - b).collect();
    let jd: Vec<f64> = (0..3)
        .map(|r| (0..3).map(|c| jq[3 * r + c] * d[c]).sum())
        .collect();
    let exact = |xs: &[f64]| {
        let parts: Vec<String> = xs.iter().map(|x| format!("{x:.9}")).collect();
        format!(
            "\\begin{{pmatrix}} {} \\end{{pmatrix}}",
            parts.join(" \\\\ ")
        )
    };
    Some(format!(
        "Evaluated from the spec: `rotate_with_jacobians(q, p)` for the quarter turn {} and {} \
         (`sv` order) gives {}, {} and {}. Moving q by δ = (0, 0, 10⁻³), a further thousandth of \
         a radian about `z`, moves the result by {}, and the Jacobian predicts {}: they agree to \
         first order, the difference being of order ‖δ‖².",
        m(&format!("q = {}", column(&q))),
        m(&format!("\\mathbf{{p}} = {}", column(&p))),
        m(&format!("\\mathbf{{y}} = {}", column(y))),
        m(&format!("\\mathbf{{J}}_q = {}", matrix(jq))),
        m(&format!("\\mathbf{{J}}_p = {}", matrix(jp))),
        m(&format!(
            "\\mathbf{{y}}(q \\oplus \\delta) - \\mathbf{{y}} = {}",
            exact(&diff)
        )),
        m(&format!("\\mathbf{{J}}_q \\delta = {}", exact(&jd))),
    ))
}
