//! `flat`. The shader is `flat.wgsl`; its comment says how it works.

use super::descriptor::{MapUse, Needs, SurfaceDescriptor};

pub static FLAT: SurfaceDescriptor = SurfaceDescriptor {
    name: "flat",
    description: "plain texture, vertex normals",
    citation: "",
    cost: "one colour fetch",
    artifacts: "no detail",
    wgsl: include_str!("flat.wgsl"),
    entry: "surface_flat",
    needs: Needs::maps(MapUse::Unused, MapUse::Unused),
    displaces: false,
    self_shadows: false,
    params: &[],
};
