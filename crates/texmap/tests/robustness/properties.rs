//! The properties: random, mutated and structured inputs into the loaders
//! and the baker, and degenerate meshes into tangent generation.

use super::*;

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
