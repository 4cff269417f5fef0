//! Guarded lane forms: the likely arm of an `unlikely` branch as a lane form whose factors may
//! be splats ([`Splat`]), values every lane computes alike, from sums of four lanes
//! ([`HSum`]).

use std::cell::RefCell;
use std::collections::BTreeMap;

use quatspec_core::graph::{Graph, Id, Node};
use quatspec_core::model::{Func, Param};
use quatspec_core::rational::Rational;

use super::{lane, merge, strip, Factor, Guard, Lane, LaneForm, Reading, Source, Tree};
use crate::plan;

/// A sum of four terms in two pairs, (a + b) + (c + d) in any order of each sum's operands,
/// where each term is a lane of one factor vector or of the product of two (`q.s * q.s`, ...,
/// or a.s * b.s, ...): the vector code forms the terms in their lanes, adds to each lane its
/// pair partner's (one shuffle), then the other pair's sum (one more), and every lane holds
/// (a + b) + (c + d), bit for bit the scalar sum (x + y = y + x exactly). Its terms' lanes and
/// each lane's partner.
pub(crate) struct HSum {
    pub(crate) terms: Tree,
    pub(crate) partner: [u16; 4],
}

fn hsum(r: Reading, id: Id) -> Option<HSum> {
    let g = r.g;
    let Node::Add(left, right) = g.node(r.resolve(id)) else {
        return None;
    };
    let halves = [r.resolve(*left), r.resolve(*right)].map(|h| match g.node(h) {
        Node::Add(a, b) => Some([*a, *b]),
        _ => None,
    });
    let [Some([a, b]), Some([c, d])] = halves else {
        return None;
    };
    let plain = Reading { splats: None, ..r };
    // Each term in the lane of its factor from the first parameter it reads (the lowest
    // storage index where both are from one parameter): a dot product's terms need no shuffle.
    let mut at: [Option<Lane>; 4] = [None, None, None, None];
    let mut lane_of = [0u16; 4];
    for (t, &term) in [a, b, c, d].iter().enumerate() {
        let l = lane(plain, r.resolve(term), 7)?;
        let (inner, _) = strip(&l);
        let k = match inner {
            Lane::Mul(Factor::Param(p, i), Factor::Param(q, j)) => match p.cmp(q) {
                std::cmp::Ordering::Less => *i,
                std::cmp::Ordering::Greater => *j,
                std::cmp::Ordering::Equal => (*i).min(*j),
            },
            Lane::Value(Factor::Param(_, i)) => *i,
            _ => return None,
        };
        if at[k as usize].is_some() {
            return None;
        }
        lane_of[t] = k;
        at[k as usize] = Some(l);
    }
    let [Some(l0), Some(l1), Some(l2), Some(l3)] = &at else {
        return None;
    };
    let terms = merge([l0, l1, l2, l3])?;
    let mut partner = [0u16; 4];
    for (x, y) in [(0, 1), (2, 3)] {
        partner[lane_of[x] as usize] = lane_of[y];
        partner[lane_of[y] as usize] = lane_of[x];
    }
    Some(HSum { terms, partner })
}

/// A splat: a value the vector code computes in all four lanes, from a sum of four lanes
/// ([`HSum`]), constants (exact in f32), and the square roots, sums, differences, products,
/// quotients and negations of splats: the same IEEE 754 operations in every lane as the scalar
/// code's, so the same bits. Each node of its computation with the node of the graph it is.
pub(crate) enum Splat {
    Sum(Id, HSum),
    Const(Id, f32),
    Sqrt(Id, Box<Splat>),
    Neg(Id, Box<Splat>),
    Bin(Id, Op, Box<Splat>, Box<Splat>),
}

/// An operation of two splats.
#[derive(Clone, Copy)]
pub(crate) enum Op {
    Add,
    Sub,
    Mul,
    Div,
}

impl Splat {
    pub(crate) fn id(&self) -> Id {
        match self {
            Splat::Sum(id, _)
            | Splat::Const(id, _)
            | Splat::Sqrt(id, _)
            | Splat::Neg(id, _)
            | Splat::Bin(id, ..) => *id,
        }
    }

