pub mod bake;
pub mod bench;
pub mod chart;
pub mod eval;
pub mod gallery;
pub mod groups;
pub mod info;
pub mod markdown;
pub mod render;
mod shadow_args;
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

pub use shadow_args::{ShadowArgs, ShadowParamArgs};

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
        for d in texmap::shadow::technique::parts() {
            wanted.extend(d.params.iter().map(|p| p.flag.to_string()));
        }
        for w in wanted {
            assert!(flags.contains(&w), "render has no --{w}");
        }
    }
}
