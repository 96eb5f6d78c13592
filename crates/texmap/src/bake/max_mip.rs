//! Maximum mipmaps of a height field (Tevs, Ihrke & Seidel 2008), the
//! hierarchy `qdm` traces.
//!
//! A cell is the square between four neighbouring texel centres, where the
//! GPU's bilinear filter draws one bilinear patch. Level 0 holds, per cell,
//! the highest of its four corners, which is the patch's highest point
//! (a bilinear patch takes its extremes at its corners). Each level above
//! holds the highest of the 2×2 cells below it, up to one cell for the whole
//! map; a map that is not a power of two has narrower last cells. The map
//! wraps: the last cell of a row joins its last and first texels.
//!
//! Heights are stored as depths (1 − height) in 16 bits, rounded toward
//! the top so that a ray the hierarchy lets past never hides a surface.
//! All levels share one atlas: level 0 at the origin, level 1 to its right,
//! each next level below the one before ([`MaxMip::placement`]).

use crate::maps::HeightMap;
use crate::scene::RgbaImage;

/// Every level of the hierarchy, as depths.
#[derive(Clone, Debug, PartialEq)]
pub struct MaxMip {
    /// Level 0 first; the last has one cell.
    pub levels: Vec<Level>,
}

/// One level: the least depth (the highest point) of each of its cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    pub width: u32,
    pub height: u32,
    pub depths: Vec<f32>,
}

impl Level {
    fn at(&self, x: u32, y: u32) -> f32 {
        self.depths[(y * self.width + x) as usize]
    }

    /// The next level up: each cell the least of the up to 2×2 below it.
    fn coarser(&self) -> Level {
        let (w, h) = (self.width.div_ceil(2), self.height.div_ceil(2));
        let mut depths = Vec::with_capacity((w * h) as usize);
        for y in 0..h {
            for x in 0..w {
                let mut d = f32::INFINITY;
                for (cx, cy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let (sx, sy) = (2 * x + cx, 2 * y + cy);
                    if sx < self.width && sy < self.height {
                        d = d.min(self.at(sx, sy));
                    }
                }
                depths.push(d);
            }
        }
        Level {
            width: w,
            height: h,
            depths,
        }
    }
}

/// Bakes the hierarchy of `height` (white = high).
pub fn bake(height: &HeightMap) -> MaxMip {
    let (w, h) = (height.width, height.height);
    let mut depths = Vec::with_capacity((w * h) as usize);
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            let top = [(0, 0), (1, 0), (0, 1), (1, 1)]
                .iter()
                .map(|(dx, dy)| height.texel_wrapped(x + dx, y + dy))
                .fold(f32::NEG_INFINITY, f32::max);
            depths.push(1.0 - top.clamp(0.0, 1.0));
        }
    }
    let mut levels = vec![Level {
        width: w,
        height: h,
        depths,
    }];
    while levels.last().is_some_and(|l| l.width > 1 || l.height > 1) {
        let next = levels.last().map(Level::coarser).expect("a level");
        levels.push(next);
    }
    MaxMip { levels }
}

impl MaxMip {
    /// Where each level lies in the atlas of a `width` × `height` map:
    /// (x, y) of its first cell, one entry per level.
    pub fn placement(width: u32, height: u32) -> Vec<(u32, u32)> {
        let mut out = vec![(0, 0)];
        let (mut w, mut h, mut y) = (width, height, 0);
        while w > 1 || h > 1 {
            (w, h) = (w.div_ceil(2), h.div_ceil(2));
            out.push((width, y));
            y += h;
        }
        out
    }

    /// The atlas's size: level 0 and the column of levels beside it.
    pub fn atlas_size(width: u32, height: u32) -> (u32, u32) {
        let mut column = 0;
        let (mut w, mut h) = (width, height);
        while w > 1 || h > 1 {
            (w, h) = (w.div_ceil(2), h.div_ceil(2));
            column += h;
        }
        (width + width.div_ceil(2).max(1), height.max(column))
    }

    /// The atlas as `qdm` reads it: R and G the depth's high and low bytes,
    /// rounded down; B unused; A 255. Texels outside every level are 0.
    pub fn to_image(&self) -> RgbaImage {
        let base = &self.levels[0];
        let (aw, ah) = Self::atlas_size(base.width, base.height);
        let mut img = RgbaImage::from_pixel(aw, ah, image::Rgba([0, 0, 0, 255]));
        for (level, (ox, oy)) in self
            .levels
            .iter()
            .zip(Self::placement(base.width, base.height))
        {
            for y in 0..level.height {
                for x in 0..level.width {
                    let d = (level.at(x, y).clamp(0.0, 1.0) * 65535.0).floor() as u16;
                    img.put_pixel(
                        ox + x,
                        oy + y,
                        image::Rgba([(d >> 8) as u8, (d & 0xff) as u8, 0, 255]),
                    );
                }
            }
        }
        img
    }

    /// The depth a texel of [`MaxMip::to_image`] stands for.
    pub fn decode(px: [u8; 4]) -> f32 {
        f32::from(u16::from(px[0]) << 8 | u16::from(px[1])) / 65535.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(w: u32, h: u32) -> HeightMap {
        HeightMap::from_fn(w, h, |u, v| {
            0.5 + 0.3 * (u * 11.0).sin() * (v * 5.0).cos()
                + if ((u * 37.0) as u32).is_multiple_of(7) {
                    0.15
                } else {
                    0.0
                }
        })
    }

    /// The brute-force highest point of a block of cells: the highest of
    /// every texel corner the block's patches touch.
    fn block_min_depth(hm: &HeightMap, x0: u32, y0: u32, size: u32) -> f32 {
        let mut top = f32::NEG_INFINITY;
        for y in y0..(y0 + size).min(hm.height) {
            for x in x0..(x0 + size).min(hm.width) {
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    top = top.max(hm.texel_wrapped(i64::from(x + dx), i64::from(y + dy)));
                }
            }
        }
        1.0 - top
    }

    #[test]
    fn every_level_holds_the_highest_point_of_its_cells() {
        for (w, h) in [(16, 16), (13, 6), (1, 5)] {
            let hm = field(w, h);
            let mip = bake(&hm);
            assert_eq!(mip.levels.last().map(|l| (l.width, l.height)), Some((1, 1)));
            for (k, level) in mip.levels.iter().enumerate() {
                let size = 1 << k;
                for y in 0..level.height {
                    for x in 0..level.width {
                        let want = block_min_depth(&hm, x * size, y * size, size);
                        assert_eq!(level.at(x, y), want, "{w}x{h} level {k} cell {x},{y}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_atlas_keeps_every_level_apart_and_rounds_toward_the_top() {
        let hm = field(13, 6);
        let mip = bake(&hm);
        let img = mip.to_image();
        assert_eq!(img.dimensions(), MaxMip::atlas_size(13, 6));
        let placement = MaxMip::placement(13, 6);
        assert_eq!(placement.len(), mip.levels.len());
        let mut seen = std::collections::HashSet::new();
        for (level, &(ox, oy)) in mip.levels.iter().zip(&placement) {
            for y in 0..level.height {
                for x in 0..level.width {
                    assert!(seen.insert((ox + x, oy + y)), "levels overlap");
                    let stored = MaxMip::decode(img.get_pixel(ox + x, oy + y).0);
                    let d = level.at(x, y);
                    assert!(
                        stored <= d && d - stored < 1.0 / 65535.0 + 1e-7,
                        "{stored} {d}"
                    );
                }
            }
        }
    }
}
