//! Bytes -> `in.toml` -> `scene_file::load`. Beside the file sit a colour
//! PNG `t.png`, a grey height PNG `h.png` and a one-triangle `m.gltf`, so
//! that texture and mesh paths can resolve. Never a panic; errors are one
//! line; a loaded scene's meshes validate with finite unit tangents, its
//! materials, camera and lights are usable.
#![no_main]

#[path = "common.rs"]
mod common;

use libfuzzer_sys::fuzz_target;
use texmap::scene::Light;

fn setup() {
    common::report_caught_panics_once();
    let dir = common::scratch();
    let png = texmap::scene::RgbaImage::from_fn(4, 2, |x, y| {
        image::Rgba([x as u8 * 60, y as u8 * 120, 200, 255])
    });
    texmap::image_io::save_png_atomic(&dir.join("t.png"), &png).unwrap();
    let h = texmap::scene::HeightMap::from_fn(4, 4, |u, v| u * v);
    texmap::image_io::save_height_map_png_atomic(&dir.join("h.png"), &h).unwrap();
    std::fs::write(dir.join("m.gltf"), common::TRIANGLE_GLTF).unwrap();
}

fuzz_target!(init: setup(), |data: &[u8]| {
    let path = common::scratch().join("in.toml");
    std::fs::write(&path, data).unwrap();
    match texmap::scene::scene_file::load(&path) {
        Ok(scene) => {
            assert!(!scene.instances.is_empty());
            for inst in &scene.instances {
                let m = &inst.mesh;
                m.validate().expect("mesh validates");
                assert_eq!(m.tangents.len(), m.positions.len());
                for t in &m.tangents {
                    let len = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
                    assert!((len - 1.0).abs() < 1e-3, "tangent {t:?}");
                    assert!(t[3] == 1.0 || t[3] == -1.0, "tangent {t:?}");
                }
                assert!(inst.material < scene.materials.len());
                assert!(inst.model_to_world.is_finite());
            }
            for m in &scene.materials {
                assert!(m.base_color.is_finite() && m.height_scale.is_finite());
                assert!(m.shininess.is_finite() && m.specular.is_finite() && m.uv_scale > 0.0);
                if m.height_map.is_some() {
                    assert!(m.normal_texture.is_some(), "height map without a normal map");
                }
            }
            if let Some(c) = scene.camera {
                assert!(c.eye.is_finite() && c.target.is_finite() && c.eye != c.target);
                assert!(c.near > 0.0 && c.far > c.near && c.far.is_finite());
                assert!(c.fov_y > 0.0 && c.fov_y < std::f32::consts::PI);
            }
            for l in &scene.lights {
                match *l {
                    Light::Directional { direction, color } => {
                        assert!((direction.length() - 1.0).abs() < 1e-3 && color.is_finite())
                    }
                    Light::Point { position, color, range } => {
                        assert!(position.is_finite() && color.is_finite() && range > 0.0)
                    }
                    Light::Spot { position, direction, color, range, inner_angle, outer_angle } => {
                        assert!(position.is_finite() && color.is_finite() && range > 0.0);
                        assert!((direction.length() - 1.0).abs() < 1e-3);
                        assert!(0.0 <= inner_angle && inner_angle < outer_angle);
                    }
                }
            }
            assert!(scene.ambient.is_finite());
        }
        Err(e) => common::assert_one_line(&e),
    }
});
