//! Materials: base colour, normal map, height map and baked maps.

pub use crate::maps::{HeightConvention, HeightMap, RgbaImage};
use glam::Vec4;
use std::sync::Arc;

/// A Blinn-Phong material.
#[derive(Clone, Debug)]
pub struct Material {
    pub name: String,
    /// Linear base colour, multiplied with the texture.
    pub base_color: Vec4,
    pub base_color_texture: Option<Arc<RgbaImage>>,
    /// Tangent-space normal map in the glTF convention (green = +V).
    pub normal_texture: Option<Arc<RgbaImage>>,
    /// Scales the normal map's XY, as glTF's `normalTexture.scale`.
    pub normal_scale: f32,
    pub height_map: Option<Arc<HeightMap>>,
    pub height_convention: HeightConvention,
    /// Height of a white texel in world units (for bump: the slope scale).
    pub height_scale: f32,
    /// Specular colour strength and Blinn-Phong exponent.
    pub specular: f32,
    pub shininess: f32,
    /// UV repeat applied to every texture lookup.
    pub uv_scale: f32,
    pub double_sided: bool,
    /// Maps baked from the height field for the techniques that read them
    /// (horizon, basis, cone maps), by the name the technique's descriptor
    /// gives ([`crate::surface::BakedMap`]); linear RGBA.
    pub baked: std::collections::BTreeMap<String, Arc<RgbaImage>>,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            name: String::new(),
            base_color: Vec4::ONE,
            base_color_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            height_map: None,
            height_convention: HeightConvention::Height,
            height_scale: 0.05,
            specular: 0.3,
            shininess: 32.0,
            uv_scale: 1.0,
            double_sided: false,
            baked: Default::default(),
        }
    }
}
