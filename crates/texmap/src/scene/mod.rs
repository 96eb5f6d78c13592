//! The scene model: meshes, materials, a camera and lights.
//!
//! A [`Scene`] is plain CPU data. The renderer uploads it once
//! ([`crate::render::GpuScene`]) and draws it with any technique.

pub mod builtin;
pub mod camera;
pub mod closed;
pub mod clusters;
pub mod curvature;
pub mod framing;
pub mod gltf_import;
pub mod light;
pub mod material;
pub mod mesh;
pub mod overrides;
pub mod poles;
pub mod procedural;
pub mod scene_file;
pub mod tangents;

pub use builtin::{BuiltinParams, BuiltinScene};
pub use camera::Camera;
pub use light::{Light, SpotCone};
pub use material::{HeightConvention, HeightMap, Material, RgbaImage};
pub use mesh::Mesh;
pub use overrides::TextureOverrides;

use glam::{Mat4, Vec3};
use std::sync::Arc;

/// A mesh placed in the world with one material.
#[derive(Clone, Debug)]
pub struct Instance {
    pub mesh: Arc<Mesh>,
    /// Index into [`Scene::materials`].
    pub material: usize,
    pub model_to_world: Mat4,
}

/// Everything the renderer draws.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    pub instances: Vec<Instance>,
    pub materials: Vec<Material>,
    /// The scene's own camera, if it has one (glTF cameras, built-in views).
    pub camera: Option<Camera>,
    pub lights: Vec<Light>,
    /// Ambient light colour, linear.
    pub ambient: Vec3,
    /// Whether `lights[0]` casts shadows (the renderer shadows the first
    /// light only). False only for scene files whose lights all say
    /// `shadows = false`; true for every other scene.
    pub shadow_light: bool,
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            name: String::new(),
            instances: Vec::new(),
            materials: Vec::new(),
            camera: None,
            lights: Vec::new(),
            ambient: Vec3::ZERO,
            shadow_light: true,
        }
    }
}

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };

    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    pub fn grow(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// Whether `p` lies in the box, faces included.
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    pub fn extent(&self) -> Vec3 {
        self.max - self.min
    }

    pub fn corners(&self) -> [Vec3; 8] {
        let (a, b) = (self.min, self.max);
        [
            Vec3::new(a.x, a.y, a.z),
            Vec3::new(b.x, a.y, a.z),
            Vec3::new(a.x, b.y, a.z),
            Vec3::new(b.x, b.y, a.z),
            Vec3::new(a.x, a.y, b.z),
            Vec3::new(b.x, a.y, b.z),
            Vec3::new(a.x, b.y, b.z),
            Vec3::new(b.x, b.y, b.z),
        ]
    }
}

impl Scene {
    /// World-space bounds of every instance.
    pub fn bounds(&self) -> Aabb {
        let mut b = Aabb::EMPTY;
        for inst in &self.instances {
            for p in &inst.mesh.positions {
                b.grow(inst.model_to_world.transform_point3(Vec3::from(*p)));
            }
        }
        b
    }

    /// World-space bounds of each instance, in instance order.
    pub fn instance_bounds(&self) -> Vec<Aabb> {
        self.instances
            .iter()
            .map(|inst| {
                let mut b = Aabb::EMPTY;
                for p in &inst.mesh.positions {
                    b.grow(inst.model_to_world.transform_point3(Vec3::from(*p)));
                }
                b
            })
            .collect()
    }

    /// Number of triangles over all instances.
    pub fn triangle_count(&self) -> usize {
        self.instances
            .iter()
            .map(|i| i.mesh.indices.len() / 3)
            .sum()
    }
}
