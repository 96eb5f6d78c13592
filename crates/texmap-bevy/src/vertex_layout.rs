//! The vertex attributes the material's pipelines read beyond Bevy's own:
//! normals and tangents in the prepasses that write displaced depth, and,
//! in the main pass, `relief-curved`'s quadrics
//! ([`crate::curvature::ATTRIBUTE_CURVATURE`]), which take the place of the
//! second UV set (`uv_b`). The locations are
//! those of Bevy's `Vertex` structs (`forward_io.wgsl`, `prepass_io.wgsl`).

use crate::curvature::ATTRIBUTE_CURVATURE;
use crate::shaders::PREPASS_SHADER;
use bevy::mesh::{Mesh, MeshVertexBufferLayoutRef, VertexAttributeDescriptor};
use bevy::render::render_resource::{
    FragmentState, RenderPipelineDescriptor, SpecializedMeshPipelineError,
};

/// The shader defs under which the shaders read the quadrics from `uv_b`.
const CURVATURE_DEFS: [&str; 3] = ["VERTEX_UVS", "VERTEX_UVS_B", "TEXMAP_CURVATURE"];

/// Whether a mesh's layout carries what the pipelines here rebuild it
/// from: positions, UVs, normals and tangents, and no skin.
fn rebuildable(descriptor: &RenderPipelineDescriptor, layout: &MeshVertexBufferLayoutRef) -> bool {
    let l = &layout.0;
    let needed = [
        Mesh::ATTRIBUTE_POSITION,
        Mesh::ATTRIBUTE_UV_0,
        Mesh::ATTRIBUTE_NORMAL,
        Mesh::ATTRIBUTE_TANGENT,
    ];
    needed.iter().all(|a| l.contains(a.id))
        && !l.contains(Mesh::ATTRIBUTE_JOINT_INDEX)
        && !descriptor
            .vertex
            .shader_defs
            .contains(&"MORPH_TARGETS".into())
}

/// Whether the mesh carries quadrics the pipeline can read.
pub(crate) fn has_curvature(
    descriptor: &RenderPipelineDescriptor,
    layout: &MeshVertexBufferLayoutRef,
) -> bool {
    rebuildable(descriptor, layout) && layout.0.contains(ATTRIBUTE_CURVATURE.id)
}

fn push_defs(defs: &mut Vec<bevy::shader::ShaderDefVal>, names: &[&str]) {
    for &def in names {
        if !defs.contains(&def.into()) {
            defs.push(def.into());
        }
    }
}

/// Adds `names` to the vertex stage's defs and the fragment stage's.
fn define(descriptor: &mut RenderPipelineDescriptor, names: &[&str]) {
    push_defs(&mut descriptor.vertex.shader_defs, names);
    if let Some(f) = descriptor.fragment.as_mut() {
        push_defs(&mut f.shader_defs, names);
    }
}

/// The main pass of a mesh with quadrics: Bevy's layout (`forward_io`'s
/// `Vertex`) with the quadrics at `uv_b`'s location. Call only where
/// [`has_curvature`] holds.
pub(crate) fn curved_main_pass(
    descriptor: &mut RenderPipelineDescriptor,
    layout: &MeshVertexBufferLayoutRef,
) -> Result<(), SpecializedMeshPipelineError> {
    let l = &layout.0;
    let mut attributes = vec![
        Mesh::ATTRIBUTE_POSITION.at_shader_location(0),
        Mesh::ATTRIBUTE_NORMAL.at_shader_location(1),
        Mesh::ATTRIBUTE_UV_0.at_shader_location(2),
        ATTRIBUTE_CURVATURE.at_shader_location(3),
        Mesh::ATTRIBUTE_TANGENT.at_shader_location(4),
    ];
    if l.contains(Mesh::ATTRIBUTE_COLOR) {
        attributes.push(Mesh::ATTRIBUTE_COLOR.at_shader_location(5));
    }
    descriptor.vertex.buffers = vec![l.get_layout(&attributes)?];
    define(descriptor, &CURVATURE_DEFS);
    Ok(())
}

/// Gives a prepass pipeline (a depth prepass, a shadow map) the prepass
/// fragment shader, which writes the displaced depth, and the vertex
/// attributes it reads (normals and tangents, which Bevy's depth-only
/// prepass leaves out). Returns false, leaving the pipeline as it is, for
/// meshes without UVs, normals or tangents, and for skinned or morphed
/// ones. (No prepass runs `relief-curved`: see
/// [`crate::Technique::prepass_technique`].)
pub(crate) fn displaced_prepass(
    descriptor: &mut RenderPipelineDescriptor,
    layout: &MeshVertexBufferLayoutRef,
) -> Result<bool, SpecializedMeshPipelineError> {
    if !rebuildable(descriptor, layout) {
        return Ok(false);
    }
    let l = &layout.0;
    let mut attributes: Vec<VertexAttributeDescriptor> = vec![
        Mesh::ATTRIBUTE_POSITION.at_shader_location(0),
        Mesh::ATTRIBUTE_UV_0.at_shader_location(1),
    ];
    if l.contains(Mesh::ATTRIBUTE_UV_1) {
        attributes.push(Mesh::ATTRIBUTE_UV_1.at_shader_location(2));
    }
    attributes.push(Mesh::ATTRIBUTE_NORMAL.at_shader_location(3));
    attributes.push(Mesh::ATTRIBUTE_TANGENT.at_shader_location(4));
    if l.contains(Mesh::ATTRIBUTE_COLOR) {
        attributes.push(Mesh::ATTRIBUTE_COLOR.at_shader_location(7));
    }
    descriptor.vertex.buffers = vec![l.get_layout(&attributes)?];
    let extra = [
        "NORMAL_PREPASS_OR_DEFERRED_PREPASS",
        "VERTEX_NORMALS",
        "VERTEX_TANGENTS",
    ];
    push_defs(&mut descriptor.vertex.shader_defs, &extra);
    let defs = descriptor.vertex.shader_defs.clone();
    match descriptor.fragment.as_mut() {
        Some(f) => push_defs(&mut f.shader_defs, &extra),
        None => {
            descriptor.fragment = Some(FragmentState {
                shader: PREPASS_SHADER,
                shader_defs: defs,
                entry_point: Some("fragment".into()),
                targets: Vec::new(),
            });
        }
    }
    Ok(true)
}
