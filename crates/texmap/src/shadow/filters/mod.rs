//! Shadow-map filters as data. A filter is one module here: a
//! [`FilterDescriptor`] in `<name>.rs` and one WGSL function,
//! `filter_<name>(c: ShadowCoord, layer: u32) -> f32`, in `<name>.wgsl`.
//! The lookup (`shadow/lookup.wgsl`) picks the layer, the coordinates and
//! the normal offset and calls it; the shadow pass draws the map the
//! descriptor asks for (depth, or moments with their own moment-pass
//! function); the command line, the viewer, `info --json`, the gallery and
//! the evaluations list it from [`ALL`].

use super::descriptor::ShadowDescriptor;
use super::param::{Access, ShadowParam};
use crate::param_value::ParamValue;

/// Declares the built-in filter modules and [`ALL`] in one list: adding a
/// filter is one name here.
macro_rules! filters {
    ($($module:ident :: $descriptor:ident),* $(,)?) => {
        $(pub mod $module;)*
        /// Every built-in filter, in the order names and reports list them.
        pub static ALL: &[&FilterDescriptor] = &[$(&$module::$descriptor),*];
    };
}

filters![
    basic::BASIC,
    pcf::PCF,
    pcss::PCSS,
    vsm::VSM,
    evsm::EVSM,
    msm::MSM,
];

/// The built-in filters' names as prose: `basic, pcf, vsm or evsm`.
pub fn names_prose() -> String {
    let names: Vec<&str> = ALL.iter().map(|f| f.name()).collect();
    match names.split_last() {
        Some((last, [])) => last.to_string(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}

/// The uniform block a filter reads (`FilterParams` in
/// `shader/shared.wgsl`: two vec4s), packed by [`FilterDescriptor::pack`].
pub type FilterBlock = [[f32; 4]; 2];

/// How the map a filter reads is stored, once the adapter is known.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MapSetup {
    /// Moments are stored at 16 bits (no filterable 32-bit floats, or
    /// `--moments f16`).
    pub half: bool,
    /// ... as 16-bit fixed point (RGBA16Unorm; see
    /// [`MomentMap::unorm_at_16`]).
    pub unorm: bool,
}

/// The map a filter reads.
#[derive(Debug)]
pub enum FilterMap {
    /// The depth map, through a comparison sampler (`shadow_map`,
    /// `shadow_bilinear`).
    Depth,
    /// Moments of depth, rendered by a moment pass, prefiltered with a
    /// separable Gaussian and mip-mapped (`shadow_moments`,
    /// `moment_sampler`).
    Moments(MomentMap),
}

/// How a moment filter's map is made.
#[derive(Debug)]
pub struct MomentMap {
    /// Channels at 32 bits: 1 (R32Float), 2 (RG32Float) or 4
    /// (RGBA32Float). At 16 bits every moment map is RGBA16Float.
    pub channels: u32,
    /// At 16 bits, two moments are kept as a rounded half and its residual
    /// each (`shadow/split.wgsl`), which the prefilter blurs as sums.
    pub split_at_half: bool,
    /// At 16 bits, the moments (mapped into [0, 1] by the filter) are
    /// stored as RGBA16Unorm where the adapter renders and filters it,
    /// else as RGBA16Float.
    pub unorm_at_16: bool,
    /// A function of the filter's WGSL, `fn(depth: f32, p: FilterParams)
    /// -> vec4<f32>`: the moments of one depth (the map's depth for
    /// directional lights, distance / far for perspective ones). That WGSL
    /// is composed into the moment pass too, so it imports `FilterParams`.
    pub entry: &'static str,
    /// The moments of the far plane (depth 1), which empty texels hold so
    /// the blur pulls no phantom occluders in at silhouettes.
    pub far: fn(&FilterBlock) -> [f32; 4],
    /// The parameter whose value is the prefilter's kernel width; `None`:
    /// the filter reads the moments as rasterised, without prefilter or
    /// mips (`pcss` reads raw depth).
    pub blur: Option<&'static ShadowParam>,
    /// How the viewer's inset shows the map as depth.
    pub display: MomentDisplay,
}

/// How depth is read back from a moment map for display.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MomentDisplay {
    /// Depth in x.
    Depth,
    /// Depth as x + y (16-bit split moments).
    SplitDepth,
    /// exp(c · depth) in x.
    Exponential,
}

