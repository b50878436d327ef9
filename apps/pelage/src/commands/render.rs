//! `pelage render`: one still image of a built-in mesh (later: a glTF character, with fur).

use crate::cli::{
    self, FrameRange, Shard, Size, parse_color, parse_direction, parse_frames, parse_shard,
    parse_size, parse_vector,
};
use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use glam::{Mat4, Vec3, Vec4};
use pelage_asset::fur_preset;
use pelage_asset::gltf::ImportOptions;
use pelage_core::camera::{Camera, DirectionalLight};
use pelage_core::mesh::Aabb;
use pelage_core::model::Model;
use pelage_core::procedural::Shape;
use pelage_render::{
    Coat, FrameScene, GpuContext, GpuFur, GpuFurSim, GpuFurTextures, GpuMesh, GpuModel,
    MaterialDesc, OffscreenTarget, Renderer, RendererSettings, SceneObject, Stage, posed_bounds,
};
use std::path::{Path, PathBuf};

mod reference;

/// The built-in meshes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MeshArg {
    Sphere,
    Torus,
    Cube,
}

impl From<MeshArg> for Shape {
    fn from(m: MeshArg) -> Shape {
        match m {
            MeshArg::Sphere => Shape::Sphere,
            MeshArg::Torus => Shape::Torus,
            MeshArg::Cube => Shape::Cube,
        }
    }
}

/// How the fur is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FurModeArg {
    /// Shells and fins only.
    Shells,
    /// Strands everywhere (and the inner shells), whatever the fur's size on screen.
    Strands,
    /// Strands where the fur is large on screen, shells and fins where it is small, cross-faded
    /// (the preset's `strand_fade_start` / `strand_fade_end`, fur length in pixels); the coat
    /// under them is shells, or ray-marched where the preset's `[look] raymarch` says so.
    Hybrid,
    /// Ray-marched fur (the volume traced per pixel through the fur layer, no shell slicing)
    /// and fins, no strands.
    Raymarch,
}

/// Strands grown for `--fur-mode strands|hybrid` when the preset asks for none.
pub const DEFAULT_STRANDS: u32 = 100_000;

/// Sets `look`'s strands for `mode`: none for shells; `strands` (or the look's, or
/// [`DEFAULT_STRANDS`]) for strands, drawn at every size; the same for hybrid, faded in and out
/// by the look's `strand_fade_start` / `strand_fade_end`; ray-marched fur without strands for
/// raymarch (shells for shells and strands; hybrid keeps the look's choice).
pub fn apply_fur_mode(
    look: &mut pelage_core::fur_look::FurLook,
    mode: FurModeArg,
    strands: Option<u32>,
) {
    match mode {
        FurModeArg::Shells | FurModeArg::Strands => look.raymarch = false,
        FurModeArg::Raymarch => look.raymarch = true,
        FurModeArg::Hybrid => {}
    }
    if matches!(mode, FurModeArg::Shells | FurModeArg::Raymarch) {
        look.strands = 0;
        return;
    }
    look.strands = match (strands, look.strands) {
        (Some(n), _) => n,
        (None, 0) => DEFAULT_STRANDS,
        (None, n) => n,
    };
    if mode == FurModeArg::Strands {
        (look.strand_fade_start, look.strand_fade_end) = (0.0, 0.0);
    }
}

/// How the fur casts shadows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FurShadowArg {
    /// The deep opacity map: light falls off smoothly through the coat (the default; falls back
    /// to `hashed` where the adapter cannot draw it).
    Deep,
    /// The shells cast into the shadow map as hashed alpha-tested layers.
    Hashed,
}