    /// The sums of four lanes in the splat, in the order first met, each once.
    pub(crate) fn sums<'s>(&'s self, out: &mut Vec<&'s Splat>) {
        match self {
            Splat::Sum(id, _) => {
                if !out.iter().any(|s| s.id() == *id) {
                    out.push(self);
                }
            }
            Splat::Const(..) => {}
            Splat::Sqrt(_, a) | Splat::Neg(_, a) => a.sums(out),
            Splat::Bin(_, _, a, b) => {
                a.sums(out);
                b.sums(out);
            }
        }
    }
}

/// The splat computation of `id`, if it is one ([`Splat`]).
pub(super) fn splat_of(r: Reading, id: Id, depth: usize) -> Option<Splat> {
    if depth > 8 {
        return None;
    }
    let id = r.resolve(id);
    if let Some(h) = hsum(r, id) {
        return Some(Splat::Sum(id, h));
    }
    let sub = |a: Id| splat_of(r, a, depth + 1).map(Box::new);
    Some(match r.g.node(id) {
        Node::Const(c) => Splat::Const(id, splat_constant(*c)?),
        Node::Call(Func::Sqrt, args) if args.len() == 1 => Splat::Sqrt(id, sub(args[0])?),
        Node::Neg(a) => Splat::Neg(id, sub(*a)?),
        Node::Add(a, b) => Splat::Bin(id, Op::Add, sub(*a)?, sub(*b)?),
        Node::Sub(a, b) => Splat::Bin(id, Op::Sub, sub(*a)?, sub(*b)?),
        Node::Mul(a, b) => Splat::Bin(id, Op::Mul, sub(*a)?, sub(*b)?),
        Node::Div(a, b) => Splat::Bin(id, Op::Div, sub(*a)?, sub(*b)?),
        _ => return None,
    })
}

/// A constant that f32 holds exactly (n / 2^k with |n| ≤ 2^24, k ≤ 100, well inside f32's
/// normal range), as its value.
fn splat_constant(r: Rational) -> Option<f32> {
    let (n, d) = (r.num(), r.den());
    let exact =
        n.unsigned_abs() <= 1 << 24 && d > 0 && d.count_ones() == 1 && d.trailing_zeros() <= 100;
    exact.then(|| n as f32 / d as f32)
}

/// The guarded lane form of `outputs`: the values of one `unlikely` branch, whose likely arm
/// is a lane form of parameters and splats ([`Splat`]), with quotients among its leaves
/// (normalize's in-range arm, q / ‖q‖). The condition and the rare arm are scalar code; the
/// sums of four lanes that the condition reads are computed as splats before it, and read
/// from lane 0.
pub(super) fn guarded(
    g: &Graph,
    outputs: &[Id],
    params: &[Param],
    res: &plan::Resolver,
) -> Option<LaneForm> {
    let outs: Vec<Id> = outputs.iter().map(|&o| res.resolve(o)).collect();
    let Node::Proj(b, _) = g.node(outs[0]) else {
        return None;
    };
    let Node::Branch {
        cond,
        then,
        els,
        cold: true,
    } = g.node(*b)
    else {
        return None;
    };
    let mut arms = (Vec::new(), Vec::new());
    for &o in &outs {
        match g.node(o) {
            Node::Proj(b2, i) if b2 == b => {
                arms.0.push(then[*i as usize]);
                arms.1.push(els[*i as usize]);
            }
            _ => return None,
        }
    }
    let found = RefCell::new(BTreeMap::new());
    let reading = Reading {
        g,
        params,
        res,
        splats: Some(&found),
    };
    let lanes: Vec<Lane> = arms
        .1
        .iter()
        .map(|&o| lane(reading, o, 0))
        .collect::<Option<_>>()?;
    let tree = merge([&lanes[0], &lanes[1], &lanes[2], &lanes[3]])?;
    let mut computed = false;
    tree.vectors(&mut |v| computed |= matches!(v.0, Source::Computed(_)));
    if computed || !tree.has_product() {
        return None;
    }
    Some(LaneForm {
        tree,
        care: [true; 4],
        stages: Vec::new(),
        splats: found.into_inner(),
        guard: Some(Guard {
            cond: *cond,
            then: arms.0,
        }),
    })
}
