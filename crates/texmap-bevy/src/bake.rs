//! What a material needs made when its height map loads: the heights as
//! texmap's shaders read them (white = high, R16Float, with texmap's mip
//! chain) and the maps its technique reads (a cone map, horizon maps, a
//! maximum mipmap), baked by texmap's own bakers on Bevy's async compute
//! pool, cached on disk as texmap caches its bakes (`TEXMAP_CACHE_DIR`,
//! else `~/.cache/texmap`), with a progress line in the log.

use crate::material::{HeightConvention, TexmapMaterial, TexmapSurface};
use crate::technique::Technique;
use bevy::asset::{AssetId, Assets, RenderAssetUsages};
use bevy::image::{Image, ImageAddressMode, ImageFilterMode, ImageSampler, ImageSamplerDescriptor};
use bevy::log::{error, info};
use bevy::math::UVec2;
use bevy::prelude::{ResMut, Resource};
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};
use bevy::tasks::{block_on, futures_lite::future, AsyncComputeTaskPool, Task};
use std::sync::atomic::{AtomicU64, Ordering};
use texmap::maps::{HeightMap, RgbaImage};
use texmap::surface::at_load::{bake_cached, cache_dir};
use texmap::surface::Baker;

/// The inputs a material's prepared maps were made from.
#[derive(Clone, Debug, PartialEq)]
pub struct BakeKey {
    image: AssetId<Image>,
    technique: Technique,
    convention: HeightConvention,
    scale_bits: u32,
}

impl BakeKey {
    /// The key of `m`'s current inputs; `None` without a height map.
    pub fn of(m: &TexmapSurface) -> Option<BakeKey> {
        Some(BakeKey {
            image: m.height_map.as_ref()?.id(),
            technique: m.technique,
            convention: m.convention,
            scale_bits: m.height_scale.to_bits(),
        })
    }
}

