//! GPU tests of the height-field techniques against true displaced geometry
//! (`eval surface`), with the targets as assertions.

mod common;

use std::sync::Arc;
use texmap::eval::surface::{
    builtin_sources, evaluate, Candidate, HeightSource, SurfaceEval, SurfaceRow,
};
use texmap::render::{GpuScene, RenderSettings, Renderer};
use texmap::scene::{BuiltinParams, BuiltinScene, HeightConvention};
use texmap::surface::{Preset, SurfaceTechnique};

fn relief() -> Candidate {
    Candidate::new(SurfaceTechnique::RELIEF, Some(Preset::Policarpo2005))
}

fn pom() -> Candidate {
    Candidate::new(SurfaceTechnique::POM, Some(Preset::Tatarchuk2006))
}

fn cone() -> Candidate {
    Candidate::new(SurfaceTechnique::CONE, None)
}

fn qdm() -> Candidate {
    Candidate::new(SurfaceTechnique::QDM, None)
}

fn limited() -> Candidate {
    Candidate::new(SurfaceTechnique::PARALLAX_LIMITED, None)
}

fn run(
    source: &HeightSource,
    angles: &[f32],
    candidates: Vec<Candidate>,
) -> Option<Vec<SurfaceRow>> {
    run_with(
        source,
        SurfaceEval {
            angles: angles.to_vec(),
            candidates,
            ..SurfaceEval::default()
        },
    )
}

/// [`run`] with every setting given.
fn run_with(source: &HeightSource, settings: SurfaceEval) -> Option<Vec<SurfaceRow>> {
    let (ctx, _guard) = common::gpu()?;
    let mut calls = 0u64;
    let rows = evaluate(ctx, source, &settings, |_| calls += 1).expect("evaluation runs");
    // The command line sizes its progress bar by this count.
    assert_eq!(calls, settings.progress_steps());
    for r in &rows {
        println!(
            "{} {} {:?} {}°: mean {:.3} p95 {:.3} texels, shadow {:?}, {:.1} reads/px, offset/scale {:.2}",
            r.height_field,
            r.technique,
            r.preset,
            r.angle_deg,
            r.mean_uv_error_texels,
            r.p95_uv_error_texels,
            r.shadow_agreement_pct,
            r.samples_per_pixel,
            r.max_offset_over_scale
        );
        if let Some(term) = r.shadow_term_agreement_pct {
            println!("  the shadow term at its own hit: {term:.1}%");
        }
    }
    Some(rows)
}

fn row<'a>(rows: &'a [SurfaceRow], c: &Candidate) -> &'a SurfaceRow {
    rows.iter()
        .find(|r| {
            r.technique == c.technique.name() && r.preset.as_deref() == c.preset.map(|p| p.name())
        })
        .expect("row present")
}

fn check_accuracy_at_60(source: &HeightSource) {
    let Some(rows) = run(source, &[60.0], vec![relief(), pom(), limited()]) else {
        return;
    };
    let base = row(&rows, &limited()).mean_uv_error_texels;
    for c in [relief(), pom()] {
        let r = row(&rows, &c);
        assert!(
            r.p95_uv_error_texels <= 1.0,
            "{}: p95 {} > 1 texel",
            c.label(),
            r.p95_uv_error_texels
        );
        assert!(
            r.mean_uv_error_texels * 4.0 <= base,
            "{}: mean {} is not 4x below parallax-limited's {base}",
            c.label(),
            r.mean_uv_error_texels
        );
    }
}

fn shapes() -> HeightSource {
    builtin_sources()
        .into_iter()
        .find(|s| s.name == "shapes")
        .unwrap()
}

fn rock() -> Option<HeightSource> {
    let assets = common::assets()?;
    let path = assets.join("godot-materials/texture_rock_depth.png");
    let height =
        texmap::image_io::load_height_map(&path, HeightConvention::Depth).expect("rock loads");
    // Godot's stones material: heightmap_scale 8 (percent of the UV extent).
    Some(HeightSource::new("rock", Arc::new(height), 0.08))
}

