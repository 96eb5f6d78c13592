//! One frame's UV error against true displaced geometry, for the viewer's
//! live error: the technique's final UV per pixel against the UV of the
//! scene's relief drawn as real geometry
//! ([`crate::scene::BuiltinScene::displaced_geometry`]) from the same camera,
//! as `eval surface` compares them, in texels of the height map. Unlike
//! `eval surface` it scores every pixel both frames cover, not only those
//! over a central tile.

use super::surface::{percentile, texel_distance};
use crate::gpu::GpuContext;
use crate::render::{AuxImages, DebugView, GpuScene, RenderSettings, Renderer};
use crate::surface::SurfaceTechnique;
use crate::{Error, Result};
use glam::Vec2;

/// The UV error of one frame.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct UvScore {
    /// Pixels both frames cover (the ones scored).
    pub pixels: usize,
    pub mean_texels: f64,
    pub p95_texels: f64,
    pub max_texels: f64,
    /// Pixels only one of the frames covers, over those either covers.
    pub coverage_mismatch_pct: f64,
}

/// Scores `test` against `reference` (aux images of the same size); `texels`
/// is the height map's size, UVs wrap at 1.
pub fn score(reference: &AuxImages, test: &AuxImages, texels: (u32, u32)) -> Result<UvScore> {
    if (reference.width, reference.height) != (test.width, test.height) {
        return Err(Error::param(
            "reference",
            format!(
                "{}x{} for a {}x{} frame",
                reference.width, reference.height, test.width, test.height
            ),
        ));
    }
    let size = Vec2::new(texels.0.max(1) as f32, texels.1.max(1) as f32);
    let (mut either, mut one) = (0usize, 0usize);
    let mut errors = Vec::new();
    for i in 0..test.surface.len() {
        let (r, t) = (reference.covered(i), test.covered(i));
        either += usize::from(r || t);
        one += usize::from(r != t);
        if r && t {
            let (a, b) = (reference.surface[i], test.surface[i]);
            errors.push(texel_distance(
                Vec2::new(a[0], a[1]),
                Vec2::new(b[0], b[1]),
                size,
            ));
        }
    }
    errors.sort_by(f32::total_cmp);
    let mean = errors.iter().map(|&e| e as f64).sum::<f64>() / errors.len().max(1) as f64;
    Ok(UvScore {
        pixels: errors.len(),
        mean_texels: mean,
        p95_texels: percentile(&errors, 0.95),
        max_texels: errors.last().map_or(f64::NAN, |&e| e as f64),
        coverage_mismatch_pct: 100.0 * one as f64 / either.max(1) as f64,
    })
}

/// Draws `settings` of `test` and the same view of `reference` (the
/// scene's displaced geometry, drawn flat and unshadowed) with the
/// evaluation targets, and scores the first against the second.
pub fn score_frame(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    test: &GpuScene,
    reference: &GpuScene,
    settings: &RenderSettings,
    texels: (u32, u32),
) -> Result<UvScore> {
    let mut s = settings.clone();
    s.aux = true;
    s.debug_view = DebugView::Off;
    let tested = renderer.render(ctx, test, &s)?.aux.expect("aux requested");
    s.technique = SurfaceTechnique::FLAT;
    s.shadow = None;
    let truth = renderer
        .render(ctx, reference, &s)?
        .aux
        .expect("aux requested");
    score(&truth, &tested, texels)
}
