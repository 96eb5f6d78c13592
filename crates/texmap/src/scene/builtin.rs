//! Built-in procedural scenes.
//!
//! | name | what |
//! |---|---|
//! | `wall` | the survey's stone wall: a 2 m brick quad with height and normal maps, grazing light |
//! | `shapes` | a flat quad carrying a pyramid and a hemisphere as a height map (the survey's Fig. 4) |
//! | `shapes-geometry` | the same shapes as tessellated geometry: the reference for `shapes` |
//! | `city` | a 4 km ground with ~500 buildings and pillars from 1 m to 1 km: shadow maps |
//! | `sphere` | the brick material on a UV sphere |
//! | `torus` | the brick material on a torus |
//!
//! Surface scenes bake their normal map from the same height map they carry,
//! with the bake scale set from the world size of one UV unit, so bump,
//! normal and parallax mapping all describe the same surface.

use super::procedural;
use super::{
    Camera, HeightConvention, HeightMap, Instance, Light, Material, Mesh, RgbaImage, Scene,
};
use crate::bake::normal::height_to_normal_map;
use crate::{Error, Result};
use glam::{Mat4, Vec2, Vec3, Vec4};
use std::f32::consts::TAU;
use std::sync::Arc;

/// Parameters shared by the built-in scenes.
#[derive(Clone, Debug)]
pub struct BuiltinParams {
    /// Height scale override (world units); None = the scene's default.
    pub height_scale: Option<f32>,
    /// Sun elevation above the horizon and azimuth, degrees (used by `city`).
    pub sun_elevation_deg: f32,
    pub sun_azimuth_deg: f32,
    /// Resolution of generated textures (square).
    pub texture_size: u32,
}

impl Default for BuiltinParams {
    fn default() -> Self {
        BuiltinParams {
            height_scale: None,
            sun_elevation_deg: 30.0,
            sun_azimuth_deg: 40.0,
            texture_size: 512,
        }
    }
}

/// The scenes available by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BuiltinScene {
    Wall,
    Shapes,
    ShapesGeometry,
    City,
    Sphere,
    Torus,
    Poles,
}

/// World size of the wall and shapes quads (metres, square).
const QUAD_SIZE: f32 = 2.0;
/// Default height scales (world units of a white texel).
const WALL_HEIGHT_SCALE: f32 = 0.06;
const SHAPES_HEIGHT_SCALE: f32 = 0.25;
const SPHERE_HEIGHT_SCALE: f32 = 0.05;
const TORUS_HEIGHT_SCALE: f32 = 0.04;
/// Brick texture repeats on the sphere (u, v): 2π·1 m / 4 = π·1 m / 2, so
/// bricks keep their proportions at the equator.
const SPHERE_UV_REPEAT: Vec2 = Vec2::new(4.0, 2.0);
/// Brick texture repeats on the torus (u, v): 2π·1 m / 5 = 2π·0.4 m / 2 along
/// the tube's centre circle.
const TORUS_UV_REPEAT: Vec2 = Vec2::new(5.0, 2.0);
const SPHERE_RADIUS: f32 = 1.0;
const TORUS_MAJOR: f32 = 1.0;
const TORUS_MINOR: f32 = 0.4;
/// Light intensity of every built-in scene's directional light.
const SUN_INTENSITY: f32 = 2.8;

/// City camera: eye and target.
const CITY_EYE: Vec3 = Vec3::new(0.0, 1.7, 0.0);
const CITY_TARGET: Vec3 = Vec3::new(0.0, 1.5, -100.0);
/// Side of the city's square ground (metres).
const CITY_GROUND: f32 = 4000.0;

impl BuiltinScene {
    /// Every scene, in gallery order.
    pub const ALL: [BuiltinScene; 7] = [
        BuiltinScene::Wall,
        BuiltinScene::Shapes,
        BuiltinScene::ShapesGeometry,
        BuiltinScene::City,
        BuiltinScene::Sphere,
        BuiltinScene::Torus,
        BuiltinScene::Poles,
    ];

