// Variance shadow maps (Donnelly & Lauritzen 2006) and exponential VSM
// (Lauritzen & McCool 2008): the moment pass (`mode`: SHADOW_VSM or SHADOW_EVSM).

#import texmap::shared::{Object, LightView, VertexIn, caster_position, SHADOW_EVSM}
#import texmap::split_moments::split_moments

struct MomentParams {
    // EVSM exponents (positive, negative); depth range mapping for VSM.
    exponents: vec2<f32>,
    // 1: 16-bit vsm, each moment stored as a rounded half and its residual.
    split: u32,
    mode: u32,
}

@group(0) @binding(0) var<uniform> light: LightView;
@group(1) @binding(0) var<uniform> object: Object;
@group(2) @binding(0) var<uniform> moment: MomentParams;

struct MomentVertex {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
}

@vertex
fn vs_moments(v: VertexIn) -> MomentVertex {
    var out: MomentVertex;
    out.world = caster_position(object, v);
    out.clip = light.world_to_clip * vec4(out.world, 1.0);
    return out;
}


@fragment
fn fs_moments(v: MomentVertex) -> @location(0) vec4<f32> {
    // Directional lights: the map's depth. Perspective lights: distance to
    // the light over far, linear in the distance as Chebyshev's bound wants.
    var depth = v.clip.z;
    if light.light.w > 0.0 {
        depth = distance(v.world, light.light.xyz) * light.light.w;
    }
    if moment.mode == SHADOW_EVSM {
        let d = depth * 2.0 - 1.0;
        let pos = exp(moment.exponents.x * d);
        let neg = -exp(-moment.exponents.y * d);
        return vec4(pos, pos * pos, neg, neg * neg);
    }
    let m = vec2(depth, depth * depth);
    if moment.split != 0u {
        return split_moments(m);
    }
    return vec4(m, 0.0, 0.0);
}

