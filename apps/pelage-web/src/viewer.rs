//! The page's scene, with nothing of the browser in it: the built-in creature (or a dropped
//! glTF file) with its fur, on the cobbled ground, under the viewer's light, drawn by pelage's
//! [`Renderer`] into whatever view it is given. The browser glue (the `web` module) gives it the
//! canvas's texture each frame; the native tests give it an offscreen one, so every control of
//! the page is tested without a browser as well as in one.
//!
//! Nothing here reads a clock (`std::time::Instant` panics on `wasm32-unknown-unknown`): the
//! page passes the time between frames in.

use glam::{Vec2, Vec3};
use pelage_asset::fur_extension::{self, CarriedFur};
use pelage_asset::fur_preset::{self, FurPreset};
use pelage_asset::gltf::ImportOptions;
use pelage_core::camera::DirectionalLight;
use pelage_core::creature::{self, CreatureParams};
use pelage_core::fur::{self, FurParams};
use pelage_core::groom::{Brush, Falloff, Groom, GroomCanvas, MapKind, Stroke};
use pelage_core::groom_pick;
use pelage_core::mesh::{Aabb, Mesh};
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
/// The side of the groom's maps when the subject carries none (a small canvas: the page
/// rasterises it on its one thread).
pub const GROOM_MAP_SIZE: u32 = 256;
/// A new stroke point is taken when the pointer's hit has moved this fraction of the radius.
const POINT_SPACING: f32 = 0.2;
/// Most points one stroke takes (each new point repaints the stroke so far): a longer drag
/// goes on as a new stroke from its last point.
const MAX_STROKE_POINTS: usize = 64;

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
    /// The .glb it was opened from (what "download .glb" extends); `None` for the built-in
    /// creature, which has no file.
    glb: Option<Vec<u8>>,
    groom: Grooming,
}

/// The brushes the page offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BrushKind {
    /// Lays the fur along the drag.
    Comb,
    /// Paints the fur's length (the value: look lengths, 0 up to the groom's `length_max`).
    Length,
}

/// The subject's groom and what painting it needs.
#[derive(Debug)]
struct Grooming {
    groom: Groom,
    /// The furry primitives at rest (the canvas's surface, the hit test's rest side).
    rest_meshes: Vec<Mesh>,
    /// Built at the first stroke; `Err` says why the subject cannot be painted.
    canvas: Option<Result<GroomCanvas, Error>>,
    /// The rest diagonal a brush radius is a fraction of.
    diagonal: f32,
    /// The drag under way: the groom before it and the stroke so far.
    active: Option<(Groom, Stroke)>,
    strokes: u64,
}

impl Grooming {
    fn new(model: &Model, groom: Groom) -> Grooming {
        Grooming {
            groom,
            rest_meshes: groom_pick::rest_meshes(model),
            canvas: None,
            diagonal: groom_pick::rest_diagonal(model),
            active: None,
            strokes: 0,
        }
    }

    /// The canvas at the size of the groom's maps ([`GROOM_MAP_SIZE`] square when it has none).
    fn canvas(&mut self, name: &str) -> Result<&GroomCanvas, Error> {
        let (w, h) = (MapKind::ALL.iter())
            .find_map(|&k| self.groom.map(k).map(|m| (m.width, m.height)))
            .unwrap_or((GROOM_MAP_SIZE, GROOM_MAP_SIZE));
        let (meshes, set) = (&self.rest_meshes, self.groom.tex_coord);
        let canvas = (self.canvas)
            .get_or_insert_with(|| groom_pick::canvas(meshes, w, h, set, name))
            .as_ref();
        canvas.map_err(Clone::clone)
    }

    /// Adds `point` (rest space) to the stroke under way and repaints the stroke so far from
    /// the groom before it; returns whether the groom changed.
    fn extend(&mut self, name: &str, point: Vec3) -> Result<bool, Error> {
        self.canvas(name)?;
        let Some((before, stroke)) = self.active.as_mut() else {
            return Ok(false);
        };
        if let Some(&last) = stroke.points.last() {
            if last.distance(point) < stroke.radius * POINT_SPACING {
                return Ok(false);
            }
            if stroke.points.len() >= MAX_STROKE_POINTS {
                // A long drag: this part is done, the rest is a new stroke from its last point.
                *before = self.groom.clone();
                stroke.points = vec![last];
            }
        }
        stroke.points.push(point);
        if stroke.brush == Brush::Comb && stroke.points.len() < 2 {
            return Ok(false);
        }
        let mut g = before.clone();
        if let Some(Ok(canvas)) = &self.canvas {
            canvas.paint(&mut g, stroke);
        }
        let changed = g != self.groom;
        self.groom = g;
        Ok(changed)
    }

    fn coat_groom(&self) -> Option<&Groom> {
        (!self.groom.is_empty()).then_some(&self.groom)
    }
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
    /// The last frame's width over height (what a pointer's NDC is picked with).
    aspect: f32,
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
        let subject = Subject::new(&ctx, &renderer, "built-in creature".into(), model, None)?;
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
            aspect: 1.0,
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
        // A groom the file carries is where painting starts (and what the fur shows).
        let mut subject = Subject::new(
            &self.ctx,
            &self.renderer,
            name.into(),
            model,
            Some(bytes.to_vec()),
        )?;
        match fur_extension::read_carried_slice(bytes, Path::new("."), name) {
            Ok(Some(c)) => subject.groom = Grooming::new(&subject.model, c.groom),
            Ok(None) => {}
            Err(e) => log::warn!("{name}: its fur is not read, the groom starts empty: {e}"),
        }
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
        let (w, h) = (views.buffers.width, views.buffers.height);
        self.aspect = w.max(1) as f32 / h.max(1) as f32;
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

