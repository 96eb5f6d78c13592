//! `examples/scenes/bevy-parallax.toml` is Bevy's `parallax_mapping` scene
//! for texmap's own renderer. Its cubes are `bevy-cuboid.gltf`: Bevy's
//! `Cuboid` mesh, whose UVs run differently on each face from texmap's
//! built-in cube. This test checks the file against the mesh Bevy builds
//! now; `TEXMAP_BEVY_WRITE_CUBOID=1` writes it.

use bevy::mesh::{Indices, Mesh, VertexAttributeValues};
use bevy::prelude::Cuboid;
use std::path::PathBuf;

fn scenes() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenes")
}

fn floats(mesh: &Mesh, attr: bevy::mesh::MeshVertexAttribute) -> Vec<Vec<f32>> {
    match mesh.attribute(attr).unwrap() {
        VertexAttributeValues::Float32x3(v) => v.iter().map(|p| p.to_vec()).collect(),
        VertexAttributeValues::Float32x2(v) => v.iter().map(|p| p.to_vec()).collect(),
        other => panic!("unexpected attribute {other:?}"),
    }
}

fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(A[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Bevy's unit cuboid as glTF 2.0: positions, normals, UVs and indices in
/// one embedded buffer (texmap generates MikkTSpace tangents on load, as
/// Bevy's `with_generated_tangents` does).
fn cuboid_gltf() -> String {
    let mesh = Mesh::from(Cuboid::default());
    let pos = floats(&mesh, Mesh::ATTRIBUTE_POSITION);
    let nrm = floats(&mesh, Mesh::ATTRIBUTE_NORMAL);
    let uv = floats(&mesh, Mesh::ATTRIBUTE_UV_0);
    let idx: Vec<u32> = match mesh.indices().unwrap() {
        Indices::U32(i) => i.clone(),
        Indices::U16(i) => i.iter().map(|&x| u32::from(x)).collect(),
    };
    let mut buf = Vec::new();
    for v in pos.iter().chain(&nrm).chain(&uv) {
        for x in v {
            buf.extend_from_slice(&x.to_le_bytes());
        }
    }
    for i in &idx {
        buf.extend_from_slice(&i.to_le_bytes());
    }
    let n = pos.len();
    let (p_len, uv_len, i_len) = (n * 12, n * 8, idx.len() * 4);
    let min_max = |f: fn(f32, f32) -> f32| {
        (0..3)
            .map(|c| pos.iter().map(|p| p[c]).fold(pos[0][c], f).to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        r#"{{
  "asset": {{ "version": "2.0", "generator": "texmap-bevy tests/scene_file.rs: Bevy's Cuboid::default()" }},
  "scene": 0,
  "scenes": [{{ "nodes": [0] }}],
  "nodes": [{{ "mesh": 0 }}],
  "meshes": [{{ "primitives": [{{ "attributes": {{ "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2 }}, "indices": 3 }}] }}],
  "accessors": [
    {{ "bufferView": 0, "componentType": 5126, "count": {n}, "type": "VEC3", "min": [{min}], "max": [{max}] }},
    {{ "bufferView": 1, "componentType": 5126, "count": {n}, "type": "VEC3" }},
    {{ "bufferView": 2, "componentType": 5126, "count": {n}, "type": "VEC2" }},
    {{ "bufferView": 3, "componentType": 5125, "count": {ni}, "type": "SCALAR" }}
  ],
  "bufferViews": [
    {{ "buffer": 0, "byteOffset": 0, "byteLength": {p_len} }},
    {{ "buffer": 0, "byteOffset": {p_len}, "byteLength": {p_len} }},
    {{ "buffer": 0, "byteOffset": {o_uv}, "byteLength": {uv_len} }},
    {{ "buffer": 0, "byteOffset": {o_i}, "byteLength": {i_len} }}
  ],
  "buffers": [{{ "byteLength": {total}, "uri": "data:application/octet-stream;base64,{data}" }}]
}}
"#,
        min = min_max(f32::min),
        max = min_max(f32::max),
        ni = idx.len(),
        o_uv = 2 * p_len,
        o_i = 2 * p_len + uv_len,
        total = buf.len(),
        data = base64(&buf),
    )
}

#[test]
fn the_scene_files_cube_is_bevys_cuboid() {
    let path = scenes().join("bevy-cuboid.gltf");
    let want = cuboid_gltf();
    if std::env::var_os("TEXMAP_BEVY_WRITE_CUBOID").is_some() {
        std::fs::write(&path, &want).unwrap();
    }
    let have = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        have == want,
        "{} is not Bevy's Cuboid; rewrite it with TEXMAP_BEVY_WRITE_CUBOID=1 cargo test --test scene_file",
        path.display()
    );
}

#[test]
fn texmap_loads_the_scene_file() {
    let scene = texmap::scene::scene_file::load(&scenes().join("bevy-parallax.toml")).unwrap();
    // The cube, four background cubes, the plane and the light's bulb.
    assert_eq!(scene.instances.len(), 7);
    let cube = &scene.instances[0].mesh;
    assert_eq!(cube.positions.len(), 24);
    assert_eq!(cube.tangents.len(), 24);
}

#[test]
fn base64_pads() {
    assert_eq!(base64(b"Man"), "TWFu");
    assert_eq!(base64(b"Ma"), "TWE=");
    assert_eq!(base64(b"M"), "TQ==");
}
