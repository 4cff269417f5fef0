//! quatspec-verify: the audit of the spec and of the generated code.
//!
//! What runs so far (numeric, on the spec's own expansions, both layouts, in f64):
//! - every `#[equals(..)]` claim of the spec, on hard and random inputs;
//! - every literal form `name_as_written` against the public `name`, where the literal form is
//!   defined.
//!
//! A claim that depends on a literal entry is a statement of the table: where it is false, the
//! audit records a finding with the first counterexample. Any other claim is a promise of the
//! generated code: where it is false, the check fails.

pub mod cases;
pub mod code;
pub mod conditions;
pub mod exact;
pub mod report;

use quatspec_core::eval::eval;
use quatspec_core::expand::{expand_entry, expand_many, expand_with, Expanded};
use quatspec_core::graph::{Graph, Id, Node};
use quatspec_core::model::{EntryKind, TExpr, TKind};
use quatspec_core::{Layout, Spec, Type};

use cases::{store, Cases};

pub use quatspec_core::report::{Check, Counterexample, Input, Report, Scalar, Status};

/// The error between two results: the largest componentwise difference relative to
/// max(1, |a|, |b|); infinite where exactly one side is not finite.
pub fn error(a: &[f64], b: &[f64]) -> f64 {
    let mut worst = 0.0f64;
    for (x, y) in a.iter().zip(b) {
        if x.is_nan() && y.is_nan() {
            continue;
        }
        if !(x.is_finite() && y.is_finite()) {
            if x == y {
                continue;
            }
            return f64::INFINITY;
        }
        let scale = 1.0f64.max(x.abs()).max(y.abs());
        worst = worst.max((x - y).abs() / scale);
    }
    worst
}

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

fn depends_on_literal(spec: &Spec, expr: &TExpr, seen: &mut Vec<usize>) -> bool {
    let mut found = false;
    visit(expr, &mut |e| {
        if let TKind::Call(i, _) = &e.kind {
            if !seen.contains(i) {
                seen.push(*i);
                let callee = &spec.entries[*i];
                if callee.kind == EntryKind::Literal || depends_on_literal(spec, &callee.body, seen)
                {
                    found = true;
                }
            }
        }
    });
    found
}

fn visit(e: &TExpr, f: &mut dyn FnMut(&TExpr)) {
    f(e);
    for c in e.children() {
        visit(c, f);
    }
}

/// Options of an audit run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Random cases per check (after the hard cases).
    pub cases: usize,
    pub seed: u64,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            cases: 10_000,
            seed: 0x5EED,
        }
    }
}

/// What a numeric comparison of two expansions measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    /// Their values; a case where the left side is not finite and the right one NaN is
    /// undefined.
    Values,
    /// Their values where the left side is finite (a literal form against its function).
    ValuesWhereLhsFinite,
    /// Only whether the left side is finite wherever the right one is: a literal form that is
    /// 0/0 or overflows where its function has a value fails on that part of its domain.
    LhsFiniteWhereRhsFinite,
}

/// What one comparison found.
struct Stats {
    cases: usize,
    /// Cases a condition accepted (all of them without one).
    accepted: usize,
    undefined: usize,
    failures: usize,
    max_error: f64,
    tolerance: f64,
    counterexample: Option<Counterexample>,
}

