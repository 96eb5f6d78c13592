//! Surface-detail techniques.
//!
//! Each technique is one WGSL function `surface_<name>(SurfaceInput) ->
//! SurfaceOutput` in its own file beside this module, one [`SurfaceTechnique`]
//! variant, and its entry in [`SurfaceTechnique::ALL`]. The renderer, the
//! gallery and the evaluations find techniques from that list; the shader's
//! dispatch is generated from it by [`shader_source`].
//!
//! | technique | cost | artifacts | source |
//! |---|---|---|---|
//! | `flat` | one colour fetch | no detail | — |
//! | `bump` | 4 height fetches + derivatives | no parallax, no silhouettes; 2×2-quad derivative noise at triangle edges | Blinn 1978 |
//! | `normal` | 1 normal-map fetch | no parallax, no silhouettes; needs a tangent frame (MikkTSpace) | Peercy et al. 1997 |

//! | technique | cost (height reads) | artifacts | source |
//! |---|---|---|---|
//! | `flat` | 0 | no detail | — |
//! | `bump` | 4 + derivatives | no parallax, flat silhouettes | Blinn 1978 |
//! | `normal` | 0 (1 normal fetch) | no parallax, flat silhouettes; needs a tangent frame | Peercy et al. 1997 |
//! | `parallax` | 1 | smears at grazing angles | Kaneko et al. 2001 |
//! | `parallax-limited` | 1 | relief too flat at oblique angles | Welsh 2004 |
//! | `steep` | ≤ max_steps | stair-stepping, missed thin features | linear search baseline |
//! | `relief` | ≤ max_steps + binary_steps (+ shadow) | thin features missed | Policarpo et al. 2005 |
//! | `pom` | ≤ max_steps (+ 8 for shadow) | rounded corners | Tatarchuk 2006 |

use crate::{Error, Result};

/// A surface-detail technique. The command-line names are stable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SurfaceTechnique {
    /// The plain texture, lit with the interpolated vertex normal.
    Flat,
    /// Blinn 1978: normals perturbed by the height map's partial derivatives,
    /// computed on the fly. Cost: 4 height fetches. Artifacts: no parallax,
    /// flat silhouettes.
    Bump,
    /// Peercy et al. 1997: a tangent-space normal map in the per-vertex
    /// tangent frame. Cost: 1 fetch. Artifacts: no parallax, flat silhouettes.
    Normal,
    /// Kaneko et al. 2001: uv shifted by e.xy/e.z · depth. Cost: 1 read.
    /// Artifacts: smears at grazing angles.
    Parallax,
    /// Welsh 2004: parallax with offset limiting (no division by e.z), so
    /// the shift never exceeds the height scale. Cost: 1 read.
    ParallaxLimited,
    /// A fixed-step linear search. Cost: ≤ max_steps reads. Artifacts:
    /// stair-stepping.
    Steep,
    /// Policarpo et al. 2005: linear search (step count grows with the view
    /// angle) plus binary search, hard self-shadows.
    Relief,
    /// Tatarchuk 2006: parallax occlusion mapping, a linear search with a
    /// line-intersection refinement, soft self-shadows.
    Pom,
}

