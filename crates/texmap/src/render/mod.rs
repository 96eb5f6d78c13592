//! The forward renderer.
//!
//! [`GpuScene::upload`] turns a [`Scene`] into GPU buffers and textures once;
//! [`Renderer::render`] draws it with a [`SurfaceTechnique`] into an
//! offscreen target and reads the result back. Pipelines are built once per
//! (technique, outputs, sample count, culling) and cached.

mod debug_view;
mod textures;

pub use debug_view::DebugView;

use crate::gpu::vertex::GpuVertex;
use crate::gpu::{readback, GpuContext};
use crate::scene::{Camera, Light, Scene};
use crate::surface::{FragmentOutputs, ShaderVariant, SurfaceParams, SurfaceTechnique};
use crate::{Error, Result};
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};
use std::collections::HashMap;
use std::sync::Arc;
use std::time::Instant;
use wgpu::util::DeviceExt;

/// Colour target format: 8-bit sRGB, so shading happens in linear space.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The surface evaluation target holds f32 values as raw bits: 32-bit
/// integer targets are renderable on every backend (GL's llvmpipe cannot
/// render to Rgba32Float), and the bits read back are the shader's floats.
const SURFACE_AUX_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;
const NORMALS_AUX_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
const MAX_LIGHTS: usize = 4;
const OBJECT_STRIDE: u64 = 256;

