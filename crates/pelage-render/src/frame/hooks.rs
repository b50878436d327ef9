//! How profiling (or any other observer) takes part in a frame without branches inside it: the
//! frame function calls a [`FrameHooks`] at fixed points; the default [`NoHooks`] does nothing,
//! and [`crate::frame::profile::Profiler`] writes timestamps and pipeline-statistics queries there.

use crate::gpu::context::GpuContext;
use crate::gpu::error::RenderError;

/// The render passes of a frame that a hook can time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PassKind {
    /// The shadow maps (one or two depth passes; `first`/`last` say which).
    Shadow,
    /// The colour pass: opaque, fins, shells, lines.
    Main,
}

/// The compute work of a frame, before anything is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ComputeKind {
    /// Skinning.
    Skin,
    /// The fur simulation (after skinning).
    Dynamics,
}

/// Points inside the colour pass between its parts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// After the opaque surfaces, before the fins.
    BeforeFins,
    /// After the fins, before the shells.
    BeforeShells,
    /// After the shells, before the overlays.
    AfterShells,
}

/// Called by the frame at fixed points; every method defaults to doing nothing.
pub trait FrameHooks: std::fmt::Debug + Send {
    /// A frame begins.
    fn begin_frame(&mut self) {}

    /// Records the compute work `kind` (`record` writes the compute pass into the encoder it is
    /// given). The default records into the frame's encoder; a profiler may submit it alone
    /// and time it.
    fn compute(
        &mut self,
        _ctx: &GpuContext,
        _kind: ComputeKind,
        enc: &mut wgpu::CommandEncoder,
        record: &mut dyn FnMut(&mut wgpu::CommandEncoder),
    ) -> Result<(), RenderError> {
        record(enc);
        Ok(())
    }

    /// Timestamp writes for a render pass of `kind`; for passes made of several render passes,
    /// `first` and `last` say which one this is.
    fn timestamps(
        &mut self,
        _kind: PassKind,
        _first: bool,
        _last: bool,
    ) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        None
    }

    /// Reached inside the colour pass at `mark`.
    fn mark(&self, _pass: &mut wgpu::RenderPass<'_>, _mark: Mark) {}

    /// The frame's commands are recorded; resolve queries into `enc` before it is submitted.
    fn end_frame(&mut self, _enc: &mut wgpu::CommandEncoder) {}

    /// Waits for the last frame and returns what was measured in it, if anything.
    fn read_profile(&mut self, _ctx: &GpuContext) -> Result<Option<FrameProfile>, RenderError> {
        Ok(None)
    }
}

/// Hooks that do nothing: a frame without profiling.
#[derive(Debug, Default)]
pub struct NoHooks;

impl FrameHooks for NoHooks {}

/// What one profiled frame measured. GPU times are `None` where the device lacks timestamp
/// queries (or, for the split of the colour pass, timestamps inside passes); fragment counts are
/// `None` without pipeline statistics queries.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrameProfile {
    /// Compute skinning, wall clock (submitted alone, waited for), ms.
    pub skin_wall_ms: f64,
    /// The fur simulation (DynamicsPass), wall clock as for skinning, ms (0 when nothing
    /// was simulated).
    pub dynamics_wall_ms: f64,
    /// Shadow map pass, GPU ms (`None` also when the frame has no shadows).
    pub shadow_ms: Option<f64>,
    /// The whole colour pass (opaque + fins + shells + MSAA resolve), GPU ms.
    pub main_ms: Option<f64>,
    /// Opaque draws inside the colour pass, GPU ms.
    pub opaque_ms: Option<f64>,
    /// Fins, GPU ms.
    pub fins_ms: Option<f64>,
    /// Shells (and the resolve at the end of the pass), GPU ms.
    pub shells_ms: Option<f64>,
    /// Fragment-shader invocations of the fins (see the module docs for what is counted).
    pub fin_fragments: Option<u64>,
    /// Fragment-shader invocations of the shells.
    pub shell_fragments: Option<u64>,
}

impl FrameProfile {
    /// Shadow + colour pass GPU time, when both are known (or the colour pass alone when the
    /// frame had no shadows); skinning is not included (see [`FrameProfile::skin_wall_ms`]).
    pub fn gpu_ms(&self, shadows: bool) -> Option<f64> {
        match (shadows, self.shadow_ms, self.main_ms) {
            (true, Some(s), Some(m)) => Some(s + m),
            (false, _, Some(m)) => Some(m),
            _ => None,
        }
    }

    /// Fur fragments: fins + shells, when counted.
    pub fn fur_fragments(&self) -> Option<u64> {
        Some(self.fin_fragments? + self.shell_fragments?)
    }
}
