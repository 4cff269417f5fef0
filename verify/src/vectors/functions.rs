//! The functions of the vectors: for each function of the API, the formula its expected values
//! are computed from (written out here, from the API's definitions, independently of the spec's
//! implementation entries and of the generated code), how that is evaluated and rounded, and the
//! error bound its tolerance comes from.
//!
//! Values are in mathematical order here, a quaternion `[s, x, y, z]`; `format.rs` lays them
//! out. Two kinds of reference:
//! - exact: the function is a polynomial, a quotient of polynomials or the square root of one,
//!   of its float inputs; the value is computed with exact rationals and rounded once
//!   (`exact::round`, `exact::round_sqrt`): correctly rounded;
//! - high precision: the formula is evaluated to 384 bits (`precise.rs`), with its limits at
//!   the singular points (sinc(0) = 1, q₂ = ±q₁, v = 0), then rounded once: correctly rounded
//!   except within 2^-370 of a midpoint.
//!
//! Each bound is the largest absolute error of one component that an implementation computing
//! the formula in the scalar type T in the way the API documents may make, with u = ε/2 the unit
//! roundoff of T, γ(n) = nu/(1 - nu) the bound of n roundings (Higham §3.1), λ the least
//! subnormal of T (a product that falls to the subnormals errs by up to λ/2 absolutely), and the
//! platform's sin, cos, exp, ln, atan2 and powf within 1 ulp (2u relative), as the audit assumes
//! (`code/error_model.rs`). Sums of products are bounded over their terms, whatever the order of
//! summation: a term of a sum of n products is rounded at most n times. The bounds of the
//! transcendental functions are those the audit derives for the generated code (`code/rows/`),
//! restated as absolute bounds per component.
//!
//! Where a function is defined for unit inputs only (rotate, rotate_inverse,
//! to_rotation_matrix, from_rotation_matrix, slerp, slerp_shortest), the vector uses the formula
//! written below on the float inputs as given, which are unit only to rounding (|q|² = 1 + η,
//! measured exactly). Formulas that agree for unit inputs differ by a multiple of η there, and
//! that multiple is added to the bound ("the η allowance"), except in cases tagged `non_unit`,
//! which hold an implementation to the formula as written.

use num_rational::BigRational;
use num_traits::{Signed, Zero};

use super::exact::{self, Precision};
use super::precise::{Ctx, Hp};

type R = BigRational;

/// A math-order quaternion.
pub type Q = [f64; 4];
/// A 3-vector.
pub type V = [f64; 3];
/// A 3x3 matrix, row-major.
pub type M3 = [[f64; 3]; 3];
/// A 4x4 matrix, row-major, rows and columns in math order.
pub type M4 = [[f64; 4]; 4];

/// The kind of a parameter or result.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Scalar,
    Vector,
    Quat,
    Mat3,
    Mat4,
    /// `Option<Q>`.
    OptQuat,
}

/// An argument of a case, in math order.
#[derive(Clone, Debug, PartialEq)]
pub enum Arg {
    S(f64),
    V(V),
    Q(Q),
    M3(M3),
}

/// A result, in math order.
#[derive(Clone, Debug, PartialEq)]
pub enum Out {
    S(f64),
    V(V),
    Q(Q),
    M3(M3),
    M4(M4),
    /// `None` of an `Option`.
    Nothing,
}

impl Out {
    /// The components, in order.
    pub fn flat(&self) -> Vec<f64> {
        match self {
            Out::S(x) => vec![*x],
            Out::V(v) => v.to_vec(),
            Out::Q(q) => q.to_vec(),
            Out::M3(m) => m.iter().flatten().copied().collect(),
            Out::M4(m) => m.iter().flatten().copied().collect(),
            Out::Nothing => Vec::new(),
        }
    }
}

/// A case's expected result and the bound of its tolerance.
#[derive(Clone, Debug)]
pub struct Expect {
    pub out: Out,
    /// The largest absolute error of one component an implementation may make.
    pub bound: f64,
    /// Whether `out` was rounded (then half an ulp is added to the tolerance), or is a float
    /// exactly (a constant, or components moved and negated).
    pub rounded: bool,
}

/// What the references need: the scalar type, the constants cache, and whether the case's
/// inputs are unit to rounding (the η allowance applies).
pub struct Env {
    pub p: Precision,
    pub ctx: Ctx,
    pub unit: bool,
}

impl Env {
    fn u(&self) -> f64 {
        self.p.eps() / 2.0
    }

    fn gamma(&self, n: f64) -> f64 {
        let u = self.u();
        n * u / (1.0 - n * u)
    }

    fn lambda(&self) -> f64 {
        self.p.least()
    }

    /// `x` if the η allowance applies to this case, else 0.
    fn allow(&self, x: f64) -> f64 {
        if self.unit {
            x
        } else {
            0.0
        }
    }

    fn round(&self, r: &R) -> f64 {
        exact::round(r, self.p)
    }
}

/// A function of the API with its reference.
pub struct Function {
    pub name: &'static str,
    pub params: &'static [(&'static str, Kind)],
    pub result: Kind,
    /// The formula the expected values are computed from, in words.
    pub formula: &'static str,
    /// Whether the expected values are exact values rounded once (true) or high-precision
    /// values rounded once (false).
    pub exact: bool,
    /// How the reference is evaluated, why it is rounded once, and its own error.
    pub reference: &'static str,
    /// The error bound the tolerance comes from.
    pub tolerance: &'static str,
    pub eval: fn(&mut Env, &[Arg]) -> Expect,
}

const EXACT_REF: &str = "exact rational arithmetic on the float inputs (num-rational), rounded \
                         once to the nearest float, ties to even: correctly rounded, no error of \
                         its own";
const SQRT_REF: &str = "the exact rational under the root (num-rational), its square root \
                        rounded once by an integer square root and an exact test of the \
                        remainder, ties to even: correctly rounded, no error of its own";
const CONST_REF: &str = "the inputs' components moved and negated, or constants: exact, no \
                         rounding (tolerance 0)";
const HP_REF: &str = "the formula to 384 bits (astro-float: each operation correctly rounded to \
                      384 bits, sin and cos with the argument reduced to as many more bits as it \
                      has), with its limit where it is 0/0, rounded once to the nearest float: \
                      within 2^-370 relative of the exact value before that rounding, so \
                      correctly rounded except that close to a midpoint";

