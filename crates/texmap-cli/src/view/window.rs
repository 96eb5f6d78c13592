//! One open window (`View`): its GPU side, state, input, jobs and
//! statistics together; opening it (and again after a lost device), its
//! events, and one frame step by step (the scene's halves through
//! `texmap::render::Renderer`, the composite, egui on top).

use super::camera::CameraRig;
use super::draw::WindowTargets;
use super::gpu::Gpu;
use super::input::{self, Input};
use super::jobs::{self, Job, Poll};
use super::live_error::LiveError;
use super::live_uv::LiveUv;
use super::reload::ShaderWatch;
use super::script::{self, Script};
use super::state::State;
use super::stats::{self, Stats};
use super::Start;
use anyhow::{anyhow, Result};
use std::time::Instant;
use texmap::gpu::timestamps::GpuTimer;
use texmap::render::{GpuScene, Renderer};
use texmap::scene::{Light, Scene};
use winit::event::WindowEvent;
use winit::event_loop::ActiveEventLoop;

/// How often the window system is asked whether the window is minimised
/// (on X11 no event says so: a window manager unmaps the window and marks
/// it hidden), and how often a minimised window looks again.
const MINIMISED_CHECK: std::time::Duration = std::time::Duration::from_millis(100);
pub const MINIMISED_POLL: std::time::Duration = std::time::Duration::from_millis(250);

/// The viewer in one window.
pub struct View {
    pub gpu: Gpu,
    state: State,
    stats: Stats,
    job: Option<Job>,
    script: Option<Script>,
    frames: u32,
    last_frame: Instant,
    input: Input,
    /// Not minimised or occluded, as far as window events tell.
    visible: bool,
    /// The window system's answer to "minimised?", and when it was asked.
    minimised: (bool, Option<Instant>),
    live: LiveError,
    live_uv: LiveUv,
    /// Draws the live error's evaluation frames (its own attachments).
    eval_renderer: Renderer,
    /// Changes with every scene uploaded (the live error's BVH follows it).
    scene_id: usize,
    shaders: Option<ShaderWatch>,
    backend: texmap::gpu::BackendChoice,
    /// `TEXMAP_VIEW_LOSE_DEVICE_AT=N`: destroys the device before frame N,
    /// once, so that tests can see the viewer open a new one.
    lose_device_at: Option<u32>,
}

impl View {
    pub fn new(event_loop: &ActiveEventLoop, mut start: Start) -> Result<View> {
        let mut gpu = Gpu::new(event_loop, &start)?;
        let script = start.script.take();
        let shaders = ShaderWatch::from_env(&mut gpu.renderers);
        let eval_renderer = Renderer::new(&gpu.ctx);
        let lose_device_at = std::env::var("TEXMAP_VIEW_LOSE_DEVICE_AT")
            .ok()
            .and_then(|v| v.parse().ok());
        Ok(View {
            backend: start.backend,
            lose_device_at,
            live: Default::default(),
            live_uv: Default::default(),
            eval_renderer,
            scene_id: 0,
            shaders,
            state: State::new(&start),
            gpu,
            stats: Stats::default(),
            job: None,
            script,
            frames: 0,
            last_frame: Instant::now(),
            input: Input::default(),
            visible: true,
            minimised: (false, None),
        })
    }

    /// Opens a new device and surface after the old device was lost,
    /// keeping what the user set (scene, techniques, camera, lights, panel)
    /// and a script's frame count; a bake under way carries on.
    pub fn reopen(self, event_loop: &ActiveEventLoop) -> Result<View> {
        let View {
            gpu,
            mut state,
            job,
            script,
            frames,
            input,
            visible,
            scene_id,
            shaders,
            backend,
            lose_device_at,
            ..
        } = self;
        let window = gpu.window.clone();
        // The old surface goes first: a window has one swapchain at a time.
        drop(gpu);
        let mut gpu = Gpu::open(event_loop, window, backend, &state.scene)?;
        if let Some(w) = &shaders {
            w.apply(&mut gpu.renderers);
        }
        let note = "the GPU device was lost; opened a new one";
        eprintln!("view: {note}");
        state.note = Some(note.into());
        Ok(View {
            live: Default::default(),
            live_uv: Default::default(),
            eval_renderer: Renderer::new(&gpu.ctx),
            scene_id,
            shaders,
            state,
            gpu,
            stats: Stats::default(),
            job,
            script,
            frames,
            last_frame: Instant::now(),
            input: input.reopened(),
            visible,
            minimised: (false, None),
            backend,
            lose_device_at,
        })
    }

