//! `eval surface`: height-field techniques against true displaced geometry.
//!
//! The technique under test draws a flat quad whose material carries the
//! height map; the reference draws the same height field as real geometry
//! (a grid with one vertex per texel, displaced along the normal so that its
//! top lies in the quad's plane, as the techniques assume) with the same
//! camera, and outputs its UV per pixel. Both are compared pixel by pixel:
//! the distance between the UVs in height-map texels, the pixels only one of
//! them covers (over the pixels whose polygon point lies on the central
//! tile), and, for self-shadowing techniques, the lit/shadowed state
//! against an exact CPU ray cast through the height field
//! ([`crate::reference::heightfield`]). No code is shared with the shaders.

use crate::gpu::GpuContext;
use crate::reference::heightfield::self_shadowed;
use crate::render::{AuxImages, GpuScene, RenderSettings, Renderer};
use crate::scene::{Camera, HeightMap, Instance, Light, Material, Mesh, Scene};
use crate::surface::{Preset, SurfaceParams, SurfaceTechnique};
use crate::{Error, Result};
use glam::{Mat4, Vec2, Vec3, Vec4};
use rayon::prelude::*;
use std::sync::Arc;

/// A height field to evaluate on.
#[derive(Clone, Debug)]
pub struct HeightSource {
    pub name: String,
    /// White = high.
    pub height: Arc<HeightMap>,
    /// Height of white in UV units (the quad is 1 world unit per UV).
    pub scale: f32,
    /// Vertices a texel of the reference geometry along each axis. With 1
    /// the grid has one vertex a texel spread over the range under test;
    /// above 1 its vertices fall on every texel centre and between them,
    /// so features one texel wide, which one vertex a texel smooths away,
    /// keep their height.
    pub reference_subdivision: u32,
}

impl HeightSource {
    /// A source scored against a reference of one vertex a texel.
    pub fn new(name: impl Into<String>, height: Arc<HeightMap>, scale: f32) -> Self {
        HeightSource {
            name: name.into(),
            height,
            scale,
            reference_subdivision: 1,
        }
    }
}

/// One technique configuration to evaluate.
#[derive(Clone, Copy, Debug)]
pub struct Candidate {
    pub technique: SurfaceTechnique,
    pub preset: Option<Preset>,
    pub params: SurfaceParams,
}

impl Candidate {
    pub fn new(technique: SurfaceTechnique, preset: Option<Preset>) -> Self {
        Candidate {
            technique,
            preset,
            params: preset.map(Preset::params).unwrap_or_default(),
        }
    }

    pub fn label(&self) -> String {
        match self.preset {
            Some(p) => format!("{}@{}", self.technique, p.name()),
            None => self.technique.to_string(),
        }
    }

    /// Every technique with its defaults, and each technique that a preset
    /// sets ([`SurfaceTechnique::takes_presets`]) with each published preset.
    pub fn defaults() -> Vec<Candidate> {
        let mut out = Vec::new();
        for &t in SurfaceTechnique::ALL {
            if t.takes_presets() {
                for &p in Preset::ALL {
                    out.push(Candidate::new(t, Some(p)));
                }
            } else {
                out.push(Candidate::new(t, None));
            }
        }
        out
    }
}

/// Settings of a surface evaluation.
#[derive(Clone, Debug)]
pub struct SurfaceEval {
    /// Square render size in pixels.
    pub size: u32,
    /// Viewing angles from the surface normal, degrees.
    pub angles: Vec<f32>,
    /// The way the light travels (world space; the quad faces +Z).
    pub light_direction: Vec3,
    /// Light elevations above the surface, degrees, each scored with
    /// `light_direction`'s azimuth; `None`: `light_direction` alone.
    pub light_elevations: Option<Vec<f32>>,
    pub candidates: Vec<Candidate>,
    /// Where bakes of the maps a candidate needs are cached (see
    /// [`crate::surface::at_load::bake_missing`]); `None` bakes them afresh.
    pub bake_cache: Option<std::path::PathBuf>,
    /// Also score the shadow term of techniques that find their own hit
    /// (`pom`, `relief`, `cone`, `qdm`, …) at that hit
    /// ([`SurfaceRow::shadow_term_agreement_pct`]); `horizon`'s is always
    /// scored. One more traced shadow a pixel and candidate.
    pub term_at_hit: bool,
}

