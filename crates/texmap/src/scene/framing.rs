//! The view a scene without a camera opens with.
//!
//! A scene from outside (a glTF without a camera, a scene file without
//! `[camera]`) is framed from an elevated three-quarter view of its content
//! ([`Scene::content_bounds`]): the box between the 5th and 95th percentile
//! of its vertex positions on each axis, grown to the whole of every mesh
//! that is no bigger than that box and stands in it. A percentile box ignores
//! the few vertices of an outlier, such as a 2 km ground plane under a town a
//! hundred metres across, that a bounding box would fit instead, leaving the
//! content a line across the image; growing it to whole meshes keeps the
//! corners of a terrain that is all content.

use super::{Aabb, Camera, Scene};
use glam::Vec3;

/// The share of vertex positions left out on each side of each axis.
pub const BULK_PERCENTILE: f32 = 0.05;
/// Elevation of the framing view above the horizon, degrees.
pub const FRAMING_ELEVATION_DEG: f32 = 30.0;
/// Azimuth of the framing eye around the bulk, degrees from +Z toward +X
/// (glTF models face +Z, so this sees their front and right side).
pub const FRAMING_AZIMUTH_DEG: f32 = 45.0;
/// Room left around the content, as a share of the half field of view.
const MARGIN: f32 = 0.05;
/// Most vertex positions the percentiles are taken over (evenly strided).
const MAX_SAMPLES: usize = 1 << 18;

impl Scene {
    /// The box between the [`BULK_PERCENTILE`] and 1 − [`BULK_PERCENTILE`]
    /// quantiles of the world-space vertex positions, per axis (nearest
    /// rank); empty for a scene without vertices.
    pub fn bulk_bounds(&self) -> Aabb {
        let points = self.sampled_positions(MAX_SAMPLES);
        if points.is_empty() {
            return Aabb::EMPTY;
        }
        let axis = |a: usize| {
            let mut v: Vec<f32> = points.iter().map(|p| p[a]).collect();
            v.sort_unstable_by(f32::total_cmp);
            let last = (v.len() - 1) as f32;
            let lo = v[(BULK_PERCENTILE * last).floor() as usize];
            let hi = v[((1.0 - BULK_PERCENTILE) * last).ceil() as usize];
            (lo, hi)
        };
        let (x, y, z) = (axis(0), axis(1), axis(2));
        Aabb {
            min: Vec3::new(x.0, y.0, z.0),
            max: Vec3::new(x.1, y.1, z.1),
        }
    }

    /// [`Scene::bulk_bounds`] grown to the bounds of every instance whose
    /// diagonal is at most twice the bulk's and whose centre lies in the
    /// bulk box grown by half its size on every side.
    pub fn content_bounds(&self) -> Aabb {
        let bulk = self.bulk_bounds();
        if bulk.is_empty() {
            return bulk;
        }
        let size = bulk.extent();
        let near_bulk = Aabb {
            min: bulk.min - size * 0.5,
            max: bulk.max + size * 0.5,
        };
        let mut content = bulk;
        for b in self.instance_bounds() {
            if !b.is_empty()
                && b.extent().length() <= 2.0 * size.length()
                && near_bulk.contains(b.center())
            {
                content.grow(b.min);
                content.grow(b.max);
            }
        }
        content
    }

    /// A camera at `eye` looking at `target`, with the opening camera's
    /// field of view and a depth range that holds the whole scene from
    /// there (what `--camera EYE:TARGET` gives).
    pub fn camera_at(&self, eye: Vec3, target: Vec3, aspect: f32) -> Camera {
        let base = self.opening_camera(aspect);
        let dist = (target - eye).length();
        let b = self.bounds();
        let far = if b.is_empty() {
            base.far
        } else {
            (dist + b.extent().length() * 2.0).max(base.far)
        };
        Camera {
            fov_y: base.fov_y,
            ..Camera::look_at(eye, target)
        }
        .with_depth_range(base.near.min(dist * 0.05).max(1e-3), far)
    }

    /// The view the scene opens with: its own camera (a glTF's first, a
    /// scene file's `[camera]`, a built-in scene's view), else
    /// [`Scene::framing_camera`].
    pub fn opening_camera(&self, aspect: f32) -> Camera {
        self.camera.unwrap_or_else(|| self.framing_camera(aspect))
    }