pub use crate::surface::FIRST_BAKED_BINDING;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct GpuLight {
    vector: [f32; 4],
    color: [f32; 4],
    /// Spot lights: the unit direction it shines and cos(outer angle).
    cone: [f32; 4],
    /// Spot lights: 1 / (cos inner − cos outer).
    cone_scale: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct SurfaceParamsUniform {
    min_steps: u32,
    max_steps: u32,
    binary_steps: u32,
    flags: u32,
    shadow_softness: f32,
    shadow_steps: u32,
    cone_steps: u32,
    _pad: u32,
}

impl From<&SurfaceParams> for SurfaceParamsUniform {
    fn from(p: &SurfaceParams) -> Self {
        SurfaceParamsUniform {
            min_steps: p.min_steps,
            max_steps: p.max_steps,
            binary_steps: p.binary_steps,
            flags: p.depth_bias as u32
                | (p.self_shadow as u32) << 1
                | (p.parallax_offset as u32) << 2,
            shadow_softness: p.shadow_softness,
            shadow_steps: p.shadow_steps,
            cone_steps: p.cone_steps,
            _pad: 0,
        }
    }
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct FrameUniform {
    world_to_clip: [[f32; 4]; 4],
    world_to_view: [[f32; 4]; 4],
    eye: [f32; 4],
    ambient: [f32; 4],
    light_count: u32,
    debug_view: u32,
    /// Every material's height scale (negative: each material's own).
    height_scale: f32,
    normal_y_sign: f32,
    lights: [GpuLight; MAX_LIGHTS],
    surface: SurfaceParamsUniform,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ObjectUniform {
    model_to_world: [[f32; 4]; 4],
    normal_to_world: [[f32; 4]; 4],
    /// x: the depth of the object's relief (its material's height scale),
    /// y: 1 where the material has a height map; the shadow passes push
    /// such casters to the bottom of their relief for displacing
    /// techniques (`LightView.caster`).
    shadow_offset: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct MaterialUniform {
    base_color: [f32; 4],
    height_texel: [f32; 2],
    height_scale: f32,
    normal_scale: f32,
    specular: f32,
    shininess: f32,
    uv_scale: f32,
    _pad: f32,
    has_base: u32,
    has_normal: u32,
    has_height: u32,
    height_is_depth: u32,
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

struct GpuMaterial {
    name: String,
    uniform: wgpu::Buffer,
    base: MaterialUniform,
    /// The bind group of techniques that read no baked map.
    bind_group: wgpu::BindGroup,
    /// Base colour, normal and height views (bindings 1 to 3).
    views: [wgpu::TextureView; 3],
    baked: HashMap<String, wgpu::TextureView>,
    /// Bind groups with the baked maps of a technique, by technique name.
    with_baked: std::sync::Mutex<HashMap<&'static str, wgpu::BindGroup>>,
    double_sided: bool,
}

impl GpuMaterial {
    fn kind(&self) -> MaterialKind {
        MaterialKind {
            double_sided: self.double_sided,
            normal_map: self.base.has_normal != 0,
        }
    }

    /// Whether this material has what `technique` requires, as one line
    /// naming the material, the map and the technique.
    fn check_needs(&self, technique: SurfaceTechnique) -> Result<()> {
        use crate::surface::MapUse;
        let needs = &technique.descriptor().needs;
        let missing = |what: &str| {
            Err(Error::param(
                "material",
                format!(
                    "'{}' has no {what}, which surface technique '{}' needs",
                    self.name,
                    technique.name()
                ),
            ))
        };
        if needs.height_map == MapUse::Required && self.base.has_height == 0 {
            return missing("height map");
        }
        if needs.normal_map == MapUse::Required && self.base.has_normal == 0 {
            return missing("normal map");
        }
        for map in needs.baked_maps {
            if !self.baked.contains_key(map.name) {
                return missing(&format!("baked '{}' map", map.name));
            }
        }
        Ok(())
    }
}

struct GpuInstance {
    mesh: usize,
    material: usize,
}

/// A scene's geometry and materials on the GPU.
pub struct GpuScene {
    meshes: Vec<GpuMesh>,
    materials: Vec<GpuMaterial>,
    instances: Vec<GpuInstance>,
    /// Kept with the bind group that reads it.
    _objects: wgpu::Buffer,
    objects_bind_group: wgpu::BindGroup,
    /// The scene's lights, camera and ambient as imported (for defaults).
    pub lights: Vec<Light>,
    pub camera: Option<Camera>,
    pub ambient: Vec3,
    /// World bounds of all instances (shadow maps are fitted to them).
    pub bounds: crate::scene::Aabb,
    /// World bounds of each instance (splits focus on those they hold).
    pub instance_bounds: Vec<crate::scene::Aabb>,
}

/// What to draw and how.
#[derive(Clone, Debug)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub technique: SurfaceTechnique,
    /// Parameters of the height-field techniques.
    pub surface: SurfaceParams,
    pub camera: Camera,
    /// At most four lights are used; extras are ignored with a warning.
    pub lights: Vec<Light>,
    pub ambient: Vec3,
    /// Overrides every material's height scale (world units).
    pub height_scale: Option<f32>,
    /// 1 (off) or 4.
    pub msaa: u32,
    /// Also produce the evaluation targets (forces MSAA off).
    pub aux: bool,
    /// Flip the normal map's green channel (a control for tangent tests).
    pub flip_normal_y: bool,
    /// Linear background colour.
    pub clear: [f64; 4],
    /// Measure the pass's GPU time with timestamp queries (where supported).
    pub timing: bool,
    /// Shadow mapping for the first light (directional lights only).
    pub shadow: Option<crate::shadow::ShadowSettings>,
    /// The camera the shadow maps are fitted to and split for (default:
    /// `camera`). `eval stability` draws one fixed view with maps fitted
    /// to a moving camera, so every pixel keeps its surface point.
    pub shadow_camera: Option<Camera>,
    /// Draw one quantity in place of the shaded colour (not in `aux`'s
    /// colour target, which stays shaded).
    pub debug_view: DebugView,
}

impl RenderSettings {
    pub fn new(width: u32, height: u32, technique: SurfaceTechnique, camera: Camera) -> Self {
        RenderSettings {
            width,
            height,
            technique,
            surface: SurfaceParams::default(),
            camera,
            lights: Vec::new(),
            ambient: Vec3::splat(0.05),
            height_scale: None,
            msaa: 1,
            aux: false,
            flip_normal_y: false,
            clear: [0.02, 0.02, 0.03, 1.0],
            timing: false,
            shadow: None,
            shadow_camera: None,
            debug_view: DebugView::Off,
        }
    }

    fn validate(&self, ctx: &GpuContext) -> Result<()> {
        ctx.check_target_size(self.width, self.height)?;
        self.surface.validate()?;
        if !matches!(self.msaa, 1 | 4) {
            return Err(Error::param("msaa", format!("{} is not 1 or 4", self.msaa)));
        }
        if let Some(s) = self.height_scale {
            if !(s.is_finite() && s >= 0.0) {
                return Err(Error::param(
                    "height scale",
                    format!("{s} must be finite and >= 0"),
                ));
            }
        }
        let c = &self.camera;
        if !(c.near > 0.0 && c.far > c.near && c.near.is_finite() && c.far.is_finite()) {
            return Err(Error::param(
                "camera",
                format!("near {} and far {} need 0 < near < far", c.near, c.far),
            ));
        }
        if (c.target - c.eye).length_squared() < 1e-12
            || !c.eye.is_finite()
            || !c.target.is_finite()
        {
            return Err(Error::param(
                "camera",
                "eye and target must differ and be finite",
            ));
        }
        for l in &self.lights {
            if let Some(p) = l.position() {
                let range = match l {
                    Light::Point { range, .. } | Light::Spot { range, .. } => *range,
                    Light::Directional { .. } => 1.0,
                };
                if !(p.is_finite() && range.is_finite() && range > 0.0) {
                    return Err(Error::param(
                        "light",
                        "position must be finite and range finite and > 0",
                    ));
                }
            }
            if let Light::Spot { direction, .. } | Light::Directional { direction, .. } = l {
                if !direction.is_finite() || direction.length_squared() < 1e-12 {
                    return Err(Error::param(
                        "light",
                        "direction must be non-zero and finite",
                    ));
                }
            }
        }
        Ok(())
    }
}

/// A rendered image with, when asked for, the evaluation targets.
pub struct RenderOutput {
    pub color: image::RgbaImage,
    pub aux: Option<AuxImages>,
    /// GPU time of the shadow and forward passes, when timing was asked for
    /// and the adapter has timestamp queries.
    pub gpu_ms: Option<f64>,
    /// The part of `gpu_ms` spent on shadow maps (depth or moment passes,
    /// prefiltering, mips), where timestamps can be written between passes.
    pub shadow_ms: Option<f64>,
    /// Split placement and texel count when shadows were drawn.
    pub shadow: Option<crate::shadow::pass::ShadowFrameInfo>,
    /// Where [`Renderer::render`]'s wall-clock time went.
    pub phases: RenderPhases,
}

/// Shaders composed and validated for [`Renderer::apply_reload`].
pub struct ShaderReload {
    forward: Vec<(ShaderVariant, crate::shader::Composed)>,
    shadow: crate::shadow::pass::ShadowShaders,
}

/// Wall-clock phases of one [`Renderer::render`] call, in milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RenderPhases {
    /// Preparing, recording and submitting the frame.
    pub encode_ms: f64,
    /// Waiting for the GPU to finish it.
    pub wait_ms: f64,
    /// Copying the image (and the evaluation targets) back to memory.
    pub readback_ms: f64,
}

/// Per-pixel evaluation data, row-major, top row first.
pub struct AuxImages {
    pub width: u32,
    pub height: u32,
    /// (u, v, height reads, self-shadow); all zero where nothing was drawn.
    pub surface: Vec<[f32; 4]>,
    /// (shading normal xyz in world space, vertex normal's view-space z);
    /// all zero where nothing was drawn.
    pub normals: Vec<[f32; 4]>,
}

impl AuxImages {
    /// Whether any surface covers pixel `i`.
    pub fn covered(&self, i: usize) -> bool {
        let n = self.normals[i];
        n[0] != 0.0 || n[1] != 0.0 || n[2] != 0.0
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct PipelineKey {
    variant: ShaderVariant,
    outputs: FragmentOutputs,
    samples: u32,
    double_sided: bool,
    format: wgpu::TextureFormat,
}

/// What a material changes in its pipeline.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
struct MaterialKind {
    double_sided: bool,
    normal_map: bool,
}

fn pipeline_key(
    s: &RenderSettings,
    format: wgpu::TextureFormat,
    kind: MaterialKind,
) -> PipelineKey {
    PipelineKey {
        variant: ShaderVariant {
            technique: s.technique,
            write_depth: s.surface.write_depth && s.technique.displaces(),
            lookup: crate::shadow::ShadowLookup::for_frame(s.shadow.as_ref(), !s.lights.is_empty()),
            normal_map: kind.normal_map,
        },
        outputs: if s.aux {
            FragmentOutputs::Aux
        } else if s.debug_view != DebugView::Off || s.shadow.is_some_and(|sh| sh.debug_splits) {
            FragmentOutputs::Debug
        } else {
            FragmentOutputs::Color
        },
        samples: if s.aux { 1 } else { s.msaa },
        double_sided: kind.double_sided,
        format,
    }
}

/// What the renderer's own attachments are made for.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
struct AttachmentKey {
    width: u32,
    height: u32,
    samples: u32,
    aux: bool,
    format: wgpu::TextureFormat,
}

fn attachment_key(s: &RenderSettings, format: wgpu::TextureFormat) -> AttachmentKey {
    AttachmentKey {
        width: s.width,
        height: s.height,
        samples: if s.aux { 1 } else { s.msaa },
        aux: s.aux,
        format,
    }
}

/// A frame [`Renderer::encode`] recorded.
pub struct EncodedFrame {
    timer: Option<crate::gpu::timestamps::GpuTimer>,
    whole_frame: bool,
    /// With marks inside the encoder: the pass each interval between
    /// consecutive marks timed (`shadow`, `moments`, `main`).
    intervals: Vec<&'static str>,
    /// Split placement and texel count when shadows were drawn.
    pub shadow: Option<crate::shadow::pass::ShadowFrameInfo>,
}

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
}

/// Material bind group layouts (group 2: uniform, base colour, normal and
/// height maps, sampler, then a technique's baked maps) and the forward
/// pipeline layouts around them, by the number of baked maps.
struct MaterialLayouts {
    sampler: wgpu::Sampler,
    /// Groups 0, 1 and 3: frame, object, shadow lookup.
    frame: wgpu::BindGroupLayout,
    object: wgpu::BindGroupLayout,
    shadow: wgpu::BindGroupLayout,
    by_baked: std::sync::Mutex<HashMap<usize, (wgpu::BindGroupLayout, wgpu::PipelineLayout)>>,
}

impl MaterialLayouts {
    fn get(&self, ctx: &GpuContext, baked: usize) -> (wgpu::BindGroupLayout, wgpu::PipelineLayout) {
        let mut map = self.by_baked.lock().unwrap_or_else(|e| e.into_inner());
        map.entry(baked)
            .or_insert_with(|| {
                let mut entries = vec![
                    uniform_entry(0, false, std::mem::size_of::<MaterialUniform>() as u64),
                    texture_entry(1),
                    texture_entry(2),
                    texture_entry(3),
                    crate::gpu::objects::sampler_entry(4, wgpu::SamplerBindingType::Filtering),
                ];
                entries.extend((0..baked as u32).map(|i| texture_entry(FIRST_BAKED_BINDING + i)));
                let layout =
                    ctx.device
                        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                            label: Some(&format!("material layout ({baked} baked maps)")),
                            entries: &entries,
                        });
                let pipeline = ctx
                    .device
                    .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                        label: Some(&format!("forward layout ({baked} baked maps)")),
                        bind_group_layouts: &[
                            Some(&self.frame),
                            Some(&self.object),
                            Some(&layout),
                            Some(&self.shadow),
                        ],
                        immediate_size: 0,
                    });
                (layout, pipeline)
            })
            .clone()
    }
}

