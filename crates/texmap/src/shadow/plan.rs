//! Where a frame's shadow maps look, on the CPU: the split depths and one
//! light frustum per map layer, each warp dispatched here. The shadow pass
//! draws what this plans, and `eval aliasing` studies it without a GPU.

use super::warps::{PunctualWarp, WarpOutcome};
use super::{focus, modes, punctual, split_distances, ShadowSettings};
use crate::scene::{Aabb, Camera, Light};
use crate::Result;
use glam::Vec3;

/// A spot's shadow frustum is this much wider than its cone.
const SPOT_FOV_MARGIN: f32 = 1.05;
/// The widest spot frustum (170°): wider cones lose their rim.
const SPOT_MAX_FOV: f32 = 2.967;

/// Where a frame's shadow maps look: the split depths and one light frustum
/// per layer, as [`super::pass::ShadowPass::prepare`] draws them. Pure CPU work, so
/// evaluations can study the maps' parameterisation without a GPU.
#[derive(Clone, Debug)]
pub struct MapPlan {
    /// View depths C_0..C_m of the splits ([near, far] for one map).
    pub cuts: Vec<f32>,
    pub frusta: Vec<focus::LightFrustum>,
    /// (position, far, kind) of a perspective light; kind is one of
    /// [`modes`]' `LIGHT_*`.
    pub perspective: (Vec3, f32, u32),
    /// A point or spot light's one map drawn in the camera's
    /// post-perspective space (psm), compared in map depth.
    pub projective: bool,
    /// Maps whose warp degenerated and fell back to the unwarped fit.
    pub warp_fallbacks: u32,
    /// What became of each map's warp.
    pub warps: Vec<WarpOutcome>,
}

/// The [`MapPlan`] of `settings` for `camera` (image aspect `aspect`) over a
/// scene with bounds `bounds` and per-object boxes `objects`, lit by
/// `light`. Errors where the technique needs a directional light and
/// `light` is not one.
pub fn plan_maps(
    settings: &ShadowSettings,
    camera: &Camera,
    aspect: f32,
    bounds: &Aabb,
    objects: &[Aabb],
    light: &Light,
) -> Result<MapPlan> {
    let t = settings.technique;
    let res = settings.resolution;
    let (near, far) = view_range(camera, bounds);
    let cuts: Vec<f32> = match t.splits {
        Some((n, scheme)) => split_distances(near, far, n, scheme)?,
        None => vec![near, far],
    };
    if t.needs_directional_light() && !matches!(light, Light::Directional { .. }) {
        return Err(crate::Error::Unsupported(format!(
            "{} with a point or spot light (splits and warps follow a directional light; use {})",
            t.name(),
            super::filters::names_prose()
        )));
    }
    let mut perspective = (Vec3::ZERO, 0.0, modes::LIGHT_DIRECTIONAL);
    let mut warps = Vec::new();
    if let (Some(fit), Some(position)) = (t.warp.punctual_fit(), light.position()) {
        let (_, far) = punctual::perspective_range(position, light_range(light), bounds);
        let kind = match light {
            Light::Point { .. } => modes::LIGHT_POINT,
            _ => modes::LIGHT_SPOT,
        };
        let body = focus::view_body(camera, aspect, (cuts[0], cuts[1]), bounds, objects);
        let slice = focus::view_slice(camera, aspect, (cuts[0], cuts[1]), bounds);
        let input = PunctualWarp {
            camera,
            position,
            body: &body,
            slice: &slice,
            scene_bounds: bounds,
            resolution: res,
            psm: settings.psm,
        };
        if let Some((frustum, outcome)) = fit(&input) {
            return Ok(MapPlan {
                cuts,
                frusta: vec![frustum],
                perspective: (position, far, kind),
                projective: true,
                warp_fallbacks: 0,
                warps: vec![outcome],
            });
        }
        warps.push(WarpOutcome::FellBack);
    }
    let frusta: Vec<focus::LightFrustum> = match *light {
        Light::Directional { direction, .. } => (0..t.layers() as usize)
            .map(|i| {
                let (frustum, outcome) = focus::focus_split_warped(
                    camera,
                    aspect,
                    (cuts[i], cuts[i + 1]),
                    bounds,
                    objects,
                    direction,
                    res,
                    settings.stabilize,
                    (t.warp, settings.psm),
                );
                warps.push(outcome);
                frustum
            })
            .collect(),
        Light::Spot {
            position,
            direction,
            range,
            outer_angle,
            ..
        } => {
            let (near, far) = punctual::perspective_range(position, range, bounds);
            perspective = (position, far, modes::LIGHT_SPOT);
            // A little wider than the cone, so filters at its rim stay inside.
            let fov = (2.0 * outer_angle * SPOT_FOV_MARGIN).min(SPOT_MAX_FOV);
            vec![punctual::perspective_light(
                position, direction, fov, near, far, res,
            )]
        }
        Light::Point {
            position, range, ..
        } => {
            let (near, far) = punctual::perspective_range(position, range, bounds);
            perspective = (position, far, modes::LIGHT_POINT);
            punctual::point_light_faces(position, near, far, res).to_vec()
        }
    };
    Ok(MapPlan {
        cuts,
        frusta,
        perspective,
        projective: false,
        warp_fallbacks: warps
            .iter()
            .filter(|w| **w == WarpOutcome::FellBack)
            .count() as u32,
        warps,
    })
}

