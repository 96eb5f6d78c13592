//! Scene files: the documented shape loads, every bad field gives one line
//! naming the file, the field and the reason.

use glam::{Vec3, Vec4};
use std::path::Path;
use std::sync::Arc;
use texmap::scene::scene_file::{load, DEFAULT_RANGE, DEFAULT_SUN};
use texmap::scene::*;
use texmap::Result;

mod common;
use common::TempDir;

/// The shape of the module documentation, with procedural textures.
const PROCEDURAL: &str = r#"
[camera]
eye = [1.5, 1.5, 1.5]
target = [0.0, 0.0, 0.0]
fov_y_deg = 45.0

[[light]]
kind = "point"
position = [2.0, 1.0, -1.1]
shadows = true

[[material]]
name = "bricks"
procedural = "bricks"
texture_size = 64
height_scale = 0.09
roughness = 0.4

[[material]]
name = "ground"
color = [0.0, 0.08, 0.0]

[[object]]
mesh = "cube"
size = [1.0, 1.0, 1.0]
translation = [0.0, 0.0, 0.0]
rotation_deg = [0.0, 30.0, 0.0]
material = "bricks"

[[object]]
mesh = "plane"
size = [4.0, 3.0]
translation = [0.0, -0.5, 0.0]
material = "ground"

[[object]]
mesh = "sphere"
size = [0.25]
translation = [1.0, 0, 0]
"#;

fn load_text(text: &str) -> Result<Scene> {
    let d = TempDir::new("text");
    load(&d.write("scene.toml", text))
}

/// The error of loading `text` as `scene.toml`: one line, naming the file.
fn error(text: &str) -> String {
    match load_text(text) {
        Ok(_) => panic!("loaded:\n{text}"),
        Err(e) => {
            let s = e.to_string();
            assert!(
                !s.contains('\n') && !s.contains('\r'),
                "not one line: {s:?}"
            );
            assert!(s.contains("scene.toml: "), "{s}");
            s
        }
    }
}

/// Each triangle's tangent follows dP/du and its bitangent -dP/dv (the
/// frame of `procedural`'s meshes and MikkTSpace).
fn check_frames(m: &Mesh) {
    m.validate().unwrap();
    assert_eq!(m.tangents.len(), m.positions.len());
    let mut checked = 0;
    for tri in m.indices.chunks_exact(3) {
        let p: Vec<Vec3> = tri
            .iter()
            .map(|&i| Vec3::from(m.positions[i as usize]))
            .collect();
        let uv: Vec<glam::Vec2> = tri
            .iter()
            .map(|&i| glam::Vec2::from(m.uvs[i as usize]))
            .collect();
        let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
        let (d1, d2) = (uv[1] - uv[0], uv[2] - uv[0]);
        let det = d1.perp_dot(d2);
        if e1.cross(e2).length() < 1e-9 || det.abs() < 1e-12 {
            continue;
        }
        let dpdu = (e1 * d2.y - e2 * d1.y) / det;
        let dpdv = (e2 * d1.x - e1 * d2.x) / det;
        for &i in tri {
            let n = Vec3::from(m.normals[i as usize]);
            let t = m.tangents[i as usize];
            let t3 = Vec3::new(t[0], t[1], t[2]);
            assert!((t3.length() - 1.0).abs() < 1e-3);
            assert!(n.dot(e1.cross(e2)) > 0.0, "winding against the normal");
            assert!(t3.dot(dpdu) > 0.0, "tangent against dP/du");
            assert!(n.cross(t3).dot(dpdv) * t[3] < 0.0, "handedness");
        }
        checked += 1;
    }
    assert!(checked > 0);
}

