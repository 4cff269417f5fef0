// Compiled with `mod generated` (from own_spec.qspec), `type T` and `const LAYOUT` in front.

use generated::*;

fn main() {
    assert_eq!(midpoint([1.0, 2.0, 3.0], [3.0, 2.0, 1.0]), [2.0, 2.0, 2.0]);
    assert_eq!(length([3.0, 4.0, 0.0]), 5.0, "({LAYOUT})");
    assert_eq!(length([0.0, 0.0, 0.0]), 0.0);
    // The definition, sqrt(vᵀ v), overflows here; the generated function is the implementation.
    let big = T::MAX / 4.0;
    assert_eq!(length([big, 0.0, 0.0]), big);
    assert_eq!(distance([big, 0.0, 0.0], [0.0, 0.0, 0.0]), big);
    let tiny = T::MIN_POSITIVE;
    assert_eq!(length([0.0, tiny, 0.0]), tiny);
}
