//! `eval stability`: whether shadows swim as the camera moves.
//!
//! The camera moves in sub-texel steps: 16 frames along a short dolly (eye
//! and target slide along the view) and 16 frames of yaw (the view turns
//! about the world's up axis). The shadow maps of each frame are fitted to
//! (and split for) the moving camera, while the image is drawn from one
//! fixed observer: the dolly's last camera, whose frustum every earlier one
//! holds, or the yaw's middle one, with the pixels the turn sweeps in at
//! the sides left out. Every pixel then keeps its surface point, the
//! ray-traced reference stays put, and any change is the shadow's own.
//!
//! * `flicker_pct`: the share of receiver pixels whose thresholded
//!   visibility changes between consecutive frames where the reference's
//!   does not (here: anywhere). A map refitted to the moving view
//!   resamples the scene on a shifted texel grid, so its jagged edges
//!   crawl; a stabilised map (Valient 2008) keeps its grid fixed in the
//!   world and its texels' size, so its shadows hold still.
//! * `edge_shift_px`: the mean distance, in screen pixels, from each
//!   shadow-edge pixel of one frame to the nearest of the next's (both
//!   ways, capped at [`EDGE_SEARCH_PX`]).

use super::shadow::{label, reference_visibility_in, SAME_SURFACE_COS};
use crate::gpu::GpuContext;
use crate::reference::raytrace::Bvh;
use crate::render::{GpuScene, RenderSettings, Renderer};
use crate::scene::{Camera, Light, Scene};
use crate::shadow::{ShadowSettings, ShadowTechnique, ShadowWarp};
use crate::surface::SurfaceTechnique;
use crate::{Error, Result};
use glam::{Quat, Vec3};

/// Edges farther than this (pixels) from any edge of the other frame count
/// as this far.
pub const EDGE_SEARCH_PX: i32 = 8;

/// How the camera moves between frames.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Motion {
    /// Eye and target slide along the view direction by `step` a frame.
    Dolly,
    /// The view turns about the world's up axis through the eye, by
    /// `step` / (eye-to-target distance) radians a frame, so the target
    /// moves `step` a frame.
    Yaw,
}

impl Motion {
    pub const ALL: [Motion; 2] = [Motion::Dolly, Motion::Yaw];

    pub fn name(self) -> &'static str {
        match self {
            Motion::Dolly => "dolly",
            Motion::Yaw => "yaw",
        }
    }
}

/// What to evaluate.
#[derive(Clone, Debug)]
pub struct StabilityEval {
    pub width: u32,
    pub height: u32,
    /// Texel budget, as in [`super::shadow::ShadowEval::budget`].
    pub budget: u32,
    pub techniques: Vec<ShadowTechnique>,
    /// Frames per motion (at least 2).
    pub frames: u32,
    /// World distance moved per frame; `None`: a quarter of the finest
    /// texel of the techniques' unwarped maps in the first frame (warped
    /// maps' texels vary across the map), or of all maps where none is
    /// unwarped.
    pub step: Option<f32>,
    /// Parameters set on every technique that takes them; each must be
    /// taken by one. Stabilisation is this evaluation's own to switch.
    pub params: Vec<crate::shadow::settings::ParamText>,
}

impl Default for StabilityEval {
    fn default() -> Self {
        StabilityEval {
            width: 640,
            height: 360,
            budget: 2048,
            techniques: super::shadow::default_techniques(),
            frames: 16,
            step: None,
            params: Vec::new(),
        }
    }
}

/// One technique's row under one motion.
#[derive(Clone, Debug, serde::Serialize)]
pub struct StabilityRow {
    pub scene: String,
    pub technique: String,
    pub stabilize: bool,
    pub motion: Motion,
    pub frames: u32,
    /// World distance per frame.
    pub step: f32,
    pub flicker_pct: f64,
    pub edge_shift_px: f64,
}

