//! Scene files: a camera, lights, materials and objects in TOML.
//!
//! ```toml
//! name = "example"                 # optional; default: the file's stem
//! ambient = [0.08, 0.08, 0.08]     # optional linear RGB (default 0.08 grey)
//!
//! [camera]                         # optional; default: one that frames the scene
//! eye = [1.5, 1.5, 1.5]
//! target = [0.0, 0.0, 0.0]
//! fov_y_deg = 45.0                 # optional, in (0, 180); default 45
//! near = 0.05                      # optional, > 0; default from the eye's distance
//! far = 100.0                      # optional, > near; default past the whole scene
//!
//! [[light]]                        # any number; none: the renderer's default sun
//! kind = "point"                   # directional | point | spot
//! position = [2.0, 1.0, -1.1]      # point and spot
//! shadows = true
//!
//! [[material]]
//! name = "bricks"
//! base_color = "bricks_color.png"
//! normal_map = "bricks_normal.png"
//! height_map = "bricks_depth.png"
//! height_convention = "depth"
//! height_scale = 0.09
//! roughness = 0.4
//!
//! [[object]]
//! mesh = "cube"
//! size = [1.0, 1.0, 1.0]
//! translation = [0.0, 0.0, 0.0]
//! rotation_deg = [0.0, 30.0, 0.0]
//! material = "bricks"
//! ```
//!
//! Every field, with its default:
//!
//! - top level: `name`; `ambient`, 3 numbers >= 0 (0.08 each). Tables
//!   `camera`, and arrays of tables `light`, `material`, `object` (at least
//!   one object).
//! - `[camera]`: `eye` and `target` (required, distinct), `fov_y_deg` (45,
//!   the vertical field of view), `near` and `far` (default: `near` 1% of
//!   the eye's distance to the target, clamped to [0.001, 0.1]; `far` that
//!   distance plus twice the scene's diagonal, at least 100).
//! - `[[light]]`: `kind`; `color` (linear RGB >= 0, default white) and
//!   `intensity` (>= 0; `color × intensity` is the light's colour);
//!   `shadows` (default true).
//!   - `directional`: `direction`, the way the light travels (non-zero);
//!     default intensity 2.5.
//!   - `point`: `position`; `range` (> 0, default 100).
//!   - `spot`: `position`, `target` (distinct), `cone_deg` (the cone's
//!     half-angle, in (0, 90]), `inner_cone_deg` (full intensity inside it,
//!     in [0, cone_deg), default 0.8 × cone_deg), `range` (> 0, default 100).
//!
//!   The default intensity of a point or spot light is 2.5 times the square
//!   of its distance to the centre of the scene's bounds: the default sun's
//!   irradiance there. The renderer shadows the first light only: the first
//!   light with `shadows = true` is moved to the front, and
//!   [`Scene::shadow_light`] is false only when every light says
//!   `shadows = false`.
//! - `[[material]]`: `name` (required, unique). `color`, linear RGB or RGBA
//!   in [0, 1] (glTF's `baseColorFactor`, multiplied with the colour map;
//!   default white). Image files, relative to the scene file's folder and
//!   loaded by [`crate::image_io`]: `base_color` (sRGB), `normal_map`
//!   (tangent space, glTF convention: green = up in the image), `height_map`.
//!   `height_convention`: `height` (white is high, the default) or `depth`
//!   (white is deep), only with `height_map`. `height_scale`: world height of
//!   white (>= 0, default 0.05). `normal_scale` (default 1). `roughness` and
//!   `metallic` in [0, 1] give Blinn-Phong `shininess` and `specular` as
//!   glTF materials do ([`super::gltf_import::blinn_phong_from_pbr`]:
//!   `shininess = 2 / roughness⁴ − 2` clamped to [2, 512], `specular = 0.04
//!   + 0.96 × metallic`); without either the material keeps
//!   [`Material::default`]'s 32 and 0.3. `uv_scale` (> 0, default 1) repeats
//!   every texture. `double_sided` (default false).
//!   `procedural` generates textures in code ([`super::procedural`]), at
//!   `texture_size` texels a side (4 to 2048, default 512): `bricks` (the
//!   `wall` scene's colour and height maps), `shapes` (the `shapes` scene's
//!   height field on a checker), `checker` (colour only) or `tiles` (grey
//!   tiles, colour only). Files given beside it replace the generated map of
//!   the same kind. A material with a height map and no normal map gets one
//!   baked from the height map with the built-in scenes' scale
//!   ([`Scene::bake_normal_map`]), so `normal` and `pom` agree.
//! - `[[object]]`: `mesh` (required): `cube`, `plane` (horizontal, facing
//!   +Y), `sphere`, or a `.gltf`/`.glb` path relative to the scene file.
//!   `size`: cube `[x, y, z]` (default 1 each), plane `[x, z]` (default 1
//!   each), sphere `[radius]` (default 0.5); not for glTF meshes. Every
//!   primitive maps each face to UVs 0..1, with MikkTSpace tangents.
//!   `translation` (default 0), `rotation_deg` (degrees about the world X,
//!   then Y, then Z axes: R = Rz·Ry·Rx; default 0) and `scale` (`[s]` or
//!   `[x, y, z]`, > 0, default 1) place it. `material`: a `[[material]]`'s
//!   name; a primitive without one gets [`Material::default`], a glTF mesh
//!   without one keeps its own materials (its cameras and lights are not
//!   used).
//!
//! Lengths, positions and sizes must be finite and at most 1e6 in magnitude.
//! Every error is one line naming the file, the entry (`light 2`, counted
//! from 1 in file order) and the field; unknown fields are errors, and TOML
//! syntax errors carry the line and column.

