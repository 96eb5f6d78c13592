// The forward renderer: vertex transform, the surface-technique dispatch and
// Blinn-Phong lighting in linear space. The technique's function and
// `apply_surface`, which calls it, are appended by `surface::shader_source`;
// the shader def WRITE_DEPTH makes the fragment entry points write the
// displaced depth.

#import texmap::shared::{Object, Frame, GpuLight, MaterialParams, VertexIn, MAX_LIGHTS, FLAG_DEPTH_BIAS, FLAG_SELF_SHADOW, FLAG_PARALLAX_OFFSET, LIGHT_DIRECTIONAL, LIGHT_SPOT, world_position, world_normal}
#import texmap::shadow_bindings::shadow
#import texmap::shadow_lookup::{shadow_visibility, split_tint, shadow_texel_at}

@group(0) @binding(0) var<uniform> frame: Frame;
@group(1) @binding(0) var<uniform> object: Object;
@group(2) @binding(0) var<uniform> material: MaterialParams;
@group(2) @binding(1) var base_tex: texture_2d<f32>;
@group(2) @binding(2) var normal_tex: texture_2d<f32>;
@group(2) @binding(3) var height_tex: texture_2d<f32>;
@group(2) @binding(4) var tex_sampler: sampler;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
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

// What a surface technique sees of the pixel.
struct SurfaceInput {
    uv: vec2<f32>,
    duvdx: vec2<f32>,
    duvdy: vec2<f32>,
    world_pos: vec3<f32>,
    dpdx: vec3<f32>,
    dpdy: vec3<f32>,
    // Unit interpolated vertex normal, facing the viewer on double-sided faces.
    normal: vec3<f32>,
    // Interpolated tangent frame (not renormalised, as MikkTSpace expects).
    tangent: vec3<f32>,
    bitangent: vec3<f32>,
    // Unit vector from the surface to the eye.
    to_eye: vec3<f32>,
    // Unit vector toward the first light (zero when there is none).
    to_light: vec3<f32>,
    // World-space gradients of u and v on the surface (zero where the
    // parametrisation degenerates); grad_u . dP/du = 1.
    grad_u: vec3<f32>,
    grad_v: vec3<f32>,
    // Mip level for height reads inside loops.
    height_lod: f32,
    // The surface's quadric z = a x² + b y² in the tangent frame (x along
    // the tangent, y along the bitangent), 1 / world units, interpolated.
    curvature: vec2<f32>,
}

// What a surface technique returns.
struct SurfaceOutput {
    // UV at which colour is looked up (displaced by parallax techniques).
    uv: vec2<f32>,
    // Unit world-space shading normal.
    normal: vec3<f32>,
    // Depth below the polygon (in units of the height scale) of the point
    // seen; 0 for techniques that do not displace.
    depth: f32,
    // 1 = lit, 0 = self-shadowed, for the first light.
    self_shadow: f32,
    // False where the view ray leaves the relief without meeting it (the
    // pixel is discarded: curved silhouettes).
    covered: bool,
}

// Height-map reads of this invocation, reported by `eval`.
var<private> height_reads: f32 = 0.0;

fn surface_unchanged(s: SurfaceInput) -> SurfaceOutput {
    var out: SurfaceOutput;
    out.uv = s.uv;
    out.normal = s.normal;
    out.depth = 0.0;
    out.self_shadow = 1.0;
    out.covered = true;
    return out;
}

fn height_scale() -> f32 {
    return select(material.height_scale, frame.height_scale, frame.height_scale >= 0.0);
}

// Height (white = high, in [0, 1]) at an explicit mip level, so it may be
// read inside loops.
fn height_at(uv: vec2<f32>, lod: f32) -> f32 {
    height_reads = height_reads + 1.0;
    let h = textureSampleLevel(height_tex, tex_sampler, uv, lod).r;
    return select(h, 1.0 - h, material.height_is_depth != 0u);
}

// Depth below the polygon (1 - height), in [0, 1].
fn depth_at(uv: vec2<f32>, lod: f32) -> f32 {
    return 1.0 - height_at(uv, lod);
}

