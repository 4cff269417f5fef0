//! The generated modules behind one interface: [`Api`], its four implementations, and the
//! layout and range of each module's scalar type.

use quatspec_core::Layout;

use crate::Scalar;

/// A quaternion `[T; 4]` in a module's storage order, held in `f64` (exactly the T value).
pub type Q = [f64; 4];

/// A 3-vector.
pub type V = [f64; 3];

pub(super) type M3 = [[f64; 3]; 3];

pub(super) type M4 = [[f64; 4]; 4];

/// A float type of the generated code.
trait Float: Copy {
    fn from64(x: f64) -> Self;
    fn to64(self) -> f64;
}

impl Float for f32 {
    fn from64(x: f64) -> f32 {
        x as f32
    }
    fn to64(self) -> f64 {
        self as f64
    }
}

impl Float for f64 {
    fn from64(x: f64) -> f64 {
        x
    }
    fn to64(self) -> f64 {
        self
    }
}

fn dn<T: Float, const N: usize>(v: [f64; N]) -> [T; N] {
    v.map(T::from64)
}

fn up<T: Float, const N: usize>(v: [T; N]) -> [f64; N] {
    v.map(T::to64)
}

fn dn3x3<T: Float>(m: M3) -> [[T; 3]; 3] {
    m.map(dn)
}

fn up3x3<T: Float>(m: [[T; 3]; 3]) -> M3 {
    m.map(up)
}

fn up4x4<T: Float>(m: [[T; 4]; 4]) -> M4 {
    m.map(up)
}

/// One generated module (`sv::f64`, ...), with values passed in `f64` and in storage order.
/// Arguments are converted to T, which is exact for the values the checks make (they are
/// rounded to T when they are made).
pub trait Api: 'static {
    const SCALAR: Scalar;
    const LAYOUT: Layout;
    /// `T::EPSILON`.
    const EPS: f64;
    /// Rounds an `f64` to the nearest T.
    fn round(x: f64) -> f64;
    fn identity() -> Q;
    fn dot(a: Q, b: Q) -> f64;
    fn inverse(q: Q) -> Q;
    fn mul(a: Q, b: Q) -> Q;
    fn left_matrix(a: Q) -> M4;
    fn right_matrix(b: Q) -> M4;
    fn rotate(q: Q, p: V) -> V;
    fn rotate_inverse(q: Q, p: V) -> V;
    fn normalize(q: Q) -> Q;
    fn try_normalize(q: Q) -> Option<Q>;
    fn try_inverse(q: Q) -> Option<Q>;
    fn from_rotation_vector(phi: V) -> Q;
    fn to_rotation_vector(q: Q) -> V;
    fn norm(q: Q) -> f64;
    fn norm_squared(q: Q) -> f64;
    fn conjugate(q: Q) -> Q;
    fn unit_inverse(q: Q) -> Q;
    fn cross(a: Q, b: Q) -> Q;
    fn from_axis_angle(axis: V, angle: f64) -> Q;
    fn try_from_rotation_matrix(m: M3) -> Option<Q>;
    fn to_rotation_matrix(q: Q) -> M3;
    fn from_rotation_matrix(m: M3) -> Q;
    fn derivative(q: Q, omega: V) -> Q;
    fn omega_matrix(omega: V) -> M4;
    fn angular_velocity(q: Q, q_dot: Q) -> V;
    fn step(q: Q, omega: V, h: f64) -> Q;
    fn integrate(q0: Q, omega: V, t: f64) -> Q;
    fn pow(q: Q, t: f64) -> Q;
    fn exp(q: Q) -> Q;
    fn log(q: Q) -> Q;
    fn slerp(q1: Q, q2: Q, lambda: f64) -> Q;
    fn slerp_shortest(q1: Q, q2: Q, lambda: f64) -> Q;
}

