//! The layout proofs: for every generated entry, its `vs` expansion is its `sv` expansion with
//! the inputs and outputs permuted, the same expression tree, so the same function bit for bit.

use std::collections::HashMap;

use quatspec_core::expand::expand_entry;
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
        // Output k of sv holds the component that vs stores at `perm[k]`.
        let n = sv.outputs.len();
        let perm: Vec<usize> = match e.ret {
            Type::Quat => (0..4).map(|i| Layout::Vs.storage_of(i)).collect(),
            Type::Mat4 => (0..16)
                .map(|k| Layout::Vs.storage_of(k / 4) * 4 + Layout::Vs.storage_of(k % 4))
                .collect(),
            _ => (0..n).collect(),
        };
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
        out.push(Check {
            row: e.row.unwrap_or(0),
            layout: Layout::Vs,
            name: e.name.clone(),
            scalar: Scalar::Exact,
            subject: Subject::Spec,
            accuracy: false,
            claim: format!(
                "the vs expansion of {} is the sv expansion with indices permuted",
                e.name
            ),
            status: if same { Status::Proved } else { Status::Failed },
            cases: 1,
            undefined: 0,
            failures: usize::from(!same),
            max_error: 0.0,
            tolerance: 0.0,
            counterexample: None,
            holds_when: None,
            missing: Vec::new(),
        });
    }
    out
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
}