/// Every function of the API's table, in the table's order.
pub fn all() -> Vec<Function> {
    use Kind::*;
    vec![
        Function {
            name: "identity",
            params: &[],
            result: Quat,
            formula: "(1, 0, 0, 0)",
            exact: true,
            reference: CONST_REF,
            tolerance: "0: a constant",
            eval: |_, _| Expect {
                out: Out::Q([1.0, 0.0, 0.0, 0.0]),
                bound: 0.0,
                rounded: false,
            },
        },
        Function {
            name: "from_axis_angle",
            params: &[("axis", Vector), ("angle", Scalar)],
            result: Quat,
            formula: "(cos(angle/2), axis sin(angle/2)), the axis as given (unit or not)",
            exact: false,
            reference: HP_REF,
            tolerance: "angle/2 exact (λ/2 where it is subnormal); cos 1 ulp: 2u|s|; sin 1 ulp and \
                        the product by the axis u: 3u|vᵢ|; plus 2λ",
            eval: from_axis_angle,
        },
        Function {
            name: "from_rotation_vector",
            params: &[("phi", Vector)],
            result: Quat,
            formula: "exp(phi/2) = (cos(|phi|/2), sinc(|phi|/2) phi/2) with sinc(x) = sin(x)/x, \
                      sinc(0) = 1",
            exact: false,
            reference: HP_REF,
            tolerance: "(6.5 + 1.25|phi|)u + 2λ (code/rows/composition.rs: |phi| to 2.5u moves \
                        the half angle by 1.25u|phi|, cos and sin 2u each, the quotient and the \
                        product 3.5u more; the series arm for |phi| ≤ 2 is within 4.3u)",
            eval: from_rotation_vector,
        },
        Function {
            name: "norm",
            params: &[("q", Quat)],
            result: Scalar,
            formula: "sqrt(s² + x² + y² + z²); ∞ if a component is infinite, NaN if one is NaN",
            exact: true,
            reference: SQRT_REF,
            tolerance: "5u|q| + λ (code/rows/magnitude.rs: the sum of squares γ(4), its root \
                        u, and where it underflows or overflows q scaled by its largest \
                        component first, 5u in all)",
            eval: norm,
        },
        Function {
            name: "norm_squared",
            params: &[("q", Quat)],
            result: Scalar,
            formula: "s² + x² + y² + z²",
            exact: true,
            reference: EXACT_REF,
            tolerance: "γ(4) Σ qᵢ² + 4λ: four squares summed",
            eval: norm_squared,
        },
        Function {
            name: "normalize",
            params: &[("q", Quat)],
            result: Quat,
            formula: "qᵢ / sqrt(s² + x² + y² + z²) for each component, also where the sum of \
                      squares overflows; where q is zero or not finite, qᵢ/|q| in IEEE \
                      arithmetic (0/0, ∞/∞ and NaN/|q| are NaN, a finite qᵢ/∞ is 0)",
            exact: true,
            reference: "each component sign(qᵢ) sqrt(qᵢ² / |q|²), the exact rational under the \
                        root, rounded once as for norm: correctly rounded",
            tolerance: "(γ(4)/2 + 3u)|nᵢ| + 2λ: |q|² to γ(4), its root u, the reciprocal and the \
                        product (or the quotient) 2u; a scaling by a power of two is exact",
            eval: normalize,
        },
        Function {
            name: "try_normalize",
            params: &[("q", Quat)],
            result: OptQuat,
            formula: "None where q is zero, not finite, or |q| rounds to ∞; else normalize(q)",
            exact: true,
            reference: "as normalize",
            tolerance: "as normalize; a None is matched exactly",
            eval: try_normalize,
        },
        Function {
            name: "conjugate",
            params: &[("q", Quat)],
            result: Quat,
            formula: "(s, -x, -y, -z)",
            exact: true,
            reference: CONST_REF,
            tolerance: "0: components negated",
            eval: |_, a| Expect {
                out: Out::Q(conj(&quat(&a[0]))),
                bound: 0.0,
                rounded: false,
            },
        },
        Function {
            name: "inverse",
            params: &[("q", Quat)],
            result: Quat,
            formula: "(s, -x, -y, -z) / (s² + x² + y² + z²); NaN in every component for q = 0",
            exact: true,
            reference: EXACT_REF,
            tolerance: "(γ(4) + 5u)|rᵢ| + 2λ: |q|² to γ(4) and the quotient u, or with q scaled \
                        by its largest component m first (u per component, 2u in |q/m|²) and \
                        divided by m last (u)",
            eval: inverse,
        },
        Function {
            name: "unit_inverse",
            params: &[("q", Quat)],
            result: Quat,
            formula: "(s, -x, -y, -z): the conjugate, for a unit q",
            exact: true,
            reference: CONST_REF,
            tolerance: "0: components negated",
            eval: |_, a| Expect {
                out: Out::Q(conj(&quat(&a[0]))),
                bound: 0.0,
                rounded: false,
            },
        },
        Function {
            name: "try_inverse",
            params: &[("q", Quat)],
            result: OptQuat,
            formula: "None where q is zero, not finite, or |q| rounds to ∞; else inverse(q)",
            exact: true,
            reference: "as inverse",
            tolerance: "as inverse; a None is matched exactly",
            eval: try_inverse,
        },
        Function {
            name: "dot",
            params: &[("a", Quat), ("b", Quat)],
            result: Scalar,
            formula: "s₀s₁ + x₀x₁ + y₀y₁ + z₀z₁",
            exact: true,
            reference: EXACT_REF,
            tolerance: "γ(4) Σ|aᵢbᵢ| + 4λ: a sum of four products",
            eval: dot,
        },
        Function {
            name: "cross",
            params: &[("a", Quat), ("b", Quat)],
            result: Quat,
            formula: "½(a ⊗ b - b* ⊗ a*), the table's row 5 as written: (0, s₀v₁ + s₁v₀ + v₀ × \
                      v₁)",
            exact: true,
            reference: EXACT_REF,
            tolerance: "γ(4) Mᵢ + u|cᵢ| + 4λ, Mᵢ the sum of the magnitudes of the four products \
                        of component i of a ⊗ b: each product to γ(4), their difference u, the \
                        half exact",
            eval: cross,
        },
        Function {
            name: "mul",
            params: &[("a", Quat), ("b", Quat)],
            result: Quat,
            formula: "the Hamilton product a ⊗ b = (s₀s₁ - v₀·v₁, s₀v₁ + s₁v₀ + v₀ × v₁), i j = k",
            exact: true,
            reference: EXACT_REF,
            tolerance: "γ(4) Mᵢ + 4λ, Mᵢ the sum of the magnitudes of component i's four products",
            eval: mul,
        },
        Function {
            name: "left_matrix",
            params: &[("a", Quat)],
            result: Mat4,
            formula: "L(a) = [[s, -vᵀ], [v, s + [v×]]] in math order, so that a ⊗ b = L(a) b; in \
                      the file, rows and columns in the file's layout order",
            exact: true,
            reference: CONST_REF,
            tolerance: "0: components moved and negated",
            eval: |_, a| Expect {
                out: Out::M4(left(&quat(&a[0]))),
                bound: 0.0,
                rounded: false,
            },
        },
        Function {
            name: "right_matrix",
            params: &[("b", Quat)],
            result: Mat4,
            formula: "R(b) = [[s, -vᵀ], [v, s - [v×]]] in math order, so that a ⊗ b = R(b) a; in \
                      the file, rows and columns in the file's layout order",
            exact: true,
            reference: CONST_REF,
            tolerance: "0: components moved and negated",
            eval: |_, a| Expect {
                out: Out::M4(right(&quat(&a[0]))),
                bound: 0.0,
                rounded: false,
            },
        },
        Function {
            name: "rotate",
            params: &[("q", Quat), ("p", Vector)],
            result: Vector,
            formula: "p + 2s(v × p) + 2v × (v × p), the formula the API names (= q p q* + (1 - \
                      |q|²)p: the rotation of p for a unit q)",
            exact: true,
            reference: EXACT_REF,
            tolerance: "γ(5) Mᵢ + 6λ, Mᵢ = |pᵢ| + 2|s|(|vⱼpₖ| + |vₖpⱼ|) + 2 Σⱼ≠ᵢ(|vᵢvⱼpⱼ| + \
                        vⱼ²|pᵢ|), the magnitudes of the terms (t = 2v × p to γ(2), then p + s t + \
                        v × t to γ(3)); η allowance 2|η||p| (q p q*/|q|² and q p q* differ from \
                        the formula by at most that)",
            eval: |e, a| rotation(e, a, 1.0),
        },
        Function {
            name: "rotate_inverse",
            params: &[("q", Quat), ("p", Vector)],
            result: Vector,
            formula: "p - 2s(v × p) + 2v × (v × p) (= q* p q + (1 - |q|²)p)",
            exact: true,
            reference: EXACT_REF,
            tolerance: "as rotate, with -s for s",
            eval: |e, a| rotation(e, a, -1.0),
        },
        Function {
            name: "to_rotation_matrix",
            params: &[("q", Quat)],
            result: Mat3,
            formula: "R = 1 + 2s[v×] + 2[v×]²: R₁₁ = 1 - 2(y² + z²), R₁₂ = 2(xy - sz), R₁₃ = \
                      2(xz + sy), R₂₁ = 2(xy + sz), R₂₂ = 1 - 2(x² + z²), R₂₃ = 2(yz - sx), R₃₁ = \
                      2(xz - sy), R₃₂ = 2(yz + sx), R₃₃ = 1 - 2(x² + y²); row-major, acting on \
                      column vectors",
            exact: true,
            reference: EXACT_REF,
            tolerance: "diagonal γ(3)(1 + 2a² + 2b²), off the diagonal 2γ(2)(|ab| + |sc|), plus \
                        3λ; η allowance 2|η| (the forms s² + x² - y² - z² and that of q/|q| \
                        differ from these by at most that)",
            eval: to_rotation_matrix,
        },
        Function {
            name: "from_rotation_matrix",
            params: &[("m", Mat3)],
            result: Quat,
            formula: "the spec's definition: one component c from r = sqrt(r²) with r² = 4c², \
                      chosen as glam chooses: R₃₃ ≤ 0 and R₂₂ - R₁₁ ≤ 0: x = h r, r² = 1 - R₃₃ - \
                      (R₂₂ - R₁₁), d = R₃₂ - R₂₃; R₃₃ ≤ 0 otherwise: y = h r, r² = 1 - R₃₃ + (R₂₂ - \
                      R₁₁), d = R₁₃ - R₃₁; R₃₃ > 0 and R₁₁ + R₂₂ ≤ 0: z = h r, r² = 1 + R₃₃ - (R₁₁ \
                      + R₂₂), d = R₂₁ - R₁₂; otherwise s = r/2, r² = 1 + R₃₃ + R₁₁ + R₂₂; h = ±½ by \
                      the sign of d (½ at d = 0) and the other components (h/r) times s: d, x: \
                      R₃₂ - R₂₃, y: R₁₃ - R₃₁, z: R₂₁ - R₁₂, and the sums Rᵢⱼ + Rⱼᵢ for the pairs; \
                      s ≥ 0, q ≡ -q as a rotation",
            exact: true,
            reference: "each component ±sqrt of an exact rational (h r = ±sqrt(r²/4), (h/r)e = \
                        ±sqrt(e²/(4r²))), rounded once as for norm: correctly rounded",
            tolerance: "with δ₂ = u(|1 ∓ R₃₃| + |R₂₂ ∓ R₁₁| + r²)/r² (r²'s three roundings), δᵣ \
                        = δ₂/2 + u: the component h r within δᵣ|c|, the others within |cᵢ|(δ₂ + δᵣ \
                        + 3u) + |h/r| u(|Rᵢⱼ| + |Rⱼᵢ|), plus 2λ; η allowance 2 max|m mᵀ - 1| (the \
                        arms of other choices, Shepperd's, differ by that much on a matrix that is \
                        orthogonal only to rounding)",
            eval: from_rotation_matrix,
        },
        Function {
            name: "try_from_rotation_matrix",
            params: &[("m", Mat3)],
            result: OptQuat,
            formula: "None unless every entry of m mᵀ - 1 is within sqrt(ε) of 0 and det m > 0 \
                      (no case lies near either bound); else from_rotation_matrix(m)",
            exact: true,
            reference: "as from_rotation_matrix",
            tolerance: "as from_rotation_matrix; a None is matched exactly",
            eval: try_from_rotation_matrix,
        },
        Function {
            name: "derivative",
            params: &[("q", Quat), ("omega", Vector)],
            result: Quat,
            formula: "½ (0, ω) ⊗ q = ½(-ω·v, sω + ω × v)",
            exact: true,
            reference: EXACT_REF,
            tolerance: "½γ(3) Mᵢ + 4λ, Mᵢ the magnitudes of component i's three products",
            eval: derivative,
        },
        Function {
            name: "omega_matrix",
            params: &[("omega", Vector)],
            result: Mat4,
            formula: "Ω(ω) = [[0, -ωᵀ], [ω, [ω×]]] in math order (derivative = ½Ω(ω)q); in the \
                      file, rows and columns in the file's layout order",
            exact: true,
            reference: CONST_REF,
            tolerance: "0: components moved and negated",
            eval: |_, a| Expect {
                out: Out::M4(omega_m(&vec3(&a[0]))),
                bound: 0.0,
                rounded: false,
            },
        },
        Function {
            name: "angular_velocity",
            params: &[("q", Quat), ("q_dot", Quat)],
            result: Vector,
            formula: "the vector part of 2 q̇ ⊗ q⁻¹ = 2 vec(q̇ ⊗ q*)/|q|², for any nonzero q",
            exact: true,
            reference: EXACT_REF,
            tolerance: "(2γ(4) + 5u) 2Mᵢ/|q|² + 4λ, Mᵢ the magnitudes of component i's four \
                        products of q̇ and q*: q⁻¹ to γ(4) + 5u (as inverse), the product γ(4)",
            eval: angular_velocity,
        },
        Function {
            name: "step",
            params: &[("q", Quat), ("omega", Vector), ("h", Scalar)],
            result: Quat,
            formula: "exp(hω/2) ⊗ q = (cos(x), sinc(x) hω/2) ⊗ q with x = |hω|/2 (hω the exact \
                      product)",
            exact: false,
            reference: HP_REF,
            tolerance: "(17u + 5.5u x + 2γ(3) m)|q| + 4λ with m = min(2, 1.0001x) + 16u \
                        (code/rows/step.rs: the factor within 16u of its value at the computed \
                        half angle, that within 5.5u x of x, the increment's roundings 2γ(3)m and \
                        the last sum u)",
            eval: step,
        },
        Function {
            name: "pow",
            params: &[("q", Quat), ("t", Scalar)],
            result: Quat,
            formula: "|q|^t (cos(tA), v̂ sin(tA)) with A = atan2(|v|, s), v̂ = v/|v|; at v = 0, \
                      s < 0 the x axis (1, 0, 0)",
            exact: false,
            reference: HP_REF,
            tolerance: "P(t)|q|^t + 4λ, P(t) = |t|(6.25 + 3π)u + 16.5u (code/rows/powers.rs: |q| \
                        to 5u, so its power to 5u|t| + 2u, the angle tA to |t|(1.25 + 3π)u, cos \
                        and the vector part 7.5u, the scaled path 16.5u)",
            eval: pow,
        },
        Function {
            name: "exp",
            params: &[("q", Quat)],
            result: Quat,
            formula: "e^s (cos|v|, sinc(|v|) v)",
            exact: false,
            reference: HP_REF,
            tolerance: "(9 + 2.5|v|)u e^s + 4λ (code/rows/powers.rs: e^s to 2u, |v| to 2.5u \
                        moves the angle by 2.5u|v|, cos and the vector part 5u; e^(s/2) twice \
                        where e^s overflows, 2u more)",
            eval: exp,
        },
        Function {
            name: "log",
            params: &[("q", Quat)],
            result: Quat,
            formula: "(ln|q|, A v̂) with A = atan2(|v|, s), v̂ = v/|v|; at v = 0: (ln s, 0) for s > \
                      0, (ln|s|, π, 0, 0) for s < 0 (the x axis), (-∞, 0, 0, 0) for q = 0",
            exact: false,
            reference: HP_REF,
            tolerance: "scalar (3|ln|q|| + 6)u, vector 14u A, plus 4λ (code/rows/powers.rs: ln|q| \
                        to (3|ln|q|| + 6)u on every path; A to 3.1u A (atan2 or the sectors of \
                        `atan2_upper`) and 4.5u A from |v|, the direction and products 6u A)",
            eval: log,
        },
        Function {
            name: "to_rotation_vector",
            params: &[("q", Quat)],
            result: Vector,
            formula: "σ 2 atan2(|v|, |s|) v/|v|, σ the sign of s, at s = 0 that of the first \
                      nonzero of x, y, z; 0 at v = 0, s ≠ 0; NaN for q = 0",
            exact: false,
            reference: HP_REF,
            tolerance: "11u|phi| + 2λ (code/rows/powers.rs: |v| to 2.5u turns the angle by at \
                        most 2.5u of it, atan2 2u, the direction 3.5u, the product u; the scaled \
                        path 2u more)",
            eval: to_rotation_vector,
        },
        Function {
            name: "slerp",
            params: &[("q1", Quat), ("q2", Quat), ("lambda", Scalar)],
            result: Quat,
            formula: "q₁ ⊗ (d/|d|)^λ with d = q₁* ⊗ q₂ = (c, v): q₁ ⊗ (cos(λA), v̂ sin(λA)), A = \
                      atan2(|v|, c); at v = 0 with c < 0 (q₂ = -q₁) the x axis. For unit q₁, q₂ \
                      this is the table's q₁(q₁* q₂)^λ; for others it is what the API documents \
                      (the slerp of the unit ends, scaled by |q₁|)",
            exact: false,
            reference: HP_REF,
            tolerance: "(|λ|(2γ(4) + (2.5 + 2π)u) + 2γ(4)|sin λA|/sin A + 7.5u + 2γ(4))|q₁| + \
                        4λ_T (code/rows/slerp.rs: d to 2γ(4) turns A by that much, the angle \
                        (1.25 + π)u, |v| 1.25u, λA πu, all times |λ|; d's error turns the axis \
                        v̂ by 2γ(4)/sin A, which sin λA multiplies (ill-conditioned where q₂ is \
                        close to -q₁); cos and the vector part 7.5u; the product by q₁ 2γ(4))",
            eval: slerp,
        },
        Function {
            name: "slerp_shortest",
            params: &[("q1", Quat), ("q2", Quat), ("lambda", Scalar)],
            result: Quat,
            formula: "slerp(q₁, σq₂, λ) with σ = -1 where q₁·q₂ < 0 (exactly), else 1",
            exact: false,
            reference: HP_REF,
            tolerance: "the weight form of the API's code, W₁q₁ + W₂σq₂ at θ = acos|q₁·q₂|, \
                        against the arc at the true angle Θ, with δ = γ(4) + 2.5(|η₁| + |η₂|) (the \
                        dot's rounding, and the η allowance) and x = λΘ: for sin²Θ ≥ 64δ, \
                        |λ|δ/sin Θ + δ|sin x cos x|/sin²Θ + δ sin²x/sin Θ + 3u|λ|Θ \
                        (code/rows/slerp.rs, slerp_shortest_rate); closer, (2λ² + |λ|)δ + \
                        |λ(λ² - 1)|δ(Θ + 1)/3 (slerp_shortest_close); plus each point's roundings \
                        (3 + 2|W₁| + 8.5|W₂|)u; all times max(|q₁|, |q₂|), plus 4λ_T",
            eval: slerp_shortest,
        },
        Function {
            name: "integrate",
            params: &[("q0", Quat), ("omega", Vector), ("t", Scalar)],
            result: Quat,
            formula: "exp(tω/2) ⊗ q₀ = (cos(x), sinc(x) tω/2) ⊗ q₀ with x = |tω|/2 (tω the exact \
                      product)",
            exact: false,
            reference: HP_REF,
            tolerance: "(8.5u + 5.5u x + 2γ(4)(1 + 8.5u))|q₀| + 4λ (code/rows/integral.rs: the \
                        factor within 8.5u of unit at the computed angle, the angle within 5.5u x, \
                        the product γ(4) on each side)",
            eval: integrate,
        },
    ]
}

