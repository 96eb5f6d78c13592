//! The gallery's findings: which technique, at what cost, picked from the
//! measured rows by fixed rules, each pick linked to its table row and its
//! image. The same picks head `report.md`.

use crate::cmd::eval::{
    shadow_cells, shadow_head, soft_cells, surface_cells, SOFT_HEAD, SURFACE_HEAD,
};
use crate::cmd::markdown::{attr, inline, row_id, table};
use std::fmt::Write as _;
use std::path::Path;
use texmap::eval::shadow::ShadowRow;
use texmap::eval::surface::SurfaceRow;

/// Every finding of the gallery's rows, each pick's image looked up among
/// the files written to `out`.
pub(super) fn gather(
    out: &Path,
    surface_rows: &[SurfaceRow],
    shadow_rows: &[ShadowRow],
    soft_rows: &[ShadowRow],
) -> Findings {
    let exists = |file: String| out.join(&file).is_file().then_some(file);
    Findings {
        surface: surface(surface_rows, |r| {
            exists(format!("{}-{}.png", r.height_field, r.technique))
                .or_else(|| exists(super::charts::pareto_surface_file(&r.height_field)))
        }),
        shadow: shadow(shadow_rows, |r| {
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
        soft: soft(soft_rows, |r| exists(super::soft::error_map(r))),
    }
}

/// A shadow row's technique as its image files name it (`pssm+pcf 5x5`:
/// `pssm-pcf`).
fn shadow_file_name(label: &str) -> String {
    label.split(' ').next().unwrap_or(label).replace('+', "-")
}

/// The findings' heading.
pub(super) const TITLE: &str = "Findings: which technique, at what cost?";

/// How far above the best score a cheaper shadow technique may be.
pub(super) const WITHIN_OF_BEST: f64 = 1.5;

/// One picked row: the technique, what it measured, and where its evidence
/// is.
pub(super) struct Pick {
    name: String,
    figures: String,
    row: String,
    image: Option<String>,
}

/// One question's answer: a subject (a height field at an angle, a scene
/// under a light) and up to two picks.
pub(super) struct Finding {
    subject: String,
    picks: [Option<Pick>; 2],
}

/// Every finding, by kind, with the tables' headers.
pub(super) struct Findings {
    pub(super) surface: Vec<Finding>,
    pub(super) shadow: Vec<Finding>,
    pub(super) soft: Vec<Finding>,
}

/// Surface techniques: per height field and angle, the fewest height reads
/// a pixel among the rows within 1 texel p95, and within 0.5 texel.
/// `image` names the render of a field's technique, where there is one.
pub(super) fn surface(
    rows: &[SurfaceRow],
    image: impl Fn(&SurfaceRow) -> Option<String>,
) -> Vec<Finding> {
    let mut subjects: Vec<(String, f32)> = Vec::new();
    for r in rows {
        if !subjects.contains(&(r.height_field.clone(), r.angle_deg)) {
            subjects.push((r.height_field.clone(), r.angle_deg));
        }
    }
    subjects
        .into_iter()
        .map(|(field, angle)| {
            let cheapest = |bound: f64| {
                rows.iter()
                    .filter(|r| r.height_field == field && r.angle_deg == angle)
                    .filter(|r| r.p95_uv_error_texels <= bound)
                    .min_by(|a, b| a.samples_per_pixel.total_cmp(&b.samples_per_pixel))
                    .map(|r| Pick {
                        name: super::charts::surface_label(r),
                        figures: format!(
                            "p95 {:.2} texel, {:.1} reads/px{}",
                            r.p95_uv_error_texels,
                            r.samples_per_pixel,
                            ms(r.gpu_ms)
                        ),
                        row: row_id(&SURFACE_HEAD, &surface_cells(r)),
                        image: image(r),
                    })
            };
            Finding {
                subject: format!("{field}, {angle}°"),
                picks: [cheapest(1.0), cheapest(0.5)],
            }
        })
        .collect()
}

/// Hard shadows: per scene and light, the fewest misclassified pixels (every
/// technique at the same texel budget), and the least GPU time among those
/// within [`WITHIN_OF_BEST`]× of it. Vacuous views and `none` pick nothing.
pub(super) fn shadow(
    rows: &[ShadowRow],
    image: impl Fn(&ShadowRow) -> Option<String>,
) -> Vec<Finding> {
    let head = shadow_head(false);
    best_and_cheapest(
        rows,
        |r| (!r.vacuous && r.technique != "none").then_some(r.misclassified_pct),
        |r| Pick {
            name: r.technique.clone(),
            figures: format!("{:.2}% misclassified{}", r.misclassified_pct, ms(r.gpu_ms)),
            row: row_id(&head, &shadow_cells(r, false)),
            image: image(r),
        },
    )
}

/// Soft shadows: per scene, the lowest penumbra MAE against the area light,
/// and the least GPU time within [`WITHIN_OF_BEST`]× of it.
pub(super) fn soft(
    rows: &[ShadowRow],
    image: impl Fn(&ShadowRow) -> Option<String>,
) -> Vec<Finding> {
    best_and_cheapest(
        rows,
        |r| r.penumbra_mae,
        |r| Pick {
            name: r.technique.clone(),
            figures: format!(
                "penumbra MAE {:.3}{}",
                r.penumbra_mae.unwrap_or(f64::NAN),
                ms(r.gpu_ms)
            ),
            row: row_id(&SOFT_HEAD, &soft_cells(r)),
            image: image(r),
        },
    )
}

/// Per scene of `rows`: the row with the lowest `score`, and the one with
/// the least GPU time whose score is within [`WITHIN_OF_BEST`]× of it.
fn best_and_cheapest(
    rows: &[ShadowRow],
    score: impl Fn(&ShadowRow) -> Option<f64>,
    pick: impl Fn(&ShadowRow) -> Pick,
) -> Vec<Finding> {
    let mut scenes: Vec<&str> = Vec::new();
    for r in rows {
        if !scenes.contains(&r.scene.as_str()) {
            scenes.push(&r.scene);
        }
    }
    scenes
        .into_iter()
        .filter_map(|scene| {
            let scored: Vec<(&ShadowRow, f64)> = rows
                .iter()
                .filter(|r| r.scene == scene)
                .filter_map(|r| Some((r, score(r)?)))
                .collect();
            let (best, least) = scored.iter().min_by(|a, b| a.1.total_cmp(&b.1))?;
            let cheapest = scored
                .iter()
                .filter(|(_, s)| *s <= least * WITHIN_OF_BEST)
                .filter_map(|(r, _)| Some((*r, r.gpu_ms?)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(r, _)| pick(r));
            Some(Finding {
                subject: scene.to_string(),
                picks: [Some(pick(best)), cheapest],
            })
        })
        .collect()
}

fn ms(gpu_ms: Option<f64>) -> String {
    gpu_ms
        .map(|v| format!(", {v:.2} GPU ms"))
        .unwrap_or_default()
}

/// The three questions: their section titles, rules and column headers.
const QUESTIONS: [(&str, &str, [&str; 3]); 3] = [
    (
        "Surface detail",
        "Among the techniques and presets whose p95 UV error against the displaced geometry is within the bound, the one with the fewest height reads a pixel (`eval surface`).",
        ["height field, view angle", "cheapest within 1 texel", "cheapest within 0.5 texel"],
    ),
    (
        "Hard shadows",
        "The fewest misclassified pixels against ray-traced shadows at the shared texel budget, and the least GPU time among the techniques within 1.5× of that (`eval shadow`).",
        ["scene, light", "most accurate", "cheapest within 1.5×"],
    ),
    (
        "Soft shadows",
        "The lowest penumbra MAE against the area-light reference (a 1.5° sun), and the least GPU time among the techniques within 1.5× of it (`eval shadow --soft`).",
        ["scene", "most accurate", "cheapest within 1.5×"],
    ),
];

impl Finding {
    /// Whether both picks are the same row.
    fn same_picks(&self) -> bool {
        match &self.picks {
            [Some(a), Some(b)] => a.row == b.row,
            _ => false,
        }
    }
}

impl Findings {
    fn kinds(&self) -> [&[Finding]; 3] {
        [&self.surface, &self.shadow, &self.soft]
    }

    /// The ids of every table row a finding cites.
    pub(super) fn cited(&self) -> Vec<String> {
        self.kinds()
            .iter()
            .flat_map(|k| k.iter())
            .flat_map(|f| f.picks.iter().flatten())
            .map(|p| p.row.clone())
            .collect()
    }

    /// The index's opening section: a short table per question, each pick
    /// linked to its row and its image.
    pub(super) fn html(&self) -> String {
        let mut h = String::new();
        for ((title, rule, head), findings) in QUESTIONS.iter().zip(self.kinds()) {
            if findings.is_empty() {
                continue;
            }
            let _ = write!(
                h,
                "<h3>{title}</h3><p class=\"rule\">{}</p><div class=\"scroll\"><table class=\"data sortable findings\"><thead><tr>",
                inline(rule)
            );
            for c in head {
                let _ = write!(h, "<th>{c}</th>");
            }
            h.push_str("</tr></thead><tbody>");
            for f in findings {
                let _ = write!(h, "<tr><th>{}</th>", crate::cmd::chart::escape(&f.subject));
                for (i, p) in f.picks.iter().enumerate() {
                    h.push_str("<td>");
                    match p {
                        Some(p) if i > 0 && f.same_picks() => {
                            let _ = write!(
                                h,
                                "the same: <a href=\"#{}\" class=\"pick\"><code>{}</code></a>",
                                attr(&p.row),
                                crate::cmd::chart::escape(&p.name)
                            );
                        }
                        Some(p) => pick_html(p, &mut h),
                        None => h.push_str("none"),
                    }
                    h.push_str("</td>");
                }
                h.push_str("</tr>");
            }
            h.push_str("</tbody></table></div>");
        }
        h
    }

    /// The same as Markdown, images linked.
    pub(super) fn md(&self) -> String {
        let mut md = format!("## {TITLE}\n");
        for ((title, rule, head), findings) in QUESTIONS.iter().zip(self.kinds()) {
            if findings.is_empty() {
                continue;
            }
            let _ = write!(md, "\n### {title}\n\n{rule}\n\n");
            md.push_str(&table(
                head,
                findings.iter().map(|f| {
                    let mut cells = vec![f.subject.clone()];
                    cells.extend(f.picks.iter().map(|p| match p {
                        Some(p) => {
                            let name = match &p.image {
                                Some(image) => format!("[`{}`]({image})", p.name),
                                None => format!("`{}`", p.name),
                            };
                            format!("{name}: {}", p.figures)
                        }
                        None => "none".into(),
                    }));
                    cells
                }),
            ));
        }
        md
    }
}

fn pick_html(p: &Pick, h: &mut String) {
    let _ = write!(
        h,
        "<a href=\"#{}\" class=\"pick\"><code>{}</code></a> <small>{}</small>",
        attr(&p.row),
        crate::cmd::chart::escape(&p.name),
        crate::cmd::chart::escape(&p.figures)
    );
    if let Some(image) = &p.image {
        let _ = write!(h, " <a href=\"{}\" class=\"image\">image</a>", attr(image));
    }
}
