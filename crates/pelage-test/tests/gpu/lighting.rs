//! Fur in the light: a backlit rim (transmission), fur shadowing fur through the deep opacity
//! map (a furry torus over a furry sphere), and the wolf's shoulder under the default light.
//! Goldens, and the behaviour behind the first two.

use glam::{Mat4, Vec3};
use pelage_core::camera::{Camera, DirectionalLight};
use pelage_core::fur::FurBake;
use pelage_core::fur_look::FurLook;
use pelage_core::mesh::Aabb;
use pelage_core::procedural::Shape;
use pelage_render::{
    FrameScene, GpuContext, GpuFur, GpuFurTextures, GpuMesh, GpuModel, MaterialDesc,
    OffscreenTarget, Renderer, RendererSettings, SceneObject, Stage, posed_bounds,
};
use pelage_test::{Tolerance, assert_golden, with_gpu};
use std::sync::OnceLock;

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    golden_backlit_fur_glows_at_the_rim,
    golden_fur_shadows_fur,
    golden_wolf_shoulder,
    a_shadow_edge_on_fur_is_as_soft_as_the_fur_is_deep,
    the_adapter_draws_deep_opacity_maps,
);

const SIZE: u32 = 128;
/// The wolf's shoulder needs more pixels: its shadow's edge is a few pixels wide at 128.
const WOLF_SIZE: u32 = 256;

fn bake() -> &'static FurBake {
    pelage_test::shared_fur_bake()
}

fn look() -> FurLook {
    FurLook {
        // Every shell: these images test the technique; the level of detail has its own tests.
        shell_lod: 0.0,
        shells: 8,
        tiling: 2.0,
        length: 0.08,
        ..Default::default()
    }
}

/// How a test scene is lit and what the fur casts.
#[derive(Clone, Copy)]
struct Setup {
    light: Vec3,
    view: Vec3,
    deep: bool,
    fur_casts: bool,
    /// Bounds to frame instead of the shapes' own, and the bounds the shadow map covers
    /// instead of theirs (so that two scenes line up).
    frame: Option<(Aabb, Aabb)>,
}

/// `shapes` (each placed by its transform, furry with its look or bare) over no ground, shadows
/// on, seen from `setup.view`, lit from `setup.light`.
fn furry_shapes(
    ctx: &GpuContext,
    shapes: &[(Shape, Mat4, Option<FurLook>)],
    setup: Setup,
) -> Vec<u8> {
    let mut renderer = Renderer::new(ctx, RendererSettings::default());
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, bake());
    let material = renderer.material(
        ctx,
        &MaterialDesc {
            base_color: Vec3::from(bake().params.root_color).extend(1.0),
            specular: Vec3::splat(0.05),
            shininess: 16.0,
            ..Default::default()
        },
        None,
    );
    let tip = Vec3::from(bake().params.tip_color).extend(1.0);
    let parts: Vec<_> = (shapes.iter())
        .map(|(shape, at, look)| {
            let (at, look) = (*at, look);
            let mesh = shape.build();
            let gpu = GpuMesh::new(&ctx.device, &mesh);
            let fur = look.as_ref().map(|look| {
                let length = look.length * gpu.bounds.diagonal();
                GpuFur::new(
                    &ctx.device,
                    &ctx.queue,
                    &renderer.layouts,
                    &textures,
                    look,
                    length,
                    &mesh,
                    &gpu,
                    None,
                    tip,
                )
            });
            (gpu, fur, at)
        })
        .collect();
    let mut bounds = Aabb::EMPTY;
    for (gpu, _, at) in &parts {
        bounds = bounds.union(pelage_core::scene_graph::transform_aabb(at, &gpu.bounds));
    }
    let (bounds, shadow_box) = setup.frame.unwrap_or((bounds, bounds));
    let camera = Camera::framing(&bounds, setup.view, 40f32.to_radians()).zoomed(1.1);
    let mut scene = FrameScene::new(camera);
    scene.light = DirectionalLight {
        direction: setup.light.normalize(),
        color: Vec3::ONE,
    };
    let pad = Vec3::splat(shadow_box.diagonal() * 0.2);
    scene.shadows = Some(Aabb {
        min: shadow_box.min - pad,
        max: shadow_box.max + pad,
    });
    scene.fur.deep_shadows = setup.deep;
    scene.fur.cast_shadows = setup.fur_casts;
    for (gpu, fur, at) in &parts {
        scene.objects.push(SceneObject {
            mesh: gpu,
            material: Some(&material),
            transform: *at,
            fur: fur.as_ref(),
            bounds: None,
        });
    }
    let target = OffscreenTarget::new(ctx, SIZE, SIZE).expect("target");
    renderer
        .render_to_rgba8(ctx, &scene, &target)
        .expect("render")
}

