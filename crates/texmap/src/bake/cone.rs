//! Relaxed cone maps (Policarpo & Oliveira 2007, GPU Gems 3 ch. 18).
//!
//! Every texel T, at depth d_T below the top of the relief, is the apex of
//! an upside-down cone of ratio r (horizontal distance per unit of depth).
//! A *relaxed* cone may contain the height field, as long as a view ray
//! coming from the top plane above T through any point of the surface
//! leaves the solid again (an exit point) only outside the cone. A ray
//! stepped to the cone's boundary then crosses the surface at most once on
//! the way, so cone stepping never skips a hit; the last step brackets it
//! for a binary search.
//!
//! Units: depth is 1 − height (0 = top, 1 = deepest); the ratio is UV
//! units of radius per unit of depth (map widths on a square map), so the
//! map does not depend on the height scale (a shader divides by it). Ratios
//! are capped at [`MAX_RATIO`]. The map covers the unit square of UV, as
//! the renderer's techniques take it; distances are measured as if every
//! texel were a square of side 1 / max(width, height), the shorter of its
//! two sides, so that on a map that is not square a cone is never wider
//! than the true one in UV, only narrower along the axis with fewer
//! texels.
//!
//! [`bake`] bounds the exit points cell by cell (a cell is the square
//! between four texel centres, bilinear as the GPU filters it): a cell can
//! hold an exit only where the slope of the line from the top above T to
//! the surface, depth / distance, grows outward along one of its edges, and
//! an exit in it is no nearer than the cell and no higher than its highest
//! corner. Cells are visited nearest first, and blocks of 4, 16 and 64
//! cells are skipped whole when their highest corner cannot narrow the cone
//! found so far. [`bake_brute_force`] is the chapter's bake (every texel
//! centre a ray target, each ray marched to its exit), the reference the
//! fast bake must never be wider than.

use super::normal::Progress;
use super::Edges;
use crate::maps::{HeightMap, RgbaImage};
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// The widest cone stored: one map width of radius per unit of depth.
pub const MAX_RATIO: f32 = 1.0;

/// The widest cone baked, as a slope: this many map widths of radius per
/// map width of height, about 76° from the vertical. A ray is rarely
/// flatter (at 75° from the normal it runs 3.7 to 1); wider cones would
/// barely lengthen its steps, and the search for them grows with the
/// square of the radius.
pub const MAX_SLOPE: f32 = 4.0;

/// Block sizes of the pruning pyramid, largest first.
const BLOCKS: [usize; 2] = [16, 4];

/// Cone ratios, map widths per unit depth, and the depths they stand on,
/// row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct ConeMap {
    pub width: u32,
    pub height: u32,
    pub ratios: Vec<f32>,
    pub depths: Vec<f32>,
}

/// The height field as cells: the squares between four texel centres.
struct Field {
    w: usize,
    h: usize,
    /// Texels per UV unit that distances are measured in: max(w, h).
    unit: f32,
    edges: Edges,
    depth: Vec<f32>,
    /// Corner depths of the cell whose lowest corner is texel i:
    /// [(x, y), (x+1, y), (x, y+1), (x+1, y+1)].
    cells: Vec<[f32; 4]>,
    /// Its highest corner (least depth), or +∞ for a flat cell (which
    /// holds no exit) and one off a clamped map.
    tops: Vec<f32>,
}

impl Field {
    fn new(height: &HeightMap, edges: Edges) -> Field {
        let (w, h) = (height.width as usize, height.height as usize);
        let depth: Vec<f32> = height.values.iter().map(|v| 1.0 - v).collect();
        let at = |x: usize, y: usize| depth[(y % h) * w + x % w];
        let cells: Vec<[f32; 4]> = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                [at(x, y), at(x + 1, y), at(x, y + 1), at(x + 1, y + 1)]
            })
            .collect();
        let tops = cells
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let off = edges == Edges::Clamp && (i % w == w - 1 || i / w == h - 1);
                if off || c.iter().all(|&v| v == c[0]) {
                    f32::INFINITY
                } else {
                    c.iter().copied().fold(f32::MAX, f32::min)
                }
            })
            .collect();
        Field {
            w,
            h,
            unit: w.max(h) as f32,
            edges,
            depth,
            cells,
            tops,
        }
    }

    /// The index of cell (x, y), `None` off a clamped map. |x| and |y| stay
    /// within two map sizes.
    fn index(&self, x: i64, y: i64) -> Option<usize> {
        let (w, h) = (self.w as i64, self.h as i64);
        match self.edges {
            Edges::Wrap => {
                let wrap = |mut v: i64, n: i64| {
                    while v < 0 {
                        v += n;
                    }
                    while v >= n {
                        v -= n;
                    }
                    v
                };
                Some((wrap(y, h) * w + wrap(x, w)) as usize)
            }
            Edges::Clamp if x < 0 || y < 0 || x >= w || y >= h => None,
            Edges::Clamp => Some((y * w + x) as usize),
        }
    }
}

