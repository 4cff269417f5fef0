//! Lane forms: four results computed four lanes at a time (SSE2), when they are one tree.
//!
//! A function whose four results (a quaternion, in storage order; or the three of a 3-vector,
//! lane 3 then free: it takes whatever tree the others have, and nothing reads it) are the same
//! tree of sums, differences and negations, whose leaves at each place are, in every lane, a
//! product of two factors (or one factor) drawn from one source each, is a *lane form*: each
//! leaf place is one vector product of two shuffled source vectors, and each node one vector
//! sum or difference. A source is a quaternion parameter (lane k of it is storage index k), a
//! 3-vector parameter (lane k its component k, lane 3 its z again), or values computed first
//! (at most four, placed in the lanes that need the fewest shuffles): by the scalar code, or,
//! where they are a lane form themselves, by its vector code, a *stage* ([`Stage`]). `rotate`
//! takes two stages: v + v in lanes, then t = (v + v) × p from them, then p + s t + v × t.
//!
//! The Hamilton product is a lane form: scalar code compiled from its four sums needs nine to
//! eleven shuffles, since where one lane subtracts while another adds the compiler blends both
//! results (SSE2 has no `addsubps`); the lane form needs one shuffle per factor vector (seven)
//! and flips signs with `xorps` (or, in a form of parameters only, a product by ±1, which
//! leaves the shuffle port to the shuffles). `step`'s increment (-a, v) ⊗ q is one over a
//! computed source.
//!
//! The lane form computes what the scalar code computes, bit for bit: the same products of the
//! same operands (a product's operands may swap: `x * y = y * x`), summed in the same tree, and
//! where lanes differ in a node's operation, `x - y` is computed as `x + (-y)` (the definition
//! of subtraction in IEEE 754) or `x + y` as `x - (-y)`, the negation by flipping the sign bit.
//! Negations in the tree become sign flips of the lanes they apply to. (NaN results may differ
//! in their sign bit, which nothing defines.)
//!
//! A *guarded* form is the likely arm of an `unlikely` branch (normalize's in-range arm): its
//! leaves may also be quotients, and its factors *splats*, values that every lane computes
//! alike from sums of four lanes in two pairs, constants, square roots and arithmetic
//! ([`Splat`]). A sum of four lanes takes two shuffles: each lane adds its pair partner's
//! term, then the other pair's sum, so that every lane holds (a + b) + (c + d), the scalar
//! code's sum with the operands of each sum perhaps swapped. The condition is scalar code that
//! reads such sums from lane 0; the rare arm is the scalar code, in a function out of line.

use std::cell::RefCell;
use std::collections::BTreeMap;

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote, ToTokens};

use quatspec_core::graph::{Graph, Id, Node};
use quatspec_core::layout::Layout;
use quatspec_core::model::{Func, Param, Type};
use quatspec_core::rational::Rational;

use crate::{plan, render, Scalar};

/// Where the lanes of a factor vector come from: a quaternion parameter (lane k of the loaded
/// vector is its storage index k) or the values the scalar code computes first, gathered into
/// one vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Source {
    /// A quaternion or 3-vector parameter (lane k: storage index k, or component k of the
    /// vector, whose lane 3 repeats its z).
    Param(u16),
    /// The values of stage k ([`Stage`]), gathered into one vector.
    Computed(u8),
    /// A value the vector code computes in all four lanes ([`Splat`]).
    Splat(Id),
}

/// One lane's factor: a component of a quaternion or 3-vector parameter or a computed value;
/// in a lane whose value nothing reads (lane 3 of a 3-vector result), none.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Factor {
    Param(u16, u16),
    Computed(Id),
    Splat(Id),
    Free,
}

impl Factor {
    /// The source, before the stages are known (computed values as of stage 0).
    fn source(self) -> Option<Source> {
        match self {
            Factor::Param(p, _) => Some(Source::Param(p)),
            Factor::Computed(_) => Some(Source::Computed(0)),
            Factor::Splat(id) => Some(Source::Splat(id)),
            Factor::Free => None,
        }
    }
}

/// One lane's tree.
enum Lane {
    Mul(Factor, Factor),
    /// A quotient, in a guarded form only ([`guarded`]).
    Div(Factor, Factor),
    Value(Factor),
    Add(Box<Lane>, Box<Lane>),
    Sub(Box<Lane>, Box<Lane>),
    Neg(Box<Lane>),
    /// A lane whose value nothing reads: it takes any tree.
    Free,
}

static FREE: Lane = Lane::Free;

/// A vector of four factors from one source.
type Vector = (Source, [Factor; 4]);

/// The four lanes' trees merged: per node, which lanes negate its value.
enum Tree {
    /// A factor vector (`y: None`) or the product of two (their quotient x / y with `div`).
    Leaf {
        x: Vector,
        y: Option<Vector>,
        div: bool,
        neg: [bool; 4],
    },
    /// `l + r` in the lanes where `sub` is false, `l - r` where it is true.
    Bin {
        l: Box<Tree>,
        r: Box<Tree>,
        sub: [bool; 4],
        neg: [bool; 4],
    },
}

/// What a lane form costs, as instructions.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LaneOps {
    pub shuffles: usize,
    pub products: usize,
    pub sums: usize,
    pub sign_flips: usize,
    pub divisions: usize,
    pub square_roots: usize,
    /// The sums of four lanes ([`HSum`]), two of `sums` each.
    pub lane_sums: usize,
    /// Of those, the ones the condition of a guarded form reads.
    pub lane_sums_read: usize,
    /// The 3-vector parameters set into vectors (`_mm_set_ps`, z twice).
    pub vec3_sets: usize,
}

