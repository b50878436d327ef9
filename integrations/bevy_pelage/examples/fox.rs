//! The Khronos Fox walking with pelage fur in a Bevy scene, loaded by Bevy's own glTF loader
//! and animated by its `AnimationPlayer`.
//!
//! `cargo +nightly run --ignore-rust-version --example fox -- [--window] [--out DIR]
//! [--frames N] [--size WxH] [--fur PRESET] [--no-fur] [--asset FILE.glb] [--clip N]
//! [--eye X,Y,Z [--target X,Y,Z]] [--fov DEG] [--light X,Y,Z] [--light-lux LUX]
//! [--ambient BRIGHTNESS] [--plain] [--bench N]`
//!
//! `--bench N` times N frames after the warm-up (writing none) and prints the median.
//! `--fur carried` grows the fur the .glb carries (`pelage groom`'s PELAGE_fur: its groom and
//! preset).
//!
//! Headless (the default) renders into an image and writes `DIR/frame-NNN.png` (default
//! `fox-frames`, 8 frames at 15 fps of animation time, 384x384); `--window` opens a window with
//! an orbiting camera instead. `--asset` takes any skinned .glb; the default is the Fox from the
//! shared sample models (`PELAGE_GLTF_ASSETS`, else `../shared/assets/gltf` beside the
//! checkout). The built-in wolf: `pelage export-creature wolf.glb`, then `--asset wolf.glb --fur
//! wolf --clip 0` (its walk). The camera frames whatever skinned meshes the file has, unless
//! `--eye` places it. `--plain` draws the frame as `pelage render --no-ground` does (no ground,
//! no tonemapping, pelage's background), to compare the two renderers.

use std::path::PathBuf;
use std::time::Duration;

use bevy::app::ScheduleRunnerPlugin;
use bevy::camera::RenderTarget;
use bevy::prelude::*;
use bevy::render::RenderPlugin;
use bevy::render::gpu_readback::{Readback, ReadbackComplete};
use bevy::render::render_resource::{TextureFormat, TextureUsages};
use bevy::time::TimeUpdateStrategy;
use bevy::window::ExitCondition;
#[cfg(feature = "window")]
use bevy::winit::WinitPlugin;
use bevy_pelage::{Fur, FurPlugin};

/// What the example draws (its command line).
#[derive(Resource, Clone, Debug)]
pub struct Options {
    /// A window with an orbiting camera instead of PNG frames.
    pub window: bool,
    /// Where the frames go.
    pub out: PathBuf,
    /// How many frames.
    pub frames: u32,
    /// Their size.
    pub size: (u32, u32),
    /// The fur preset (`None`: no fur).
    pub fur: Option<String>,
    /// The character (.glb).
    pub asset: PathBuf,
    /// Its animation clip.
    pub clip: usize,
    /// A fixed camera (eye, target) in place of the framing on the character's bounds.
    pub camera: Option<(Vec3, Vec3)>,
    /// Vertical field of view, degrees.
    pub fov: f32,
    /// Toward the directional light (world space) and its illuminance, lux.
    pub light: (Vec3, f32),
    /// Bevy's global ambient light's brightness.
    pub ambient: f32,
    /// The frame as `pelage render --no-ground` draws it, to compare the two: no ground, no HDR,
    /// tonemapping or dithering, pelage's background colour.
    pub plain: bool,
    /// Headless: time this many frames after the warm-up (no frames written) and print the
    /// median frame time.
    pub bench: Option<u32>,
}

/// `pelage render`'s background colour (linear RGB), for `--plain`.
pub const PELAGE_BACKGROUND: [f32; 3] = [0.045, 0.05, 0.06];

fn vector(flag: &str, s: &str) -> Result<Vec3, String> {
    let v: Vec<f32> = s
        .split(',')
        .map(|c| c.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("{flag} {s}: not X,Y,Z"))?;
    match v[..] {
        [x, y, z] if v.iter().all(|c| c.is_finite() && c.abs() < 1e7) => Ok(Vec3::new(x, y, z)),
        _ => Err(format!("{flag} {s}: not X,Y,Z (three finite numbers)")),
    }
}

fn number(flag: &str, s: &str, range: std::ops::RangeInclusive<f32>) -> Result<f32, String> {
    s.parse::<f32>()
        .ok()
        .filter(|v| range.contains(v))
        .ok_or(format!(
            "{flag} {s}: a number in {}..={}",
            range.start(),
            range.end()
        ))
}

