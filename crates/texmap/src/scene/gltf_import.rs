//! glTF 2.0 import (`.gltf` with external or `data:` buffers, and `.glb`).
//!
//! [`load`] reads the default scene (else scene 0, else every root node) and
//! turns it into a [`Scene`]:
//!
//! - **Meshes**: every primitive of mode `TRIANGLES` reached through the node
//!   hierarchy becomes an [`Instance`] whose `model_to_world` is the
//!   accumulated node transform. Other modes are skipped with a warning.
//!   `POSITION` is required; `NORMAL` is computed (smooth, area-weighted over
//!   shared vertices) when absent; `TEXCOORD_0` is zero when absent;
//!   `TANGENT` is kept as supplied (xyz normalised, w reduced to its sign)
//!   and otherwise generated with MikkTSpace ([`tangents::generate`], which
//!   may split vertices on mirrored UV seams). Supplied normals are
//!   normalised; a zero one is replaced by the computed smooth normal, and a
//!   zero tangent by a vector orthogonal to the normal.
//!   Primitives without indices get `0..n`. Skins, morph targets and other
//!   UV sets are ignored. One glTF primitive is decoded once however many
//!   nodes use it.
//! - **Materials**: name, `baseColorFactor` (linear), `baseColorTexture`,
//!   `normalTexture` and its `scale`, `doubleSided`. Images are decoded by the
//!   `image` crate (format guessed from the bytes), once per glTF image, and
//!   shared between materials. Images over [`MAX_TEXTURE_SIZE`] on a side are
//!   downscaled (triangle filter) with a warning. The metallic-roughness
//!   *texture*, occlusion, emission and `KHR_texture_transform` are ignored.
//!   Blinn-Phong parameters come from the PBR factors:
//!   `shininess = 2 / roughness^4 - 2` clamped to [2, 512] (the Blinn-Phong
//!   exponent whose lobe matches a Beckmann/GGX lobe of `alpha = roughness^2`)
//!   and `specular = 0.04 + 0.96 * metallic` (F0 of a dielectric, rising to
//!   1 for metals). Primitives without a material get [`Material::default`].
//! - **Camera**: the first camera met in a depth-first walk of the
//!   hierarchy: eye at the node's world origin, looking down its -Z with its
//!   +Y up. A perspective camera keeps `yfov`, `znear` and `zfar` (1000 when
//!   infinite); an orthographic one keeps `ymag` as its half height, `znear`
//!   and `zfar`. The aspect ratio (`aspectRatio`, `xmag`) is ignored: the
//!   image's decides. A scene without a camera gets
//!   [`super::Scene::framing_camera`].
//! - **Lights** (`KHR_lights_punctual`): directional lights travel along the
//!   node's world -Z; point and spot lights stand at the node's world origin
//!   with `range` defaulting to 100, spots shining down the node's -Z with
//!   their cone angles (defaults 0 and π/4; 0 ≤ inner < outer ≤ π/2). The
//!   colour is `color * scale(intensity)`, where `scale(i) = i` for
//!   `i <= 20` and `i / 683` above: values above 20 are taken to be physical
//!   photometric units (lux / candela, as Blender exports them with
//!   683 lm/W), which would otherwise blow typical scenes far out of range.
//! - `Scene::name` is the file stem; `ambient` is 0.05 grey.
//!
//! Every failure is an [`Error`] with a one-line reason, never a panic:
//! unreadable files, unparsable JSON/GLB, glTF validation errors, missing
//! buffers or images, accessors that read out of their buffer or disagree in
//! count, indices out of range, non-finite values, undecodable images, and
//! required extensions other than [`ALLOWED_REQUIRED_EXTENSIONS`].

use super::{tangents, Camera, Instance, Light, Material, Mesh, RgbaImage, Scene};
use crate::{Error, Result};
use glam::{Mat4, Vec3, Vec4};
use gltf::accessor::{DataType, Dimensions};
use gltf::json;
use gltf::mesh::{Mode, Semantic};
use rayon::prelude::*;
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Largest texture side kept as is; bigger images are downscaled to fit.
pub const MAX_TEXTURE_SIZE: u32 = 8192;

/// Extensions a file may list in `extensionsRequired` and still load. The last
/// two are accepted but not applied.
pub const ALLOWED_REQUIRED_EXTENSIONS: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_texture_transform",
];

/// Range of point lights that do not give one.
pub const DEFAULT_LIGHT_RANGE: f32 = 100.0;
/// Far plane of cameras with an infinite projection.
pub const DEFAULT_FAR: f32 = 1000.0;
/// Light intensities above this are taken to be photometric (lux, candela).
pub const PHOTOMETRIC_THRESHOLD: f32 = 20.0;
/// Divisor applied to photometric intensities (lumens per watt at 555 nm).
pub const LUMENS_PER_WATT: f32 = 683.0;

/// Accessors without a buffer view (all zeros, maybe sparse) may not ask for
/// more than this many bytes.
const MAX_ZERO_ACCESSOR_BYTES: usize = 1 << 30;

/// A decoded primitive and its glTF material index.
type Built = (Arc<Mesh>, Option<usize>);

