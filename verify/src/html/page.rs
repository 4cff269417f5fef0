//! The HTML text of the page: the summary, the sweep plots, each row of both layouts (its
//! formulas, checks and findings) and the error distributions, with an inline stylesheet and
//! no script. Every plot is followed by the numbers behind it in a table.

use std::fmt::Write;

use quatspec_codegen::docs::latex;
use quatspec_core::{EntryKind, Layout, Spec};

use super::sweeps::{self, Distribution, Histogram, Sweep, BINS};
use super::{math, plots};
use crate::adapters::Audited;
use crate::vectors::Precision;
use crate::{Check, Input, Status};

/// Text for HTML: `&`, `<`, `>` and `"` escaped.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// A number in the page's tables: three significant digits, `NaN` and `∞` spelt out.
fn num(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "∞" } else { "−∞" }.into()
    } else if x == 0.0 {
        "0".into()
    } else {
        format!("{x:.3e}")
    }
}

/// A value of a counterexample: every digit, as the text report prints it.
fn values(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("[{}]", parts.join(", "))
}

const STYLE: &str = "\
body{font-family:system-ui,sans-serif;margin:0 auto;max-width:1180px;padding:0 16px 48px;\
color:#1b1b1b;line-height:1.45}\
h1{margin-top:24px}h2{border-bottom:2px solid #ccc;padding-bottom:4px;margin-top:40px}\
h3{margin-top:28px}\
table{border-collapse:collapse;font-size:13px;margin:8px 0}\
th,td{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}\
td.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}\
.proved,.passed{color:#176b2c}.failed{color:#b00020;font-weight:bold}\
.finding{color:#a34700;font-weight:bold}.na{color:#666}\
.formulas li{margin:6px 0;overflow-x:auto}\
code{font-size:90%}code.latex{background:#fff3f3}\
figure{margin:16px 0;border:1px solid #ddd;padding:8px}\
figure svg{max-width:100%;height:auto}\
.grid{display:flex;flex-wrap:wrap;gap:8px}.grid figure{margin:0;width:390px}\
.finding-box{border-left:4px solid #a34700;padding:2px 10px;margin:8px 0;background:#fff8f0}\
.failed-box{border-left:4px solid #b00020;padding:2px 10px;margin:8px 0;background:#fff0f0}\
nav a{margin-right:6px}.legend{font-size:13px;margin:2px 0}.legend>span{margin-right:14px}";

/// What the page is built from.
pub struct Parts<'a> {
    pub spec: &'a Spec,
    /// The project's audit (empty where the page is of another implementation's).
    pub checks: &'a [Check],
    pub other: Option<&'a Audited>,
    pub sweeps: &'a [Sweep],
    pub distributions: &'a [Distribution],
}

/// The page, and its counts for the command's summary line.
pub struct Rendered {
    pub html: String,
    pub plots: usize,
    pub formulas: usize,
    pub unrendered: usize,
}

struct Out {
    s: String,
    plots: usize,
    formulas: usize,
    unrendered: usize,
}

impl Out {
    fn push(&mut self, s: &str) {
        self.s.push_str(s);
    }

    /// A formula as MathML, or its LaTeX source in `<code>` where it cannot be converted.
    fn formula(&mut self, tex: &str) {
        self.formulas += 1;
        match math::mathml(tex) {
            Some(m) => self.s.push_str(&m),
            None => {
                self.unrendered += 1;
                let _ = write!(
                    self.s,
                    "<code class=\"latex\" title=\"not rendered: LaTeX source\">{}</code>",
                    escape(tex)
                );
            }
        }
    }

    /// A plot, or the error plotters gave in its place.
    fn plot(&mut self, svg: Result<String, String>) {
        match svg {
            Ok(svg) => {
                self.plots += 1;
                self.s.push_str(&svg);
            }
            Err(e) => {
                let _ = write!(
                    self.s,
                    "<p class=\"failed\">The plot could not be drawn: {}</p>",
                    escape(&e)
                );
            }
        }
    }
}

