//! `pelage demo`: the built-in wolf walking down a street of town houses at dusk, furry (shells,
//! fins, strands, moving), lit by the street lamp nearest it (a shadowed spot light), the next
//! lamps and a cool moon, with glowing windows and fog; the camera tracks alongside and pushes
//! in to a close-up. Writes numbered PNG frames and an animated GIF. Everything is generated:
//! nothing to download.

use crate::cli::{self, Size, parse_size, parse_vector};
use crate::commands::render::StrandArgs;
use anyhow::{Context, bail};
use glam::{FloatExt, Mat4, Vec3, Vec4};
use pelage_asset::fur_preset;
use pelage_core::camera::{Camera, DirectionalLight, SpotLight};
use pelage_core::creature::{self, CreatureParams};
use pelage_core::herd;
use pelage_core::procedural::ground;
use pelage_render::{
    Coat, FrameScene, GpuContext, GpuFurTextures, GpuHerd, GpuMesh, GpuModel, HerdVariant,
    MaterialDesc, OffscreenTarget, Renderer, RendererSettings, SceneObject, Stage, posed_bounds,
};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct DemoArgs {
    /// Output folder for frame_NNNNN.png and demo.gif.
    #[arg(long, short, default_value = "out/demo")]
    pub out: PathBuf,
    /// Frame size, WIDTHxHEIGHT.
    #[arg(long, value_parser = parse_size, default_value = "480x270")]
    pub size: Size,
    /// Number of frames (at --fps).
    #[arg(long, default_value_t = 48)]
    pub frames: u32,
    /// Frames per second of the animation.
    #[arg(long, default_value_t = 24.0)]
    pub fps: f32,
    /// The creature's clip: walk, trot or idle.
    #[arg(long, default_value = "walk")]
    pub clip: String,
    /// Fur preset (as `pelage render --fur`; `wolf` is built in).
    #[arg(long, default_value = "wolf")]
    pub fur: String,
    /// Shells (1..=64), overriding the preset.
    #[arg(long)]
    pub shells: Option<u32>,
    /// The creature's shape and coat as TOML (`pelage export-creature --params`'s; for example
    /// presets/creatures/fox.toml); its seed and detail are this command's --seed and --detail.
    #[arg(long)]
    pub creature: Option<PathBuf>,
    /// Creature seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Creature mesh detail (about 20,000 x D^2 triangles).
    #[arg(long, default_value_t = 1.0)]
    pub detail: f32,
    /// Write no GIF (frames only).
    #[arg(long)]
    pub no_gif: bool,
    /// Put every Nth frame in the GIF (at 1/N of the frame rate; the PNGs are all written): a
    /// smaller file for a web page.
    #[arg(long, default_value_t = 1)]
    pub gif_every: u32,
    /// Fur frozen to the skin (by default it moves: inertia from the gait, gravity, a breeze).
    #[arg(long)]
    pub no_dynamics: bool,
    /// Wind velocity X,Y,Z in m/s, world space (default: the preset's wind, or a light breeze
    /// of 1.3 m/s across the street where the preset has none).
    #[arg(long, value_parser = parse_vector, allow_hyphen_values = true)]
    pub wind: Option<Vec3>,
    #[command(flatten)]
    pub strands: StrandArgs,
    /// Creatures on the street, the one followed included (1..=200): the others walk, trot or
    /// stand in lanes ahead and behind it, three variants (seeds) at two mesh details, their
    /// fur level-of-detailed and frozen to the skin.
    #[arg(long, default_value_t = 1)]
    pub herd: usize,
}

/// Most creatures `--herd` takes.
const MAX_HERD: usize = 200;

/// The breeze down the street when the preset has no wind, m/s.
const BREEZE: [f32; 3] = [1.2, 0.0, 0.5];

/// Most frames one run may write.
const MAX_FRAMES: u32 = 10_000;

/// The street on the GPU: cobbles, houses and lamp posts, lit windows and lanterns, and the
/// lamps' lights.
struct Street {
    ground: GpuMesh,
    buildings: GpuMesh,
    windows: GpuMesh,
    lanterns: GpuMesh,
    lamps: Vec<SpotLight>,
}

