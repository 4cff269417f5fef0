//! Tests of the LaTeX rendering, on small specs and on the project's.

use quatspec_core::layout::Layout;
use quatspec_core::model::Spec;
use quatspec_core::parse_spec;

use super::{claims, definition, guard};

fn spec(src: &str) -> Spec {
    match parse_spec("test.qspec", src) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    }
}

fn def(src: &str, name: &str, layout: Layout) -> Vec<String> {
    let s = spec(src);
    let i = s.index_of(name).expect("entry");
    definition(&s, i, layout)
}

const MUL: &str = r#"
    #[row(6)]
    pub fn mul(a: Quat, b: Quat) -> Quat {
        let (s0, v0) = a;
        let (s1, v1) = b;
        (s0 * s1 - dot(v0, v1), s0 * v1 + s1 * v0 + cross(v0, v1))
    }
    #[row(3)]
    pub fn conjugate(q: Quat) -> Quat {
        let (s, v) = q;
        (s, -v)
    }
"#;

#[test]
fn quaternion_columns_follow_the_layout() {
    let sv = def(MUL, "conjugate", Layout::Sv);
    assert_eq!(
        sv,
        [
            "q = \\begin{pmatrix} s \\\\ \\mathbf{v} \\end{pmatrix}",
            "q^* = \\begin{pmatrix} s \\\\ -\\mathbf{v} \\end{pmatrix}",
        ]
    );
    let vs = def(MUL, "conjugate", Layout::Vs);
    assert_eq!(
        vs[1],
        "q^* = \\begin{pmatrix} -\\mathbf{v} \\\\ s \\end{pmatrix}"
    );
}

#[test]
fn hamilton_product_with_subscripts_and_operators() {
    let sv = def(MUL, "mul", Layout::Sv);
    assert_eq!(
        sv[0],
        "a = \\begin{pmatrix} s_0 \\\\ \\mathbf{v}_0 \\end{pmatrix}"
    );
    assert_eq!(
        sv[2],
        "a \\otimes b = \\begin{pmatrix} s_0 s_1 - \\mathbf{v}_0 \\cdot \\mathbf{v}_1 \\\\ \
         s_0 \\mathbf{v}_1 + s_1 \\mathbf{v}_0 + \\mathbf{v}_0 \\times \\mathbf{v}_1 \\end{pmatrix}"
    );
}

#[test]
fn block_matrices_follow_the_layout() {
    let src = r#"
        #[row(10)]
        pub fn omega_matrix(omega: Vec3) -> Mat4 {
            [[0, -transpose(omega)], [omega, skew(omega)]]
        }
    "#;
    let sv = def(src, "omega_matrix", Layout::Sv);
    assert_eq!(
        sv,
        ["\\boldsymbol{\\Omega}(\\boldsymbol{\\omega}) = \\begin{bmatrix} 0 & -\\boldsymbol{\\omega}^\\top \\\\ \
          \\boldsymbol{\\omega} & [\\boldsymbol{\\omega} \\times] \\end{bmatrix}"]
    );
    let vs = def(src, "omega_matrix", Layout::Vs);
    assert_eq!(
        vs,
        ["\\boldsymbol{\\Omega}(\\boldsymbol{\\omega}) = \\begin{bmatrix} [\\boldsymbol{\\omega} \\times] & \
          \\boldsymbol{\\omega} \\\\ -\\boldsymbol{\\omega}^\\top & 0 \\end{bmatrix}"]
    );
}

#[test]
fn identity_matrix_squares_fractions_and_parentheses() {
    let src = r#"
        #[row(8)]
        pub fn to_rotation_matrix(q: Quat) -> Mat3 {
            let (s, v) = q;
            1 + 2 * s * skew(v) + 2 * skew(v) * skew(v)
        }
        #[row(7)]
        pub fn rotate(q: Quat, p: Vec3) -> Vec3 {
            let (s, v) = q;
            p + 2 * s * cross(v, p) + 2 * cross(v, cross(v, p))
        }
        #[row(2)]
        pub fn norm_squared(q: Quat) -> Scalar {
            q.s * q.s + dot(q.v, q.v) / 2 - 0.5
        }
    "#;
    let r = def(src, "to_rotation_matrix", Layout::Sv);
    assert_eq!(
        r[1],
        "\\mathbf{R}(q) = \\mathbf{1} + 2 s [\\mathbf{v} \\times] + 2 [\\mathbf{v} \\times] [\\mathbf{v} \\times]"
    );
    let p = def(src, "rotate", Layout::Sv);
    assert_eq!(
        p[1],
        "\\operatorname{rotate}(q, \\mathbf{p}) = \\mathbf{p} + 2 s (\\mathbf{v} \\times \\mathbf{p}) \
         + 2 (\\mathbf{v} \\times (\\mathbf{v} \\times \\mathbf{p}))"
    );
    let n = def(src, "norm_squared", Layout::Sv);
    assert_eq!(
        n,
        ["\\lVert q \\rVert^2 = s^2 + \\frac{\\mathbf{v} \\cdot \\mathbf{v}}{2} - \\frac{1}{2}"]
    );
}