impl LaneOps {
    /// The sentence of a function's doc that tells what its SSE2 body does and costs: for a
    /// guarded form (`guarded`: its likely arm) or not, whose results are a 3-vector (`vec3`)
    /// or a quaternion.
    pub fn doc(&self, guarded: bool, vec3: bool) -> String {
        let set = if self.vec3_sets > 0 {
            " A 3-vector operand is set into a vector with its z twice."
        } else {
            ""
        };
        if !guarded {
            let (what, how, after, loads) = if vec3 {
                (
                    "the three components are computed at once with SSE2, in three lanes of four",
                    "",
                    ", the fourth lane's value unread",
                    "loads",
                )
            } else {
                (
                    "the four components are computed at once with SSE2",
                    ", by `xorps` or by a product by ±1",
                    "",
                    "loads from",
                )
            };
            return format!(
                "On x86-64 {what} ({} shuffles, {} products, {} sums and differences, {} sign \
                 flips{how}){after}: the same products summed in the same order as the scalar \
                 form used elsewhere, so the same results, bit for bit (`codegen/src/lanes.rs`).\
                 {set} Its `unsafe` block is the {loads} and the store to `[f32; 4]` that SSE2 \
                 intrinsics take.",
                self.shuffles, self.products, self.sums, self.sign_flips
            );
        }
        let n =
            |k: usize, one: &str, many: &str| format!("{k} {}", if k == 1 { one } else { many });
        let sums = match (self.lane_sums, self.lane_sums_read) {
            (0, _) => String::new(),
            (k, read) => format!(
                ", {} in every lane (one shuffle to add each lane's partner, one to add the other \
                 pair){}",
                if k == 1 {
                    "the sum of four terms".to_string()
                } else {
                    format!("{k} sums of four terms")
                },
                match read {
                    0 => "",
                    1 if k == 1 => ", which the condition reads from the first lane",
                    _ => ", which the condition reads from the first lanes",
                }
            ),
        };
        format!(
            "On x86-64 the likely arm computes the four components at once with SSE2 ({}, {}, {}, \
             {}, {}, {}){sums}; the `unlikely` arm is the scalar code, out of line: the same \
             operations in the same order as the scalar form used elsewhere, so the same results, \
             bit for bit (`codegen/src/lanes.rs`). Its `unsafe` block is the loads from and the \
             store to `[f32; 4]` that SSE2 intrinsics take.",
            n(self.shuffles, "shuffle", "shuffles"),
            n(self.products, "product", "products"),
            n(self.sums, "sum or difference", "sums and differences"),
            n(self.square_roots, "square root", "square roots"),
            n(self.divisions, "division", "divisions"),
            n(self.sign_flips, "sign flip", "sign flips"),
        )
    }
}

/// A function's results as one tree over four lanes (or three, lane 3 free).
pub struct LaneForm {
    tree: Tree,
    /// The lanes of the results.
    care: [bool; 4],
    /// The stages of the computed values the tree reads, deepest first ([`Stage`]).
    stages: Vec<Stage>,
    /// The splats the tree reads, by node, with their computations.
    splats: BTreeMap<Id, Splat>,
    /// For a guarded form, the branch whose likely arm the tree is.
    guard: Option<Guard>,
}

/// Values that a tree reads, computed first, by lane of their vector (at most four): by the
/// scalar code (a stage without a tree, only the deepest one), or, where they are a lane form
/// themselves, by the vector code of their tree, which reads the stage before it (`rotate`:
/// t = (v + v) × p in lanes from the lanes v + v, then p + s t + v × t).
struct Stage {
    values: Vec<(Id, u16)>,
    tree: Option<Tree>,
}

impl Stage {
    fn care(&self) -> [bool; 4] {
        let mut care = [false; 4];
        for (_, lane) in &self.values {
            care[*lane as usize] = true;
        }
        care
    }
}

/// The results are those of an `unlikely` branch: its rare arm runs as scalar code, out of
/// line, and the likely one is the lane form.
struct Guard {
    cond: Id,
    /// The rare arm's values, in storage order.
    then: Vec<Id>,
}

impl LaneForm {
    /// Whether the form is a branch's likely arm, the other arm scalar code ([`guarded`]).
    pub fn is_guarded(&self) -> bool {
        self.guard.is_some()
    }
}

/// How the lanes of a tree are read: whether splats and quotients may be leaves (in a guarded
/// form, which also looks through the branches a formula takes by type).
#[derive(Clone, Copy)]
struct Reading<'a> {
    g: &'a Graph,
    params: &'a [Param],
    res: &'a plan::Resolver<'a>,
    /// In a guarded form, the splats read so far, by node: a factor is a splat only where its
    /// computation is entered here, which the vector code then follows.
    splats: Option<&'a RefCell<BTreeMap<Id, Splat>>>,
}

impl Reading<'_> {
    /// The node `id` stands for in the f32 code (the only type with lane forms), through the
    /// branches a formula takes by type: in a guarded form (elsewhere the node itself, which
    /// keeps the code of the forms without splats as it was).
    fn resolve(self, id: Id) -> Id {
        if self.splats.is_some() {
            self.res.resolve(id)
        } else {
            id
        }
    }
}

/// A factor: a quaternion or 3-vector parameter's component, possibly negated ((-x) y = -(x
/// y), bit for bit), or any other value, computed first.
fn factor(r: Reading, id: Id) -> (Factor, bool) {
    let (g, params) = (r.g, r.params);
    let id = r.resolve(id);
    let mut inner = id;
    let mut neg = false;
    while let Node::Neg(a) = g.node(inner) {
        neg = !neg;
        inner = r.resolve(*a);
    }
    match g.node(inner) {
        Node::Input { param, index }
            if params
                .get(*param as usize)
                .is_some_and(|p| matches!(p.ty, Type::Quat | Type::Vec3)) =>
        {
            (Factor::Param(*param, *index), neg)
        }
        _ => match r.splats {
            Some(found) if found.borrow().contains_key(&id) => (Factor::Splat(id), false),
            Some(found) => match splat_of(r, id, 0) {
                Some(s) => {
                    found.borrow_mut().insert(id, s);
                    (Factor::Splat(id), false)
                }
                None => (Factor::Computed(id), false),
            },
            None => (Factor::Computed(id), false),
        },
    }
}