fn status_class(s: Status) -> &'static str {
    match s {
        Status::Proved => "proved",
        Status::Passed => "passed",
        Status::Failed => "failed",
        Status::Finding => "finding",
        Status::NotApplicable => "na",
    }
}

/// The rows the spec's entries name, in order.
fn rows(spec: &Spec) -> Vec<u32> {
    let mut r: Vec<u32> = spec.entries.iter().filter_map(|e| e.row).collect();
    r.sort_unstable();
    r.dedup();
    r
}

fn row_title(spec: &Spec, row: u32) -> String {
    spec.entries
        .iter()
        .find(|e| e.row == Some(row))
        .and_then(|e| e.row_title)
        .map_or_else(|| format!("Row {row}"), str::to_string)
}

/// Renders the page.
pub fn render(parts: &Parts) -> Rendered {
    let mut o = Out {
        s: String::new(),
        plots: 0,
        formulas: 0,
        unrendered: 0,
    };
    let checks: &[Check] = match parts.other {
        Some(a) => &a.checks,
        None => parts.checks,
    };
    let subject = match parts.other {
        Some(a) => a.name.to_string(),
        None => "the generated code".to_string(),
    };
    let hash = quatspec_core::sha256::sha256_hex(parts.spec.source.as_bytes());
    let _ = writeln!(
        o.s,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>quatspec audit of {}</title>\n<style>{STYLE}</style>\n</head>\n<body>",
        escape(&subject)
    );
    header(&mut o, parts, checks, &subject, &hash);
    if let Some(a) = parts.other {
        implementation(&mut o, a);
    }
    sweep_section(&mut o, parts.sweeps);
    for layout in Layout::ALL {
        layout_section(&mut o, parts, checks, layout);
    }
    other_checks(&mut o, parts, checks);
    distribution_section(&mut o, parts.distributions);
    let _ = writeln!(
        o.s,
        "<footer><h2 id=\"about\">About this page</h2><p>Written by <code>quatspec-verify \
         --html</code> from the audit's checks as the audit produced them. It needs no network \
         and has no script: the formulas are MathML (rendered from the LaTeX of \
         CONVENTIONS.md by pulldown-latex; {} of {} formulas could not be converted and are \
         shown as LaTeX source in a <code>code</code> element), the plots are SVG drawn by \
         plotters ({} plots), each followed by the numbers behind it.</p></footer>\n\
         </body>\n</html>",
        o.unrendered, o.formulas, o.plots
    );
    Rendered {
        html: o.s,
        plots: o.plots,
        formulas: o.formulas,
        unrendered: o.unrendered,
    }
}

fn header(o: &mut Out, parts: &Parts, checks: &[Check], subject: &str, hash: &str) {
    let count = |s: Status| checks.iter().filter(|c| c.status == s).count();
    let _ = writeln!(
        o.s,
        "<header><h1>quatspec audit of {}</h1>\n<p>Spec <code>{}</code> (sha256 \
         <code>{hash}</code>). {} checks: <span class=\"proved\">{} proved</span>, \
         <span class=\"passed\">{} passed</span>, <span class=\"failed\">{} failed</span>, \
         <span class=\"finding\">{} findings of the table</span>, <span class=\"na\">{} not \
         applicable</span>.</p>",
        escape(subject),
        escape(&parts.spec.file),
        checks.len(),
        count(Status::Proved),
        count(Status::Passed),
        count(Status::Failed),
        count(Status::Finding),
        count(Status::NotApplicable),
    );
    o.push(
        "<p><b>proved</b>: shown exactly on the expanded expressions; <b>passed</b>: every case \
         within tolerance; <b>failed</b>: a promise of the code audited is false; \
         <b>finding</b>: a statement of the table (one of its literal forms) is false on some \
         inputs, with a counterexample and the condition under which it holds; <b>not \
         applicable</b>: the implementation lacks a function the check calls. Errors are in \
         the check's own measure (relative to max(1, |a|, |b|) unless the claim says \
         otherwise).</p>\n<nav><b>Contents:</b> <a href=\"#sweeps\">near the singular \
         points</a>",
    );
    for layout in Layout::ALL {
        let _ = write!(
            o.s,
            " <a href=\"#layout-{0}\">the rows, layout {0}</a>",
            layout.name()
        );
    }
    o.push(" <a href=\"#distributions\">error distributions</a> <a href=\"#about\">about</a>");
    for layout in Layout::ALL {
        let _ = write!(o.s, "<br>Rows of {}:", layout.name());
        for r in rows(parts.spec) {
            let _ = write!(o.s, " <a href=\"#row-{0}-{r}\">{r}</a>", layout.name());
        }
    }
    o.push("</nav></header>\n");
}