// ---------------------------------------------------------------------------------------------
// Arguments and small helpers

fn quat(a: &Arg) -> Q {
    match a {
        Arg::Q(q) => *q,
        _ => unreachable!("a quaternion argument: {a:?}"),
    }
}

fn vec3(a: &Arg) -> V {
    match a {
        Arg::V(v) => *v,
        _ => unreachable!("a vector argument: {a:?}"),
    }
}

fn scalar(a: &Arg) -> f64 {
    match a {
        Arg::S(x) => *x,
        _ => unreachable!("a scalar argument: {a:?}"),
    }
}

fn mat3(a: &Arg) -> M3 {
    match a {
        Arg::M3(m) => *m,
        _ => unreachable!("a matrix argument: {a:?}"),
    }
}

fn conj(q: &Q) -> Q {
    [q[0], -q[1], -q[2], -q[3]]
}

fn left(q: &Q) -> M4 {
    let [s, x, y, z] = *q;
    [[s, -x, -y, -z], [x, s, -z, y], [y, z, s, -x], [z, -y, x, s]]
}

fn right(q: &Q) -> M4 {
    let [s, x, y, z] = *q;
    [[s, -x, -y, -z], [x, s, z, -y], [y, -z, s, x], [z, y, -x, s]]
}

fn omega_m(w: &V) -> M4 {
    let [a, b, c] = *w;
    [
        [0.0, -a, -b, -c],
        [a, 0.0, -c, b],
        [b, c, 0.0, -a],
        [c, -b, a, 0.0],
    ]
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn r(x: f64) -> R {
    exact::rational(x).unwrap_or_default()
}

fn rs<const N: usize>(v: &[f64; N]) -> [R; N] {
    std::array::from_fn(|i| r(v[i]))
}

fn approx(x: &R) -> f64 {
    exact::round(x, Precision::F64)
}

/// A sum of signed products: its exact value and the sum of the magnitudes of its terms.
struct Terms {
    value: R,
    mass: f64,
}

fn terms(list: &[(f64, &R, &R)]) -> Terms {
    let mut value = R::zero();
    let mut mass = 0.0;
    for (sign, a, b) in list {
        let p = *a * *b;
        mass += approx(&p).abs();
        if *sign < 0.0 {
            value -= p;
        } else {
            value += p;
        }
    }
    Terms { value, mass }
}

/// The Hamilton product's components as sums of four products (math order).
fn hamilton_terms(a: &[R; 4], b: &[R; 4]) -> [Terms; 4] {
    [
        terms(&[
            (1.0, &a[0], &b[0]),
            (-1.0, &a[1], &b[1]),
            (-1.0, &a[2], &b[2]),
            (-1.0, &a[3], &b[3]),
        ]),
        terms(&[
            (1.0, &a[0], &b[1]),
            (1.0, &a[1], &b[0]),
            (1.0, &a[2], &b[3]),
            (-1.0, &a[3], &b[2]),
        ]),
        terms(&[
            (1.0, &a[0], &b[2]),
            (-1.0, &a[1], &b[3]),
            (1.0, &a[2], &b[0]),
            (1.0, &a[3], &b[1]),
        ]),
        terms(&[
            (1.0, &a[0], &b[3]),
            (1.0, &a[1], &b[2]),
            (-1.0, &a[2], &b[1]),
            (1.0, &a[3], &b[0]),
        ]),
    ]
}

fn nan_q() -> Out {
    Out::Q([f64::NAN; 4])
}

/// |q|² exactly.
fn norm2(q: &[R; 4]) -> R {
    q.iter().map(|c| c * c).sum()
}

/// η = |q|² - 1 of a float quaternion (f64 approximation of the exact value).
fn eta(q: &Q) -> f64 {
    let n = norm2(&rs(q)) - R::from_integer(1.into());
    approx(&n)
}

fn norm_f(q: &[f64]) -> f64 {
    let n: R = q.iter().map(|c| r(*c) * r(*c)).sum();
    exact::round_sqrt(&n, Precision::F64)
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

// ---------------------------------------------------------------------------------------------
// Exact references

fn norm(e: &mut Env, a: &[Arg]) -> Expect {
    let q = quat(&a[0]);
    if !finite(&q) {
        let inf = q.iter().any(|x| x.is_infinite());
        let nan = q.iter().any(|x| x.is_nan());
        let out = if nan {
            f64::NAN
        } else if inf {
            f64::INFINITY
        } else {
            0.0
        };
        return Expect {
            out: Out::S(out),
            bound: 0.0,
            rounded: false,
        };
    }
    let n2 = norm2(&rs(&q));
    let n = exact::round_sqrt(&n2, e.p);
    Expect {
        out: Out::S(n),
        bound: 5.0 * e.u() * n + e.lambda(),
        rounded: true,
    }
}

fn norm_squared(e: &mut Env, a: &[Arg]) -> Expect {
    let q = quat(&a[0]);
    let n2 = norm2(&rs(&q));
    Expect {
        out: Out::S(e.round(&n2)),
        bound: e.gamma(4.0) * approx(&n2) + 4.0 * e.lambda(),
        rounded: true,
    }
}

/// Whether the guard of the try_ functions holds: q finite, nonzero, and |q| finite in T.
fn guard(e: &Env, q: &Q) -> bool {
    if !finite(q) {
        return false;
    }
    let n2 = norm2(&rs(q));
    !n2.is_zero() && exact::round_sqrt(&n2, e.p).is_finite()
}

/// The unit quaternion of q, each component correctly rounded; `None` where q is zero or not
/// finite (a finite q whose norm overflows has one).
fn unit_of(e: &Env, q: &Q) -> Option<Expect> {
    if !finite(q) {
        return None;
    }
    let qr = rs(q);
    let n2 = norm2(&qr);
    if n2.is_zero() {
        return None;
    }
    let out: Q = std::array::from_fn(|i| {
        let m = exact::round_sqrt(&(&qr[i] * &qr[i] / &n2), e.p);
        if qr[i].is_negative() {
            -m
        } else {
            m
        }
    });
    let bound = (e.gamma(4.0) / 2.0 + 3.0 * e.u()) * max_abs(&out) + 2.0 * e.lambda();
    Some(Expect {
        out: Out::Q(out),
        bound,
        rounded: true,
    })
}

fn normalize(e: &mut Env, a: &[Arg]) -> Expect {
    let q = quat(&a[0]);
    unit_of(e, &q).unwrap_or_else(|| {
        // qᵢ/|q| in IEEE arithmetic: |q| is NaN where a component is, else ∞ (or 0 for q = 0),
        // so a finite component over ∞ is 0, ∞/∞ and 0/0 are NaN.
        let n = if q.iter().any(|x| x.is_nan()) {
            f64::NAN
        } else if q.iter().any(|x| x.is_infinite()) {
            f64::INFINITY
        } else {
            0.0
        };
        Expect {
            out: Out::Q(q.map(|x| x / n)),
            bound: 0.0,
            rounded: false,
        }
    })
}

fn none() -> Expect {
    Expect {
        out: Out::Nothing,
        bound: 0.0,
        rounded: false,
    }
}

fn try_normalize(e: &mut Env, a: &[Arg]) -> Expect {
    let q = quat(&a[0]);
    if !guard(e, &q) {
        return none();
    }
    unit_of(e, &q).unwrap_or_else(none)
}

fn inverse_of(e: &Env, q: &Q) -> Option<Expect> {
    if !finite(q) {
        return None;
    }
    let qr = rs(q);
    let n2 = norm2(&qr);
    if n2.is_zero() {
        return None;
    }
    let c = conj(q);
    let out: Q = std::array::from_fn(|i| e.round(&(r(c[i]) / &n2)));
    let bound = (e.gamma(4.0) + 5.0 * e.u()) * max_abs(&out) + 2.0 * e.lambda();
    Some(Expect {
        out: Out::Q(out),
        bound,
        rounded: true,
    })
}

fn inverse(e: &mut Env, a: &[Arg]) -> Expect {
    inverse_of(e, &quat(&a[0])).unwrap_or(Expect {
        out: nan_q(),
        bound: 0.0,
        rounded: false,
    })
}

fn try_inverse(e: &mut Env, a: &[Arg]) -> Expect {
    let q = quat(&a[0]);
    // None also where |q| overflows: the guard is on the norm.
    if !guard(e, &q) {
        return none();
    }
    inverse_of(e, &q).unwrap_or_else(none)
}

fn dot(e: &mut Env, a: &[Arg]) -> Expect {
    let (x, y) = (rs(&quat(&a[0])), rs(&quat(&a[1])));
    let t = terms(&[
        (1.0, &x[0], &y[0]),
        (1.0, &x[1], &y[1]),
        (1.0, &x[2], &y[2]),
        (1.0, &x[3], &y[3]),
    ]);
    Expect {
        out: Out::S(e.round(&t.value)),
        bound: e.gamma(4.0) * t.mass + 4.0 * e.lambda(),
        rounded: true,
    }
}

fn mul(e: &mut Env, a: &[Arg]) -> Expect {
    let (x, y) = (rs(&quat(&a[0])), rs(&quat(&a[1])));
    let t = hamilton_terms(&x, &y);
    let out: Q = std::array::from_fn(|i| e.round(&t[i].value));
    let mass = t.iter().fold(0.0f64, |m, c| m.max(c.mass));
    Expect {
        out: Out::Q(out),
        bound: e.gamma(4.0) * mass + 4.0 * e.lambda(),
        rounded: true,
    }
}

fn cross(e: &mut Env, a: &[Arg]) -> Expect {
    let (x, y) = (rs(&quat(&a[0])), rs(&quat(&a[1])));
    let t = hamilton_terms(&x, &y);
    // ½(a b - b* a*) = (0, vector part of a b): b* a* = (a b)*.
    let out: Q = std::array::from_fn(|i| if i == 0 { 0.0 } else { e.round(&t[i].value) });
    let bound = (0..4)
        .map(|i| e.gamma(4.0) * t[i].mass + e.u() * out[i].abs())
        .fold(0.0, f64::max);
    Expect {
        out: Out::Q(out),
        bound: bound + 4.0 * e.lambda(),
        rounded: true,
    }
}

fn rotation(e: &mut Env, a: &[Arg], sign: f64) -> Expect {
    let q = quat(&a[0]);
    let p = vec3(&a[1]);
    let s = r(sign * q[0]);
    let v = [r(q[1]), r(q[2]), r(q[3])];
    let pr = rs(&p);
    let two = R::from_integer(2.into());
    let cr = |a: &[R; 3], b: &[R; 3]| -> [R; 3] {
        [
            &a[1] * &b[2] - &a[2] * &b[1],
            &a[2] * &b[0] - &a[0] * &b[2],
            &a[0] * &b[1] - &a[1] * &b[0],
        ]
    };
    let vp = cr(&v, &pr);
    let vvp = cr(&v, &vp);
    let out: V = std::array::from_fn(|i| e.round(&(&pr[i] + &two * &s * &vp[i] + &two * &vvp[i])));
    let (sa, va) = (q[0].abs(), [q[1].abs(), q[2].abs(), q[3].abs()]);
    let pa = p.map(f64::abs);
    let mut mass = 0.0f64;
    for i in 0..3 {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let m1 = va[j] * pa[k] + va[k] * pa[j];
        let m2 = va[i] * va[j] * pa[j]
            + va[j] * va[j] * pa[i]
            + va[i] * va[k] * pa[k]
            + va[k] * va[k] * pa[i];
        mass = mass.max(pa[i] + 2.0 * sa * m1 + 2.0 * m2);
    }
    let allowance = e.allow(2.0 * eta(&q).abs() * norm_f(&p));
    Expect {
        out: Out::V(out),
        bound: e.gamma(5.0) * mass + allowance + 6.0 * e.lambda(),
        rounded: true,
    }
}

fn to_rotation_matrix(e: &mut Env, a: &[Arg]) -> Expect {
    let q = quat(&a[0]);
    let [s, x, y, z] = rs(&q);
    let one = R::from_integer(1.into());
    let two = R::from_integer(2.into());
    let m = [
        [
            &one - &two * (&y * &y + &z * &z),
            &two * (&x * &y - &s * &z),
            &two * (&x * &z + &s * &y),
        ],
        [
            &two * (&x * &y + &s * &z),
            &one - &two * (&x * &x + &z * &z),
            &two * (&y * &z - &s * &x),
        ],
        [
            &two * (&x * &z - &s * &y),
            &two * (&y * &z + &s * &x),
            &one - &two * (&x * &x + &y * &y),
        ],
    ];
    let out: M3 = std::array::from_fn(|i| std::array::from_fn(|j| e.round(&m[i][j])));
    let [sa, xa, ya, za] = q.map(f64::abs);
    let diag = e.gamma(3.0) * (1.0 + 2.0 * (xa * xa + ya * ya + za * za));
    let off = 2.0
        * e.gamma(2.0)
        * [xa * ya + sa * za, xa * za + sa * ya, ya * za + sa * xa]
            .into_iter()
            .fold(0.0, f64::max);
    let allowance = e.allow(2.0 * eta(&q).abs());
    Expect {
        out: Out::M3(out),
        bound: diag.max(off) + allowance + 3.0 * e.lambda(),
        rounded: true,
    }
}

/// The largest |(m mᵀ - 1)ᵢⱼ|, exactly up to its rounding to f64.
fn orthogonality_defect(m: &M3) -> f64 {
    let mr: [[R; 3]; 3] = std::array::from_fn(|i| rs(&m[i]));
    let mut worst = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let mut d: R = (0..3).map(|k| &mr[i][k] * &mr[j][k]).sum();
            if i == j {
                d -= R::from_integer(1.into());
            }
            worst = worst.max(approx(&d).abs());
        }
    }
    worst
}

