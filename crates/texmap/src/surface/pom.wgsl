// pom: parallax occlusion mapping, Tatarchuk 2006. A linear search whose
// sample count goes from min_steps (looking straight down) to max_steps (at
// grazing angles; the DirectX SDK sample uses 8 to 50), ended by the
// intersection of the view ray with the line through the last two height
// samples, with no binary search. Soft self-shadowing: 8 height samples along
// the light ray, each weighted by its distance from the hit; the largest sets
// the amount of shadow, spread over `shadow_softness`. The light ray starts
// from two more line fits (regula falsi, with the Illinois halving of the
// end kept twice) inside the last linear step, not from the displayed hit,
// which often lies inside the relief beside a steep edge and would shadow
// itself (plain regula falsi keeps one end on a steep step and stays
// inside too: the brick field at 256² and scale 0.1, seen at 60°, read
// 95.0–97.2% agreement, 96.0–98.1% with the halving); its samples read
// full-resolution heights, since the blurred levels the view ray reads at
// a distance lower narrow occluders (`wall` at 75° with the bevy preset:
// 95.7% agreement with the exact shadows, from 92.3%; Godot's rock map at
// 60°: 95.4%, from 94.3%).
// Where the surface there falls toward the light faster than the light ray
// rises, the point faces away from the light and is dark at once: the
// samples, an eighth of the ray apart, pass through one-texel walls
// (`spikes` at 60°: 88.6% agreement with this test, 79.7% without; Godot's
// bricks: 98.7%, from 95.8%).
// Cost: up to max_steps reads plus 11 for the shadow (one a gather).
// Artifacts: the linear fit rounds sharp corners; thin features can be
// missed between samples.

#import texmap::forward_bindings::{frame, material}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, surface_unchanged, depth_at}
#import texmap::surface_march::{linear_march, steps_for_angle, view_uv_per_depth, displaced, light_uv_per_rise, faces_light, faces_away_from_light}

// Line fits that place the light ray's start (one height read each).
const POM_SHADOW_FITS: u32 = 2u;

fn surface_pom(s: SurfaceInput) -> SurfaceOutput {
    if material.has_height == 0u {
        return surface_unchanged(s);
    }
    let uv_per_d = view_uv_per_depth(s);
    let m = linear_march(s.uv, uv_per_d, steps_for_angle(s), s.height_lod);
    var d = m.ray;
    var shadow_d = d;
    if m.hit && m.ray > m.ray_prev {
        d = line_fit(m.ray_prev, m.surf_prev, m.ray, m.surf);
        shadow_d = d;
        if faces_light(s) {
            // The light ray starts from POM_SHADOW_FITS more fits, each on
            // the side of the last that brackets the hit (regula falsi):
            // from the first, often inside the relief beside a steep
            // edge, it would shadow itself.
            var a = m.ray_prev;
            var surf_a = m.surf_prev;
            var b = m.ray;
            var surf_b = m.surf;
            // Which end the last fit replaced: 1 = b, -1 = a, 0 = none yet.
            var side = 0;
            for (var i = 0u; i < POM_SHADOW_FITS; i = i + 1u) {
                let surf_d = depth_at(s.uv + uv_per_d * shadow_d, s.height_lod);
                if shadow_d >= surf_d {
                    b = shadow_d;
                    surf_b = surf_d;
                    if side == 1 {
                        // Illinois: the kept end's gap halved.
                        surf_a = a - 0.5 * (a - surf_a);
                    }
                    side = 1;
                } else {
                    a = shadow_d;
                    surf_a = surf_d;
                    if side == -1 {
                        surf_b = b - 0.5 * (b - surf_b);
                    }
                    side = -1;
                }
                shadow_d = line_fit(a, surf_a, b, surf_b);
            }
        }
    }
    var out = displaced(s, s.uv + uv_per_d * d, d);
    if faces_light(s) {
        out.self_shadow = pom_soft_shadow(s, s.uv + uv_per_d * shadow_d, shadow_d);
    }
    return out;
}

// Where the ray meets the line through the surface samples at ray depths
// a (above the surface there) and b (below).
fn line_fit(a: f32, surf_a: f32, b: f32, surf_b: f32) -> f32 {
    let before = a - surf_a;
    let after = b - surf_b;
    let t = clamp(before / min(before - after, -1e-6), 0.0, 1.0);
    return a + (b - a) * t;
}

fn pom_soft_shadow(s: SurfaceInput, uv: vec2<f32>, d: f32) -> f32 {
    if d <= 0.0 {
        return 1.0;
    }
    let rise = light_uv_per_rise(s);
    if faces_away_from_light(uv, rise) {
        return 0.0;
    }
    var occlusion = 0.0;
    let n = 8u;
    for (var i = 1u; i <= n; i = i + 1u) {
        let f = f32(i) / f32(n);
        let ray = d * (1.0 - f);
        let surf = depth_at(uv + rise * (d - ray), 0.0);
        // How far the surface rises above the ray, fading with distance.
        occlusion = max(occlusion, (ray - surf) * (1.0 - 0.5 * f));
    }
    let softness = max(frame.surface.softness, 1e-4);
    return 1.0 - clamp(occlusion / softness, 0.0, 1.0);
}
