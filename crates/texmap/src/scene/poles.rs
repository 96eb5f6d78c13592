//! `poles`: square posts of several heights over a plane, under a sun
//! 45° up with a visible disk. A post's shadow tip is cast by its top edge,
//! so the penumbra there widens in proportion to the post's height: the
//! scene where contact-hardening soft shadows (Fernando 2005) differ from
//! filters of one width (`eval::penumbra`).

use super::procedural::box_at;
use super::{Camera, Light, Material, Scene};
use glam::Vec3;

/// The scene's name (`--scene poles`).
pub const NAME: &str = "poles";

/// The sun's elevation and angular diameter, degrees: shadows fall toward
/// −Z, one unit of ground a unit of height.
pub const SUN_ELEVATION_DEG: f32 = 45.0;
pub const SUN_SIZE_DEG: f32 = 1.5;

/// One post: its footprint's centre on the ground, half its side, height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Post {
    pub x: f32,
    pub z: f32,
    pub half_side: f32,
    pub height: f32,
}

/// The posts, left to right, 1.5 m to 4 m tall.
pub fn posts() -> Vec<Post> {
    (0..6)
        .map(|i| Post {
            x: -4.5 + 1.8 * i as f32,
            z: 0.0,
            half_side: 0.15,
            height: 1.5 + 0.5 * i as f32,
        })
        .collect()
}

/// The direction the sun's light travels.
pub fn sun_direction() -> Vec3 {
    let e = SUN_ELEVATION_DEG.to_radians();
    Vec3::new(0.0, -e.sin(), -e.cos())
}

/// An orthographic camera straight down on the posts and their shadows:
/// every pixel covers the same ground (1 cm at 960×540), so a measured
/// width does not grow with distance from the camera.
pub fn camera() -> Camera {
    let mut c = Camera::look_at(Vec3::new(0.0, 10.0, -2.0), Vec3::new(0.0, 0.0, -2.0));
    c.up = Vec3::NEG_Z;
    c.orthographic = Some(2.8);
    c
}

/// The scene: a 20 m ground, the posts, the sun and [`camera`].
pub fn poles() -> Scene {
    let place = box_at;
    let mut instances = vec![place(
        Vec3::new(20.0, 0.1, 20.0),
        Vec3::new(0.0, -0.05, 0.0),
    )];
    for p in posts() {
        let side = 2.0 * p.half_side;
        instances.push(place(
            Vec3::new(side, p.height, side),
            Vec3::new(p.x, 0.5 * p.height, p.z),
        ));
    }
    let sun = Light::sun(sun_direction(), 2.8).with_size(SUN_SIZE_DEG.to_radians());
    Scene {
        name: NAME.into(),
        instances,
        materials: vec![Material::default()],
        camera: Some(camera()),
        lights: vec![sun],
        ambient: Vec3::splat(0.1),
        shadow_light: true,
    }
}
