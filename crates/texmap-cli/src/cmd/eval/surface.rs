//! `texmap eval surface`: height-field techniques against true displaced
//! geometry, and the silhouette and surface tables.

use crate::cmd::GpuArgs;
use anyhow::Result;
use std::path::PathBuf;

/// `procedural:NAME[:SIZE]`: the name it is reported under and the height
/// map of that procedural material; `None` for a file path.
pub(super) fn procedural_height(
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
    /// scene file's procedural material (bricks, shapes, spikes) at SIZE² texels
    /// (default 512) (default: the built-in shapes and wall fields).
    #[arg(long)]
    pub height: Option<PathBuf>,
    /// The height map is a depth map (white = deep).
    #[arg(long)]
    pub depth_map: bool,
    /// Height of white in UV units, map widths on a square map (with --height; default 0.08).
    #[arg(long, value_parser = crate::args::parse_scale)]
    pub scale: Option<f32>,
    /// Vertices a texel of the displaced reference geometry along each
    /// axis (with --height; 1 to 8). With 1 the grid has one vertex a texel,
    /// which smooths features one texel wide; above 1 its vertices fall on
    /// every texel centre and between them.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=8))]
    pub reference_subdivision: u32,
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
    /// Distance fading for every candidate: height-map texels a pixel where
    /// the fade to normal mapping starts (default 0, never). The rows then
    /// score the faded surface: what fading costs in accuracy there.
    #[arg(long)]
    pub fade_texels: Option<f32>,
    /// Distance fading for every candidate: world units from the eye where
    /// the fade to normal mapping starts (default 0, never).
    #[arg(long)]
    pub fade_distance: Option<f32>,
    /// Also score the shadow term of the techniques that trace their own
    /// hit (pom, relief, cone, qdm, …) at that hit, as horizon's always is
    /// ("term alone", `shadow_term_agreement_pct`): what the light ray
    /// misses, apart from the view ray. One more traced shadow a pixel.
    #[arg(long)]
    pub term_at_hit: bool,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// Comma-separated degrees, each in `lo..=hi` (above `lo` when `open`).
pub(super) fn parse_degrees(s: &str, what: &str, lo: f32, hi: f32, open: bool) -> Result<Vec<f32>> {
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

pub(super) fn parse_angles(s: &str) -> Result<Vec<f32>> {
    parse_degrees(s, "angles", 0.0, 89.0, false)
}

pub(super) fn parse_elevations(s: &str) -> Result<Vec<f32>> {
    parse_degrees(s, "light elevations", 0.0, 90.0, true)
}

pub(super) fn parse_candidates(s: &str) -> Result<Vec<texmap::eval::surface::Candidate>> {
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

pub(super) fn run_surface(a: SurfaceArgs) -> Result<()> {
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
        term_at_hit: a.term_at_hit,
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
        if let Some(v) = a.fade_texels {
            c.params.fade_texels = v;
        }
        if let Some(v) = a.fade_distance {
            c.params.fade_distance = v;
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
                reference_subdivision: a.reference_subdivision,
                ..HeightSource::new(name, std::sync::Arc::new(height), a.scale.unwrap_or(0.08))
            }]
        }
        None => {
            if a.scale.is_some() || a.depth_map || a.reference_subdivision != 1 {
                anyhow::bail!(
                    "invalid arguments: --scale, --depth-map and --reference-subdivision need --height"
                );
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
        crate::cmd::print_json_with(&ctx.summary, serde_json::to_value(&rows)?, extra);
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
        bake_cache: texmap::surface::at_load::cache_dir(),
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
    crate::cmd::markdown::table(&SILHOUETTE_HEAD, rows.iter().map(silhouette_cells))
}

/// The silhouette table's columns.
pub const SILHOUETTE_HEAD: [&str; 7] = [
    "scene",
    "technique",
    "preset",
    "camera elevation",
    "silhouette IoU",
    "extra px",
    "missing px",
];

/// One silhouette row's cells, under [`SILHOUETTE_HEAD`].
pub fn silhouette_cells(r: &texmap::eval::silhouette::SilhouetteRow) -> Vec<String> {
    vec![
        r.scene.clone(),
        r.technique.clone(),
        r.preset.clone().unwrap_or_else(|| "-".into()),
        format!("{}°", r.elevation_deg),
        format!("{:.4}", r.silhouette_iou),
        r.extra_pixels.to_string(),
        r.missing_pixels.to_string(),
    ]
}

/// The surface table's columns.
pub const SURFACE_HEAD: [&str; 12] = [
    "height field",
    "technique",
    "preset",
    "angle",
    "light elevation",
    "mean uv err (texels)",
    "p95 uv err",
    "coverage mismatch %",
    "shadow agreement %",
    "samples/px",
    "max offset / scale",
    "GPU ms",
];

/// One row's cells, under [`SURFACE_HEAD`].
pub fn surface_cells(r: &texmap::eval::surface::SurfaceRow) -> Vec<String> {
    let shadow = match (r.shadow_agreement_pct, r.shadow_term_agreement_pct) {
        (Some(v), Some(term)) => format!("{v:.1} (term alone {term:.1})"),
        (Some(v), None) => format!("{v:.1}"),
        _ => "-".into(),
    };
    vec![
        r.height_field.clone(),
        r.technique.clone(),
        r.preset.clone().unwrap_or_else(|| "-".into()),
        r.angle_deg.to_string(),
        format!("{:.1}°", r.light_elevation_deg),
        format!("{:.2}", r.mean_uv_error_texels),
        format!("{:.2}", r.p95_uv_error_texels),
        format!("{:.2}", r.coverage_mismatch_pct),
        shadow,
        format!("{:.1}", r.samples_per_pixel),
        format!("{:.2}", r.max_offset_over_scale),
        r.gpu_ms
            .map(|v| format!("{v:.2}"))
            .unwrap_or_else(|| "-".into()),
    ]
}

/// The rows as a Markdown table.
pub fn surface_table(rows: &[texmap::eval::surface::SurfaceRow]) -> String {
    crate::cmd::markdown::table(&SURFACE_HEAD, rows.iter().map(surface_cells))
}
