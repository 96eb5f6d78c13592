//! The window: winit events, the GPU objects, and one frame (the scene's
//! halves through `texmap::render::Renderer`, the composite, egui on top).

use super::camera::{CameraRig, MoveKeys, RigMode};
use super::compose::{ComposeInput, Composer};
use super::panel_cache::{self, PanelCache};
use super::panels::{self, Config};
use super::script::{self, Script};
use super::{NoDisplay, PanelChoice, Start};
use anyhow::{anyhow, Result};
use std::path::PathBuf;
use std::sync::{mpsc, Arc, Mutex};
use std::time::Instant;
use texmap::gpu::GpuContext;
use texmap::render::{DebugView, GpuScene, RenderSettings, Renderer};
use texmap::scene::{BuiltinParams, BuiltinScene, Light, Scene};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{KeyCode, ModifiersState, PhysicalKey};
use winit::window::{Window, WindowId};

/// The format the scene's halves are drawn in where the surface has no sRGB
/// view (then always composited).
const SCENE_FORMAT: wgpu::TextureFormat = texmap::render::COLOR_FORMAT;
/// GPU timestamps are written on the first TIMED_FIRST frames (the first
/// builds pipelines) and then on one frame in TIMED_EVERY, and the overlay
/// shows the latest: on lavapipe each timestamp waits for the work
/// recorded before it, which cost about 2% of the frame rate when every
/// frame was timed (`--versus-render`, 0.98 against 1.00).
const TIMED_FIRST: u32 = 3;
const TIMED_EVERY: u32 = 8;

/// How often the window system is asked whether the window is minimised
/// (on X11 no event says so: a window manager unmaps the window and marks
/// it hidden), and how often a minimised window looks again.
const MINIMISED_CHECK: std::time::Duration = std::time::Duration::from_millis(100);
const MINIMISED_POLL: std::time::Duration = std::time::Duration::from_millis(250);

/// The timings overlay's width, in points (its lines wrap).
const OVERLAY_WIDTH: f32 = 380.0;
/// Frame times kept for the overlay's medians.
const HISTORY: usize = 60;

pub fn run(start: Start) -> Result<()> {
    let event_loop = EventLoop::new().map_err(|e| NoDisplay(first_line(&e.to_string())))?;
    event_loop.set_control_flow(ControlFlow::Wait);
    let mut app = App {
        start: Some(start),
        view: None,
        result: Ok(()),
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| anyhow!("event loop: {e}"))?;
    app.result
}

fn first_line(s: &str) -> String {
    // winit's messages carry a source path before the reason.
    let s = s.rsplit(": ").next().unwrap_or(s);
    s.lines().next().unwrap_or(s).trim().to_string()
}

struct App {
    start: Option<Start>,
    view: Option<View>,
    result: Result<()>,
}

