//! One shadow map's matrices ([`LightFrustum`]), and the small light-space
//! helpers that every fit (focus, warps, punctual) shares: the edge margin,
//! the depth headroom, safe directions and sanitised depth ranges and
//! fields of view.

use crate::scene::Camera;
use glam::{Mat4, Vec2, Vec3};
use std::f32::consts::{FRAC_PI_2, PI};

/// The nearest view depth a fit takes.
pub(crate) const MIN_DEPTH: f32 = 1e-6;

/// The matrices of one shadow map: world → light view → light clip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightFrustum {
    /// World space to the light's right-handed view space (looking along −Z).
    pub world_to_light: Mat4,
    /// Light view space to light clip space (wgpu: depth in [0, 1]).
    pub light_to_clip: Mat4,
    /// `light_to_clip * world_to_light`, what the shadow pass and lookup use.
    pub world_to_clip: Mat4,
    /// The world-space width of one shadow-map texel at the map's resolution,
    /// the scale of a normal-offset bias. Orthographic maps: constant.
    /// Warped (lispsm) maps: the widest texel, at the far end (the lookup
    /// takes each receiver's own from the projection's Jacobian).
    /// Perspective maps: the width at distance 1 from the light; multiply by
    /// the receiver's view depth from the light.
    pub texel_world_size: f32,
}

impl LightFrustum {
    /// Builds a frustum from its two halves; `world_to_clip` is their product.
    pub fn new(world_to_light: Mat4, light_to_clip: Mat4, texel_world_size: f32) -> Self {
        LightFrustum {
            world_to_light,
            light_to_clip,
            world_to_clip: light_to_clip * world_to_light,
            texel_world_size,
        }
    }

    /// Whether every matrix entry and the texel size are finite.
    pub fn is_finite(&self) -> bool {
        self.world_to_light.is_finite()
            && self.light_to_clip.is_finite()
            && self.world_to_clip.is_finite()
            && self.texel_world_size.is_finite()
    }

    /// A world point in light clip space, after the perspective divide:
    /// inside the map when x, y are in [−1, 1] and z in [0, 1].
    pub fn world_to_clip_point(&self, p: Vec3) -> Vec3 {
        self.world_to_clip.project_point3(p)
    }
}

/// The share of an orthographic map's depth range added behind its
/// farthest receiver.
pub const DEPTH_HEADROOM: f32 = 0.01;

/// Texels left free around the receivers on each side of a fitted map, so
/// that a receiver moved by the normal offset (up to 1.5 texels by
/// default, [`super::ShadowBias`]) still lands on the map; lookups off the
/// map count as lit.
pub const EDGE_MARGIN_TEXELS: f32 = 2.0;

/// `lo..hi` grown so that [`EDGE_MARGIN_TEXELS`] of a `resolution` map lie
/// outside it on each side, in f64 (the warps' light spaces).
pub(crate) fn with_margin(lo: f64, hi: f64, resolution: u32) -> (f64, f64) {
    let res = f64::from(resolution.max(2));
    let free = (res - 2.0 * f64::from(EDGE_MARGIN_TEXELS)).max(1.0);
    let m = (hi - lo) / free * f64::from(EDGE_MARGIN_TEXELS);
    (lo - m, hi + m)
}

/// `min..max` grown so that [`EDGE_MARGIN_TEXELS`] of the map's own texels
/// lie outside it on every side.
pub(crate) fn with_edge_margin(min: Vec2, max: Vec2, res: f32) -> (Vec2, Vec2) {
    let free = (res - 2.0 * EDGE_MARGIN_TEXELS).max(1.0);
    let margin = (max - min) / free * EDGE_MARGIN_TEXELS;
    (min - margin, max + margin)
}

/// The camera's world_to_view, or a look along its forward direction from a
/// finite eye with a safe up when the camera cannot give a finite one (eye
/// equal to target, non-finite fields).
pub(crate) fn camera_world_to_view(camera: &Camera) -> Mat4 {
    let world_to_view = camera.world_to_view();
    if world_to_view.is_finite() {
        return world_to_view;
    }
    let forward = unit_direction(camera.target - camera.eye, Vec3::NEG_Z);
    Mat4::look_to_rh(
        finite_or_zero(camera.eye),
        forward,
        least_parallel_axis(forward),
    )
}

pub(crate) fn finite_or_zero(v: Vec3) -> Vec3 {
    if v.is_finite() {
        v
    } else {
        Vec3::ZERO
    }
}

/// The unit direction a light travels; straight down when `direction` is
/// zero or not finite.
pub(crate) fn light_direction(direction: Vec3) -> Vec3 {
    unit_direction(direction, Vec3::NEG_Y)
}

/// `v` normalised, or `fallback` when it is zero or not finite. Scaled first
/// so huge and tiny vectors normalise too.
pub(crate) fn unit_direction(v: Vec3, fallback: Vec3) -> Vec3 {
    let scale = v.abs().max_element();
    if scale > 0.0 && scale.is_finite() {
        (v / scale).normalize_or(fallback)
    } else {
        fallback
    }
}

/// The world axis least parallel to `dir`: a safe up vector.
pub(crate) fn least_parallel_axis(dir: Vec3) -> Vec3 {
    let a = dir.abs();
    if a.x <= a.y && a.x <= a.z {
        Vec3::X
    } else if a.y <= a.z {
        Vec3::Y
    } else {
        Vec3::Z
    }
}

/// The narrowest and widest fields of view a perspective fit takes, and
/// what a non-finite one becomes.
const MIN_FOV_Y: f32 = 1e-3;
const MAX_FOV_Y: f32 = PI - 1e-3;
const FALLBACK_FOV_Y: f32 = FRAC_PI_2;
/// The farthest view depth a fit takes.
pub(crate) const MAX_DEPTH: f32 = 1e9;

/// `frustum` if it is finite, otherwise a unit box around the light origin
/// (only reached for absurd inputs such as coordinates near f32::MAX).
pub(crate) fn finite_or_fallback(frustum: LightFrustum, resolution: u32) -> LightFrustum {
    if frustum.is_finite() {
        return frustum;
    }
    let world_to_light = if frustum.world_to_light.is_finite() {
        frustum.world_to_light
    } else {
        Mat4::IDENTITY
    };
    let unit = Mat4::orthographic_rh(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0);
    LightFrustum::new(world_to_light, unit, 2.0 / resolution.max(1) as f32)
}

/// A field of view in [MIN_FOV_Y, MAX_FOV_Y].
pub(crate) fn sane_fov(fov_y: f32) -> f32 {
    if fov_y.is_finite() {
        fov_y.clamp(MIN_FOV_Y, MAX_FOV_Y)
    } else {
        FALLBACK_FOV_Y
    }
}

/// A slice depth range with 0 < near <= far <= MAX_DEPTH.
pub(crate) fn sane_slice(near: f32, far: f32) -> (f32, f32) {
    let near = if near.is_finite() && near > 0.0 {
        near.clamp(MIN_DEPTH, MAX_DEPTH)
    } else {
        MIN_DEPTH
    };
    let far = if far.is_nan() {
        near
    } else {
        far.clamp(near, MAX_DEPTH)
    };
    (near, far)
}

/// A perspective depth range with 0 < near < far.
pub(crate) fn sane_perspective_range(near: f32, far: f32) -> (f32, f32) {
    let (near, far) = sane_slice(near, far);
    if far > near {
        (near, far)
    } else {
        (near, near * 2.0)
    }
}
