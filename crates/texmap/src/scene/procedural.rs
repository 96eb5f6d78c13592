//! Procedural meshes and textures.
//!
//! Conventions (shared by every generator here):
//! - right-handed, Y up; flat meshes face +Z and are centred at the origin;
//! - UVs follow glTF: u grows to the right and v grows *downwards* as seen
//!   from the side a face's normal points to (on a quad facing +Z, u grows
//!   with +x and v with −y); v = 0 is the top row of an image;
//! - front faces are counter-clockwise seen from the side the normal points to;
//! - tangents are filled analytically: xyz = dP/du normalised, and w is the
//!   sign that makes the bitangent `cross(normal, tangent.xyz) * w` point
//!   *against* dP/dv, toward the top of the image, where a glTF normal map's
//!   green channel points (the frame of the tangents Khronos supplies in
//!   NormalTangentMirrorTest, and the one `tangents::generate` computes);
//!   that is w = +1 for every mesh here.
//!
//! Textures are deterministic (small integer hashes, no RNG state) and built
//! in parallel with rayon. Colour maps are sRGB 8-bit.

use super::material::{HeightMap, RgbaImage};
use super::mesh::Mesh;
use glam::{Mat3, Mat4, Vec2, Vec3};
use rayon::prelude::*;
use std::f32::consts::{PI, TAU};

/// Tangent handedness of every generated mesh: with v growing downwards,
/// `cross(n, dP/du)` points up, against dP/dv, which is where the bitangent
/// must point.
const W: f32 = 1.0;

// ---------------------------------------------------------------------------
// Mesh building helpers
// ---------------------------------------------------------------------------

/// Appends one vertex (tangent xyz `t`, handedness [`W`]) and returns its index.
fn push_vertex(mesh: &mut Mesh, p: Vec3, n: Vec3, uv: Vec2, t: Vec3) -> u32 {
    let i = mesh.positions.len() as u32;
    mesh.positions.push(p.to_array());
    mesh.normals.push(n.to_array());
    mesh.uvs.push(uv.to_array());
    mesh.tangents.push([t.x, t.y, t.z, W]);
    i
}

/// Adds the triangles of a `cols × rows` cell lattice whose vertices start at
/// `base` and are laid out row by row (`cols + 1` per row), with u growing
/// along a row and v growing from row to row (the layout of every generator
/// here). `skip_degenerate` drops triangles with two equal positions (poles).
fn push_lattice(mesh: &mut Mesh, base: u32, cols: u32, rows: u32, skip_degenerate: bool) {
    let stride = cols + 1;
    let same = |m: &Mesh, a: u32, b: u32| m.positions[a as usize] == m.positions[b as usize];
    for j in 0..rows {
        for i in 0..cols {
            let a = base + j * stride + i; // top left (u_i, v_j)
            let b = a + 1; // top right
            let c = a + stride; // bottom left
            let d = c + 1; // bottom right
            for tri in [[c, d, b], [c, b, a]] {
                if skip_degenerate
                    && (same(mesh, tri[0], tri[1])
                        || same(mesh, tri[1], tri[2])
                        || same(mesh, tri[0], tri[2]))
                {
                    continue;
                }
                mesh.indices.extend_from_slice(&tri);
            }
        }
    }
}

/// Adds a flat rectangle: `center` plus/minus `right` (half extent, the +u
/// direction) and `up` (half extent, the −v direction); the normal is
/// `normalize(cross(right, up))`.
fn push_rect(mesh: &mut Mesh, center: Vec3, right: Vec3, up: Vec3, uv_repeat: Vec2) {
    let n = right.cross(up).normalize();
    let t = right.normalize();
    let base = mesh.positions.len() as u32;
    for (sv, fv) in [(1.0, 0.0), (-1.0, 1.0)] {
        for (su, fu) in [(-1.0, 0.0), (1.0, 1.0)] {
            push_vertex(
                mesh,
                center + right * su + up * sv,
                n,
                Vec2::new(fu, fv) * uv_repeat,
                t,
            );
        }
    }
    push_lattice(mesh, base, 1, 1, false);
}

/// Appends `src` transformed by `transform` to `dst` (positions as points,
/// normals with the inverse transpose, tangents with the linear part; a
/// mirroring transform flips the winding and the tangent sign).
///
/// Both meshes must either have tangents or not; `dst` may be empty.
pub fn append_transformed(dst: &mut Mesh, src: &Mesh, transform: Mat4) {
    let linear = Mat3::from_mat4(transform);
    let normal_m = linear.inverse().transpose();
    let mirror = linear.determinant() < 0.0;
    let base = dst.positions.len() as u32;
    let had_tangents = dst.positions.is_empty() || !dst.tangents.is_empty();
    dst.positions.extend(
        src.positions
            .iter()
            .map(|p| transform.transform_point3(Vec3::from(*p)).to_array()),
    );
    dst.normals.extend(
        src.normals
            .iter()
            .map(|n| (normal_m * Vec3::from(*n)).normalize_or_zero().to_array()),
    );
    dst.uvs.extend_from_slice(&src.uvs);
    if had_tangents && src.tangents.len() == src.positions.len() {
        dst.tangents.extend(src.tangents.iter().map(|t| {
            let xyz = (linear * Vec3::new(t[0], t[1], t[2])).normalize_or_zero();
            [xyz.x, xyz.y, xyz.z, if mirror { -t[3] } else { t[3] }]
        }));
    } else {
        dst.tangents.clear();
    }
    for tri in src.indices.chunks_exact(3) {
        let t = [tri[0] + base, tri[1] + base, tri[2] + base];
        if mirror {
            dst.indices.extend_from_slice(&[t[0], t[2], t[1]]);
        } else {
            dst.indices.extend_from_slice(&t);
        }
    }
}

