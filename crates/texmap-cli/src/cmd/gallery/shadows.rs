//! The gallery's shadow section: every shadow technique on city and wall,
//! `eval shadow` against ray-traced shadows, and its report tables.

use super::charts::{aliasing_chart, fig22_chart, shadow_pareto_chart};
use super::progress::{spinner, steps};
use super::shots::{shadow_names, Shots};
use anyhow::Result;
use indicatif::ProgressBar;
use std::fmt::Write as _;
use std::path::Path;
use texmap::eval::shadow::{self as shadow_eval, ShadowEval, ShadowRow};
use texmap::gpu::GpuContext;
use texmap::render::{GpuScene, Renderer};
use texmap::scene::{BuiltinParams, BuiltinScene, Light, Scene};
use texmap::shadow::ShadowTechnique;
use texmap::surface::SurfaceTechnique;

/// What the shadow section shows and measured.
pub(super) struct ShadowSection {
    /// The image table.
    pub(super) html: String,
    /// The report's part: tables, charts and figures.
    pub(super) md: String,
    /// The scored rows of each scene and light (not the sweep's): the
    /// findings' source.
    pub(super) rows: Vec<ShadowRow>,
}

/// Renders `city` and `wall` with every shadow technique and runs
/// `eval shadow` on city, the truck town (with TEXMAP_ASSETS) and city's
/// point and spot lights.
pub(super) fn shadow_section(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    out: &Path,
    size: (u32, u32),
) -> Result<ShadowSection> {
    let params = BuiltinParams::default();
    let bar = spinner("shadows");
    let mut shots = Shots {
        ctx,
        renderer,
        out,
        size,
        bar: &bar,
    };
    let mut html = String::from("<p>Every shadow technique under each scene's sun, then city under a point and a spot light; the last column colours pssm's splits. Click an image for full size.</p><div class=\"grid\"><table><thead><tr><th></th>");
    for n in shadow_names() {
        let _ = write!(html, "<th>{n}</th>");
    }
    html.push_str("<th>pssm splits</th></tr></thead><tbody>");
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
    html.push_str("</tbody></table></div>");
    let settings = ShadowEval::default();
    // One renderer for every evaluation: pipelines are built once.
    let renderer = &mut *shots.renderer;
    let rows = shadow_eval::evaluate_with(
        ctx,
        renderer,
        &city,
        city.camera.unwrap(),
        city.lights[0],
        &settings,
        steps(&bar, "city"),
    )?;
    let mut md = String::from("\n## Shadow techniques against ray-traced shadows\n\n`texmap eval shadow` (city: sun at 30°, camera near the ground; with TEXMAP_ASSETS also the truck town, from its framing view under the sun eval shadow picks for it; 960x540). Every technique has the same texel budget; the reference casts a ray per pixel through a BVH of the scene's triangles. Misclassified: hard visibility (thresholded at 0.5) against the reference, over pixels facing the sun.\n\n");
    let mut table_rows = rows.clone();
    // The other scenes (the truck town) feed the table alone, not the cost
    // chart: one timed frame each.
    let once = ShadowEval {
        repeats: 1,
        ..settings.clone()
    };
    for scene in crate::cmd::eval::default_shadow_scenes(&BuiltinParams::default())?
        .into_iter()
        .skip(1)
    {
        let camera = scene.opening_camera(settings.width as f32 / settings.height as f32);
        let light = crate::cmd::eval::own_or_picked_sun(&scene, &camera);
        table_rows.extend(shadow_eval::evaluate_with(
            ctx,
            renderer,
            &scene,
            camera,
            light,
            &once,
            steps(&bar, &scene.name),
        )?);
    }
    crate::cmd::eval::warn_vacuous(&table_rows);
    md.push_str(&crate::cmd::eval::shadow_table(&table_rows));
    let sweep = sun_sweep_md(ctx, renderer, &city, &settings, &mut md, &bar)?;
    md.push_str(&shadow_pareto_chart(&rows, out)?);
    md.push_str(&aliasing_chart(&city, out)?);
    md.push_str(&fig22_chart(out)?);
    let punctual = punctual_rows(ctx, renderer, &city, &settings, &bar)?;
    md.push_str(&punctual_md(&punctual));
    bar.set_message("cost of pcf 7x7 and vsm at 1920x1080");
    md.push_str(&cost_md(ctx, &city)?);
    md.push_str(&bleeding_md(ctx, renderer, &rows, &bar)?);
    bar.finish_and_clear();
    md.push_str(&splits_pay_md(&rows, &sweep));
    table_rows.extend(punctual);
    Ok(ShadowSection {
        html,
        md,
        rows: table_rows,
    })
}

