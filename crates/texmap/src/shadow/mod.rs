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
pub mod descriptor;
pub mod focus;
pub mod lispsm;
pub mod moments;
mod param_values;
pub mod pass;
pub mod psm;
pub mod splits;
pub mod technique;
pub mod vsm;

/// What the forward shader's shadow lookup is compiled for: its filter
/// (one of [`modes`]) and whether splits fade into each other. Both are
/// shader defs (`SHADOW_MODE`, `SPLIT_BLEND`), not uniforms, because
/// lavapipe runs both sides of a branch even when its condition is the same
/// for every pixel: a runtime switch made every frame pay for all four
/// filters and the second split's lookup (about 15 ms of pom's 165 ms main
/// pass on `examples/scenes/parallax-demo.toml` at 1280×720).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ShadowLookup {
    pub mode: u32,
    pub split_blend: bool,
}

impl ShadowLookup {
    /// The lookup a frame needs: no shadows without settings or a light.
    pub fn for_frame(settings: Option<&ShadowSettings>, has_light: bool) -> Self {
        match settings {
            Some(s) if has_light => ShadowLookup {
                mode: s.technique.filter.lookup_mode(),
                split_blend: s.split_blend > 0.0,
            },
            _ => ShadowLookup::default(),
        }
    }

    /// Every lookup a frame can need.
    pub fn all() -> Vec<ShadowLookup> {
        let mut all = vec![ShadowLookup::default()];
        for mode in [modes::HARD, modes::PCF, modes::VSM, modes::EVSM] {
            for split_blend in [false, true] {
                all.push(ShadowLookup { mode, split_blend });
            }
        }
        all
    }

    /// Its shader defs (`NAME` or `NAME=VALUE`, see [`crate::shader::compose`]).
    pub fn defs(&self) -> Vec<String> {
        let mut defs = vec![format!("SHADOW_MODE={}", self.mode)];
        if self.split_blend {
            defs.push("SPLIT_BLEND".into());
        }
        defs
    }
}

/// The lookup's filter ids (`ShadowParams.mode`) and light kinds
/// (`ShadowParams.light.w`), shared with `shader/shared.wgsl`'s `SHADOW_*`
/// constants (a test checks they agree).
pub mod modes {
    pub const NONE: u32 = 0;
    pub const HARD: u32 = 1;
    pub const PCF: u32 = 2;
    pub const VSM: u32 = 3;
    pub const EVSM: u32 = 4;
    pub const LIGHT_DIRECTIONAL: u32 = 0;
    pub const LIGHT_SPOT: u32 = 1;
    pub const LIGHT_POINT: u32 = 2;
}

#[cfg(test)]
mod proptests;

pub use focus::{
    directional_world_to_light, focus_directional, focus_split, focus_split_on, focus_split_warped,
    frustum_corners_world, perspective_light, point_light_faces, uniform_directional,
    view_aligned_world_to_light, LightFrustum, WarpOutcome,
};
pub use splits::{split_distances, SplitScheme};
pub use technique::{
    MomentPrecision, ShadowBias, ShadowFilter, ShadowSettings, ShadowTechnique, ShadowWarp,
};
pub use vsm::{
    chebyshev_upper_bound, evsm_moments, evsm_visibility, evsm_warp, reduce_light_bleeding,
    DEFAULT_BLEED_REDUCTION, DEFAULT_EVSM_EXPONENTS, DEFAULT_MIN_VARIANCE, HALF_EVSM_EXPONENTS,
};

#[cfg(test)]
mod shader_tests {
    use crate::shader::Composed;

    fn every_shadow_shader() -> Vec<Composed> {
        let mut v = vec![
            super::pass::depth_shader().unwrap(),
            super::moments::moment_pass_shader().unwrap(),
        ];
        for radius in 0..=4 {
            for split in [false, true] {
                v.push(super::moments::blur_shader(radius, split).unwrap());
            }
        }
        v
    }

    #[test]
    fn every_shadow_shader_validates_with_naga() {
        for s in every_shadow_shader() {
            s.validate().unwrap();
        }
    }

    #[test]
    fn mode_constants_agree_with_wgsl() {
        use super::modes::*;
        let pairs = [
            ("SHADOW_NONE", NONE),
            ("SHADOW_HARD", HARD),
            ("SHADOW_PCF", PCF),
            ("SHADOW_VSM", VSM),
            ("SHADOW_EVSM", EVSM),
            ("SHADOW_LIGHT_DIRECTIONAL", LIGHT_DIRECTIONAL),
            ("SHADOW_LIGHT_SPOT", LIGHT_SPOT),
            ("SHADOW_LIGHT_POINT", LIGHT_POINT),
        ];
        let names: Vec<&str> = pairs.iter().map(|p| p.0).collect();
        let wgsl = crate::shader::shared_u32_constants("texmap::shared", &names).unwrap();
        for ((name, v), w) in pairs.iter().zip(wgsl) {
            assert_eq!(w, Some(*v), "{name}");
        }
    }
}