/// One shadow-map filter.
#[derive(Debug)]
pub struct FilterDescriptor {
    /// Its name, docs and parameters, as every part of a technique has them
    /// (`part.part` is [`super::descriptor::ShadowPart::Filter`]).
    pub part: ShadowDescriptor,
    /// WGSL defining `entry`, `fn(c: ShadowCoord, layer: u32) -> f32`: the
    /// visibility (1 = lit) of the receiver at `c` in map layer `layer`.
    /// It imports what it reads from `texmap::shadow_bindings`.
    pub wgsl: &'static str,
    pub entry: &'static str,
    pub map: FilterMap,
    /// The normal offset, in shadow-map texels at grazing light, that its
    /// taps need ([`super::ShadowBias::for_filter`]).
    pub normal_offset: f32,
    /// The parameter that sizes its kernel, written into labels
    /// (`pcf 5x5`).
    pub size_param: Option<&'static ShadowParam>,
    /// Kernel sizes `eval shadow` scores the single-map filter at by
    /// default (none: its default alone).
    pub eval_sizes: &'static [u32],
    /// Its uniform block from its values and the map's storage.
    pub pack: fn(&ShadowFilter, MapSetup) -> FilterBlock,
    /// How far from the receiver's map position its taps read, in map
    /// texels, for its values; infinite where a prefilter or mips carry
    /// texels from anywhere in the map. The shadow pass drops casters that
    /// cannot come within that reach of a receiver ([`super::cull`]).
    pub reach: fn(&ShadowFilter) -> f32,
}

impl FilterDescriptor {
    pub fn name(&self) -> &'static str {
        self.part.about.name
    }

    /// Whether it reads a moment map.
    pub fn moments(&self) -> Option<&MomentMap> {
        match &self.map {
            FilterMap::Moments(m) => Some(m),
            FilterMap::Depth => None,
        }
    }

    /// Its own parameters (kept in the filter), in the order they are
    /// listed.
    pub fn own_params(&self) -> impl Iterator<Item = &'static ShadowParam> + '_ {
        self.part
            .params
            .iter()
            .copied()
            .filter(|p| p.access == Access::Filter)
    }
}

/// Most parameters a filter may keep.
pub const MAX_FILTER_PARAMS: usize = 6;

/// A filter with its parameters' values: the lookup a technique uses.
#[derive(Clone, Copy)]
pub struct ShadowFilter {
    descriptor: &'static FilterDescriptor,
    /// By the order of [`FilterDescriptor::own_params`]; `None` is the
    /// parameter's default.
    values: [Option<ParamValue>; MAX_FILTER_PARAMS],
}

impl ShadowFilter {
    /// `descriptor` with its defaults.
    pub const fn new(descriptor: &'static FilterDescriptor) -> Self {
        ShadowFilter {
            descriptor,
            values: [None; MAX_FILTER_PARAMS],
        }
    }

    pub fn descriptor(&self) -> &'static FilterDescriptor {
        self.descriptor
    }

    pub fn name(&self) -> &'static str {
        self.descriptor.name()
    }

    /// Whether this is the filter `d`.
    pub fn is(&self, d: &FilterDescriptor) -> bool {
        std::ptr::eq(self.descriptor, d) || self.descriptor.name() == d.name()
    }

    fn index(&self, p: &ShadowParam) -> Option<usize> {
        self.descriptor.own_params().position(|q| q.flag == p.flag)
    }

    /// The value of its own parameter `p`; `None` where it has none.
    pub fn get(&self, p: &ShadowParam) -> Option<ParamValue> {
        let i = self.index(p)?;
        self.values[i].or_else(|| p.default_value())
    }

    /// Sets its own parameter `p`, unchecked; `false` where it has none.
    pub fn set(&mut self, p: &ShadowParam, v: ParamValue) -> bool {
        match self.index(p) {
            Some(i) if i < MAX_FILTER_PARAMS => {
                self.values[i] = Some(v);
                true
            }
            _ => false,
        }
    }

    /// The filter with `p` set to `v` (for code that builds techniques;
    /// [`super::ShadowSettings::validate`] checks the value).
    pub fn with(mut self, p: &ShadowParam, v: impl Into<ParamValue>) -> Self {
        let set = self.set(p, v.into());
        assert!(set, "{} has no parameter --{}", self.name(), p.flag);
        self
    }

    /// Its kernel size, where it has one ([`FilterDescriptor::size_param`]).
    pub fn size(&self) -> Option<u32> {
        self.get(self.descriptor.size_param?)
            .map(ParamValue::as_u32)
    }

    /// Its uniform block.
    pub fn pack(&self, setup: MapSetup) -> FilterBlock {
        (self.descriptor.pack)(self, setup)
    }

    /// Checks every own value against its parameter's kind.
    pub fn validate(&self) -> crate::Result<()> {
        for p in self.descriptor.own_params() {
            if let Some(v) = self.get(p) {
                p.check(v)?;
            }
        }
        Ok(())
    }
}

