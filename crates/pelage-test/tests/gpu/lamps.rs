//! Lamps: a spot light as the key light (its perspective shadow map on the ground and through
//! the fur), unshadowed point and spot lamps beside it, and emissive surfaces.

use glam::{Mat4, Vec3, Vec4};
use pelage_core::camera::{Camera, DirectionalLight, SpotLight};
use pelage_core::mesh::Aabb;
use pelage_core::procedural::{Shape, ground};
use pelage_render::{
    FrameScene, GpuContext, GpuMesh, MaterialDesc, OffscreenTarget, Renderer, RendererSettings,
    SceneObject,
};
use pelage_test::{Tolerance, assert_golden, with_gpu};

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    golden_a_spot_lamp_lights_and_shadows_fur,
    a_spot_lamp_lights_a_pool_and_casts_away_from_itself,
    an_unshadowed_lamp_adds_its_colour_and_an_emissive_surface_glows,
);

const SIZE: u32 = 128;
const EYE: Vec3 = Vec3::new(0.0, 3.0, 6.0);
const LOOK_AT: Vec3 = Vec3::new(0.0, 0.8, 0.0);
/// Where the emissive cube stands (it is half a unit wide).
const CUBE: Vec3 = Vec3::new(-1.3, 0.25, 1.8);

/// The pixel `p` projects to.
fn pixel(p: Vec3) -> (u32, u32) {
    let c = Camera::look_at(EYE, LOOK_AT)
        .view_projection(1.0)
        .project_point3(p);
    (
        ((c.x * 0.5 + 0.5) * SIZE as f32) as u32,
        ((0.5 - c.y * 0.5) * SIZE as f32) as u32,
    )
}

/// The key lamp: above and to the right (+x) of the sphere, pointing at its foot.
fn key_lamp() -> SpotLight {
    let position = Vec3::new(2.2, 4.0, 0.5);
    SpotLight {
        position,
        direction: (Vec3::new(0.0, 0.0, 0.0) - position).normalize(),
        color: Vec3::new(1.0, 0.8, 0.6) * 18.0,
        range: 9.0,
        inner: 15f32.to_radians(),
        outer: 30f32.to_radians(),
    }
}

struct Lamps {
    key: Option<SpotLight>,
    others: Vec<SpotLight>,
    shadows: bool,
    fur: bool,
    sphere: bool,
    glow: Vec3,
}

/// A sphere (furry or not) above the ground under a dim blue moon and `lamps`, and a small cube
/// with `glow` emission at the left.
fn lamp_scene(ctx: &GpuContext, lamps: &Lamps) -> Vec<u8> {
    let mut renderer = Renderer::new(ctx, RendererSettings::default());
    let (sphere, fur) = crate::scene::furry_sphere(ctx, &renderer, 0.1);
    let floor = GpuMesh::new(&ctx.device, &ground(12.0, 8, 6.0));
    let cube = GpuMesh::new(&ctx.device, &Shape::Cube.build());
    let plain = renderer.material(
        ctx,
        &MaterialDesc {
            base_color: Vec4::new(0.7, 0.7, 0.7, 1.0),
            specular: Vec3::splat(0.1),
            ..Default::default()
        },
        None,
    );
    let glowing = renderer.material(
        ctx,
        &MaterialDesc {
            base_color: Vec4::new(0.0, 0.0, 0.0, 1.0),
            specular: Vec3::ZERO,
            emissive: lamps.glow,
            ..Default::default()
        },
        None,
    );
    let mut scene = FrameScene::new(Camera::look_at(EYE, LOOK_AT));
    scene.light = DirectionalLight {
        direction: Vec3::new(-0.3, 0.5, -0.8).normalize(),
        color: Vec3::new(0.03, 0.04, 0.08),
    };
    scene.sky = Vec3::new(0.02, 0.025, 0.04);
    scene.ground = Vec3::splat(0.01);
    scene.key_lamp = lamps.key;
    scene.lamps = lamps.others.clone();
    if lamps.shadows {
        scene.shadows = Some(Aabb {
            min: Vec3::new(-3.0, 0.0, -3.0),
            max: Vec3::new(3.0, 2.5, 3.0),
        });
    }
    scene.fur.fins = false;
    let mut g = SceneObject::new(&floor, Mat4::IDENTITY);
    g.material = Some(&plain);
    scene.objects.push(g);
    if lamps.sphere {
        let mut s = SceneObject::new(&sphere, Mat4::from_translation(Vec3::new(0.0, 1.3, 0.0)));
        s.material = Some(&plain);
        if lamps.fur {
            s.fur = Some(&fur);
        }
        scene.objects.push(s);
    }
    let mut c = SceneObject::new(
        &cube,
        Mat4::from_scale_rotation_translation(Vec3::splat(0.5), glam::Quat::IDENTITY, CUBE),
    );
    c.material = Some(&glowing);
    scene.objects.push(c);
    let target = OffscreenTarget::new(ctx, SIZE, SIZE).expect("target");
    renderer
        .render_to_rgba8(ctx, &scene, &target)
        .expect("render")
}