#[test]
fn the_documented_shape_loads_with_procedural_textures() {
    let s = load_text(PROCEDURAL).unwrap();
    assert_eq!(s.name, "scene");
    let cam = s.camera.unwrap();
    assert_eq!(cam.eye, Vec3::splat(1.5));
    assert!((cam.fov_y - 45f32.to_radians()).abs() < 1e-6);
    assert!(cam.near > 0.0 && cam.far > cam.near);
    assert!(s.shadow_light);
    match s.lights[..] {
        [Light::Point {
            position,
            range,
            color,
            ..
        }] => {
            assert_eq!(position, Vec3::new(2.0, 1.0, -1.1));
            assert_eq!(range, DEFAULT_RANGE);
            // The default sun's irradiance at the centre of the bounds.
            let d2 = (position - s.bounds().center()).length_squared();
            assert!((color.x - 2.5 * d2).abs() < 1e-3 * color.x, "{color}");
        }
        ref other => panic!("{other:?}"),
    }
    // bricks, ground, and the default material of the sphere.
    assert_eq!(s.materials.len(), 3);
    let bricks = &s.materials[0];
    let (shininess, specular) =
        texmap::scene::gltf_import::blinn_phong_from_pbr(std::hint::black_box(0.4), 0.0);
    assert_eq!((bricks.shininess, bricks.specular), (shininess, specular));
    assert_eq!(bricks.height_scale, 0.09);
    let (h, c) = procedural::brick_wall(64);
    assert_eq!(bricks.height_map.as_deref(), Some(&h));
    assert_eq!(bricks.base_color_texture.as_deref(), Some(&c));
    assert_eq!(
        bricks.normal_texture.as_deref(),
        s.bake_normal_map(0).as_ref()
    );
    let ground = &s.materials[1];
    assert_eq!(ground.base_color, Vec4::new(0.0, 0.08, 0.0, 1.0));
    assert!(ground.base_color_texture.is_none() && ground.normal_texture.is_none());
    assert_eq!(s.materials[2].name, "default");

    assert_eq!(s.instances.len(), 3);
    assert_eq!(
        s.instances.iter().map(|i| i.material).collect::<Vec<_>>(),
        [0, 1, 2]
    );
    for inst in &s.instances {
        check_frames(&inst.mesh);
    }
    // The cube turned 30° about +Y at the origin.
    let cube = &s.instances[0];
    let x = cube.model_to_world.transform_vector3(Vec3::X);
    assert!(
        (x - Vec3::new(30f32.to_radians().cos(), 0.0, -30f32.to_radians().sin())).length() < 1e-5
    );
    assert_eq!(s.world_per_uv(0), Some(1.0));
    // The plane faces +Y, 4 m along x and 3 m along z.
    let plane = &s.instances[1];
    let mut b = texmap::scene::Aabb::EMPTY;
    for p in &plane.mesh.positions {
        b.grow(plane.model_to_world.transform_point3(Vec3::from(*p)));
    }
    assert!(
        (b.extent() - Vec3::new(4.0, 0.0, 3.0)).length() < 1e-5,
        "{:?}",
        b
    );
    assert!(plane.mesh.normals.iter().all(|n| *n == [0.0, 1.0, 0.0]));
    let sphere = &s.instances[2];
    let r = sphere
        .mesh
        .positions
        .iter()
        .map(|p| Vec3::from(*p).length())
        .fold(0.0, f32::max);
    assert!((r - 0.25).abs() < 1e-5);
}

/// A flat 2 m plane of bricks turned to face +Z bakes the normal map of
/// the built-in wall: the same height field, scale and UV span.
#[test]
fn baked_normal_maps_match_the_built_in_wall() {
    let s = load_text(
        r#"
[[material]]
name = "b"
procedural = "bricks"
texture_size = 64
height_scale = 0.06
[[object]]
mesh = "plane"
size = [2, 2]
rotation_deg = [90, 0, 0]
material = "b"
"#,
    )
    .unwrap();
    let wall = texmap::scene::BuiltinScene::Wall.build(&texmap::scene::BuiltinParams {
        texture_size: 64,
        ..Default::default()
    });
    assert!((s.world_per_uv(0).unwrap() - 2.0).abs() < 1e-5);
    assert_eq!(
        s.materials[0].normal_texture,
        wall.materials[0].normal_texture
    );
    assert_eq!(s.materials[0].height_map, wall.materials[0].height_map);
    // Facing +Z after the turn, as the wall's quad.
    let n = s.instances[0]
        .model_to_world
        .transform_vector3(Vec3::from(s.instances[0].mesh.normals[0]));
    assert!((n - Vec3::Z).length() < 1e-5, "{n}");
}

fn write_png(d: &TempDir, name: &str, w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4]) {
    let img = RgbaImage::from_fn(w, h, |x, y| image::Rgba(f(x, y)));
    texmap::image_io::save_png_atomic(&d.0.join(name), &img).unwrap();
}

