//! The GPU side of shadow mapping: the depth pass from the light and the
//! resources the forward shader samples (bind group 3).
//!
//! For a directional light, [`ShadowPass::prepare`] fits one light frustum per
//! layer ([`super::focus`]), renders scene depth into a Depth32Float array
//! with constant and slope-scaled bias, and fills the lookup uniform. The
//! forward shader (`shadow_visibility` in `forward.wgsl`) picks a layer by
//! view depth, applies the normal offset and filters.

use super::filters::{FilterBlock, FilterDescriptor};
use super::maps::{depth_array, moment_array, SHADOW_FORMAT};
use super::plan::{plan_maps, MapPlan};
pub use super::plan::{CasterOffset, ShadowView};
use super::shaders::depth_shader;
use super::shaders::ShadowShaders;
use super::{modes, ShadowSettings};
use crate::gpu::GpuContext;
use crate::scene::Light;
use crate::Result;
use bytemuck::{Pod, Zeroable};
use glam::Vec3;
use std::collections::HashMap;
use std::sync::Arc;

pub const MAX_LAYERS: usize = 8;
/// One light view of the depth and moment passes (`LightView` in
/// shared.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(crate) struct LightViewUniform {
    world_to_clip: [[f32; 4]; 4],
    /// Perspective lights: position and 1 / far (w = 0: directional).
    light: [f32; 4],
    /// x: 1 where casters with a height map are pushed to the bottom of
    /// their relief; y: every material's height scale (negative: each
    /// material's own). See [`CasterOffset`].
    caster: [f32; 4],
}
const VIEW_SIZE: u64 = std::mem::size_of::<LightViewUniform>() as u64;
const VIEW_STRIDE: u64 = 256;

/// The lookup uniform (group 3, binding 0); layout matches `ShadowParams`
/// in lookup.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct ShadowUniform {
    world_to_clip: [[[f32; 4]; 4]; MAX_LAYERS],
    /// The inverse of each `world_to_clip`: map coordinates back to world.
    clip_to_world: [[[f32; 4]; 4]; MAX_LAYERS],
    split_far: [[f32; 4]; 2],
    texel_world: [[f32; 4]; 2],
    layers: u32,
    debug_splits: u32,
    normal_offset: f32,
    resolution: f32,
    light_far: f32,
    split_blend: f32,
    /// 1 where a point or spot light's map is a projective (psm) one: the
    /// lookup takes its texel from the Jacobian and compares map depth.
    projective: u32,
    /// The light's size as a filter widens penumbrae by it: 2 tan(θ/2) of
    /// the sun's angular diameter θ, or a point or spot light's diameter.
    light_size: f32,
    /// Perspective lights: position, and 1 spot / 2 point in w; directional
    /// lights: the unit direction toward the light, and 0.
    light: [f32; 4],
    /// World point → view depth of the camera the splits were cut for.
    split_depth: [f32; 4],
    /// The scene's bounds (xyz; w unused): no caster lies outside them.
    bounds_min: [f32; 4],
    bounds_max: [f32; 4],
    /// The filter's own parameters ([`FilterDescriptor::pack`]).
    filter_params: FilterBlock,
}

impl ShadowUniform {
    fn none() -> Self {
        let mut u = ShadowUniform::zeroed();
        u.layers = 1;
        u.resolution = 1.0;
        u
    }
}

/// How much a light of `light`'s size widens a penumbra per unit of
/// occluder-to-receiver distance: 2 tan(θ/2) for a sun of angular diameter
/// θ; a point or spot light's diameter, which a filter divides by the
/// occluder's distance from the light (similar triangles, Fernando 2005).
pub fn penumbra_size(light: &Light) -> f32 {
    match *light {
        Light::Directional { .. } => 2.0 * (0.5 * light.size()).tan(),
        _ => 2.0 * light.size(),
    }
}

