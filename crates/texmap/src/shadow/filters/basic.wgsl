// basic (Williams 1978): one nearest-texel depth comparison. One tap; edges
// are as jagged as the map's texels are large on screen.

#import texmap::shadow_bindings::{shadow, shadow_map, shadow_bilinear, ShadowCoord}

fn filter_basic(c: ShadowCoord, layer: u32) -> f32 {
    // The bilinear comparison at a texel centre weighs that texel alone (GL
    // allows one sampler per texture and no depth textureLoad, so there is
    // no separate nearest sampler).
    let centre = (floor(c.uv * shadow.resolution) + 0.5) / shadow.resolution;
    return textureSampleCompareLevel(shadow_map, shadow_bilinear, centre, layer, c.depth);
}
