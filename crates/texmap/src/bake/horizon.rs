//! Horizon maps: for every texel and each of M directions, the elevation of
//! the horizon, the highest angle at which the height field is seen from the
//! texel along that direction (Max 1988; Sloan & Cohen 2000 store eight
//! directions in two RGBA maps and interpolate them with basis textures).
//!
//! White = high. The map covers the unit square of UV, as the renderer's
//! marching techniques and the references take it: a texel spans 1/width
//! in u and 1/height in v, and a value of 1.0 stands `scale` UV units tall
//! (for a square map, map widths, as in [`super::normal`]). Directions are
//! the lattice steps (1, 0), (1, 1), (0, 1), (−1, 1), … (M = 8; every other
//! one for M = 4), so that each scan line passes through texel centres and
//! the horizon is exact for the sampled height field: the maximum elevation
//! over the whole ray, out to the border or, for a tiling map, around the
//! wrap (one period, past which the heights repeat farther away). On a
//! square map they lie k · 360° / M from +u toward +v; on another the
//! diagonals' UV azimuths follow its aspect ([`direction_azimuths`]), and
//! the basis textures are made for those.
//!
//! The fast bake sweeps each scan line once from its far end, keeping the
//! upper convex hull of the samples already passed; the tangent from a new
//! sample to that hull is its horizon, found by popping the hull points
//! below it (each is popped once, so a line costs O(length)). This is the
//! convex-hull formulation of Timonen & Westerholm 2010. [`bake_naive`]
//! marches every texel's ray to the end instead, O(length) per texel; it is
//! the reference the tests and the benchmark compare with.
//!
//! Beside each angle the bake keeps the UV distance to the sample that sets
//! it (the hull's tangent point), which lets the shader turn a horizon to a
//! light between two baked directions ([`HorizonMap::to_distance_images`]).

use super::normal::Progress;
pub use super::Edges;
use crate::maps::{HeightMap, RgbaImage};
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// Horizon directions the bake supports: lattice directions only.
pub const DIRECTION_COUNTS: [u32; 2] = [4, 8];
/// Side of the basis textures.
pub const BASIS_SIZE: u32 = 64;

/// Horizon elevations, radians, `directions` per texel (texel-major):
/// `angles[(y * width + x) * directions + k]`. −π/2 where nothing lies
/// ahead (at a clamped border).
#[derive(Clone, Debug, PartialEq)]
pub struct HorizonMap {
    pub width: u32,
    pub height: u32,
    pub directions: u32,
    pub angles: Vec<f32>,
    /// UV distance, along the direction, to the sample that sets each
    /// angle (the nearest of equals for [`bake_naive`], the farthest for
    /// [`bake`]); 0 where nothing lies ahead. Laid out as `angles`.
    pub distances: Vec<f32>,
}

/// Farthest distance the distance maps hold, in UV units (four tiles):
/// past it the horizon's tangent point is so far that a shift toward the
/// light's azimuth reads the same horizon.
pub const DISTANCE_RANGE: f32 = 4.0;

/// `height` resampled `factor` times finer from its bilinear surface, the
/// surface the references and the marching techniques see, wrapping or
/// clamped at the border as `edges` says; a factor of 1 returns a copy.
///
/// Fine texel (i, j) samples the surface at (i / factor, j / factor) in
/// `height`'s texel coordinates (its texel centres at integers): fine
/// texel 0 sits on coarse texel 0's centre, so every coarse centre is a
/// fine one and every fine cell lies inside one coarse cell, where the
/// bilinear surface is bilinear. The fine map's own bilinear surface is
/// then `height`'s exactly, peaks and ridges included; sampled at the fine
/// texels' usual centres instead (a quarter of a coarse texel off them at a
/// factor of 2), a one-texel needle kept 56% of its rise over its base.
/// A reader of the fine map shifts its UV by half a coarse texel less half
/// a fine one ([`fine_offset_uv`]).
pub fn upsampled(height: &HeightMap, factor: u32, edges: Edges) -> HeightMap {
    if factor <= 1 {
        return height.clone();
    }
    let (w, h) = (height.width, height.height);
    let f = factor as f32;
    let values = (0..w * factor * h * factor)
        .into_par_iter()
        .map(|t| {
            let (i, j) = (t % (w * factor), t / (w * factor));
            // The fine texel's place in UV.
            let u = (i as f32 / f + 0.5) / w as f32;
            let v = (j as f32 / f + 0.5) / h as f32;
            match edges {
                Edges::Wrap => height.sample_bilinear(u, v),
                // Texel centres lie half a texel in: clamping to them keeps
                // the border's own heights.
                Edges::Clamp => {
                    height.sample_bilinear(u.min(1.0 - 0.5 / w as f32), v.min(1.0 - 0.5 / h as f32))
                }
            }
        })
        .collect();
    HeightMap::new(w * factor, h * factor, values)
}

