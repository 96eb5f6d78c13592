//! Everything the renderer needs to draw a technique's shadows: the
//! technique, the map size, the bias and the settings every technique with
//! a part shares, read and set through the parameter descriptors.

use super::descriptor as sd;
use super::filters::ShadowFilter;
use super::param::{Access, ShadowParam};
use super::warps::ShadowWarp;
use super::ShadowTechnique;
use crate::{Error, Result};

/// Bias against shadow acne, with its defaults.
///
/// The defaults give neither acne nor visible peter-panning on the built-in
/// scenes (checked by the wall acne test and scored against the ray-traced
/// reference on city): a slope-scaled depth bias of 1.5 and a constant of 2
/// (in the depth format's units, applied by the rasteriser in the shadow
/// pass), plus a normal offset (Holbert 2011: the receiver is moved along
/// its normal before the lookup, by `normal_offset` shadow-map texel widths
/// times 1 − N·L, so surfaces facing the light are not moved and leak no
/// light under occluders).
///
/// The normal offset is 0.5 texels for single-tap and moment lookups and 1.5
/// for PCF, whose taps reach up to 3 texels from the receiver and need the
/// receiver lifted further. The values were chosen against the reference
/// (`texmap eval shadow` on city, the scene's view and eight sun azimuths at
/// 30° elevation): going from 1.5 to 0.5 cut the summed misclassification of
/// basic from 102.5 to 85.3 and of pssm from 35.6 to 26.6 (and of vsm, evsm
/// and their pssm combinations alike), while PCF at 0.5 has acne on the wall
/// at grazing light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowBias {
    pub constant: i32,
    pub slope: f32,
    /// In shadow-map texels, at grazing light (scaled by 1 − N·L).
    pub normal_offset: f32,
}

impl Default for ShadowBias {
    /// The bias of single-tap lookups (`basic`, `pssm`).
    fn default() -> Self {
        ShadowBias {
            constant: 2,
            slope: 1.5,
            normal_offset: 0.5,
        }
    }
}

impl ShadowBias {
    /// The default bias of a filter (see the type's docs).
    pub fn for_filter(filter: ShadowFilter) -> Self {
        ShadowBias {
            normal_offset: filter.descriptor().normal_offset,
            ..ShadowBias::default()
        }
    }
}

/// Everything the renderer needs to draw shadows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowSettings {
    pub technique: ShadowTechnique,
    /// Side of each shadow map (each split's layer for pssm).
    pub resolution: u32,
    pub bias: ShadowBias,
    /// Snap split frusta to texels so shadows do not swim.
    pub stabilize: bool,
    /// Colour pixels by split (pssm debug view).
    pub debug_splits: bool,
    /// Storage of vsm and evsm moments.
    pub moment_precision: MomentPrecision,
    /// How prefiltered moment maps are blurred.
    pub moment_prefilter: MomentPrefilter,
    /// pssm: the share of each split's depth range, at its far end, over
    /// which it fades into the next split, hiding the seam; 0 (the
    /// default) switches sharply. In [0, 0.5].
    pub split_blend: f32,
    /// vsm/evsm: anisotropic filtering of the moment map, up to this many
    /// taps (1, 2, 4, 8 or 16; default 1, trilinear only). Sharper shadows
    /// at grazing angles, for up to that many trilinear fetches per lookup.
    pub vsm_anisotropy: u16,
    /// psm: the virtual camera's slide ([`super::psm::PsmParams`]).
    pub psm: super::psm::PsmParams,
}

/// How variance shadow maps store their moments.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MomentPrecision {
    /// 32-bit floats where the adapter can filter them, else 16-bit.
    #[default]
    Auto,
    /// RG32Float (vsm) or RGBA32Float (evsm); needs FLOAT32_FILTERABLE.
    F32,
    /// RGBA16Float, half the memory of `F32` for evsm. vsm keeps each moment
    /// as a sum of two halves (a rounded value and its residual), which
    /// filters linearly and keeps about 22 bits; evsm uses all four channels
    /// for its two warps, so its exponents drop from 40 to 5. msm stores its
    /// quantised moments in RGBA16Unorm where the adapter draws into and
    /// filters it.
    F16,
}