impl SurfaceEval {
    /// How many times [`evaluate`] calls its progress callback for one
    /// height field: the reference geometry, then per angle the reference
    /// view and per light each candidate and the timing.
    pub fn progress_steps(&self) -> u64 {
        let lights = self.light_elevations.as_ref().map_or(1, Vec::len);
        (1 + self.angles.len() * (1 + lights * (self.candidates.len() + 1))) as u64
    }
}

impl Default for SurfaceEval {
    fn default() -> Self {
        SurfaceEval {
            size: 512,
            angles: vec![0.0, 30.0, 60.0, 75.0],
            light_direction: Vec3::new(0.6, -0.45, -0.66),
            light_elevations: None,
            candidates: Candidate::defaults(),
            bake_cache: None,
            term_at_hit: false,
        }
    }
}

/// One row of the evaluation.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SurfaceRow {
    pub height_field: String,
    pub technique: String,
    pub preset: Option<String>,
    pub angle_deg: f32,
    /// The light's elevation above the surface, degrees.
    pub light_elevation_deg: f32,
    pub mean_uv_error_texels: f64,
    pub p95_uv_error_texels: f64,
    pub coverage_mismatch_pct: f64,
    /// For self-shadowing techniques: pixels whose lit/shadowed state (the
    /// technique's shadow thresholded at 0.5) matches the exact reference.
    pub shadow_agreement_pct: Option<f64>,
    /// Of the same pixels: lit by the technique, shadowed in the reference.
    pub shadow_false_lit_pct: Option<f64>,
    /// Of the same pixels: shadowed by the technique, lit in the reference.
    pub shadow_false_shadow_pct: Option<f64>,
    /// The same agreement against the exact lit state of the point the
    /// technique shades (the UV it reports), not of the point the true
    /// geometry shows there: the shadow term alone, without the view ray's
    /// error. Always for `horizon` (whose parallax offset is an
    /// approximation of its own); for the techniques that trace their own
    /// hit with [`SurfaceEval::term_at_hit`].
    pub shadow_term_agreement_pct: Option<f64>,
    /// Mean height-map reads per covered pixel, counted in the shader.
    pub samples_per_pixel: f64,
    /// Largest UV offset from the polygon's own UV, in units of the height
    /// scale (offset limiting keeps it at most 1).
    pub max_offset_over_scale: f64,
    /// Median GPU time of a colour-only frame of the view, the view's
    /// candidates timed in turn ([`TIMING_ROUNDS`] rounds).
    pub gpu_ms: Option<f64>,
}

/// World size of one UV unit: the quad is 1 m per UV.
const WORLD_PER_UV: f32 = 1.0;

/// Runs every candidate at every angle.
pub fn evaluate(
    ctx: &GpuContext,
    source: &HeightSource,
    settings: &SurfaceEval,
    progress: impl FnMut(&str),
) -> Result<Vec<SurfaceRow>> {
    evaluate_with(ctx, &mut Renderer::new(ctx), source, settings, progress)
}

/// [`evaluate`] with a renderer that outlives it, so that the evaluation
/// of many height fields builds its pipelines once.
pub fn evaluate_with(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    source: &HeightSource,
    settings: &SurfaceEval,
    mut progress: impl FnMut(&str),
) -> Result<Vec<SurfaceRow>> {
    validate(source, settings)?;
    let max_angle = settings.angles.iter().cloned().fold(0.0, f32::max);
    // Rays through the tile's far edge meet the plane more obliquely than
    // the camera's angle; 15° of slack covers them.
    let steepest = (max_angle + 15.0).min(85.0).to_radians();
    let margin = (steepest.tan() * source.scale + 0.05).clamp(0.1, 0.6);
    progress("building the reference geometry");
    let reference_scene = reference_scene(source, margin);
    let reference_gpu = GpuScene::upload(ctx, renderer, &reference_scene)?;
    let mut test = test_scene(source, margin);
    for c in &settings.candidates {
        let cache = settings.bake_cache.as_deref();
        crate::surface::at_load::bake_missing(&mut test, c.technique, cache, &|_, _, _| {})?;
    }
    let test_gpu = GpuScene::upload(ctx, renderer, &test)?;
    let mut rows = Vec::new();
    for &angle in &settings.angles {
        let camera = camera_at(angle);
        progress(&format!("{}: reference at {angle}°", source.name));
        let reference = render_aux(
            ctx,
            renderer,
            &reference_gpu,
            camera,
            Light::sun(settings.light_direction, 2.5),
            settings.size,
            None,
        )?;
        for direction in light_directions(settings) {
            let light = Light::sun(direction, 2.5);
            let first = rows.len();
            let ref_shadow = reference_shadows(source, &reference, -direction.normalize());
            for c in &settings.candidates {
                progress(&format!("{}: {} at {angle}°", source.name, c.label()));
                let aux = render_aux(
                    ctx,
                    renderer,
                    &test_gpu,
                    camera,
                    light,
                    settings.size,
                    Some(c),
                )?;
                let own_shadow = (c.technique.self_shadows()
                    && (settings.term_at_hit || !c.technique.displaces()))
                .then(|| reference_shadows(source, &aux, -direction.normalize()));
                let mut row = compare(
                    source,
                    &reference,
                    &aux,
                    (&ref_shadow, own_shadow.as_deref()),
                    c,
                    camera,
                    settings.size,
                );
                row.angle_deg = angle;
                row.light_elevation_deg = elevation_deg(direction);
                rows.push(row);
            }
            progress(&format!("{}: timing at {angle}°", source.name));
            let frames: Vec<RenderSettings> = settings
                .candidates
                .iter()
                .map(|c| frame_settings(camera, light, settings.size, Some(c)))
                .collect();
            let costs =
                super::timing::interleaved(ctx, renderer, &test_gpu, &frames, TIMING_ROUNDS)?;
            for (row, cost) in rows[first..].iter_mut().zip(costs.into_iter().flatten()) {
                row.gpu_ms = Some(cost.gpu_ms);
            }
        }
    }
    Ok(rows)
}

