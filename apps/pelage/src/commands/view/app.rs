//! The viewer's window: an eframe app whose central panel shows the scene drawn by pelage's
//! [`Renderer`] into a texture, with the fur design panel on the left and the timeline below.
//! Everything runs on the UI thread except fur bakes (see [`super::rebake`]).

use super::brush::{BrushSettings, Hit};
use super::gpu::{Ground, Subject, ViewTarget};
use super::load::{self, Loaded};
use super::overlay::{self, PreviewPlacement};
use super::rebake::{Debounce, Rebaker};
use super::script::{self, Observed, Request, Runner};
use pelage_asset::fur_preset;
use pelage_core::orbit::OrbitCamera;

mod controls;
mod groom;
mod scene;
use glam::Vec3;
use pelage_core::dynamics::FurDynamics;
use pelage_core::fur::{FurBake, FurParams};
use pelage_core::fur_look::FurLook;
use pelage_core::mesh::Aabb;
use pelage_render::{
    FrameStats, GpuContext, GpuFurTextures, LineVertex, Renderer, RendererSettings,
};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Vertical field of view of the 3D view.
const FOV_Y: f32 = 0.7;
/// The light and background of `pelage demo`.
const LIGHT: Vec3 = Vec3::new(-0.45, 0.75, 0.35);
const LIGHT_COLOR: f32 = 1.1;
const CLEAR: Vec3 = Vec3::new(0.16, 0.18, 0.22);

/// A screenshot of the window on its way to a file.
type Shot = (PathBuf, Arc<egui::ColorImage>);

/// What a scripted run (`--frames N --screenshot FILE`) reports back to `pelage view`.
#[derive(Debug, Clone)]
pub struct ScriptReport {
    /// One line per step.
    pub log: Vec<String>,
    /// Frames drawn during the run.
    pub frames: u32,
    /// Mean time between frames over the run's rendered frames.
    pub mean_frame_ms: f64,
    /// Wall time of the first bake on the worker.
    pub bake_ms: Option<f64>,
    pub stats: FrameStats,
}

/// A scripted run: its steps, played through the window's input (see [`super::script`]);
/// the window closes after the last.
#[derive(Debug)]
pub struct Script {
    pub steps: Vec<script::Step>,
    pub outcome: Arc<Mutex<Option<Result<ScriptReport, String>>>>,
}

/// How the viewer starts.
#[derive(Debug)]
pub struct Startup {
    pub loaded: Result<Loaded, String>,
    pub params: FurParams,
    pub look: FurLook,
    pub dynamics: FurDynamics,
    pub preset_source: String,
    pub script: Option<Script>,
}

#[derive(Debug, Clone, Copy)]
struct Toggles {
    fur: bool,
    shells: bool,
    fins: bool,
    strands: bool,
    shadows: bool,
    /// Fur shadows through the deep opacity map (off: the hashed casters).
    deep_shadows: bool,
    fog: bool,
    ground: bool,
    wireframe: bool,
    skeleton: bool,
    hairs: bool,
}

struct ScriptState {
    runner: Runner,
    outcome: Arc<Mutex<Option<Result<ScriptReport, String>>>>,
}

