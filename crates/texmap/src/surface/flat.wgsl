// flat: the plain texture with the interpolated vertex normal.

#import texmap::surface_api::{SurfaceInput, SurfaceOutput, surface_unchanged}

fn surface_flat(s: SurfaceInput) -> SurfaceOutput {
    return surface_unchanged(s);
}
