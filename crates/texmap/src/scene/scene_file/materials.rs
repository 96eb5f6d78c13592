//! The scene file's `[[material]]` entries and the textures they read.

use super::limits::*;
use super::loader::{At, Loader};
use super::raw::{RawMaterial, RawScene};
use crate::scene::procedural;
use crate::scene::{HeightConvention, HeightMap, Material, RgbaImage};
use crate::Result;
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

impl Loader<'_> {
    /// Every `[[material]]`, and each one's index by name.
    pub(super) fn materials(
        &mut self,
        raw: &RawScene,
    ) -> Result<(Vec<Material>, HashMap<String, usize>)> {
        let mut materials = Vec::with_capacity(raw.material.len());
        let mut by_name: HashMap<String, usize> = HashMap::new();
        for (i, m) in raw.material.iter().enumerate() {
            let at = format!("material {}", i + 1);
            let mat = self.material(&at, m)?;
            if by_name.insert(mat.name.clone(), i).is_some() {
                return Err(self.err(
                    &format!("{at} ('{}')", mat.name),
                    format!("name '{}' is already used by another material", mat.name),
                ));
            }
            materials.push(mat);
        }
        Ok((materials, by_name))
    }

    pub(super) fn rgba(&mut self, at: At, field: &str, p: &Path) -> Result<Arc<RgbaImage>> {
        let path = self.file(p);
        if let Some(img) = self.images.get(&path) {
            return Ok(img.clone());
        }
        let img =
            crate::image_io::load_rgba(&path).map_err(|e| self.err(at, format!("{field}: {e}")))?;
        let img = Arc::new(crate::image_io::fit_to_max(
            img,
            crate::scene::gltf_import::MAX_TEXTURE_SIZE,
        ));
        self.images.insert(path, img.clone());
        Ok(img)
    }

    pub(super) fn height(
        &mut self,
        at: At,
        p: &Path,
        convention: HeightConvention,
    ) -> Result<Arc<HeightMap>> {
        let path = self.file(p);
        let key = (path.clone(), convention == HeightConvention::Depth);
        if let Some(h) = self.heights.get(&key) {
            return Ok(h.clone());
        }
        let h = crate::image_io::load_height_map(&path, convention)
            .map_err(|e| self.err(at, format!("height_map: {e}")))?;
        let h = Arc::new(h);
        self.heights.insert(key, h.clone());
        Ok(h)
    }

    pub(super) fn material(&mut self, at: At, m: &RawMaterial) -> Result<Material> {
        if m.name.trim().is_empty() {
            return Err(self.err(at, "name must not be empty"));
        }
        let at = &format!("{at} ('{}')", m.name);
        let mut mat = Material {
            name: m.name.clone(),
            ..Material::default()
        };
        if let Some(c) = &m.color {
            let rgba = match c.len() {
                3 => self.color(at, "color", c, 1.0)?.extend(1.0),
                4 => {
                    let rgb = self.color(at, "color", &c[..3], 1.0)?;
                    let a = self.ranged(at, "color's alpha", c[3], 0.0, 1.0, false)?;
                    rgb.extend(a)
                }
                n => {
                    return Err(self.err(
                        at,
                        format!("color has {n} numbers, not 3 (RGB) or 4 (RGBA)"),
                    ))
                }
            };
            mat.base_color = rgba;
        }
        if let Some(name) = &m.procedural {
            let size = match m.texture_size {
                Some(s) if PROCEDURAL_SIZES.contains(&u32::try_from(s).unwrap_or(0)) => s as u32,
                Some(s) => {
                    return Err(self.err(
                        at,
                        format!(
                            "texture_size {s} must be in {}..={}",
                            PROCEDURAL_SIZES.start(),
                            PROCEDURAL_SIZES.end()
                        ),
                    ))
                }
                None => 512,
            };
            let Some((height, color)) = procedural::material_maps(name, size) else {
                return Err(self.err(
                    at,
                    format!(
                        "procedural '{name}' is not one of {}",
                        PROCEDURAL_NAMES.join(", ")
                    ),
                ));
            };
            mat.base_color_texture = Some(Arc::new(color));
            mat.height_map = height.map(Arc::new);
        } else if m.texture_size.is_some() {
            return Err(self.err(at, "texture_size needs procedural"));
        }
        if let Some(p) = &m.base_color {
            mat.base_color_texture = Some(self.rgba(at, "base_color", p)?);
        }
        if let Some(p) = &m.normal_map {
            mat.normal_texture = Some(self.rgba(at, "normal_map", p)?);
        }
        let convention = match m.height_convention.as_deref() {
            None | Some("height") => HeightConvention::Height,
            Some("depth") => HeightConvention::Depth,
            Some(other) => {
                return Err(self.err(
                    at,
                    format!("height_convention '{other}' is not height or depth"),
                ))
            }
        };
        match &m.height_map {
            // Loaded as heights (white = high) whatever the file's convention.
            Some(p) => mat.height_map = Some(self.height(at, p, convention)?),
            None if m.height_convention.is_some() => {
                return Err(self.err(at, "height_convention needs height_map"))
            }
            None => {}
        }
        if let Some(v) = m.height_scale {
            mat.height_scale = self.ranged(at, "height_scale", v, 0.0, MAX_COORD as f64, false)?;
        }
        if let Some(v) = m.normal_scale {
            mat.normal_scale = self.finite(at, "normal_scale", v)?;
        }
        if m.roughness.is_some() || m.metallic.is_some() {
            let r = match m.roughness {
                Some(v) => self.ranged(at, "roughness", v, 0.0, 1.0, false)?,
                None => 1.0,
            };
            let k = match m.metallic {
                Some(v) => self.ranged(at, "metallic", v, 0.0, 1.0, false)?,
                None => 0.0,
            };
            (mat.shininess, mat.specular) = crate::scene::gltf_import::blinn_phong_from_pbr(r, k);
        }
        if let Some(v) = m.uv_scale {
            mat.uv_scale = self.ranged(at, "uv_scale", v, 0.0, MAX_COORD as f64, true)?;
        }
        if let Some(d) = m.double_sided {
            mat.double_sided = d;
        }
        Ok(mat)
    }
}
