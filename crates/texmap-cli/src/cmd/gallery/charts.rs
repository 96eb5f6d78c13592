//! The gallery's charts: surface and shadow Pareto fronts, height reads
//! per pixel and shadow aliasing by view depth, as SVG and PNG.

use anyhow::Result;
use std::fmt::Write as _;
use std::path::Path;
use texmap::eval::shadow::ShadowRow;
use texmap::image_io::write_atomic;
use texmap::scene::Scene;

/// `STEM.svg` and its rasterisation `STEM.png` (2 pixels per SVG unit).
pub(super) fn write_chart(out: &Path, stem: &str, svg: &str) -> Result<()> {
    write_atomic(&out.join(format!("{stem}.svg")), svg.as_bytes())?;
    let png = crate::cmd::chart::png(svg, 2.0)?;
    write_atomic(&out.join(format!("{stem}.png")), &png)?;
    Ok(())
}

/// The file of a height field's quality-against-cost chart (PNG).
pub(super) fn pareto_surface_file(field: &str) -> String {
    format!("{}.png", pareto_surface_stem(field))
}

fn pareto_surface_stem(field: &str) -> String {
    format!("pareto-surface-{}", crate::cmd::markdown::slug(field))
}

/// A surface row's technique and preset, as `eval surface --techniques`
/// names it.
pub(super) fn surface_label(r: &texmap::eval::surface::SurfaceRow) -> String {
    match &r.preset {
        Some(p) => format!("{}@{p}", r.technique),
        None => r.technique.clone(),
    }
}

/// Perspective aliasing of the parameterisations on city: writes
/// `aliasing.svg` and `.png` and returns the report's part.
pub(super) fn aliasing_chart(city: &Scene, out: &Path) -> Result<String> {
    let aliasing = texmap::eval::aliasing::evaluate(
        city,
        city.camera.unwrap(),
        city.lights[0],
        &texmap::eval::aliasing::AliasingEval::default(),
    )?;
    let series = curves(&aliasing);
    let svg = crate::cmd::chart::log_log(
        "Shadow-map texels per screen pixel on city (eval aliasing)",
        "view depth (m)",
        "texel width / pixel width",
        &series,
    )?;
    write_chart(out, "aliasing", &svg)?;
    Ok(format!(
        "\n### Perspective aliasing\n\n`texmap eval aliasing --scene city`: a shadow-map texel's width over a screen pixel's at each view depth (the worst over a 65×65 lattice across the image at that depth), the same texel budget for each; 1 is a texel per pixel.\n\n![Lower and flatter is better: a curve under 1 has a texel or more per pixel at that depth, and a flat one spends its texels evenly from near to far.](aliasing.png) ([SVG](aliasing.svg))\n\n{}",
        crate::cmd::eval::aliasing_table(&aliasing)
    ))
}

/// Each aliasing row's curve as a solid chart line.
pub(super) fn curves(
    rows: &[texmap::eval::aliasing::AliasingRow],
) -> Vec<crate::cmd::chart::Series> {
    rows.iter()
        .map(|r| crate::cmd::chart::Series {
            name: r.technique.clone(),
            points: r.curve.clone(),
            dashed: false,
        })
        .collect()
}

/// The parameterisations under the survey's Fig. 22 setting against their
/// analytic maxima: writes `aliasing-fig22.svg` and `.png` and returns the
/// report's part.
pub(super) fn fig22_chart(out: &Path) -> Result<String> {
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
        series.push(crate::cmd::chart::Series {
            name: format!("{name} {v:.1}"),
            points: vec![[FIG22_NEAR, v], [FIG22_FAR, v]],
            dashed: true,
        });
    }
    let svg = crate::cmd::chart::log_log(
        "Fig. 22 setting: (dz/ds) / z against analytic maxima",
        "view depth (near = 1, far = 100)",
        "(dz/ds) / z",
        &series,
    )?;
    write_chart(out, "aliasing-fig22", &svg)?;
    Ok(format!(
        "\n### The survey's Fig. 22 setting\n\n`texmap eval aliasing --setting fig22` (after Lloyd et al. 2006): near : far = 1 : 100, the light overhead and perpendicular to the view, one map per technique and split, the error as (dz/ds) / z; the flat lines are the analytic maxima and the logarithmic ideal ({:.2}).\n\n![Solid lines are measured, dashed ones the analytic maximum of the technique they name; lower is better, and no technique can beat the logarithmic ideal.](aliasing-fig22.png) ([SVG](aliasing-fig22.svg))\n\n{}",
        b.logarithmic,
        crate::cmd::eval::aliasing_table(&rows)
    ))
}

/// Misclassified pixels against GPU time for each shadow technique on city,
/// with the Pareto front: writes the chart and returns the report's part.
pub(super) fn shadow_pareto_chart(rows: &[ShadowRow], out: &Path) -> Result<String> {
    use crate::cmd::chart::{self, Point};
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
    Ok(format!("\n### Quality against cost\n\nEach point is a shadow technique on city at the same texel budget: misclassified pixels against GPU time; the Pareto front is {}.\n\n![Down is more accurate and left is cheaper: the ringed points joined by the dashed line are the techniques nothing else beats on both.](pareto-shadow.png) ([SVG](pareto-shadow.svg))\n", front.join(", ")))
}

/// Quality against cost per height field at 60° (p95 UV error against GPU
/// ms, Pareto front marked) and height reads per pixel against the viewing
/// angle: writes the charts and returns the report's part.
pub(super) fn surface_charts(
    rows: &[texmap::eval::surface::SurfaceRow],
    out: &Path,
) -> Result<String> {
    use crate::cmd::chart::{self, Point, Series};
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
        let name = pareto_surface_stem(field);
        let svg = chart::pareto(
            &format!("{field} at 60°: p95 UV error against GPU time"),
            "GPU ms per frame",
            "p95 UV error (texels)",
            &points,
            0.01,
        )?;
        write_chart(out, &name, &svg)?;
        let _ = writeln!(
            md,
            "**{field}:** Pareto front {}.\n\n![{field} at 60°: down is more accurate and left is cheaper; the ringed points joined by the dashed line are the techniques nothing else beats on both.]({name}.png) ([SVG]({name}.svg))\n",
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
        let _ = writeln!(md, "\n### Samples per pixel against the viewing angle\n\nHeight-map reads per pixel on {field}, counted in the shader, at each measured angle.\n\n![The lower a technique's line, the fewer height reads it makes a pixel; the steeper it rises toward grazing angles, the more its cost depends on the view.](samples-per-pixel.png) ([SVG](samples-per-pixel.svg))\n");
    }
    Ok(md)
}
