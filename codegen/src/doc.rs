//! `CONVENTIONS.md`: the conventions, the table of both layouts and each row's functions and
//! claims, rendered from the spec (and, optionally, the audit's JSON report).
//!
//! The text depends only on the spec, the generator version and the audit report if one is
//! given: no paths, no dates, no hash-map order. The committed file is the rendering without an
//! audit report, so that anyone can reproduce it byte for byte.

use std::collections::BTreeMap;
use std::fmt::Write;

use quatspec_core::eval::eval;
use quatspec_core::expand::expand_entry;
use quatspec_core::layout::{Layout, COMPONENTS};
use quatspec_core::model::{EntryKind, Spec, Type};
use quatspec_core::report::{Check, Report, Status};

use crate::latex;
use crate::{op_counts, sha256_hex, Scalar, VERSION};

/// The command that regenerates the committed `CONVENTIONS.md`.
pub const DOC_COMMAND: &str =
    "cargo run -p quatspec-codegen --bin quatspec-gen -- doc --out CONVENTIONS.md";

/// The command that writes the audit report `doc --audit` reads.
pub const AUDIT_COMMAND: &str = "cargo run --release -p quatspec-verify -- --json FILE";

// ---------------------------------------------------------------------------------------------
// The audit report

/// One check of the audit report.
#[derive(Clone, Debug, PartialEq)]
pub struct AuditCheck {
    pub row: u32,
    pub layout: String,
    pub scalar: String,
    /// The entry the check is about.
    pub name: String,
    pub claim: String,
    /// `proved`, `passed`, `failed` or `finding`.
    pub status: String,
    pub cases: u64,
    pub undefined: u64,
    pub max_error: String,
    pub tolerance: String,
    /// For a finding: where it is false and its first counterexample.
    pub finding: Option<AuditFinding>,
}

/// A finding of the audit: a statement of the table that is false, with a counterexample.
#[derive(Clone, Debug, PartialEq)]
pub struct AuditFinding {
    pub row: u32,
    pub layout: String,
    pub claim: String,
    pub false_on: String,
    /// `(name, values)` of the inputs, then `left` and `right`.
    pub counterexample: Vec<(String, String)>,
    /// Where the statement holds, as the audit found by restricting the inputs (empty where
    /// no restriction of its catalogue made it hold).
    pub holds_when: String,
}

/// The audit's JSON report (`quatspec-verify --json FILE`).
#[derive(Clone, Debug, PartialEq)]
pub struct Audit {
    pub spec_sha256: String,
    pub checks: Vec<AuditCheck>,
}

impl Audit {
    /// Reads the report ([`Report::from_json`]); an error names the line and column.
    pub fn parse(text: &str) -> Result<Audit, String> {
        let report = Report::from_json(text).map_err(|e| {
            format!("{e} (rerun `{AUDIT_COMMAND}` for a report this version reads)")
        })?;
        Ok(Audit {
            checks: report.checks.iter().map(AuditCheck::of).collect(),
            spec_sha256: report.spec_sha256,
        })
    }

    /// An error unless the report is of this spec.
    pub fn check_spec(&self, spec: &Spec) -> Result<(), String> {
        let hash = sha256_hex(spec.source.as_bytes());
        if self.spec_sha256 == hash {
            Ok(())
        } else {
            Err(format!(
                "the audit report is of a spec with sha256 {}, but {} has sha256 {hash}: rerun `{AUDIT_COMMAND}`",
                self.spec_sha256, spec.file
            ))
        }
    }
}

impl AuditCheck {
    /// A check of the report as the document shows it.
    fn of(c: &Check) -> AuditCheck {
        AuditCheck {
            row: c.row,
            layout: c.layout.name().into(),
            scalar: c.scalar.name().into(),
            name: c.name.clone(),
            claim: c.claim.clone(),
            status: c.status.name().into(),
            cases: c.cases as u64,
            undefined: c.undefined as u64,
            max_error: number(c.max_error),
            tolerance: number(c.tolerance),
            finding: (c.status == Status::Finding).then(|| AuditFinding::of(c)),
        }
    }
}

impl AuditFinding {
    /// A finding of the report as the document shows it.
    fn of(c: &Check) -> AuditFinding {
        let mut counterexample = Vec::new();
        if let Some(x) = &c.counterexample {
            counterexample.extend(x.inputs.iter().map(|i| (i.name.clone(), values(&i.values))));
            counterexample.push(("left".into(), values(&x.lhs)));
            counterexample.push(("right".into(), values(&x.rhs)));
        }
        AuditFinding {
            row: c.row,
            layout: c.layout.name().into(),
            claim: c.claim.clone(),
            false_on: format!("{} of {} cases", c.failures, c.cases),
            counterexample,
            holds_when: c.holds_when.clone().unwrap_or_default(),
        }
    }
}

/// A number of the report, short: `2.2e-16`, `0`, or `NaN`, `inf` and `-inf` as the report
/// spells them.
fn number(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        format!("{x:.1e}")
    }
}

/// A list of values of a counterexample, as `[1, 0, 0, 0]`.
fn values(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("[{}]", parts.join(", "))
}

// ---------------------------------------------------------------------------------------------
// The document

/// Inline math for GitHub: `` $`..`$ ``, whose content Markdown leaves as it is.
fn m(tex: &str) -> String {
    format!("$`{tex}`$")
}

