//! Penumbra width against occluder height on `poles`: whether a soft
//! shadow hardens toward contact (Fernando 2005). Each post's shadow tip is
//! cast by its top edge, so a physically based penumbra there is as wide
//! as the post is tall times the sun's angular diameter over sin² of its
//! elevation; a filter of one width gives the same width at every post.
//!
//! The width is measured on the image: visibility, interpolated between
//! pixel centres, is read along the sun's horizontal direction through the
//! tip, at three points across the post, and the distance between its 0.1
//! and 0.9 crossings is the width there.
//! [`width_correlation`] is Pearson's correlation, over the posts, between
//! the mean width and the height: near 1 for a contact-hardening shadow,
//! near 0 (or 0, where every width is the same) for a uniform filter.

use crate::scene::poles::{posts, sun_direction, Post};
use crate::scene::Camera;
use glam::{Vec2, Vec3, Vec4};

/// Visibility thresholds whose crossings bound the penumbra.
pub const LOW: f32 = 0.1;
pub const HIGH: f32 = 0.9;

/// Each post's height and its penumbra's mean width at the shadow's tip
/// (world units on the ground), where at least one of its three profiles
/// crossed both thresholds. `visibility(pixel index)` is `None` where the
/// pixel is not scored.
pub fn tip_widths(
    camera: &Camera,
    (width, height): (u32, u32),
    visibility: impl Fn(usize) -> Option<f32>,
) -> Vec<(f32, f32)> {
    let world_to_clip = camera.world_to_clip(width as f32 / height as f32);
    // Bilinear between pixel centres, so that crossings fall between
    // pixels rather than on their edges (a width of a pixel or two would
    // otherwise grow with the pixel's footprint, that is with distance).
    let at = |p: Vec3| -> Option<f32> {
        let c = world_to_clip * Vec4::new(p.x, p.y, p.z, 1.0);
        if c.w <= 0.0 {
            return None;
        }
        let ndc = Vec2::new(c.x / c.w, c.y / c.w);
        let fx = (ndc.x + 1.0) * 0.5 * width as f32 - 0.5;
        let fy = (1.0 - ndc.y) * 0.5 * height as f32 - 0.5;
        let (x0, y0) = (fx.floor(), fy.floor());
        if x0 < 0.0 || y0 < 0.0 || x0 + 1.0 >= width as f32 || y0 + 1.0 >= height as f32 {
            return None;
        }
        let (tx, ty) = (fx - x0, fy - y0);
        let texel = |dx: usize, dy: usize| {
            visibility((y0 as usize + dy) * width as usize + x0 as usize + dx)
        };
        let top = texel(0, 0)? * (1.0 - tx) + texel(1, 0)? * tx;
        let bottom = texel(0, 1)? * (1.0 - tx) + texel(1, 1)? * tx;
        Some(top * (1.0 - ty) + bottom * ty)
    };
    posts()
        .iter()
        .filter_map(|post| {
            let widths: Vec<f32> = [-0.5, 0.0, 0.5]
                .iter()
                .filter_map(|&across| profile_width(post, across, &at))
                .collect();
            (!widths.is_empty()).then(|| {
                (
                    post.height,
                    widths.iter().sum::<f32>() / widths.len() as f32,
                )
            })
        })
        .collect()
}

/// The width between the `LOW` and `HIGH` crossings of visibility along
/// the sun's horizontal direction through `post`'s shadow tip, `across`
/// half-sides off its axis.
fn profile_width(post: &Post, across: f32, at: &impl Fn(Vec3) -> Option<f32>) -> Option<f32> {
    let sun = sun_direction();
    let along = Vec3::new(sun.x, 0.0, sun.z).normalize();
    let side = Vec3::Y.cross(along);
    // Where the top edge on the far side of the post casts its shadow.
    let run = post.height * (sun.x * sun.x + sun.z * sun.z).sqrt() / -sun.y;
    let tip = Vec3::new(post.x, 0.0, post.z)
        + along * (post.half_side + run)
        + side * (across * post.half_side);
    // From inside the shadow (toward the post) out past the tip: 2 mm steps
    // over twice the widest penumbra the scene can have.
    let reach = 0.5 * post.height;
    let steps = (2.0 * reach / 0.002) as u32;
    let point = |k: u32| tip + along * (-reach + 2.0 * reach * k as f32 / steps as f32);
    let s = |k: u32| -reach + 2.0 * reach * k as f32 / steps as f32;
    let (mut low, mut high) = (None, None);
    let mut prev: Option<(f32, f32)> = None;
    for k in 0..=steps {
        let Some(v) = at(point(k) + Vec3::Y * 1e-3) else {
            prev = None;
            continue;
        };
        if let Some((s0, v0)) = prev {
            for (threshold, slot) in [(LOW, &mut low), (HIGH, &mut high)] {
                if slot.is_none() && v0 < threshold && v >= threshold {
                    let t = (threshold - v0) / (v - v0).max(1e-6);
                    *slot = Some(s0 + t * (s(k) - s0));
                }
            }
        }
        prev = Some((s(k), v));
    }
    Some((high? - low?).abs())
}

