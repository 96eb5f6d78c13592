//! `relief`: Policarpo, Oliveira & Comba 2005. The shader is `relief.wgsl`; its comment says how it works.

use super::descriptor::{MapUse, Needs, SurfaceDescriptor};
use super::params;

pub static RELIEF: SurfaceDescriptor = SurfaceDescriptor {
    name: "relief",
    description: "linear + binary search, hard self-shadows",
    citation: "Policarpo, Oliveira & Comba 2005",
    cost: "≤ max_steps + binary_steps height reads (+ shadow_steps)",
    artifacts: "features thinner than one linear step can be missed",
    wgsl: include_str!("relief.wgsl"),
    entry: "surface_relief",
    needs: Needs::maps(MapUse::Optional, MapUse::Optional),
    displaces: true,
    self_shadows: true,
    params: &[
        &params::MIN_STEPS,
        &params::MAX_STEPS,
        &params::BINARY_STEPS,
        &params::DEPTH_BIAS,
        &params::SELF_SHADOW,
        &params::SHADOW_STEPS,
        &params::DEPTH_WRITE,
    ],
};
