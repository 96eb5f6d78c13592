//! The perspective shadow maps of point and spot lights: a spot's one
//! frustum, a point light's six cube faces and the depth range both use.

use super::frustum::{
    finite_or_fallback, finite_or_zero, least_parallel_axis, light_direction, sane_fov,
    sane_perspective_range, LightFrustum,
};
use crate::scene::Aabb;
use glam::{Mat4, Vec3};
use std::f32::consts::FRAC_PI_2;

/// The cube-map faces of a point light in wgpu's layer order +X, −X, +Y, −Y,
/// +Z, −Z: (look direction, up).
const CUBE_FACES: [(Vec3, Vec3); 6] = [
    (Vec3::X, Vec3::NEG_Y),
    (Vec3::NEG_X, Vec3::NEG_Y),
    (Vec3::Y, Vec3::Z),
    (Vec3::NEG_Y, Vec3::NEG_Z),
    (Vec3::Z, Vec3::NEG_Y),
    (Vec3::NEG_Z, Vec3::NEG_Y),
];

/// The perspective shadow map of a spot light at `position` shining along
/// `direction`, with a square `fov_y` (radians) cone and depth range
/// `near`..`far` (sanitised: near > 0, far > near). `texel_world_size` is the
/// width of a texel of a `resolution`-texel map at distance 1.
pub fn perspective_light(
    position: Vec3,
    direction: Vec3,
    fov_y: f32,
    near: f32,
    far: f32,
    resolution: u32,
) -> LightFrustum {
    let forward = light_direction(direction);
    let eye = finite_or_zero(position);
    let world_to_light = Mat4::look_to_rh(eye, forward, least_parallel_axis(forward));
    let fov_y = sane_fov(fov_y);
    let (near, far) = sane_perspective_range(near, far);
    let light_to_clip = Mat4::perspective_rh(fov_y, 1.0, near, far);
    let texel = 2.0 * (fov_y * 0.5).tan() / resolution.max(1) as f32;
    finite_or_fallback(
        LightFrustum::new(world_to_light, light_to_clip, texel),
        resolution,
    )
}

/// The six 90° cube-map faces of a point light at `position`, in wgpu's layer
/// order +X, −X, +Y, −Y, +Z, −Z, laid out so that a `texture_depth_cube`
/// lookup with the direction from the light finds the texel each face drew
/// (the y axis is flipped for that, which mirrors the image: draw the faces
/// with the opposite front face, or no culling). `texel_world_size` is the
/// width of a texel of a `resolution`-texel face at distance 1.
pub fn point_light_faces(
    position: Vec3,
    near: f32,
    far: f32,
    resolution: u32,
) -> [LightFrustum; 6] {
    let eye = finite_or_zero(position);
    let (near, far) = sane_perspective_range(near, far);
    let flip_y = Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0));
    let light_to_clip = flip_y * Mat4::perspective_rh(FRAC_PI_2, 1.0, near, far);
    let texel = 2.0 / resolution.max(1) as f32;
    CUBE_FACES.map(|(forward, up)| {
        let world_to_light = Mat4::look_to_rh(eye, forward, up);
        finite_or_fallback(
            LightFrustum::new(world_to_light, light_to_clip, texel),
            resolution,
        )
    })
}

/// The cube face (index into [`point_light_faces`]) that holds direction
/// `d` from a point light: its major axis, +X, −X, +Y, −Y, +Z, −Z; ties go
/// to the earlier axis. `cube_face` in lookup.wgsl mirrors it.
pub fn cube_face(d: Vec3) -> usize {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        if d.x > 0.0 {
            0
        } else {
            1
        }
    } else if a.y >= a.z {
        if d.y > 0.0 {
            2
        } else {
            3
        }
    } else if d.z > 0.0 {
        4
    } else {
        5
    }
}

