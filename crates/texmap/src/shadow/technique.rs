//! Shadow techniques as the command line names them, and their parameters.
//!
//! | technique | cost | artifacts | source |
//! |---|---|---|---|
//! | `basic` | 1 depth pass, 1 tap | aliasing (jagged edges) where texels are large on screen | Williams 1978 |
//! | `pcf` | 1 depth pass, k² bilinear compare taps | soft but uniform-width edges; kernel widens acne margins | Reeves et al. 1987 |
//! | `pssm` | one depth pass per split, 1 tap (`+pcf`: k² taps) | seams at split borders | Zhang et al. 2006 |
//! | `vsm` | moment pass, one prefilter pass (9 bilinear fetches for 5×5) and mips, 1 trilinear tap | light bleeding where occluders overlap | Donnelly & Lauritzen 2006 |
//! | `evsm` | as `vsm` with 4 moments | far less bleeding; overflow limits the exponents | Lauritzen & McCool 2008 |
//! | `lispsm` | as `basic`; the fit warps the map with a perspective in light space | texel density varies across the map; degenerates to `basic` when the view looks along the light | Wimmer et al. 2004 |
//! | `psm` | as `basic`; the map is drawn in the camera's post-perspective space | little gain for lights from behind; falls back to `basic` where the light's vanishing point nears the image | Stamminger & Drettakis 2002 |

use super::splits::SplitScheme;
use crate::{Error, Result};

/// How a shadow map is filtered at lookup.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShadowFilter {
    /// One nearest-texel depth comparison (Williams 1978).
    Hard,
    /// Percentage-closer filtering: `kernel`² bilinear comparison taps with
    /// tent weights (kernel 1 = one bilinear tap).
    Pcf { kernel: u32 },
    /// Variance shadow maps (Donnelly & Lauritzen 2006): depth and depth²,
    /// prefiltered with a separable `blur`×`blur` Gaussian, mip-mapped, and
    /// Chebyshev's bound with light-bleeding reduction `bleed` (linstep).
    Vsm { blur: u32, bleed: f32 },
    /// Exponential VSM (Lauritzen & McCool 2008): positive and negative
    /// exponential warps, the smaller of the two bounds.
    Evsm { blur: u32, bleed: f32 },
}

impl ShadowFilter {
    /// The lookup's filter id ([`super::modes`]).
    pub fn lookup_mode(&self) -> u32 {
        match self {
            ShadowFilter::Hard => super::modes::HARD,
            ShadowFilter::Pcf { .. } => super::modes::PCF,
            ShadowFilter::Vsm { .. } => super::modes::VSM,
            ShadowFilter::Evsm { .. } => super::modes::EVSM,
        }
    }
}

/// How a directional light's map is projected before it is fitted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ShadowWarp {
    /// An orthographic map along the light.
    #[default]
    None,
    /// Light-space perspective shadow maps (Wimmer et al. 2004): a
    /// perspective along the view direction projected onto the map, with
    /// its near plane at n_opt ([`super::lispsm`]).
    Lispsm,
    /// Perspective shadow maps (Stamminger & Drettakis 2002): the map is
    /// drawn in the camera's post-perspective space ([`super::psm`]).
    Psm,
}

/// A shadow technique: a filter, optionally on parallel splits, optionally
/// warped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowTechnique {
    pub filter: ShadowFilter,
    /// Parallel-split shadow maps (Zhang et al. 2006): the number of splits
    /// and the scheme that places them. `None` is a single map.
    pub splits: Option<(u32, SplitScheme)>,
    /// The projection of each (split's) map.
    pub warp: ShadowWarp,
}

/// Every implemented technique's name with its default filter settings, in
/// the order galleries and reports list them (more combinations parse:
/// `lispsm+pcf`, `pssm+lispsm+vsm`, …).
pub const NAMES: &[&str] = &[
    "none",
    "basic",
    "pcf",
    "vsm",
    "evsm",
    "pssm",
    "pssm+pcf",
    "pssm+vsm",
    "pssm+evsm",
    "psm",
    "lispsm",
    "pssm+lispsm",
];

/// Names the contract plans that are not implemented yet.
pub const PLANNED: &[&str] = &[];

impl ShadowTechnique {
    pub const BASIC: ShadowTechnique = ShadowTechnique {
        filter: ShadowFilter::Hard,
        splits: None,
        warp: ShadowWarp::None,
    };

    /// A filter on one orthographic map.
    pub const fn single(filter: ShadowFilter) -> ShadowTechnique {
        ShadowTechnique {
            filter,
            splits: None,
            warp: ShadowWarp::None,
        }
    }

