//! The spec's own statements, checked on its expansions: each `#[equals(..)]` claim (proved
//! exactly where a proof is conclusive, and numerically on both layouts), each implementation
//! against the definition it implements, and each literal form `name_as_written` against its
//! public function `name`.

use quatspec_core::expand::{expand_body, expand_entry, expand_many, expand_with};
use quatspec_core::model::{Builtin, Claim, EntryKind, TExpr, TKind};
use quatspec_core::{Layout, Spec};

use crate::cases::param_kinds;
use crate::numeric::{Comparison, Judge, Mode};
use crate::{exact, Check, Options, Scalar, Status, Subject};

/// The checks of every claim and literal form of the spec, entry by entry.
pub(crate) fn checks(spec: &Spec, opts: &Options) -> Vec<Check> {
    let mut out = Vec::new();
    for (idx, e) in spec.entries.iter().enumerate() {
        for claim in &e.claims {
            claim_checks(spec, idx, claim, opts, &mut out);
        }
        if e.kind == EntryKind::Literal {
            literal_form_checks(spec, idx, opts, &mut out);
        }
        if let Some(imp) = e.implementation {
            implementation_checks(spec, idx, imp, opts, &mut out);
        }
    }
    out
}

/// The entry equals its `#[equals(..)]` expression `claim`: on each layout the exact check,
/// where it is conclusive, then the numeric one. A claim of the table that is false is a
/// finding; a promise of the generated code that is false fails.
fn claim_checks(spec: &Spec, idx: usize, claim: &Claim, opts: &Options, out: &mut Vec<Check>) {
    let e = &spec.entries[idx];
    let table = claim.of_table;
    for layout in Layout::ALL {
        let lhs = expand_entry(spec, idx, layout);
        let rhs = expand_with(spec, idx, layout, &claim.expr);
        let text = format!("{} equals {}", e.name, claim.text);
        let generated = spec.effective(idx);
        let sides = [
            (generated, &spec.entries[generated].body),
            (idx, &claim.expr),
        ];
        let exact = exact_check(spec, idx, layout, sides, table, &text);
        // A closed form of a Jacobian implements the derived one, which is 0/0 where the
        // function's own formula is (slerp's acos at q₂ = ±q₁): it is checked as an
        // implementation is, equal where the derived Jacobian is finite, and finite wherever
        // that one is.
        let of_jacobian = e.implements_jacobian.is_some()
            && matches!(claim.expr.kind, TKind::Builtin(Builtin::Jacobian, _));
        if of_jacobian {
            out.extend(exact);
            let comparison = Comparison {
                spec,
                idx,
                layout,
                lhs: &rhs,
                rhs: &lhs,
                mode: Mode::ValuesWhereLhsFinite,
            };
            let judges = vec![
                (
                    Judge {
                        swap: false,
                        mode: Mode::ValuesWhereLhsFinite,
                    },
                    format!("{text} where the derived one is finite"),
                ),
                (
                    Judge {
                        swap: true,
                        mode: Mode::LhsFiniteWhereRhsFinite,
                    },
                    format!("{text} and is finite wherever it is"),
                ),
            ];
            out.extend(comparison.checks(table, judges, opts));
            continue;
        }
        let numeric = Comparison {
            spec,
            idx,
            layout,
            lhs: &lhs,
            rhs: &rhs,
            mode: Mode::Values,
        }
        .check(table, text, opts);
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

/// The generated function of public entry `def`, which computes its implementation `imp`,
/// equals its definition wherever the definition is finite, and is finite wherever the
/// definition is: promises of the generated code (of the table, should the definition reach a
/// literal form: then it is the definition that may be wrong). Exact where the proof is conclusive (the polynomial forms), numeric on both
/// layouts everywhere.
fn implementation_checks(
    spec: &Spec,
    def: usize,
    imp: usize,
    opts: &Options,
    out: &mut Vec<Check>,
) {
    let (d, i) = (&spec.entries[def], &spec.entries[imp]);
    let table = d.of_table;
    for layout in Layout::ALL {
        let definition = expand_body(spec, def, layout);
        let generated = expand_body(spec, imp, layout);
        let text = format!("{} as generated ({}) equals its definition", d.name, i.name);
        let sides = [(imp, &i.body), (def, &d.body)];
        if let Some(c) = exact_check(spec, def, layout, sides, table, &text) {
            out.push(c);
        }
        // The definition where it is finite, and the generated form's finiteness wherever the
        // definition is finite: one evaluation of each side per case for both.
        let comparison = Comparison {
            spec,
            idx: def,
            layout,
            lhs: &definition,
            rhs: &generated,
            mode: Mode::ValuesWhereLhsFinite,
        };
        let judges = vec![
            (
                Judge {
                    swap: false,
                    mode: Mode::ValuesWhereLhsFinite,
                },
                format!("{text} where the definition is finite"),
            ),
            (
                Judge {
                    swap: true,
                    mode: Mode::LhsFiniteWhereRhsFinite,
                },
                format!(
                    "{} as generated is finite wherever its definition is",
                    d.name
                ),
            ),
        ];
        out.extend(comparison.checks(table, judges, opts));
    }
}

/// The literal form `name_as_written` (entry `idx`) agrees with the public `name` where the
/// literal form is defined, and is defined wherever `name` is: statements of the table.
fn literal_form_checks(spec: &Spec, idx: usize, opts: &Options, out: &mut Vec<Check>) {
    let e = &spec.entries[idx];
    let Some(public) = e.name.strip_suffix("_as_written") else {
        return;
    };
    let Some(pidx) = spec.index_of(public) else {
        return;
    };
    let p = &spec.entries[pidx];
    let same_sig = p.kind == EntryKind::Public
        && p.ret == e.ret
        && p.params
            .iter()
            .map(|x| x.ty)
            .eq(e.params.iter().map(|x| x.ty));
    if !same_sig {
        return;
    }
    for layout in Layout::ALL {
        let lhs = expand_entry(spec, idx, layout);
        let rhs = expand_entry(spec, pidx, layout);
        // Where the table's form disagrees or has no value it is the table's form that fails:
        // the generated function is checked on its own elsewhere.
        let comparison = Comparison {
            spec,
            idx,
            layout,
            lhs: &lhs,
            rhs: &rhs,
            mode: Mode::ValuesWhereLhsFinite,
        };
        let judges = [
            (
                Mode::ValuesWhereLhsFinite,
                "agrees with the generated {} where it is finite",
            ),
            (
                Mode::LhsFiniteWhereRhsFinite,
                "is finite wherever the generated {} is",
            ),
        ]
        .into_iter()
        .map(|(mode, claim)| {
            let claim = format!("the table's {} {}", e.name, claim.replace("{}", public));
            (Judge { swap: false, mode }, claim)
        })
        .collect();
        out.extend(comparison.checks(true, judges, opts));
    }
}

/// The exact comparison of two expressions over the parameters of entry `idx`, each in the
/// scope of its entry (`sides`), where it is conclusive.
fn exact_check(
    spec: &Spec,
    idx: usize,
    layout: Layout,
    sides: [(usize, &TExpr); 2],
    table: bool,
    text: &str,
) -> Option<Check> {
    let e = &spec.entries[idx];
    let (g, outs) = expand_many(spec, layout, &sides);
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
        subject: Subject::Spec,
        accuracy: false,
        claim: text.to_string(),
        status,
        cases: 1,
        undefined: 0,
        failures: usize::from(status != Status::Proved),
        max_error: 0.0,
        tolerance: 0.0,
        counterexample: None,
        holds_when: None,
        missing: Vec::new(),
    })
}
