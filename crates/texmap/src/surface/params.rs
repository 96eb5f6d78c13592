//! Parameters of the height-field techniques, their descriptors and the
//! published presets.

use super::descriptor::{Param, ParamKind, ParamValue};
use crate::{Error, Result};

/// Parameters of the height-field techniques, with their defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceParams {
    /// Linear-search steps looking straight down (`relief`, `pom`). Default 8.
    pub min_steps: u32,
    /// Linear-search steps at grazing angles, and `steep`'s fixed count.
    /// Default 32.
    pub max_steps: u32,
    /// Binary-search steps after the linear search (`relief`). Default 8.
    pub binary_steps: u32,
    /// Policarpo's depth bias: flattens the relief at grazing angles.
    /// Default off.
    pub depth_bias: bool,
    /// Self-shadowing for `relief` (hard) and `pom` (soft). Default on.
    pub self_shadow: bool,
    /// Steps of `relief`'s shadow ray. Default 16.
    pub shadow_steps: u32,
    /// Most cone steps of `cone` before its binary search. Default 32.
    pub cone_steps: u32,
    /// Most nodes and cells `qdm`'s view ray, and its light ray, visit.
    /// Default 96.
    pub qdm_steps: u32,
    /// Depth (in units of the height scale) over which `pom`'s shadow goes
    /// from lit to dark; larger is softer. Default 0.004: the penumbra lies
    /// inside the exact shadow, and at this width the shadow thresholded
    /// at one half agrees with the exact one on at least 95% of the pixels
    /// of every real height map measured (`eval surface`).
    pub shadow_softness: f32,
    /// Write the displaced depth (frag_depth) so relief surfaces intersect
    /// other geometry correctly. Default on.
    pub write_depth: bool,
    /// `horizon`: shade and look up the horizon at the offset-limited
    /// parallax UV (Welsh 2004) rather than the polygon's own. Default on.
    pub parallax_offset: bool,
    /// Distance fading by footprint: height-map texels per pixel at which a
    /// technique starts fading to normal mapping; faded, and no longer run,
    /// at twice that. 0 (the default) never fades.
    pub fade_texels: f32,
    /// Distance fading by distance: world units from the eye at which a
    /// technique starts fading to normal mapping; faded at twice that.
    /// 0 (the default) never fades.
    pub fade_distance: f32,
}

impl Default for SurfaceParams {
    fn default() -> Self {
        SurfaceParams {
            min_steps: 8,
            max_steps: 32,
            binary_steps: 8,
            depth_bias: false,
            self_shadow: true,
            shadow_steps: 16,
            cone_steps: 32,
            qdm_steps: 96,
            shadow_softness: 0.004,
            write_depth: true,
            parallax_offset: true,
            fade_texels: 0.0,
            fade_distance: 0.0,
        }
    }
}

macro_rules! param {
    ($ident:ident, $name:literal, $field:ident, $kind:expr, $variant:ident, $doc:literal) => {
        #[doc = $doc]
        pub static $ident: Param = Param {
            name: $name,
            doc: $doc,
            kind: $kind,
            get: |p| ParamValue::$variant(p.$field),
            set: |p, v| {
                if let ParamValue::$variant(x) = v {
                    p.$field = x;
                }
            },
        };
    };
}

const STEPS: ParamKind = ParamKind::U32 {
    min: 1,
    max: SurfaceParams::MAX_STEPS,
};

