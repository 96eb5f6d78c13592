// qdm: quadtree displacement mapping, an exact height-field trace over a
// maximum mipmap (Tevs, Ihrke & Seidel 2008; Drobot 2009).
//
// The height field is the GPU's bilinear surface: one bilinear patch per
// cell between four texel centres. Level 0 of the maximum mipmap holds
// each cell's highest point (its highest corner), and each level above
// holds the highest point of 2×2 nodes below it (bake/max_mip.rs). The view
// ray starts at the polygon (depth 0) in a node a quarter to an eighth as
// wide as its whole path through the relief:
// - where the ray is above a node's highest point and reaches that depth
//   inside the node, it moves down to it and the trace descends a level;
// - where it leaves the node first, it moves to the node's border and the
//   trace climbs a level, skipping the whole node;
// - where it is below a node's highest point, the trace descends;
// - in a cell of level 0, the ray meets the cell's patch where a quadratic
//   has its first root (the patch is bilinear along a line), read with one
//   gather of its four corners. Nothing is sampled between steps, so no
//   feature is too thin to hit.
// After leaving a node the trace climbs a level only where the ray leaves
// the node's parent too: a parent it stays in reaches above the ray, or the
// trace would not have descended into it.
// The light ray is traced the same way, upward from the hit: the pixel is
// shadowed if any patch on the way rises above it, or at once where the
// hit patch itself falls toward the light faster than the ray rises.
// Cost: one gather of the maximum mipmap a block of four sibling nodes
// above level 0 entered (the ray's next node is often a sibling, already
// read), one gather of the height map a cell tested, for the view ray and
// for the light ray (at most qdm_steps nodes and cells each).
// Every read is at full resolution: far away, where a pixel covers many
// texels, it aliases as any level-0 trace does.
// Artifacts: none from sampling. The nodes' depths are read to 8 bits,
// rounded toward the top (a looser bound, never a wrong one: one gather
// then serves four nodes; 16 bits in two gathers read 19.0 a pixel on
// `shapes` at 75° against 20.1), and the height map itself is read as
// 16-bit floats.

#import texmap::forward_bindings::{frame, material, height_tex, tex_sampler}
#import texmap::surface_api::{SurfaceInput, SurfaceOutput, height_reads, surface_unchanged}
#import texmap::surface_march::{view_uv_per_depth, displaced, light_uv_per_rise, faces_light, corner_depths}
#import texmap::baked_maps::{max_mip_tex}

// A node is taken this much higher than its stored top, for the height
// map's 16-bit float reads.
const QDM_DEPTH_EPS: f32 = 0.0005;
// How far past a node's border, in cells, a position is taken to pick the
// next node.
const QDM_NUDGE: f32 = 0.001;
// The light ray may meet the surface this many texels short of the point
// it lights (where it grazes the surface around it) and still light it.
const QDM_SHADOW_SLACK_TEXELS: f32 = 1.5;
// Levels the atlas can hold (maps up to 2^15 texels a side).
const QDM_MAX_LEVELS: u32 = 16u;

// The levels' places in the atlas and their sizes in nodes (level 0 at the
// origin, level 1 to its right, each next one below the one before), the
// top level, and the map's size in cells: set by qdm_setup.
var<private> qdm_origin: array<vec2<u32>, 16>;
var<private> qdm_size: array<vec2<u32>, 16>;
var<private> qdm_top: u32;
var<private> qdm_cells: vec2<f32>;
var<private> qdm_inv_cells: vec2<f32>;
var<private> qdm_inv_atlas: vec2<f32>;
// The depth gradient, per cell, of the patch the view ray hits (0 where it
// reaches the bottom without a hit): set by qdm_trace.
var<private> qdm_hit_slope: vec2<f32>;

fn qdm_setup() {
    let dims = textureDimensions(height_tex, 0);
    qdm_cells = vec2<f32>(dims);
    qdm_inv_cells = 1.0 / qdm_cells;
    qdm_inv_atlas = 1.0 / vec2<f32>(textureDimensions(max_mip_tex, 0));
    var size = dims;
    var y = 0u;
    qdm_origin[0] = vec2(0u, 0u);
    qdm_size[0] = size;
    qdm_top = 0u;
    for (var k = 1u; k < QDM_MAX_LEVELS; k = k + 1u) {
        if size.x <= 1u && size.y <= 1u {
            break;
        }
        size = (size + 1u) / 2u;
        qdm_origin[k] = vec2(dims.x, y);
        qdm_size[k] = size;
        qdm_top = k;
        y = y + size.y;
    }
}

// The last block of four sibling nodes read: its level, its index (the
// nodes' own halved) and its nodes' least depths.
var<private> qdm_block_level: u32 = 0u;
var<private> qdm_block: vec2<u32> = vec2(0xffffffffu);
var<private> qdm_block_tops: vec4<f32>;