/// Background work the UI shows progress for instead of freezing.
enum Job {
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

/// The GPU side of the window.
struct Gpu {
    window: Arc<Window>,
    instance: wgpu::Instance,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    ctx: GpuContext,
    egui: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    /// The side panel's image, where the surface takes copies.
    panel_cache: Option<PanelCache>,
    composer: Composer,
    /// The format the scene is drawn in: the sRGB view of the surface's
    /// format where the surface offers one, so that a single view is drawn
    /// straight into the surface without a composite.
    scene_format: wgpu::TextureFormat,
    direct: bool,
    renderers: [Renderer; 2],
    scene: GpuScene,
    /// The halves' images at the window's size.
    images: Option<((u32, u32), [wgpu::Texture; 2])>,
}

/// Measured costs, for the overlay.
#[derive(Default)]
struct Stats {
    frame_ms: Vec<f64>,
    /// `--versus-render`: the viewer's frame beside `render`'s, per round.
    versus: Vec<script::Round>,
    /// egui's CPU time: layout, tessellation, uploads.
    ui_ms: Vec<f64>,
    /// GPU time of the composite and of egui's pass, where timestamps can
    /// be written inside encoders.
    compose_gpu_ms: Vec<f64>,
    ui_gpu_ms: Vec<f64>,
    /// The UI's GPU times are still those of the first TIMED_FIRST frames,
    /// which build pipelines and first draw the panel's cache; the first
    /// later time replaces them.
    ui_gpu_warming: bool,
    /// Per half: the last frame's GPU ms by pass.
    passes: [Vec<(&'static str, f64)>; 2],
    timestamps: bool,
}

impl Stats {
    fn push(v: &mut Vec<f64>, x: f64) {
        if v.len() == HISTORY {
            v.remove(0);
        }
        v.push(x);
    }
}

/// What the user controls.
pub struct State {
    /// Where the side panel was drawn in the last UI pass (points).
    pub panel_rect: Option<egui::Rect>,
    pub scene: Scene,
    pub configs: [Config; 2],
    pub compare: bool,
    /// Divider position, a share of the width.
    pub divider: f32,
    pub rig: CameraRig,
    pub lights: Vec<Light>,
    /// The light the controls and Ctrl-drag move (the first casts the
    /// shadows).
    pub light: usize,
    pub shadowed: bool,
    pub height_scale: Option<f32>,
    pub msaa: u32,
    pub debug_view: DebugView,
    pub show_shadow_maps: bool,
    /// Score the left view's shadows against a ray-traced reference.
    pub live_error: bool,
    /// Score the left view's UVs against the displaced geometry.
    pub live_uv: bool,
    /// The scene's kind and parameters while it is a built-in one as
    /// loaded (the live UV error's reference follows them).
    pub builtin: Option<(BuiltinScene, BuiltinParams)>,
    pub panel: PanelChoice,
    /// The panel Tab brings back.
    pub hidden_panel: PanelChoice,
    pub overlay: bool,
    /// Material a dropped image goes on.
    pub material: usize,
    /// A dropped image waiting to be told what it is.
    pub dropped_image: Option<PathBuf>,
    /// The last error, shown until the next one or a fix.
    pub message: Option<String>,
    /// The last notice (a file written).
    pub note: Option<String>,
    /// `scene` changed (a dropped image): upload it again.
    pub scene_dirty: bool,
    pub bare_size: (u32, u32),
    pub want_window_shot: bool,
    pub want_bare_shot: bool,
}

struct View {
    gpu: Gpu,
    state: State,
    stats: Stats,
    job: Option<Job>,
    script: Option<Script>,
    frames: u32,
    last_frame: Instant,
    keys: MoveKeys,
    modifiers: ModifiersState,
    cursor: Option<(f32, f32)>,
    buttons: [bool; 3],
    dragging_divider: bool,
    /// Not minimised or occluded, as far as window events tell.
    visible: bool,
    /// The window system's answer to "minimised?", and when it was asked.
    minimised: (bool, Option<Instant>),
    live: super::live_error::LiveError,
    live_uv: super::live_uv::LiveUv,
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

/// `TEXMAP_SHADER_DIR`: the WGSL sources polled for changes.
struct ShaderWatch {
    dir: PathBuf,
    stamp: Option<std::time::SystemTime>,
    checked: Instant,
}

impl ShaderWatch {
    /// Newest modification time of the `.wgsl` files under `dir`, at any
    /// depth (filters sit in `shadow/filters/`).
    fn newest(dir: &std::path::Path) -> Option<std::time::SystemTime> {
        let mut newest = None;
        for entry in std::fs::read_dir(dir).ok()?.flatten() {
            let path = entry.path();
            let t = if path.is_dir() {
                Self::newest(&path)
            } else if path.extension().is_some_and(|e| e == "wgsl") {
                entry.metadata().and_then(|m| m.modified()).ok()
            } else {
                None
            };
            newest = newest.max(t);
        }
        newest
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        let Some(start) = self.start.take() else {
            return;
        };
        match View::new(event_loop, start) {
            Ok(v) => {
                v.gpu.window.request_redraw();
                self.view = Some(v);
            }
            Err(e) => {
                self.result = Err(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(view) = self.view.as_mut() else {
            return;
        };
        match view.on_event(event_loop, event) {
            Ok(true) if view.gpu.ctx.is_lost() => {
                let view = self.view.take().expect("checked above");
                match view.reopen(event_loop) {
                    Ok(v) => {
                        v.gpu.window.request_redraw();
                        self.view = Some(v);
                    }
                    Err(e) => {
                        self.result = Err(e.context("reopening the GPU device after it was lost"));
                        event_loop.exit();
                    }
                }
            }
            Ok(true) => {}
            Ok(false) => event_loop.exit(),
            Err(e) => {
                self.result = Err(e);
                event_loop.exit();
            }
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        // Draw continuously while shown (the overlay's frame time is the
        // point); minimised or occluded, wait for events without spinning,
        // and look again now and then for a restore no event announces.
        if let Some(v) = &mut self.view {
            if v.shown() {
                v.gpu.window.request_redraw();
                event_loop.set_control_flow(ControlFlow::Wait);
            } else {
                event_loop
                    .set_control_flow(ControlFlow::WaitUntil(Instant::now() + MINIMISED_POLL));
            }
        }
    }
}

impl Gpu {
    fn new(event_loop: &ActiveEventLoop, start: &Start) -> Result<Gpu> {
        let attrs = Window::default_attributes()
            .with_title("texmap view")
            .with_inner_size(winit::dpi::PhysicalSize::new(start.size.0, start.size.1));
        let window = Arc::new(
            event_loop
                .create_window(attrs)
                .map_err(|e| NoDisplay(first_line(&e.to_string())))?,
        );
        Self::open(event_loop, window, start.backend, &start.scene)
    }

    /// The instance, device, surface and renderers for `window`, with
    /// `scene` uploaded.
    fn open(
        event_loop: &ActiveEventLoop,
        window: Arc<Window>,
        backend: texmap::gpu::BackendChoice,
        scene: &Scene,
    ) -> Result<Gpu> {
        let mut desc = wgpu::InstanceDescriptor::new_with_display_handle(Box::new(
            event_loop.owned_display_handle(),
        ));
        desc.backends = match backend {
            texmap::gpu::BackendChoice::Vulkan => wgpu::Backends::VULKAN,
            texmap::gpu::BackendChoice::Gl => wgpu::Backends::GL,
            texmap::gpu::BackendChoice::Auto => {
                wgpu::Backends::from_env().unwrap_or(wgpu::Backends::VULKAN | wgpu::Backends::GL)
            }
        };
        desc.flags = wgpu::InstanceFlags::VALIDATION.with_env();
        let instance = wgpu::Instance::new(desc);
        let surface = instance.create_surface(window.clone())?;
        let ctx = GpuContext::for_surface(&instance, &surface)?;
        log::info!("adapter: {}", ctx.summary);
        let size = window.inner_size();
        let caps = surface.get_capabilities(&ctx.adapter);
        let format = egui_wgpu::preferred_framebuffer_format(&caps.formats)
            .map_err(|e| anyhow!("surface: {e}"))?;
        let mut config = surface
            .get_default_config(&ctx.adapter, size.width.max(1), size.height.max(1))
            .ok_or_else(|| anyhow!("surface: the adapter cannot present to this window"))?;
        config.format = format;
        config.usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let copies = caps.usages.contains(wgpu::TextureUsages::COPY_DST);
        if copies {
            config.usage |= wgpu::TextureUsages::COPY_DST;
        }
        let srgb = format.add_srgb_suffix();
        let direct = srgb != format && ctx.adapter.get_info().backend != wgpu::Backend::Gl;
        if direct {
            config.view_formats = vec![srgb];
        }
        let scene_format = if direct { srgb } else { SCENE_FORMAT };
        config.present_mode = wgpu::PresentMode::AutoNoVsync;
        surface.configure(&ctx.device, &config);
        let egui = egui::Context::default();
        let egui_state = egui_winit::State::new(
            egui.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            window.theme(),
            Some(ctx.max_texture_dim() as usize),
        );
        let egui_renderer =
            egui_wgpu::Renderer::new(&ctx.device, format, egui_wgpu::RendererOptions::default());
        let panel_cache = copies.then(|| PanelCache::new(&ctx.device, format));
        let composer = Composer::new(&ctx, format);
        let renderers = [Renderer::new(&ctx), Renderer::new(&ctx)];
        let scene = GpuScene::upload(&ctx, &renderers[0], scene)?;
        Ok(Gpu {
            window,
            instance,
            surface,
            config,
            ctx,
            egui,
            egui_state,
            egui_renderer,
            panel_cache,
            composer,
            scene_format,
            direct,
            renderers,
            scene,
            images: None,
        })
    }

    fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    fn resize(&mut self, w: u32, h: u32) {
        if w == 0 || h == 0 {
            return;
        }
        self.config.width = w;
        self.config.height = h;
        self.surface.configure(&self.ctx.device, &self.config);
    }

    /// A lost surface is made again from the window.
    fn recreate_surface(&mut self) -> Result<()> {
        self.surface = self.instance.create_surface(self.window.clone())?;
        self.surface.configure(&self.ctx.device, &self.config);
        Ok(())
    }

    fn images(&mut self) -> [wgpu::TextureView; 2] {
        let size = self.size();
        if self.images.as_ref().map(|i| i.0) != Some(size) {
            let make = |label| {
                self.ctx.device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size.0,
                        height: size.1,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: self.scene_format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                        | wgpu::TextureUsages::TEXTURE_BINDING,
                    view_formats: &[],
                })
            };
            self.images = Some((
                size,
                [make("viewer left image"), make("viewer right image")],
            ));
        }
        let imgs = &self.images.as_ref().expect("just made").1;
        [0, 1].map(|i| imgs[i].create_view(&Default::default()))
    }
}

impl State {
    fn new(start: &Start) -> State {
        State {
            panel_rect: None,
            scene: start.scene.clone(),
            configs: start.configs.clone(),
            compare: start.compare,
            divider: 0.5,
            rig: CameraRig::new(start.camera),
            lights: start.lights.clone(),
            light: 0,
            shadowed: start.shadowed,
            height_scale: start.height_scale,
            msaa: start.msaa,
            debug_view: start.debug_view,
            show_shadow_maps: false,
            live_error: start.live_error,
            live_uv: start.live_uv,
            builtin: start.builtin.clone(),
            panel: start.panel,
            hidden_panel: PanelChoice::Surface,
            overlay: start.overlay,
            material: 0,
            dropped_image: None,
            message: None,
            note: None,
            scene_dirty: false,
            bare_size: start.bare_size,
            want_window_shot: false,
            want_bare_shot: false,
        }
    }

    /// The renderer's settings for half `i` at `size`.
    pub fn settings(&self, i: usize, size: (u32, u32), timing: bool) -> RenderSettings {
        let c = &self.configs[i];
        let mut s = RenderSettings::new(size.0, size.1, c.surface, self.rig.camera());
        s.surface = c.params;
        s.lights = self.lights.clone();
        s.ambient = self.scene.ambient;
        s.height_scale = self.height_scale;
        s.msaa = self.msaa;
        s.shadow = c.shadow.filter(|_| self.shadowed);
        s.debug_view = self.debug_view;
        s.timing = timing;
        s
    }
}

impl View {
    fn new(event_loop: &ActiveEventLoop, mut start: Start) -> Result<View> {
        let mut gpu = Gpu::new(event_loop, &start)?;
        let script = start.script.take();
        let shaders = std::env::var_os("TEXMAP_SHADER_DIR").map(|d| {
            let dir = PathBuf::from(d);
            for r in &mut gpu.renderers {
                r.set_shader_dir(Some(dir.clone()));
            }
            ShaderWatch {
                stamp: ShaderWatch::newest(&dir),
                dir,
                checked: Instant::now(),
            }
        });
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
            keys: MoveKeys::default(),
            modifiers: ModifiersState::empty(),
            cursor: None,
            buttons: [false; 3],
            dragging_divider: false,
            visible: true,
            minimised: (false, None),
        })
    }

    /// Handles one event; `Ok(false)` closes the window.
    fn on_event(&mut self, event_loop: &ActiveEventLoop, event: WindowEvent) -> Result<bool> {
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
            WindowEvent::DroppedFile(path) => self.on_drop(path),
            WindowEvent::ModifiersChanged(m) => self.modifiers = m.state(),
            WindowEvent::KeyboardInput { event, .. } => {
                let down = event.state == ElementState::Pressed;
                // Presses go to a focused text field instead; releases
                // always count, so that no fly key stays held.
                if let (PhysicalKey::Code(code), false) = (event.physical_key, down && ui_has_keys)
                {
                    self.on_key(code, down);
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let i = match button {
                    MouseButton::Left => 0,
                    MouseButton::Right => 1,
                    MouseButton::Middle => 2,
                    _ => return Ok(true),
                };
                let down = state == ElementState::Pressed;
                if down && ui_has_pointer {
                    return Ok(true);
                }
                self.buttons[i] = down;
                self.dragging_divider = down && i == 0 && self.near_divider();
            }
            WindowEvent::CursorMoved { position, .. } => {
                let p = (position.x as f32, position.y as f32);
                if let Some(last) = self.cursor {
                    self.on_drag(p.0 - last.0, p.1 - last.1, p.0);
                }
                self.cursor = Some(p);
            }
            WindowEvent::CursorLeft { .. } => self.cursor = None,
            WindowEvent::MouseWheel { delta, .. } if !ui_has_pointer => {
                let notches = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.state.rig.zoom(notches);
            }
            WindowEvent::RedrawRequested => {
                if !self.shown() {
                    return Ok(true);
                }
                return self.frame(event_loop);
            }
            _ => {}
        }
        Ok(true)
    }

    /// Whether frames are worth drawing: visible by the window events, and
    /// not minimised (asked of the window system at most every
    /// MINIMISED_CHECK: on X11 a property read, a round trip).
    fn shown(&mut self) -> bool {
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

    fn near_divider(&self) -> bool {
        let Some((x, _)) = self.cursor else {
            return false;
        };
        self.state.compare && (x - self.state.divider * self.gpu.size().0 as f32).abs() < 8.0
    }

    fn on_drag(&mut self, dx: f32, dy: f32, x: f32) {
        let h = self.gpu.size().1 as f32;
        if self.dragging_divider {
            self.state.divider = (x / self.gpu.size().0.max(1) as f32).clamp(0.0, 1.0);
        } else if self.buttons[0] && self.modifiers.control_key() {
            let camera = self.state.rig.camera();
            if let Some(l) = self.state.lights.get_mut(self.state.light) {
                super::light::drag(l, dx, dy, &camera, h);
            }
        } else if self.buttons[1]
            || self.buttons[2]
            || (self.buttons[0] && self.modifiers.shift_key())
        {
            self.state.rig.pan(dx, dy, h);
        } else if self.buttons[0] {
            self.state.rig.turn(dx, dy);
        }
    }

    fn on_key(&mut self, code: KeyCode, down: bool) {
        let k = &mut self.keys;
        match code {
            KeyCode::KeyW => k.forward = down,
            KeyCode::KeyS => k.back = down,
            KeyCode::KeyA => k.left = down,
            KeyCode::KeyD => k.right = down,
            KeyCode::KeyQ => k.down = down,
            KeyCode::KeyE => k.up = down,
            KeyCode::KeyR if down => self.state.rig.reset(),
            KeyCode::KeyF if down => {
                let mode = match self.state.rig.mode {
                    RigMode::Orbit => RigMode::Fly,
                    RigMode::Fly => RigMode::Orbit,
                };
                self.state.rig.set_mode(mode);
            }
            KeyCode::F12 if down => self.state.want_window_shot = true,
            KeyCode::Tab if down => {
                let s = &mut self.state;
                (s.panel, s.hidden_panel) = match s.panel {
                    PanelChoice::None => (s.hidden_panel, PanelChoice::None),
                    open => (PanelChoice::None, open),
                };
            }
            _ => {}
        }
    }

    fn on_drop(&mut self, path: PathBuf) {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .unwrap_or_default();
        match ext.as_str() {
            "gltf" | "glb" | "toml" => {
                match crate::args::load_scene(&path.to_string_lossy(), &Default::default()) {
                    Ok(scene) => {
                        self.state.builtin = None;
                        self.replace_scene(scene, true)
                    }
                    Err(e) => self.state.message = Some(format!("{}: {e}", path.display())),
                }
            }
            "png" | "jpg" | "jpeg" | "tga" | "exr" => self.state.dropped_image = Some(path),
            _ => {
                self.state.message = Some(format!(
                    "{}: not a .gltf, .glb, .toml or image file",
                    path.display()
                ))
            }
        }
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
        let halves = if self.state.compare { 2 } else { 1 };
        for i in 0..halves {
            let t = self.state.configs[i].surface;
            if self.gpu.scene.check_needs(t).is_ok() {
                continue;
            }
            let mut scene = self.state.scene.clone();
            let progress = Arc::new(Mutex::new(0.0f32));
            let shared = progress.clone();
            let (tx, rx) = mpsc::channel();
            std::thread::spawn(move || {
                let report = |_: &str, done: u64, total: u64| {
                    *shared.lock().unwrap_or_else(|e| e.into_inner()) =
                        done as f32 / total.max(1) as f32;
                };
                let cache = texmap::bake::at_load::cache_dir();
                let r =
                    texmap::bake::at_load::bake_missing(&mut scene, t, cache.as_deref(), &report)
                        .map(|_| scene)
                        .map_err(|e| e.to_string());
                let _ = tx.send(r);
            });
            self.job = Some(Job::Bake {
                what: format!("baking {} maps", t.name()),
                scene_id: self.scene_id,
                progress,
                done: rx,
            });
            return;
        }
    }

    fn poll_job(&mut self) {
        let Some(Job::Bake { done, scene_id, .. }) = &self.job else {
            return;
        };
        let stale = *scene_id != self.scene_id || self.state.scene_dirty;
        match done.try_recv() {
            // Baked for a scene since replaced: dropped, and baked again
            // for the new one if it needs it.
            Ok(Ok(_)) if stale => self.job = None,
            Ok(Ok(scene)) => {
                self.job = None;
                self.replace_scene(scene, false);
            }
            Ok(Err(e)) => {
                self.job = None;
                self.state.message = Some(e);
            }
            Err(mpsc::TryRecvError::Empty) => {}
            Err(mpsc::TryRecvError::Disconnected) => {
                self.job = None;
                self.state.message = Some("the bake stopped without a result".into());
            }
        }
    }

    /// Draws half `i` into `target`; its GPU time by pass when `timed`.
    fn draw_half(
        &mut self,
        i: usize,
        target: &wgpu::TextureView,
        timed: bool,
    ) -> Result<Vec<(&'static str, f64)>> {
        let gpu = &mut self.gpu;
        let ctx = &gpu.ctx;
        let mut s = self
            .state
            .settings(i, gpu.size(), timed && ctx.features.timestamp_query);
        if gpu.scene.check_needs(s.technique).is_err() {
            // Drawn with normal mapping until its bake arrives.
            s.technique = texmap::surface::SurfaceTechnique::NORMAL;
        }
        let r = &mut gpu.renderers[i];
        let format = gpu.scene_format;
        r.prepare(ctx, &gpu.scene, &s, format)?;
        let mut enc = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("viewer scene"),
            });
        let frame = r.encode(ctx, &mut enc, &gpu.scene, &s, target, format)?;
        ctx.queue.submit([enc.finish()]);
        let passes = r.pass_times(ctx, &frame)?;
        if passes.is_empty() && s.timing {
            // Timestamps only at pass boundaries: the whole frame.
            if let (Some(total), shadow) = r.frame_times(ctx, &frame)? {
                let mut v = vec![("main", total - shadow.unwrap_or(0.0))];
                if let Some(sh) = shadow {
                    v.insert(0, ("shadow", sh));
                }
                return Ok(v);
            }
        }
        Ok(passes)
    }

    /// Opens a new device and surface after the old device was lost,
    /// keeping what the user set (scene, techniques, camera, lights, panel)
    /// and a script's frame count; a bake under way carries on.
    fn reopen(self, event_loop: &ActiveEventLoop) -> Result<View> {
        let View {
            gpu,
            mut state,
            job,
            script,
            frames,
            keys,
            modifiers,
            cursor,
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
            for r in &mut gpu.renderers {
                r.set_shader_dir(Some(w.dir.clone()));
            }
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
            keys,
            modifiers,
            cursor,
            buttons: [false; 3],
            dragging_divider: false,
            visible,
            minimised: (false, None),
            backend,
            lose_device_at,
        })
    }

    fn frame(&mut self, event_loop: &ActiveEventLoop) -> Result<bool> {
        if self.lose_device_at == Some(self.frames) {
            self.lose_device_at = None;
            self.gpu.ctx.device.destroy();
            let _ = self.gpu.ctx.device.poll(wgpu::PollType::Poll);
            return Ok(true);
        }
        let now = Instant::now();
        let dt = (now - self.last_frame).as_secs_f32().min(0.25);
        self.last_frame = now;
        self.state.rig.fly(self.keys, dt);
        self.poll_job();
        if self.state.scene_dirty {
            self.state.scene_dirty = false;
            self.replace_scene(self.state.scene.clone(), false);
        }
        self.bake_if_needed();
        self.watch_shaders();
        let size = self.gpu.size();
        let surface_texture = match self.gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated => {
                let s = self.gpu.window.inner_size();
                self.gpu.resize(s.width, s.height);
                return Ok(true);
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                self.gpu.recreate_surface()?;
                return Ok(true);
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(true)
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                return Err(anyhow!("surface: validation error acquiring the frame"))
            }
        };
        let script_done = self
            .script
            .as_ref()
            .is_some_and(|s| self.frames + 1 >= s.frames);
        let capture = (self.state.want_window_shot || script_done)
            .then(|| script::capture_target(&self.gpu.ctx, self.gpu.config.format, size));
        // One view, no inset, no screenshot: drawn straight into the
        // surface's sRGB view, with no composite.
        let direct = self.gpu.direct
            && !self.state.compare
            && !self.state.show_shadow_maps
            && capture.is_none();
        let direct_view = direct.then(|| {
            surface_texture
                .texture
                .create_view(&wgpu::TextureViewDescriptor {
                    label: Some("viewer surface sRGB view"),
                    format: Some(self.gpu.scene_format),
                    ..Default::default()
                })
        });
        // The halves' own images, composited into the window, unless the
        // one view is drawn straight into it.
        let views = (!direct).then(|| self.gpu.images());
        let halves = if self.state.compare { 2 } else { 1 };
        let timed = self.frames < TIMED_FIRST || self.frames.is_multiple_of(TIMED_EVERY);
        for i in 0..halves {
            let view = direct_view
                .clone()
                .or_else(|| views.as_ref().map(|v| v[i].clone()));
            let Some(view) = view else {
                continue;
            };
            match self.draw_half(i, &view, timed) {
                Ok(p) if timed => self.stats.passes[i] = p,
                Ok(_) => {}
                Err(e) => {
                    self.state.message = Some(format!("{}: {e}", self.state.configs[i].label()))
                }
            }
        }
        let lead_ms = now.elapsed().as_secs_f64() * 1e3;
        self.stats.timestamps = self.gpu.ctx.features.timestamp_query;
        if let Err(e) = self.gpu.ctx.take_errors() {
            self.state.message = Some(e.to_string());
        }
        if self.state.live_error {
            self.update_live_error();
        }
        if self.state.live_uv {
            self.update_live_uv();
        }
        if self.state.want_bare_shot {
            self.state.want_bare_shot = false;
            self.bare_screenshot();
        }

        // The UI.
        let ui_start = Instant::now();
        let raw = self.gpu.egui_state.take_egui_input(&self.gpu.window);
        let max_dim = self.gpu.ctx.max_texture_dim();
        let progress = self.job.as_ref().map(|Job::Bake { what, progress, .. }| {
            (
                what.clone(),
                *progress.lock().unwrap_or_else(|e| e.into_inner()),
            )
        });
        let overlay = self.overlay_lines();
        let state = &mut self.state;
        let full = self.gpu.egui.run_ui(raw, |ui| {
            draw_ui(ui, state, max_dim, progress.as_ref(), &overlay);
        });
        self.gpu
            .egui_state
            .handle_platform_output(&self.gpu.window, full.platform_output);
        let jobs = self.gpu.egui.tessellate(full.shapes, full.pixels_per_point);
        let mut textures = full.textures_delta;
        for (id, deltas) in textures.set.drain() {
            for d in &deltas {
                let (device, queue) = (&self.gpu.ctx.device, &self.gpu.ctx.queue);
                self.gpu.egui_renderer.update_texture(device, queue, id, d);
                if let Some(c) = &mut self.gpu.panel_cache {
                    c.update_texture(device, queue, id, d);
                }
            }
        }
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [size.0, size.1],
            pixels_per_point: full.pixels_per_point,
        };

