// horizon: horizon mapping (Max 1988), with the horizon of 8 directions per
// texel in two RGBA maps and basis textures that weight them for the light's
// tangent-space direction (Sloan & Cohen 2000). Shading is normal mapping;
// the light reaches a pixel when its elevation above the surface's tangent
// plane clears the horizon interpolated at the light's azimuth. The step is
// softened to a band of ±HORIZON_BAND around the horizon.
// Cost: one normal fetch and four map fetches.
// Artifacts: no parallax; between the 8 baked directions the horizon is
// interpolated linearly, so a narrow feature seen from between two of them
// casts a wider or narrower shadow.

const HORIZON_BAND: f32 = 0.0175; // 1° in radians
const HALF_PI: f32 = 1.5707964;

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
    let weight = dot(wa, vec4(1.0)) + dot(wb, vec4(1.0));
    let horizon = (dot(wa, ha) + dot(wb, hb)) / max(weight, 1e-4) * HALF_PI;
    let elevation = asin(clamp(dot(s.to_light, s.normal), -1.0, 1.0));
    return smoothstep(horizon - HORIZON_BAND, horizon + HORIZON_BAND, elevation);
}
