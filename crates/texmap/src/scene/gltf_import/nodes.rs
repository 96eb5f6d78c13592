//! The node tree: a depth-first walk gathering the meshes drawn (with
//! their world transforms), the first camera and the `KHR_lights_punctual`
//! lights.

use super::{DEFAULT_FAR, DEFAULT_LIGHT_RANGE, LUMENS_PER_WATT, PHOTOMETRIC_THRESHOLD};
use crate::scene::{Camera, Light};
use glam::{Mat4, Vec3};
use gltf::json;

/// What a walk of the node hierarchy found.
pub(super) struct Walk {
    /// (glTF mesh index, model-to-world) per node with a mesh.
    pub(super) draws: Vec<(usize, Mat4)>,
    pub(super) camera: Option<Camera>,
    pub(super) lights: Vec<Light>,
}

pub(super) fn walk_nodes(doc: &gltf::Document) -> std::result::Result<Walk, String> {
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
            angular_diameter: 0.0,
            direction: world
                .transform_vector3(Vec3::NEG_Z)
                .normalize_or(Vec3::NEG_Z),
            color,
        }),
        Checked::Valid(Type::Point) => Ok(Light::Point {
            radius: 0.0,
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
                radius: 0.0,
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
