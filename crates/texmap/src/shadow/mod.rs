//! Shadow mapping: light-space matrices, split schemes, focusing and the
//! filtering math shared by the GPU techniques.
//!
//! * [`splits`]: where parallel-split / cascaded maps cut the view frustum
//!   (Zhang et al. 2006).
//! * [`body`]: the focus body, the part of a frustum slice an object fills
//!   (Wimmer et al. 2004).
//! * [`focus`]: the world_to_light / light_to_clip matrices of directional,
//!   split, spot and point-light maps, fitted to what the camera sees.
//! * [`lispsm`]: light-space perspective warps of a directional light's map
//!   (Wimmer et al. 2004).
//! * [`vsm`]: variance and exponential variance shadow map filtering
//!   (Donnelly & Lauritzen 2006; Lauritzen & McCool 2008).

pub mod body;
pub mod focus;
pub mod lispsm;
pub mod moments;
pub mod pass;
pub mod splits;
pub mod technique;
pub mod vsm;

#[cfg(test)]
mod proptests;

pub use focus::{
    directional_world_to_light, focus_directional, focus_split, focus_split_on,
    frustum_corners_world, perspective_light, point_light_faces, uniform_directional,
    view_aligned_world_to_light, LightFrustum,
};
pub use splits::{split_distances, SplitScheme};
pub use technique::{
    MomentPrecision, ShadowBias, ShadowFilter, ShadowSettings, ShadowTechnique, ShadowWarp,
};
pub use vsm::{
    chebyshev_upper_bound, evsm_moments, evsm_visibility, evsm_warp, reduce_light_bleeding,
    DEFAULT_BLEED_REDUCTION, DEFAULT_EVSM_EXPONENTS, DEFAULT_MIN_VARIANCE, HALF_EVSM_EXPONENTS,
};
