//! Per-vertex quadrics for `relief-curved` (Oliveira & Policarpo 2005):
//! texmap's own fit ([`texmap::scene::curvature::fit`]) of z = a·x² + b·y²
//! in each vertex's tangent frame, stored in the mesh as
//! [`ATTRIBUTE_CURVATURE`].
//!
//! Meshes drawn with a `relief-curved` material get the attribute when they
//! load: [`crate::TexmapPlugin`] fits it on Bevy's async compute pool (the mesh
//! needs its CPU copy, `RenderAssetUsages::MAIN_WORLD`), or a scene calls
//! [`add_curvature`] itself. The material's pipeline reads the attribute in
//! place of the mesh's second UV set (`uv_b`), so a `relief-curved` mesh
//! cannot use one; a mesh without the attribute draws as `relief`.

use crate::material::TexmapMaterial;
use crate::technique::Technique;
use bevy::asset::{AssetId, Assets};
use bevy::log::{error, info};
use bevy::mesh::{Indices, Mesh, Mesh3d, MeshVertexAttribute, VertexAttributeValues};
use bevy::pbr::MeshMaterial3d;
use bevy::prelude::{Query, Res, ResMut, Resource};
use bevy::render::render_resource::VertexFormat;
use bevy::tasks::{block_on, futures_lite::future, AsyncComputeTaskPool, Task};

/// The quadric (a, b) of each vertex, in 1 / model units (a sphere of
/// radius R has a = b = −1 / (2R)).
pub const ATTRIBUTE_CURVATURE: MeshVertexAttribute =
    MeshVertexAttribute::new("Texmap_Curvature", 0x7e3a_c0de, VertexFormat::Float32x2);

/// Fits the quadrics of `mesh` and stores them as [`ATTRIBUTE_CURVATURE`],
/// generating tangents first where it has none (the quadrics live in the
/// tangent frame the shader sees).
pub fn add_curvature(mesh: &mut Mesh) -> Result<(), String> {
    let curvature = fit_with_tangents(mesh)?;
    mesh.insert_attribute(ATTRIBUTE_CURVATURE, curvature);
    Ok(())
}

/// The quadrics of `mesh`, generating its tangents first where it has none.
fn fit_with_tangents(mesh: &mut Mesh) -> Result<Vec<[f32; 2]>, String> {
    for a in [
        Mesh::ATTRIBUTE_POSITION,
        Mesh::ATTRIBUTE_NORMAL,
        Mesh::ATTRIBUTE_UV_0,
    ] {
        match mesh.try_contains_attribute(a.id) {
            Ok(true) => {}
            Ok(false) => return Err(format!("relief-curved needs the mesh's {}", a.name)),
            Err(_) => return Err(NO_CPU_COPY.into()),
        }
    }
    if !mesh.contains_attribute(Mesh::ATTRIBUTE_TANGENT) {
        mesh.generate_tangents()
            .map_err(|e| format!("relief-curved needs tangents: {e}"))?;
    }
    fit(mesh)
}

const NO_CPU_COPY: &str =
    "relief-curved needs the mesh's CPU copy (load it with RenderAssetUsages::MAIN_WORLD)";

/// The quadrics of a mesh with positions, normals, UVs and tangents.
pub fn fit(mesh: &Mesh) -> Result<Vec<[f32; 2]>, String> {
    let m = texmap_mesh(mesh)?;
    Ok(texmap::scene::curvature::fit(&m))
}

fn texmap_mesh(mesh: &Mesh) -> Result<texmap::scene::Mesh, String> {
    let f3 = |a: &MeshVertexAttribute| match mesh.attribute(a.id) {
        Some(VertexAttributeValues::Float32x3(v)) => Ok(v.clone()),
        _ => Err(format!(
            "relief-curved needs the mesh's {} (3 floats)",
            a.name
        )),
    };
    let positions = f3(&Mesh::ATTRIBUTE_POSITION)?;
    let normals = f3(&Mesh::ATTRIBUTE_NORMAL)?;
    let uvs = match mesh.attribute(Mesh::ATTRIBUTE_UV_0) {
        Some(VertexAttributeValues::Float32x2(v)) => v.clone(),
        _ => return Err("relief-curved needs the mesh's UVs".into()),
    };
    let tangents = match mesh.attribute(Mesh::ATTRIBUTE_TANGENT) {
        Some(VertexAttributeValues::Float32x4(v)) => v.clone(),
        _ => return Err("relief-curved needs the mesh's tangents".into()),
    };
    let indices = match mesh.indices() {
        Some(Indices::U16(i)) => i.iter().map(|&i| u32::from(i)).collect(),
        Some(Indices::U32(i)) => i.clone(),
        None => (0..positions.len() as u32).collect(),
    };
    let m = texmap::scene::Mesh {
        positions,
        normals,
        uvs,
        tangents,
        curvatures: Vec::new(),
        indices,
    };
    m.validate().map_err(|e| e.to_string())?;
    Ok(m)
}

