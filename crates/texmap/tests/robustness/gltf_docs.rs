//! Structured glTF documents: accessors, buffers and meshes proptest
//! builds field by field, valid or nearly so.

use super::*;

/// A node: its mesh, its children and its translation.
type NodeSpec = (Option<usize>, Vec<usize>, Option<[f32; 3]>);

/// A glTF document built from random, often inconsistent, parts.
#[derive(Clone, Debug)]
pub(crate) struct GltfSpec {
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

pub(crate) fn small_f32() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => -2.0f32..2.0,
        1 => Just(0.0f32),
        1 => Just(1.0f32),
        1 => Just(1e-30f32),
        1 => Just(1e30f32),
        1 => Just(f32::NAN),
    ]
}

pub(crate) fn gltf_spec() -> impl Strategy<Value = GltfSpec> {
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
    pub(crate) fn bytes(&self) -> Vec<u8> {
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
pub(crate) fn valid_gltf() -> (Vec<u8>, Vec<u8>) {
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