param!(
    MIN_STEPS,
    "min-steps",
    min_steps,
    STEPS,
    U32,
    "Linear-search steps looking straight down (relief, pom)."
);
param!(
    MAX_STEPS,
    "max-steps",
    max_steps,
    STEPS,
    U32,
    "Linear-search steps at grazing angles, and steep's fixed count."
);
param!(
    BINARY_STEPS,
    "binary-steps",
    binary_steps,
    ParamKind::U32 {
        min: 0,
        max: SurfaceParams::MAX_STEPS
    },
    U32,
    "Binary-search steps after relief's linear search and cone's stepping."
);
param!(
    DEPTH_BIAS,
    "depth-bias",
    depth_bias,
    ParamKind::Bool,
    Bool,
    "Relief's depth bias (Policarpo et al. 2005): flattens the relief at grazing angles."
);
param!(
    SELF_SHADOW,
    "self-shadow",
    self_shadow,
    ParamKind::Bool,
    Bool,
    "Self-shadowing inside the height field (relief: hard, pom: soft)."
);
param!(
    SHADOW_STEPS,
    "shadow-steps",
    shadow_steps,
    STEPS,
    U32,
    "Steps of the hard shadow ray (relief, cone)."
);
param!(
    CONE_STEPS,
    "cone-steps",
    cone_steps,
    STEPS,
    U32,
    "Most relaxed-cone steps before cone's binary search."
);
param!(
    QDM_STEPS,
    "qdm-steps",
    qdm_steps,
    STEPS,
    U32,
    "Most nodes and cells qdm's view ray, and its light ray, visit in the maximum mipmap."
);
param!(
    SOFTNESS,
    "softness",
    shadow_softness,
    // Above 0: the shader divides by it (and clamps it to this).
    ParamKind::F32 {
        min: 1e-4,
        max: 10.0
    },
    F32,
    "Depth, in units of the height scale, over which pom's shadow goes from lit to dark."
);
param!(
    DEPTH_WRITE,
    "depth-write",
    write_depth,
    ParamKind::Bool,
    Bool,
    "Write the displaced depth so relief surfaces intersect other geometry correctly."
);

param!(
    PARALLAX_OFFSET,
    "parallax-offset",
    parallax_offset,
    ParamKind::Bool,
    Bool,
    "Horizon's lookup and shading at the offset-limited parallax UV (Welsh 2004), refined by secant steps where they converge (four height reads)."
);

param!(
    FADE_TEXELS,
    "fade-texels",
    fade_texels,
    ParamKind::F32 {
        min: 0.0,
        max: 4096.0
    },
    F32,
    "Height-map texels per pixel where the technique starts fading to normal mapping (faded at twice that; 0: never)."
);
param!(
    FADE_DISTANCE,
    "fade-distance",
    fade_distance,
    ParamKind::F32 {
        min: 0.0,
        max: 1e6
    },
    F32,
    "World units from the eye where the technique starts fading to normal mapping (faded at twice that; 0: never)."
);

/// The distance-fading parameters, which every technique that marches or
/// self-shadows reads (through `texmap::apply_surface`).
pub const FADE_PARAMS: &[&Param] = &[&FADE_TEXELS, &FADE_DISTANCE];

/// Every parameter, in the order the command line lists them.
pub static ALL_PARAMS: &[&Param] = &[
    &MIN_STEPS,
    &MAX_STEPS,
    &BINARY_STEPS,
    &DEPTH_BIAS,
    &SELF_SHADOW,
    &SHADOW_STEPS,
    &CONE_STEPS,
    &QDM_STEPS,
    &SOFTNESS,
    &DEPTH_WRITE,
    &PARALLAX_OFFSET,
    &FADE_TEXELS,
    &FADE_DISTANCE,
];

impl SurfaceParams {
    /// Most steps any loop may take (keeps a bad parameter from hanging the GPU).
    pub const MAX_STEPS: u32 = 256;

    /// Checks every parameter against its descriptor's range, and that
    /// `min_steps` does not exceed `max_steps`.
    pub fn validate(&self) -> Result<()> {
        for p in ALL_PARAMS {
            p.check((p.get)(self))
                .map_err(|e| Error::param(p.name.replace('-', " "), e))?;
        }
        if self.min_steps > self.max_steps {
            return Err(Error::param(
                "steps",
                format!(
                    "min steps {} exceed max steps {}",
                    self.min_steps, self.max_steps
                ),
            ));
        }
        Ok(())
    }
}

