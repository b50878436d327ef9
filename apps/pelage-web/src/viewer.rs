//! The page's scene, with nothing of the browser in it: the built-in creature (or a dropped
//! glTF file) with its fur, on the cobbled ground, under the viewer's light, drawn by pelage's
//! [`Renderer`] into whatever view it is given. The browser glue (the `web` module) gives it the
//! canvas's texture each frame; the native tests give it an offscreen one, so every control of
//! the page is tested without a browser as well as in one.
//!
//! Nothing here reads a clock (`std::time::Instant` panics on `wasm32-unknown-unknown`): the
//! page passes the time between frames in.

use glam::Vec3;
use pelage_asset::fur_preset::{self, FurPreset};
use pelage_asset::gltf::ImportOptions;
use pelage_core::camera::DirectionalLight;
use pelage_core::creature::{self, CreatureParams};
use pelage_core::fur::{self, FurParams};
use pelage_core::mesh::Aabb;
use pelage_core::model::Model;
use pelage_core::orbit::OrbitCamera;
use pelage_render::FrameBuffers;
use pelage_render::{
    Coat, FrameScene, FrameStats, GpuContext, GpuFurTextures, GpuMaterial, GpuMesh, GpuModel,
    Renderer, RendererSettings, SceneObject, Stage, TargetViews, posed_bounds,
};
use std::path::Path;

/// Vertical field of view.
pub const FOV_Y: f32 = 0.7;
/// The background and fog colour (linear RGB), as `pelage view`'s.
const CLEAR: Vec3 = Vec3::new(0.16, 0.18, 0.22);
/// The sun: from the front left, high.
const LIGHT: Vec3 = Vec3::new(-0.45, 0.75, 0.35);
const LIGHT_COLOR: f32 = 1.1;
/// The largest .glb the page takes (the browser holds it in memory twice while importing).
pub const MAX_GLB_BYTES: u64 = 256 << 20;

/// A failure the page shows in words.
pub type Error = String;

/// What the page's switches and sliders set. Density and curl are bake parameters (changing
/// them re-bakes the fur volume); the rest change how the baked fur is drawn.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Controls {
    /// Draw the shells.
    pub shells: bool,
    /// How many shells, close up (the level of detail draws fewer when the fur is small).
    pub shell_count: u32,
    /// Draw the fins.
    pub fins: bool,
    /// Draw strands (single hairs near the silhouette) where the look has them.
    pub strands: bool,
    /// Fur length as a fraction of the subject's bounding-box diagonal.
    pub length: f32,
    /// Hairs in one tile of the fur volume (a bake parameter).
    pub density: u32,
    /// Turns of curl along a hair (a bake parameter; 0 is straight).
    pub curl: f32,
}

/// One thing to show with its fur.
#[derive(Debug)]
struct Subject {
    name: String,
    model: Model,
    gpu: GpuModel,
    rest: Aabb,
    clip: Option<usize>,
}

/// The scene of the page and everything it draws with.
#[derive(Debug)]
pub struct Viewer {
    ctx: GpuContext,
    renderer: Renderer,
    subject: Subject,
    ground: (GpuMesh, GpuMaterial),
    preset: FurPreset,
    textures: GpuFurTextures,
    controls: Controls,
    buffers: Option<FrameBuffers>,
    /// The camera, moved by the page's pointer handlers.
    pub orbit: OrbitCamera,
    clock: Clock,
    frames: u64,
    bakes: u64,
    stats: FrameStats,
}

