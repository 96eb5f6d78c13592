// normal: tangent-space normal mapping (Peercy et al. 1997). The map's normal
// is expressed in the per-vertex tangent frame (T, B = sign * cross(N, T), N),
// interpolated across the triangle and not renormalised (MikkTSpace); the
// light and view vectors meet it after per-pixel normalisation.

#import texmap::forward_bindings::{material}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, surface_unchanged, detail_normal}

fn surface_normal(s: SurfaceInput) -> SurfaceOutput {
    var out = surface_unchanged(s);
    if material.has_normal != 0u {
        out.normal = detail_normal(s, s.uv);
    }
    return out;
}
