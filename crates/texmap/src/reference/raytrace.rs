//! Ray-traced shadow reference: a CPU bounding-volume hierarchy over a
//! scene's world-space triangles, with any-hit and closest-hit queries.
//!
//! Shadow-mapping techniques are scored against [`Bvh::light_visibility`]:
//! for each receiver point, an exact (up to floating point) answer to "does
//! the light reach this point", independent of any GPU code.
//!
//! The hierarchy is a binned-SAH BVH (Wald 2007, "On fast construction of
//! SAH-based bounding volume hierarchies") over triangle centroids, with at
//! most [`MAX_LEAF`] triangles per leaf, flattened into one node array in
//! which the two children of a node are stored next to each other. Rays are
//! intersected with Möller–Trumbore (1997); slab tests use the conservative
//! far-distance scaling of Ize (2013, "Robust BVH ray traversal") so that
//! rounding never culls a box a ray really enters.

use crate::scene::{Aabb, Light, Scene};
use glam::Vec3;
use rayon::prelude::*;

/// Most triangles in a leaf.
pub const MAX_LEAF: usize = 4;
/// SAH bins per axis.
const BINS: usize = 12;
/// Below this depth nodes are split by SAH; deeper ones by the median, which
/// bounds the tree's depth (and the traversal stack) whatever the input.
const MAX_SAH_DEPTH: usize = 48;
/// Traversal stack size: `MAX_SAH_DEPTH` + 32 median levels, with room.
const STACK: usize = 96;
/// Barycentric tolerance of the triangle test: triangles are grown by this
/// fraction of their edges, so rays through a shared edge or vertex never
/// slip between two triangles.
const BARY_EPS: f32 = 1e-6;
/// Far-distance scale of the slab test, 1 + 2γ(3) (Ize 2013).
const SLAB_ROBUST: f32 = 1.0 + 2.0 * 3.0 * f32::EPSILON;

/// A flattened BVH node (32 bytes). A leaf (`count > 0`) holds triangles
/// `first..first + count`; an inner node has children `first` and `first + 1`.
#[derive(Clone, Copy, Debug)]
struct Node {
    min: Vec3,
    first: u32,
    max: Vec3,
    count: u32,
}

/// A bounding-volume hierarchy over every triangle of a [`Scene`], in world
/// space. Triangle ids are positions in the concatenation of the instances'
/// index buffers (instance 0's triangles first), as [`Scene::triangle_count`]
/// counts them.
#[derive(Clone, Debug)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// World-space triangles in leaf order.
    tris: Vec<[Vec3; 3]>,
    /// The scene triangle id of each entry of `tris`.
    ids: Vec<u32>,
    /// The entry of `tris` holding each scene triangle id.
    slot_of_id: Vec<u32>,
    bounds: Aabb,
}

/// Every triangle of `scene` in world space, in triangle-id order.
fn world_triangles(scene: &Scene) -> Vec<[Vec3; 3]> {
    scene
        .instances
        .par_iter()
        .flat_map_iter(|inst| {
            let m = inst.model_to_world;
            let p = &inst.mesh.positions;
            inst.mesh.indices.chunks_exact(3).map(move |t| {
                [t[0], t[1], t[2]].map(|i| m.transform_point3(Vec3::from(p[i as usize])))
            })
        })
        .collect()
}

fn tri_bounds(t: &[Vec3; 3]) -> Aabb {
    Aabb {
        min: t[0].min(t[1]).min(t[2]),
        max: t[0].max(t[1]).max(t[2]),
    }
}

fn union(a: Aabb, b: Aabb) -> Aabb {
    Aabb {
        min: a.min.min(b.min),
        max: a.max.max(b.max),
    }
}

/// Half the surface area of a box (the SAH's cost weight); 0 when empty.
fn half_area(b: &Aabb) -> f32 {
    if b.is_empty() {
        return 0.0;
    }
    let e = b.extent();
    e.x * e.y + e.y * e.z + e.z * e.x
}

/// Per-triangle data the builder sorts.
struct Prim {
    bounds: Aabb,
    centroid: Vec3,
}

