//! Which nodes a region computes where it runs ([`Planner::region_nodes`]): those its code
//! reads, and what both arms of one of its branches compute, hoisted before the branch.

use std::collections::hash_map::Entry;
use std::collections::BTreeSet;
use std::rc::Rc;

use quatspec_core::graph::{Id, Node};
use quatspec_core::hash::{FastMap, FastSet};

use super::Planner;

impl Planner<'_> {
    /// The nodes a region computing `roots` computes where the code runs now, in the order
    /// found: those the code reads, without entering branch arms, not past names bound or the
    /// nodes of the enclosing regions (`outer`), the nodes that both arms of one of its
    /// branches compute, and the branches that both may compute (except for an `unlikely`
    /// branch's arms).
    pub(super) fn region_nodes(
        &mut self,
        roots: &[Id],
        outer: &[&FastMap<Id, usize>],
    ) -> (FastMap<Id, usize>, Vec<Id>) {
        let mut in_s: FastMap<Id, usize> = FastMap::default();
        let mut order_seen: Vec<Id> = Vec::new();
        let mut stack: Vec<Id> = roots.iter().rev().map(|&r| self.resolve(r)).collect();
        while let Some(id) = stack.pop() {
            if self.stops(id, &in_s, outer) {
                continue;
            }
            in_s.insert(id, order_seen.len());
            order_seen.push(id);
            for o in self.reads(id).into_iter().rev() {
                stack.push(o);
            }
        }
        // A node that both arms of a branch compute (outside their own nested branches) is
        // computed on every path through the branch: it is computed once, before it. Left in
        // the arms, it would be written twice and make both arms large, so that the compiler
        // keeps a jump (which mispredicts on random data, as slerp_shortest's sign choice did)
        // instead of selecting between cheap values.
        let mut k = 0;
        while k < order_seen.len() {
            let id = order_seen[k];
            k += 1;
            if let Node::Branch {
                cond,
                then,
                els,
                cold,
            } = self.g.node(id).clone()
            {
                let a = self.in_arm(cond, true, |p| p.eager_reach(&then, &in_s, outer));
                let b = self.in_arm(cond, false, |p| p.eager_reach(&els, &in_s, outer));
                let both: Vec<Id> = a.intersection(&b).copied().collect();
                self.hoist(&both, &mut in_s, &mut order_seen, outer);
                // And a branch that both arms may compute somewhere, each in a nested arm at
                // least: left there, it would be written in both arms, and a chain of such
                // branches, each reading the one before, doubles the code at every step
                // (`a_chain_of_branches_each_read_by_both_arms_is_emitted_once_each`). Hoisted,
                // it is computed on the paths that do not need it too. One at a time, the last
                // in the graph's order first (no other such branch reaches it): the branches
                // that both arms reach only through it are then inside it. A branch the
                // conditions here decide is left to the arms, which read its arm's values.
                // Not for an `unlikely` branch: its arm runs out of line, and what the arm
                // shares with the other stays there rather than run on the likely path.
                // Only where one of the branches both arms may reach is undecided here (the
                // walks below find none where what is known decides them all).
                let candidates = self.shared_below(id);
                let live = candidates.iter().any(|&c| self.known_branch(c).is_none());
                if cold || !live {
                    continue;
                }
                loop {
                    let deep_a = self.in_arm(cond, true, |p| p.branches_read(&then, &in_s, outer));
                    let deep_b = self.in_arm(cond, false, |p| p.branches_read(&els, &in_s, outer));
                    let shared = deep_a.intersection(&deep_b).copied().max();
                    match shared {
                        Some(c) => self.hoist(&[c], &mut in_s, &mut order_seen, outer),
                        None => break,
                    }
                }
            }
        }
        (in_s, order_seen)
    }

    /// Adds the nodes `hoisted` to a region (its nodes `in_s`, in the order found), with what
    /// they read there: the arms they come from may read less of them (what their conditions
    /// decide), and a hoisted node is computed where those conditions are not known.
    fn hoist(
        &self,
        hoisted: &[Id],
        in_s: &mut FastMap<Id, usize>,
        order_seen: &mut Vec<Id>,
        outer: &[&FastMap<Id, usize>],
    ) {
        let mut read: Vec<Id> = Vec::new();
        for &c in hoisted {
            if let Entry::Vacant(e) = in_s.entry(c) {
                e.insert(order_seen.len());
                order_seen.push(c);
                read.extend(self.reads(c));
            }
        }
        while let Some(c) = read.pop() {
            if self.bound(c) || outer.iter().any(|m| m.contains_key(&c)) {
                continue;
            }
            if let Entry::Vacant(e) = in_s.entry(c) {
                e.insert(order_seen.len());
                order_seen.push(c);
                read.extend(self.reads(c));
            }
        }
    }

    /// The nodes the code of `id` reads, each as it stands here (`resolve`): none for a
    /// condition an enclosing arm decides (written as `true` or `false`), x and the bounds
    /// for a range tested on the bits (`open_range`), else the node's eager operands.
    pub(super) fn reads(&self, id: Id) -> Vec<Id> {
        let node = self.g.node(id);
        if !node.is_leaf() && self.known(id).is_some() {
            return Vec::new();
        }
        let operands = match self.open_range(id) {
            Some((x, lo, hi)) => vec![x, lo, hi],
            None => node.eager_operands(),
        };
        operands.into_iter().map(|o| self.resolve(o)).collect()
    }

    /// The nodes that the code computing `roots` reads where it runs now, as it will be
    /// planned: the region's nodes (`region_nodes`), the nodes of the enclosing regions
    /// (`outer`) that they read, and the same for the arms of its branches, each arm with what
    /// its branch's condition tells there and inside the region, whose nodes it then reads.
    pub(super) fn reached(&mut self, roots: &[Id], outer: &[&FastMap<Id, usize>]) -> BTreeSet<Id> {
        let (nodes, order) = self.region_nodes(roots, outer);
        let is_outer = |id: &Id| outer.iter().any(|m| m.contains_key(id));
        let mut out: BTreeSet<Id> = roots
            .iter()
            .map(|&r| self.resolve(r))
            .filter(|r| is_outer(r))
            .collect();
        for &id in &order {
            out.insert(id);
            out.extend(self.reads(id).into_iter().filter(|o| is_outer(o)));
        }
        let mut inner = outer.to_vec();
        inner.push(&nodes);
        for &id in &order {
            if let Node::Branch {
                cond, then, els, ..
            } = self.g.node(id).clone()
            {
                out.extend(self.in_arm(cond, true, |p| p.reached(&then, &inner)));
                out.extend(self.in_arm(cond, false, |p| p.reached(&els, &inner)));
            }
        }
        out
    }

    /// The branches that both arms of branch `b` reach through any operand, whatever the
    /// conditions and the regions (`shared_below`).
    fn shared_below(&mut self, b: Id) -> Rc<[Id]> {
        if let Some(v) = self.shared_below.get(&b) {
            return v.clone();
        }
        let v: Rc<[Id]> = match self.g.node(b) {
            Node::Branch { then, els, .. } => {
                let a = self.branches_reached(then);
                let e = self.branches_reached(els);
                a.intersection(&e).copied().collect()
            }
            _ => Rc::from(Vec::new()),
        };
        self.shared_below.insert(b, v.clone());
        v
    }

    /// Branches that the code computing `roots` reads where it runs now, at any depth: each
    /// node taken with what it reads (`reads`: a decided branch is its arm's value, a decided
    /// condition reads nothing), and the arms of the branches found each with what its
    /// condition tells, short of names bound and of the nodes of `region` and of the enclosing
    /// regions (`outer`). Each node is taken once, in the first arm it is found in, where it
    /// may read less than it does where it is planned (which is that arm or a region around
    /// it, where less is known): so every branch found is read, though not every branch read
    /// is found, and the walk stays linear in the graph.
    fn branches_read(
        &mut self,
        roots: &[Id],
        region: &FastMap<Id, usize>,
        outer: &[&FastMap<Id, usize>],
    ) -> BTreeSet<Id> {
        let mut seen: FastSet<Id> = FastSet::default();
        let mut out = BTreeSet::new();
        self.branches_read_into(roots, region, outer, &mut seen, &mut out);
        out
    }

    fn branches_read_into(
        &mut self,
        roots: &[Id],
        region: &FastMap<Id, usize>,
        outer: &[&FastMap<Id, usize>],
        seen: &mut FastSet<Id>,
        out: &mut BTreeSet<Id>,
    ) {
        let mut found: Vec<Id> = Vec::new();
        let mut stack: Vec<Id> = roots.iter().map(|&r| self.resolve(r)).collect();
        while let Some(id) = stack.pop() {
            if self.stops(id, region, outer) || !seen.insert(id) {
                continue;
            }
            if matches!(self.g.node(id), Node::Branch { .. }) {
                out.insert(id);
                found.push(id);
            }
            stack.extend(self.reads(id));
        }
        for b in found {
            if let Node::Branch {
                cond, then, els, ..
            } = self.g.node(b).clone()
            {
                self.in_arm(cond, true, |p| {
                    p.branches_read_into(&then, region, outer, seen, out)
                });
                self.in_arm(cond, false, |p| {
                    p.branches_read_into(&els, region, outer, seen, out)
                });
            }
        }
    }

    /// The branches reached from `roots` through any operand and arm.
    fn branches_reached(&self, roots: &[Id]) -> BTreeSet<Id> {
        let mut seen: FastSet<Id> = FastSet::default();
        let mut out = BTreeSet::new();
        let mut stack: Vec<Id> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if !seen.insert(id) {
                continue;
            }
            let node = self.g.node(id);
            if matches!(node, Node::Branch { .. }) {
                out.insert(id);
            }
            stack.extend(node.all_operands());
        }
        out
    }

    /// Whether a walk of a region stops at `id`: a name bound, or a node of the region
    /// (`region`) or of those enclosing it (`outer`).
    fn stops(&self, id: Id, region: &FastMap<Id, usize>, outer: &[&FastMap<Id, usize>]) -> bool {
        self.bound(id) || region.contains_key(&id) || outer.iter().any(|m| m.contains_key(&id))
    }

    /// The nodes computed whenever `roots` are: reachable through eager operands, not bound
    /// and not in `region` already.
    fn eager_reach(
        &self,
        roots: &[Id],
        region: &FastMap<Id, usize>,
        outer: &[&FastMap<Id, usize>],
    ) -> BTreeSet<Id> {
        let mut seen = BTreeSet::new();
        let mut stack: Vec<Id> = roots.iter().map(|&r| self.resolve(r)).collect();
        while let Some(id) = stack.pop() {
            if self.stops(id, region, outer) || !seen.insert(id) {
                continue;
            }
            stack.extend(self.reads(id));
        }
        seen
    }
}