fn luminance(img: &[u8], x0: u32, y0: u32, x1: u32, y1: u32) -> [f64; 3] {
    let mut sum = [0.0; 3];
    let mut n = 0.0;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = &img[((y * SIZE + x) * 4) as usize..][..3];
            for k in 0..3 {
                sum[k] += p[k] as f64;
            }
            n += 1.0;
        }
    }
    sum.map(|s| s / n)
}

fn total(c: [f64; 3]) -> f64 {
    c.iter().sum()
}

fn golden_a_spot_lamp_lights_and_shadows_fur() {
    let img = with_gpu(|ctx| {
        lamp_scene(
            ctx,
            &Lamps {
                key: Some(key_lamp()),
                others: vec![SpotLight::point(
                    Vec3::new(-2.0, 1.5, 1.5),
                    Vec3::new(0.2, 0.35, 1.0) * 2.0,
                    6.0,
                )],
                shadows: true,
                fur: true,
                sphere: true,
                glow: Vec3::new(1.0, 0.7, 0.3),
            },
        )
    });
    assert_golden("lamp-lit-fur", SIZE, SIZE, &img, Tolerance::RENDER);
}

/// The spot lamp at the right lights a pool on the ground round the sphere's foot and the
/// ground outside its cone stays dark (under half as bright in sRGB, a fifth of the light); the sphere's shadow falls to the left of it (away from
/// the lamp), where the ground is darker with shadows on than off, while the pool on the lamp's
/// side of the sphere is the same either way.
fn a_spot_lamp_lights_a_pool_and_casts_away_from_itself() {
    let lamps = |shadows: bool| Lamps {
        key: Some(key_lamp()),
        others: Vec::new(),
        shadows,
        fur: false,
        sphere: true,
        glow: Vec3::ZERO,
    };
    let (on, off) = with_gpu(|ctx| {
        (
            lamp_scene(ctx, &lamps(true)),
            lamp_scene(ctx, &lamps(false)),
        )
    });
    // Ground in the pool right of the sphere's foot, and far at the bottom left, outside the cone.
    let pool = total(luminance(&off, 84, 92, 100, 104));
    let outside = total(luminance(&off, 2, 118, 14, 126));
    assert!(
        pool > 2.0 * outside,
        "no pool: {pool} against {outside} outside the cone"
    );
    // Left of the sphere's foot: in its shadow.
    let shade_on = total(luminance(&on, 30, 84, 46, 96));
    let shade_off = total(luminance(&off, 30, 84, 46, 96));
    assert!(
        shade_on < 0.7 * shade_off,
        "no shadow away from the lamp: {shade_on} against {shade_off}"
    );
    let pool_on = total(luminance(&on, 84, 92, 100, 104));
    assert!(
        (pool_on - pool).abs() < 0.05 * pool,
        "the lit pool changed: {pool_on} against {pool}"
    );
}

/// A blue point lamp, unshadowed, turns the ground near it blue; without it that ground is
/// much darker; an emissive cube is as bright as its emission whatever lights it.
fn an_unshadowed_lamp_adds_its_colour_and_an_emissive_surface_glows() {
    let lamps = |blue: bool| Lamps {
        key: None,
        others: if blue {
            vec![SpotLight::point(
                Vec3::new(1.5, 0.8, 2.0),
                Vec3::new(0.1, 0.3, 1.0) * 2.0,
                5.0,
            )]
        } else {
            Vec::new()
        },
        shadows: false,
        fur: false,
        sphere: false,
        glow: Vec3::new(1.0, 0.5, 0.25),
    };
    let (lit, dark) = with_gpu(|ctx| {
        (
            lamp_scene(ctx, &lamps(true)),
            lamp_scene(ctx, &lamps(false)),
        )
    });
    // The ground under the lamp (right of centre, lower half).
    let near = luminance(&lit, 80, 96, 96, 110);
    let without = luminance(&dark, 80, 96, 96, 110);
    assert!(
        near[2] > near[0] * 2.0 && near[2] > 60.0,
        "not blue: {near:?}"
    );
    // (In sRGB: half the value is about a fifth of the light.)
    assert!(
        total(without) < 0.5 * total(near),
        "{without:?} against {near:?}"
    );
    // The emissive cube (at the left) is orange in both, as bright in both.
    let (x, y) = pixel(CUBE + Vec3::Z * 0.25);
    let a = luminance(&lit, x - 2, y - 2, x + 2, y + 2);
    let b = luminance(&dark, x - 2, y - 2, x + 2, y + 2);
    assert!(
        a[0] > 150.0 && a[0] > 1.5 * a[2],
        "the cube does not glow: {a:?}"
    );
    assert!(
        (total(a) - total(b)).abs() < 0.05 * total(a),
        "{a:?} against {b:?}"
    );
}
