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
//!
//! [`tangents::generate`]: super::tangents::generate
//! [`Material::default`]: super::Material::default

use super::{Instance, Scene};
use crate::{Error, Result};
use glam::Vec3;
use gltf::json;
use std::collections::HashMap;
use std::path::Path;

mod buffers;
mod materials;
mod nodes;
mod primitives;
#[cfg(test)]
mod tests;

use buffers::load_buffers;
pub use materials::blinn_phong_from_pbr;
use materials::load_materials;
pub use nodes::light_scale;
use nodes::{walk_nodes, Walk};
use primitives::{decode_primitives, Built};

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
