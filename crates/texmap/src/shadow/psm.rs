//! Perspective shadow maps (Stamminger & Drettakis 2002).
//!
//! The map is drawn in the camera's post-perspective space (PPS), where
//! objects near the viewer are large, so they get more texels. The camera's
//! projection turns the light into one of three kinds, read off the sign of
//! its homogeneous w in PPS (the light's depth in front of the eye):
//!
//! * a directional light from in front of the camera (w > 0) becomes a
//!   point light at its vanishing point, beyond the far plane;
//! * one from behind (w < 0) becomes an *inverted* point light: its rays
//!   converge on the vanishing point, the light comes from the far side, so
//!   the map is drawn with a projection from that point and depth runs the
//!   other way (the nearest to the real light is the farthest from the
//!   point);
//! * a light parallel to the image plane (w = 0) stays directional and gets
//!   an orthographic map in PPS;
//! * a point light on the camera plane (w = 0) becomes directional alike,
//!   one in front of it a point light and one behind it an inverted one.
//!
//! **Virtual camera shift** (Kozlov 2004). Casters behind the camera can
//! shadow what it sees, but PPS folds everything behind the eye plane past
//! infinity. For the shadow pass only, the eye slides back along the view
//! until every caster that can shadow the view is in front of it, with its
//! nearest one at least [`PsmParams::near_ratio`] of the farthest receiver's
//! depth: the slide also bounds how strongly the map is warped.
//!
//! **Focus.** The map is fitted to the PPS image of the focus body (the
//! visible parts of the objects), not to the unit cube, and its depth range
//! to that image and the casters' images.
//!
//! **Depth.** Depth is stored as 1/t (t the distance from the PPS light
//! along the map's axis), which the rasteriser interpolates exactly; the
//! normal offset and slope bias act in the map's own space, where the
//! comparison happens: the lookup sizes the normal offset from the
//! projection's Jacobian at each receiver, so texels of every size get the
//! same offset in texels.
//!
//! **Fallback.** Where the warp degenerates (an orthographic camera, the
//! light's vanishing point inside or beside the body's image so the map
//! would need a field of view near 180°, non-finite numbers) [`fit`]
//! returns `None` and the caller fits the orthographic map.
//!
//! Cost: as `basic`, one depth pass. Artifacts: texel density follows the
//! camera's, so lights from behind or grazing the view get little gain;
//! with the light near the view direction the map degenerates to the
//! fallback.

use super::frustum::{with_margin, LightFrustum, DEPTH_HEADROOM};
use crate::scene::Camera;
use glam::{DMat4, DVec3, DVec4, Vec3, Vec4};

/// How the light looks in post-perspective space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightCase {
    /// A point light (directional light from the front, or a point light in
    /// front of the eye).
    Point,
    /// An inverted point light: rays converge (directional light from
    /// behind, or a point light behind the eye).
    InvertedPoint,
    /// Still directional (light parallel to the image plane, or a point
    /// light on the camera plane).
    Directional,
}

/// The tunable part of the fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PsmParams {
    /// The virtual camera's nearest caster or receiver depth over its
    /// farthest receiver depth, at least (Kozlov 2004's slide back): 0.001
    /// is almost Stamminger & Drettakis's unshifted map, 1 an orthographic
    /// one. Chosen on `city` against the ray-traced reference (see
    /// [`DEFAULT_NEAR_RATIO`]).
    pub near_ratio: f32,
}

/// See [`PsmParams::near_ratio`]. Measured on `city` (`eval shadow
/// --sun-azimuths 8`, mean misclassified over eight suns at 30°; basic
/// 10.66%): 0.003 gave 0.74% (one view fell back), 0.01 0.54%, 0.03 0.98%,
/// 0.1 2.19%, 0.2 3.57%, 0.35 5.01%. At 0.01 the truck town's scored view
/// reads 1.02% (basic 5.05%).
pub const DEFAULT_NEAR_RATIO: f32 = 0.01;