        let target = surface_texture.texture.create_view(&Default::default());
        let mut enc = self
            .gpu
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("viewer window"),
            });
        let panel = self
            .state
            .panel_rect
            .filter(|_| self.gpu.panel_cache.is_some());
        let jobs = panel_cache::split(jobs, panel, full.pixels_per_point, size);
        let user = self.gpu.egui_renderer.update_buffers(
            &self.gpu.ctx.device,
            &self.gpu.ctx.queue,
            &mut enc,
            &jobs.direct,
            &screen,
        );
        let ui_cpu_ms = ui_start.elapsed().as_secs_f64() * 1e3;
        // Made only on timed frames: it allocates a query set and buffers.
        let mut timer = (timed && self.gpu.ctx.features.timestamp_query_inside_encoders)
            .then(|| texmap::gpu::timestamps::GpuTimer::new(&self.gpu.ctx, 2));
        let inset = if self.state.show_shadow_maps {
            self.gpu.renderers[0].shadow_maps()
        } else {
            None
        };
        if matches!(inset, Some(texmap::shadow::pass::ShadowMaps::Depth(_)))
            && !self.gpu.composer.depth_inset
        {
            self.state.note = Some("GL reads depth maps only through comparisons: no depth-map inset (vsm and evsm maps show)".into());
        }
        let input = views.as_ref().map(|views| ComposeInput {
            left: &views[0],
            right: self
                .state
                .compare
                .then(|| (&views[1], self.state.divider * size.0 as f32)),
            inset,
            size,
        });
        let capture_view = capture
            .as_ref()
            .map(|t| (t, t.create_view(&Default::default())));
        for (k, (texture, t)) in std::iter::once((&surface_texture.texture, &target))
            .chain(capture_view.as_ref().map(|(t, v)| (*t, v)))
            .enumerate()
        {
            let timed = k == 0;
            if timed {
                timer.as_mut().map(|t| t.mark(&mut enc));
            }
            if let Some(input) = &input {
                self.gpu.composer.draw(&self.gpu.ctx, &mut enc, t, input);
            }
            if timed {
                timer.as_mut().map(|t| t.mark(&mut enc));
            }
            if let Some(c) = &mut self.gpu.panel_cache {
                if k == 0 {
                    let (device, queue) = (&self.gpu.ctx.device, &self.gpu.ctx.queue);
                    c.refresh(device, queue, &mut enc, &jobs, &screen);
                }
                c.copy_into(&mut enc, texture, &jobs);
            }
            let mut pass = super::color_pass(&mut enc, "viewer ui pass", t, wgpu::LoadOp::Load)
                .forget_lifetime();
            self.gpu
                .egui_renderer
                .render(&mut pass, &jobs.direct, &screen);
            drop(pass);
            if timed {
                timer.as_mut().map(|t| t.mark(&mut enc));
            }
        }
        if let Some(t) = &timer {
            t.resolve(&mut enc);
        }
        self.gpu
            .ctx
            .queue
            .submit(user.into_iter().chain(std::iter::once(enc.finish())));
        for id in textures.free.drain() {
            self.gpu.egui_renderer.free_texture(&id);
            if let Some(c) = &mut self.gpu.panel_cache {
                c.free_texture(&id);
            }
        }
        let versus = self.script.as_ref().is_some_and(|s| s.versus_render);
        if versus {
            // Present would wait for the GPU too; waiting first times the
            // hand-over to the window system alone.
            let _ = self
                .gpu
                .ctx
                .device
                .poll(wgpu::PollType::wait_indefinitely());
        }
        let idle_ms = now.elapsed().as_secs_f64() * 1e3;
        self.gpu.window.pre_present_notify();
        self.gpu.ctx.queue.present(surface_texture);
        let present_ms = now.elapsed().as_secs_f64() * 1e3 - idle_ms;
        Stats::push(&mut self.stats.ui_ms, ui_cpu_ms);
        if let Some(t) = &timer {
            if let Ok(&[compose, ui]) = t.read_intervals_ms(&self.gpu.ctx).as_deref() {
                let s = &mut self.stats;
                if self.frames < TIMED_FIRST {
                    s.ui_gpu_warming = true;
                } else if std::mem::take(&mut s.ui_gpu_warming) {
                    s.compose_gpu_ms.clear();
                    s.ui_gpu_ms.clear();
                }
                Stats::push(&mut s.compose_gpu_ms, compose);
                Stats::push(&mut s.ui_gpu_ms, ui);
            }
        }
        let frame_ms = now.elapsed().as_secs_f64() * 1e3;
        Stats::push(&mut self.stats.frame_ms, frame_ms);
        self.frames += 1;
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
            self.state.want_window_shot = false;
            let img = script::read_capture(&self.gpu.ctx, &t)?;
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
        }
        if script_done {
            if let Some(path) = self.script.as_ref().and_then(|s| s.bare_path.clone()) {
                let img = self.bare_image()?;
                crate::args::save_png(&path, &img)?;
                eprintln!("wrote {}", path.display());
            }
            self.report_script();
            if let Some(m) = &self.state.message {
                return Err(anyhow!("{m}"));
            }
            event_loop.exit();
            return Ok(false);
        }
        Ok(true)
    }

    /// Reloads the shaders when a file under `TEXMAP_SHADER_DIR` changed
    /// (checked twice a second); a compile error is shown and the last good
    /// pipelines keep drawing.
    fn watch_shaders(&mut self) {
        let Some(w) = &mut self.shaders else {
            return;
        };
        if w.checked.elapsed().as_secs_f32() < 0.5 {
            return;
        }
        w.checked = Instant::now();
        let stamp = ShaderWatch::newest(&w.dir);
        if stamp == w.stamp {
            return;
        }
        w.stamp = stamp;
        // Both halves' shaders are composed before either is replaced, so
        // an error leaves the two drawing the same last good shaders.
        let composed: texmap::Result<Vec<_>> = self
            .gpu
            .renderers
            .iter()
            .map(|r| r.compose_reload())
            .collect();
        let result = composed.and_then(|reloads| {
            let mut n = 0;
            for (r, reload) in self.gpu.renderers.iter_mut().zip(reloads) {
                n += r.apply_reload(&self.gpu.ctx, reload)?;
            }
            Ok(n)
        });
        match result {
            Ok(n) => {
                self.state.message = None;
                self.state.note = Some(format!("reloaded {n} shaders"));
            }
            Err(e) => {
                self.state.message = Some(format!(
                    "shader reload failed, keeping the last good shaders: {e}"
                ))
            }
        }
    }

    /// Traces the reference for the current view on a worker thread, and
    /// scores the left configuration's shadows once it is there.
    fn update_live_error(&mut self) {
        let (w, h) = self.gpu.size();
        let size = (
            (w / super::live_error::SCALE).max(16),
            (h / super::live_error::SCALE).max(16),
        );
        let (Some(light), Some(_)) = (self.state.lights.first(), self.state.configs[0].shadow)
        else {
            return;
        };
        let key = super::live_error::Key {
            camera: self.state.rig.camera(),
            light: *light,
            size,
            scene_id: self.scene_id,
        };
        self.live.request(&self.state.scene, key);
        let config = self.state.configs[0].clone();
        let Some((traced, reference)) = self.live.unscored(&config) else {
            return;
        };
        let mut s = self.state.settings(0, size, false);
        s.camera = traced.camera;
        s.lights[0] = traced.light;
        match texmap::eval::shadow::score_frame(
            &self.gpu.ctx,
            &mut self.eval_renderer,
            &self.gpu.scene,
            &s,
            &reference,
        ) {
            Ok(row) => self.live.last = Some((traced, config, row)),
            Err(e) => self.state.message = Some(format!("live error: {e}")),
        }
    }

    /// Scores the left configuration's UVs against the displaced geometry
    /// when the view changed.
    fn update_live_uv(&mut self) {
        let (w, h) = self.gpu.size();
        let size = (
            (w / super::live_error::SCALE).max(16),
            (h / super::live_error::SCALE).max(16),
        );
        let key = super::live_uv::Key {
            camera: self.state.rig.camera(),
            size,
            config: self.state.configs[0].clone(),
            scene_id: self.scene_id,
            height_scale: self.state.height_scale,
        };
        let s = self.state.settings(0, size, false);
        let builtin = self.state.builtin.as_ref().map(|(k, p)| (*k, p));
        self.live_uv.update(
            &self.gpu.ctx,
            &mut self.eval_renderer,
            (&self.state.scene, &self.gpu.scene),
            builtin,
            &s,
            key,
        );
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
            .bare_image()
            .and_then(|img| crate::args::save_png(&path, &img));
        match r {
            Ok(()) => self.state.note = Some(format!("wrote {}", path.display())),
            Err(e) => self.state.message = Some(format!("screenshot: {e}")),
        }
    }

    /// The 3D view alone at the bare-screenshot size: in compare mode both
    /// halves, joined at the divider; a technique whose bake is still
    /// running drawn with normal mapping, as on screen.
    fn bare_image(&mut self) -> Result<texmap::scene::RgbaImage> {
        let size = self.state.bare_size;
        let mut half = |i: usize| -> Result<texmap::scene::RgbaImage> {
            let mut s = self.state.settings(i, size, false);
            if self.gpu.scene.check_needs(s.technique).is_err() {
                s.technique = texmap::surface::SurfaceTechnique::NORMAL;
            }
            let gpu = &mut self.gpu;
            Ok(gpu.renderers[i].render(&gpu.ctx, &gpu.scene, &s)?.color)
        };
        let mut img = half(0)?;
        if self.state.compare {
            let right = half(1)?;
            let split = (self.state.divider * size.0 as f32).round() as u32;
            for (x, y, px) in img.enumerate_pixels_mut() {
                if x >= split {
                    *px = *right.get_pixel(x, y);
                }
            }
        }
        Ok(img)
    }

    /// The overlay's lines: frame time, UI time, GPU time per pass.
    fn overlay_lines(&self) -> Vec<String> {
        let s = &self.stats;
        let frame = script::median(&s.frame_ms);
        let mut lines = vec![format!(
            "frame {frame:.1} ms ({:.1} fps)",
            1e3 / frame.max(1e-3)
        )];
        let mut ui = format!("UI: CPU {:.1} ms", script::median(&s.ui_ms));
        if !s.ui_gpu_ms.is_empty() {
            ui += &format!(
                ", GPU {:.2} ms (+ composite {:.2} ms)",
                script::median(&s.ui_gpu_ms),
                script::median(&s.compose_gpu_ms)
            );
        }
        lines.push(ui);
        let halves = if self.state.compare { 2 } else { 1 };
        for i in 0..halves {
            let label = self.state.configs[i].label();
            if !s.timestamps {
                lines.push(format!(
                    "{label}: no GPU timestamps on this adapter (frame time only)"
                ));
                continue;
            }
            if s.passes[i].is_empty() {
                lines.push(format!("{label}: GPU time on the next timed frame"));
                continue;
            }
            let passes: Vec<String> = s.passes[i]
                .iter()
                .map(|(p, ms)| format!("{p} {ms:.2}"))
                .collect();
            let total: f64 = s.passes[i].iter().map(|p| p.1).sum();
            lines.push(format!(
                "{label}: GPU {total:.2} ms ({})",
                passes.join(", ")
            ));
        }
        if self.state.live_error {
            lines.push(self.live_error_line());
        }
        if self.state.live_uv {
            lines.push(self.live_uv.line());
        }
        lines
    }

    fn live_error_line(&self) -> String {
        match &self.live.last {
            Some((k, _, row)) => format!(
                "shadows vs ray-traced at {}x{}: {:.2}% misclassified (false lit {:.2}%, false shadow {:.2}%){}",
                k.size.0,
                k.size.1,
                row.misclassified_pct,
                row.false_lit_pct,
                row.false_shadow_pct,
                if self.live.busy() { ", updating" } else { "" }
            ),
            None if self.state.configs[0].shadow.is_none() => {
                "live error: no shadow technique".into()
            }
            None => "shadows vs ray-traced: tracing the reference…".into(),
        }
    }

    /// A scripted run's summary on stderr.
    fn report_script(&self) {
        let s = &self.stats;
        eprintln!(
            "view: {} frames, median frame {:.1} ms; UI CPU {:.2} ms, GPU {:.2} ms; composite GPU {:.2} ms",
            self.frames,
            script::median(&s.frame_ms),
            script::median(&s.ui_ms),
            script::median(&s.ui_gpu_ms),
            script::median(&s.compose_gpu_ms)
        );
        if self.state.live_error {
            eprintln!("view: {}", self.live_error_line());
        }
        if self.state.live_uv {
            eprintln!("view: {}", self.live_uv.line());
        }
        if let Some((median, p10, p90, n)) = script::versus_ratio(&s.versus) {
            let (w, h) = self.gpu.size();
            eprintln!(
                "view: frame rate over render's loop at {w}x{h} (draw + readback), {n} rounds side by side: {median:.3} (p10 {p10:.3}, p90 {p90:.3})"
            );
            let lines = [script::versus_phases, script::versus_differences];
            for line in lines.iter().filter_map(|f| f(&s.versus)) {
                eprintln!("view: {line}");
            }
        }
    }
}