/// The street for a creature of `size` whose walk starts at the origin: houses from well behind
/// it to well past where the shot ends, the first lamp just ahead of it on its right (the key
/// light of the shot), the next ones further down, alternating sides.
fn street(ctx: &GpuContext, size: f32, seed: u64) -> Street {
    let st = pelage_core::street::street(
        size,
        -30.0 * size,
        16.0 * size,
        -34.6 * size,
        3.4,
        0.9,
        seed,
    );
    Street {
        ground: GpuMesh::new(&ctx.device, &ground(size * 60.0, 24, 120.0)),
        buildings: GpuMesh::new(&ctx.device, &st.buildings),
        windows: GpuMesh::new(&ctx.device, &st.windows),
        lanterns: GpuMesh::new(&ctx.device, &st.lanterns),
        lamps: st.lamps,
    }
}

/// Dusk: a deep blue sky, a cool moon low behind the houses, warm lamps.
const SKY: Vec3 = Vec3::new(0.035, 0.05, 0.09);
const GROUND_BOUNCE: Vec3 = Vec3::new(0.03, 0.024, 0.018);
const CLEAR: Vec3 = Vec3::new(0.035, 0.05, 0.1);
const FOG: Vec3 = Vec3::new(0.035, 0.05, 0.09);
const MOON: Vec3 = Vec3::new(0.12, 0.16, 0.28);

