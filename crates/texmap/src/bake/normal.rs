//! Height map to tangent-space normal map.
//!
//! Conventions: the height map is white = high with values in [0, 1], row 0
//! at the top of the image (v = 0), u to the right and v downward. The map
//! covers the unit square of UV, as the renderer's marching techniques and
//! the references take it: a texel spans 1 / width in u and 1 / height in
//! v (on a square map, a square of side 1 / width). A value of 1.0 stands
//! `scale` UV units tall.
//!
//! The normal map is in the glTF / OpenGL convention: tangent T = +u,
//! bitangent = "up" in the image = -v (green points to the top of the image),
//! N out of the surface. For a surface z = scale * h(u, v) the normal is
//! `normalize(-dh/du, +dh/dv, 1)` (with the slopes in width units), encoded
//! as `rgb = n * 0.5 + 0.5`, alpha 255.
use crate::maps::{HeightMap, RgbaImage};
use glam::Vec3;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// Progress callback: (done, total).
pub type Progress<'a> = &'a (dyn Fn(u64, u64) + Sync);

/// Bakes a tangent-space normal map (glTF convention) from `height`
/// (white = high). `scale` is the height of a value of 1.0 in UV units (on
/// a square map, 1 = as tall as the map is wide).
///
/// Slopes are central differences with wrap-around addressing (the maps
/// tile). Rows are baked in parallel; `progress(done_rows, total_rows)` is
/// called about every 1% of rows and once at the end, from any thread. The
/// result does not depend on the number of threads.
pub fn height_to_normal_map(
    height: &HeightMap,
    scale: f32,
    progress: Option<Progress>,
) -> RgbaImage {
    let (w, h) = (height.width, height.height);
    let mut out = RgbaImage::new(w, h);
    if w == 0 || h == 0 {
        if let Some(p) = progress {
            p(0, 0);
        }
        return out;
    }
    assert_eq!(
        height.values.len(),
        w as usize * h as usize,
        "height map size mismatch"
    );

    let (wu, hu) = (w as usize, h as usize);
    let values = &height.values;
    // Central differences over two texels, 1/width apart along u and
    // 1/height along v.
    let (ku, kv) = (w as f32 * 0.5 * scale, h as f32 * 0.5 * scale);
    // The same in f64, for the texels where f32 overflows (huge scales give
    // infinite slopes, or a length that overflows and normalises to zero).
    let (ku64, kv64) = (w as f64 * 0.5 * scale as f64, h as f64 * 0.5 * scale as f64);
    let total = h as u64;
    let done = AtomicU64::new(0);

    out.par_chunks_mut(wu * 4)
        .enumerate()
        .for_each(|(y, row_out)| {
            let ym = if y == 0 { hu - 1 } else { y - 1 };
            let yp = if y + 1 == hu { 0 } else { y + 1 };
            let row = &values[y * wu..(y + 1) * wu];
            let row_m = &values[ym * wu..(ym + 1) * wu];
            let row_p = &values[yp * wu..(yp + 1) * wu];
            for (x, px) in row_out.chunks_exact_mut(4).enumerate() {
                let xm = if x == 0 { wu - 1 } else { x - 1 };
                let xp = if x + 1 == wu { 0 } else { x + 1 };
                let dhdu = (row[xp] - row[xm]) * ku;
                let dhdv = (row_p[x] - row_m[x]) * kv;
                let mut n = Vec3::new(-dhdu, dhdv, 1.0).normalize();
                if !n.is_normalized() {
                    let du = (row[xp] - row[xm]) as f64 * ku64;
                    let dv = (row_p[x] - row_m[x]) as f64 * kv64;
                    n = glam::DVec3::new(-du, dv, 1.0).normalize().as_vec3();
                }
                px.copy_from_slice(&encode_normal(n));
            }
            if let Some(p) = progress {
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                // Report each time another whole percent of rows is done.
                if d * 100 / total != (d - 1) * 100 / total {
                    p(d, total);
                }
            }
        });
    out
}