fn luminance(p: &[u8]) -> f64 {
    0.3 * p[0] as f64 + 0.59 * p[1] as f64 + 0.11 * p[2] as f64
}

/// Pixels that differ from the background (the top-left pixel).
fn subject_pixels(img: &[u8]) -> Vec<usize> {
    let bg = &img[..4];
    (0..img.len() / 4)
        .filter(|&i| {
            let p = &img[i * 4..i * 4 + 4];
            (0..3).any(|c| (p[c] as i32 - bg[c] as i32).abs() > 6)
        })
        .collect()
}

/// The sphere lit from behind: its silhouette glows (transmission), and with transmission off
/// the ring at the silhouette is much darker.
fn golden_backlit_fur_glows_at_the_rim() {
    let view = Vec3::new(0.0, 0.2, 1.0);
    let setup = Setup {
        light: Vec3::new(0.3, 0.35, -1.0),
        view,
        deep: true,
        fur_casts: true,
        frame: None,
    };
    let sphere = |look| [(Shape::Sphere, Mat4::IDENTITY, Some(look))];
    let (rim, none) = with_gpu(|ctx| {
        let none = FurLook {
            transmission: 0.0,
            ..look()
        };
        (
            furry_shapes(ctx, &sphere(look()), setup),
            furry_shapes(ctx, &sphere(none), setup),
        )
    });
    assert_golden("fur-backlit-rim", SIZE, SIZE, &rim, Tolerance::RENDER);
    // The ring: subject pixels farther than 80% of the subject's radius from its centre.
    let pixels = subject_pixels(&rim);
    let xy = |i: usize| (((i as u32) % SIZE) as f64, ((i as u32) / SIZE) as f64);
    let n = pixels.len() as f64;
    let (cx, cy) = pixels.iter().fold((0.0, 0.0), |(x, y), &i| {
        let (px, py) = xy(i);
        (x + px / n, y + py / n)
    });
    let radius = (n / std::f64::consts::PI).sqrt();
    let ring: Vec<usize> = (pixels.iter().copied())
        .filter(|&i| {
            let (px, py) = xy(i);
            ((px - cx).powi(2) + (py - cy).powi(2)).sqrt() > 0.8 * radius
        })
        .collect();
    assert!(ring.len() > 50, "{} ring pixels", ring.len());
    let mean = |img: &[u8]| {
        ring.iter().map(|&i| luminance(&img[i * 4..])).sum::<f64>() / ring.len() as f64
    };
    let (with, without) = (mean(&rim), mean(&none));
    // (The coat takes its ambient and diffuse at full weight, which raised the ring without
    // transmission from about 80 to 114: the glow is the same, a smaller share of it.)
    assert!(
        with > without * 1.15 + 3.0,
        "the rim is {with:.1} with transmission, {without:.1} without"
    );
}

