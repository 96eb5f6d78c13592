//! `eval shadow`: shadow-map techniques against ray-traced shadows.
//!
//! Every technique gets the same budget of shadow-map texels (one 2048² map
//! against three 1182² splits). The reference casts, for every pixel, the
//! camera ray into a BVH of the scene's triangles and then a ray from the hit
//! toward the light ([`crate::reference::raytrace`]); it shares no code with
//! the GPU passes.

use crate::gpu::GpuContext;
use crate::reference::raytrace::Bvh;
use crate::render::{GpuScene, RenderSettings, Renderer};
use crate::scene::{Camera, Light, Scene};
use crate::shadow::settings::{check_taken, ParamText};
use crate::shadow::technique::names;
use crate::shadow::{MomentPrecision, ShadowSettings, ShadowTechnique, ShadowWarp};
use crate::surface::SurfaceTechnique;
use crate::{Error, Result};
use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

/// A view whose reference has fewer than this share (percent) of its scored
/// receiver pixels in shadow, or fewer lit, is vacuous: every technique
/// scores near zero on it and the scores measure nothing.
pub const VACUOUS_PCT: f64 = 1.0;

/// The least cosine between the GPU's and the reference's normals at a
/// pixel for both to be taken as seeing the same surface.
pub const SAME_SURFACE_COS: f32 = 0.8;

/// One technique's row.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct ShadowRow {
    pub scene: String,
    pub technique: String,
    /// Shadow-map texels used (all layers).
    pub texels: u64,
    pub resolution: u32,
    pub layers: u32,
    /// Hard visibility (thresholded at 0.5) against the reference, over
    /// pixels whose surface faces the light (and is the surface the GPU
    /// drew there).
    pub misclassified_pct: f64,
    /// Half-width of the 95% confidence interval of `misclassified_pct`,
    /// in points: blocks of [`CI_BLOCK`]² pixels taken as the independent
    /// samples (neighbouring pixels share shadow edges, so pixels are not),
    /// the ratio estimator's standard error over blocks, times 1.96.
    pub misclassified_ci95: f64,
    /// Pixels the reference has in shadow, of the same pixels.
    pub reference_shadowed_pct: f64,
    /// Whether the view measures nothing: no pixel scored, or under
    /// [`VACUOUS_PCT`] of them shadowed or under it lit in the reference.
    /// Tables print a dash for such a row's scores.
    pub vacuous: bool,
    pub false_lit_pct: f64,
    pub false_shadow_pct: f64,
    /// Pixels deep in the reference umbra (their 5×5 neighbourhood all
    /// shadowed) that the technique lights above 0.1.
    pub umbra_bleeding_pct: f64,
    /// Median GPU time of a whole frame (shadow passes, prefiltering and
    /// the forward pass), from timestamp queries.
    pub gpu_ms: Option<f64>,
    /// Maps whose warp (lispsm, psm) degenerated for this view and light
    /// and fell back to the orthographic fit.
    pub warp_fallbacks: u32,
    /// The sun's azimuth (degrees clockwise from −Z) in a [`sun_sweep`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sun_azimuth_deg: Option<f32>,
    /// Against the area-light reference ([`ShadowEval::soft_samples`]):
    /// mean absolute visibility error over the scored pixels.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub visibility_mae: Option<f64>,
    /// The same over the pixels whose reference lies strictly inside
    /// [`PENUMBRA`]; `None` where the view has none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub penumbra_mae: Option<f64>,
    /// On `poles` with an area light: the correlation between each post's
    /// penumbra width at its shadow's tip and its height
    /// ([`super::penumbra`]); near 1 where shadows harden toward contact.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub penumbra_width_corr: Option<f64>,
}