    /// Handles one event; `Ok(false)` closes the window.
    pub fn on_event(&mut self, event_loop: &ActiveEventLoop, event: WindowEvent) -> Result<bool> {
        let response = self
            .gpu
            .egui_state
            .on_window_event(&self.gpu.window, &event);
        let ui_has_pointer = self.gpu.egui.egui_wants_pointer_input() || response.consumed;
        let ui_has_keys = self.gpu.egui.egui_wants_keyboard_input();
        match event {
            WindowEvent::CloseRequested => return Ok(false),
            WindowEvent::Resized(size) => {
                self.visible = size.width > 0 && size.height > 0;
                self.gpu.resize(size.width, size.height);
            }
            WindowEvent::Occluded(occluded) => self.visible = !occluded,
            WindowEvent::DroppedFile(path) => {
                if let Some(scene) = input::dropped(path, &mut self.state) {
                    self.replace_scene(scene, true);
                }
            }
            WindowEvent::RedrawRequested => {
                if !self.shown() {
                    return Ok(true);
                }
                return self.frame(event_loop);
            }
            event => self.input.on_event(
                event,
                ui_has_pointer,
                ui_has_keys,
                &mut self.state,
                self.gpu.size(),
            ),
        }
        Ok(true)
    }

    /// Whether frames are worth drawing: visible by the window events, and
    /// not minimised (asked of the window system at most every
    /// MINIMISED_CHECK: on X11 a property read, a round trip).
    pub fn shown(&mut self) -> bool {
        if !self.visible {
            return false;
        }
        let (minimised, asked) = self.minimised;
        if asked.is_some_and(|t| t.elapsed() < MINIMISED_CHECK) {
            return !minimised;
        }
        let minimised = self.gpu.window.is_minimized() == Some(true);
        self.minimised = (minimised, Some(Instant::now()));
        !minimised
    }

    /// Puts `scene` on the GPU; `reframe` also moves the camera to it.
    fn replace_scene(&mut self, scene: Scene, reframe: bool) {
        match GpuScene::upload(&self.gpu.ctx, &self.gpu.renderers[0], &scene) {
            Ok(g) => {
                self.gpu.scene = g;
                self.scene_id += 1;
                if reframe {
                    let (w, h) = self.gpu.size();
                    self.state.rig =
                        CameraRig::new(scene.opening_camera(w as f32 / h.max(1) as f32));
                    self.state.lights = if scene.lights.is_empty() {
                        vec![Light::default_sun()]
                    } else {
                        scene.lights.clone()
                    };
                    self.state.material = 0;
                }
                self.state.scene = scene;
                self.state.message = None;
            }
            Err(e) => self.state.message = Some(format!("upload: {e}")),
        }
    }

    /// Starts baking what a configuration's technique needs, if the scene
    /// lacks it and no bake is running.
    fn bake_if_needed(&mut self) {
        if self.job.is_some() {
            return;
        }
        self.job = Job::bake_if_needed(&self.state, &self.gpu.scene, self.scene_id);
    }

    fn poll_job(&mut self) {
        let Some(job) = &self.job else {
            return;
        };
        match job.poll(self.scene_id, self.state.scene_dirty) {
            Poll::Running => {}
            Poll::Stale => self.job = None,
            Poll::Baked(scene) => {
                self.job = None;
                self.replace_scene(scene, false);
            }
            Poll::Failed(e) => {
                self.job = None;
                self.state.message = Some(e);
            }
        }
    }

