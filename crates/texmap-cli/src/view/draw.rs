//! A frame's GPU work on [`Gpu`]: the scene's halves drawn, egui's pass
//! laid out and uploaded, the window's pass (composite, panel cache, egui)
//! recorded and submitted, the frame presented; and the bare 3D view
//! rendered for its screenshot.

use super::compose::ComposeInput;
use super::gpu::Gpu;
use super::panel_cache;
use super::state::State;
use anyhow::Result;
use std::time::Instant;
use texmap::gpu::timestamps::GpuTimer;
use texmap::render::RenderSettings;

/// egui's output for one frame: tessellated, its new textures uploaded,
/// those it frees still to free after drawing.
pub struct UiOutput {
    jobs: Vec<egui::ClippedPrimitive>,
    textures: egui::TexturesDelta,
    screen: egui_wgpu::ScreenDescriptor,
}

/// What the window's pass draws into, and with what.
pub struct WindowTargets<'a> {
    pub surface: &'a wgpu::SurfaceTexture,
    /// The halves' images to composite; `None` where the one view was
    /// drawn straight into the surface.
    pub views: Option<&'a [wgpu::TextureView; 2]>,
    /// A screenshot's offscreen copy, drawn as the surface is.
    pub capture: Option<&'a wgpu::Texture>,
    pub size: (u32, u32),
}