/// Bounds of the primitives `prims[i]` for `i` in `idx`, and of their centroids.
fn range_bounds(prims: &[Prim], idx: &[u32]) -> (Aabb, Aabb) {
    let mut b = Aabb::EMPTY;
    let mut c = Aabb::EMPTY;
    for &i in idx {
        let p = &prims[i as usize];
        b = union(b, p.bounds);
        c.grow(p.centroid);
    }
    (b, c)
}

/// The best binned-SAH split of `idx`: (axis, centroid position); `None`
/// when the centroids coincide.
fn sah_split(prims: &[Prim], idx: &[u32], cb: &Aabb) -> Option<(usize, f32)> {
    let ext = cb.extent();
    let mut best: Option<(f32, usize, f32)> = None;
    for axis in 0..3 {
        if ext[axis] <= 0.0 {
            continue;
        }
        let scale = BINS as f32 / ext[axis];
        let bin_of = |c: Vec3| (((c[axis] - cb.min[axis]) * scale) as usize).min(BINS - 1);
        let mut counts = [0u32; BINS];
        let mut boxes = [Aabb::EMPTY; BINS];
        for &i in idx {
            let p = &prims[i as usize];
            let b = bin_of(p.centroid);
            counts[b] += 1;
            boxes[b] = union(boxes[b], p.bounds);
        }
        // Sweep from the right, then from the left, evaluating each plane.
        let mut right_cost = [0.0f32; BINS];
        let (mut rb, mut rn) = (Aabb::EMPTY, 0u32);
        for k in (1..BINS).rev() {
            rb = union(rb, boxes[k]);
            rn += counts[k];
            right_cost[k] = half_area(&rb) * rn as f32;
        }
        let (mut lb, mut ln) = (Aabb::EMPTY, 0u32);
        for k in 1..BINS {
            lb = union(lb, boxes[k - 1]);
            ln += counts[k - 1];
            if ln == 0 || ln as usize == idx.len() {
                continue;
            }
            let cost = half_area(&lb) * ln as f32 + right_cost[k];
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, cb.min[axis] + k as f32 / scale));
            }
        }
    }
    best.map(|(_, axis, pos)| (axis, pos))
}

/// Reorders `idx` so the primitives left of the split come first; returns
/// the size of the left part, always in `1..idx.len()`.
fn partition(prims: &[Prim], idx: &mut [u32], cb: &Aabb, depth: usize) -> usize {
    let split = if depth < MAX_SAH_DEPTH {
        sah_split(prims, idx, cb)
    } else {
        None
    };
    if let Some((axis, pos)) = split {
        let mut left = 0;
        for k in 0..idx.len() {
            if prims[idx[k] as usize].centroid[axis] < pos {
                idx.swap(k, left);
                left += 1;
            }
        }
        if left > 0 && left < idx.len() {
            return left;
        }
    }
    // Median split along the widest centroid axis (any order if they coincide).
    let axis = cb.extent().max_position();
    let mid = idx.len() / 2;
    idx.select_nth_unstable_by(mid, |&a, &b| {
        let (ca, cb) = (prims[a as usize].centroid, prims[b as usize].centroid);
        ca[axis].total_cmp(&cb[axis])
    });
    mid
}

/// Builds the node array over `prims`, reordering `idx` into leaf order.
fn build_nodes(prims: &[Prim], idx: &mut [u32]) -> Vec<Node> {
    let mut nodes = Vec::with_capacity(2 * idx.len() / MAX_LEAF + 1);
    let leaf = |b: Aabb, start: usize, n: usize| Node {
        min: b.min,
        first: start as u32,
        max: b.max,
        count: n as u32,
    };
    let (b, _) = range_bounds(prims, idx);
    nodes.push(leaf(b, 0, idx.len()));
    // (node, start, end, depth) of nodes still to split.
    let mut todo = vec![(0usize, 0usize, idx.len(), 0usize)];
    while let Some((node, start, end, depth)) = todo.pop() {
        if end - start <= MAX_LEAF {
            continue;
        }
        let (_, cb) = range_bounds(prims, &idx[start..end]);
        let mid = start + partition(prims, &mut idx[start..end], &cb, depth);
        let child = nodes.len();
        for (s, e) in [(start, mid), (mid, end)] {
            let (b, _) = range_bounds(prims, &idx[s..e]);
            nodes.push(leaf(b, s, e - s));
        }
        nodes[node].first = child as u32;
        nodes[node].count = 0;
        todo.push((child, start, mid, depth + 1));
        todo.push((child + 1, mid, end, depth + 1));
    }
    nodes
}

