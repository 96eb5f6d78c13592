//! Scripted runs: wait until every bake and pipeline is ready, then draw N
//! frames and save a screenshot, or time methods in turn; exit non-zero on
//! a pipeline error (a shader that no longer composes, say).

use crate::methods::Method;
use bevy::prelude::*;
use bevy::render::render_resource::{CachedPipelineState, PipelineCache, PipelineDescriptor};
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use bevy::shader::ShaderCacheError;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use texmap_bevy::{Bakes, PREPASS_SHADER};

/// Pipelines of the render world, as the main world sees them.
#[derive(Resource, Clone, Default)]
pub struct PipelineWatch(Arc<Mutex<PipelineReport>>);

#[derive(Clone, Debug, Default)]
pub struct PipelineReport {
    pub total: usize,
    pub pending: usize,
    pub errors: Vec<String>,
    /// Prepass pipelines (depth prepass, shadow maps) that run texmap's
    /// prepass shader and write the displaced depth.
    pub displaced_prepasses: usize,
}

/// Render-world system: counts pipelines still compiling and the errors.
pub fn report_pipelines(cache: Res<PipelineCache>, watch: Res<PipelineWatch>) {
    let mut r = PipelineReport::default();
    for p in cache.pipelines() {
        r.total += 1;
        if let PipelineDescriptor::RenderPipelineDescriptor(d) = &p.descriptor {
            let displaced = d.fragment.as_ref().is_some_and(|f| {
                f.shader == PREPASS_SHADER && f.shader_defs.contains(&"TEXMAP_WRITE_DEPTH".into())
            });
            r.displaced_prepasses += usize::from(displaced);
        }
        match &p.state {
            CachedPipelineState::Queued | CachedPipelineState::Creating(_) => r.pending += 1,
            // Retried by Bevy once its shaders have loaded.
            CachedPipelineState::Err(
                ShaderCacheError::ShaderNotLoaded(_)
                | ShaderCacheError::ShaderImportNotYetAvailable,
            ) => r.pending += 1,
            CachedPipelineState::Err(e) => r.errors.push(e.to_string()),
            CachedPipelineState::Ok(_) => {}
        }
    }
    *watch.0.lock().unwrap() = r;
}

/// Longest wait for bakes and pipelines.
const READY_TIMEOUT: Duration = Duration::from_secs(900);
/// Frames everything must stay ready before a scripted frame counts.
const SETTLE_FRAMES: u32 = 3;

/// Where a scripted run is.
#[derive(Resource)]
pub struct Script {
    started: Instant,
    settled: u32,
    /// Frames drawn since ready (the screenshot run).
    drawn: u32,
    frames: Option<u32>,
    screenshot: Option<PathBuf>,
    shot_taken: bool,
    compare: Option<Compare>,
}

struct Compare {
    order: Vec<Method>,
    step: usize,
    steps: usize,
    frames_per: u32,
    recorded: Vec<Vec<f64>>,
}

impl Script {
    pub fn new(args: &crate::args::Args) -> Script {
        let compare = (!args.compare.is_empty()).then(|| Compare {
            order: args.compare.clone(),
            step: 0,
            steps: args.compare.len() * args.rounds as usize,
            frames_per: args.frames_per,
            recorded: vec![Vec::new(); args.compare.len()],
        });
        Script {
            started: Instant::now(),
            settled: 0,
            drawn: 0,
            frames: args.frames,
            screenshot: args.screenshot.clone(),
            shot_taken: false,
            compare,
        }
    }

    fn scripted(&self) -> bool {
        self.frames.is_some() || self.compare.is_some()
    }
}

