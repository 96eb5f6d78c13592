//! The live UV error against ground truth: the left view's final UVs
//! against those of the scene's relief drawn as real geometry
//! ([`BuiltinScene::displaced_geometry`], `texmap::eval::uv_error`), at a
//! quarter of the window's size. Built-in `wall`, `shapes`, `sphere` and
//! `torus` as loaded (a dropped map has no reference). Both frames are
//! drawn on the main thread when the view changes, at most four times a
//! second.

use std::time::{Duration, Instant};
use texmap::eval::uv_error::{self, UvScore};
use texmap::gpu::GpuContext;
use texmap::render::{GpuScene, RenderSettings, Renderer};
use texmap::scene::{BuiltinParams, BuiltinScene, Camera, Scene};

/// How finely `sphere` and `torus` are tessellated for the reference.
const DETAIL: u32 = 4;
/// The shortest time between two scores.
const INTERVAL: Duration = Duration::from_millis(250);

/// What a score was drawn for; a changed key makes it stale.
#[derive(Clone, Debug, PartialEq)]
pub struct Key {
    pub camera: Camera,
    pub size: (u32, u32),
    /// The left configuration, all its parameters.
    pub config: super::panels::Config,
    pub scene_id: usize,
    pub height_scale: Option<f32>,
}

/// The reference of one scene and height scale.
struct Truth {
    scene_id: usize,
    height_scale: Option<f32>,
    /// `None`: the scene has no reference.
    gpu: Option<(GpuScene, (u32, u32))>,
}

#[derive(Default)]
pub struct LiveUv {
    truth: Option<Truth>,
    pub last: Option<(Key, Result<UvScore, String>)>,
    scored_at: Option<Instant>,
}

impl LiveUv {
    /// Scores the view of `key` unless it is current or the last score is
    /// under [`INTERVAL`] old. `builtin`: the scene's kind and parameters
    /// while it is a built-in one as loaded.
    pub fn update(
        &mut self,
        ctx: &GpuContext,
        renderer: &mut Renderer,
        scene: (&Scene, &GpuScene),
        builtin: Option<(BuiltinScene, &BuiltinParams)>,
        settings: &RenderSettings,
        key: Key,
    ) {
        if self.last.as_ref().is_some_and(|(k, _)| *k == key)
            || self.scored_at.is_some_and(|t| t.elapsed() < INTERVAL)
        {
            return;
        }
        let stale = |t: &Truth| t.scene_id != key.scene_id || t.height_scale != key.height_scale;
        if self.truth.as_ref().is_none_or(stale) {
            self.truth = Some(Truth {
                scene_id: key.scene_id,
                height_scale: key.height_scale,
                gpu: reference(ctx, renderer, scene.0, builtin, key.height_scale),
            });
        }
        let result = match &self.truth.as_ref().expect("just set").gpu {
            None => {
                Err("live UV error: only on wall, shapes, sphere and torus as built in".to_string())
            }
            Some((truth, texels)) => {
                uv_error::score_frame(ctx, renderer, scene.1, truth, settings, *texels)
                    .map_err(|e| format!("live UV error: {e}"))
            }
        };
        self.last = Some((key, result));
        self.scored_at = Some(Instant::now());
    }

    /// The overlay's line.
    pub fn line(&self) -> String {
        match &self.last {
            Some((k, Ok(s))) => format!(
                "UV vs displaced geometry at {}x{}: mean {:.2}, p95 {:.2} texels over {} px",
                k.size.0, k.size.1, s.mean_texels, s.p95_texels, s.pixels
            ),
            Some((_, Err(e))) => e.clone(),
            None => "UV vs displaced geometry: drawing the reference…".into(),
        }
    }
}

/// The displaced geometry of `builtin` at `height_scale`, uploaded, with
/// the height map's size.
fn reference(
    ctx: &GpuContext,
    renderer: &Renderer,
    scene: &Scene,
    builtin: Option<(BuiltinScene, &BuiltinParams)>,
    height_scale: Option<f32>,
) -> Option<(GpuScene, (u32, u32))> {
    let (kind, params) = builtin?;
    let params = BuiltinParams {
        height_scale: height_scale.or(params.height_scale),
        ..params.clone()
    };
    let truth = kind.displaced_geometry(&params, DETAIL)?;
    let h = scene.materials.first()?.height_map.as_ref()?;
    let gpu = GpuScene::upload(ctx, renderer, &truth).ok()?;
    Some((gpu, (h.width, h.height)))
}
