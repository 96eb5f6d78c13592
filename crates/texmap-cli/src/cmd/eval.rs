use super::groups::{CameraArgs, LightArgs, SceneArgs, ShadowResArgs};

/// What both shadow evaluations look at: the scene, its lights, the view
/// and the texel budget.
#[derive(clap::Args, Debug)]
pub struct ShadowSetupArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub lights: LightArgs,
    #[command(flatten)]
    pub view: CameraArgs,
    #[command(flatten)]
    pub res: ShadowResArgs,
}
use super::GpuArgs;
use anyhow::{Context, Result};
use glam::Vec3;
use std::path::PathBuf;
use texmap::eval::tangents::{self, TangentEval};

#[derive(clap::Subcommand, Debug)]
pub enum EvalCommand {
    /// Tangent-space conformance on a Khronos NormalTangentTest-style model.
    Tangents(TangentArgs),
    /// Height-field techniques against true displaced geometry.
    Surface(SurfaceArgs),
    /// Shadow-map techniques against ray-traced shadows.
    Shadow(ShadowEvalArgs),
    /// Shadow-map texels against screen pixels, by view depth (no GPU needed).
    Aliasing(AliasingArgs),
    /// Whether shadows swim as the camera moves in sub-texel steps.
    Stability(StabilityArgs),
}

#[derive(clap::Args, Debug)]
pub struct StabilityArgs {
    #[command(flatten)]
    pub setup: ShadowSetupArgs,
    /// Shadow techniques, comma-separated (default: every one eval shadow
    /// runs); each runs without and, unless warped, with --stabilize.
    #[arg(long)]
    pub techniques: Option<String>,
    /// Frames per motion (16 along a dolly, 16 of yaw by default).
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(2..=256))]
    pub frames: u32,
    /// World distance the camera (dolly) or its target (yaw) moves a frame
    /// [default: a quarter of the finest shadow-map texel in the first frame].
    #[arg(long, value_parser = crate::args::parse_positive)]
    pub step: Option<f32>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

#[derive(clap::Args, Debug)]
pub struct AliasingArgs {
    #[command(flatten)]
    pub setup: ShadowSetupArgs,
    /// Shadow techniques, comma-separated (default: basic, psm, pssm, lispsm,
    /// pssm+lispsm).
    #[arg(long)]
    pub techniques: Option<String>,
    /// View depths sampled, spaced logarithmically.
    #[arg(long, default_value_t = 32, value_parser = clap::value_parser!(u32).range(2..=1024))]
    pub depths: u32,
    /// `fig22`: the survey's Fig. 22 setting (after Lloyd et al. 2006) in
    /// place of a scene: near : far = 1 : 100, the light overhead,
    /// perpendicular to the view, one map of --shadow-res per technique
    /// (per split), and the error as Lloyd et al. normalise dp/ds,
    /// (dz/ds) / z, printed beside the analytic bounds.
    #[arg(long, value_parser = ["fig22"])]
    pub setting: Option<String>,
    /// Print one JSON object on stdout (rows carry the whole curve).
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args, Debug)]
pub struct ShadowEvalArgs {
    #[command(flatten)]
    pub setup: ShadowSetupArgs,
    /// Timed frames per technique (the median is reported); 0 renders one
    /// untimed frame per technique, to score alone.
    #[arg(long, default_value_t = 3)]
    pub repeats: u32,
    /// vsm/evsm moment storage: auto, f32 or f16.
    #[arg(long, default_value = "auto")]
    pub moments: String,
    /// Write an error map per technique into DIR (red: reference lit, green:
    /// technique lit; pure red is false shadow, pure green false light).
    #[arg(long, value_name = "DIR")]
    pub error_maps: Option<std::path::PathBuf>,
    /// Score each technique under the scene's sun turned to N azimuths
    /// evenly spaced from 0° at the sun's elevation; rows carry
    /// `sun_azimuth_deg`, and the table ends with each technique's mean.
    #[arg(long, value_name = "N", conflicts_with_all = ["light", "point_light", "spot_light"],
          value_parser = clap::value_parser!(u32).range(1..=360))]
    pub sun_azimuths: Option<u32>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// A scene with an optional camera (eye, target) and sun direction.
type ShadowCase = (texmap::scene::Scene, Option<(Vec3, Vec3)>, Option<Vec3>);

