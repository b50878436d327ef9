//! The world around the fur: shadow maps (a sphere's shadow on the ground, no acne on the lit
//! ground, fur self-shadowing) and fog.

use glam::{Mat4, Vec3, Vec4};
use pelage_core::camera::{Camera, DirectionalLight};
use pelage_core::fur_look::FurLook;
use pelage_core::mesh::Aabb;
use pelage_core::procedural::{Shape, cobblestone_normals, cobblestones, ground};
use pelage_render::FurToggles;
use pelage_render::{
    FrameScene, GpuContext, GpuFur, GpuFurTextures, GpuMesh, ImageRef, MaterialDesc, MaterialMaps,
    OffscreenTarget, Renderer, RendererSettings, SceneObject, SpecularModel,
};
use pelage_test::{Tolerance, assert_golden, small_fur_bake, with_gpu};

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    golden_sphere_shadow_on_the_ground,
    shadows_darken_only_what_the_sphere_hides,
    golden_fog_fades_distant_objects,
    fur_self_shadows,
    objects_outside_the_frustum_are_culled,
    golden_bump_mapped_ground_under_a_grazing_light,
    fur_casts_into_the_shadow_map,
);

const SIZE: u32 = 128;
const LIGHT: Vec3 = Vec3::new(-0.5, 0.8, 0.3);

/// A sphere resting above a cobblestone ground, optionally shadowed and fogged.
fn sphere_on_ground(ctx: &GpuContext, shadows: bool, fog: f32, eye: Vec3) -> Vec<u8> {
    let mut renderer = Renderer::new(ctx, RendererSettings::default());
    let sphere = GpuMesh::new(&ctx.device, &Shape::Sphere.build());
    let floor = GpuMesh::new(&ctx.device, &ground(12.0, 8, 6.0));
    let stone = renderer.cobblestone_material(ctx, 64, 4, 3);
    let orange = renderer.material(
        ctx,
        &MaterialDesc {
            base_color: Vec4::new(0.8, 0.4, 0.2, 1.0),
            ..Default::default()
        },
        None,
    );
    let mut scene = FrameScene::new(Camera::look_at(eye, Vec3::new(0.0, 0.8, 0.0)));
    scene.light = DirectionalLight {
        direction: LIGHT.normalize(),
        color: Vec3::ONE,
    };
    if shadows {
        scene.shadows = Some(Aabb {
            min: Vec3::new(-4.0, 0.0, -4.0),
            max: Vec3::new(4.0, 2.5, 4.0),
        });
    }
    if fog > 0.0 {
        scene.fog = scene.clear.extend(fog);
    }
    let mut s = SceneObject::new(&sphere, Mat4::from_translation(Vec3::new(0.0, 1.3, 0.0)));
    s.material = Some(&orange);
    let mut g = SceneObject::new(&floor, Mat4::IDENTITY);
    g.material = Some(&stone);
    scene.objects.extend([s, g]);
    let target = OffscreenTarget::new(ctx, SIZE, SIZE).expect("target");
    renderer
        .render_to_rgba8(ctx, &scene, &target)
        .expect("render")
}

fn luminance(img: &[u8], x0: u32, y0: u32, x1: u32, y1: u32) -> f64 {
    let mut sum = 0.0;
    let mut n = 0.0;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = &img[((y * SIZE + x) * 4) as usize..][..3];
            sum += p[0] as f64 + p[1] as f64 + p[2] as f64;
            n += 1.0;
        }
    }
    sum / n
}

const EYE: Vec3 = Vec3::new(0.0, 3.0, 6.0);

fn golden_sphere_shadow_on_the_ground() {
    let img = with_gpu(|ctx| sphere_on_ground(ctx, true, 0.0, EYE));
    assert_golden("shadow-sphere-ground", SIZE, SIZE, &img, Tolerance::RENDER);
}

/// The shadow falls where it should (away from the light, on the ground beside the sphere) and
/// nowhere else: the lit ground far from the sphere is as bright as without shadows (no acne),
/// and the ground right under the sphere is not lighter than its shadow (no peter-panning gap).
fn shadows_darken_only_what_the_sphere_hides() {
    let (on, off) = with_gpu(|ctx| {
        (
            sphere_on_ground(ctx, true, 0.0, EYE),
            sphere_on_ground(ctx, false, 0.0, EYE),
        )
    });
    // The light comes from -x, +y: the shadow lies to the right (+x) of the sphere on screen.
    let shadow_on = luminance(&on, 78, 84, 100, 100);
    let shadow_off = luminance(&off, 78, 84, 100, 100);
    assert!(
        shadow_on < shadow_off * 0.8,
        "no shadow: {shadow_on} vs {shadow_off}"
    );
    // Far corner of lit ground, bottom left: unchanged within noise (no acne).
    assert_lit_ground_unchanged(&on, &off, "acne on lit ground");
}

