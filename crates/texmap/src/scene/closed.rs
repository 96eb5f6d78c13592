//! Whether a mesh is a closed surface facing outward, so that a depth-only
//! pass may skip its back faces and still draw its nearest surface.
//!
//! Seen from outside every part of it, the first face a ray from a
//! directional light meets on a closed, outward-facing surface is one that
//! faces the light: the ray enters before it can leave. A depth map of such
//! a mesh holds the same surface with back faces culled (as engines do for
//! one-sided casters), for half the fill, as long as nothing clips the mesh
//! open (the sun's maps start at the nearest caster) and nothing moves its
//! faces apart (relief casters pushed along split normals). Only depth bias
//! tells the two apart: drawn two-sided, a back face just behind a steep
//! front face, with less slope-scaled bias, can win the depth test.
//!
//! A mesh counts as closed when, with vertices closer than a
//! hundred-thousandth of its size welded, every edge is crossed as often in
//! one direction as in the other (no border, one orientation throughout,
//! several faces on one edge allowed), and each connected part encloses a
//! positive volume (its faces wound counter-clockwise seen from outside).
//! Meshes with seams of split vertices (a box's faces, a cylinder's wrap)
//! pass; an open quad, a box missing a face or one face wound the other
//! way do not.
//!
//! Cost: one hash lookup per vertex and per edge, once at upload.

use super::Mesh;
use glam::Vec3;
use std::collections::HashMap;

/// Welding tolerance, a share of the mesh's largest extent.
const WELD_SHARE: f32 = 1e-5;

/// Whether `mesh` is closed and outward-facing (see the module).
pub fn is_closed(mesh: &Mesh) -> bool {
    if mesh.indices.len() < 12 {
        return false; // A closed surface needs at least four triangles.
    }
    let ids = weld(&mesh.positions);
    let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
    let mut parts = UnionFind::new(mesh.positions.len());
    for t in mesh.indices.chunks_exact(3) {
        let w = [ids[t[0] as usize], ids[t[1] as usize], ids[t[2] as usize]];
        if w[0] == w[1] || w[1] == w[2] || w[2] == w[0] {
            continue; // No area: it draws nothing.
        }
        for k in 0..3 {
            let (a, b) = (w[k], w[(k + 1) % 3]);
            *edges.entry((a.min(b), a.max(b))).or_default() += if a < b { 1 } else { -1 };
        }
        parts.join(w[0], w[1]);
        parts.join(w[0], w[2]);
    }
    if edges.is_empty() || edges.values().any(|&n| n != 0) {
        return false;
    }
    outward(mesh, &ids, &mut parts)
}

/// Each connected part's signed volume is positive.
fn outward(mesh: &Mesh, ids: &[u32], parts: &mut UnionFind) -> bool {
    let p = |i: u32| Vec3::from(mesh.positions[i as usize]);
    // Per part: an origin (its first vertex, for precision) and the volume.
    let mut volumes: HashMap<u32, (Vec3, f64)> = HashMap::new();
    for t in mesh.indices.chunks_exact(3) {
        let w = [ids[t[0] as usize], ids[t[1] as usize], ids[t[2] as usize]];
        if w[0] == w[1] || w[1] == w[2] || w[2] == w[0] {
            continue;
        }
        let part = parts.root(w[0]);
        let entry = volumes.entry(part).or_insert((p(w[0]), 0.0));
        let o = entry.0;
        let (a, b, c) = (p(w[0]) - o, p(w[1]) - o, p(w[2]) - o);
        entry.1 += f64::from(a.dot(b.cross(c)));
    }
    volumes.values().all(|&(_, v)| v > 0.0)
}

/// For each vertex, the index of the first vertex within the welding
/// tolerance of it (itself where none is).
fn weld(positions: &[[f32; 3]]) -> Vec<u32> {
    let (lo, hi) = positions.iter().fold(
        (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
        |(lo, hi), &q| (lo.min(Vec3::from(q)), hi.max(Vec3::from(q))),
    );
    let eps = ((hi - lo).max_element() * WELD_SHARE).max(f32::MIN_POSITIVE);
    let cell = |q: Vec3| ((q - lo) / eps).floor().as_ivec3();
    let mut grid: HashMap<glam::IVec3, Vec<u32>> = HashMap::new();
    let mut ids = Vec::with_capacity(positions.len());
    for (i, &q) in positions.iter().enumerate() {
        let q = Vec3::from(q);
        let c = cell(q);
        let mut found = None;
        'search: for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let key = c + glam::IVec3::new(dx, dy, dz);
                    for &j in grid.get(&key).into_iter().flatten() {
                        let d = (Vec3::from(positions[j as usize]) - q).abs();
                        if d.max_element() <= eps {
                            found = Some(j);
                            break 'search;
                        }
                    }
                }
            }
        }
        let id = found.unwrap_or_else(|| {
            grid.entry(c).or_default().push(i as u32);
            i as u32
        });
        ids.push(id);
    }
    ids
}

