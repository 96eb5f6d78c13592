//! GPU tests of the shadow techniques: the targets on `city`, no
//! acne with the default bias, and golden images on `city` and `wall`.

mod common;

use glam::Vec3;
use texmap::eval::shadow::{evaluate, mean_misclassified, sun_sweep, ShadowEval};
use texmap::reference::golden;
use texmap::render::{GpuScene, RenderSettings, Renderer};
use texmap::scene::{BuiltinParams, BuiltinScene, Light};
use texmap::shadow::{MomentPrecision, ShadowFilter, ShadowSettings, ShadowTechnique, SplitScheme};
use texmap::surface::SurfaceTechnique;

/// Mean FLIP a golden render may differ by (see the constant's docs).
const GOLDEN_FLIP: f32 = golden::TOLERANCE;

fn technique(name: &str) -> ShadowTechnique {
    ShadowTechnique::parse(name).unwrap().unwrap()
}

/// `kind` built (with 256² textures where `small`), a renderer and the
/// scene on the GPU: what most tests here draw with.
fn uploaded(
    ctx: &texmap::gpu::GpuContext,
    kind: BuiltinScene,
    small: bool,
) -> (texmap::scene::Scene, Renderer, GpuScene) {
    let mut params = BuiltinParams::default();
    if small {
        params.texture_size = 256;
    }
    let scene = kind.build(&params);
    let renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
    (scene, renderer, gpu)
}

/// Splits pay: with the same texel budget, 3 practical splits (λ = 0.5)
/// misclassify at most a third as many pixels as one map, the issue's
/// target, on city's ground-level view with the sun at 30°: in the scene's
/// view (sun azimuth 40°) and on average over eight sun azimuths, so that
/// the claim does not rest on how one shadow edge near the camera falls on
/// the texel grid. Measured: 1.31% against 4.18% (0.313), and a mean of
/// 3.33% against 10.66% (0.312).
#[test]
fn splits_pay_on_city() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = BuiltinScene::City.build(&BuiltinParams {
        sun_elevation_deg: 30.0,
        ..BuiltinParams::default()
    });
    let pssm = ShadowTechnique {
        filter: ShadowFilter::new(&texmap::shadow::filters::basic::BASIC),
        splits: Some((3, SplitScheme::Practical { lambda: 0.5 })),
        ..ShadowTechnique::BASIC
    };
    let settings = ShadowEval {
        width: 960,
        height: 540,
        budget: 2048,
        techniques: vec![ShadowTechnique::BASIC, pssm],
        repeats: 0,
        ..Default::default()
    };
    let camera = scene.camera.unwrap();
    let rows = evaluate(ctx, &scene, camera, scene.lights[0], &settings, |_| {}).unwrap();
    for r in &rows {
        println!(
            "{}: {} texels, misclassified {:.2}%",
            r.technique, r.texels, r.misclassified_pct
        );
    }
    let (basic, split) = (&rows[0], &rows[1]);
    assert!(
        split.texels <= basic.texels,
        "pssm used more texels than basic"
    );
    assert!(
        basic.misclassified_pct > 1.0,
        "basic should alias on city ({:.2}%)",
        basic.misclassified_pct
    );
    assert!(
        split.misclassified_pct * 3.0 <= basic.misclassified_pct,
        "pssm {:.2}% is more than a third of basic's {:.2}%",
        split.misclassified_pct,
        basic.misclassified_pct
    );
    let sweep = sun_sweep(ctx, &scene, camera, 30.0, 8, &settings, |_| {}).unwrap();
    let (b, p) = (
        mean_misclassified(&sweep, "basic").unwrap(),
        mean_misclassified(&sweep, "pssm").unwrap(),
    );
    println!(
        "over 8 sun azimuths: basic {b:.2}%, pssm {p:.2}% ({:.3})",
        p / b
    );
    assert_eq!(sweep.len(), 16);
    assert!(
        p * 3.0 <= b,
        "mean pssm {p:.2}% is more than a third of basic's {b:.2}%"
    );
}

