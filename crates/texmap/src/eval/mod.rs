//! Evaluations that score techniques against ground truth.

pub mod aliasing;
pub mod bench;
pub mod penumbra;
pub mod shadow;
pub mod silhouette;
pub mod stability;
pub mod sun_pick;
pub mod surface;
pub mod tangents;
pub mod timing;
pub mod uv_error;