macro_rules! api {
    ($name:ident, $t:ident, $scalar:ident, $layout:expr, $l:ident) => {
        #[doc = concat!("The generated module `quatspec::", stringify!($l), "::", stringify!($t), "`.")]
        pub struct $name;
        impl Api for $name {
            const SCALAR: Scalar = Scalar::$scalar;
            const LAYOUT: Layout = $layout;
            const EPS: f64 = <$t>::EPSILON as f64;
            fn round(x: f64) -> f64 {
                <$t as Float>::from64(x).to64()
            }
            fn identity() -> Q {
                up(quatspec::$l::$t::identity())
            }
            fn dot(a: Q, b: Q) -> f64 {
                quatspec::$l::$t::dot(dn(a), dn(b)).to64()
            }
            fn inverse(q: Q) -> Q {
                up(quatspec::$l::$t::inverse(dn(q)))
            }
            fn mul(a: Q, b: Q) -> Q {
                up(quatspec::$l::$t::mul(dn(a), dn(b)))
            }
            fn left_matrix(a: Q) -> M4 {
                up4x4(quatspec::$l::$t::left_matrix(dn(a)))
            }
            fn right_matrix(b: Q) -> M4 {
                up4x4(quatspec::$l::$t::right_matrix(dn(b)))
            }
            fn rotate(q: Q, p: V) -> V {
                up(quatspec::$l::$t::rotate(dn(q), dn(p)))
            }
            fn rotate_inverse(q: Q, p: V) -> V {
                up(quatspec::$l::$t::rotate_inverse(dn(q), dn(p)))
            }
            fn normalize(q: Q) -> Q {
                up(quatspec::$l::$t::normalize(dn(q)))
            }
            fn try_normalize(q: Q) -> Option<Q> {
                quatspec::$l::$t::try_normalize(dn(q)).map(up)
            }
            fn try_inverse(q: Q) -> Option<Q> {
                quatspec::$l::$t::try_inverse(dn(q)).map(up)
            }
            fn from_rotation_vector(phi: V) -> Q {
                up(quatspec::$l::$t::from_rotation_vector(dn(phi)))
            }
            fn to_rotation_vector(q: Q) -> V {
                up(quatspec::$l::$t::to_rotation_vector(dn(q)))
            }
            fn norm(q: Q) -> f64 {
                quatspec::$l::$t::norm(dn(q)).to64()
            }
            fn norm_squared(q: Q) -> f64 {
                quatspec::$l::$t::norm_squared(dn(q)).to64()
            }
            fn conjugate(q: Q) -> Q {
                up(quatspec::$l::$t::conjugate(dn(q)))
            }
            fn unit_inverse(q: Q) -> Q {
                up(quatspec::$l::$t::unit_inverse(dn(q)))
            }
            fn cross(a: Q, b: Q) -> Q {
                up(quatspec::$l::$t::cross(dn(a), dn(b)))
            }
            fn from_axis_angle(axis: V, angle: f64) -> Q {
                up(quatspec::$l::$t::from_axis_angle(
                    dn(axis),
                    <$t>::from64(angle),
                ))
            }
            fn try_from_rotation_matrix(m: M3) -> Option<Q> {
                quatspec::$l::$t::try_from_rotation_matrix(dn3x3(m)).map(up)
            }
            fn to_rotation_matrix(q: Q) -> M3 {
                up3x3(quatspec::$l::$t::to_rotation_matrix(dn(q)))
            }
            fn from_rotation_matrix(m: M3) -> Q {
                up(quatspec::$l::$t::from_rotation_matrix(dn3x3(m)))
            }
            fn derivative(q: Q, omega: V) -> Q {
                up(quatspec::$l::$t::derivative(dn(q), dn(omega)))
            }
            fn omega_matrix(omega: V) -> M4 {
                up4x4(quatspec::$l::$t::omega_matrix(dn(omega)))
            }
            fn angular_velocity(q: Q, q_dot: Q) -> V {
                up(quatspec::$l::$t::angular_velocity(dn(q), dn(q_dot)))
            }
            fn step(q: Q, omega: V, h: f64) -> Q {
                up(quatspec::$l::$t::step(dn(q), dn(omega), <$t>::from64(h)))
            }
            fn integrate(q0: Q, omega: V, t: f64) -> Q {
                up(quatspec::$l::$t::integrate(
                    dn(q0),
                    dn(omega),
                    <$t>::from64(t),
                ))
            }
            fn pow(q: Q, t: f64) -> Q {
                up(quatspec::$l::$t::pow(dn(q), <$t>::from64(t)))
            }
            fn exp(q: Q) -> Q {
                up(quatspec::$l::$t::exp(dn(q)))
            }
            fn log(q: Q) -> Q {
                up(quatspec::$l::$t::log(dn(q)))
            }
            fn slerp(q1: Q, q2: Q, lambda: f64) -> Q {
                up(quatspec::$l::$t::slerp(
                    dn(q1),
                    dn(q2),
                    <$t>::from64(lambda),
                ))
            }
            fn slerp_shortest(q1: Q, q2: Q, lambda: f64) -> Q {
                up(quatspec::$l::$t::slerp_shortest(
                    dn(q1),
                    dn(q2),
                    <$t>::from64(lambda),
                ))
            }
        }
    };
}

