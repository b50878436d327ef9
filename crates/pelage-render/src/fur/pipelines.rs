//! The shape every fur pipeline shares (blended or alpha-to-coverage over the opaque frame,
//! depth tested, the fur's vertex buffers) and the choice of pipeline for one fur.

use crate::gpu::pipelines::{ShadeVariant, Variants};
use crate::gpu::target::TargetFormat;
use crate::resources::fur::GpuFur;

/// Of a pass's blended and alpha-to-coverage variants, the pipeline `fur`'s look asks for (its
/// lighting model and `alpha_to_coverage`), shadowed by the deep opacity map when `deep`.
pub(crate) fn fur_pipeline<'p>(
    blended: &'p Variants,
    a2c: &'p Variants,
    fur: &GpuFur,
    deep: bool,
) -> &'p wgpu::RenderPipeline {
    let v = ShadeVariant::new(fur.look.kajiya_kay, deep);
    if fur.look.alpha_to_coverage {
        a2c.get(v)
    } else {
        blended.get(v)
    }
}

/// A blended fur pipeline; `alpha_to_coverage` makes it write depth and resolve order by
/// coverage instead of blending.
#[allow(clippy::too_many_arguments)] // one descriptor's worth of choices, each named at the call
pub(crate) fn blended_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    target: &TargetFormat,
    topology: wgpu::PrimitiveTopology,
    cull_mode: Option<wgpu::Face>,
    alpha_to_coverage: bool,
    vs_entry: &str,
    constants: &[(&str, f64)],
) -> wgpu::RenderPipeline {
    let a2c = alpha_to_coverage && target.samples > 1;
    let options = wgpu::PipelineCompilationOptions {
        constants,
        ..Default::default()
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vs_entry),
            compilation_options: options.clone(),
            buffers,
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: options,
            targets: &[Some(wgpu::ColorTargetState {
                format: target.color,
                blend: if a2c {
                    None
                } else {
                    Some(wgpu::BlendState::ALPHA_BLENDING)
                },
                // The fragment's alpha is its coverage under alpha-to-coverage: the samples it
                // covers are opaque, so it keeps the target's alpha (else a resolved image
                // would have see-through hairs).
                write_mask: if a2c {
                    wgpu::ColorWrites::COLOR
                } else {
                    wgpu::ColorWrites::ALL
                },
            })],
        }),
        primitive: wgpu::PrimitiveState {
            topology,
            front_face: wgpu::FrontFace::Ccw,
            cull_mode,
            ..Default::default()
        },
        // Alpha-to-coverage resolves order by depth, so it writes depth; blending must not.
        depth_stencil: target.depth_state(a2c, target.nearer()),
        multisample: target.multisample(a2c),
        multiview_mask: None,
        cache: None,
    })
}
