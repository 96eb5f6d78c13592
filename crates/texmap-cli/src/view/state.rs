//! What the user controls in the viewer (`State`): the scene, the two
//! configurations, camera, lights, panel and debug choices, and the
//! messages and requests the UI leaves for the frame.

use super::camera::CameraRig;
use super::panels::Config;
use super::{PanelChoice, Start};
use std::path::PathBuf;
use texmap::render::{DebugView, RenderSettings};
use texmap::scene::{BuiltinParams, BuiltinScene, Light, Scene};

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
    /// [`RenderSettings::depth_prepass`].
    pub depth_prepass: bool,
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

impl State {
    pub fn new(start: &Start) -> State {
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
            depth_prepass: start.depth_prepass,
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
        s.depth_prepass = self.depth_prepass;
        s.timing = timing;
        s
    }
}