/// The whole UI for one frame.
fn draw_ui(
    ui: &mut egui::Ui,
    state: &mut State,
    max_dim: u32,
    progress: Option<&(String, f32)>,
    overlay: &[String],
) {
    let ctx = ui.ctx().clone();
    state.panel_rect = None;
    if state.panel != PanelChoice::None {
        let shown = egui::Panel::left("texmap panel")
            .resizable(false)
            .default_size(260.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| side_panel(ui, state, max_dim));
            });
        state.panel_rect = Some(shown.response.rect);
    }
    // Progress, errors and notices show with the overlay off too.
    let news = progress.is_some() || state.message.is_some() || state.note.is_some();
    if state.overlay || news {
        egui::Area::new(egui::Id::unique("texmap overlay"))
            .anchor(egui::Align2::RIGHT_TOP, egui::vec2(-8.0, 8.0))
            .show(&ctx, |ui| {
                egui::Frame::popup(ui.style())
                    .shadow(egui::Shadow::NONE)
                    .show(ui, |ui| {
                        ui.set_max_width(OVERLAY_WIDTH);
                        if state.overlay {
                            for l in overlay {
                                ui.label(egui::RichText::new(l).monospace());
                            }
                        }
                        if let Some((what, p)) = progress {
                            ui.add(egui::ProgressBar::new(*p).text(what.as_str()));
                        }
                        if let Some(m) = &state.message {
                            ui.colored_label(egui::Color32::LIGHT_RED, m);
                        }
                        if let Some(n) = &state.note {
                            ui.label(n);
                        }
                    });
            });
    }
    if let Some(path) = state.dropped_image.clone() {
        dropped_image_dialog(&ctx, state, &path);
    }
}