/// The imported materials and the slot of each glTF material index among
/// them (`None`: the default material).
type Materials = (Vec<Material>, HashMap<Option<usize>, usize>);

/// Loads a `.gltf` or `.glb` file. See the module documentation for what is
/// imported and how.
pub fn load(path: &Path) -> Result<Scene> {
    let fail = |reason: String| Error::gltf(path, reason);
    let (document, blob) = parse(path)?;
    if document
        .extensions_used()
        .any(|e| e == "KHR_texture_transform")
    {
        log::warn!("{}: KHR_texture_transform is not applied", path.display());
    }

    let base = path.parent().unwrap_or(Path::new("."));
    let buffers = load_buffers(&document, base, blob).map_err(fail)?;
    let walk = walk_nodes(&document).map_err(fail)?;
    let primitives = decode_primitives(&document, &walk, &buffers).map_err(fail)?;
    let (materials, material_slot) = load_materials(&document, &primitives, &buffers, path)?;
    let instances = place_instances(&walk, &primitives, &material_slot);
    if instances.is_empty() {
        log::warn!("{}: no triangle meshes in the scene", path.display());
    }

    Ok(Scene {
        name: path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        instances,
        materials,
        camera: walk.camera,
        lights: walk.lights,
        ambient: Vec3::splat(0.05),
        shadow_light: true,
    })
}

/// Reads and parses the file, checks its required extensions and validates
/// it; returns the document and a GLB's binary chunk.
fn parse(path: &Path) -> Result<(gltf::Document, Option<Vec<u8>>)> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let fail = |reason: String| Error::gltf(path, reason);

    // The gltf crate subtracts the header size from a GLB's declared length
    // unchecked: a length under 12 overflows (a panic with overflow checks).
    if let Some(len) = bytes.strip_prefix(b"glTF").and_then(|b| b.get(4..8)) {
        let len = u32::from_le_bytes([len[0], len[1], len[2], len[3]]);
        if len < 12 {
            return Err(fail(format!(
                "cannot parse: GLB header declares {len} bytes, less than the 12-byte header"
            )));
        }
    }
    let gltf::Gltf { document, blob } = gltf::Gltf::from_slice_without_validation(&bytes)
        .map_err(|e| fail(format!("cannot parse: {e}")))?;
    drop(bytes);
    check_required_extensions(&document).map_err(fail)?;
    validate(&document).map_err(fail)?;
    Ok((document, blob))
}

/// Decodes every primitive of every mesh that some node draws, in parallel:
/// the triangle primitives of each glTF mesh by its index, in order.
fn decode_primitives(
    document: &gltf::Document,
    walk: &Walk,
    buffers: &[Vec<u8>],
) -> std::result::Result<HashMap<usize, Vec<Built>>, String> {
    let mesh_ids: BTreeSet<usize> = walk.draws.iter().map(|&(m, _)| m).collect();
    let jobs: Vec<(usize, usize)> = mesh_ids
        .iter()
        .filter_map(|&m| document.meshes().nth(m))
        .flat_map(|mesh| (0..mesh.primitives().count()).map(move |p| (mesh.index(), p)))
        .collect();
    let built: Vec<Option<Built>> = jobs
        .par_iter()
        .map(|&(m, p)| {
            let prim = document
                .meshes()
                .nth(m)
                .and_then(|mesh| mesh.primitives().nth(p))
                .ok_or_else(|| format!("mesh {m} primitive {p} is missing"))?;
            let mesh = build_primitive(&prim, buffers)
                .map_err(|e| format!("mesh {m} primitive {p}: {e}"))?;
            Ok(mesh.map(|mesh| (Arc::new(mesh), prim.material().index())))
        })
        .collect::<std::result::Result<_, String>>()?;
    let mut primitives: HashMap<usize, Vec<Built>> = HashMap::new();
    for (&(m, _), b) in jobs.iter().zip(built) {
        if let Some(b) = b {
            primitives.entry(m).or_default().push(b);
        }
    }
    Ok(primitives)
}

/// The materials the primitives use, in glTF order with the default one
/// last, and their slots.
fn load_materials(
    document: &gltf::Document,
    primitives: &HashMap<usize, Vec<Built>>,
    buffers: &[Vec<u8>],
    path: &Path,
) -> Result<Materials> {
    let fail = |reason: String| Error::gltf(path, reason);
    let used: BTreeSet<usize> = primitives
        .values()
        .flatten()
        .filter_map(|(_, mat)| *mat)
        .collect();
    let needs_default = primitives.values().flatten().any(|(_, mat)| mat.is_none());
    let images = decode_images(document, &used, buffers, path)?;
    let mut materials = Vec::new();
    let mut material_slot: HashMap<Option<usize>, usize> = HashMap::new();
    for &i in &used {
        let m = document
            .materials()
            .nth(i)
            .ok_or_else(|| fail(format!("material {i} is missing")))?;
        material_slot.insert(Some(i), materials.len());
        materials
            .push(convert_material(&m, &images).map_err(|e| fail(format!("material {i}: {e}")))?);
    }
    if needs_default {
        material_slot.insert(None, materials.len());
        materials.push(Material::default());
    }
    Ok((materials, material_slot))
}