/// The options of a command line (`args` without the program's name).
pub fn options(args: &[String]) -> Result<Options, String> {
    let value = |flag: &str| -> Option<String> {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1).cloned())
    };
    let assets = std::env::var_os("PELAGE_GLTF_ASSETS")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/assets/gltf")
        });
    let size = match value("--size") {
        Some(s) => {
            let (w, h) = s.split_once('x').ok_or(format!("--size {s}: not WxH"))?;
            let p = |v: &str| {
                v.parse::<u32>()
                    .ok()
                    .filter(|n| (16..=4096).contains(n))
                    .ok_or(format!("--size {s}: each side 16..=4096"))
            };
            (p(w)?, p(h)?)
        }
        None => (384, 384),
    };
    let frames = match value("--frames") {
        Some(n) => n
            .parse::<u32>()
            .ok()
            .filter(|n| (1..=10_000).contains(n))
            .ok_or(format!("--frames {n}: 1..=10000"))?,
        None => 8,
    };
    let asset = value("--asset")
        .map(PathBuf::from)
        .unwrap_or_else(|| assets.join("Fox/Fox.glb"));
    if !asset.is_file() {
        return Err(format!(
            "{}: no such model (set PELAGE_GLTF_ASSETS to the glTF sample models' folder, or \
             give --asset FILE.glb)",
            asset.display()
        ));
    }
    let asset = asset.canonicalize().map_err(|e| e.to_string())?;
    let camera = match (value("--eye"), value("--target")) {
        (Some(e), t) => {
            let eye = vector("--eye", &e)?;
            let target = match t {
                Some(t) => vector("--target", &t)?,
                None => Vec3::ZERO,
            };
            if eye.distance(target) < 1e-6 {
                return Err(format!("--eye {e}: at the target"));
            }
            Some((eye, target))
        }
        (None, Some(_)) => return Err("--target needs --eye".into()),
        (None, None) => None,
    };
    let toward = match value("--light") {
        Some(l) => vector("--light", &l)?
            .try_normalize()
            .ok_or(format!("--light {l}: zero length"))?,
        None => Vec3::new(-120.0, 200.0, 150.0).normalize(),
    };
    let lux = match value("--light-lux") {
        Some(l) => number("--light-lux", &l, 0.0..=1e6)?,
        None => light_consts::lux::AMBIENT_DAYLIGHT,
    };
    let window = args.iter().any(|a| a == "--window");
    if window && !cfg!(feature = "window") {
        return Err("--window: this build has no window (build with the `window` feature)".into());
    }
    Ok(Options {
        window,
        out: PathBuf::from(value("--out").unwrap_or_else(|| "fox-frames".into())),
        frames,
        size,
        fur: if args.iter().any(|a| a == "--no-fur") {
            None
        } else {
            Some(value("--fur").unwrap_or_else(|| "fox".into()))
        },
        asset,
        clip: match value("--clip") {
            Some(c) => c.parse().map_err(|_| format!("--clip {c}: not a number"))?,
            None => 2,
        },
        camera,
        fov: match value("--fov") {
            Some(f) => number("--fov", &f, 1.0..=170.0)?,
            None => 45.0,
        },
        light: (toward, lux),
        ambient: match value("--ambient") {
            Some(a) => number("--ambient", &a, 0.0..=1e6)?,
            None => GlobalAmbientLight::default().brightness,
        },
        plain: args.iter().any(|a| a == "--plain"),
        bench: match value("--bench") {
            Some(n) => Some(
                n.parse::<u32>()
                    .ok()
                    .filter(|n| (1..=100_000).contains(n))
                    .ok_or(format!("--bench {n}: 1..=100000 frames"))?,
            ),
            None => None,
        },
    })
}

#[allow(dead_code)]
fn main() -> AppExit {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match options(&args) {
        Ok(o) => run(o),
        Err(e) => {
            eprintln!("error: {e}");
            AppExit::from_code(2)
        }
    }
}

