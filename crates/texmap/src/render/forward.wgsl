// The forward renderer: vertex transform, the surface-technique dispatch and
// Blinn-Phong lighting in linear space. `apply_surface` calls the frame's
// technique, composed in as the module `texmap::technique`
// (`render::variant`); the shader def WRITE_DEPTH makes the fragment entry
// points write the displaced depth.

#import texmap::shared::{VertexIn, world_position, world_normal}
#import texmap::forward_bindings::{frame, object, material, base_tex, tex_sampler, GpuLight, MAX_LIGHTS, LIGHT_DIRECTIONAL, LIGHT_SPOT}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, height_reads, height_lod_from, uv_gradients, seen_point}
#import texmap::apply_surface::apply_surface
#import texmap::shadow_bindings::shadow
#import texmap::shadow_lookup::{shadow_visibility, split_tint, shadow_texel_at}

struct VertexOut {
    // Invariant: the depth prepass and the shading pass run this same
    // vertex stage and must meet at the same depth.
    @invariant @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) tangent: vec4<f32>,
    // Quadric (a, b) in 1 / world units.
    @location(4) curvature: vec2<f32>,
}

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let world = world_position(object, v);
    out.clip = frame.world_to_clip * vec4(world, 1.0);
    out.world_pos = world;
    out.normal = world_normal(object, v);
    out.tangent = vec4((object.model_to_world * vec4(v.tangent.xyz, 0.0)).xyz, v.tangent.w);
    out.uv = v.uv * material.uv_scale;
    // Lengths along the tangent and bitangent scale by the model's scale
    // there, and z = a x² scales as 1 / length.
    let t_len = length(out.tangent.xyz) / max(length(v.tangent.xyz), 1e-12);
    let b_model = cross(v.normal, v.tangent.xyz);
    let b_len = length((object.model_to_world * vec4(b_model, 0.0)).xyz) / max(length(b_model), 1e-12);
    out.curvature = v.curvature / vec2(max(t_len, 1e-12), max(b_len, 1e-12));
    return out;
}

fn light_contribution(l: GpuLight, p: vec3<f32>, n: vec3<f32>, to_eye: vec3<f32>, albedo: vec3<f32>) -> vec3<f32> {
    var radiance = l.color.rgb;
    let to_light = light_direction(l, p);
    if l.vector.w != LIGHT_DIRECTIONAL {
        let d = l.vector.xyz - p;
        let dist2 = max(dot(d, d), 1e-4);
        let ratio = sqrt(dist2) / max(l.color.a, 1e-4);
        let window = clamp(1.0 - ratio * ratio * ratio * ratio, 0.0, 1.0);
        radiance = radiance * window * window / dist2;
    }
    if l.vector.w == LIGHT_SPOT {
        // glTF's KHR_lights_punctual cone: linear in the cosine from the
        // outer to the inner angle, squared.
        let cd = dot(l.cone.xyz, -to_light);
        let a = clamp((cd - l.cone.w) * l.cone_scale.x, 0.0, 1.0);
        radiance = radiance * a * a;
    }
    let n_dot_l = dot(n, to_light);
    if n_dot_l <= 0.0 {
        return vec3(0.0);
    }
    let h = normalize(to_light + to_eye);
    let spec = material.specular * pow(max(dot(n, h), 0.0), material.shininess);
    return radiance * (albedo * n_dot_l + vec3(spec));
}

fn light_direction(l: GpuLight, p: vec3<f32>) -> vec3<f32> {
    if l.vector.w == LIGHT_DIRECTIONAL {
        return -normalize(l.vector.xyz);
    }
    return normalize(l.vector.xyz - p);
}

struct Shaded {
    color: vec3<f32>,
    surface: SurfaceOutput,
    // The technique's self-shadow term alone (surface.self_shadow also
    // holds the shadow map's).
    technique_shadow: f32,
    // Position of the point seen (displaced by height-field techniques).
    world_pos: vec3<f32>,
}