impl SurfaceTechnique {
    /// Every technique that exists, in presentation order.
    pub const ALL: &'static [SurfaceTechnique] = &[
        SurfaceTechnique::Flat,
        SurfaceTechnique::Bump,
        SurfaceTechnique::Normal,
        SurfaceTechnique::Parallax,
        SurfaceTechnique::ParallaxLimited,
        SurfaceTechnique::Steep,
        SurfaceTechnique::Relief,
        SurfaceTechnique::Pom,
    ];

    /// The stable command-line name.
    pub fn name(self) -> &'static str {
        match self {
            SurfaceTechnique::Flat => "flat",
            SurfaceTechnique::Bump => "bump",
            SurfaceTechnique::Normal => "normal",
            SurfaceTechnique::Parallax => "parallax",
            SurfaceTechnique::ParallaxLimited => "parallax-limited",
            SurfaceTechnique::Steep => "steep",
            SurfaceTechnique::Relief => "relief",
            SurfaceTechnique::Pom => "pom",
        }
    }

    /// One line for reports.
    pub fn description(self) -> &'static str {
        match self {
            SurfaceTechnique::Flat => "plain texture, vertex normals",
            SurfaceTechnique::Bump => "normals from height-map derivatives",
            SurfaceTechnique::Normal => "tangent-space normal map",
            SurfaceTechnique::Parallax => "uv shifted by e.xy/e.z times depth",
            SurfaceTechnique::ParallaxLimited => "parallax with offset limiting",
            SurfaceTechnique::Steep => "fixed-step linear search",
            SurfaceTechnique::Relief => "linear + binary search, hard self-shadows",
            SurfaceTechnique::Pom => "linear search + line intersection, soft self-shadows",
        }
    }

    /// The paper the technique follows.
    pub fn citation(self) -> &'static str {
        match self {
            SurfaceTechnique::Flat => "",
            SurfaceTechnique::Bump => "Blinn 1978",
            SurfaceTechnique::Normal => "Peercy, Airey & Cabral 1997",
            SurfaceTechnique::Parallax => "Kaneko et al. 2001",
            SurfaceTechnique::ParallaxLimited => "Welsh 2004",
            SurfaceTechnique::Steep => "linear search baseline",
            SurfaceTechnique::Relief => "Policarpo, Oliveira & Comba 2005",
            SurfaceTechnique::Pom => "Tatarchuk 2006",
        }
    }

    /// Whether the technique casts rays into the height field (and so moves
    /// the point seen below the polygon).
    pub fn displaces(self) -> bool {
        matches!(
            self,
            SurfaceTechnique::Parallax
                | SurfaceTechnique::ParallaxLimited
                | SurfaceTechnique::Steep
                | SurfaceTechnique::Relief
                | SurfaceTechnique::Pom
        )
    }

    /// Whether the technique computes self-shadowing.
    pub fn self_shadows(self) -> bool {
        matches!(self, SurfaceTechnique::Relief | SurfaceTechnique::Pom)
    }

    /// The id the shader's dispatch uses.
    pub fn shader_id(self) -> u32 {
        Self::ALL.iter().position(|&t| t == self).unwrap() as u32
    }

    fn wgsl(self) -> &'static str {
        match self {
            SurfaceTechnique::Flat => include_str!("flat.wgsl"),
            SurfaceTechnique::Bump => include_str!("bump.wgsl"),
            SurfaceTechnique::Normal => include_str!("normal.wgsl"),
            SurfaceTechnique::Parallax => include_str!("parallax.wgsl"),
            SurfaceTechnique::ParallaxLimited => include_str!("parallax_limited.wgsl"),
            SurfaceTechnique::Steep => include_str!("steep.wgsl"),
            SurfaceTechnique::Relief => include_str!("relief.wgsl"),
            SurfaceTechnique::Pom => include_str!("pom.wgsl"),
        }
    }

    fn wgsl_fn(self) -> String {
        format!("surface_{}", self.name().replace('-', "_"))
    }

    /// Names of every technique planned by the command-line contract that is
    /// not implemented yet, so the CLI can say "not implemented" rather than
    /// "unknown".
    pub const PLANNED: &'static [&'static str] = &["horizon", "cone", "relief-curved"];
}

/// Published parameter sets, to compare side by side.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Preset {
    /// Policarpo et al. 2005: up to 32 linear steps plus 8 binary steps.
    Policarpo2005,
    /// Tatarchuk 2006 (the DirectX SDK sample): 8 to 50 samples.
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

    /// The parameters of this preset.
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
                binary_steps: 0,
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
    /// Depth (in units of the height scale) over which `pom`'s shadow goes
    /// from lit to dark; larger is softer. Default 0.01.
    pub shadow_softness: f32,
    /// Write the displaced depth (frag_depth) so relief surfaces intersect
    /// other geometry correctly. Default on.
    pub write_depth: bool,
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
            shadow_softness: 0.01,
            write_depth: true,
        }
    }
}

impl SurfaceParams {
    /// Most steps any loop may take (keeps a bad parameter from hanging the GPU).
    pub const MAX_STEPS: u32 = 256;

    pub fn validate(&self) -> Result<()> {
        let check = |name: &str, v: u32, min: u32| {
            if v < min || v > Self::MAX_STEPS {
                Err(Error::param(
                    name,
                    format!("{v} must be in {min}..={}", Self::MAX_STEPS),
                ))
            } else {
                Ok(())
            }
        };
        check("min steps", self.min_steps, 1)?;
        check("max steps", self.max_steps, 1)?;
        check("binary steps", self.binary_steps, 0)?;
        check("shadow steps", self.shadow_steps, 1)?;
        if self.min_steps > self.max_steps {
            return Err(Error::param(
                "steps",
                format!(
                    "min steps {} exceed max steps {}",
                    self.min_steps, self.max_steps
                ),
            ));
        }
        if !(self.shadow_softness.is_finite() && self.shadow_softness > 0.0) {
            return Err(Error::param(
                "shadow softness",
                format!("{} must be > 0", self.shadow_softness),
            ));
        }
        Ok(())
    }
}

impl std::fmt::Display for SurfaceTechnique {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for SurfaceTechnique {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        if let Some(&t) = Self::ALL.iter().find(|t| t.name() == s) {
            return Ok(t);
        }
        let known: Vec<&str> = Self::ALL.iter().map(|t| t.name()).collect();
        if Self::PLANNED.contains(&s) {
            return Err(Error::Unsupported(format!(
                "surface technique '{s}' is not implemented yet (available: {})",
                known.join(", ")
            )));
        }
        Err(Error::param(
            "surface technique",
            format!("'{s}' is not one of {}", known.join(", ")),
        ))
    }
}