/// Disjoint sets of vertex indices.
struct UnionFind(Vec<u32>);

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind((0..n as u32).collect())
    }

    fn root(&mut self, mut i: u32) -> u32 {
        while self.0[i as usize] != i {
            let up = self.0[self.0[i as usize] as usize];
            self.0[i as usize] = up;
            i = up;
        }
        i
    }

    fn join(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.root(a), self.root(b));
        if ra != rb {
            self.0[ra.max(rb) as usize] = ra.min(rb);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::procedural::{append_transformed, box_mesh, cylinder, quad};
    use glam::Mat4;

    fn flipped(mut m: Mesh, triangle: usize) -> Mesh {
        m.indices.swap(3 * triangle + 1, 3 * triangle + 2);
        m
    }

    #[test]
    fn boxes_and_cylinders_are_closed() {
        assert!(is_closed(&box_mesh(Vec3::new(1.0, 2.0, 3.0))));
        assert!(is_closed(&cylinder(0.5, 4.0, 16)));
        assert!(is_closed(&cylinder(30.0, 0.1, 8)));
        // Counts that are not multiples of four too: the caps' rings lie
        // on the side's vertices.
        for segments in [3, 5, 7, 10] {
            assert!(is_closed(&cylinder(0.5, 4.0, segments)), "{segments}");
        }
        // Two boxes, apart and sharing a face's edges, as one mesh.
        let mut m = Mesh::default();
        let b = box_mesh(Vec3::ONE);
        append_transformed(&mut m, &b, Mat4::IDENTITY);
        append_transformed(&mut m, &b, Mat4::from_translation(Vec3::X));
        append_transformed(&mut m, &b, Mat4::from_translation(Vec3::new(5.0, 0.0, 0.0)));
        assert!(is_closed(&m));
    }

    #[test]
    fn open_or_inside_out_meshes_are_not() {
        assert!(!is_closed(&quad(1.0, 1.0, 1.0)));
        let b = box_mesh(Vec3::ONE);
        let mut open = b.clone();
        open.indices.truncate(open.indices.len() - 3);
        assert!(!is_closed(&open));
        // One triangle wound the other way: its edges no longer balance.
        assert!(!is_closed(&flipped(b.clone(), 4)));
        // Every triangle flipped: closed, but facing inward.
        let mut inside_out = b.clone();
        for t in 0..inside_out.indices.len() / 3 {
            inside_out = flipped(inside_out, t);
        }
        assert!(!is_closed(&inside_out));
        // An inward box beside an outward one: the whole mesh's volume is
        // positive, the inward part's is not.
        let mut mixed = Mesh::default();
        append_transformed(&mut mixed, &box_mesh(Vec3::splat(2.0)), Mat4::IDENTITY);
        let far = Mat4::from_translation(Vec3::new(9.0, 0.0, 0.0));
        append_transformed(&mut mixed, &inside_out, far);
        assert!(!is_closed(&mixed));
        assert!(!is_closed(&Mesh::default()));
    }

    /// `city`'s buildings and pillars draw one-sided in the sun's depth
    /// maps; its ground, a quad, two-sided.
    #[test]
    fn city_s_buildings_and_pillars_are_closed() {
        use crate::scene::{BuiltinParams, BuiltinScene};
        let scene = BuiltinScene::City.build(&BuiltinParams::default());
        let closed: Vec<(String, bool)> = scene
            .instances
            .iter()
            .map(|i| (scene.materials[i.material].name.clone(), is_closed(&i.mesh)))
            .collect();
        assert!(
            closed.iter().all(|(name, c)| *c == (name != "ground")),
            "{closed:?}"
        );
        assert_eq!(closed.len(), 3, "{closed:?}");
    }
}
