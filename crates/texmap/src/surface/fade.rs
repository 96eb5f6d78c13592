//! Distance fading: beyond `fade-texels` height-map texels a pixel or
//! `fade-distance` world units from the eye, a technique fades to normal
//! mapping, and past twice that it no longer runs (`fade_weight`,
//! `fade_surface` in `api.wgsl`). Every technique that marches or
//! self-shadows fades; the generated module `texmap::apply_surface` wraps
//! its entry point, for texmap's renderer and texmap-bevy alike.
//!
//! Cost: two uniform tests a pixel when off; where it has faded, one
//! normal fetch instead of the technique. Where it breaks: the relief
//! flattens across the fade band, which moves silhouettes and
//! self-shadows there.

use super::SurfaceDescriptor;

/// Whether `d` fades with distance: it marches or self-shadows.
pub fn fades(d: &SurfaceDescriptor) -> bool {
    d.displaces || d.self_shadows
}

/// The items of `texmap::surface_api` that [`apply_body`] calls.
pub const APPLY_IMPORTS: &str =
    "SurfaceInput, SurfaceOutput, surface_unchanged, fade_weight, faded_surface, fade_surface";

/// The statements of `apply_surface(s)` that run `d`'s entry point, faded
/// with distance where it fades.
pub fn apply_body(d: &SurfaceDescriptor) -> String {
    let entry = d.entry;
    if !fades(d) {
        return format!("    return {entry}(s);\n");
    }
    format!(
        "    let fade = fade_weight(s);\n\
         \x20   if fade >= 1.0 {{\n\
         \x20       return faded_surface(s);\n\
         \x20   }}\n\
         \x20   return fade_surface(s, {entry}(s), fade);\n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::params::FADE_PARAMS;
    use crate::surface::SurfaceTechnique;

    /// A technique lists the fading parameters exactly when it fades, so
    /// that the command line, the viewer and `info` offer them.
    #[test]
    fn techniques_that_fade_list_the_fade_parameters() {
        for t in SurfaceTechnique::ALL {
            let d = t.descriptor();
            for p in FADE_PARAMS {
                let listed = d.params.iter().any(|q| q.name == p.name);
                assert_eq!(listed, fades(d), "{} {}", t.name(), p.name);
            }
        }
        assert!(!fades(SurfaceTechnique::NORMAL.descriptor()));
        assert!(fades(SurfaceTechnique::CONE.descriptor()));
    }

    #[test]
    fn only_fading_techniques_get_the_wrapper() {
        assert_eq!(
            apply_body(SurfaceTechnique::NORMAL.descriptor()),
            "    return surface_normal(s);\n"
        );
        let cone = apply_body(SurfaceTechnique::CONE.descriptor());
        assert!(
            cone.contains("fade_surface(s, surface_cone(s), fade)"),
            "{cone}"
        );
    }
}