/// `procedural:spikes` at 256², scale 0.05, against a reference grid with a
/// vertex on every texel centre and three between (one vertex a texel
/// smooths its one-texel features away).
fn spikes() -> HeightSource {
    HeightSource {
        reference_subdivision: 4,
        ..HeightSource::new(
            "spikes",
            Arc::new(texmap::scene::procedural::spikes_height(256)),
            0.05,
        )
    }
}

#[test]
fn relief_and_pom_reach_one_texel_at_60_degrees_on_shapes() {
    check_accuracy_at_60(&shapes());
}

#[test]
fn relief_and_pom_reach_one_texel_at_60_degrees_on_the_rock_depth_map() {
    if let Some(rock) = rock() {
        check_accuracy_at_60(&rock);
    }
}

#[test]
fn offset_limiting_bounds_the_offset_at_85_degrees() {
    let plain = Candidate::new(SurfaceTechnique::PARALLAX, None);
    let Some(rows) = run(&shapes(), &[85.0], vec![limited(), plain]) else {
        return;
    };
    let l = row(&rows, &limited()).max_offset_over_scale;
    let p = row(&rows, &plain).max_offset_over_scale;
    // One percent for the CPU's and GPU's different pixel-centre arithmetic.
    assert!(l <= 1.01, "parallax-limited offset {l} x the height scale");
    assert!(
        p > 2.0,
        "the control (plain parallax) should overshoot, got {p}"
    );
}

fn check_shadows(source: &HeightSource) {
    let Some(rows) = run(source, &[60.0], vec![relief(), pom(), cone()]) else {
        return;
    };
    let r = row(&rows, &relief()).shadow_agreement_pct.unwrap();
    let p = row(&rows, &pom()).shadow_agreement_pct.unwrap();
    let c = row(&rows, &cone()).shadow_agreement_pct.unwrap();
    assert!(r >= 97.0, "{}: relief agrees on {r:.2}% < 97%", source.name);
    assert!(p >= 95.0, "{}: pom agrees on {p:.2}% < 95%", source.name);
    assert!(c >= 97.0, "{}: cone agrees on {c:.2}% < 97%", source.name);
}

/// Relaxed cone stepping at 75° on shapes: within half a texel at p95, with
/// at most half the reads of pom at tatarchuk2006 (GPU time is compared by
/// `eval surface` and the benchmarks, not here).
#[test]
fn cone_reads_half_of_pom_within_half_a_texel_at_75_degrees() {
    let Some(rows) = run(&shapes(), &[75.0], vec![pom(), cone()]) else {
        return;
    };
    let p = row(&rows, &pom());
    let c = row(&rows, &cone());
    assert!(
        c.p95_uv_error_texels <= 0.5,
        "cone p95 {:.3} texels > 0.5",
        c.p95_uv_error_texels
    );
    assert!(
        c.samples_per_pixel * 2.0 <= p.samples_per_pixel,
        "cone reads {:.1}/px, more than half of pom@tatarchuk2006's {:.1}",
        c.samples_per_pixel,
        p.samples_per_pixel
    );
}

/// Quadtree displacement at 75° on shapes and wall: its trace of the
/// bilinear height field is exact, so its p95 UV error stays within a
/// quarter of a texel (cone's is 0.22 and 0.11), its hard self-shadow
/// agrees with the exact one on at least 95% of the pixels, and it reads
/// fewer heights a pixel than cone (20.1 and 9.5 against 20.7 and 13.3;
/// reading each node on its own rather than a block of four siblings at
/// once, it read 24.6 on shapes).
#[test]
fn qdm_is_within_a_quarter_texel_at_75_degrees() {
    for source in builtin_sources() {
        let Some(rows) = run(&source, &[75.0], vec![qdm(), cone()]) else {
            return;
        };
        let q = row(&rows, &qdm());
        let c = row(&rows, &cone());
        assert!(
            q.samples_per_pixel < c.samples_per_pixel,
            "{}: qdm reads {:.1} a pixel, cone {:.1}",
            source.name,
            q.samples_per_pixel,
            c.samples_per_pixel
        );
        assert!(
            q.p95_uv_error_texels <= 0.25,
            "{}: qdm p95 {:.3} texels > 0.25",
            source.name,
            q.p95_uv_error_texels
        );
        let a = q.shadow_agreement_pct.expect("qdm self-shadows");
        assert!(
            a >= 95.0,
            "{}: qdm shadows agree on {a:.2}% < 95%",
            source.name
        );
    }
}