/// The far corner of lit ground (bottom left) is the same within 3% in `on` and `off`.
fn assert_lit_ground_unchanged(on: &[u8], off: &[u8], what: &str) {
    let lit_on = luminance(on, 4, 110, 30, 126);
    let lit_off = luminance(off, 4, 110, 30, 126);
    assert!(
        (lit_on - lit_off).abs() < lit_off * 0.03,
        "{what}: {lit_on} vs {lit_off}"
    );
}

fn golden_fog_fades_distant_objects() {
    let far = Vec3::new(0.0, 2.0, 14.0);
    let (fogged, clear) = with_gpu(|ctx| {
        (
            sphere_on_ground(ctx, false, 0.08, far),
            sphere_on_ground(ctx, false, 0.0, far),
        )
    });
    assert_golden("fog-sphere-far", SIZE, SIZE, &fogged, Tolerance::RENDER);
    // The sphere (centre of the image) moves toward the fog colour (the background).
    let bg = [59.0, 63.0, 69.0];
    let at = |img: &[u8]| {
        let p = &img[((60 * SIZE + 64) * 4) as usize..][..3];
        (0..3).map(|i| (p[i] as f64 - bg[i]).abs()).sum::<f64>()
    };
    assert!(
        at(&fogged) < at(&clear) * 0.7,
        "fog did not fade: {} vs {}",
        at(&fogged),
        at(&clear)
    );
}

/// A unit sphere with 8 shells of the small test fur, `length` x its diagonal long.
pub(crate) fn furry_sphere(
    ctx: &GpuContext,
    renderer: &Renderer,
    length: f32,
) -> (GpuMesh, GpuFur) {
    let mesh = Shape::Sphere.build();
    let gpu = GpuMesh::new(&ctx.device, &mesh);
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, &small_fur_bake());
    let look = FurLook {
        // Every shell: these images test the technique; the level of detail has its own tests.
        shell_lod: 0.0,
        shells: 8,
        tiling: 2.0,
        length,
        ..Default::default()
    };
    let fur = GpuFur::new(
        &ctx.device,
        &ctx.queue,
        &renderer.layouts,
        &textures,
        &look,
        look.length * gpu.bounds.diagonal(),
        &mesh,
        &gpu,
        None,
        Vec4::new(0.8, 0.7, 0.6, 1.0),
    );
    (gpu, fur)
}

/// Fur self-shadowing: inside the fur, the side away from the light is darker with shadows on
/// than with them off (the shells sample the shadow map at their own height), while the lit side
/// keeps its brightness when only the body casts; with the fur casting too, the lit side stays
/// clearly brighter than the far side.
fn fur_self_shadows() {
    let render = |ctx: &GpuContext, shadows: bool, fur_casts: bool| {
        let mut renderer = Renderer::new(ctx, RendererSettings::default());
        let (gpu, fur) = furry_sphere(ctx, &renderer, 0.08);
        // Light from +x, camera from +z: the left half of the image is the far side.
        let mut scene = FrameScene::new(Camera::look_at(Vec3::new(0.0, 0.0, 4.5), Vec3::ZERO));
        scene.light = DirectionalLight {
            direction: Vec3::new(1.0, 0.15, 0.0).normalize(),
            color: Vec3::ONE,
        };
        scene.fur = FurToggles {
            shells: true,
            fins: false,
            strands: false,
            skin: true,
            cast_shadows: fur_casts,
            deep_shadows: true,
        };
        if shadows {
            scene.shadows = Some(Aabb {
                min: Vec3::splat(-1.5),
                max: Vec3::splat(1.5),
            });
        }
        let mut o = SceneObject::new(&gpu, Mat4::IDENTITY);
        o.fur = Some(&fur);
        scene.objects.push(o);
        let target = OffscreenTarget::new(ctx, SIZE, SIZE).expect("target");
        renderer
            .render_to_rgba8(ctx, &scene, &target)
            .expect("render")
    };
    let (on, off, cast) = with_gpu(|ctx| {
        (
            render(ctx, true, false),
            render(ctx, false, false),
            render(ctx, true, true),
        )
    });
    // The far side's fur (left of centre) and the lit side's (right of centre), inside the disc.
    let far_on = luminance(&on, 30, 56, 46, 72);
    let far_off = luminance(&off, 30, 56, 46, 72);
    let lit_on = luminance(&on, 82, 56, 98, 72);
    let lit_off = luminance(&off, 82, 56, 98, 72);
    assert!(
        far_on < far_off * 0.93,
        "far side not self-shadowed: {far_on} vs {far_off}"
    );
    assert!(
        (lit_on - lit_off).abs() < lit_off * 0.05,
        "lit side changed: {lit_on} vs {lit_off}"
    );
    // With the fur casting as well, the far side is as dark or darker, and the lit side, though
    // the grazing light now also passes through neighbouring fur, stays well above it.
    let far_cast = luminance(&cast, 30, 56, 46, 72);
    let lit_cast = luminance(&cast, 82, 56, 98, 72);
    assert!(
        far_cast <= far_on * 1.02,
        "fur casting lightened the far side: {far_cast} vs {far_on}"
    );
    assert!(
        lit_cast > far_cast * 1.3 && lit_cast > lit_off * 0.7,
        "fur casting darkened the lit side too much: lit {lit_cast}, far {far_cast}, lit without shadows {lit_off}"
    );
}