    /// The scene's name on the command line and in `Scene::name`.
    pub fn name(&self) -> &'static str {
        match self {
            BuiltinScene::Wall => "wall",
            BuiltinScene::Shapes => "shapes",
            BuiltinScene::ShapesGeometry => "shapes-geometry",
            BuiltinScene::City => "city",
            BuiltinScene::Sphere => "sphere",
            BuiltinScene::Torus => "torus",
            BuiltinScene::Poles => super::poles::NAME,
        }
    }

    /// The scene with this name (exact, lower case).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// One line on what the scene shows.
    pub fn description(&self) -> &'static str {
        match self {
            BuiltinScene::Wall => {
                "2 m brick wall with height and normal maps under a grazing light (the survey's stone wall)"
            }
            BuiltinScene::Shapes => {
                "flat 2 m quad whose height map holds a pyramid and a hemisphere (the survey's Fig. 4)"
            }
            BuiltinScene::ShapesGeometry => {
                "the shapes height field as real tessellated geometry: the reference for `shapes`"
            }
            BuiltinScene::City => {
                "4 km ground with ~500 buildings and pillars from 1 m to 1 km under a sun: shadow mapping"
            }
            BuiltinScene::Sphere => "the brick material on a UV sphere of radius 1 m",
            BuiltinScene::Torus => "the brick material on a torus (radii 1 m and 0.4 m)",
            BuiltinScene::Poles => {
                "posts 1.5 m to 4 m tall over a plane under a 1.5° sun: soft shadows whose penumbra grows with height"
            }
        }
    }

    /// Whether the scene shows anything without shadows: `poles`, seen
    /// straight down, is a white plane and white post tops until the posts
    /// cast shadows.
    pub fn needs_shadows_to_be_seen(&self) -> bool {
        matches!(self, BuiltinScene::Poles)
    }

    /// The scene's default height scale (world units of a white texel); 0 for
    /// scenes without height maps.
    pub fn default_height_scale(&self) -> f32 {
        match self {
            BuiltinScene::Wall => WALL_HEIGHT_SCALE,
            BuiltinScene::Shapes | BuiltinScene::ShapesGeometry => SHAPES_HEIGHT_SCALE,
            BuiltinScene::City | BuiltinScene::Poles => 0.0,
            BuiltinScene::Sphere => SPHERE_HEIGHT_SCALE,
            BuiltinScene::Torus => TORUS_HEIGHT_SCALE,
        }
    }

    /// Builds the scene. Deterministic: the same parameters give the same scene.
    pub fn build(self, params: &BuiltinParams) -> Scene {
        let size = params.texture_size.max(4);
        let height_scale = params.height_scale.unwrap_or(self.default_height_scale());
        let mut scene = match self {
            BuiltinScene::Wall => wall(size, height_scale),
            BuiltinScene::Shapes => shapes(size, height_scale),
            BuiltinScene::ShapesGeometry => shapes_geometry(size, height_scale),
            BuiltinScene::City => city(size, params),
            BuiltinScene::Poles => super::poles::poles(),
            BuiltinScene::Sphere => brick_object(
                procedural::uv_sphere(
                    SPHERE_RADIUS,
                    procedural::SPHERE_SEGMENTS,
                    procedural::SPHERE_RINGS,
                ),
                SPHERE_UV_REPEAT,
                TAU * SPHERE_RADIUS / SPHERE_UV_REPEAT.x,
                size,
                height_scale,
                Camera::look_at(Vec3::new(0.0, 0.4, 3.2), Vec3::ZERO),
            ),
            BuiltinScene::Torus => brick_object(
                procedural::torus(TORUS_MAJOR, TORUS_MINOR, 128, 48),
                TORUS_UV_REPEAT,
                TAU * TORUS_MAJOR / TORUS_UV_REPEAT.x,
                size,
                height_scale,
                Camera::look_at(Vec3::new(0.0, 2.0, 3.4), Vec3::ZERO),
            ),
        };
        scene.name = self.name().to_string();
        scene
    }
}