/// Several equations, each its own inline math, so that a long cell can wrap between them.
fn eqs(list: &[String]) -> String {
    list.iter().map(|e| m(e)).collect::<Vec<_>>().join(", ")
}

/// Text for a Markdown table cell: `|` escaped.
fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// The title of each row, from the spec's `// Row N: title` comments.
fn row_titles(spec: &Spec) -> BTreeMap<u32, String> {
    let mut out = BTreeMap::new();
    for line in spec.source.lines() {
        let Some(rest) = line.trim().strip_prefix("// Row ") else {
            continue;
        };
        if let Some((n, title)) = rest.split_once(':') {
            if let Ok(n) = n.trim().parse::<u32>() {
                out.entry(n).or_insert_with(|| title.trim().to_string());
            }
        }
    }
    out
}

fn rows(spec: &Spec) -> Vec<u32> {
    let mut rows: Vec<u32> = spec.entries.iter().filter_map(|e| e.row).collect();
    rows.sort_unstable();
    rows.dedup();
    rows
}

/// One rendering if both layouts agree, else both, labelled.
fn per_layout(sv: &str, vs: &str, sep: &str) -> String {
    if sv == vs {
        sv.to_string()
    } else {
        format!("`sv`: {sv}{sep}`vs`: {vs}")
    }
}

/// Evaluates entry `name` in `sv` storage on `inputs` (f64), if the spec has it.
/// Only entries with the project's signature: a parameter takes as many values as its type has
/// components, and the result is of type `ret`.
fn run(spec: &Spec, name: &str, ret: Type, inputs: &[Vec<f64>]) -> Option<Vec<f64>> {
    let i = spec.index_of(name)?;
    let e = &spec.entries[i];
    let fits = e.ret == ret
        && e.params.len() == inputs.len()
        && e.params
            .iter()
            .zip(inputs)
            .all(|(p, x)| p.ty.components() == x.len() && p.ty != Type::Bool);
    if !fits {
        return None;
    }
    let x = expand_entry(spec, i, Layout::Sv);
    Some(eval(&x.graph, &x.outputs, inputs))
}

/// A number for the text, rounded: `0`, `-1`, `0.707107`.
fn short(x: f64) -> String {
    if (x - x.round()).abs() < 1e-9 {
        let r = x.round();
        if r == 0.0 {
            "0".into()
        } else {
            format!("{r}")
        }
    } else {
        format!("{x:.6}")
    }
}

fn column(xs: &[f64]) -> String {
    let parts: Vec<String> = xs.iter().map(|x| short(*x)).collect();
    format!(
        "\\begin{{pmatrix}} {} \\end{{pmatrix}}",
        parts.join(" \\\\ ")
    )
}

/// A quaternion of the text as `i`, `-k`, `1`, .. when it is a signed unit.
fn basis_name(q: &[f64]) -> String {
    let names = ["1", "i", "j", "k"];
    for (c, n) in names.iter().enumerate() {
        let rest_zero = (0..4).all(|d| d == c || q[d].abs() < 1e-12);
        if rest_zero && (q[c] - 1.0).abs() < 1e-12 {
            return n.to_string();
        }
        if rest_zero && (q[c] + 1.0).abs() < 1e-12 {
            return format!("-{n}");
        }
    }
    column(q)
}

struct Doc<'a> {
    spec: &'a Spec,
    audit: Option<&'a Audit>,
    titles: BTreeMap<u32, String>,
    out: String,
}

/// Renders `CONVENTIONS.md` from the spec and, if given, the audit report. The rendering and
/// the generation of each function for its operation count recurse once per level of an
/// expression, so they run on a thread with room for it ([`quatspec_core::stack`]): on the
/// main thread's 8 MiB, a sum of 990 terms (within the spec's limits) overflowed it.
pub fn conventions(spec: &Spec, audit: Option<&Audit>) -> String {
    quatspec_core::stack::on_big_stack(|| conventions_here(spec, audit))
}

fn conventions_here(spec: &Spec, audit: Option<&Audit>) -> String {
    let mut d = Doc {
        spec,
        audit,
        titles: row_titles(spec),
        out: String::new(),
    };
    d.header();
    d.conventions();
    d.notation();
    d.layouts();
    for layout in Layout::ALL {
        d.table(layout);
    }
    d.rows();
    d.helpers();
    d.out
}

