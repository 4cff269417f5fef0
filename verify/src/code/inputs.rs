//! The inputs of the checks: hard cases, stored in a module's layout and rounded to its scalar
//! type, with strategies for random ones ([`super::strategies`]).

use proptest::prelude::*;

use super::api::{round3, store, t_limits, Api, Q, V};
use super::error_model::neg;
use super::runner::Inputs;
use super::strategies::{
    any_step, hard_nonzero, hard_unit, hard_vec, lambda, nonzero_quat, scalar, unit_pair,
    unit_quat, vec3,
};

pub(super) fn pairs<X: Clone, Y: Clone>(xs: &[X], ys: &[Y]) -> Vec<(X, Y)> {
    xs.iter()
        .flat_map(|x| ys.iter().map(move |y| (x.clone(), y.clone())))
        .collect()
}

pub(super) fn triples<X: Clone, Y: Clone, Z: Clone>(
    xs: &[X],
    ys: &[Y],
    zs: &[Z],
) -> Vec<(X, Y, Z)> {
    pairs(&pairs(xs, ys), zs)
        .into_iter()
        .map(|((x, y), z)| (x, y, z))
        .collect()
}

pub(super) fn unit_s<A: Api>() -> Vec<Q> {
    hard_unit().into_iter().map(store::<A>).collect()
}

pub(super) fn nonzero_s<A: Api>() -> Vec<Q> {
    hard_nonzero().into_iter().map(store::<A>).collect()
}

fn vec_s<A: Api>() -> Vec<V> {
    hard_vec().into_iter().map(round3::<A>).collect()
}

pub(super) fn scalars_s<A: Api>(xs: &[f64]) -> Vec<f64> {
    xs.iter().map(|x| A::round(*x)).collect()
}

/// (q, p) inputs for rotations: unit q, p of 10⁻⁶..10⁶ or zero.
pub(super) fn rotation_inputs<A: Api>() -> Inputs<(Q, V)> {
    let random = (unit_quat(), vec3(-6.0, 6.0))
        .prop_map(|(q, p)| (store::<A>(q), round3::<A>(p)))
        .boxed();
    (pairs(&unit_s::<A>(), &vec_s::<A>()), random)
}

/// (q, ω, τ) inputs for step and integrate: any nonzero q, ω of 10⁻¹⁰..10³, τ of any size,
/// so that ω τ ranges from 0 and 10⁻²⁰ to 10⁹.
pub(super) fn motion_inputs<A: Api>() -> Inputs<(Q, V, f64)> {
    let hard = triples(
        &nonzero_s::<A>(),
        &vec_s::<A>(),
        &scalars_s::<A>(&[0.0, 1.0, -2.0, 1e-9, 1e4]),
    );
    let random = (nonzero_quat(3.0), vec3(-10.0, 3.0), any_step())
        .prop_map(|(q, w, h)| (store::<A>(q), round3::<A>(w), A::round(h)))
        .boxed();
    (hard, random)
}

/// (q0, ω, t) inputs whose rotation vector ωt is at most 20 long (the range of
/// from_rotation_vector's reference check): q0 nonzero of 10⁻³..10³, ω along random axes; the
/// hard ω are those of [`vec_s`] up to |ω| = √5, with |t| ≤ 1.5.
pub(super) fn rotation_motion_inputs<A: Api>() -> Inputs<(Q, V, f64)> {
    let hard = triples(
        &nonzero_s::<A>(),
        &vec_s::<A>()[..4],
        &scalars_s::<A>(&[0.0, 1.0, -1.5, 1e-9]),
    );
    let random = (
        nonzero_quat(3.0),
        super::strategies::unit_vec(),
        scalar(-10.0, 10.0, vec![0.0, 1e-9]),
        scalar(-2.0, 2.0, vec![0.0, 1.0]),
    )
        .prop_map(|(q, a, w, t)| (store::<A>(q), round3::<A>(a.map(|x| x * w)), A::round(t)))
        .boxed();
    (hard, random)
}

