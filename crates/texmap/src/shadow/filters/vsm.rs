//! `vsm`: variance shadow maps (Donnelly & Lauritzen 2006). Depth and
//! depth² are rendered, blurred and mip-mapped, and Chebyshev's bound
//! turns one trilinear tap into a soft visibility. Costs a moment pass, one
//! prefilter pass and the mips per map; light bleeds where occluders
//! overlap at different depths. The CPU side of the math is in
//! [`crate::shadow::vsm`].

use super::{
    FilterBlock, FilterDescriptor, FilterMap, MapSetup, MomentDisplay, MomentMap, ShadowFilter,
};
use crate::about::About;
use crate::param_value::ParamValue;
use crate::shadow::descriptor::{
    ShadowDescriptor, MOMENTS, MOMENT_PREFILTER, SHADOW_RES, STABILIZE, VSM_ANISOTROPY,
};
use crate::shadow::param::{Access, ShadowParam, ShadowParamKind};
use crate::shadow::vsm::{DEFAULT_BLEED_REDUCTION, DEFAULT_MIN_VARIANCE};

/// The moment prefilter of moment filters.
pub static BLUR: ShadowParam = ShadowParam {
    flag: "vsm-blur",
    doc: "Separable Gaussian prefilter of the moments.",
    kind: ShadowParamKind::Choice(&[1, 3, 5, 7, 9]),
    default: "5",
    access: Access::Filter,
};

/// Light-bleeding reduction of moment filters.
pub static BLEED: ShadowParam = ShadowParam {
    flag: "bleed",
    doc: "Light-bleeding reduction (linstep of Chebyshev's bound).",
    kind: ShadowParamKind::Number {
        min: 0.0,
        max: 1.0,
        open_max: true,
    },
    default: "0.2",
    access: Access::Filter,
};

/// The parameters every moment filter takes: the map, its prefilter, the
/// bleed reduction, anisotropic filtering, the storage and how the
/// prefilter runs.
pub static MOMENT_PARAMS: &[&ShadowParam] = &[
    &SHADOW_RES,
    &STABILIZE,
    &BLUR,
    &BLEED,
    &VSM_ANISOTROPY,
    &MOMENTS,
    &MOMENT_PREFILTER,
];

/// The bleed reduction of a moment filter.
pub fn bleed_of(f: &ShadowFilter) -> f32 {
    f.get(&BLEED)
        .map_or(DEFAULT_BLEED_REDUCTION, ParamValue::as_f32)
}

pub static VSM: FilterDescriptor = FilterDescriptor {
    part: ShadowDescriptor::filter(
        About {
            name: "vsm",
            description: "variance shadow maps: prefiltered depth moments, Chebyshev's bound",
            citation: "Donnelly & Lauritzen 2006",
            cost: "moment pass, one prefilter pass and mips, 1 trilinear tap",
            artifacts: "light bleeding where occluders overlap",
        },
        MOMENT_PARAMS,
    ),
    wgsl: include_str!("vsm.wgsl"),
    entry: "filter_vsm",
    map: FilterMap::Moments(MomentMap {
        channels: 2,
        unorm_at_16: false,
        split_at_half: true,
        entry: "moments_vsm",
        far: |_| [1.0, 1.0, 0.0, 0.0],
        blur: Some(&BLUR),
        display: MomentDisplay::Depth,
    }),
    normal_offset: 0.5,
    size_param: Some(&BLUR),
    eval_sizes: &[],
    pack,
    // The prefilter and the mips carry texels across the map.
    reach: |_| f32::INFINITY,
};

fn pack(f: &ShadowFilter, setup: MapSetup) -> FilterBlock {
    let split = if setup.half { 1.0 } else { 0.0 };
    [[bleed_of(f), DEFAULT_MIN_VARIANCE, split, 0.0], [0.0; 4]]
}
