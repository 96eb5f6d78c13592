//! The moment prefilter as a compute pass (`prefilter.wgsl`): the same
//! separable Gaussian as the fragment prefilter in `blur.wgsl`, and mip 1
//! with it. The raw moments are copied into a storage buffer; each
//! invocation walks down two columns, blurring each row it passes along x
//! once and the columns along y from a sliding window of rows. One
//! dispatch covers every layer.
//!
//! Cost: per texel about (2r + 2)/2 · (1 + 2r/16) buffer loads and
//! 2·(2r + 1) multiply-adds, against (r + 1)² bilinear fetches for the
//! fragment pass, plus the copy. On lavapipe that is what wins: a
//! workgroup-memory tile, the textbook GPU form, paid more for its
//! barriers than it saved (`docs/figures.md`, the moment prefilter).
//! Where it breaks: it needs compute shaders and a moment format the
//! adapter can write as a storage texture; elsewhere [`supported`] says no
//! and the fragment prefilter runs instead.

use super::shaders::{prefilter_shader, ShadowShaders};
use crate::gpu::GpuContext;
use crate::shader;
use bytemuck::{Pod, Zeroable};
use std::collections::HashMap;
use std::sync::Arc;

/// Columns an invocation covers, invocations a workgroup, and rows an
/// invocation walks (`ROWS` in the shader).
const COLUMNS: u32 = 2;
const GROUP: u32 = 64;
const ROWS: u32 = 16;

/// Whether `ctx` runs the compute prefilter into moment maps of `format`
/// (`split`: each moment stored as two halves): compute shaders, a format
/// it has a shader for, writable as a storage texture.
pub fn supported(ctx: &GpuContext, format: wgpu::TextureFormat, split: bool) -> bool {
    let compute = ctx
        .adapter
        .get_downlevel_capabilities()
        .flags
        .contains(wgpu::DownlevelFlags::COMPUTE_SHADERS);
    let features = ctx.device.features();
    let usages = if features.contains(wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES) {
        ctx.adapter
            .get_texture_format_features(format)
            .allowed_usages
    } else {
        format.guaranteed_format_features(features).allowed_usages
    };
    let known = super::shaders::PREFILTER_FORMATS.contains(&(split, format));
    compute && known && usages.contains(wgpu::TextureUsages::STORAGE_BINDING)
}

/// `RawLayout` in the shader: the raw buffer's row pitch in texels and its
/// rows a layer.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct RawLayout {
    pitch: u32,
    rows: u32,
}

/// What one set of moment maps needs to be prefiltered: the raw moments'
/// buffer and the bind group over it and the two mips written.
pub(crate) struct PrefilterTargets {
    buffer: wgpu::Buffer,
    bytes_per_row: u32,
    bind_group: wgpu::BindGroup,
    _layout: wgpu::Buffer,
}

/// The compute prefilter's pipelines for one moment format, by radius.
pub(crate) struct Prefilter {
    format: wgpu::TextureFormat,
    split: bool,
    bind_layout: wgpu::BindGroupLayout,
    layout: wgpu::PipelineLayout,
    pipelines: HashMap<u32, wgpu::ComputePipeline>,
    shaders: Option<Arc<ShadowShaders>>,
}

