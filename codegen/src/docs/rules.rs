//! The conventions of the generated functions, as sentences: `CONVENTIONS.md` and the
//! crate-level doc of `quatspec` state them in the same words.

/// One convention: its bold head and what it says, in Markdown.
pub(super) struct Rule {
    pub head: &'static str,
    pub text: &'static str,
}

impl Rule {
    /// The convention as one paragraph.
    pub fn line(&self) -> String {
        format!("{} {}", self.head, self.text)
    }
}

pub(super) const HAMILTON: Rule = Rule {
    head: "**Hamilton product** (`mul`):",
    text: "`i j = k`, `i² = j² = k² = ijk = -1`.",
};

pub(super) const ROTATION: Rule = Rule {
    head: "**Active rotation** (`rotate`):",
    text: "`p' = q p q*` turns the vector `p` by the rotation `q` in a fixed frame (the vector \
           moves, not the frame); `rotate_inverse` is `q* p q`. `q = (cos(θ/2), ẑ sin(θ/2))` \
           turns by `θ` about the unit axis `ẑ`, counterclockwise seen from the tip of `ẑ` \
           (right-hand rule).",
};

pub(super) const FRAME: Rule = Rule {
    head: "**The frame of ω** (`derivative`, `angular_velocity`, `step`, `integrate`):",
    text: "`q̇ = ½ (0, ω) ⊗ q`, with `ω` multiplied on the left, so `ω` is the angular velocity \
           in the fixed frame, the frame `rotate(q, ·)` maps into (the table's \"frame \
           velocity\"). A body-frame `ω_b` is `rotate_inverse(q, ω)`; its derivative would be \
           `½ q ⊗ (0, ω_b)`, which the spec does not use.",
};

pub(super) const MATRICES: Rule = Rule {
    head: "**Matrices**:",
    text: "a 3x3 matrix `[[T; 3]; 3]` is row-major, `m[i][j]` is the table's `R_(i+1)(j+1)`, \
           and it acts on column vectors: `p' = R p`, with `to_rotation_matrix(q) p = rotate(q, \
           p)`. A 4x4 matrix `[[T; 4]; 4]` is row-major with rows and columns in the module's \
           layout order, acting on the quaternion stored as a column: `mul(a, b) = \
           left_matrix(a) b = right_matrix(b) a`.",
};

pub(super) const FROM_ROTATION_MATRIX: Rule = Rule {
    head: "**`from_rotation_matrix`**",
    text: "returns the unit quaternion with `s ≥ 0`; at an exact half turn (`s = 0`) `z` is \
           positive where `z² > x² + y²`, and otherwise the larger of `x` and `y` by magnitude \
           (`x` on a tie). `try_from_rotation_matrix` returns `None` unless the matrix is a \
           rotation.",
};

pub(super) const TO_ROTATION_VECTOR: Rule = Rule {
    head: "**`to_rotation_vector`**",
    text: "returns `φ` with `‖φ‖ ≤ π`, the same for `q` and `-q` (it uses the sign of `s`); at \
           `s = 0` (a half turn) the first nonzero of `φ`'s `x, y, z` is positive.",
};