    /// Starts a stroke of `kind` at the pointer's `ndc` (x right, y up, -1..1 across the last
    /// frame drawn): `value` is a length brush's length in look lengths (clamped to 0 ..
    /// the groom's `length_max`; a comb ignores it), `radius` a fraction of the subject's rest
    /// diagonal (clamped to 0.001..=1). Returns whether the groom changed (a comb paints from
    /// its second point on). A pointer off the subject paints nothing.
    pub fn brush_begin(
        &mut self,
        kind: BrushKind,
        value: f32,
        radius: f32,
        ndc: Vec2,
    ) -> Result<bool, Error> {
        let g = &mut self.subject.groom;
        let brush = match kind {
            BrushKind::Comb => Brush::Comb,
            BrushKind::Length if value.is_finite() => {
                Brush::Length(value.clamp(0.0, g.groom.length_max))
            }
            BrushKind::Length => return Err(format!("length {value} is not a number")),
        };
        if !radius.is_finite() {
            return Err(format!("brush radius {radius} is not a number"));
        }
        self.brush_end();
        let g = &mut self.subject.groom;
        g.active = Some((
            g.groom.clone(),
            Stroke {
                brush,
                points: Vec::new(),
                radius: radius.clamp(0.001, 1.0) * g.diagonal,
                strength: 1.0,
                falloff: Falloff::Smooth,
                mirror_x: false,
            },
        ));
        self.brush_move(ndc)
    }

    /// Carries the stroke under way on to the pointer's `ndc`; returns whether the groom
    /// changed (its copy on the GPU is then updated). Without a stroke under way, or off the
    /// subject, nothing changes.
    pub fn brush_move(&mut self, ndc: Vec2) -> Result<bool, Error> {
        let s = &mut self.subject;
        if s.groom.active.is_none() || !ndc.is_finite() {
            return Ok(false);
        }
        let vp = self.orbit.camera(FOV_Y).view_projection(self.aspect);
        let Some((origin, dir)) = groom_pick::pick_ray(vp, ndc) else {
            return Ok(false);
        };
        let pose = s.model.pose(s.clip, self.clock.time);
        let posed = groom_pick::posed_furry_meshes(&s.model, &pose);
        let Some(hit) = groom_pick::hit(&posed, &s.groom.rest_meshes, origin, dir) else {
            return Ok(false);
        };
        if !s.groom.extend(&s.name, hit.rest)? {
            return Ok(false);
        }
        let groom = s.groom.coat_groom();
        (s.gpu).set_groom(&self.ctx, &self.renderer, &s.model, &self.textures, groom);
        Ok(true)
    }

    /// Ends the stroke under way (if any).
    pub fn brush_end(&mut self) {
        let g = &mut self.subject.groom;
        if let Some((before, _)) = g.active.take()
            && before != g.groom
        {
            g.strokes += 1;
        }
    }

    /// One drag of a brush through `points` (NDC, as [`Viewer::brush_begin`]'s): begin, move,
    /// end. Returns whether the groom changed.
    pub fn brush_stroke(
        &mut self,
        kind: BrushKind,
        value: f32,
        radius: f32,
        points: &[Vec2],
    ) -> Result<bool, Error> {
        let Some((&first, rest)) = points.split_first() else {
            return Ok(false);
        };
        let mut changed = self.brush_begin(kind, value, radius, first)?;
        for &p in rest {
            changed |= self.brush_move(p)?;
        }
        self.brush_end();
        Ok(changed)
    }

    /// The subject's groom (what the brushes paint).
    pub fn groom(&self) -> &Groom {
        &self.subject.groom.groom
    }

    /// The .glb the subject was opened from with the groom and the current fur preset as its
    /// `PELAGE_fur` extension. The built-in creature has no file to extend: an error says so
    /// (the page disables its download button; see [`Report::downloadable`]).
    pub fn groomed_glb(&self) -> Result<Vec<u8>, Error> {
        let s = &self.subject;
        let glb = (s.glb.as_deref()).ok_or_else(|| {
            format!(
                "the {} has no .glb to carry its groom: open a .glb file to download one",
                s.name
            )
        })?;
        let fur = CarriedFur {
            groom: s.groom.groom.clone(),
            preset: Some(self.preset.clone()),
        };
        fur_extension::with_fur(glb, &fur).map_err(|e| format!("{}: {e}", s.name))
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
            strokes: s.groom.strokes,
            downloadable: s.glb.as_deref().is_some_and(|b| b.starts_with(b"glTF")),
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
            groom: s.groom.coat_groom(),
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
    /// Brush strokes that changed the subject's groom since it was opened.
    pub strokes: u64,
    /// Whether [`Viewer::groomed_glb`] has a .glb to extend (false for the built-in creature
    /// and for a .gltf).
    pub downloadable: bool,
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
        glb: Option<Vec<u8>>,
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
        let groom = Grooming::new(&model, Groom::default());
        Ok(Subject {
            name,
            model,
            gpu,
            rest,
            clip,
            glb,
            groom,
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
