//! GPU tests of the forward renderer: golden images of every technique on
//! the built-in scenes, cross-backend agreement and validation capture.

mod common;

use texmap::gpu::{BackendChoice, GpuContext};
use texmap::reference::golden;
use texmap::render::{GpuScene, RenderSettings, Renderer};
use texmap::scene::{BuiltinParams, BuiltinScene, Scene};
use texmap::shadow::MomentPrecision;
use texmap::surface::SurfaceTechnique;

/// Mean FLIP a golden render may differ by (see the constant's docs).
const GOLDEN_FLIP: f32 = golden::TOLERANCE;
const SIZE: u32 = 256;

fn small_params() -> BuiltinParams {
    BuiltinParams {
        texture_size: 256,
        ..BuiltinParams::default()
    }
}

fn render(ctx: &GpuContext, scene: &Scene, technique: SurfaceTechnique) -> image::RgbaImage {
    render_from(
        ctx,
        scene,
        technique,
        scene.camera.expect("built-in scenes have cameras"),
    )
}

fn render_from(
    ctx: &GpuContext,
    scene: &Scene,
    technique: SurfaceTechnique,
    camera: texmap::scene::Camera,
) -> image::RgbaImage {
    let mut renderer = Renderer::new(ctx);
    let mut scene = scene.clone();
    texmap::surface::at_load::bake_missing(&mut scene, technique, None, &|_, _, _| {}).unwrap();
    let gpu = GpuScene::upload(ctx, &renderer, &scene).expect("upload");
    let mut s = RenderSettings::new(SIZE, SIZE, technique, camera);
    s.lights = scene.lights.clone();
    s.ambient = scene.ambient;
    s.msaa = 4;
    let out = renderer.render(ctx, &gpu, &s).expect("render");
    out.color
}

fn golden_scene(kind: BuiltinScene) {
    golden_scene_from(kind, None, "");
}