/// A material's bind group with `baked` views at [`FIRST_BAKED_BINDING`]….
fn material_bind_group(
    ctx: &GpuContext,
    layouts: &MaterialLayouts,
    name: &str,
    uniform: &wgpu::Buffer,
    views: &[wgpu::TextureView; 3],
    baked: &[&wgpu::TextureView],
) -> wgpu::BindGroup {
    let (layout, _) = layouts.get(ctx, baked.len());
    let mut entries = vec![
        wgpu::BindGroupEntry {
            binding: 0,
            resource: uniform.as_entire_binding(),
        },
        wgpu::BindGroupEntry {
            binding: 4,
            resource: wgpu::BindingResource::Sampler(&layouts.sampler),
        },
    ];
    for (i, v) in views.iter().chain(baked.iter().copied()).enumerate() {
        let binding = if i < 3 {
            1 + i as u32
        } else {
            FIRST_BAKED_BINDING + (i - 3) as u32
        };
        entries.push(wgpu::BindGroupEntry {
            binding,
            resource: wgpu::BindingResource::TextureView(v),
        });
    }
    ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(&format!("material '{name}' ({} baked maps)", baked.len())),
        layout: &layout,
        entries: &entries,
    })
}

fn uniform_entry(binding: u32, dynamic: bool, size: u64) -> wgpu::BindGroupLayoutEntry {
    crate::gpu::objects::uniform_entry(
        binding,
        wgpu::ShaderStages::VERTEX_FRAGMENT,
        dynamic,
        Some(size),
    )
}

fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    crate::gpu::objects::float_texture_entry(binding, wgpu::TextureViewDimension::D2)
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
                let module =
                    crate::surface::compose_variant_from(key.variant, self.shader_dir.as_deref())?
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
    /// [`crate::surface::compose_variant_from`]), from the next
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
        let shadow = crate::shadow::pass::ShadowShaders::compose(dir)?;
        let mut forward = Vec::new();
        for &variant in self.modules.keys() {
            let composed = crate::surface::compose_variant_from(variant, dir)?;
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
        scene.check_needs(settings.technique)?;
        for kind in scene.material_kinds() {
            self.pipeline(ctx, pipeline_key(settings, format, kind))?;
        }
        let key = attachment_key(settings, format);
        if self.targets.as_ref().map(|t| t.0) != Some(key) {
            self.targets = Some((key, Targets::new(ctx, &key)));
        }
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
        let key = attachment_key(settings, format);
        let prepared = self.targets.as_ref().is_some_and(|t| t.0 == key)
            && scene.material_kinds().into_iter().all(|kind| {
                self.pipelines
                    .contains_key(&pipeline_key(settings, format, kind))
            });
        if !prepared {
            return Err(Error::param(
                "frame",
                "Renderer::encode needs Renderer::prepare with the same settings and format first",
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
            let mut pass = targets.begin_pass(enc, target, settings.clear, writes);
            pass.set_bind_group(0, &self.frame.1, &[]);
            pass.set_bind_group(3, &shadow_bg, &[]);
            for (i, inst) in scene.instances.iter().enumerate() {
                let mat = &scene.materials[inst.material];
                let key = pipeline_key(settings, format, mat.kind());
                pass.set_pipeline(&self.pipelines[&key]);
                let bg = scene.material_bind_group(
                    ctx,
                    &self.materials,
                    inst.material,
                    settings.technique,
                );
                scene.draw_instance(&mut pass, i, Some(&bg));
            }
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
        let draw = |pass: &mut wgpu::RenderPass<'_>| scene.draw_geometry(pass);
        let view = crate::shadow::pass::ShadowView {
            camera: settings.shadow_camera.as_ref().unwrap_or(&settings.camera),
            aspect: settings.width as f32 / settings.height as f32,
            bounds: &scene.bounds,
            objects: &scene.instance_bounds,
            light,
            casters: crate::shadow::pass::CasterOffset {
                relief: settings.technique.displaces(),
                height_scale: settings.height_scale,
            },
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

fn create_pipeline(
    ctx: &GpuContext,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    key: PipelineKey,
) -> wgpu::RenderPipeline {
    let color = Some(wgpu::ColorTargetState {
        format: key.format,
        blend: None,
        write_mask: wgpu::ColorWrites::ALL,
    });
    let aux_targets = [
        color.clone(),
        Some(SURFACE_AUX_FORMAT.into()),
        Some(NORMALS_AUX_FORMAT.into()),
    ];
    let color_only = [color];
    let (entry, targets): (&str, &[Option<wgpu::ColorTargetState>]) = match key.outputs {
        FragmentOutputs::Color => ("fs_main", &color_only),
        FragmentOutputs::Debug => ("fs_debug", &color_only),
        FragmentOutputs::Aux => ("fs_aux", &aux_targets),
    };
    ctx.device
        .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&format!(
                "forward pipeline ({:?}, {:?}, {entry}, x{}, {})",
                key.variant,
                key.format,
                key.samples,
                if key.double_sided {
                    "double-sided"
                } else {
                    "back-culled"
                }
            )),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(GpuVertex::LAYOUT)],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                front_face: wgpu::FrontFace::Ccw,
                cull_mode: if key.double_sided {
                    None
                } else {
                    Some(wgpu::Face::Back)
                },
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState {
                count: key.samples,
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                targets,
            }),
            multiview_mask: None,
            cache: None,
        })
}

