use super::*;
use crate::scene::Aabb;
use crate::shadow::body::{caster_region, slice_box_body};
use crate::shadow::focus::frustum_corners_world;

const ASPECT: f32 = 1.5;
const EPS: f32 = 1e-3;

fn scene() -> Aabb {
    Aabb {
        min: Vec3::new(-40.0, 0.0, -40.0),
        max: Vec3::new(40.0, 12.0, 40.0),
    }
}

fn camera() -> Camera {
    Camera::look_at(Vec3::new(0.0, 6.0, 30.0), Vec3::new(0.0, 0.0, 0.0))
        .with_fov_deg(60.0)
        .with_depth_range(0.5, 120.0)
}

fn body(camera: &Camera, scene: &Aabb) -> Vec<Vec3> {
    let slice = frustum_corners_world(camera, ASPECT, camera.near, camera.far);
    slice_box_body(&slice, scene)
}

fn casters(camera: &Camera, scene: &Aabb, light: Vec4) -> Vec<Vec3> {
    let slice = frustum_corners_world(camera, ASPECT, camera.near, camera.far);
    caster_region(&slice, scene, light)
}

fn fit_for(camera: &Camera, light: Vec4) -> Option<PsmFit> {
    fit_in(camera, &scene(), light)
}

fn fit_in(camera: &Camera, scene: &Aabb, light: Vec4) -> Option<PsmFit> {
    let body = body(camera, scene);
    let casters = casters(camera, scene, light);
    fit(camera, &body, &casters, light, 1024, PsmParams::default())
}

/// The ray parameter where p + t·dir leaves `b`.
fn exit_distance(p: Vec3, dir: Vec3, b: &Aabb) -> f32 {
    (0..3)
        .filter(|&i| dir[i] != 0.0)
        .map(|i| {
            let wall = if dir[i] > 0.0 { b.max[i] } else { b.min[i] };
            (wall - p[i]) / dir[i]
        })
        .fold(f32::INFINITY, f32::min)
        .max(0.0)
}

/// Points of the view frustum inside the scene, and points on their way
/// to the light inside the scene (the casters that can shadow them).
fn check_holds_receivers_and_casters(camera: &Camera, light: Vec4, f: &LightFrustum) {
    let inv = camera.world_to_clip(ASPECT).inverse();
    let mut checked = 0;
    for i in 0..9 {
        for j in 0..9 {
            for k in 0..9 {
                let ndc = Vec3::new(i as f32 / 4.0 - 1.0, j as f32 / 4.0 - 1.0, k as f32 / 8.0);
                let p = inv.project_point3(ndc);
                if !scene().contains(p) {
                    continue;
                }
                checked += 1;
                let dir = if light.w == 0.0 {
                    light.truncate()
                } else {
                    light.truncate() - p
                };
                let t_exit = exit_distance(p, dir, &scene()).min(if light.w == 0.0 {
                    f32::INFINITY
                } else {
                    1.0
                });
                for s in 0..=8 {
                    let q = p + dir * (t_exit * s as f32 / 8.0);
                    let h = f.world_to_clip * q.extend(1.0);
                    let c = h.truncate() / h.w;
                    assert!(
                        h.w > 0.0
                            && c.x.abs() <= 1.0 + EPS
                            && c.y.abs() <= 1.0 + EPS
                            && (-EPS..=1.0 + EPS).contains(&c.z),
                        "{q} (from receiver {p}, step {s}) lands at {c} (w {})",
                        h.w
                    );
                }
            }
        }
    }
    assert!(checked > 100, "{checked} receivers");
}

fn directional(travel: Vec3) -> Vec4 {
    homogeneous_light(Some(-travel), None)
}

#[test]
fn a_sun_in_front_becomes_a_point_light() {
    // The camera looks along −z; this sun shines back toward it.
    let light = directional(Vec3::new(0.3, -1.0, 0.8));
    let fit = fit_for(&camera(), light).expect("fits");
    assert_eq!(fit.case, LightCase::Point);
    assert!(fit.frustum.is_finite());
    check_holds_receivers_and_casters(&camera(), light, &fit.frustum);
}

#[test]
fn a_sun_behind_becomes_an_inverted_point_light_and_slides_the_camera_back() {
    let light = directional(Vec3::new(0.3, -1.0, -0.8));
    let fit = fit_for(&camera(), light).expect("fits");
    assert_eq!(fit.case, LightCase::InvertedPoint);
    // Casters up to the scene's top, between the camera and the light.
    assert!(fit.shift > 0.0, "shift {}", fit.shift);
    check_holds_receivers_and_casters(&camera(), light, &fit.frustum);
    // Depth still grows away from the real light along its rays.
    let p = Vec3::new(1.0, 0.0, 5.0);
    let z = |q: Vec3| fit.frustum.world_to_clip_point(q).z;
    assert!(
        z(p + light.truncate() * 3.0) < z(p),
        "occluder nearer than receiver"
    );
}