use super::procedural;
use super::{
    Camera, HeightConvention, HeightMap, Instance, Light, Material, Mesh, RgbaImage, Scene,
};
use crate::{Error, Result};
use glam::{Mat4, Vec3, Vec4};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Largest magnitude accepted for positions, sizes and scales.
pub const MAX_COORD: f32 = 1e6;
/// Largest world coordinate a placed glTF mesh may reach (primitives stay
/// within `MAX_COORD`² by construction).
const MAX_WORLD: f32 = 1e15;
/// Side limits of procedural textures.
pub const PROCEDURAL_SIZES: std::ops::RangeInclusive<u32> = 4..=2048;
/// The `procedural` texture names.
pub const PROCEDURAL_NAMES: [&str; 4] = ["bricks", "shapes", "checker", "tiles"];

/// Default ambient grey, intensity of directional lights and range of point
/// and spot lights.
pub const DEFAULT_AMBIENT: f32 = 0.08;
pub const DEFAULT_SUN: f32 = super::light::DEFAULT_SUN_INTENSITY;
pub const DEFAULT_RANGE: f32 = 100.0;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    name: Option<String>,
    ambient: Option<Vec<f64>>,
    camera: Option<RawCamera>,
    #[serde(default)]
    light: Vec<RawLight>,
    #[serde(default)]
    material: Vec<RawMaterial>,
    #[serde(default)]
    object: Vec<RawObject>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCamera {
    eye: Vec<f64>,
    target: Vec<f64>,
    fov_y_deg: Option<f64>,
    near: Option<f64>,
    far: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLight {
    kind: String,
    direction: Option<Vec<f64>>,
    position: Option<Vec<f64>>,
    target: Option<Vec<f64>>,
    cone_deg: Option<f64>,
    inner_cone_deg: Option<f64>,
    range: Option<f64>,
    color: Option<Vec<f64>>,
    intensity: Option<f64>,
    shadows: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMaterial {
    name: String,
    color: Option<Vec<f64>>,
    base_color: Option<PathBuf>,
    normal_map: Option<PathBuf>,
    height_map: Option<PathBuf>,
    height_convention: Option<String>,
    height_scale: Option<f64>,
    normal_scale: Option<f64>,
    roughness: Option<f64>,
    metallic: Option<f64>,
    uv_scale: Option<f64>,
    double_sided: Option<bool>,
    procedural: Option<String>,
    texture_size: Option<i64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObject {
    mesh: String,
    size: Option<Vec<f64>>,
    translation: Option<Vec<f64>>,
    rotation_deg: Option<Vec<f64>>,
    scale: Option<Vec<f64>>,
    material: Option<String>,
}

/// Loads a scene file. See the module documentation for the format.
pub fn load(path: &Path) -> Result<Scene> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let text = std::str::from_utf8(&bytes)
        .map_err(|e| Error::scene_file(path, format!("not UTF-8 text: {e}")))?;
    let raw: RawScene =
        toml::from_str(text).map_err(|e| Error::scene_file(path, toml_error(text, &e)))?;
    Loader {
        path,
        base: path.parent().unwrap_or(Path::new("")),
        images: HashMap::new(),
        heights: HashMap::new(),
    }
    .build(raw)
}

/// A TOML error on one line: "line L, column C: message".
fn toml_error(text: &str, e: &toml::de::Error) -> String {
    let msg = one_line(e.message());
    match e.span() {
        Some(span) => {
            let at = span.start.min(text.len());
            let at = (0..=at)
                .rev()
                .find(|&i| text.is_char_boundary(i))
                .unwrap_or(0);
            let before = &text[..at];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: {msg}")
        }
        None => msg,
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A number as the error messages print it.
fn num(v: f64) -> String {
    format!("{}", v as f32)
}

fn list(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|&x| num(x)).collect();
    format!("[{}]", parts.join(", "))
}

/// What an entry is called in messages: "camera", "light 2", …
type At<'a> = &'a str;

struct Loader<'a> {
    path: &'a Path,
    base: &'a Path,
    images: HashMap<PathBuf, Arc<RgbaImage>>,
    heights: HashMap<(PathBuf, bool), Arc<HeightMap>>,
}

impl Loader<'_> {
    fn err(&self, at: At, reason: impl std::fmt::Display) -> Error {
        Error::scene_file(self.path, one_line(&format!("{at}: {reason}")))
    }

    /// A finite number.
    fn finite(&self, at: At, field: &str, v: f64) -> Result<f32> {
        if v.is_finite() && v.abs() <= MAX_COORD as f64 {
            Ok(v as f32)
        } else {
            Err(self.err(
                at,
                format!(
                    "{field} {} must be a finite number of magnitude at most 1e6",
                    num(v)
                ),
            ))
        }
    }

    /// A finite number in `lo..=hi` (or `lo < v` when `open_low`).
    fn ranged(&self, at: At, field: &str, v: f64, lo: f64, hi: f64, open_low: bool) -> Result<f32> {
        let ok = v.is_finite() && (if open_low { v > lo } else { v >= lo }) && v <= hi;
        if ok {
            return Ok(v as f32);
        }
        let range = match (open_low, hi) {
            (true, h) if h >= MAX_COORD as f64 => format!("> {}", num(lo)),
            (false, h) if h >= MAX_COORD as f64 => format!(">= {}", num(lo)),
            (true, _) => format!("in ({}, {}]", num(lo), num(hi)),
            (false, _) => format!("in [{}, {}]", num(lo), num(hi)),
        };
        let limit = if hi >= MAX_COORD as f64 {
            " and at most 1e6"
        } else {
            ""
        };
        Err(self.err(at, format!("{field} {} must be {range}{limit}", num(v))))
    }

    /// `n` finite numbers.
    fn numbers(&self, at: At, field: &str, v: &[f64], n: usize) -> Result<Vec<f32>> {
        if v.len() != n {
            return Err(self.err(at, format!("{field} has {} numbers, not {n}", v.len())));
        }
        if v.iter()
            .any(|x| !x.is_finite() || x.abs() > MAX_COORD as f64)
        {
            return Err(self.err(
                at,
                format!(
                    "{field} {} must hold finite numbers of magnitude at most 1e6",
                    list(v)
                ),
            ));
        }
        Ok(v.iter().map(|&x| x as f32).collect())
    }

    fn vec3(&self, at: At, field: &str, v: &[f64]) -> Result<Vec3> {
        Ok(Vec3::from_slice(&self.numbers(at, field, v, 3)?))
    }

    /// Numbers that must all be > 0 (sizes, scales).
    fn positive(&self, at: At, field: &str, v: &[f64], n: usize) -> Result<Vec<f32>> {
        let out = self.numbers(at, field, v, n)?;
        if out.iter().any(|&x| x <= 0.0) {
            return Err(self.err(at, format!("{field} {} must be > 0", list(v))));
        }
        Ok(out)
    }

    /// A linear colour: 3 numbers >= 0 (at most `max`).
    fn color(&self, at: At, field: &str, v: &[f64], max: f64) -> Result<Vec3> {
        let c = self.vec3(at, field, v)?;
        if c.min_element() < 0.0 || c.max_element() as f64 > max {
            let range = if max < MAX_COORD as f64 {
                format!("in [0, {}]", num(max))
            } else {
                ">= 0".to_string()
            };
            return Err(self.err(at, format!("{field} {} must be {range}", list(v))));
        }
        Ok(c)
    }

    fn require<'v, T>(&self, at: At, field: &str, kind: &str, v: &'v Option<T>) -> Result<&'v T> {
        v.as_ref()
            .ok_or_else(|| self.err(at, format!("a {kind} needs {field}")))
    }

    fn refuse<T>(&self, at: At, field: &str, kind: &str, v: &Option<T>) -> Result<()> {
        match v {
            Some(_) => Err(self.err(at, format!("{field} does not apply to a {kind}"))),
            None => Ok(()),
        }
    }

    fn file(&self, p: &Path) -> PathBuf {
        self.base.join(p)
    }

    fn rgba(&mut self, at: At, field: &str, p: &Path) -> Result<Arc<RgbaImage>> {
        let path = self.file(p);
        if let Some(img) = self.images.get(&path) {
            return Ok(img.clone());
        }
        let img =
            crate::image_io::load_rgba(&path).map_err(|e| self.err(at, format!("{field}: {e}")))?;
        let img = Arc::new(crate::image_io::fit_to_max(
            img,
            super::gltf_import::MAX_TEXTURE_SIZE,
        ));
        self.images.insert(path, img.clone());
        Ok(img)
    }

    fn height(&mut self, at: At, p: &Path, convention: HeightConvention) -> Result<Arc<HeightMap>> {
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

    fn build(mut self, raw: RawScene) -> Result<Scene> {
        let ambient = match &raw.ambient {
            Some(v) => self.color("ambient", "ambient", v, MAX_COORD as f64)?,
            None => Vec3::splat(DEFAULT_AMBIENT),
        };
        // Materials first: objects refer to them by name.
        let (mut materials, by_name) = self.materials(&raw)?;
        if raw.object.is_empty() {
            return Err(Error::scene_file(
                self.path,
                "no [[object]]: a scene needs at least one object",
            ));
        }
        let instances = self.objects(&raw, &by_name, &mut materials)?;
        let mut scene = Scene {
            name: raw.name.clone().unwrap_or_else(|| {
                self.path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default()
            }),
            instances,
            materials,
            camera: None,
            lights: Vec::new(),
            ambient,
            shadow_light: true,
        };
        let bounds = scene.bounds();
        if let Some(c) = &raw.camera {
            scene.camera = Some(self.camera(c, &bounds)?);
        }
        self.lights(&raw, &mut scene)?;
        for i in 0..scene.materials.len() {
            if scene.materials[i].normal_texture.is_none()
                && scene.materials[i].height_map.is_some()
            {
                let n = scene.bake_normal_map(i).map(Arc::new);
                scene.materials[i].normal_texture = n;
            }
        }
        Ok(scene)
    }

    /// Every `[[material]]`, and each one's index by name.
    fn materials(&mut self, raw: &RawScene) -> Result<(Vec<Material>, HashMap<String, usize>)> {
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

    /// Every `[[object]]`'s instances; glTF objects without a material bring
    /// their own, and primitives without one share a default material.
    fn objects(
        &mut self,
        raw: &RawScene,
        by_name: &HashMap<String, usize>,
        materials: &mut Vec<Material>,
    ) -> Result<Vec<Instance>> {
        let mut instances = Vec::new();
        let mut default_material = None;
        let mut meshes: HashMap<(u8, [u32; 3]), Arc<Mesh>> = HashMap::new();
        let mut gltf: HashMap<PathBuf, Arc<Scene>> = HashMap::new();
        for (i, o) in raw.object.iter().enumerate() {
            let at = format!("object {}", i + 1);
            let material =
                match &o.material {
                    Some(name) => Some(*by_name.get(name).ok_or_else(|| {
                        self.err(&at, format!("material '{name}' is not defined"))
                    })?),
                    None => None,
                };
            let transform = self.transform(&at, o)?;
            let Some(kind) = primitive_kind(&o.mesh) else {
                self.gltf_object(
                    &at,
                    o,
                    transform,
                    material,
                    &mut gltf,
                    materials,
                    &mut instances,
                )?;
                continue;
            };
            let mesh = self.primitive(&at, kind, o.size.as_deref(), &mut meshes)?;
            let material = material.unwrap_or_else(|| {
                *default_material.get_or_insert_with(|| {
                    materials.push(Material {
                        name: "default".into(),
                        ..Material::default()
                    });
                    materials.len() - 1
                })
            });
            instances.push(Instance {
                mesh,
                material,
                model_to_world: transform,
            });
        }
        Ok(instances)
    }

    /// A glTF object's instances, placed with the object's transform.
    #[allow(clippy::too_many_arguments)]
    fn gltf_object(
        &mut self,
        at: &str,
        o: &RawObject,
        transform: Mat4,
        material: Option<usize>,
        gltf: &mut HashMap<PathBuf, Arc<Scene>>,
        materials: &mut Vec<Material>,
        instances: &mut Vec<Instance>,
    ) -> Result<()> {
        let ext = Path::new(&o.mesh)
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        if !matches!(ext.as_deref(), Some("gltf" | "glb")) {
            return Err(self.err(
                at,
                format!(
                    "mesh '{}' is not cube, plane, sphere nor a .gltf/.glb file",
                    o.mesh
                ),
            ));
        }
        if o.size.is_some() {
            return Err(self.err(
                at,
                "size applies to cube, plane and sphere; use scale for a glTF mesh",
            ));
        }
        let file = self.file(Path::new(&o.mesh));
        let imported = match gltf.get(&file) {
            Some(s) => s.clone(),
            None => {
                let s = Arc::new(
                    super::gltf_import::load(&file)
                        .map_err(|e| self.err(at, format!("mesh: {e}")))?,
                );
                gltf.insert(file, s.clone());
                s
            }
        };
        let offset = materials.len();
        if material.is_none() {
            materials.extend(imported.materials.iter().cloned());
        }
        for inst in &imported.instances {
            let model_to_world = transform * inst.model_to_world;
            let reach = inst.mesh.positions.iter().all(|p| {
                model_to_world
                    .transform_point3(Vec3::from(*p))
                    .abs()
                    .max_element()
                    <= MAX_WORLD
            });
            if !(model_to_world.is_finite() && reach) {
                return Err(self.err(
                    at,
                    format!("placed, the glTF mesh reaches past {MAX_WORLD:e} from the origin"),
                ));
            }
            instances.push(Instance {
                mesh: inst.mesh.clone(),
                material: material.unwrap_or(offset + inst.material),
                model_to_world,
            });
        }
        Ok(())
    }

    /// Every `[[light]]`, the first that casts shadows moved first (the
    /// renderer shadows the first light).
    fn lights(&mut self, raw: &RawScene, scene: &mut Scene) -> Result<()> {
        let bounds = scene.bounds();
        let centre = if bounds.is_empty() {
            Vec3::ZERO
        } else {
            bounds.center()
        };
        let mut lights = Vec::with_capacity(raw.light.len());
        for (i, l) in raw.light.iter().enumerate() {
            let at = format!("light {}", i + 1);
            lights.push((self.light(&at, l, centre)?, l.shadows.unwrap_or(true)));
        }
        if lights.len() > 4 {
            log::warn!(
                "{}: {} lights; the renderer draws the first 4",
                self.path.display(),
                lights.len()
            );
        }
        if let Some(first) = lights.iter().position(|(_, shadows)| *shadows) {
            let l = lights.remove(first);
            lights.insert(0, l);
        } else if !lights.is_empty() {
            scene.shadow_light = false;
        }
        scene.lights = lights.into_iter().map(|(l, _)| l).collect();
        Ok(())
    }

    fn transform(&self, at: At, o: &RawObject) -> Result<Mat4> {
        let t = match &o.translation {
            Some(v) => self.vec3(at, "translation", v)?,
            None => Vec3::ZERO,
        };
        let r = match &o.rotation_deg {
            Some(v) => self.vec3(at, "rotation_deg", v)?,
            None => Vec3::ZERO,
        };
        let s = match o.scale.as_deref() {
            Some(v) if v.len() == 1 => Vec3::splat(self.positive(at, "scale", v, 1)?[0]),
            Some(v) => Vec3::from_slice(&self.positive(at, "scale", v, 3)?),
            None => Vec3::ONE,
        };
        let r = Vec3::new(r.x.to_radians(), r.y.to_radians(), r.z.to_radians());
        Ok(Mat4::from_translation(t)
            * Mat4::from_rotation_z(r.z)
            * Mat4::from_rotation_y(r.y)
            * Mat4::from_rotation_x(r.x)
            * Mat4::from_scale(s))
    }

    fn primitive(
        &self,
        at: At,
        kind: u8,
        size: Option<&[f64]>,
        cache: &mut HashMap<(u8, [u32; 3]), Arc<Mesh>>,
    ) -> Result<Arc<Mesh>> {
        let (n, default, what) = match kind {
            CUBE => (3, [1.0, 1.0, 1.0], "a cube's [x, y, z]"),
            PLANE => (2, [1.0, 1.0, 0.0], "a plane's [x, z]"),
            _ => (1, [0.5, 0.0, 0.0], "a sphere's [radius]"),
        };
        let mut s = default;
        if let Some(v) = size {
            if v.len() != n {
                return Err(self.err(at, format!("size has {} numbers; it is {what}", v.len())));
            }
            let got = self.positive(at, "size", v, n)?;
            s[..n].copy_from_slice(&got);
        }
        let key = (kind, s.map(f32::to_bits));
        if let Some(m) = cache.get(&key) {
            return Ok(m.clone());
        }
        let mut mesh = match kind {
            CUBE => procedural::box_mesh(Vec3::from_array(s)),
            PLANE => {
                let mut m = Mesh::default();
                // The +Z quad turned to face +Y, its top edge towards -Z.
                procedural::append_transformed(
                    &mut m,
                    &procedural::quad(s[0], s[1], 1.0),
                    Mat4::from_cols(Vec4::X, Vec4::NEG_Z, Vec4::Y, Vec4::W),
                );
                m
            }
            _ => procedural::uv_sphere(s[0], procedural::SPHERE_SEGMENTS, procedural::SPHERE_RINGS),
        };
        mesh.tangents.clear();
        mesh.ensure_tangents();
        let mesh = Arc::new(mesh);
        cache.insert(key, mesh.clone());
        Ok(mesh)
    }

    fn camera(&self, c: &RawCamera, bounds: &super::Aabb) -> Result<Camera> {
        let at = "camera";
        let eye = self.vec3(at, "eye", &c.eye)?;
        let target = self.vec3(at, "target", &c.target)?;
        let dist = (target - eye).length();
        if dist < 1e-6 {
            return Err(self.err(at, "eye and target must differ"));
        }
        let fov = match c.fov_y_deg {
            Some(v) => {
                let f = self.ranged(at, "fov_y_deg", v, 0.0, 180.0, true)?;
                if f >= 180.0 {
                    return Err(self.err(at, format!("fov_y_deg {} must be in (0, 180)", num(v))));
                }
                f
            }
            None => 45.0,
        };
        let near = match c.near {
            Some(v) => self.ranged(at, "near", v, 0.0, MAX_COORD as f64, true)?,
            None => (dist * 0.01).clamp(1e-3, 0.1),
        };
        let far = match c.far {
            Some(v) => {
                let f = self.ranged(at, "far", v, 0.0, MAX_COORD as f64, true)?;
                if f <= near {
                    return Err(self.err(
                        at,
                        format!("far {} must be greater than near {}", num(v), near),
                    ));
                }
                f
            }
            None => {
                let diag = if bounds.is_empty() {
                    0.0
                } else {
                    bounds.extent().length()
                };
                (dist + 2.0 * diag).max(100.0).max(near * 10.0)
            }
        };
        Ok(Camera::look_at(eye, target)
            .with_fov_deg(fov)
            .with_depth_range(near, far))
    }

    fn light(&self, at: At, l: &RawLight, centre: Vec3) -> Result<Light> {
        let color = match &l.color {
            Some(v) => self.color(at, "color", v, MAX_COORD as f64)?,
            None => Vec3::ONE,
        };
        let intensity = l
            .intensity
            .map(|v| self.ranged(at, "intensity", v, 0.0, MAX_COORD as f64, false))
            .transpose()?;
        let range = |kind: &str| -> Result<f32> {
            let _ = kind;
            match l.range {
                Some(v) => self.ranged(at, "range", v, 0.0, MAX_COORD as f64, true),
                None => Ok(DEFAULT_RANGE),
            }
        };
        // The default sun's irradiance at the scene's centre.
        let punctual =
            |p: Vec3| intensity.unwrap_or(DEFAULT_SUN * (p - centre).length_squared().max(1e-2));
        match l.kind.as_str() {
            "directional" => {
                let kind = "directional light";
                for (f, v) in [("position", &l.position), ("target", &l.target)] {
                    self.refuse(at, f, kind, v)?;
                }
                self.refuse(at, "cone_deg", kind, &l.cone_deg)?;
                self.refuse(at, "inner_cone_deg", kind, &l.inner_cone_deg)?;
                self.refuse(at, "range", kind, &l.range)?;
                let d = self.vec3(
                    at,
                    "direction",
                    self.require(at, "direction", kind, &l.direction)?,
                )?;
                if d.length_squared() < 1e-12 {
                    return Err(self.err(at, "direction must not be zero"));
                }
                Ok(Light::Directional {
                    direction: d.normalize(),
                    color: color * intensity.unwrap_or(DEFAULT_SUN),
                })
            }
            "point" => {
                let kind = "point light";
                self.refuse(at, "direction", kind, &l.direction)?;
                self.refuse(at, "target", kind, &l.target)?;
                self.refuse(at, "cone_deg", kind, &l.cone_deg)?;
                self.refuse(at, "inner_cone_deg", kind, &l.inner_cone_deg)?;
                let position = self.vec3(
                    at,
                    "position",
                    self.require(at, "position", kind, &l.position)?,
                )?;
                Ok(Light::Point {
                    position,
                    color: color * punctual(position),
                    range: range(kind)?,
                })
            }
            "spot" => {
                let kind = "spot light";
                self.refuse(at, "direction", kind, &l.direction)?;
                let position = self.vec3(
                    at,
                    "position",
                    self.require(at, "position", kind, &l.position)?,
                )?;
                let target =
                    self.vec3(at, "target", self.require(at, "target", kind, &l.target)?)?;
                if (target - position).length_squared() < 1e-12 {
                    return Err(self.err(at, "position and target must differ"));
                }
                let cone = *self.require(at, "cone_deg", kind, &l.cone_deg)?;
                let outer = self.ranged(at, "cone_deg", cone, 0.0, 90.0, true)?;
                let inner = match l.inner_cone_deg {
                    Some(v) => {
                        let i = self.ranged(at, "inner_cone_deg", v, 0.0, 90.0, false)?;
                        if i >= outer {
                            return Err(self.err(
                                at,
                                format!(
                                    "inner_cone_deg {} must be less than cone_deg {}",
                                    num(v),
                                    outer
                                ),
                            ));
                        }
                        i
                    }
                    None => outer * 0.8,
                };
                Ok(Light::Spot {
                    position,
                    direction: (target - position).normalize(),
                    color: color * punctual(position),
                    range: range(kind)?,
                    inner_angle: inner.to_radians(),
                    outer_angle: outer.to_radians(),
                })
            }
            other => Err(self.err(
                at,
                format!("kind '{other}' is not directional, point or spot"),
            )),
        }
    }

    fn material(&mut self, at: At, m: &RawMaterial) -> Result<Material> {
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
            (mat.shininess, mat.specular) = super::gltf_import::blinn_phong_from_pbr(r, k);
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

const CUBE: u8 = 0;
const PLANE: u8 = 1;
const SPHERE: u8 = 2;

fn primitive_kind(mesh: &str) -> Option<u8> {
    match mesh {
        "cube" => Some(CUBE),
        "plane" => Some(PLANE),
        "sphere" => Some(SPHERE),
        _ => None,
    }
}