/// Every technique on `kind`, from the scene's camera or from `camera`
/// (whose goldens carry `suffix`).
fn golden_scene_from(kind: BuiltinScene, camera: Option<texmap::scene::Camera>, suffix: &str) {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = kind.build(&small_params());
    let camera = camera.unwrap_or_else(|| scene.camera.unwrap());
    let mut failures = Vec::new();
    for &t in SurfaceTechnique::ALL {
        let img = render_from(ctx, &scene, t, camera);
        let name = format!("{}{suffix}-{}", kind.name(), t.name());
        match golden::check(&golden::default_dir(), &name, &img, GOLDEN_FLIP) {
            Ok(p) => println!(
                "{name}: mean FLIP {:.4}{}",
                p.mean_flip,
                if p.updated { " (updated)" } else { "" }
            ),
            Err(e) => failures.push(e),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn golden_wall() {
    golden_scene(BuiltinScene::Wall);
}

#[test]
fn golden_shapes() {
    golden_scene(BuiltinScene::Shapes);
}

/// The second angle: a grazing view (about 70° from the normal).
#[test]
fn golden_shapes_grazing() {
    let camera = texmap::scene::Camera::look_at(
        glam::Vec3::new(0.0, -2.2, 0.8),
        glam::Vec3::new(0.0, 0.1, -0.1),
    );
    golden_scene_from(BuiltinScene::Shapes, Some(camera), "-grazing");
}

/// The wall at a grazing angle from the side.
#[test]
fn golden_wall_grazing() {
    let camera = texmap::scene::Camera::look_at(
        glam::Vec3::new(-2.3, 0.2, 0.9),
        glam::Vec3::new(0.2, 0.0, 0.0),
    );
    golden_scene_from(BuiltinScene::Wall, Some(camera), "-grazing");
}

#[test]
fn golden_shapes_geometry() {
    golden_scene(BuiltinScene::ShapesGeometry);
}

#[test]
fn golden_city() {
    golden_scene(BuiltinScene::City);
}

#[test]
fn golden_sphere() {
    golden_scene(BuiltinScene::Sphere);
}

#[test]
fn golden_torus() {
    golden_scene(BuiltinScene::Torus);
}

/// Techniques must differ from each other where there is detail to show:
/// a technique that silently fell back to `flat` would pass its golden test
/// only if the golden had been made that way, so check it directly too.
/// The depth prepass shades only what a single pass shows in the end: the
/// same colour (with and without MSAA) and the same evaluation targets, on
/// scenes with many hidden surfaces (`city`, with its shadows) and dense
/// geometry (`shapes-geometry`, double-sided posts on `poles`), for
/// techniques it applies to and one it leaves alone (`pom` displaces).
#[test]
fn a_depth_prepass_draws_the_same_image() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let shadow = texmap::shadow::ShadowTechnique::parse("pcf").unwrap();
    for kind in [
        BuiltinScene::City,
        BuiltinScene::ShapesGeometry,
        BuiltinScene::Poles,
    ] {
        let mut scene = kind.build(&small_params());
        texmap::surface::at_load::bake_missing(
            &mut scene,
            SurfaceTechnique::POM,
            None,
            &|_, _, _| {},
        )
        .unwrap();
        let mut renderer = Renderer::new(ctx);
        let gpu = GpuScene::upload(ctx, &renderer, &scene).expect("upload");
        for t in [
            SurfaceTechnique::NORMAL,
            SurfaceTechnique::FLAT,
            SurfaceTechnique::POM,
        ] {
            for (msaa, aux) in [(4, false), (1, true)] {
                let mut draw = |prepass: bool| {
                    let mut s = RenderSettings::new(160, 96, t, scene.camera.unwrap());
                    s.lights = scene.lights.clone();
                    s.ambient = scene.ambient;
                    s.msaa = msaa;
                    s.aux = aux;
                    s.shadow = shadow.map(texmap::shadow::ShadowSettings::new);
                    s.depth_prepass = prepass;
                    renderer.render(ctx, &gpu, &s).expect("render")
                };
                let (one, two) = (draw(false), draw(true));
                let what = format!("{} {} msaa {msaa} aux {aux}", kind.name(), t.name());
                assert!(one.color == two.color, "{what}: the colours differ");
                if let (Some(a), Some(b)) = (&one.aux, &two.aux) {
                    assert!(a.surface == b.surface, "{what}: the surface targets differ");
                    assert!(a.normals == b.normals, "{what}: the normals differ");
                }
            }
        }
    }
}

#[test]
fn bump_and_normal_add_detail_and_agree_with_each_other() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = BuiltinScene::Wall.build(&small_params());
    let flat = render(ctx, &scene, SurfaceTechnique::FLAT);
    let bump = render(ctx, &scene, SurfaceTechnique::BUMP);
    let normal = render(ctx, &scene, SurfaceTechnique::NORMAL);
    let flip = |a, b| texmap::reference::flip(a, b).unwrap().mean;
    let (bf, nf, bn) = (
        flip(&bump, &flat),
        flip(&normal, &flat),
        flip(&bump, &normal),
    );
    println!("FLIP bump/flat {bf:.4}, normal/flat {nf:.4}, bump/normal {bn:.4}");
    assert!(bf > 0.05, "bump looks like flat ({bf})");
    assert!(nf > 0.05, "normal looks like flat ({nf})");
    assert!(
        bn < bf * 0.5,
        "bump and normal disagree ({bn}) as much as bump and flat ({bf})"
    );
}

/// The same render on Vulkan and on GL agrees within the golden threshold.
#[test]
fn vulkan_and_gl_agree() {
    let Some((_ctx, _guard)) = common::gpu() else {
        return;
    };
    let open = |b| match GpuContext::new(b) {
        Ok(c) => Some(c),
        Err(texmap::Error::NoAdapter(why)) => {
            texmap::gpu::require::no_adapter(&format!("vulkan_and_gl_agree on {b:?}"), &why);
            None
        }
        Err(e) => panic!("opening {b:?} failed: {e}"),
    };
    let (Some(vk), Some(gl)) = (open(BackendChoice::Vulkan), open(BackendChoice::Gl)) else {
        return;
    };
    println!("vulkan: {}; gl: {}", vk.summary, gl.summary);
    assert_eq!(vk.summary.backend, "vulkan");
    assert_eq!(gl.summary.backend, "gl");
    let scene = BuiltinScene::Wall.build(&small_params());
    for &t in SurfaceTechnique::ALL {
        let a = render(&vk, &scene, t);
        let b = render(&gl, &scene, t);
        let f = texmap::reference::flip(&a, &b).unwrap().mean;
        println!("{t}: FLIP(vulkan, gl) = {f:.4}");
        assert!(
            f <= GOLDEN_FLIP,
            "{t}: Vulkan and GL differ by mean FLIP {f}"
        );
    }
    // Shadows too.
    let city = BuiltinScene::City.build(&small_params());
    // Point lights (six cube faces) and six splits give layer counts that
    // wgpu's GL backend would take for cube maps.
    let [(_, point), _] = texmap::scene::builtin::city_punctual_lights();
    for (name, splits, light) in [
        ("basic", None, None),
        ("pcf", None, None),
        ("pssm+pcf", None, None),
        ("vsm", None, None),
        ("evsm", None, None),
        ("pssm+vsm", None, None),
        ("lispsm", None, None),
        ("pssm", Some(6), None),
        ("pcf", None, Some(point)),
        ("vsm", None, Some(point)),
    ] {
        let shadow = texmap::shadow::ShadowTechnique::parse(name)
            .unwrap()
            .map(|mut t| {
                if let (Some(n), Some(s)) = (splits, t.splits.as_mut()) {
                    s.0 = n;
                }
                texmap::shadow::ShadowSettings {
                    // GL has no filterable 32-bit floats: compare like with like.
                    moment_precision: MomentPrecision::F16,
                    ..texmap::shadow::ShadowSettings::new(t)
                }
            });
        let name = format!(
            "{name}{}{}",
            splits.map(|n| format!(" ({n} splits)")).unwrap_or_default(),
            if light.is_some() {
                " (point light)"
            } else {
                ""
            }
        );
        let draw = |ctx: &GpuContext| {
            let mut renderer = Renderer::new(ctx);
            let gpu = GpuScene::upload(ctx, &renderer, &city).unwrap();
            let mut s =
                RenderSettings::new(SIZE, SIZE, SurfaceTechnique::FLAT, city.camera.unwrap());
            s.lights = match light {
                Some(l) => vec![l],
                None => city.lights.clone(),
            };
            s.shadow = shadow;
            renderer.render(ctx, &gpu, &s).unwrap().color
        };
        let f = texmap::reference::flip(&draw(&vk), &draw(&gl))
            .unwrap()
            .mean;
        println!("shadow {name}: FLIP(vulkan, gl) = {f:.4}");
        assert!(
            f <= GOLDEN_FLIP,
            "shadow {name}: Vulkan and GL differ by mean FLIP {f}"
        );
    }
    gl.check().unwrap();
}

/// GPU validation errors are failures, not log lines.
#[test]
fn validation_errors_are_caught() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    // MAP_READ with MAP_WRITE is invalid.
    let _bad = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("deliberately invalid"),
        size: 16,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::MAP_WRITE,
        mapped_at_creation: false,
    });
    let err = ctx
        .check()
        .expect_err("invalid buffer usage must be reported");
    assert!(matches!(err, texmap::Error::Gpu(_)), "{err}");
    ctx.check().expect("errors are reported once");
}

