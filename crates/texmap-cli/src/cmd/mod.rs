pub mod bake;
pub mod chart;
pub mod eval;
pub mod gallery;
pub mod info;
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
    let doc = serde_json::json!({ "adapter": adapter.to_string(), "adapter_info": adapter, "results": results });
    // A closed stdout (`| head`) is not an error worth a panic.
    use std::io::Write;
    let _ = writeln!(
        std::io::stdout().lock(),
        "{}",
        serde_json::to_string_pretty(&doc).unwrap()
    );
}

pub use surface_args::SurfaceArgs;

/// Shadow-map parameters.
#[derive(clap::Args, Clone, Debug)]
pub struct ShadowArgs {
    /// Side of each shadow map (each split's, for pssm).
    #[arg(long, default_value_t = 2048)]
    pub shadow_res: u32,
    /// PCF kernel: 1 (one bilinear tap), 3, 5 or 7.
    #[arg(long)]
    pub pcf_kernel: Option<u32>,
    /// VSM/EVSM Gaussian prefilter size: 1, 3, 5, 7 or 9 (default 5).
    #[arg(long)]
    pub vsm_blur: Option<u32>,
    /// VSM/EVSM anisotropic filtering: 1 (trilinear, default), 2, 4, 8 or 16.
    #[arg(long)]
    pub vsm_anisotropy: Option<u16>,
    /// VSM/EVSM light-bleeding reduction in [0, 1) (default 0.2).
    #[arg(long)]
    pub bleed: Option<f32>,
    /// vsm/evsm moment storage: auto (32-bit floats where they can be
    /// filtered), f32 or f16.
    #[arg(long)]
    pub moments: Option<String>,
    /// Number of pssm splits (1 to 8).
    #[arg(long)]
    pub splits: Option<u32>,
    /// pssm split scheme: uniform, log, practical or practical:LAMBDA.
    #[arg(long)]
    pub split_scheme: Option<String>,
    /// pssm: fade each split into the next over this share of its depth
    /// range (0 to 0.5; default 0, a sharp switch).
    #[arg(long)]
    pub split_blend: Option<f32>,
    /// Snap split frusta to texels so shadows do not swim.
    #[arg(long)]
    pub stabilize: bool,
    /// Colour pixels by pssm split.
    #[arg(long)]
    pub debug_splits: bool,
}

impl ShadowArgs {
    /// The settings for `--shadow NAME`, or `None` for `none`.
    pub fn settings(&self, name: &str) -> anyhow::Result<Option<texmap::shadow::ShadowSettings>> {
        use texmap::shadow::{ShadowFilter, ShadowSettings, ShadowTechnique};
        let Some(mut t) = ShadowTechnique::parse(name)? else {
            return Ok(None);
        };
        if let Some(k) = self.pcf_kernel {
            match &mut t.filter {
                ShadowFilter::Pcf { kernel } => *kernel = k,
                _ => anyhow::bail!("invalid arguments: --pcf-kernel needs a pcf technique"),
            }
        }
        if self.vsm_blur.is_some() || self.bleed.is_some() {
            match &mut t.filter {
                ShadowFilter::Vsm { blur, bleed } | ShadowFilter::Evsm { blur, bleed } => {
                    if let Some(v) = self.vsm_blur {
                        *blur = v;
                    }
                    if let Some(v) = self.bleed {
                        *bleed = v;
                    }
                }
                _ => anyhow::bail!("invalid arguments: --vsm-blur and --bleed need vsm or evsm"),
            }
        }
        if self.splits.is_some() || self.split_scheme.is_some() {
            let Some((n, scheme)) = &mut t.splits else {
                anyhow::bail!(
                    "invalid arguments: --splits and --split-scheme need a pssm technique"
                );
            };
            if let Some(v) = self.splits {
                *n = v;
            }
            if let Some(s) = &self.split_scheme {
                *scheme = s.parse()?;
            }
        }
        let mut s = ShadowSettings::new(t);
        if let Some(m) = &self.moments {
            if !matches!(
                t.filter,
                ShadowFilter::Vsm { .. } | ShadowFilter::Evsm { .. }
            ) {
                anyhow::bail!("invalid arguments: --moments needs vsm or evsm");
            }
            s.moment_precision = m.parse()?;
        }
        s.resolution = self.shadow_res;
        if let Some(a) = self.vsm_anisotropy {
            if !matches!(
                t.filter,
                ShadowFilter::Vsm { .. } | ShadowFilter::Evsm { .. }
            ) {
                anyhow::bail!("invalid arguments: --vsm-anisotropy needs vsm or evsm");
            }
            s.vsm_anisotropy = a;
        }
        if let Some(b) = self.split_blend {
            if t.splits.is_none() {
                anyhow::bail!("invalid arguments: --split-blend needs a pssm technique");
            }
            s.split_blend = b;
        }
        s.stabilize = self.stabilize;
        s.debug_splits = self.debug_splits;
        // The adapter's size limit is checked when rendering.
        s.validate(u32::MAX)?;
        Ok(Some(s))
    }
}
