//! The forward renderer.
//!
//! [`GpuScene::upload`] turns a [`Scene`] into GPU buffers and textures once;
//! [`Renderer::render`] draws it with a [`SurfaceTechnique`] into an
//! offscreen target and reads the result back. Pipelines are built once per
//! (technique, outputs, sample count, culling) and cached.

mod debug_view;
mod gpu_scene;
mod pipelines;
mod settings;
mod targets;
mod textures;
mod uniforms;
pub mod variant;

pub use debug_view::DebugView;
pub use gpu_scene::GpuScene;
pub use settings::{
    AuxImages, EncodedFrame, RenderOutput, RenderPhases, RenderSettings, ShaderReload,
};

use gpu_scene::SceneLayouts;
use pipelines::{
    create_pipeline, depth_prepass, pipeline_key, uniform_entry, MaterialKind, MaterialLayouts,
    PipelineKey,
};
use targets::{attachment_key, target, AttachmentKey, Targets};
pub use targets::{COLOR_FORMAT, DEPTH_FORMAT};
use uniforms::{frame_uniform, FrameUniform, ObjectUniform, MAX_LIGHTS};

use crate::gpu::GpuContext;
use crate::render::variant::ShaderVariant;
use crate::scene::Scene;
use crate::{Error, Result};
use std::collections::HashMap;
use std::time::Instant;

pub use crate::surface::FIRST_BAKED_BINDING;

/// Draws [`GpuScene`]s. Holds layouts, the sampler and the pipeline cache.
pub struct Renderer {
    object_layout: wgpu::BindGroupLayout,
    materials: MaterialLayouts,
    modules: HashMap<ShaderVariant, wgpu::ShaderModule>,
    pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
    shadow: crate::shadow::pass::ShadowPass,
    /// The frame uniform and its bind group, rewritten each frame.
    frame: (wgpu::Buffer, wgpu::BindGroup),
    /// Depth, MSAA and evaluation attachments, reused while their key
    /// stays the same.
    targets: Option<(AttachmentKey, Targets)>,
    /// [`Renderer::render`]'s colour texture.
    readback: Option<wgpu::Texture>,
    /// Where shaders are read from instead of the built-in sources.
    shader_dir: Option<std::path::PathBuf>,
    /// What the last [`Renderer::prepare`] resolved.
    prepared: Option<Prepared>,
}

/// What [`Renderer::prepare`] resolves once from its settings, scene and
/// format, so that [`Renderer::encode`] looks nothing up by technique.
struct Prepared {
    /// The frame's pipeline key with a plain material kind, the attachment
    /// key and the scene: what `encode` checks it is given again.
    frame_key: PipelineKey,
    attachments: AttachmentKey,
    scene: u64,
    /// By instance: its pipeline and its material's bind group (with the
    /// technique's baked maps).
    draws: Vec<(PipelineKey, wgpu::BindGroup)>,
    casters: crate::shadow::pass::CasterOffset,
}

impl GpuScene {
    /// Uploads every mesh (once per shared mesh), material and texture, for
    /// `renderer`'s layouts.
    pub fn upload(ctx: &GpuContext, renderer: &Renderer, scene: &Scene) -> Result<Self> {
        let layouts = SceneLayouts {
            object: &renderer.object_layout,
            materials: &renderer.materials,
        };
        Self::upload_with(ctx, layouts, scene)
    }
}

