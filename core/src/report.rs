//! The audit's report: the types the audit writes and the documents read.
//!
//! A [`Report`] is the spec's sha256 and every check of one run of the audit, each with its
//! [`Status`]: a false statement of the table is a `finding`, distinct from a `failed` check of
//! the project's code. It is written and read as JSON with serde, a check a line. Numbers that
//! are not finite, which JSON has no literal for, are the strings `"NaN"`, `"inf"` and `"-inf"`.

use std::fmt;
use std::io;

use serde::de::{self, Deserializer, Visitor};
use serde::ser::Serializer;
use serde::{Deserialize, Serialize};

use crate::{Layout, Type};

/// The result of one check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Shown exactly, on the expanded expressions.
    Proved,
    /// Every case within tolerance.
    Passed,
    /// A promise of the generated code is false.
    Failed,
    /// A statement of the table is false on some inputs.
    Finding,
    /// The implementation under audit lacks a function the check calls.
    #[serde(rename = "not_applicable")]
    NotApplicable,
}

impl Status {
    /// The name in the report: `proved`, `passed`, `failed` or `finding`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Proved => "proved",
            Status::Passed => "passed",
            Status::Failed => "failed",
            Status::Finding => "finding",
            Status::NotApplicable => "not applicable",
        }
    }
}

/// What a check computed in: exactly (the proofs), or in a float type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scalar {
    Exact,
    F64,
    F32,
}

impl Scalar {
    /// The name in the report: `exact`, `f64` or `f32`.
    pub fn name(self) -> &'static str {
        match self {
            Scalar::Exact => "exact",
            Scalar::F64 => "f64",
            Scalar::F32 => "f32",
        }
    }

    /// The type's machine epsilon (0 for exact arithmetic).
    pub const fn epsilon(self) -> f64 {
        match self {
            Scalar::Exact => 0.0,
            Scalar::F64 => f64::EPSILON,
            Scalar::F32 => f32::EPSILON as f64,
        }
    }

    /// `x` rounded to the nearest value of the type.
    pub fn round(self, x: f64) -> f64 {
        match self {
            Scalar::Exact | Scalar::F64 => x,
            Scalar::F32 => x as f32 as f64,
        }
    }
}

/// What a check runs on: the spec's own expansions (its proofs, and its interpreter in f64), or
/// the generated code as compiled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Subject {
    Spec,
    Code,
}

/// One input of a counterexample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Input {
    /// The parameter's name.
    pub name: String,
    #[serde(rename = "type", with = "type_name")]
    pub ty: Type,
    /// The value in storage order of the check's layout.
    #[serde(with = "floats")]
    pub values: Vec<f64>,
}

/// A concrete input on which the two sides differ.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Counterexample {
    pub inputs: Vec<Input>,
    #[serde(rename = "left", with = "floats")]
    pub lhs: Vec<f64>,
    #[serde(rename = "right", with = "floats")]
    pub rhs: Vec<f64>,
}

/// One check of one entry or function, for one layout and scalar type.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Check {
    pub row: u32,
    #[serde(with = "layout_name")]
    pub layout: Layout,
    pub scalar: Scalar,
    pub subject: Subject,
    /// The entry or the generated function the check is about.
    pub name: String,
    /// A check of the code that compares the function's result with the value it must have,
    /// known apart from it: its error is the function's accuracy ([`crate::accuracy`]).
    #[serde(default)]
    pub accuracy: bool,
    /// What is checked, in words.
    pub claim: String,
    pub status: Status,
    pub cases: usize,
    /// Cases where the check says nothing either way (both sides undefined, or outside the
    /// check's domain).
    pub undefined: usize,
    pub failures: usize,
    /// The largest error seen, in the check's own measure.
    #[serde(with = "float")]
    pub max_error: f64,
    /// The largest tolerance used.
    #[serde(with = "float")]
    pub tolerance: f64,
    /// The first input on which the check failed (shrunk where the inputs are random).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub counterexample: Option<Counterexample>,
    /// For a finding: the restriction of the inputs under which the statement does hold.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub holds_when: Option<String>,
    /// For a check that is not applicable: the functions the implementation does not have.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub missing: Vec<String>,
}

