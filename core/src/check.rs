//! The check: from syn's entries to the typed model. Signatures first, then bodies, claims and
//! guards, then the limits of the whole spec, then the facts the model records once for the
//! stages after it (row titles, which entries and claims are the table's).

pub mod limits;
pub mod names;
mod signature;
mod typecheck;

use crate::error::{Pos, SpecError};
use crate::model::{Checked, Claim, Entry, EntryKind, Spec, TExpr, TKind, Type};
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
    limits::check_cycles(file, &entries, &calls)?;
    limits::check_expansion_size(file, &entries, &calls)?;
    limits::check_inlined_depth(file, &entries, &calls)?;
    of_table(&mut entries);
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
    for (i, s) in sigs.iter().enumerate() {
        if let Some((name, pos, _)) = &s.checked {
            let clash = sigs.iter().any(|o| &o.name == name)
                || sigs[..i]
                    .iter()
                    .any(|o| o.checked.as_ref().is_some_and(|c| &c.0 == name));
            if clash {
                return Err(SpecError::new(
                    file,
                    *pos,
                    format!("`{name}` is already the name of another generated function"),
                ));
            }
        }
    }
    Ok(sigs)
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
        of_table: false,
        params: sig.params.clone(),
        ret: sig.ret,
        locals: ck.locals,
        body,
        formula: formula_text(lines, &f.block),
    };
    Ok((entry, calls))
}

/// Marks the entries and claims that depend on a literal form of the table.
fn of_table(entries: &mut [Entry]) {
    // Memoized over the call graph, which has no cycle: 0 unknown, 1 no, 2 yes.
    fn entry(i: usize, entries: &[Entry], memo: &mut [u8]) -> bool {
        if memo[i] == 0 {
            let e = &entries[i];
            let yes = e.kind == EntryKind::Literal || expr(&e.body, entries, memo);
            memo[i] = if yes { 2 } else { 1 };
        }
        memo[i] == 2
    }
    fn expr(x: &TExpr, entries: &[Entry], memo: &mut [u8]) -> bool {
        if let TKind::Call(j, _) = &x.kind {
            if entry(*j, entries, memo) {
                return true;
            }
        }
        x.children().into_iter().any(|c| expr(c, entries, memo))
    }
    let mut memo = vec![0u8; entries.len()];
    let marks: Vec<(bool, Vec<bool>)> = (0..entries.len())
        .map(|i| {
            let own = entry(i, entries, &mut memo);
            let claims = entries[i]
                .claims
                .iter()
                .map(|c| own || expr(&c.expr, entries, &mut memo))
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
