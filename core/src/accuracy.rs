//! The accuracy of the generated functions as the audit measured it: for each function, layout
//! and scalar type, the worst error of the audit's checks of the generated code, in ulp. The
//! project keeps it in `core/spec/accuracy.json`, which the rustdoc of each function quotes and
//! a test keeps fresh.

use serde::{Deserialize, Serialize};

use crate::report::{Check, Scalar, Status, Subject};
use crate::Layout;

/// The measured accuracy of every generated function the audit checks.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Accuracy {
    /// By layout, scalar type and function name.
    pub functions: Vec<Measured>,
}

/// What the audit measured of one generated function in one module.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Measured {
    pub name: String,
    #[serde(with = "crate::report::layout_name")]
    pub layout: Layout,
    pub scalar: Scalar,
    /// The largest `max_error` of its accuracy checks in units of the scalar type's machine epsilon: the
    /// checks measure errors relative to the size of the values compared, so this is the error
    /// in ulp of a value of that size. Rounded to two decimals.
    pub worst_ulp: f64,
    /// How many checks it was taken over.
    pub checks: usize,
}

/// The command that writes the project's accuracy file.
pub const COMMAND: &str =
    "cargo run --release -p quatspec-verify -- --accuracy core/spec/accuracy.json";

/// The random cases of each numeric check in the run that [`COMMAND`] records, after the
/// check's hard cases: the audit's default (`quatspec-verify --cases N`).
pub const CASES: usize = 10_000;

impl Accuracy {
    /// The accuracy the checks of the generated code among `checks` measured: only the checks
    /// that measure an accuracy ([`Check::accuracy`]) and passed count (a failed check's error
    /// is not an accuracy, and a property's error is not the function's).
    pub fn of(checks: &[Check]) -> Accuracy {
        let mut functions: Vec<Measured> = Vec::new();
        for c in checks {
            if c.subject != Subject::Code || !c.accuracy || c.status != Status::Passed {
                continue;
            }
            let eps = match c.scalar {
                Scalar::F32 => f64::from(f32::EPSILON),
                Scalar::F64 => f64::EPSILON,
                Scalar::Exact => continue,
            };
            let ulp = c.max_error / eps;
            match functions
                .iter_mut()
                .find(|m| m.name == c.name && m.layout == c.layout && m.scalar == c.scalar)
            {
                Some(m) => {
                    m.worst_ulp = m.worst_ulp.max(ulp);
                    m.checks += 1;
                }
                None => functions.push(Measured {
                    name: c.name.clone(),
                    layout: c.layout,
                    scalar: c.scalar,
                    worst_ulp: ulp,
                    checks: 1,
                }),
            }
        }
        for m in &mut functions {
            m.worst_ulp = (m.worst_ulp * 100.0).round() / 100.0;
        }
        functions.sort_by(|a, b| {
            (a.layout, a.scalar.name(), &a.name).cmp(&(b.layout, b.scalar.name(), &b.name))
        });
        Accuracy { functions }
    }

    /// What was measured of function `name` in the module of `layout` and `scalar`.
    pub fn of_function(&self, name: &str, layout: Layout, scalar: Scalar) -> Option<&Measured> {
        self.functions
            .iter()
            .find(|m| m.name == name && m.layout == layout && m.scalar == scalar)
    }

    /// The JSON text, one function a line.
    pub fn to_json(&self) -> String {
        crate::report::json_lines(self)
    }

    /// Reads an accuracy file; the error says what is wrong and at which line and column.
    pub fn from_json(text: &str) -> Result<Accuracy, serde_json::Error> {
        serde_json::from_str(text)
    }
}
