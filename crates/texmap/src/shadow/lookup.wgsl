#define_import_path texmap::shadow_lookup

// The shadow lookup: which map layer a receiver falls in, its normal
// offset, and the filters (hard, PCF, VSM, EVSM). Bind group 3 of the
// forward pass; `shadow::pass` fills it.

#import texmap::shared::{SHADOW_NONE, SHADOW_HARD, SHADOW_PCF, SHADOW_VSM, SHADOW_EVSM, SHADOW_LIGHT_DIRECTIONAL, SHADOW_LIGHT_SPOT, SHADOW_LIGHT_POINT}

struct ShadowParams {
    world_to_clip: array<mat4x4<f32>, 8>,
    // View depth where each layer ends.
    split_far: array<vec4<f32>, 2>,
    // World width of a texel of each layer.
    texel_world: array<vec4<f32>, 2>,
    // SHADOW_*: the filter (the shader reads LOOKUP_MODE, the same).
    mode: u32,
    layers: u32,
    kernel: u32,
    debug_splits: u32,
    // In texels.
    normal_offset: f32,
    resolution: f32,
    // VSM / EVSM: light-bleeding reduction, minimum variance, EVSM
    // exponents, and whether VSM moments are split into two halves each.
    bleed: f32,
    min_variance: f32,
    exponents: vec2<f32>,
    split_moments: u32,
    // Perspective lights: far plane, and position with SHADOW_LIGHT_SPOT or
    // SHADOW_LIGHT_POINT in w; directional lights: the unit direction
    // toward the light, and SHADOW_LIGHT_DIRECTIONAL.
    light_far: f32,
    light: vec4<f32>,
    // Share of each split's depth range over which it fades into the next.
    split_blend: f32,
    // 1: a point or spot light's map drawn in the camera's post-perspective
    // space (psm): texel from the Jacobian, map depth compared.
    projective: u32,
    pad_c: f32,
    pad_d: f32,
    // World point -> view depth of the camera the splits were cut for.
    split_depth: vec4<f32>,
}

// The filter, fixed per shader variant (`shadow::ShadowLookup`): lavapipe
// runs both sides of a branch on a uniform, so every filter would cost.
const LOOKUP_MODE: u32 = #{SHADOW_MODE}u;

@group(3) @binding(0) var<uniform> shadow: ShadowParams;
@group(3) @binding(1) var shadow_map: texture_depth_2d_array;
@group(3) @binding(2) var shadow_bilinear: sampler_comparison;
@group(3) @binding(3) var shadow_moments: texture_2d_array<f32>;
@group(3) @binding(4) var moment_sampler: sampler;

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

// Light-bleeding reduction: linstep(amount, 1, p).
fn reduce_bleeding(p: f32) -> f32 {
    return clamp((p - shadow.bleed) / (1.0 - shadow.bleed), 0.0, 1.0);
}

fn moment_visibility(m: vec4<f32>, depth: f32) -> f32 {
    if LOOKUP_MODE == SHADOW_VSM {
        if shadow.split_moments != 0u {
            return reduce_bleeding(chebyshev(m.x + m.y, m.z + m.w, depth, shadow.min_variance));
        }
        return reduce_bleeding(chebyshev(m.x, m.y, depth, shadow.min_variance));
    }
    // EVSM (Lauritzen & McCool 2008): both warps, the smaller bound.
    let d = depth * 2.0 - 1.0;
    let pos = exp(shadow.exponents.x * d);
    let neg = -exp(-shadow.exponents.y * d);
    let var_pos = shadow.min_variance * pow(shadow.exponents.x * pos, 2.0);
    let var_neg = shadow.min_variance * pow(shadow.exponents.y * neg, 2.0);
    let p = min(chebyshev(m.x, m.y, pos, var_pos), chebyshev(m.z, m.w, neg, var_neg));
    return reduce_bleeding(p);
}

fn shadow_layer(view_depth: f32) -> u32 {
    var layer = 0u;
    for (var i = 0u; i + 1u < shadow.layers; i = i + 1u) {
        if view_depth > shadow.split_far[i / 4u][i % 4u] {
            layer = i + 1u;
        }
    }
    return layer;
}

