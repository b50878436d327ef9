//! The suite on the GPU: the subject, its stage and its herd built once, then every scene of
//! [`SCENES`] set up as the table says and timed in order, the reference frame drawn last and
//! every scored still compared with it.

// The 2002 path draws the shadow map from the vertex buffers without re-skinning them (the
// 2002 renderer re-skinned there too), so its time is an underestimate: the speed-up it gives
// is conservative.

use crate::harness::{Clock, fur_fragments, median};
use crate::report::{self, BenchReport, Measured, PassTimes, SceneTiming};
use crate::scenes::{Draw, Lighting, SCENES, Street, View};
use crate::{HERD, Options, Progress, REFERENCE_TIME, flip_mean};
use anyhow::{Context, bail};
use glam::{Mat4, Vec3};
use pelage_asset::fur_preset::{self, FurPreset};
use pelage_asset::gltf::ImportOptions;
use pelage_core::camera::Camera;
use pelage_core::dynamics::FurDynamics;
use pelage_core::fur::FurBake;
use pelage_core::fur_look::FurLook;
use pelage_core::herd;
use pelage_core::mesh::{Aabb, Mesh};
use pelage_core::model::Model;
use pelage_render::{
    Coat, FillProbe, FrameProfile, FrameScene, FrameStats, GpuContext, GpuFur, GpuFurSim,
    GpuFurTextures, GpuHerd, GpuMesh, GpuModel, HerdVariant, LegacyRenderer, OffscreenTarget,
    ProfileSupport, Renderer, RendererSettings, SceneObject, Stage, posed_bounds,
};
use std::sync::Mutex;
use std::time::Instant;

/// Where [`run`] sends its [`Progress`].
type OnProgress<'p> = dyn FnMut(Progress<'_>) + Send + 'p;

