//! The check: from syn's entries to the typed model. Signatures first, then bodies, claims and
//! guards, then the limits of the whole spec, then the facts the model records once for the
//! stages after it (implementations, row titles, which entries and claims are the table's).

pub mod limits;
pub mod names;
mod signature;
mod typecheck;

use crate::error::{Pos, SpecError};
use crate::model::{Checked, Claim, Entry, EntryKind, Param, Spec, TExpr, TKind, Type};
use crate::parse::{formula_text, source_text};
use signature::{signature, Sig};
use typecheck::Checker;

type Result<T> = std::result::Result<T, SpecError>;

/// Checks the entries `items` of the spec `source` and builds its model.
pub fn check(file: &str, source: &str, items: &[syn::ItemFn]) -> Result<Spec> {
    let sigs = signatures(file, items)?;
    let lines: Vec<&str> = source.lines().collect();
    let mut entries = Vec::new();
    let mut calls: Vec<Vec<(usize, Pos)>> = Vec::new();
    for (f, sig) in items.iter().zip(&sigs) {
        let (entry, entry_calls) = entry(file, &sigs, sig, f, &lines)?;
        entries.push(entry);
        calls.push(entry_calls);
    }
    implementations(file, &sigs, &mut entries)?;
    for (i, s) in sigs.iter().enumerate() {
        if let Some((target, by, pos)) = &s.implements_jacobian {
            let (d, p) = jacobian_target(file, &sigs, s, target, by, *pos)?;
            entries[i].implements_jacobian = Some((d, p));
            entries[d].jacobian_implementations.push((p, i));
        }
        if let Some((target, pos)) = &s.jacobians_value {
            let d = value_target(file, &sigs, s, target, *pos)?;
            entries[d].jacobians_value = Some(i);
        }
    }
    // A call of an entry expands its implementation: the cycles are those of the calls and of
    // each definition with its implementation; sizes and depths are those of what is inlined.
    let effective: Vec<usize> = (0..entries.len())
        .map(|i| entries[i].implementation.unwrap_or(i))
        .collect();
    let mut with_implementations = calls.clone();
    for (i, e) in entries.iter().enumerate() {
        if let Some(d) = e.implements {
            let pos = sigs[i].implements.as_ref().map_or(e.pos, |(_, p)| *p);
            with_implementations[d].push((i, pos));
        }
    }
    limits::check_cycles(file, &entries, &with_implementations)?;
    let inlined: Vec<Vec<(usize, Pos)>> = calls
        .iter()
        .map(|c| c.iter().map(|&(j, pos)| (effective[j], pos)).collect())
        .collect();
    limits::check_expansion_size(file, &entries, &inlined)?;
    limits::check_inlined_depth(file, &entries, &inlined, &effective)?;
    of_table(&mut entries, &effective);
    Ok(Spec {
        file: file.to_string(),
        source: source.to_string(),
        entries,
    })
}

/// Every entry's signature, with the names of entries and checked variants distinct.
fn signatures(file: &str, items: &[syn::ItemFn]) -> Result<Vec<Sig>> {
    let mut sigs: Vec<Sig> = Vec::new();
    for f in items {
        let sig = signature(file, f)?;
        if let Some(prev) = sigs.iter().find(|s| s.name == sig.name) {
            return Err(SpecError::new(
                file,
                sig.pos,
                format!(
                    "duplicate entry `{}`: first defined at line {}",
                    sig.name, prev.pos.line
                ),
            ));
        }
        sigs.push(sig);
    }
    // The generated functions beside each entry's own: its checked variant and its Jacobians.
    let extra = |s: &Sig| -> Vec<(String, Pos)> {
        let checked = s.checked.iter().map(|(n, p, _)| (n.clone(), *p));
        let jac = s
            .jacobians
            .iter()
            .map(|(by, p)| (jacobians_name(&s.name, by.len()), *p));
        checked.chain(jac).collect()
    };
    for (i, s) in sigs.iter().enumerate() {
        let before: Vec<String> = sigs[..i]
            .iter()
            .flat_map(|o| extra(o).into_iter().map(|(n, _)| n))
            .collect();
        for (k, (name, pos)) in extra(s).iter().enumerate() {
            let clash = sigs.iter().any(|o| &o.name == name)
                || before.contains(name)
                || extra(s)[..k].iter().any(|(n, _)| n == name);
            if clash {
                return Err(SpecError::new(
                    file,
                    *pos,
                    format!("`{name}` is already the name of another generated function"),
                ));
            }
        }
    }
    for s in &sigs {
        if let Some((target, by, pos)) = &s.implements_jacobian {
            jacobian_target(file, &sigs, s, target, by, *pos)?;
        }
        if let Some((target, pos)) = &s.jacobians_value {
            value_target(file, &sigs, s, target, *pos)?;
        }
    }
    Ok(sigs)
}

