//! The attachments the renderer owns (MSAA colour, depth, the evaluation
//! targets), the render pass over them and their read-back.

use super::settings::{AuxImages, RenderOutput, RenderPhases, RenderSettings};
use crate::gpu::{readback, GpuContext};
use crate::{Error, Result};

/// The surface evaluation target holds f32 values as raw bits: 32-bit
/// integer targets are renderable on every backend (GL's llvmpipe cannot
/// render to Rgba32Float), and the bits read back are the shader's floats.
/// Colour target format: 8-bit sRGB, so shading happens in linear space.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
pub(super) const SURFACE_AUX_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

pub(super) const NORMALS_AUX_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// What the renderer's own attachments are made for.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) struct AttachmentKey {
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) samples: u32,
    pub(super) aux: bool,
    pub(super) format: wgpu::TextureFormat,
}

pub(super) fn attachment_key(s: &RenderSettings, format: wgpu::TextureFormat) -> AttachmentKey {
    AttachmentKey {
        width: s.width,
        height: s.height,
        samples: if s.aux { 1 } else { s.msaa },
        aux: s.aux,
        format,
    }
}

/// The attachments the renderer owns: MSAA colour, depth and the
/// evaluation targets. The colour target is the caller's.
pub(super) struct Targets {
    pub(super) msaa_color: Option<wgpu::Texture>,
    pub(super) depth: wgpu::Texture,
    pub(super) aux: Option<(wgpu::Texture, wgpu::Texture)>,
}

pub(super) fn target(
    ctx: &GpuContext,
    label: &str,
    w: u32,
    h: u32,
    samples: u32,
    format: wgpu::TextureFormat,
    copy: bool,
) -> wgpu::Texture {
    let mut usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
    if copy {
        usage |= wgpu::TextureUsages::COPY_SRC;
    }
    crate::gpu::objects::texture_2d(
        ctx,
        &crate::gpu::objects::Texture2d {
            label,
            size: (w, h),
            mips: 1,
            samples,
            format,
            usage,
        },
    )
}

impl Targets {
    pub(super) fn new(ctx: &GpuContext, k: &AttachmentKey) -> Self {
        let (w, h, samples) = (k.width, k.height, k.samples);
        let msaa_color = (samples > 1)
            .then(|| target(ctx, "msaa colour target", w, h, samples, k.format, false));
        let depth = target(ctx, "depth target", w, h, samples, DEPTH_FORMAT, false);
        let aux = k.aux.then(|| {
            (
                target(ctx, "surface aux target", w, h, 1, SURFACE_AUX_FORMAT, true),
                target(ctx, "normals aux target", w, h, 1, NORMALS_AUX_FORMAT, true),
            )
        });
        Targets {
            msaa_color,
            depth,
            aux,
        }
    }

