//! `parallax-limited`: Welsh 2004. The shader is `parallax_limited.wgsl`; its comment says how it works.

use super::descriptor::{MapUse, Needs, SurfaceDescriptor};
use super::params::{DEPTH_WRITE, FADE_DISTANCE, FADE_TEXELS};
use crate::about::About;

pub static PARALLAX_LIMITED: SurfaceDescriptor = SurfaceDescriptor {
    about: About {
        name: "parallax-limited",
        description: "parallax with offset limiting",
        citation: "Welsh 2004",
        cost: "1 height read",
        artifacts: "relief too flat at oblique angles",
    },
    wgsl: include_str!("parallax_limited.wgsl"),
    entry: "surface_parallax_limited",
    needs: Needs::maps(MapUse::Optional, MapUse::Optional),
    displaces: true,
    self_shadows: false,
    params: &[&DEPTH_WRITE, &FADE_TEXELS, &FADE_DISTANCE],
};
