// cone: relaxed cone stepping, Policarpo & Oliveira 2007 (GPU Gems 3,
// ch. 18). Each texel of the cone map holds the ratio (radius per unit of
// depth) of the widest upside-down cone standing on the surface there that
// a ray from the top can leave the solid only outside of, and the depth it
// stands on, so that one fetch serves a step. A ray at depth z over a
// surface point at depth d steps to that cone's boundary, by
// (d - z) * ratio / (ratio + speed) in depth, where speed is its horizontal
// travel per unit of depth; it crosses the surface at most once on the
// way, so the first step that lands below the surface brackets the hit,
// and a binary search on the height map refines it to a quarter of a
// texel. Self-shadowing is hard, as in relief, but the light ray is cone
// stepped too: from where it enters the relief down toward the hit; the
// pixel is shadowed if it meets the surface first (GPU Gems 3, ch. 18), or
// where the surface at the hit faces away from the light (cones, a texel
// wide at least, step over that on one-texel walls: on `spikes` at 75° the
// shadows agreed on 62.3% without this test, 86.0% with it).
// Cost: one cone-map read per step, up to cone_steps, then at most
// binary_steps height reads, then one gather and the light ray's steps.
// Artifacts: cones are bilinearly interpolated between texels and each step
// moves at least a texel (or 1/32 of the depth), so a feature thinner than
// that can be stepped over.

#import texmap::forward_bindings::{frame, material, tex_sampler}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, height_reads, surface_unchanged, depth_at}
#import texmap::surface_march::{view_uv_per_depth, displaced, light_uv_per_rise, faces_light, faces_away_from_light}
#import texmap::baked_maps::{cone_tex}

// Steps move the ray at least this many texels across the map, or this
// deep, whichever is less.
const CONE_MIN_STEP_TEXELS: f32 = 1.0;
const CONE_MIN_STEP_DEPTH: f32 = 0.03125;
// The binary search stops when the hit is bracketed this finely, across
// the map in texels and in depth.
const CONE_BRACKET_TEXELS: f32 = 0.25;
const CONE_BRACKET_DEPTH: f32 = 0.002;
// The light ray may meet the surface this many texels short of the point
// it lights (where it grazes the surface around it) and still light it.
const CONE_SHADOW_SLACK_TEXELS: f32 = 1.5;

struct ConeTexel {
    ratio: f32,
    depth: f32,
}

// The cone ratio (decoded from its square root) and 16-bit depth at uv.
fn cone_at(uv: vec2<f32>, lod: f32) -> ConeTexel {
    height_reads = height_reads + 1.0;
    let t = textureSampleLevel(cone_tex, tex_sampler, uv, lod);
    var c: ConeTexel;
    c.ratio = t.r * t.r;
    c.depth = (65280.0 * t.g + 255.0 * t.b) / 65535.0;
    return c;
}

// A cone-stepped ray from uv0 at depth 0, moving uv_per_d per unit depth:
// the last depth above the surface and the first below it (both the last
// depth reached, with hit false, if it stopped short after `steps` or at
// `until`).
struct ConeMarch {
    above: f32,
    below: f32,
    hit: bool,
}

fn cone_march(uv0: vec2<f32>, uv_per_d: vec2<f32>, until: f32, steps: u32, lod: f32) -> ConeMarch {
    let dims = vec2<f32>(textureDimensions(cone_tex, 0));
    // Horizontal travel per unit of depth, in map widths.
    let speed = length(uv_per_d * vec2(1.0, dims.y / dims.x));
    let min_step = min(CONE_MIN_STEP_TEXELS / (dims.x * max(speed, 1e-6)), CONE_MIN_STEP_DEPTH);
    var m: ConeMarch;
    m.above = 0.0;
    m.below = 0.0;
    m.hit = false;
    var z = 0.0;
    var c = cone_at(uv0, lod);
    for (var i = 0u; i < steps; i = i + 1u) {
        if z >= c.depth {
            m.below = z;
            m.hit = true;
            return m;
        }
        if z >= until {
            break;
        }
        m.above = z;
        z = min(z + max((c.depth - z) * c.ratio / (c.ratio + speed), min_step), until);
        c = cone_at(uv0 + uv_per_d * z, lod);
    }
    m.hit = z >= c.depth;
    if !m.hit {
        m.above = z;
    }
    m.below = z;
    return m;
}

fn surface_cone(s: SurfaceInput) -> SurfaceOutput {
    if material.has_height == 0u {
        return surface_unchanged(s);
    }
    let uv_per_d = view_uv_per_depth(s);
    let m = cone_march(s.uv, uv_per_d, 1.0, frame.surface.cone_steps, s.height_lod);
    var lo = m.above;
    var hi = m.below;
    let dims = vec2<f32>(textureDimensions(cone_tex, 0));
    let texels_per_depth = length(uv_per_d * dims);
    for (var i = 0u; i < frame.surface.binary_steps; i = i + 1u) {
        let gap = hi - lo;
        if gap * texels_per_depth <= CONE_BRACKET_TEXELS && gap <= CONE_BRACKET_DEPTH {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if mid >= depth_at(s.uv + uv_per_d * mid, s.height_lod) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    var out = displaced(s, s.uv + uv_per_d * hi, hi);
    if faces_light(s) {
        out.self_shadow = cone_shadow(s, out.uv, hi);
    }
    return out;
}

// 0 if the light ray, cone stepped from where it enters the relief down
// toward (uv, depth d), meets the surface more than CONE_SHADOW_SLACK_TEXELS
// of travel (or 0.003 in depth) before it, else 1.
fn cone_shadow(s: SurfaceInput, uv: vec2<f32>, d: f32) -> f32 {
    if d <= 0.0 {
        return 1.0;
    }
    let rise = light_uv_per_rise(s);
    if faces_away_from_light(uv, rise) {
        return 0.0;
    }
    let dims = vec2<f32>(textureDimensions(cone_tex, 0));
    let slack = max(CONE_SHADOW_SLACK_TEXELS / max(length(rise * dims), 1e-6), 0.003);
    let until = d - slack;
    if until <= 0.0 {
        return 1.0;
    }
    let m = cone_march(uv + rise * d, -rise, until, frame.surface.shadow_steps, s.height_lod);
    return select(1.0, 0.0, m.hit);
}
