use anyhow::{bail, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};
use texmap::scene::HeightConvention;

#[derive(clap::Subcommand, Debug)]
pub enum BakeCommand {
    /// Height map to tangent-space normal map (glTF convention: green = up).
    Normal(BakeNormalArgs),
    /// Horizon maps (Max 1988; Sloan & Cohen 2000): the horizon elevation of
    /// every texel in 4 or 8 directions, as PREFIX-horizon0.png and
    /// PREFIX-horizon1.png (16-bit RGBA, elevation / 90°; with 8 the axes
    /// 0°, 90°, 180°, 270° from +u toward +v in the first and the diagonals
    /// in the second, with 4 the axes in one); the basis textures that weight
    /// them for a light direction, PREFIX-basis0.png and PREFIX-basis1.png;
    /// and the UV distance to each horizon's sample, PREFIX-distance0.png
    /// and PREFIX-distance1.png (8-bit, log2(1 + D·n) / log2(1 + 4n), n
    /// the map's longer side), which `horizon` turns its horizons with.
    Horizon(BakeHorizonArgs),
    /// Relaxed cone map (Policarpo & Oliveira 2007) as the `cone` technique
    /// reads it: R = √(cone ratio), the ratio in map widths of radius per
    /// unit of depth; G and B = the depth (1 − height) in 16 bits, high byte
    /// then low byte.
    Cone(BakeConeArgs),
    /// Maximum mipmap (Tevs, Ihrke & Seidel 2008) as the `qdm` technique
    /// reads it: every level's highest point of each cell (the square
    /// between four texel centres) as a depth (1 − height) in 16 bits, R the
    /// high byte and G the low; level 0 at the origin, the coarser levels
    /// in a column to its right, each below the one before.
    MaxMip(BakeMaxMipArgs),
    /// Per-vertex quadrics of curved relief mapping (Oliveira & Policarpo
    /// 2005), as `relief-curved` fits them at load: for every mesh of the
    /// model, z = a·x² + b·y² in each vertex's tangent frame, as JSON.
    Quadric(BakeQuadricArgs),
}

#[derive(clap::Args, Debug)]
pub struct BakeQuadricArgs {
    /// A glTF/GLB model, a .toml scene file or a built-in scene name.
    #[arg(long)]
    pub model: String,
    /// Output JSON: {"meshes": [{"instance", "material", "vertices",
    /// "quadrics": [[a, b], …]}]}, a and b in 1 / model units.
    #[arg(long)]
    pub out: PathBuf,
}

/// `--in FILE [--depth-map]`: the height map every baker reads.
#[derive(clap::Args, Debug)]
pub struct HeightInput {
    /// Height map: 8- or 16-bit PNG, JPEG, TGA or float EXR.
    #[arg(long = "in")]
    pub input: PathBuf,
    /// The input is a depth map (white = deep), as Godot's and Bevy's are.
    #[arg(long)]
    pub depth_map: bool,
}

impl HeightInput {
    /// The heights, white = high.
    fn load(&self) -> Result<texmap::scene::HeightMap> {
        let convention = if self.depth_map {
            HeightConvention::Depth
        } else {
            HeightConvention::Height
        };
        Ok(texmap::image_io::load_height_map(&self.input, convention)?)
    }
}

#[derive(clap::Args, Debug)]
pub struct BakeConeArgs {
    #[command(flatten)]
    pub height: HeightInput,
    /// Height of white, in UV units (map widths on a square map): cones are
    /// then no wider than 4 × S (about 76° from the vertical), which bakes
    /// faster; without it they reach one UV unit per unit of depth.
    #[arg(long, value_parser = crate::args::parse_scale)]
    pub scale: Option<f32>,
    /// Exits are sought only up to the border instead of around the wrap of a
    /// tiling map.
    #[arg(long)]
    pub clamp: bool,
    /// Output PNG.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct BakeMaxMipArgs {
    #[command(flatten)]
    pub height: HeightInput,
    /// Output PNG.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct BakeHorizonArgs {
    #[command(flatten)]
    pub height: HeightInput,
    /// Height of white, in UV units: the map covers the unit square, so on
    /// a square map these are map widths.
    #[arg(long, value_parser = crate::args::parse_scale)]
    pub scale: f32,
    /// Horizon directions: 4 or 8 (lattice directions).
    #[arg(long, default_value_t = 8)]
    pub directions: u32,
    /// Rays stop at the border instead of wrapping around a tiling map.
    #[arg(long)]
    pub clamp: bool,
    /// Bake this many times finer than the height map, from its bilinear
    /// surface: 1, 2 or 4 (the renderer bakes at 2 up to 2048 texels). The
    /// fine maps' first texel sits on the height map's first texel centre:
    /// read them at uv − (½ height texel − ½ fine texel).
    #[arg(long, default_value_t = 1)]
    pub upsample: u32,
    /// Output prefix: PREFIX-horizon0.png, … are written.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct BakeNormalArgs {
    #[command(flatten)]
    pub height: HeightInput,
    /// Height of white, in UV units: the map covers the unit square, so on
    /// a square map these are map widths.
    #[arg(long, value_parser = crate::args::parse_scale)]
    pub scale: f32,
    /// Output PNG.
    #[arg(long)]
    pub out: PathBuf,
}