pub fn run(args: DemoArgs) -> anyhow::Result<()> {
    if args.frames == 0 || args.frames > MAX_FRAMES {
        bail!("--frames {} is out of range 1..={MAX_FRAMES}", args.frames);
    }
    if !(args.fps.is_finite() && (1.0..=240.0).contains(&args.fps)) {
        bail!("--fps {} is out of range 1..=240", args.fps);
    }
    if !(1..=30).contains(&args.gif_every) {
        bail!("--gif-every {} is out of range 1..=30", args.gif_every);
    }
    if !(1..=MAX_HERD).contains(&args.herd) {
        bail!("--herd {} is out of range 1..={MAX_HERD}", args.herd);
    }
    let shape = match &args.creature {
        Some(path) => cli::creature_params(path)?,
        None => CreatureParams::default(),
    };
    let params = CreatureParams {
        seed: args.seed,
        detail: args.detail,
        root_motion: true,
        ..shape
    };
    let model = creature::build(&params).context("cannot build the creature")?;
    let clip = model
        .find_clip(&args.clip)
        .with_context(|| format!("--clip {}: the creature has no such clip", args.clip))?;
    let mut preset = fur_preset::load(&args.fur)?;
    if let Some(n) = args.shells {
        preset.look.shells = n;
    }
    args.strands.apply(&mut preset.look);
    preset.look.validate().context("fur options")?;
    let mut dynamics = preset.dynamics.clone();
    dynamics.enabled = !args.no_dynamics;
    dynamics.wind = match args.wind {
        Some(w) => w.to_array(),
        None if dynamics.wind == [0.0; 3] => BREEZE,
        None => dynamics.wind,
    };
    dynamics.validate().context("fur options")?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;

    let ctx = GpuContext::headless()?;
    // Refuse a size the adapter cannot take before any work is done.
    pelage_render::check_size(&ctx, args.size.width, args.size.height)?;
    let mut renderer = Renderer::new(&ctx, RendererSettings::default());
    let bake = cli::bake(&preset)?;
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, &bake);
    let mut wolf = GpuModel::new(&ctx, &renderer, &model, true);
    let rest = posed_bounds(&model, &model.pose(Some(clip), 0.0));
    let size = rest.diagonal();
    let coat = Coat {
        textures: &textures,
        params: &bake.params,
        look: &preset.look,
        dynamics: &dynamics,
        groom: None,
    };
    wolf.dress(&ctx, &renderer, &model, &coat, &rest)?;
    if dynamics.enabled {
        // Start settled and in stride: the walk before the first frame (a loop, carried back a
        // stride a cycle), or its first pose held.
        let cycle = model.clip_cycle(clip);
        for t in pelage_core::dynamics::preroll_times(0.0, dynamics.preroll, args.fps) {
            let pose = match &cycle {
                Some(c) => model.pose_looped(clip, c, t),
                None => model.pose(Some(clip), 0.0),
            };
            wolf.update(&ctx, &model, &pose);
            wolf.advance_dynamics(&ctx, f64::from(t));
            wolf.simulate(&ctx, &mut renderer)?;
        }
    }
    // The herd: two more seeds beside the creature's (which is the first variant's full
    // detail), each also at a coarse detail.
    let others = args.herd - 1;
    let variant = |k: u64, detail: f32| {
        creature::build(&CreatureParams {
            seed: args.seed.wrapping_add(k),
            detail,
            ..params
        })
        .context("cannot build the creature")
    };
    let kinds = if others == 0 { 0 } else { 3u64 };
    let fulls: Vec<_> = (1..kinds)
        .map(|k| variant(k, args.detail))
        .collect::<anyhow::Result<_>>()?;
    let coarses: Vec<_> = (0..kinds)
        .map(|k| variant(k, (0.3 * args.detail).max(0.25)))
        .collect::<anyhow::Result<_>>()?;
    let variants: Vec<HerdVariant<'_>> = (coarses.iter().enumerate())
        .map(|(k, coarse)| HerdVariant {
            full: if k == 0 { &model } else { &fulls[k - 1] },
            coarse,
        })
        .collect();
    // Lane 0 (the creature's) plays its clip; the others trot and stand.
    let order: Vec<usize> = std::iter::once(clip)
        .chain((0..model.clips.len()).filter(|&c| c != clip))
        .collect();
    let layout: Vec<_> = herd::street(
        args.herd,
        variants.len().max(1),
        order.len().max(1),
        args.seed,
        size * 1.3,
        &[0.0, -0.8 * size, 0.8 * size],
    )
    .into_iter()
    .map(|m| herd::HerdMember {
        clip: order.get(m.clip).copied().unwrap_or(clip),
        ..m
    })
    .collect();
    let mut crowd = GpuHerd::new(
        &ctx,
        &renderer,
        &textures,
        &preset.look,
        &variants,
        layout.get(1..).unwrap_or_default(),
    );
    let street = street(&ctx, size, args.seed);
    let stone = renderer.cobblestone_material(&ctx, 256, 8, 5);
    let walls = renderer.material(
        &ctx,
        &MaterialDesc {
            base_color: Vec4::ONE,
            specular: Vec3::splat(0.06),
            shininess: 12.0,
            ..Default::default()
        },
        None,
    );
    let glow = |emissive: Vec3| {
        renderer.material(
            &ctx,
            &MaterialDesc {
                base_color: Vec4::new(0.0, 0.0, 0.0, 1.0),
                specular: Vec3::ZERO,
                emissive,
                ..Default::default()
            },
            None,
        )
    };
    let window_light = glow(Vec3::new(0.9, 0.55, 0.22));
    let lantern_light = glow(pelage_core::street::LAMP_COLOR * 4.0);
    let target = OffscreenTarget::new(&ctx, args.size.width, args.size.height)?;
    let (w, h) = (args.size.width, args.size.height);

    let bar = cli::progress(args.frames as u64, "rendering the demo", "frames");
    let mut gif_frames = Vec::new();
    let started = std::time::Instant::now();
    let mut triangles = 0;
    let mut strands = 0;
    let mut culled = 0;
    let mut coarse = 0;
    let mut soak = crate::soak::SoakLog::from_env();
    for f in 0..args.frames {
        let t = f as f32 / args.fps;
        let pose = model.pose(Some(clip), t);
        wolf.update(&ctx, &model, &pose);
        wolf.advance_dynamics(&ctx, f64::from(t));
        let bounds = posed_bounds(&model, &pose);
        // A tracking shot: the camera walks with the creature ahead of it on its left, low,
        // turning slowly toward its face; over the second half, a slow push-in to a close-up of
        // the head and shoulders, where single hairs (strands) show at the outline against the
        // lamp behind.
        let angle = 0.6 - t * 0.1;
        let progress = f as f32 / (args.frames.max(2) - 1) as f32;
        let push = progress.smoothstep(0.4, 1.0);
        let distance = size * (1.45 - 0.75 * push);
        let head = bounds.center() + Vec3::new(0.0, 0.1 * size, 0.28 * size);
        let target_point = bounds.center().lerp(head, push);
        let eye = target_point
            + Vec3::new(
                angle.sin() * distance,
                size * (0.22 - 0.12 * push),
                angle.cos() * distance,
            );
        let mut camera = Camera::look_at(eye, target_point);
        camera.far = size * 40.0;
        camera.near = size * 0.05;
        let mut scene = FrameScene::new(camera);
        scene.clear = CLEAR;
        scene.sky = SKY;
        scene.ground = GROUND_BOUNCE;
        // The key light is the lamp nearest the creature (its shadows, on the fur and the
        // street, are the lamp's); the moon and the next lamps light unshadowed.
        let centre = bounds.center();
        let mut lamps = street.lamps.clone();
        lamps.sort_by(|a, b| {
            (a.position.distance_squared(centre)).total_cmp(&b.position.distance_squared(centre))
        });
        let key = lamps.remove(0);
        lamps.truncate(pelage_render::MAX_LAMPS - 1);
        scene.lamps = lamps;
        Stage::around(bounds)
            .size(size)
            .shadow_margin(0.7)
            .fog(FOG, 0.1)
            .light(DirectionalLight {
                direction: Vec3::new(-0.35, 0.45, -0.8).normalize(),
                color: MOON,
            })
            .key_lamp(key)
            .apply(&mut scene);
        let ground_at = Mat4::from_translation(Vec3::new(0.0, rest.min.y, 0.0));
        let mut g = SceneObject::new(&street.ground, ground_at);
        g.material = Some(&stone);
        scene.objects.push(g);
        for (mesh, material) in [
            (&street.buildings, &walls),
            (&street.windows, &window_light),
            (&street.lanterns, &lantern_light),
        ] {
            let mut o = SceneObject::new(mesh, ground_at);
            o.material = Some(material);
            scene.objects.push(o);
        }
        wolf.add_to_with_bounds(&mut scene, true, Some(bounds));
        let posed = crowd.update(&ctx, &camera, h, t, others);
        coarse += posed.coarse;
        crowd.add_to(&mut scene, true, others);
        let stats = renderer.render(&ctx, &scene, (&target).into())?;
        triangles = stats.triangles;
        strands = stats.strands;
        culled += stats.culled;
        let rgba = target.read_rgba8(&ctx)?;
        let path = args.out.join(format!("frame_{f:05}.png"));
        pelage_asset::output::write_png_rgba8(&path, w, h, &rgba)
            .with_context(|| format!("writing {}", path.display()))?;
        if !args.no_gif && f % args.gif_every == 0 {
            gif_frames.push(rgba);
        }
        soak.frame(u64::from(f), &ctx);
        bar.inc(1);
    }
    bar.finish_and_clear();
    let per_frame = started.elapsed().as_secs_f64() * 1e3 / args.frames as f64;
    if !args.no_gif {
        let path = args.out.join("demo.gif");
        let bytes = pelage_asset::gif::encode_gif(
            w,
            h,
            &gif_frames,
            (100.0 * args.gif_every as f32 / args.fps).round().max(2.0) as u16,
        )
        .with_context(|| format!("encoding {}", path.display()))?;
        pelage_asset::output::write_atomic(&path, &bytes)?;
    }
    let herd = if others > 0 {
        format!(
            ", a herd of {} ({:.1} drawn coarse a frame)",
            args.herd,
            coarse as f64 / args.frames as f64
        )
    } else {
        String::new()
    };
    println!(
        "wrote {} frames to {} ({w}x{h}, {:.0} ms a frame with the PNG, {} triangles a frame, {} strands, {:.1} objects culled a frame{herd}, fur {}, {})",
        args.frames,
        args.out.display(),
        per_frame,
        triangles,
        strands,
        culled as f64 / args.frames as f64,
        if dynamics.enabled {
            format!("moving (wind {:?} m/s)", dynamics.wind)
        } else {
            "frozen to the skin".to_owned()
        },
        ctx.choice
    );
    Ok(())
}