    /// A camera that frames [`Scene::content_bounds`] from
    /// [`FRAMING_ELEVATION_DEG`] up and [`FRAMING_AZIMUTH_DEG`] round: its
    /// target centres the image of the vertices in that box, its distance
    /// is the least that keeps them all in view with a margin, and its depth
    /// range reaches the whole scene. Used when the scene has no camera and
    /// the user gives none.
    pub fn framing_camera(&self, aspect: f32) -> Camera {
        let content = self.content_bounds();
        if content.is_empty() {
            return Camera::default();
        }
        let points: Vec<Vec3> = self
            .sampled_positions(MAX_FIT_POINTS)
            .into_iter()
            .filter(|&p| content.contains(p))
            .collect();
        let view = ViewFit::new(aspect);
        let mut target = content.center();
        let mut dist = view.distance(&points, target);
        for _ in 0..3 {
            target += view.off_centre(&points, target, dist);
            dist = view.distance(&points, target);
        }
        let eye = target + view.to_eye * dist;
        let depth = |p: Vec3| (p - eye).dot(view.forward);
        let nearest = points
            .iter()
            .map(|&p| depth(p))
            .fold(f32::INFINITY, f32::min);
        let radius = content.extent().length() * 0.5;
        let farthest = self
            .bounds()
            .corners()
            .iter()
            .map(|&p| depth(p))
            .fold(0.0, f32::max);
        let far = farthest.max(dist + radius).max(1e-3) * 1.01;
        Camera::look_at(eye, target).with_depth_range((nearest * 0.5).max(far * 1e-5), far)
    }

    /// World-space vertex positions, at most about `max` of them (evenly
    /// strided), the non-finite left out.
    fn sampled_positions(&self, max: usize) -> Vec<Vec3> {
        let total: usize = self.instances.iter().map(|i| i.mesh.positions.len()).sum();
        let stride = total.div_ceil(max.max(1)).max(1);
        let mut points = Vec::with_capacity(total / stride + 1);
        let mut k = 0usize;
        for inst in &self.instances {
            for p in &inst.mesh.positions {
                if k.is_multiple_of(stride) {
                    let w = inst.model_to_world.transform_point3(Vec3::from(*p));
                    if w.is_finite() {
                        points.push(w);
                    }
                }
                k += 1;
            }
        }
        points
    }
}

/// Most vertex positions the framing distance is fitted to.
const MAX_FIT_POINTS: usize = 1 << 16;

/// The framing view's axes and the slopes of its field of view, less the
/// margin.
struct ViewFit {
    to_eye: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    tan: glam::Vec2,
}

impl ViewFit {
    fn new(aspect: f32) -> Self {
        let (el, az) = (
            FRAMING_ELEVATION_DEG.to_radians(),
            FRAMING_AZIMUTH_DEG.to_radians(),
        );
        let to_eye = Vec3::new(el.cos() * az.sin(), el.sin(), el.cos() * az.cos());
        let probe = Camera::look_at(to_eye, Vec3::ZERO);
        let view_to_world = probe.world_to_view().inverse();
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let tan_y = (probe.fov_y * 0.5).tan() * (1.0 - MARGIN);
        ViewFit {
            to_eye,
            forward: probe.forward(),
            right: view_to_world.transform_vector3(Vec3::X),
            up: view_to_world.transform_vector3(Vec3::Y),
            tan: glam::Vec2::new(tan_y * aspect, tan_y),
        }
    }

    /// The least eye distance from `target` that keeps every point in view:
    /// each offset o needs |o·right| ≤ tan_x·(d + o·forward), and so for up.
    fn distance(&self, points: &[Vec3], target: Vec3) -> f32 {
        points
            .iter()
            .map(|&p| {
                let o = p - target;
                let along = o.dot(self.forward);
                (o.dot(self.right).abs() / self.tan.x - along)
                    .max(o.dot(self.up).abs() / self.tan.y - along)
            })
            .fold(1e-3, f32::max)
    }

