//! The focus body: the part of a view-frustum slice that an object's box
//! fills, as the vertices of a convex polyhedron.
//!
//! Wimmer et al. (2004) focus a shadow map on the intersection body
//! B = V ∩ S of the view frustum V and the scene's bounds S rather than on
//! either alone. Here it is taken per object box and per split: the slice and
//! the box are both convex, so their intersection is the convex polyhedron
//! bounded by their twelve planes, and its vertices are the points where
//! three of those planes meet that lie inside all twelve. The light-space box
//! of those vertices is the tightest axis-aligned box around everything of
//! the object the slice can show, where the slice's or the object's box alone
//! (or their world-space overlap) can be many times larger: a slice seen from
//! the light is a wedge, and the wedge's box holds mostly empty corners.

use crate::scene::Aabb;
use glam::{DVec3, Vec3};

/// A half-space `normal · p <= offset`.
#[derive(Clone, Copy, Debug)]
struct Plane {
    normal: DVec3,
    offset: f64,
}

impl Plane {
    /// The plane through `a`, `b`, `c`, facing away from `inside`.
    fn through(a: DVec3, b: DVec3, c: DVec3, inside: DVec3) -> Option<Plane> {
        let n = (b - a).cross(c - a);
        let len = n.length();
        if len <= 0.0 || !len.is_finite() {
            return None;
        }
        let mut normal = n / len;
        if normal.dot(inside - a) > 0.0 {
            normal = -normal;
        }
        Some(Plane {
            normal,
            offset: normal.dot(a),
        })
    }

    fn excess(&self, p: DVec3) -> f64 {
        self.normal.dot(p) - self.offset
    }
}

/// The six bounding planes of a slice given by its corners in the order of
/// [`super::frustum_corners_world`]: near quad then far quad, each
/// (−x, −y), (+x, −y), (−x, +y), (+x, +y). Degenerate faces are left out.
fn slice_planes(corners: &[Vec3; 8]) -> Vec<Plane> {
    let c = corners.map(|v| v.as_dvec3());
    let centre = c.iter().copied().sum::<DVec3>() / 8.0;
    // Three corners of each face: near, far, left, right, bottom, top.
    const FACES: [[usize; 3]; 6] = [
        [0, 1, 2],
        [4, 5, 6],
        [0, 2, 4],
        [1, 3, 5],
        [0, 1, 4],
        [2, 3, 6],
    ];
    FACES
        .iter()
        .filter_map(|[a, b, d]| Plane::through(c[*a], c[*b], c[*d], centre))
        .collect()
}

fn box_planes(b: &Aabb) -> [Plane; 6] {
    let (lo, hi) = (b.min.as_dvec3(), b.max.as_dvec3());
    let axis = [DVec3::X, DVec3::Y, DVec3::Z];
    let mut planes = [Plane {
        normal: DVec3::X,
        offset: 0.0,
    }; 6];
    for i in 0..3 {
        planes[2 * i] = Plane {
            normal: axis[i],
            offset: hi[i],
        };
        planes[2 * i + 1] = Plane {
            normal: -axis[i],
            offset: -lo[i],
        };
    }
    planes
}

/// Where three planes meet, if they meet in one point.
fn meet(a: &Plane, b: &Plane, c: &Plane) -> Option<DVec3> {
    let bc = b.normal.cross(c.normal);
    let det = a.normal.dot(bc);
    if det.abs() < 1e-12 {
        return None;
    }
    let p =
        (bc * a.offset + c.normal.cross(a.normal) * b.offset + a.normal.cross(b.normal) * c.offset)
            / det;
    p.is_finite().then_some(p)
}

/// The vertices of `slice ∩ object`, where `slice` is a view-frustum slice
/// given by its eight corners (the order of [`super::frustum_corners_world`])
/// and `object` a world-space box; empty when they do not overlap. A box of
/// zero thickness (a ground plane) gives the polygon the slice cuts from it.
/// Points within a relative 1e-6 of a face count as inside, so touching
/// bodies give their common face or edge.
pub fn slice_box_body(slice: &[Vec3; 8], object: &Aabb) -> Vec<Vec3> {
    if object.is_empty() || !slice.iter().all(|c| c.is_finite()) {
        return Vec::new();
    }
    let mut planes = slice_planes(slice);
    planes.extend(box_planes(object));
    let scale = slice
        .iter()
        .chain([object.min, object.max].iter())
        .map(|p| p.abs().max_element())
        .fold(1.0f32, f32::max);
    vertices(&planes, 1e-6 * f64::from(scale))
}

