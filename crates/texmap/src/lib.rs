//! texmap: texture-space surface detail and shadow mapping for wgpu, measured
//! against ground truth.
//!
//! The crate is organised as the pipeline runs:
//! - [`scene`]: meshes, materials, cameras, lights, glTF import and the built-in scenes;
//! - [`surface`]: the surface-detail techniques (one shader, one variant per technique);
//! - [`gpu`]: adapter selection, validation capture, readback and timestamps;
//! - [`render`]: the forward renderer that draws a [`scene::Scene`] with a technique;
//! - [`bake`]: CPU bakers (height map to normal map);
//! - [`reference`]: image metrics used by golden tests and evaluations;
//! - [`eval`]: measurements that score techniques against ground truth.
//!
//! CPU-only parts (math, bakers, references, shader validation) run without a GPU.
//! Without the default `gpu` feature the crate is its CPU core alone —
//! [`scene`], [`surface`] (descriptors, parameters, WGSL sources and
//! bakes at load), [`bake`], [`maps`], [`reference`], [`image_io`] — and depends
//! on neither wgpu nor naga.

pub mod about;
pub mod assets;
pub mod bake;
pub mod error;
#[cfg(feature = "gpu")]
pub mod eval;
#[cfg(feature = "gpu")]
pub mod gpu;
pub mod image_io;
pub mod maps;
pub mod mips;
pub mod param_value;
pub mod reference;
#[cfg(feature = "gpu")]
pub mod render;
pub mod scene;
#[cfg(feature = "gpu")]
pub mod shader;
#[cfg(feature = "gpu")]
pub mod shadow;
pub mod surface;

pub use error::{Error, Result};
