//! `horizon`: Max 1988; Sloan & Cohen 2000. The shader is `horizon.wgsl`;
//! its comment says how it works. The maps are baked by
//! [`crate::bake::horizon`].

use super::descriptor::{BakedMap, Baker, MapUse, Needs, SurfaceDescriptor};
use super::params;
use crate::about::About;
use crate::bake::horizon::{self, Edges, BASIS_SIZE};

/// Directions the maps are baked with when a material lacks them.
pub const DIRECTIONS: u32 = 8;

static BAKER: Baker = Baker {
    name: "horizon",
    // 2: sinusoidal basis weights. 3: texel steps measured in UV, and
    // basis maps for the map's own diagonals (non-square maps).
    version: 3,
    bake: bake_maps,
};

fn bake_maps(
    height: &crate::scene::HeightMap,
    scale: f32,
    progress: Option<crate::bake::normal::Progress>,
) -> crate::Result<Vec<(&'static str, crate::scene::RgbaImage)>> {
    let map = horizon::bake(height, scale, DIRECTIONS, Edges::Wrap, progress)?;
    let [a, b] = <[_; 2]>::try_from(map.to_images()).expect("8 directions fill two maps");
    let [basis_a, basis_b] = <[_; 2]>::try_from(horizon::basis_images(&map.azimuths(), BASIS_SIZE))
        .expect("8 directions fill two basis maps");
    Ok(vec![
        (HORIZON_A.name, a),
        (HORIZON_B.name, b),
        (BASIS_A.name, basis_a),
        (BASIS_B.name, basis_b),
    ])
}

pub static HORIZON_A: BakedMap = BakedMap {
    name: "horizon_a",
    doc: "horizon elevations of directions 0–3 (texel steps (1, 0), (1, 1), (0, 1), (−1, 1); 0°, 45°, 90°, 135° from +u toward +v on a square map), over 90°",
    baker: Some(&BAKER),
};
pub static HORIZON_B: BakedMap = BakedMap {
    name: "horizon_b",
    doc: "horizon elevations of directions 4–7 (180° to 315°), over 90°",
    baker: Some(&BAKER),
};
pub static BASIS_A: BakedMap = BakedMap {
    name: "horizon_basis_a",
    doc: "weights of directions 0–3 for a UV-space light direction (x, y) at ((x, y) + 1) / 2, for the map's own directions",
    baker: Some(&BAKER),
};
pub static BASIS_B: BakedMap = BakedMap {
    name: "horizon_basis_b",
    doc: "weights of directions 4–7, as horizon_basis_a",
    baker: Some(&BAKER),
};

pub static HORIZON: SurfaceDescriptor = SurfaceDescriptor {
    about: About {
        name: "horizon",
        description: "normal mapping, self-shadows from baked horizon maps",
        citation: "Max 1988; Sloan & Cohen 2000",
        cost: "1 normal fetch + 4 map fetches; a bake of 8 directions per texel",
        artifacts: "no parallax; horizons interpolated between 8 directions; a ±1° soft band at the shadow edge",
    },
    wgsl: include_str!("horizon.wgsl"),
    entry: "surface_horizon",
    needs: Needs {
        height_map: MapUse::Optional,
        normal_map: MapUse::Optional,
        baked_maps: &[&HORIZON_A, &HORIZON_B, &BASIS_A, &BASIS_B],
        vertex_attributes: Needs::BASIC_VERTEX,
        directional_light: false,
    },
    displaces: false,
    self_shadows: true,
    params: &[&params::SELF_SHADOW],
};