pub struct ViewerApp {
    rs: egui_wgpu::RenderState,
    gpu: GpuContext,
    renderer: Renderer,
    target: Option<ViewTarget>,
    texture: Option<egui::TextureId>,
    subject: Option<Subject>,
    ground: Option<Ground>,
    orbit: OrbitCamera,
    clip: Option<usize>,
    time: f32,
    playing: bool,
    speed: f32,
    show: Toggles,
    light_azimuth: f32,
    light_elevation: f32,
    params: FurParams,
    look: FurLook,
    dynamics: FurDynamics,
    /// Scene time of the fur simulation: runs on with play, unlike the clip's time, which
    /// loops (a loop's seam is not a jump for the fur).
    sim_time: f64,
    params_error: Option<String>,
    preset_path: String,
    export_path: String,
    export_force: bool,
    rebaker: Rebaker,
    debounce: Debounce,
    edited_at: Option<Instant>,
    bake: Option<Arc<FurBake>>,
    /// An export being written on a worker thread: where, and its result when done.
    export: Option<(PathBuf, Receiver<Result<usize, String>>)>,
    textures: Option<GpuFurTextures>,
    hairs: Option<pelage_core::fur::Hairs>,
    hair_lines: Vec<LineVertex>,
    bake_ms: Option<f64>,
    first_bake_ms: Option<f64>,
    edit_to_fur_ms: Option<f64>,
    first_bake_done: bool,
    lines: Vec<LineVertex>,
    stats: FrameStats,
    frame_ms: f64,
    render_ms: f64,
    /// Frame intervals since the first bake, ms: their sum and count (a running sum, not a
    /// list: a viewer left open for hours must not grow).
    frame_intervals: (f64, u64),
    /// Frames drawn, and the long-session log (`PELAGE_SOAK_LOG`, see `crate::soak`).
    frames_drawn: u64,
    soak: crate::soak::SoakLog,
    /// Script steps done, as last noted in the soak log.
    soak_steps: usize,
    last_frame: Option<Instant>,
    status: String,
    error: Option<String>,
    gpu_failed: bool,
    shots: (Sender<Shot>, Receiver<Shot>),
    shot_count: u32,
    script: Option<ScriptState>,
    /// The Groom panel's brush, and whether a drag on the fur paints with it.
    brush: BrushSettings,
    groom_tool: bool,
    /// Where "Save .glb" writes and "Export maps" exports.
    groom_path: String,
    maps_path: String,
    /// The fur under the cursor (the brush's circle is drawn there).
    brush_hit: Option<Hit>,
    posed: groom::PosedCache,
}

fn light_angles(d: Vec3) -> (f32, f32) {
    let d = d.normalize_or(Vec3::Y);
    (d.x.atan2(d.z).to_degrees(), d.y.asin().to_degrees())
}

fn light_direction(azimuth: f32, elevation: f32) -> Vec3 {
    let (sa, ca) = azimuth.to_radians().sin_cos();
    let (se, ce) = elevation.to_radians().sin_cos();
    Vec3::new(ce * sa, se, ce * ca)
}

impl ViewerApp {
    pub fn new(cc: &eframe::CreationContext<'_>, startup: Startup) -> anyhow::Result<ViewerApp> {
        let rs = cc
            .wgpu_render_state
            .clone()
            .ok_or_else(|| anyhow::anyhow!("eframe started without its wgpu renderer"))?;
        let gpu = GpuContext::from_parts(
            rs.instance.clone(),
            rs.adapter.clone(),
            rs.device.clone(),
            rs.queue.clone(),
        );
        // The viewer is pelage's own program: it reports wgpu errors in its window.
        gpu.install_error_handler();
        log::info!("viewer rendering on {}", gpu.choice);
        let renderer = Renderer::new(&gpu, RendererSettings::default());
        let egui_ctx = cc.egui_ctx.clone();
        let rebaker = Rebaker::new(move || egui_ctx.request_repaint());
        let (light_azimuth, light_elevation) = light_angles(LIGHT);
        let mut app = ViewerApp {
            rs,
            gpu,
            renderer,
            target: None,
            texture: None,
            subject: None,
            ground: None,
            orbit: OrbitCamera::framing(&Aabb {
                min: Vec3::splat(-1.0),
                max: Vec3::splat(1.0),
            }),
            clip: None,
            time: 0.0,
            playing: true,
            speed: 1.0,
            show: Toggles {
                fur: true,
                shells: true,
                fins: true,
                strands: true,
                shadows: true,
                deep_shadows: true,
                fog: false,
                ground: true,
                wireframe: false,
                skeleton: false,
                hairs: true,
            },
            light_azimuth,
            light_elevation,
            params: startup.params,
            look: startup.look,
            dynamics: startup.dynamics,
            sim_time: 0.0,
            params_error: None,
            preset_path: "fur-preset.toml".into(),
            export_path: "out/bake".into(),
            export_force: false,
            rebaker,
            debounce: Debounce::default(),
            edited_at: None,
            bake: None,
            export: None,
            textures: None,
            hairs: None,
            hair_lines: Vec::new(),
            bake_ms: None,
            first_bake_ms: None,
            edit_to_fur_ms: None,
            first_bake_done: false,
            lines: Vec::new(),
            stats: FrameStats::default(),
            frame_ms: 0.0,
            render_ms: 0.0,
            frame_intervals: (0.0, 0),
            frames_drawn: 0,
            soak: crate::soak::SoakLog::from_env(),
            soak_steps: 0,
            last_frame: None,
            status: format!("fur: {}", startup.preset_source),
            error: None,
            gpu_failed: false,
            shots: channel(),
            shot_count: 0,
            script: startup.script.map(|s| ScriptState {
                runner: Runner::new(s.steps),
                outcome: s.outcome,
            }),
            brush: BrushSettings::default(),
            groom_tool: false,
            groom_path: String::new(),
            maps_path: "out/groom-maps".into(),
            brush_hit: None,
            posed: groom::PosedCache::default(),
        };
        match startup.loaded {
            Ok(l) => app.set_subject(l),
            Err(e) => app.error = Some(e),
        }
        app.request_bake();
        Ok(app)
    }

