//! The view a scene opens with: a glTF's own camera, perspective or
//! orthographic, and a framing view of the content for scenes without one.
//! Each must show the scene, not a blank image or a line across it.

mod common;

use glam::Vec3;
use std::path::{Path, PathBuf};
use texmap::render::{GpuScene, RenderSettings, Renderer};
use texmap::scene::{BuiltinParams, BuiltinScene, Camera, Light, Scene};
use texmap::surface::SurfaceTechnique;

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;
const ASPECT: f32 = WIDTH as f32 / HEIGHT as f32;
/// The least share of the image the opening view must cover.
const MIN_COVERAGE: f64 = 0.2;

/// Which pixels the scene covers, drawn from `camera`.
fn covered(scene: &Scene, camera: Camera) -> Option<Vec<bool>> {
    let (ctx, _guard) = common::gpu()?;
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, scene).unwrap();
    let mut s = RenderSettings::new(WIDTH, HEIGHT, SurfaceTechnique::FLAT, camera);
    s.lights = vec![Light::default_sun()];
    s.aux = true;
    let aux = renderer.render(ctx, &gpu, &s).unwrap().aux.unwrap();
    Some((0..aux.normals.len()).map(|i| aux.covered(i)).collect())
}

fn coverage(mask: &[bool]) -> f64 {
    mask.iter().filter(|&&c| c).count() as f64 / mask.len() as f64
}

/// Rows with any covered pixel: a line across the image has one or two.
fn covered_rows(mask: &[bool]) -> usize {
    mask.chunks(WIDTH as usize)
        .filter(|row| row.iter().any(|&c| c))
        .count()
}

fn assert_shows(name: &str, mask: &[bool]) {
    let (share, rows) = (coverage(mask), covered_rows(mask));
    println!("{name}: {:.1}% covered, {rows} rows", share * 100.0);
    assert!(
        share >= MIN_COVERAGE,
        "{name}: {:.1}% covered",
        share * 100.0
    );
    assert!(rows >= HEIGHT as usize / 4, "{name}: {rows} rows");
}

#[test]
fn built_in_scenes_framed_without_their_cameras_show_their_content() {
    for kind in BuiltinScene::ALL {
        let mut scene = kind.build(&BuiltinParams {
            texture_size: 64,
            ..BuiltinParams::default()
        });
        scene.camera = None;
        let Some(mask) = covered(&scene, scene.opening_camera(ASPECT)) else {
            return;
        };
        assert_shows(kind.name(), &mask);
    }
}

#[test]
fn shared_gltf_scenes_open_on_their_content() {
    let Some(assets) = common::assets() else {
        return;
    };
    for file in [
        "godot-truck-town/model/town_model_jpg.gltf",
        "bevy/models/terrain/terrain.glb",
    ] {
        let scene = texmap::scene::gltf_import::load(&assets.join(file)).unwrap();
        assert!(scene.camera.is_none(), "{file} has a camera of its own");
        let camera = scene.opening_camera(ASPECT);
        let Some(mask) = covered(&scene, camera) else {
            return;
        };
        assert_shows(file, &mask);
        // What remains without meshes ten times wider than the content (the
        // town's 2 km ground plane) must show too.
        let limit = 10.0 * scene.content_bounds().extent().length();
        let content = Scene {
            instances: (scene.instances.iter().zip(scene.instance_bounds()))
                .filter(|(_, b)| b.extent().length() <= limit)
                .map(|(inst, _)| inst.clone())
                .collect(),
            ..scene.clone()
        };
        assert_shows(
            &format!("{file} without outliers"),
            &covered(&content, camera).unwrap(),
        );
    }
}

