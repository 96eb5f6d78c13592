//! Ground truth and image metrics.
//!
//! Metrics here are CPU-only and independent of the shaders they judge.

pub mod area_light;
pub mod golden;
pub mod heightfield;
pub mod raytrace;

use crate::{Error, Result};

/// FLIP (Andersson et al. 2020) between two same-sized RGBA8 images.
pub struct FlipResult {
    /// Mean FLIP error over all pixels, in [0, 1].
    pub mean: f32,
    /// Largest per-pixel error.
    pub max: f32,
    /// The error map, coloured with the magma map, for looking at.
    pub error_image: image::RgbaImage,
}

fn to_rgb8(img: &image::RgbaImage) -> Vec<u8> {
    img.pixels()
        .flat_map(|p| [p.0[0], p.0[1], p.0[2]])
        .collect()
}

/// Computes FLIP of `test` against `reference` at the default viewing
/// distance (67 pixels per degree).
pub fn flip(reference: &image::RgbaImage, test: &image::RgbaImage) -> Result<FlipResult> {
    if reference.dimensions() != test.dimensions() {
        return Err(Error::param(
            "image",
            format!(
                "sizes differ: reference {:?}, test {:?}",
                reference.dimensions(),
                test.dimensions()
            ),
        ));
    }
    let (w, h) = reference.dimensions();
    let r = nv_flip::FlipImageRgb8::with_data(w, h, &to_rgb8(reference));
    let t = nv_flip::FlipImageRgb8::with_data(w, h, &to_rgb8(test));
    let err = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let pool = nv_flip::FlipPool::from_image(&err);
    let coloured = err.apply_color_lut(&nv_flip::magma_lut()).to_vec();
    let error_image = image::RgbaImage::from_fn(w, h, |x, y| {
        let i = ((y * w + x) * 3) as usize;
        image::Rgba([coloured[i], coloured[i + 1], coloured[i + 2], 255])
    });
    Ok(FlipResult {
        mean: pool.mean(),
        max: pool.max_value(),
        error_image,
    })
}