    /// Shows `loaded`, keeping the fur design; an unusable model leaves the old one in place.
    fn set_subject(&mut self, mut loaded: Loaded) {
        // A fur preset the file carries (and `pelage view` did not start from) takes over.
        let carried_preset = loaded.carried.as_mut().and_then(|c| c.preset.take());
        match Subject::new(&self.gpu, &self.renderer, loaded) {
            Ok(mut s) => {
                if let Some(t) = &self.textures {
                    s.grow_fur(
                        &self.gpu,
                        &self.renderer,
                        t,
                        &self.params,
                        &self.look,
                        &self.dynamics,
                    );
                }
                self.orbit = OrbitCamera::framing(&overlay::with_preview(&s.rest));
                self.ground = Some(Ground::new(
                    &self.gpu,
                    &self.renderer,
                    s.rest.diagonal() * 4.0,
                ));
                self.clip = (!s.model.clips.is_empty()).then_some(0);
                self.time = 0.0;
                self.status = format!(
                    "showing {} ({} triangles, {} clips)",
                    s.name,
                    s.gpu.triangle_count(),
                    s.clips.len()
                );
                self.error = None;
                self.groom_path = s
                    .path
                    .as_deref()
                    .map(|p| groom::default_groom_path(p).display().to_string())
                    .unwrap_or_default();
                self.brush_hit = None;
                self.posed = groom::PosedCache::default();
                if !s.grooming.groom.is_empty() {
                    self.status.push_str(", with the groom it carries");
                }
                self.subject = Some(s);
                self.update_hair_lines();
                if let Some(p) = carried_preset {
                    self.params = p.params;
                    self.look = p.look;
                    self.dynamics = p.dynamics;
                    self.status.push_str(&format!(", fur: {}", p.source));
                    if let Some(s) = self.subject.as_mut() {
                        s.set_look(&self.gpu, &self.look);
                    }
                    self.apply_dynamics();
                    self.request_bake();
                }
            }
            Err(e) => self.error = Some(format!("{e:#}")),
        }
    }

    fn open(&mut self, path: &Path) {
        match load::load(Some(path)) {
            Ok(l) => self.set_subject(l),
            Err(e) => self.error = Some(format!("{e:#}")),
        }
    }

    fn request_bake(&mut self) {
        match self.params.validate() {
            Ok(()) => {
                self.params_error = None;
                if let Err(e) = self.rebaker.request(self.params.clone()) {
                    self.error = Some(e);
                }
            }
            Err(e) => self.params_error = Some(e.to_string()),
        }
    }

    /// The tile's hairs as lines beside the subject (after a bake or a model change).
    fn update_hair_lines(&mut self) {
        self.hair_lines = match (&self.hairs, &self.bake, &self.subject) {
            (Some(h), Some(b), Some(s)) => {
                overlay::hair_lines(h, &b.params, PreviewPlacement::beside(&s.rest))
            }
            _ => Vec::new(),
        };
    }

