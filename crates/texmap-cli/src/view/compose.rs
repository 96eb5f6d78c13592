//! The composite pass: the rendered image(s), the compare divider and the
//! shadow-map inset, into the window's target. See `compose.wgsl`.

use bytemuck::{Pod, Zeroable};
use texmap::gpu::GpuContext;
use texmap::shadow::filters::MomentDisplay;
use texmap::shadow::pass::ShadowMaps;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ComposeUniform {
    divider: f32,
    encode: u32,
    inset: u32,
    layers: u32,
    inset_rect: [f32; 4],
}

/// What one composite draws.
pub struct ComposeInput<'a> {
    pub left: &'a wgpu::TextureView,
    /// The right half's image in compare mode, and the divider's x in pixels.
    pub right: Option<(&'a wgpu::TextureView, f32)>,
    /// Shadow maps to show in an inset along the bottom left.
    pub inset: Option<&'a ShadowMaps>,
    pub size: (u32, u32),
}

pub struct Composer {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
    nearest: wgpu::Sampler,
    dummy_depth: wgpu::TextureView,
    dummy_moments: wgpu::TextureView,
    encode: bool,
    /// Whether depth maps can be shown (not on GL).
    pub depth_inset: bool,
}

/// The composite shader, without its depth-map read where `depth_inset`
/// is off (GL).
fn source(depth_inset: bool) -> String {
    let src = include_str!("compose.wgsl");
    if depth_inset {
        return src.to_string();
    }
    src.lines()
        .map(|l| {
            if l.ends_with("// DEPTH_READ") {
                "        return -1.0;"
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn array_view(t: &wgpu::Texture, label: &str) -> wgpu::TextureView {
    t.create_view(&wgpu::TextureViewDescriptor {
        label: Some(label),
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        mip_level_count: Some(1),
        ..Default::default()
    })
}

fn dummy(ctx: &GpuContext, format: wgpu::TextureFormat, label: &str) -> wgpu::TextureView {
    let t = ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: 1,
            height: 1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    array_view(&t, label)
}

impl Composer {
    pub fn new(ctx: &GpuContext, target: wgpu::TextureFormat) -> Self {
        let dev = &ctx.device;
        let depth_inset = ctx.adapter.get_info().backend != wgpu::Backend::Gl;
        let module = dev.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("viewer composite shader"),
            source: wgpu::ShaderSource::Wgsl(source(depth_inset).into()),
        });
        let tex = |binding, sample_type, dim| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type,
                view_dimension: dim,
                multisampled: false,
            },
            count: None,
        };
        let unfiltered = wgpu::TextureSampleType::Float { filterable: false };
        let layout = dev.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("viewer composite layout"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                tex(1, unfiltered, wgpu::TextureViewDimension::D2),
                tex(2, unfiltered, wgpu::TextureViewDimension::D2),
                tex(
                    3,
                    wgpu::TextureSampleType::Depth,
                    wgpu::TextureViewDimension::D2Array,
                ),
                tex(4, unfiltered, wgpu::TextureViewDimension::D2Array),
                wgpu::BindGroupLayoutEntry {
                    binding: 5,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering),
                    count: None,
                },
            ],
        });
        let pipeline_layout = dev.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("viewer composite pipeline layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = dev.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("viewer composite pipeline"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(target.into())],
            }),
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        });
        let uniform = dev.create_buffer(&wgpu::BufferDescriptor {
            label: Some("viewer composite uniform"),
            size: std::mem::size_of::<ComposeUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let nearest = dev.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("viewer composite nearest sampler"),
            ..Default::default()
        });
        Composer {
            pipeline,
            layout,
            uniform,
            nearest,
            dummy_depth: dummy(
                ctx,
                wgpu::TextureFormat::Depth32Float,
                "viewer no depth maps",
            ),
            dummy_moments: dummy(
                ctx,
                wgpu::TextureFormat::Rgba16Float,
                "viewer no moment maps",
            ),
            encode: !target.is_srgb(),
            depth_inset,
        }
    }

    /// Records the composite into `target` (cleared first).
    pub fn draw(
        &self,
        ctx: &GpuContext,
        enc: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        input: &ComposeInput<'_>,
    ) {
        let (w, h) = (input.size.0 as f32, input.size.1 as f32);
        let (mut depth, mut moments) = (self.dummy_depth.clone(), self.dummy_moments.clone());
        let (mut mode, mut layers) = (0u32, 0u32);
        if let Some(maps) = input.inset {
            let t = match maps {
                ShadowMaps::Depth(t) => {
                    depth = array_view(t, "viewer inset depth maps");
                    mode = 1;
                    t
                }
                ShadowMaps::Moments { texture, display } => {
                    moments = array_view(texture, "viewer inset moment maps");
                    mode = match display {
                        MomentDisplay::Depth => 2,
                        MomentDisplay::SplitDepth => 3,
                        MomentDisplay::Exponential => 4,
                    };
                    texture
                }
            };
            layers = t.depth_or_array_layers();
        }
        // Layers side by side along the bottom, a quarter of the height each.
        let side = (h * 0.25).min(w / layers.max(1) as f32).floor();
        let u = ComposeUniform {
            divider: input.right.map(|(_, x)| x).unwrap_or(w + 10.0),
            encode: self.encode as u32,
            inset: mode,
            layers,
            inset_rect: [0.0, h - side, side, 0.0],
        };
        ctx.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&u));
        let right = input.right.map(|(v, _)| v).unwrap_or(input.left);
        let entries = [
            self.uniform.as_entire_binding(),
            wgpu::BindingResource::TextureView(input.left),
            wgpu::BindingResource::TextureView(right),
            wgpu::BindingResource::TextureView(&depth),
            wgpu::BindingResource::TextureView(&moments),
            wgpu::BindingResource::Sampler(&self.nearest),
        ];
        let bind_group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("viewer composite bind group"),
            layout: &self.layout,
            entries: &entries
                .into_iter()
                .enumerate()
                .map(|(i, resource)| wgpu::BindGroupEntry {
                    binding: i as u32,
                    resource,
                })
                .collect::<Vec<_>>(),
        });
        let clear = wgpu::LoadOp::Clear(wgpu::Color::BLACK);
        let mut pass = super::color_pass(enc, "viewer composite pass", target, clear);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}

#[cfg(test)]
mod tests {
    /// Both variants of the composite shader validate (no GPU needed), and
    /// the GL one reads no depth texture.
    #[test]
    fn compose_shader_validates_with_naga() {
        for depth_inset in [true, false] {
            let src = super::source(depth_inset);
            let module = naga::front::wgsl::parse_str(&src)
                .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&src)));
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::all(),
            )
            .validate(&module)
            .expect("compose.wgsl validates");
            assert_eq!(src.contains("textureSampleLevel(depth_maps"), depth_inset);
        }
    }
}