/// The documented shape with its three image files, written as small
/// PNGs beside the scene file (one in a subfolder).
#[test]
fn the_documented_shape_loads_with_image_files() {
    let d = TempDir::new("files");
    std::fs::create_dir(d.0.join("tex")).unwrap();
    write_png(&d, "bricks_color.png", 8, 4, |x, _| {
        [200, x as u8 * 10, 30, 255]
    });
    write_png(&d, "tex/bricks_normal.png", 8, 4, |_, _| {
        [128, 128, 255, 255]
    });
    write_png(&d, "bricks_depth.png", 8, 4, |x, _| {
        let v = (x * 255 / 7) as u8;
        [v, v, v, 255]
    });
    let text = r#"
[[light]]
kind = "point"
position = [2.0, 1.0, -1.1]
shadows = true

[[material]]
name = "bricks"
base_color = "bricks_color.png"
normal_map = "tex/bricks_normal.png"
height_map = "bricks_depth.png"
height_convention = "depth"
height_scale = 0.09
roughness = 0.4

[[material]]
name = "baked"
base_color = "bricks_color.png"
height_map = "bricks_depth.png"

[[object]]
mesh = "cube"
material = "bricks"
[[object]]
mesh = "cube"
translation = [2, 0, 0]
material = "baked"
"#;
    let s = load(&d.write("scene.toml", text)).unwrap();
    let (a, b) = (&s.materials[0], &s.materials[1]);
    let color = a.base_color_texture.as_ref().unwrap();
    assert_eq!(color.get_pixel(3, 0).0, [200, 30, 30, 255]);
    // The same file is decoded once.
    assert!(Arc::ptr_eq(color, b.base_color_texture.as_ref().unwrap()));
    assert_eq!(
        a.normal_texture.as_ref().unwrap().get_pixel(0, 0).0,
        [128, 128, 255, 255]
    );
    // A depth map is stored as heights: white (x = 7) is deep.
    let h = a.height_map.as_ref().unwrap();
    assert_eq!(a.height_convention, HeightConvention::Height);
    assert!(
        h.values[0] > 0.99 && h.values[7] < 0.01,
        "{:?}",
        &h.values[..8]
    );
    assert_eq!(b.height_map.as_ref().unwrap().values[7], 1.0);
    // No normal map given: one baked from the height map.
    assert_eq!(b.normal_texture.as_deref(), s.bake_normal_map(1).as_ref());
    assert_eq!(s.camera, None);
}

#[test]
fn lights_of_every_kind_and_shadow_order() {
    let s = load_text(
        r#"
[[light]]
kind = "directional"
direction = [0, -2, 0]
color = [1, 0.5, 0.25]
intensity = 2
shadows = false
[[light]]
kind = "spot"
position = [0, 5, 0]
target = [0, 0, 0]
cone_deg = 30
inner_cone_deg = 10
range = 20
intensity = 50
[[light]]
kind = "point"
position = [1, 1, 1]
[[object]]
mesh = "cube"
"#,
    )
    .unwrap();
    assert!(s.shadow_light);
    // The first light that casts shadows (the spot) comes first.
    match s.lights[..] {
        [Light::Spot {
            position,
            direction,
            color,
            range,
            inner_angle,
            outer_angle,
            ..
        }, Light::Directional {
            direction: d,
            color: c,
            ..
        }, Light::Point { .. }] => {
            assert_eq!(
                (position, direction, range),
                (Vec3::Y * 5.0, Vec3::NEG_Y, 20.0)
            );
            assert_eq!(color, Vec3::splat(50.0));
            assert!((inner_angle - 10f32.to_radians()).abs() < 1e-6);
            assert!((outer_angle - 30f32.to_radians()).abs() < 1e-6);
            assert_eq!((d, c), (Vec3::NEG_Y, Vec3::new(2.0, 1.0, 0.5)));
        }
        ref other => panic!("{other:?}"),
    }
    let s = load_text(
        "[[light]]\nkind = \"directional\"\ndirection = [1, -1, 0]\nshadows = false\n[[object]]\nmesh = \"cube\"\n",
    )
    .unwrap();
    assert!(!s.shadow_light);
    match s.lights[..] {
        [Light::Directional { color, .. }] => assert_eq!(color, Vec3::splat(DEFAULT_SUN)),
        ref other => panic!("{other:?}"),
    }
    // No lights: the renderer's default sun, which casts shadows.
    assert!(
        load_text("[[object]]\nmesh = \"cube\"\n")
            .unwrap()
            .shadow_light
    );
}

