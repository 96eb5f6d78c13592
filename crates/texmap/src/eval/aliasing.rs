//! `eval aliasing`: how large each technique's shadow-map texels are on
//! screen, against view depth.
//!
//! Perspective aliasing (Stamminger & Drettakis 2002; Lloyd et al. 2008) is
//! the ratio of a shadow-map texel's world width to the world width of a
//! screen pixel where both fall: 1 is one texel per pixel, 10 a texel
//! spread over ten pixels, an edge jagged in steps of ten. Here the texel's
//! width is taken across the light (from the Jacobian of the map's
//! projection, the larger side of the texel) and the pixel's on a surface
//! facing the camera, 2·z·tan(fov_y / 2) / height at view depth z; surface
//! orientation (projection aliasing) is left out, so the figure is a
//! property of the map's parameterisation alone. For each of `depths` view
//! depths, spaced logarithmically over the maps' depth range, the error is
//! the largest over a `grid`² lattice (65² by default, fine enough to meet a
//! 40 m tall city 2 km away) across the image plane at that depth,
//! over the lattice points inside the scene's bounds and on their split's
//! map. The matrices are the renderer's own ([`crate::shadow::plan::plan_maps`]),
//! so no GPU is needed.

use crate::scene::{Camera, Instance, Light, Material, Scene};
use crate::shadow::plan::plan_maps;
use crate::shadow::{LightFrustum, ShadowSettings, ShadowTechnique, SplitScheme};
use crate::{Error, Result};
use glam::{Mat4, Vec3};
use std::sync::Arc;

/// One technique's row.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AliasingRow {
    pub scene: String,
    pub technique: String,
    pub texels: u64,
    /// The largest error over every sampled depth.
    pub max_error: f32,
    /// The mean of the curve's errors.
    pub mean_error: f32,
    /// `[view_depth, error]` pairs, nearest first; depths where no lattice
    /// point lies in the scene and on the map are left out.
    pub curve: Vec<[f32; 2]>,
}

/// What to evaluate.
#[derive(Clone, Debug)]
pub struct AliasingEval {
    /// The image the camera renders (the pixel size follows its height).
    pub width: u32,
    pub height: u32,
    /// Side of the single map that sets the texel budget.
    pub budget: u32,
    pub techniques: Vec<ShadowTechnique>,
    /// View depths sampled.
    pub depths: u32,
    /// Lattice points per image axis at each depth.
    pub grid: u32,
    /// How the error is measured.
    pub measure: Measure,
    /// Parameters set on every technique that takes them (the split
    /// count and scheme, psm's near bound, …); each must be taken by one.
    pub params: Vec<crate::shadow::settings::ParamText>,
}

/// The error a curve plots.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Measure {
    /// Texel width over pixel width, both in world units at the point,
    /// with the texel budget shared between splits.
    #[default]
    TexelsPerPixel,
    /// Lloyd et al. 2006's normalisation of dp/ds: (dz/ds) / z, the view
    /// depth one unit of a map's coordinate s spans along the view
    /// direction, over the view depth, for maps of one resolution each.
    /// One uniform map fitted to the view scores (z_f − z_n) / z.
    Lloyd,
}

impl Default for AliasingEval {
    fn default() -> Self {
        AliasingEval {
            width: 960,
            height: 540,
            budget: 2048,
            techniques: default_techniques(),
            depths: 32,
            grid: 65,
            measure: Measure::TexelsPerPixel,
            params: Vec::new(),
        }
    }
}

/// basic, psm, pssm (3 practical splits, λ = 0.5), lispsm and pssm+lispsm: the
/// filters share these maps, so only the parameterisations are listed.
pub fn default_techniques() -> Vec<ShadowTechnique> {
    ["basic", "psm", "pssm", "lispsm", "pssm+lispsm"]
        .iter()
        .map(|n| ShadowTechnique::parse(n).unwrap().unwrap())
        .collect()
}

/// The world width of the larger side of a texel of `frustum` (a map of
/// `resolution` texels) at `p`, or `None` where `p` is off the map.
pub fn texel_width(frustum: &LightFrustum, resolution: u32, p: Vec3) -> Option<f32> {
    let (m, q, ndc) = on_map(frustum, p)?;
    let row = |i: usize| Vec3::new(m.x_axis[i], m.y_axis[i], m.z_axis[i]);
    let gx = (row(0) - ndc.x * row(3)).length() / q.w.abs();
    let gy = (row(1) - ndc.y * row(3)).length() / q.w.abs();
    let g = gx.min(gy);
    (g > 0.0 && g.is_finite()).then(|| 2.0 / (resolution as f32 * g))
}

