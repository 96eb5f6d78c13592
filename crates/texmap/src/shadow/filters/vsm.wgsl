// vsm (Donnelly & Lauritzen 2006): depth and depth², prefiltered and
// mip-mapped, and Chebyshev's bound at one trilinear tap. Light bleeds
// where occluders overlap at different depths; `bleed` trades it for
// darker penumbrae.
//
// FilterParams: a.x = bleed reduction, a.y = minimum variance, a.z = 1
// where each moment is stored as two 16-bit halves.

#import texmap::shared::FilterParams
#import texmap::shadow_bindings::{shadow, shadow_moments, moment_sampler, ShadowCoord, chebyshev, reduce_bleeding}
#import texmap::split_moments::split_moments

fn filter_vsm(c: ShadowCoord, layer: u32) -> f32 {
    let m = textureSampleGrad(shadow_moments, moment_sampler, c.uv, layer, c.duvdx, c.duvdy);
    let p = shadow.filter_params.a;
    if p.z != 0.0 {
        return reduce_bleeding(chebyshev(m.x + m.y, m.z + m.w, c.depth, p.y), p.x);
    }
    return reduce_bleeding(chebyshev(m.x, m.y, c.depth, p.y), p.x);
}

// The moment pass: the moments of one depth.
fn moments_vsm(depth: f32, p: FilterParams) -> vec4<f32> {
    let m = vec2(depth, depth * depth);
    if p.a.z != 0.0 {
        return split_moments(m);
    }
    return vec4(m, 0.0, 0.0);
}