/// Compares two expansions of the same parameters on the cases, restricted by `cond` if given
/// (then with the cut-off sqrt(ε) of [`conditions`]).
#[allow(clippy::too_many_arguments)]
fn compare(
    spec: &Spec,
    idx: usize,
    layout: Layout,
    lhs: &Expanded,
    rhs: &Expanded,
    mode: Mode,
    opts: &Options,
    cond: Option<(&conditions::Condition, Cutoff)>,
) -> Stats {
    let e = &spec.entries[idx];
    let params: Vec<(Type, bool)> = e
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| (p.ty, e.unit.contains(&i)))
        .collect();
    // A forward error bound for a chain of n roundings of unit-scale values is about n·ε; the
    // two sides are independent chains, so their difference is bounded by (n_lhs + n_rhs)·ε.
    let tolerance = match cond {
        None | Some((_, Cutoff::Rounding)) => {
            (op_nodes(lhs) + op_nodes(rhs)).max(1) as f64 * f64::EPSILON
        }
        Some((_, Cutoff::SqrtEps)) => f64::EPSILON.sqrt(),
    };
    let mut cases = Cases::new(spec, opts.seed ^ (idx as u64) << 8 ^ layout as u64);
    let (mut accepted, mut undefined, mut failures, mut max_error) = (0, 0, 0, 0.0f64);
    let mut cex = None;
    let total = Cases::SPECIAL + opts.cases;
    for k in 0..total {
        let mut args = cases.args(&params, k);
        if let Some((c, _)) = cond {
            if !(c.apply)(&mut args) {
                continue;
            }
        }
        accepted += 1;
        let stored: Vec<Vec<f64>> = args
            .iter()
            .zip(&params)
            .map(|(a, (ty, _))| store(layout, *ty, a))
            .collect();
        let a = eval(&lhs.graph, &lhs.outputs, &stored);
        let b = eval(&rhs.graph, &rhs.outputs, &stored);
        let a_undefined = a.iter().any(|x| !x.is_finite());
        let err = match mode {
            Mode::Values if a_undefined && b.iter().any(|x| x.is_nan()) => None,
            Mode::Values => Some(error(&a, &b)),
            Mode::ValuesWhereLhsFinite if a_undefined => None,
            Mode::ValuesWhereLhsFinite => Some(error(&a, &b)),
            Mode::LhsFiniteWhereRhsFinite if b.iter().any(|x| !x.is_finite()) => None,
            Mode::LhsFiniteWhereRhsFinite => Some(if a_undefined { f64::INFINITY } else { 0.0 }),
        };
        let Some(err) = err else {
            undefined += 1;
            continue;
        };
        max_error = max_error.max(err);
        if err > tolerance {
            failures += 1;
            if cex.is_none() {
                cex = Some(Counterexample {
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
                    lhs: a,
                    rhs: b,
                });
            }
        }
    }
    Stats {
        cases: total,
        accepted,
        undefined,
        failures,
        max_error,
        tolerance,
        counterexample: cex,
    }
}

/// The least restrictive condition of the catalogue under which the comparison has no failure
/// (on at least a tenth of the cases, and 50 at the least, so that it is not vacuous): of the
/// filters the one that accepts the most cases, within the check's rounding bound where one gets
/// there, else within sqrt(ε); a projection only where no filter does.
fn holds_when(
    spec: &Spec,
    idx: usize,
    layout: Layout,
    lhs: &Expanded,
    rhs: &Expanded,
    mode: Mode,
    opts: &Options,
) -> Option<String> {
    let e = &spec.entries[idx];
    let params: Vec<(String, Type, bool)> = e
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.clone(), p.ty, e.unit.contains(&i)))
        .collect();
    let need = (opts.cases / 10).max(50);
    let catalogue = conditions::catalogue(&params);
    // (defined cases, condition) for every condition under which the statement holds, within
    // the check's own rounding bound and within sqrt(ε) (where the formulas are ill-conditioned
    // next to the excluded set the first can fail a true statement).
    let holding = |cutoff: Cutoff| -> Vec<(usize, &conditions::Condition)> {
        catalogue
            .iter()
            .filter_map(|c| {
                let st = compare(spec, idx, layout, lhs, rhs, mode, opts, Some((c, cutoff)));
                let defined = st.accepted - st.undefined;
                (st.failures == 0 && defined >= need).then_some((defined, c))
            })
            .collect()
    };
    let strict = holding(Cutoff::Rounding);
    let loose = holding(Cutoff::SqrtEps);
    // The widest filter (strict, then loose), else the first projection (likewise).
    let widest_filter = |h: &[(usize, &conditions::Condition)]| {
        h.iter()
            .filter(|(_, c)| !c.projects)
            .fold(
                None,
                |best: Option<&(usize, &conditions::Condition)>, x| match best {
                    Some(b) if b.0 >= x.0 => Some(b),
                    _ => Some(x),
                },
            )
            .map(|(_, c)| c.text.clone())
    };
    let projection = |h: &[(usize, &conditions::Condition)]| {
        h.iter()
            .find(|(_, c)| c.projects)
            .map(|(_, c)| c.text.clone())
    };
    widest_filter(&strict)
        .or_else(|| widest_filter(&loose))
        .or_else(|| projection(&strict))
        .or_else(|| projection(&loose))
}

/// The tolerance of a re-run of a check under a condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Cutoff {
    /// The check's own rounding bound.
    Rounding,
    /// sqrt(ε): whether the statement holds mathematically there.
    SqrtEps,
}