/// det m, exactly.
fn det(m: &M3) -> R {
    let a: [[R; 3]; 3] = std::array::from_fn(|i| rs(&m[i]));
    &a[0][0] * (&a[1][1] * &a[2][2] - &a[1][2] * &a[2][1])
        - &a[0][1] * (&a[1][0] * &a[2][2] - &a[1][2] * &a[2][0])
        + &a[0][2] * (&a[1][0] * &a[2][1] - &a[1][1] * &a[2][0])
}

/// One of the three components from_rotation_matrix does not solve for: its index, the sum or
/// difference of entries it is (h/r) times, and the magnitudes of those two entries.
type Other = (usize, R, f64);

fn from_rotation_matrix(e: &mut Env, a: &[Arg]) -> Expect {
    let m = mat3(&a[0]);
    if !m.iter().all(|row| finite(row)) {
        return Expect {
            out: nan_q(),
            bound: 0.0,
            rounded: false,
        };
    }
    let g = |i: usize, j: usize| r(m[i - 1][j - 1]);
    let one = R::from_integer(1.into());
    // (the component solved for, r², d, the pair sums/differences of the other three, the
    // magnitudes of r²'s two partial sums).
    let (c, r2, d, others, partial): (usize, R, R, [Other; 3], f64);
    let mag = |i: usize, j: usize| m[i - 1][j - 1].abs() + m[j - 1][i - 1].abs();
    if g(3, 3) <= R::zero() {
        let dif = g(2, 2) - g(1, 1);
        let omm = &one - g(3, 3);
        if dif <= R::zero() {
            c = 1;
            r2 = &omm - &dif;
            d = g(3, 2) - g(2, 3);
            others = [
                (0, d.clone(), mag(3, 2)),
                (2, g(1, 2) + g(2, 1), mag(1, 2)),
                (3, g(1, 3) + g(3, 1), mag(1, 3)),
            ];
            partial = approx(&omm).abs() + approx(&dif).abs();
        } else {
            c = 2;
            r2 = &omm + &dif;
            d = g(1, 3) - g(3, 1);
            others = [
                (0, d.clone(), mag(1, 3)),
                (1, g(1, 2) + g(2, 1), mag(1, 2)),
                (3, g(2, 3) + g(3, 2), mag(2, 3)),
            ];
            partial = approx(&omm).abs() + approx(&dif).abs();
        }
    } else {
        let sum = g(2, 2) + g(1, 1);
        let opm = &one + g(3, 3);
        if sum <= R::zero() {
            c = 3;
            r2 = &opm - &sum;
            d = g(2, 1) - g(1, 2);
            others = [
                (0, d.clone(), mag(2, 1)),
                (1, g(1, 3) + g(3, 1), mag(1, 3)),
                (2, g(2, 3) + g(3, 2), mag(2, 3)),
            ];
            partial = approx(&opm).abs() + approx(&sum).abs();
        } else {
            c = 0;
            r2 = &opm + &sum;
            d = R::from_integer(1.into());
            others = [
                (1, g(3, 2) - g(2, 3), mag(3, 2)),
                (2, g(1, 3) - g(3, 1), mag(1, 3)),
                (3, g(2, 1) - g(1, 2), mag(2, 1)),
            ];
            partial = approx(&opm).abs() + approx(&sum).abs();
        }
    }
    if !r2.is_positive() {
        return Expect {
            out: nan_q(),
            bound: 0.0,
            rounded: false,
        };
    }
    // h = ±½ by the sign of d (½ at d = 0; in the trace arm h = ½).
    let negative = d.is_negative();
    let four = R::from_integer(4.into());
    let mut out = [0.0; 4];
    let main = exact::round_sqrt(&(&r2 / &four), e.p);
    out[c] = if negative { -main } else { main };
    for (i, x, _) in &others {
        let v = exact::round_sqrt(&(x * x / (&four * &r2)), e.p);
        out[*i] = if x.is_negative() != negative { -v } else { v };
    }
    let u = e.u();
    let r2a = approx(&r2);
    let d2 = u * (partial + r2a) / r2a;
    let dr = d2 / 2.0 + u;
    let k = 0.5 / r2a.sqrt();
    let mut bound = dr * out[c].abs();
    for (i, _, magnitude) in &others {
        bound = bound.max(out[*i].abs() * (d2 + dr + 3.0 * u) + k * u * magnitude);
    }
    let allowance = e.allow(2.0 * orthogonality_defect(&m));
    Expect {
        out: Out::Q(out),
        bound: bound + allowance + 2.0 * e.lambda(),
        rounded: true,
    }
}