impl Doc<'_> {
    fn line(&mut self, s: &str) {
        self.out.push_str(s);
        self.out.push('\n');
    }

    fn blank(&mut self) {
        self.out.push('\n');
    }

    fn title(&self, row: u32) -> String {
        self.titles
            .get(&row)
            .cloned()
            .unwrap_or_else(|| format!("Row {row}"))
    }

    fn header(&mut self) {
        let hash = sha256_hex(self.spec.source.as_bytes());
        let file = self.spec.file.clone();
        self.line(&format!(
            "<!-- @generated by quatspec-codegen {VERSION} (quatspec-gen doc) from {file}, spec sha256 {hash}. \
             Do not edit by hand: edit the spec and run `{DOC_COMMAND}`. -->"
        ));
        self.blank();
        self.line("# Conventions of quatspec");
        self.blank();
        self.line(&format!(
            "Generated by `quatspec-gen doc` (quatspec-codegen {VERSION}) from the spec `{file}` \
             (sha256 `{hash}`). Every formula in this file is rendered from the spec's typed \
             model, the same entries the code is generated from; none is written by hand."
        ));
        self.blank();
        match self.audit {
            None => {
                self.line(
                    "This is the rendering **without** the audit report, as committed, so that it \
                     can be reproduced byte for byte: `cargo test -p quatspec-codegen --test \
                     conventions` fails when it is stale. Each row lists the claims the spec makes \
                     for it; the audit checks them. For the statuses and findings of the audit in \
                     each row, render this file with the audit's report:",
                );
                self.blank();
                self.line("```sh");
                self.line("cargo run --release -p quatspec-verify -- --json target/audit.json");
                self.line(
                    "cargo run -p quatspec-codegen --bin quatspec-gen -- doc --audit target/audit.json --out target/CONVENTIONS.audited.md",
                );
                self.line("```");
            }
            Some(a) => {
                let count = |st: &str| a.checks.iter().filter(|c| c.status == st).count();
                self.line(&format!(
                    "This rendering includes the audit report of the same spec (sha256 `{}`): {} \
                     checks, {} proved, {} passed, {} findings of the table, {} failed. The \
                     committed `CONVENTIONS.md` is rendered without it (`{DOC_COMMAND}`).",
                    a.spec_sha256,
                    a.checks.len(),
                    count("proved"),
                    count("passed"),
                    count("finding"),
                    count("failed"),
                ));
            }
        }
        self.blank();
    }

    fn conventions(&mut self) {
        let spec = self.spec;
        self.line("## The conventions");
        self.blank();
        // Hamilton product, with the basis products computed from the spec's `mul`.
        let mut item =
            String::from("1. **Hamilton product** (`mul`): `i j = k`, `i² = j² = k² = ijk = -1`.");
        if let Some(i) = spec.index_of("mul") {
            let def = latex::definition(spec, i, Layout::Sv);
            let _ = write!(item, " In the spec (`sv` order): {}.", eqs(&def));
            let unit = |c: usize| {
                let mut q = vec![0.0; 4];
                q[c] = 1.0;
                q
            };
            let pairs = [(1, 2), (2, 3), (3, 1), (2, 1), (1, 1)];
            let mut products = Vec::new();
            for (a, b) in pairs {
                if let Some(p) = run(spec, "mul", Type::Quat, &[unit(a), unit(b)]) {
                    products.push(format!(
                        "{} \\otimes {} = {}",
                        COMPONENTS_BASIS[a],
                        COMPONENTS_BASIS[b],
                        basis_name(&p)
                    ));
                }
            }
            if !products.is_empty() {
                let _ = write!(
                    item,
                    " Evaluated from the spec's `mul` on the basis: {}.",
                    eqs(&products)
                );
            }
        }
        self.line(&item);
        // Active rotation.
        let mut item = String::from(
            "2. **Active rotation** (`rotate`): `p' = q p q*` turns the vector `p` by the rotation \
             `q` in a fixed frame (the vector moves, not the frame); `rotate_inverse` is `q* p q`. \
             `q = (cos(θ/2), ẑ sin(θ/2))` turns by `θ` about the unit axis `ẑ`, counterclockwise \
             seen from the tip of `ẑ` (right-hand rule).",
        );
        let half = std::f64::consts::FRAC_PI_4;
        let quarter = vec![half.cos(), 0.0, 0.0, half.sin()];
        if let Some(p) = run(
            spec,
            "rotate",
            Type::Vec3,
            &[quarter.clone(), vec![1.0, 0.0, 0.0]],
        ) {
            let _ = write!(
                item,
                " Evaluated from the spec: a quarter turn about `z`, {} (`sv` order), maps {} to {}.",
                m(&format!("q = {}", column(&quarter))),
                m(&column(&[1.0, 0.0, 0.0])),
                m(&column(&p))
            );
        }
        self.line(&item);
        // The frame of ω.
        let mut item = String::from(
            "3. **The frame of ω** (`derivative`, `angular_velocity`, `step`, `integrate`): \
             `q̇ = ½ (0, ω) ⊗ q`, with `ω` multiplied on the left, so `ω` is the angular velocity \
             in the fixed frame, the frame `rotate(q, ·)` maps into (the table's \"frame \
             velocity\"). A body-frame `ω_b` is `rotate_inverse(q, ω)`; its derivative would be \
             `½ q ⊗ (0, ω_b)`, which the spec does not use.",
        );
        if let Some(i) = spec.index_of("derivative") {
            let def = latex::definition(spec, i, Layout::Sv);
            let _ = write!(item, " In the spec (`sv` order): {}", eqs(&def));
            if let Some(c) = latex::claims(spec, i, Layout::Sv).first() {
                let _ = write!(item, ", and the claim {}", eqs(&c[c.len() - 1..]));
            }
            item.push('.');
        }
        self.line(&item);
        // Matrices.
        let mut item = String::from(
            "4. **Matrices**: a 3x3 matrix `[[T; 3]; 3]` is row-major, `m[i][j]` is the table's \
             `R_(i+1)(j+1)`, and it acts on column vectors: `p' = R p`, with \
             `to_rotation_matrix(q) p = rotate(q, p)`. A 4x4 matrix `[[T; 4]; 4]` is row-major \
             with rows and columns in the module's layout order, acting on the quaternion stored \
             as a column: `mul(a, b) = left_matrix(a) b = right_matrix(b) a`.",
        );
        if let Some(r) = run(
            spec,
            "to_rotation_matrix",
            Type::Mat3,
            std::slice::from_ref(&quarter),
        ) {
            let rows: Vec<String> = r
                .chunks(3)
                .map(|row| {
                    row.iter()
                        .map(|x| short(*x))
                        .collect::<Vec<_>>()
                        .join(" & ")
                })
                .collect();
            let _ = write!(
                item,
                " Evaluated from the spec: the quarter turn about `z` above has {}.",
                m(&format!(
                    "\\mathbf{{R}}(q) = \\begin{{bmatrix}} {} \\end{{bmatrix}}",
                    rows.join(" \\\\ ")
                ))
            );
        }
        self.line(&item);
        // Sign choices.
        for (n, name, summary) in [
            (
                5,
                "from_rotation_matrix",
                "returns the unit quaternion with `s ≥ 0`; at an exact half turn (`s = 0`) `z` \
                 is positive where `z² > x² + y²`, and otherwise the larger of `x` and `y` by \
                 magnitude (`x` on a tie). \
                 `try_from_rotation_matrix` returns `None` unless the matrix is a rotation.",
            ),
            (
                6,
                "to_rotation_vector",
                "returns `φ` with `‖φ‖ ≤ π`, the same for `q` and `-q` (it uses the sign of `s`); \
                 at `s = 0` (a half turn) the first nonzero of `φ`'s `x, y, z` is positive.",
            ),
        ] {
            let mut item = format!("{n}. **`{name}`** {summary}");
            if let Some(e) = spec.entry(name) {
                let doc = e.doc.join(" ");
                if !doc.is_empty() {
                    let _ = write!(item, " The spec says: \"{doc}\"");
                }
            }
            self.line(&item);
        }
        self.blank();
    }

    fn notation(&mut self) {
        self.line("## Notation of the formulas");
        self.blank();
        let t = |x: &str| m(x);
        self.line(&format!(
            "The formulas are the spec's entries rendered as LaTeX, for one layout at a time. \
             Bold letters are vectors, bold capitals matrices (the spec's `m` is {}). A \
             quaternion is a column in the layout's order, {} in `sv` and {} in `vs`. {} is the \
             Hamilton product (`mul`), {} the conjugate, {} the inverse, {} the cross-product \
             matrix (`skew`), {} the transpose, {} a norm, {} an absolute value; {} says that \
             `x` is finite (`is_finite`), {} is the scalar type's machine epsilon (`eps()`) and {} \
             its smallest positive normal number (`min_positive()`). {} \
             and {} are the scalar and vector parts of a quaternion `a` (of `q`: `s` and **v**), \
             {} and {} those of an expression. {} is the identity matrix where the spec adds a \
             scalar 1 to a matrix, {} a zero vector, {} the spec's `q_dot`. Trailing digits of a \
             name are subscripts (`q1` is `q_1`); greek names are greek letters; `axis` and `z` \
             are the table's unit axis `ẑ` and `angle` is `θ`. A `let` is written as the table \
             does, the bindings, then the result, and `let (s, v) = q` as `q = (s, v)` in the \
             layout's order. Any other call is `name(..)`; the helpers it may name are at the \
             end.",
            t("\\mathbf{M}"),
            t("\\begin{pmatrix} s \\\\ \\mathbf{v} \\end{pmatrix}"),
            t("\\begin{pmatrix} \\mathbf{v} \\\\ s \\end{pmatrix}"),
            t("a \\otimes b"),
            t("q^*"),
            t("q^{-1}"),
            t("[\\mathbf{v} \\times]"),
            t("\\mathbf{v}^\\top"),
            t("\\lVert x \\rVert"),
            t("\\lvert x \\rvert"),
            t("x \\in \\mathbb{R}"),
            t("\\varepsilon"),
            t("x_{\\min}"),
            t("s_a"),
            t("\\mathbf{v}_a"),
            t("(x)_s"),
            t("(x)_{\\mathbf{v}}"),
            t("\\mathbf{1}"),
            t("\\mathbf{0}"),
            t("\\dot{q}"),
        ));
        self.blank();
    }

    fn layouts(&mut self) {
        self.line("## Layouts");
        self.blank();
        self.line(
            "| layout | modules | a quaternion `[T; 4]` | index 0 | index 1 | index 2 | index 3 | as a column | 4x4 block matrix `[[a, r], [c, M]]` | the seed table |",
        );
        self.line("|---|---|---|---|---|---|---|---|---|---|");
        for layout in Layout::ALL {
            let map = layout.index_map();
            let idx: Vec<String> = map
                .iter()
                .map(|&c| format!("`{}`", COMPONENTS[c]))
                .collect();
            let col = latex::quat_column(layout, "s", "\\mathbf{v}");
            let blocks = latex::block_matrix(
                layout,
                "a",
                "\\mathbf{r}^\\top",
                "\\mathbf{c}",
                "\\mathbf{M}",
            );
            let section = match layout {
                Layout::Sv => "section 1, Quaternions (Scalar-Vector)",
                Layout::Vs => "section 2, Quaternions (Vector-Scalar)",
            };
            self.line(&format!(
                "| `{n}` | `quatspec::{n}::f64`, `quatspec::{n}::f32` | `{d}` | {} | {} | {} | {} | {} | {} | {section} |",
                idx[0],
                idx[1],
                idx[2],
                idx[3],
                m(&col),
                m(&blocks),
                n = layout.name(),
                d = layout.describe(),
            ));
        }
        self.blank();
        self.line(
            "The index map gives the component (`s` scalar, `x, y, z` vector) held at each \
             storage index. 4x4 matrices are row-major with rows and columns in the same order, \
             so their blocks move with the layout; 3x3 matrices and vectors are the same in both \
             layouts.",
        );
        self.blank();
        self.line("### Common libraries");
        self.blank();
        self.line(
            "All of these use the Hamilton product and rotate vectors actively, as here; only the \
             order of the components differs, and for some the constructor's argument order \
             differs from the storage order.",
        );
        self.blank();
        self.line("| library | type | storage order | constructor | layout here |");
        self.line("|---|---|---|---|---|");
        for row in [
            "| glam | `Quat`, `DQuat` | `[x, y, z, w]` | `Quat::from_xyzw(x, y, z, w)` | `vs` |",
            "| nalgebra | `Quaternion`, `UnitQuaternion` | `coords = [i, j, k, w]` | `Quaternion::new(w, i, j, k)` | `vs` for the storage (`coords`); `new` takes its arguments in `sv` order |",
            "| Eigen | `Quaterniond`, `Quaternionf` | `coeffs() = [x, y, z, w]` | `Quaterniond(w, x, y, z)` | `vs` for the storage (`coeffs()`, `Map`); the constructor takes `sv` order |",
            "| scipy | `Rotation.from_quat`, `as_quat` | `[x, y, z, w]` by default, `[w, x, y, z]` with `scalar_first=True` | (arrays) | `vs`; `sv` with `scalar_first=True` |",
            "| ROS | `geometry_msgs/Quaternion`, `tf2::Quaternion` | fields `x, y, z, w` | `tf2::Quaternion(x, y, z, w)` | `vs` |",
        ] {
            self.line(row);
        }
        self.blank();
    }

    fn table(&mut self, layout: Layout) {
        let spec = self.spec;
        let (section, order) = match layout {
            Layout::Sv => ("1 Quaternions (Scalar-Vector)", "scalar-vector"),
            Layout::Vs => ("2 Quaternions (Vector-Scalar)", "vector-scalar"),
        };
        self.line(&format!("## {section}: layout `{}`", layout.name()));
        self.blank();
        self.line(&format!(
            "The table for the {order} layout `{}` (`quatspec::{}::f64` and `f32`): for each \
             row, every public function and every literal form of the spec (`table::*`, the \
             table's formula exactly as written, kept for the audit), rendered from the spec \
             with quaternions stored `{}` and 4x4 matrices in that order.",
            layout.name(),
            layout.name(),
            layout.describe()
        ));
        self.blank();
        self.line("| Step | Description | Expression |");
        self.line("|---|---|---|");
        for row in rows(spec) {
            let mut parts = Vec::new();
            for (i, e) in spec.entries.iter().enumerate() {
                if e.row != Some(row) {
                    continue;
                }
                let label = match e.kind {
                    EntryKind::Public => format!("`{}`", e.name),
                    EntryKind::Literal => {
                        format!("`table::{}` (the table's form as written)", e.name)
                    }
                    _ => continue,
                };
                let def = latex::definition(spec, i, layout);
                parts.push(format!("{label}: {}", eqs(&def)));
            }
            let title = self.title(row);
            self.line(&format!(
                "| {row} | {} | {} |",
                cell(&title),
                parts.join("<br>")
            ));
        }
        self.blank();
    }

    fn ops(&self, idx: usize) -> Vec<(String, String)> {
        let per = |layout| -> Vec<(String, String)> {
            op_counts(self.spec, idx, layout, Scalar::F64)
                .into_iter()
                .map(|(name, ops)| (name, ops.to_string()))
                .collect()
        };
        let sv = per(Layout::Sv);
        let vs = per(Layout::Vs);
        sv.into_iter()
            .zip(vs)
            .map(|((n, a), (_, b))| (n, per_layout(&a, &b, "; ")))
            .collect()
    }

    fn rows(&mut self) {
        let spec = self.spec;
        self.line("## The rows: functions, claims and the audit");
        self.blank();
        self.line(
            "Each row's generated functions are in every module `quatspec::{sv,vs}::{f64,f32}`; \
             the literal forms are in its `table` module. Operation counts are those of the \
             generated `f64` code after common-subexpression elimination (at a branch, the \
             costlier arm), as in the rustdoc.",
        );
        self.blank();
        for row in rows(spec) {
            let title = self.title(row);
            self.line(&format!("### Row {row}: {title}"));
            self.blank();
            self.functions(row);
            self.claims(row);
            if let Some(a) = self.audit {
                self.audit_row(a, row);
            }
        }
    }

    fn functions(&mut self, row: u32) {
        let spec = self.spec;
        let mut lines = Vec::new();
        for (i, e) in spec.entries.iter().enumerate() {
            if e.row != Some(row) || !matches!(e.kind, EntryKind::Public | EntryKind::Literal) {
                continue;
            }
            let unit: Vec<String> = e
                .unit
                .iter()
                .map(|&u| format!("`{}`", e.params[u].name))
                .collect();
            let unit = unit.join(", ");
            for (name, ops) in self.ops(i) {
                let (shown, what) = if e.kind == EntryKind::Literal {
                    (
                        format!("`table::{name}`"),
                        "literal: the table's formula as written".to_string(),
                    )
                } else if name == e.name {
                    (format!("`{name}`"), "public".to_string())
                } else {
                    let sv = latex::guard(spec, i, Layout::Sv).unwrap_or_default();
                    let vs = latex::guard(spec, i, Layout::Vs).unwrap_or_default();
                    (
                        format!("`{name}`"),
                        format!(
                            "checked `{}`: `None` unless {}",
                            e.name,
                            per_layout(&m(&sv), &m(&vs), ", ")
                        ),
                    )
                };
                lines.push(format!("| {shown} | {what} | {unit} | {} |", cell(&ops)));
            }
        }
        if lines.is_empty() {
            return;
        }
        self.line("| function | kind | assumes unit | operations (`f64`) |");
        self.line("|---|---|---|---|");
        for l in lines {
            self.line(&l);
        }
        self.blank();
    }

    fn claims(&mut self, row: u32) {
        let spec = self.spec;
        let mut items = Vec::new();
        for (i, e) in spec.entries.iter().enumerate() {
            if e.row != Some(row) || e.claims.is_empty() {
                continue;
            }
            let sv = latex::claims(spec, i, Layout::Sv);
            let vs = latex::claims(spec, i, Layout::Vs);
            let about = if e.doc.is_empty() {
                String::new()
            } else {
                format!(" {}", e.doc.join(" "))
            };
            let unit: Vec<&str> = e.unit.iter().map(|&u| e.params[u].name.as_str()).collect();
            let unit = if unit.is_empty() {
                String::new()
            } else {
                format!(" (unit `{}`)", unit.join("`, `"))
            };
            let of_table = self.depends_on_literal(i);
            for (a, b) in sv.iter().zip(&vs) {
                items.push(format!(
                    "- `{}`{unit}{}:{about} {}",
                    e.name,
                    if of_table {
                        ", a statement of the table"
                    } else {
                        ""
                    },
                    per_layout(&eqs(a), &eqs(b), "; ")
                ));
            }
        }
        if items.is_empty() {
            return;
        }
        match self.audit {
            None => self.line(&format!(
                "Claims of the spec (`#[equals]`), checked by the audit (`{}`; the statuses: \
                 `quatspec-gen doc --audit FILE`):",
                AUDIT_COMMAND.replace(" -- --json FILE", "")
            )),
            Some(_) => self.line("Claims of the spec (`#[equals]`):"),
        }
        self.blank();
        for it in items {
            self.line(&it);
        }
        self.blank();
    }

    /// Whether entry `idx` calls a literal entry, directly or through others.
    fn depends_on_literal(&self, idx: usize) -> bool {
        fn walk(spec: &Spec, x: &quatspec_core::model::TExpr, seen: &mut Vec<bool>) -> bool {
            use quatspec_core::model::TKind::*;
            let mut any = false;
            let mut visit = |y: &quatspec_core::model::TExpr, seen: &mut Vec<bool>| {
                any |= walk(spec, y, seen);
            };
            match &x.kind {
                Num(_) | Local(_) => {}
                Neg(a) | Not(a) | Field(a, _) => visit(a, seen),
                Add(a, b)
                | Sub(a, b)
                | Div(a, b)
                | Product(a, b)
                | Cmp(_, a, b)
                | And(a, b)
                | Or(a, b)
                | MakeQuat(a, b)
                | Let(_, a, b) => {
                    visit(a, seen);
                    visit(b, seen);
                }
                ScalarMat { s, m, .. } => {
                    visit(s, seen);
                    visit(m, seen);
                }
                Scale { s, x, .. } => {
                    visit(s, seen);
                    visit(x, seen);
                }
                Builtin(_, xs) | MakeVec(xs) | MakeMat3(xs) => {
                    for y in xs {
                        visit(y, seen);
                    }
                }
                MakeMat4(a, b, c, d) => {
                    for y in [a, b, c, d] {
                        visit(y, seen);
                    }
                }
                If(a, b, c) => {
                    for y in [a, b, c] {
                        visit(y, seen);
                    }
                }
                Call(j, xs) => {
                    for y in xs {
                        visit(y, seen);
                    }
                    if spec.entries[*j].kind == EntryKind::Literal {
                        any = true;
                    } else if !seen[*j] {
                        seen[*j] = true;
                        any |= walk(spec, &spec.entries[*j].body, seen);
                    }
                }
            }
            any
        }
        let spec = self.spec;
        let e = &spec.entries[idx];
        let mut seen = vec![false; spec.entries.len()];
        e.kind == EntryKind::Literal
            || walk(spec, &e.body, &mut seen)
            || e.claims.iter().any(|c| walk(spec, &c.expr, &mut seen))
    }

    fn audit_row(&mut self, a: &Audit, row: u32) {
        // Checks grouped by (entry, claim), in the report's order.
        let mut groups: Vec<((String, String), Vec<&AuditCheck>)> = Vec::new();
        for c in a.checks.iter().filter(|c| c.row == row) {
            let key = (c.name.clone(), c.claim.clone());
            match groups.iter_mut().find(|(k, _)| *k == key) {
                Some((_, v)) => v.push(c),
                None => groups.push((key, vec![c])),
            }
        }
        if groups.is_empty() {
            self.line("The audit report has no checks for this row.");
            self.blank();
            return;
        }
        self.line("The audit:");
        self.blank();
        self.line("| check | `sv` | `vs` |");
        self.line("|---|---|---|");
        let mut findings = Vec::new();
        for ((_, claim), checks) in &groups {
            let status = |layout: &str| -> String {
                let parts: Vec<String> = checks
                    .iter()
                    .filter(|c| c.layout == layout)
                    .map(|c| status_text(c))
                    .collect();
                if parts.is_empty() {
                    "—".into()
                } else {
                    parts.join("; ")
                }
            };
            self.line(&format!(
                "| `{}` | {} | {} |",
                cell(claim),
                cell(&status("sv")),
                cell(&status("vs"))
            ));
            for c in checks {
                if let Some(f) = &c.finding {
                    findings.push((c.scalar.clone(), f.clone()));
                }
            }
        }
        self.blank();
        if !findings.is_empty() {
            self.line("Findings (statements of the table that are false), each with its first counterexample:");
            self.blank();
            for (scalar, f) in findings {
                let inputs: Vec<String> = f
                    .counterexample
                    .iter()
                    .filter(|(k, _)| k != "left" && k != "right")
                    .map(|(k, v)| format!("`{k} = {v}`"))
                    .collect();
                let side = |name: &str| {
                    f.counterexample
                        .iter()
                        .find(|(k, _)| k == name)
                        .map(|(_, v)| v.clone())
                        .unwrap_or_default()
                };
                let on = if scalar == "exact" || f.false_on.is_empty() {
                    String::new()
                } else {
                    format!(", false on {}", f.false_on)
                };
                let holds = if f.holds_when.is_empty() {
                    String::new()
                } else {
                    format!(" It holds where {}.", f.holds_when)
                };
                self.line(&format!(
                    "- `{}` (`{}`, {scalar}{on}): at {}, the left side is `{}` and the right side `{}`.{holds}",
                    f.claim,
                    f.layout,
                    inputs.join(", "),
                    side("left"),
                    side("right")
                ));
            }
            self.blank();
        }
    }

    fn helpers(&mut self) {
        let spec = self.spec;
        let helpers: Vec<usize> = spec
            .entries
            .iter()
            .enumerate()
            .filter(|(_, e)| {
                e.kind == EntryKind::Helper || (e.row.is_none() && e.kind == EntryKind::Claim)
            })
            .map(|(i, _)| i)
            .collect();
        if helpers.is_empty() {
            return;
        }
        self.line("## Helpers");
        self.blank();
        self.line(
            "Plain entries of the spec that other formulas call; the generator expands them in \
             place, so they are not functions of their own.",
        );
        self.blank();
        for i in helpers {
            let e = &spec.entries[i];
            let sv = eqs(&latex::definition(spec, i, Layout::Sv));
            let vs = eqs(&latex::definition(spec, i, Layout::Vs));
            let row = e.row.map(|r| format!(" (row {r})")).unwrap_or_default();
            let about = e.doc.join(" ");
            self.line(&format!(
                "- `{}`{row}: {}{}",
                e.name,
                per_layout(&sv, &vs, "; "),
                if about.is_empty() {
                    String::new()
                } else {
                    format!(". {about}")
                }
            ));
        }
        self.blank();
    }
}

