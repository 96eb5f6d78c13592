//! `relief`: Policarpo, Oliveira & Comba 2005. The shader is `relief.wgsl`; its comment says how it works.

use super::descriptor::{MapUse, Needs, SurfaceDescriptor};
use super::params::{
    BINARY_STEPS, DEPTH_BIAS, DEPTH_WRITE, FADE_DISTANCE, FADE_TEXELS, MAX_STEPS, MIN_STEPS,
    SELF_SHADOW, SHADOW_STEPS,
};
use crate::about::About;

pub static RELIEF: SurfaceDescriptor = SurfaceDescriptor {
    about: About {
        name: "relief",
        description: "linear + binary search, hard self-shadows",
        citation: "Policarpo, Oliveira & Comba 2005",
        cost: "≤ max_steps + binary_steps height reads (+ shadow_steps)",
        artifacts: "features thinner than one linear step can be missed",
    },
    wgsl: include_str!("relief.wgsl"),
    entry: "surface_relief",
    needs: Needs::maps(MapUse::Optional, MapUse::Optional),
    displaces: true,
    self_shadows: true,
    // In the order the shader applies them: the bias scales the ray, then
    // the searches, the shadow ray and the depth written.
    params: &[
        &DEPTH_BIAS,
        &MIN_STEPS,
        &MAX_STEPS,
        &BINARY_STEPS,
        &SELF_SHADOW,
        &SHADOW_STEPS,
        &DEPTH_WRITE,
        &FADE_TEXELS,
        &FADE_DISTANCE,
    ],
};
