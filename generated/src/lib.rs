// The crate-level doc is generated from the spec's model by the build script
// (`quatspec_codegen::docs::crate_doc`): its list of functions by table row and its conventions
// are those of the code it documents.
#![doc = include_str!(concat!(env!("OUT_DIR"), "/crate_doc.md"))]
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
