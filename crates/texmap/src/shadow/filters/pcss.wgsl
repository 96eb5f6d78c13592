// pcss (Fernando 2005): percentage-closer soft shadows. A blocker search
// averages the depth of the texels that occlude the receiver, similar
// triangles give the penumbra width that blocker depth casts, and PCF over
// a disk of that width filters it: sharp where the occluder touches the
// receiver, wide where it stands far above. It reads the raw depth the
// moment pass stores (depth compares through a comparison sampler cannot
// also read depth values on every backend), with its own compares.
//
// FilterParams: a.x = blocker-search taps, a.y = most filter taps, a.z =
// largest kernel in texels (along their longer side), a.w = 1 where depth
// is stored as two 16-bit halves;
// b.x = constant depth bias, b.y = receiver-plane bias clamp.

#import texmap::shared::{FilterParams, SHADOW_LIGHT_DIRECTIONAL}
#import texmap::shadow_bindings::{shadow, shadow_moments, moment_sampler, ShadowCoord}
#import texmap::split_moments::split_moments

// The filter's taps: 8 a square texel of the disk's diameters, at least 8
// and at most the descriptor's count. A disk a texel or two across, with
// each tap a bilinear compare, is as smooth with fewer: on `city` they read
// the same penumbra error as 32 (0.153 against 0.154), for 1.23× pcf 5×5's
// frame against 1.61× (1.28× with the rim test below). Only the most taps
// are turned per pixel: fewer, turned, are grain.
const TAPS_PER_TEXEL2: f32 = 8.0;
const MIN_TAPS: u32 = 8u;
const GOLDEN_ANGLE: f32 = 2.39996323;

// Tap `i` of `n` on a Vogel disk of radius 1 (Vogel 1979), turned by
// `spin` radians.
fn vogel_tap(i: u32, n: u32, spin: f32) -> vec2<f32> {
    let r = sqrt((f32(i) + 0.5) / f32(n));
    let a = f32(i) * GOLDEN_ANGLE + spin;
    return r * vec2(cos(a), sin(a));
}

// A per-pixel angle from the receiver's world position (PCG hash,
// Jarzynski & Olano 2020), so the taps' pattern turns from pixel to pixel
// into fine noise instead of banding.
fn pixel_spin(p: vec3<f32>) -> f32 {
    let b = bitcast<vec3<u32>>(p);
    var h = b.x * 747796405u + b.y * 2891336453u + b.z * 277803737u + 2246822519u;
    h = ((h >> ((h >> 28u) + 4u)) ^ h) * 277803737u;
    h = (h >> 22u) ^ h;
    return f32(h) * (6.28318531 / 4294967296.0);
}

// Whether depth is stored as two 16-bit halves, to be summed.
fn split_depth() -> bool {
    return shadow.filter_params.a.w != 0.0;
}

// The stored depth of one texel, clamped to the map.
fn stored_depth(texel: vec2<f32>, layer: u32) -> f32 {
    let last = vec2<i32>(i32(shadow.resolution) - 1);
    let m = textureLoad(shadow_moments, clamp(vec2<i32>(texel), vec2(0), last), layer, 0);
    return select(m.x, m.x + m.y, split_depth());
}

// The four stored depths around `uv` (gather order: (0, 1), (1, 1),
// (1, 0), (0, 0) in texels), recombined from halves when split.
fn depths(uv: vec2<f32>, layer: u32) -> vec4<f32> {
    let hi = textureGather(0, shadow_moments, moment_sampler, uv, layer);
    if split_depth() {
        return hi + textureGather(1, shadow_moments, moment_sampler, uv, layer);
    }
    return hi;
}

// d(depth)/d(uv) from the screen gradients of uv and depth: the receiver
// plane depth bias (Isidoro 2006), so that taps across a sloped receiver
// compare against its own plane rather than its centre's depth.
// Where neighbouring pixels fall a quarter of the map apart (a cube face's
// seam, a split border) the gradients span two maps, and the plane is
// dropped.
fn receiver_plane(c: ShadowCoord) -> vec2<f32> {
    let det = c.duvdx.x * c.duvdy.y - c.duvdx.y * c.duvdy.x;
    let jump = max(length(c.duvdx), length(c.duvdy)) > 0.25;
    if abs(det) < 1e-20 || jump {
        return vec2(0.0);
    }
    let dzdu = (c.duvdy.y * c.ddepth.x - c.duvdx.y * c.ddepth.y) / det;
    let dzdv = (c.duvdx.x * c.ddepth.y - c.duvdy.x * c.ddepth.x) / det;
    return vec2(dzdu, dzdv);
}

