//! Bevy's `parallax_mapping` scene: a unit cube in a relief material over
//! a dark green plane, four 40-unit background cubes in the same material,
//! one shadow-casting point light and the camera at (1.5, 1.5, 1.5)
//! looking at the origin. `examples/scenes/bevy-parallax.toml` is the same
//! scene for texmap's own renderer.

use crate::args::Args;
use crate::methods::Method;
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::mesh::VertexAttributeValues;
use bevy::prelude::*;
use texmap::maps::{HeightMap, RgbaImage};
use texmap_bevy::{rgba_image, SurfaceParams, TexmapMaterial, TexmapSurface};

/// Bevy's demo: the depth scale, and 2⁵ layers for its methods.
pub const DEPTH_SCALE: f32 = 0.09;
pub const BEVY_LAYERS: f32 = 32.0;
/// Texels a side of the procedural bricks.
const BRICKS: u32 = 1024;

/// Surfaces drawn with the current method.
#[derive(Component)]
pub struct Relief;

#[derive(Component)]
pub struct Spin(pub f32);

/// The materials of every method, made once so that bakes run up front.
#[derive(Resource)]
pub struct Materials {
    pub bevy: Vec<(Method, Handle<StandardMaterial>)>,
    pub texmap: Vec<(Method, Handle<TexmapMaterial>)>,
}

