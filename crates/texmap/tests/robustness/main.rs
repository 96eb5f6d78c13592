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
use texmap::scene::{HeightConvention, HeightMap, Mesh, RgbaImage, Scene};

#[path = "../common/mod.rs"]
mod common;
mod gltf_docs;
mod mutations;
mod properties;
mod regressions;

use common::TempDir;
use gltf_docs::*;
use mutations::*;

// ---------------------------------------------------------------------------
// Helpers.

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
