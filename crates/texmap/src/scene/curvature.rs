//! Per-vertex quadrics for curved relief mapping (Oliveira & Policarpo
//! 2005): at each vertex, in its tangent frame (x along the tangent, y
//! along the bitangent, z along the normal), the surface is approximated by
//! z = a·x² + b·y², fitted by least squares to the vertex's neighbours (the
//! vertices it shares a triangle with). A convex surface has a, b < 0: a
//! sphere of radius R gives a = b = −1 / (2R).
//!
//! The fit ignores the xy term, so it is exact where the tangent frame
//! follows the principal directions (as on UV spheres and tori) and an
//! approximation elsewhere. Coefficients are in 1 / model units.

use super::Mesh;
use glam::Vec3;

/// The quadric (a, b) of every vertex of `mesh`, which must have tangents.
/// A vertex without neighbours, or whose neighbours all lie on one line
/// through it, gets (0, 0).
pub fn fit(mesh: &Mesh) -> Vec<[f32; 2]> {
    let n = mesh.positions.len();
    // Sums of the normal equations per vertex: x⁴, x²y², y⁴, x²z, y²z.
    let mut sums = vec![[0f64; 5]; n];
    let mut add = |i: usize, j: usize| {
        let Some(frame) = frame(mesh, i) else {
            return;
        };
        let d = Vec3::from(mesh.positions[j]) - Vec3::from(mesh.positions[i]);
        let (x, y, z) = (
            f64::from(d.dot(frame.0)),
            f64::from(d.dot(frame.1)),
            f64::from(d.dot(frame.2)),
        );
        let (x2, y2) = (x * x, y * y);
        let s = &mut sums[i];
        s[0] += x2 * x2;
        s[1] += x2 * y2;
        s[2] += y2 * y2;
        s[3] += x2 * z;
        s[4] += y2 * z;
    };
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [t[0] as usize, t[1] as usize, t[2] as usize];
        // Each directed edge once per triangle; shared edges count twice,
        // which weights them alike.
        for (i, j) in [(a, b), (b, a), (b, c), (c, b), (c, a), (a, c)] {
            if i != j {
                add(i, j);
            }
        }
    }
    sums.iter()
        .map(|s| {
            solve(s).map(|c| {
                if c.is_finite() {
                    c.clamp(-MAX_CURVATURE, MAX_CURVATURE)
                } else {
                    0.0
                }
            })
        })
        .collect()
}

/// Coefficients are clamped to ± this (a radius of curvature of 0.5 µm in
/// model units of metres), so that degenerate neighbourhoods stay finite.
pub const MAX_CURVATURE: f32 = 1e6;

/// The unit tangent, bitangent and normal of vertex `i`, `None` where they
/// degenerate.
fn frame(mesh: &Mesh, i: usize) -> Option<(Vec3, Vec3, Vec3)> {
    let nrm = Vec3::from(mesh.normals[i]).try_normalize()?;
    let t4 = mesh.tangents.get(i)?;
    let t = Vec3::new(t4[0], t4[1], t4[2]);
    let t = (t - nrm * t.dot(nrm)).try_normalize()?;
    let b = nrm.cross(t) * if t4[3] < 0.0 { -1.0 } else { 1.0 };
    Some((t, b, nrm))
}

/// Solves [x⁴ x²y²; x²y² y⁴] (a, b) = (x²z, y²z); an isotropic fit where
/// the system is singular (neighbours along one axis), else (0, 0).
fn solve(s: &[f64; 5]) -> [f32; 2] {
    let det = s[0] * s[2] - s[1] * s[1];
    let scale = (s[0] + s[2]).max(1e-300);
    if det.abs() > 1e-9 * scale * scale {
        let a = (s[3] * s[2] - s[4] * s[1]) / det;
        let b = (s[0] * s[4] - s[1] * s[3]) / det;
        return [a as f32, b as f32];
    }
    // r⁴ = x⁴ + 2x²y² + y⁴; r²z = x²z + y²z.
    let r4 = s[0] + 2.0 * s[1] + s[2];
    if r4 > 0.0 {
        let c = ((s[3] + s[4]) / r4) as f32;
        [c, c]
    } else {
        [0.0, 0.0]
    }
}

impl Mesh {
    /// Fits the per-vertex quadrics ([`fit`]) unless the mesh has them,
    /// generating tangents first if needed.
    pub fn ensure_curvatures(&mut self) {
        if self.curvatures.len() != self.positions.len() {
            self.ensure_tangents();
            self.curvatures = fit(self);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::scene::procedural;

    #[test]
    fn a_sphere_bends_by_minus_one_over_twice_its_radius() {
        for radius in [0.5f32, 2.0] {
            let mut m = procedural::uv_sphere(radius, 64, 32);
            m.ensure_curvatures();
            let expect = -1.0 / (2.0 * radius);
            // Away from the poles, where the lattice is regular.
            let cols = 65;
            for row in 8..24 {
                for col in 0..cols {
                    let [a, b] = m.curvatures[row * cols + col];
                    assert!(
                        (a - expect).abs() < 0.02 * expect.abs(),
                        "a {a} vs {expect}"
                    );
                    assert!(
                        (b - expect).abs() < 0.02 * expect.abs(),
                        "b {b} vs {expect}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_torus_bends_along_its_principal_directions() {
        let (major, minor) = (1.0f32, 0.4);
        let mut m = procedural::torus(major, minor, 128, 48);
        m.ensure_curvatures();
        // At the outer equator (v = 0): around the tube −1/(2·minor), around
        // the axis −1/(2·(major + minor)).
        let [a, b] = m.curvatures[3]; // row 0 (v = 0), column 3
        let around_axis = -1.0 / (2.0 * (major + minor));
        let around_tube = -1.0 / (2.0 * minor);
        assert!(
            (a - around_axis).abs() < 0.03 * around_axis.abs(),
            "a {a} vs {around_axis}"
        );
        assert!(
            (b - around_tube).abs() < 0.03 * around_tube.abs(),
            "b {b} vs {around_tube}"
        );
    }

    #[test]
    fn a_plane_is_flat() {
        let mut m = procedural::grid(2.0, 2.0, 8, 8);
        m.ensure_curvatures();
        assert!(m.curvatures.iter().flatten().all(|c| c.abs() < 1e-6));
    }
}
