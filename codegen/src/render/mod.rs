//! Rendering: plans and lane forms as syn's syntax tree, built through [`crate::ast`].

pub mod lanes;
pub use lanes::LaneOps;
pub mod scalar;
