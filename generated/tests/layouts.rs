//! `sv` and `vs` are one function up to the storage permutation: the same inputs, permuted, give
//! the same outputs, permuted, bit for bit (both come from one expansion of one spec entry).

use quatspec::sv;

/// sv `[s, x, y, z]` -> vs `[x, y, z, s]`.
fn to_vs<T: Copy>(q: [T; 4]) -> [T; 4] {
    [q[1], q[2], q[3], q[0]]
}

/// A 4x4 matrix in sv order -> the same matrix in vs order.
fn m4_to_vs<T: Copy>(m: [[T; 4]; 4]) -> [[T; 4]; 4] {
    let p = [1, 2, 3, 0];
    let mut out = m;
    for i in 0..4 {
        for j in 0..4 {
            out[i][j] = m[p[i]][p[j]];
        }
    }
    out
}

mod common;
use common::Rng;

impl Rng {
    fn v(&mut self) -> [f64; 3] {
        [self.symmetric(), self.symmetric(), self.symmetric()]
    }
    fn q(&mut self) -> [f64; 4] {
        [
            self.symmetric(),
            self.symmetric(),
            self.symmetric(),
            self.symmetric(),
        ]
    }
    fn unit_quat(&mut self) -> [f64; 4] {
        sv::f64::normalize(self.q())
    }
}

fn bits64(x: &[f64]) -> Vec<u64> {
    x.iter()
        .map(|v| if v.is_nan() { u64::MAX } else { v.to_bits() })
        .collect()
}

fn bits32(x: &[f32]) -> Vec<u32> {
    x.iter()
        .map(|v| if v.is_nan() { u32::MAX } else { v.to_bits() })
        .collect()
}

fn flat4<T: Copy>(m: [[T; 4]; 4]) -> Vec<T> {
    m.iter().flatten().copied().collect()
}

fn flat3<T: Copy>(m: [[T; 3]; 3]) -> Vec<T> {
    m.iter().flatten().copied().collect()
}

macro_rules! same {
    ($bits:ident, $a:expr, $b:expr, $what:expr) => {
        assert_eq!(
            $bits(&$a),
            $bits(&$b),
            "{} differs between sv and vs",
            $what
        )
    };
}

/// Runs every API function on one set of sv inputs and the permuted vs inputs.
macro_rules! compare_layouts {
    ($t:ident, $bits:ident, $seed:expr) => {{
        use quatspec::{sv::$t as s, vs::$t as v};
        let mut r = Rng($seed);
        for case in 0..2000 {
            let (a, b) = if case % 2 == 0 {
                (r.unit_quat(), r.unit_quat())
            } else {
                (r.q(), r.q())
            };
            let (a, b) = (a.map(|x| x as $t), b.map(|x| x as $t));
            let (p, w) = (r.v().map(|x| x as $t), r.v().map(|x| x as $t));
            let (h, t) = ((r.symmetric() * 3.0) as $t, (r.symmetric() * 2.0) as $t);
            let (va, vb) = (to_vs(a), to_vs(b));
            let m = s::to_rotation_matrix(r.unit_quat().map(|x| x as $t));
            same!($bits, to_vs(s::mul(a, b)), v::mul(va, vb), "mul");
            same!($bits, to_vs(s::cross(a, b)), v::cross(va, vb), "cross");
            same!($bits, [s::dot(a, b)], [v::dot(va, vb)], "dot");
            same!($bits, [s::norm(a)], [v::norm(va)], "norm");
            same!(
                $bits,
                [s::norm_squared(a)],
                [v::norm_squared(va)],
                "norm_squared"
            );
            same!($bits, to_vs(s::normalize(a)), v::normalize(va), "normalize");
            same!($bits, to_vs(s::conjugate(a)), v::conjugate(va), "conjugate");
            same!($bits, to_vs(s::inverse(a)), v::inverse(va), "inverse");
            same!(
                $bits,
                to_vs(s::unit_inverse(a)),
                v::unit_inverse(va),
                "unit_inverse"
            );
            same!(
                $bits,
                flat4(m4_to_vs(s::left_matrix(a))),
                flat4(v::left_matrix(va)),
                "left_matrix"
            );
            same!(
                $bits,
                flat4(m4_to_vs(s::right_matrix(a))),
                flat4(v::right_matrix(va)),
                "right_matrix"
            );
            same!(
                $bits,
                flat4(m4_to_vs(s::omega_matrix(w))),
                flat4(v::omega_matrix(w)),
                "omega_matrix"
            );
            same!($bits, s::rotate(a, p), v::rotate(va, p), "rotate");
            same!(
                $bits,
                s::rotate_inverse(a, p),
                v::rotate_inverse(va, p),
                "rotate_inverse"
            );
            same!(
                $bits,
                flat3(s::to_rotation_matrix(a)),
                flat3(v::to_rotation_matrix(va)),
                "to_rotation_matrix"
            );
            same!(
                $bits,
                to_vs(s::from_rotation_matrix(m)),
                v::from_rotation_matrix(m),
                "from_rotation_matrix"
            );
            same!(
                $bits,
                to_vs(s::derivative(a, w)),
                v::derivative(va, w),
                "derivative"
            );
            same!(
                $bits,
                s::angular_velocity(a, b),
                v::angular_velocity(va, vb),
                "angular_velocity"
            );
            same!($bits, to_vs(s::step(a, w, h)), v::step(va, w, h), "step");
            same!(
                $bits,
                to_vs(s::integrate(a, w, h)),
                v::integrate(va, w, h),
                "integrate"
            );
            same!($bits, to_vs(s::pow(a, t)), v::pow(va, t), "pow");
            same!($bits, to_vs(s::exp(a)), v::exp(va), "exp");
            same!($bits, to_vs(s::log(a)), v::log(va), "log");
            same!(
                $bits,
                s::to_rotation_vector(a),
                v::to_rotation_vector(va),
                "to_rotation_vector"
            );
            same!(
                $bits,
                to_vs(s::from_rotation_vector(p)),
                v::from_rotation_vector(p),
                "from_rotation_vector"
            );
            same!(
                $bits,
                to_vs(s::from_axis_angle(p, h)),
                v::from_axis_angle(p, h),
                "from_axis_angle"
            );
            same!(
                $bits,
                to_vs(s::slerp(a, b, t)),
                v::slerp(va, vb, t),
                "slerp"
            );
            same!(
                $bits,
                to_vs(s::slerp_shortest(a, b, t)),
                v::slerp_shortest(va, vb, t),
                "slerp_shortest"
            );
            assert_eq!(s::try_normalize(a).map(to_vs), v::try_normalize(va));
            assert_eq!(s::try_inverse(a).map(to_vs), v::try_inverse(va));
            assert_eq!(
                s::try_from_rotation_matrix(m).map(to_vs),
                v::try_from_rotation_matrix(m)
            );
        }
    }};
}

#[test]
fn layouts_agree_bit_for_bit_f64() {
    compare_layouts!(f64, bits64, 1);
}

#[test]
fn layouts_agree_bit_for_bit_f32() {
    compare_layouts!(f32, bits32, 2);
}