/// The scene `eval shadow` and `eval aliasing` measure without `--scene`
/// (the first of [`default_shadow_scenes`]).
pub const DEFAULT_SHADOW_SCENE: &str = "city";

pub use texmap::eval::shadow::{TRUCK_TOWN_SUN, TRUCK_TOWN_VIEW};

/// The scenes `eval shadow` runs on by default, with their cameras and suns.
pub fn default_shadow_scenes(params: &texmap::scene::BuiltinParams) -> Result<Vec<ShadowCase>> {
    let mut v = vec![(texmap::scene::BuiltinScene::City.build(params), None, None)];
    if let Some(dir) = std::env::var_os("TEXMAP_ASSETS") {
        let path = std::path::Path::new(&dir).join("godot-truck-town/model/town_model_jpg.gltf");
        if path.exists() {
            let scene = texmap::scene::gltf_import::load(&path)?;
            // A low sun (20° up, from +X and −Z) and a view from
            // 20 m up at the west edge across the houses and hills, where
            // shadows are long and splits and warps matter. Upstream's sun
            // (SOURCE.md), 55° up, leaves 2% of this view in shadow.
            v.push((scene, Some(TRUCK_TOWN_VIEW), Some(TRUCK_TOWN_SUN)));
        }
    }
    Ok(v)
}

fn run_shadow(a: ShadowEvalArgs) -> Result<()> {
    use texmap::eval::shadow::{evaluate, ShadowEval};
    let budget = a.setup.res.resolution()?;
    let scenes = match &a.setup.scene.scene {
        Some(_) => vec![(a.setup.scene.load()?, None, None)],
        None => default_shadow_scenes(&a.setup.scene.params())?,
    };
    let ctx = crate::args::open_gpu(a.gpu.backend)?;
    let settings = ShadowEval {
        width: a.setup.view.size.0,
        height: a.setup.view.size.1,
        budget,
        repeats: a.repeats,
        moment_precision: a.moments.parse()?,
        error_maps: a.error_maps.clone(),
        ..ShadowEval::default()
    };
    let mut rows = Vec::new();
    for (scene, cam, sun) in scenes {
        let camera = a.setup.view.camera_or(&scene, cam);
        let light = a.setup.lights.sun(&scene, sun);
        let progress = |m: &str| eprintln!("{}: {m}", scene.name);
        match (a.sun_azimuths, light) {
            (Some(count), texmap::scene::Light::Directional { direction, .. }) => {
                let elevation = texmap::eval::shadow::sun_elevation_deg(direction)
                    .filter(|e| *e > 0.0)
                    .with_context(|| format!("{}: the sun is not above the horizon", scene.name))?;
                rows.extend(texmap::eval::shadow::sun_sweep(
                    &ctx, &scene, camera, elevation, count, &settings, progress,
                )?);
            }
            _ => rows.extend(evaluate(&ctx, &scene, camera, light, &settings, progress)?),
        }
    }
    warn_vacuous(&rows);
    if a.json {
        super::print_json(&ctx.summary, serde_json::to_value(&rows)?);
    } else {
        print!("{}", shadow_table(&rows));
        if a.sun_azimuths.is_some() {
            print!("\n{}", mean_table(&rows));
        }
    }
    Ok(())
}

/// The rows as a Markdown table (with a sun azimuth column for a sweep). A
/// vacuous row shows a dash for each score.
pub fn shadow_table(rows: &[texmap::eval::shadow::ShadowRow]) -> String {
    let sweep = rows.iter().any(|r| r.sun_azimuth_deg.is_some());
    let (head, rule) = if sweep {
        ("| sun azimuth ", "|---")
    } else {
        ("", "")
    };
    let mut t = format!("{head}| scene | technique | texels | reference shadowed % | misclassified % | false lit % | false shadow % | umbra bleeding % | warp fallbacks | GPU ms |\n{rule}|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        if sweep {
            t.push_str(&format!("| {}° ", r.sun_azimuth_deg.unwrap_or(f32::NAN)));
        }
        let scores = [
            r.misclassified_pct,
            r.false_lit_pct,
            r.false_shadow_pct,
            r.umbra_bleeding_pct,
        ]
        .map(|v| {
            if r.vacuous {
                "—".to_string()
            } else {
                format!("{v:.2}")
            }
        })
        .join(" | ");
        t.push_str(&format!(
            "| {} | {} | {} ({}x {}²) | {:.1} | {scores} | {} | {} |\n",
            r.scene,
            r.technique,
            r.texels,
            r.layers,
            r.resolution,
            r.reference_shadowed_pct,
            r.warp_fallbacks,
            r.gpu_ms
                .map(|v| format!("{v:.2}"))
                .unwrap_or_else(|| "-".into()),
        ));
    }
    t
}

