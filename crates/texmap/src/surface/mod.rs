//! Surface-detail techniques.
//!
//! Each technique is a [`SurfaceDescriptor`] in its own file beside this
//! module (`pom.rs`), whose WGSL function `surface_<name>(SurfaceInput) ->
//! SurfaceOutput` sits beside it (`pom.wgsl`), and its entry in
//! [`SurfaceTechnique::ALL`]. The renderer, the command line, the gallery and
//! the evaluations find techniques and their parameters there; a technique
//! made elsewhere (a test, an application) renders through
//! [`SurfaceTechnique::custom`].
//!
//! | technique | cost (height reads) | artifacts | source |
//! |---|---|---|---|
//! | `flat` | 0 | no detail | — |
//! | `bump` | 4 + derivatives | no parallax, flat silhouettes | Blinn 1978 |
//! | `normal` | 0 (1 normal fetch) | no parallax, flat silhouettes; needs a tangent frame | Peercy et al. 1997 |
//! | `horizon` | ≤ 6 (1 normal + 14 map fetches; baked horizons and distances) | Welsh's parallax; several occluders interpolated between 8 directions | Max 1988; Sloan & Cohen 2000; Welsh 2004 |
//! | `parallax` | 1 | smears at grazing angles | Kaneko et al. 2001 |
//! | `parallax-limited` | 1 | relief too flat at oblique angles | Welsh 2004 |
//! | `steep` | ≤ max_steps | stair-stepping, missed thin features | linear search baseline |
//! | `relief` | ≤ max_steps + binary_steps (+ shadow) | thin features missed | Policarpo et al. 2005 |
//! | `pom` | ≤ max_steps (+ 10 for shadow) | rounded corners | Tatarchuk 2006 |
//! | `relief-curved` | relief's | thin features missed; quadric without xy term | Oliveira & Policarpo 2005 |
//! | `cone` | 1 a step, ≤ cone_steps, + binary_steps (+ shadow; baked cone map) | sub-texel features stepped over | Policarpo & Oliveira 2007 |
//! | `qdm` | 1 a node or cell visited, ≤ qdm_steps (+ shadow; baked maximum mipmap) | none from sampling; aliases far away (full-resolution reads) | Tevs et al. 2008; Drobot 2009 |

pub mod at_load;
mod bump;
pub mod cone;
pub mod descriptor;
pub mod fade;
mod flat;
pub mod horizon;
mod normal;
mod parallax;
mod parallax_limited;
pub mod param_block;
pub mod params;
mod pom;
pub mod qdm;
mod relief;
mod relief_curved;
mod steep;

pub use descriptor::{
    BakeFn, BakedMap, Baker, MapUse, Needs, Param, ParamKind, ParamValue, SurfaceDescriptor,
    VertexAttribute, FIRST_BAKED_BINDING,
};
pub use params::{Preset, SurfaceParams};

/// The WGSL module `texmap::surface_api`: `SurfaceInput`, `SurfaceOutput`
/// and the height- and normal-map reads. It imports `texmap::forward_bindings`
/// (`frame`, `material`, the maps and sampler), which the renderer and
/// texmap-bevy each define for their own bindings.
pub const API_WGSL: &str = include_str!("api.wgsl");

/// The WGSL module `texmap::surface_march`: the ray-march helpers.
pub const MARCH_WGSL: &str = include_str!("march.wgsl");

use crate::{Error, Result};

