//! `msm`: moment shadow maps (Peters & Klein 2015). Four moments of depth,
//! prefiltered and mip-mapped as `vsm`'s, and the Hamburger 4MSM
//! reconstruction: the tightest lower bound on the occluded share that
//! four moments allow. Costs a four-channel moment pass, its prefilter and
//! mips, and a 3×3 solve a tap; far less light bleeding than `vsm` where
//! occluders overlap, some left where three or more depths mix.
//!
//! 32-bit maps keep the moments as they are; 16-bit maps (no filterable
//! 32-bit floats, or `--moments f16`) store them through the paper's
//! optimised quantisation in 16-bit fixed point (RGBA16Unorm, the paper's
//! 64-bit form) where the adapter draws into and filters it: on `city` at
//! 640×360 it bleeds 7.86% against 7.76% at 32 bits. Where it does not,
//! the fallback is RGBA16Float with a larger moment bias, which bleeds
//! (37.5%): half floats are coarser near 1 than fixed point.

use super::vsm::{bleed_of, BLUR, MOMENT_PARAMS};
use super::{
    FilterBlock, FilterDescriptor, FilterMap, MapSetup, MomentDisplay, MomentMap, ShadowFilter,
};
use crate::about::About;
use crate::shadow::descriptor::ShadowDescriptor;

/// The moment bias α (Peters & Klein 2015) for 32-bit and for quantised
/// 16-bit storage, as measured on `city`: at 32 bits 3e-7 leaves isolated
/// lit pixels in deep umbra, 3e-5 none; in half floats 1e-3 leaves lit
/// specks and 5e-3 bleeds over half the umbra, 2e-3 about a third.
pub const MOMENT_BIAS_F32: f32 = 3e-5;
pub const MOMENT_BIAS_F16: f32 = 2e-3;
/// In 16-bit fixed point, as measured on `city`: the same scores as 32-bit
/// floats (umbra bleeding 8.51%); 1e-5 raises pssm+msm's to 2.29% from
/// 2.10%, 2e-4 msm's to 9.18%.
pub const MOMENT_BIAS_UNORM16: f32 = 3e-5;

pub static MSM: FilterDescriptor = FilterDescriptor {
    part: ShadowDescriptor::filter(
        About {
            name: "msm",
            description: "moment shadow maps: four depth moments, the Hamburger 4MSM bound",
            citation: "Peters & Klein 2015",
            cost: "as evsm, plus a 3×3 solve a tap",
            artifacts: "little light bleeding; some where three or more occluder depths mix",
        },
        MOMENT_PARAMS,
    ),
    wgsl: include_str!("msm.wgsl"),
    entry: "filter_msm",
    map: FilterMap::Moments(MomentMap {
        channels: 4,
        split_at_half: false,
        unorm_at_16: true,
        entry: "moments_msm",
        far: |p| far_moments(p[0][2] != 0.0),
        blur: Some(&BLUR),
        // The first stored moment: depth mapped to [-1, 1] at 32 bits.
        display: MomentDisplay::Depth,
    }),
    normal_offset: 0.5,
    size_param: Some(&BLUR),
    eval_sizes: &[],
    pack,
    // The prefilter and the mips carry texels across the map.
    reach: |_| f32::INFINITY,
};

/// The stored moments of the far plane (depth 1, z = 1), quantised or not.
fn far_moments(quantised: bool) -> [f32; 4] {
    if !quantised {
        return [1.0; 4];
    }
    // msm_quantise of (1, 1, 1, 1).
    let s3 = 3f32.sqrt();
    [1.5 - 2.0 + 0.5, 0.0, 0.5 * s3 - 2.0 * s3 / 9.0 + 0.5, 1.0]
}

fn pack(f: &ShadowFilter, setup: MapSetup) -> FilterBlock {
    let (bias, quantised) = match (setup.half, setup.unorm) {
        (true, true) => (MOMENT_BIAS_UNORM16, 1.0),
        (true, false) => (MOMENT_BIAS_F16, 1.0),
        _ => (MOMENT_BIAS_F32, 0.0),
    };
    [[bleed_of(f), bias, quantised, 0.0], [0.0; 4]]
}
