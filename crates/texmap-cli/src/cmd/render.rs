use super::groups::{CameraArgs, LightArgs, SceneArgs};
use super::GpuArgs;
use crate::args::*;
use anyhow::{bail, Result};
use std::path::PathBuf;
use texmap::render::{GpuScene, RenderSettings, Renderer};
use texmap::scene::{HeightConvention, TextureOverrides};
use texmap::surface::SurfaceTechnique;

#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[arg(long, default_value = "normal", help = crate::args::surface_help())]
    pub surface: String,
    #[arg(long, default_value = "none", help = crate::args::shadow_help())]
    pub shadow: String,
    #[command(flatten)]
    pub view: CameraArgs,
    #[command(flatten)]
    pub lights: LightArgs,
    /// Height scale in world units (overrides the materials').
    #[arg(long, value_parser = parse_scale)]
    pub scale: Option<f32>,
    /// Colour map (sRGB) for every material of the scene.
    #[arg(long, value_name = "FILE")]
    pub base_color: Option<PathBuf>,
    /// Tangent-space normal map (glTF convention) for every material.
    #[arg(long, value_name = "FILE")]
    pub normal_map: Option<PathBuf>,
    /// Height map (white = high) for every material; without --normal-map,
    /// each material also gets a normal map baked from it.
    #[arg(long, value_name = "FILE")]
    pub height: Option<PathBuf>,
    /// The --height map is a depth map (white = deep).
    #[arg(long)]
    pub depth_map: bool,
    /// Multisampling: 1 or 4.
    #[arg(long, default_value_t = 4)]
    pub msaa: u32,
    /// Draw one quantity instead of the shaded image: off, normals,
    /// uv-offset, height-reads, self-shadow, splits, texel-grid, aliasing.
    #[arg(long, default_value = "off")]
    pub debug_view: String,
    /// Draw depth first, then shade only the nearest surface of each pixel
    /// (techniques that do not displace): cheaper where surfaces hide many
    /// others, dearer on dense meshes; the same image.
    #[arg(long)]
    pub depth_prepass: bool,
    /// Output PNG.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub surface_params: super::SurfaceArgs,
    #[command(flatten)]
    pub shadow_params: super::ShadowArgs,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

pub fn run(a: RenderArgs) -> Result<()> {
    let technique: SurfaceTechnique = a.surface.parse()?;
    let debug_view: texmap::render::DebugView = a.debug_view.parse()?;
    let surface_params = a.surface_params.params()?;
    a.shadow_params.res.resolution()?;
    let mut shadow = a.shadow_params.settings(&a.shadow)?;
    if !matches!(a.msaa, 1 | 4) {
        bail!("invalid msaa: {} is not 1 or 4", a.msaa);
    }
    if a.depth_map && a.height.is_none() {
        bail!("invalid arguments: --depth-map needs --height");
    }
    check_output(&a.out)?;
    if let Some(t) = shadow
        .map(|s| s.technique)
        .filter(|t| t.needs_directional_light())
    {
        if a.lights.punctual() {
            bail!("unsupported: {} with a point or spot light (splits and warps follow a directional light; use {})", t.name(), texmap::shadow::filters::names_prose());
        }
    }
    let overrides = TextureOverrides::load(
        a.base_color.as_deref(),
        a.normal_map.as_deref(),
        a.height.as_deref(),
        if a.depth_map {
            HeightConvention::Depth
        } else {
            HeightConvention::Height
        },
        a.scale,
    )?;
    let mut scene = a.scene.load()?;
    scene.apply_overrides(&overrides);
    super::bake::bake_for(&mut scene, technique)?;
    if shadow.is_some() && !a.lights.shadowed(&scene) {
        log::warn!(
            "{}: no light casts shadows (every light has shadows = false); rendering without --shadow {}",
            scene.name,
            a.shadow
        );
        shadow = None;
    }
    let ctx = open_gpu(a.gpu.backend)?;
    let mut renderer = Renderer::new(&ctx);
    let gpu_scene = GpuScene::upload(&ctx, &renderer, &scene)?;
    let (w, h) = a.view.size;
    let camera = a.view.camera(&scene);
    let mut settings = RenderSettings::new(w, h, technique, camera);
    settings.lights = a.lights.lights(&scene);
    settings.ambient = scene.ambient;
    settings.height_scale = a.scale;
    settings.surface = surface_params;
    settings.shadow = shadow;
    settings.msaa = a.msaa;
    settings.debug_view = debug_view;
    settings.depth_prepass = a.depth_prepass;
    let start = std::time::Instant::now();
    let out = renderer.render(&ctx, &gpu_scene, &settings)?;
    log::info!("rendered in {:.1} ms", start.elapsed().as_secs_f64() * 1e3);
    save_png(&a.out, &out.color)?;
    eprintln!("wrote {}", a.out.display());
    Ok(())
}
