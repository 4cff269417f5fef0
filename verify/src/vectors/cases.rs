//! The inputs of the vectors: for each function, its hard cases by regime (identity, tiny
//! angle, near and exact half turn, q₂ = ±q₁, non-unit, subnormal, huge, zero, non-finite)
//! and random ones, each rounded to the file's scalar type.
//!
//! Deterministic: random inputs come from splitmix64 seeded by the function's name and the
//! scalar type (`crate::seed`), never from the time or a hash map's order, and are formed with
//! +, -, ×, / and sqrt only (correctly rounded everywhere), not with the platform's sin or cos.
//! Both layouts of one scalar type get the same cases in the same order.

use super::exact::Precision;
use super::functions::{Arg, Q, V};
use crate::cases::Rng;

/// A case before its expected value: tags, arguments (math order, rounded to T), and whether
/// its quaternion arguments are meant to be unit (so that the η allowance applies).
pub struct Input {
    pub regimes: Vec<&'static str>,
    pub args: Vec<Arg>,
    pub unit: bool,
}

/// Random cases per function.
const RANDOM: usize = 40;

/// π rounded to f64, and its first few multiples are what a user passes for half turns.
const PI: f64 = std::f64::consts::PI;

struct Gen {
    p: Precision,
    rng: Rng,
}

impl Gen {
    fn round(&self, x: f64) -> f64 {
        self.p.round(x)
    }

    fn uniform(&mut self) -> f64 {
        self.rng.uniform()
    }

    /// A direction: uniform in the unit ball (rejection), normalized in f64, not rounded.
    fn direction<const N: usize>(&mut self) -> [f64; N] {
        loop {
            let v: [f64; N] = std::array::from_fn(|_| self.rng.uniform());
            let n2: f64 = v.iter().map(|x| x * x).sum();
            if n2 > 1e-4 && n2 <= 1.0 {
                let n = n2.sqrt();
                return v.map(|x| x / n);
            }
        }
    }

    /// A unit quaternion rounded to T (unit to rounding).
    fn unit_q(&mut self) -> Q {
        let q = self.direction::<4>();
        q.map(|x| self.round(x))
    }

    /// A quaternion of norm about `scale`, rounded to T.
    fn quat(&mut self, scale: f64) -> Q {
        let q = self.direction::<4>();
        q.map(|x| self.round(x * scale))
    }

    fn unit_v(&mut self) -> V {
        let v = self.direction::<3>();
        v.map(|x| self.round(x))
    }

    fn vec(&mut self, scale: f64) -> V {
        let v = self.direction::<3>();
        v.map(|x| self.round(x * scale))
    }

    fn scalar(&mut self, lo: f64, hi: f64) -> f64 {
        let t = (self.uniform() + 1.0) / 2.0;
        self.round(lo + (hi - lo) * t)
    }

    /// A unit quaternion at the half angle `half` (radians) about a random axis, from the
    /// axis and (cos, sin) of the half angle given as (c, s) with c² + s² = 1 (so that no
    /// platform sin or cos is called): rounded to T.
    fn turn(&mut self, c: f64, s: f64) -> Q {
        let a = self.direction::<3>();
        [c, s * a[0], s * a[1], s * a[2]].map(|x| self.round(x))
    }

    /// Sizes for the regimes: (subnormal, tiny whose square underflows, big whose products
    /// stay finite, huge whose square overflows).
    fn sizes(&self) -> (f64, f64, f64, f64) {
        match self.p {
            Precision::F32 => (3e-42, 1e-25, 1e17, 1e25),
            Precision::F64 => (3e-310, 1e-200, 1e150, 1e200),
        }
    }
}

fn q(a: Q) -> Arg {
    Arg::Q(a)
}

fn v(a: V) -> Arg {
    Arg::V(a)
}

fn s(a: f64) -> Arg {
    Arg::S(a)
}