fn lane(r: Reading, id: Id, depth: usize) -> Option<Lane> {
    // The trees of interest are small; a deep one is not a lane form worth the shuffles.
    if depth > 8 {
        return None;
    }
    let g = r.g;
    let id = r.resolve(id);
    let sub = |a: Id| lane(r, a, depth + 1).map(Box::new);
    let signed = |l: Lane, neg: bool| if neg { Lane::Neg(Box::new(l)) } else { l };
    Some(match g.node(id) {
        Node::Mul(a, b) => {
            let ((x, nx), (y, ny)) = (factor(r, *a), factor(r, *b));
            signed(Lane::Mul(x, y), nx != ny)
        }
        // (-x) / y = x / (-y) = -(x / y), bit for bit.
        Node::Div(a, b) if r.splats.is_some() => {
            let ((x, nx), (y, ny)) = (factor(r, *a), factor(r, *b));
            signed(Lane::Div(x, y), nx != ny)
        }
        Node::Add(a, b) => Lane::Add(sub(*a)?, sub(*b)?),
        Node::Sub(a, b) => Lane::Sub(sub(*a)?, sub(*b)?),
        Node::Neg(a) => Lane::Neg(sub(*a)?),
        _ => {
            let (x, neg) = factor(r, id);
            signed(Lane::Value(x), neg)
        }
    })
}

/// Strips the negations around a lane's node: the node and whether its value is negated.
fn strip(mut l: &Lane) -> (&Lane, bool) {
    let mut neg = false;
    while let Lane::Neg(inner) = l {
        neg = !neg;
        l = inner;
    }
    (l, neg)
}

fn merge(lanes: [&Lane; 4]) -> Option<Tree> {
    let stripped = lanes.map(strip);
    let neg = stripped.map(|(_, n)| n);
    let nodes = stripped.map(|(l, _)| l);
    // The first lane that has a value decides the node; free lanes take it.
    let first = nodes.iter().position(|l| !matches!(l, Lane::Free))?;
    match nodes[first] {
        Lane::Value(x0) => {
            let px = x0.source()?;
            let mut x = [Factor::Free; 4];
            for (k, node) in nodes.iter().enumerate() {
                match node {
                    Lane::Free => {}
                    Lane::Value(a) if a.source() == Some(px) => x[k] = *a,
                    _ => return None,
                }
            }
            Some(Tree::Leaf {
                x: (px, x),
                y: None,
                div: false,
                neg,
            })
        }
        Lane::Mul(x0, y0) | Lane::Div(x0, y0) => {
            let div = matches!(nodes[first], Lane::Div(..));
            let (px, py) = (x0.source()?, y0.source()?);
            let mut x = [Factor::Free; 4];
            let mut y = [Factor::Free; 4];
            for (k, node) in nodes.iter().enumerate() {
                let (a, b) = match (node, div) {
                    (Lane::Free, _) => continue,
                    (Lane::Mul(a, b), false) | (Lane::Div(a, b), true) => (a, b),
                    _ => return None,
                };
                // x * y = y * x: take each lane's factors in the order of the first lane's
                // sources. A quotient's operands keep their order.
                let (a, b) = if (a.source(), b.source()) == (Some(px), Some(py)) {
                    (a, b)
                } else if !div && (b.source(), a.source()) == (Some(px), Some(py)) {
                    (b, a)
                } else {
                    return None;
                };
                x[k] = *a;
                y[k] = *b;
            }
            Some(Tree::Leaf {
                x: (px, x),
                y: Some((py, y)),
                div,
                neg,
            })
        }
        Lane::Add(..) | Lane::Sub(..) => {
            let mut sub = [false; 4];
            let mut ls: Vec<&Lane> = Vec::new();
            let mut rs: Vec<&Lane> = Vec::new();
            for (k, node) in nodes.iter().enumerate() {
                let (l, r, s) = match node {
                    Lane::Add(l, r) => (&**l, &**r, false),
                    Lane::Sub(l, r) => (&**l, &**r, true),
                    Lane::Free => (&FREE, &FREE, false),
                    _ => return None,
                };
                sub[k] = s;
                ls.push(l);
                rs.push(r);
            }
            let l = merge([ls[0], ls[1], ls[2], ls[3]])?;
            let r = merge([rs[0], rs[1], rs[2], rs[3]])?;
            Some(Tree::Bin {
                l: Box::new(l),
                r: Box::new(r),
                sub,
                neg,
            })
        }
        Lane::Neg(_) | Lane::Free => None,
    }
}

impl Tree {
    fn vectors(&self, f: &mut impl FnMut(&Vector)) {
        match self {
            Tree::Leaf { x, y, .. } => {
                f(x);
                if let Some(y) = y {
                    f(y);
                }
            }
            Tree::Bin { l, r, .. } => {
                l.vectors(f);
                r.vectors(f);
            }
        }
    }

    /// Makes the computed values the tree reads those of stage `level`.
    fn read_stage(&mut self, level: u8) {
        match self {
            Tree::Leaf { x, y, .. } => {
                for v in std::iter::once(x).chain(y.as_mut()) {
                    if let Source::Computed(_) = v.0 {
                        v.0 = Source::Computed(level);
                    }
                }
            }
            Tree::Bin { l, r, .. } => {
                l.read_stage(level);
                r.read_stage(level);
            }
        }
    }

