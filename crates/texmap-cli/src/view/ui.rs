//! The egui UI of one frame: the side panel (techniques, light, debug
//! views, screenshots), the overlay with timings, progress and messages,
//! and the dialog for a dropped image.

use super::panels;
use super::state::State;
use super::PanelChoice;
use texmap::render::DebugView;
use texmap::scene::Light;

/// The timings overlay's width, in points (its lines wrap).
const OVERLAY_WIDTH: f32 = 380.0;

/// The whole UI for one frame.
pub fn draw_ui(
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
    ui.checkbox(&mut state.depth_prepass, "depth prepass")
        .on_hover_text("draw depth first, then shade only the nearest surface of each pixel (techniques that do not displace): cheaper where surfaces hide many others, dearer on dense meshes; the same image");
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
    light_size_control(ui, light);
}

/// Largest point or spot light radius the panel offers, world units.
const MAX_PANEL_RADIUS: f32 = 2.0;

/// The light's size: a sun's angular diameter or a point or spot light's
/// radius (0: hard-edged). Soft-shadow filters (`pcss`) widen penumbrae by
/// it.
fn light_size_control(ui: &mut egui::Ui, light: &mut Light) {
    match light {
        Light::Directional {
            angular_diameter, ..
        } => {
            let mut deg = angular_diameter.to_degrees();
            let max = texmap::scene::light::MAX_LIGHT_SIZE_DEG;
            if ui
                .add(egui::Slider::new(&mut deg, 0.0..=max).text("sun size °"))
                .on_hover_text("angular diameter; the real sun is 0.53°")
                .changed()
            {
                *angular_diameter = deg.to_radians();
            }
        }
        Light::Point { radius, .. } | Light::Spot { radius, .. } => {
            ui.add(egui::Slider::new(radius, 0.0..=MAX_PANEL_RADIUS).text("light radius m"));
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