/// Widths whose standard deviation is under this share of their mean
/// count as equal: a correlation of their jitter (a hundredth of a pixel
/// for a hard edge) with height says nothing.
pub const EQUAL_WIDTHS: f64 = 0.02;

/// Pearson's correlation between the posts' heights and their widths:
/// `None` with fewer than three posts measured, 0 where the widths are
/// equal (within [`EQUAL_WIDTHS`]).
pub fn width_correlation(widths: &[(f32, f32)]) -> Option<f64> {
    if widths.len() < 3 {
        return None;
    }
    let n = widths.len() as f64;
    let mean = |f: fn(&(f32, f32)) -> f32| widths.iter().map(|w| f(w) as f64).sum::<f64>() / n;
    let (mh, mw) = (mean(|w| w.0), mean(|w| w.1));
    let (mut cov, mut vh, mut vw) = (0.0, 0.0, 0.0);
    for &(h, w) in widths {
        let (dh, dw) = (h as f64 - mh, w as f64 - mw);
        cov += dh * dw;
        vh += dh * dh;
        vw += dw * dw;
    }
    if vw.sqrt() <= EQUAL_WIDTHS * mw.abs() * n.sqrt() || vh <= 1e-12 {
        return Some(0.0);
    }
    Some(cov / (vh * vw).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::shadow::reference_fraction_in;
    use crate::reference::raytrace::Bvh;

    #[test]
    fn correlation_is_one_for_proportional_widths_and_zero_for_equal_ones() {
        let rising: Vec<(f32, f32)> = (1..6).map(|h| (h as f32, 0.03 * h as f32)).collect();
        assert!((width_correlation(&rising).unwrap() - 1.0).abs() < 1e-9);
        let flat: Vec<(f32, f32)> = (1..6).map(|h| (h as f32, 0.05)).collect();
        assert_eq!(width_correlation(&flat), Some(0.0));
        // A hundredth of the width of jitter, rising with height: equal.
        let jitter: Vec<(f32, f32)> = (1..6).map(|h| (h as f32, 0.05 + 1e-4 * h as f32)).collect();
        assert_eq!(width_correlation(&jitter), Some(0.0));
        assert_eq!(width_correlation(&rising[..2]), None);
    }

    /// The area-light reference on `poles` hardens toward contact: its tip
    /// widths follow the posts' heights and the similar-triangles width,
    /// θ·h / sin²(elevation).
    #[test]
    fn the_reference_penumbra_widens_with_the_posts_height() {
        let scene = crate::scene::poles::poles();
        let camera = scene.camera.unwrap();
        let size = (1280, 720);
        let fractions =
            reference_fraction_in(&Bvh::build(&scene), &camera, &scene.lights[0], size, 64);
        let widths = tip_widths(&camera, size, |i| fractions[i].map(|(f, _)| f));
        assert_eq!(widths.len(), posts().len(), "{widths:?}");
        let corr = width_correlation(&widths).unwrap();
        eprintln!("reference tip widths {widths:?}, correlation {corr:.3}");
        assert!(corr >= 0.95, "{corr}");
        let e = crate::scene::poles::SUN_ELEVATION_DEG.to_radians();
        let theta = crate::scene::poles::SUN_SIZE_DEG.to_radians();
        for (h, w) in widths {
            // The 0.1–0.9 part of a disk's penumbra spans 0.8 of it, less
            // at the ends of the chord: between 0.6 and 0.9 of the whole.
            let whole = theta * h / (e.sin() * e.sin());
            assert!(w > 0.5 * whole && w < 1.1 * whole, "{h}: {w} of {whole}");
        }
    }
}