/// A half's GPU time by pass.
pub type PassTimes = Vec<(&'static str, f64)>;

impl Gpu {
    /// Draws half `i` with settings `s` into `target`; its GPU time by pass
    /// when `s.timing`.
    pub fn draw_half(
        &mut self,
        i: usize,
        mut s: RenderSettings,
        target: &wgpu::TextureView,
    ) -> Result<PassTimes> {
        let ctx = &self.ctx;
        if self.scene.check_needs(s.technique).is_err() {
            // Drawn with normal mapping until its bake arrives.
            s.technique = texmap::surface::SurfaceTechnique::NORMAL;
        }
        let r = &mut self.renderers[i];
        let format = self.scene_format;
        r.prepare(ctx, &self.scene, &s, format)?;
        let mut enc = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("viewer scene"),
            });
        let frame = r.encode(ctx, &mut enc, &self.scene, &s, target, format)?;
        ctx.queue.submit([enc.finish()]);
        let passes = r.pass_times(ctx, &frame)?;
        if passes.is_empty() && s.timing {
            // Timestamps only at pass boundaries: the whole frame.
            if let (Some(total), shadow) = r.frame_times(ctx, &frame)? {
                let mut v = vec![("main", total - shadow.unwrap_or(0.0))];
                if let Some(sh) = shadow {
                    v.insert(0, ("shadow", sh));
                }
                return Ok(v);
            }
        }
        Ok(passes)
    }

    /// Draws the scene's halves (`timed`: with GPU timestamps, by pass into
    /// `passes`; a half's error goes to `state`). One view, no inset, no
    /// screenshot (`capturing`): drawn straight into the surface's sRGB
    /// view, with no composite; else into the halves' own images, returned
    /// for the composite.
    pub fn draw_scene(
        &mut self,
        state: &mut State,
        passes: &mut [PassTimes; 2],
        surface: &wgpu::SurfaceTexture,
        capturing: bool,
        timed: bool,
    ) -> Option<[wgpu::TextureView; 2]> {
        let direct = self.direct && !state.compare && !state.show_shadow_maps && !capturing;
        let direct_view = direct.then(|| {
            surface.texture.create_view(&wgpu::TextureViewDescriptor {
                label: Some("viewer surface sRGB view"),
                format: Some(self.scene_format),
                ..Default::default()
            })
        });
        // The halves' own images, composited into the window, unless the
        // one view is drawn straight into it.
        let views = (!direct).then(|| self.images());
        let halves = if state.compare { 2 } else { 1 };
        for i in 0..halves {
            let view = direct_view
                .clone()
                .or_else(|| views.as_ref().map(|v| v[i].clone()));
            let Some(view) = view else {
                continue;
            };
            let s = state.settings(i, self.size(), timed && self.ctx.features.timestamp_query);
            match self.draw_half(i, s, &view) {
                Ok(p) if timed => passes[i] = p,
                Ok(_) => {}
                Err(e) => state.message = Some(format!("{}: {e}", state.configs[i].label())),
            }
        }
        views
    }

    /// egui's pass for a window of `size`: `draw` lays the UI out, its
    /// platform output (cursor, clipboard) goes to the window, its shapes
    /// are tessellated and its new textures uploaded.
    pub fn run_ui(&mut self, size: (u32, u32), draw: impl FnMut(&mut egui::Ui)) -> UiOutput {
        let raw = self.egui_state.take_egui_input(&self.window);
        let full = self.egui.run_ui(raw, draw);
        self.egui_state
            .handle_platform_output(&self.window, full.platform_output);
        let jobs = self.egui.tessellate(full.shapes, full.pixels_per_point);
        let mut textures = full.textures_delta;
        for (id, deltas) in textures.set.drain() {
            for d in &deltas {
                let (device, queue) = (&self.ctx.device, &self.ctx.queue);
                self.egui_renderer.update_texture(device, queue, id, d);
                if let Some(c) = &mut self.panel_cache {
                    c.update_texture(device, queue, id, d);
                }
            }
        }
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [size.0, size.1],
            pixels_per_point: full.pixels_per_point,
        };
        UiOutput {
            jobs,
            textures,
            screen,
        }
    }

    /// Records the window's pass and submits it: into the surface and a
    /// screenshot's copy, the halves composited (with the shadow maps'
    /// inset where `state` shows them), the panel's cached image copied and
    /// egui drawn on top; then frees egui's old textures. Returns the timer
    /// of the composite and the UI (on `timed` frames, where timestamps can
    /// be written inside encoders) and egui's CPU time since `ui_start` in
    /// ms, up to its buffers' upload.
    pub fn draw_window(
        &mut self,
        state: &mut State,
        targets: WindowTargets,
        ui: UiOutput,
        timed: bool,
        ui_start: Instant,
    ) -> (Option<GpuTimer>, f64) {
        let WindowTargets {
            surface,
            views,
            capture,
            size,
        } = targets;
        let UiOutput {
            jobs,
            mut textures,
            screen,
        } = ui;
        let target = surface.texture.create_view(&Default::default());
        let mut enc = self
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("viewer window"),
            });
        let panel = state.panel_rect.filter(|_| self.panel_cache.is_some());
        let jobs = panel_cache::split(jobs, panel, screen.pixels_per_point, size);
        let user = self.egui_renderer.update_buffers(
            &self.ctx.device,
            &self.ctx.queue,
            &mut enc,
            &jobs.direct,
            &screen,
        );
        let ui_cpu_ms = ui_start.elapsed().as_secs_f64() * 1e3;
        // Made only on timed frames: it allocates a query set and buffers.
        let mut timer = (timed && self.ctx.features.timestamp_query_inside_encoders)
            .then(|| GpuTimer::new(&self.ctx, 2));
        let inset = if state.show_shadow_maps {
            self.renderers[0].shadow_maps()
        } else {
            None
        };
        if matches!(inset, Some(texmap::shadow::pass::ShadowMaps::Depth(_)))
            && !self.composer.depth_inset
        {
            state.note = Some("GL reads depth maps only through comparisons: no depth-map inset (vsm and evsm maps show)".into());
        }
        let input = views.map(|views| ComposeInput {
            left: &views[0],
            right: state
                .compare
                .then(|| (&views[1], state.divider * size.0 as f32)),
            inset,
            size,
        });
        let capture_view = capture.map(|t| (t, t.create_view(&Default::default())));
        for (k, (texture, t)) in std::iter::once((&surface.texture, &target))
            .chain(capture_view.as_ref().map(|(t, v)| (*t, v)))
            .enumerate()
        {
            let timed = k == 0;
            if timed {
                timer.as_mut().map(|t| t.mark(&mut enc));
            }
            if let Some(input) = &input {
                self.composer.draw(&self.ctx, &mut enc, t, input);
            }
            if timed {
                timer.as_mut().map(|t| t.mark(&mut enc));
            }
            if let Some(c) = &mut self.panel_cache {
                if k == 0 {
                    let (device, queue) = (&self.ctx.device, &self.ctx.queue);
                    c.refresh(device, queue, &mut enc, &jobs, &screen);
                }
                c.copy_into(&mut enc, texture, &jobs);
            }
            let mut pass = super::color_pass(&mut enc, "viewer ui pass", t, wgpu::LoadOp::Load)
                .forget_lifetime();
            self.egui_renderer.render(&mut pass, &jobs.direct, &screen);
            drop(pass);
            if timed {
                timer.as_mut().map(|t| t.mark(&mut enc));
            }
        }
        if let Some(t) = &timer {
            t.resolve(&mut enc);
        }
        self.ctx
            .queue
            .submit(user.into_iter().chain(std::iter::once(enc.finish())));
        for id in textures.free.drain() {
            self.egui_renderer.free_texture(&id);
            if let Some(c) = &mut self.panel_cache {
                c.free_texture(&id);
            }
        }
        (timer, ui_cpu_ms)
    }

    /// Presents the frame begun at `now`; `wait_idle` waits for the GPU
    /// first. Returns the ms from `now` to then and the present's own ms.
    pub fn present(
        &self,
        surface: wgpu::SurfaceTexture,
        wait_idle: bool,
        now: Instant,
    ) -> (f64, f64) {
        if wait_idle {
            // Present would wait for the GPU too; waiting first times the
            // hand-over to the window system alone.
            let _ = self.ctx.device.poll(wgpu::PollType::wait_indefinitely());
        }
        let idle_ms = now.elapsed().as_secs_f64() * 1e3;
        self.window.pre_present_notify();
        self.ctx.queue.present(surface);
        let present_ms = now.elapsed().as_secs_f64() * 1e3 - idle_ms;
        (idle_ms, present_ms)
    }

    /// The 3D view alone at the bare-screenshot size: in compare mode both
    /// halves, joined at the divider; a technique whose bake is still
    /// running drawn with normal mapping, as on screen.
    pub fn bare_image(&mut self, state: &State) -> Result<texmap::scene::RgbaImage> {
        let size = state.bare_size;
        let mut half = |i: usize| -> Result<texmap::scene::RgbaImage> {
            let mut s = state.settings(i, size, false);
            if self.scene.check_needs(s.technique).is_err() {
                s.technique = texmap::surface::SurfaceTechnique::NORMAL;
            }
            Ok(self.renderers[i].render(&self.ctx, &self.scene, &s)?.color)
        };
        let mut img = half(0)?;
        if state.compare {
            let right = half(1)?;
            let split = (state.divider * size.0 as f32).round() as u32;
            for (x, y, px) in img.enumerate_pixels_mut() {
                if x >= split {
                    *px = *right.get_pixel(x, y);
                }
            }
        }
        Ok(img)
    }
}