    /// Parses `none`, or `[pssm+][lispsm+|psm+]filter` where the filter is
    /// `basic` (left out after a prefix), `pcf`, `vsm` or `evsm`: `pssm`,
    /// `pssm+pcf`, `lispsm`, `pssm+lispsm`, `lispsm+vsm`, … `None` means no
    /// shadows.
    pub fn parse(s: &str) -> Result<Option<ShadowTechnique>> {
        let parts: Vec<&str> = s.split('+').map(str::trim).collect();
        let known = "none, basic, pcf, vsm, evsm, pssm, psm, lispsm, pssm+lispsm, and [pssm+][lispsm+|psm+] before pcf, vsm or evsm";
        if parts == ["none"] {
            return Ok(None);
        }
        let mut rest = parts.as_slice();
        let mut t = ShadowTechnique::BASIC;
        if let ["pssm", tail @ ..] = rest {
            t.splits = Some((3, SplitScheme::default()));
            rest = tail;
        }
        match rest {
            ["lispsm", tail @ ..] => {
                t.warp = ShadowWarp::Lispsm;
                rest = tail;
            }
            ["psm", tail @ ..] => {
                t.warp = ShadowWarp::Psm;
                rest = tail;
            }
            _ => {}
        }
        let prefixed = t.splits.is_some() || t.warp != ShadowWarp::None;
        let filter = |name: &str| {
            super::descriptor::PARTS.iter().find_map(|d| match d.part {
                super::descriptor::ShadowPart::Filter(f) if d.about.name == name => Some(f),
                _ => None,
            })
        };
        t.filter = match rest {
            [] if prefixed => ShadowFilter::Hard,
            [name] if filter(name).is_some() => filter(name).expect("just found"),
            _ if parts.iter().any(|p| PLANNED.contains(p))
                && parts.iter().all(|p| {
                    PLANNED.contains(p) || ["pssm", "pcf", "basic", "vsm", "evsm"].contains(p)
                }) =>
            {
                return Err(Error::Unsupported(format!(
                    "shadow technique '{s}' is not implemented yet (available: {known})"
                )))
            }
            _ => {
                return Err(Error::param(
                    "shadow technique",
                    format!("'{s}' is not one of {known}"),
                ))
            }
        };
        Ok(Some(t))
    }

    /// The stable name, from the descriptors of its parts; a filter
    /// after a prefix is left out when it is `basic`.
    pub fn name(&self) -> String {
        let parts = super::descriptor::parts_of(self);
        let n = parts.len();
        parts
            .iter()
            .enumerate()
            .filter(|(i, d)| {
                n == 1 || *i + 1 < n || d.about.name != super::descriptor::BASIC.about.name
            })
            .map(|(_, d)| d.about.name)
            .collect::<Vec<_>>()
            .join("+")
    }

    /// Whether the technique follows a directional light only (splits and
    /// warps are built from the sun's direction and the view).
    pub fn needs_directional_light(&self) -> bool {
        super::descriptor::parts_of(self)
            .iter()
            .any(|d| d.needs_directional_light)
    }

    /// Number of layers of the shadow map array.
    pub fn layers(&self) -> u32 {
        self.splits.map(|(n, _)| n).unwrap_or(1)
    }
}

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
        let normal_offset = match filter {
            ShadowFilter::Pcf { .. } => 1.5,
            _ => 0.5,
        };
        ShadowBias {
            normal_offset,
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
    /// for its two warps, so its exponents drop from 40 to 5.
    F16,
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
        if let ShadowFilter::Pcf { kernel } = self.technique.filter {
            if !matches!(kernel, 1 | 3 | 5 | 7) {
                return Err(Error::param(
                    "pcf kernel",
                    format!("{kernel} is not 1, 3, 5 or 7"),
                ));
            }
        }
        if let ShadowFilter::Vsm { blur, bleed } | ShadowFilter::Evsm { blur, bleed } =
            self.technique.filter
        {
            if !matches!(blur, 1 | 3 | 5 | 7 | 9) {
                return Err(Error::param(
                    "vsm blur",
                    format!("{blur} is not 1, 3, 5, 7 or 9"),
                ));
            }
            if !(0.0..1.0).contains(&bleed) {
                return Err(Error::param(
                    "bleed reduction",
                    format!("{bleed} is not in [0, 1)"),
                ));
            }
        }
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
        if self.stabilize && self.technique.warp != ShadowWarp::None {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_name_parses_back_to_itself() {
        for n in NAMES {
            match ShadowTechnique::parse(n).unwrap() {
                None => assert_eq!(*n, "none"),
                Some(t) => assert_eq!(t.name(), *n),
            }
        }
    }

    #[test]
    fn names_parse_and_round_trip() {
        assert_eq!(ShadowTechnique::parse("none").unwrap(), None);
        for n in [
            "basic",
            "pcf",
            "pssm",
            "pssm+pcf",
            "vsm",
            "evsm",
            "pssm+vsm",
            "pssm+evsm",
            "lispsm",
            "pssm+lispsm",
            "lispsm+pcf",
            "pssm+lispsm+vsm",
            "psm",
            "psm+pcf",
            "psm+vsm",
            "psm+evsm",
            "pssm+psm",
        ] {
            assert_eq!(ShadowTechnique::parse(n).unwrap().unwrap().name(), n);
        }
        assert_eq!(
            ShadowTechnique::parse("pssm+basic")
                .unwrap()
                .unwrap()
                .name(),
            "pssm"
        );
        for bad in [
            "lispsm+pssm",
            "pcf+pssm",
            "pssm+pssm",
            "lispsm+lispsm",
            "lispsm+psm",
            "psm+lispsm",
            "psm+pssm",
            "pcf+vsm",
            "",
        ] {
            assert!(
                matches!(ShadowTechnique::parse(bad), Err(Error::InvalidParam { .. })),
                "{bad}"
            );
        }
        assert!(matches!(
            ShadowTechnique::parse("blur"),
            Err(Error::InvalidParam { .. })
        ));
    }

    #[test]
    fn budgets_match_the_issue_example() {
        let pssm = ShadowTechnique::parse("pssm").unwrap().unwrap();
        assert_eq!(ShadowSettings::with_budget(pssm, 2048).resolution, 1182);
        assert_eq!(
            ShadowSettings::with_budget(ShadowTechnique::BASIC, 2048).resolution,
            2048
        );
    }
}
