//! [`TexmapSurface`]: texmap's surface techniques as an extension of Bevy's
//! `StandardMaterial`.

use crate::shaders::{FRAGMENT_SHADER, PREPASS_SHADER};
use crate::technique::Technique;
use crate::uniforms::{FrameUniform, MaterialUniform, ParamWords};
use crate::vertex_layout::{curved_main_pass, displaced_prepass, has_curvature};
use bevy::asset::{Asset, Handle};
use bevy::image::Image;
use bevy::math::{UVec2, Vec2};
use bevy::mesh::MeshVertexBufferLayoutRef;
use bevy::pbr::{
    ExtendedMaterial, MaterialExtension, MaterialExtensionKey, MaterialExtensionPipeline,
    MeshPipelineKey, StandardMaterial,
};
use bevy::reflect::Reflect;
use bevy::render::render_resource::{
    AsBindGroup, RenderPipelineDescriptor, SpecializedMeshPipelineError,
};
use bevy::shader::ShaderRef;
use texmap::surface::SurfaceParams;

/// Bevy's `StandardMaterial` with a texmap surface technique: what a scene
/// swaps `StandardMaterial` for.
pub type TexmapMaterial = ExtendedMaterial<StandardMaterial, TexmapSurface>;

/// Which way a height map's values run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect)]
pub enum HeightConvention {
    /// White is high (most height maps, texmap's default).
    #[default]
    Height,
    /// White is deep: Bevy's and Godot's depth maps.
    Depth,
}

/// What [`TexmapSurface::height_scale`] is measured in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect)]
pub enum HeightUnits {
    /// Texture widths, like `StandardMaterial::parallax_depth_scale`: the
    /// relief scales with the mesh (the shader turns it into world units
    /// with the surface's own size per UV unit).
    #[default]
    Uv,
    /// World units, as texmap's scene files give it. Maps baked at load
    /// then assume one world unit per UV unit.
    World,
}

/// The extension: a technique, its parameters and the height map it reads.
///
/// Bevy's PBR lighting shades the result: the technique changes the UV the
/// `StandardMaterial` is read at, the shading normal (where the
/// `StandardMaterial` has no normal map of its own, texmap's normal from
/// the heights), the point lit, and, with self-shadowing on, darkens the
/// direct light where the relief hides the light. The maps a technique
/// needs (a cone map, horizon maps, a maximum mipmap) and the height map's
/// mip chain are made when the height map loads, on Bevy's task pool, and
/// cached on disk as texmap's bakes are; until then the surface draws
/// flat. `relief-curved`'s quadrics are fitted when the mesh loads
/// ([`crate::curvature`]).
#[derive(Asset, AsBindGroup, Reflect, Debug, Clone)]
#[bind_group_data(TexmapKey)]
#[uniform(100, FrameUniform)]
#[uniform(101, MaterialUniform)]
pub struct TexmapSurface {
    pub technique: Technique,
    /// texmap's surface parameters (steps, self-shadowing, depth writes);
    /// `SurfaceParams::default()` are texmap's defaults, and
    /// `texmap::surface::Preset` gives the published sets.
    #[reflect(ignore)]
    pub params: SurfaceParams,
    /// The height (or depth) map as loaded; the shaders read a copy made at
    /// load, with white = high and a full mip chain.
    pub height_map: Option<Handle<Image>>,
    pub convention: HeightConvention,
    /// The height of 1.0, in [`TexmapSurface::height_units`].
    pub height_scale: f32,
    pub height_units: HeightUnits,
    /// Write the UV offset as colour (texmap's debug view `uv-offset`:
    /// 0.5 + 10 × offset in red and green), to compare with texmap's own
    /// renderer. Needs `Tonemapping::None` on the camera.
    pub debug_uv: bool,
    // Made at load from the fields above (leave them at their defaults):
    // the inputs they were made from, the heights the shaders read and
    // their size, and the baked maps, one field a binding of
    // `BAKED_BINDINGS`.
    #[reflect(ignore)]
    pub prepared: Option<crate::bake::BakeKey>,
    #[texture(102)]
    #[sampler(103)]
    pub heights: Option<Handle<Image>>,
    pub height_size: UVec2,
    #[texture(105)]
    pub cone_map: Option<Handle<Image>>,
    #[texture(106)]
    pub horizon_a_map: Option<Handle<Image>>,
    #[texture(107)]
    pub horizon_b_map: Option<Handle<Image>>,
    #[texture(108)]
    pub horizon_basis_a_map: Option<Handle<Image>>,
    #[texture(109)]
    pub horizon_basis_b_map: Option<Handle<Image>>,
    #[texture(110)]
    pub horizon_dist_a_map: Option<Handle<Image>>,
    #[texture(111)]
    pub horizon_dist_b_map: Option<Handle<Image>>,
    #[texture(112)]
    pub max_mip_map: Option<Handle<Image>>,
}

