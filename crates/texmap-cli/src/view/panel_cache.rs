//! The side panel drawn once and copied while it does not change.
//!
//! egui draws every frame from scratch, and on lavapipe its fragments cost
//! about 70 ns a pixel: the 266×720 panel took 13–14 ms of a frame. The
//! panel's primitives come first in egui's paint order (the background
//! layer), and its fill is opaque, so inside its rectangle the window's
//! pixels are a function of those primitives alone. They are drawn into a
//! texture when their tessellation changes (a hash of clip rectangles,
//! texture ids, vertices and indices; and any change to egui's textures but
//! the font atlas gaining glyphs),
//! and each frame that rectangle is copied into the window, a copy rather
//! than a fragment pass. The panel's edge pixels, where its fill fades, and
//! everything drawn after the panel are drawn as before, over the copy.

use egui::epaint::{ClippedPrimitive, Primitive};
use egui::{Pos2, Rect};
use std::hash::{Hash, Hasher};

/// Points between the panel's rectangle and its fill on sides inside the
/// window: egui 0.37 keeps one for the separator line.
const SEPARATOR_POINTS: f32 = 1.0;

/// Pixels trimmed from the panel's rectangle on every side inside the
/// window, so that the copied region is covered by the opaque fill: the
/// separator's margin, and the fill's antialiased edge (half a pixel) with
/// half a pixel to spare. 2 at one pixel a point.
fn edge_px(ppp: f32) -> u32 {
    (SEPARATOR_POINTS * ppp + 1.0).ceil() as u32
}

/// A rectangle in whole pixels: x0..x1, y0..y1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PixelRect {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

impl PixelRect {
    fn is_empty(&self) -> bool {
        self.x1 <= self.x0 || self.y1 <= self.y0
    }

    fn to_points(self, ppp: f32) -> Rect {
        Rect::from_min_max(
            Pos2::new(self.x0 as f32 / ppp, self.y0 as f32 / ppp),
            Pos2::new(self.x1 as f32 / ppp, self.y1 as f32 / ppp),
        )
    }

    /// A clip rectangle in points as egui-wgpu's scissor rounds it.
    fn from_clip(clip: Rect, ppp: f32, (w, h): (u32, u32)) -> PixelRect {
        let px = |v: f32, max: u32| ((v * ppp).round().max(0.0) as u32).min(max);
        PixelRect {
            x0: px(clip.min.x, w),
            y0: px(clip.min.y, h),
            x1: px(clip.max.x, w),
            y1: px(clip.max.y, h),
        }
    }

    /// `self` less `cut`: up to four rectangles.
    pub fn minus(self, cut: PixelRect) -> Vec<PixelRect> {
        let i = PixelRect {
            x0: self.x0.max(cut.x0),
            y0: self.y0.max(cut.y0),
            x1: self.x1.min(cut.x1),
            y1: self.y1.min(cut.y1),
        };
        if i.is_empty() {
            return vec![self];
        }
        [
            PixelRect { y1: i.y0, ..self },
            PixelRect { y0: i.y1, ..self },
            PixelRect {
                x1: i.x0,
                y0: i.y0,
                y1: i.y1,
                ..self
            },
            PixelRect {
                x0: i.x1,
                y0: i.y0,
                y1: i.y1,
                ..self
            },
        ]
        .into_iter()
        .filter(|r| !r.is_empty())
        .collect()
    }
}

/// The frame's primitives, split: `cached` (the panel's, drawn into the
/// cache), the `copied` region, and what is drawn over it each frame.
pub struct Split {
    pub cached: Vec<ClippedPrimitive>,
    pub copied: Option<PixelRect>,
    pub direct: Vec<ClippedPrimitive>,
}

