// texmap-bevy's fragment shader: Bevy's vertex output as texmap's
// SurfaceInput, the material's technique (texmap::apply_surface, texmap's
// own WGSL), then Bevy's PBR lighting at the technique's UV, with its normal
// (where the StandardMaterial has no normal map of its own), at the point
// it displaces to, and with its self-shadow darkening the direct light.
//
// Shader defs: TEXMAP_TECHNIQUE_<NAME> picks the technique,
// TEXMAP_WRITE_DEPTH writes the displaced depth. A material whose
// `debug_uv` is set writes the UV offset as colour instead, as texmap's
// `--debug-view uv-offset` does.

#import bevy_pbr::{
    pbr_fragment::pbr_input_from_standard_material,
    pbr_functions::{alpha_discard, apply_pbr_lighting, main_pass_post_lighting_processing},
    forward_io::VertexOutput,
    mesh_view_bindings::{view, lights, clustered_lights},
    clustered_forward as clustering,
}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, height_lod_from, uv_gradients, UvGradients, seen_point}
#import texmap::apply_surface::apply_surface
#import texmap::forward_bindings::{frame, material, frame_uniform, material_uniform}

struct TexmapOutput {
    @location(0) color: vec4<f32>,
#ifdef TEXMAP_WRITE_DEPTH
    @builtin(frag_depth) depth: f32,
#endif
}

fn is_orthographic() -> bool {
    return view.clip_from_view[3].w == 1.0;
}

// Unit vector toward the light this pixel self-shadows toward (w = 1), or
// zero (w = 0) where there is none: the first directional light, else the
// first point or spot light of the pixel's cluster.
fn first_light(p: vec3<f32>, frag_coord: vec2<f32>) -> vec4<f32> {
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
    } else {
        s.to_eye = normalize(view.world_position - s.world_pos);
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
    return s;
}

@fragment
fn fragment(in: VertexOutput, @builtin(front_facing) is_front: bool) -> TexmapOutput {
    frame = frame_uniform;
    material = material_uniform;
    let s = surface_input(in, is_front);
    let surf = apply_surface(s);
    if !surf.covered {
        discard;
    }
    var moved = in;
#ifdef VERTEX_UVS_A
    moved.uv = surf.uv;
#endif
    var pbr_input = pbr_input_from_standard_material(moved, is_front);
    let seen = seen_point(s, surf.depth);
    pbr_input.world_position = vec4(seen, 1.0);
#ifndef STANDARD_MATERIAL_NORMAL_MAP
    pbr_input.N = surf.normal;
#endif
    pbr_input.material.base_color = alpha_discard(pbr_input.material, pbr_input.material.base_color);
    var color = apply_pbr_lighting(pbr_input);
    if surf.self_shadow < 1.0 {
        // Direct light alone: the same lighting without the ambient and
        // environment terms (scaled by the occlusions) or emission.
        var direct_only = pbr_input;
        direct_only.diffuse_occlusion = vec3(0.0);
        direct_only.specular_occlusion = 0.0;
        direct_only.material.emissive = vec4(0.0);
        let direct = apply_pbr_lighting(direct_only);
        color = vec4(color.rgb - (1.0 - surf.self_shadow) * direct.rgb, color.a);
    }
    var out: TexmapOutput;
    out.color = main_pass_post_lighting_processing(pbr_input, color);
    if frame.debug_view != 0u {
        out.color = vec4(clamp(0.5 + 10.0 * (surf.uv - s.uv), vec2(0.0), vec2(1.0)), 0.5, 1.0);
    }
#ifdef TEXMAP_WRITE_DEPTH
    let clip = view.clip_from_world * vec4(seen, 1.0);
    out.depth = clip.z / clip.w;
#endif
    return out;
}
