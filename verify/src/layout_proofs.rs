//! The layout proofs: for every generated entry, its `vs` expansion is its `sv` expansion with
//! the inputs and outputs permuted, the same expression tree, so the same function bit for bit.

use std::collections::HashMap;

use quatspec_core::check::jacobians_name;
use quatspec_core::expand::{expand_entry, expand_with_jacobians, Expanded};
use quatspec_core::graph::{Graph, Id, Node};
use quatspec_core::model::EntryKind;
use quatspec_core::{Layout, Spec, Type};

use crate::cases::param_kinds;
use crate::{Check, Scalar, Status, Subject};

/// Proves, for every generated entry, that its `vs` expansion is its `sv` expansion with inputs
/// and outputs permuted: the same expression tree, so the same function bit for bit.
pub fn layout_proofs(spec: &Spec) -> Vec<Check> {
    let mut out = Vec::new();
    for (idx, e) in spec.entries.iter().enumerate() {
        if !matches!(e.kind, EntryKind::Public | EntryKind::Literal) {
            continue;
        }
        let sv = expand_entry(spec, idx, Layout::Sv);
        let vs = expand_entry(spec, idx, Layout::Vs);
        let perm = storage_perm(e.ret, sv.outputs.len());
        out.push(proof(spec, idx, &e.name, &sv, &vs, &perm));
        // The function with Jacobians: the value permuted as above, the Jacobians (in the
        // coordinates of rotation vectors, vectors and scalars) in place.
        if !e.jacobians.is_empty() {
            let (sv, types) = expand_with_jacobians(spec, idx, Layout::Sv);
            let (vs, _) = expand_with_jacobians(spec, idx, Layout::Vs);
            let mut perm = storage_perm(e.ret, e.ret.components());
            for t in &types[1..] {
                let at = perm.len();
                perm.extend(at..at + t.components());
            }
            let name = jacobians_name(&e.name, e.jacobians.len());
            out.push(proof(spec, idx, &name, &sv, &vs, &perm));
        }
    }
    out
}

/// For a result of type `ty` with `n` components: output k of sv holds the component that vs
/// stores at `perm[k]`.
fn storage_perm(ty: Type, n: usize) -> Vec<usize> {
    match ty {
        Type::Quat => (0..4).map(|i| Layout::Vs.storage_of(i)).collect(),
        Type::Mat4 => (0..16)
            .map(|k| Layout::Vs.storage_of(k / 4) * 4 + Layout::Vs.storage_of(k % 4))
            .collect(),
        _ => (0..n).collect(),
    }
}

/// The check that `vs`, the expansion of function `name` of entry `idx`, is `sv` with inputs
/// matched and outputs permuted by `perm`.
fn proof(
    spec: &Spec,
    idx: usize,
    name: &str,
    sv: &Expanded,
    vs: &Expanded,
    perm: &[usize],
) -> Check {
    let e = &spec.entries[idx];
    let n = sv.outputs.len();
    let params = param_kinds(e);
    let mut memo = HashMap::new();
    let same = n == vs.outputs.len()
        && (0..n).all(|k| {
            same_up_to_layout(
                &sv.graph,
                sv.outputs[k],
                &vs.graph,
                vs.outputs[perm[k]],
                &params,
                &mut memo,
            )
        });
    Check {
        row: e.row.unwrap_or(0),
        layout: Layout::Vs,
        name: name.to_string(),
        scalar: Scalar::Exact,
        subject: Subject::Spec,
        accuracy: false,
        claim: format!("the vs expansion of {name} is the sv expansion with indices permuted"),
        status: if same { Status::Proved } else { Status::Failed },
        cases: 1,
        undefined: 0,
        failures: usize::from(!same),
        max_error: 0.0,
        tolerance: 0.0,
        counterexample: None,
        holds_when: None,
        missing: Vec::new(),
    }
}