/// Bad render settings give typed errors before any GPU work.
#[test]
fn bad_settings_are_refused() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = BuiltinScene::Wall.build(&small_params());
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
    let camera = scene.camera.unwrap();
    let too_big = ctx.max_texture_dim() + 1;
    for (w, h) in [(0, 16), (16, 0), (too_big, 16)] {
        let s = RenderSettings::new(w, h, SurfaceTechnique::FLAT, camera);
        assert!(renderer.render(ctx, &gpu, &s).is_err(), "{w}x{h} accepted");
    }
    let mut s = RenderSettings::new(16, 16, SurfaceTechnique::FLAT, camera);
    s.height_scale = Some(-1.0);
    assert!(
        renderer.render(ctx, &gpu, &s).is_err(),
        "negative scale accepted"
    );
    let mut s = RenderSettings::new(16, 16, SurfaceTechnique::FLAT, camera);
    s.camera.far = s.camera.near;
    assert!(
        renderer.render(ctx, &gpu, &s).is_err(),
        "near >= far accepted"
    );
    ctx.check().unwrap();
}

/// Each debug view draws the quantity it names: none of them is the shaded
/// image, the technique views read what a technique without that feature
/// must show (flat: no UV offset, no height reads; normal: no
/// self-shadow), and the shadow-map views need a shadow map.
#[test]
fn debug_views_draw_what_they_name() {
    use texmap::render::DebugView;
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let mut scene = BuiltinScene::Shapes.build(&small_params());
    texmap::surface::at_load::bake_missing(&mut scene, SurfaceTechnique::POM, None, &|_, _, _| {})
        .unwrap();
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, &scene).expect("upload");
    let shadow = texmap::shadow::ShadowTechnique::parse("pssm")
        .unwrap()
        .unwrap();
    let mut draw = |t: SurfaceTechnique, view: DebugView, shadowed: bool| {
        let mut s = RenderSettings::new(128, 128, t, scene.camera.unwrap());
        s.lights = scene.lights.clone();
        s.ambient = scene.ambient;
        s.debug_view = view;
        s.clear = [1.0, 0.0, 1.0, 1.0];
        s.shadow = shadowed.then(|| texmap::shadow::ShadowSettings::new(shadow));
        renderer.render(ctx, &gpu, &s).expect("render").color
    };
    let covered = |p: &image::Rgba<u8>| p.0 != [255, 0, 255, 255];
    let colours = |img: &image::RgbaImage| -> Vec<[u8; 3]> {
        let mut v: Vec<[u8; 3]> = img
            .pixels()
            .filter(|p| covered(p))
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        v.sort();
        v.dedup();
        v
    };
    let diff = |a: &image::RgbaImage, b: &image::RgbaImage| -> f64 {
        a.pixels()
            .zip(b.pixels())
            .map(|(p, q)| (0..3).map(|c| p[c].abs_diff(q[c]) as f64).sum::<f64>())
            .sum::<f64>()
            / (a.width() * a.height() * 3) as f64
    };
    let shaded = draw(SurfaceTechnique::POM, DebugView::Off, true);
    for v in DebugView::ALL.into_iter().skip(1) {
        let img = draw(SurfaceTechnique::POM, v, true);
        assert!(diff(&img, &shaded) > 1.0, "{v} draws the shaded image");
    }
    // Techniques without the feature: one colour over every covered pixel.
    let flat_reads = colours(&draw(SurfaceTechnique::FLAT, DebugView::HeightReads, false));
    assert_eq!(flat_reads, vec![[0, 0, 255]], "flat reads no heights");
    let flat_offset = colours(&draw(SurfaceTechnique::FLAT, DebugView::UvOffset, false));
    assert_eq!(flat_offset.len(), 1, "flat offsets no UV: {flat_offset:?}");
    let lit = colours(&draw(
        SurfaceTechnique::NORMAL,
        DebugView::SelfShadow,
        false,
    ));
    assert_eq!(
        lit,
        vec![[255, 255, 255]],
        "normal mapping casts no self-shadow"
    );
    assert!(colours(&draw(SurfaceTechnique::POM, DebugView::HeightReads, false)).len() > 4);
    // The shadow-map views without a map: the grid draws nothing, the
    // aliasing view one grey.
    let plain = draw(SurfaceTechnique::POM, DebugView::Off, false);
    let grid = draw(SurfaceTechnique::POM, DebugView::TexelGrid, false);
    assert!(
        diff(&grid, &plain) < 0.01,
        "a texel grid without a shadow map"
    );
    let alias = colours(&draw(SurfaceTechnique::POM, DebugView::Aliasing, false));
    assert_eq!(alias.len(), 1, "aliasing without a shadow map: {alias:?}");
    // Three splits: three tints.
    let splits = draw(SurfaceTechnique::FLAT, DebugView::Splits, true);
    let tints = |p: &image::Rgba<u8>| (p[0] > p[2], p[1] > p[2], p[2] > p[0]);
    let mut seen: Vec<_> = splits.pixels().filter(|p| covered(p)).map(tints).collect();
    seen.sort();
    seen.dedup();
    assert!(seen.len() >= 2, "split colours: {seen:?}");
}

