//! pelage-bench: the frame benchmarks of pelage as a library, so that every front end runs the
//! same suite. [`run`] builds the scenes of [`SCENES`] on the current adapter and times them,
//! with their baselines measured in the same run, after a warm-up; the [`BenchReport`] gives
//! medians, minima and maxima. The derived figures are ratios of scenes measured side by side,
//! which hold on noisy machines where absolute times do not; each is computed from scenes looked
//! up by name ([`scenes::find`]).
//!
//! Clock: where the device has timestamp queries (`clock` = "gpu-timestamps"), a frame's time
//! is the GPU time of its render passes (shadow + colour) plus the wall time of the compute
//! skinning and fur simulation (each submitted alone and waited for: compute timestamps are
//! wrong on lavapipe); without
//! them (`clock` = "wall"), the wall time of the whole frame with full synchronisation (submit,
//! then wait for the GPU). The wall time is reported in both cases, and per-pass GPU medians
//! where the device can split the colour pass (timestamps inside passes).
//!
//! Fill efficiency: the fur fragments of scene (1) (`fur`) are the fragment-shader invocations
//! of its fin and shell draws, counted by a pipeline-statistics query where the device has one
//! (per pixel of the 4x MSAA target, not per sample, discarded fragments included: an upper
//! bound on the blended ones; see `pelage_render::FrameProfile`). Drivers count in their own unit
//! (lavapipe counts shaded 4x4 blocks), so the probe's count of its known `width x height x
//! layers` pixels calibrates the unit, and `fur_fragments` is in pixels. fill efficiency = (fur
//! fragments / probe rate) / time of (1): the share of the frame that pure blended fill at the
//! probe's rate would take.
//!
//! The library prints nothing: progress goes to the caller's callback as [`Progress`] events.

#![warn(missing_docs)]

pub mod harness;
pub mod report;
pub mod scenes;
mod suite;

pub use harness::{Clock, Timed, fit, flip_mean, median, median_of, min_max};
pub use report::{BenchReport, HerdFigure, PassTimes, SceneTiming};
pub use scenes::{SCENES, Scene};
pub use suite::run;

use std::path::PathBuf;

/// Creatures in the largest herd scene.
pub const HERD: usize = 50;

/// The reference frame's time in the clip, s.
pub const REFERENCE_TIME: f32 = 0.5;

/// What the suite runs on and how.
#[derive(Debug, Clone)]
pub struct Options {
    /// Target width, pixels.
    pub width: u32,
    /// Target height, pixels.
    pub height: u32,
    /// Fewer frames per scene (a smoke run: a few minutes at most on a software driver).
    pub quick: bool,
    /// The character: a glTF file; `None`: the built-in creature at [`Options::detail`].
    pub asset: Option<PathBuf>,
    /// Clip played while timing (name or index; `None`: the first).
    pub clip: Option<String>,
    /// Mesh detail of the built-in creature (about 20,000 x D^2 triangles).
    pub detail: f32,
    /// Fur preset: a built-in name or a TOML file (as `pelage_asset::fur_preset::load` takes).
    pub fur: String,
    /// Make no GPU queries (timestamps, pipeline statistics): wall clock only, no fragment
    /// counts.
    pub no_queries: bool,
    /// Level of detail in the scenes that use it (the level-of-detail, herd and headline
    /// scenes); `false` draws every shell and fin at every size there too.
    pub lod: bool,
    /// Strands grown for the strand scenes when the preset asks for none.
    pub default_strands: u32,
}

/// What [`run`] reports while it works: one progress bar at a time, from [`Progress::Begin`]
/// to [`Progress::Finish`] (first the fur bake, then the scenes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress<'a> {
    /// A bar of `steps` steps begins: `what` before it, `unit` after its count.
    Begin {
        /// What is being done ("baking fur", "benchmarking").
        what: &'a str,
        /// What the steps are ("steps", "scenes").
        unit: &'a str,
        /// Steps in all.
        steps: u64,
    },
    /// The message beside the bar: the fur preset being baked, the stage of the scene just
    /// timed (see [`Scene::stage`]), or "reference" while the reference frame is drawn.
    Message(&'a str),
    /// One more step is done.
    Step,
    /// The bar is done: clear it.
    Finish,
}