/// How a moment filter's Gaussian prefilter and first mip run
/// ([`super::prefilter`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MomentPrefilter {
    /// The renderer's choice: the fragment passes. Under lavapipe the
    /// compute pass's cost depends on the CPU: side by side at 1920×1080
    /// on `city` it made a `vsm` frame 0.84× as long as the fragment
    /// passes on one machine and 1.34–1.39× on another (docs/figures.md), so
    /// only the fragment passes keep `vsm` within its targets on both.
    #[default]
    Auto,
    /// Always the fragment passes: one of the 2D kernel's bilinear taps,
    /// then one per mip.
    Fragment,
    /// One compute pass where the adapter runs compute shaders, writes the
    /// format as a storage texture and the map holds at most two moments
    /// (vsm, in 32-bit floats or 16-bit halves) and fits one storage
    /// buffer binding; else the fragment passes.
    Compute,
}

impl std::str::FromStr for MomentPrefilter {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "auto" => Ok(MomentPrefilter::Auto),
            "fragment" => Ok(MomentPrefilter::Fragment),
            "compute" => Ok(MomentPrefilter::Compute),
            _ => Err(Error::param(
                "moment prefilter",
                format!("'{s}' is not auto, fragment or compute"),
            )),
        }
    }
}

impl std::str::FromStr for MomentPrecision {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "auto" => Ok(MomentPrecision::Auto),
            "f32" => Ok(MomentPrecision::F32),
            "f16" => Ok(MomentPrecision::F16),
            _ => Err(Error::param(
                "moment precision",
                format!("'{s}' is not auto, f32 or f16"),
            )),
        }
    }
}

impl ShadowSettings {
    pub fn new(technique: ShadowTechnique) -> Self {
        ShadowSettings {
            technique,
            resolution: 2048,
            bias: ShadowBias::for_filter(technique.filter),
            stabilize: false,
            debug_splits: false,
            moment_precision: MomentPrecision::Auto,
            moment_prefilter: MomentPrefilter::Auto,
            split_blend: 0.0,
            vsm_anisotropy: 1,
            psm: Default::default(),
        }
    }

    /// A texel budget of `budget²` shared by the layers: one 2048² map
    /// against three 1182² splits.
    pub fn with_budget(technique: ShadowTechnique, budget: u32) -> Self {
        let layers = technique.layers() as f32;
        let mut s = ShadowSettings::new(technique);
        s.resolution = ((budget as f32) / layers.sqrt()).floor().max(1.0) as u32;
        s
    }

    /// [`ShadowSettings::with_budget`] under `light`: a point light's six
    /// cube faces share the budget as splits do.
    pub fn with_light_budget(
        technique: ShadowTechnique,
        budget: u32,
        light: &crate::scene::Light,
    ) -> Self {
        let mut s = ShadowSettings::with_budget(technique, budget);
        if matches!(light, crate::scene::Light::Point { .. }) {
            s.resolution = ((budget as f32) / 6f32.sqrt()).floor().max(1.0) as u32;
        }
        s
    }

    /// Sets the resolution so that the layers of the technique as it is now
    /// (after `--splits`, say) share `budget`² texels under `light`, as
    /// [`ShadowSettings::with_light_budget`] does.
    pub fn share_budget(&mut self, budget: u32, light: &crate::scene::Light) {
        self.resolution =
            ShadowSettings::with_light_budget(self.technique, budget, light).resolution;
    }

    pub fn texels(&self) -> u64 {
        self.resolution as u64 * self.resolution as u64 * self.technique.layers() as u64
    }

    pub fn validate(&self, max_dim: u32) -> Result<()> {
        if self.resolution == 0 || self.resolution > max_dim {
            return Err(Error::param(
                "shadow resolution",
                format!("{} must be in 1..={max_dim}", self.resolution),
            ));
        }
        self.technique.filter.validate()?;
        if !matches!(self.vsm_anisotropy, 1 | 2 | 4 | 8 | 16) {
            return Err(Error::param(
                "vsm anisotropy",
                format!("{} is not 1, 2, 4, 8 or 16", self.vsm_anisotropy),
            ));
        }
        if !(0.0..=0.5).contains(&self.split_blend) {
            return Err(Error::param(
                "split blend",
                format!("{} is not in [0, 0.5]", self.split_blend),
            ));
        }
        let near = self.psm.near_ratio;
        if !(0.001..1.0).contains(&near) {
            return Err(Error::param(
                "psm near ratio",
                format!("{near} is not in [0.001, 1)"),
            ));
        }
        if let Some((n, scheme)) = self.technique.splits {
            super::splits::split_distances(1.0, 2.0, n, scheme)?;
        }
        if self.stabilize && self.technique.warp != ShadowWarp::NONE {
            return Err(Error::param(
                "stabilize",
                format!(
                    "{} warps its maps with the view, so there is no fixed texel grid to snap to",
                    self.technique.name()
                ),
            ));
        }
        if !(self.bias.slope.is_finite() && self.bias.normal_offset.is_finite()) {
            return Err(Error::param("shadow bias", "must be finite"));
        }
        Ok(())
    }
}

