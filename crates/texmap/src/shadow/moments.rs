//! Variance and exponential variance shadow maps on the GPU: the moment
//! pass, the Gaussian prefilter and the mip chain, so the forward shader
//! can sample the moments with trilinear filtering and apply Chebyshev's
//! bound.
//!
//! By default the prefilter and the mips are fullscreen fragment passes
//! that read through a bilinear sampler; with
//! [`super::MomentPrefilter::Compute`] the prefilter runs as one compute
//! pass where the adapter allows it and the map holds at most two moments
//! ([`super::prefilter`], which also makes mip 1). Along each axis a
//! (2r + 1)-tap Gaussian takes 2⌈r/2⌉ + 1 fetches, two neighbouring taps
//! merged into one fetch between them, placed by their weights (the
//! linear-sampling trick); the 2D kernel is the outer product, so the
//! default 5×5 blur is 9 fetches in one pass. Any convex combination keeps E(x²) ≥ E(x)², so
//! Chebyshev's bound stays valid. A mip texel is the mean of its source
//! texels' block.

use super::filters::{FilterBlock, FilterDescriptor, MapSetup, MomentMap};
use super::shaders::{blur_shader, moment_pass_shader};
use super::MomentPrecision;
use crate::gpu::objects::{float_texture_entry, sampler_entry, uniform_entry};
use crate::gpu::GpuContext;
use crate::shader;
use crate::{Error, Result};
use bytemuck::{Pod, Zeroable};

/// The moment format for `precision`: RG32Float (two channels) or
/// RGBA32Float (four), else RGBA16Float (see [`MomentPrecision`]).
pub fn moment_format(
    ctx: &GpuContext,
    map: &MomentMap,
    precision: MomentPrecision,
) -> Result<wgpu::TextureFormat> {
    let f32_ok = ctx.features.float32_filterable;
    let half = match precision {
        MomentPrecision::Auto => !f32_ok,
        MomentPrecision::F16 => true,
        MomentPrecision::F32 if f32_ok => false,
        MomentPrecision::F32 => {
            return Err(Error::Unsupported(format!(
                "32-bit moment maps on {} (no FLOAT32_FILTERABLE; use f16 or auto)",
                ctx.summary.name
            )))
        }
    };
    Ok(match (half, map.channels) {
        (false, 1) => wgpu::TextureFormat::R32Float,
        (false, 2) => wgpu::TextureFormat::Rg32Float,
        (false, _) => wgpu::TextureFormat::Rgba32Float,
        (true, _) if map.unorm_at_16 && ctx.features.unorm16 => wgpu::TextureFormat::Rgba16Unorm,
        (true, _) => wgpu::TextureFormat::Rgba16Float,
    })
}

/// How moments in `format` are stored.
pub fn map_setup(format: wgpu::TextureFormat) -> MapSetup {
    use wgpu::TextureFormat::{Rgba16Float, Rgba16Unorm};
    MapSetup {
        half: matches!(format, Rgba16Float | Rgba16Unorm),
        unorm: format == Rgba16Unorm,
    }
}

/// Whether moments of `map` in `format` are stored split into two halves
/// each.
pub fn split_moments(format: wgpu::TextureFormat, map: &MomentMap) -> bool {
    map_setup(format).half && map.split_at_half
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct MomentParams {
    filter_params: FilterBlock,
}

/// How a moment pass draws its casters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct MomentRaster {
    /// Closed casters drawn with their back faces culled, as in the depth
    /// pass (`shadow::pass::culls_closed_casters`): with no depth bias
    /// here, the map holds the same nearest surfaces.
    pub cull_closed: bool,
    /// Each fragment's distance to the light stored (a perspective light's
    /// unwarped maps), else the map's own depth.
    pub distance: bool,
}

/// Parameters of one blur or downsample pass, one 256-byte slot each.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct PassParams {
    /// One texel of the source along the blur direction, in UV.
    step: [f32; 2],
    layer: i32,
    _pad: i32,
}

const PARAM_STRIDE: u64 = 256;

/// How one kind of moment map is stored and prefiltered.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct MomentStorage {
    pub format: wgpu::TextureFormat,
    /// Each moment stored as two halves ([`split_moments`]).
    pub split: bool,
    /// Prefiltered by the compute pass ([`compute_prefilter`]).
    pub compute: bool,
}

