//! `psm`: perspective shadow maps (Stamminger & Drettakis 2002), with the
//! virtual camera's slide after Kozlov 2004. The map is drawn in the
//! camera's post-perspective space, where the light becomes a point, an
//! inverted point or stays directional; the math is in
//! [`crate::shadow::psm`]. Costs nothing at lookup; gains little for lights
//! from behind and falls back to the unwarped fit where the light's
//! vanishing point nears the image. Works under every light.

use super::{PunctualWarp, SunWarp, WarpDescriptor, WarpOutcome};
use crate::about::About;
use crate::shadow::descriptor::{ShadowDescriptor, ShadowPart};
use crate::shadow::frustum::{light_direction, LightFrustum};
use crate::shadow::param::{Access, ShadowParam, ShadowParamKind};
use crate::shadow::psm::{fit, homogeneous_light};

pub static NEAR: ShadowParam = ShadowParam {
    flag: "psm-near",
    doc: "psm: the virtual camera's nearest caster depth over its farthest receiver depth, at least; the camera slides back to reach it (Kozlov 2004). Smaller warps harder.",
    kind: ShadowParamKind::Number {
        min: 0.001,
        max: 1.0,
        open_max: true,
    },
    default: "0.01",
    access: Access::Settings,
};

pub static PSM: WarpDescriptor = WarpDescriptor {
    part: ShadowDescriptor {
    about: About {
        name: "psm",
        description: "perspective shadow maps: the map drawn in the camera's post-perspective space",
        citation: "Stamminger & Drettakis 2002; virtual camera shift after Kozlov 2004",
        cost: "as basic; the fit projects the light through the camera",
        artifacts: "little gain for lights from behind; falls back to basic where the light's vanishing point nears the image",
    },
    part: ShadowPart::Warp,
    needs_directional_light: false,
    params: &[&NEAR],
    },
    sun: Some(fit_sun),
    punctual: Some(fit_punctual),
};

/// The sun's map: the light at infinity, its casters from the slice.
fn fit_sun(w: &SunWarp<'_>) -> Option<(LightFrustum, WarpOutcome)> {
    let light = homogeneous_light(Some(-light_direction(w.direction)), None);
    let casters = crate::shadow::body::caster_region(w.slice, w.scene_bounds, light);
    let f = fit(w.camera, w.body, &casters, light, w.resolution, w.psm)?;
    Some((f.frustum, WarpOutcome::Psm(f.case)))
}

/// A point or spot light's one map, in the camera's post-perspective space.
fn fit_punctual(w: &PunctualWarp<'_>) -> Option<(LightFrustum, WarpOutcome)> {
    let light = homogeneous_light(None, Some(w.position));
    let casters = crate::shadow::body::caster_region(w.slice, w.scene_bounds, light);
    let f = fit(w.camera, w.body, &casters, light, w.resolution, w.psm)?;
    Some((f.frustum, WarpOutcome::Psm(f.case)))
}