/// Runs the suite on the headless adapter as `options` say and returns its report; progress
/// goes to `progress` as the work goes on (the fur bake, then one step a scene and one for the
/// reference frame).
pub fn run(options: &Options, progress: &mut OnProgress<'_>) -> anyhow::Result<BenchReport> {
    let (model, asset) = match &options.asset {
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
                detail: options.detail,
                ..Default::default()
            })
            .context("cannot build the creature")?,
            "the built-in creature".to_owned(),
        ),
    };
    let clip = match &options.clip {
        Some(k) => Some(model.find_clip(k).with_context(|| asset.clone())?),
        None if model.clips.is_empty() => None,
        None => Some(0),
    };
    let ctx = GpuContext::headless()?;
    // Refuse a size the adapter cannot take before any work is done.
    pelage_render::check_size(&ctx, options.width, options.height)?;
    let mut renderer = Renderer::new(&ctx, RendererSettings::default());
    let support = ProfileSupport::of(&ctx);
    let (gpu_clock, counted) = if options.no_queries {
        (false, false)
    } else {
        (support.timestamps, support.pipeline_statistics)
    };
    // Profiling only where it measures something: it adds a sync after the skin pass.
    renderer.set_profiling(&ctx, gpu_clock || counted);
    let mut gpu = GpuModel::new(&ctx, &renderer, &model, true);
    let preset = fur_preset::load(&options.fur)?;
    let bake = bake(&preset, progress)?;
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, &bake);
    let rest = model.pose(clip, 0.0);
    let bounds = posed_bounds(&model, &rest);
    let mut look = preset.look.clone();
    look.shells = 16;
    // The level of detail of the scenes that use it; every other scene draws every shell.
    let lod_rate = match options.lod {
        true if look.shell_lod > 0.0 => look.shell_lod,
        true => FurLook::default().shell_lod,
        false => 0.0,
    };
    look.shell_lod = 0.0;
    // Dressed without strands and with the fur still: the scenes add them one by one.
    let bare_look = FurLook {
        strands: 0,
        ..look.clone()
    };
    let at_rest = FurDynamics {
        enabled: false,
        ..preset.dynamics.clone()
    };
    let coat = Coat {
        textures: &textures,
        params: &bake.params,
        look: &bare_look,
        dynamics: &at_rest,
        groom: None,
    };
    dress_subject(
        &ctx,
        &renderer,
        &textures,
        Dressing::Coat {
            model: &model,
            gpu: &mut gpu,
            coat: &coat,
            rest: &bounds,
        },
    )?;
    let camera_dir = Vec3::new(1.0, 0.35, 0.8);
    let camera = Camera::framing(&bounds, camera_dir, 40f32.to_radians());
    let clock = Clock::new(options.quick, gpu_clock);
    let target = OffscreenTarget::new(&ctx, options.width, options.height)?;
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
    let coarse_detail = (0.3 * options.detail).max(0.25);
    let (fulls, coarses): (Vec<Model>, Vec<Model>) = match &options.asset {
        Some(_) => (Vec::new(), Vec::new()),
        None => (
            (1..3u64)
                .map(|seed| creature(seed, options.detail))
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
        framing: camera,
        clock,
        lod_rate,
        strands: false,
        herd,
        herd_drawn: 0,
        herd_ground,
        herd_shadows,
    };

    // The fur's motion in the dynamics scene (inertia from the walk, gravity and a gusty
    // breeze), and at rest everywhere else.
    let units_per_metre = pelage_render::units_per_metre(&bounds, &preset.dynamics);
    let moving = FurDynamics {
        enabled: true,
        wind: [2.0, 0.0, 1.0],
        ..preset.dynamics.clone()
    };
    let still = FurDynamics {
        enabled: false,
        ..moving.clone()
    };
    // Whether the subject has its simulation yet, and whether its fur moves now.
    let (mut has_sim, mut fur_moves) = (false, false);
    // Strands for the strand scenes, grown before the first of them.
    let strand_count = if look.strands > 0 {
        look.strands
    } else {
        options.default_strands
    };
    let mut grown = false;
    // Whether the subject wears bench_groom now.
    let mut groomed = false;
    let mut dynamics_scaling = None;
    let mut probe_invocations = None;

    progress(Progress::Begin {
        what: "benchmarking",
        unit: "scenes",
        steps: SCENES.len() as u64 + 1,
    });
    let mut scenes = Vec::with_capacity(SCENES.len());
    // The still of each scored scene at the reference time, scored once all are timed (the
    // reference's big frame is drawn last, so that it cannot slow the timing after it).
    let mut stills: Vec<Option<Vec<u8>>> = Vec::with_capacity(SCENES.len());
    for scene in SCENES {
        let title = scene.title(lod_rate, strand_count);
        let (timing, still_image) = match &scene.draw {
            Draw::Street(street) => {
                b.set_street(street);
                if street.groomed != groomed {
                    let groom = street.groomed.then(|| bench_groom(&model));
                    (b.gpu).set_groom(b.ctx, &b.renderer, &model, &textures, groom.as_ref());
                    groomed = street.groomed;
                }
                if street.dynamics != fur_moves {
                    let params = if street.dynamics { &moving } else { &still };
                    dress_subject(
                        b.ctx,
                        &b.renderer,
                        &textures,
                        Dressing::Dynamics {
                            gpu: &mut b.gpu,
                            params,
                            units_per_metre,
                            first: !has_sim,
                        },
                    )?;
                    (has_sim, fur_moves) = (true, street.dynamics);
                }
                if street.strands && !grown {
                    dress_subject(
                        b.ctx,
                        &b.renderer,
                        &textures,
                        Dressing::Strands {
                            model: &model,
                            gpu: &mut b.gpu,
                            bake: &bake,
                            count: strand_count,
                            segments: look.strand_segments,
                        },
                    )?;
                    grown = true;
                }
                let timing = b.scene(scene.name, &title, street)?;
                let image = if scene.scored {
                    Some(b.snapshot(street.legacy, street.fins, street.lighting)?)
                } else {
                    None
                };
                (timing, image)
            }
            Draw::Probe { layers } => {
                // The simulation alone, between the street scenes and the probe.
                if dynamics_scaling.is_none() {
                    let frames = clock.warmup + clock.frames;
                    dynamics_scaling = Some(simulation_scaling(
                        b.ctx,
                        &mut b.renderer,
                        &textures,
                        &moving,
                        frames,
                    )?);
                }
                let (timing, invocations) =
                    b.probe(scene.name, &title, *layers, options.no_queries)?;
                probe_invocations = invocations;
                (timing, None)
            }
        };
        progress(Progress::Message(scene.stage));
        progress(Progress::Step);
        scenes.push(timing);
        stills.push(still_image);
    }
    if fur_moves {
        // At rest for the reference frame.
        let rest = Dressing::Dynamics {
            gpu: &mut b.gpu,
            params: &still,
            units_per_metre,
            first: false,
        };
        dress_subject(b.ctx, &b.renderer, &textures, rest)?;
    }
    let dynamics_scaling = match dynamics_scaling {
        Some(s) => s,
        None => simulation_scaling(
            b.ctx,
            &mut b.renderer,
            &textures,
            &moving,
            clock.warmup + clock.frames,
        )?,
    };
    // The reference frame is the subject alone, framed, without strands.
    b.camera = b.framing;
    b.herd_drawn = 0;
    b.strands = false;
    progress(Progress::Message("reference"));
    let reference = b.reference()?;
    progress(Progress::Step);
    progress(Progress::Finish);
    for (s, still) in scenes.iter_mut().zip(&stills) {
        if let Some(still) = still {
            s.flip_vs_reference = Some(flip_mean(options.width, options.height, &reference, still));
        }
    }
    report::derive(Measured {
        adapter: ctx.choice.to_string(),
        width: options.width,
        height: options.height,
        asset,
        gpu_clock,
        counted,
        scenes,
        probe_invocations,
        lod_rate,
        fur_shadows: match b.renderer.deep_shadows() {
            Ok(()) => "deep opacity map".to_owned(),
            Err(why) => format!("hashed (no deep opacity map: {why})"),
        },
        strand_count,
        dynamics_scaling,
    })
}