impl PartialEq for ShadowFilter {
    fn eq(&self, other: &Self) -> bool {
        self.is(other.descriptor)
            && self
                .descriptor
                .own_params()
                .all(|p| self.get(p) == other.get(p))
    }
}

impl std::fmt::Debug for ShadowFilter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut s = f.debug_struct("ShadowFilter");
        s.field("name", &self.name());
        for p in self.descriptor.own_params() {
            s.field(p.flag, &self.get(p));
        }
        s.finish()
    }
}

/// The WGSL of `d`: from `dir`'s `shadow/filters/<name>.wgsl` when that
/// file exists (shader hot reload), else the descriptor's.
fn wgsl_of(d: &FilterDescriptor, dir: Option<&std::path::Path>) -> crate::Result<String> {
    let own = format!("shadow/filters/{}.wgsl", d.name().replace('-', "_"));
    match dir {
        Some(dir) if dir.join(&own).is_file() => crate::shader::source(Some(dir), &own, d.wgsl),
        _ => Ok(d.wgsl.to_string()),
    }
}

/// The modules the forward shader's lookup needs: `texmap::shadow_filter`,
/// whose `filter_visibility` calls `filter`'s function (lit everywhere
/// without one), and the lookup itself (`shadow/lookup.wgsl`).
pub fn lookup_modules(
    filter: Option<&FilterDescriptor>,
    dir: Option<&std::path::Path>,
) -> crate::Result<Vec<crate::shader::Module>> {
    let (file, body, entry) = match filter {
        Some(d) => (
            format!("shadow/filters/{}.wgsl", d.name()),
            wgsl_of(d, dir)?,
            d.entry,
        ),
        None => (
            "shadow/filters (none)".to_string(),
            "#import texmap::shadow_bindings::ShadowCoord\nfn filter_none(c: ShadowCoord, layer: u32) -> f32 {\n    return 1.0;\n}\n".to_string(),
            "filter_none",
        ),
    };
    let source = format!(
        "#define_import_path texmap::shadow_filter\n{body}\nfn filter_visibility(c: ShadowCoord, layer: u32) -> f32 {{\n    return {entry}(c, layer);\n}}\n"
    );
    let lookup = crate::shader::source(dir, "shadow/lookup.wgsl", include_str!("../lookup.wgsl"))?;
    Ok(vec![
        crate::shader::Module { file, source },
        crate::shader::Module {
            file: "shadow/lookup.wgsl".into(),
            source: lookup,
        },
    ])
}

/// The module the moment pass of `d` calls, `texmap::moment_filter`, whose
/// `filter_moments` calls its moment function; `None` for a depth filter.
pub fn moment_module(
    d: &FilterDescriptor,
    dir: Option<&std::path::Path>,
) -> crate::Result<Option<crate::shader::Module>> {
    let Some(m) = d.moments() else {
        return Ok(None);
    };
    let source = format!(
        "#define_import_path texmap::moment_filter\n{}\nfn filter_moments(depth: f32, p: FilterParams) -> vec4<f32> {{\n    return {}(depth, p);\n}}\n",
        wgsl_of(d, dir)?,
        m.entry
    );
    Ok(Some(crate::shader::Module {
        file: format!("shadow/filters/{}.wgsl", d.name()),
        source,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_filter_is_named_for_its_entry_and_keeps_its_parameters() {
        for d in ALL {
            assert_eq!(d.entry, format!("filter_{}", d.name().replace('-', "_")));
            assert!(d.own_params().count() <= MAX_FILTER_PARAMS, "{}", d.name());
            let f = ShadowFilter::new(d);
            f.validate().unwrap();
            for p in d.own_params() {
                assert_eq!(f.get(p), p.default_value(), "{} --{}", d.name(), p.flag);
            }
            if let Some(m) = d.moments() {
                if let Some(blur) = m.blur {
                    assert!(d.part.params.iter().any(|p| p.flag == blur.flag));
                }
                assert!(matches!(m.channels, 1 | 2 | 4), "{}", d.name());
            }
            if let Some(p) = d.size_param {
                assert!(d.own_params().any(|q| q.flag == p.flag), "{}", d.name());
            }
        }
    }
}