fn mat4_cols(m: Mat4) -> [[f32; 4]; 4] {
    m.to_cols_array_2d()
}

/// The eye as the shaders take it: a point (w = 1) for a perspective
/// camera; for an orthographic one the direction toward the viewer (w = 0),
/// the same at every pixel.
fn eye_uniform(camera: &crate::scene::Camera) -> [f32; 4] {
    match camera.orthographic {
        Some(_) => (-camera.forward()).extend(0.0).to_array(),
        None => camera.eye.extend(1.0).to_array(),
    }
}

fn frame_uniform(s: &RenderSettings) -> FrameUniform {
    let aspect = s.width as f32 / s.height as f32;
    let mut lights = [GpuLight::zeroed(); MAX_LIGHTS];
    for (slot, l) in lights.iter_mut().zip(&s.lights) {
        *slot = match *l {
            Light::Directional { direction, color } => GpuLight {
                vector: [direction.x, direction.y, direction.z, 0.0],
                color: [color.x, color.y, color.z, 0.0],
                ..GpuLight::zeroed()
            },
            Light::Point {
                position,
                color,
                range,
            } => GpuLight {
                vector: [position.x, position.y, position.z, 1.0],
                color: [color.x, color.y, color.z, range],
                ..GpuLight::zeroed()
            },
            Light::Spot {
                position,
                direction,
                color,
                range,
                inner_angle,
                outer_angle,
            } => {
                let d = direction.normalize_or(Vec3::NEG_Y);
                let (cos_inner, cos_outer) = (inner_angle.cos(), outer_angle.cos());
                GpuLight {
                    vector: [position.x, position.y, position.z, 2.0],
                    color: [color.x, color.y, color.z, range],
                    cone: [d.x, d.y, d.z, cos_outer],
                    cone_scale: [1.0 / (cos_inner - cos_outer).max(1e-3), 0.0, 0.0, 0.0],
                }
            }
        };
    }
    FrameUniform {
        world_to_clip: mat4_cols(s.camera.world_to_clip(aspect)),
        world_to_view: mat4_cols(s.camera.world_to_view()),
        eye: eye_uniform(&s.camera),
        ambient: s.ambient.extend(0.0).to_array(),
        light_count: s.lights.len().min(MAX_LIGHTS) as u32,
        debug_view: s.debug_view.id(),
        height_scale: s.height_scale.unwrap_or(-1.0),
        normal_y_sign: if s.flip_normal_y { -1.0 } else { 1.0 },
        lights,
        surface: (&s.surface).into(),
    }
}