/// Bakes the preset's volume, reporting each step.
fn bake(preset: &FurPreset, progress: &mut OnProgress<'_>) -> anyhow::Result<FurBake> {
    progress(Progress::Begin {
        what: "baking fur",
        unit: "steps",
        steps: preset.params.bake_steps(),
    });
    progress(Progress::Message(&preset.source));
    let result = {
        // The bake reports from its worker threads.
        let shared = Mutex::new(&mut *progress);
        pelage_core::fur::bake_with_progress(&preset.params, &|_| {
            if let Ok(mut p) = shared.lock() {
                (*p)(Progress::Step);
            }
        })
    };
    progress(Progress::Finish);
    result.with_context(|| format!("{}: invalid fur parameters", preset.source))
}

/// A fur set-up of the suite (see [`dress_subject`]).
enum Dressing<'a> {
    /// The subject's coat.
    Coat {
        model: &'a Model,
        gpu: &'a mut GpuModel,
        coat: &'a Coat<'a>,
        rest: &'a Aabb,
    },
    /// The subject's fur in motion, or at rest (`params.enabled`); `first`: the simulation is
    /// not there yet.
    Dynamics {
        gpu: &'a mut GpuModel,
        params: &'a FurDynamics,
        units_per_metre: f32,
        first: bool,
    },
    /// Strands on the subject, from the bake's parameters.
    Strands {
        model: &'a Model,
        gpu: &'a mut GpuModel,
        bake: &'a FurBake,
        count: u32,
        segments: u32,
    },
    /// A furry sphere and its simulation, for timing the simulation alone.
    Sphere {
        mesh: &'a Mesh,
        gpu: &'a GpuMesh,
        params: &'a FurDynamics,
    },
}

