//! Camera rigs driven by the mouse and keyboard: an orbit camera (drag to
//! turn around the target, right-drag or shift-drag to pan, wheel to zoom)
//! and a fly camera (drag to look, WASD to move, Q/E down and up). Pure
//! maths, so input handling is tested without a window.

use glam::Vec3;
use texmap::scene::Camera;

/// Radians of turn per pixel dragged.
pub const TURN_PER_PIXEL: f32 = 0.008;
/// Zoom factor per wheel notch.
pub const ZOOM_PER_NOTCH: f32 = 0.9;
const MAX_PITCH: f32 = 1.54; // 88°

/// Unit vector at `yaw` round +Y (0: +Z) and `pitch` above the horizon.
fn direction(yaw: f32, pitch: f32) -> Vec3 {
    Vec3::new(
        pitch.cos() * yaw.sin(),
        pitch.sin(),
        pitch.cos() * yaw.cos(),
    )
}

/// (yaw, pitch) of a non-zero vector, inverse of [`direction`].
fn angles(v: Vec3) -> (f32, f32) {
    let v = v.normalize_or(Vec3::Z);
    (v.x.atan2(v.z), v.y.clamp(-1.0, 1.0).asin())
}

/// Which rig moves the camera.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RigMode {
    Orbit,
    Fly,
}

/// Keys held this frame, for the fly camera.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MoveKeys {
    pub forward: bool,
    pub back: bool,
    pub left: bool,
    pub right: bool,
    pub down: bool,
    pub up: bool,
}

impl MoveKeys {
    pub fn any(&self) -> bool {
        self.forward || self.back || self.left || self.right || self.down || self.up
    }
}

/// The viewer's camera: orbit or fly, with the lens of the camera it
/// started from, and that camera to reset to.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraRig {
    pub mode: RigMode,
    pub target: Vec3,
    pub distance: f32,
    /// Of the eye round the target (orbit) or of the view direction
    /// reversed (fly), so both modes share them.
    pub yaw: f32,
    pub pitch: f32,
    /// Fly speed, world units per second (a tenth of the start distance by
    /// default).
    pub speed: f32,
    lens: Camera,
    home: Camera,
}

impl CameraRig {
    pub fn new(start: Camera) -> Self {
        let offset = start.eye - start.target;
        let (yaw, pitch) = angles(offset);
        let distance = offset.length().max(1e-4);
        CameraRig {
            mode: RigMode::Orbit,
            target: start.target,
            distance,
            yaw,
            pitch: pitch.clamp(-MAX_PITCH, MAX_PITCH),
            speed: distance * 0.5,
            lens: start,
            home: start,
        }
    }

    pub fn eye(&self) -> Vec3 {
        self.target + direction(self.yaw, self.pitch) * self.distance
    }

    /// The camera to draw with.
    pub fn camera(&self) -> Camera {
        let eye = self.eye();
        // Keep the far plane beyond the scene as the eye moves away.
        let far = self.lens.far.max(self.distance * 2.0 + self.lens.far * 0.5);
        Camera {
            eye,
            target: self.target,
            far,
            ..self.lens
        }
    }

    /// Back to the camera the viewer started with.
    pub fn reset(&mut self) {
        let mode = self.mode;
        *self = CameraRig::new(self.home);
        self.mode = mode;
    }

    /// Mouse drag by (dx, dy) pixels: orbit turns round the target, fly
    /// turns the view about the eye.
    pub fn turn(&mut self, dx: f32, dy: f32) {
        let eye = self.eye();
        self.yaw -= dx * TURN_PER_PIXEL;
        self.pitch = (self.pitch + dy * TURN_PER_PIXEL).clamp(-MAX_PITCH, MAX_PITCH);
        if self.mode == RigMode::Fly {
            // The eye stays; the target swings round it.
            self.target = eye - direction(self.yaw, self.pitch) * self.distance;
        }
    }

