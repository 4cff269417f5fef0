//! The plan of a function body: which values get a `let`, where branches go, what is known
//! inside each arm, how constants are written, and what the code costs; a typed value that
//! each back end renders ([`crate::render`]).
//!
//! Nodes used more than once are bound with `let` once (the CSE); nodes used once are written in
//! place. A branch becomes one statement binding its values, and the nodes only one of its arms
//! needs are computed inside that arm, so untaken work is not done; what both arms compute, and
//! a branch that both may compute on some of their paths, is computed once before it
//! (`hoist.rs`), so that no branch is planned twice, except in the out-of-line arm of an
//! `unlikely` branch, which keeps what it shares with the likely one rather than put it on the
//! likely path (so a chain of such branches still doubles its code per level).
//!
//! Before that, a polynomial body may have its negations moved onto factors that are negated
//! anyway (`signs.rs`), which the graph's canonical form does not do.

mod cold;
mod constants;
mod count;
mod expr;
mod facts;
mod hoist;
mod range;
mod schedule;
mod signs;

use std::collections::BTreeSet;
use std::rc::Rc;

use quatspec_core::graph::{Graph, Id};
use quatspec_core::hash::FastMap;
use quatspec_core::layout::Layout;
use quatspec_core::model::{Func, Param, Type};

use crate::Scalar;

pub use constants::Written;
pub use count::OpCount;
pub use expr::{Arith, Logic, PExpr};
pub use facts::Resolver;

use constants::Constants;

/// A name the plan binds or reads: a temporary (`t3`), a parameter's component (`q_s`), a
/// scalar parameter, or a name bound by the caller ([`plan_bound`]).
pub type Name = Rc<str>;

/// The type of a value the plan passes between functions (an outlined arm's parameters and
/// results).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValType {
    Float,
    Bool,
}

/// A function body: how its parameters are unpacked, then the region computing its outputs.
pub struct Plan {
    pub unpack: Vec<Unpack>,
    pub body: Region,
}

/// How a parameter is unpacked before the body: a scalar that is read needs nothing (the
/// parameter's name is its value).
pub enum Unpack {
    /// Nothing reads the parameter: `let _ = p;`.
    Discard(Name),
    /// Its components by storage index (row-major for matrices), named where read.
    Components {
        param: Name,
        ty: Type,
        names: Vec<Option<Name>>,
    },
}

/// Statements, then the values the region computes.
pub struct Region {
    pub stmts: Vec<PStmt>,
    pub values: Vec<PExpr>,
}

/// A statement of a region.
pub enum PStmt {
    /// `let name = value;`.
    Let { name: Name, value: PExpr },
    /// The values of a branch bound to `names` (`None`: a value nothing reads here).
    Branch(Box<Branch>),
}

/// `if cond { then } else { els }` over several values. The `then` arm of an `unlikely`
/// branch runs out of line, as the function `cold` describes; `then` is its body.
pub struct Branch {
    pub names: Vec<Option<Name>>,
    pub cond: PExpr,
    pub then: Region,
    pub els: Region,
    pub cold: Option<Cold>,
}

/// An arm outlined as a function of its own, `#[cold]` and never inlined: its name, its
/// parameters (the names bound before the branch and the parameters' components that the arm
/// reads, in name order; the call passes each under the same name) and its results' types.
pub struct Cold {
    pub name: Name,
    pub params: Vec<(Name, ValType)>,
    pub results: Vec<ValType>,
}

impl Plan {
    /// The operations of the code (at a branch, its costlier arm, an `unlikely` arm left
    /// out; constants excluded).
    pub fn ops(&self) -> OpCount {
        self.body.ops()
    }

    /// The float functions the code calls.
    pub fn funcs(&self) -> BTreeSet<Func> {
        let mut out = BTreeSet::new();
        self.body.walk(&mut |e| {
            if let PExpr::Call(f, _) = e {
                out.insert(*f);
            }
        });
        out
    }

    /// Whether the code negates a comparison (`!(a >= b)`: true for a NaN operand as well,
    /// which is what the spec means by it, and which clippy's `neg_cmp_op_on_partial_ord`
    /// flags).
    pub fn negated_comparison(&self) -> bool {
        let mut any = false;
        self.body.walk(&mut |e| {
            any |= matches!(
                e,
                PExpr::Not {
                    comparison: true,
                    ..
                }
            );
        });
        any
    }

