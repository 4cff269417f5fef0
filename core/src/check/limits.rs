//! The limits of a spec: how deep it may nest and how large it may expand, and the call graph
//! that must have no cycle. The parse, the check, the expansion, the emitter and prettyplease
//! recurse once per level of an expression, so the spec is refused with an error at its place
//! before any of them could run out of stack ([`crate::stack`]).

use crate::error::{Pos, SpecError};
use crate::model::{Entry, LetPat, TExpr, TKind};

type Result<T> = std::result::Result<T, SpecError>;

/// The deepest nesting of brackets the spec may have: syn's parse recurses through each.
pub const MAX_NESTING: usize = 256;

/// The deepest an expression of the spec may be, counted in operations from its root (a sum of
/// n terms is n deep): the check, the expansion, the emitter and prettyplease recurse through
/// each level.
pub const MAX_DEPTH: usize = 1000;

/// The line and column of the first bracket that opens deeper than [`MAX_NESTING`], outside
/// comments, strings and character literals.
pub(crate) fn too_deep_bracket(source: &str) -> Option<Pos> {
    let chars: Vec<char> = source.chars().collect();
    let (mut line, mut col, mut depth) = (1, 1, 0usize);
    let mut i = 0;
    let advance = |i: &mut usize, line: &mut usize, col: &mut usize| {
        if chars.get(*i) == Some(&'\n') {
            *line += 1;
            *col = 1;
        } else {
            *col += 1;
        }
        *i += 1;
    };
    while i < chars.len() {
        let (c, next) = (chars[i], chars.get(i + 1).copied());
        match (c, next) {
            ('/', Some('/')) => {
                while i < chars.len() && chars[i] != '\n' {
                    advance(&mut i, &mut line, &mut col);
                }
                continue;
            }
            ('/', Some('*')) => {
                // Block comments nest in Rust.
                let mut open = 0usize;
                while i < chars.len() {
                    match (chars[i], chars.get(i + 1).copied()) {
                        ('/', Some('*')) => {
                            open += 1;
                            advance(&mut i, &mut line, &mut col);
                        }
                        ('*', Some('/')) => {
                            open -= 1;
                            advance(&mut i, &mut line, &mut col);
                            if open == 0 {
                                advance(&mut i, &mut line, &mut col);
                                break;
                            }
                        }
                        _ => {}
                    }
                    advance(&mut i, &mut line, &mut col);
                }
                continue;
            }
            ('"', _) => {
                advance(&mut i, &mut line, &mut col);
                while i < chars.len() && chars[i] != '"' {
                    if chars[i] == '\\' {
                        advance(&mut i, &mut line, &mut col);
                    }
                    advance(&mut i, &mut line, &mut col);
                }
            }
            ('(' | '[' | '{', _) => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Some(Pos::new(line, col));
                }
            }
            (')' | ']' | '}', _) => depth = depth.saturating_sub(1),
            _ => {}
        }
        advance(&mut i, &mut line, &mut col);
    }
    None
}

/// Rejects a call graph with a cycle (`calls[i]`: the entries entry i calls, with the place of
/// each call), naming the chain of entries.
pub(crate) fn check_cycles(
    file: &str,
    entries: &[Entry],
    calls: &[Vec<(usize, Pos)>],
) -> Result<()> {
    // 0 = unvisited, 1 = on the stack, 2 = done.
    let mut state = vec![0u8; entries.len()];
    fn visit(
        i: usize,
        file: &str,
        entries: &[Entry],
        calls: &[Vec<(usize, Pos)>],
        state: &mut [u8],
        stack: &mut Vec<usize>,
    ) -> Result<()> {
        state[i] = 1;
        stack.push(i);
        for &(j, pos) in &calls[i] {
            if state[j] == 1 {
                let start = stack.iter().position(|&k| k == j).unwrap_or(0);
                let mut chain: Vec<&str> = stack[start..]
                    .iter()
                    .map(|&k| entries[k].name.as_str())
                    .collect();
                chain.push(&entries[j].name);
                return Err(SpecError::new(
                    file,
                    pos,
                    format!("recursive call: {}", chain.join(" -> ")),
                ));
            }
            if state[j] == 0 {
                visit(j, file, entries, calls, state, stack)?;
            }
        }
        stack.pop();
        state[i] = 2;
        Ok(())
    }
    for i in 0..entries.len() {
        if state[i] == 0 {
            visit(i, file, entries, calls, &mut state, &mut Vec::new())?;
        }
    }
    Ok(())
}

/// The most operations an entry may expand to, counting every call inlined in full: specs
/// whose calls nest into an exponential expansion are rejected here instead of hanging later.
pub const MAX_EXPANSION: u64 = 2_000_000;

fn expr_size(e: &TExpr) -> u64 {
    1 + e.children().into_iter().map(expr_size).sum::<u64>()
}

