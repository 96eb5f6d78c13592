//! Caster clusters: a mesh's triangles regrouped by place, so that a shadow
//! map draws only the clusters inside its own frustum.
//!
//! The triangles are split in two at the median centroid along the widest
//! axis, again and again, until each part holds at most
//! [`CLUSTER_TRIANGLES`] (a k-d tree's leaves); each leaf is one cluster
//! with its bounding box. Leaves in tree order lie near their neighbours,
//! so a map that keeps most of them still draws in few calls. The order
//! only serves depth-only passes, whose result (the nearest depth) does not
//! depend on the order triangles arrive in; the forward pass keeps the
//! mesh's own.
//!
//! Cost: one more index buffer the size of the mesh's, built once at upload
//! in O(n log n).

use super::{Aabb, Mesh};
use glam::{Mat4, Vec3};

/// Triangles per cluster: small enough that a split's frustum drops most
/// of what it does not see, large enough that a cull is a few hundred box
/// tests and a draw a few calls.
pub const CLUSTER_TRIANGLES: usize = 16;

/// One run of a [`Clustered`] mesh's indices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cluster {
    /// Its first index in [`Clustered::indices`].
    pub first: u32,
    /// Its number of indices (3 per triangle).
    pub count: u32,
    /// The box of its vertices, in the mesh's own space.
    pub bounds: Aabb,
}

/// A mesh's indices in cluster order, and its clusters.
#[derive(Clone, Debug, Default)]
pub struct Clustered {
    pub indices: Vec<u32>,
    pub clusters: Vec<Cluster>,
}

/// A triangle's indices and its centroid.
type Placed = ([u32; 3], Vec3);

/// Regroups `mesh`'s triangles into clusters of neighbours.
pub fn cluster(mesh: &Mesh) -> Clustered {
    let position = |i: u32| Vec3::from(mesh.positions[i as usize]);
    let mut triangles: Vec<Placed> = mesh
        .indices
        .chunks_exact(3)
        .map(|t| {
            let centroid = (position(t[0]) + position(t[1]) + position(t[2])) / 3.0;
            ([t[0], t[1], t[2]], centroid)
        })
        .collect();
    let mut out = Clustered::default();
    split(&mut triangles, &mut |leaf| {
        let first = out.indices.len() as u32;
        let mut b = Aabb::EMPTY;
        for (t, _) in leaf.iter() {
            for &i in t {
                b.grow(position(i));
            }
            out.indices.extend_from_slice(t);
        }
        out.clusters.push(Cluster {
            first,
            count: (leaf.len() * 3) as u32,
            bounds: b,
        });
    });
    out
}

/// Hands `leaf` the parts of `triangles` (with their centroids) of at most
/// [`CLUSTER_TRIANGLES`], halving at the median along the centroids' widest
/// axis.
fn split(triangles: &mut [Placed], leaf: &mut dyn FnMut(&[Placed])) {
    if triangles.len() <= CLUSTER_TRIANGLES {
        if !triangles.is_empty() {
            leaf(triangles);
        }
        return;
    }
    let mut b = Aabb::EMPTY;
    for (_, c) in triangles.iter() {
        b.grow(*c);
    }
    let e = b.extent();
    let axis = if e.x >= e.y && e.x >= e.z {
        0
    } else if e.y >= e.z {
        1
    } else {
        2
    };
    let mid = triangles.len() / 2;
    triangles.select_nth_unstable_by(mid, |a, b| a.1[axis].total_cmp(&b.1[axis]));
    let (low, high) = triangles.split_at_mut(mid);
    split(low, leaf);
    split(high, leaf);
}

/// The world box of a box in an instance's space: the box around its
/// transformed corners.
pub fn world_box(b: &Aabb, model_to_world: &Mat4) -> Aabb {
    let mut w = Aabb::EMPTY;
    for c in b.corners() {
        w.grow(model_to_world.transform_point3(c));
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::procedural;

    /// Many small boxes in a row, appended in a scrambled order.
    fn scattered_boxes(n: u32) -> Mesh {
        let mut m = Mesh::default();
        for i in 0..n {
            let x = ((i * 37) % n) as f32 * 3.0;
            procedural::append_transformed(
                &mut m,
                &procedural::box_mesh(Vec3::ONE),
                Mat4::from_translation(Vec3::new(x, 0.0, 0.0)),
            );
        }
        m
    }

    #[test]
    fn clusters_keep_every_triangle_once() {
        let mesh = scattered_boxes(50);
        let c = cluster(&mesh);
        let mut a: Vec<[u32; 3]> = mesh.indices.chunks(3).map(|t| [t[0], t[1], t[2]]).collect();
        let mut b: Vec<[u32; 3]> = c.indices.chunks(3).map(|t| [t[0], t[1], t[2]]).collect();
        a.sort();
        b.sort();
        assert_eq!(a, b);
        let covered: u32 = c.clusters.iter().map(|k| k.count).sum();
        assert_eq!(covered as usize, mesh.indices.len());
        for (k, next) in c.clusters.iter().zip(c.clusters.iter().skip(1)) {
            assert_eq!(k.first + k.count, next.first);
        }
    }

    #[test]
    fn clusters_are_compact_where_the_mesh_order_is_not() {
        // 50 unit boxes over 150 m, 12 triangles each: about 5 boxes a
        // cluster, so a cluster spans some 15 m, not the whole row.
        let c = cluster(&scattered_boxes(50));
        let widest = c
            .clusters
            .iter()
            .map(|k| k.bounds.extent().x)
            .fold(0f32, f32::max);
        assert!(widest < 30.0, "a cluster spans {widest} m of 150");
    }

    #[test]
    fn a_world_box_holds_the_transformed_corners() {
        let b = Aabb {
            min: Vec3::ZERO,
            max: Vec3::ONE,
        };
        let m = Mat4::from_rotation_y(0.5) * Mat4::from_translation(Vec3::X * 4.0);
        let w = world_box(&b, &m);
        for c in b.corners() {
            let p = m.transform_point3(c);
            assert!(p.cmpge(w.min - 1e-5).all() && p.cmple(w.max + 1e-5).all());
        }
        assert!((w.extent().y - 1.0).abs() < 1e-5);
    }
}
