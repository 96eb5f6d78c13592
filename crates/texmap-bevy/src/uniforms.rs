//! The uniforms of `shaders/bindings.wgsl`, as Bevy's `AsBindGroup` derive
//! writes them (bindings 100 and 101 of the material group).

use bevy::math::{UVec4, Vec2};
use bevy::render::render_resource::ShaderType;
use texmap::surface::param_block::{self, PARAM_WORDS};
use texmap::surface::SurfaceParams;

/// texmap's surface parameter block (`texmap::surface_params::SurfaceParams`
/// in WGSL, one 32-bit word a parameter), as four vectors: the same 64
/// bytes, in a type `ShaderType` lays out without array strides.
#[derive(Clone, Copy, Debug, Default, PartialEq, ShaderType)]
pub struct ParamWords {
    a: UVec4,
    b: UVec4,
    c: UVec4,
    d: UVec4,
}

impl ParamWords {
    pub fn pack(params: &SurfaceParams) -> Self {
        let w = param_block::pack(params);
        let v = |i: usize| UVec4::new(w[i], w[i + 1], w[i + 2], w[i + 3]);
        ParamWords {
            a: v(0),
            b: v(4),
            c: v(8),
            d: v(12),
        }
    }
}

const _: () = assert!(PARAM_WORDS == 16, "ParamWords holds 16 words");

/// WGSL `Frame` of `shaders/bindings.wgsl`.
#[derive(Clone, Copy, Debug, PartialEq, ShaderType)]
pub struct FrameUniform {
    pub height_scale: f32,
    pub normal_y_sign: f32,
    pub light_count: u32,
    pub debug_view: u32,
    pub surface: ParamWords,
}

/// WGSL `MaterialParams` of `shaders/bindings.wgsl`.
#[derive(Clone, Copy, Debug, PartialEq, ShaderType)]
pub struct MaterialUniform {
    pub height_texel: Vec2,
    pub height_scale: f32,
    pub normal_scale: f32,
    pub has_normal: u32,
    pub has_height: u32,
    pub height_is_depth: u32,
    pub height_in_uv: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sizes the WGSL structs have: the frame's parameter block starts
    /// at byte 16 and holds 16 words.
    #[test]
    fn uniforms_have_the_wgsl_sizes() {
        assert_eq!(FrameUniform::min_size().get(), 16 + 4 * PARAM_WORDS as u64);
        assert_eq!(MaterialUniform::min_size().get(), 32);
    }

    #[test]
    fn parameters_land_in_their_words() {
        let p = SurfaceParams {
            cone_steps: 77,
            ..SurfaceParams::default()
        };
        let words = ParamWords::pack(&p);
        let block = param_block::pack(&p);
        let flat = [words.a, words.b, words.c, words.d]
            .iter()
            .flat_map(|v| v.to_array())
            .collect::<Vec<_>>();
        assert_eq!(flat, block);
        assert!(flat.contains(&77));
    }
}
