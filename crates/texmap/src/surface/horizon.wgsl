// horizon: horizon mapping (Max 1988), with the horizon of 8 directions per
// texel in two RGBA maps and basis textures that weight them for the light's
// tangent-space direction (Sloan & Cohen 2000). Shading is normal mapping,
// at the offset-limited parallax UV (Welsh 2004), refined by secant steps
// where they converge (parallax_depth), unless `parallax-offset` is off; the light
// reaches a pixel when its elevation above the surface's tangent plane
// clears the horizon at the light's azimuth.
//
// Between directions. The tangents of the horizons of the two directions
// either side of the light, at a and b, are weighed by sin(b − θ)/sin(b − a)
// and sin(θ − a)/sin(b − a) (the basis maps): exact where the tangent is a
// sinusoid of the azimuth, as for a plane or a straight occluding edge, but
// not for a compact occluder, whose shadow turns with the light about it
// and which one direction may see and the other miss. So each direction's
// horizon is also turned toward the light: two more maps hold the UV
// distance D to the sample that sets each horizon, and the ray of direction
// k from q = uv + D (l − k) (l, k unit UV vectors) passes the light's ray at
// distance D. Where q's own distance agrees with D (within 30% and two
// texels) its horizon sample, tan(angle)·D_q above q, lies on the light's
// ray, and its elevation seen from uv's own height is the turned horizon.
// D is tried from both directions, as the light's ray may meet what only
// one of them sees. Where the turned and the interpolated horizons agree
// within HORIZON_GATE the interpolated one is kept, since it is exact for
// planes and edges while a turned sample lies up to a few texels off the
// ray.
//
// The step is softened to a band of ±HORIZON_BAND around the horizon.
// Cost: 4 height reads for the parallax and 1 normal fetch; 2 basis, 4 angle
// and distance fetches and 1 height read at uv; per direction and candidate
// distance a distance fetch, an angle fetch and a height read (21 fetches
// in all, at most 9 of them height reads).
// Artifacts: Welsh's parallax (too flat at grazing angles); several
// occluders at once are still interpolated between the directions, and the
// angles between texels (the maps are baked at four times the height
// map's resolution up to 1024 texels, twice up to 2048), so shadow edges
// move by up to about a texel.

#import texmap::forward_bindings::{frame, material, tex_sampler}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, surface_unchanged, height_scale, height_at, depth_at, detail_normal}
#import texmap::surface_march::{limited_parallax_offset, faces_light}
#import texmap::baked_maps::{horizon_a_tex, horizon_b_tex, horizon_basis_a_tex, horizon_basis_b_tex, horizon_dist_a_tex, horizon_dist_b_tex}

const HORIZON_BAND: f32 = 0.0175; // 1° in radians
// Height reads of the parallax: Welsh's and three iterates (parallax_depth).
// Head-on, the p95 UV error went from 0.94 texels with one read to 0.27 on
// `wall`, and from 1.78 to 0.32 on Godot's rock; a fifth read moved it by
// 0.05 on the rock and bricks maps cut to 256².
const HORIZON_PARALLAX_READS: u32 = 4u;
// An iterate is taken where its residual is at most this share of Welsh's
// own: where the iteration at least halves it, it converges.
const HORIZON_PARALLAX_CONVERGED: f32 = 0.5;
// Below this change of f between iterates the secant is taken as flat and
// the iteration steps as d ← depth(uv + shift(d)) instead.
const HORIZON_SECANT_EPS: f32 = 1e-6;
const HALF_PI: f32 = 1.5707964;
// Angles are capped below 90° before their tangents are taken (89°).
const HORIZON_STEEPEST: f32 = 1.5533;
// `bake::horizon::DISTANCE_RANGE`: the farthest distance stored, UV units.
const HORIZON_DISTANCE_RANGE: f32 = 4.0;
// A turned sample counts where q's distance is within this share of D, plus
// HORIZON_SLACK_TEXELS.
const HORIZON_DISTANCE_TOLERANCE: f32 = 0.3;
const HORIZON_SLACK_TEXELS: f32 = 2.0;
// Horizons below the tangent plane are stored as 0, which says nothing of
// how far below their samples lie: such a horizon is not turned.
const HORIZON_FLAT: f32 = 0.01;
// Turned and interpolated horizons closer than this (2°) keep the latter.
const HORIZON_GATE: f32 = 0.035;

fn surface_horizon(s: SurfaceInput) -> SurfaceOutput {
    var out = surface_unchanged(s);
    var uv = s.uv;
    if material.has_height != 0u && frame.surface.parallax_offset != 0u {
        uv = s.uv + limited_parallax_offset(s, parallax_depth(s));
        out.uv = uv;
    }
    if material.has_normal != 0u {
        out.normal = detail_normal(s, uv);
    }
    if material.has_height != 0u && faces_light(s) {
        out.self_shadow = horizon_visibility(s, uv);
    }
    return out;
}

