//! `cone`: relaxed cone stepping, Policarpo & Oliveira 2007 (GPU Gems 3,
//! ch. 18). The shader is `cone.wgsl`; its comment says how it works. The
//! cone map is baked by [`crate::bake::cone`].

use super::descriptor::{BakedMap, Baker, MapUse, Needs, SurfaceDescriptor};
use super::params::{
    BINARY_STEPS, CONE_STEPS, DEPTH_WRITE, FADE_DISTANCE, FADE_TEXELS, SELF_SHADOW, SHADOW_STEPS,
};
use crate::about::About;
use crate::bake::{cone, Edges};

static BAKER: Baker = Baker {
    name: "cone",
    // 2: texels measured as squares of the shorter side (maps taller than
    // wide had cones too wide along v).
    version: 2,
    bake: bake_map,
};

fn bake_map(
    height: &crate::scene::HeightMap,
    scale: f32,
    progress: Option<crate::bake::normal::Progress>,
) -> crate::Result<Vec<(&'static str, crate::scene::RgbaImage)>> {
    let map = cone::bake(height, scale, Edges::Wrap, progress)?;
    Ok(vec![(CONE_MAP.name, map.to_image())])
}

pub static CONE_MAP: BakedMap = BakedMap {
    name: "cone",
    doc: "relaxed cone ratios (map widths of radius per unit depth) as √ratio in R",
    baker: Some(&BAKER),
};

pub static CONE: SurfaceDescriptor = SurfaceDescriptor {
    about: About {
        name: "cone",
        description: "relaxed cone stepping + binary search, hard self-shadows",
        citation: "Policarpo & Oliveira 2007",
        cost: "1 cone-map read a step (≤ cone_steps) + ≤ binary_steps height reads + the light ray's steps (≤ shadow_steps); a cone-map bake",
        artifacts: "cones are interpolated between texels and steps move at least a texel, so thinner features can be stepped over",
    },
    wgsl: include_str!("cone.wgsl"),
    entry: "surface_cone",
    needs: Needs {
        height_map: MapUse::Optional,
        normal_map: MapUse::Optional,
        baked_maps: &[&CONE_MAP],
        vertex_attributes: Needs::BASIC_VERTEX,
        directional_light: false,
    },
    displaces: true,
    self_shadows: true,
    params: &[&CONE_STEPS, &BINARY_STEPS, &SELF_SHADOW, &SHADOW_STEPS, &DEPTH_WRITE, &FADE_TEXELS, &FADE_DISTANCE],
};
