//! Every shadow-pass shader: the depth pass, each moment filter's moment
//! pass and the moment prefilter at each radius, composed from the built-in
//! sources or a source tree (shader hot reload) and validated up front.

use super::filters::FilterDescriptor;
use crate::shader::{self, Composed};
use crate::{Error, Result};
use std::collections::HashMap;

/// The depth pass shader.
pub fn depth_shader() -> Result<crate::shader::Composed> {
    depth_shader_from(None)
}

/// [`depth_shader`] with its sources read from `dir` when given (shader
/// hot reload; see [`crate::shader::source`]).
pub fn depth_shader_from(dir: Option<&std::path::Path>) -> Result<crate::shader::Composed> {
    let file = "shadow/depth.wgsl";
    let src = crate::shader::source(dir, file, include_str!("depth.wgsl"))?;
    crate::shader::compose_from(file, &src, &[], dir)
}

/// Blur radii the moment prefilter has shaders for (`gaussian_weights`
/// stops at 4).
const BLUR_RADII: std::ops::RangeInclusive<u32> = 0..=4;

/// Every shadow-pass shader (depth, moments, each blur), composed from a
/// source tree and validated up front, so that pipelines made from them
/// later cannot fail (shader hot reload).
#[derive(Clone)]
pub struct ShadowShaders {
    pub(crate) depth: crate::shader::Composed,
    /// The moment pass of each built-in moment filter, by name.
    moments: HashMap<&'static str, crate::shader::Composed>,
    /// By (radius, split moments).
    blur: HashMap<(u32, bool), crate::shader::Composed>,
    /// The compute prefilter by (radius, split moments, storage format).
    prefilter: HashMap<(u32, bool, wgpu::TextureFormat), crate::shader::Composed>,
}

impl ShadowShaders {
    /// Reads and composes every shadow shader from `dir`, and validates each
    /// with naga: the first error, naming its file, fails the whole set.
    pub fn compose(dir: Option<&std::path::Path>) -> Result<ShadowShaders> {
        let valid = |c: crate::shader::Composed| c.validate().map(|_| c).map_err(Error::Gpu);
        let mut blur = HashMap::new();
        for radius in BLUR_RADII {
            for split in [false, true] {
                let c = blur_shader_from(radius, split, dir)?;
                blur.insert((radius, split), valid(c)?);
            }
        }
        let mut prefilter = HashMap::new();
        for radius in BLUR_RADII {
            for (split, format) in PREFILTER_FORMATS {
                let c = prefilter_shader_from(radius, split, format, dir)?;
                prefilter.insert((radius, split, format), valid(c)?);
            }
        }
        let mut moments = HashMap::new();
        for f in super::filters::ALL.iter().filter(|f| f.moments().is_some()) {
            let c = moment_pass_shader_from(f, dir)?;
            moments.insert(f.name(), valid(c)?);
        }
        Ok(ShadowShaders {
            depth: valid(depth_shader_from(dir)?)?,
            moments,
            blur,
            prefilter,
        })
    }

    /// How many shaders the set holds.
    pub fn count(&self) -> usize {
        1 + self.moments.len() + self.blur.len() + self.prefilter.len()
    }

    /// The moment pass of `filter`, where the set has one (a filter that is
    /// not built in gets its built-in shader).
    pub(crate) fn moments(&self, filter: &FilterDescriptor) -> Option<crate::shader::Composed> {
        self.moments.get(filter.name()).cloned()
    }

    /// The prefilter for `radius` (clamped to the radii composed).
    pub(crate) fn blur(&self, radius: u32, split: bool) -> crate::shader::Composed {
        let r = radius.min(*BLUR_RADII.end());
        self.blur[&(r, split)].clone()
    }

    /// The compute prefilter for `radius` (clamped as [`Self::blur`]),
    /// where the set has one for `format`.
    pub(crate) fn prefilter(
        &self,
        radius: u32,
        split: bool,
        format: wgpu::TextureFormat,
    ) -> Option<crate::shader::Composed> {
        let r = radius.min(*BLUR_RADII.end());
        self.prefilter.get(&(r, split, format)).cloned()
    }
}

