//! Where the negations of a polynomial body go: a product p·r whose uses negate it, or
//! negate a sum of it, is computed as p·(-r) where -r is computed anyway.
//!
//! The graph's constructors pull every negation out of products and out of the left operand
//! of a difference (`-(x·y)`, `-(x + y)`), a canonical form for the proofs. The code is
//! better off with the negation on a factor that is already negated: `unit_inverse` with its
//! Jacobian -R(q) computes -x and -z for the value, and with 2·(-x) in place of 2·x its
//! off-diagonal entries 2zs - 2xy and -(2xy + 2zs) become 2zs + 2(-x)·y and 2(-x)·y - 2zs:
//! three negations fewer in all (30 operations to 27).
//!
//! The rewrites are exact in IEEE 754 arithmetic: x·(-y) = -(x·y), a - (-b) = a + b and
//! (-a) - b = -(a + b), except that a zero result may take the other sign, as the
//! constructors' own -(x - y) = y - x does. So that a changed zero cannot reach a function,
//! a quotient or a comparison, where its sign matters, only bodies formed of sums,
//! differences, products and negations are rewritten. A product is rewritten where that
//! makes the body cost fewer operations, one product at a time in the order of the graph.

use std::collections::BTreeSet;

use quatspec_core::graph::{Graph, Id, Node};

/// The body of `outputs` with its negations placed, or `None` where nothing changes (or
/// the body is not a polynomial).
pub(super) fn place(g: &Graph, outputs: &[Id]) -> Option<(Graph, Vec<Id>)> {
    let live = g.reachable(outputs);
    let nodes = || (0..g.len()).filter(|&i| live[i]).map(|i| Id(i as u32));
    let polynomial = nodes().all(|id| {
        matches!(
            g.node(id),
            Node::Const(_)
                | Node::TypeConst(_)
                | Node::Input { .. }
                | Node::Neg(_)
                | Node::Add(..)
                | Node::Sub(..)
                | Node::Mul(..)
        )
    });
    if !polynomial {
        return None;
    }
    let negated: BTreeSet<Id> = nodes()
        .filter_map(|id| match g.node(id) {
            Node::Neg(x) => Some(*x),
            _ => None,
        })
        .collect();
    let candidates: Vec<Id> = nodes()
        .filter(|&id| matches!(g.node(id), Node::Mul(p, r) if negated.contains(p) || negated.contains(r)))
        .collect();
    let mut flipped = BTreeSet::new();
    let mut best = cost(&rebuild(g, outputs, &flipped, &negated));
    for m in candidates {
        flipped.insert(m);
        let c = cost(&rebuild(g, outputs, &flipped, &negated));
        if c < best {
            best = c;
        } else {
            flipped.remove(&m);
        }
    }
    (!flipped.is_empty()).then(|| rebuild(g, outputs, &flipped, &negated))
}

/// The operations of a body: the nodes its outputs reach, less the leaves.
fn cost((g, outputs): &(Graph, Vec<Id>)) -> usize {
    let live = g.reachable(outputs);
    (0..g.len())
        .filter(|&i| live[i] && !g.node(Id(i as u32)).is_leaf())
        .count()
}

/// A value of the rebuilt body: the node, and whether the value is its negation.
type Signed = (Id, bool);

