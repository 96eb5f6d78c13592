//! Frame statistics (`Stats`): which frames write GPU timestamps, the times
//! measured, and the lines they make: the timings overlay and a scripted
//! run's summary.

use super::live_error::LiveError;
use super::live_uv::LiveUv;
use super::script;
use super::state::State;

/// GPU timestamps are written on the first TIMED_FIRST frames (the first
/// builds pipelines) and then on one frame in TIMED_EVERY, and the overlay
/// shows the latest: on lavapipe each timestamp waits for the work
/// recorded before it, which cost about 2% of the frame rate when every
/// frame was timed (`--versus-render`, 0.98 against 1.00).
const TIMED_FIRST: u32 = 3;
const TIMED_EVERY: u32 = 8;

/// Frame times kept for the overlay's medians.
const HISTORY: usize = 60;

/// Whether frame `frames` (counted from 0) writes GPU timestamps.
pub fn timed(frames: u32) -> bool {
    frames < TIMED_FIRST || frames.is_multiple_of(TIMED_EVERY)
}

/// Measured costs, for the overlay.
#[derive(Default)]
pub struct Stats {
    pub frame_ms: Vec<f64>,
    /// `--versus-render`: the viewer's frame beside `render`'s, per round.
    pub versus: Vec<script::Round>,
    /// egui's CPU time: layout, tessellation, uploads.
    pub ui_ms: Vec<f64>,
    /// GPU time of the composite and of egui's pass, where timestamps can
    /// be written inside encoders.
    compose_gpu_ms: Vec<f64>,
    ui_gpu_ms: Vec<f64>,
    /// The UI's GPU times are still those of the first TIMED_FIRST frames,
    /// which build pipelines and first draw the panel's cache; the first
    /// later time replaces them.
    ui_gpu_warming: bool,
    /// Per half: the last frame's GPU ms by pass.
    pub passes: [Vec<(&'static str, f64)>; 2],
    pub timestamps: bool,
}

impl Stats {
    pub fn push(v: &mut Vec<f64>, x: f64) {
        if v.len() == HISTORY {
            v.remove(0);
        }
        v.push(x);
    }

    /// The GPU times of frame `frames`'s composite and UI pass.
    pub fn push_ui_gpu(&mut self, frames: u32, compose: f64, ui: f64) {
        if frames < TIMED_FIRST {
            self.ui_gpu_warming = true;
        } else if std::mem::take(&mut self.ui_gpu_warming) {
            self.compose_gpu_ms.clear();
            self.ui_gpu_ms.clear();
        }
        Stats::push(&mut self.compose_gpu_ms, compose);
        Stats::push(&mut self.ui_gpu_ms, ui);
    }

    /// The overlay's lines: frame time, UI time, GPU time per pass.
    pub fn overlay_lines(&self, state: &State, live: &LiveError, live_uv: &LiveUv) -> Vec<String> {
        let s = self;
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
        let halves = if state.compare { 2 } else { 1 };
        for i in 0..halves {
            let label = state.configs[i].label();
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
        if state.live_error {
            lines.push(live_error_line(live, state));
        }
        if state.live_uv {
            lines.push(live_uv.line());
        }
        lines
    }

    /// A scripted run's summary on stderr, after `frames` frames in a
    /// window of `size`.
    pub fn report_script(
        &self,
        frames: u32,
        state: &State,
        live: &LiveError,
        live_uv: &LiveUv,
        size: (u32, u32),
    ) {
        let s = self;
        eprintln!(
            "view: {} frames, median frame {:.1} ms; UI CPU {:.2} ms, GPU {:.2} ms; composite GPU {:.2} ms",
            frames,
            script::median(&s.frame_ms),
            script::median(&s.ui_ms),
            script::median(&s.ui_gpu_ms),
            script::median(&s.compose_gpu_ms)
        );
        if state.live_error {
            eprintln!("view: {}", live_error_line(live, state));
        }
        if state.live_uv {
            eprintln!("view: {}", live_uv.line());
        }
        if let Some((median, p10, p90, n)) = script::versus_ratio(&s.versus) {
            let (w, h) = size;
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

/// The live shadow error's line: the last score, or what it waits for.
fn live_error_line(live: &LiveError, state: &State) -> String {
    match &live.last {
        Some((k, _, row)) => format!(
            "shadows vs ray-traced at {}x{}: {:.2}% misclassified (false lit {:.2}%, false shadow {:.2}%){}",
            k.size.0,
            k.size.1,
            row.misclassified_pct,
            row.false_lit_pct,
            row.false_shadow_pct,
            if live.busy() { ", updating" } else { "" }
        ),
        None if state.configs[0].shadow.is_none() => "live error: no shadow technique".into(),
        None => "shadows vs ray-traced: tracing the reference…".into(),
    }
}