/// On `spikes` (one-texel walls and needles, `procedural:spikes`) at 75°,
/// against a reference with a vertex on every texel centre: qdm's exact
/// trace stays within half a texel at p95, where the marches that sample
/// between steps (pom, cone) step over the thin features. Its shadows
/// agree on 99.5% of the pixels: at this angle most of them lie on the
/// features' steep sides, and those facing away from the light are in
/// shadow at once (66.7% while its light ray skipped its first texels
/// there too).
#[test]
fn qdm_hits_one_texel_features_that_marches_step_over() {
    let spikes = spikes();
    let Some(rows) = run(&spikes, &[75.0], vec![qdm(), pom(), cone()]) else {
        return;
    };
    let q = row(&rows, &qdm()).p95_uv_error_texels;
    assert!(q <= 0.5, "qdm p95 {q:.3} texels > 0.5");
    let agree = row(&rows, &qdm()).shadow_agreement_pct.unwrap();
    assert!(agree >= 99.0, "qdm shadows agree on {agree:.2}% < 99%");
    // Scored at the technique's own hit only when asked.
    assert_eq!(row(&rows, &pom()).shadow_term_agreement_pct, None);
    for c in [pom(), cone()] {
        let e = row(&rows, &c).p95_uv_error_texels;
        assert!(
            e > 4.0 * q.max(0.25),
            "{} p95 {e:.3} texels: no miss to show",
            c.label()
        );
    }
}

/// The marches' shadow rays sample from a step along, so on `spikes` they
/// pass through the one-texel walls behind a point facing away from the
/// light; each now tests the surface's slope at its hit first. At 60°
/// their shadows agree with the exact ones on 87.1–92.7% of the pixels,
/// against 77.1–90.6% without that test. Scored at each technique's own
/// hit, the shadow term alone agrees on 2.3–4.8 points more (pom 92.9%,
/// its bevy preset 90.6%, relief 97.5%, cone 95.9%): the rest is the light
/// rays', whose samples step over the one-texel features too.
#[test]
fn marches_shadow_points_facing_away_from_the_light() {
    let pom_bevy = Candidate::new(SurfaceTechnique::POM, Some(Preset::Bevy));
    let cases = [
        (pom(), 88.0),
        (pom_bevy, 85.0),
        (relief(), 92.0),
        (cone(), 88.0),
    ];
    let settings = SurfaceEval {
        angles: vec![60.0],
        candidates: cases.iter().map(|c| c.0).collect(),
        term_at_hit: true,
        ..SurfaceEval::default()
    };
    let Some(rows) = run_with(&spikes(), settings) else {
        return;
    };
    for (c, least) in &cases {
        let r = row(&rows, c);
        let agree = r.shadow_agreement_pct.unwrap();
        assert!(
            agree >= *least,
            "{} shadows agree on {agree:.2}% < {least}%",
            c.label()
        );
        // The view ray's misses come on top of the term's.
        let term = r.shadow_term_agreement_pct.expect("scored at the hit");
        assert!(
            term > agree,
            "{}: the term at its hit {term:.2}% ≤ {agree:.2}% in all",
            c.label()
        );
    }
}