/// Moment maps of one size, format and layer count, with the bind groups
/// of every blur and downsample pass, made once.
pub(crate) struct MomentTargets {
    pub size: u32,
    pub layers: u32,
    pub format: wgpu::TextureFormat,
    pub moments: wgpu::Texture,
    /// The unfiltered moments the moment pass renders, where the filter
    /// reads them prefiltered (else it renders into `moments`).
    raw: Option<wgpu::Texture>,
    /// Per layer: the fragment blur's bind group.
    blur: Vec<wgpu::BindGroup>,
    /// Every layer's compute prefilter bind group, where it runs.
    prefilter: Option<super::prefilter::PrefilterTargets>,
    /// Per layer: downsample bind groups, mip 1 upwards.
    mips: Vec<Vec<wgpu::BindGroup>>,
    _params: wgpu::Buffer,
}

impl MomentTargets {
    /// Whether it holds a raw map besides the prefiltered one.
    pub fn prefiltered(&self) -> bool {
        self.raw.is_some()
    }

    /// Whether the compute prefilter fills it.
    pub fn computed(&self) -> bool {
        self.prefilter.is_some()
    }
}

pub(crate) struct MomentPipelines {
    pub filter: &'static FilterDescriptor,
    pub format: wgpu::TextureFormat,
    /// Moments stored as two halves each ([`split_moments`]).
    pub split: bool,
    /// The moment pass's pipelines, made as maps first need them.
    raster: std::collections::HashMap<MomentRaster, wgpu::RenderPipeline>,
    raster_module: wgpu::ShaderModule,
    raster_layout: wgpu::PipelineLayout,
    params_bg: wgpu::BindGroup,
    params: wgpu::Buffer,
    /// Blur pipelines by radius.
    blur: std::collections::HashMap<u32, wgpu::RenderPipeline>,
    filter_layout: wgpu::PipelineLayout,
    filter_bind_layout: wgpu::BindGroupLayout,
    downsample: wgpu::RenderPipeline,
    /// The compute prefilter, where the adapter runs it for `format`
    /// (else the blur is a fragment pass).
    prefilter: Option<super::prefilter::Prefilter>,
    sampler: wgpu::Sampler,
    /// Shaders from a reload, else the built-in ones.
    shaders: Option<std::sync::Arc<super::shaders::ShadowShaders>>,
}

