#define_import_path texmap::forward_bindings

// The forward pass's uniform structs and bindings, which the forward shader
// and every surface technique import. Each uniform struct mirrors a Rust
// struct of `render/uniforms.rs`, whose layout test checks sizes and offsets.

#import texmap::shared::Object
#import texmap::surface_params::SurfaceParams

// What a shaded light is (`GpuLight.vector.w`).
const LIGHT_DIRECTIONAL: f32 = 0.0;
const LIGHT_POINT: f32 = 1.0;
const LIGHT_SPOT: f32 = 2.0;

const MAX_LIGHTS: u32 = 4u;

struct GpuLight {
    // xyz: travel direction (directional) or position (point, spot); w: the
    // kind, LIGHT_*.
    vector: vec4<f32>,
    // rgb: colour * intensity; a: range (point and spot lights).
    color: vec4<f32>,
    // Spot lights: the direction it shines, cos(outer angle).
    cone: vec4<f32>,
    // Spot lights: x = 1 / (cos inner - cos outer).
    cone_scale: vec4<f32>,
}

struct Frame {
    world_to_clip: mat4x4<f32>,
    world_to_view: mat4x4<f32>,
    // A point (w = 1), or toward the viewer for an orthographic camera (w = 0).
    eye: vec4<f32>,
    ambient: vec4<f32>,
    light_count: u32,
    // render::DebugView: 0 shades, others draw one quantity.
    debug_view: u32,
    // The height scale of every material (negative: each material's own).
    height_scale: f32,
    // -1 flips the green channel of normal maps (DirectX convention).
    normal_y_sign: f32,
    lights: array<GpuLight, 4>,
    // One word per surface parameter (surface/param_block.rs).
    surface: SurfaceParams,
}

struct MaterialParams {
    base_color: vec4<f32>,
    height_texel: vec2<f32>,
    height_scale: f32,
    normal_scale: f32,
    specular: f32,
    shininess: f32,
    uv_scale: f32,
    pad_a: f32,
    has_base: u32,
    has_normal: u32,
    has_height: u32,
    height_is_depth: u32,
}

@group(0) @binding(0) var<uniform> frame: Frame;
@group(1) @binding(0) var<uniform> object: Object;
@group(2) @binding(0) var<uniform> material: MaterialParams;
@group(2) @binding(1) var base_tex: texture_2d<f32>;
@group(2) @binding(2) var normal_tex: texture_2d<f32>;
@group(2) @binding(3) var height_tex: texture_2d<f32>;
@group(2) @binding(4) var tex_sampler: sampler;
