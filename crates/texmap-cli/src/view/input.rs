//! Keyboard, mouse and dropped files: the keys and buttons held (`Input`),
//! and what they do to the camera, the light, the divider and the panel.

use super::camera::{MoveKeys, RigMode};
use super::state::State;
use super::PanelChoice;
use std::path::PathBuf;
use texmap::scene::Scene;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::keyboard::{KeyCode, ModifiersState, PhysicalKey};

/// The keys, modifiers and buttons held, and the pointer.
#[derive(Default)]
pub struct Input {
    pub keys: MoveKeys,
    modifiers: ModifiersState,
    cursor: Option<(f32, f32)>,
    buttons: [bool; 3],
    dragging_divider: bool,
}

impl Input {
    /// What a view opened again keeps: the keys, modifiers and cursor; no
    /// button is held and no divider dragged.
    pub fn reopened(self) -> Input {
        Input {
            buttons: [false; 3],
            dragging_divider: false,
            ..self
        }
    }

    /// Handles a keyboard or pointer event (others are ignored) for a
    /// window of `size`. `ui_has_pointer`, `ui_has_keys`: egui wants them.
    pub fn on_event(
        &mut self,
        event: WindowEvent,
        ui_has_pointer: bool,
        ui_has_keys: bool,
        state: &mut State,
        size: (u32, u32),
    ) {
        match event {
            WindowEvent::ModifiersChanged(m) => self.modifiers = m.state(),
            WindowEvent::KeyboardInput { event, .. } => {
                let down = event.state == ElementState::Pressed;
                // Presses go to a focused text field instead; releases
                // always count, so that no fly key stays held.
                if let (PhysicalKey::Code(code), false) = (event.physical_key, down && ui_has_keys)
                {
                    self.on_key(code, down, state);
                }
            }
            WindowEvent::MouseInput {
                state: pressed,
                button,
                ..
            } => {
                let i = match button {
                    MouseButton::Left => 0,
                    MouseButton::Right => 1,
                    MouseButton::Middle => 2,
                    _ => return,
                };
                let down = pressed == ElementState::Pressed;
                if down && ui_has_pointer {
                    return;
                }
                self.buttons[i] = down;
                self.dragging_divider = down && i == 0 && self.near_divider(state, size);
            }
            WindowEvent::CursorMoved { position, .. } => {
                let p = (position.x as f32, position.y as f32);
                if let Some(last) = self.cursor {
                    self.on_drag(p.0 - last.0, p.1 - last.1, p.0, state, size);
                }
                self.cursor = Some(p);
            }
            WindowEvent::CursorLeft { .. } => self.cursor = None,
            WindowEvent::MouseWheel { delta, .. } if !ui_has_pointer => {
                let notches = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                state.rig.zoom(notches);
            }
            _ => {}
        }
    }

    fn near_divider(&self, state: &State, size: (u32, u32)) -> bool {
        let Some((x, _)) = self.cursor else {
            return false;
        };
        state.compare && (x - state.divider * size.0 as f32).abs() < 8.0
    }

    fn on_drag(&mut self, dx: f32, dy: f32, x: f32, state: &mut State, size: (u32, u32)) {
        let h = size.1 as f32;
        if self.dragging_divider {
            state.divider = (x / size.0.max(1) as f32).clamp(0.0, 1.0);
        } else if self.buttons[0] && self.modifiers.control_key() {
            let camera = state.rig.camera();
            if let Some(l) = state.lights.get_mut(state.light) {
                super::light::drag(l, dx, dy, &camera, h);
            }
        } else if self.buttons[1]
            || self.buttons[2]
            || (self.buttons[0] && self.modifiers.shift_key())
        {
            state.rig.pan(dx, dy, h);
        } else if self.buttons[0] {
            state.rig.turn(dx, dy);
        }
    }

    fn on_key(&mut self, code: KeyCode, down: bool, state: &mut State) {
        let k = &mut self.keys;
        match code {
            KeyCode::KeyW => k.forward = down,
            KeyCode::KeyS => k.back = down,
            KeyCode::KeyA => k.left = down,
            KeyCode::KeyD => k.right = down,
            KeyCode::KeyQ => k.down = down,
            KeyCode::KeyE => k.up = down,
            KeyCode::KeyR if down => state.rig.reset(),
            KeyCode::KeyF if down => {
                let mode = match state.rig.mode {
                    RigMode::Orbit => RigMode::Fly,
                    RigMode::Fly => RigMode::Orbit,
                };
                state.rig.set_mode(mode);
            }
            KeyCode::F12 if down => state.want_window_shot = true,
            KeyCode::Tab if down => {
                let s = state;
                (s.panel, s.hidden_panel) = match s.panel {
                    PanelChoice::None => (s.hidden_panel, PanelChoice::None),
                    open => (PanelChoice::None, open),
                };
            }
            _ => {}
        }
    }
}

/// A file dropped on the window: a scene file loaded comes back, to be put
/// on the GPU and framed (the built-in scene's parameters are dropped); an
/// image waits in `state` for the dialog to say what it is; anything else,
/// or a scene that fails to load, leaves its error in `state`.
pub fn dropped(path: PathBuf, state: &mut State) -> Option<Scene> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    match ext.as_str() {
        "gltf" | "glb" | "toml" => {
            match crate::args::load_scene(&path.to_string_lossy(), &Default::default()) {
                Ok(scene) => {
                    state.builtin = None;
                    return Some(scene);
                }
                Err(e) => state.message = Some(format!("{}: {e}", path.display())),
            }
        }
        "png" | "jpg" | "jpeg" | "tga" | "exr" => state.dropped_image = Some(path),
        _ => {
            state.message = Some(format!(
                "{}: not a .gltf, .glb, .toml or image file",
                path.display()
            ))
        }
    }
    None
}
