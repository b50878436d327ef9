//! `pelage bench`: frame benchmarks on the current adapter, with their baselines measured in
//! the same run, after a warm-up; the table gives medians, minima and maxima. The derived
//! figures are ratios of scenes measured side by side, which hold on noisy machines where
//! absolute times do not.
//!
//! Clock: where the device has timestamp queries (`clock` = "gpu-timestamps"), a frame's time
//! is the GPU time of its render passes (shadow + colour) plus the wall time of the compute
//! skinning and fur simulation (each submitted alone and waited for: compute timestamps are
//! wrong on lavapipe); without
//! them (`clock` = "wall"), the wall time of the whole frame with full synchronisation (submit,
//! then wait for the GPU). The wall time is reported in both cases, and per-pass GPU medians
//! where the device can split the colour pass (timestamps inside passes).
//!
//! Fill efficiency: the fur fragments of scene (1) are the fragment-shader invocations of its
//! fin and shell draws, counted by a pipeline-statistics query where the device has one (per
//! pixel of the 4x MSAA target, not per sample, discarded fragments included: an upper bound on
//! the blended ones; see `pelage_render::profile`). Drivers count in their own unit (lavapipe
//! counts shaded 4x4 blocks), so the probe's count of its known `width x height x layers` pixels
//! calibrates the unit, and `fur_fragments` is in pixels. fill efficiency = (fur fragments /
//! probe rate) / time of (1): the share of the frame that pure blended fill at the probe's rate
//! would take.

use crate::cli::{self, Size, parse_size};
use anyhow::{Context, bail};
use glam::{Mat4, Vec3};
use pelage_asset::fur_preset;
use pelage_asset::gltf::ImportOptions;
use pelage_core::camera::Camera;
use pelage_core::dynamics::FurDynamics;
use pelage_core::fur_look::FurLook;
use pelage_core::herd;
use pelage_core::mesh::Aabb;
use pelage_core::model::Model;
use pelage_render::FillProbe;
use pelage_render::{
    FrameScene, GpuContext, GpuFurTextures, GpuHerd, GpuMesh, GpuModel, HerdVariant,
    LegacyRenderer, OffscreenTarget, Renderer, RendererSettings, SceneObject, Stage, posed_bounds,
};
use serde::Serialize;
use std::path::PathBuf;

// The 2002 path draws the shadow map from the vertex buffers without re-skinning them (the
// 2002 renderer re-skinned there too), so its time is an underestimate: the speed-up it gives
// is conservative.
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Fewer frames per scene (a smoke run: a few minutes at most on a software driver).
    #[arg(long)]
    pub quick: bool,
    /// Target size, WIDTHxHEIGHT.
    #[arg(long, value_parser = parse_size, default_value = "640x360")]
    pub size: Size,
    /// The character: a glTF file. Default: the built-in creature (about 20,000 triangles, 47
    /// bones), as in `pelage demo`.
    #[arg(long)]
    pub asset: Option<PathBuf>,
    /// Clip played while timing (name or index; default: the first).
    #[arg(long)]
    pub clip: Option<String>,
    /// Mesh detail of the built-in creature (about 20,000 x D^2 triangles).
    #[arg(long, default_value_t = 1.0)]
    pub detail: f32,
    /// Fur preset (as `pelage render --fur`; `wolf` is built in).
    #[arg(long, default_value = "wolf")]
    pub fur: String,
    /// Make no GPU queries (timestamps, pipeline statistics): wall clock only, no fragment
    /// counts. For checking that the queries do not change the times.
    #[arg(long)]
    pub no_queries: bool,
    /// Level of detail in the scenes that use it (the level-of-detail, herd and headline
    /// scenes; the shell sweep and the 2002 comparison always draw every shell): `off` draws
    /// every shell and fin at every size there too.
    #[arg(long, value_enum, default_value = "on")]
    pub lod: cli::Lod,
}

/// Creatures in the largest herd scene.
pub const HERD: usize = 50;

/// Timing of one scene: `median_ms`, `min_ms` and `max_ms` in the report's clock.
#[derive(Debug, Clone, Serialize)]
pub struct SceneTiming {
    pub name: String,
    pub median_ms: f64,
    pub min_ms: f64,
    pub max_ms: f64,
    pub frames: usize,
    pub triangles: u64,
    pub draw_calls: u32,
    /// Shells drawn in the last frame, summed over the furry objects (after the level of
    /// detail), and objects culled.
    pub shells: u32,
    pub culled: u32,
    /// Median wall time of the whole frame (CPU work, submit, wait), ms.
    pub wall_median_ms: f64,
    /// Median per-pass times, ms, where measured (GPU timestamps; skinning by wall clock).
    pub passes: PassTimes,
    /// Median fragment-shader invocations of the fins and shells per frame, where counted, in
    /// the driver's unit (see `probe_invocations_per_pixel`).
    pub fur_fragments: Option<u64>,
    /// FLIP mean of the scene's image at the reference time against the reference image of
    /// the same frame (`--reference` of `pelage render`: 64 shells, 2x2 supersampled, deep
    /// shadows, two-lobe lighting); fur scenes only.
    pub flip_vs_reference: Option<f64>,
}

/// How a fur scene is lit and shadowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Lighting {
    /// Kajiya-Kay with root darkening (the 2002 look) instead of the two-lobe model.
    kajiya_kay: bool,
    /// Fur shadows through the deep opacity map (else hashed casters in the shadow map).
    deep: bool,
}

impl Lighting {
    /// Everything this version draws: the two-lobe model, coat occlusion, deep opacity shadows.
    const FULL: Lighting = Lighting {
        kajiya_kay: false,
        deep: true,
    };
    /// The 2002 look: Kajiya-Kay, root darkening, hashed shell casters.
    const Y2002: Lighting = Lighting {
        kajiya_kay: true,
        deep: false,
    };
}

/// The reference frame's time in the clip, s.
const REFERENCE_TIME: f32 = 0.5;

/// FLIP mean of `test` against `reference` (RGBA8 sRGB, same size).
fn flip_mean(width: u32, height: u32, reference: &[u8], test: &[u8]) -> f64 {
    let rgb = |rgba: &[u8]| -> Vec<u8> {
        rgba.chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect()
    };
    let r = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(reference));
    let t = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(test));
    let err = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    nv_flip::FlipPool::from_image(&err).mean() as f64
}