impl BuiltinScene {
    /// The scene's relief as true geometry, the reference for curved
    /// silhouettes and for the viewer's live UV error, with a material
    /// without height map. `sphere` and `torus`: the same surface
    /// tessellated `detail` times more finely in each direction, every
    /// vertex moved along its normal by (h − 1) × the height scale (so the
    /// top of the relief stays on the surface). `wall` and `shapes`: the
    /// quad as a grid with a vertex per texel corner, lowered by the height
    /// scale as in `shapes-geometry` (`detail` is not used). `None` for the
    /// other scenes.
    pub fn displaced_geometry(self, params: &BuiltinParams, detail: u32) -> Option<Scene> {
        if matches!(self, BuiltinScene::Wall | BuiltinScene::Shapes) {
            return self.displaced_quad(params);
        }
        let detail = detail.max(1);
        let (mut mesh, uv_repeat) = match self {
            BuiltinScene::Sphere => (
                procedural::uv_sphere(
                    SPHERE_RADIUS,
                    procedural::SPHERE_SEGMENTS * detail,
                    procedural::SPHERE_RINGS * detail,
                ),
                SPHERE_UV_REPEAT,
            ),
            BuiltinScene::Torus => (
                procedural::torus(TORUS_MAJOR, TORUS_MINOR, 128 * detail, 48 * detail),
                TORUS_UV_REPEAT,
            ),
            _ => return None,
        };
        let mut scene = self.build(params);
        let material = &mut scene.materials[0];
        let height = material.height_map.take()?;
        let scale = material.height_scale;
        material.normal_texture = None;
        for i in 0..mesh.positions.len() {
            let uv = &mut mesh.uvs[i];
            uv[0] *= uv_repeat.x;
            uv[1] *= uv_repeat.y;
            let h = height.sample_bilinear(uv[0], uv[1]);
            let n = Vec3::from(mesh.normals[i]);
            let p = Vec3::from(mesh.positions[i]) + n * (h - 1.0) * scale;
            mesh.positions[i] = p.into();
        }
        scene.instances[0].mesh = Arc::new(mesh);
        scene.name = format!("{} (displaced geometry)", self.name());
        Some(scene)
    }

    /// [`BuiltinScene::displaced_geometry`] of `wall` and `shapes`.
    fn displaced_quad(self, params: &BuiltinParams) -> Option<Scene> {
        let mut scene = self.build(params);
        let material = &mut scene.materials[0];
        let heights = material
            .height_map
            .take()?
            .to_heights(material.height_convention);
        let scale = material.height_scale;
        material.height_scale = 0.0;
        material.normal_texture = None;
        let mesh = procedural::displaced_grid(&heights, QUAD_SIZE, QUAD_SIZE, scale);
        let inst = &mut scene.instances[0];
        inst.mesh = Arc::new(mesh);
        // Along the quad's own normal (+Z in model space).
        inst.model_to_world *= glam::Mat4::from_translation(Vec3::new(0.0, 0.0, -scale));
        scene.name = format!("{} (displaced geometry)", self.name());
        Some(scene)
    }
}

impl std::fmt::Display for BuiltinScene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for BuiltinScene {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        BuiltinScene::from_name(s).ok_or_else(|| {
            let names: Vec<&str> = BuiltinScene::ALL.iter().map(|b| b.name()).collect();
            Error::param(
                "scene",
                format!(
                    "unknown built-in scene '{s}'; valid names: {}",
                    names.join(", ")
                ),
            )
        })
    }
}

// ---------------------------------------------------------------------------
// Scene builders
// ---------------------------------------------------------------------------

fn instance(mesh: Mesh, material: usize) -> Instance {
    Instance {
        mesh: Arc::new(mesh),
        material,
        model_to_world: Mat4::IDENTITY,
    }
}

/// A material with a colour map and (optionally) a height map plus the normal
/// map baked from it. `world_per_uv` is the world size of one UV unit, which
/// converts `height_scale` (world units) into the baker's scale (UV units).
fn surface_material(
    name: &str,
    color: RgbaImage,
    height: Option<HeightMap>,
    height_scale: f32,
    world_per_uv: f32,
) -> Material {
    let normal = height
        .as_ref()
        .map(|h| Arc::new(height_to_normal_map(h, height_scale / world_per_uv, None)));
    Material {
        name: name.to_string(),
        base_color_texture: Some(Arc::new(color)),
        normal_texture: normal,
        height_map: height.map(Arc::new),
        height_convention: HeightConvention::Height,
        height_scale,
        specular: 0.2,
        shininess: 24.0,
        ..Material::default()
    }
}

fn wall(size: u32, height_scale: f32) -> Scene {
    let (height, color) = procedural::brick_wall(size);
    let material = Material {
        specular: 0.15,
        ..surface_material("brick", color, Some(height), height_scale, QUAD_SIZE)
    };
    Scene {
        instances: vec![instance(procedural::quad(QUAD_SIZE, QUAD_SIZE, 1.0), 0)],
        materials: vec![material],
        camera: Some(
            Camera::look_at(Vec3::new(0.0, 0.3, 2.6), Vec3::ZERO)
                .with_fov_deg(45.0)
                .with_depth_range(0.05, 50.0),
        ),
        // About 20° above the wall's plane, from the upper left.
        lights: vec![Light::sun(Vec3::new(0.9, -0.25, -0.35), SUN_INTENSITY)],
        ambient: Vec3::splat(0.08),
        ..Scene::default()
    }
}

