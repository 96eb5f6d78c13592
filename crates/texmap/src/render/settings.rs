//! What to draw and how ([`RenderSettings`]), and what a frame gives back.

use super::debug_view::DebugView;
use super::variant::ShaderVariant;
use crate::gpu::GpuContext;
use crate::scene::{Camera, Light};
use crate::surface::{SurfaceParams, SurfaceTechnique};
use crate::{Error, Result};
use glam::Vec3;

/// What to draw and how.
#[derive(Clone, Debug)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub technique: SurfaceTechnique,
    /// Parameters of the height-field techniques.
    pub surface: SurfaceParams,
    pub camera: Camera,
    /// At most four lights are used; extras are ignored with a warning.
    pub lights: Vec<Light>,
    pub ambient: Vec3,
    /// Overrides every material's height scale (world units).
    pub height_scale: Option<f32>,
    /// 1 (off) or 4.
    pub msaa: u32,
    /// Also produce the evaluation targets (forces MSAA off).
    pub aux: bool,
    /// Flip the normal map's green channel (a control for tangent tests).
    pub flip_normal_y: bool,
    /// Linear background colour.
    pub clear: [f64; 4],
    /// Measure the pass's GPU time with timestamp queries (where supported).
    pub timing: bool,
    /// Shadow mapping for the first light (directional lights only).
    pub shadow: Option<crate::shadow::ShadowSettings>,
    /// The camera the shadow maps are fitted to and split for (default:
    /// `camera`). `eval stability` draws one fixed view with maps fitted
    /// to a moving camera, so every pixel keeps its surface point.
    pub shadow_camera: Option<Camera>,
    /// Draw one quantity in place of the shaded colour (not in `aux`'s
    /// colour target, which stays shaded).
    pub debug_view: DebugView,
    /// Draw the frame's depth first and then shade only the nearest
    /// surface of each pixel, where the technique neither discards pixels
    /// nor moves their depth (it does not displace). Off (the default), one
    /// pass shades every surface that passes the depth test in the order
    /// drawn. The prepass pays where surfaces hide many others and costs
    /// where the geometry is dense: at 1920×1080 on lavapipe a `city` frame
    /// (`normal/pcf`) takes 0.82× the time with it, a `shapes-geometry`
    /// frame 1.24–1.30× and `wall`'s one quad 1.03× (docs/figures.md,
    /// "Depth prepass"). The images are the same.
    pub depth_prepass: bool,
}

impl RenderSettings {
    pub fn new(width: u32, height: u32, technique: SurfaceTechnique, camera: Camera) -> Self {
        RenderSettings {
            width,
            height,
            technique,
            surface: SurfaceParams::default(),
            camera,
            lights: Vec::new(),
            ambient: Vec3::splat(0.05),
            height_scale: None,
            msaa: 1,
            aux: false,
            flip_normal_y: false,
            clear: [0.02, 0.02, 0.03, 1.0],
            timing: false,
            shadow: None,
            shadow_camera: None,
            debug_view: DebugView::Off,
            depth_prepass: false,
        }
    }

    pub(super) fn validate(&self, ctx: &GpuContext) -> Result<()> {
        ctx.check_target_size(self.width, self.height)?;
        self.surface.validate()?;
        if !matches!(self.msaa, 1 | 4) {
            return Err(Error::param("msaa", format!("{} is not 1 or 4", self.msaa)));
        }
        if let Some(s) = self.height_scale {
            if !(s.is_finite() && s >= 0.0) {
                return Err(Error::param(
                    "height scale",
                    format!("{s} must be finite and >= 0"),
                ));
            }
        }
        let c = &self.camera;
        if !(c.near > 0.0 && c.far > c.near && c.near.is_finite() && c.far.is_finite()) {
            return Err(Error::param(
                "camera",
                format!("near {} and far {} need 0 < near < far", c.near, c.far),
            ));
        }
        if (c.target - c.eye).length_squared() < 1e-12
            || !c.eye.is_finite()
            || !c.target.is_finite()
        {
            return Err(Error::param(
                "camera",
                "eye and target must differ and be finite",
            ));
        }
        for l in &self.lights {
            if let Some(p) = l.position() {
                let range = match l {
                    Light::Point { range, .. } | Light::Spot { range, .. } => *range,
                    Light::Directional { .. } => 1.0,
                };
                if !(p.is_finite() && range.is_finite() && range > 0.0) {
                    return Err(Error::param(
                        "light",
                        "position must be finite and range finite and > 0",
                    ));
                }
            }
            if let Light::Spot { direction, .. } | Light::Directional { direction, .. } = l {
                if !direction.is_finite() || direction.length_squared() < 1e-12 {
                    return Err(Error::param(
                        "light",
                        "direction must be non-zero and finite",
                    ));
                }
            }
        }
        Ok(())
    }
}

/// A rendered image with, when asked for, the evaluation targets.
pub struct RenderOutput {
    pub color: image::RgbaImage,
    pub aux: Option<AuxImages>,
    /// GPU time of the shadow and forward passes, when timing was asked for
    /// and the adapter has timestamp queries.
    pub gpu_ms: Option<f64>,
    /// The part of `gpu_ms` spent on shadow maps (depth or moment passes,
    /// prefiltering, mips), where timestamps can be written between passes.
    pub shadow_ms: Option<f64>,
    /// Split placement and texel count when shadows were drawn.
    pub shadow: Option<crate::shadow::pass::ShadowFrameInfo>,
    /// Where [`Renderer::render`]'s wall-clock time went.
    pub phases: RenderPhases,
}

/// Shaders composed and validated for [`Renderer::apply_reload`].
pub struct ShaderReload {
    pub(super) forward: Vec<(ShaderVariant, crate::shader::Composed)>,
    pub(super) shadow: crate::shadow::shaders::ShadowShaders,
}

/// Wall-clock phases of one [`Renderer::render`] call, in milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RenderPhases {
    /// Preparing, recording and submitting the frame.
    pub encode_ms: f64,
    /// Waiting for the GPU to finish it.
    pub wait_ms: f64,
    /// Copying the image (and the evaluation targets) back to memory.
    pub readback_ms: f64,
}

/// Per-pixel evaluation data, row-major, top row first.
pub struct AuxImages {
    pub width: u32,
    pub height: u32,
    /// (u, v, height reads, self-shadow); all zero where nothing was drawn.
    pub surface: Vec<[f32; 4]>,
    /// (shading normal xyz in world space, vertex normal's view-space z);
    /// all zero where nothing was drawn.
    pub normals: Vec<[f32; 4]>,
}

impl AuxImages {
    /// Whether any surface covers pixel `i`.
    pub fn covered(&self, i: usize) -> bool {
        let n = self.normals[i];
        n[0] != 0.0 || n[1] != 0.0 || n[2] != 0.0
    }
}

/// A frame [`Renderer::encode`] recorded.
pub struct EncodedFrame {
    pub(super) timer: Option<crate::gpu::timestamps::GpuTimer>,
    pub(super) whole_frame: bool,
    /// With marks inside the encoder: the pass each interval between
    /// consecutive marks timed (`shadow`, `moments`, `main`).
    pub(super) intervals: Vec<&'static str>,
    /// Split placement and texel count when shadows were drawn.
    pub shadow: Option<crate::shadow::pass::ShadowFrameInfo>,
}