/// The report of one run of the audit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// The sha256 of the spec text audited.
    pub spec_sha256: String,
    /// The implementation audited, where it is not the generated code (`--impl`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub implementation: Option<String>,
    /// The conventions the implementation showed, where it is not the generated code.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub convention: Option<Convention>,
    pub checks: Vec<Check>,
}

/// The conventions of a quaternion implementation as probes of its functions show them; `None`
/// (JSON `null`) for what its functions cannot show.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Convention {
    /// Where identity() puts the 1: first (`sv`) or last (`vs`).
    #[serde(with = "option_layout")]
    pub layout: Option<Layout>,
    /// i ⊗ j = k (`hamilton`) or -k (`jpl`).
    pub product: Option<Product>,
    /// The quarter turn (cos π/4, 0, 0, sin π/4) takes e_x to e_y (`active`) or to -e_y
    /// (`passive`).
    pub rotation: Option<Sense>,
    /// The frame of ω in derivative(q, ω): for an active rotation, r = rotate(q, p) changes by
    /// ω × r (`fixed`) or by rotate(q, ω × p) (`body`); for a passive one, by -rotate(q, ω × p)
    /// (`fixed`) or by -ω × r (`body`).
    pub omega_frame: Option<Frame>,
    /// to_rotation_matrix(q) gives rotate(q, p) as m p with p a column (`column`) or a row
    /// (`row`).
    pub matrix: Option<MatrixSide>,
}

impl Convention {
    /// Each convention as a report shows it: what the probe looks at, and the name it found
    /// (`None` where the implementation cannot show it).
    pub fn rows(&self) -> [(&'static str, Option<&'static str>); 5] {
        [
            (
                "layout (where identity() puts the 1)",
                self.layout.map(|l| l.name()),
            ),
            ("product (i ⊗ j = k or -k)", self.product.map(|p| p.name())),
            (
                "rotation (a quarter turn about z on e_x)",
                self.rotation.map(|r| r.name()),
            ),
            (
                "frame of ω (in derivative)",
                self.omega_frame.map(|f| f.name()),
            ),
            (
                "matrix (rotate(q, p) = m p, p a column or a row)",
                self.matrix.map(|m| m.name()),
            ),
        ]
    }
}

/// The product convention of [`Convention`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Product {
    Hamilton,
    Jpl,
}

impl Product {
    /// The name in the report.
    pub fn name(self) -> &'static str {
        match self {
            Product::Hamilton => "hamilton",
            Product::Jpl => "jpl",
        }
    }
}

/// The sense of rotation of [`Convention`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sense {
    Active,
    Passive,
}

impl Sense {
    /// The name in the report.
    pub fn name(self) -> &'static str {
        match self {
            Sense::Active => "active",
            Sense::Passive => "passive",
        }
    }
}

/// The frame of ω of [`Convention`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Frame {
    Fixed,
    Body,
}

impl Frame {
    /// The name in the report.
    pub fn name(self) -> &'static str {
        match self {
            Frame::Fixed => "fixed",
            Frame::Body => "body",
        }
    }
}

/// How a rotation matrix of [`Convention`] acts on a vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MatrixSide {
    Column,
    Row,
}

impl MatrixSide {
    /// The name in the report.
    pub fn name(self) -> &'static str {
        match self {
            MatrixSide::Column => "column",
            MatrixSide::Row => "row",
        }
    }
}

impl Report {
    /// The JSON text: the top object's fields and the checks one a line.
    pub fn to_json(&self) -> String {
        json_lines(self)
    }

    /// Reads a report; the error says what is wrong and at which line and column.
    pub fn from_json(text: &str) -> Result<Report, serde_json::Error> {
        serde_json::from_str(text)
    }
}