/// Rejects entries whose fully inlined expansion would exceed [`MAX_EXPANSION`] operations
/// (`calls[i]`: the entries whose bodies entry i inlines).
pub(crate) fn check_expansion_size(
    file: &str,
    entries: &[Entry],
    calls: &[Vec<(usize, Pos)>],
) -> Result<()> {
    // Entries form a DAG (cycles were rejected): sizes by memoized recursion.
    fn size(
        i: usize,
        entries: &[Entry],
        calls: &[Vec<(usize, Pos)>],
        memo: &mut Vec<Option<u64>>,
    ) -> u64 {
        if let Some(s) = memo[i] {
            return s;
        }
        let e = &entries[i];
        let mut total = expr_size(&e.body);
        for &(j, _) in &calls[i] {
            total = total.saturating_add(size(j, entries, calls, memo));
        }
        memo[i] = Some(total);
        total
    }
    let mut memo = vec![None; entries.len()];
    for (i, e) in entries.iter().enumerate() {
        let n = size(i, entries, calls, &mut memo);
        if n > MAX_EXPANSION {
            return Err(SpecError::new(
                file,
                e.pos,
                format!(
                    "`{}` would expand to more than {MAX_EXPANSION} operations with every call inlined: \
                     its calls nest too deeply",
                    e.name
                ),
            ));
        }
    }
    Ok(())
}

/// The deepest an entry may be with every call expanded in place and every `let` written where
/// it is used, counted as [`MAX_DEPTH`] counts (an upper bound of the depth of the expression
/// the generator builds): the expansion, the emitter and prettyplease recurse through each
/// level. A chain of 20,000 entries, each calling the one before, overflowed the generator's
/// 64 MiB stack; 3,000 did not.
pub const MAX_INLINED_DEPTH: usize = 2000;

/// The depth of `e` with the entries it calls (`entry_depth`, their bodies' depths with their
/// parameters at depth 0) and its locals (`local_depth`, by slot) written in place.
fn inlined_depth(
    e: &TExpr,
    entry_depth: &[usize],
    effective: &[usize],
    local_depth: &mut [usize],
) -> usize {
    match &e.kind {
        TKind::Num(_) => 1,
        TKind::Local(slot) => local_depth.get(*slot).copied().unwrap_or(0),
        TKind::Let(pat, value, body) => {
            let d = inlined_depth(value, entry_depth, effective, local_depth);
            match pat {
                LetPat::Bind(slot) => set_depth(local_depth, *slot, d),
                LetPat::Parts(a, b) => {
                    set_depth(local_depth, *a, d + 1);
                    set_depth(local_depth, *b, d + 1);
                }
            }
            inlined_depth(body, entry_depth, effective, local_depth)
        }
        TKind::Call(j, args) => {
            let args = args
                .iter()
                .map(|a| inlined_depth(a, entry_depth, effective, local_depth))
                .max()
                .unwrap_or(0);
            let callee = effective.get(*j).copied().unwrap_or(*j);
            1 + args + entry_depth.get(callee).copied().unwrap_or(0)
        }
        _ => {
            1 + e
                .children()
                .into_iter()
                .map(|c| inlined_depth(c, entry_depth, effective, local_depth))
                .max()
                .unwrap_or(0)
        }
    }
}

fn set_depth(local_depth: &mut [usize], slot: usize, d: usize) {
    if let Some(x) = local_depth.get_mut(slot) {
        *x = d;
    }
}

/// Rejects entries deeper than [`MAX_INLINED_DEPTH`] with their calls and `let`s in place,
/// at the first such entry, callees before callers (taken in an order that needs no recursion
/// through the calls, which can chain as long as the spec is). `calls[i]`: the entries whose
/// bodies entry i inlines; `effective[j]`: the entry whose body a call of j inlines.
pub(crate) fn check_inlined_depth(
    file: &str,
    entries: &[Entry],
    calls: &[Vec<(usize, Pos)>],
    effective: &[usize],
) -> Result<()> {
    // Kahn's order over the call graph (a DAG: cycles were rejected), callees first.
    let n = entries.len();
    let mut pending: Vec<usize> = calls.iter().map(|c| c.len()).collect();
    let mut callers: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, c) in calls.iter().enumerate() {
        for &(j, _) in c {
            callers[j].push(i);
        }
    }
    let mut ready: Vec<usize> = (0..n).rev().filter(|&i| pending[i] == 0).collect();
    let mut depth = vec![0usize; n];
    while let Some(i) = ready.pop() {
        let e = &entries[i];
        let mut local_depth = vec![0usize; e.locals.len()];
        depth[i] = inlined_depth(&e.body, &depth, effective, &mut local_depth);
        if depth[i] > MAX_INLINED_DEPTH {
            return Err(SpecError::new(
                file,
                e.pos,
                format!(
                    "`{}` is more than {MAX_INLINED_DEPTH} operations deep with the entries it calls \
                     and its `let`s written in place: the generator recurses through each level; \
                     compute less in one chain of calls and `let`s",
                    e.name
                ),
            ));
        }
        for &k in &callers[i] {
            pending[k] -= 1;
            if pending[k] == 0 {
                ready.push(k);
            }
        }
    }
    Ok(())
}
