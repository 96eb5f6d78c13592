//! `pcf`: percentage-closer filtering with bilinear compare taps (Reeves,
//! Salesin & Cook 1987). k² taps of one depth map; the edge is as wide as
//! the kernel wherever the occluder is.

use super::{FilterDescriptor, FilterMap};
use crate::about::About;
use crate::param_value::ParamValue;
use crate::shadow::descriptor::{ShadowDescriptor, SHADOW_RES, STABILIZE};
use crate::shadow::param::{Access, ShadowParam, ShadowParamKind};

pub static KERNEL: ShadowParam = ShadowParam {
    flag: "pcf-kernel",
    doc: "Tent kernel of bilinear compare taps (1: one bilinear tap).",
    kind: ShadowParamKind::Choice(&[1, 3, 5, 7]),
    default: "5",
    access: Access::Filter,
};

pub static PCF: FilterDescriptor = FilterDescriptor {
    part: ShadowDescriptor::filter(
        About {
            name: "pcf",
            description: "percentage-closer filtering with bilinear compare taps",
            citation: "Reeves, Salesin & Cook 1987",
            cost: "1 depth pass, k² bilinear compare taps",
            artifacts: "soft but uniform-width edges; the kernel widens acne margins",
        },
        &[&SHADOW_RES, &STABILIZE, &KERNEL],
    ),
    wgsl: include_str!("pcf.wgsl"),
    entry: "filter_pcf",
    map: FilterMap::Depth,
    // Its taps reach up to 3 texels from the receiver (ShadowBias).
    normal_offset: 1.5,
    size_param: Some(&KERNEL),
    eval_sizes: &[3, 5, 7],
    pack: |f, _| {
        let kernel = f.get(&KERNEL).map_or(5.0, ParamValue::as_f32);
        [[kernel, 0.0, 0.0, 0.0], [0.0; 4]]
    },
    // k bilinear taps a texel apart: (k − 1) / 2 texels, and one more.
    reach: |f| (f.get(&KERNEL).map_or(5.0, ParamValue::as_f32) - 1.0) / 2.0 + 1.0,
};