/// Every fur set-up call of the suite in one place: it puts the fur (coat, motion, strands) on
/// the subject, or makes the simulation's sphere (returned with its simulation).
fn dress_subject(
    ctx: &GpuContext,
    renderer: &Renderer,
    textures: &GpuFurTextures,
    how: Dressing<'_>,
) -> anyhow::Result<Option<(GpuFur, GpuFurSim)>> {
    match how {
        Dressing::Coat {
            model,
            gpu,
            coat,
            rest,
        } => gpu.dress(ctx, renderer, model, coat, rest)?,
        Dressing::Dynamics {
            gpu,
            params,
            units_per_metre,
            first: true,
        } => gpu.enable_dynamics(ctx, renderer, params, units_per_metre)?,
        Dressing::Dynamics {
            gpu,
            params,
            units_per_metre,
            first: false,
        } => gpu.set_dynamics(ctx, params, units_per_metre)?,
        Dressing::Strands {
            model,
            gpu,
            bake,
            count,
            segments,
        } => gpu.grow_strands(ctx, renderer, model, &bake.params, count, segments)?,
        Dressing::Sphere { mesh, gpu, params } => {
            let look = FurLook::default();
            let fur = GpuFur::new(
                &ctx.device,
                &ctx.queue,
                &renderer.layouts,
                textures,
                &look,
                0.05,
                mesh,
                gpu,
                None,
                glam::Vec4::ONE,
            );
            let sim = GpuFurSim::new(
                &ctx.device,
                &renderer.dynamics_pass().layout,
                &fur,
                params,
                2.0,
            )?;
            return Ok(Some((fur, sim)));
        }
    }
    Ok(None)
}

