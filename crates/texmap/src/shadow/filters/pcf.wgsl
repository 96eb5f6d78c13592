// pcf (Reeves, Salesin & Cook 1987): kernel x kernel bilinear comparison
// taps with tent weights. kernel² taps; the edge is soft but equally wide
// everywhere, and the taps' reach needs a larger normal offset.
//
// FilterParams: a.x = kernel (1, 3, 5 or 7).

#import texmap::shadow_bindings::{shadow, shadow_map, shadow_bilinear, ShadowCoord}

fn filter_pcf(c: ShadowCoord, layer: u32) -> f32 {
    let kernel = u32(shadow.filter_params.a.x);
    let r = i32(kernel / 2u);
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