/// Minimum of [`Field::tops`] over windows of `size` × `size` cells starting
/// at each cell (wrapping; +∞ past a clamped map's edge).
fn window_minima(f: &Field, size: usize) -> Vec<f32> {
    let (w, h) = (f.w, f.h);
    let get = |v: &[f32], x: usize, y: usize| -> f32 {
        match f.edges {
            Edges::Wrap => v[(y % h) * w + x % w],
            Edges::Clamp if x >= w || y >= h => f32::INFINITY,
            Edges::Clamp => v[y * w + x],
        }
    };
    let rows: Vec<f32> = (0..w * h)
        .into_par_iter()
        .map(|i| {
            (0..size)
                .map(|k| get(&f.tops, i % w + k, i / w))
                .fold(f32::INFINITY, f32::min)
        })
        .collect();
    (0..w * h)
        .into_par_iter()
        .map(|i| {
            (0..size)
                .map(|k| get(&rows, i % w, i / w + k))
                .fold(f32::INFINITY, f32::min)
        })
        .collect()
}

fn check(height: &HeightMap) -> crate::Result<()> {
    if height.width == 0 || height.height == 0 {
        return Err(crate::Error::param("height map", "is empty".to_string()));
    }
    Ok(())
}

/// The widest cone [`bake`] gives for a height scale of `scale` map widths.
pub fn ratio_cap(scale: f32) -> f32 {
    if scale > 0.0 && scale.is_finite() {
        (MAX_SLOPE * scale).min(MAX_RATIO)
    } else {
        MAX_RATIO
    }
}

/// Bakes the relaxed cone map of `height` (white = high, a value of 1.0
/// standing `scale` map widths tall), no wider than [`ratio_cap`]. Rows
/// run in parallel; `progress(done, total)` counts them.
pub fn bake(
    height: &HeightMap,
    scale: f32,
    edges: Edges,
    progress: Option<Progress>,
) -> crate::Result<ConeMap> {
    check(height)?;
    let cap = ratio_cap(scale);
    let f = Field::new(height, edges);
    let windows: Vec<Vec<f32>> = BLOCKS.iter().map(|&s| window_minima(&f, s)).collect();
    let lowest = windows[0].iter().copied().fold(f32::INFINITY, f32::min);
    let total = height.height as u64;
    let done = AtomicU64::new(0);
    let rows: Vec<Vec<f32>> = (0..f.h)
        .into_par_iter()
        .map(|y| {
            // The cell that bounded the texel before bounds its neighbour
            // first, so that the search prunes from the start.
            let mut hint = None;
            let row = (0..f.w)
                .map(|x| {
                    let (r, at) =
                        texel_ratio(&f, &windows, lowest, cap, (x as i64, y as i64), hint);
                    hint = at;
                    r
                })
                .collect();
            if let Some(p) = progress {
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                if d.is_multiple_of((total / 100).max(1)) {
                    p(d, total);
                }
            }
            row
        })
        .collect();
    if let Some(p) = progress {
        p(total, total);
    }
    Ok(ConeMap {
        width: height.width,
        height: height.height,
        ratios: rows.concat(),
        depths: f.depth,
    })
}