/// The attachments the renderer owns: MSAA colour, depth and the
/// evaluation targets. The colour target is the caller's.
struct Targets {
    msaa_color: Option<wgpu::Texture>,
    depth: wgpu::Texture,
    aux: Option<(wgpu::Texture, wgpu::Texture)>,
}

fn target(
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
    fn new(ctx: &GpuContext, k: &AttachmentKey) -> Self {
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

    fn begin_pass<'e>(
        &self,
        enc: &'e mut wgpu::CommandEncoder,
        color_view: &wgpu::TextureView,
        clear: [f64; 4],
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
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
        enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("forward pass"),
            color_attachments: &attachments,
            depth_stencil_attachment: Some(crate::gpu::objects::cleared_depth(
                &depth_view,
                wgpu::StoreOp::Discard,
            )),
            timestamp_writes,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }

    /// Reads `color` (Rgba8) and the evaluation targets back.
    fn read(&self, ctx: &GpuContext, color: &wgpu::Texture) -> Result<RenderOutput> {
        let (w, h) = (color.width(), color.height());
        let bytes = readback::read_texture(ctx, color, 4)?;
        let color = image::RgbaImage::from_raw(w, h, bytes)
            .ok_or_else(|| Error::Gpu("colour readback has the wrong size".into()))?;
        let aux = match &self.aux {
            None => None,
            Some((surface, normals)) => {
                let s = readback::read_texture(ctx, surface, 16)?;
                let n = readback::read_texture(ctx, normals, 8)?;
                let surface: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&s);
                let halves: Vec<u16> = bytemuck::pod_collect_to_vec(&n);
                let normals = halves
                    .chunks_exact(4)
                    .map(|c| std::array::from_fn(|i| half::f16::from_bits(c[i]).to_f32()))
                    .collect();
                Some(AuxImages {
                    width: w,
                    height: h,
                    surface,
                    normals,
                })
            }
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

impl GpuScene {
    /// The distinct pipeline needs of the scene's materials (one plain
    /// kind for a scene without any, so that shaders are still built and
    /// checked).
    fn material_kinds(&self) -> Vec<MaterialKind> {
        let mut kinds: Vec<MaterialKind> = Vec::new();
        for k in self.materials.iter().map(GpuMaterial::kind) {
            if !kinds.contains(&k) {
                kinds.push(k);
            }
        }
        if kinds.is_empty() {
            kinds.push(MaterialKind {
                double_sided: false,
                normal_map: false,
            });
        }
        kinds
    }

    /// Draws every instance's geometry (no material), for depth-only passes
    /// whose bind group 1 is the object layout.
    pub(crate) fn draw_geometry(&self, pass: &mut wgpu::RenderPass<'_>) {
        for i in 0..self.instances.len() {
            self.draw_instance(pass, i, None);
        }
    }

    /// Draws instance `i` with its object uniform (group 1) and, when
    /// given, a material bind group (group 2).
    fn draw_instance(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        i: usize,
        material: Option<&wgpu::BindGroup>,
    ) {
        let mesh = &self.meshes[self.instances[i].mesh];
        pass.set_bind_group(
            1,
            &self.objects_bind_group,
            &[(i as u64 * OBJECT_STRIDE) as u32],
        );
        if let Some(bg) = material {
            pass.set_bind_group(2, bg, &[]);
        }
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.index_count, 0, 0..1);
    }

    /// Fails, in one line, when a drawn material lacks a map `technique`
    /// requires (bake them with `bake::at_load` and upload again).
    pub fn check_needs(&self, technique: SurfaceTechnique) -> Result<()> {
        for inst in &self.instances {
            self.materials[inst.material].check_needs(technique)?;
        }
        Ok(())
    }

    /// Writes each material's uniform with the frame's overrides.
    /// Material `index`'s bind group for `technique`: the plain one, or one
    /// with the technique's baked maps at bindings
    /// [`FIRST_BAKED_BINDING`]… (made once per technique).
    fn material_bind_group(
        &self,
        ctx: &GpuContext,
        layouts: &MaterialLayouts,
        index: usize,
        technique: SurfaceTechnique,
    ) -> wgpu::BindGroup {
        let m = &self.materials[index];
        let maps = technique.descriptor().needs.baked_maps;
        if maps.is_empty() {
            return m.bind_group.clone();
        }
        let mut groups = m.with_baked.lock().unwrap_or_else(|e| e.into_inner());
        groups
            .entry(technique.name())
            .or_insert_with(|| {
                let baked: Vec<&wgpu::TextureView> =
                    maps.iter().map(|b| &m.baked[b.name]).collect();
                material_bind_group(ctx, layouts, &m.name, &m.uniform, &m.views, &baked)
            })
            .clone()
    }

    /// Uploads every mesh (once per shared mesh), material and texture.
    pub fn upload(ctx: &GpuContext, renderer: &Renderer, scene: &Scene) -> Result<Self> {
        let object_layout = &renderer.object_layout;
        let dev = &ctx.device;
        let mut mesh_index: HashMap<*const crate::scene::Mesh, usize> = HashMap::new();
        let mut meshes = Vec::new();
        let mut instances = Vec::new();
        for inst in &scene.instances {
            let key = Arc::as_ptr(&inst.mesh);
            let mi = match mesh_index.get(&key) {
                Some(&i) => i,
                None => {
                    meshes.push(upload_mesh(ctx, &inst.mesh)?);
                    mesh_index.insert(key, meshes.len() - 1);
                    meshes.len() - 1
                }
            };
            if inst.material >= scene.materials.len() {
                return Err(Error::param(
                    "scene",
                    format!(
                        "instance uses material {} of {}",
                        inst.material,
                        scene.materials.len()
                    ),
                ));
            }
            instances.push(GpuInstance {
                mesh: mi,
                material: inst.material,
            });
        }
        let mut object_bytes =
            vec![0u8; (scene.instances.len().max(1) as u64 * OBJECT_STRIDE) as usize];
        for (i, inst) in scene.instances.iter().enumerate() {
            let m = inst.model_to_world;
            let n = Mat4::from_mat3(glam::Mat3::from_mat4(m).inverse().transpose());
            let material = scene.materials.get(inst.material).map(material_uniform);
            let relief = material.map_or([0.0; 2], |u| [u.height_scale, u.has_height as f32]);
            let u = ObjectUniform {
                model_to_world: mat4_cols(m),
                normal_to_world: mat4_cols(n),
                shadow_offset: [relief[0], relief[1], 0.0, 0.0],
            };
            let off = i * OBJECT_STRIDE as usize;
            object_bytes[off..off + std::mem::size_of::<ObjectUniform>()]
                .copy_from_slice(bytemuck::bytes_of(&u));
        }
        let objects = dev.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("object uniforms"),
            contents: &object_bytes,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let objects_bind_group = dev.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("object bind group"),
            layout: object_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &objects,
                    offset: 0,
                    size: wgpu::BufferSize::new(std::mem::size_of::<ObjectUniform>() as u64),
                }),
            }],
        });
        let mut cache = textures::TextureCache::default();
        let materials = scene
            .materials
            .iter()
            .map(|m| upload_material(ctx, &renderer.materials, &mut cache, m))
            .collect::<Result<Vec<_>>>()?;
        ctx.check()?;
        Ok(GpuScene {
            meshes,
            materials,
            instances,
            _objects: objects,
            objects_bind_group,
            lights: scene.lights.clone(),
            camera: scene.camera,
            ambient: scene.ambient,
            bounds: scene.bounds(),
            instance_bounds: scene.instance_bounds(),
        })
    }
}

