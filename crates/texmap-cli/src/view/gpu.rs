//! The window's GPU side: the window, instance, device, surface, egui's
//! renderer and the scene's renderers opened together (`Gpu`), the surface
//! resized, made again and acquired, and the halves' images.

use super::compose::Composer;
use super::panel_cache::PanelCache;
use super::{NoDisplay, Start};
use anyhow::{anyhow, Result};
use std::sync::Arc;
use texmap::gpu::GpuContext;
use texmap::render::{GpuScene, Renderer};
use texmap::scene::Scene;
use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

/// The format the scene's halves are drawn in where the surface has no sRGB
/// view (then always composited).
const SCENE_FORMAT: wgpu::TextureFormat = texmap::render::COLOR_FORMAT;

/// The reason in a winit error message, for [`NoDisplay`].
pub fn first_line(s: &str) -> String {
    // winit's messages carry a source path before the reason.
    let s = s.rsplit(": ").next().unwrap_or(s);
    s.lines().next().unwrap_or(s).trim().to_string()
}

/// The GPU side of the window.
pub struct Gpu {
    pub window: Arc<Window>,
    pub instance: wgpu::Instance,
    pub surface: wgpu::Surface<'static>,
    pub config: wgpu::SurfaceConfiguration,
    pub ctx: GpuContext,
    pub egui: egui::Context,
    pub egui_state: egui_winit::State,
    pub egui_renderer: egui_wgpu::Renderer,
    /// The side panel's image, where the surface takes copies.
    pub panel_cache: Option<PanelCache>,
    pub composer: Composer,
    /// The format the scene is drawn in: the sRGB view of the surface's
    /// format where the surface offers one, so that a single view is drawn
    /// straight into the surface without a composite.
    pub scene_format: wgpu::TextureFormat,
    pub direct: bool,
    pub renderers: [Renderer; 2],
    pub scene: GpuScene,
    /// The halves' images at the window's size.
    pub images: Option<((u32, u32), [wgpu::Texture; 2])>,
}

impl Gpu {
    pub fn new(event_loop: &ActiveEventLoop, start: &Start) -> Result<Gpu> {
        let attrs = Window::default_attributes()
            .with_title("texmap view")
            .with_inner_size(winit::dpi::PhysicalSize::new(start.size.0, start.size.1));
        let window = Arc::new(
            event_loop
                .create_window(attrs)
                .map_err(|e| NoDisplay(first_line(&e.to_string())))?,
        );
        Self::open(event_loop, window, start.backend, &start.scene)
    }

    /// The instance, device, surface and renderers for `window`, with
    /// `scene` uploaded.
    pub fn open(
        event_loop: &ActiveEventLoop,
        window: Arc<Window>,
        backend: texmap::gpu::BackendChoice,
        scene: &Scene,
    ) -> Result<Gpu> {
        let mut desc = wgpu::InstanceDescriptor::new_with_display_handle(Box::new(
            event_loop.owned_display_handle(),
        ));
        desc.backends = match backend {
            texmap::gpu::BackendChoice::Vulkan => wgpu::Backends::VULKAN,
            texmap::gpu::BackendChoice::Gl => wgpu::Backends::GL,
            texmap::gpu::BackendChoice::Auto => {
                wgpu::Backends::from_env().unwrap_or(wgpu::Backends::VULKAN | wgpu::Backends::GL)
            }
        };
        desc.flags = wgpu::InstanceFlags::VALIDATION.with_env();
        let instance = wgpu::Instance::new(desc);
        let surface = instance.create_surface(window.clone())?;
        let ctx = GpuContext::for_surface(&instance, &surface)?;
        log::info!("adapter: {}", ctx.summary);
        let size = window.inner_size();
        let caps = surface.get_capabilities(&ctx.adapter);
        let format = egui_wgpu::preferred_framebuffer_format(&caps.formats)
            .map_err(|e| anyhow!("surface: {e}"))?;
        let mut config = surface
            .get_default_config(&ctx.adapter, size.width.max(1), size.height.max(1))
            .ok_or_else(|| anyhow!("surface: the adapter cannot present to this window"))?;
        config.format = format;
        config.usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let copies = caps.usages.contains(wgpu::TextureUsages::COPY_DST);
        if copies {
            config.usage |= wgpu::TextureUsages::COPY_DST;
        }
        let srgb = format.add_srgb_suffix();
        let direct = srgb != format && ctx.adapter.get_info().backend != wgpu::Backend::Gl;
        if direct {
            config.view_formats = vec![srgb];
        }
        let scene_format = if direct { srgb } else { SCENE_FORMAT };
        config.present_mode = wgpu::PresentMode::AutoNoVsync;
        surface.configure(&ctx.device, &config);
        let egui = egui::Context::default();
        let egui_state = egui_winit::State::new(
            egui.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            window.theme(),
            Some(ctx.max_texture_dim() as usize),
        );
        let egui_renderer =
            egui_wgpu::Renderer::new(&ctx.device, format, egui_wgpu::RendererOptions::default());
        let panel_cache = copies.then(|| PanelCache::new(&ctx.device, format));
        let composer = Composer::new(&ctx, format);
        let renderers = [Renderer::new(&ctx), Renderer::new(&ctx)];
        let scene = GpuScene::upload(&ctx, &renderers[0], scene)?;
        Ok(Gpu {
            window,
            instance,
            surface,
            config,
            ctx,
            egui,
            egui_state,
            egui_renderer,
            panel_cache,
            composer,
            scene_format,
            direct,
            renderers,
            scene,
            images: None,
        })
    }

    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    pub fn resize(&mut self, w: u32, h: u32) {
        if w == 0 || h == 0 {
            return;
        }
        self.config.width = w;
        self.config.height = h;
        self.surface.configure(&self.ctx.device, &self.config);
    }

    /// A lost surface is made again from the window.
    fn recreate_surface(&mut self) -> Result<()> {
        self.surface = self.instance.create_surface(self.window.clone())?;
        self.surface.configure(&self.ctx.device, &self.config);
        Ok(())
    }

    /// The surface's texture for this frame; `None` skips the frame: an
    /// outdated surface is resized to the window, a lost one made again,
    /// and a timed-out or occluded one waited for.
    pub fn acquire(&mut self) -> Result<Option<wgpu::SurfaceTexture>> {
        match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => Ok(Some(t)),
            wgpu::CurrentSurfaceTexture::Outdated => {
                let s = self.window.inner_size();
                self.resize(s.width, s.height);
                Ok(None)
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                self.recreate_surface()?;
                Ok(None)
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                Ok(None)
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                Err(anyhow!("surface: validation error acquiring the frame"))
            }
        }
    }

    pub fn images(&mut self) -> [wgpu::TextureView; 2] {
        let size = self.size();
        if self.images.as_ref().map(|i| i.0) != Some(size) {
            let make = |label| {
                self.ctx.device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size.0,
                        height: size.1,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: self.scene_format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                        | wgpu::TextureUsages::TEXTURE_BINDING,
                    view_formats: &[],
                })
            };
            self.images = Some((
                size,
                [make("viewer left image"), make("viewer right image")],
            ));
        }
        let imgs = &self.images.as_ref().expect("just made").1;
        [0, 1].map(|i| imgs[i].create_view(&Default::default()))
    }
}
