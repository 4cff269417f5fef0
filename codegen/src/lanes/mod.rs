//! Recognition of lane forms: four results computed four lanes at a time (SSE2), when they
//! are one tree; [`crate::render::lanes`] writes their code.
//!
//! A function whose four results (a quaternion, in storage order; or the three of a 3-vector,
//! lane 3 then free: it takes whatever tree the others have, and nothing reads it) are the same
//! tree of sums, differences and negations, whose leaves at each place are, in every lane, a
//! product of two factors (or one factor) drawn from one source each, is a *lane form*: each
//! leaf place is one vector product of two shuffled source vectors, and each node one vector
//! sum or difference. A source is a quaternion parameter (lane k of it is storage index k), a
//! 3-vector parameter (lane k its component k, lane 3 its z again), or values computed first
//! (at most four, placed in the lanes that need the fewest shuffles): by the scalar code, or,
//! where they are a lane form themselves, by its vector code, a *stage* (`Stage`). `rotate`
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
//! (`Splat`). A sum of four lanes takes two shuffles: each lane adds its pair partner's
//! term, then the other pair's sum, so that every lane holds (a + b) + (c + d), the scalar
//! code's sum with the operands of each sum perhaps swapped. The condition is scalar code that
//! reads such sums from lane 0; the rare arm is the scalar code, in a function out of line.

use std::cell::RefCell;
use std::collections::BTreeMap;

use quatspec_core::graph::{Graph, Id, Node};
use quatspec_core::model::{Param, Type};

use crate::{plan, Scalar};

mod guarded;

use guarded::{guarded, splat_of};
pub(crate) use guarded::{Op, Splat};

/// Where the lanes of a factor vector come from: a quaternion parameter (lane k of the loaded
/// vector is its storage index k) or the values the scalar code computes first, gathered into
/// one vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Source {
    /// A quaternion or 3-vector parameter (lane k: storage index k, or component k of the
    /// vector, whose lane 3 repeats its z).
    Param(u16),
    /// The values of stage k (`Stage`), gathered into one vector.
    Computed(u8),
    /// A value the vector code computes in all four lanes (`Splat`).
    Splat(Id),
}

/// One lane's factor: a component of a quaternion or 3-vector parameter or a computed value;
/// in a lane whose value nothing reads (lane 3 of a 3-vector result), none.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Factor {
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
    /// A quotient, in a guarded form only (`guarded`).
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
pub(crate) type Vector = (Source, [Factor; 4]);

/// The four lanes' trees merged: per node, which lanes negate its value.
pub(crate) enum Tree {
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

/// A function's results as one tree over four lanes (or three, lane 3 free).
pub struct LaneForm {
    pub(crate) tree: Tree,
    /// The lanes of the results.
    pub(crate) care: [bool; 4],
    /// The stages of the computed values the tree reads, deepest first (`Stage`).
    pub(crate) stages: Vec<Stage>,
    /// The splats the tree reads, by node, with their computations.
    pub(crate) splats: BTreeMap<Id, Splat>,
    /// For a guarded form, the branch whose likely arm the tree is.
    pub(crate) guard: Option<Guard>,
}

/// Values that a tree reads, computed first, by lane of their vector (at most four): by the
/// scalar code (a stage without a tree, only the deepest one), or, where they are a lane form
/// themselves, by the vector code of their tree, which reads the stage before it (`rotate`:
/// t = (v + v) × p in lanes from the lanes v + v, then p + s t + v × t).
pub(crate) struct Stage {
    pub(crate) values: Vec<(Id, u16)>,
    pub(crate) tree: Option<Tree>,
}

impl Stage {
    pub(crate) fn care(&self) -> [bool; 4] {
        let mut care = [false; 4];
        for (_, lane) in &self.values {
            care[*lane as usize] = true;
        }
        care
    }
}

/// The results are those of an `unlikely` branch: its rare arm runs as scalar code, out of
/// line, and the likely one is the lane form.
pub(crate) struct Guard {
    pub(crate) cond: Id,
    /// The rare arm's values, in storage order.
    pub(crate) then: Vec<Id>,
}

impl LaneForm {
    /// Whether the form is a branch's likely arm, the other arm scalar code (`guarded`).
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
    pub(crate) fn vectors(&self, f: &mut impl FnMut(&Vector)) {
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
    pub(crate) fn neg(&self) -> [bool; 4] {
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
pub(crate) fn indices(v: &Vector, stages: &[Stage]) -> Option<[u16; 4]> {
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
/// parameter, or at most four other values computed first (`Stage`); or, if they are the
/// values of an `unlikely` branch, its guarded form (`guarded`).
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