fn light_range(light: &Light) -> f32 {
    match *light {
        Light::Point { range, .. } | Light::Spot { range, .. } => range,
        Light::Directional { .. } => f32::INFINITY,
    }
}

/// The camera's depth range clamped to the scene: splits are placed over the
/// part of the view that can hold receivers.
fn view_range(camera: &Camera, bounds: &Aabb) -> (f32, f32) {
    if bounds.is_empty() {
        return (camera.near, camera.far);
    }
    let view = camera.world_to_view();
    let mut far_needed = 0f32;
    for c in bounds.corners() {
        far_needed = far_needed.max(-(view.transform_point3(c)).z);
    }
    let far = far_needed.clamp(camera.near * 2.0, camera.far);
    (camera.near, far)
}

/// How the shadow passes place casters that have a height map.
///
/// Height-field techniques show points up to the height scale below the
/// polygon; if the shadow pass drew the polygon itself, those points would
/// be shadowed by their own surface. So for displacing techniques such
/// casters are pushed along their normals to the bottom of their relief
/// volume (self-occlusion inside the relief is the technique's own
/// self-shadowing), and drawn as they are otherwise.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CasterOffset {
    /// The frame's technique displaces.
    pub relief: bool,
    /// The frame's height scale for every material; `None`: each
    /// material's own.
    pub height_scale: Option<f32>,
}

impl CasterOffset {
    /// `LightView.caster` in the depth and moment passes.
    pub(super) fn uniform(&self) -> [f32; 4] {
        let relief = if self.relief { 1.0 } else { 0.0 };
        [relief, self.height_scale.unwrap_or(-1.0), 0.0, 0.0]
    }
}

/// What the camera and scene are for one frame's shadow maps.
pub struct ShadowView<'a> {
    pub camera: &'a Camera,
    /// The image's width over its height.
    pub aspect: f32,
    pub bounds: &'a Aabb,
    /// Each object's world box (splits focus on the objects inside them).
    pub objects: &'a [Aabb],
    pub light: &'a Light,
    pub casters: CasterOffset,
    /// The farthest [`CasterOffset`] moves a caster from its geometry, world
    /// units: the caster cull grows every box by it.
    pub caster_pad: f32,
    /// The pixels drawn are the ones `camera` sees, so casters that cannot
    /// shadow its view slices are dropped ([`super::cull`]); `false` where
    /// another camera reads maps fitted to this one.
    pub receivers_in_view: bool,
}
