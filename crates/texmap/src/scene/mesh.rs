//! Triangle meshes with positions, normals, UVs, tangents and quadrics.

use crate::{Error, Result};

/// An indexed triangle list. Attribute arrays all have one entry per vertex.
///
/// `tangents` hold xyz plus a handedness sign in w (glTF convention: the
/// bitangent is `cross(normal, tangent.xyz) * tangent.w`).
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    pub uvs: Vec<[f32; 2]>,
    pub tangents: Vec<[f32; 4]>,
    /// Per-vertex quadric (a, b) of curved relief mapping
    /// ([`crate::scene::curvature`]); fitted at upload where empty.
    pub curvatures: Vec<[f32; 2]>,
    pub indices: Vec<u32>,
}

impl Mesh {
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Checks that attribute arrays agree in length, indices are in range and
    /// every value is finite.
    pub fn validate(&self) -> Result<()> {
        let n = self.positions.len();
        let bad = |what: &str| Err(Error::param("mesh", what.to_string()));
        if self.normals.len() != n || self.uvs.len() != n {
            return bad("attribute arrays differ in length");
        }
        if !self.tangents.is_empty() && self.tangents.len() != n {
            return bad("tangent array differs in length");
        }
        if !self.curvatures.is_empty() && self.curvatures.len() != n {
            return bad("curvature array differs in length");
        }
        if !self.indices.len().is_multiple_of(3) {
            return bad("index count is not a multiple of 3");
        }
        if let Some(&i) = self.indices.iter().find(|&&i| i as usize >= n) {
            return bad(&format!("index {i} out of range for {n} vertices"));
        }
        let finite = self.positions.iter().flatten().all(|v| v.is_finite())
            && self.normals.iter().flatten().all(|v| v.is_finite())
            && self.uvs.iter().flatten().all(|v| v.is_finite())
            && self.tangents.iter().flatten().all(|v| v.is_finite())
            && self.curvatures.iter().flatten().all(|v| v.is_finite());
        if !finite {
            return bad("non-finite vertex attribute");
        }
        Ok(())
    }

    /// Generates tangents with MikkTSpace unless the mesh already has them.
    pub fn ensure_tangents(&mut self) {
        if self.tangents.len() != self.positions.len() {
            crate::scene::tangents::generate(self);
        }
    }
}