/// The cameras of `motion`: `frames` of them, `step` apart.
pub fn camera_path(camera: &Camera, motion: Motion, step: f32, frames: u32) -> Vec<Camera> {
    let forward = camera.forward();
    let distance = (camera.target - camera.eye).length().max(1e-6);
    (0..frames)
        .map(|k| {
            let k = k as f32;
            match motion {
                Motion::Dolly => Camera {
                    eye: camera.eye + forward * (step * k),
                    target: camera.target + forward * (step * k),
                    ..*camera
                },
                Motion::Yaw => {
                    let turn = Quat::from_rotation_y(step / distance * k);
                    Camera {
                        target: camera.eye + turn * (camera.target - camera.eye),
                        ..*camera
                    }
                }
            }
        })
        .collect()
}

/// The finest texel (world width) over the first-frame maps of `settings`.
fn finest_texel(
    settings: &[ShadowSettings],
    camera: &Camera,
    aspect: f32,
    scene: &Scene,
    light: &Light,
) -> Result<f32> {
    let (bounds, objects) = (scene.bounds(), scene.instance_bounds());
    let mut finest = f32::INFINITY;
    for s in settings {
        let plan = crate::shadow::plan::plan_maps(s, camera, aspect, &bounds, &objects, light)?;
        for f in &plan.frusta {
            if f.texel_world_size > 0.0 {
                finest = finest.min(f.texel_world_size);
            }
        }
    }
    if finest.is_finite() {
        Ok(finest)
    } else {
        Err(Error::param(
            "stability step",
            "no shadow map to size it from",
        ))
    }
}

/// The settings to run: every technique without `--stabilize`, and those
/// whose maps are not warped with it too.
pub fn variants(settings: &StabilityEval, light: &Light) -> Result<Vec<ShadowSettings>> {
    crate::shadow::settings::check_taken(&settings.params, &settings.techniques)?;
    if let Some((p, _)) = settings
        .params
        .iter()
        .find(|(p, _)| p.flag == crate::shadow::descriptor::STABILIZE.flag)
    {
        return Err(Error::param(
            p.flag,
            "eval stability runs every technique with and without it",
        ));
    }
    let mut v = Vec::new();
    for t in &settings.techniques {
        for stabilize in [false, true] {
            if stabilize && t.warp != ShadowWarp::NONE {
                continue;
            }
            let mut s = ShadowSettings::new(*t);
            s.set_taken(&settings.params, u32::MAX)?;
            // After the flags, which may change the layer count.
            s.share_budget(settings.budget, light);
            s.stabilize = stabilize;
            v.push(s);
        }
    }
    Ok(v)
}

