//! How profiling (or any other observer) takes part in a frame without branches inside it: the
//! frame function calls a [`FrameHooks`] at fixed points; the default [`NoHooks`] does nothing,
//! and [`crate::profile::Profiler`] writes timestamps and pipeline-statistics queries there.

use crate::context::GpuContext;
use crate::error::RenderError;
use crate::profile::FrameProfile;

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