/// Möller–Trumbore ray/triangle test, both faces: the hit distance in
/// `(0, t_max)`, with triangles grown by [`BARY_EPS`].
fn intersect_triangle(origin: Vec3, dir: Vec3, tri: &[Vec3; 3], t_max: f32) -> Option<f32> {
    let e1 = tri[1] - tri[0];
    let e2 = tri[2] - tri[0];
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let s = origin - tri[0];
    let u = s.dot(p) * inv;
    if !(-BARY_EPS..=1.0 + BARY_EPS).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = dir.dot(q) * inv;
    if v < -BARY_EPS || u + v > 1.0 + BARY_EPS {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t > 0.0 && t < t_max).then_some(t)
}

/// A ray prepared for slab tests.
struct Ray {
    origin: Vec3,
    dir: Vec3,
    inv: Vec3,
}

impl Ray {
    fn new(origin: Vec3, dir: Vec3) -> Self {
        // Zero components get a huge finite inverse: no 0·∞ NaNs, and a ray
        // lying in a slab's plane counts as inside (conservative).
        let safe = |d: f32| {
            if d.abs() < 1e-30 {
                1e-30f32.copysign(d)
            } else {
                d
            }
        };
        let inv = Vec3::new(1.0 / safe(dir.x), 1.0 / safe(dir.y), 1.0 / safe(dir.z));
        Ray { origin, dir, inv }
    }

    /// Entry distance into the node's box if the ray meets it before `t_max`.
    fn enter(&self, n: &Node, t_max: f32) -> Option<f32> {
        let t0 = (n.min - self.origin) * self.inv;
        let t1 = (n.max - self.origin) * self.inv;
        let near = t0.min(t1).max_element().max(0.0);
        let far = t0.max(t1).min_element() * SLAB_ROBUST;
        (near <= far && near <= t_max).then_some(near)
    }
}

impl Bvh {
    /// Builds the hierarchy over all instances' triangles, transformed to
    /// world space by each instance's `model_to_world`. Triangles are
    /// gathered in parallel; the binned-SAH build itself is O(n log n)
    /// (tens of milliseconds for 60k triangles in a release build).
    pub fn build(scene: &Scene) -> Bvh {
        Self::from_triangles(world_triangles(scene))
    }

    /// Builds the hierarchy over world-space triangles; ids are positions in
    /// `tris`.
    pub fn from_triangles(tris: Vec<[Vec3; 3]>) -> Bvh {
        let prims: Vec<Prim> = tris
            .par_iter()
            .map(|t| {
                let bounds = tri_bounds(t);
                Prim {
                    bounds,
                    centroid: bounds.center(),
                }
            })
            .collect();
        let mut idx: Vec<u32> = (0..tris.len() as u32).collect();
        let nodes = if tris.is_empty() {
            Vec::new()
        } else {
            build_nodes(&prims, &mut idx)
        };
        let bounds = nodes.first().map_or(Aabb::EMPTY, |n| Aabb {
            min: n.min,
            max: n.max,
        });
        let mut slot_of_id = vec![0u32; tris.len()];
        for (slot, &id) in idx.iter().enumerate() {
            slot_of_id[id as usize] = slot as u32;
        }
        Bvh {
            nodes,
            tris: idx.iter().map(|&i| tris[i as usize]).collect(),
            ids: idx,
            slot_of_id,
            bounds,
        }
    }

    /// Number of triangles (including degenerate ones, which no ray hits).
    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    /// Number of nodes in the flattened hierarchy.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// World-space bounds of every triangle ([`Aabb::EMPTY`] when none).
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// The world-space corners of triangle `id` (a scene triangle id).
    pub fn triangle(&self, id: u32) -> [Vec3; 3] {
        self.tris[self.slot_of_id[id as usize] as usize]
    }

