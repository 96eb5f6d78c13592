//! Bad input never panics: random and mutated files into the loaders, the
//! baker on whatever they decode, degenerate meshes into tangent generation,
//! and every kept fuzzing input (tests/fuzz_regressions/) through the same
//! code path as its cargo-fuzz target (fuzz/fuzz_targets/), scene files
//! included.
//!
//! Each loader returns `Ok` or an `Err` whose message is one non-empty line.
//! A decoded height map has values in [0, 1] and bakes to a normal map of
//! its size; an imported scene's meshes validate and have finite unit
//! tangents with w = ±1.

use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use texmap::scene::{HeightConvention, HeightMap, Mesh, RgbaImage, Scene};

// ---------------------------------------------------------------------------
// Helpers.

/// A temporary directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> TempDir {
        static N: AtomicUsize = AtomicUsize::new(0);
        let d = std::env::temp_dir().join(format!(
            "texmap-robust-{}-{tag}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        TempDir(d)
    }

    fn write(&self, name: &str, bytes: &[u8]) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn assert_one_line(what: &str, e: &texmap::Error) {
    let s = e.to_string();
    assert!(
        !s.contains('\n') && !s.contains('\r'),
        "{what}: multi-line error {s:?}"
    );
    assert!(!s.trim().is_empty(), "{what}: empty error");
}

/// The height-map path of the `height_map_bake` fuzz target: load as a
/// height map (both conventions) and as RGBA; bake what loads.
fn check_image_file(what: &str, path: &Path) {
    for convention in [HeightConvention::Height, HeightConvention::Depth] {
        match texmap::image_io::load_height_map(path, convention) {
            Ok(h) => check_height_map(what, &h),
            Err(e) => assert_one_line(what, &e),
        }
    }
    match texmap::image_io::load_rgba(path) {
        Ok(img) => assert!(img.width() > 0 && img.height() > 0, "{what}"),
        Err(e) => assert_one_line(what, &e),
    }
}

fn check_height_map(what: &str, h: &HeightMap) {
    assert!(h.width > 0 && h.height > 0, "{what}");
    assert_eq!(
        h.values.len(),
        h.width as usize * h.height as usize,
        "{what}"
    );
    assert!(
        h.values.iter().all(|v| (0.0..=1.0).contains(v)),
        "{what}: height outside [0, 1]"
    );
    for scale in [0.01, 1.0, 50.0, 1e30, f32::MAX] {
        let n = texmap::bake::normal::height_to_normal_map(h, scale, None);
        assert_eq!(n.dimensions(), (h.width, h.height), "{what}");
        // Unit normals pointing out of the surface: blue >= 0.5, alpha 1.
        assert!(n.pixels().all(|p| p.0[3] == 255 && p.0[2] >= 127), "{what}");
    }
}

/// The files that sit beside a glTF in the `gltf_import` fuzz target's
/// scratch directory, so that external URIs can resolve: `b.bin` (a
/// triangle: 3 VEC3 positions, 3 VEC2 uvs, 3 u16 indices and padding) and
/// `t.png` (2x2 RGBA).
fn write_gltf_siblings(d: &TempDir) {
    let mut bin = Vec::new();
    for v in [0f32, 0., 0., 1., 0., 0., 0., 1., 0., 0., 0., 1., 0., 0., 1.] {
        bin.extend_from_slice(&v.to_le_bytes());
    }
    for i in [0u16, 1, 2, 0] {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    d.write("b.bin", &bin);
    let png = RgbaImage::from_pixel(2, 2, image::Rgba([128, 128, 255, 255]));
    texmap::image_io::save_png_atomic(&d.0.join("t.png"), &png).unwrap();
}

/// The `gltf_import` fuzz target's check: a `.glb` when the bytes start with
/// the GLB magic, else a `.gltf`.
fn check_gltf_bytes(what: &str, d: &TempDir, bytes: &[u8]) -> Option<Scene> {
    let ext = if bytes.starts_with(b"glTF") {
        "glb"
    } else {
        "gltf"
    };
    let p = d.write(&format!("in.{ext}"), bytes);
    match texmap::scene::gltf_import::load(&p) {
        Ok(scene) => {
            check_scene(what, &scene);
            Some(scene)
        }
        Err(e) => {
            assert_one_line(what, &e);
            None
        }
    }
}

fn check_scene(what: &str, scene: &Scene) {
    for inst in &scene.instances {
        let m = &inst.mesh;
        if let Err(e) = m.validate() {
            panic!("{what}: imported mesh does not validate: {e}");
        }
        assert_sane_tangents(what, m);
        assert!(inst.material < scene.materials.len(), "{what}");
        assert!(inst.model_to_world.is_finite(), "{what}");
    }
}

fn assert_sane_tangents(what: &str, m: &Mesh) {
    assert_eq!(m.tangents.len(), m.positions.len(), "{what}");
    for (v, t) in m.tangents.iter().enumerate() {
        assert!(t.iter().all(|x| x.is_finite()), "{what}: vertex {v}: {t:?}");
        let len = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-3, "{what}: vertex {v}: {t:?}");
        assert!(t[3] == 1.0 || t[3] == -1.0, "{what}: vertex {v}: {t:?}");
    }
}

// ---------------------------------------------------------------------------
// Valid files to mutate.

fn png_rgba8() -> Vec<u8> {
    let img = RgbaImage::from_fn(6, 5, |x, y| {
        image::Rgba([(x * 40) as u8, (y * 50) as u8, (x * y) as u8, 200])
    });
    encode(
        &image::DynamicImage::ImageRgba8(img),
        image::ImageFormat::Png,
    )
}

fn png_grey16() -> Vec<u8> {
    let img = image::ImageBuffer::<image::Luma<u16>, _>::from_fn(5, 4, |x, y| {
        image::Luma([(x * 13000 + y * 3000) as u16])
    });
    encode(
        &image::DynamicImage::ImageLuma16(img),
        image::ImageFormat::Png,
    )
}

fn tga_rgb8() -> Vec<u8> {
    let img =
        image::RgbImage::from_fn(4, 3, |x, y| image::Rgb([(x * 60) as u8, (y * 80) as u8, 9]));
    encode(
        &image::DynamicImage::ImageRgb8(img),
        image::ImageFormat::Tga,
    )
}

fn exr_rgb32f() -> Vec<u8> {
    let img = image::Rgb32FImage::from_fn(4, 3, |x, y| {
        let v = x as f32 * 0.3 - y as f32 * 0.2;
        image::Rgb([v, v, v])
    });
    encode(
        &image::DynamicImage::ImageRgb32F(img),
        image::ImageFormat::OpenExr,
    )
}

fn encode(img: &image::DynamicImage, format: image::ImageFormat) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, format).unwrap();
    out.into_inner()
}

