// steep: a fixed-step linear search along the view ray and nothing more,
// the baseline every engine starts from. Cost: `max_steps` height reads at
// most. Artifacts: stair-stepping ("layers") with a step of 1/max_steps of
// the depth range, and thin features missed between samples.

#import texmap::forward_bindings::{frame, material}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, surface_unchanged}
#import texmap::surface_march::{linear_march, view_uv_per_depth, displaced}

fn surface_steep(s: SurfaceInput) -> SurfaceOutput {
    if material.has_height == 0u {
        return surface_unchanged(s);
    }
    let uv_per_d = view_uv_per_depth(s);
    let m = linear_march(s.uv, uv_per_d, frame.surface.max_steps, s.height_lod);
    return displaced(s, s.uv + uv_per_d * m.ray, m.ray);
}
