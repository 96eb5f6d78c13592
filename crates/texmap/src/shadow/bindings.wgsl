#define_import_path texmap::shadow_bindings

// What every shadow filter reads: the lookup uniform and the maps of bind
// group 3 of the forward pass (`shadow::pass` fills them), where a receiver
// falls in a layer (`ShadowCoord`), and the moment helpers.

#import texmap::shared::FilterParams

struct ShadowParams {
    world_to_clip: array<mat4x4<f32>, 8>,
    // The inverse of each `world_to_clip`.
    clip_to_world: array<mat4x4<f32>, 8>,
    // View depth where each layer ends.
    split_far: array<vec4<f32>, 2>,
    // World width of a texel of each layer.
    texel_world: array<vec4<f32>, 2>,
    layers: u32,
    debug_splits: u32,
    // In texels.
    normal_offset: f32,
    resolution: f32,
    // Perspective lights: far plane, and position with SHADOW_LIGHT_SPOT or
    // SHADOW_LIGHT_POINT in `light.w`; directional lights: the unit
    // direction toward the light, and SHADOW_LIGHT_DIRECTIONAL.
    light_far: f32,
    // Share of each split's depth range over which it fades into the next.
    split_blend: f32,
    // 1: a point or spot light's map drawn in the camera's post-perspective
    // space (psm): texel from the Jacobian, map depth compared.
    projective: u32,
    // How much the light widens a penumbra per unit of occluder-receiver
    // distance: 2 tan(θ/2) for a sun of angular diameter θ; a point or spot
    // light's diameter, to divide by the occluder's distance from it.
    light_size: f32,
    light: vec4<f32>,
    // World point -> view depth of the camera the splits were cut for.
    split_depth: vec4<f32>,
    // The scene's bounds (xyz): no caster lies outside them.
    bounds_min: vec4<f32>,
    bounds_max: vec4<f32>,
    // The filter's own parameters (see its WGSL).
    filter_params: FilterParams,
}

@group(3) @binding(0) var<uniform> shadow: ShadowParams;
@group(3) @binding(1) var shadow_map: texture_depth_2d_array;
@group(3) @binding(2) var shadow_bilinear: sampler_comparison;
@group(3) @binding(3) var shadow_moments: texture_2d_array<f32>;
@group(3) @binding(4) var moment_sampler: sampler;

// Where a receiver falls in one layer of the shadow map.
struct ShadowCoord {
    uv: vec2<f32>,
    // The depth to compare: the map's for depth maps and directional moment
    // maps, distance / far for moment maps of perspective lights.
    depth: f32,
    inside: bool,
    // Screen-space gradients of `uv`, taken in uniform control flow, for
    // trilinear or anisotropic filtering.
    duvdx: vec2<f32>,
    duvdy: vec2<f32>,
    // Screen-space gradients of `depth`, taken with those of `uv`.
    ddepth: vec2<f32>,
    // The receiver, moved by its normal offset, in world space.
    world: vec3<f32>,
    // The world widths of a map texel at `world`, along the map's u and v.
    texel: vec2<f32>,
}

// Chebyshev's one-sided bound (Donnelly & Lauritzen 2006):
// p_max = s^2 / (s^2 + (t - mu)^2) for t > mu, with s^2 at least `min_var`.
fn chebyshev(mu: f32, mu2: f32, t: f32, min_var: f32) -> f32 {
    if t <= mu {
        return 1.0;
    }
    let variance = max(mu2 - mu * mu, min_var);
    let d = t - mu;
    return variance / (variance + d * d);
}

// Light-bleeding reduction (Lauritzen 2007): linstep(amount, 1, p).
fn reduce_bleeding(p: f32, amount: f32) -> f32 {
    return clamp((p - amount) / (1.0 - amount), 0.0, 1.0);
}