    /// The computed values the tree reads, in the order first met, each once.
    fn computed(&self) -> Vec<Id> {
        let mut nodes: Vec<Id> = Vec::new();
        self.vectors(&mut |v| {
            for f in v.1 {
                if let Factor::Computed(id) = f {
                    if !nodes.contains(&id) {
                        nodes.push(id);
                    }
                }
            }
        });
        nodes
    }

    /// The lanes in which the node's value is negated.
    fn neg(&self) -> [bool; 4] {
        match self {
            Tree::Leaf { neg, .. } | Tree::Bin { neg, .. } => *neg,
        }
    }

    fn has_product(&self) -> bool {
        match self {
            Tree::Leaf { y, .. } => y.is_some(),
            Tree::Bin { l, r, .. } => l.has_product() || r.has_product(),
        }
    }
}

/// The lane (storage index, component or place in a stage's vector) of each of a vector's
/// factors; None for a computed value that its stage does not place.
fn indices(v: &Vector, stages: &[Stage]) -> Option<[u16; 4]> {
    let computed: &[(Id, u16)] = match v.0 {
        Source::Computed(level) => stages.get(level as usize).map_or(&[], |s| &s.values),
        _ => &[],
    };
    let mut out = [0, 1, 2, 3];
    for (k, f) in v.1.iter().enumerate() {
        out[k] = match *f {
            Factor::Param(_, i) => i,
            Factor::Computed(id) => computed.iter().find(|(c, _)| *c == id)?.1,
            // A splat holds its value in every lane; a free lane takes its own (no shuffle).
            Factor::Splat(_) | Factor::Free => k as u16,
        };
    }
    Some(out)
}

/// A sum of four terms in two pairs, (a + b) + (c + d) in any order of each sum's operands,
/// where each term is a lane of one factor vector or of the product of two (`q.s * q.s`, ...,
/// or a.s * b.s, ...): the vector code forms the terms in their lanes, adds to each lane its
/// pair partner's (one shuffle), then the other pair's sum (one more), and every lane holds
/// (a + b) + (c + d), bit for bit the scalar sum (x + y = y + x exactly). Its terms' lanes and
/// each lane's partner.
struct HSum {
    terms: Tree,
    partner: [u16; 4],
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
enum Splat {
    Sum(Id, HSum),
    Const(Id, f32),
    Sqrt(Id, Box<Splat>),
    Neg(Id, Box<Splat>),
    Bin(Id, Op, Box<Splat>, Box<Splat>),
}

/// An operation of two splats.
#[derive(Clone, Copy)]
enum Op {
    Add,
    Sub,
    Mul,
    Div,
}

impl Splat {
    fn id(&self) -> Id {
        match self {
            Splat::Sum(id, _)
            | Splat::Const(id, _)
            | Splat::Sqrt(id, _)
            | Splat::Neg(id, _)
            | Splat::Bin(id, ..) => *id,
        }
    }