#[derive(Debug, Clone, Args)]
pub struct RenderArgs {
    /// A glTF 2.0 asset (.gltf or .glb) to render; without it, a built-in mesh (--mesh).
    pub asset: Option<PathBuf>,
    /// Built-in mesh to render when no asset is given.
    #[arg(long, value_enum, default_value = "sphere")]
    pub mesh: MeshArg,
    /// Output PNG file (a folder with --frames).
    #[arg(long, short, default_value = "pelage.png")]
    pub out: PathBuf,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, value_parser = parse_size, default_value = "512x512")]
    pub size: Size,
    /// Direction toward the light, X,Y,Z (world space, +Y up).
    #[arg(long, value_parser = parse_direction, allow_hyphen_values = true)]
    pub light: Option<Vec3>,
    /// Direction from the subject toward the camera, X,Y,Z.
    #[arg(long, value_parser = parse_direction, allow_hyphen_values = true, default_value = "0.9,0.55,1.6")]
    pub view: Vec3,
    /// Zoom: 1 frames the whole subject; 2 is twice as close.
    #[arg(long, default_value_t = 1.0)]
    pub zoom: f32,
    /// Where the camera aims, as fractions of the subject's bounds along X,Y,Z (0.5,0.5,0.5
    /// is the centre; on a character facing +Z, 0.5,0.85,1 is about the head): with --zoom, a
    /// close-up of one part.
    #[arg(long, value_parser = parse_vector, allow_hyphen_values = true)]
    pub focus: Option<Vec3>,
    /// The camera's position X,Y,Z (world space), in place of the framing that --view and
    /// --zoom make: with --target and --fov, an exact camera (another renderer's, to compare).
    #[arg(long, value_parser = parse_vector, allow_hyphen_values = true)]
    pub eye: Option<Vec3>,
    /// Where the --eye camera looks, X,Y,Z (default: the subject's centre).
    #[arg(long, value_parser = parse_vector, allow_hyphen_values = true, requires = "eye")]
    pub target: Option<Vec3>,
    /// Vertical field of view, degrees.
    #[arg(long, default_value_t = 40.0)]
    pub fov: f32,
    /// Ambient light from every direction, R,G,B linear (default: a hemisphere, bluish from
    /// above and brown from below).
    #[arg(long, value_parser = parse_color)]
    pub ambient: Option<Vec3>,
    /// Animation clip of the asset, by name or index.
    #[arg(long)]
    pub clip: Option<String>,
    /// Time in the clip, seconds.
    #[arg(long, default_value_t = 0.0)]
    pub time: f32,
    /// Render frames A..B (B exclusive) of the clip into the --out folder.
    #[arg(long, value_parser = parse_frames)]
    pub frames: Option<FrameRange>,
    /// With --frames: draw only shard I of N (0-based): frames A+I, A+I+N, A+I+2N, ... of
    /// A..B. N runs given I = 0..N-1 (machines, jobs of an array) write together the frames
    /// one run writes, byte for byte; with dynamics each shard simulates the whole range up
    /// to its frames (drawing only its own), so no frame depends on the split.
    #[arg(long, value_parser = parse_shard, requires = "frames")]
    pub shard: Option<Shard>,
    /// With --frames: draw every frame again. Without it, a frame already in the folder,
    /// whole and drawn with the same settings (recorded in the PNG), is kept: a run that
    /// stopped part-way resumes where it stopped.
    #[arg(long, requires = "frames")]
    pub rerender: bool,
    /// Frames per second for --frames.
    #[arg(long, default_value_t = 30.0)]
    pub fps: f32,
    /// With --frames: also write the frames as an animated GIF, anim.gif in the --out folder.
    #[arg(long)]
    pub gif: bool,
    /// Grow fur: a built-in bake preset, a FurParams TOML, or a fur preset TOML. Without it, an
    /// asset that carries fur (PELAGE_fur, see `pelage groom`) grows its own; with it, this
    /// preset replaces the carried one and the carried groom still applies.
    #[arg(long)]
    pub fur: Option<String>,
    /// Draw without fur even when --fur is given.
    #[arg(long)]
    pub no_fur: bool,
    /// Number of shells (1..=64), overriding the preset.
    #[arg(long)]
    pub shells: Option<u32>,
    /// Draw no fins.
    #[arg(long)]
    pub no_fins: bool,
    /// Draw no shells (fins only, for inspection).
    #[arg(long)]
    pub no_shells: bool,
    /// Fur length as a fraction of the subject's bounding-box diagonal, overriding the preset.
    #[arg(long)]
    pub fur_length: Option<f32>,
    /// No shadow map (on by default: everything casts and receives, the fur included).
    #[arg(long, overrides_with = "shadows")]
    pub no_shadows: bool,
    /// Shadow maps on (the default; undoes an earlier --no-shadows).
    #[arg(long, overrides_with = "no_shadows")]
    pub shadows: bool,
    /// Colour of the light, R,G,B linear (default 1,1,1; above 1 is brighter).
    #[arg(long, value_parser = parse_color)]
    pub light_color: Option<Vec3>,
    /// Colour of the fog, R,G,B linear (default: the background colour).
    #[arg(long, value_parser = parse_color)]
    pub fog_color: Option<Vec3>,
    /// No cobblestone ground under the subject.
    #[arg(long)]
    pub no_ground: bool,
    /// Fog density per bounding-box diagonal of distance (0 = none; 0.3 is light haze).
    #[arg(long, default_value_t = 0.0)]
    pub fog: f32,
    /// How the fur casts shadows on itself, the skin and the ground.
    #[arg(long, value_enum, default_value = "deep")]
    pub fur_shadows: FurShadowArg,
    /// Light the fur the 2002 way (Kajiya-Kay, root darkening), overriding the preset.
    #[arg(long)]
    pub kajiya_kay: bool,
    /// The converged reference: 64 shells (unless --shells says otherwise), drawn at twice the
    /// width and height and averaged down (16 samples a pixel with the 4x MSAA), deep shadows,
    /// no level of detail.
    #[arg(long)]
    pub reference: bool,
    /// Simulate the fur's motion (inertia, gravity, wind), whatever the preset's
    /// `[dynamics] enabled` says.
    #[arg(long, overrides_with = "no_dynamics")]
    pub dynamics: bool,
    /// Fur frozen to the skin, whatever the preset says.
    #[arg(long, overrides_with = "dynamics")]
    pub no_dynamics: bool,
    /// Wind velocity X,Y,Z in m/s, world space (its length is the strength; each component
    /// -50..=50); turns the dynamics on unless --no-dynamics.
    #[arg(long, value_parser = parse_vector, allow_hyphen_values = true)]
    pub wind: Option<Vec3>,
    #[command(flatten)]
    pub strands: StrandArgs,
    /// Also write what the frame drew as glTF 2.0 (a .glb): the posed meshes in world space,
    /// the camera, the light (KHR_lights_punctual) and the strands as lines. A lone frame only.
    #[arg(long)]
    pub export_scene: Option<PathBuf>,
    /// Also write what a path tracer needs to draw the same frame into this folder (made if
    /// missing): every hair of the groom as a curve at its posed place (as many as the bake's
    /// density grows over the model's texture area), with its colour and width; the skin with
    /// its base-colour map; the ground with its texture; the key light and the ambient in
    /// physical units; the camera. `scripts/cycles-reference DIR OUT.png` renders it in
    /// Blender's Cycles. A lone frame only.
    #[arg(long)]
    pub export_reference: Option<PathBuf>,
    /// The most hairs `--export-reference` and `--export-hair` write (at most 1,000,000 a
    /// furry part): past it the hairs are thinned and widened so that they cover as much.
    #[arg(long, default_value_t = 1_000_000)]
    pub reference_hairs: u32,
    /// Also write every hair of the groom (as many as the bake's density grows, up to
    /// --reference-hairs) as curves at the frame's pose (`--clip` at `--time`; without
    /// `--clip`, the rest pose), for other tools: USD (.usda text, .usdc binary) linear BasisCurves with
    /// widths, root UVs (`groom_root_uv`), colours (`displayColor`, `groom_color`) and group
    /// ids, after Unreal's groom schema; Y up, metres. A lone frame only.
    #[arg(long)]
    pub export_hair: Option<PathBuf>,
    /// Draw these curves as the strands, as they are (an artist's full groom: USD, as
    /// `pelage groom --guides` reads it): each bound to the skin at rest by its root and
    /// skinned with it, in place of grown strands (the shells and fins still draw the coat from
    /// the groom's maps; `--fur-mode strands` draws the curves alone). A model (.glb) only.
    #[arg(long)]
    pub hair_curves: Option<PathBuf>,
}

/// How the fur is drawn, for `render` and `demo`.
#[derive(Debug, Clone, Copy, Args)]
pub struct StrandArgs {
    /// How the fur is drawn: shells and fins, strands, or strands close up and shells far
    /// away. Strands grow `--strands` (or the preset's `strands`, or 100,000) hairs.
    #[arg(long, value_enum, default_value = "hybrid")]
    pub fur_mode: FurModeArg,
    /// Number of strands, overriding the preset (0 = none).
    #[arg(long)]
    pub strands: Option<u32>,
    /// Level of detail: `on` draws as many shells as the fur's length on screen needs (the
    /// preset's `shell_lod`), `off` every shell at every size.
    #[arg(long, value_enum, default_value = "on")]
    pub lod: crate::cli::Lod,
}

