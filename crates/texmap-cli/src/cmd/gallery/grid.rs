//! The gallery's renders: every surface technique on every built-in scene,
//! the grid and compare slider that show them, and the report's part on
//! them (the techniques, bump against normal mapping, render times).

use super::shots::render_settings;
use crate::cmd::chart::escape;
use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write as _;
use std::path::Path;
use texmap::gpu::GpuContext;
use texmap::render::{GpuScene, Renderer};
use texmap::scene::{BuiltinParams, BuiltinScene};
use texmap::shadow::{ShadowSettings, ShadowTechnique};
use texmap::surface::SurfaceTechnique;

/// One render of the grid.
pub(super) struct Entry {
    pub(super) scene: BuiltinScene,
    pub(super) technique: SurfaceTechnique,
    pub(super) file: String,
    /// GPU time from timestamp queries, where the adapter has them.
    pub(super) ms: Option<f64>,
}

/// Every render, and per scene FLIP(bump, normal) and FLIP(bump, flat).
pub(super) struct Renders {
    pub(super) entries: Vec<Entry>,
    pub(super) agreement: Vec<(BuiltinScene, f32, f32)>,
}

/// Renders every surface technique on every built-in scene into `out_dir`,
/// with a progress bar.
pub(super) fn render_all(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    out_dir: &Path,
    size: (u32, u32),
) -> Result<Renders> {
    let total = (BuiltinScene::ALL.len() * SurfaceTechnique::ALL.len()) as u64;
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{msg:32} [{bar:30}] {pos}/{len} {elapsed}")
            .unwrap()
            .progress_chars("=> "),
    );
    let mut renders = Renders {
        entries: Vec::new(),
        agreement: Vec::new(),
    };
    // Scenes are built and baked (on the CPU) one ahead of their renders
    // (mostly the GPU's), so that the two overlap.
    std::thread::scope(|threads| -> Result<()> {
        let (send, scenes) = std::sync::mpsc::sync_channel(1);
        threads.spawn(move || {
            for &kind in BuiltinScene::ALL.iter() {
                if send.send(baked_scene(kind)).is_err() {
                    return;
                }
            }
        });
        for &kind in BuiltinScene::ALL.iter() {
            let scene = scenes.recv()??;
            render_scene_images(
                ctx,
                renderer,
                (kind, &scene),
                out_dir,
                size,
                &bar,
                &mut renders,
            )?;
        }
        Ok(())
    })?;
    bar.finish_and_clear();
    Ok(renders)
}

/// `kind` built, with the maps of every surface technique baked.
fn baked_scene(kind: BuiltinScene) -> Result<texmap::scene::Scene> {
    let mut scene = kind.build(&BuiltinParams::default());
    for &technique in SurfaceTechnique::ALL {
        crate::cmd::bake::bake_quietly(&mut scene, technique)?;
    }
    Ok(scene)
}

/// [`render_scene`], then the scene's bump-against-normal agreement.
fn render_scene_images(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    (kind, scene): (BuiltinScene, &texmap::scene::Scene),
    out_dir: &Path,
    size: (u32, u32),
    bar: &ProgressBar,
    renders: &mut Renders,
) -> Result<()> {
    let images = render_scene(ctx, renderer, (kind, scene), out_dir, size, bar, renders)?;
    let find = |t: SurfaceTechnique| images.iter().find(|(x, _)| *x == t).map(|(_, i)| i);
    if let (Some(b), Some(n), Some(f)) = (
        find(SurfaceTechnique::BUMP),
        find(SurfaceTechnique::NORMAL),
        find(SurfaceTechnique::FLAT),
    ) {
        let bn = texmap::reference::flip(b, n)?.mean;
        let bf = texmap::reference::flip(b, f)?.mean;
        renders.agreement.push((kind, bn, bf));
    }
    Ok(())
}

/// One scene with every surface technique: saves each image, adds its
/// entry to `renders` and returns the images.
fn render_scene(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    (kind, scene): (BuiltinScene, &texmap::scene::Scene),
    out_dir: &Path,
    (w, h): (u32, u32),
    bar: &ProgressBar,
    renders: &mut Renders,
) -> Result<Vec<(SurfaceTechnique, texmap::scene::RgbaImage)>> {
    let gpu_scene = GpuScene::upload(ctx, renderer, scene)?;
    let camera = scene.opening_camera(w as f32 / h as f32);
    let mut images = Vec::new();
    for &technique in SurfaceTechnique::ALL {
        bar.set_message(format!("{} / {}", kind.name(), technique.name()));
        let mut s = render_settings(scene, (w, h), technique, camera);
        s.timing = true;
        if kind.needs_shadows_to_be_seen() {
            s.shadow = ShadowTechnique::parse("pcf")?.map(ShadowSettings::new);
        }
        let frame = renderer.render(ctx, &gpu_scene, &s)?;
        let file = format!("{}-{}.png", kind.name(), technique.name());
        crate::args::save_png(&out_dir.join(&file), &frame.color)?;
        renders.entries.push(Entry {
            scene: kind,
            technique,
            file,
            ms: frame.gpu_ms,
        });
        images.push((technique, frame.color));
        bar.inc(1);
    }
    Ok(images)
}

/// Scenes by surface techniques, one render each, in a scroller of its own
/// with the header row and the scene column kept in view.
pub(super) fn grid_html(entries: &[Entry]) -> String {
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
pub(super) fn more_md(entries: &[Entry], agreement: &[(BuiltinScene, f32, f32)]) -> String {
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
pub(super) fn compare_html(entries: &[Entry]) -> String {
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
