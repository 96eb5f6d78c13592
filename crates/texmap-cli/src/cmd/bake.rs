use anyhow::{bail, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::PathBuf;
use std::time::{Duration, Instant};
use texmap::scene::HeightConvention;

#[derive(clap::Subcommand, Debug)]
pub enum BakeCommand {
    /// Height map to tangent-space normal map (glTF convention: green = up).
    Normal(BakeNormalArgs),
    /// Horizon maps (Max 1988; Sloan & Cohen 2000): the horizon elevation of
    /// every texel in 4 or 8 directions, as PREFIX-horizon0.png and
    /// PREFIX-horizon1.png (16-bit RGBA, elevation / 90°, directions k·45°
    /// from +u toward +v, four per map), and the basis textures that weight
    /// them for a light direction, PREFIX-basis0.png and PREFIX-basis1.png.
    Horizon(BakeHorizonArgs),
}

#[derive(clap::Args, Debug)]
pub struct BakeHorizonArgs {
    /// Height map: 8- or 16-bit PNG, JPEG, TGA or float EXR.
    #[arg(long = "in")]
    pub input: PathBuf,
    /// The input is a depth map (white = deep), as Godot's and Bevy's are.
    #[arg(long)]
    pub depth_map: bool,
    /// Height of white, in units of the map's width.
    #[arg(long, value_parser = crate::args::parse_scale)]
    pub scale: f32,
    /// Horizon directions: 4 or 8 (lattice directions).
    #[arg(long, default_value_t = 8)]
    pub directions: u32,
    /// Rays stop at the border instead of wrapping around a tiling map.
    #[arg(long)]
    pub clamp: bool,
    /// Output prefix: PREFIX-horizon0.png, … are written.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct BakeNormalArgs {
    /// Height map: 8- or 16-bit PNG, JPEG, TGA or float EXR.
    #[arg(long = "in")]
    pub input: PathBuf,
    /// The input is a depth map (white = deep), as Godot's and Bevy's are.
    #[arg(long)]
    pub depth_map: bool,
    /// Height of white, in units of the map's width.
    #[arg(long, value_parser = crate::args::parse_scale)]
    pub scale: f32,
    /// Output PNG.
    #[arg(long)]
    pub out: PathBuf,
}

/// A progress bar that only appears once the work has run for a second.
pub fn delayed_bar(len: u64, what: &str) -> (ProgressBar, Instant) {
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta})")
            .unwrap()
            .progress_chars("=> "),
    );
    bar.set_message(what.to_string());
    (bar, Instant::now())
}

/// Bakes the maps `technique` needs that the scene's materials lack
/// (cached, see [`texmap::bake::at_load`]), with a progress bar for bakes
/// over a second.
pub fn bake_for(
    scene: &mut texmap::scene::Scene,
    technique: texmap::surface::SurfaceTechnique,
) -> Result<()> {
    let (bar, start) = delayed_bar(0, "baking");
    let shown = std::sync::atomic::AtomicBool::new(false);
    let progress = |name: &str, done: u64, total: u64| {
        if !shown.load(std::sync::atomic::Ordering::Relaxed)
            && start.elapsed() > Duration::from_secs(1)
        {
            shown.store(true, std::sync::atomic::Ordering::Relaxed);
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        bar.set_message(format!("baking {name} maps"));
        bar.set_length(total);
        bar.set_position(done);
    };
    let cache = texmap::bake::at_load::cache_dir();
    let reports =
        texmap::bake::at_load::bake_missing(scene, technique, cache.as_deref(), &progress)?;
    bar.finish_and_clear();
    for r in reports {
        log::info!(
            "{}: {} maps {} in {:.2} s",
            r.material,
            r.baker,
            if r.cached {
                "read from the cache"
            } else {
                "baked"
            },
            r.seconds
        );
    }
    Ok(())
}

pub fn run(c: BakeCommand) -> Result<()> {
    match c {
        BakeCommand::Normal(a) => run_normal(a),
        BakeCommand::Horizon(a) => run_horizon(a),
    }
}

fn convention(depth_map: bool) -> HeightConvention {
    if depth_map {
        HeightConvention::Depth
    } else {
        HeightConvention::Height
    }
}

fn run_horizon(a: BakeHorizonArgs) -> Result<()> {
    use texmap::bake::horizon::{self, Edges, BASIS_SIZE, DIRECTION_COUNTS};
    if a.scale <= 0.0 {
        bail!("invalid scale: {} must be > 0", a.scale);
    }
    if !DIRECTION_COUNTS.contains(&a.directions) {
        bail!(
            "invalid directions: {} is not 4 or 8 (lattice directions)",
            a.directions
        );
    }
    let name = a
        .out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let path = |what: &str| a.out.with_file_name(format!("{name}-{what}.png"));
    crate::args::check_output(&path("horizon0"))?;
    let height = texmap::image_io::load_height_map(&a.input, convention(a.depth_map))?;
    let edges = if a.clamp { Edges::Clamp } else { Edges::Wrap };
    let (bar, start) = delayed_bar(0, "baking horizon maps");
    let shown = std::sync::atomic::AtomicBool::new(false);
    let progress = |done: u64, total: u64| {
        if !shown.load(std::sync::atomic::Ordering::Relaxed)
            && start.elapsed() > Duration::from_secs(1)
        {
            shown.store(true, std::sync::atomic::Ordering::Relaxed);
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        bar.set_length(total);
        bar.set_position(done);
    };
    let map = horizon::bake(&height, a.scale, a.directions, edges, Some(&progress))?;
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    let mut written = Vec::new();
    for (i, img) in map.to_images_16().iter().enumerate() {
        let p = path(&format!("horizon{i}"));
        texmap::image_io::save_png16_atomic(&p, img)?;
        written.push(p);
    }
    for (i, img) in horizon::basis_images(a.directions, BASIS_SIZE)
        .iter()
        .enumerate()
    {
        let p = path(&format!("basis{i}"));
        crate::args::save_png(&p, img)?;
        written.push(p);
    }
    let names: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    eprintln!(
        "wrote {} ({}x{}, {} directions, {seconds:.2} s)",
        names.join(", "),
        map.width,
        map.height,
        map.directions
    );
    Ok(())
}

fn run_normal(a: BakeNormalArgs) -> Result<()> {
    if a.scale <= 0.0 {
        bail!("invalid scale: {} must be > 0", a.scale);
    }
    crate::args::check_output(&a.out)?;
    let height = texmap::image_io::load_height_map(&a.input, convention(a.depth_map))?;
    let (bar, start) = delayed_bar(height.height as u64, "baking normal map");
    let shown = std::sync::atomic::AtomicBool::new(false);
    let progress = |done: u64, _total: u64| {
        if !shown.load(std::sync::atomic::Ordering::Relaxed)
            && start.elapsed() > Duration::from_secs(1)
        {
            shown.store(true, std::sync::atomic::Ordering::Relaxed);
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        bar.set_position(done);
    };
    let normal = texmap::bake::normal::height_to_normal_map(&height, a.scale, Some(&progress));
    bar.finish_and_clear();
    crate::args::save_png(&a.out, &normal)?;
    eprintln!(
        "wrote {} ({}x{}, {:.2} s)",
        a.out.display(),
        normal.width(),
        normal.height(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
