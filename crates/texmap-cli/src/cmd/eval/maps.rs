//! `texmap eval aliasing` and `eval stability`: shadow-map texels against
//! screen pixels by view depth, and whether shadows swim as the camera moves.

use super::shadow::{parse_techniques, ShadowSetupArgs, DEFAULT_SHADOW_SCENE};
use crate::cmd::GpuArgs;
use anyhow::Result;

#[derive(clap::Args, Debug)]
/// Each technique runs without and, unless warped, with --stabilize.
pub struct StabilityArgs {
    #[command(flatten)]
    pub setup: ShadowSetupArgs,
    /// Frames per motion (16 along a dolly, 16 of yaw by default).
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(2..=256))]
    pub frames: u32,
    /// World distance the camera (dolly) or its target (yaw) moves a frame
    /// [default: a quarter of the finest shadow-map texel in the first frame].
    #[arg(long, value_parser = crate::args::parse_positive)]
    pub step: Option<f32>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

#[derive(clap::Args, Debug)]
pub struct AliasingArgs {
    #[command(flatten)]
    pub setup: ShadowSetupArgs,
    /// View depths sampled, spaced logarithmically.
    #[arg(long, default_value_t = 32, value_parser = clap::value_parser!(u32).range(2..=1024))]
    pub depths: u32,
    /// `fig22`: the survey's Fig. 22 setting (after Lloyd et al. 2006) in
    /// place of a scene: near : far = 1 : 100, the light overhead,
    /// perpendicular to the view, one map of --shadow-res per technique
    /// (per split), and the error as Lloyd et al. normalise dp/ds,
    /// (dz/ds) / z, printed beside the analytic bounds.
    #[arg(long, value_parser = ["fig22"])]
    pub setting: Option<String>,
    /// Print one JSON object on stdout (rows carry the whole curve).
    #[arg(long)]
    pub json: bool,
}

pub(super) fn run_stability(a: StabilityArgs) -> Result<()> {
    use texmap::eval::stability::{evaluate, StabilityEval};
    let mut settings = StabilityEval {
        width: a.setup.view.size.0,
        height: a.setup.view.size.1,
        budget: a.setup.res.resolution()?,
        frames: a.frames,
        step: a.step,
        params: a.setup.shadow_params.values.clone(),
        ..StabilityEval::default()
    };
    if let Some(list) = &a.setup.techniques {
        settings.techniques = parse_techniques(list)?;
    }
    let scene = a.setup.scene.load_or(DEFAULT_SHADOW_SCENE)?;
    let camera = a.setup.view.camera(&scene);
    let light = a.setup.lights.sun(&scene);
    let ctx = crate::args::open_gpu(a.gpu.backend)?;
    let rows = evaluate(&ctx, &scene, camera, light, &settings, |m| {
        eprintln!("{}: {m}", scene.name)
    })?;
    if a.json {
        crate::cmd::print_json(&ctx.summary, serde_json::to_value(&rows)?);
    } else {
        print!("{}", stability_table(&rows));
    }
    Ok(())
}

/// The rows as a Markdown table.
pub fn stability_table(rows: &[texmap::eval::stability::StabilityRow]) -> String {
    let mut t = String::from("| scene | motion | technique | stabilize | flicker % | edge shift px | step |\n|---|---|---|---|---|---|---|\n");
    for r in rows {
        t.push_str(&format!(
            "| {} | {} | {} | {} | {:.3} | {:.3} | {:.4} |\n",
            r.scene,
            r.motion.name(),
            r.technique,
            r.stabilize,
            r.flicker_pct,
            r.edge_shift_px,
            r.step
        ));
    }
    t
}

pub(super) fn run_aliasing(a: AliasingArgs) -> Result<()> {
    use texmap::eval::aliasing::{evaluate, AliasingEval};
    let mut settings = AliasingEval {
        width: a.setup.view.size.0,
        height: a.setup.view.size.1,
        budget: a.setup.res.resolution()?,
        depths: a.depths,
        params: a.setup.shadow_params.values.clone(),
        ..AliasingEval::default()
    };
    if let Some(list) = &a.setup.techniques {
        settings.techniques = parse_techniques(list)?;
    }
    texmap::shadow::settings::check_taken(&settings.params, &settings.techniques)?;
    if a.setup.lights.punctual() {
        if let Some(t) = settings
            .techniques
            .iter()
            .find(|t| t.needs_directional_light())
        {
            anyhow::bail!(
                "unsupported: {} with a point or spot light (splits and warps follow a directional light; pass --techniques basic)",
                t.name()
            );
        }
    }
    let fig22 = a.setting.is_some();
    let (scene, camera, light) = if fig22 {
        let s = &a.setup;
        if s.scene.scene.is_some()
            || s.scene.sun.is_some()
            || s.view.camera.is_some()
            || s.lights.light.is_some()
            || s.lights.punctual()
        {
            anyhow::bail!(
                "invalid arguments: --setting fig22 sets its own scene, camera and light (drop --scene, --sun, --camera and the light flags)"
            );
        }
        settings.measure = texmap::eval::aliasing::Measure::Lloyd;
        texmap::eval::aliasing::fig22_view(s.view.aspect())
    } else {
        let scene = a.setup.scene.load_or(DEFAULT_SHADOW_SCENE)?;
        let camera = a.setup.view.camera(&scene);
        let light = a.setup.lights.sun(&scene);
        (scene, camera, light)
    };
    eprintln!(
        "{}: aliasing of {} techniques",
        scene.name,
        settings.techniques.len()
    );
    let rows = evaluate(&scene, camera, light, &settings)?;
    let bounds = fig22
        .then(texmap::eval::aliasing::Fig22Bounds::new)
        .transpose()?;
    if a.json {
        let cpu = texmap::gpu::AdapterSummary {
            name: "none".into(),
            backend: "cpu".into(),
            device_type: "Cpu".into(),
            driver: "no GPU used: the renderer's matrices, evaluated on the CPU".into(),
            driver_info: String::new(),
        };
        let mut extra = serde_json::Map::new();
        if let Some(b) = &bounds {
            extra.insert("bounds".into(), serde_json::to_value(b)?);
        }
        crate::cmd::print_json_with(&cpu, serde_json::to_value(&rows)?, extra);
    } else {
        print!("{}", aliasing_table(&rows));
        if let Some(b) = &bounds {
            println!(
                "\nanalytic maxima (Lloyd et al. 2006): uniform {:.1}, lispsm {:.1}, pssm {:.1}, pssm+lispsm {:.2}, logarithmic ideal {:.2}",
                b.uniform, b.lispsm, b.pssm, b.pssm_lispsm, b.logarithmic
            );
        }
    }
    Ok(())
}

/// The rows as a Markdown table, with the error at a few view depths.
pub fn aliasing_table(rows: &[texmap::eval::aliasing::AliasingRow]) -> String {
    let mut t = String::from(
        "| scene | technique | texels | max error | mean error | error near → far |\n|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let picks: Vec<String> = (0..5)
            .filter_map(|k| r.curve.get(k * (r.curve.len().saturating_sub(1)) / 4))
            .map(|[z, e]| format!("{e:.2} at {z:.1} m"))
            .collect();
        t.push_str(&format!(
            "| {} | {} | {} | {:.2} | {:.2} | {} |\n",
            r.scene,
            r.technique,
            r.texels,
            r.max_error,
            r.mean_error,
            picks.join(", ")
        ));
    }
    t
}
