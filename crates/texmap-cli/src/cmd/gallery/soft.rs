//! The gallery's soft-shadow section: the area-light reference and each
//! shadow technique's visibility error on `poles` and `city`
//! (`eval shadow --soft`), and its table.

use anyhow::Result;
use std::fmt::Write as _;
use std::path::Path;
use texmap::eval::shadow::{self as shadow_eval, ShadowEval, ShadowRow};
use texmap::gpu::GpuContext;
use texmap::scene::{BuiltinParams, BuiltinScene};

/// The techniques shown: a hard map, one uniform filter of each kind, and
/// pcf with splits.
const TECHNIQUES: &[&str] = &[
    "basic",
    "pcf",
    "pcss",
    "vsm",
    "msm",
    "pssm+pcf",
    "pssm+pcss",
];

/// Shadow rays a pixel of the reference.
const SAMPLES: u32 = texmap::reference::area_light::DEFAULT_SAMPLES;

/// Scores [`TECHNIQUES`] on `poles` (its own 1.5° sun) and `city` (its sun
/// given [`texmap::reference::area_light::DEFAULT_SUN_DEG`]) against the area-light reference; writes the
/// reference and an error map per technique under `out/soft/`, and returns
/// the image table, the report section and the rows.
pub(super) fn soft_section(
    ctx: &GpuContext,
    renderer: &mut texmap::render::Renderer,
    out: &Path,
    (width, height): (u32, u32),
) -> Result<(String, String, Vec<ShadowRow>)> {
    let dir = out.join("soft");
    std::fs::create_dir_all(&dir)?;
    let techniques = TECHNIQUES
        .iter()
        .map(|n| texmap::shadow::ShadowTechnique::parse(n)?.ok_or_else(|| anyhow::anyhow!("{n}")))
        .collect::<Result<Vec<_>>>()?;
    let settings = ShadowEval {
        width,
        height,
        techniques,
        // One timed frame each, for the findings' cheapest pick.
        repeats: 1,
        error_maps: Some(dir.clone()),
        soft_samples: Some(SAMPLES),
        ..ShadowEval::default()
    };
    let params = BuiltinParams::default();
    let mut html = String::from(
        "<p>The area-light reference (64 shadow rays a pixel over a 1.5° sun) and each technique's error map: red is the reference's visibility, green the technique's; yellow and black agree.</p><div class=\"grid\"><table><thead><tr><th></th><th>reference</th>",
    );
    for n in TECHNIQUES {
        let _ = write!(html, "<th>{n}</th>");
    }
    html.push_str("</tr></thead><tbody>");
    let mut rows: Vec<ShadowRow> = Vec::new();
    let bar = super::progress::spinner("soft shadows");
    for kind in [BuiltinScene::Poles, BuiltinScene::City] {
        let scene = kind.build(&params);
        let camera = scene.camera.expect("built-in scenes have cameras");
        let sun = texmap::reference::area_light::sized_for_soft(scene.lights[0])?;
        // `evaluate` writes the reference beside the error maps.
        let reference = format!("{}-reference.png", scene.name);
        let steps = super::progress::steps(&bar, &scene.name);
        let found =
            shadow_eval::evaluate_with(ctx, renderer, &scene, camera, sun, &settings, steps)?;
        let _ = write!(
            html,
            "<tr><th>{}</th><td><a href=\"soft/{reference}\"><img src=\"soft/{reference}\" alt=\"reference\"></a></td>",
            scene.name
        );
        for r in &found {
            let file = error_map(r);
            let _ = write!(
                html,
                "<td><a href=\"{file}\"><img src=\"{file}\" alt=\"{}\"></a></td>",
                r.technique
            );
        }
        html.push_str("</tr>");
        rows.extend(found);
    }
    html.push_str("</tbody></table></div>");
    bar.finish_and_clear();
    let md = format!(
        "\n## Soft shadows against an area light\n\n`texmap eval shadow --soft` on `poles` and `city` ({width}x{height}): the reference sends {SAMPLES} shadow rays a pixel over a 1.5° sun. Visibility MAE over the scored pixels; penumbra MAE where the reference lies strictly between 0.05 and 0.95; on `poles`, the correlation of each post's penumbra width with its height (the reference reads 1).\n\n{}",
        super::super::eval::soft_table(&rows)
    );
    Ok((html, md, rows))
}

/// The gallery's path of a soft row's error map.
pub(super) fn error_map(r: &ShadowRow) -> String {
    format!(
        "soft/{}-{}.png",
        r.scene,
        r.technique.replace([' ', '+'], "-")
    )
}