fn surface_input(in: VertexOut, front: bool) -> SurfaceInput {
    var s: SurfaceInput;
    s.uv = in.uv;
    s.duvdx = dpdx(in.uv);
    s.duvdy = dpdy(in.uv);
    s.world_pos = in.world_pos;
    s.dpdx = dpdx(in.world_pos);
    s.dpdy = dpdy(in.world_pos);
    let facing = select(-1.0, 1.0, front);
    s.normal = normalize(in.normal) * facing;
    s.tangent = in.tangent.xyz * facing;
    s.bitangent = cross(in.normal, in.tangent.xyz) * in.tangent.w * facing;
    // w = 0: an orthographic camera, eye.xyz points toward the viewer.
    s.to_eye = normalize(frame.eye.xyz - in.world_pos * frame.eye.w);
    s.eye_distance = select(
        -(frame.world_to_view * vec4(in.world_pos, 1.0)).z,
        length(frame.eye.xyz - in.world_pos),
        frame.eye.w != 0.0
    );
    s.to_light = vec3(0.0);
    if frame.light_count > 0u {
        s.to_light = light_direction(frame.lights[0], in.world_pos);
    }
    let g = uv_gradients(s.duvdx, s.duvdy, s.dpdx, s.dpdy, s.normal);
    s.grad_u = g.u;
    s.grad_v = g.v;
    s.height_lod = height_lod_from(s.duvdx, s.duvdy);
    s.curvature = in.curvature;
    return s;
}

// `debug` (a constant at each call) adds the pssm split tint.
fn shade(in: VertexOut, front: bool, debug: bool) -> Shaded {
    let s = surface_input(in, front);
    let surf = apply_surface(s);

    var albedo = material.base_color.rgb;
    if material.has_base != 0u {
        albedo = albedo * textureSampleGrad(base_tex, tex_sampler, surf.uv, s.duvdx, s.duvdy).rgb;
    }
    // The point seen, displaced below the polygon along the view ray.
    let seen = seen_point(s, surf.depth);
    if debug && shadow.debug_splits != 0u {
        albedo = albedo * split_tint(seen);
    }
    // The first light is the shadow-mapped one (when it is directional).
    var light0 = surf.self_shadow;
    if frame.light_count > 0u {
        light0 = light0 * shadow_visibility(seen, s.normal);
    }
    var color = frame.ambient.rgb * albedo;
    for (var i = 0u; i < min(frame.light_count, MAX_LIGHTS); i = i + 1u) {
        var visibility = 1.0;
        if i == 0u {
            visibility = light0;
        }
        color = color + visibility * light_contribution(frame.lights[i], seen, surf.normal, s.to_eye, albedo);
    }
    var out: Shaded;
    out.color = color;
    out.surface = surf;
    out.technique_shadow = surf.self_shadow;
    out.surface.self_shadow = light0;
    out.world_pos = seen;
    return out;
}

fn clip_depth(p: vec3<f32>) -> f32 {
    let c = frame.world_to_clip * vec4(p, 1.0);
    return clamp(c.z / c.w, 0.0, 1.0);
}

struct ColorOut {
    @location(0) color: vec4<f32>,
#ifdef WRITE_DEPTH
    @builtin(frag_depth) depth: f32,
#endif
}

// Blue (0), cyan, green, yellow, red (1).
fn heat(t: f32) -> vec3<f32> {
    let x = clamp(t, 0.0, 1.0) * 4.0;
    return clamp(vec3(x - 2.0, min(x, 4.0 - x), 2.0 - x), vec3(0.0), vec3(1.0));
}

