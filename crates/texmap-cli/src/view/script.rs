//! Scripted runs (`--screenshot PNG --frames N`) and screenshots: reading
//! the window's image back and saving it.

use std::path::PathBuf;
use texmap::gpu::GpuContext;

/// Draw `frames` frames, save the window to `path`, exit.
#[derive(Clone, Debug)]
pub struct Script {
    pub path: PathBuf,
    pub frames: u32,
    /// Time a `render` of the left view after each frame.
    pub versus_render: bool,
    /// Also save the bare 3D view here at the end.
    pub bare_path: Option<PathBuf>,
}

/// Rounds of `--versus-render` left out while pipelines are built.
pub const VERSUS_WARMUP: usize = 2;

/// One `--versus-render` round: a viewer frame and the same view drawn
/// as `render` draws it, each split into wall-clock phases (ms).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Round {
    pub view_ms: f64,
    /// Frame start to the scene's submit: bookkeeping, acquiring the
    /// surface texture, recording (on the one frame in eight that writes
    /// timestamps, also reading them, which waits for the GPU; medians
    /// leave those out).
    pub view_lead_ms: f64,
    /// The scene's submit to the GPU going idle; the UI's CPU work and its
    /// pass fall inside.
    pub view_gpu_ms: f64,
    /// The present call alone, the GPU already idle: handing the image to
    /// the window system.
    pub present_ms: f64,
    pub render_ms: f64,
    pub render: texmap::render::RenderPhases,
}

/// The viewer's frame rate over the render loop's, from the rounds after
/// the warm-up: (median, p10, p90, rounds).
pub fn versus_ratio(rounds: &[Round]) -> Option<(f64, f64, f64, usize)> {
    let mut r: Vec<f64> = rounds
        .iter()
        .skip(VERSUS_WARMUP)
        .map(|r| r.render_ms / r.view_ms.max(1e-9))
        .collect();
    if r.is_empty() {
        return None;
    }
    r.sort_by(f64::total_cmp);
    let q = |p: f64| r[((r.len() - 1) as f64 * p).round() as usize];
    Some((q(0.5), q(0.1), q(0.9), r.len()))
}

/// The phases of the median rounds, side by side: where the viewer's frame
/// and the loop's render spend their time. Each side is one round's, the
/// one with the median total, so that its phases add up to its total
/// (medians of each phase apart need not: with a few rounds and a slow one
/// among them they read 34.7 ms of parts against a 49.4 ms frame).
pub fn versus_phases(rounds: &[Round]) -> Option<String> {
    let rounds = rounds.get(VERSUS_WARMUP..).filter(|r| !r.is_empty())?;
    let v = median_round(rounds, |r| r.view_ms);
    let r = median_round(rounds, |r| r.render_ms);
    Some(format!(
        "view {:.1} ms = lead {:.2} + GPU {:.1} + present {:.2} + other {:.2}; \
         render {:.1} ms = encode {:.2} + GPU {:.1} + readback {:.2} (the median rounds)",
        v.view_ms,
        v.view_lead_ms,
        v.view_gpu_ms,
        v.present_ms,
        v.view_ms - v.view_lead_ms - v.view_gpu_ms - v.present_ms,
        r.render_ms,
        r.render.encode_ms,
        r.render.wait_ms,
        r.render.readback_ms,
    ))
}

/// The round whose `total` is the median (of an even count, the upper of
/// the two middle ones, as [`median`] takes).
fn median_round(rounds: &[Round], total: fn(&Round) -> f64) -> Round {
    let mut sorted = rounds.to_vec();
    sorted.sort_by(|a, b| total(a).total_cmp(&total(b)));
    sorted[sorted.len() / 2]
}

/// The per-round differences, viewer minus render loop, phase by phase
/// (medians of the paired differences, steadier than differences of
/// medians).
pub fn versus_differences(rounds: &[Round]) -> Option<String> {
    let rounds = rounds.get(VERSUS_WARMUP..).filter(|r| !r.is_empty())?;
    let m = |f: fn(&Round) -> f64| median(&rounds.iter().map(f).collect::<Vec<_>>());
    Some(format!(
        "viewer minus render per round: frame {:+.2} ms = lead {:+.2} + GPU {:+.2} + present over readback {:+.2} (medians)",
        m(|r| r.view_ms - r.render_ms),
        m(|r| r.view_lead_ms - r.render.encode_ms),
        m(|r| r.view_gpu_ms - r.render.wait_ms),
        m(|r| r.present_ms - r.render.readback_ms),
    ))
}