/// psm (Stamminger & Drettakis 2002) misclassifies no more than basic at
/// equal texels on city: in the scene's view and on average over eight sun
/// azimuths at 30°; and psm+pcf, psm+vsm and psm+evsm no more than pcf,
/// vsm and evsm on one map. Measured: 0.18% against 4.18%, a mean of 0.54%
/// against 10.66%.
#[test]
fn psm_beats_basic_on_city() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = BuiltinScene::City.build(&BuiltinParams {
        sun_elevation_deg: 30.0,
        ..BuiltinParams::default()
    });
    let names = [
        "basic", "psm", "pcf", "psm+pcf", "vsm", "psm+vsm", "evsm", "psm+evsm",
    ];
    let settings = ShadowEval {
        width: 960,
        height: 540,
        budget: 2048,
        techniques: names.map(technique).to_vec(),
        repeats: 0,
        ..Default::default()
    };
    let camera = scene.camera.unwrap();
    let rows = evaluate(ctx, &scene, camera, scene.lights[0], &settings, |_| {}).unwrap();
    for pair in rows.chunks(2) {
        let (plain, warped) = (&pair[0], &pair[1]);
        println!(
            "{} {:.2}% (fallbacks {}), {} {:.2}%",
            warped.technique,
            warped.misclassified_pct,
            warped.warp_fallbacks,
            plain.technique,
            plain.misclassified_pct
        );
        assert_eq!(warped.texels, plain.texels);
        assert_eq!(warped.warp_fallbacks, 0, "{}", warped.technique);
        assert!(
            warped.misclassified_pct <= plain.misclassified_pct,
            "{} misclassifies {:.2}%, more than {}'s {:.2}%",
            warped.technique,
            warped.misclassified_pct,
            plain.technique,
            plain.misclassified_pct
        );
    }
    let settings = ShadowEval {
        techniques: vec![ShadowTechnique::BASIC, technique("psm")],
        ..settings
    };
    let sweep = sun_sweep(ctx, &scene, camera, 30.0, 8, &settings, |_| {}).unwrap();
    let (b, p) = (
        mean_misclassified(&sweep, "basic").unwrap(),
        mean_misclassified(&sweep, "psm").unwrap(),
    );
    let fallbacks: u32 = sweep.iter().map(|r| r.warp_fallbacks).sum();
    println!("over 8 sun azimuths: basic {b:.2}%, psm {p:.2}%, {fallbacks} fallbacks");
    assert!(p <= b, "mean psm {p:.2}% is more than basic's {b:.2}%");
}

