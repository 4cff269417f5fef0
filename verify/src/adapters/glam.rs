//! glam 0.34's `Quat` (f32) and `DQuat` (f64): storage `[x, y, z, w]`, the vs layout.
//!
//! glam has no general inverse, no checked functions, no exp, log or power, and nothing of rows
//! 10 to 12; those are left out. Its `inverse` is the conjugate of a unit quaternion (its
//! documentation says so), so it stands for `unit_inverse`. `slerp` takes the shorter arc
//! (`slerp_shortest` here) and `slerp_long` keeps the direction from q1 to q2 (`slerp`).

use quatspec_core::report::Scalar;
use quatspec_core::Layout;

use crate::code::{Api, M3, Q, V};

macro_rules! glam_adapter {
    ($name:ident, $t:ty, $scalar:ident, $quat:ident, $vec3:ident, $mat3:ident, $label:literal) => {
        #[doc = concat!("glam's `", stringify!($quat), "`.")]
        pub struct $name;

        impl $name {
            fn q(q: Q) -> glam::$quat {
                glam::$quat::from_array(q.map(|x| x as $t))
            }
            fn v(v: V) -> glam::$vec3 {
                glam::$vec3::from_array(v.map(|x| x as $t))
            }
            fn out_q(q: glam::$quat) -> Q {
                q.to_array().map(f64::from)
            }
            fn out_v(v: glam::$vec3) -> V {
                v.to_array().map(f64::from)
            }
        }

        impl Api for $name {
            const NAME: &'static str = $label;
            const SCALAR: Scalar = Scalar::$scalar;
            const LAYOUT: Layout = Layout::Vs;
            fn identity() -> Q {
                Self::out_q(glam::$quat::IDENTITY)
            }
            fn dot(a: Q, b: Q) -> f64 {
                f64::from(Self::q(a).dot(Self::q(b)))
            }
            fn mul(a: Q, b: Q) -> Q {
                Self::out_q(Self::q(a) * Self::q(b))
            }
            fn rotate(q: Q, p: V) -> V {
                Self::out_v(Self::q(q) * Self::v(p))
            }
            fn normalize(q: Q) -> Q {
                Self::out_q(Self::q(q).normalize())
            }
            fn from_rotation_vector(phi: V) -> Q {
                Self::out_q(glam::$quat::from_scaled_axis(Self::v(phi)))
            }
            fn to_rotation_vector(q: Q) -> V {
                Self::out_v(Self::q(q).to_scaled_axis())
            }
            fn norm(q: Q) -> f64 {
                f64::from(Self::q(q).length())
            }
            fn norm_squared(q: Q) -> f64 {
                f64::from(Self::q(q).length_squared())
            }
            fn conjugate(q: Q) -> Q {
                Self::out_q(Self::q(q).conjugate())
            }
            fn unit_inverse(q: Q) -> Q {
                Self::out_q(Self::q(q).inverse())
            }
            fn from_axis_angle(axis: V, angle: f64) -> Q {
                Self::out_q(glam::$quat::from_axis_angle(Self::v(axis), angle as $t))
            }
            fn to_rotation_matrix(q: Q) -> M3 {
                // Column-major: column j is the image of e_j, so entry (i, j) is col(j)[i].
                let m = glam::$mat3::from_quat(Self::q(q));
                std::array::from_fn(|i| std::array::from_fn(|j| f64::from(m.col(j)[i])))
            }
            fn from_rotation_matrix(m: M3) -> Q {
                let col = |j: usize| glam::$vec3::new(m[0][j] as $t, m[1][j] as $t, m[2][j] as $t);
                let m = glam::$mat3::from_cols(col(0), col(1), col(2));
                Self::out_q(glam::$quat::from_mat3(&m))
            }
            fn slerp(q1: Q, q2: Q, lambda: f64) -> Q {
                Self::out_q(Self::q(q1).slerp_long(Self::q(q2), lambda as $t))
            }
            fn slerp_shortest(q1: Q, q2: Q, lambda: f64) -> Q {
                Self::out_q(Self::q(q1).slerp(Self::q(q2), lambda as $t))
            }
        }
    };
}

glam_adapter!(GlamF32, f32, F32, Quat, Vec3, Mat3, "glam 0.34 Quat");
glam_adapter!(GlamF64, f64, F64, DQuat, DVec3, DMat3, "glam 0.34 DQuat");