/// Colour, normal and depth (white = deep) maps: Bevy's files from `dir`,
/// else texmap's procedural bricks with a normal map baked from them.
fn textures(dir: Option<&std::path::Path>) -> Result<(RgbaImage, RgbaImage, RgbaImage), String> {
    let depth_of = |h: &HeightMap| {
        RgbaImage::from_fn(h.width, h.height, |x, y| {
            let d = 1.0 - h.values[(y * h.width + x) as usize];
            let g = (d.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
            image::Rgba([g, g, g, 255])
        })
    };
    Ok(match dir {
        Some(dir) => {
            let load = |name: &str| {
                texmap::image_io::load_rgba(&dir.join(name)).map_err(|e| e.to_string())
            };
            (
                load("cube_color.png")?,
                load("cube_normal.png")?,
                load("cube_depth.png")?,
            )
        }
        None => {
            let (heights, color) = texmap::scene::procedural::brick_wall(BRICKS);
            let normal = texmap::bake::normal::height_to_normal_map(&heights, DEPTH_SCALE, None);
            (color, normal, depth_of(&heights))
        }
    })
}

pub fn setup(
    args: Res<crate::Settings>,
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut images: ResMut<Assets<Image>>,
    mut standard: ResMut<Assets<StandardMaterial>>,
    mut texmap: ResMut<Assets<TexmapMaterial>>,
    mut exit: MessageWriter<AppExit>,
) {
    let args: &Args = &args.0;
    let (color, normal, depth) = match textures(args.textures.as_deref()) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("parallax_demo: {e}");
            exit.write(AppExit::error());
            return;
        }
    };
    let color = images.add(rgba_image(&color, true, false));
    let normal = images.add(rgba_image(&normal, false, true));
    let depth = images.add(rgba_image(&depth, false, false));
    let base = StandardMaterial {
        perceptual_roughness: 0.4,
        base_color_texture: Some(color),
        normal_map_texture: Some(normal),
        ..default()
    };
    let mut materials = Materials {
        bevy: Vec::new(),
        texmap: Vec::new(),
    };
    for m in Method::all() {
        if let Some(method) = m.bevy() {
            let mat = StandardMaterial {
                depth_map: Some(depth.clone()),
                parallax_depth_scale: DEPTH_SCALE,
                parallax_mapping_method: method,
                max_parallax_layer_count: BEVY_LAYERS,
                ..base.clone()
            };
            materials.bevy.push((m, standard.add(mat)));
        }
        if let Some(t) = m.technique() {
            let params = SurfaceParams {
                write_depth: args.depth_write,
                self_shadow: args.self_shadow,
                ..SurfaceParams::default()
            };
            let surface = TexmapSurface {
                debug_uv: args.debug_uv,
                ..TexmapSurface::from_depth_map(t, depth.clone(), DEPTH_SCALE).with_params(params)
            };
            let mat = TexmapMaterial {
                base: base.clone(),
                extension: surface,
            };
            materials.texmap.push((m, texmap.add(mat)));
        }
    }
    let mut camera = commands.spawn((
        Camera3d::default(),
        Msaa::Off,
        Transform::from_xyz(1.5, 1.5, 1.5).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    if args.debug_uv {
        camera.insert((Tonemapping::None, DebandDither::Disabled));
    }
    let bulb = meshes.add(Sphere::new(0.05).mesh().ico(3).unwrap());
    let light = commands
        .spawn((
            PointLight {
                shadow_maps_enabled: true,
                ..default()
            },
            Transform::from_xyz(2.0, 1.0, -1.1),
        ))
        .id();
    let plane = commands
        .spawn((
            Mesh3d(meshes.add(Plane3d::default().mesh().size(10.0, 10.0))),
            Transform::from_xyz(0.0, -1.0, 0.0),
        ))
        .id();
    let bulb = commands.spawn((Mesh3d(bulb), ChildOf(light))).id();
    let ground = StandardMaterial {
        perceptual_roughness: 0.45,
        reflectance: 0.18,
        ..Color::srgb_u8(0, 80, 0).into()
    };
    if args.debug_uv {
        // Every surface writes its UV offset (none here: grey), on
        // texmap's clear colour, as texmap's debug view does.
        let flat = |base| TexmapMaterial {
            base,
            extension: TexmapSurface {
                debug_uv: true,
                ..default()
            },
        };
        commands
            .entity(plane)
            .insert(MeshMaterial3d(texmap.add(flat(ground))));
        commands
            .entity(bulb)
            .insert(MeshMaterial3d(texmap.add(flat(Color::WHITE.into()))));
        commands.insert_resource(ClearColor(Color::linear_rgb(0.02, 0.02, 0.03)));
    } else {
        commands
            .entity(plane)
            .insert(MeshMaterial3d(standard.add(ground)));
        commands
            .entity(bulb)
            .insert(MeshMaterial3d(standard.add(Color::WHITE)));
    }
    let shape = if args.sphere {
        sphere()
    } else {
        Mesh::from(Cuboid::default())
    };
    commands.spawn((
        Mesh3d(meshes.add(shape.with_generated_tangents().unwrap())),
        Transform::default(),
        Relief,
        Spin(0.3),
    ));
    let big = meshes.add(
        Mesh::from(Cuboid::new(40.0, 40.0, 40.0))
            .with_generated_tangents()
            .unwrap(),
    );
    for at in [
        Vec3::new(45.0, 0.0, 0.0),
        Vec3::new(-45.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 45.0),
        Vec3::new(0.0, 0.0, -45.0),
    ] {
        commands.spawn((
            Mesh3d(big.clone()),
            Transform::from_translation(at),
            Relief,
            Spin(-0.1),
        ));
    }
    // The status line (not over texmap's debug view, which is compared).
    let shown = if args.debug_uv {
        Visibility::Hidden
    } else {
        Visibility::Inherited
    };
    commands.spawn((
        Text::default(),
        shown,
        Node {
            position_type: PositionType::Absolute,
            top: px(12),
            left: px(12),
            ..default()
        },
    ));
    commands.insert_resource(materials);
}

/// Gives every relief surface the current method's material.
pub fn apply_method(
    current: Res<crate::Current>,
    materials: Option<Res<Materials>>,
    surfaces: Query<Entity, With<Relief>>,
    mut commands: Commands,
) {
    let Some(materials) = materials else { return };
    if !current.is_changed() && !materials.is_added() {
        return;
    }
    let bevy = materials.bevy.iter().find(|m| m.0 == current.0);
    let texmap = materials.texmap.iter().find(|m| m.0 == current.0);
    for e in &surfaces {
        let mut e = commands.entity(e);
        e.remove::<(
            MeshMaterial3d<StandardMaterial>,
            MeshMaterial3d<TexmapMaterial>,
        )>();
        if let Some((_, h)) = bevy {
            e.insert(MeshMaterial3d(h.clone()));
        }
        if let Some((_, h)) = texmap {
            e.insert(MeshMaterial3d(h.clone()));
        }
    }
}

pub fn spin(
    time: Res<Time>,
    settings: Res<crate::Settings>,
    mut q: Query<(&mut Transform, &Spin)>,
) {
    if settings.0.still {
        return;
    }
    for (mut t, spin) in &mut q {
        let a = spin.0 * time.delta_secs();
        t.rotate_local_y(a);
        t.rotate_local_x(a);
        t.rotate_local_z(-a);
    }
}

/// A sphere as wide as the cube, its texture repeated 4 times around and 2
/// times from pole to pole, so that its texels are about square.
fn sphere() -> Mesh {
    let mut mesh = Sphere::new(0.5).mesh().uv(64, 32);
    if let Some(VertexAttributeValues::Float32x2(uvs)) = mesh.attribute_mut(Mesh::ATTRIBUTE_UV_0) {
        for uv in uvs {
            *uv = [uv[0] * 4.0, uv[1] * 2.0];
        }
    }
    mesh
}