/// Splits `jobs` at the panel `panel` (points; `None`: no panel). The
/// cached primitives are the longest prefix whose clip rectangles lie in
/// the panel; the copied region is the panel less [`edge_px`] on its sides
/// inside the window; the prefix is drawn directly too, clipped to what
/// lies outside that region, where its meshes reach (the panel's contents
/// stop short of its edge, so their thousands of vertices are not uploaded
/// again every frame for nothing).
pub fn split(
    jobs: Vec<ClippedPrimitive>,
    panel: Option<Rect>,
    ppp: f32,
    size: (u32, u32),
) -> Split {
    let uncached = |jobs| Split {
        cached: Vec::new(),
        copied: None,
        direct: jobs,
    };
    let Some(panel) = panel else {
        return uncached(jobs);
    };
    let outer = PixelRect::from_clip(panel, ppp, size);
    let n = jobs
        .iter()
        .take_while(|j| inside(PixelRect::from_clip(j.clip_rect, ppp, size), outer))
        .count();
    let edge = edge_px(ppp) as i64;
    let trim = |at: u32, at_border: bool, inward: i64| {
        if at_border {
            at
        } else {
            (at as i64 + inward * edge).max(0) as u32
        }
    };
    let copied = PixelRect {
        x0: trim(outer.x0, outer.x0 == 0, 1),
        y0: trim(outer.y0, outer.y0 == 0, 1),
        x1: trim(outer.x1, outer.x1 == size.0, -1),
        y1: trim(outer.y1, outer.y1 == size.1, -1),
    };
    if n == 0 || copied.is_empty() {
        return uncached(jobs);
    }
    let mut direct = Vec::with_capacity(jobs.len() + 4 * n);
    for j in &jobs[..n] {
        let reach = match &j.primitive {
            Primitive::Mesh(m) => m.calc_bounds().expand(1.0 / ppp),
            Primitive::Callback(c) => c.rect,
        };
        for r in PixelRect::from_clip(j.clip_rect, ppp, size).minus(copied) {
            if !r.to_points(ppp).intersects(reach) {
                continue;
            }
            direct.push(ClippedPrimitive {
                clip_rect: r.to_points(ppp),
                primitive: j.primitive.clone(),
            });
        }
    }
    let mut jobs = jobs;
    direct.extend(jobs.drain(n..));
    Split {
        cached: jobs,
        copied: Some(copied),
        direct,
    }
}

fn inside(r: PixelRect, outer: PixelRect) -> bool {
    r.x0 >= outer.x0 && r.y0 >= outer.y0 && r.x1 <= outer.x1 && r.y1 <= outer.y1
}

/// What the cached image depends on.
fn key(cached: &[ClippedPrimitive], region: PixelRect, ppp: f32, size: (u32, u32)) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (region, ppp.to_bits(), size).hash(&mut h);
    for j in cached {
        let c = j.clip_rect;
        [c.min.x, c.min.y, c.max.x, c.max.y]
            .map(f32::to_bits)
            .hash(&mut h);
        if let Primitive::Mesh(m) = &j.primitive {
            m.texture_id.hash(&mut h);
            m.indices.hash(&mut h);
            for v in &m.vertices {
                [v.pos.x, v.pos.y, v.uv.x, v.uv.y]
                    .map(f32::to_bits)
                    .hash(&mut h);
                v.color.to_array().hash(&mut h);
            }
        }
    }
    h.finish()
}

/// The panel's cached image and the egui renderer that draws it.
pub struct PanelCache {
    renderer: egui_wgpu::Renderer,
    format: wgpu::TextureFormat,
    texture: Option<(wgpu::Texture, (u32, u32))>,
    key: Option<u64>,
}

impl PanelCache {
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> PanelCache {
        PanelCache {
            renderer: egui_wgpu::Renderer::new(device, format, Default::default()),
            format,
            texture: None,
            key: None,
        }
    }

    /// Mirrors one of egui's texture updates. A whole new image redraws the
    /// cache, and so does a partial one of any texture but the font atlas,
    /// which only adds glyphs where none were (the overlay's changing
    /// digits add some most frames).
    pub fn update_texture(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        id: egui::TextureId,
        delta: &egui::epaint::ImageDelta,
    ) {
        self.renderer.update_texture(device, queue, id, delta);
        if delta.pos.is_none() || id != egui::TextureId::default() {
            self.key = None;
        }
    }

    pub fn free_texture(&mut self, id: &egui::TextureId) {
        self.renderer.free_texture(id);
        self.key = None;
    }