/// Recomputes the CRC of every complete PNG chunk, so that mutations reach
/// the decoder instead of stopping at the checksum.
fn fix_png_crcs(b: &mut [u8]) {
    let mut at = 8;
    while at + 12 <= b.len() {
        let len = u32::from_be_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]]) as usize;
        let Some(end) = (at + 8).checked_add(len) else {
            return;
        };
        if end + 4 > b.len() {
            return;
        }
        let crc = crc32(&b[at + 4..end]);
        b[end..end + 4].copy_from_slice(&crc.to_be_bytes());
        at = end + 4;
    }
}

fn crc32(data: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for &byte in data {
        c ^= byte as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xedb8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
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

/// A GLB container around `json` and an optional binary chunk.
fn glb(json: &[u8], bin: Option<&[u8]>) -> Vec<u8> {
    let mut j = json.to_vec();
    j.resize(j.len().next_multiple_of(4), b' ');
    let mut body = Vec::new();
    body.extend_from_slice(&(j.len() as u32).to_le_bytes());
    body.extend_from_slice(b"JSON");
    body.extend_from_slice(&j);
    if let Some(b) = bin {
        let mut b = b.to_vec();
        b.resize(b.len().next_multiple_of(4), 0);
        body.extend_from_slice(&(b.len() as u32).to_le_bytes());
        body.extend_from_slice(b"BIN\0");
        body.extend_from_slice(&b);
    }
    let mut out = b"glTF".to_vec();
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(12 + body.len() as u32).to_le_bytes());
    out.extend_from_slice(&body);
    out
}

// ---------------------------------------------------------------------------
// Byte-level mutations.

#[derive(Clone, Debug)]
enum Mutation {
    /// Set the byte at (position mod length).
    Set(usize, u8),
    /// Cut the file at (position mod length).
    Truncate(usize),
    /// Insert bytes at (position mod length).
    Insert(usize, Vec<u8>),
    /// Remove up to n bytes at (position mod length).
    Remove(usize, usize),
    /// Write a little-endian or big-endian u32 "interesting" value.
    Word(usize, u32, bool),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let interesting = prop_oneof![
        Just(0u32),
        Just(1),
        Just(0x7fff_ffff),
        Just(0xffff_ffff),
        Just(0x8000_0000),
        Just(65535),
        Just(16385),
        any::<u32>()
    ];
    prop_oneof![
        4 => (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Mutation::Set(p, b)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
        1 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..16)).prop_map(|(p, v)| Mutation::Insert(p, v)),
        1 => (any::<usize>(), 1..32usize).prop_map(|(p, n)| Mutation::Remove(p, n)),
        2 => (any::<usize>(), interesting, any::<bool>()).prop_map(|(p, v, be)| Mutation::Word(p, v, be)),
    ]
}