/// How far in UV a fine map made by [`upsampled`] (`fine` texels a side
/// where the height map has `coarse`) holds its texels from where a
/// texture's texel centres lie: half a coarse texel less half a fine one,
/// 0 at the same size. A shader reads the fine map at uv − this.
pub fn fine_offset_uv(coarse: u32, fine: u32) -> f32 {
    0.5 / coarse.max(1) as f32 - 0.5 / fine.max(1) as f32
}

/// The texel step of direction `k` of `m` (4 or 8): axis steps at even
/// multiples of 45°, diagonal ones at odd.
pub fn direction_step(k: u32, m: u32) -> (i64, i64) {
    const STEPS: [(i64, i64); 8] = [
        (1, 0),
        (1, 1),
        (0, 1),
        (-1, 1),
        (-1, 0),
        (-1, -1),
        (0, -1),
        (1, -1),
    ];
    STEPS[((k * 8 / m) % 8) as usize]
}

/// Length in UV of one texel step `(dx, dy)` on a `w` × `h` map.
fn step_length((dx, dy): (i64, i64), w: u32, h: u32) -> f64 {
    (dx as f64 / f64::from(w)).hypot(dy as f64 / f64::from(h))
}

/// The UV-space azimuths (radians, from +u toward +v, in [0, 2π)) of the
/// `directions` lattice directions on a `w` × `h` map.
pub fn direction_azimuths(directions: u32, w: u32, h: u32) -> Vec<f32> {
    (0..directions)
        .map(|k| {
            let (dx, dy) = direction_step(k, directions);
            let (u, v) = (dx as f32 / w.max(1) as f32, dy as f32 / h.max(1) as f32);
            v.atan2(u).rem_euclid(std::f32::consts::TAU)
        })
        .collect()
}

fn check(height: &HeightMap, directions: u32) -> crate::Result<()> {
    if !DIRECTION_COUNTS.contains(&directions) {
        return Err(crate::Error::param(
            "horizon directions",
            format!("{directions} is not one of 4, 8 (lattice directions, whose scan lines pass through texel centres)"),
        ));
    }
    if height.width == 0 || height.height == 0 {
        return Err(crate::Error::param("height map", "is empty".to_string()));
    }
    Ok(())
}

/// Bakes the horizon of every texel in `directions` directions (4 or 8) by
/// the convex-hull sweep. Scan lines run in parallel; `progress(done,
/// total)` counts them.
pub fn bake(
    height: &HeightMap,
    scale: f32,
    directions: u32,
    edges: Edges,
    progress: Option<Progress>,
) -> crate::Result<HorizonMap> {
    check(height, directions)?;
    let (w, h) = (height.width as usize, height.height as usize);
    let m = directions as usize;
    let mut map = HorizonMap::flat(height, directions);
    let per_direction: Vec<Vec<usize>> = (0..directions)
        .map(|k| line_starts(w, h, direction_step(k, directions), edges))
        .collect();
    let total: u64 = per_direction.iter().map(|l| l.len() as u64).sum();
    let done = AtomicU64::new(0);
    for (k, starts) in per_direction.iter().enumerate() {
        let step = direction_step(k as u32, directions);
        let spacing = step_length(step, height.width, height.height) as f32;
        let swept: Vec<(Vec<usize>, Vec<Horizon>)> = starts
            .par_iter()
            .map(|&start| {
                let line = trace_line(w, h, step, edges, start);
                let out = sweep_line(&height.values, &line, spacing, scale, edges);
                report(progress, &done, total);
                (line, out)
            })
            .collect();
        for (line, out) in swept {
            for (texel, horizon) in line.into_iter().zip(out) {
                map.set(texel * m + k, horizon);
            }
        }
    }
    if let Some(p) = progress {
        p(total, total);
    }
    Ok(map)
}

fn report(progress: Option<Progress>, done: &AtomicU64, total: u64) {
    if let Some(p) = progress {
        let d = done.fetch_add(1, Ordering::Relaxed) + 1;
        if d.is_multiple_of((total / 100).max(1)) {
            p(d, total);
        }
    }
}