/// (q0, ω, t) inputs for the finite differences: ω of 10⁻⁸..10^1.5 (w|t| up to ~100, where a
/// difference quotient in f32 still says something), t in [-2, 3).
pub(super) fn fd_inputs<A: Api>() -> Inputs<(Q, V, f64)> {
    let hard = triples(
        &nonzero_s::<A>(),
        &vec_s::<A>()[..4],
        &scalars_s::<A>(&[0.0, 1.0, -2.0, 0.5, 3.0]),
    );
    let random = (
        nonzero_quat(1.0),
        vec3(-8.0, 1.5),
        scalar(-2.0, 3.0, vec![0.0, 1.0, -1.0]),
    )
        .prop_map(|(q, w, t)| (store::<A>(q), round3::<A>(w), A::round(t)))
        .boxed();
    (hard, random)
}

/// (q, ω) inputs for derivative and angular velocity: q nonzero of 10⁻³..10³, ω of
/// 10⁻⁶..10³ or zero.
pub(super) fn velocity_inputs<A: Api>() -> Inputs<(Q, V)> {
    let hard = pairs(&nonzero_s::<A>(), &vec_s::<A>());
    let random = (nonzero_quat(3.0), vec3(-6.0, 3.0))
        .prop_map(|(q, w)| (store::<A>(q), round3::<A>(w)))
        .boxed();
    (hard, random)
}

pub(super) fn unit_one<A: Api>() -> Inputs<(Q,)> {
    let hard = unit_s::<A>().into_iter().map(|q| (q,)).collect();
    let random = unit_quat().prop_map(|q| (store::<A>(q),)).boxed();
    (hard, random)
}

/// Nonzero q of magnitude 10⁻³..10³.
pub(super) fn nonzero_one<A: Api>() -> Inputs<(Q,)> {
    let hard = nonzero_s::<A>().into_iter().map(|q| (q,)).collect();
    let random = nonzero_quat(3.0).prop_map(|q| (store::<A>(q),)).boxed();
    (hard, random)
}

/// The decimal exponent range of [`wide_one`]: 30 for f32 (max 3.4e38), 300 for f64
/// (max 1.8e308), so that |q|, its powers 0 and 1, ln|q| and exp(ln|q|) are all representable,
/// and a component that rounds to a subnormal errs by far less than u|q|.
fn wide_exp10<A: Api>() -> f64 {
    if A::EPS > 1e-10 {
        30.0
    } else {
        300.0
    }
}

/// [`wide_one`]'s inputs and, as hard cases, the ends of T: subnormal components (the least
/// one alone, every component subnormal, and beside a normal one), components at the largest
/// finite number (one, and all four, where |q|² and |q| overflow T).
pub(super) fn ends_one<A: Api>() -> Inputs<(Q,)> {
    let (hard, random) = wide_one::<A>();
    let (max, tiny, _) = t_limits::<A>();
    let mut hard = hard;
    hard.extend(
        [
            [tiny, 0.0, 0.0, 0.0],
            [0.0, -tiny, 0.0, 3.0 * tiny],
            [3.0 * tiny, 4.0 * tiny, 0.0, 4.0 * tiny],
            [tiny, 1e-30, 0.0, 0.0],
            [0.0, 0.0, max, 0.0],
            [max, -max, max, -max],
            [0.5 * max, 0.0, 0.0, -0.5 * max],
        ]
        .map(|q| (store::<A>(q),)),
    );
    (hard, random)
}

/// [`ends_one`] with zero and infinite and NaN components as hard cases too.
pub(super) fn extreme_one<A: Api>() -> Inputs<(Q,)> {
    let (mut hard, random) = ends_one::<A>();
    hard.extend(
        [
            [0.0; 4],
            [f64::INFINITY, 0.0, 0.0, 0.0],
            [1.0, f64::NAN, 0.0, 0.0],
        ]
        .map(|q| (store::<A>(q),)),
    );
    (hard, random)
}

/// Nonzero q of magnitude 10^-wide..10^wide, with the hard cases scaled to both ends.
fn wide_one<A: Api>() -> Inputs<(Q,)> {
    let e = wide_exp10::<A>();
    let hard = hard_nonzero()
        .into_iter()
        .flat_map(|q| [q.map(|x| x * 10f64.powf(e)), q.map(|x| x * 10f64.powf(-e))])
        .map(|q| (store::<A>(q),))
        .collect();
    let random = (unit_quat(), -e..e)
        .prop_map(|(q, k)| (store::<A>(q.map(|x| x * 10f64.powf(k))),))
        .boxed();
    (hard, random)
}

