//! texmap's WGSL as Bevy shader libraries. texmap's surface API, march
//! helpers and each technique are registered under the import paths texmap
//! composes them with (`texmap::surface_api`, …), beside this crate's
//! `texmap::forward_bindings` (the same names, in Bevy's material group)
//! and two generated modules: `texmap::baked_maps` and
//! `texmap::apply_surface`, which calls the technique a shader def picks.
//! Bevy composes them with naga_oil, as texmap's renderer does.

use crate::material::BAKED_BINDINGS;
use crate::technique::Technique;
use bevy::asset::{uuid_handle, Assets, Handle};
use bevy::prelude::{App, Resource};
use bevy::shader::Shader;
use texmap::surface::fade::{apply_body, APPLY_IMPORTS};

/// The material's fragment shader (`shaders/surface.wgsl`).
pub const FRAGMENT_SHADER: Handle<Shader> = uuid_handle!("5d0f4b5e-3c1a-4e55-9a43-6f2d1c7e8b90");

/// Its prepass fragment shader (`shaders/prepass.wgsl`).
pub const PREPASS_SHADER: Handle<Shader> = uuid_handle!("a3c2e7f1-0b6d-4f8e-9c5a-2d7b1e4f6a08");

/// The fragment shader's source.
pub const FRAGMENT_WGSL: &str = include_str!("shaders/surface.wgsl");

/// The prepass fragment shader's source.
pub const PREPASS_WGSL: &str = include_str!("shaders/prepass.wgsl");

/// `texmap_bevy::input`: Bevy's vertex output as texmap's `SurfaceInput`
/// (it imports Bevy's own modules, so it is not in [`libraries`]).
pub const INPUT_WGSL: &str = include_str!("shaders/input.wgsl");

/// Strong handles to the libraries, so that they stay loaded.
#[derive(Resource)]
pub struct TexmapShaderLibraries(pub Vec<Handle<Shader>>);

/// Every library, as (file name for messages, source with its
/// `#define_import_path`).
pub fn libraries() -> Vec<(String, String)> {
    let mut libs = vec![
        (
            "texmap/surface_params.wgsl (generated)".to_string(),
            texmap::surface::param_block::wgsl_module(),
        ),
        (
            "texmap-bevy/shaders/bindings.wgsl".to_string(),
            include_str!("shaders/bindings.wgsl").to_string(),
        ),
        (
            "texmap/surface/api.wgsl".to_string(),
            texmap::surface::API_WGSL.to_string(),
        ),
        (
            "texmap/surface/march.wgsl".to_string(),
            texmap::surface::MARCH_WGSL.to_string(),
        ),
        (
            "texmap-bevy baked maps (generated)".to_string(),
            baked_maps_module(),
        ),
    ];
    for &t in Technique::ALL {
        let d = t.texmap().descriptor();
        libs.push((
            format!("texmap/surface/{}.wgsl", t.ident()),
            format!(
                "#define_import_path texmap::technique_{}\n{}",
                t.ident(),
                d.wgsl
            ),
        ));
    }
    libs.push((
        "texmap-bevy apply_surface (generated)".to_string(),
        apply_surface_module(),
    ));
    libs
}

/// `texmap::baked_maps`: each map of [`BAKED_BINDINGS`] as `<name>_tex`.
fn baked_maps_module() -> String {
    let mut src = String::from("#define_import_path texmap::baked_maps\n");
    for (name, binding) in BAKED_BINDINGS {
        src.push_str(&format!(
            "@group(#{{MATERIAL_BIND_GROUP}}) @binding({binding}) var {name}_tex: texture_2d<f32>;\n"
        ));
    }
    src
}

/// `texmap::apply_surface`: the technique that `TEXMAP_TECHNIQUE_<NAME>`
/// selects, else the surface unchanged.
fn apply_surface_module() -> String {
    let mut imports = String::new();
    // One body whichever def is set: #ifdef A … #else #ifdef B … #endif
    // #endif; each is texmap's own (with its distance fading).
    let mut calls = String::new();
    for &t in Technique::ALL {
        let def = t.shader_def();
        let d = t.texmap().descriptor();
        imports.push_str(&format!(
            "#ifdef {def}\n#import texmap::technique_{}::{}\n#endif\n",
            t.ident(),
            d.entry
        ));
        calls.push_str(&format!(
            "#ifdef {def}\n#ifdef PREPASS_PIPELINE\n    return {}(s);\n#else\n{}#endif\n#else\n",
            d.entry,
            apply_body(d)
        ));
    }
    calls.push_str("    return surface_unchanged(s);\n");
    calls.push_str(&"#endif\n".repeat(Technique::ALL.len()));
    format!(
        "#define_import_path texmap::apply_surface\n\
         #import texmap::surface_api::{{{APPLY_IMPORTS}}}\n\
         {imports}\
         fn apply_surface(s: SurfaceInput) -> SurfaceOutput {{\n\
         {calls}}}\n"
    )
}

