//! `horizon`: Max 1988; Sloan & Cohen 2000. The shader is `horizon.wgsl`;
//! its comment says how it works. The maps are baked by
//! [`crate::bake::horizon`].

use super::descriptor::{BakedMap, Baker, MapUse, Needs, SurfaceDescriptor};
use super::params::{FADE_DISTANCE, FADE_TEXELS, PARALLAX_OFFSET, SELF_SHADOW};
use crate::about::About;
use crate::bake::horizon::{self, Edges, BASIS_SIZE};

/// Directions the maps are baked with when a material lacks them.
pub const DIRECTIONS: u32 = 8;
/// The maps are baked at twice the height map's resolution while that keeps
/// their longer side within this many texels.
pub const FINE_SIDE: u32 = 2048;
/// ... and at four times while that keeps it within this many: a 256² map
/// bakes as many texels as a 512² one does at twice.
pub const FOUR_FOLD_SIDE: u32 = 1024;

/// How many times finer than `height` its horizon maps are baked: 4 up to
/// [`FOUR_FOLD_SIDE`], 2 up to [`FINE_SIDE`], else 1. The angles are
/// interpolated between texels, where the true horizon is not linear; a
/// finer lattice cuts that error (on Godot's rock map with the sun 10° up,
/// `shadow_agreement_pct` went from 94.7% to 95.4% at twice; on the rock
/// and bricks maps cut to their centre squares and resized to 256², at
/// scale 0.1, head-on, from 97.6–98.9% to 98.0–99.2% and from 95.3–96.4%
/// to 96.3–97.0% at four times over twice), at the square of the factor in
/// bake time and memory.
pub fn upsampling(height: &crate::scene::HeightMap) -> u32 {
    let side = height.width.max(height.height);
    if 4 * side <= FOUR_FOLD_SIDE {
        4
    } else if 2 * side <= FINE_SIDE {
        2
    } else {
        1
    }
}

static BAKER: Baker = Baker {
    name: "horizon",
    // 2: sinusoidal basis weights. 3: texel steps measured in UV, and
    // basis maps for the map's own diagonals (non-square maps). 4: the
    // distance maps, twice the resolution. 5: axes in the a maps,
    // diagonals in the b maps. 6: the fine maps' first texel on the height
    // map's first texel centre. 7: four times finer up to 1024 texels.
    version: 7,
    bake: bake_maps,
};

fn bake_maps(
    height: &crate::scene::HeightMap,
    scale: f32,
    progress: Option<crate::bake::normal::Progress>,
) -> crate::Result<Vec<(&'static str, crate::scene::RgbaImage)>> {
    let fine = horizon::upsampled(height, upsampling(height), Edges::Wrap);
    let map = horizon::bake(&fine, scale, DIRECTIONS, Edges::Wrap, progress)?;
    let [a, b] = <[_; 2]>::try_from(map.to_images()).expect("8 directions fill two maps");
    let [basis_a, basis_b] = <[_; 2]>::try_from(horizon::basis_images(&map.azimuths(), BASIS_SIZE))
        .expect("8 directions fill two basis maps");
    let [dist_a, dist_b] =
        <[_; 2]>::try_from(map.to_distance_images()).expect("8 directions fill two distance maps");
    Ok(vec![
        (HORIZON_A.name, a),
        (HORIZON_B.name, b),
        (BASIS_A.name, basis_a),
        (BASIS_B.name, basis_b),
        (DIST_A.name, dist_a),
        (DIST_B.name, dist_b),
    ])
}

pub static HORIZON_A: BakedMap = BakedMap {
    name: "horizon_a",
    doc: "horizon elevations of the axis directions, texel steps (1, 0), (0, 1), (−1, 0), (0, −1) (0°, 90°, 180°, 270° from +u toward +v), over 90°",
    baker: Some(&BAKER),
};
pub static HORIZON_B: BakedMap = BakedMap {
    name: "horizon_b",
    doc: "horizon elevations of the diagonal directions, texel steps (1, 1), (−1, 1), (−1, −1), (1, −1) (45°, 135°, 225°, 315° on a square map; the map's own diagonals on another), over 90°",
    baker: Some(&BAKER),
};
pub static BASIS_A: BakedMap = BakedMap {
    name: "horizon_basis_a",
    doc: "weights of horizon_a's directions for a UV-space light direction (x, y) at ((x, y) + 1) / 2, for the map's own directions",
    baker: Some(&BAKER),
};
pub static BASIS_B: BakedMap = BakedMap {
    name: "horizon_basis_b",
    doc: "weights of horizon_b's directions, as horizon_basis_a",
    baker: Some(&BAKER),
};

pub static DIST_A: BakedMap = BakedMap {
    name: "horizon_dist_a",
    doc: "UV distance to the sample that sets each horizon of horizon_a, as log2(1 + D·n) / log2(1 + 4n), n the map's longer side",
    baker: Some(&BAKER),
};
pub static DIST_B: BakedMap = BakedMap {
    name: "horizon_dist_b",
    doc: "distances of horizon_b's directions, as horizon_dist_a",
    baker: Some(&BAKER),
};

pub static HORIZON: SurfaceDescriptor = SurfaceDescriptor {
    about: About {
        name: "horizon",
        description: "offset-limited parallax and normal mapping, self-shadows from baked horizon maps turned toward the light",
        citation: "Max 1988; Sloan & Cohen 2000; Welsh 2004; Premecz 2006",
        cost: "≤ 9 height reads (4 for the parallax) + 1 normal fetch + 14 map fetches; a bake of 8 directions per texel",
        artifacts: "Welsh's parallax (too flat at grazing angles); several occluders interpolated between 8 directions; a ±1° soft band at the shadow edge",
    },
    wgsl: include_str!("horizon.wgsl"),
    entry: "surface_horizon",
    needs: Needs {
        height_map: MapUse::Optional,
        normal_map: MapUse::Optional,
        baked_maps: &[&HORIZON_A, &HORIZON_B, &BASIS_A, &BASIS_B, &DIST_A, &DIST_B],
        vertex_attributes: Needs::BASIC_VERTEX,
        directional_light: false,
    },
    displaces: false,
    self_shadows: true,
    params: &[&SELF_SHADOW, &PARALLAX_OFFSET, &FADE_TEXELS, &FADE_DISTANCE],
};
