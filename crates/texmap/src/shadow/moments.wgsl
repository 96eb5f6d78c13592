// Variance shadow maps (Donnelly & Lauritzen 2006) and exponential VSM
// (Lauritzen & McCool 2008): the moment pass (`mode` 1: VSM, 2: EVSM).

struct LightView {
    world_to_clip: mat4x4<f32>,
    // Perspective lights: position and 1 / far (w = 0: directional).
    light: vec4<f32>,
}

struct Object {
    model_to_world: mat4x4<f32>,
    normal_to_world: mat4x4<f32>,
    shadow_offset: vec4<f32>,
}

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
fn vs_moments(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> MomentVertex {
    let world = (object.model_to_world * vec4(position, 1.0)).xyz;
    let n = normalize((object.normal_to_world * vec4(normal, 0.0)).xyz + vec3(1e-12));
    var out: MomentVertex;
    out.world = world + n * object.shadow_offset.x;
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
    if moment.mode == 2u {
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

