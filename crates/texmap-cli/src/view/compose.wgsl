// The viewer's composite: the left configuration's image, the right one's
// past the divider in compare mode, a divider line, and optionally the
// shadow maps in an inset along the bottom. Writes sRGB-encoded values to
// a non-sRGB target (egui's), linear ones to an sRGB target.

struct Compose {
    // Divider x in pixels (past the right edge without compare).
    divider: f32,
    // 1: encode sRGB in the shader (the target is not an sRGB format).
    encode: u32,
    // 0: no inset; 1: depth maps; 2: vsm moments (x); 3: vsm split
    // moments (x + y); 4: evsm moments (ln x / 40).
    inset: u32,
    layers: u32,
    // Inset rectangle: x, y, side of one layer's square, in pixels.
    inset_rect: vec4<f32>,
}

@group(0) @binding(0) var<uniform> u: Compose;
@group(0) @binding(1) var left_img: texture_2d<f32>;
@group(0) @binding(2) var right_img: texture_2d<f32>;
@group(0) @binding(3) var depth_maps: texture_depth_2d_array;
@group(0) @binding(4) var moment_maps: texture_2d_array<f32>;
// Nearest, no comparison. GL can read depth textures only through
// comparisons, so there the line marked DEPTH_READ is replaced by -1 (no
// depth-map inset).
@group(0) @binding(5) var nearest: sampler;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let p = vec2(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4(p * 2.0 - 1.0, 0.0, 1.0);
}

fn encode_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3(0.0031308));
}

// The inset's value at `px` (a grey level), or -1 outside it.
fn inset_value(px: vec2<f32>) -> f32 {
    let local = px - u.inset_rect.xy;
    let side = u.inset_rect.z;
    if u.inset == 0u || any(local < vec2(0.0)) || local.y >= side {
        return -1.0;
    }
    let layer = u32(local.x / side);
    if layer >= u.layers {
        return -1.0;
    }
    let uv = vec2(local.x - f32(layer) * side, local.y) / side;
    if u.inset == 1u {
        return textureSampleLevel(depth_maps, nearest, uv, i32(layer), 0); // DEPTH_READ
    }
    let size = textureDimensions(moment_maps);
    let m = textureLoad(moment_maps, vec2<i32>(uv * vec2<f32>(size)), i32(layer), 0);
    if u.inset == 3u {
        return m.x + m.y;
    }
    if u.inset == 4u {
        return log(max(m.x, 1e-30)) / 80.0 + 0.5;
    }
    return m.x;
}

@fragment
fn fs_main(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let px = vec2<i32>(pos.xy);
    var c = textureLoad(left_img, px, 0).rgb;
    if pos.x >= u.divider {
        c = textureLoad(right_img, px, 0).rgb;
    }
    if abs(pos.x - u.divider) < 1.5 {
        c = vec3(1.0);
    }
    let v = inset_value(pos.xy);
    if v >= 0.0 {
        // Near depths dark, far ones light; squared to spread the far end.
        c = vec3(clamp(v, 0.0, 1.0) * clamp(v, 0.0, 1.0));
    }
    if u.encode != 0u {
        c = encode_srgb(clamp(c, vec3(0.0), vec3(1.0)));
    }
    return vec4(c, 1.0);
}
