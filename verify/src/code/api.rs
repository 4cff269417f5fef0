//! The generated modules behind one interface: [`Api`], its four implementations, and the
//! layout and range of each module's scalar type.

use std::cell::RefCell;

use quatspec_core::Layout;

use crate::Scalar;

/// A quaternion `[T; 4]` in a module's storage order, held in `f64` (exactly the T value).
pub type Q = [f64; 4];

/// A 3-vector.
pub type V = [f64; 3];

/// A 3x3 matrix, row-major, acting on column vectors.
pub type M3 = [[f64; 3]; 3];

/// A 4x4 matrix, row-major, rows and columns in the layout's storage order.
pub type M4 = [[f64; 4]; 4];

thread_local! {
    /// The functions an implementation left out that were called since [`take_missing`].
    static MISSING: RefCell<Vec<&'static str>> = const { RefCell::new(Vec::new()) };
}

/// What a function an implementation left out returns: NaN in every component, or `None`. The
/// value is never compared: the check that called it is not applicable.
pub trait Absent {
    fn absent() -> Self;
}

impl Absent for f64 {
    fn absent() -> f64 {
        f64::NAN
    }
}

impl<T: Absent, const N: usize> Absent for [T; N] {
    fn absent() -> [T; N] {
        std::array::from_fn(|_| T::absent())
    }
}

impl<A: Absent, B: Absent> Absent for (A, B) {
    fn absent() -> (A, B) {
        (A::absent(), B::absent())
    }
}

impl<A: Absent, B: Absent, C: Absent> Absent for (A, B, C) {
    fn absent() -> (A, B, C) {
        (A::absent(), B::absent(), C::absent())
    }
}

impl<A: Absent, B: Absent, C: Absent, D: Absent> Absent for (A, B, C, D) {
    fn absent() -> (A, B, C, D) {
        (A::absent(), B::absent(), C::absent(), D::absent())
    }
}

impl<T> Absent for Option<T> {
    fn absent() -> Option<T> {
        None
    }
}

/// The body of a function an implementation left out: records its name for the running check.
fn missing<R: Absent>(name: &'static str) -> R {
    MISSING.with(|m| {
        let mut m = m.borrow_mut();
        if !m.contains(&name) {
            m.push(name);
        }
    });
    R::absent()
}

/// The functions left out that were called on this thread since the last call, in the order
/// of their first call; the record is cleared.
pub(crate) fn take_missing() -> Vec<&'static str> {
    MISSING.with(|m| std::mem::take(&mut *m.borrow_mut()))
}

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

