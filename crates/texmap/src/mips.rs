//! Mip chains built on the CPU, the same for texmap's renderer and for
//! texmap-bevy: colour maps averaged in linear space, normal maps averaged
//! and renormalised, height maps and baked maps averaged as values, each
//! level a 2×2 box filter of the one above.

use crate::maps::RgbaImage;

/// Levels of a full chain down to 1×1.
pub fn mip_count(w: u32, h: u32) -> u32 {
    32 - w.max(h).max(1).leading_zeros()
}

fn srgb_to_linear(c: u8) -> f32 {
    let c = c as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn linear_to_srgb(l: f32) -> u8 {
    let c = if l <= 0.0031308 {
        l * 12.92
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    };
    (c.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

/// Halves an RGBA8 image with a 2×2 box filter (odd edges clamp).
pub fn downsample_rgba(img: &RgbaImage, srgb: bool, normal: bool) -> RgbaImage {
    let (w, h) = img.dimensions();
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    RgbaImage::from_fn(nw, nh, |x, y| {
        let mut acc = [0f32; 4];
        for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            let p = img
                .get_pixel((2 * x + dx).min(w - 1), (2 * y + dy).min(h - 1))
                .0;
            for c in 0..4 {
                acc[c] += if srgb && c < 3 {
                    srgb_to_linear(p[c])
                } else {
                    p[c] as f32 / 255.0
                } / 4.0;
            }
        }
        if normal {
            let v = glam::Vec3::new(acc[0], acc[1], acc[2]) * 2.0 - 1.0;
            let v = v.normalize_or(glam::Vec3::Z) * 0.5 + 0.5;
            acc[0] = v.x;
            acc[1] = v.y;
            acc[2] = v.z;
        }
        let px: [u8; 4] = std::array::from_fn(|c| {
            if srgb && c < 3 {
                linear_to_srgb(acc[c])
            } else {
                (acc[c].clamp(0.0, 1.0) * 255.0 + 0.5) as u8
            }
        });
        image::Rgba(px)
    })
}

/// Halves a height field with a 2×2 box filter (odd edges clamp).
pub fn downsample_height(values: &[f32], w: u32, h: u32) -> (Vec<f32>, u32, u32) {
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let at = |x: u32, y: u32| values[(y.min(h - 1) * w + x.min(w - 1)) as usize];
    let out = (0..nw * nh)
        .map(|i| {
            let (x, y) = (i % nw, i / nw);
            (at(2 * x, 2 * y)
                + at(2 * x + 1, 2 * y)
                + at(2 * x, 2 * y + 1)
                + at(2 * x + 1, 2 * y + 1))
                / 4.0
        })
        .collect();
    (out, nw, nh)
}

/// Every level of an RGBA8 image's chain, the image itself first.
pub fn rgba_chain(img: &RgbaImage, srgb: bool, normal: bool) -> Vec<RgbaImage> {
    let (w, h) = img.dimensions();
    let mut levels = vec![img.clone()];
    for _ in 1..mip_count(w, h) {
        let next = downsample_rgba(levels.last().unwrap(), srgb, normal);
        levels.push(next);
    }
    levels
}

/// Every level of a height field's chain (values, width, height), the
/// field itself first.
pub fn height_chain(values: &[f32], w: u32, h: u32) -> Vec<(Vec<f32>, u32, u32)> {
    let mut levels = vec![(values.to_vec(), w, h)];
    for _ in 1..mip_count(w, h) {
        let (v, lw, lh) = levels.last().unwrap();
        let next = downsample_height(v, *lw, *lh);
        levels.push(next);
    }
    levels
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chains_end_at_one_texel() {
        let levels = height_chain(&[0.0, 1.0, 1.0, 0.0, 0.5, 0.5], 3, 2);
        let sizes: Vec<(u32, u32)> = levels.iter().map(|l| (l.1, l.2)).collect();
        assert_eq!(sizes, [(3, 2), (1, 1)]);
        // The top-left 2×2 box: (0 + 1 + 0 + 0.5) / 4; the odd column
        // drops out (each level halves, rounding down).
        assert_eq!(levels[1].0, [0.375]);
        let img = RgbaImage::from_pixel(4, 1, image::Rgba([255, 0, 0, 255]));
        let chain = rgba_chain(&img, true, false);
        assert_eq!(chain.len(), 3);
        assert_eq!(chain[2].get_pixel(0, 0).0, [255, 0, 0, 255]);
    }
}
