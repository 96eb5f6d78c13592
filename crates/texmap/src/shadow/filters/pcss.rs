//! `pcss`: percentage-closer soft shadows (Fernando 2005). A blocker
//! search over the region the light could be hidden from, the penumbra
//! width from similar triangles, (d_receiver − d_blocker) · w_light /
//! d_blocker, and PCF over a rotated Vogel disk of that width: hard where
//! the occluder touches the receiver, wide where it stands high above.
//!
//! The light's size comes from the light (`--light-size`, `--light-radius`):
//! under a light of size 0 it is one bilinear compare. The kernel is
//! measured in the texels of each split's or warp's own map at the
//! receiver, so it composes with `pssm`, `lispsm` and `psm`. It reads the
//! raw depth the moment pass stores (no prefilter, no mips) with its own
//! compares and a receiver-plane depth bias (Isidoro 2006).
//!
//! Costs a moment pass and search + filter taps (16 + at most 32 by
//! default, fewer where the disk is under 2 texels across) of one gather
//! each, and 4 more where every search tap is occluded (the rim test
//! before the umbra's early out). Breaks where blockers at several depths overlap (their mean
//! depth sizes one penumbra for both) and where the kernel reaches its
//! largest width, beyond which penumbrae stop widening.

use super::{FilterBlock, FilterDescriptor, FilterMap, MapSetup, MomentDisplay, MomentMap};
use super::ShadowFilter;
use crate::about::About;
use crate::param_value::ParamValue;
use crate::shadow::descriptor::{ShadowDescriptor, MOMENTS, SHADOW_RES, STABILIZE};
use crate::shadow::param::{Access, ShadowParam, ShadowParamKind};

pub static SEARCH_TAPS: ShadowParam = ShadowParam {
    flag: "pcss-search-taps",
    doc: "Taps of the blocker search.",
    kind: ShadowParamKind::Choice(&[8, 16, 32]),
    default: "16",
    access: Access::Filter,
};

pub static FILTER_TAPS: ShadowParam = ShadowParam {
    flag: "pcss-filter-taps",
    doc: "Most bilinear compare taps of the penumbra filter (disks under 2 texels across take fewer).",
    kind: ShadowParamKind::Choice(&[16, 32, 64]),
    default: "32",
    access: Access::Filter,
};

pub static MAX_KERNEL: ShadowParam = ShadowParam {
    flag: "pcss-max-kernel",
    doc: "Widest penumbra filter and blocker search, in shadow-map texels (along their longer side where they are not square).",
    kind: ShadowParamKind::Whole { min: 2, max: 64 },
    default: "64",
    access: Access::Filter,
};

/// The constant depth bias of its compares (map depth), over the
/// receiver-plane bias.
pub const DEPTH_BIAS: f32 = 2e-4;
/// The largest receiver-plane slope, in map depth per map width, so that
/// gradients across silhouettes do not bias whole kernels away.
pub const SLOPE_CLAMP: f32 = 8.0;

pub static PCSS: FilterDescriptor = FilterDescriptor {
    part: ShadowDescriptor::filter(
        About {
            name: "pcss",
            description: "percentage-closer soft shadows: blocker search, penumbra from similar triangles, PCF of that width",
            citation: "Fernando 2005",
            cost: "moment pass of raw depth, 16 search + 8 to 32 filter gather taps",
            artifacts: "overlapping blockers share one mean depth; penumbrae stop widening at the largest kernel",
        },
        &[&SHADOW_RES, &STABILIZE, &MOMENTS, &SEARCH_TAPS, &FILTER_TAPS, &MAX_KERNEL],
    ),
    wgsl: include_str!("pcss.wgsl"),
    entry: "filter_pcss",
    map: FilterMap::Moments(MomentMap {
        channels: 1,
        unorm_at_16: false,
        split_at_half: true,
        entry: "moments_pcss",
        far: |_| [1.0, 0.0, 0.0, 0.0],
        blur: None,
        display: MomentDisplay::Depth,
    }),
    // Half a texel at grazing light: the receiver-plane bias does the rest.
    normal_offset: 0.5,
    size_param: None,
    eval_sizes: &[],
    pack,
    // Its search and filter disks are at most the largest kernel across,
    // counted here as a radius; and one more texel for bilinear taps.
    reach: |f| f.get(&MAX_KERNEL).map_or(64.0, ParamValue::as_f32) + 1.0,
};

fn pack(f: &ShadowFilter, setup: MapSetup) -> FilterBlock {
    let get = |p: &ShadowParam| f.get(p).map_or(0.0, ParamValue::as_f32);
    let split = if setup.half { 1.0 } else { 0.0 };
    [
        [get(&SEARCH_TAPS), get(&FILTER_TAPS), get(&MAX_KERNEL), split],
        [DEPTH_BIAS, SLOPE_CLAMP, 0.0, 0.0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packs_its_taps_kernel_and_storage() {
        let f = ShadowFilter::new(&PCSS).with(&FILTER_TAPS, 64u32);
        let b = f.pack(MapSetup {
            half: true,
            unorm: false,
        });
        assert_eq!(b[0], [16.0, 64.0, 64.0, 1.0]);
        assert_eq!(f.pack(MapSetup {
            half: false,
            unorm: false,
        })[0][3], 0.0);
        assert_eq!(b[1][0], DEPTH_BIAS);
    }
}
