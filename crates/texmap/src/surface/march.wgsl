// Shared pieces of the height-field ray casts (parallax family).
//
// Depth is measured below the polygon in units of the height scale: the
// polygon is the top of the relief (height 1), the deepest point is at 1.

#define_import_path texmap::surface_march
#import texmap::forward_bindings::{frame, material, height_tex, tex_sampler}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, surface_unchanged, height_scale, depth_at, uv_per_depth, detail_normal, height_reads}

// A linear search along the view ray: the last sample above the surface and
// the first one below it.
struct March {
    ray_prev: f32,
    surf_prev: f32,
    ray: f32,
    surf: f32,
    hit: bool,
}

// Steps from depth 0 to depth 1 in `n` equal steps, starting at `uv0` and
// moving `uv_per_d` per unit depth, until the ray is below the surface.
fn linear_march(uv0: vec2<f32>, uv_per_d: vec2<f32>, n: u32, lod: f32) -> March {
    var m: March;
    m.ray_prev = 0.0;
    m.ray = 0.0;
    m.surf = depth_at(uv0, lod);
    m.surf_prev = m.surf;
    m.hit = m.surf <= 0.0;
    if m.hit {
        return m;
    }
    let step = 1.0 / f32(max(n, 1u));
    for (var i = 1u; i <= max(n, 1u); i = i + 1u) {
        let ray = f32(i) * step;
        let surf = depth_at(uv0 + uv_per_d * ray, lod);
        m.ray_prev = m.ray;
        m.surf_prev = m.surf;
        m.ray = ray;
        m.surf = surf;
        if ray >= surf {
            m.hit = true;
            break;
        }
    }
    return m;
}

// Number of linear steps for a view direction: `min_steps` looking straight
// down, growing with the angle to `max_steps` at grazing angles.
fn steps_for_angle(s: SurfaceInput) -> u32 {
    let cos_view = clamp(dot(s.to_eye, s.normal), 0.0, 1.0);
    let n = mix(f32(frame.surface.max_steps), f32(frame.surface.min_steps), cos_view);
    return u32(clamp(round(n), f32(frame.surface.min_steps), f32(frame.surface.max_steps)));
}

// The view ray's UV change per unit depth, `e.xy / e.z` in tangent space.
fn view_uv_per_depth(s: SurfaceInput) -> vec2<f32> {
    return uv_per_depth(s, -s.to_eye);
}

// The result of a ray cast that reached depth `d` at `uv`.
// Welsh 2004's offset-limited parallax shift for depth d (in units of the
// height scale) at s.uv: e.xy · d · scale, without the division by e.z.
fn limited_parallax_offset(s: SurfaceInput, d: f32) -> vec2<f32> {
    let dir = -s.to_eye;
    return height_scale() * vec2(dot(dir, s.grad_u), dot(dir, s.grad_v)) * d;
}

fn displaced(s: SurfaceInput, uv: vec2<f32>, d: f32) -> SurfaceOutput {
    var out = surface_unchanged(s);
    out.uv = uv;
    out.depth = d;
    out.normal = detail_normal(s, uv);
    return out;
}

// UV change per unit of depth *decrease* along the ray toward the light.
fn light_uv_per_rise(s: SurfaceInput) -> vec2<f32> {
    return -uv_per_depth(s, -s.to_light);
}

fn faces_light(s: SurfaceInput) -> bool {
    return frame.light_count > 0u && dot(s.normal, s.to_light) > 1e-3
        && frame.surface.self_shadow != 0u;
}

// Relief's hard shadow ray (Policarpo et al. 2005), shared by the techniques
// that find an exact hit: 0 where the surface at (uv, depth d) faces away
// from the light, or if any sample on the way up to the polygon toward the
// light lies below the height field, else 1.
fn relief_hard_shadow(s: SurfaceInput, uv: vec2<f32>, d: f32) -> f32 {
    if d <= 0.0 {
        return 1.0;
    }
    let rise = light_uv_per_rise(s);
    if faces_away_from_light(uv, rise) {
        return 0.0;
    }
    let n = max(frame.surface.shadow_steps, 1u);
    for (var i = 1u; i < n; i = i + 1u) {
        let ray = d * (1.0 - f32(i) / f32(n));
        let surf = depth_at(uv + rise * (d - ray), s.height_lod);
        if surf < ray - 1e-3 {
            return 0.0;
        }
    }
    return 1.0;
}

// Whether the full-resolution bilinear surface at `uv` falls toward the
// light faster than the light ray rises (`rise`: UV per unit of rise): the
// point faces away from the light and is in an attached shadow, whatever
// lies beyond. A ray that samples from a step along misses that on one-texel
// walls and needles, which it passes through. One gather.
fn faces_away_from_light(uv: vec2<f32>, rise: vec2<f32>) -> bool {
    let size = 1.0 / material.height_texel;
    let c = uv * size - 0.5;
    let cell = floor(c);
    let a = c - cell;
    let depth = corner_depths((cell + 1.0) / size);
    let e = depth.z - depth.w;
    let f = depth.x - depth.w;
    let k = depth.w - depth.z - depth.x + depth.y;
    // Depth change per texel, against the ray's rise in texels.
    let slope = vec2(e + k * a.y, f + k * a.x);
    return dot(slope, rise * size) < -1.0;
}

// The depths of the four texel centres around `corner` (in UV, the corner
// between them), with one gather of the height map: x: (u0, v1), y: (u1,
// v1), z: (u1, v0), w: (u0, v0).
fn corner_depths(corner: vec2<f32>) -> vec4<f32> {
    height_reads = height_reads + 1.0;
    let g = textureGather(0, height_tex, tex_sampler, corner);
    return select(vec4(1.0) - g, g, material.height_is_depth != 0u);
}
