//! The scene file's `[camera]` and `[[light]]` entries.

use super::limits::*;
use super::loader::{num, At, Loader};
use super::raw::{RawCamera, RawLight, RawScene};
use crate::scene::{Camera, Light, Scene};
use crate::Result;
use glam::Vec3;

impl Loader<'_> {
    /// Every `[[light]]`, the first that casts shadows moved first (the
    /// renderer shadows the first light).
    pub(super) fn lights(&mut self, raw: &RawScene, scene: &mut Scene) -> Result<()> {
        let bounds = scene.bounds();
        let centre = if bounds.is_empty() {
            Vec3::ZERO
        } else {
            bounds.center()
        };
        let mut lights = Vec::with_capacity(raw.light.len());
        for (i, l) in raw.light.iter().enumerate() {
            let at = format!("light {}", i + 1);
            lights.push((self.light(&at, l, centre)?, l.shadows.unwrap_or(true)));
        }
        if lights.len() > 4 {
            log::warn!(
                "{}: {} lights; the renderer draws the first 4",
                self.path.display(),
                lights.len()
            );
        }
        if let Some(first) = lights.iter().position(|(_, shadows)| *shadows) {
            let l = lights.remove(first);
            lights.insert(0, l);
        } else if !lights.is_empty() {
            scene.shadow_light = false;
        }
        scene.lights = lights.into_iter().map(|(l, _)| l).collect();
        Ok(())
    }

    pub(super) fn camera(&self, c: &RawCamera, bounds: &crate::scene::Aabb) -> Result<Camera> {
        let at = "camera";
        let eye = self.vec3(at, "eye", &c.eye)?;
        let target = self.vec3(at, "target", &c.target)?;
        let dist = (target - eye).length();
        if dist < 1e-6 {
            return Err(self.err(at, "eye and target must differ"));
        }
        let fov = match c.fov_y_deg {
            Some(v) => {
                let f = self.ranged(at, "fov_y_deg", v, 0.0, 180.0, true)?;
                if f >= 180.0 {
                    return Err(self.err(at, format!("fov_y_deg {} must be in (0, 180)", num(v))));
                }
                f
            }
            None => 45.0,
        };
        let near = match c.near {
            Some(v) => self.ranged(at, "near", v, 0.0, MAX_COORD as f64, true)?,
            None => (dist * 0.01).clamp(1e-3, 0.1),
        };
        let far = match c.far {
            Some(v) => {
                let f = self.ranged(at, "far", v, 0.0, MAX_COORD as f64, true)?;
                if f <= near {
                    return Err(self.err(
                        at,
                        format!("far {} must be greater than near {}", num(v), near),
                    ));
                }
                f
            }
            None => {
                let diag = if bounds.is_empty() {
                    0.0
                } else {
                    bounds.extent().length()
                };
                (dist + 2.0 * diag).max(100.0).max(near * 10.0)
            }
        };
        Ok(Camera::look_at(eye, target)
            .with_fov_deg(fov)
            .with_depth_range(near, far))
    }

    pub(super) fn light(&self, at: At, l: &RawLight, centre: Vec3) -> Result<Light> {
        let color = match &l.color {
            Some(v) => self.color(at, "color", v, MAX_COORD as f64)?,
            None => Vec3::ONE,
        };
        let intensity = l
            .intensity
            .map(|v| self.ranged(at, "intensity", v, 0.0, MAX_COORD as f64, false))
            .transpose()?;
        let range = |kind: &str| -> Result<f32> {
            let _ = kind;
            match l.range {
                Some(v) => self.ranged(at, "range", v, 0.0, MAX_COORD as f64, true),
                None => Ok(DEFAULT_RANGE),
            }
        };
        let radius = || {
            l.radius.map_or(Ok(0.0), |v| {
                self.ranged(at, "radius", v, 0.0, MAX_COORD as f64, false)
            })
        };
        // The default sun's irradiance at the scene's centre.
        let punctual =
            |p: Vec3| intensity.unwrap_or(DEFAULT_SUN * (p - centre).length_squared().max(1e-2));
        match l.kind.as_str() {
            "directional" => {
                let kind = "directional light";
                for (f, v) in [("position", &l.position), ("target", &l.target)] {
                    self.refuse(at, f, kind, v)?;
                }
                self.refuse(at, "cone_deg", kind, &l.cone_deg)?;
                self.refuse(at, "inner_cone_deg", kind, &l.inner_cone_deg)?;
                self.refuse(at, "range", kind, &l.range)?;
                self.refuse(at, "radius", kind, &l.radius)?;
                let size = l.size_deg.map_or(Ok(0.0), |v| {
                    let max = crate::scene::light::MAX_LIGHT_SIZE_DEG as f64;
                    self.ranged(at, "size_deg", v, 0.0, max, false)
                })?;
                let d = self.vec3(
                    at,
                    "direction",
                    self.require(at, "direction", kind, &l.direction)?,
                )?;
                if d.length_squared() < 1e-12 {
                    return Err(self.err(at, "direction must not be zero"));
                }
                Ok(Light::Directional {
                    angular_diameter: size.to_radians(),
                    direction: d.normalize(),
                    color: color * intensity.unwrap_or(DEFAULT_SUN),
                })
            }
            "point" => {
                let kind = "point light";
                self.refuse(at, "direction", kind, &l.direction)?;
                self.refuse(at, "size_deg", kind, &l.size_deg)?;
                self.refuse(at, "target", kind, &l.target)?;
                self.refuse(at, "cone_deg", kind, &l.cone_deg)?;
                self.refuse(at, "inner_cone_deg", kind, &l.inner_cone_deg)?;
                let position = self.vec3(
                    at,
                    "position",
                    self.require(at, "position", kind, &l.position)?,
                )?;
                Ok(Light::Point {
                    radius: radius()?,
                    position,
                    color: color * punctual(position),
                    range: range(kind)?,
                })
            }
            "spot" => {
                let kind = "spot light";
                self.refuse(at, "direction", kind, &l.direction)?;
                self.refuse(at, "size_deg", kind, &l.size_deg)?;
                let position = self.vec3(
                    at,
                    "position",
                    self.require(at, "position", kind, &l.position)?,
                )?;
                let target =
                    self.vec3(at, "target", self.require(at, "target", kind, &l.target)?)?;
                if (target - position).length_squared() < 1e-12 {
                    return Err(self.err(at, "position and target must differ"));
                }
                let cone = *self.require(at, "cone_deg", kind, &l.cone_deg)?;
                let outer = self.ranged(at, "cone_deg", cone, 0.0, 90.0, true)?;
                let inner = match l.inner_cone_deg {
                    Some(v) => {
                        let i = self.ranged(at, "inner_cone_deg", v, 0.0, 90.0, false)?;
                        if i >= outer {
                            return Err(self.err(
                                at,
                                format!(
                                    "inner_cone_deg {} must be less than cone_deg {}",
                                    num(v),
                                    outer
                                ),
                            ));
                        }
                        i
                    }
                    None => outer * 0.8,
                };
                Ok(Light::Spot {
                    radius: radius()?,
                    position,
                    direction: (target - position).normalize(),
                    color: color * punctual(position),
                    range: range(kind)?,
                    inner_angle: inner.to_radians(),
                    outer_angle: outer.to_radians(),
                })
            }
            other => Err(self.err(
                at,
                format!("kind '{other}' is not directional, point or spot"),
            )),
        }
    }
}