/// Runs the example's app until its frames are written (headless) or its window closes.
pub fn run(options: Options) -> AppExit {
    let root = options
        .asset
        .parent()
        .expect("a file has a folder")
        .to_path_buf();
    let mut app = App::new();
    let asset_plugin = AssetPlugin {
        file_path: root.display().to_string(),
        ..default()
    };
    if options.window {
        app.add_plugins(DefaultPlugins.set(asset_plugin));
    } else {
        let plugins = DefaultPlugins
            .set(asset_plugin)
            .set(WindowPlugin {
                primary_window: None,
                exit_condition: ExitCondition::DontExit,
                ..default()
            })
            // Every pipeline compiled when first asked for, not in the background: a frame
            // written after the warm-up has them all however slow the machine (on a software
            // driver, with the tests running two apps at once, a bare Fox's PBR pipeline was
            // once not ready after three seconds and the frame showed no Fox).
            .set(RenderPlugin {
                synchronous_pipeline_compilation: true,
                ..default()
            });
        #[cfg(feature = "window")]
        let plugins = plugins.disable::<WinitPlugin>();
        app.add_plugins(plugins)
            .add_plugins(ScheduleRunnerPlugin::run_loop(Duration::ZERO))
            // Animation time steps by the frame, not the wall clock: the same frames every run.
            .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(
                1.0 / 15.0,
            )));
    }
    app.add_plugins(FurPlugin)
        .insert_resource(options)
        .init_resource::<Capture>()
        .add_systems(Startup, setup)
        .add_systems(Update, (start_animation, frame, orbit, capture).chain())
        .add_systems(
            Update,
            fail_on_load_error.run_if(resource_exists::<Character>),
        );
    app.run()
}

#[derive(Resource, Default)]
struct Capture {
    /// Frames run since the character's animation player appeared (the scene spawned).
    ticks: u32,
    /// When it appeared.
    ready: Option<std::time::Instant>,
    /// The image target (headless).
    image: Option<Handle<Image>>,
    /// `--bench`: when the last timed frame began, and the frame times so far (s).
    timed: Option<(std::time::Instant, Vec<f64>)>,
}

/// Headless: frames run after the scene spawned before the first is written, and the least
/// wall-clock time (Bevy compiles its pipelines in the background; until they are ready a frame
/// is drawn without them).
const WARM_UP_TICKS: u32 = 30;
const WARM_UP: Duration = Duration::from_secs(3);
/// Headless: animation time between written frames (15 fps).
const FRAME_TIME: f32 = 1.0 / 15.0;

#[derive(Resource)]
struct Walk(Handle<AnimationGraph>, AnimationNodeIndex);

/// The character's file as Bevy loads it, and its path (for the message when it fails).
#[derive(Resource)]
struct Character(Handle<Gltf>, PathBuf);

/// A file Bevy cannot load (an image format its features leave out, a broken file) ends the
/// run with the loader's reason and a non-zero exit, rather than waiting for a character that
/// never comes.
fn fail_on_load_error(
    character: Res<Character>,
    assets: Res<AssetServer>,
    mut exit: MessageWriter<AppExit>,
    mut said: Local<bool>,
) {
    if *said {
        return;
    }
    if let bevy::asset::LoadState::Failed(e) = assets.load_state(&character.0) {
        eprintln!(
            "error: {}: Bevy could not load it: {e}",
            character.1.display()
        );
        *said = true;
        exit.write(AppExit::from_code(1));
    }
}

/// The camera, framed on the character once its meshes have bounds: where it looks and how far
/// it stands (the Fox is in centimetres, the wolf from `pelage export-creature` in metres).
#[derive(Component, Default)]
struct Framing {
    target: Option<(Vec3, f32)>,
}

/// The camera orbits (windowed).
#[derive(Component)]
struct Orbit;