fn apply(mut b: Vec<u8>, muts: &[Mutation]) -> Vec<u8> {
    for m in muts {
        if b.is_empty() {
            break;
        }
        let n = b.len();
        match m {
            Mutation::Set(p, v) => b[p % n] = *v,
            Mutation::Truncate(p) => b.truncate(p % n),
            Mutation::Insert(p, v) => {
                let at = p % n;
                b.splice(at..at, v.iter().copied());
            }
            Mutation::Remove(p, k) => {
                let at = p % n;
                let end = (at + k).min(n);
                b.drain(at..end);
            }
            Mutation::Word(p, v, be) => {
                let at = p % n;
                let bytes = if *be {
                    v.to_be_bytes()
                } else {
                    v.to_le_bytes()
                };
                for (i, x) in bytes.iter().enumerate() {
                    if let Some(slot) = b.get_mut(at + i) {
                        *slot = *x;
                    }
                }
            }
        }
    }
    b
}

// ---------------------------------------------------------------------------
// Structured glTF documents.

/// A node: its mesh, its children and its translation.
type NodeSpec = (Option<usize>, Vec<usize>, Option<[f32; 3]>);

/// A glTF document built from random, often inconsistent, parts.
#[derive(Clone, Debug)]
struct GltfSpec {
    positions: Vec<[f32; 3]>,
    pos_component: u32,
    pos_type: &'static str,
    count_override: Option<usize>,
    acc_offset: usize,
    view_offset: usize,
    view_len_delta: i64,
    stride: Option<usize>,
    buffer_len_delta: i64,
    indices: Option<(u32, Vec<u32>)>,
    normals: Option<Vec<[f32; 3]>>,
    uvs: bool,
    tangents: Option<Vec<[f32; 4]>>,
    mode: Option<u32>,
    sparse: Option<(usize, u8)>,
    nodes: Vec<NodeSpec>,
    material: Option<(usize, Option<Vec<Mutation>>)>,
    glb: bool,
    extension_required: Option<&'static str>,
}

fn small_f32() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => -2.0f32..2.0,
        1 => Just(0.0f32),
        1 => Just(1.0f32),
        1 => Just(1e-30f32),
        1 => Just(1e30f32),
        1 => Just(f32::NAN),
    ]
}

