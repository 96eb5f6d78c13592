//! The scene file's `[[object]]` entries: built-in primitives and glTF meshes,
//! placed by their transforms.

use super::limits::*;
use super::loader::{At, Loader};
use super::raw::{RawObject, RawScene};
use crate::scene::procedural;
use crate::scene::{Instance, Material, Mesh, Scene};
use crate::Result;
use glam::{Mat4, Vec3, Vec4};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

impl Loader<'_> {
    /// Every `[[object]]`'s instances; glTF objects without a material bring
    /// their own, and primitives without one share a default material.
    pub(super) fn objects(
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
    pub(super) fn gltf_object(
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
                    crate::scene::gltf_import::load(&file)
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

    pub(super) fn transform(&self, at: At, o: &RawObject) -> Result<Mat4> {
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

    pub(super) fn primitive(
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
}

pub(super) const CUBE: u8 = 0;

pub(super) const PLANE: u8 = 1;

pub(super) const SPHERE: u8 = 2;

pub(super) fn primitive_kind(mesh: &str) -> Option<u8> {
    match mesh {
        "cube" => Some(CUBE),
        "plane" => Some(PLANE),
        "sphere" => Some(SPHERE),
        _ => None,
    }
}