fn try_from_rotation_matrix(e: &mut Env, a: &[Arg]) -> Expect {
    let m = mat3(&a[0]);
    let finite_m = m.iter().all(|row| finite(row));
    if !finite_m || orthogonality_defect(&m) > e.p.eps().sqrt() || !det(&m).is_positive() {
        return none();
    }
    from_rotation_matrix(e, a)
}

fn derivative(e: &mut Env, a: &[Arg]) -> Expect {
    let q = rs(&quat(&a[0]));
    let w = rs(&vec3(&a[1]));
    let zero = R::zero();
    let t = hamilton_terms(&[zero, w[0].clone(), w[1].clone(), w[2].clone()], &q);
    let half = R::new(1.into(), 2.into());
    let out: Q = std::array::from_fn(|i| e.round(&(&half * &t[i].value)));
    let mass = t.iter().fold(0.0f64, |m, c| m.max(c.mass));
    Expect {
        out: Out::Q(out),
        bound: 0.5 * e.gamma(3.0) * mass + 4.0 * e.lambda(),
        rounded: true,
    }
}

fn angular_velocity(e: &mut Env, a: &[Arg]) -> Expect {
    let q = quat(&a[0]);
    let qd = rs(&quat(&a[1]));
    let qr = rs(&q);
    let n2 = norm2(&qr);
    if n2.is_zero() {
        return Expect {
            out: Out::V([f64::NAN; 3]),
            bound: 0.0,
            rounded: false,
        };
    }
    let t = hamilton_terms(&qd, &rs(&conj(&q)));
    let two = R::from_integer(2.into());
    let out: V = std::array::from_fn(|i| e.round(&(&two * &t[i + 1].value / &n2)));
    let mass = (1..4).fold(0.0f64, |m, i| m.max(t[i].mass));
    let bound = (2.0 * e.gamma(4.0) + 5.0 * e.u()) * 2.0 * mass / approx(&n2);
    Expect {
        out: Out::V(out),
        bound: bound + 4.0 * e.lambda(),
        rounded: true,
    }
}