// The depth at which the offset-limited parallax shift is taken. Welsh's
// one read takes d1 = depth(uv). The shift is linear in d, so the view
// ray's hit is a root of f(d) = depth(uv + shift(d)) − d, where f(0) = d1
// ≥ 0: each further read gives f at the last iterate. Until some f < 0 the
// next iterate is the secant's root through the last two (exact on a
// planar patch, where iterating d ← depth(uv + shift(d)) converges only
// while the slope along the shift is under 1, and slowly near it; Premecz
// 2006 takes that slope from the normal map, here it comes from the
// reads). Once an f < 0 brackets a root, the secant runs through the last
// iterate and the last one of the other sign (false position), so the
// iterates stay about the crossing, a step's wall included. Where a grazing
// ray passes an edge the iterates may still jump between the near and the
// far surface, and the shading streaks along steep edges. So the iterate
// with the least residual |f| is used where that is at most half Welsh's
// own residual; else the last false-position root where a root was
// bracketed (a wall, whose f jumps across it rather than through 0),
// else Welsh's depth.
fn parallax_depth(s: SurfaceInput) -> f32 {
    let first = depth_at(s.uv, s.height_lod);
    var d = first;
    var best = first;
    var least = 2.0;
    var welsh = 2.0;
    // The previous iterate and its f: d = 0, where f(0) = d1.
    var prev = vec2(0.0, first);
    // The last (d, f) with f >= 0 (the ray above the surface), and with
    // f < 0 (below it; none while below.x < 0).
    var above = prev;
    var below = vec2(-1.0);
    for (var i = 1u; i < HORIZON_PARALLAX_READS; i++) {
        let f = depth_at(s.uv + limited_parallax_offset(s, d), s.height_lod) - d;
        let residual = abs(f);
        if i == 1u {
            welsh = residual;
        }
        if residual < least {
            least = residual;
            best = d;
        }
        if f >= 0.0 {
            above = vec2(d, f);
        } else {
            below = vec2(d, f);
        }
        // The secant's other point: the previous iterate, or once a root is
        // bracketed the last iterate of the other sign.
        var other = prev;
        if below.x >= 0.0 {
            other = select(above, below, f >= 0.0);
        }
        let run = f - other.y;
        let secant = select(d + f, d - f * (d - other.x) / run, abs(run) > HORIZON_SECANT_EPS);
        prev = vec2(d, f);
        d = clamp(secant, 0.0, 1.0);
    }
    if least < HORIZON_PARALLAX_CONVERGED * welsh {
        return best;
    }
    return select(first, d, below.x >= 0.0);
}

// The maps hold the axis directions (0, 2, 4, 6: 0°, 90°, 180°, 270°) in
// horizon_a, horizon_basis_a and horizon_dist_a and the diagonals (1, 3, 5,
// 7) in the b maps, channel k / 2: the two directions either side of the
// light lie in different maps, so each is read from one.

// Where map t holds uv: a map baked finer than the height map has its
// first texel on the height map's first texel centre
// (`bake::horizon::upsampled`), half a height texel less half its own
// texel from where a texture's texels lie.
fn horizon_map_uv(t: texture_2d<f32>, uv: vec2<f32>) -> vec2<f32> {
    let size = vec2<f32>(textureDimensions(t));
    return uv - (0.5 * material.height_texel - 0.5 / size);
}

// Horizon elevation of channel c of angle map t at uv, radians, filtered.
fn horizon_angle(t: texture_2d<f32>, c: u32, uv: vec2<f32>, lod: f32) -> f32 {
    return textureSampleLevel(t, tex_sampler, horizon_map_uv(t, uv), lod)[c] * HALF_PI;
}

// UV distance to the sample that sets channel c's horizon in distance map
// t, at the texel holding uv (distances are not filtered: they jump
// between occluders).
fn horizon_distance(t: texture_2d<f32>, c: u32, uv: vec2<f32>) -> f32 {
    let size = textureDimensions(t);
    let texel = min(vec2<u32>(fract(horizon_map_uv(t, uv)) * vec2<f32>(size)), size - 1u);
    let code = textureLoad(t, texel, 0)[c];
    let n = f32(max(size.x, size.y));
    return (exp2(code * log2(1.0 + HORIZON_DISTANCE_RANGE * n)) - 1.0) / n;
}

// Unit UV vector of direction k: its lattice step (1, 0), (1, 1), … over
// the map's size.
fn horizon_direction(k: u32, size: vec2<u32>) -> vec2<f32> {
    let a = f32(k) * 0.7853982;
    let step = round(vec2(cos(a), sin(a)));
    return normalize(step / vec2<f32>(size));
}