    /// The depth prepass: the depth target alone, cleared and kept for the
    /// pass that shades after it.
    pub(super) fn begin_depth_prepass<'e>(
        &self,
        enc: &'e mut wgpu::CommandEncoder,
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> wgpu::RenderPass<'e> {
        let depth_view = self.depth.create_view(&Default::default());
        enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("depth prepass"),
            color_attachments: &[],
            depth_stencil_attachment: Some(crate::gpu::objects::cleared_depth(
                &depth_view,
                wgpu::StoreOp::Store,
            )),
            timestamp_writes,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }

    /// The forward pass: colour (and the evaluation targets) cleared, depth
    /// cleared, or kept from the prepass `after_prepass`.
    pub(super) fn begin_pass<'e>(
        &self,
        enc: &'e mut wgpu::CommandEncoder,
        color_view: &wgpu::TextureView,
        clear: [f64; 4],
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
        after_prepass: bool,
    ) -> wgpu::RenderPass<'e> {
        let view = |t: &wgpu::Texture| t.create_view(&Default::default());
        let msaa_view = self.msaa_color.as_ref().map(view);
        let clear_color = wgpu::Color {
            r: clear[0],
            g: clear[1],
            b: clear[2],
            a: clear[3],
        };
        let ops = |c: wgpu::Color| wgpu::Operations {
            load: wgpu::LoadOp::Clear(c),
            store: wgpu::StoreOp::Store,
        };
        let mut attachments = vec![Some(match &msaa_view {
            Some(ms) => wgpu::RenderPassColorAttachment {
                view: ms,
                depth_slice: None,
                resolve_target: Some(color_view),
                ops: ops(clear_color),
            },
            None => wgpu::RenderPassColorAttachment {
                view: color_view,
                depth_slice: None,
                resolve_target: None,
                ops: ops(clear_color),
            },
        })];
        let aux_views: Vec<wgpu::TextureView> = match &self.aux {
            Some((a, b)) => vec![view(a), view(b)],
            None => vec![],
        };
        for v in &aux_views {
            attachments.push(Some(wgpu::RenderPassColorAttachment {
                view: v,
                depth_slice: None,
                resolve_target: None,
                ops: ops(wgpu::Color::TRANSPARENT),
            }));
        }
        let depth_view = view(&self.depth);
        let mut depth = crate::gpu::objects::cleared_depth(&depth_view, wgpu::StoreOp::Discard);
        if after_prepass {
            depth.depth_ops = Some(wgpu::Operations {
                load: wgpu::LoadOp::Load,
                store: wgpu::StoreOp::Discard,
            });
        }
        enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("forward pass"),
            color_attachments: &attachments,
            depth_stencil_attachment: Some(depth),
            timestamp_writes,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }

    /// Reads `color` (Rgba8) and the evaluation targets back.
    pub(super) fn read(&self, ctx: &GpuContext, color: &wgpu::Texture) -> Result<RenderOutput> {
        let (w, h) = (color.width(), color.height());
        let mut textures = vec![(color, 4)];
        if let Some((surface, normals)) = &self.aux {
            textures.extend([(surface, 16), (normals, 8)]);
        }
        let mut read = readback::read_textures(ctx, &textures, |i, rows| match i {
            0 => Readback::Color(rows.to_vec()),
            1 => Readback::Texels(bytemuck::pod_collect_to_vec(rows)),
            _ => Readback::Texels(halves_to_f32(rows)),
        })?
        .into_iter();
        let Some(Readback::Color(bytes)) = read.next() else {
            unreachable!("the colour is read first")
        };
        let color = image::RgbaImage::from_raw(w, h, bytes)
            .ok_or_else(|| Error::Gpu("colour readback has the wrong size".into()))?;
        let aux = match (read.next(), read.next()) {
            (Some(Readback::Texels(surface)), Some(Readback::Texels(normals))) => Some(AuxImages {
                width: w,
                height: h,
                surface,
                normals,
            }),
            _ => None,
        };
        Ok(RenderOutput {
            color,
            aux,
            gpu_ms: None,
            shadow_ms: None,
            shadow: None,
            phases: RenderPhases::default(),
        })
    }
}

/// One target read back: the colour's bytes, or an evaluation target's
/// texels as floats.
enum Readback {
    Color(Vec<u8>),
    Texels(Vec<[f32; 4]>),
}

/// Rgba16Float texels as f32s, converted in bulk (F16C where the CPU has it).
fn halves_to_f32(rows: &[u8]) -> Vec<[f32; 4]> {
    let halves: std::borrow::Cow<[half::f16]> = match bytemuck::try_cast_slice(rows) {
        Ok(h) => h.into(),
        Err(_) => bytemuck::pod_collect_to_vec(rows).into(),
    };
    let mut out = vec![[0.0f32; 4]; halves.len() / 4];
    half::slice::HalfFloatSliceExt::convert_to_f32_slice(
        &halves[..out.len() * 4],
        bytemuck::cast_slice_mut(&mut out),
    );
    out
}