/// The first texel of every scan line of step `(dx, dy)`. With wrap each
/// line is a whole cycle of the torus: a row or a column for axis steps,
/// and for diagonal ones the gcd(w, h) cycles through (0, j), on each of
/// which y − x (or y + x) is constant modulo gcd(w, h). With clamp a line
/// starts at every texel whose predecessor is off the map.
fn line_starts(w: usize, h: usize, (dx, dy): (i64, i64), edges: Edges) -> Vec<usize> {
    match edges {
        Edges::Wrap if dy == 0 => (0..h).map(|y| y * w).collect(),
        Edges::Wrap if dx == 0 => (0..w).collect(),
        Edges::Wrap => (0..gcd(w as i64, h as i64) as usize)
            .map(|j| j * w)
            .collect(),
        Edges::Clamp => {
            let (wi, hi) = (w as i64, h as i64);
            (0..w * h)
                .filter(|&t| {
                    let (px, py) = ((t % w) as i64 - dx, (t / w) as i64 - dy);
                    !(px >= 0 && py >= 0 && px < wi && py < hi)
                })
                .collect()
        }
    }
}

/// The texels of the scan line of step `(dx, dy)` from `start`, in ray
/// order: one cycle with wrap, border to border with clamp.
fn trace_line(w: usize, h: usize, (dx, dy): (i64, i64), edges: Edges, start: usize) -> Vec<usize> {
    let (wi, hi) = (w as i64, h as i64);
    let (mut x, mut y) = ((start % w) as i64, (start / w) as i64);
    match edges {
        Edges::Wrap => {
            let len = cycle_length(wi, hi, dx, dy) as usize;
            let mut line = Vec::with_capacity(len);
            for _ in 0..len {
                line.push((y * wi + x) as usize);
                x += dx;
                y += dy;
                if x < 0 {
                    x += wi;
                } else if x >= wi {
                    x -= wi;
                }
                if y < 0 {
                    y += hi;
                } else if y >= hi {
                    y -= hi;
                }
            }
            line
        }
        Edges::Clamp => {
            let mut line = Vec::new();
            while x >= 0 && y >= 0 && x < wi && y < hi {
                line.push((y * wi + x) as usize);
                x += dx;
                y += dy;
            }
            line
        }
    }
}

/// A horizon angle (radians) and the UV distance to the sample that sets it.
type Horizon = (f32, f32);

/// Horizon angles along one scan line (`spacing` UV units between
/// samples), each with the UV distance to its tangent point. With wrap the line is a cycle, swept twice round so that each
/// sample sees at least one whole period ahead; the sample one period ahead
/// has the same height, so a wrapped horizon is never below 0.
fn sweep_line(
    values: &[f32],
    line: &[usize],
    spacing: f32,
    scale: f32,
    edges: Edges,
) -> Vec<Horizon> {
    let n = line.len();
    let steps = match edges {
        Edges::Wrap => 2 * n,
        Edges::Clamp => n,
    };
    // Heights in units of the sample spacing, so that a slope is a
    // difference over an index difference.
    let per_spacing = f64::from(scale) / f64::from(spacing);
    let z: Vec<f64> = (0..steps)
        .map(|i| per_spacing * f64::from(values[line[if i < n { i } else { i - n }]]))
        .collect();
    let slope = |from: usize, to: usize| (z[to] - z[from]) / (to - from) as f64;
    let mut out = vec![(-std::f32::consts::FRAC_PI_2, 0.0); n];
    // Upper hull of the samples ahead, nearest last.
    let mut hull: Vec<usize> = Vec::with_capacity(64);
    for i in (0..steps).rev() {
        while hull.len() >= 2 && slope(i, hull[hull.len() - 1]) <= slope(i, hull[hull.len() - 2]) {
            hull.pop();
        }
        if i < n {
            if let Some(&top) = hull.last() {
                out[i] = (slope(i, top).atan() as f32, (top - i) as f32 * spacing);
            }
        }
        hull.push(i);
    }
    out
}

/// The horizon by marching each texel's ray sample by sample to its end
/// (one period with wrap): O(length) per texel and direction, the reference
/// for [`bake`]. `rows` limits the work to those rows (all when `None`);
/// other texels are left at 0.
pub fn bake_naive(
    height: &HeightMap,
    scale: f32,
    directions: u32,
    edges: Edges,
    rows: Option<&[u32]>,
) -> crate::Result<HorizonMap> {
    check(height, directions)?;
    let w = height.width as i64;
    let all: Vec<u32> = (0..height.height).collect();
    let rows = rows.unwrap_or(&all);
    let m = directions as usize;
    let mut map = HorizonMap::flat(height, directions);
    let per_row: Vec<(u32, Vec<Horizon>)> = rows
        .par_iter()
        .map(|&y| {
            let mut row: Vec<Horizon> = vec![(0.0, 0.0); w as usize * m];
            for x in 0..w {
                for k in 0..directions {
                    row[x as usize * m + k as usize] = march(
                        height,
                        scale,
                        (x, y as i64),
                        direction_step(k, directions),
                        edges,
                    );
                }
            }
            (y, row)
        })
        .collect();
    for (y, row) in per_row {
        let at = y as usize * w as usize * m;
        for (i, horizon) in row.into_iter().enumerate() {
            map.set(at + i, horizon);
        }
    }
    Ok(map)
}

