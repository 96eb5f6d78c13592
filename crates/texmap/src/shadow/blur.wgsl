// Variance shadow maps: the Gaussian prefilter (one fullscreen pass) and
// the mip chain, read through a bilinear sampler. The loader appends the 1D
// taps as constants: TAPS fetches on each side counting the centre, at
// OFFSETS texels with WEIGHTS (see `linear_taps`), and SPLIT, whether each
// moment is stored as a rounded half and its residual; the 2D kernel is
// the taps' outer product, as bilinear weights are separable too.

#import texmap::split_moments::split_moments

struct PassParams {
    // One source texel, in UV.
    step: vec2<f32>,
    layer: i32,
    _pad: i32,
}

// One mip level: the moments to blur, or the level below when downsampling.
@group(0) @binding(0) var src: texture_2d_array<f32>;
@group(0) @binding(1) var bilinear: sampler;
@group(0) @binding(2) var<uniform> params: PassParams;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let p = vec2(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4(p * 2.0 - 1.0, 0.0, 1.0);
}

// The moments at `uv`, recombined from their halves when split. Filtering
// is linear, so the halves filter separately and sum exactly.
fn fetch(uv: vec2<f32>) -> vec4<f32> {
    let m = textureSampleLevel(src, bilinear, uv, params.layer, 0.0);
    if SPLIT {
        return vec4(m.x + m.y, m.z + m.w, 0.0, 0.0);
    }
    return m;
}

// What a texel stores: with SPLIT, each moment as its value rounded to a
// half float and the residual (itself a half), about 22 bits in all.
fn store(m: vec4<f32>) -> vec4<f32> {
    if SPLIT {
        return split_moments(m.xy);
    }
    return m;
}



@fragment
fn fs_blur(@builtin(position) pixel: vec4<f32>) -> @location(0) vec4<f32> {
    let uv = pixel.xy / vec2<f32>(textureDimensions(src).xy);
    var sum = vec4(0.0);
    for (var j = 1 - TAPS; j < TAPS; j = j + 1) {
        let oy = sign(f32(j)) * OFFSETS[abs(j)];
        for (var i = 1 - TAPS; i < TAPS; i = i + 1) {
            let ox = sign(f32(i)) * OFFSETS[abs(i)];
            let w = WEIGHTS[abs(i)] * WEIGHTS[abs(j)];
            sum = sum + w * fetch(uv + params.step * vec2(ox, oy));
        }
    }
    return store(sum);
}

// A texel of the next level (floor(size / 2) a side): four bilinear
// fetches a quarter of its width from its centre, in UV. On even sizes they
// land on its four source texels' centres, their exact average; on odd
// sizes the level is not half the one below, and fetching at source texel
// corners instead (2i + 1) would drift from the texel's footprint by up to
// a texel per level across the map, so that the lookup's mips read moments
// from elsewhere (pssm splits of 1182² had 20% false shadows on sloped
// ground from the third level on).
@fragment
fn fs_downsample(@builtin(position) pixel: vec4<f32>) -> @location(0) vec4<f32> {
    let size = vec2<f32>(textureDimensions(src).xy);
    let dst = max(floor(size * 0.5), vec2(1.0));
    let centre = (floor(pixel.xy) + 0.5) / dst;
    let q = 0.25 / dst;
    let sum = fetch(centre + vec2(-q.x, -q.y)) + fetch(centre + vec2(q.x, -q.y))
        + fetch(centre + vec2(-q.x, q.y)) + fetch(centre + vec2(q.x, q.y));
    return store(0.25 * sum);
}