    /// Reloads the shaders when a file under `TEXMAP_SHADER_DIR` changed
    /// (checked twice a second); a compile error is shown and the last good
    /// pipelines keep drawing.
    fn watch_shaders(&mut self) {
        let Some(w) = &mut self.shaders else {
            return;
        };
        match w.reload_if_changed(&mut self.gpu.renderers, &self.gpu.ctx) {
            None => {}
            Some(Ok(n)) => {
                self.state.message = None;
                self.state.note = Some(format!("reloaded {n} shaders"));
            }
            Some(Err(e)) => {
                self.state.message = Some(format!(
                    "shader reload failed, keeping the last good shaders: {e}"
                ))
            }
        }
    }

    fn frame(&mut self, event_loop: &ActiveEventLoop) -> Result<bool> {
        if self.lose_device_if_due() {
            return Ok(true);
        }
        let now = Instant::now();
        self.advance(now);
        let size = self.gpu.size();
        let Some(surface_texture) = self.gpu.acquire()? else {
            return Ok(true);
        };
        let script_done = self
            .script
            .as_ref()
            .is_some_and(|s| self.frames + 1 >= s.frames);
        let capture = (self.state.want_window_shot || script_done)
            .then(|| script::capture_target(&self.gpu.ctx, self.gpu.config.format, size));
        let timed = stats::timed(self.frames);
        let views = self.gpu.draw_scene(
            &mut self.state,
            &mut self.stats.passes,
            &surface_texture,
            capture.is_some(),
            timed,
        );
        let lead_ms = now.elapsed().as_secs_f64() * 1e3;
        self.after_scene();

        // The UI.
        let ui_start = Instant::now();
        let ui = self.run_ui(size);
        let targets = WindowTargets {
            surface: &surface_texture,
            views: views.as_ref(),
            capture: capture.as_ref(),
            size,
        };
        let (timer, ui_cpu_ms) =
            self.gpu
                .draw_window(&mut self.state, targets, ui, timed, ui_start);
        let versus = self.script.as_ref().is_some_and(|s| s.versus_render);
        let (idle_ms, present_ms) = self.gpu.present(surface_texture, versus, now);
        let frame_ms = self.record_times(now, ui_cpu_ms, timer.as_ref());
        if versus {
            let (render_ms, render) = self.time_render()?;
            self.stats.versus.push(script::Round {
                view_ms: frame_ms,
                view_lead_ms: lead_ms,
                view_gpu_ms: idle_ms - lead_ms,
                present_ms,
                render_ms,
                render,
            });
        }

        if let Some(t) = capture {
            self.save_capture(&t, script_done)?;
        }
        if script_done {
            self.finish_script()?;
            event_loop.exit();
            return Ok(false);
        }
        Ok(true)
    }

    /// `TEXMAP_VIEW_LOSE_DEVICE_AT`: destroys the device before its frame,
    /// once; true when it did (the frame is skipped).
    fn lose_device_if_due(&mut self) -> bool {
        if self.lose_device_at != Some(self.frames) {
            return false;
        }
        self.lose_device_at = None;
        self.gpu.ctx.device.destroy();
        let _ = self.gpu.ctx.device.poll(wgpu::PollType::Poll);
        true
    }

    /// Before a frame begun at `now` draws: the camera flown by the keys
    /// held, a bake's result taken, a dirty scene uploaded again, a bake
    /// started where one is needed, and the shaders reloaded where they
    /// changed.
    fn advance(&mut self, now: Instant) {
        let dt = (now - self.last_frame).as_secs_f32().min(0.25);
        self.last_frame = now;
        self.state.rig.fly(self.input.keys, dt);
        self.poll_job();
        if self.state.scene_dirty {
            self.state.scene_dirty = false;
            self.replace_scene(self.state.scene.clone(), false);
        }
        self.bake_if_needed();
        self.watch_shaders();
    }

    /// After the halves are drawn: GPU errors shown, the live scores kept
    /// up, and a bare screenshot saved where one was asked for.
    fn after_scene(&mut self) {
        self.stats.timestamps = self.gpu.ctx.features.timestamp_query;
        if let Err(e) = self.gpu.ctx.take_errors() {
            self.state.message = Some(e.to_string());
        }
        if self.state.live_error {
            jobs::update_live_error(
                &mut self.live,
                &mut self.eval_renderer,
                &self.gpu,
                &mut self.state,
                self.scene_id,
            );
        }
        if self.state.live_uv {
            jobs::update_live_uv(
                &mut self.live_uv,
                &mut self.eval_renderer,
                &self.gpu,
                &self.state,
                self.scene_id,
            );
        }
        if self.state.want_bare_shot {
            self.state.want_bare_shot = false;
            self.bare_screenshot();
        }
    }