/// What one frame's shadow preparation produced (for reports).
#[derive(Clone, Debug, Default)]
pub struct ShadowFrameInfo {
    /// View depths where the splits end (one per layer).
    pub split_far: Vec<f32>,
    pub texels: u64,
    /// Maps whose warp degenerated and fell back to the unwarped fit.
    pub warp_fallbacks: u32,
    /// Triangles each layer drew: its own casters only.
    pub caster_triangles: Vec<u64>,
}

/// A depth pipeline: its bias (constant, slope's bits) and whether it
/// culls back faces.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct DepthKey(i32, u32, bool);

pub struct ShadowPass {
    pub(crate) layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    pipelines: HashMap<DepthKey, wgpu::RenderPipeline>,
    uniform: wgpu::Buffer,
    views: wgpu::Buffer,
    view_bind_group: wgpu::BindGroup,
    map: Option<(u32, u32, wgpu::Texture)>,
    dummy: wgpu::Texture,
    dummy_moments: wgpu::Texture,
    compare_linear: wgpu::Sampler,
    /// Trilinear moment samplers by anisotropy clamp.
    moment_samplers: HashMap<u16, wgpu::Sampler>,
    object_layout: wgpu::BindGroupLayout,
    view_layout: wgpu::BindGroupLayout,
    /// By (filter, format, split moments).
    moment_pipelines:
        HashMap<(&'static str, super::moments::MomentStorage), super::moments::MomentPipelines>,
    moment_targets: Option<super::moments::MomentTargets>,
    /// Shaders from the last reload, else the built-in ones.
    shaders: Option<Arc<ShadowShaders>>,
    /// The last lookup bind group, by (depth map, moment map, anisotropy).
    lookup: Option<((wgpu::Texture, wgpu::Texture, u16), wgpu::BindGroup)>,
    /// The maps the last prepared frame looks up, for display.
    last_maps: Option<ShadowMaps>,
}

/// The maps a frame's lookup reads (a viewer shows them).
#[derive(Clone, Debug)]
pub enum ShadowMaps {
    /// Depth maps, one layer per split or cube face (Depth32Float array).
    Depth(wgpu::Texture),
    /// A moment filter's filtered moment maps (a float array with mips),
    /// and how depth reads back from them.
    Moments {
        texture: wgpu::Texture,
        display: super::filters::MomentDisplay,
    },
}

/// Group 3 of the forward pass: the lookup uniform, the depth maps, their
/// comparison sampler, the moment maps and their sampler.
fn lookup_layout(ctx: &GpuContext) -> wgpu::BindGroupLayout {
    use crate::gpu::objects::{float_texture_entry, sampler_entry, texture_entry, uniform_entry};
    let array = wgpu::TextureViewDimension::D2Array;
    let size = std::mem::size_of::<ShadowUniform>() as u64;
    ctx.device
        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow lookup layout"),
            entries: &[
                uniform_entry(0, wgpu::ShaderStages::FRAGMENT, false, Some(size)),
                texture_entry(1, wgpu::TextureSampleType::Depth, array),
                sampler_entry(2, wgpu::SamplerBindingType::Comparison),
                float_texture_entry(3, array),
                sampler_entry(4, wgpu::SamplerBindingType::Filtering),
            ],
        })
}

/// The sampler of moment maps: trilinear, with anisotropic filtering up to
/// `anisotropy` taps (1: none).
fn moment_sampler(ctx: &GpuContext, anisotropy: u16) -> wgpu::Sampler {
    ctx.device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("moment sampler"),
        address_mode_u: wgpu::AddressMode::ClampToEdge,
        address_mode_v: wgpu::AddressMode::ClampToEdge,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        mipmap_filter: wgpu::MipmapFilterMode::Linear,
        anisotropy_clamp: anisotropy,
        ..Default::default()
    })
}

fn compare_sampler(ctx: &GpuContext, filter: wgpu::FilterMode, label: &str) -> wgpu::Sampler {
    ctx.device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some(label),
        address_mode_u: wgpu::AddressMode::ClampToEdge,
        address_mode_v: wgpu::AddressMode::ClampToEdge,
        mag_filter: filter,
        min_filter: filter,
        compare: Some(wgpu::CompareFunction::LessEqual),
        ..Default::default()
    })
}