/// Whether bakes and pipelines are done; exits on a pipeline error or
/// after READY_TIMEOUT.
fn ready(
    watch: &PipelineWatch,
    bakes: &Bakes,
    started: Instant,
    exit: &mut MessageWriter<AppExit>,
) -> bool {
    let r = watch.0.lock().unwrap().clone();
    if !r.errors.is_empty() {
        for e in &r.errors {
            eprintln!(
                "parallax_demo: pipeline error: {}",
                e.lines().next().unwrap_or("")
            );
            eprintln!("{e}");
        }
        exit.write(AppExit::error());
        return false;
    }
    if started.elapsed() > READY_TIMEOUT {
        eprintln!(
            "parallax_demo: not ready after {} s ({} pipelines of {} compiling, bakes {})",
            READY_TIMEOUT.as_secs(),
            r.pending,
            r.total,
            if bakes.busy() { "running" } else { "done" }
        );
        exit.write(AppExit::error());
        return false;
    }
    r.total > 0 && r.pending == 0 && !bakes.busy()
}

pub fn run_script(
    mut script: ResMut<Script>,
    mut current: ResMut<crate::Current>,
    watch: Res<PipelineWatch>,
    bakes: Res<Bakes>,
    time: Res<Time<Real>>,
    mut commands: Commands,
    mut exit: MessageWriter<AppExit>,
) {
    if !script.scripted() {
        return;
    }
    let started = script.started;
    if !ready(&watch, &bakes, started, &mut exit) {
        script.settled = 0;
        return;
    }
    if script.settled < SETTLE_FRAMES {
        script.settled += 1;
        return;
    }
    if let Some(c) = script.compare.as_mut() {
        let i = c.step % c.order.len();
        if current.0 != c.order[i] {
            current.0 = c.order[i];
            script.settled = 0;
            return;
        }
        c.recorded[i].push(time.delta_secs_f64() * 1e3);
        if c.recorded[i].len() as u32 >= c.frames_per * (c.step / c.order.len() + 1) as u32 {
            c.step += 1;
            if c.step == c.steps {
                print_times(c);
                report(&watch);
                exit.write(AppExit::Success);
            }
        }
        return;
    }
    script.drawn += 1;
    let frames = script.frames.unwrap_or(0);
    if script.drawn < frames || script.shot_taken {
        return;
    }
    report(&watch);
    match script.screenshot.clone() {
        None => {
            exit.write(AppExit::Success);
        }
        Some(path) => {
            script.shot_taken = true;
            commands.spawn(Screenshot::primary_window()).observe(
                move |shot: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>| match save(
                    &shot.image,
                    &path,
                ) {
                    Ok(()) => {
                        eprintln!("parallax_demo: wrote {}", path.display());
                        exit.write(AppExit::Success);
                    }
                    Err(e) => {
                        eprintln!("parallax_demo: {}: {e}", path.display());
                        exit.write(AppExit::error());
                    }
                },
            );
        }
    }
}

/// One line on stderr about the pipelines, for tests.
fn report(watch: &PipelineWatch) {
    let r = watch.0.lock().unwrap().clone();
    eprintln!(
        "parallax_demo: {} pipelines, {} prepasses with displaced depth",
        r.total, r.displaced_prepasses
    );
}

/// Writes the screenshot as RGB8, to a temporary file first.
fn save(image: &Image, path: &std::path::Path) -> Result<(), String> {
    let rgb = image
        .clone()
        .try_into_dynamic()
        .map_err(|e| e.to_string())?
        .to_rgb8();
    let rgba = texmap::maps::RgbaImage::from_fn(rgb.width(), rgb.height(), |x, y| {
        let p = rgb.get_pixel(x, y).0;
        image::Rgba([p[0], p[1], p[2], 255])
    });
    texmap::image_io::save_png_atomic(path, &rgba).map_err(|e| e.to_string())
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// The interleaved frame times, one line a method, on stdout.
fn print_times(c: &Compare) {
    println!("method          median ms    p10 ms    p90 ms  frames  vs first");
    let mut first = None;
    for (m, times) in c.order.iter().zip(&c.recorded) {
        let mut t = times.clone();
        t.sort_by(f64::total_cmp);
        let median = percentile(&t, 0.5);
        let base = *first.get_or_insert(median);
        println!(
            "{:<14} {median:>10.1} {:>9.1} {:>9.1} {:>7} {:>9.2}",
            m.name(),
            percentile(&t, 0.1),
            percentile(&t, 0.9),
            t.len(),
            median / base
        );
    }
}
