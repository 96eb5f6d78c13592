//! Light-space matrices that focus a shadow map on what the camera sees.
//!
//! Conventions: a light's view space is right-handed and looks along −Z
//! (glam's `look_to_rh`), so a point nearer the light has a larger light-space
//! z. Light clip space follows wgpu: x, y in [−1, 1] (y up), depth in [0, 1],
//! 0 at the light's near plane.
//!
//! Directional lights use an orthographic light_to_clip fitted to the
//! light-space box of the shadow receivers (x, y, and z away from the light)
//! and extended toward the light to the nearest caster. Parallel-split /
//! cascaded maps (Zhang et al. 2006) fit one such box per view-frustum split,
//! to B_i = split slice ∩ scene bounds. Stabilised maps (Valient 2008,
//! "Stable rendering of cascaded shadow maps") use an extent that does not
//! change as the camera turns or moves and snap the box to whole texels.
//!
//! Every fitted box is padded by [`PAD_RELATIVE`] of its coordinates'
//! magnitude (about 84 f32 ulps, rounded up to a power of two), so points
//! that are inside in exact arithmetic still project inside after f32
//! rounding. Every function returns finite matrices, whatever its input.

use super::frustum::{
    camera_world_to_view, finite_or_fallback, finite_or_zero, least_parallel_axis, light_direction,
    sane_fov, sane_slice, unit_direction, with_edge_margin, MAX_DEPTH, MIN_DEPTH,
};
pub use super::frustum::{LightFrustum, DEPTH_HEADROOM, EDGE_MARGIN_TEXELS};
use super::warps::{ShadowWarp, SunWarp, WarpOutcome};
use crate::scene::{Aabb, Camera};
use glam::{Mat4, Vec2, Vec3};

/// The padding of every fitted box, relative to the magnitude of its
/// coordinates.
pub const PAD_RELATIVE: f32 = 1e-5;

const MIN_ASPECT: f32 = 1e-4;
const MAX_ASPECT: f32 = 1e4;
/// Stabilised extents are rounded up to one of this many steps per octave,
/// so rounding noise in the padding does not change the texel size.
const STABLE_STEPS_PER_OCTAVE: f32 = 32.0;
/// Extra relative room on a stabilised extent for rounding in the sphere fit.
const STABLE_SLACK: f32 = 1e-4;

/// The eight world-space corners of the camera's view-frustum slice between
/// view depths `near` and `far`: the near quad then the far quad, each as
/// (−x, −y), (+x, −y), (−x, +y), (+x, +y) in the camera's view axes (the order
/// of [`Aabb::corners`]). Depths are clamped to a valid range.
pub fn frustum_corners_world(camera: &Camera, aspect: f32, near: f32, far: f32) -> [Vec3; 8] {
    let view_to_world = camera_world_to_view(camera).inverse();
    let (near, far) = sane_slice(near, far);
    let extents = ViewExtents::of(camera, aspect);
    let mut corners = [Vec3::ZERO; 8];
    for (i, corner) in corners.iter_mut().enumerate() {
        let depth = if i < 4 { near } else { far };
        let sx = if i & 1 == 0 { -1.0 } else { 1.0 };
        let sy = if i & 2 == 0 { -1.0 } else { 1.0 };
        let half = extents.at(depth);
        let view = Vec3::new(sx * half.x, sy * half.y, -depth);
        *corner = view_to_world.transform_point3(view);
    }
    corners
}

/// The world_to_light rotation of a directional light travelling along
/// `direction` (need not be normalised; zero or non-finite means straight
/// down): the light looks along `direction`, with the world axis least
/// parallel to it as up, so the basis never degenerates. It depends on the
/// direction only, so a stabilised map's texel grid stays fixed in the world.
pub fn directional_world_to_light(direction: Vec3) -> Mat4 {
    let forward = light_direction(direction);
    Mat4::look_to_rh(Vec3::ZERO, forward, least_parallel_axis(forward))
}