/// A numeric check of the spec's expansions, `lhs` against `rhs`: a failure is a finding when
/// `table` (a statement of the table), a failed check of the project's code otherwise; a
/// finding says where the statement does hold.
#[allow(clippy::too_many_arguments)]
fn numeric_check(
    spec: &Spec,
    idx: usize,
    layout: Layout,
    lhs: &Expanded,
    rhs: &Expanded,
    mode: Mode,
    table: bool,
    claim: String,
    opts: &Options,
) -> Check {
    let e = &spec.entries[idx];
    let st = compare(spec, idx, layout, lhs, rhs, mode, opts, None);
    let status = match (st.failures, table) {
        (0, _) if enough_defined(st.cases, st.undefined) => Status::Passed,
        (0, _) => Status::Failed,
        (_, true) => Status::Finding,
        (_, false) => Status::Failed,
    };
    Check {
        row: e.row.unwrap_or(0),
        layout,
        name: e.name.clone(),
        scalar: Scalar::F64,
        claim: with_defined_note(claim, st.cases, st.undefined),
        status,
        cases: st.cases,
        undefined: st.undefined,
        failures: st.failures,
        max_error: st.max_error,
        tolerance: st.tolerance,
        counterexample: st.counterexample,
        holds_when: (status == Status::Finding)
            .then(|| holds_when(spec, idx, layout, lhs, rhs, mode, opts))
            .flatten(),
    }
}

/// Runs every check of the spec for both layouts.
pub fn audit(spec: &Spec, opts: &Options) -> Vec<Check> {
    let mut out = layout_proofs(spec);
    for (idx, e) in spec.entries.iter().enumerate() {
        // Claims: the entry equals each `#[equals(..)]` expression.
        for claim in e.claims.iter().map(|c| &c.expr) {
            let table = e.kind == EntryKind::Literal
                || depends_on_literal(spec, &e.body, &mut vec![idx])
                || depends_on_literal(spec, claim, &mut vec![idx]);
            for layout in Layout::ALL {
                let lhs = expand_entry(spec, idx, layout);
                let rhs = expand_with(spec, idx, layout, claim);
                let text = format!("{} equals {}", e.name, claim_text(spec, e, claim));
                let exact = exact_check(spec, idx, layout, claim, table, &text);
                let numeric = numeric_check(
                    spec,
                    idx,
                    layout,
                    &lhs,
                    &rhs,
                    Mode::Values,
                    table,
                    text,
                    opts,
                );
                if let Some(mut c) = exact {
                    c.holds_when.clone_from(&numeric.holds_when);
                    // A polynomial that is not zero is nonzero almost everywhere, so the numeric
                    // check of the same claim has a counterexample to show.
                    c.counterexample.clone_from(&numeric.counterexample);
                    out.push(c);
                }
                out.push(numeric);
            }
        }
        // A literal form agrees with the public function where the literal is defined.
        if e.kind == EntryKind::Literal {
            if let Some(public) = e.name.strip_suffix("_as_written") {
                if let Some(pidx) = spec.index_of(public) {
                    let p = &spec.entries[pidx];
                    let same_sig = p.kind == EntryKind::Public
                        && p.ret == e.ret
                        && p.params
                            .iter()
                            .map(|x| x.ty)
                            .eq(e.params.iter().map(|x| x.ty));
                    if same_sig {
                        for layout in Layout::ALL {
                            let lhs = expand_entry(spec, idx, layout);
                            let rhs = expand_entry(spec, pidx, layout);
                            // Where the table's form disagrees or has no value it is the
                            // table's form that fails: the generated function is checked on
                            // its own elsewhere.
                            for (mode, claim) in [
                                (
                                    Mode::ValuesWhereLhsFinite,
                                    "agrees with the generated {} where it is finite",
                                ),
                                (
                                    Mode::LhsFiniteWhereRhsFinite,
                                    "is finite wherever the generated {} is",
                                ),
                            ] {
                                let claim = format!(
                                    "the table's {} {}",
                                    e.name,
                                    claim.replace("{}", public)
                                );
                                out.push(numeric_check(
                                    spec, idx, layout, &lhs, &rhs, mode, true, claim, opts,
                                ));
                            }
                        }
                    }
                }
            }
        }
    }
    out.extend(code::checks(opts));
    out
}

fn param_kinds(e: &quatspec_core::Entry) -> Vec<(Type, bool)> {
    e.params
        .iter()
        .enumerate()
        .map(|(i, p)| (p.ty, e.unit.contains(&i)))
        .collect()
}