/// Decodes the images that the materials `used` refer to, in parallel, once
/// each.
fn decode_images(
    document: &gltf::Document,
    used: &BTreeSet<usize>,
    buffers: &[Vec<u8>],
    path: &Path,
) -> Result<HashMap<usize, Arc<RgbaImage>>> {
    let base = path.parent().unwrap_or(Path::new("."));
    let mut image_ids = BTreeSet::new();
    for m in used.iter().filter_map(|&i| document.materials().nth(i)) {
        if let Some(info) = m.pbr_metallic_roughness().base_color_texture() {
            image_ids.insert(info.texture().source().index());
        }
        if let Some(n) = m.normal_texture() {
            image_ids.insert(n.texture().source().index());
        }
    }
    image_ids
        .par_iter()
        .map(|&i| {
            let img = document
                .images()
                .nth(i)
                .ok_or_else(|| Error::gltf(path, format!("image {i} is missing")))?;
            Ok((i, Arc::new(decode_image(&img, buffers, base, path)?)))
        })
        .collect()
}

/// An instance per primitive of every mesh a node draws, with the node's
/// transform.
fn place_instances(
    walk: &Walk,
    primitives: &HashMap<usize, Vec<Built>>,
    material_slot: &HashMap<Option<usize>, usize>,
) -> Vec<Instance> {
    let mut instances = Vec::new();
    for (m, world) in &walk.draws {
        for (mesh, mat) in primitives.get(m).into_iter().flatten() {
            instances.push(Instance {
                mesh: mesh.clone(),
                material: material_slot[mat],
                model_to_world: *world,
            });
        }
    }
    instances
}

fn check_required_extensions(doc: &gltf::Document) -> std::result::Result<(), String> {
    match doc
        .extensions_required()
        .find(|e| !ALLOWED_REQUIRED_EXTENSIONS.contains(e))
    {
        Some(ext) => Err(format!("unsupported required extension {ext}")),
        None => Ok(()),
    }
}

/// The gltf crate's validation, less its verdict on `extensionsRequired`
/// (which [`check_required_extensions`] makes with our own list).
fn validate(doc: &gltf::Document) -> std::result::Result<(), String> {
    use json::validation::{Checked, Validate};
    let root = doc.as_json();
    // gltf-json's validator indexes the POSITION accessor without checking it.
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            if let Some(a) = prim
                .attributes
                .get(&Checked::Valid(json::mesh::Semantic::Positions))
            {
                if a.value() >= root.accessors.len() {
                    return Err(format!(
                        "invalid glTF: meshes[{m}].primitives[{p}] POSITION refers to missing accessor {}",
                        a.value()
                    ));
                }
            }
        }
    }
    // Nor does it check images: `Image::source` unwraps a missing `uri`, and
    // a missing `mimeType` beside a `bufferView`.
    for (i, img) in root.images.iter().enumerate() {
        match (&img.uri, &img.buffer_view, &img.mime_type) {
            (None, None, _) => {
                return Err(format!(
                    "invalid glTF: images[{i}] has neither a uri nor a bufferView"
                ))
            }
            (None, Some(_), None) => {
                return Err(format!(
                    "invalid glTF: images[{i}] has a bufferView but no mimeType"
                ))
            }
            _ => {}
        }
    }
    let mut errors = Vec::new();
    // Any other panic inside the validator is reported, not propagated.
    let ran = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        root.validate(root, json::Path::new, &mut |path, error| {
            let path = path();
            if !path.as_str().starts_with("extensionsRequired") {
                errors.push(format!("{}: {error}", path.as_str()));
            }
        })
    }));
    if ran.is_err() {
        return Err("invalid glTF: the validator failed on this file".into());
    }
    match errors.len() {
        0 => Ok(()),
        1 => Err(format!("invalid glTF: {}", errors[0])),
        n => Err(format!("invalid glTF: {} (and {} more)", errors[0], n - 1)),
    }
}

fn load_buffers(
    doc: &gltf::Document,
    base: &Path,
    mut blob: Option<Vec<u8>>,
) -> std::result::Result<Vec<Vec<u8>>, String> {
    let mut out = Vec::new();
    for buffer in doc.buffers() {
        let i = buffer.index();
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                format!("buffer {i} refers to a GLB binary chunk that is missing")
            })?,
            gltf::buffer::Source::Uri(uri) => {
                read_uri(uri, base).map_err(|e| format!("buffer {i}: {e}"))?
            }
        };
        if data.len() < buffer.length() {
            return Err(format!(
                "buffer {i} has {} bytes but declares {}",
                data.len(),
                buffer.length()
            ));
        }
        out.push(data);
    }
    Ok(out)
}

