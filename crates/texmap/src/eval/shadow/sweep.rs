//! One view under many suns, and the means over them.

use crate::gpu::GpuContext;
use crate::render::{GpuScene, Renderer};
use crate::scene::{Camera, Light, Scene};
use crate::{Error, Result};
use glam::Vec3;

use super::row::ShadowRow;
use super::run::{evaluate_in, View};
use super::settings::ShadowEval;

/// [`evaluate`] under a sun at `elevation_deg` from each of `count` azimuths
/// evenly spaced from 0° ([`Light::sun_from_angles`]), the rows tagged with
/// their azimuth. One view's score can hinge on how a single shadow edge
/// near the camera falls on the texel grid; the mean over many suns does
/// not.
pub fn sun_sweep(
    ctx: &GpuContext,
    scene: &Scene,
    camera: Camera,
    elevation_deg: f32,
    count: u32,
    settings: &ShadowEval,
    progress: impl FnMut(&str),
) -> Result<Vec<ShadowRow>> {
    let sun = (elevation_deg, count);
    sun_sweep_with(
        ctx,
        &mut Renderer::new(ctx),
        scene,
        camera,
        sun,
        settings,
        progress,
    )
}

/// [`sun_sweep`] with a renderer that outlives it (see [`evaluate_with`]);
/// `(elevation_deg, count)`.
pub fn sun_sweep_with(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &Scene,
    camera: Camera,
    (elevation_deg, count): (f32, u32),
    settings: &ShadowEval,
    mut progress: impl FnMut(&str),
) -> Result<Vec<ShadowRow>> {
    if count == 0 || !(elevation_deg > 0.0 && elevation_deg <= 90.0) {
        return Err(Error::param(
            "sun sweep",
            format!("{count} azimuths at {elevation_deg}° (need at least one azimuth and an elevation in (0, 90])"),
        ));
    }
    let mut rows = Vec::new();
    let gpu = GpuScene::upload(ctx, renderer, scene)?;
    for k in 0..count {
        let azimuth = 360.0 * k as f32 / count as f32;
        let view = View {
            scene,
            gpu: &gpu,
            camera,
            light: Light::sun_from_angles(elevation_deg, azimuth, 3.0),
        };
        let mut batch = evaluate_in(ctx, renderer, &view, settings, |m| {
            progress(&format!("sun azimuth {azimuth}°: {m}"))
        })?;
        for r in &mut batch {
            r.sun_azimuth_deg = Some(azimuth);
        }
        rows.extend(batch);
    }
    Ok(rows)
}

/// The mean `misclassified_pct` of `technique` over `rows` (for example a
/// [`sun_sweep`]'s), each view weighted alike and vacuous ones left out;
/// `None` without such rows.
pub fn mean_misclassified(rows: &[ShadowRow], technique: &str) -> Option<f64> {
    let v: Vec<f64> = rows
        .iter()
        .filter(|r| r.technique == technique && !r.vacuous)
        .map(|r| r.misclassified_pct)
        .collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// The elevation in degrees of a directional light travelling along
/// `direction` (90° straight down); `None` for a zero or non-finite vector.
pub fn sun_elevation_deg(direction: Vec3) -> Option<f32> {
    let d = direction.normalize_or_zero();
    (d != Vec3::ZERO).then(|| (-d.y).clamp(-1.0, 1.0).asin().to_degrees())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(technique: &str, pct: f64) -> ShadowRow {
        ShadowRow {
            technique: technique.into(),
            misclassified_pct: pct,
            ..ShadowRow::default()
        }
    }

    #[test]
    fn mean_misclassified_weighs_each_view_alike() {
        let mut rows = vec![row("basic", 2.0), row("pssm", 1.0), row("basic", 4.0)];
        assert_eq!(mean_misclassified(&rows, "basic"), Some(3.0));
        assert_eq!(mean_misclassified(&rows, "pssm"), Some(1.0));
        assert_eq!(mean_misclassified(&rows, "vsm"), None);
        // A vacuous view does not count.
        rows.push(ShadowRow {
            vacuous: true,
            ..row("basic", 0.0)
        });
        assert_eq!(mean_misclassified(&rows, "basic"), Some(3.0));
    }

    #[test]
    fn sun_elevation_inverts_sun_from_angles() {
        for (e, a) in [(30.0, 40.0), (10.0, 270.0), (89.0, 0.0)] {
            let Light::Directional { direction, .. } = Light::sun_from_angles(e, a, 1.0) else {
                unreachable!()
            };
            let got = sun_elevation_deg(direction * 7.0).unwrap();
            assert!((got - e).abs() < 1e-3, "{e}° came back as {got}°");
        }
        assert_eq!(sun_elevation_deg(Vec3::ZERO), None);
    }
}
