//! `texmap gallery`: every technique on every built-in scene, with an HTML
//! index to look at and a Markdown report of the measured figures.

use super::chart::escape;
use super::GpuArgs;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;
use texmap::eval::shadow::{self as shadow_eval, ShadowEval, ShadowRow};
use texmap::gpu::GpuContext;
use texmap::image_io::write_atomic;
use texmap::render::{GpuScene, RenderSettings, Renderer};
use texmap::scene::{BuiltinParams, BuiltinScene, Camera, Light, Scene};
use texmap::shadow::{ShadowSettings, ShadowTechnique};
use texmap::surface::SurfaceTechnique;

#[derive(clap::Args, Debug)]
pub struct GalleryArgs {
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Size of each image, WxH.
    #[arg(long, default_value = "512x512", value_parser = crate::args::parse_size)]
    pub size: (u32, u32),
    #[command(flatten)]
    pub gpu: GpuArgs,
}

struct Entry {
    scene: BuiltinScene,
    technique: SurfaceTechnique,
    file: String,
    /// GPU time from timestamp queries, where the adapter has them.
    ms: Option<f64>,
}

pub fn run(a: GalleryArgs) -> Result<()> {
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("{}: cannot create directory", a.out.display()))?;
    let ctx = crate::args::open_gpu(a.gpu.backend)?;
    let mut renderer = Renderer::new(&ctx);
    let params = BuiltinParams::default();
    let (w, h) = a.size;
    let total = (BuiltinScene::ALL.len() * SurfaceTechnique::ALL.len()) as u64;
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{msg:32} [{bar:30}] {pos}/{len} {elapsed}")
            .unwrap()
            .progress_chars("=> "),
    );
    let started = Instant::now();
    let mut entries = Vec::new();
    let mut agreement = Vec::new();
    for &scene_kind in BuiltinScene::ALL.iter() {
        bar.set_message(format!("building {}", scene_kind.name()));
        let mut scene = scene_kind.build(&params);
        for &technique in SurfaceTechnique::ALL {
            super::bake::bake_for(&mut scene, technique)?;
        }
        let gpu_scene = GpuScene::upload(&ctx, &renderer, &scene)?;
        let camera = scene.opening_camera(w as f32 / h as f32);
        let mut images = Vec::new();
        for &technique in SurfaceTechnique::ALL {
            bar.set_message(format!("{} / {}", scene_kind.name(), technique.name()));
            let mut s = render_settings(&scene, (w, h), technique, camera);
            s.timing = true;
            let out = renderer.render(&ctx, &gpu_scene, &s)?;
            let ms = out.gpu_ms;
            let file = format!("{}-{}.png", scene_kind.name(), technique.name());
            crate::args::save_png(&a.out.join(&file), &out.color)?;
            images.push((technique, out.color));
            entries.push(Entry {
                scene: scene_kind,
                technique,
                file,
                ms,
            });
            bar.inc(1);
        }
        let find = |t: SurfaceTechnique| images.iter().find(|(x, _)| *x == t).map(|(_, i)| i);
        if let (Some(b), Some(n), Some(f)) = (
            find(SurfaceTechnique::BUMP),
            find(SurfaceTechnique::NORMAL),
            find(SurfaceTechnique::FLAT),
        ) {
            let bn = texmap::reference::flip(b, n)?.mean;
            let bf = texmap::reference::flip(b, f)?.mean;
            agreement.push((scene_kind, bn, bf));
        }
    }
    bar.finish_and_clear();
    // Seconds each stage took, for the closing line.
    let mut stages: Vec<(&str, f64)> = Vec::new();
    let mut lap = started;
    let mut stage = |name: &'static str| {
        stages.push((name, lap.elapsed().as_secs_f64()));
        lap = Instant::now();
    };
    stage("renders");
    let surface_rows = surface_eval(&ctx)?;
    stage("surface eval");
    let silhouettes = {
        let bar = ProgressBar::new(0);
        let rows = super::eval::silhouette_rows(
            &ctx,
            &texmap::eval::surface::Candidate::defaults(),
            &bar,
        )?;
        bar.finish_and_clear();
        rows
    };
    stage("silhouettes");
    let (surface_html, surface_charts_md) = surface_charts(&surface_rows, &a.out)?;
    let (shadow_html, shadow_md) = shadow_section(&ctx, &mut renderer, &a.out, (w, h))?;
    stage("shadows");
    let mut report = report_md(&entries, &agreement, &ctx.summary.to_string(), (w, h));
    report.push_str(&surface_report(&surface_rows));
    report.push_str(&surface_charts_md);
    report.push_str("\n## Curved silhouettes against the displaced object\n\n`texmap eval surface` (with the built-in fields): covered pixels of `sphere` and `torus` against the object tessellated 8× finer and really displaced, seen from three elevations; `relief-curved` discards the rays that leave the relief.\n\n");
    report.push_str(&super::eval::silhouette_table(&silhouettes));
    report.push_str(&shadow_md);
    write_atomic(&a.out.join("report.md"), report.as_bytes())?;
    // The index carries the report too, tables in HTML, so nobody has to
    // open report.md.
    let mut html = index_html(&entries, &ctx.summary.to_string());
    let figures = super::markdown::to_html(&report);
    html = html.replace(
        "</body></html>",
        &format!(
            "{}{surface_html}{shadow_html}\n{figures}</body></html>",
            compare_html(&entries)
        ),
    );
    write_atomic(&a.out.join("index.html"), html.as_bytes())?;
    let stages: Vec<String> = stages
        .iter()
        .map(|(n, t)| format!("{n} {t:.1} s"))
        .collect();
    eprintln!(
        "gallery: {} images in {:.1} s ({}); open {}",
        entries.len(),
        started.elapsed().as_secs_f64(),
        stages.join(", "),
        a.out.join("index.html").display()
    );
    Ok(())
}