/// An offscreen copy of the window, for screenshots: the surface itself may
/// not allow copies (GL surfaces offer only RENDER_ATTACHMENT).
pub fn capture_target(
    ctx: &GpuContext,
    format: wgpu::TextureFormat,
    (w, h): (u32, u32),
) -> wgpu::Texture {
    texmap::gpu::objects::texture_2d(
        ctx,
        &texmap::gpu::objects::Texture2d {
            label: "viewer screenshot",
            size: (w, h),
            mips: 1,
            samples: 1,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST,
        },
    )
}

/// Reads a capture target back as RGBA (BGRA formats swapped).
pub fn read_capture(
    ctx: &GpuContext,
    t: &wgpu::Texture,
) -> anyhow::Result<texmap::scene::RgbaImage> {
    let mut bytes = texmap::gpu::readback::read_texture(ctx, t, 4)?;
    if matches!(
        t.format(),
        wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
    ) {
        for px in bytes.chunks_exact_mut(4) {
            px.swap(0, 2);
        }
    }
    texmap::scene::RgbaImage::from_raw(t.width(), t.height(), bytes)
        .ok_or_else(|| anyhow::anyhow!("screenshot: readback has the wrong size"))
}

/// A file name for an interactive screenshot: `texmap-<kind>-<unix time>.png`
/// in the working directory.
pub fn default_path(kind: &str) -> PathBuf {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    PathBuf::from(format!("texmap-{kind}-{secs}.png"))
}

/// Median of a sample (0 when empty).
pub fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s[s.len() / 2]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn versus_ratio_skips_the_warm_up_and_is_render_over_view() {
        let round = |view_ms, render_ms| Round {
            view_ms,
            render_ms,
            ..Default::default()
        };
        // Warm-up rounds are far off and must not count.
        let mut rounds = vec![round(1000.0, 1.0); VERSUS_WARMUP];
        rounds.extend([round(100.0, 90.0), round(100.0, 100.0), round(100.0, 110.0)]);
        let (median, p10, p90, n) = versus_ratio(&rounds).unwrap();
        assert_eq!(n, 3);
        assert!((median - 1.0).abs() < 1e-12);
        assert!((p10 - 0.9).abs() < 1e-12 && (p90 - 1.1).abs() < 1e-12);
        assert_eq!(versus_ratio(&rounds[..VERSUS_WARMUP]), None);
    }

    #[test]
    fn versus_phases_are_the_median_rounds_after_the_warm_up() {
        let round = |k: f64| Round {
            view_ms: 10.0 * k,
            view_lead_ms: k,
            view_gpu_ms: 7.0 * k,
            present_ms: k,
            render_ms: 9.0 * k,
            render: texmap::render::RenderPhases {
                encode_ms: 0.5 * k,
                wait_ms: 8.0 * k,
                readback_ms: 0.5 * k,
            },
        };
        let mut rounds = vec![round(100.0); VERSUS_WARMUP];
        assert_eq!(versus_phases(&rounds), None);
        rounds.extend([round(1.0), round(2.0), round(3.0)]);
        let line = versus_phases(&rounds).unwrap();
        assert_eq!(
            line,
            "view 20.0 ms = lead 2.00 + GPU 14.0 + present 2.00 + other 2.00; \
             render 18.0 ms = encode 1.00 + GPU 16.0 + readback 1.00 (the median rounds)"
        );
        assert_eq!(
            versus_differences(&rounds).unwrap(),
            "viewer minus render per round: frame +2.00 ms = lead +1.00 + GPU -2.00 + present over readback +1.00 (medians)"
        );
    }

    #[test]
    fn versus_phases_add_up_to_their_frame() {
        // One round waits on the GPU, one on the lead: each phase's median
        // is the short one, the frames' median a long one.
        let round = |lead: f64, gpu: f64| Round {
            view_ms: lead + gpu,
            view_lead_ms: lead,
            view_gpu_ms: gpu,
            render_ms: lead + gpu,
            render: texmap::render::RenderPhases {
                encode_ms: lead,
                wait_ms: gpu,
                readback_ms: 0.0,
            },
            ..Default::default()
        };
        let mut rounds = vec![round(0.0, 0.0); VERSUS_WARMUP];
        rounds.extend([round(1.0, 10.0), round(9.0, 10.0), round(1.0, 30.0)]);
        let line = versus_phases(&rounds).unwrap();
        assert_eq!(
            line,
            "view 19.0 ms = lead 9.00 + GPU 10.0 + present 0.00 + other 0.00; \
             render 19.0 ms = encode 9.00 + GPU 10.0 + readback 0.00 (the median rounds)"
        );
    }
}
