//! The renderer as a library: drawing into a caller's texture, and a
//! surface technique described outside the crate.

mod common;

use std::sync::Arc;
use texmap::about::About;
use texmap::gpu::GpuContext;
use texmap::render::{GpuScene, RenderSettings, Renderer};
use texmap::scene::{BuiltinParams, BuiltinScene, RgbaImage, Scene};
use texmap::surface::{BakedMap, MapUse, Needs, SurfaceDescriptor, SurfaceTechnique};

const SIZE: u32 = 128;

fn wall() -> Scene {
    BuiltinScene::Wall.build(&BuiltinParams {
        texture_size: 128,
        ..BuiltinParams::default()
    })
}

fn settings(scene: &Scene, technique: SurfaceTechnique) -> RenderSettings {
    let mut s = RenderSettings::new(SIZE, SIZE, technique, scene.camera.unwrap());
    s.lights = scene.lights.clone();
    s.ambient = scene.ambient;
    s
}

/// A texture the test owns, as a window's swapchain image would be.
fn caller_texture(ctx: &GpuContext, format: wgpu::TextureFormat) -> wgpu::Texture {
    ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("caller's target"),
        size: wgpu::Extent3d {
            width: SIZE,
            height: SIZE,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

/// Reads an 8-bit, four-channel texture back, as the test's own code.
fn read_bgra(ctx: &GpuContext, texture: &wgpu::Texture) -> Vec<[u8; 4]> {
    let bytes = texmap::gpu::readback::read_texture(ctx, texture, 4).unwrap();
    bytes
        .chunks_exact(4)
        .map(|c| [c[2], c[1], c[0], c[3]])
        .collect()
}

fn srgb_to_linear(v: u8) -> f32 {
    let c = v as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[test]
fn renders_into_a_caller_owned_bgra8_unorm_texture() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = wall();
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
    let s = settings(&scene, SurfaceTechnique::POM);
    let format = wgpu::TextureFormat::Bgra8Unorm;
    let texture = caller_texture(ctx, format);
    let view = texture.create_view(&Default::default());
    renderer.prepare(ctx, &gpu, &s, format).unwrap();
    let mut enc = ctx.device.create_command_encoder(&Default::default());
    let frame = renderer
        .encode(ctx, &mut enc, &gpu, &s, &view, format)
        .unwrap();
    assert!(frame.shadow.is_none());
    ctx.queue.submit([enc.finish()]);
    // No wait inside the renderer: errors are collected without blocking.
    ctx.check().unwrap();
    let ours = read_bgra(ctx, &texture);
    // The same frame through the read-back wrapper (sRGB target): a linear
    // target holds the same light, before the sRGB encoding.
    let reference = renderer.render(ctx, &gpu, &s).unwrap().color;
    let mut worst = 0f32;
    let mut lit = 0;
    for (a, b) in ours.iter().zip(reference.pixels()) {
        for (&ours, &theirs) in a[..3].iter().zip(&b.0[..3]) {
            let d = (ours as f32 / 255.0 - srgb_to_linear(theirs)).abs();
            worst = worst.max(d);
        }
        lit += (a[0] as u32 + a[1] as u32 + a[2] as u32 > 30) as u32;
    }
    assert!(worst < 2.5 / 255.0, "worst linear difference {worst}");
    assert!(lit > SIZE * SIZE / 2, "only {lit} pixels lit");
}

#[test]
fn encode_without_prepare_is_refused() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = wall();
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
    let s = settings(&scene, SurfaceTechnique::FLAT);
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let texture = caller_texture(ctx, format);
    let view = texture.create_view(&Default::default());
    let mut enc = ctx.device.create_command_encoder(&Default::default());
    let err = renderer
        .encode(ctx, &mut enc, &gpu, &s, &view, format)
        .err()
        .expect("encode before prepare must fail");
    assert!(err.to_string().contains("prepare"), "{err}");
}

/// The baked map the test technique reads.
static SHADE: BakedMap = BakedMap {
    name: "shade",
    doc: "red channel: 1 lit, 0 in shadow",
    baker: None,
};

/// A technique made here: the light reaches only where the baked `shade`
/// map is bright, and the normal map is used.
static SHADE_MAP: SurfaceDescriptor = SurfaceDescriptor {
    about: About {
        name: "shade-map",
        description: "normal mapping, lit where a baked map says",
        citation: "",
        cost: "1 normal fetch, 1 baked-map fetch",
        artifacts: "none; a test technique",
    },
    wgsl: "
#import texmap::forward_bindings::tex_sampler
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, surface_unchanged, detail_normal}
#import texmap::baked_maps::shade_tex

fn surface_shade_map(s: SurfaceInput) -> SurfaceOutput {
    var out = surface_unchanged(s);
    out.normal = detail_normal(s, s.uv);
    out.self_shadow = textureSampleLevel(shade_tex, tex_sampler, s.uv, 0.0).r;
    return out;
}
",
    entry: "surface_shade_map",
    needs: Needs {
        height_map: MapUse::Unused,
        normal_map: MapUse::Required,
        baked_maps: &[&SHADE],
        vertex_attributes: Needs::BASIC_VERTEX,
        directional_light: false,
    },
    displaces: false,
    self_shadows: true,
    params: &[],
};

