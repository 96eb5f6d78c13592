//! One technique's scores in a view: the row every `eval shadow` table prints.

/// One technique's row.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct ShadowRow {
    pub scene: String,
    pub technique: String,
    /// Shadow-map texels used (all layers).
    pub texels: u64,
    pub resolution: u32,
    pub layers: u32,
    /// Hard visibility (thresholded at 0.5) against the reference, over
    /// pixels whose surface faces the light (and is the surface the GPU
    /// drew there).
    pub misclassified_pct: f64,
    /// Half-width of the 95% confidence interval of `misclassified_pct`,
    /// in points: blocks of [`CI_BLOCK`]² pixels taken as the independent
    /// samples (neighbouring pixels share shadow edges, so pixels are not),
    /// the ratio estimator's standard error over blocks, times 1.96.
    pub misclassified_ci95: f64,
    /// Pixels the reference has in shadow, of the same pixels.
    pub reference_shadowed_pct: f64,
    /// Whether the view measures nothing: no pixel scored, or under
    /// [`VACUOUS_PCT`] of them shadowed or under it lit in the reference.
    /// Tables print a dash for such a row's scores.
    pub vacuous: bool,
    pub false_lit_pct: f64,
    pub false_shadow_pct: f64,
    /// Pixels deep in the reference umbra (their 5×5 neighbourhood all
    /// shadowed) that the technique lights above 0.1.
    pub umbra_bleeding_pct: f64,
    /// Median GPU time of a whole frame (shadow passes, prefiltering and
    /// the forward pass), from timestamp queries.
    pub gpu_ms: Option<f64>,
    /// Maps whose warp (lispsm, psm) degenerated for this view and light
    /// and fell back to the orthographic fit.
    pub warp_fallbacks: u32,
    /// The sun's azimuth (degrees clockwise from −Z) in a [`sun_sweep`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sun_azimuth_deg: Option<f32>,
    /// Against the area-light reference ([`ShadowEval::soft_samples`]):
    /// mean absolute visibility error over the scored pixels.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub visibility_mae: Option<f64>,
    /// The same over the pixels whose reference lies strictly inside
    /// [`PENUMBRA`]; `None` where the view has none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub penumbra_mae: Option<f64>,
    /// On `poles` with an area light: the correlation between each post's
    /// penumbra width at its shadow's tip and its height
    /// ([`super::penumbra`]); near 1 where shadows harden toward contact.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub penumbra_width_corr: Option<f64>,
}
