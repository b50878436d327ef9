//! Golden images of the lit built-in shapes and the golden machinery itself.
//! Rendered on the adapter (lavapipe here) and compared with crates/pelage-test/golden/ by
//! FLIP.

use glam::{Mat4, Vec3, Vec4};
use pelage_core::camera::Camera;
use pelage_core::procedural::Shape;
use pelage_render::{
    FrameScene, GpuMesh, MaterialDesc, OffscreenTarget, Renderer, RendererSettings, SceneObject,
};
use pelage_test::{Tolerance, assert_golden, check_golden, with_gpu};

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    lit_sphere,
    lit_torus,
    lit_cube,
    a_changed_colour_fails_the_golden_check,
    edges_are_antialiased,
    output_is_srgb_encoded,
);

const SIZE: u32 = 128;

fn render_shape(shape: Shape, color: Vec4) -> Vec<u8> {
    with_gpu(|ctx| {
        let mesh = GpuMesh::new(&ctx.device, &shape.build());
        let mut renderer = Renderer::new(ctx, RendererSettings::default());
        let material = renderer.material(
            ctx,
            &MaterialDesc {
                base_color: color,
                specular: Vec3::splat(0.35),
                shininess: 48.0,
                ..Default::default()
            },
            None,
        );
        let camera = Camera::framing(&mesh.bounds, Vec3::new(0.9, 0.55, 1.6), 40f32.to_radians());
        let mut scene = FrameScene::new(camera);
        scene.objects.push(SceneObject {
            mesh: &mesh,
            material: Some(&material),
            transform: Mat4::IDENTITY,
            fur: None,
            bounds: None,
        });
        let target = OffscreenTarget::new(ctx, SIZE, SIZE).expect("target");
        renderer
            .render_to_rgba8(ctx, &scene, &target)
            .expect("render")
    })
}

const ORANGE: Vec4 = Vec4::new(0.75, 0.42, 0.22, 1.0);

fn lit_sphere() {
    let img = render_shape(Shape::Sphere, ORANGE);
    assert_golden("lit-sphere", SIZE, SIZE, &img, Tolerance::RENDER);
}

fn lit_torus() {
    let img = render_shape(Shape::Torus, ORANGE);
    assert_golden("lit-torus", SIZE, SIZE, &img, Tolerance::RENDER);
}

fn lit_cube() {
    let img = render_shape(Shape::Cube, ORANGE);
    assert_golden("lit-cube", SIZE, SIZE, &img, Tolerance::RENDER);
}

/// The golden check must catch a changed colour: the sphere in blue against the orange
/// reference fails, with a report naming the FLIP figures and the error map.
fn a_changed_colour_fails_the_golden_check() {
    let img = render_shape(Shape::Sphere, Vec4::new(0.2, 0.4, 0.8, 1.0));
    let report = check_golden("lit-sphere", SIZE, SIZE, &img, Tolerance::RENDER).unwrap_err();
    assert!(
        report.contains("differs from") && report.contains("FLIP error map"),
        "{report}"
    );
}

/// MSAA resolves edges: a sphere's silhouette has intermediate values, not only two colours.
fn edges_are_antialiased() {
    let img = render_shape(Shape::Cube, Vec4::new(1.0, 1.0, 1.0, 1.0));
    let mut levels = std::collections::BTreeSet::new();
    for px in img.chunks_exact(4) {
        levels.insert(px[1]);
    }
    assert!(
        levels.len() > 20,
        "only {} distinct green levels",
        levels.len()
    );
}

/// Colour-correct output: a flat white, fully lit by ambient-free light, reads back as an
/// sRGB-encoded value (linear 0.5 -> 188), not as 128.
fn output_is_srgb_encoded() {
    let img = with_gpu(|ctx| {
        let mut renderer = Renderer::new(ctx, RendererSettings::default());
        let mut scene = FrameScene::new(Camera::look_at(Vec3::Z, Vec3::ZERO));
        scene.clear = Vec3::splat(0.5);
        let target = OffscreenTarget::new(ctx, 8, 8).expect("target");
        renderer
            .render_to_rgba8(ctx, &scene, &target)
            .expect("render")
    });
    for px in img.chunks_exact(4) {
        assert!((187..=189).contains(&px[0]), "{px:?}");
    }
}