/// The orthographic shadow map of a directional light along `direction` that
/// holds every `receivers` point (x, y and the far depth) and reaches toward
/// the light to the nearest point of `casters`, so everything that can shadow
/// a receiver is drawn, and no farther than the farthest receiver. With
/// `stabilize` the x, y extent is the receivers' bounding-sphere diameter
/// (rotation invariant) and the box is snapped to whole texels of a map of
/// `resolution` texels, so the shadow does not swim as the points move.
/// No finite receivers gives a tiny box at the origin.
pub fn focus_directional(
    direction: Vec3,
    receivers: &[Vec3],
    casters: &Aabb,
    resolution: u32,
    stabilize: bool,
) -> LightFrustum {
    let world_to_light = directional_world_to_light(direction);
    let receivers_ls = valid_or_tiny(
        padded(light_space_aabb(&world_to_light, receivers)),
        Vec3::ZERO,
    );
    let casters_ls = padded(light_space_aabb(&world_to_light, &casters.corners()));
    let stable_side = stabilize.then(|| {
        let diameter = 2.0 * bounding_radius(receivers);
        Vec2::splat(stable_extent(diameter, padding(&receivers_ls)))
    });
    let fitted = fit_orthographic(
        world_to_light,
        &receivers_ls,
        &casters_ls,
        resolution,
        stable_side,
    );
    finite_or_fallback(fitted, resolution)
}

/// The shadow map of one parallel split (Zhang et al. 2006): the camera's
/// frustum slice between view depths `split_near` and `split_far`,
/// intersected with `scene_bounds`, B_i = the light-space box of the convex
/// body slice ∩ scene (the slice's depth range is first clamped to the
/// scene's), as [`focus_split_on`] with the scene as the one object. Casters are the
/// whole scene: the near plane is the scene's nearest light-space depth. An
/// empty intersection (or scene) gives a tiny valid box. `stabilize` sizes
/// the x, y extent from the slice's bounding sphere (constant while the
/// camera moves and turns; the scene's extent where that is smaller) and
/// snaps it to whole texels of a `resolution`-texel map.
#[allow(clippy::too_many_arguments)]
pub fn focus_split(
    camera: &Camera,
    aspect: f32,
    split_near: f32,
    split_far: f32,
    scene_bounds: &Aabb,
    direction: Vec3,
    resolution: u32,
    stabilize: bool,
) -> LightFrustum {
    focus_split_on(
        camera,
        aspect,
        (split_near, split_far),
        scene_bounds,
        std::slice::from_ref(scene_bounds),
        direction,
        resolution,
        stabilize,
        ShadowWarp::NONE,
    )
}

/// [`focus_split`] with the receivers narrowed to the objects in the slice:
/// B_i is the union, over `objects` (world boxes, one per instance), of the
/// light-space box of each object's focus body, the convex part of the
/// object's box inside the slice ([`super::body::slice_box_body`], Wimmer et
/// al. 2004). Every receiver point in the slice lies in some object's box
/// and so in its body; the empty sky above a street and the empty corners of
/// the slice's wedge no longer widen the map. No object in the slice falls
/// back to the slice ∩ scene.
///
/// Unless `stabilize` is set, the light's up axis is the view direction
/// projected onto the map's plane (as Wimmer et al. 2004 set up light
/// space): the slice's wedge then lies along the map's y axis, and its box
/// wastes the least area. Stabilised maps keep [`directional_world_to_light`],
/// which depends on the light alone, so their texel grid stays put.
///
/// With [`ShadowWarp::LISPSM`] (and no `stabilize`) the map is warped
/// around the same bodies ([`super::lispsm::fit`], the bodies' view depths
/// as z_n..z_f); where the view looks too nearly along the light it is the
/// orthographic fit.
#[allow(clippy::too_many_arguments)]
pub fn focus_split_on(
    camera: &Camera,
    aspect: f32,
    slice: (f32, f32),
    scene_bounds: &Aabb,
    objects: &[Aabb],
    direction: Vec3,
    resolution: u32,
    stabilize: bool,
    warp: ShadowWarp,
) -> LightFrustum {
    focus_split_warped(
        camera,
        aspect,
        slice,
        scene_bounds,
        objects,
        direction,
        resolution,
        stabilize,
        (warp, Default::default()),
    )
    .0
}