/// Reads a `data:` URI, a `file:` URI or a path relative to `base`.
fn read_uri(uri: &str, base: &Path) -> std::result::Result<Vec<u8>, String> {
    if uri.starts_with("data:") {
        if !uri.contains(";base64,") {
            return Err("data URI is not base64".into());
        }
        return gltf::buffer::Data::from_source(gltf::buffer::Source::Uri(uri), None)
            .map(|d| d.0)
            .map_err(|e| format!("bad data URI: {e}"));
    }
    let file: PathBuf = if let Some(rest) = uri
        .strip_prefix("file://")
        .or_else(|| uri.strip_prefix("file:"))
    {
        PathBuf::from(percent_decode(rest)?)
    } else if uri.contains(':') {
        let scheme = uri.split(':').next().unwrap_or_default();
        return Err(format!("unsupported URI scheme {scheme:?}"));
    } else {
        base.join(percent_decode(uri)?)
    };
    std::fs::read(&file).map_err(|e| format!("cannot read {}: {e}", file.display()))
}

/// Decodes `%XX` escapes of a relative URI.
fn percent_decode(s: &str) -> std::result::Result<String, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = |c: u8| (c as char).to_digit(16);
        if b[i] == b'%' && i + 2 < b.len() {
            if let (Some(h), Some(l)) = (hex(b[i + 1]), hex(b[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8(out).map_err(|_| format!("URI {s:?} is not UTF-8 after decoding"))
}

/// What a walk of the node hierarchy found.
struct Walk {
    /// (glTF mesh index, model-to-world) per node with a mesh.
    draws: Vec<(usize, Mat4)>,
    camera: Option<Camera>,
    lights: Vec<Light>,
}

fn walk_nodes(doc: &gltf::Document) -> std::result::Result<Walk, String> {
    let node_count = doc.as_json().nodes.len();
    let roots: Vec<gltf::Node> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => {
            let mut is_child = vec![false; node_count];
            for node in doc.nodes() {
                for child in node.children() {
                    if let Some(c) = is_child.get_mut(child.index()) {
                        *c = true;
                    }
                }
            }
            doc.nodes().filter(|n| !is_child[n.index()]).collect()
        }
    };

    let json_lights = doc
        .as_json()
        .extensions
        .as_ref()
        .and_then(|e| e.khr_lights_punctual.as_ref())
        .map(|l| l.lights.as_slice())
        .unwrap_or_default();

    let mut walk = Walk {
        draws: Vec::new(),
        camera: None,
        lights: Vec::new(),
    };
    let mut visited = vec![false; node_count];
    // Depth-first, pre-order, children in order.
    let mut stack: Vec<(gltf::Node, Mat4)> = roots
        .into_iter()
        .rev()
        .map(|n| (n, Mat4::IDENTITY))
        .collect();
    while let Some((node, parent)) = stack.pop() {
        let i = node.index();
        if std::mem::replace(&mut visited[i], true) {
            log::warn!("node {i} is reached twice (not a tree); drawing it once");
            continue;
        }
        let local = Mat4::from_cols_array_2d(&node.transform().matrix());
        let world = parent * local;
        if !world.is_finite() {
            return Err(format!("node {i} has a non-finite transform"));
        }
        if let Some(mesh) = node.mesh() {
            walk.draws.push((mesh.index(), world));
        }
        if let (None, Some(cam)) = (&walk.camera, node.camera()) {
            walk.camera = make_camera(cam.projection(), world);
        }
        let light = doc
            .as_json()
            .nodes
            .get(i)
            .and_then(|n| n.extensions.as_ref())
            .and_then(|e| e.khr_lights_punctual.as_ref())
            .map(|l| l.light.value());
        if let Some(l) = light {
            let json = json_lights
                .get(l)
                .ok_or_else(|| format!("node {i} refers to missing light {l}"))?;
            walk.lights
                .push(make_light(json, world).map_err(|e| format!("light {l}: {e}"))?);
        }
        for child in node.children().collect::<Vec<_>>().into_iter().rev() {
            stack.push((child, world));
        }
    }
    Ok(walk)
}

/// A glTF camera at its node's world transform; `None` for an
/// orthographic one whose `ymag` is not positive and finite.
fn make_camera(projection: gltf::camera::Projection, world: Mat4) -> Option<Camera> {
    use gltf::camera::Projection;
    let eye = world.transform_point3(Vec3::ZERO);
    let forward = world
        .transform_vector3(Vec3::NEG_Z)
        .normalize_or(Vec3::NEG_Z);
    let up = world.transform_vector3(Vec3::Y).normalize_or(Vec3::Y);
    let (znear, zfar) = match &projection {
        Projection::Perspective(p) => (p.znear(), p.zfar()),
        Projection::Orthographic(o) => (o.znear(), Some(o.zfar())),
    };
    let near = Some(znear)
        .filter(|n| n.is_finite() && *n > 0.0)
        .unwrap_or(0.01);
    let far = zfar
        .filter(|f| f.is_finite() && *f > near)
        .unwrap_or(DEFAULT_FAR.max(near * 2.0));
    let base = Camera {
        eye,
        target: eye + forward,
        up,
        near,
        far,
        ..Camera::default()
    };
    match projection {
        Projection::Perspective(p) => Some(Camera {
            fov_y: Some(p.yfov())
                .filter(|f| f.is_finite() && *f > 0.0 && *f < std::f32::consts::PI)
                .unwrap_or(base.fov_y),
            ..base
        }),
        Projection::Orthographic(o) => {
            let h = o.ymag().abs();
            (h.is_finite() && h > 0.0).then_some(Camera {
                orthographic: Some(h),
                ..base
            })
        }
    }
}

/// Brings glTF light intensities into the renderer's range (see the module
/// documentation).
pub fn light_scale(intensity: f32) -> f32 {
    if intensity > PHOTOMETRIC_THRESHOLD {
        intensity / LUMENS_PER_WATT
    } else {
        intensity.max(0.0)
    }
}

fn make_light(
    l: &json::extensions::scene::khr_lights_punctual::Light,
    world: Mat4,
) -> std::result::Result<Light, String> {
    use json::extensions::scene::khr_lights_punctual::Type;
    use json::validation::Checked;
    let color = Vec3::from(l.color) * light_scale(l.intensity);
    if !color.is_finite() {
        return Err("non-finite colour or intensity".into());
    }
    match l.type_ {
        Checked::Valid(Type::Directional) => Ok(Light::Directional {
            direction: world
                .transform_vector3(Vec3::NEG_Z)
                .normalize_or(Vec3::NEG_Z),
            color,
        }),
        Checked::Valid(Type::Point) => Ok(Light::Point {
            position: world.transform_point3(Vec3::ZERO),
            color,
            range: light_range(l.range),
        }),
        Checked::Valid(Type::Spot) => {
            // glTF's defaults: inner 0, outer π/4; inner < outer ≤ π/2.
            let (inner, outer) = l
                .spot
                .as_ref()
                .map(|s| (s.inner_cone_angle, s.outer_cone_angle))
                .unwrap_or((0.0, std::f32::consts::FRAC_PI_4));
            if !(inner.is_finite()
                && outer.is_finite()
                && 0.0 <= inner
                && inner < outer
                && outer <= std::f32::consts::FRAC_PI_2)
            {
                return Err(format!(
                    "spot cone angles {inner}, {outer} are not 0 <= inner < outer <= pi/2"
                ));
            }
            Ok(Light::Spot {
                position: world.transform_point3(Vec3::ZERO),
                direction: world
                    .transform_vector3(Vec3::NEG_Z)
                    .normalize_or(Vec3::NEG_Z),
                color,
                range: light_range(l.range),
                inner_angle: inner,
                outer_angle: outer,
            })
        }
        Checked::Invalid => Err("invalid light type".into()),
    }
}

fn light_range(range: Option<f32>) -> f32 {
    range
        .filter(|r| r.is_finite() && *r > 0.0)
        .unwrap_or(DEFAULT_LIGHT_RANGE)
}

// ---------------------------------------------------------------------------
// Accessors. Read by hand (not with the gltf crate's reader, which asserts on
// malformed input), with every range checked.

/// Byte range of a buffer view.
fn view_bytes<'b>(
    view: &gltf::buffer::View,
    buffers: &'b [Vec<u8>],
) -> std::result::Result<&'b [u8], String> {
    let b = view.buffer().index();
    let buf = buffers
        .get(b)
        .ok_or_else(|| format!("buffer view {} refers to missing buffer {b}", view.index()))?;
    let start = view.offset();
    let end = start.checked_add(view.length());
    end.and_then(|end| buf.get(start..end)).ok_or_else(|| {
        format!(
            "buffer view {} (offset {start}, length {}) exceeds buffer {b} ({} bytes)",
            view.index(),
            view.length(),
            buf.len()
        )
    })
}