/// The cone ratio at texel (tx, ty), the nearest bound on an exit point,
/// and the cell (absolute) that gave it. `hint`, a cell that bounded a
/// neighbour, is tried first: the ratio is the least bound over every cell
/// in any order (up to rounding in the last place), but a narrow one found
/// early prunes the rest of the search (1.5× faster on `shapes` at scale
/// 0.125, the same 8-bit map).
fn texel_ratio(
    f: &Field,
    windows: &[Vec<f32>],
    lowest: f32,
    cap: f32,
    (tx, ty): (i64, i64),
    hint: Option<(i64, i64)>,
) -> (f32, Option<(i64, i64)>) {
    let d_t = f.depth[ty as usize * f.w + tx as usize];
    let mut r = Cone { r: cap, at: None };
    if lowest >= d_t {
        return (r.r, None);
    }
    if let Some((hx, hy)) = hint {
        cell_bound(f, (tx, ty), (hx - tx, hy - ty), d_t, &mut r);
    }
    let big = BLOCKS[0] as i64;
    // Rings of the largest blocks around T, nearest first.
    let reach = (f.w.max(f.h) as i64) / big + 1;
    for ring in 0..=reach {
        let near = (ring * big) as f32 / f.unit;
        if near >= r.r * (d_t - lowest) {
            break;
        }
        for (bx, by) in ring_blocks(ring) {
            visit(f, windows, 0, (tx, ty), (bx * big, by * big), d_t, &mut r);
        }
    }
    (r.r, r.at)
}

/// A cone ratio being narrowed, and the cell (absolute) that last
/// narrowed it.
struct Cone {
    r: f32,
    at: Option<(i64, i64)>,
}

/// Block coordinates whose Chebyshev ring (counted so that blocks −1 and 0
/// touch the origin) is `ring`.
fn ring_blocks(ring: i64) -> impl Iterator<Item = (i64, i64)> {
    let lo = -ring - 1;
    let hi = ring;
    (lo..=hi)
        .flat_map(move |y| (lo..=hi).map(move |x| (x, y)))
        .filter(move |&(x, y)| {
            let a = |v: i64| if v >= 0 { v } else { -v - 1 };
            a(x).max(a(y)) == ring
        })
}

/// Narrows `cone` with the cells of the block of level `level` whose first
/// cell is at offset `(ox, oy)` from T.
fn visit(
    f: &Field,
    windows: &[Vec<f32>],
    level: usize,
    t: (i64, i64),
    (ox, oy): (i64, i64),
    d_t: f32,
    cone: &mut Cone,
) {
    let size = BLOCKS[level] as i64;
    let (x, y) = (t.0 + ox, t.1 + oy);
    let inside = match f.edges {
        Edges::Wrap => true,
        Edges::Clamp => x >= 0 && y >= 0 && x < f.w as i64 && y < f.h as i64,
    };
    if let (true, Some(i)) = (inside, f.index(x, y)) {
        let top = windows[level][i];
        if top >= d_t {
            return;
        }
        let near = box_distance((ox as f32, oy as f32), size as f32) / f.unit;
        if near >= cone.r * (d_t - top) {
            return;
        }
    } else if x >= f.w as i64 || y >= f.h as i64 || x + size <= 0 || y + size <= 0 {
        return;
    }
    let sub = if level + 1 < BLOCKS.len() {
        BLOCKS[level + 1] as i64
    } else {
        1
    };
    // Nearest children first, so that the cone narrows early.
    let n = size / sub;
    let order = |k: i64, toward_low: bool| if toward_low { k } else { n - 1 - k };
    for j in 0..n {
        for i in 0..n {
            let (sx, sy) = (ox + order(i, ox >= 0) * sub, oy + order(j, oy >= 0) * sub);
            if sub == 1 {
                cell_bound(f, t, (sx, sy), d_t, cone);
            } else {
                visit(f, windows, level + 1, t, (sx, sy), d_t, cone);
            }
        }
    }
}

/// Sub-cells a side that a cell which may hold an exit is split into, for a
/// tighter bound.
const SUBCELLS: usize = 4;

