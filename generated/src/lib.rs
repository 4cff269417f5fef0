//! quatspec: quaternion functions generated from an audited spec.
//!
//! Every function here is generated at build time from `core/spec/quaternions.qspec`, a
//! transcription of the quaternion table, for two storage layouts and two scalar types:
//!
//! | module | storage of a quaternion `[T; 4]` |
//! |---|---|
//! | [`sv::f64`], [`sv::f32`] | scalar-vector `[s, x, y, z]` |
//! | [`vs::f64`], [`vs::f32`] | vector-scalar `[x, y, z, s]` |
//!
//! Both layouts compute the same mathematics: the Hamilton product (`i j = k`), active rotation
//! `p' = q p q*`, `q̇ = ½ (0, ω) ⊗ q` with ω in the fixed frame, row-major 3x3 matrices acting on
//! column vectors. Each function's documentation gives its table row, its formula as written in
//! the spec, the layout's index map and its operation count.
//!
//! Features: `std` (default) takes float functions from the standard library; without it,
//! `libm` provides them and the crate is `#![no_std]`. One exception in either case: the `f32`
//! arc cosine is an inline kernel of the generator, evaluated in `f64` (within 0.5 + 2^-7 ulp
//! on every `f32`; `codegen/src/kernels_f32.rs`).

#![cfg_attr(not(feature = "std"), no_std)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("quatspec needs the feature `std` (default) or `libm` for its float functions");

/// Scalar-vector layout: a quaternion is `[s, x, y, z]`.
pub mod sv {
    /// Scalar-vector layout in `f64`.
    pub mod f64 {
        include!(concat!(env!("OUT_DIR"), "/sv_f64.rs"));
    }
    /// Scalar-vector layout in `f32`.
    pub mod f32 {
        include!(concat!(env!("OUT_DIR"), "/sv_f32.rs"));
    }
}

/// Vector-scalar layout: a quaternion is `[x, y, z, s]`.
pub mod vs {
    /// Vector-scalar layout in `f64`.
    pub mod f64 {
        include!(concat!(env!("OUT_DIR"), "/vs_f64.rs"));
    }
    /// Vector-scalar layout in `f32`.
    pub mod f32 {
        include!(concat!(env!("OUT_DIR"), "/vs_f32.rs"));
    }
}