impl Default for PsmParams {
    fn default() -> Self {
        PsmParams {
            near_ratio: DEFAULT_NEAR_RATIO,
        }
    }
}

/// Past this distance from the body's image, in radii of the images of the
/// body and casters, a PPS point light is treated as directional (its rays
/// are parallel to within 1/1000 over them and its projection would be
/// ill-conditioned).
const FAR_LIGHT_RADII: f64 = 1e3;
/// The widest half-angle of a PPS light's frustum (tan 80°): beyond it the
/// light's vanishing point is too close to the image and the map falls back.
const MAX_HALF_TAN: f64 = 5.67;

/// A fitted perspective shadow map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PsmFit {
    pub frustum: LightFrustum,
    pub case: LightCase,
    /// How far the virtual camera slid back from the real one (world units).
    pub shift: f32,
}

/// The light as a homogeneous world point: the way toward a directional
/// light with w = 0, a point light's position with w = 1.
pub fn homogeneous_light(toward_light: Option<Vec3>, position: Option<Vec3>) -> Vec4 {
    match (position, toward_light) {
        (Some(p), _) => p.extend(1.0),
        (None, Some(d)) => d.normalize_or(Vec3::Y).extend(0.0),
        (None, None) => Vec4::new(0.0, 1.0, 0.0, 0.0),
    }
}

/// The perspective shadow map of `light` (homogeneous world point, as
/// [`homogeneous_light`]) around the focus body `body` (world points),
/// deep enough to hold `casters` (world points whose hull holds every
/// caster, [`super::body::caster_region`]), for `camera`. `None` where the
/// warp degenerates: the caller falls back to the orthographic fit.
pub fn fit(
    camera: &Camera,
    body: &[Vec3],
    casters: &[Vec3],
    light: Vec4,
    resolution: u32,
    params: PsmParams,
) -> Option<PsmFit> {
    if camera.orthographic.is_some() || body.is_empty() {
        return None;
    }
    let eye = camera.eye.as_dvec3();
    let forward = (camera.target - camera.eye).as_dvec3().try_normalize()?;
    let depth = |p: &Vec3| (p.as_dvec3() - eye).dot(forward);
    let body_far = body.iter().map(depth).fold(f64::NEG_INFINITY, f64::max);
    let nearest = body
        .iter()
        .chain(casters)
        .map(depth)
        .fold(f64::INFINITY, f64::min);
    if !(body_far.is_finite() && nearest.is_finite() && body_far > 0.0) {
        return None;
    }
    // The slide s: (nearest + s) >= k (body_far + s).
    let k = f64::from(params.near_ratio.clamp(1e-3, 0.999));
    let shift = ((k * body_far - nearest) / (1.0 - k)).max(0.0);
    let virtual_eye = eye - forward * shift;
    let up = least_parallel(forward);
    let world_to_view = DMat4::look_to_rh(virtual_eye, forward, up);
    let (n, f) = {
        let d = body.iter().map(|p| depth(p) + shift);
        let (lo, hi) = d.fold((f64::INFINITY, 0f64), |(lo, hi), z| (lo.min(z), hi.max(z)));
        (lo.max(hi * 1e-6), hi)
    };
    let f = f.max(n * (1.0 + 1e-6));
    // PPS: X = x_v, Y = y_v, Z = a·z + b, W = z with z = −view z the depth
    // in front of the eye; the body's depths n..f map to Z/W in [0, 1].
    let (a, b) = (f / (f - n), -f * n / (f - n));
    let view_to_pps = DMat4::from_cols(
        DVec4::new(1.0, 0.0, 0.0, 0.0),
        DVec4::new(0.0, 1.0, 0.0, 0.0),
        DVec4::new(0.0, 0.0, -a, -1.0),
        DVec4::new(0.0, 0.0, b, 0.0),
    );
    let world_to_pps = view_to_pps * world_to_view;
    let pps = |p: &Vec3| {
        let h = world_to_pps * p.as_dvec3().extend(1.0);
        (h.w > 0.0).then(|| h.truncate() / h.w)
    };
    let body_pps: Vec<DVec3> = body.iter().map(pps).collect::<Option<_>>()?;
    let casters_pps: Vec<DVec3> = casters.iter().map(pps).collect::<Option<_>>()?;
    let light_pps = world_to_pps * light.as_dvec4();
    let (lo, hi) = bounds(&body_pps);
    let centre = (lo + hi) * 0.5;
    // Rays count as parallel only if they are over the casters too.
    let radius = body_pps
        .iter()
        .chain(&casters_pps)
        .map(|q| q.distance(centre))
        .fold(1e-12, f64::max);
    let toward = light_pps.truncate() - light_pps.w * centre;
    if toward.length().is_nan() || toward.length() <= 0.0 {
        return None;
    }
    let far_light = light_pps.w.abs() * FAR_LIGHT_RADII * radius < toward.length();
    let (pps_to_light, light_to_clip, case) = if far_light {
        let (v, c) = orthographic_in_pps(
            toward.normalize(),
            centre,
            &body_pps,
            &casters_pps,
            resolution,
        )?;
        (v, c, LightCase::Directional)
    } else {
        let position = light_pps.truncate() / light_pps.w;
        let inverted = light_pps.w < 0.0;
        let (v, c) = perspective_in_pps(
            position,
            centre,
            inverted,
            &body_pps,
            &casters_pps,
            resolution,
        )?;
        let case = if inverted {
            LightCase::InvertedPoint
        } else {
            LightCase::Point
        };
        (v, c, case)
    };
    let world_to_light = pps_to_light * world_to_pps;
    let world_to_clip = light_to_clip * world_to_light;
    let texel = widest_texel(&world_to_clip, body, resolution);
    let frustum = LightFrustum::new(
        world_to_light.as_mat4(),
        light_to_clip.as_mat4(),
        texel as f32,
    );
    let holds_body = body.iter().all(|p| {
        let c = frustum.world_to_clip.project_point3(*p);
        let h = frustum.world_to_clip * p.extend(1.0);
        h.w > 0.0
            && c.x.abs() <= 1.0 + 1e-3
            && c.y.abs() <= 1.0 + 1e-3
            && (-1e-3..=1.0 + 1e-3).contains(&c.z)
    });
    (frustum.is_finite() && texel > 0.0 && holds_body).then_some(PsmFit {
        frustum,
        case,
        shift: shift as f32,
    })
}

