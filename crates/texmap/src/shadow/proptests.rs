//! Property tests of the shadow math: random cameras, lights and scenes
//! (including lights parallel and anti-parallel to the view, lights behind
//! the camera, axis-aligned lights, near planes from 0.01 to 10,
//! single-point and empty scenes) always give finite matrices, every
//! receiver point inside both the scene bounds and the split slice lands
//! inside its map, and, for every warp, so does every caster between such
//! a receiver and the light.

use super::focus::{
    focus_directional, focus_split, focus_split_on, uniform_directional, LightFrustum,
};
use super::punctual::{perspective_light, point_light_faces};
use super::splits::{split_distances, SplitScheme};
use super::warps::ShadowWarp;
use crate::scene::{Aabb, Camera};
use glam::Vec3;
use proptest::prelude::*;
use proptest::test_runner::{FileFailurePersistence, TestCaseError};

/// Slack on the clip volume for f32 rounding (the fitted boxes are padded,
/// so the properties also hold with no slack at all).
const EPS: f32 = 1e-4;
/// Sample points drawn per case, reused for every split.
const SAMPLES: usize = 12;

type Uvw = (f32, f32, f32);

/// `cases` random cases; failing seeds are kept beside this file, in
/// `proptests.regressions`.
fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("regressions"))),
        ..ProptestConfig::default()
    }
}

fn vec3_in(r: f32) -> impl Strategy<Value = Vec3> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn axis() -> impl Strategy<Value = Vec3> {
    prop::sample::select(vec![
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::Z,
        Vec3::NEG_Z,
    ])
}

fn unit_vector() -> impl Strategy<Value = Vec3> {
    prop_oneof![
        3 => vec3_in(1.0).prop_map(|v| v.normalize_or(Vec3::X)),
        1 => axis(),
    ]
}

fn unit_cube() -> impl Strategy<Value = Uvw> {
    (0f32..=1.0, 0f32..=1.0, 0f32..=1.0)
}

/// A camera (eye in a box, target ≠ eye, fov 20°–100°, near 0.01–10, far
/// near·2 … near·10⁴, up sometimes parallel to the view) and an aspect.
fn camera() -> impl Strategy<Value = (Camera, f32)> {
    (
        vec3_in(50.0),
        unit_vector(),
        0.1f32..20.0,
        prop::sample::select(vec![Vec3::Y, Vec3::Z, Vec3::X]),
        20f32..100.0,
        -2f32..1.0,
        2f32.log10()..4.0,
        0.5f32..2.5,
    )
        .prop_map(
            |(eye, dir, dist, up, fov_deg, log_near, log_ratio, aspect)| {
                let near = 10f32.powf(log_near);
                let camera = Camera {
                    eye,
                    target: eye + dir * dist,
                    up,
                    fov_y: fov_deg.to_radians(),
                    near,
                    far: near * 10f32.powf(log_ratio),
                    orthographic: None,
                };
                (camera, aspect)
            },
        )
}

#[derive(Clone, Copy, Debug)]
enum LightChoice {
    Any(Vec3),
    AlongView,
    AgainstView,
    /// Perpendicular to the view: parallel to the image plane.
    Across(f32),
    /// From behind the camera (travelling along the view), `tilt` off it.
    Behind(Vec3),
}

fn light() -> impl Strategy<Value = LightChoice> {
    prop_oneof![
        3 => vec3_in(2.0).prop_map(LightChoice::Any),
        1 => axis().prop_map(LightChoice::Any),
        1 => Just(LightChoice::AlongView),
        1 => Just(LightChoice::AgainstView),
        1 => (0f32..std::f32::consts::TAU).prop_map(LightChoice::Across),
        1 => vec3_in(0.9).prop_map(LightChoice::Behind),
    ]
}

fn light_direction(choice: LightChoice, camera: &Camera) -> Vec3 {
    let view = (camera.target - camera.eye).normalize_or(Vec3::NEG_Z);
    match choice {
        LightChoice::Any(d) => d,
        LightChoice::AlongView => camera.target - camera.eye,
        LightChoice::AgainstView => camera.eye - camera.target,
        LightChoice::Across(angle) => {
            let a = view.any_orthonormal_vector();
            let b = view.cross(a);
            a * angle.cos() + b * angle.sin()
        }
        LightChoice::Behind(tilt) => view + (tilt - view * tilt.dot(view)),
    }
}