// Where a receiver falls in one layer of the shadow map.
struct ShadowCoord {
    uv: vec2<f32>,
    // The depth to compare: the map's for depth maps and directional moment
    // maps, distance / far for moment maps of perspective lights.
    depth: f32,
    inside: bool,
}

// The world-space width of the larger side of the texel of map `m` at
// `p`: from the rows of the projection's Jacobian, exact for orthographic
// and warped (lispsm, psm) maps alike.
fn projected_texel(m: mat4x4<f32>, p: vec3<f32>) -> f32 {
    let q = m * vec4(p, 1.0);
    let row_x = vec3(m[0].x, m[1].x, m[2].x);
    let row_y = vec3(m[0].y, m[1].y, m[2].y);
    let row_w = vec3(m[0].w, m[1].w, m[2].w);
    let gx = length(row_x - (q.x / q.w) * row_w) / abs(q.w);
    let gy = length(row_y - (q.y / q.w) * row_w) / abs(q.w);
    return 2.0 / (shadow.resolution * max(min(gx, gy), 1e-20));
}

fn shadow_coord(p: vec3<f32>, n: vec3<f32>, layer: u32, kind: u32) -> ShadowCoord {
    var texel: f32;
    var to_light = shadow.light.xyz;
    if kind != SHADOW_LIGHT_DIRECTIONAL {
        to_light = normalize(shadow.light.xyz - p);
    }
    if kind != SHADOW_LIGHT_DIRECTIONAL && shadow.projective == 0u {
        // Perspective maps store texel width at distance 1.
        texel = shadow.texel_world[layer / 4u][layer % 4u] * distance(p, shadow.light.xyz);
    } else {
        texel = projected_texel(shadow.world_to_clip[layer], p);
    }
    // Normal-offset bias (Holbert 2011), scaled by 1 - N.L: none on
    // surfaces facing the light, where there is no acne to fight, full at
    // grazing, where acne starts; less light leaks under occluders.
    let cos_l = clamp(dot(n, to_light), 0.0, 1.0);
    let offset_p = p + n * (shadow.normal_offset * texel * (1.0 - cos_l));
    let q = shadow.world_to_clip[layer] * vec4(offset_p, 1.0);
    let ndc = q.xyz / q.w;
    var c: ShadowCoord;
    c.uv = vec2(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    c.inside = all(c.uv >= vec2(0.0)) && all(c.uv <= vec2(1.0)) && ndc.z <= 1.0;
    c.depth = ndc.z;
    if LOOKUP_MODE >= SHADOW_VSM && kind != SHADOW_LIGHT_DIRECTIONAL && shadow.projective == 0u {
        c.depth = distance(offset_p, shadow.light.xyz) / shadow.light_far;
    }
    return c;
}

// Visibility from one layer; `duvdx`, `duvdy` are the gradients of `c.uv`
// for the moment map's trilinear filtering.
fn layer_visibility(c: ShadowCoord, layer: u32, duvdx: vec2<f32>, duvdy: vec2<f32>) -> f32 {
    if !c.inside {
        return 1.0;
    }
    if LOOKUP_MODE >= SHADOW_VSM {
        let m = textureSampleGrad(shadow_moments, moment_sampler, c.uv, layer, duvdx, duvdy);
        return moment_visibility(m, c.depth);
    }
    if LOOKUP_MODE == SHADOW_HARD {
        // One nearest texel: the bilinear comparison at a texel centre weighs
        // that texel alone (GL allows one sampler per texture and no depth
        // textureLoad, so there is no separate nearest sampler).
        let centre = (floor(c.uv * shadow.resolution) + 0.5) / shadow.resolution;
        return textureSampleCompareLevel(shadow_map, shadow_bilinear, centre, layer, c.depth);
    }
    // PCF: kernel x kernel bilinear comparison taps with tent weights.
    let r = i32(shadow.kernel / 2u);
    let step = 1.0 / shadow.resolution;
    var sum = 0.0;
    var weight = 0.0;
    for (var j = -r; j <= r; j = j + 1) {
        for (var i = -r; i <= r; i = i + 1) {
            let w = f32(r + 1 - abs(i)) * f32(r + 1 - abs(j));
            sum = sum + w * textureSampleCompareLevel(shadow_map, shadow_bilinear, c.uv + vec2(f32(i), f32(j)) * step, layer, c.depth);
            weight = weight + w;
        }
    }
    return sum / weight;
}

// Visibility of the shadow-mapped light at `p` (1 = lit). The receiver is
// moved along its normal by `normal_offset` texels first (normal-offset
// bias). Splits pick their layer by view depth (in the camera the splits
// were cut for) and, with `split_blend`, fade into the next split over the
// last part of their depth range; point lights pick the cube face of the
// direction (`focus::cube_face`).
fn shadow_visibility(p: vec3<f32>, n: vec3<f32>) -> f32 {
    if LOOKUP_MODE == SHADOW_NONE {
        return 1.0;
    }
    let view_depth = dot(shadow.split_depth, vec4(p, 1.0));
    let kind = u32(shadow.light.w);
    let layer = layer_at(p);
    let c = shadow_coord(p, n, layer, kind);
    // Gradients taken while control flow is still uniform.
    let duvdx = dpdx(c.uv);
    let duvdy = dpdy(c.uv);
    var v = layer_visibility(c, layer, duvdx, duvdy);
#ifdef SPLIT_BLEND
    if shadow.split_blend > 0.0 && shadow.layers > 1u {
        let next = min(layer + 1u, shadow.layers - 1u);
        let c2 = shadow_coord(p, n, next, kind);
        let d2x = dpdx(c2.uv);
        let d2y = dpdy(c2.uv);
        let far = shadow.split_far[layer / 4u][layer % 4u];
        var near = 0.0;
        if layer > 0u {
            near = shadow.split_far[(layer - 1u) / 4u][(layer - 1u) % 4u];
        }
        let band = max((far - near) * shadow.split_blend, 1e-6);
        let w = clamp((view_depth - (far - band)) / band, 0.0, 1.0);
        if next != layer && w > 0.0 {
            v = mix(v, layer_visibility(c2, next, d2x, d2y), w);
        }
    }
#endif
    return v;
}

// The map layer the receiver at `p` reads: its split under a directional
// light, its cube face under a point light, else 0.
fn layer_at(p: vec3<f32>) -> u32 {
    let kind = u32(shadow.light.w);
    if kind == SHADOW_LIGHT_DIRECTIONAL {
        return shadow_layer(dot(shadow.split_depth, vec4(p, 1.0)));
    } else if kind == SHADOW_LIGHT_POINT && shadow.projective == 0u {
        return cube_face(p - shadow.light.xyz);
    }
    return 0u;
}

// For the debug views: where `p` falls in its map, in texels (x, y), the
// world width of that texel (z), and 1 in w inside the map (0 outside or
// without shadows). Call in uniform control flow.
fn shadow_texel_at(p: vec3<f32>) -> vec4<f32> {
    if LOOKUP_MODE == SHADOW_NONE {
        return vec4(0.0);
    }
    let kind = u32(shadow.light.w);
    let layer = layer_at(p);
    let c = shadow_coord(p, vec3(0.0), layer, kind);
    var texel: f32;
    if kind != SHADOW_LIGHT_DIRECTIONAL && shadow.projective == 0u {
        texel = shadow.texel_world[layer / 4u][layer % 4u] * distance(p, shadow.light.xyz);
    } else {
        texel = projected_texel(shadow.world_to_clip[layer], p);
    }
    return vec4(c.uv * shadow.resolution, texel, select(0.0, 1.0, c.inside));
}

fn cube_face(d: vec3<f32>) -> u32 {
    let a = abs(d);
    if a.x >= a.y && a.x >= a.z {
        return select(1u, 0u, d.x > 0.0);
    }
    if a.y >= a.z {
        return select(3u, 2u, d.y > 0.0);
    }
    return select(5u, 4u, d.z > 0.0);
}

fn split_tint(p: vec3<f32>) -> vec3<f32> {
    let colors = array<vec3<f32>, 8>(
        vec3(1.0, 0.35, 0.35), vec3(0.35, 1.0, 0.35), vec3(0.35, 0.5, 1.0), vec3(1.0, 1.0, 0.35),
        vec3(1.0, 0.35, 1.0), vec3(0.35, 1.0, 1.0), vec3(1.0, 0.7, 0.3), vec3(0.7, 0.7, 0.7));
    return colors[layer_at(p) % 8u];
}