fn side_panel(ui: &mut egui::Ui, state: &mut State, max_dim: u32) {
    ui.horizontal(|ui| {
        ui.selectable_value(&mut state.panel, PanelChoice::Surface, "Surface");
        ui.selectable_value(&mut state.panel, PanelChoice::Shadow, "Shadow");
        if ui.button("Hide (Tab)").clicked() {
            state.hidden_panel = state.panel;
            state.panel = PanelChoice::None;
        }
    });
    ui.separator();
    ui.checkbox(&mut state.compare, "Compare (split screen)");
    let halves = if state.compare { 2 } else { 1 };
    let directional = matches!(state.lights.first(), Some(Light::Directional { .. }));
    let mut error = None;
    for i in 0..halves {
        let id = if i == 0 { "left" } else { "right" };
        if state.compare {
            ui.strong(if i == 0 { "Left" } else { "Right" });
        }
        match state.panel {
            PanelChoice::Surface => {
                panels::surface_panel(ui, id, &mut state.configs[i]);
            }
            PanelChoice::Shadow => {
                panels::shadow_panel(
                    ui,
                    id,
                    &mut state.configs[i],
                    max_dim,
                    directional,
                    &mut error,
                );
            }
            PanelChoice::None => {}
        }
        ui.separator();
    }
    if let Some(e) = error {
        state.message = Some(e);
    }
    light_controls(ui, state);
    ui.separator();
    egui::ComboBox::from_label("debug view")
        .selected_text(state.debug_view.name())
        .show_ui(ui, |ui| {
            for v in DebugView::ALL {
                ui.selectable_value(&mut state.debug_view, v, v.name())
                    .on_hover_text(v.doc());
            }
        });
    ui.checkbox(&mut state.show_shadow_maps, "show shadow maps");
    ui.checkbox(&mut state.live_error, "live shadow error (ray-traced reference)")
        .on_hover_text("the left view's shadows against a ray-traced reference at a quarter of the size, as eval shadow scores them");
    ui.checkbox(&mut state.live_uv, "live UV error (displaced geometry)")
        .on_hover_text("the left view's final UVs against the relief drawn as real geometry at a quarter of the size, in texels (built-in wall, shapes, sphere and torus)");
    ui.checkbox(&mut state.overlay, "timings overlay");
    ui.separator();
    ui.label("Drag turns, shift- or right-drag pans, the wheel zooms; F flies (WASD, Q/E), R resets the view; ctrl-drag moves the light; Tab hides the panel; drop a glTF, scene file or image on the window.");
    if ui.button("Screenshot window (F12)").clicked() {
        state.want_window_shot = true;
    }
    ui.horizontal(|ui| {
        ui.add(egui::DragValue::new(&mut state.bare_size.0).range(16..=max_dim));
        ui.label("×");
        ui.add(egui::DragValue::new(&mut state.bare_size.1).range(16..=max_dim));
        if ui.button("Save 3D view").clicked() {
            state.want_bare_shot = true;
        }
    });
}

