//! Parsers for the common flags, shared by every subcommand.

use anyhow::{anyhow, bail, Context, Result};
use glam::Vec3;
use std::path::{Path, PathBuf};
use texmap::gpu::{BackendChoice, GpuContext};
use texmap::scene::{BuiltinParams, BuiltinScene, Camera, Scene};

/// `WxH`, each side at least 1.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("'{s}' is not WxH (for example 512x512)"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("'{s}' is not WxH (for example 512x512)"))
    };
    let (w, h) = (parse(w)?, parse(h)?);
    if w == 0 || h == 0 {
        return Err(format!("'{s}': width and height must be at least 1"));
    }
    if w > 16384 || h > 16384 {
        return Err(format!("'{s}': at most 16384 on a side"));
    }
    Ok((w, h))
}

/// `X,Y,Z` with finite components.
pub fn parse_vec3(s: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("'{s}' is not X,Y,Z"));
    }
    let mut v = [0f32; 3];
    for (slot, p) in v.iter_mut().zip(parts) {
        *slot = p
            .trim()
            .parse::<f32>()
            .ok()
            .filter(|f| f.is_finite())
            .ok_or_else(|| format!("'{s}' is not X,Y,Z of finite numbers"))?;
    }
    Ok(Vec3::from(v))
}

/// A light direction: non-zero.
pub fn parse_direction(s: &str) -> Result<Vec3, String> {
    let v = parse_vec3(s)?;
    if v.length_squared() < 1e-12 {
        return Err(format!("'{s}': the light direction must not be zero"));
    }
    Ok(v.normalize())
}

/// `EX,EY,EZ:TX,TY,TZ`: eye and target, distinct.
pub fn parse_camera(s: &str) -> Result<(Vec3, Vec3), String> {
    let (e, t) = s
        .split_once(':')
        .ok_or_else(|| format!("'{s}' is not EX,EY,EZ:TX,TY,TZ"))?;
    let (e, t) = (parse_vec3(e)?, parse_vec3(t)?);
    if (e - t).length_squared() < 1e-12 {
        return Err(format!("'{s}': eye and target must differ"));
    }
    Ok((e, t))
}

/// Intensity of the point and spot lights the command line makes: the
/// irradiance of the default sun at a twelfth of their range.
fn punctual_intensity(range: f32) -> f32 {
    texmap::scene::light::DEFAULT_SUN_INTENSITY * (range / 12.0).powi(2)
}

fn parse_range(s: Option<&str>, whole: &str) -> Result<f32, String> {
    match s {
        None => Ok(100.0),
        Some(r) => match r.trim().parse::<f32>() {
            Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
            _ => Err(format!("'{whole}': the range must be a finite number > 0")),
        },
    }
}

/// `PX,PY,PZ[:RANGE]`: a white point light (range 100 by default).
pub fn parse_point_light(s: &str) -> Result<texmap::scene::Light, String> {
    let mut parts = s.split(':');
    let position = parse_vec3(parts.next().unwrap_or(""))?;
    let range = parse_range(parts.next(), s)?;
    if parts.next().is_some() {
        return Err(format!("'{s}' is not PX,PY,PZ[:RANGE]"));
    }
    Ok(texmap::scene::Light::Point {
        radius: 0.0,
        position,
        color: Vec3::splat(punctual_intensity(range)),
        range,
    })
}

/// `PX,PY,PZ:TX,TY,TZ:DEGREES[:RANGE]`: a white spot light at P aimed at T
/// with a cone of half-angle DEGREES (0 < DEGREES ≤ 90).
pub fn parse_spot_light(s: &str) -> Result<texmap::scene::Light, String> {
    let form = || format!("'{s}' is not PX,PY,PZ:TX,TY,TZ:DEGREES[:RANGE]");
    let parts: Vec<&str> = s.split(':').collect();
    if !(3..=4).contains(&parts.len()) {
        return Err(form());
    }
    let (position, target) = (parse_vec3(parts[0])?, parse_vec3(parts[1])?);
    if (target - position).length_squared() < 1e-12 {
        return Err(format!("'{s}': the spot's position and target must differ"));
    }
    let angle = match parts[2].trim().parse::<f32>() {
        Ok(a) if a > 0.0 && a <= 90.0 => a,
        _ => {
            return Err(format!(
                "'{s}': the cone half-angle must be in (0, 90] degrees"
            ))
        }
    };
    let range = parse_range(parts.get(3).copied(), s)?;
    Ok(texmap::scene::Light::spot_at(
        position,
        target,
        angle,
        punctual_intensity(range),
        range,
    ))
}

/// `--msaa`: 1 or 4 samples a pixel.
pub fn parse_msaa(s: &str) -> Result<u32, String> {
    match s {
        "1" => Ok(1),
        "4" => Ok(4),
        _ => Err(format!("'{s}' is not 1 or 4")),
    }
}

/// A non-negative finite number.
pub fn parse_scale(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("'{s}' must be a finite number >= 0")),
    }
}

