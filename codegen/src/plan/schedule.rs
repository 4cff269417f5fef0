//! The statements of a region ([`Planner::region`]): which nodes get a `let`, in what order,
//! and the branches with their arms planned under what each arm knows.

use std::collections::BTreeSet;

use quatspec_core::graph::{Id, Node};
use quatspec_core::hash::{FastMap, FastSet};
use quatspec_core::model::Func;

use super::{Branch, Name, PStmt, Planner, Region};

/// The order in which a region computes its nodes, and which of them are bound by name.
struct Order {
    /// The region's nodes (by the order found).
    in_s: FastMap<Id, usize>,
    /// Its nodes in the order computed.
    topo: Vec<Id>,
    /// The nodes bound by name: those read more than once, and those that must be computed
    /// before a branch or a call.
    bound: FastSet<Id>,
}

impl Planner<'_> {
    /// The plan of the computation of `roots` given what is bound so far.
    pub(super) fn region(&mut self, roots: &[Id]) -> Region {
        let roots: Vec<Id> = roots.iter().map(|&r| self.resolve(r)).collect();
        let order = self.order(&roots);
        let mut stmts = Vec::new();
        for &id in &order.topo {
            match self.g.node(id) {
                Node::Proj(..) => {}
                Node::Branch { .. } => {
                    let b = self.branch(id, &order.in_s);
                    stmts.push(PStmt::Branch(Box::new(b)));
                }
                _ if order.bound.contains(&id) => {
                    let value = self.expr(id);
                    let name = self.fresh();
                    self.names.insert(id, name.clone());
                    stmts.push(PStmt::Let { name, value });
                }
                _ => {}
            }
        }
        let values = roots.iter().map(|&r| self.expr(r)).collect();
        Region { stmts, values }
    }

    /// The branch `id` of a region whose nodes are `in_s`: its condition, each arm planned with
    /// what the condition tells there, and the names of the values the region reads.
    fn branch(&mut self, id: Id, in_s: &FastMap<Id, usize>) -> Branch {
        let Node::Branch {
            cond,
            then,
            els,
            cold,
        } = self.g.node(id).clone()
        else {
            unreachable!(
                "quatspec-codegen: node {} planned as a branch is none",
                id.0
            )
        };
        let c = self.expr(cond);
        let saved = self.names.clone();
        let facts = self.facts.clone();
        self.learn(cond, true);
        let then_region = self.region(&then);
        self.facts = facts.clone();
        self.names = saved.clone();
        self.learn(cond, false);
        let els_region = self.region(&els);
        self.facts = facts;
        self.names = saved.clone();
        let names: Vec<Option<Name>> = (0..then.len())
            .map(|i| {
                let proj = self
                    .g
                    .nodes()
                    .iter()
                    .position(|n| *n == Node::Proj(id, i as u16));
                proj.map(|p| Id(p as u32))
                    .filter(|p| in_s.contains_key(p))
                    .map(|p| {
                        let name = self.fresh();
                        self.names.insert(p, name.clone());
                        name
                    })
            })
            .collect();
        let cold = cold.then(|| self.outline(&then, &then_region, &saved));
        Branch {
            names,
            cond: c,
            then: then_region,
            els: els_region,
            cold,
        }
    }

    /// The order of the region computing `roots`, and the nodes it binds by name.
    fn order(&mut self, roots: &[Id]) -> Order {
        let (mut in_s, mut order_seen) = self.region_nodes(roots, &[]);
        // The outputs of a branch this region computes are bound by its `let (..)` pattern, so
        // arms further on read them from there instead of computing the branch again.
        let mut arm_reads: Vec<(Id, BTreeSet<Id>)> = Vec::new();
        for &id in &order_seen {
            if let Node::Branch {
                cond, then, els, ..
            } = self.g.node(id).clone()
            {
                let mut reads = self.in_arm(cond, true, |p| p.reached(&then, &[&in_s]));
                reads.extend(self.in_arm(cond, false, |p| p.reached(&els, &[&in_s])));
                arm_reads.push((id, reads));
            }
        }
        let deep: BTreeSet<Id> = arm_reads.iter().flat_map(|(_, r)| r).copied().collect();
        for (i, n) in self.g.nodes().iter().enumerate() {
            if let Node::Proj(b, _) = n {
                let p = Id(i as u32);
                if deep.contains(&p)
                    && in_s.contains_key(b)
                    && !self.bound(p)
                    && !in_s.contains_key(&p)
                {
                    in_s.insert(p, order_seen.len());
                    order_seen.push(p);
                }
            }
        }
        // Nodes of this region that a branch arm uses must be computed before the branch.
        let mut extra: FastMap<Id, Vec<Id>> = FastMap::default();
        let mut force: BTreeSet<Id> = BTreeSet::new();
        for (id, reads) in &arm_reads {
            let deps: Vec<Id> = reads
                .iter()
                .copied()
                .filter(|n| in_s.contains_key(n))
                .collect();
            force.extend(deps.iter().copied());
            extra.insert(*id, deps);
        }
        let mut uses: FastMap<Id, usize> = FastMap::default();
        for &id in &order_seen {
            for o in self.reads(id) {
                if in_s.contains_key(&o) {
                    *uses.entry(o).or_default() += 1;
                }
            }
        }
        for r in roots {
            if in_s.contains_key(r) {
                *uses.entry(*r).or_default() += 1;
            }
        }
        // Topological order, deterministic: depth-first from the roots in order.
        let mut topo: Vec<Id> = Vec::new();
        let mut done: BTreeSet<Id> = BTreeSet::new();
        for &r in roots {
            self.topo(r, &in_s, &extra, &mut done, &mut topo);
        }
        // Then the work that waits for fewer library calls (sin, exp, ...) first: a node's
        // level is the number of calls on its longest path from the inputs, and the stable
        // sort by level keeps the order topological (an operand's level is at most its
        // user's, and equal levels keep their order). Every float register is caller-saved,
        // so the compiler keeps the code on each side of a call where it is written: the
        // n + z of from_rotation_vector's sin(n/2)/(n + z), written inside the expression
        // after the sincos, was added after it, on the way to the division. The operands of a
        // node at a higher level than theirs are bound by name, so that they are computed
        // before the call instead of inside the expression after it.
        let mut levels: FastMap<Id, u32> = FastMap::default();
        let mut calling: FastSet<Id> = FastSet::default();
        for &id in &topo {
            if self.level(id, &in_s, &extra, &mut levels) {
                calling.insert(id);
            }
        }
        if levels.values().any(|&l| l > 0) {
            for &id in &topo {
                for o in self.scheduled_operands(id, &extra) {
                    let below = levels.get(&o).is_some_and(|&l| l < levels[&id]);
                    if below && !self.g.node(o).is_leaf() && !self.is_constant(o) {
                        force.insert(o);
                    }
                }
            }
            // Work that no node of a higher level waits for goes after the calls, not before
            // them: in front of a call it only lengthens what is live across it, and the
            // compiler spills it there even where the call sits in a branch not taken (log's
            // atan, on the way to the output only, was computed before the branch of its ln
            // call, and its terms were stored around that branch). A node
            // feeds a higher level where one of its users is at a higher level or feeds one.
            let max_level = levels.values().copied().max().unwrap_or(0);
            let mut feeds_higher: FastSet<Id> = FastSet::default();
            for &id in topo.iter().rev() {
                let level = levels[&id];
                let above = feeds_higher.contains(&id);
                for o in self.scheduled_operands(id, &extra) {
                    if levels.get(&o).is_some_and(|&l| l < level) || above {
                        feeds_higher.insert(o);
                    }
                }
            }
            // Only work without a call of its own moves: a call (or a branch whose arm calls)
            // that feeds only the output keeps its level, so that the ln of log, at level 1,
            // stays before a call of level 2 (the atan).
            let key = |id: &Id| {
                let level = levels[id];
                if level < max_level && !feeds_higher.contains(id) && !calling.contains(id) {
                    max_level + 1
                } else {
                    level
                }
            };
            topo.sort_by_cached_key(key);
        }
        let bound = topo
            .iter()
            .copied()
            .filter(|id| uses.get(id).copied().unwrap_or(0) > 1 || force.contains(id))
            .collect();
        Order { in_s, topo, bound }
    }

    /// The number of library calls on the longest path to `id` within the region `in_s`
    /// (nodes bound before it count 0); a branch whose arms call one counts as a call. Its
    /// operands' levels are in `levels` (the region's topological order). Whether `id` itself
    /// calls (`calls_itself`).
    fn level(
        &self,
        id: Id,
        in_s: &FastMap<Id, usize>,
        extra: &FastMap<Id, Vec<Id>>,
        levels: &mut FastMap<Id, u32>,
    ) -> bool {
        let below = self
            .scheduled_operands(id, extra)
            .iter()
            .filter_map(|o| levels.get(o))
            .max()
            .copied()
            .unwrap_or(0);
        let calls = self.calls_itself(id, in_s);
        levels.insert(id, below + u32::from(calls));
        calls
    }

    /// Whether `id` is a library call, or a branch whose arms call one (outside `in_s`).
    fn calls_itself(&self, id: Id, in_s: &FastMap<Id, usize>) -> bool {
        match self.g.node(id) {
            Node::Call(f, _) => is_library_call(*f),
            Node::Branch { then, els, .. } => {
                let mut arms = then.clone();
                arms.extend(els);
                self.calls_within(&arms, in_s)
            }
            _ => false,
        }
    }

    /// What must be computed before `id` in its region: its eager operands, and for a branch
    /// the region's nodes its arms read (`extra`).
    fn scheduled_operands(&self, id: Id, extra: &FastMap<Id, Vec<Id>>) -> Vec<Id> {
        let mut operands = self.reads(id);
        operands.extend(extra.get(&id).into_iter().flatten());
        operands
    }

    /// Whether computing `roots` (outside the region `in_s` and the names bound) calls a
    /// library function.
    fn calls_within(&self, roots: &[Id], in_s: &FastMap<Id, usize>) -> bool {
        let mut seen = BTreeSet::new();
        let mut stack: Vec<Id> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if self.bound(id) || in_s.contains_key(&id) || !seen.insert(id) {
                continue;
            }
            let node = self.g.node(id);
            if matches!(node, Node::Call(f, _) if is_library_call(*f)) {
                return true;
            }
            stack.extend(node.all_operands());
        }
        false
    }

    fn topo(
        &self,
        id: Id,
        in_s: &FastMap<Id, usize>,
        extra: &FastMap<Id, Vec<Id>>,
        done: &mut BTreeSet<Id>,
        out: &mut Vec<Id>,
    ) {
        if !in_s.contains_key(&id) || done.contains(&id) {
            return;
        }
        done.insert(id);
        for o in self.reads(id) {
            self.topo(o, in_s, extra, done, out);
        }
        if let Some(deps) = extra.get(&id) {
            for &d in deps {
                self.topo(d, in_s, extra, done, out);
            }
        }
        out.push(id);
    }
}

/// Whether generated code calls `f` in the math library, rather than computing it in a few
/// instructions (sqrt, abs, min, max). The f32 acos is an inline kernel, but a long computation
/// that everything after it waits for all the same.
fn is_library_call(f: Func) -> bool {
    match f {
        Func::Sin | Func::Cos | Func::Exp | Func::Ln | Func::Acos => true,
        Func::Atan | Func::Atan2 | Func::Powf => true,
        Func::Sqrt | Func::Abs | Func::Min | Func::Max => false,
    }
}
