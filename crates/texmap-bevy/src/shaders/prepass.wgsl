// texmap-bevy's prepass fragment shader: the depth prepass and the shadow
// maps see the displaced surface. It runs the material's technique from
// the pass's own view (the camera, or a light's shadow view) and writes the
// depth of the point it reaches; a normal prepass gets the technique's
// normal. The material's `specialize` adds this stage, and the vertex
// attributes it reads, to depth-only passes that would have none.

#import bevy_pbr::{
    prepass_io::VertexOutput,
    mesh_view_bindings::view,
}
#ifdef MOTION_VECTOR_PREPASS
#import bevy_pbr::pbr_prepass_functions::calculate_motion_vector
#endif
#ifdef TEXMAP_WRITE_DEPTH
#import texmap::surface_api::seen_point
#import texmap_bevy::input::run_surface
#endif

struct PrepassOutput {
#ifdef NORMAL_PREPASS
    @location(0) normal: vec4<f32>,
#endif
#ifdef MOTION_VECTOR_PREPASS
    @location(1) motion_vector: vec2<f32>,
#endif
#ifdef TEXMAP_WRITE_DEPTH
    @builtin(frag_depth) depth: f32,
#endif
}

@fragment
fn fragment(in: VertexOutput, @builtin(front_facing) is_front: bool) -> PrepassOutput {
    var out: PrepassOutput;
#ifdef TEXMAP_WRITE_DEPTH
    let r = run_surface(in, is_front);
    let s = r.s;
    let surf = r.surf;
    if !surf.covered {
        discard;
    }
    let clip = view.clip_from_world * vec4(seen_point(s, surf.depth), 1.0);
    // Clamped as unclipped (pancaked) depth is, for directional shadows.
    out.depth = clamp(clip.z / clip.w, 0.0, 1.0);
#ifdef NORMAL_PREPASS
    out.normal = vec4(surf.normal * 0.5 + vec3(0.5), 1.0);
#endif
#else
    // Without depth writes, what Bevy's own prepass writes.
#ifdef NORMAL_PREPASS
    out.normal = vec4(normalize(in.world_normal) * 0.5 + vec3(0.5), 1.0);
#endif
#endif
#ifdef MOTION_VECTOR_PREPASS
    out.motion_vector = calculate_motion_vector(in.world_position, in.previous_world_position);
#endif
    return out;
}