#[test]
fn names_greek_dots_hats_and_clashes() {
    let src = r#"
        #[row(11)]
        pub fn f(q_dot: Quat, omega: Vec3, theta: Scalar, m: Mat3, x2: Scalar) -> Scalar {
            let (sd, vd) = q_dot;
            sd * theta + dot(vd, omega) + m.r32 + omega.x + x2
        }
        #[row(1)]
        pub fn g(axis: Vec3, angle: Scalar) -> Vec3 {
            axis * sin(angle / 2)
        }
        #[row(1)]
        pub fn h(axis: Vec3, z: Vec3) -> Vec3 {
            axis + z
        }
    "#;
    let f = def(src, "f", Layout::Sv);
    assert_eq!(
        f[0],
        "\\dot{q} = \\begin{pmatrix} \\dot{s} \\\\ \\dot{\\mathbf{v}} \\end{pmatrix}"
    );
    assert_eq!(
        f[1],
        "\\operatorname{f}(\\dot{q}, \\boldsymbol{\\omega}, \\theta, \\mathbf{M}, x_2) = \\dot{s} \\theta + \
         \\dot{\\mathbf{v}} \\cdot \\boldsymbol{\\omega} + \\mathbf{M}_{32} + \\omega_x + x_2"
    );
    let g = def(src, "g", Layout::Sv);
    assert_eq!(
        g,
        ["\\operatorname{g}(\\hat{\\mathbf{z}}, \\theta) = \\hat{\\mathbf{z}} \\sin\\left(\\frac{\\theta}{2}\\right)"]
    );
    // `axis` and `z` would both be ẑ: neither takes the table's name.
    let h = def(src, "h", Layout::Sv);
    assert_eq!(
        h,
        ["\\operatorname{h}(\\mathbf{axis}, \\mathbf{z}) = \\mathbf{axis} + \\mathbf{z}"]
    );
}

#[test]
fn conditionals_lets_claims_and_guards() {
    let src = r#"
        #[row(9)]
        #[checked(try_pick, is_finite(x) && x > 0)]
        #[equals(if q.s < 0 { -q } else { q })]
        pub fn pick(q: Quat, x: Scalar) -> Quat {
            let t = if x > 1 { let r = sqrt(x); r * r } else if x < -1 { 0 } else { x };
            t * q
        }
    "#;
    let s = spec(src);
    let i = s.index_of("pick").expect("entry");
    let d = definition(&s, i, Layout::Sv);
    assert_eq!(
        d[0],
        "t = \\begin{cases} r^2 \\;\\text{with}\\; r = \\sqrt{x} & \\text{if } x > 1 \\\\ \
         0 & \\text{if } x < -1 \\\\ x & \\text{otherwise} \\end{cases}"
    );
    assert_eq!(d[1], "\\operatorname{pick}(q, x) = t q");
    let c = claims(&s, i, Layout::Sv);
    assert_eq!(
        c[0][1],
        "t q = \\begin{cases} -q & \\text{if } s < 0 \\\\ q & \\text{otherwise} \\end{cases}"
    );
    assert_eq!(
        guard(&s, i, Layout::Sv).as_deref(),
        Some("x \\in \\mathbb{R} \\land x > 0")
    );
}

#[test]
fn quaternions_of_components_are_one_column() {
    let src = r#"
        #[row(9)]
        pub fn f(x: Scalar) -> Quat {
            (0.5 / x, [x, 0, 1])
        }
    "#;
    assert_eq!(
        def(src, "f", Layout::Sv),
        ["\\operatorname{f}(x) = \\begin{pmatrix} \\frac{1/2}{x} \\\\ x \\\\ 0 \\\\ 1 \\end{pmatrix}"]
    );
    assert_eq!(
        def(src, "f", Layout::Vs),
        ["\\operatorname{f}(x) = \\begin{pmatrix} x \\\\ 0 \\\\ 1 \\\\ \\frac{1/2}{x} \\end{pmatrix}"]
    );
}

#[test]
fn entry_notations_and_superscripts() {
    let src = r#"
        #[row(6)]
        pub fn mul(a: Quat, b: Quat) -> Quat { a }
        #[row(3)]
        pub fn conjugate(q: Quat) -> Quat { q }
        #[row(3)]
        pub fn inverse(q: Quat) -> Quat { q }
        #[row(2)]
        pub fn norm_squared(q: Quat) -> Scalar { q.s }
        #[row(6)]
        #[equals(mul(mul(a, b), c))]
        fn assoc(a: Quat, b: Quat, c: Quat) -> Quat {
            mul(a, mul(b, c))
        }
        #[row(6)]
        #[equals(conjugate(mul(a, b)))]
        fn conj(a: Quat, b: Quat) -> Quat {
            inverse(conjugate(a)) / norm_squared(b) - a
        }
    "#;
    let s = spec(src);
    let assoc = claims(&s, s.index_of("assoc").expect("entry"), Layout::Sv);
    assert_eq!(
        assoc[0],
        ["a \\otimes (b \\otimes c) = a \\otimes b \\otimes c"]
    );
    let conj = claims(&s, s.index_of("conj").expect("entry"), Layout::Sv);
    assert_eq!(
        conj[0],
        ["\\frac{(a^*)^{-1}}{\\lVert b \\rVert^2} - a = (a \\otimes b)^*"]
    );
}

#[test]
fn the_project_spec_renders_without_pipes() {
    let s = quatspec_core::project_spec().expect("spec");
    for (i, e) in s.entries.iter().enumerate() {
        for layout in Layout::ALL {
            let mut all = definition(&s, i, layout);
            all.extend(claims(&s, i, layout).into_iter().flatten());
            all.extend(guard(&s, i, layout));
            for eq in all {
                assert!(!eq.contains('|'), "{}: {eq}", e.name);
                assert!(!eq.contains('`'), "{}: {eq}", e.name);
                let opens = eq.matches('{').count() - eq.matches("\\{").count();
                let closes = eq.matches('}').count() - eq.matches("\\}").count();
                assert_eq!(opens, closes, "{}: unbalanced braces in {eq}", e.name);
                assert_eq!(
                    eq.matches("\\begin").count(),
                    eq.matches("\\end").count(),
                    "{}: {eq}",
                    e.name
                );
            }
        }
    }
}