fn index_html(entries: &[Entry], adapter: &str) -> String {
    let mut h = String::new();
    h.push_str(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>texmap gallery</title><style>",
    );
    h.push_str("body{font-family:sans-serif;background:#1b1b1f;color:#ddd;margin:2em}table{border-collapse:collapse}");
    h.push_str("table.data td,table.data th{border:1px solid #444;text-align:right;font-size:90%}table.data th{background:#2a2a30}code{color:#9cf}a{color:#9cf}");
    h.push_str("td,th{padding:6px;text-align:center;vertical-align:top}img{width:256px;image-rendering:auto;border:1px solid #444}");
    h.push_str("th{font-weight:600}small{color:#999}</style></head><body>");
    let _ = write!(
        h,
        "<h1>texmap gallery</h1><p><small>adapter: {}</small></p>",
        escape(adapter)
    );
    h.push_str("<p>Rows are scenes, columns are surface techniques. <a href=\"report.md\">report.md</a> has the measured figures.</p><table><tr><th></th>");
    for t in SurfaceTechnique::ALL {
        let _ = write!(
            h,
            "<th>{}<br><small>{}</small></th>",
            t.name(),
            escape(t.description())
        );
    }
    h.push_str("</tr>");
    for s in BuiltinScene::ALL.iter() {
        let _ = write!(
            h,
            "<tr><th>{}<br><small>{}</small></th>",
            s.name(),
            escape(s.description())
        );
        for t in SurfaceTechnique::ALL {
            match entries.iter().find(|e| e.scene == *s && e.technique == *t) {
                Some(e) => {
                    let _ = write!(h, "<td><a href=\"{0}\"><img src=\"{0}\" alt=\"{1} {2}\"></a><br><small>{1} · {2}</small></td>", e.file, s.name(), t.name());
                }
                None => h.push_str("<td></td>"),
            }
        }
        h.push_str("</tr>");
    }
    h.push_str("</table></body></html>\n");
    h
}

fn report_md(
    entries: &[Entry],
    agreement: &[(BuiltinScene, f32, f32)],
    adapter: &str,
    size: (u32, u32),
) -> String {
    let mut r = String::new();
    let _ = writeln!(
        r,
        "# texmap gallery report\n\nAdapter: {adapter}. Images {}x{}, 4x MSAA.\n",
        size.0, size.1
    );
    r.push_str("## Techniques\n\n| technique | description | source |\n|---|---|---|\n");
    for t in SurfaceTechnique::ALL {
        let _ = writeln!(
            r,
            "| `{}` | {} | {} |",
            t.name(),
            t.description(),
            t.citation()
        );
    }
    r.push_str("\n## Bump against normal mapping\n\nMean FLIP error between `bump` (normals from the height map on the fly) and `normal` (normals baked from the same height map by `texmap bake normal`'s code). Low values mean the two agree; `flat` against `bump` shows how much detail there is to agree on.\n\n| scene | FLIP(bump, normal) | FLIP(bump, flat) |\n|---|---|---|\n");
    for (s, bn, bf) in agreement {
        let _ = writeln!(r, "| {} | {bn:.4} | {bf:.4} |", s.name());
    }
    r.push_str("\n## Render time\n\nGPU milliseconds per frame from timestamp queries, the renderer's one timing path (one sample on a shared machine, not a benchmark; `-` where the adapter has no timestamps).\n\n| scene |");
    for t in SurfaceTechnique::ALL {
        let _ = write!(r, " {} |", t.name());
    }
    r.push_str("\n|---|");
    for _ in SurfaceTechnique::ALL {
        r.push_str("---|");
    }
    r.push('\n');
    for s in BuiltinScene::ALL.iter() {
        let _ = write!(r, "| {} |", s.name());
        for t in SurfaceTechnique::ALL {
            match entries.iter().find(|e| e.scene == *s && e.technique == *t) {
                Some(Entry { ms: Some(ms), .. }) => {
                    let _ = write!(r, " {ms:.1} |");
                }
                Some(_) => r.push_str(" - |"),
                None => r.push_str(" |"),
            }
        }
        r.push('\n');
    }
    r
}