#[test]
fn a_sun_parallel_to_the_image_plane_stays_directional() {
    let forward = camera().forward();
    let side = forward.cross(Vec3::Y).normalize();
    // Perpendicular to the view direction, from above and the side.
    let travel = (side - forward.cross(side).normalize() * 2.0).normalize();
    assert!(travel.dot(forward).abs() < 1e-6);
    let light = directional(travel);
    let fit = fit_for(&camera(), light).expect("fits");
    assert_eq!(fit.case, LightCase::Directional);
    check_holds_receivers_and_casters(&camera(), light, &fit.frustum);
}

#[test]
fn point_lights_by_the_camera_plane() {
    let camera = camera();
    let forward = camera.forward();
    let right = forward.cross(Vec3::Y).normalize();
    let up = right.cross(forward);
    // On the camera plane, far to the side and above: directional in PPS.
    let on_plane = camera.eye + right * 300.0 + up * 200.0;
    assert!((on_plane - camera.eye).dot(forward).abs() < 1e-3);
    let cases = [
        (on_plane, LightCase::Directional),
        (on_plane + forward * 150.0, LightCase::Point),
        (on_plane - forward * 150.0, LightCase::InvertedPoint),
    ];
    for (position, case) in cases {
        let light = homogeneous_light(None, Some(position));
        let body = body(&camera, &scene());
        let casters = casters(&camera, &scene(), light);
        // No slide, so the camera plane stays where it is.
        let params = PsmParams { near_ratio: 0.001 };
        let fit = fit(&camera, &body, &casters, light, 1024, params)
            .unwrap_or_else(|| panic!("{position}"));
        if case != LightCase::InvertedPoint {
            assert_eq!(fit.shift, 0.0, "{position}: every caster lies in front");
        }
        assert_eq!(fit.case, case, "{position}");
        check_holds_receivers_and_casters(&camera, light, &fit.frustum);
    }
}

/// Over low ground seen from above, the map's texels are smaller near the
/// viewer than far from it, and smaller there than an orthographic map's
/// of the same resolution.
#[test]
fn texels_crowd_near_the_viewer() {
    let camera = camera();
    let ground = Aabb {
        min: Vec3::new(-40.0, 0.0, -40.0),
        max: Vec3::new(40.0, 1.0, 40.0),
    };
    for travel in [Vec3::new(0.3, -1.0, 0.8), Vec3::new(0.3, -1.0, -0.8)] {
        let light = directional(travel);
        let fit = fit_in(&camera, &ground, light).expect("fits");
        let near = Vec3::new(0.0, 0.0, 20.0);
        let far = Vec3::new(0.0, 0.0, -35.0);
        let texel = |p: Vec3| widest_texel(&fit.frustum.world_to_clip.as_dmat4(), &[p], 1024);
        let ortho = crate::shadow::focus::focus_directional(
            travel,
            &body(&camera, &ground),
            &ground,
            1024,
            false,
        );
        println!(
            "{travel}: {:?} near {} far {} ortho {}",
            fit.case,
            texel(near),
            texel(far),
            ortho.texel_world_size
        );
        assert!(
            texel(near) * 2.0 < texel(far),
            "{} vs {}",
            texel(near),
            texel(far)
        );
        assert!(
            texel(near) < 0.5 * f64::from(ortho.texel_world_size),
            "{} vs {}",
            texel(near),
            ortho.texel_world_size
        );
    }
}

#[test]
fn degenerate_cases_fall_back() {
    let camera = camera();
    // A sun shining straight back at the camera over a scene that fills the
    // frustum: its vanishing point is the image's centre, just past the far
    // plane, and the map would need a field of view of nearly 180°.
    let everywhere = Aabb {
        min: Vec3::splat(-1e3),
        max: Vec3::splat(1e3),
    };
    let body = body(&camera, &everywhere);
    let light = directional(-camera.forward());
    let casters = casters(&camera, &everywhere, light);
    assert!(fit(&camera, &body, &casters, light, 512, PsmParams::default()).is_none());
    let ortho = Camera {
        orthographic: Some(10.0),
        ..camera
    };
    assert!(fit_for(&ortho, directional(Vec3::NEG_Y)).is_none());
    assert!(fit(
        &camera,
        &[],
        &[],
        directional(Vec3::NEG_Y),
        512,
        PsmParams::default()
    )
    .is_none());
    let nan = [Vec3::NAN];
    assert!(fit(
        &camera,
        &nan,
        &nan,
        directional(Vec3::NEG_Y),
        512,
        PsmParams::default()
    )
    .is_none());
}

#[test]
fn near_planes_from_a_hundredth_to_ten_keep_finite_maps() {
    for near in [0.01, 0.1, 1.0, 10.0] {
        let camera = camera().with_depth_range(near, 120.0);
        for travel in [
            Vec3::new(0.3, -1.0, 0.8),
            Vec3::new(0.3, -1.0, -0.8),
            Vec3::NEG_Y,
        ] {
            let light = directional(travel);
            if let Some(fit) = fit_for(&camera, light) {
                assert!(fit.frustum.is_finite());
                check_holds_receivers_and_casters(&camera, light, &fit.frustum);
            }
        }
    }
}