fn implementation(o: &mut Out, a: &Audited) {
    let c = &a.convention;
    let shown = |v: Option<&'static str>| v.unwrap_or("not shown");
    let _ = write!(
        o.s,
        "<section id=\"implementation\"><h2>{}: conventions and comparison</h2>\n<p>Each check \
         of the generated code runs on {} and on the generated module of the same layout and \
         scalar type, on the same inputs: the column <b>ours</b> in the rows below is the \
         generated code's worst error.</p>\n<table><tr><th>convention</th><th>what its \
         functions show</th></tr>",
        escape(a.name),
        escape(a.name)
    );
    for (what, value) in c.rows() {
        let value = shown(value);
        let _ = write!(
            o.s,
            "<tr><td>{}</td><td>{}</td></tr>",
            escape(what),
            escape(value)
        );
    }
    o.push("</table>\n");
    let worse: Vec<(&Check, &Check)> = a
        .checks
        .iter()
        .filter(|c| c.accuracy && c.status != Status::NotApplicable)
        .filter_map(|c| ours(a, c).map(|o| (c, o)))
        .filter(|(c, o)| c.max_error > o.max_error)
        .collect();
    if !worse.is_empty() {
        o.push(
            "<p>Less accurate than the generated code on the same inputs (worst error in \
             ulp):</p>\n<table><tr><th>row</th><th>function</th><th>it</th><th>ours</th>\
             <th>check</th></tr>",
        );
        for (c, w) in worse {
            let eps = c.scalar.epsilon();
            let _ = write!(
                o.s,
                "<tr><td class=\"n\">{}</td><td><code>{}</code></td><td class=\"n\">{:.2}</td>\
                 <td class=\"n\">{:.2}</td><td>{}</td></tr>",
                c.row,
                escape(&c.name),
                c.max_error / eps,
                w.max_error / eps,
                escape(&c.claim)
            );
        }
        o.push("</table>\n");
    }
    let mut lacks: Vec<&str> = a
        .checks
        .iter()
        .filter(|c| c.status == Status::NotApplicable)
        .flat_map(|c| c.missing.iter().map(String::as_str))
        .collect();
    lacks.sort_unstable();
    lacks.dedup();
    if !lacks.is_empty() {
        let _ = writeln!(
            o.s,
            "<p>Not applicable: it has no function of the same meaning as {}.</p>",
            escape(&lacks.join(", "))
        );
    }
    o.push("</section>\n");
}

/// The generated code's check that matches an implementation's.
fn ours<'a>(a: &'a Audited, c: &Check) -> Option<&'a Check> {
    a.ours
        .iter()
        .find(|o| o.row == c.row && o.name == c.name && o.claim == c.claim)
}

