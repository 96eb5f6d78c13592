//! Tests of the glTF import, on hand-built documents and on real assets.

use super::*;
use crate::scene::{tangents, Light, Mesh};
use glam::Vec4;
use serde_json::{json, Value};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

fn temp_dir(tag: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = std::env::temp_dir().join(format!(
        "texmap-gltf-{}-{tag}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn b64(data: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in data.chunks(3) {
        let v = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(v >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

fn f32s(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn u16s(v: &[u16]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// Accumulates a binary buffer with one buffer view and accessor per array.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    fn view(&mut self, bytes: &[u8]) -> usize {
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        self.views
            .push(json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len()}));
        self.bin.extend_from_slice(bytes);
        self.views.len() - 1
    }

    fn add(&mut self, bytes: &[u8], component_type: u32, ty: &str, count: usize) -> usize {
        let view = self.view(bytes);
        self.accessors
            .push(json!({"bufferView": view, "componentType": component_type, "type": ty, "count": count}));
        self.accessors.len() - 1
    }

    /// POSITION needs min and max to pass validation.
    fn positions(&mut self, p: &[f32]) -> usize {
        let a = self.add(&f32s(p), 5126, "VEC3", p.len() / 3);
        let axis = |k: usize| p.iter().skip(k).step_by(3).copied();
        let fold = |k: usize, f: fn(f32, f32) -> f32, init: f32| axis(k).fold(init, f);
        let min: Vec<f32> = (0..3).map(|k| fold(k, f32::min, f32::INFINITY)).collect();
        let max: Vec<f32> = (0..3)
            .map(|k| fold(k, f32::max, f32::NEG_INFINITY))
            .collect();
        self.accessors[a]["min"] = json!(min);
        self.accessors[a]["max"] = json!(max);
        a
    }

    fn indices(&mut self, i: &[u16]) -> usize {
        self.add(&u16s(i), 5123, "SCALAR", i.len())
    }

    fn data_uri(&self) -> String {
        format!("data:application/octet-stream;base64,{}", b64(&self.bin))
    }

    /// A document drawing one mesh with one primitive, from node 0.
    fn document(&self, primitive: Value, buffer_uri: &str) -> Value {
        json!({
            "asset": {"version": "2.0"},
            "scene": 0,
            "scenes": [{"nodes": [0]}],
            "nodes": [{"mesh": 0}],
            "meshes": [{"primitives": [primitive]}],
            "buffers": [{"uri": buffer_uri, "byteLength": self.bin.len()}],
            "bufferViews": self.views,
            "accessors": self.accessors,
        })
    }
}

const TRI: [f32; 9] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];

/// A full triangle: positions, normals, UVs, indices.
fn triangle() -> (Builder, Value) {
    let mut b = Builder::default();
    let p = b.positions(&TRI);
    let n = b.add(&f32s(&[0.0, 0.0, 1.0].repeat(3)), 5126, "VEC3", 3);
    let t = b.add(&f32s(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0]), 5126, "VEC2", 3);
    let i = b.indices(&[0, 1, 2]);
    let prim = json!({"attributes": {"POSITION": p, "NORMAL": n, "TEXCOORD_0": t}, "indices": i});
    (b, prim)
}

fn write(dir: &Path, name: &str, doc: &Value) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_vec_pretty(doc).unwrap()).unwrap();
    path
}

fn load_doc(doc: &Value) -> Result<Scene> {
    let dir = temp_dir("doc");
    let r = load(&write(&dir, "scene.gltf", doc));
    let _ = std::fs::remove_dir_all(&dir);
    r
}

fn err_text(r: Result<Scene>) -> String {
    match r {
        Ok(_) => panic!("expected an error"),
        Err(e) => {
            let s = e.to_string();
            assert!(!s.contains('\n'), "error is not one line: {s}");
            s
        }
    }
}

fn assert_sane_tangents(mesh: &Mesh) {
    assert_eq!(mesh.tangents.len(), mesh.positions.len());
    for t in &mesh.tangents {
        assert!(t.iter().all(|v| v.is_finite()), "{t:?}");
        let l = Vec3::new(t[0], t[1], t[2]).length();
        assert!((l - 1.0).abs() < 1e-3, "{t:?}");
        assert!(t[3] == 1.0 || t[3] == -1.0, "{t:?}");
    }
}