/// Nonzero q whose |q|⁻² T holds: magnitudes 10^-e..10^e with e half of [`wide_exp10`] (less a
/// margin), the hard cases scaled to both ends, and (1, 1, 1, 1) times half the square root of
/// T's least normal number (|q|² is that number: m⁻² overflows, |q|⁻² does not).
pub(super) fn square_range_one<A: Api>() -> Inputs<(Q,)> {
    let e = wide_exp10::<A>() / 2.0 - 3.0;
    let low = 0.5 * t_limits::<A>().2.sqrt();
    let mut hard: Vec<(Q,)> = hard_nonzero()
        .into_iter()
        .flat_map(|q| [q.map(|x| x * 10f64.powf(e)), q.map(|x| x * 10f64.powf(-e))])
        .map(|q| (store::<A>(q),))
        .collect();
    hard.push((store::<A>([low; 4]),));
    let random = (unit_quat(), -e..e)
        .prop_map(|(q, k)| (store::<A>(q.map(|x| x * 10f64.powf(k))),))
        .boxed();
    (hard, random)
}

pub(super) fn general_pair<A: Api>() -> Inputs<(Q, Q)> {
    let hard = pairs(&nonzero_s::<A>(), &nonzero_s::<A>());
    let random = (nonzero_quat(3.0), nonzero_quat(3.0))
        .prop_map(|(a, b)| (store::<A>(a), store::<A>(b)))
        .boxed();
    (hard, random)
}

/// Hard pairs for slerp: every pair of hard unit quaternions, and each with itself negated.
fn unit_pairs_hard<A: Api>() -> Vec<(Q, Q)> {
    let u = unit_s::<A>();
    let mut v = pairs(&u, &u);
    v.extend(u.iter().map(|q| (*q, neg(*q))));
    v
}

/// Pairs of unit quaternions: [`unit_pairs_hard`], then [`unit_pair`].
pub(super) fn unit_pair_inputs<A: Api>() -> Inputs<(Q, Q)> {
    let random = unit_pair()
        .prop_map(|(a, b)| (store::<A>(a), store::<A>(b)))
        .boxed();
    (unit_pairs_hard::<A>(), random)
}

pub(super) fn slerp_inputs<A: Api>() -> Inputs<(Q, Q, f64)> {
    let hard = triples(
        &unit_s::<A>(),
        &unit_s::<A>(),
        &scalars_s::<A>(&[0.0, 1.0, 0.5, -1.0, 2.5]),
    );
    let mut hard = hard;
    hard.extend(
        unit_s::<A>()
            .into_iter()
            .flat_map(|q| [(q, neg(q), 0.5), (q, neg(q), -1.5), (q, q, 3.0)]),
    );
    let random = (unit_pair(), lambda())
        .prop_map(|((a, b), l)| (store::<A>(a), store::<A>(b), A::round(l)))
        .boxed();
    (hard, random)
}

/// Inputs of the constant-rate checks: pairs with two values of λ in [-2, 3), the hard pairs
/// with four fixed ones.
pub(super) fn rate_inputs<A: Api>() -> Inputs<(Q, Q, f64, f64)> {
    let fixed = pairs(
        &unit_pairs_hard::<A>(),
        &[(0.0, 1.0), (0.25, 0.75), (-1.0, 2.0), (0.5, -2.0)],
    )
    .into_iter()
    .map(|((a, b), (l1, l2))| (a, b, l1, l2))
    .collect();
    let random = (
        unit_pair(),
        scalar(-2.0, 3.0, vec![0.0, 1.0]),
        scalar(-2.0, 3.0, vec![0.5, 2.0]),
    )
        .prop_map(|((a, b), l1, l2)| (store::<A>(a), store::<A>(b), A::round(l1), A::round(l2)))
        .boxed();
    (fixed, random)
}

/// (q1, λ) inputs for q2 = ±q1: unit q1 and λ.
pub(super) fn plus_minus_inputs<A: Api>() -> Inputs<(Q, f64)> {
    let hard = pairs(&unit_s::<A>(), &scalars_s::<A>(&[0.0, 1.0, 0.5, -1.0, 3.0]));
    let random = (unit_quat(), lambda())
        .prop_map(|(q, l)| (store::<A>(q), A::round(l)))
        .boxed();
    (hard, random)
}