/// Published parameter sets, to compare side by side.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Preset {
    /// Policarpo et al. 2005: up to 32 linear steps plus 8 binary steps.
    Policarpo2005,
    /// Tatarchuk 2006 (the DirectX SDK sample): 8 to 50 samples. POM has
    /// no binary search, so the preset leaves `binary_steps` at its
    /// default (relief keeps its refinement under it).
    Tatarchuk2006,
    /// Bevy's material defaults: 16 layers, relief with 5 binary steps.
    Bevy,
}

impl Preset {
    pub const ALL: &'static [Preset] =
        &[Preset::Policarpo2005, Preset::Tatarchuk2006, Preset::Bevy];

    pub fn name(self) -> &'static str {
        match self {
            Preset::Policarpo2005 => "policarpo2005",
            Preset::Tatarchuk2006 => "tatarchuk2006",
            Preset::Bevy => "bevy",
        }
    }

    /// The parameters of this preset: the defaults with the values the
    /// source publishes, and only those.
    pub fn params(self) -> SurfaceParams {
        let d = SurfaceParams::default();
        match self {
            Preset::Policarpo2005 => SurfaceParams {
                min_steps: 8,
                max_steps: 32,
                binary_steps: 8,
                ..d
            },
            Preset::Tatarchuk2006 => SurfaceParams {
                min_steps: 8,
                max_steps: 50,
                ..d
            },
            Preset::Bevy => SurfaceParams {
                min_steps: 16,
                max_steps: 16,
                binary_steps: 5,
                ..d
            },
        }
    }
}

impl std::str::FromStr for Preset {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Preset::ALL
            .iter()
            .copied()
            .find(|p| p.name() == s)
            .ok_or_else(|| {
                Error::param(
                    "preset",
                    format!("'{s}' is not one of policarpo2005, tatarchuk2006, bevy"),
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_the_published_settings_and_valid() {
        let p = Preset::Policarpo2005.params();
        assert_eq!((p.max_steps, p.binary_steps), (32, 8));
        let t = Preset::Tatarchuk2006.params();
        assert_eq!((t.min_steps, t.max_steps), (8, 50));
        // Tatarchuk publishes no binary search: relief keeps its default.
        assert_eq!(t.binary_steps, SurfaceParams::default().binary_steps);
        let b = Preset::Bevy.params();
        assert_eq!((b.max_steps, b.binary_steps), (16, 5));
        for p in Preset::ALL {
            p.params().validate().unwrap();
            assert_eq!(p.name().parse::<Preset>().unwrap(), *p);
        }
        SurfaceParams::default().validate().unwrap();
    }

    #[test]
    fn bad_params_are_refused() {
        let d = SurfaceParams::default();
        for bad in [
            SurfaceParams { min_steps: 0, ..d },
            SurfaceParams { max_steps: 0, ..d },
            SurfaceParams {
                min_steps: 40,
                max_steps: 32,
                ..d
            },
            SurfaceParams {
                max_steps: 100_000,
                ..d
            },
            SurfaceParams {
                shadow_softness: 0.0,
                ..d
            },
            SurfaceParams {
                shadow_softness: f32::NAN,
                ..d
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }

    #[test]
    fn every_param_round_trips_through_its_accessors() {
        for p in ALL_PARAMS {
            let mut s = SurfaceParams::default();
            let v = match p.kind {
                ParamKind::U32 { max, .. } => ParamValue::U32(max),
                ParamKind::F32 { max, .. } => ParamValue::F32(max),
                ParamKind::Bool => match p.default_value() {
                    ParamValue::Bool(b) => ParamValue::Bool(!b),
                    v => v,
                },
            };
            (p.set)(&mut s, v);
            assert_eq!((p.get)(&s), v, "{}", p.name);
            assert_ne!(s, SurfaceParams::default(), "{}", p.name);
        }
    }
}
