use super::GpuArgs;
use crate::args::*;
use anyhow::{bail, Result};
use glam::Vec3;
use std::path::PathBuf;
use texmap::render::{GpuScene, RenderSettings, Renderer};
use texmap::scene::{BuiltinParams, Light};
use texmap::surface::SurfaceTechnique;

#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// A built-in scene (wall, shapes, shapes-geometry, city, sphere, torus) or a .gltf/.glb file.
    #[arg(long, default_value = "wall")]
    pub scene: String,
    /// Surface technique (flat, bump, normal, parallax, parallax-limited, steep, relief, pom).
    #[arg(long, default_value = "normal")]
    pub surface: String,
    /// Shadow technique (none, basic, pcf, vsm, evsm, pssm, lispsm, and pssm+ / lispsm+ / pssm+lispsm+ before pcf, vsm or evsm).
    #[arg(long, default_value = "none")]
    pub shadow: String,
    /// Image size, WxH.
    #[arg(long, default_value = "512x512", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Camera as EX,EY,EZ:TX,TY,TZ (eye:target); default: the scene's own.
    #[arg(long, value_parser = parse_camera)]
    pub camera: Option<(Vec3, Vec3)>,
    /// Direction a directional light travels, DX,DY,DZ (replaces the scene's lights).
    #[arg(long, value_parser = parse_direction)]
    pub light: Option<Vec3>,
    /// A point light instead, PX,PY,PZ[:RANGE] (range 100 by default).
    #[arg(long, value_parser = crate::args::parse_point_light, conflicts_with_all = ["light", "spot_light"])]
    pub point_light: Option<Light>,
    /// A spot light instead, PX,PY,PZ:TX,TY,TZ:DEGREES[:RANGE] (position,
    /// target, cone half-angle).
    #[arg(long, value_parser = crate::args::parse_spot_light, conflicts_with_all = ["light", "point_light"])]
    pub spot_light: Option<Light>,
    /// Height scale in world units (overrides the materials').
    #[arg(long, value_parser = parse_scale)]
    pub scale: Option<f32>,
    /// Sun for `city`: ELEVATION,AZIMUTH in degrees.
    #[arg(long, value_parser = parse_sun)]
    pub sun: Option<(f32, f32)>,
    /// Multisampling: 1 or 4.
    #[arg(long, default_value_t = 4)]
    pub msaa: u32,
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
    let surface_params = a.surface_params.params()?;
    let shadow = a.shadow_params.settings(&a.shadow)?;
    if !matches!(a.msaa, 1 | 4) {
        bail!("invalid msaa: {} is not 1 or 4", a.msaa);
    }
    check_output(&a.out)?;
    if let Some(t) = shadow
        .map(|s| s.technique)
        .filter(|t| t.needs_directional_light())
    {
        if a.point_light.or(a.spot_light).is_some() {
            bail!("unsupported: {} with a point or spot light (splits and warps follow a directional light; use basic, pcf, vsm or evsm)", t.name());
        }
    }
    let mut params = BuiltinParams::default();
    if let Some((e, az)) = a.sun {
        params.sun_elevation_deg = e;
        params.sun_azimuth_deg = az;
    }
    let scene = load_scene(&a.scene, &params)?;
    let ctx = open_gpu(a.gpu.backend)?;
    let mut renderer = Renderer::new(&ctx);
    let gpu_scene = GpuScene::upload(&ctx, &renderer, &scene)?;
    let (w, h) = a.size;
    let camera = pick_camera(&scene, a.camera, w as f32 / h as f32);
    let mut settings = RenderSettings::new(w, h, technique, camera);
    settings.lights = match a.light {
        Some(d) => vec![Light::sun(d, 2.5)],
        None if a.point_light.or(a.spot_light).is_some() => {
            vec![a.point_light.or(a.spot_light).expect("just checked")]
        }
        None if scene.lights.is_empty() => vec![Light::sun(Vec3::new(0.4, -0.6, -0.7), 2.5)],
        None => scene.lights.clone(),
    };
    settings.ambient = scene.ambient;
    settings.height_scale = a.scale;
    settings.surface = surface_params;
    settings.shadow = shadow;
    settings.msaa = a.msaa;
    let start = std::time::Instant::now();
    let out = renderer.render(&ctx, &gpu_scene, &settings)?;
    log::info!("rendered in {:.1} ms", start.elapsed().as_secs_f64() * 1e3);
    save_png(&a.out, &out.color)?;
    eprintln!("wrote {}", a.out.display());
    Ok(())
}
