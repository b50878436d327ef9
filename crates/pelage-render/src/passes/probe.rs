//! FillProbe: a fill-rate probe for benchmarks. Draws `layers` blended full-screen triangles
//! with a trivial shader into the same kind of target the fur uses (4x MSAA, no depth test), so
//! `width x height x layers / time` is the blended pixel rate the fur's shells compete for.
//! Where the device has them, [`FillProbe::draw`] also measures the pass's GPU time (timestamp
//! queries) and its fragment-shader invocations (a pipeline-statistics query): the probe covers
//! `width x height x layers` pixels, so the count tells how the driver counts (lavapipe counts
//! shaded 4x4 blocks, not pixels) and calibrates the fur's counts.

use crate::gpu::target::TargetFormat;

/// The probe's pipeline and, where the device supports them, its query sets and buffers.
#[derive(Debug)]
pub struct FillProbe {
    /// Full-screen triangle, alpha-blended, depth compare `Always` and no depth write.
    pub pipeline: wgpu::RenderPipeline,
    /// Timestamps at the beginning and end of the pass.
    timestamps: Option<wgpu::QuerySet>,
    /// Fragment-shader invocations of the pass.
    stats: Option<wgpu::QuerySet>,
    /// Resolve (timestamps at 0 and 8, invocations at 256) and read-back buffers.
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
}

/// What one probe frame measured, where the device could.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ProbeMeasure {
    /// GPU time of the pass, ms.
    pub gpu_ms: Option<f64>,
    /// Fragment-shader invocations, as the driver counts them.
    pub fragment_invocations: Option<u64>,
}

impl FillProbe {
    /// The probe for targets of `color_format` (pelage's 4x MSAA frame buffers).
    pub fn new(device: &wgpu::Device, color_format: wgpu::TextureFormat) -> FillProbe {
        let target = TargetFormat::new(color_format);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("FillProbe::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::gpu::shaders::probe().into()),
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
            depth_stencil: target.depth_state(false, wgpu::CompareFunction::Always),
            multisample: target.multisample(false),
            multiview_mask: None,
            cache: None,
        });
        let features = device.features();
        let timestamps = features.contains(wgpu::Features::TIMESTAMP_QUERY).then(|| {
            device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("FillProbe::timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            })
        });
        let stats = features
            .contains(wgpu::Features::PIPELINE_STATISTICS_QUERY)
            .then(|| {
                device.create_query_set(&wgpu::QuerySetDescriptor {
                    label: Some("FillProbe::stats"),
                    ty: wgpu::QueryType::PipelineStatistics(
                        wgpu::PipelineStatisticsTypes::FRAGMENT_SHADER_INVOCATIONS,
                    ),
                    count: 1,
                })
            });
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 2 * wgpu::QUERY_RESOLVE_BUFFER_ALIGNMENT,
                usage,
                mapped_at_creation: false,
            })
        };
        FillProbe {
            pipeline,
            timestamps,
            stats,
            resolve: buffer(
                "FillProbe::resolve",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            readback: buffer(
                "FillProbe::readback",
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            ),
        }
    }

    /// The same probe without GPU queries (wall-clock timing only).
    pub fn without_queries(mut self) -> FillProbe {
        self.timestamps = None;
        self.stats = None;
        self
    }

    /// Draws `layers` full-screen blended triangles into `target`, submits, and waits for the
    /// GPU. Returns what the device could measure of the pass.
    pub fn draw(
        &self,
        ctx: &crate::gpu::context::GpuContext,
        target: crate::gpu::target::TargetViews<'_>,
        layers: u32,
    ) -> Result<ProbeMeasure, crate::gpu::error::RenderError> {
        let mut enc = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("FillProbe::frame"),
            });
        {
            let mut pass = target.buffers.begin_pass(
                &mut enc,
                "FillProbe::render_pass",
                target.resolve,
                wgpu::Color::BLACK,
                self.timestamps
                    .as_ref()
                    .map(|q| wgpu::RenderPassTimestampWrites {
                        query_set: q,
                        beginning_of_pass_write_index: Some(0),
                        end_of_pass_write_index: Some(1),
                    }),
            );
            pass.set_pipeline(&self.pipeline);
            if let Some(q) = &self.stats {
                pass.begin_pipeline_statistics_query(q, 0);
            }
            pass.draw(0..3, 0..layers);
            if self.stats.is_some() {
                pass.end_pipeline_statistics_query();
            }
        }
        let stats_at = wgpu::QUERY_RESOLVE_BUFFER_ALIGNMENT;
        if let Some(q) = &self.timestamps {
            enc.resolve_query_set(q, 0..2, &self.resolve, 0);
        }
        if let Some(q) = &self.stats {
            enc.resolve_query_set(q, 0..1, &self.resolve, stats_at);
        }
        let measured = self.timestamps.is_some() || self.stats.is_some();
        if measured {
            enc.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, 2 * stats_at);
        }
        ctx.queue.submit([enc.finish()]);
        if !measured {
            ctx.wait_idle()?;
            return ctx.check().map(|()| ProbeMeasure::default());
        }
        let period = ctx.queue.get_timestamp_period() as f64;
        crate::gpu::readback::map_read(ctx, &self.readback, |data| {
            let at = |i: usize| u64::from_le_bytes(data[i..i + 8].try_into().unwrap_or_default());
            ProbeMeasure {
                gpu_ms: self
                    .timestamps
                    .as_ref()
                    .map(|_| at(8).saturating_sub(at(0)) as f64 * period / 1e6),
                fragment_invocations: self.stats.as_ref().map(|_| at(stats_at as usize)),
            }
        })
    }
}
