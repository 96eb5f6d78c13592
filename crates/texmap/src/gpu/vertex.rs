//! The one vertex layout every pass reads (forward, shadow depth, moments),
//! so a new attribute cannot be forgotten in one of them. Its WGSL mirror is
//! `VertexIn` in `shader/shared.wgsl`.

use bytemuck::{Pod, Zeroable};

/// One vertex as the GPU reads it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub uv: [f32; 2],
    /// MikkTSpace tangent, handedness in w.
    pub tangent: [f32; 4],
    /// Quadric (a, b) of curved relief mapping, 1 / model units.
    pub curvature: [f32; 2],
}

const ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Float32x4, 4 => Float32x2
];

impl GpuVertex {
    /// The buffer layout of every pipeline that draws scene geometry.
    pub const LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<GpuVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRIBUTES,
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `VertexIn` in shared.wgsl reads exactly the attributes of the layout,
    /// at their locations and with their component counts.
    #[test]
    fn wgsl_vertex_input_matches_the_layout() {
        let c = crate::shader::builtin(crate::shadow::shaders::depth_shader());
        let members = c
            .module
            .types
            .iter()
            .find_map(|(_, t)| match &t.inner {
                naga::TypeInner::Struct { members, .. }
                    if t.name.as_deref().is_some_and(|n| n.starts_with("VertexIn")) =>
                {
                    Some(members.clone())
                }
                _ => None,
            })
            .expect("VertexIn");
        assert_eq!(members.len(), ATTRIBUTES.len());
        for (m, a) in members.iter().zip(ATTRIBUTES) {
            let Some(naga::Binding::Location { location, .. }) = m.binding else {
                panic!("{:?} has no location", m.name);
            };
            assert_eq!(location, a.shader_location, "{:?}", m.name);
            let components = match c.module.types[m.ty].inner {
                naga::TypeInner::Vector { size, .. } => size as u64,
                _ => 1,
            };
            assert_eq!(components * 4, a.format.size(), "{:?}", m.name);
        }
    }
}