/// The entry that `#[jacobians_value(target)]` on `s` names: a public entry with
/// `#[jacobians(..)]`, of `s`'s signature, whose value no other entry gives.
fn value_target(file: &str, sigs: &[Sig], s: &Sig, target: &str, pos: Pos) -> Result<usize> {
    let err = |msg: String| Err(SpecError::new(file, pos, msg));
    let Some(d) = sigs.iter().position(|o| o.name == target) else {
        return err(format!(
            "`{}` gives the value of `{target}`, which is not an entry",
            s.name
        ));
    };
    let def = &sigs[d];
    if def.jacobians.is_none() {
        return err(format!(
            "`{target}` has no `#[jacobians(..)]`: no generated function would use `{}`",
            s.name
        ));
    }
    let same = same_params(&def.params, &s.params);
    if !same || def.ret != s.ret {
        return err(format!(
            "`{}` must take the parameters and return the type of `{target}`",
            s.name
        ));
    }
    if sigs
        .iter()
        .any(|o| o.name != s.name && o.jacobians_value.as_ref().is_some_and(|(t, _)| t == target))
    {
        return err(format!(
            "the value of `{target}_with_jacobians` has two entries"
        ));
    }
    Ok(d)
}

/// The entry and parameter index that `#[implements_jacobian(target, by)]` on `s` names: a
/// public entry with `#[jacobians(..)]` naming `by`, whose parameters `s` takes, and whose
/// Jacobian by `by` has `s`'s return type.
fn jacobian_target(
    file: &str,
    sigs: &[Sig],
    s: &Sig,
    target: &str,
    by: &str,
    pos: Pos,
) -> Result<(usize, usize)> {
    let err = |msg: String| Err(SpecError::new(file, pos, msg));
    let Some(d) = sigs.iter().position(|o| o.name == target) else {
        return err(format!(
            "`{}` implements a Jacobian of `{target}`, which is not an entry",
            s.name
        ));
    };
    let def = &sigs[d];
    let Some(p) = def.params.iter().position(|p| p.name == by) else {
        return err(format!("`{target}` has no parameter `{by}`"));
    };
    if !def.jacobians.as_ref().is_some_and(|(j, _)| j.contains(&p)) {
        return err(format!(
            "`{target}` has no `#[jacobians(..)]` naming `{by}`: its generated function would not \
             use `{}`",
            s.name
        ));
    }
    let same = same_params(&def.params, &s.params);
    if !same {
        return err(format!(
            "`{}` must take the parameters of `{target}`",
            s.name
        ));
    }
    let want = def.ret.jacobian(def.params[p].ty);
    if want != Some(s.ret) {
        return err(format!(
            "`{}` returns {}, but the Jacobian of `{target}` by `{by}` is a {}",
            s.name,
            s.ret.name(),
            want.map_or("nothing", |t| t.name())
        ));
    }
    if sigs.iter().any(|o| {
        o.name != s.name
            && o.implements_jacobian
                .as_ref()
                .is_some_and(|(t, b, _)| t == target && b == by)
    }) {
        return err(format!(
            "the Jacobian of `{target}` by `{by}` has two implementations"
        ));
    }
    Ok((d, p))
}

/// Whether two entries take the same parameters: names and types, in order.
fn same_params(a: &[Param], b: &[Param]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.name == y.name && x.ty == y.ty)
}

/// The name of the function that returns `name`'s value and its Jacobians by `n` parameters:
/// `name_with_jacobian` for one, `name_with_jacobians` for more.
pub fn jacobians_name(name: &str, n: usize) -> String {
    format!("{name}_with_jacobian{}", if n == 1 { "" } else { "s" })
}

/// Entry `f` with its body, guard and claims checked, and the entries it calls.
fn entry(
    file: &str,
    sigs: &[Sig],
    sig: &Sig,
    f: &syn::ItemFn,
    lines: &[&str],
) -> Result<(Entry, Vec<(usize, Pos)>)> {
    let mut ck = Checker::new(file, sigs, sig);
    let body = ck.block(&f.block)?;
    if body.ty != sig.ret {
        return Err(SpecError::new(
            file,
            body.pos,
            format!(
                "the body of `{}` has type {}, but the entry returns {}",
                sig.name,
                body.ty.name(),
                sig.ret.name()
            ),
        ));
    }
    let checked = match &sig.checked {
        Some((name, pos, guard)) => {
            let g = ck.expr(guard)?;
            if g.ty != Type::Bool {
                return Err(SpecError::new(
                    file,
                    g.pos,
                    format!("the guard of `{name}` must be Bool, found {}", g.ty.name()),
                ));
            }
            Some(Checked {
                name: name.clone(),
                pos: *pos,
                guard: g,
                text: source_text(guard),
            })
        }
        None => None,
    };
    // The calls of the body and of the guard are expanded with the entry; those of its claims
    // only in the audit, which the limits need not cover.
    let calls = std::mem::take(&mut ck.calls);
    let mut claims = Vec::new();
    for c in &sig.claims {
        let t = ck.expr(c)?;
        if t.ty != sig.ret {
            return Err(SpecError::new(
                file,
                t.pos,
                format!(
                    "`{}` returns {}, but the claim `#[equals(..)]` has type {}",
                    sig.name,
                    sig.ret.name(),
                    t.ty.name()
                ),
            ));
        }
        claims.push(Claim {
            expr: t,
            text: source_text(c),
            of_table: false,
        });
    }
    let entry = Entry {
        name: sig.name.clone(),
        pos: sig.pos,
        row: sig.row,
        row_title: sig.row.and_then(crate::table::row_title),
        doc: sig.doc.clone(),
        kind: sig.kind,
        unit: sig.unit.clone(),
        claims,
        checked,
        jacobians: sig
            .jacobians
            .as_ref()
            .map(|j| j.0.clone())
            .unwrap_or_default(),
        implements_jacobian: None,
        jacobian_implementations: Vec::new(),
        jacobians_value: None,
        implements: None,
        implementation: None,
        of_table: false,
        params: sig.params.clone(),
        ret: sig.ret,
        locals: ck.locals,
        body,
        formula: formula_text(lines, &f.block),
    };
    Ok((entry, calls))
}

