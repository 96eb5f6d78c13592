//! Moving a light: a sun by elevation and azimuth (sliders, or a drag with
//! Ctrl held: right turns it round, up raises it), a point or spot light by
//! position (sliders, or the same drag, which moves it in the image plane),
//! a spot's aim by tilt and heading. Angles are in degrees as `Light::sun_from_angles` takes
//! them: azimuth from −Z toward +X, elevation above the horizon.

use glam::Vec3;
use texmap::scene::{Camera, Light};

/// Degrees of sun per pixel dragged.
pub const DEGREES_PER_PIXEL: f32 = 0.3;
/// Sun elevations the controls keep to, in degrees.
pub const ELEVATION_RANGE: (f32, f32) = (0.5, 89.5);

/// (elevation, azimuth) in degrees of the sun whose light travels along
/// `direction`: the inverse of `Light::sun_from_angles`.
pub fn sun_angles(direction: Vec3) -> (f32, f32) {
    let to_sun = -direction.normalize_or(Vec3::NEG_Y);
    let elevation = to_sun.y.clamp(-1.0, 1.0).asin().to_degrees();
    let azimuth = to_sun.x.atan2(-to_sun.z).to_degrees().rem_euclid(360.0);
    (elevation, azimuth)
}

/// The direction a sun at (elevation, azimuth) degrees shines along.
pub fn sun_direction(elevation: f32, azimuth: f32) -> Vec3 {
    match Light::sun_from_angles(elevation, azimuth, 1.0) {
        Light::Directional { direction, .. } => direction,
        _ => unreachable!("sun_from_angles makes a directional light"),
    }
}

/// (tilt below the horizon, heading) in degrees of a spot shining along
/// `direction`; the heading turns from −Z toward +X, as a sun's azimuth.
pub fn spot_angles(direction: Vec3) -> (f32, f32) {
    let d = direction.normalize_or(Vec3::NEG_Y);
    let tilt = (-d.y).clamp(-1.0, 1.0).asin().to_degrees();
    let heading = d.x.atan2(-d.z).to_degrees().rem_euclid(360.0);
    (tilt, heading)
}

/// The direction a spot at (tilt, heading) degrees shines along.
pub fn spot_direction(tilt: f32, heading: f32) -> Vec3 {
    let (t, h) = (tilt.to_radians(), heading.to_radians());
    Vec3::new(t.cos() * h.sin(), -t.sin(), -t.cos() * h.cos())
}

/// Sets a sun's angles; other lights are unchanged.
pub fn set_sun_angles(light: &mut Light, elevation: f32, azimuth: f32) {
    if let Light::Directional { direction, .. } = light {
        let e = elevation.clamp(ELEVATION_RANGE.0, ELEVATION_RANGE.1);
        *direction = sun_direction(e, azimuth.rem_euclid(360.0));
    }
}

/// A drag of (dx, dy) pixels in a `height`-pixel-tall view of `camera`:
/// a sun turns (right: azimuth up) and rises (up: elevation up); a point
/// or spot light moves in the image plane through its position, following
/// the cursor. A spot keeps the way it shines.
pub fn drag(light: &mut Light, dx: f32, dy: f32, camera: &Camera, height: f32) {
    match light {
        Light::Directional { direction, .. } => {
            let (e, a) = sun_angles(*direction);
            let (e, a) = (e - dy * DEGREES_PER_PIXEL, a + dx * DEGREES_PER_PIXEL);
            set_sun_angles(light, e, a);
        }
        Light::Point { position, .. } | Light::Spot { position, .. } => {
            let forward = camera.forward();
            let right = forward.cross(camera.up).normalize_or(Vec3::X);
            let up = right.cross(forward);
            let depth = (*position - camera.eye).dot(forward).max(1e-3);
            let per_pixel = 2.0 * depth * (camera.fov_y * 0.5).tan() / height.max(1.0);
            *position += (right * dx - up * dy) * per_pixel;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spot_angles_invert_spot_direction() {
        for (t, h) in [(30.0, 40.0), (-10.0, 216.9), (80.0, 0.0), (45.0, 300.0)] {
            let d = spot_direction(t, h);
            assert!((d.length() - 1.0).abs() < 1e-5);
            let (t2, h2) = spot_angles(d);
            assert!(
                (t - t2).abs() < 1e-3 && (h - h2).abs() < 1e-3,
                "{t},{h} -> {t2},{h2}"
            );
        }
        // Straight ahead along -Z, then tilted down: y falls.
        assert!(spot_direction(0.0, 0.0).abs_diff_eq(Vec3::NEG_Z, 1e-6));
        assert!(spot_direction(30.0, 0.0).y < 0.0);
        assert!(spot_direction(0.0, 90.0).abs_diff_eq(Vec3::X, 1e-6));
    }

    #[test]
    fn angles_invert_sun_from_angles() {
        for (e, a) in [(30.0, 40.0), (10.0, 216.9), (80.0, 0.0), (45.0, 300.0)] {
            let (e2, a2) = sun_angles(sun_direction(e, a));
            assert!(
                (e2 - e).abs() < 1e-3 && (a2 - a).abs() < 1e-3,
                "{e},{a} -> {e2},{a2}"
            );
        }
    }

    #[test]
    fn dragging_a_sun_turns_and_raises_it_within_range() {
        let mut l = Light::sun_from_angles(30.0, 40.0, 3.0);
        let cam = Camera::default();
        drag(&mut l, 10.0, -20.0, &cam, 500.0);
        let Light::Directional { direction, .. } = l else {
            panic!()
        };
        let (e, a) = sun_angles(direction);
        assert!(
            (e - 36.0).abs() < 1e-3 && (a - 43.0).abs() < 1e-3,
            "{e} {a}"
        );
        drag(&mut l, 0.0, -1e4, &cam, 500.0);
        let Light::Directional { direction, .. } = l else {
            panic!()
        };
        assert!((sun_angles(direction).0 - ELEVATION_RANGE.1).abs() < 1e-3);
    }

    #[test]
    fn dragging_a_point_light_follows_the_cursor() {
        let cam = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO);
        let mut l = Light::Point {
            radius: 0.0,
            position: Vec3::ZERO,
            color: Vec3::ONE,
            range: 10.0,
        };
        drag(&mut l, 50.0, 0.0, &cam, 500.0);
        let p = l.position().unwrap();
        assert!(p.x > 0.0 && p.y.abs() < 1e-5 && p.z.abs() < 1e-5, "{p:?}");
        // Half the view height dragged moves it by half the view's height
        // at its depth.
        let mut l2 = Light::Point {
            radius: 0.0,
            position: Vec3::ZERO,
            color: Vec3::ONE,
            range: 10.0,
        };
        drag(&mut l2, 0.0, -250.0, &cam, 500.0);
        let want = 5.0 * (cam.fov_y * 0.5).tan();
        assert!((l2.position().unwrap().y - want).abs() < 1e-4);
    }
}
