//! Shell-and-fin fur on the GPU: golden images (furry sphere, the furry Fox at two clip times,
//! fins only, shells only, a grazing view) and behaviour (fins only at silhouettes, inner shells
//! darker).

use glam::{Mat4, Vec3, Vec4};
use pelage_asset::gltf::{ImportOptions, import};
use pelage_core::camera::Camera;
use pelage_core::fur::FurBake;
use pelage_core::fur_look::FurLook;
use pelage_core::model::Model;
use pelage_core::procedural::Shape;
use pelage_render::FurToggles;
use pelage_render::{
    FrameScene, GpuContext, GpuFur, GpuFurTextures, GpuMesh, GpuModel, LegacyRenderer,
    MaterialDesc, OffscreenTarget, Renderer, RendererSettings, SceneObject, posed_bounds,
};
use pelage_test::{Tolerance, assert_golden, gltf_assets, with_gpu};
use std::sync::OnceLock;

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    golden_furry_sphere,
    golden_fins_only,
    golden_shells_only,
    golden_grazing_view_fins_fill_the_silhouette,
    fins_appear_only_at_silhouettes,
    inner_shells_are_darker,
    golden_furry_fox_walking,
    golden_furry_fox_running,
    fur_colour_follows_the_tint,
    the_2002_way_draws_the_same_fur,
);

const SIZE: u32 = 128;

fn bake() -> &'static FurBake {
    pelage_test::shared_fur_bake()
}

fn look() -> FurLook {
    FurLook {
        // Every shell: these images test the technique; the level of detail has its own tests.
        shell_lod: 0.0,
        shells: 8,
        tiling: 2.0,
        length: 0.06,
        ..Default::default()
    }
}

/// Renders a furry sphere seen from `view` with `toggles` and `look`.
fn furry_sphere(
    ctx: &GpuContext,
    view: Vec3,
    toggles: FurToggles,
    look: &FurLook,
    size: u32,
) -> Vec<u8> {
    let mesh = Shape::Sphere.build();
    let camera = mesh_camera(&mesh.bounds(), view, 1.1);
    furry_mesh(ctx, &mesh, camera, toggles, look, size)
}

/// Renders furry `mesh` seen by `camera` with `toggles` and `look`.
pub(crate) fn furry_mesh(
    ctx: &GpuContext,
    mesh: &pelage_core::mesh::Mesh,
    camera: Camera,
    toggles: FurToggles,
    look: &FurLook,
    size: u32,
) -> Vec<u8> {
    furry_mesh_groomed(ctx, mesh, camera, toggles, look, size, None)
}

/// [`furry_mesh`] with the fur groomed by `groom`.
pub(crate) fn furry_mesh_groomed(
    ctx: &GpuContext,
    mesh: &pelage_core::mesh::Mesh,
    camera: Camera,
    toggles: FurToggles,
    look: &FurLook,
    size: u32,
    groom: Option<&pelage_core::groom::Groom>,
) -> Vec<u8> {
    let gpu = GpuMesh::new(&ctx.device, mesh);
    let mut renderer = Renderer::new(ctx, RendererSettings::default());
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, bake());
    let length = look.length * gpu.bounds.diagonal();
    let tip = Vec3::from(bake().params.tip_color).extend(1.0);
    let mut fur = GpuFur::new(
        &ctx.device,
        &ctx.queue,
        &renderer.layouts,
        &textures,
        look,
        length,
        mesh,
        &gpu,
        None,
        tip,
    );
    if groom.is_some() {
        let layouts = &renderer.layouts;
        fur.set_groom(&ctx.device, &ctx.queue, layouts, &textures, groom, mesh);
    }
    if look.strands > 0 {
        use pelage_core::fur::strands;
        let options = strands::GrowOptions {
            groom,
            clump_cell: strands::clump_cell(&bake().params, length),
        };
        let (n, segments) = (look.strands, look.strand_segments);
        let s =
            strands::grow_groomed(mesh, &bake().params, n, segments, 5, &options).expect("strands");
        fur.set_strands(&ctx.device, &renderer.layouts, mesh, Some(&s));
    }
    let root = Vec3::from(bake().params.root_color).extend(1.0);
    let material = renderer.material(
        ctx,
        &MaterialDesc {
            base_color: root,
            specular: Vec3::splat(0.05),
            shininess: 16.0,
            ..Default::default()
        },
        None,
    );
    let mut scene = FrameScene::new(camera);
    scene.fur = toggles;
    scene.objects.push(SceneObject {
        mesh: &gpu,
        material: Some(&material),
        transform: Mat4::IDENTITY,
        fur: Some(&fur),
        bounds: None,
    });
    let target = OffscreenTarget::new(ctx, size, size).expect("target");
    renderer
        .render_to_rgba8(ctx, &scene, &target)
        .expect("render")
}