#[test]
fn a_technique_described_outside_the_crate_renders() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let technique = SurfaceTechnique::custom(&SHADE_MAP);
    texmap::render::variant::validate_shader(texmap::render::variant::ShaderVariant {
        technique,
        write_depth: false,
        lookup: Default::default(),
        normal_map: false,
    })
    .unwrap();
    let mut scene = wall();
    let mut renderer = Renderer::new(ctx);
    let s = settings(&scene, technique);

    // Without the baked map: one clear error, before any drawing.
    let gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
    let err = renderer.render(ctx, &gpu, &s).err().expect("must fail");
    let msg = err.to_string();
    assert!(
        msg.contains("shade") && msg.contains("shade-map") && !msg.contains('\n'),
        "{msg}"
    );

    // With it: the left half (u < 0.5) dark, the right half lit.
    let half = RgbaImage::from_fn(64, 64, |x, _| {
        let v = if x < 32 { 0 } else { 255 };
        image::Rgba([v, v, v, 255])
    });
    for m in &mut scene.materials {
        m.baked.insert("shade".into(), Arc::new(half.clone()));
    }
    let gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
    let out = renderer.render(ctx, &gpu, &s).unwrap();
    let plain = renderer
        .render(ctx, &gpu, &settings(&scene, SurfaceTechnique::NORMAL))
        .unwrap();
    let brightness = |img: &RgbaImage| -> Vec<f32> {
        img.pixels()
            .map(|p| p.0[..3].iter().map(|&c| c as f32).sum::<f32>())
            .collect()
    };
    let (ours, normal) = (brightness(&out.color), brightness(&plain.color));
    // Lit pixels match plain normal mapping; shadowed ones are darker.
    let same = ours
        .iter()
        .zip(&normal)
        .filter(|(a, b)| (*a - *b).abs() < 6.0)
        .count();
    let darker = ours
        .iter()
        .zip(&normal)
        .filter(|(a, b)| *a + 20.0 < **b)
        .count();
    let n = ours.len();
    assert!(same > n / 5, "{same} of {n} pixels match normal mapping");
    assert!(darker > n / 5, "{darker} of {n} pixels are shadowed");
}

// ---------------------------------------------------------------------------
// A shadow filter described outside the crate.

use texmap::shadow::descriptor::{ShadowDescriptor, ShadowPart, SHADOW_RES};
use texmap::shadow::filters::{FilterDescriptor, FilterMap};
use texmap::shadow::{ShadowFilter, ShadowSettings, ShadowTechnique};

/// `basic`'s one nearest-texel comparison under another name.
static COPY: FilterDescriptor = FilterDescriptor {
    part: ShadowDescriptor {
        about: About {
            name: "copy",
            description: "basic's comparison, described by a test",
            citation: "",
            cost: "1 tap",
            artifacts: "",
        },
        part: ShadowPart::Filter,
        needs_directional_light: false,
        params: &[&SHADOW_RES],
    },
    wgsl: "#import texmap::shadow_bindings::{shadow, shadow_map, shadow_bilinear, ShadowCoord}
fn filter_copy(c: ShadowCoord, layer: u32) -> f32 {
    let centre = (floor(c.uv * shadow.resolution) + 0.5) / shadow.resolution;
    return textureSampleCompareLevel(shadow_map, shadow_bilinear, centre, layer, c.depth);
}
",
    entry: "filter_copy",
    map: FilterMap::Depth,
    normal_offset: 0.5,
    size_param: None,
    eval_sizes: &[],
    pack: |_, _| Default::default(),
    reach: |_| 0.5,
};

