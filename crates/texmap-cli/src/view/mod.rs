//! `texmap view`: every technique live in a window (winit, egui), with
//! panels generated from the technique descriptors, a split screen that
//! compares two configurations, debug views, per-pass GPU timings, and
//! scripted runs that save a screenshot and exit (for tests and CI).

mod app;
mod camera;
mod compose;
mod draw;
mod gpu;
mod input;
mod jobs;
mod light;
mod live_error;
mod live_uv;
mod panel_cache;
mod panels;
mod reload;
mod script;
mod state;
mod stats;
mod ui;
mod window;

use crate::cmd::groups::{CameraArgs, LightArgs, SceneArgs};
use crate::cmd::{GpuArgs, ShadowArgs, SurfaceArgs};
use anyhow::{bail, Result};
use std::path::PathBuf;
use texmap::render::DebugView;
use texmap::surface::SurfaceTechnique;

pub use panels::Config;

/// A render pass over one colour target, `load`ed and stored.
fn color_pass<'e>(
    enc: &'e mut wgpu::CommandEncoder,
    label: &str,
    view: &wgpu::TextureView,
    load: wgpu::LoadOp<wgpu::Color>,
) -> wgpu::RenderPass<'e> {
    enc.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load,
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// Which panel a window opens with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PanelChoice {
    Surface,
    Shadow,
    None,
}

#[derive(clap::Args, Debug)]
pub struct ViewArgs {
    /// A .gltf/.glb model or a .toml scene file (or use --scene).
    pub model: Option<PathBuf>,
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Surface technique of the (left) view.
    #[arg(long, default_value = "pom")]
    pub surface: String,
    #[arg(long, default_value = "pcf", help = crate::args::shadow_help())]
    pub shadow: String,
    /// Split screen: two surface techniques, left and right (A,B), with the
    /// same shadows, camera and light.
    #[arg(long, value_name = "A,B")]
    pub compare: Option<String>,
    #[command(flatten)]
    pub view: CameraArgs,
    #[command(flatten)]
    pub lights: LightArgs,
    /// Height scale in world units (overrides the materials').
    #[arg(long, value_parser = crate::args::parse_scale)]
    pub scale: Option<f32>,
    /// Multisampling: 1 or 4.
    #[arg(long, default_value_t = 1)]
    pub msaa: u32,
    /// Debug view to start in (see render --debug-view).
    #[arg(long, default_value = "off")]
    pub debug_view: String,
    /// Start with the depth prepass on (see render --depth-prepass).
    #[arg(long)]
    pub depth_prepass: bool,
    /// The panel open at start.
    #[arg(long, value_enum, default_value = "surface")]
    pub panel: PanelChoice,
    /// Start without the timings overlay.
    #[arg(long)]
    pub no_overlay: bool,
    /// Start with the live shadow error against a ray-traced reference on.
    #[arg(long)]
    pub live_error: bool,
    /// Start with the live UV error against the displaced geometry on
    /// (built-in wall, shapes, sphere and torus).
    #[arg(long)]
    pub live_uv_error: bool,
    /// Scripted run: after --frames frames, save the window as this PNG and exit.
    #[arg(long, value_name = "PNG")]
    pub screenshot: Option<PathBuf>,
    /// Frames a scripted run draws before its screenshot.
    #[arg(long, default_value_t = 5)]
    pub frames: u32,
    /// Scripted run: after each frame, draw the left view once more as
    /// `render` does (offscreen, read back) at the window's size, and
    /// report the viewer's frame rate over that loop's, round by round.
    #[arg(long, requires = "screenshot")]
    pub versus_render: bool,
    /// Scripted run: also save the bare 3D view (no UI; both halves in
    /// compare mode) at --bare-size as this PNG, as the panel's "Save 3D
    /// view" button does.
    #[arg(long, value_name = "PNG", requires = "screenshot")]
    pub bare_screenshot: Option<PathBuf>,
    /// Size of the bare 3D view the button and --bare-screenshot save.
    #[arg(long, value_name = "WxH", value_parser = crate::args::parse_size, default_value = "1920x1080")]
    pub bare_size: (u32, u32),
    #[command(flatten)]
    pub surface_params: SurfaceArgs,
    #[command(flatten)]
    pub shadow_params: ShadowArgs,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// No window can be opened: the caller exits with code 2.
#[derive(Debug)]
pub struct NoDisplay(pub String);

impl std::fmt::Display for NoDisplay {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "no display ({}); texmap view needs a window: use `texmap render` for an image or `texmap gallery` for every technique",
            self.0
        )
    }
}

impl std::error::Error for NoDisplay {}