    /// egui's pass for a window of `size`: the panel, the overlay (with a
    /// bake's progress) and any dialog.
    fn run_ui(&mut self, size: (u32, u32)) -> super::draw::UiOutput {
        let max_dim = self.gpu.ctx.max_texture_dim();
        let progress = self.job.as_ref().map(Job::progress);
        let overlay = self
            .stats
            .overlay_lines(&self.state, &self.live, &self.live_uv);
        let state = &mut self.state;
        self.gpu.run_ui(size, |ui| {
            super::ui::draw_ui(ui, state, max_dim, progress.as_ref(), &overlay);
        })
    }

    /// Keeps the times of the frame begun at `now` (the UI's CPU ms, the
    /// timer's composite and UI GPU ms) and counts it; returns its ms.
    fn record_times(&mut self, now: Instant, ui_cpu_ms: f64, timer: Option<&GpuTimer>) -> f64 {
        Stats::push(&mut self.stats.ui_ms, ui_cpu_ms);
        if let Some(t) = timer {
            if let Ok(&[compose, ui]) = t.read_intervals_ms(&self.gpu.ctx).as_deref() {
                self.stats.push_ui_gpu(self.frames, compose, ui);
            }
        }
        let frame_ms = now.elapsed().as_secs_f64() * 1e3;
        Stats::push(&mut self.stats.frame_ms, frame_ms);
        self.frames += 1;
        frame_ms
    }

    /// Saves the window's capture `t`: a script's screenshot when
    /// `script_done` (a failure is the run's error), else an F12 one.
    fn save_capture(&mut self, t: &wgpu::Texture, script_done: bool) -> Result<()> {
        self.state.want_window_shot = false;
        let img = script::read_capture(&self.gpu.ctx, t)?;
        let path = match &self.script {
            Some(s) if script_done => s.path.clone(),
            _ => script::default_path("window"),
        };
        match crate::args::save_png(&path, &img) {
            Ok(()) => {
                eprintln!("wrote {}", path.display());
                self.state.note = Some(format!("wrote {}", path.display()));
            }
            Err(e) if script_done => return Err(e),
            Err(e) => self.state.message = Some(e.to_string()),
        }
        Ok(())
    }

    /// The end of a scripted run: the bare view saved where asked for, the
    /// summary reported; an error still shown fails the run.
    fn finish_script(&mut self) -> Result<()> {
        if let Some(path) = self.script.as_ref().and_then(|s| s.bare_path.clone()) {
            let img = self.gpu.bare_image(&self.state)?;
            crate::args::save_png(&path, &img)?;
            eprintln!("wrote {}", path.display());
        }
        self.stats.report_script(
            self.frames,
            &self.state,
            &self.live,
            &self.live_uv,
            self.gpu.size(),
        );
        if let Some(m) = &self.state.message {
            return Err(anyhow!("{m}"));
        }
        Ok(())
    }

    /// Wall time of one `render` of the left view at the window's size,
    /// offscreen and read back as `texmap render` draws (without the PNG),
    /// and its phases.
    fn time_render(&mut self) -> Result<(f64, texmap::render::RenderPhases)> {
        let s = self.state.settings(0, self.gpu.size(), false);
        let start = Instant::now();
        let out = self
            .eval_renderer
            .render(&self.gpu.ctx, &self.gpu.scene, &s)?;
        Ok((start.elapsed().as_secs_f64() * 1e3, out.phases))
    }

    /// Renders half 0 at the bare-screenshot size, without UI, and saves it.
    fn bare_screenshot(&mut self) {
        let path = script::default_path("view");
        let r = self
            .gpu
            .bare_image(&self.state)
            .and_then(|img| crate::args::save_png(&path, &img));
        match r {
            Ok(()) => self.state.note = Some(format!("wrote {}", path.display())),
            Err(e) => self.state.message = Some(format!("screenshot: {e}")),
        }
    }
}