/// Camera, light and ambient shared by `shapes` and `shapes-geometry`.
fn shapes_view(mut scene: Scene) -> Scene {
    scene.camera = Some(
        Camera::look_at(Vec3::new(0.0, -1.2, 2.2), Vec3::ZERO)
            .with_fov_deg(45.0)
            .with_depth_range(0.05, 50.0),
    );
    scene.lights = vec![Light::sun(Vec3::new(0.5, -0.5, -0.7), SUN_INTENSITY)];
    scene.ambient = Vec3::splat(0.1);
    scene
}

/// Checker cells across the shapes quad.
const SHAPES_CHECKER_CELLS: u32 = 16;

fn shapes(size: u32, height_scale: f32) -> Scene {
    let material = surface_material(
        "shapes",
        procedural::checker(size, SHAPES_CHECKER_CELLS),
        Some(procedural::shapes_height(size)),
        height_scale,
        QUAD_SIZE,
    );
    shapes_view(Scene {
        instances: vec![instance(procedural::quad(QUAD_SIZE, QUAD_SIZE, 1.0), 0)],
        materials: vec![material],
        ..Scene::default()
    })
}

fn shapes_geometry(size: u32, height_scale: f32) -> Scene {
    let heights = procedural::shapes_height(size);
    let mesh = procedural::displaced_grid(&heights, QUAD_SIZE, QUAD_SIZE, height_scale);
    let mut material = surface_material(
        "shapes-geometry",
        procedural::checker(size, SHAPES_CHECKER_CELLS),
        None,
        height_scale,
        QUAD_SIZE,
    );
    material.height_scale = 0.0;
    // The height-field techniques treat the polygon as the top of the relief
    // (height 1) and carve below it; the geometry is lowered to match.
    let mut sunk = instance(mesh, 0);
    sunk.model_to_world = glam::Mat4::from_translation(glam::Vec3::new(0.0, 0.0, -height_scale));
    shapes_view(Scene {
        instances: vec![sunk],
        materials: vec![material],
        ..Scene::default()
    })
}

/// The brick material on `mesh` (UVs 0..1, scaled here by `uv_repeat`).
fn brick_object(
    mut mesh: Mesh,
    uv_repeat: Vec2,
    world_per_uv: f32,
    size: u32,
    height_scale: f32,
    camera: Camera,
) -> Scene {
    for uv in &mut mesh.uvs {
        uv[0] *= uv_repeat.x;
        uv[1] *= uv_repeat.y;
    }
    let (height, color) = procedural::brick_wall(size);
    let material = surface_material("brick", color, Some(height), height_scale, world_per_uv);
    Scene {
        instances: vec![instance(mesh, 0)],
        materials: vec![material],
        camera: Some(camera.with_fov_deg(45.0).with_depth_range(0.05, 50.0)),
        lights: vec![Light::sun(Vec3::new(0.6, -0.6, -0.5), SUN_INTENSITY)],
        ambient: Vec3::splat(0.08),
        ..Scene::default()
    }
}

// ---------------------------------------------------------------------------
// City
// ---------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq)]
enum CityKind {
    /// A box building with this full size (x, height, z).
    Building(Vec3),
    /// A cylinder pillar with this radius and height.
    Pillar { radius: f32, height: f32 },
}

/// One object standing on the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
struct CityObject {
    kind: CityKind,
    /// Centre of the footprint on the ground (y = 0).
    position: Vec3,
    /// Rotation about +Y, radians.
    yaw: f32,
}

impl CityObject {
    /// Radius of a circle around `position` that holds the footprint.
    fn footprint_radius(&self) -> f32 {
        match self.kind {
            CityKind::Building(s) => Vec2::new(s.x, s.z).length() * 0.5,
            CityKind::Pillar { radius, .. } => radius,
        }
    }
}