    /// Whether the code reads the name `name`.
    pub fn reads(&self, name: &str) -> bool {
        let mut any = false;
        self.body.walk(&mut |e| {
            any |= matches!(e, PExpr::Var(n) if &**n == name);
        });
        any
    }
}

impl Region {
    /// Calls `f` on every expression of the region and its arms, and on each of their
    /// subexpressions.
    pub fn walk(&self, f: &mut impl FnMut(&PExpr)) {
        for s in &self.stmts {
            match s {
                PStmt::Let { value, .. } => value.walk(f),
                PStmt::Branch(b) => {
                    b.cond.walk(f);
                    b.then.walk(f);
                    b.els.walk(f);
                }
            }
        }
        for v in &self.values {
            v.walk(f);
        }
    }
}

/// Plans the computation of `outputs` from the parameters.
pub fn plan(g: &Graph, outputs: &[Id], params: &[Param], layout: Layout, scalar: Scalar) -> Plan {
    plan_bound(g, outputs, params, layout, scalar, &[])
}

/// [`plan`], with the nodes of `bound` already computed, each in the variable named (the
/// code reads it and does not compute the node again).
pub fn plan_bound(
    g: &Graph,
    outputs: &[Id],
    params: &[Param],
    layout: Layout,
    scalar: Scalar,
    bound: &[(Id, Name)],
) -> Plan {
    // Nodes bound by the caller are named by their ids, which a rewritten body would not keep.
    let placed = bound.is_empty().then(|| signs::place(g, outputs)).flatten();
    let (g, outputs) = match &placed {
        Some((g, outputs)) => (g, &outputs[..]),
        None => (g, outputs),
    };
    let mut p = Planner::new(g, scalar);
    p.names.extend(bound.iter().cloned());
    // Every component named first; once the body is planned, those it reads are unpacked.
    p.name_inputs(params, layout);
    let body = p.region(outputs);
    let mut read = BTreeSet::new();
    body.walk(&mut |e| {
        if let PExpr::Input { param, index, .. } = e {
            read.insert((*param, *index));
        }
    });
    Plan {
        unpack: p.unpack(params, &read),
        body,
    }
}

/// The planner's state: the graph, what is bound by name where the code being planned runs,
/// and what is known there.
struct Planner<'g> {
    g: &'g Graph,
    scalar: Scalar,
    names: FastMap<Id, Name>,
    inputs: FastMap<(u16, u16), Name>,
    /// The names of parameters' components in storage order, per parameter.
    components: Vec<Vec<Name>>,
    counter: usize,
    /// Cold arms outlined so far (their names: `cold0`, `cold1`, ..).
    cold_count: usize,
    /// The conditions known inside the arm being planned (true in a `then` arm, false in an
    /// `else` arm, with what follows from them: `known`).
    facts: FastMap<Id, bool>,
    constants: Constants,
    /// Per branch, the branches that both its arms reach through any operand, whatever the
    /// conditions and the regions: those a region may hoist for it (`region_nodes`), found
    /// once.
    shared_below: FastMap<Id, Rc<[Id]>>,
}

