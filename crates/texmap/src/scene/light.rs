//! Directional, point and spot lights.

use glam::Vec3;

/// Elevation of [`Light::default_sun`] above the horizon, degrees.
pub const DEFAULT_SUN_ELEVATION_DEG: f32 = 40.0;
/// Azimuth of [`Light::default_sun`], degrees clockwise from −Z seen from
/// above: it shines from the +Z, −X side.
pub const DEFAULT_SUN_AZIMUTH_DEG: f32 = 210.0;
/// Irradiance of [`Light::default_sun`] and of `--light` suns.
pub const DEFAULT_SUN_INTENSITY: f32 = 2.5;

/// The largest angular diameter a sun may have, degrees (scene files and
/// `--light-size`): past it the "distant light" of a shadow map is a poor
/// model of the sky it stands for.
pub const MAX_LIGHT_SIZE_DEG: f32 = 20.0;

/// A light source. Colours are linear and premultiplied by intensity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// A light infinitely far away. `direction` is the way the light travels
    /// (from the light into the scene), in world space.
    /// `angular_diameter` (radians) is the sun's disk as seen from the
    /// scene: 0 for a hard-edged light, about 0.0093 (0.53°) for the real
    /// sun. Only the ray-traced reference and soft-shadow filters read it.
    Directional {
        direction: Vec3,
        color: Vec3,
        angular_diameter: f32,
    },
    /// A point light with inverse-square falloff, windowed to zero at `range`.
    /// `radius` is the emitting sphere's (0: a point; read by the reference
    /// and soft-shadow filters).
    Point {
        position: Vec3,
        color: Vec3,
        range: f32,
        radius: f32,
    },
    /// A point light limited to a cone around `direction` (the way it
    /// shines), fading from full at `inner_angle` to zero at `outer_angle`
    /// (half-angles in radians, as in glTF's KHR_lights_punctual).
    Spot {
        position: Vec3,
        direction: Vec3,
        color: Vec3,
        range: f32,
        inner_angle: f32,
        outer_angle: f32,
        /// As a point light's.
        radius: f32,
    },
}

impl Light {
    /// A white spot light at `position` aimed at `target`, with a cone of
    /// half-angle `outer_deg` degrees (full intensity inside 80% of it).
    pub fn spot_at(
        position: Vec3,
        target: Vec3,
        outer_deg: f32,
        intensity: f32,
        range: f32,
    ) -> Self {
        let outer = outer_deg.to_radians();
        Light::Spot {
            position,
            direction: (target - position).normalize_or(Vec3::NEG_Y),
            color: Vec3::splat(intensity),
            range,
            inner_angle: outer * 0.8,
            outer_angle: outer,
            radius: 0.0,
        }
    }

    /// How large the light looks: a sun's angular diameter (radians) or a
    /// point or spot light's radius (world units). 0: a hard-edged light.
    pub fn size(&self) -> f32 {
        match *self {
            Light::Directional {
                angular_diameter, ..
            } => angular_diameter,
            Light::Point { radius, .. } | Light::Spot { radius, .. } => radius,
        }
    }

    /// The light with [`Light::size`] set to `size` (see there).
    pub fn with_size(mut self, size: f32) -> Light {
        match &mut self {
            Light::Directional {
                angular_diameter, ..
            } => *angular_diameter = size,
            Light::Point { radius, .. } | Light::Spot { radius, .. } => *radius = size,
        }
        self
    }

    /// Where a point or spot light stands; `None` for a directional light.
    pub fn position(&self) -> Option<Vec3> {
        match *self {
            Light::Directional { .. } => None,
            Light::Point { position, .. } | Light::Spot { position, .. } => Some(position),
        }
    }

    /// Whether light from a point or spot light reaches `p` at all (inside
    /// its range and, for a spot, its outer cone). Always true for a
    /// directional light.
    pub fn reaches(&self, p: Vec3) -> bool {
        match *self {
            Light::Directional { .. } => true,
            Light::Point {
                position, range, ..
            } => (p - position).length() < range,
            Light::Spot { .. } => self.spot_cone().is_some_and(|c| c.reaches(p)),
        }
    }

    /// A spot light's cone (what its shadow frustum must hold); `None` for
    /// other lights.
    pub fn spot_cone(&self) -> Option<SpotCone> {
        match *self {
            Light::Spot {
                position,
                direction,
                range,
                outer_angle,
                ..
            } => Some(SpotCone {
                position,
                direction,
                range,
                outer_angle,
            }),
            _ => None,
        }
    }

    /// A white directional light; `direction` need not be normalised.
    pub fn sun(direction: Vec3, intensity: f32) -> Self {
        Light::Directional {
            direction: direction.normalize_or(Vec3::NEG_Y),
            color: Vec3::splat(intensity),
            angular_diameter: 0.0,
        }
    }

    /// The sun of a scene that brings no lights (a glTF without
    /// `KHR_lights_punctual`, a scene file without `[[light]]`):
    /// [`DEFAULT_SUN_ELEVATION_DEG`] up, from [`DEFAULT_SUN_AZIMUTH_DEG`],
    /// white at [`DEFAULT_SUN_INTENSITY`]. It comes from the front left of
    /// [`super::Scene::framing_camera`]'s view, so the faces it sees are lit
    /// and the shadows fall back and to the right, in view.
    pub fn default_sun() -> Self {
        Light::sun_from_angles(
            DEFAULT_SUN_ELEVATION_DEG,
            DEFAULT_SUN_AZIMUTH_DEG,
            DEFAULT_SUN_INTENSITY,
        )
    }

    /// The direction a sun at `elevation_deg` above the horizon and
    /// `azimuth_deg` (clockwise from -Z, seen from above) shines.
    pub fn sun_from_angles(elevation_deg: f32, azimuth_deg: f32, intensity: f32) -> Self {
        let (e, a) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
        let to_sun = Vec3::new(a.sin() * e.cos(), e.sin(), -a.cos() * e.cos());
        Light::sun(-to_sun, intensity)
    }
}

/// The part of a spot light that bounds where it shines: apex, axis, reach
/// and outer half-angle (radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotCone {
    pub position: Vec3,
    pub direction: Vec3,
    pub range: f32,
    pub outer_angle: f32,
}

impl SpotCone {
    /// Whether `p` lies inside the range and the outer cone (not at the
    /// apex).
    pub fn reaches(&self, p: Vec3) -> bool {
        let d = p - self.position;
        let len = d.length();
        len < self.range
            && len > 0.0
            && d.dot(self.direction.normalize_or(Vec3::NEG_Y)) / len > self.outer_angle.cos()
    }

    /// The full field of view of a frustum around the cone: its opening
    /// widened by `margin` (so filters at the rim stay inside), at most
    /// `max` (radians).
    pub fn frustum_fov(&self, margin: f32, max: f32) -> f32 {
        (2.0 * self.outer_angle * margin).min(max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_sun_stands_at_its_documented_elevation() {
        let Light::Directional {
            direction, color, ..
        } = Light::default_sun()
        else {
            panic!("the default sun is directional");
        };
        let elevation = (-direction.y).asin().to_degrees();
        assert!(
            (elevation - DEFAULT_SUN_ELEVATION_DEG).abs() < 1e-3,
            "{elevation}"
        );
        // Shining from +Z and −X: travelling toward −Z and +X.
        assert!(direction.z < 0.0 && direction.x > 0.0, "{direction}");
        assert_eq!(color, Vec3::splat(DEFAULT_SUN_INTENSITY));
    }
}