/// Encodes a unit normal as `rgb = n * 0.5 + 0.5` rounded to u8, alpha 255.
fn encode_normal(n: Vec3) -> [u8; 4] {
    let q = |c: f32| ((c * 0.5 + 0.5).clamp(0.0, 1.0) * 255.0).round() as u8;
    [q(n.x), q(n.y), q(n.z), 255]
}

/// Decodes a normal-map texel (`n = rgb / 255 * 2 - 1`, normalised; alpha is
/// ignored). A texel that decodes to the zero vector gives +Z.
pub fn decode_normal(px: [u8; 4]) -> Vec3 {
    let d = |c: u8| c as f32 / 255.0 * 2.0 - 1.0;
    Vec3::new(d(px[0]), d(px[1]), d(px[2]))
        .try_normalize()
        .unwrap_or(Vec3::Z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    fn px(img: &RgbaImage, x: u32, y: u32) -> [u8; 4] {
        img.get_pixel(x, y).0
    }

    #[test]
    fn flat_map_points_straight_out() {
        let h = HeightMap::new(8, 5, vec![0.37; 40]);
        let n = height_to_normal_map(&h, 3.0, None);
        assert_eq!(n.dimensions(), (8, 5));
        assert!(n.pixels().all(|p| p.0 == [128, 128, 255, 255]));
        assert!((decode_normal([128, 128, 255, 255]) - Vec3::Z).length() < 0.01);
    }

    #[test]
    fn ramp_rising_right_tilts_toward_minus_u() {
        for s in [0.25f32, 0.5, 1.0, 2.0] {
            let h = HeightMap::from_fn(64, 64, |u, _| u);
            let n = height_to_normal_map(&h, s, None);
            // Interior texels (the wrap at x = 0 and x = w-1 sees the jump).
            for x in 1..63 {
                for y in [0, 17, 63] {
                    let d = decode_normal(px(&n, x, y));
                    assert!(
                        (d.x / d.z + s).abs() < 0.02 * (1.0 + s * s),
                        "s={s} x={x}: {d}"
                    );
                    assert!(d.y.abs() < 0.01, "s={s}: {d}");
                }
            }
        }
    }

    #[test]
    fn ramp_rising_downward_tilts_green_up() {
        // h = v rises toward the bottom of the image, so the surface faces the
        // top of the image (+green): ny/nz = +s on a square map.
        for s in [0.25f32, 0.5, 1.0] {
            let h = HeightMap::from_fn(32, 32, |_, v| v);
            let n = height_to_normal_map(&h, s, None);
            for y in 1..31 {
                let d = decode_normal(px(&n, 5, y));
                assert!((d.y / d.z - s).abs() < 0.02, "s={s} y={y}: {d}");
                assert!(d.x.abs() < 0.01);
            }
        }
        // Non-square: the map still covers the unit square of UV, so a
        // ramp h = v rises 1 over one UV unit along v whatever the map's
        // shape: ny/nz = s, and a ramp along u gives nx/nz = -s.
        let (w, hh, s) = (64u32, 16u32, 0.25f32);
        let h = HeightMap::from_fn(w, hh, |_, v| v);
        let d = decode_normal(px(&height_to_normal_map(&h, s, None), 10, 8));
        assert!((d.y / d.z - s).abs() < 0.05 * s, "{d} want {s}");
        let h = HeightMap::from_fn(w, hh, |u, _| u);
        let d = decode_normal(px(&height_to_normal_map(&h, s, None), 10, 8));
        assert!((d.x / d.z + s).abs() < 0.05 * s, "{d} want {}", -s);
    }

    #[test]
    fn borders_wrap_around() {
        // A single raised texel at (0, 0): its neighbours across both edges
        // must see it.
        let (w, h) = (8u32, 6u32);
        let mut v = vec![0.0; (w * h) as usize];
        v[0] = 1.0;
        let n = height_to_normal_map(&HeightMap::new(w, h, v), 0.1, None);
        // Left neighbour across the edge (x = w-1): height rises toward +u,
        // so the normal tilts toward -u.
        let left = decode_normal(px(&n, w - 1, 0));
        assert!(left.x < -0.1, "{left}");
        // Right neighbour (x = 1): tilts toward +u.
        assert!(decode_normal(px(&n, 1, 0)).x > 0.1);
        // Neighbour above across the edge (y = h-1): the bump is below it
        // (at larger v after wrapping), dh/dv > 0, so green > 0.
        let above = decode_normal(px(&n, 0, h - 1));
        assert!(above.y > 0.1, "{above}");
        assert!(decode_normal(px(&n, 0, 1)).y < -0.1);
        // The raised texel itself is flat (symmetric neighbours).
        assert_eq!(px(&n, 0, 0), [128, 128, 255, 255]);
        // Far away: flat.
        assert_eq!(px(&n, 4, 3), [128, 128, 255, 255]);

        // A full period of a sine tiles: the border columns match their
        // analytic slope like the interior does.
        let pi2 = std::f32::consts::TAU;
        let hm = HeightMap::from_fn(64, 64, |u, _| 0.5 + 0.5 * (pi2 * u).sin());
        let s = 0.05;
        let n = height_to_normal_map(&hm, s, None);
        for x in [0u32, 1, 62, 63] {
            let u = (x as f32 + 0.5) / 64.0;
            // Central difference of sin over +-1 texel: exact discrete slope.
            let dx = 1.0 / 64.0;
            let slope = 0.5 * ((pi2 * (u + dx)).sin() - (pi2 * (u - dx)).sin()) / (2.0 * dx) * s;
            let d = decode_normal(px(&n, x, 30));
            assert!((d.x / d.z + slope).abs() < 0.01, "x={x}: {d} slope {slope}");
        }
    }

    #[test]
    fn decode_inverts_encode() {
        for n in [
            Vec3::Z,
            Vec3::new(0.3, -0.4, 0.866).normalize(),
            Vec3::new(-0.9, 0.1, 0.2).normalize(),
        ] {
            let d = decode_normal(encode_normal(n));
            assert!((d - n).length() < 0.01, "{n} -> {d}");
        }
        assert!((decode_normal([127, 127, 127, 0]).length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn deterministic_across_thread_counts_and_reports_progress() {
        let hm = HeightMap::from_fn(97, 203, |u, v| {
            0.5 + 0.25 * (u * 37.0).sin() * (v * 11.0).cos() + 0.2 * (u * v * 50.0).sin()
        });
        let bake = |threads: usize| {
            let calls = Mutex::new(Vec::new());
            let record = |d: u64, t: u64| calls.lock().unwrap().push((d, t));
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let img = pool.install(|| height_to_normal_map(&hm, 0.7, Some(&record)));
            (img, calls.into_inner().unwrap())
        };
        let (a, calls_a) = bake(1);
        let (b, calls_b) = bake(4);
        assert_eq!(a, b);
        for calls in [calls_a, calls_b] {
            assert!(calls.iter().all(|&(_, t)| t == 203));
            // Once per whole percent, the last call at the end.
            assert!(calls.len() >= 100 && calls.len() <= 103, "{}", calls.len());
            assert_eq!(calls.iter().map(|c| c.0).max(), Some(203));
        }
        assert!(a.pixels().all(|p| p.0[3] == 255));
    }

    #[test]
    fn huge_scales_give_unit_outward_normals() {
        // A step up at x = 8: with a scale so large that the f32 slopes
        // overflow, flat texels still face out and the step faces -u.
        let h = HeightMap::from_fn(16, 8, |u, _| if u < 0.5 { 0.0 } else { 1.0 });
        for s in [1e30f32, f32::MAX] {
            let n = height_to_normal_map(&h, s, None);
            assert_eq!(px(&n, 3, 4), [128, 128, 255, 255], "scale {s}");
            let d = decode_normal(px(&n, 8, 4));
            assert!(d.x < -0.99, "scale {s}: {d}");
        }
    }

    #[test]
    fn empty_and_single_texel_maps() {
        let n = height_to_normal_map(&HeightMap::new(0, 0, vec![]), 1.0, None);
        assert_eq!(n.dimensions(), (0, 0));
        let n = height_to_normal_map(&HeightMap::new(1, 1, vec![0.5]), 1.0, None);
        assert_eq!(px(&n, 0, 0), [128, 128, 255, 255]);
    }
}