/// `eval surface` at 60° and 85° on the built-in height fields, plus the rock
/// depth map when TEXMAP_ASSETS is set.
fn surface_eval(ctx: &texmap::gpu::GpuContext) -> Result<Vec<texmap::eval::surface::SurfaceRow>> {
    use texmap::eval::surface::{builtin_sources, evaluate, HeightSource, SurfaceEval};
    let mut sources = builtin_sources();
    if let Some(dir) = std::env::var_os("TEXMAP_ASSETS") {
        let path = std::path::Path::new(&dir).join("godot-materials/texture_rock_depth.png");
        if path.exists() {
            let height =
                texmap::image_io::load_height_map(&path, texmap::scene::HeightConvention::Depth)?;
            sources.push(HeightSource {
                name: "rock (Godot)".into(),
                height: std::sync::Arc::new(height),
                scale: 0.08,
            });
        }
    }
    let settings = SurfaceEval {
        angles: vec![60.0, 85.0],
        bake_cache: texmap::bake::at_load::cache_dir(),
        ..SurfaceEval::default()
    };
    let bar = ProgressBar::new(sources.len() as u64 * settings.progress_steps());
    bar.set_style(
        ProgressStyle::with_template("{msg:40} [{bar:30}] {pos}/{len} {elapsed}")
            .unwrap()
            .progress_chars("=> "),
    );
    let mut rows = Vec::new();
    for s in &sources {
        rows.extend(evaluate(ctx, s, &settings, |m| {
            bar.set_message(m.to_string());
            bar.inc(1);
        })?);
    }
    bar.finish_and_clear();
    Ok(rows)
}

fn surface_report(rows: &[texmap::eval::surface::SurfaceRow]) -> String {
    let mut r = String::from("\n## Surface techniques against true displaced geometry\n\n`texmap eval surface --angles 60,85` (plus `--height …/texture_rock_depth.png --depth-map` with TEXMAP_ASSETS). UV errors are in texels of the height map between the technique's final UV and the UV of the real displaced grid seen at the same pixel; shadow agreement compares self-shadowing (thresholded at 0.5) with an exact CPU ray cast through the height field; samples are height reads per pixel counted in the shader; the last column is the largest UV offset in units of the height scale.\n\n");
    r.push_str(&super::eval::surface_table(rows));
    // Which to pick: the fewest reads among the settings within a texel.
    for field in rows
        .iter()
        .map(|x| x.height_field.clone())
        .collect::<std::collections::BTreeSet<_>>()
    {
        let at_60 = || {
            rows.iter()
                .filter(|x| x.height_field == field && x.angle_deg == 60.0)
        };
        let accurate = at_60()
            .filter(|x| x.p95_uv_error_texels <= 1.0)
            .min_by(|a, b| a.samples_per_pixel.total_cmp(&b.samples_per_pixel));
        let label = |x: &texmap::eval::surface::SurfaceRow| match &x.preset {
            Some(p) => format!("`{}` ({p})", x.technique),
            None => format!("`{}`", x.technique),
        };
        let line = match accurate {
            Some(best) => format!(
                "{} is the cheapest within 1 texel (p95 {:.2} texels, {:.1} reads/px)",
                label(best),
                best.p95_uv_error_texels,
                best.samples_per_pixel
            ),
            None => "no technique is within 1 texel".to_string(),
        };
        let _ = writeln!(r, "\n**{field}, 60°:** {line}.");
    }
    r
}

/// The gallery's render settings for `scene`: its lights and ambient, 4x MSAA.
fn render_settings(
    scene: &Scene,
    (w, h): (u32, u32),
    technique: SurfaceTechnique,
    camera: Camera,
) -> RenderSettings {
    let mut s = RenderSettings::new(w, h, technique, camera);
    s.lights = scene.lights.clone();
    s.ambient = scene.ambient;
    s.msaa = 4;
    s
}

/// What every shadow image of the index needs.
struct Shots<'a> {
    ctx: &'a GpuContext,
    renderer: &'a mut Renderer,
    out: &'a Path,
    size: (u32, u32),
}