#[derive(Clone, Copy, Debug)]
enum SceneChoice {
    /// A box around a point of the camera frustum (uvw: lateral position and
    /// log depth); zero half-extents make a single-point scene.
    InFrustum {
        at: Uvw,
        half: Vec3,
    },
    Anywhere {
        centre: Vec3,
        half: Vec3,
    },
    Empty,
}

fn half_extent() -> impl Strategy<Value = Vec3> {
    let log = -6f32..2.5;
    prop_oneof![
        1 => Just(Vec3::ZERO),
        4 => (log.clone(), log.clone(), log).prop_map(|(x, y, z)| {
            Vec3::new(10f32.powf(x), 10f32.powf(y), 10f32.powf(z))
        }),
    ]
}

fn scene() -> impl Strategy<Value = SceneChoice> {
    prop_oneof![
        6 => (unit_cube(), half_extent()).prop_map(|(at, half)| SceneChoice::InFrustum { at, half }),
        2 => (vec3_in(100.0), half_extent())
            .prop_map(|(centre, half)| SceneChoice::Anywhere { centre, half }),
        1 => Just(SceneChoice::Empty),
    ]
}

fn tan_slopes(camera: &Camera, aspect: f32) -> (f32, f32) {
    let tan_y = (camera.fov_y * 0.5).tan();
    (tan_y * aspect, tan_y)
}

/// The world point of the camera's view slice [near, far] at lateral
/// position (u, v) and logarithmic depth fraction w.
fn point_in_slice(camera: &Camera, aspect: f32, near: f32, far: f32, (u, v, w): Uvw) -> Vec3 {
    let (tan_x, tan_y) = tan_slopes(camera, aspect);
    let depth = (near * (far / near).powf(w)).clamp(near, far);
    let view = Vec3::new(
        (2.0 * u - 1.0) * tan_x * depth,
        (2.0 * v - 1.0) * tan_y * depth,
        -depth,
    );
    camera.world_to_view().inverse().transform_point3(view)
}

fn in_slice(camera: &Camera, aspect: f32, near: f32, far: f32, p: Vec3) -> bool {
    let (tan_x, tan_y) = tan_slopes(camera, aspect);
    let view = camera.world_to_view().transform_point3(p);
    let depth = -view.z;
    (near..=far).contains(&depth) && view.x.abs() <= depth * tan_x && view.y.abs() <= depth * tan_y
}

fn in_box(b: &Aabb, p: Vec3) -> bool {
    !b.is_empty() && b.contains(p)
}

fn scene_bounds(choice: SceneChoice, camera: &Camera, aspect: f32) -> Aabb {
    let around = |c: Vec3, half: Vec3| Aabb {
        min: c - half,
        max: c + half,
    };
    match choice {
        SceneChoice::InFrustum { at, half } => around(
            point_in_slice(camera, aspect, camera.near, camera.far, at),
            half,
        ),
        SceneChoice::Anywhere { centre, half } => around(centre, half),
        SceneChoice::Empty => Aabb::EMPTY,
    }
}

fn check_finite(frustum: &LightFrustum) -> Result<(), TestCaseError> {
    prop_assert!(frustum.is_finite(), "non-finite {frustum:?}");
    prop_assert!(
        frustum.texel_world_size > 0.0,
        "texel {}",
        frustum.texel_world_size
    );
    Ok(())
}

fn check_in_clip(frustum: &LightFrustum, p: Vec3) -> Result<(), TestCaseError> {
    let c = frustum.world_to_clip_point(p);
    prop_assert!(
        c.x.abs() <= 1.0 + EPS && c.y.abs() <= 1.0 + EPS && c.z >= -EPS && c.z <= 1.0 + EPS,
        "{p} projects to {c} with {frustum:?}"
    );
    Ok(())
}

/// Every sample of the slice that lies in the scene, and every sample of the
/// scene that lies in the slice, projects inside `frustum`.
#[allow(clippy::too_many_arguments)]
fn check_receivers(
    frustum: &LightFrustum,
    camera: &Camera,
    aspect: f32,
    near: f32,
    far: f32,
    scene: &Aabb,
    samples: &[Uvw],
) -> Result<(), TestCaseError> {
    for &uvw in samples {
        let from_slice = point_in_slice(camera, aspect, near, far, uvw);
        let from_scene = scene.min + scene.extent() * Vec3::new(uvw.0, uvw.1, uvw.2);
        for p in [from_slice, from_scene] {
            if in_box(scene, p) && in_slice(camera, aspect, near, far, p) {
                check_in_clip(frustum, p)?;
            }
        }
    }
    Ok(())
}