/// The vertices of the caster region of `slice ∩ scene`: every point of
/// `scene` on the way from that body toward `light` (homogeneous: the way
/// toward a directional light with w = 0, a point light's position with
/// w = 1), so its hull holds every caster that can shadow the body.
///
/// The region is (B ⊕ rays toward the light) ∩ scene. With B given by
/// planes nᵢ·x ≤ dᵢ, a point x = b + u·(L − w·b) … lies in the extrusion
/// iff some u in [0, 1] (u ≥ 0 for w = 0) meets every nᵢ·x − dᵢ ≤ u·cᵢ,
/// cᵢ = nᵢ·L − w·dᵢ; eliminating u (Fourier–Motzkin) keeps the planes that
/// face away from the light (cᵢ < 0) and those along it (cᵢ = 0), caps a
/// point light's side by the planes through L parallel to those facing it,
/// and adds one plane per edge where a face toward the light meets one
/// away from it: the extrusion's silhouette.
pub fn caster_region(slice: &[Vec3; 8], scene: &Aabb, light: glam::Vec4) -> Vec<Vec3> {
    let body = slice_box_body(slice, scene);
    if body.is_empty() || !light.is_finite() {
        return Vec::new();
    }
    let mut faces = slice_planes(slice);
    faces.extend(box_planes(scene));
    let (l, w) = (light.truncate().as_dvec3(), f64::from(light.w));
    let scale = body
        .iter()
        .map(|p| p.abs().max_element())
        .fold(1.0f32, f32::max);
    let tolerance = 1e-6 * f64::from(scale);
    let body: Vec<DVec3> = body.iter().map(|p| p.as_dvec3()).collect();
    // B's faces (and, for a flat body, its edges' planes): planes that two
    // or more of its vertices lie on; the others add nothing to B.
    let on = |pl: &Plane| {
        body.iter()
            .filter(|p| pl.excess(**p).abs() <= tolerance)
            .count()
    };
    faces.retain(|f| on(f) >= 2);
    let c: Vec<f64> = faces
        .iter()
        .map(|f| f.normal.dot(l) - w * f.offset)
        .collect();
    let reach = l.length().max(1.0) * 1e-9;
    let mut planes: Vec<Plane> = Vec::new();
    for (i, f) in faces.iter().enumerate() {
        if c[i] <= reach {
            planes.push(*f);
        } else if w != 0.0 {
            planes.push(Plane {
                normal: f.normal,
                offset: f.normal.dot(l / w),
            });
        }
    }
    for (i, fi) in faces.iter().enumerate().filter(|(i, _)| c[*i] > reach) {
        for (j, fj) in faces.iter().enumerate().filter(|(j, _)| c[*j] < -reach) {
            // Only faces that share an edge make a silhouette plane.
            let shared = body
                .iter()
                .filter(|p| fi.excess(**p).abs() <= tolerance && fj.excess(**p).abs() <= tolerance)
                .count();
            if shared < 2 {
                continue;
            }
            let n = fi.normal * -c[j] + fj.normal * c[i];
            let len = n.length();
            if len > 0.0 && len.is_finite() {
                planes.push(Plane {
                    normal: n / len,
                    offset: (fi.offset * -c[j] + fj.offset * c[i]) / len,
                });
            }
        }
    }
    planes.extend(box_planes(scene));
    vertices(&planes, tolerance * 4.0)
}