/// Rounds of the interleaved timing of each view's candidates.
pub const TIMING_ROUNDS: u32 = 3;

/// The frame a candidate (or the flat reference, `None`) draws of a view.
fn frame_settings(
    camera: Camera,
    light: Light,
    size: u32,
    candidate: Option<&Candidate>,
) -> RenderSettings {
    let technique = candidate
        .map(|c| c.technique)
        .unwrap_or(SurfaceTechnique::FLAT);
    let mut s = RenderSettings::new(size, size, technique, camera);
    if let Some(c) = candidate {
        s.surface = c.params;
    }
    s.lights = vec![light];
    s
}

/// The light directions scored: `light_direction` at each of
/// `light_elevations` (its azimuth kept), or alone.
fn light_directions(settings: &SurfaceEval) -> Vec<Vec3> {
    let to_light = -settings.light_direction.normalize_or(Vec3::NEG_Z);
    let across = to_light.truncate().normalize_or(Vec2::X);
    match &settings.light_elevations {
        None => vec![settings.light_direction],
        Some(es) => es
            .iter()
            .map(|e| {
                let e = e.to_radians();
                -(across * e.cos()).extend(e.sin())
            })
            .collect(),
    }
}

/// Elevation above the quad (which faces +Z) of a light travelling along
/// `direction`, degrees.
fn elevation_deg(direction: Vec3) -> f32 {
    (-direction.normalize_or(Vec3::NEG_Z).z)
        .clamp(-1.0, 1.0)
        .asin()
        .to_degrees()
}

fn validate(source: &HeightSource, settings: &SurfaceEval) -> Result<()> {
    if !(source.scale.is_finite() && source.scale > 0.0) {
        return Err(Error::param(
            "scale",
            format!("{} must be > 0", source.scale),
        ));
    }
    if settings.angles.is_empty() {
        return Err(Error::param("angles", "at least one angle is needed"));
    }
    if let Some(a) = settings.angles.iter().find(|a| !(0.0..=89.0).contains(*a)) {
        return Err(Error::param(
            "angles",
            format!("{a} is not in [0, 89] degrees"),
        ));
    }
    if let Some(e) = settings
        .light_elevations
        .iter()
        .flatten()
        .find(|e| !(**e > 0.0 && **e <= 90.0))
    {
        return Err(Error::param(
            "light elevations",
            format!("{e} is not in (0, 90] degrees"),
        ));
    }
    if settings.size < 16 {
        return Err(Error::param(
            "size",
            format!("{} is below 16", settings.size),
        ));
    }
    Ok(())
}

/// A camera looking at the tile's centre from `angle` degrees off the normal.
fn camera_at(angle_deg: f32) -> Camera {
    let a = angle_deg.to_radians();
    let target = Vec3::ZERO;
    let dist = 1.6;
    let eye = target + Vec3::new(0.0, -a.sin(), a.cos()) * dist;
    Camera {
        fov_y: 40f32.to_radians(),
        ..Camera::look_at(eye, target)
    }
    .with_depth_range(0.05, 20.0)
}

