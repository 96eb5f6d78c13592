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

use super::normal::Progress;
pub use super::Edges;
use crate::scene::{HeightMap, RgbaImage};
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
    let mut angles = vec![0f32; w * h * m];
    let per_direction: Vec<Vec<usize>> = (0..directions)
        .map(|k| line_starts(w, h, direction_step(k, directions), edges))
        .collect();
    let total: u64 = per_direction.iter().map(|l| l.len() as u64).sum();
    let done = AtomicU64::new(0);
    for (k, starts) in per_direction.iter().enumerate() {
        let step = direction_step(k as u32, directions);
        let spacing = step_length(step, height.width, height.height) as f32;
        let swept: Vec<(Vec<usize>, Vec<f32>)> = starts
            .par_iter()
            .map(|&start| {
                let line = trace_line(w, h, step, edges, start);
                let out = sweep_line(&height.values, &line, spacing, scale, edges);
                report(progress, &done, total);
                (line, out)
            })
            .collect();
        for (line, out) in swept {
            for (texel, a) in line.into_iter().zip(out) {
                angles[texel * m + k] = a;
            }
        }
    }
    if let Some(p) = progress {
        p(total, total);
    }
    Ok(HorizonMap {
        width: height.width,
        height: height.height,
        directions,
        angles,
    })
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

/// Horizon angles along one scan line (`spacing` UV units between
/// samples). With wrap the line is a cycle, swept twice round so that each
/// sample sees at least one whole period ahead; the sample one period ahead
/// has the same height, so a wrapped horizon is never below 0.
fn sweep_line(values: &[f32], line: &[usize], spacing: f32, scale: f32, edges: Edges) -> Vec<f32> {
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
    let mut out = vec![-std::f32::consts::FRAC_PI_2; n];
    // Upper hull of the samples ahead, nearest last.
    let mut hull: Vec<usize> = Vec::with_capacity(64);
    for i in (0..steps).rev() {
        while hull.len() >= 2 && slope(i, hull[hull.len() - 1]) <= slope(i, hull[hull.len() - 2]) {
            hull.pop();
        }
        if i < n {
            if let Some(&top) = hull.last() {
                out[i] = slope(i, top).atan() as f32;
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
    let (w, h) = (height.width as i64, height.height as i64);
    let all: Vec<u32> = (0..height.height).collect();
    let rows = rows.unwrap_or(&all);
    let m = directions as usize;
    let mut angles = vec![0f32; (w * h) as usize * m];
    let per_row: Vec<(u32, Vec<f32>)> = rows
        .par_iter()
        .map(|&y| {
            let mut row = vec![0f32; w as usize * m];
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
        angles[at..at + row.len()].copy_from_slice(&row);
    }
    Ok(HorizonMap {
        width: height.width,
        height: height.height,
        directions,
        angles,
    })
}

fn march(
    height: &HeightMap,
    scale: f32,
    (x0, y0): (i64, i64),
    (dx, dy): (i64, i64),
    edges: Edges,
) -> f32 {
    let (w, h) = (height.width as i64, height.height as i64);
    let spacing = step_length((dx, dy), height.width, height.height);
    let z0 = f64::from(scale) * f64::from(height.values[(y0 * w + x0) as usize]);
    // One period of the wrapped ray: the cycle's length on the torus.
    let period = match edges {
        Edges::Wrap => cycle_length(w, h, dx, dy),
        Edges::Clamp => i64::MAX,
    };
    let mut best = f64::NEG_INFINITY;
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
        best = best.max((z - z0) / (t as f64 * spacing));
        t += 1;
    }
    if best == f64::NEG_INFINITY {
        -std::f32::consts::FRAC_PI_2
    } else {
        best.atan() as f32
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
    /// The UV-space azimuths of its directions ([`direction_azimuths`]).
    pub fn azimuths(&self) -> Vec<f32> {
        direction_azimuths(self.directions, self.width, self.height)
    }

    /// The horizon maps as the GPU reads them: directions 4i..4i+3 in the
    /// RGBA channels of map i, each the elevation clamped to [0°, 90°]
    /// over 90° (a horizon below the tangent plane never shadows a light
    /// above it), so one 8-bit step is 0.35°.
    pub fn to_images(&self) -> Vec<RgbaImage> {
        self.encode(|v| (v * 255.0).round() as u8)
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
        let m = self.directions as usize;
        (0..m.div_ceil(4))
            .map(|map| {
                image::ImageBuffer::from_fn(self.width, self.height, |x, y| {
                    let t = (y * self.width + x) as usize * m;
                    image::Rgba(std::array::from_fn(|c| {
                        let k = map * 4 + c;
                        if k < m {
                            quantise(
                                (self.angles[t + k] / std::f32::consts::FRAC_PI_2).clamp(0.0, 1.0),
                            )
                        } else {
                            quantise(0.0)
                        }
                    }))
                })
            })
            .collect()
    }
}

/// The basis textures (Sloan & Cohen 2000): texel (i, j) stands for the
/// UV-space light direction (x, y) = (2(i + ½)/size − 1, 2(j + ½)/size − 1),
/// with x along +u and y along +v, and holds the weights of the directions
/// at `azimuths` (see [`basis_weights`]). Map i holds directions 4i..4i+3.
pub fn basis_images(azimuths: &[f32], size: u32) -> Vec<RgbaImage> {
    (0..azimuths.len().div_ceil(4))
        .map(|map| {
            RgbaImage::from_fn(size, size, |i, j| {
                let x = 2.0 * (i as f32 + 0.5) / size as f32 - 1.0;
                let y = 2.0 * (j as f32 + 0.5) / size as f32 - 1.0;
                let w = basis_weights(azimuths, y.atan2(x));
                image::Rgba(std::array::from_fn(|c| {
                    w.get(map * 4 + c).map_or(0, |w| (w * 255.0).round() as u8)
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
                let stored: Vec<f32> = maps
                    .iter()
                    .flat_map(|img| img.get_pixel(i, j).0)
                    .take(m as usize)
                    .map(|v| v as f32 / 255.0)
                    .collect();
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
        let map = bake(&bumpy(16), 0.1, 8, Edges::Wrap, None).unwrap();
        let images = map.to_images();
        assert_eq!(images.len(), 2);
        let a = map.angles[5 * 8 + 6];
        let stored = images[1].get_pixel(5, 0).0[2] as f32 / 255.0 * std::f32::consts::FRAC_PI_2;
        assert!((stored - a.clamp(0.0, std::f32::consts::FRAC_PI_2)).abs() < 0.004);
    }
}