/// The map's projection, `p` in its clip space and in NDC, or `None` where
/// `p` is off the map.
fn on_map(frustum: &LightFrustum, p: Vec3) -> Option<(Mat4, glam::Vec4, Vec3)> {
    let m: Mat4 = frustum.world_to_clip;
    let q = m * p.extend(1.0);
    if q.w == 0.0 || q.w.is_nan() {
        return None;
    }
    let ndc = q.truncate() / q.w;
    if ndc.x.abs() > 1.0 || ndc.y.abs() > 1.0 || !(0.0..=1.0).contains(&ndc.z) {
        return None;
    }
    Some((m, q, ndc))
}

/// dz/ds at `p`: the world distance along the unit view direction
/// `forward` over which the map's coordinate s (in [0, 1] across the map)
/// changes by one, or `None` where `p` is off the map.
pub fn depth_per_map_unit(frustum: &LightFrustum, p: Vec3, forward: Vec3) -> Option<f32> {
    let (m, q, ndc) = on_map(frustum, p)?;
    let dq = m * forward.extend(0.0);
    // d(ndc)/dt along p + t·forward; s = ndc / 2 + 1/2.
    let dx = (dq.x - ndc.x * dq.w) / q.w;
    let dy = (dq.y - ndc.y * dq.w) / q.w;
    let ds = 0.5 * (dx * dx + dy * dy).sqrt();
    (ds > 0.0 && ds.is_finite()).then(|| 1.0 / ds)
}

/// The survey's Fig. 22 setting (after Lloyd et al. 2006): near : far =
/// 1 : 100, the light overhead, perpendicular to the view direction.
pub const FIG22_NEAR: f32 = 1.0;
pub const FIG22_FAR: f32 = 100.0;

/// The Fig. 22 scene, camera and light: a camera at the origin looking
/// along −Z with a 60° vertical field of view and depth range
/// [`FIG22_NEAR`, `FIG22_FAR`], a box that holds its view frustum (the
/// receivers and casters), and a sun travelling straight down.
pub fn fig22_view(aspect: f32) -> (Scene, Camera, Light) {
    let camera = Camera {
        fov_y: 60f32.to_radians(),
        ..Camera::look_at(Vec3::ZERO, Vec3::NEG_Z)
    }
    .with_depth_range(FIG22_NEAR, FIG22_FAR);
    let half_h = FIG22_FAR * (camera.fov_y * 0.5).tan();
    let half_w = half_h * aspect.max(1e-3);
    let size = Vec3::new(2.0 * half_w, 2.0 * half_h, FIG22_FAR - FIG22_NEAR);
    let centre = Vec3::new(0.0, 0.0, -(FIG22_NEAR + FIG22_FAR) * 0.5);
    let scene = Scene {
        name: "fig22".into(),
        instances: vec![Instance {
            mesh: Arc::new(crate::scene::procedural::box_mesh(size)),
            material: 0,
            model_to_world: Mat4::from_translation(centre),
        }],
        materials: vec![Material::default()],
        ..Scene::default()
    };
    (scene, camera, Light::sun(Vec3::NEG_Y, 1.0))
}

/// The analytic maximum errors of Fig. 22's setting under [`Measure::Lloyd`]
/// (Lloyd et al. 2006; Wimmer et al. 2004; Zhang et al. 2006).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Fig22Bounds {
    /// One uniform map: (z_f − z_n) / z_n.
    pub uniform: f32,
    /// LiSPSM with n_opt: (z_f − z_n) / √(z_n z_f).
    pub lispsm: f32,
    /// 3 practical splits (λ = 0.5), each uniform: the largest
    /// (C_i+1 − C_i) / C_i.
    pub pssm: f32,
    /// The same splits, each warped: the largest (C_i+1 − C_i) / √(C_i C_i+1).
    pub pssm_lispsm: f32,
    /// The logarithmic ideal, ln(z_f / z_n).
    pub logarithmic: f32,
}

impl Fig22Bounds {
    pub fn new() -> Result<Self> {
        let (n, f) = (FIG22_NEAR, FIG22_FAR);
        let cuts = crate::shadow::splits::split_distances(
            n,
            f,
            3,
            SplitScheme::Practical { lambda: 0.5 },
        )?;
        let worst = |g: &dyn Fn(f32, f32) -> f32| {
            cuts.windows(2).map(|c| g(c[0], c[1])).fold(0.0, f32::max)
        };
        Ok(Fig22Bounds {
            uniform: (f - n) / n,
            lispsm: (f - n) / (n * f).sqrt(),
            pssm: worst(&|a, b| (b - a) / a),
            pssm_lispsm: worst(&|a, b| (b - a) / (a * b).sqrt()),
            logarithmic: (f / n).ln(),
        })
    }
}

