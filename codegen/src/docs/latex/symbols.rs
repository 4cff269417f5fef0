//! Names and symbols: how a local of an entry is written (letter, subscript, accent, style),
//! and which calls of entries take the table's notation.

use quatspec_core::model::Type;

pub(super) fn escape(name: &str) -> String {
    name.replace('_', "\\_")
}

const GREEK: [&str; 24] = [
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "omicron", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi",
    "psi", "omega",
];

/// The letter of a name: a single letter, a greek letter, or a word in `\mathit`/`\mathbf`.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Core {
    Letter(char),
    Greek(&'static str),
    Word(String),
}

/// How a local variable is written: its letter, subscript and accent.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Sym {
    pub(super) core: Core,
    pub(super) sub: Option<String>,
    pub(super) dot: bool,
    pub(super) hat: bool,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Style {
    /// Scalars, quaternions and booleans.
    Plain,
    /// Vectors.
    Bold,
    /// Matrices: bold capitals.
    Matrix,
}

pub(super) fn style_of(ty: Type) -> Style {
    match ty {
        Type::Vec3 | Type::Row3 => Style::Bold,
        Type::Mat3 | Type::Mat4 => Style::Matrix,
        _ => Style::Plain,
    }
}

impl Sym {
    pub(super) fn letter(c: char) -> Sym {
        Sym {
            core: Core::Letter(c),
            sub: None,
            dot: false,
            hat: false,
        }
    }

    fn core_text(&self, style: Style) -> String {
        match (&self.core, style) {
            (Core::Letter(c), Style::Plain) => c.to_string(),
            (Core::Letter(c), Style::Bold) => format!("\\mathbf{{{c}}}"),
            (Core::Letter(c), Style::Matrix) => format!("\\mathbf{{{}}}", c.to_ascii_uppercase()),
            (Core::Greek(g), Style::Plain) => format!("\\{g}"),
            (Core::Greek(g), _) => format!("\\boldsymbol{{\\{g}}}"),
            (Core::Word(w), Style::Plain) => format!("\\mathit{{{}}}", escape(w)),
            (Core::Word(w), _) => format!("\\mathbf{{{}}}", escape(w)),
        }
    }

    fn accented(&self, style: Style) -> String {
        let mut s = self.core_text(style);
        if self.hat {
            s = format!("\\hat{{{s}}}");
        }
        if self.dot {
            s = format!("\\dot{{{s}}}");
        }
        s
    }

    /// The symbol with an extra subscript appended (a component or a matrix entry).
    pub(super) fn render_sub(&self, style: Style, extra: Option<&str>) -> String {
        let s = self.accented(style);
        let sub = match (&self.sub, extra) {
            (Some(a), Some(b)) => Some(format!("{a},{b}")),
            (Some(a), None) => Some(a.clone()),
            (None, Some(b)) => Some(b.to_string()),
            (None, None) => None,
        };
        match sub {
            Some(sub) if sub.chars().count() == 1 => format!("{s}_{sub}"),
            Some(sub) => format!("{s}_{{{sub}}}"),
            None => s,
        }
    }

    pub(super) fn render(&self, style: Style) -> String {
        self.render_sub(style, None)
    }
}

fn core_of(word: &str) -> Core {
    if let Some(g) = GREEK.iter().find(|g| **g == word) {
        return Core::Greek(g);
    }
    let mut chars = word.chars();
    match (chars.next(), chars.next()) {
        (Some(c), None) if c.is_ascii_alphabetic() => Core::Letter(c),
        _ => Core::Word(word.to_string()),
    }
}

/// The generic symbol of a name (no special names).
pub(super) fn generic_sym(name: &str) -> Sym {
    let (stem, dot) = if let Some(b) = name.strip_suffix("_dot").filter(|b| !b.is_empty()) {
        (b, true)
    } else {
        let cs: Vec<char> = name.chars().collect();
        if cs.len() == 2 && cs[0].is_ascii_lowercase() && cs[1] == 'd' {
            (&name[..1], true)
        } else {
            (name, false)
        }
    };
    let digits = stem.len() - stem.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    let (head, sub) = if digits > 0 && digits < stem.len() {
        let (h, d) = stem.split_at(stem.len() - digits);
        (h.to_string(), Some(d.to_string()))
    } else if let Some((h, t)) = stem
        .split_once('_')
        .filter(|(h, t)| !h.is_empty() && !t.is_empty())
    {
        let sub = match core_of(t) {
            Core::Letter(c) => c.to_string(),
            Core::Greek(g) => format!("\\{g}"),
            Core::Word(w) => format!("\\mathrm{{{}}}", escape(&w)),
        };
        (h.to_string(), Some(sub))
    } else {
        (stem.to_string(), None)
    };
    Sym {
        core: core_of(&head),
        sub,
        dot,
        hat: false,
    }
}

/// The table's own names for some variables.
pub(super) fn special_sym(name: &str, ty: Type) -> Option<Sym> {
    match (name, ty) {
        ("z" | "axis", Type::Vec3) => Some(Sym {
            hat: true,
            ..Sym::letter('z')
        }),
        ("angle", Type::Scalar) => Some(Sym {
            core: Core::Greek("theta"),
            sub: None,
            dot: false,
            hat: false,
        }),
        _ => None,
    }
}

/// The notation of a call of an entry, by name and signature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Notation {
    Mul,
    Conjugate,
    Inverse,
    Norm,
    NormSquared,
    Dot,
    Cross,
    Exp,
    Log,
    Pow,
    RotationMatrix,
    OmegaMatrix,
}

pub(super) fn notation(name: &str, params: &[Type], ret: Type) -> Option<Notation> {
    use Type::*;
    Some(match (name, params, ret) {
        ("mul", [Quat, Quat], Quat) => Notation::Mul,
        ("conjugate", [Quat], Quat) => Notation::Conjugate,
        ("inverse", [Quat], Quat) => Notation::Inverse,
        ("norm", [Quat], Scalar) => Notation::Norm,
        ("norm_squared", [Quat], Scalar) => Notation::NormSquared,
        ("dot", [Quat, Quat], Scalar) => Notation::Dot,
        ("cross", [Quat, Quat], Quat) => Notation::Cross,
        ("exp", [Quat], Quat) => Notation::Exp,
        ("log", [Quat], Quat) => Notation::Log,
        ("pow", [Quat, Scalar], Quat) => Notation::Pow,
        ("to_rotation_matrix", [Quat], Mat3) => Notation::RotationMatrix,
        ("omega_matrix", [Vec3], Mat4) => Notation::OmegaMatrix,
        _ => return None,
    })
}