/// A quaternion implementation under audit: a generated module, a peer library through an
/// adapter ([`crate::adapters`]), or a user's own type.
///
/// Values pass in `f64` and in the storage order [`Api::LAYOUT`] declares; an adapter converts
/// them to its scalar type, which is exact for the values the checks make (they are rounded to
/// it when they are made), and its results back. A matrix is row-major and acts on column
/// vectors, whatever the implementation's own storage: `m[i][j]` is the entry in row i and
/// column j.
///
/// Every function is optional. Leave out what the implementation does not have (a peer with no
/// `step`, no `omega_matrix`): a check that calls a function left out is reported as
/// [`Status::NotApplicable`](crate::Status::NotApplicable), never as passed, and names the
/// functions it misses. Map each function to the implementation's own function of the same
/// meaning, not to a composition written for the audit: the audit checks the library, not the
/// adapter.
// The default bodies name their parameters for the documentation, and use none of them.
#[allow(unused_variables)]
pub trait Api: 'static {
    /// What the report calls the implementation.
    const NAME: &'static str;
    const SCALAR: Scalar;
    const LAYOUT: Layout;
    /// `T::EPSILON`.
    const EPS: f64 = Self::SCALAR.epsilon();
    /// Rounds an `f64` to the nearest T.
    fn round(x: f64) -> f64 {
        Self::SCALAR.round(x)
    }
    /// (1, 0).
    fn identity() -> Q {
        missing("identity")
    }
    /// The inner product of the four components.
    fn dot(a: Q, b: Q) -> f64 {
        missing("dot")
    }
    /// q* / |q|², for any nonzero q.
    fn inverse(q: Q) -> Q {
        missing("inverse")
    }
    /// The Hamilton product a ⊗ b (i j = k).
    fn mul(a: Q, b: Q) -> Q {
        missing("mul")
    }
    /// L(a) with a ⊗ b = L(a) b, in storage order.
    fn left_matrix(a: Q) -> M4 {
        missing("left_matrix")
    }
    /// R(b) with a ⊗ b = R(b) a, in storage order.
    fn right_matrix(b: Q) -> M4 {
        missing("right_matrix")
    }
    /// q p q* for a unit q.
    fn rotate(q: Q, p: V) -> V {
        missing("rotate")
    }
    /// q* p q for a unit q.
    fn rotate_inverse(q: Q, p: V) -> V {
        missing("rotate_inverse")
    }
    /// q / |q|.
    fn normalize(q: Q) -> Q {
        missing("normalize")
    }
    /// q / |q|, `None` for a zero or non-finite norm.
    fn try_normalize(q: Q) -> Option<Q> {
        missing("try_normalize")
    }
    /// q* / |q|², `None` for a zero or non-finite norm.
    fn try_inverse(q: Q) -> Option<Q> {
        missing("try_inverse")
    }
    /// exp(φ/2): the rotation by |φ| about φ.
    fn from_rotation_vector(phi: V) -> Q {
        missing("from_rotation_vector")
    }
    /// The rotation vector φ of q, |φ| in [0, π], the same for q and −q.
    fn to_rotation_vector(q: Q) -> V {
        missing("to_rotation_vector")
    }
    /// |q|.
    fn norm(q: Q) -> f64 {
        missing("norm")
    }
    /// |q|².
    fn norm_squared(q: Q) -> f64 {
        missing("norm_squared")
    }
    /// (s, −v).
    fn conjugate(q: Q) -> Q {
        missing("conjugate")
    }
    /// (s, −v) for a unit q.
    fn unit_inverse(q: Q) -> Q {
        missing("unit_inverse")
    }
    /// The table's row 5: (0, v₀ × v₁).
    fn cross(a: Q, b: Q) -> Q {
        missing("cross")
    }
    /// (cos(angle/2), axis sin(angle/2)) for a unit axis.
    fn from_axis_angle(axis: V, angle: f64) -> Q {
        missing("from_axis_angle")
    }
    /// The unit quaternion of a rotation matrix, `None` when m is not one.
    fn try_from_rotation_matrix(m: M3) -> Option<Q> {
        missing("try_from_rotation_matrix")
    }
    /// R(q), row-major, acting on column vectors: `m[i][j]` is R_(i+1)(j+1).
    fn to_rotation_matrix(q: Q) -> M3 {
        missing("to_rotation_matrix")
    }
    /// A unit q with R(q) = m.
    fn from_rotation_matrix(m: M3) -> Q {
        missing("from_rotation_matrix")
    }
    /// q̇ = ½ (0, ω) ⊗ q.
    fn derivative(q: Q, omega: V) -> Q {
        missing("derivative")
    }
    /// Ω(ω) with derivative(q, ω) = ½ Ω(ω) q, in storage order.
    fn omega_matrix(omega: V) -> M4 {
        missing("omega_matrix")
    }
    /// The vector part of 2 q̇ q⁻¹.
    fn angular_velocity(q: Q, q_dot: Q) -> V {
        missing("angular_velocity")
    }
    /// (cos(θ/2), ω̂ sin(θ/2)) ⊗ q with θ = h|ω|.
    fn step(q: Q, omega: V, h: f64) -> Q {
        missing("step")
    }
    /// exp(t/2 Ω(ω)) q0 for a constant ω.
    fn integrate(q0: Q, omega: V, t: f64) -> Q {
        missing("integrate")
    }
    /// q^t.
    fn pow(q: Q, t: f64) -> Q {
        missing("pow")
    }
    /// The quaternion exponential.
    fn exp(q: Q) -> Q {
        missing("exp")
    }
    /// The quaternion logarithm.
    fn log(q: Q) -> Q {
        missing("log")
    }
    /// q1 (q1* q2)^λ, along the arc from q1 to q2 on S³.
    fn slerp(q1: Q, q2: Q, lambda: f64) -> Q {
        missing("slerp")
    }
    /// slerp with q2 negated when q1 · q2 < 0.
    fn slerp_shortest(q1: Q, q2: Q, lambda: f64) -> Q {
        missing("slerp_shortest")
    }

    // The functions with Jacobians: the value, then the Jacobian by each parameter named, in
    // the right (local) perturbation of CONVENTIONS.md ("Jacobians"): a quaternion argument q
    // moves to q ⊗ exp(δ/2), a quaternion result y is compared as 2 log(y* ⊗ y'), vectors and
    // scalars in coordinates. A Jacobian is row-major, a row per coordinate of the result; by a
    // scalar it is a vector. They do not depend on the storage order.

    /// mul(a, b) with ∂/∂a and ∂/∂b.
    fn mul_with_jacobians(a: Q, b: Q) -> (Q, M3, M3) {
        missing("mul_with_jacobians")
    }
    /// unit_inverse(q) with ∂/∂q.
    fn unit_inverse_with_jacobian(q: Q) -> (Q, M3) {
        missing("unit_inverse_with_jacobian")
    }
    /// rotate(q, p) with ∂/∂q and ∂/∂p.
    fn rotate_with_jacobians(q: Q, p: V) -> (V, M3, M3) {
        missing("rotate_with_jacobians")
    }
    /// rotate_inverse(q, p) with ∂/∂q and ∂/∂p.
    fn rotate_inverse_with_jacobians(q: Q, p: V) -> (V, M3, M3) {
        missing("rotate_inverse_with_jacobians")
    }
    /// from_rotation_vector(φ) with ∂/∂φ, the right Jacobian J_r(φ).
    fn from_rotation_vector_with_jacobian(phi: V) -> (Q, M3) {
        missing("from_rotation_vector_with_jacobian")
    }
    /// to_rotation_vector(q) with ∂/∂q.
    fn to_rotation_vector_with_jacobian(q: Q) -> (V, M3) {
        missing("to_rotation_vector_with_jacobian")
    }
    /// step(q, ω, h) with ∂/∂q and ∂/∂ω.
    fn step_with_jacobians(q: Q, omega: V, h: f64) -> (Q, M3, M3) {
        missing("step_with_jacobians")
    }
    /// slerp_shortest(q1, q2, λ) with ∂/∂q1, ∂/∂q2 and ∂/∂λ.
    fn slerp_shortest_with_jacobians(q1: Q, q2: Q, lambda: f64) -> (Q, M3, M3, V) {
        missing("slerp_shortest_with_jacobians")
    }
}