/// Every point on the way from each sampled receiver (in the slice and the
/// scene) toward the light, inside the scene, projects inside `frustum`:
/// whatever can shadow a visible receiver is drawn into the map.
#[allow(clippy::too_many_arguments)]
fn check_casters(
    frustum: &LightFrustum,
    camera: &Camera,
    aspect: f32,
    (near, far): (f32, f32),
    scene: &Aabb,
    direction: Vec3,
    samples: &[Uvw],
) -> Result<(), TestCaseError> {
    let toward = -direction.normalize_or(Vec3::NEG_Y);
    for &uvw in samples {
        let p = point_in_slice(camera, aspect, near, far, uvw);
        if !(in_box(scene, p) && in_slice(camera, aspect, near, far, p)) {
            continue;
        }
        let exit = (0..3)
            .filter(|&i| toward[i] != 0.0)
            .map(|i| {
                let wall = if toward[i] > 0.0 {
                    scene.max[i]
                } else {
                    scene.min[i]
                };
                (wall - p[i]) / toward[i]
            })
            .fold(f32::INFINITY, f32::min)
            .max(0.0);
        for k in 1..=4 {
            let q = p + toward * (exit * k as f32 / 4.0);
            let h = frustum.world_to_clip * q.extend(1.0);
            let c = h.truncate() / h.w;
            // Relative slack: the casters' clip coordinates carry the f32
            // rounding of points up to the scene's size away.
            let slack = EPS * 10.0;
            prop_assert!(
                h.w > 0.0
                    && c.x.abs() <= 1.0 + slack
                    && c.y.abs() <= 1.0 + slack
                    && c.z >= -slack
                    && c.z <= 1.0 + slack,
                "caster {} of receiver {} projects to {} (w {}) with {:?}",
                q,
                p,
                c,
                h.w,
                frustum
            );
        }
    }
    Ok(())
}

/// No warp, or any built-in one.
fn warp() -> impl Strategy<Value = ShadowWarp> {
    let warps = super::warps::ALL.iter().map(|w| ShadowWarp::of(w));
    prop::sample::select(
        std::iter::once(ShadowWarp::NONE)
            .chain(warps)
            .collect::<Vec<_>>(),
    )
}

