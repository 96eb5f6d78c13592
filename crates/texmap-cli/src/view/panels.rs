//! The side panels, generated from the technique descriptors: a technique
//! added to `texmap::surface` or `texmap::shadow::descriptor` appears here,
//! with its parameters, without viewer code.

use texmap::shadow::descriptor::ShadowPart;
use texmap::shadow::param::{ShadowParam, ShadowParamKind};
use texmap::shadow::{ShadowSettings, ShadowTechnique};
use texmap::surface::{Param, ParamKind, ParamValue, Preset, SurfaceParams, SurfaceTechnique};

/// One technique configuration: what one half of the split screen draws.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    pub surface: SurfaceTechnique,
    pub preset: Option<Preset>,
    pub params: SurfaceParams,
    pub shadow: Option<ShadowSettings>,
}

impl Config {
    /// `surface[@preset] / shadow`, as `bench --compare` writes it.
    pub fn label(&self) -> String {
        let preset = self
            .preset
            .map(|p| format!("@{}", p.name()))
            .unwrap_or_default();
        let shadow = self
            .shadow
            .map(|s| s.technique.name())
            .unwrap_or_else(|| "none".into());
        format!("{}{preset} / {shadow}", self.surface.name())
    }
}

/// The control a shadow parameter gets, read from its descriptor's kind.
#[derive(Clone, Debug, PartialEq)]
pub enum Control {
    Check,
    /// One of these values.
    Choice(Vec<String>),
    /// One of these values, where `word` also takes a number in
    /// [`lo`, `hi`] as `word:NUMBER` (its name `arg`): a choice and, while
    /// `word` is chosen, a slider.
    ChoiceAndNumber {
        options: Vec<String>,
        word: String,
        arg: String,
        lo: f32,
        hi: f32,
    },
    /// A whole number in [min, max].
    Whole(u32, u32),
    /// A power of two from `min` to the device's limit.
    PowerOfTwo(u32),
    /// A number in [min, max].
    Number(f32, f32),
}

impl Control {
    /// The control of `p`'s kind: a switch, a choice of whole numbers or
    /// words (with a slider for a word that takes a number, such as
    /// `practical:LAMBDA`), a slider for a range, or powers of two for a
    /// texture side (an open end of a range stops just short of it).
    pub fn of(p: &ShadowParam) -> Control {
        match p.kind {
            ShadowParamKind::Bool => Control::Check,
            ShadowParamKind::Choice(c) => Control::Choice(c.iter().map(u32::to_string).collect()),
            ShadowParamKind::Whole { min, max } => Control::Whole(min, max),
            ShadowParamKind::Size { min } => Control::PowerOfTwo(min),
            ShadowParamKind::Number { min, max, open_max } => {
                let hi = if open_max {
                    max - (max - min) * 1e-3
                } else {
                    max
                };
                Control::Number(min, hi)
            }
            ShadowParamKind::Words { words, numbered } => {
                let options = words.iter().map(|w| w.to_string()).collect();
                match numbered {
                    Some(n) => Control::ChoiceAndNumber {
                        options,
                        word: n.word.to_string(),
                        arg: n.arg.to_lowercase(),
                        lo: n.lo,
                        hi: n.hi,
                    },
                    None => Control::Choice(options),
                }
            }
        }
    }
}