/// Narrows `cone` with the cell at offset `(ox, oy)` from T if it can hold an
/// exit point, bounding each of its sub-cells on its own.
fn cell_bound(f: &Field, t: (i64, i64), (ox, oy): (i64, i64), d_t: f32, cone: &mut Cone) {
    let Some(i) = f.index(t.0 + ox, t.1 + oy) else {
        return;
    };
    let top = f.tops[i];
    if top >= d_t {
        return;
    }
    let reach = cone.r * (d_t - top) * f.unit;
    let (nx, ny) = (axis_gap(ox as f32, 1.0), axis_gap(oy as f32, 1.0));
    if nx * nx + ny * ny >= reach * reach {
        return;
    }
    let c = &f.cells[i];
    let (x, y) = (ox as f32, oy as f32);
    if !may_exit(c, (x, y), 1.0) {
        return;
    }
    let n = SUBCELLS;
    let bilinear = |i: usize, j: usize| {
        let (fx, fy) = (i as f32 / n as f32, j as f32 / n as f32);
        let top = c[0] + (c[1] - c[0]) * fx;
        let bottom = c[2] + (c[3] - c[2]) * fx;
        top + (bottom - top) * fy
    };
    let side = 1.0 / n as f32;
    for j in 0..n {
        for i in 0..n {
            let sub = [
                bilinear(i, j),
                bilinear(i + 1, j),
                bilinear(i, j + 1),
                bilinear(i + 1, j + 1),
            ];
            let at = (x + i as f32 * side, y + j as f32 * side);
            if may_narrow(&sub, at, side, d_t, cone.r, f.unit) {
                let top = sub.iter().copied().fold(f32::MAX, f32::min);
                cone.r = box_distance(at, side) / f.unit / (d_t - top);
                cone.at = Some((t.0 + ox, t.1 + oy));
            }
        }
    }
}

/// Distance along one axis from 0 to the interval [a, a + size].
fn axis_gap(a: f32, size: f32) -> f32 {
    if a > 0.0 {
        a
    } else if a + size < 0.0 {
        -(a + size)
    } else {
        0.0
    }
}

/// Whether a square of `side` texels at offset `at` from T, with corner
/// depths `c` (bilinear between them) and `width` texels a map width,
/// could hold an exit point that
/// narrows the cone below `r`. Its bound is its nearest point at its
/// highest corner: it narrows only if an exit there is possible at all.
fn may_narrow(c: &[f32; 4], at: (f32, f32), side: f32, d_t: f32, r: f32, width: f32) -> bool {
    let top = c.iter().copied().fold(f32::MAX, f32::min);
    if top >= d_t {
        return false;
    }
    let near = box_distance(at, side) / width;
    near < r * (d_t - top) && may_exit(c, at, side)
}

/// Distance from the origin to the square [x, x + side] × [y, y + side].
fn box_distance((x, y): (f32, f32), side: f32) -> f32 {
    let (dx, dy) = (axis_gap(x, side), axis_gap(y, side));
    (dx * dx + dy * dy).sqrt()
}

/// Whether depth / distance from T grows outward along an edge of the
/// square: an exit point needs the surface to fall away faster than the ray
/// from the top above T, whose slope is that ratio.
fn may_exit(c: &[f32; 4], (x, y): (f32, f32), side: f32) -> bool {
    // The slope grows outward only where the depth does.
    let deeper_out = |inner: usize, outer: usize| c[outer] > c[inner];
    let (xo, yo) = (x >= 0.0, y >= 0.0);
    let x_edge = |a: usize, b: usize| {
        if xo {
            deeper_out(a, b)
        } else {
            deeper_out(b, a)
        }
    };
    let y_edge = |a: usize, b: usize| {
        if yo {
            deeper_out(a, b)
        } else {
            deeper_out(b, a)
        }
    };
    if !(x_edge(0, 1) || x_edge(2, 3) || y_edge(0, 2) || y_edge(1, 3)) {
        return false;
    }
    let corner = |i: usize| (x + (i & 1) as f32 * side, y + (i >> 1) as f32 * side);
    let slope = |i: usize| {
        let (cx, cy) = corner(i);
        let s = (cx * cx + cy * cy).sqrt();
        if s == 0.0 {
            f32::INFINITY
        } else {
            c[i] / s
        }
    };
    // Edges along x ((0,1), (2,3)) and along y ((0,2), (1,3)); the outer
    // corner is the one farther from T along that axis.
    let x_outer_is_high = x >= 0.0;
    let y_outer_is_high = y >= 0.0;
    let grows = |a: usize, b: usize, b_outer: bool| {
        let (inner, outer) = if b_outer { (a, b) } else { (b, a) };
        slope(outer) > slope(inner)
    };
    grows(0, 1, x_outer_is_high)
        || grows(2, 3, x_outer_is_high)
        || grows(0, 2, y_outer_is_high)
        || grows(1, 3, y_outer_is_high)
}

