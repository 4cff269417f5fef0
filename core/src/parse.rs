//! Parsing: spec text to syn's syntax tree of its entries, with every error of reading it (bad
//! UTF-8, brackets nested too deep or unbalanced, syntax) at its file, line and column.

use proc_macro2::Span;
use syn::spanned::Spanned;

use crate::check::limits::{too_deep_bracket, MAX_NESTING};
use crate::error::{Pos, SpecError};

type Result<T> = std::result::Result<T, SpecError>;

/// The text of a spec from raw bytes (reporting invalid UTF-8 with its position).
pub fn text_of<'a>(file: &str, bytes: &'a [u8]) -> Result<&'a str> {
    std::str::from_utf8(bytes).map_err(|e| {
        let good = &bytes[..e.valid_up_to()];
        // The prefix is valid UTF-8 by construction.
        let text = std::str::from_utf8(good).unwrap_or("");
        let line = text.matches('\n').count() + 1;
        let col = text.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        SpecError::new(
            file,
            Pos::new(line, col),
            "the spec is not valid UTF-8 here",
        )
    })
}

/// The entries of a spec, as syn's `fn` items.
pub fn parse(file: &str, source: &str) -> Result<Vec<syn::ItemFn>> {
    if let Some(pos) = too_deep_bracket(source) {
        return Err(SpecError::new(
            file,
            pos,
            format!(
                "brackets nest more than {MAX_NESTING} deep here: the generator parses each level \
                 by recursion; bind inner parts with `let`"
            ),
        ));
    }
    if source.trim().is_empty() {
        return Err(SpecError::new(
            file,
            Pos::new(1, 1),
            "the spec is empty: expected at least one entry `fn name(..) -> Type { .. }`",
        ));
    }
    let ast = syn::parse_file(source).map_err(|e| file_error(file, source, &e))?;
    if ast.items.is_empty() {
        return Err(SpecError::new(
            file,
            Pos::new(1, 1),
            "the spec has no entries: expected `fn name(..) -> Type { .. }`",
        ));
    }
    if let Some(attr) = ast.attrs.first() {
        return Err(err_at(
            file,
            attr.span(),
            "inner attributes are not part of the spec language",
        ));
    }
    ast.items
        .into_iter()
        .map(|item| match item {
            syn::Item::Fn(f) => Ok(f),
            other => Err(err_at(
                file,
                other.span(),
                "expected an entry `fn name(..) -> Type { .. }`",
            )),
        })
        .collect()
}

/// Just after the last character of the spec that is not whitespace.
fn end_pos(source: &str) -> Pos {
    let text = source.trim_end();
    let line = text.matches('\n').count() + 1;
    let col = text.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Pos::new(line, col)
}

pub(crate) fn syn_error(file: &str, end: Pos, e: &syn::Error) -> SpecError {
    // syn reports the end of its whole input with the call-site span, which has no source text.
    let pos = if e.span().source_text().is_none() {
        end
    } else {
        Pos::of(e.span())
    };
    let mut msg = e.to_string();
    // The end of a bracket group: the span is its closing bracket.
    if let Some(rest) = msg.strip_prefix("unexpected end of input") {
        if let Some(close) = e
            .span()
            .source_text()
            .filter(|t| matches!(t.as_str(), ")" | "]" | "}"))
        {
            msg = format!("unexpected `{close}`{rest}");
        }
    }
    SpecError::new(file, pos, msg)
}

/// An error of `syn::parse_file`: lexer errors (unbalanced brackets, unterminated comments)
/// and the end of the file get messages of their own.
fn file_error(file: &str, source: &str, e: &syn::Error) -> SpecError {
    // syn drops a byte order mark before it reads the file.
    let text = source.trim_start_matches('\u{feff}');
    if let Err(lex) = text.parse::<proc_macro2::TokenStream>() {
        let pos = Pos::of(lex.span());
        let line = text.split('\n').nth(pos.line - 1).unwrap_or("");
        let mut rest = line.chars().skip(pos.col - 1);
        let msg = match (rest.next(), rest.next()) {
            (Some(c @ ('(' | '[' | '{')), _) => format!(
                "this `{c}` is never closed: the spec is truncated or a closing bracket is missing"
            ),
            (Some(c @ (')' | ']' | '}')), _) => {
                format!("unbalanced `{c}`: it does not match the innermost open bracket")
            }
            (Some('/'), Some('*')) => "this `/*` comment is never closed".to_string(),
            (Some(c), _) => format!(
                "cannot read the spec at {c:?}: an unterminated string or character, or a character that is not Rust syntax"
            ),
            (None, _) => "cannot read the spec here".to_string(),
        };
        return SpecError::new(file, pos, msg);
    }
    let mut err = syn_error(file, end_pos(source), e);
    if e.span().source_text().is_none() {
        if let Some(rest) = err.message.strip_prefix("unexpected end of input") {
            err.message = format!("unexpected end of input: the spec is truncated{rest}");
        }
    }
    err
}

/// The source text of an expression as written (one line, spaces folded).
pub(crate) fn source_text(e: &syn::Expr) -> String {
    let text = e.span().source_text().unwrap_or_else(|| quote_free_text(e));
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn quote_free_text(e: &syn::Expr) -> String {
    use quote::ToTokens;
    e.to_token_stream().to_string()
}

/// An error at the start of `span`.
pub(crate) fn err_at(file: &str, span: Span, msg: impl Into<String>) -> SpecError {
    SpecError::new(file, Pos::of(span), msg)
}

/// The text of a block between its braces, dedented, from the spec's `lines`.
pub(crate) fn formula_text(lines: &[&str], block: &syn::Block) -> String {
    let open = block.brace_token.span.open().start();
    let close = block.brace_token.span.close().start();
    let mut body: Vec<String> = Vec::new();
    for l in open.line..=close.line {
        let Some(text) = lines.get(l.wrapping_sub(1)) else {
            continue;
        };
        let chars: Vec<char> = text.chars().collect();
        let from = if l == open.line {
            (open.column + 1).min(chars.len())
        } else {
            0
        };
        let to = if l == close.line {
            close.column.min(chars.len())
        } else {
            chars.len()
        };
        if from <= to {
            body.push(chars[from..to].iter().collect());
        }
    }
    while body.first().is_some_and(|l| l.trim().is_empty()) {
        body.remove(0);
    }
    while body.last().is_some_and(|l| l.trim().is_empty()) {
        body.pop();
    }
    let indent = body
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.len() - l.trim_start().len())
        .min()
        .unwrap_or(0);
    body.iter()
        .map(|l| {
            if l.len() >= indent {
                l[indent..].trim_end()
            } else {
                l.trim()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}