/// Light sizes for the area-light reference and soft shadows: `size_deg`
/// for suns, `radius` for point and spot lights, each refused on the other
/// kind and out of range; both 0 when absent.
#[test]
fn lights_take_their_sizes() {
    let s = load_text(
        "[[light]]\nkind = \"directional\"\ndirection = [0, -1, 0]\nsize_deg = 1.5\n\
         [[light]]\nkind = \"point\"\nposition = [0, 2, 0]\nradius = 0.25\n\
         [[light]]\nkind = \"spot\"\nposition = [0, 2, 0]\ntarget = [0, 0, 0]\ncone_deg = 30\n\
         [[object]]\nmesh = \"cube\"\n",
    )
    .unwrap();
    let sizes: Vec<f32> = s.lights.iter().map(Light::size).collect();
    assert!((sizes[0] - 1.5f32.to_radians()).abs() < 1e-7, "{sizes:?}");
    assert_eq!(sizes[1..], [0.25, 0.0]);
    let light = |extra: &str| format!("[[light]]\n{extra}\n[[object]]\nmesh = \"cube\"\n");
    for (bad, needle) in [
        (
            "kind = \"directional\"\ndirection = [0, -1, 0]\nsize_deg = 25",
            "size_deg",
        ),
        (
            "kind = \"directional\"\ndirection = [0, -1, 0]\nsize_deg = -1",
            "size_deg",
        ),
        (
            "kind = \"directional\"\ndirection = [0, -1, 0]\nradius = 1",
            "radius",
        ),
        (
            "kind = \"point\"\nposition = [0, 1, 0]\nsize_deg = 1",
            "size_deg",
        ),
        (
            "kind = \"point\"\nposition = [0, 1, 0]\nradius = -0.5",
            "radius",
        ),
    ] {
        let e = error(&light(bad));
        assert!(e.contains(needle), "{bad}: {e}");
    }
}