// ---------------------------------------------------------------------------
// Meshes
// ---------------------------------------------------------------------------

/// A `width × height` rectangle facing +Z centred at the origin, two
/// triangles, with UVs running 0..`uv_repeat` (u along +x, v along −y).
pub fn quad(width: f32, height: f32, uv_repeat: f32) -> Mesh {
    let mut m = Mesh::default();
    push_rect(
        &mut m,
        Vec3::ZERO,
        Vec3::X * (width * 0.5),
        Vec3::Y * (height * 0.5),
        Vec2::splat(uv_repeat),
    );
    m
}

/// A `width × height` rectangle facing +Z centred at the origin, subdivided
/// into `nx × ny` cells ((nx+1)·(ny+1) vertices), UVs 0..1.
pub fn grid(width: f32, height: f32, nx: u32, ny: u32) -> Mesh {
    let (nx, ny) = (nx.max(1), ny.max(1));
    let mut m = Mesh::default();
    for j in 0..=ny {
        for i in 0..=nx {
            let uv = Vec2::new(i as f32 / nx as f32, j as f32 / ny as f32);
            let p = Vec3::new((uv.x - 0.5) * width, (0.5 - uv.y) * height, 0.0);
            push_vertex(&mut m, p, Vec3::Z, uv, Vec3::X);
        }
    }
    push_lattice(&mut m, 0, nx, ny, false);
    m
}

/// The height field `heights` as real geometry: a `width × height` grid
/// facing +Z (as [`grid`]) with one vertex per texel corner
/// ((w+1)·(h+1) vertices), each displaced along +Z by
/// `heights.sample_bilinear(u, v) * scale` (wrap-around addressing, as the
/// GPU's repeat sampler sees the map).
///
/// Normals and tangents come from central differences of the displaced
/// positions (one-sided at the border); UVs are the undisplaced ones. This is
/// the "true geometry" reference that parallax techniques approximate.
pub fn displaced_grid(heights: &HeightMap, width: f32, height: f32, scale: f32) -> Mesh {
    let (nx, ny) = (heights.width.max(1), heights.height.max(1));
    let stride = (nx + 1) as usize;
    let positions: Vec<Vec3> = (0..(ny + 1) as usize * stride)
        .into_par_iter()
        .map(|k| {
            let (i, j) = ((k % stride) as f32, (k / stride) as f32);
            let (u, v) = (i / nx as f32, j / ny as f32);
            let z = heights.sample_bilinear(u, v) * scale;
            Vec3::new((u - 0.5) * width, (0.5 - v) * height, z)
        })
        .collect();
    let at = |i: u32, j: u32| positions[j as usize * stride + i as usize];
    let mut m = Mesh::default();
    let frames: Vec<(Vec3, Vec3)> = (0..positions.len())
        .into_par_iter()
        .map(|k| {
            let (i, j) = ((k % stride) as u32, (k / stride) as u32);
            let du = at((i + 1).min(nx), j) - at(i.saturating_sub(1), j); // along +u
            let dv = at(i, (j + 1).min(ny)) - at(i, j.saturating_sub(1)); // along +v
            let n = dv.cross(du).normalize_or(Vec3::Z);
            // Orthogonalise dP/du against the normal (exact for the central
            // differences used here, but keeps rounding out).
            let t = (du - n * n.dot(du)).normalize_or(Vec3::X);
            (n, t)
        })
        .collect();
    m.positions = positions.iter().map(|p| p.to_array()).collect();
    m.normals = frames.iter().map(|(n, _)| n.to_array()).collect();
    m.tangents = frames.iter().map(|(_, t)| [t.x, t.y, t.z, W]).collect();
    m.uvs = (0..positions.len())
        .map(|k| {
            [
                (k % stride) as f32 / nx as f32,
                (k / stride) as f32 / ny as f32,
            ]
        })
        .collect();
    push_lattice(&mut m, 0, nx, ny, false);
    m
}

/// Segments and rings of the `sphere` scene and the scene files' sphere.
pub const SPHERE_SEGMENTS: u32 = 128;
pub const SPHERE_RINGS: u32 = 64;