// The world point at map coordinates `uv` and map depth `z` of `layer`.
fn map_to_world(layer: u32, uv: vec2<f32>, z: f32) -> vec3<f32> {
    let q = shadow.clip_to_world[layer] * vec4(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, z, 1.0);
    return q.xyz / q.w;
}

fn directional() -> bool {
    return u32(shadow.light.w) == SHADOW_LIGHT_DIRECTIONAL;
}

// How far `p` lies from the light: along the sun's direction, or from a
// point or spot light.
fn light_distance(p: vec3<f32>) -> f32 {
    if directional() {
        return -dot(p, shadow.light.xyz);
    }
    return distance(p, shadow.light.xyz);
}

// The light distance of a stored depth `z` under `uv`: distance / far
// where a perspective map stores that, else through the map's inverse.
fn stored_distance(layer: u32, uv: vec2<f32>, z: f32) -> f32 {
    if !directional() && shadow.projective == 0u {
        return z * shadow.light_far;
    }
    return light_distance(map_to_world(layer, uv, z));
}

// How far toward the light from `p` a caster may stand: to where the ray
// leaves the scene's bounds, or reaches a point or spot light.
fn caster_reach(p: vec3<f32>) -> f32 {
    var to_light = shadow.light.xyz;
    var limit = 1e30;
    if !directional() {
        limit = distance(shadow.light.xyz, p);
        to_light = (shadow.light.xyz - p) / max(limit, 1e-6);
    }
    let inv = select(vec3(1e30), 1.0 / to_light, abs(to_light) > vec3(1e-8));
    let t0 = (shadow.bounds_min.xyz - p) * inv;
    let t1 = (shadow.bounds_max.xyz - p) * inv;
    let t = max(t0, t1);
    return clamp(min(min(t.x, t.y), t.z), 0.0, limit);
}

// The world width of the penumbra a blocker at light distance `blocker`
// casts on a receiver at `receiver` (Fernando 2005, similar triangles):
// (d_receiver - d_blocker) · w_light / d_blocker, where a sun's w / d is
// its angular width.
fn penumbra_width(receiver: f32, blocker: f32) -> f32 {
    let w = max(receiver - blocker, 0.0) * shadow.light_size;
    if directional() {
        return w;
    }
    return w / max(blocker, 1e-4);
}

// The largest world width the search and the filter cover: the largest
// kernel in the map's texels, counted along their larger side (as the
// caster culling's reach is).
fn widest(c: ShadowCoord, max_kernel: f32) -> f32 {
    return max_kernel * max(c.texel.x, c.texel.y);
}

// A world width across this layer's map at the receiver, at most
// `widest`, in its texels along u and v (they need not be square), at
// least one: the disks the search and the filter cover are ellipses in
// texels, circles in the world.
fn in_texels(width: f32, c: ShadowCoord, max_kernel: f32) -> vec2<f32> {
    return max(min(width, widest(c, max_kernel)) / c.texel, vec2(1.0));
}

// Visibility of one tap at `uv`: the four texels around it, each compared
// with the receiver's plane (depth `depth` at `centre`, slope `slope` per
// uv) at that texel's centre, weighted bilinearly.
fn compare_tap(uv: vec2<f32>, centre: vec2<f32>, depth: f32, slope: vec2<f32>, layer: u32) -> f32 {
    let t = uv * shadow.resolution - 0.5;
    let base = floor(t);
    let f = t - base;
    let r00 = depth + dot(slope, (base + 0.5) / shadow.resolution - centre);
    let step_u = slope.x / shadow.resolution;
    let step_v = slope.y / shadow.resolution;
    // Gather order: (0, 1), (1, 1), (1, 0), (0, 0).
    let planes = vec4(r00 + step_v, r00 + step_u + step_v, r00 + step_u, r00);
    let lit = step(planes, depths(uv, layer));
    return mix(mix(lit.w, lit.z, f.x), mix(lit.x, lit.y, f.x), f.y);
}

