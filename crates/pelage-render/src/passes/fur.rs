//! ShellPass and FinPass: the fur. Both blend over the opaque skin with depth test on and depth
//! write off; fins first, then the shells innermost first (NVIDIA's 2007 order), so each shell
//! blends over the ones below it.

use crate::gpu_mesh::{GpuAttributes, GpuVertex};
use crate::layouts::Layouts;
use crate::target::{DEPTH_FORMAT, SAMPLE_COUNT};

#[allow(clippy::too_many_arguments)] // one descriptor's worth of choices, each named at the call
fn blended_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    color_format: wgpu::TextureFormat,
    cull_mode: Option<wgpu::Face>,
    alpha_to_coverage: bool,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers,
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: color_format,
                blend: if alpha_to_coverage {
                    None
                } else {
                    Some(wgpu::BlendState::ALPHA_BLENDING)
                },
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            front_face: wgpu::FrontFace::Ccw,
            cull_mode,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            // Alpha-to-coverage resolves order by depth, so it writes depth; blending must not.
            depth_write_enabled: Some(alpha_to_coverage),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: SAMPLE_COUNT,
            alpha_to_coverage_enabled: alpha_to_coverage,
            ..Default::default()
        },
        multiview_mask: None,
        cache: None,
    })
}

#[derive(Debug)]
pub struct ShellPass {
    pub pipeline: wgpu::RenderPipeline,
    pub pipeline_a2c: wgpu::RenderPipeline,
}

impl ShellPass {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        color_format: wgpu::TextureFormat,
    ) -> ShellPass {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("ShellPass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::shells().into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ShellPass::layout"),
            bind_group_layouts: &[
                Some(&layouts.frame),
                Some(&layouts.fur),
                Some(&layouts.object),
            ],
            immediate_size: 0,
        });
        let buffers = [Some(GpuVertex::LAYOUT), Some(GpuAttributes::LAYOUT)];
        let make = |label, a2c| {
            blended_pipeline(
                device,
                label,
                &layout,
                &module,
                &buffers,
                color_format,
                Some(wgpu::Face::Back),
                a2c,
            )
        };
        ShellPass {
            pipeline: make("ShellPass::pipeline", false),
            pipeline_a2c: make("ShellPass::pipeline_a2c", true),
        }
    }
}

#[derive(Debug)]
pub struct FinPass {
    pub pipeline: wgpu::RenderPipeline,
}

impl FinPass {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        color_format: wgpu::TextureFormat,
    ) -> FinPass {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("FinPass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::fins().into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("FinPass::layout"),
            bind_group_layouts: &[
                Some(&layouts.frame),
                Some(&layouts.fur),
                Some(&layouts.object),
                Some(&layouts.fin_geometry),
            ],
            immediate_size: 0,
        });
        // Fins are seen from both sides.
        let pipeline = blended_pipeline(
            device,
            "FinPass::pipeline",
            &layout,
            &module,
            &[],
            color_format,
            None,
            false,
        );
        FinPass { pipeline }
    }
}