/// UV in [-margin, 1 + margin]; world x = u - 0.5, y = 0.5 - v (glTF v).
fn uv_to_xy(uv: Vec2) -> (f32, f32) {
    ((uv.x - 0.5) * WORLD_PER_UV, (0.5 - uv.y) * WORLD_PER_UV)
}

/// The polygon the techniques draw: a flat quad over the same UV range as
/// the reference grid.
fn test_scene(source: &HeightSource, margin: f32) -> Scene {
    let mut mesh = Mesh::default();
    let (lo, hi) = (-margin, 1.0 + margin);
    for (u, v) in [(lo, lo), (lo, hi), (hi, hi), (hi, lo)] {
        let (x, y) = uv_to_xy(Vec2::new(u, v));
        mesh.positions.push([x, y, 0.0]);
        mesh.normals.push([0.0, 0.0, 1.0]);
        mesh.uvs.push([u, v]);
        mesh.tangents.push([1.0, 0.0, 0.0, 1.0]);
    }
    mesh.indices = vec![0, 1, 2, 0, 2, 3];
    // A baked normal map shades the displaced point, so the height reads
    // counted are the technique's own.
    let normal = crate::bake::normal::height_to_normal_map(&source.height, source.scale, None);
    let material = Material {
        name: "height field under test".into(),
        normal_texture: Some(Arc::new(normal)),
        height_map: Some(source.height.clone()),
        height_scale: source.scale * WORLD_PER_UV,
        ..Material::default()
    };
    single(mesh, material)
}

/// The reference grid along one axis of `texels` texels covering
/// [lo, hi]: the UV of its first vertex, the UV its cells span, and their
/// number (vertex i at first + span · i / cells). One vertex a texel
/// spreads over the range; more fall on texel centres ((i + 0.5) / texels)
/// and `subdivision` − 1 points between each two.
fn reference_axis(lo: f32, hi: f32, texels: u32, subdivision: u32) -> (f32, f32, u32) {
    let texels = texels as f32;
    if subdivision <= 1 {
        let n = ((hi - lo) * texels).ceil() as u32;
        return (lo, hi - lo, n);
    }
    let n = subdivision as f32;
    let first = ((lo * texels - 0.5) * n).floor();
    let last = ((hi * texels - 0.5) * n).ceil();
    let to_uv = |i: f32| (i / n + 0.5) / texels;
    (
        to_uv(first),
        to_uv(last) - to_uv(first),
        (last - first) as u32,
    )
}

/// The height field as geometry over the UV range under test (vertices
/// placed by [`reference_axis`]), displaced by (h - 1) * scale so its top
/// lies in the quad's plane.
fn reference_scene(source: &HeightSource, margin: f32) -> Scene {
    let h = &source.height;
    let (lo, hi) = (-margin, 1.0 + margin);
    let (ux, sx, nx) = reference_axis(lo, hi, h.width, source.reference_subdivision);
    let (uy, sy, ny) = reference_axis(lo, hi, h.height, source.reference_subdivision);
    let stride = nx as usize + 1;
    let scale = source.scale * WORLD_PER_UV;
    let uv_at = |k: usize| {
        Vec2::new(
            ux + sx * (k % stride) as f32 / nx as f32,
            uy + sy * (k / stride) as f32 / ny as f32,
        )
    };
    let positions: Vec<[f32; 3]> = (0..(ny as usize + 1) * stride)
        .into_par_iter()
        .map(|k| {
            let uv = uv_at(k);
            let (x, y) = uv_to_xy(uv);
            [x, y, (h.sample_bilinear(uv.x, uv.y) - 1.0) * scale]
        })
        .collect();
    let uvs: Vec<[f32; 2]> = (0..positions.len()).map(|k| uv_at(k).to_array()).collect();
    let mut indices = Vec::with_capacity(nx as usize * ny as usize * 6);
    for j in 0..ny {
        for i in 0..nx {
            let a = j * (nx + 1) + i;
            let (b, c, d) = (a + 1, a + nx + 1, a + nx + 2);
            // v grows downward (−y): a-c-b is counter-clockwise seen from +Z.
            indices.extend_from_slice(&[a, c, b, b, c, d]);
        }
    }
    let n = positions.len();
    let mesh = Mesh {
        positions,
        normals: vec![[0.0, 0.0, 1.0]; n],
        uvs,
        tangents: vec![[1.0, 0.0, 0.0, 1.0]; n],
        curvatures: vec![[0.0, 0.0]; n],
        indices,
    };
    let material = Material {
        name: "reference geometry".into(),
        double_sided: true,
        ..Material::default()
    };
    single(mesh, material)
}

