//! Variance shadow maps (Donnelly & Lauritzen 2006) and exponential variance
//! shadow maps (Lauritzen & McCool 2008), the filtering math the GPU passes
//! mirror in WGSL.
//!
//! A VSM texel stores the moments (E(x), E(x²)) of the depths x it covers;
//! after any linear filter, Chebyshev's one-tailed inequality bounds the
//! fraction of the window that is at least as far as the receiver depth t:
//!
//! P(x ≥ t) ≤ p_max(t) = σ² / (σ² + (t − μ)²),   μ = E(x), σ² = E(x²) − E(x)²,
//!
//! for t > μ (Donnelly & Lauritzen 2006). For a single planar occluder over a
//! planar receiver the bound is exact.

/// The floor for the variance σ² in [`chebyshev_upper_bound`], in squared
/// depth units (depth in [0, 1]): a standard deviation of 0.001, ten times
/// the f32 rounding of E(x²) − E(x)² near depth 1, so flat lit surfaces do
/// not self-shadow from cancellation noise.
pub const DEFAULT_MIN_VARIANCE: f32 = 1e-6;

/// The default `amount` for [`reduce_light_bleeding`]: bounds below 0.2 are
/// taken as fully shadowed and the rest rescaled to [0, 1].
pub const DEFAULT_BLEED_REDUCTION: f32 = 0.2;

/// The default EVSM warp exponents (c⁺, c⁻) for 32-bit float moment textures:
/// e^(2·40) ≈ 5.5e34 still fits f32 (max 3.4e38) for the second moment.
/// 16-bit float targets use [`HALF_EVSM_EXPONENTS`].
pub const DEFAULT_EVSM_EXPONENTS: (f32, f32) = (40.0, 5.0);

/// EVSM exponents for 16-bit float moments: e^(2·5) ≈ 2.2e4 stays well
/// inside half floats (max 65504) for the second moment.
pub const HALF_EVSM_EXPONENTS: (f32, f32) = (5.0, 5.0);

/// The largest exponent whose second moment e^(2c) stays finite in f32;
/// [`evsm_warp`] clamps both exponents to [0, this].
pub const MAX_EVSM_EXPONENT_F32: f32 = 42.0;

