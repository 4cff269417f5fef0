//! The typed model of a spec: entries with checked, resolved expressions, and the facts about
//! them that later stages read (row titles, implementations, which claims are the table's).
//!
//! A quaternion value is always `(s, v)` here, scalar first; the storage layout enters only
//! when an entry is expanded (see [`crate::layout`]).

use crate::error::Pos;
use crate::rational::Rational;

/// The types of the spec language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Type {
    Scalar,
    /// A column 3-vector.
    Vec3,
    /// A row 3-vector (`transpose(v)`).
    Row3,
    /// A quaternion `(s, v)`.
    Quat,
    Mat3,
    /// A 4x4 matrix over `(s, v)`, scalar row and column first.
    Mat4,
    Bool,
}

impl Type {
    pub fn name(self) -> &'static str {
        match self {
            Type::Scalar => "Scalar",
            Type::Vec3 => "Vec3",
            Type::Row3 => "Row3",
            Type::Quat => "Quat",
            Type::Mat3 => "Mat3",
            Type::Mat4 => "Mat4",
            Type::Bool => "Bool",
        }
    }

    pub fn from_name(name: &str) -> Option<Type> {
        Some(match name {
            "Scalar" => Type::Scalar,
            "Vec3" => Type::Vec3,
            "Row3" => Type::Row3,
            "Quat" => Type::Quat,
            "Mat3" => Type::Mat3,
            "Mat4" => Type::Mat4,
            "Bool" => Type::Bool,
            _ => return None,
        })
    }

    pub fn is_numeric(self) -> bool {
        self != Type::Bool
    }

    /// The number of scalar components of a value of this type.
    pub fn components(self) -> usize {
        match self {
            Type::Scalar | Type::Bool => 1,
            Type::Vec3 | Type::Row3 => 3,
            Type::Quat => 4,
            Type::Mat3 => 9,
            Type::Mat4 => 16,
        }
    }

    /// The type of `jacobian(e, p)` for `e` of this type and `p` of type `by`: a row for each
    /// coordinate of `e`, a column for each of `p` (3 for a quaternion, whose perturbation is a
    /// rotation vector); `None` where either cannot be differentiated.
    pub fn jacobian(self, by: Type) -> Option<Type> {
        let dim = |t: Type| match t {
            Type::Scalar => Some(1),
            Type::Vec3 | Type::Quat => Some(3),
            _ => None,
        };
        Some(match (dim(self)?, dim(by)?) {
            (3, 3) => Type::Mat3,
            (3, _) => Type::Vec3,
            (_, 3) => Type::Row3,
            _ => Type::Scalar,
        })
    }

    /// Whether the type can be a parameter or result of a generated function.
    pub fn is_storable(self) -> bool {
        !matches!(self, Type::Row3)
    }
}

/// Which generated item an entry becomes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EntryKind {
    /// `pub fn`: a function of the public API.
    Public,
    /// `#[literal] fn`: the table's formula exactly as written, emitted into the `table` module.
    Literal,
    /// `fn` with `#[equals(..)]`: a claim of the table for the audit; not emitted.
    Claim,
    /// `fn`: a helper that other entries call; inlined, not emitted.
    Helper,
    /// `#[implements(f)] fn`: the form the generated `f` computes, chosen for speed or accuracy;
    /// `f`'s own body is its definition, which the audit proves or tests it equal to.
    Implementation,
}

/// A parameter of an entry.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: String,
    pub ty: Type,
    pub pos: Pos,
}

/// A local variable slot (parameters first, then `let` bindings).
#[derive(Clone, Debug, PartialEq)]
pub struct Local {
    pub name: String,
    pub ty: Type,
}

/// The checked variant `try_name(..) -> Option<..>` of an entry, emitted from its guard.
#[derive(Clone, Debug, PartialEq)]
pub struct Checked {
    pub name: String,
    pub pos: Pos,
    /// A `Bool` expression over the parameters: the precondition.
    pub guard: TExpr,
    /// The guard as written in the spec.
    pub text: String,
}