impl StrandArgs {
    /// Sets `look`'s strands and level of detail as these say ([`apply_fur_mode`]).
    pub fn apply(&self, look: &mut pelage_core::fur_look::FurLook) {
        apply_fur_mode(look, self.fur_mode, self.strands);
        self.lod.apply(look);
    }
}

/// The street under the subject: a cobblestone square and its material.
struct Ground {
    mesh: GpuMesh,
    material: pelage_render::GpuMaterial,
}

fn make_ground(ctx: &GpuContext, renderer: &Renderer, size: f32) -> Ground {
    let material = renderer.cobblestone_material(ctx, 256, 8, 7);
    let mesh = GpuMesh::new(
        &ctx.device,
        &pelage_core::procedural::ground(size, 16, size / (size / 6.0).max(1e-6)),
    );
    Ground { mesh, material }
}

/// What is being drawn. Built once per run, so the size difference of the variants is moot.
#[allow(clippy::large_enum_variant)]
enum Subject {
    Shape {
        mesh: pelage_core::mesh::Mesh,
        gpu: GpuMesh,
        material: pelage_render::GpuMaterial,
        fur: Option<GpuFur>,
        sim: Option<GpuFurSim>,
    },
    Model {
        model: Box<Model>,
        gpu: GpuModel,
        clip: Option<usize>,
        /// How the clip loops, if it does (times before its start come from its end when
        /// pre-rolling).
        cycle: Option<pelage_core::model::ClipCycle>,
    },
}

impl Subject {
    /// Poses the subject at scene time `t` (a loop's time wrapped when `wrap`).
    fn pose_at(&mut self, ctx: &GpuContext, t: f32, wrap: bool) {
        if let Subject::Model {
            model,
            gpu,
            clip,
            cycle,
        } = self
        {
            let pose = match (*clip, cycle.as_ref()) {
                (Some(c), Some(cycle)) if wrap && t < 0.0 => model.pose_looped(c, cycle, t),
                _ => model.pose(*clip, t),
            };
            gpu.update(ctx, model, &pose);
        }
    }

    /// Advances the fur's simulation (if any) to scene time `t`, after [`Subject::pose_at`].
    fn advance(&mut self, ctx: &GpuContext, t: f32) {
        match self {
            Subject::Shape {
                fur: Some(fur),
                sim: Some(sim),
                ..
            } => {
                sim.advance(&ctx.queue, fur, f64::from(t), Mat4::IDENTITY);
            }
            Subject::Model { gpu, .. } => gpu.advance_dynamics(ctx, f64::from(t)),
            _ => {}
        }
    }

    /// Whether the fur moves.
    fn simulated(&self) -> bool {
        match self {
            Subject::Shape { sim, .. } => sim.as_ref().is_some_and(|s| s.running()),
            Subject::Model { gpu, .. } => {
                (gpu.parts.iter()).any(|p| p.sim.as_ref().is_some_and(|s| s.running()))
            }
        }
    }

    /// A frame at `t` that is not drawn (a pre-roll frame, `wrap` taking times before a loop's
    /// start from its end; or a sequence's frame that another shard draws or that is already
    /// written): posed, advanced and simulated, so the fur's state goes on as if it were.
    fn step_undrawn(
        &mut self,
        ctx: &GpuContext,
        renderer: &mut Renderer,
        t: f32,
        wrap: bool,
    ) -> anyhow::Result<()> {
        self.pose_at(ctx, t, wrap);
        self.advance(ctx, t);
        self.simulate(ctx, renderer)
    }

    /// Simulates (skinning and dynamics) without drawing: a pre-roll frame.
    fn simulate(&self, ctx: &GpuContext, renderer: &mut Renderer) -> anyhow::Result<()> {
        match self {
            Subject::Shape { sim, .. } => {
                let sims: Vec<&GpuFurSim> = sim.iter().collect();
                renderer.simulate(ctx, &[], &sims)?;
            }
            Subject::Model { gpu, .. } => gpu.simulate(ctx, renderer)?,
        }
        Ok(())
    }
}

/// Renders a built-in shape into an RGBA8 image (shared with tests).
pub fn render_shape(
    ctx: &GpuContext,
    shape: Shape,
    size: Size,
    light: Option<Vec3>,
    view: Vec3,
) -> anyhow::Result<Vec<u8>> {
    let args = RenderArgs {
        asset: None,
        mesh: MeshArg::Sphere,
        out: PathBuf::new(),
        size,
        light,
        view,
        zoom: 1.0,
        focus: None,
        eye: None,
        target: None,
        fov: 40.0,
        ambient: None,
        clip: None,
        time: 0.0,
        frames: None,
        shard: None,
        rerender: false,
        fps: 30.0,
        gif: false,
        fur: None,
        no_fur: true,
        shells: None,
        no_fins: false,
        no_shells: false,
        fur_length: None,
        no_shadows: true,
        shadows: false,
        light_color: None,
        fog_color: None,
        no_ground: true,
        fog: 0.0,
        fur_shadows: FurShadowArg::Deep,
        kajiya_kay: false,
        reference: false,
        dynamics: false,
        no_dynamics: true,
        wind: None,
        strands: StrandArgs {
            fur_mode: FurModeArg::Shells,
            strands: None,
            lod: crate::cli::Lod::On,
        },
        export_scene: None,
        export_reference: None,
        reference_hairs: 1_000_000,
        export_hair: None,
        hair_curves: None,
    };
    let mut renderer = Renderer::new(ctx, RendererSettings::default());
    let subject = shape_subject(ctx, &renderer, shape);
    let target = OffscreenTarget::new(ctx, size.width, size.height)?;
    render_frame(ctx, &mut renderer, &subject, None, &args, &target, 0.0).map(|(img, _)| img)
}

fn shape_subject(ctx: &GpuContext, renderer: &Renderer, shape: Shape) -> Subject {
    let mesh = shape.build();
    let gpu = GpuMesh::new(&ctx.device, &mesh);
    let material = renderer.material(
        ctx,
        &MaterialDesc {
            base_color: Vec4::new(0.75, 0.42, 0.22, 1.0),
            specular: Vec3::splat(0.35),
            shininess: 48.0,
            ..Default::default()
        },
        None,
    );
    Subject::Shape {
        mesh,
        gpu,
        material,
        fur: None,
        sim: None,
    }
}

