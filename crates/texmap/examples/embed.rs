//! texmap inside your own wgpu program: open the device yourself, hand it
//! to texmap, and draw a scene file with a surface technique (and shadows)
//! into a texture you own, in your own command encoder.
//!
//! ```text
//! cargo run --release -p texmap --example embed -- [SCENE.toml] [OUT.png]
//! ```
//!
//! Defaults: `examples/scenes/parallax-demo.toml`, `embed.png`.

use texmap::gpu::GpuContext;
use texmap::render::{GpuScene, RenderSettings, Renderer};
use texmap::shadow::{ShadowSettings, ShadowTechnique};
use texmap::surface::SurfaceTechnique;

const SIZE: (u32, u32) = (960, 540);
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let default_scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/scenes/parallax-demo.toml"
    );
    let scene_path = args.next().unwrap_or_else(|| default_scene.into());
    let out = args.next().unwrap_or_else(|| "embed.png".into());

    // 1. Your device: texmap adopts it and reads its features.
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
    let adapter = pollster::block_on(instance.request_adapter(&Default::default()))?;
    let (device, queue) = pollster::block_on(adapter.request_device(&Default::default()))?;
    let ctx = GpuContext::adopt(adapter, device, queue);

    // 2. The scene with the maps its technique needs baked (cone maps here;
    // cached between runs), uploaded once, and one frame's settings.
    let technique = SurfaceTechnique::CONE;
    let mut scene = texmap::scene::scene_file::load(std::path::Path::new(&scene_path))?;
    let cache = texmap::surface::at_load::cache_dir();
    let progress = |baker: &str, done: u64, total: u64| {
        if done == total {
            eprintln!("baked {baker} maps");
        }
    };
    texmap::surface::at_load::bake_missing(&mut scene, technique, cache.as_deref(), &progress)?;
    let mut renderer = Renderer::new(&ctx);
    let gpu = GpuScene::upload(&ctx, &renderer, &scene)?;
    let (w, h) = SIZE;
    let camera = scene
        .camera
        .unwrap_or_else(|| scene.framing_camera(w as f32 / h as f32));
    let mut settings = RenderSettings::new(w, h, technique, camera);
    settings.lights = scene.lights.clone();
    settings.ambient = scene.ambient;
    if scene.shadow_light {
        let pcf = ShadowTechnique::parse("pcf")?.expect("pcf is a shadow technique");
        settings.shadow = Some(ShadowSettings::new(pcf));
    }

    // 3. Your target: any colour format, here an sRGB texture to save.
    let target = ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("embed target"),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = target.create_view(&Default::default());

    // 4. Prepare once per format and settings; encode into your encoder;
    // submit when you like.
    renderer.prepare(&ctx, &gpu, &settings, FORMAT)?;
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    renderer.encode(&ctx, &mut encoder, &gpu, &settings, &view, FORMAT)?;
    ctx.queue.submit([encoder.finish()]);
    ctx.check()?;

    // 5. Read it back (only to save it here).
    let bytes = texmap::gpu::readback::read_texture(&ctx, &target, 4)?;
    let image = image::RgbaImage::from_raw(w, h, bytes).ok_or("short readback")?;
    image.save(&out)?;
    eprintln!(
        "wrote {out} ({w}×{h}, cone with pcf shadows, on {})",
        ctx.summary.name
    );
    Ok(())
}