fn bounds(points: &[DVec3]) -> (DVec3, DVec3) {
    points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    )
}

fn least_parallel(d: DVec3) -> DVec3 {
    let a = d.abs();
    if a.x <= a.y && a.x <= a.z {
        DVec3::X
    } else if a.y <= a.z {
        DVec3::Y
    } else {
        DVec3::Z
    }
}

/// A PPS light still directional, toward `toward`: an orthographic map
/// along it around the body's image, reaching toward the light to the
/// casters' images. Returns (pps_to_light, light_to_clip).
fn orthographic_in_pps(
    toward: DVec3,
    centre: DVec3,
    body: &[DVec3],
    casters: &[DVec3],
    resolution: u32,
) -> Option<(DMat4, DMat4)> {
    let view = DMat4::look_to_rh(centre, -toward, least_parallel(toward));
    let body_ls: Vec<DVec3> = body.iter().map(|p| view.transform_point3(*p)).collect();
    let (lo, hi) = bounds(&body_ls);
    let top = casters
        .iter()
        .map(|p| view.transform_point3(*p).z)
        .fold(hi.z, f64::max);
    let (x0, x1) = with_margin(lo.x, hi.x, resolution);
    let (y0, y1) = with_margin(lo.y, hi.y, resolution);
    let bottom = lo.z - DEPTH_HEADROOM as f64 * (top - lo.z);
    if !(x1 > x0 && y1 > y0 && top > bottom) {
        return None;
    }
    Some((view, DMat4::orthographic_rh(x0, x1, y0, y1, -top, -bottom)))
}