/// Horizon maps baked finer than the height map keep its one-texel
/// features: on `spikes`, with the sun 45° and 60° up, the shadow term
/// agrees with the exact shadows on 96.5% and 98.3% of the pixels (baked
/// four times finer; 94.9% and 96.9% at twice). Sampled a quarter texel
/// off the height map's texel centres, the twice finer bake cut a needle
/// to 56% of its rise and read 91.6% and 93.3%.
#[test]
fn horizon_maps_keep_one_texel_features() {
    let spikes = spikes();
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let settings = SurfaceEval {
        angles: vec![0.0],
        light_elevations: Some(vec![45.0, 60.0]),
        candidates: vec![Candidate::new(SurfaceTechnique::HORIZON, None)],
        ..SurfaceEval::default()
    };
    let rows = evaluate(ctx, &spikes, &settings, |_| {}).expect("evaluation runs");
    for (r, least) in rows.iter().zip([96.0, 97.5]) {
        let term = r.shadow_term_agreement_pct.expect("horizon leaves the UV");
        let sun = r.light_elevation_deg;
        println!("spikes horizon, sun {sun:.0}°: term {term:.1}%");
        assert!(term >= least, "sun {sun:.0}°: term {term:.1}% < {least}%");
    }
}

/// Relief's hard shadow starts on the surface whatever the step counts:
/// without a binary search, and under the tatarchuk2006 preset (which sets
/// only the linear search's counts).
#[test]
fn relief_shadows_hold_without_a_binary_search() {
    let wall = builtin_sources()
        .into_iter()
        .find(|s| s.name == "wall")
        .unwrap();
    let mut unrefined = Candidate::new(SurfaceTechnique::RELIEF, None);
    unrefined.params.binary_steps = 0;
    let tatarchuk = Candidate::new(SurfaceTechnique::RELIEF, Some(Preset::Tatarchuk2006));
    let Some(rows) = run(&wall, &[60.0], vec![unrefined, tatarchuk]) else {
        return;
    };
    let plain = rows.iter().find(|r| r.preset.is_none()).unwrap();
    let preset = rows.iter().find(|r| r.preset.is_some()).unwrap();
    let a = plain.shadow_agreement_pct.unwrap();
    assert!(
        a >= 90.0,
        "relief without binary steps agrees on {a:.2}% < 90%"
    );
    let b = preset.shadow_agreement_pct.unwrap();
    assert!(b >= 97.0, "relief@tatarchuk2006 agrees on {b:.2}% < 97%");
    assert!(
        preset.p95_uv_error_texels <= 1.0,
        "relief@tatarchuk2006 p95 {:.2} texels",
        preset.p95_uv_error_texels
    );
}

#[test]
fn self_shadows_agree_with_the_exact_reference() {
    for s in builtin_sources() {
        check_shadows(&s);
    }
}

/// Every real height map in the assets folder, with its source's scale.
fn real_maps() -> Vec<HeightSource> {
    let Some(assets) = common::assets() else {
        return Vec::new();
    };
    [
        ("godot-materials/texture_rock_depth.png", 0.08),
        ("godot-materials/texture_bricks_depth.jpg", 0.06),
        ("godot-materials/texture_cheese_depth.png", 0.08),
        ("bevy/textures/parallax_example/cube_depth.png", 0.09),
    ]
    .into_iter()
    .map(|(path, scale)| {
        let height = texmap::image_io::load_height_map(&assets.join(path), HeightConvention::Depth)
            .expect("height map loads");
        HeightSource::new(path, Arc::new(height), scale)
    })
    .collect()
}

/// Every row's self-shadow agrees with the exact one on at least 95% of
/// the pixels of `source` seen at `angle`.
fn assert_shadows_agree(source: &HeightSource, rows: &[SurfaceRow], angle: f32) {
    for r in rows {
        let a = r.shadow_agreement_pct.unwrap();
        assert!(
            a >= 95.0,
            "{} {}@{:?} at {angle}°: {a:.2}% < 95%",
            source.name,
            r.technique,
            r.preset
        );
    }
}

