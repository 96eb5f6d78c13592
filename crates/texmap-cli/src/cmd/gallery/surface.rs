//! The gallery's surface section: `eval surface` on the built-in fields
//! (and the rock map with TEXMAP_ASSETS), and its report.

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write as _;

/// `eval surface` at 60° and 85° on the built-in height fields, plus the rock
/// depth map when TEXMAP_ASSETS is set.
pub(super) fn surface_eval(
    ctx: &texmap::gpu::GpuContext,
    renderer: &mut texmap::render::Renderer,
) -> Result<Vec<texmap::eval::surface::SurfaceRow>> {
    use texmap::eval::surface::{builtin_sources, evaluate_with, HeightSource, SurfaceEval};
    let mut sources = builtin_sources();
    if let Some(dir) = std::env::var_os("TEXMAP_ASSETS") {
        let path = std::path::Path::new(&dir).join("godot-materials/texture_rock_depth.png");
        if path.exists() {
            let height =
                texmap::image_io::load_height_map(&path, texmap::scene::HeightConvention::Depth)?;
            sources.push(HeightSource::new(
                "rock (Godot)",
                std::sync::Arc::new(height),
                0.08,
            ));
        }
    }
    let settings = SurfaceEval {
        angles: vec![60.0, 85.0],
        bake_cache: texmap::surface::at_load::cache_dir(),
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
        rows.extend(evaluate_with(ctx, renderer, s, &settings, |m| {
            bar.set_message(m.to_string());
            bar.inc(1);
        })?);
    }
    bar.finish_and_clear();
    Ok(rows)
}

/// `eval surface`'s silhouette rows on `sphere` and `torus`, every default
/// candidate.
pub(super) fn silhouettes(
    ctx: &texmap::gpu::GpuContext,
) -> Result<Vec<texmap::eval::silhouette::SilhouetteRow>> {
    let bar = ProgressBar::new(0);
    let rows = crate::cmd::eval::silhouette_rows(
        ctx,
        &texmap::eval::surface::Candidate::defaults(),
        &bar,
    )?;
    bar.finish_and_clear();
    Ok(rows)
}

/// The report's surface part: the `eval surface` table and picks, the
/// charts (written to `out`) and the silhouettes.
pub(super) fn surface_md(
    rows: &[texmap::eval::surface::SurfaceRow],
    silhouettes: &[texmap::eval::silhouette::SilhouetteRow],
    out: &std::path::Path,
) -> Result<String> {
    let mut md = surface_report(rows);
    md.push_str(&super::charts::surface_charts(rows, out)?);
    md.push_str("\n## Curved silhouettes against the displaced object\n\n`texmap eval surface` (with the built-in fields): covered pixels of `sphere` and `torus` against the object tessellated 8× finer and really displaced, seen from three elevations; `relief-curved` discards the rays that leave the relief.\n\n");
    md.push_str(&crate::cmd::eval::silhouette_table(silhouettes));
    Ok(md)
}

pub(super) fn surface_report(rows: &[texmap::eval::surface::SurfaceRow]) -> String {
    let mut r = String::from("\n## Surface techniques against true displaced geometry\n\n`texmap eval surface --angles 60,85` (plus `--height …/texture_rock_depth.png --depth-map` with TEXMAP_ASSETS). UV errors are in texels of the height map between the technique's final UV and the UV of the real displaced grid seen at the same pixel; shadow agreement compares self-shadowing (thresholded at 0.5) with an exact CPU ray cast through the height field; samples are height reads per pixel counted in the shader; the last column is the largest UV offset in units of the height scale.\n\n");
    r.push_str(&crate::cmd::eval::surface_table(rows));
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

/// The ids of the silhouette rows with the highest IoU per scene and
/// camera elevation: the rows the collapsed table shows.
pub(super) fn best_silhouettes(rows: &[texmap::eval::silhouette::SilhouetteRow]) -> Vec<String> {
    use crate::cmd::eval::{silhouette_cells, SILHOUETTE_HEAD};
    let mut best: Vec<&texmap::eval::silhouette::SilhouetteRow> = Vec::new();
    for r in rows {
        match best
            .iter_mut()
            .find(|b| b.scene == r.scene && b.elevation_deg == r.elevation_deg)
        {
            Some(b) if r.silhouette_iou > b.silhouette_iou => *b = r,
            Some(_) => {}
            None => best.push(r),
        }
    }
    best.into_iter()
        .map(|r| crate::cmd::markdown::row_id(&SILHOUETTE_HEAD, &silhouette_cells(r)))
        .collect()
}