    /// Redraws the cached image in `enc` if `split`'s panel differs from
    /// the one it holds; returns whether it did.
    pub fn refresh(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        enc: &mut wgpu::CommandEncoder,
        split: &Split,
        screen: &egui_wgpu::ScreenDescriptor,
    ) -> bool {
        let Some(region) = split.copied else {
            return false;
        };
        let size = (screen.size_in_pixels[0], screen.size_in_pixels[1]);
        let key = key(&split.cached, region, screen.pixels_per_point, size);
        if self.key == Some(key) && self.texture.as_ref().is_some_and(|t| t.1 == size) {
            return false;
        }
        if self.texture.as_ref().is_none_or(|t| t.1 != size) {
            self.texture = Some((self.create_texture(device, size), size));
        }
        let (texture, _) = self.texture.as_ref().expect("made above");
        let view = texture.create_view(&Default::default());
        // No paint callbacks are used, so there are no command buffers.
        let _ = self
            .renderer
            .update_buffers(device, queue, enc, &split.cached, screen);
        let clear = wgpu::LoadOp::Clear(wgpu::Color::BLACK);
        let mut pass =
            super::color_pass(enc, "viewer panel cache pass", &view, clear).forget_lifetime();
        self.renderer.render(&mut pass, &split.cached, screen);
        drop(pass);
        self.key = Some(key);
        true
    }