/// [`focus_split_on`], and what became of the warp.
#[allow(clippy::too_many_arguments)]
pub fn focus_split_warped(
    camera: &Camera,
    aspect: f32,
    (split_near, split_far): (f32, f32),
    scene_bounds: &Aabb,
    objects: &[Aabb],
    direction: Vec3,
    resolution: u32,
    stabilize: bool,
    (warp, psm): (ShadowWarp, super::psm::PsmParams),
) -> (LightFrustum, WarpOutcome) {
    let sun_fit = warp.sun_fit().filter(|_| !stabilize);
    let world_to_light = if stabilize {
        directional_world_to_light(direction)
    } else {
        view_aligned_world_to_light(direction, camera)
    };
    let scene_ls = padded(light_space_aabb(&world_to_light, &scene_bounds.corners()));
    let (near, far) = sane_slice(split_near, split_far);
    let (clamped_near, clamped_far) = clamp_slice_to_scene(camera, near, far, scene_bounds);
    let slice = frustum_corners_world(camera, aspect, clamped_near, clamped_far);
    let slice_ls = padded(light_space_aabb(&world_to_light, &slice));
    let mut slice_world = Aabb::EMPTY;
    for c in slice.iter().filter(|c| c.is_finite()) {
        slice_world.grow(*c);
    }
    let slice_world = padded(slice_world);
    let warped = sun_fit.is_some();
    let mut in_slice = Aabb::EMPTY;
    let mut body_points = Vec::new();
    // Objects whose box misses the slice's box are skipped before the
    // body's plane solves.
    for object in objects
        .iter()
        .filter(|o| is_valid(o) && is_valid(&intersection(o, &slice_world)))
    {
        let body = super::body::slice_box_body(&slice, &padded(*object));
        let part_ls = intersection(&padded(light_space_aabb(&world_to_light, &body)), &slice_ls);
        if is_valid(&part_ls) {
            in_slice.grow(part_ls.min);
            in_slice.grow(part_ls.max);
            if warped {
                body_points.extend(body);
            }
        }
    }
    if let Some(fit) = sun_fit {
        let input = SunWarp {
            camera,
            world_to_light,
            direction,
            body: &body_points,
            slice: &slice,
            scene_bounds: &padded(*scene_bounds),
            scene_in_light: &scene_ls,
            resolution,
            psm,
        };
        if let Some(fitted) = fit(&input) {
            return fitted;
        }
    }
    let receivers_ls = if is_valid(&in_slice) {
        in_slice
    } else {
        valid_or_tiny(intersection(&slice_ls, &scene_ls), slice_ls.center())
    };
    let stable_side = stabilize.then(|| {
        let side = stable_slice_side(camera, aspect, near, far, padding(&slice_ls));
        if is_valid(&scene_ls) {
            side.min(scene_ls.extent().truncate())
        } else {
            side
        }
    });
    let fitted = fit_orthographic(
        world_to_light,
        &receivers_ls,
        &scene_ls,
        resolution,
        stable_side,
    );
    let outcome = if warped {
        WarpOutcome::FellBack
    } else {
        WarpOutcome::Unwarped
    };
    (finite_or_fallback(fitted, resolution), outcome)
}

/// The focus body of the view slice `near..far` (clamped to the scene's
/// depth range): the corners of the parts of `objects` (world boxes) inside
/// it ([`super::body::slice_box_body`]), or of the slice ∩ scene where no
/// object reaches into it.
pub fn view_body(
    camera: &Camera,
    aspect: f32,
    (near, far): (f32, f32),
    scene_bounds: &Aabb,
    objects: &[Aabb],
) -> Vec<Vec3> {
    let slice = view_slice(camera, aspect, (near, far), scene_bounds);
    let mut slice_world = Aabb::EMPTY;
    for c in slice.iter().filter(|c| c.is_finite()) {
        slice_world.grow(*c);
    }
    let slice_world = padded(slice_world);
    let body: Vec<Vec3> = objects
        .iter()
        .filter(|o| is_valid(o) && is_valid(&intersection(o, &slice_world)))
        .flat_map(|o| super::body::slice_box_body(&slice, &padded(*o)))
        .collect();
    if body.is_empty() && is_valid(scene_bounds) {
        return super::body::slice_box_body(&slice, &padded(*scene_bounds));
    }
    body
}