/// A positive finite number.
pub fn parse_positive(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("'{s}' must be a finite number > 0")),
    }
}

/// `ELEVATION,AZIMUTH` in degrees.
/// A sun's angular diameter in degrees, `0` to
/// [`texmap::scene::light::MAX_LIGHT_SIZE_DEG`].
pub fn parse_light_size(s: &str) -> Result<f32, String> {
    let max = texmap::scene::light::MAX_LIGHT_SIZE_DEG;
    match s.trim().parse::<f32>() {
        Ok(v) if v.is_finite() && (0.0..=max).contains(&v) => Ok(v),
        _ => Err(format!("'{s}' is not an angle in [0, {max}] degrees")),
    }
}

/// A length of at least 0 (a light's radius).
pub fn parse_radius(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(v) if v.is_finite() && (0.0..=1e6).contains(&v) => Ok(v),
        _ => Err(format!("'{s}' is not a radius in [0, 1e6]")),
    }
}

pub fn parse_sun(s: &str) -> Result<(f32, f32), String> {
    let (e, a) = s
        .split_once(',')
        .ok_or_else(|| format!("'{s}' is not ELEVATION,AZIMUTH (degrees)"))?;
    let e: f32 = e
        .trim()
        .parse()
        .map_err(|_| format!("'{s}': bad elevation"))?;
    let a: f32 = a
        .trim()
        .parse()
        .map_err(|_| format!("'{s}': bad azimuth"))?;
    if !a.is_finite() || !(0.0..=90.0).contains(&e) {
        return Err(format!("'{s}': elevation must be in [0, 90] degrees"));
    }
    Ok((e, a))
}

pub fn parse_backend(s: &str) -> Result<BackendChoice, String> {
    s.parse().map_err(|e: texmap::Error| e.to_string())
}

/// Opens the GPU, reporting the adapter on stderr.
pub fn open_gpu(backend: BackendChoice) -> Result<GpuContext> {
    let ctx = GpuContext::new(backend)?;
    log::info!("adapter: {}", ctx.summary);
    Ok(ctx)
}

/// A built-in scene by name, a .toml scene file or a .gltf/.glb file.
pub fn load_scene(spec: &str, params: &BuiltinParams) -> Result<Scene> {
    if let Some(b) = BuiltinScene::from_name(spec) {
        return Ok(b.build(params));
    }
    let path = Path::new(spec);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    match ext.as_deref() {
        Some("gltf") | Some("glb") => Ok(texmap::scene::gltf_import::load(path)?),
        Some("toml") => Ok(texmap::scene::scene_file::load(path)?),
        _ => {
            let names: Vec<&str> = BuiltinScene::ALL.iter().map(|s| s.name()).collect();
            bail!(
                "unknown scene '{spec}': not a built-in scene ({}) nor a .toml scene file nor a .gltf/.glb file",
                names.join(", ")
            )
        }
    }
}

/// The camera from `--camera`, else the scene's, else one that frames it.
pub fn pick_camera(scene: &Scene, flag: Option<(Vec3, Vec3)>, aspect: f32) -> Camera {
    match flag {
        Some((eye, target)) => scene.camera_at(eye, target, aspect),
        None => scene.opening_camera(aspect),
    }
}

/// Checks that an output path's directory exists before any work is done.
pub fn check_output(path: &Path) -> Result<()> {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !parent.is_dir() {
        return Err(anyhow!("{}: directory does not exist", parent.display()));
    }
    if path.is_dir() {
        bail!("{}: is a directory", path.display());
    }
    Ok(())
}

/// Writes a PNG atomically.
pub fn save_png(path: &Path, img: &texmap::scene::RgbaImage) -> Result<()> {
    texmap::image_io::save_png_atomic(path, img).with_context(|| "writing the image".to_string())
}

/// `--surface`'s help, listing every surface technique from its descriptor.
pub fn surface_help() -> String {
    let names: Vec<&str> = texmap::surface::SurfaceTechnique::ALL
        .iter()
        .map(|t| t.name())
        .collect();
    format!("Surface technique ({})", names.join(", "))
}

/// `--shadow`'s help, listing every shadow technique from its descriptors.
pub fn shadow_help() -> String {
    format!(
        "Shadow technique ({}; a filter also follows a warp or pssm+warp: lispsm+pcf, pssm+lispsm+vsm, …)",
        texmap::shadow::technique::names().join(", ")
    )
}

/// `--scene`'s help, listing every built-in scene.
pub fn scene_help() -> String {
    let names: Vec<&str> = texmap::scene::BuiltinScene::ALL
        .iter()
        .map(|s| s.name())
        .collect();
    format!(
        "A built-in scene ({}), a .toml scene file or a .gltf/.glb file [default: wall; eval shadow and eval aliasing: city, and eval shadow also the truck town when TEXMAP_ASSETS is set]",
        names.join(", ")
    )
}