fn single(mesh: Mesh, material: Material) -> Scene {
    Scene {
        name: material.name.clone(),
        instances: vec![Instance {
            mesh: Arc::new(mesh),
            material: 0,
            model_to_world: Mat4::IDENTITY,
        }],
        materials: vec![material],
        camera: None,
        lights: vec![],
        ambient: Vec3::splat(0.05),
        shadow_light: true,
    }
}

fn render_aux(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &GpuScene,
    camera: Camera,
    light: Light,
    size: u32,
    candidate: Option<&Candidate>,
) -> Result<AuxImages> {
    let mut s = frame_settings(camera, light, size, candidate);
    s.aux = true;
    let out = renderer.render(ctx, scene, &s)?;
    Ok(out.aux.expect("aux requested"))
}

/// The exact lit state of the point the reference shows at each pixel.
fn reference_shadows(
    source: &HeightSource,
    reference: &AuxImages,
    to_light_world: Vec3,
) -> Vec<Option<bool>> {
    // Tangent space: x = +u (world +x), y = +v (world −y), z = up.
    let to_light = Vec3::new(to_light_world.x, -to_light_world.y, to_light_world.z);
    (0..reference.surface.len())
        .into_par_iter()
        .map(|i| {
            if !reference.covered(i) {
                return None;
            }
            let s = reference.surface[i];
            Some(!self_shadowed(
                &source.height,
                source.scale,
                Vec2::new(s[0], s[1]),
                to_light,
            ))
        })
        .collect()
}

/// Distance between two UVs on a tiling map, in texels.
pub(crate) fn texel_distance(a: Vec2, b: Vec2, size: Vec2) -> f32 {
    let wrap = |d: f32| {
        let d = d.rem_euclid(1.0);
        d.min(1.0 - d)
    };
    Vec2::new(wrap(a.x - b.x) * size.x, wrap(a.y - b.y) * size.y).length()
}

/// The polygon's own UV at a pixel: where the pixel's ray meets z = 0;
/// `clip_to_world` is the square view's inverse projection.
fn polygon_uv(clip_to_world: Mat4, size: u32, x: u32, y: u32) -> Option<Vec2> {
    let ndc = Vec2::new(
        (x as f32 + 0.5) / size as f32 * 2.0 - 1.0,
        1.0 - (y as f32 + 0.5) / size as f32 * 2.0,
    );
    let near = clip_to_world * Vec4::new(ndc.x, ndc.y, 0.0, 1.0);
    let far = clip_to_world * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
    let (near, far) = (near.truncate() / near.w, far.truncate() / far.w);
    let dir = far - near;
    if dir.z.abs() < 1e-9 {
        return None;
    }
    let t = -near.z / dir.z;
    let p = near + dir * t;
    Some(Vec2::new(
        p.x / WORLD_PER_UV + 0.5,
        0.5 - p.y / WORLD_PER_UV,
    ))
}

pub(crate) fn percentile(sorted: &[f32], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i] as f64
}