/// A minimal glTF: one triangle in a `data:` buffer with a named material.
fn write_gltf(d: &TempDir, name: &str, node: serde_json::Value) {
    let mut bin = Vec::new();
    for v in [0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bin.extend_from_slice(&v.to_le_bytes());
    }
    let b64 = {
        const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let mut s = String::new();
        for c in bin.chunks(3) {
            let v = (c[0] as u32) << 16
                | (*c.get(1).unwrap_or(&0) as u32) << 8
                | *c.get(2).unwrap_or(&0) as u32;
            for k in 0..4 {
                s.push(if k <= c.len() {
                    A[(v >> (18 - 6 * k) & 63) as usize] as char
                } else {
                    '='
                });
            }
        }
        s
    };
    let doc = serde_json::json!({
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": bin.len(), "uri": format!("data:application/octet-stream;base64,{b64}")}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]}],
        "materials": [{"name": "tri-red", "pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1]}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
        "nodes": [node],
        "scenes": [{"nodes": [0]}]
    });
    d.write(name, doc.to_string());
}

#[test]
fn gltf_objects_are_placed_and_keep_or_replace_their_material() {
    let d = TempDir::new("gltf");
    std::fs::create_dir(d.0.join("sub")).unwrap();
    write_gltf(
        &d,
        "sub/tri.gltf",
        serde_json::json!({"mesh": 0, "translation": [0, 0, 1]}),
    );
    write_gltf(
        &d,
        "huge.gltf",
        serde_json::json!({"mesh": 0, "scale": [1e30, 1e30, 1e30]}),
    );
    let e = load(&d.write(
        "far.toml",
        "[[object]]\nmesh = \"huge.gltf\"\nscale = [1e6]\n",
    ))
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("far.toml: object 1: placed, the glTF mesh reaches past 1e15"),
        "{e}"
    );
    let text = r#"
[[material]]
name = "blue"
color = [0, 0, 1]
[[object]]
mesh = "sub/tri.gltf"
translation = [10, 0, 0]
scale = [2]
[[object]]
mesh = "sub/tri.gltf"
rotation_deg = [0, 0, 90]
material = "blue"
"#;
    let s = load(&d.write("scene.toml", text)).unwrap();
    assert_eq!(s.instances.len(), 2);
    let (a, b) = (&s.instances[0], &s.instances[1]);
    assert!(Arc::ptr_eq(&a.mesh, &b.mesh), "one import per file");
    // The glTF node's own translation, then the object's transform.
    let p = a.model_to_world.transform_point3(Vec3::X);
    assert!((p - Vec3::new(12.0, 0.0, 2.0)).length() < 1e-5, "{p}");
    assert_eq!(s.materials[a.material].name, "tri-red");
    let p = b.model_to_world.transform_point3(Vec3::X);
    assert!((p - Vec3::new(0.0, 1.0, 1.0)).length() < 1e-5, "{p}");
    assert_eq!(s.materials[b.material].name, "blue");
    check_frames_finite(&a.mesh);
}

fn check_frames_finite(m: &Mesh) {
    m.validate().unwrap();
    assert_eq!(m.tangents.len(), m.positions.len());
}

#[test]
fn the_shipped_example_loads() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/example.toml");
    let s = load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.name, "example");
    assert!(s.camera.is_some() && s.shadow_light);
    assert!(matches!(s.lights[0], Light::Point { .. }), "{:?}", s.lights);
    assert!(s.instances.len() >= 3);
    for inst in &s.instances {
        check_frames(&inst.mesh);
        let m = &s.materials[inst.material];
        assert!(m.base_color_texture.is_some(), "{}", m.name);
    }
    // Procedural textures only: a fresh clone renders it.
    let text = std::fs::read_to_string(&path).unwrap();
    for field in ["base_color", "normal_map", "height_map", ".gltf", ".glb"] {
        assert!(!text.contains(field), "{field}");
    }
    assert!(s
        .materials
        .iter()
        .any(|m| m.height_map.is_some() && m.normal_texture.is_some()));
}

#[test]
fn bad_toml_gives_one_line_with_line_and_column() {
    let e = error("[camera]\neye = [1, 2\n");
    assert!(e.contains("line 2, column"), "{e}");
    let e = error("name = \"a\"\nname = \"b\"\n");
    assert!(e.contains("line 2"), "{e}");
    let e = error("[[object]]\nmesh = 3\n");
    assert!(e.contains("line 2") && e.contains("string"), "{e}");
}

#[test]
fn unknown_fields_are_errors() {
    for (text, field) in [
        ("colour = 1\n[[object]]\nmesh = \"cube\"\n", "colour"),
        (
            "[camera]\neye = [1, 1, 1]\ntarget = [0, 0, 0]\nfov = 40\n",
            "fov",
        ),
        (
            "[[light]]\nkind = \"point\"\nposition = [0, 1, 0]\npower = 3\n",
            "power",
        ),
        ("[[material]]\nname = \"m\"\nalbedo = \"a.png\"\n", "albedo"),
        ("[[object]]\nmesh = \"cube\"\nsizes = [1, 1, 1]\n", "sizes"),
    ] {
        let e = error(text);
        assert!(
            e.contains(&format!("unknown field `{field}`")) && e.contains("line "),
            "{e}"
        );
    }
}