/// The fur simulation alone (advance, dispatch, wait: wall clock) on furry spheres of about
/// 2,500, 10,000 and 40,000 vertices, `frames` frames each: (vertices, median ms).
fn simulation_scaling(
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
        let sphere = Dressing::Sphere {
            mesh: &mesh,
            gpu: &gpu,
            params,
        };
        let (fur, mut sim) =
            dress_subject(ctx, renderer, textures, sphere)?.context("no furry sphere")?;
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
    /// The camera framing the subject (scenes zoom from it).
    framing: Camera,
    clock: Clock,
    /// Shells a pixel of fur length of the level-of-detail scenes (0: off).
    lod_rate: f32,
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
    /// Sets the look, the camera, the herd and the strands as `street` says.
    fn set_street(&mut self, street: &Street) {
        let (shells, rate) = street.look.resolve(self.lod_rate);
        let raymarch = street.look.raymarch;
        self.set_look(|l| {
            l.shells = shells;
            l.shell_lod = rate;
            if let Some(on) = raymarch {
                l.raymarch = on;
            }
        });
        self.camera = match street.view {
            View::Framing => self.framing,
            View::Zoomed(zoom) => self.framing.zoomed(zoom),
        };
        self.herd_drawn = street.herd;
        self.strands = street.strands;
    }

    /// Times the clock's frames of `street` (after its warm-up), the clip advancing 1/30 s a
    /// frame.
    fn scene(
        &mut self,
        key: &'static str,
        name: &str,
        street: &Street,
    ) -> anyhow::Result<SceneTiming> {
        let Street {
            fur,
            legacy,
            fins,
            lighting,
            ..
        } = *street;
        self.set_look(|l| l.kajiya_kay = lighting.kajiya_kay);
        let clock = self.clock;
        let frame = |f: usize| -> anyhow::Result<(Option<FrameProfile>, bool, FrameStats)> {
            let t = f as f32 / 30.0;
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
            Ok((profile, scene.shadows.is_some(), stats))
        };
        let timed = clock.run(frame, |&(profile, shadows, _)| {
            let p = profile.unwrap_or_default();
            p.gpu_ms(shadows)
                .map(|g| g + p.skin_wall_ms + p.dynamics_wall_ms)
        })?;
        self.ctx.check()?;
        let stats = timed.samples.last().map(|s| s.2).unwrap_or_default();
        let profiles: Vec<FrameProfile> = (timed.samples.iter())
            .map(|s| s.0.unwrap_or_default())
            .collect();
        let (median_ms, min_ms, max_ms) = timed.spread();
        Ok(SceneTiming {
            key,
            name: name.to_owned(),
            median_ms,
            min_ms,
            max_ms,
            frames: clock.frames,
            triangles: stats.triangles,
            draw_calls: stats.draw_calls,
            shells: stats.shells,
            culled: stats.culled,
            wall_median_ms: timed.wall_median(),
            passes: PassTimes::of(&profiles, legacy),
            fur_fragments: fur_fragments(&profiles),
            flip_vs_reference: None,
        })
    }

    /// Times the fill probe: `layers` full-screen blended layers; also the fragment-shader
    /// invocations of its last frame, where counted.
    fn probe(
        &mut self,
        key: &'static str,
        name: &str,
        layers: u32,
        no_queries: bool,
    ) -> anyhow::Result<(SceneTiming, Option<u64>)> {
        let mut probe = FillProbe::new(&self.ctx.device, pelage_render::COLOR_FORMAT);
        if no_queries {
            probe = probe.without_queries();
        }
        let clock = self.clock;
        let timed = clock.run(
            |_| probe.draw(self.ctx, (&self.target).into(), layers),
            |m| m.gpu_ms,
        )?;
        let invocations = timed.samples.last().and_then(|m| m.fragment_invocations);
        let (median_ms, min_ms, max_ms) = timed.spread();
        let timing = SceneTiming {
            key,
            name: name.to_owned(),
            median_ms,
            min_ms,
            max_ms,
            frames: clock.frames,
            triangles: layers as u64,
            draw_calls: 1,
            shells: 0,
            culled: 0,
            wall_median_ms: timed.wall_median(),
            passes: PassTimes::default(),
            fur_fragments: None,
            flip_vs_reference: None,
        };
        Ok((timing, invocations))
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
            l.shells = FurLook::MAX_SHELLS;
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
    fn look<T>(&self, read: impl Fn(&FurLook) -> T) -> T {
        let look = (self.gpu.parts.iter())
            .find_map(|p| p.fur.as_ref().map(|f| f.look.clone()))
            .unwrap_or_default();
        read(&look)
    }

    /// Changes every part's fur look by `edit` (the subject's and the herd's).
    fn set_look(&mut self, edit: impl Fn(&mut FurLook)) {
        self.herd.set_look(&self.ctx.queue, &edit);
        for part in &mut self.gpu.parts {
            if let Some(fur) = &mut part.fur {
                let mut look = fur.look.clone();
                edit(&mut look);
                fur.set_shells(&self.ctx.queue, &look);
            }
        }
    }
}

/// A full groom for the subject: every map at 512x512, near neutral (the fur stays the fur the
/// scored scenes draw, give or take) but varying texel to texel, so that every technique
/// samples real maps. Deterministic.
fn bench_groom(model: &Model) -> pelage_core::groom::Groom {
    use pelage_core::groom::{Groom, GroomMap};
    let _ = model;
    const N: u32 = 512;
    let map = |f: &dyn Fn(u32, u32) -> [u8; 4]| GroomMap {
        width: N,
        height: N,
        texels: (0..N * N).flat_map(|i| f(i % N, i / N)).collect(),
    };
    let wave = |x: u32, y: u32, k: u32| ((x * 7 + y * 13 + k) % 32) as u8;
    Groom {
        tex_coord: 0,
        length: Some(map(&|x, y| [112 + wave(x, y, 0), 0, 0, 255])),
        length_max: 2.0,
        density: Some(map(&|x, y| [224 + wave(x, y, 5), 0, 0, 255])),
        direction: Some(map(&|x, y| {
            [112 + wave(x, y, 3), 112 + wave(y, x, 9), 0, 255]
        })),
        clump: Some(map(&|x, y| [wave(x, y, 1) * 4, 0, 0, 255])),
        color: Some(map(&|x, y| [255, 240 + wave(x, y, 2) / 2, 240, 255])),
    }
}
