//! What a surface technique is, as data: its name, source, needs and
//! parameters. The renderer builds shaders and bind groups from it; the
//! command line, `info`, the gallery and the evaluations list techniques and
//! flags from it.

use super::SurfaceParams;
use crate::about::About;

/// One surface-detail technique.
#[derive(Debug)]
pub struct SurfaceDescriptor {
    /// Name, description, citation, cost and artifacts.
    pub about: About,
    /// WGSL defining `entry`, a function `(SurfaceInput) -> SurfaceOutput`.
    /// It is composed as the module `texmap::technique` and imports what it
    /// uses: the forward bindings (`texmap::forward_bindings`), the surface
    /// API (`texmap::surface_api`: `height_at`, `detail_normal`, …), the
    /// march helpers (`texmap::surface_march`: `linear_march`, …) and each
    /// baked map `m` of [`Needs::baked_maps`] as `texmap::baked_maps::m_tex`.
    pub wgsl: &'static str,
    pub entry: &'static str,
    pub needs: Needs,
    /// Whether it casts rays into the height field (and so moves the point
    /// seen below the polygon, and may write its depth or leave a pixel
    /// uncovered). One that does not must do neither: with
    /// `RenderSettings::depth_prepass` the renderer draws its frames' depth
    /// first and then shades only the nearest surface.
    pub displaces: bool,
    /// Whether it computes self-shadowing (scored by `eval surface`).
    pub self_shadows: bool,
    /// The parameters it reads.
    pub params: &'static [&'static Param],
}

/// How a technique uses one of the material's maps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapUse {
    Unused,
    /// Read where the material has it; the technique falls back without.
    Optional,
    /// A material without it cannot be drawn with this technique.
    Required,
}

/// A map baked from the height field (horizon, basis, cone maps) that a
/// technique reads. It is bound beside the material's own maps, named
/// `<name>_tex` in WGSL, and looked up in [`crate::scene::Material::baked`].
#[derive(Debug, PartialEq, Eq)]
pub struct BakedMap {
    pub name: &'static str,
    pub doc: &'static str,
    /// How the map is baked from a material's height field when the
    /// material lacks it ([`crate::surface::at_load`]); `None` for a map only
    /// its maker can supply.
    pub baker: Option<&'static Baker>,
}

/// Bakes a family of maps (a horizon map's two RGBA halves and its basis
/// textures, say) from one height field.
pub struct Baker {
    /// Names the bake in progress messages and cache keys.
    pub name: &'static str,
    /// Bumped when the output changes, so cached bakes are not reused.
    pub version: u32,
    /// Heights (white = high), the height of 1.0 in map widths, and a
    /// progress callback; returns every map of the family by name.
    pub bake: BakeFn,
}

/// See [`Baker::bake`].
pub type BakeFn = fn(
    &crate::scene::HeightMap,
    f32,
    Option<crate::bake::normal::Progress>,
) -> crate::Result<Vec<(&'static str, crate::scene::RgbaImage)>>;

impl std::fmt::Debug for Baker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Baker({} v{})", self.name, self.version)
    }
}

impl PartialEq for Baker {
    fn eq(&self, other: &Self) -> bool {
        (self.name, self.version) == (other.name, other.version)
    }
}

impl Eq for Baker {}

/// The first material binding (group 2) of a technique's baked maps, in
/// the order of [`Needs::baked_maps`]; bindings 0 to 4 are the material's
/// uniform, base colour, normal and height maps and sampler.
pub const FIRST_BAKED_BINDING: u32 = 5;

/// Per-vertex data a technique reads. Every pass uses one vertex layout
/// (`render::vertex`), so every mesh carries all of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VertexAttribute {
    Position,
    Normal,
    Uv,
    /// MikkTSpace tangent with handedness in w (generated where missing).
    Tangent,
    /// Quadric (a, b) of curved relief mapping (fitted where missing).
    Curvature,
}

/// What a technique needs from the material and the scene.
#[derive(Debug)]
pub struct Needs {
    pub height_map: MapUse,
    pub normal_map: MapUse,
    /// Maps a material must carry in [`crate::scene::Material::baked`].
    pub baked_maps: &'static [&'static BakedMap],
    pub vertex_attributes: &'static [VertexAttribute],
    /// Whether it only works under a directional light.
    pub directional_light: bool,
}