/// A PPS point light at `position` (inverted: rays converge on it and the
/// light comes from beyond the body): a projection from it around the
/// body's image, depth as 1/t from the real light's side to the farthest
/// receiver. Returns (pps_to_light, light_to_clip).
fn perspective_in_pps(
    position: DVec3,
    centre: DVec3,
    inverted: bool,
    body: &[DVec3],
    casters: &[DVec3],
    resolution: u32,
) -> Option<(DMat4, DMat4)> {
    let axis = (centre - position).try_normalize()?;
    let view = DMat4::look_to_rh(position, axis, least_parallel(axis));
    let mut window = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    let (mut body_t_lo, mut body_t_hi) = (f64::INFINITY, 0f64);
    for p in body {
        let v = view.transform_point3(*p);
        let t = -v.z;
        if t.is_nan() || t <= 0.0 {
            return None;
        }
        let s = DVec3::new(v.x / t, v.y / t, 0.0);
        if s.x.abs().max(s.y.abs()) > MAX_HALF_TAN {
            return None;
        }
        window = (window.0.min(s), window.1.max(s));
        body_t_lo = body_t_lo.min(t);
        body_t_hi = body_t_hi.max(t);
    }
    let caster_t: Vec<f64> = casters
        .iter()
        .map(|p| -view.transform_point3(*p).z)
        .collect();
    // In u = 1/t: `light_u` is the real light's side, `far_u` the side of
    // the farthest receiver, with headroom past it.
    let (light_u, receiver_u) = if inverted {
        let t = caster_t.iter().copied().fold(body_t_hi, f64::max);
        (1.0 / t, 1.0 / body_t_lo)
    } else {
        let t = caster_t.iter().copied().fold(body_t_lo, f64::min);
        if t.is_nan() || t <= 0.0 {
            return None;
        }
        (1.0 / t, 1.0 / body_t_hi)
    };
    let far_u = receiver_u + DEPTH_HEADROOM as f64 * (receiver_u - light_u);
    let span = far_u - light_u;
    if !(span.abs() > 0.0 && span.is_finite()) {
        return None;
    }
    let (x0, x1) = with_margin(window.0.x, window.1.x, resolution);
    let (y0, y1) = with_margin(window.0.y, window.1.y, resolution);
    if !(x1 > x0 && y1 > y0) {
        return None;
    }
    // On light-view (x, y, z, w) with t_h = −z: clip x = sx·x + ox·t_h, …,
    // depth = (u − light_u) / span with u = w / t_h, so clip z =
    // (w − light_u·t_h) / span and clip w = t_h.
    let (sx, sy) = (2.0 / (x1 - x0), 2.0 / (y1 - y0));
    let (ox, oy) = (-(x1 + x0) / (x1 - x0), -(y1 + y0) / (y1 - y0));
    let light_to_clip = DMat4::from_cols(
        DVec4::new(sx, 0.0, 0.0, 0.0),
        DVec4::new(0.0, sy, 0.0, 0.0),
        DVec4::new(-ox, -oy, light_u / span, -1.0),
        DVec4::new(0.0, 0.0, 1.0 / span, 0.0),
    );
    Some((view, light_to_clip))
}

/// The world width of the widest texel over `points`: from the rows of
/// the projection's Jacobian, as the lookup computes it per receiver.
fn widest_texel(world_to_clip: &DMat4, points: &[Vec3], resolution: u32) -> f64 {
    let m = world_to_clip.transpose();
    let (rx, ry, rw) = (m.x_axis, m.y_axis, m.w_axis);
    points
        .iter()
        .map(|p| {
            let h = p.as_dvec3().extend(1.0);
            let (qx, qy, qw) = (rx.dot(h), ry.dot(h), rw.dot(h));
            let g =
                |r: DVec4, q: f64| (r.truncate() - (q / qw) * rw.truncate()).length() / qw.abs();
            2.0 / (f64::from(resolution.max(1)) * g(rx, qx).min(g(ry, qy)).max(1e-300))
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests;
