//! MikkTSpace tangent generation.
//!
//! [`generate`] fills [`Mesh::tangents`] with one `[x, y, z, w]` per vertex:
//! xyz is a unit tangent (the direction of +U on the surface, orthogonal to
//! the vertex normal) and w = ±1 is the handedness, in the glTF convention
//! `bitangent = cross(normal, tangent.xyz) * w`.
//!
//! The bitangent points to the *top* of the texture image, where a glTF
//! normal map's green channel points: against dP/dv, since glTF's v grows
//! downwards. MikkTSpace's own sign makes the bitangent follow +v, so its w is
//! negated here (as three.js does with `negateSign`): a quad facing +Z with
//! u along +x and v along -y gets tangent +X, w = +1. This reproduces the
//! tangents Khronos supplies in NormalTangentMirrorTest corner for corner
//! (checked by a test in `gltf_import`).
//!
//! MikkTSpace produces one tangent per face corner. Corners that share a
//! vertex normally agree; they disagree where the UV mapping is mirrored (a
//! mirrored seam whose two sides share vertices), and there the vertex is
//! split: every distinct tangent gets its own copy of the vertex (position,
//! normal and UV duplicated, indices remapped), so both sides of the seam keep
//! their own handedness.
//!
//! The result never holds NaN or non-unit tangents. Where MikkTSpace has no
//! answer (degenerate triangles with no usable neighbour, zero-area or all-zero
//! UVs, zero normals), the tangent falls back to a vector orthogonal to the
//! normal with w = 1.

use super::Mesh;
use bevy_mikktspace::{Geometry, TangentSpace};
use glam::Vec3;
use std::collections::HashMap;

/// Two corner tangents closer than this (cosine) count as the same.
const SAME_TANGENT_COS: f32 = 0.9999;

/// Generates MikkTSpace tangents for an indexed triangle list, splitting
/// vertices whose corners get different tangents (mirrored UV seams).
///
/// A trailing partial triangle (index count not a multiple of 3) is ignored.
/// If an index is out of range, no tangents are generated from the geometry:
/// every vertex gets the fallback tangent (the mesh is invalid anyway and
/// [`Mesh::validate`] will say so).
pub fn generate(mesh: &mut Mesh) {
    let n = mesh.positions.len();
    let face_count = mesh.indices.len() / 3;
    let corners = face_count * 3;
    let indices_ok = mesh.indices[..corners].iter().all(|&i| (i as usize) < n);
    if face_count == 0 || !indices_ok {
        mesh.tangents = (0..n).map(|v| fallback(vertex_normal(mesh, v))).collect();
        return;
    }

    // MikkTSpace, one result per corner. The crate is a careful port, but a
    // panic inside it must not take the caller down: treat it as "no answer".
    let raw = {
        let mut geo = MikkGeometry {
            mesh: &*mesh,
            corners: vec![None; corners],
        };
        let ok = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            bevy_mikktspace::generate_tangents(&mut geo).is_ok()
        }))
        .unwrap_or(false);
        if ok {
            geo.corners
        } else {
            log::warn!("MikkTSpace failed; using fallback tangents");
            vec![None; corners]
        }
    };

    // Clean every corner's tangent against its vertex normal. `None` means
    // MikkTSpace gave nothing usable for the corner.
    let corner_tangents: Vec<Option<[f32; 4]>> = (0..corners)
        .map(|c| {
            let v = mesh.indices[c] as usize;
            raw[c].and_then(|t| orthonormalize(t, vertex_normal(mesh, v)))
        })
        .collect();

    // Splitting needs every attribute array to be per vertex; on an
    // inconsistent mesh keep the first tangent of each vertex instead.
    let can_split = mesh.normals.len() == n && mesh.uvs.len() == n;

    // First pass: the first real tangent of a vertex stays in its slot; a
    // differing one gets a new vertex.
    let mut slot: Vec<Option<[f32; 4]>> = vec![None; n];
    let mut copies: HashMap<u32, Vec<([f32; 4], u32)>> = HashMap::new();
    let mut new_tangents: Vec<[f32; 4]> = Vec::new();
    for (c, t) in corner_tangents.iter().enumerate() {
        let Some(t) = *t else { continue };
        let v = mesh.indices[c];
        match slot[v as usize] {
            None => slot[v as usize] = Some(t),
            Some(first) if same(first, t) => {}
            Some(_) if !can_split => {}
            Some(_) => {
                let list = copies.entry(v).or_default();
                if let Some(&(_, idx)) = list.iter().find(|(u, _)| same(*u, t)) {
                    mesh.indices[c] = idx;
                    continue;
                }
                let new_index = mesh.positions.len();
                if new_index >= u32::MAX as usize {
                    continue; // cannot address another vertex: keep the first
                }
                let new_index = new_index as u32;
                let vi = v as usize;
                mesh.positions.push(mesh.positions[vi]);
                mesh.normals.push(mesh.normals[vi]);
                mesh.uvs.push(mesh.uvs[vi]);
                new_tangents.push(t);
                list.push((t, new_index));
                mesh.indices[c] = new_index;
            }
        }
    }

    // Vertices MikkTSpace gave nothing for (degenerate triangles without
    // neighbours, unreferenced vertices) get the fallback; corners without an
    // answer simply use their vertex's tangent.
    let mut tangents: Vec<[f32; 4]> = Vec::with_capacity(mesh.positions.len());
    for (v, t) in slot.iter().enumerate() {
        tangents.push(t.unwrap_or_else(|| fallback(vertex_normal(mesh, v))));
    }
    tangents.extend(new_tangents);
    debug_assert_eq!(tangents.len(), mesh.positions.len());
    mesh.tangents = tangents;
}