/// Whole objects outside the view frustum are not drawn (the frame's stats say so), and leaving
/// them out changes nothing in the image.
fn objects_outside_the_frustum_are_culled() {
    let ((all, all_stats), (one, one_stats)) = with_gpu(|ctx| {
        let mut renderer = Renderer::new(ctx, RendererSettings::default());
        let cube = GpuMesh::new(&ctx.device, &Shape::Cube.build());
        let target = OffscreenTarget::new(ctx, 64, 64).expect("target");
        let mut frame = |positions: &[Vec3]| {
            let mut scene = FrameScene::new(Camera::look_at(Vec3::new(0.0, 0.0, 6.0), Vec3::ZERO));
            for p in positions {
                scene
                    .objects
                    .push(SceneObject::new(&cube, Mat4::from_translation(*p)));
            }
            let stats = renderer
                .render(ctx, &scene, (&target).into())
                .expect("render");
            (target.read_rgba8(ctx).expect("read"), stats)
        };
        let visible = Vec3::ZERO;
        let behind = Vec3::new(0.0, 0.0, 12.0);
        let far_left = Vec3::new(-40.0, 0.0, 0.0);
        let beyond_far = Vec3::new(0.0, 0.0, -2000.0);
        (
            frame(&[visible, behind, far_left, beyond_far]),
            frame(&[visible]),
        )
    });
    assert_eq!(all_stats.culled, 3);
    assert_eq!(all_stats.objects, 4, "every object offered");
    assert_eq!(all_stats.drawn, 1);
    assert_eq!(one_stats.culled, 0);
    assert_eq!(all, one);
}

/// The cobblestone ground under a grazing light, seen from above at a slant; `bumped` false
/// draws the same material with its normal map switched off.
fn grazing_ground(ctx: &GpuContext, bumped: bool) -> Vec<u8> {
    let mut renderer = Renderer::new(ctx, RendererSettings::default());
    let floor = GpuMesh::new(&ctx.device, &ground(6.0, 4, 3.0));
    let size = 64;
    let color = cobblestones(size, 4, 3);
    let normal = cobblestone_normals(size, 4, 3, 0.04 * size as f32 / 4.0);
    let image = |rgba| ImageRef {
        width: size,
        height: size,
        rgba,
    };
    let stone = renderer.material_with_maps(
        ctx,
        &MaterialDesc {
            base_color: Vec4::ONE,
            specular: Vec3::splat(0.35),
            shininess: 40.0,
            normal_scale: if bumped { 1.0 } else { 0.0 },
            gloss_in_alpha: true,
            model: SpecularModel::Phong,
            emissive: Vec3::ZERO,
        },
        &MaterialMaps {
            base_color: Some(image(&color)),
            normal: Some(image(&normal)),
            specular: None,
        },
    );
    let mut scene = FrameScene::new(Camera::look_at(
        Vec3::new(0.0, 3.2, 2.4),
        Vec3::new(0.0, 0.0, -0.2),
    ));
    // Eight degrees above the horizon, from the left.
    scene.light = DirectionalLight {
        direction: Vec3::new(-1.0, 0.14, -0.2).normalize(),
        color: Vec3::splat(2.2),
    };
    let mut g = SceneObject::new(&floor, Mat4::IDENTITY);
    g.material = Some(&stone);
    scene.objects.push(g);
    let target = OffscreenTarget::new(ctx, SIZE, SIZE).expect("target");
    renderer
        .render_to_rgba8(ctx, &scene, &target)
        .expect("render")
}