fn gltf_spec() -> impl Strategy<Value = GltfSpec> {
    fn vec3() -> [BoxedStrategy<f32>; 3] {
        [
            small_f32().boxed(),
            small_f32().boxed(),
            small_f32().boxed(),
        ]
    }
    let geometry = (
        prop::collection::vec(vec3(), 0..7),
        prop_oneof![16 => Just(5126u32), 1 => Just(5123), 1 => Just(5121), 1 => Just(5125), 1 => Just(1234)],
        prop_oneof![16 => Just("VEC3"), 1 => Just("VEC2"), 1 => Just("SCALAR"), 1 => Just("MAT4"), 1 => Just("VEC9")],
        prop::option::weighted(0.2, 0..10usize),
        prop_oneof![4 => Just(0usize), 1 => 0..16usize],
        prop_oneof![4 => Just(0usize), 1 => 0..16usize],
        prop_oneof![4 => Just(0i64), 1 => -16..16i64],
        prop::option::weighted(0.2, 0..40usize),
        prop_oneof![4 => Just(0i64), 1 => -16..16i64],
    );
    let attributes = (
        prop::option::weighted(
            0.7,
            (
                prop_oneof![3 => Just(5123u32), 1 => Just(5121), 1 => Just(5125), 1 => Just(5126)],
                prop::collection::vec(
                    prop_oneof![8 => 0..7u32, 1 => Just(u32::MAX), 1 => 0..70000u32],
                    0..13,
                ),
            ),
        ),
        prop::option::weighted(0.4, prop::collection::vec(vec3(), 0..7)),
        any::<bool>(),
        prop::option::weighted(
            0.3,
            prop::collection::vec([small_f32(), small_f32(), small_f32(), small_f32()], 0..7),
        ),
        prop::option::weighted(0.2, 0..8u32),
        prop::option::weighted(0.15, (0..4usize, any::<u8>())),
    );
    let scene = (
        prop::collection::vec(
            (
                prop_oneof![8 => Just(Some(0usize)), 1 => Just(None), 1 => Just(Some(1))],
                prop::collection::vec(0..8usize, 0..3),
                prop::option::weighted(0.3, vec3()),
            ),
            0..4,
        ),
        prop::option::weighted(
            0.3,
            (
                prop_oneof![5 => 0..2usize, 1 => Just(2usize)],
                prop::option::weighted(0.5, prop::collection::vec(mutation(), 1..4)),
            ),
        ),
        any::<bool>(),
        prop::option::weighted(
            0.1,
            prop_oneof![
                Just("KHR_draco_mesh_compression"),
                Just("KHR_lights_punctual"),
                Just("KHR_texture_transform")
            ],
        ),
    );
    (geometry, attributes, scene).prop_map(|(g, a, s)| GltfSpec {
        positions: g.0,
        pos_component: g.1,
        pos_type: g.2,
        count_override: g.3,
        acc_offset: g.4,
        view_offset: g.5,
        view_len_delta: g.6,
        stride: g.7,
        buffer_len_delta: g.8,
        indices: a.0,
        normals: a.1,
        uvs: a.2,
        tangents: a.3,
        mode: a.4,
        sparse: a.5,
        nodes: s.0,
        material: s.1,
        glb: s.2,
        extension_required: s.3,
    })
}

