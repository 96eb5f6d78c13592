//! Texture overrides applied to every material of a scene, and the normal
//! map baked from a material's height map.
//!
//! A normal map baked here uses [`height_to_normal_map`] with the scale the
//! built-in scenes use, `height_scale / world_per_uv` ([`Scene::world_per_uv`]),
//! so bump, normal and the parallax techniques describe the same surface.

use super::{HeightConvention, HeightMap, RgbaImage, Scene};
use crate::bake::normal::height_to_normal_map;
use crate::Result;
use glam::Vec3;
use std::path::Path;
use std::sync::Arc;

/// Textures (and a height scale) to put on every material of a scene, as
/// `render --base-color/--normal-map/--height/--scale` give them.
#[derive(Clone, Debug, Default)]
pub struct TextureOverrides {
    /// Replaces every colour map; the materials' colour factors become white
    /// (alpha is kept), so the image shows as it is.
    pub base_color: Option<Arc<RgbaImage>>,
    /// Replaces every normal map (with `normal_scale` 1).
    pub normal_map: Option<Arc<RgbaImage>>,
    /// Replaces every height map (white = high). Without `normal_map`, each
    /// material also gets a normal map baked from it.
    pub height_map: Option<Arc<HeightMap>>,
    /// Replaces every material's height scale (world units).
    pub height_scale: Option<f32>,
}

impl TextureOverrides {
    /// Loads the given files with [`crate::image_io`]; `convention` says how
    /// the height map runs (a depth map is turned into heights here).
    pub fn load(
        base_color: Option<&Path>,
        normal_map: Option<&Path>,
        height_map: Option<&Path>,
        convention: HeightConvention,
        height_scale: Option<f32>,
    ) -> Result<Self> {
        if let Some(s) = height_scale {
            if !(s.is_finite() && s >= 0.0) {
                return Err(crate::Error::param(
                    "height scale",
                    format!("{s} must be a finite number >= 0"),
                ));
            }
        }
        let rgba = |p: Option<&Path>| {
            p.map(|p| crate::image_io::load_rgba(p).map(Arc::new))
                .transpose()
        };
        Ok(TextureOverrides {
            base_color: rgba(base_color)?,
            normal_map: rgba(normal_map)?,
            height_map: height_map
                .map(|p| crate::image_io::load_height_map(p, convention).map(Arc::new))
                .transpose()?,
            height_scale,
        })
    }

    /// Whether nothing is overridden.
    pub fn is_empty(&self) -> bool {
        self.base_color.is_none()
            && self.normal_map.is_none()
            && self.height_map.is_none()
            && self.height_scale.is_none()
    }
}

impl Scene {
    /// World units per unit of the texture coordinates that material
    /// `material` samples (mesh UVs times its `uv_scale`) over the instances
    /// that use it: the square root of their world-space triangle area over
    /// their UV area, so larger triangles weigh more. `None` when no instance
    /// uses it or their UV area is zero.
    pub fn world_per_uv(&self, material: usize) -> Option<f32> {
        let uv_scale = self.materials.get(material)?.uv_scale as f64;
        let (mut world, mut uv) = (0f64, 0f64);
        for inst in self.instances.iter().filter(|i| i.material == material) {
            let m = &inst.mesh;
            let n = m.positions.len().min(m.uvs.len());
            for tri in m.indices.chunks_exact(3) {
                if tri.iter().any(|&i| i as usize >= n) {
                    continue;
                }
                let p = |k: usize| {
                    let q = Vec3::from(m.positions[tri[k] as usize]);
                    inst.model_to_world.transform_point3(q).as_dvec3()
                };
                let t = |k: usize| glam::Vec2::from(m.uvs[tri[k] as usize]).as_dvec2();
                let a = (p(1) - p(0)).cross(p(2) - p(0)).length();
                let b = (t(1) - t(0)).perp_dot(t(2) - t(0)).abs();
                if a.is_finite() && b.is_finite() {
                    world += a;
                    uv += b * uv_scale * uv_scale;
                }
            }
        }
        let r = (world / uv).sqrt();
        (r.is_finite() && r > 0.0).then_some(r as f32)
    }

    /// The normal map baked from material `material`'s height map at its
    /// height scale, with one UV unit spanning [`Scene::world_per_uv`] (1
    /// where that is unknown); `None` without a height map.
    pub fn bake_normal_map(&self, material: usize) -> Option<RgbaImage> {
        let m = self.materials.get(material)?;
        let h = m.height_map.as_ref()?;
        let heights = h.to_heights(m.height_convention);
        let per_uv = self.world_per_uv(material).unwrap_or(1.0) as f64;
        let scale = (m.height_scale.max(0.0) as f64 / per_uv).min(f32::MAX as f64) as f32;
        let scale = if scale.is_finite() { scale } else { 0.0 };
        Some(height_to_normal_map(&heights, scale, None))
    }