/// Lit where the receiver's depth in the map falls in an even band of 32,
/// whatever the map holds.
static EVEN: FilterDescriptor = FilterDescriptor {
    part: ShadowDescriptor {
        about: About {
            name: "even",
            description: "lit where the depth is even",
            citation: "",
            cost: "no tap",
            artifacts: "stripes",
        },
        part: ShadowPart::Filter,
        needs_directional_light: false,
        params: &[&SHADOW_RES],
    },
    wgsl: "#import texmap::shadow_bindings::{shadow, ShadowCoord}
fn filter_even(c: ShadowCoord, layer: u32) -> f32 {
    let band = u32(floor(c.depth * shadow.filter_params.a.x));
    return select(0.0, 1.0, band % 2u == 0u);
}
",
    entry: "filter_even",
    map: FilterMap::Depth,
    normal_offset: 0.5,
    size_param: None,
    eval_sizes: &[],
    pack: |_, _| [[32.0, 0.0, 0.0, 0.0], [0.0; 4]],
    // It reads no texel.
    reach: |_| 0.0,
};

fn city() -> Scene {
    BuiltinScene::City.build(&BuiltinParams {
        texture_size: 128,
        ..BuiltinParams::default()
    })
}

fn render_with(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    gpu: &GpuScene,
    scene: &Scene,
    filter: ShadowFilter,
) -> image::RgbaImage {
    let mut s = settings(scene, SurfaceTechnique::FLAT);
    let mut sh = ShadowSettings::new(ShadowTechnique::single(filter));
    sh.resolution = 512;
    s.shadow = Some(sh);
    renderer.render(ctx, gpu, &s).unwrap().color
}

/// A filter written in the test renders through the renderer and scores
/// through `eval shadow` as its twin in the crate does.
#[test]
fn a_filter_described_outside_the_crate_renders_and_scores() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = city();
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
    let basic = ShadowFilter::new(&texmap::shadow::filters::basic::BASIC);
    let ours = render_with(ctx, &mut renderer, &gpu, &scene, ShadowFilter::new(&COPY));
    let theirs = render_with(ctx, &mut renderer, &gpu, &scene, basic);
    assert_eq!(ours, theirs, "the copy draws as basic");
    let stripes = render_with(ctx, &mut renderer, &gpu, &scene, ShadowFilter::new(&EVEN));
    let differ = stripes
        .pixels()
        .zip(theirs.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        differ > 100,
        "the even filter draws as basic ({differ} pixels differ)"
    );

    let eval = texmap::eval::shadow::ShadowEval {
        width: 192,
        height: 108,
        budget: 512,
        techniques: vec![
            ShadowTechnique::single(basic),
            ShadowTechnique::single(ShadowFilter::new(&COPY)),
            ShadowTechnique::single(ShadowFilter::new(&EVEN)),
        ],
        repeats: 0,
        ..Default::default()
    };
    let camera = scene.camera.unwrap();
    let rows = texmap::eval::shadow::evaluate(ctx, &scene, camera, scene.lights[0], &eval, |_| {})
        .unwrap();
    let names: Vec<&str> = rows.iter().map(|r| r.technique.as_str()).collect();
    assert_eq!(names, ["basic", "copy", "even"]);
    assert_eq!(rows[0].misclassified_pct, rows[1].misclassified_pct);
    assert!(
        rows[2].misclassified_pct > rows[0].misclassified_pct + 10.0,
        "stripes score as well as basic: {} against {}",
        rows[2].misclassified_pct,
        rows[0].misclassified_pct
    );
}

// ---------------------------------------------------------------------------
// A shadow-map warp described outside the crate.

use texmap::shadow::frustum::LightFrustum;
use texmap::shadow::warps::{SunWarp, WarpDescriptor, WarpOutcome};
use texmap::shadow::ShadowWarp;

