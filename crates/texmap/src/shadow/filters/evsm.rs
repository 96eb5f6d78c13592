//! `evsm`: exponential variance shadow maps (Lauritzen & McCool 2008).
//! Positive and negative exponential warps of depth, each with its two
//! moments, and the smaller of their Chebyshev bounds. As `vsm` with four
//! moments; far less light bleeding, with exponents held down by the float
//! format (40 and 5 at 32 bits, 5 and 5 at 16). The CPU side of the math
//! is in [`crate::shadow::vsm`].

use super::vsm::{bleed_of, BLUR, MOMENT_PARAMS};
use super::{
    FilterBlock, FilterDescriptor, FilterMap, MapSetup, MomentDisplay, MomentMap, ShadowFilter,
};
use crate::about::About;
use crate::shadow::descriptor::ShadowDescriptor;
use crate::shadow::vsm::{
    evsm_moments, DEFAULT_EVSM_EXPONENTS, DEFAULT_MIN_VARIANCE, HALF_EVSM_EXPONENTS,
};

pub static EVSM: FilterDescriptor = FilterDescriptor {
    part: ShadowDescriptor::filter(
        About {
            name: "evsm",
            description:
                "exponential variance shadow maps: both exponential warps, the smaller bound",
            citation: "Lauritzen & McCool 2008",
            cost: "as vsm with 4 moments",
            artifacts: "far less bleeding; overflow limits the exponents",
        },
        MOMENT_PARAMS,
    ),
    wgsl: include_str!("evsm.wgsl"),
    entry: "filter_evsm",
    map: FilterMap::Moments(MomentMap {
        channels: 4,
        unorm_at_16: false,
        split_at_half: false,
        entry: "moments_evsm",
        far: |p| evsm_moments(1.0, (p[0][2], p[0][3])),
        blur: Some(&BLUR),
        display: MomentDisplay::Exponential,
    }),
    normal_offset: 0.5,
    size_param: Some(&BLUR),
    eval_sizes: &[],
    pack,
    // The prefilter and the mips carry texels across the map.
    reach: |_| f32::INFINITY,
};

/// The exponents for the map's storage.
pub fn exponents(setup: MapSetup) -> (f32, f32) {
    if setup.half {
        HALF_EVSM_EXPONENTS
    } else {
        DEFAULT_EVSM_EXPONENTS
    }
}

fn pack(f: &ShadowFilter, setup: MapSetup) -> FilterBlock {
    let (pos, neg) = exponents(setup);
    [[bleed_of(f), DEFAULT_MIN_VARIANCE, pos, neg], [0.0; 4]]
}
