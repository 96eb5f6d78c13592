//! `steep`: linear search baseline. The shader is `steep.wgsl`; its comment says how it works.

use super::descriptor::{MapUse, Needs, SurfaceDescriptor};
use super::params::{DEPTH_WRITE, FADE_DISTANCE, FADE_TEXELS, MAX_STEPS};
use crate::about::About;

pub static STEEP: SurfaceDescriptor = SurfaceDescriptor {
    about: About {
        name: "steep",
        description: "fixed-step linear search",
        citation: "linear search baseline",
        cost: "≤ max_steps height reads",
        artifacts: "stair-stepping, missed thin features",
    },
    wgsl: include_str!("steep.wgsl"),
    entry: "surface_steep",
    needs: Needs::maps(MapUse::Optional, MapUse::Optional),
    displaces: true,
    self_shadows: false,
    params: &[&MAX_STEPS, &DEPTH_WRITE, &FADE_TEXELS, &FADE_DISTANCE],
};
