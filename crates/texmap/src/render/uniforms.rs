//! The forward pass's uniform blocks as Rust mirrors of
//! `render/bindings.wgsl` (a naga layout test checks each), and how a frame
//! and a material fill them. The surface parameters' block is packed and
//! checked by `surface::param_block`.

use super::settings::RenderSettings;
use crate::scene::Light;
use crate::surface::param_block::{self, ParamBlock};
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};

pub(super) const MAX_LIGHTS: usize = 4;

pub(super) const OBJECT_STRIDE: u64 = 256;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct GpuLight {
    pub(super) vector: [f32; 4],
    pub(super) color: [f32; 4],
    /// Spot lights: the unit direction it shines and cos(outer angle).
    pub(super) cone: [f32; 4],
    /// Spot lights: 1 / (cos inner − cos outer).
    pub(super) cone_scale: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct FrameUniform {
    pub(super) world_to_clip: [[f32; 4]; 4],
    pub(super) world_to_view: [[f32; 4]; 4],
    pub(super) eye: [f32; 4],
    pub(super) ambient: [f32; 4],
    pub(super) light_count: u32,
    pub(super) debug_view: u32,
    /// Every material's height scale (negative: each material's own).
    pub(super) height_scale: f32,
    pub(super) normal_y_sign: f32,
    pub(super) lights: [GpuLight; MAX_LIGHTS],
    /// The surface parameters, packed from their descriptors.
    pub(super) surface: ParamBlock,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct ObjectUniform {
    pub(super) model_to_world: [[f32; 4]; 4],
    pub(super) normal_to_world: [[f32; 4]; 4],
    /// x: the depth of the object's relief (its material's height scale),
    /// y: 1 where the material has a height map; the shadow passes push
    /// such casters to the bottom of their relief for displacing
    /// techniques (`LightView.caster`).
    pub(super) shadow_offset: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct MaterialUniform {
    pub(super) base_color: [f32; 4],
    pub(super) height_texel: [f32; 2],
    pub(super) height_scale: f32,
    pub(super) normal_scale: f32,
    pub(super) specular: f32,
    pub(super) shininess: f32,
    pub(super) uv_scale: f32,
    pub(super) _pad: f32,
    pub(super) has_base: u32,
    pub(super) has_normal: u32,
    pub(super) has_height: u32,
    pub(super) height_is_depth: u32,
}

pub(super) fn mat4_cols(m: Mat4) -> [[f32; 4]; 4] {
    m.to_cols_array_2d()
}

/// The eye as the shaders take it: a point (w = 1) for a perspective
/// camera; for an orthographic one the direction toward the viewer (w = 0),
/// the same at every pixel.
pub(super) fn eye_uniform(camera: &crate::scene::Camera) -> [f32; 4] {
    match camera.orthographic {
        Some(_) => (-camera.forward()).extend(0.0).to_array(),
        None => camera.eye.extend(1.0).to_array(),
    }
}

pub(super) fn frame_uniform(s: &RenderSettings) -> FrameUniform {
    let aspect = s.width as f32 / s.height as f32;
    let mut lights = [GpuLight::zeroed(); MAX_LIGHTS];
    for (slot, l) in lights.iter_mut().zip(&s.lights) {
        *slot = match *l {
            Light::Directional {
                direction, color, ..
            } => GpuLight {
                vector: [direction.x, direction.y, direction.z, 0.0],
                color: [color.x, color.y, color.z, 0.0],
                ..GpuLight::zeroed()
            },
            Light::Point {
                position,
                color,
                range,
                ..
            } => GpuLight {
                vector: [position.x, position.y, position.z, 1.0],
                color: [color.x, color.y, color.z, range],
                ..GpuLight::zeroed()
            },
            Light::Spot {
                position,
                direction,
                color,
                range,
                inner_angle,
                outer_angle,
                ..
            } => {
                let d = direction.normalize_or(Vec3::NEG_Y);
                let (cos_inner, cos_outer) = (inner_angle.cos(), outer_angle.cos());
                GpuLight {
                    vector: [position.x, position.y, position.z, 2.0],
                    color: [color.x, color.y, color.z, range],
                    cone: [d.x, d.y, d.z, cos_outer],
                    cone_scale: [1.0 / (cos_inner - cos_outer).max(1e-3), 0.0, 0.0, 0.0],
                }
            }
        };
    }
    FrameUniform {
        world_to_clip: mat4_cols(s.camera.world_to_clip(aspect)),
        world_to_view: mat4_cols(s.camera.world_to_view()),
        eye: eye_uniform(&s.camera),
        ambient: s.ambient.extend(0.0).to_array(),
        light_count: s.lights.len().min(MAX_LIGHTS) as u32,
        debug_view: s.debug_view.id(),
        height_scale: s.height_scale.unwrap_or(-1.0),
        normal_y_sign: if s.flip_normal_y { -1.0 } else { 1.0 },
        lights,
        surface: param_block::pack(&s.surface),
    }
}

pub(super) fn material_uniform(m: &crate::scene::Material) -> MaterialUniform {
    let (hw, hh) = m
        .height_map
        .as_ref()
        .map(|h| (h.width, h.height))
        .unwrap_or((1, 1));
    MaterialUniform {
        base_color: m.base_color.to_array(),
        height_texel: [1.0 / hw as f32, 1.0 / hh as f32],
        height_scale: m.height_scale,
        normal_scale: m.normal_scale,
        specular: m.specular,
        shininess: m.shininess.max(1.0),
        uv_scale: m.uv_scale,
        _pad: 0.0,
        has_base: m.base_color_texture.is_some() as u32,
        has_normal: m.normal_texture.is_some() as u32,
        has_height: m.height_map.is_some() as u32,
        height_is_depth: (m.height_convention == crate::scene::HeightConvention::Depth) as u32,
    }
}

#[cfg(test)]
mod layout_tests {
    use super::*;

    /// Every uniform struct the forward pass writes has naga's layout of
    /// its WGSL twin in `render/bindings.wgsl` or `shader/shared.wgsl`: size and every field's offset.
    #[test]
    pub(super) fn forward_uniforms_match_their_wgsl_structs() {
        let forward =
            crate::render::variant::compose_variant(crate::render::variant::ShaderVariant {
                technique: crate::surface::SurfaceTechnique::POM,
                write_depth: true,
                lookup: Default::default(),
                normal_map: false,
            })
            .unwrap();
        crate::shader::assert_layout!(
            forward,
            "GpuLight",
            GpuLight,
            [vector, color, cone, cone_scale]
        );
        crate::shader::assert_layout!(
            forward,
            "Frame",
            FrameUniform,
            [
                world_to_clip,
                world_to_view,
                eye,
                ambient,
                light_count,
                debug_view,
                lights,
                surface
            ]
        );
        crate::shader::assert_layout!(
            forward,
            "Object",
            ObjectUniform,
            [model_to_world, normal_to_world, shadow_offset]
        );
        crate::shader::assert_layout!(
            forward,
            "MaterialParams",
            MaterialUniform,
            [
                base_color,
                height_texel,
                height_scale,
                normal_scale,
                specular,
                shininess,
                uv_scale,
                has_base,
                has_normal,
                has_height,
                height_is_depth
            ]
        );
    }
}
