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
}

/// Rounds of `--versus-render` left out while pipelines are built.
pub const VERSUS_WARMUP: usize = 2;

/// The viewer's frame rate over the render loop's, from (viewer frame ms,
/// render ms) rounds after the warm-up: (median, p10, p90, rounds).
pub fn versus_ratio(rounds: &[(f64, f64)]) -> Option<(f64, f64, f64, usize)> {
    let mut r: Vec<f64> = rounds
        .iter()
        .skip(VERSUS_WARMUP)
        .map(|&(view, render)| render / view.max(1e-9))
        .collect();
    if r.is_empty() {
        return None;
    }
    r.sort_by(f64::total_cmp);
    let q = |p: f64| r[((r.len() - 1) as f64 * p).round() as usize];
    Some((q(0.5), q(0.1), q(0.9), r.len()))
}

/// An offscreen copy of the window, for screenshots: the surface itself may
/// not allow copies (GL surfaces offer only RENDER_ATTACHMENT).
pub fn capture_target(
    ctx: &GpuContext,
    format: wgpu::TextureFormat,
    (w, h): (u32, u32),
) -> wgpu::Texture {
    ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("viewer screenshot"),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::COPY_SRC
            | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    })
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
        // Warm-up rounds are far off and must not count.
        let mut rounds = vec![(1000.0, 1.0); VERSUS_WARMUP];
        rounds.extend([(100.0, 90.0), (100.0, 100.0), (100.0, 110.0)]);
        let (median, p10, p90, n) = versus_ratio(&rounds).unwrap();
        assert_eq!(n, 3);
        assert!((median - 1.0).abs() < 1e-12);
        assert!((p10 - 0.9).abs() < 1e-12 && (p90 - 1.1).abs() < 1e-12);
        assert_eq!(versus_ratio(&rounds[..VERSUS_WARMUP]), None);
    }
}
