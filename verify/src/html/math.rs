//! LaTeX to MathML Core with pulldown-latex, for the formulas CONVENTIONS.md writes
//! (`quatspec_codegen::docs::latex`): Chromium and Firefox render MathML without a script.

use std::convert::Infallible;

use pulldown_latex::{push_mathml, Parser, RenderConfig, Storage};

/// The `<math>` element of one formula, or `None` where pulldown-latex cannot parse it (the
/// page then shows the LaTeX source and counts it).
pub fn mathml(latex: &str) -> Option<String> {
    let storage = Storage::new();
    // The events first: a parse error is an `Err` event, which the renderer would draw in red
    // inside the formula instead of reporting it.
    let events = Parser::new(latex, &storage)
        .collect::<Result<Vec<_>, _>>()
        .ok()?;
    let mut out = String::new();
    push_mathml(
        &mut out,
        events.into_iter().map(Ok::<_, Infallible>),
        RenderConfig::default(),
    )
    .ok()?;
    // pulldown-latex keeps `\_` (an underscore in a name: `\operatorname{from\_axis}`) as
    // written; the text is an underscore.
    Some(out.replace("\\_", "_"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_formula_becomes_math_and_a_broken_one_none() {
        let m = mathml(r"\lVert q \rVert = \sqrt{s^2 + \mathbf{v} \cdot \mathbf{v}}").expect("ok");
        assert!(m.starts_with("<math"), "{m}");
        assert!(m.contains("<msqrt>"), "{m}");
        let m = mathml(r"\operatorname{from\_axis}(x)").expect("ok");
        assert!(m.contains("from_axis") && !m.contains('\\'), "{m}");
        assert_eq!(mathml(r"\frac{1}{"), None);
        assert_eq!(mathml(r"a^b^c"), None);
    }
}
