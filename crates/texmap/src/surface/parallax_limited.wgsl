// parallax-limited: Welsh 2004, parallax with offset limiting. The division
// by e.z is dropped, uv' = uv + e.xy * depth(uv) * scale, so the offset never
// exceeds the height scale, however grazing the view. Cost: 1 height read.
// Artifacts: underestimates the shift at oblique angles (the relief looks
// flatter), but never smears.

#import texmap::forward_bindings::{material}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, surface_unchanged, depth_at}
#import texmap::surface_march::{limited_parallax_offset, displaced}

fn surface_parallax_limited(s: SurfaceInput) -> SurfaceOutput {
    if material.has_height == 0u {
        return surface_unchanged(s);
    }
    let d = depth_at(s.uv, s.height_lod);
    let cos_view = max(dot(s.to_eye, s.normal), 1e-4);
    return displaced(s, s.uv + limited_parallax_offset(s, d), d * cos_view);
}