/// The depth range of a perspective shadow map from `position`: out to the
/// farthest corner of `bounds` or `range`, whichever is nearer, and in to a
/// thousandth of that (Depth32Float keeps ample precision at that ratio).
pub fn perspective_range(position: Vec3, range: f32, bounds: &Aabb) -> (f32, f32) {
    let mut far = if bounds.is_empty() {
        range
    } else {
        bounds
            .corners()
            .iter()
            .map(|c| (*c - position).length())
            .fold(0.0, f32::max)
    };
    if range.is_finite() && range > 0.0 {
        far = far.min(range);
    }
    let far = if far.is_finite() && far > 0.0 {
        far
    } else {
        1.0
    };
    (far * 1e-3, far)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spot_light_sees_along_its_axis() {
        let position = Vec3::new(1.0, 5.0, -2.0);
        let direction = Vec3::new(0.0, -1.0, 0.2);
        let frustum = perspective_light(position, direction, 60f32.to_radians(), 0.5, 50.0, 1024);
        let c = frustum.world_to_clip_point(position + direction.normalize() * 10.0);
        assert!(
            c.truncate().length() < 1e-4 && c.z > 0.0 && c.z < 1.0,
            "{c}"
        );
        assert!((frustum.texel_world_size - 2.0 * 30f32.to_radians().tan() / 1024.0).abs() < 1e-7);
        let degenerate = perspective_light(Vec3::NAN, Vec3::ZERO, f32::NAN, 0.0, -1.0, 0);
        assert!(degenerate.is_finite());
    }

    /// wgpu's cube lookup: (face, s, t) for a direction, t = 0 at the top row.
    fn cube_lookup(r: Vec3) -> (usize, f32, f32) {
        let a = r.abs();
        let (face, sc, tc, ma) = if a.x >= a.y && a.x >= a.z {
            if r.x > 0.0 {
                (0, -r.z, -r.y, a.x)
            } else {
                (1, r.z, -r.y, a.x)
            }
        } else if a.y >= a.z {
            if r.y > 0.0 {
                (2, r.x, r.z, a.y)
            } else {
                (3, r.x, -r.z, a.y)
            }
        } else if r.z > 0.0 {
            (4, r.x, -r.y, a.z)
        } else {
            (5, -r.x, -r.y, a.z)
        };
        (face, (sc / ma + 1.0) * 0.5, (tc / ma + 1.0) * 0.5)
    }

    #[test]
    fn point_light_faces_match_cube_lookups() {
        let position = Vec3::new(-2.0, 1.0, 4.0);
        let faces = point_light_faces(position, 0.1, 100.0, 256);
        let mut seen = [false; 6];
        for i in 0..200 {
            let t = i as f32 * 0.731;
            let r = Vec3::new(
                t.sin() * 3.0,
                (t * 1.7).cos() * 2.0,
                (t * 0.3).sin() * 4.0 - 0.5,
            );
            let (face, s, tex_t) = cube_lookup(r);
            seen[face] = true;
            let ndc = faces[face].world_to_clip_point(position + r);
            let (want_x, want_y) = (s * 2.0 - 1.0, 1.0 - tex_t * 2.0);
            assert!(
                (ndc.x - want_x).abs() < 1e-4 && (ndc.y - want_y).abs() < 1e-4,
                "{r}: face {face} {ndc}"
            );
            assert!(ndc.z > 0.0 && ndc.z < 1.0);
        }
        assert!(seen.iter().all(|&s| s), "{seen:?}");
        assert!(point_light_faces(Vec3::INFINITY, f32::NAN, 0.0, 0)
            .iter()
            .all(|f| f.is_finite()));
    }

    #[test]
    fn the_cube_face_chosen_holds_the_direction() {
        let light = Vec3::new(1.0, 2.0, -3.0);
        let faces = point_light_faces(light, 0.01, 100.0, 512);
        let mut state = 12345u32;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state as f32 / u32::MAX as f32 * 2.0 - 1.0
        };
        for _ in 0..2000 {
            let d = Vec3::new(next(), next(), next()) * 50.0;
            if d.length() < 0.1 {
                continue;
            }
            let ndc = faces[cube_face(d)].world_to_clip_point(light + d);
            assert!(
                ndc.x.abs() <= 1.0 + 1e-4
                    && ndc.y.abs() <= 1.0 + 1e-4
                    && (0.0..=1.0).contains(&ndc.z),
                "{d} -> face {} at {ndc}",
                cube_face(d)
            );
        }
    }
}