impl MomentPipelines {
    pub fn new(
        ctx: &GpuContext,
        filter: &'static FilterDescriptor,
        storage: MomentStorage,
        view_layout: &wgpu::BindGroupLayout,
        object_layout: &wgpu::BindGroupLayout,
        shaders: Option<std::sync::Arc<super::shaders::ShadowShaders>>,
    ) -> Self {
        let MomentStorage {
            format,
            split,
            compute,
        } = storage;
        let dev = &ctx.device;
        let params_layout = dev.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("moment params layout"),
            entries: &[uniform_entry(0, wgpu::ShaderStages::FRAGMENT, false, None)],
        });
        let (params, params_bg) = crate::gpu::objects::uniform_with_bind_group(
            ctx,
            "moment params",
            std::mem::size_of::<MomentParams>() as u64,
            &params_layout,
        );
        let raster_module = match shaders.as_ref().and_then(|s| s.moments(filter)) {
            Some(m) => m,
            None => shader::builtin(moment_pass_shader(filter)),
        };
        let raster_module = raster_module.create(dev);
        let raster_layout = dev.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("moment pass layout"),
            bind_group_layouts: &[Some(view_layout), Some(object_layout), Some(&params_layout)],
            immediate_size: 0,
        });
        let pass_size = std::mem::size_of::<PassParams>() as u64;
        let filter_bind_layout = dev.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("moment filter layout"),
            entries: &[
                float_texture_entry(0, wgpu::TextureViewDimension::D2Array),
                sampler_entry(1, wgpu::SamplerBindingType::Filtering),
                uniform_entry(2, wgpu::ShaderStages::FRAGMENT, false, Some(pass_size)),
            ],
        });
        let filter_layout = dev.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("moment filter layout"),
            bind_group_layouts: &[Some(&filter_bind_layout)],
            immediate_size: 0,
        });
        let sampler = dev.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("moment filter sampler (bilinear)"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let module = |radius| match &shaders {
            Some(s) => s.blur(radius, split).create(dev),
            None => shader::builtin(blur_shader(radius, split)).create(dev),
        };
        let downsample = filter_pipeline(ctx, &filter_layout, module(0), format, "fs_downsample");
        let prefiltered = filter.moments().is_some_and(|m| m.blur.is_some());
        let prefilter = (prefiltered && compute)
            .then(|| super::prefilter::Prefilter::new(ctx, format, split, shaders.clone()));
        MomentPipelines {
            filter,
            format,
            split,
            raster: Default::default(),
            raster_module,
            raster_layout,
            params_bg,
            params,
            blur: Default::default(),
            filter_layout,
            filter_bind_layout,
            downsample,
            prefilter,
            sampler,
            shaders,
        }
    }

    /// The moment pass's pipeline for `raster`, where `cull_closed` culls
    /// back faces.
    fn raster_pipeline(&mut self, ctx: &GpuContext, raster: MomentRaster) -> wgpu::RenderPipeline {
        let (layout, module, format) = (&self.raster_layout, &self.raster_module, self.format);
        let make = || raster_pipeline(ctx, (layout, module), format, raster);
        self.raster.entry(raster).or_insert_with(make).clone()
    }

    fn blur_pipeline(&mut self, ctx: &GpuContext, radius: u32) -> &wgpu::RenderPipeline {
        let (format, split, layout) = (self.format, self.split, &self.filter_layout);
        let shaders = &self.shaders;
        self.blur.entry(radius).or_insert_with(|| {
            let module = match shaders {
                Some(s) => s.blur(radius, split).create(&ctx.device),
                None => shader::builtin(blur_shader(radius, split)).create(&ctx.device),
            };
            filter_pipeline(ctx, layout, module, format, "fs_blur")
        })
    }

    /// Whether its targets are filled by the compute prefilter: where it
    /// runs, for maps of at least two mips whose raw moments fit one
    /// storage buffer binding.
    pub fn computes(&self, ctx: &GpuContext, size: u32, layers: u32) -> bool {
        self.prefilter
            .as_ref()
            .is_some_and(|p| size >= 2 && p.fits(ctx, size, layers))
    }

    /// Whether the filter reads prefiltered, mip-mapped moments (else the
    /// moment pass renders straight into the map it reads).
    pub fn prefiltered(&self) -> bool {
        self.filter.moments().is_some_and(|m| m.blur.is_some())
    }

    /// Moment maps for `size`² × `layers`, with their pass bind groups.
    pub fn targets(&self, ctx: &GpuContext, size: u32, layers: u32) -> MomentTargets {
        let prefiltered = self.prefiltered();
        let mips = if prefiltered {
            32 - size.leading_zeros()
        } else {
            1
        };
        let array = |mips, usage, label| {
            super::maps::moment_array(ctx, size, layers, mips, self.format, usage, label)
        };
        // The compute prefilter writes mips 0 and 1 of the moments and
        // copies the raw moments.
        let compute = self
            .prefilter
            .as_ref()
            .filter(|_| self.computes(ctx, size, layers));
        let (storage, copy) = match compute {
            Some(_) => (
                wgpu::TextureUsages::STORAGE_BINDING,
                wgpu::TextureUsages::COPY_SRC,
            ),
            None => (wgpu::TextureUsages::empty(), wgpu::TextureUsages::empty()),
        };
        let moments = array(mips, storage, "moment map");
        let raw = prefiltered.then(|| array(1, copy, "raw moments"));
        let prefilter = compute.map(|p| p.targets(ctx, &moments, size, layers));
        let params = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("moment filter params"),
            size: (layers * mips) as u64 * PARAM_STRIDE,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut slot = 0u64;
        let mut bind = |src: &wgpu::TextureView, step: [f32; 2], layer: u32| {
            let p = PassParams {
                step,
                layer: layer as i32,
                _pad: 0,
            };
            let offset = slot * PARAM_STRIDE;
            slot += 1;
            ctx.queue
                .write_buffer(&params, offset, bytemuck::bytes_of(&p));
            ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("moment filter bind group"),
                layout: &self.filter_bind_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(src),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&self.sampler),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                            buffer: &params,
                            offset,
                            size: wgpu::BufferSize::new(std::mem::size_of::<PassParams>() as u64),
                        }),
                    },
                ],
            })
        };
        let texel = 1.0 / size as f32;
        let mut blur = Vec::new();
        let mut mip_groups = Vec::new();
        for layer in (0..layers).filter(|_| prefiltered) {
            if prefilter.is_none() {
                let raw_view = array_view(raw.as_ref().expect("prefiltered"), 0);
                blur.push(bind(&raw_view, [texel, texel], layer));
            }
            let chain = (1..mips)
                .map(|mip| bind(&array_view(&moments, mip - 1), [0.0, 0.0], layer))
                .collect();
            mip_groups.push(chain);
        }
        MomentTargets {
            size,
            layers,
            format: self.format,
            moments,
            raw,
            blur,
            prefilter,
            mips: mip_groups,
            _params: params,
        }
    }

    /// Renders moments of every layer, blurs them and builds their mips;
    /// `between` runs on `enc` after the moment passes, before the blur
    /// (a timestamp there splits rasterising from filtering). `raster` says
    /// how the casters are drawn.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        ctx: &GpuContext,
        enc: &mut wgpu::CommandEncoder,
        targets: &MomentTargets,
        depth: &wgpu::Texture,
        view_bind_group: &wgpu::BindGroup,
        view_stride: u64,
        block: FilterBlock,
        blur_radius: u32,
        (draw, raster): (&super::cull::DrawLayer<'_>, MomentRaster),
        between: &mut dyn FnMut(&mut wgpu::CommandEncoder),
    ) {
        let views = (view_bind_group, view_stride);
        self.rasterise(ctx, enc, (targets, depth), views, block, (draw, raster));
        between(enc);
        if targets.raw.is_some() {
            self.prefilter_and_mip(ctx, enc, targets, blur_radius.min(4));
        }
    }

    /// The moment passes: every layer's casters, each fragment's moments
    /// stored (into the raw map where the filter reads them prefiltered).
    fn rasterise(
        &mut self,
        ctx: &GpuContext,
        enc: &mut wgpu::CommandEncoder,
        (targets, depth): (&MomentTargets, &wgpu::Texture),
        (view_bind_group, view_stride): (&wgpu::BindGroup, u64),
        block: FilterBlock,
        (draw, raster): (&super::cull::DrawLayer<'_>, MomentRaster),
    ) {
        let two_sided = self.raster_pipeline(
            ctx,
            MomentRaster {
                cull_closed: false,
                ..raster
            },
        );
        let one_sided = raster
            .cull_closed
            .then(|| self.raster_pipeline(ctx, raster));
        let p = MomentParams {
            filter_params: block,
        };
        ctx.queue
            .write_buffer(&self.params, 0, bytemuck::bytes_of(&p));
        let clear = self.far_clear(&block);
        for layer in 0..targets.layers {
            let color = layer_view(targets.raw.as_ref().unwrap_or(&targets.moments), layer, 0);
            let depth_view = layer_view(depth, layer, 0);
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("moment pass"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &color,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(crate::gpu::objects::cleared_depth(
                    &depth_view,
                    wgpu::StoreOp::Discard,
                )),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, view_bind_group, &[(layer as u64 * view_stride) as u32]);
            pass.set_bind_group(2, &self.params_bg, &[]);
            let pipelines = (&two_sided, one_sided.as_ref());
            super::cull::draw_layer_sides(&mut pass, pipelines, layer, draw);
        }
    }

    /// What empty texels are cleared to: the moments of the far plane
    /// (depth 1), so the blur does not pull phantom occluders in at
    /// silhouettes.
    fn far_clear(&self, block: &FilterBlock) -> wgpu::Color {
        let far = self
            .filter
            .moments()
            .map_or([1.0, 1.0, 0.0, 0.0], |m| (m.far)(block));
        wgpu::Color {
            r: far[0] as f64,
            g: far[1] as f64,
            b: far[2] as f64,
            a: far[3] as f64,
        }
    }

    /// Blurs the raw moments into mip 0 of the moment map (in compute where
    /// `targets` were made for it, else in fragment passes) and builds the
    /// mips the compute prefilter did not.
    fn prefilter_and_mip(
        &mut self,
        ctx: &GpuContext,
        enc: &mut wgpu::CommandEncoder,
        targets: &MomentTargets,
        radius: u32,
    ) {
        let raw = targets.raw.as_ref().expect("prefiltered");
        if let Some((p, t)) = self.prefilter.as_mut().zip(targets.prefilter.as_ref()) {
            p.record(ctx, enc, t, raw, radius, targets.size, targets.layers);
        }
        let blur = match targets.prefilter {
            None => Some(self.blur_pipeline(ctx, radius).clone()),
            Some(_) => None,
        };
        // Mips the compute prefilter made: 0, and 1 where the side is even.
        let made = match targets.prefilter {
            Some(_) if targets.size.is_multiple_of(2) => 1,
            _ => 0,
        };
        for layer in 0..targets.layers {
            if let Some(blur) = &blur {
                let target = layer_view(&targets.moments, layer, 0);
                let bind_group = &targets.blur[layer as usize];
                fullscreen_pass(enc, blur, bind_group, target, "moment blur");
            }
            let chain = targets.mips[layer as usize].iter().enumerate();
            for (i, bg) in chain.skip(made) {
                let target = layer_view(&targets.moments, layer, i as u32 + 1);
                fullscreen_pass(enc, &self.downsample, bg, target, "moment mip");
            }
        }
    }
}