/// The corners of the view slice `near..far` clamped to the scene's depth
/// range, in the order of [`frustum_corners_world`].
pub fn view_slice(
    camera: &Camera,
    aspect: f32,
    (near, far): (f32, f32),
    scene_bounds: &Aabb,
) -> [Vec3; 8] {
    let (near, far) = sane_slice(near, far);
    let (near, far) = clamp_slice_to_scene(camera, near, far, scene_bounds);
    frustum_corners_world(camera, aspect, near, far)
}

/// The world_to_light rotation of a directional light along `direction`
/// whose up axis is the camera's view direction projected onto the map's
/// plane; [`directional_world_to_light`] where the view is within about a
/// degree of the light's direction (the projection vanishes).
pub fn view_aligned_world_to_light(direction: Vec3, camera: &Camera) -> Mat4 {
    let forward = light_direction(direction);
    let view = unit_direction(camera.target - camera.eye, Vec3::NEG_Z);
    let up = view - forward * view.dot(forward);
    if up.length() < 0.02 {
        return directional_world_to_light(direction);
    }
    Mat4::look_to_rh(Vec3::ZERO, forward, up.normalize())
}

/// The basic single shadow map of a directional light: focused on the whole
/// camera frustum (near..far, clamped to the scene's depth range) intersected
/// with `scene_bounds`, as [`focus_split`] over [near, far], not stabilised.
pub fn uniform_directional(
    camera: &Camera,
    aspect: f32,
    scene_bounds: &Aabb,
    direction: Vec3,
    resolution: u32,
) -> LightFrustum {
    focus_split(
        camera,
        aspect,
        camera.near,
        camera.far,
        scene_bounds,
        direction,
        resolution,
        false,
    )
}

/// The orthographic light_to_clip around `receivers` (light space): x, y
/// from the receivers (or a texel-snapped `stable_side` box), far plane at
/// the farthest receiver, near plane at the nearest receiver or caster.
fn fit_orthographic(
    world_to_light: Mat4,
    receivers: &Aabb,
    casters: &Aabb,
    resolution: u32,
    stable_side: Option<Vec2>,
) -> LightFrustum {
    let res = resolution.max(2) as f32;
    let (min, max) = match stable_side {
        Some(side) => snap_to_texels(receivers, side, res),
        None => with_edge_margin(receivers.min.truncate(), receivers.max.truncate(), res),
    };
    let nearest = if is_valid(casters) {
        receivers.max.z.max(casters.max.z)
    } else {
        receivers.max.z
    };
    // Depth headroom behind the farthest receiver: the rasteriser's slope
    // bias pushes it back, and past the far plane it would be clipped from
    // the map (16-bit moment maps then light the receivers nearest it).
    let far = -receivers.min.z + DEPTH_HEADROOM * (nearest - receivers.min.z);
    let light_to_clip = Mat4::orthographic_rh(min.x, max.x, min.y, max.y, -nearest, far);
    let texel_world_size = ((max - min) / res).max_element();
    LightFrustum::new(world_to_light, light_to_clip, texel_world_size)
}

/// An x, y box of `side` (at least the receivers' extent, grown by one texel
/// of slack) whose corner lies on the texel grid of that size anchored at
/// the light-space origin and that holds the receivers.
fn snap_to_texels(receivers: &Aabb, side: Vec2, res: f32) -> (Vec2, Vec2) {
    let side = side.max(receivers.extent().truncate()) * (res / (res - 1.0));
    let texel = side / res;
    let min = (receivers.min.truncate() / texel).floor() * texel;
    (min, min + side)
}

/// The stabilised x, y side of a split: its bounding sphere's diameter.
fn stable_slice_side(camera: &Camera, aspect: f32, near: f32, far: f32, pad: f32) -> Vec2 {
    let extents = ViewExtents::of(camera, aspect);
    let radius = slice_bounding_radius(extents.offset.length(), extents.slope.length(), near, far);
    Vec2::splat(stable_extent(2.0 * radius, pad))
}

/// A diameter with room for padding and rounding, rounded up to a fixed
/// geometric step so that small changes in `pad` leave it unchanged.
fn stable_extent(diameter: f32, pad: f32) -> f32 {
    quantize_up(diameter * (1.0 + STABLE_SLACK) + 2.0 * pad)
}