/// POM and relief, with every preset: self-shadows within 95% of the
/// exact ones at 60° on every real height map, and at 75° on `wall`.
#[test]
fn pom_and_relief_shadows_hold_on_real_maps_and_on_wall_at_75_degrees() {
    let candidates = || {
        let mut v = Vec::new();
        for t in [SurfaceTechnique::POM, SurfaceTechnique::RELIEF] {
            v.push(Candidate::new(t, None));
            for &p in Preset::ALL {
                v.push(Candidate::new(t, Some(p)));
            }
        }
        v
    };
    let wall = builtin_sources()
        .into_iter()
        .find(|s| s.name == "wall")
        .unwrap();
    let mut cases: Vec<(HeightSource, f32)> = vec![(wall, 75.0)];
    cases.extend(real_maps().into_iter().map(|m| (m, 60.0)));
    for (source, angle) in cases {
        let Some(rows) = run(&source, &[angle], candidates()) else {
            return;
        };
        assert_shadows_agree(&source, &rows, angle);
    }
}

#[test]
fn self_shadows_agree_on_the_rock_depth_map() {
    if let Some(rock) = rock() {
        check_shadows(&rock);
    }
}

/// Fraction of lit-facing pixels in pom's penumbra (strictly between lit and
/// shadowed) for a softness.
fn penumbra_fraction(softness: f32) -> Option<f64> {
    let (ctx, _guard) = common::gpu()?;
    let scene = BuiltinScene::Shapes.build(&BuiltinParams {
        texture_size: 256,
        ..BuiltinParams::default()
    });
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
    let mut s = RenderSettings::new(256, 256, SurfaceTechnique::POM, scene.camera.unwrap());
    s.lights = scene.lights.clone();
    s.surface = Preset::Tatarchuk2006.params();
    s.surface.shadow_softness = softness;
    s.aux = true;
    let aux = renderer.render(ctx, &gpu, &s).unwrap().aux.unwrap();
    let (mut partial, mut n) = (0usize, 0usize);
    for (i, px) in aux.surface.iter().enumerate() {
        if aux.covered(i) {
            n += 1;
            if px[3] > 0.02 && px[3] < 0.98 {
                partial += 1;
            }
        }
    }
    Some(partial as f64 / n as f64)
}

#[test]
fn pom_shadows_soften_monotonically_with_softness() {
    let mut last = -1.0;
    for softness in [0.005, 0.01, 0.02, 0.05, 0.1, 0.2] {
        let Some(f) = penumbra_fraction(softness) else {
            return;
        };
        println!(
            "softness {softness}: {:.2}% of pixels in penumbra",
            f * 100.0
        );
        assert!(
            f > last,
            "softness {softness}: penumbra {f} did not grow from {last}"
        );
        last = f;
    }
}

/// With depth output, geometry that pierces the relief shows where the
/// relief is deeper than it; without, the polygon hides it entirely.
#[test]
fn displaced_depth_lets_geometry_pierce_the_relief() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let mut scene = BuiltinScene::Shapes.build(&BuiltinParams {
        texture_size: 256,
        ..BuiltinParams::default()
    });
    let scale = scene.materials[0].height_scale;
    // A red slab halfway down the relief, under the polygon.
    let slab = texmap::scene::procedural::box_mesh(glam::Vec3::new(1.6, 1.6, 0.01));
    scene.materials.push(texmap::scene::Material {
        base_color: glam::Vec4::new(1.0, 0.0, 0.0, 1.0),
        specular: 0.0,
        ..Default::default()
    });
    scene.instances.push(texmap::scene::Instance {
        mesh: Arc::new(slab),
        material: scene.materials.len() - 1,
        model_to_world: glam::Mat4::from_translation(glam::Vec3::new(0.0, 0.0, -0.5 * scale)),
    });
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
    let mut red = |write_depth: bool| {
        let mut s = RenderSettings::new(200, 200, SurfaceTechnique::RELIEF, scene.camera.unwrap());
        s.lights = scene.lights.clone();
        s.ambient = glam::Vec3::splat(0.3);
        s.surface.write_depth = write_depth;
        let img = renderer.render(ctx, &gpu, &s).unwrap().color;
        img.pixels()
            .filter(|p| p[0] > 100 && p[1] < 40 && p[2] < 40)
            .count()
    };
    let (with, without) = (red(true), red(false));
    println!("slab pixels: {with} with depth output, {without} without");
    assert_eq!(
        without, 0,
        "without depth output the polygon must hide the slab"
    );
    assert!(
        with > 2000,
        "with depth output the slab must show where the relief is deep ({with} px)"
    );
}