impl Shots<'_> {
    /// Renders `s` into `out/file` and appends its table cell to `html`.
    fn cell(
        &mut self,
        gpu: &GpuScene,
        s: &RenderSettings,
        file: &str,
        html: &mut String,
    ) -> Result<()> {
        let img = self.renderer.render(self.ctx, gpu, s)?.color;
        crate::args::save_png(&self.out.join(file), &img)?;
        let _ = write!(html, "<td><a href=\"{file}\"><img src=\"{file}\"></a></td>");
        Ok(())
    }

    /// One scene under its sun: a cell per technique, then pssm's split
    /// colours.
    fn sun_row(
        &mut self,
        scene: &Scene,
        kind: BuiltinScene,
        surface: SurfaceTechnique,
        html: &mut String,
    ) -> Result<()> {
        let gpu = GpuScene::upload(self.ctx, self.renderer, scene)?;
        let _ = write!(
            html,
            "<tr><th>{}<br><small>{}</small></th>",
            kind.name(),
            surface.name()
        );
        let mut names = shadow_names();
        let shadows = names.len();
        names.push("pssm".into());
        for (i, name) in names.iter().enumerate() {
            let debug = i == shadows;
            let mut s = render_settings(scene, self.size, surface, scene.camera.unwrap());
            s.shadow = ShadowTechnique::parse(name)?.map(|t| ShadowSettings {
                debug_splits: debug,
                ..ShadowSettings::new(t)
            });
            let file = format!(
                "shadow-{}-{}{}.png",
                kind.name(),
                name.replace('+', "-"),
                if debug { "-splits" } else { "" }
            );
            self.cell(&gpu, &s, &file, html)?;
        }
        html.push_str("</tr>");
        Ok(())
    }

    /// City under one point or spot light: a cell per technique that takes
    /// it.
    fn punctual_row(
        &mut self,
        city: &Scene,
        city_gpu: &GpuScene,
        (light_name, light): (&str, Light),
        html: &mut String,
    ) -> Result<()> {
        let _ = write!(
            html,
            "<tr><th>city<br><small>{light_name} light</small></th>"
        );
        for name in &shadow_names() {
            let Some(t) = ShadowTechnique::parse(name)? else {
                html.push_str("<td></td>");
                continue;
            };
            if t.needs_directional_light() {
                html.push_str("<td><small>needs a directional light</small></td>");
                continue;
            }
            let camera = city.camera.unwrap();
            let mut s = render_settings(city, self.size, SurfaceTechnique::FLAT, camera);
            s.lights = vec![light];
            s.shadow = Some(ShadowSettings::new(t));
            let file = format!("shadow-city-{light_name}-{}.png", name.replace('+', "-"));
            self.cell(city_gpu, &s, &file, html)?;
        }
        html.push_str("<td></td></tr>");
        Ok(())
    }
}

/// Every shadow technique's name, from the descriptors.
fn shadow_names() -> Vec<String> {
    texmap::shadow::technique::names()
}

/// Renders `city` and `wall` with every shadow technique and runs
/// `eval shadow` on city; returns the HTML table and the report section.
fn shadow_section(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    out: &Path,
    size: (u32, u32),
) -> Result<(String, String)> {
    let params = BuiltinParams::default();
    let mut shots = Shots {
        ctx,
        renderer,
        out,
        size,
    };
    let mut html = String::from("<h2>Shadows</h2><p>Shadow techniques on the first (sun) light; the last column colours pssm's splits.</p><table><tr><th></th>");
    for n in shadow_names() {
        let _ = write!(html, "<th>{n}</th>");
    }
    html.push_str("<th>pssm splits</th></tr>");
    for (kind, surface) in [
        (BuiltinScene::City, SurfaceTechnique::FLAT),
        (BuiltinScene::Wall, SurfaceTechnique::RELIEF),
    ] {
        shots.sun_row(&kind.build(&params), kind, surface, &mut html)?;
    }
    // Point and spot lights: the techniques that take them.
    let city = BuiltinScene::City.build(&params);
    let city_gpu = GpuScene::upload(ctx, shots.renderer, &city)?;
    for light in texmap::scene::builtin::city_punctual_lights() {
        shots.punctual_row(&city, &city_gpu, light, &mut html)?;
    }
    html.push_str("</table>");
    let settings = ShadowEval::default();
    let rows = shadow_eval::evaluate(
        ctx,
        &city,
        city.camera.unwrap(),
        city.lights[0],
        &settings,
        |_| {},
    )?;
    let mut md = String::from("\n## Shadow techniques against ray-traced shadows\n\n`texmap eval shadow` (city: sun at 30°, camera near the ground; with TEXMAP_ASSETS also the truck town, sun at 20°, a view across its houses; 960x540). Every technique has the same texel budget; the reference casts a ray per pixel through a BVH of the scene's triangles. Misclassified: hard visibility (thresholded at 0.5) against the reference, over pixels facing the sun.\n\n");
    let mut table_rows = rows.clone();
    // The other scenes (the truck town) feed the table alone, not the cost
    // chart: one timed frame each.
    let once = ShadowEval {
        repeats: 1,
        ..settings.clone()
    };
    for (scene, view, sun) in super::eval::default_shadow_scenes(&BuiltinParams::default())?
        .into_iter()
        .skip(1)
    {
        let camera =
            crate::args::pick_camera(&scene, view, settings.width as f32 / settings.height as f32);
        let light = super::groups::sun_or(&scene, sun);
        table_rows.extend(shadow_eval::evaluate(
            ctx,
            &scene,
            camera,
            light,
            &once,
            |_| {},
        )?);
    }
    super::eval::warn_vacuous(&table_rows);
    md.push_str(&super::eval::shadow_table(&table_rows));
    let sweep = sun_sweep_md(ctx, &city, &settings, &mut md)?;
    md.push_str(&shadow_pareto_chart(&rows, out, &mut html)?);
    md.push_str(&aliasing_chart(&city, out, &mut html)?);
    md.push_str(&fig22_chart(out, &mut html)?);
    md.push_str(&punctual_md(ctx, &city, &settings)?);
    md.push_str(&cost_md(ctx, &city)?);
    md.push_str(&bleeding_md(ctx, &rows)?);
    md.push_str(&splits_pay_md(&rows, &sweep));
    Ok((html, md))
}