/// Every post-perspective light case of psm renders as its golden on city
/// and is the case the plan says: a sun in front of the camera (a point
/// light in post-perspective space), one behind it (an inverted point
/// light), one parallel to the image plane (still directional), and spot
/// lights on the camera plane (directional) and ahead of it (a point);
/// and in each it misclassifies no more than basic against the ray-traced
/// reference, and under 1% (measured: 0.17, 0.29, 0.23, 0.24 and 0.59%
/// against basic's 0.36, 0.43, 0.36, 0.57 and 1.83%).
#[test]
fn golden_psm_light_cases_city() {
    use texmap::shadow::WarpOutcome;
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = BuiltinScene::City.build(&BuiltinParams {
        texture_size: 256,
        ..BuiltinParams::default()
    });
    // Over the street from 80 m up, so no caster ahead of the camera needs
    // a slide and its plane stays where it is.
    let camera =
        texmap::scene::Camera::look_at(Vec3::new(0.0, 80.0, 60.0), Vec3::new(0.0, 0.0, -60.0))
            .with_fov_deg(60.0)
            .with_depth_range(20.0, 400.0);
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
    let mut failures = Vec::new();
    for (name, light, case) in psm_light_cases(&camera) {
        let mut sh = ShadowSettings::new(technique("psm"));
        sh.resolution = 1024;
        let plan = texmap::shadow::plan::plan_maps(
            &sh,
            &camera,
            1.0,
            &scene.bounds(),
            &scene.instance_bounds(),
            &light,
        )
        .unwrap();
        assert_eq!(plan.warps, vec![WarpOutcome::Psm(case)], "{name}");
        let eval = ShadowEval {
            width: 480,
            height: 480,
            techniques: vec![ShadowTechnique::BASIC, technique("psm")],
            repeats: 0,
            ..Default::default()
        };
        let rows = evaluate(ctx, &scene, camera, light, &eval, |_| {}).unwrap();
        let (basic, psm) = (&rows[0], &rows[1]);
        println!(
            "{name}: psm {:.2}%, basic {:.2}% (reference shadows {:.1}%)",
            psm.misclassified_pct, basic.misclassified_pct, psm.reference_shadowed_pct
        );
        assert!(
            psm.misclassified_pct <= basic.misclassified_pct && psm.misclassified_pct < 1.0,
            "{name}: psm misclassifies {:.2}% (basic {:.2}%)",
            psm.misclassified_pct,
            basic.misclassified_pct
        );
        let mut s = RenderSettings::new(256, 256, SurfaceTechnique::FLAT, camera);
        s.lights = vec![light];
        s.ambient = scene.ambient;
        s.msaa = 4;
        s.shadow = Some(sh);
        let img = renderer.render(ctx, &gpu, &s).unwrap().color;
        let file = format!("shadow-city-psm-{name}");
        match golden::check(&golden::default_dir(), &file, &img, GOLDEN_FLIP) {
            Ok(p) => println!("{file}: mean FLIP {:.4}", p.mean_flip),
            Err(e) => failures.push(e),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The lights of [`golden_psm_light_cases_city`], with the case each is in
/// post-perspective space.
fn psm_light_cases(
    camera: &texmap::scene::Camera,
) -> Vec<(&'static str, Light, texmap::shadow::psm::LightCase)> {
    use texmap::shadow::psm::LightCase;
    let forward = camera.forward();
    let right = forward.cross(Vec3::Y).normalize();
    let up = right.cross(forward);
    let level = Vec3::new(forward.x, 0.0, forward.z).normalize();
    let sun = |travel: Vec3| Light::Directional {
        angular_diameter: 0.0,
        direction: travel.normalize(),
        color: Vec3::splat(3.0),
    };
    let spot =
        |position: Vec3, target: Vec3| Light::spot_at(position, target, 60.0, 250.0 * 40.0, 600.0);
    vec![
        (
            "front",
            sun(-level + right * 0.6 - Vec3::Y),
            LightCase::Point,
        ),
        (
            "behind",
            sun(level + right * 0.6 - Vec3::Y),
            LightCase::InvertedPoint,
        ),
        ("parallel", sun(right - up * 1.5), LightCase::Directional),
        (
            "spot-camera-plane",
            spot(camera.eye + right * 40.0, camera.target),
            LightCase::Directional,
        ),
        (
            "spot-ahead",
            spot(Vec3::new(250.0, 60.0, -100.0), Vec3::new(0.0, 0.0, -60.0)),
            LightCase::Point,
        ),
    ]
}

/// Stabilised splits do not swim: under 16 frames of a sub-texel dolly
/// (and of yaw), pssm with `--stabilize` flickers on at most a tenth as
/// many pixels as without. Measured on city at 640×360: 0.000% against
/// 1.73% (dolly) and 0.000% against 1.23% (yaw).
#[test]
fn stabilised_pssm_does_not_swim() {
    use texmap::eval::stability::{evaluate as stability, Motion, StabilityEval};
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = BuiltinScene::City.build(&BuiltinParams::default());
    let settings = StabilityEval {
        techniques: vec![technique("pssm")],
        ..Default::default()
    };
    let camera = scene.camera.unwrap();
    let rows = stability(ctx, &scene, camera, scene.lights[0], &settings, |_| {}).unwrap();
    assert_eq!(rows.len(), 4);
    for motion in Motion::ALL {
        let of = |stabilize: bool| {
            rows.iter()
                .find(|r| r.motion == motion && r.stabilize == stabilize)
                .unwrap()
        };
        let (plain, stable) = (of(false), of(true));
        println!(
            "{}: flicker {:.4}% -> {:.4}%, edge shift {:.3} -> {:.3} px (step {:.4})",
            motion.name(),
            plain.flicker_pct,
            stable.flicker_pct,
            plain.edge_shift_px,
            stable.edge_shift_px,
            plain.step
        );
        assert!(
            plain.flicker_pct > 0.2,
            "{}: refitted splits should swim ({:.3}%)",
            motion.name(),
            plain.flicker_pct
        );
        assert!(
            stable.flicker_pct * 10.0 <= plain.flicker_pct,
            "{}: stabilised {:.3}% against {:.3}%",
            motion.name(),
            stable.flicker_pct,
            plain.flicker_pct
        );
        assert!(stable.edge_shift_px < plain.edge_shift_px);
    }
}

/// Splits do not spoil moment maps: pssm+vsm and pssm+evsm misclassify no
/// more than vsm on `city`, and at most 1.5× vsm (the soft-shadow issue's
/// bound) on the truck town's view, its framing camera under the sun
/// `eval shadow` picks (25° up, azimuth 345°). There they read 1.38× and
/// less: the view's depth range is narrow, 46–344 m, so the first split is
/// nearly as wide as the whole view with fewer texels (docs/figures.md).
/// With the mips of non-power-of-two moment maps drifting from their
/// footprints (3 splits of 1182² at the 2048² budget) pssm+vsm once read
/// 24.6% against vsm's 8.4% on a low-sun view of the town.
#[test]
fn pssm_moment_maps_beat_one_moment_map() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let settings = ShadowEval {
        width: 960,
        height: 540,
        budget: 2048,
        techniques: vec![
            technique("vsm"),
            technique("pssm+vsm"),
            technique("pssm+evsm"),
        ],
        repeats: 0,
        ..Default::default()
    };
    let city = BuiltinScene::City.build(&BuiltinParams::default());
    let mut views = vec![(city.clone(), city.camera.unwrap(), city.lights[0], 1.0)];
    if let Some(assets) = common::assets() {
        let town = texmap::scene::gltf_import::load(
            &assets.join("godot-truck-town/model/town_model_jpg.gltf"),
        )
        .unwrap();
        let camera = town.opening_camera(960.0 / 540.0);
        let intensity = texmap::scene::light::DEFAULT_SUN_INTENSITY;
        let sun = texmap::eval::sun_pick::pick_sun(&town, &camera, intensity)
            .expect("a sun that shadows part of the town")
            .light;
        views.push((town, camera, sun, 1.5));
    }
    for (scene, camera, light, bound) in views {
        let rows = evaluate(ctx, &scene, camera, light, &settings, |_| {}).unwrap();
        let vsm = rows[0].misclassified_pct;
        for r in &rows[1..] {
            println!(
                "{}: {} {:.2}% (vsm {vsm:.2}%)",
                scene.name, r.technique, r.misclassified_pct
            );
            assert!(
                r.misclassified_pct <= bound * vsm,
                "{}: {} misclassifies {:.2}%, more than {bound}× vsm's {vsm:.2}%",
                scene.name,
                r.technique,
                r.misclassified_pct
            );
        }
    }
}

/// The default bias leaves an unoccluded wall lit at a grazing light: no acne.
#[test]
fn default_bias_gives_no_acne_on_the_wall() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let (scene, mut renderer, gpu) = uploaded(ctx, BuiltinScene::Wall, true);
    for name in [
        "basic",
        "pcf",
        "pssm",
        "vsm",
        "evsm",
        "msm",
        "pcss",
        "pssm+pcss",
        "lispsm",
        "pssm+lispsm",
        "psm",
        "psm+pcf",
        "psm+vsm",
        "psm+msm",
    ] {
        let mut s = RenderSettings::new(256, 256, SurfaceTechnique::FLAT, scene.camera.unwrap());
        s.lights = scene.lights.clone();
        s.aux = true;
        s.shadow = Some(ShadowSettings::new(technique(name)));
        let aux = renderer.render(ctx, &gpu, &s).unwrap().aux.unwrap();
        let covered: Vec<usize> = (0..aux.surface.len()).filter(|&i| aux.covered(i)).collect();
        let dark = covered
            .iter()
            .filter(|&&i| aux.surface[i][3] < 0.99)
            .count();
        let pct = 100.0 * dark as f64 / covered.len() as f64;
        println!("{name}: {pct:.3}% of the wall shadowed");
        assert!(pct < 0.1, "{name}: acne on {pct:.3}% of an unoccluded wall");
    }
}

/// The lights a golden of `technique` is drawn under: for a soft-shadow
/// filter (`pcss`), the same lights with a 1.5° sun or a 0.5 m radius, so
/// that its penumbrae show.
fn soft_for(technique: &str, lights: &[Light]) -> Vec<Light> {
    if !technique.contains("pcss") {
        return lights.to_vec();
    }
    let size = |l: &Light| match l {
        Light::Directional { .. } => 1.5f32.to_radians(),
        _ => 0.5,
    };
    lights.iter().map(|l| l.with_size(size(l))).collect()
}

fn golden(kind: BuiltinScene, surface: SurfaceTechnique) {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let (scene, mut renderer, gpu) = uploaded(ctx, kind, true);
    let mut failures = Vec::new();
    for name in [
        "basic",
        "pcf",
        "pssm",
        "pssm+pcf",
        "vsm",
        "evsm",
        "pssm+vsm",
        "pssm+evsm",
        "msm",
        "pssm+msm",
        "pcss",
        "pssm+pcss",
        "lispsm",
        "pssm+lispsm",
        "psm",
        "psm+pcf",
        "psm+vsm",
    ] {
        let mut s = RenderSettings::new(256, 256, surface, scene.camera.unwrap());
        s.lights = soft_for(name, &scene.lights);
        s.ambient = scene.ambient;
        s.msaa = 4;
        let mut sh = ShadowSettings::new(technique(name));
        sh.resolution = 1024;
        s.shadow = Some(sh);
        let img = renderer.render(ctx, &gpu, &s).unwrap().color;
        let file = format!("shadow-{}-{}", kind.name(), name.replace('+', "-"));
        match golden::check(&golden::default_dir(), &file, &img, GOLDEN_FLIP) {
            Ok(p) => println!("{file}: mean FLIP {:.4}", p.mean_flip),
            Err(e) => failures.push(e),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn golden_shadows_city() {
    golden(BuiltinScene::City, SurfaceTechnique::FLAT);
}

#[test]
fn golden_shadows_wall() {
    golden(BuiltinScene::Wall, SurfaceTechnique::RELIEF);
}

/// Shadows actually darken something on city, and the debug view colours
/// splits differently.
#[test]
fn shadows_darken_and_debug_view_colours_splits() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let (scene, mut renderer, gpu) = uploaded(ctx, BuiltinScene::City, false);
    let mean = |img: &image::RgbaImage| {
        img.pixels()
            .map(|p| p[0] as f64 + p[1] as f64 + p[2] as f64)
            .sum::<f64>()
    };
    let mut s = RenderSettings::new(200, 120, SurfaceTechnique::FLAT, scene.camera.unwrap());
    s.lights = scene.lights.clone();
    let lit = renderer.render(ctx, &gpu, &s).unwrap().color;
    s.shadow = Some(ShadowSettings::new(technique("pssm")));
    let shadowed = renderer.render(ctx, &gpu, &s).unwrap();
    assert!(
        mean(&shadowed.color) < mean(&lit) * 0.95,
        "shadows did not darken the scene"
    );
    let info = shadowed.shadow.unwrap();
    assert_eq!(info.split_far.len(), 3);
    assert!(info.split_far.windows(2).all(|w| w[0] < w[1]));
    let mut debug = ShadowSettings::new(technique("pssm"));
    debug.debug_splits = true;
    s.shadow = Some(debug);
    let tinted = renderer.render(ctx, &gpu, &s).unwrap().color;
    let (mut reddish, mut other) = (0, 0);
    for (a, b) in tinted.pixels().zip(shadowed.color.pixels()) {
        if a[0] as i32 > a[1] as i32 + 20 {
            reddish += 1;
        } else if a != b {
            other += 1;
        }
    }
    assert!(
        reddish > 100 && other > 100,
        "split tints: {reddish} near, {other} far"
    );
}

/// EVSM bleeds less than VSM where occluders overlap.
#[test]
fn evsm_and_msm_bleed_less_than_vsm_where_occluders_overlap() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = texmap::scene::builtin::stacked_plates();
    let settings = ShadowEval {
        width: 640,
        height: 360,
        budget: 2048,
        techniques: vec![technique("vsm"), technique("evsm"), technique("msm")],
        repeats: 0,
        ..Default::default()
    };
    let rows = evaluate(
        ctx,
        &scene,
        scene.camera.unwrap(),
        scene.lights[0],
        &settings,
        |_| {},
    )
    .unwrap();
    let (vsm, evsm, msm) = (&rows[0], &rows[1], &rows[2]);
    println!(
        "umbra bleeding: vsm {:.2}%, evsm {:.2}%, msm {:.2}% (reference shadows {:.1}%)",
        vsm.umbra_bleeding_pct,
        evsm.umbra_bleeding_pct,
        msm.umbra_bleeding_pct,
        vsm.reference_shadowed_pct
    );
    assert!(
        vsm.umbra_bleeding_pct > 1.0,
        "vsm should bleed under the stacked plates"
    );
    assert!(
        evsm.umbra_bleeding_pct < vsm.umbra_bleeding_pct,
        "evsm bleeds {:.2}%, vsm {:.2}%",
        evsm.umbra_bleeding_pct,
        vsm.umbra_bleeding_pct
    );
    // Four moments bound the occluded share at least as tightly as evsm's
    // two warps here (Peters & Klein 2015).
    assert!(
        msm.umbra_bleeding_pct <= evsm.umbra_bleeding_pct
            && msm.umbra_bleeding_pct < vsm.umbra_bleeding_pct,
        "msm bleeds {:.2}%, evsm {:.2}%, vsm {:.2}%",
        msm.umbra_bleeding_pct,
        evsm.umbra_bleeding_pct,
        vsm.umbra_bleeding_pct
    );
}

/// `repeats: 0` scores one untimed frame: the same rows as a timed
/// evaluation, without GPU times.
#[test]
fn untimed_evaluation_scores_like_a_timed_one() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = texmap::scene::builtin::stacked_plates();
    let run = |repeats| {
        let settings = ShadowEval {
            width: 320,
            height: 180,
            budget: 1024,
            techniques: vec![technique("pcf"), technique("vsm")],
            repeats,
            ..Default::default()
        };
        let camera = scene.camera.unwrap();
        evaluate(ctx, &scene, camera, scene.lights[0], &settings, |_| {}).unwrap()
    };
    let (untimed, timed) = (run(0), run(2));
    assert_eq!(untimed.len(), timed.len());
    for (u, t) in untimed.iter().zip(&timed) {
        assert_eq!(u.technique, t.technique);
        assert_eq!(u.misclassified_pct, t.misclassified_pct, "{}", u.technique);
        assert_eq!(
            u.umbra_bleeding_pct, t.umbra_bleeding_pct,
            "{}",
            u.technique
        );
        assert!(
            u.gpu_ms.is_none(),
            "{}: an untimed frame has no GPU time",
            u.technique
        );
    }
}

/// 16-bit moments (the fallback where 32-bit floats cannot be filtered, as
/// on GL) score like 32-bit ones against the ray-traced reference: vsm
/// splits each moment into two halves, evsm lowers its exponents, msm
/// stores its quantised moments in 16-bit fixed point where the adapter
/// draws and filters it.
#[test]
fn half_precision_moments_score_like_f32() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    if !ctx.features.float32_filterable {
        println!("skipped: no FLOAT32_FILTERABLE to compare against");
        return;
    }
    let scene = BuiltinScene::City.build(&BuiltinParams::default());
    let rows = |precision| {
        let settings = ShadowEval {
            width: 640,
            height: 360,
            techniques: vec![technique("vsm"), technique("evsm"), technique("msm")],
            repeats: 0,
            moment_precision: precision,
            ..Default::default()
        };
        evaluate(
            ctx,
            &scene,
            scene.camera.unwrap(),
            scene.lights[0],
            &settings,
            |_| {},
        )
        .unwrap()
    };
    let (full, half) = (rows(MomentPrecision::F32), rows(MomentPrecision::F16));
    for (f, h) in full.iter().zip(&half) {
        println!(
            "{}: misclassified f32 {:.2}% f16 {:.2}%, umbra bleeding f32 {:.2}% f16 {:.2}%",
            f.technique,
            f.misclassified_pct,
            h.misclassified_pct,
            f.umbra_bleeding_pct,
            h.umbra_bleeding_pct
        );
        assert!(
            (h.misclassified_pct - f.misclassified_pct).abs() <= 0.5,
            "{}: f16 misclassifies {:.2}%, f32 {:.2}%",
            f.technique,
            h.misclassified_pct,
            f.misclassified_pct
        );
    }
    // Fixed point keeps msm's bleeding where f32 has it (half floats
    // bled 37.5% against 7.8%).
    if ctx.features.unorm16 {
        assert!(
            (half[2].umbra_bleeding_pct - full[2].umbra_bleeding_pct).abs() <= 1.0,
            "msm f16 bleeds {:.2}%, f32 {:.2}%",
            half[2].umbra_bleeding_pct,
            full[2].umbra_bleeding_pct
        );
    } else {
        println!("msm's fixed-point check skipped: RGBA16Unorm neither draws nor filters here");
    }
    // Split halves keep vsm's bleeding where f32 has it.
    assert!(
        (half[0].umbra_bleeding_pct - full[0].umbra_bleeding_pct).abs() <= 1.0,
        "vsm f16 bleeds {:.2}%, f32 {:.2}%",
        half[0].umbra_bleeding_pct,
        full[0].umbra_bleeding_pct
    );
}

