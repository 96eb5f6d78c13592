//! `texmap eval tangents`: tangent-space conformance on a Khronos
//! NormalTangentTest-style model.

use crate::cmd::GpuArgs;
use anyhow::{Context, Result};
use glam::Vec3;
use std::path::PathBuf;
use texmap::eval::tangents::{self, TangentEval};

#[derive(clap::Args, Debug)]
pub struct TangentArgs {
    /// The model (.gltf or .glb).
    #[arg(long)]
    pub model: PathBuf,
    /// Flip the normal map's green channel: a control that must fail.
    #[arg(long)]
    pub flip_normal_y: bool,
    /// Render size (square).
    #[arg(long, default_value_t = 768)]
    pub size: u32,
    /// Direction the light travels.
    #[arg(long, value_parser = crate::args::parse_direction)]
    pub light: Option<Vec3>,
    /// Also write the render here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

pub(super) fn run_tangents(a: TangentArgs) -> Result<()> {
    if let Some(out) = &a.out {
        crate::args::check_output(out)?;
    }
    let scene = texmap::scene::gltf_import::load(&a.model)?;
    let ctx = crate::args::open_gpu(a.gpu.backend)?;
    let mut settings = TangentEval {
        size: a.size,
        flip_normal_y: a.flip_normal_y,
        ..Default::default()
    };
    if let Some(l) = a.light {
        settings.light_direction = l;
    }
    let report = tangents::evaluate(&ctx, &scene, &settings).context("eval tangents")?;
    if let Some(out) = &a.out {
        crate::args::save_png(out, &report.image)?;
    }
    if a.json {
        crate::cmd::print_json(&ctx.summary, serde_json::to_value(&report.cells)?);
    } else {
        println!(
            "{:>4} {:>5} {:>9} {:>14}",
            "row", "cell", "reference", "mean_abs_diff"
        );
        for c in &report.cells {
            println!(
                "{:>4} {:>5} {:>9} {:>14.4}",
                c.row, c.cell, c.reference_cell, c.mean_abs_diff
            );
        }
        println!(
            "{} normal-mapped cells against {} geometry cells; worst {:.4}",
            report.cells.len(),
            report.geometry_cells,
            report.max_diff()
        );
    }
    Ok(())
}