/// A furry torus floating over a furry sphere, lit from above: the torus's fur casts into the
/// deep opacity map, so the sphere under it is darker than when that fur casts nothing
/// (`shadow_density` 0; the torus's body casts in both).
fn golden_fur_shadows_fur() {
    let shapes = |density| {
        [
            (Shape::Sphere, Mat4::IDENTITY, Some(look())),
            (
                Shape::Torus,
                Mat4::from_translation(Vec3::new(0.2, 1.25, 0.0))
                    * Mat4::from_scale(Vec3::splat(0.9)),
                Some(FurLook {
                    shadow_density: density,
                    ..look()
                }),
            ),
        ]
    };
    let setup = Setup {
        light: Vec3::new(-0.2, 1.0, 0.3),
        view: Vec3::new(0.9, 0.3, 1.6),
        deep: true,
        fur_casts: true,
        frame: None,
    };
    let (golden, shadowed, bare) = with_gpu(|ctx| {
        (
            furry_shapes(ctx, &shapes(FurLook::default().shadow_density), setup),
            furry_shapes(ctx, &shapes(2.0), setup),
            furry_shapes(ctx, &shapes(0.0), setup),
        )
    });
    assert_golden("fur-shadows-fur", SIZE, SIZE, &golden, Tolerance::RENDER);
    // The sphere below the torus: the lower 60% of the rows.
    let below = SIZE as usize * SIZE as usize * 2 / 5;
    let pixels: Vec<usize> = (subject_pixels(&bare).into_iter())
        .filter(|&i| i >= below)
        .collect();
    assert!(pixels.len() > 1000, "{} sphere pixels", pixels.len());
    let mean = |img: &[u8]| {
        pixels
            .iter()
            .map(|&i| luminance(&img[i * 4..]))
            .sum::<f64>()
            / pixels.len() as f64
    };
    let (with, without) = (mean(&shadowed), mean(&bare));
    assert!(
        with < without - 2.0,
        "the sphere under the torus's fur: {with:.1}, under its bare body: {without:.1}"
    );
}

/// The built-in wolf's shoulder under the default light (the framing of `pelage render --zoom
/// 2.2`), where the head and neck's shadow crosses the shoulder: the soft body shadow and the
/// deep opacity map make its edge a ramp (the 2002 lighting draws a step; docs/lighting.md
/// shows both).
fn golden_wolf_shoulder() {
    let img = with_gpu(|ctx| wolf_shoulder(ctx, false, true));
    assert_golden(
        "fur-wolf-shoulder",
        WOLF_SIZE,
        WOLF_SIZE,
        &img,
        Tolerance::RENDER,
    );
}

/// A board floating over half of a furry cube's top, lit from straight above: where the board's
/// shadow edge crosses the fur, the 2002 lighting (3x3 PCF at each shell) draws a narrow edge
/// (7 px here: the shells' parallax and the coat's texture blur even a sharp one), and the soft
/// body shadow of the coat a ramp about as wide as the fur is long (13 px; the fur is about 16
/// px long). Measured on the shadow alone (the image over the same scene without the board), as
/// the number of pixels in the middle half of the change, along rows crossing the edge.
fn a_shadow_edge_on_fur_is_as_soft_as_the_fur_is_deep() {
    let board = (
        Shape::Cube,
        Mat4::from_translation(Vec3::new(0.8, 4.5, 0.0))
            * Mat4::from_scale(Vec3::new(1.0, 0.05, 1.25)),
        None,
    );
    let setup = Setup {
        light: Vec3::new(0.0, 1.0, 0.02),
        // Looking down at the top (the board is high enough to see it under), framing it.
        view: Vec3::new(0.0, 1.0, 0.7),
        deep: true,
        fur_casts: true,
        frame: Some((
            Aabb {
                min: Vec3::new(-0.9, 0.6, -0.9),
                max: Vec3::new(0.9, 1.0, 0.9),
            },
            Aabb {
                min: Vec3::new(-1.0, -1.0, -1.1),
                max: Vec3::new(1.7, 4.6, 1.1),
            },
        )),
    };
    let widths = with_gpu(|ctx| {
        [false, true].map(|y2002| {
            let fur = FurLook {
                kajiya_kay: y2002,
                ..look()
            };
            let cube = (Shape::Cube, Mat4::IDENTITY, Some(fur));
            let setup = Setup {
                deep: !y2002,
                ..setup
            };
            let shadowed = furry_shapes(ctx, &[cube.clone(), board.clone()], setup);
            let open = furry_shapes(ctx, &[cube], setup);
            edge_width(&shadowed, &open)
        })
    });
    let (now, old) = (widths[0], widths[1]);
    assert!(
        now >= 8.0 && now >= old * 1.5,
        "the shadow's edge on the fur is {now:.1} px wide, {old:.1} px with the 2002 lighting"
    );
}