impl ShadowPass {
    pub fn new(ctx: &GpuContext, object_layout: &wgpu::BindGroupLayout) -> Self {
        let dev = &ctx.device;
        let layout = lookup_layout(ctx);
        let view_layout = dev.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("light view layout"),
            entries: &[crate::gpu::objects::uniform_entry(
                0,
                wgpu::ShaderStages::VERTEX_FRAGMENT,
                true,
                Some(VIEW_SIZE),
            )],
        });
        let pipeline_layout = dev.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadow depth layout"),
            bind_group_layouts: &[Some(&view_layout), Some(object_layout)],
            immediate_size: 0,
        });
        let module = crate::shader::builtin(depth_shader()).create(dev);
        let uniform = dev.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadow lookup uniform"),
            size: std::mem::size_of::<ShadowUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let views = dev.create_buffer(&wgpu::BufferDescriptor {
            label: Some("light views"),
            size: VIEW_STRIDE * MAX_LAYERS as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let view_bind_group = dev.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("light view bind group"),
            layout: &view_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &views,
                    offset: 0,
                    size: wgpu::BufferSize::new(VIEW_SIZE),
                }),
            }],
        });
        ShadowPass {
            layout,
            pipeline_layout,
            module,
            pipelines: HashMap::new(),
            uniform,
            views,
            view_bind_group,
            map: None,
            dummy: depth_array(ctx, 1, 1, "no shadow map"),
            dummy_moments: moment_array(
                ctx,
                1,
                1,
                1,
                wgpu::TextureFormat::Rgba16Float,
                wgpu::TextureUsages::empty(),
                "no moment map",
            ),
            moment_samplers: HashMap::from([(1, moment_sampler(ctx, 1))]),
            object_layout: object_layout.clone(),
            view_layout,
            moment_pipelines: HashMap::new(),
            moment_targets: None,
            shaders: None,
            last_maps: None,
            lookup: None,
            compare_linear: compare_sampler(
                ctx,
                wgpu::FilterMode::Linear,
                "shadow compare (bilinear)",
            ),
        }
    }

    /// Draws with `shaders` from now on (see [`ShadowShaders::compose`]):
    /// pipelines and moment targets are made again as frames need them.
    pub fn use_shaders(&mut self, ctx: &GpuContext, shaders: ShadowShaders) {
        self.module = shaders.depth.clone().create(&ctx.device);
        self.pipelines.clear();
        self.moment_pipelines.clear();
        // Their bind groups belong to the old pipelines' layouts.
        self.moment_targets = None;
        self.shaders = Some(Arc::new(shaders));
    }

    fn pipeline(
        &mut self,
        ctx: &GpuContext,
        settings: &ShadowSettings,
        cull_back: bool,
    ) -> &wgpu::RenderPipeline {
        let key = DepthKey(
            settings.bias.constant,
            settings.bias.slope.to_bits(),
            cull_back,
        );
        let (layout, module) = (&self.pipeline_layout, &self.module);
        self.pipelines.entry(key).or_insert_with(|| {
            ctx.device
                .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(match cull_back {
                        true => "shadow depth pipeline (back faces culled)",
                        false => "shadow depth pipeline (two-sided)",
                    }),
                    layout: Some(layout),
                    vertex: wgpu::VertexState {
                        module,
                        entry_point: Some("vs_depth"),
                        compilation_options: Default::default(),
                        buffers: &[Some(crate::gpu::vertex::GpuVertex::LAYOUT)],
                    },
                    primitive: wgpu::PrimitiveState {
                        cull_mode: cull_back.then_some(wgpu::Face::Back),
                        ..Default::default()
                    },
                    depth_stencil: Some(wgpu::DepthStencilState {
                        format: SHADOW_FORMAT,
                        depth_write_enabled: Some(true),
                        depth_compare: Some(wgpu::CompareFunction::Less),
                        stencil: Default::default(),
                        bias: wgpu::DepthBiasState {
                            constant: settings.bias.constant,
                            slope_scale: settings.bias.slope,
                            clamp: 0.0,
                        },
                    }),
                    multisample: Default::default(),
                    fragment: None,
                    multiview_mask: None,
                    cache: None,
                })
        })
    }

    fn map_texture(&mut self, ctx: &GpuContext, size: u32, layers: u32) -> wgpu::Texture {
        match &self.map {
            Some((s, l, t)) if *s == size && *l == layers => t.clone(),
            _ => {
                let t = depth_array(ctx, size, layers, "shadow map");
                self.map = Some((size, layers, t.clone()));
                t
            }
        }
    }

    /// The lookup bind group with no shadows.
    /// The maps the last prepared frame looks up; `None` after a frame
    /// without shadows.
    pub fn last_maps(&self) -> Option<&ShadowMaps> {
        self.last_maps.as_ref()
    }

    pub fn disabled(&mut self, ctx: &GpuContext) -> wgpu::BindGroup {
        self.last_maps = None;
        ctx.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&ShadowUniform::none()));
        let (map, moments) = (self.dummy.clone(), self.dummy_moments.clone());
        self.bind_group(ctx, &map, &moments, 1)
    }

    /// The lookup bind group for these maps, made again only when they change.
    fn bind_group(
        &mut self,
        ctx: &GpuContext,
        map: &wgpu::Texture,
        moments: &wgpu::Texture,
        anisotropy: u16,
    ) -> wgpu::BindGroup {
        let key = (map.clone(), moments.clone(), anisotropy);
        if let Some((k, bg)) = &self.lookup {
            if *k == key {
                return bg.clone();
            }
        }
        let bg = self.make_bind_group(ctx, map, moments, anisotropy);
        self.lookup = Some((key, bg.clone()));
        bg
    }

    fn make_bind_group(
        &self,
        ctx: &GpuContext,
        map: &wgpu::Texture,
        moments: &wgpu::Texture,
        anisotropy: u16,
    ) -> wgpu::BindGroup {
        let view = map.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let moment_view = moments.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow lookup bind group"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: self.uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&self.compare_linear),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&moment_view),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::Sampler(&self.moment_samplers[&anisotropy]),
                },
            ],
        })
    }

    /// Fits the light frusta, records the depth (or moment) passes into
    /// `enc` (drawing with `draw`) and returns the lookup bind group.
    /// `timestamp_writes` time the depth passes; `between_moments` runs on
    /// `enc` after moment rasterisation, before its filtering.
    #[allow(clippy::too_many_arguments)]
    pub fn prepare(
        &mut self,
        ctx: &GpuContext,
        enc: &mut wgpu::CommandEncoder,
        settings: &ShadowSettings,
        view: &ShadowView<'_>,
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
        draw: &super::cull::DrawCasters<'_>,
        between_moments: &mut dyn FnMut(&mut wgpu::CommandEncoder),
    ) -> Result<(wgpu::BindGroup, ShadowFrameInfo)> {
        settings.validate(ctx.max_texture_dim())?;
        let res = settings.resolution;
        let plan = plan_maps(
            settings,
            view.camera,
            view.aspect,
            view.bounds,
            view.objects,
            view.light,
        )?;
        let layers = plan.frusta.len() as u32;
        let filter = FilterSetup::new(ctx, settings)?;
        self.write_uniforms(ctx, settings, &plan, &filter, view);
        let map = self.map_texture(ctx, res, layers);
        // Each layer draws the casters that can reach it.
        let drawn: Vec<std::cell::Cell<u64>> = vec![Default::default(); layers as usize];
        let culls = super::cull::layer_culls(&plan, settings, view);
        let draw_layer = |pass: &mut wgpu::RenderPass<'_>, layer: u32, sides| {
            let n = &drawn[layer as usize];
            n.set(n.get() + draw(pass, &culls[layer as usize], sides));
        };
        let cull_closed = culls_closed_casters(settings, view);
        // Moment techniques rasterise their own depth in the moment pass.
        if filter.moment_format.is_none() {
            self.encode_depth_layers(
                ctx,
                enc,
                (settings, cull_closed),
                (&map, layers),
                timestamp_writes,
                &draw_layer,
            );
        }
        let mut info = ShadowFrameInfo {
            split_far: plan.cuts[1..].to_vec(),
            texels: res as u64 * res as u64 * layers as u64,
            warp_fallbacks: plan.warp_fallbacks,
            caster_triangles: Vec::new(),
        };
        let Some(format) = filter.moment_format else {
            info.caster_triangles = drawn.iter().map(std::cell::Cell::get).collect();
            let dummy = self.dummy_moments.clone();
            self.last_maps = Some(ShadowMaps::Depth(map.clone()));
            return Ok((self.bind_group(ctx, &map, &dummy, 1), info));
        };
        let moments = self.encode_moments(
            ctx,
            enc,
            settings,
            &filter,
            format,
            &map,
            (layers, &draw_layer),
            super::moments::MomentRaster {
                cull_closed,
                distance: stores_distance(&plan),
            },
            between_moments,
        );
        info.caster_triangles = drawn.iter().map(std::cell::Cell::get).collect();
        let display = match filter.split {
            true => super::filters::MomentDisplay::SplitDepth,
            false => filter
                .descriptor
                .moments()
                .map_or(super::filters::MomentDisplay::Depth, |m| m.display),
        };
        self.last_maps = Some(ShadowMaps::Moments {
            texture: moments.clone(),
            display,
        });
        let anisotropy = settings.vsm_anisotropy;
        self.moment_samplers
            .entry(anisotropy)
            .or_insert_with(|| moment_sampler(ctx, anisotropy));
        Ok((self.bind_group(ctx, &map, &moments, anisotropy), info))
    }

    /// Fills the lookup uniform and the light views of `plan`.
    fn write_uniforms(
        &self,
        ctx: &GpuContext,
        settings: &ShadowSettings,
        plan: &MapPlan,
        filter: &FilterSetup,
        view: &ShadowView<'_>,
    ) {
        let light = view.light;
        let perspective = plan.perspective;
        let mut u = ShadowUniform::none();
        u.filter_params = filter.block;
        u.layers = plan.frusta.len() as u32;
        // Perspective lights: their position; directional: the way to the light.
        let towards = match *light {
            Light::Directional { direction, .. } => -direction.normalize_or(Vec3::NEG_Y),
            _ => perspective.0,
        };
        u.light = [towards.x, towards.y, towards.z, perspective.2 as f32];
        u.light_far = perspective.1;
        u.projective = plan.projective as u32;
        u.light_size = penumbra_size(light);
        u.bounds_min = view.bounds.min.extend(0.0).to_array();
        u.bounds_max = view.bounds.max.extend(0.0).to_array();
        let forward = view.camera.forward();
        u.split_depth = forward.extend(-forward.dot(view.camera.eye)).to_array();
        u.split_blend = settings.split_blend;
        u.debug_splits = settings.debug_splits as u32;
        u.normal_offset = settings.bias.normal_offset;
        u.resolution = settings.resolution as f32;
        // The moment pass stores distance / far for perspective lights.
        let p = perspective.0;
        let inv_far = match stores_distance(plan) {
            true => 1.0 / perspective.1,
            false => 0.0,
        };
        let mut view_bytes = vec![0u8; (VIEW_STRIDE * MAX_LAYERS as u64) as usize];
        for (i, f) in plan.frusta.iter().enumerate() {
            u.world_to_clip[i] = f.world_to_clip.to_cols_array_2d();
            u.clip_to_world[i] = f.world_to_clip.inverse().to_cols_array_2d();
            u.split_far[i / 4][i % 4] = if settings.technique.splits.is_some() {
                plan.cuts[i + 1]
            } else {
                f32::MAX
            };
            u.texel_world[i / 4][i % 4] = f.texel_world_size;
            let light_view = LightViewUniform {
                world_to_clip: f.world_to_clip.to_cols_array_2d(),
                light: [p.x, p.y, p.z, inv_far],
                caster: view.casters.uniform(),
            };
            let off = i * VIEW_STRIDE as usize;
            view_bytes[off..off + VIEW_SIZE as usize]
                .copy_from_slice(bytemuck::bytes_of(&light_view));
        }
        ctx.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&u));
        ctx.queue.write_buffer(&self.views, 0, &view_bytes);
    }

    /// One depth pass per layer of `map`; one timestamp pair spans them all.
    /// With `cull_closed`, closed meshes are drawn with their back faces
    /// culled (see [`culls_closed_casters`]), the rest two-sided.
    fn encode_depth_layers(
        &mut self,
        ctx: &GpuContext,
        enc: &mut wgpu::CommandEncoder,
        (settings, cull_closed): (&ShadowSettings, bool),
        (map, layers): (&wgpu::Texture, u32),
        writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
        draw: &super::cull::DrawLayer<'_>,
    ) {
        let two_sided = self.pipeline(ctx, settings, false).clone();
        let one_sided = cull_closed.then(|| self.pipeline(ctx, settings, true).clone());
        for layer in 0..layers {
            let view = map.create_view(&wgpu::TextureViewDescriptor {
                label: Some("shadow map layer"),
                dimension: Some(wgpu::TextureViewDimension::D2),
                base_array_layer: layer,
                array_layer_count: Some(1),
                ..Default::default()
            });
            let (first, last) = (layer == 0, layer + 1 == layers);
            let tw = writes.as_ref().filter(|_| first || last).map(|w| {
                wgpu::RenderPassTimestampWrites {
                    query_set: w.query_set,
                    beginning_of_pass_write_index: w
                        .beginning_of_pass_write_index
                        .filter(|_| first),
                    end_of_pass_write_index: w.end_of_pass_write_index.filter(|_| last),
                }
            });
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadow depth pass"),
                color_attachments: &[],
                depth_stencil_attachment: Some(crate::gpu::objects::cleared_depth(
                    &view,
                    wgpu::StoreOp::Store,
                )),
                timestamp_writes: tw,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(
                0,
                &self.view_bind_group,
                &[(layer as u64 * VIEW_STRIDE) as u32],
            );
            let pipelines = (&two_sided, one_sided.as_ref());
            super::cull::draw_layer_sides(&mut pass, pipelines, layer, draw);
        }
    }

    /// The moment pass, prefilter and mips into the moment maps; returns
    /// the filtered moments.
    #[allow(clippy::too_many_arguments)]
    fn encode_moments(
        &mut self,
        ctx: &GpuContext,
        enc: &mut wgpu::CommandEncoder,
        settings: &ShadowSettings,
        filter: &FilterSetup,
        format: wgpu::TextureFormat,
        map: &wgpu::Texture,
        (layers, draw): (u32, &super::cull::DrawLayer<'_>),
        raster: super::moments::MomentRaster,
        between: &mut dyn FnMut(&mut wgpu::CommandEncoder),
    ) -> wgpu::Texture {
        let res = settings.resolution;
        let storage = super::moments::MomentStorage {
            format,
            split: filter.split,
            compute: super::moments::compute_prefilter(
                ctx,
                format,
                filter.split,
                settings.moment_prefilter,
            ),
        };
        let pipelines = self
            .moment_pipelines
            .entry((filter.descriptor.name(), storage))
            .or_insert_with(|| {
                super::moments::MomentPipelines::new(
                    ctx,
                    filter.descriptor,
                    storage,
                    &self.view_layout,
                    &self.object_layout,
                    self.shaders.clone(),
                )
            });
        let fits = |t: &super::moments::MomentTargets| {
            t.size == res
                && t.layers == layers
                && t.format == format
                && t.prefiltered() == pipelines.prefiltered()
                && t.computed() == pipelines.computes(ctx, res, layers)
        };
        if !self.moment_targets.as_ref().is_some_and(fits) {
            self.moment_targets = Some(pipelines.targets(ctx, res, layers));
        }
        let targets = self.moment_targets.as_ref().expect("just made");
        pipelines.record(
            ctx,
            enc,
            targets,
            map,
            &self.view_bind_group,
            VIEW_STRIDE,
            filter.block,
            filter.blur / 2,
            (draw, raster),
            between,
        );
        targets.moments.clone()
    }
}

