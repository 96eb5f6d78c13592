//! texmap-bevy: texmap's surface techniques as a Bevy material.
//!
//! Relaxed cone stepping, relief mapping, parallax occlusion mapping,
//! horizon mapping, quadtree displacement mapping and curved relief
//! mapping with silhouettes, each with its self-shadows, drawn by texmap's own WGSL
//! inside Bevy's PBR pipeline and lit by Bevy's lights. A scene adds
//! [`TexmapPlugin`] and swaps `StandardMaterial` for [`TexmapMaterial`]:
//!
//! ```ignore
//! commands.spawn((
//!     Mesh3d(meshes.add(Mesh::from(Cuboid::default()).with_generated_tangents().unwrap())),
//!     MeshMaterial3d(materials.add(TexmapMaterial {
//!         base: StandardMaterial { base_color_texture: Some(color), ..default() },
//!         extension: TexmapSurface::from_depth_map(Technique::Cone, depth, 0.09),
//!     })),
//! ));
//! ```
//!
//! `examples/minimal.rs` is that program whole; `examples/parallax_demo.rs`
//! is Bevy's `parallax_mapping` scene with Bevy's methods and texmap's side
//! by side.
//!
//! The crate builds on texmap's CPU core (`texmap` without its `gpu`
//! feature: descriptors, parameters, WGSL sources and bakers) and on Bevy's
//! own wgpu. Meshes need UVs and tangents (`with_generated_tangents`).
//! Forward rendering only: under a deferred prepass the material draws
//! Bevy's own shading.

mod bake;
pub mod curvature;
mod material;
mod shaders;
mod technique;
mod uniforms;
mod vertex_layout;

pub use bake::{heights_of, rgba_image, BakeKey, Bakes};
pub use material::{
    HeightConvention, HeightUnits, TexmapKey, TexmapMaterial, TexmapSurface, BAKED_BINDINGS,
};
pub use shaders::{
    libraries, TexmapShaderLibraries, FRAGMENT_SHADER, FRAGMENT_WGSL, INPUT_WGSL, PREPASS_SHADER,
    PREPASS_WGSL,
};
pub use technique::Technique;
pub use texmap::surface::{Preset, SurfaceParams};
pub use uniforms::{FrameUniform, MaterialUniform, ParamWords};

use bevy::app::{App, Plugin, PostUpdate, PreUpdate};
use bevy::pbr::MaterialPlugin;

/// Registers texmap's shader libraries, the [`TexmapMaterial`] and the
/// systems that prepare its maps when a height map loads.
pub struct TexmapPlugin;

impl Plugin for TexmapPlugin {
    fn build(&self, app: &mut App) {
        shaders::register(app);
        app.add_plugins(MaterialPlugin::<TexmapMaterial>::default())
            .init_resource::<Bakes>()
            .init_resource::<curvature::CurvatureFits>()
            .add_systems(PreUpdate, (bake::finish_bakes, curvature::finish_fits))
            .add_systems(PostUpdate, (bake::start_bakes, curvature::start_fits));
    }
}
