//! The shadow techniques as data. A shadow technique is a filter,
//! optionally on parallel splits, optionally warped
//! ([`super::ShadowTechnique`]); each of those parts has one descriptor
//! here, and every name the command line takes is built from them
//! (`pssm+lispsm+vsm`). `parse`, `name`, `info --json`, the gallery and the
//! evaluations read these.

use super::{ShadowFilter, ShadowTechnique, ShadowWarp};
use crate::about::About;

/// Which part of a [`ShadowTechnique`] a descriptor sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShadowPart {
    /// The lookup's filter, with its default settings.
    Filter(ShadowFilter),
    /// Parallel splits (`pssm`).
    Splits,
    /// A warp of each map.
    Warp(ShadowWarp),
}

/// One shadow-map parameter: its flag, type, default, range and doc.
#[derive(Debug)]
pub struct ShadowParam {
    pub flag: &'static str,
    /// `u32`, `f32`, `bool` or `name` (a word from `range`).
    pub kind: &'static str,
    pub default: &'static str,
    pub range: &'static str,
    pub doc: &'static str,
}

/// One part of a shadow technique.
#[derive(Debug)]
pub struct ShadowDescriptor {
    pub about: About,
    pub part: ShadowPart,
    /// Works only under a directional light.
    pub needs_directional_light: bool,
    pub params: &'static [&'static ShadowParam],
}

pub static SHADOW_RES: ShadowParam = ShadowParam {
    flag: "shadow-res",
    kind: "u32",
    default: "2048",
    range: "16 to the device's texture limit",
    doc: "Side of each shadow map (each split's, for pssm).",
};
pub static STABILIZE: ShadowParam = ShadowParam {
    flag: "stabilize",
    kind: "bool",
    default: "false",
    range: "",
    doc: "Snap orthographic maps to texels so shadows do not swim (not with warps).",
};
pub static PCF_KERNEL: ShadowParam = ShadowParam {
    flag: "pcf-kernel",
    kind: "u32",
    default: "5",
    range: "1, 3, 5, 7",
    doc: "Tent kernel of bilinear compare taps (1: one bilinear tap).",
};
pub static VSM_BLUR: ShadowParam = ShadowParam {
    flag: "vsm-blur",
    kind: "u32",
    default: "5",
    range: "1, 3, 5, 7, 9",
    doc: "Separable Gaussian prefilter of the moments.",
};
pub static BLEED: ShadowParam = ShadowParam {
    flag: "bleed",
    kind: "f32",
    default: "0.2",
    range: "[0, 1)",
    doc: "Light-bleeding reduction (linstep of Chebyshev's bound).",
};
pub static VSM_ANISOTROPY: ShadowParam = ShadowParam {
    flag: "vsm-anisotropy",
    kind: "u32",
    default: "1",
    range: "1, 2, 4, 8, 16",
    doc: "Anisotropic filtering of the moment map.",
};
pub static MOMENTS: ShadowParam = ShadowParam {
    flag: "moments",
    kind: "name",
    default: "auto",
    range: "auto, f32, f16",
    doc: "Moment storage: 32-bit floats where they filter, else two 16-bit halves per moment.",
};
pub static SPLITS: ShadowParam = ShadowParam {
    flag: "splits",
    kind: "u32",
    default: "3",
    range: "1 to 8",
    doc: "Number of splits.",
};
pub static SPLIT_SCHEME: ShadowParam = ShadowParam {
    flag: "split-scheme",
    kind: "name",
    default: "practical:0.5",
    range: "uniform, log, practical, practical:LAMBDA (LAMBDA in [0, 1])",
    doc: "Where the splits cut the view range (Zhang et al. 2006).",
};
pub static SPLIT_BLEND: ShadowParam = ShadowParam {
    flag: "split-blend",
    kind: "f32",
    default: "0",
    range: "[0, 0.5]",
    doc: "Share of each split's depth range that fades into the next.",
};
pub static DEBUG_SPLITS: ShadowParam = ShadowParam {
    flag: "debug-splits",
    kind: "bool",
    default: "false",
    range: "",
    doc: "Colour pixels by split.",
};

pub static PSM_NEAR: ShadowParam = ShadowParam {
    flag: "psm-near",
    kind: "f32",
    default: "0.1",
    range: "[0.001, 1)",
    doc: "psm: the virtual camera's nearest caster depth over its farthest receiver depth, at least; the camera slides back to reach it (Kozlov 2004). Smaller warps harder.",
};

/// The parameters of vsm and evsm.
const MOMENT_PARAMS: &[&ShadowParam] = &[
    &SHADOW_RES,
    &STABILIZE,
    &VSM_BLUR,
    &BLEED,
    &VSM_ANISOTROPY,
    &MOMENTS,
];

const BLEED_DEFAULT: f32 = super::vsm::DEFAULT_BLEED_REDUCTION;