/// `value` as JSON text, the top object's fields and the elements of its lists one a line.
pub(crate) fn json_lines<T: Serialize>(value: &T) -> String {
    let mut out = Vec::new();
    let mut ser = serde_json::Serializer::with_formatter(&mut out, Lines::default());
    // Writing to memory fails only for a value serde cannot represent, and every field of the
    // report's types is a number, a string or a list of them.
    if let Err(e) = value.serialize(&mut ser) {
        unreachable!("the report serializes: {e}");
    }
    out.push(b'\n');
    String::from_utf8(out).unwrap_or_else(|e| unreachable!("serde_json writes UTF-8: {e}"))
}

/// serde_json's compact output with a line break before each field of the top object and
/// each element of its lists, so that every check stands on a line of its own.
#[derive(Default)]
struct Lines {
    depth: usize,
    has_value: bool,
}

impl Lines {
    /// The containers at this depth and above put their elements on lines of their own.
    const BROKEN: usize = 2;

    fn newline<W: ?Sized + io::Write>(w: &mut W, depth: usize) -> io::Result<()> {
        w.write_all(b"\n")?;
        w.write_all(&b"  ".repeat(depth))
    }

    fn begin<W: ?Sized + io::Write>(&mut self, w: &mut W, open: &[u8]) -> io::Result<()> {
        self.depth += 1;
        self.has_value = false;
        w.write_all(open)
    }

    fn element<W: ?Sized + io::Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        if !first {
            w.write_all(b",")?;
        }
        if self.depth <= Self::BROKEN {
            Self::newline(w, self.depth)
        } else if first {
            Ok(())
        } else {
            w.write_all(b" ")
        }
    }

    fn end<W: ?Sized + io::Write>(&mut self, w: &mut W, close: &[u8]) -> io::Result<()> {
        self.depth -= 1;
        if self.depth < Self::BROKEN && self.has_value {
            Self::newline(w, self.depth)?;
        }
        w.write_all(close)
    }
}

impl serde_json::ser::Formatter for Lines {
    fn begin_array<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.begin(w, b"[")
    }

    fn end_array<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.end(w, b"]")
    }

    fn begin_array_value<W: ?Sized + io::Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> io::Result<()> {
        self.element(w, first)
    }

    fn end_array_value<W: ?Sized + io::Write>(&mut self, _: &mut W) -> io::Result<()> {
        self.has_value = true;
        Ok(())
    }

    fn begin_object<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.begin(w, b"{")
    }

    fn end_object<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.end(w, b"}")
    }

    fn begin_object_key<W: ?Sized + io::Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> io::Result<()> {
        self.element(w, first)
    }

    fn begin_object_value<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }

    fn end_object_value<W: ?Sized + io::Write>(&mut self, _: &mut W) -> io::Result<()> {
        self.has_value = true;
        Ok(())
    }
}

/// An f64 as the report spells it: a JSON number where it is finite, else `"NaN"`, `"inf"` or
/// `"-inf"`. The test vectors' files spell their numbers so too.
#[derive(Clone, Copy, Debug)]
pub struct Float(pub f64);

impl Serialize for Float {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let x = self.0;
        if x.is_finite() {
            s.serialize_f64(x)
        } else if x.is_nan() {
            s.serialize_str("NaN")
        } else if x > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }
}

impl<'de> Deserialize<'de> for Float {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Float, D::Error> {
        d.deserialize_any(FloatVisitor)
    }
}

struct FloatVisitor;

impl Visitor<'_> for FloatVisitor {
    type Value = Float;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a number, \"NaN\", \"inf\" or \"-inf\"")
    }

    fn visit_f64<E: de::Error>(self, x: f64) -> Result<Float, E> {
        Ok(Float(x))
    }

    fn visit_u64<E: de::Error>(self, x: u64) -> Result<Float, E> {
        Ok(Float(x as f64))
    }

    fn visit_i64<E: de::Error>(self, x: i64) -> Result<Float, E> {
        Ok(Float(x as f64))
    }

    fn visit_str<E: de::Error>(self, s: &str) -> Result<Float, E> {
        match s {
            "NaN" => Ok(Float(f64::NAN)),
            "inf" => Ok(Float(f64::INFINITY)),
            "-inf" => Ok(Float(f64::NEG_INFINITY)),
            _ => Err(E::invalid_value(de::Unexpected::Str(s), &self)),
        }
    }
}