/// `bounds` framed from `view`, `zoom` times closer.
pub(crate) fn mesh_camera(bounds: &pelage_core::mesh::Aabb, view: Vec3, zoom: f32) -> Camera {
    Camera::framing(bounds, view, 40f32.to_radians()).zoomed(zoom)
}

pub(crate) const VIEW: Vec3 = Vec3::new(0.9, 0.55, 1.6);
const FINS_ONLY: FurToggles = FurToggles {
    shells: false,
    fins: true,
    strands: false,
    skin: true,
    cast_shadows: true,
    deep_shadows: true,
};
const SHELLS_ONLY: FurToggles = FurToggles {
    shells: true,
    fins: false,
    strands: false,
    skin: true,
    cast_shadows: true,
    deep_shadows: true,
};

fn golden_furry_sphere() {
    let img = with_gpu(|ctx| furry_sphere(ctx, VIEW, FurToggles::default(), &look(), SIZE));
    assert_golden("fur-sphere", SIZE, SIZE, &img, Tolerance::RENDER);
}

fn golden_fins_only() {
    let img = with_gpu(|ctx| furry_sphere(ctx, VIEW, FINS_ONLY, &look(), SIZE));
    assert_golden("fur-fins-only", SIZE, SIZE, &img, Tolerance::RENDER);
}

fn golden_shells_only() {
    let img = with_gpu(|ctx| furry_sphere(ctx, VIEW, SHELLS_ONLY, &look(), SIZE));
    assert_golden("fur-shells-only", SIZE, SIZE, &img, Tolerance::RENDER);
}

fn background_like(p: &[u8]) -> bool {
    // The clear colour (linear 0.045, 0.05, 0.06) reads back as about (59, 63, 69).
    (p[0] as i32 - 59).abs() <= 3 && (p[1] as i32 - 63).abs() <= 3 && (p[2] as i32 - 69).abs() <= 3
}

fn covered(img: &[u8]) -> usize {
    img.chunks_exact(4).filter(|p| !background_like(p)).count()
}

/// A grazing view: the fins visibly fill out the silhouette beyond what the shells cover.
fn golden_grazing_view_fins_fill_the_silhouette() {
    let grazing = Vec3::new(0.0, 0.05, 1.0);
    let (with_fins, shells_only) = with_gpu(|ctx| {
        (
            furry_sphere(ctx, grazing, FurToggles::default(), &look(), SIZE),
            furry_sphere(ctx, grazing, SHELLS_ONLY, &look(), SIZE),
        )
    });
    assert_golden("fur-grazing", SIZE, SIZE, &with_fins, Tolerance::RENDER);
    let (a, b) = (covered(&with_fins), covered(&shells_only));
    assert!(
        a > b + b / 50,
        "fins add too little coverage: {a} vs {b} pixels"
    );
}

