//! What `eval shadow` evaluates, and each technique's settings within the
//! texel budget.

use crate::render::RenderSettings;
use crate::scene::{Camera, Light};
use crate::shadow::settings::{check_taken, ParamText};
use crate::shadow::technique::names;
use crate::shadow::{MomentPrecision, ShadowSettings, ShadowTechnique, ShadowWarp};
use crate::surface::SurfaceTechnique;
use crate::Result;

/// What to evaluate.
#[derive(Clone, Debug)]
pub struct ShadowEval {
    pub width: u32,
    pub height: u32,
    /// Side of the single map that sets the texel budget.
    pub budget: u32,
    pub techniques: Vec<ShadowTechnique>,
    /// Timed frames per technique, after one warm-up frame; the median is
    /// reported. 0 renders one untimed frame (`gpu_ms` is `None`), for
    /// sweeps that only score.
    pub repeats: u32,
    /// Moment storage of vsm and evsm.
    pub moment_precision: MomentPrecision,
    /// Where to write one error map per technique: red is the reference
    /// (255 lit, 0 shadowed, 80 not scored), green the technique's
    /// visibility. Yellow and black agree; pure red is false shadow, pure
    /// green false light. The reference itself goes there too, as
    /// `{scene}-reference.png`: grey from 40 (shadowed) to 255 (lit), black
    /// where not scored.
    pub error_maps: Option<std::path::PathBuf>,
    /// Parameters set on every technique that takes them
    /// ([`ShadowSettings::set_param`]), after the budget and the moment
    /// storage; each must be taken by at least one technique.
    pub params: Vec<ParamText>,
    /// Score against the area-light reference with this many shadow rays a
    /// pixel ([`crate::reference::area_light`]; the light's size sets the
    /// disk), adding `visibility_mae` and `penumbra_mae`; `None`: the hard
    /// reference, one ray a pixel.
    pub soft_samples: Option<u32>,
}

impl Default for ShadowEval {
    fn default() -> Self {
        ShadowEval {
            width: 960,
            height: 540,
            budget: 2048,
            techniques: default_techniques(),
            repeats: 3,
            moment_precision: MomentPrecision::Auto,
            error_maps: None,
            params: Vec::new(),
            soft_samples: None,
        }
    }
}

impl ShadowEval {
    /// Fails, in one line, on a parameter that no technique takes or a
    /// value out of its range.
    pub(super) fn check_params(&self, light: &Light) -> Result<()> {
        check_taken(&self.params, &self.techniques)?;
        for t in &self.techniques {
            budgeted(t, self, light)?;
        }
        Ok(())
    }
}

/// Every technique of [`names`] with its defaults: the unwarped depth maps
/// first (each single-map filter also at its descriptor's `eval_sizes`:
/// pcf 3, 5 and 7), then the moment maps and the warped ones, each group in
/// the order of `names`.
pub fn default_techniques() -> Vec<ShadowTechnique> {
    let (depth, others): (Vec<_>, Vec<_>) = names()
        .iter()
        .filter_map(|n| ShadowTechnique::parse(n).expect("every listed name parses"))
        .partition(|t| t.filter.descriptor().moments().is_none() && t.warp == ShadowWarp::NONE);
    let sizes = |t: ShadowTechnique| {
        let d = t.filter.descriptor();
        match d.size_param {
            Some(p) if t.splits.is_none() && !d.eval_sizes.is_empty() => d
                .eval_sizes
                .iter()
                .map(|&k| ShadowTechnique {
                    filter: t.filter.with(p, k),
                    ..t
                })
                .collect(),
            _ => vec![t],
        }
    };
    depth.into_iter().flat_map(sizes).chain(others).collect()
}

/// A technique's name with its kernel (`pcf 5x5`).
pub fn label(t: &ShadowTechnique) -> String {
    t.label()
}

/// The settings of `t` within the texel budget: a point light's six cube
/// faces share it as splits do.
fn budgeted(t: &ShadowTechnique, settings: &ShadowEval, light: &Light) -> Result<ShadowSettings> {
    let mut s = ShadowSettings::new(*t);
    s.moment_precision = settings.moment_precision;
    s.set_taken(&settings.params, u32::MAX)?;
    // After the flags, which may change the layer count.
    s.share_budget(settings.budget, light);
    Ok(s)
}

/// A timed frame of `t` within the budget, the scene's surfaces flat.
pub(super) fn timed_frame(
    t: &ShadowTechnique,
    settings: &ShadowEval,
    camera: Camera,
    light: Light,
) -> Result<RenderSettings> {
    let mut s = RenderSettings::new(
        settings.width,
        settings.height,
        SurfaceTechnique::FLAT,
        camera,
    );
    s.lights = vec![light];
    s.timing = true;
    s.shadow = Some(budgeted(t, settings, &light)?);
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_techniques_keep_their_order_and_settings() {
        let v = default_techniques();
        let names: Vec<String> = v.iter().map(label).collect();
        assert_eq!(
            names.join(", "),
            "basic, pcf 3x3, pcf 5x5, pcf 7x7, pssm, pssm+pcf 5x5, pcss, vsm 5x5, evsm 5x5, \
             msm 5x5, pssm+pcss, pssm+vsm 5x5, pssm+evsm 5x5, pssm+msm 5x5, psm, lispsm, \
             pssm+lispsm"
        );
        let pssm = Some((3, crate::shadow::SplitScheme::Practical { lambda: 0.5 }));
        for t in &v {
            let name = t.name();
            assert_eq!(t.splits.is_some(), name.starts_with("pssm"), "{name}");
            assert!(t.splits.is_none() || t.splits == pssm, "{name}");
        }
    }
}
