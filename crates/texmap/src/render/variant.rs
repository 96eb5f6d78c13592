//! The forward shader's variants ([`ShaderVariant`]): which technique,
//! depth output, shadow lookup and material kind a pipeline is compiled for,
//! and how each is composed from `render/forward.wgsl`, the forward
//! bindings and surface API modules, the technique's WGSL and the shadow
//! lookup's modules.

use crate::surface::{SurfaceTechnique, FIRST_BAKED_BINDING};
use crate::Result;

/// Which fragment entry point a pipeline uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FragmentOutputs {
    /// Colour only.
    Color,
    /// Colour through a debug view (`render::DebugView`, pssm split tints).
    Debug,
    /// Colour plus the evaluation targets (final UV, reads, normals).
    Aux,
}

/// One compiled form of the forward shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ShaderVariant {
    pub technique: SurfaceTechnique,
    /// Writes frag_depth (only meaningful for displacing techniques).
    pub write_depth: bool,
    /// The shadow filter the lookup is compiled for.
    pub lookup: crate::shadow::ShadowLookup,
    /// The material has a normal map (def NORMAL_MAP): shading normals come
    /// from it, else from the height map's gradient. A shader def, not a
    /// uniform, since lavapipe runs both sides of a branch (5% of cone's
    /// frame on the parallax demo).
    pub normal_map: bool,
}

impl ShaderVariant {
    /// Every variant the renderer can ask for.
    pub fn all() -> Vec<ShaderVariant> {
        SurfaceTechnique::ALL
            .iter()
            .flat_map(|&technique| {
                [false, true].into_iter().flat_map(move |write_depth| {
                    crate::shadow::ShadowLookup::all()
                        .into_iter()
                        .flat_map(move |lookup| {
                            [false, true].map(|normal_map| ShaderVariant {
                                technique,
                                write_depth,
                                lookup,
                                normal_map,
                            })
                        })
                })
            })
            .filter(|v| !v.write_depth || v.technique.displaces())
            .collect()
    }
}

/// The forward shader for one variant: `render/forward.wgsl` composed with
/// the forward bindings, the surface API and march helpers, the technique's
/// WGSL as the module `texmap::technique`, its baked maps (group 2, from
/// binding 5) as `texmap::baked_maps`, the generated surface parameters and
/// the shadow lookup's modules.
pub fn compose_variant(variant: ShaderVariant) -> Result<crate::shader::Composed> {
    compose_variant_from(variant, None)
}

/// The WGSL files of the forward shader's own modules, under the crate's
/// `src/`, in dependency order, with their built-in text.
const FORWARD_MODULES: &[(&str, &str)] = &[
    ("render/bindings.wgsl", include_str!("bindings.wgsl")),
    ("surface/api.wgsl", crate::surface::API_WGSL),
    ("surface/march.wgsl", crate::surface::MARCH_WGSL),
];

/// [`compose_variant`] with the WGSL read from `dir`, the crate's `src/`
/// (shader hot reload): `render/forward.wgsl`, the modules of
/// [`FORWARD_MODULES`], the technique's `surface/<name>.wgsl` (dashes as
/// underscores; a technique whose file is not there keeps its descriptor's
/// WGSL) and the shared modules.
pub fn compose_variant_from(
    variant: ShaderVariant,
    dir: Option<&std::path::Path>,
) -> Result<crate::shader::Composed> {
    use crate::shader::{source, Module};
    let d = variant.technique.descriptor();
    let own = format!("surface/{}.wgsl", d.about.name.replace('-', "_"));
    let technique_src = match dir {
        Some(dir) if dir.join(&own).is_file() => source(Some(dir), &own, d.wgsl)?,
        _ => d.wgsl.to_string(),
    };
    let mut modules = vec![crate::surface::param_block::shader_module()];
    for (file, built_in) in FORWARD_MODULES {
        modules.push(Module {
            file: file.to_string(),
            source: source(dir, file, built_in)?,
        });
    }
    modules.push(Module {
        file: "baked maps (generated)".into(),
        source: baked_maps_module(d),
    });
    modules.push(Module {
        file: own.clone(),
        source: format!("#define_import_path texmap::technique\n{technique_src}"),
    });
    modules.push(Module {
        file: "apply_surface (generated)".into(),
        source: format!(
            "#define_import_path texmap::apply_surface\n\
             #import texmap::surface_api::{{{}}}\n\
             #import texmap::technique::{}\n\
             fn apply_surface(s: SurfaceInput) -> SurfaceOutput {{\n{}}}\n",
            crate::surface::fade::APPLY_IMPORTS,
            d.entry,
            crate::surface::fade::apply_body(d)
        ),
    });
    modules.extend(variant.lookup.modules(dir)?);
    let src = source(dir, "render/forward.wgsl", include_str!("forward.wgsl"))?;
    let mut defs = variant.lookup.defs();
    if variant.write_depth {
        defs.push("WRITE_DEPTH".into());
    }
    if variant.normal_map {
        defs.push("NORMAL_MAP".into());
    }
    let defs: Vec<&str> = defs.iter().map(String::as_str).collect();
    crate::shader::compose_with(
        &format!("forward.wgsl + {}", d.about.name),
        &src,
        &defs,
        dir,
        &modules,
    )
}

/// The module `texmap::baked_maps`: each baked map `m` the technique reads,
/// bound as `m_tex` in group 2 from [`FIRST_BAKED_BINDING`].
fn baked_maps_module(d: &crate::surface::SurfaceDescriptor) -> String {
    let mut src = String::from("#define_import_path texmap::baked_maps\n");
    for (i, map) in d.needs.baked_maps.iter().enumerate() {
        src.push_str(&format!(
            "@group(2) @binding({}) var {}_tex: texture_2d<f32>;\n",
            FIRST_BAKED_BINDING + i as u32,
            map.name
        ));
    }
    src
}

/// Composes and validates a technique's shader with naga, as the GPU would
/// receive it. Errors carry naga's message.
pub fn validate_shader(variant: ShaderVariant) -> std::result::Result<(), String> {
    let composed = compose_variant(variant).map_err(|e| e.to_string())?;
    composed.validate().map(|_| ())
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

    /// GL rejects object labels of 256 bytes or more (GL_MAX_LABEL_LENGTH),
    /// with an error on stderr for each: a variant's shader label, and its
    /// description in the pipeline's, stay well under that.
    #[test]
    fn shader_labels_fit_gl() {
        for v in ShaderVariant::all() {
            let shader = compose_variant(v).unwrap().label;
            assert!(shader.len() < 192, "{} bytes: {shader}", shader.len());
            let variant = format!("{v:?}");
            assert!(variant.len() < 160, "{} bytes: {variant}", variant.len());
        }
    }
}
