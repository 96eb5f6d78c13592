//! Primitives: decoding the triangle primitives of the meshes drawn into
//! [`Mesh`]es (indices, normals, UVs, tangents).

use super::buffers::{read_floats, read_indices};
use super::nodes::Walk;
use crate::scene::{tangents, Mesh};
use glam::Vec3;
use gltf::mesh::{Mode, Semantic};
use rayon::prelude::*;
use std::collections::{BTreeSet, HashMap};
use std::sync::Arc;

/// A decoded primitive and its glTF material index.
pub(super) type Built = (Arc<Mesh>, Option<usize>);

/// Decodes every primitive of every mesh that some node draws, in parallel:
/// the triangle primitives of each glTF mesh by its index, in order.
pub(super) fn decode_primitives(
    document: &gltf::Document,
    walk: &Walk,
    buffers: &[Vec<u8>],
) -> std::result::Result<HashMap<usize, Vec<Built>>, String> {
    let mesh_ids: BTreeSet<usize> = walk.draws.iter().map(|&(m, _)| m).collect();
    let jobs: Vec<(usize, usize)> = mesh_ids
        .iter()
        .filter_map(|&m| document.meshes().nth(m))
        .flat_map(|mesh| (0..mesh.primitives().count()).map(move |p| (mesh.index(), p)))
        .collect();
    let built: Vec<Option<Built>> = jobs
        .par_iter()
        .map(|&(m, p)| {
            let prim = document
                .meshes()
                .nth(m)
                .and_then(|mesh| mesh.primitives().nth(p))
                .ok_or_else(|| format!("mesh {m} primitive {p} is missing"))?;
            let mesh = build_primitive(&prim, buffers)
                .map_err(|e| format!("mesh {m} primitive {p}: {e}"))?;
            Ok(mesh.map(|mesh| (Arc::new(mesh), prim.material().index())))
        })
        .collect::<std::result::Result<_, String>>()?;
    let mut primitives: HashMap<usize, Vec<Built>> = HashMap::new();
    for (&(m, _), b) in jobs.iter().zip(built) {
        if let Some(b) = b {
            primitives.entry(m).or_default().push(b);
        }
    }
    Ok(primitives)
}

/// Builds one primitive's mesh; `None` for primitives that are skipped.
fn build_primitive(
    prim: &gltf::Primitive,
    buffers: &[Vec<u8>],
) -> std::result::Result<Option<Mesh>, String> {
    if prim.mode() != Mode::Triangles {
        log::warn!(
            "skipping a primitive of mode {:?} (only triangles are drawn)",
            prim.mode()
        );
        return Ok(None);
    }
    let pos = prim
        .get(&Semantic::Positions)
        .ok_or("no POSITION attribute")?;
    let positions = read_floats::<3>(&pos, buffers, "POSITION")?;
    let n = positions.len();
    if n > u32::MAX as usize {
        return Err(format!("{n} vertices are too many"));
    }
    let same_count = |acc: &gltf::Accessor, what: &str| {
        if acc.count() == n {
            Ok(())
        } else {
            Err(format!(
                "{what} has {} entries but POSITION has {n}",
                acc.count()
            ))
        }
    };

    let indices = match prim.indices() {
        Some(acc) => read_indices(&acc, buffers)?,
        None => (0..n as u32).collect(),
    };
    if indices.len() % 3 != 0 {
        return Err(format!(
            "{} indices is not a whole number of triangles",
            indices.len()
        ));
    }
    if let Some(&bad) = indices.iter().find(|&&i| i as usize >= n) {
        return Err(format!("index {bad} out of range for {n} vertices"));
    }

    let mut smooth: Option<Vec<[f32; 3]>> = None;
    let normals = match prim.get(&Semantic::Normals) {
        Some(acc) => {
            same_count(&acc, "NORMAL")?;
            let mut normals = read_floats::<3>(&acc, buffers, "NORMAL")?;
            for (v, nrm) in normals.iter_mut().enumerate() {
                match Vec3::from(*nrm).try_normalize() {
                    Some(u) => *nrm = u.into(),
                    // Zero normal: use the computed one for this vertex.
                    None => {
                        *nrm = smooth.get_or_insert_with(|| smooth_normals(&positions, &indices))[v]
                    }
                }
            }
            normals
        }
        None => smooth_normals(&positions, &indices),
    };
    let uvs = match prim.get(&Semantic::TexCoords(0)) {
        Some(acc) => {
            same_count(&acc, "TEXCOORD_0")?;
            read_floats::<2>(&acc, buffers, "TEXCOORD_0")?
        }
        None => vec![[0.0; 2]; n],
    };
    let supplied_tangents = match prim.get(&Semantic::Tangents) {
        Some(acc) => {
            same_count(&acc, "TANGENT")?;
            let t = read_floats::<4>(&acc, buffers, "TANGENT")?;
            Some(
                t.iter()
                    .zip(&normals)
                    .map(
                        |(t, nrm)| match Vec3::new(t[0], t[1], t[2]).try_normalize() {
                            Some(u) => [u.x, u.y, u.z, if t[3] < 0.0 { -1.0 } else { 1.0 }],
                            None => tangents::fallback(Vec3::from(*nrm).try_normalize()),
                        },
                    )
                    .collect(),
            )
        }
        None => None,
    };

    let mut mesh = Mesh {
        positions,
        normals,
        uvs,
        tangents: supplied_tangents.unwrap_or_default(),
        curvatures: Vec::new(),
        indices,
    };
    if mesh.tangents.is_empty() {
        tangents::generate(&mut mesh);
    }
    mesh.validate().map_err(|e| e.to_string())?;
    Ok(Some(mesh))
}

/// Smooth vertex normals: the area-weighted sum of the normals of the
/// triangles sharing each vertex; +Y where that sum vanishes.
fn smooth_normals(positions: &[[f32; 3]], indices: &[u32]) -> Vec<[f32; 3]> {
    let mut acc = vec![Vec3::ZERO; positions.len()];
    for tri in indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
        let (Some(&pa), Some(&pb), Some(&pc)) =
            (positions.get(a), positions.get(b), positions.get(c))
        else {
            continue;
        };
        let (pa, pb, pc) = (Vec3::from(pa), Vec3::from(pb), Vec3::from(pc));
        // |cross| is twice the area, so the sum is area-weighted.
        let n = (pb - pa).cross(pc - pa);
        if n.is_finite() {
            acc[a] += n;
            acc[b] += n;
            acc[c] += n;
        }
    }
    acc.into_iter()
        .map(|n| n.try_normalize().unwrap_or(Vec3::Y).into())
        .collect()
}
