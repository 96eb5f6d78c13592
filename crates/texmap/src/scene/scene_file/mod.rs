//! Scene files: a camera, lights, materials and objects in TOML.
//!
//! ```toml
//! name = "example"                 # optional; default: the file's stem
//! ambient = [0.08, 0.08, 0.08]     # optional linear RGB (default 0.08 grey)
//!
//! [camera]                         # optional; default: one that frames the scene
//! eye = [1.5, 1.5, 1.5]
//! target = [0.0, 0.0, 0.0]
//! fov_y_deg = 45.0                 # optional, in (0, 180); default 45
//! near = 0.05                      # optional, > 0; default from the eye's distance
//! far = 100.0                      # optional, > near; default past the whole scene
//!
//! [[light]]                        # any number; none: the renderer's default sun
//! kind = "point"                   # directional | point | spot
//! position = [2.0, 1.0, -1.1]      # point and spot
//! shadows = true
//!
//! [[material]]
//! name = "bricks"
//! base_color = "bricks_color.png"
//! normal_map = "bricks_normal.png"
//! height_map = "bricks_depth.png"
//! height_convention = "depth"
//! height_scale = 0.09
//! roughness = 0.4
//!
//! [[object]]
//! mesh = "cube"
//! size = [1.0, 1.0, 1.0]
//! translation = [0.0, 0.0, 0.0]
//! rotation_deg = [0.0, 30.0, 0.0]
//! material = "bricks"
//! ```
//!
//! Every field, with its default:
//!
//! - top level: `name`; `ambient`, 3 numbers >= 0 (0.08 each). Tables
//!   `camera`, and arrays of tables `light`, `material`, `object` (at least
//!   one object).
//! - `[camera]`: `eye` and `target` (required, distinct), `fov_y_deg` (45,
//!   the vertical field of view), `near` and `far` (default: `near` 1% of
//!   the eye's distance to the target, clamped to [0.001, 0.1]; `far` that
//!   distance plus twice the scene's diagonal, at least 100).
//! - `[[light]]`: `kind`; `color` (linear RGB >= 0, default white) and
//!   `intensity` (>= 0; `color × intensity` is the light's colour);
//!   `shadows` (default true).
//!   - `directional`: `direction`, the way the light travels (non-zero);
//!     default intensity 2.5.
//!   - `point`: `position`; `range` (> 0, default 100).
//!   - `spot`: `position`, `target` (distinct), `cone_deg` (the cone's
//!     half-angle, in (0, 90]), `inner_cone_deg` (full intensity inside it,
//!     in [0, cone_deg), default 0.8 × cone_deg), `range` (> 0, default 100).
//!
//!   The default intensity of a point or spot light is 2.5 times the square
//!   of its distance to the centre of the scene's bounds: the default sun's
//!   irradiance there. The renderer shadows the first light only: the first
//!   light with `shadows = true` is moved to the front, and
//!   [`Scene::shadow_light`] is false only when every light says
//!   `shadows = false`.
//! - `[[material]]`: `name` (required, unique). `color`, linear RGB or RGBA
//!   in [0, 1] (glTF's `baseColorFactor`, multiplied with the colour map;
//!   default white). Image files, relative to the scene file's folder and
//!   loaded by [`crate::image_io`]: `base_color` (sRGB), `normal_map`
//!   (tangent space, glTF convention: green = up in the image), `height_map`.
//!   `height_convention`: `height` (white is high, the default) or `depth`
//!   (white is deep), only with `height_map`. `height_scale`: world height of
//!   white (>= 0, default 0.05). `normal_scale` (default 1). `roughness` and
//!   `metallic` in [0, 1] give Blinn-Phong `shininess` and `specular` as
//!   glTF materials do ([`super::gltf_import::blinn_phong_from_pbr`]:
//!   `shininess = 2 / roughness⁴ − 2` clamped to [2, 512], `specular = 0.04
//!   + 0.96 × metallic`); without either the material keeps
//!   [`Material::default`]'s 32 and 0.3. `uv_scale` (> 0, default 1) repeats
//!   every texture. `double_sided` (default false).
//!   `procedural` generates textures in code ([`super::procedural`]), at
//!   `texture_size` texels a side (4 to 2048, default 512): `bricks` (the
//!   `wall` scene's colour and height maps), `shapes` (the `shapes` scene's
//!   height field on a checker), `checker` (colour only) or `tiles` (grey
//!   tiles, colour only). Files given beside it replace the generated map of
//!   the same kind. A material with a height map and no normal map gets one
//!   baked from the height map with the built-in scenes' scale
//!   ([`Scene::bake_normal_map`]), so `normal` and `pom` agree.
//! - `[[object]]`: `mesh` (required): `cube`, `plane` (horizontal, facing
//!   +Y), `sphere`, or a `.gltf`/`.glb` path relative to the scene file.
//!   `size`: cube `[x, y, z]` (default 1 each), plane `[x, z]` (default 1
//!   each), sphere `[radius]` (default 0.5); not for glTF meshes. Every
//!   primitive maps each face to UVs 0..1, with MikkTSpace tangents.
//!   `translation` (default 0), `rotation_deg` (degrees about the world X,
//!   then Y, then Z axes: R = Rz·Ry·Rx; default 0) and `scale` (`[s]` or
//!   `[x, y, z]`, > 0, default 1) place it. `material`: a `[[material]]`'s
//!   name; a primitive without one gets [`Material::default`], a glTF mesh
//!   without one keeps its own materials (its cameras and lights are not
//!   used).
//!
//! Lengths, positions and sizes must be finite and at most 1e6 in magnitude.
//! Every error is one line naming the file, the entry (`light 2`, counted
//! from 1 in file order) and the field; unknown fields are errors, and TOML
//! syntax errors carry the line and column.

mod lights;
mod limits;
mod loader;
mod materials;
mod objects;
mod raw;

pub use limits::*;

use super::Scene;
use crate::{Error, Result};
use loader::{one_line, Loader};
use raw::RawScene;
use std::collections::HashMap;
use std::path::Path;

/// Loads a scene file. See the module documentation for the format.
pub fn load(path: &Path) -> Result<Scene> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let text = std::str::from_utf8(&bytes)
        .map_err(|e| Error::scene_file(path, format!("not UTF-8 text: {e}")))?;
    let raw: RawScene =
        toml::from_str(text).map_err(|e| Error::scene_file(path, toml_error(text, &e)))?;
    Loader {
        path,
        base: path.parent().unwrap_or(Path::new("")),
        images: HashMap::new(),
        heights: HashMap::new(),
    }
    .build(raw)
}

/// A TOML error on one line: "line L, column C: message".
fn toml_error(text: &str, e: &toml::de::Error) -> String {
    let msg = one_line(e.message());
    match e.span() {
        Some(span) => {
            let at = span.start.min(text.len());
            let at = (0..=at)
                .rev()
                .find(|&i| text.is_char_boundary(i))
                .unwrap_or(0);
            let before = &text[..at];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: {msg}")
        }
        None => msg,
    }
}
