#define_import_path texmap::shadow_lookup

// The shadow lookup's shared part: which map layer a receiver falls in, its
// normal offset and coordinates; the filter (`shadow::filters`, composed in
// as `texmap::shadow_filter`) turns those into visibility. Compiled with the
// def SHADOWS where a frame has shadows, and MOMENT_MAP where its filter
// reads a moment map.

#import texmap::shared::{SHADOW_LIGHT_DIRECTIONAL, SHADOW_LIGHT_SPOT, SHADOW_LIGHT_POINT}
#import texmap::shadow_bindings::{shadow, ShadowCoord}
#import texmap::shadow_filter::filter_visibility

fn shadow_layer(view_depth: f32) -> u32 {
    var layer = 0u;
    for (var i = 0u; i + 1u < shadow.layers; i = i + 1u) {
        if view_depth > shadow.split_far[i / 4u][i % 4u] {
            layer = i + 1u;
        }
    }
    return layer;
}

// The world-space widths of the texel of map `m` at `p` along the map's u
// and v (a fitted map's texels need not be square: on `poles` one side is
// 2.5 times the other): from the rows of the projection's Jacobian, exact
// for orthographic and warped (lispsm, psm) maps alike.
fn projected_texels(m: mat4x4<f32>, p: vec3<f32>) -> vec2<f32> {
    let q = m * vec4(p, 1.0);
    let row_x = vec3(m[0].x, m[1].x, m[2].x);
    let row_y = vec3(m[0].y, m[1].y, m[2].y);
    let row_w = vec3(m[0].w, m[1].w, m[2].w);
    let gx = length(row_x - (q.x / q.w) * row_w) / abs(q.w);
    let gy = length(row_y - (q.y / q.w) * row_w) / abs(q.w);
    return 2.0 / (shadow.resolution * max(vec2(gx, gy), vec2(1e-20)));
}

fn shadow_coord(p: vec3<f32>, n: vec3<f32>, layer: u32, kind: u32) -> ShadowCoord {
    var texels: vec2<f32>;
    var to_light = shadow.light.xyz;
    if kind != SHADOW_LIGHT_DIRECTIONAL {
        to_light = normalize(shadow.light.xyz - p);
    }
    if kind != SHADOW_LIGHT_DIRECTIONAL && shadow.projective == 0u {
        // Perspective maps store texel width at distance 1.
        texels = vec2(shadow.texel_world[layer / 4u][layer % 4u] * distance(p, shadow.light.xyz));
    } else {
        texels = projected_texels(shadow.world_to_clip[layer], p);
    }
    let texel = max(texels.x, texels.y);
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
    c.world = offset_p;
    c.texel = texels;
#ifdef MOMENT_MAP
    if kind != SHADOW_LIGHT_DIRECTIONAL && shadow.projective == 0u {
        c.depth = distance(offset_p, shadow.light.xyz) / shadow.light_far;
    }
#endif
    return c;
}

// Visibility from one layer, by the filter.
fn layer_visibility(c: ShadowCoord, layer: u32) -> f32 {
    if !c.inside {
        return 1.0;
    }
    return filter_visibility(c, layer);
}

// Visibility of the shadow-mapped light at `p` (1 = lit). The receiver is
// moved along its normal by `normal_offset` texels first (normal-offset
// bias). Splits pick their layer by view depth (in the camera the splits
// were cut for) and, with `split_blend`, fade into the next split over the
// last part of their depth range; point lights pick the cube face of the
// direction (`punctual::cube_face`).
fn shadow_visibility(p: vec3<f32>, n: vec3<f32>) -> f32 {
#ifdef SHADOWS
    let view_depth = dot(shadow.split_depth, vec4(p, 1.0));
    let kind = u32(shadow.light.w);
    let layer = layer_at(p);
    var c = shadow_coord(p, n, layer, kind);
    // Gradients taken while control flow is still uniform.
    c.duvdx = dpdx(c.uv);
    c.duvdy = dpdy(c.uv);
    c.ddepth = vec2(dpdx(c.depth), dpdy(c.depth));
    var v = layer_visibility(c, layer);
#ifdef SPLIT_BLEND
    if shadow.split_blend > 0.0 && shadow.layers > 1u {
        let next = min(layer + 1u, shadow.layers - 1u);
        var c2 = shadow_coord(p, n, next, kind);
        c2.duvdx = dpdx(c2.uv);
        c2.duvdy = dpdy(c2.uv);
        c2.ddepth = vec2(dpdx(c2.depth), dpdy(c2.depth));
        let far = shadow.split_far[layer / 4u][layer % 4u];
        var near = 0.0;
        if layer > 0u {
            near = shadow.split_far[(layer - 1u) / 4u][(layer - 1u) % 4u];
        }
        let band = max((far - near) * shadow.split_blend, 1e-6);
        let w = clamp((view_depth - (far - band)) / band, 0.0, 1.0);
        if next != layer && w > 0.0 {
            v = mix(v, layer_visibility(c2, next), w);
        }
    }
#endif
    return v;
#else
    return 1.0;
#endif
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
#ifdef SHADOWS
    let kind = u32(shadow.light.w);
    let layer = layer_at(p);
    let c = shadow_coord(p, vec3(0.0), layer, kind);
    let texel = max(c.texel.x, c.texel.y);
    return vec4(c.uv * shadow.resolution, texel, select(0.0, 1.0, c.inside));
#else
    return vec4(0.0);
#endif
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

