//! `eval shadow`: shadow-map techniques against ray-traced shadows.
//!
//! Every technique gets the same budget of shadow-map texels (one 2048² map
//! against three 1182² splits). The reference casts, for every pixel, the
//! camera ray into a BVH of the scene's triangles and then a ray from the hit
//! toward the light ([`crate::reference::raytrace`]); it shares no code with
//! the GPU passes.

mod cost;
mod reference;
mod row;
mod run;
mod score;
mod settings;
mod sweep;

pub use cost::{compare_cost, CostRow};
pub use reference::{reference_fraction_in, reference_visibility, reference_visibility_in};
pub use row::ShadowRow;
pub use run::{evaluate, evaluate_with};
pub use score::{is_vacuous, score_frame, CI_BLOCK, PENUMBRA, SAME_SURFACE_COS, VACUOUS_PCT};
pub use settings::{default_techniques, label, ShadowEval};
pub use sweep::{mean_misclassified, sun_elevation_deg, sun_sweep, sun_sweep_with};