/// Median per-pass times of a scene, ms.
#[derive(Debug, Clone, Default, Serialize)]
pub struct PassTimes {
    pub skin_wall: Option<f64>,
    /// The fur simulation, wall clock as for skinning (scenes with dynamics on).
    pub dynamics_wall: Option<f64>,
    pub shadow: Option<f64>,
    pub opaque: Option<f64>,
    pub fins: Option<f64>,
    pub shells: Option<f64>,
}

/// What the benchmark reports.
#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    pub adapter: String,
    pub width: u32,
    pub height: u32,
    pub asset: String,
    /// "gpu-timestamps" or "wall" (see the module docs).
    pub clock: String,
    /// How fur fragments were counted: "pipeline-statistics", or "none" on devices without
    /// pipeline-statistics queries (then the fragment figures are null).
    pub fragment_counter: String,
    pub scenes: Vec<SceneTiming>,
    /// (fur on) / (fur off).
    pub fur_overhead: f64,
    /// (2002 way) / (skin once + instanced), both at 16 shells without fins (the same work).
    pub speedup_over_2002: f64,
    /// (2002 way, no fins) / (skin once + instanced with fins): the conservative ratio.
    pub speedup_over_2002_with_fins: f64,
    /// FLIP mean of the 2002 way's frame against the reference.
    pub flip_2002: Option<f64>,
    /// The headline: (2002 way) / (the fastest of our scenes at the usual distance, the shell
    /// sweep's, the ray march and the level-of-detail ones, whose FLIP is no worse than the 2002
    /// way's), and that scene's name.
    pub speedup_at_equal_quality: Option<f64>,
    pub equal_quality_scene: Option<String>,
    /// Shells a pixel of fur length of the level-of-detail scenes (0 with `--lod off`).
    pub lod_shells_per_pixel: f32,
    /// The level-of-detail scenes: (name, median ms, shells drawn, FLIP where scored).
    pub lod: Vec<(String, f64, u32, Option<f64>)>,
    /// The herd scenes (1, 10, 50 creatures) and the ratios of their frames to one creature's.
    pub herd: Vec<HerdFigure>,
    pub herd_10_over_1: f64,
    pub herd_50_over_1: f64,
    /// Blended pixels per second of the fill probe.
    pub probe_pixels_per_second: f64,
    /// Fragment-shader invocations of the fill probe per covered pixel, as the driver counts
    /// (1 where it counts pixels, about 1/16 where it counts 4x4 blocks).
    pub probe_invocations_per_pixel: Option<f64>,
    /// Fragment-shader invocations of the fins and shells of scene (1) per frame, as counted.
    pub fur_fragment_invocations: Option<u64>,
    /// The same in pixels (divided by `probe_invocations_per_pixel`).
    pub fur_fragments: Option<u64>,
    /// (fur fragments of (1) / probe rate) / time of (1).
    pub fill_efficiency: Option<f64>,
    /// (fur fragments of (1) / probe rate) / (time of (1) - time of (2)): the same for the
    /// time the fur adds to the frame, how close the fur's own draws come to pure blended fill.
    pub fur_fill_efficiency: Option<f64>,
    /// Milliseconds per extra shell (least-squares slope over 8..64 shells) and the fit's R^2.
    pub ms_per_shell: f64,
    pub shell_fit_r2: f64,
    /// What this version's hair lighting (two-lobe model, coat occlusion, soft body shadow) adds
    /// to the 2002 lighting, ms: (two-lobe, hashed) - (Kajiya-Kay, hashed).
    pub lighting_cost_ms: f64,
    /// What the deep opacity map adds, ms: (two-lobe, deep: the 16-shell scene of the shell
    /// sweep) - (two-lobe, hashed).
    pub deep_shadow_cost_ms: f64,
    /// Both, as a share of the 2002-lit fur frame: ((two-lobe, deep) - (Kajiya-Kay, hashed)) /
    /// (Kajiya-Kay, hashed).
    pub lighting_share: f64,
    /// Whether the deep opacity map was drawn ("deep opacity map"), or why not.
    pub fur_shadows: String,
    /// The fur simulation's median time in the dynamics scene (DynamicsPass alone, wall clock),
    /// ms, and as a share of that scene's frame.
    pub dynamics_ms: Option<f64>,
    pub dynamics_share: Option<f64>,
    /// The ray-marched fur's frame over the 16- and the 32-shell frame (each with fins).
    pub raymarch_over_16_shells: f64,
    pub raymarch_over_32_shells: f64,
    /// Strands grown on the character for the strand scenes.
    pub strand_count: u32,
    /// (hybrid) / (shells and fins alone) at the same distance: close up, mid, far.
    pub strands_close_ratio: f64,
    pub strands_mid_ratio: f64,
    pub strands_far_ratio: f64,
    /// The simulation alone on spheres of growing vertex count: (vertices, median ms), the
    /// least-squares time per vertex (ns) and the fit's R^2.
    pub dynamics_scaling: Vec<(u32, f64)>,
    pub dynamics_ns_per_vertex: f64,
    pub dynamics_fit_r2: f64,
}

/// One herd scene's figures.
#[derive(Debug, Clone, Serialize)]
pub struct HerdFigure {
    pub creatures: u32,
    pub median_ms: f64,
    /// Shells drawn in a frame, over every creature (after the level of detail).
    pub shells: u32,
    /// Objects culled in a frame.
    pub culled: u32,
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) * 0.5
    }
}

/// Least-squares line through (x, y): (slope, r^2).
fn fit(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let syy: f64 = points.iter().map(|p| (p.1 - my).powi(2)).sum();
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let r2 = if sxx > 0.0 && syy > 0.0 {
        sxy * sxy / (sxx * syy)
    } else {
        1.0
    };
    (slope, r2)
}

