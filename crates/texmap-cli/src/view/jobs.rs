//! Work beside the frames: bakes on a worker thread, whose progress the UI
//! shows instead of freezing (`Job`), and the live scores kept up with the
//! view (the shadows' reference traced on a worker, the UVs' reference
//! drawn when the view changes).

use super::gpu::Gpu;
use super::live_error::LiveError;
use super::live_uv::LiveUv;
use super::state::State;
use std::sync::{mpsc, Arc, Mutex};
use texmap::render::{GpuScene, Renderer};
use texmap::scene::Scene;

/// Background work the UI shows progress for instead of freezing.
pub enum Job {
    /// Baking the maps a technique needs; the scene comes back with them.
    Bake {
        what: String,
        /// The scene id it was started for: a scene replaced meanwhile
        /// (a dropped file or image) makes its result stale.
        scene_id: usize,
        progress: Arc<Mutex<f32>>,
        done: mpsc::Receiver<std::result::Result<Scene, String>>,
    },
}

/// Where a job stands.
pub enum Poll {
    Running,
    /// Finished for a scene since replaced: dropped.
    Stale,
    /// Baked: the scene to put on the GPU.
    Baked(Scene),
    /// Failed, with the message to show.
    Failed(String),
}

impl Job {
    /// A bake of what a configuration's technique needs, started on a
    /// worker thread, if `scene` lacks it (`scene_id`: the uploaded scene's).
    pub fn bake_if_needed(state: &State, scene: &GpuScene, scene_id: usize) -> Option<Job> {
        let halves = if state.compare { 2 } else { 1 };
        for i in 0..halves {
            let t = state.configs[i].surface;
            if scene.check_needs(t).is_ok() {
                continue;
            }
            let mut scene = state.scene.clone();
            let progress = Arc::new(Mutex::new(0.0f32));
            let shared = progress.clone();
            let (tx, rx) = mpsc::channel();
            std::thread::spawn(move || {
                let report = |_: &str, done: u64, total: u64| {
                    *shared.lock().unwrap_or_else(|e| e.into_inner()) =
                        done as f32 / total.max(1) as f32;
                };
                let cache = texmap::surface::at_load::cache_dir();
                let r = texmap::surface::at_load::bake_missing(
                    &mut scene,
                    t,
                    cache.as_deref(),
                    &report,
                )
                .map(|_| scene)
                .map_err(|e| e.to_string());
                let _ = tx.send(r);
            });
            return Some(Job::Bake {
                what: format!("baking {} maps", t.name()),
                scene_id,
                progress,
                done: rx,
            });
        }
        None
    }

    /// Takes the job's result if it is there. `scene_id`: the scene uploaded
    /// now; `scene_dirty`: it is about to be replaced.
    pub fn poll(&self, scene_id: usize, scene_dirty: bool) -> Poll {
        let Job::Bake {
            done,
            scene_id: started_for,
            ..
        } = self;
        let stale = *started_for != scene_id || scene_dirty;
        match done.try_recv() {
            // Baked for a scene since replaced: dropped, and baked again
            // for the new one if it needs it.
            Ok(Ok(_)) if stale => Poll::Stale,
            Ok(Ok(scene)) => Poll::Baked(scene),
            Ok(Err(e)) => Poll::Failed(e),
            Err(mpsc::TryRecvError::Empty) => Poll::Running,
            Err(mpsc::TryRecvError::Disconnected) => {
                Poll::Failed("the bake stopped without a result".into())
            }
        }
    }

    /// What the progress bar shows: the work and its share done.
    pub fn progress(&self) -> (String, f32) {
        let Job::Bake { what, progress, .. } = self;
        (
            what.clone(),
            *progress.lock().unwrap_or_else(|e| e.into_inner()),
        )
    }
}

/// Traces the reference for the current view on a worker thread, and
/// scores the left configuration's shadows once it is there (an error is
/// left in `state`). `scene_id`: the uploaded scene's.
pub fn update_live_error(
    live: &mut LiveError,
    eval_renderer: &mut Renderer,
    gpu: &Gpu,
    state: &mut State,
    scene_id: usize,
) {
    let (w, h) = gpu.size();
    let size = (
        (w / super::live_error::SCALE).max(16),
        (h / super::live_error::SCALE).max(16),
    );
    let (Some(light), Some(_)) = (state.lights.first(), state.configs[0].shadow) else {
        return;
    };
    let key = super::live_error::Key {
        camera: state.rig.camera(),
        light: *light,
        size,
        scene_id,
    };
    live.request(&state.scene, key);
    let config = state.configs[0].clone();
    let Some((traced, reference)) = live.unscored(&config) else {
        return;
    };
    let mut s = state.settings(0, size, false);
    s.camera = traced.camera;
    s.lights[0] = traced.light;
    match texmap::eval::shadow::score_frame(&gpu.ctx, eval_renderer, &gpu.scene, &s, &reference) {
        Ok(row) => live.last = Some((traced, config, row)),
        Err(e) => state.message = Some(format!("live error: {e}")),
    }
}

/// Scores the left configuration's UVs against the displaced geometry
/// when the view changed. `scene_id`: the uploaded scene's.
pub fn update_live_uv(
    live_uv: &mut LiveUv,
    eval_renderer: &mut Renderer,
    gpu: &Gpu,
    state: &State,
    scene_id: usize,
) {
    let (w, h) = gpu.size();
    let size = (
        (w / super::live_error::SCALE).max(16),
        (h / super::live_error::SCALE).max(16),
    );
    let key = super::live_uv::Key {
        camera: state.rig.camera(),
        size,
        config: state.configs[0].clone(),
        scene_id,
        height_scale: state.height_scale,
    };
    let s = state.settings(0, size, false);
    let builtin = state.builtin.as_ref().map(|(k, p)| (*k, p));
    live_uv.update(
        &gpu.ctx,
        eval_renderer,
        (&state.scene, &gpu.scene),
        builtin,
        &s,
        key,
    );
}