    /// Puts the overrides on every material (see [`TextureOverrides`]'s
    /// fields). A height map given without a normal map replaces each
    /// material's normal map with one baked from it ([`Scene::bake_normal_map`]).
    pub fn apply_overrides(&mut self, o: &TextureOverrides) {
        for i in 0..self.materials.len() {
            self.apply_overrides_to(o, i);
        }
    }

    /// [`Scene::apply_overrides`] on material `material` alone (the viewer
    /// puts a dropped image on the selected material); nothing when there
    /// is no such material.
    pub fn apply_overrides_to(&mut self, o: &TextureOverrides, material: usize) {
        let Some(m) = self.materials.get_mut(material) else {
            return;
        };
        if let Some(img) = &o.base_color {
            m.base_color_texture = Some(img.clone());
            m.base_color = m.base_color.with_x(1.0).with_y(1.0).with_z(1.0);
        }
        if let Some(img) = &o.normal_map {
            m.normal_texture = Some(img.clone());
            m.normal_scale = 1.0;
        }
        if let Some(h) = &o.height_map {
            m.height_map = Some(h.clone());
            m.height_convention = HeightConvention::Height;
        }
        if let Some(s) = o.height_scale {
            m.height_scale = s;
        }
        if o.height_map.is_some() && o.normal_map.is_none() {
            let baked = self.bake_normal_map(material);
            self.materials[material].normal_texture = baked.map(Arc::new);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::BuiltinScene;

    use crate::scene::builtin::tests::small;

    /// The wall's quad is 2 m per UV unit, and baking its height map here
    /// gives the normal map the built-in scene baked.
    #[test]
    fn bake_matches_the_built_in_wall() {
        let wall = BuiltinScene::Wall.build(&small());
        assert!((wall.world_per_uv(0).unwrap() - 2.0).abs() < 1e-5);
        let baked = wall.bake_normal_map(0).unwrap();
        assert_eq!(Some(&baked), wall.materials[0].normal_texture.as_deref());
        assert_eq!(wall.world_per_uv(1), None);
        let mut unused = wall.clone();
        unused.instances.clear();
        assert_eq!(unused.world_per_uv(0), None);
    }

    #[test]
    fn uv_scale_and_transforms_change_world_per_uv() {
        let mut wall = BuiltinScene::Wall.build(&small());
        wall.materials[0].uv_scale = 4.0;
        assert!((wall.world_per_uv(0).unwrap() - 0.5).abs() < 1e-5);
        wall.instances[0].model_to_world = glam::Mat4::from_scale(Vec3::splat(3.0));
        assert!((wall.world_per_uv(0).unwrap() - 1.5).abs() < 1e-5);
    }

    #[test]
    fn overrides_replace_every_material_and_bake_from_the_height() {
        let mut city = BuiltinScene::City.build(&small());
        let h = Arc::new(HeightMap::from_fn(16, 8, |u, _| u));
        let color = Arc::new(RgbaImage::from_pixel(4, 4, image::Rgba([9, 8, 7, 255])));
        let o = TextureOverrides {
            base_color: Some(color.clone()),
            height_map: Some(h.clone()),
            height_scale: Some(0.3),
            ..TextureOverrides::default()
        };
        assert!(!o.is_empty() && TextureOverrides::default().is_empty());
        city.apply_overrides(&o);
        for (i, m) in city.materials.iter().enumerate() {
            assert_eq!(m.base_color_texture.as_ref(), Some(&color));
            assert_eq!(m.base_color.truncate(), Vec3::ONE);
            assert_eq!(m.height_map.as_ref(), Some(&h));
            assert_eq!(m.height_scale, 0.3);
            let n = m.normal_texture.as_ref().expect("baked");
            assert_eq!(n.dimensions(), (16, 8));
            assert_eq!(Some(&**n), city.bake_normal_map(i).as_ref());
        }
        // A given normal map wins over baking.
        let mut wall = BuiltinScene::Wall.build(&small());
        let normal = Arc::new(RgbaImage::from_pixel(
            2,
            2,
            image::Rgba([128, 128, 255, 255]),
        ));
        wall.apply_overrides(&TextureOverrides {
            normal_map: Some(normal.clone()),
            height_map: Some(h),
            ..TextureOverrides::default()
        });
        assert_eq!(wall.materials[0].normal_texture.as_ref(), Some(&normal));
    }

    #[test]
    fn load_reports_files_and_bad_scales() {
        let missing = Path::new("/nonexistent/texmap-override.png");
        let e = TextureOverrides::load(Some(missing), None, None, HeightConvention::Height, None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("texmap-override.png") && e.contains("os error"),
            "{e}"
        );
        let e = TextureOverrides::load(None, None, None, HeightConvention::Height, Some(f32::NAN))
            .unwrap_err()
            .to_string();
        assert!(e.contains("height scale"), "{e}");
    }
}
