//! nalgebra 0.35's `Quaternion` and `UnitQuaternion`, in f32 and f64. Its constructor
//! `Quaternion::new(w, i, j, k)` takes the scalar first, while its storage (`coords`) keeps the
//! scalar last: the arrays here are the storage, the vs layout.
//!
//! Functions of a unit quaternion (`rotate`, the matrix, `slerp_shortest`, ...) take it as
//! `UnitQuaternion::new_unchecked`, as a caller who holds a unit quaternion would; the others
//! take a `Quaternion`. `try_normalize` is `UnitQuaternion::try_new(q, 0)`. nalgebra has no
//! slerp along the long arc, no `try_from_rotation_matrix`, and nothing of rows 10 to 12. Its
//! `slerp` panics ("ambiguous configuration") where `try_slerp` gives `None`; that is a NaN
//! result here, so the case fails rather than the audit.

use nalgebra::{Matrix3, Quaternion, Rotation3, Unit, UnitQuaternion, Vector3, Vector4};
use quatspec_core::report::Scalar;
use quatspec_core::Layout;

use crate::code::{Api, M3, Q, V};

macro_rules! nalgebra_adapter {
    ($name:ident, $t:ty, $scalar:ident, $label:literal) => {
        #[doc = concat!("nalgebra's `UnitQuaternion<", stringify!($t), ">`.")]
        pub struct $name;

        impl $name {
            fn q(q: Q) -> Quaternion<$t> {
                Quaternion::from(Vector4::from(q.map(|x| x as $t)))
            }
            fn unit(q: Q) -> UnitQuaternion<$t> {
                UnitQuaternion::new_unchecked(Self::q(q))
            }
            fn v(v: V) -> Vector3<$t> {
                Vector3::from(v.map(|x| x as $t))
            }
            fn out_q(q: &Quaternion<$t>) -> Q {
                std::array::from_fn(|i| f64::from(q.coords[i]))
            }
            fn out_v(v: &Vector3<$t>) -> V {
                std::array::from_fn(|i| f64::from(v[i]))
            }
        }

        impl Api for $name {
            const NAME: &'static str = $label;
            const SCALAR: Scalar = Scalar::$scalar;
            const LAYOUT: Layout = Layout::Vs;
            fn identity() -> Q {
                Self::out_q(&UnitQuaternion::<$t>::identity())
            }
            fn dot(a: Q, b: Q) -> f64 {
                f64::from(Self::q(a).dot(&Self::q(b)))
            }
            fn try_inverse(q: Q) -> Option<Q> {
                Self::q(q).try_inverse().map(|r| Self::out_q(&r))
            }
            fn mul(a: Q, b: Q) -> Q {
                Self::out_q(&(Self::q(a) * Self::q(b)))
            }
            fn rotate(q: Q, p: V) -> V {
                Self::out_v(&Self::unit(q).transform_vector(&Self::v(p)))
            }
            fn rotate_inverse(q: Q, p: V) -> V {
                Self::out_v(&Self::unit(q).inverse_transform_vector(&Self::v(p)))
            }
            fn normalize(q: Q) -> Q {
                Self::out_q(&Self::q(q).normalize())
            }
            fn try_normalize(q: Q) -> Option<Q> {
                UnitQuaternion::try_new(Self::q(q), 0.0).map(|r| Self::out_q(&r))
            }
            fn from_rotation_vector(phi: V) -> Q {
                Self::out_q(&UnitQuaternion::from_scaled_axis(Self::v(phi)))
            }
            fn to_rotation_vector(q: Q) -> V {
                Self::out_v(&Self::unit(q).scaled_axis())
            }
            fn norm(q: Q) -> f64 {
                f64::from(Self::q(q).norm())
            }
            fn norm_squared(q: Q) -> f64 {
                f64::from(Self::q(q).norm_squared())
            }
            fn conjugate(q: Q) -> Q {
                Self::out_q(&Self::q(q).conjugate())
            }
            fn unit_inverse(q: Q) -> Q {
                Self::out_q(&Self::unit(q).inverse())
            }
            fn from_axis_angle(axis: V, angle: f64) -> Q {
                let axis = Unit::new_unchecked(Self::v(axis));
                Self::out_q(&UnitQuaternion::from_axis_angle(&axis, angle as $t))
            }
            fn to_rotation_matrix(q: Q) -> M3 {
                let m = Self::unit(q).to_rotation_matrix();
                std::array::from_fn(|i| std::array::from_fn(|j| f64::from(m[(i, j)])))
            }
            fn from_rotation_matrix(m: M3) -> Q {
                let m = Matrix3::from_fn(|i, j| m[i][j] as $t);
                let r = Rotation3::from_matrix_unchecked(m);
                Self::out_q(&UnitQuaternion::from_rotation_matrix(&r))
            }
            fn pow(q: Q, t: f64) -> Q {
                Self::out_q(&Self::q(q).powf(t as $t))
            }
            fn exp(q: Q) -> Q {
                Self::out_q(&Self::q(q).exp())
            }
            fn log(q: Q) -> Q {
                Self::out_q(&Self::q(q).ln())
            }
            fn slerp_shortest(q1: Q, q2: Q, lambda: f64) -> Q {
                match Self::unit(q1).try_slerp(&Self::unit(q2), lambda as $t, <$t>::EPSILON) {
                    Some(r) => Self::out_q(&r),
                    None => [f64::NAN; 4],
                }
            }
        }
    };
}

nalgebra_adapter!(NalgebraF32, f32, F32, "nalgebra 0.35 UnitQuaternion<f32>");
nalgebra_adapter!(NalgebraF64, f64, F64, "nalgebra 0.35 UnitQuaternion<f64>");