#[allow(clippy::too_many_arguments)] // a Bevy system: one parameter per query and resource
fn setup(
    mut commands: Commands,
    assets: Res<AssetServer>,
    options: Res<Options>,
    mut graphs: ResMut<Assets<AnimationGraph>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut images: ResMut<Assets<Image>>,
    mut capture: ResMut<Capture>,
) {
    let file = options
        .asset
        .file_name()
        .expect("a file")
        .to_string_lossy()
        .into_owned();
    let (graph, node) = AnimationGraph::from_clip(
        assets.load(GltfAssetLabel::Animation(options.clip).from_asset(file.clone())),
    );
    commands.insert_resource(Walk(graphs.add(graph), node));
    let scene = assets.load(GltfAssetLabel::Scene(0).from_asset(file.clone()));
    commands.insert_resource(Character(assets.load(file), options.asset.clone()));
    let mut fox = commands.spawn(WorldAssetRoot(scene));
    match options.fur.as_deref() {
        // The fur the file carries (`pelage groom`'s PELAGE_fur).
        Some("carried") => {
            fox.insert(Fur::carried_by(options.asset.clone()));
        }
        Some(preset) => {
            fox.insert(Fur::preset(preset));
        }
        None => {}
    }
    if !options.plain {
        commands.spawn((
            Mesh3d(meshes.add(Plane3d::default().mesh().size(1000.0, 1000.0))),
            MeshMaterial3d(materials.add(StandardMaterial {
                base_color: Color::srgb(0.35, 0.34, 0.32),
                perceptual_roughness: 0.9,
                ..default()
            })),
        ));
    } else {
        let [r, g, b] = PELAGE_BACKGROUND;
        commands.insert_resource(ClearColor(Color::linear_rgb(r, g, b)));
    }
    commands.insert_resource(GlobalAmbientLight {
        brightness: options.ambient,
        ..default()
    });
    let (toward, lux) = options.light;
    commands.spawn((
        DirectionalLight {
            illuminance: lux,
            ..default()
        },
        Transform::from_translation(toward).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    let camera = match options.camera {
        Some((eye, target)) => Transform::from_translation(eye).looking_at(target, Vec3::Y),
        None => {
            Transform::from_xyz(160.0, 90.0, 160.0).looking_at(Vec3::new(0.0, 35.0, 0.0), Vec3::Y)
        }
    };
    let projection = Projection::Perspective(PerspectiveProjection {
        fov: options.fov.to_radians(),
        ..default()
    });
    if options.window {
        let mut c = commands.spawn((Camera3d::default(), bevy::camera::Hdr, camera, projection));
        if options.camera.is_none() {
            c.insert((Orbit, Framing::default()));
        }
    } else {
        let mut image = Image::new_target_texture(
            options.size.0,
            options.size.1,
            TextureFormat::Rgba8UnormSrgb,
            None,
        );
        image.texture_descriptor.usage |= TextureUsages::COPY_SRC;
        let handle = images.add(image);
        let mut c = commands.spawn((
            Camera3d::default(),
            camera,
            projection,
            RenderTarget::Image(handle.clone().into()),
        ));
        if options.plain {
            // Colour as pelage writes it: linear to sRGB, nothing between.
            c.insert((
                bevy::render::view::Tonemapping::None,
                bevy::render::view::DebandDither::Disabled,
            ));
        } else {
            // HDR: the fur goes through Bevy's tonemapping with the rest of the frame.
            c.insert(bevy::camera::Hdr);
        }
        if options.camera.is_none() {
            c.insert(Framing::default());
        }
        capture.image = Some(handle);
    }
}

/// Plays the clip on the scene's animation player once Bevy has spawned it. Headless, the
/// player is paused and each frame seeks to its own time, so the frames do not depend on how
/// long the assets took to load.
fn start_animation(
    mut commands: Commands,
    walk: Res<Walk>,
    options: Res<Options>,
    mut capture: ResMut<Capture>,
    mut players: Query<(Entity, &mut AnimationPlayer)>,
) {
    for (e, mut player) in &mut players {
        if player.animation(walk.1).is_none() {
            player.play(walk.1).repeat();
            commands
                .entity(e)
                .insert(AnimationGraphHandle(walk.0.clone()));
            capture.ready.get_or_insert_with(std::time::Instant::now);
        }
        if !options.window {
            let frame = capture.ticks.saturating_sub(WARM_UP_TICKS);
            if let Some(a) = player.animation_mut(walk.1) {
                a.seek_to(frame as f32 * FRAME_TIME).pause();
            }
        }
    }
}

/// Frames the camera on the skinned meshes' bounds the first time they have any: from the front
/// right and a little above, far enough for the whole character at the default field of view.
fn frame(
    meshes: Query<(&bevy::camera::primitives::Aabb, &GlobalTransform), With<Mesh3d>>,
    skinned: Query<(), With<bevy::mesh::skinning::SkinnedMesh>>,
    all: Query<Entity, With<Mesh3d>>,
    mut cameras: Query<(&mut Transform, &mut Framing)>,
) {
    for (mut t, mut framing) in &mut cameras {
        if framing.target.is_none() {
            let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
            for e in all.iter().filter(|&e| skinned.contains(e)) {
                let Ok((aabb, g)) = meshes.get(e) else {
                    continue;
                };
                // The rest-pose box, placed by the mesh's transform (skinned meshes are placed by
                // their joints, which start near it).
                let c = g.transform_point(Vec3::from(aabb.center));
                let r = (g.affine().matrix3 * Vec3::from(aabb.half_extents)).abs();
                lo = lo.min(c - r);
                hi = hi.max(c + r);
            }
            if lo.x > hi.x {
                continue;
            }
            let (centre, radius) = ((lo + hi) * 0.5, (hi - lo).length() * 0.5);
            framing.target = Some((centre, radius));
        }
        let Some((centre, radius)) = framing.target else {
            continue;
        };
        let dir = t.translation - centre;
        let dir = if dir.length() > 0.0 {
            dir.normalize()
        } else {
            Vec3::ONE.normalize()
        };
        *t = Transform::from_translation(centre + dir * radius * 2.6).looking_at(centre, Vec3::Y);
    }
}

fn orbit(time: Res<Time>, mut cameras: Query<(&mut Transform, &Framing), With<Orbit>>) {
    for (mut t, framing) in &mut cameras {
        let Some((centre, radius)) = framing.target else {
            continue;
        };
        let a = time.elapsed_secs() * 0.3;
        let eye = centre + Vec3::new(a.cos(), 0.4, a.sin()).normalize() * radius * 2.6;
        *t = Transform::from_translation(eye).looking_at(centre, Vec3::Y);
    }
}

/// Headless: after a warm-up (the assets load, the fur bakes), reads back one frame in every
/// tick and writes it as PNG; exits after the last.
fn capture(
    mut commands: Commands,
    mut capture: ResMut<Capture>,
    options: Res<Options>,
    mut exit: MessageWriter<AppExit>,
) {
    let Some(image) = capture.image.clone() else {
        return;
    };
    let Some(ready) = capture.ready else {
        return;
    };
    if capture.ticks < WARM_UP_TICKS && ready.elapsed() < WARM_UP {
        // Hold the warm-up's last tick until its time has passed as well.
        capture.ticks = (capture.ticks + 1).min(WARM_UP_TICKS - 1);
        return;
    }
    if capture.ticks < WARM_UP_TICKS {
        capture.ticks += 1;
        return;
    }
    let frame = capture.ticks - WARM_UP_TICKS;
    capture.ticks += 1;
    if let Some(n) = options.bench {
        let now = std::time::Instant::now();
        let (last, times) = capture.timed.get_or_insert_with(|| (now, Vec::new()));
        if frame > 0 {
            times.push(now.duration_since(*last).as_secs_f64());
        }
        *last = now;
        if times.len() as u32 >= n {
            let mut t = times.clone();
            t.sort_by(f64::total_cmp);
            println!(
                "bench: median frame {:.2} ms over {n} frames ({}x{}, fur {})",
                t[t.len() / 2] * 1e3,
                options.size.0,
                options.size.1,
                options.fur.as_deref().unwrap_or("none")
            );
            exit.write(AppExit::Success);
        }
        return;
    }
    if frame < options.frames {
        let (out, size) = (options.out.clone(), options.size);
        commands.spawn(Readback::texture(image)).observe(
            move |event: On<ReadbackComplete>, mut commands: Commands| {
                if let Err(e) = std::fs::create_dir_all(&out) {
                    eprintln!("error: {}: {e}", out.display());
                    return;
                }
                let path = out.join(format!("frame-{frame:03}.png"));
                let tmp = path.with_extension("png.tmp");
                // Rows come back padded to wgpu's 256-byte copy alignment.
                let row = size.0 as usize * 4;
                let padded = row.div_ceil(256) * 256;
                let pixels: Vec<u8> = if event.data.len() == padded * size.1 as usize {
                    event
                        .data
                        .chunks_exact(padded)
                        .flat_map(|r| &r[..row])
                        .copied()
                        .collect()
                } else {
                    event.data.clone()
                };
                let ok = image::save_buffer_with_format(
                    &tmp,
                    &pixels,
                    size.0,
                    size.1,
                    image::ExtendedColorType::Rgba8,
                    image::ImageFormat::Png,
                )
                .map_err(|e| e.to_string())
                .and_then(|_| std::fs::rename(&tmp, &path).map_err(|e| e.to_string()));
                match ok {
                    Ok(()) => println!("wrote {}", path.display()),
                    Err(e) => eprintln!("error: {}: {e}", path.display()),
                }
                commands.entity(event.entity).despawn();
            },
        );
    } else if frame > options.frames + 4 {
        exit.write(AppExit::Success);
    }
}
