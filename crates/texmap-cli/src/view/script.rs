//! Scripted runs (`--screenshot PNG --frames N`) and screenshots: reading
//! the window's image back and saving it.

use std::path::PathBuf;
use texmap::gpu::GpuContext;

/// Draw `frames` frames, save the window to `path`, exit.
#[derive(Clone, Debug)]
pub struct Script {
    pub path: PathBuf,
    pub frames: u32,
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
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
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