/// The baked maps the material binds, by texmap's map name: the WGSL module
/// `texmap::baked_maps` declares `<name>_tex` at each binding, and the
/// fields of [`TexmapSurface`] above carry the same numbers.
pub const BAKED_BINDINGS: &[(&str, u32)] = &[
    ("cone", 105),
    ("horizon_a", 106),
    ("horizon_b", 107),
    ("horizon_basis_a", 108),
    ("horizon_basis_b", 109),
    ("horizon_dist_a", 110),
    ("horizon_dist_b", 111),
    ("max_mip", 112),
];

impl Default for TexmapSurface {
    fn default() -> Self {
        TexmapSurface {
            technique: Technique::default(),
            params: SurfaceParams::default(),
            height_map: None,
            convention: HeightConvention::Height,
            height_scale: 0.1,
            height_units: HeightUnits::Uv,
            debug_uv: false,
            prepared: None,
            heights: None,
            height_size: UVec2::ONE,
            cone_map: None,
            horizon_a_map: None,
            horizon_b_map: None,
            horizon_basis_a_map: None,
            horizon_basis_b_map: None,
            horizon_dist_a_map: None,
            horizon_dist_b_map: None,
            max_mip_map: None,
        }
    }
}

impl TexmapSurface {
    /// `technique` over a height map (white = high) whose 1.0 is `scale`
    /// texture widths high.
    pub fn new(technique: Technique, height_map: Handle<Image>, scale: f32) -> Self {
        TexmapSurface {
            technique,
            height_map: Some(height_map),
            height_scale: scale,
            ..TexmapSurface::default()
        }
    }

    /// `technique` over a Bevy depth map (white = deep) with Bevy's
    /// `parallax_depth_scale`: what a `StandardMaterial`'s `depth_map`
    /// becomes.
    pub fn from_depth_map(technique: Technique, depth_map: Handle<Image>, scale: f32) -> Self {
        TexmapSurface {
            convention: HeightConvention::Depth,
            ..TexmapSurface::new(technique, depth_map, scale)
        }
    }

    /// The same surface with other parameters.
    pub fn with_params(self, params: SurfaceParams) -> Self {
        TexmapSurface { params, ..self }
    }

    /// Whether the maps made at load are there for the current inputs.
    pub fn is_prepared(&self) -> bool {
        self.prepared.is_some() && self.prepared == crate::bake::BakeKey::of(self)
    }

    /// The field of baked map `name`.
    pub(crate) fn baked_slot(&mut self, name: &str) -> Option<&mut Option<Handle<Image>>> {
        Some(match name {
            "cone" => &mut self.cone_map,
            "horizon_a" => &mut self.horizon_a_map,
            "horizon_b" => &mut self.horizon_b_map,
            "horizon_basis_a" => &mut self.horizon_basis_a_map,
            "horizon_basis_b" => &mut self.horizon_basis_b_map,
            "horizon_dist_a" => &mut self.horizon_dist_a_map,
            "horizon_dist_b" => &mut self.horizon_dist_b_map,
            "max_mip" => &mut self.max_mip_map,
            _ => return None,
        })
    }
}

