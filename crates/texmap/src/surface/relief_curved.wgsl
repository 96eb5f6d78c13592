// relief-curved: relief mapping on curved surfaces, Oliveira & Policarpo
// 2005. The surface around the pixel is the quadric z = a x² + b y² fitted
// at the vertices (in the tangent frame, interpolated across triangles), so
// a straight view ray entering at the pixel sinks below the curved top of
// the relief as depth t + q t², q = (a e_x² + b e_y²) / scale, e the ray's
// tangent-plane travel per unit of depth (their distance PQ = P_z −
// (a P_x² + b P_y²), in units of the height scale). On a convex surface
// (q < 0) the ray rises out of the relief again at t = −1/q: if it meets the
// height field on neither side of that, it misses the object and the pixel
// is discarded, so the silhouette shows the relief. Otherwise relief's
// linear + binary search runs over the bent depth, with relief's hard
// self-shadow ray (on the tangent plane).
// Cost: relief's (≤ max_steps + binary_steps reads, + shadow_steps).
// Artifacts: the quadric has no xy term, so it is exact only where the
// tangent frame follows the principal directions; UVs follow the tangent
// plane, so texture spacing stretches slightly toward the silhouette.

#import texmap::forward_bindings::{frame, material}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, surface_unchanged, height_scale, depth_at}
#import texmap::surface_march::{steps_for_angle, view_uv_per_depth, displaced, faces_light, relief_hard_shadow}

fn surface_relief_curved(s: SurfaceInput) -> SurfaceOutput {
    if material.has_height == 0u {
        return surface_unchanged(s);
    }
    let uv_per_d = view_uv_per_depth(s);
    let q = curved_sink(s);
    // Where the ray reaches the bottom of the relief, or rises out of it.
    var t_end = 1.0;
    var exits = false;
    if abs(q) > 1e-6 {
        let disc = 1.0 + 4.0 * q;
        if disc >= 0.0 {
            t_end = (sqrt(disc) - 1.0) / (2.0 * q);
        } else {
            t_end = -1.0 / q;
            exits = true;
        }
    }
    let n = steps_for_angle(s);
    var prev = 0.0;
    var t = 0.0;
    var hit = 0.0 >= depth_at(s.uv, s.height_lod);
    for (var i = 1u; i <= n && !hit; i = i + 1u) {
        prev = t;
        t = t_end * f32(i) / f32(n);
        hit = t + q * t * t >= depth_at(s.uv + uv_per_d * t, s.height_lod);
    }
    if !hit && exits {
        var out = surface_unchanged(s);
        out.covered = false;
        return out;
    }
    var lo = prev;
    var hi = t;
    if hit && hi > lo {
        for (var i = 0u; i < frame.surface.binary_steps; i = i + 1u) {
            let mid = 0.5 * (lo + hi);
            if mid + q * mid * mid >= depth_at(s.uv + uv_per_d * mid, s.height_lod) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
    }
    let refined = hit && hi > lo && frame.surface.binary_steps > 0u;
    let d = select(hi, 0.5 * (lo + hi), refined);
    var out = displaced(s, s.uv + uv_per_d * d, d);
    if faces_light(s) {
        var start = d + q * d * d;
        if !refined {
            start = min(start, depth_at(out.uv, s.height_lod));
        }
        out.self_shadow = relief_hard_shadow(s, out.uv, start);
    }
    return out;
}

// q of the bent depth t + q t² along the view ray: the quadric's height at
// the ray's tangent-plane offset per unit depth squared, in height-scale
// units.
fn curved_sink(s: SurfaceInput) -> f32 {
    let t_hat = normalize(s.tangent - s.normal * dot(s.tangent, s.normal) + vec3(1e-12));
    var b_hat = cross(s.normal, t_hat);
    b_hat = b_hat * select(1.0, -1.0, dot(b_hat, s.bitangent) < 0.0);
    let e = -s.to_eye;
    let down = max(-dot(e, s.normal), 1e-4);
    let hs = height_scale();
    let ex = dot(e, t_hat) / down * hs;
    let ey = dot(e, b_hat) / down * hs;
    return (s.curvature.x * ex * ex + s.curvature.y * ey * ey) / max(hs, 1e-12);
}
