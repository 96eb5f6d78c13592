use super::GpuArgs;
use anyhow::Result;

#[derive(clap::Args, Debug)]
pub struct InfoArgs {
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

pub fn run(a: InfoArgs) -> Result<()> {
    let ctx = crate::args::open_gpu(a.gpu.backend)?;
    let l = ctx.limits();
    let limits = serde_json::json!({
        "max_texture_dimension_2d": l.max_texture_dimension_2d,
        "max_texture_array_layers": l.max_texture_array_layers,
        "max_color_attachments": l.max_color_attachments,
        "max_color_attachment_bytes_per_sample": l.max_color_attachment_bytes_per_sample,
        "max_bind_groups": l.max_bind_groups,
        "max_uniform_buffer_binding_size": l.max_uniform_buffer_binding_size,
        "max_storage_buffer_binding_size": l.max_storage_buffer_binding_size,
        "max_compute_workgroup_size_x": l.max_compute_workgroup_size_x,
    });
    if a.json {
        super::print_json(
            &ctx.summary,
            serde_json::json!([{ "features": ctx.features, "limits": limits,
                "techniques": texmap::surface::SurfaceTechnique::ALL.iter().map(|t| t.name()).collect::<Vec<_>>(),
                "surface_techniques": texmap::surface::SurfaceTechnique::ALL.iter().map(|t| t.descriptor().to_json()).collect::<Vec<_>>(),
                "surface_params": texmap::surface::SurfaceTechnique::all_params().iter().map(|p| p.to_json()).collect::<Vec<_>>(),
                "shadow_techniques": texmap::shadow::technique::names(),
                "shadow_parts": texmap::shadow::technique::parts().iter().map(|d| d.to_json()).collect::<Vec<_>>() }]),
        );
        return Ok(());
    }
    let s = &ctx.summary;
    println!("adapter:  {}", s.name);
    println!("backend:  {}", s.backend);
    println!("type:     {}", s.device_type);
    println!("driver:   {} {}", s.driver, s.driver_info);
    println!("features:");
    let f = ctx.features;
    println!(
        "  FLOAT32_FILTERABLE               {}",
        f.float32_filterable
    );
    println!("  TIMESTAMP_QUERY                  {}", f.timestamp_query);
    println!(
        "  TIMESTAMP_QUERY_INSIDE_ENCODERS  {}",
        f.timestamp_query_inside_encoders
    );
    println!("  software rasteriser              {}", f.software);
    println!("limits:");
    if let serde_json::Value::Object(m) = limits {
        for (k, v) in m {
            println!("  {k:<40} {v}");
        }
    }
    Ok(())
}