/// Which fragment entry point a pipeline uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FragmentOutputs {
    /// Colour only.
    Color,
    /// Colour plus the evaluation targets (final UV, reads, normals).
    Aux,
}

/// One compiled form of the forward shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ShaderVariant {
    pub technique: SurfaceTechnique,
    /// Writes frag_depth (only meaningful for displacing techniques).
    pub write_depth: bool,
}

impl ShaderVariant {
    /// Every variant the renderer can ask for.
    pub fn all() -> Vec<ShaderVariant> {
        SurfaceTechnique::ALL
            .iter()
            .flat_map(|&technique| {
                [false, true]
                    .into_iter()
                    .map(move |write_depth| ShaderVariant {
                        technique,
                        write_depth,
                    })
            })
            .filter(|v| !v.write_depth || v.technique.displaces())
            .collect()
    }
}

/// The complete WGSL for one variant: the forward renderer with `TECHNIQUE`
/// fixed and every technique's function linked in.
pub fn shader_source(variant: ShaderVariant) -> String {
    let technique = variant.technique;
    let mut src = String::new();
    src.push_str(&format!(
        "// generated for surface technique '{}'\nconst TECHNIQUE: u32 = {}u;\n\n",
        technique.name(),
        technique.shader_id()
    ));
    let mut forward = include_str!("../render/forward.wgsl").to_string();
    if variant.write_depth {
        forward = forward
            .replace("//#DEPTH_FIELD", "@builtin(frag_depth) depth: f32,")
            .replace("//#DEPTH_WRITE", "out.depth = clip_depth(sh.world_pos);");
    }
    src.push_str(&forward);
    src.push('\n');
    src.push_str(include_str!("march.wgsl"));
    for t in SurfaceTechnique::ALL {
        src.push('\n');
        src.push_str(t.wgsl());
    }
    src.push_str("\nfn apply_surface(s: SurfaceInput) -> SurfaceOutput {\n");
    for t in SurfaceTechnique::ALL {
        src.push_str(&format!(
            "    if TECHNIQUE == {}u {{ return {}(s); }}\n",
            t.shader_id(),
            t.wgsl_fn()
        ));
    }
    src.push_str("    return surface_unchanged(s);\n}\n");
    src
}

/// Parses and validates a technique's shader with naga, as the GPU would
/// receive it. Errors carry naga's message.
pub fn validate_shader(variant: ShaderVariant) -> std::result::Result<(), String> {
    let technique = variant.technique;
    let src = shader_source(variant);
    let module = naga::front::wgsl::parse_str(&src)
        .map_err(|e| format!("{}: {}", technique, e.emit_to_string(&src)))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .map_err(|e| format!("{}: {}", technique, e.emit_to_string(&src)))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shader_variant_validates_with_naga() {
        let variants = ShaderVariant::all();
        assert!(variants.len() > SurfaceTechnique::ALL.len());
        for v in variants {
            if let Err(e) = validate_shader(v) {
                panic!("{e}");
            }
        }
    }

    #[test]
    fn every_shadow_shader_validates_with_naga() {
        let mut sources = vec![
            (
                "depth.wgsl".to_string(),
                include_str!("../shadow/depth.wgsl").to_string(),
            ),
            (
                "moments.wgsl".to_string(),
                crate::shadow::moments::moment_pass_source(),
            ),
        ];
        for radius in 0..=4 {
            for split in [false, true] {
                sources.push((
                    format!("blur.wgsl, radius {radius}, split {split}"),
                    crate::shadow::moments::blur_source(radius, split),
                ));
            }
        }
        for (name, src) in sources {
            let module = naga::front::wgsl::parse_str(&src)
                .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&src)));
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::empty(),
            )
            .validate(&module)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&src)));
        }
    }

    #[test]
    fn names_round_trip_and_planned_names_are_distinguished() {
        for &t in SurfaceTechnique::ALL {
            assert_eq!(t.name().parse::<SurfaceTechnique>().unwrap(), t);
        }
        assert!(matches!(
            "cone".parse::<SurfaceTechnique>(),
            Err(Error::Unsupported(_))
        ));
        assert!(matches!(
            "nope".parse::<SurfaceTechnique>(),
            Err(Error::InvalidParam { .. })
        ));
    }
}

#[cfg(test)]
mod param_tests {
    use super::*;

    #[test]
    fn presets_are_the_published_settings_and_valid() {
        let p = Preset::Policarpo2005.params();
        assert_eq!((p.max_steps, p.binary_steps), (32, 8));
        let t = Preset::Tatarchuk2006.params();
        assert_eq!((t.min_steps, t.max_steps, t.binary_steps), (8, 50, 0));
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
}