fn sweep_section(o: &mut Out, all: &[Sweep]) {
    o.push(
        "<section id=\"sweeps\"><h2>Near the singular points: the table's form against the \
         function</h2>\n<p>Each plot is the error of the table's literal form (red in f64, \
         orange in f32) and of the generated public function (blue in f64, teal in f32), in f64 and f32, against the distance \
         d to the function's singular point, on log axes. Layout <code>sv</code>; the inputs \
         are fixed (the axis a = (0.36, −0.48, 0.8), exactly unit), rounded to the type, and \
         the same on every run. The reference is the test vectors' (the formula in exact \
         rationals or at 384 bits, rounded once); the error is in ulps of the largest \
         expected component.",
    );
    let _ = writeln!(
        o.s,
        " An error below {} ulp (0 included) is drawn at {}; one above {:.0e} ulp, and a \
         result that is not finite, at the top edge. The tables give every number, the point \
         d = 0 itself included.</p>",
        plots::FLOOR,
        plots::FLOOR,
        plots::TOP
    );
    for s in all {
        let title = format!(
            "Row {}: {} and {} near {}, error in ulp against the distance",
            s.row, s.function, s.literal, s.toward
        );
        let _ = writeln!(
            o.s,
            "<figure id=\"plot-{}\"><h3>Row {}: <code>{}</code> near {}</h3>",
            s.id,
            s.row,
            escape(s.function),
            escape(s.toward)
        );
        o.plot(plots::sweep(s, &title));
        legend(
            o,
            s.series.iter().map(|x| (x.label.as_str(), x.literal, x.p)),
        );
        let worst = |literal: bool, p: Precision| {
            s.series
                .iter()
                .filter(|x| x.literal == literal && x.p == p)
                .flat_map(|x| x.points.iter().map(|q| q.1).chain([x.at_point]))
                .fold(
                    0.0f64,
                    |a, e| if e.is_nan() { f64::INFINITY } else { a.max(e) },
                )
        };
        let _ = writeln!(
            o.s,
            "<figcaption>Inputs: {}. Worst error in f64: {} ulp for {}, {} ulp for \
             <code>{}</code>; in f32: {} and {} ulp.</figcaption>",
            escape(s.inputs),
            num(worst(true, Precision::F64)),
            escape(s.literal),
            num(worst(false, Precision::F64)),
            escape(s.function),
            num(worst(true, Precision::F32)),
            num(worst(false, Precision::F32)),
        );
        o.push("<details><summary>The numbers behind the plot (error in ulp)</summary><table>");
        for p in [Precision::F64, Precision::F32] {
            let series: Vec<_> = s.series.iter().filter(|x| x.p == p).collect();
            let _ = write!(o.s, "<tr><th>d ({})</th>", super::scalar_name(p));
            for x in &series {
                let _ = write!(o.s, "<th>{}</th>", escape(&x.label));
            }
            o.push("</tr>");
            let n = series.first().map_or(0, |x| x.points.len());
            for i in 0..n {
                let d = series[0].points[i].0;
                let _ = write!(o.s, "<tr><td class=\"n\">{d:.3e}</td>");
                for x in &series {
                    let _ = write!(o.s, "<td class=\"n\">{}</td>", num(x.points[i].1));
                }
                o.push("</tr>");
            }
            o.push("<tr><td class=\"n\">0 (the point)</td>");
            for x in &series {
                let _ = write!(o.s, "<td class=\"n\">{}</td>", num(x.at_point));
            }
            o.push("</tr>");
        }
        o.push("</table></details></figure>\n");
    }
    o.push("</section>\n");
}

/// The plot's legend: a coloured line and the label of each series.
fn legend<'a>(o: &mut Out, series: impl IntoIterator<Item = (&'a str, bool, Precision)>) {
    o.push("<p class=\"legend\">");
    for (label, literal, p) in series {
        let _ = write!(
            o.s,
            "<span><span style=\"color:{}\" aria-hidden=\"true\">━━</span> {}</span> ",
            plots::css_color(literal, p),
            escape(label)
        );
    }
    o.push("</p>\n");
}