/// The moment formats the compute prefilter writes, with whether their
/// moments are split into halves: those that hold at most two moments. On
/// lavapipe four moments in compute (evsm, msm) cost as much as the
/// fragment prefilter or more, so they keep it (`docs/figures.md`).
pub const PREFILTER_FORMATS: [(bool, wgpu::TextureFormat); 3] = [
    (false, wgpu::TextureFormat::R32Float),
    (false, wgpu::TextureFormat::Rg32Float),
    (true, wgpu::TextureFormat::Rgba16Float),
];

/// Normalised Gaussian weights for offsets 0..=radius (σ = radius / 2, the
/// usual choice for a kernel of 2·radius + 1 taps).
pub fn gaussian_weights(radius: u32) -> [f32; 5] {
    let r = radius.min(4) as i32;
    let sigma = (r as f32 / 2.0).max(0.5);
    let mut w = [0f32; 5];
    for (i, slot) in w.iter_mut().enumerate().take(r as usize + 1) {
        *slot = (-(i as f32).powi(2) / (2.0 * sigma * sigma)).exp();
    }
    let total: f32 = w[0] + 2.0 * w[1..].iter().sum::<f32>();
    w.map(|x| x / total)
}

/// The bilinear fetches of a radius-`radius` Gaussian on one side of the
/// centre, as (offset in texels, weight); the first is the centre itself.
/// Taps k and k + 1 merge into one fetch at (k·w_k + (k+1)·w_{k+1}) /
/// (w_k + w_{k+1}) with weight w_k + w_{k+1}.
pub fn linear_taps(radius: u32) -> Vec<(f32, f32)> {
    let r = radius.min(4) as usize;
    let w = gaussian_weights(radius);
    let mut taps = vec![(0.0, w[0])];
    let mut k = 1;
    while k <= r {
        if k < r {
            let sum = w[k] + w[k + 1];
            taps.push(((k as f32 * w[k] + (k + 1) as f32 * w[k + 1]) / sum, sum));
            k += 2;
        } else {
            taps.push((k as f32, w[k]));
            k += 1;
        }
    }
    taps
}

/// The moment pass shader of the moment filter `filter`.
pub fn moment_pass_shader(filter: &FilterDescriptor) -> Result<Composed> {
    moment_pass_shader_from(filter, None)
}

/// [`moment_pass_shader`] with its sources read from `dir` when given
/// (shader hot reload; see [`shader::source`]).
pub fn moment_pass_shader_from(
    filter: &FilterDescriptor,
    dir: Option<&std::path::Path>,
) -> Result<Composed> {
    let file = "shadow/moments.wgsl";
    let src = shader::source(dir, file, include_str!("moments.wgsl"))?;
    let module = super::filters::moment_module(filter, dir)?
        .ok_or_else(|| Error::Gpu(format!("{} reads no moment map", filter.name())))?;
    let path = format!("{file} + {}", filter.name());
    shader::compose_with(&path, &src, &[], dir, &[module])
}

/// The prefilter shader for a radius, its taps as constants; `split`: the
/// moments are stored as two halves each (see `split.wgsl`).
pub fn blur_shader(radius: u32, split: bool) -> Result<Composed> {
    blur_shader_from(radius, split, None)
}

/// [`blur_shader`] with its sources read from `dir` when given.
pub fn blur_shader_from(
    radius: u32,
    split: bool,
    dir: Option<&std::path::Path>,
) -> Result<Composed> {
    let taps = linear_taps(radius);
    let mut offsets = [0f32; 3];
    let mut weights = [0f32; 3];
    for (i, (o, w)) in taps.iter().enumerate() {
        offsets[i] = *o;
        weights[i] = *w;
    }
    let list = |v: [f32; 3]| v.map(|x| format!("{x:?}")).join(", ");
    let constants = format!(
        "\nconst TAPS: i32 = {};\nconst SPLIT: bool = {split};\nconst OFFSETS = array<f32, 3>({});\nconst WEIGHTS = array<f32, 3>({});\n",
        taps.len(),
        list(offsets),
        list(weights)
    );
    let file = "shadow/blur.wgsl";
    let source = shader::source(dir, file, include_str!("blur.wgsl"))? + &constants;
    shader::compose_from(file, &source, &[], dir)
}

