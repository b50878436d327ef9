//! LinePass: world-space lines are depth-tested against the frame: a line in front of a sphere
//! shows across it, one behind is hidden where the sphere covers it and shows beside it, and a
//! line marked on-top shows through. Plus a golden image of the scene.

use glam::{Mat4, Vec3, Vec4};
use pelage_core::camera::Camera;
use pelage_core::procedural::Shape;
use pelage_render::{
    FrameScene, GpuMesh, LineVertex, MaterialDesc, OffscreenTarget, Renderer, RendererSettings,
    SceneObject,
};
use pelage_test::{Tolerance, assert_golden, with_gpu};

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    lines_are_depth_tested_against_the_scene,
    golden_lines_over_sphere,
);

const SIZE: u32 = 128;
const RED: Vec4 = Vec4::new(1.0, 0.0, 0.0, 1.0);
const GREEN: Vec4 = Vec4::new(0.0, 1.0, 0.0, 1.0);
const BLUE: Vec4 = Vec4::new(0.1, 0.3, 1.0, 1.0);

fn camera() -> Camera {
    Camera::look_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO)
}

/// Lines across the unit sphere: red in front (y = 0.4), green behind (y = -0.4), blue behind
/// but on top (y = 0).
fn lines() -> Vec<LineVertex> {
    vec![
        LineVertex::new(Vec3::new(-3.0, 0.4, 1.5), RED),
        LineVertex::new(Vec3::new(3.0, 0.4, 1.5), RED),
        LineVertex::new(Vec3::new(-3.0, -0.4, -1.5), GREEN),
        LineVertex::new(Vec3::new(3.0, -0.4, -1.5), GREEN),
        LineVertex::on_top(Vec3::new(-3.0, 0.0, -1.5), BLUE),
        LineVertex::on_top(Vec3::new(3.0, 0.0, -1.5), BLUE),
    ]
}

fn render(lines: &[LineVertex]) -> Vec<u8> {
    with_gpu(|ctx| {
        let mesh = GpuMesh::new(&ctx.device, &Shape::Sphere.build());
        let mut renderer = Renderer::new(ctx, RendererSettings::default());
        let gray = renderer.material(
            ctx,
            &MaterialDesc {
                base_color: Vec4::new(0.6, 0.6, 0.6, 1.0),
                ..Default::default()
            },
            None,
        );
        let mut scene = FrameScene::new(camera());
        let mut o = SceneObject::new(&mesh, Mat4::IDENTITY);
        o.material = Some(&gray);
        scene.objects.push(o);
        scene.lines = lines;
        let target = OffscreenTarget::new(ctx, SIZE, SIZE).expect("target");
        renderer
            .render_to_rgba8(ctx, &scene, &target)
            .expect("render")
    })
}

/// Pixel row of a world point's projection.
fn row_of(p: Vec3) -> u32 {
    let clip = camera().view_projection(1.0) * p.extend(1.0);
    let ndc_y = clip.y / clip.w;
    ((0.5 - ndc_y * 0.5) * SIZE as f32).floor() as u32
}

/// The pixel in rows `y-1..=y+1` of column `x` where `channel` leads the others most.
fn best(img: &[u8], x: u32, y: u32, channel: usize) -> i32 {
    (y.saturating_sub(1)..=(y + 1).min(SIZE - 1))
        .map(|y| {
            let p = &img[((y * SIZE + x) * 4) as usize..][..3];
            let c = p[channel] as i32;
            let others = (0..3).filter(|&k| k != channel).map(|k| p[k] as i32).max();
            c - others.unwrap_or(0)
        })
        .max()
        .unwrap_or(i32::MIN)
}

fn lines_are_depth_tested_against_the_scene() {
    let with = render(&lines());
    let without = render(&[]);
    let centre = SIZE / 2;
    let red_row = row_of(Vec3::new(0.0, 0.4, 1.5));
    let green_row = row_of(Vec3::new(0.0, -0.4, -1.5));
    let blue_row = row_of(Vec3::new(0.0, 0.0, -1.5));
    // In front of the sphere: red across its middle.
    assert!(best(&with, centre, red_row, 0) > 80, "red line hidden");
    // Behind: no green over the sphere, green beside it.
    assert!(
        best(&with, centre, green_row, 1) < 0,
        "green line shows through"
    );
    assert!(
        best(&with, 4, green_row, 1) > 80,
        "green line missing beside"
    );
    // On top: blue over the sphere although behind it (a bluish blend at least: the line's
    // light blue over the light grey sphere, partly covering the pixel's samples).
    assert!(best(&with, centre, blue_row, 2) > 40, "on-top line hidden");
    assert!(best(&without, centre, blue_row, 2) < 10);
    // Without lines, none of that colour is there.
    assert!(best(&without, centre, red_row, 0) < 20);
    assert!(best(&without, 4, green_row, 1) < 20);
}

fn golden_lines_over_sphere() {
    let img = render(&lines());
    assert_golden("lines-over-sphere", SIZE, SIZE, &img, Tolerance::RENDER);
}
