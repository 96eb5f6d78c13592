// msm (Peters & Klein 2015): moment shadow maps. Four moments of depth z in
// [-1, 1] (z, z², z³, z⁴), prefiltered and mip-mapped as vsm's, and the
// Hamburger 4MSM reconstruction: the distribution with three support
// points whose first four moments match, of which the share in front of
// the receiver bounds the shadow from below. Far less light bleeding than
// vsm where occluders overlap; costs four moments and a 3×3 solve a tap.
//
// Storage: 32-bit floats hold the moments as they are, with a moment bias
// of 3e-5; where the map is 16-bit, the moments are stored through Peters &
// Klein's optimised affine quantisation (their "64-bit" form, which spreads
// the four moments over [0, 1]) in 16-bit fixed point with the same bias,
// or, where the adapter cannot draw or filter that, in half floats with a
// bias of 2e-3 (fixed point is finer near 1 than half floats are).
//
// FilterParams: a.x = bleed reduction, a.y = moment bias, a.z = 1 where the
// moments are stored quantised.

#import texmap::shared::FilterParams
#import texmap::shadow_bindings::{shadow, shadow_moments, moment_sampler, ShadowCoord, reduce_bleeding}

// The quantisation's offset; the transform and its inverse are below.
const MSM_OFFSET: vec4<f32> = vec4(0.5, 0.0, 0.5, 0.0);

fn msm_quantise(b: vec4<f32>) -> vec4<f32> {
    let s3 = sqrt(3.0);
    return vec4(
        1.5 * b.x - 2.0 * b.z,
        4.0 * b.y - 4.0 * b.w,
        0.5 * s3 * b.x - (2.0 * s3 / 9.0) * b.z,
        0.5 * b.y + 0.5 * b.w,
    ) + MSM_OFFSET;
}

fn msm_dequantise(q: vec4<f32>) -> vec4<f32> {
    let s3 = sqrt(3.0);
    let d = q - MSM_OFFSET;
    return vec4(
        -d.x / 3.0 + s3 * d.z,
        0.125 * d.y + d.w,
        -0.75 * d.x + 0.75 * s3 * d.z,
        -0.125 * d.y + d.w,
    );
}

fn filter_msm(c: ShadowCoord, layer: u32) -> f32 {
    var b = textureSampleGrad(shadow_moments, moment_sampler, c.uv, layer, c.duvdx, c.duvdy);
    let p = shadow.filter_params.a;
    if p.z != 0.0 {
        b = msm_dequantise(b);
    }
    return reduce_bleeding(1.0 - msm_hamburger(b, c.depth * 2.0 - 1.0, p.y), p.x);
}

// The lower bound on the share of the depth distribution with moments `m`
// that lies in front of `z` (Peters & Klein 2015, Algorithm 2): the shadow
// intensity, in [0, 1].
fn msm_hamburger(m: vec4<f32>, z: f32, bias: f32) -> f32 {
    // Pull the moments toward an interior point so the Hankel matrix
    // stays positive definite under rounding and filtering.
    let b = mix(m, vec4(0.0, 0.63, 0.0, 0.63), bias);
    // Cholesky factorisation of B = [[1, b1, b2], [b1, b2, b3], [b2, b3,
    // b4]] = L D Lᵀ, then B c = (1, z, z²) by substitution.
    let l21 = b.x;
    let l31 = b.y;
    let d2 = b.y - b.x * b.x;
    let l32 = (b.z - b.x * b.y) / d2;
    let d3 = b.w - b.y * b.y - l32 * l32 * d2;
    // Forward: L y = (1, z, z²).
    let y1 = 1.0;
    let y2 = z - l21 * y1;
    let y3 = z * z - l31 * y1 - l32 * y2;
    // Diagonal, then backward: Lᵀ c = D⁻¹ y.
    let c3 = y3 / d3;
    let c2 = y2 / d2 - l32 * c3;
    let c1 = y1 - l21 * c2 - l31 * c3;
    // The other two support points: the roots of c1 + c2 x + c3 x².
    let half_p = 0.5 * c2 / c3;
    let q = c1 / c3;
    let r = sqrt(max(half_p * half_p - q, 0.0));
    let z2 = -half_p - r;
    let z3 = -half_p + r;
    if z <= z2 {
        return 0.0;
    }
    if z <= z3 {
        let g = (z * z3 - b.x * (z + z3) + b.y) / ((z3 - z2) * (z - z2));
        return clamp(g, 0.0, 1.0);
    }
    let g = 1.0 - (z2 * z3 - b.x * (z2 + z3) + b.y) / ((z - z2) * (z - z3));
    return clamp(g, 0.0, 1.0);
}

// The moment pass: the four moments of one depth, quantised for 16-bit
// maps.
fn moments_msm(depth: f32, p: FilterParams) -> vec4<f32> {
    let z = depth * 2.0 - 1.0;
    let z2 = z * z;
    let b = vec4(z, z2, z2 * z, z2 * z2);
    if p.a.z != 0.0 {
        return msm_quantise(b);
    }
    return b;
}