/// One stderr line per scene with vacuous views: how many, and what to try.
pub fn warn_vacuous(rows: &[texmap::eval::shadow::ShadowRow]) {
    let mut scenes: Vec<&str> = rows.iter().map(|r| r.scene.as_str()).collect();
    scenes.dedup();
    for scene in scenes {
        let of: Vec<_> = rows.iter().filter(|r| r.scene == scene).collect();
        let Some(first) = of.iter().find(|r| r.vacuous) else {
            continue;
        };
        let views = of.iter().filter(|r| r.vacuous).count();
        eprintln!(
            "warning: {scene}: {views} of {} rows are vacuous (the reference has {:.1}% of receiver pixels in shadow, {:.1}% lit; under {}% of either measures nothing): pick a view with --camera EX,EY,EZ:TX,TY,TZ or a sun with --light DX,DY,DZ",
            of.len(),
            first.reference_shadowed_pct,
            100.0 - first.reference_shadowed_pct,
            texmap::eval::shadow::VACUOUS_PCT,
        );
    }
}

/// Each scene and technique's mean misclassification over a sun sweep, and
/// its ratio to basic's.
pub fn mean_table(rows: &[texmap::eval::shadow::ShadowRow]) -> String {
    use texmap::eval::shadow::mean_misclassified;
    let mut t = String::from(
        "| scene | technique | suns | mean misclassified % | to basic | suns with warp fallbacks |\n|---|---|---|---|---|---|\n",
    );
    let mut seen = Vec::new();
    for r in rows {
        if seen.contains(&(&r.scene, &r.technique)) {
            continue;
        }
        seen.push((&r.scene, &r.technique));
        let of_scene: Vec<_> = rows
            .iter()
            .filter(|x| x.scene == r.scene)
            .cloned()
            .collect();
        let suns = of_scene
            .iter()
            .filter(|x| x.technique == r.technique)
            .count();
        let Some(mean) = mean_misclassified(&of_scene, &r.technique) else {
            t.push_str(&format!(
                "| {} | {} | {suns} | — | — | — |\n",
                r.scene, r.technique
            ));
            continue;
        };
        let ratio = mean_misclassified(&of_scene, "basic")
            .map(|b| format!("{:.3}", mean / b.max(1e-9)))
            .unwrap_or_else(|| "-".into());
        let fell_back = of_scene
            .iter()
            .filter(|x| x.technique == r.technique && x.warp_fallbacks > 0)
            .count();
        t.push_str(&format!(
            "| {} | {} | {suns} | {mean:.2} | {ratio} | {fell_back} |\n",
            r.scene, r.technique
        ));
    }
    t
}

/// `procedural:NAME[:SIZE]`: the name it is reported under and the height
/// map of that procedural material; `None` for a file path.
fn procedural_height(
    path: &std::path::Path,
    depth_map: bool,
) -> Result<Option<(String, texmap::scene::HeightMap)>> {
    use texmap::scene::scene_file::{PROCEDURAL_NAMES, PROCEDURAL_SIZES};
    let Some(spec) = path.to_str().and_then(|p| p.strip_prefix("procedural:")) else {
        return Ok(None);
    };
    if depth_map {
        anyhow::bail!("invalid arguments: --depth-map applies to height map files, not {spec}");
    }
    let (name, size) = match spec.split_once(':') {
        None => (spec, 512),
        Some((name, size)) => match size.parse::<u32>() {
            Ok(s) if PROCEDURAL_SIZES.contains(&s) => (name, s),
            _ => anyhow::bail!(
                "invalid --height: size '{size}' is not a whole number in {}..={}",
                PROCEDURAL_SIZES.start(),
                PROCEDURAL_SIZES.end()
            ),
        },
    };
    let height = |name: &str, size| {
        texmap::scene::procedural::material_maps(name, size).and_then(|(h, _)| h)
    };
    match height(name, size) {
        Some(h) => Ok(Some((format!("{name}-{size}"), h))),
        None => {
            // The smallest size is enough to see which have a height map.
            let smallest = *PROCEDURAL_SIZES.start();
            let with_height: Vec<&str> = PROCEDURAL_NAMES
                .into_iter()
                .filter(|n| height(n, smallest).is_some())
                .collect();
            anyhow::bail!(
                "invalid --height: procedural '{name}' has no height map (procedural materials: {}; with height: {})",
                PROCEDURAL_NAMES.join(", "),
                with_height.join(", ")
            )
        }
    }
}