impl GltfSpec {
    /// The file's bytes: a `.gltf` with a data-URI buffer, or a GLB.
    fn bytes(&self) -> Vec<u8> {
        use serde_json::json;
        let mut bin: Vec<u8> = Vec::new();
        let mut views = Vec::new();
        let mut accessors = Vec::new();
        fn add_view(
            bin: &mut Vec<u8>,
            views: &mut Vec<serde_json::Value>,
            data: &[u8],
            stride: Option<usize>,
        ) -> usize {
            bin.resize(bin.len().next_multiple_of(4), 0);
            let mut v = json!({"buffer": 0, "byteOffset": bin.len(), "byteLength": data.len()});
            if let Some(s) = stride {
                v["byteStride"] = json!(s);
            }
            bin.extend_from_slice(data);
            views.push(v);
            views.len() - 1
        }
        let f32s = |v: &mut Vec<u8>, x: &[f32]| {
            x.iter().for_each(|f| v.extend_from_slice(&f.to_le_bytes()))
        };

        // POSITION, laid out by the spec's (possibly wrong) offsets.
        let mut pos = vec![0u8; self.view_offset];
        for p in &self.positions {
            f32s(&mut pos, p);
        }
        let pv = add_view(&mut bin, &mut views, &pos, self.stride);
        let n = self.positions.len();
        let len = (pos.len() as i64 + self.view_len_delta).max(0);
        views[pv]["byteLength"] = json!(len);
        let mut pa = json!({
            "bufferView": pv,
            "byteOffset": self.acc_offset + self.view_offset,
            "componentType": self.pos_component,
            "count": self.count_override.unwrap_or(n),
            "type": self.pos_type,
            "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 1.0],
        });
        if let Some((count, index)) = self.sparse {
            let iv = add_view(&mut bin, &mut views, &vec![index; count.max(1)], None);
            let mut vals = Vec::new();
            for k in 0..count.max(1) {
                f32s(&mut vals, &[k as f32, 0.5, -1.0]);
            }
            let vv = add_view(&mut bin, &mut views, &vals, None);
            pa["sparse"] = json!({"count": count, "indices": {"bufferView": iv, "componentType": 5121}, "values": {"bufferView": vv}});
        }
        accessors.push(pa);
        let mut attributes = json!({"POSITION": 0});
        let mut prim = json!({});

        if let Some((ty, idx)) = &self.indices {
            let mut data = Vec::new();
            for &i in idx {
                match ty {
                    5121 => data.push(i as u8),
                    5123 => data.extend_from_slice(&(i as u16).to_le_bytes()),
                    _ => data.extend_from_slice(&i.to_le_bytes()),
                }
            }
            let v = add_view(&mut bin, &mut views, &data, None);
            accessors.push(
                json!({"bufferView": v, "componentType": ty, "count": idx.len(), "type": "SCALAR"}),
            );
            prim["indices"] = json!(accessors.len() - 1);
        }
        if let Some(normals) = &self.normals {
            let mut data = Vec::new();
            normals.iter().for_each(|v| f32s(&mut data, v));
            let v = add_view(&mut bin, &mut views, &data, None);
            accessors.push(json!({"bufferView": v, "componentType": 5126, "count": normals.len(), "type": "VEC3"}));
            attributes["NORMAL"] = json!(accessors.len() - 1);
        }
        if self.uvs {
            let mut data = Vec::new();
            for (k, p) in self.positions.iter().enumerate() {
                f32s(&mut data, &[p[0] * 0.5, k as f32 * 0.25]);
            }
            let v = add_view(&mut bin, &mut views, &data, None);
            accessors
                .push(json!({"bufferView": v, "componentType": 5126, "count": n, "type": "VEC2"}));
            attributes["TEXCOORD_0"] = json!(accessors.len() - 1);
        }
        if let Some(tangents) = &self.tangents {
            let mut data = Vec::new();
            tangents.iter().for_each(|v| f32s(&mut data, v));
            let v = add_view(&mut bin, &mut views, &data, None);
            accessors.push(json!({"bufferView": v, "componentType": 5126, "count": tangents.len(), "type": "VEC4"}));
            attributes["TANGENT"] = json!(accessors.len() - 1);
        }
        prim["attributes"] = attributes;
        if let Some(m) = self.mode {
            prim["mode"] = json!(m);
        }

        let mut doc = json!({
            "asset": {"version": "2.0"},
            "accessors": accessors,
            "meshes": [{"primitives": [prim]}],
        });
        if let Some((material, png_mutations)) = &self.material {
            doc["meshes"][0]["primitives"][0]["material"] = json!(material);
            let mut png = png_rgba8();
            if let Some(m) = png_mutations {
                png = apply(png, m);
                fix_png_crcs(&mut png);
            }
            let iv = add_view(&mut bin, &mut views, &png, None);
            doc["images"] = json!([{"bufferView": iv, "mimeType": "image/png"}, {"uri": "t.png"}]);
            doc["textures"] = json!([{"source": 0}, {"source": 1}]);
            doc["materials"] = json!([
                {"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}, "normalTexture": {"index": 1}},
                {"pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.0, 0.0, 1.0]}},
            ]);
        }
        doc["bufferViews"] = json!(views);
        let blen = (bin.len() as i64 + self.buffer_len_delta).max(0);
        doc["buffers"] = if self.glb {
            json!([{"byteLength": blen}])
        } else {
            json!([{"byteLength": blen, "uri": format!("data:application/octet-stream;base64,{}", b64(&bin))}])
        };
        let nodes: Vec<_> = self
            .nodes
            .iter()
            .map(|(mesh, children, t)| {
                let mut n = json!({});
                if let Some(m) = mesh {
                    n["mesh"] = json!(m);
                }
                if !children.is_empty() {
                    // Mostly existing nodes (cycles included), now and
                    // then one past the end.
                    let n_nodes = self.nodes.len();
                    let c: Vec<usize> = children
                        .iter()
                        .map(|&c| if c == 7 { n_nodes } else { c % n_nodes })
                        .collect();
                    n["children"] = json!(c);
                }
                if let Some(t) = t {
                    n["translation"] = json!(t.map(|x| if x.is_finite() { x } else { 0.0 }));
                }
                n
            })
            .collect();
        if !nodes.is_empty() {
            doc["nodes"] = json!(nodes);
            doc["scenes"] = json!([{"nodes": [0]}]);
        }
        if let Some(ext) = self.extension_required {
            doc["extensionsUsed"] = json!([ext]);
            doc["extensionsRequired"] = json!([ext]);
        }
        let text = serde_json::to_vec(&doc).unwrap();
        if self.glb {
            glb(&text, Some(&bin))
        } else {
            text
        }
    }
}

/// A valid one-triangle glTF with every attribute, as JSON text with a
/// data-URI buffer, and as GLB.
fn valid_gltf() -> (Vec<u8>, Vec<u8>) {
    let spec = GltfSpec {
        positions: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        pos_component: 5126,
        pos_type: "VEC3",
        count_override: None,
        acc_offset: 0,
        view_offset: 0,
        view_len_delta: 0,
        stride: None,
        buffer_len_delta: 0,
        indices: Some((5123, vec![0, 1, 2])),
        normals: Some(vec![[0.0, 0.0, 1.0]; 3]),
        uvs: true,
        tangents: None,
        mode: None,
        sparse: None,
        nodes: vec![(Some(0), vec![], None)],
        material: Some((0, None)),
        glb: false,
        extension_required: None,
    };
    let text = spec.bytes();
    let glb = GltfSpec { glb: true, ..spec }.bytes();
    (text, glb)
}

// ---------------------------------------------------------------------------
// Properties.

/// Positions with repeats (degenerate triangles), tiny and huge values, NaN.
fn mesh_coord() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(0.0f32),
        Just(1.0),
        -1.0f32..1.0,
        Just(1e-20),
        Just(1e20),
        Just(f32::NAN)
    ]
}

