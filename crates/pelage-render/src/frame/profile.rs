//! GPU profiling of frames, off by default ([`crate::renderer::Renderer::set_profiling`]): per-pass GPU
//! times from timestamp queries and the fur's fragment-shader invocations from a pipeline
//! statistics query, each used only where the device has the feature
//! ([`GpuContext::OPTIONAL_FEATURES`](crate::gpu::context::GpuContext::OPTIONAL_FEATURES)).
//!
//! - **Timestamps**: the shadow pass and the colour pass carry `timestamp_writes` (beginning and
//!   end). With `TIMESTAMP_QUERY_INSIDE_PASSES` the colour pass also writes a timestamp after the
//!   opaque draws and after the fins, splitting it into opaque, fins and shells - except on
//!   software rasterisers: lavapipe bins a whole render pass before it rasterises it, and the
//!   timestamps it writes inside a pass do not bracket the draws between them (a frame with no
//!   fins measured 350 ms "between" the fins' timestamps). There the split is left out.
//! - **Skinning** and the **fur simulation** (compute) are timed by wall clock: each is
//!   submitted on its own and waited for, because compute-pass timestamps are wrong on some
//!   drivers (lavapipe).
//! - **Fragments**: one `FRAGMENT_SHADER_INVOCATIONS` query around the fins and one around the
//!   shells. What is counted is fragment-shader invocations, as the driver counts them: one per
//!   covered pixel (not per sample: the 4x MSAA target runs the shader once per pixel, there is
//!   no sample shading), including fragments that are then discarded for zero density and, on
//!   some drivers, helper invocations of 2x2 quads. It is therefore an upper bound on the fur
//!   fragments blended into the target.

use crate::frame::hooks::ComputeKind;
use crate::frame::hooks::FrameHooks;
use crate::frame::hooks::FrameProfile;
use crate::frame::hooks::Mark;
use crate::frame::hooks::PassKind;
use crate::gpu::context::GpuContext;
use crate::gpu::error::RenderError;

/// Timestamp slots, in the order they are written in a frame.
const SHADOW_BEGIN: u32 = 0;
const SHADOW_END: u32 = 1;
const MAIN_BEGIN: u32 = 2;
const AFTER_OPAQUE: u32 = 3;
const AFTER_FINS: u32 = 4;
const MAIN_END: u32 = 5;
const TIMESTAMPS: u32 = 6;
/// Pipeline-statistics slots: fins, shells.
const FIN_STATS: u32 = 0;
const SHELL_STATS: u32 = 1;
const STATS: u32 = 2;
/// Each resolved query lands in its own 256-byte slot (the resolve alignment), so that any
/// subset of written queries can be resolved.
const SLOT: u64 = wgpu::QUERY_RESOLVE_BUFFER_ALIGNMENT;

/// What frame profiling can measure on a device.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ProfileSupport {
    /// Timestamp queries on render passes (GPU times of the shadow and colour passes).
    pub timestamps: bool,
    /// Timestamps inside passes that bracket the draws between them (the colour pass split into
    /// opaque, fins and shells): not on software rasterisers (see the module docs).
    pub inside_passes: bool,
    /// Pipeline-statistics queries (fur fragment counts).
    pub pipeline_statistics: bool,
}

impl ProfileSupport {
    /// What `ctx`'s device can measure: its enabled features, and for timestamps inside
    /// passes whether it is a hardware adapter.
    pub fn of(ctx: &GpuContext) -> ProfileSupport {
        let f = ctx.device.features();
        let timestamps = f.contains(wgpu::Features::TIMESTAMP_QUERY);
        ProfileSupport {
            timestamps,
            inside_passes: timestamps
                && f.contains(wgpu::Features::TIMESTAMP_QUERY_INSIDE_PASSES)
                && !ctx.is_software(),
            pipeline_statistics: f.contains(wgpu::Features::PIPELINE_STATISTICS_QUERY),
        }
    }
}