fn upload_mesh(ctx: &GpuContext, mesh: &crate::scene::Mesh) -> Result<GpuMesh> {
    mesh.validate()?;
    let mut owned;
    let n = mesh.positions.len();
    let mesh = if mesh.tangents.len() != n {
        owned = mesh.clone();
        owned.ensure_tangents();
        &owned
    } else {
        mesh
    };
    let fitted;
    let curvatures = if mesh.curvatures.len() == n {
        &mesh.curvatures
    } else {
        fitted = crate::scene::curvature::fit(mesh);
        &fitted
    };
    let vertices: Vec<GpuVertex> = (0..mesh.positions.len())
        .map(|i| GpuVertex {
            position: mesh.positions[i],
            normal: mesh.normals[i],
            uv: mesh.uvs[i],
            tangent: mesh.tangents[i],
            curvature: curvatures[i],
        })
        .collect();
    let label = "mesh";
    let vb = ctx
        .device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
    let indices = if mesh.indices.is_empty() {
        &[0u32, 0, 0][..]
    } else {
        &mesh.indices[..]
    };
    let ib = ctx
        .device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("mesh indices"),
            contents: bytemuck::cast_slice(indices),
            usage: wgpu::BufferUsages::INDEX,
        });
    Ok(GpuMesh {
        vertices: vb,
        indices: ib,
        index_count: mesh.indices.len() as u32,
    })
}