fn layout_section(o: &mut Out, parts: &Parts, checks: &[Check], layout: Layout) {
    let _ = writeln!(
        o.s,
        "<section id=\"layout-{0}\"><h2>The rows, layout <code>{0}</code> (quaternions stored \
         <code>{1}</code>)</h2>",
        layout.name(),
        layout.describe()
    );
    for r in rows(parts.spec) {
        let _ = writeln!(
            o.s,
            "<section id=\"row-{}-{r}\" class=\"row\"><h3>Row {r}: {}</h3>",
            layout.name(),
            escape(&row_title(parts.spec, r))
        );
        formulas(o, parts.spec, r, layout);
        let mine: Vec<&Check> = checks
            .iter()
            .filter(|c| c.row == r && c.layout == layout)
            .collect();
        check_table(o, parts.other, &mine, layout);
        findings(o, &mine);
        o.push("</section>\n");
    }
    o.push("</section>\n");
}

/// The row's public functions and literal forms, each as the table writes it.
fn formulas(o: &mut Out, spec: &Spec, row: u32, layout: Layout) {
    o.push("<ul class=\"formulas\">");
    for (i, e) in spec.entries.iter().enumerate() {
        if e.row != Some(row) || !matches!(e.kind, EntryKind::Public | EntryKind::Literal) {
            continue;
        }
        let label = match e.kind {
            EntryKind::Literal => format!(
                "<code>table::{}</code> (the table's form as written)",
                escape(&e.name)
            ),
            _ => format!("<code>{}</code>", escape(&e.name)),
        };
        let _ = write!(o.s, "<li>{label}: ");
        let eqs = latex::definition(spec, i, layout);
        for (k, tex) in eqs.iter().enumerate() {
            if k > 0 {
                o.push(", ");
            }
            o.formula(tex);
        }
        o.push("</li>");
    }
    o.push("</ul>\n");
}

fn check_table(o: &mut Out, other: Option<&Audited>, checks: &[&Check], layout: Layout) {
    if checks.is_empty() {
        let _ = writeln!(
            o.s,
            "<p class=\"na\">No check of this row in layout {} in this run.</p>",
            layout.name()
        );
        return;
    }
    o.push(
        "<table><tr><th>scalar</th><th>on</th><th>function</th><th>status</th><th>cases</th>\
         <th>undefined</th><th>false</th><th>worst error</th>",
    );
    if other.is_some() {
        o.push("<th>ours</th>");
    }
    o.push("<th>tolerance</th><th>check</th></tr>\n");
    for c in checks {
        let on = match c.subject {
            crate::Subject::Spec => "spec",
            crate::Subject::Code => "code",
        };
        let _ = write!(
            o.s,
            "<tr><td>{}</td><td>{on}</td><td><code>{}</code></td><td class=\"{}\">{}</td>\
             <td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>\
             <td class=\"n\">{}</td>",
            c.scalar.name(),
            escape(&c.name),
            status_class(c.status),
            c.status.name(),
            c.cases,
            c.undefined,
            c.failures,
            num(c.max_error),
        );
        if let Some(a) = other {
            let w = ours(a, c).map_or("-".to_string(), |w| num(w.max_error));
            let _ = write!(o.s, "<td class=\"n\">{w}</td>");
        }
        let _ = writeln!(
            o.s,
            "<td class=\"n\">{}</td><td>{}</td></tr>",
            num(c.tolerance),
            escape(&c.claim)
        );
    }
    o.push("</table>\n");
}