/// One fullscreen triangle of `pipeline` into `target`.
fn fullscreen_pass(
    enc: &mut wgpu::CommandEncoder,
    pipeline: &wgpu::RenderPipeline,
    bind_group: &wgpu::BindGroup,
    target: wgpu::TextureView,
    label: &str,
) {
    let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: &target,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, bind_group, &[]);
    pass.draw(0..3, 0..1);
}

/// Whether moment maps of `format` are prefiltered in compute
/// ([`super::prefilter`]) under `choice`.
pub(crate) fn compute_prefilter(
    ctx: &GpuContext,
    format: wgpu::TextureFormat,
    split: bool,
    choice: super::MomentPrefilter,
) -> bool {
    choice == super::MomentPrefilter::Compute && super::prefilter::supported(ctx, format, split)
}

/// The moment pass: casters rasterised into `format` with their depth, or
/// their distance to the light, as `raster` says.
fn raster_pipeline(
    ctx: &GpuContext,
    (layout, module): (&wgpu::PipelineLayout, &wgpu::ShaderModule),
    format: wgpu::TextureFormat,
    raster: MomentRaster,
) -> wgpu::RenderPipeline {
    let (vs, fs) = match raster.distance {
        true => ("vs_moments_distance", "fs_moments_distance"),
        false => ("vs_moments_depth", "fs_moments_depth"),
    };
    let label = match (raster.distance, raster.cull_closed) {
        (false, false) => "moment pass pipeline (depth, two-sided)",
        (false, true) => "moment pass pipeline (depth, back faces culled)",
        (true, false) => "moment pass pipeline (distance, two-sided)",
        (true, true) => "moment pass pipeline (distance, back faces culled)",
    };
    ctx.device
        .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(label),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module,
                entry_point: Some(vs),
                compilation_options: Default::default(),
                buffers: &[Some(crate::gpu::vertex::GpuVertex::LAYOUT)],
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: raster.cull_closed.then_some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: super::maps::SHADOW_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module,
                entry_point: Some(fs),
                compilation_options: Default::default(),
                targets: &[Some(format.into())],
            }),
            multiview_mask: None,
            cache: None,
        })
}

