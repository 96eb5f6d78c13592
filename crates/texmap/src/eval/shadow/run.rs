//! Rendering every technique of a view and scoring it against the reference.

use crate::gpu::GpuContext;
use crate::reference::raytrace::Bvh;
use crate::render::{GpuScene, RenderSettings, Renderer};
use crate::scene::{Camera, Light, Scene};
use crate::shadow::ShadowTechnique;
use crate::{Error, Result};
use glam::Vec3;

use super::reference::{reference_fraction_in, reference_image, reference_visibility};
use super::row::ShadowRow;
use super::score::{deep_umbra, score_aux, soft_errors};
use super::settings::{label, timed_frame, ShadowEval};

/// Renders every technique and scores it against the reference.
pub fn evaluate(
    ctx: &GpuContext,
    scene: &Scene,
    camera: Camera,
    light: Light,
    settings: &ShadowEval,
    progress: impl FnMut(&str),
) -> Result<Vec<ShadowRow>> {
    let mut renderer = Renderer::new(ctx);
    evaluate_with(ctx, &mut renderer, scene, camera, light, settings, progress)
}

/// [`evaluate`] with a renderer that outlives it, so that many
/// evaluations (a report's) build their pipelines once.
pub fn evaluate_with(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &Scene,
    camera: Camera,
    light: Light,
    settings: &ShadowEval,
    progress: impl FnMut(&str),
) -> Result<Vec<ShadowRow>> {
    let gpu = GpuScene::upload(ctx, renderer, scene)?;
    let view = View {
        scene,
        gpu: &gpu,
        camera,
        light,
    };
    evaluate_in(ctx, renderer, &view, settings, progress)
}

/// What [`evaluate_in`] scores: a scene (on the CPU and uploaded), a
/// camera and a light.
pub(super) struct View<'a> {
    pub(super) scene: &'a Scene,
    pub(super) gpu: &'a GpuScene,
    pub(super) camera: Camera,
    pub(super) light: Light,
}

/// [`evaluate`] with a renderer and an uploaded scene that outlive it, so
/// that a sweep of views builds its pipelines once.
pub(super) fn evaluate_in(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    view: &View<'_>,
    settings: &ShadowEval,
    mut progress: impl FnMut(&str),
) -> Result<Vec<ShadowRow>> {
    check(ctx, settings, &view.light)?;
    let reference = Reference::trace(view, settings, &mut progress)?;
    let mut rows = Vec::new();
    for t in &settings.techniques {
        if t.needs_directional_light() && view.light.position().is_some() {
            progress(&format!(
                "{}: skipped (splits and warps need a directional light)",
                label(t)
            ));
            continue;
        }
        rows.push(score_technique(
            ctx,
            renderer,
            view,
            settings,
            &reference,
            t,
            &mut progress,
        )?);
    }
    Ok(rows)
}

/// Refuses settings the evaluation cannot run with, and makes the error
/// maps' folder.
fn check(ctx: &GpuContext, settings: &ShadowEval, light: &Light) -> Result<()> {
    if settings.budget == 0 || settings.budget > ctx.max_texture_dim() {
        return Err(Error::param(
            "shadow resolution",
            format!(
                "{} must be in 1..={}",
                settings.budget,
                ctx.max_texture_dim()
            ),
        ));
    }
    settings.check_params(light)?;
    if let Some(dir) = &settings.error_maps {
        crate::image_io::ensure_dir(dir)?;
    }
    Ok(())
}

/// The ray-traced reference of a view, as the scores read it.
struct Reference {
    /// Visibility in [0, 1] and the surface normal, per pixel (`None`
    /// where no receiver is scored).
    fractions: Vec<Option<(f32, Vec3)>>,
    /// The same thresholded at one half, for the hard scores.
    hard: Vec<Option<(bool, Vec3)>>,
    lit: Vec<Option<bool>>,
    umbra: Vec<bool>,
}

impl Reference {
    /// Traces the reference (hard, or over the area light with
    /// `soft_samples`), writes its image beside the error maps and, on
    /// `poles`, reports its penumbra width correlation.
    fn trace(
        view: &View<'_>,
        settings: &ShadowEval,
        progress: &mut impl FnMut(&str),
    ) -> Result<Reference> {
        let (scene, camera, light) = (view.scene, &view.camera, &view.light);
        let size = (settings.width, settings.height);
        let fractions: Vec<Option<(f32, Vec3)>> = match settings.soft_samples {
            Some(samples) => {
                progress(&format!(
                    "ray tracing the area-light reference ({samples} rays a pixel)"
                ));
                reference_fraction_in(&Bvh::build(scene), camera, light, size, samples)
            }
            None => {
                progress("ray tracing the reference");
                reference_visibility(scene, camera, light, size.0, size.1)
                    .into_iter()
                    .map(|r| r.map(|(lit, n)| (if lit { 1.0 } else { 0.0 }, n)))
                    .collect()
            }
        };
        if let Some(dir) = &settings.error_maps {
            let file = dir.join(format!("{}-reference.png", scene.name));
            crate::image_io::save_png_atomic(&file, &reference_image(&fractions, size))?;
        }
        if settings.soft_samples.is_some() && scene.name == crate::scene::poles::NAME {
            let widths =
                crate::eval::penumbra::tip_widths(camera, size, |i| fractions[i].map(|(f, _)| f));
            if let Some(corr) = crate::eval::penumbra::width_correlation(&widths) {
                progress(&format!(
                    "the reference's penumbra width correlation: {corr:.3}"
                ));
            }
        }
        let hard: Vec<Option<(bool, Vec3)>> = fractions
            .iter()
            .map(|r| r.map(|(f, n)| (f >= 0.5, n)))
            .collect();
        let lit: Vec<Option<bool>> = hard.iter().map(|r| r.map(|(lit, _)| lit)).collect();
        let umbra = deep_umbra(&lit, settings.width, settings.height);
        Ok(Reference {
            fractions,
            hard,
            lit,
            umbra,
        })
    }
}