#[test]
fn a_gltf_with_a_camera_opens_with_it() {
    let dir = temp_dir("perspective");
    // Seen from x = 1.2 looking down −Z, the cube stands left of centre; a
    // framing view would centre it.
    let camera = serde_json::json!({"type": "perspective",
        "perspective": {"yfov": 0.7, "znear": 0.1, "zfar": 50.0, "aspectRatio": 1.0}});
    let path = write_cube(&dir, camera, [1.2, 0.0, 4.0]);
    let scene = texmap::scene::gltf_import::load(&path).unwrap();
    let camera = scene.opening_camera(ASPECT);
    assert_eq!(camera.orthographic, None);
    assert!((camera.eye - Vec3::new(1.2, 0.0, 4.0)).length() < 1e-5);
    let Some(mask) = covered(&scene, camera) else {
        return;
    };
    assert_shows("perspective glTF camera", &mask);
    let half = (WIDTH / 2) as usize;
    let left = mask
        .iter()
        .enumerate()
        .filter(|(i, &c)| c && i % WIDTH as usize <= half);
    assert!(left.count() as f64 > 0.9 * mask.iter().filter(|&&c| c).count() as f64);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_gltf_orthographic_camera_keeps_its_size() {
    let dir = temp_dir("orthographic");
    let camera = serde_json::json!({"type": "orthographic",
        "orthographic": {"xmag": 1.5, "ymag": 1.5, "znear": 0.1, "zfar": 50.0}});
    let path = write_cube(&dir, camera, [0.0, 0.0, 5.0]);
    let scene = texmap::scene::gltf_import::load(&path).unwrap();
    let camera = scene.opening_camera(ASPECT);
    assert_eq!(camera.orthographic, Some(1.5));
    let Some(mask) = covered(&scene, camera) else {
        return;
    };
    assert_shows("orthographic glTF camera", &mask);
    // Face on, the 2-unit cube covers 2/3 of the height and 2/(3·aspect) of
    // the width, whatever the distance; xmag is the image's business.
    let expected = (2.0 / 3.0) * (2.0 / (3.0 * f64::from(ASPECT)));
    let got = coverage(&mask);
    assert!((got - expected).abs() < 0.01, "{got} against {expected}");
    let _ = std::fs::remove_dir_all(&dir);
}

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("texmap-views-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes a 2-unit cube at the origin and `camera` at `eye` (looking down
/// −Z) as `cube.gltf` with its buffer beside it.
fn write_cube(dir: &Path, camera: serde_json::Value, eye: [f32; 3]) -> PathBuf {
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut indices: Vec<u16> = Vec::new();
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let mut n = [0.0; 3];
            n[axis] = sign;
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let base = positions.len() as u16;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let mut p = n;
                p[u] = a;
                p[v] = b;
                positions.push(p);
                normals.push(n);
            }
            let quad = if sign > 0.0 {
                [0, 1, 2, 0, 2, 3]
            } else {
                [0, 2, 1, 0, 3, 2]
            };
            indices.extend(quad.iter().map(|k| base + k));
        }
    }
    let mut bin: Vec<u8> = Vec::new();
    for p in positions.iter().chain(&normals) {
        bin.extend(p.iter().flat_map(|c| c.to_le_bytes()));
    }
    let index_offset = bin.len();
    bin.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    std::fs::write(dir.join("cube.bin"), &bin).unwrap();
    let n = positions.len();
    let doc = serde_json::json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"mesh": 0}, {"camera": 0, "translation": eye}],
        "cameras": [camera],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
        "buffers": [{"uri": "cube.bin", "byteLength": bin.len()}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": n * 12},
            {"buffer": 0, "byteOffset": n * 12, "byteLength": n * 12},
            {"buffer": 0, "byteOffset": index_offset, "byteLength": indices.len() * 2},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3",
             "min": [-1.0, -1.0, -1.0], "max": [1.0, 1.0, 1.0]},
            {"bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5123, "count": indices.len(), "type": "SCALAR"},
        ],
    });
    let path = dir.join("cube.gltf");
    std::fs::write(&path, serde_json::to_vec_pretty(&doc).unwrap()).unwrap();
    path
}