// ---------------------------------------------------------------------------------------------
// High-precision references

fn hq(q: &Q) -> [Hp; 4] {
    q.map(Hp::from_f64)
}

fn hv(v: &V) -> [Hp; 3] {
    v.map(Hp::from_f64)
}

fn hdot<const N: usize>(a: &[Hp; N], b: &[Hp; N]) -> Hp {
    a.iter()
        .zip(b)
        .fold(Hp::zero(), |acc, (x, y)| acc.add(&x.mul(y)))
}

fn hamilton(a: &[Hp; 4], b: &[Hp; 4]) -> [Hp; 4] {
    let t = |i: usize, j: usize| a[i].mul(&b[j]);
    [
        t(0, 0).sub(&t(1, 1)).sub(&t(2, 2)).sub(&t(3, 3)),
        t(0, 1).add(&t(1, 0)).add(&t(2, 3)).sub(&t(3, 2)),
        t(0, 2).sub(&t(1, 3)).add(&t(2, 0)).add(&t(3, 1)),
        t(0, 3).add(&t(1, 2)).sub(&t(2, 1)).add(&t(3, 0)),
    ]
}

/// exp(p/2) = (cos x, sinc(x) p/2), x = |p|/2.
fn rotation_factor(c: &mut Ctx, p: &[Hp; 3]) -> [Hp; 4] {
    let half = Hp::from_f64(0.5);
    let x = hdot(p, p).sqrt().mul(&half);
    let k = c.sinc(&x).mul(&half);
    [c.cos(&x), k.mul(&p[0]), k.mul(&p[1]), k.mul(&p[2])]
}

