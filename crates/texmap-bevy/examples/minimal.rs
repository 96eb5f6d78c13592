//! The smallest texmap-bevy program: Bevy's parallax cube drawn with relaxed
//! cone stepping and its self-shadows, from Bevy's own depth map (white =
//! deep) in `assets/textures/parallax_example/`.

use bevy::prelude::*;
use texmap_bevy::{Technique, TexmapMaterial, TexmapPlugin, TexmapSurface};

fn main() {
    App::new()
        .add_plugins((DefaultPlugins, TexmapPlugin))
        .add_systems(Startup, setup)
        .run();
}

fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<TexmapMaterial>>,
    assets: Res<AssetServer>,
) {
    let depth = assets.load("textures/parallax_example/cube_depth.png");
    let cube = Mesh::from(Cuboid::default())
        .with_generated_tangents()
        .unwrap();
    commands.spawn((
        Mesh3d(meshes.add(cube)),
        MeshMaterial3d(materials.add(TexmapMaterial {
            base: StandardMaterial::default(),
            extension: TexmapSurface::from_depth_map(Technique::Cone, depth, 0.09),
        })),
    ));
    let light = PointLight {
        shadow_maps_enabled: true,
        ..default()
    };
    commands.spawn((light, Transform::from_xyz(2.0, 1.0, -1.1)));
    let eye = Transform::from_xyz(1.5, 1.5, 1.5).looking_at(Vec3::ZERO, Vec3::Y);
    commands.spawn((Camera3d::default(), eye));
}
