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
//! * [`vsm`]: the CPU side of variance and exponential variance shadow
//!   map filtering (Donnelly & Lauritzen 2006; Lauritzen & McCool 2008).
//! * [`filters`]: the lookup's filters, one module each (descriptor and
//!   WGSL).
//! * [`descriptor`], [`param`]: the parts of a technique and their
//!   parameters, as data.

pub mod body;
pub mod cull;
pub mod descriptor;
pub mod filters;
pub mod focus;
pub mod frustum;
pub mod lispsm;
pub mod maps;
pub mod moments;
pub mod param;
pub mod pass;
pub mod plan;
pub mod prefilter;
pub mod psm;
pub mod punctual;
pub mod settings;
pub mod shaders;
pub mod splits;
pub mod technique;
pub mod vsm;
pub mod warps;

/// What the forward shader's shadow lookup is compiled for: its filter
/// (none: no shadows) and whether splits fade into each other. Both are
/// shader defs and modules, not uniforms, because lavapipe runs both sides
/// of a branch even when its condition is the same for every pixel: a
/// runtime switch made every frame pay for all four filters and the second
/// split's lookup (about 15 ms of pom's 165 ms main pass on
/// `examples/scenes/parallax-demo.toml` at 1280×720).
#[derive(Clone, Copy, Default)]
pub struct ShadowLookup {
    pub filter: Option<&'static filters::FilterDescriptor>,
    pub split_blend: bool,
}

impl PartialEq for ShadowLookup {
    fn eq(&self, other: &Self) -> bool {
        self.filter.map(|f| f.name()) == other.filter.map(|f| f.name())
            && self.split_blend == other.split_blend
    }
}

impl Eq for ShadowLookup {}

/// Names the filter rather than printing its whole descriptor: the text goes
/// into pipeline labels, which GL caps at 256 bytes.
impl std::fmt::Debug for ShadowLookup {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ShadowLookup")
            .field("filter", &self.filter.map_or("none", |d| d.name()))
            .field("split_blend", &self.split_blend)
            .finish()
    }
}

impl std::hash::Hash for ShadowLookup {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.filter.map(|f| f.name()).hash(state);
        self.split_blend.hash(state);
    }
}

impl ShadowLookup {
    /// The lookup a frame needs: no shadows without settings or a light.
    pub fn for_frame(settings: Option<&ShadowSettings>, has_light: bool) -> Self {
        match settings {
            Some(s) if has_light => ShadowLookup {
                filter: Some(s.technique.filter.descriptor()),
                split_blend: s.split_blend > 0.0,
            },
            _ => ShadowLookup::default(),
        }
    }

    /// Every lookup a frame can need with the built-in filters.
    pub fn all() -> Vec<ShadowLookup> {
        let mut all = vec![ShadowLookup::default()];
        for &filter in filters::ALL {
            for split_blend in [false, true] {
                all.push(ShadowLookup {
                    filter: Some(filter),
                    split_blend,
                });
            }
        }
        all
    }

    /// Its shader defs (`NAME` or `NAME=VALUE`, see [`crate::shader::compose`]).
    pub fn defs(&self) -> Vec<String> {
        let mut defs = Vec::new();
        if let Some(f) = self.filter {
            defs.push("SHADOWS".into());
            if f.moments().is_some() {
                defs.push("MOMENT_MAP".into());
            }
        }
        if self.split_blend {
            defs.push("SPLIT_BLEND".into());
        }
        defs
    }

    /// The modules its defs go with: the filter and the lookup
    /// ([`filters::lookup_modules`]).
    pub fn modules(
        &self,
        dir: Option<&std::path::Path>,
    ) -> crate::Result<Vec<crate::shader::Module>> {
        filters::lookup_modules(self.filter, dir)
    }
}

/// The light kinds of `ShadowParams.light.w`, shared with
/// `shader/shared.wgsl`'s `SHADOW_LIGHT_*` constants (a test checks they
/// agree).
pub mod modes {
    pub const LIGHT_DIRECTIONAL: u32 = 0;
    pub const LIGHT_SPOT: u32 = 1;
    pub const LIGHT_POINT: u32 = 2;
}

#[cfg(test)]
mod proptests;

pub use filters::{FilterDescriptor, ShadowFilter};
pub use focus::{
    directional_world_to_light, focus_directional, focus_split, focus_split_on, focus_split_warped,
    frustum_corners_world, uniform_directional, view_aligned_world_to_light, LightFrustum,
};
pub use punctual::{perspective_light, point_light_faces};
pub use settings::{MomentPrecision, MomentPrefilter, ShadowBias, ShadowSettings};
pub use splits::{split_distances, SplitScheme};
pub use technique::ShadowTechnique;
pub use vsm::{
    chebyshev_upper_bound, evsm_moments, evsm_visibility, evsm_warp, reduce_light_bleeding,
    DEFAULT_BLEED_REDUCTION, DEFAULT_EVSM_EXPONENTS, DEFAULT_MIN_VARIANCE, HALF_EVSM_EXPONENTS,
};
pub use warps::WarpOutcome;
pub use warps::{ShadowWarp, WarpDescriptor};

#[cfg(test)]
mod shader_tests {
    use crate::shader::Composed;

    fn every_shadow_shader() -> Vec<Composed> {
        let mut v = vec![super::shaders::depth_shader().unwrap()];
        for f in super::filters::ALL.iter().filter(|f| f.moments().is_some()) {
            v.push(super::shaders::moment_pass_shader(f).unwrap());
        }
        for radius in 0..=4 {
            for split in [false, true] {
                v.push(super::shaders::blur_shader(radius, split).unwrap());
            }
            for (split, format) in super::shaders::PREFILTER_FORMATS {
                v.push(super::shaders::prefilter_shader(radius, split, format).unwrap());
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