/// The chapter's bake, by brute force: for every texel T, a ray from the
/// top plane above T through every point D of a grid of
/// `targets_per_texel`² points a texel (the chapter uses texel centres,
/// 1; finer grids find exits it misses; the nearest copy of D with wrap)
/// is marched past D in steps of `step` texels of horizontal travel
/// until it leaves the solid (bilinear heights); the cone must keep that
/// exit outside. Distances are true UV lengths (1/width a texel along u,
/// 1/height along v), so on a map that is not square it is the cone the
/// fast bake's shorter-side texels stay inside. O(texels²) rays: for tests
/// on small maps. `rows` limits
/// the work to those rows (others are left at [`MAX_RATIO`]).
pub fn bake_brute_force(
    height: &HeightMap,
    edges: Edges,
    targets_per_texel: u32,
    step: f32,
    rows: Option<&[u32]>,
) -> crate::Result<ConeMap> {
    check(height)?;
    let (w, h) = (height.width as i64, height.height as i64);
    let depth = |x: f32, y: f32| -> Option<f32> {
        // Bilinear in texel coordinates (texel centres at integers).
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let at = |x: i64, y: i64| -> Option<f32> {
            match edges {
                Edges::Wrap => Some(1.0 - height.texel_wrapped(x, y)),
                Edges::Clamp if x < 0 || y < 0 || x >= w || y >= h => None,
                Edges::Clamp => Some(1.0 - height.values[(y * w + x) as usize]),
            }
        };
        let (a, b) = (at(x0, y0)?, at(x0 + 1, y0).or((fx == 0.0).then_some(0.0))?);
        let (c, d) = (
            at(x0, y0 + 1).or((fy == 0.0).then_some(0.0))?,
            at(x0 + 1, y0 + 1).or((fx == 0.0 || fy == 0.0).then_some(0.0))?,
        );
        let top = a + (b - a) * fx;
        let bottom = c + (d - c) * fx;
        Some(top + (bottom - top) * fy)
    };
    let all: Vec<u32> = (0..height.height).collect();
    let rows = rows.unwrap_or(&all);
    let mut ratios = vec![MAX_RATIO; (w * h) as usize];
    let per_row: Vec<(u32, Vec<f32>)> = rows
        .par_iter()
        .map(|&ty| {
            let row = (0..w)
                .map(|tx| {
                    let d_t = 1.0 - height.values[(ty as i64 * w + tx) as usize];
                    let mut r = MAX_RATIO;
                    let k = targets_per_texel.max(1) as i64;
                    for dy in -(h / 2) * k..(h - h / 2) * k {
                        for dx in -(w / 2) * k..(w - w / 2) * k {
                            let (ox, oy) = match edges {
                                Edges::Wrap => (dx as f32 / k as f32, dy as f32 / k as f32),
                                Edges::Clamp => (
                                    (dx + (w / 2) * k) as f32 / k as f32 - tx as f32,
                                    (dy + (h / 2) * k) as f32 / k as f32 - ty as f32,
                                ),
                            };
                            if ox == 0.0 && oy == 0.0 {
                                continue;
                            }
                            let (px, py) = (tx as f32, ty as f32);
                            let Some(d_d) = depth(px + ox, py + oy) else {
                                continue;
                            };
                            if d_d <= 0.0 {
                                continue;
                            }
                            // The ray from (T, depth 0) through D: depth grows
                            // by d_d over the horizontal distance |D − T|.
                            let len = (ox * ox + oy * oy).sqrt();
                            let (ux, uy) = (ox / len, oy / len);
                            // UV per texel of travel along (ux, uy).
                            let uv = (ux / w as f32).hypot(uy / h as f32);
                            let slope = d_d / len;
                            let mut s = len;
                            loop {
                                s += step;
                                let z = slope * s;
                                if z >= d_t || z >= 1.0 || s * uv >= r * (d_t - z) {
                                    break;
                                }
                                let Some(surf) = depth(px + ux * s, py + uy * s) else {
                                    break;
                                };
                                if surf > z {
                                    // Out of the solid: an exit.
                                    r = r.min(s * uv / (d_t - z));
                                    break;
                                }
                            }
                        }
                    }
                    r
                })
                .collect();
            (ty, row)
        })
        .collect();
    for (y, row) in per_row {
        let at = y as usize * w as usize;
        ratios[at..at + row.len()].copy_from_slice(&row);
    }
    Ok(ConeMap {
        width: height.width,
        height: height.height,
        ratios,
        depths: height.values.iter().map(|v| 1.0 - v).collect(),
    })
}