/// `#[serde(with)]` for an f64 that may not be finite ([`Float`]).
mod float {
    use super::*;

    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        Float(*x).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Float::deserialize(d).map(|x| x.0)
    }
}

/// `#[serde(with)]` for a list of f64 that may not be finite ([`Float`]).
mod floats {
    use super::*;

    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter().map(|&x| Float(x)))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Vec::<Float>::deserialize(d).map(|v| v.into_iter().map(|x| x.0).collect())
    }
}

/// `#[serde(with)]` for a [`Layout`], by its module name (`sv`, `vs`).
pub(crate) mod layout_name {
    use super::*;

    pub fn serialize<S: Serializer>(l: &Layout, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(l.name())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Layout, D::Error> {
        let name = String::deserialize(d)?;
        Layout::ALL
            .into_iter()
            .find(|l| l.name() == name)
            .ok_or_else(|| de::Error::unknown_variant(&name, &["sv", "vs"]))
    }
}

/// `#[serde(with)]` for an optional [`Layout`]: its name, or `null`.
mod option_layout {
    use super::*;

    pub fn serialize<S: Serializer>(l: &Option<Layout>, s: S) -> Result<S::Ok, S::Error> {
        match l {
            Some(l) => s.serialize_str(l.name()),
            None => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Layout>, D::Error> {
        match Option::<String>::deserialize(d)? {
            None => Ok(None),
            Some(name) => Layout::ALL
                .into_iter()
                .find(|l| l.name() == name)
                .map(Some)
                .ok_or_else(|| de::Error::unknown_variant(&name, &["sv", "vs"])),
        }
    }
}

/// `#[serde(with)]` for a [`Type`], by its name in the spec (`Quat`, `Vec3`, ...).
mod type_name {
    use super::*;

    pub fn serialize<S: Serializer>(t: &Type, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(t.name())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Type, D::Error> {
        let name = String::deserialize(d)?;
        Type::from_name(&name).ok_or_else(|| {
            de::Error::invalid_value(de::Unexpected::Str(&name), &"a type of the spec")
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(status: Status) -> Check {
        Check {
            row: 9,
            layout: Layout::Vs,
            scalar: Scalar::F32,
            subject: Subject::Code,
            name: "from_rotation_matrix".into(),
            accuracy: true,
            claim: "from_rotation_matrix(to_rotation_matrix(q)) = ±q \"quoted\"".into(),
            status,
            cases: 10_017,
            undefined: 3,
            failures: 2,
            max_error: f64::INFINITY,
            tolerance: 1.5e-6,
            counterexample: Some(Counterexample {
                inputs: vec![Input {
                    name: "q".into(),
                    ty: Type::Quat,
                    values: vec![-0.0, 1e-300, 0.1 + 0.2, f64::MIN_POSITIVE / 4.0],
                }],
                lhs: vec![f64::NAN, f64::NEG_INFINITY, 1.0, 2.0],
                rhs: vec![0.0, 1.0, f64::INFINITY, -2.5],
            }),
            holds_when: Some("s > 0".into()),
            missing: Vec::new(),
        }
    }

    fn report() -> Report {
        let mut passed = check(Status::Passed);
        passed.counterexample = None;
        passed.holds_when = None;
        passed.max_error = 0.0;
        Report {
            spec_sha256: "ae6c".into(),
            implementation: None,
            convention: None,
            checks: vec![check(Status::Finding), passed, check(Status::Failed)],
        }
    }

    /// Bits of every number of a report, so that NaN compares equal to itself.
    fn bits(r: &Report) -> Vec<u64> {
        let mut out = Vec::new();
        for c in &r.checks {
            out.extend([c.max_error.to_bits(), c.tolerance.to_bits()]);
            if let Some(x) = &c.counterexample {
                for v in x.inputs.iter().map(|i| &i.values).chain([&x.lhs, &x.rhs]) {
                    out.extend(v.iter().map(|x| x.to_bits()));
                }
            }
        }
        out
    }

    #[test]
    fn a_report_reads_back_as_written_non_finite_numbers_included() {
        let r = report();
        let text = r.to_json();
        let back = Report::from_json(&text).expect("reads back");
        assert_eq!(bits(&back), bits(&r));
        assert_eq!(back.to_json(), text);
        assert!(text.contains("\"max_error\": \"inf\""), "{text}");
        assert!(
            text.contains("\"left\": [\"NaN\", \"-inf\", 1.0, 2.0]"),
            "{text}"
        );
        assert!(text.contains("\"values\": [-0.0, 1e-300, 0.30000000000000004, "));
    }

    #[test]
    fn statuses_and_scalars_have_their_report_names() {
        let text = report().to_json();
        for status in ["finding", "passed", "failed"] {
            assert!(
                text.contains(&format!("\"status\": \"{status}\"")),
                "{status}"
            );
        }
        assert!(text.contains("\"layout\": \"vs\", \"scalar\": \"f32\""));
        assert!(text.contains("\"type\": \"Quat\""));
        for s in [
            Status::Proved,
            Status::Passed,
            Status::Failed,
            Status::Finding,
        ] {
            let json = serde_json::to_string(&s).expect("status");
            assert_eq!(json, format!("\"{}\"", s.name()));
        }
        for s in [Scalar::Exact, Scalar::F64, Scalar::F32] {
            let json = serde_json::to_string(&s).expect("scalar");
            assert_eq!(json, format!("\"{}\"", s.name()));
        }
    }

    #[test]
    fn a_check_stands_on_a_line_of_its_own() {
        let text = report().to_json();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "{");
        assert_eq!(lines[1], "  \"spec_sha256\": \"ae6c\",");
        assert_eq!(lines[2], "  \"checks\": [");
        assert!(lines[3].starts_with("    {\"row\": 9, \"layout\": \"vs\""));
        assert!(
            lines[3].ends_with("\"holds_when\": \"s > 0\"},"),
            "{}",
            lines[3]
        );
        assert_eq!(lines[6..], ["  ]", "}"]);
        // A passed check without a counterexample leaves the field out, and reads back None.
        assert!(!lines[4].contains("counterexample"), "{}", lines[4]);
        let empty = Report {
            spec_sha256: String::new(),
            implementation: None,
            convention: None,
            checks: Vec::new(),
        };
        assert_eq!(
            empty.to_json(),
            "{\n  \"spec_sha256\": \"\",\n  \"checks\": []\n}\n"
        );
    }

    #[test]
    fn a_broken_report_is_rejected_with_its_position() {
        let e = Report::from_json("{ \"spec_sha256\": \"a\", \"checks\": [ { \"row\": 1 ")
            .expect_err("truncated");
        assert!(e.to_string().contains("line 1"), "{e}");
        let e = Report::from_json("{ \"spec_sha256\": \"a\" }").expect_err("no checks");
        assert!(e.to_string().contains("`checks`"), "{e}");
        let text = report().to_json().replace("\"finding\"", "\"found\"");
        let e = Report::from_json(&text).expect_err("unknown status");
        assert!(e.to_string().contains("unknown variant `found`"), "{e}");
        assert!(e.to_string().contains("line 4"), "{e}");
        let text = report().to_json().replace("\"NaN\"", "\"nan\"");
        let e = Report::from_json(&text).expect_err("misspelt NaN");
        assert!(
            e.to_string().contains("\"NaN\", \"inf\" or \"-inf\""),
            "{e}"
        );
    }
}
