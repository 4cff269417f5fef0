//! The scalar expression graph: hash-consed nodes, simplified as they are built.
//!
//! Building the same node twice gives the same id, which is the common-subexpression
//! elimination of the pipeline. Simplifications are exact in IEEE arithmetic up to the sign of
//! zero (`x + 0 = x`, `x * 1 = x`, `-(-x) = x`), or exact for finite operands (`x * 0 = 0` for the
//! structural zeros of the table's block matrices, `x - x = 0`), so they never change a finite
//! result.

use crate::hash::FastMap;

use crate::model::{CmpOp, Func, TypeConst};
use crate::rational::Rational;

/// A node id, an index into [`Graph::nodes`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

/// One node of the graph.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    Const(Rational),
    /// A constant of the scalar type (machine epsilon, smallest normal).
    TypeConst(TypeConst),
    BoolConst(bool),
    /// Storage index `index` of parameter `param` (row-major for matrices).
    Input {
        param: u16,
        index: u16,
    },
    Neg(Id),
    Add(Id, Id),
    Sub(Id, Id),
    Mul(Id, Id),
    Div(Id, Id),
    Call(Func, Vec<Id>),
    Cmp(CmpOp, Id, Id),
    And(Id, Id),
    Or(Id, Id),
    Not(Id),
    IsFinite(Id),
    /// `if cond { then } else { els }` over several outputs; read them with [`Node::Proj`].
    /// `cold`: the `then` arm is rarely taken (`if unlikely(..)`), so the generated code
    /// computes it in a function of its own, out of line.
    Branch {
        cond: Id,
        then: Vec<Id>,
        els: Vec<Id>,
        cold: bool,
    },
    Proj(Id, u16),
}

impl Node {
    /// The operands of the node that are evaluated whenever it is (a branch's bodies are not).
    pub fn eager_operands(&self) -> Vec<Id> {
        match self {
            Node::Const(_) | Node::TypeConst(_) | Node::BoolConst(_) | Node::Input { .. } => vec![],
            Node::Neg(a) | Node::Not(a) | Node::IsFinite(a) | Node::Proj(a, _) => vec![*a],
            Node::Add(a, b)
            | Node::Sub(a, b)
            | Node::Mul(a, b)
            | Node::Div(a, b)
            | Node::Cmp(_, a, b)
            | Node::And(a, b)
            | Node::Or(a, b) => vec![*a, *b],
            Node::Call(_, args) => args.clone(),
            Node::Branch { cond, .. } => vec![*cond],
        }
    }

    /// All operands, a branch's bodies included.
    pub fn all_operands(&self) -> Vec<Id> {
        match self {
            Node::Branch {
                cond, then, els, ..
            } => {
                let mut v = vec![*cond];
                v.extend(then);
                v.extend(els);
                v
            }
            other => other.eager_operands(),
        }
    }

    pub fn is_leaf(&self) -> bool {
        matches!(
            self,
            Node::Const(_) | Node::TypeConst(_) | Node::BoolConst(_) | Node::Input { .. }
        )
    }
}

/// A hash-consed graph of scalar expressions.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    index: FastMap<Node, Id>,
    /// Per node, the number of function calls and branches on its longest path from the
    /// inputs (a branch's arms included).
    depth: Vec<u32>,
    /// Per node, whether a node built after it reads it.
    used: Vec<bool>,
}