// The mip level for height reads inside loops, chosen as 4x anisotropic
// filtering would: from the footprint's minor axis, but never more than 4
// times finer than the major axis asks for. One tap at that level keeps
// grazing views sharp without the shimmer of always reading level 0.
const HEIGHT_MAX_ANISOTROPY: f32 = 4.0;
// Half a level sharper than the footprint asks (a common sharpening bias).
const HEIGHT_LOD_BIAS: f32 = -0.5;

fn height_lod_from(duvdx: vec2<f32>, duvdy: vec2<f32>) -> f32 {
    let size = 1.0 / material.height_texel;
    let lx = dot(duvdx * size, duvdx * size);
    let ly = dot(duvdy * size, duvdy * size);
    let major = max(lx, ly);
    let minor = max(min(lx, ly), major / (HEIGHT_MAX_ANISOTROPY * HEIGHT_MAX_ANISOTROPY));
    return max(0.5 * log2(max(minor, 1e-12)) + HEIGHT_LOD_BIAS, 0.0);
}

// UV change per unit of depth (in height-scale units) along a world-space
// direction `dir` that points into the surface (dot(dir, N) < 0). This is the
// tangent-space ratio e.xy / e.z of the parallax papers, exact for any affine
// parametrisation.
fn uv_per_depth(s: SurfaceInput, dir: vec3<f32>) -> vec2<f32> {
    let down = max(-dot(dir, s.normal), 1e-4);
    return height_scale() * vec2(dot(dir, s.grad_u), dot(dir, s.grad_v)) / down;
}

// Shading normal at a (possibly displaced) uv: the normal map where the
// material has one, else normals from the height map's derivatives.
// NORMAL_MAP is defined for materials with one (`material.has_normal`).
fn detail_normal(s: SurfaceInput, uv: vec2<f32>) -> vec3<f32> {
#ifdef NORMAL_MAP
    let texel = textureSampleGrad(normal_tex, tex_sampler, uv, s.duvdx, s.duvdy).xyz;
    var nt = texel * 2.0 - 1.0;
    nt = vec3(nt.xy * material.normal_scale * vec2(1.0, frame.normal_y_sign), nt.z);
    return normalize(nt.x * s.tangent + nt.y * s.bitangent + nt.z * s.normal);
#else
    if material.has_height != 0u {
        return height_gradient_normal(s, uv);
    }
    return s.normal;
#endif
}

// Blinn 1978: N - grad_s(h) with h's partial derivatives from central
// differences of the height map.
fn height_gradient_normal(s: SurfaceInput, uv: vec2<f32>) -> vec3<f32> {
    let ts = material.height_texel;
    let lod = s.height_lod;
    let hu = (height_at(uv + vec2(ts.x, 0.0), lod) - height_at(uv - vec2(ts.x, 0.0), lod)) / (2.0 * ts.x);
    let hv = (height_at(uv + vec2(0.0, ts.y), lod) - height_at(uv - vec2(0.0, ts.y), lod)) / (2.0 * ts.y);
    let grad_h = height_scale() * (hu * s.grad_u + hv * s.grad_v);
    return normalize(s.normal - grad_h);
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
    s.to_light = vec3(0.0);
    if frame.light_count > 0u {
        s.to_light = light_direction(frame.lights[0], in.world_pos);
    }
    // dP/du and dP/dv from screen-space derivatives, then their duals.
    s.grad_u = vec3(0.0);
    s.grad_v = vec3(0.0);
    let det = s.duvdx.x * s.duvdy.y - s.duvdx.y * s.duvdy.x;
    if abs(det) > 1e-14 {
        let p_u = (s.dpdx * s.duvdy.y - s.dpdy * s.duvdx.y) / det;
        let p_v = (s.dpdy * s.duvdx.x - s.dpdx * s.duvdy.x) / det;
        let denom = dot(s.normal, cross(p_u, p_v));
        if abs(denom) > 1e-14 {
            s.grad_u = cross(p_v, s.normal) / denom;
            s.grad_v = cross(s.normal, p_u) / denom;
        }
    }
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
    let down = max(dot(s.to_eye, s.normal), 1e-4);
    let seen = in.world_pos - s.to_eye * (surf.depth * height_scale() / down);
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
