//! GPU cost, measured one way for every caller (`eval shadow`, `eval
//! surface`, the gallery, the examples and `bench`): whole-frame timestamps
//! from [`Renderer::frame_times`], frames interleaved round by round so
//! that a noisy machine slows every candidate alike, medians and per-round
//! ratios to the first frame.

use crate::gpu::GpuContext;
use crate::render::{GpuScene, RenderSettings, Renderer};
use crate::Result;

/// One frame's measured cost.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FrameCost {
    /// Median whole-frame GPU time.
    pub gpu_ms: f64,
    /// Median time of the shadow maps, where timestamps can split it off.
    pub shadow_ms: Option<f64>,
    /// Median over rounds of this frame's time over the first frame's.
    pub ratio_to_first: f64,
}

/// Renders each of `frames` once to warm up, then `rounds` times in turn,
/// timing each; `None` where the adapter has no timestamp queries.
pub fn interleaved(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &GpuScene,
    frames: &[RenderSettings],
    rounds: u32,
) -> Result<Option<Vec<FrameCost>>> {
    if !ctx.features.timestamp_query || frames.is_empty() {
        return Ok(None);
    }
    let frames: Vec<RenderSettings> = frames
        .iter()
        .map(|s| RenderSettings {
            timing: true,
            ..s.clone()
        })
        .collect();
    // Warm-up: pipelines, shadow maps and moment targets.
    for s in &frames {
        renderer.render_unread(ctx, scene, s)?;
    }
    let mut times = vec![Vec::new(); frames.len()];
    let mut shadow_times = vec![Vec::new(); frames.len()];
    let mut ratios = vec![Vec::new(); frames.len()];
    for _ in 0..rounds.max(1) {
        let mut round = Vec::new();
        for (i, s) in frames.iter().enumerate() {
            let (Some(ms), shadow_ms) = renderer.render_unread(ctx, scene, s)? else {
                return Ok(None);
            };
            round.push(ms);
            shadow_times[i].extend(shadow_ms);
        }
        for (i, ms) in round.iter().enumerate() {
            times[i].push(*ms);
            ratios[i].push(ms / round[0].max(1e-9));
        }
    }
    Ok(Some(
        (0..frames.len())
            .map(|i| FrameCost {
                gpu_ms: median(&mut times[i]).unwrap_or(0.0),
                shadow_ms: median(&mut shadow_times[i]),
                ratio_to_first: median(&mut ratios[i]).unwrap_or(1.0),
            })
            .collect(),
    ))
}

fn median(v: &mut [f64]) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}