impl Graph {
    pub fn new() -> Graph {
        Graph::default()
    }

    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.0 as usize]
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    fn intern(&mut self, n: Node) -> Id {
        if let Some(&id) = self.index.get(&n) {
            return id;
        }
        let id = Id(self.nodes.len() as u32);
        let below = n
            .all_operands()
            .iter()
            .map(|o| self.depth[o.0 as usize])
            .max();
        let own = u32::from(matches!(n, Node::Call(..) | Node::Branch { .. }));
        let depth = below.unwrap_or(0) + own;
        for o in n.all_operands() {
            self.used[o.0 as usize] = true;
        }
        self.depth.push(depth);
        self.used.push(false);
        self.nodes.push(n.clone());
        self.index.insert(n, id);
        id
    }

    /// Interns `n` as it is, without the rewrites of the constructors ([`Graph::neg`],
    /// [`Graph::mul`], ..): for a pass of the code generator that writes a form the canonical
    /// one is not, such as a product of a negation (`x·(-y)` where the constructors form
    /// `-(x·y)`).
    pub fn intern_as_written(&mut self, n: Node) -> Id {
        self.intern(n)
    }

    /// Whether `c·x` should be formed rather than `c·y`, for a power of two c and factors x, y:
    /// c goes with the factor behind fewer function calls and branches, so that the product by
    /// c does not wait for the other (step's (h/4)·‖ω‖ rather than (‖ω‖/4)·h); between factors
    /// behind as many, with the later-built one, so that 2xy is one node, (2y)·x, wherever it
    /// is met before the other doubled factor is in use (`moved_scale`), and 2s·(v × p) is
    /// (2(v × p))·s, the 2 on each component's difference (rotate_as_written).
    fn scale_first(&self, x: Id, y: Id) -> bool {
        let (dx, dy) = (self.depth[x.0 as usize], self.depth[y.0 as usize]);
        dx < dy || (dx == dy && x > y)
    }

    /// `(c·x)·y` (the node `cx`) written as `(c·y)·x`, for a power of two `c`, where that form
    /// is the one to take (`None` keeps `(c·x)·y`): c goes with the factor behind fewer calls
    /// and branches. Between factors behind as many, where `c·y` exists and `c·x` is in use
    /// already (read by another node), `(c·y)·x` built before is returned, and otherwise
    /// `(c·x)·y` stays as written: both doubled factors are formed for other products, and the
    /// form met first is kept (to_rotation_matrix's 2x·y, 2x·z and 2y·z, after 2x·x, 2y·y and
    /// 2z·z, as its implementation writes them). Where `c·x` is not in use yet, moving c keeps it from being
    /// formed for this product alone (2y·y + 2x·y takes 2y·y and 2y·x: no 2x).
    /// Otherwise `scale_first` decides, and `c·y` is formed if it picks `y`.
    fn moved_scale(&mut self, c: Rational, y: Id, x: Id, cx: Id) -> Option<Id> {
        let c = self.constant(c);
        if self.depth[x.0 as usize] == self.depth[y.0 as usize] && self.used[cx.0 as usize] {
            let formed = [Node::Mul(c, y), Node::Mul(y, c)];
            if let Some(&cy) = formed.iter().find_map(|n| self.index.get(n)) {
                let product = [Node::Mul(cy, x), Node::Mul(x, cy)];
                return product.iter().find_map(|n| self.index.get(n)).copied();
            }
        }
        if self.scale_first(y, x) {
            let cy = self.mul(c, y);
            return Some(self.mul(cy, x));
        }
        None
    }

    /// Interns `n`, unless its commuted form `swapped` exists already: `a + b` and `b + a` are
    /// one node (exact in IEEE arithmetic), written in the order first met.
    fn commutative(&mut self, n: Node, swapped: Node) -> Id {
        if let Some(&id) = self.index.get(&swapped) {
            return id;
        }
        self.intern(n)
    }

    pub fn constant(&mut self, r: Rational) -> Id {
        self.intern(Node::Const(r))
    }

    pub fn int(&mut self, n: i128) -> Id {
        self.constant(Rational::int(n))
    }

    pub fn type_const(&mut self, c: TypeConst) -> Id {
        self.intern(Node::TypeConst(c))
    }

    pub fn bool_const(&mut self, b: bool) -> Id {
        self.intern(Node::BoolConst(b))
    }

    pub fn input(&mut self, param: usize, index: usize) -> Id {
        self.intern(Node::Input {
            param: param as u16,
            index: index as u16,
        })
    }

    pub fn as_const(&self, id: Id) -> Option<Rational> {
        match self.node(id) {
            Node::Const(r) => Some(*r),
            _ => None,
        }
    }

    pub fn as_bool(&self, id: Id) -> Option<bool> {
        match self.node(id) {
            Node::BoolConst(b) => Some(*b),
            _ => None,
        }
    }

    fn is_zero(&self, id: Id) -> bool {
        self.as_const(id).is_some_and(|r| r.is_zero())
    }

    fn neg_of(&self, id: Id) -> Option<Id> {
        match self.node(id) {
            Node::Neg(x) => Some(*x),
            _ => None,
        }
    }

    pub fn neg(&mut self, a: Id) -> Id {
        if let Some(r) = self.as_const(a).and_then(|r| r.checked_neg()) {
            return self.constant(r);
        }
        match self.node(a).clone() {
            Node::Neg(x) => x,
            // -(x - y) = y - x exactly.
            Node::Sub(x, y) => self.sub(y, x),
            _ => self.intern(Node::Neg(a)),
        }
    }

    pub fn add(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            if let Some(r) = x.checked_add(y) {
                return self.constant(r);
            }
        }
        if self.is_zero(a) {
            return b;
        }
        if self.is_zero(b) {
            return a;
        }
        if let Some(y) = self.neg_of(b) {
            return self.sub(a, y);
        }
        if let Some(x) = self.neg_of(a) {
            return self.sub(b, x);
        }
        self.commutative(Node::Add(a, b), Node::Add(b, a))
    }

    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            if let Some(r) = x.checked_sub(y) {
                return self.constant(r);
            }
        }
        if self.is_zero(b) {
            return a;
        }
        if self.is_zero(a) {
            return self.neg(b);
        }
        if a == b {
            return self.int(0);
        }
        if let Some(y) = self.neg_of(b) {
            return self.add(a, y);
        }
        if let Some(x) = self.neg_of(a) {
            // -x - b = -(x + b)
            let s = self.add(x, b);
            return self.neg(s);
        }
        self.intern(Node::Sub(a, b))
    }

    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            if let Some(r) = x.checked_mul(y) {
                return self.constant(r);
            }
        }
        for (k, o) in [(a, b), (b, a)] {
            if let Some(r) = self.as_const(k) {
                if r.is_zero() {
                    return k;
                }
                if r.is_one() {
                    return o;
                }
                if r.is_minus_one() {
                    return self.neg(o);
                }
            }
        }
        if let Some(x) = self.neg_of(a) {
            let m = self.mul(x, b);
            return self.neg(m);
        }
        if let Some(y) = self.neg_of(b) {
            let m = self.mul(a, y);
            return self.neg(m);
        }
        if let Some(r) = self.as_const(a) {
            if r.num() < 0 {
                let pos = self.constant(r.checked_neg().unwrap_or(r));
                let m = self.mul(pos, b);
                return self.neg(m);
            }
        }
        if let Some(r) = self.as_const(b) {
            if r.num() < 0 {
                let pos = self.constant(r.checked_neg().unwrap_or(r));
                let m = self.mul(a, pos);
                return self.neg(m);
            }
        }
        // c·(d·w) = (c·d)·w for constants c, d.
        for (k, o) in [(a, b), (b, a)] {
            if let (Some(c), Some((d, w))) = (self.as_const(k), self.split_pow2(o)) {
                if let Some(cd) = c.checked_mul(d) {
                    let cd = self.constant(cd);
                    return self.mul(cd, w);
                }
            }
        }
        // (c·x)·y with c a power of two: c goes with the factor `moved_scale` picks. The same
        // value, unless c·x or c·y overflows or is subnormal (c < 1) where the other is not.
        if self.as_const(b).is_none() && self.split_pow2(b).is_none() {
            if let Some((c, x)) = self.split_pow2(a) {
                if let Some(id) = self.moved_scale(c, b, x, a) {
                    return id;
                }
            }
        }
        if self.as_const(a).is_none() && self.split_pow2(a).is_none() {
            if let Some((c, y)) = self.split_pow2(b) {
                return match self.moved_scale(c, a, y, b) {
                    Some(id) => id,
                    None => self.commutative(Node::Mul(b, a), Node::Mul(a, b)),
                };
            }
        }
        self.commutative(Node::Mul(a, b), Node::Mul(b, a))
    }

    /// `Some((c, w))` for a node `c·w` (either order) with `c` a positive power of two.
    fn split_pow2(&self, id: Id) -> Option<(Rational, Id)> {
        if let Node::Mul(x, y) = self.node(id) {
            for (k, o) in [(*x, *y), (*y, *x)] {
                if let Some(r) = self.as_const(k) {
                    let pow2 = |n: i128| n > 0 && n.count_ones() == 1;
                    if pow2(r.num()) && pow2(r.den()) && self.as_const(o).is_none() {
                        return Some((r, o));
                    }
                }
            }
        }
        None
    }

    pub fn div(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            if !y.is_zero() {
                if let Some(r) = x.checked_div(y) {
                    return self.constant(r);
                }
            }
        }
        if let Some(r) = self.as_const(b) {
            if r.is_one() {
                return a;
            }
            if r.is_minus_one() {
                return self.neg(a);
            }
            // Division by a power of two is an exact multiplication.
            if !r.is_zero() && r.den() == 1 && (r.num().unsigned_abs().is_power_of_two()) {
                if let Some(inv) = Rational::new(1, r.num()) {
                    let c = self.constant(inv);
                    return self.mul(a, c);
                }
            }
        }
        if let Some(x) = self.neg_of(a) {
            let d = self.div(x, b);
            return self.neg(d);
        }
        if let Some(y) = self.neg_of(b) {
            let d = self.div(a, y);
            return self.neg(d);
        }
        self.intern(Node::Div(a, b))
    }

    pub fn call(&mut self, f: Func, args: Vec<Id>) -> Id {
        // Fold only where the result is exact.
        if let [a] = args[..] {
            if let Some(r) = self.as_const(a) {
                let exact = match f {
                    Func::Sqrt if r.is_zero() || r.is_one() => Some(r),
                    Func::Sin if r.is_zero() => Some(Rational::ZERO),
                    Func::Cos | Func::Exp if r.is_zero() => Some(Rational::ONE),
                    Func::Ln if r.is_one() => Some(Rational::ZERO),
                    Func::Abs => r.checked_neg().map(|n| if r.num() < 0 { n } else { r }),
                    _ => None,
                };
                if let Some(e) = exact {
                    return self.constant(e);
                }
            }
        }
        self.intern(Node::Call(f, args))
    }

    pub fn cmp(&mut self, op: CmpOp, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.bool_const(op.apply(x, y));
        }
        self.intern(Node::Cmp(op, a, b))
    }

    pub fn and(&mut self, a: Id, b: Id) -> Id {
        match (self.as_bool(a), self.as_bool(b)) {
            (Some(false), _) | (_, Some(false)) => self.bool_const(false),
            (Some(true), _) => b,
            (_, Some(true)) => a,
            _ => self.intern(Node::And(a, b)),
        }
    }

    pub fn or(&mut self, a: Id, b: Id) -> Id {
        match (self.as_bool(a), self.as_bool(b)) {
            (Some(true), _) | (_, Some(true)) => self.bool_const(true),
            (Some(false), _) => b,
            (_, Some(false)) => a,
            _ => self.intern(Node::Or(a, b)),
        }
    }

    pub fn not(&mut self, a: Id) -> Id {
        if let Some(v) = self.as_bool(a) {
            return self.bool_const(!v);
        }
        if let Node::Not(x) = self.node(a) {
            return *x;
        }
        self.intern(Node::Not(a))
    }

    pub fn is_finite(&mut self, a: Id) -> Id {
        if self.as_const(a).is_some() {
            return self.bool_const(true);
        }
        self.intern(Node::IsFinite(a))
    }

    /// `if cond { then } else { els }`, componentwise; returns one id per output.
    pub fn branch(&mut self, cond: Id, then: Vec<Id>, els: Vec<Id>) -> Vec<Id> {
        self.branch_marked(cond, then, els, false)
    }

    /// [`Graph::branch`], with the `then` arm marked cold or not.
    pub fn branch_marked(&mut self, cond: Id, then: Vec<Id>, els: Vec<Id>, cold: bool) -> Vec<Id> {
        match self.as_bool(cond) {
            Some(true) => return then,
            Some(false) => return els,
            None => {}
        }
        if then == els {
            return then;
        }
        let n = then.len();
        let b = self.intern(Node::Branch {
            cond,
            then,
            els,
            cold,
        });
        (0..n)
            .map(|i| self.intern(Node::Proj(b, i as u16)))
            .collect()
    }

    /// The nodes reachable from `roots`, through branch bodies too.
    pub fn reachable(&self, roots: &[Id]) -> Vec<bool> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<Id> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.0 as usize], true) {
                continue;
            }
            stack.extend(self.node(id).all_operands());
        }
        seen
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comparisons_of_constants_fold_by_value() {
        let mut g = Graph::default();
        let one = g.constant(Rational::ONE);
        let half = g.constant(Rational::new(1, 2).unwrap());
        let minus_third = g.constant(Rational::new(-1, 3).unwrap());
        for (op, a, b, want) in [
            (CmpOp::Le, one, half, false),
            (CmpOp::Gt, one, half, true),
            (CmpOp::Lt, minus_third, half, true),
            (CmpOp::Ge, minus_third, one, false),
        ] {
            let c = g.cmp(op, a, b);
            assert_eq!(g.as_bool(c), Some(want), "{op:?}");
        }
    }

    /// `Some(x)` for a node `c·x` with c the constant `r`.
    fn scaled(g: &Graph, id: Id, r: Rational) -> Option<Id> {
        match g.node(id) {
            Node::Mul(a, b) => [(*a, *b), (*b, *a)]
                .into_iter()
                .find(|(k, _)| g.as_const(*k) == Some(r))
                .map(|(_, o)| o),
            _ => None,
        }
    }

    /// The factors of a product node.
    fn factors(g: &Graph, id: Id) -> [Id; 2] {
        match g.node(id) {
            Node::Mul(a, b) => [*a, *b],
            n => panic!("not a product: {n:?}"),
        }
    }

    #[test]
    fn a_power_of_two_goes_with_the_factor_behind_fewer_calls() {
        let quarter = Rational::new(1, 4).unwrap();
        // h ‖ω‖/4 in both orders of building: the quarter goes with h, not with the square root.
        for h_first in [true, false] {
            let mut g = Graph::new();
            let (h, w) = if h_first {
                (g.input(0, 0), g.input(1, 0))
            } else {
                let w = g.input(1, 0);
                (g.input(0, 0), w)
            };
            let ww = g.mul(w, w);
            let len = g.call(Func::Sqrt, vec![ww]);
            let c = g.constant(quarter);
            for product in [
                {
                    let ch = g.mul(c, h);
                    g.mul(ch, len)
                },
                {
                    let cl = g.mul(c, len);
                    g.mul(h, cl)
                },
                {
                    let cl = g.mul(c, len);
                    g.mul(cl, h)
                },
            ] {
                let [a, b] = factors(&g, product);
                let scaled_h = [a, b]
                    .into_iter()
                    .any(|f| scaled(&g, f, quarter) == Some(h));
                assert!(
                    scaled_h,
                    "{:?} * {:?} (h first: {h_first})",
                    g.node(a),
                    g.node(b)
                );
            }
        }
    }

    #[test]
    fn between_factors_behind_as_many_calls_a_power_of_two_goes_with_the_later_built() {
        let two = Rational::int(2);
        let mut g = Graph::new();
        let x = g.input(0, 0);
        let y = g.input(0, 1);
        let c = g.constant(two);
        let cx = g.mul(c, x);
        let first = g.mul(cx, y);
        let cy = g.mul(c, y);
        let second = g.mul(x, cy);
        // 2xy is one node, built as (2y)·x, whichever factor came scaled.
        assert_eq!(first, second);
        let [a, b] = factors(&g, first);
        assert!([a, b].into_iter().any(|f| scaled(&g, f, two) == Some(y)));
    }

    #[test]
    fn with_both_factors_doubled_already_a_product_keeps_the_form_met_first() {
        let two = Rational::int(2);
        for x_scaled in [true, false] {
            let mut g = Graph::new();
            let x = g.input(0, 0);
            let y = g.input(0, 1);
            let c = g.constant(two);
            let cx = g.mul(c, x);
            let cy = g.mul(c, y);
            g.mul(cx, x);
            g.mul(cy, y);
            // Both 2x and 2y are formed and in use: the product is built as written, and the
            // other form of it, met later, is the same node.
            let (first, second) = if x_scaled {
                (g.mul(cx, y), g.mul(x, cy))
            } else {
                (g.mul(x, cy), g.mul(cx, y))
            };
            assert_eq!(first, second);
            let [a, b] = factors(&g, first);
            let doubled = if x_scaled { x } else { y };
            assert!(
                [a, b]
                    .into_iter()
                    .any(|f| scaled(&g, f, two) == Some(doubled)),
                "{:?} * {:?} (x scaled: {x_scaled})",
                g.node(a),
                g.node(b)
            );
            // Behind a call, a factor still gives the power of two to the other, formed or not.
            let len = g.call(Func::Sqrt, vec![y]);
            let cl = g.mul(c, len);
            let product = g.mul(cl, x);
            let [a, b] = factors(&g, product);
            assert!([a, b].into_iter().any(|f| scaled(&g, f, two) == Some(x)));
        }
    }

    #[test]
    fn a_power_of_two_is_not_given_to_a_factor_formed_for_one_product_alone() {
        // 2y·y, then (2x)·y with 2x read by nothing else: (2y)·x, which forms no 2x.
        let two = Rational::int(2);
        let mut g = Graph::new();
        let x = g.input(0, 0);
        let y = g.input(0, 1);
        let c = g.constant(two);
        let cy = g.mul(c, y);
        let square = g.mul(cy, y);
        let cx = g.mul(c, x);
        let product = g.mul(cx, y);
        let [a, b] = factors(&g, product);
        assert!(
            [a, b].into_iter().any(|f| f == cy),
            "{:?} * {:?}",
            g.node(a),
            g.node(b)
        );
        let reachable = g.reachable(&[square, product]);
        assert!(!reachable[cx.0 as usize]);
    }
}