/// Median over the rows of the middle third of the image of the width (pixels) over which
/// shadowed / open goes from 25% to 75% between its lowest and highest value on the row, over
/// the pixels of the subject of `open`.
fn edge_width(shadowed: &[u8], open: &[u8]) -> f64 {
    let mut cube = vec![false; (SIZE * SIZE) as usize];
    for i in subject_pixels(open) {
        cube[i] = true;
    }
    let mut widths = Vec::new();
    for y in SIZE / 3..2 * SIZE / 3 {
        // The cube's pixels on this row (the board is not among them: the scene without it).
        let ratio: Vec<f64> = (0..SIZE)
            .filter(|&x| cube[(y * SIZE + x) as usize])
            .map(|x| {
                let i = ((y * SIZE + x) * 4) as usize;
                luminance(&shadowed[i..]) / luminance(&open[i..]).max(4.0)
            })
            .collect();
        let (lo, hi) = ratio
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &r| (a.min(r), b.max(r)));
        if hi - lo < 0.3 {
            continue;
        }
        // Pixels in the middle half of the change: for one edge, its width.
        let (a, b) = (lo + 0.25 * (hi - lo), lo + 0.75 * (hi - lo));
        widths.push(ratio.iter().filter(|&&r| r > a && r < b).count() as f64);
    }
    assert!(
        widths.len() > 10,
        "the edge crosses only {} rows",
        widths.len()
    );
    widths.sort_by(f64::total_cmp);
    widths[widths.len() / 2]
}

/// The wolf at 0.5 s of its walk, shoulder framed; `y2002` = Kajiya-Kay with hashed casters.
fn wolf_shoulder(ctx: &GpuContext, y2002: bool, shadows: bool) -> Vec<u8> {
    static WOLF: OnceLock<pelage_core::model::Model> = OnceLock::new();
    let model = WOLF.get_or_init(|| {
        pelage_core::creature::build(&Default::default()).expect("the built-in creature")
    });
    let mut renderer = Renderer::new(ctx, RendererSettings::default());
    let mut gpu = GpuModel::new(ctx, &renderer, model, true);
    let pose = model.pose(Some(0), 0.5);
    let bounds = posed_bounds(model, &pose);
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, bake());
    let preset = pelage_asset::fur_preset::load("wolf").expect("the wolf preset");
    let l = FurLook {
        // Every shell: these images test the technique; the level of detail has its own tests.
        shell_lod: 0.0,
        shells: 8,
        kajiya_kay: y2002,
        ..preset.look
    };
    gpu.add_fur(
        ctx,
        &renderer,
        model,
        &textures,
        &l,
        l.length * bounds.diagonal(),
    );
    gpu.update(ctx, model, &pose);
    let camera =
        Camera::framing(&bounds, Vec3::new(0.9, 0.55, 1.6), 40f32.to_radians()).zoomed(2.2);
    let mut scene = FrameScene::new(camera);
    Stage::around(bounds).shadows(shadows).apply(&mut scene);
    scene.fur.deep_shadows = !y2002;
    gpu.add_to_with_bounds(&mut scene, true, Some(bounds));
    let target = OffscreenTarget::new(ctx, WOLF_SIZE, WOLF_SIZE).expect("target");
    renderer
        .render_to_rgba8(ctx, &scene, &target)
        .expect("render")
}

/// Vulkan adapters (lavapipe here) draw the deep opacity map; the GL backend (downlevel: no
/// float render targets) falls back to hashed casters and says why.
fn the_adapter_draws_deep_opacity_maps() {
    with_gpu(|ctx| {
        let renderer = Renderer::new(ctx, RendererSettings::default());
        match ctx.adapter.get_info().backend {
            wgpu::Backend::Gl => {
                let why = renderer
                    .deep_shadows()
                    .expect_err("GL has no deep opacity map");
                assert!(why.contains("downlevel"), "{why}");
            }
            _ => assert_eq!(renderer.deep_shadows(), Ok(()), "{}", ctx.choice),
        }
    });
}