/// Appends the mean over eight sun azimuths to `md`; returns the sweep's rows.
fn sun_sweep_md(
    ctx: &GpuContext,
    city: &Scene,
    settings: &ShadowEval,
    md: &mut String,
) -> Result<Vec<ShadowRow>> {
    let elevation = match city.lights[0] {
        Light::Directional { direction, .. } => {
            shadow_eval::sun_elevation_deg(direction).unwrap_or(30.0)
        }
        _ => 30.0,
    };
    // Scored only: the sweep's table has no timings.
    let sweep_settings = ShadowEval {
        repeats: 0,
        ..settings.clone()
    };
    let sweep = shadow_eval::sun_sweep(
        ctx,
        city,
        city.camera.unwrap(),
        elevation,
        8,
        &sweep_settings,
        |_| {},
    )?;
    let _ = write!(
        md,
        "\nThe same view with the sun at {elevation:.0}° turned to eight azimuths (`texmap eval shadow --scene city --sun-azimuths 8`), each technique's mean; one view's score can hinge on where a single shadow edge near the camera falls on the texel grid, the mean does not.\n\n{}",
        super::eval::mean_table(&sweep)
    );
    Ok(sweep)
}

/// Perspective aliasing of the parameterisations on city: writes
/// `aliasing.svg` and `.png`, shows it in `html` and returns the report's
/// part.
fn aliasing_chart(city: &Scene, out: &Path, html: &mut String) -> Result<String> {
    let aliasing = texmap::eval::aliasing::evaluate(
        city,
        city.camera.unwrap(),
        city.lights[0],
        &texmap::eval::aliasing::AliasingEval::default(),
    )?;
    let series = curves(&aliasing);
    let svg = super::chart::log_log(
        "Shadow-map texels per screen pixel on city (eval aliasing)",
        "view depth (m)",
        "texel width / pixel width",
        &series,
    )?;
    write_chart(out, "aliasing", &svg)?;
    html.push_str("<h2>Perspective aliasing</h2><a href=\"aliasing.svg\"><img src=\"aliasing.png\" width=\"720\"></a>");
    Ok(format!(
        "\n### Perspective aliasing\n\n`texmap eval aliasing --scene city`: a shadow-map texel's width over a screen pixel's at each view depth (the worst over a 65×65 lattice across the image at that depth), the same texel budget for each; 1 is a texel per pixel.\n\n![aliasing](aliasing.png) ([SVG](aliasing.svg))\n\n{}",
        super::eval::aliasing_table(&aliasing)
    ))
}

/// A surface row's technique and preset, as `eval surface --techniques`
/// names it.
fn surface_label(r: &texmap::eval::surface::SurfaceRow) -> String {
    match &r.preset {
        Some(p) => format!("{}@{p}", r.technique),
        None => r.technique.clone(),
    }
}

/// The file stem of a height field's name.
fn stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect::<String>()
        .split('-')
        .filter(|w| !w.is_empty())
        .collect::<Vec<_>>()
        .join("-")
}

