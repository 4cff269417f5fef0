//! What is known where the code being planned runs: the conditions an enclosing arm decides
//! ([`Planner::learn`]), what follows from them and from constants ([`Planner::known`]), and
//! the node an id then stands for ([`Planner::resolve`]).

use quatspec_core::graph::{Graph, Id, Node};

use super::Planner;
use crate::Scalar;

/// The nodes that ids stand for in the code of a scalar type: through the outputs of branches
/// whose conditions the type decides (a formula chosen by type, `single_precision()`) and `&`
/// and `|` with an operand the type decides.
pub struct Resolver<'g>(Planner<'g>);

impl<'g> Resolver<'g> {
    /// The resolver of `g`'s nodes in the code of `scalar`: the constants that decide its
    /// branches are found once, here.
    pub fn new(g: &'g Graph, scalar: Scalar) -> Resolver<'g> {
        Resolver(Planner::new(g, scalar))
    }

    /// The node that `id` stands for.
    pub fn resolve(&self, id: Id) -> Id {
        self.0.resolve(id)
    }
}

impl Planner<'_> {
    /// Records that `cond` is `value` where the code being planned runs, with what follows:
    /// the operand of a negation, both sides of a true `&` and of a false `|`.
    pub(super) fn learn(&mut self, cond: Id, value: bool) {
        // Once per fact: a chain of `c1 = c0 && c0` reaches c0 on every path.
        if self.facts.insert(cond, value) == Some(value) {
            return;
        }
        match self.g.node(cond) {
            Node::Not(a) => self.learn(*a, !value),
            Node::And(a, b) if value => {
                let (a, b) = (*a, *b);
                self.learn(a, true);
                self.learn(b, true);
            }
            Node::Or(a, b) if !value => {
                let (a, b) = (*a, *b);
                self.learn(a, false);
                self.learn(b, false);
            }
            _ => {}
        }
    }

    /// Runs `f` with `cond` known to be `value`, as inside that arm of a branch on it.
    pub(super) fn in_arm<T>(&mut self, cond: Id, value: bool, f: impl FnOnce(&mut Self) -> T) -> T {
        let facts = self.facts.clone();
        self.learn(cond, value);
        let out = f(self);
        self.facts = facts;
        out
    }

    /// The node that `id` stands for where the code being planned runs: the output of a branch
    /// that an enclosing arm decides is that of the arm that runs, and `&` (`|`) with an
    /// operand known to be true (false) is its other operand. A node bound by name stays.
    pub(super) fn resolve(&self, mut id: Id) -> Id {
        while !self.names.contains_key(&id) {
            id = match self.g.node(id) {
                Node::Proj(b, i) => match (self.g.node(*b), self.known_branch(*b)) {
                    (Node::Branch { then, .. }, Some(true)) => then[*i as usize],
                    (Node::Branch { els, .. }, Some(false)) => els[*i as usize],
                    _ => return id,
                },
                Node::And(a, b) | Node::Or(a, b) => {
                    let neutral = matches!(self.g.node(id), Node::And(..));
                    if self.known(*a) == Some(neutral) {
                        *b
                    } else if self.known(*b) == Some(neutral) {
                        *a
                    } else {
                        return id;
                    }
                }
                _ => return id,
            };
        }
        id
    }

    /// The value of the condition of branch `b`, if an enclosing arm decides it.
    pub(super) fn known_branch(&self, b: Id) -> Option<bool> {
        match self.g.node(b) {
            Node::Branch { cond, .. } => self.known(*cond),
            _ => None,
        }
    }

    /// The value of `cond` where the code being planned runs, if an enclosing arm decides it.
    pub(super) fn known(&self, cond: Id) -> Option<bool> {
        self.known_within(cond, 8)
    }

    /// `known`, looking through at most `depth` negations, `&` and `|` (so that its time stays
    /// bounded where they share operands).
    fn known_within(&self, cond: Id, depth: u32) -> Option<bool> {
        if let Some(v) = self.facts.get(&cond) {
            return Some(*v);
        }
        if let Node::BoolConst(v) = self.g.node(cond) {
            return Some(*v);
        }
        // A comparison of constants whose values the generator knows in this scalar type, such
        // as `eps() > 1e-10`: the graph, shared by both types, keeps it, and each type's code
        // takes its own arm (a formula chosen by type).
        if let Node::Cmp(op, a, b) = self.g.node(cond) {
            if let (Some(x), Some(y)) = (self.constant_value(*a), self.constant_value(*b)) {
                return Some(op.apply(x, y));
            }
        }
        // `!`, `&` and `|` are looked through with no facts too: their operands may be
        // comparisons decided by type (`!single_precision()`, `single_precision() && x > 0`).
        if depth == 0 {
            return None;
        }
        let known = |a: Id| self.known_within(a, depth - 1);
        match self.g.node(cond) {
            Node::Not(a) => known(*a).map(|v| !v),
            // `&` is false if either side is, true if both are; `|` the other way round.
            Node::And(a, b) | Node::Or(a, b) => {
                let absorbing = matches!(self.g.node(cond), Node::Or(..));
                let (x, y) = (known(*a), known(*b));
                if x == Some(absorbing) || y == Some(absorbing) {
                    Some(absorbing)
                } else {
                    x.zip(y).map(|_| !absorbing)
                }
            }
            _ => None,
        }
    }
}