/// A UV sphere of `radius` centred at the origin: `segments` around the Y
/// axis, `rings` from the north pole (+Y, v = 0) to the south pole (v = 1).
/// The u seam (duplicated vertices) is at the back (−Z); u = 0.5 faces +Z.
/// Tangents are analytic (eastwards), also at the poles.
pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> Mesh {
    let (segments, rings) = (segments.max(3), rings.max(2));
    parametric(segments, rings, true, |u, v| {
        let (st, ct) = (v * PI).sin_cos();
        let (sp, cp) = (u * TAU).sin_cos();
        let mut n = Vec3::new(-st * sp, ct, -st * cp);
        if v == 0.0 || v == 1.0 {
            n = Vec3::new(0.0, ct.signum(), 0.0); // exact poles
        }
        (n * radius, n, Vec3::new(-cp, 0.0, sp))
    })
}

/// A torus centred at the origin lying in the XZ plane (axis +Y):
/// `major` radius of the tube's centre circle, `minor` radius of the tube.
/// u runs around the axis (`seg_major` segments, seam at the back, −Z),
/// v around the tube (`seg_minor` segments) starting at the outer equator and
/// going down first, so that u grows rightwards and v downwards seen from
/// outside. Seams are duplicated; tangents analytic.
pub fn torus(major: f32, minor: f32, seg_major: u32, seg_minor: u32) -> Mesh {
    let (seg_major, seg_minor) = (seg_major.max(3), seg_minor.max(3));
    parametric(seg_major, seg_minor, false, |u, v| {
        let (sb, cb) = (v * TAU).sin_cos();
        let (sa, ca) = (u * TAU).sin_cos();
        let dir = Vec3::new(-sa, 0.0, -ca);
        let n = dir * cb - Vec3::Y * sb;
        (dir * major + n * minor, n, Vec3::new(-ca, 0.0, sa))
    })
}

/// A parametric surface on a `cols × rows` lattice over (u, v) in [0, 1]²:
/// `rows + 1` rows of `cols + 1` vertices (seams duplicated), v growing from
/// row to row, each vertex's position, normal and tangent from `f(u, v)`.
/// `skip_degenerate` as in [`push_lattice`].
fn parametric(
    cols: u32,
    rows: u32,
    skip_degenerate: bool,
    f: impl Fn(f32, f32) -> (Vec3, Vec3, Vec3),
) -> Mesh {
    let mut m = Mesh::default();
    for j in 0..=rows {
        let v = j as f32 / rows as f32;
        for i in 0..=cols {
            let u = i as f32 / cols as f32;
            let (p, n, t) = f(u, v);
            push_vertex(&mut m, p, n, Vec2::new(u, v), t);
        }
    }
    push_lattice(&mut m, 0, cols, rows, skip_degenerate);
    m
}

/// An axis-aligned box of `size` centred at the origin: 24 vertices, each
/// face with its own UVs 0..1 (side faces upright, top face with its top edge
/// towards −Z, bottom face with its top edge towards +Z).
/// An instance of material 0: a box of `size` centred on `at`.
pub fn box_at(size: Vec3, at: Vec3) -> super::Instance {
    super::Instance {
        mesh: std::sync::Arc::new(box_mesh(size)),
        material: 0,
        model_to_world: Mat4::from_translation(at),
    }
}

pub fn box_mesh(size: Vec3) -> Mesh {
    let h = size * 0.5;
    let mut m = Mesh::default();
    // (normal, right, up): right-handed, cross(right, up) = normal.
    let faces = [
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
        (Vec3::X, Vec3::NEG_Z, Vec3::Y),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
    ];
    for (n, r, u) in faces {
        let ext = |a: Vec3| a * a.abs().dot(h);
        push_rect(&mut m, ext(n), ext(r), ext(u), Vec2::ONE);
    }
    m
}

/// A closed cylinder of `radius` and `height` around the Y axis, centred at
/// the origin, with `segments` around. The side has u around (seam at the
/// back, −Z) and v from top to bottom; the caps are planar-mapped (uv 0..1
/// over the cap's bounding square).
pub fn cylinder(radius: f32, height: f32, segments: u32) -> Mesh {
    let segments = segments.max(3);
    let hh = height * 0.5;
    let mut m = Mesh::default();
    for (j, y) in [(0.0, hh), (1.0, -hh)] {
        for i in 0..=segments {
            let u = i as f32 / segments as f32;
            let (sa, ca) = (u * TAU).sin_cos();
            let n = Vec3::new(-sa, 0.0, -ca);
            push_vertex(
                &mut m,
                n * radius + Vec3::Y * y,
                n,
                Vec2::new(u, j),
                Vec3::new(-ca, 0.0, sa),
            );
        }
    }
    push_lattice(&mut m, 0, segments, 1, false);
    // Caps: a centre vertex and a ring each, the ring on the side's own
    // vertices so that their edges meet whatever the count of segments.
    // Top: right = +X, up = −Z; bottom: right = +X, up = +Z (as the box's
    // faces). The side's angle runs counter-clockwise in the top's (right,
    // up) and clockwise in the bottom's.
    for (n, up, ccw) in [(Vec3::Y, Vec3::NEG_Z, true), (Vec3::NEG_Y, Vec3::Z, false)] {
        let c = n * hh;
        let centre = push_vertex(&mut m, c, n, Vec2::splat(0.5), Vec3::X);
        let first = centre + 1;
        for i in 0..segments {
            let (sa, ca) = (i as f32 / segments as f32 * TAU).sin_cos();
            let radial = Vec3::new(-sa, 0.0, -ca);
            let (x, y) = (radial.dot(Vec3::X), radial.dot(up)); // (right, up)
            push_vertex(
                &mut m,
                c + radial * radius,
                n,
                Vec2::new(0.5 + 0.5 * x, 0.5 - 0.5 * y),
                Vec3::X,
            );
        }
        // Counter-clockwise in (right, up) seen from outside.
        for i in 0..segments {
            let next = (i + 1) % segments;
            let (a, b) = if ccw { (i, next) } else { (next, i) };
            m.indices.extend_from_slice(&[centre, first + a, first + b]);
        }
    }
    m
}