// The least depth (highest point) under a node, less than 1/256 above it:
// one gather reads the high bytes of the node and its three siblings,
// which a ray moving on inside their parent visits next (on `shapes` at 75°
// a read a node read 24.6 a pixel, a read a block 20.1).
fn node_depth(level: u32, node: vec2<u32>) -> f32 {
    let block = node >> vec2(1u);
    if level != qdm_block_level || any(block != qdm_block) {
        height_reads = height_reads + 1.0;
        let corner = vec2<f32>(qdm_origin[level] + block * 2u + 1u);
        let g = textureGather(0, max_mip_tex, tex_sampler, corner * qdm_inv_atlas);
        qdm_block_tops = g * (65280.0 / 65535.0) - QDM_DEPTH_EPS;
        qdm_block_level = level;
        qdm_block = block;
    }
    // x: (left, bottom), y: (right, bottom), z: (right, top), w: (left, top).
    let side = node & vec2(1u);
    let top_row = select(qdm_block_tops.w, qdm_block_tops.z, side.x == 1u);
    let bottom_row = select(qdm_block_tops.x, qdm_block_tops.y, side.x == 1u);
    return select(top_row, bottom_row, side.y == 1u);
}

// A ray in cell coordinates (texel centres at integers): where it starts
// and the cells it moves per unit of depth, with what every step reuses.
struct Ray {
    base: vec2<f32>,
    dir: vec2<f32>,
    // Per axis: 1 / dir (0 where the ray does not move along it), the
    // nudge past a border toward dir, and whether dir is positive.
    inv: vec2<f32>,
    nudge: vec2<f32>,
    ahead: vec2<bool>,
}

fn make_ray(c0: vec2<f32>, dir: vec2<f32>) -> Ray {
    var r: Ray;
    r.base = c0;
    r.dir = dir;
    let moves = abs(dir) > vec2(1e-12);
    r.inv = select(vec2(0.0), 1.0 / dir, moves);
    r.ahead = dir > vec2(0.0);
    r.nudge = select(vec2(0.0), select(vec2(-QDM_NUDGE), vec2(QDM_NUDGE), r.ahead), moves);
    return r;
}

// Where the ray stands at depth t at `level`: its node, its position in the
// node's wrapped frame, the depth it travels to leave the node, and whether
// it leaves the node's parent there too.
struct Place {
    node: vec2<u32>,
    q: vec2<f32>,
    exit: f32,
    leaves_parent: bool,
}

fn place(level: u32, r: Ray, t: f32) -> Place {
    var qn = r.base + r.dir * t + r.nudge;
    qn = qn - floor(qn * qdm_inv_cells) * qdm_cells;
    let width = f32(1u << level);
    var p: Place;
    p.node = min(vec2<u32>(qn) >> vec2(level), qdm_size[level] - 1u);
    p.q = qn - r.nudge;
    let lo = vec2<f32>(p.node) * width;
    let hi = min(lo + width, qdm_cells);
    let along = select(vec2(1e30), (select(lo, hi, r.ahead) - p.q) * r.inv, r.inv != vec2(0.0));
    p.exit = max(min(along.x, along.y), 0.0);
    // The axis it leaves by: a step up it leaves the parent from an odd
    // node, a step down from an even one.
    let odd = (p.node & vec2(1u)) == vec2(1u);
    let crosses = odd == r.ahead;
    p.leaves_parent = select(crosses.y, crosses.x, along.x <= along.y);
    return p;
}

// The bilinear patch of the level-0 cell `cell` along a ray that stands at
// `a` in the cell's frame (its corners at 0 and 1) and moves `dir` cells a
// unit of depth: the patch's depth there as A + B·τ + C·τ² after τ more
// units of depth. One gather of the height map reads the four corners.
struct Patch {
    a: f32,
    b: f32,
    c: f32,
    // The patch's depth gradient, per cell, at a and its change per unit
    // of depth along the ray.
    slope: vec2<f32>,
    slope_rate: vec2<f32>,
}

fn cell_patch(cell: vec2<u32>, a: vec2<f32>, dir: vec2<f32>) -> Patch {
    // x: (u0, v1), y: (u1, v1), z: (u1, v0), w: (u0, v0).
    let depth = corner_depths((vec2<f32>(cell) + 1.0) / qdm_cells);
    let d00 = depth.w;
    let e = depth.z - d00;
    let f = depth.x - d00;
    let k = d00 - depth.z - depth.x + depth.y;
    var p: Patch;
    p.a = d00 + e * a.x + f * a.y + k * a.x * a.y;
    p.b = e * dir.x + f * dir.y + k * (a.x * dir.y + dir.x * a.y);
    p.c = k * dir.x * dir.y;
    p.slope = vec2(e + k * a.y, f + k * a.x);
    p.slope_rate = k * dir.yx;
    return p;
}

