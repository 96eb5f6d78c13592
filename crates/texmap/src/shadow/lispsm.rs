//! Light-space perspective shadow maps (Wimmer, Scherzer & Purgathofer
//! 2004).
//!
//! A directional light's map is warped by a perspective frustum P whose
//! axis is the view direction projected onto the map's plane (light space's
//! y axis, [`super::view_aligned_world_to_light`]) and whose sides are
//! parallel to the light. Light rays stay parallel through P, so the warped
//! map is still an orthographic map along the light, but texels crowd
//! toward P's apex, near the viewer, where they are large on screen. With
//! the apex at distance n from the body's near side, Wimmer et al. derive
//! the n that spreads the aliasing error evenly over the view depths z_n to
//! z_f:
//!
//! n_opt = (z_n + √(z_f · z_n)) / sin γ,
//!
//! where γ is the angle between the view and light directions. As γ → 0
//! (looking along the light) n_opt → ∞ and the map is `basic`'s again.
//!
//! Cost: as one orthographic map. Artifacts: texel density varies across the
//! map (finer near the viewer, coarser far away); depth is compared in the
//! warped space, so the slope bias's world size varies with it.

use super::frustum::{with_margin, LightFrustum, DEPTH_HEADROOM};
use glam::{DMat4, DVec3, DVec4, Mat4, Vec3};

/// Below this sin γ (about 3°) the warp would be negligible and its
/// matrices ill-conditioned; the caller fits an orthographic map instead.
pub const MIN_SIN_GAMMA: f32 = 0.05;

/// Wimmer et al. 2004's optimal distance from P's apex to its near plane for
/// view depths `z_n`..`z_f` and an angle γ between view and light with
/// sine `sin_gamma`.
pub fn n_opt(z_n: f32, z_f: f32, sin_gamma: f32) -> f32 {
    (z_n + (z_f * z_n).sqrt()) / sin_gamma
}

