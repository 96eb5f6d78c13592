//! Bevy's `parallax_mapping` scene with texmap's techniques beside Bevy's
//! own: Space cycles the method (bevy-relief, bevy-occlusion, cone, pom,
//! relief, horizon), whose name and frame time are on screen. Scripted
//! runs (`--frames N --screenshot PNG`, `--compare a,b,c`) exit by
//! themselves; `--help` lists the flags.

mod args;
mod methods;
mod scene;
mod script;

use bevy::prelude::*;
use bevy::render::{Render, RenderApp, RenderSystems};
use bevy::window::{PresentMode, WindowResolution};
use texmap_bevy::TexmapPlugin;

/// The command line.
#[derive(Resource)]
pub struct Settings(pub args::Args);

/// The method drawn now.
#[derive(Resource)]
pub struct Current(pub methods::Method);

fn main() -> AppExit {
    let args = match args::Args::parse(std::env::args().skip(1)) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("parallax_demo: {e}");
            return AppExit::from_code(2);
        }
    };
    let window = Window {
        title: "texmap-bevy: parallax demo".into(),
        resolution: WindowResolution::new(args.size.0, args.size.1),
        present_mode: PresentMode::AutoNoVsync,
        ..default()
    };
    let watch = script::PipelineWatch::default();
    let mut app = App::new();
    app.add_plugins((
        DefaultPlugins.set(WindowPlugin {
            primary_window: Some(window),
            ..default()
        }),
        TexmapPlugin,
    ))
    .insert_resource(Current(args.method))
    .insert_resource(script::Script::new(&args))
    .insert_resource(watch.clone())
    .insert_resource(Settings(args))
    .add_systems(Startup, scene::setup)
    .add_systems(
        Update,
        (
            scene::apply_method,
            scene::spin,
            switch_method,
            show_status,
            script::run_script,
        ),
    );
    app.sub_app_mut(RenderApp)
        .insert_resource(watch)
        .add_systems(
            Render,
            script::report_pipelines.in_set(RenderSystems::Cleanup),
        );
    app.run()
}

fn switch_method(keys: Res<ButtonInput<KeyCode>>, mut current: ResMut<Current>) {
    if keys.just_pressed(KeyCode::Space) {
        current.0 = current.0.next();
    }
}

/// The method and the frame time (mean of the last 30 frames) on screen.
fn show_status(
    current: Res<Current>,
    time: Res<Time<Real>>,
    mut recent: Local<Vec<f32>>,
    mut text: Query<&mut Text>,
) {
    recent.push(time.delta_secs() * 1e3);
    if recent.len() > 30 {
        recent.remove(0);
    }
    let ms = recent.iter().sum::<f32>() / recent.len() as f32;
    for mut t in &mut text {
        t.0 = format!("{}  {ms:.1} ms\nSpace: next method", current.0.name());
    }
}