impl From<&TexmapSurface> for FrameUniform {
    fn from(m: &TexmapSurface) -> Self {
        FrameUniform {
            height_scale: -1.0,
            normal_y_sign: 1.0,
            light_count: 0,
            debug_view: m.debug_uv as u32,
            surface: ParamWords::pack(&m.params),
        }
    }
}

impl From<&TexmapSurface> for MaterialUniform {
    fn from(m: &TexmapSurface) -> Self {
        let size = m.height_size.max(UVec2::ONE).as_vec2();
        MaterialUniform {
            height_texel: Vec2::ONE / size,
            height_scale: m.height_scale,
            normal_scale: 1.0,
            has_normal: 0,
            // Flat until the heights are prepared: they are white = high.
            has_height: m.heights.is_some() as u32,
            height_is_depth: 0,
            height_in_uv: (m.height_units == HeightUnits::Uv) as u32,
        }
    }
}

/// What a pipeline is specialised on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TexmapKey {
    pub technique: Technique,
    /// The main pass, the prepasses and the shadow maps write the
    /// displaced depth.
    pub write_depth: bool,
}

impl From<&TexmapSurface> for TexmapKey {
    fn from(m: &TexmapSurface) -> Self {
        let write_depth = m.params.write_depth && m.technique.texmap().displaces();
        TexmapKey {
            technique: m.technique,
            write_depth,
        }
    }
}

impl MaterialExtension for TexmapSurface {
    fn fragment_shader() -> ShaderRef {
        ShaderRef::Handle(FRAGMENT_SHADER)
    }

    fn prepass_fragment_shader() -> ShaderRef {
        ShaderRef::Handle(PREPASS_SHADER)
    }

    fn specialize(
        _pipeline: &MaterialExtensionPipeline,
        descriptor: &mut RenderPipelineDescriptor,
        layout: &MeshVertexBufferLayoutRef,
        key: MaterialExtensionKey<Self>,
    ) -> Result<(), SpecializedMeshPipelineError> {
        let k = key.bind_group_data;
        let prepass = descriptor
            .vertex
            .shader_defs
            .contains(&"PREPASS_PIPELINE".into());
        let deferred = key.mesh_key.contains(MeshPipelineKey::DEFERRED_PREPASS);
        let runs = if prepass {
            k.technique.prepass_technique()
        } else {
            k.technique
        };
        let mut write_depth = k.write_depth;
        if prepass {
            write_depth = k.write_depth && !deferred && displaced_prepass(descriptor, layout)?;
        } else if runs == Technique::ReliefCurved && has_curvature(descriptor, layout) {
            curved_main_pass(descriptor, layout)?;
        }
        if let Some(fragment) = descriptor.fragment.as_mut() {
            fragment.shader_defs.push(runs.shader_def().into());
            if write_depth {
                fragment.shader_defs.push("TEXMAP_WRITE_DEPTH".into());
            }
            if k.write_depth {
                fragment.shader_defs.push("TEXMAP_PREPASS_DEPTH".into());
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every map a technique reads has a binding and a field.
    #[test]
    fn every_baked_map_is_bound() {
        let mut m = TexmapSurface::default();
        for &t in Technique::ALL {
            for map in t.texmap().descriptor().needs.baked_maps {
                assert!(
                    BAKED_BINDINGS.iter().any(|(n, _)| *n == map.name),
                    "{}",
                    map.name
                );
                assert!(m.baked_slot(map.name).is_some(), "{}", map.name);
            }
        }
        let mut bindings: Vec<u32> = BAKED_BINDINGS.iter().map(|b| b.1).collect();
        bindings.dedup();
        assert_eq!(bindings.len(), BAKED_BINDINGS.len());
    }

    #[test]
    fn depth_writes_only_for_displacing_techniques() {
        let m = TexmapSurface::default();
        assert!(TexmapKey::from(&m).write_depth);
        let no = TexmapSurface {
            params: SurfaceParams {
                write_depth: false,
                ..SurfaceParams::default()
            },
            ..TexmapSurface::default()
        };
        assert!(!TexmapKey::from(&no).write_depth);
    }
}