fn march(
    height: &HeightMap,
    scale: f32,
    (x0, y0): (i64, i64),
    (dx, dy): (i64, i64),
    edges: Edges,
) -> Horizon {
    let (w, h) = (height.width as i64, height.height as i64);
    let spacing = step_length((dx, dy), height.width, height.height);
    let z0 = f64::from(scale) * f64::from(height.values[(y0 * w + x0) as usize]);
    // One period of the wrapped ray: the cycle's length on the torus.
    let period = match edges {
        Edges::Wrap => cycle_length(w, h, dx, dy),
        Edges::Clamp => i64::MAX,
    };
    let (mut best, mut best_t) = (f64::NEG_INFINITY, 0i64);
    let mut t = 1i64;
    loop {
        let (x, y) = (x0 + dx * t, y0 + dy * t);
        let (x, y) = match edges {
            Edges::Wrap if t > period => break,
            Edges::Wrap => (x.rem_euclid(w), y.rem_euclid(h)),
            Edges::Clamp if x < 0 || y < 0 || x >= w || y >= h => break,
            Edges::Clamp => (x, y),
        };
        let z = f64::from(scale) * f64::from(height.values[(y * w + x) as usize]);
        let slope = (z - z0) / (t as f64 * spacing);
        if slope > best {
            (best, best_t) = (slope, t);
        }
        t += 1;
    }
    if best == f64::NEG_INFINITY {
        (-std::f32::consts::FRAC_PI_2, 0.0)
    } else {
        (best.atan() as f32, (best_t as f64 * spacing) as f32)
    }
}