// ---------------------------------------------------------------------------
// Noise
// ---------------------------------------------------------------------------

/// A 32-bit integer hash (lowbias32).
fn hash_u32(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    x
}

/// A deterministic value in [0, 1) for a lattice point and a seed.
fn hash3(x: i32, y: i32, seed: u32) -> f32 {
    let h = hash_u32((x as u32).wrapping_mul(0x9e37_79b9) ^ hash_u32((y as u32) ^ hash_u32(seed)));
    (h >> 8) as f32 / (1u32 << 24) as f32
}

/// Tileable value noise in [0, 1): `period` lattice cells per unit of u and v,
/// smoothstep-interpolated, wrapping at u, v = 0 and 1.
fn value_noise(u: f32, v: f32, period: u32, seed: u32) -> f32 {
    let p = period.max(1) as i32;
    let (x, y) = (u * p as f32, v * p as f32);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let (sx, sy) = (fx * fx * (3.0 - 2.0 * fx), fy * fy * (3.0 - 2.0 * fy));
    let (xi, yi) = ((x0 as i32).rem_euclid(p), (y0 as i32).rem_euclid(p));
    let (xj, yj) = ((xi + 1) % p, (yi + 1) % p);
    let a = hash3(xi, yi, seed);
    let b = hash3(xj, yi, seed);
    let c = hash3(xi, yj, seed);
    let d = hash3(xj, yj, seed);
    let top = a + (b - a) * sx;
    let bottom = c + (d - c) * sx;
    top + (bottom - top) * sy
}