/// How a technique's filter is set up on this device.
struct FilterSetup {
    descriptor: &'static FilterDescriptor,
    /// The prefilter's kernel width (moment maps).
    blur: u32,
    moment_format: Option<wgpu::TextureFormat>,
    /// Its uniform block.
    block: FilterBlock,
    /// Moments stored as two halves each.
    split: bool,
}

impl FilterSetup {
    fn new(ctx: &GpuContext, settings: &ShadowSettings) -> Result<Self> {
        let filter = settings.technique.filter;
        let descriptor = filter.descriptor();
        let moments = descriptor.moments();
        let moment_format = match moments {
            Some(m) => Some(super::moments::moment_format(
                ctx,
                m,
                settings.moment_precision,
            )?),
            None => None,
        };
        let setup = moment_format.map_or(
            super::filters::MapSetup {
                half: false,
                unorm: false,
            },
            super::moments::map_setup,
        );
        let blur = moments
            .and_then(|m| m.blur)
            .and_then(|p| filter.get(p))
            .map_or(1, |v| v.as_u32());
        let split = match (moment_format, moments) {
            (Some(f), Some(m)) => super::moments::split_moments(f, m),
            _ => false,
        };
        Ok(FilterSetup {
            descriptor,
            blur,
            moment_format,
            block: filter.pack(setup),
            split,
        })
    }
}