/// A parameter and its value as its flag takes it (`("pcf-kernel", "7")`).
pub type ParamText = (&'static ShadowParam, String);

/// Fails, in one line, on a value that none of `techniques` takes.
pub fn check_taken(values: &[ParamText], techniques: &[ShadowTechnique]) -> Result<()> {
    for (p, _) in values {
        if !techniques.iter().any(|t| ShadowSettings::new(*t).takes(p)) {
            let names: Vec<String> = techniques.iter().map(|t| t.name()).collect();
            return Err(Error::param(
                p.flag,
                format!(
                    "none of the techniques measured ({}) takes it",
                    names.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

impl ShadowSettings {
    /// The parameters of the technique's parts, each once, in the order of
    /// its parts (splits, warp, filter).
    pub fn params(&self) -> Vec<&'static ShadowParam> {
        let mut out: Vec<&'static ShadowParam> = Vec::new();
        for d in self.technique.parts() {
            for &p in d.params {
                if !out.iter().any(|q| q.flag == p.flag) {
                    out.push(p);
                }
            }
        }
        // Every map has a resolution, whatever its filter lists.
        if !out.iter().any(|q| q.flag == sd::SHADOW_RES.flag) {
            out.insert(0, &sd::SHADOW_RES);
        }
        out
    }

    /// Whether the technique has the parameter `p`.
    pub fn takes(&self, p: &ShadowParam) -> bool {
        self.params().iter().any(|q| q.flag == p.flag)
    }

    /// Sets each of `values` that the technique takes (see
    /// [`ShadowSettings::set_param`]) and leaves the rest to others: the
    /// evaluations give one set of flags to many techniques.
    pub fn set_taken(&mut self, values: &[ParamText], max_dim: u32) -> Result<()> {
        for (p, value) in values {
            if self.takes(p) {
                self.set_param(p, value, max_dim)?;
            }
        }
        Ok(())
    }

    /// `p`'s value in the text its flag takes; `None` where the technique
    /// has no such parameter.
    pub fn param_value(&self, p: &ShadowParam) -> Option<String> {
        match p.access {
            Access::Filter => self.technique.filter.get(p).map(|v| v.to_string()),
            Access::Settings => self.shared_value(p),
        }
    }

    /// Sets `p` from the text its flag takes, then checks the settings
    /// (`max_dim`: the device's largest texture side). On error the
    /// settings are unchanged.
    pub fn set_param(&mut self, p: &ShadowParam, value: &str, max_dim: u32) -> Result<()> {
        let mut s = *self;
        let typed = p.parse(value)?;
        let missing = || {
            Error::param(
                p.flag,
                format!("{} has no such parameter", self.technique.name()),
            )
        };
        match (p.access, typed) {
            (Access::Filter, Some(v)) => {
                if !s.technique.filter.set(p, v) {
                    return Err(missing());
                }
            }
            (Access::Filter, None) => return Err(missing()),
            (Access::Settings, _) => {
                if !s.set_shared(p, value.trim())? {
                    return Err(missing());
                }
            }
        }
        s.validate(max_dim)?;
        *self = s;
        Ok(())
    }

    /// The value of a parameter kept in the settings
    /// ([`Access::Settings`]): the fields shared by every technique with
    /// one of its parts.
    fn shared_value(&self, p: &ShadowParam) -> Option<String> {
        let t = &self.technique;
        Some(match p.flag {
            "shadow-res" => self.resolution.to_string(),
            "stabilize" => self.stabilize.to_string(),
            "debug-splits" => self.debug_splits.to_string(),
            "vsm-anisotropy" => {
                t.filter.descriptor().moments()?;
                self.vsm_anisotropy.to_string()
            }
            "moments" => {
                t.filter.descriptor().moments()?;
                match self.moment_precision {
                    MomentPrecision::Auto => "auto",
                    MomentPrecision::F32 => "f32",
                    MomentPrecision::F16 => "f16",
                }
                .to_string()
            }
            "moment-prefilter" => {
                t.filter.descriptor().moments()?.blur?;
                match self.moment_prefilter {
                    MomentPrefilter::Auto => "auto",
                    MomentPrefilter::Fragment => "fragment",
                    MomentPrefilter::Compute => "compute",
                }
                .to_string()
            }
            "splits" => t.splits?.0.to_string(),
            "split-scheme" => t.splits?.1.to_string(),
            "split-blend" => self.split_blend.to_string(),
            "psm-near" => (t.warp == ShadowWarp::PSM).then(|| self.psm.near_ratio.to_string())?,
            _ => return None,
        })
    }

    /// Sets a parameter kept in the settings from its checked text;
    /// `false` where the technique has no such parameter.
    fn set_shared(&mut self, p: &ShadowParam, value: &str) -> Result<bool> {
        if self.shared_value(p).is_none() {
            return Ok(false);
        }
        let typed = p.parse(value)?;
        let uint = || typed.map_or(0, |v| v.as_u32());
        let float = || typed.map_or(0.0, |v| v.as_f32());
        match p.flag {
            "shadow-res" => self.resolution = uint(),
            "stabilize" => self.stabilize = uint() != 0,
            "debug-splits" => self.debug_splits = uint() != 0,
            "vsm-anisotropy" => {
                self.vsm_anisotropy =
                    u16::try_from(uint()).map_err(|e| Error::param(p.flag, e.to_string()))?
            }
            "moments" => self.moment_precision = value.parse()?,
            "moment-prefilter" => self.moment_prefilter = value.parse()?,
            "splits" | "split-scheme" => {
                let Some((n, scheme)) = &mut self.technique.splits else {
                    return Ok(false);
                };
                if p.flag == "splits" {
                    *n = uint();
                } else {
                    *scheme = value.parse()?;
                }
            }
            "split-blend" => self.split_blend = float(),
            "psm-near" => self.psm.near_ratio = float(),
            _ => return Ok(false),
        }
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shadow::technique::names;

    fn every_settings() -> Vec<ShadowSettings> {
        let mut names = names();
        names.extend(["psm+pcf", "pssm+psm+vsm", "lispsm+evsm"].map(String::from));
        names
            .iter()
            .filter_map(|n| ShadowTechnique::parse(n).unwrap())
            .map(ShadowSettings::new)
            .collect()
    }

    /// Every parameter a technique's descriptors list can be read and set
    /// back through its descriptor: a new parameter without a home fails.
    #[test]
    fn every_listed_parameter_reads_and_sets() {
        for s in every_settings() {
            for p in s.params() {
                let v = s
                    .param_value(p)
                    .unwrap_or_else(|| panic!("{}: no value for --{}", s.technique.name(), p.flag));
                let mut d = s;
                d.set_param(p, p.default, 16384).unwrap();
                assert_eq!(d, s, "{}: --{} {}", s.technique.name(), p.flag, p.default);
                let mut t = s;
                t.set_param(p, &v, 16384)
                    .unwrap_or_else(|e| panic!("{}: --{} {v}: {e}", s.technique.name(), p.flag));
                assert_eq!(t.param_value(p).as_deref(), Some(v.as_str()));
            }
        }
    }

    #[test]
    fn set_param_changes_the_field_and_rejects_bad_values_unchanged() {
        use crate::shadow::filters::{pcf, vsm};
        let mut s = ShadowSettings::new(ShadowTechnique::parse("pssm+vsm").unwrap().unwrap());
        s.set_param(&sd::SPLITS, "4", 4096).unwrap();
        assert_eq!(s.technique.splits.unwrap().0, 4);
        s.set_param(&vsm::BLEED, "0.4", 4096).unwrap();
        assert_eq!(s.param_value(&vsm::BLEED).unwrap(), "0.4");
        let before = s;
        assert!(s.set_param(&vsm::BLEED, "1.5", 4096).is_err());
        assert!(s.set_param(&vsm::BLUR, "4", 4096).is_err());
        assert!(s.set_param(&sd::SHADOW_RES, "9000", 4096).is_err());
        assert!(s.set_param(&pcf::KERNEL, "3", 4096).is_err());
        assert!(s.set_param(&sd::SPLITS, "two", 4096).is_err());
        assert!(s
            .set_param(&crate::shadow::warps::psm::NEAR, "0.2", 4096)
            .is_err());
        assert_eq!(s, before);
    }
}