/// The body rebuilt with the products of `flipped` computed as p·(-r), r the factor of
/// `negated`, and each negation carried up to where it costs least.
fn rebuild(
    g: &Graph,
    outputs: &[Id],
    flipped: &BTreeSet<Id>,
    negated: &BTreeSet<Id>,
) -> (Graph, Vec<Id>) {
    let live = g.reachable(outputs);
    let mut n = Graph::new();
    let mut memo: Vec<Signed> = Vec::with_capacity(g.len());
    for (i, &live) in live.iter().enumerate() {
        let id = Id(i as u32);
        if !live {
            memo.push((Id(0), false));
            continue;
        }
        let v = |o: &Id| memo[o.0 as usize];
        let value = match g.node(id) {
            Node::Neg(a) => {
                let (x, s) = v(a);
                (x, !s)
            }
            Node::Add(a, b) => match (v(a), v(b)) {
                ((x, false), (y, false)) => (n.intern_as_written(Node::Add(x, y)), false),
                ((x, true), (y, false)) => (n.intern_as_written(Node::Sub(y, x)), false),
                ((x, false), (y, true)) => (n.intern_as_written(Node::Sub(x, y)), false),
                ((x, true), (y, true)) => (n.intern_as_written(Node::Add(x, y)), true),
            },
            Node::Sub(a, b) => match (v(a), v(b)) {
                ((x, false), (y, false)) => (n.intern_as_written(Node::Sub(x, y)), false),
                ((x, false), (y, true)) => (n.intern_as_written(Node::Add(x, y)), false),
                ((x, true), (y, false)) => (n.intern_as_written(Node::Add(x, y)), true),
                ((x, true), (y, true)) => (n.intern_as_written(Node::Sub(y, x)), false),
            },
            Node::Mul(a, b) if flipped.contains(&id) => {
                // -(p·r) = p·(-r), with -r the negation computed anyway.
                let (p, r) = if negated.contains(b) { (a, b) } else { (b, a) };
                let p = plain(&mut n, v(p));
                let (r, s) = v(r);
                let minus_r = plain(&mut n, (r, !s));
                (n.intern_as_written(Node::Mul(p, minus_r)), true)
            }
            Node::Mul(a, b) => {
                let ((x, sx), (y, sy)) = (v(a), v(b));
                (n.intern_as_written(Node::Mul(x, y)), sx != sy)
            }
            leaf => (n.intern_as_written(leaf.clone()), false),
        };
        memo.push(value);
    }
    let outputs = outputs
        .iter()
        .map(|o| plain(&mut n, memo[o.0 as usize]))
        .collect();
    (n, outputs)
}

/// The node of a signed value: a negation is written as one, or as the swapped difference.
fn plain(n: &mut Graph, (x, negated): Signed) -> Id {
    if !negated {
        return x;
    }
    match n.node(x).clone() {
        Node::Sub(a, b) => n.intern_as_written(Node::Sub(b, a)),
        Node::Neg(a) => a,
        _ => n.intern_as_written(Node::Neg(x)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quatspec_core::eval::eval;
    use quatspec_core::rational::Rational;

    /// (-x, 2zs - 2xy, -(2xy + 2zs)) of inputs x, y, z, s, as `unit_inverse_with_jacobian`
    /// has them, and its cost.
    fn off_diagonal() -> (Graph, Vec<Id>) {
        let mut g = Graph::new();
        let [x, y, z, s] = [0, 1, 2, 3].map(|i| g.input(0, i));
        let two = g.constant(Rational::int(2));
        let (x2, z2) = (g.mul(two, x), g.mul(two, z));
        let (xy, zs) = (g.mul(x2, y), g.mul(z2, s));
        let minus_x = g.neg(x);
        let d = g.sub(zs, xy);
        let sum = g.add(xy, zs);
        let minus_sum = g.neg(sum);
        (g, vec![minus_x, d, minus_sum])
    }

    #[test]
    fn a_product_takes_the_negation_computed_anyway() {
        let (g, outputs) = off_diagonal();
        let before = cost(&(g.clone(), outputs.clone()));
        let (h, placed) = place(&g, &outputs).expect("the body is rewritten");
        // -x, 2·x, 2·z, the two products, the difference, the sum and its negation: 8; with
        // 2·(-x) in place of 2·x, the negation of the sum goes.
        assert_eq!((before, cost(&(h.clone(), placed.clone()))), (8, 7));
        let negations = |g: &Graph, o: &[Id]| {
            let live = g.reachable(o);
            (0..g.len())
                .filter(|&i| live[i] && matches!(g.node(Id(i as u32)), Node::Neg(_)))
                .count()
        };
        assert_eq!((negations(&g, &outputs), negations(&h, &placed)), (2, 1));
        // The same values, bit for bit, on inputs whose results are not zero.
        let mut seed = 7u64;
        for _ in 0..1000 {
            let inputs = vec![(0..4)
                .map(|_| {
                    seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
                    (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
                })
                .collect::<Vec<_>>()];
            let (a, b) = (eval(&g, &outputs, &inputs), eval(&h, &placed, &inputs));
            assert_eq!(
                a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                b.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                "at {inputs:?}"
            );
        }
    }

    #[test]
    fn a_body_with_a_quotient_or_nothing_to_gain_is_left_alone() {
        let (mut g, mut outputs) = off_diagonal();
        // Without -x, no product has a negated factor to take.
        assert!(place(&g, &outputs[1..]).is_none());
        // A quotient could turn a zero's sign into an infinity's.
        let q = g.div(outputs[1], outputs[2]);
        outputs.push(q);
        assert!(place(&g, &outputs).is_none());
    }
}
