pub mod bake;
pub mod bench;
pub mod chart;
pub mod eval;
pub mod gallery;
pub mod groups;
pub mod info;
pub mod markdown;
pub mod render;
mod surface_args;

/// Flags every GPU subcommand takes.
#[derive(clap::Args, Clone, Debug)]
pub struct GpuArgs {
    /// Graphics API: vulkan, gl or auto (auto honours WGPU_BACKEND, then tries Vulkan, then GL).
    #[arg(long, default_value = "auto", value_parser = crate::args::parse_backend)]
    pub backend: texmap::gpu::BackendChoice,
}

/// Prints `{"adapter": …, "results": […]}` on stdout.
pub fn print_json(adapter: &texmap::gpu::AdapterSummary, results: serde_json::Value) {
    print_json_with(adapter, results, serde_json::Map::new());
}

/// [`print_json`] with more top-level fields beside `results`.
pub fn print_json_with(
    adapter: &texmap::gpu::AdapterSummary,
    results: serde_json::Value,
    extra: serde_json::Map<String, serde_json::Value>,
) {
    let mut doc = serde_json::json!({ "adapter": adapter.to_string(), "adapter_info": adapter, "results": results });
    if let Some(m) = doc.as_object_mut() {
        m.extend(extra);
    }
    // A closed stdout (`| head`) is not an error worth a panic.
    use std::io::Write;
    let _ = writeln!(
        std::io::stdout().lock(),
        "{}",
        serde_json::to_string_pretty(&doc).unwrap()
    );
}

pub use surface_args::SurfaceArgs;

use texmap::shadow::descriptor as sd;

/// A shadow flag's help, from its descriptor.
fn shadow_help(p: &sd::ShadowParam) -> String {
    let doc = p.doc.trim_end_matches('.');
    match (p.range, p.kind) {
        (_, "bool") => format!("{doc}."),
        ("", _) => format!("{doc} (default {}).", p.default),
        (range, _) => format!("{doc}: {range} (default {}).", p.default),
    }
}

/// Shadow-map parameters; their help comes from the shadow descriptors.
#[derive(clap::Args, Clone, Debug)]
pub struct ShadowArgs {
    #[command(flatten)]
    pub res: groups::ShadowResArgs,
    #[arg(long, help = shadow_help(&sd::PCF_KERNEL))]
    pub pcf_kernel: Option<u32>,
    #[arg(long, help = shadow_help(&sd::VSM_BLUR))]
    pub vsm_blur: Option<u32>,
    #[arg(long, help = shadow_help(&sd::VSM_ANISOTROPY))]
    pub vsm_anisotropy: Option<u16>,
    #[arg(long, help = shadow_help(&sd::BLEED))]
    pub bleed: Option<f32>,
    #[arg(long, help = shadow_help(&sd::MOMENTS))]
    pub moments: Option<String>,
    #[arg(long, help = shadow_help(&sd::SPLITS))]
    pub splits: Option<u32>,
    #[arg(long, help = shadow_help(&sd::SPLIT_SCHEME))]
    pub split_scheme: Option<String>,
    #[arg(long, help = shadow_help(&sd::SPLIT_BLEND))]
    pub split_blend: Option<f32>,
    #[arg(long, help = shadow_help(&sd::PSM_NEAR))]
    pub psm_near: Option<f32>,
    #[arg(long, help = shadow_help(&sd::STABILIZE))]
    pub stabilize: bool,
    #[arg(long, help = shadow_help(&sd::DEBUG_SPLITS))]
    pub debug_splits: bool,
}

impl ShadowArgs {
    /// The parameter flags given: each with its descriptor, its value as
    /// the flag's text, and the error when the technique lacks it.
    fn given(&self) -> Vec<(&'static sd::ShadowParam, String, &'static str)> {
        fn text<T: ToString>(v: &Option<T>) -> Option<String> {
            v.as_ref().map(T::to_string)
        }
        let moments = "--vsm-blur and --bleed need vsm or evsm";
        let splits = "--splits and --split-scheme need a pssm technique";
        [
            (
                &sd::PCF_KERNEL,
                text(&self.pcf_kernel),
                "--pcf-kernel needs a pcf technique",
            ),
            (&sd::VSM_BLUR, text(&self.vsm_blur), moments),
            (&sd::BLEED, text(&self.bleed), moments),
            (&sd::SPLITS, text(&self.splits), splits),
            (&sd::SPLIT_SCHEME, self.split_scheme.clone(), splits),
            (
                &sd::MOMENTS,
                self.moments.clone(),
                "--moments needs vsm or evsm",
            ),
            (
                &sd::VSM_ANISOTROPY,
                text(&self.vsm_anisotropy),
                "--vsm-anisotropy needs vsm or evsm",
            ),
            (
                &sd::SPLIT_BLEND,
                text(&self.split_blend),
                "--split-blend needs a pssm technique",
            ),
            (
                &sd::PSM_NEAR,
                text(&self.psm_near),
                "--psm-near needs a psm technique",
            ),
        ]
        .into_iter()
        .filter_map(|(p, v, needs)| v.map(|v| (p, v, needs)))
        .collect()
    }

    /// The settings for `--shadow NAME`, or `None` for `none`: each flag
    /// given is set through its descriptor (`ShadowSettings::set_param`).
    pub fn settings(&self, name: &str) -> anyhow::Result<Option<texmap::shadow::ShadowSettings>> {
        let Some(t) = texmap::shadow::ShadowTechnique::parse(name)? else {
            return Ok(None);
        };
        let mut s = texmap::shadow::ShadowSettings::new(t);
        s.resolution = self.res.resolution()?;
        s.stabilize = self.stabilize;
        s.debug_splits = self.debug_splits;
        let has = s.params();
        for (p, value, needs) in self.given() {
            if !has.iter().any(|q| q.flag == p.flag) {
                anyhow::bail!("invalid arguments: {needs}");
            }
            // The adapter's size limit is checked when rendering.
            s.set_param(p, &value, u32::MAX)?;
        }
        s.validate(u32::MAX)?;
        Ok(Some(s))
    }
}

#[cfg(test)]
mod descriptor_flag_tests {
    use clap::{Args, Command};

    /// Every parameter a surface or shadow descriptor declares is a flag of
    /// `render`, so descriptors and the command line cannot drift apart.
    #[test]
    fn every_descriptor_parameter_is_a_render_flag() {
        let cmd = super::render::RenderArgs::augment_args(Command::new("render"));
        let flags: Vec<String> = cmd
            .get_arguments()
            .filter_map(|a| a.get_long().map(str::to_string))
            .collect();
        let mut wanted: Vec<String> = texmap::surface::SurfaceTechnique::all_params()
            .iter()
            .map(|p| p.flag())
            .collect();
        for d in texmap::shadow::descriptor::PARTS {
            wanted.extend(d.params.iter().map(|p| p.flag.to_string()));
        }
        for w in wanted {
            assert!(flags.contains(&w), "render has no --{w}");
        }
    }
}