#[derive(clap::Args, Debug)]
pub struct SurfaceArgs {
    /// Height map to evaluate on: a PNG, or `procedural:NAME[:SIZE]`, a
    /// scene file's procedural material (bricks, shapes) at SIZE² texels
    /// (default 512) (default: the built-in shapes and wall fields).
    #[arg(long)]
    pub height: Option<PathBuf>,
    /// The height map is a depth map (white = deep).
    #[arg(long)]
    pub depth_map: bool,
    /// Height of white in UV units, map widths on a square map (with --height; default 0.08).
    #[arg(long, value_parser = crate::args::parse_scale)]
    pub scale: Option<f32>,
    /// Viewing angles from the normal, degrees, comma-separated.
    #[arg(long, default_value = "0,30,60,75")]
    pub angles: String,
    /// Render size (square).
    #[arg(long, default_value_t = 512)]
    pub size: u32,
    /// Light elevations above the surface, degrees, comma-separated, at the
    /// default light's azimuth [default: the default light alone, 41.3° up].
    #[arg(long)]
    pub light_elevations: Option<String>,
    /// Only these techniques (comma-separated names; `relief@bevy` picks a preset).
    #[arg(long)]
    pub techniques: Option<String>,
    /// Softness of pom's shadows for every candidate (default 0.004).
    #[arg(long)]
    pub softness: Option<f32>,
    /// Steps of relief's shadow ray for every candidate (default 16).
    #[arg(long)]
    pub shadow_steps: Option<u32>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// Comma-separated degrees, each in `lo..=hi` (above `lo` when `open`).
fn parse_degrees(s: &str, what: &str, lo: f32, hi: f32, open: bool) -> Result<Vec<f32>> {
    let range = if open {
        format!("({lo}, {hi}]")
    } else {
        format!("[{lo}, {hi}]")
    };
    s.split(',')
        .map(|a| {
            a.trim()
                .parse::<f32>()
                .ok()
                .filter(|v| (lo..=hi).contains(v) && !(open && *v == lo))
                .ok_or_else(|| anyhow::anyhow!("invalid {what}: '{a}' is not a number in {range}"))
        })
        .collect()
}

fn parse_angles(s: &str) -> Result<Vec<f32>> {
    parse_degrees(s, "angles", 0.0, 89.0, false)
}

fn parse_elevations(s: &str) -> Result<Vec<f32>> {
    parse_degrees(s, "light elevations", 0.0, 90.0, true)
}

fn parse_candidates(s: &str) -> Result<Vec<texmap::eval::surface::Candidate>> {
    use texmap::eval::surface::Candidate;
    s.split(',')
        .map(|item| {
            let (t, p) = match item.trim().split_once('@') {
                Some((t, p)) => (t, Some(p.parse::<texmap::surface::Preset>()?)),
                None => (item.trim(), None),
            };
            Ok(Candidate::new(t.parse()?, p))
        })
        .collect()
}

fn run_surface(a: SurfaceArgs) -> Result<()> {
    use texmap::eval::surface::{builtin_sources, evaluate, HeightSource, SurfaceEval};
    let mut settings = SurfaceEval {
        size: a.size,
        angles: parse_angles(&a.angles)?,
        light_elevations: a
            .light_elevations
            .as_deref()
            .map(parse_elevations)
            .transpose()?,
        bake_cache: texmap::surface::at_load::cache_dir(),
        ..Default::default()
    };
    if let Some(t) = &a.techniques {
        settings.candidates = parse_candidates(t)?;
    }
    for c in &mut settings.candidates {
        if let Some(v) = a.softness {
            c.params.shadow_softness = v;
        }
        if let Some(v) = a.shadow_steps {
            c.params.shadow_steps = v;
        }
        c.params.validate()?;
    }
    let builtin = a.height.is_none();
    let sources = match &a.height {
        Some(path) => {
            let convention = if a.depth_map {
                texmap::scene::HeightConvention::Depth
            } else {
                texmap::scene::HeightConvention::Height
            };
            let (name, height) = match procedural_height(path, a.depth_map)? {
                Some(p) => p,
                None => (
                    path.file_stem()
                        .map(|s| s.to_string_lossy().into_owned())
                        .unwrap_or_default(),
                    texmap::image_io::load_height_map(path, convention)?,
                ),
            };
            vec![HeightSource {
                name,
                height: std::sync::Arc::new(height),
                scale: a.scale.unwrap_or(0.08),
            }]
        }
        None => {
            if a.scale.is_some() || a.depth_map {
                anyhow::bail!("invalid arguments: --scale and --depth-map need --height");
            }
            builtin_sources()
        }
    };
    let ctx = crate::args::open_gpu(a.gpu.backend)?;
    let total = sources.len() as u64 * settings.progress_steps();
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg:40} [{bar:30}] {pos}/{len} {elapsed}")
            .unwrap(),
    );
    let mut rows = Vec::new();
    for source in &sources {
        rows.extend(evaluate(&ctx, source, &settings, |m| {
            bar.set_message(m.to_string());
            bar.inc(1);
        })?);
    }
    // Curved silhouettes on sphere and torus, for the built-in fields.
    let silhouettes = if builtin {
        silhouette_rows(&ctx, &settings.candidates, &bar)?
    } else {
        Vec::new()
    };
    bar.finish_and_clear();
    if a.json {
        let mut extra = serde_json::Map::new();
        if builtin {
            extra.insert("silhouettes".into(), serde_json::to_value(&silhouettes)?);
        }
        super::print_json_with(&ctx.summary, serde_json::to_value(&rows)?, extra);
    } else {
        print!("{}", surface_table(&rows));
        if builtin {
            print!("\n{}", silhouette_table(&silhouettes));
        }
    }
    Ok(())
}

