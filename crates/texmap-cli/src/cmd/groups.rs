//! Flag groups shared by `render`, `eval shadow` and `eval aliasing`, each
//! with one default.

use crate::args::*;
use anyhow::Result;
use glam::Vec3;
use texmap::scene::{BuiltinParams, Camera, Light, Scene};

/// Intensity of `--light` suns.
pub const SUN_INTENSITY: f32 = texmap::scene::light::DEFAULT_SUN_INTENSITY;

/// `--scene` and `--sun`.
#[derive(clap::Args, Clone, Debug)]
pub struct SceneArgs {
    #[arg(long, help = crate::args::scene_help())]
    pub scene: Option<String>,
    /// Sun for `city`: ELEVATION,AZIMUTH in degrees [default: 30,40].
    #[arg(long, value_parser = parse_sun)]
    pub sun: Option<(f32, f32)>,
}

impl SceneArgs {
    /// The scene without `--scene`.
    pub const DEFAULT: &'static str = "wall";

    /// Parameters of the built-in scenes (`--sun`).
    pub fn params(&self) -> BuiltinParams {
        let mut params = BuiltinParams::default();
        if let Some((e, az)) = self.sun {
            params.sun_elevation_deg = e;
            params.sun_azimuth_deg = az;
        }
        params
    }

    /// The `--scene` scene, or `default` without the flag.
    pub fn load_or(&self, default: &str) -> Result<Scene> {
        load_scene(self.scene.as_deref().unwrap_or(default), &self.params())
    }

    /// The `--scene` scene, or [`SceneArgs::DEFAULT`].
    pub fn load(&self) -> Result<Scene> {
        self.load_or(Self::DEFAULT)
    }
}

/// `--camera` and `--size`.
#[derive(clap::Args, Clone, Debug)]
pub struct CameraArgs {
    /// Camera as EX,EY,EZ:TX,TY,TZ (eye:target) [default: the scene's own,
    /// else one that frames the scene].
    #[arg(long, value_parser = parse_camera)]
    pub camera: Option<(Vec3, Vec3)>,
    /// Image size, WxH.
    #[arg(long, default_value = "960x540", value_parser = parse_size)]
    pub size: (u32, u32),
}

impl CameraArgs {
    pub fn aspect(&self) -> f32 {
        self.size.0 as f32 / self.size.1 as f32
    }

    /// The camera for `scene`: `--camera`, else the scene's, else one that
    /// frames it.
    pub fn camera(&self, scene: &Scene) -> Camera {
        pick_camera(scene, self.camera, self.aspect())
    }
}

/// `--light`, `--point-light` and `--spot-light` (at most one of them).
#[derive(clap::Args, Clone, Debug)]
pub struct LightArgs {
    /// Direction a directional light travels, DX,DY,DZ (replaces the
    /// scene's lights) [default: the scene's lights, else a sun 40° up
    /// shining from +Z, −X].
    #[arg(long, value_parser = parse_direction)]
    pub light: Option<Vec3>,
    /// A point light instead, PX,PY,PZ[:RANGE] (range 100 by default).
    #[arg(long, value_parser = parse_point_light, conflicts_with_all = ["light", "spot_light"])]
    pub point_light: Option<Light>,
    /// A spot light instead, PX,PY,PZ:TX,TY,TZ:DEGREES[:RANGE] (position,
    /// target, cone half-angle).
    #[arg(long, value_parser = parse_spot_light, conflicts_with_all = ["light", "point_light"])]
    pub spot_light: Option<Light>,
    /// Angular diameter of the directional lights, degrees, for the
    /// area-light reference and soft shadows (the real sun: 0.53)
    /// [default: the scene's, else 0, a hard-edged light; eval shadow
    /// --soft: 1.5].
    #[arg(long, value_name = "DEG", value_parser = crate::args::parse_light_size)]
    pub light_size: Option<f32>,
    /// Radius of the point and spot lights, world units, as --light-size
    /// [default: the scene's, else 0].
    #[arg(long, value_name = "M", value_parser = crate::args::parse_radius)]
    pub light_radius: Option<f32>,
}

impl LightArgs {
    /// The light the flags give, if any.
    pub fn given(&self) -> Option<Light> {
        self.light
            .map(|d| Light::sun(d, SUN_INTENSITY))
            .or(self.point_light)
            .or(self.spot_light)
            .map(|l| self.sized(l))
    }

    /// `l` with the size `--light-size` or `--light-radius` gives its kind.
    pub fn sized(&self, l: Light) -> Light {
        let size = match l {
            Light::Directional { .. } => self.light_size.map(f32::to_radians),
            _ => self.light_radius,
        };
        size.map_or(l, |s| l.with_size(s))
    }

    /// Whether `--point-light` or `--spot-light` is given.
    pub fn punctual(&self) -> bool {
        self.point_light.is_some() || self.spot_light.is_some()
    }

    /// The lights to draw `scene` with: the flag's, else the scene's, else
    /// the default sun.
    pub fn lights(&self, scene: &Scene) -> Vec<Light> {
        match self.given() {
            Some(l) => vec![l],
            None if scene.lights.is_empty() => vec![self.sized(Light::default_sun())],
            None => scene.lights.iter().map(|&l| self.sized(l)).collect(),
        }
    }

    /// Whether the first of [`LightArgs::lights`] casts shadows: a light
    /// from the flags always does, the scene's as [`Scene::shadow_light`] says.
    pub fn shadowed(&self, scene: &Scene) -> bool {
        self.given().is_some() || scene.shadow_light
    }

    /// The sun to measure shadows under: the flag's light, else the
    /// scene's first directional light, else the default sun.
    pub fn sun(&self, scene: &Scene) -> Light {
        self.given().unwrap_or_else(|| self.sized(scene_sun(scene)))
    }
}

/// The scene's first directional light, or the default sun where it has none.
pub fn scene_sun(scene: &Scene) -> Light {
    scene
        .lights
        .iter()
        .copied()
        .find(|l| matches!(l, Light::Directional { .. }))
        .unwrap_or_else(Light::default_sun)
}

/// `--shadow-res`, part of [`super::ShadowArgs`] and of the shadow evals.
#[derive(clap::Args, Clone, Debug)]
pub struct ShadowResArgs {
    /// Shadow-map side in texels: in render each map's (each split's, for
    /// pssm); in bench, eval shadow and eval aliasing the texel budget, the
    /// side of one map whose texels splits and cube faces share; 16 to
    /// 16384.
    #[arg(long, default_value_t = 2048)]
    pub shadow_res: u32,
}

impl ShadowResArgs {
    /// Largest accepted `--shadow-res` (the adapter's limit is checked when
    /// rendering).
    pub const MAX: u32 = 16384;

    /// `--shadow-res`, checked to be in the shadow-res descriptor's range:
    /// from its least side to [`ShadowResArgs::MAX`] (the viewer's control
    /// and `info --json` read the same least side).
    pub fn resolution(&self) -> Result<u32> {
        let least = match texmap::shadow::descriptor::SHADOW_RES.kind {
            texmap::shadow::param::ShadowParamKind::Size { min } => min,
            _ => 1,
        };
        if self.shadow_res < least || self.shadow_res > Self::MAX {
            anyhow::bail!(
                "invalid shadow resolution: {} must be in {least}..={}",
                self.shadow_res,
                Self::MAX
            );
        }
        Ok(self.shadow_res)
    }
}