/// Two octaves of tileable value noise, in [0, 1).
fn fbm(u: f32, v: f32, period: u32, seed: u32) -> f32 {
    (value_noise(u, v, period, seed) * 2.0 + value_noise(u, v, period * 2, seed ^ 0x5bd1)) / 3.0
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

fn to_u8(c: Vec3) -> [u8; 3] {
    let c = (c * 255.0).round().clamp(Vec3::ZERO, Vec3::splat(255.0));
    [c.x as u8, c.y as u8, c.z as u8]
}

/// Builds a square image and an optional height map from `f(u, v)` evaluated
/// at texel centres, rows in parallel.
fn build_maps(size: u32, f: impl Fn(f32, f32) -> (f32, [u8; 3]) + Sync) -> (HeightMap, RgbaImage) {
    let size = size.max(1);
    let w = size as usize;
    let mut heights = vec![0.0f32; w * w];
    let mut rgba = vec![0u8; w * w * 4];
    heights
        .par_chunks_mut(w)
        .zip(rgba.par_chunks_mut(w * 4))
        .enumerate()
        .for_each(|(y, (hrow, crow))| {
            let v = (y as f32 + 0.5) / size as f32;
            for x in 0..w {
                let u = (x as f32 + 0.5) / size as f32;
                let (h, c) = f(u, v);
                hrow[x] = h.clamp(0.0, 1.0);
                crow[x * 4..x * 4 + 4].copy_from_slice(&[c[0], c[1], c[2], 255]);
            }
        });
    let img = RgbaImage::from_raw(size, size, rgba).expect("buffer matches image size");
    (HeightMap::new(size, size, heights), img)
}

// ---------------------------------------------------------------------------
// Textures
// ---------------------------------------------------------------------------

/// Brick rows per texture tile in [`brick_wall`].
pub const BRICK_ROWS: u32 = 8;
/// Bricks per row per texture tile in [`brick_wall`].
pub const BRICKS_PER_ROW: u32 = 4;
// The running bond tiles vertically only with an even number of rows.
const _: () = assert!(BRICK_ROWS & 1 == 0 && BRICKS_PER_ROW > 0);

/// A tileable running-bond brick wall: `BRICK_ROWS` rows of
/// `BRICKS_PER_ROW` bricks, alternate rows offset by half a brick.
///
/// Returns the height map (white = high: brick faces around 0.8–0.95 with
/// per-brick tilt and value-noise roughness; mortar grooves around 0.1 with
/// bevelled, rounded brick edges) and the matching sRGB colour map (varied
/// brick reds and browns, grey mortar). Deterministic.
pub fn brick_wall(size: u32) -> (HeightMap, RgbaImage) {
    let rows = BRICK_ROWS as f32;
    let cols = BRICKS_PER_ROW as f32;
    // In units of a brick row's height (1/rows of the texture).
    let groove = 0.07; // half-width of the flat mortar bottom
    let bevel = 0.12; // width of the rounded slope up to the brick face
    let palette = [
        Vec3::new(0.58, 0.22, 0.16),
        Vec3::new(0.48, 0.20, 0.15),
        Vec3::new(0.66, 0.33, 0.22),
        Vec3::new(0.44, 0.27, 0.20),
        Vec3::new(0.55, 0.30, 0.25),
        Vec3::new(0.62, 0.26, 0.14),
    ];
    let mortar_col = Vec3::new(0.60, 0.59, 0.56);
    build_maps(size, move |u, v| {
        // Brick coordinates, measured in row heights.
        let ry = v * rows;
        let row = ry.floor();
        let offset = if (row as i32) % 2 == 1 { 0.5 } else { 0.0 };
        let rx = u * cols + offset;
        let col = rx.floor();
        let col_id = (col as i32).rem_euclid(BRICKS_PER_ROW as i32);
        let row_id = (row as i32).rem_euclid(BRICK_ROWS as i32);
        // Position inside the brick in row-height units (bricks are
        // rows/cols = 2 row heights wide).
        let brick_w = rows / cols;
        let lx = (rx - col) * brick_w;
        let ly = ry - row;
        let dx = lx.min(brick_w - lx);
        let dy = ly.min(1.0 - ly);
        // Rounded-rectangle distance from the brick outline, capped at the
        // end of the bevel.
        let reach = groove + bevel;
        let q = Vec2::new((reach - dx).max(0.0), (reach - dy).max(0.0));
        let edge = reach - q.length();
        let slope = smoothstep(groove, reach, edge);

        let id = (row_id * BRICKS_PER_ROW as i32 + col_id) as u32;
        let r0 = hash3(col_id, row_id, 11);
        let r1 = hash3(col_id, row_id, 23);
        let r2 = hash3(col_id, row_id, 37);
        // Brick face: base level, a slight tilt and noise roughness.
        let tilt = (r1 - 0.5) * 0.06 * (lx / brick_w - 0.5) + (r2 - 0.5) * 0.06 * (ly - 0.5);
        let rough = fbm(u, v, 32, 7 + id % 3) - 0.5;
        let face = 0.86 + (r0 - 0.5) * 0.08 + tilt + rough * 0.10;
        let mortar = 0.10 + (fbm(u, v, 64, 99) - 0.5) * 0.06;
        let h = mortar + (face - mortar) * slope;

        let base = palette[(hash_u32(id.wrapping_add(1)) % palette.len() as u32) as usize];
        let shade = 0.85 + 0.3 * r2 + (fbm(u, v, 32, 5) - 0.5) * 0.25;
        let brick_col = base * shade;
        let mortar_c = mortar_col * (0.9 + 0.2 * value_noise(u, v, 128, 3));
        let t = smoothstep(groove * 0.6, groove + bevel * 0.35, edge);
        (h, to_u8(mortar_c.lerp(brick_col, t)))
    })
}

/// Centre (u, v), half-width and apex height of the pyramid in [`shapes_height`].
pub const PYRAMID: (f32, f32, f32) = (0.3, 0.5, 0.18);
/// Centre (u, v) and radius of the hemisphere in [`shapes_height`].
pub const HEMISPHERE: (f32, f32, f32) = (0.72, 0.5, 0.18);

/// The analytic height of [`shapes_height`] at (u, v): 0 on the base, a
/// square pyramid with apex 1.0 and a hemisphere with top 1.0.
pub fn shapes_height_at(u: f32, v: f32) -> f32 {
    let (pu, pv, ph) = PYRAMID;
    let pyramid = (1.0 - (u - pu).abs().max((v - pv).abs()) / ph).max(0.0);
    let (hu, hv, r) = HEMISPHERE;
    let d2 = (u - hu).powi(2) + (v - hv).powi(2);
    let dome = if d2 < r * r {
        (r * r - d2).sqrt() / r
    } else {
        0.0
    };
    pyramid.max(dome)
}

/// The survey's Fig. 4 height field: on a flat base at 0, a square pyramid
/// (centre u = 0.3, v = 0.5, half-width 0.18, apex 1.0) and a hemisphere
/// (centre u = 0.72, v = 0.5, radius 0.18, height sqrt(r² − d²)/r), sampled at
/// texel centres.
pub fn shapes_height(size: u32) -> HeightMap {
    let size = size.max(1);
    HeightMap::from_fn(size, size, shapes_height_at)
}

/// A field of features one texel wide, which a march that samples the
/// height field between steps can step over: on a base at 0.1, walls one
/// texel thick every 32 texels (height 0.8 along v, 0.6 along u, each
/// broken by a gap 8 texels long every 32), and a needle of height 1, a
/// single texel, at the middle of every 16×16 block.
pub fn spikes_height(size: u32) -> HeightMap {
    let size = size.max(1);
    let values = (0..size * size)
        .map(|i| {
            let (x, y) = (i % size, i / size);
            let gap = |t: u32| (12..20).contains(&(t % 32));
            if x % 16 == 8 && y % 16 == 8 {
                1.0
            } else if x.is_multiple_of(32) && !gap(y) {
                0.8
            } else if y.is_multiple_of(32) && !gap(x) {
                0.6
            } else {
                0.1
            }
        })
        .collect();
    HeightMap::new(size, size, values)
}

/// A colourful UV-debug pattern: `cells × cells` checker whose hue runs with
/// u and whose saturation runs with v (so orientation and distortion are
/// visible), alternating light and dark cells, thin dark grid lines at cell
/// borders and a white mark in the top-left corner of cell (0, 0).
pub fn checker(size: u32, cells: u32) -> RgbaImage {
    let cells = cells.max(1);
    let size_f = size.max(1) as f32;
    let cell = 1.0 / cells as f32;
    // Line half-width: 3 % of a cell, but at least half a texel.
    let line = (cell * 0.03).max(0.5 / size_f);
    build_maps(size, move |u, v| {
        let (cu, cv) = (u * cells as f32, v * cells as f32);
        let (i, j) = (cu.floor(), cv.floor());
        let (fu, fv) = (cu - i, cv - j);
        let hue = (i + 0.5) / cells as f32;
        let sat = 0.45 + 0.5 * (j + 0.5) / cells as f32;
        let dark = (i as i32 + j as i32) % 2 == 1;
        let val = if dark { 0.55 } else { 0.95 };
        let mut c = hsv(hue, sat, val);
        let du = fu.min(1.0 - fu) * cell;
        let dv = fv.min(1.0 - fv) * cell;
        if du < line || dv < line {
            c = Vec3::splat(0.08);
        } else if i == 0.0 && j == 0.0 && fu < 0.3 && fv < 0.3 {
            c = Vec3::ONE;
        }
        (0.0, to_u8(c))
    })
    .1
}

/// Grey paving tiles for large ground planes: `cells × cells` tiles of
/// slightly varying grey with darker joints.
pub fn grey_tiles(size: u32, cells: u32) -> RgbaImage {
    let cells = cells.max(1);
    let line = (0.02f32).max(0.5 * cells as f32 / size.max(1) as f32);
    build_maps(size, move |u, v| {
        let (cu, cv) = (u * cells as f32, v * cells as f32);
        let (i, j) = (cu.floor() as i32, cv.floor() as i32);
        let (fu, fv) = (cu.fract(), cv.fract());
        let joint = fu.min(1.0 - fu) < line || fv.min(1.0 - fv) < line;
        let g = if joint {
            0.30
        } else {
            0.50 + (hash3(i, j, 71) - 0.5) * 0.08 + (value_noise(u, v, 64, 5) - 0.5) * 0.06
        };
        (0.0, to_u8(Vec3::splat(g)))
    })
    .1
}

/// HSV (all in [0, 1]) to RGB.
fn hsv(h: f32, s: f32, v: f32) -> Vec3 {
    let k = |n: f32| {
        let k = (n + h * 6.0) % 6.0;
        v - v * s * (k.min(4.0 - k).clamp(0.0, 1.0))
    };
    Vec3::new(k(5.0), k(3.0), k(1.0))
}

/// A scene file's `procedural` material (one of
/// `scene_file::PROCEDURAL_NAMES`) at `size`² texels: its height map, where
/// it has one, and its base colour; `None` for another name.
pub fn material_maps(name: &str, size: u32) -> Option<(Option<HeightMap>, RgbaImage)> {
    Some(match name {
        "bricks" => {
            let (h, c) = brick_wall(size);
            (Some(h), c)
        }
        // 16 checker cells for `shapes`, as the built-in scene; 8 for
        // `checker`; 4 tiles a side.
        "shapes" => (Some(shapes_height(size)), checker(size, 16)),
        "spikes" => (Some(spikes_height(size)), checker(size, 8)),
        "checker" => (None, checker(size, 8)),
        "tiles" => (None, grey_tiles(size, 4)),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spikes_are_one_texel_wide() {
        let h = spikes_height(64);
        let at = |x: i64, y: i64| h.texel_wrapped(x, y);
        // A needle: one texel at 1 with the base around it.
        assert_eq!(at(8, 8), 1.0);
        assert_eq!(
            (at(7, 8), at(9, 8), at(8, 7), at(8, 9)),
            (0.1, 0.1, 0.1, 0.1)
        );
        // Walls one texel thick, and their gaps.
        assert_eq!((at(31, 4), at(32, 4), at(33, 4)), (0.1, 0.8, 0.1));
        assert_eq!((at(4, 31), at(4, 32), at(4, 33)), (0.1, 0.6, 0.1));
        assert_eq!(at(32, 44), 0.1);
        let needles = h.values.iter().filter(|&&v| v == 1.0).count();
        assert_eq!(needles, 16);
    }

    /// Checks winding against normals and the tangent frame against the UV
    /// derivatives of every non-degenerate triangle.
    fn check_frames(m: &Mesh, what: &str) {
        m.validate().unwrap();
        assert_eq!(m.tangents.len(), m.positions.len(), "{what}: tangents");
        let mut checked = 0;
        for tri in m.indices.chunks_exact(3) {
            let p: Vec<Vec3> = tri
                .iter()
                .map(|&i| Vec3::from(m.positions[i as usize]))
                .collect();
            let uv: Vec<Vec2> = tri.iter().map(|&i| Vec2::from(m.uvs[i as usize])).collect();
            let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
            let face = e1.cross(e2);
            if face.length() < 1e-9 {
                continue;
            }
            let (d1, d2) = (uv[1] - uv[0], uv[2] - uv[0]);
            let det = d1.x * d2.y - d1.y * d2.x;
            if det.abs() < 1e-12 {
                continue;
            }
            let dpdu = (e1 * d2.y - e2 * d1.y) / det;
            let dpdv = (e2 * d1.x - e1 * d2.x) / det;
            for &i in tri {
                let n = Vec3::from(m.normals[i as usize]);
                let t = m.tangents[i as usize];
                let (t3, w) = (Vec3::new(t[0], t[1], t[2]), t[3]);
                assert!((n.length() - 1.0).abs() < 1e-4, "{what}: normal not unit");
                assert!(
                    n.dot(face) > 0.0,
                    "{what}: winding disagrees with normal at {i}"
                );
                assert!(t3.dot(dpdu) > 0.0, "{what}: tangent against dP/du at {i}");
                assert!(n.cross(t3).dot(dpdv) * w < 0.0, "{what}: handedness at {i}");
            }
            checked += 1;
        }
        assert!(checked > 0, "{what}: no triangles checked");
    }

    #[test]
    fn meshes_have_consistent_frames() {
        check_frames(&quad(2.0, 1.0, 3.0), "quad");
        check_frames(&grid(2.0, 1.0, 4, 3), "grid");
        check_frames(&uv_sphere(1.0, 16, 8), "sphere");
        check_frames(&torus(1.0, 0.4, 16, 8), "torus");
        check_frames(&box_mesh(Vec3::new(1.0, 2.0, 3.0)), "box");
        check_frames(&cylinder(0.5, 2.0, 12), "cylinder");
        check_frames(&cylinder(0.5, 2.0, 7), "cylinder of 7");
        let h = shapes_height(32);
        check_frames(&displaced_grid(&h, 2.0, 2.0, 0.25), "displaced grid");
    }

    /// The analytic tangents are the frame MikkTSpace computes from the same
    /// UVs (the renderer's fallback), on every vertex a triangle uses.
    #[test]
    fn analytic_tangents_agree_with_mikktspace() {
        let meshes = [
            ("quad", quad(2.0, 2.0, 1.0)),
            ("grid", grid(2.0, 1.0, 5, 3)),
            ("sphere", uv_sphere(1.0, 32, 16)),
            ("torus", torus(1.0, 0.4, 32, 16)),
            ("box", box_mesh(Vec3::new(1.0, 2.0, 3.0))),
            ("cylinder", cylinder(0.5, 2.0, 16)),
            (
                "displaced grid",
                displaced_grid(&shapes_height(32), 2.0, 2.0, 0.25),
            ),
        ];
        for (name, m) in meshes {
            let mut mikk = m.clone();
            mikk.tangents.clear();
            crate::scene::tangents::generate(&mut mikk);
            assert_eq!(mikk.vertex_count(), m.vertex_count(), "{name}: split");
            for &i in &m.indices {
                let (a, b) = (m.tangents[i as usize], mikk.tangents[i as usize]);
                let cos = Vec3::new(a[0], a[1], a[2]).dot(Vec3::new(b[0], b[1], b[2]));
                assert!(cos > 0.99, "{name} vertex {i}: {a:?} vs {b:?}");
                assert_eq!(a[3], b[3], "{name} vertex {i}");
            }
        }
    }

    #[test]
    fn closed_meshes_are_outward() {
        // Normals point away from the centre and faces agree with them.
        for (m, name) in [
            (uv_sphere(1.0, 12, 6), "sphere"),
            (box_mesh(Vec3::splat(2.0)), "box"),
            (cylinder(1.0, 2.0, 12), "cylinder"),
        ] {
            for (p, n) in m.positions.iter().zip(&m.normals) {
                assert!(Vec3::from(*p).dot(Vec3::from(*n)) > 0.0, "{name}");
            }
        }
        assert_eq!(box_mesh(Vec3::ONE).vertex_count(), 24);
    }

    #[test]
    fn quad_and_grid_follow_uv_convention() {
        let q = quad(2.0, 2.0, 1.0);
        for (p, uv) in q.positions.iter().zip(&q.uvs) {
            assert_eq!(uv[0], if p[0] < 0.0 { 0.0 } else { 1.0 });
            assert_eq!(uv[1], if p[1] > 0.0 { 0.0 } else { 1.0 });
        }
        let g = grid(2.0, 2.0, 4, 2);
        assert_eq!(g.vertex_count(), 15);
        assert_eq!(g.indices.len(), 4 * 2 * 6);
    }

    #[test]
    fn displaced_grid_matches_heights() {
        let h = shapes_height(64);
        let m = displaced_grid(&h, 2.0, 2.0, 0.25);
        assert!(m.vertex_count() >= (h.width * h.height) as usize);
        assert_eq!(m.vertex_count(), 65 * 65);
        let zmax = m.positions.iter().map(|p| p[2]).fold(0.0, f32::max);
        assert!(zmax > 0.25 * 0.9 && zmax <= 0.25 + 1e-6, "{zmax}");
        // Corners lie on the flat base with an upright normal.
        assert_eq!(m.positions[0][2], 0.0);
        assert!((Vec3::from(m.normals[0]) - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn shapes_heights() {
        assert!((shapes_height_at(PYRAMID.0, PYRAMID.1) - 1.0).abs() < 1e-6);
        assert!((shapes_height_at(HEMISPHERE.0, HEMISPHERE.1) - 1.0).abs() < 1e-6);
        for (u, v) in [
            (0.02, 0.02),
            (0.5, 0.5),
            (0.95, 0.9),
            (0.3, 0.1),
            (0.72, 0.85),
        ] {
            assert_eq!(shapes_height_at(u, v), 0.0, "base at ({u}, {v})");
        }
        // Halfway up the pyramid's side and the dome's profile.
        assert!((shapes_height_at(0.3 + 0.09, 0.5) - 0.5).abs() < 1e-5);
        let d = 0.18 * 0.6;
        assert!((shapes_height_at(0.72 + d, 0.5) - 0.8).abs() < 1e-5);
        let map = shapes_height(256);
        let max = map.values.iter().cloned().fold(0.0, f32::max);
        let min = map.values.iter().cloned().fold(1.0, f32::min);
        assert!(max > 0.98 && max <= 1.0, "{max}");
        assert_eq!(min, 0.0);
    }

    #[test]
    fn brick_wall_is_deterministic_and_tiles() {
        let (h, c) = brick_wall(128);
        let (h2, c2) = brick_wall(128);
        assert_eq!(h, h2);
        assert_eq!(c, c2);
        assert_eq!((c.width(), c.height()), (128, 128));
        let (lo, hi) = h
            .values
            .iter()
            .fold((1.0f32, 0.0f32), |(a, b), &x| (a.min(x), b.max(x)));
        assert!(lo < 0.2 && hi > 0.8, "range {lo}..{hi}");
        // Mortar between rows (v = 0 row boundary) is low, brick centres high.
        assert!(h.sample_bilinear(0.13, 0.0) < 0.2);
        assert!(h.sample_bilinear(0.125, 0.0625) > 0.7);
        // Seamless: opposite edges are as similar as neighbouring rows.
        let n = h.width as usize;
        let row = |y: usize| &h.values[y * n..(y + 1) * n];
        let diff = |a: &[f32], b: &[f32]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum::<f32>();
        assert!(diff(row(0), row(n - 1)) < 2.0 * diff(row(0), row(1)) + 1.0);
        // Bricks are reddish, mortar greyish.
        let px = c.get_pixel(16, 8).0;
        assert!(px[0] > px[2] + 20, "{px:?}");
    }

    #[test]
    fn checker_is_colourful() {
        let img = checker(64, 8);
        assert_eq!((img.width(), img.height()), (64, 64));
        let mut colours: Vec<[u8; 4]> = img.pixels().map(|p| p.0).collect();
        colours.sort();
        colours.dedup();
        assert!(colours.len() > 16);
        let t = grey_tiles(64, 4);
        assert!(t.pixels().all(|p| p.0[0] == p.0[1] && p.0[1] == p.0[2]));
    }

    #[test]
    fn append_transformed_moves_and_keeps_frames() {
        let mut dst = Mesh::default();
        let b = box_mesh(Vec3::ONE);
        append_transformed(&mut dst, &b, Mat4::from_translation(Vec3::X * 5.0));
        append_transformed(
            &mut dst,
            &b,
            Mat4::from_rotation_y(0.7) * Mat4::from_scale(Vec3::new(2.0, 3.0, 1.0)),
        );
        append_transformed(&mut dst, &b, Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)));
        assert_eq!(dst.vertex_count(), 72);
        check_frames(&dst, "merged");
    }
}
