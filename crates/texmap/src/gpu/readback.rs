//! Copying textures back to the CPU (rows padded to 256 bytes).

use super::GpuContext;
use crate::{Error, Result};

/// Bytes per row rounded up to wgpu's copy alignment.
pub fn padded_bytes_per_row(width: u32, bytes_per_texel: u32) -> u32 {
    let unpadded = width * bytes_per_texel;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    unpadded.div_ceil(align) * align
}

/// Reads mip 0, layer 0 of a 2D texture into tightly packed rows.
pub fn read_texture(
    ctx: &GpuContext,
    texture: &wgpu::Texture,
    bytes_per_texel: u32,
) -> Result<Vec<u8>> {
    let mut out = read_textures(ctx, &[(texture, bytes_per_texel)], |_, rows| rows.to_vec())?;
    Ok(out.pop().expect("one texture read"))
}

/// Reads mip 0, layer 0 of each 2D texture (with its bytes per texel),
/// one submission and one wait for them all, and hands `take` each one's
/// index and tightly packed rows (the mapped memory itself where its rows
/// need no padding), returning what it makes of them.
pub fn read_textures<R>(
    ctx: &GpuContext,
    textures: &[(&wgpu::Texture, u32)],
    mut take: impl FnMut(usize, &[u8]) -> R,
) -> Result<Vec<R>> {
    let mut enc = ctx
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback"),
        });
    let buffers: Vec<(wgpu::Buffer, u32)> = textures
        .iter()
        .map(|&(texture, bytes_per_texel)| {
            let padded = padded_bytes_per_row(texture.width(), bytes_per_texel);
            (copy_to_buffer(ctx, &mut enc, texture, padded), padded)
        })
        .collect();
    ctx.queue.submit([enc.finish()]);
    let (tx, rx) = std::sync::mpsc::channel();
    for (buffer, _) in &buffers {
        let tx = tx.clone();
        buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
    }
    drop(tx);
    ctx.check()?;
    for _ in &buffers {
        rx.recv()
            .map_err(|_| Error::Gpu("readback was never mapped".into()))?
            .map_err(|e| Error::Gpu(format!("readback map failed: {e}")))?;
    }
    let mut out = Vec::with_capacity(textures.len());
    for (i, (&(texture, bytes_per_texel), (buffer, padded))) in
        textures.iter().zip(&buffers).enumerate()
    {
        let row = (texture.width() * bytes_per_texel) as usize;
        let h = texture.height() as usize;
        let data = buffer
            .slice(..)
            .get_mapped_range()
            .map_err(|e| Error::Gpu(format!("readback map failed: {e}")))?;
        let padded = *padded as usize;
        out.push(if padded == row {
            take(i, &data[..row * h])
        } else {
            let mut packed = Vec::with_capacity(row * h);
            for y in 0..h {
                packed.extend_from_slice(&data[y * padded..y * padded + row]);
            }
            take(i, &packed)
        });
        drop(data);
        buffer.unmap();
    }
    Ok(out)
}

/// Records a copy of `texture`'s mip 0, layer 0 into a new mappable buffer
/// with rows `padded` bytes apart.
fn copy_to_buffer(
    ctx: &GpuContext,
    enc: &mut wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    padded: u32,
) -> wgpu::Buffer {
    let (w, h) = (texture.width(), texture.height());
    let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: padded as u64 * h as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    enc.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(h),
            },
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
    buffer
}