/// Ties each implementation to the public entry it implements, which must have its signature
/// and no other implementation; the implementation takes the definition's row and unit
/// parameters.
fn implementations(file: &str, sigs: &[Sig], entries: &mut [Entry]) -> Result<()> {
    for (i, sig) in sigs.iter().enumerate() {
        let Some((target, pos)) = &sig.implements else {
            continue;
        };
        let err = |msg: String| Err(SpecError::new(file, *pos, msg));
        let Some(d) = entries.iter().position(|e| e.name == *target) else {
            return err(format!(
                "`{}` implements `{target}`, which is not an entry",
                sig.name
            ));
        };
        let (def, imp) = (&entries[d], &entries[i]);
        if def.kind != EntryKind::Public {
            return err(format!(
                "`{}` implements `{target}`, which is not a `pub fn`: only public functions \
                 have implementations",
                sig.name
            ));
        }
        if let Some(other) = def.implementation {
            return err(format!(
                "`{target}` already has an implementation, `{}`",
                entries[other].name
            ));
        }
        if !same_params(&def.params, &imp.params) || def.ret != imp.ret {
            let show = |e: &Entry| {
                let ps: Vec<String> = e
                    .params
                    .iter()
                    .map(|p| format!("{}: {}", p.name, p.ty.name()))
                    .collect();
                format!("({}) -> {}", ps.join(", "), e.ret.name())
            };
            return err(format!(
                "`{}` {} must take the parameters and return the type of `{target}` {}",
                sig.name,
                show(imp),
                show(def)
            ));
        }
        let (row, row_title, unit) = (def.row, def.row_title, def.unit.clone());
        entries[d].implementation = Some(i);
        let imp = &mut entries[i];
        imp.implements = Some(d);
        imp.row = row;
        imp.row_title = row_title;
        imp.unit = unit;
    }
    Ok(())
}

/// Marks the entries and claims that depend on a literal form of the table. A call depends on
/// what it expands: the callee's implementation where it has one (`effective`).
fn of_table(entries: &mut [Entry], effective: &[usize]) {
    // Memoized over the call graph, which has no cycle: 0 unknown, 1 no, 2 yes.
    fn entry(i: usize, entries: &[Entry], effective: &[usize], memo: &mut [u8]) -> bool {
        if memo[i] == 0 {
            let e = &entries[i];
            let yes = e.kind == EntryKind::Literal || expr(&e.body, entries, effective, memo);
            memo[i] = if yes { 2 } else { 1 };
        }
        memo[i] == 2
    }
    fn expr(x: &TExpr, entries: &[Entry], effective: &[usize], memo: &mut [u8]) -> bool {
        if let TKind::Call(j, _) = &x.kind {
            if entry(effective[*j], entries, effective, memo) {
                return true;
            }
        }
        x.children()
            .into_iter()
            .any(|c| expr(c, entries, effective, memo))
    }
    let mut memo = vec![0u8; entries.len()];
    // A claim is checked against the generated function, so its entry's part is that of the
    // body the function computes: the implementation where there is one.
    let marks: Vec<(bool, Vec<bool>)> = (0..entries.len())
        .map(|i| {
            let own = entry(i, entries, effective, &mut memo);
            let generated = entry(effective[i], entries, effective, &mut memo);
            let claims = entries[i]
                .claims
                .iter()
                .map(|c| generated || expr(&c.expr, entries, effective, &mut memo))
                .collect();
            (own, claims)
        })
        .collect();
    for (e, (own, claims)) in entries.iter_mut().zip(marks) {
        e.of_table = own;
        for (c, t) in e.claims.iter_mut().zip(claims) {
            c.of_table = t;
        }
    }
}