macro_rules! api {
    ($name:ident, $t:ident, $scalar:ident, $layout:expr, $l:ident) => {
        #[doc = concat!("The generated module `quatspec::", stringify!($l), "::", stringify!($t), "`.")]
        pub struct $name;
        impl Api for $name {
            const SCALAR: Scalar = Scalar::$scalar;
            const LAYOUT: Layout = $layout;
            const NAME: &'static str = concat!("quatspec::", stringify!($l), "::", stringify!($t));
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
            fn mul_with_jacobians(a: Q, b: Q) -> (Q, M3, M3) {
                let (y, ja, jb) = quatspec::$l::$t::mul_with_jacobians(dn(a), dn(b));
                (up(y), up3x3(ja), up3x3(jb))
            }
            fn unit_inverse_with_jacobian(q: Q) -> (Q, M3) {
                let (y, j) = quatspec::$l::$t::unit_inverse_with_jacobian(dn(q));
                (up(y), up3x3(j))
            }
            fn rotate_with_jacobians(q: Q, p: V) -> (V, M3, M3) {
                let (y, jq, jp) = quatspec::$l::$t::rotate_with_jacobians(dn(q), dn(p));
                (up(y), up3x3(jq), up3x3(jp))
            }
            fn rotate_inverse_with_jacobians(q: Q, p: V) -> (V, M3, M3) {
                let (y, jq, jp) = quatspec::$l::$t::rotate_inverse_with_jacobians(dn(q), dn(p));
                (up(y), up3x3(jq), up3x3(jp))
            }
            fn from_rotation_vector_with_jacobian(phi: V) -> (Q, M3) {
                let (y, j) = quatspec::$l::$t::from_rotation_vector_with_jacobian(dn(phi));
                (up(y), up3x3(j))
            }
            fn to_rotation_vector_with_jacobian(q: Q) -> (V, M3) {
                let (y, j) = quatspec::$l::$t::to_rotation_vector_with_jacobian(dn(q));
                (up(y), up3x3(j))
            }
            fn step_with_jacobians(q: Q, omega: V, h: f64) -> (Q, M3, M3) {
                let (y, jq, jw) =
                    quatspec::$l::$t::step_with_jacobians(dn(q), dn(omega), <$t>::from64(h));
                (up(y), up3x3(jq), up3x3(jw))
            }
            fn slerp_shortest_with_jacobians(q1: Q, q2: Q, lambda: f64) -> (Q, M3, M3, V) {
                let (y, j1, j2, jl) = quatspec::$l::$t::slerp_shortest_with_jacobians(
                    dn(q1),
                    dn(q2),
                    <$t>::from64(lambda),
                );
                (up(y), up3x3(j1), up3x3(j2), up(jl))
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
pub(crate) fn math<A: Api>(q: &Q) -> Q {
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
