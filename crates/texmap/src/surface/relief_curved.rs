//! `relief-curved`: Oliveira & Policarpo 2005. The shader is
//! `relief_curved.wgsl`; its comment says how it works. The quadrics are
//! fitted per vertex at load ([`crate::scene::curvature`]).

use super::descriptor::{MapUse, Needs, SurfaceDescriptor, VertexAttribute};
use super::params::{
    BINARY_STEPS, DEPTH_WRITE, FADE_DISTANCE, FADE_TEXELS, MAX_STEPS, MIN_STEPS, SELF_SHADOW,
    SHADOW_STEPS,
};
use crate::about::About;

pub static RELIEF_CURVED: SurfaceDescriptor = SurfaceDescriptor {
    about: About {
        name: "relief-curved",
        description: "relief mapping over per-vertex quadrics, silhouettes from rays that miss",
        citation: "Oliveira & Policarpo 2005",
        cost: "relief's reads (≤ max_steps + binary_steps, + shadow_steps); quadrics fitted per vertex at load",
        artifacts: "no xy term in the quadric: exact only along principal directions; thin features missed as in relief",
    },
    wgsl: include_str!("relief_curved.wgsl"),
    entry: "surface_relief_curved",
    needs: Needs {
        height_map: MapUse::Optional,
        normal_map: MapUse::Optional,
        baked_maps: &[],
        vertex_attributes: &[
            VertexAttribute::Position,
            VertexAttribute::Normal,
            VertexAttribute::Uv,
            VertexAttribute::Tangent,
            VertexAttribute::Curvature,
        ],
        directional_light: false,
    },
    displaces: true,
    self_shadows: true,
    params: &[&MIN_STEPS, &MAX_STEPS, &BINARY_STEPS, &SELF_SHADOW, &SHADOW_STEPS, &DEPTH_WRITE, &FADE_TEXELS, &FADE_DISTANCE],
};
