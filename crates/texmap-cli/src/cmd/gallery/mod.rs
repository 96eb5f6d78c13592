//! `texmap gallery`: every technique on every built-in scene, with an HTML
//! index to look at, findings first, and a Markdown report of the same
//! measured figures.

mod charts;
mod findings;
mod grid;
mod page;
mod progress;
mod shadows;
mod shots;
mod soft;
mod surface;

use super::GpuArgs;
use anyhow::{Context, Result};
use page::Section;
use shadows::shadow_section;
use std::path::PathBuf;
use std::time::Instant;
use surface::surface_eval;
use texmap::image_io::write_atomic;
use texmap::render::Renderer;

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

pub fn run(a: GalleryArgs) -> Result<()> {
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("{}: cannot create directory", a.out.display()))?;
    let ctx = crate::args::open_gpu(a.gpu.backend)?;
    let mut renderer = Renderer::new(&ctx);
    let (w, h) = a.size;
    let mut stages = Stages::new();
    let renders = grid::render_all(&ctx, &mut renderer, &a.out, (w, h))?;
    stages.lap("renders");
    let surface_rows = surface_eval(&ctx, &mut renderer)?;
    stages.lap("surface eval");
    let silhouettes = surface::silhouettes(&ctx)?;
    stages.lap("silhouettes");
    let surface_md = surface::surface_md(&surface_rows, &silhouettes, &a.out)?;
    let shadows = shadow_section(&ctx, &mut renderer, &a.out, (w, h))?;
    stages.lap("shadows");
    let (soft_html, soft_md, soft_rows) = soft::soft_section(&ctx, &mut renderer, &a.out, (w, h))?;
    stages.lap("soft shadows");
    let findings = findings::gather(&a.out, &surface_rows, &shadows.rows, &soft_rows);
    let more_md = grid::more_md(&renders.entries, &renders.agreement);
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
                grid::grid_html(&renders.entries),
                grid::compare_html(&renders.entries),
                html(&surface_md)
            ),
        },
        section("shadows", "Hard shadows", &shadows.html, html(&shadows.md)),
        section("soft", "Soft shadows", &soft_html, html(&soft_md)),
        section("more", "Techniques and render times", "", html(&more_md)),
    ];
    let closing = format!(
        "Images {w}x{h}, 4x MSAA. report.md beside this page holds the same figures as text."
    );
    let page = page::page(&ctx.summary.to_string(), &sections, &closing);
    write_atomic(&a.out.join("index.html"), page.as_bytes())?;
    eprintln!(
        "gallery: {} images in {}; open {}",
        renders.entries.len(),
        stages,
        a.out.join("index.html").display()
    );
    Ok(())
}

/// A section of the index titled as it is named in the navigation: its
/// images, then its figures.
fn section(id: &'static str, title: &'static str, images: &str, figures: String) -> Section {
    Section {
        id,
        nav: title,
        title,
        html: format!("{images}{figures}"),
    }
}

/// Seconds each stage took, for the closing line.
struct Stages {
    started: Instant,
    lap: Instant,
    done: Vec<(&'static str, f64)>,
}

impl Stages {
    fn new() -> Self {
        let now = Instant::now();
        Stages {
            started: now,
            lap: now,
            done: Vec::new(),
        }
    }

    fn lap(&mut self, name: &'static str) {
        self.done.push((name, self.lap.elapsed().as_secs_f64()));
        self.lap = Instant::now();
    }
}

impl std::fmt::Display for Stages {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let laps: Vec<String> = self
            .done
            .iter()
            .map(|(n, t)| format!("{n} {t:.1} s"))
            .collect();
        write!(
            f,
            "{:.1} s ({})",
            self.started.elapsed().as_secs_f64(),
            laps.join(", ")
        )
    }
}