impl Viewer {
    /// The built-in creature with the wolf preset, drawn into views of `color_format` (the
    /// canvas's sRGB view format; [`pelage_render::COLOR_FORMAT`] offscreen).
    pub fn new(ctx: GpuContext, color_format: wgpu::TextureFormat) -> Result<Viewer, Error> {
        let renderer = Renderer::new(&ctx, RendererSettings { color_format });
        let model = creature::build(&CreatureParams::default())
            .map_err(|e| format!("cannot build the built-in creature: {e}"))?;
        let preset = builtin_preset("wolf")?;
        let textures = bake_textures(&ctx, &preset.params)?;
        let ground_material = renderer.cobblestone_material(&ctx, 256, 8, 7);
        let subject = Subject::new(&ctx, &renderer, "built-in creature".into(), model)?;
        let controls = Controls::of(&preset);
        let mut viewer = Viewer {
            orbit: framing(&subject.rest),
            ground: (ground_mesh(&ctx, &subject.rest), ground_material),
            subject,
            renderer,
            preset,
            textures,
            controls,
            buffers: None,
            clock: Clock {
                time: 0.0,
                sim_time: 0.0,
                playing: true,
            },
            frames: 0,
            bakes: 1,
            stats: FrameStats::default(),
            ctx,
        };
        viewer.grow_fur();
        Ok(viewer)
    }

    /// Shows the glTF or GLB file `bytes` (named `name` in messages) with the default fur
    /// (the `guard` preset), keeping the page's controls. A file that cannot be used leaves the
    /// current subject in place and comes back as an error naming the file.
    pub fn load_gltf(&mut self, name: &str, bytes: &[u8]) -> Result<(), Error> {
        if bytes.len() as u64 > MAX_GLB_BYTES {
            return Err(format!(
                "{name}: {} bytes, more than the page takes ({MAX_GLB_BYTES})",
                bytes.len()
            ));
        }
        let options = ImportOptions::for_fur();
        // A dropped file has no folder: external buffers and images cannot be found, and the
        // import says so, naming the URI.
        let model = pelage_asset::gltf::import_slice(bytes, Path::new("."), &options)
            .map_err(|e| format!("{name}: {e}"))?;
        let subject = Subject::new(&self.ctx, &self.renderer, name.into(), model)?;
        let mut preset = builtin_preset("guard")?;
        self.controls.apply(&mut preset);
        self.textures = bake_textures(&self.ctx, &preset.params)?;
        self.bakes += 1;
        self.preset = preset;
        self.orbit = framing(&subject.rest);
        self.ground.0 = ground_mesh(&self.ctx, &subject.rest);
        self.subject = subject;
        self.clock.time = 0.0;
        self.grow_fur();
        Ok(())
    }

    /// Applies the page's controls: a bake parameter that changed re-bakes the fur volume (on
    /// this thread: the page has no worker threads); the rest only change how it is drawn.
    /// Returns whether it re-baked.
    pub fn set_controls(&mut self, controls: Controls) -> Result<bool, Error> {
        let mut preset = self.preset.clone();
        controls.apply(&mut preset);
        let rebake = preset.params != self.preset.params;
        if rebake {
            self.textures = bake_textures(&self.ctx, &preset.params)?;
            self.bakes += 1;
        }
        self.preset = preset;
        self.controls = controls;
        if rebake {
            self.grow_fur();
        } else {
            let length = self.fur_length();
            for f in self
                .subject
                .gpu
                .parts
                .iter_mut()
                .filter_map(|p| p.fur.as_mut())
            {
                f.length = length;
                f.set_shells(&self.ctx.queue, &self.preset.look);
            }
        }
        Ok(rebake)
    }

    /// The controls in effect.
    pub fn controls(&self) -> Controls {
        self.controls
    }

    /// Draws one frame `dt` seconds after the last into `resolve` (`width` x `height`, of the
    /// renderer's colour format), after moving the clip on when it plays.
    pub fn frame(
        &mut self,
        dt: f32,
        resolve: &wgpu::TextureView,
        width: u32,
        height: u32,
    ) -> Result<FrameStats, Error> {
        let buffers = match self.buffers.take() {
            Some(b) if (b.width, b.height) == (width, height) => b,
            _ => {
                let format = self.renderer.settings.color_format;
                FrameBuffers::new(&self.ctx, width, height, format).map_err(|e| e.to_string())?
            }
        };
        let drawn = self.draw(
            dt,
            TargetViews {
                buffers: &buffers,
                resolve,
            },
        );
        self.buffers = Some(buffers);
        drawn
    }