/// Deterministic pseudo-random value in [0, 1) for object `i` and stream `k`.
fn rnd(i: u32, k: u32) -> f32 {
    let mut x = i.wrapping_mul(0x9e37_79b9) ^ k.wrapping_mul(0x85eb_ca6b) ^ 0x2545_f491;
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    (x >> 8) as f32 / (1u32 << 24) as f32
}

/// Objects in the camera's ±60° wedge.
const CITY_FRONT: u32 = 460;
/// Objects behind the camera (they cast shadows into view).
const CITY_BACK: u32 = 36;
/// Nearest and farthest object distance from the camera (metres).
const CITY_NEAR: f32 = 1.0;
const CITY_FAR: f32 = 1000.0;
/// Clearance between the camera and any object's footprint (metres).
const CITY_CLEARANCE: f32 = 0.5;
/// Half-angle (degrees) of the view funnel kept clear of objects, at
/// `CITY_NEAR` and at `CITY_FAR`: an object at distance d stands at least
/// `funnel_deg(d)` off the view axis, an angle that shrinks linearly in
/// log-distance. A ray at angle θ from the axis therefore meets the first
/// objects at a distance log-uniform in θ: near objects fill the image's
/// sides and ever farther ones its centre, so every distance from 1 m to
/// 1 km is on screen (with the default 60° vertical field of view, wide
/// images show ±46° horizontally).
const FUNNEL_NEAR_DEG: f32 = 42.0;
const FUNNEL_FAR_DEG: f32 = 3.0;
/// Pillars farther than this may also stand inside the funnel (thin far
/// shadows in open ground).
const FUNNEL_PILLARS_FROM: f32 = 30.0;
/// Edge of the wedge the front objects stand in, degrees off the view axis.
const CITY_WEDGE_DEG: f32 = 60.0;

fn funnel_deg(d: f32) -> f32 {
    let f = ((d / CITY_NEAR).ln() / (CITY_FAR / CITY_NEAR).ln()).clamp(0.0, 1.0);
    FUNNEL_NEAR_DEG + (FUNNEL_FAR_DEG - FUNNEL_NEAR_DEG) * f
}

/// Two overlapping occluders over a ground, the case where VSM bleeds
/// light (Donnelly & Lauritzen 2006; Lauritzen & McCool 2008): a high plate
/// covers half of a low plate just above the ground, so under the low
/// plate, next to the high plate's edge, the filtered moments mix two
/// occluder depths and Chebyshev's bound lets light through. The camera
/// looks in under the low plate. `eval shadow`'s light-bleeding test
/// scene (not a `--scene` name).
pub fn stacked_plates() -> Scene {
    let place = procedural::box_at;
    Scene {
        name: "stacked-plates".into(),
        instances: vec![
            place(Vec3::new(20.0, 0.1, 20.0), Vec3::new(0.0, -0.05, 0.0)),
            place(Vec3::new(4.0, 0.05, 4.0), Vec3::new(0.0, 0.5, 0.0)),
            place(Vec3::new(4.0, 0.05, 4.0), Vec3::new(2.0, 6.0, 0.0)),
        ],
        materials: vec![Material::default()],
        camera: Some(Camera::look_at(
            Vec3::new(-6.0, 0.3, 1.5),
            Vec3::new(0.0, 0.1, 0.0),
        )),
        lights: vec![Light::sun(Vec3::new(0.05, -1.0, 0.03), 2.5)],
        ambient: Vec3::splat(0.1),
        shadow_light: true,
    }
}