fn subject_bounds(subject: &Subject, time: f32) -> Aabb {
    match subject {
        Subject::Shape { gpu, .. } => gpu.bounds,
        Subject::Model { model, clip, .. } => posed_bounds(model, &model.pose(*clip, time)),
    }
}

/// The camera a frame of a subject with `bounds` is drawn with (and exported with).
fn frame_camera(bounds: &Aabb, args: &RenderArgs) -> Camera {
    let fov = args.fov.to_radians();
    if let Some(eye) = args.eye {
        // An exact camera: near and far planes hold the subject's bounding sphere.
        let target = args.target.unwrap_or(bounds.center());
        let radius = (bounds.diagonal() * 0.5).max(1e-3);
        let distance = eye.distance(bounds.center());
        // Straight up or down, +Y cannot be the camera's up.
        let straight = (target - eye).normalize_or_zero().y.abs() > 0.9999;
        return Camera {
            eye,
            target,
            up: if straight { Vec3::Z } else { Vec3::Y },
            fov_y: fov,
            near: (distance - radius * 1.5).max(distance.max(radius) * 0.005),
            far: distance + radius * 1.5,
        };
    }
    let mut camera = Camera::framing(bounds, args.view, fov).zoomed(args.zoom);
    if let Some(f) = args.focus {
        let shift = bounds.min + (bounds.max - bounds.min) * f - bounds.center();
        camera.eye += shift;
        camera.target += shift;
    }
    camera
}

/// The light a frame is drawn with (and exported with).
fn frame_light(args: &RenderArgs) -> DirectionalLight {
    let default = DirectionalLight::default();
    DirectionalLight {
        direction: args.light.unwrap_or(default.direction),
        color: args.light_color.unwrap_or(default.color),
    }
}

/// The frame's scene before its objects (camera, light, ambient, fog, shadows) for a subject
/// with `bounds`, and the stage that placed them (and places the ground).
fn frame_stage<'a>(bounds: Aabb, args: &RenderArgs) -> (FrameScene<'a>, Stage) {
    let mut scene = FrameScene::new(frame_camera(&bounds, args));
    let stage = Stage::around(bounds)
        .shadows(!args.no_shadows)
        .fog(args.fog_color.unwrap_or(scene.clear), args.fog)
        .light(frame_light(args));
    stage.apply(&mut scene);
    if let Some(a) = args.ambient {
        (scene.sky, scene.ground) = (a, a);
    }
    (scene, stage)
}

/// The model's drawn parts posed at `time` in world space, in `gpu.parts` order: each its
/// node's name (else "node N") and its primitive's posed vertices. Each node is posed once.
fn posed_parts(
    model: &Model,
    gpu: &GpuModel,
    clip: Option<usize>,
    time: f32,
) -> Vec<(String, pelage_core::skinning::SkinnedVertices)> {
    let matrices = model.evaluate(&model.pose(clip, time));
    let mut posed: Vec<Option<Vec<pelage_core::skinning::SkinnedVertices>>> =
        vec![None; model.hierarchy.nodes().len()];
    (gpu.parts.iter())
        .map(|part| {
            let node =
                posed[part.node].get_or_insert_with(|| model.pose_node(part.node, &matrices));
            let name = (model.hierarchy.nodes()[part.node].name.clone())
                .unwrap_or_else(|| format!("node {}", part.node));
            // A part is one primitive of its node: each is taken once.
            (name, std::mem::take(&mut node[part.primitive]))
        })
        .collect()
}

/// Draws `subject` at `time` and reads the image back; also returns the frame's stats.
fn render_frame(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    subject: &Subject,
    ground: Option<&Ground>,
    args: &RenderArgs,
    target: &OffscreenTarget,
    time: f32,
) -> anyhow::Result<(Vec<u8>, pelage_render::FrameStats)> {
    let bounds = subject_bounds(subject, time);
    let (mut scene, stage) = frame_stage(bounds, args);
    if let Some(g) = ground {
        // The ground sits under the subject's lowest point at this time.
        let mut o = SceneObject::new(&g.mesh, stage.ground_transform());
        o.material = Some(&g.material);
        scene.objects.push(o);
    }
    scene.time = time;
    scene.fur.fins = !args.no_fins;
    scene.fur.shells = !args.no_shells;
    scene.fur.deep_shadows = args.fur_shadows == FurShadowArg::Deep;
    match subject {
        Subject::Shape {
            gpu,
            material,
            fur,
            sim,
            ..
        } => {
            scene.objects.push(SceneObject {
                mesh: gpu,
                material: Some(material),
                transform: Mat4::IDENTITY,
                fur: fur.as_ref(),
                bounds: None,
            });
            scene.fur_sims.extend(sim.iter().filter(|s| s.running()));
        }
        Subject::Model { gpu, .. } => gpu.add_to_with_bounds(&mut scene, true, Some(bounds)),
    }
    let stats = renderer.render(ctx, &scene, target.into())?;
    Ok((target.read_rgba8(ctx)?, stats))
}