/// Query sets and buffers of the profiler, made by [`crate::renderer::Renderer::set_profiling`].
#[derive(Debug)]
pub struct Profiler {
    timestamps: Option<wgpu::QuerySet>,
    inside_passes: bool,
    stats: Option<wgpu::QuerySet>,
    period_ns: f64,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    /// Timestamp slots written by the last frame.
    written: [bool; TIMESTAMPS as usize],
    skin_wall_ms: f64,
    dynamics_wall_ms: f64,
    pending: bool,
}

impl Profiler {
    /// Query sets for what `ctx`'s device can measure.
    pub fn new(ctx: &GpuContext) -> Profiler {
        let features = ctx.device.features();
        let timestamps = features.contains(wgpu::Features::TIMESTAMP_QUERY).then(|| {
            ctx.device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("Profiler::timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: TIMESTAMPS,
            })
        });
        let stats = features
            .contains(wgpu::Features::PIPELINE_STATISTICS_QUERY)
            .then(|| {
                ctx.device.create_query_set(&wgpu::QuerySetDescriptor {
                    label: Some("Profiler::stats"),
                    ty: wgpu::QueryType::PipelineStatistics(
                        wgpu::PipelineStatisticsTypes::FRAGMENT_SHADER_INVOCATIONS,
                    ),
                    count: STATS,
                })
            });
        let size = SLOT * (TIMESTAMPS + STATS) as u64;
        let resolve = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("Profiler::resolve"),
            size,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let readback = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("Profiler::readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Profiler {
            inside_passes: ProfileSupport::of(ctx).inside_passes,
            timestamps,
            stats,
            period_ns: ctx.queue.get_timestamp_period() as f64,
            resolve,
            readback,
            written: [false; TIMESTAMPS as usize],
            skin_wall_ms: 0.0,
            dynamics_wall_ms: 0.0,
            pending: false,
        }
    }

    fn writes(&mut self, begin: u32, end: u32) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        let query_set = self.timestamps.as_ref()?;
        self.written[begin as usize] = true;
        self.written[end as usize] = true;
        Some(wgpu::RenderPassTimestampWrites {
            query_set,
            beginning_of_pass_write_index: Some(begin),
            end_of_pass_write_index: Some(end),
        })
    }

    /// The shadow maps' passes, `first` and `last` of them: the begin stamp on the first, the
    /// end stamp on the last, so the span covers them all.
    fn shadow_span_writes(
        &mut self,
        first: bool,
        last: bool,
    ) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        if first && last {
            return self.writes(SHADOW_BEGIN, SHADOW_END);
        }
        let query_set = self.timestamps.as_ref()?;
        if first {
            self.written[SHADOW_BEGIN as usize] = true;
        }
        if last {
            self.written[SHADOW_END as usize] = true;
        }
        Some(wgpu::RenderPassTimestampWrites {
            query_set,
            beginning_of_pass_write_index: first.then_some(SHADOW_BEGIN),
            end_of_pass_write_index: last.then_some(SHADOW_END),
        })
    }

    fn timestamp(&self, pass: &mut wgpu::RenderPass<'_>, slot: u32) {
        if let (true, Some(q)) = (self.inside_passes, &self.timestamps) {
            pass.write_timestamp(q, slot);
        }
    }

    fn begin_stats(&self, pass: &mut wgpu::RenderPass<'_>, slot: u32) {
        if let Some(q) = &self.stats {
            pass.begin_pipeline_statistics_query(q, slot);
        }
    }

    fn end_stats(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.stats.is_some() {
            pass.end_pipeline_statistics_query();
        }
    }
}

impl FrameHooks for Profiler {
    fn begin_frame(&mut self) {
        self.written = [false; TIMESTAMPS as usize];
        self.skin_wall_ms = 0.0;
        self.dynamics_wall_ms = 0.0;
    }

