//! `basic`: one depth map, one nearest-texel comparison (Williams 1978).

use super::{FilterBlock, FilterDescriptor, FilterMap};
use crate::about::About;
use crate::shadow::descriptor::{ShadowDescriptor, SHADOW_RES, STABILIZE};

pub static BASIC: FilterDescriptor = FilterDescriptor {
    part: ShadowDescriptor::filter(
        About {
            name: "basic",
            description: "one depth map, one nearest-texel comparison",
            citation: "Williams 1978",
            cost: "1 depth pass, 1 tap",
            artifacts: "aliasing (jagged edges) where texels are large on screen",
        },
        &[&SHADOW_RES, &STABILIZE],
    ),
    wgsl: include_str!("basic.wgsl"),
    entry: "filter_basic",
    map: FilterMap::Depth,
    normal_offset: 0.5,
    size_param: None,
    eval_sizes: &[],
    pack: |_, _| FilterBlock::default(),
    // One bilinear compare: the 2×2 texels around the receiver.
    reach: |_| 1.0,
};