/// Loads the asset (or builds the shape) and grows fur on it as the arguments say.
/// Also returns the seconds to simulate before the first frame (the preset's pre-roll) and,
/// when it has fur, what the fur was grown from.
fn build_subject(
    ctx: &GpuContext,
    renderer: &Renderer,
    args: &RenderArgs,
) -> anyhow::Result<(Subject, f32, Option<Grown>)> {
    // The fur an asset carries (PELAGE_fur): its preset unless --fur says another, its groom
    // whatever the preset.
    let carried = match &args.asset {
        Some(path) if !args.no_fur => pelage_asset::fur_extension::read_carried(path)?,
        _ => None,
    };
    let mut subject = match &args.asset {
        None => shape_subject(ctx, renderer, args.mesh.into()),
        Some(path) => {
            let model = pelage_asset::gltf::import(path, &ImportOptions::for_fur())?;
            let clip = match &args.clip {
                Some(key) => Some(
                    model
                        .find_clip(key)
                        .with_context(|| path.display().to_string())?,
                ),
                None => None,
            };
            let carries =
                (carried.as_ref()).is_some_and(|c| c.preset.is_some() || !c.groom.is_empty());
            let furry = (args.fur.is_some() || carries) && !args.no_fur;
            let gpu = GpuModel::new(ctx, renderer, &model, furry);
            if gpu.parts.is_empty() {
                bail!("{}: the default scene draws no triangles", path.display());
            }
            let cycle = clip.and_then(|c| model.clip_cycle(c));
            Subject::Model {
                model: Box::new(model),
                gpu,
                clip,
                cycle,
            }
        }
    };
    let (groom, carried_preset) = match carried {
        Some(c) => (Some(c.groom).filter(|g| !g.is_empty()), c.preset),
        None => (None, None),
    };
    let mut preset = match (args.fur.as_deref().filter(|_| !args.no_fur), carried_preset) {
        (Some(spec), _) => fur_preset::load(spec)?,
        (None, Some(p)) => p,
        (None, None) if groom.is_some() => {
            eprintln!(
                "note: {} carries a groom but no fur preset; drawing the default fur under it \
                 (--fur chooses one)",
                args.asset
                    .as_deref()
                    .unwrap_or(std::path::Path::new(""))
                    .display()
            );
            fur_preset::FurPreset {
                source: "the default fur".into(),
                params: pelage_core::fur::FurParams::default(),
                look: pelage_core::fur_look::FurLook::default(),
                dynamics: pelage_core::dynamics::FurDynamics::default(),
            }
        }
        (None, None) => return Ok((subject, 0.0, None)),
    };
    if args.reference {
        preset.look.shells = pelage_core::fur_look::FurLook::MAX_SHELLS;
    }
    if let Some(n) = args.shells {
        preset.look.shells = n;
    }
    if args.kajiya_kay {
        preset.look.kajiya_kay = true;
    }
    if let Some(l) = args.fur_length {
        preset.look.length = l;
    }
    args.strands.apply(&mut preset.look);
    if args.reference {
        // The reference draws every shell at every size.
        preset.look.shell_lod = 0.0;
    }
    preset.look.validate().context("fur options")?;
    let mut dynamics = preset.dynamics.clone();
    if let Some(w) = args.wind {
        dynamics.wind = w.to_array();
        dynamics.enabled = true;
    }
    if args.dynamics {
        dynamics.enabled = true;
    }
    if args.no_dynamics {
        dynamics.enabled = false;
    }
    dynamics.validate().context("fur options")?;
    let bake = cli::bake(&preset)?;
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, &bake);
    let diagonal = subject_bounds(&subject, args.time).diagonal();
    let length = preset.look.length * diagonal;
    // The subject is `body_size` metres across, as its fur is `length` of its size.
    let units_per_metre = diagonal / dynamics.body_size;
    match &mut subject {
        Subject::Shape {
            mesh,
            gpu,
            material,
            fur,
            sim,
        } => {
            let tip = Vec3::from(bake.params.tip_color);
            let root = Vec3::from(bake.params.root_color);
            *material = renderer.material(
                ctx,
                &MaterialDesc {
                    base_color: root.extend(1.0),
                    specular: Vec3::splat(0.05),
                    shininess: 16.0,
                    ..Default::default()
                },
                None,
            );
            *fur = Some(GpuFur::new(
                &ctx.device,
                &ctx.queue,
                &renderer.layouts,
                &textures,
                &preset.look,
                length,
                mesh,
                gpu,
                None,
                tip.extend(1.0),
            ));
            if let (Some(f), n) = (fur.as_mut(), preset.look.strands)
                && n > 0
            {
                let options = pelage_core::fur::strands::GrowOptions {
                    groom: None,
                    clump_cell: pelage_core::fur::strands::clump_cell(&bake.params, length),
                };
                let s = pelage_core::fur::strands::grow_groomed(
                    mesh,
                    &bake.params,
                    n,
                    preset.look.strand_segments,
                    bake.params.seed,
                    &options,
                )?;
                f.set_strands(&ctx.device, &renderer.layouts, mesh, Some(&s));
            }
            if let Some(f) = fur.as_ref().filter(|_| dynamics.enabled) {
                let pass = &renderer.dynamics_pass().layout;
                *sim = Some(GpuFurSim::new(
                    &ctx.device,
                    pass,
                    f,
                    &dynamics,
                    units_per_metre,
                )?);
            }
        }
        Subject::Model {
            model, gpu, clip, ..
        } => {
            let coat = Coat {
                textures: &textures,
                params: &bake.params,
                look: &preset.look,
                dynamics: &dynamics,
                groom: groom.as_ref(),
            };
            let rest = posed_bounds(model, &model.pose(*clip, args.time));
            gpu.dress(ctx, renderer, model, &coat, &rest)?;
            if let Some(path) = &args.hair_curves {
                curves_as_strands(
                    ctx,
                    renderer,
                    model,
                    gpu,
                    path,
                    &bake.params,
                    &preset.look,
                    groom.as_ref(),
                )?;
            }
        }
    }
    let grown = Grown {
        params: bake.params.clone(),
        groom,
    };
    Ok((subject, dynamics.preroll, Some(grown)))
}

/// Each furry part of `gpu` (its index) at rest in the world, normals welded as the fur's are:
/// vertex for vertex what the strand expansion roots on at the rest pose.
fn rest_fur_parts(model: &Model, gpu: &GpuModel) -> Vec<(usize, pelage_core::mesh::Mesh)> {
    let m = model.evaluate(&model.pose(None, 0.0));
    (gpu.parts.iter().enumerate())
        .filter(|(_, part)| part.fur.is_some())
        .map(|(i, part)| {
            let mesh =
                pelage_core::groom_pick::posed_fur_primitive(model, part.node, part.primitive, &m);
            (i, mesh)
        })
        .collect()
}