/// A progress bar that only appears once the work has run for a second.
pub struct DelayedBar {
    bar: ProgressBar,
    start: Instant,
    shown: AtomicBool,
}

impl DelayedBar {
    pub fn new(what: &str) -> Self {
        let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta})")
                .unwrap()
                .progress_chars("=> "),
        );
        bar.set_message(what.to_string());
        DelayedBar {
            bar,
            start: Instant::now(),
            shown: AtomicBool::new(false),
        }
    }

    /// `done` of `total`, from any thread; the bar shows from the first
    /// update after a second.
    pub fn update(&self, done: u64, total: u64) {
        if !self.shown.load(Ordering::Relaxed) && self.start.elapsed() > Duration::from_secs(1) {
            self.shown.store(true, Ordering::Relaxed);
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        self.bar.set_length(total);
        self.bar.set_position(done);
    }

    pub fn set_message(&self, what: String) {
        self.bar.set_message(what);
    }

    /// Clears the bar; returns the seconds since it was made.
    pub fn finish(&self) -> f64 {
        self.bar.finish_and_clear();
        self.start.elapsed().as_secs_f64()
    }
}

/// Bakes the maps `technique` needs that the scene's materials lack
/// (cached, see [`texmap::surface::at_load`]), with a progress bar for bakes
/// over a second.
pub fn bake_for(
    scene: &mut texmap::scene::Scene,
    technique: texmap::surface::SurfaceTechnique,
) -> Result<()> {
    let bar = DelayedBar::new("baking");
    let progress = |name: &str, done: u64, total: u64| {
        bar.set_message(format!("baking {name} maps"));
        bar.update(done, total);
    };
    let cache = texmap::surface::at_load::cache_dir();
    let reports =
        texmap::surface::at_load::bake_missing(scene, technique, cache.as_deref(), &progress)?;
    bar.finish();
    log_reports(&reports);
    Ok(())
}

/// [`bake_for`] without a progress bar, for bakes beside other work that
/// shows its own.
pub fn bake_quietly(
    scene: &mut texmap::scene::Scene,
    technique: texmap::surface::SurfaceTechnique,
) -> Result<()> {
    let cache = texmap::surface::at_load::cache_dir();
    let reports =
        texmap::surface::at_load::bake_missing(scene, technique, cache.as_deref(), &|_, _, _| {})?;
    log_reports(&reports);
    Ok(())
}

fn log_reports(reports: &[texmap::surface::at_load::BakeReport]) {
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
}

pub fn run(c: BakeCommand) -> Result<()> {
    match c {
        BakeCommand::Normal(a) => run_normal(a),
        BakeCommand::Horizon(a) => run_horizon(a),
        BakeCommand::Cone(a) => run_cone(a),
        BakeCommand::MaxMip(a) => run_max_mip(a),
        BakeCommand::Quadric(a) => run_quadric(a),
    }
}