/// Quality against cost per height field at 60° (p95 UV error against GPU
/// ms, Pareto front marked) and height reads per pixel against the viewing
/// angle: the charts, their HTML and the report's part.
fn surface_charts(
    rows: &[texmap::eval::surface::SurfaceRow],
    out: &Path,
) -> Result<(String, String)> {
    use super::chart::{self, Point, Series};
    let mut html = String::from("<h2>Surface techniques: quality against cost</h2>");
    let mut md = String::from("\n### Quality against cost\n\nEach point is a technique (and preset) at 60°: its p95 UV error against its GPU time; the ringed points, joined by the dashed line, are the Pareto front (nothing is both faster and more accurate).\n\n");
    let fields: std::collections::BTreeSet<String> =
        rows.iter().map(|r| r.height_field.clone()).collect();
    for field in &fields {
        let mut seen = std::collections::BTreeSet::new();
        let points: Vec<Point> = rows
            .iter()
            .filter(|r| &r.height_field == field && r.angle_deg == 60.0)
            .filter(|r| seen.insert(surface_label(r)))
            .filter_map(|r| {
                Some(Point {
                    label: surface_label(r),
                    x: r.gpu_ms? as f32,
                    y: r.p95_uv_error_texels as f32,
                })
            })
            .collect();
        if points.is_empty() {
            continue;
        }
        let front: Vec<String> = chart::pareto_front(&points)
            .into_iter()
            .map(|i| format!("`{}`", points[i].label))
            .collect();
        let name = format!("pareto-surface-{}", stem(field));
        let svg = chart::pareto(
            &format!("{field} at 60°: p95 UV error against GPU time"),
            "GPU ms per frame",
            "p95 UV error (texels)",
            &points,
            0.01,
        )?;
        write_chart(out, &name, &svg)?;
        let _ = write!(
            html,
            "<a href=\"{name}.svg\"><img src=\"{name}.png\" width=\"720\"></a>"
        );
        let _ = writeln!(
            md,
            "**{field}:** Pareto front {}.\n\n![{name}]({name}.png) ([SVG]({name}.svg))\n",
            front.join(", ")
        );
    }
    // Reads per pixel against the viewing angle, on shapes (else the
    // first field).
    let chosen = fields
        .iter()
        .find(|f| f.as_str() == "shapes")
        .or(fields.iter().next());
    if let Some(field) = chosen {
        let mut series: Vec<Series> = Vec::new();
        for r in rows.iter().filter(|r| &r.height_field == field) {
            let label = surface_label(r);
            let point = [r.angle_deg, r.samples_per_pixel as f32];
            match series.iter_mut().find(|s| s.name == label) {
                Some(s) if !s.points.iter().any(|p| p[0] == point[0]) => s.points.push(point),
                Some(_) => {}
                None => series.push(Series {
                    name: label,
                    points: vec![point],
                    dashed: false,
                }),
            }
        }
        series.retain(|s| s.points.iter().any(|p| p[1] > 0.0));
        let svg = chart::lin_log(
            &format!("{field}: height reads per pixel against the viewing angle"),
            "viewing angle from the normal (°)",
            "height reads per pixel",
            &series,
        )?;
        write_chart(out, "samples-per-pixel", &svg)?;
        html.push_str("<h2>Samples per pixel against the viewing angle</h2><a href=\"samples-per-pixel.svg\"><img src=\"samples-per-pixel.png\" width=\"720\"></a>");
        let _ = writeln!(md, "\n### Samples per pixel against the viewing angle\n\nHeight-map reads per pixel on {field}, counted in the shader, at each measured angle.\n\n![samples](samples-per-pixel.png) ([SVG](samples-per-pixel.svg))\n");
    }
    Ok((html, md))
}

/// Misclassified pixels against GPU time for each shadow technique on city,
/// with the Pareto front: the chart's HTML (into `html`) and report part.
fn shadow_pareto_chart(rows: &[ShadowRow], out: &Path, html: &mut String) -> Result<String> {
    use super::chart::{self, Point};
    let points: Vec<Point> = rows
        .iter()
        .filter_map(|r| {
            Some(Point {
                label: r.technique.clone(),
                x: r.gpu_ms? as f32,
                y: r.misclassified_pct as f32,
            })
        })
        .collect();
    if points.is_empty() {
        return Ok(String::new());
    }
    let front: Vec<String> = chart::pareto_front(&points)
        .into_iter()
        .map(|i| format!("`{}`", points[i].label))
        .collect();
    let svg = chart::pareto(
        "city: misclassified pixels against GPU time",
        "GPU ms per frame (shadow maps and lookup)",
        "misclassified (%)",
        &points,
        0.01,
    )?;
    write_chart(out, "pareto-shadow", &svg)?;
    html.push_str("<h2>Shadow techniques: quality against cost</h2><a href=\"pareto-shadow.svg\"><img src=\"pareto-shadow.png\" width=\"720\"></a>");
    Ok(format!("\n### Quality against cost\n\nEach point is a shadow technique on city at the same texel budget: misclassified pixels against GPU time; the Pareto front is {}.\n\n![pareto-shadow](pareto-shadow.png) ([SVG](pareto-shadow.svg))\n", front.join(", ")))
}