/// UVs with repeats (zero-area UV triangles) and infinities.
fn mesh_uv() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(0.0f32),
        Just(0.5),
        Just(1.0),
        -4.0f32..4.0,
        Just(f32::INFINITY)
    ]
}

/// Normal components: zero vectors, axis vectors, non-unit ones.
fn mesh_normal() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(0.0f32),
        Just(1.0),
        Just(-1.0),
        -1.0f32..1.0,
        Just(1e-30)
    ]
}

fn image_ext() -> impl Strategy<Value = &'static str> {
    prop_oneof![
        Just("png"),
        Just("tga"),
        Just("exr"),
        Just("jpg"),
        Just("bin")
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 768, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_into_image_loaders(
        bytes in prop::collection::vec(any::<u8>(), 0..1024),
        magic in prop_oneof![Just(&b""[..]), Just(&b"\x89PNG\r\n\x1a\n"[..]), Just(&b"\x76\x2f\x31\x01"[..]), Just(&b"\xff\xd8\xff"[..])],
        ext in image_ext(),
    ) {
        let d = TempDir::new("rand-img");
        let mut b = magic.to_vec();
        b.extend_from_slice(&bytes);
        let p = d.write(&format!("x.{ext}"), &b);
        check_image_file(&format!("{} random bytes as .{ext}", b.len()), &p);
    }

    #[test]
    fn mutated_images_into_image_loaders(
        base in 0..4usize,
        muts in prop::collection::vec(mutation(), 1..6),
        fix_crc in any::<bool>(),
    ) {
        let (name, bytes) = match base {
            0 => ("a.png", png_rgba8()),
            1 => ("b.png", png_grey16()),
            2 => ("c.tga", tga_rgb8()),
            _ => ("d.exr", exr_rgb32f()),
        };
        let mut b = apply(bytes, &muts);
        if fix_crc && name.ends_with(".png") {
            fix_png_crcs(&mut b);
        }
        let d = TempDir::new("mut-img");
        let p = d.write(name, &b);
        check_image_file(&format!("{name} with {muts:?}"), &p);
    }

    #[test]
    fn random_bytes_into_gltf_import(
        bytes in prop::collection::vec(any::<u8>(), 0..512),
        glb_magic in any::<bool>(),
    ) {
        let d = TempDir::new("rand-gltf");
        let mut b = if glb_magic { b"glTF\x02\0\0\0".to_vec() } else { Vec::new() };
        b.extend_from_slice(&bytes);
        check_gltf_bytes("random bytes", &d, &b);
    }

    #[test]
    fn structured_gltf_into_gltf_import(spec in gltf_spec()) {
        let d = TempDir::new("spec-gltf");
        write_gltf_siblings(&d);
        check_gltf_bytes(&format!("{spec:?}"), &d, &spec.bytes());
    }

    #[test]
    fn mutated_gltf_into_gltf_import(
        glb in any::<bool>(),
        muts in prop::collection::vec(mutation(), 1..5),
    ) {
        let (text, bin) = valid_gltf();
        let b = apply(if glb { bin } else { text }, &muts);
        let d = TempDir::new("mut-gltf");
        write_gltf_siblings(&d);
        check_gltf_bytes(&format!("glb {glb} with {muts:?}"), &d, &b);
    }

    #[test]
    fn degenerate_meshes_get_finite_unit_tangents(
        positions in prop::collection::vec(
            [mesh_coord(), mesh_coord(), mesh_coord()],
            0..9,
        ),
        uvs in prop::collection::vec([mesh_uv(), mesh_uv()], 0..10),
        normals in prop::option::of(prop::collection::vec(
            [mesh_normal(), mesh_normal(), mesh_normal()],
            0..10,
        )),
        raw_indices in prop::collection::vec(prop_oneof![10 => 0..9u32, 1 => Just(u32::MAX)], 0..30),
        consistent in any::<bool>(),
    ) {
        let n = positions.len();
        let mut mesh = Mesh {
            normals: normals.unwrap_or_default(),
            uvs,
            positions,
            tangents: Vec::new(),
            curvatures: Vec::new(),
            indices: raw_indices,
        };
        if consistent {
            // Per-vertex attributes and indices in range: the shapes
            // gltf_import hands over (with degenerate values still in them).
            mesh.uvs.resize(n, [0.0, 0.0]);
            mesh.normals.resize(n, [0.0, 0.0, 0.0]);
            if n == 0 {
                mesh.indices.clear();
            } else {
                mesh.indices.iter_mut().for_each(|i| *i %= n as u32);
            }
        }
        let before = mesh.clone();
        texmap::scene::tangents::generate(&mut mesh);
        assert_sane_tangents("generate", &mesh);
        if consistent {
            prop_assert_eq!(mesh.normals.len(), mesh.positions.len());
            prop_assert_eq!(mesh.uvs.len(), mesh.positions.len());
            prop_assert_eq!(mesh.indices.len(), before.indices.len());
            for (&a, &b) in mesh.indices.iter().zip(&before.indices) {
                // Split vertices are copies of the original.
                let (a, b) = (a as usize, b as usize);
                prop_assert!(a < mesh.positions.len());
                prop_assert_eq!(mesh.positions[a].map(f32::to_bits), before.positions[b].map(f32::to_bits));
                prop_assert_eq!(mesh.uvs[a].map(f32::to_bits), before.uvs[b].map(f32::to_bits));
            }
        }
        // ensure_tangents keeps a full set and regenerates a partial one.
        let kept = mesh.tangents.clone();
        mesh.ensure_tangents();
        prop_assert_eq!(&mesh.tangents, &kept);
        let mut partial = before;
        partial.tangents = vec![[0.0; 4]; partial.positions.len() / 2];
        if partial.tangents.len() != partial.positions.len() {
            partial.ensure_tangents();
            assert_sane_tangents("ensure_tangents", &partial);
        }
    }
}