    /// The sums of four lanes in the splat, in the order first met, each once.
    fn sums<'s>(&'s self, out: &mut Vec<&'s Splat>) {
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
fn splat_of(r: Reading, id: Id, depth: usize) -> Option<Splat> {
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
fn guarded(g: &Graph, outputs: &[Id], params: &[Param], res: &plan::Resolver) -> Option<LaneForm> {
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

/// The distinct shuffles that a tree and the trees of its stages need, the stages' values in
/// their lanes: a shuffle of one source to the same lanes is made once for all of them.
fn shuffles(tree: &Tree, stages: &[Stage]) -> usize {
    let mut distinct: Vec<(Source, [u16; 4])> = Vec::new();
    let mut unplaced = 0;
    let mut add = |v: &Vector| match indices(v, stages) {
        Some(idx) => {
            let key = (v.0, idx);
            if idx != [0, 1, 2, 3] && !distinct.contains(&key) {
                distinct.push(key);
            }
        }
        None => unplaced += 1,
    };
    for t in stages.iter().filter_map(|s| s.tree.as_ref()) {
        t.vectors(&mut add);
    }
    tree.vectors(&mut add);
    // (None that `staged` builds: its stages place every value their trees read.)
    distinct.len() + 1000 * unplaced
}

/// How many stages of lane forms a form may take ([`Stage`]; `rotate` takes two: v + v, then
/// t = (v + v) × p).
const STAGES: usize = 2;

/// The lanes of `values` (`None`: a lane whose value nothing reads) as one tree, and the stages
/// of the computed values it reads, deepest first. The values of each stage are placed in the
/// lanes with the fewest shuffles in the tree that reads them and the stages below it, the
/// stages below placed first for their own tree (the first placement in lexicographic order
/// among equals).
fn staged(r: Reading, values: [Option<Id>; 4], depth: usize) -> Option<(Tree, Vec<Stage>)> {
    let lanes: Vec<Lane> = values
        .iter()
        .map(|v| v.map_or(Some(Lane::Free), |id| lane(r, id, 0)))
        .collect::<Option<_>>()?;
    let mut tree = merge([&lanes[0], &lanes[1], &lanes[2], &lanes[3]])?;
    let nodes = tree.computed();
    if nodes.len() > 4 {
        return None;
    }
    if nodes.is_empty() {
        return Some((tree, Vec::new()));
    }
    let placed = |perm: &[u16]| {
        let mut v = [None; 4];
        for (id, lane) in nodes.iter().zip(perm) {
            v[*lane as usize] = Some(*id);
        }
        v
    };
    let perms = permutations(nodes.len());
    // Whether the computed values are a lane form of their own, and with how many stages below
    // it, does not depend on their lanes. One that is a vector of computed values as they
    // stand makes no progress.
    // The first placement's stages are kept for its turn in the loop below.
    let mut first = (depth < STAGES)
        .then(|| staged(r, placed(&perms[0]), depth + 1))
        .flatten()
        .filter(|(t, _)| {
            !matches!(
                t,
                Tree::Leaf {
                    y: None,
                    x: (Source::Computed(_), _),
                    ..
                }
            )
        });
    let below = first.as_ref().map(|(_, stages)| stages.len());
    tree.read_stage(below.unwrap_or(0) as u8);
    let mut best: Option<(usize, Vec<Stage>)> = None;
    for perm in &perms {
        let values: Vec<(Id, u16)> = nodes.iter().copied().zip(perm.iter().copied()).collect();
        let stages = match below {
            Some(n) => match first.take().or_else(|| staged(r, placed(perm), depth + 1)) {
                Some((inner, mut stages)) if stages.len() == n => {
                    stages.push(Stage {
                        values,
                        tree: Some(inner),
                    });
                    stages
                }
                _ => continue,
            },
            None => vec![Stage { values, tree: None }],
        };
        let cost = shuffles(&tree, &stages);
        if best.as_ref().is_none_or(|(c, _)| cost < *c) {
            best = Some((cost, stages));
        }
    }
    best.map(|(_, stages)| (tree, stages))
}

/// Whether a parameter's name is one the SSE2 body binds or imports (the intrinsics): the
/// names of its own, and `x_v`, a loaded parameter x's vector.
fn clashes(params: &[Param]) -> bool {
    params.iter().any(|p| {
        p.name == "computed"
            || p.name == "computed_v"
            || p.name == "out"
            || p.name.starts_with("simd")
            || p.name.starts_with('_')
            || p.name == "cold_arm"
            || p.name == "values"
            || params.iter().any(|q| p.name == format!("{}_v", q.name))
    })
}

/// The lane form of `outputs`, if the four (or three, a 3-vector's) are one tree of sums,
/// differences and negations whose leaves at each place are, in every lane, products of two
/// factor vectors (or one factor vector) from one source each: a quaternion or 3-vector
/// parameter, or at most four other values computed first ([`Stage`]); or, if they are the
/// values of an `unlikely` branch, its guarded form ([`guarded`]).
pub fn recognize(g: &Graph, outputs: &[Id], params: &[Param]) -> Option<LaneForm> {
    if !(outputs.len() == 3 || outputs.len() == 4) || clashes(params) {
        return None;
    }
    let res = plan::Resolver::new(g, Scalar::F32);
    if outputs.len() == 4 {
        if let Some(form) = guarded(g, outputs, params, &res) {
            return Some(form);
        }
    }
    let reading = Reading {
        g,
        params,
        res: &res,
        splats: None,
    };
    let mut values = [None; 4];
    for (v, &o) in values.iter_mut().zip(outputs) {
        *v = Some(o);
    }
    let (tree, stages) = staged(reading, values, 0)?;
    if !matches!(tree, Tree::Bin { .. }) || !tree.has_product() {
        return None;
    }
    Some(LaneForm {
        tree,
        care: values.map(|v| v.is_some()),
        stages,
        splats: BTreeMap::new(),
        guard: None,
    })
}

/// Every way to place `n` ≤ 4 values in distinct lanes of four, in lexicographic order.
fn permutations(n: usize) -> Vec<Vec<u16>> {
    let mut out = vec![Vec::new()];
    for _ in 0..n {
        out = out
            .into_iter()
            .flat_map(|p: Vec<u16>| {
                (0..4u16)
                    .filter(|l| !p.contains(l))
                    .map(|l| {
                        let mut q = p.clone();
                        q.push(l);
                        q
                    })
                    .collect::<Vec<_>>()
            })
            .collect();
    }
    out
}

struct Writer<'a> {
    g: &'a Graph,
    params: &'a [Param],
    stages: &'a [Stage],
    /// The lanes whose values the tree being written is for: the others' sign flips are left
    /// out, and they do not vote on a node's operation.
    care: [bool; 4],
    stmts: Vec<TokenStream>,
    shuffles: BTreeMap<(Source, [u16; 4]), Ident>,
    loaded: BTreeMap<Source, Ident>,
    /// The sign flips made, by vector and mask.
    flipped: BTreeMap<(String, [bool; 4]), Ident>,
    /// The computations of the splats the form reads, by node.
    splat_trees: &'a BTreeMap<Id, Splat>,
    /// The splats computed, by node.
    splats: BTreeMap<Id, Ident>,
    /// Whether a splat or a stage was asked for that the form does not hold: the body is then
    /// not used.
    missing: bool,
    counter: usize,
    ops: LaneOps,
}

impl Writer<'_> {
    fn fresh(&mut self) -> Ident {
        let id = format_ident!("simd{}", self.counter);
        self.counter += 1;
        id
    }

    fn load(&mut self, src: Source) -> Ident {
        if let Some(v) = self.loaded.get(&src) {
            return v.clone();
        }
        let scalar_stage =
            |level: u8| level == 0 && self.stages.first().is_some_and(|s| s.tree.is_none());
        let (name, v, vec3) = match src {
            Source::Param(p) => match self.params.get(p as usize) {
                Some(param) => {
                    let name = &param.name;
                    (
                        format_ident!("{name}"),
                        format_ident!("{name}_v"),
                        param.ty == Type::Vec3,
                    )
                }
                None => {
                    self.missing = true;
                    return self.fresh();
                }
            },
            Source::Computed(level) if scalar_stage(level) => (
                format_ident!("computed"),
                format_ident!("computed_v"),
                false,
            ),
            // A stage of lanes is in `loaded` before any tree reads it; a splat is no vector
            // to load.
            Source::Computed(_) | Source::Splat(_) => {
                self.missing = true;
                return self.fresh();
            }
        };
        // A 3-vector's lane 3 repeats its z: a value like the others, for the lane nothing
        // reads.
        self.ops.vec3_sets += usize::from(vec3);
        self.stmts.push(if vec3 {
            quote! { let #v = _mm_set_ps(#name[2], #name[2], #name[1], #name[0]); }
        } else {
            quote! { let #v = _mm_loadu_ps(#name.as_ptr()); }
        });
        self.loaded.insert(src, v.clone());
        v
    }

    /// The vector whose lane k is factor k of `v`.
    fn vector(&mut self, v: &Vector) -> Ident {
        if let Source::Splat(id) = v.0 {
            let trees = self.splat_trees;
            return match trees.get(&id) {
                Some(s) => self.splat(s),
                None => {
                    self.missing = true;
                    self.fresh()
                }
            };
        }
        let Some(idx) = indices(v, self.stages) else {
            self.missing = true;
            return self.fresh();
        };
        let base = self.load(v.0);
        if idx == [0, 1, 2, 3] {
            return base;
        }
        if let Some(v) = self.shuffles.get(&(v.0, idx)) {
            return v.clone();
        }
        let out = self.shuffle(&base, idx);
        self.shuffles.insert((v.0, idx), out.clone());
        out
    }

    /// The vector whose lane k is lane `idx[k]` of `base`.
    fn shuffle(&mut self, base: &Ident, idx: [u16; 4]) -> Ident {
        // Two bits per lane, lane 3 first: `0b11_11_11_11` broadcasts element 3.
        let [i0, i1, i2, i3] = idx;
        let imm = syn::LitInt::new(
            &format!("0b{i3:02b}_{i2:02b}_{i1:02b}_{i0:02b}"),
            proc_macro2::Span::call_site(),
        );
        let out = self.fresh();
        self.stmts
            .push(quote! { let #out = _mm_shuffle_ps::<#imm>(#base, #base); });
        self.ops.shuffles += 1;
        out
    }

    /// The vector of splat `s` in all four lanes, computed once.
    fn splat(&mut self, s: &Splat) -> Ident {
        if let Some(v) = self.splats.get(&s.id()) {
            return v.clone();
        }
        let out = match s {
            Splat::Sum(_, h) => {
                let terms = self.tree(&h.terms, [false; 4]);
                let swapped = self.shuffle(&terms, h.partner);
                let pairs = self.fresh();
                self.stmts
                    .push(quote! { let #pairs = _mm_add_ps(#terms, #swapped); });
                // Each lane takes the other pair's sum (from its lowest lane).
                let other = [0u16, 1, 2, 3].map(|k| {
                    (0..4u16)
                        .find(|&m| m != k && m != h.partner[k as usize])
                        .unwrap_or(0)
                });
                let crossed = self.shuffle(&pairs, other);
                let out = self.fresh();
                self.stmts
                    .push(quote! { let #out = _mm_add_ps(#pairs, #crossed); });
                self.ops.sums += 2;
                self.ops.lane_sums += 1;
                out
            }
            Splat::Const(_, c) => {
                let lit = syn::LitFloat::new(&format!("{c:?}"), proc_macro2::Span::call_site());
                let out = self.fresh();
                self.stmts.push(quote! { let #out = _mm_set1_ps(#lit); });
                out
            }
            Splat::Sqrt(_, a) => {
                let a = self.splat(a);
                let out = self.fresh();
                self.stmts.push(quote! { let #out = _mm_sqrt_ps(#a); });
                self.ops.square_roots += 1;
                out
            }
            Splat::Neg(_, a) => {
                let a = self.splat(a);
                let out = self.fresh();
                self.stmts
                    .push(quote! { let #out = _mm_xor_ps(#a, _mm_set1_ps(-0.0)); });
                self.ops.sign_flips += 1;
                out
            }
            Splat::Bin(_, op, a, b) => {
                let (x, y) = (self.splat(a), self.splat(b));
                let out = self.fresh();
                self.stmts.push(match op {
                    Op::Add => quote! { let #out = _mm_add_ps(#x, #y); },
                    Op::Sub => quote! { let #out = _mm_sub_ps(#x, #y); },
                    Op::Mul => quote! { let #out = _mm_mul_ps(#x, #y); },
                    Op::Div => quote! { let #out = _mm_div_ps(#x, #y); },
                });
                match op {
                    Op::Add | Op::Sub => self.ops.sums += 1,
                    Op::Mul => self.ops.products += 1,
                    Op::Div => self.ops.divisions += 1,
                }
                out
            }
        };
        self.splats.insert(s.id(), out.clone());
        out
    }

    /// `v` with the sign bit of the lanes in `mask` flipped (itself if none), once per vector
    /// and mask however often it is asked for: by `xorps`, or, for a vector of a parameter
    /// (`param`) in a form of parameters only, as the product by ±1 (-x = (-1) x exactly, NaN
    /// aside). `xorps` takes one cycle but may run on the port that every shuffle needs (port 5
    /// of this machine's cores), and a form of parameters only (`mul`) waits for nothing but its
    /// shuffles: there a product, which runs beside them, is faster (mul sv f32 1.01 -> 1.00 of
    /// glam). Where computed values come after a call (`step`), the products after it are on
    /// the path to the result, and the flips by product measured 1% slower: `xorps` there
    /// (BENCHMARKS.md, 30).
    fn flip(&mut self, v: Ident, mask: [bool; 4], param: bool) -> Ident {
        let mask = and(mask, self.care);
        if !mask.iter().any(|&m| m) {
            return v;
        }
        let by_product = param && self.stages.is_empty();
        if let Some(f) = self.flipped.get(&(v.to_string(), mask)) {
            return f.clone();
        }
        let lit = |m: bool| match (m, by_product) {
            (true, true) => quote! { -1.0 },
            (false, true) => quote! { 1.0 },
            (true, false) => quote! { -0.0 },
            (false, false) => quote! { 0.0 },
        };
        // `_mm_set_ps` takes the lanes from the highest down.
        let [m0, m1, m2, m3] = mask.map(lit);
        let out = self.fresh();
        self.stmts.push(if by_product {
            quote! { let #out = _mm_mul_ps(#v, _mm_set_ps(#m3, #m2, #m1, #m0)); }
        } else {
            quote! { let #out = _mm_xor_ps(#v, _mm_set_ps(#m3, #m2, #m1, #m0)); }
        });
        self.ops.sign_flips += 1;
        self.flipped.insert((v.to_string(), mask), out.clone());
        out
    }

    /// The value of `t` with the lanes in `extra` negated.
    ///
    /// A product's negation goes to one of its factor vectors ((-x) y = -(x y), bit for bit),
    /// preferably one from a parameter: that one is loaded on entry, so its sign flip runs
    /// while the computed values are still on their way, instead of after the product on the
    /// path to the result (`step` f32: two `xorps` fewer on that path, BENCHMARKS.md, 27). A
    /// sum's negation stays after it: -(x + y) and (-x) + (-y) differ in the sign of a zero
    /// result. A right operand's negation joins the sign flip its parent needs where lanes
    /// differ in their operation (x - (-y) = x + y), so the two cost one `xorps` or none.
    fn tree(&mut self, t: &Tree, extra: [bool; 4]) -> Ident {
        match t {
            Tree::Leaf {
                x, y: None, neg, ..
            } => {
                let v = self.vector(x);
                self.flip(v, xor(*neg, extra), matches!(x.0, Source::Param(_)))
            }
            Tree::Leaf {
                x,
                y: Some(y),
                div,
                neg,
            } => {
                let mask = and(xor(*neg, extra), self.care);
                let (mut a, mut b) = (self.vector(x), self.vector(y));
                let flipped = |w: &Self, v: &Ident| w.flipped.contains_key(&(v.to_string(), mask));
                let param = |v: &Vector| matches!(v.0, Source::Param(_));
                // The factor already flipped so, else one from a parameter, else the first.
                let second = !flipped(self, &a) && (flipped(self, &b) || (param(y) && !param(x)));
                if second {
                    b = self.flip(b, mask, param(y));
                } else {
                    a = self.flip(a, mask, param(x));
                }
                let v = self.fresh();
                if *div {
                    self.stmts.push(quote! { let #v = _mm_div_ps(#a, #b); });
                    self.ops.divisions += 1;
                } else {
                    self.stmts.push(quote! { let #v = _mm_mul_ps(#a, #b); });
                    self.ops.products += 1;
                }
                v
            }
            Tree::Bin { l, r, sub, neg } => {
                let a = self.tree(l, [false; 4]);
                // One operation for all lanes; the others get the right operand's sign flipped
                // (x - y = x + (-y), x + y = x - (-y)). Taken with the operand's own negation,
                // lane k subtracts the operand's unnegated value where `sub` and `neg` differ:
                // the operation most lanes then need leaves the fewest lanes to flip.
                let wants = and(xor(*sub, r.neg()), self.care);
                let cared = self.care.iter().filter(|&&c| c).count();
                let as_sub = 2 * wants.iter().filter(|&&s| s).count() > cared;
                let b = self.tree(r, sub.map(|s| s != as_sub));
                let v = self.fresh();
                self.stmts.push(if as_sub {
                    quote! { let #v = _mm_sub_ps(#a, #b); }
                } else {
                    quote! { let #v = _mm_add_ps(#a, #b); }
                });
                self.ops.sums += 1;
                self.flip(v, xor(*neg, extra), false)
            }
        }
    }
}

/// Lane by lane, a != b.
fn xor(a: [bool; 4], b: [bool; 4]) -> [bool; 4] {
    [a[0] != b[0], a[1] != b[1], a[2] != b[2], a[3] != b[3]]
}

/// Lane by lane, a and b.
fn and(a: [bool; 4], b: [bool; 4]) -> [bool; 4] {
    [a[0] && b[0], a[1] && b[1], a[2] && b[2], a[3] && b[3]]
}

impl LaneForm {
    /// The body of an `f32` function computing the form with SSE2, and what it costs: the
    /// scalar code of the deepest stage (if it is one of scalar code), then the vector code.
    /// None where the form reads a splat or a stage's value it does not hold (which
    /// `guarded` and `staged` rule out): the scalar code is used.
    pub fn sse2_body(
        &self,
        g: &Graph,
        params: &[Param],
        layout: Layout,
    ) -> Option<(TokenStream, LaneOps)> {
        let w = Writer {
            g,
            params,
            stages: &self.stages,
            care: self.care,
            stmts: Vec::new(),
            shuffles: BTreeMap::new(),
            loaded: BTreeMap::new(),
            flipped: BTreeMap::new(),
            splat_trees: &self.splats,
            splats: BTreeMap::new(),
            missing: false,
            counter: 0,
            ops: LaneOps::default(),
        };
        let (body, ops, missing) = match &self.guard {
            Some(guard) => self.guarded_body(guard, w, layout),
            None => self.plain_body(w, layout),
        };
        (!missing).then_some((body, ops))
    }

    /// The body of a form that is not guarded, and what it costs: the scalar code of the
    /// deepest stage, if it is not one of lanes, then the vector code of the other stages and of
    /// the results.
    fn plain_body(&self, mut w: Writer, layout: Layout) -> (TokenStream, LaneOps, bool) {
        let (g, params) = (w.g, w.params);
        let mut prelude = quote! {};
        let mut scalar_stage = false;
        for (level, stage) in self.stages.iter().enumerate() {
            match &stage.tree {
                Some(tree) => {
                    w.care = stage.care();
                    let v = w.tree(tree, [false; 4]);
                    w.loaded.insert(Source::Computed(level as u8), v);
                }
                None if level == 0 => {
                    let ids: Vec<Id> = stage.values.iter().map(|(id, _)| *id).collect();
                    let plan = plan::plan(g, &ids, params, layout, Scalar::F32);
                    let (pre, exprs) = render::scalar::parts(&plan, Scalar::F32);
                    let mut elems = vec![quote! { 0.0 }; 4];
                    for (e, (_, lane)) in exprs.iter().zip(&stage.values) {
                        elems[*lane as usize] = e.to_token_stream();
                    }
                    prelude = quote! {
                        #(#pre)*
                        let computed: [f32; 4] = [#(#elems),*];
                    };
                    scalar_stage = true;
                }
                None => w.missing = true,
            }
        }
        w.care = self.care;
        let v = w.tree(&self.tree, [false; 4]);
        let stmts = w.stmts;
        // The scalar prelude reads or discards every parameter; without one, those not loaded
        // are discarded here.
        let unused: Vec<TokenStream> = params
            .iter()
            .enumerate()
            .filter(|(i, _)| !scalar_stage && !w.loaded.contains_key(&Source::Param(*i as u16)))
            .map(|(_, p)| {
                let n = format_ident!("{}", p.name);
                quote! { let _ = #n; }
            })
            .collect();
        let result = if self.care[3] {
            quote! { out }
        } else {
            quote! { [out[0], out[1], out[2]] }
        };
        let body = quote! {
            use core::arch::x86_64::*;
            #prelude
            #(#unused)*
            let mut out = [0.0f32; 4];
            unsafe {
                #(#stmts)*
                _mm_storeu_ps(out.as_mut_ptr(), #v);
            }
            #result
        };
        (body, w.ops, w.missing)
    }

    /// The SSE2 body of a guarded form: the sums of four lanes that its splats need, the
    /// condition (scalar code reading those sums from lane 0), the rare arm as a call of the
    /// scalar code out of line, and the vector code of the likely arm. The rare arm returns a
    /// tuple, made an array by the caller: where it returned the array itself, the compiler
    /// had it write into the result's place, and the likely arm then stored its vector there
    /// and loaded it back before storing it where the caller wanted it (normalize f32 in the
    /// benchmark's loop: 1.06-1.07 of glam).
    fn guarded_body(
        &self,
        guard: &Guard,
        mut w: Writer,
        layout: Layout,
    ) -> (TokenStream, LaneOps, bool) {
        let (g, params) = (w.g, w.params);
        let mut sums = Vec::new();
        self.tree.vectors(&mut |v| {
            if let Some(s) = match v.0 {
                Source::Splat(id) => self.splats.get(&id),
                _ => None,
            } {
                s.sums(&mut sums);
            }
        });
        let bound: Vec<(Id, plan::Name)> = sums
            .iter()
            .enumerate()
            .map(|(k, s)| (s.id(), plan::Name::from(format!("simd_sum{k}"))))
            .collect();
        let vectors: Vec<Ident> = sums.iter().map(|s| w.splat(s)).collect();
        let cond = plan::plan_bound(g, &[guard.cond], params, layout, Scalar::F32, &bound);
        // The rare arm reads the parameters; the condition does not discard them.
        let (cstmts, cexpr) = render::scalar::condition(&cond, Scalar::F32);
        let extract: Vec<TokenStream> = bound
            .iter()
            .zip(&vectors)
            .filter(|((_, name), _)| cond.reads(name))
            .map(|((_, name), v)| {
                let name = format_ident!("{}", &**name);
                quote! { let #name = _mm_cvtss_f32(#v); }
            })
            .collect();
        w.ops.lane_sums_read = extract.len();
        let pre = std::mem::take(&mut w.stmts);
        let v = w.tree(&self.tree, [false; 4]);
        let rest = std::mem::take(&mut w.stmts);
        let cold = plan::plan(g, &guard.then, params, layout, Scalar::F32);
        let allow = crate::negated_comparison_allow(cold.negated_comparison());
        let (cold_stmts, cold_values) = render::scalar::parts(&cold, Scalar::F32);
        let many = (params.len() > 7).then(|| quote! { #[allow(clippy::too_many_arguments)] });
        let decls: Vec<TokenStream> = params
            .iter()
            .map(|p| {
                let (n, t) = (
                    format_ident!("{}", p.name),
                    crate::ty_tokens(p.ty, Scalar::F32),
                );
                quote! { #n: #t }
            })
            .collect();
        let args: Vec<Ident> = params.iter().map(|p| format_ident!("{}", p.name)).collect();
        let body = quote! {
            use core::arch::x86_64::*;
            #[cold]
            #[inline(never)]
            #allow
            #many
            fn cold_arm(#(#decls),*) -> (f32, f32, f32, f32) {
                #(#cold_stmts)*
                (#(#cold_values),*)
            }
            let mut out = [0.0f32; 4];
            unsafe {
                #(#pre)*
                #(#extract)*
                #(#cstmts)*
                if #cexpr {
                    let values = cold_arm(#(#args),*);
                    return [values.0, values.1, values.2, values.3];
                }
                #(#rest)*
                _mm_storeu_ps(out.as_mut_ptr(), #v);
            }
            out
        };
        (body, w.ops, w.missing)
    }
}

#[cfg(test)]
mod tests {
    use super::permutations;

    #[test]
    fn placements_of_computed_values_are_all_there_in_order() {
        assert_eq!(permutations(0), vec![Vec::<u16>::new()]);
        assert_eq!(permutations(1), vec![vec![0], vec![1], vec![2], vec![3]]);
        let two = permutations(2);
        assert_eq!(two.len(), 12);
        assert_eq!(two[0], vec![0, 1]);
        assert_eq!(two[11], vec![3, 2]);
        let four = permutations(4);
        assert_eq!(four.len(), 24);
        assert!(
            four.windows(2).all(|w| w[0] < w[1]),
            "lexicographic and distinct"
        );
        assert!(four.iter().all(|p| {
            let mut s = p.clone();
            s.sort();
            s == [0, 1, 2, 3]
        }));
    }
}