/// Two techniques of one scene over each other, split by a slider (the
/// gallery's own images; no network).
fn compare_html(entries: &[Entry]) -> String {
    let mut files = String::from("{");
    let mut scenes = String::new();
    for s in BuiltinScene::ALL.iter() {
        let of: Vec<String> = entries
            .iter()
            .filter(|e| e.scene == *s)
            .map(|e| format!("\"{}\":\"{}\"", e.technique.name(), e.file))
            .collect();
        if of.is_empty() {
            continue;
        }
        let _ = write!(files, "\"{}\":{{{}}},", s.name(), of.join(","));
        let _ = write!(scenes, "<option>{}</option>", s.name());
    }
    files.push('}');
    let options: String = SurfaceTechnique::ALL
        .iter()
        .map(|t| format!("<option>{}</option>", t.name()))
        .collect();
    let Some(first) = entries.first() else {
        return String::new();
    };
    format!(
        "<h2>Compare</h2><p>Two techniques of one scene, one over the other: drag the slider.</p>\
<p>scene <select id=\"cmp-scene\">{scenes}</select> left <select id=\"cmp-a\">{options}</select> right <select id=\"cmp-b\">{options}</select> <input type=\"range\" id=\"cmp-pos\" min=\"0\" max=\"100\" value=\"50\"></p>\
<div style=\"position:relative;display:inline-block\"><img id=\"cmp-b-img\" src=\"{f}\" style=\"width:512px;display:block\" alt=\"right\">\
<div id=\"cmp-clip\" style=\"position:absolute;left:0;top:0;bottom:0;width:50%;overflow:hidden;border-right:2px solid #fff\"><img id=\"cmp-a-img\" src=\"{f}\" style=\"width:512px;max-width:none;display:block;border:0\" alt=\"left\"></div></div>\
<script>(function(){{var files={files};function $(i){{return document.getElementById(i);}}\
function pick(s,t){{return (files[s]||{{}})[t];}}\
function update(){{var s=$('cmp-scene').value,a=pick(s,$('cmp-a').value),b=pick(s,$('cmp-b').value);if(a)$('cmp-a-img').src=a;if(b)$('cmp-b-img').src=b;$('cmp-clip').style.width=$('cmp-pos').value+'%';}}\
$('cmp-b').selectedIndex=Math.min(1,$('cmp-b').options.length-1);\
['cmp-scene','cmp-a','cmp-b','cmp-pos'].forEach(function(i){{$(i).addEventListener('input',update);}});update();}})();</script>",
        f = first.file
    )
}

/// Each aliasing row's curve as a solid chart line.
fn curves(rows: &[texmap::eval::aliasing::AliasingRow]) -> Vec<super::chart::Series> {
    rows.iter()
        .map(|r| super::chart::Series {
            name: r.technique.clone(),
            points: r.curve.clone(),
            dashed: false,
        })
        .collect()
}

/// `STEM.svg` and its rasterisation `STEM.png` (2 pixels per SVG unit).
fn write_chart(out: &Path, stem: &str, svg: &str) -> Result<()> {
    write_atomic(&out.join(format!("{stem}.svg")), svg.as_bytes())?;
    let png = super::chart::png(svg, 2.0)?;
    write_atomic(&out.join(format!("{stem}.png")), &png)?;
    Ok(())
}

/// The parameterisations under the survey's Fig. 22 setting against their
/// analytic maxima: writes `aliasing-fig22.svg` and `.png`, shows it in
/// `html` and returns the report's part.
fn fig22_chart(out: &Path, html: &mut String) -> Result<String> {
    use texmap::eval::aliasing::{self, AliasingEval, Fig22Bounds, Measure, FIG22_FAR, FIG22_NEAR};
    let settings = AliasingEval {
        measure: Measure::Lloyd,
        ..AliasingEval::default()
    };
    let (scene, camera, light) =
        aliasing::fig22_view(settings.width as f32 / settings.height as f32);
    let rows = aliasing::evaluate(&scene, camera, light, &settings)?;
    let b = Fig22Bounds::new()?;
    let mut series = curves(&rows);
    for (name, v) in [
        ("bound: basic (uniform)", b.uniform),
        ("bound: pssm", b.pssm),
        ("bound: lispsm", b.lispsm),
        ("bound: pssm+lispsm", b.pssm_lispsm),
        ("ideal: logarithmic", b.logarithmic),
    ] {
        series.push(super::chart::Series {
            name: format!("{name} {v:.1}"),
            points: vec![[FIG22_NEAR, v], [FIG22_FAR, v]],
            dashed: true,
        });
    }
    let svg = super::chart::log_log(
        "Fig. 22 setting: (dz/ds) / z against analytic maxima",
        "view depth (near = 1, far = 100)",
        "(dz/ds) / z",
        &series,
    )?;
    write_chart(out, "aliasing-fig22", &svg)?;
    html.push_str("<h2>Perspective aliasing in the survey's Fig. 22 setting</h2><a href=\"aliasing-fig22.svg\"><img src=\"aliasing-fig22.png\" width=\"720\"></a>");
    Ok(format!(
        "\n### The survey's Fig. 22 setting\n\n`texmap eval aliasing --setting fig22` (after Lloyd et al. 2006): near : far = 1 : 100, the light overhead and perpendicular to the view, one map per technique and split, the error as (dz/ds) / z; the flat lines are the analytic maxima and the logarithmic ideal ({:.2}).\n\n![fig22](aliasing-fig22.png) ([SVG](aliasing-fig22.svg))\n\n{}",
        b.logarithmic,
        super::eval::aliasing_table(&rows)
    ))
}

/// `eval shadow` on city under its point and spot lights.
fn punctual_md(ctx: &GpuContext, city: &Scene, settings: &ShadowEval) -> Result<String> {
    let mut md = String::from("\nThe same under a point light (six cube faces sharing the budget) and a spot light above and behind the camera (`--point-light 10,12,5:120`, `--spot-light 10,12,5:0,0,-25:35:120`); pssm needs a directional light.\n\n");
    let mut punctual = Vec::new();
    // One timed frame each: these tables do not feed the cost charts.
    let settings = ShadowEval {
        repeats: 1,
        ..settings.clone()
    };
    for (light_name, light) in texmap::scene::builtin::city_punctual_lights() {
        let mut r =
            shadow_eval::evaluate(ctx, city, city.camera.unwrap(), light, &settings, |_| {})?;
        for row in &mut r {
            row.scene = format!("city, {light_name} light");
        }
        punctual.extend(r);
    }
    md.push_str(&super::eval::shadow_table(&punctual));
    Ok(md)
}