/// The exact comparison of an entry with one of its claims, where it is conclusive.
fn exact_check(
    spec: &Spec,
    idx: usize,
    layout: Layout,
    claim: &TExpr,
    table: bool,
    text: &str,
) -> Option<Check> {
    let e = &spec.entries[idx];
    let (g, outs) = expand_many(spec, idx, layout, &[&e.body, claim]);
    let status = match exact::compare(&g, &outs[0], &outs[1], &param_kinds(e), layout) {
        exact::Exact::Proved => Status::Proved,
        exact::Exact::Differs { atoms: false } if table => Status::Finding,
        exact::Exact::Differs { atoms: false } => Status::Failed,
        _ => return None,
    };
    Some(Check {
        row: e.row.unwrap_or(0),
        layout,
        name: e.name.clone(),
        scalar: Scalar::Exact,
        claim: text.to_string(),
        status,
        cases: 1,
        undefined: 0,
        failures: usize::from(status != Status::Proved),
        max_error: 0.0,
        tolerance: 0.0,
        counterexample: None,
        holds_when: None,
    })
}

/// Whether two nodes of the `sv` and `vs` expansions are the same expression once inputs are
/// matched component for component.
fn same_up_to_layout(
    a: &Graph,
    x: Id,
    b: &Graph,
    y: Id,
    params: &[(Type, bool)],
    memo: &mut std::collections::HashMap<(Id, Id), bool>,
) -> bool {
    if let Some(&r) = memo.get(&(x, y)) {
        return r;
    }
    // The mathematical component of a storage index, per layout.
    let component = |layout: Layout, ty: Type, index: u16| -> usize {
        let i = index as usize;
        match ty {
            Type::Quat => layout.component_at(i),
            Type::Mat4 => layout.component_at(i / 4) * 4 + layout.component_at(i % 4),
            _ => i,
        }
    };
    let r = match (a.node(x), b.node(y)) {
        (Node::Input { param: p, index: i }, Node::Input { param: q, index: j }) => {
            p == q && {
                let ty = params[*p as usize].0;
                component(Layout::Sv, ty, *i) == component(Layout::Vs, ty, *j)
            }
        }
        (
            Node::Branch {
                cond: c1,
                then: t1,
                els: e1,
                cold: k1,
            },
            Node::Branch {
                cond: c2,
                then: t2,
                els: e2,
                cold: k2,
            },
        ) => {
            k1 == k2
                && t1.len() == t2.len()
                && e1.len() == e2.len()
                && same_up_to_layout(a, *c1, b, *c2, params, memo)
                && t1
                    .iter()
                    .zip(t2)
                    .all(|(p, q)| same_up_to_layout(a, *p, b, *q, params, memo))
                && e1
                    .iter()
                    .zip(e2)
                    .all(|(p, q)| same_up_to_layout(a, *p, b, *q, params, memo))
        }
        (Node::Proj(p, i), Node::Proj(q, j)) => {
            i == j && same_up_to_layout(a, *p, b, *q, params, memo)
        }
        (n, m) => {
            std::mem::discriminant(n) == std::mem::discriminant(m)
                && match (n, m) {
                    (Node::Const(r), Node::Const(s)) => r == s,
                    (Node::TypeConst(r), Node::TypeConst(s)) => r == s,
                    (Node::BoolConst(r), Node::BoolConst(s)) => r == s,
                    (Node::Cmp(o, ..), Node::Cmp(p, ..)) => o == p,
                    (Node::Call(f, _), Node::Call(g, _)) => f == g,
                    // Nothing but their operands, compared below.
                    (
                        Node::Neg(_)
                        | Node::Add(..)
                        | Node::Sub(..)
                        | Node::Mul(..)
                        | Node::Div(..)
                        | Node::And(..)
                        | Node::Or(..)
                        | Node::Not(_)
                        | Node::IsFinite(_),
                        _,
                    ) => true,
                    _ => false,
                }
                && {
                    let (oa, ob) = (n.eager_operands(), m.eager_operands());
                    oa.len() == ob.len()
                        && oa
                            .iter()
                            .zip(&ob)
                            .all(|(p, q)| same_up_to_layout(a, *p, b, *q, params, memo))
                }
        }
    };
    memo.insert((x, y), r);
    r
}