/// What to evaluate.
#[derive(Clone, Debug)]
pub struct ShadowEval {
    pub width: u32,
    pub height: u32,
    /// Side of the single map that sets the texel budget.
    pub budget: u32,
    pub techniques: Vec<ShadowTechnique>,
    /// Timed frames per technique, after one warm-up frame; the median is
    /// reported. 0 renders one untimed frame (`gpu_ms` is `None`), for
    /// sweeps that only score.
    pub repeats: u32,
    /// Moment storage of vsm and evsm.
    pub moment_precision: MomentPrecision,
    /// Where to write one error map per technique: red is the reference
    /// (255 lit, 0 shadowed, 80 not scored), green the technique's
    /// visibility. Yellow and black agree; pure red is false shadow, pure
    /// green false light. The reference itself goes there too, as
    /// `{scene}-reference.png`: grey from 40 (shadowed) to 255 (lit), black
    /// where not scored.
    pub error_maps: Option<std::path::PathBuf>,
    /// Parameters set on every technique that takes them
    /// ([`ShadowSettings::set_param`]), after the budget and the moment
    /// storage; each must be taken by at least one technique.
    pub params: Vec<ParamText>,
    /// Score against the area-light reference with this many shadow rays a
    /// pixel ([`crate::reference::area_light`]; the light's size sets the
    /// disk), adding `visibility_mae` and `penumbra_mae`; `None`: the hard
    /// reference, one ray a pixel.
    pub soft_samples: Option<u32>,
}

impl Default for ShadowEval {
    fn default() -> Self {
        ShadowEval {
            width: 960,
            height: 540,
            budget: 2048,
            techniques: default_techniques(),
            repeats: 3,
            moment_precision: MomentPrecision::Auto,
            error_maps: None,
            params: Vec::new(),
            soft_samples: None,
        }
    }
}

impl ShadowEval {
    /// Fails, in one line, on a parameter that no technique takes or a
    /// value out of its range.
    fn check_params(&self, light: &Light) -> Result<()> {
        check_taken(&self.params, &self.techniques)?;
        for t in &self.techniques {
            budgeted(t, self, light)?;
        }
        Ok(())
    }
}

/// Every technique of [`names`] with its defaults: the unwarped depth maps
/// first (each single-map filter also at its descriptor's `eval_sizes`:
/// pcf 3, 5 and 7), then the moment maps and the warped ones, each group in
/// the order of `names`.
pub fn default_techniques() -> Vec<ShadowTechnique> {
    let (depth, others): (Vec<_>, Vec<_>) = names()
        .iter()
        .filter_map(|n| ShadowTechnique::parse(n).expect("every listed name parses"))
        .partition(|t| t.filter.descriptor().moments().is_none() && t.warp == ShadowWarp::NONE);
    let sizes = |t: ShadowTechnique| {
        let d = t.filter.descriptor();
        match d.size_param {
            Some(p) if t.splits.is_none() && !d.eval_sizes.is_empty() => d
                .eval_sizes
                .iter()
                .map(|&k| ShadowTechnique {
                    filter: t.filter.with(p, k),
                    ..t
                })
                .collect(),
            _ => vec![t],
        }
    };
    depth.into_iter().flat_map(sizes).chain(others).collect()
}

/// A technique's name with its kernel (`pcf 5x5`).
pub fn label(t: &ShadowTechnique) -> String {
    t.label()
}

/// The reference per pixel: `None` where the camera ray misses, the surface
/// faces away from the light or lies outside a point or spot light's range
/// or cone, else whether the light reaches it, with the unit normal of the
/// triangle hit (facing the camera).
pub fn reference_visibility(
    scene: &Scene,
    camera: &Camera,
    light: &Light,
    width: u32,
    height: u32,
) -> Vec<Option<(bool, Vec3)>> {
    reference_visibility_in(&Bvh::build(scene), camera, light, width, height)
}

/// [`reference_visibility`] in a BVH built once for many frames.
pub fn reference_visibility_in(
    bvh: &Bvh,
    camera: &Camera,
    light: &Light,
    width: u32,
    height: u32,
) -> Vec<Option<(bool, Vec3)>> {
    per_receiver(bvh, camera, light, width, height, |p, n, _| {
        bvh.point_lit(p, n, light)
    })
}

/// The area-light reference: as [`reference_visibility_in`], with the
/// share of the light's disk each pixel sees
/// ([`Bvh::light_fraction`], `samples` rays a pixel, rotated per pixel).
pub fn reference_fraction_in(
    bvh: &Bvh,
    camera: &Camera,
    light: &Light,
    (width, height): (u32, u32),
    samples: u32,
) -> Vec<Option<(f32, Vec3)>> {
    use crate::reference::area_light::pixel_rotation;
    per_receiver(bvh, camera, light, width, height, |p, n, i| {
        bvh.light_fraction(p, n, light, samples, pixel_rotation(i))
    })
}

