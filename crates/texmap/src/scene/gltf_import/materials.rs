//! Materials and images: glTF materials converted to Blinn-Phong
//! [`Material`]s, and their images decoded once each.

use super::buffers::{percent_decode, read_uri, view_bytes};
use super::primitives::Built;
use super::MAX_TEXTURE_SIZE;
use crate::scene::{Material, RgbaImage};
use crate::{Error, Result};
use glam::Vec4;
use rayon::prelude::*;
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The imported materials and the slot of each glTF material index among
/// them (`None`: the default material).
pub(super) type Materials = (Vec<Material>, HashMap<Option<usize>, usize>);

/// The materials the primitives use, in glTF order with the default one
/// last, and their slots.
pub(super) fn load_materials(
    document: &gltf::Document,
    primitives: &HashMap<usize, Vec<Built>>,
    buffers: &[Vec<u8>],
    path: &Path,
) -> Result<Materials> {
    let fail = |reason: String| Error::gltf(path, reason);
    let used: BTreeSet<usize> = primitives
        .values()
        .flatten()
        .filter_map(|(_, mat)| *mat)
        .collect();
    let needs_default = primitives.values().flatten().any(|(_, mat)| mat.is_none());
    let images = decode_images(document, &used, buffers, path)?;
    let mut materials = Vec::new();
    let mut material_slot: HashMap<Option<usize>, usize> = HashMap::new();
    for &i in &used {
        let m = document
            .materials()
            .nth(i)
            .ok_or_else(|| fail(format!("material {i} is missing")))?;
        material_slot.insert(Some(i), materials.len());
        materials
            .push(convert_material(&m, &images).map_err(|e| fail(format!("material {i}: {e}")))?);
    }
    if needs_default {
        material_slot.insert(None, materials.len());
        materials.push(Material::default());
    }
    Ok((materials, material_slot))
}

/// Decodes the images that the materials `used` refer to, in parallel, once
/// each.
fn decode_images(
    document: &gltf::Document,
    used: &BTreeSet<usize>,
    buffers: &[Vec<u8>],
    path: &Path,
) -> Result<HashMap<usize, Arc<RgbaImage>>> {
    let base = path.parent().unwrap_or(Path::new("."));
    let mut image_ids = BTreeSet::new();
    for m in used.iter().filter_map(|&i| document.materials().nth(i)) {
        if let Some(info) = m.pbr_metallic_roughness().base_color_texture() {
            image_ids.insert(info.texture().source().index());
        }
        if let Some(n) = m.normal_texture() {
            image_ids.insert(n.texture().source().index());
        }
    }
    image_ids
        .par_iter()
        .map(|&i| {
            let img = document
                .images()
                .nth(i)
                .ok_or_else(|| Error::gltf(path, format!("image {i} is missing")))?;
            Ok((i, Arc::new(decode_image(&img, buffers, base, path)?)))
        })
        .collect()
}

fn convert_material(
    m: &gltf::Material,
    images: &HashMap<usize, Arc<RgbaImage>>,
) -> std::result::Result<Material, String> {
    let pbr = m.pbr_metallic_roughness();
    let base_color = Vec4::from_array(pbr.base_color_factor());
    if !base_color.is_finite() {
        return Err("non-finite baseColorFactor".into());
    }
    let roughness = pbr.roughness_factor();
    let metallic = pbr.metallic_factor();
    if !roughness.is_finite() || !metallic.is_finite() {
        return Err("non-finite roughness or metallic factor".into());
    }
    let (shininess, specular) = blinn_phong_from_pbr(roughness, metallic);
    let tex = |t: gltf::Texture, set: u32, what: &str| {
        if set != 0 {
            log::warn!("{what} uses TEXCOORD_{set}; TEXCOORD_0 is used instead");
        }
        images.get(&t.source().index()).cloned()
    };
    let normal = m.normal_texture();
    let normal_scale = normal.as_ref().map(|n| n.scale()).unwrap_or(1.0);
    Ok(Material {
        name: m.name().unwrap_or_default().to_string(),
        base_color,
        base_color_texture: pbr
            .base_color_texture()
            .and_then(|i| tex(i.texture(), i.tex_coord(), "baseColorTexture")),
        normal_texture: normal.and_then(|n| tex(n.texture(), n.tex_coord(), "normalTexture")),
        normal_scale: if normal_scale.is_finite() {
            normal_scale
        } else {
            1.0
        },
        double_sided: m.double_sided(),
        shininess,
        specular,
        ..Material::default()
    })
}

/// Blinn-Phong `(shininess, specular)` from glTF's roughness and metallic
/// factors (see the module documentation).
pub fn blinn_phong_from_pbr(roughness: f32, metallic: f32) -> (f32, f32) {
    let r = roughness.clamp(0.0, 1.0);
    let shininess = if r > 0.0 {
        (2.0 / r.powi(4) - 2.0).clamp(2.0, 512.0)
    } else {
        512.0
    };
    (shininess, 0.04 + 0.96 * metallic.clamp(0.0, 1.0))
}

fn decode_image(
    img: &gltf::Image,
    buffers: &[Vec<u8>],
    base: &Path,
    gltf_path: &Path,
) -> Result<RgbaImage> {
    let i = img.index();
    let (bytes, source_path): (std::borrow::Cow<[u8]>, PathBuf) = match img.source() {
        gltf::image::Source::View { view, .. } => (
            view_bytes(&view, buffers)
                .map_err(|e| Error::gltf(gltf_path, format!("image {i}: {e}")))?
                .into(),
            gltf_path.to_path_buf(),
        ),
        gltf::image::Source::Uri { uri, .. } => {
            let bytes = read_uri(uri, base)
                .map_err(|e| Error::gltf(gltf_path, format!("image {i}: {e}")))?;
            let p = if uri.starts_with("data:") {
                gltf_path.to_path_buf()
            } else {
                percent_decode(uri)
                    .map(|u| base.join(u))
                    .unwrap_or_else(|_| gltf_path.to_path_buf())
            };
            (bytes.into(), p)
        }
    };
    let fail = |reason: String| Error::image(&source_path, format!("image {i}: {reason}"));
    let mut reader = image::ImageReader::new(std::io::Cursor::new(&bytes[..]))
        .with_guessed_format()
        .map_err(|e| fail(e.to_string()))?;
    if reader.format().is_none() {
        return Err(fail("unrecognised image format".into()));
    }
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(65536);
    limits.max_image_height = Some(65536);
    limits.max_alloc = Some(4 << 30);
    reader.limits(limits);
    let decoded = reader.decode().map_err(|e| fail(e.to_string()))?;
    let mut rgba = decoded.to_rgba8();
    drop(decoded);
    let (w, h) = rgba.dimensions();
    if w == 0 || h == 0 {
        return Err(fail("image is empty".into()));
    }
    if w > MAX_TEXTURE_SIZE || h > MAX_TEXTURE_SIZE {
        let s = MAX_TEXTURE_SIZE as f64 / w.max(h) as f64;
        let (nw, nh) = (
            ((w as f64 * s).round() as u32).clamp(1, MAX_TEXTURE_SIZE),
            ((h as f64 * s).round() as u32).clamp(1, MAX_TEXTURE_SIZE),
        );
        log::warn!(
            "{}: image {i} is {w}x{h}; downscaled to {nw}x{nh}",
            source_path.display()
        );
        rgba = image::imageops::resize(&rgba, nw, nh, image::imageops::FilterType::Triangle);
    }
    Ok(rgba)
}