/// The names of the basis quaternions, by component.
const COMPONENTS_BASIS: [&str; 4] = ["1", "i", "j", "k"];

fn status_text(c: &AuditCheck) -> String {
    let mut s = match c.status.as_str() {
        "finding" => "**finding**".to_string(),
        "failed" => "**FAILED**".to_string(),
        other => other.to_string(),
    };
    if c.scalar == "exact" {
        s.push_str(" (exact)");
    } else {
        let mut detail = vec![c.scalar.clone()];
        if let Some(f) = &c.finding {
            if !f.false_on.is_empty() {
                detail.push(format!("false on {}", f.false_on));
            }
        } else {
            detail.push(format!("{} cases", c.cases));
        }
        if c.undefined > 0 {
            detail.push(format!("{} undefined", c.undefined));
        }
        if !c.max_error.is_empty() && c.finding.is_none() {
            detail.push(format!("max error {}", c.max_error));
        }
        if !c.tolerance.is_empty() && c.finding.is_none() {
            detail.push(format!("tolerance {}", c.tolerance));
        }
        let _ = write!(s, " ({})", detail.join(", "));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    const REPORT: &str = r#"{ "spec_sha256": "abc",
  "checks": [
    {"row": 5, "layout": "sv", "scalar": "exact", "name": "cross_as_written", "claim": "cross_as_written equals (0, cross(a.v, b.v))", "status": "finding", "cases": 1, "undefined": 0, "failures": 1, "max_error": 0.0, "tolerance": 0.0, "counterexample": {"inputs": [{"name": "a", "type": "Quat", "values": [1.0, 0.0, 0.0, 0.0]}], "left": ["NaN"], "right": [1.0]}, "holds_when": "a and b pure (s = 0)"},
    {"row": 5, "layout": "sv", "scalar": "f64", "name": "cross", "claim": "x \"quoted\" \u00e9", "status": "passed", "cases": 10009, "undefined": 2, "failures": 0, "max_error": 1.5e-16, "tolerance": "NaN"},
    {"row": 6, "layout": "vs", "scalar": "f64", "name": "mul", "claim": "mul equals mul", "status": "failed", "cases": 9, "undefined": 0, "failures": 9, "max_error": 1e0, "tolerance": 1e-15, "counterexample": {"inputs": [], "left": [1.0], "right": ["-inf"]}}
  ] }
"#;

    #[test]
    fn reads_the_audit_report() {
        let a = Audit::parse(REPORT).expect("report");
        assert_eq!(a.spec_sha256, "abc");
        assert_eq!(a.checks.len(), 3);
        assert_eq!(a.checks[0].status, "finding");
        let f = a.checks[0].finding.as_ref().expect("finding");
        assert_eq!(
            f.counterexample,
            [
                ("a".to_string(), "[1, 0, 0, 0]".to_string()),
                ("left".to_string(), "[NaN]".to_string()),
                ("right".to_string(), "[1]".to_string())
            ]
        );
        assert_eq!(f.holds_when, "a and b pure (s = 0)");
        assert_eq!(f.false_on, "1 of 1 cases");
        assert_eq!(a.checks[1].claim, "x \"quoted\" é");
        assert_eq!(a.checks[1].undefined, 2);
        assert_eq!(a.checks[1].max_error, "1.5e-16");
        assert_eq!(a.checks[1].tolerance, "NaN");
        // A failed check is a failure of the project's code, not a finding, counterexample or
        // not.
        assert_eq!(a.checks[2].status, "failed");
        assert!(a.checks[2].finding.is_none());
    }

    #[test]
    fn rejects_broken_reports_with_a_position() {
        let e = Audit::parse("{ \"spec_sha256\": \"a\", \"checks\": [ { \"row\": 1 ").unwrap_err();
        assert!(e.contains("line 1"), "{e}");
        let e = Audit::parse("{ \"spec_sha256\": \"a\" }").unwrap_err();
        assert!(e.contains("missing field `checks`"), "{e}");
        let e =
            Audit::parse("{ \"spec_sha256\": \"a\", \"checks\": [ { \"row\": 1 } ] }").unwrap_err();
        assert!(e.contains("missing field `layout` at line 1"), "{e}");
        assert!(e.contains("rerun"), "{e}");
    }

    #[test]
    fn the_report_must_be_of_this_spec() {
        let spec = quatspec_core::project_spec().expect("spec");
        let a = Audit::parse(REPORT).expect("report");
        let e = a.check_spec(&spec).unwrap_err();
        assert!(e.contains("rerun"), "{e}");
    }

    /// Cells of Markdown tables: the number of cells of every table line is its header's.
    fn check_tables(doc: &str) {
        let mut width = None;
        for (n, line) in doc.lines().enumerate() {
            if !line.starts_with('|') {
                width = None;
                continue;
            }
            let mut cells = 0;
            let mut prev = ' ';
            for c in line.chars() {
                if c == '|' && prev != '\\' {
                    cells += 1;
                }
                prev = c;
            }
            match width {
                None => width = Some(cells),
                Some(w) => assert_eq!(w, cells, "line {}: {line}", n + 1),
            }
        }
    }

    #[test]
    fn renders_both_tables_with_every_row_and_entry() {
        let spec = quatspec_core::project_spec().expect("spec");
        let doc = conventions(&spec, None);
        check_tables(&doc);
        for layout in Layout::ALL {
            let head = format!("layout `{}`\n", layout.name());
            let start = doc.find(&head).expect("table section");
            let table = &doc[start..];
            for row in 1..=14 {
                assert!(table.contains(&format!("\n| {row} | ")), "row {row}");
            }
        }
        for e in &spec.entries {
            match e.kind {
                EntryKind::Public => assert!(doc.contains(&format!("`{}`: $`", e.name))),
                EntryKind::Literal => assert!(doc.contains(&format!("`table::{}`", e.name))),
                _ => {}
            }
            if let Some(c) = &e.checked {
                assert!(doc.contains(&format!("| `{}` | checked", c.name)));
            }
        }
        // Deterministic.
        assert_eq!(doc, conventions(&spec, None));
        // Every math span is closed and holds no backtick or pipe.
        for piece in doc.split("$`").skip(1) {
            let end = piece.find("`$").expect("closed math");
            let tex = &piece[..end];
            assert!(!tex.contains('|'), "{tex}");
        }
    }

    #[test]
    fn the_conventions_are_evaluated_from_the_spec() {
        let spec = quatspec_core::project_spec().expect("spec");
        let doc = conventions(&spec, None);
        assert!(doc.contains("i \\otimes j = k"), "Hamilton: i j = k");
        assert!(doc.contains("j \\otimes i = -k"));
        assert!(doc.contains("i \\otimes i = -1"));
        // A quarter turn about z maps x to y.
        assert!(doc.contains("to $`\\begin{pmatrix} 0 \\\\ 1 \\\\ 0 \\end{pmatrix}`$"));
    }

    #[test]
    fn renders_the_audit_per_row() {
        let spec = quatspec_core::project_spec().expect("spec");
        let mut a = Audit::parse(REPORT).expect("report");
        a.spec_sha256 = sha256_hex(spec.source.as_bytes());
        a.check_spec(&spec).expect("same spec");
        let doc = conventions(&spec, Some(&a));
        check_tables(&doc);
        assert!(doc.contains("**finding** (exact)"));
        assert!(doc.contains("passed (f64, 10009 cases, 2 undefined, max error 1.5e-16"));
        assert!(doc.contains("**FAILED** (f64"));
        assert!(doc.contains("`a = [1, 0, 0, 0]`"));
        assert!(doc.contains("\\\"quoted\\\"") || doc.contains("x \"quoted\""));
        assert_ne!(doc, conventions(&spec, None));
    }
}