impl Prefilter {
    pub fn new(
        ctx: &GpuContext,
        format: wgpu::TextureFormat,
        split: bool,
        shaders: Option<Arc<ShadowShaders>>,
    ) -> Self {
        let dev = &ctx.device;
        let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty,
            count: None,
        };
        let storage = wgpu::BindingType::StorageTexture {
            access: wgpu::StorageTextureAccess::WriteOnly,
            format,
            view_dimension: wgpu::TextureViewDimension::D2Array,
        };
        let buffer = |ty| wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        };
        let bind_layout = dev.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("moment prefilter layout"),
            entries: &[
                entry(
                    0,
                    buffer(wgpu::BufferBindingType::Storage { read_only: true }),
                ),
                entry(1, storage),
                entry(2, storage),
                entry(3, buffer(wgpu::BufferBindingType::Uniform)),
            ],
        });
        let layout = dev.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("moment prefilter pipeline layout"),
            bind_group_layouts: &[Some(&bind_layout)],
            immediate_size: 0,
        });
        Prefilter {
            format,
            split,
            bind_layout,
            layout,
            pipelines: HashMap::new(),
            shaders,
        }
    }

    /// Whether `layers` layers of `size`² moments fit one storage buffer
    /// binding on `ctx` (else the fragment prefilter runs).
    pub fn fits(&self, ctx: &GpuContext, size: u32, layers: u32) -> bool {
        let limits = ctx.device.limits();
        let limit = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size);
        let bytes = self.bytes_per_row(size) as u64 * size as u64 * layers as u64;
        bytes <= limit
    }

    /// A row of the raw buffer, padded for copies.
    fn bytes_per_row(&self, size: u32) -> u32 {
        let texel = self
            .format
            .block_copy_size(None)
            .expect("moment formats are uncompressed colour");
        (size * texel).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
    }

    /// The buffer and bind group that prefilter `layers` layers of `size`²
    /// raw moments into mips 0 and 1 of `moments` (which has at least two
    /// mips and STORAGE_BINDING; see [`Self::fits`]).
    pub fn targets(
        &self,
        ctx: &GpuContext,
        moments: &wgpu::Texture,
        size: u32,
        layers: u32,
    ) -> PrefilterTargets {
        let texel = self
            .format
            .block_copy_size(None)
            .expect("moment formats are uncompressed colour");
        let bytes_per_row = self.bytes_per_row(size);
        let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("raw moment buffer"),
            size: bytes_per_row as u64 * size as u64 * layers as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let raw_layout = RawLayout {
            pitch: bytes_per_row / texel,
            rows: size,
        };
        let layout_buffer = wgpu::util::DeviceExt::create_buffer_init(
            &ctx.device,
            &wgpu::util::BufferInitDescriptor {
                label: Some("raw moment layout"),
                contents: bytemuck::bytes_of(&raw_layout),
                usage: wgpu::BufferUsages::UNIFORM,
            },
        );
        let view = |mip| {
            moments.create_view(&wgpu::TextureViewDescriptor {
                label: Some("moment prefilter view"),
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                base_mip_level: mip,
                mip_level_count: Some(1),
                base_array_layer: 0,
                array_layer_count: Some(layers),
                ..Default::default()
            })
        };
        let bind_group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("moment prefilter bind group"),
            layout: &self.bind_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&view(0)),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&view(1)),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: layout_buffer.as_entire_binding(),
                },
            ],
        });
        PrefilterTargets {
            buffer,
            bytes_per_row,
            bind_group,
            _layout: layout_buffer,
        }
    }

    /// Records the copy of `raw`'s first `layers` layers into the buffer
    /// and their blur into mips 0 and 1 (mip 1 only where `size` is even).
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        ctx: &GpuContext,
        enc: &mut wgpu::CommandEncoder,
        targets: &PrefilterTargets,
        raw: &wgpu::Texture,
        radius: u32,
        size: u32,
        layers: u32,
    ) {
        enc.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: raw,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &targets.buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(targets.bytes_per_row),
                    rows_per_image: Some(size),
                },
            },
            wgpu::Extent3d {
                width: size,
                height: size,
                depth_or_array_layers: layers,
            },
        );
        let pipeline = self.pipeline(ctx, radius);
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("moment prefilter"),
            timestamp_writes: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &targets.bind_group, &[]);
        pass.dispatch_workgroups(size.div_ceil(COLUMNS * GROUP), size.div_ceil(ROWS), layers);
    }

    fn pipeline(&mut self, ctx: &GpuContext, radius: u32) -> &wgpu::ComputePipeline {
        let (format, split, layout) = (self.format, self.split, &self.layout);
        let shaders = &self.shaders;
        self.pipelines.entry(radius).or_insert_with(|| {
            let composed = match shaders
                .as_ref()
                .and_then(|s| s.prefilter(radius, split, format))
            {
                Some(c) => c,
                None => shader::builtin(prefilter_shader(radius, split, format)),
            };
            let module = composed.create(&ctx.device);
            ctx.device
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some("moment prefilter pipeline"),
                    layout: Some(layout),
                    module: &module,
                    entry_point: Some("cs_prefilter"),
                    compilation_options: Default::default(),
                    cache: None,
                })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raw_layout_matches_wgsl() {
        for (split, format) in super::super::shaders::PREFILTER_FORMATS {
            let s = prefilter_shader(2, split, format).unwrap();
            crate::shader::assert_layout!(s, "RawLayout", RawLayout, [pitch, rows]);
        }
    }
}