    /// Draws a frame `dt` seconds after the last into an offscreen image and reads it back
    /// (RGBA8, sRGB, rows top first): the page's picture without a browser, for the tests.
    /// Native only: the read-back waits for the GPU, which a page must not.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn frame_rgba8(&mut self, dt: f32, width: u32, height: u32) -> Result<Vec<u8>, Error> {
        let target = pelage_render::OffscreenTarget::new(&self.ctx, width, height)
            .map_err(|e| e.to_string())?;
        self.draw(dt, (&target).into())?;
        target.read_rgba8(&self.ctx).map_err(|e| e.to_string())
    }

    fn draw(&mut self, dt: f32, views: TargetViews<'_>) -> Result<FrameStats, Error> {
        let s = &mut self.subject;
        self.clock.advance(dt.clamp(0.0, 1.0), s.duration());
        let pose = s.model.pose(s.clip, self.clock.time);
        s.gpu.update(&self.ctx, &s.model, &pose);
        s.gpu.advance_dynamics(&self.ctx, self.clock.sim_time);

        let mut scene = FrameScene::new(self.orbit.camera(FOV_Y));
        scene.clear = CLEAR;
        scene.time = self.clock.time;
        let stage = Stage::around(s.rest)
            .fog(CLEAR, 0.3)
            .light(DirectionalLight {
                direction: LIGHT.normalize(),
                color: Vec3::splat(LIGHT_COLOR),
            });
        stage.apply(&mut scene);
        scene.fur.shells = self.controls.shells;
        scene.fur.fins = self.controls.fins;
        scene.fur.strands = self.controls.strands;
        let mut floor = SceneObject::new(&self.ground.0, stage.ground_transform());
        floor.material = Some(&self.ground.1);
        scene.objects.push(floor);
        s.gpu.add_to(&mut scene, true);
        let stats = (self.renderer.render(&self.ctx, &scene, views))
            .and_then(|stats| self.ctx.check().map(|()| stats))
            .map_err(|e| format!("rendering: {e}"))?;
        self.stats = stats;
        self.frames += 1;
        Ok(stats)
    }

    /// Where the clip is, in seconds.
    pub fn time(&self) -> f32 {
        self.clock.time
    }

    /// The clip's length in seconds (0 for a model with no clip).
    pub fn duration(&self) -> f32 {
        self.subject.duration()
    }

    /// Jumps to `time` seconds into the clip; the fur's motion starts again from rest.
    pub fn seek(&mut self, time: f32) {
        self.clock.time = time.clamp(0.0, self.duration());
        self.subject.gpu.reset_dynamics();
    }

    /// Plays or pauses the clip (and the fur's motion).
    pub fn set_playing(&mut self, playing: bool) {
        self.clock.playing = playing;
    }

    /// What the page reports: frames drawn, bakes, the last frame's counts, the subject.
    pub fn report(&self) -> Report {
        let s = &self.subject;
        Report {
            frames: self.frames,
            bakes: self.bakes,
            subject: s.name.clone(),
            triangles: s.gpu.triangle_count(),
            shells: self.stats.shells,
            fins: self.stats.fins,
            strands: self.stats.strands,
            time: self.clock.time,
            duration: self.duration(),
            adapter: self.ctx.choice.to_string(),
        }
    }

    /// The device everything is drawn with.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    fn fur_length(&self) -> f32 {
        self.preset.look.length * self.subject.rest.diagonal()
    }

    /// Grows the preset's fur (shells, fins, strands, dynamics) on every part of the subject.
    /// The strands are grown whether or not they are switched on: the switch is a draw flag.
    fn grow_fur(&mut self) {
        let s = &mut self.subject;
        let coat = Coat {
            textures: &self.textures,
            params: &self.preset.params,
            look: &self.preset.look,
            dynamics: &self.preset.dynamics,
            groom: None,
        };
        if let Err(e) = (s.gpu).dress(&self.ctx, &self.renderer, &s.model, &coat, &s.rest) {
            log::warn!("{e}");
        }
    }
}