/// The warped map around `body` (the focus body's vertices in the light
/// space of `world_to_light`, whose y axis is the projected view direction),
/// reaching toward the light up to light-space depth `caster_top` so every
/// caster above the body is drawn. `eye` is the camera in light space,
/// `z_n`..`z_f` the body's view depths. `None` when the warp degenerates
/// (`sin_gamma` below [`MIN_SIN_GAMMA`], no body, or non-finite numbers);
/// then an orthographic fit is the right map.
pub fn fit(
    world_to_light: Mat4,
    body: &[Vec3],
    caster_top: f32,
    eye: Vec3,
    (z_n, z_f): (f32, f32),
    sin_gamma: f32,
    resolution: u32,
) -> Option<LightFrustum> {
    let usable = sin_gamma >= MIN_SIN_GAMMA && z_n > 0.0 && z_f > z_n;
    if body.is_empty() || !usable {
        return None;
    }
    let pts: Vec<DVec3> = body.iter().map(|p| p.as_dvec3()).collect();
    let y_min = pts.iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
    let y_max = pts.iter().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max);
    let depth = (y_max - y_min).max(1e-6 * y_max.abs().max(1.0));
    let n = f64::from(n_opt(z_n, z_f, sin_gamma));
    let f = n + depth;
    let apex = DVec3::new(f64::from(eye.x), y_min - n, f64::from(eye.z));
    // P on q = p − apex: clip (q.x, a·q.y + b, q.z, q.y), so after the
    // divide X = q.x / q.y, Y runs from −1 at the near plane to 1 at the far
    // one, and Z = q.z / q.y keeps its order along every light ray.
    let (a, b) = ((f + n) / (f - n), -2.0 * f * n / (f - n));
    let perspective = DMat4::from_cols(
        DVec4::new(1.0, 0.0, 0.0, 0.0),
        DVec4::new(0.0, a, 0.0, 1.0),
        DVec4::new(0.0, 0.0, 1.0, 0.0),
        DVec4::new(0.0, b, 0.0, 0.0),
    ) * DMat4::from_translation(-apex);
    let warp = |p: DVec3| perspective.project_point3(p);
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    let top = f64::from(caster_top);
    for p in &pts {
        let w = warp(*p);
        lo = lo.min(w);
        hi = hi.max(w);
        // Casters above the receiver, up to the scene's top.
        hi.z = hi.z.max(warp(DVec3::new(p.x, p.y, top.max(p.z))).z);
    }
    let res = f64::from(resolution.max(2));
    let (lo_x, hi_x) = with_margin(lo.x, hi.x, resolution);
    let (lo_y, hi_y) = with_margin(lo.y, hi.y, resolution);
    let lo_z = lo.z - f64::from(DEPTH_HEADROOM) * (hi.z - lo.z);
    let spans = hi_x > lo_x && hi_y > lo_y && hi.z > lo_z;
    if !spans {
        return None;
    }
    // Warped box to clip space: X, Y to [−1, 1], Z from its top (toward the
    // light, depth 0) to its bottom (depth 1), all on homogeneous
    // coordinates so the divide by q.y stays.
    let (sx, sy, sz) = (
        2.0 / (hi_x - lo_x),
        2.0 / (hi_y - lo_y),
        1.0 / (hi.z - lo_z),
    );
    let fit = DMat4::from_cols(
        DVec4::new(sx, 0.0, 0.0, 0.0),
        DVec4::new(0.0, sy, 0.0, 0.0),
        DVec4::new(0.0, 0.0, -sz, 0.0),
        DVec4::new(
            -sx * (lo_x + hi_x) / 2.0,
            -sy * (lo_y + hi_y) / 2.0,
            sz * hi.z,
            1.0,
        ),
    );
    let light_to_clip = (fit * perspective).as_mat4();
    // The widest texel, at the far end: X's span covers q.x / q.y.
    let texel = ((hi_x - lo_x) * f).max((hi_y - lo_y) * f * f / b.abs()) / res;
    let frustum = LightFrustum::new(world_to_light, light_to_clip, texel as f32);
    frustum.is_finite().then_some(frustum)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn n_opt_follows_the_formula() {
        // γ = 90°: z_n + √(z_f z_n).
        assert!((n_opt(1.0, 100.0, 1.0) - 11.0).abs() < 1e-5);
        assert!((n_opt(1.0, 100.0, 0.5) - 22.0).abs() < 1e-4);
    }

    /// A body seen from the side: every vertex lands on the map, the body's
    /// near end (small y, by the viewer) gets more texels per metre than its
    /// far end, and depth still grows away from the light.
    #[test]
    fn warped_map_holds_the_body_and_favours_the_near_end() {
        let body: Vec<Vec3> = (0..8)
            .map(|i| {
                Vec3::new(
                    if i & 1 == 0 { -10.0 } else { 10.0 },
                    if i & 2 == 0 { 0.0 } else { 100.0 },
                    if i & 4 == 0 { -5.0 } else { 0.0 },
                )
            })
            .collect();
        let eye = Vec3::new(0.0, -1.0, 0.0);
        let f = fit(Mat4::IDENTITY, &body, 20.0, eye, (1.0, 101.0), 1.0, 1024).unwrap();
        for p in &body {
            let c = f.world_to_clip.project_point3(*p);
            assert!(c.x.abs() <= 1.0 && c.y.abs() <= 1.0, "{p} -> {c}");
            assert!((0.0..=1.0).contains(&c.z), "{p} -> {c}");
        }
        let dy = |y: f32| {
            let a = f.world_to_clip.project_point3(Vec3::new(0.0, y, -1.0));
            let b = f
                .world_to_clip
                .project_point3(Vec3::new(0.0, y + 1.0, -1.0));
            (b.y - a.y).abs()
        };
        assert!(
            dy(1.0) > 5.0 * dy(90.0),
            "near {} far {}",
            dy(1.0),
            dy(90.0)
        );
        let z = |h: f32| f.world_to_clip.project_point3(Vec3::new(3.0, 40.0, h)).z;
        assert!(
            z(10.0) < z(0.0) && z(0.0) < z(-5.0),
            "depth grows away from the light"
        );
    }

    #[test]
    fn looking_along_the_light_gives_no_warp() {
        let body = [Vec3::ZERO, Vec3::ONE];
        let eye = Vec3::new(0.0, -1.0, 0.0);
        assert!(fit(Mat4::IDENTITY, &body, 2.0, eye, (1.0, 10.0), 0.01, 512).is_none());
        assert!(fit(Mat4::IDENTITY, &[], 2.0, eye, (1.0, 10.0), 1.0, 512).is_none());
    }
}
