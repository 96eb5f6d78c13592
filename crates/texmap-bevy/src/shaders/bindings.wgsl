#define_import_path texmap::forward_bindings

// texmap's forward bindings as texmap-bevy binds them: the names texmap's
// surface techniques import (`frame`, `material`, the height and normal
// maps, the sampler), in Bevy's material group from binding 100 (0 to 99
// are StandardMaterial's). texmap's own renderer defines the same names in
// its render/bindings.wgsl. The uniforms mirror src/uniforms.rs.
//
// `frame` and `material` are per-pixel copies of the uniforms, which the
// fragment shader fills before it calls the technique: the light a pixel
// self-shadows toward is found per pixel among Bevy's lights, and a height
// scale in UV units is turned into world units with the surface's own
// world size per UV unit.

#import texmap::surface_params::SurfaceParams

struct Frame {
    // Negative: each material's own height scale (always, here).
    height_scale: f32,
    // -1 flips the green channel of normal maps (unused: Bevy reads them).
    normal_y_sign: f32,
    // 1 where a light was found to self-shadow toward.
    light_count: u32,
    // 1: write the UV offset as colour (texmap's debug view `uv-offset`).
    debug_view: u32,
    surface: SurfaceParams,
}

struct MaterialParams {
    height_texel: vec2<f32>,
    // The height of 1.0: in map widths where height_in_uv is 1 (Bevy's
    // parallax_depth_scale), else in world units.
    height_scale: f32,
    normal_scale: f32,
    has_normal: u32,
    has_height: u32,
    height_is_depth: u32,
    height_in_uv: u32,
}

@group(#{MATERIAL_BIND_GROUP}) @binding(100) var<uniform> frame_uniform: Frame;
@group(#{MATERIAL_BIND_GROUP}) @binding(101) var<uniform> material_uniform: MaterialParams;
@group(#{MATERIAL_BIND_GROUP}) @binding(102) var height_tex: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(103) var tex_sampler: sampler;
// Declared for texmap's surface API, which reads it only under the shader
// def NORMAL_MAP; here Bevy's StandardMaterial reads the normal map.
@group(#{MATERIAL_BIND_GROUP}) @binding(104) var normal_tex: texture_2d<f32>;

var<private> frame: Frame;
var<private> material: MaterialParams;