    /// The skin pass (or the simulation) alone, submitted and waited for, timed by wall clock.
    fn compute(
        &mut self,
        ctx: &GpuContext,
        kind: ComputeKind,
        _enc: &mut wgpu::CommandEncoder,
        record: &mut dyn FnMut(&mut wgpu::CommandEncoder),
    ) -> Result<(), RenderError> {
        let start = std::time::Instant::now();
        let mut skin = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("Profiler::compute"),
            });
        record(&mut skin);
        ctx.queue.submit([skin.finish()]);
        ctx.wait_idle()?;
        let ms = start.elapsed().as_secs_f64() * 1e3;
        match kind {
            ComputeKind::Skin => self.skin_wall_ms = ms,
            ComputeKind::Dynamics => self.dynamics_wall_ms = ms,
        }
        Ok(())
    }

    fn timestamps(
        &mut self,
        kind: PassKind,
        first: bool,
        last: bool,
    ) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        match kind {
            PassKind::Shadow => self.shadow_span_writes(first, last),
            PassKind::Main => {
                // The slots the colour pass writes inside itself are marked now, before the
                // pass borrows the query set.
                if self.inside_passes {
                    self.written[AFTER_OPAQUE as usize] = true;
                    self.written[AFTER_FINS as usize] = true;
                }
                self.writes(MAIN_BEGIN, MAIN_END)
            }
        }
    }

    fn mark(&self, pass: &mut wgpu::RenderPass<'_>, mark: Mark) {
        match mark {
            Mark::BeforeFins => {
                self.timestamp(pass, AFTER_OPAQUE);
                self.begin_stats(pass, FIN_STATS);
            }
            Mark::BeforeShells => {
                self.end_stats(pass);
                self.timestamp(pass, AFTER_FINS);
                self.begin_stats(pass, SHELL_STATS);
            }
            Mark::AfterShells => self.end_stats(pass),
        }
    }

    /// Resolves what the frame wrote and copies it to the read-back buffer.
    fn end_frame(&mut self, enc: &mut wgpu::CommandEncoder) {
        if let Some(q) = &self.timestamps {
            for i in 0..TIMESTAMPS {
                if self.written[i as usize] {
                    enc.resolve_query_set(q, i..i + 1, &self.resolve, SLOT * i as u64);
                }
            }
        }
        if let Some(q) = &self.stats {
            for i in 0..STATS {
                enc.resolve_query_set(q, i..i + 1, &self.resolve, SLOT * (TIMESTAMPS + i) as u64);
            }
        }
        enc.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, self.resolve.size());
        self.pending = true;
    }

    /// Waits for the last profiled frame and reads what it measured.
    fn read_profile(&mut self, ctx: &GpuContext) -> Result<Option<FrameProfile>, RenderError> {
        if !self.pending {
            return Ok(None);
        }
        self.pending = false;
        let written = self.written;
        let timestamps = self.timestamps.is_some();
        let stats = self.stats.is_some();
        let (period_ns, skin_wall_ms) = (self.period_ns, self.skin_wall_ms);
        let dynamics_wall_ms = self.dynamics_wall_ms;
        let profile = crate::gpu::readback::map_read(ctx, &self.readback, |data| {
            let value = |slot: u32| {
                let at = (SLOT * slot as u64) as usize;
                u64::from_le_bytes(data[at..at + 8].try_into().unwrap_or_default())
            };
            let ms = |a: u32, b: u32| {
                (timestamps && written[a as usize] && written[b as usize])
                    .then(|| value(b).saturating_sub(value(a)) as f64 * period_ns / 1e6)
            };
            FrameProfile {
                skin_wall_ms,
                dynamics_wall_ms,
                shadow_ms: ms(SHADOW_BEGIN, SHADOW_END),
                main_ms: ms(MAIN_BEGIN, MAIN_END),
                opaque_ms: ms(MAIN_BEGIN, AFTER_OPAQUE),
                fins_ms: ms(AFTER_OPAQUE, AFTER_FINS),
                shells_ms: ms(AFTER_FINS, MAIN_END),
                fin_fragments: stats.then(|| value(TIMESTAMPS + FIN_STATS)),
                shell_fragments: stats.then(|| value(TIMESTAMPS + SHELL_STATS)),
            }
        })?;
        Ok(Some(profile))
    }
}