fn case(regimes: &[&'static str], args: Vec<Arg>) -> Input {
    let unit = !regimes.contains(&"non_unit");
    Input {
        regimes: regimes.to_vec(),
        args,
        unit,
    }
}

/// (cos, sin) of small half angles, to first orders, exact enough to be unit after rounding:
/// c = sqrt(1 - s²).
fn cs(s: f64) -> (f64, f64) {
    ((1.0 - s * s).sqrt(), s)
}

/// The inputs of one function.
pub fn inputs(name: &str, p: Precision) -> Vec<Input> {
    let seed = crate::seed::hash(&[b"vectors", name.as_bytes(), precision_name(p).as_bytes()]);
    let mut g = Gen {
        p,
        rng: Rng::new(seed),
    };
    let (sub, tiny, big, huge) = g.sizes();
    let r = |x: f64| p.round(x);
    let mut out = Vec::new();
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    // Unit quaternions of the hard regimes, shared by many functions.
    let ident = [1.0, 0.0, 0.0, 0.0];
    let half_x = [0.0, 1.0, 0.0, 0.0];
    let half_diag = [0.0, r(0.6), 0.0, r(-0.8)];
    let (c_near, s_near) = cs(1.0 - 1e-6);
    let near_half = g.turn(s_near, c_near);
    let (c_tiny, s_tiny) = cs(1e-9);
    let tiny_turn = g.turn(c_tiny, s_tiny);
    let tinier = g.turn(1.0, r(1e-20));
    let hard_units: Vec<(&'static str, Q)> = vec![
        ("identity", ident),
        ("half_turn", half_x),
        ("half_turn", half_diag),
        ("near_half_turn", near_half),
        ("tiny_angle", tiny_turn),
        ("tiny_angle", tinier),
    ];
    match name {
        "identity" => out.push(case(&["identity"], vec![])),
        "from_axis_angle" => {
            let axes = [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, r(0.6), r(-0.8)]];
            let specials: [(&'static str, f64); 9] = [
                ("zero", 0.0),
                ("tiny_angle", 1e-9),
                ("tiny_angle", 1e-30),
                ("half_turn", PI),
                ("half_turn", -PI),
                ("near_half_turn", PI - 1e-6),
                ("random", 2.0 * PI),
                ("huge", 1e6),
                ("subnormal", sub),
            ];
            for axis in axes {
                for (tag, angle) in specials {
                    out.push(case(&[tag], vec![v(axis), s(r(angle))]));
                }
            }
            out.push(case(&["non_unit"], vec![v([r(2.0), 0.0, 0.0]), s(r(1.0))]));
            for _ in 0..RANDOM {
                let axis = g.unit_v();
                let angle = g.scalar(-20.0, 20.0);
                out.push(case(&["random"], vec![v(axis), s(angle)]));
            }
        }
        "from_rotation_vector" => {
            let dir = [r(0.6), 0.0, r(-0.8)];
            let scaled = |k: f64| dir.map(|x| r(x * k));
            let specials: Vec<(&'static str, V)> = vec![
                ("zero", [0.0; 3]),
                ("tiny_angle", scaled(1e-9)),
                ("tiny_angle", scaled(1e-30)),
                ("subnormal", [sub, 0.0, -sub]),
                ("half_turn", [r(PI), 0.0, 0.0]),
                ("near_half_turn", scaled(PI - 1e-6)),
                ("random", [r(2.0), 0.0, 0.0]),
                ("random", scaled(2.0 * PI)),
                ("huge", scaled(1e3)),
                ("huge", [tiny, big, 0.0]),
            ];
            for (tag, phi) in specials {
                out.push(case(&[tag], vec![v(phi)]));
            }
            for _ in 0..RANDOM {
                let k = g.scalar(-7.0, 7.0);
                let phi = g.vec(k);
                out.push(case(&["random"], vec![v(phi)]));
            }
        }
        "norm" | "norm_squared" | "normalize" | "try_normalize" | "inverse" | "try_inverse"
        | "conjugate" | "unit_inverse" => {
            for (tag, u) in &hard_units {
                out.push(case(&[tag], vec![q(*u)]));
            }
            let unit_only = matches!(name, "unit_inverse");
            if !unit_only {
                out.push(case(&["zero"], vec![q([0.0; 4])]));
                out.push(case(
                    &["non_unit", "subnormal"],
                    vec![q([sub, -sub, 0.0, sub])],
                ));
                out.push(case(
                    &["non_unit", "subnormal"],
                    vec![q([0.0, 0.0, sub, 0.0])],
                ));
                let t = g.quat(tiny);
                out.push(case(&["non_unit", "subnormal"], vec![q(t)]));
                let h = g.quat(big);
                out.push(case(&["non_unit", "huge"], vec![q(h)]));
                let h = g.quat(huge);
                out.push(case(&["non_unit", "huge"], vec![q(h)]));
                let m = p.max();
                if name != "norm_squared" {
                    // |q| above the largest finite number: ∞ for norm, None for the try_.
                    out.push(case(&["non_unit", "huge"], vec![q([m, -m, m, m])]));
                    out.push(case(&["non_unit", "huge"], vec![q([m, 0.0, 0.0, 0.0])]));
                }
                for _ in 0..8 {
                    let k = g.scalar(0.01, 100.0);
                    let x = g.quat(k);
                    out.push(case(&["non_unit"], vec![q(x)]));
                }
            }
            if matches!(
                name,
                "norm" | "normalize" | "try_normalize" | "try_inverse" | "inverse"
            ) {
                out.push(case(&["non_finite"], vec![q([nan, 0.0, 1.0, 0.0])]));
                out.push(case(&["non_finite"], vec![q([1.0, inf, 0.0, 0.0])]));
                out.push(case(&["non_finite"], vec![q([0.0, 0.0, -inf, 0.0])]));
            }
            for _ in 0..RANDOM {
                let x = g.unit_q();
                out.push(case(&["random"], vec![q(x)]));
            }
        }
        "dot" | "cross" | "mul" => {
            for (tag, u) in &hard_units {
                let b = g.unit_q();
                out.push(case(&[tag], vec![q(*u), q(b)]));
                out.push(case(&[tag], vec![q(b), q(*u)]));
            }
            let a = g.unit_q();
            out.push(case(&["zero"], vec![q(a), q([0.0; 4])]));
            let b = g.quat(sub * 1e10);
            out.push(case(&["non_unit", "subnormal"], vec![q(a), q(b)]));
            let (t1, t2) = (g.quat(tiny), g.quat(1.0 / tiny.sqrt()));
            out.push(case(&["non_unit", "subnormal"], vec![q(t1), q(t2)]));
            let (h1, h2) = (g.quat(big), g.quat(big));
            out.push(case(&["non_unit", "huge"], vec![q(h1), q(h2)]));
            let m = p.max();
            out.push(case(
                &["non_unit", "huge"],
                vec![q([m, m, 0.0, 0.0]), q([m, 0.0, 0.0, 0.0])],
            ));
            for _ in 0..8 {
                let (k1, k2) = (g.scalar(0.01, 100.0), g.scalar(0.01, 100.0));
                let (x, y) = (g.quat(k1), g.quat(k2));
                out.push(case(&["non_unit"], vec![q(x), q(y)]));
            }
            for _ in 0..RANDOM {
                let (x, y) = (g.unit_q(), g.unit_q());
                out.push(case(&["random"], vec![q(x), q(y)]));
            }
        }
        "left_matrix" | "right_matrix" => {
            for (tag, u) in &hard_units {
                out.push(case(&[tag], vec![q(*u)]));
            }
            out.push(case(&["zero"], vec![q([0.0; 4])]));
            let x = g.quat(3.0);
            out.push(case(&["non_unit"], vec![q(x)]));
            for _ in 0..10 {
                let x = g.unit_q();
                out.push(case(&["random"], vec![q(x)]));
            }
        }
        "omega_matrix" => {
            out.push(case(&["zero"], vec![v([0.0; 3])]));
            let w = g.vec(big);
            out.push(case(&["huge"], vec![v(w)]));
            for _ in 0..10 {
                let k = g.scalar(0.0, 10.0);
                let w = g.vec(k);
                out.push(case(&["random"], vec![v(w)]));
            }
        }
        "rotate" | "rotate_inverse" => {
            for (tag, u) in &hard_units {
                let pt = g.vec(2.0);
                out.push(case(&[tag], vec![q(*u), v(pt)]));
            }
            let a = g.unit_q();
            out.push(case(&["zero"], vec![q(a), v([0.0; 3])]));
            let pt = g.vec(big);
            out.push(case(&["huge"], vec![q(a), v(pt)]));
            let pt = g.vec(sub * 4.0);
            out.push(case(&["subnormal"], vec![q(a), v(pt)]));
            for _ in 0..6 {
                let (k, pt) = (g.scalar(0.5, 2.0), g.vec(1.0));
                let x = g.quat(k);
                out.push(case(&["non_unit"], vec![q(x), v(pt)]));
            }
            for _ in 0..RANDOM {
                let x = g.unit_q();
                let k = g_scale(&mut g);
                let pt = g.vec(k);
                out.push(case(&["random"], vec![q(x), v(pt)]));
            }
        }
        "to_rotation_matrix" => {
            for (tag, u) in &hard_units {
                out.push(case(&[tag], vec![q(*u)]));
            }
            for _ in 0..6 {
                let k = g.scalar(0.5, 2.0);
                let x = g.quat(k);
                out.push(case(&["non_unit"], vec![q(x)]));
            }
            for _ in 0..RANDOM {
                let x = g.unit_q();
                out.push(case(&["random"], vec![q(x)]));
            }
        }
        "from_rotation_matrix" | "try_from_rotation_matrix" => {
            let m = |x: &Q| rotation_matrix(p, x);
            for (tag, u) in &hard_units {
                out.push(case(&[tag], vec![Arg::M3(m(u))]));
            }
            // Exact half turns about each axis, and a half turn's matrix from a near one.
            for axis in 1..4 {
                let mut u = [0.0; 4];
                u[axis] = 1.0;
                out.push(case(&["half_turn"], vec![Arg::M3(m(&u))]));
            }
            for _ in 0..6 {
                let (c, sn) = cs(1e-4 * (g.uniform() + 1.0));
                let u = g.turn(c.min(sn), c.max(sn));
                out.push(case(&["near_half_turn"], vec![Arg::M3(m(&u))]));
            }
            if name == "try_from_rotation_matrix" {
                let a = m(&g.unit_q());
                let twice = a.map(|row| row.map(|x| r(2.0 * x)));
                out.push(case(&["non_unit"], vec![Arg::M3(twice)]));
                let reflect = [a[0], a[1], a[2].map(|x| -x)];
                out.push(case(&["non_unit"], vec![Arg::M3(reflect)]));
                out.push(case(&["zero"], vec![Arg::M3([[0.0; 3]; 3])]));
                let mut broken = a;
                broken[1][2] = nan;
                out.push(case(&["non_finite"], vec![Arg::M3(broken)]));
                broken[1][2] = inf;
                out.push(case(&["non_finite"], vec![Arg::M3(broken)]));
                let mut skewed = a;
                skewed[0][1] = r(skewed[0][1] + 0.01);
                out.push(case(&["non_unit"], vec![Arg::M3(skewed)]));
            }
            for _ in 0..RANDOM {
                let u = g.unit_q();
                out.push(case(&["random"], vec![Arg::M3(m(&u))]));
            }
        }
        "derivative" | "angular_velocity" => {
            for (tag, u) in &hard_units {
                let w = g.vec(3.0);
                let second = if name == "derivative" {
                    v(w)
                } else {
                    q(g.quat(1.5))
                };
                out.push(case(&[tag], vec![q(*u), second]));
            }
            let a = g.unit_q();
            let zero = if name == "derivative" {
                v([0.0; 3])
            } else {
                q([0.0; 4])
            };
            out.push(case(&["zero"], vec![q(a), zero]));
            for _ in 0..6 {
                let k = g.scalar(0.01, 100.0);
                let x = g.quat(k);
                let second = if name == "derivative" {
                    v(g.vec(5.0))
                } else {
                    q(g.quat(5.0))
                };
                out.push(case(&["non_unit"], vec![q(x), second]));
            }
            let second = if name == "derivative" {
                v(g.vec(big))
            } else {
                q(g.quat(big))
            };
            out.push(case(&["huge"], vec![q(a), second]));
            for _ in 0..RANDOM {
                let x = g.unit_q();
                let second = if name == "derivative" {
                    v(g.vec(4.0))
                } else {
                    q(g.quat(2.0))
                };
                out.push(case(&["random"], vec![q(x), second]));
            }
        }
        "step" | "integrate" => {
            let a = g.unit_q();
            let w = g.vec(2.0);
            out.push(case(&["zero"], vec![q(a), v([0.0; 3]), s(r(0.1))]));
            out.push(case(&["zero"], vec![q(a), v(w), s(0.0)]));
            out.push(case(&["identity"], vec![q(ident), v(w), s(r(0.01))]));
            out.push(case(&["tiny_angle"], vec![q(a), v(w), s(r(1e-9))]));
            out.push(case(
                &["tiny_angle"],
                vec![q(a), v(w.map(|x| r(x * 1e-20))), s(1.0)],
            ));
            let axis = [0.0, 0.0, 1.0];
            out.push(case(&["half_turn"], vec![q(a), v(axis), s(r(PI))]));
            out.push(case(
                &["near_half_turn"],
                vec![q(a), v(axis), s(r(PI - 1e-6))],
            ));
            out.push(case(&["random"], vec![q(a), v(w), s(r(1.9))]));
            out.push(case(&["random"], vec![q(a), v(w), s(r(2.1))]));
            out.push(case(&["huge"], vec![q(a), v(w), s(r(500.0))]));
            for _ in 0..4 {
                let k = g.scalar(0.1, 10.0);
                let x = g.quat(k);
                let w = g.vec(1.0);
                out.push(case(&["non_unit"], vec![q(x), v(w), s(r(0.3))]));
            }
            for _ in 0..RANDOM {
                let x = g.unit_q();
                let k = g.scalar(0.0, 5.0);
                let w = g.vec(k);
                let h = g.scalar(-1.0, 1.0);
                out.push(case(&["random"], vec![q(x), v(w), s(h)]));
            }
        }
        "pow" => {
            for (tag, u) in &hard_units {
                let t = g.scalar(-3.0, 3.0);
                out.push(case(&[tag], vec![q(*u), s(t)]));
            }
            let a = g.unit_q();
            out.push(case(&["zero"], vec![q(a), s(0.0)]));
            out.push(case(&["random"], vec![q(a), s(1.0)]));
            out.push(case(
                &["half_turn"],
                vec![q([-1.0, 0.0, 0.0, 0.0]), s(r(0.5))],
            ));
            out.push(case(
                &["half_turn", "non_unit"],
                vec![q([r(-2.0), 0.0, 0.0, 0.0]), s(r(0.5))],
            ));
            let t = g.quat(tiny);
            out.push(case(&["non_unit", "subnormal"], vec![q(t), s(r(0.5))]));
            let h = g.quat(huge);
            out.push(case(&["non_unit", "huge"], vec![q(h), s(r(0.5))]));
            for _ in 0..6 {
                let k = g.scalar(0.2, 5.0);
                let x = g.quat(k);
                let t = g.scalar(-3.0, 3.0);
                out.push(case(&["non_unit"], vec![q(x), s(t)]));
            }
            for _ in 0..RANDOM {
                let x = g.unit_q();
                let t = g.scalar(-3.0, 3.0);
                out.push(case(&["random"], vec![q(x), s(t)]));
            }
        }
        "exp" => {
            out.push(case(&["zero"], vec![q([0.0; 4])]));
            let w = g.vec(1e-9);
            out.push(case(&["tiny_angle"], vec![q([0.0, w[0], w[1], w[2]])]));
            out.push(case(&["half_turn"], vec![q([0.0, r(PI), 0.0, 0.0])]));
            let w = g.vec(1.0);
            out.push(case(&["random"], vec![q([r(2.0), w[0], w[1], w[2]])]));
            let big_s = match p {
                Precision::F32 => 88.9,
                Precision::F64 => 709.9,
            };
            out.push(case(&["huge"], vec![q([r(big_s), r(1.0), 0.0, 0.0])]));
            out.push(case(
                &["subnormal"],
                vec![q([r(-big_s * 1.01), r(0.5), 0.0, 0.0])],
            ));
            out.push(case(&["subnormal"], vec![q([0.0, sub, 0.0, 0.0])]));
            for _ in 0..RANDOM {
                let k = g.scalar_raw(0.0, 4.0);
                let x = g.quat(k);
                out.push(case(&["random"], vec![q(x)]));
            }
        }
        "log" => {
            for (tag, u) in &hard_units {
                out.push(case(&[tag], vec![q(*u)]));
            }
            out.push(case(&["zero"], vec![q([0.0; 4])]));
            out.push(case(&["half_turn"], vec![q([-1.0, 0.0, 0.0, 0.0])]));
            out.push(case(&["non_unit"], vec![q([r(3.0), 0.0, 0.0, 0.0])]));
            let t = g.quat(tiny);
            out.push(case(&["non_unit", "subnormal"], vec![q(t)]));
            out.push(case(
                &["non_unit", "subnormal"],
                vec![q([sub, sub, 0.0, 0.0])],
            ));
            let h = g.quat(huge);
            out.push(case(&["non_unit", "huge"], vec![q(h)]));
            let m = p.max();
            out.push(case(&["non_unit", "huge"], vec![q([m, m, 0.0, 0.0])]));
            for _ in 0..6 {
                let k = g.scalar(0.01, 100.0);
                let x = g.quat(k);
                out.push(case(&["non_unit"], vec![q(x)]));
            }
            for _ in 0..RANDOM {
                let x = g.unit_q();
                out.push(case(&["random"], vec![q(x)]));
            }
        }
        "to_rotation_vector" => {
            for (tag, u) in &hard_units {
                out.push(case(&[tag], vec![q(*u)]));
                out.push(case(&[tag], vec![q(u.map(|c| -c))]));
            }
            out.push(case(&["zero"], vec![q([0.0; 4])]));
            out.push(case(&["half_turn"], vec![q([0.0, 0.0, -1.0, 0.0])]));
            let t = g.quat(tiny);
            out.push(case(&["non_unit", "subnormal"], vec![q(t)]));
            let h = g.quat(huge);
            out.push(case(&["non_unit", "huge"], vec![q(h)]));
            for _ in 0..4 {
                let k = g.scalar(0.1, 10.0);
                let x = g.quat(k);
                out.push(case(&["non_unit"], vec![q(x)]));
            }
            for _ in 0..RANDOM {
                let x = g.unit_q();
                out.push(case(&["random"], vec![q(x)]));
            }
        }
        "slerp" | "slerp_shortest" => {
            let lambdas = [0.0, 0.25, 0.5, 1.0, -0.5, 2.0];
            let a = g.unit_q();
            for l in lambdas {
                out.push(case(&["antiparallel"], vec![q(a), q(a), s(r(l))]));
                out.push(case(
                    &["antiparallel"],
                    vec![q(a), q(a.map(|c| -c)), s(r(l))],
                ));
            }
            out.push(case(
                &["identity"],
                vec![q(ident), q(g.unit_q()), s(r(0.3))],
            ));
            for (c, sn, tag) in [
                (c_tiny, s_tiny, "tiny_angle"),
                (s_near, c_near, "near_half_turn"),
            ] {
                let d = g.turn(c, sn);
                let b = hamilton_f(p, &a, &d);
                out.push(case(&[tag], vec![q(a), q(b), s(r(0.3))]));
                out.push(case(&[tag], vec![q(a), q(b.map(|c| -c)), s(r(0.7))]));
            }
            if name == "slerp" {
                let (x, y) = (g.unit_q(), g.unit_q());
                // |q₁||q₂| well inside the range: where d = q₁* q₂ underflows or overflows
                // entirely (1e-201 or 1e160 each in f64), the generated slerp is NaN.
                let ks = match p {
                    Precision::F32 => [1e-15, 1e15],
                    Precision::F64 => [1e-100, 1e100],
                };
                for k in ks {
                    let (xs, ys) = (x.map(|c| r(c * k)), y.map(|c| r(c * k)));
                    out.push(case(&["non_unit"], vec![q(xs), q(ys), s(r(0.5))]));
                }
            }
            for _ in 0..RANDOM {
                let (x, y) = (g.unit_q(), g.unit_q());
                let l = g.scalar(-0.5, 1.5);
                out.push(case(&["random"], vec![q(x), q(y), s(l)]));
            }
        }
        _ => {}
    }
    out
}

/// A scale for random points: from 1e-3 to 1e3, by a power of ten.
fn g_scale(g: &mut Gen) -> f64 {
    let k = ((g.uniform() + 1.0) * 3.0) as i32 - 3;
    10f64.powi(k)
}

impl Gen {
    /// Uniform in [lo, hi], not rounded (a scale for a later rounding).
    fn scalar_raw(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.uniform() + 1.0) / 2.0
    }
}

/// The Hamilton product in f64, rounded to T (to make nearby inputs; not a reference).
fn hamilton_f(p: Precision, a: &Q, b: &Q) -> Q {
    let r = [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ];
    r.map(|x| p.round(x))
}

/// R(q) of a unit q as an input matrix: each entry of 1 + 2s[v×] + 2[v×]² computed exactly and
/// rounded once to T.
fn rotation_matrix(p: Precision, q: &Q) -> [[f64; 3]; 3] {
    use num_rational::BigRational as R;
    let e = |x: f64| super::exact::rational(x).unwrap_or_default();
    let [s, x, y, z] = q.map(e);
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
    std::array::from_fn(|i| std::array::from_fn(|j| super::exact::round(&m[i][j], p)))
}

/// The file's name of a precision.
pub fn precision_name(p: Precision) -> &'static str {
    match p {
        Precision::F32 => "f32",
        Precision::F64 => "f64",
    }
}