impl<'g> Planner<'g> {
    fn new(g: &'g Graph, scalar: Scalar) -> Planner<'g> {
        Planner {
            g,
            scalar,
            names: FastMap::default(),
            inputs: FastMap::default(),
            components: Vec::new(),
            counter: 0,
            cold_count: 0,
            facts: FastMap::default(),
            constants: Constants::of(g, scalar),
            shared_below: FastMap::default(),
        }
    }

    /// Names every component of every parameter (`q_s`, ...; a scalar parameter by its own
    /// name), for the code that reads them.
    fn name_inputs(&mut self, params: &[Param], layout: Layout) {
        for (pi, p) in params.iter().enumerate() {
            let names = quatspec_core::check::names::component_names(&p.name, p.ty);
            // The mathematical component held at each storage index.
            let name_at = |index: usize| -> Name {
                let name = match p.ty {
                    Type::Scalar | Type::Bool => &p.name,
                    Type::Quat => &names[layout.component_at(index)],
                    Type::Mat4 => {
                        let (i, j) = (index / 4, index % 4);
                        &names[layout.component_at(i) * 4 + layout.component_at(j)]
                    }
                    _ => &names[index],
                };
                Name::from(name.as_str())
            };
            let all: Vec<Name> = (0..p.ty.components()).map(name_at).collect();
            for (index, n) in all.iter().enumerate() {
                self.inputs.insert((pi as u16, index as u16), n.clone());
            }
            self.components.push(all);
        }
    }

    /// How each parameter is unpacked, given the components the body reads (as parameter and
    /// storage index).
    fn unpack(&self, params: &[Param], read: &BTreeSet<(u16, u16)>) -> Vec<Unpack> {
        let mut out = Vec::new();
        for (pi, p) in params.iter().enumerate() {
            let names: Vec<Option<Name>> = self.components[pi]
                .iter()
                .enumerate()
                .map(|(i, n)| read.contains(&(pi as u16, i as u16)).then(|| n.clone()))
                .collect();
            let param = Name::from(p.name.as_str());
            if names.iter().all(Option::is_none) {
                out.push(Unpack::Discard(param));
            } else if !matches!(p.ty, Type::Scalar | Type::Bool) {
                out.push(Unpack::Components {
                    param,
                    ty: p.ty,
                    names,
                });
            }
        }
        out
    }

    fn fresh(&mut self) -> Name {
        let name = Name::from(format!("t{}", self.counter));
        self.counter += 1;
        name
    }

    fn bound(&self, id: Id) -> bool {
        self.names.contains_key(&id) || self.g.node(id).is_leaf()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quatspec_core::model::CmpOp;
    use quatspec_core::rational::Rational;

    #[test]
    #[should_panic(expected = "which the function has not unpacked")]
    fn an_input_of_no_parameter_is_a_loud_bug() {
        // A graph that reads parameter 0 of a function without parameters: the plan cannot
        // name the component, and says so instead of writing a NaN in its place.
        let mut g = Graph::new();
        let x = g.input(0, 0);
        plan(&g, &[x], &[], Layout::Sv, Scalar::F64);
    }

    #[test]
    fn counts_and_calls_come_from_the_plan() {
        // sqrt(x) * sqrt(x) + 1 > 0: the square root once (bound by name), a product, a sum
        // and a comparison; the constant 1 costs nothing.
        let mut g = Graph::new();
        let x = g.input(0, 0);
        let r = g.call(Func::Sqrt, vec![x]);
        let p = g.mul(r, r);
        let one = g.constant(Rational::new(1, 1).unwrap());
        let s = g.add(p, one);
        let zero = g.constant(Rational::new(0, 1).unwrap());
        let c = g.cmp(CmpOp::Gt, s, zero);
        let params = [Param {
            name: "x".into(),
            ty: Type::Scalar,
            pos: Default::default(),
        }];
        let p = plan(&g, &[c], &params, Layout::Sv, Scalar::F64);
        let ops = p.ops();
        assert_eq!((ops.call, ops.mul, ops.add, ops.cmp), (1, 1, 1, 1));
        assert_eq!(p.funcs().into_iter().collect::<Vec<_>>(), vec![Func::Sqrt]);
        assert!(matches!(p.body.stmts.as_slice(), [PStmt::Let { .. }]));
        assert!(p.reads("t0") && !p.negated_comparison());
    }

    #[test]
    fn a_doubled_name_is_a_sum_and_a_doubled_expression_a_product() {
        // 2·x is written x + x; 2·(x·y), whose x·y is written in place, stays a product
        // (x·y + x·y would compute x·y twice).
        let mut g = Graph::new();
        let [x, y] = [0, 1].map(|i| g.input(0, i));
        let two = g.constant(Rational::int(2));
        let doubled = g.mul(two, x);
        let xy = g.mul(x, y);
        let doubled_product = g.mul(two, xy);
        let params = [Param {
            name: "v".into(),
            ty: Type::Vec3,
            pos: Default::default(),
        }];
        let ops = |root| plan(&g, &[root], &params, Layout::Sv, Scalar::F64).ops();
        assert_eq!((ops(doubled).add, ops(doubled).mul), (1, 0));
        assert_eq!((ops(doubled_product).add, ops(doubled_product).mul), (0, 2));
    }
}