/// A point and a spot light above and behind `city`'s camera, so the
/// pillars throw long shadows down the street (the point- and spot-light
/// shadow tests, the gallery and the README use them).
pub fn city_punctual_lights() -> [(&'static str, Light); 2] {
    let position = Vec3::new(10.0, 12.0, 5.0);
    [
        (
            "point",
            Light::Point {
                radius: 0.0,
                position,
                color: Vec3::splat(250.0),
                range: 120.0,
            },
        ),
        (
            "spot",
            Light::spot_at(position, Vec3::new(0.0, 0.0, -25.0), 35.0, 250.0, 120.0),
        ),
    ]
}

/// Places the city's buildings and pillars.
///
/// Distances from the camera are log-spaced from 1 m to 1 km, thinned out
/// near the camera so nearby posts do not wall off the view (the fraction of
/// objects nearer than d is `(ln d / ln 1000)^3.5`: ~2 % within 10 m, ~24 %
/// within 100 m). Directions are pseudo-random in the view direction's ±60°
/// wedge but outside the funnel of [`funnel_deg`] (far pillars may stand
/// inside it), plus a few objects behind the camera. Near objects are small
/// (footprint radius at most 10 % of the distance, 5 % for pillars but at
/// least 0.3 m) and no footprint comes within [`CITY_CLEARANCE`] of the
/// camera.
fn city_layout() -> Vec<CityObject> {
    let eye = Vec3::new(CITY_EYE.x, 0.0, CITY_EYE.z);
    let fwd = CITY_TARGET - CITY_EYE;
    let view_yaw = fwd.x.atan2(-fwd.z); // clockwise from −Z, as the sun's azimuth
    let mut out = Vec::with_capacity((CITY_FRONT + CITY_BACK) as usize);
    let log_span = (CITY_FAR / CITY_NEAR).ln();
    for i in 0..CITY_FRONT + CITY_BACK {
        let front = i < CITY_FRONT;
        let d = if front {
            // The first object stands at CITY_NEAR exactly.
            let jitter = if i == 0 { 0.0 } else { rnd(i, 0) };
            let t = (i as f32 + jitter) / CITY_FRONT as f32;
            CITY_NEAR * (log_span * t.powf(1.0 / 3.5)).exp()
        } else {
            let t = (i - CITY_FRONT) as f32 + rnd(i, 0);
            5.0 * (60f32.ln() * t / CITY_BACK as f32).exp() // 5..300 m
        };
        let near_cap = 0.1 * d;
        let kind = if d < 8.0 || rnd(i, 2) < 0.28 {
            let radius = (0.3 + 0.7 * rnd(i, 3)).min(0.5 * near_cap).max(0.3);
            CityKind::Pillar {
                radius,
                height: 2.0 + 6.0 * rnd(i, 4),
            }
        } else {
            let mut w = Vec2::new(4.0 + 26.0 * rnd(i, 3), 4.0 + 26.0 * rnd(i, 5));
            let fit = (2.0 * near_cap / w.length()).min(1.0);
            w *= fit;
            let h = 4.0 + 36.0 * rnd(i, 4).powf(1.5);
            CityKind::Building(Vec3::new(w.x, h, w.y))
        };
        let mut obj = CityObject {
            kind,
            position: Vec3::ZERO,
            yaw: rnd(i, 6) * TAU,
        };
        let r = obj.footprint_radius();
        let d = d.max(r + CITY_CLEARANCE);
        let side = if rnd(i, 1) < 0.5 { -1.0 } else { 1.0 };
        let angle = if !front {
            (180.0 + (rnd(i, 7) * 2.0 - 1.0) * 70.0).to_radians()
        } else if matches!(kind, CityKind::Pillar { .. }) && d > FUNNEL_PILLARS_FROM {
            side * rnd(i, 7) * CITY_WEDGE_DEG.to_radians()
        } else {
            let edge = funnel_deg(d).to_radians() + (r / d).min(1.0).asin();
            let edge = edge.min(CITY_WEDGE_DEG.to_radians());
            side * (edge + (CITY_WEDGE_DEG.to_radians() - edge) * rnd(i, 7))
        };
        let yaw_dir = view_yaw + angle;
        obj.position = eye + Vec3::new(yaw_dir.sin(), 0.0, -yaw_dir.cos()) * d;
        out.push(obj);
    }
    out
}

fn city(size: u32, params: &BuiltinParams) -> Scene {
    let mut ground = Mesh::default();
    // A quad facing +Z turned to face +Y; 2 m per UV unit.
    procedural::append_transformed(
        &mut ground,
        &procedural::quad(CITY_GROUND, CITY_GROUND, CITY_GROUND / 2.0),
        // Exactly (x, y, z) -> (x, -z, y): +Z to +Y, the quad's top to -Z.
        Mat4::from_cols(Vec4::X, Vec4::NEG_Z, Vec4::Y, Vec4::W),
    );
    let mut buildings = Mesh::default();
    let mut pillars = Mesh::default();
    for obj in city_layout() {
        let place = |h: f32| {
            Mat4::from_translation(obj.position + Vec3::Y * (h * 0.5))
                * Mat4::from_rotation_y(obj.yaw)
        };
        match obj.kind {
            CityKind::Building(s) => {
                procedural::append_transformed(&mut buildings, &procedural::box_mesh(s), place(s.y))
            }
            CityKind::Pillar { radius, height } => procedural::append_transformed(
                &mut pillars,
                &procedural::cylinder(radius, height, 16),
                place(height),
            ),
        }
    }
    let ground_mat = Material {
        name: "ground".into(),
        base_color_texture: Some(Arc::new(procedural::grey_tiles(size.min(512), 2))),
        specular: 0.05,
        shininess: 16.0,
        ..Material::default()
    };
    let building_mat = Material {
        name: "buildings".into(),
        base_color: Vec4::new(0.72, 0.68, 0.62, 1.0),
        specular: 0.1,
        shininess: 16.0,
        ..Material::default()
    };
    let pillar_mat = Material {
        name: "pillars".into(),
        base_color: Vec4::new(0.55, 0.30, 0.22, 1.0),
        specular: 0.2,
        shininess: 32.0,
        ..Material::default()
    };
    Scene {
        instances: vec![
            instance(ground, 0),
            instance(buildings, 1),
            instance(pillars, 2),
        ],
        materials: vec![ground_mat, building_mat, pillar_mat],
        camera: Some(
            Camera::look_at(CITY_EYE, CITY_TARGET)
                .with_fov_deg(60.0)
                .with_depth_range(0.1, 2000.0),
        ),
        lights: vec![Light::sun_from_angles(
            params.sun_elevation_deg,
            params.sun_azimuth_deg,
            3.0,
        )],
        ambient: Vec3::splat(0.15),
        ..Scene::default()
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Small textures, for fast tests (also used by `overrides`' tests).
    pub(crate) fn small() -> BuiltinParams {
        BuiltinParams {
            texture_size: 64,
            ..BuiltinParams::default()
        }
    }

    #[test]
    fn every_scene_builds_and_validates() {
        for s in BuiltinScene::ALL {
            let scene = s.build(&small());
            assert_eq!(scene.name, s.name());
            assert!(!scene.instances.is_empty(), "{s}");
            for inst in &scene.instances {
                inst.mesh.validate().unwrap_or_else(|e| panic!("{s}: {e}"));
                assert!(inst.material < scene.materials.len(), "{s}");
                assert!(!inst.mesh.indices.is_empty(), "{s}");
            }
            assert!(scene.camera.is_some(), "{s}");
            assert!(!scene.lights.is_empty(), "{s}");
            for l in &scene.lights {
                match l {
                    Light::Directional {
                        direction, color, ..
                    } => {
                        assert!((direction.length() - 1.0).abs() < 1e-4, "{s}");
                        assert!(
                            color.x >= 2.5
                                && color.x <= 3.0
                                && color.x == color.y
                                && color.y == color.z
                        );
                    }
                    _ => panic!("{s}: not a directional light"),
                }
            }
            let b = scene.bounds();
            assert!(
                !b.is_empty() && b.min.is_finite() && b.max.is_finite(),
                "{s}"
            );
            let cam = scene.camera.unwrap();
            assert!(cam.near > 0.0 && cam.far > cam.near, "{s}");
            assert!(scene.ambient.is_finite(), "{s}");
            for m in &scene.materials {
                if let (Some(h), Some(n)) = (&m.height_map, &m.normal_texture) {
                    assert_eq!((h.width, h.height), n.dimensions(), "{s}");
                }
            }
        }
    }

    #[test]
    fn names_round_trip() {
        for s in BuiltinScene::ALL {
            assert_eq!(BuiltinScene::from_name(s.name()), Some(s));
            assert_eq!(s.name().parse::<BuiltinScene>().unwrap(), s);
            assert!(!s.description().is_empty());
        }
        assert_eq!(BuiltinScene::from_name("nope"), None);
        let err = "nope".parse::<BuiltinScene>().unwrap_err().to_string();
        for s in BuiltinScene::ALL {
            assert!(err.contains(s.name()), "{err}");
        }
    }

    #[test]
    fn city_is_large_and_clear_of_the_camera() {
        let layout = city_layout();
        assert!(layout.len() >= 400);
        let eye = Vec3::new(CITY_EYE.x, 0.0, CITY_EYE.z);
        let mut far: f32 = 0.0;
        let mut near = f32::INFINITY;
        let fwd = (CITY_TARGET - CITY_EYE) * Vec3::new(1.0, 0.0, 1.0);
        let mut behind = 0;
        for o in &layout {
            let d = (o.position - eye).length();
            assert!(d - o.footprint_radius() >= CITY_CLEARANCE - 1e-3, "{o:?}");
            far = far.max(d);
            near = near.min(d - o.footprint_radius());
            if (o.position - eye).dot(fwd) < 0.0 {
                behind += 1;
            }
            match o.kind {
                CityKind::Building(s) => assert!((4.0..=40.0).contains(&s.y)),
                CityKind::Pillar { radius, height } => {
                    assert!((0.3..=1.0).contains(&radius) && (2.0..=8.0).contains(&height))
                }
            }
        }
        assert!(far >= 900.0 && near < 2.0, "near {near} far {far}");
        assert!(behind > 0 && behind < layout.len() / 10);
        let pillars = layout
            .iter()
            .filter(|o| matches!(o.kind, CityKind::Pillar { .. }))
            .count();
        assert!(pillars > 50 && layout.len() - pillars > 200, "{pillars}");

        let scene = BuiltinScene::City.build(&small());
        assert!(scene.instances.len() <= 3);
        let e = scene.bounds().extent();
        assert!(e.x >= 1000.0 && e.z >= 1000.0, "{e}");
        // The camera is above the ground and outside every object's box.
        let cam = scene.camera.unwrap();
        assert!(cam.eye.y > 1.0);
        let tris = scene.triangle_count();
        assert!(tris > 400 * 12, "{tris}");
    }

    /// Eye-level rays across the view meet their first object at every
    /// distance band from near to far (the funnel of `funnel_deg`).
    #[test]
    fn city_view_shows_every_distance() {
        let layout = city_layout();
        let eye = Vec2::new(CITY_EYE.x, CITY_EYE.z);
        let mut bands = [0usize; 4]; // < 10 m, < 100 m, < 1 km, beyond
        let n = 200;
        for k in 0..n {
            let a = (-40.0 + 80.0 * (k as f32 + 0.5) / n as f32).to_radians();
            let dir = Vec2::new(a.sin(), -a.cos());
            let mut first = f32::INFINITY;
            for o in &layout {
                let c = Vec2::new(o.position.x, o.position.z) - eye;
                let r = o.footprint_radius();
                let t = c.dot(dir);
                let d2 = c.length_squared() - t * t;
                if t > 0.0 && d2 < r * r {
                    first = first.min(t - (r * r - d2).sqrt());
                }
            }
            bands[[10.0, 100.0, 1000.0]
                .iter()
                .position(|&b| first < b)
                .unwrap_or(3)] += 1;
        }
        for (i, &b) in bands.iter().enumerate() {
            assert!(b >= n / 10, "band {i}: {bands:?}");
        }
    }

    #[test]
    fn shapes_pair_share_view() {
        let p = small();
        let a = BuiltinScene::Shapes.build(&p);
        let b = BuiltinScene::ShapesGeometry.build(&p);
        assert_eq!(a.camera, b.camera);
        assert_eq!(a.lights, b.lights);
        assert_eq!(a.ambient, b.ambient);
        assert!(a.materials[0].height_map.is_some() && a.materials[0].normal_texture.is_some());
        assert!(b.materials[0].height_map.is_none() && b.materials[0].normal_texture.is_none());
        let mesh = &b.instances[0].mesh;
        assert!(mesh.vertex_count() >= 64 * 64);
        // The geometry's peak is the height scale; the flat quad's is at 0.
        let zmax = mesh.positions.iter().map(|q| q[2]).fold(0.0, f32::max);
        assert!(
            (zmax - SHAPES_HEIGHT_SCALE).abs() < 0.05 * SHAPES_HEIGHT_SCALE,
            "{zmax}"
        );
        // Same base map, same size.
        assert_eq!(
            a.materials[0].base_color_texture,
            b.materials[0].base_color_texture
        );
    }

    #[test]
    fn height_scale_override_and_defaults() {
        let p = BuiltinParams {
            height_scale: Some(0.1),
            ..small()
        };
        assert_eq!(BuiltinScene::Wall.build(&p).materials[0].height_scale, 0.1);
        let w = BuiltinScene::Wall.build(&small());
        assert_eq!(w.materials[0].height_scale, WALL_HEIGHT_SCALE);
        assert_eq!(w.materials[0].height_convention, HeightConvention::Height);
        assert_eq!(
            BuiltinScene::Shapes.build(&small()).materials[0].height_scale,
            SHAPES_HEIGHT_SCALE
        );
    }
}
