//! Texture upload with CPU-built mip chains.
//!
//! The chains are built by [`crate::mips`]; height maps are uploaded as
//! R16Float.

use crate::gpu::GpuContext;
use crate::image_io::fit_to_max;
use crate::mips::{downsample_height, downsample_rgba, mip_count};
use crate::scene::{HeightMap, RgbaImage};
use crate::Result;
use std::collections::HashMap;
use std::sync::Arc;

#[derive(Default)]
pub(super) struct TextureCache {
    rgba: HashMap<(usize, bool, bool), wgpu::TextureView>,
    height: HashMap<usize, wgpu::TextureView>,
    fallback: HashMap<[u8; 4], wgpu::TextureView>,
    flat_height: Option<wgpu::TextureView>,
}

fn create(
    ctx: &GpuContext,
    label: &str,
    w: u32,
    h: u32,
    mips: u32,
    format: wgpu::TextureFormat,
) -> wgpu::Texture {
    crate::gpu::objects::texture_2d(
        ctx,
        &crate::gpu::objects::Texture2d {
            label,
            size: (w, h),
            mips,
            samples: 1,
            format,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        },
    )
}

fn write_level(
    ctx: &GpuContext,
    tex: &wgpu::Texture,
    level: u32,
    w: u32,
    h: u32,
    bpp: u32,
    data: &[u8],
) {
    ctx.queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: tex,
            mip_level: level,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        data,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(w * bpp),
            rows_per_image: Some(h),
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
}

/// Uploads an RGBA8 image with a full mip chain.
pub(crate) fn upload_rgba(
    ctx: &GpuContext,
    img: &RgbaImage,
    srgb: bool,
    normal: bool,
    label: &str,
) -> wgpu::Texture {
    let (w, h) = img.dimensions();
    let mips = mip_count(w, h);
    let format = if srgb {
        wgpu::TextureFormat::Rgba8UnormSrgb
    } else {
        wgpu::TextureFormat::Rgba8Unorm
    };
    let tex = create(ctx, label, w, h, mips, format);
    let mut level_img = img.clone();
    for level in 0..mips {
        let (lw, lh) = level_img.dimensions();
        write_level(ctx, &tex, level, lw, lh, 4, level_img.as_raw());
        if level + 1 < mips {
            level_img = downsample_rgba(&level_img, srgb, normal);
        }
    }
    tex
}

/// Uploads a height map as R16Float with a full mip chain.
pub(crate) fn upload_height(ctx: &GpuContext, map: &HeightMap, label: &str) -> wgpu::Texture {
    let mips = mip_count(map.width, map.height);
    let tex = create(
        ctx,
        label,
        map.width,
        map.height,
        mips,
        wgpu::TextureFormat::R16Float,
    );
    let (mut values, mut w, mut h) = (map.values.clone(), map.width, map.height);
    for level in 0..mips {
        let halves: Vec<half::f16> = values.iter().map(|&v| half::f16::from_f32(v)).collect();
        write_level(ctx, &tex, level, w, h, 2, bytemuck::cast_slice(&halves));
        if level + 1 < mips {
            (values, w, h) = downsample_height(&values, w, h);
        }
    }
    tex
}

impl TextureCache {
    pub fn rgba(
        &mut self,
        ctx: &GpuContext,
        img: Option<&Arc<RgbaImage>>,
        srgb: bool,
        fallback: [u8; 4],
        max_dim: u32,
    ) -> Result<wgpu::TextureView> {
        let Some(img) = img else {
            return Ok(self
                .fallback
                .entry(fallback)
                .or_insert_with(|| {
                    let one = RgbaImage::from_pixel(1, 1, image::Rgba(fallback));
                    upload_rgba(ctx, &one, false, false, "fallback texture")
                        .create_view(&Default::default())
                })
                .clone());
        };
        self.rgba_as(ctx, img, srgb, !srgb, max_dim)
    }

    /// A baked map (horizon, basis, cone maps): linear data whose mips
    /// average each channel alone, unlike a normal map's.
    pub fn baked(
        &mut self,
        ctx: &GpuContext,
        img: &Arc<RgbaImage>,
        max_dim: u32,
    ) -> Result<wgpu::TextureView> {
        self.rgba_as(ctx, img, false, false, max_dim)
    }

    fn rgba_as(
        &mut self,
        ctx: &GpuContext,
        img: &Arc<RgbaImage>,
        srgb: bool,
        normal: bool,
        max_dim: u32,
    ) -> Result<wgpu::TextureView> {
        let key = (Arc::as_ptr(img) as usize, srgb, normal);
        if let Some(v) = self.rgba.get(&key) {
            return Ok(v.clone());
        }
        let fitted;
        let src: &RgbaImage = if img.width() > max_dim || img.height() > max_dim {
            fitted = fit_to_max((**img).clone(), max_dim);
            &fitted
        } else {
            img
        };
        let label = match (srgb, normal) {
            (true, _) => "colour map",
            (false, true) => "normal map",
            (false, false) => "baked map",
        };
        let view = upload_rgba(ctx, src, srgb, normal, label).create_view(&Default::default());
        self.rgba.insert(key, view.clone());
        Ok(view)
    }

    pub fn height(
        &mut self,
        ctx: &GpuContext,
        map: Option<&Arc<HeightMap>>,
        max_dim: u32,
    ) -> Result<wgpu::TextureView> {
        let Some(map) = map else {
            return Ok(self
                .flat_height
                .get_or_insert_with(|| {
                    upload_height(ctx, &HeightMap::new(1, 1, vec![0.0]), "flat height")
                        .create_view(&Default::default())
                })
                .clone());
        };
        crate::image_io::check_texture_size(map.width, map.height, max_dim)?;
        let key = Arc::as_ptr(map) as usize;
        if let Some(v) = self.height.get(&key) {
            return Ok(v.clone());
        }
        let view = upload_height(ctx, map, "height map").create_view(&Default::default());
        self.height.insert(key, view.clone());
        Ok(view)
    }
}
