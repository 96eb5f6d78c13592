// bump: Blinn 1978. The height map displaces the surface along its normal,
// P' = P + h(u,v) N; the perturbed normal is N - grad_s(h), where the surface
// gradient grad_s(h) = h_u grad(u) + h_v grad(v) is built from the height
// map's partial derivatives (central differences, taken on the fly) and the
// surface's parametrisation (from screen-space derivatives).

#import texmap::forward_bindings::{material}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, surface_unchanged, height_gradient_normal}

fn surface_bump(s: SurfaceInput) -> SurfaceOutput {
    var out = surface_unchanged(s);
    if material.has_height != 0u {
        out.normal = height_gradient_normal(s, s.uv);
    }
    return out;
}
