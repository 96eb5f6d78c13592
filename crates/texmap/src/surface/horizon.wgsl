// horizon: horizon mapping (Max 1988), with the horizon of 8 directions per
// texel in two RGBA maps and basis textures that weight them for the light's
// tangent-space direction (Sloan & Cohen 2000). Shading is normal mapping;
// the light reaches a pixel when its elevation above the surface's tangent
// plane clears the horizon interpolated at the light's azimuth. The
// tangents of the horizons of the two directions either side of it, at a
// and b, are weighed by sin(b − θ)/sin(b − a) and sin(θ − a)/sin(b − a)
// (the basis maps; b − a is 45° on a square map, and follows the map's
// own diagonals on another), exact where the tangent is a sinusoid of the
// azimuth, as for a straight occluding edge; linear weights on the angles
// read it low between directions. The step is
// softened to a band of ±HORIZON_BAND around the horizon.
// Cost: one normal fetch and four map fetches.
// Artifacts: no parallax; curved or several occluders are still
// interpolated between the 8 baked directions, and the angles between
// texels, so shadow edges move by up to about a texel.

const HORIZON_BAND: f32 = 0.0175; // 1° in radians
const HALF_PI: f32 = 1.5707964;
// Angles are capped below 90° before their tangents are taken (89°).
const HORIZON_STEEPEST: f32 = 1.5533;

fn surface_horizon(s: SurfaceInput) -> SurfaceOutput {
    var out = surface_unchanged(s);
    if material.has_normal != 0u {
        out.normal = detail_normal(s, s.uv);
    }
    if material.has_height != 0u && faces_light(s) {
        out.self_shadow = horizon_visibility(s);
    }
    return out;
}

// 1 where the light clears the horizon at s.uv, 0 below it.
fn horizon_visibility(s: SurfaceInput) -> f32 {
    // The light's azimuth in UV space: its tangent-plane part, measured
    // along the directions in which u and v grow.
    let across = s.to_light - s.normal * dot(s.to_light, s.normal);
    let dir = vec2(dot(s.grad_u, across), dot(s.grad_v, across));
    if dot(dir, dir) < 1e-12 {
        return 1.0;
    }
    // Inside the basis maps' unit circle, clear of their wrapping edge.
    let at = vec2(0.5) + 0.45 * normalize(dir);
    let wa = textureSampleLevel(horizon_basis_a_tex, tex_sampler, at, 0.0);
    let wb = textureSampleLevel(horizon_basis_b_tex, tex_sampler, at, 0.0);
    let ha = textureSampleLevel(horizon_a_tex, tex_sampler, s.uv, s.height_lod);
    let hb = textureSampleLevel(horizon_b_tex, tex_sampler, s.uv, s.height_lod);
    let steepest = vec4(HORIZON_STEEPEST);
    let tangent = dot(wa, tan(min(ha * HALF_PI, steepest))) + dot(wb, tan(min(hb * HALF_PI, steepest)));
    let horizon = atan(tangent);
    let elevation = asin(clamp(dot(s.to_light, s.normal), -1.0, 1.0));
    return smoothstep(horizon - HORIZON_BAND, horizon + HORIZON_BAND, elevation);
}