    /// Visits the leaves the ray may meet before `*t_max`, nearer child
    /// first; `leaf` returns true to stop. `t_max` may shrink while walking.
    fn traverse(&self, ray: &Ray, t_max: &mut f32, mut leaf: impl FnMut(&Node, &mut f32) -> bool) {
        if self.nodes.is_empty() || ray.enter(&self.nodes[0], *t_max).is_none() {
            return;
        }
        // (node, entry distance) still to visit.
        let mut stack = [(0u32, 0.0f32); STACK];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (index, entry) = stack[top];
            if entry > *t_max {
                continue; // a nearer hit was found since it was pushed
            }
            let node = &self.nodes[index as usize];
            if node.count > 0 {
                if leaf(node, t_max) {
                    return;
                }
                continue;
            }
            let (a, b) = (node.first, node.first + 1);
            let ta = ray.enter(&self.nodes[a as usize], *t_max).map(|t| (a, t));
            let tb = ray.enter(&self.nodes[b as usize], *t_max).map(|t| (b, t));
            // Push the farther child first so the nearer one pops next.
            let order = match (ta, tb) {
                (Some(x), Some(y)) if y.1 < x.1 => [ta, tb],
                _ => [tb, ta],
            };
            for item in order.into_iter().flatten() {
                stack[top] = item;
                top += 1;
            }
        }
    }

    /// Whether any triangle (either face) lies on the ray `origin + t·dir`
    /// for `0 < t < t_max` (any-hit query; `dir` need not be normalised, `t`
    /// is in units of its length; `t_max` may be infinite). Möller–Trumbore
    /// with triangles grown by 1e-6 of their edges, so a ray through a shared
    /// edge or vertex never slips between two triangles (conservative, not
    /// strictly watertight).
    pub fn occluded(&self, origin: Vec3, dir: Vec3, t_max: f32) -> bool {
        let ray = Ray::new(origin, dir);
        let mut hit = false;
        let mut t_max = t_max;
        self.traverse(&ray, &mut t_max, |n, t_max| {
            let range = n.first as usize..(n.first + n.count) as usize;
            hit = self.tris[range]
                .iter()
                .any(|t| intersect_triangle(ray.origin, ray.dir, t, *t_max).is_some());
            hit
        });
        hit
    }

    /// The nearest hit on the ray `origin + t·dir`, `0 < t < t_max`: its `t`
    /// and scene triangle id (either face counts). Ties between triangles at
    /// the same `t` (shared edges) go to either.
    pub fn closest_hit(&self, origin: Vec3, dir: Vec3, t_max: f32) -> Option<(f32, u32)> {
        let ray = Ray::new(origin, dir);
        let mut best = None;
        let mut t_max = t_max;
        self.traverse(&ray, &mut t_max, |n, t_max| {
            for slot in n.first as usize..(n.first + n.count) as usize {
                if let Some(t) = intersect_triangle(ray.origin, ray.dir, &self.tris[slot], *t_max) {
                    *t_max = t;
                    best = Some((t, self.ids[slot]));
                }
            }
            false
        });
        best
    }

    /// The ray offset used by [`Bvh::light_visibility`] at `point`: `1e-5`
    /// of the point's largest coordinate plus `1e-8` of the scene's
    /// bounding-box diagonal. It follows f32's precision where the point is
    /// (a few hundred ulps) rather than the scene's size: a fixed share of a
    /// 4 km scene's diagonal lifts shadow rays by half a metre and shortens
    /// every shadow.
    pub fn shadow_epsilon(&self, point: Vec3) -> f32 {
        let diagonal = if self.bounds.is_empty() {
            0.0
        } else {
            self.bounds.extent().length()
        };
        1e-5 * point.abs().max_element() + 1e-8 * diagonal
    }

    /// Whether `light` reaches `point` on a surface with (outward) `normal`.
    /// See [`Bvh::light_visibility`].
    pub fn point_lit(&self, point: Vec3, normal: Vec3, light: &Light) -> bool {
        let n = normal.normalize_or_zero();
        let (to_light, dist) = match *light {
            Light::Directional { direction, .. } => (-direction.normalize_or_zero(), f32::INFINITY),
            Light::Point { position, .. } | Light::Spot { position, .. } => {
                let d = position - point;
                (d.normalize_or_zero(), d.length())
            }
        };
        if n.dot(to_light) <= 0.0 || !light.reaches(point) {
            return false;
        }
        let eps = self.shadow_epsilon(point);
        let origin = point + n * eps + to_light * (0.1 * eps);
        // A point light: stop just short of the light (occluders behind it
        // do not count).
        let t_max = (dist - 1.1 * eps).max(0.0);
        !self.occluded(origin, to_light, t_max)
    }

    /// For each receiver `points[i]` with outward surface normal
    /// `normals[i]`, whether `light` reaches it: a shadow ray from
    /// `point + normal·ε + to_light·0.1ε` (ε = [`Bvh::shadow_epsilon`]
    /// at the point) toward the light — for a directional
    /// light along `−direction` without limit, for a point light up to its
    /// position — finds no triangle (either face). Points whose normal faces
    /// away from the light (N·L ≤ 0, also a zero normal), and points outside
    /// a point or spot light's range or a spot's outer cone, count as not
    /// lit, whatever the geometry. Light colour is ignored. Exact up to
    /// floating point and the ε offset; computed in parallel.
    ///
    /// Panics when `points` and `normals` differ in length.
    pub fn light_visibility(&self, points: &[Vec3], normals: &[Vec3], light: &Light) -> Vec<bool> {
        assert_eq!(points.len(), normals.len(), "one normal per point");
        points
            .par_iter()
            .zip(normals.par_iter())
            .map(|(&p, &n)| self.point_lit(p, n, light))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::procedural::{box_mesh, quad, uv_sphere};
    use crate::scene::{BuiltinParams, BuiltinScene, Instance, Mesh};
    use glam::{Mat4, Vec4};
    use std::sync::Arc;

    fn instance(mesh: Mesh, model_to_world: Mat4) -> Instance {
        Instance {
            mesh: Arc::new(mesh),
            material: 0,
            model_to_world,
        }
    }

    /// A 20 m ground plane (y = 0, facing +Y) with a 2 × 1 × 4 box whose
    /// bottom is at y = `lift` centred at (1, ·, −2).
    fn box_on_plane(lift: f32) -> Scene {
        let to_y_up = Mat4::from_cols(Vec4::X, Vec4::NEG_Z, Vec4::Y, Vec4::W);
        let box_at = Mat4::from_translation(Vec3::new(1.0, lift + 0.5, -2.0));
        Scene {
            instances: vec![
                instance(quad(20.0, 20.0, 1.0), to_y_up),
                instance(box_mesh(Vec3::new(2.0, 1.0, 4.0)), box_at),
            ],
            ..Scene::default()
        }
    }

    fn ground_points(xs: &[f32], zs: &[f32]) -> Vec<Vec3> {
        xs.iter()
            .flat_map(|&x| zs.iter().map(move |&z| Vec3::new(x, 0.0, z)))
            .collect()
    }

    #[test]
    fn vertical_sun_shadows_the_footprint() {
        // Footprint: x in [0, 2], z in [-4, 0].
        let xs = [-0.1, 0.1, 1.0, 1.9, 2.1, 5.0];
        let zs = [-4.1, -3.9, -2.0, -0.1, 0.1, 3.0];
        let sun = Light::sun(Vec3::NEG_Y, 1.0);
        for lift in [0.0, 1.0] {
            let bvh = Bvh::build(&box_on_plane(lift));
            assert_eq!(bvh.triangle_count(), 2 + 12);
            let pts = ground_points(&xs, &zs);
            let lit = bvh.light_visibility(&pts, &vec![Vec3::Y; pts.len()], &sun);
            for (p, lit) in pts.iter().zip(lit) {
                let inside = (0.0..=2.0).contains(&p.x) && (-4.0..=0.0).contains(&p.z);
                assert_eq!(lit, !inside, "lift {lift}, point {p}");
            }
            // The box's own top is lit; a normal facing away is not.
            let top = Vec3::new(1.0, lift + 1.0, -2.0);
            assert_eq!(bvh.light_visibility(&[top], &[Vec3::Y], &sun), [true]);
            let far = Vec3::new(5.0, 0.0, 5.0);
            assert_eq!(bvh.light_visibility(&[far], &[Vec3::NEG_Y], &sun), [false]);
        }
    }

    #[test]
    fn slanted_sun_moves_the_shadow() {
        // Sun travelling +x and down at 45°: a floating box (bottom y = 1,
        // top y = 2) shadows x in [1, 4] on the ground between its z extent.
        let bvh = Bvh::build(&box_on_plane(1.0));
        let sun = Light::sun(Vec3::new(1.0, -1.0, 0.0), 1.0);
        for (x, expect_lit) in [(0.9, true), (1.1, false), (3.9, false), (4.1, true)] {
            let p = Vec3::new(x, 0.0, -2.0);
            assert_eq!(bvh.point_lit(p, Vec3::Y, &sun), expect_lit, "x = {x}");
        }
    }

    #[test]
    fn point_light_shadows_and_range() {
        let bvh = Bvh::build(&box_on_plane(1.0));
        let light = |position| Light::Point {
            radius: 0.0,
            position,
            color: Vec3::ONE,
            range: 100.0,
        };
        // A light above the box: the point below the box's centre is in
        // shadow, one beside it is lit.
        let above = light(Vec3::new(1.0, 5.0, -2.0));
        let pts = [Vec3::new(1.0, 0.0, -2.0), Vec3::new(6.0, 0.0, -2.0)];
        let lit = bvh.light_visibility(&pts, &[Vec3::Y; 2], &above);
        assert_eq!(lit, [false, true]);
        // A light between the ground and the box: occluders beyond the light
        // do not count.
        let below = light(Vec3::new(1.0, 0.5, -2.0));
        assert_eq!(bvh.light_visibility(&pts[..1], &[Vec3::Y], &below), [true]);
        // A light under the ground: N·L ≤ 0, nothing is lit.
        let under = light(Vec3::new(1.0, -1.0, -2.0));
        assert_eq!(
            bvh.light_visibility(&pts, &[Vec3::Y; 2], &under),
            [false, false]
        );
        // The perspective shadow of the box's top edge: from (1, 5, −2) over
        // the edge x = 2 at y = 2 reaches the ground at x = 1 + 5/3.
        let edge = 1.0 + 5.0 / 3.0;
        for (x, expect_lit) in [(edge - 0.05, false), (edge + 0.05, true)] {
            let p = Vec3::new(x, 0.0, -2.0);
            assert_eq!(bvh.point_lit(p, Vec3::Y, &above), expect_lit, "x = {x}");
        }
    }

    #[test]
    fn empty_scene_is_all_lit() {
        let bvh = Bvh::build(&Scene::default());
        assert_eq!(bvh.triangle_count(), 0);
        assert!(bvh.bounds().is_empty());
        assert!(!bvh.occluded(Vec3::ZERO, Vec3::X, f32::INFINITY));
        assert_eq!(bvh.closest_hit(Vec3::ZERO, Vec3::X, f32::INFINITY), None);
        let pts = [Vec3::ZERO, Vec3::new(5.0, -3.0, 1.0)];
        let sun = Light::sun(Vec3::NEG_Y, 1.0);
        assert_eq!(
            bvh.light_visibility(&pts, &[Vec3::Y; 2], &sun),
            [true, true]
        );
    }

    #[test]
    fn closest_hit_reports_distance_and_id() {
        let bvh = Bvh::build(&box_on_plane(1.0));
        // Straight down onto the box's top (y = 2) from y = 10.
        let (t, id) = bvh
            .closest_hit(Vec3::new(1.0, 10.0, -2.0), Vec3::NEG_Y, f32::INFINITY)
            .unwrap();
        assert!((t - 8.0).abs() < 1e-5, "{t}");
        assert!(id >= 2, "hit the box, not the ground: {id}");
        assert!(bvh.triangle(id).iter().all(|p| (p.y - 2.0).abs() < 1e-6));
        // Limited t_max stops short of it; a miss beside it hits the ground.
        assert!(!bvh.occluded(Vec3::new(1.0, 10.0, -2.0), Vec3::NEG_Y, 7.9));
        let (t, id) = bvh
            .closest_hit(Vec3::new(8.0, 3.0, 1.0), Vec3::NEG_Y * 2.0, f32::INFINITY)
            .unwrap();
        assert!((t - 1.5).abs() < 1e-5 && id < 2, "{t} {id}");
    }

    /// Pseudo-random in [0, 1).
    fn rnd(state: &mut u64) -> f32 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 40) as f32 / (1u64 << 24) as f32
    }

    fn brute_closest(tris: &[[Vec3; 3]], o: Vec3, d: Vec3, t_max: f32) -> Option<f32> {
        let mut best: Option<f32> = None;
        for t in tris {
            if let Some(h) = intersect_triangle(o, d, t, best.unwrap_or(t_max)) {
                best = Some(h);
            }
        }
        best
    }

    #[test]
    fn city_queries_agree_with_brute_force() {
        let scene = BuiltinScene::City.build(&BuiltinParams {
            texture_size: 16,
            ..BuiltinParams::default()
        });
        let start = std::time::Instant::now();
        let bvh = Bvh::build(&scene);
        let built = start.elapsed();
        assert_eq!(bvh.triangle_count(), scene.triangle_count());
        eprintln!(
            "city: {} triangles, BVH built in {built:?}",
            bvh.triangle_count()
        );
        assert!(built.as_secs_f32() < 5.0, "build took {built:?}");
        let tris = world_triangles(&scene);
        let mut s = 7u64;
        let (mut hits, mut object_hits) = (0, 0);
        for k in 0..1000 {
            let o = Vec3::new(
                (rnd(&mut s) - 0.5) * 600.0,
                0.1 + rnd(&mut s) * 45.0,
                -rnd(&mut s) * 600.0 + 50.0,
            );
            let z = rnd(&mut s) * 2.0 - 1.0;
            let a = rnd(&mut s) * std::f32::consts::TAU;
            let r = (1.0 - z * z).sqrt();
            let d = Vec3::new(r * a.cos(), z * 0.5, r * a.sin()).normalize();
            let t_max = if k % 3 == 0 { 50.0 } else { f32::INFINITY };
            let expect = brute_closest(&tris, o, d, t_max);
            let got = bvh.closest_hit(o, d, t_max);
            assert_eq!(bvh.occluded(o, d, t_max), expect.is_some(), "ray {k}");
            match (got, expect) {
                (Some((t, id)), Some(e)) => {
                    assert!((t - e).abs() <= 1e-5 * e.max(1.0), "ray {k}: {t} vs {e}");
                    let again = intersect_triangle(o, d, &tris[id as usize], f32::INFINITY);
                    assert_eq!(again, Some(t), "ray {k}: id {id}");
                    hits += 1;
                    object_hits += usize::from(id >= 2);
                }
                (None, None) => {}
                other => panic!("ray {k}: {other:?}"),
            }
        }
        assert!(
            hits > 300 && object_hits > 50,
            "{hits} hits, {object_hits} on objects"
        );
        // The scene's own sun: some ground points are in shadow, some lit.
        let pts: Vec<Vec3> = (0..400)
            .map(|i| Vec3::new((i % 20) as f32 * 5.0 - 50.0, 0.0, -(i / 20) as f32 * 5.0))
            .collect();
        let lit = bvh.light_visibility(&pts, &vec![Vec3::Y; pts.len()], &scene.lights[0]);
        let n_lit = lit.iter().filter(|&&l| l).count();
        assert!(n_lit > 0 && n_lit < pts.len(), "{n_lit} lit");
    }

    #[test]
    fn large_mesh_builds_fast() {
        let scene = Scene {
            instances: vec![instance(
                uv_sphere(1.0, 256, 120),
                Mat4::from_scale(Vec3::splat(3.0)),
            )],
            ..Scene::default()
        };
        assert!(scene.triangle_count() >= 60_000);
        let start = std::time::Instant::now();
        let bvh = Bvh::build(&scene);
        let built = start.elapsed();
        // < 1 s is the release-build requirement; tests run at opt-level 1.
        eprintln!("{} triangles, BVH built in {built:?}", bvh.triangle_count());
        let limit = if cfg!(debug_assertions) { 5.0 } else { 1.0 };
        assert!(built.as_secs_f32() < limit, "build took {built:?}");
        assert!(bvh.node_count() < bvh.triangle_count());
        // Rays from the centre hit the sphere of radius 3 (within the
        // tessellation's sagitta).
        for i in 0..100 {
            let a = i as f32 * 0.37;
            let d = Vec3::new(a.cos(), (i as f32 * 0.05 - 2.5).tanh(), a.sin());
            let (t, _) = bvh
                .closest_hit(Vec3::ZERO, d.normalize(), f32::INFINITY)
                .unwrap();
            assert!((t - 3.0).abs() < 3e-3, "{t}");
        }
    }
}