/// What a fit makes: the quadrics, and the tangents it generated first
/// where the mesh had none.
struct Fitted {
    curvature: Vec<[f32; 2]>,
    tangents: Option<VertexAttributeValues>,
}

type Fit = Task<Result<Fitted, String>>;

/// Fits in flight, and meshes that could not be fitted.
#[derive(Resource, Default)]
pub struct CurvatureFits {
    running: Vec<(AssetId<Mesh>, Fit)>,
    failed: Vec<AssetId<Mesh>>,
}

impl CurvatureFits {
    /// Whether any fit is still running.
    pub fn busy(&self) -> bool {
        !self.running.is_empty()
    }
}

/// Starts a fit for every mesh drawn with a `relief-curved` material that
/// has no quadrics yet.
pub(crate) fn start_fits(
    drawn: Query<(&Mesh3d, &MeshMaterial3d<TexmapMaterial>)>,
    materials: Res<Assets<TexmapMaterial>>,
    meshes: Res<Assets<Mesh>>,
    mut fits: ResMut<CurvatureFits>,
) {
    for (mesh, material) in &drawn {
        let curved = materials
            .get(&material.0)
            .is_some_and(|m| m.extension.technique == Technique::ReliefCurved);
        let id = mesh.0.id();
        if !curved || fits.failed.contains(&id) || fits.running.iter().any(|r| r.0 == id) {
            continue;
        }
        let Some(m) = meshes.get(id) else { continue };
        match m.try_contains_attribute(ATTRIBUTE_CURVATURE.id) {
            Ok(false) => {}
            Ok(true) => continue,
            Err(_) => {
                error!("texmap: {NO_CPU_COPY}");
                fits.failed.push(id);
                continue;
            }
        }
        let mut copy = m.clone();
        let task = AsyncComputeTaskPool::get().spawn(async move {
            let start = std::time::Instant::now();
            let had_tangents = copy.contains_attribute(Mesh::ATTRIBUTE_TANGENT);
            let curvature = fit_with_tangents(&mut copy)?;
            info!(
                "texmap: quadrics of {} vertices fitted in {:.2} ms",
                curvature.len(),
                1e3 * start.elapsed().as_secs_f64()
            );
            let tangents = if had_tangents {
                None
            } else {
                copy.attribute(Mesh::ATTRIBUTE_TANGENT).cloned()
            };
            Ok(Fitted {
                curvature,
                tangents,
            })
        });
        fits.running.push((id, task));
    }
}

/// Stores finished fits in their meshes, with the tangents a fit
/// generated.
pub(crate) fn finish_fits(mut meshes: ResMut<Assets<Mesh>>, mut fits: ResMut<CurvatureFits>) {
    let mut i = 0;
    while i < fits.running.len() {
        let Some(result) = block_on(future::poll_once(&mut fits.running[i].1)) else {
            i += 1;
            continue;
        };
        let (id, _) = fits.running.swap_remove(i);
        let Some(mut mesh) = meshes.get_mut(id) else {
            continue;
        };
        let stored = result.and_then(|f| {
            if f.curvature.len() != mesh.count_vertices() {
                return Err("the mesh changed while its quadrics were fitted".into());
            }
            if let Some(t) = f.tangents {
                mesh.insert_attribute(Mesh::ATTRIBUTE_TANGENT, t);
            }
            mesh.insert_attribute(ATTRIBUTE_CURVATURE, f.curvature);
            Ok(())
        });
        if let Err(e) = stored {
            error!("texmap: {e}");
            fits.failed.push(id);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::math::primitives::Sphere;
    use bevy::mesh::Meshable;

    #[test]
    fn a_sphere_bends_by_minus_one_over_twice_its_radius() {
        let mut mesh = Sphere::new(2.0).mesh().uv(64, 32);
        add_curvature(&mut mesh).unwrap();
        let Some(VertexAttributeValues::Float32x2(c)) = mesh.attribute(ATTRIBUTE_CURVATURE) else {
            panic!("no curvature attribute");
        };
        let Some(VertexAttributeValues::Float32x3(p)) = mesh.attribute(Mesh::ATTRIBUTE_POSITION)
        else {
            panic!("no positions");
        };
        // Away from the poles (on z), where the lattice is regular.
        let mid: Vec<&[f32; 2]> = c
            .iter()
            .zip(p)
            .filter(|(_, p)| p[2].abs() < 1.0)
            .map(|(c, _)| c)
            .collect();
        assert!(!mid.is_empty());
        for c in mid {
            assert!(
                (c[0] + 0.25).abs() < 0.02 && (c[1] + 0.25).abs() < 0.02,
                "{c:?}"
            );
        }
    }

    #[test]
    fn a_mesh_without_normals_is_a_one_line_error() {
        let mut mesh = Sphere::new(1.0).mesh().uv(8, 4);
        mesh.remove_attribute(Mesh::ATTRIBUTE_NORMAL);
        let e = add_curvature(&mut mesh).unwrap_err();
        assert!(e.contains("Vertex_Normal") && !e.contains('\n'), "{e}");
    }
}