/// A fullscreen pass of blur.wgsl writing `format`.
fn filter_pipeline(
    ctx: &GpuContext,
    layout: &wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    format: wgpu::TextureFormat,
    entry: &str,
) -> wgpu::RenderPipeline {
    ctx.device
        .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(entry),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_fullscreen"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                targets: &[Some(format.into())],
            }),
            multiview_mask: None,
            cache: None,
        })
}

fn layer_view(t: &wgpu::Texture, layer: u32, mip: u32) -> wgpu::TextureView {
    t.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2),
        base_array_layer: layer,
        array_layer_count: Some(1),
        base_mip_level: mip,
        mip_level_count: Some(1),
        ..Default::default()
    })
}

fn array_view(t: &wgpu::Texture, mip: u32) -> wgpu::TextureView {
    t.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        base_mip_level: mip,
        mip_level_count: Some(1),
        ..Default::default()
    })
}

#[cfg(test)]
mod layout_tests {
    use super::*;

    #[test]
    fn moment_params_match_wgsl() {
        use crate::shadow::shaders::{blur_shader, moment_pass_shader};
        let s = moment_pass_shader(&super::super::filters::vsm::VSM).unwrap();
        crate::shader::assert_layout!(s, "MomentParams", MomentParams, [filter_params]);
        let b = blur_shader(2, false).unwrap();
        crate::shader::assert_layout!(b, "PassParams", PassParams, [step, layer]);
    }
}