fn scheme() -> impl Strategy<Value = SplitScheme> {
    prop_oneof![
        Just(SplitScheme::Uniform),
        Just(SplitScheme::Logarithmic),
        (0f32..=1.0).prop_map(|lambda| SplitScheme::Practical { lambda }),
    ]
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn split_maps_hold_their_receivers(
        (camera, aspect) in camera(),
        light in light(),
        scene in scene(),
        count in 1u32..=8,
        scheme in scheme(),
        stabilize in any::<bool>(),
        resolution in prop::sample::select(vec![1u32, 64, 1024, 4096]),
        samples in prop::collection::vec(unit_cube(), SAMPLES),
    ) {
        let bounds = scene_bounds(scene, &camera, aspect);
        let direction = light_direction(light, &camera);
        let splits = split_distances(camera.near, camera.far, count, scheme).unwrap();
        for pair in splits.windows(2) {
            let frustum = focus_split(
                &camera, aspect, pair[0], pair[1], &bounds, direction, resolution, stabilize,
            );
            check_finite(&frustum)?;
            check_receivers(&frustum, &camera, aspect, pair[0], pair[1], &bounds, &samples)?;
        }
    }

    #[test]
    fn warped_maps_hold_receivers_and_their_casters(
        (camera, aspect) in camera(),
        light in light(),
        scene in scene(),
        count in 1u32..=4,
        warp in warp(),
        resolution in prop::sample::select(vec![1u32, 64, 1024, 4096]),
        samples in prop::collection::vec(unit_cube(), SAMPLES),
    ) {
        let bounds = scene_bounds(scene, &camera, aspect);
        let direction = light_direction(light, &camera);
        let splits =
            split_distances(camera.near, camera.far, count, SplitScheme::default()).unwrap();
        for pair in splits.windows(2) {
            let frustum = focus_split_on(
                &camera,
                aspect,
                (pair[0], pair[1]),
                &bounds,
                std::slice::from_ref(&bounds),
                direction,
                resolution,
                false,
                warp,
            );
            check_finite(&frustum)?;
            check_receivers(&frustum, &camera, aspect, pair[0], pair[1], &bounds, &samples)?;
            check_casters(&frustum, &camera, aspect, (pair[0], pair[1]), &bounds, direction, &samples)?;
        }
    }

    #[test]
    fn split_distances_are_monotonic_with_exact_ends(
        log_near in -4f32..3.0,
        log_ratio in 2f32.log10()..6.0,
        count in 1u32..=8,
        scheme in scheme(),
    ) {
        let near = 10f32.powf(log_near);
        let far = near * 10f32.powf(log_ratio);
        prop_assume!(far.is_finite() && far > near);
        let c = split_distances(near, far, count, scheme).unwrap();
        prop_assert_eq!(c.len(), count as usize + 1);
        prop_assert_eq!(c[0], near);
        prop_assert_eq!(c[count as usize], far);
        prop_assert!(c.iter().all(|d| d.is_finite()), "{:?}", c);
        prop_assert!(c.windows(2).all(|w| w[0] < w[1]), "{:?}", c);
        let lambda = scheme.lambda();
        for (i, &d) in c.iter().enumerate() {
            let t = i as f64 / count as f64;
            let (n, f) = (f64::from(near), f64::from(far));
            let want = f64::from(lambda) * n * (f / n).powf(t) + (1.0 - f64::from(lambda)) * (n + (f - n) * t);
            prop_assert!((f64::from(d) - want).abs() <= 1e-5 * want, "C_{} = {} vs {}", i, d, want);
        }
    }
}

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn uniform_maps_hold_their_receivers(
        (camera, aspect) in camera(),
        light in light(),
        scene in scene(),
        samples in prop::collection::vec(unit_cube(), SAMPLES),
    ) {
        let bounds = scene_bounds(scene, &camera, aspect);
        let direction = light_direction(light, &camera);
        let frustum = uniform_directional(&camera, aspect, &bounds, direction, 2048);
        check_finite(&frustum)?;
        check_receivers(&frustum, &camera, aspect, camera.near, camera.far, &bounds, &samples)?;
    }

    #[test]
    fn directional_maps_hold_receivers_and_every_caster_in_front(
        direction in prop_oneof![vec3_in(2.0), axis()],
        centre in vec3_in(100.0),
        log_spread in -6f32..2.5,
        offsets in prop::collection::vec(vec3_in(1.0), 1..16),
        caster_centre in vec3_in(100.0),
        caster_half in half_extent(),
        stabilize in any::<bool>(),
    ) {
        let spread = 10f32.powf(log_spread);
        let receivers: Vec<Vec3> = offsets.iter().map(|&o| centre + o * spread).collect();
        let casters = Aabb { min: caster_centre - caster_half, max: caster_centre + caster_half };
        let frustum = focus_directional(direction, &receivers, &casters, 1024, stabilize);
        check_finite(&frustum)?;
        for &p in &receivers {
            check_in_clip(&frustum, p)?;
        }
        for corner in casters.corners() {
            let z = frustum.world_to_clip_point(corner).z;
            prop_assert!(z >= -EPS, "caster corner {} at depth {}", corner, z);
        }
    }
}

proptest! {
    #![proptest_config(config(1000))]

    #[test]
    fn spot_and_point_lights_are_finite_and_see_their_axis(
        position in vec3_in(100.0),
        direction in prop_oneof![vec3_in(1.0), axis(), Just(Vec3::ZERO)],
        fov_deg in 1f32..179.0,
        log_near in -3f32..1.0,
        log_ratio in 0.01f32..5.0,
    ) {
        let near = 10f32.powf(log_near);
        let far = near * 10f32.powf(log_ratio);
        let spot = perspective_light(position, direction, fov_deg.to_radians(), near, far, 1024);
        check_finite(&spot)?;
        let axis = direction.normalize_or(Vec3::NEG_Y);
        let mid = (near * far).sqrt();
        let c = spot.world_to_clip_point(position + axis * mid);
        // f32 rounding of the position, seen through the cone at depth `mid`.
        let rounding = 8.0 * f32::EPSILON * position.abs().max_element();
        let tolerance = 1e-2 + rounding / (mid * (fov_deg.to_radians() * 0.5).tan());
        prop_assert!(c.truncate().length() < tolerance, "{} (tolerance {})", c, tolerance);
        prop_assert!((0.0..=1.0).contains(&c.z), "{}", c);
        for face in point_light_faces(position, near, far, 512) {
            check_finite(&face)?;
        }
    }
}
