//! Scoring a frame's visibility against the reference: misclassified
//! pixels with their interval, umbra bleeding, and the soft errors.

use crate::gpu::GpuContext;
use crate::render::{GpuScene, RenderSettings, Renderer};
use crate::surface::SurfaceTechnique;
use crate::{Error, Result};
use glam::Vec3;

use super::row::ShadowRow;
use super::settings::label;

/// A view whose reference has fewer than this share (percent) of its scored
/// receiver pixels in shadow, or fewer lit, is vacuous: every technique
/// scores near zero on it and the scores measure nothing.
pub const VACUOUS_PCT: f64 = 1.0;

/// The least cosine between the GPU's and the reference's normals at a
/// pixel for both to be taken as seeing the same surface.
pub const SAME_SURFACE_COS: f32 = 0.8;

/// The row of a frame's evaluation targets against the reference. Pixels
/// where the GPU and the reference see different surfaces (at silhouettes,
/// where rasterisation and the pixel-centre ray part ways) are not scored:
/// their normals disagree.
pub(super) fn score_aux(
    reference: &[Option<(bool, Vec3)>],
    reference_lit: &[Option<bool>],
    umbra: &[bool],
    aux: &crate::render::AuxImages,
) -> ShadowRow {
    score(reference_lit, umbra, aux.width, |i| {
        let (_, normal) = reference[i]?;
        let gpu_normal = Vec3::from_slice(&aux.normals[i][..3]);
        (aux.covered(i) && gpu_normal.dot(normal) >= SAME_SURFACE_COS).then(|| aux.surface[i][3])
    })
}

/// One frame's shadows scored against `reference` ([`reference_visibility_in`]
/// for the same camera, light and size) as [`evaluate`] scores them: drawn
/// with the evaluation targets and the surfaces flat (a technique's
/// self-shadows are not the shadow map's). For the viewer's live error.
pub fn score_frame(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    gpu: &GpuScene,
    settings: &RenderSettings,
    reference: &[Option<(bool, Vec3)>],
) -> Result<ShadowRow> {
    let mut s = settings.clone();
    s.aux = true;
    s.technique = SurfaceTechnique::FLAT;
    s.debug_view = crate::render::DebugView::Off;
    if reference.len() != (s.width * s.height) as usize {
        return Err(Error::param(
            "reference",
            format!(
                "{} pixels for a {}x{} frame",
                reference.len(),
                s.width,
                s.height
            ),
        ));
    }
    let aux = renderer.render(ctx, gpu, &s)?.aux.expect("aux requested");
    let lit: Vec<Option<bool>> = reference.iter().map(|r| r.map(|(l, _)| l)).collect();
    let umbra = deep_umbra(&lit, s.width, s.height);
    let mut row = score_aux(reference, &lit, &umbra, &aux);
    row.technique = s.shadow.map(|sh| label(&sh.technique)).unwrap_or_default();
    Ok(row)
}

/// The reference's visibility strictly inside the penumbra (Fernando 2005's
/// soft edge), for `penumbra_mae`.
pub const PENUMBRA: std::ops::Range<f32> = 0.05..0.95;

/// Mean absolute visibility error against the area-light reference over
/// the scored pixels, and over those of them in its penumbra (`None`
/// where there are none).
pub(super) fn soft_errors(
    fractions: &[Option<(f32, Vec3)>],
    aux: &crate::render::AuxImages,
) -> (f64, Option<f64>) {
    let (mut all, mut penumbra) = ((0.0, 0u64), (0.0, 0u64));
    for (i, r) in fractions.iter().enumerate() {
        let Some((want, normal)) = *r else { continue };
        let gpu_normal = Vec3::from_slice(&aux.normals[i][..3]);
        if !aux.covered(i) || gpu_normal.dot(normal) < SAME_SURFACE_COS {
            continue;
        }
        let err = (aux.surface[i][3] - want).abs() as f64;
        all = (all.0 + err, all.1 + 1);
        if PENUMBRA.contains(&want) && want > PENUMBRA.start {
            penumbra = (penumbra.0 + err, penumbra.1 + 1);
        }
    }
    let mean = |(sum, n): (f64, u64)| (n > 0).then(|| sum / n as f64);
    (mean(all).unwrap_or(0.0), mean(penumbra))
}

/// Reference-shadowed pixels whose 5×5 neighbourhood is all shadowed.
pub(super) fn deep_umbra(reference: &[Option<bool>], w: u32, h: u32) -> Vec<bool> {
    (0..reference.len())
        .map(|i| {
            let (x, y) = ((i as u32 % w) as i64, (i as u32 / w) as i64);
            (-2..=2).all(|dy| {
                (-2..=2).all(|dx| {
                    let (nx, ny) = (x + dx, y + dy);
                    nx >= 0
                        && ny >= 0
                        && nx < w as i64
                        && ny < h as i64
                        && reference[(ny * w as i64 + nx) as usize] == Some(false)
                })
            })
        })
        .collect()
}

/// Side, in pixels, of the blocks [`ShadowRow::misclassified_ci95`] samples.
pub const CI_BLOCK: u32 = 16;

