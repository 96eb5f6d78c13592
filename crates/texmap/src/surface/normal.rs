//! `normal`: Peercy, Airey & Cabral 1997. The shader is `normal.wgsl`; its comment says how it works.

use super::descriptor::{MapUse, Needs, SurfaceDescriptor};

pub static NORMAL: SurfaceDescriptor = SurfaceDescriptor {
    name: "normal",
    description: "tangent-space normal map",
    citation: "Peercy, Airey & Cabral 1997",
    cost: "1 normal-map fetch",
    artifacts: "no parallax, flat silhouettes; needs a tangent frame (MikkTSpace)",
    wgsl: include_str!("normal.wgsl"),
    entry: "surface_normal",
    needs: Needs::maps(MapUse::Optional, MapUse::Optional),
    displaces: false,
    self_shadows: false,
    params: &[],
};
