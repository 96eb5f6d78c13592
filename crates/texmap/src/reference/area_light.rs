//! Area lights in the ray-traced reference: the share of a light's disk a
//! point sees, from shadow rays spread over the disk.
//!
//! A sun of angular diameter θ is the disk of directions
//! `normalize(axis + tan(θ/2)·(u·e1 + v·e2))` for (u, v) in the unit disk,
//! `axis` pointing at the sun; a point or spot light of radius r is the disk
//! of radius r through its position, facing the receiver (a sphere's
//! silhouette, seen from far). Samples are golden-angle spiral points
//! (Vogel 1979), equal-area rings rotated per pixel: each sample stands for
//! an equal share of the disk, so N samples resolve visibility to about
//! N^(-3/4) across a straight shadow edge (the discrepancy of any N points
//! against half-planes is at least of that order, Beck 1987), and the
//! rotation turns the remaining pattern into noise. Shares no code with the
//! GPU passes.

use super::raytrace::Bvh;
use crate::scene::Light;
use glam::{Vec2, Vec3};

/// The angular diameter, degrees, that soft-shadow evaluations give a sun
/// without one (`eval shadow --soft`, the gallery).
pub const DEFAULT_SUN_DEG: f32 = 1.5;

/// `light` as the area-light reference takes it: a sun without a size
/// gets [`DEFAULT_SUN_DEG`]; a point or spot light must have a radius.
pub fn sized_for_soft(light: Light) -> crate::Result<Light> {
    match light {
        _ if light.size() > 0.0 => Ok(light),
        Light::Directional { .. } => Ok(light.with_size(DEFAULT_SUN_DEG.to_radians())),
        _ => Err(crate::Error::param(
            "light",
            "a point or spot light needs a radius for the area-light reference (--light-radius, or `radius` in a scene file)",
        )),
    }
}

/// Samples per pixel of the area-light reference by default, and at most.
pub const DEFAULT_SAMPLES: u32 = 64;
pub const MAX_SAMPLES: u32 = 1024;

/// `n` points of the unit disk on a golden-angle spiral, each at the centre
/// of its equal-area ring, turned by `rotation` radians.
pub fn disk_samples(n: u32, rotation: f32) -> impl Iterator<Item = Vec2> {
    let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
    (0..n).map(move |i| {
        let r = ((i as f32 + 0.5) / n as f32).sqrt();
        let a = i as f32 * golden + rotation;
        Vec2::new(r * a.cos(), r * a.sin())
    })
}

/// A per-pixel rotation in [0, 2π) from a pixel index (a 32-bit integer
/// hash), so neighbouring pixels sample the disk at unrelated angles.
pub fn pixel_rotation(index: u32) -> f32 {
    let mut x = index.wrapping_mul(0x9E37_79B9) ^ 0x85EB_CA6B;
    x ^= x >> 16;
    x = x.wrapping_mul(0x7FEB_352D);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846C_A68B);
    x ^= x >> 16;
    (x as f32 / u32::MAX as f32) * std::f32::consts::TAU
}

/// Two unit vectors perpendicular to `axis` (unit) and to each other.
fn basis(axis: Vec3) -> (Vec3, Vec3) {
    let helper = if axis.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    let e1 = axis.cross(helper).normalize();
    (e1, axis.cross(e1))
}

impl Bvh {
    /// The share, in [0, 1], of `light`'s disk that `point` (on a surface
    /// with outward `normal`) sees, from `samples` shadow rays turned by
    /// `rotation`. A light of size 0 gives [`Bvh::point_lit`]'s 0 or 1.
    /// Points outside a point or spot light's range or cone get 0, as do
    /// samples below the surface's horizon.
    pub fn light_fraction(
        &self,
        point: Vec3,
        normal: Vec3,
        light: &Light,
        samples: u32,
        rotation: f32,
    ) -> f32 {
        if light.size() <= 0.0 || samples == 0 {
            return if self.point_lit(point, normal, light) {
                1.0
            } else {
                0.0
            };
        }
        if !light.reaches(point) {
            return 0.0;
        }
        let n = normal.normalize_or_zero();
        let eps = self.shadow_epsilon(point);
        let lit = disk_samples(samples, rotation)
            .filter(|&s| {
                let (dir, t_max) = sample_ray(point, light, s);
                if n.dot(dir) <= 0.0 {
                    return false;
                }
                let origin = point + n * eps + dir * (0.1 * eps);
                !self.occluded(origin, dir, (t_max - 1.1 * eps).max(0.0))
            })
            .count();
        lit as f32 / samples as f32
    }
}