impl Needs {
    /// Vertex attributes every technique reads.
    pub const BASIC_VERTEX: &'static [VertexAttribute] = &[
        VertexAttribute::Position,
        VertexAttribute::Normal,
        VertexAttribute::Uv,
        VertexAttribute::Tangent,
    ];

    /// Needs of a technique that reads the given height and normal maps.
    pub const fn maps(height_map: MapUse, normal_map: MapUse) -> Needs {
        Needs {
            height_map,
            normal_map,
            baked_maps: &[],
            vertex_attributes: Self::BASIC_VERTEX,
            directional_light: false,
        }
    }
}

/// A parameter's type and range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamKind {
    /// An integer in `min..=max`.
    U32 { min: u32, max: u32 },
    /// A finite number in [`min`, `max`].
    F32 { min: f32, max: f32 },
    /// On or off; on the command line `--NAME` when the default is off and
    /// `--no-NAME` when it is on.
    Bool,
}

pub use crate::param_value::ParamValue;

/// One parameter of [`SurfaceParams`], with its accessors.
pub struct Param {
    /// Kebab-case name, also the command-line flag.
    pub name: &'static str,
    pub doc: &'static str,
    pub kind: ParamKind,
    pub get: fn(&SurfaceParams) -> ParamValue,
    pub set: fn(&mut SurfaceParams, ParamValue),
}

impl std::fmt::Debug for Param {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Param")
            .field("name", &self.name)
            .field("kind", &self.kind)
            .finish()
    }
}

impl Param {
    /// The value in [`SurfaceParams::default`].
    pub fn default_value(&self) -> ParamValue {
        (self.get)(&SurfaceParams::default())
    }

    /// The command-line flag: `NAME`, or `no-NAME` for a switch that is on
    /// by default.
    pub fn flag(&self) -> String {
        match (self.kind, self.default_value()) {
            (ParamKind::Bool, ParamValue::Bool(true)) => format!("no-{}", self.name),
            _ => self.name.to_string(),
        }
    }

    /// Whether `v` has this parameter's type and lies in its range.
    pub fn check(&self, v: ParamValue) -> std::result::Result<(), String> {
        match (self.kind, v) {
            (ParamKind::U32 { min, max }, ParamValue::U32(x)) if (min..=max).contains(&x) => Ok(()),
            (ParamKind::U32 { min, max }, ParamValue::U32(x)) => {
                Err(format!("{x} must be in {min}..={max}"))
            }
            (ParamKind::F32 { min, max }, ParamValue::F32(x))
                if x.is_finite() && x >= min && x <= max =>
            {
                Ok(())
            }
            (ParamKind::F32 { min, max }, ParamValue::F32(x)) => {
                Err(format!("{x} must be in [{min}, {max}]"))
            }
            (ParamKind::Bool, ParamValue::Bool(_)) => Ok(()),
            (kind, v) => Err(format!("{v} is not of type {kind:?}")),
        }
    }

    /// A JSON description for `info --json` and tools.
    pub fn to_json(&self) -> serde_json::Value {
        let (kind, min, max) = match self.kind {
            ParamKind::U32 { min, max } => ("u32", Some(min as f64), Some(max as f64)),
            ParamKind::F32 { min, max } => ("f32", Some(min as f64), Some(max as f64)),
            ParamKind::Bool => ("bool", None, None),
        };
        let default = match self.default_value() {
            ParamValue::U32(v) => serde_json::json!(v),
            ParamValue::F32(v) => serde_json::json!(v),
            ParamValue::Bool(v) => serde_json::json!(v),
        };
        serde_json::json!({
            "name": self.name, "flag": format!("--{}", self.flag()), "type": kind,
            "default": default, "min": min, "max": max, "doc": self.doc,
        })
    }
}

impl SurfaceDescriptor {
    /// A JSON description for `info --json` and tools.
    pub fn to_json(&self) -> serde_json::Value {
        let map_use = |u: MapUse| format!("{u:?}").to_lowercase();
        let mut m = self.about.to_json();
        m.extend(serde_json::json!({
            "displaces": self.displaces,
            "self_shadows": self.self_shadows,
            "needs": {
                "height_map": map_use(self.needs.height_map),
                "normal_map": map_use(self.needs.normal_map),
                "baked_maps": self.needs.baked_maps.iter().map(|m| m.name).collect::<Vec<_>>(),
                "vertex_attributes": self.needs.vertex_attributes.iter().map(|a| format!("{a:?}").to_lowercase()).collect::<Vec<_>>(),
                "directional_light": self.needs.directional_light,
            },
            "params": self.params.iter().map(|p| p.name).collect::<Vec<_>>(),
        }).as_object().cloned().unwrap_or_default());
        serde_json::Value::Object(m)
    }
}