/// The sun's map as the light-space box of the focus bodies, with no edge
/// margin: an unwarped fit written by the test.
static BOX: WarpDescriptor = WarpDescriptor {
    part: ShadowDescriptor {
        about: About {
            name: "box",
            description: "the bodies' light-space box, described by a test",
            citation: "",
            cost: "as basic",
            artifacts: "",
        },
        part: ShadowPart::Warp,
        needs_directional_light: true,
        params: &[],
    },
    sun: Some(box_fit),
    punctual: None,
};

fn box_fit(w: &SunWarp<'_>) -> Option<(LightFrustum, WarpOutcome)> {
    let points: Vec<glam::Vec3> = w
        .body
        .iter()
        .map(|p| w.world_to_light.transform_point3(*p))
        .collect();
    let min = points.iter().copied().reduce(glam::Vec3::min)?;
    let max = points.iter().copied().reduce(glam::Vec3::max)?;
    // Casters up to the scene's side nearest the light; 1% of depth behind
    // the farthest receiver.
    let top = w.scene_in_light.max.z;
    let far = -min.z + 0.01 * (top - min.z);
    let light_to_clip = glam::Mat4::orthographic_rh(min.x, max.x, min.y, max.y, -top, far);
    let texel = ((max - min).truncate() / w.resolution as f32).max_element();
    let frustum = LightFrustum::new(w.world_to_light, light_to_clip, texel);
    Some((frustum, WarpOutcome::Other("box")))
}

/// A warp written in the test plans, renders and scores through the
/// library: its maps hold the shadows that basic's hold.
#[test]
fn a_warp_described_outside_the_crate_plans_renders_and_scores() {
    let scene = city();
    let camera = scene.camera.unwrap();
    let boxed = ShadowTechnique {
        warp: ShadowWarp::of(&BOX),
        ..ShadowTechnique::BASIC
    };
    assert_eq!(boxed.name(), "box");
    let mut sh = ShadowSettings::new(boxed);
    sh.resolution = 512;
    let objects: Vec<texmap::scene::Aabb> = scene.instance_bounds();
    let plan = texmap::shadow::plan::plan_maps(
        &sh,
        &camera,
        1.0,
        &scene.bounds(),
        &objects,
        &scene.lights[0],
    )
    .unwrap();
    assert_eq!(plan.warps, vec![WarpOutcome::Other("box")]);

    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, &scene).unwrap();
    let mut s = settings(&scene, SurfaceTechnique::FLAT);
    let unshadowed = renderer.render(ctx, &gpu, &s).unwrap().color;
    s.shadow = Some(sh);
    let shadowed = renderer.render(ctx, &gpu, &s).unwrap().color;
    let darker = shadowed
        .pixels()
        .zip(unshadowed.pixels())
        .filter(|(a, b)| u32::from(a.0[1]) + 8 < u32::from(b.0[1]))
        .count();
    assert!(
        darker > 500,
        "the box warp casts no shadow ({darker} pixels darker)"
    );

    let eval = texmap::eval::shadow::ShadowEval {
        width: 192,
        height: 108,
        budget: 512,
        techniques: vec![ShadowTechnique::BASIC, boxed],
        repeats: 0,
        ..Default::default()
    };
    let rows = texmap::eval::shadow::evaluate(ctx, &scene, camera, scene.lights[0], &eval, |_| {})
        .unwrap();
    assert_eq!(rows[1].technique, "box");
    assert!(
        rows[1].misclassified_pct < rows[0].misclassified_pct + 5.0,
        "box misclassifies {}%, basic {}%",
        rows[1].misclassified_pct,
        rows[0].misclassified_pct
    );
}

// ---------------------------------------------------------------------------
// Renderers keep their per-frame state to themselves.

