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
    mesh_view_bindings::view,
}
#import texmap::surface_api::seen_point
#import texmap::forward_bindings::frame
#import texmap_bevy::input::run_surface

struct TexmapOutput {
    @location(0) color: vec4<f32>,
#ifdef TEXMAP_WRITE_DEPTH
    @builtin(frag_depth) depth: f32,
#endif
}

@fragment
fn fragment(in: VertexOutput, @builtin(front_facing) is_front: bool) -> TexmapOutput {
    let r = run_surface(in, is_front);
    let s = r.s;
    let surf = r.surf;
    if !surf.covered {
        discard;
    }
    var moved = in;
#ifdef VERTEX_UVS_A
    moved.uv = surf.uv;
#endif
    var pbr_input = pbr_input_from_standard_material(moved, is_front);
    let seen = seen_point(s, surf.depth);
#ifdef TEXMAP_PREPASS_DEPTH
    // Lit, and shadowed, where it displaces to: the shadow maps hold the
    // displaced surface too (prepass.wgsl). Where they hold the polygon,
    // so does the lookup.
    pbr_input.world_position = vec4(seen, 1.0);
#endif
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
