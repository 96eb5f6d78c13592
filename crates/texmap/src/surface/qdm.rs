//! `qdm`: quadtree displacement mapping, an exact trace of the bilinear
//! height field over its maximum mipmap (Tevs, Ihrke & Seidel 2008;
//! Drobot 2009). The shader is `qdm.wgsl`; its comment says how it works.
//! The maximum mipmap is baked by [`crate::bake::max_mip`].

use super::descriptor::{BakedMap, Baker, MapUse, Needs, SurfaceDescriptor};
use super::params::{DEPTH_WRITE, FADE_DISTANCE, FADE_TEXELS, QDM_STEPS, SELF_SHADOW};
use crate::about::About;
use crate::bake::max_mip;

static BAKER: Baker = Baker {
    name: "max-mip",
    version: 1,
    bake: bake_map,
};

fn bake_map(
    height: &crate::scene::HeightMap,
    _scale: f32,
    progress: Option<crate::bake::normal::Progress>,
) -> crate::Result<Vec<(&'static str, crate::scene::RgbaImage)>> {
    let image = max_mip::bake(height).to_image();
    if let Some(p) = progress {
        p(1, 1);
    }
    Ok(vec![(MAX_MIP_MAP.name, image)])
}

pub static MAX_MIP_MAP: BakedMap = BakedMap {
    name: "max_mip",
    doc: "maximum mipmap: every level's least depth (highest point) in 16 bits (R high byte, G low; qdm reads R alone, a bound rounded toward the top), level 0 at the origin, the others in a column to its right",
    baker: Some(&BAKER),
};

pub static QDM: SurfaceDescriptor = SurfaceDescriptor {
    about: About {
        name: "qdm",
        description: "quadtree displacement: exact trace over a maximum mipmap, hard self-shadows",
        citation: "Tevs, Ihrke & Seidel 2008; Drobot 2009",
        cost: "1 gather of the maximum mipmap a block of four sibling nodes entered + 1 gather a cell tested (≤ qdm_steps nodes and cells), the same for the light ray; a maximum-mipmap bake (one pass over the map)",
        artifacts: "exact against the bilinear height field; reads full resolution, so it aliases where a pixel covers many texels",
    },
    wgsl: include_str!("qdm.wgsl"),
    entry: "surface_qdm",
    needs: Needs {
        height_map: MapUse::Optional,
        normal_map: MapUse::Optional,
        baked_maps: &[&MAX_MIP_MAP],
        vertex_attributes: Needs::BASIC_VERTEX,
        directional_light: false,
    },
    displaces: true,
    self_shadows: true,
    params: &[&QDM_STEPS, &SELF_SHADOW, &DEPTH_WRITE, &FADE_TEXELS, &FADE_DISTANCE],
};
