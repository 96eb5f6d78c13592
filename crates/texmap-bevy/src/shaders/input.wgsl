#define_import_path texmap_bevy::input

// Bevy's vertex output as texmap's SurfaceInput, for the main pass
// (surface.wgsl) and the prepass (prepass.wgsl): UV gradients from
// screen-space derivatives, as texmap's forward shader finds them, the
// light to self-shadow toward (main pass only: the prepass has no lights),
// and a height scale in UV units turned into world units.

#ifdef PREPASS_PIPELINE
#import bevy_pbr::prepass_io::VertexOutput
#else
#import bevy_pbr::{
    forward_io::VertexOutput,
    mesh_view_bindings::{lights, clustered_lights},
    clustered_forward as clustering,
}
#endif
#import bevy_pbr::mesh_view_bindings::view
#ifdef TEXMAP_CURVATURE
#import bevy_pbr::mesh_functions::get_local_from_world
#endif
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, height_lod_from, uv_gradients, UvGradients}
#import texmap::forward_bindings::{frame, material, frame_uniform, material_uniform}
#import texmap::apply_surface::apply_surface

fn is_orthographic() -> bool {
    return view.clip_from_view[3].w == 1.0;
}

// Unit vector toward the light this pixel self-shadows toward (w = 1), or
// zero (w = 0) where there is none: the first directional light, else the
// first point or spot light of the pixel's cluster; none in the prepass.
fn first_light(p: vec3<f32>, frag_coord: vec2<f32>) -> vec4<f32> {
#ifdef PREPASS_PIPELINE
    return vec4(0.0);
#else
    if lights.n_directional_lights > 0u {
        return vec4(lights.directional_lights[0].direction_to_light, 1.0);
    }
    let view_z = dot(vec4<f32>(
        view.view_from_world[0].z,
        view.view_from_world[1].z,
        view.view_from_world[2].z,
        view.view_from_world[3].z
    ), vec4(p, 1.0));
    let cluster = clustering::view_fragment_cluster_index(frag_coord, view_z, is_orthographic());
    let ranges = clustering::unpack_clusterable_object_index_ranges(cluster);
    if ranges.first_point_light_index_offset < ranges.first_reflection_probe_index_offset {
        let id = clustering::get_clusterable_object_id(ranges.first_point_light_index_offset);
        return vec4(normalize(clustered_lights.data[id].position_radius.xyz - p), 1.0);
    }
    return vec4(0.0);
#endif
}

// World units per UV unit on the surface, from the UV gradients: the
// square root of the area one UV square covers.
fn world_per_uv(g: UvGradients) -> f32 {
    let area = length(cross(g.u, g.v));
    return select(1.0, inverseSqrt(area), area > 1e-20);
}

// The mesh's first UVs (zero for a mesh without them: nothing to displace).
fn mesh_uv(in: VertexOutput) -> vec2<f32> {
#ifdef VERTEX_UVS_A
    return in.uv;
#else
    return vec2(0.0);
#endif
}

fn surface_input(in: VertexOutput, is_front: bool) -> SurfaceInput {
    var s: SurfaceInput;
    s.uv = mesh_uv(in);
    s.duvdx = dpdx(s.uv);
    s.duvdy = dpdy(s.uv);
    s.world_pos = in.world_position.xyz;
    s.dpdx = dpdx(s.world_pos);
    s.dpdy = dpdy(s.world_pos);
    let facing = select(-1.0, 1.0, is_front);
    s.normal = normalize(in.world_normal) * facing;
    // The techniques march along the UV gradients below; the tangent frame
    // serves texmap's own normal-map read, which Bevy's replaces here.
    s.tangent = vec3(0.0);
    s.bitangent = vec3(0.0);
#ifdef VERTEX_TANGENTS
    s.tangent = in.world_tangent.xyz * facing;
    s.bitangent = cross(in.world_normal, in.world_tangent.xyz) * in.world_tangent.w * facing;
#endif
    if is_orthographic() {
        s.to_eye = normalize(view.world_from_view[2].xyz);
        s.eye_distance = -(view.view_from_world * vec4(s.world_pos, 1.0)).z;
    } else {
        s.to_eye = normalize(view.world_position - s.world_pos);
        s.eye_distance = length(view.world_position - s.world_pos);
    }
    let light = first_light(s.world_pos, in.position.xy);
    s.to_light = light.xyz;
    frame.light_count = u32(light.w);
    let g = uv_gradients(s.duvdx, s.duvdy, s.dpdx, s.dpdy, s.normal);
    s.grad_u = g.u;
    s.grad_v = g.v;
    if material.height_in_uv != 0u {
        material.height_scale = material.height_scale * world_per_uv(g);
    }
    s.height_lod = height_lod_from(s.duvdx, s.duvdy);
    s.curvature = vec2(0.0);
#ifdef TEXMAP_CURVATURE
    s.curvature = world_curvature(in);
#endif
    return s;
}

#ifdef TEXMAP_CURVATURE
// relief-curved's quadric (a, b), which the mesh carries in uv_b in 1 /
// model units, in 1 / world units: z = a x² scales as 1 / length, and a
// unit world direction d spans |local_from_world · d| model units.
fn world_curvature(in: VertexOutput) -> vec2<f32> {
    let local_from_world = get_local_from_world(in.instance_index);
    let t = normalize(in.world_tangent.xyz);
    let b = normalize(cross(in.world_normal, t));
    let t_model = (local_from_world * vec4(t, 0.0)).xyz;
    let b_model = (local_from_world * vec4(b, 0.0)).xyz;
    return in.uv_b * vec2(length(t_model), length(b_model));
}
#endif

// A pixel's input and what the material's technique makes of it.
struct Surfaced {
    s: SurfaceInput,
    surf: SurfaceOutput,
}

// Fills the per-pixel copies of the uniforms, then runs the technique.
fn run_surface(in: VertexOutput, is_front: bool) -> Surfaced {
    frame = frame_uniform;
    material = material_uniform;
    var r: Surfaced;
    r.s = surface_input(in, is_front);
    r.surf = apply_surface(r.s);
    return r;
}
