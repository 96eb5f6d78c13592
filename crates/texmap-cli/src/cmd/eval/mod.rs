mod maps;
mod shadow;
mod surface;
mod tangents;

pub use maps::{aliasing_table, AliasingArgs, StabilityArgs};
pub use shadow::{
    default_shadow_scenes, mean_table, own_or_picked_sun, shadow_cells, shadow_head, shadow_table,
    soft_cells, soft_table, warn_vacuous, ShadowEvalArgs, SOFT_HEAD,
};
pub use surface::{
    silhouette_cells, silhouette_rows, silhouette_table, surface_cells, surface_table, SurfaceArgs,
    SILHOUETTE_HEAD, SURFACE_HEAD,
};
pub use tangents::TangentArgs;

use anyhow::Result;

#[derive(clap::Subcommand, Debug)]
pub enum EvalCommand {
    /// Tangent-space conformance on a Khronos NormalTangentTest-style model.
    Tangents(TangentArgs),
    /// Height-field techniques against true displaced geometry.
    Surface(SurfaceArgs),
    /// Shadow-map techniques against ray-traced shadows.
    Shadow(ShadowEvalArgs),
    /// Shadow-map texels against screen pixels, by view depth (no GPU needed).
    Aliasing(AliasingArgs),
    /// Whether shadows swim as the camera moves in sub-texel steps.
    Stability(StabilityArgs),
}

/// Runs one `eval` subcommand.
pub fn run(c: EvalCommand) -> Result<()> {
    match c {
        EvalCommand::Tangents(a) => tangents::run_tangents(a),
        EvalCommand::Surface(a) => surface::run_surface(a),
        EvalCommand::Shadow(a) => shadow::run_shadow(a),
        EvalCommand::Aliasing(a) => maps::run_aliasing(a),
        EvalCommand::Stability(a) => maps::run_stability(a),
    }
}
