// The moment prefilter as one compute pass, and the first mip level with
// it. The raw moments arrive in a storage buffer (copied from the moment
// pass's target; plain loads cost a CPU rasteriser far less than texel
// fetches) and each invocation walks down a pair of columns, ROWS texels
// long: every row it passes is blurred along x once, for both columns,
// from 2·RADIUS + 2 loads, and slides into a window of the last WIN rows,
// which the columns' blur along y sums (the discrete Gaussian, separable).
// Each pair of output rows also gives one texel of mip 1, the average of
// its 2×2 block, where the map's side is even (else the fragment
// downsample makes mip 1 too).
//
// The loader appends RADIUS, SPLIT, WEIGHTS (offsets 0..=4), `dst` and
// `mip1` (storage views of mips 0 and 1, in the moment format), `raw` (the
// buffer, an array of the format's texels) and `texel(i)`, which decodes
// texel i of it. Edges clamp, as the fragment prefilter's sampler does.

#import texmap::split_moments::split_moments

// The raw buffer's row pitch in texels and rows a layer.
struct RawLayout {
    pitch: u32,
    rows: u32,
}

@group(0) @binding(3) var<uniform> raw_layout: RawLayout;

const ROWS: i32 = 16;
const WIN: i32 = 2 * i32(RADIUS) + 1;

// The moments of texel `p` of `layer`, clamped to the map and recombined
// from their halves when split.
fn fetch(p: vec2<i32>, layer: i32) -> vec4<f32> {
    let last = vec2<i32>(textureDimensions(dst).xy) - 1;
    let q = vec2<u32>(clamp(p, vec2(0), last));
    let m = texel((u32(layer) * raw_layout.rows + q.y) * raw_layout.pitch + q.x);
    if SPLIT {
        return vec4(m.x + m.y, m.z + m.w, 0.0, 0.0);
    }
    return m;
}

// The half float in the low 16 bits of `bits`, exactly (moments are
// finite: no infinities or NaNs).
fn half(bits: u32) -> f32 {
    let h = bits & 0xffffu;
    let exponent = (h >> 10u) & 31u;
    let sign = (h & 0x8000u) << 16u;
    if exponent == 0u {
        // Subnormal: the mantissa times 2^-24.
        let magnitude = f32(h & 1023u) * bitcast<f32>(0x33800000u);
        return bitcast<f32>(bitcast<u32>(magnitude) | sign);
    }
    return bitcast<f32>(sign | ((exponent + 112u) << 23u) | ((h & 1023u) << 13u));
}

// What a texel stores (see blur.wgsl).
fn store(m: vec4<f32>) -> vec4<f32> {
    if SPLIT {
        return split_moments(m.xy);
    }
    return m;
}

@compute @workgroup_size(64, 1)
fn cs_prefilter(@builtin(global_invocation_id) id: vec3<u32>) {
    let layer = i32(id.z);
    let x = 2 * i32(id.x);
    let y0 = i32(id.y) * ROWS;
    let size = vec2<i32>(textureDimensions(dst).xy);
    let half_size = vec2<i32>(textureDimensions(mip1).xy);
    let with_mip1 = all(half_size * 2 == size);
    // The last WIN rows blurred along x, for columns x and x + 1.
    var left: array<vec4<f32>, WIN>;
    var right: array<vec4<f32>, WIN>;
    // Column x and x + 1 of the even output row above, blurred.
    var above = array<vec4<f32>, 2>();
    for (var r = -i32(RADIUS); r < ROWS + i32(RADIUS); r = r + 1) {
        // Texel i of the row's 2·RADIUS + 2 feeds column x at weight
        // |i - RADIUS| and column x + 1 at |i - RADIUS - 1|.
        var l = vec4(0.0);
        var h = vec4(0.0);
        for (var i = 0; i <= WIN; i = i + 1) {
            let m = fetch(vec2(x + i - i32(RADIUS), y0 + r), layer);
            let d = i - i32(RADIUS);
            if d <= i32(RADIUS) {
                l = l + WEIGHTS[abs(d)] * m;
            }
            if d >= 1 - i32(RADIUS) {
                h = h + WEIGHTS[abs(d - 1)] * m;
            }
        }
        for (var k = 0; k < WIN - 1; k = k + 1) {
            left[k] = left[k + 1];
            right[k] = right[k + 1];
        }
        left[WIN - 1] = l;
        right[WIN - 1] = h;
        let y = y0 + r - i32(RADIUS);
        if r < i32(RADIUS) || y >= size.y {
            continue;
        }
        var out = array<vec4<f32>, 2>(WEIGHTS[0] * left[RADIUS], WEIGHTS[0] * right[RADIUS]);
        for (var k = 1; k <= i32(RADIUS); k = k + 1) {
            let c = i32(RADIUS);
            out[0] = out[0] + WEIGHTS[k] * (left[c - k] + left[c + k]);
            out[1] = out[1] + WEIGHTS[k] * (right[c - k] + right[c + k]);
        }
        for (var c = 0; c < 2; c = c + 1) {
            if x + c < size.x {
                textureStore(dst, vec2(x + c, y), layer, store(out[c]));
            }
        }
        if with_mip1 && y % 2 == 1 && x < size.x {
            let mean = 0.25 * (above[0] + above[1] + out[0] + out[1]);
            textureStore(mip1, vec2(x, y) / 2, layer, store(mean));
        }
        above = out;
    }
}