/// Feeds a mesh to MikkTSpace and collects its per-corner answers.
struct MikkGeometry<'a> {
    mesh: &'a Mesh,
    corners: Vec<Option<[f32; 4]>>,
}

impl MikkGeometry<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.mesh.indices[face * 3 + vert] as usize
    }
}

/// Replaces non-finite components with 0 so MikkTSpace only sees finite data.
fn finite<const N: usize>(a: [f32; N]) -> [f32; N] {
    a.map(|x| if x.is_finite() { x } else { 0.0 })
}

impl Geometry for MikkGeometry<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.indices.len() / 3
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        finite(self.mesh.positions[self.vertex(face, vert)])
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        finite(
            self.mesh
                .normals
                .get(self.vertex(face, vert))
                .copied()
                .unwrap_or_default(),
        )
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        finite(
            self.mesh
                .uvs
                .get(self.vertex(face, vert))
                .copied()
                .unwrap_or_default(),
        )
    }

    fn set_tangent(&mut self, tangent_space: Option<TangentSpace>, face: usize, vert: usize) {
        if let Some(slot) = self.corners.get_mut(face * 3 + vert) {
            // Negated sign: glTF's v runs down the image (see the module docs).
            *slot = tangent_space.map(|t| {
                let [x, y, z, w] = t.tangent_encoded();
                [x, y, z, -w]
            });
        }
    }
}

/// The vertex's unit normal, or `None` where it is missing, zero or not finite.
fn vertex_normal(mesh: &Mesh, v: usize) -> Option<Vec3> {
    let n = Vec3::from(mesh.normals.get(v).copied()?);
    n.try_normalize()
}

/// Makes `t.xyz` a unit vector orthogonal to `normal` (Gram-Schmidt) and `w`
/// exactly ±1; `None` if nothing usable is left.
fn orthonormalize(t: [f32; 4], normal: Option<Vec3>) -> Option<[f32; 4]> {
    let mut v = Vec3::new(t[0], t[1], t[2]);
    if !v.is_finite() || !t[3].is_finite() {
        return None;
    }
    if let Some(n) = normal {
        v -= n * n.dot(v);
    }
    let v = v.normalize_or_zero();
    if v.length_squared() < 0.5 {
        return None;
    }
    let w = if t[3] < 0.0 { -1.0 } else { 1.0 };
    Some([v.x, v.y, v.z, w])
}