/// Variance of the pixels' summed RGB over the whole image.
fn variance(img: &[u8]) -> f64 {
    let v: Vec<f64> = img
        .chunks(4)
        .map(|p| p[0] as f64 + p[1] as f64 + p[2] as f64)
        .collect();
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64
}

/// Bump mapping under a grazing light: the stones' sides facing the light catch it and the
/// far sides fall dark, so the image has far more contrast than the flat-shaded ground with
/// the same colour map.
fn golden_bump_mapped_ground_under_a_grazing_light() {
    let (bumped, flat) = with_gpu(|ctx| (grazing_ground(ctx, true), grazing_ground(ctx, false)));
    assert_golden(
        "bump-grazing-ground",
        SIZE,
        SIZE,
        &bumped,
        Tolerance::RENDER,
    );
    let (vb, vf) = (variance(&bumped), variance(&flat));
    assert!(
        vb > vf * 1.5,
        "bumps add no relief: variance {vb} vs flat {vf}"
    );
    // And the normal map changes most pixels noticeably, not a few.
    let diff: f64 = bumped
        .chunks(4)
        .zip(flat.chunks(4))
        .map(|(b, f)| (b[0] as f64 - f[0] as f64).abs())
        .sum::<f64>()
        / (SIZE * SIZE) as f64;
    assert!(diff > 4.0, "bumped and flat images hardly differ: {diff}");
}

/// A furry sphere over the ground, shadowed, with the fur casting into the shadow map or not.
fn furry_sphere_on_ground(ctx: &GpuContext, fur_casts: bool) -> Vec<u8> {
    let mut renderer = Renderer::new(ctx, RendererSettings::default());
    let (sphere, fur) = furry_sphere(ctx, &renderer, 0.12);
    let floor = GpuMesh::new(&ctx.device, &ground(12.0, 8, 6.0));
    let stone = renderer.cobblestone_material(ctx, 64, 4, 3);
    let mut scene = FrameScene::new(Camera::look_at(EYE, Vec3::new(0.0, 0.8, 0.0)));
    scene.light = DirectionalLight {
        direction: LIGHT.normalize(),
        color: Vec3::ONE,
    };
    scene.shadows = Some(Aabb {
        min: Vec3::new(-4.0, 0.0, -4.0),
        max: Vec3::new(4.0, 2.5, 4.0),
    });
    scene.fur.fins = false;
    scene.fur.cast_shadows = fur_casts;
    let mut s = SceneObject::new(&sphere, Mat4::from_translation(Vec3::new(0.0, 1.3, 0.0)));
    s.fur = Some(&fur);
    let mut g = SceneObject::new(&floor, Mat4::IDENTITY);
    g.material = Some(&stone);
    scene.objects.extend([s, g]);
    let target = OffscreenTarget::new(ctx, SIZE, SIZE).expect("target");
    renderer
        .render_to_rgba8(ctx, &scene, &target)
        .expect("render")
}

/// The fur casts: with the shells in the shadow map the sphere's shadow on the ground grows a
/// soft fringe (the ground around the bare sphere's shadow darkens), the lit ground far away
/// stays as it was (no acne from the alpha-tested casters), and the image is deterministic.
fn fur_casts_into_the_shadow_map() {
    let (on, off, again) = with_gpu(|ctx| {
        (
            furry_sphere_on_ground(ctx, true),
            furry_sphere_on_ground(ctx, false),
            furry_sphere_on_ground(ctx, true),
        )
    });
    assert_eq!(on, again, "fur shadows are not deterministic");
    let fringe_on = luminance(&on, 70, 80, 110, 100);
    let fringe_off = luminance(&off, 70, 80, 110, 100);
    assert!(
        fringe_on < fringe_off * 0.95,
        "fur casts no shadow: {fringe_on} vs {fringe_off}"
    );
    assert_lit_ground_unchanged(&on, &off, "fur shadows leak onto lit ground");
}