/// Renders and scores every technique, with and without stabilisation,
/// under both motions. `progress` gets one message per step.
pub fn evaluate(
    ctx: &GpuContext,
    scene: &Scene,
    camera: Camera,
    light: Light,
    settings: &StabilityEval,
    mut progress: impl FnMut(&str),
) -> Result<Vec<StabilityRow>> {
    if settings.frames < 2 {
        return Err(Error::param(
            "frames",
            format!("{} (need at least 2)", settings.frames),
        ));
    }
    if let Some(step) = settings.step {
        if !(step.is_finite() && step > 0.0) {
            return Err(Error::param(
                "step",
                format!("{step} is not a positive number"),
            ));
        }
    }
    let aspect = settings.width as f32 / settings.height as f32;
    let runs: Vec<ShadowSettings> = variants(settings, &light)?
        .into_iter()
        .filter(|s| !(s.technique.needs_directional_light() && light.position().is_some()))
        .collect();
    let unwarped: Vec<ShadowSettings> = runs
        .iter()
        .filter(|s| s.technique.warp == ShadowWarp::NONE)
        .copied()
        .collect();
    let sizing = if unwarped.is_empty() {
        &runs
    } else {
        &unwarped
    };
    let step = match settings.step {
        Some(s) => s,
        None => 0.25 * finest_texel(sizing, &camera, aspect, scene, &light)?,
    };
    let bvh = Bvh::build(scene);
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, scene)?;
    let (w, h) = (settings.width, settings.height);
    let mut rows = Vec::new();
    for motion in Motion::ALL {
        let cameras = camera_path(&camera, motion, step, settings.frames);
        let observer = observer(&cameras, motion);
        progress(&format!("{}: ray tracing the fixed view", motion.name()));
        let reference = reference_visibility_in(&bvh, &observer, &light, w, h);
        let margin = swept_columns(&camera, motion, step, settings.frames, aspect, w);
        for s in &runs {
            progress(&format!(
                "{}: {}{}",
                motion.name(),
                label(&s.technique),
                if s.stabilize { " --stabilize" } else { "" }
            ));
            let frames = cameras
                .iter()
                .map(|c| {
                    let mut r = RenderSettings::new(w, h, SurfaceTechnique::FLAT, observer);
                    r.shadow_camera = Some(*c);
                    r.lights = vec![light];
                    r.aux = true;
                    r.shadow = Some(*s);
                    let aux = renderer.render(ctx, &gpu, &r)?.aux.expect("aux requested");
                    Ok((0..reference.len())
                        .map(|i| {
                            let (_, n) = reference[i]?;
                            let x = i as u32 % w;
                            let gpu_n = Vec3::from_slice(&aux.normals[i][..3]);
                            let scored = aux.covered(i)
                                && gpu_n.dot(n) >= SAME_SURFACE_COS
                                && x >= margin
                                && x + margin < w;
                            scored.then(|| aux.surface[i][3] >= 0.5)
                        })
                        .collect::<Vec<Option<bool>>>())
                })
                .collect::<Result<Vec<_>>>()?;
            let lit: Vec<Option<bool>> = reference.iter().map(|r| r.map(|(l, _)| l)).collect();
            let pairs = (frames.len() - 1) as f64;
            let flicker = frames
                .windows(2)
                .map(|f| flicker_pct((&f[0], &f[1]), (&lit, &lit)))
                .sum::<f64>()
                / pairs;
            let shift = frames
                .windows(2)
                .map(|f| edge_shift(&f[0], &f[1], w, h))
                .sum::<f64>()
                / pairs;
            rows.push(StabilityRow {
                scene: scene.name.clone(),
                technique: label(&s.technique),
                stabilize: s.stabilize,
                motion,
                frames: settings.frames,
                step,
                flicker_pct: flicker,
                edge_shift_px: shift,
            });
        }
    }
    Ok(rows)
}

/// The fixed view of a motion: the dolly's last camera (every earlier one,
/// behind it on the same axis, sees all it sees), the yaw's middle one.
fn observer(cameras: &[Camera], motion: Motion) -> Camera {
    match motion {
        Motion::Dolly => *cameras.last().expect("at least two frames"),
        Motion::Yaw => cameras[cameras.len() / 2],
    }
}

/// Image columns at each side that some frame of the yaw turns out of
/// view, plus two; none for the dolly.
fn swept_columns(
    camera: &Camera,
    motion: Motion,
    step: f32,
    frames: u32,
    aspect: f32,
    w: u32,
) -> u32 {
    if motion == Motion::Dolly {
        return 0;
    }
    let distance = (camera.target - camera.eye).length().max(1e-6);
    let half_turn = step / distance * frames as f32 * 0.5;
    let tan_x = (camera.fov_y * 0.5).tan() * aspect;
    // The image's edge column after turning by half the yaw, in NDC.
    let edge = (tan_x.atan() - half_turn).tan() / tan_x;
    (((1.0 - edge) * w as f32 * 0.5).ceil() as u32 + 2).min(w / 4)
}

/// The share (percent) of pixels scored in both frames whose visibility
/// changes between them while the reference's stays.
pub fn flicker_pct(
    (a, b): (&[Option<bool>], &[Option<bool>]),
    (ref_a, ref_b): (&[Option<bool>], &[Option<bool>]),
) -> f64 {
    let (mut scored, mut flicked) = (0usize, 0usize);
    for i in 0..a.len() {
        let (Some(x), Some(y), Some(rx), Some(ry)) = (a[i], b[i], ref_a[i], ref_b[i]) else {
            continue;
        };
        if rx != ry {
            continue;
        }
        scored += 1;
        flicked += (x != y) as usize;
    }
    100.0 * flicked as f64 / scored.max(1) as f64
}