/// The surface panel: technique, preset and the technique's parameters.
/// Returns whether anything changed.
pub fn surface_panel(ui: &mut egui::Ui, id: &str, c: &mut Config) -> bool {
    let before = c.clone();
    egui::ComboBox::from_id_salt(format!("{id} surface"))
        .selected_text(c.surface.name())
        .show_ui(ui, |ui| {
            for &t in SurfaceTechnique::ALL {
                ui.selectable_value(&mut c.surface, t, t.name())
                    .on_hover_text(format!("{} ({})", t.description(), t.citation()));
            }
        });
    ui.label(egui::RichText::new(c.surface.description()).small());
    ui.label(egui::RichText::new(c.surface.citation()).small().italics());
    if c.surface.takes_presets() {
        let mut preset = c.preset;
        egui::ComboBox::from_id_salt(format!("{id} preset"))
            .selected_text(preset.map(|p| p.name()).unwrap_or("defaults"))
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut preset, None, "defaults");
                for &p in Preset::ALL {
                    ui.selectable_value(&mut preset, Some(p), p.name());
                }
            });
        if preset != c.preset {
            c.preset = preset;
            c.params = preset.map(|p| p.params()).unwrap_or_default();
        }
    }
    for &p in c.surface.params() {
        surface_param(ui, p, &mut c.params);
    }
    *c != before
}

fn surface_param(ui: &mut egui::Ui, p: &'static Param, params: &mut SurfaceParams) {
    let value = (p.get)(params);
    let new = match (p.kind, value) {
        (ParamKind::Bool, ParamValue::Bool(mut b)) => {
            ui.checkbox(&mut b, p.name).on_hover_text(p.doc);
            ParamValue::Bool(b)
        }
        (ParamKind::U32 { min, max }, ParamValue::U32(mut v)) => {
            ui.add(egui::Slider::new(&mut v, min..=max.min(256)).text(p.name))
                .on_hover_text(p.doc);
            ParamValue::U32(v)
        }
        (ParamKind::F32 { min, max }, ParamValue::F32(mut v)) => {
            ui.add(
                // The range is the descriptor's; 0, where it is allowed,
                // means off (distance fading), so the slider keeps it.
                egui::Slider::new(&mut v, min..=max)
                    .logarithmic(true)
                    .smallest_positive(1e-4)
                    .text(p.name),
            )
            .on_hover_text(p.doc);
            ParamValue::F32(v)
        }
        _ => value,
    };
    if new != value && p.check(new).is_ok() {
        (p.set)(params, new);
    }
}

/// The names of the shadow parts of one kind, from the descriptors.
fn parts(kind: fn(&ShadowPart) -> bool) -> Vec<&'static str> {
    texmap::shadow::technique::parts()
        .into_iter()
        .filter(|d| kind(&d.part))
        .map(|d| d.about.name)
        .collect()
}

/// The shadow panel: filter, splits and warp (composed into a technique
/// name the command line takes), then the technique's parameters. Returns
/// whether anything changed; `error` gets the last refused value's reason.
pub fn shadow_panel(
    ui: &mut egui::Ui,
    id: &str,
    c: &mut Config,
    max_dim: u32,
    directional: bool,
    error: &mut Option<String>,
) -> bool {
    let before = c.shadow;
    let current = c.shadow.map(|s| s.technique);
    let filter_of = |t: &ShadowTechnique| t.filter.name();
    let mut filter = current.as_ref().map(filter_of).unwrap_or("none");
    let mut split = current.is_some_and(|t| t.splits.is_some());
    let mut warp = current
        .and_then(|t| {
            t.parts()
                .into_iter()
                .find(|d| matches!(d.part, ShadowPart::Warp))
        })
        .map(|d| d.about.name)
        .unwrap_or("none");
    egui::ComboBox::from_id_salt(format!("{id} filter"))
        .selected_text(filter)
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut filter, "none", "none");
            for name in parts(|p| matches!(p, ShadowPart::Filter)) {
                ui.selectable_value(&mut filter, name, name);
            }
        });
    if filter != "none" {
        for name in parts(|p| matches!(p, ShadowPart::Splits)) {
            ui.add_enabled(directional, egui::Checkbox::new(&mut split, name))
                .on_disabled_hover_text("splits follow a directional light");
        }
        egui::ComboBox::from_id_salt(format!("{id} warp"))
            .selected_text(format!("warp: {warp}"))
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut warp, "none", "none");
                for name in parts(|p| matches!(p, ShadowPart::Warp)) {
                    let needs_sun = texmap::shadow::technique::parts()
                        .iter()
                        .any(|d| d.about.name == name && d.needs_directional_light);
                    ui.add_enabled_ui(directional || !needs_sun, |ui| {
                        ui.selectable_value(&mut warp, name, name);
                    });
                }
            });
    }
    let name = compose_name(filter, split, warp);
    let wanted = ShadowTechnique::parse(&name).ok().flatten();
    if wanted != current {
        c.shadow = wanted.map(|t| {
            let mut s = ShadowSettings::new(t);
            if let Some(old) = c.shadow {
                s.resolution = old.resolution;
            }
            s
        });
    }
    if let Some(s) = &mut c.shadow {
        let t = s.technique;
        for d in t.parts() {
            ui.label(
                egui::RichText::new(format!("{}: {}", d.about.name, d.about.citation))
                    .small()
                    .italics(),
            );
        }
        for p in s.params() {
            if let Err(e) = shadow_param(ui, id, p, s, max_dim) {
                *error = Some(e);
            }
        }
    }
    c.shadow != before
}