/// Steps until a ray of step (dx, dy) returns to its start on a w × h torus.
fn cycle_length(w: i64, h: i64, dx: i64, dy: i64) -> i64 {
    let along = |n: i64, d: i64| if d == 0 { 1 } else { n / gcd(n, d.abs()) };
    lcm(along(w, dx), along(h, dy))
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

fn lcm(a: i64, b: i64) -> i64 {
    a / gcd(a, b) * b
}

impl HorizonMap {
    /// A map of `height`'s size with every horizon flat and no distance.
    fn flat(height: &HeightMap, directions: u32) -> HorizonMap {
        let len = (height.width * height.height * directions) as usize;
        HorizonMap {
            width: height.width,
            height: height.height,
            directions,
            angles: vec![0.0; len],
            distances: vec![0.0; len],
        }
    }

    /// Sets entry `i` (texel-major, direction-minor) to `(angle, distance)`.
    fn set(&mut self, i: usize, (angle, distance): Horizon) {
        self.angles[i] = angle;
        self.distances[i] = distance;
    }

    /// The UV-space azimuths of its directions ([`direction_azimuths`]).
    pub fn azimuths(&self) -> Vec<f32> {
        direction_azimuths(self.directions, self.width, self.height)
    }

    /// The horizon maps as the GPU reads them: four directions in the RGBA
    /// channels of each map ([`direction_in`]: 0°, 90°, 180°, 270° in map 0
    /// and the diagonals in map 1 with 8), each the elevation clamped to [0°, 90°]
    /// over 90° (a horizon below the tangent plane never shadows a light
    /// above it), so one 8-bit step is 0.35°.
    pub fn to_images(&self) -> Vec<RgbaImage> {
        self.encode(|v| (v * 255.0).round() as u8)
    }

    /// The distance maps as the GPU reads them, laid out as
    /// [`HorizonMap::to_images`]: each distance D (UV) as
    /// log2(1 + D·n) / log2(1 + DISTANCE_RANGE·n), n the map's longer side,
    /// so one 8-bit step is a fixed share of 1 + D·n: 1.9% at n = 32, 3.6%
    /// at 2048.
    pub fn to_distance_images(&self) -> Vec<RgbaImage> {
        let n = self.width.max(self.height) as f32;
        let full = (1.0 + DISTANCE_RANGE * n).log2();
        self.channels(&self.distances, |d| {
            ((1.0 + d.clamp(0.0, DISTANCE_RANGE) * n).log2() / full * 255.0).round() as u8
        })
    }

    /// 16-bit copies of [`HorizonMap::to_images`] for files (one step is
    /// 0.0014°).
    pub fn to_images_16(&self) -> Vec<image::ImageBuffer<image::Rgba<u16>, Vec<u16>>> {
        self.encode(|v| (v * 65535.0).round() as u16)
    }

    /// Map i of [`HorizonMap::to_images`], each channel's value in [0, 1]
    /// quantised by `quantise`; channels past the last direction are 0.
    fn encode<T>(
        &self,
        quantise: impl Fn(f32) -> T,
    ) -> Vec<image::ImageBuffer<image::Rgba<T>, Vec<T>>>
    where
        image::Rgba<T>: image::Pixel<Subpixel = T>,
    {
        self.channels(&self.angles, |a| {
            quantise((a / std::f32::consts::FRAC_PI_2).clamp(0.0, 1.0))
        })
    }

    /// `values` (laid out as `angles`) in the RGBA channels of
    /// ⌈directions / 4⌉ images as [`direction_in`] lays them out, each by
    /// `quantise`; channels past the last direction hold `quantise(0)`.
    fn channels<T>(
        &self,
        values: &[f32],
        quantise: impl Fn(f32) -> T,
    ) -> Vec<image::ImageBuffer<image::Rgba<T>, Vec<T>>>
    where
        image::Rgba<T>: image::Pixel<Subpixel = T>,
    {
        let m = self.directions as usize;
        (0..map_count(m))
            .map(|map| {
                image::ImageBuffer::from_fn(self.width, self.height, |x, y| {
                    let t = (y * self.width + x) as usize * m;
                    image::Rgba(std::array::from_fn(|c| {
                        let k = direction_in(m, map, c);
                        quantise(if k < m { values[t + k] } else { 0.0 })
                    }))
                })
            })
            .collect()
    }
}

/// Maps that hold `m` directions, four to a map.
pub fn map_count(m: usize) -> usize {
    m.div_ceil(4)
}

/// The direction in channel `c` of map `map`, of `m` directions: map i of
/// n holds directions i, i + n, i + 2n, i + 3n. With 8 directions the even
/// ones (the axes) are in map 0 and the odd ones (the diagonals) in map 1,
/// so the two directions either side of any light lie in different maps
/// and the shader reads one map for each.
pub fn direction_in(m: usize, map: usize, c: usize) -> usize {
    map + c * map_count(m)
}

/// The basis textures (Sloan & Cohen 2000): texel (i, j) stands for the
/// UV-space light direction (x, y) = (2(i + ½)/size − 1, 2(j + ½)/size − 1),
/// with x along +u and y along +v, and holds the weights of the directions
/// at `azimuths` (see [`basis_weights`]), laid out as the horizon maps
/// ([`direction_in`]).
pub fn basis_images(azimuths: &[f32], size: u32) -> Vec<RgbaImage> {
    let m = azimuths.len();
    (0..map_count(m))
        .map(|map| {
            RgbaImage::from_fn(size, size, |i, j| {
                let x = 2.0 * (i as f32 + 0.5) / size as f32 - 1.0;
                let y = 2.0 * (j as f32 + 0.5) / size as f32 - 1.0;
                let w = basis_weights(azimuths, y.atan2(x));
                image::Rgba(std::array::from_fn(|c| {
                    w.get(direction_in(m, map, c))
                        .map_or(0, |w| (w * 255.0).round() as u8)
                }))
            })
        })
        .collect()
}

/// The weights of directions at `azimuths` (radians, increasing around the
/// circle) for a light at azimuth `light`. The two directions either side
/// of it, at a and b, weigh sin(b − θ)/sin(b − a) and sin(θ − a)/sin(b − a),
/// the others 0: the weighted sum of any sinusoid of the azimuth, p cos θ +
/// q sin θ, is that sinusoid's value at θ. The shader weighs the tangents
/// of the horizon angles, which are such a sinusoid for a straight
/// occluding edge (its distance along θ grows as 1 / cos of θ's angle to
/// the edge's normal), where linear weights on the angles read it low
/// between directions: on `wall` with the sun 30° up at 217° (between
/// directions 4 and 5) 3.7% of pixels were falsely lit, against 2.0% with
/// these (a CPU emulation over four sub-texel offsets).
pub fn basis_weights(azimuths: &[f32], light: f32) -> Vec<f32> {
    use std::f32::consts::TAU;
    let n = azimuths.len();
    let mut w = vec![0f32; n];
    if n < 2 {
        w.fill(1.0);
        return w;
    }
    // Angle from a to b going toward +v, in [0, 2π) (f32's rem_euclid can
    // round a tiny negative angle up to 2π itself).
    let ahead = |a: f32, b: f32| {
        let d = (b - a).rem_euclid(TAU);
        if d >= TAU {
            0.0
        } else {
            d
        }
    };
    for k in 0..n {
        let (a, b) = (azimuths[k], azimuths[(k + 1) % n]);
        let (t, span) = (ahead(a, light), ahead(a, b));
        if t < span {
            w[k] = ((span - t).sin() / span.sin()).clamp(0.0, 1.0);
            w[(k + 1) % n] = (t.sin() / span.sin()).clamp(0.0, 1.0);
            return w;
        }
    }
    // Rounding left the light in no interval: the nearest direction.
    let off = |a: f32| {
        let d = ahead(a, light);
        d.min(TAU - d)
    };
    let nearest = (0..n).min_by(|&i, &j| off(azimuths[i]).total_cmp(&off(azimuths[j])));
    w[nearest.expect("two directions or more")] = 1.0;
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bumpy(n: u32) -> HeightMap {
        HeightMap::from_fn(n, n, |u, v| {
            let a = (u * 13.0).sin() * (v * 7.0).cos() * 0.3 + 0.5;
            let spike = if ((u * 97.0) as u32 + (v * 89.0) as u32).is_multiple_of(17) {
                0.4
            } else {
                0.0
            };
            a + spike
        })
    }

    #[test]
    fn the_sweep_agrees_with_brute_force_everywhere() {
        let h = bumpy(128);
        for edges in [Edges::Wrap, Edges::Clamp] {
            for m in DIRECTION_COUNTS {
                let fast = bake(&h, 0.1, m, edges, None).unwrap();
                let slow = bake_naive(&h, 0.1, m, edges, None).unwrap();
                let worst = fast
                    .angles
                    .iter()
                    .zip(&slow.angles)
                    .map(|(a, b)| (a - b).abs().to_degrees())
                    .fold(0.0, f32::max);
                assert!(worst < 0.5, "{edges:?}, {m} directions: {worst}°");
                assert!(
                    worst < 1e-3,
                    "{edges:?}, {m} directions: {worst}° (same samples)"
                );
            }
        }
    }

    /// Each distance leads to a sample that sets its angle: the height
    /// there, seen from the texel, rises at the horizon's tangent; and the
    /// sweep's angles come with the brute force's distances where the
    /// highest sample is unique (ties: the sweep keeps the farthest).
    #[test]
    fn distances_lead_to_the_samples_that_set_the_horizons() {
        let h = bumpy(64);
        for m in DIRECTION_COUNTS {
            let fast = bake(&h, 0.1, m, Edges::Clamp, None).unwrap();
            let slow = bake_naive(&h, 0.1, m, Edges::Clamp, None).unwrap();
            let (mut same, mut ahead) = (0, 0);
            for t in 0..64 * 64 {
                for k in 0..m as usize {
                    let i = t * m as usize + k;
                    let (a, d) = (fast.angles[i], fast.distances[i]);
                    if a == -std::f32::consts::FRAC_PI_2 {
                        assert_eq!(d, 0.0);
                        continue;
                    }
                    ahead += 1;
                    let step = direction_step(k as u32, m);
                    let n = (d / step_length(step, 64, 64) as f32).round() as i64;
                    let (x, y) = ((t % 64) as i64 + step.0 * n, (t / 64) as i64 + step.1 * n);
                    let rise = 0.1 * (h.values[(y * 64 + x) as usize] - h.values[t]);
                    assert!(
                        (rise / d - a.tan()).abs() < 1e-4,
                        "texel {t}, direction {k}"
                    );
                    same += usize::from((d - slow.distances[i]).abs() < 1e-6);
                }
            }
            assert!(same * 10 > ahead * 9, "{m} directions: {same} of {ahead}");
        }
    }

    #[test]
    fn distance_images_hold_three_percent_steps() {
        let map = bake(&bumpy(32), 0.1, 8, Edges::Wrap, None).unwrap();
        let images = map.to_distance_images();
        assert_eq!(images.len(), 2);
        // Decoded as the shader does.
        let n = 32f32;
        let full = (1.0 + DISTANCE_RANGE * n).log2();
        for t in [0usize, 77, 500, 1023] {
            for k in 0..8 {
                let code = images[k % 2].get_pixel(t as u32 % 32, t as u32 / 32).0[k / 2];
                let d = ((code as f32 / 255.0 * full).exp2() - 1.0) / n;
                let want = map.distances[t * 8 + k];
                assert!((d - want).abs() <= 0.03 * want + 1e-3, "{d} against {want}");
            }
        }
    }

    #[test]
    fn the_shader_decodes_the_distance_range_baked() {
        let wgsl = include_str!("../surface/horizon.wgsl");
        let line = format!("const HORIZON_DISTANCE_RANGE: f32 = {DISTANCE_RANGE:.1};");
        assert!(wgsl.contains(&line), "horizon.wgsl lacks `{line}`");
    }

    #[test]
    fn upsampling_keeps_the_bilinear_surface() {
        let h = bumpy(16);
        for factor in [2, 4] {
            let fine = upsampled(&h, factor, Edges::Wrap);
            assert_eq!((fine.width, fine.height), (16 * factor, 16 * factor));
            let off = fine_offset_uv(16, 16 * factor);
            for s in 0..400 {
                let (u, v) = (
                    (s % 20) as f32 / 20.0 + 0.013,
                    (s / 20) as f32 / 20.0 + 0.031,
                );
                let (a, b) = (
                    h.sample_bilinear(u, v),
                    fine.sample_bilinear(u - off, v - off),
                );
                assert!(
                    (a - b).abs() < 1e-5,
                    "{factor}x at ({u}, {v}): {a} against {b}"
                );
            }
        }
        assert_eq!(upsampled(&h, 1, Edges::Wrap), h);
        assert_eq!(fine_offset_uv(16, 16), 0.0);
        // A one-texel needle keeps its whole height.
        let mut needle = HeightMap::new(8, 8, vec![0.1; 64]);
        needle.values[3 * 8 + 5] = 1.0;
        let peak = upsampled(&needle, 2, Edges::Wrap)
            .values
            .iter()
            .copied()
            .fold(0.0, f32::max);
        assert_eq!(peak, 1.0);
        // Clamped, the border texels take nothing from the opposite side.
        let mut ramp = HeightMap::new(4, 1, vec![0.0, 0.0, 0.0, 1.0]);
        let wrapped = upsampled(&ramp, 2, Edges::Wrap);
        let clamped = upsampled(&ramp, 2, Edges::Clamp);
        assert_eq!((wrapped.values[7], clamped.values[7]), (0.5, 1.0));
        ramp.values[3] = 0.0;
        ramp.values[0] = 1.0;
        let clamped = upsampled(&ramp, 2, Edges::Clamp);
        assert_eq!(clamped.values[7], 0.0);
    }

    #[test]
    fn non_square_maps_wrap_around_their_cycles() {
        let h = HeightMap::from_fn(48, 20, |u, v| (u * 31.0 + v * 11.0).sin() * 0.5 + 0.5);
        let fast = bake(&h, 0.2, 8, Edges::Wrap, None).unwrap();
        let slow = bake_naive(&h, 0.2, 8, Edges::Wrap, None).unwrap();
        for (a, b) in fast.angles.iter().zip(&slow.angles) {
            assert!((a - b).abs() < 1e-5, "{a} against {b}");
        }
        // Around the wrap the horizon never falls below the tangent plane.
        assert!(fast.angles.iter().all(|&a| a >= 0.0));
    }

    #[test]
    fn a_wall_ahead_sets_the_horizon() {
        // A flat map with one row of tall texels: looking along +v from two
        // rows before it, the horizon is atan(scale · 1 / (2 texels)).
        let mut h = HeightMap::new(16, 16, vec![0.0; 256]);
        for x in 0..16 {
            h.values[8 * 16 + x] = 1.0;
        }
        let map = bake(&h, 0.5, 8, Edges::Clamp, None).unwrap();
        let at = |x: usize, y: usize, k: usize| map.angles[(y * 16 + x) * 8 + k];
        let want = (0.5f32 / (2.0 / 16.0)).atan();
        assert!((at(3, 6, 2) - want).abs() < 1e-6);
        // Its sample lies two texels ahead.
        assert!((map.distances[(6 * 16 + 3) * 8 + 2] - 2.0 / 16.0).abs() < 1e-6);
        // Looking away (−v) over flat ground to the border: 0; at the border
        // itself nothing lies ahead.
        assert!(at(3, 6, 6).abs() < 1e-6);
        assert_eq!(at(3, 0, 6), -std::f32::consts::FRAC_PI_2);
    }

    #[test]
    fn other_direction_counts_are_refused() {
        let h = bumpy(8);
        assert!(bake(&h, 0.1, 6, Edges::Wrap, None).is_err());
        assert!(bake(&HeightMap::new(0, 0, vec![]), 0.1, 8, Edges::Wrap, None).is_err());
    }

    #[test]
    fn basis_weights_reproduce_sinusoids_and_peak_on_their_direction() {
        // Square maps (even spacing) and a wide and a tall one, whose
        // diagonals lean in UV toward the axis along which the map has
        // fewer texels (57° from +u on 1024 × 666).
        for (m, w, h) in [(4, 64, 64), (8, 64, 64), (8, 1024, 666), (8, 20, 48)] {
            let azimuths = direction_azimuths(m, w, h);
            let maps = basis_images(&azimuths, BASIS_SIZE);
            for (i, j) in [(60, 32), (40, 50), (5, 10), (33, 2), (50, 58)] {
                let x = 2.0 * (i as f32 + 0.5) / BASIS_SIZE as f32 - 1.0;
                let y = 2.0 * (j as f32 + 0.5) / BASIS_SIZE as f32 - 1.0;
                let azimuth = y.atan2(x);
                let mut stored = vec![0f32; m as usize];
                for (map, img) in maps.iter().enumerate() {
                    for (c, v) in img.get_pixel(i, j).0.into_iter().enumerate() {
                        if let Some(w) = stored.get_mut(direction_in(m as usize, map, c)) {
                            *w = v as f32 / 255.0;
                        }
                    }
                }
                let exact = basis_weights(&azimuths, azimuth);
                for phase in [0.0f32, 1.0, 2.5, 4.0] {
                    let f = |a: f32| (a - phase).cos();
                    for (weights, within) in [(&exact, 1e-5), (&stored, 0.02)] {
                        let sum: f32 = (0..m as usize).map(|k| weights[k] * f(azimuths[k])).sum();
                        assert!(
                            (sum - f(azimuth)).abs() < within,
                            "{m} directions on {w}x{h} at ({i}, {j}), phase {phase}: {sum} against {}",
                            f(azimuth)
                        );
                    }
                }
            }
            // Straight along +u: all weight on direction 0.
            assert!(maps[0].get_pixel(BASIS_SIZE - 1, BASIS_SIZE / 2).0[0] > 240);
            for (k, a) in azimuths.iter().enumerate() {
                let on = basis_weights(&azimuths, *a);
                assert!((on[k] - 1.0).abs() < 1e-5 && on.iter().sum::<f32>() < 1.0 + 1e-5);
            }
        }
        let wide = direction_azimuths(8, 1024, 666);
        let degrees: Vec<f32> = wide.iter().map(|a| a.to_degrees()).collect();
        for (got, want) in degrees.iter().zip([0.0, 56.96, 90.0, 123.04, 180.0]) {
            assert!((got - want).abs() < 0.01, "{degrees:?}");
        }
        // Lights a hair either side of +u, where 2π wraps to 0.
        let square = direction_azimuths(8, 16, 16);
        for light in [-1e-8f32, -2e-7, std::f32::consts::TAU - 1e-7, 0.0, 1e-7] {
            let w = basis_weights(&square, light);
            assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-4, "{light}: {w:?}");
            assert!(w[0] > 0.999, "{light}: {w:?}");
        }
        for (k, a) in square.iter().enumerate() {
            assert!((a - k as f32 * std::f32::consts::FRAC_PI_4).abs() < 1e-6);
        }
    }

    #[test]
    fn texel_steps_are_measured_in_uv_on_non_square_maps() {
        // Ridges across u only, on a map twice as wide as tall: along +u a
        // texel is 1/64 of the tile, along +v 1/32, and a diagonal step
        // covers √(1/64² + 1/32²) while climbing what one step along +u
        // climbs, so its horizon tangent is +u's times (1/64) / that.
        let h = HeightMap::from_fn(64, 32, |u, _| {
            (u * std::f32::consts::TAU * 4.0).sin() * 0.5 + 0.5
        });
        let map = bake(&h, 0.05, 8, Edges::Wrap, None).unwrap();
        let ratio = (1.0 / 64.0) / (1.0f32 / 64.0).hypot(1.0 / 32.0);
        for t in [3usize, 100, 700, 1500] {
            let along_u = map.angles[t * 8].tan();
            let diagonal = map.angles[t * 8 + 1].tan();
            assert!(
                (diagonal - along_u * ratio).abs() < 1e-4,
                "texel {t}: {diagonal} against {}",
                along_u * ratio
            );
            // Along +v the field is flat: the horizon is the tangent plane.
            assert!(map.angles[t * 8 + 2].abs() < 1e-6);
        }
        let slow = bake_naive(&h, 0.05, 8, Edges::Wrap, None).unwrap();
        for (a, b) in map.angles.iter().zip(&slow.angles) {
            assert!((a - b).abs() < 1e-5, "{a} against {b}");
        }
    }

    #[test]
    fn images_hold_four_directions_each() {
        let baked = bake(&bumpy(16), 0.1, 8, Edges::Wrap, None).unwrap();
        let images = baked.to_images();
        assert_eq!(images.len(), 2);
        // The axes in image 0, the diagonals in image 1: direction 6 (−v)
        // is image 0's fourth channel, direction 3 image 1's second.
        for (k, image, c) in [(6, 0, 3), (3, 1, 1), (0, 0, 0), (7, 1, 3)] {
            assert_eq!(direction_in(8, image, c), k);
            let a = baked.angles[5 * 8 + k].clamp(0.0, std::f32::consts::FRAC_PI_2);
            let stored =
                images[image].get_pixel(5, 0).0[c] as f32 / 255.0 * std::f32::consts::FRAC_PI_2;
            assert!((stored - a).abs() < 0.004, "direction {k}");
        }
        let four = bake(&bumpy(16), 0.1, 4, Edges::Wrap, None).unwrap();
        assert_eq!(four.to_images().len(), 1);
        let order: Vec<usize> = (0..4).map(|c| direction_in(4, 0, c)).collect();
        assert_eq!(order, [0, 1, 2, 3]);
    }
}