/// Chebyshev's upper bound p_max on the lit fraction of a filter window with
/// depth moments `mean` = E(x) and `mean_sq` = E(x²) for a receiver at depth
/// `t` (Donnelly & Lauritzen 2006, one-tailed Chebyshev): 1 for t <= μ,
/// otherwise σ² / (σ² + (t − μ)²) with σ² = max(E(x²) − E(x)², `min_variance`).
/// Always in [0, 1]; non-finite moments count as lit.
pub fn chebyshev_upper_bound(mean: f32, mean_sq: f32, t: f32, min_variance: f32) -> f32 {
    if t <= mean || t.is_nan() || mean.is_nan() || !mean_sq.is_finite() {
        return 1.0;
    }
    let variance = (mean_sq - mean * mean).max(min_variance).max(0.0);
    let d = t - mean;
    let denominator = variance + d * d;
    if denominator > 0.0 && denominator.is_finite() {
        (variance / denominator).clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// linstep(`amount`, 1, `p`): maps visibility bounds below `amount` to 0 and
/// rescales the rest to [0, 1], cutting off the light bleeding of
/// [`chebyshev_upper_bound`] (Lauritzen, GPU Gems 3 ch. 8). `amount` >= 1
/// keeps only fully lit (p >= 1).
pub fn reduce_light_bleeding(p: f32, amount: f32) -> f32 {
    let amount = if amount.is_nan() {
        0.0
    } else {
        amount.max(0.0)
    };
    if amount >= 1.0 {
        return if p >= 1.0 { 1.0 } else { 0.0 };
    }
    let scaled = (p - amount) / (1.0 - amount);
    if scaled.is_nan() {
        1.0
    } else {
        scaled.clamp(0.0, 1.0)
    }
}

/// The EVSM warp of a depth in [0, 1] (Lauritzen & McCool 2008): the depth is
/// first mapped to d' = 2 d − 1 in [−1, 1], then to the positive warp e^(c⁺ d')
/// and the negative warp −e^(−c⁻ d'), both increasing in d. Exponents are
/// clamped to [0, [`MAX_EVSM_EXPONENT_F32`]].
pub fn evsm_warp(depth: f32, exponents: (f32, f32)) -> (f32, f32) {
    let (c_pos, c_neg) = clamp_exponents(exponents);
    let d = depth.clamp(0.0, 1.0) * 2.0 - 1.0;
    let d = if d.is_nan() { 1.0 } else { d };
    ((c_pos * d).exp(), -(-c_neg * d).exp())
}

/// The four EVSM moments [w⁺, (w⁺)², w⁻, (w⁻)²] a shadow-map texel at `depth`
/// stores before filtering.
pub fn evsm_moments(depth: f32, exponents: (f32, f32)) -> [f32; 4] {
    let (pos, neg) = evsm_warp(depth, exponents);
    [pos, pos * pos, neg, neg * neg]
}

/// The EVSM visibility of a receiver at `depth` from filtered `moments`
/// [E(w⁺), E((w⁺)²), E(w⁻), E((w⁻)²)]: the smaller of the two Chebyshev bounds
/// of the positive and negative warps. `min_variance` is in squared depth
/// units (as for [`chebyshev_upper_bound`]) and is scaled into each warp by
/// its slope, (c · w)², at the receiver.
pub fn evsm_visibility(
    moments: [f32; 4],
    depth: f32,
    exponents: (f32, f32),
    min_variance: f32,
) -> f32 {
    let (c_pos, c_neg) = clamp_exponents(exponents);
    let (pos, neg) = evsm_warp(depth, exponents);
    let min_variance_pos = min_variance * (c_pos * pos).powi(2);
    let min_variance_neg = min_variance * (c_neg * neg).powi(2);
    let p_pos = chebyshev_upper_bound(moments[0], moments[1], pos, min_variance_pos);
    let p_neg = chebyshev_upper_bound(moments[2], moments[3], neg, min_variance_neg);
    p_pos.min(p_neg)
}

fn clamp_exponents((c_pos, c_neg): (f32, f32)) -> (f32, f32) {
    let clamp = |c: f32| {
        if c.is_nan() {
            0.0
        } else {
            c.clamp(0.0, MAX_EVSM_EXPONENT_F32)
        }
    };
    (clamp(c_pos), clamp(c_neg))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TINY_VARIANCE: f32 = 1e-9;

    /// The depths of a filter window of `n` texels: `layers` lists (texel
    /// count, occluder depth) front to back, the remaining texels see `rest`.
    fn window(n: usize, layers: &[(usize, f32)], rest: f32) -> Vec<f32> {
        let mut depths: Vec<f32> = layers
            .iter()
            .flat_map(|&(count, depth)| std::iter::repeat_n(depth, count))
            .collect();
        depths.resize(n, rest);
        depths
    }

    /// E(x) and E(x²) of a window, as a box filter over a moment map gives.
    fn moments(depths: &[f32]) -> (f32, f32) {
        let n = depths.len() as f32;
        let mean = depths.iter().sum::<f32>() / n;
        let mean_sq = depths.iter().map(|d| d * d).sum::<f32>() / n;
        (mean, mean_sq)
    }

    fn evsm_filtered(depths: &[f32], exponents: (f32, f32)) -> [f32; 4] {
        let n = depths.len() as f32;
        let mut sum = [0.0f32; 4];
        for &d in depths {
            for (s, m) in sum.iter_mut().zip(evsm_moments(d, exponents)) {
                *s += m / n;
            }
        }
        sum
    }

    #[test]
    fn bound_is_exact_for_one_planar_occluder() {
        // μ = f d_o + (1 − f) d_r, σ² = f (1 − f)(d_r − d_o)², so
        // σ² / (σ² + (d_r − μ)²) = (1 − f): the lit fraction.
        let n = 64;
        for (d_o, d_r) in [(0.1, 0.9), (0.3, 0.5), (0.5, 0.6), (0.05, 0.3)] {
            for covered in [1, 8, 16, 32, 48, 60, 63] {
                let depths = window(n, &[(covered, d_o)], d_r);
                let (mean, mean_sq) = moments(&depths);
                let p = chebyshev_upper_bound(mean, mean_sq, d_r, TINY_VARIANCE);
                let lit = 1.0 - covered as f32 / n as f32;
                assert!(
                    (p - lit).abs() < 0.01,
                    "d_o {d_o} d_r {d_r} f {covered}/{n}: {p} vs {lit}"
                );
            }
        }
    }

    #[test]
    fn bound_is_one_in_front_of_the_mean() {
        assert_eq!(chebyshev_upper_bound(0.5, 0.25, 0.5, TINY_VARIANCE), 1.0);
        assert_eq!(chebyshev_upper_bound(0.5, 0.25, 0.2, TINY_VARIANCE), 1.0);
        assert!(chebyshev_upper_bound(0.5, 0.25, 0.6, TINY_VARIANCE) < 1e-3);
    }

    #[test]
    fn min_variance_softens_a_flat_window() {
        // A flat window (σ² = 0) just in front of the receiver: the floor
        // keeps it lit instead of acne.
        let p = chebyshev_upper_bound(0.5, 0.25, 0.5 + 1e-4, DEFAULT_MIN_VARIANCE);
        assert!(p > 0.98, "{p}");
    }

    #[test]
    fn bound_survives_degenerate_moments() {
        for (m, m2, t, v) in [
            (f32::NAN, 0.0, 0.5, 0.0),
            (0.5, f32::NAN, 0.6, 0.0),
            (0.5, 0.25, f32::NAN, 0.0),
            (0.5, 0.25, 0.5 + 1e-30, 0.0),
            (0.5, 0.1, 0.6, -1.0),
            (0.0, f32::INFINITY, 1.0, 0.0),
        ] {
            let p = chebyshev_upper_bound(m, m2, t, v);
            assert!((0.0..=1.0).contains(&p), "{m} {m2} {t} {v}: {p}");
        }
    }

    #[test]
    fn bleeding_reduction_is_a_linstep() {
        assert_eq!(reduce_light_bleeding(0.1, 0.2), 0.0);
        assert_eq!(reduce_light_bleeding(0.2, 0.2), 0.0);
        assert!((reduce_light_bleeding(0.6, 0.2) - 0.5).abs() < 1e-6);
        assert_eq!(reduce_light_bleeding(1.0, 0.2), 1.0);
        assert_eq!(reduce_light_bleeding(0.7, 0.0), 0.7);
        assert_eq!(reduce_light_bleeding(0.99, 1.0), 0.0);
        assert_eq!(reduce_light_bleeding(1.0, 1.0), 1.0);
        assert!(reduce_light_bleeding(f32::NAN, 0.2).is_finite());
    }

    #[test]
    fn evsm_warp_is_increasing_and_finite() {
        let (p0, n0) = evsm_warp(0.0, DEFAULT_EVSM_EXPONENTS);
        let (p1, n1) = evsm_warp(1.0, DEFAULT_EVSM_EXPONENTS);
        assert!((p0 - (-40f32).exp()).abs() < 1e-20 && (p1 / 40f32.exp() - 1.0).abs() < 1e-5);
        assert!((n0 + 5f32.exp()).abs() < 1e-3 && (n1 + (-5f32).exp()).abs() < 1e-6);
        let mut last = evsm_warp(0.0, DEFAULT_EVSM_EXPONENTS);
        for i in 1..=100 {
            let w = evsm_warp(i as f32 / 100.0, DEFAULT_EVSM_EXPONENTS);
            assert!(w.0 > last.0 && w.1 > last.1, "{i}");
            last = w;
        }
        for exponents in [DEFAULT_EVSM_EXPONENTS, (1e3, 1e3), (f32::NAN, -1.0)] {
            assert!(evsm_moments(1.0, exponents).iter().all(|m| m.is_finite()));
            assert!(evsm_moments(0.0, exponents).iter().all(|m| m.is_finite()));
        }
    }

    #[test]
    fn evsm_lights_an_unoccluded_receiver() {
        let depths = window(16, &[], 0.6);
        let v = evsm_visibility(
            evsm_filtered(&depths, DEFAULT_EVSM_EXPONENTS),
            0.6,
            DEFAULT_EVSM_EXPONENTS,
            DEFAULT_MIN_VARIANCE,
        );
        assert!(v > 0.99, "{v}");
    }

    #[test]
    fn evsm_bleeds_less_than_vsm_under_two_occluders() {
        // Occluder A (depth a) partly covers occluder B (depth b), which
        // partly covers the receiver (depth r): the window at the receiver
        // sees a fraction of A, of B and of the receiver itself; only the
        // receiver's own texels are lit. VSM bleeds light through B where
        // A's edge crosses it; EVSM's exponential warp suppresses that.
        let n = 64;
        for (a, b, r) in [(0.2, 0.5, 0.6), (0.1, 0.4, 0.45), (0.3, 0.7, 0.8)] {
            for (na, nb) in [(32, 32), (16, 48), (24, 32), (8, 40)] {
                let depths = window(n, &[(na, a), (nb, b)], r);
                let truth = 1.0 - (na + nb) as f32 / n as f32;
                let (mean, mean_sq) = moments(&depths);
                let vsm = chebyshev_upper_bound(mean, mean_sq, r, DEFAULT_MIN_VARIANCE);
                let filtered = evsm_filtered(&depths, DEFAULT_EVSM_EXPONENTS);
                let evsm =
                    evsm_visibility(filtered, r, DEFAULT_EVSM_EXPONENTS, DEFAULT_MIN_VARIANCE);
                let (vsm_err, evsm_err) = ((vsm - truth).abs(), (evsm - truth).abs());
                assert!(
                    evsm_err < vsm_err && evsm_err < 0.05,
                    "a {a} b {b} r {r} A {na} B {nb}: truth {truth} vsm {vsm} evsm {evsm}"
                );
            }
        }
    }
}