/// `[pssm+][warp+]filter`, the form `ShadowTechnique::parse` reads.
pub fn compose_name(filter: &str, split: bool, warp: &str) -> String {
    if filter == "none" {
        return "none".into();
    }
    let mut parts = Vec::new();
    if split {
        parts.push("pssm");
    }
    if warp != "none" {
        parts.push(warp);
    }
    parts.push(filter);
    parts.join("+")
}

fn shadow_param(
    ui: &mut egui::Ui,
    id: &str,
    p: &'static ShadowParam,
    s: &mut ShadowSettings,
    max_dim: u32,
) -> Result<(), String> {
    let Some(value) = s.param_value(p) else {
        return Ok(());
    };
    let mut text = value.clone();
    match Control::of(p) {
        Control::Check => {
            let mut b = value == "true";
            ui.checkbox(&mut b, p.flag).on_hover_text(p.doc);
            text = b.to_string();
        }
        Control::Choice(options) => choice_box(ui, id, p, &value, &mut text, options),
        Control::ChoiceAndNumber {
            options,
            word,
            arg,
            lo,
            hi,
        } => {
            choice_box(ui, id, p, &value, &mut text, options);
            if text.split(':').next() == Some(word.as_str()) {
                let number = |s: &str| s.split_once(':').and_then(|(_, n)| n.parse().ok());
                let mut v: f32 = number(&text).or(number(p.default)).unwrap_or(lo);
                let before = v;
                ui.add(egui::Slider::new(&mut v, lo..=hi).text(arg.as_str()))
                    .on_hover_text(p.doc);
                if v != before {
                    text = format!("{word}:{v}");
                }
            }
        }
        Control::Whole(lo, hi) => {
            let mut v: u32 = value.parse().unwrap_or(lo);
            ui.add(egui::Slider::new(&mut v, lo..=hi).text(p.flag))
                .on_hover_text(p.doc);
            text = v.to_string();
        }
        Control::PowerOfTwo(lo) => {
            let mut v: u32 = value.parse().unwrap_or(lo);
            egui::ComboBox::from_id_salt(format!("{id} {}", p.flag))
                .selected_text(format!("{}: {v}", p.flag))
                .show_ui(ui, |ui| {
                    // Up to 8192 here (a bigger map takes seconds to
                    // allocate on a CPU driver); `--shadow-res` goes on to
                    // the device's limit.
                    let mut size = lo.next_power_of_two();
                    while size <= max_dim.min(8192) {
                        ui.selectable_value(&mut v, size, size.to_string());
                        size *= 2;
                    }
                })
                .response
                .on_hover_text(p.doc);
            text = v.to_string();
        }
        Control::Number(lo, hi) => {
            let mut v: f32 = value.parse().unwrap_or(lo);
            ui.add(egui::Slider::new(&mut v, lo..=hi).text(p.flag))
                .on_hover_text(p.doc);
            text = v.to_string();
        }
    }
    if text != value {
        s.set_param(p, &text, max_dim).map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// A combo box of `options` for `p`; an option is shown chosen when
/// `text` is it or starts with it and a `:` (`practical:0.7`).
fn choice_box(
    ui: &mut egui::Ui,
    id: &str,
    p: &ShadowParam,
    value: &str,
    text: &mut String,
    options: Vec<String>,
) {
    egui::ComboBox::from_id_salt(format!("{id} {}", p.flag))
        .selected_text(format!("{}: {value}", p.flag))
        .show_ui(ui, |ui| {
            for o in options {
                let chosen = text.split(':').next() == Some(o.as_str());
                if ui.selectable_label(chosen, o.as_str()).clicked() {
                    *text = o;
                }
            }
        })
        .response
        .on_hover_text(p.doc);
}

#[cfg(test)]
mod tests {
    use super::*;
    use texmap::shadow::descriptor as sd;

    /// Every shadow parameter of every part gets a control that can show
    /// its default, and every composed name parses.
    #[test]
    fn every_shadow_parameter_gets_a_control_holding_its_default() {
        for d in texmap::shadow::technique::parts() {
            for p in d.params {
                match Control::of(p) {
                    Control::Check => assert!(["true", "false"].contains(&p.default)),
                    Control::Choice(o) => {
                        let plain = p.default.split(':').next().unwrap();
                        assert!(o.iter().any(|v| v == plain), "--{}: {o:?}", p.flag)
                    }
                    Control::Whole(lo, hi) => {
                        let v: u32 = p.default.parse().unwrap();
                        assert!(lo <= v && v <= hi, "--{}", p.flag);
                    }
                    Control::ChoiceAndNumber {
                        options, lo, hi, ..
                    } => {
                        let (plain, number) = p.default.split_once(':').unwrap();
                        assert!(options.iter().any(|v| v == plain), "--{}", p.flag);
                        let v: f32 = number.parse().unwrap();
                        assert!(lo <= v && v <= hi, "--{}", p.flag);
                    }
                    Control::PowerOfTwo(lo) => assert!(p.default.parse::<u32>().unwrap() >= lo),
                    Control::Number(lo, hi) => {
                        let v: f32 = p.default.parse().unwrap();
                        assert!(lo <= v && v <= hi, "--{}: {v} not in {lo}..{hi}", p.flag);
                    }
                }
            }
        }
        for filter in parts(|p| matches!(p, ShadowPart::Filter)) {
            for split in [false, true] {
                for warp in ["none", "lispsm", "psm"] {
                    let name = compose_name(filter, split, warp);
                    assert!(ShadowTechnique::parse(&name).unwrap().is_some(), "{name}");
                }
            }
        }
    }

    #[test]
    fn ranges_read_as_the_controls_they_describe() {
        assert_eq!(
            Control::of(&texmap::shadow::filters::pcf::KERNEL),
            Control::Choice(vec!["1".into(), "3".into(), "5".into(), "7".into()])
        );
        assert_eq!(Control::of(&sd::SPLITS), Control::Whole(1, 8));
        assert_eq!(Control::of(&sd::SHADOW_RES), Control::PowerOfTwo(16));
        assert_eq!(Control::of(&sd::SPLIT_BLEND), Control::Number(0.0, 0.5));
        assert!(
            matches!(Control::of(&texmap::shadow::filters::vsm::BLEED), Control::Number(lo, hi) if lo == 0.0 && hi < 1.0)
        );
        assert_eq!(
            Control::of(&sd::SPLIT_SCHEME),
            Control::ChoiceAndNumber {
                options: vec!["uniform".into(), "log".into(), "practical".into()],
                word: "practical".into(),
                arg: "lambda".into(),
                lo: 0.0,
                hi: 1.0,
            }
        );
    }
}