impl ConeMap {
    /// The map as the GPU reads it, so that one fetch serves a cone step:
    /// R = √(ratio / [`MAX_RATIO`]), rounded down so that the cone read back
    /// is never wider than the one baked (√ spends the 8 bits on narrow
    /// cones, where steps are short); G and B = the depth in 16 bits, high
    /// byte and low byte, rounded down (toward the top, which only narrows
    /// the cone). Linear filtering and box mips are linear, so the two
    /// bytes filter as one 16-bit value: depth = (65280 G + 255 B) / 65535
    /// with G and B read as unorm.
    pub fn to_image(&self) -> RgbaImage {
        RgbaImage::from_fn(self.width, self.height, |x, y| {
            let i = (y * self.width + x) as usize;
            let q = ((self.ratios[i] / MAX_RATIO).clamp(0.0, 1.0).sqrt() * 255.0).floor() as u8;
            let d = (self.depths[i].clamp(0.0, 1.0) * 65535.0).floor() as u16;
            image::Rgba([q, (d >> 8) as u8, (d & 0xff) as u8, 255])
        })
    }

    /// The ratio and depth a texel of [`ConeMap::to_image`] stands for.
    pub fn decode(px: [u8; 4]) -> (f32, f32) {
        let v = px[0] as f32 / 255.0;
        let d = (u16::from(px[1]) << 8 | u16::from(px[2])) as f32 / 65535.0;
        (v * v * MAX_RATIO, d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bumps(n: u32) -> HeightMap {
        HeightMap::from_fn(n, n, |u, v| {
            let a = (u * 13.0).sin() * (v * 7.0).cos() * 0.3 + 0.5;
            let spike = if ((u * 17.0) as u32 + (v * 13.0) as u32).is_multiple_of(5) {
                0.3
            } else {
                0.0
            };
            a + spike
        })
    }

    fn bricks(n: u32) -> HeightMap {
        HeightMap::from_fn(n, n, |u, v| {
            let (bu, bv) = ((u * 4.0).fract(), (v * 8.0).fract());
            if bu < 0.1 || bv < 0.15 {
                0.0
            } else {
                1.0
            }
        })
    }

    #[test]
    fn the_fast_bake_is_never_wider_than_brute_force() {
        // A tall map too: 16 × 40, whose texels span 1/16 of the tile in u
        // and 1/40 in v.
        let tall = HeightMap::from_fn(16, 40, |u, v| {
            (u * 19.0).sin() * (v * 23.0).cos() * 0.35 + 0.5
        });
        for (name, map) in [("bumps", bumps(32)), ("bricks", bricks(32)), ("tall", tall)] {
            for edges in [Edges::Wrap, Edges::Clamp] {
                let fast = bake(&map, 1.0, edges, None).unwrap();
                let slow = bake_brute_force(&map, edges, 4, 0.05, None).unwrap();
                let mut wider = 0;
                for (i, (a, b)) in fast.ratios.iter().zip(&slow.ratios).enumerate() {
                    if a > b {
                        wider += 1;
                        eprintln!("{name} {edges:?} texel {i}: fast {a} > brute force {b}");
                    }
                }
                assert_eq!(wider, 0, "{name} {edges:?}");
                // Relaxed, not degenerate: a useful share of cones open.
                let open = fast.ratios.iter().filter(|&&r| r > 0.01).count();
                assert!(
                    open * 4 > fast.ratios.len(),
                    "{name} {edges:?}: {open} open"
                );
            }
        }
    }

    #[test]
    fn a_neighbours_cell_tried_first_changes_no_ratio() {
        let map = bumps(48);
        for edges in [Edges::Wrap, Edges::Clamp] {
            let baked = bake(&map, 0.25, edges, None).unwrap();
            let f = Field::new(&map, edges);
            let windows: Vec<Vec<f32>> = BLOCKS.iter().map(|&s| window_minima(&f, s)).collect();
            let lowest = windows[0].iter().copied().fold(f32::INFINITY, f32::min);
            for (i, &r) in baked.ratios.iter().enumerate() {
                let t = ((i % f.w) as i64, (i / f.w) as i64);
                let (alone, _) = texel_ratio(&f, &windows, lowest, ratio_cap(0.25), t, None);
                // Equal up to the last place, in which the order of the
                // pruning tests may round differently.
                assert!(
                    (r - alone).abs() <= 2.0 * f32::EPSILON * alone,
                    "{edges:?} texel {i}: {r} with hints, {alone} without"
                );
            }
        }
    }
}
