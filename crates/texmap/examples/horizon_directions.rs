//! How many horizon directions a height field needs: horizon mapping's
//! lookup, emulated on the CPU with M evenly spaced directions, scored
//! against exact shadows (`reference::heightfield::self_shadowed`) at the
//! same points, for suns 10°–60° up at the azimuth `eval surface` uses.
//!
//! `cargo run --release --example horizon_directions -- [FIELD] [M,...] [FINE]`
//! FIELD: `shapes` (default), `wall`, `spikes` (256², scale 0.05), or a depth-map PNG (Godot's
//! convention, scale 0.08); M: direction counts, `exact` for one direction
//! at the light's own azimuth (default `8,16,32,exact`); FINE: how many
//! times finer than the height map the horizons are baked (default 1; the
//! renderer bakes at 2, [`texmap::bake::horizon::upsampled`]).
//!
//! The lookup is the shader's interpolated one (`surface/horizon.wgsl`,
//! without its horizons turned toward the light or its parallax offset):
//! per direction the horizon angle at the four nearest texel centres,
//! bilinearly weighted, and the two directions nearest the light weighed
//! on their tangents by sin(Δ − t)/sin Δ and sin t/sin Δ. Horizons here are marched along the
//! bilinear surface in half-texel steps, so any azimuth can be baked; the
//! renderer's bake sweeps lattice directions exactly instead. The points are
//! a 256² grid over the tile. The row `exact` leaves only the error of
//! interpolating between texels; the others add that of interpolating
//! between directions.

use glam::{Vec2, Vec3};
use rayon::prelude::*;
use std::f32::consts::TAU;
use texmap::bake::horizon::{fine_offset_uv, upsampled, Edges};
use texmap::reference::heightfield::self_shadowed;
use texmap::scene::{procedural, HeightConvention, HeightMap};

const ELEVATIONS: [f32; 5] = [10.0, 20.0, 30.0, 45.0, 60.0];
/// `eval surface`'s default light, the way it travels (world; the tile
/// faces +Z, tangent x = +u = world x, tangent y = +v = world −y).
const LIGHT: Vec3 = Vec3::new(0.6, -0.45, -0.66);
const GRID: u32 = 256;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let field = args.first().map_or("shapes", String::as_str);
    let (height, scale) = match field {
        "shapes" => (procedural::shapes_height(512), 0.125),
        "wall" => (procedural::brick_wall(512).0, 0.03),
        "spikes" => (procedural::spikes_height(256), 0.05),
        path => (
            texmap::image_io::load_height_map(path.as_ref(), HeightConvention::Depth)?,
            0.08,
        ),
    };
    let counts = args.get(1).map_or("8,16,32,exact", String::as_str);
    let factor: u32 = args.get(2).map_or(Ok(1), |f| f.parse())?;
    let fine = upsampled(&height, factor, Edges::Wrap);
    let to_light = -LIGHT;
    let azimuth = Vec2::new(to_light.x, -to_light.y);
    let azimuth = azimuth.y.atan2(azimuth.x).rem_euclid(TAU);
    println!(
        "{field}, horizons baked {factor}x finer, sun azimuth {:.2}° in UV, agreement % with exact shadows (false lit / false shadowed)\n",
        azimuth.to_degrees()
    );
    print!("| directions |");
    for e in ELEVATIONS {
        print!(" {e}° |");
    }
    println!("\n|---|{}", "---|".repeat(ELEVATIONS.len()));
    for m in counts.split(',') {
        let azimuths: Vec<f32> = match m {
            "exact" => vec![azimuth],
            m => {
                let m: u32 = m.parse()?;
                (0..m).map(|k| k as f32 * TAU / m as f32).collect()
            }
        };
        let lookup = Lookup::bake(&fine, scale, &azimuths, azimuth, height.width);
        print!("| {m} |");
        for e in ELEVATIONS {
            let (agree, lit, shadowed) = lookup.score(&height, scale, e.to_radians(), azimuth);
            print!(" {agree:.1} ({lit:.1} / {shadowed:.1}) |");
        }
        println!();
    }
    Ok(())
}

/// Horizon tangents per texel and direction, and the light's weights.
struct Lookup {
    tangents: Vec<Vec<f32>>,
    weights: Vec<f32>,
    /// The baked map's size, and the UV shift it is read at.
    size: (u32, u32),
    offset: f32,
}