// Direction k's horizon (channel k / 2 of angle map t and distance map td)
// turned toward the light (unit UV vector l) from uv at height z (UV
// units; a height of 1 stands uv_height tall), for the candidate distances
// d0 and d1; `unturned` where no candidate holds.
fn horizon_toward(
    t: texture_2d<f32>,
    td: texture_2d<f32>,
    k: u32,
    uv: vec2<f32>,
    z: f32,
    uv_height: f32,
    l: vec2<f32>,
    d0: f32,
    d1: f32,
    unturned: f32,
    lod: f32,
) -> f32 {
    let size = textureDimensions(t);
    let uk = horizon_direction(k, size);
    let shift = l - uk;
    let slack = HORIZON_SLACK_TEXELS / f32(max(size.x, size.y));
    let c = k / 2u;
    var best = -1.0;
    for (var i = 0u; i < 2u; i++) {
        let d = select(d1, d0, i == 0u);
        let q = uv + d * shift;
        let dq = horizon_distance(td, c, q);
        if d > 0.0 && dq > 0.0 && abs(dq - d) <= HORIZON_DISTANCE_TOLERANCE * d + slack {
            // q's horizon is set by the sample x = q + dq·k, tan(angle)·dq
            // above q; seen from uv at its own height z:
            let angle = horizon_angle(t, c, q, lod);
            if angle > HORIZON_FLAT {
                let zq = height_at(q, lod) * uv_height;
                let zx = zq + tan(min(angle, HORIZON_STEEPEST)) * dq;
                let r = length(shift * d + uk * dq);
                best = max(best, atan(max((zx - z) / r, 0.0)));
            }
        }
    }
    return select(best, unturned, best < 0.0);
}

// 1 where the light clears the horizon at uv, 0 below it.
fn horizon_visibility(s: SurfaceInput, uv: vec2<f32>) -> f32 {
    // The light's azimuth in UV space: its tangent-plane part, measured
    // along the directions in which u and v grow.
    let across = s.to_light - s.normal * dot(s.to_light, s.normal);
    let dir = vec2(dot(s.grad_u, across), dot(s.grad_v, across));
    if dot(dir, dir) < 1e-12 {
        return 1.0;
    }
    let l = normalize(dir);
    // Inside the basis maps' unit circle, clear of their wrapping edge.
    let at = vec2(0.5) + 0.45 * l;
    let axes = textureSampleLevel(horizon_basis_a_tex, tex_sampler, at, 0.0);
    let diagonals = textureSampleLevel(horizon_basis_b_tex, tex_sampler, at, 0.0);
    // The axis and the diagonal with the most weight: the two either side.
    var ca = 0u;
    var cb = 0u;
    for (var c = 1u; c < 4u; c++) {
        if axes[c] > axes[ca] {
            ca = c;
        }
        if diagonals[c] > diagonals[cb] {
            cb = c;
        }
    }
    let wa = axes[ca];
    let wb = diagonals[cb];
    // The maps, baked finer than the height map, are read at its level: one
    // level sharper than their footprint. Averaged horizons are not those
    // of the averaged surface and move the shadow's edge (at their own
    // level, the rock at a 10° sun agreed on 94.8% of pixels, not 95.4%).
    let lod = s.height_lod;
    let da = horizon_distance(horizon_dist_a_tex, ca, uv);
    let db = horizon_distance(horizon_dist_b_tex, cb, uv);
    let aa = horizon_angle(horizon_a_tex, ca, uv, lod);
    let ab = horizon_angle(horizon_b_tex, cb, uv, lod);
    let steepest = HORIZON_STEEPEST;
    let blended = atan(wa * tan(min(aa, steepest)) + wb * tan(min(ab, steepest)));
    // Heights in UV units, as the bake's angles and distances: the height
    // scale is in world units, and UV per world length is the square root
    // of the UV area a unit of surface covers.
    let uv_height = height_scale() * sqrt(length(cross(s.grad_u, s.grad_v)));
    let z = height_at(uv, lod) * uv_height;
    let ha = horizon_toward(horizon_a_tex, horizon_dist_a_tex, 2u * ca, uv, z, uv_height, l, da, db, aa, lod);
    let hb = horizon_toward(horizon_b_tex, horizon_dist_b_tex, 2u * cb + 1u, uv, z, uv_height, l, da, db, ab, lod);
    let turned = atan(wa * tan(min(ha, steepest)) + wb * tan(min(hb, steepest)));
    let horizon = select(turned, blended, abs(turned - blended) < HORIZON_GATE);
    let elevation = asin(clamp(dot(s.to_light, s.normal), -1.0, 1.0));
    return smoothstep(horizon - HORIZON_BAND, horizon + HORIZON_BAND, elevation);
}