#[allow(clippy::needless_range_loop)] // one index walks four parallel images
fn compare(
    source: &HeightSource,
    reference: &AuxImages,
    test: &AuxImages,
    (ref_shadow, own_shadow): (&[Option<bool>], Option<&[Option<bool>]>),
    candidate: &Candidate,
    camera: Camera,
    size: u32,
) -> SurfaceRow {
    let texels = Vec2::new(source.height.width as f32, source.height.height as f32);
    let mut errors = Vec::new();
    let (mut mismatch, mut any) = (0usize, 0usize);
    let (mut reads, mut covered) = (0f64, 0usize);
    let (mut agree, mut shadow_n) = (0usize, 0usize);
    let (mut false_lit, mut false_shadow) = (0usize, 0usize);
    let (mut own_agree, mut own_n) = (0usize, 0usize);
    let mut max_offset = 0f64;
    let clip_to_world = camera.world_to_clip(1.0).inverse();
    for i in 0..test.surface.len() {
        // Only pixels whose polygon point lies on the central tile count, so
        // that the figures do not depend on how far the grids extend.
        let (x, y) = (i as u32 % size, i as u32 / size);
        let Some(polygon) = polygon_uv(clip_to_world, size, x, y)
            .filter(|p| p.cmpge(Vec2::ZERO).all() && p.cmple(Vec2::ONE).all())
        else {
            continue;
        };
        let (r, t) = (reference.covered(i), test.covered(i));
        if r || t {
            any += 1;
        }
        if r != t {
            mismatch += 1;
        }
        if !t {
            continue;
        }
        let ts = test.surface[i];
        covered += 1;
        reads += ts[2] as f64;
        let offset = (Vec2::new(ts[0], ts[1]) - polygon).length() * WORLD_PER_UV;
        max_offset = max_offset.max(offset as f64 / (source.scale * WORLD_PER_UV) as f64);
        if !r {
            continue;
        }
        let rs = reference.surface[i];
        errors.push(texel_distance(
            Vec2::new(ts[0], ts[1]),
            Vec2::new(rs[0], rs[1]),
            texels,
        ));
        if let (Some(_), Some(Some(lit))) = (ref_shadow[i], own_shadow.map(|o| o[i])) {
            own_n += 1;
            own_agree += usize::from((ts[3] >= 0.5) == lit);
        }
        if let Some(lit) = ref_shadow[i] {
            shadow_n += 1;
            match (ts[3] >= 0.5, lit) {
                (a, b) if a == b => agree += 1,
                (true, false) => false_lit += 1,
                _ => false_shadow += 1,
            }
        }
    }
    errors.sort_by(f32::total_cmp);
    let mean = errors.iter().map(|&e| e as f64).sum::<f64>() / errors.len().max(1) as f64;
    let shadows = candidate.technique.self_shadows() && candidate.params.self_shadow;
    let pct = |n: usize| 100.0 * n as f64 / shadow_n.max(1) as f64;
    SurfaceRow {
        height_field: source.name.clone(),
        technique: candidate.technique.name().to_string(),
        preset: candidate.preset.map(|p| p.name().to_string()),
        angle_deg: 0.0,
        light_elevation_deg: 0.0,
        mean_uv_error_texels: mean,
        p95_uv_error_texels: percentile(&errors, 0.95),
        coverage_mismatch_pct: 100.0 * mismatch as f64 / any.max(1) as f64,
        shadow_agreement_pct: shadows.then(|| pct(agree)),
        shadow_false_lit_pct: shadows.then(|| pct(false_lit)),
        shadow_false_shadow_pct: shadows.then(|| pct(false_shadow)),
        shadow_term_agreement_pct: (shadows && own_shadow.is_some())
            .then(|| 100.0 * own_agree as f64 / own_n.max(1) as f64),
        samples_per_pixel: reads / covered.max(1) as f64,
        max_offset_over_scale: max_offset,
        gpu_ms: None,
    }
}

/// The built-in height fields: `shapes` (the survey's pyramid and
/// hemisphere) and `wall` (bricks), at 512².
pub fn builtin_sources() -> Vec<HeightSource> {
    use crate::scene::procedural;
    vec![
        HeightSource::new("shapes", Arc::new(procedural::shapes_height(512)), 0.125),
        HeightSource::new("wall", Arc::new(procedural::brick_wall(512).0), 0.03),
    ]
}

#[cfg(test)]
mod tests {
    use super::reference_axis;

    #[test]
    fn a_subdivided_reference_has_a_vertex_on_every_texel_centre() {
        let (texels, lo, hi) = (8u32, -0.3f32, 1.3f32);
        // One vertex a texel: the range split evenly, as always.
        assert_eq!(reference_axis(lo, hi, texels, 1), (lo, hi - lo, 13));
        for n in [2u32, 4] {
            let (first, span, cells) = reference_axis(lo, hi, texels, n);
            let at = |i: u32| first + span * i as f32 / cells as f32;
            assert!(first <= lo && at(cells) >= hi, "{n}: covers the range");
            for t in 0..texels {
                let centre = (t as f32 + 0.5) / texels as f32;
                let nearest = (0..=cells)
                    .map(|i| (at(i) - centre).abs())
                    .fold(f32::MAX, f32::min);
                assert!(
                    nearest < 1e-5,
                    "{n}: texel {t} centre {centre} off by {nearest}"
                );
            }
            // `n` cells a texel.
            assert!((span / cells as f32 * texels as f32 * n as f32 - 1.0).abs() < 1e-5);
        }
    }
}