/// What a view starts with, from the flags.
pub struct Start {
    pub scene: texmap::scene::Scene,
    pub configs: [Config; 2],
    pub compare: bool,
    pub camera: texmap::scene::Camera,
    pub lights: Vec<texmap::scene::Light>,
    pub shadowed: bool,
    pub height_scale: Option<f32>,
    pub msaa: u32,
    pub debug_view: DebugView,
    pub depth_prepass: bool,
    pub panel: PanelChoice,
    pub overlay: bool,
    pub live_error: bool,
    pub live_uv: bool,
    /// The built-in scene loaded, if it is one, and its parameters.
    pub builtin: Option<(texmap::scene::BuiltinScene, texmap::scene::BuiltinParams)>,
    pub size: (u32, u32),
    /// The bare 3D view's screenshot size.
    pub bare_size: (u32, u32),
    pub script: Option<script::Script>,
    pub backend: texmap::gpu::BackendChoice,
}

pub fn run(a: ViewArgs) -> Result<()> {
    if cfg!(unix)
        && std::env::var_os("DISPLAY").is_none()
        && std::env::var_os("WAYLAND_DISPLAY").is_none()
    {
        return Err(NoDisplay("DISPLAY and WAYLAND_DISPLAY are unset".into()).into());
    }
    app::run(start(a)?)
}

fn start(a: ViewArgs) -> Result<Start> {
    if !matches!(a.msaa, 1 | 4) {
        bail!("invalid msaa: {} is not 1 or 4", a.msaa);
    }
    let debug_view: DebugView = a.debug_view.parse()?;
    if a.frames == 0 {
        bail!("invalid frames: must be at least 1");
    }
    if let Some(p) = &a.screenshot {
        crate::args::check_output(p)?;
    }
    let params = a.surface_params.params()?;
    let preset = a
        .surface_params
        .preset
        .as_deref()
        .map(str::parse)
        .transpose()?;
    a.shadow_params.res.resolution()?;
    let shadow = a.shadow_params.settings(&a.shadow)?;
    let surfaces: Vec<SurfaceTechnique> = match &a.compare {
        Some(pair) => {
            let v: Vec<&str> = pair.split(',').map(str::trim).collect();
            if v.len() != 2 {
                bail!("invalid compare: '{pair}' is not two techniques A,B");
            }
            vec![v[0].parse()?, v[1].parse()?]
        }
        None => {
            let t: SurfaceTechnique = a.surface.parse()?;
            vec![t, t]
        }
    };
    let spec = match (&a.model, &a.scene.scene) {
        (Some(_), Some(_)) => bail!("invalid arguments: give a model file or --scene, not both"),
        (Some(m), None) => m.to_string_lossy().into_owned(),
        (None, s) => s.clone().unwrap_or_else(|| SceneArgs::DEFAULT.into()),
    };
    let mut scene = crate::args::load_scene(&spec, &a.scene.params())?;
    let builtin = texmap::scene::BuiltinScene::from_name(&spec).map(|k| {
        let params = texmap::scene::BuiltinParams {
            height_scale: a.scale,
            ..a.scene.params()
        };
        (k, params)
    });
    if let Some(s) = a.scale {
        scene.apply_overrides(&texmap::scene::TextureOverrides {
            height_scale: Some(s),
            ..Default::default()
        });
    }
    for &t in &surfaces {
        crate::cmd::bake::bake_for(&mut scene, t)?;
    }
    let lights = a.lights.lights(&scene);
    if let Some(t) = shadow.filter(|s| s.technique.needs_directional_light()) {
        if !matches!(
            lights.first(),
            Some(texmap::scene::Light::Directional { .. })
        ) {
            bail!(
                "unsupported: {} with a point or spot light (splits and warps follow a directional light; use basic, pcf, vsm, evsm or psm)",
                t.technique.name()
            );
        }
    }
    let config = |surface| Config {
        surface,
        preset,
        params,
        shadow,
    };
    Ok(Start {
        camera: a.view.camera(&scene),
        shadowed: a.lights.shadowed(&scene),
        lights,
        scene,
        configs: [config(surfaces[0]), config(surfaces[1])],
        compare: a.compare.is_some(),
        height_scale: a.scale,
        msaa: a.msaa,
        debug_view,
        depth_prepass: a.depth_prepass,
        panel: a.panel,
        overlay: !a.no_overlay,
        live_error: a.live_error,
        live_uv: a.live_uv_error,
        builtin,
        size: a.view.size,
        script: a.screenshot.map(|path| script::Script {
            path,
            frames: a.frames,
            versus_render: a.versus_render,
            bare_path: a.bare_screenshot,
        }),
        bare_size: a.bare_size,
        backend: a.gpu.backend,
    })
}