impl Renderer {
    pub fn new(ctx: &GpuContext) -> Self {
        let dev = &ctx.device;
        let frame_layout = dev.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame layout"),
            entries: &[uniform_entry(
                0,
                false,
                std::mem::size_of::<FrameUniform>() as u64,
            )],
        });
        let object_layout = dev.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object layout"),
            entries: &[uniform_entry(
                0,
                true,
                std::mem::size_of::<ObjectUniform>() as u64,
            )],
        });
        let shadow = crate::shadow::pass::ShadowPass::new(ctx, &object_layout);
        let sampler = dev.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("material sampler"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            address_mode_w: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        let (frame_buf, frame_bg) = crate::gpu::objects::uniform_with_bind_group(
            ctx,
            "frame uniform",
            std::mem::size_of::<FrameUniform>() as u64,
            &frame_layout,
        );
        let materials = MaterialLayouts {
            sampler,
            frame: frame_layout,
            object: object_layout.clone(),
            shadow: shadow.layout.clone(),
            by_baked: Default::default(),
        };
        Renderer {
            frame: (frame_buf, frame_bg),
            targets: None,
            readback: None,
            shader_dir: None,
            prepared: None,
            object_layout,
            materials,
            modules: HashMap::new(),
            pipelines: HashMap::new(),
            shadow,
        }
    }

    #[allow(clippy::map_entry)] // building a pipeline can fail; entry() cannot return the error
    fn pipeline(&mut self, ctx: &GpuContext, key: PipelineKey) -> Result<&wgpu::RenderPipeline> {
        if !self.pipelines.contains_key(&key) {
            if !self.modules.contains_key(&key.variant) {
                let module = crate::render::variant::compose_variant_from(
                    key.variant,
                    self.shader_dir.as_deref(),
                )?
                .create(&ctx.device);
                ctx.check()?;
                self.modules.insert(key.variant, module);
            }
            let module = &self.modules[&key.variant];
            let baked = key.variant.technique.descriptor().needs.baked_maps.len();
            let (_, layout) = self.materials.get(ctx, baked);
            let pipeline = create_pipeline(ctx, &layout, module, key);
            ctx.check()?;
            self.pipelines.insert(key, pipeline);
        }
        Ok(&self.pipelines[&key])
    }

    /// Reads the forward shaders from `dir`, the crate's `src/` (see
    /// [`crate::render::variant::compose_variant_from`]), from the next
    /// [`Renderer::reload_shaders`] or new variant on; `None` goes back to
    /// the built-in sources.
    pub fn set_shader_dir(&mut self, dir: Option<std::path::PathBuf>) {
        self.shader_dir = dir;
    }

    /// Composes and validates again every forward-shader variant built so
    /// far and every shadow-pass shader (depth, moments, blur), from the
    /// shader directory; only when all of them pass are they replaced (and
    /// their pipelines rebuilt at the next frame), so a compile error leaves
    /// the last good shaders drawing. Returns how many shaders were
    /// reloaded.
    pub fn reload_shaders(&mut self, ctx: &GpuContext) -> Result<usize> {
        let reload = self.compose_reload()?;
        self.apply_reload(ctx, reload)
    }

    /// The first half of [`Renderer::reload_shaders`]: every shader composed
    /// and validated, nothing replaced yet (several renderers reload all or
    /// none).
    pub fn compose_reload(&self) -> Result<ShaderReload> {
        let dir = self.shader_dir.as_deref();
        let shadow = crate::shadow::shaders::ShadowShaders::compose(dir)?;
        let mut forward = Vec::new();
        for &variant in self.modules.keys() {
            let composed = crate::render::variant::compose_variant_from(variant, dir)?;
            composed.validate().map_err(Error::Gpu)?;
            forward.push((variant, composed));
        }
        Ok(ShaderReload { forward, shadow })
    }

    /// The second half: the composed shaders replace the running ones.
    /// Returns how many there were.
    pub fn apply_reload(&mut self, ctx: &GpuContext, reload: ShaderReload) -> Result<usize> {
        let n = reload.forward.len() + reload.shadow.count();
        for (variant, composed) in reload.forward {
            self.modules.insert(variant, composed.create(&ctx.device));
        }
        self.shadow.use_shaders(ctx, reload.shadow);
        ctx.check()?;
        self.pipelines.clear();
        Ok(n)
    }

    /// Builds the pipelines `settings` needs for a colour target of
    /// `format`, writes the frame's uniforms, and makes the depth, MSAA and
    /// evaluation attachments of its size. Call before [`Renderer::encode`]
    /// with the same settings.
    pub fn prepare(
        &mut self,
        ctx: &GpuContext,
        scene: &GpuScene,
        settings: &RenderSettings,
        format: wgpu::TextureFormat,
    ) -> Result<()> {
        settings.validate(ctx)?;
        if settings.lights.len() > MAX_LIGHTS {
            log::warn!(
                "{} lights given; the renderer uses the first {MAX_LIGHTS}",
                settings.lights.len()
            );
        }
        let technique = settings.technique;
        scene.check_needs(technique)?;
        for kind in scene.material_kinds() {
            let key = pipeline_key(settings, format, kind);
            self.pipeline(ctx, key)?;
            if depth_prepass(settings) {
                self.pipeline(ctx, key.prepass())?;
            }
        }
        let key = attachment_key(settings, format);
        if self.targets.as_ref().map(|t| t.0) != Some(key) {
            self.targets = Some((key, Targets::new(ctx, &key)));
        }
        let draws = scene
            .instances
            .iter()
            .map(|inst| {
                let kind = scene.materials[inst.material].kind();
                let bind_group =
                    scene.material_bind_group(ctx, &self.materials, inst.material, technique);
                (pipeline_key(settings, format, kind), bind_group)
            })
            .collect();
        self.prepared = Some(Prepared {
            frame_key: pipeline_key(settings, format, MaterialKind::PLAIN),
            attachments: key,
            scene: scene.id,
            draws,
            casters: crate::shadow::pass::CasterOffset {
                relief: technique.displaces(),
                height_scale: settings.height_scale,
            },
        });
        ctx.queue.write_buffer(
            &self.frame.0,
            0,
            bytemuck::bytes_of(&frame_uniform(settings)),
        );
        Ok(())
    }

    /// Records the shadow passes and the forward pass of a prepared frame
    /// into `enc`, drawing into `target`, a view of a `format` texture of
    /// the settings' size (`format` as given to [`Renderer::prepare`]).
    /// Nothing is submitted or read back; with `settings.timing`, pass the
    /// result to [`Renderer::frame_times`] after submitting.
    pub fn encode(
        &mut self,
        ctx: &GpuContext,
        enc: &mut wgpu::CommandEncoder,
        scene: &GpuScene,
        settings: &RenderSettings,
        target: &wgpu::TextureView,
        format: wgpu::TextureFormat,
    ) -> Result<EncodedFrame> {
        let prepared = self.prepared.as_ref().is_some_and(|p| {
            p.scene == scene.id
                && p.attachments == attachment_key(settings, format)
                && p.frame_key == pipeline_key(settings, format, MaterialKind::PLAIN)
        });
        if !prepared {
            return Err(Error::param(
                "frame",
                "Renderer::encode needs Renderer::prepare with the same scene, settings and format first",
            ));
        }
        // With timestamps inside encoders, one pair of marks spans the
        // whole frame and one more splits off the shadow maps; else the
        // render passes are timed and summed.
        let whole_frame = ctx.features.timestamp_query_inside_encoders;
        let mut timer = (settings.timing && ctx.features.timestamp_query)
            .then(|| crate::gpu::timestamps::GpuTimer::new(ctx, 2));
        let mut intervals = Vec::new();
        if whole_frame {
            timer.as_mut().map(|t| t.mark(enc));
        }
        let (shadow_bg, shadow) =
            self.encode_shadows(ctx, enc, scene, settings, &mut timer, &mut intervals)?;
        // No shadows: the first interval is the main pass.
        if whole_frame && shadow.is_some() && timer.as_mut().is_some_and(|t| t.mark(enc)) {
            intervals.push(if intervals.is_empty() {
                "shadow"
            } else {
                "moments"
            });
        }
        {
            let writes = timer
                .as_mut()
                .filter(|_| !whole_frame)
                .and_then(|t| t.pass_writes())
                .map(|(_, w)| w);
            let targets = &self.targets.as_ref().expect("checked above").1;
            let prepared = self.prepared.as_ref().expect("checked above");
            let prepass = depth_prepass(settings);
            // With a prepass, it starts the main pass's timed span and the
            // shading pass ends it.
            let (prepass_writes, writes) = match writes {
                Some(w) if prepass => {
                    let (first, last) = crate::gpu::timestamps::split_writes(w);
                    (Some(first), Some(last))
                }
                w => (None, w),
            };
            if prepass {
                let mut pass = targets.begin_depth_prepass(enc, prepass_writes);
                self.draw_instances(&mut pass, scene, &shadow_bg, prepared, true);
            }
            let mut pass = targets.begin_pass(enc, target, settings.clear, writes, prepass);
            self.draw_instances(&mut pass, scene, &shadow_bg, prepared, false);
        }
        if let Some(t) = timer.as_mut() {
            if whole_frame && t.mark(enc) {
                intervals.push("main");
            }
            t.resolve(enc);
        }
        Ok(EncodedFrame {
            timer,
            whole_frame,
            intervals,
            shadow,
        })
    }

    /// Draws every instance of `prepared` into `pass`: with its depth-only
    /// pipeline for the prepass, else with its shading one.
    fn draw_instances(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        scene: &GpuScene,
        shadow_bg: &wgpu::BindGroup,
        prepared: &Prepared,
        prepass: bool,
    ) {
        pass.set_bind_group(0, &self.frame.1, &[]);
        pass.set_bind_group(3, shadow_bg, &[]);
        for (i, (key, bind_group)) in prepared.draws.iter().enumerate() {
            let key = if prepass { key.prepass() } else { *key };
            pass.set_pipeline(&self.pipelines[&key]);
            scene.draw_instance(pass, i, Some(bind_group));
        }
    }

    /// The shadow maps' passes for the first light, and the lookup bind
    /// group (a disabled one without shadows).
    fn encode_shadows(
        &mut self,
        ctx: &GpuContext,
        enc: &mut wgpu::CommandEncoder,
        scene: &GpuScene,
        settings: &RenderSettings,
        timer: &mut Option<crate::gpu::timestamps::GpuTimer>,
        intervals: &mut Vec<&'static str>,
    ) -> Result<(
        wgpu::BindGroup,
        Option<crate::shadow::pass::ShadowFrameInfo>,
    )> {
        let (Some(sh), Some(light)) = (settings.shadow, settings.lights.first()) else {
            return Ok((self.shadow.disabled(ctx), None));
        };
        let draw = |pass: &mut wgpu::RenderPass<'_>,
                    cull: &crate::shadow::cull::CasterCull,
                    sides| scene.draw_casters(pass, cull, sides);
        let casters = self.prepared.as_ref().expect("prepared").casters;
        let caster_pad = match casters.relief {
            true => casters.height_scale.unwrap_or(scene.max_height_scale).abs(),
            false => 0.0,
        };
        let view = crate::shadow::pass::ShadowView {
            camera: settings.shadow_camera.as_ref().unwrap_or(&settings.camera),
            aspect: settings.width as f32 / settings.height as f32,
            bounds: &scene.bounds,
            objects: &scene.instance_bounds,
            light,
            casters,
            caster_pad,
            receivers_in_view: settings.shadow_camera.is_none(),
        };
        let (bg, info) = if ctx.features.timestamp_query_inside_encoders {
            // A mark between moment rasterising and filtering.
            let mut between = |enc: &mut wgpu::CommandEncoder| {
                if timer.as_mut().is_some_and(|t| t.mark(enc)) {
                    intervals.push("shadow");
                }
            };
            self.shadow
                .prepare(ctx, enc, &sh, &view, None, &draw, &mut between)?
        } else {
            let writes = timer.as_mut().and_then(|t| t.pass_writes()).map(|(_, w)| w);
            self.shadow
                .prepare(ctx, enc, &sh, &view, writes, &draw, &mut |_| {})?
        };
        Ok((bg, Some(info)))
    }

    /// The shadow maps the last encoded frame looks up, for display.
    pub fn shadow_maps(&self) -> Option<&crate::shadow::pass::ShadowMaps> {
        self.shadow.last_maps()
    }

    /// GPU time of an encoded frame once its commands were submitted (waits
    /// for them): (whole frame, shadow maps), in ms, where timestamps allow.
    pub fn frame_times(
        &self,
        ctx: &GpuContext,
        frame: &EncodedFrame,
    ) -> Result<(Option<f64>, Option<f64>)> {
        let Some(t) = &frame.timer else {
            return Ok((None, None));
        };
        let ms = if frame.whole_frame {
            t.read_intervals_ms(ctx)?
        } else {
            t.read_ms(ctx)?
        };
        let total = (!ms.is_empty()).then(|| ms.iter().sum());
        let shadow = (frame.whole_frame && frame.shadow.is_some()).then(|| {
            Self::passes(frame, &ms)
                .iter()
                .filter(|(pass, _)| *pass != "main")
                .map(|(_, v)| v)
                .sum()
        });
        Ok((total, shadow))
    }

    /// GPU time of each pass of a submitted frame, where timestamps can be
    /// written between passes: `shadow` (depth or moment rasterising),
    /// `moments` (their blur and mips, for vsm and evsm) and `main`, in ms;
    /// empty otherwise. Waits for the frame.
    pub fn pass_times(
        &self,
        ctx: &GpuContext,
        frame: &EncodedFrame,
    ) -> Result<Vec<(&'static str, f64)>> {
        match &frame.timer {
            Some(t) if frame.whole_frame => Ok(Self::passes(frame, &t.read_intervals_ms(ctx)?)),
            _ => Ok(Vec::new()),
        }
    }

    fn passes(frame: &EncodedFrame, intervals_ms: &[f64]) -> Vec<(&'static str, f64)> {
        frame
            .intervals
            .iter()
            .copied()
            .zip(intervals_ms.iter().copied())
            .collect()
    }

    /// Renders `scene` into a texture of its own and reads the image (and
    /// the evaluation targets when `settings.aux` is set) back: prepare,
    /// encode, submit, check, read.
    pub fn render(
        &mut self,
        ctx: &GpuContext,
        scene: &GpuScene,
        settings: &RenderSettings,
    ) -> Result<RenderOutput> {
        let start = Instant::now();
        let (frame, color) = self.draw(ctx, scene, settings)?;
        let submitted = Instant::now();
        ctx.check()?;
        let idle = Instant::now();
        let targets = &self.targets.as_ref().expect("prepared").1;
        let mut out = targets.read(ctx, &color)?;
        let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
        out.phases = RenderPhases {
            encode_ms: ms(start, submitted),
            wait_ms: ms(submitted, idle),
            readback_ms: ms(idle, Instant::now()),
        };
        (out.gpu_ms, out.shadow_ms) = self.frame_times(ctx, &frame)?;
        out.shadow = frame.shadow;
        Ok(out)
    }

    /// [`Renderer::render`] without reading anything back, for frames that
    /// are only timed: their [`Renderer::frame_times`].
    pub fn render_unread(
        &mut self,
        ctx: &GpuContext,
        scene: &GpuScene,
        settings: &RenderSettings,
    ) -> Result<(Option<f64>, Option<f64>)> {
        let (frame, _) = self.draw(ctx, scene, settings)?;
        ctx.check()?;
        self.frame_times(ctx, &frame)
    }

    /// Prepares, encodes and submits a frame into the read-back colour
    /// texture; returns the frame and that texture.
    fn draw(
        &mut self,
        ctx: &GpuContext,
        scene: &GpuScene,
        settings: &RenderSettings,
    ) -> Result<(EncodedFrame, wgpu::Texture)> {
        self.prepare(ctx, scene, settings, COLOR_FORMAT)?;
        let color = self.readback_target(ctx, settings.width, settings.height);
        let view = color.create_view(&Default::default());
        let mut enc = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("forward frame"),
            });
        let frame = self.encode(ctx, &mut enc, scene, settings, &view, COLOR_FORMAT)?;
        ctx.queue.submit([enc.finish()]);
        Ok((frame, color))
    }

    /// The colour texture [`Renderer::render`] draws into and reads back,
    /// kept while the size stays the same.
    fn readback_target(&mut self, ctx: &GpuContext, w: u32, h: u32) -> wgpu::Texture {
        match &self.readback {
            Some(t) if t.width() == w && t.height() == h => t.clone(),
            _ => {
                let t = target(ctx, "colour target", w, h, 1, COLOR_FORMAT, true);
                self.readback = Some(t.clone());
                t
            }
        }
    }
}