/// A claim of an entry (`#[equals(..)]`): an expression over its parameters that it equals.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    pub expr: TExpr,
    /// The claim as written in the spec (one line, spaces folded).
    pub text: String,
    /// The claim or its entry depends on a literal form of the table: a statement of the
    /// table, whose failure is a finding. Otherwise it is a promise of the generated code.
    pub of_table: bool,
}

/// One entry of the spec: a function of the table, a literal form, a claim, a helper or an
/// implementation.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    pub name: String,
    pub pos: Pos,
    /// The table row the entry comes from ([`crate::table`]); an implementation takes its
    /// definition's. Entries of a spec of one's own may have none.
    pub row: Option<u32>,
    /// The title of that row.
    pub row_title: Option<&'static str>,
    /// The entry's `///` lines.
    pub doc: Vec<String>,
    pub kind: EntryKind,
    /// Parameters the formula assumes to be of unit norm (`#[unit(q)]`); an implementation
    /// takes its definition's.
    pub unit: Vec<usize>,
    /// Expressions the table says this entry equals (`#[equals(..)]`), over the parameters.
    pub claims: Vec<Claim>,
    pub checked: Option<Checked>,
    /// `#[jacobians(..)]`: the parameters (by index) whose Jacobians the generated
    /// `name_with_jacobians` returns beside the value, in order.
    pub jacobians: Vec<usize>,
    /// `#[implements_jacobian(f, p)]`: the entry `f` and parameter `p` whose Jacobian this
    /// entry computes in `f`'s generated `f_with_jacobians` (its claim: it equals the derived
    /// `jacobian(f(..), p)`).
    pub implements_jacobian: Option<(usize, usize)>,
    /// Of an entry with `#[jacobians(..)]`: the entries implementing some of its Jacobians, as
    /// (parameter, entry).
    pub jacobian_implementations: Vec<(usize, usize)>,
    /// Of an entry with `#[jacobians(..)]`: the entry whose body `name_with_jacobians` returns
    /// as the value (`#[jacobians_value(name)]`), where it is not the entry's own.
    pub jacobians_value: Option<usize>,
    /// Of an implementation: the public entry whose definition it implements.
    pub implements: Option<usize>,
    /// Of a public entry that has an implementation: that entry, whose body the generated
    /// function computes and every call of this entry expands.
    pub implementation: Option<usize>,
    /// The entry is a literal form of the table or calls one, directly or through others.
    pub of_table: bool,
    pub params: Vec<Param>,
    pub ret: Type,
    pub locals: Vec<Local>,
    pub body: TExpr,
    /// The body as written in the spec, dedented.
    pub formula: String,
}

/// A parsed and checked spec.
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    /// The spec's file name as reported in errors and headers.
    pub file: String,
    pub source: String,
    pub entries: Vec<Entry>,
}

impl Spec {
    pub fn entry(&self, name: &str) -> Option<&Entry> {
        self.entries.iter().find(|e| e.name == name)
    }

    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.entries.iter().position(|e| e.name == name)
    }

    /// The entry whose body the generated function of entry `idx` computes, and which a call of
    /// `idx` expands: its implementation if it has one, else itself.
    pub fn effective(&self, idx: usize) -> usize {
        self.entries[idx].implementation.unwrap_or(idx)
    }
}

/// Comparison operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CmpOp {
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
}

impl CmpOp {
    /// The comparison of two values.
    pub fn apply<T: PartialOrd>(self, x: T, y: T) -> bool {
        match self {
            CmpOp::Lt => x < y,
            CmpOp::Le => x <= y,
            CmpOp::Gt => x > y,
            CmpOp::Ge => x >= y,
            CmpOp::Eq => x == y,
            CmpOp::Ne => x != y,
        }
    }