/// Whether two nodes of the `sv` and `vs` expansions are the same expression once inputs are
/// matched component for component.
fn same_up_to_layout(
    a: &Graph,
    x: Id,
    b: &Graph,
    y: Id,
    params: &[(Type, bool)],
    memo: &mut HashMap<(Id, Id), bool>,
) -> bool {
    if let Some(&r) = memo.get(&(x, y)) {
        return r;
    }
    // The mathematical component of a storage index, per layout.
    let component = |layout: Layout, ty: Type, index: u16| -> usize {
        let i = index as usize;
        match ty {
            Type::Quat => layout.component_at(i),
            Type::Mat4 => layout.component_at(i / 4) * 4 + layout.component_at(i % 4),
            _ => i,
        }
    };
    let r = match (a.node(x), b.node(y)) {
        (Node::Input { param: p, index: i }, Node::Input { param: q, index: j }) => {
            p == q && {
                let ty = params[*p as usize].0;
                component(Layout::Sv, ty, *i) == component(Layout::Vs, ty, *j)
            }
        }
        (
            Node::Branch {
                cond: c1,
                then: t1,
                els: e1,
                cold: k1,
            },
            Node::Branch {
                cond: c2,
                then: t2,
                els: e2,
                cold: k2,
            },
        ) => {
            k1 == k2
                && t1.len() == t2.len()
                && e1.len() == e2.len()
                && same_up_to_layout(a, *c1, b, *c2, params, memo)
                && t1
                    .iter()
                    .zip(t2)
                    .all(|(p, q)| same_up_to_layout(a, *p, b, *q, params, memo))
                && e1
                    .iter()
                    .zip(e2)
                    .all(|(p, q)| same_up_to_layout(a, *p, b, *q, params, memo))
        }
        (Node::Proj(p, i), Node::Proj(q, j)) => {
            i == j && same_up_to_layout(a, *p, b, *q, params, memo)
        }
        (n, m) => {
            std::mem::discriminant(n) == std::mem::discriminant(m)
                && match (n, m) {
                    (Node::Const(r), Node::Const(s)) => r == s,
                    (Node::TypeConst(r), Node::TypeConst(s)) => r == s,
                    (Node::BoolConst(r), Node::BoolConst(s)) => r == s,
                    (Node::Cmp(o, ..), Node::Cmp(p, ..)) => o == p,
                    (Node::Call(f, _), Node::Call(g, _)) => f == g,
                    // Nothing but their operands, compared below.
                    (
                        Node::Neg(_)
                        | Node::Add(..)
                        | Node::Sub(..)
                        | Node::Mul(..)
                        | Node::Div(..)
                        | Node::And(..)
                        | Node::Or(..)
                        | Node::Not(_)
                        | Node::IsFinite(_),
                        _,
                    ) => true,
                    _ => false,
                }
                && {
                    let (oa, ob) = (n.eager_operands(), m.eager_operands());
                    oa.len() == ob.len()
                        && oa
                            .iter()
                            .zip(&ob)
                            .all(|(p, q)| same_up_to_layout(a, *p, b, *q, params, memo))
                }
        }
    };
    memo.insert((x, y), r);
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use quatspec_core::model::TypeConst;

    /// Two expansions that differ only in a constant of the scalar type or a boolean constant
    /// are not the same expression.
    #[test]
    fn layout_comparison_tells_constants_apart() {
        let params = [(Type::Scalar, false)];
        let build = |c: TypeConst, flag: bool| {
            let mut g = Graph::new();
            let x = g.input(0, 0);
            let k = g.type_const(c);
            let sum = g.add(x, k);
            let cond = g.bool_const(flag);
            let one = g.int(1);
            let out = g.branch(cond, vec![sum], vec![one]);
            (g, out[0])
        };
        let same = |a: &(Graph, Id), b: &(Graph, Id)| {
            same_up_to_layout(&a.0, a.1, &b.0, b.1, &params, &mut Default::default())
        };
        let eps = build(TypeConst::Eps, true);
        assert!(same(&eps, &build(TypeConst::Eps, true)));
        assert!(!same(&eps, &build(TypeConst::MinPositive, true)));
        assert!(!same(&eps, &build(TypeConst::Eps, false)));
    }

    /// The proof of `mul_with_jacobians` holds with its value permuted and its Jacobians in
    /// place, and fails with a Jacobian transposed.
    #[test]
    fn the_jacobians_are_proved_in_place() {
        let spec = quatspec_core::project_spec().unwrap_or_else(|e| panic!("{e}"));
        let idx = spec.index_of("mul").unwrap_or_else(|| panic!("no mul"));
        let (sv, _) = expand_with_jacobians(&spec, idx, Layout::Sv);
        let (vs, _) = expand_with_jacobians(&spec, idx, Layout::Vs);
        let mut perm = storage_perm(Type::Quat, 4);
        perm.extend(4..22);
        let check = proof(&spec, idx, "mul_with_jacobians", &sv, &vs, &perm);
        assert_eq!(check.status, Status::Proved);
        // ∂/∂a (outputs 4..13) transposed.
        let mut wrong = perm.clone();
        for k in 0..9 {
            wrong[4 + k] = 4 + (k % 3) * 3 + k / 3;
        }
        let check = proof(&spec, idx, "mul_with_jacobians", &sv, &vs, &wrong);
        assert_eq!(check.status, Status::Failed);
    }
}
