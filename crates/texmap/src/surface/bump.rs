//! `bump`: Blinn 1978. The shader is `bump.wgsl`; its comment says how it works.

use super::descriptor::{MapUse, Needs, SurfaceDescriptor};

pub static BUMP: SurfaceDescriptor = SurfaceDescriptor {
    name: "bump",
    description: "normals from height-map derivatives",
    citation: "Blinn 1978",
    cost: "4 height fetches + derivatives",
    artifacts: "no parallax, flat silhouettes; 2×2-quad derivative noise at triangle edges",
    wgsl: include_str!("bump.wgsl"),
    entry: "surface_bump",
    needs: Needs::maps(MapUse::Optional, MapUse::Unused),
    displaces: false,
    self_shadows: false,
    params: &[],
};