/// `count` elements of `elem` bytes at `offset`, `stride` apart, tightly packed.
fn gather(data: &[u8], offset: usize, stride: usize, elem: usize, count: usize) -> Option<Vec<u8>> {
    if count == 0 {
        return Some(Vec::new());
    }
    let end = stride
        .checked_mul(count - 1)?
        .checked_add(offset)?
        .checked_add(elem)?;
    if end > data.len() {
        return None;
    }
    if stride == elem {
        return Some(data[offset..end].to_vec());
    }
    let mut out = Vec::with_capacity(count * elem);
    for k in 0..count {
        let s = offset + k * stride;
        out.extend_from_slice(&data[s..s + elem]);
    }
    Some(out)
}

/// An accessor's elements, tightly packed, with sparse substitution applied.
fn accessor_bytes(
    acc: &gltf::Accessor,
    buffers: &[Vec<u8>],
) -> std::result::Result<Vec<u8>, String> {
    let i = acc.index();
    let count = acc.count();
    let elem = acc.size();
    if count == 0 {
        return Err(format!("accessor {i} is empty"));
    }
    let total = count
        .checked_mul(elem)
        .ok_or_else(|| format!("accessor {i} is too large"))?;
    let mut out = match acc.view() {
        Some(view) => {
            let data = view_bytes(&view, buffers)?;
            let stride = view.stride().unwrap_or(elem);
            if stride < elem {
                return Err(format!(
                    "accessor {i}: byte stride {stride} is below its element size {elem}"
                ));
            }
            gather(data, acc.offset(), stride, elem, count).ok_or_else(|| {
                format!(
                    "accessor {i} ({count} x {elem} bytes at offset {}, stride {stride}) reads past buffer view {} ({} bytes)",
                    acc.offset(),
                    view.index(),
                    data.len()
                )
            })?
        }
        None if total <= MAX_ZERO_ACCESSOR_BYTES => vec![0u8; total],
        None => return Err(format!("accessor {i} without a buffer view is too large")),
    };
    if let Some(sparse) = acc.sparse() {
        let n = sparse.count();
        let ind = sparse.indices();
        let isize = match ind.index_type() {
            gltf::accessor::sparse::IndexType::U8 => 1,
            gltf::accessor::sparse::IndexType::U16 => 2,
            gltf::accessor::sparse::IndexType::U32 => 4,
        };
        let bad = || format!("accessor {i}: sparse data reads past its buffer view");
        let idx = gather(
            view_bytes(&ind.view(), buffers)?,
            ind.offset(),
            isize,
            isize,
            n,
        )
        .ok_or_else(bad)?;
        let vals = sparse.values();
        let val = gather(
            view_bytes(&vals.view(), buffers)?,
            vals.offset(),
            elem,
            elem,
            n,
        )
        .ok_or_else(bad)?;
        for k in 0..n {
            let at = match isize {
                1 => idx[k] as usize,
                2 => u16::from_le_bytes([idx[2 * k], idx[2 * k + 1]]) as usize,
                _ => {
                    u32::from_le_bytes([idx[4 * k], idx[4 * k + 1], idx[4 * k + 2], idx[4 * k + 3]])
                        as usize
                }
            };
            if at >= count {
                return Err(format!(
                    "accessor {i}: sparse index {at} out of range for {count} elements"
                ));
            }
            out[at * elem..(at + 1) * elem].copy_from_slice(&val[k * elem..(k + 1) * elem]);
        }
    }
    Ok(out)
}