/// Adds the libraries and the fragment shader to Bevy's shader assets.
pub fn register(app: &mut App) {
    let mut shaders = app.world_mut().resource_mut::<Assets<Shader>>();
    let handles: Vec<Handle<Shader>> = libraries()
        .into_iter()
        .map(|(path, source)| shaders.add(Shader::from_wgsl(source, path)))
        .collect();
    let mut handles: Vec<Handle<Shader>> = handles;
    handles.push(shaders.add(Shader::from_wgsl(
        INPUT_WGSL,
        "texmap-bevy/shaders/input.wgsl",
    )));
    let fragment = Shader::from_wgsl(FRAGMENT_WGSL, "texmap-bevy/shaders/surface.wgsl");
    let prepass = Shader::from_wgsl(PREPASS_WGSL, "texmap-bevy/shaders/prepass.wgsl");
    // Fixed ids cannot be refused.
    let _ = shaders.insert(&FRAGMENT_SHADER, fragment);
    let _ = shaders.insert(&PREPASS_SHADER, prepass);
    app.insert_resource(TexmapShaderLibraries(handles));
}

#[cfg(test)]
mod tests {
    use super::*;
    use naga_oil::compose::{
        ComposableModuleDescriptor, Composer, NagaModuleDescriptor, ShaderDefValue, ShaderLanguage,
        ShaderType,
    };
    use std::collections::HashMap;

    /// A fragment entry that calls the technique, in place of Bevy's PBR
    /// modules (which only Bevy's asset server holds).
    const PROBE: &str = "\
#import texmap::surface_api::{SurfaceInput, height_lod_from}
#import texmap::apply_surface::apply_surface
#import texmap::forward_bindings::{frame, material, frame_uniform, material_uniform}
@fragment
fn probe(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    frame = frame_uniform;
    material = material_uniform;
    var s: SurfaceInput;
    s.uv = uv;
    s.duvdx = dpdx(uv);
    s.duvdy = dpdy(uv);
    s.normal = vec3(0.0, 0.0, 1.0);
    s.to_eye = normalize(vec3(0.3, 0.0, 1.0));
    s.eye_distance = 2.0;
    s.to_light = normalize(vec3(0.0, 0.5, 1.0));
    s.grad_u = vec3(1.0, 0.0, 0.0);
    s.grad_v = vec3(0.0, 1.0, 0.0);
    s.height_lod = height_lod_from(s.duvdx, s.duvdy);
    let out = apply_surface(s);
    return vec4(out.uv, out.depth, out.self_shadow);
}
";

    fn compose(def: Option<&str>) -> Result<naga::Module, String> {
        let mut defs =
            HashMap::from([("MATERIAL_BIND_GROUP".to_string(), ShaderDefValue::UInt(3))]);
        if let Some(d) = def {
            defs.insert(d.to_string(), ShaderDefValue::Bool(true));
        }
        let mut composer = Composer::default();
        for (path, source) in libraries() {
            let added = composer.add_composable_module(ComposableModuleDescriptor {
                source: &source,
                file_path: &path,
                language: ShaderLanguage::Wgsl,
                shader_defs: defs.clone(),
                ..Default::default()
            });
            if let Err(e) = added {
                return Err(format!("{path}: {}", e.emit_to_string(&composer)));
            }
        }
        let module = composer.make_naga_module(NagaModuleDescriptor {
            source: PROBE,
            file_path: "probe.wgsl",
            shader_type: ShaderType::Wgsl,
            shader_defs: defs,
            ..Default::default()
        });
        module.map_err(|e| e.emit_to_string(&composer))
    }

    /// texmap's WGSL for every technique composes against this crate's
    /// bindings, and naga validates it as Bevy's would.
    #[test]
    fn every_technique_composes_with_the_adapter() {
        for def in Technique::ALL
            .iter()
            .map(|t| Some(t.shader_def()))
            .chain([None])
        {
            let module = compose(def.as_deref()).unwrap_or_else(|e| panic!("{def:?}: {e}"));
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::all(),
            )
            .validate(&module)
            .unwrap_or_else(|e| panic!("{def:?}: {e:?}"));
        }
    }

    #[test]
    fn apply_surface_returns_once_whatever_is_defined() {
        let src = apply_surface_module();
        // A technique's import, its body, and the prepass's unfaded call.
        assert_eq!(src.matches("#ifdef").count(), 3 * Technique::ALL.len());
        assert_eq!(src.matches("#endif").count(), 3 * Technique::ALL.len());
        assert!(src.contains("fade_surface(s, surface_cone(s), fade)"));
    }
}