/// `--hair-curves`: the curves of `path` as the strands of the model's furry parts, in place of
/// the grown ones; their radius is pelage's hair profile (the bake's thickness and taper).
#[allow(clippy::too_many_arguments)]
fn curves_as_strands(
    ctx: &GpuContext,
    renderer: &Renderer,
    model: &Model,
    gpu: &mut GpuModel,
    path: &Path,
    params: &pelage_core::fur::FurParams,
    look: &pelage_core::fur_look::FurLook,
    groom: Option<&pelage_core::groom::Groom>,
) -> anyhow::Result<()> {
    use pelage_core::guides::{StrandSurface, strands_from_guides};
    let guides = crate::commands::groom::read_guides(path)?;
    let parts = rest_fur_parts(model, gpu);
    let Some(&(first, _)) = parts.first() else {
        bail!("--hair-curves: the model has no fur to draw the curves as");
    };
    let primitive = |i: usize| {
        let part = &gpu.parts[i];
        &model.meshes[part.mesh_index].primitives[part.primitive].mesh
    };
    let segments = look.strand_segments.clamp(1, 32);
    // pelage's own hairs' radius along their length, as the bake grows them.
    let sample = pelage_core::fur::strands::grow_groomed(
        primitive(first),
        params,
        64,
        segments,
        params.seed,
        &pelage_core::fur::strands::GrowOptions::default(),
    )?;
    let points = segments + 1;
    let profile: Vec<f32> = (0..points as usize)
        .map(|k| {
            let sum: f32 = (0..sample.roots.len() as u32)
                .map(|s| sample.shape(s)[k][3])
                .sum();
            sum / sample.roots.len().max(1) as f32
        })
        .collect();
    let comb = Vec3::from(look.comb).normalize_or_zero() * look.comb_strength;
    let surfaces: Vec<StrandSurface<'_>> = (parts.iter())
        .map(|(i, world)| StrandSurface {
            world,
            lay: StrandSurface::lay_of(groom, primitive(*i)),
            comb,
            groom: look.groom,
            length: gpu.parts[*i].fur.as_ref().map_or(0.0, |f| f.length),
        })
        .collect();
    let limit = pelage_core::guides::GuideOptions::default().max_root_distance
        * pelage_core::groom_pick::rest_diagonal(model);
    let (strands, dropped) =
        strands_from_guides(&surfaces, &guides, points, &profile, limit, params.seed)
            .with_context(|| format!("{}: {} curves", path.display(), guides.len()))?;
    drop(surfaces);
    let mut drawn = 0;
    for ((i, _), s) in parts.iter().zip(&strands) {
        let part = &mut gpu.parts[*i];
        let mesh = &model.meshes[part.mesh_index].primitives[part.primitive].mesh;
        if let (Some(f), Some(s)) = (part.fur.as_mut(), s) {
            f.set_strands(&ctx.device, &renderer.layouts, mesh, Some(s));
            drawn += s.len();
        }
    }
    eprintln!(
        "{}: {drawn} curves drawn as strands{}",
        path.display(),
        if dropped > 0 {
            format!(
                " ({dropped} dropped: rooted farther than 2% of the model's size from the fur, \
                 or of no length)"
            )
        } else {
            String::new()
        }
    );
    Ok(())
}

/// What the fur was grown from, for `--export-reference` (which grows every hair again).
struct Grown {
    params: pelage_core::fur::FurParams,
    groom: Option<pelage_core::groom::Groom>,
}

/// How the frame's fur cast its shadows, in words.
pub fn fur_shadow_text(
    renderer: &Renderer,
    args: &RenderArgs,
    stats: &pelage_render::FrameStats,
) -> String {
    if args.no_shadows || stats.shells == 0 {
        return "no fur shadows".into();
    }
    if stats.deep_fur_shadows {
        return "deep opacity fur shadows".into();
    }
    match (args.fur_shadows, renderer.deep_shadows()) {
        (FurShadowArg::Deep, Err(why)) => {
            format!("hashed fur shadows (no deep opacity map: {why})")
        }
        _ => "hashed fur shadows".into(),
    }
}

/// What the frame at `time` drew, for `--export-scene`: the subject's posed meshes in world
/// space, the camera and light it was drawn with, and the strands as the last frame drew them
/// (read back from the GPU).
fn export_scene(
    ctx: &GpuContext,
    subject: &Subject,
    args: &RenderArgs,
    time: f32,
    aspect: f32,
) -> anyhow::Result<pelage_asset::scene_export::SceneExport> {
    use pelage_asset::scene_export::{SceneCamera, SceneExport, SceneStrands};
    let camera = frame_camera(&subject_bounds(subject, time), args);
    let mut meshes = Vec::new();
    let mut furs: Vec<&GpuFur> = Vec::new();
    match subject {
        Subject::Shape { mesh, fur, .. } => {
            meshes.push(("subject".to_owned(), mesh.clone()));
            furs.extend(fur.iter());
        }
        Subject::Model {
            model, gpu, clip, ..
        } => {
            for (part, (name, posed)) in gpu.parts.iter().zip(posed_parts(model, gpu, *clip, time))
            {
                let p = &model.meshes[part.mesh_index].primitives[part.primitive];
                let mesh = pelage_core::mesh::Mesh {
                    positions: posed.positions,
                    normals: posed.normals,
                    colors: p.mesh.colors.clone(),
                    indices: p.mesh.indices.clone(),
                    ..Default::default()
                };
                meshes.push((name, mesh));
                furs.extend(part.fur.iter());
            }
        }
    }
    let mut strands = Vec::new();
    for (i, fur) in furs.iter().enumerate() {
        let Some(s) = &fur.strands else { continue };
        let colour = glam::Vec3::from(fur.look.tint) * fur.base_color().truncate();
        let tip = colour * glam::Vec3::from(fur.look.tip_color);
        let (mut positions, mut colors) = (Vec::new(), Vec::new());
        let (mut root_w, mut tip_w, mut n) = (0.0f64, 0.0f64, 0usize);
        for strand in s.read_points(ctx)?.into_iter().flatten() {
            let last = strand.len().saturating_sub(1).max(1) as f32;
            for (k, (p, _)) in strand.iter().enumerate() {
                positions.push(*p);
                colors.push(colour.lerp(tip, k as f32 / last).extend(1.0).to_array());
            }
            root_w += f64::from(strand[0].1);
            tip_w += f64::from(strand[strand.len() - 1].1);
            n += 1;
        }
        let n = n.max(1) as f64;
        strands.push(SceneStrands {
            name: format!("strands {i}"),
            positions,
            points: s.points as usize,
            colors,
            root_width: (root_w / n) as f32,
            tip_width: (tip_w / n) as f32,
        });
    }
    let light = frame_light(args);
    Ok(SceneExport {
        meshes,
        camera: SceneCamera {
            eye: camera.eye,
            target: camera.target,
            up: camera.up,
            yfov: camera.fov_y,
            aspect,
            znear: camera.near,
            zfar: camera.far,
        },
        light: (light.direction.normalize_or(Vec3::Y), light.color),
        strands,
    })
}

/// Whether the fur moved, in words (for the line `render` prints).
fn dynamics_text(simulated: bool, preroll: f32) -> String {
    if simulated {
        format!(", fur dynamics ({preroll} s pre-roll)")
    } else {
        String::new()
    }
}