/// Curved relief's silhouettes follow the displaced object (IoU ≥ 0.95 at
/// every view), and better than plain relief's, which keep the polygon's.
#[test]
fn relief_curved_silhouettes_follow_the_displaced_geometry() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    use texmap::eval::silhouette::{evaluate, SilhouetteEval};
    let rows = evaluate(ctx, &SilhouetteEval::default(), |_| {}).expect("evaluation runs");
    for r in &rows {
        println!(
            "{} {} {}°: IoU {:.4} (extra {}, missing {})",
            r.scene,
            r.technique,
            r.elevation_deg,
            r.silhouette_iou,
            r.extra_pixels,
            r.missing_pixels
        );
    }
    assert_eq!(rows.len(), 2 * 3 * 2);
    for curved in rows.iter().filter(|r| r.technique == "relief-curved") {
        let plain = rows
            .iter()
            .find(|r| {
                r.technique == "relief"
                    && r.scene == curved.scene
                    && r.elevation_deg == curved.elevation_deg
            })
            .unwrap();
        assert!(
            curved.silhouette_iou >= 0.95,
            "{} at {}°: IoU {:.4}",
            curved.scene,
            curved.elevation_deg,
            curved.silhouette_iou
        );
        // Plain relief covers the whole undisplaced object.
        assert_eq!(plain.missing_pixels, 0);
        assert!(
            curved.extra_pixels * 4 <= plain.extra_pixels
                && curved.silhouette_iou > plain.silhouette_iou,
            "{} at {}°: relief-curved {:?} vs relief {:?}",
            curved.scene,
            curved.elevation_deg,
            (curved.silhouette_iou, curved.extra_pixels),
            (plain.silhouette_iou, plain.extra_pixels)
        );
    }
}

/// The viewer's live UV error: in each scene's own view of `wall`,
/// `shapes`, `sphere` and `torus`, pom's UVs land near those of the
/// displaced geometry and flat's (no parallax) far from them.
#[test]
fn live_uv_error_separates_parallax_from_none() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    use texmap::eval::uv_error::score_frame;
    let params = BuiltinParams::default();
    let mut renderer = Renderer::new(ctx);
    for kind in [
        BuiltinScene::Wall,
        BuiltinScene::Shapes,
        BuiltinScene::Sphere,
        BuiltinScene::Torus,
    ] {
        let scene = kind.build(&params);
        let truth = kind
            .displaced_geometry(&params, 4)
            .expect("has a reference");
        let texels = {
            let h = scene.materials[0].height_map.as_ref().unwrap();
            (h.width, h.height)
        };
        let test_gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
        let truth_gpu = GpuScene::upload(ctx, &renderer, &truth).unwrap();
        let camera = scene.opening_camera(1.0);
        let score = |renderer: &mut Renderer, t: SurfaceTechnique| {
            let mut s = RenderSettings::new(192, 192, t, camera);
            s.lights = scene.lights.clone();
            score_frame(ctx, renderer, &test_gpu, &truth_gpu, &s, texels).unwrap()
        };
        let (pom, flat) = (
            score(&mut renderer, SurfaceTechnique::POM),
            score(&mut renderer, SurfaceTechnique::FLAT),
        );
        println!("{}: pom {pom:?}, flat {flat:?}", kind.name());
        assert!(pom.pixels > 192 * 192 / 10, "{}: {pom:?}", kind.name());
        assert!(
            pom.mean_texels * 2.0 < flat.mean_texels,
            "{}: pom {:.2} texels, flat {:.2}",
            kind.name(),
            pom.mean_texels,
            flat.mean_texels
        );
    }
}