fn light_controls(ui: &mut egui::Ui, state: &mut State) {
    let kind = |l: &Light| match l {
        Light::Directional { .. } => "sun",
        Light::Point { .. } => "point",
        Light::Spot { .. } => "spot",
    };
    state.light = state.light.min(state.lights.len().saturating_sub(1));
    if state.lights.len() > 1 {
        let name = |i: usize, l: &Light| {
            let shadows = if i == 0 { ", casts the shadows" } else { "" };
            format!("light {}: {}{shadows}", i + 1, kind(l))
        };
        egui::ComboBox::from_id_salt("light")
            .selected_text(name(state.light, &state.lights[state.light]))
            .show_ui(ui, |ui| {
                for (i, l) in state.lights.iter().enumerate() {
                    ui.selectable_value(&mut state.light, i, name(i, l));
                }
            });
    }
    let Some(light) = state.lights.get_mut(state.light) else {
        return;
    };
    if let Light::Spot { direction, .. } = light {
        let (mut t, mut h) = super::light::spot_angles(*direction);
        let hi = super::light::ELEVATION_RANGE.1;
        let changed = ui
            .add(egui::Slider::new(&mut t, -hi..=hi).text("spot tilt down °"))
            .changed()
            | ui.add(egui::Slider::new(&mut h, 0.0..=360.0).text("spot heading °"))
                .changed();
        if changed {
            *direction = super::light::spot_direction(t, h);
        }
    }
    match light {
        Light::Directional { direction, .. } => {
            let (mut e, mut a) = super::light::sun_angles(*direction);
            let (lo, hi) = super::light::ELEVATION_RANGE;
            let changed = ui
                .add(egui::Slider::new(&mut e, lo..=hi).text("sun elevation °"))
                .changed()
                | ui.add(egui::Slider::new(&mut a, 0.0..=360.0).text("sun azimuth °"))
                    .changed();
            if changed {
                super::light::set_sun_angles(light, e, a);
            }
        }
        Light::Point { position, .. } | Light::Spot { position, .. } => {
            ui.label("light position");
            ui.horizontal(|ui| {
                for c in 0..3 {
                    ui.add(egui::DragValue::new(&mut position[c]).speed(0.05));
                }
            });
        }
    }
}