fn run_quadric(a: BakeQuadricArgs) -> Result<()> {
    crate::args::check_output(&a.out)?;
    let scene = crate::args::load_scene(&a.model, &Default::default())?;
    let start = Instant::now();
    let meshes: Vec<serde_json::Value> = scene
        .instances
        .iter()
        .enumerate()
        .map(|(i, inst)| {
            let mut mesh = (*inst.mesh).clone();
            mesh.ensure_curvatures();
            serde_json::json!({
                "instance": i,
                "material": scene.materials.get(inst.material).map(|m| m.name.clone()),
                "vertices": mesh.vertex_count(),
                "quadrics": mesh.curvatures,
            })
        })
        .collect();
    let count = meshes.len();
    let doc = serde_json::json!({ "meshes": meshes });
    texmap::image_io::write_atomic(&a.out, serde_json::to_string(&doc)?.as_bytes())?;
    eprintln!(
        "wrote {} ({count} meshes, {:.2} s)",
        a.out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn run_cone(a: BakeConeArgs) -> Result<()> {
    use texmap::bake::{cone, Edges};
    if let Some(s) = a.scale.filter(|&s| s <= 0.0) {
        bail!("invalid scale: {s} must be > 0");
    }
    crate::args::check_output(&a.out)?;
    let height = a.height.load()?;
    let edges = if a.clamp { Edges::Clamp } else { Edges::Wrap };
    let bar = DelayedBar::new("baking the cone map");
    let progress = |done: u64, total: u64| bar.update(done, total);
    let map = cone::bake(&height, a.scale.unwrap_or(0.0), edges, Some(&progress))?;
    let seconds = bar.finish();
    crate::args::save_png(&a.out, &map.to_image())?;
    let mean = map.ratios.iter().sum::<f32>() / map.ratios.len().max(1) as f32;
    eprintln!(
        "wrote {} ({}x{}, mean cone ratio {mean:.3}, {seconds:.2} s)",
        a.out.display(),
        map.width,
        map.height
    );
    Ok(())
}

fn run_max_mip(a: BakeMaxMipArgs) -> Result<()> {
    crate::args::check_output(&a.out)?;
    let height = a.height.load()?;
    let start = Instant::now();
    let mip = texmap::bake::max_mip::bake(&height);
    let image = mip.to_image();
    crate::args::save_png(&a.out, &image)?;
    eprintln!(
        "wrote {} ({}x{} atlas of {} levels for {}x{}, {:.2} s)",
        a.out.display(),
        image.width(),
        image.height(),
        mip.levels.len(),
        height.width,
        height.height,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The longest side `bake horizon --upsample` bakes (8192² holds 2 GiB of
/// angles and distances while baking).
const MAX_FINE_SIDE: u32 = 8192;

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
    let Some(name) = a.out.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        bail!(
            "invalid output prefix: {} has no file name",
            a.out.display()
        );
    };
    let path = |what: &str| a.out.with_file_name(format!("{name}-{what}.png"));
    if ![1, 2, 4].contains(&a.upsample) {
        bail!("invalid upsample: {} is not 1, 2 or 4", a.upsample);
    }
    crate::args::check_output(&path("horizon0"))?;
    let edges = if a.clamp { Edges::Clamp } else { Edges::Wrap };
    let height = a.height.load()?;
    let side = height.width.max(height.height) * a.upsample;
    if side > MAX_FINE_SIDE {
        bail!("invalid upsample: {}x{} upsampled {}x would be {side} texels on a side, over {MAX_FINE_SIDE}", height.width, height.height, a.upsample);
    }
    let height = horizon::upsampled(&height, a.upsample, edges);
    let bar = DelayedBar::new("baking horizon maps");
    let progress = |done: u64, total: u64| bar.update(done, total);
    let map = horizon::bake(&height, a.scale, a.directions, edges, Some(&progress))?;
    let seconds = bar.finish();
    // All the files or none: those written before a failure are removed.
    let mut written: Vec<PathBuf> = Vec::new();
    let mut write_all = || -> Result<()> {
        for (i, img) in map.to_images_16().iter().enumerate() {
            let p = path(&format!("horizon{i}"));
            texmap::image_io::save_png16_atomic(&p, img)?;
            written.push(p);
        }
        let basis = horizon::basis_images(&map.azimuths(), BASIS_SIZE);
        let distances = map.to_distance_images();
        for (what, images) in [("basis", &basis), ("distance", &distances)] {
            for (i, img) in images.iter().enumerate() {
                let p = path(&format!("{what}{i}"));
                crate::args::save_png(&p, img)?;
                written.push(p);
            }
        }
        Ok(())
    };
    if let Err(e) = write_all() {
        for p in &written {
            let _ = std::fs::remove_file(p);
        }
        return Err(e);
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
    let height = a.height.load()?;
    let bar = DelayedBar::new("baking normal map");
    let progress = |done: u64, total: u64| bar.update(done, total);
    let normal = texmap::bake::normal::height_to_normal_map(&height, a.scale, Some(&progress));
    let seconds = bar.finish();
    crate::args::save_png(&a.out, &normal)?;
    eprintln!(
        "wrote {} ({}x{}, {seconds:.2} s)",
        a.out.display(),
        normal.width(),
        normal.height(),
    );
    Ok(())
}