/// Fins are absent where the surface faces the eye and present at the silhouette.
fn fins_appear_only_at_silhouettes() {
    let toggles = FurToggles {
        shells: false,
        fins: true,
        strands: false,
        skin: false,
        cast_shadows: true,
        deep_shadows: true,
    };
    let img = with_gpu(|ctx| furry_sphere(ctx, Vec3::Z, toggles, &look(), SIZE));
    let px = |x: u32, y: u32| &img[((y * SIZE + x) * 4) as usize..][..4];
    // The sphere's centre faces the eye: no fin there, nor anywhere near it.
    let c = SIZE / 2;
    for dy in -12i32..=12 {
        for dx in -12i32..=12 {
            let p = px((c as i32 + dx) as u32, (c as i32 + dy) as u32);
            assert!(background_like(p), "fin drawn head-on at {dx},{dy}: {p:?}");
        }
    }
    // Along the rim fins are drawn: the unit sphere is framed by its bounding box's sphere
    // (radius sqrt 3), so its silhouette lies about 0.28 of the image from the centre and the
    // fins reach out from there.
    let mut rim_hits = 0;
    for i in 0..32 {
        let a = i as f32 / 32.0 * std::f32::consts::TAU;
        for r in [0.28f32, 0.30, 0.32] {
            let (x, y) = (
                c as f32 + a.cos() * r * SIZE as f32,
                c as f32 + a.sin() * r * SIZE as f32,
            );
            if !background_like(px(x as u32, y as u32)) {
                rim_hits += 1;
                break;
            }
        }
    }
    assert!(
        rim_hits >= 28,
        "fins missing on the silhouette: {rim_hits}/32 directions"
    );
}

/// Inner shells are darker. The 2002 lighting: with the root darkening off (1.0) the fur is
/// brighter than with the default 0.8, and darker still at 0.4. The two-lobe lighting: ambient
/// light falls off through the coat, more with more occlusion.
fn inner_shells_are_darker() {
    let mean = |img: &[u8]| {
        let lit: Vec<_> = img
            .chunks_exact(4)
            .filter(|p| !background_like(p))
            .collect();
        lit.iter()
            .map(|p| p[0] as f64 + p[1] as f64 + p[2] as f64)
            .sum::<f64>()
            / lit.len() as f64
    };
    let [none, default, strong] = with_gpu(|ctx| {
        [1.0, 0.8, 0.4].map(|d| {
            let l = FurLook {
                root_darkening: d,
                kajiya_kay: true,
                ..look()
            };
            mean(&furry_sphere(ctx, VIEW, SHELLS_ONLY, &l, SIZE))
        })
    });
    assert!(
        none > default + 2.0 && default > strong + 2.0,
        "Kajiya-Kay: {none} {default} {strong}"
    );
    let [none, default, strong] = with_gpu(|ctx| {
        [0.0, FurLook::default().occlusion, 4.0].map(|occlusion| {
            let l = FurLook {
                occlusion,
                ..look()
            };
            mean(&furry_sphere(ctx, VIEW, SHELLS_ONLY, &l, SIZE))
        })
    });
    assert!(
        none > default + 1.0 && default > strong + 2.0,
        "coat occlusion: {none} {default} {strong}"
    );
}

fn fox() -> &'static Model {
    static FOX: OnceLock<Model> = OnceLock::new();
    FOX.get_or_init(|| {
        let path = gltf_assets().join("Fox/Fox.glb");
        import(&path, &ImportOptions::default()).unwrap_or_else(|e| panic!("{e}"))
    })
}

fn furry_fox(ctx: &GpuContext, clip: usize, time: f32) -> Vec<u8> {
    furry_fox_with(ctx, clip, time, |_| {})
}

/// The Fox at `time` of `clip` with the fur look of [`furry_fox`] changed by `edit`.
pub(crate) fn furry_fox_with(
    ctx: &GpuContext,
    clip: usize,
    time: f32,
    edit: impl Fn(&mut FurLook),
) -> Vec<u8> {
    let model = fox();
    let mut renderer = Renderer::new(ctx, RendererSettings::default());
    let mut gpu = GpuModel::new(ctx, &renderer, model, true);
    let pose = model.pose(Some(clip), time);
    let bounds = posed_bounds(model, &pose);
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, bake());
    let mut l = FurLook {
        length: 0.025,
        tiling: 3.0,
        ..look()
    };
    edit(&mut l);
    gpu.add_fur(
        ctx,
        &renderer,
        model,
        &textures,
        &l,
        l.length * bounds.diagonal(),
    );
    gpu.update(ctx, model, &pose);
    let mut scene = FrameScene::new(
        Camera::framing(&bounds, Vec3::new(1.0, 0.3, 0.6), 40f32.to_radians()).zoomed(1.3),
    );
    gpu.add_to(&mut scene, true);
    let target = OffscreenTarget::new(ctx, 160, 160).expect("target");
    renderer
        .render_to_rgba8(ctx, &scene, &target)
        .expect("render")
}

