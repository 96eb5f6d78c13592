//! `texmap gallery`: every technique on every built-in scene, with an HTML
//! index to look at, findings first, and a Markdown report of the same
//! measured figures.

mod charts;
mod findings;
mod page;
mod shadows;
mod shots;
mod soft;
mod surface;

use super::chart::escape;
use super::GpuArgs;
use anyhow::{Context, Result};
use charts::surface_charts;
use findings::Findings;
use indicatif::{ProgressBar, ProgressStyle};
use page::Section;
use shadows::shadow_section;
use shots::render_settings;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;
use surface::{surface_eval, surface_report};
use texmap::image_io::write_atomic;
use texmap::render::{GpuScene, Renderer};
use texmap::scene::{BuiltinParams, BuiltinScene};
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
            if scene_kind.needs_shadows_to_be_seen() {
                s.shadow = ShadowTechnique::parse("pcf")?.map(ShadowSettings::new);
            }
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
    let mut surface_md = surface_report(&surface_rows);
    surface_md.push_str(&surface_charts(&surface_rows, &a.out)?);
    surface_md.push_str("\n## Curved silhouettes against the displaced object\n\n`texmap eval surface` (with the built-in fields): covered pixels of `sphere` and `torus` against the object tessellated 8× finer and really displaced, seen from three elevations; `relief-curved` discards the rays that leave the relief.\n\n");
    surface_md.push_str(&super::eval::silhouette_table(&silhouettes));
    let shadows = shadow_section(&ctx, &mut renderer, &a.out, (w, h))?;
    stage("shadows");
    let (soft_html, soft_md, soft_rows) = soft::soft_section(&ctx, &a.out, (w, h))?;
    stage("soft shadows");
    let exists = |file: String| a.out.join(&file).is_file().then_some(file);
    let findings = Findings {
        surface: findings::surface(&surface_rows, |r| {
            exists(format!("{}-{}.png", r.height_field, r.technique)).or_else(|| {
                exists(format!(
                    "pareto-surface-{}.png",
                    charts::stem(&r.height_field)
                ))
            })
        }),
        shadow: findings::shadow(&shadows.rows, |r| {
            let name = shadow_file_name(&r.technique);
            match r
                .scene
                .strip_prefix("city, ")
                .and_then(|l| l.strip_suffix(" light"))
            {
                Some(light) => exists(format!("shadow-city-{light}-{name}.png")),
                None => exists(format!("shadow-{}-{name}.png", r.scene)),
            }
        }),
        soft: findings::soft(&soft_rows, |r| exists(soft::error_map(r))),
    };
    let more_md = more_md(&entries, &agreement);
    let mut report = format!(
        "# texmap gallery report\n\nAdapter: {}. Images {w}x{h}, 4x MSAA.\n\n",
        ctx.summary
    );
    for part in [&findings.md(), &surface_md, &shadows.md, &soft_md, &more_md] {
        report.push_str(part);
        report.push('\n');
    }
    write_atomic(&a.out.join("report.md"), report.as_bytes())?;
    // The index carries the same figures, tables in HTML, findings first.
    let mut cited = findings.cited();
    cited.extend(surface::best_silhouettes(&silhouettes));
    let html = |md: &str| super::markdown::to_html(md, &cited);
    let sections = [
        Section {
            id: "findings",
            nav: "Findings",
            title: findings::TITLE,
            html: findings.html(),
        },
        Section {
            id: "surface",
            nav: "Surface detail",
            title: "Surface detail",
            html: format!(
                "{}{}{}",
                grid_html(&entries),
                compare_html(&entries),
                html(&surface_md)
            ),
        },
        Section {
            id: "shadows",
            nav: "Hard shadows",
            title: "Hard shadows",
            html: format!("{}{}", shadows.html, html(&shadows.md)),
        },
        Section {
            id: "soft",
            nav: "Soft shadows",
            title: "Soft shadows",
            html: format!("{soft_html}{}", html(&soft_md)),
        },
        Section {
            id: "more",
            nav: "Techniques and render times",
            title: "Techniques and render times",
            html: html(&more_md),
        },
    ];
    let closing = format!(
        "Images {w}x{h}, 4x MSAA. report.md beside this page holds the same figures as text."
    );
    let page = page::page(&ctx.summary.to_string(), &sections, &closing);
    write_atomic(&a.out.join("index.html"), page.as_bytes())?;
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

/// A shadow row's technique as its image files name it (`pssm+pcf 5x5`:
/// `pssm-pcf`).
fn shadow_file_name(label: &str) -> String {
    label.split(' ').next().unwrap_or(label).replace('+', "-")
}

/// Scenes by surface techniques, one render each, in a scroller of its own
/// with the header row and the scene column kept in view.
fn grid_html(entries: &[Entry]) -> String {
    let mut h = String::from("<p>Rows are scenes, columns are surface techniques; click an image for full size.</p><div class=\"grid\"><table><thead><tr><th></th>");
    for t in SurfaceTechnique::ALL {
        let _ = write!(
            h,
            "<th>{}<br><small>{}</small></th>",
            t.name(),
            escape(t.description())
        );
    }
    h.push_str("</tr></thead><tbody>");
    for s in BuiltinScene::ALL.iter() {
        let shadows = if s.needs_shadows_to_be_seen() {
            " (shown with pcf shadows)"
        } else {
            ""
        };
        let _ = write!(
            h,
            "<tr><th>{}<br><small>{}{shadows}</small></th>",
            s.name(),
            escape(s.description())
        );
        for t in SurfaceTechnique::ALL {
            match entries.iter().find(|e| e.scene == *s && e.technique == *t) {
                Some(e) => {
                    let _ = write!(
                        h,
                        "<td><a href=\"{0}\"><img src=\"{0}\" alt=\"{1} {2}\"></a></td>",
                        e.file,
                        s.name(),
                        t.name()
                    );
                }
                None => h.push_str("<td></td>"),
            }
        }
        h.push_str("</tr>");
    }
    h.push_str("</tbody></table></div>\n");
    h
}

/// The report's closing part: the techniques, bump against normal mapping,
/// and each render's GPU time.
fn more_md(entries: &[Entry], agreement: &[(BuiltinScene, f32, f32)]) -> String {
    let mut r = String::new();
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
        "<h3 id=\"compare\">Compare</h3><p>Two techniques of one scene, one over the other: drag the slider.</p>\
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