fn glb(json: &Value, bin: &[u8]) -> Vec<u8> {
    let mut j = serde_json::to_vec(json).unwrap();
    j.resize(j.len().next_multiple_of(4), b' ');
    let mut b = bin.to_vec();
    b.resize(b.len().next_multiple_of(4), 0);
    let total = 12 + 8 + j.len() + 8 + b.len();
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(&0x4E4F534Au32.to_le_bytes());
    out.extend_from_slice(&j);
    out.extend_from_slice(&(b.len() as u32).to_le_bytes());
    out.extend_from_slice(&0x004E4942u32.to_le_bytes());
    out.extend_from_slice(&b);
    out
}

#[test]
fn minimal_embedded_triangle_loads() {
    let (b, prim) = triangle();
    let scene = load_doc(&b.document(prim, &b.data_uri())).unwrap();
    assert_eq!(scene.name, "scene");
    assert_eq!(scene.triangle_count(), 1);
    assert_eq!(scene.instances.len(), 1);
    assert_eq!(scene.materials.len(), 1, "the default material");
    assert_eq!(scene.ambient, Vec3::splat(0.05));
    assert!(scene.camera.is_none() && scene.lights.is_empty());
    let mesh = &scene.instances[0].mesh;
    mesh.validate().unwrap();
    assert_sane_tangents(mesh);
    // U runs along +X.
    assert!(mesh.tangents[0][0] > 0.999);
}

