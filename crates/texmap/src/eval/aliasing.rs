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
//! map. The matrices are the renderer's own ([`crate::shadow::pass::plan_maps`]),
//! so no GPU is needed.

use crate::scene::{Camera, Light, Scene};
use crate::shadow::pass::plan_maps;
use crate::shadow::{LightFrustum, ShadowSettings, ShadowTechnique};
use crate::{Error, Result};
use glam::{Mat4, Vec3};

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
        }
    }
}

/// basic, pssm (3 practical splits, λ = 0.5), lispsm and pssm+lispsm: the
/// filters share these maps, so only the parameterisations are listed.
pub fn default_techniques() -> Vec<ShadowTechnique> {
    ["basic", "pssm", "lispsm", "pssm+lispsm"]
        .iter()
        .map(|n| ShadowTechnique::parse(n).unwrap().unwrap())
        .collect()
}

/// The world width of the larger side of a texel of `frustum` (a map of
/// `resolution` texels) at `p`, or `None` where `p` is off the map.
pub fn texel_width(frustum: &LightFrustum, resolution: u32, p: Vec3) -> Option<f32> {
    let m: Mat4 = frustum.world_to_clip;
    let q = m * p.extend(1.0);
    if q.w == 0.0 || q.w.is_nan() {
        return None;
    }
    let ndc = q.truncate() / q.w;
    if ndc.x.abs() > 1.0 || ndc.y.abs() > 1.0 || !(0.0..=1.0).contains(&ndc.z) {
        return None;
    }
    let row = |i: usize| Vec3::new(m.x_axis[i], m.y_axis[i], m.z_axis[i]);
    let gx = (row(0) - ndc.x * row(3)).length() / q.w.abs();
    let gy = (row(1) - ndc.y * row(3)).length() / q.w.abs();
    let g = gx.min(gy);
    (g > 0.0 && g.is_finite()).then(|| 2.0 / (resolution as f32 * g))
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
    let aspect = settings.width as f32 / settings.height as f32;
    let bounds = scene.bounds();
    let objects = scene.instance_bounds();
    let view_to_world = camera.world_to_view().inverse();
    let tan_y = (camera.fov_y * 0.5).tan();
    let tan_x = tan_y * aspect;
    let mut rows = Vec::new();
    for t in &settings.techniques {
        let sh = ShadowSettings::with_light_budget(*t, settings.budget, &light);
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
                        2 => &plan.frusta[crate::shadow::focus::cube_face(p - plan.perspective.0)],
                        _ => &plan.frusta[layer.min(plan.frusta.len() - 1)],
                    };
                    if let Some(w) = texel_width(frustum, sh.resolution, p) {
                        let e = w / pixel;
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

    #[test]
    fn texel_width_of_an_orthographic_map_is_its_extent_over_resolution() {
        let m = Mat4::orthographic_rh(-8.0, 8.0, -2.0, 2.0, 0.0, 10.0);
        let f = LightFrustum::new(Mat4::IDENTITY, m, 0.0);
        let w = texel_width(&f, 1024, Vec3::new(0.0, 0.0, -5.0)).unwrap();
        assert!((w - 16.0 / 1024.0).abs() < 1e-6, "{w}");
        assert!(texel_width(&f, 1024, Vec3::new(20.0, 0.0, -5.0)).is_none());
    }
}