fn dropped_image_dialog(ctx: &egui::Context, state: &mut State, path: &std::path::Path) {
    use texmap::scene::{HeightConvention, TextureOverrides};
    let mut choice = None;
    egui::Window::new("Dropped image")
        .collapsible(false)
        .show(ctx, |ui| {
            ui.label(path.display().to_string());
            let names: Vec<String> = state
                .scene
                .materials
                .iter()
                .map(|m| m.name.clone())
                .collect();
            egui::ComboBox::from_label("material")
                .selected_text(names.get(state.material).cloned().unwrap_or_default())
                .show_ui(ui, |ui| {
                    for (i, n) in names.iter().enumerate() {
                        ui.selectable_value(&mut state.material, i, n);
                    }
                });
            ui.label("It is a:");
            for (label, kind) in [
                ("height map (white = high)", 0),
                ("depth map (white = deep)", 1),
                ("normal map", 2),
                ("base colour", 3),
            ] {
                if ui.button(label).clicked() {
                    choice = Some(kind);
                }
            }
            if ui.button("Cancel").clicked() {
                choice = Some(-1);
            }
        });
    let Some(kind) = choice else {
        return;
    };
    state.dropped_image = None;
    let convention = if kind == 1 {
        HeightConvention::Depth
    } else {
        HeightConvention::Height
    };
    let p = Some(path);
    let loaded = match kind {
        0 | 1 => TextureOverrides::load(None, None, p, convention, None),
        2 => TextureOverrides::load(None, p, None, convention, None),
        3 => TextureOverrides::load(p, None, None, convention, None),
        _ => return,
    };
    match loaded {
        Ok(o) => {
            state.scene.apply_overrides_to(&o, state.material);
            state.builtin = None;
            let Some(m) = state.scene.materials.get_mut(state.material) else {
                return;
            };
            // Maps baked from the old heights no longer hold.
            if kind <= 1 {
                m.baked.clear();
            }
            state.note = Some(format!("{} on {}", path.display(), m.name));
            state.scene_dirty = true;
        }
        Err(e) => state.message = Some(e.to_string()),
    }
}