/// Whether a moment pass stores each caster's distance to the light (over
/// the light's far distance): a point or spot light's maps, unless a warp
/// made them projective. Else it stores the map's own depth.
fn stores_distance(plan: &MapPlan) -> bool {
    plan.perspective.2 != modes::LIGHT_DIRECTIONAL && !plan.projective
}

/// Whether a depth or moment map may skip the back faces of closed meshes
/// and still hold their nearest surfaces (their own bias then, not a back
/// face's):
/// under a directional light with no warp, whose orthographic
/// maps start at the nearest caster, so that no closed mesh is clipped
/// open, and with casters left where their geometry is (relief casters,
/// pushed along split normals, come apart at their seams). The warps'
/// perspective can turn faces over, and a point or spot light's near plane
/// can cut a caster open, so they draw every face.
fn culls_closed_casters(settings: &ShadowSettings, view: &ShadowView<'_>) -> bool {
    matches!(view.light, crate::scene::Light::Directional { .. })
        && settings.technique.warp == super::warps::ShadowWarp::NONE
        && !view.casters.relief
}

#[cfg(test)]
mod layout_tests {
    use super::*;

    #[test]
    fn uniforms_match_their_wgsl_structs() {
        let forward =
            crate::render::variant::compose_variant(crate::render::variant::ShaderVariant {
                technique: crate::surface::SurfaceTechnique::FLAT,
                write_depth: false,
                lookup: Default::default(),
                normal_map: false,
            })
            .unwrap();
        crate::shader::assert_layout!(
            forward,
            "ShadowParams",
            ShadowUniform,
            [
                world_to_clip,
                clip_to_world,
                split_far,
                texel_world,
                layers,
                debug_splits,
                normal_offset,
                resolution,
                light_far,
                split_blend,
                projective,
                light_size,
                light,
                split_depth,
                bounds_min,
                bounds_max,
                filter_params,
            ]
        );
        let depth = depth_shader().unwrap();
        crate::shader::assert_layout!(
            depth,
            "LightView",
            LightViewUniform,
            [world_to_clip, light, caster]
        );
    }
}