/// The unit direction from `point` toward the light's disk at disk point
/// `s`, and the distance to it (infinite for a sun).
fn sample_ray(point: Vec3, light: &Light, s: Vec2) -> (Vec3, f32) {
    match *light {
        Light::Directional {
            direction,
            angular_diameter,
            ..
        } => {
            let axis = -direction.normalize_or(Vec3::NEG_Y);
            let (e1, e2) = basis(axis);
            let t = (0.5 * angular_diameter).tan();
            let dir = (axis + t * (s.x * e1 + s.y * e2)).normalize();
            (dir, f32::INFINITY)
        }
        Light::Point {
            position, radius, ..
        }
        | Light::Spot {
            position, radius, ..
        } => {
            let axis = (position - point).normalize_or(Vec3::Y);
            let (e1, e2) = basis(axis);
            let d = position + radius * (s.x * e1 + s.y * e2) - point;
            let len = d.length();
            (d / len.max(1e-20), len)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The share of the unit disk on the side `u >= c` of a chord.
    fn disk_share_beyond(c: f32) -> f32 {
        let c = c.clamp(-1.0, 1.0);
        (c.acos() - c * (1.0 - c * c).sqrt()) / std::f32::consts::PI
    }

    fn quad(y: f32, x0: f32, x1: f32, z: f32) -> Vec<[Vec3; 3]> {
        let p = |x: f32, zz: f32| Vec3::new(x, y, zz);
        vec![
            [p(x0, -z), p(x1, -z), p(x1, z)],
            [p(x0, -z), p(x1, z), p(x0, z)],
        ]
    }

    /// A sun straight overhead, 4° across, over the plane y = 0 under the
    /// half-plane y = h, x < 0: a receiver point at x sees the part of
    /// the disk with u >= -x / (h tan 2°), whose share has a closed form.
    /// Across the whole penumbra, 256 samples match it within 0.01 on
    /// average and within 0.02 everywhere (the discrepancy bound of 256
    /// points against a straight edge, about 256^(-3/4) = 0.016).
    #[test]
    fn a_sun_behind_a_straight_edge_matches_the_closed_form() {
        let h = 1.0;
        let mut tris = quad(0.0, -100.0, 100.0, 100.0);
        tris.extend(quad(h, -100.0, 0.0, 100.0));
        let bvh = Bvh::from_triangles(tris);
        let size = 4f32.to_radians();
        let sun = Light::sun(Vec3::NEG_Y, 1.0).with_size(size);
        let half_width = h * (0.5 * size).tan();
        let (mut sum, mut worst, mut count) = (0.0, 0f32, 0);
        for i in 0..=200 {
            let x = half_width * (-1.2 + 2.4 * i as f32 / 200.0);
            let p = Vec3::new(x, 0.0, 0.37 * i as f32 / 200.0);
            let got = bvh.light_fraction(p, Vec3::Y, &sun, 256, pixel_rotation(i));
            let want = disk_share_beyond(-x / half_width);
            let err = (got - want).abs();
            sum += err;
            worst = worst.max(err);
            count += 1;
        }
        let mean = sum / count as f32;
        eprintln!("straight edge, 256 samples: mean error {mean}, worst {worst}");
        assert!(mean <= 0.01, "mean error {mean}");
        assert!(worst <= 0.02, "worst error {worst}");
    }

    #[test]
    fn a_light_of_size_zero_is_the_hard_reference() {
        let mut tris = quad(0.0, -10.0, 10.0, 10.0);
        tris.extend(quad(1.0, -10.0, 0.0, 10.0));
        let bvh = Bvh::from_triangles(tris);
        let sun = Light::sun(Vec3::new(0.3, -1.0, 0.1), 1.0);
        for x in [-2.0, -0.2, 0.2, 2.0] {
            let p = Vec3::new(x, 0.0, 0.0);
            let hard = bvh.point_lit(p, Vec3::Y, &sun);
            let fraction = bvh.light_fraction(p, Vec3::Y, &sun, 64, 0.0);
            assert_eq!(fraction, if hard { 1.0 } else { 0.0 }, "{x}");
        }
    }

    /// A sphere light of radius r at height H over the plane y = 0, under
    /// the half-plane y = h, x < 0: by similar triangles the penumbra spans
    /// |x| < r·h / (H − h) around the edge's shadow at x = 0, dark on the
    /// occluder's side of it and lit on the other.
    #[test]
    fn a_sphere_light_casts_a_penumbra_of_the_similar_triangles_width() {
        let (light_y, edge_y, r) = (4.0, 1.0, 0.5);
        let mut tris = quad(0.0, -50.0, 50.0, 50.0);
        tris.extend(quad(edge_y, -50.0, 0.0, 50.0));
        let bvh = Bvh::from_triangles(tris);
        let light = Light::Point {
            position: Vec3::new(0.0, light_y, 0.0),
            color: Vec3::ONE,
            range: 100.0,
            radius: r,
        };
        let half = r * edge_y / (light_y - edge_y);
        let at = |x: f32| bvh.light_fraction(Vec3::new(x, 0.0, 0.0), Vec3::Y, &light, 256, 0.3);
        assert_eq!(at(-1.5 * half), 0.0);
        assert_eq!(at(1.5 * half), 1.0);
        let mid = at(0.0);
        assert!((mid - 0.5).abs() < 0.05, "{mid}");
    }
}