/// `map`'s centre square resampled to `side`² texels, each the mean of 4×4
/// bilinear samples of its footprint.
fn cut_square(map: &texmap::maps::HeightMap, side: u32) -> texmap::maps::HeightMap {
    let (w, h) = (map.width as f32, map.height as f32);
    let span = w.min(h);
    let (u0, v0) = ((w - span) / (2.0 * w), (h - span) / (2.0 * h));
    let values = (0..side * side)
        .map(|t| {
            let (x, y) = ((t % side) as f32, (t / side) as f32);
            let mut sum = 0.0;
            for k in 0..16 {
                let sx = x + ((k % 4) as f32 + 0.5) / 4.0;
                let sy = y + ((k / 4) as f32 + 0.5) / 4.0;
                sum += map.sample_bilinear(
                    u0 + sx / side as f32 * span / w,
                    v0 + sy / side as f32 * span / h,
                );
            }
            sum / 16.0
        })
        .collect();
    texmap::maps::HeightMap::new(side, side, values)
}

/// The brick field at 256² and scale 0.1, and where the assets are at hand
/// Godot's rock and bricks maps cut to 256² at the same scale.
fn small_steep_maps() -> Vec<HeightSource> {
    let bricks = texmap::scene::procedural::brick_wall(256).0;
    let mut sources = vec![HeightSource::new("bricks-256", Arc::new(bricks), 0.1)];
    if let Some(assets) = common::assets() {
        for path in [
            "godot-materials/texture_rock_depth.png",
            "godot-materials/texture_bricks_depth.jpg",
        ] {
            let map =
                texmap::image_io::load_height_map(&assets.join(path), HeightConvention::Depth)
                    .expect("height map loads");
            sources.push(HeightSource::new(
                path,
                Arc::new(cut_square(&map, 256)),
                0.1,
            ));
        }
    }
    sources
}

/// Horizon mapping on small maps with steep relief: the brick field at 256²
/// and scale 0.1, whose mortar steps rise some 25 texels within a texel or
/// two, and Godot's rock and bricks maps cut to their centre squares,
/// resampled to 256² and taken at scale 0.1. Head-on, with suns from 10° to
/// 60°, at least 95% of the pixels agree with the exact shadows, the term
/// alone too. Measured 95.2–97.7% on the bricks, 98.1–99.2% on the rock cut
/// and 96.5–97.3% on the bricks cut. With Welsh's depth iterated as a fixed
/// point and the maps baked at twice the resolution, the bricks read
/// 91.4–92.7%: the iteration diverges on the steps (p95 UV error 2.80
/// texels, 0.81 with the bracketed secant steps), and the angles between
/// texels are interpolated over a twice coarser lattice (docs/figures.md).
#[test]
fn horizon_holds_on_small_maps_with_steep_steps() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let settings = SurfaceEval {
        angles: vec![0.0],
        light_elevations: Some(vec![10.0, 20.0, 30.0, 45.0, 60.0]),
        candidates: vec![Candidate::new(SurfaceTechnique::HORIZON, None)],
        ..SurfaceEval::default()
    };
    let sources = small_steep_maps();
    for source in &sources {
        let rows = evaluate(ctx, source, &settings, |_| {}).expect("evaluation runs");
        assert_eq!(rows.len(), 5);
        for r in &rows {
            let all = r.shadow_agreement_pct.expect("horizon self-shadows");
            let term = r.shadow_term_agreement_pct.expect("horizon leaves the UV");
            let (sun, name) = (r.light_elevation_deg, &source.name);
            println!(
                "{name} at 256², horizon, sun {sun:.0}°: {all:.1}% ({term:.1}% the term alone), p95 {:.2} texels",
                r.p95_uv_error_texels
            );
            assert!(all >= 95.0, "{name}, sun {sun:.0}°: {all:.1}%");
            assert!(term >= 95.0, "{name}, sun {sun:.0}°: term {term:.1}%");
        }
    }
}

