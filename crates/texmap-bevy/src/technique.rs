//! Which of texmap's surface techniques a material uses.

use bevy::reflect::Reflect;
use texmap::surface::SurfaceTechnique;

/// A texmap surface technique that texmap-bevy draws. Each is texmap's
/// own WGSL and descriptor (`texmap::surface`); its doc comment there says
/// what it costs and where it breaks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect)]
pub enum Technique {
    /// Relaxed cone stepping (Policarpo & Oliveira 2007), with hard
    /// self-shadows; bakes a cone map at load.
    #[default]
    Cone,
    /// Relief mapping (Policarpo et al. 2005): linear then binary search,
    /// hard self-shadows.
    Relief,
    /// Parallax occlusion mapping (Tatarchuk 2006), soft self-shadows.
    Pom,
    /// Horizon mapping (Max 1988; Sloan & Cohen 2000) with offset-limited
    /// parallax (Welsh 2004); bakes horizon maps at load.
    Horizon,
    /// Quadtree displacement mapping (Tevs, Ihrke & Seidel 2008; Drobot
    /// 2009): an exact trace over a maximum mipmap, hard self-shadows;
    /// bakes the maximum mipmap at load.
    Qdm,
    /// Relief mapping over per-vertex quadrics (Oliveira & Policarpo
    /// 2005): curved silhouettes, where rays that leave the relief are
    /// discarded. The quadrics are fitted when the mesh loads
    /// ([`crate::curvature`]); a mesh without them draws as `Relief`.
    ReliefCurved,
}

impl Technique {
    pub const ALL: &'static [Technique] = &[
        Technique::Cone,
        Technique::Relief,
        Technique::Pom,
        Technique::Horizon,
        Technique::Qdm,
        Technique::ReliefCurved,
    ];

    /// texmap's name for it (`texmap render --surface NAME`).
    pub fn name(self) -> &'static str {
        self.texmap().name()
    }

    /// texmap's descriptor of it.
    pub fn texmap(self) -> SurfaceTechnique {
        match self {
            Technique::Cone => SurfaceTechnique::CONE,
            Technique::Relief => SurfaceTechnique::RELIEF,
            Technique::Pom => SurfaceTechnique::POM,
            Technique::Horizon => SurfaceTechnique::HORIZON,
            Technique::Qdm => SurfaceTechnique::QDM,
            Technique::ReliefCurved => SurfaceTechnique::RELIEF_CURVED,
        }
    }

    /// The technique named `name`, if texmap-bevy draws it.
    pub fn from_name(name: &str) -> Option<Technique> {
        Technique::ALL.iter().copied().find(|t| t.name() == name)
    }

    /// The shader def that selects it in `texmap::apply_surface`.
    pub fn shader_def(self) -> String {
        format!("TEXMAP_TECHNIQUE_{}", self.ident().to_uppercase())
    }

    /// The technique its prepasses (the depth prepass, the shadow maps)
    /// run to write the displaced depth: its own, except `relief` for
    /// `pom` and `relief-curved`, relief's intersection of the same height
    /// field (without `relief-curved`'s silhouettes). Mesa 22.3's lavapipe
    /// crashes, inside the driver at draw time, drawing a prepass that
    /// writes the depth `pom`'s march reaches, even with the rest of `pom`
    /// cut away; `relief`'s, from the same march refined by its binary
    /// search, it draws.
    pub fn prepass_technique(self) -> Technique {
        match self {
            Technique::Pom | Technique::ReliefCurved => Technique::Relief,
            t => t,
        }
    }

    /// Its name as a WGSL identifier (dashes as underscores).
    pub(crate) fn ident(self) -> String {
        self.name().replace('-', "_")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_texmaps() {
        for &t in Technique::ALL {
            assert_eq!(Technique::from_name(t.name()), Some(t));
            assert!(t.name().parse::<SurfaceTechnique>().is_ok());
        }
        assert_eq!(Technique::Cone.shader_def(), "TEXMAP_TECHNIQUE_CONE");
        assert_eq!(Technique::from_name("flat"), None);
    }
}
