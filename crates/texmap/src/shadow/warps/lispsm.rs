//! `lispsm`: light-space perspective shadow maps (Wimmer, Scherzer &
//! Purgathofer 2004). Each directional map gets a perspective along the
//! view direction projected onto the map, its near plane at n_opt, fitted
//! around the split's focus bodies; the math is in [`crate::shadow::lispsm`].
//! Costs nothing at lookup; degenerates to the orthographic fit where the
//! view looks along the light. Not for point or spot lights.

use super::{SunWarp, WarpDescriptor, WarpOutcome};
use crate::about::About;
use crate::shadow::descriptor::{ShadowDescriptor, ShadowPart};
use crate::shadow::frustum::{
    camera_world_to_view, finite_or_zero, light_direction, unit_direction, LightFrustum, MIN_DEPTH,
};
use glam::Vec3;

pub static LISPSM: WarpDescriptor = WarpDescriptor {
    part: ShadowDescriptor {
    about: About {
        name: "lispsm",
        description: "light-space perspective shadow maps: a perspective warp along the view",
        citation: "Wimmer, Scherzer & Purgathofer 2004",
        cost: "as basic; the fit warps the map with a perspective in light space",
        artifacts: "texel density varies across the map; degenerates to basic when the view looks along the light",
    },
    part: ShadowPart::Warp,
    needs_directional_light: true,
    params: &[],
    },
    sun: Some(fit_sun),
    punctual: None,
};

/// The warped map around the bodies, their view depths as z_n..z_f.
fn fit_sun(w: &SunWarp<'_>) -> Option<(LightFrustum, WarpOutcome)> {
    let camera = w.camera;
    let world_to_view = camera_world_to_view(camera);
    let depths = w.body.iter().map(|p| -world_to_view.transform_point3(*p).z);
    let (z_n, z_f) = depths.fold((f32::INFINITY, 0f32), |(lo, hi), d| (lo.min(d), hi.max(d)));
    let z_n = z_n.max(MIN_DEPTH).max(camera.near.min(z_f * 0.5));
    let view = unit_direction(camera.target - camera.eye, Vec3::NEG_Z);
    let sin_gamma = view.cross(light_direction(w.direction)).length();
    let body_ls: Vec<Vec3> = w
        .body
        .iter()
        .map(|p| w.world_to_light.transform_point3(*p))
        .collect();
    let eye = w.world_to_light.transform_point3(finite_or_zero(camera.eye));
    let frustum = crate::shadow::lispsm::fit(
        w.world_to_light,
        &body_ls,
        w.scene_in_light.max.z,
        eye,
        (z_n, z_f),
        sin_gamma,
        w.resolution,
    )?;
    Some((frustum, WarpOutcome::Lispsm))
}