/// Appends the mean over eight sun azimuths to `md`; returns the sweep's rows.
pub(super) fn sun_sweep_md(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    city: &Scene,
    settings: &ShadowEval,
    md: &mut String,
    bar: &ProgressBar,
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
    let sweep = shadow_eval::sun_sweep_with(
        ctx,
        renderer,
        city,
        city.camera.unwrap(),
        (elevation, 8),
        &sweep_settings,
        steps(bar, "city"),
    )?;
    let _ = write!(
        md,
        "\nThe same view with the sun at {elevation:.0}° turned to eight azimuths (`texmap eval shadow --scene city --sun-azimuths 8`), each technique's mean; one view's score can hinge on where a single shadow edge near the camera falls on the texel grid, the mean does not.\n\n{}",
        crate::cmd::eval::mean_table(&sweep)
    );
    Ok(sweep)
}

/// `eval shadow` on city under its point and spot lights, the rows' scenes
/// named for the light.
pub(super) fn punctual_rows(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    city: &Scene,
    settings: &ShadowEval,
    bar: &ProgressBar,
) -> Result<Vec<ShadowRow>> {
    let mut punctual = Vec::new();
    // One timed frame each: these tables do not feed the cost charts.
    let settings = ShadowEval {
        repeats: 1,
        ..settings.clone()
    };
    for (light_name, light) in texmap::scene::builtin::city_punctual_lights() {
        let camera = city.camera.unwrap();
        let part = format!("city, {light_name} light");
        let mut r = shadow_eval::evaluate_with(
            ctx,
            renderer,
            city,
            camera,
            light,
            &settings,
            steps(bar, &part),
        )?;
        for row in &mut r {
            row.scene = part.clone();
        }
        punctual.extend(r);
    }
    Ok(punctual)
}

/// The report's part for [`punctual_rows`].
pub(super) fn punctual_md(punctual: &[ShadowRow]) -> String {
    format!("\nThe same under a point light (six cube faces sharing the budget) and a spot light above and behind the camera (`--point-light 10,12,5:120`, `--spot-light 10,12,5:0,0,-25:35:120`); pssm needs a directional light.\n\n{}", crate::cmd::eval::shadow_table(punctual))
}

/// Cost of pcf 7x7 and vsm at 1920x1080, side by side in one run; empty
/// without timestamp queries.
pub(super) fn cost_md(ctx: &GpuContext, city: &Scene) -> Result<String> {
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
pub(super) fn bleeding_md(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    rows: &[ShadowRow],
    bar: &ProgressBar,
) -> Result<String> {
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
    let bleeding = shadow_eval::evaluate_with(
        ctx,
        renderer,
        &plates,
        plates.camera.unwrap(),
        plates.lights[0],
        &bleed,
        steps(bar, "stacked plates"),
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
pub(super) fn splits_pay_md(rows: &[ShadowRow], sweep: &[ShadowRow]) -> String {
    let (Some(basic), Some(pssm)) = (
        rows.iter().find(|r| r.technique == "basic"),
        rows.iter().find(|r| r.technique == "pssm"),
    ) else {
        return String::new();
    };
    let mean = |t: &str| shadow_eval::mean_misclassified(sweep, t).unwrap_or(f64::NAN);
    format!(
        "\n**pssm against basic:** pssm misclassifies {:.2}% against basic's {:.2}% with the same budget ({:.3}x), and {:.2}% against {:.2}% on average over eight sun azimuths ({:.3}x).\n",
        pssm.misclassified_pct,
        basic.misclassified_pct,
        pssm.misclassified_pct / basic.misclassified_pct.max(1e-9),
        mean("pssm"),
        mean("basic"),
        mean("pssm") / mean("basic").max(1e-9)
    )
}