pub fn run(args: RenderArgs) -> anyhow::Result<()> {
    if !(args.zoom.is_finite() && (0.01..=100.0).contains(&args.zoom)) {
        bail!("--zoom {} is out of range 0.01..=100", args.zoom);
    }
    if let Some(f) = args.focus
        && !f.is_finite()
    {
        bail!("--focus {f}: not a finite point");
    }
    if !(args.fov.is_finite() && (1.0..=170.0).contains(&args.fov)) {
        bail!("--fov {} is out of range 1..=170 degrees", args.fov);
    }
    if let Some(eye) = args.eye {
        if eye.abs().max_element() > 1e7 {
            bail!("--eye {eye}: too far out (each coordinate within 1e7)");
        }
        if let Some(t) = args.target
            && (t.distance(eye) < 1e-6 || t.abs().max_element() > 1e7)
        {
            bail!("--target {t}: not a point away from --eye {eye}");
        }
        if args.zoom != 1.0 || args.focus.is_some() {
            bail!("--eye places the camera: --zoom and --focus do not apply");
        }
    }
    if !(args.fps.is_finite() && (0.1..=1000.0).contains(&args.fps)) {
        bail!("--fps {} is out of range 0.1..=1000", args.fps);
    }
    if !(args.fog.is_finite() && (0.0..=100.0).contains(&args.fog)) {
        bail!("--fog {} is out of range 0..=100", args.fog);
    }
    if !args.time.is_finite() {
        bail!("--time {} is not a number of seconds", args.time);
    }
    if args.export_scene.is_some() && args.frames.is_some() {
        bail!("--export-scene writes one frame: give --time, not --frames");
    }
    if args.export_reference.is_some() && args.frames.is_some() {
        bail!("--export-reference writes one frame: give --time, not --frames");
    }
    if args.hair_curves.is_some() && (args.asset.is_none() || args.no_fur) {
        bail!("--hair-curves draws curves on a model's fur: give a .glb (and not --no-fur)");
    }
    if args.export_hair.is_some() && args.frames.is_some() {
        bail!("--export-hair writes one frame's hair: give --time, not --frames");
    }
    if (args.export_reference.is_some() || args.export_hair.is_some()) && args.reference_hairs == 0
    {
        bail!("--reference-hairs 0: the export needs at least one hair");
    }
    if let Some(p) = &args.export_hair {
        let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !matches!(ext, "usda" | "usdc") {
            bail!(
                "--export-hair {}: write .usda (text) or .usdc (binary) USD; Alembic (.abc) \
                 is not written",
                p.display()
            );
        }
    }
    if args.gif && args.frames.is_none() {
        bail!("--gif needs --frames (a GIF of one frame is a PNG)");
    }
    if args.gif && args.shard.is_some() {
        bail!(
            "--gif with --shard: a shard holds only some of the frames; when every shard is \
             done, run the same command without --shard and with --gif (it draws no frame \
             again, only reads them back)"
        );
    }
    if let Some(w) = args.wind {
        // Checked before any GPU work: the same range the preset's [dynamics] wind has.
        let d = pelage_core::dynamics::FurDynamics {
            wind: w.to_array(),
            ..Default::default()
        };
        d.validate().context("--wind")?;
    }
    let ctx = GpuContext::headless()?;
    log::info!("rendering on {}", ctx.choice);
    let mut renderer = Renderer::new(&ctx, RendererSettings::default());
    let (mut subject, preroll, grown) = build_subject(&ctx, &renderer, &args)?;
    let (w, h) = (args.size.width, args.size.height);
    // The reference draws at twice the size and averages 2x2 pixels down.
    let ss = if args.reference { 2 } else { 1 };
    let target = OffscreenTarget::new(&ctx, w * ss, h * ss)?;
    let ground = (!args.no_ground).then(|| {
        make_ground(
            &ctx,
            &renderer,
            subject_bounds(&subject, args.time).diagonal() * 4.0,
        )
    });
    // Moving fur starts settled and in motion: the simulation runs `preroll` seconds before
    // the first frame (a loop's end stands in for the time before its start).
    let first = args.time + args.frames.map_or(0, |r| r.start) as f32 / args.fps;
    let simulated = subject.simulated();
    if simulated {
        for t in pelage_core::dynamics::preroll_times(first, preroll, args.fps) {
            subject.step_undrawn(&ctx, &mut renderer, t, true)?;
        }
    }
    // Poses the subject at `t`, draws it and writes the PNG to `path`.
    let frame_to = |subject: &mut Subject,
                    renderer: &mut Renderer,
                    t: f32,
                    path: &std::path::Path,
                    text: &[(&str, &str)]|
     -> anyhow::Result<_> {
        subject.pose_at(&ctx, t, false);
        subject.advance(&ctx, t);
        let (mut rgba, stats) =
            render_frame(&ctx, renderer, subject, ground.as_ref(), &args, &target, t)?;
        if ss > 1 {
            rgba = pelage_asset::output::downsample_2x_srgb(&rgba, w * ss, h * ss);
        }
        if text.is_empty() {
            pelage_asset::output::write_png_rgba8(path, w, h, &rgba)
        } else {
            pelage_asset::output::encode_png_rgba8_with_text(path, w, h, &rgba, text)
                .and_then(|bytes| pelage_asset::output::write_atomic(path, &bytes))
        }
        .with_context(|| format!("writing {}", path.display()))?;
        Ok((stats, rgba))
    };
    match args.frames {
        None => {
            let (stats, _) = frame_to(&mut subject, &mut renderer, args.time, &args.out, &[])?;
            println!(
                "wrote {} ({w}x{h}{}, {} triangles, {} shells, {} fins, {} strands, {}{}; {})",
                args.out.display(),
                if ss > 1 {
                    ", reference: 2x2 supersampled"
                } else {
                    ""
                },
                stats.triangles,
                stats.shells,
                stats.fins,
                stats.strands,
                fur_shadow_text(&renderer, &args, &stats),
                dynamics_text(simulated, preroll),
                ctx.choice
            );
            if let Some(path) = &args.export_scene {
                let scene = export_scene(&ctx, &subject, &args, args.time, w as f32 / h as f32)?;
                pelage_asset::scene_export::write_glb(path, &scene)
                    .with_context(|| format!("writing {}", path.display()))?;
                println!(
                    "wrote {} ({} meshes, {} strands as lines, camera, light)",
                    path.display(),
                    scene.meshes.len(),
                    (scene.strands.iter())
                        .map(|s| s.positions.len() / s.points.max(1))
                        .sum::<usize>()
                );
            }
            if args.export_reference.is_some() || args.export_hair.is_some() {
                let Some(grown) = &grown else {
                    let option = if args.export_reference.is_some() {
                        "--export-reference"
                    } else {
                        "--export-hair"
                    };
                    bail!("{option} needs fur: give --fur");
                };
                let scene = reference::export(
                    &ctx,
                    &mut renderer,
                    &mut subject,
                    ground.as_ref(),
                    &args,
                    grown,
                    &target,
                )?;
                if let Some(path) = &args.export_hair {
                    let set = reference::hair_curves(&scene.hair);
                    pelage_curves::write_usd(path, &set, &pelage_curves::WriteOptions::default())
                        .with_context(|| format!("writing the hair {}", path.display()))?;
                    println!(
                        "wrote {} ({} hairs of {} points as USD BasisCurves)",
                        path.display(),
                        set.hairs.len(),
                        scene.hair.points_per_curve
                    );
                }
                if let Some(dir) = &args.export_reference {
                    scene.write(dir).with_context(|| {
                        format!("writing the reference scene {}", dir.display())
                    })?;
                    println!(
                        "wrote {} ({} hairs of {} at the bake's density, {} meshes{}, camera, sun {:.2} W/m2)",
                        dir.display(),
                        scene.hair.positions.len() / scene.hair.points_per_curve.max(1) as usize,
                        scene.hair.groom_hairs,
                        scene.meshes.len(),
                        if scene.ground.is_some() {
                            ", ground"
                        } else {
                            ""
                        },
                        scene.light.sun_strength
                    );
                }
            }
        }
        Some(range) => {
            std::fs::create_dir_all(&args.out)
                .with_context(|| format!("creating {}", args.out.display()))?;
            let settings = settings_fingerprint(&args)?;
            let shard = args.shard.unwrap_or(Shard { index: 0, count: 1 });
            // This run's frames; with dynamics every frame from the range's start is simulated
            // (the state at a frame is the same whichever frames are drawn), without them only
            // this run's frames are visited.
            let mine: Vec<u32> = (range.start..range.end)
                .filter(|&f| shard.holds(range.start, f))
                .collect();
            let last = mine.last().copied().unwrap_or(range.start);
            let bar = cli::progress(mine.len() as u64, "rendering", "frames");
            let (mut gif, mut drawn, mut kept) = (Vec::new(), 0u32, 0u32);
            let text = |f: u32| {
                [
                    ("pelage:settings".to_string(), settings.clone()),
                    ("pelage:frame".to_string(), f.to_string()),
                ]
            };
            for f in range.start..=last {
                let t = args.time + f as f32 / args.fps;
                let path = args.out.join(format!("frame_{f:05}.png"));
                let mine = shard.holds(range.start, f);
                let done = (mine && !args.rerender)
                    .then(|| written_frame(&path, w, h, &text(f)))
                    .flatten();
                if !mine || done.is_some() {
                    // Not drawn here: the fur's simulation still steps through it.
                    if simulated {
                        subject.step_undrawn(&ctx, &mut renderer, t, false)?;
                    }
                }
                if !mine {
                    continue;
                }
                let rgba = match done {
                    Some(rgba) => {
                        kept += 1;
                        rgba
                    }
                    None => {
                        let tags = text(f);
                        let tags: Vec<(&str, &str)> =
                            tags.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
                        let (_, rgba) = frame_to(&mut subject, &mut renderer, t, &path, &tags)?;
                        drawn += 1;
                        rgba
                    }
                };
                if args.gif {
                    gif.push(rgba);
                }
                bar.inc(1);
            }
            bar.finish_and_clear();
            if args.gif {
                let path = args.out.join("anim.gif");
                let delay = (100.0 / args.fps).round().max(2.0) as u16;
                let bytes = pelage_asset::gif::encode_gif(w, h, &gif, delay)
                    .with_context(|| format!("encoding {}", path.display()))?;
                pelage_asset::output::write_atomic(&path, &bytes)?;
            }
            let shard_text = match args.shard {
                Some(s) => format!(
                    " (shard {}/{}: every {}th frame)",
                    s.index, s.count, s.count
                ),
                None => String::new(),
            };
            let kept_text = if kept > 0 {
                format!(", kept {kept} already written with these settings")
            } else {
                String::new()
            };
            println!(
                "drew {drawn} frames{shard_text}{kept_text}; {} frames in {}{}{}",
                mine.len(),
                args.out.display(),
                if args.gif { " and anim.gif" } else { "" },
                dynamics_text(simulated, preroll)
            );
        }
    }
    Ok(())
}