pub static BASIC: ShadowDescriptor = ShadowDescriptor {
    about: About {
        name: "basic",
        description: "one depth map, one nearest-texel comparison",
        citation: "Williams 1978",
        cost: "1 depth pass, 1 tap",
        artifacts: "aliasing (jagged edges) where texels are large on screen",
    },
    part: ShadowPart::Filter(ShadowFilter::Hard),
    needs_directional_light: false,
    params: &[&SHADOW_RES, &STABILIZE],
};
pub static PCF: ShadowDescriptor = ShadowDescriptor {
    about: About {
        name: "pcf",
        description: "percentage-closer filtering with bilinear compare taps",
        citation: "Reeves, Salesin & Cook 1987",
        cost: "1 depth pass, k² bilinear compare taps",
        artifacts: "soft but uniform-width edges; the kernel widens acne margins",
    },
    part: ShadowPart::Filter(ShadowFilter::Pcf { kernel: 5 }),
    needs_directional_light: false,
    params: &[&SHADOW_RES, &STABILIZE, &PCF_KERNEL],
};
pub static VSM: ShadowDescriptor = ShadowDescriptor {
    about: About {
        name: "vsm",
        description: "variance shadow maps: prefiltered depth moments, Chebyshev's bound",
        citation: "Donnelly & Lauritzen 2006",
        cost: "moment pass, one prefilter pass and mips, 1 trilinear tap",
        artifacts: "light bleeding where occluders overlap",
    },
    part: ShadowPart::Filter(ShadowFilter::Vsm {
        blur: 5,
        bleed: BLEED_DEFAULT,
    }),
    needs_directional_light: false,
    params: MOMENT_PARAMS,
};
pub static EVSM: ShadowDescriptor = ShadowDescriptor {
    about: About {
        name: "evsm",
        description: "exponential variance shadow maps: both exponential warps, the smaller bound",
        citation: "Lauritzen & McCool 2008",
        cost: "as vsm with 4 moments",
        artifacts: "far less bleeding; overflow limits the exponents",
    },
    part: ShadowPart::Filter(ShadowFilter::Evsm {
        blur: 5,
        bleed: BLEED_DEFAULT,
    }),
    needs_directional_light: false,
    params: MOMENT_PARAMS,
};
pub static PSSM: ShadowDescriptor = ShadowDescriptor {
    about: About {
        name: "pssm",
        description: "parallel-split shadow maps: one map per slice of the view range",
        citation: "Zhang et al. 2006",
        cost: "one depth pass per split; the lookup picks one layer",
        artifacts: "seams at split borders",
    },
    part: ShadowPart::Splits,
    needs_directional_light: true,
    params: &[&SPLITS, &SPLIT_SCHEME, &SPLIT_BLEND, &DEBUG_SPLITS],
};
pub static LISPSM: ShadowDescriptor = ShadowDescriptor {
    about: About {
        name: "lispsm",
        description: "light-space perspective shadow maps: a perspective warp along the view",
        citation: "Wimmer, Scherzer & Purgathofer 2004",
        cost: "as basic; the fit warps the map with a perspective in light space",
        artifacts: "texel density varies across the map; degenerates to basic when the view looks along the light",
    },
    part: ShadowPart::Warp(ShadowWarp::Lispsm),
    needs_directional_light: true,
    params: &[],
};

pub static PSM: ShadowDescriptor = ShadowDescriptor {
    about: About {
        name: "psm",
        description: "perspective shadow maps: the map drawn in the camera's post-perspective space",
        citation: "Stamminger & Drettakis 2002; virtual camera shift after Kozlov 2004",
        cost: "as basic; the fit projects the light through the camera",
        artifacts: "little gain for lights from behind; falls back to basic where the light's vanishing point nears the image",
    },
    part: ShadowPart::Warp(ShadowWarp::Psm),
    needs_directional_light: false,
    params: &[&PSM_NEAR],
};

/// Every part, in the order names are written: splits, warp, filter.
pub static PARTS: &[&ShadowDescriptor] = &[&PSSM, &LISPSM, &PSM, &BASIC, &PCF, &VSM, &EVSM];

/// The descriptor of a filter.
pub fn filter_descriptor(filter: ShadowFilter) -> &'static ShadowDescriptor {
    let same = |d: &&&ShadowDescriptor| matches!(d.part, ShadowPart::Filter(f) if std::mem::discriminant(&f) == std::mem::discriminant(&filter));
    PARTS.iter().find(same).copied().unwrap_or(&BASIC)
}

/// The descriptors a technique is made of (splits, warp, filter).
pub fn parts_of(t: &ShadowTechnique) -> Vec<&'static ShadowDescriptor> {
    let mut v = Vec::new();
    if t.splits.is_some() {
        v.push(&PSSM);
    }
    match t.warp {
        ShadowWarp::Lispsm => v.push(&LISPSM),
        ShadowWarp::Psm => v.push(&PSM),
        ShadowWarp::None => {}
    }
    v.push(filter_descriptor(t.filter));
    v
}

impl ShadowDescriptor {
    /// A JSON description for `info --json` and tools.
    pub fn to_json(&self) -> serde_json::Value {
        let part = match self.part {
            ShadowPart::Filter(_) => "filter",
            ShadowPart::Splits => "splits",
            ShadowPart::Warp(_) => "warp",
        };
        let mut m = self.about.to_json();
        m.extend(
            serde_json::json!({
                "part": part,
                "needs_directional_light": self.needs_directional_light,
                "params": self.params.iter().map(|p| serde_json::json!({
                    "flag": format!("--{}", p.flag), "type": p.kind, "default": p.default,
                    "range": p.range, "doc": p.doc,
                })).collect::<Vec<_>>(),
            })
            .as_object()
            .cloned()
            .unwrap_or_default(),
        );
        serde_json::Value::Object(m)
    }
}