/// The radius of the smallest sphere centred on the view axis around a
/// frustum slice whose corners lie `tan_diagonal` · depth from the axis. It
/// depends on the camera's lens and the depths only, not on its pose.
fn slice_bounding_radius(offset_diagonal: f32, tan_diagonal: f32, near: f32, far: f32) -> f32 {
    let (t, n, f) = (f64::from(tan_diagonal), f64::from(near), f64::from(far));
    let o = f64::from(offset_diagonal);
    let (a, b) = (o + n * t, o + f * t);
    let centre = if f > n {
        ((f * f + b * b - n * n - a * a) / (2.0 * (f - n))).clamp(n, f)
    } else {
        n
    };
    let to_near = (centre - n).hypot(a);
    let to_far = (f - centre).hypot(b);
    to_near.max(to_far) as f32
}

/// The largest distance of the finite `points` from their centroid.
fn bounding_radius(points: &[Vec3]) -> f32 {
    let finite = || points.iter().copied().filter(|p| p.is_finite());
    let count = finite().count();
    if count == 0 {
        return 0.0;
    }
    let centroid = finite().fold(Vec3::ZERO, |sum, p| sum + p / count as f32);
    finite().map(|p| p.distance(centroid)).fold(0.0, f32::max)
}

/// Rounds up to one of [`STABLE_STEPS_PER_OCTAVE`] geometric steps per
/// power of two.
fn quantize_up(x: f32) -> f32 {
    if !(x > 0.0 && x.is_finite()) {
        return x;
    }
    let step = (x.log2() * STABLE_STEPS_PER_OCTAVE).ceil();
    let q = (step / STABLE_STEPS_PER_OCTAVE).exp2();
    if q >= x {
        q
    } else {
        ((step + 1.0) / STABLE_STEPS_PER_OCTAVE).exp2()
    }
}

/// The slice depth range clamped to the view depths the scene spans (padded
/// for rounding); unchanged when the scene is empty or misses the range.
fn clamp_slice_to_scene(camera: &Camera, near: f32, far: f32, scene: &Aabb) -> (f32, f32) {
    if !is_valid(scene) {
        return (near, far);
    }
    let world_to_view = camera_world_to_view(camera);
    let depths = scene
        .corners()
        .map(|c| -world_to_view.transform_point3(c).z);
    let lo = depths.iter().copied().fold(f32::INFINITY, f32::min);
    let hi = depths.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let magnitude = magnitude(scene).max(camera.eye.abs().max_element());
    let pad = PAD_RELATIVE * octave_above(magnitude);
    let (clamped_near, clamped_far) = (near.max(lo - pad), far.min(hi + pad));
    if clamped_near <= clamped_far {
        (clamped_near, clamped_far)
    } else {
        (near, far)
    }
}

/// The light-space box of the finite `points`.
fn light_space_aabb(world_to_light: &Mat4, points: &[Vec3]) -> Aabb {
    let mut bounds = Aabb::EMPTY;
    for p in points.iter().filter(|p| p.is_finite()) {
        bounds.grow(world_to_light.transform_point3(*p));
    }
    bounds
}

/// Whether a box is finite and not inverted on any axis.
fn is_valid(b: &Aabb) -> bool {
    b.min.is_finite() && b.max.is_finite() && b.min.cmple(b.max).all()
}

/// The overlap of two boxes; invalid when they are disjoint.
fn intersection(a: &Aabb, b: &Aabb) -> Aabb {
    Aabb {
        min: a.min.max(b.min),
        max: a.max.min(b.max),
    }
}

/// The largest absolute coordinate of a box.
fn magnitude(b: &Aabb) -> f32 {
    b.min.abs().max(b.max.abs()).max_element()
}

/// The power of two at or above max(x, 1), so the padding changes in rare
/// steps as a box moves.
fn octave_above(x: f32) -> f32 {
    x.max(1.0).log2().ceil().exp2().min(f32::MAX)
}

/// The padding of a box for f32 rounding.
fn padding(b: &Aabb) -> f32 {
    PAD_RELATIVE * octave_above(magnitude(b))
}

/// A valid box grown on every side by its [`padding`]; invalid boxes as they are.
fn padded(b: Aabb) -> Aabb {
    if !is_valid(&b) {
        return b;
    }
    let pad = Vec3::splat(padding(&b));
    Aabb {
        min: b.min - pad,
        max: b.max + pad,
    }
}

