//! Numeric comparison of two expansions of the spec in f64, on the hard and random cases of
//! [`crate::cases`], and the check it makes: passed, failed, or a finding of the table with
//! where it does hold ([`crate::conditions::holds_when`]).

use quatspec_core::eval::eval;
use quatspec_core::expand::Expanded;
use quatspec_core::{Layout, Spec};

use crate::cases::{param_kinds, store, Cases};
use crate::conditions::{self, holds_when, Cutoff};
use crate::{enough_defined, error, with_defined_note};
use crate::{Check, Counterexample, Input, Options, Scalar, Status, Subject};

/// The number of arithmetic nodes an output needs: the length of the longest chain of
/// roundings is at most this.
fn op_nodes(x: &Expanded) -> usize {
    let reach = x.graph.reachable(&x.outputs);
    x.graph
        .nodes()
        .iter()
        .zip(reach)
        .filter(|(n, r)| *r && !n.is_leaf())
        .count()
}

/// What a numeric comparison of two expansions measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Mode {
    /// Their values; a case where the left side is not finite and the right one NaN is
    /// undefined.
    Values,
    /// Their values where the left side is finite (a literal form against its function).
    ValuesWhereLhsFinite,
    /// Only whether the left side is finite wherever the right one is: a literal form that is
    /// 0/0 or overflows where its function has a value fails on that part of its domain.
    LhsFiniteWhereRhsFinite,
}

/// How a comparison judges a case: its mode, with the two sides swapped or not.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Judge {
    pub swap: bool,
    pub mode: Mode,
}

/// What one comparison found.
pub(crate) struct Stats {
    pub cases: usize,
    /// Cases a condition accepted (all of them without one).
    pub accepted: usize,
    pub undefined: usize,
    pub failures: usize,
    pub max_error: f64,
    pub tolerance: f64,
    pub counterexample: Option<Counterexample>,
}

/// Two expansions of the parameters of entry `idx`, to compare numerically on one layout.
pub(crate) struct Comparison<'a> {
    pub spec: &'a Spec,
    pub idx: usize,
    pub layout: Layout,
    pub lhs: &'a Expanded,
    pub rhs: &'a Expanded,
    pub mode: Mode,
}

