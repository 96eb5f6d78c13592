//! The ray-traced reference: per pixel, whether (or how much of) the light
//! reaches the surface the camera sees. It shares no code with the GPU
//! passes.

use crate::reference::raytrace::Bvh;
use crate::scene::{Camera, Light, Scene};
use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

/// The reference per pixel: `None` where the camera ray misses, the surface
/// faces away from the light or lies outside a point or spot light's range
/// or cone, else whether the light reaches it, with the unit normal of the
/// triangle hit (facing the camera).
pub fn reference_visibility(
    scene: &Scene,
    camera: &Camera,
    light: &Light,
    width: u32,
    height: u32,
) -> Vec<Option<(bool, Vec3)>> {
    reference_visibility_in(&Bvh::build(scene), camera, light, width, height)
}

/// [`reference_visibility`] in a BVH built once for many frames.
pub fn reference_visibility_in(
    bvh: &Bvh,
    camera: &Camera,
    light: &Light,
    width: u32,
    height: u32,
) -> Vec<Option<(bool, Vec3)>> {
    per_receiver(bvh, camera, light, width, height, |p, n, _| {
        bvh.point_lit(p, n, light)
    })
}

/// The area-light reference: as [`reference_visibility_in`], with the
/// share of the light's disk each pixel sees
/// ([`Bvh::light_fraction`], `samples` rays a pixel, rotated per pixel).
pub fn reference_fraction_in(
    bvh: &Bvh,
    camera: &Camera,
    light: &Light,
    (width, height): (u32, u32),
    samples: u32,
) -> Vec<Option<(f32, Vec3)>> {
    use crate::reference::area_light::pixel_rotation;
    per_receiver(bvh, camera, light, width, height, |p, n, i| {
        bvh.light_fraction(p, n, light, samples, pixel_rotation(i))
    })
}

/// For each pixel whose camera ray hits a surface facing `light` inside
/// its reach, `f(point, normal, pixel index)` and the triangle's unit
/// normal (facing the camera); `None` elsewhere. In parallel.
fn per_receiver<T: Send>(
    bvh: &Bvh,
    camera: &Camera,
    light: &Light,
    width: u32,
    height: u32,
    f: impl Fn(Vec3, Vec3, u32) -> T + Sync,
) -> Vec<Option<(T, Vec3)>> {
    let aspect = width as f32 / height as f32;
    let clip_to_world = camera.world_to_clip(aspect).inverse();
    (0..width * height)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (i % width, i / width);
            let ndc = Vec2::new(
                (x as f32 + 0.5) / width as f32 * 2.0 - 1.0,
                1.0 - (y as f32 + 0.5) / height as f32 * 2.0,
            );
            let unproject = |z: f32| {
                let p = clip_to_world * Vec4::new(ndc.x, ndc.y, z, 1.0);
                p.truncate() / p.w
            };
            let (near, far) = (unproject(0.0), unproject(1.0));
            let dir = far - near;
            let (t, tri) = bvh.closest_hit(near, dir, 1.0)?;
            let p = near + dir * t;
            let [a, b, c] = bvh.triangle(tri);
            let mut n = (b - a).cross(c - a).normalize_or_zero();
            if n.dot(dir) > 0.0 {
                n = -n;
            }
            // Back onto the triangle's plane: the ray parameter's rounding
            // grows with the ray's length, the plane's with |p| only.
            let p = p - n * (p - a).dot(n);
            let facing = match light.position() {
                None => n.dot(-light_travel(light)) > 1e-3,
                Some(position) => n.dot((position - p).normalize_or_zero()) > 1e-3,
            };
            if !facing || !light.reaches(p) {
                return None;
            }
            Some((f(p, n, i), n))
        })
        .collect()
}

fn light_travel(light: &Light) -> Vec3 {
    match *light {
        Light::Directional { direction, .. } => direction.normalize_or(Vec3::NEG_Y),
        _ => Vec3::ZERO,
    }
}

/// The reference's visibility as a grey image: 40 (shadowed) to 255
/// (lit), black where not scored.
pub(super) fn reference_image(
    fractions: &[Option<(f32, Vec3)>],
    (w, h): (u32, u32),
) -> image::RgbaImage {
    image::RgbaImage::from_fn(w, h, |x, y| {
        let f = fractions[(y * w + x) as usize];
        let v = f.map_or(0, |(f, _)| (40.0 + 215.0 * f).round() as u8);
        image::Rgba([v, v, v, 255])
    })
}