impl Lookup {
    /// Horizons of `h`, a map made `coarse` texels wide by [`upsampled`].
    fn bake(h: &HeightMap, scale: f32, azimuths: &[f32], light: f32, coarse: u32) -> Lookup {
        let texels = Vec2::new(h.width as f32, h.height as f32);
        let tangents = (0..h.width * h.height)
            .into_par_iter()
            .map(|t| {
                let texel = Vec2::new((t % h.width) as f32, (t / h.width) as f32);
                azimuths
                    .iter()
                    .map(|a| horizon_tangent(h, scale, texel, Vec2::from_angle(*a) * texels))
                    .collect()
            })
            .collect();
        let weights = texmap::bake::horizon::basis_weights(azimuths, light);
        Lookup {
            tangents,
            weights,
            size: (h.width, h.height),
            offset: fine_offset_uv(coarse, h.width),
        }
    }

    /// (agreement, false lit, false shadowed), % of the grid's points.
    fn score(&self, h: &HeightMap, scale: f32, elevation: f32, azimuth: f32) -> (f64, f64, f64) {
        let to_light =
            Vec2::from_angle(azimuth).extend(0.0) * elevation.cos() + Vec3::Z * elevation.sin();
        let (agree, lit, shadowed) = (0..GRID * GRID)
            .into_par_iter()
            .map(|s| {
                let uv = Vec2::new(
                    ((s % GRID) as f32 + 0.37) / GRID as f32,
                    ((s / GRID) as f32 + 0.61) / GRID as f32,
                );
                let exact = !self_shadowed(h, scale, uv, to_light);
                let ours = elevation > self.horizon(uv - self.offset);
                (
                    usize::from(ours == exact),
                    usize::from(ours && !exact),
                    usize::from(!ours && exact),
                )
            })
            .reduce(|| (0, 0, 0), |a, b| (a.0 + b.0, a.1 + b.1, a.2 + b.2));
        let pct = |n: usize| 100.0 * n as f64 / (GRID * GRID) as f64;
        (pct(agree), pct(lit), pct(shadowed))
    }

    /// The shader's horizon angle at `uv`.
    fn horizon(&self, uv: Vec2) -> f32 {
        let (w, h) = self.size;
        let p = uv * Vec2::new(w as f32, h as f32) - 0.5;
        let (base, f) = (p.floor(), p - p.floor());
        let texel = |dx: f32, dy: f32| {
            let x = (base.x + dx).rem_euclid(w as f32) as u32;
            let y = (base.y + dy).rem_euclid(h as f32) as u32;
            &self.tangents[(y * w + x) as usize]
        };
        let corners = [
            (texel(0.0, 0.0), (1.0 - f.x) * (1.0 - f.y)),
            (texel(1.0, 0.0), f.x * (1.0 - f.y)),
            (texel(0.0, 1.0), (1.0 - f.x) * f.y),
            (texel(1.0, 1.0), f.x * f.y),
        ];
        let tangent: f32 = (self.weights.iter().enumerate())
            .filter(|(_, w)| **w > 0.0)
            .map(|(k, w)| {
                let angle: f32 = corners.iter().map(|(t, b)| t[k].atan() * b).sum();
                w * angle.min(1.5533).tan()
            })
            .sum();
        tangent.atan()
    }
}

/// The horizon's tangent from a texel centre along `dir` (texels; UV
/// distances for the slope, as the reference's tile is square whatever the
/// map's shape), out to one period around the wrap, over the bilinear
/// surface.
fn horizon_tangent(h: &HeightMap, scale: f32, texel: Vec2, dir: Vec2) -> f32 {
    let dir = dir.normalize();
    let uv_per_texel = (dir / Vec2::new(h.width as f32, h.height as f32)).length();
    let start = height_at(h, texel) * scale;
    let mut best = 0f32;
    let mut d = 0.5;
    let end = h.width.max(h.height) as f32;
    // Past (scale - start) / best nothing can rise above the best so far.
    while d <= end && best * d * uv_per_texel <= scale - start {
        let rise = height_at(h, texel + dir * d) * scale - start;
        best = best.max(rise / (d * uv_per_texel));
        d += 0.5;
    }
    best
}

/// Bilinear height at a point in texel units (centres at integers), wrapped.
fn height_at(h: &HeightMap, p: Vec2) -> f32 {
    let (w, hh) = (h.width as i64, h.height as i64);
    let (base, f) = (p.floor(), p - p.floor());
    let (i, j) = (base.x as i64, base.y as i64);
    let at = |i: i64, j: i64| h.values[(j.rem_euclid(hh) * w + i.rem_euclid(w)) as usize];
    let top = at(i, j) * (1.0 - f.x) + at(i + 1, j) * f.x;
    let bottom = at(i, j + 1) * (1.0 - f.x) + at(i + 1, j + 1) * f.x;
    top * (1.0 - f.y) + bottom * f.y
}
