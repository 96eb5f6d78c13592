//! Picking a sun that measures something. A view scored under a sun that
//! leaves it almost all lit (or all dark) scores every technique near zero:
//! [`pick_sun`] casts a small ray-traced preview of the view under a handful
//! of suns and keeps the first whose shadowed share of the receivers lies
//! in [`SHADOWED_PCT`]. `eval shadow` calls it for scenes that bring no sun
//! of their own (a glTF file without lights) when no light is given.

use super::shadow::reference_visibility_in;
use crate::reference::raytrace::Bvh;
use crate::scene::{Camera, Light, Scene};

/// The preview's size, pixels: enough receivers for a share to within a
/// few percent, cheap enough for a dozen suns.
pub const PREVIEW: (u32, u32) = (64, 36);

/// The shadowed share of the preview's receivers, percent, a sun must give.
pub const SHADOWED_PCT: (f64, f64) = (10.0, 60.0);

/// The suns tried, in order, as (elevation, azimuth) in degrees: the
/// default sun first ([`Light::default_sun`], 40° up, from the front left
/// of the framing camera), then the same elevation from the three other
/// quarters, then 25° (turned 45°) and 15° up, whose shadows are longer.
pub fn candidates() -> Vec<(f32, f32)> {
    use crate::scene::light::{DEFAULT_SUN_AZIMUTH_DEG, DEFAULT_SUN_ELEVATION_DEG};
    [(DEFAULT_SUN_ELEVATION_DEG, 0.0), (25.0, 45.0), (15.0, 0.0)]
        .iter()
        .flat_map(|&(elevation, turn)| {
            (0..4).map(move |q| {
                let azimuth = (DEFAULT_SUN_AZIMUTH_DEG + turn + 90.0 * q as f32) % 360.0;
                (elevation, azimuth)
            })
        })
        .collect()
}

/// The sun [`pick_sun`] chose and what its preview showed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunPick {
    pub light: Light,
    pub elevation_deg: f32,
    pub azimuth_deg: f32,
    /// Share of the preview's receiver pixels in shadow, percent.
    pub shadowed_pct: f64,
}

/// The shadowed share, percent, of the receivers `camera` sees of `bvh`'s
/// scene under `light`, at the preview's size; `None` where it sees none.
pub fn preview_shadowed_pct(bvh: &Bvh, camera: &Camera, light: &Light) -> Option<f64> {
    let (w, h) = PREVIEW;
    let seen = reference_visibility_in(bvh, camera, light, w, h);
    let receivers = seen.iter().flatten().count();
    let dark = seen.iter().flatten().filter(|(lit, _)| !lit).count();
    (receivers > 0).then(|| 100.0 * dark as f64 / receivers as f64)
}

/// The first of [`candidates`] whose preview has [`SHADOWED_PCT`] of its
/// receivers in shadow, with `intensity`; `None` where none does.
pub fn pick_sun(scene: &Scene, camera: &Camera, intensity: f32) -> Option<SunPick> {
    let bvh = Bvh::build(scene);
    let (lo, hi) = SHADOWED_PCT;
    candidates()
        .into_iter()
        .find_map(|(elevation_deg, azimuth_deg)| {
            let light = Light::sun_from_angles(elevation_deg, azimuth_deg, intensity);
            let pct = preview_shadowed_pct(&bvh, camera, &light)?;
            (lo..=hi).contains(&pct).then_some(SunPick {
                light,
                elevation_deg,
                azimuth_deg,
                shadowed_pct: pct,
            })
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{BuiltinParams, BuiltinScene};

    #[test]
    fn tries_the_default_sun_first_then_lower_ones() {
        let c = candidates();
        assert_eq!(c.len(), 12);
        let (e, a) = c[0];
        let intensity = crate::scene::light::DEFAULT_SUN_INTENSITY;
        assert_eq!(
            Light::sun_from_angles(e, a, intensity),
            Light::default_sun()
        );
        assert!(c.windows(2).all(|w| w[0].0 >= w[1].0));
    }

    #[test]
    fn picks_a_sun_that_shadows_part_of_the_city() {
        let scene = BuiltinScene::City.build(&BuiltinParams::default());
        let camera = scene.camera.unwrap();
        let pick = pick_sun(&scene, &camera, 3.0).expect("some sun shadows the city");
        let (lo, hi) = SHADOWED_PCT;
        assert!((lo..=hi).contains(&pick.shadowed_pct), "{pick:?}");
        let bvh = Bvh::build(&scene);
        let again = preview_shadowed_pct(&bvh, &camera, &pick.light).unwrap();
        assert_eq!(again, pick.shadowed_pct);
    }

    #[test]
    fn a_scene_with_nothing_to_cast_gets_no_pick() {
        // One plane: nothing shadows it under any sun.
        let scene = BuiltinScene::Wall.build(&BuiltinParams {
            texture_size: 64,
            ..BuiltinParams::default()
        });
        let camera = scene.camera.unwrap();
        assert_eq!(pick_sun(&scene, &camera, 3.0), None);
    }
}
