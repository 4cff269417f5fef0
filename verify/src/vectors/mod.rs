//! The language-neutral test vectors of the API: so far, the arithmetic of their expected
//! values.
//!
//! - `exact.rs`: correct rounding of exact rationals and of square roots of rationals;
//! - `precise.rs`: the high-precision evaluator (astro-float) of the transcendental references.

pub mod exact;
pub mod precise;

pub use exact::Precision;