/// What a sequence's frames are drawn with, as one line recorded in each frame's PNG: the
/// pelage version, every option but those that only choose which frames to draw, and a hash of
/// the input files' bytes (the asset, a fur preset file). A frame whose line differs is drawn
/// again. The hash is Rust's `DefaultHasher`, stable for one build of pelage: shards of one
/// sequence run the same binary.
fn settings_fingerprint(args: &RenderArgs) -> anyhow::Result<String> {
    use std::hash::{Hash, Hasher};
    let mut a = args.clone();
    // Which frames, where, and the GIF do not change a frame. The range's start does (with
    // dynamics the simulation starts there), so it stays.
    a.out = PathBuf::new();
    a.frames = args.frames.map(|r| FrameRange {
        start: r.start,
        end: r.start + 1,
    });
    a.shard = None;
    a.rerender = false;
    a.gif = false;
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    format!("{a:?}").hash(&mut hasher);
    let files = [
        args.asset.clone(),
        args.fur.as_ref().map(PathBuf::from).filter(|p| p.is_file()),
    ];
    for path in files.into_iter().flatten() {
        let bytes = std::fs::read(&path).with_context(|| format!("reading {}", path.display()))?;
        bytes.hash(&mut hasher);
    }
    Ok(format!(
        "pelage {} render {:016x}",
        env!("CARGO_PKG_VERSION"),
        hasher.finish()
    ))
}

/// The pixels of the frame at `path` when it is whole (decodes to the end), `width` x
/// `height`, and records exactly `text` (the settings and the frame number); `None` otherwise,
/// so that it is drawn (again).
fn written_frame(
    path: &std::path::Path,
    width: u32,
    height: u32,
    text: &[(String, String)],
) -> Option<Vec<u8>> {
    if !path.is_file() {
        return None;
    }
    match pelage_asset::output::read_png(path, u64::from(width) * u64::from(height)) {
        Ok(png) if png.width == width && png.height == height && png.text == text => Some(png.rgba),
        Ok(_) => {
            log::info!(
                "{}: drawn with other settings; drawing it again",
                path.display()
            );
            None
        }
        Err(e) => {
            eprintln!("warning: {}: {e}; drawing it again", path.display());
            None
        }
    }
}
