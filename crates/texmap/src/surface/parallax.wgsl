// parallax: Kaneko et al. 2001. One height read, then the texture is shifted
// by the view ray's tangent-space slope times the depth found there:
// uv' = uv + e.xy / e.z * depth(uv). Cost: 1 height read. Artifacts: the
// shift is only right where the depth varies slowly; at grazing angles
// e.xy / e.z grows without bound and the texture smears ("a mess of pixels").

#import texmap::forward_bindings::{material}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, surface_unchanged, depth_at}
#import texmap::surface_march::{view_uv_per_depth, displaced}

fn surface_parallax(s: SurfaceInput) -> SurfaceOutput {
    if material.has_height == 0u {
        return surface_unchanged(s);
    }
    let d = depth_at(s.uv, s.height_lod);
    return displaced(s, s.uv + view_uv_per_depth(s) * d, d);
}