/// A unit vector orthogonal to `normal` with w = 1: world +X projected onto
/// the tangent plane (world +Z where the normal is close to ±X). Without a
/// usable normal, +X.
pub(crate) fn fallback(normal: Option<Vec3>) -> [f32; 4] {
    let t = match normal {
        None => Vec3::X,
        Some(n) => {
            let axis = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Z };
            (axis - n * n.dot(axis)).normalize_or(Vec3::X)
        }
    };
    [t.x, t.y, t.z, 1.0]
}

fn same(a: [f32; 4], b: [f32; 4]) -> bool {
    a[3] == b[3] && Vec3::new(a[0], a[1], a[2]).dot(Vec3::new(b[0], b[1], b[2])) > SAME_TANGENT_COS
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(uvs: [[f32; 2]; 4]) -> Mesh {
        Mesh {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
            ],
            normals: vec![[0.0, 0.0, 1.0]; 4],
            uvs: uvs.to_vec(),
            tangents: Vec::new(),
            curvatures: Vec::new(),
            indices: vec![0, 1, 2, 0, 2, 3],
        }
    }

    fn t3(t: [f32; 4]) -> Vec3 {
        Vec3::new(t[0], t[1], t[2])
    }

    /// Every tangent is finite, unit, w = ±1 and orthogonal to a usable normal.
    fn assert_sane(mesh: &Mesh) {
        assert_eq!(mesh.tangents.len(), mesh.positions.len());
        mesh.validate().unwrap();
        for (v, t) in mesh.tangents.iter().enumerate() {
            assert!(t.iter().all(|x| x.is_finite()), "vertex {v}: {t:?}");
            assert!((t3(*t).length() - 1.0).abs() < 1e-4, "vertex {v}: {t:?}");
            assert!(t[3] == 1.0 || t[3] == -1.0, "vertex {v}: {t:?}");
            if let Some(n) = vertex_normal(mesh, v) {
                assert!(n.dot(t3(*t)).abs() < 1e-4, "vertex {v}: {t:?} vs {n}");
            }
        }
    }

    /// glTF UVs on the unit quad: u along +x, v along -y (v = 0 at the top).
    const GLTF_UVS: [[f32; 2]; 4] = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
    /// The same with u mirrored.
    const MIRRORED_U: [[f32; 2]; 4] = [[1.0, 1.0], [0.0, 1.0], [0.0, 0.0], [1.0, 0.0]];

    #[test]
    fn quad_tangent_follows_u() {
        let mut m = quad(GLTF_UVS);
        generate(&mut m);
        assert_sane(&m);
        assert_eq!(m.positions.len(), 4, "no split expected");
        for t in &m.tangents {
            assert!(t3(*t).dot(Vec3::X) > 0.999, "{t:?}");
            assert_eq!(t[3], 1.0, "an unmirrored glTF mapping is right-handed");
            // bitangent = cross(n, t) * w points to the image top: -v = +Y.
            let b = Vec3::Z.cross(t3(*t)) * t[3];
            assert!(b.dot(Vec3::Y) > 0.999, "{t:?}");
        }
    }

    #[test]
    fn v_up_mapping_is_left_handed() {
        // v growing along +y mirrors the image vertically: w = -1, so the
        // bitangent still points to the image top (now -Y).
        let mut m = quad([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        generate(&mut m);
        assert_sane(&m);
        for t in &m.tangents {
            assert!(t3(*t).dot(Vec3::X) > 0.999, "{t:?}");
            assert_eq!(t[3], -1.0);
        }
    }

    #[test]
    fn mirrored_u_flips_handedness() {
        let mut a = quad(GLTF_UVS);
        let mut b = quad(MIRRORED_U);
        generate(&mut a);
        generate(&mut b);
        assert_sane(&a);
        assert_sane(&b);
        for (ta, tb) in a.tangents.iter().zip(&b.tangents) {
            assert_eq!(ta[3], -tb[3]);
            assert!(t3(*tb).dot(Vec3::NEG_X) > 0.999, "{tb:?}");
        }
    }

    #[test]
    fn mirrored_seam_splits_shared_vertices() {
        // Two quads side by side; U runs 0→1 on the left and 1→0 on the right,
        // so the middle column of vertices is shared by both handednesses.
        let positions = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [2.0, 1.0, 0.0],
        ];
        let uvs = vec![
            [0.0, 1.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.0, 0.0],
            [1.0, 0.0],
            [0.0, 0.0],
        ];
        let mut m = Mesh {
            normals: vec![[0.0, 0.0, 1.0]; 6],
            positions,
            uvs,
            tangents: Vec::new(),
            curvatures: Vec::new(),
            indices: vec![0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4],
        };
        generate(&mut m);
        assert_sane(&m);
        assert_eq!(m.positions.len(), 8, "the two seam vertices split");
        for (f, tri) in m.indices.chunks(3).enumerate() {
            let want = if f < 2 { 1.0 } else { -1.0 };
            for &i in tri {
                let t = m.tangents[i as usize];
                assert_eq!(t[3], want, "face {f} vertex {i}");
                assert!(
                    t3(t).dot(Vec3::X * want) > 0.999,
                    "face {f} vertex {i}: {t:?}"
                );
            }
        }
        // Split copies keep the attributes of their original.
        for (c, &i) in m.indices.iter().enumerate() {
            let orig = [0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4][c];
            assert_eq!(m.positions[i as usize], m.positions[orig]);
            assert_eq!(m.uvs[i as usize], m.uvs[orig]);
        }
    }

    #[test]
    fn zero_uvs_give_finite_unit_tangents() {
        let mut m = quad([[0.0; 2]; 4]);
        generate(&mut m);
        assert_sane(&m);
    }

    #[test]
    fn degenerate_triangles_give_finite_unit_tangents() {
        // Collinear positions, repeated indices, and a normal that is zero.
        let mut m = Mesh {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [2.0, 0.0, 0.0],
                [5.0, 5.0, 5.0],
            ],
            normals: vec![
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 0.0, 2.0],
            ],
            uvs: vec![[0.0, 0.0], [0.5, 0.5], [1.0, 1.0], [0.3, 0.3]],
            tangents: Vec::new(),
            curvatures: Vec::new(),
            indices: vec![0, 1, 2, 3, 3, 3, 0, 0, 1],
        };
        generate(&mut m);
        assert_sane(&m);
    }

    #[test]
    fn zero_normals_and_zero_uvs() {
        let mut m = quad([[0.0; 2]; 4]);
        m.normals = vec![[0.0; 3]; 4];
        generate(&mut m);
        assert_sane(&m);
    }

    #[test]
    fn non_finite_inputs_and_bad_meshes_do_not_panic() {
        let mut m = quad([[0.0, 0.0], [1.0, 0.0], [f32::NAN, 1.0], [0.0, 1.0]]);
        m.positions[1] = [f32::INFINITY, 0.0, 0.0];
        generate(&mut m);
        assert_eq!(m.tangents.len(), m.positions.len());
        assert!(m.tangents.iter().flatten().all(|x| x.is_finite()));

        let mut empty = Mesh::default();
        generate(&mut empty);
        assert!(empty.tangents.is_empty());

        let mut out_of_range = quad(GLTF_UVS);
        out_of_range.indices[4] = 99;
        generate(&mut out_of_range);
        assert_eq!(out_of_range.tangents.len(), 4);
        assert!(out_of_range
            .tangents
            .iter()
            .flatten()
            .all(|x| x.is_finite()));

        // Unreferenced vertex and a partial trailing triangle.
        let mut m = quad([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        m.positions.push([9.0, 9.0, 9.0]);
        m.normals.push([0.0, 1.0, 0.0]);
        m.uvs.push([0.0, 0.0]);
        m.indices.extend([0, 1]);
        generate(&mut m);
        assert_eq!(m.tangents.len(), 5);
        assert!(m.tangents.iter().flatten().all(|x| x.is_finite()));
    }
}