    pub fn symbol(self) -> &'static str {
        match self {
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Gt => ">",
            CmpOp::Ge => ">=",
            CmpOp::Eq => "==",
            CmpOp::Ne => "!=",
        }
    }
}

/// Scalar functions, the leaves of expansion that code calls.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    Sqrt,
    Sin,
    Cos,
    Exp,
    Ln,
    Abs,
    Acos,
    Atan,
    Atan2,
    Powf,
    Min,
    Max,
}

impl Func {
    pub fn name(self) -> &'static str {
        match self {
            Func::Sqrt => "sqrt",
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Abs => "abs",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Atan2 => "atan2",
            Func::Powf => "powf",
            Func::Min => "min",
            Func::Max => "max",
        }
    }

    pub fn arity(self) -> usize {
        match self {
            Func::Atan2 | Func::Powf | Func::Min | Func::Max => 2,
            _ => 1,
        }
    }

    pub const ALL: [Func; 12] = [
        Func::Sqrt,
        Func::Sin,
        Func::Cos,
        Func::Exp,
        Func::Ln,
        Func::Abs,
        Func::Acos,
        Func::Atan,
        Func::Atan2,
        Func::Powf,
        Func::Min,
        Func::Max,
    ];
}

/// Constants of the scalar type, written as calls without arguments: their value depends on
/// the type the code is generated for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TypeConst {
    /// `eps()`: the machine epsilon (`f64::EPSILON`, `f32::EPSILON`).
    Eps,
    /// `min_positive()`: the smallest positive normal number (`f64::MIN_POSITIVE`, ...).
    MinPositive,
}

impl TypeConst {
    /// The name in the spec language (called with no arguments).
    pub fn name(self) -> &'static str {
        match self {
            TypeConst::Eps => "eps",
            TypeConst::MinPositive => "min_positive",
        }
    }

    /// The associated constant of `f32` and `f64` it stands for.
    pub fn rust_const(self) -> &'static str {
        match self {
            TypeConst::Eps => "EPSILON",
            TypeConst::MinPositive => "MIN_POSITIVE",
        }
    }

    /// Its value for `f64`, the type of the spec's numeric evaluation.
    pub fn f64_value(self) -> f64 {
        match self {
            TypeConst::Eps => f64::EPSILON,
            TypeConst::MinPositive => f64::MIN_POSITIVE,
        }
    }

    pub const ALL: [TypeConst; 2] = [TypeConst::Eps, TypeConst::MinPositive];
}

/// Built-in functions on vectors, quaternions and matrices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Builtin {
    /// A scalar function.
    Scalar(Func),
    /// `dot(Vec3, Vec3)` or `dot(Quat, Quat)`.
    Dot,
    /// `cross(Vec3, Vec3)`.
    Cross,
    /// `skew(v)`: the matrix `[v×]`.
    Skew,
    /// `norm(Vec3)` or `norm(Quat)`.
    Norm,
    /// `transpose(..)` of a vector, row or matrix.
    Transpose,
    /// `is_finite(Scalar)`.
    IsFinite,
    /// `eps()`, `min_positive()`: a constant of the scalar type.
    TypeConst(TypeConst),
    /// `unlikely(Bool)`: the condition itself; as the condition of an `if`, it marks the
    /// `then` arm as rarely taken, and the generated code computes it out of line.
    Unlikely,
    /// `jacobian(e, p)`: the derivative of `e` with respect to the parameter `p`, in the right
    /// (local) perturbation for quaternions (`q ⊗ exp(δ/2)` in, `2 vec(y* ⊗ dy)` out) and
    /// ordinary coordinates for vectors and scalars: rows for `e`'s coordinates, columns for
    /// `p`'s.
    Jacobian,
}

/// A field selected from a value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    /// The scalar part of a quaternion.
    S,
    /// The vector part of a quaternion.
    V,
    /// A component (0, 1, 2 for x, y, z) of a vector.
    Comp(usize),
    /// A matrix entry, 0-based row and column (`m.r32` is `Entry(2, 1)`).
    Entry(usize, usize),
}