    /// Copies the cached region into `target` (made with COPY_DST).
    pub fn copy_into(&self, enc: &mut wgpu::CommandEncoder, target: &wgpu::Texture, split: &Split) {
        let (Some(r), Some((texture, _))) = (split.copied, &self.texture) else {
            return;
        };
        let origin = wgpu::Origin3d {
            x: r.x0,
            y: r.y0,
            z: 0,
        };
        enc.copy_texture_to_texture(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyTextureInfo {
                texture: target,
                mip_level: 0,
                origin,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::Extent3d {
                width: r.x1 - r.x0,
                height: r.y1 - r.y0,
                depth_or_array_layers: 1,
            },
        );
    }

    fn create_texture(&self, device: &wgpu::Device, (w, h): (u32, u32)) -> wgpu::Texture {
        device.create_texture(&wgpu::TextureDescriptor {
            label: Some("viewer panel cache"),
            size: wgpu::Extent3d {
                width: w.max(1),
                height: h.max(1),
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::epaint::Mesh;

    /// A primitive filling its clip rectangle.
    fn job(x0: f32, y0: f32, x1: f32, y1: f32) -> ClippedPrimitive {
        let clip_rect = Rect::from_min_max(Pos2::new(x0, y0), Pos2::new(x1, y1));
        let mut mesh = Mesh::default();
        mesh.add_colored_rect(clip_rect, egui::Color32::WHITE);
        ClippedPrimitive {
            clip_rect,
            primitive: Primitive::Mesh(mesh),
        }
    }

    #[test]
    fn contents_that_stop_short_of_the_edge_are_not_drawn_again() {
        // The panel's fill reaches its edge; its contents end at 257.5.
        let mut contents = job(0.0, 2.0, 266.0, 718.0);
        contents.primitive = Primitive::Mesh({
            let mut m = Mesh::default();
            m.add_colored_rect(
                Rect::from_min_max(Pos2::new(7.5, 1.5), Pos2::new(257.5, 553.5)),
                egui::Color32::WHITE,
            );
            m
        });
        let jobs = vec![job(0.0, 0.0, 266.0, 720.0), contents];
        let panel = Rect::from_min_max(Pos2::ZERO, Pos2::new(266.0, 720.0));
        let s = split(jobs, Some(panel), 1.0, (1280, 720));
        assert_eq!(s.cached.len(), 2);
        assert_eq!(s.direct.len(), 1, "only the fill's strip");
    }

    fn area(rs: &[PixelRect]) -> u32 {
        rs.iter().map(|r| (r.x1 - r.x0) * (r.y1 - r.y0)).sum()
    }

    #[test]
    fn minus_leaves_the_rest_of_the_rectangle() {
        let r = PixelRect {
            x0: 0,
            y0: 0,
            x1: 10,
            y1: 10,
        };
        let hole = PixelRect {
            x0: 2,
            y0: 3,
            x1: 5,
            y1: 7,
        };
        let rest = r.minus(hole);
        assert_eq!(area(&rest), 100 - 12);
        for p in &rest {
            assert!(p.minus(hole) == vec![*p], "{p:?} overlaps the hole");
        }
        assert_eq!(r.minus(r), vec![]);
        let apart = PixelRect {
            x0: 20,
            y0: 20,
            x1: 30,
            y1: 30,
        };
        assert_eq!(r.minus(apart), vec![r]);
    }

    #[test]
    fn the_panel_prefix_is_cached_and_its_edge_still_drawn() {
        // As egui 0.37 paints the left panel: its fill, its contents, then
        // the separator and the overlay under the window's clip.
        let jobs = vec![
            job(0.0, 0.0, 266.0, 720.0),
            job(0.0, 2.0, 266.0, 718.0),
            job(0.0, 0.0, 1280.0, 720.0),
        ];
        let panel = Rect::from_min_max(Pos2::ZERO, Pos2::new(266.0, 720.0));
        let s = split(jobs, Some(panel), 1.0, (1280, 720));
        assert_eq!(s.cached.len(), 2);
        let copied = s.copied.unwrap();
        assert_eq!(
            copied,
            PixelRect {
                x0: 0,
                y0: 0,
                x1: 264,
                y1: 720
            }
        );
        // The two panel jobs again, each clipped to the strip right of the
        // copy, then the window's job as it was.
        assert_eq!(s.direct.len(), 3);
        for j in &s.direct[..2] {
            assert_eq!(j.clip_rect.min.x, 264.0);
            assert_eq!(j.clip_rect.max.x, 266.0);
        }
        assert_eq!(s.direct[2].clip_rect.max.x, 1280.0);
    }

    #[test]
    fn the_copy_stays_inside_the_fill_at_any_scale() {
        // The fill ends a point inside the panel's rectangle, antialiased
        // over half a pixel either side of that line.
        for ppp in [1.0f32, 1.25, 1.5, 2.0, 2.5, 3.0] {
            let panel = Rect::from_min_max(Pos2::ZERO, Pos2::new(266.0, 720.0));
            let size = ((1280.0 * ppp) as u32, (720.0 * ppp) as u32);
            let jobs = vec![job(0.0, 0.0, 266.0, 720.0), job(0.0, 0.0, 1280.0, 720.0)];
            let s = split(jobs, Some(panel), ppp, size);
            let opaque_to = (266.0 - SEPARATOR_POINTS) * ppp - 0.5;
            let copied = s.copied.unwrap();
            assert!(copied.x1 as f32 <= opaque_to, "ppp {ppp}: {copied:?}");
            assert_eq!((copied.x0, copied.y0, copied.y1), (0, 0, size.1));
        }
    }

    #[test]
    fn nothing_is_cached_without_a_panel_or_when_it_is_not_drawn_first() {
        let jobs = || vec![job(0.0, 0.0, 1280.0, 720.0), job(0.0, 0.0, 266.0, 720.0)];
        let panel = Rect::from_min_max(Pos2::ZERO, Pos2::new(266.0, 720.0));
        for s in [
            split(jobs(), None, 1.0, (1280, 720)),
            split(jobs(), Some(panel), 1.0, (1280, 720)),
        ] {
            assert!(s.cached.is_empty() && s.copied.is_none());
            assert_eq!(s.direct.len(), 2);
        }
    }

    #[test]
    fn the_key_follows_the_vertices() {
        let mut a = job(0.0, 0.0, 266.0, 720.0);
        let r = PixelRect {
            x0: 0,
            y0: 0,
            x1: 264,
            y1: 720,
        };
        let k0 = key(std::slice::from_ref(&a), r, 1.0, (1280, 720));
        assert_eq!(k0, key(std::slice::from_ref(&a), r, 1.0, (1280, 720)));
        if let Primitive::Mesh(m) = &mut a.primitive {
            m.colored_vertex(Pos2::new(1.0, 2.0), egui::Color32::WHITE);
        }
        assert_ne!(k0, key(std::slice::from_ref(&a), r, 1.0, (1280, 720)));
        assert_ne!(k0, key(&[], r, 1.0, (1280, 720)));
    }
}
