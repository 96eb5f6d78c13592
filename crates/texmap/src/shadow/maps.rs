//! The textures shadow maps are drawn into: depth arrays for depth filters,
//! float arrays with mips for moment filters, shaped so every backend
//! binds them as arrays.

use crate::gpu::GpuContext;

pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Layers to allocate for an array of `layers`: wgpu's GL backend guesses
/// a texture's view dimension from its shape, taking one layer for a plain
/// 2D texture and a square texture with a multiple of six layers for a cube
/// map (point lights' six faces, six splits), so array textures get at
/// least two layers there and never a multiple of six.
pub(crate) fn array_layers(ctx: &GpuContext, layers: u32) -> u32 {
    if ctx.summary.backend != "gl" {
        return layers;
    }
    let l = layers.max(2);
    if l.is_multiple_of(6) {
        l + 1
    } else {
        l
    }
}

/// A square 2D array texture for shadow data (see [`array_layers`]).
fn array_texture(
    ctx: &GpuContext,
    size: u32,
    layers: u32,
    mips: u32,
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
    label: &str,
) -> wgpu::Texture {
    ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: array_layers(ctx, layers),
        },
        mip_level_count: mips,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: usage
            | wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    })
}

pub(crate) fn depth_array(ctx: &GpuContext, size: u32, layers: u32, label: &str) -> wgpu::Texture {
    array_texture(
        ctx,
        size,
        layers,
        1,
        SHADOW_FORMAT,
        wgpu::TextureUsages::empty(),
        label,
    )
}

pub(crate) fn moment_array(
    ctx: &GpuContext,
    size: u32,
    layers: u32,
    mips: u32,
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
    label: &str,
) -> wgpu::Texture {
    array_texture(ctx, size, layers, mips, format, usage, label)
}
