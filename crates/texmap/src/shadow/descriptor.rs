//! The shadow techniques as data. A shadow technique is a filter,
//! optionally on parallel splits, optionally warped
//! ([`super::ShadowTechnique`]); each of those parts has one descriptor
//! (a filter's in its own module under [`super::filters`]), and every name
//! the command line takes is built from them (`pssm+lispsm+vsm`). `parse`, `name`, `info --json`, the gallery and the
//! evaluations read these.

use super::param::{Access, Numbered, ShadowParam, ShadowParamKind};
use crate::about::About;

/// Which part of a [`super::ShadowTechnique`] a descriptor sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShadowPart {
    /// The lookup's filter ([`super::filters`]).
    Filter,
    /// Parallel splits (`pssm`).
    Splits,
    /// A warp of each map ([`super::warps`]).
    Warp,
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
    doc: "Side of each shadow map (each split's, for pssm).",
    kind: ShadowParamKind::Size { min: 16 },
    default: "2048",
    access: Access::Settings,
};
pub static STABILIZE: ShadowParam = ShadowParam {
    flag: "stabilize",
    doc: "Snap orthographic maps to texels so shadows do not swim (not with warps).",
    kind: ShadowParamKind::Bool,
    default: "false",
    access: Access::Settings,
};
pub static VSM_ANISOTROPY: ShadowParam = ShadowParam {
    flag: "vsm-anisotropy",
    doc: "Anisotropic filtering of the moment map.",
    kind: ShadowParamKind::Choice(&[1, 2, 4, 8, 16]),
    default: "1",
    access: Access::Settings,
};
pub static MOMENTS: ShadowParam = ShadowParam {
    flag: "moments",
    doc: "Moment storage: 32-bit floats where they filter, else two 16-bit halves per moment.",
    kind: ShadowParamKind::Words {
        words: &["auto", "f32", "f16"],
        numbered: None,
    },
    default: "auto",
    access: Access::Settings,
};
pub static MOMENT_PREFILTER: ShadowParam = ShadowParam {
    flag: "moment-prefilter",
    doc: "How moment maps are prefiltered: auto (the renderer's choice, today the fragment passes), fragment, or compute (one compute pass where the adapter runs it and the map holds at most two moments, else the fragment passes; faster or slower than them by the CPU under lavapipe).",
    kind: ShadowParamKind::Words {
        words: &["auto", "fragment", "compute"],
        numbered: None,
    },
    default: "auto",
    access: Access::Settings,
};
pub static SPLITS: ShadowParam = ShadowParam {
    flag: "splits",
    doc: "Number of splits.",
    kind: ShadowParamKind::Whole { min: 1, max: 8 },
    default: "3",
    access: Access::Settings,
};
pub static SPLIT_SCHEME: ShadowParam = ShadowParam {
    flag: "split-scheme",
    doc: "Where the splits cut the view range (Zhang et al. 2006).",
    kind: ShadowParamKind::Words {
        words: &["uniform", "log", "practical"],
        numbered: Some(Numbered {
            word: "practical",
            arg: "LAMBDA",
            lo: 0.0,
            hi: 1.0,
        }),
    },
    default: "practical:0.5",
    access: Access::Settings,
};
pub static SPLIT_BLEND: ShadowParam = ShadowParam {
    flag: "split-blend",
    doc: "Share of each split's depth range that fades into the next.",
    kind: ShadowParamKind::Number {
        min: 0.0,
        max: 0.5,
        open_max: false,
    },
    default: "0",
    access: Access::Settings,
};
pub static DEBUG_SPLITS: ShadowParam = ShadowParam {
    flag: "debug-splits",
    doc: "Colour pixels by split.",
    kind: ShadowParamKind::Bool,
    default: "false",
    access: Access::Settings,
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

impl ShadowDescriptor {
    /// A filter's part: it works under every light.
    pub const fn filter(about: About, params: &'static [&'static ShadowParam]) -> Self {
        ShadowDescriptor {
            about,
            part: ShadowPart::Filter,
            needs_directional_light: false,
            params,
        }
    }

    /// A JSON description for `info --json` and tools.
    pub fn to_json(&self) -> serde_json::Value {
        let part = match self.part {
            ShadowPart::Filter => "filter",
            ShadowPart::Splits => "splits",
            ShadowPart::Warp => "warp",
        };
        let mut m = self.about.to_json();
        m.extend(
            serde_json::json!({
                "part": part,
                "needs_directional_light": self.needs_directional_light,
                "params": self.params.iter().map(|p| p.to_json()).collect::<Vec<_>>(),
            })
            .as_object()
            .cloned()
            .unwrap_or_default(),
        );
        serde_json::Value::Object(m)
    }
}