fn upload_material(
    ctx: &GpuContext,
    layouts: &MaterialLayouts,
    cache: &mut textures::TextureCache,
    m: &crate::scene::Material,
) -> Result<GpuMaterial> {
    let max = ctx.max_texture_dim();
    let base = cache.rgba(
        ctx,
        m.base_color_texture.as_ref(),
        true,
        [255, 255, 255, 255],
        max,
    )?;
    let normal = cache.rgba(
        ctx,
        m.normal_texture.as_ref(),
        false,
        [128, 128, 255, 255],
        max,
    )?;
    let height = cache.height(ctx, m.height_map.as_ref(), max)?;
    let baked = m
        .baked
        .iter()
        .map(|(name, img)| Ok((name.clone(), cache.baked(ctx, img, max)?)))
        .collect::<Result<HashMap<_, _>>>()?;
    if !(m.height_scale.is_finite() && m.height_scale >= 0.0) {
        return Err(Error::param(
            "height scale",
            format!(
                "{} must be finite and >= 0 (material '{}')",
                m.height_scale, m.name
            ),
        ));
    }
    let uniform = material_uniform(m);
    let buf = ctx
        .device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(&format!("material '{}' uniform", m.name)),
            contents: bytemuck::bytes_of(&uniform),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
    let views = [base, normal, height];
    let bind_group = material_bind_group(ctx, layouts, &m.name, &buf, &views, &[]);
    Ok(GpuMaterial {
        name: m.name.clone(),
        uniform: buf,
        base: uniform,
        bind_group,
        views,
        baked,
        with_baked: Default::default(),
        double_sided: m.double_sided,
    })
}

fn material_uniform(m: &crate::scene::Material) -> MaterialUniform {
    let (hw, hh) = m
        .height_map
        .as_ref()
        .map(|h| (h.width, h.height))
        .unwrap_or((1, 1));
    MaterialUniform {
        base_color: m.base_color.to_array(),
        height_texel: [1.0 / hw as f32, 1.0 / hh as f32],
        height_scale: m.height_scale,
        normal_scale: m.normal_scale,
        specular: m.specular,
        shininess: m.shininess.max(1.0),
        uv_scale: m.uv_scale,
        _pad: 0.0,
        has_base: m.base_color_texture.is_some() as u32,
        has_normal: m.normal_texture.is_some() as u32,
        has_height: m.height_map.is_some() as u32,
        height_is_depth: (m.height_convention == crate::scene::HeightConvention::Depth) as u32,
    }
}

#[cfg(test)]
mod layout_tests {
    use super::*;

    /// Every uniform struct the forward pass writes has naga's layout of
    /// its WGSL twin in `shader/shared.wgsl`: size and every field's offset.
    #[test]
    fn forward_uniforms_match_their_wgsl_structs() {
        let forward = crate::surface::compose_variant(crate::surface::ShaderVariant {
            technique: crate::surface::SurfaceTechnique::POM,
            write_depth: true,
            lookup: Default::default(),
            normal_map: false,
        })
        .unwrap();
        crate::shader::assert_layout!(
            forward,
            "GpuLight",
            GpuLight,
            [vector, color, cone, cone_scale]
        );
        crate::shader::assert_layout!(
            forward,
            "SurfaceParams",
            SurfaceParamsUniform,
            [
                min_steps,
                max_steps,
                binary_steps,
                flags,
                shadow_softness,
                shadow_steps,
                cone_steps
            ]
        );
        crate::shader::assert_layout!(
            forward,
            "Frame",
            FrameUniform,
            [
                world_to_clip,
                world_to_view,
                eye,
                ambient,
                light_count,
                debug_view,
                lights,
                surface
            ]
        );
        crate::shader::assert_layout!(
            forward,
            "Object",
            ObjectUniform,
            [model_to_world, normal_to_world, shadow_offset]
        );
        crate::shader::assert_layout!(
            forward,
            "MaterialParams",
            MaterialUniform,
            [
                base_color,
                height_texel,
                height_scale,
                normal_scale,
                specular,
                shininess,
                uv_scale,
                has_base,
                has_normal,
                has_height,
                height_is_depth
            ]
        );
    }
}