/// Pixels on a shadow edge: shadowed, with a lit 4-neighbour.
fn edge_pixels(v: &[Option<bool>], w: u32, h: u32) -> Vec<(i32, i32)> {
    let (w, h) = (w as i32, h as i32);
    let at = |x: i32, y: i32| {
        (x >= 0 && y >= 0 && x < w && y < h)
            .then(|| v[(y * w + x) as usize])
            .flatten()
    };
    let mut out = Vec::new();
    for y in 0..h {
        for x in 0..w {
            if at(x, y) != Some(false) {
                continue;
            }
            let lit_beside = [(1, 0), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .any(|(dx, dy)| at(x + dx, y + dy) == Some(true));
            if lit_beside {
                out.push((x, y));
            }
        }
    }
    out
}

/// The mean, both ways, of each edge pixel's distance to the other frame's
/// nearest edge pixel, capped at [`EDGE_SEARCH_PX`]; 0 when neither frame
/// has an edge.
pub fn edge_shift(a: &[Option<bool>], b: &[Option<bool>], w: u32, h: u32) -> f64 {
    let (ea, eb) = (edge_pixels(a, w, h), edge_pixels(b, w, h));
    if ea.is_empty() && eb.is_empty() {
        return 0.0;
    }
    let one_way = |from: &[(i32, i32)], to: &[(i32, i32)]| -> f64 {
        let mut grid = vec![false; (w * h) as usize];
        for &(x, y) in to {
            grid[(y * w as i32 + x) as usize] = true;
        }
        let r = EDGE_SEARCH_PX;
        from.iter()
            .map(|&(x, y)| {
                let mut best = (r * r) as f64;
                for dy in -r..=r {
                    for dx in -r..=r {
                        let (px, py) = (x + dx, y + dy);
                        if px >= 0
                            && py >= 0
                            && px < w as i32
                            && py < h as i32
                            && grid[(py * w as i32 + px) as usize]
                        {
                            best = best.min((dx * dx + dy * dy) as f64);
                        }
                    }
                }
                best.sqrt().min(r as f64)
            })
            .sum()
    };
    (one_way(&ea, &eb) + one_way(&eb, &ea)) / (ea.len() + eb.len()) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flicker_counts_changes_only_where_the_reference_holds() {
        let a = [Some(true), Some(true), Some(false), None, Some(true)];
        let b = [Some(false), Some(true), Some(true), Some(true), Some(false)];
        let ra = [Some(true), Some(true), Some(true), Some(true), Some(true)];
        let rb = [Some(true), Some(true), Some(true), Some(true), Some(false)];
        // Pixel 3 is unscored, pixel 4's reference changes: of 0, 1, 2,
        // pixels 0 and 2 flicker.
        let pct = flicker_pct((&a, &b), (&ra, &rb));
        assert!((pct - 200.0 / 3.0).abs() < 1e-9, "{pct}");
    }

    #[test]
    fn an_edge_moved_by_k_pixels_shifts_by_k() {
        let (w, h) = (32u32, 8u32);
        let mask =
            |edge: u32| -> Vec<Option<bool>> { (0..w * h).map(|i| Some(i % w >= edge)).collect() };
        assert_eq!(edge_shift(&mask(10), &mask(10), w, h), 0.0);
        let s = edge_shift(&mask(10), &mask(13), w, h);
        assert!((s - 3.0).abs() < 1e-9, "{s}");
        let far = edge_shift(&mask(2), &mask(30), w, h);
        assert_eq!(far, EDGE_SEARCH_PX as f64);
    }

    #[test]
    fn paths_move_by_the_step() {
        let camera = Camera::look_at(Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.0, 2.0, -10.0));
        let dolly = camera_path(&camera, Motion::Dolly, 0.01, 4);
        assert_eq!(dolly.len(), 4);
        assert!((dolly[3].eye - camera.eye - Vec3::new(0.0, 0.0, -0.03)).length() < 1e-6);
        let yaw = camera_path(&camera, Motion::Yaw, 0.01, 4);
        let moved = (yaw[1].target - camera.target).length();
        assert!(
            (moved - 0.01).abs() < 1e-5 && yaw[1].eye == camera.eye,
            "{moved}"
        );
    }
}
