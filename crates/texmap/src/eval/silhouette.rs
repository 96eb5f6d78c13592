//! Curved silhouettes against true displaced geometry: the pixels a
//! technique covers on `sphere` and `torus` against those the finely
//! tessellated, really displaced object covers
//! ([`BuiltinScene::displaced_geometry`]), seen from several elevations.
//! Techniques that keep the polygon's outline cover the whole undisplaced
//! object; `relief-curved` (Oliveira & Policarpo 2005) discards the rays
//! that miss the relief, so its outline follows the relief's.

use super::surface::Candidate;
use crate::gpu::GpuContext;
use crate::render::{AuxImages, GpuScene, RenderSettings, Renderer};
use crate::scene::{BuiltinParams, BuiltinScene, Camera, Scene};
use crate::surface::SurfaceTechnique;
use crate::Result;
use glam::Vec3;

/// What to measure.
#[derive(Clone, Debug)]
pub struct SilhouetteEval {
    /// Square render size in pixels.
    pub size: u32,
    /// Scenes with a displaced-geometry reference (`sphere`, `torus`).
    pub scenes: Vec<BuiltinScene>,
    /// Camera elevations above the scene's horizontal plane, degrees, at
    /// the scene camera's distance from its target, looking from +Z.
    pub elevations_deg: Vec<f32>,
    pub candidates: Vec<Candidate>,
    /// How many times finer the reference is tessellated than the scene.
    pub detail: u32,
    /// Where the scenes' bakes are cached ([`crate::surface::at_load`]);
    /// `None` bakes afresh.
    pub bake_cache: Option<std::path::PathBuf>,
}

impl Default for SilhouetteEval {
    fn default() -> Self {
        SilhouetteEval {
            size: 512,
            scenes: vec![BuiltinScene::Sphere, BuiltinScene::Torus],
            elevations_deg: vec![10.0, 35.0, 60.0],
            candidates: vec![
                Candidate::new(SurfaceTechnique::RELIEF, None),
                Candidate::new(SurfaceTechnique::RELIEF_CURVED, None),
            ],
            detail: DETAIL,
            bake_cache: None,
        }
    }
}

/// The reference's tessellation: 8 × the scene's, about two texels of the
/// 512² brick map a segment.
pub const DETAIL: u32 = 8;

/// One technique, scene and view.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SilhouetteRow {
    pub scene: String,
    pub technique: String,
    pub preset: Option<String>,
    pub elevation_deg: f32,
    /// Covered pixels in both over covered pixels in either.
    pub silhouette_iou: f64,
    /// Pixels the technique covers that the displaced object does not.
    pub extra_pixels: u64,
    /// Pixels the displaced object covers that the technique does not.
    pub missing_pixels: u64,
}

/// Runs every technique on every scene and view.
pub fn evaluate(
    ctx: &GpuContext,
    settings: &SilhouetteEval,
    mut progress: impl FnMut(&str),
) -> Result<Vec<SilhouetteRow>> {
    let params = BuiltinParams::default();
    let mut renderer = Renderer::new(ctx);
    let mut rows = Vec::new();
    for &kind in &settings.scenes {
        progress(&format!("{}: displaced geometry", kind.name()));
        let Some(reference) = kind.displaced_geometry(&params, settings.detail) else {
            return Err(crate::Error::param(
                "silhouette scene",
                format!(
                    "'{}' has no displaced-geometry reference (sphere, torus)",
                    kind.name()
                ),
            ));
        };
        let reference_gpu = GpuScene::upload(ctx, &renderer, &reference)?;
        let mut scene = kind.build(&params);
        let cache = settings.bake_cache.as_deref();
        for c in &settings.candidates {
            crate::surface::at_load::bake_missing(&mut scene, c.technique, cache, &|_, _, _| {})?;
        }
        let scene_gpu = GpuScene::upload(ctx, &renderer, &scene)?;
        for &elevation in &settings.elevations_deg {
            let camera = orbit(&scene, elevation);
            progress(&format!("{}: reference at {elevation}°", kind.name()));
            let flat = Candidate::new(SurfaceTechnique::FLAT, None);
            let truth = coverage(
                ctx,
                &mut renderer,
                &reference_gpu,
                &scene,
                camera,
                &flat,
                settings.size,
            )?;
            for c in &settings.candidates {
                progress(&format!("{}: {} at {elevation}°", kind.name(), c.label()));
                let got = coverage(
                    ctx,
                    &mut renderer,
                    &scene_gpu,
                    &scene,
                    camera,
                    c,
                    settings.size,
                )?;
                rows.push(compare(kind, c, elevation, &truth, &got));
            }
        }
    }
    Ok(rows)
}

/// The scene's camera moved to `elevation_deg` above the target's
/// horizontal plane, at the same distance, looking from +Z.
fn orbit(scene: &Scene, elevation_deg: f32) -> Camera {
    let base = scene.camera.expect("built-in scenes have cameras");
    let target = base.target;
    let dist = (base.eye - target).length();
    let e = elevation_deg.to_radians();
    let eye = target + Vec3::new(0.0, e.sin(), e.cos()) * dist;
    Camera { eye, ..base }
}

fn coverage(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    gpu: &GpuScene,
    scene: &Scene,
    camera: Camera,
    candidate: &Candidate,
    size: u32,
) -> Result<Vec<bool>> {
    let mut s = RenderSettings::new(size, size, candidate.technique, camera);
    s.surface = candidate.params;
    s.lights = scene.lights.clone();
    s.ambient = scene.ambient;
    s.aux = true;
    let out = renderer.render(ctx, gpu, &s)?;
    let aux: AuxImages = out.aux.expect("aux requested");
    Ok((0..aux.normals.len()).map(|i| aux.covered(i)).collect())
}

fn compare(
    kind: BuiltinScene,
    candidate: &Candidate,
    elevation_deg: f32,
    truth: &[bool],
    got: &[bool],
) -> SilhouetteRow {
    let (mut both, mut extra, mut missing) = (0u64, 0u64, 0u64);
    for (&t, &g) in truth.iter().zip(got) {
        match (t, g) {
            (true, true) => both += 1,
            (false, true) => extra += 1,
            (true, false) => missing += 1,
            (false, false) => {}
        }
    }
    let union = both + extra + missing;
    SilhouetteRow {
        scene: kind.name().to_string(),
        technique: candidate.technique.name().to_string(),
        preset: candidate.preset.map(|p| p.name().to_string()),
        elevation_deg,
        silhouette_iou: if union == 0 {
            1.0
        } else {
            both as f64 / union as f64
        },
        extra_pixels: extra,
        missing_pixels: missing,
    }
}