#[test]
fn external_bin_loads_and_missing_bin_errors() {
    let (b, prim) = triangle();
    let dir = temp_dir("bin");
    std::fs::write(dir.join("tri data.bin"), &b.bin).unwrap();
    let ok = load(&write(
        &dir,
        "ok.gltf",
        &b.document(prim.clone(), "tri%20data.bin"),
    ));
    assert_eq!(ok.unwrap().triangle_count(), 1);
    let missing = load(&write(
        &dir,
        "missing.gltf",
        &b.document(prim.clone(), "missing.bin"),
    ));
    assert!(err_text(missing).contains("missing.bin"));
    std::fs::write(dir.join("short.bin"), &b.bin[..10]).unwrap();
    let short = load(&write(&dir, "short.gltf", &b.document(prim, "short.bin")));
    err_text(short);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn out_of_range_index_errors() {
    let mut b = Builder::default();
    let p = b.positions(&TRI);
    let i = b.indices(&[0, 1, 5]);
    let prim = json!({"attributes": {"POSITION": p}, "indices": i});
    assert!(err_text(load_doc(&b.document(prim, &b.data_uri()))).contains("out of range"));
}

#[test]
fn unsupported_required_extension_is_named() {
    let (b, prim) = triangle();
    let mut doc = b.document(prim, &b.data_uri());
    doc["extensionsUsed"] = json!(["KHR_draco_mesh_compression"]);
    doc["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
    assert!(err_text(load_doc(&doc)).contains("KHR_draco_mesh_compression"));
    // The allowed ones load even though the gltf crate does not enable them.
    doc["extensionsUsed"] = json!(["KHR_texture_transform", "KHR_materials_emissive_strength"]);
    doc["extensionsRequired"] = json!(["KHR_texture_transform", "KHR_materials_emissive_strength"]);
    load_doc(&doc).unwrap();
}

#[test]
fn missing_normals_are_computed() {
    let mut b = Builder::default();
    let p = b.positions(&TRI);
    let prim = json!({"attributes": {"POSITION": p}});
    let scene = load_doc(&b.document(prim, &b.data_uri())).unwrap();
    let mesh = &scene.instances[0].mesh;
    assert_eq!(mesh.indices, vec![0, 1, 2], "indices generated");
    for n in &mesh.normals {
        assert!((Vec3::from(*n) - Vec3::Z).length() < 1e-5, "{n:?}");
    }
}

#[test]
fn missing_uvs_give_finite_tangents() {
    let mut b = Builder::default();
    let p = b.positions(&TRI);
    let i = b.indices(&[0, 1, 2]);
    let prim = json!({"attributes": {"POSITION": p}, "indices": i});
    let scene = load_doc(&b.document(prim, &b.data_uri())).unwrap();
    let mesh = &scene.instances[0].mesh;
    assert!(mesh.uvs.iter().flatten().all(|&v| v == 0.0));
    assert_sane_tangents(mesh);
    for (t, n) in mesh.tangents.iter().zip(&mesh.normals) {
        assert!(Vec3::new(t[0], t[1], t[2]).dot(Vec3::from(*n)).abs() < 1e-4);
    }
}

#[test]
fn supplied_tangents_are_kept_with_their_sign() {
    let (mut b, mut prim) = triangle();
    let t = b.add(&f32s(&[2.0, 0.0, 0.0, -1.0].repeat(3)), 5126, "VEC4", 3);
    prim["attributes"]["TANGENT"] = json!(t);
    let scene = load_doc(&b.document(prim, &b.data_uri())).unwrap();
    for t in &scene.instances[0].mesh.tangents {
        assert_eq!(*t, [1.0, 0.0, 0.0, -1.0]);
    }
}

#[test]
fn garbage_and_missing_files_error() {
    let dir = temp_dir("garbage");
    for (name, bytes) in [
        ("garbage.gltf", b"\x00\x01 this is not json".to_vec()),
        ("empty.gltf", Vec::new()),
        // The first 16 bytes of a whole document.
        (
            "truncated.gltf",
            b"{\"asset\": {\"version\": \"2.0\"}}"[..16].to_vec(),
        ),
        (
            "garbage.glb",
            b"glTF\x02\x00\x00\x00\xff\xff\xff\xff garbage".to_vec(),
        ),
        ("noasset.gltf", b"{}".to_vec()),
    ] {
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        err_text(load(&p));
    }
    assert!(matches!(
        load(&dir.join("nope.gltf")),
        Err(Error::Io { .. })
    ));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn glb_loads_and_truncations_never_panic() {
    let mut b = Builder::default();
    let p = b.positions(&TRI);
    let i = b.indices(&[0, 1, 2]);
    let prim = json!({"attributes": {"POSITION": p}, "indices": i});
    let mut doc = b.document(prim, "");
    doc["buffers"] = json!([{"byteLength": b.bin.len()}]);
    let bytes = glb(&doc, &b.bin);
    let dir = temp_dir("glb");
    let path = dir.join("tri.glb");
    std::fs::write(&path, &bytes).unwrap();
    assert_eq!(load(&path).unwrap().triangle_count(), 1);
    for cut in 0..bytes.len() {
        std::fs::write(&path, &bytes[..cut]).unwrap();
        let _ = load(&path);
    }
    // A GLB without its BIN chunk.
    std::fs::write(
        &path,
        glb(&doc, &[])[..].split_at(glb(&doc, &[]).len() - 8).0,
    )
    .unwrap();
    let _ = load(&path);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_accessors_error() {
    // Reads past its buffer view.
    let mut b = Builder::default();
    let p = b.positions(&TRI);
    b.accessors[p]["count"] = json!(4);
    let prim = json!({"attributes": {"POSITION": p}});
    assert!(err_text(load_doc(&b.document(prim, &b.data_uri()))).contains("accessor"));

    // Attribute counts disagree.
    let mut b = Builder::default();
    let p = b.positions(&TRI);
    let n = b.add(&f32s(&[0.0, 0.0, 1.0].repeat(2)), 5126, "VEC3", 2);
    let prim = json!({"attributes": {"POSITION": p, "NORMAL": n}});
    assert!(err_text(load_doc(&b.document(prim, &b.data_uri()))).contains("NORMAL"));

    // Non-finite positions.
    let mut b = Builder::default();
    let p = b.positions(&[0.0, 0.0, 0.0, f32::NAN, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let prim = json!({"attributes": {"POSITION": p}});
    assert!(err_text(load_doc(&b.document(prim, &b.data_uri()))).contains("non-finite"));

    // Wrong type for POSITION, a stride below the element size, count 0.
    let mut b = Builder::default();
    let p = b.add(&f32s(&TRI), 5126, "VEC2", 4);
    let prim = json!({"attributes": {"POSITION": p}});
    err_text(load_doc(&b.document(prim, &b.data_uri())));
    let mut b = Builder::default();
    let p = b.positions(&TRI);
    b.views[0]["byteStride"] = json!(4);
    let prim = json!({"attributes": {"POSITION": p}});
    err_text(load_doc(&b.document(prim, &b.data_uri())));
    let mut b = Builder::default();
    let p = b.positions(&TRI);
    b.accessors[p]["count"] = json!(0);
    let prim = json!({"attributes": {"POSITION": p}});
    err_text(load_doc(&b.document(prim, &b.data_uri())));

    // A buffer view past the end of its buffer; an accessor index that does not exist.
    let mut b = Builder::default();
    let p = b.positions(&TRI);
    b.views[0]["byteLength"] = json!(4000);
    let prim = json!({"attributes": {"POSITION": p}});
    err_text(load_doc(&b.document(prim, &b.data_uri())));
    let prim = json!({"attributes": {"POSITION": 7}});
    err_text(load_doc(&b.document(prim, &b.data_uri())));

    // Unsupported URI scheme.
    let (b, prim) = triangle();
    err_text(load_doc(&b.document(prim, "https://example.com/x.bin")));
}

#[test]
fn sparse_accessor_overrides_values() {
    let mut b = Builder::default();
    let p = b.positions(&TRI);
    let iv = b.view(&[2u8, 0, 0, 0]);
    let vv = b.view(&f32s(&[0.0, 2.0, 0.0]));
    b.accessors[p]["sparse"] = json!({
        "count": 1,
        "indices": {"bufferView": iv, "componentType": 5121},
        "values": {"bufferView": vv},
    });
    let prim = json!({"attributes": {"POSITION": p}});
    let scene = load_doc(&b.document(prim.clone(), &b.data_uri())).unwrap();
    assert_eq!(scene.instances[0].mesh.positions[2], [0.0, 2.0, 0.0]);
    // A sparse index past the accessor's count.
    let mut bad = b;
    bad.bin[bad.views[iv]["byteOffset"].as_u64().unwrap() as usize] = 9;
    err_text(load_doc(&bad.document(prim, &bad.data_uri())));
}

#[test]
fn non_triangle_primitives_are_skipped() {
    let (b, mut prim) = triangle();
    prim["mode"] = json!(1);
    let scene = load_doc(&b.document(prim, &b.data_uri())).unwrap();
    assert!(scene.instances.is_empty());
}

#[test]
fn orthographic_cameras_keep_their_half_height() {
    let (b, prim) = triangle();
    let mut doc = b.document(prim, &b.data_uri());
    doc["scenes"] = json!([{"nodes": [0, 1]}]);
    doc["nodes"] = json!([{"mesh": 0}, {"camera": 0, "translation": [0.0, 0.0, 4.0]}]);
    let ortho = |ymag: f64| {
        json!([{"type": "orthographic",
            "orthographic": {"xmag": 9.0, "ymag": ymag, "znear": 0.5, "zfar": 20.0}}])
    };
    doc["cameras"] = ortho(2.0);
    let cam = load_doc(&doc).unwrap().camera.unwrap();
    assert_eq!(
        (cam.orthographic, cam.near, cam.far),
        (Some(2.0), 0.5, 20.0)
    );
    // The image's aspect, not xmag, sets the width.
    let corner = cam.view_to_clip(2.0) * glam::Vec4::new(4.0, 2.0, -1.0, 1.0);
    assert!((corner.truncate() / corner.w - Vec3::new(1.0, 1.0, 0.5 / 19.5)).length() < 1e-5);
    // A zero ymag is no camera at all.
    doc["cameras"] = ortho(0.0);
    assert!(load_doc(&doc).unwrap().camera.is_none());
}

#[test]
fn hierarchy_camera_and_lights() {
    let (b, prim) = triangle();
    let mut doc = b.document(prim, &b.data_uri());
    doc["extensionsUsed"] = json!(["KHR_lights_punctual"]);
    doc["extensions"] = json!({"KHR_lights_punctual": {"lights": [
        {"type": "directional", "color": [1.0, 0.5, 0.25], "intensity": 2.0},
        {"type": "point", "intensity": 1000.0},
        {"type": "spot", "intensity": 1.0, "range": 7.0, "spot": {}},
    ]}});
    // Rotation of 90 degrees about +X: -Z maps to +Y... use -90: -Z -> -Y.
    let s = std::f32::consts::FRAC_1_SQRT_2;
    doc["scenes"] = json!([{"nodes": [0, 2, 3]}]);
    doc["nodes"] = json!([
        {"translation": [0.0, 0.0, 5.0], "children": [1], "extensions": {"KHR_lights_punctual": {"light": 1}}},
        {"mesh": 0, "translation": [1.0, 0.0, 0.0], "extensions": {"KHR_lights_punctual": {"light": 2}}},
        {"camera": 0, "translation": [0.0, 1.0, 10.0]},
        {"rotation": [-s, 0.0, 0.0, s], "extensions": {"KHR_lights_punctual": {"light": 0}}},
    ]);
    doc["cameras"] = json!([{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}]);
    let scene = load_doc(&doc).unwrap();

    assert_eq!(scene.instances.len(), 1);
    let t = scene.instances[0]
        .model_to_world
        .transform_point3(Vec3::ZERO);
    assert!((t - Vec3::new(1.0, 0.0, 5.0)).length() < 1e-5, "{t}");

    let cam = scene.camera.unwrap();
    assert!((cam.eye - Vec3::new(0.0, 1.0, 10.0)).length() < 1e-5);
    assert!((cam.forward() - Vec3::NEG_Z).length() < 1e-5);
    assert!((cam.up - Vec3::Y).length() < 1e-5);
    assert_eq!((cam.fov_y, cam.near, cam.far), (0.8, 0.1, DEFAULT_FAR));

    assert_eq!(scene.lights.len(), 3);
    match scene.lights[0] {
        Light::Point {
            position,
            color,
            range,
            ..
        } => {
            assert!((position - Vec3::new(0.0, 0.0, 5.0)).length() < 1e-5);
            assert!((color - Vec3::splat(1000.0 / LUMENS_PER_WATT)).length() < 1e-4);
            assert_eq!(range, DEFAULT_LIGHT_RANGE);
        }
        other => panic!("{other:?}"),
    }
    match scene.lights[1] {
        Light::Spot {
            position,
            direction,
            range,
            inner_angle,
            outer_angle,
            ..
        } => {
            assert!((position - Vec3::new(1.0, 0.0, 5.0)).length() < 1e-5);
            assert!((direction - Vec3::NEG_Z).length() < 1e-5);
            assert_eq!(range, 7.0);
            assert_eq!(
                (inner_angle, outer_angle),
                (0.0, std::f32::consts::FRAC_PI_4)
            );
        }
        other => panic!("{other:?}"),
    }
    match scene.lights[2] {
        Light::Directional {
            direction, color, ..
        } => {
            assert!((direction - Vec3::NEG_Y).length() < 1e-5, "{direction}");
            assert!((color - Vec3::new(2.0, 1.0, 0.5)).length() < 1e-5);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn no_scene_uses_root_nodes_and_cycles_do_not_hang() {
    let (b, prim) = triangle();
    let mut doc = b.document(prim, &b.data_uri());
    doc.as_object_mut().unwrap().remove("scene");
    doc.as_object_mut().unwrap().remove("scenes");
    doc["nodes"] = json!([{"mesh": 0, "children": [1]}, {"mesh": 0}, {"mesh": 0}]);
    assert_eq!(load_doc(&doc).unwrap().instances.len(), 3);
    doc["nodes"] = json!([{"mesh": 0, "children": [1]}, {"mesh": 0, "children": [0]}]);
    let _ = load_doc(&doc);
}

fn png_bytes(w: u32, h: u32) -> Vec<u8> {
    let img = image::RgbaImage::from_fn(w, h, |x, y| {
        image::Rgba([
            (x as u8).wrapping_mul(100),
            (y as u8).wrapping_mul(100),
            7,
            255,
        ])
    });
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

#[test]
fn materials_and_shared_textures() {
    let (mut b, prim) = triangle();
    let i = b.indices(&[0, 1, 2]);
    let mut prim2 = prim.clone();
    prim2["indices"] = json!(i);
    let mut prim = prim;
    prim["material"] = json!(0);
    prim2["material"] = json!(1);
    let png = format!("data:image/png;base64,{}", b64(&png_bytes(2, 2)));
    let mut doc = b.document(prim, &b.data_uri());
    doc["meshes"][0]["primitives"] = json!([doc["meshes"][0]["primitives"][0], prim2]);
    doc["images"] = json!([{"uri": png}]);
    doc["textures"] = json!([{"source": 0}]);
    doc["materials"] = json!([
        {"name": "a", "doubleSided": true,
         "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 1.0, 1.0], "baseColorTexture": {"index": 0},
                                  "roughnessFactor": 0.5, "metallicFactor": 0.0},
         "normalTexture": {"index": 0, "scale": 0.5}},
        {"name": "b", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}},
    ]);
    let scene = load_doc(&doc).unwrap();
    assert_eq!(scene.materials.len(), 2);
    let (a, bm) = (&scene.materials[0], &scene.materials[1]);
    assert_eq!(a.name, "a");
    assert!(a.double_sided && !bm.double_sided);
    assert_eq!(a.base_color, Vec4::new(0.5, 0.25, 1.0, 1.0));
    assert_eq!(a.normal_scale, 0.5);
    assert_eq!(a.shininess, 30.0);
    assert!((a.specular - 0.04).abs() < 1e-6);
    // glTF defaults: roughness 1, metallic 1.
    assert_eq!((bm.shininess, bm.specular), (2.0, 1.0));
    let ta = a.base_color_texture.as_ref().unwrap();
    assert_eq!(ta.dimensions(), (2, 2));
    assert_eq!(ta.get_pixel(1, 0).0, [100, 0, 7, 255]);
    assert!(Arc::ptr_eq(ta, a.normal_texture.as_ref().unwrap()));
    assert!(Arc::ptr_eq(ta, bm.base_color_texture.as_ref().unwrap()));
    assert_eq!(scene.instances[0].material, 0);
    assert_eq!(scene.instances[1].material, 1);

    // A corrupt image, and a missing image file, are errors.
    doc["images"] = json!([{"uri": format!("data:image/png;base64,{}", b64(b"not a png at all"))}]);
    assert!(matches!(load_doc(&doc), Err(Error::Image { .. })));
    doc["images"] = json!([{"uri": "nowhere.png"}]);
    assert!(err_text(load_doc(&doc)).contains("nowhere.png"));
}

#[test]
fn oversized_textures_are_downscaled() {
    let (b, mut prim) = triangle();
    prim["material"] = json!(0);
    let mut doc = b.document(prim, &b.data_uri());
    let png = png_bytes(MAX_TEXTURE_SIZE + 2, 2);
    doc["images"] = json!([{"uri": format!("data:image/png;base64,{}", b64(&png))}]);
    doc["textures"] = json!([{"source": 0}]);
    doc["materials"] = json!([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]);
    let scene = load_doc(&doc).unwrap();
    let (w, h) = scene.materials[0]
        .base_color_texture
        .as_ref()
        .unwrap()
        .dimensions();
    assert!(w <= MAX_TEXTURE_SIZE && h >= 1, "{w}x{h}");
}

#[test]
fn pbr_mapping_and_light_scale() {
    assert_eq!(blinn_phong_from_pbr(0.0, 0.0), (512.0, 0.04));
    assert_eq!(blinn_phong_from_pbr(1.0, 1.0), (2.0, 1.0));
    assert_eq!(light_scale(3.0), 3.0);
    assert_eq!(light_scale(683.0), 1.0);
}

// -----------------------------------------------------------------------
// Real assets, from TEXMAP_ASSETS.

fn assets() -> Option<PathBuf> {
    let test = std::thread::current();
    crate::assets::dir(test.name().unwrap_or("asset test"))
}

/// Loads an asset and checks what every real model must satisfy.
fn load_asset(root: &Path, rel: &str) -> Scene {
    let path = root.join(rel);
    let scene = load(&path).unwrap_or_else(|e| panic!("{e}"));
    let tris = scene.triangle_count();
    assert!(tris > 1000, "{rel}: only {tris} triangles");
    for inst in &scene.instances {
        inst.mesh.validate().unwrap();
        assert_sane_tangents(&inst.mesh);
    }
    println!(
        "{rel}: {tris} triangles, {} instances, {} materials",
        scene.instances.len(),
        scene.materials.len()
    );
    scene
}

fn has_negative_w(scene: &Scene) -> bool {
    scene
        .instances
        .iter()
        .any(|i| i.mesh.tangents.iter().any(|t| t[3] < 0.0))
}

#[test]
fn assets_normal_tangent_test() {
    let Some(root) = assets() else { return };
    let s = load_asset(
        &root,
        "khronos/NormalTangentTest/glTF/NormalTangentTest.gltf",
    );
    // No tangents supplied: they are generated, and (the model's UV
    // layout being unmirrored, v down as glTF has it) right-handed in the
    // glTF sense, as the tangents Khronos supplies for the same layout in
    // NormalTangentMirrorTest are.
    let (plus, minus) =
        s.instances
            .iter()
            .flat_map(|i| &i.mesh.tangents)
            .fold(
                (0, 0),
                |(p, m), t| if t[3] > 0.0 { (p + 1, m) } else { (p, m + 1) },
            );
    println!("generated: {plus} vertices w = +1, {minus} w = -1");
    assert!(plus > 99 * minus, "{plus} w = +1, {minus} w = -1");
    let m = &s.materials[s.instances[0].material];
    assert!(m.base_color_texture.is_some() && m.normal_texture.is_some());
}

#[test]
fn assets_normal_tangent_mirror_test() {
    let Some(root) = assets() else { return };
    let s = load_asset(
        &root,
        "khronos/NormalTangentMirrorTest/glTF/NormalTangentMirrorTest.gltf",
    );
    assert!(has_negative_w(&s), "supplied w = -1 tangents are kept");
    assert!(s
        .instances
        .iter()
        .any(|i| i.mesh.tangents.iter().any(|t| t[3] > 0.0)));
    // Our MikkTSpace tangents agree with the ones Khronos supplies, sign
    // included, corner by corner (generation may split vertices).
    for inst in &s.instances {
        let m = &inst.mesh;
        let mut g = (**m).clone();
        g.tangents.clear();
        tangents::generate(&mut g);
        let corners = m.indices.len();
        let (mut same_w, mut same_dir) = (0, 0);
        for (&a, &b) in m.indices.iter().zip(&g.indices) {
            let (a, b) = (m.tangents[a as usize], g.tangents[b as usize]);
            same_w += (a[3] == b[3]) as usize;
            let cos = Vec3::new(a[0], a[1], a[2]).dot(Vec3::new(b[0], b[1], b[2]));
            same_dir += (cos > 0.9) as usize;
        }
        println!("generated vs supplied: {same_w}/{corners} corners same w, {same_dir}/{corners} same direction");
        assert!(
            same_w * 100 >= corners * 99,
            "{same_w}/{corners} agree on w"
        );
        assert!(
            same_dir * 100 >= corners * 99,
            "{same_dir}/{corners} agree on direction"
        );
    }
}

#[test]
fn assets_glb() {
    let Some(root) = assets() else { return };
    let glb = load_asset(&root, "khronos/glb/NormalTangentTest.glb");
    let gltf = load(&root.join("khronos/NormalTangentTest/glTF/NormalTangentTest.gltf")).unwrap();
    assert_eq!(glb.triangle_count(), gltf.triangle_count());
    assert!(glb.materials.iter().any(|m| m.normal_texture.is_some()));
}

#[test]
fn assets_truck_town() {
    let Some(root) = assets() else { return };
    let s = load_asset(&root, "godot-truck-town/model/town_model_jpg.gltf");
    assert!(s.materials.iter().any(|m| m.base_color_texture.is_some()));
    let b = s.bounds();
    assert!(
        b.extent().max_element() > 100.0,
        "a town-sized scene: {:?}",
        b
    );
}
