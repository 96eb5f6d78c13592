//! Frame cost of techniques measured side by side.

use crate::gpu::GpuContext;
use crate::render::{GpuScene, RenderSettings, Renderer};
use crate::scene::{Camera, Light, Scene};
use crate::Result;

use super::settings::{label, timed_frame, ShadowEval};

/// One technique's frame cost from [`compare_cost`].
#[derive(Clone, Debug, serde::Serialize)]
pub struct CostRow {
    pub technique: String,
    /// Median whole-frame GPU time (shadow passes, prefiltering, forward).
    pub gpu_ms: f64,
    /// Median GPU time of the shadow passes alone, where the adapter can
    /// write timestamps between passes.
    pub shadow_ms: Option<f64>,
    /// Median over rounds of this technique's time divided by the first
    /// technique's in the same round.
    pub ratio_to_first: f64,
}

/// GPU cost of whole frames with each technique, measured side by side:
/// every round renders one frame of each technique in turn, so slow drifts
/// of a shared machine hit all of them alike. Returns `None` where the
/// adapter has no timestamp queries.
pub fn compare_cost(
    ctx: &GpuContext,
    scene: &Scene,
    camera: Camera,
    light: Light,
    settings: &ShadowEval,
    rounds: u32,
) -> Result<Option<Vec<CostRow>>> {
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, scene)?;
    let frames: Vec<RenderSettings> = settings
        .techniques
        .iter()
        .map(|t| timed_frame(t, settings, camera, light))
        .collect::<Result<_>>()?;
    let Some(costs) = crate::eval::timing::interleaved(ctx, &mut renderer, &gpu, &frames, rounds)?
    else {
        return Ok(None);
    };
    Ok(Some(
        frames
            .iter()
            .zip(costs)
            .map(|(f, c)| CostRow {
                technique: f.shadow.map(|sh| label(&sh.technique)).unwrap_or_default(),
                gpu_ms: c.gpu_ms,
                shadow_ms: c.shadow_ms,
                ratio_to_first: c.ratio_to_first,
            })
            .collect(),
    ))
}
