// relief: Policarpo, Oliveira & Comba 2005. A linear search whose step count
// grows with the angle between view and normal (min_steps to max_steps,
// 32 in the paper), then a binary search between the last two samples
// (8 steps: 2^8 = 256 subdivisions of one linear step). Self-shadowing is
// hard: a ray from the hit point toward the light is marched, and any sample
// below the surface shadows the pixel (no exact hit is needed); so does a
// surface facing away from the light at the hit, which the march's first
// sample, a step along, passes through on one-texel walls. Optional depth
// bias (the paper's code) shortens the ray's xy at grazing angles, which
// flattens the relief there but hides the linear search's misses.
// Cost: up to max_steps + binary_steps reads, plus the shadow march.
// Artifacts: features thinner than one linear step can be missed.

#import texmap::forward_bindings::{frame, material}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, surface_unchanged, depth_at}
#import texmap::surface_march::{linear_march, steps_for_angle, view_uv_per_depth, displaced, faces_light, relief_hard_shadow}

fn surface_relief(s: SurfaceInput) -> SurfaceOutput {
    if material.has_height == 0u {
        return surface_unchanged(s);
    }
    var uv_per_d = view_uv_per_depth(s);
    if frame.surface.depth_bias != 0u {
        let cos_view = clamp(dot(s.to_eye, s.normal), 0.0, 1.0);
        var db = 1.0 - cos_view;
        db = db * db;
        db = db * db;
        db = 1.0 - db * db;
        uv_per_d = uv_per_d * db;
    }
    let m = linear_march(s.uv, uv_per_d, steps_for_angle(s), s.height_lod);
    var lo = m.ray_prev;
    var hi = m.ray;
    if m.hit && hi > lo {
        for (var i = 0u; i < frame.surface.binary_steps; i = i + 1u) {
            let mid = 0.5 * (lo + hi);
            if mid >= depth_at(s.uv + uv_per_d * mid, s.height_lod) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
    }
    let refined = m.hit && hi > lo && frame.surface.binary_steps > 0u;
    let d = select(hi, 0.5 * (lo + hi), refined);
    var out = displaced(s, s.uv + uv_per_d * d, d);
    if faces_light(s) {
        // The shadow ray starts on the surface: without a refinement the
        // hit lies up to one linear step below it, and would shadow itself.
        var start = d;
        if !refined {
            start = min(d, depth_at(out.uv, s.height_lod));
        }
        out.self_shadow = relief_hard_shadow(s, out.uv, start);
    }
    return out;
}