/// Cost of pcf 7x7 and vsm at 1920x1080, side by side in one run; empty
/// without timestamp queries.
fn cost_md(ctx: &GpuContext, city: &Scene) -> Result<String> {
    let pcf7 = ShadowTechnique {
        filter: texmap::shadow::ShadowFilter::new(&texmap::shadow::filters::pcf::PCF)
            .with(&texmap::shadow::filters::pcf::KERNEL, 7u32),
        splits: None,
        ..ShadowTechnique::BASIC
    };
    let timing = ShadowEval {
        width: 1920,
        height: 1080,
        techniques: vec![
            pcf7,
            ShadowTechnique::parse("vsm")?.expect("vsm casts shadows"),
        ],
        ..Default::default()
    };
    let rounds = 7;
    let cost = shadow_eval::compare_cost(
        ctx,
        city,
        city.camera.unwrap(),
        city.lights[0],
        &timing,
        rounds,
    )?;
    let Some([pcf, vsm]) = cost.as_deref() else {
        return Ok(String::new());
    };
    let ratio = vsm.ratio_to_first;
    let verdict = if ratio < 1.0 {
        format!("vsm is {:.0}% cheaper", 100.0 * (1.0 - ratio))
    } else {
        format!("vsm is {:.0}% more expensive", 100.0 * (ratio - 1.0))
    };
    let shadow = |r: &shadow_eval::CostRow| {
        r.shadow_ms
            .map(|ms| format!(" ({ms:.1} ms of it shadow maps)"))
            .unwrap_or_default()
    };
    Ok(format!(
        "\n**Cost at 1920x1080** (whole frames from timestamp queries, {rounds} rounds alternating the two, medians): `{}` {:.1} ms{}, `{}` {:.1} ms{}; per-round ratio {ratio:.2}, {verdict}.\n",
        pcf.technique, pcf.gpu_ms, shadow(pcf), vsm.technique, vsm.gpu_ms, shadow(vsm)
    ))
}

/// Light bleeding of vsm and evsm on the stacked plates, and on city (`rows`).
fn bleeding_md(ctx: &GpuContext, rows: &[ShadowRow]) -> Result<String> {
    let plates = texmap::scene::builtin::stacked_plates();
    let bleed = ShadowEval {
        width: 640,
        height: 360,
        techniques: vec![
            ShadowTechnique::parse("vsm")?.expect("vsm casts shadows"),
            ShadowTechnique::parse("evsm")?.expect("evsm casts shadows"),
        ],
        repeats: 0,
        ..Default::default()
    };
    let bleeding = shadow_eval::evaluate(
        ctx,
        &plates,
        plates.camera.unwrap(),
        plates.lights[0],
        &bleed,
        |_| {},
    )?;
    let [vsm, evsm] = bleeding.as_slice() else {
        return Ok(String::new());
    };
    let on_city = match (
        rows.iter().find(|r| r.technique.starts_with("vsm")),
        rows.iter().find(|r| r.technique.starts_with("evsm")),
    ) {
        (Some(v), Some(e)) => format!(
            "{:.2}% and {:.2}%",
            v.umbra_bleeding_pct, e.umbra_bleeding_pct
        ),
        _ => "-".into(),
    };
    Ok(format!(
        "\n**Light bleeding where occluders overlap** (`scene::builtin::stacked_plates`: a high plate over half of a low plate near the ground): umbra bleeding {:.2}% with vsm, {:.2}% with evsm. On city: {on_city}.\n",
        vsm.umbra_bleeding_pct, evsm.umbra_bleeding_pct,
    ))
}

/// pssm against basic in the scene's view and over the sun sweep.
fn splits_pay_md(rows: &[ShadowRow], sweep: &[ShadowRow]) -> String {
    let (Some(basic), Some(pssm)) = (
        rows.iter().find(|r| r.technique == "basic"),
        rows.iter().find(|r| r.technique == "pssm"),
    ) else {
        return String::new();
    };
    let mean = |t: &str| shadow_eval::mean_misclassified(sweep, t).unwrap_or(f64::NAN);
    format!(
        "\n**Splits pay:** pssm misclassifies {:.2}% against basic's {:.2}% with the same budget ({:.3}x), and {:.2}% against {:.2}% on average over eight sun azimuths ({:.3}x); the target is at most 1/3.\n",
        pssm.misclassified_pct,
        basic.misclassified_pct,
        pssm.misclassified_pct / basic.misclassified_pct.max(1e-9),
        mean("pssm"),
        mean("basic"),
        mean("pssm") / mean("basic").max(1e-9)
    )
}