/// One component as f32, with glTF's normalisation of integer types.
fn component(b: &[u8], ty: DataType, normalized: bool) -> f32 {
    match ty {
        DataType::I8 => {
            let v = b[0] as i8 as f32;
            if normalized {
                (v / 127.0).max(-1.0)
            } else {
                v
            }
        }
        DataType::U8 => {
            let v = b[0] as f32;
            if normalized {
                v / 255.0
            } else {
                v
            }
        }
        DataType::I16 => {
            let v = i16::from_le_bytes([b[0], b[1]]) as f32;
            if normalized {
                (v / 32767.0).max(-1.0)
            } else {
                v
            }
        }
        DataType::U16 => {
            let v = u16::from_le_bytes([b[0], b[1]]) as f32;
            if normalized {
                v / 65535.0
            } else {
                v
            }
        }
        DataType::U32 => {
            let v = u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32;
            if normalized {
                v / u32::MAX as f32
            } else {
                v
            }
        }
        DataType::F32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
    }
}

/// Reads a VECn accessor as f32 arrays, rejecting non-finite values.
fn read_floats<const N: usize>(
    acc: &gltf::Accessor,
    buffers: &[Vec<u8>],
    what: &str,
) -> std::result::Result<Vec<[f32; N]>, String> {
    let dims = acc.dimensions();
    if dims.multiplicity() != N
        || matches!(dims, Dimensions::Mat2 | Dimensions::Mat3 | Dimensions::Mat4)
    {
        return Err(format!(
            "{what} accessor {} is {dims:?}, expected {N} components",
            acc.index()
        ));
    }
    let ty = acc.data_type();
    let cs = ty.size();
    let normalized = acc.normalized();
    let data = accessor_bytes(acc, buffers)?;
    let out: Vec<[f32; N]> = data
        .chunks_exact(cs * N)
        .map(|e| std::array::from_fn(|c| component(&e[c * cs..], ty, normalized)))
        .collect();
    if out.iter().flatten().any(|v| !v.is_finite()) {
        return Err(format!(
            "{what} accessor {} holds non-finite values",
            acc.index()
        ));
    }
    Ok(out)
}

fn read_indices(
    acc: &gltf::Accessor,
    buffers: &[Vec<u8>],
) -> std::result::Result<Vec<u32>, String> {
    let i = acc.index();
    if acc.dimensions() != Dimensions::Scalar {
        return Err(format!("index accessor {i} is not SCALAR"));
    }
    let ty = acc.data_type();
    let data = accessor_bytes(acc, buffers)?;
    Ok(match ty {
        DataType::U8 => data.iter().map(|&v| v as u32).collect(),
        DataType::U16 => data
            .chunks_exact(2)
            .map(|c| u16::from_le_bytes([c[0], c[1]]) as u32)
            .collect(),
        DataType::U32 => data
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect(),
        other => return Err(format!("index accessor {i} has component type {other:?}")),
    })
}