/// Renders one technique (`t`, with the settings' parameters) and scores
/// it against `reference`, writing its error map where asked.
fn score_technique(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    view: &View<'_>,
    settings: &ShadowEval,
    reference: &Reference,
    t: &ShadowTechnique,
    progress: &mut impl FnMut(&str),
) -> Result<ShadowRow> {
    let mut s = timed_frame(t, settings, view.camera, view.light)?;
    s.aux = true;
    let sh = s.shadow.expect("timed frames have a shadow");
    // With the parameters given, which may change the kernel.
    let name = label(&sh.technique);
    progress(&name);
    let out = scored_frame(ctx, renderer, view.gpu, &mut s, settings.repeats)?;
    let aux = out.aux.expect("aux requested");
    let scene = view.scene;
    if let Some(dir) = &settings.error_maps {
        let file = dir.join(format!(
            "{}-{}.png",
            scene.name,
            name.replace([' ', '+'], "-")
        ));
        let img = error_map(&aux, &reference.fractions, settings.width, settings.height);
        crate::image_io::save_png_atomic(&file, &img)?;
    }
    let mut row = score_aux(&reference.hard, &reference.lit, &reference.umbra, &aux);
    if settings.soft_samples.is_some() {
        let fractions = &reference.fractions;
        let (visibility, penumbra) = soft_errors(fractions, &aux);
        row.visibility_mae = Some(visibility);
        row.penumbra_mae = penumbra;
        if scene.name == crate::scene::poles::NAME {
            let size = (settings.width, settings.height);
            let widths = crate::eval::penumbra::tip_widths(&view.camera, size, |i| {
                fractions[i].and(aux.covered(i).then(|| aux.surface[i][3]))
            });
            row.penumbra_width_corr = crate::eval::penumbra::width_correlation(&widths);
        }
    }
    row.scene = scene.name.clone();
    row.technique = name;
    row.texels = out.shadow.as_ref().map_or(sh.texels(), |i| i.texels);
    row.resolution = sh.resolution;
    row.layers = (row.texels / (sh.resolution as u64).pow(2)) as u32;
    row.gpu_ms = out.gpu_ms;
    row.warp_fallbacks = out.shadow.as_ref().map_or(0, |i| i.warp_fallbacks);
    Ok(row)
}

/// A technique's error map: red the reference's visibility, green the
/// technique's (grey-red where the reference scores nothing).
fn error_map(
    aux: &crate::render::AuxImages,
    fractions: &[Option<(f32, Vec3)>],
    w: u32,
    h: u32,
) -> image::RgbaImage {
    image::RgbaImage::from_fn(w, h, |x, y| {
        let i = (y * w + x) as usize;
        let v = if aux.covered(i) {
            aux.surface[i][3]
        } else {
            0.0
        };
        let r = match fractions[i] {
            Some((f, _)) => (f * 255.0).round() as u8,
            None => 80,
        };
        image::Rgba([r, (v * 255.0) as u8, 0, 255])
    })
}

/// The frame a technique is scored on. With `repeats` > 0 a first frame
/// builds pipelines and resources, then `gpu_ms` is the median of
/// `repeats` timed frames (the machines these run on are shared); with 0,
/// one untimed frame.
fn scored_frame(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    gpu: &GpuScene,
    s: &mut RenderSettings,
    repeats: u32,
) -> Result<crate::render::RenderOutput> {
    if repeats == 0 {
        s.timing = false;
        return renderer.render(ctx, gpu, s);
    }
    // Only the last frame is read back.
    renderer.render_unread(ctx, gpu, s)?;
    let mut times = Vec::new();
    for _ in 1..repeats {
        times.extend(renderer.render_unread(ctx, gpu, s)?.0);
    }
    let mut out = renderer.render(ctx, gpu, s)?;
    times.extend(out.gpu_ms);
    times.sort_by(f64::total_cmp);
    out.gpu_ms = times.get(times.len() / 2).copied();
    Ok(out)
}