// ---------------------------------------------------------------------------
// The valid files themselves load (so the mutations start from something real).

#[test]
fn the_valid_bases_load() {
    let d = TempDir::new("bases");
    for (name, bytes) in [
        ("a.png", png_rgba8()),
        ("b.png", png_grey16()),
        ("c.tga", tga_rgb8()),
        ("d.exr", exr_rgb32f()),
    ] {
        let p = d.write(name, &bytes);
        let h = texmap::image_io::load_height_map(&p, HeightConvention::Height)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        check_height_map(name, &h);
    }
    write_gltf_siblings(&d);
    let (text, glb) = valid_gltf();
    for (what, b) in [("gltf", text), ("glb", glb)] {
        let s = check_gltf_bytes(what, &d, &b).unwrap_or_else(|| {
            let p = d.write("again.gltf", &b);
            panic!(
                "{what}: {}",
                texmap::scene::gltf_import::load(&p).unwrap_err()
            )
        });
        assert_eq!(s.triangle_count(), 1, "{what}");
        assert!(s.materials[0].base_color_texture.is_some(), "{what}");
        assert!(s.materials[0].normal_texture.is_some(), "{what}");
    }
}

// ---------------------------------------------------------------------------
// Kept fuzzing inputs.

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
        let p = d.write("h.tga", &std::fs::read(&f).unwrap());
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