// The first τ in [0, span] where A + B·τ + C·τ² ≤ 0, or -1.
fn first_root(a: f32, b: f32, c: f32, span: f32) -> f32 {
    if a <= 0.0 {
        return 0.0;
    }
    var best = -1.0;
    if abs(c) < 1e-9 {
        if b < 0.0 {
            best = -a / b;
        }
    } else {
        let disc = b * b - 4.0 * a * c;
        if disc >= 0.0 {
            let q = -0.5 * (b + select(-1.0, 1.0, b >= 0.0) * sqrt(disc));
            let r0 = select(-1.0, q / c, abs(c) > 0.0);
            let r1 = select(-1.0, a / q, abs(q) > 0.0);
            let lo = min(r0, r1);
            let hi = max(r0, r1);
            best = select(hi, lo, lo >= 0.0);
        }
    }
    if best < 0.0 || best > span {
        return -1.0;
    }
    return best;
}

// The first level of a trace whose path crosses `cells` cells: two below
// the one whose nodes span the path (starting at that one read 25.8 heights
// a pixel on `shapes` at 75°, starting here 25.0).
fn start_level(cells: f32) -> u32 {
    return min(u32(max(floor(log2(max(cells, 1.0))) - 2.0, 0.0)), qdm_top);
}

// The level to go on at after leaving a node of `level`: one up where the
// ray leaves the node's parent too, else the same (the parent's top is
// above the ray, or the trace would not have descended into it).
fn next_level(level: u32, p: Place) -> u32 {
    return select(level, min(level + 1u, qdm_top), p.leaves_parent);
}

// The depth at which the view ray from cell position c0 (depth 0) moving
// dir cells a unit of depth meets the height field, or 1 if it runs out of
// steps before.
fn qdm_trace(c0: vec2<f32>, dir: vec2<f32>, steps: u32) -> f32 {
    qdm_hit_slope = vec2(0.0);
    let ray = make_ray(c0, dir);
    var level = start_level(length(dir));
    var t = 0.0;
    for (var i = 0u; i < steps; i = i + 1u) {
        if t >= 1.0 {
            return 1.0;
        }
        let p = place(level, ray, t);
        if level == 0u {
            // The patch's depth less the ray's: its first root is the hit.
            let pt = cell_patch(p.node, p.q - vec2<f32>(p.node), dir);
            let tau = first_root(pt.a - t, pt.b - 1.0, pt.c, p.exit);
            if tau >= 0.0 {
                qdm_hit_slope = pt.slope + pt.slope_rate * tau;
                return t + tau;
            }
        } else {
            let top = node_depth(level, p.node);
            if top < t + p.exit {
                // The ray reaches the node's top inside the node, or is
                // below it already.
                t = max(t, top);
                level = level - 1u;
                continue;
            }
        }
        // It leaves the node above the surface.
        t = t + p.exit;
        level = next_level(level, p);
    }
    return min(t, 1.0);
}

// 0 if the light ray, traced up from cell position c (depth d) toward the
// light (rise cells per unit of rise), passes below any patch before it
// leaves the relief, else 1.
fn qdm_shadow(c: vec2<f32>, d: f32, rise: vec2<f32>, steps: u32) -> f32 {
    // Where the patch at the hit falls toward the light faster than the
    // light ray rises, the ray enters the relief at once: the point faces
    // away from the light (an attached shadow), whatever lies beyond.
    if dot(qdm_hit_slope, rise) < -1.0 {
        return 0.0;
    }
    let slack = max(QDM_SHADOW_SLACK_TEXELS / max(length(rise), 1e-6), 0.003);
    let ray = make_ray(c, rise);
    var s = slack;
    var level = start_level(length(rise) * d);
    for (var i = 0u; i < steps; i = i + 1u) {
        let z = d - s;
        if z <= 0.0 {
            return 1.0;
        }
        let p = place(level, ray, s);
        if level == 0u {
            // The patch's depth less the ray's, A + B·τ + C·τ², at its
            // least over the ray's way through the cell.
            let pt = cell_patch(p.node, p.q - vec2<f32>(p.node), rise);
            let a = pt.a - z;
            let b = pt.b + 1.0;
            let span = min(p.exit, z);
            var least = min(a, a + b * span + pt.c * span * span);
            if pt.c > 0.0 {
                let vertex = -b / (2.0 * pt.c);
                if vertex > 0.0 && vertex < span {
                    least = min(least, a + b * vertex + pt.c * vertex * vertex);
                }
            }
            if least < 0.0 {
                return 0.0;
            }
        } else if z >= node_depth(level, p.node) {
            // Below the node's highest point where it enters the node.
            level = level - 1u;
            continue;
        }
        s = s + p.exit;
        level = next_level(level, p);
    }
    return 1.0;
}

fn surface_qdm(s: SurfaceInput) -> SurfaceOutput {
    if material.has_height == 0u {
        return surface_unchanged(s);
    }
    qdm_setup();
    let uv_per_d = view_uv_per_depth(s);
    let c0 = s.uv * qdm_cells - 0.5;
    let dir = uv_per_d * qdm_cells;
    let d = qdm_trace(c0, dir, frame.surface.qdm_steps);
    var out = displaced(s, s.uv + uv_per_d * d, d);
    if faces_light(s) && d > 0.0 {
        let rise = light_uv_per_rise(s) * qdm_cells;
        out.self_shadow = qdm_shadow(c0 + dir * d, d, rise, frame.surface.qdm_steps);
    }
    return out;
}
