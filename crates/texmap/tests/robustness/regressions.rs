//! Every kept fuzzing input through its cargo-fuzz target's code path,
//! and mutated scene files into the scene-file loader.

use super::*;

fn regression_files(kind: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz_regressions")
        .join(kind);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.file_name().is_some_and(|n| n != "README.md"))
        .collect();
    files.sort();
    files
}

/// Every kept input of the `gltf_import` target, through its code path.
/// Files named `ok-*` must load.
#[test]
fn fuzz_regressions_gltf() {
    let files = regression_files("gltf");
    assert!(!files.is_empty());
    let d = TempDir::new("regress-gltf");
    write_gltf_siblings(&d);
    for f in files {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let bytes = std::fs::read(&f).unwrap();
        let scene = check_gltf_bytes(&name, &d, &bytes);
        if name.starts_with("ok-") {
            assert!(scene.is_some(), "{name} must load");
        }
    }
}

/// Every kept input of the `height_map_bake` target, through its code path
/// (written as `h.tga`, as the target does). Files named `ok-*` must load.
#[test]
fn fuzz_regressions_height() {
    let files = regression_files("height");
    assert!(!files.is_empty());
    let d = TempDir::new("regress-height");
    for f in files {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let p = d.write("h.tga", std::fs::read(&f).unwrap());
        check_image_file(&name, &p);
        if name.starts_with("ok-") {
            texmap::image_io::load_height_map(&p, HeightConvention::Height)
                .unwrap_or_else(|e| panic!("{name} must load: {e}"));
        }
    }
}

/// The files beside a scene file in the `scene_file` fuzz target's scratch
/// directory: `t.png` (4x2 RGBA), `h.png` (a 4x4 16-bit height map) and
/// `m.gltf` (one triangle in a `data:` buffer, one material).
fn write_scene_siblings(d: &TempDir) {
    let png = RgbaImage::from_fn(4, 2, |x, y| {
        image::Rgba([x as u8 * 60, y as u8 * 120, 200, 255])
    });
    texmap::image_io::save_png_atomic(&d.0.join("t.png"), &png).unwrap();
    let h = HeightMap::from_fn(4, 4, |u, v| u * v);
    texmap::image_io::save_height_map_png_atomic(&d.0.join("h.png"), &h).unwrap();
    d.write(
        "m.gltf",
        br#"{"asset":{"version":"2.0"},
"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
"bufferViews":[{"buffer":0,"byteLength":36}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
"materials":[{"name":"red","pbrMetallicRoughness":{"baseColorFactor":[1,0,0,1]}}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0},"material":0}]}],
"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]}"#,
    );
}

/// The `scene_file` fuzz target's check: `in.toml` loads into a scene whose
/// meshes validate with sane tangents, whose materials with a height map
/// have a normal map and whose camera and lights are finite, or fails with
/// one line.
fn check_scene_file_bytes(what: &str, d: &TempDir, bytes: &[u8]) -> Option<Scene> {
    let p = d.write("in.toml", bytes);
    match texmap::scene::scene_file::load(&p) {
        Ok(scene) => {
            assert!(!scene.instances.is_empty(), "{what}");
            check_scene(what, &scene);
            for m in &scene.materials {
                assert!(
                    m.base_color.is_finite() && m.height_scale.is_finite(),
                    "{what}"
                );
                assert!(
                    m.height_map.is_none() || m.normal_texture.is_some(),
                    "{what}"
                );
            }
            if let Some(c) = scene.camera {
                assert!(
                    c.eye.is_finite() && c.target.is_finite() && c.eye != c.target,
                    "{what}"
                );
                assert!(
                    c.near > 0.0 && c.far > c.near && c.far.is_finite(),
                    "{what}"
                );
            }
            for l in &scene.lights {
                let finite = match *l {
                    texmap::scene::Light::Directional {
                        direction, color, ..
                    } => direction.is_normalized() && color.is_finite(),
                    texmap::scene::Light::Point {
                        position,
                        color,
                        range,
                        ..
                    } => position.is_finite() && color.is_finite() && range > 0.0,
                    texmap::scene::Light::Spot {
                        position,
                        direction,
                        color,
                        range,
                        ..
                    } => {
                        position.is_finite()
                            && direction.is_normalized()
                            && color.is_finite()
                            && range > 0.0
                    }
                };
                assert!(finite, "{what}: {l:?}");
            }
            Some(scene)
        }
        Err(e) => {
            assert_one_line(what, &e);
            None
        }
    }
}

/// Every kept input of the `scene_file` target, through its code path.
/// Files named `ok-*` must load.
#[test]
fn fuzz_regressions_scene() {
    let files = regression_files("scene");
    assert!(!files.is_empty());
    let d = TempDir::new("regress-scene");
    write_scene_siblings(&d);
    for f in files {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let bytes = std::fs::read(&f).unwrap();
        let scene = check_scene_file_bytes(&name, &d, &bytes);
        if name.starts_with("ok-") {
            assert!(scene.is_some(), "{name} must load: {}", {
                let p = d.write("again.toml", &bytes);
                texmap::scene::scene_file::load(&p).unwrap_err()
            });
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Byte mutations of the kept valid scene files (`scene/ok-*`).
    #[test]
    fn mutated_scene_files_into_scene_file(
        base in 0..64usize,
        muts in prop::collection::vec(mutation(), 1..5),
    ) {
        let seeds: Vec<PathBuf> = regression_files("scene")
            .into_iter()
            .filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("ok-")))
            .collect();
        let seed = &seeds[base % seeds.len()];
        let b = apply(std::fs::read(seed).unwrap(), &muts);
        let d = TempDir::new("mut-scene");
        write_scene_siblings(&d);
        check_scene_file_bytes(&format!("{} with {muts:?}", seed.display()), &d, &b);
    }
}