/// `b` if it is valid, otherwise a padded point box at `centre` (at the
/// origin when `centre` is not finite).
fn valid_or_tiny(b: Aabb, centre: Vec3) -> Aabb {
    if is_valid(&b) {
        return b;
    }
    let c = finite_or_zero(centre);
    padded(Aabb { min: c, max: c })
}

/// The camera's half extents (x, y) at view depth d: `offset + slope · d`.
/// A perspective camera has no offset and slopes tan(fov / 2); an
/// orthographic one has its half size as offset and no slope.
struct ViewExtents {
    offset: Vec2,
    slope: Vec2,
}

impl ViewExtents {
    fn of(camera: &Camera, aspect: f32) -> Self {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect.clamp(MIN_ASPECT, MAX_ASPECT)
        } else {
            1.0
        };
        match camera.orthographic {
            Some(h) => {
                let h = if h.is_finite() && h > 0.0 {
                    h.clamp(MIN_DEPTH, MAX_DEPTH)
                } else {
                    1.0
                };
                ViewExtents {
                    offset: Vec2::new(h * aspect, h),
                    slope: Vec2::ZERO,
                }
            }
            None => {
                let tan_y = (sane_fov(camera.fov_y) * 0.5).tan();
                ViewExtents {
                    offset: Vec2::ZERO,
                    slope: Vec2::new(tan_y * aspect, tan_y),
                }
            }
        }
    }

    fn at(&self, depth: f32) -> Vec2 {
        self.offset + self.slope * depth
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f32 = 1e-3;

    fn in_clip(frustum: &LightFrustum, p: Vec3) -> bool {
        let c = frustum.world_to_clip_point(p);
        c.x.abs() <= 1.0 + EPS && c.y.abs() <= 1.0 + EPS && c.z >= -EPS && c.z <= 1.0 + EPS
    }

    fn overview_camera() -> Camera {
        Camera::look_at(Vec3::new(0.0, 20.0, 20.0), Vec3::ZERO)
            .with_fov_deg(60.0)
            .with_depth_range(0.1, 100.0)
    }

    fn slab() -> Aabb {
        Aabb {
            min: Vec3::new(-5.0, 0.0, -5.0),
            max: Vec3::new(5.0, 2.0, 5.0),
        }
    }

    #[test]
    fn light_view_looks_along_the_direction() {
        for d in [
            Vec3::NEG_Y,
            Vec3::Y,
            Vec3::X,
            Vec3::NEG_Z,
            Vec3::new(0.3, -0.9, 0.2),
            Vec3::new(1e-30, -1e-30, 0.0),
            Vec3::new(1e30, 0.0, -1e30),
        ] {
            let m = directional_world_to_light(d);
            assert!(m.is_finite(), "{d}");
            let forward = m.transform_vector3((d / d.abs().max_element()).normalize());
            assert!((forward - Vec3::NEG_Z).length() < 1e-5, "{d}: {forward}");
        }
        for d in [Vec3::ZERO, Vec3::NAN, Vec3::INFINITY] {
            let m = directional_world_to_light(d);
            assert!((m.transform_vector3(Vec3::NEG_Y) - Vec3::NEG_Z).length() < 1e-6);
        }
    }

    #[test]
    fn frustum_corners_match_the_camera_projection() {
        let perspective = overview_camera();
        let orthographic = Camera {
            orthographic: Some(7.0),
            ..perspective
        };
        for camera in [perspective, orthographic] {
            corners_match_projection(&camera);
        }
    }

    fn corners_match_projection(camera: &Camera) {
        let world_to_clip = camera.world_to_clip(1.5);
        let corners = frustum_corners_world(camera, 1.5, camera.near, camera.far);
        for (i, c) in corners.iter().enumerate() {
            let ndc = world_to_clip.project_point3(*c);
            let want_x = if i & 1 == 0 { -1.0 } else { 1.0 };
            let want_y = if i & 2 == 0 { -1.0 } else { 1.0 };
            let want_z = if i < 4 { 0.0 } else { 1.0 };
            let want = Vec3::new(want_x, want_y, want_z);
            assert!((ndc - want).length() < 1e-3, "corner {i}: {ndc}");
        }
    }

    #[test]
    fn uniform_map_is_tight_around_a_fully_visible_scene() {
        let res = 1024.0;
        let frustum = uniform_directional(&overview_camera(), 1.0, &slab(), Vec3::NEG_Y, 1024);
        let clip = slab().corners().map(|c| frustum.world_to_clip_point(c));
        for (c, corner) in clip.iter().zip(slab().corners()) {
            // The farthest receiver lies DEPTH_HEADROOM of the range short of 1.
            let want_z = if corner.y > 1.0 {
                0.0
            } else {
                1.0 / (1.0 + DEPTH_HEADROOM)
            };
            assert!((c.z - want_z).abs() < EPS, "{corner}: {c}");
        }
        // The scene fills the map but for the edge margin on every side.
        let edge = 1.0 - 2.0 * EDGE_MARGIN_TEXELS / res;
        for axis in 0..2 {
            let lo = clip.iter().map(|c| c[axis]).fold(f32::MAX, f32::min);
            let hi = clip.iter().map(|c| c[axis]).fold(f32::MIN, f32::max);
            assert!(
                (lo + edge).abs() < EPS && (hi - edge).abs() < EPS,
                "axis {axis}: {lo}..{hi}"
            );
        }
        let extent = light_space_aabb(&frustum.world_to_light, &slab().corners()).extent();
        let texel = extent.x.max(extent.y) / (res - 2.0 * EDGE_MARGIN_TEXELS);
        assert!((frustum.texel_world_size - texel).abs() < 1e-4);
    }

    #[test]
    fn casters_above_extend_the_near_plane_and_casters_below_do_not() {
        let ground: Vec<Vec3> = [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)]
            .iter()
            .map(|&(x, z)| Vec3::new(x, 0.0, z))
            .collect();
        let above = Aabb {
            min: Vec3::new(-1.0, 5.0, -1.0),
            max: Vec3::new(1.0, 6.0, 1.0),
        };
        let below = Aabb {
            min: Vec3::new(-1.0, -10.0, -1.0),
            max: Vec3::new(1.0, -9.0, 1.0),
        };
        let frustum = focus_directional(Vec3::NEG_Y, &ground, &above, 512, false);
        assert!(
            frustum
                .world_to_clip_point(Vec3::new(0.0, 6.0, 0.0))
                .z
                .abs()
                < EPS
        );
        let far_z = 1.0 / (1.0 + DEPTH_HEADROOM);
        assert!((frustum.world_to_clip_point(Vec3::ZERO).z - far_z).abs() < EPS);
        assert!(ground.iter().all(|&p| in_clip(&frustum, p)));
        let frustum = focus_directional(Vec3::NEG_Y, &ground, &below, 512, false);
        let z = frustum.world_to_clip_point(Vec3::ZERO).z;
        assert!((0.0..=1.0).contains(&z), "{z}");
        assert!(frustum.world_to_clip_point(Vec3::new(0.0, -9.0, 0.0)).z > 1.0);
    }

    #[test]
    fn degenerate_scenes_give_finite_maps() {
        let camera = overview_camera();
        let point = Aabb {
            min: Vec3::new(0.5, 0.25, -0.5),
            max: Vec3::new(0.5, 0.25, -0.5),
        };
        for stabilize in [false, true] {
            for direction in [Vec3::NEG_Y, camera.forward(), -camera.forward(), Vec3::ZERO] {
                let empty = focus_split(
                    &camera,
                    1.0,
                    0.1,
                    30.0,
                    &Aabb::EMPTY,
                    direction,
                    1024,
                    stabilize,
                );
                assert!(empty.is_finite());
                let one = focus_split(&camera, 1.0, 0.1, 100.0, &point, direction, 1024, stabilize);
                assert!(one.is_finite() && in_clip(&one, point.min), "{direction}");
                assert!(focus_directional(direction, &[], &Aabb::EMPTY, 16, stabilize).is_finite());
                let nan = focus_directional(direction, &[Vec3::NAN], &point, 0, stabilize);
                assert!(nan.is_finite());
            }
        }
        assert!(uniform_directional(&camera, 1.0, &Aabb::EMPTY, Vec3::NEG_Y, 1).is_finite());
    }

    #[test]
    fn degenerate_cameras_give_finite_maps() {
        let eye = Vec3::new(1.0, 2.0, 3.0);
        let cameras = [
            Camera {
                target: eye,
                eye,
                ..Camera::default()
            },
            Camera {
                up: Vec3::ZERO,
                ..Camera::default()
            },
            Camera {
                fov_y: 0.0,
                near: -1.0,
                far: f32::NAN,
                ..Camera::default()
            },
            Camera {
                eye: Vec3::NAN,
                fov_y: 10.0,
                ..Camera::default()
            },
            // Inside the scene, looking straight down along the light.
            Camera::look_at(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, -1.0, 0.0)),
        ];
        for camera in cameras {
            for aspect in [1.0, 0.0, f32::NAN, 1e9] {
                assert!(
                    frustum_corners_world(&camera, aspect, camera.near, camera.far)
                        .iter()
                        .all(|c| c.is_finite())
                );
                let f = focus_split(
                    &camera,
                    aspect,
                    camera.near,
                    camera.far,
                    &slab(),
                    Vec3::NEG_Y,
                    1024,
                    true,
                );
                assert!(f.is_finite(), "{camera:?}");
                assert!(
                    uniform_directional(&camera, aspect, &slab(), Vec3::NEG_Y, 1024).is_finite()
                );
            }
        }
    }

    /// Light clip x, y of `p` in texels of a `resolution` map.
    fn texel_coords(frustum: &LightFrustum, p: Vec3, resolution: u32) -> Vec2 {
        frustum.world_to_clip_point(p).truncate() * (resolution as f32 * 0.5)
    }

    #[test]
    fn stabilised_splits_move_by_whole_texels_and_keep_their_size() {
        let resolution = 1024;
        let scene = Aabb {
            min: Vec3::splat(-200.0),
            max: Vec3::splat(200.0),
        };
        let direction = Vec3::new(0.4, -0.8, 0.3);
        let base = Camera::look_at(Vec3::new(3.0, 2.0, 5.0), Vec3::new(-4.0, 0.5, -3.0))
            .with_depth_range(0.1, 60.0);
        let splits = [0.1, 4.0, 15.0, 60.0];
        let probe = Vec3::new(-1.0, 0.3, -2.0);
        let step = Vec3::new(0.037, 0.011, -0.029);
        for pair in splits.windows(2) {
            let focus = |camera: &Camera| {
                focus_split(
                    camera, 1.6, pair[0], pair[1], &scene, direction, resolution, true,
                )
            };
            let first = focus(&base);
            for k in 1..6 {
                let moved = Camera {
                    eye: base.eye + step * k as f32,
                    target: base.target + step * k as f32,
                    ..base
                };
                let frustum = focus(&moved);
                assert_eq!(
                    frustum.texel_world_size, first.texel_world_size,
                    "split {pair:?}"
                );
                let shift = texel_coords(&frustum, probe, resolution)
                    - texel_coords(&first, probe, resolution);
                assert!(
                    (shift - shift.round()).abs().max_element() < 0.02,
                    "split {pair:?}: {shift}"
                );
                let turned = Camera {
                    target: base.eye + Vec3::new(k as f32, -0.5, 2.0 - k as f32),
                    ..base
                };
                assert_eq!(focus(&turned).texel_world_size, first.texel_world_size);
            }
        }
    }

    #[test]
    fn stabilised_points_keep_their_size_under_rotation() {
        let points: Vec<Vec3> = (0..8)
            .map(|i| Vec3::new(i as f32, (i * i % 5) as f32, 1.0))
            .collect();
        let rotated: Vec<Vec3> = points
            .iter()
            .map(|&p| glam::Quat::from_rotation_y(0.7).mul_vec3(p - Vec3::Y) + Vec3::Y)
            .collect();
        let a = focus_directional(Vec3::NEG_Y, &points, &Aabb::EMPTY, 512, true);
        let b = focus_directional(Vec3::NEG_Y, &rotated, &Aabb::EMPTY, 512, true);
        assert_eq!(a.texel_world_size, b.texel_world_size);
        assert!(points.iter().all(|&p| in_clip(&a, p)) && rotated.iter().all(|&p| in_clip(&b, p)));
    }
}