/// The row's findings and failures, each with its counterexample and where it holds.
fn findings(o: &mut Out, checks: &[&Check]) {
    for c in checks
        .iter()
        .filter(|c| matches!(c.status, Status::Failed | Status::Finding))
    {
        let (class, verdict) = if c.status == Status::Failed {
            ("failed-box", "failed")
        } else {
            ("finding-box", "finding")
        };
        let how = crate::report::how_it_fails(c);
        let _ = write!(
            o.s,
            "<div class=\"{class}\"><p><b>{verdict}</b>: {} — {how}.</p>",
            escape(&c.claim)
        );
        if c.status == Status::Finding {
            let holds = c
                .holds_when
                .as_deref()
                .unwrap_or("no restriction of the catalogue makes it hold");
            let _ = write!(o.s, "<p>Holds when: {}.</p>", escape(holds));
        }
        if let Some(x) = &c.counterexample {
            o.push("<table><tr><th>counterexample</th><th>type</th><th>value</th></tr>");
            for Input {
                name,
                ty,
                values: v,
            } in &x.inputs
            {
                let _ = write!(
                    o.s,
                    "<tr><td>{}</td><td>{}</td><td><code>{}</code></td></tr>",
                    escape(name),
                    ty.name(),
                    values(v)
                );
            }
            let _ = write!(
                o.s,
                "<tr><td>left</td><td></td><td><code>{}</code></td></tr>\
                 <tr><td>right</td><td></td><td><code>{}</code></td></tr></table>",
                values(&x.lhs),
                values(&x.rhs)
            );
        }
        o.push("</div>\n");
    }
}

/// Checks of rows the spec does not name (an entry without a row is reported as row 0).
fn other_checks(o: &mut Out, parts: &Parts, checks: &[Check]) {
    let named = rows(parts.spec);
    let rest: Vec<&Check> = checks.iter().filter(|c| !named.contains(&c.row)).collect();
    if rest.is_empty() {
        return;
    }
    o.push("<section id=\"row-other\"><h2>Checks without a row</h2>\n");
    for layout in Layout::ALL {
        let mine: Vec<&Check> = rest
            .iter()
            .copied()
            .filter(|c| c.layout == layout)
            .collect();
        if mine.is_empty() {
            continue;
        }
        let _ = writeln!(o.s, "<h3>Layout {}</h3>", layout.name());
        check_table(o, parts.other, &mine, layout);
        findings(o, &mine);
    }
    o.push("</section>\n");
}

fn distribution_section(o: &mut Out, all: &[Distribution]) {
    let _ = write!(
        o.s,
        "<section id=\"distributions\"><h2>Error distributions of the public functions</h2>\n\
         <p>For each public function, its error in ulp on the inputs of the test vectors \
         (<code>quatspec-verify vectors</code>, layout <code>sv</code>: {} cases in f64 and {} \
         in f32, the hard cases of each regime and 40 random ones per function, seeded by the \
         function's name), against the vectors' expected values: cases per bin, f64 and f32 \
         as step lines.</p>\n<div class=\"grid\">",
        sweeps::cases(all, Precision::F64),
        sweeps::cases(all, Precision::F32)
    );
    for d in all {
        let title = format!("{}: cases per error bin in ulp, f64 and f32", d.function);
        let _ = write!(
            o.s,
            "<figure id=\"plot-dist-{0}\"><h4><code>{0}</code></h4>",
            escape(&d.function)
        );
        o.plot(plots::distribution(d, &title));
        legend(
            o,
            [
                ("f64", false, Precision::F64),
                ("f32", false, Precision::F32),
            ],
        );
        let worst = |h: &Histogram| num(h.worst);
        let _ = write!(
            o.s,
            "<figcaption>Worst error: {} ulp in f64 ({} cases), {} ulp in f32 ({} cases).\
             </figcaption><details><summary>The numbers behind the plot</summary><table>\
             <tr><th>error (ulp)</th><th>f64</th><th>f32</th></tr>",
            worst(&d.f64),
            d.f64.cases,
            worst(&d.f32),
            d.f32.cases
        );
        for (i, (label, _)) in BINS.iter().enumerate() {
            let _ = write!(
                o.s,
                "<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
                escape(label),
                d.f64.counts[i],
                d.f32.counts[i]
            );
        }
        o.push("</table></details></figure>\n");
    }
    o.push("</div></section>\n");
}
