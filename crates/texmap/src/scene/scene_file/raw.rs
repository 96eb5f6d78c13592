//! The scene file as TOML gives it, before any check.

use serde::Deserialize;
use std::path::PathBuf;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScene {
    pub(super) name: Option<String>,
    pub(super) ambient: Option<Vec<f64>>,
    pub(super) camera: Option<RawCamera>,
    #[serde(default)]
    pub(super) light: Vec<RawLight>,
    #[serde(default)]
    pub(super) material: Vec<RawMaterial>,
    #[serde(default)]
    pub(super) object: Vec<RawObject>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCamera {
    pub(super) eye: Vec<f64>,
    pub(super) target: Vec<f64>,
    pub(super) fov_y_deg: Option<f64>,
    pub(super) near: Option<f64>,
    pub(super) far: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLight {
    pub(super) kind: String,
    pub(super) direction: Option<Vec<f64>>,
    pub(super) position: Option<Vec<f64>>,
    pub(super) target: Option<Vec<f64>>,
    pub(super) cone_deg: Option<f64>,
    pub(super) inner_cone_deg: Option<f64>,
    pub(super) range: Option<f64>,
    pub(super) color: Option<Vec<f64>>,
    pub(super) intensity: Option<f64>,
    pub(super) shadows: Option<bool>,
    /// A directional light's angular diameter, degrees.
    pub(super) size_deg: Option<f64>,
    /// A point or spot light's radius.
    pub(super) radius: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMaterial {
    pub(super) name: String,
    pub(super) color: Option<Vec<f64>>,
    pub(super) base_color: Option<PathBuf>,
    pub(super) normal_map: Option<PathBuf>,
    pub(super) height_map: Option<PathBuf>,
    pub(super) height_convention: Option<String>,
    pub(super) height_scale: Option<f64>,
    pub(super) normal_scale: Option<f64>,
    pub(super) roughness: Option<f64>,
    pub(super) metallic: Option<f64>,
    pub(super) uv_scale: Option<f64>,
    pub(super) double_sided: Option<bool>,
    pub(super) procedural: Option<String>,
    pub(super) texture_size: Option<i64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawObject {
    pub(super) mesh: String,
    pub(super) size: Option<Vec<f64>>,
    pub(super) translation: Option<Vec<f64>>,
    pub(super) rotation_deg: Option<Vec<f64>>,
    pub(super) scale: Option<Vec<f64>>,
    pub(super) material: Option<String>,
}