    /// How far to move the target across the view so that the points'
    /// image is centred, seen from `dist`.
    fn off_centre(&self, points: &[Vec3], target: Vec3, dist: f32) -> Vec3 {
        let (mut lo, mut hi) = (glam::Vec2::INFINITY, glam::Vec2::NEG_INFINITY);
        for &p in points {
            let o = p - target;
            let depth = (dist + o.dot(self.forward)).max(1e-6);
            let slope = glam::Vec2::new(o.dot(self.right), o.dot(self.up)) / depth;
            lo = lo.min(slope);
            hi = hi.max(slope);
        }
        let mid = (lo + hi) * 0.5 * dist;
        self.right * mid.x + self.up * mid.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{BuiltinParams, BuiltinScene, Instance, Mesh};
    use glam::Mat4;
    use std::sync::Arc;

    fn quad(half: f32, y: f32) -> Mesh {
        let positions = vec![
            [-half, y, -half],
            [half, y, -half],
            [half, y, half],
            [-half, y, half],
        ];
        Mesh {
            normals: vec![[0.0, 1.0, 0.0]; 4],
            uvs: vec![[0.0, 0.0]; 4],
            tangents: vec![[1.0, 0.0, 0.0, 1.0]; 4],
            curvatures: Vec::new(),
            indices: vec![0, 2, 1, 0, 3, 2],
            positions,
        }
    }

    fn grid(n: usize, half: f32) -> Mesh {
        let mut m = quad(half, 0.0);
        m.positions.clear();
        for i in 0..n * n {
            let (x, z) = ((i % n) as f32, (i / n) as f32);
            let s = 2.0 * half / (n - 1) as f32;
            m.positions
                .push([-half + x * s, (x * z).sin(), -half + z * s]);
        }
        m
    }

    fn scene_of(meshes: Vec<Mesh>) -> Scene {
        Scene {
            instances: meshes
                .into_iter()
                .map(|m| Instance {
                    mesh: Arc::new(m),
                    material: 0,
                    model_to_world: Mat4::IDENTITY,
                })
                .collect(),
            ..Scene::default()
        }
    }

    /// The share of the scene's vertices in `b` that project inside the
    /// image.
    fn in_view(scene: &Scene, camera: &Camera, aspect: f32, b: Aabb) -> f32 {
        let clip = camera.world_to_clip(aspect);
        let points: Vec<Vec3> = scene
            .sampled_positions(usize::MAX)
            .into_iter()
            .filter(|&p| b.contains(p))
            .collect();
        let inside = points
            .iter()
            .filter(|&&p| {
                let c = clip * p.extend(1.0);
                let n = c.truncate() / c.w;
                c.w > 0.0 && n.x.abs() <= 1.0 && n.y.abs() <= 1.0 && (0.0..=1.0).contains(&n.z)
            })
            .count();
        inside as f32 / points.len() as f32
    }

    #[test]
    fn an_outlier_ground_plane_does_not_set_the_frame() {
        // A town-sized grid on a plane a hundred times wider.
        let scene = scene_of(vec![grid(40, 50.0), quad(1000.0, -0.5)]);
        let bulk = scene.bulk_bounds();
        assert!(
            bulk.extent().x < 110.0 && bulk.extent().x > 80.0,
            "{bulk:?}"
        );
        // The grid is content, whole; the plane is not.
        let content = scene.content_bounds();
        assert_eq!(content, scene.instance_bounds()[0]);
        let camera = scene.framing_camera(16.0 / 9.0);
        assert_eq!(in_view(&scene, &camera, 16.0 / 9.0, content), 1.0);
        // Close enough that the bulk fills the view, far reaching the plane.
        assert!((camera.eye - bulk.center()).length() < 300.0, "{camera:?}");
        assert!(camera.far > 1000.0, "{camera:?}");
        let elevation = (camera.eye - camera.target)
            .normalize()
            .y
            .asin()
            .to_degrees();
        assert!(
            (elevation - FRAMING_ELEVATION_DEG).abs() < 0.5,
            "{elevation}"
        );
    }

    #[test]
    fn a_mesh_that_is_all_content_is_framed_whole() {
        let scene = scene_of(vec![grid(40, 5.0)]);
        let whole = scene.bounds();
        assert!(scene.bulk_bounds().extent().x < whole.extent().x);
        assert_eq!(scene.content_bounds(), whole);
    }

    #[test]
    fn every_builtin_scene_fits_the_view() {
        for kind in BuiltinScene::ALL {
            let scene = kind.build(&BuiltinParams::default());
            for aspect in [0.5, 1.0, 16.0 / 9.0] {
                let camera = scene.framing_camera(aspect);
                let content = scene.content_bounds();
                assert_eq!(
                    in_view(&scene, &camera, aspect, content),
                    1.0,
                    "{}",
                    kind.name()
                );
                assert!(camera.near > 0.0 && camera.far > camera.near);
            }
        }
    }

    #[test]
    fn empty_scenes_get_the_default_camera() {
        assert_eq!(Scene::default().framing_camera(1.0), Camera::default());
        assert!(Scene::default().bulk_bounds().is_empty());
    }
}