/// What a bake returns.
pub(crate) struct Prepared {
    heights: Image,
    size: UVec2,
    baked: Vec<(&'static str, Image)>,
}

type Running = (
    AssetId<TexmapMaterial>,
    BakeKey,
    Task<Result<Prepared, String>>,
);

/// Bakes in flight, and those that failed (not retried until the inputs
/// change).
#[derive(Resource, Default)]
pub struct Bakes {
    running: Vec<Running>,
    failed: Vec<(AssetId<TexmapMaterial>, BakeKey)>,
}

impl Bakes {
    /// Whether any bake is still running.
    pub fn busy(&self) -> bool {
        !self.running.is_empty()
    }
}

/// Starts a bake for every material whose height map has loaded and whose
/// prepared maps are missing or stale.
pub(crate) fn start_bakes(
    materials: ResMut<Assets<TexmapMaterial>>,
    images: ResMut<Assets<Image>>,
    mut bakes: ResMut<Bakes>,
) {
    for (id, m) in materials.iter() {
        let s = &m.extension;
        let Some(key) = BakeKey::of(s) else { continue };
        let known = |r: &(AssetId<TexmapMaterial>, BakeKey)| r.0 == id && r.1 == key;
        if s.prepared.as_ref() == Some(&key)
            || bakes.running.iter().any(|r| r.0 == id && r.1 == key)
            || bakes.failed.iter().any(known)
        {
            continue;
        }
        let Some(image) = s.height_map.as_ref().and_then(|h| images.get(h)) else {
            continue;
        };
        let heights = match heights_of(image, s.convention) {
            Ok(h) => h,
            Err(e) => {
                error!("texmap: {e}");
                bakes.failed.push((id, key));
                continue;
            }
        };
        let (technique, scale) = (s.technique, s.height_scale);
        let task =
            AsyncComputeTaskPool::get().spawn(async move { prepare(&heights, technique, scale) });
        bakes.running.push((id, key, task));
    }
}

/// Hands finished bakes to their materials.
pub(crate) fn finish_bakes(
    mut materials: ResMut<Assets<TexmapMaterial>>,
    mut images: ResMut<Assets<Image>>,
    mut bakes: ResMut<Bakes>,
) {
    let mut i = 0;
    while i < bakes.running.len() {
        let Some(result) = block_on(future::poll_once(&mut bakes.running[i].2)) else {
            i += 1;
            continue;
        };
        let (id, key, _) = bakes.running.swap_remove(i);
        let prepared = match result {
            Ok(p) => p,
            Err(e) => {
                error!("texmap: {e}");
                bakes.failed.push((id, key));
                continue;
            }
        };
        let Some(mut m) = materials.get_mut(id) else {
            continue;
        };
        let s = &mut m.extension;
        // Inputs changed while it baked: the next start_bakes bakes again.
        if BakeKey::of(s).as_ref() != Some(&key) {
            continue;
        }
        s.heights = Some(images.add(prepared.heights));
        s.height_size = prepared.size;
        for (name, img) in prepared.baked {
            if let Some(slot) = s.baked_slot(name) {
                *slot = Some(images.add(img));
            }
        }
        s.prepared = Some(key);
    }
}

/// Reads a loaded image's first channel as a height field (white = high).
pub fn heights_of(image: &Image, convention: HeightConvention) -> Result<HeightMap, String> {
    let (w, h) = (image.width(), image.height());
    let data = image
        .data
        .as_ref()
        .ok_or("the height map has no CPU copy (load it with RenderAssetUsages::MAIN_WORLD)")?;
    let format = image.texture_descriptor.format;
    let (bytes, read): (usize, fn(&[u8]) -> f32) = match format {
        TextureFormat::R8Unorm | TextureFormat::Rg8Unorm => (format_bytes(format), unorm8),
        TextureFormat::Rgba8Unorm | TextureFormat::Rgba8UnormSrgb => (4, unorm8),
        TextureFormat::Bgra8Unorm | TextureFormat::Bgra8UnormSrgb => (4, |p| unorm8(&p[2..])),
        TextureFormat::R16Unorm | TextureFormat::Rg16Unorm | TextureFormat::Rgba16Unorm => {
            (format_bytes(format), unorm16)
        }
        TextureFormat::R16Float | TextureFormat::Rgba16Float => (format_bytes(format), float16),
        TextureFormat::R32Float | TextureFormat::Rgba32Float => (format_bytes(format), float32),
        other => {
            return Err(format!(
                "height maps in {other:?} are not read; use an 8- or 16-bit grey or RGBA image"
            ))
        }
    };
    let texels = (w * h) as usize;
    if data.len() < texels * bytes {
        return Err(format!(
            "the height map's data is short: {} bytes for {w}×{h}",
            data.len()
        ));
    }
    let values = data.chunks_exact(bytes).take(texels).map(read).collect();
    let map = HeightMap::new(w, h, values);
    Ok(map.to_heights(match convention {
        HeightConvention::Height => texmap::maps::HeightConvention::Height,
        HeightConvention::Depth => texmap::maps::HeightConvention::Depth,
    }))
}

fn format_bytes(format: TextureFormat) -> usize {
    match format {
        TextureFormat::R8Unorm => 1,
        TextureFormat::Rg8Unorm | TextureFormat::R16Unorm | TextureFormat::R16Float => 2,
        TextureFormat::Rg16Unorm | TextureFormat::R32Float => 4,
        TextureFormat::Rgba16Unorm | TextureFormat::Rgba16Float => 8,
        _ => 16,
    }
}

fn unorm8(p: &[u8]) -> f32 {
    f32::from(p[0]) / 255.0
}

fn unorm16(p: &[u8]) -> f32 {
    f32::from(u16::from_le_bytes([p[0], p[1]])) / 65535.0
}

fn float16(p: &[u8]) -> f32 {
    half::f16::from_le_bytes([p[0], p[1]]).to_f32()
}

fn float32(p: &[u8]) -> f32 {
    f32::from_le_bytes([p[0], p[1], p[2], p[3]])
}

/// The heights and `technique`'s maps for `heights` at `scale` map widths.
fn prepare(heights: &HeightMap, technique: Technique, scale: f32) -> Result<Prepared, String> {
    let d = technique.texmap().descriptor();
    let mut bakers: Vec<&'static Baker> = Vec::new();
    for b in d.needs.baked_maps.iter().filter_map(|m| m.baker) {
        if !bakers.contains(&b) {
            bakers.push(b);
        }
    }
    let cache = cache_dir();
    let (w, h) = (heights.width, heights.height);
    let mut baked = Vec::new();
    for baker in bakers {
        let names: Vec<&'static str> = d
            .needs
            .baked_maps
            .iter()
            .filter(|m| m.baker == Some(baker))
            .map(|m| m.name)
            .collect();
        let quarter = AtomicU64::new(0);
        let progress = |done: u64, total: u64| {
            let q = 4 * done / total.max(1);
            if q > quarter.fetch_max(q, Ordering::Relaxed) {
                info!(
                    "texmap: baking {} maps for {w}×{h} heights: {}%",
                    baker.name,
                    25 * q
                );
            }
        };
        let start = std::time::Instant::now();
        let (maps, cached) =
            bake_cached(baker, heights, scale, &names, cache.as_deref(), &progress)
                .map_err(|e| format!("baking {} maps: {e}", baker.name))?;
        let how = if cached {
            "read from the cache"
        } else {
            "baked"
        };
        info!(
            "texmap: {} maps for {w}×{h} heights {how} in {:.2} s",
            baker.name,
            start.elapsed().as_secs_f64()
        );
        baked.extend(maps.iter().map(|(name, img)| (*name, baked_image(img))));
    }
    Ok(Prepared {
        heights: height_image(heights),
        size: UVec2::new(w, h),
        baked,
    })
}

/// The sampler texmap's materials use: repeat, trilinear.
fn sampler() -> ImageSampler {
    ImageSampler::Descriptor(ImageSamplerDescriptor {
        label: Some("texmap material sampler".into()),
        address_mode_u: ImageAddressMode::Repeat,
        address_mode_v: ImageAddressMode::Repeat,
        address_mode_w: ImageAddressMode::Repeat,
        mag_filter: ImageFilterMode::Linear,
        min_filter: ImageFilterMode::Linear,
        mipmap_filter: ImageFilterMode::Linear,
        ..ImageSamplerDescriptor::default()
    })
}

/// An image with every level of its mip chain in `levels`, largest first.
/// `main_world` keeps a CPU copy (needed to bake from it).
fn with_mips(
    w: u32,
    h: u32,
    levels: u32,
    data: Vec<u8>,
    format: TextureFormat,
    main_world: bool,
) -> Image {
    let size = Extent3d {
        width: w,
        height: h,
        depth_or_array_layers: 1,
    };
    let usage = if main_world {
        RenderAssetUsages::default()
    } else {
        RenderAssetUsages::RENDER_WORLD
    };
    let mut img = Image::new_uninit(size, TextureDimension::D2, format, usage);
    img.texture_descriptor.mip_level_count = levels;
    img.data = Some(data);
    img.sampler = sampler();
    img
}

/// The heights as texmap's renderer uploads them: R16Float, texmap's mips.
fn height_image(map: &HeightMap) -> Image {
    let chain = texmap::mips::height_chain(&map.values, map.width, map.height);
    let data = chain
        .iter()
        .flat_map(|(values, _, _)| {
            values
                .iter()
                .flat_map(|&v| half::f16::from_f32(v).to_le_bytes())
        })
        .collect();
    with_mips(
        map.width,
        map.height,
        chain.len() as u32,
        data,
        TextureFormat::R16Float,
        false,
    )
}

/// A baked map as texmap's renderer uploads it: linear RGBA8, each channel
/// averaged alone down the chain.
fn baked_image(img: &RgbaImage) -> Image {
    let chain = texmap::mips::rgba_chain(img, false, false);
    let data = chain
        .iter()
        .flat_map(|l| l.as_raw().iter().copied())
        .collect();
    let levels = chain.len() as u32;
    with_mips(
        img.width(),
        img.height(),
        levels,
        data,
        TextureFormat::Rgba8Unorm,
        false,
    )
}

/// An RGBA8 image with texmap's mip chain, repeat-addressed and trilinear:
/// sRGB colour maps averaged in linear space (`srgb`), normal maps
/// renormalised (`normal`), other maps averaged as values. It keeps its
/// CPU copy, so that a [`crate::TexmapSurface`] can bake from it.
pub fn rgba_image(img: &RgbaImage, srgb: bool, normal: bool) -> Image {
    let chain = texmap::mips::rgba_chain(img, srgb, normal);
    let data = chain
        .iter()
        .flat_map(|l| l.as_raw().iter().copied())
        .collect();
    let format = if srgb {
        TextureFormat::Rgba8UnormSrgb
    } else {
        TextureFormat::Rgba8Unorm
    };
    with_mips(
        img.width(),
        img.height(),
        chain.len() as u32,
        data,
        format,
        true,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grey(values: &[u8], format: TextureFormat) -> Image {
        let size = Extent3d {
            width: values.len() as u32,
            height: 1,
            depth_or_array_layers: 1,
        };
        let data = match format {
            TextureFormat::R8Unorm => values.to_vec(),
            _ => values.iter().flat_map(|&v| [v, 0, 0, 255]).collect(),
        };
        Image::new(
            size,
            TextureDimension::D2,
            data,
            format,
            RenderAssetUsages::default(),
        )
    }

    #[test]
    fn depth_maps_turn_into_heights() {
        let img = grey(&[0, 255], TextureFormat::Rgba8UnormSrgb);
        let h = heights_of(&img, HeightConvention::Depth).unwrap();
        assert_eq!(h.values, [1.0, 0.0]);
        let h = heights_of(
            &grey(&[51], TextureFormat::R8Unorm),
            HeightConvention::Height,
        )
        .unwrap();
        assert_eq!(h.values, [0.2]);
    }

    #[test]
    fn unread_formats_are_one_line_errors() {
        let size = Extent3d {
            width: 1,
            height: 1,
            depth_or_array_layers: 1,
        };
        let img = Image::new_fill(
            size,
            TextureDimension::D2,
            &[0; 4],
            TextureFormat::Rgba8Sint,
            RenderAssetUsages::default(),
        );
        let e = heights_of(&img, HeightConvention::Height).unwrap_err();
        assert!(e.contains("Rgba8Sint") && !e.contains('\n'), "{e}");
    }

    #[test]
    fn prepared_images_carry_full_chains() {
        let map = HeightMap::from_fn(8, 4, |u, _| u);
        let img = height_image(&map);
        assert_eq!(img.texture_descriptor.mip_level_count, 4);
        // 8×4 + 4×2 + 2×1 + 1×1 texels of two bytes.
        assert_eq!(img.data.as_ref().unwrap().len(), 2 * (32 + 8 + 2 + 1));
        let p = prepare(&map, Technique::Cone, 0.1).unwrap();
        assert_eq!(p.baked.len(), 1);
        assert_eq!(p.baked[0].0, "cone");
        assert_eq!(p.size, UVec2::new(8, 4));
    }
}