struct Bench<'a> {
    ctx: &'a GpuContext,
    ground: GpuMesh,
    ground_at: Mat4,
    shadows: Aabb,
    renderer: Renderer,
    /// The 2002 path and, per model part, its skin's group for re-skinning per draw.
    legacy: LegacyRenderer,
    legacy_skins: Vec<Option<(wgpu::BindGroup, u32)>>,
    target: OffscreenTarget,
    model: &'a Model,
    gpu: GpuModel,
    clip: Option<usize>,
    camera: Camera,
    warmup: usize,
    frames: usize,
    /// GPU timestamps are available (the clock is "gpu-timestamps").
    gpu_clock: bool,
    /// Draw the fur's strands (where it has them).
    strands: bool,
    /// The herd but its subject (which is `gpu`), as [`herd::wedge`] placed it.
    herd: GpuHerd<'a>,
    /// Creatures drawn, the subject included, on the herd's street (`herd_ground`, shadows
    /// over `herd_shadows`); 0 = the subject alone on the usual stage.
    herd_drawn: usize,
    herd_ground: GpuMesh,
    herd_shadows: Aabb,
}

/// The 2002 path's skin groups, in the scene's object order: the ground first (none), then
/// the model's parts in order, as `add_to` put them.
fn legacy_skins(skins: &[Option<(wgpu::BindGroup, u32)>]) -> Vec<Option<(&wgpu::BindGroup, u32)>> {
    std::iter::once(None)
        .chain(skins.iter().map(|s| s.as_ref().map(|(g, n)| (g, *n))))
        .collect()
}

/// Median of the values present, `None` when some frame lacks one.
fn median_of(v: &[Option<f64>]) -> Option<f64> {
    let mut all: Vec<f64> = v.iter().copied().collect::<Option<_>>()?;
    (!all.is_empty()).then(|| median(&mut all))
}

fn min_max(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::MAX, 0f64), |(a, b), &t| (a.min(t), b.max(t)))
}

/// The benchmark's frame: the character (with fur or not) on the ground, shadowed. A macro, not
/// a method: the scene borrows some of the bench's fields while the renderer, another, draws it.
macro_rules! street_scene {
    ($b:expr, $fins:expr, $lighting:expr, $fur:expr) => {{
        let mut scene = FrameScene::new($b.camera);
        if $b.herd_drawn > 0 {
            // The herd reaches far past the subject's framing.
            scene.camera.far = scene.camera.eye.length() + $b.herd_shadows.diagonal();
        }
        scene.fur.fins = $fins;
        scene.fur.strands = $b.strands;
        scene.fur.deep_shadows = $lighting.deep;
        if $b.herd_drawn > 0 {
            scene.shadows = Some($b.herd_shadows);
            scene
                .objects
                .push(SceneObject::new(&$b.herd_ground, $b.ground_at));
        } else {
            scene.shadows = Some($b.shadows);
            scene
                .objects
                .push(SceneObject::new(&$b.ground, $b.ground_at));
        }
        $b.gpu.add_to(&mut scene, $fur);
        $b.herd
            .add_to(&mut scene, $fur, $b.herd_drawn.saturating_sub(1));
        scene
    }};
}

impl Bench<'_> {
    /// Times `frames` frames (after `warmup`), the clip advancing 1/30 s a frame.
    fn scene(
        &mut self,
        name: &str,
        fur: bool,
        legacy: bool,
        fins: bool,
        lighting: Lighting,
    ) -> anyhow::Result<SceneTiming> {
        self.set_look(|l| l.kajiya_kay = lighting.kajiya_kay);
        let mut times = Vec::with_capacity(self.frames);
        let mut walls = Vec::with_capacity(self.frames);
        let mut profiles = Vec::with_capacity(self.frames);
        let mut last = None;
        for f in 0..self.warmup + self.frames {
            let t = f as f32 / 30.0;
            let start = Instant::now();
            self.gpu
                .update(self.ctx, self.model, &self.model.pose(self.clip, t));
            self.gpu.advance_dynamics(self.ctx, f64::from(t));
            self.pose_herd(t);
            let scene = street_scene!(self, fins, lighting, fur);
            let target = (&self.target).into();
            let stats = if legacy {
                let skins = legacy_skins(&self.legacy_skins);
                (self.legacy).render(self.ctx, &mut self.renderer, &scene, &skins, target)?
            } else {
                self.renderer.render(self.ctx, &scene, target)?
            };
            let profile = self.renderer.read_profile(self.ctx)?;
            self.ctx.wait_idle()?;
            let wall = start.elapsed().as_secs_f64() * 1e3;
            if f >= self.warmup {
                let p = profile.unwrap_or_default();
                let gpu = p
                    .gpu_ms(scene.shadows.is_some())
                    .map(|g| g + p.skin_wall_ms + p.dynamics_wall_ms);
                times.push(if self.gpu_clock {
                    gpu.unwrap_or(wall)
                } else {
                    wall
                });
                walls.push(wall);
                profiles.push(p);
            }
            last = Some(stats);
        }
        self.ctx.check()?;
        let stats = last.unwrap_or_default();
        let (min, max) = min_max(&times);
        let pick = |f: fn(&pelage_render::FrameProfile) -> Option<f64>| {
            median_of(&profiles.iter().map(f).collect::<Vec<_>>())
        };
        let fragments = median_of(
            &profiles
                .iter()
                .map(|p| p.fur_fragments().map(|n| n as f64))
                .collect::<Vec<_>>(),
        );
        Ok(SceneTiming {
            name: name.to_owned(),
            median_ms: median(&mut times),
            min_ms: min,
            max_ms: max,
            frames: self.frames,
            triangles: stats.triangles,
            draw_calls: stats.draw_calls,
            shells: stats.shells,
            culled: stats.culled,
            wall_median_ms: median(&mut walls),
            passes: PassTimes {
                skin_wall: (!legacy).then(|| pick(|p| Some(p.skin_wall_ms))).flatten(),
                dynamics_wall: pick(|p| Some(p.dynamics_wall_ms)).filter(|&ms| ms > 0.0),
                shadow: pick(|p| p.shadow_ms),
                opaque: pick(|p| p.opaque_ms),
                fins: pick(|p| p.fins_ms),
                shells: pick(|p| p.shells_ms),
            },
            fur_fragments: fragments.map(|n| n.round() as u64),
            flip_vs_reference: None,
        })
    }

    /// One frame at [`REFERENCE_TIME`] as the scene draws it (the 2002 path where `legacy`),
    /// into `target`, read back.
    fn still(
        &mut self,
        legacy: bool,
        fins: bool,
        lighting: Lighting,
        target: &OffscreenTarget,
    ) -> anyhow::Result<Vec<u8>> {
        self.set_look(|l| l.kajiya_kay = lighting.kajiya_kay);
        self.gpu.update(
            self.ctx,
            self.model,
            &self.model.pose(self.clip, REFERENCE_TIME),
        );
        self.pose_herd(REFERENCE_TIME);
        let scene = street_scene!(self, fins, lighting, true);
        if legacy {
            let skins = legacy_skins(&self.legacy_skins);
            (self.legacy).render(self.ctx, &mut self.renderer, &scene, &skins, target.into())?;
        } else {
            self.renderer.render(self.ctx, &scene, target.into())?;
        }
        // The profiler expects a read after every frame.
        self.renderer.read_profile(self.ctx)?;
        Ok(target.read_rgba8(self.ctx)?)
    }

    /// Poses the herd's members drawn (see `herd_drawn`) at time `t` of their clips.
    fn pose_herd(&mut self, t: f32) {
        let n = self.herd_drawn.saturating_sub(1);
        if n > 0 {
            let height = self.target.height();
            self.herd.update(self.ctx, &self.camera, height, t, n);
        }
    }

    /// The reference image of the reference frame: 64 shells, no level of detail, twice the
    /// size averaged down.
    fn reference(&mut self) -> anyhow::Result<Vec<u8>> {
        let (w, h) = (self.target.width(), self.target.height());
        let big = OffscreenTarget::new(self.ctx, w * 2, h * 2)?;
        let (shells, lod) = self.look(|l| (l.shells, l.shell_lod));
        self.set_look(|l| {
            l.shells = pelage_core::fur_look::FurLook::MAX_SHELLS;
            l.shell_lod = 0.0;
        });
        let rgba = self.still(false, true, Lighting::FULL, &big)?;
        self.set_look(|l| {
            l.shells = shells;
            l.shell_lod = lod;
        });
        Ok(pelage_asset::output::downsample_2x_srgb(
            &rgba,
            w * 2,
            h * 2,
        ))
    }

    /// The scene's still at the reference time, at the benchmark's size.
    fn snapshot(
        &mut self,
        legacy: bool,
        fins: bool,
        lighting: Lighting,
    ) -> anyhow::Result<Vec<u8>> {
        let target = OffscreenTarget::new(self.ctx, self.target.width(), self.target.height())?;
        self.still(legacy, fins, lighting, &target)
    }

    /// What `read` says of the subject's fur look (of its first furry part).
    fn look<T>(&self, read: impl Fn(&pelage_core::fur_look::FurLook) -> T) -> T {
        let look = (self.gpu.parts.iter())
            .find_map(|p| p.fur.as_ref().map(|f| f.look.clone()))
            .unwrap_or_default();
        read(&look)
    }

    /// Changes every part's fur look by `edit` (the subject's and the herd's).
    fn set_look(&mut self, edit: impl Fn(&mut pelage_core::fur_look::FurLook)) {
        self.herd.set_look(&self.ctx.queue, &edit);
        for part in &mut self.gpu.parts {
            if let Some(fur) = &mut part.fur {
                let mut look = fur.look.clone();
                edit(&mut look);
                fur.set_shells(&self.ctx.queue, &look);
            }
        }
    }

    fn set_shells(&mut self, shells: u32) {
        self.set_look(|l| l.shells = shells);
    }
}