/// For each pixel whose camera ray hits a surface facing `light` inside
/// its reach, `f(point, normal, pixel index)` and the triangle's unit
/// normal (facing the camera); `None` elsewhere. In parallel.
fn per_receiver<T: Send>(
    bvh: &Bvh,
    camera: &Camera,
    light: &Light,
    width: u32,
    height: u32,
    f: impl Fn(Vec3, Vec3, u32) -> T + Sync,
) -> Vec<Option<(T, Vec3)>> {
    let aspect = width as f32 / height as f32;
    let clip_to_world = camera.world_to_clip(aspect).inverse();
    (0..width * height)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (i % width, i / width);
            let ndc = Vec2::new(
                (x as f32 + 0.5) / width as f32 * 2.0 - 1.0,
                1.0 - (y as f32 + 0.5) / height as f32 * 2.0,
            );
            let unproject = |z: f32| {
                let p = clip_to_world * Vec4::new(ndc.x, ndc.y, z, 1.0);
                p.truncate() / p.w
            };
            let (near, far) = (unproject(0.0), unproject(1.0));
            let dir = far - near;
            let (t, tri) = bvh.closest_hit(near, dir, 1.0)?;
            let p = near + dir * t;
            let [a, b, c] = bvh.triangle(tri);
            let mut n = (b - a).cross(c - a).normalize_or_zero();
            if n.dot(dir) > 0.0 {
                n = -n;
            }
            // Back onto the triangle's plane: the ray parameter's rounding
            // grows with the ray's length, the plane's with |p| only.
            let p = p - n * (p - a).dot(n);
            let facing = match light.position() {
                None => n.dot(-light_travel(light)) > 1e-3,
                Some(position) => n.dot((position - p).normalize_or_zero()) > 1e-3,
            };
            if !facing || !light.reaches(p) {
                return None;
            }
            Some((f(p, n, i), n))
        })
        .collect()
}

/// Renders every technique and scores it against the reference.
/// The settings of `t` within the texel budget: a point light's six cube
/// faces share it as splits do.
fn budgeted(t: &ShadowTechnique, settings: &ShadowEval, light: &Light) -> Result<ShadowSettings> {
    let mut s = ShadowSettings::new(*t);
    s.moment_precision = settings.moment_precision;
    s.set_taken(&settings.params, u32::MAX)?;
    // After the flags, which may change the layer count.
    s.share_budget(settings.budget, light);
    Ok(s)
}

/// A timed frame of `t` within the budget, the scene's surfaces flat.
fn timed_frame(
    t: &ShadowTechnique,
    settings: &ShadowEval,
    camera: Camera,
    light: Light,
) -> Result<RenderSettings> {
    let mut s = RenderSettings::new(
        settings.width,
        settings.height,
        SurfaceTechnique::FLAT,
        camera,
    );
    s.lights = vec![light];
    s.timing = true;
    s.shadow = Some(budgeted(t, settings, &light)?);
    Ok(s)
}

fn light_travel(light: &Light) -> Vec3 {
    match *light {
        Light::Directional { direction, .. } => direction.normalize_or(Vec3::NEG_Y),
        _ => Vec3::ZERO,
    }
}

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
struct View<'a> {
    scene: &'a Scene,
    gpu: &'a GpuScene,
    camera: Camera,
    light: Light,
}

