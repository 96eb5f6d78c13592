// The moment pass of moment shadow filters (`shadow::filters`, whose
// `MomentMap` supplies the moments of one depth, composed in as
// `texmap::moment_filter`): casters rasterised from the light, each
// fragment's moments stored.

#import texmap::shared::{Object, LightView, VertexIn, FilterParams, caster_position}
#import texmap::moment_filter::filter_moments

struct MomentParams {
    // The filter's parameters, as the lookup reads them.
    filter_params: FilterParams,
}

@group(0) @binding(0) var<uniform> light: LightView;
@group(1) @binding(0) var<uniform> object: Object;
@group(2) @binding(0) var<uniform> moment: MomentParams;

struct MomentVertex {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
}

// Perspective lights: the distance to the light over far, linear in the
// distance as Chebyshev's bound wants.
@vertex
fn vs_moments_distance(v: VertexIn) -> MomentVertex {
    var out: MomentVertex;
    out.world = caster_position(object, v, light.caster);
    out.clip = light.world_to_clip * vec4(out.world, 1.0);
    return out;
}

@fragment
fn fs_moments_distance(v: MomentVertex) -> @location(0) vec4<f32> {
    let depth = distance(v.world, light.light.xyz) * light.light.w;
    return filter_moments(depth, moment.filter_params);
}

// Directional lights and projective maps: the map's own depth, with no
// world position to interpolate (on lavapipe that took about a quarter
// off `city`'s moment pass).
@vertex
fn vs_moments_depth(v: VertexIn) -> @builtin(position) vec4<f32> {
    return light.world_to_clip * vec4(caster_position(object, v, light.caster), 1.0);
}

@fragment
fn fs_moments_depth(@builtin(position) clip: vec4<f32>) -> @location(0) vec4<f32> {
    return filter_moments(clip.z, moment.filter_params);
}