pub fn run(args: BenchArgs) -> anyhow::Result<()> {
    let (model, asset) = match &args.asset {
        Some(path) => {
            if !path.is_file() {
                bail!("{}: no such asset", path.display());
            }
            (
                pelage_asset::gltf::import(path, &ImportOptions::default())?,
                path.display().to_string(),
            )
        }
        None => (
            pelage_core::creature::build(&pelage_core::creature::CreatureParams {
                detail: args.detail,
                ..Default::default()
            })
            .context("cannot build the creature")?,
            "the built-in creature".to_owned(),
        ),
    };
    let clip = match &args.clip {
        Some(k) => Some(model.find_clip(k).with_context(|| asset.clone())?),
        None if model.clips.is_empty() => None,
        None => Some(0),
    };
    let ctx = GpuContext::headless()?;
    // Refuse a size the adapter cannot take before any work is done.
    pelage_render::check_size(&ctx, args.size.width, args.size.height)?;
    let mut renderer = Renderer::new(&ctx, RendererSettings::default());
    let support = pelage_render::ProfileSupport::of(&ctx);
    let (gpu_clock, counted) = if args.no_queries {
        (false, false)
    } else {
        (support.timestamps, support.pipeline_statistics)
    };
    // Profiling only where it measures something: it adds a sync after the skin pass.
    renderer.set_profiling(&ctx, gpu_clock || counted);
    let mut gpu = GpuModel::new(&ctx, &renderer, &model, true);
    let preset = fur_preset::load(&args.fur)?;
    let bake = cli::bake(&preset)?;
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, &bake);
    let rest = model.pose(clip, 0.0);
    let bounds = posed_bounds(&model, &rest);
    let mut look = preset.look.clone();
    look.shells = 16;
    // The level of detail of the scenes that use it; every other scene draws every shell.
    let lod_rate = match args.lod {
        cli::Lod::On if look.shell_lod > 0.0 => look.shell_lod,
        cli::Lod::On => pelage_core::fur_look::FurLook::default().shell_lod,
        cli::Lod::Off => 0.0,
    };
    look.shell_lod = 0.0;
    // Dressed without strands and with the fur still: the scenes below add them one by one.
    let bare_look = FurLook {
        strands: 0,
        ..look.clone()
    };
    let still = FurDynamics {
        enabled: false,
        ..preset.dynamics.clone()
    };
    let coat = pelage_render::Coat {
        textures: &textures,
        params: &bake.params,
        look: &bare_look,
        dynamics: &still,
    };
    gpu.dress(&ctx, &renderer, &model, &coat, &bounds)?;
    let camera_dir = Vec3::new(1.0, 0.35, 0.8);
    let camera = Camera::framing(&bounds, camera_dir, 40f32.to_radians());
    let (warmup, frames) = if args.quick { (1, 4) } else { (5, 30) };
    let target = OffscreenTarget::new(&ctx, args.size.width, args.size.height)?;
    let size = bounds.diagonal();
    let ground = GpuMesh::new(
        &ctx.device,
        &pelage_core::procedural::ground(size * 8.0, 8, 16.0),
    );
    let stage = Stage::around(bounds);
    let ground_at = stage.ground_transform();
    let shadows = stage.shadow_bounds();
    let legacy = LegacyRenderer::new(&ctx.device, &renderer);
    let legacy_skins = (gpu.parts.iter())
        .map(|p| {
            (p.skin.as_ref()).map(|(_, s)| (legacy.skin_bind_group(&ctx.device, s), s.vertex_count))
        })
        .collect();
    // The herd: the subject and two more variants of the built-in creature (other seeds: other
    // proportions and coats), each built once at two mesh details and copied per creature; a
    // glTF asset is its only variant, at one detail. They stand from 1.5 to 25 subject sizes
    // beyond the subject, seen past it.
    let creature = |seed: u64, detail: f32| {
        pelage_core::creature::build(&pelage_core::creature::CreatureParams {
            seed,
            detail,
            ..Default::default()
        })
        .context("cannot build the creature")
    };
    // Seed 0 at the full detail is the subject itself.
    let coarse_detail = (0.3 * args.detail).max(0.25);
    let (fulls, coarses): (Vec<Model>, Vec<Model>) = match &args.asset {
        Some(_) => (Vec::new(), Vec::new()),
        None => (
            (1..3u64)
                .map(|seed| creature(seed, args.detail))
                .collect::<anyhow::Result<_>>()?,
            (0..3u64)
                .map(|seed| creature(seed, coarse_detail))
                .collect::<anyhow::Result<_>>()?,
        ),
    };
    let variants: Vec<HerdVariant<'_>> = if coarses.is_empty() {
        vec![HerdVariant {
            full: &model,
            coarse: &model,
        }]
    } else {
        (coarses.iter().enumerate())
            .map(|(k, coarse)| HerdVariant {
                full: if k == 0 { &model } else { &fulls[k - 1] },
                coarse,
            })
            .collect()
    };
    let away = -glam::Vec2::new(camera_dir.x, camera_dir.z);
    let clips = model.clips.len().max(1);
    let layout = herd::wedge(
        HERD,
        variants.len(),
        clips,
        11,
        (1.5 * size, 25.0 * size),
        0.45,
        away,
    );
    let herd = GpuHerd::new(&ctx, &renderer, &textures, &look, &variants, &layout[1..]);
    let reach = layout
        .iter()
        .map(|m| m.position.length())
        .fold(0.0f32, f32::max)
        + size;
    let herd_ground = GpuMesh::new(
        &ctx.device,
        &pelage_core::procedural::ground(reach * 2.5, 32, 64.0),
    );
    let herd_shadows = Aabb {
        min: Vec3::new(-reach, shadows.min.y, -reach),
        max: Vec3::new(reach, shadows.max.y, reach),
    };
    let mut b = Bench {
        ctx: &ctx,
        ground,
        ground_at,
        shadows,
        renderer,
        legacy,
        legacy_skins,
        target,
        model: &model,
        gpu,
        clip,
        camera,
        warmup,
        frames,
        gpu_clock,
        strands: false,
        herd,
        herd_drawn: 0,
        herd_ground,
        herd_shadows,
    };

    let progress = cli::progress(31, "benchmarking", "scenes");
    let mut scenes = Vec::new();
    // The still of each fur scene at the reference time, scored once all are timed (the
    // reference's big frame is drawn last, so that it cannot slow the timing after it).
    let mut stills: Vec<Option<Vec<u8>>> = Vec::new();
    let mut step = |name: &str, (s, still): (SceneTiming, Option<Vec<u8>>)| {
        progress.set_message(name.to_owned());
        progress.inc(1);
        scenes.push(s);
        stills.push(still);
    };
    let full = Lighting::FULL;
    let old = Lighting::Y2002;
    let fur_scene = |b: &mut Bench<'_>, name: &str, legacy: bool, fins: bool, l: Lighting| {
        let s = b.scene(name, true, legacy, fins, l)?;
        let still = Some(b.snapshot(legacy, fins, l)?);
        anyhow::Ok((s, still))
    };
    step(
        "fur16",
        fur_scene(&mut b, "fur: 16 shells + fins + shadows", false, true, full)?,
    );
    step(
        "nofur",
        (b.scene("no fur", false, false, true, full)?, None),
    );
    step(
        "legacy",
        fur_scene(
            &mut b,
            "fur the 2002 way: 16 shells, re-skinned per shell",
            true,
            false,
            old,
        )?,
    );
    step(
        "nofins",
        fur_scene(
            &mut b,
            "fur: 16 shells, no fins (the 2002 way's work)",
            false,
            false,
            old,
        )?,
    );
    step(
        "kajiya-kay",
        fur_scene(
            &mut b,
            "fur: 16 shells + fins, 2002 lighting, hashed shadows",
            false,
            true,
            old,
        )?,
    );
    let two_lobe_hashed = Lighting {
        deep: false,
        ..full
    };
    step(
        "two-lobe",
        fur_scene(
            &mut b,
            "fur: 16 shells + fins, two-lobe, hashed shadows",
            false,
            true,
            two_lobe_hashed,
        )?,
    );
    let mut shell_points = Vec::new();
    // The scenes at the usual distance, with our lighting and shadows, that the headline picks
    // from (the 64-shell one is the reference's own count).
    let mut candidates = Vec::new();
    for n in [8u32, 16, 32, 64] {
        b.set_shells(n);
        let name = format!("fur: {n} shells + fins");
        let s = fur_scene(&mut b, &name, false, true, full)?;
        shell_points.push((n as f64, s.0.median_ms));
        step("shells", s);
        if n < 64 {
            candidates.push(name);
        }
    }
    b.set_shells(16);
    // Ray-marched fur (the fins kept), scored against the reference beside the shell sweep.
    b.set_look(|l| l.raymarch = true);
    let name = "fur: ray-marched + fins".to_owned();
    let s = fur_scene(&mut b, &name, false, true, full)?;
    let raymarch_ms = s.0.median_ms;
    step("raymarch", s);
    candidates.push(name);
    b.set_look(|l| l.raymarch = false);
    // Level of detail at the usual distance (scored): the wolf's look with 16 and with 64
    // shells, each drawing as many as the fur's length on screen asks for (`lod_rate` shells a
    // pixel), and the 64-shell look at half that rate; then the 64-shell look close up and far
    // away (timed only). With `--lod off` they draw every shell.
    let lod_shells = if lod_rate > 0.0 { 64 } else { 16 };
    let set_lod = |b: &mut Bench<'_>, shells: u32, rate: f32| {
        b.set_look(|l| {
            l.shells = shells;
            l.shell_lod = rate;
        })
    };
    let lod_name = |shells: u32, rate: f32| {
        if rate > 0.0 {
            format!("fur: {shells}-shell look, LOD {rate} shells/px + fins")
        } else {
            format!("fur: {shells}-shell look, LOD off + fins")
        }
    };
    // The cheaper end: the 64-shell look at a quarter of the rate (two shells at the usual
    // distance), and both coarser levels without fins, as the 2002 way draws.
    for (shells, rate, fins) in [
        (16, lod_rate, true),
        (lod_shells, lod_rate, true),
        (lod_shells, 0.5 * lod_rate, true),
        (lod_shells, 0.25 * lod_rate, true),
        (lod_shells, 0.5 * lod_rate, false),
        (lod_shells, 0.25 * lod_rate, false),
    ] {
        set_lod(&mut b, shells, rate);
        let mut name = lod_name(shells, rate);
        if !fins {
            name = name.replace(" + fins", ", no fins");
        }
        step("lod", fur_scene(&mut b, &name, false, fins, full)?);
        candidates.push(name);
    }
    set_lod(&mut b, lod_shells, lod_rate);
    let base_camera = b.camera;
    for (label, zoom) in [("close up (zoom 3)", 3.0f32), ("far (zoom 0.3)", 0.3)] {
        b.camera = base_camera.zoomed(zoom);
        let name = format!("{}, {label}", lod_name(lod_shells, lod_rate));
        step("lod", (b.scene(&name, true, false, true, full)?, None));
    }
    b.camera = base_camera;
    // The herd: the same look on 1, 10 and 50 creatures (the subject and the nearest of the
    // others), culled and level-of-detailed, on one street with one shadow box for all three.
    let mut herd_scenes = Vec::new();
    for n in [1usize, 10, HERD] {
        b.herd_drawn = n;
        let what = if n == 1 { "creature" } else { "creatures" };
        let name = format!("herd: {n} {what}, {}", &lod_name(lod_shells, lod_rate)[5..]);
        let s = b.scene(&name, true, false, true, full)?;
        herd_scenes.push(HerdFigure {
            creatures: n as u32,
            median_ms: s.median_ms,
            shells: s.shells,
            culled: s.culled,
        });
        step("herd", (s, None));
    }
    b.herd_drawn = 0;
    set_lod(&mut b, 16, 0.0);
    // The same frame with the fur moving: inertia from the walk, gravity and a gusty breeze.
    // Not scored against the reference, which is still.
    let units_per_metre = pelage_render::units_per_metre(&bounds, &preset.dynamics);
    let moving = FurDynamics {
        enabled: true,
        wind: [2.0, 0.0, 1.0],
        ..preset.dynamics.clone()
    };
    b.gpu
        .enable_dynamics(&ctx, &b.renderer, &moving, units_per_metre)?;
    let s = b.scene(
        "fur: 16 shells + fins + dynamics (wind)",
        true,
        false,
        true,
        full,
    )?;
    let dynamics_ms = s.passes.dynamics_wall;
    let dynamics_share = dynamics_ms.map(|d| d / s.median_ms);
    step("dynamics", (s, None));
    let still = FurDynamics {
        enabled: false,
        ..moving.clone()
    };
    b.gpu.set_dynamics(&ctx, &still, units_per_metre)?;
    // Strands: the same frame close up (strands everywhere they show), at the usual distance
    // (hybrid: strands faded in as the fur's size says) and far away (shells: the hybrid draws
    // none), each beside shells and fins alone at the same distance.
    let strand_count = if look.strands > 0 {
        look.strands
    } else {
        crate::commands::render::DEFAULT_STRANDS
    };
    b.gpu.grow_strands(
        &ctx,
        &b.renderer,
        &model,
        &bake.params,
        strand_count,
        look.strand_segments,
    )?;
    let mut strand_scenes = Vec::new();
    for (label, zoom) in [
        ("close up (zoom 3)", 3.0f32),
        ("mid distance", 1.0),
        ("far (zoom 0.3)", 0.3),
    ] {
        b.camera = base_camera.zoomed(zoom);
        for strands in [true, false] {
            b.strands = strands;
            let what = if strands {
                format!("fur: hybrid, {strand_count} strands, {label}")
            } else {
                format!("fur: shells + fins, {label}")
            };
            let s = b.scene(&what, true, false, true, full)?;
            strand_scenes.push(s.median_ms);
            step("strands", (s, None));
        }
    }
    b.strands = false;
    b.camera = base_camera;
    let dynamics_scaling =
        dynamics_scaling(&ctx, &mut b.renderer, &textures, &moving, warmup + frames)?;
    let (slope, dynamics_fit_r2) = fit(&(dynamics_scaling.iter())
        .map(|&(n, ms)| (f64::from(n), ms))
        .collect::<Vec<_>>());
    // Fill probe: 16 full-screen blended layers, the same count of blended layers as the fur.
    let mut probe = FillProbe::new(&ctx.device, pelage_render::COLOR_FORMAT);
    if args.no_queries {
        probe = probe.without_queries();
    }
    let layers = 16u32;
    let mut times = Vec::new();
    let mut walls = Vec::new();
    let mut probe_invocations = None;
    for f in 0..warmup + frames {
        let start = Instant::now();
        let m = probe.draw(&ctx, (&b.target).into(), layers)?;
        let wall = start.elapsed().as_secs_f64() * 1e3;
        if f >= warmup {
            times.push(if gpu_clock {
                m.gpu_ms.unwrap_or(wall)
            } else {
                wall
            });
            walls.push(wall);
            probe_invocations = m.fragment_invocations;
        }
    }
    let (min, max) = min_max(&times);
    let probe_ms = median(&mut times);
    step(
        "probe",
        (
            SceneTiming {
                name: format!("fill probe: {layers} blended full-screen layers"),
                median_ms: probe_ms,
                min_ms: min,
                max_ms: max,
                frames,
                triangles: layers as u64,
                draw_calls: 1,
                shells: 0,
                culled: 0,
                wall_median_ms: median(&mut walls),
                passes: PassTimes::default(),
                fur_fragments: None,
                flip_vs_reference: None,
            },
            None,
        ),
    );
    progress.set_message("reference");
    let reference = b.reference()?;
    progress.inc(1);
    progress.finish_and_clear();
    for (s, still) in scenes.iter_mut().zip(&stills) {
        if let Some(still) = still {
            s.flip_vs_reference = Some(flip_mean(
                args.size.width,
                args.size.height,
                &reference,
                still,
            ));
        }
    }

    // The headline: the fastest of our scenes at the usual distance (shadows and our lighting
    // on) whose picture is no further from the reference than the 2002 way's.
    let flip_2002 = scenes[2].flip_vs_reference;
    let equal = flip_2002.and_then(|limit| {
        (scenes.iter())
            .filter(|s| candidates.contains(&s.name))
            .filter(|s| s.flip_vs_reference.is_some_and(|f| f <= limit))
            .min_by(|a, b| a.median_ms.total_cmp(&b.median_ms))
    });
    let lod = (scenes.iter())
        .filter(|s| s.name.contains("-shell look"))
        .filter(|s| !s.name.starts_with("herd"))
        .map(|s| (s.name.clone(), s.median_ms, s.shells, s.flip_vs_reference))
        .collect();
    let pixels = args.size.width as f64 * args.size.height as f64;
    let (ms_per_shell, shell_fit_r2) = fit(&shell_points);
    let probe_rate = pixels * layers as f64 / (probe_ms / 1e3);
    let per_pixel = probe_invocations
        .filter(|&n| n > 0)
        .map(|n| n as f64 / (pixels * layers as f64));
    let fur_invocations = scenes[0].fur_fragments;
    let fur_fragments = fur_invocations
        .zip(per_pixel)
        .map(|(n, k)| (n as f64 / k).round() as u64);
    // Seconds the fur's fragments would take at the probe's blended rate.
    let fill_seconds = fur_fragments.map(|n| n as f64 / probe_rate);
    let fur_ms = scenes[0].median_ms - scenes[1].median_ms;
    let report = BenchReport {
        adapter: ctx.choice.to_string(),
        width: args.size.width,
        height: args.size.height,
        asset,
        clock: if gpu_clock { "gpu-timestamps" } else { "wall" }.to_owned(),
        fragment_counter: if counted {
            "pipeline-statistics"
        } else {
            "none"
        }
        .to_owned(),
        probe_invocations_per_pixel: per_pixel,
        fur_fragment_invocations: fur_invocations,
        fur_fragments,
        fill_efficiency: fill_seconds.map(|t| t / (scenes[0].median_ms / 1e3)),
        fur_fill_efficiency: fill_seconds
            .filter(|_| fur_ms > 0.0)
            .map(|t| t / (fur_ms / 1e3)),
        fur_overhead: scenes[0].median_ms / scenes[1].median_ms,
        speedup_over_2002: scenes[2].median_ms / scenes[3].median_ms,
        speedup_over_2002_with_fins: scenes[2].median_ms / scenes[0].median_ms,
        flip_2002,
        speedup_at_equal_quality: equal.map(|s| scenes[2].median_ms / s.median_ms),
        equal_quality_scene: equal.map(|s| s.name.clone()),
        lod_shells_per_pixel: lod_rate,
        lod,
        herd_50_over_1: herd_scenes[2].median_ms / herd_scenes[0].median_ms,
        herd_10_over_1: herd_scenes[1].median_ms / herd_scenes[0].median_ms,
        herd: herd_scenes,
        probe_pixels_per_second: probe_rate,
        ms_per_shell,
        shell_fit_r2,
        // The lit scenes measured one after the other (the first scene of a run, right after the
        // reference frame, runs slow on the software driver: its twin in the shell sweep is
        // the one compared).
        lighting_cost_ms: scenes[5].median_ms - scenes[4].median_ms,
        deep_shadow_cost_ms: scenes[7].median_ms - scenes[5].median_ms,
        lighting_share: (scenes[7].median_ms - scenes[4].median_ms) / scenes[4].median_ms,
        fur_shadows: match b.renderer.deep_shadows() {
            Ok(()) => "deep opacity map".to_owned(),
            Err(why) => format!("hashed (no deep opacity map: {why})"),
        },
        dynamics_ms,
        dynamics_share,
        raymarch_over_16_shells: raymarch_ms / shell_points[1].1,
        raymarch_over_32_shells: raymarch_ms / shell_points[2].1,
        strand_count,
        strands_close_ratio: strand_scenes[0] / strand_scenes[1],
        strands_mid_ratio: strand_scenes[2] / strand_scenes[3],
        strands_far_ratio: strand_scenes[4] / strand_scenes[5],
        dynamics_scaling,
        dynamics_ns_per_vertex: slope * 1e6,
        dynamics_fit_r2,
        scenes,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!(
        "pelage bench on {} at {}x{} ({}); clock: {}",
        report.adapter, report.width, report.height, report.asset, report.clock
    );
    println!(
        "{:<52} {:>9} {:>9} {:>9} {:>9} {:>7} {:>10} {:>6} {:>7}",
        "scene", "median ms", "min", "max", "wall ms", "frames", "triangles", "draws", "FLIP"
    );
    for s in &report.scenes {
        println!(
            "{:<52} {:>9.2} {:>9.2} {:>9.2} {:>9.2} {:>7} {:>10} {:>6} {:>7}",
            s.name,
            s.median_ms,
            s.min_ms,
            s.max_ms,
            s.wall_median_ms,
            s.frames,
            s.triangles,
            s.draw_calls,
            s.flip_vs_reference
                .map_or_else(|| "-".to_owned(), |f| format!("{f:.4}"))
        );
    }
    println!(
        "FLIP: mean against the reference frame (64 shells, 2x2 supersampled) at t = {REFERENCE_TIME} s; fur shadows: {}",
        report.fur_shadows
    );
    let ms = |v: Option<f64>| v.map_or_else(|| "-".to_owned(), |v| format!("{v:.2}"));
    println!(
        "{:<52} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>12}",
        "per-pass medians, ms",
        "skin",
        "dynamics",
        "shadow",
        "opaque",
        "fins",
        "shells",
        "fur invoc."
    );
    for s in report.scenes.iter().filter(|s| s.passes.shadow.is_some()) {
        let p = &s.passes;
        println!(
            "{:<52} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>12}",
            s.name,
            ms(p.skin_wall),
            ms(p.dynamics_wall),
            ms(p.shadow),
            ms(p.opaque),
            ms(p.fins),
            ms(p.shells),
            s.fur_fragments
                .map_or_else(|| "-".to_owned(), |n| n.to_string())
        );
    }
    println!(
        "fur overhead (fur / no fur):          {:.2}x",
        report.fur_overhead
    );
    println!(
        "speed-up over the 2002 way:           {:.2}x (same work; {:.2}x with our fins on top)",
        report.speedup_over_2002, report.speedup_over_2002_with_fins
    );
    match (&report.equal_quality_scene, report.speedup_at_equal_quality) {
        (Some(name), Some(x)) => println!(
            "speed-up over the 2002 way at equal quality: {x:.2}x ({name}; FLIP no worse than the 2002 way's {:.4})",
            report.flip_2002.unwrap_or_default()
        ),
        _ => println!(
            "speed-up over the 2002 way at equal quality: - (no scene as close to the reference as the 2002 way's {})",
            report
                .flip_2002
                .map_or_else(|| "-".to_owned(), |f| format!("{f:.4}"))
        ),
    }
    println!(
        "herd (culled, LOD {} shells/px): {}; 10 / 1 = {:.2}x, 50 / 1 = {:.2}x",
        report.lod_shells_per_pixel,
        (report.herd.iter())
            .map(|h| format!(
                "{} {:.1} ms ({} shells, {} culled)",
                h.creatures, h.median_ms, h.shells, h.culled
            ))
            .collect::<Vec<_>>()
            .join(", "),
        report.herd_10_over_1,
        report.herd_50_over_1
    );
    println!(
        "fill probe:                           {:.0} Mpixel/s blended",
        report.probe_pixels_per_second / 1e6
    );
    match (report.fur_fragments, report.fill_efficiency) {
        (Some(n), Some(e)) => println!(
            "fill efficiency:                      {e:.2} ({n} fur fragments in (1), {} invocations a pixel as counted; {} of the time the fur adds)",
            report
                .probe_invocations_per_pixel
                .map_or_else(|| "-".to_owned(), |k| format!("{k:.4}")),
            report
                .fur_fill_efficiency
                .map_or_else(|| "-".to_owned(), |e| format!("{e:.2}"))
        ),
        _ => println!(
            "fill efficiency:                      - (no pipeline-statistics queries on this device)"
        ),
    }
    println!(
        "time per shell (8..64 shells):        {:.3} ms (R^2 {:.3})",
        report.ms_per_shell, report.shell_fit_r2
    );
    println!(
        "new lighting over the 2002 lighting:  {:+.1}% of the fur frame (hair model {:+.2} ms, deep opacity map {:+.2} ms)",
        report.lighting_share * 100.0,
        report.lighting_cost_ms,
        report.deep_shadow_cost_ms
    );
    println!(
        "ray-marched fur over 16 / 32 shells:  {:.2}x / {:.2}x of the frame",
        report.raymarch_over_16_shells, report.raymarch_over_32_shells
    );
    println!(
        "strands (hybrid / shells at the same distance): close up {:.2}x, mid {:.2}x, far {:.2}x ({} strands)",
        report.strands_close_ratio,
        report.strands_mid_ratio,
        report.strands_far_ratio,
        report.strand_count
    );
    println!(
        "fur dynamics:                         {} ms a frame, {} of the moving fur frame; {:.1} ns a vertex (R^2 {:.3} over {})",
        ms(report.dynamics_ms),
        report
            .dynamics_share
            .map_or_else(|| "-".to_owned(), |s| format!("{:.2}%", s * 100.0)),
        report.dynamics_ns_per_vertex,
        report.dynamics_fit_r2,
        (report.dynamics_scaling.iter())
            .map(|(n, ms)| format!("{n} vertices {ms:.2} ms"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}

/// The fur simulation alone (advance, dispatch, wait: wall clock) on furry spheres of about
/// 2,500, 10,000 and 40,000 vertices, `frames` frames each: (vertices, median ms).
fn dynamics_scaling(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    textures: &GpuFurTextures,
    params: &FurDynamics,
    frames: usize,
) -> anyhow::Result<Vec<(u32, f64)>> {
    let mut out = Vec::new();
    for segments in [70u32, 140, 280] {
        let mesh = pelage_core::procedural::uv_sphere(1.0, segments, segments / 2);
        let gpu = GpuMesh::new(&ctx.device, &mesh);
        let look = pelage_core::fur_look::FurLook::default();
        let fur = pelage_render::GpuFur::new(
            &ctx.device,
            &ctx.queue,
            &renderer.layouts,
            textures,
            &look,
            0.05,
            &mesh,
            &gpu,
            None,
            glam::Vec4::ONE,
        );
        let mut sim = pelage_render::GpuFurSim::new(
            &ctx.device,
            &renderer.dynamics_pass().layout,
            &fur,
            params,
            2.0,
        )?;
        let mut times = Vec::new();
        for f in 0..frames + 1 {
            let start = Instant::now();
            sim.advance(&ctx.queue, &fur, f as f64 / 30.0, Mat4::IDENTITY);
            renderer.simulate(ctx, &[], &[&sim])?;
            ctx.wait_idle()?;
            // The first frame resets (it settles the fur): not a step like the others.
            if f > 0 {
                times.push(start.elapsed().as_secs_f64() * 1e3);
            }
        }
        out.push((mesh.vertex_count() as u32, median(&mut times)));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_and_fits() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
        let (slope, r2) = fit(&[(8.0, 10.0), (16.0, 18.0), (32.0, 34.0), (64.0, 66.0)]);
        assert!((slope - 1.0).abs() < 1e-9 && (r2 - 1.0).abs() < 1e-9);
    }
}
