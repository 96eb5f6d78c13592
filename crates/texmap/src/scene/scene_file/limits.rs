//! The limits and defaults of scene files.

/// Largest magnitude accepted for positions, sizes and scales.
pub const MAX_COORD: f32 = 1e6;
/// Side limits of procedural textures.
pub const PROCEDURAL_SIZES: std::ops::RangeInclusive<u32> = 4..=2048;
/// The `procedural` texture names.
pub const PROCEDURAL_NAMES: [&str; 5] = ["bricks", "shapes", "spikes", "checker", "tiles"];

/// Default ambient grey, intensity of directional lights and range of point
/// and spot lights.
pub const DEFAULT_AMBIENT: f32 = 0.08;
pub const DEFAULT_SUN: f32 = crate::scene::light::DEFAULT_SUN_INTENSITY;
pub const DEFAULT_RANGE: f32 = 100.0;

/// Largest world coordinate a placed glTF mesh may reach (primitives stay
/// within `MAX_COORD`² by construction).
pub(crate) const MAX_WORLD: f32 = 1e15;
