//! FillProbe: a fill-rate probe for benchmarks. Draws `layers` blended full-screen triangles
//! with a trivial shader into the same kind of target the fur uses (4x MSAA, no depth test), so
//! `width x height x layers / time` is the blended pixel rate the fur's shells compete for.

use crate::target::{DEPTH_FORMAT, SAMPLE_COUNT};

#[derive(Debug)]
pub struct FillProbe {
    pub pipeline: wgpu::RenderPipeline,
}

impl FillProbe {
    pub fn new(device: &wgpu::Device, color_format: wgpu::TextureFormat) -> FillProbe {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("FillProbe::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::probe().into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("FillProbe::layout"),
            bind_group_layouts: &[],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("FillProbe::pipeline"),
            layout: Some(&layout),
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
                targets: &[Some(wgpu::ColorTargetState {
                    format: color_format,
                    blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::Always),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState {
                count: SAMPLE_COUNT,
                ..Default::default()
            },
            multiview_mask: None,
            cache: None,
        });
        FillProbe { pipeline }
    }

    /// Draws `layers` full-screen blended triangles into `target` and submits.
    pub fn draw(
        &self,
        ctx: &crate::GpuContext,
        target: crate::TargetViews<'_>,
        layers: u32,
    ) -> Result<(), crate::RenderError> {
        let mut enc = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("FillProbe::frame"),
            });
        {
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("FillProbe::render_pass"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target.buffers.msaa_view,
                    depth_slice: None,
                    resolve_target: Some(target.resolve),
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Discard,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.buffers.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.draw(0..3, 0..layers);
        }
        ctx.queue.submit([enc.finish()]);
        ctx.check()
    }
}
