// Compiled with `mod generated` (from branch.qspec), `type T` and `const LAYOUT` in front.

use generated::*;

fn quat(s: T, x: T, y: T, z: T) -> [T; 4] {
    if LAYOUT == "sv" {
        [s, x, y, z]
    } else {
        [x, y, z, s]
    }
}

fn main() {
    assert_eq!(sign(2.5), 1.0);
    assert_eq!(sign(-0.25), -1.0);
    assert_eq!(sign(0.0), 0.0);
    assert_eq!(sign(-0.0), 0.0);
    assert_eq!(sign(T::NAN), 0.0);
    assert_eq!(sign(T::NEG_INFINITY), -1.0);

    assert_eq!(clamp(0.5, 0.0, 1.0), 0.5);
    assert_eq!(clamp(-3.0, 0.0, 1.0), 0.0);
    assert_eq!(clamp(7.0, 0.0, 1.0), 1.0);
    assert_eq!(clamp(1.0, 0.0, 1.0), 1.0);

    // Each arm of the chain.
    let cases = [
        (quat(-0.5, 1.0, 2.0, 3.0), quat(0.5, -1.0, -2.0, -3.0)),
        (quat(0.5, -1.0, 2.0, 3.0), quat(0.5, -1.0, 2.0, 3.0)),
        (quat(0.0, -1.0, 2.0, 3.0), quat(0.0, 1.0, -2.0, -3.0)),
        (quat(0.0, 1.0, -2.0, 3.0), quat(0.0, 1.0, -2.0, 3.0)),
        (quat(0.0, 0.0, -2.0, 3.0), quat(0.0, 0.0, 2.0, -3.0)),
        (quat(0.0, 0.0, 0.0, -3.0), quat(0.0, 0.0, 0.0, 3.0)),
        (quat(0.0, 0.0, 0.0, 3.0), quat(0.0, 0.0, 0.0, 3.0)),
    ];
    for (q, want) in cases {
        assert_eq!(canonical(q), want, "canonical({q:?}) ({LAYOUT})");
    }

    // The series arm at and near 0, the quotient arm elsewhere.
    assert_eq!(sinc(0.0), 1.0);
    let tiny = T::EPSILON.sqrt() / 4.0;
    assert!((sinc(tiny) - 1.0).abs() <= T::EPSILON, "sinc(tiny) = {}", sinc(tiny));
    let half_pi = core::f64::consts::FRAC_PI_2 as T;
    let want = 1.0 / (core::f64::consts::FRAC_PI_4 as T) / 2.0;
    assert!((sinc(half_pi) - want).abs() <= 4.0 * T::EPSILON, "sinc(π/2)");
    assert!(sinc(T::NAN).is_nan());

    // Both arms of the out-of-line branch, each with the Bool both ways.
    let q = quat(0.0, 3.0, 0.0, 4.0);
    assert_eq!(shrink(q, 5.0), quat(0.0, 3.0 / 25.0, 0.0, 4.0 / 25.0));
    assert_eq!(shrink(q, 1.0), quat(0.0, 3.0 / 5.0, 0.0, 4.0 / 5.0));
    let p = quat(0.5, 0.0, -0.5, 0.0);
    assert_eq!(shrink(p, 5.0), quat(-0.5, 0.0, 0.5, 0.0));
    assert_eq!(shrink(p, 1.0), p);
}
