//! Forward-pass pipelines: their keys, the material bind-group layouts and
//! how a pipeline is built from a composed shader variant.

use super::debug_view::DebugView;
use super::settings::RenderSettings;
use super::targets::DEPTH_FORMAT;
use super::targets::{NORMALS_AUX_FORMAT, SURFACE_AUX_FORMAT};
use super::uniforms::MaterialUniform;
use super::variant::{FragmentOutputs, ShaderVariant};
use crate::gpu::vertex::GpuVertex;
use crate::gpu::GpuContext;
use crate::surface::FIRST_BAKED_BINDING;
use std::collections::HashMap;

#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub(super) struct PipelineKey {
    pub(super) variant: ShaderVariant,
    pub(super) outputs: FragmentOutputs,
    pub(super) samples: u32,
    pub(super) double_sided: bool,
    pub(super) format: wgpu::TextureFormat,
    pub(super) depth: DepthPass,
}

/// How a pipeline meets the depth buffer.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub(super) enum DepthPass {
    /// Tests and writes depth as it shades: the one pass of a technique
    /// whose pixels may be discarded or moved in depth.
    Shaded,
    /// Depth alone, no fragment stage: the prepass before [`AfterPrepass`].
    ///
    /// [`AfterPrepass`]: DepthPass::AfterPrepass
    Prepass,
    /// Shades only the fragments the prepass left nearest (less-equal, no
    /// write): each pixel once, however many surfaces lie behind it.
    AfterPrepass,
}

impl PipelineKey {
    /// The depth-only pipeline that runs before this one. It has no
    /// fragment stage, so the outputs and the colour format do not key it:
    /// colour, debug and evaluation frames share one.
    pub(super) fn prepass(self) -> PipelineKey {
        PipelineKey {
            depth: DepthPass::Prepass,
            outputs: FragmentOutputs::Color,
            format: DEPTH_FORMAT,
            ..self
        }
    }
}

/// Whether a frame draws depth first and shades after it: where the
/// settings ask ([`RenderSettings::depth_prepass`]) and the technique
/// neither discards pixels nor moves their depth, that is where it does
/// not displace (see [`crate::surface::SurfaceDescriptor`]).
pub(super) fn depth_prepass(s: &RenderSettings) -> bool {
    s.depth_prepass && !s.technique.displaces()
}

/// What a material changes in its pipeline.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub(super) struct MaterialKind {
    pub(super) double_sided: bool,
    pub(super) normal_map: bool,
}

impl MaterialKind {
    /// Single-sided, without a normal map.
    pub(super) const PLAIN: MaterialKind = MaterialKind {
        double_sided: false,
        normal_map: false,
    };
}

pub(super) fn pipeline_key(
    s: &RenderSettings,
    format: wgpu::TextureFormat,
    kind: MaterialKind,
) -> PipelineKey {
    PipelineKey {
        variant: ShaderVariant {
            technique: s.technique,
            write_depth: s.surface.write_depth && s.technique.displaces(),
            lookup: crate::shadow::ShadowLookup::for_frame(s.shadow.as_ref(), !s.lights.is_empty()),
            normal_map: kind.normal_map,
        },
        outputs: if s.aux {
            FragmentOutputs::Aux
        } else if s.debug_view != DebugView::Off || s.shadow.is_some_and(|sh| sh.debug_splits) {
            FragmentOutputs::Debug
        } else {
            FragmentOutputs::Color
        },
        samples: if s.aux { 1 } else { s.msaa },
        double_sided: kind.double_sided,
        format,
        depth: if depth_prepass(s) {
            DepthPass::AfterPrepass
        } else {
            DepthPass::Shaded
        },
    }
}

/// Material bind group layouts (group 2: uniform, base colour, normal and
/// height maps, sampler, then a technique's baked maps) and the forward
/// pipeline layouts around them, by the number of baked maps.
pub(super) struct MaterialLayouts {
    pub(super) sampler: wgpu::Sampler,
    /// Groups 0, 1 and 3: frame, object, shadow lookup.
    pub(super) frame: wgpu::BindGroupLayout,
    pub(super) object: wgpu::BindGroupLayout,
    pub(super) shadow: wgpu::BindGroupLayout,
    pub(super) by_baked:
        std::sync::Mutex<HashMap<usize, (wgpu::BindGroupLayout, wgpu::PipelineLayout)>>,
}