fn golden_furry_fox_walking() {
    // Clip 1 is "Walk", 0.708 s long.
    let img = with_gpu(|ctx| furry_fox(ctx, 1, 0.25));
    assert_golden("fur-fox-walk-0.25", 160, 160, &img, Tolerance::RENDER);
}

fn golden_furry_fox_running() {
    // Clip 2 is "Run", 1.158 s long.
    let img = with_gpu(|ctx| furry_fox(ctx, 2, 0.6));
    assert_golden("fur-fox-run-0.6", 160, 160, &img, Tolerance::RENDER);
}

fn fur_colour_follows_the_tint() {
    // A changed fur colour changes the image (the shells carry colour, not only alpha).
    let (a, b) = with_gpu(|ctx| {
        let red = FurLook {
            tint: [1.0, 0.2, 0.2],
            ..look()
        };
        (
            furry_sphere(ctx, VIEW, SHELLS_ONLY, &look(), 64),
            furry_sphere(ctx, VIEW, SHELLS_ONLY, &red, 64),
        )
    });
    let g = |img: &[u8]| img.chunks_exact(4).map(|p| p[1] as u64).sum::<u64>();
    assert!(g(&b) < g(&a) * 9 / 10, "{} vs {}", g(&b), g(&a));
    let _ = Vec4::ONE;
}

/// The 2002-style comparison path draws the same fur: re-skinning in the vertex shader with
/// one draw per shell gives the image that compute skinning plus one instanced draw gives (both
/// without fins, which the 2002 path does not draw).
fn the_2002_way_draws_the_same_fur() {
    let (modern, legacy) = with_gpu(|ctx| {
        let model = fox();
        let mut renderer = Renderer::new(ctx, RendererSettings::default());
        let mut gpu = GpuModel::new(ctx, &renderer, model, true);
        let pose = model.pose(Some(1), 0.3);
        let bounds = posed_bounds(model, &pose);
        let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, bake());
        gpu.add_fur(
            ctx,
            &renderer,
            model,
            &textures,
            &look(),
            0.025 * bounds.diagonal(),
        );
        gpu.update(ctx, model, &pose);
        let target = OffscreenTarget::new(ctx, 96, 96).expect("target");
        let old = LegacyRenderer::new(&ctx.device, &renderer);
        let groups: Vec<_> = (gpu.parts.iter())
            .map(|p| {
                (p.skin.as_ref())
                    .map(|(_, s)| (old.skin_bind_group(&ctx.device, s), s.vertex_count))
            })
            .collect();
        let skins: Vec<_> = groups
            .iter()
            .map(|g| g.as_ref().map(|(g, n)| (g, *n)))
            .collect();
        let mut frame = |legacy: bool| {
            let mut scene =
                FrameScene::new(Camera::framing(&bounds, Vec3::new(1.0, 0.3, 0.6), 0.7));
            scene.fur.fins = false;
            gpu.add_to(&mut scene, true);
            let stats = if legacy {
                old.render(ctx, &mut renderer, &scene, &skins, (&target).into())
            } else {
                renderer.render(ctx, &scene, (&target).into())
            }
            .expect("render");
            (target.read_rgba8(ctx).expect("read"), stats)
        };
        (frame(false), frame(true))
    });
    let (stats_m, stats_l) = (modern.1, legacy.1);
    assert_eq!(stats_m.draw_calls, 2, "skin + one instanced shell draw");
    assert_eq!(
        stats_l.draw_calls,
        1 + look().shells,
        "skin + one draw per shell"
    );
    let (s, _) = pelage_test::flip_compare(96, 96, &modern.0, &legacy.0, 0.99);
    assert!(s.mean < 0.002 && s.percentile_value < 0.05, "{s:?}");
}