    /// Takes a finished bake: uploads its textures and regrows the fur.
    fn poll_bake(&mut self) {
        let Some(done) = self.rebaker.poll() else {
            return;
        };
        if !self.first_bake_done {
            // Frame times are reported from the first bake on.
            self.frame_intervals = (0.0, 0);
        }
        self.first_bake_done = true;
        match done.result {
            Ok((bake, hairs)) => {
                let ms = done.elapsed.as_secs_f64() * 1e3;
                self.bake_ms = Some(ms);
                self.first_bake_ms.get_or_insert(ms);
                let textures = GpuFurTextures::new(&self.gpu.device, &self.gpu.queue, &bake);
                if let Some(s) = self.subject.as_mut() {
                    s.grow_fur(
                        &self.gpu,
                        &self.renderer,
                        &textures,
                        &bake.params,
                        &self.look,
                        &self.dynamics,
                    );
                }
                if let Some(t) = self.edited_at.take() {
                    self.edit_to_fur_ms = Some(t.elapsed().as_secs_f64() * 1e3);
                }
                self.textures = Some(textures);
                self.bake = Some(Arc::new(bake));
                self.hairs = Some(hairs);
                self.update_hair_lines();
            }
            Err(e) => self.params_error = Some(e),
        }
    }

    fn save_preset(&mut self) {
        let path = PathBuf::from(self.preset_path.trim());
        let result = (fur_preset::to_toml(&self.params, &self.look, &self.dynamics)
            .map_err(anyhow::Error::from))
        .and_then(|text| {
            pelage_asset::output::write_atomic(&path, text.as_bytes()).map_err(anyhow::Error::from)
        });
        match result {
            Ok(()) => self.status = format!("saved fur preset {}", path.display()),
            Err(e) => self.error = Some(format!("saving {}: {e:#}", path.display())),
        }
    }

    fn load_preset(&mut self) {
        let spec = self.preset_path.trim().to_owned();
        match fur_preset::load(&spec) {
            Ok(p) => {
                self.params = p.params;
                self.look = p.look;
                self.dynamics = p.dynamics;
                self.status = format!("loaded fur preset {}", p.source);
                if let Some(s) = self.subject.as_mut() {
                    s.set_look(&self.gpu, &self.look);
                }
                self.apply_dynamics();
                self.edited_at = Some(Instant::now());
                self.request_bake();
            }
            Err(e) => self.error = Some(format!("{e:#}")),
        }
    }

    /// Writes the bake as `pelage bake` does, on a worker thread (KTX2 and PNG encoding of a
    /// large volume takes a while); [`Self::poll_export`] reports the result.
    fn export_bake(&mut self, ctx: &egui::Context) {
        if self.export.is_some() {
            return;
        }
        let Some(bake) = self.bake.clone() else {
            self.error = Some("no bake to export yet".into());
            return;
        };
        let dir = PathBuf::from(self.export_path.trim());
        let force = self.export_force;
        let (tx, rx) = channel();
        let wake = ctx.clone();
        let to = dir.clone();
        let spawned = std::thread::Builder::new()
            .name("pelage-view-export".into())
            .spawn(move || {
                let r = pelage_asset::fur_output::write_bake(&to, &bake, force)
                    .map(|files| files.len())
                    .map_err(|e| format!("exporting to {}: {e}", to.display()));
                let _ = tx.send(r);
                wake.request_repaint();
            });
        match spawned {
            Ok(_) => {
                self.status = format!("exporting to {}...", dir.display());
                self.export = Some((dir, rx));
            }
            Err(e) => self.error = Some(format!("exporting: cannot start a thread: {e}")),
        }
    }