fn punctual_lights() -> [(&'static str, Light); 2] {
    texmap::scene::builtin::city_punctual_lights()
}

/// basic, pcf, pcss and the moment filters take point and spot lights through
/// perspective light frusta (six cube faces for a point light), and agree
/// with the ray-traced shadows; pssm is left out for them.
#[test]
fn point_and_spot_shadows_match_ray_traced_ones() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = BuiltinScene::City.build(&BuiltinParams::default());
    for (name, light) in punctual_lights() {
        let settings = ShadowEval {
            width: 640,
            height: 360,
            techniques: ["basic", "pcf", "vsm", "evsm", "msm", "pcss", "pssm"]
                .map(technique)
                .to_vec(),
            repeats: 0,
            ..Default::default()
        };
        let rows = evaluate(ctx, &scene, scene.camera.unwrap(), light, &settings, |_| {}).unwrap();
        assert_eq!(rows.len(), 6, "{name}: pssm should be skipped");
        for r in &rows {
            println!(
                "{name} {}: {} texels in {} layers, misclassified {:.2}% of which the reference shadows {:.2}%",
                r.technique, r.texels, r.layers, r.misclassified_pct, r.reference_shadowed_pct
            );
            assert_eq!(r.layers, if name == "point" { 6 } else { 1 });
            assert!(
                r.reference_shadowed_pct > 3.0,
                "{name}: too little shadow in view to test ({:.2}%)",
                r.reference_shadowed_pct
            );
            assert!(
                r.misclassified_pct <= 2.0 && r.misclassified_pct * 5.0 <= r.reference_shadowed_pct,
                "{name} {}: misclassified {:.2}%, false lit {:.2}% (reference shadows {:.2}%)",
                r.technique,
                r.misclassified_pct,
                r.false_lit_pct,
                r.reference_shadowed_pct
            );
        }
    }
}