fn round_q(e: &Env, q: &[Hp; 4]) -> Q {
    std::array::from_fn(|i| q[i].round(e.p))
}

fn from_axis_angle(e: &mut Env, a: &[Arg]) -> Expect {
    let axis = vec3(&a[0]);
    let angle = scalar(&a[1]);
    let h = Hp::from_f64(angle).mul(&Hp::from_f64(0.5));
    let sn = e.ctx.sin(&h);
    let cs = e.ctx.cos(&h);
    let ax = hv(&axis);
    let out = round_q(e, &[cs, sn.mul(&ax[0]), sn.mul(&ax[1]), sn.mul(&ax[2])]);
    let u = e.u();
    let bound = (2.0 * u * out[0].abs()).max(3.0 * u * max_abs(&out[1..]));
    Expect {
        out: Out::Q(out),
        bound: bound + 2.0 * e.lambda(),
        rounded: true,
    }
}

fn from_rotation_vector(e: &mut Env, a: &[Arg]) -> Expect {
    let phi = vec3(&a[0]);
    let f = rotation_factor(&mut e.ctx, &hv(&phi));
    let n = norm_f(&phi);
    Expect {
        out: Out::Q(round_q(e, &f)),
        bound: (6.5 + 1.25 * n) * e.u() + 2.0 * e.lambda(),
        rounded: true,
    }
}

/// factor(p) ⊗ q for p = k ω (k, ω as given: the product exact).
fn motion(e: &mut Env, q: &Q, w: &V, k: f64) -> ([Hp; 4], f64) {
    let kh = Hp::from_f64(k);
    let p = hv(w).map(|c| c.mul(&kh));
    let x = hdot(&p, &p).sqrt().approx() / 2.0;
    let f = rotation_factor(&mut e.ctx, &p);
    (hamilton(&f, &hq(q)), x)
}

fn step(e: &mut Env, a: &[Arg]) -> Expect {
    let q = quat(&a[0]);
    let (r, x) = motion(e, &q, &vec3(&a[1]), scalar(&a[2]));
    let u = e.u();
    let m = (1.0001 * x).min(2.0) + 16.0 * u;
    let bound = (17.0 * u + 5.5 * u * x + 2.0 * e.gamma(3.0) * m) * norm_f(&q);
    Expect {
        out: Out::Q(round_q(e, &r)),
        bound: bound + 4.0 * e.lambda(),
        rounded: true,
    }
}

fn integrate(e: &mut Env, a: &[Arg]) -> Expect {
    let q = quat(&a[0]);
    let (r, x) = motion(e, &q, &vec3(&a[1]), scalar(&a[2]));
    let u = e.u();
    let bound = (8.5 * u + 5.5 * u * x + 2.0 * e.gamma(4.0) * (1.0 + 8.5 * u)) * norm_f(&q);
    Expect {
        out: Out::Q(round_q(e, &r)),
        bound: bound + 4.0 * e.lambda(),
        rounded: true,
    }
}

/// (cos(tA), v̂ sin(tA)) for d = (c, v), A = atan2(|v|, c); at v = 0 the x axis where c < 0.
/// Also A and |sin(tA)|/sin A (t at A = 0), the factor by which an error of v, relative to |d|,
/// turns the axis term: sin A = |v|/|d|.
fn unit_power(ctx: &mut Ctx, d: &[Hp; 4], t: &Hp) -> ([Hp; 4], f64, f64) {
    let v = [d[1].clone(), d[2].clone(), d[3].clone()];
    let n = hdot(&v, &v).sqrt();
    let angle = ctx.atan2(&n, &d[0]);
    let ta = t.mul(&angle);
    let (cs, sn) = (ctx.cos(&ta), ctx.sin(&ta));
    let sn_abs = sn.abs();
    let out = if n.is_zero() {
        if d[0].is_negative() {
            [cs, sn, Hp::zero(), Hp::zero()]
        } else {
            [cs, Hp::zero(), Hp::zero(), Hp::zero()]
        }
    } else {
        let k = sn.div(&n);
        [cs, k.mul(&v[0]), k.mul(&v[1]), k.mul(&v[2])]
    };
    let ratio = if n.is_zero() {
        t.approx().abs()
    } else {
        sn_abs.mul(&hdot(d, d).sqrt()).div(&n).approx()
    };
    (out, angle.approx(), ratio)
}

fn pow(e: &mut Env, a: &[Arg]) -> Expect {
    let q = quat(&a[0]);
    let t = scalar(&a[1]);
    let hqq = hq(&q);
    let th = Hp::from_f64(t);
    let (unit, _, _) = unit_power(&mut e.ctx, &hqq, &th);
    let nq = hdot(&hqq, &hqq).sqrt();
    let scale = e.ctx.powf(&nq, &th);
    let out = round_q(e, &unit.map(|c| c.mul(&scale)));
    let u = e.u();
    let p = t.abs() * (6.25 + 3.0 * std::f64::consts::PI) * u + 16.5 * u;
    Expect {
        out: Out::Q(out),
        bound: p * scale.approx() + 4.0 * e.lambda(),
        rounded: true,
    }
}

fn exp(e: &mut Env, a: &[Arg]) -> Expect {
    let q = quat(&a[0]);
    let h = hq(&q);
    let v = [h[1].clone(), h[2].clone(), h[3].clone()];
    let n = hdot(&v, &v).sqrt();
    let es = e.ctx.exp(&h[0]);
    let k = e.ctx.sinc(&n).mul(&es);
    let c = e.ctx.cos(&n).mul(&es);
    let out = round_q(e, &[c, k.mul(&v[0]), k.mul(&v[1]), k.mul(&v[2])]);
    // e^s is |exp(q)|, at most twice the largest component: that where e^s overflows alone.
    let k = (9.0 + 2.5 * n.approx()) * e.u();
    let es = es.approx();
    let bound = if es.is_finite() {
        k * es
    } else {
        (2.0 * k) * max_abs(&out)
    };
    Expect {
        out: Out::Q(out),
        bound: bound + 4.0 * e.lambda(),
        rounded: true,
    }
}