    /// Takes a finished export's result; with `wait`, blocks until it is done (on exit, so
    /// that no export is cut short).
    fn poll_export(&mut self, wait: bool) {
        let Some((dir, rx)) = &self.export else {
            return;
        };
        let r = if wait {
            rx.recv().ok()
        } else {
            match rx.try_recv() {
                Ok(r) => Some(r),
                Err(std::sync::mpsc::TryRecvError::Empty) => return,
                Err(std::sync::mpsc::TryRecvError::Disconnected) => None,
            }
        };
        match r {
            Some(Ok(n)) => self.status = format!("exported {n} files to {}", dir.display()),
            Some(Err(e)) => self.error = Some(e),
            None => {
                self.error = Some(format!(
                    "exporting to {}: the export thread died",
                    dir.display()
                ))
            }
        }
        self.export = None;
    }

    fn request_screenshot(&mut self, ctx: &egui::Context, path: PathBuf) {
        let tx = self.shots.0.clone();
        let wake = ctx.clone();
        ctx.request_screenshot(move |image| {
            let _ = tx.send((path, image));
            wake.request_repaint();
        });
    }

    /// Writes screenshots that have arrived; returns the last one's size and result.
    fn save_screenshots(&mut self) -> Option<(PathBuf, [usize; 2], Result<(), String>)> {
        let mut last = None;
        while let Ok((path, image)) = self.shots.1.try_recv() {
            let [w, h] = image.size;
            let rgba: Vec<u8> = image
                .pixels
                .iter()
                .flat_map(|c| c.to_srgba_unmultiplied())
                .collect();
            let r = pelage_asset::output::write_png_rgba8(&path, w as u32, h as u32, &rgba)
                .map_err(|e| format!("writing {}: {e}", path.display()));
            match &r {
                Ok(()) => self.status = format!("saved screenshot {} ({w}x{h})", path.display()),
                Err(e) => self.error = Some(e.clone()),
            }
            last = Some((path, image.size, r));
        }
        last
    }

