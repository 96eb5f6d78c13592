//! The image types the bakers, the image loaders and the scene share: height
//! fields and 8-bit RGBA maps.

/// 8-bit RGBA image (colour maps are sRGB, normal maps linear).
pub type RgbaImage = image::RgbaImage;

/// Which way a height map's values run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum HeightConvention {
    /// White is high (the convention of most height maps).
    #[default]
    Height,
    /// White is deep (Godot's and Bevy's depth maps).
    Depth,
}

/// A single-channel height field with values in [0, 1], row-major, row 0 at
/// v = 0 (the top of the image).
#[derive(Clone, Debug, PartialEq)]
pub struct HeightMap {
    pub width: u32,
    pub height: u32,
    pub values: Vec<f32>,
}

impl HeightMap {
    pub fn new(width: u32, height: u32, values: Vec<f32>) -> Self {
        assert_eq!(values.len(), (width * height) as usize);
        HeightMap {
            width,
            height,
            values,
        }
    }

    /// Builds a map by evaluating `f(u, v)` at texel centres.
    pub fn from_fn(width: u32, height: u32, f: impl Fn(f32, f32) -> f32 + Sync) -> Self {
        use rayon::prelude::*;
        let values = (0..width * height)
            .into_par_iter()
            .map(|i| {
                let (x, y) = (i % width, i / width);
                let u = (x as f32 + 0.5) / width as f32;
                let v = (y as f32 + 0.5) / height as f32;
                f(u, v).clamp(0.0, 1.0)
            })
            .collect();
        HeightMap::new(width, height, values)
    }

    /// Texel value with wrap-around addressing.
    pub fn texel_wrapped(&self, x: i64, y: i64) -> f32 {
        let x = x.rem_euclid(self.width as i64) as u32;
        let y = y.rem_euclid(self.height as i64) as u32;
        self.values[(y * self.width + x) as usize]
    }

    /// Heights with white = high, whatever the source convention.
    pub fn to_heights(&self, convention: HeightConvention) -> HeightMap {
        match convention {
            HeightConvention::Height => self.clone(),
            HeightConvention::Depth => HeightMap {
                values: self.values.iter().map(|v| 1.0 - v).collect(),
                ..*self
            },
        }
    }

    /// Bilinear sample at (u, v) with wrap-around addressing, as the GPU's
    /// linear filter does at mip 0.
    pub fn sample_bilinear(&self, u: f32, v: f32) -> f32 {
        let x = u * self.width as f32 - 0.5;
        let y = v * self.height as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let a = self.texel_wrapped(x0, y0);
        let b = self.texel_wrapped(x0 + 1, y0);
        let c = self.texel_wrapped(x0, y0 + 1);
        let d = self.texel_wrapped(x0 + 1, y0 + 1);
        let top = a + (b - a) * fx;
        let bottom = c + (d - c) * fx;
        top + (bottom - top) * fy
    }
}
