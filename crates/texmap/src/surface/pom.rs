//! `pom`: Tatarchuk 2006. The shader is `pom.wgsl`; its comment says how it works.

use super::descriptor::{MapUse, Needs, SurfaceDescriptor};
use super::params::{
    DEPTH_WRITE, FADE_DISTANCE, FADE_TEXELS, MAX_STEPS, MIN_STEPS, SELF_SHADOW, SOFTNESS,
};
use crate::about::About;

pub static POM: SurfaceDescriptor = SurfaceDescriptor {
    about: About {
        name: "pom",
        description: "linear search + line intersection, soft self-shadows",
        citation: "Tatarchuk 2006",
        cost: "≤ max_steps height reads (+ 10 for the shadow)",
        artifacts: "the linear fit rounds sharp corners; thin features can be missed",
    },
    wgsl: include_str!("pom.wgsl"),
    entry: "surface_pom",
    needs: Needs::maps(MapUse::Optional, MapUse::Optional),
    displaces: true,
    self_shadows: true,
    params: &[
        &MIN_STEPS,
        &MAX_STEPS,
        &SELF_SHADOW,
        &SOFTNESS,
        &DEPTH_WRITE,
        &FADE_TEXELS,
        &FADE_DISTANCE,
    ],
};