/// A surface-detail technique: a handle to its [`SurfaceDescriptor`].
/// Techniques compare and hash by name.
#[derive(Clone, Copy)]
pub struct SurfaceTechnique(&'static SurfaceDescriptor);

impl SurfaceTechnique {
    pub const FLAT: SurfaceTechnique = SurfaceTechnique(&flat::FLAT);
    pub const BUMP: SurfaceTechnique = SurfaceTechnique(&bump::BUMP);
    pub const NORMAL: SurfaceTechnique = SurfaceTechnique(&normal::NORMAL);
    pub const HORIZON: SurfaceTechnique = SurfaceTechnique(&horizon::HORIZON);
    pub const PARALLAX: SurfaceTechnique = SurfaceTechnique(&parallax::PARALLAX);
    pub const PARALLAX_LIMITED: SurfaceTechnique =
        SurfaceTechnique(&parallax_limited::PARALLAX_LIMITED);
    pub const STEEP: SurfaceTechnique = SurfaceTechnique(&steep::STEEP);
    pub const RELIEF: SurfaceTechnique = SurfaceTechnique(&relief::RELIEF);
    pub const POM: SurfaceTechnique = SurfaceTechnique(&pom::POM);
    pub const CONE: SurfaceTechnique = SurfaceTechnique(&cone::CONE);
    pub const RELIEF_CURVED: SurfaceTechnique = SurfaceTechnique(&relief_curved::RELIEF_CURVED);
    pub const QDM: SurfaceTechnique = SurfaceTechnique(&qdm::QDM);

    /// Every built-in technique, in presentation order.
    pub const ALL: &'static [SurfaceTechnique] = &[
        Self::FLAT,
        Self::BUMP,
        Self::NORMAL,
        Self::HORIZON,
        Self::PARALLAX,
        Self::PARALLAX_LIMITED,
        Self::STEEP,
        Self::RELIEF,
        Self::POM,
        Self::CONE,
        Self::RELIEF_CURVED,
        Self::QDM,
    ];

    /// A technique described outside this crate.
    pub const fn custom(descriptor: &'static SurfaceDescriptor) -> SurfaceTechnique {
        SurfaceTechnique(descriptor)
    }

    pub fn descriptor(self) -> &'static SurfaceDescriptor {
        self.0
    }

    /// The stable command-line name.
    pub fn name(self) -> &'static str {
        self.0.about.name
    }

    /// One line for reports.
    pub fn description(self) -> &'static str {
        self.0.about.description
    }

    /// The paper the technique follows.
    pub fn citation(self) -> &'static str {
        self.0.about.citation
    }

    /// Whether the technique casts rays into the height field (and so moves
    /// the point seen below the polygon).
    pub fn displaces(self) -> bool {
        self.0.displaces
    }

    /// Whether the technique computes self-shadowing.
    pub fn self_shadows(self) -> bool {
        self.0.self_shadows
    }

    /// The parameters it reads.
    pub fn params(self) -> &'static [&'static Param] {
        self.0.params
    }

    /// Whether the published [`Preset`]s apply: they set the adaptive
    /// search's step counts, which techniques reading `min-steps` use.
    pub fn takes_presets(self) -> bool {
        self.params()
            .iter()
            .any(|p| p.name == params::MIN_STEPS.name)
    }

    /// Every parameter any built-in technique reads, each once, in the
    /// order [`params::ALL_PARAMS`] gives.
    pub fn all_params() -> Vec<&'static Param> {
        params::ALL_PARAMS
            .iter()
            .copied()
            .filter(|p| {
                Self::ALL
                    .iter()
                    .any(|t| t.params().iter().any(|q| q.name == p.name))
            })
            .collect()
    }
}

impl PartialEq for SurfaceTechnique {
    fn eq(&self, other: &Self) -> bool {
        self.0.about.name == other.0.about.name
    }
}

impl Eq for SurfaceTechnique {}

impl std::hash::Hash for SurfaceTechnique {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.0.about.name.hash(state)
    }
}

impl PartialOrd for SurfaceTechnique {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for SurfaceTechnique {
    /// Built-in techniques in presentation order, then others by name.
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        let rank = |t: &Self| Self::ALL.iter().position(|a| a == t).unwrap_or(usize::MAX);
        (rank(self), self.0.about.name).cmp(&(rank(other), other.0.about.name))
    }
}

impl std::fmt::Debug for SurfaceTechnique {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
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
        Err(Error::param(
            "surface technique",
            format!("'{s}' is not one of {}", known.join(", ")),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_are_refused() {
        for &t in SurfaceTechnique::ALL {
            assert_eq!(t.name().parse::<SurfaceTechnique>().unwrap(), t);
            assert_eq!(
                format!("surface_{}", t.name().replace('-', "_")),
                t.descriptor().entry
            );
        }
        assert!(matches!(
            "nope".parse::<SurfaceTechnique>(),
            Err(Error::InvalidParam { .. })
        ));
    }

    #[test]
    fn every_param_a_technique_reads_is_listed_once() {
        let all = SurfaceTechnique::all_params();
        for t in SurfaceTechnique::ALL {
            for p in t.params() {
                assert!(all.iter().any(|q| q.name == p.name), "{}", p.name);
            }
        }
        let mut names: Vec<_> = all.iter().map(|p| p.name).collect();
        names.dedup();
        assert_eq!(names.len(), all.len());
    }
}
