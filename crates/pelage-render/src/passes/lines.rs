//! LinePass: world-space line lists with a colour per vertex, for inspection overlays (the
//! fur designer's hair strands, wireframes, skeletons). Drawn last in the main multisampled
//! pass, depth-tested against what the frame drew (no depth write, alpha-blended), so a line
//! behind the character is hidden and one in front is visible; a line marked `on_top` (a
//! skeleton inside the body) skips the depth test.

use crate::frame::context::FrameContext;
use crate::gpu::layouts::Layouts;
use crate::gpu::target::TargetFormat;
use crate::resources::lines::LineVertex;
use pelage_core::scene_graph::FrameStats;

/// The pipeline and a vertex buffer that grows to the largest line set seen.
#[derive(Debug)]
pub struct LinePass {
    /// Depth-tested lines.
    pub pipeline: wgpu::RenderPipeline,
    /// Lines marked `on_top` (depth test Always).
    pub pipeline_on_top: wgpu::RenderPipeline,
    buffer: Option<wgpu::Buffer>,
    /// Vertices uploaded by the last [`LinePass::prepare`]: `tested` depth-tested ones, then
    /// `on_top` ones (whole lines each).
    tested: u32,
    on_top: u32,
}

impl LinePass {
    /// Both pipelines for `target`, with the frame bind group (group 0) only; no buffer until
    /// the first [`LinePass::prepare`].
    pub fn new(device: &wgpu::Device, layouts: &Layouts, target: &TargetFormat) -> LinePass {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("LinePass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::gpu::shaders::lines().into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("LinePass::layout"),
            bind_group_layouts: &[Some(&layouts.frame)],
            immediate_size: 0,
        });
        let pipeline = |label: &str, compare| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(LineVertex::LAYOUT)],
                },
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: target.color,
                        blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::LineList,
                    ..Default::default()
                },
                depth_stencil: target.depth_state(false, compare),
                multisample: target.multisample(false),
                multiview_mask: None,
                cache: None,
            })
        };
        LinePass {
            pipeline: pipeline("LinePass::pipeline", wgpu::CompareFunction::LessEqual),
            pipeline_on_top: pipeline("LinePass::pipeline_on_top", wgpu::CompareFunction::Always),
            buffer: None,
            tested: 0,
            on_top: 0,
        }
    }

    /// Uploads `lines` (an odd last vertex is dropped; a line is on top when its first vertex
    /// is), depth-tested lines first, growing the buffer when needed.
    pub fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, lines: &[LineVertex]) {
        let n = lines.len() & !1;
        let pairs = || lines[..n].chunks_exact(2);
        let on_top = pairs().filter(|p| p[0].on_top != 0).count() * 2;
        (self.tested, self.on_top) = ((n - on_top) as u32, on_top as u32);
        if n == 0 {
            return;
        }
        let bytes = (n * size_of::<LineVertex>()) as u64;
        if self.buffer.as_ref().is_none_or(|b| b.size() < bytes) {
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("LinePass::vertices"),
                size: bytes.next_power_of_two(),
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        let Some(b) = &self.buffer else { return };
        if on_top == 0 {
            queue.write_buffer(b, 0, bytemuck::cast_slice(&lines[..n]));
        } else {
            let sorted: Vec<LineVertex> = pairs()
                .filter(|p| p[0].on_top == 0)
                .chain(pairs().filter(|p| p[0].on_top != 0))
                .flatten()
                .copied()
                .collect();
            queue.write_buffer(b, 0, bytemuck::cast_slice(&sorted));
        }
    }

    /// Draws what the last [`LinePass::prepare`] uploaded, with the frame's group 0.
    pub fn record(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &FrameContext<'_, '_>,
        stats: &mut FrameStats,
    ) {
        let Some(b) = self
            .buffer
            .as_ref()
            .filter(|_| self.tested + self.on_top > 0)
        else {
            return;
        };
        pass.set_bind_group(0, frame.frame_bind_group, &[]);
        pass.set_vertex_buffer(0, b.slice(..));
        if self.tested > 0 {
            pass.set_pipeline(&self.pipeline);
            pass.draw(0..self.tested, 0..1);
            stats.draw_calls += 1;
        }
        if self.on_top > 0 {
            pass.set_pipeline(&self.pipeline_on_top);
            pass.draw(self.tested..self.tested + self.on_top, 0..1);
            stats.draw_calls += 1;
        }
    }
}