/// The 95% half-width, in points, of the share Σm / Σn over blocks with
/// (scored, misclassified) counts `blocks`.
fn ratio_ci95(blocks: &[(u64, u64)]) -> f64 {
    let blocks: Vec<(f64, f64)> = blocks
        .iter()
        .filter(|b| b.0 > 0)
        .map(|&(n, m)| (n as f64, m as f64))
        .collect();
    let count = blocks.len() as f64;
    let (n, m) = blocks
        .iter()
        .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
    if count < 2.0 {
        return f64::NAN;
    }
    let p = m / n;
    let spread: f64 = blocks.iter().map(|(nb, mb)| (mb - p * nb).powi(2)).sum();
    100.0 * 1.96 * (count / (count - 1.0) * spread).sqrt() / n
}

pub(super) fn score(
    reference: &[Option<bool>],
    umbra: &[bool],
    width: u32,
    visibility: impl Fn(usize) -> Option<f32>,
) -> ShadowRow {
    let width = width.max(1);
    let blocks_across = width.div_ceil(CI_BLOCK) as usize;
    let block = |i: usize| {
        let (x, y) = (i as u32 % width, i as u32 / width);
        (y / CI_BLOCK) as usize * blocks_across + (x / CI_BLOCK) as usize
    };
    let mut blocks = vec![(0u64, 0u64); block(reference.len().saturating_sub(1)) + 1];
    let (mut n, mut false_lit, mut false_shadow) = (0usize, 0usize, 0usize);
    let mut shadowed = 0usize;
    let (mut umbra_n, mut bleed) = (0usize, 0usize);
    for (i, r) in reference.iter().enumerate() {
        let (Some(lit), Some(v)) = (*r, visibility(i)) else {
            continue;
        };
        n += 1;
        shadowed += !lit as usize;
        let b = &mut blocks[block(i)];
        b.0 += 1;
        match (lit, v >= 0.5) {
            (true, false) => false_shadow += 1,
            (false, true) => false_lit += 1,
            _ => {}
        }
        b.1 += (lit != (v >= 0.5)) as u64;
        if umbra[i] {
            umbra_n += 1;
            if v > 0.1 {
                bleed += 1;
            }
        }
    }
    let pct = |k: usize, d: usize| 100.0 * k as f64 / d.max(1) as f64;
    ShadowRow {
        scene: String::new(),
        technique: String::new(),
        texels: 0,
        resolution: 0,
        layers: 0,
        misclassified_pct: pct(false_lit + false_shadow, n),
        misclassified_ci95: ratio_ci95(&blocks),
        reference_shadowed_pct: pct(shadowed, n),
        vacuous: is_vacuous(n, pct(shadowed, n)),
        false_lit_pct: pct(false_lit, n),
        false_shadow_pct: pct(false_shadow, n),
        umbra_bleeding_pct: pct(bleed, umbra_n),
        gpu_ms: None,
        warp_fallbacks: 0,
        sun_azimuth_deg: None,
        visibility_mae: None,
        penumbra_mae: None,
        penumbra_width_corr: None,
    }
}

/// Whether `scored` pixels with `shadowed_pct` of them shadowed in the
/// reference make a vacuous view (see [`ShadowRow::vacuous`]).
pub fn is_vacuous(scored: usize, shadowed_pct: f64) -> bool {
    scored == 0 || shadowed_pct < VACUOUS_PCT || 100.0 - shadowed_pct < VACUOUS_PCT
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interval_counts_blocks_not_pixels() {
        // Two blocks of 100 pixels, 0 and 20 misclassified: p = 0.1, and
        // the blocks disagree by 10 pixels each way.
        let ci = ratio_ci95(&[(100, 0), (100, 20), (0, 0)]);
        assert!((ci - 19.6).abs() < 1e-9, "{ci}");
        assert_eq!(ratio_ci95(&[(100, 10), (100, 10)]), 0.0);
        assert!(ratio_ci95(&[(100, 10)]).is_nan());
        // Through score: a 32x16 frame is two blocks side by side.
        let reference = vec![Some(true); 32 * 16];
        let r = score(&reference, &[false; 512], 32, |i| {
            Some(if i % 32 < 16 && i % 8 == 0 { 0.0 } else { 1.0 })
        });
        assert!((r.misclassified_pct - 6.25).abs() < 1e-9);
        // Blocks of 32 and 0 against 16 expected each: SE = 2 · 16 / 512.
        assert!(
            (r.misclassified_ci95 - 1.96 * 6.25).abs() < 1e-9,
            "{}",
            r.misclassified_ci95
        );
    }

    #[test]
    fn views_without_shadow_or_without_light_are_vacuous() {
        let lit = |n: usize| vec![Some(true); n];
        let mut reference = lit(1000);
        let umbra = vec![false; 1000];
        let scored = |r: &[Option<bool>]| score(r, &umbra, 8, |_| Some(1.0));
        assert!(scored(&reference).vacuous);
        // 0.9% shadowed: still vacuous; 1.5%: not.
        reference[..9].fill(Some(false));
        assert!(scored(&reference).vacuous);
        reference[..15].fill(Some(false));
        assert!(!scored(&reference).vacuous);
        // All but 0.5% shadowed, or nothing scored at all.
        reference[..995].fill(Some(false));
        assert!(scored(&reference).vacuous);
        assert!(score(&reference, &umbra, 8, |_| None).vacuous);
    }
}