/// Builds one primitive's mesh; `None` for primitives that are skipped.
fn build_primitive(
    prim: &gltf::Primitive,
    buffers: &[Vec<u8>],
) -> std::result::Result<Option<Mesh>, String> {
    if prim.mode() != Mode::Triangles {
        log::warn!(
            "skipping a primitive of mode {:?} (only triangles are drawn)",
            prim.mode()
        );
        return Ok(None);
    }
    let pos = prim
        .get(&Semantic::Positions)
        .ok_or("no POSITION attribute")?;
    let positions = read_floats::<3>(&pos, buffers, "POSITION")?;
    let n = positions.len();
    if n > u32::MAX as usize {
        return Err(format!("{n} vertices are too many"));
    }
    let same_count = |acc: &gltf::Accessor, what: &str| {
        if acc.count() == n {
            Ok(())
        } else {
            Err(format!(
                "{what} has {} entries but POSITION has {n}",
                acc.count()
            ))
        }
    };

    let indices = match prim.indices() {
        Some(acc) => read_indices(&acc, buffers)?,
        None => (0..n as u32).collect(),
    };
    if indices.len() % 3 != 0 {
        return Err(format!(
            "{} indices is not a whole number of triangles",
            indices.len()
        ));
    }
    if let Some(&bad) = indices.iter().find(|&&i| i as usize >= n) {
        return Err(format!("index {bad} out of range for {n} vertices"));
    }

    let mut smooth: Option<Vec<[f32; 3]>> = None;
    let normals = match prim.get(&Semantic::Normals) {
        Some(acc) => {
            same_count(&acc, "NORMAL")?;
            let mut normals = read_floats::<3>(&acc, buffers, "NORMAL")?;
            for (v, nrm) in normals.iter_mut().enumerate() {
                match Vec3::from(*nrm).try_normalize() {
                    Some(u) => *nrm = u.into(),
                    // Zero normal: use the computed one for this vertex.
                    None => {
                        *nrm = smooth.get_or_insert_with(|| smooth_normals(&positions, &indices))[v]
                    }
                }
            }
            normals
        }
        None => smooth_normals(&positions, &indices),
    };
    let uvs = match prim.get(&Semantic::TexCoords(0)) {
        Some(acc) => {
            same_count(&acc, "TEXCOORD_0")?;
            read_floats::<2>(&acc, buffers, "TEXCOORD_0")?
        }
        None => vec![[0.0; 2]; n],
    };
    let supplied_tangents = match prim.get(&Semantic::Tangents) {
        Some(acc) => {
            same_count(&acc, "TANGENT")?;
            let t = read_floats::<4>(&acc, buffers, "TANGENT")?;
            Some(
                t.iter()
                    .zip(&normals)
                    .map(
                        |(t, nrm)| match Vec3::new(t[0], t[1], t[2]).try_normalize() {
                            Some(u) => [u.x, u.y, u.z, if t[3] < 0.0 { -1.0 } else { 1.0 }],
                            None => tangents::fallback(Vec3::from(*nrm).try_normalize()),
                        },
                    )
                    .collect(),
            )
        }
        None => None,
    };

    let mut mesh = Mesh {
        positions,
        normals,
        uvs,
        tangents: supplied_tangents.unwrap_or_default(),
        curvatures: Vec::new(),
        indices,
    };
    if mesh.tangents.is_empty() {
        tangents::generate(&mut mesh);
    }
    mesh.validate().map_err(|e| e.to_string())?;
    Ok(Some(mesh))
}

/// Smooth vertex normals: the area-weighted sum of the normals of the
/// triangles sharing each vertex; +Y where that sum vanishes.
fn smooth_normals(positions: &[[f32; 3]], indices: &[u32]) -> Vec<[f32; 3]> {
    let mut acc = vec![Vec3::ZERO; positions.len()];
    for tri in indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
        let (Some(&pa), Some(&pb), Some(&pc)) =
            (positions.get(a), positions.get(b), positions.get(c))
        else {
            continue;
        };
        let (pa, pb, pc) = (Vec3::from(pa), Vec3::from(pb), Vec3::from(pc));
        // |cross| is twice the area, so the sum is area-weighted.
        let n = (pb - pa).cross(pc - pa);
        if n.is_finite() {
            acc[a] += n;
            acc[b] += n;
            acc[c] += n;
        }
    }
    acc.into_iter()
        .map(|n| n.try_normalize().unwrap_or(Vec3::Y).into())
        .collect()
}

// ---------------------------------------------------------------------------
// Materials and images.

fn convert_material(
    m: &gltf::Material,
    images: &HashMap<usize, Arc<RgbaImage>>,
) -> std::result::Result<Material, String> {
    let pbr = m.pbr_metallic_roughness();
    let base_color = Vec4::from_array(pbr.base_color_factor());
    if !base_color.is_finite() {
        return Err("non-finite baseColorFactor".into());
    }
    let roughness = pbr.roughness_factor();
    let metallic = pbr.metallic_factor();
    if !roughness.is_finite() || !metallic.is_finite() {
        return Err("non-finite roughness or metallic factor".into());
    }
    let (shininess, specular) = blinn_phong_from_pbr(roughness, metallic);
    let tex = |t: gltf::Texture, set: u32, what: &str| {
        if set != 0 {
            log::warn!("{what} uses TEXCOORD_{set}; TEXCOORD_0 is used instead");
        }
        images.get(&t.source().index()).cloned()
    };
    let normal = m.normal_texture();
    let normal_scale = normal.as_ref().map(|n| n.scale()).unwrap_or(1.0);
    Ok(Material {
        name: m.name().unwrap_or_default().to_string(),
        base_color,
        base_color_texture: pbr
            .base_color_texture()
            .and_then(|i| tex(i.texture(), i.tex_coord(), "baseColorTexture")),
        normal_texture: normal.and_then(|n| tex(n.texture(), n.tex_coord(), "normalTexture")),
        normal_scale: if normal_scale.is_finite() {
            normal_scale
        } else {
            1.0
        },
        double_sided: m.double_sided(),
        shininess,
        specular,
        ..Material::default()
    })
}