    /// Moves eye and target together in the image plane by (dx, dy)
    /// pixels of a `height`-pixel-tall view: the target follows the cursor.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        let c = self.camera();
        let forward = c.forward();
        let right = forward.cross(c.up).normalize_or(Vec3::X);
        let up = right.cross(forward);
        let per_pixel = 2.0 * self.distance * (c.fov_y * 0.5).tan() / height.max(1.0);
        self.target += (-right * dx + up * dy) * per_pixel;
    }

    /// Wheel by `notches` (positive: toward the target).
    pub fn zoom(&mut self, notches: f32) {
        let f = ZOOM_PER_NOTCH.powf(notches);
        match self.mode {
            RigMode::Orbit => self.distance = (self.distance * f).clamp(1e-3, 1e5),
            // Flying, the wheel sets the speed.
            RigMode::Fly => self.speed = (self.speed / f).clamp(1e-3, 1e5),
        }
    }

    /// Fly: moves by `keys` held for `dt` seconds (orbit ignores them).
    pub fn fly(&mut self, keys: MoveKeys, dt: f32) {
        if self.mode != RigMode::Fly || !keys.any() {
            return;
        }
        let forward = -direction(self.yaw, self.pitch);
        let right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
        let axis = |pos: bool, neg: bool| pos as i32 as f32 - neg as i32 as f32;
        let step = forward * axis(keys.forward, keys.back)
            + right * axis(keys.right, keys.left)
            + Vec3::Y * axis(keys.up, keys.down);
        self.target += step.normalize_or_zero() * self.speed * dt;
    }

    /// Switches rig; the view does not jump.
    pub fn set_mode(&mut self, mode: RigMode) {
        self.mode = mode;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn start() -> Camera {
        Camera::look_at(Vec3::new(0.0, 1.0, 3.0), Vec3::new(0.0, 0.5, 0.0))
    }

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-4
    }

    #[test]
    fn a_new_rig_reproduces_its_camera() {
        let rig = CameraRig::new(start());
        let c = rig.camera();
        assert!(close(c.eye, start().eye), "{:?}", c.eye);
        assert!(close(c.target, start().target));
        assert_eq!(c.fov_y, start().fov_y);
    }

    #[test]
    fn orbit_keeps_the_target_and_distance_and_turns_the_eye() {
        let mut rig = CameraRig::new(start());
        let d = (start().eye - start().target).length();
        rig.turn(100.0, 0.0);
        let c = rig.camera();
        assert!(close(c.target, start().target));
        assert!(((c.eye - c.target).length() - d).abs() < 1e-4);
        // Dragging right turns the eye to its left: -x seen from +z.
        assert!(c.eye.x < -0.1, "{:?}", c.eye);
        // Pitch stops short of the pole, so the view never flips.
        rig.turn(0.0, 1e5);
        assert!(rig.pitch <= MAX_PITCH);
        assert!(rig.camera().eye.is_finite());
    }

    #[test]
    fn zoom_moves_toward_the_target_and_reset_returns() {
        let mut rig = CameraRig::new(start());
        let d = rig.distance;
        rig.zoom(2.0);
        assert!((rig.distance - d * 0.81).abs() < 1e-4);
        rig.turn(40.0, -20.0);
        rig.pan(10.0, 5.0, 500.0);
        rig.reset();
        assert!(close(rig.camera().eye, start().eye));
        assert!(close(rig.camera().target, start().target));
    }

    #[test]
    fn pan_follows_the_cursor_in_the_image_plane() {
        let mut rig = CameraRig::new(Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO));
        rig.pan(-100.0, 0.0, 500.0);
        // Dragging left moves the scene left, so the view moves right (+x).
        assert!(rig.target.x > 0.0 && rig.target.y.abs() < 1e-5 && rig.target.z.abs() < 1e-5);
        let shift = rig.target.x;
        assert!(close(rig.camera().eye, Vec3::new(shift, 0.0, 5.0)));
    }

    #[test]
    fn fly_moves_along_the_view_and_turns_about_the_eye() {
        let mut rig = CameraRig::new(Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO));
        rig.set_mode(RigMode::Fly);
        rig.speed = 2.0;
        let keys = MoveKeys {
            forward: true,
            ..Default::default()
        };
        rig.fly(keys, 0.5);
        assert!(close(rig.camera().eye, Vec3::new(0.0, 0.0, 4.0)));
        let eye = rig.camera().eye;
        rig.turn(50.0, 10.0);
        assert!(close(rig.camera().eye, eye), "fly turns about the eye");
        // Orbit ignores the keys.
        rig.set_mode(RigMode::Orbit);
        let before = rig.camera();
        rig.fly(keys, 1.0);
        assert_eq!(rig.camera().eye, before.eye);
    }
}