    fn handle_input(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_owned())
                .collect()
        });
        if let Some(path) = dropped.last() {
            self.open(path);
        }
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let (shot, space, frame) = ctx.input(|i| {
            (
                i.key_pressed(egui::Key::F12) || i.key_pressed(egui::Key::P),
                i.key_pressed(egui::Key::Space),
                i.key_pressed(egui::Key::F),
            )
        });
        if shot {
            self.shot_count += 1;
            let path = PathBuf::from(format!("pelage-view-{:03}.png", self.shot_count));
            self.request_screenshot(ctx, path);
        }
        if space {
            self.playing = !self.playing;
        }
        if frame && let Some(s) = &self.subject {
            self.orbit = OrbitCamera::framing(&overlay::with_preview(&s.rest));
        }
    }

    /// Hands the dynamics panel's values to the simulations (live).
    fn apply_dynamics(&mut self) {
        if let Some(s) = self.subject.as_mut()
            && let Err(e) = s.set_dynamics(&self.gpu, &self.dynamics)
        {
            self.error = Some(format!("fur dynamics: {e}"));
        }
    }

    /// The clip or its time was changed by hand: the fur starts again from rest.
    fn time_jumped(&mut self) {
        if let Some(s) = self.subject.as_mut() {
            s.gpu.reset_dynamics();
        }
    }

    fn advance_time(&mut self, dt: f32) {
        let Some(s) = &self.subject else { return };
        let duration = self
            .clip
            .and_then(|c| s.model.clips.get(c))
            .map_or(0.0, |c| c.duration());
        if self.playing {
            // At most the simulation's longest frame: a slow window (or a fast speed) slows the
            // fur down rather than resetting it every frame.
            let most = pelage_core::dynamics::STEP * pelage_core::dynamics::MAX_SUBSTEPS as f32;
            self.sim_time += f64::from((dt * self.speed).min(most));
        }
        if self.playing && duration > 0.0 {
            self.time = (self.time + dt * self.speed).rem_euclid(duration);
        }
        self.time = self.time.clamp(0.0, duration.max(0.0));
    }

    /// Moves a scripted run on after a frame: its screenshots, its next step, its end.
    fn run_script(
        &mut self,
        ctx: &egui::Context,
        drawn: bool,
        saved: Option<(PathBuf, [usize; 2], Result<(), String>)>,
    ) {
        let now = Instant::now();
        let seen = Observed {
            drawn,
            bake_idle: self.first_bake_done
                && self.rebaker.pending.is_none()
                && self.debounce.remaining(now).is_none(),
            export_idle: self.export.is_none(),
            edit_to_fur_ms: self.edit_to_fur_ms,
            error: self.error.clone().or_else(|| self.params_error.clone()),
        };
        let Some(st) = self.script.as_mut() else {
            return;
        };
        let from_shot =
            saved.and_then(|(path, size, r)| st.runner.screenshot_saved(&path, size, &r));
        let request = match from_shot {
            Some(r) => r,
            None => st.runner.after_frame(ctx, &seen),
        };
        self.answer(ctx, request);
    }

    /// Does what the script's runner asked for.
    fn answer(&mut self, ctx: &egui::Context, request: Request) {
        match request {
            Request::Nothing => {}
            Request::Screenshot(path) => self.request_screenshot(ctx, path),
            Request::Resize([w, h]) => {
                let ppp = ctx.pixels_per_point();
                ctx.send_viewport_cmd(egui::ViewportCommand::InnerSize(egui::vec2(
                    w as f32 / ppp,
                    h as f32 / ppp,
                )));
            }
            Request::Stroke(spec) => {
                let result = self.script_stroke(&spec);
                let Some(st) = self.script.as_mut() else {
                    return;
                };
                let next = st.runner.stroke_done(result);
                self.answer(ctx, next);
            }
            Request::Finish(result) => {
                let Some(st) = self.script.as_mut() else {
                    return;
                };
                let (sum, n) = self.frame_intervals;
                let n = n.max(1) as f64;
                let report = result.map(|()| ScriptReport {
                    log: st.runner.log.clone(),
                    frames: st.runner.frames,
                    mean_frame_ms: sum / n,
                    bake_ms: self.first_bake_ms,
                    stats: self.stats,
                });
                if let Ok(mut o) = st.outcome.lock() {
                    o.get_or_insert(report);
                }
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }
}

impl eframe::App for ViewerApp {
    fn on_exit(&mut self) {
        self.poll_export(true);
        if let Some(e) = &self.error {
            log::warn!("{e}");
        }
    }

    /// A scripted run's input events join the window's.
    fn raw_input_hook(&mut self, ctx: &egui::Context, raw_input: &mut egui::RawInput) {
        if let Some(st) = self.script.as_mut() {
            st.runner.input(ctx, raw_input);
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        let now = Instant::now();
        let dt = self
            .last_frame
            .map_or(0.0, |t| now.duration_since(t).as_secs_f64());
        self.last_frame = Some(now);
        if dt > 0.0 {
            let ms = dt * 1e3;
            self.frame_ms = if self.frame_ms == 0.0 {
                ms
            } else {
                self.frame_ms * 0.9 + ms * 0.1
            };
            self.frame_intervals.0 += ms;
            self.frame_intervals.1 += 1;
        }
        self.frames_drawn += 1;
        self.soak.frame(self.frames_drawn, &self.gpu);
        if let Some(st) = self.script.as_ref()
            && st.runner.log.len() != self.soak_steps
        {
            self.soak_steps = st.runner.log.len();
            self.soak.steps_done(self.soak_steps, self.frames_drawn);
        }
        self.poll_bake();
        self.poll_export(false);
        if self.debounce.due(now) {
            self.request_bake();
        }
        self.handle_input(&ctx);
        self.advance_time(dt.min(0.25) as f32);

        egui::Panel::left("fur_panel")
            .resizable(true)
            .default_size(320.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.side_panel(ui));
            });
        egui::Panel::bottom("timeline").show(ui, |ui| self.timeline(ui));
        let drawn = egui::CentralPanel::no_frame()
            .show(ui, |ui| self.central(ui))
            .inner;

        let saved = self.save_screenshots();
        self.run_script(&ctx, drawn, saved);

        if self.playing
            || self.script.is_some()
            || self.rebaker.pending.is_some()
            || self.export.is_some()
        {
            ctx.request_repaint();
        } else if let Some(left) = self.debounce.remaining(Instant::now()) {
            ctx.request_repaint_after(left + Duration::from_millis(5));
        }
    }
}
