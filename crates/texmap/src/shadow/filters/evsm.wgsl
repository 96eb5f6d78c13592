// evsm (Lauritzen & McCool 2008): the moments of a positive and a negative
// exponential warp of depth, and the smaller of their Chebyshev bounds.
// Four moments a texel; far less light bleeding than vsm, with exponents
// held down by the float format's range.
//
// FilterParams: a.x = bleed reduction, a.y = minimum variance (scaled by
// each warp's derivative), a.z and a.w = the positive and negative
// exponents.

#import texmap::shared::FilterParams
#import texmap::shadow_bindings::{shadow, shadow_moments, moment_sampler, ShadowCoord, chebyshev, reduce_bleeding}

fn filter_evsm(c: ShadowCoord, layer: u32) -> f32 {
    let m = textureSampleGrad(shadow_moments, moment_sampler, c.uv, layer, c.duvdx, c.duvdy);
    let p = shadow.filter_params.a;
    let d = c.depth * 2.0 - 1.0;
    let pos = exp(p.z * d);
    let neg = -exp(-p.w * d);
    let var_pos = p.y * pow(p.z * pos, 2.0);
    let var_neg = p.y * pow(p.w * neg, 2.0);
    let v = min(chebyshev(m.x, m.y, pos, var_pos), chebyshev(m.z, m.w, neg, var_neg));
    return reduce_bleeding(v, p.x);
}

// The moment pass: both warps' moments of one depth.
fn moments_evsm(depth: f32, p: FilterParams) -> vec4<f32> {
    let d = depth * 2.0 - 1.0;
    let pos = exp(p.a.z * d);
    let neg = -exp(-p.a.w * d);
    return vec4(pos, pos * pos, neg, neg * neg);
}
