//! Markdown pieces the documents share: inline math, table cells, per-layout alternatives.

/// Inline math for GitHub: `` $`..`$ ``, whose content Markdown leaves as it is.
pub(super) fn m(tex: &str) -> String {
    format!("$`{tex}`$")
}

/// Several equations, each its own inline math, so that a long cell can wrap between them.
pub(super) fn eqs(list: &[String]) -> String {
    list.iter().map(|e| m(e)).collect::<Vec<_>>().join(", ")
}

/// Text for a Markdown table cell: `|` escaped.
pub(super) fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// One rendering if both layouts agree, else both, labelled.
pub(super) fn per_layout(sv: &str, vs: &str, sep: &str) -> String {
    if sv == vs {
        sv.to_string()
    } else {
        format!("`sv`: {sv}{sep}`vs`: {vs}")
    }
}

/// Doc text for rustdoc: the characters Markdown would read as syntax (`[` `]` as a link,
/// which rustdoc warns of, `*` `_` opening emphasis, `<` opening an HTML tag, `\` escaping)
/// escaped with `\`, except in code spans and fenced code blocks, which Markdown leaves as
/// they are. A code span may run over lines; a run of backticks with no run of the same length
/// after it is text.
pub(crate) fn escape_doc(lines: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    // The lines of the paragraph so far: code spans do not run past its end.
    let mut paragraph: Vec<&str> = Vec::new();
    // The fence that opened the code block we are in: its character and length.
    let mut fenced: Option<(char, usize)> = None;
    for line in lines {
        let fence = fence_of(line);
        let code = match (fenced, fence) {
            // A fence closes the block it opened: the same character, at least as many.
            (Some((c, n)), Some((d, m))) if c == d && m >= n => {
                fenced = None;
                true
            }
            (Some(_), _) => true,
            (None, Some(f)) => {
                fenced = Some(f);
                true
            }
            // An indented code block: four spaces, not within a paragraph.
            (None, None) => paragraph.is_empty() && line.starts_with("    "),
        };
        if code || line.trim().is_empty() {
            flush(&mut paragraph, &mut out);
            out.push(line.clone());
        } else {
            paragraph.push(line);
        }
    }
    flush(&mut paragraph, &mut out);
    out
}

/// The fence a line is (at most three spaces, then three or more backticks or tildes): its
/// character and length.
fn fence_of(line: &str) -> Option<(char, usize)> {
    let rest = line
        .strip_prefix("   ")
        .or_else(|| line.strip_prefix("  "))
        .or_else(|| line.strip_prefix(' '))
        .unwrap_or(line);
    let c = rest.chars().next().filter(|c| *c == '`' || *c == '~')?;
    let n = rest.chars().take_while(|&d| d == c).count();
    (n >= 3).then_some((c, n))
}

/// The lines of `paragraph`, escaped, onto `out`.
fn flush(paragraph: &mut Vec<&str>, out: &mut Vec<String>) {
    if !paragraph.is_empty() {
        out.extend(
            escape_text(&paragraph.join("\n"))
                .split('\n')
                .map(str::to_string),
        );
        paragraph.clear();
    }
}

/// [`escape_doc`] of one paragraph.
fn escape_text(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c == '`' {
            let n = chars[i..].iter().take_while(|&&c| c == '`').count();
            let end = closing_run(&chars, i + n, n).unwrap_or(i + n);
            out.extend(&chars[i..end]);
            i = end;
            continue;
        }
        let prev = i.checked_sub(1).map(|j| chars[j]);
        let next = chars.get(i + 1).copied();
        let opens = next.is_some_and(|n| !n.is_whitespace());
        let escape = match c {
            '[' | ']' | '\\' => true,
            '*' => opens,
            '_' => opens && !prev.is_some_and(char::is_alphanumeric),
            '<' => next.is_some_and(|n| n.is_ascii_alphabetic() || "/!?".contains(n)),
            _ => false,
        };
        if escape {
            out.push('\\');
        }
        out.push(c);
        i += 1;
    }
    out
}

/// The end of the run of exactly `n` backticks that closes a code span opened before `from`.
fn closing_run(chars: &[char], from: usize, n: usize) -> Option<usize> {
    let mut j = from;
    while j < chars.len() {
        if chars[j] == '`' {
            let m = chars[j..].iter().take_while(|&&c| c == '`').count();
            if m == n {
                return Some(j + m);
            }
            j += m;
        } else {
            j += 1;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::escape_doc;

    fn esc(lines: &[&str]) -> Vec<String> {
        escape_doc(&lines.iter().map(|l| l.to_string()).collect::<Vec<_>>())
    }

    #[test]
    fn brackets_are_escaped_outside_code_spans_only() {
        assert_eq!(
            esc(&["R = 1 + 2s[v×] + 2[v×][v×], and `skew(v)` is `[v×]`."]),
            ["R = 1 + 2s\\[v×\\] + 2\\[v×\\]\\[v×\\], and `skew(v)` is `[v×]`."]
        );
        // A span over two lines, and one of two backticks holding one.
        assert_eq!(
            esc(&["a `[x", "y]` b [c]", "``a ` [b]`` [d]"]),
            ["a `[x", "y]` b \\[c\\]", "``a ` [b]`` \\[d\\]"]
        );
        // A lone backtick opens nothing: what follows is text.
        assert_eq!(esc(&["a ` [b]"]), ["a ` \\[b\\]"]);
    }

    #[test]
    fn emphasis_tags_and_backslashes_are_escaped_where_markdown_reads_them() {
        assert_eq!(
            esc(&["q* = (s, -v), (q₀ q₁)* and *x*, q_dot and _x_; u <= 1 <T> a\\b"]),
            ["q* = (s, -v), (q₀ q₁)* and \\*x\\*, q_dot and \\_x_; u <= 1 \\<T> a\\\\b"]
        );
    }

    #[test]
    fn fenced_blocks_are_left_alone() {
        assert_eq!(
            esc(&["[a]", "```text", "[b] `", "```", "[c]", "", "[d]"]),
            ["\\[a\\]", "```text", "[b] `", "```", "\\[c\\]", "", "\\[d\\]"]
        );
        assert!(esc(&[]).is_empty());
        // A backtick does not open a span past the end of its paragraph.
        assert_eq!(esc(&["a `", "", "[b] `"]), ["a `", "", "\\[b\\] `"]);
    }

    #[test]
    fn a_fence_closes_only_the_block_it_opened() {
        // A `~~~` block is not closed by backticks, nor a four-backtick block by three.
        assert_eq!(
            esc(&["~~~", "[a]", "```", "[b]", "~~~", "[c]"]),
            ["~~~", "[a]", "```", "[b]", "~~~", "\\[c\\]"]
        );
        assert_eq!(
            esc(&["````", "```", "[a]", "````", "[b]"]),
            ["````", "```", "[a]", "````", "\\[b\\]"]
        );
    }

    #[test]
    fn an_indented_code_block_is_left_alone_but_not_a_paragraphs_indented_line() {
        assert_eq!(
            esc(&["[a]", "    [b]", "", "    [c] *d*", "[e]"]),
            ["\\[a\\]", "    \\[b\\]", "", "    [c] *d*", "\\[e\\]"]
        );
    }
}