/// The compute prefilter (`prefilter.wgsl`) for a radius, writing
/// `format`; `split` as for [`blur_shader`].
pub fn prefilter_shader(radius: u32, split: bool, format: wgpu::TextureFormat) -> Result<Composed> {
    prefilter_shader_from(radius, split, format, None)
}

/// [`prefilter_shader`] with its sources read from `dir` when given.
pub fn prefilter_shader_from(
    radius: u32,
    split: bool,
    format: wgpu::TextureFormat,
    dir: Option<&std::path::Path>,
) -> Result<Composed> {
    let r = radius.min(4);
    let weights = gaussian_weights(r).map(|x| format!("{x:?}")).join(", ");
    let (storage, raw) = prefilter_format(format)
        .ok_or_else(|| Error::Gpu(format!("no compute prefilter writes {format:?}")))?;
    let constants = format!(
        "\nconst RADIUS: u32 = {r}u;\nconst SPLIT: bool = {split};\nconst WEIGHTS = array<f32, 5>({weights});\n\
         @group(0) @binding(1) var dst: texture_storage_2d_array<{storage}, write>;\n\
         @group(0) @binding(2) var mip1: texture_storage_2d_array<{storage}, write>;\n{raw}\n"
    );
    let file = "shadow/prefilter.wgsl";
    let source = shader::source(dir, file, include_str!("prefilter.wgsl"))? + &constants;
    shader::compose_from(file, &source, &[], dir)
}

/// A moment format's WGSL storage texel format, and the raw buffer of its
/// texels (binding 0) with `texel(i)`, which decodes one.
fn prefilter_format(format: wgpu::TextureFormat) -> Option<(&'static str, String)> {
    use wgpu::TextureFormat::*;
    const DECL: &str = "@group(0) @binding(0) var<storage, read> raw: array<";
    Some(match format {
        R32Float => ("r32float", "f32>;\nfn texel(i: u32) -> vec4<f32> { return vec4(raw[i], 0.0, 0.0, 0.0); }"),
        Rg32Float => ("rg32float", "vec2<f32>>;\nfn texel(i: u32) -> vec4<f32> { return vec4(raw[i], 0.0, 0.0); }"),
        // Decoded by hand: naga asks unpack2x16float for a capability.
        Rgba16Float => ("rgba16float", "vec2<u32>>;\nfn texel(i: u32) -> vec4<f32> {\n    let v = raw[i];\n    return vec4(half(v.x), half(v.x >> 16u), half(v.y), half(v.y >> 16u));\n}"),
        _ => return None,
    })
    .map(|(s, r)| (s, format!("{DECL}{r}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_taps_reproduce_the_discrete_gaussian() {
        for radius in 0..=4u32 {
            let w = gaussian_weights(radius);
            let taps = linear_taps(radius);
            assert_eq!(taps.len(), radius as usize / 2 + radius as usize % 2 + 1);
            // A bilinear fetch at offset o splits its weight between the
            // texels floor(o) and floor(o) + 1; summing the fetches must give
            // back the discrete weights.
            let mut rebuilt = [0f32; 6];
            for (o, wt) in &taps {
                let k = o.floor() as usize;
                let f = o - o.floor();
                rebuilt[k] += wt * (1.0 - f);
                rebuilt[k + 1] += wt * f;
            }
            for k in 0..5 {
                assert!((rebuilt[k] - w[k]).abs() < 1e-6, "radius {radius}, tap {k}");
            }
            let total: f32 = taps[0].1 + 2.0 * taps[1..].iter().map(|t| t.1).sum::<f32>();
            assert!((total - 1.0).abs() < 1e-5);
        }
    }
}