/// The vertices of the intersection of `planes`' half-spaces: where three
/// of them meet, inside all of them to within `tolerance`.
fn vertices(planes: &[Plane], tolerance: f64) -> Vec<Vec3> {
    let mut out = Vec::new();
    for i in 0..planes.len() {
        for j in i + 1..planes.len() {
            for k in j + 1..planes.len() {
                let Some(p) = meet(&planes[i], &planes[j], &planes[k]) else {
                    continue;
                };
                if planes.iter().all(|pl| pl.excess(p) <= tolerance) {
                    out.push(p.as_vec3());
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An axis-aligned "slice": a box given as eight corners in the
    /// frustum order.
    fn box_slice(lo: Vec3, hi: Vec3) -> [Vec3; 8] {
        let mut c = [Vec3::ZERO; 8];
        for (i, corner) in c.iter_mut().enumerate() {
            *corner = Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { hi.z } else { lo.z },
            );
        }
        c
    }

    fn bounds(points: &[Vec3]) -> Aabb {
        let mut b = Aabb::EMPTY;
        for p in points {
            b.grow(*p);
        }
        b
    }

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).abs().max_element() < 1e-4
    }

    #[test]
    fn overlapping_boxes_give_their_overlap() {
        let slice = box_slice(Vec3::ZERO, Vec3::splat(2.0));
        let object = Aabb {
            min: Vec3::splat(1.0),
            max: Vec3::splat(3.0),
        };
        let b = bounds(&slice_box_body(&slice, &object));
        assert!(
            close(b.min, Vec3::splat(1.0)) && close(b.max, Vec3::splat(2.0)),
            "{b:?}"
        );
    }

    #[test]
    fn disjoint_boxes_give_nothing() {
        let slice = box_slice(Vec3::ZERO, Vec3::ONE);
        let object = Aabb {
            min: Vec3::splat(2.0),
            max: Vec3::splat(3.0),
        };
        assert!(slice_box_body(&slice, &object).is_empty());
        assert!(slice_box_body(&slice, &Aabb::EMPTY).is_empty());
    }

    /// A frustum looking along −Z from 2 m above a ground plane: the body of
    /// the plane is the trapezoid the slice cuts from it, far narrower near
    /// the camera than the slice's box.
    #[test]
    fn a_ground_plane_gives_the_trapezoid_under_the_slice() {
        use crate::scene::Camera;
        let camera = Camera::look_at(Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.0, 2.0, -10.0))
            .with_fov_deg(90.0);
        let slice = super::super::frustum_corners_world(&camera, 1.0, 1.0, 10.0);
        let ground = Aabb {
            min: Vec3::new(-100.0, 0.0, -100.0),
            max: Vec3::new(100.0, 0.0, 100.0),
        };
        let body = slice_box_body(&slice, &ground);
        assert!(!body.is_empty());
        for p in &body {
            assert!(p.y.abs() < 1e-4, "{p:?} off the plane");
            // Below the camera the ground enters the view at depth 2.
            assert!(-p.z >= 2.0 - 1e-3 && -p.z <= 10.0 + 1e-3, "{p:?}");
            assert!(p.x.abs() <= -p.z + 1e-3, "{p:?} outside the 90° view");
        }
        let b = bounds(&body);
        assert!(close(b.min, Vec3::new(-10.0, 0.0, -10.0)), "{b:?}");
        assert!(close(b.max, Vec3::new(10.0, 0.0, -2.0)), "{b:?}");
    }

    #[test]
    fn every_vertex_lies_in_both_bodies() {
        use crate::scene::Camera;
        let camera = Camera::look_at(Vec3::new(3.0, 5.0, 1.0), Vec3::new(-4.0, 0.0, -9.0));
        let slice = super::super::frustum_corners_world(&camera, 1.6, 0.5, 30.0);
        let object = Aabb {
            min: Vec3::new(-6.0, -1.0, -12.0),
            max: Vec3::new(0.0, 3.0, -2.0),
        };
        let body = slice_box_body(&slice, &object);
        assert!(body.len() >= 4, "{} vertices", body.len());
        let planes = slice_planes(&slice);
        for p in &body {
            assert!(object.min.cmple(*p + 1e-3).all() && p.cmple(object.max + 1e-3).all());
            for pl in &planes {
                assert!(pl.excess(p.as_dvec3()) < 1e-3);
            }
        }
    }
}