/// Blinn-Phong `(shininess, specular)` from glTF's roughness and metallic
/// factors (see the module documentation).
pub fn blinn_phong_from_pbr(roughness: f32, metallic: f32) -> (f32, f32) {
    let r = roughness.clamp(0.0, 1.0);
    let shininess = if r > 0.0 {
        (2.0 / r.powi(4) - 2.0).clamp(2.0, 512.0)
    } else {
        512.0
    };
    (shininess, 0.04 + 0.96 * metallic.clamp(0.0, 1.0))
}

fn decode_image(
    img: &gltf::Image,
    buffers: &[Vec<u8>],
    base: &Path,
    gltf_path: &Path,
) -> Result<RgbaImage> {
    let i = img.index();
    let (bytes, source_path): (std::borrow::Cow<[u8]>, PathBuf) = match img.source() {
        gltf::image::Source::View { view, .. } => (
            view_bytes(&view, buffers)
                .map_err(|e| Error::gltf(gltf_path, format!("image {i}: {e}")))?
                .into(),
            gltf_path.to_path_buf(),
        ),
        gltf::image::Source::Uri { uri, .. } => {
            let bytes = read_uri(uri, base)
                .map_err(|e| Error::gltf(gltf_path, format!("image {i}: {e}")))?;
            let p = if uri.starts_with("data:") {
                gltf_path.to_path_buf()
            } else {
                percent_decode(uri)
                    .map(|u| base.join(u))
                    .unwrap_or_else(|_| gltf_path.to_path_buf())
            };
            (bytes.into(), p)
        }
    };
    let fail = |reason: String| Error::image(&source_path, format!("image {i}: {reason}"));
    let mut reader = image::ImageReader::new(std::io::Cursor::new(&bytes[..]))
        .with_guessed_format()
        .map_err(|e| fail(e.to_string()))?;
    if reader.format().is_none() {
        return Err(fail("unrecognised image format".into()));
    }
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(65536);
    limits.max_image_height = Some(65536);
    limits.max_alloc = Some(4 << 30);
    reader.limits(limits);
    let decoded = reader.decode().map_err(|e| fail(e.to_string()))?;
    let mut rgba = decoded.to_rgba8();
    drop(decoded);
    let (w, h) = rgba.dimensions();
    if w == 0 || h == 0 {
        return Err(fail("image is empty".into()));
    }
    if w > MAX_TEXTURE_SIZE || h > MAX_TEXTURE_SIZE {
        let s = MAX_TEXTURE_SIZE as f64 / w.max(h) as f64;
        let (nw, nh) = (
            ((w as f64 * s).round() as u32).clamp(1, MAX_TEXTURE_SIZE),
            ((h as f64 * s).round() as u32).clamp(1, MAX_TEXTURE_SIZE),
        );
        log::warn!(
            "{}: image {i} is {w}x{h}; downscaled to {nw}x{nh}",
            source_path.display()
        );
        rgba = image::imageops::resize(&rgba, nw, nh, image::imageops::FilterType::Triangle);
    }
    Ok(rgba)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::{json, Value};
    use std::sync::atomic::{AtomicUsize, Ordering};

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
            self.views.push(
                json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len()}),
            );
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
        let prim =
            json!({"attributes": {"POSITION": p, "NORMAL": n, "TEXCOORD_0": t}, "indices": i});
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
        doc["extensionsRequired"] =
            json!(["KHR_texture_transform", "KHR_materials_emissive_strength"]);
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
            ("truncated.gltf", b"{\"asset\": {\"vers".to_vec()),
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
        doc["cameras"] =
            json!([{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}]);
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
            Light::Directional { direction, color } => {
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
        doc["images"] =
            json!([{"uri": format!("data:image/png;base64,{}", b64(b"not a png at all"))}]);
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
        match std::env::var_os("TEXMAP_ASSETS") {
            None => {
                println!("skipped: TEXMAP_ASSETS not set");
                None
            }
            Some(dir) if !Path::new(&dir).is_dir() => {
                println!(
                    "skipped: TEXMAP_ASSETS folder {} missing",
                    Path::new(&dir).display()
                );
                None
            }
            Some(dir) => Some(PathBuf::from(dir)),
        }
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
        let gltf =
            load(&root.join("khronos/NormalTangentTest/glTF/NormalTangentTest.gltf")).unwrap();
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
}