#[test]
fn bad_fields_are_named() {
    let cube = "[[object]]\nmesh = \"cube\"\n";
    let cases: Vec<(String, &[&str])> = vec![
        ("[[object]]\nmesh = \"cube\"\n[[object]]\nmesh = \"cube\"\nmaterial = \"brick\"\n".into(),
            &["object 2: material 'brick' is not defined"]),
        (format!("[[light]]\nkind = \"spot\"\nposition = [0, 1, 0]\ntarget = [0, 0, 0]\ncone_deg = 120\n{cube}"),
            &["light 1: cone_deg 120 must be in (0, 90]"]),
        (format!("[[light]]\nkind = \"spot\"\nposition = [0, 1, 0]\ntarget = [0, 1, 0]\ncone_deg = 30\n{cube}"),
            &["light 1: position and target must differ"]),
        (format!("[[light]]\nkind = \"spot\"\nposition = [0, 1, 0]\ntarget = [0, 0, 0]\ncone_deg = 30\ninner_cone_deg = 40\n{cube}"),
            &["light 1: inner_cone_deg 40 must be less than cone_deg 30"]),
        (format!("[[light]]\nkind = \"spot\"\nposition = [0, 1, 0]\ntarget = [0, 0, 0]\n{cube}"),
            &["light 1: a spot light needs cone_deg"]),
        (format!("[[light]]\nkind = \"directional\"\ndirection = [0, 0, 0]\n{cube}"),
            &["light 1: direction must not be zero"]),
        (format!("[[light]]\nkind = \"directional\"\n{cube}"),
            &["light 1: a directional light needs direction"]),
        (format!("[[light]]\nkind = \"directional\"\ndirection = [0, -1, 0]\nposition = [1, 1, 1]\n{cube}"),
            &["light 1: position does not apply to a directional light"]),
        (format!("[[light]]\nkind = \"point\"\nposition = [0, 1, 0]\nrange = 0\n{cube}"),
            &["light 1: range 0 must be > 0"]),
        (format!("[[light]]\nkind = \"point\"\nposition = [0, 1, 0]\nintensity = -1\n{cube}"),
            &["light 1: intensity -1 must be >= 0"]),
        (format!("[[light]]\nkind = \"point\"\nposition = [0, 1, 0]\ncolor = [1, -1, 0]\n{cube}"),
            &["light 1: color [1, -1, 0] must be >= 0"]),
        (format!("[[light]]\nkind = \"point\"\nposition = [nan, 1, 0]\n{cube}"),
            &["light 1: position [NaN, 1, 0] must hold finite numbers"]),
        (format!("[[light]]\nkind = \"area\"\n{cube}"),
            &["light 1: kind 'area' is not directional, point or spot"]),
        (format!("[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]\n{cube}"),
            &["camera: eye and target must differ"]),
        (format!("[camera]\neye = [1, 2, inf]\ntarget = [0, 0, 0]\n{cube}"),
            &["camera: eye [1, 2, inf] must hold finite numbers"]),
        (format!("[camera]\neye = [1, 2]\ntarget = [0, 0, 0]\n{cube}"),
            &["camera: eye has 2 numbers, not 3"]),
        (format!("[camera]\neye = [1, 2, 3]\ntarget = [0, 0, 0]\nfov_y_deg = 180\n{cube}"),
            &["camera: fov_y_deg 180 must be in (0, 180)"]),
        (format!("[camera]\neye = [1, 2, 3]\ntarget = [0, 0, 0]\nnear = 2\nfar = 1\n{cube}"),
            &["camera: far 1 must be greater than near 2"]),
        ("[[object]]\nmesh = \"cube\"\nsize = [1, 0, 1]\n".into(),
            &["object 1: size [1, 0, 1] must be > 0"]),
        ("[[object]]\nmesh = \"cube\"\nsize = [1, nan, 1]\n".into(),
            &["object 1: size [1, NaN, 1] must hold finite numbers"]),
        ("[[object]]\nmesh = \"sphere\"\nsize = [-inf]\n".into(),
            &["object 1: size [-inf] must hold finite numbers"]),
        ("[[object]]\nmesh = \"cube\"\nsize = [1e9, 1, 1]\n".into(),
            &["object 1: size", "at most 1e6"]),
        ("[[object]]\nmesh = \"plane\"\nsize = [1, 1, 1]\n".into(),
            &["object 1: size has 3 numbers; it is a plane's [x, z]"]),
        ("[[object]]\nmesh = \"cube\"\nscale = [0]\n".into(),
            &["object 1: scale [0] must be > 0"]),
        ("[[object]]\nmesh = \"cube\"\nrotation_deg = [0, 30]\n".into(),
            &["object 1: rotation_deg has 2 numbers, not 3"]),
        ("[[object]]\nmesh = \"cone\"\n".into(),
            &["object 1: mesh 'cone' is not cube, plane, sphere nor a .gltf/.glb file"]),
        ("[[object]]\nmesh = \"missing.glb\"\n".into(),
            &["object 1: mesh: ", "missing.glb", "os error 2"]),
        ("[[object]]\nmesh = \"missing.gltf\"\nsize = [1, 1, 1]\n".into(),
            &["object 1: size applies to cube, plane and sphere"]),
        ("[[material]]\nname = \"m\"\nbase_color = \"nope.png\"\n[[object]]\nmesh = \"cube\"\n".into(),
            &["material 1 ('m'): base_color: ", "nope.png", "No such file", "os error 2"]),
        ("[[material]]\nname = \"m\"\nheight_map = \"nope.png\"\n[[object]]\nmesh = \"cube\"\n".into(),
            &["material 1 ('m'): height_map: ", "nope.png", "os error 2"]),
        ("[[material]]\nname = \"m\"\nprocedural = \"marble\"\n".into(),
            &["material 1 ('m'): procedural 'marble' is not one of bricks, shapes, spikes, checker, tiles"]),
        ("[[material]]\nname = \"m\"\nprocedural = \"bricks\"\ntexture_size = 100000\n".into(),
            &["material 1 ('m'): texture_size 100000 must be in 4..=2048"]),
        ("[[material]]\nname = \"m\"\ntexture_size = 64\n".into(),
            &["material 1 ('m'): texture_size needs procedural"]),
        ("[[material]]\nname = \"m\"\nheight_convention = \"depth\"\n".into(),
            &["material 1 ('m'): height_convention needs height_map"]),
        ("[[material]]\nname = \"m\"\nprocedural = \"bricks\"\nheight_convention = \"up\"\n".into(),
            &["material 1 ('m'): height_convention 'up' is not height or depth"]),
        ("[[material]]\nname = \"m\"\nroughness = 2\n".into(),
            &["material 1 ('m'): roughness 2 must be in [0, 1]"]),
        ("[[material]]\nname = \"m\"\ncolor = [0.5, 2, 0]\n".into(),
            &["material 1 ('m'): color [0.5, 2, 0] must be in [0, 1]"]),
        ("[[material]]\nname = \"m\"\ncolor = [0.5, 0.5]\n".into(),
            &["material 1 ('m'): color has 2 numbers, not 3 (RGB) or 4 (RGBA)"]),
        ("[[material]]\nname = \"m\"\nheight_scale = -0.1\n".into(),
            &["material 1 ('m'): height_scale -0.1 must be >= 0"]),
        ("[[material]]\nname = \"m\"\nuv_scale = 0\n".into(),
            &["material 1 ('m'): uv_scale 0 must be > 0"]),
        ("[[material]]\nname = \"m\"\n[[material]]\nname = \"m\"\n".into(),
            &["material 2 ('m'): name 'm' is already used by another material"]),
        ("[[material]]\nname = \" \"\n".into(), &["material 1: name must not be empty"]),
        ("ambient = [0.1, 0.1]\n[[object]]\nmesh = \"cube\"\n".into(),
            &["ambient: ambient has 2 numbers, not 3"]),
        ("[[material]]\nname = \"m\"\n".into(),
            &["no [[object]]: a scene needs at least one object"]),
    ];
    for (text, needles) in cases {
        let e = error(&text);
        for n in needles {
            assert!(e.contains(n), "{e:?} lacks {n:?}\n{text}");
        }
    }
}

#[test]
fn unreadable_files_are_errors() {
    let d = TempDir::new("unreadable");
    let e = load(&d.0.join("none.toml")).unwrap_err().to_string();
    assert!(e.contains("none.toml") && e.contains("os error 2"), "{e}");
    let p = d.0.join("bin.toml");
    std::fs::write(&p, [0xff, 0xfe, 0x00, 0x41]).unwrap();
    let e = load(&p).unwrap_err().to_string();
    assert!(e.contains("bin.toml: not UTF-8"), "{e}");
    let e = load(&d.0).unwrap_err().to_string();
    assert!(!e.contains('\n'), "{e}");
    // A garbage image is the image loader's one line.
    d.write("bad.png", "not a png");
    let p = d.write(
        "s.toml",
        "[[material]]\nname = \"m\"\nnormal_map = \"bad.png\"\n[[object]]\nmesh = \"cube\"\n",
    );
    let e = load(&p).unwrap_err().to_string();
    assert!(e.contains("normal_map: ") && e.contains("bad.png"), "{e}");
}