/// POM's soft self-shadow, with every preset, and relief's hard one, seen
/// at 60° on the small steep maps above: at least 95% of the pixels agree
/// with the exact shadows. Measured on the brick field: pom 96.0–98.1%,
/// relief 97.7%; on the rock cut 99.0–99.4% and 99.4%, on the bricks cut
/// 96.8–98.1% and 97.9%. Pom's light ray starts from two line fits inside the last
/// linear step; as plain regula falsi they kept one end on steep steps
/// and left the start inside the relief, and pom read 95.0–97.2% there
/// (false shadows 2.6–4.7% of the pixels); Illinois' halving of the kept
/// end's gap brought them to 1.6–3.7% at no extra read.
#[test]
fn pom_and_relief_shadows_hold_on_small_maps_with_steep_steps() {
    let mut candidates = vec![relief(), Candidate::new(SurfaceTechnique::POM, None)];
    candidates.extend(
        Preset::ALL
            .iter()
            .map(|&p| Candidate::new(SurfaceTechnique::POM, Some(p))),
    );
    for source in small_steep_maps() {
        let Some(rows) = run(&source, &[60.0], candidates.clone()) else {
            return;
        };
        assert_shadows_agree(&source, &rows, 60.0);
    }
}

/// Horizon mapping against exact shadows of the displaced surface, head-on,
/// with the maps baked at load: at least 95% of the pixels agree for suns
/// from 10° to 60° at the default light's azimuth (between two baked
/// directions, 8° from the nearer at 10°), on `shapes`, `wall` and Godot's
/// rock map (1024 × 666, whose diagonal directions lie at 57° and 123°).
/// That is the target; measured 95.1–99.9%, 96.8–99.4% and
/// 96.2–97.8% (docs/figures.md). Without the parallax offset the same
/// lookup agrees on fewer pixels of `wall` at 30° (the polygon's own UV
/// misses the point seen: p95 4.6 texels). The shadow term scored at the
/// point the technique shades holds 95% too. The parallax's secant steps
/// bring `wall`'s p95 UV error head-on from 0.94 texels to 0.27.
#[test]
fn horizon_shadows_meet_the_target_head_on() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let plain = Candidate::new(SurfaceTechnique::HORIZON, None);
    let settings = SurfaceEval {
        angles: vec![0.0],
        light_elevations: Some(vec![10.0, 20.0, 30.0, 45.0, 60.0]),
        candidates: vec![plain],
        ..SurfaceEval::default()
    };
    for source in builtin_sources().into_iter().chain(rock()) {
        let rows = evaluate(ctx, &source, &settings, |_| {}).expect("evaluation runs");
        assert_eq!(rows.len(), 5);
        for r in &rows {
            let all = r.shadow_agreement_pct.expect("horizon self-shadows");
            let term = r.shadow_term_agreement_pct.expect("horizon leaves the UV");
            let (sun, name) = (r.light_elevation_deg, &source.name);
            println!("{name} horizon, sun {sun:.0}°: {all:.1}% ({term:.1}% the term alone)");
            assert!(all >= 95.0, "{name}, sun {sun:.0}°: {all:.1}%");
            assert!(term >= 95.0, "{name}, sun {sun:.0}°: term {term:.1}%");
            if name == "wall" {
                // The parallax refined: 0.27 texels (0.94 with one read).
                let p95 = r.p95_uv_error_texels;
                assert!(
                    p95 <= 0.5,
                    "wall, sun {sun:.0}°: p95 UV error {p95:.2} texels"
                );
            }
        }
    }
    let mut unshifted = plain;
    unshifted.params.parallax_offset = false;
    let wall = builtin_sources()
        .into_iter()
        .find(|s| s.name == "wall")
        .unwrap();
    let at_30 = SurfaceEval {
        light_elevations: Some(vec![30.0]),
        candidates: vec![plain, unshifted],
        ..settings
    };
    let rows = evaluate(ctx, &wall, &at_30, |_| {}).expect("evaluation runs");
    let (with, without) = (&rows[0], &rows[1]);
    assert!(with.max_offset_over_scale > 0.1 && without.max_offset_over_scale < 0.01);
    let agreement = |r: &SurfaceRow| r.shadow_agreement_pct.unwrap();
    assert!(
        agreement(without) + 2.0 < agreement(with),
        "without the offset {:.1}%, with it {:.1}%",
        agreement(without),
        agreement(with)
    );
}
