//! A perspective or orthographic camera.

use glam::{Mat4, Vec3};

/// A right-handed camera looking from `eye` at `target`: perspective, or
/// orthographic when [`Camera::orthographic`] is set. Clip space follows
/// wgpu: depth in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub eye: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    /// Vertical field of view, radians.
    pub fov_y: f32,
    pub near: f32,
    pub far: f32,
    /// `Some(h)` makes the camera orthographic: it sees view-space
    /// y ∈ [−h, h] and x ∈ [−h·aspect, h·aspect] (glTF's `ymag` is h), and
    /// `fov_y` is unused.
    pub orthographic: Option<f32>,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            eye: Vec3::new(0.0, 0.0, 3.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: 45f32.to_radians(),
            near: 0.05,
            far: 100.0,
            orthographic: None,
        }
    }
}

impl Camera {
    pub fn look_at(eye: Vec3, target: Vec3) -> Self {
        let mut c = Camera {
            eye,
            target,
            ..Camera::default()
        };
        c.up = c.safe_up();
        c
    }

    pub fn with_depth_range(mut self, near: f32, far: f32) -> Self {
        self.near = near;
        self.far = far;
        self
    }

    pub fn with_fov_deg(mut self, deg: f32) -> Self {
        self.fov_y = deg.to_radians();
        self
    }

    /// An up vector that is not parallel to the view direction.
    fn safe_up(&self) -> Vec3 {
        let dir = (self.target - self.eye).normalize_or(Vec3::NEG_Z);
        if dir.cross(self.up).length_squared() < 1e-8 {
            if dir.cross(Vec3::Y).length_squared() < 1e-8 {
                Vec3::Z
            } else {
                Vec3::Y
            }
        } else {
            self.up
        }
    }

    pub fn forward(&self) -> Vec3 {
        (self.target - self.eye).normalize_or(Vec3::NEG_Z)
    }

    pub fn world_to_view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye, self.target, self.safe_up())
    }

    pub fn view_to_clip(&self, aspect: f32) -> Mat4 {
        match self.orthographic {
            Some(h) => Mat4::orthographic_rh(-h * aspect, h * aspect, -h, h, self.near, self.far),
            None => Mat4::perspective_rh(self.fov_y, aspect, self.near, self.far),
        }
    }

    pub fn world_to_clip(&self, aspect: f32) -> Mat4 {
        self.view_to_clip(aspect) * self.world_to_view()
    }
}