fn log(e: &mut Env, a: &[Arg]) -> Expect {
    let q = quat(&a[0]);
    if q.iter().all(|c| *c == 0.0) {
        return Expect {
            out: Out::Q([f64::NEG_INFINITY, 0.0, 0.0, 0.0]),
            bound: 0.0,
            rounded: false,
        };
    }
    let h = hq(&q);
    let v = [h[1].clone(), h[2].clone(), h[3].clone()];
    let n = hdot(&v, &v).sqrt();
    let angle = e.ctx.atan2(&n, &h[0]);
    let ln = e.ctx.ln(&hdot(&h, &h)).mul(&Hp::from_f64(0.5));
    let vector = if n.is_zero() {
        [angle.clone(), Hp::zero(), Hp::zero()]
    } else {
        let k = angle.div(&n);
        [k.mul(&v[0]), k.mul(&v[1]), k.mul(&v[2])]
    };
    let [v0, v1, v2] = vector;
    let out = round_q(e, &[ln.clone(), v0, v1, v2]);
    let u = e.u();
    let bound = ((3.0 * ln.approx().abs() + 6.0) * u).max(14.0 * u * angle.approx());
    Expect {
        out: Out::Q(out),
        bound: bound + 4.0 * e.lambda(),
        rounded: true,
    }
}

fn to_rotation_vector(e: &mut Env, a: &[Arg]) -> Expect {
    let q = quat(&a[0]);
    let [s, x, y, z] = q;
    let sign = if s != 0.0 {
        s.signum()
    } else if x != 0.0 {
        x.signum()
    } else if y != 0.0 {
        y.signum()
    } else if z < 0.0 {
        -1.0
    } else {
        1.0
    };
    let h = hq(&q);
    let v = [h[1].clone(), h[2].clone(), h[3].clone()];
    let n = hdot(&v, &v).sqrt();
    if n.is_zero() {
        let out = if s == 0.0 { [f64::NAN; 3] } else { [0.0; 3] };
        return Expect {
            out: Out::V(out),
            bound: 0.0,
            rounded: false,
        };
    }
    let angle = e.ctx.atan2(&n, &h[0].abs());
    let k = angle.mul(&Hp::from_f64(2.0 * sign)).div(&n);
    let out: V = std::array::from_fn(|i| k.mul(&v[i]).round(e.p));
    let bound = 11.0 * e.u() * 2.0 * angle.approx();
    Expect {
        out: Out::V(out),
        bound: bound + 2.0 * e.lambda(),
        rounded: true,
    }
}

/// q₁ ⊗ (d/|d|)^λ, d = q₁* q₂, with A and |sin(λA)|/sin A (`unit_power`).
fn arc(e: &mut Env, q1: &Q, q2: &Q, lambda: f64) -> ([Hp; 4], f64, f64) {
    let h1 = hq(q1);
    let d = hamilton(&hq(&conj(q1)), &hq(q2));
    let (p, angle, ratio) = unit_power(&mut e.ctx, &d, &Hp::from_f64(lambda));
    (hamilton(&h1, &p), angle, ratio)
}

fn slerp(e: &mut Env, a: &[Arg]) -> Expect {
    let (q1, q2, l) = (quat(&a[0]), quat(&a[1]), scalar(&a[2]));
    let (out, half, ratio) = arc(e, &q1, &q2, l);
    let u = e.u();
    let g4 = e.gamma(4.0);
    // d's error 2γ(4)|d| moves the axis v̂ by 2γ(4)/sin A, times |sin λA|: with the angle's
    // |λ|2γ(4), at most ratio·2γ(4) + |λ|2γ(4) (ratio → |λ| as A → 0; large only where q₂
    // is close to -q₁, where the axis of the arc is ill-determined by the inputs).
    let rel = l.abs() * (2.0 * g4 + (2.5 + 2.0 * std::f64::consts::PI) * u)
        + ratio * 2.0 * g4
        + 7.5 * u
        + 2.0 * g4;
    let mut bound = rel * norm_f(&q1);
    // The generated slerp takes the weight form of slerp_shortest (without σ, Ŵ₂ by a reciprocal:
    // 1u more) where q₁, q₂ are unit to 16ε and q₁·q₂ is in [-29/32, 63/64]; there (widened by
    // a margin past the roundings of those conditions) the larger of the two bounds.
    let c: f64 = q1.iter().zip(&q2).map(|(a, b)| a * b).sum();
    let e_sum = eta(&q1).abs() + eta(&q2).abs();
    if crate::code::slerp_may_take_weights(c, e_sum, 2.0 * u) {
        bound = bound.max(weight_form_bound(e, &q1, &q2, l, half, 9.5));
    }
    Expect {
        out: Out::Q(round_q(e, &out)),
        bound: bound + 4.0 * e.lambda(),
        rounded: true,
    }
}

/// The tolerance of slerp_shortest's weight form, W₁q₁ + W₂σq₂ with c = |q₁·q₂| rounded,
/// θ = acos(c), W₂ = sin(λθ)/sin θ, W₁ = cos(λθ) - c W₂, against the arc at the true angle Θ
/// between q₁ and σq₂ (code/rows/slerp.rs, `slerp_shortest_rate` and `slerp_shortest_close`).
/// With δ the error of c as cos Θ (the dot's γ(4), and the η allowance 2.5(|η₁| + |η₂|): the
/// dot of unit-to-rounding vectors against the cosine of their angle, and |q₁| - 1):
/// - far pairs (sin²Θ ≥ 64δ): the angle of the point is off by |λ|δ/sin Θ + δ|sin x cos x|/
///   sin²Θ + δ sin²x/sin Θ (x = λΘ) plus acos's and λθ's roundings 3u|λ|Θ;
/// - close pairs: (2λ² + |λ|)δ + |λ(λ² - 1)|δ/3 (Θ + 1), the weights' sensitivity to θ there;
/// - each point's own roundings (3 + 2|W₁| + 8.5|W₂|)u, times max(|q₁|, |q₂|).
fn slerp_shortest(e: &mut Env, a: &[Arg]) -> Expect {
    let (q1, q2, l) = (quat(&a[0]), quat(&a[1]), scalar(&a[2]));
    let d: R = rs(&q1).iter().zip(rs(&q2).iter()).map(|(x, y)| x * y).sum();
    let q2s = if d.is_negative() { q2.map(|c| -c) } else { q2 };
    let (out, half, _) = arc(e, &q1, &q2s, l);
    // Θ, the angle between q₁ and σq₂ as 4-vectors, is the half angle A of d.
    Expect {
        out: Out::Q(round_q(e, &out)),
        bound: weight_form_bound(e, &q1, &q2s, l, half, 8.5) + 4.0 * e.lambda(),
        rounded: true,
    }
}

/// The bound of a weight form against the arc at the angle Θ between q₁ and q₂s (σq₂), the
/// terms listed above [`slerp_shortest`], with `own_w2` the coefficient of |W₂|u in each point's
/// own roundings; times max(|q₁|, |q₂|).
fn weight_form_bound(e: &mut Env, q1: &Q, q2: &Q, l: f64, theta: f64, own_w2: f64) -> f64 {
    let u = e.u();
    let (e1, e2) = if e.unit {
        (eta(q1).abs(), eta(q2).abs())
    } else {
        (0.0, 0.0)
    };
    let delta = e.gamma(4.0) + 2.5 * (e1 + e2);
    // The weights at Θ, in f64 from its approximation (only the tolerance uses them).
    let (st, ct) = (theta.sin(), theta.cos());
    let x = l * theta;
    let (w1, w2) = if st > 1e-300 {
        let w2 = x.sin() / st;
        (x.cos() - ct * w2, w2)
    } else {
        (1.0 - l, l)
    };
    let la = l.abs();
    let angle_error = if st * st >= 64.0 * delta {
        la * delta / st
            + delta * (x.sin() * x.cos()).abs() / (st * st)
            + delta * x.sin() * x.sin() / st
            + 3.0 * u * la * theta
    } else {
        (2.0 * la * la + la) * delta + (l * (l * l - 1.0)).abs() * delta / 3.0 * (theta + 1.0)
    };
    let own = (3.0 + 2.0 * w1.abs() + own_w2 * w2.abs()) * u;
    (angle_error + own) * norm_f(q1).max(norm_f(q2))
}