/// What [`Viewer::report`] gives the page (as JSON) and the tests.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Report {
    /// Frames drawn since the page started.
    pub frames: u64,
    /// Fur volumes baked since the page started (the first included).
    pub bakes: u64,
    /// What is shown.
    pub subject: String,
    /// Its triangles.
    pub triangles: u64,
    /// Shells drawn in the last frame.
    pub shells: u32,
    /// Fin quads drawn in the last frame.
    pub fins: u64,
    /// Strands drawn in the last frame.
    pub strands: u64,
    /// Where the clip is, in seconds.
    pub time: f32,
    /// The clip's length.
    pub duration: f32,
    /// The adapter drawing the page.
    pub adapter: String,
}

impl Controls {
    /// The controls that leave `preset` as it is.
    pub fn of(preset: &FurPreset) -> Controls {
        Controls {
            shells: true,
            shell_count: preset.look.shells,
            fins: preset.look.fins,
            strands: preset.look.strands > 0,
            length: preset.look.length,
            density: preset.params.density,
            curl: preset.params.curl_turns,
        }
    }

    /// Writes the controls into `preset`, each clamped to what a bake or a draw accepts.
    fn apply(&self, preset: &mut FurPreset) {
        preset.look.shells = self.shell_count.clamp(2, 64);
        preset.look.fins = self.fins;
        preset.look.length = self.length.clamp(0.002, 0.2);
        preset.params.density = self.density.clamp(100, 60_000);
        preset.params.curl_turns = self.curl.clamp(0.0, 8.0);
    }
}

/// Where the clip and the fur's simulation are.
#[derive(Debug, Clone, Copy)]
struct Clock {
    time: f32,
    sim_time: f64,
    playing: bool,
}

impl Clock {
    /// Moves on by `dt` seconds when playing, looping a clip of `duration` seconds.
    fn advance(&mut self, dt: f32, duration: f32) {
        if !self.playing {
            return;
        }
        // At most the simulation's longest frame: a slow page slows the fur down rather than
        // resetting it every frame.
        let most = pelage_core::dynamics::STEP * pelage_core::dynamics::MAX_SUBSTEPS as f32;
        self.sim_time += f64::from(dt.min(most));
        if duration > 0.0 {
            self.time = (self.time + dt).rem_euclid(duration);
        }
    }
}

impl Subject {
    fn duration(&self) -> f32 {
        (self.clip)
            .and_then(|c| self.model.clips.get(c))
            .map_or(0.0, |c| c.duration())
    }

    fn new(
        ctx: &GpuContext,
        renderer: &Renderer,
        name: String,
        model: Model,
    ) -> Result<Subject, Error> {
        let gpu = GpuModel::new(ctx, renderer, &model, true);
        if gpu.parts.is_empty() {
            return Err(format!("{name}: the default scene draws no triangles"));
        }
        let clip = (!model.clips.is_empty()).then_some(0);
        let rest = posed_bounds(&model, &model.pose(clip, 0.0));
        if !(rest.min.is_finite() && rest.max.is_finite()) {
            return Err(format!("{name}: the model has no finite bounds"));
        }
        Ok(Subject {
            name,
            model,
            gpu,
            rest,
            clip,
        })
    }
}

fn builtin_preset(name: &str) -> Result<FurPreset, Error> {
    fur_preset::load(name).map_err(|e| format!("fur preset {name}: {e}"))
}

fn bake_textures(ctx: &GpuContext, params: &FurParams) -> Result<GpuFurTextures, Error> {
    let bake = fur::bake(params).map_err(|e| format!("fur bake: {e}"))?;
    Ok(GpuFurTextures::new(&ctx.device, &ctx.queue, &bake))
}

/// Cobbles under `rest`, four times its size across.
fn ground_mesh(ctx: &GpuContext, rest: &Aabb) -> GpuMesh {
    let mesh = pelage_core::procedural::ground(rest.diagonal() * 4.0, 16, 6.0);
    GpuMesh::new(&ctx.device, &mesh)
}

/// The camera's first view of `rest`: front right, a little above, the fur's preview included.
fn framing(rest: &Aabb) -> OrbitCamera {
    let mut orbit = OrbitCamera::framing(rest);
    orbit.distance *= 1.1;
    orbit
}