/// The pattern of a `let`.
#[derive(Clone, Debug, PartialEq)]
pub enum LetPat {
    /// `let x = ..`
    Bind(usize),
    /// `let (s, v) = q` for a quaternion.
    Parts(usize, usize),
}

/// A checked expression.
#[derive(Clone, Debug, PartialEq)]
pub struct TExpr {
    pub ty: Type,
    pub pos: Pos,
    pub kind: TKind,
}

impl TExpr {
    /// The direct subexpressions, in source order.
    pub fn children(&self) -> Vec<&TExpr> {
        match &self.kind {
            TKind::Num(_) | TKind::Local(_) => vec![],
            TKind::Neg(a) | TKind::Not(a) | TKind::Field(a, _) => vec![a],
            TKind::Add(a, b)
            | TKind::Sub(a, b)
            | TKind::Div(a, b)
            | TKind::Product(a, b)
            | TKind::Cmp(_, a, b)
            | TKind::And(a, b)
            | TKind::Or(a, b)
            | TKind::MakeQuat(a, b)
            | TKind::Let(_, a, b) => vec![a, b],
            TKind::ScalarMat { s, m, .. } => vec![s, m],
            TKind::Scale { s, x, .. } => vec![s, x],
            TKind::Builtin(_, xs)
            | TKind::Call(_, xs)
            | TKind::MakeVec(xs)
            | TKind::MakeMat3(xs) => xs.iter().collect(),
            TKind::MakeMat4(a, b, c, d) => vec![a, b, c, d],
            TKind::If(a, b, c) => vec![a, b, c],
        }
    }
}

/// The resolved operations of the spec language.
#[derive(Clone, Debug, PartialEq)]
pub enum TKind {
    Num(Rational),
    Local(usize),
    Neg(Box<TExpr>),
    /// Elementwise sum or difference of two values of one type.
    Add(Box<TExpr>, Box<TExpr>),
    Sub(Box<TExpr>, Box<TExpr>),
    /// `s ± M` or `M ± s` with a matrix: the scalar stands for `s·1`.
    ScalarMat {
        sub: bool,
        scalar_left: bool,
        s: Box<TExpr>,
        m: Box<TExpr>,
    },
    /// Scalar times a value (in either order in the source; `scalar_left` keeps the order).
    Scale {
        scalar_left: bool,
        s: Box<TExpr>,
        x: Box<TExpr>,
    },
    /// A value divided by a scalar.
    Div(Box<TExpr>, Box<TExpr>),
    /// A matrix or row-vector product (`M3·V`, `M3·M3`, `R·V`, `V·R`, `R·M3`, `M4·Q`, `M4·M4`).
    Product(Box<TExpr>, Box<TExpr>),
    Cmp(CmpOp, Box<TExpr>, Box<TExpr>),
    And(Box<TExpr>, Box<TExpr>),
    Or(Box<TExpr>, Box<TExpr>),
    Not(Box<TExpr>),
    Builtin(Builtin, Vec<TExpr>),
    /// A call of another entry, by index.
    Call(usize, Vec<TExpr>),
    Field(Box<TExpr>, Field),
    /// `(s, v)`.
    MakeQuat(Box<TExpr>, Box<TExpr>),
    /// `[x, y, z]`.
    MakeVec(Vec<TExpr>),
    /// `[[a, b, c], [d, e, f], [g, h, i]]`, row-major.
    MakeMat3(Vec<TExpr>),
    /// `[[a, r], [c, M]]`: scalar, row, column and 3x3 blocks.
    MakeMat4(Box<TExpr>, Box<TExpr>, Box<TExpr>, Box<TExpr>),
    If(Box<TExpr>, Box<TExpr>, Box<TExpr>),
    Let(LetPat, Box<TExpr>, Box<TExpr>),
}
