//! `texmap eval shadow`: shadow-map techniques against ray-traced shadows,
//! and the tables the gallery shares.

use crate::cmd::groups::{CameraArgs, LightArgs, SceneArgs, ShadowResArgs};
use crate::cmd::GpuArgs;
use anyhow::{Context, Result};

/// The scene `eval shadow` and `eval aliasing` measure without `--scene`
/// (the first of [`default_shadow_scenes`]).
pub const DEFAULT_SHADOW_SCENE: &str = "city";

/// What the shadow evaluations look at and measure: the scene, its lights,
/// the view, the texel budget, the techniques and their parameters.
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
    /// Shadow techniques, comma-separated (`pcf,pssm+vsm`) [default: eval
    /// shadow and eval stability: every technique, pcf at each of its
    /// kernel sizes; eval aliasing: basic, psm, pssm, lispsm, pssm+lispsm].
    #[arg(long)]
    pub techniques: Option<String>,
    /// Shadow parameters, set on every technique measured that takes them.
    #[command(flatten)]
    pub shadow_params: crate::cmd::ShadowParamArgs,
}

#[derive(clap::Args, Debug)]
pub struct ShadowEvalArgs {
    #[command(flatten)]
    pub setup: ShadowSetupArgs,
    /// Timed frames per technique (the median is reported); 0 renders one
    /// untimed frame per technique, to score alone.
    #[arg(long, default_value_t = 3)]
    pub repeats: u32,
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
    /// Score against an area light: the reference sends --reference-samples
    /// shadow rays a pixel over the light's disk, and rows gain
    /// `visibility_mae` and `penumbra_mae`. A sun without --light-size (or a
    /// size in the scene) is 1.5° across; a point or spot light needs
    /// --light-radius. Not with --sun-azimuths.
    #[arg(long, conflicts_with = "sun_azimuths")]
    pub soft: bool,
    /// Shadow rays a pixel of the area-light reference (with --soft).
    #[arg(long, value_name = "N", requires = "soft", default_value_t = texmap::reference::area_light::DEFAULT_SAMPLES,
          value_parser = clap::value_parser!(u32).range(1..=texmap::reference::area_light::MAX_SAMPLES as i64))]
    pub reference_samples: u32,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// The scenes `eval shadow` runs on by default: `city`, with its own
/// camera and sun, and with TEXMAP_ASSETS the truck town, seen from its
/// framing camera under the sun [`picked_sun`] picks for it, as any glTF
/// file without a sun is.
pub fn default_shadow_scenes(
    params: &texmap::scene::BuiltinParams,
) -> Result<Vec<texmap::scene::Scene>> {
    let mut v = vec![texmap::scene::BuiltinScene::City.build(params)];
    if let Some(dir) = std::env::var_os("TEXMAP_ASSETS") {
        let path = std::path::Path::new(&dir).join("godot-truck-town/model/town_model_jpg.gltf");
        if path.exists() {
            v.push(texmap::scene::gltf_import::load(&path)?);
        }
    }
    Ok(v)
}

pub(super) fn run_shadow(a: ShadowEvalArgs) -> Result<()> {
    use texmap::eval::shadow::{evaluate, ShadowEval};
    let budget = a.setup.res.resolution()?;
    let scenes = match &a.setup.scene.scene {
        Some(_) => vec![a.setup.scene.load()?],
        None => default_shadow_scenes(&a.setup.scene.params())?,
    };
    let ctx = crate::args::open_gpu(a.gpu.backend)?;
    let mut settings = ShadowEval {
        width: a.setup.view.size.0,
        height: a.setup.view.size.1,
        budget,
        repeats: a.repeats,
        error_maps: a.error_maps.clone(),
        params: a.setup.shadow_params.values.clone(),
        soft_samples: a.soft.then_some(a.reference_samples),
        ..ShadowEval::default()
    };
    if let Some(list) = &a.setup.techniques {
        settings.techniques = parse_techniques(list)?;
    }
    let mut rows = Vec::new();
    for scene in scenes {
        let camera = a.setup.view.camera(&scene);
        let mut light = match (a.setup.lights.given(), has_sun(&scene)) {
            (None, false) => picked_sun(&scene, &camera, &a.setup.lights),
            _ => a.setup.lights.sun(&scene),
        };
        if a.soft {
            light = texmap::reference::area_light::sized_for_soft(light)?;
        }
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
        crate::cmd::print_json(&ctx.summary, serde_json::to_value(&rows)?);
    } else {
        print!("{}", shadow_table(&rows));
        if a.soft {
            print!("\n{}", soft_table(&rows));
        }
        if a.sun_azimuths.is_some() {
            print!("\n{}", mean_table(&rows));
        }
    }
    Ok(())
}

/// Whether `scene` brings a directional light of its own.
fn has_sun(scene: &texmap::scene::Scene) -> bool {
    scene
        .lights
        .iter()
        .any(|l| matches!(l, texmap::scene::Light::Directional { .. }))
}

/// A sun for a scene that brings none and was given none: the first whose
/// ray-traced preview shadows part of the view
/// ([`texmap::eval::sun_pick::pick_sun`]), sized by the flags; the default
/// sun where none does.
fn picked_sun(
    scene: &texmap::scene::Scene,
    camera: &texmap::scene::Camera,
    lights: &LightArgs,
) -> texmap::scene::Light {
    match pick_sun_said(scene, camera) {
        Some(light) => lights.sized(light),
        None => lights.sun(scene),
    }
}

/// The scene's own sun, else the one [`picked_sun`] picks, else the
/// default sun: the light the default shadow scenes are scored under.
pub fn own_or_picked_sun(
    scene: &texmap::scene::Scene,
    camera: &texmap::scene::Camera,
) -> texmap::scene::Light {
    if has_sun(scene) {
        return crate::cmd::groups::scene_sun(scene);
    }
    pick_sun_said(scene, camera).unwrap_or_else(texmap::scene::Light::default_sun)
}

