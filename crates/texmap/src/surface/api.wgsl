#define_import_path texmap::surface_api

// What a surface technique sees and returns, and the height- and normal-map
// reads every technique shares. A technique's WGSL imports what it uses
// from here, from `texmap::surface_march` and from
// `texmap::forward_bindings` (CONTRIBUTING.md, "Adding a surface
// technique"). The shader def NORMAL_MAP is set for materials with a
// normal map.

#import texmap::forward_bindings::{frame, material, normal_tex, height_tex, tex_sampler}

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
    // World units from the eye (along the view axis for an orthographic
    // camera), for distance fading.
    eye_distance: f32,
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

// World-space gradients of u and v on the surface (SurfaceInput's grad_u
// and grad_v), from screen-space derivatives of uv and of the position:
// dP/du and dP/dv, then their duals in the plane of the unit normal n.
// Zero where the parametrisation degenerates.
struct UvGradients {
    u: vec3<f32>,
    v: vec3<f32>,
}

fn uv_gradients(duvdx: vec2<f32>, duvdy: vec2<f32>, dpdx: vec3<f32>, dpdy: vec3<f32>, n: vec3<f32>) -> UvGradients {
    var g: UvGradients;
    g.u = vec3(0.0);
    g.v = vec3(0.0);
    let det = duvdx.x * duvdy.y - duvdx.y * duvdy.x;
    if abs(det) > 1e-14 {
        let p_u = (dpdx * duvdy.y - dpdy * duvdx.y) / det;
        let p_v = (dpdy * duvdx.x - dpdx * duvdy.x) / det;
        let denom = dot(n, cross(p_u, p_v));
        if abs(denom) > 1e-14 {
            g.u = cross(p_v, n) / denom;
            g.v = cross(n, p_u) / denom;
        }
    }
    return g;
}

// The point seen: `depth` (SurfaceOutput.depth) below the polygon along
// the view ray.
fn seen_point(s: SurfaceInput, depth: f32) -> vec3<f32> {
    let down = max(dot(s.to_eye, s.normal), 1e-4);
    return s.world_pos - s.to_eye * (depth * height_scale() / down);
}

// Distance fading: 0 where the technique runs in full, 1 where it has
// faded to normal mapping, linearly from frame.surface.fade_texels
// height-map texels a pixel (the footprint's major axis) to twice that, or
// from frame.surface.fade_distance world units from the eye to twice that,
// whichever fades more. Both 0: never.
fn fade_weight(s: SurfaceInput) -> f32 {
    var w = 0.0;
    let start_texels = frame.surface.fade_texels;
    if start_texels > 0.0 {
        let size = 1.0 / material.height_texel;
        let texels = max(length(s.duvdx * size), length(s.duvdy * size));
        w = max(w, texels / start_texels - 1.0);
    }
    let start_distance = frame.surface.fade_distance;
    if start_distance > 0.0 {
        w = max(w, s.eye_distance / start_distance - 1.0);
    }
    return clamp(w, 0.0, 1.0);
}

// Normal mapping at the polygon's own UV: what a technique fades to.
fn faded_surface(s: SurfaceInput) -> SurfaceOutput {
    var out = surface_unchanged(s);
    out.normal = detail_normal(s, s.uv);
    return out;
}

// A technique's output `out`, faded by w toward normal mapping.
fn fade_surface(s: SurfaceInput, out: SurfaceOutput, w: f32) -> SurfaceOutput {
    if w <= 0.0 {
        return out;
    }
    let flat = faded_surface(s);
    var f: SurfaceOutput;
    f.uv = mix(out.uv, flat.uv, w);
    f.normal = normalize(mix(out.normal, flat.normal, w));
    f.depth = mix(out.depth, 0.0, w);
    f.self_shadow = mix(out.self_shadow, 1.0, w);
    f.covered = out.covered || w >= 0.5;
    return f;
}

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