/// A copy of the crate's WGSL sources (`src/**/*.wgsl`) in a fresh
/// directory, for shader hot reload.
fn copy_of_the_shader_sources(name: &str) -> std::path::PathBuf {
    fn copy_wgsl(from: &std::path::Path, to: &std::path::Path) {
        for entry in std::fs::read_dir(from).unwrap().flatten() {
            let path = entry.path();
            if path.is_dir() {
                copy_wgsl(&path, &to.join(entry.file_name()));
            } else if path.extension().is_some_and(|e| e == "wgsl") {
                std::fs::create_dir_all(to).unwrap();
                std::fs::copy(&path, to.join(entry.file_name())).unwrap();
            }
        }
    }
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let dir = std::env::temp_dir().join(format!("texmap-reload-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    copy_wgsl(&src, &dir);
    dir
}

/// Shader hot reload reaches the shadow passes: a broken depth, blur or
/// compute prefilter shader is refused, naming its file, and the last good ones keep
/// drawing; a depth shader that puts every caster at the far plane takes
/// the shadows away.
#[test]
fn shadow_shaders_reload_from_a_directory_and_survive_errors() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let dir = copy_of_the_shader_sources("shadow");
    let scene = BuiltinScene::Shapes.build(&small_params());
    let mut renderer = Renderer::new(ctx);
    renderer.set_shader_dir(Some(dir.clone()));
    let gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
    let with = |name: &str| {
        let t = texmap::shadow::ShadowTechnique::parse(name)
            .unwrap()
            .unwrap();
        let mut s =
            RenderSettings::new(SIZE, SIZE, SurfaceTechnique::NORMAL, scene.camera.unwrap());
        s.lights = scene.lights.clone();
        s.ambient = scene.ambient;
        s.shadow = Some(texmap::shadow::ShadowSettings::new(t));
        s
    };
    let (pcf, vsm) = (with("pcf"), with("vsm"));
    let mut draw = |s: &RenderSettings| renderer.render(ctx, &gpu, s).unwrap().color;
    let (first_pcf, first_vsm) = (draw(&pcf), draw(&vsm));

    let depth = dir.join("shadow/depth.wgsl");
    let good_depth = std::fs::read_to_string(&depth).unwrap();
    for (file, broken) in [
        ("shadow/depth.wgsl", "fn vs_depth( {"),
        ("shadow/blur.wgsl", "fn fs_blur() -> f32 { return }"),
        ("shadow/prefilter.wgsl", "fn cs_prefilter( {"),
    ] {
        let path = dir.join(file);
        let good = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, broken).unwrap();
        let err = renderer.reload_shaders(ctx).expect_err("a compile error");
        assert!(err.to_string().contains(file), "{file}: {err}");
        std::fs::write(&path, good).unwrap();
    }
    let mut draw = |s: &RenderSettings| renderer.render(ctx, &gpu, s).unwrap().color;
    assert_eq!(draw(&pcf), first_pcf, "the last good shaders keep drawing");
    assert_eq!(draw(&vsm), first_vsm, "the last good shaders keep drawing");

    let far = good_depth.replace(
        "return light.world_to_clip * vec4(caster_position(object, v, light.caster), 1.0);",
        "let c = light.world_to_clip * vec4(caster_position(object, v, light.caster), 1.0);\n    return vec4(c.xy, 0.999 * c.w, c.w);",
    );
    assert_ne!(far, good_depth, "the edit applies");
    std::fs::write(&depth, far).unwrap();
    assert!(renderer.reload_shaders(ctx).unwrap() >= 12);
    let lit = renderer.render(ctx, &gpu, &pcf).unwrap().color;
    let mut unshadowed = pcf.clone();
    unshadowed.shadow = None;
    let unshadowed = renderer.render(ctx, &gpu, &unshadowed).unwrap().color;
    let diff = |a: &image::RgbaImage, b: &image::RgbaImage| -> u64 {
        a.pixels()
            .zip(b.pixels())
            .map(|(p, q)| (0..3).map(|c| p[c].abs_diff(q[c]) as u64).sum::<u64>())
            .sum()
    };
    let (before, after) = (diff(&first_pcf, &unshadowed), diff(&lit, &unshadowed));
    assert!(
        after * 10 < before,
        "casters at the far plane cast no shadows: {after} from the unshadowed image, {before} before"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Shader hot reload: shaders read from a copy of the source tree draw as
/// the built-in ones; a compile error is reported and the last good
/// shaders keep drawing; a good edit takes effect.
#[test]
fn shaders_reload_from_a_directory_and_survive_errors() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let dir = copy_of_the_shader_sources("forward");
    let scene = BuiltinScene::Wall.build(&small_params());
    let built_in = render(ctx, &scene, SurfaceTechnique::FLAT);
    let mut renderer = Renderer::new(ctx);
    renderer.set_shader_dir(Some(dir.clone()));
    let gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
    let mut s = RenderSettings::new(SIZE, SIZE, SurfaceTechnique::FLAT, scene.camera.unwrap());
    s.lights = scene.lights.clone();
    s.ambient = scene.ambient;
    s.msaa = 4;
    let draw = |r: &mut Renderer| r.render(ctx, &gpu, &s).unwrap().color;
    let first = draw(&mut renderer);
    assert_eq!(
        first, built_in,
        "the copied sources draw as the built-in ones"
    );

    let flat = dir.join("surface/flat.wgsl");
    std::fs::write(
        &flat,
        "fn surface_flat(s: SurfaceInput) -> SurfaceOutput { return }",
    )
    .unwrap();
    let err = renderer.reload_shaders(ctx).expect_err("a compile error");
    assert!(err.to_string().contains("shader"), "{err}");
    assert_eq!(
        draw(&mut renderer),
        first,
        "the last good shader keeps drawing"
    );

    std::fs::write(
        &flat,
        "#import texmap::surface_api::{SurfaceInput, SurfaceOutput, surface_unchanged}\nfn surface_flat(s: SurfaceInput) -> SurfaceOutput {\n    var out = surface_unchanged(s);\n    out.self_shadow = 0.0;\n    return out;\n}\n",
    )
    .unwrap();
    assert!(renderer.reload_shaders(ctx).unwrap() >= 1);
    let edited = draw(&mut renderer);
    let mean = |img: &image::RgbaImage| img.pixels().map(|p| p[0] as f64).sum::<f64>();
    assert!(
        mean(&edited) < mean(&first) * 0.9,
        "the edit (no light) took effect"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