// The colour of debug view `frame.debug_view` (render::DebugView, not 0).
// Called in uniform control flow: the shadow-map views take derivatives.
fn debug_color(in: VertexOut, sh: Shaded) -> vec3<f32> {
    let t = shadow_texel_at(sh.world_pos);
    let texels_per_pixel = fwidth(t.xy);
    let pixel = max(length(dpdx(sh.world_pos)), length(dpdy(sh.world_pos)));
    switch frame.debug_view {
        case 1u: {
            return sh.surface.normal * 0.5 + 0.5;
        }
        case 2u: {
            return vec3(clamp(0.5 + 10.0 * (sh.surface.uv - in.uv), vec2(0.0), vec2(1.0)), 0.5);
        }
        case 3u: {
            return heat(height_reads / 64.0);
        }
        case 4u: {
            return vec3(sh.technique_shadow);
        }
        case 5u: {
            return sh.color * split_tint(sh.world_pos);
        }
        case 6u: {
            // Texel edges; where texels are under 4 pixels wide, the edges
            // of 2^k-texel blocks that are not (yellow for texels, toward
            // cyan as k grows). d: distance to the nearest edge in pixels.
            let tpp = max(max(texels_per_pixel.x, texels_per_pixel.y), 1e-6);
            let k = max(ceil(log2(tpp * 4.0)), 0.0);
            let block = exp2(k);
            let d = abs(fract(t.xy / block + 0.5) - 0.5) / max(texels_per_pixel / block, vec2(1e-6));
            let line = (1.0 - clamp(min(d.x, d.y), 0.0, 1.0)) * t.w;
            let ink = mix(vec3(1.0, 0.85, 0.1), vec3(0.1, 0.9, 1.0), clamp(k / 6.0, 0.0, 1.0));
            return mix(sh.color, ink, line);
        }
        case 7u: {
            if t.w == 0.0 {
                return vec3(0.25);
            }
            return heat(log2(t.z / max(pixel, 1e-12)) / 6.0 + 0.5);
        }
        default: {
            return sh.color;
        }
    }
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> ColorOut {
    let sh = shade(in, front, false);
    return color_out(sh, sh.color);
}

// fs_main with the debug views, an entry point of its own: lavapipe would
// run them, masked, in every pixel of every frame.
@fragment
fn fs_debug(in: VertexOut, @builtin(front_facing) front: bool) -> ColorOut {
    let sh = shade(in, front, true);
    var color = sh.color;
    if frame.debug_view != 0u {
        color = debug_color(in, sh);
    }
    return color_out(sh, color);
}

fn color_out(sh: Shaded, color: vec3<f32>) -> ColorOut {
    if !sh.surface.covered {
        discard;
    }
    var out: ColorOut;
    out.color = vec4(color, 1.0);
#ifdef WRITE_DEPTH
    out.depth = clip_depth(sh.world_pos);
#endif
    return out;
}

// Auxiliary outputs for evaluation (no MSAA).
struct AuxOut {
    @location(0) color: vec4<f32>,
    // uv.xy, height reads, visibility of the first light (self-shadow x
    // shadow map), as f32 bits
    @location(1) surface: vec4<u32>,
    // shading normal (world), vertex normal's view-space z
    @location(2) normals: vec4<f32>,
#ifdef WRITE_DEPTH
    @builtin(frag_depth) depth: f32,
#endif
}

@fragment
fn fs_aux(in: VertexOut, @builtin(front_facing) front: bool) -> AuxOut {
    let sh = shade(in, front, false);
    if !sh.surface.covered {
        discard;
    }
    var out: AuxOut;
    out.color = vec4(sh.color, 1.0);
    out.surface = bitcast<vec4<u32>>(vec4(sh.surface.uv, height_reads, sh.surface.self_shadow));
    let facing = select(-1.0, 1.0, front);
    let vn = (frame.world_to_view * vec4(normalize(in.normal) * facing, 0.0)).xyz;
    out.normals = vec4(sh.surface.normal, vn.z);
#ifdef WRITE_DEPTH
    out.depth = clip_depth(sh.world_pos);
#endif
    return out;
}
