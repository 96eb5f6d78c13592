//! `parallax`: Kaneko et al. 2001. The shader is `parallax.wgsl`; its comment says how it works.

use super::descriptor::{MapUse, Needs, SurfaceDescriptor};
use super::params::{DEPTH_WRITE, FADE_DISTANCE, FADE_TEXELS};
use crate::about::About;

pub static PARALLAX: SurfaceDescriptor = SurfaceDescriptor {
    about: About {
        name: "parallax",
        description: "uv shifted by e.xy/e.z times depth",
        citation: "Kaneko et al. 2001",
        cost: "1 height read",
        artifacts: "smears at grazing angles, where e.xy/e.z grows without bound",
    },
    wgsl: include_str!("parallax.wgsl"),
    entry: "surface_parallax",
    needs: Needs::maps(MapUse::Optional, MapUse::Optional),
    displaces: true,
    self_shadows: false,
    params: &[&DEPTH_WRITE, &FADE_TEXELS, &FADE_DISTANCE],
};