impl MaterialLayouts {
    pub(super) fn get(
        &self,
        ctx: &GpuContext,
        baked: usize,
    ) -> (wgpu::BindGroupLayout, wgpu::PipelineLayout) {
        let mut map = self.by_baked.lock().unwrap_or_else(|e| e.into_inner());
        map.entry(baked)
            .or_insert_with(|| {
                let mut entries = vec![
                    uniform_entry(0, false, std::mem::size_of::<MaterialUniform>() as u64),
                    texture_entry(1),
                    texture_entry(2),
                    texture_entry(3),
                    crate::gpu::objects::sampler_entry(4, wgpu::SamplerBindingType::Filtering),
                ];
                entries.extend((0..baked as u32).map(|i| texture_entry(FIRST_BAKED_BINDING + i)));
                let layout =
                    ctx.device
                        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                            label: Some(&format!("material layout ({baked} baked maps)")),
                            entries: &entries,
                        });
                let pipeline = ctx
                    .device
                    .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                        label: Some(&format!("forward layout ({baked} baked maps)")),
                        bind_group_layouts: &[
                            Some(&self.frame),
                            Some(&self.object),
                            Some(&layout),
                            Some(&self.shadow),
                        ],
                        immediate_size: 0,
                    });
                (layout, pipeline)
            })
            .clone()
    }
}

/// A material's bind group with `baked` views at [`FIRST_BAKED_BINDING`]….
pub(super) fn material_bind_group(
    ctx: &GpuContext,
    layouts: &MaterialLayouts,
    name: &str,
    uniform: &wgpu::Buffer,
    views: &[wgpu::TextureView; 3],
    baked: &[&wgpu::TextureView],
) -> wgpu::BindGroup {
    let (layout, _) = layouts.get(ctx, baked.len());
    let mut entries = vec![
        wgpu::BindGroupEntry {
            binding: 0,
            resource: uniform.as_entire_binding(),
        },
        wgpu::BindGroupEntry {
            binding: 4,
            resource: wgpu::BindingResource::Sampler(&layouts.sampler),
        },
    ];
    for (i, v) in views.iter().chain(baked.iter().copied()).enumerate() {
        let binding = if i < 3 {
            1 + i as u32
        } else {
            FIRST_BAKED_BINDING + (i - 3) as u32
        };
        entries.push(wgpu::BindGroupEntry {
            binding,
            resource: wgpu::BindingResource::TextureView(v),
        });
    }
    ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(&format!("material '{name}' ({} baked maps)", baked.len())),
        layout: &layout,
        entries: &entries,
    })
}

pub(super) fn uniform_entry(binding: u32, dynamic: bool, size: u64) -> wgpu::BindGroupLayoutEntry {
    crate::gpu::objects::uniform_entry(
        binding,
        wgpu::ShaderStages::VERTEX_FRAGMENT,
        dynamic,
        Some(size),
    )
}

pub(super) fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    crate::gpu::objects::float_texture_entry(binding, wgpu::TextureViewDimension::D2)
}

pub(super) fn create_pipeline(
    ctx: &GpuContext,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    key: PipelineKey,
) -> wgpu::RenderPipeline {
    let color = Some(wgpu::ColorTargetState {
        format: key.format,
        blend: None,
        write_mask: wgpu::ColorWrites::ALL,
    });
    let aux_targets = [
        color.clone(),
        Some(SURFACE_AUX_FORMAT.into()),
        Some(NORMALS_AUX_FORMAT.into()),
    ];
    let color_only = [color];
    let (entry, targets): (&str, &[Option<wgpu::ColorTargetState>]) = match key.outputs {
        FragmentOutputs::Color => ("fs_main", &color_only),
        FragmentOutputs::Debug => ("fs_debug", &color_only),
        FragmentOutputs::Aux => ("fs_aux", &aux_targets),
    };
    let stage = if key.depth == DepthPass::Prepass {
        "no fragment stage"
    } else {
        entry
    };
    let (depth_write, depth_compare) = match key.depth {
        DepthPass::Shaded | DepthPass::Prepass => (true, wgpu::CompareFunction::Less),
        DepthPass::AfterPrepass => (false, wgpu::CompareFunction::LessEqual),
    };
    let fragment = (key.depth != DepthPass::Prepass).then(|| wgpu::FragmentState {
        module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        targets,
    });
    ctx.device
        .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&format!(
                "forward pipeline ({:?}, {:?}, {stage}, {:?}, x{}, {})",
                key.variant,
                key.format,
                key.depth,
                key.samples,
                if key.double_sided {
                    "double-sided"
                } else {
                    "back-culled"
                }
            )),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(GpuVertex::LAYOUT)],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                front_face: wgpu::FrontFace::Ccw,
                cull_mode: if key.double_sided {
                    None
                } else {
                    Some(wgpu::Face::Back)
                },
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(depth_write),
                depth_compare: Some(depth_compare),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState {
                count: key.samples,
                ..Default::default()
            },
            fragment,
            multiview_mask: None,
            cache: None,
        })
}