/// [`texmap::eval::sun_pick::pick_sun`], its choice (or its failure) said
/// on stderr.
fn pick_sun_said(
    scene: &texmap::scene::Scene,
    camera: &texmap::scene::Camera,
) -> Option<texmap::scene::Light> {
    use texmap::eval::sun_pick::{pick_sun, PREVIEW, SHADOWED_PCT};
    let (w, h) = PREVIEW;
    let (lo, hi) = SHADOWED_PCT;
    let picked = pick_sun(scene, camera, crate::cmd::groups::SUN_INTENSITY);
    match &picked {
        Some(p) => eprintln!(
            "{}: no sun given or in the scene; picked one {}° up at azimuth {}°, which shadows {:.0}% of a {w}×{h} preview",
            scene.name, p.elevation_deg, p.azimuth_deg, p.shadowed_pct
        ),
        None => eprintln!(
            "{}: no sun tried shadows {lo}–{hi}% of a {w}×{h} preview; using the default sun",
            scene.name
        ),
    }
    picked.map(|p| p.light)
}

/// The shadow table's columns; a sun sweep's rows lead with the azimuth.
pub fn shadow_head(sweep: bool) -> Vec<&'static str> {
    let mut head = if sweep { vec!["sun azimuth"] } else { vec![] };
    head.extend([
        "scene",
        "technique",
        "texels",
        "reference shadowed %",
        "misclassified %",
        "± 95%",
        "false lit %",
        "false shadow %",
        "umbra bleeding %",
        "warp fallbacks",
        "GPU ms",
    ]);
    head
}

/// One row's cells, under [`shadow_head`]; a vacuous row shows a dash for
/// each score.
pub fn shadow_cells(r: &texmap::eval::shadow::ShadowRow, sweep: bool) -> Vec<String> {
    let mut cells = if sweep {
        vec![format!("{}°", r.sun_azimuth_deg.unwrap_or(f32::NAN))]
    } else {
        vec![]
    };
    cells.extend([
        r.scene.clone(),
        r.technique.clone(),
        format!("{} ({}x {}²)", r.texels, r.layers, r.resolution),
        format!("{:.1}", r.reference_shadowed_pct),
    ]);
    cells.extend(
        [
            r.misclassified_pct,
            r.misclassified_ci95,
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
        }),
    );
    cells.push(r.warp_fallbacks.to_string());
    cells.push(
        r.gpu_ms
            .map(|v| format!("{v:.2}"))
            .unwrap_or_else(|| "-".into()),
    );
    cells
}

/// The rows as a Markdown table.
pub fn shadow_table(rows: &[texmap::eval::shadow::ShadowRow]) -> String {
    let sweep = rows.iter().any(|r| r.sun_azimuth_deg.is_some());
    crate::cmd::markdown::table(
        &shadow_head(sweep),
        rows.iter().map(|r| shadow_cells(r, sweep)),
    )
}

/// The soft-shadow table's columns.
pub const SOFT_HEAD: [&str; 6] = [
    "scene",
    "technique",
    "visibility MAE",
    "penumbra MAE",
    "penumbra width corr",
    "GPU ms",
];

/// One `--soft` row's area-light scores, under [`SOFT_HEAD`].
pub fn soft_cells(r: &texmap::eval::shadow::ShadowRow) -> Vec<String> {
    let cell =
        |v: Option<f64>, digits: usize| v.map_or_else(|| "-".into(), |v| format!("{v:.digits$}"));
    vec![
        r.scene.clone(),
        r.technique.clone(),
        cell(r.visibility_mae, 4),
        cell(r.penumbra_mae, 4),
        cell(r.penumbra_width_corr, 3),
        cell(r.gpu_ms, 2),
    ]
}

/// The area-light scores of `--soft` rows as a Markdown table.
pub fn soft_table(rows: &[texmap::eval::shadow::ShadowRow]) -> String {
    crate::cmd::markdown::table(&SOFT_HEAD, rows.iter().map(soft_cells))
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
        "| scene | technique | suns | mean misclassified % | ± 95% | to basic | suns with warp fallbacks |\n|---|---|---|---|---|---|---|\n",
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
                "| {} | {} | {suns} | — | — | — | — |\n",
                r.scene, r.technique
            ));
            continue;
        };
        let ratio = mean_misclassified(&of_scene, "basic")
            .map(|b| format!("{:.3}", mean / b.max(1e-9)))
            .unwrap_or_else(|| "-".into());
        // The suns' intervals, taken as independent views.
        let cis: Vec<f64> = of_scene
            .iter()
            .filter(|x| x.technique == r.technique && !x.vacuous)
            .map(|x| x.misclassified_ci95)
            .collect();
        let ci = cis.iter().map(|c| c * c).sum::<f64>().sqrt() / cis.len().max(1) as f64;
        let fell_back = of_scene
            .iter()
            .filter(|x| x.technique == r.technique && x.warp_fallbacks > 0)
            .count();
        t.push_str(&format!(
            "| {} | {} | {suns} | {mean:.2} | {ci:.2} | {ratio} | {fell_back} |\n",
            r.scene, r.technique
        ));
    }
    t
}

/// `--techniques a,b,c`: each a shadow technique other than `none`.
pub(super) fn parse_techniques(list: &str) -> Result<Vec<texmap::shadow::ShadowTechnique>> {
    list.split(',')
        .map(|n| {
            texmap::shadow::ShadowTechnique::parse(n)?.ok_or_else(|| {
                texmap::Error::param("shadow technique", "'none' casts no shadows to measure")
                    .into()
            })
        })
        .collect()
}