pub fn evaluate(
    scene: &Scene,
    camera: Camera,
    light: Light,
    settings: &AliasingEval,
) -> Result<Vec<AliasingRow>> {
    if settings.width == 0 || settings.height == 0 || settings.depths < 2 || settings.grid < 1 {
        return Err(Error::param(
            "aliasing eval",
            format!(
                "{}x{} image, {} depths, {}² lattice (need a non-empty image, 2 or more depths, 1 or more points)",
                settings.width, settings.height, settings.depths, settings.grid
            ),
        ));
    }
    if camera.orthographic.is_some() {
        return Err(Error::param(
            "camera",
            "is orthographic; eval aliasing measures perspective aliasing, which needs a perspective view (give one with --camera)",
        ));
    }
    crate::shadow::settings::check_taken(&settings.params, &settings.techniques)?;
    let aspect = settings.width as f32 / settings.height as f32;
    let bounds = scene.bounds();
    let objects = scene.instance_bounds();
    let view_to_world = camera.world_to_view().inverse();
    let tan_y = (camera.fov_y * 0.5).tan();
    let tan_x = tan_y * aspect;
    let mut rows = Vec::new();
    let forward = (camera.target - camera.eye).normalize_or(Vec3::NEG_Z);
    for t in &settings.techniques {
        let mut sh = ShadowSettings::new(*t);
        sh.set_taken(&settings.params, u32::MAX)?;
        // After the flags, which may change the layer count.
        match settings.measure {
            Measure::TexelsPerPixel => sh.share_budget(settings.budget, &light),
            Measure::Lloyd => sh.resolution = settings.budget,
        }
        sh.validate(u32::MAX)?;
        let plan = plan_maps(&sh, &camera, aspect, &bounds, &objects, &light)?;
        let (near, far) = (plan.cuts[0], *plan.cuts.last().expect("two cuts"));
        let mut curve = Vec::new();
        for k in 0..settings.depths {
            let s = k as f32 / (settings.depths - 1) as f32;
            let z = near * (far / near).powf(s);
            let layer = plan.cuts[1..plan.cuts.len() - 1]
                .iter()
                .filter(|&&c| z > c)
                .count();
            let pixel = 2.0 * z * tan_y / settings.height as f32;
            let mut worst: Option<f32> = None;
            for j in 0..settings.grid {
                for i in 0..settings.grid {
                    let at = |n: u32| {
                        if settings.grid == 1 {
                            0.0
                        } else {
                            n as f32 / (settings.grid - 1) as f32 * 2.0 - 1.0
                        }
                    };
                    let v = Vec3::new(at(i) * tan_x * z, at(j) * tan_y * z, -z);
                    let p = view_to_world.transform_point3(v);
                    if !(bounds.min.cmple(p).all() && p.cmple(bounds.max).all()) {
                        continue;
                    }
                    let frustum = match plan.perspective.2 {
                        // Point lights: the cube face the direction picks.
                        2 => {
                            &plan.frusta[crate::shadow::punctual::cube_face(p - plan.perspective.0)]
                        }
                        _ => &plan.frusta[layer.min(plan.frusta.len() - 1)],
                    };
                    let e = match settings.measure {
                        Measure::TexelsPerPixel => {
                            texel_width(frustum, sh.resolution, p).map(|w| w / pixel)
                        }
                        Measure::Lloyd => depth_per_map_unit(frustum, p, forward).map(|d| d / z),
                    };
                    if let Some(e) = e {
                        worst = Some(worst.map_or(e, |x: f32| x.max(e)));
                    }
                }
            }
            if let Some(e) = worst {
                curve.push([z, e]);
            }
        }
        let max_error = curve.iter().map(|c| c[1]).fold(0.0, f32::max);
        let mean_error = if curve.is_empty() {
            0.0
        } else {
            curve.iter().map(|c| c[1]).sum::<f32>() / curve.len() as f32
        };
        rows.push(AliasingRow {
            scene: scene.name.clone(),
            technique: t.name(),
            texels: sh.texels(),
            max_error,
            mean_error,
            curve,
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{BuiltinParams, BuiltinScene};

    fn rows() -> Vec<AliasingRow> {
        let city = BuiltinScene::City.build(&BuiltinParams {
            texture_size: 16,
            ..BuiltinParams::default()
        });
        evaluate(
            &city,
            city.camera.unwrap(),
            city.lights[0],
            &AliasingEval::default(),
        )
        .unwrap()
    }

    #[test]
    fn orthographic_cameras_are_refused() {
        let city = BuiltinScene::City.build(&BuiltinParams {
            texture_size: 16,
            ..BuiltinParams::default()
        });
        let camera = Camera {
            orthographic: Some(10.0),
            ..city.camera.unwrap()
        };
        let e = evaluate(&city, camera, city.lights[0], &AliasingEval::default()).unwrap_err();
        assert!(e.to_string().contains("orthographic"), "{e}");
    }

    /// A single orthographic map's texels have one size, so its error falls
    /// as 1/z: largest at the near plane, the nearest depth's error about
    /// far/near times the farthest's.
    #[test]
    fn basic_error_falls_as_one_over_depth() {
        let rows = rows();
        let basic = rows.iter().find(|r| r.technique == "basic").unwrap();
        let (first, last) = (basic.curve[0], *basic.curve.last().unwrap());
        let expected = last[0] / first[0];
        let got = first[1] / last[1];
        assert!((got / expected - 1.0).abs() < 0.05, "{first:?} {last:?}");
        assert_eq!(basic.max_error, first[1]);
    }

    /// Splits and the warp both shrink the worst (near) error.
    #[test]
    fn splits_and_warps_cut_the_worst_error() {
        let rows = rows();
        let max = |t: &str| rows.iter().find(|r| r.technique == t).unwrap().max_error;
        assert!(
            max("pssm") < max("basic") / 3.0,
            "{} vs {}",
            max("pssm"),
            max("basic")
        );
        assert!(
            max("lispsm") < max("basic") / 3.0,
            "{} vs {}",
            max("lispsm"),
            max("basic")
        );
        for r in &rows {
            assert!(
                r.curve.len() >= 2,
                "{}: {} depths",
                r.technique,
                r.curve.len()
            );
            assert!(r.curve.windows(2).all(|w| w[0][0] < w[1][0]));
            assert!(r.mean_error <= r.max_error);
        }
    }

    fn fig22_rows() -> Vec<AliasingRow> {
        let settings = AliasingEval {
            measure: Measure::Lloyd,
            ..AliasingEval::default()
        };
        let (scene, camera, light) = fig22_view(settings.width as f32 / settings.height as f32);
        let rows = evaluate(&scene, camera, light, &settings).unwrap();
        for r in &rows {
            println!(
                "{}: max {:.2} mean {:.2}",
                r.technique, r.max_error, r.mean_error
            );
        }
        rows
    }

    /// Under Fig. 22's setting the measured maxima meet the analytic ones:
    /// one uniform map (z_f − z_n) / z_n, LiSPSM within 25% of its bound and
    /// at most a fifth of uniform's, splits of warped maps below plain
    /// splits.
    #[test]
    fn fig22_errors_meet_the_analytic_bounds() {
        let rows = fig22_rows();
        let b = Fig22Bounds::new().unwrap();
        let max = |t: &str| rows.iter().find(|r| r.technique == t).unwrap().max_error;
        assert!(
            (max("basic") / b.uniform - 1.0).abs() < 0.05,
            "basic {} vs {}",
            max("basic"),
            b.uniform
        );
        assert!(
            (max("lispsm") / b.lispsm - 1.0).abs() <= 0.25,
            "lispsm {} vs {}",
            max("lispsm"),
            b.lispsm
        );
        assert!(
            max("lispsm") * 5.0 <= max("basic"),
            "lispsm {} vs basic {}",
            max("lispsm"),
            max("basic")
        );
        assert!(
            (max("pssm") / b.pssm - 1.0).abs() < 0.1,
            "pssm {} vs {}",
            max("pssm"),
            b.pssm
        );
        assert!(
            max("pssm+lispsm") < max("pssm"),
            "{} vs {}",
            max("pssm+lispsm"),
            max("pssm")
        );
        assert!(
            (b.lispsm - 9.9).abs() < 0.01 && (b.pssm_lispsm - 4.2).abs() < 0.1,
            "{b:?}"
        );
        // psm crowds its texels at the near end: its near-field error is
        // far below uniform's there (measured 0.99 against 99.2).
        let near = |t: &str| rows.iter().find(|r| r.technique == t).unwrap().curve[0][1];
        assert!(
            near("psm") * 10.0 < near("basic"),
            "psm {} vs basic {} at z_n",
            near("psm"),
            near("basic")
        );
    }

    #[test]
    fn texel_width_of_an_orthographic_map_is_its_extent_over_resolution() {
        let m = Mat4::orthographic_rh(-8.0, 8.0, -2.0, 2.0, 0.0, 10.0);
        let f = LightFrustum::new(Mat4::IDENTITY, m, 0.0);
        let w = texel_width(&f, 1024, Vec3::new(0.0, 0.0, -5.0)).unwrap();
        assert!((w - 16.0 / 1024.0).abs() < 1e-6, "{w}");
        assert!(texel_width(&f, 1024, Vec3::new(20.0, 0.0, -5.0)).is_none());
    }
}