/// [`evaluate`] with a renderer and an uploaded scene that outlive it, so
/// that a sweep of views builds its pipelines once.
fn evaluate_in(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    view: &View<'_>,
    settings: &ShadowEval,
    mut progress: impl FnMut(&str),
) -> Result<Vec<ShadowRow>> {
    let (scene, gpu, camera, light) = (view.scene, view.gpu, view.camera, view.light);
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
    settings.check_params(&light)?;
    if let Some(dir) = &settings.error_maps {
        crate::image_io::ensure_dir(dir)?;
    }
    let size = (settings.width, settings.height);
    let fractions = match settings.soft_samples {
        Some(samples) => {
            progress(&format!(
                "ray tracing the area-light reference ({samples} rays a pixel)"
            ));
            reference_fraction_in(&Bvh::build(scene), &camera, &light, size, samples)
        }
        None => {
            progress("ray tracing the reference");
            reference_visibility(scene, &camera, &light, size.0, size.1)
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
        let widths = super::penumbra::tip_widths(&camera, size, |i| fractions[i].map(|(f, _)| f));
        if let Some(corr) = super::penumbra::width_correlation(&widths) {
            progress(&format!(
                "the reference's penumbra width correlation: {corr:.3}"
            ));
        }
    }
    // Hard scores threshold the reference at one half.
    let reference: Vec<Option<(bool, Vec3)>> = fractions
        .iter()
        .map(|r| r.map(|(f, n)| (f >= 0.5, n)))
        .collect();
    let reference_lit: Vec<Option<bool>> =
        reference.iter().map(|r| r.map(|(lit, _)| lit)).collect();
    let umbra = deep_umbra(&reference_lit, settings.width, settings.height);
    let mut rows = Vec::new();
    for t in &settings.techniques {
        if t.needs_directional_light() && light.position().is_some() {
            progress(&format!(
                "{}: skipped (splits and warps need a directional light)",
                label(t)
            ));
            continue;
        }
        let mut s = timed_frame(t, settings, camera, light)?;
        s.aux = true;
        let sh = s.shadow.expect("timed frames have a shadow");
        // With the parameters given, which may change the kernel.
        let name = label(&sh.technique);
        progress(&name);
        let out = scored_frame(ctx, renderer, gpu, &mut s, settings.repeats)?;
        let aux = out.aux.expect("aux requested");
        if let Some(dir) = &settings.error_maps {
            let (w, h) = (settings.width, settings.height);
            let img = image::RgbaImage::from_fn(w, h, |x, y| {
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
            });
            let file = dir.join(format!(
                "{}-{}.png",
                scene.name,
                name.replace([' ', '+'], "-")
            ));
            crate::image_io::save_png_atomic(&file, &img)?;
        }
        let mut row = score_aux(&reference, &reference_lit, &umbra, &aux);
        if settings.soft_samples.is_some() {
            let (visibility, penumbra) = soft_errors(&fractions, &aux);
            row.visibility_mae = Some(visibility);
            row.penumbra_mae = penumbra;
            if scene.name == crate::scene::poles::NAME {
                let widths = super::penumbra::tip_widths(&camera, size, |i| {
                    fractions[i].and(aux.covered(i).then(|| aux.surface[i][3]))
                });
                row.penumbra_width_corr = super::penumbra::width_correlation(&widths);
            }
        }
        row.scene = scene.name.clone();
        row.technique = name;
        row.texels = out.shadow.as_ref().map_or(sh.texels(), |i| i.texels);
        row.resolution = sh.resolution;
        row.layers = (row.texels / (sh.resolution as u64).pow(2)) as u32;
        row.gpu_ms = out.gpu_ms;
        row.warp_fallbacks = out.shadow.as_ref().map_or(0, |i| i.warp_fallbacks);
        rows.push(row);
    }
    Ok(rows)
}

/// The reference's visibility as a grey image: 40 (shadowed) to 255
/// (lit), black where not scored.
fn reference_image(fractions: &[Option<(f32, Vec3)>], (w, h): (u32, u32)) -> image::RgbaImage {
    image::RgbaImage::from_fn(w, h, |x, y| {
        let f = fractions[(y * w + x) as usize];
        let v = f.map_or(0, |(f, _)| (40.0 + 215.0 * f).round() as u8);
        image::Rgba([v, v, v, 255])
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
    renderer.render(ctx, gpu, s)?;
    let mut times = Vec::new();
    let mut out = renderer.render(ctx, gpu, s)?;
    times.extend(out.gpu_ms);
    for _ in 1..repeats {
        out = renderer.render(ctx, gpu, s)?;
        times.extend(out.gpu_ms);
    }
    times.sort_by(f64::total_cmp);
    out.gpu_ms = times.get(times.len() / 2).copied();
    Ok(out)
}

/// The row of a frame's evaluation targets against the reference. Pixels
/// where the GPU and the reference see different surfaces (at silhouettes,
/// where rasterisation and the pixel-centre ray part ways) are not scored:
/// their normals disagree.
fn score_aux(
    reference: &[Option<(bool, Vec3)>],
    reference_lit: &[Option<bool>],
    umbra: &[bool],
    aux: &crate::render::AuxImages,
) -> ShadowRow {
    score(reference_lit, umbra, aux.width, |i| {
        let (_, normal) = reference[i]?;
        let gpu_normal = Vec3::from_slice(&aux.normals[i][..3]);
        (aux.covered(i) && gpu_normal.dot(normal) >= SAME_SURFACE_COS).then(|| aux.surface[i][3])
    })
}

/// One frame's shadows scored against `reference` ([`reference_visibility_in`]
/// for the same camera, light and size) as [`evaluate`] scores them: drawn
/// with the evaluation targets and the surfaces flat (a technique's
/// self-shadows are not the shadow map's). For the viewer's live error.
pub fn score_frame(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    gpu: &GpuScene,
    settings: &RenderSettings,
    reference: &[Option<(bool, Vec3)>],
) -> Result<ShadowRow> {
    let mut s = settings.clone();
    s.aux = true;
    s.technique = SurfaceTechnique::FLAT;
    s.debug_view = crate::render::DebugView::Off;
    if reference.len() != (s.width * s.height) as usize {
        return Err(Error::param(
            "reference",
            format!(
                "{} pixels for a {}x{} frame",
                reference.len(),
                s.width,
                s.height
            ),
        ));
    }
    let aux = renderer.render(ctx, gpu, &s)?.aux.expect("aux requested");
    let lit: Vec<Option<bool>> = reference.iter().map(|r| r.map(|(l, _)| l)).collect();
    let umbra = deep_umbra(&lit, s.width, s.height);
    let mut row = score_aux(reference, &lit, &umbra, &aux);
    row.technique = s.shadow.map(|sh| label(&sh.technique)).unwrap_or_default();
    Ok(row)
}

/// The reference's visibility strictly inside the penumbra (Fernando 2005's
/// soft edge), for `penumbra_mae`.
pub const PENUMBRA: std::ops::Range<f32> = 0.05..0.95;

/// Mean absolute visibility error against the area-light reference over
/// the scored pixels, and over those of them in its penumbra (`None`
/// where there are none).
fn soft_errors(
    fractions: &[Option<(f32, Vec3)>],
    aux: &crate::render::AuxImages,
) -> (f64, Option<f64>) {
    let (mut all, mut penumbra) = ((0.0, 0u64), (0.0, 0u64));
    for (i, r) in fractions.iter().enumerate() {
        let Some((want, normal)) = *r else { continue };
        let gpu_normal = Vec3::from_slice(&aux.normals[i][..3]);
        if !aux.covered(i) || gpu_normal.dot(normal) < SAME_SURFACE_COS {
            continue;
        }
        let err = (aux.surface[i][3] - want).abs() as f64;
        all = (all.0 + err, all.1 + 1);
        if PENUMBRA.contains(&want) && want > PENUMBRA.start {
            penumbra = (penumbra.0 + err, penumbra.1 + 1);
        }
    }
    let mean = |(sum, n): (f64, u64)| (n > 0).then(|| sum / n as f64);
    (mean(all).unwrap_or(0.0), mean(penumbra))
}

/// Reference-shadowed pixels whose 5×5 neighbourhood is all shadowed.
fn deep_umbra(reference: &[Option<bool>], w: u32, h: u32) -> Vec<bool> {
    (0..reference.len())
        .map(|i| {
            let (x, y) = ((i as u32 % w) as i64, (i as u32 / w) as i64);
            (-2..=2).all(|dy| {
                (-2..=2).all(|dx| {
                    let (nx, ny) = (x + dx, y + dy);
                    nx >= 0
                        && ny >= 0
                        && nx < w as i64
                        && ny < h as i64
                        && reference[(ny * w as i64 + nx) as usize] == Some(false)
                })
            })
        })
        .collect()
}

/// Side, in pixels, of the blocks [`ShadowRow::misclassified_ci95`] samples.
pub const CI_BLOCK: u32 = 16;

/// The 95% half-width, in points, of the share Σm / Σn over blocks with
/// (scored, misclassified) counts `blocks`.
fn ratio_ci95(blocks: &[(u64, u64)]) -> f64 {
    let blocks: Vec<(f64, f64)> = blocks
        .iter()
        .filter(|b| b.0 > 0)
        .map(|&(n, m)| (n as f64, m as f64))
        .collect();
    let count = blocks.len() as f64;
    let (n, m) = blocks
        .iter()
        .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
    if count < 2.0 {
        return f64::NAN;
    }
    let p = m / n;
    let spread: f64 = blocks.iter().map(|(nb, mb)| (mb - p * nb).powi(2)).sum();
    100.0 * 1.96 * (count / (count - 1.0) * spread).sqrt() / n
}

fn score(
    reference: &[Option<bool>],
    umbra: &[bool],
    width: u32,
    visibility: impl Fn(usize) -> Option<f32>,
) -> ShadowRow {
    let width = width.max(1);
    let blocks_across = width.div_ceil(CI_BLOCK) as usize;
    let block = |i: usize| {
        let (x, y) = (i as u32 % width, i as u32 / width);
        (y / CI_BLOCK) as usize * blocks_across + (x / CI_BLOCK) as usize
    };
    let mut blocks = vec![(0u64, 0u64); block(reference.len().saturating_sub(1)) + 1];
    let (mut n, mut false_lit, mut false_shadow) = (0usize, 0usize, 0usize);
    let mut shadowed = 0usize;
    let (mut umbra_n, mut bleed) = (0usize, 0usize);
    for (i, r) in reference.iter().enumerate() {
        let (Some(lit), Some(v)) = (*r, visibility(i)) else {
            continue;
        };
        n += 1;
        shadowed += !lit as usize;
        let b = &mut blocks[block(i)];
        b.0 += 1;
        match (lit, v >= 0.5) {
            (true, false) => false_shadow += 1,
            (false, true) => false_lit += 1,
            _ => {}
        }
        b.1 += (lit != (v >= 0.5)) as u64;
        if umbra[i] {
            umbra_n += 1;
            if v > 0.1 {
                bleed += 1;
            }
        }
    }
    let pct = |k: usize, d: usize| 100.0 * k as f64 / d.max(1) as f64;
    ShadowRow {
        scene: String::new(),
        technique: String::new(),
        texels: 0,
        resolution: 0,
        layers: 0,
        misclassified_pct: pct(false_lit + false_shadow, n),
        misclassified_ci95: ratio_ci95(&blocks),
        reference_shadowed_pct: pct(shadowed, n),
        vacuous: is_vacuous(n, pct(shadowed, n)),
        false_lit_pct: pct(false_lit, n),
        false_shadow_pct: pct(false_shadow, n),
        umbra_bleeding_pct: pct(bleed, umbra_n),
        gpu_ms: None,
        warp_fallbacks: 0,
        sun_azimuth_deg: None,
        visibility_mae: None,
        penumbra_mae: None,
        penumbra_width_corr: None,
    }
}

/// Whether `scored` pixels with `shadowed_pct` of them shadowed in the
/// reference make a vacuous view (see [`ShadowRow::vacuous`]).
pub fn is_vacuous(scored: usize, shadowed_pct: f64) -> bool {
    scored == 0 || shadowed_pct < VACUOUS_PCT || 100.0 - shadowed_pct < VACUOUS_PCT
}

/// [`evaluate`] under a sun at `elevation_deg` from each of `count` azimuths
/// evenly spaced from 0° ([`Light::sun_from_angles`]), the rows tagged with
/// their azimuth. One view's score can hinge on how a single shadow edge
/// near the camera falls on the texel grid; the mean over many suns does
/// not.
pub fn sun_sweep(
    ctx: &GpuContext,
    scene: &Scene,
    camera: Camera,
    elevation_deg: f32,
    count: u32,
    settings: &ShadowEval,
    progress: impl FnMut(&str),
) -> Result<Vec<ShadowRow>> {
    let sun = (elevation_deg, count);
    sun_sweep_with(
        ctx,
        &mut Renderer::new(ctx),
        scene,
        camera,
        sun,
        settings,
        progress,
    )
}

/// [`sun_sweep`] with a renderer that outlives it (see [`evaluate_with`]);
/// `(elevation_deg, count)`.
pub fn sun_sweep_with(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &Scene,
    camera: Camera,
    (elevation_deg, count): (f32, u32),
    settings: &ShadowEval,
    mut progress: impl FnMut(&str),
) -> Result<Vec<ShadowRow>> {
    if count == 0 || !(elevation_deg > 0.0 && elevation_deg <= 90.0) {
        return Err(Error::param(
            "sun sweep",
            format!("{count} azimuths at {elevation_deg}° (need at least one azimuth and an elevation in (0, 90])"),
        ));
    }
    let mut rows = Vec::new();
    let gpu = GpuScene::upload(ctx, renderer, scene)?;
    for k in 0..count {
        let azimuth = 360.0 * k as f32 / count as f32;
        let view = View {
            scene,
            gpu: &gpu,
            camera,
            light: Light::sun_from_angles(elevation_deg, azimuth, 3.0),
        };
        let mut batch = evaluate_in(ctx, renderer, &view, settings, |m| {
            progress(&format!("sun azimuth {azimuth}°: {m}"))
        })?;
        for r in &mut batch {
            r.sun_azimuth_deg = Some(azimuth);
        }
        rows.extend(batch);
    }
    Ok(rows)
}

/// The mean `misclassified_pct` of `technique` over `rows` (for example a
/// [`sun_sweep`]'s), each view weighted alike and vacuous ones left out;
/// `None` without such rows.
pub fn mean_misclassified(rows: &[ShadowRow], technique: &str) -> Option<f64> {
    let v: Vec<f64> = rows
        .iter()
        .filter(|r| r.technique == technique && !r.vacuous)
        .map(|r| r.misclassified_pct)
        .collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// The elevation in degrees of a directional light travelling along
/// `direction` (90° straight down); `None` for a zero or non-finite vector.
pub fn sun_elevation_deg(direction: Vec3) -> Option<f32> {
    let d = direction.normalize_or_zero();
    (d != Vec3::ZERO).then(|| (-d.y).clamp(-1.0, 1.0).asin().to_degrees())
}

/// One technique's frame cost from [`compare_cost`].
#[derive(Clone, Debug, serde::Serialize)]
pub struct CostRow {
    pub technique: String,
    /// Median whole-frame GPU time (shadow passes, prefiltering, forward).
    pub gpu_ms: f64,
    /// Median GPU time of the shadow passes alone, where the adapter can
    /// write timestamps between passes.
    pub shadow_ms: Option<f64>,
    /// Median over rounds of this technique's time divided by the first
    /// technique's in the same round.
    pub ratio_to_first: f64,
}

/// GPU cost of whole frames with each technique, measured side by side:
/// every round renders one frame of each technique in turn, so slow drifts
/// of a shared machine hit all of them alike. Returns `None` where the
/// adapter has no timestamp queries.
pub fn compare_cost(
    ctx: &GpuContext,
    scene: &Scene,
    camera: Camera,
    light: Light,
    settings: &ShadowEval,
    rounds: u32,
) -> Result<Option<Vec<CostRow>>> {
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, scene)?;
    let frames: Vec<RenderSettings> = settings
        .techniques
        .iter()
        .map(|t| timed_frame(t, settings, camera, light))
        .collect::<Result<_>>()?;
    let Some(costs) = super::timing::interleaved(ctx, &mut renderer, &gpu, &frames, rounds)? else {
        return Ok(None);
    };
    Ok(Some(
        frames
            .iter()
            .zip(costs)
            .map(|(f, c)| CostRow {
                technique: f.shadow.map(|sh| label(&sh.technique)).unwrap_or_default(),
                gpu_ms: c.gpu_ms,
                shadow_ms: c.shadow_ms,
                ratio_to_first: c.ratio_to_first,
            })
            .collect(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_techniques_keep_their_order_and_settings() {
        let v = default_techniques();
        let names: Vec<String> = v.iter().map(label).collect();
        assert_eq!(
            names.join(", "),
            "basic, pcf 3x3, pcf 5x5, pcf 7x7, pssm, pssm+pcf 5x5, pcss, vsm 5x5, evsm 5x5, \
             msm 5x5, pssm+pcss, pssm+vsm 5x5, pssm+evsm 5x5, pssm+msm 5x5, psm, lispsm, \
             pssm+lispsm"
        );
        let pssm = Some((3, crate::shadow::SplitScheme::Practical { lambda: 0.5 }));
        for t in &v {
            let name = t.name();
            assert_eq!(t.splits.is_some(), name.starts_with("pssm"), "{name}");
            assert!(t.splits.is_none() || t.splits == pssm, "{name}");
        }
    }

    fn row(technique: &str, pct: f64) -> ShadowRow {
        let mut r = score(&[], &[], 1, |_| None);
        r.technique = technique.into();
        r.misclassified_pct = pct;
        r.vacuous = false;
        r
    }

    #[test]
    fn the_interval_counts_blocks_not_pixels() {
        // Two blocks of 100 pixels, 0 and 20 misclassified: p = 0.1, and
        // the blocks disagree by 10 pixels each way.
        let ci = ratio_ci95(&[(100, 0), (100, 20), (0, 0)]);
        assert!((ci - 19.6).abs() < 1e-9, "{ci}");
        assert_eq!(ratio_ci95(&[(100, 10), (100, 10)]), 0.0);
        assert!(ratio_ci95(&[(100, 10)]).is_nan());
        // Through score: a 32x16 frame is two blocks side by side.
        let reference = vec![Some(true); 32 * 16];
        let r = score(&reference, &[false; 512], 32, |i| {
            Some(if i % 32 < 16 && i % 8 == 0 { 0.0 } else { 1.0 })
        });
        assert!((r.misclassified_pct - 6.25).abs() < 1e-9);
        // Blocks of 32 and 0 against 16 expected each: SE = 2 · 16 / 512.
        assert!(
            (r.misclassified_ci95 - 1.96 * 6.25).abs() < 1e-9,
            "{}",
            r.misclassified_ci95
        );
    }

    #[test]
    fn mean_misclassified_weighs_each_view_alike() {
        let mut rows = vec![row("basic", 2.0), row("pssm", 1.0), row("basic", 4.0)];
        assert_eq!(mean_misclassified(&rows, "basic"), Some(3.0));
        assert_eq!(mean_misclassified(&rows, "pssm"), Some(1.0));
        assert_eq!(mean_misclassified(&rows, "vsm"), None);
        // A vacuous view does not count.
        rows.push(ShadowRow {
            vacuous: true,
            ..row("basic", 0.0)
        });
        assert_eq!(mean_misclassified(&rows, "basic"), Some(3.0));
    }

    #[test]
    fn views_without_shadow_or_without_light_are_vacuous() {
        let lit = |n: usize| vec![Some(true); n];
        let mut reference = lit(1000);
        let umbra = vec![false; 1000];
        let scored = |r: &[Option<bool>]| score(r, &umbra, 8, |_| Some(1.0));
        assert!(scored(&reference).vacuous);
        // 0.9% shadowed: still vacuous; 1.5%: not.
        reference[..9].fill(Some(false));
        assert!(scored(&reference).vacuous);
        reference[..15].fill(Some(false));
        assert!(!scored(&reference).vacuous);
        // All but 0.5% shadowed, or nothing scored at all.
        reference[..995].fill(Some(false));
        assert!(scored(&reference).vacuous);
        assert!(score(&reference, &umbra, 8, |_| None).vacuous);
    }

    #[test]
    fn sun_elevation_inverts_sun_from_angles() {
        for (e, a) in [(30.0, 40.0), (10.0, 270.0), (89.0, 0.0)] {
            let Light::Directional { direction, .. } = Light::sun_from_angles(e, a, 1.0) else {
                unreachable!()
            };
            let got = sun_elevation_deg(direction * 7.0).unwrap();
            assert!((got - e).abs() < 1e-3, "{e}° came back as {got}°");
        }
        assert_eq!(sun_elevation_deg(Vec3::ZERO), None);
    }
}