// Whether the four points of the filter's disk (`kernel` texels across)
// furthest along the map's axes are all in shadow. Where the search found
// every tap occluded, a disk mostly but not wholly occluded would still
// read 0 at some pixels: 16 taps miss what lies between them, and those
// pixels were dark specks in lit penumbrae.
fn rim_in_shadow(c: ShadowCoord, kernel: vec2<f32>, depth: f32, slope: vec2<f32>, layer: u32) -> bool {
    let r = 0.5 * kernel / shadow.resolution;
    var lit = compare_tap(c.uv + vec2(r.x, 0.0), c.uv, depth, slope, layer);
    lit = lit + compare_tap(c.uv - vec2(r.x, 0.0), c.uv, depth, slope, layer);
    lit = lit + compare_tap(c.uv + vec2(0.0, r.y), c.uv, depth, slope, layer);
    lit = lit + compare_tap(c.uv - vec2(0.0, r.y), c.uv, depth, slope, layer);
    return lit == 0.0;
}

fn filter_pcss(c: ShadowCoord, layer: u32) -> f32 {
    let p = shadow.filter_params;
    let search_taps = u32(p.a.x);
    let filter_taps = u32(p.a.y);
    let max_kernel = p.a.z;
    let texel_uv = 1.0 / shadow.resolution;
    // Taps compare against the receiver's plane, its slope bounded.
    let slope = clamp(receiver_plane(c), vec2(-p.b.y), vec2(p.b.y));
    let depth = c.depth - p.b.x;
    if shadow.light_size <= 0.0 {
        // A hard-edged light: one bilinear compare.
        return compare_tap(c.uv, c.uv, depth, slope, layer);
    }
    let spin = pixel_spin(c.world);
    let receiver = light_distance(c.world);

    // 1. Blocker search over the penumbra the farthest possible blocker
    // would cast: one where the receiver's ray to the light leaves the
    // scene's bounds (Fernando's map near plane, made tighter), at most the
    // kernel; a texel wider all round, as far as the filter's bilinear taps
    // read, so that no texel the filter would find occluding goes unseen
    // (a receiver whose search found none would be lit outright).
    let nearest = receiver - caster_reach(c.world);
    let farthest = penumbra_width(receiver, nearest);
    let search = in_texels(farthest, c, max_kernel);
    var blocker_sum = 0.0;
    var blockers = 0u;
    for (var i = 0u; i < search_taps; i = i + 1u) {
        let offset = vogel_tap(i, search_taps, spin) * ((0.5 * search + 1.0) * texel_uv);
        let texel = floor((c.uv + offset) * shadow.resolution);
        let z = stored_depth(texel, layer);
        // Compared with the receiver's plane at the texel's centre.
        let plane = depth + dot(slope, (texel + 0.5) / shadow.resolution - c.uv);
        if z < plane {
            blocker_sum = blocker_sum + z;
            blockers = blockers + 1u;
        }
    }
    if blockers == 0u {
        return 1.0;
    }

    // 2. Penumbra width from the mean blocker depth, in this layer's
    // texels at the receiver.
    let blocker = stored_distance(layer, c.uv, blocker_sum / f32(blockers));
    let kernel = in_texels(penumbra_width(receiver, blocker), c, max_kernel);
    if blockers == search_taps && farthest < widest(c, max_kernel)
        && rim_in_shadow(c, kernel, depth, slope, layer) {
        // Every tap occluded over the widest penumbra a blocker could
        // cast, and the filter's disk dark at its rim.
        return 0.0;
    }

    // 3. PCF over a disk of that width, with taps for its size.
    let taps = clamp(u32(ceil(TAPS_PER_TEXEL2 * kernel.x * kernel.y)), MIN_TAPS, filter_taps);
    let turn = select(0.0, spin, taps == filter_taps);
    var lit = 0.0;
    for (var i = 0u; i < taps; i = i + 1u) {
        let offset = vogel_tap(i, taps, turn) * (0.5 * kernel * texel_uv);
        lit = lit + compare_tap(c.uv + offset, c.uv, depth, slope, layer);
    }
    return lit / f32(taps);
}

// The moment pass: the raw depth, split into halves at 16 bits.
fn moments_pcss(depth: f32, p: FilterParams) -> vec4<f32> {
    // `p` is the same block `split_depth` reads in the lookup.
    if p.a.w != 0.0 {
        return split_moments(vec2(depth, 0.0));
    }
    return vec4(depth, 0.0, 0.0, 0.0);
}