/// Two renderers with different settings (technique, height scale, normal
/// convention, shadow filter) prepare, then encode into one encoder and one
/// submission over one uploaded scene: each image is the one it draws alone.
#[test]
fn two_renderers_encode_into_one_submission() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    let scene = wall();
    let format = texmap::render::COLOR_FORMAT;
    let with = |technique, scale, flip, shadow: &str| {
        let mut s = settings(&scene, technique);
        s.height_scale = Some(scale);
        s.flip_normal_y = flip;
        let t = ShadowTechnique::parse(shadow).unwrap().unwrap();
        let mut sh = ShadowSettings::new(t);
        sh.resolution = 256;
        s.shadow = Some(sh);
        s
    };
    let a = with(SurfaceTechnique::POM, 0.02, false, "pcf");
    let b = with(SurfaceTechnique::RELIEF, 0.09, true, "vsm");
    let solo = |s: &RenderSettings| {
        let mut r = Renderer::new(ctx);
        let gpu = GpuScene::upload(ctx, &r, &scene).unwrap();
        r.render(ctx, &gpu, s).unwrap().color.into_raw()
    };
    let (alone_a, alone_b) = (solo(&a), solo(&b));
    assert_ne!(alone_a, alone_b, "the two settings draw alike");

    let mut first = Renderer::new(ctx);
    let mut second = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &first, &scene).unwrap();
    let (ta, tb) = (caller_texture(ctx, format), caller_texture(ctx, format));
    first.prepare(ctx, &gpu, &a, format).unwrap();
    second.prepare(ctx, &gpu, &b, format).unwrap();
    let mut enc = ctx.device.create_command_encoder(&Default::default());
    let view = |t: &wgpu::Texture| t.create_view(&Default::default());
    first
        .encode(ctx, &mut enc, &gpu, &a, &view(&ta), format)
        .unwrap();
    second
        .encode(ctx, &mut enc, &gpu, &b, &view(&tb), format)
        .unwrap();
    ctx.queue.submit([enc.finish()]);
    ctx.check().unwrap();
    let read = |t: &wgpu::Texture| texmap::gpu::readback::read_texture(ctx, t, 4).unwrap();
    assert!(read(&ta) == alone_a, "the first renderer's image changed");
    assert!(read(&tb) == alone_b, "the second renderer's image changed");
}

/// A texture of `width × height` texels of `format` holding `bytes`.
fn filled_texture(
    ctx: &GpuContext,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    bytes: &[u8],
) -> wgpu::Texture {
    let size = wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    };
    let texture = ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("readback test texture"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::COPY_DST | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let bytes_per_texel = format.block_copy_size(None).unwrap();
    ctx.queue.write_texture(
        texture.as_image_copy(),
        bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(width * bytes_per_texel),
            rows_per_image: Some(height),
        },
        size,
    );
    texture
}

#[test]
fn readback_packs_padded_and_unpadded_rows_in_one_read() {
    let Some((ctx, _guard)) = common::gpu() else {
        return;
    };
    // 37 texels of 4 bytes and 19 of 16 are rows wgpu pads to 256 and 512
    // bytes; 64 of 4 bytes is a row it does not pad.
    let cases = [
        ((37, 5), wgpu::TextureFormat::Rgba8Unorm, 4),
        ((19, 3), wgpu::TextureFormat::Rgba32Uint, 16),
        ((64, 2), wgpu::TextureFormat::Rgba8Unorm, 4),
    ];
    let contents: Vec<Vec<u8>> = cases
        .iter()
        .enumerate()
        .map(|(k, ((w, h), _, b))| {
            (0..w * h * b)
                .map(|i| (i as usize * 7 + k * 31) as u8)
                .collect()
        })
        .collect();
    let textures: Vec<wgpu::Texture> = cases
        .iter()
        .zip(&contents)
        .map(|((size, format, _), bytes)| filled_texture(ctx, *size, *format, bytes))
        .collect();
    let reads: Vec<(&wgpu::Texture, u32)> = textures
        .iter()
        .zip(&cases)
        .map(|(t, (_, _, b))| (t, *b))
        .collect();
    let back =
        texmap::gpu::readback::read_textures(ctx, &reads, |i, rows| (i, rows.to_vec())).unwrap();
    for (k, (i, rows)) in back.iter().enumerate() {
        assert_eq!(*i, k, "each texture is handed over with its own index");
        assert_eq!(rows, &contents[k], "texture {k} came back changed");
    }
    let one = texmap::gpu::readback::read_texture(ctx, &textures[0], 4).unwrap();
    assert_eq!(one, contents[0]);
}