impl Comparison<'_> {
    /// Compares the two sides on the cases, restricted by `cond` if given (then with its
    /// cut-off, [`Cutoff`]).
    pub fn run(&self, opts: &Options, cond: Option<(&conditions::Condition, Cutoff)>) -> Stats {
        let judge = Judge {
            swap: false,
            mode: self.mode,
        };
        self.run_all(&[judge], opts, cond).remove(0)
    }

    /// [`Comparison::run`] for several judges of the same two sides on the same cases, each
    /// side evaluated once per case.
    fn run_all(
        &self,
        judges: &[Judge],
        opts: &Options,
        cond: Option<(&conditions::Condition, Cutoff)>,
    ) -> Vec<Stats> {
        let Comparison {
            spec,
            idx,
            layout,
            lhs,
            rhs,
            ..
        } = *self;
        let e = &spec.entries[idx];
        let params = param_kinds(e);
        // A forward error bound for a chain of n roundings of unit-scale values is about n·ε; the
        // two sides are independent chains, so their difference is bounded by (n_lhs + n_rhs)·ε.
        let tolerance = match cond {
            None | Some((_, Cutoff::Rounding)) => {
                (op_nodes(lhs) + op_nodes(rhs)).max(1) as f64 * f64::EPSILON
            }
            Some((_, Cutoff::SqrtEps)) => f64::EPSILON.sqrt(),
        };
        // Seeded by the entry's name, not its place in the spec.
        let seed = crate::seed::hash(&[
            e.name.as_bytes(),
            layout.name().as_bytes(),
            &opts.seed.to_le_bytes(),
        ]);
        let mut cases = Cases::new(spec, seed);
        let total = Cases::SPECIAL + opts.cases;
        let mut stats: Vec<Stats> = judges
            .iter()
            .map(|_| Stats {
                cases: total,
                accepted: 0,
                undefined: 0,
                failures: 0,
                max_error: 0.0,
                tolerance,
                counterexample: None,
            })
            .collect();
        for k in 0..total {
            let mut args = cases.args(&params, k);
            if let Some((c, _)) = cond {
                if !(c.apply)(&mut args) {
                    continue;
                }
            }
            let stored: Vec<Vec<f64>> = args
                .iter()
                .zip(&params)
                .map(|(a, (ty, _))| store(layout, *ty, a))
                .collect();
            let l = eval(&lhs.graph, &lhs.outputs, &stored);
            let r = eval(&rhs.graph, &rhs.outputs, &stored);
            for (judge, st) in judges.iter().zip(&mut stats) {
                st.accepted += 1;
                let (a, b) = if judge.swap { (&r, &l) } else { (&l, &r) };
                let a_undefined = a.iter().any(|x| !x.is_finite());
                let err = match judge.mode {
                    Mode::Values if a_undefined && b.iter().any(|x| x.is_nan()) => None,
                    Mode::Values => Some(error(a, b)),
                    Mode::ValuesWhereLhsFinite if a_undefined => None,
                    Mode::ValuesWhereLhsFinite => Some(error(a, b)),
                    Mode::LhsFiniteWhereRhsFinite if b.iter().any(|x| !x.is_finite()) => None,
                    Mode::LhsFiniteWhereRhsFinite => {
                        Some(if a_undefined { f64::INFINITY } else { 0.0 })
                    }
                };
                let Some(err) = err else {
                    st.undefined += 1;
                    continue;
                };
                st.max_error = st.max_error.max(err);
                if err > tolerance {
                    st.failures += 1;
                    if st.counterexample.is_none() {
                        st.counterexample = Some(Counterexample {
                            inputs: e
                                .params
                                .iter()
                                .zip(&stored)
                                .map(|(p, v)| Input {
                                    name: p.name.clone(),
                                    ty: p.ty,
                                    values: v.clone(),
                                })
                                .collect(),
                            lhs: a.clone(),
                            rhs: b.clone(),
                        });
                    }
                }
            }
        }
        stats
    }

    /// The numeric check of `lhs` against `rhs`: a failure is a finding when `table` (a
    /// statement of the table), a failed check of the project's code otherwise; a finding says
    /// where the statement does hold.
    pub fn check(&self, table: bool, claim: String, opts: &Options) -> Check {
        let judge = Judge {
            swap: false,
            mode: self.mode,
        };
        self.checks(table, vec![(judge, claim)], opts).remove(0)
    }

    /// [`Comparison::check`] of each judge with its claim, the two sides evaluated once per
    /// case for all of them.
    pub fn checks(&self, table: bool, judges: Vec<(Judge, String)>, opts: &Options) -> Vec<Check> {
        let e = &self.spec.entries[self.idx];
        let only: Vec<Judge> = judges.iter().map(|(j, _)| *j).collect();
        let stats = self.run_all(&only, opts, None);
        judges
            .into_iter()
            .zip(stats)
            .map(|((judge, claim), st)| {
                let status = match (st.failures, table) {
                    (0, _) if enough_defined(st.cases, st.undefined) => Status::Passed,
                    (0, _) => Status::Failed,
                    (_, true) => Status::Finding,
                    (_, false) => Status::Failed,
                };
                let (lhs, rhs) = if judge.swap {
                    (self.rhs, self.lhs)
                } else {
                    (self.lhs, self.rhs)
                };
                let judged = Comparison {
                    lhs,
                    rhs,
                    mode: judge.mode,
                    ..*self
                };
                Check {
                    row: e.row.unwrap_or(0),
                    layout: self.layout,
                    name: e.name.clone(),
                    scalar: Scalar::F64,
                    subject: Subject::Spec,
                    accuracy: false,
                    claim: with_defined_note(claim, st.cases, st.undefined),
                    status,
                    cases: st.cases,
                    undefined: st.undefined,
                    failures: st.failures,
                    max_error: st.max_error,
                    tolerance: st.tolerance,
                    counterexample: st.counterexample,
                    holds_when: (status == Status::Finding)
                        .then(|| holds_when(&judged, opts))
                        .flatten(),
                    missing: Vec::new(),
                }
            })
            .collect()
    }
}
