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
    texmap::surface::validate_shader(texmap::surface::ShaderVariant {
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