#[test]
fn golden_point_and_spot_shadows_city() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let (scene, mut renderer, gpu) = uploaded(ctx, BuiltinScene::City, true);
    let mut failures = Vec::new();
    for (light_name, light) in punctual_lights() {
        for name in ["basic", "pcf", "vsm", "msm", "pcss"] {
            let mut s =
                RenderSettings::new(256, 256, SurfaceTechnique::FLAT, scene.camera.unwrap());
            s.lights = soft_for(name, &[light]);
            s.ambient = scene.ambient;
            s.msaa = 4;
            let mut sh = ShadowSettings::new(technique(name));
            sh.resolution = 1024;
            s.shadow = Some(sh);
            let img = renderer.render(ctx, &gpu, &s).unwrap().color;
            let file = format!("shadow-city-{light_name}-{name}");
            match golden::check(&golden::default_dir(), &file, &img, GOLDEN_FLIP) {
                Ok(p) => println!("{file}: mean FLIP {:.4}", p.mean_flip),
                Err(e) => failures.push(e),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Blending across split borders changes some pixels (those in the blend
/// bands), far from all.
#[test]
fn split_blending_changes_some_pixels_not_all() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let (scene, mut renderer, gpu) = uploaded(ctx, BuiltinScene::City, false);
    let draw = |renderer: &mut Renderer, blend: f32| {
        let mut s = RenderSettings::new(320, 180, SurfaceTechnique::FLAT, scene.camera.unwrap());
        s.lights = scene.lights.clone();
        s.aux = true;
        let mut sh = ShadowSettings::new(technique("pssm+pcf"));
        sh.split_blend = blend;
        s.shadow = Some(sh);
        renderer.render(ctx, &gpu, &s).unwrap()
    };
    let sharp = draw(&mut renderer, 0.0);
    let blended = draw(&mut renderer, 0.2);
    let cuts = sharp.shadow.as_ref().unwrap().split_far.clone();
    let (a, b) = (sharp.aux.unwrap(), blended.aux.unwrap());
    let mut changed = 0;
    for i in 0..a.surface.len() {
        if (a.surface[i][3] - b.surface[i][3]).abs() > 1e-4 {
            changed += 1;
        }
    }
    let pixels = a.surface.len();
    println!("split ends {cuts:?}: blending changed {changed} of {pixels} pixels");
    assert!(changed > 0, "blending changed nothing");
    assert!(
        changed * 4 < pixels,
        "blending changed {changed} of {pixels} pixels"
    );
}

/// The compute prefilter draws the shadows the fragment prefilter does:
/// the same Gaussian, and mip 1 as its 2×2 means, on a single map, on
/// pssm's three layers, on a map of odd side (whose mip 1 the fragment
/// downsample makes) and with moments split into 16-bit halves. The two
/// differ only in rounding: the fragment pass merges taps into bilinear
/// fetches.
#[test]
fn compute_prefilter_shadows_like_the_fragment_prefilter() {
    use texmap::shadow::MomentPrefilter;
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    if ctx.features.software {
        let f = wgpu::TextureFormat::Rg32Float;
        assert!(
            texmap::shadow::prefilter::supported(ctx, f, false),
            "lavapipe and llvmpipe run the compute prefilter"
        );
    }
    let (scene, mut renderer, gpu) = uploaded(ctx, BuiltinScene::City, false);
    let cases = [
        ("vsm", 2048, MomentPrecision::Auto),
        ("vsm", 1001, MomentPrecision::Auto),
        ("pssm+vsm", 2048, MomentPrecision::Auto),
        ("vsm", 2048, MomentPrecision::F16),
    ];
    for (name, budget, precision) in cases {
        let mut draw = |prefilter| {
            let mut s =
                RenderSettings::new(480, 270, SurfaceTechnique::FLAT, scene.camera.unwrap());
            s.lights = scene.lights.clone();
            s.aux = true;
            let mut sh = ShadowSettings::with_budget(technique(name), budget);
            sh.moment_precision = precision;
            sh.moment_prefilter = prefilter;
            s.shadow = Some(sh);
            renderer.render(ctx, &gpu, &s).unwrap().aux.unwrap()
        };
        let (compute, fragment) = (
            draw(MomentPrefilter::Compute),
            draw(MomentPrefilter::Fragment),
        );
        let (mut worst, mut sum, mut n) = (0f32, 0f64, 0);
        for i in (0..compute.surface.len()).filter(|&i| compute.covered(i)) {
            let d = (compute.surface[i][3] - fragment.surface[i][3]).abs();
            worst = worst.max(d);
            sum += d as f64;
            n += 1;
        }
        let mean = sum / n.max(1) as f64;
        println!("{name} at {budget}², {precision:?}: visibility differs by {worst:.2e} at most, {mean:.2e} on average");
        assert!(n > 0);
        assert!(worst <= 0.06, "{name} at {budget}²: {worst}");
        assert!(mean <= 2e-4, "{name} at {budget}²: mean {mean}");
    }
}

/// Anisotropic moment sampling renders (a valid sampler) and stays close to
/// trilinear sampling.
#[test]
fn anisotropic_vsm_sampling_renders_close_to_trilinear() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let (scene, mut renderer, gpu) = uploaded(ctx, BuiltinScene::City, true);
    let mut draw = |anisotropy: u16| {
        let mut s = RenderSettings::new(256, 256, SurfaceTechnique::FLAT, scene.camera.unwrap());
        s.lights = scene.lights.clone();
        let mut sh = ShadowSettings::new(technique("vsm"));
        sh.resolution = 1024;
        sh.vsm_anisotropy = anisotropy;
        s.shadow = Some(sh);
        renderer.render(ctx, &gpu, &s).unwrap().color
    };
    let (trilinear, anisotropic) = (draw(1), draw(16));
    let f = texmap::reference::flip(&trilinear, &anisotropic)
        .unwrap()
        .mean;
    println!("FLIP(trilinear, anisotropic 16) = {f:.4}");
    assert!(f < 0.05, "anisotropic sampling differs by mean FLIP {f}");
}

/// pcss hardens toward contact: on `poles` under its 1.5° sun its
/// penumbra width follows post height (correlation at least 0.9) and its
/// penumbra error is at most
/// half pcf 5×5's, against the area-light reference.
#[test]
fn pcss_penumbrae_widen_with_occluder_height_on_poles() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = BuiltinScene::Poles.build(&BuiltinParams::default());
    let settings = ShadowEval {
        width: 640,
        height: 360,
        techniques: vec![technique("pcf"), technique("pcss")],
        repeats: 0,
        soft_samples: Some(64),
        ..Default::default()
    };
    let sun = texmap::reference::area_light::sized_for_soft(scene.lights[0]).unwrap();
    let rows = evaluate(ctx, &scene, scene.camera.unwrap(), sun, &settings, |_| {}).unwrap();
    let (pcf, pcss) = (&rows[0], &rows[1]);
    let corr = |r: &texmap::eval::shadow::ShadowRow| r.penumbra_width_corr.unwrap_or(f64::NAN);
    let mae = |r: &texmap::eval::shadow::ShadowRow| r.penumbra_mae.unwrap_or(f64::NAN);
    println!(
        "pcf: width corr {:.3}, penumbra MAE {:.4}; pcss: {:.3}, {:.4}",
        corr(pcf),
        mae(pcf),
        corr(pcss),
        mae(pcss)
    );
    assert!(
        corr(pcss) >= 0.9,
        "pcss width correlation {:.3}",
        corr(pcss)
    );
    assert!(
        mae(pcss) <= 0.5 * mae(pcf),
        "pcss penumbra MAE {:.4}, pcf {:.4}",
        mae(pcss),
        mae(pcf)
    );
    // The map's texels here are 2.5 times as long one way as the other;
    // disks sized in the longer side's texels were 0.4 times too narrow
    // along the shorter one and read 0.25 of pcf's error (now 0.17).
    assert!(
        mae(pcss) <= 0.2 * mae(pcf),
        "pcss penumbra MAE {:.4} over a fifth of pcf's {:.4}: are its disks circles in the world?",
        mae(pcss),
        mae(pcf)
    );
}