api!(SvF64, f64, F64, Layout::Sv, sv);
api!(SvF32, f32, F32, Layout::Sv, sv);
api!(VsF64, f64, F64, Layout::Vs, vs);
api!(VsF32, f32, F32, Layout::Vs, vs);

/// A generated module, by name: the single properties (`code::mul_preserves_norm`, ...) take one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Module {
    SvF64,
    SvF32,
    VsF64,
    VsF32,
}

impl Module {
    pub const ALL: [Module; 4] = [Module::SvF64, Module::SvF32, Module::VsF64, Module::VsF32];
}

/// The quaternion stored in `A`'s layout, given in mathematical order `[s, x, y, z]`, each
/// component rounded to A's scalar type.
pub fn store<A: Api>(m: Q) -> Q {
    let mut q = [0.0; 4];
    for (c, x) in m.iter().enumerate() {
        q[A::LAYOUT.storage_of(c)] = A::round(*x);
    }
    q
}

/// A quaternion given in math order, laid out in A's storage order without rounding.
pub(super) fn store_exact<A: Api>(m: Q) -> Q {
    let mut q = [0.0; 4];
    for (c, x) in m.iter().enumerate() {
        q[A::LAYOUT.storage_of(c)] = *x;
    }
    q
}

/// The mathematical components `[s, x, y, z]` of a quaternion stored in `A`'s layout.
pub(super) fn math<A: Api>(q: &Q) -> Q {
    let l = A::LAYOUT;
    [
        q[l.storage_of(0)],
        q[l.storage_of(1)],
        q[l.storage_of(2)],
        q[l.storage_of(3)],
    ]
}

pub(super) fn round3<A: Api>(v: V) -> V {
    v.map(A::round)
}

pub(super) fn vector_part<A: Api>(q: &Q) -> V {
    let m = math::<A>(q);
    [m[1], m[2], m[3]]
}

/// The quaternion conjugate of one stored in A's layout: its vector components negated.
pub(super) fn conjugate_stored<A: Api>(q: &Q) -> Q {
    let mut c = *q;
    for k in 1..4 {
        let i = A::LAYOUT.storage_of(k);
        c[i] = -c[i];
    }
    c
}

/// T's largest finite number, its least subnormal and its least normal number, as f64.
pub(super) fn t_limits<A: Api>() -> (f64, f64, f64) {
    if A::EPS > 1e-10 {
        (
            f32::MAX as f64,
            f32::from_bits(1) as f64,
            f32::MIN_POSITIVE as f64,
        )
    } else {
        (f64::MAX, f64::from_bits(1), f64::MIN_POSITIVE)
    }
}