/// `eval::silhouette` for the displacing candidates among `candidates`.
pub fn silhouette_rows(
    ctx: &texmap::gpu::GpuContext,
    candidates: &[texmap::eval::surface::Candidate],
    bar: &indicatif::ProgressBar,
) -> Result<Vec<texmap::eval::silhouette::SilhouetteRow>> {
    use texmap::eval::silhouette::{evaluate, SilhouetteEval};
    let settings = SilhouetteEval {
        candidates: candidates
            .iter()
            .filter(|c| c.technique.displaces())
            .cloned()
            .collect(),
        ..SilhouetteEval::default()
    };
    if settings.candidates.is_empty() {
        return Ok(Vec::new());
    }
    bar.inc_length(
        (settings.scenes.len()
            * (settings.elevations_deg.len() * (settings.candidates.len() + 1) + 1)) as u64,
    );
    Ok(evaluate(ctx, &settings, |m| {
        bar.set_message(m.to_string());
        bar.inc(1);
    })?)
}

/// Silhouette rows as a Markdown table.
pub fn silhouette_table(rows: &[texmap::eval::silhouette::SilhouetteRow]) -> String {
    let mut t = String::from("| scene | technique | preset | camera elevation | silhouette IoU | extra px | missing px |\n|---|---|---|---|---|---|---|\n");
    for r in rows {
        t.push_str(&format!(
            "| {} | {} | {} | {}° | {:.4} | {} | {} |\n",
            r.scene,
            r.technique,
            r.preset.as_deref().unwrap_or("-"),
            r.elevation_deg,
            r.silhouette_iou,
            r.extra_pixels,
            r.missing_pixels
        ));
    }
    t
}

/// The rows as a Markdown table.
pub fn surface_table(rows: &[texmap::eval::surface::SurfaceRow]) -> String {
    let mut t = String::from("| height field | technique | preset | angle | light elevation | mean uv err (texels) | p95 uv err | coverage mismatch % | shadow agreement % | samples/px | max offset / scale | GPU ms |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        t.push_str(&format!(
            "| {} | {} | {} | {} | {:.1}° | {:.2} | {:.2} | {:.2} | {} | {:.1} | {:.2} | {} |\n",
            r.height_field,
            r.technique,
            r.preset.as_deref().unwrap_or("-"),
            r.angle_deg,
            r.light_elevation_deg,
            r.mean_uv_error_texels,
            r.p95_uv_error_texels,
            r.coverage_mismatch_pct,
            match (r.shadow_agreement_pct, r.shadow_term_agreement_pct) {
                (Some(v), Some(term)) => format!("{v:.1} (term alone {term:.1})"),
                (Some(v), None) => format!("{v:.1}"),
                _ => "-".into(),
            },
            r.samples_per_pixel,
            r.max_offset_over_scale,
            r.gpu_ms
                .map(|v| format!("{v:.2}"))
                .unwrap_or_else(|| "-".into()),
        ));
    }
    t
}