/// Proves, for every generated entry, that its `vs` expansion is its `sv` expansion with inputs
/// and outputs permuted: the same expression tree, so the same function bit for bit.
pub fn layout_proofs(spec: &Spec) -> Vec<Check> {
    let mut out = Vec::new();
    for (idx, e) in spec.entries.iter().enumerate() {
        if !matches!(e.kind, EntryKind::Public | EntryKind::Literal) {
            continue;
        }
        let sv = expand_entry(spec, idx, Layout::Sv);
        let vs = expand_entry(spec, idx, Layout::Vs);
        // Output k of sv holds the component that vs stores at `perm[k]`.
        let n = sv.outputs.len();
        let perm: Vec<usize> = match e.ret {
            Type::Quat => (0..4).map(|i| Layout::Vs.storage_of(i)).collect(),
            Type::Mat4 => (0..16)
                .map(|k| Layout::Vs.storage_of(k / 4) * 4 + Layout::Vs.storage_of(k % 4))
                .collect(),
            _ => (0..n).collect(),
        };
        let params = param_kinds(e);
        let mut memo = std::collections::HashMap::new();
        let same = n == vs.outputs.len()
            && (0..n).all(|k| {
                same_up_to_layout(
                    &sv.graph,
                    sv.outputs[k],
                    &vs.graph,
                    vs.outputs[perm[k]],
                    &params,
                    &mut memo,
                )
            });
        out.push(Check {
            row: e.row.unwrap_or(0),
            layout: Layout::Vs,
            name: e.name.clone(),
            scalar: Scalar::Exact,
            claim: format!(
                "the vs expansion of {} is the sv expansion with indices permuted",
                e.name
            ),
            status: if same { Status::Proved } else { Status::Failed },
            cases: 1,
            undefined: 0,
            failures: usize::from(!same),
            max_error: 0.0,
            tolerance: 0.0,
            counterexample: None,
            holds_when: None,
        });
    }
    out
}

fn claim_text(spec: &Spec, e: &quatspec_core::Entry, claim: &TExpr) -> String {
    // The claim as written is in the spec source at the claim's position.
    let line = spec
        .source
        .lines()
        .nth(claim.pos.line.saturating_sub(1))
        .unwrap_or("");
    let text: String = line.chars().skip(claim.pos.col.saturating_sub(1)).collect();
    let text = text.trim_end();
    let text = text.strip_suffix(")]").unwrap_or(text);
    if text.is_empty() {
        format!("its claim at line {}", claim.pos.line)
    } else {
        let _ = e;
        text.to_string()
    }
}

/// Whether enough of a check's cases were defined (both sides evaluated) for its passing to
/// mean something: at least one, and at least a tenth of them. A check below that fails.
pub fn enough_defined(cases: usize, undefined: usize) -> bool {
    let defined = cases.saturating_sub(undefined);
    defined > 0 && defined * 10 >= cases
}

/// The claim, with a note where too few of its cases were defined (the reason it failed).
pub fn with_defined_note(claim: String, cases: usize, undefined: usize) -> String {
    if enough_defined(cases, undefined) {
        claim
    } else {
        let defined = cases.saturating_sub(undefined);
        format!("{claim} [too few cases defined: {defined} of {cases}]")
    }
}

/// Whether any check of the generated code failed.
pub fn any_failed(checks: &[Check]) -> bool {
    checks.iter().any(|c| c.status == Status::Failed)
}

/// The types of an entry's parameters, for reports.
pub fn type_name(t: Type) -> &'static str {
    t.name()
}

#[cfg(test)]
mod tests {
    use super::*;
    use quatspec_core::model::TypeConst;

    /// Two expansions that differ only in a constant of the scalar type or a boolean constant
    /// are not the same expression.
    #[test]
    fn layout_comparison_tells_constants_apart() {
        let params = [(Type::Scalar, false)];
        let build = |c: TypeConst, flag: bool| {
            let mut g = Graph::new();
            let x = g.input(0, 0);
            let k = g.type_const(c);
            let sum = g.add(x, k);
            let cond = g.bool_const(flag);
            let one = g.int(1);
            let out = g.branch(cond, vec![sum], vec![one]);
            (g, out[0])
        };
        let same = |a: &(Graph, Id), b: &(Graph, Id)| {
            same_up_to_layout(&a.0, a.1, &b.0, b.1, &params, &mut Default::default())
        };
        let eps = build(TypeConst::Eps, true);
        assert!(same(&eps, &build(TypeConst::Eps, true)));
        assert!(!same(&eps, &build(TypeConst::MinPositive, true)));
        assert!(!same(&eps, &build(TypeConst::Eps, false)));
    }

    #[test]
    fn a_check_needs_a_tenth_of_its_cases_defined() {
        assert!(!enough_defined(10, 10));
        assert!(!enough_defined(0, 0));
        assert!(!enough_defined(100, 91));
        assert!(enough_defined(100, 90));
        assert_eq!(with_defined_note("c".into(), 100, 90), "c");
        assert_eq!(
            with_defined_note("c".into(), 100, 95),
            "c [too few cases defined: 5 of 100]"
        );
    }
}
