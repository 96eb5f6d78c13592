#define_import_path texmap::split_moments

// 16-bit variance shadow maps: each moment stored as a rounded half and its
// residual (see `MomentPrecision::F16`). Imported by moments.wgsl and
// blur.wgsl.

// `x` rounded to the 11 significant bits of a half float, so that it and
// the residual `x - round_half(x)` are both stored exactly enough in a
// 16-bit channel (values below the smallest normal half round to 0).
fn round_half(x: f32) -> f32 {
    if abs(x) < 6.2e-5 {
        return 0.0;
    }
    let unit = exp2(floor(log2(abs(x))) - 10.0);
    return round(x / unit) * unit;
}

fn split_moments(m: vec2<f32>) -> vec4<f32> {
    let high = vec2(round_half(m.x), round_half(m.y));
    return vec4(high.x, m.x - high.x, high.y, m.y - high.y);
}