#[derive(clap::Args, Debug)]
pub struct TangentArgs {
    /// The model (.gltf or .glb).
    #[arg(long)]
    pub model: PathBuf,
    /// Flip the normal map's green channel: a control that must fail.
    #[arg(long)]
    pub flip_normal_y: bool,
    /// Render size (square).
    #[arg(long, default_value_t = 768)]
    pub size: u32,
    /// Direction the light travels.
    #[arg(long, value_parser = crate::args::parse_direction)]
    pub light: Option<Vec3>,
    /// Also write the render here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

pub fn run(c: EvalCommand) -> Result<()> {
    match c {
        EvalCommand::Tangents(a) => run_tangents(a),
        EvalCommand::Surface(a) => run_surface(a),
        EvalCommand::Shadow(a) => run_shadow(a),
        EvalCommand::Aliasing(a) => run_aliasing(a),
        EvalCommand::Stability(a) => run_stability(a),
    }
}

/// `--techniques a,b,c`: each a shadow technique other than `none`.
fn parse_techniques(list: &str) -> Result<Vec<texmap::shadow::ShadowTechnique>> {
    list.split(',')
        .map(|n| {
            texmap::shadow::ShadowTechnique::parse(n)?.ok_or_else(|| {
                texmap::Error::param("shadow technique", "'none' casts no shadows to measure")
                    .into()
            })
        })
        .collect()
}

fn run_stability(a: StabilityArgs) -> Result<()> {
    use texmap::eval::stability::{evaluate, StabilityEval};
    let mut settings = StabilityEval {
        width: a.setup.view.size.0,
        height: a.setup.view.size.1,
        budget: a.setup.res.resolution()?,
        frames: a.frames,
        step: a.step,
        ..StabilityEval::default()
    };
    if let Some(list) = &a.techniques {
        settings.techniques = parse_techniques(list)?;
    }
    let scene = a.setup.scene.load_or(DEFAULT_SHADOW_SCENE)?;
    let camera = a.setup.view.camera(&scene);
    let light = a.setup.lights.sun(&scene, None);
    let ctx = crate::args::open_gpu(a.gpu.backend)?;
    let rows = evaluate(&ctx, &scene, camera, light, &settings, |m| {
        eprintln!("{}: {m}", scene.name)
    })?;
    if a.json {
        super::print_json(&ctx.summary, serde_json::to_value(&rows)?);
    } else {
        print!("{}", stability_table(&rows));
    }
    Ok(())
}

/// The rows as a Markdown table.
pub fn stability_table(rows: &[texmap::eval::stability::StabilityRow]) -> String {
    let mut t = String::from("| scene | motion | technique | stabilize | flicker % | edge shift px | step |\n|---|---|---|---|---|---|---|\n");
    for r in rows {
        t.push_str(&format!(
            "| {} | {} | {} | {} | {:.3} | {:.3} | {:.4} |\n",
            r.scene,
            r.motion.name(),
            r.technique,
            r.stabilize,
            r.flicker_pct,
            r.edge_shift_px,
            r.step
        ));
    }
    t
}

fn run_aliasing(a: AliasingArgs) -> Result<()> {
    use texmap::eval::aliasing::{evaluate, AliasingEval};
    let mut settings = AliasingEval {
        width: a.setup.view.size.0,
        height: a.setup.view.size.1,
        budget: a.setup.res.resolution()?,
        depths: a.depths,
        ..AliasingEval::default()
    };
    if let Some(list) = &a.techniques {
        settings.techniques = parse_techniques(list)?;
    }
    if a.setup.lights.punctual() {
        if let Some(t) = settings
            .techniques
            .iter()
            .find(|t| t.needs_directional_light())
        {
            anyhow::bail!(
                "unsupported: {} with a point or spot light (splits and warps follow a directional light; pass --techniques basic)",
                t.name()
            );
        }
    }
    let fig22 = a.setting.is_some();
    let (scene, camera, light) = if fig22 {
        let s = &a.setup;
        if s.scene.scene.is_some()
            || s.scene.sun.is_some()
            || s.view.camera.is_some()
            || s.lights.light.is_some()
            || s.lights.punctual()
        {
            anyhow::bail!(
                "invalid arguments: --setting fig22 sets its own scene, camera and light (drop --scene, --sun, --camera and the light flags)"
            );
        }
        settings.measure = texmap::eval::aliasing::Measure::Lloyd;
        texmap::eval::aliasing::fig22_view(s.view.aspect())
    } else {
        let scene = a.setup.scene.load_or(DEFAULT_SHADOW_SCENE)?;
        let camera = a.setup.view.camera(&scene);
        let light = a.setup.lights.sun(&scene, None);
        (scene, camera, light)
    };
    eprintln!(
        "{}: aliasing of {} techniques",
        scene.name,
        settings.techniques.len()
    );
    let rows = evaluate(&scene, camera, light, &settings)?;
    let bounds = fig22
        .then(texmap::eval::aliasing::Fig22Bounds::new)
        .transpose()?;
    if a.json {
        let cpu = texmap::gpu::AdapterSummary {
            name: "none".into(),
            backend: "cpu".into(),
            device_type: "Cpu".into(),
            driver: "no GPU used: the renderer's matrices, evaluated on the CPU".into(),
            driver_info: String::new(),
        };
        let mut extra = serde_json::Map::new();
        if let Some(b) = &bounds {
            extra.insert("bounds".into(), serde_json::to_value(b)?);
        }
        super::print_json_with(&cpu, serde_json::to_value(&rows)?, extra);
    } else {
        print!("{}", aliasing_table(&rows));
        if let Some(b) = &bounds {
            println!(
                "\nanalytic maxima (Lloyd et al. 2006): uniform {:.1}, lispsm {:.1}, pssm {:.1}, pssm+lispsm {:.2}, logarithmic ideal {:.2}",
                b.uniform, b.lispsm, b.pssm, b.pssm_lispsm, b.logarithmic
            );
        }
    }
    Ok(())
}

/// The rows as a Markdown table, with the error at a few view depths.
pub fn aliasing_table(rows: &[texmap::eval::aliasing::AliasingRow]) -> String {
    let mut t = String::from(
        "| scene | technique | texels | max error | mean error | error near → far |\n|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let picks: Vec<String> = (0..5)
            .filter_map(|k| r.curve.get(k * (r.curve.len().saturating_sub(1)) / 4))
            .map(|[z, e]| format!("{e:.2} at {z:.1} m"))
            .collect();
        t.push_str(&format!(
            "| {} | {} | {} | {:.2} | {:.2} | {} |\n",
            r.scene,
            r.technique,
            r.texels,
            r.max_error,
            r.mean_error,
            picks.join(", ")
        ));
    }
    t
}

fn run_tangents(a: TangentArgs) -> Result<()> {
    if let Some(out) = &a.out {
        crate::args::check_output(out)?;
    }
    let scene = texmap::scene::gltf_import::load(&a.model)?;
    let ctx = crate::args::open_gpu(a.gpu.backend)?;
    let mut settings = TangentEval {
        size: a.size,
        flip_normal_y: a.flip_normal_y,
        ..Default::default()
    };
    if let Some(l) = a.light {
        settings.light_direction = l;
    }
    let report = tangents::evaluate(&ctx, &scene, &settings).context("eval tangents")?;
    if let Some(out) = &a.out {
        crate::args::save_png(out, &report.image)?;
    }
    if a.json {
        super::print_json(&ctx.summary, serde_json::to_value(&report.cells)?);
    } else {
        println!(
            "{:>4} {:>5} {:>9} {:>14}",
            "row", "cell", "reference", "mean_abs_diff"
        );
        for c in &report.cells {
            println!(
                "{:>4} {:>5} {:>9} {:>14.4}",
                c.row, c.cell, c.reference_cell, c.mean_abs_diff
            );
        }
        println!(
            "{} normal-mapped cells against {} geometry cells; worst {:.4}",
            report.cells.len(),
            report.geometry_cells,
            report.max_diff()
        );
    }
    Ok(())
}
