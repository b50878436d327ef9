//! Herds: a copy of a model (`GpuModel::instance`) draws as its original, placed where it is
//! told; the bounds around a posed creature's joints hold its skinned mesh; a `GpuHerd` draws
//! far members at the coarse detail and culls the ones out of view.

use glam::{Mat4, Quat, Vec2, Vec3};
use pelage_core::camera::Camera;
use pelage_core::fur_look::FurLook;
use pelage_core::herd::HerdMember;
use pelage_core::model::Model;
use pelage_render::{
    FrameScene, GpuFurTextures, GpuHerd, GpuModel, HerdVariant, OffscreenTarget, Renderer,
    RendererSettings, posed_bounds,
};
use pelage_test::with_gpu;
use std::sync::OnceLock;

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    a_copy_draws_as_its_original_and_goes_where_it_is_placed,
    bounds_around_the_joints_hold_the_posed_creature,
    a_herd_draws_far_members_coarse_and_culls_those_out_of_view,
);

const SIZE: u32 = 96;

/// The built-in creature at its lowest detail (quick to build and draw), and at its default.
fn creatures() -> &'static (Model, Model) {
    static C: OnceLock<(Model, Model)> = OnceLock::new();
    C.get_or_init(|| {
        let build = |detail| {
            pelage_core::creature::build(&pelage_core::creature::CreatureParams {
                detail,
                ..Default::default()
            })
            .expect("the built-in creature")
        };
        (build(0.25), build(0.5))
    })
}

fn look() -> FurLook {
    FurLook {
        shells: 8,
        ..Default::default()
    }
}

fn a_copy_draws_as_its_original_and_goes_where_it_is_placed() {
    let model = &creatures().0;
    let (original, copy, moved) = with_gpu(|ctx| {
        let renderer = Renderer::new(ctx, RendererSettings::default());
        let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, pelage_test::shared_fur_bake());
        let pose = model.pose(Some(0), 0.4);
        let bounds = posed_bounds(model, &pose);
        let mut gpu = GpuModel::new(ctx, &renderer, model, true);
        gpu.add_fur(
            ctx,
            &renderer,
            model,
            &textures,
            &look(),
            0.03 * bounds.diagonal(),
        );
        let mut twin = gpu.instance(ctx, &renderer, &textures);
        gpu.update(ctx, model, &pose);
        twin.update(ctx, model, &pose);
        let mut renderer = renderer;
        let target = OffscreenTarget::new(ctx, SIZE, SIZE).expect("target");
        let camera = Camera::framing(&bounds, Vec3::new(1.0, 0.3, 0.7), 0.7);
        let mut draw = |m: &GpuModel| {
            let mut scene = FrameScene::new(camera);
            m.add_to(&mut scene, true);
            renderer
                .render(ctx, &scene, (&target).into())
                .expect("render");
            target.read_rgba8(ctx).expect("read")
        };
        let (a, b) = (draw(&gpu), draw(&twin));
        // Placed 3 units along +X and turned a quarter about +Y: its skinned vertices are the
        // original's moved so.
        let place = Mat4::from_rotation_translation(
            Quat::from_rotation_y(std::f32::consts::FRAC_PI_2),
            Vec3::new(3.0, 0.0, 0.0),
        );
        twin.update_placed(ctx, model, &pose, place);
        // Drawing it runs its skinning.
        let mut scene = FrameScene::new(camera);
        twin.add_to(&mut scene, true);
        renderer
            .render(ctx, &scene, (&target).into())
            .expect("render");
        let here = gpu.parts[0].mesh.read_vertices(ctx).expect("read");
        let there = twin.parts[0].mesh.read_vertices(ctx).expect("read");
        let worst = (here.iter().zip(&there))
            .map(|(h, t)| {
                let h = place.transform_point3(Vec3::from_slice(&h.position[..3]));
                h.distance(Vec3::from_slice(&t.position[..3]))
            })
            .fold(0f32, f32::max);
        (a, b, worst / bounds.diagonal())
    });
    let (s, _) = pelage_test::flip_compare(SIZE, SIZE, &original, &copy, 0.99);
    assert!(s.mean < 1e-4, "the copy draws otherwise: {s:?}");
    assert!(
        original.chunks_exact(4).any(|p| p[0] != original[0]),
        "nothing was drawn"
    );
    assert!(moved < 1e-5, "placed vertices off by {moved} of the size");
}

fn bounds_around_the_joints_hold_the_posed_creature() {
    let model = &creatures().1;
    let worst = with_gpu(|ctx| {
        let renderer = Renderer::new(ctx, RendererSettings::default());
        let mut gpu = GpuModel::new(ctx, &renderer, model, true);
        let size = posed_bounds(model, &model.pose(Some(0), 0.0)).diagonal();
        let place =
            Mat4::from_rotation_translation(Quat::from_rotation_y(1.1), Vec3::new(-2.0, 0.0, 5.0));
        let mut worst = f32::MAX;
        for clip in 0..model.clips.len() {
            for k in 0..6 {
                let t = k as f32 * 0.2;
                let pose = model.pose(Some(clip), t);
                gpu.update_placed(ctx, model, &pose, place);
                // The fur grows a few hundredths of the size beyond the skin: the margin must
                // leave room for it.
                let b = gpu.skeleton_bounds(model, 0.25 * size);
                let posed = posed_bounds(model, &pose);
                for corner in 0..8 {
                    let c = Vec3::new(
                        if corner & 1 == 0 {
                            posed.min.x
                        } else {
                            posed.max.x
                        },
                        if corner & 2 == 0 {
                            posed.min.y
                        } else {
                            posed.max.y
                        },
                        if corner & 4 == 0 {
                            posed.min.z
                        } else {
                            posed.max.z
                        },
                    );
                    let p = place.transform_point3(c);
                    // How far inside the bounds the corner of the placed mesh's box is.
                    let inside = (p - b.min).min(b.max - p).min_element();
                    worst = worst.min(inside / size);
                }
            }
        }
        worst
    });
    // Corners of the posed box are no nearer than 3% of the size to the bounds' faces (the fur
    // is 3.5% long on the wolf): the box rotated by the placement is not the mesh, so the
    // corners are a stricter test than the vertices.
    assert!(
        worst > -0.02,
        "the mesh's box reaches {worst} of the size past the bounds"
    );
}

fn a_herd_draws_far_members_coarse_and_culls_those_out_of_view() {
    let (full, coarse) = creatures();
    let (stats, frame, image) = with_gpu(|ctx| {
        let mut renderer = Renderer::new(ctx, RendererSettings::default());
        let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, pelage_test::shared_fur_bake());
        let size = posed_bounds(full, &full.pose(Some(0), 0.0)).diagonal();
        let at = |x: f32, z: f32| HerdMember {
            variant: 0,
            clip: 1,
            phase: 0.3,
            position: Vec2::new(x, z) * size,
            heading: 0.5,
        };
        // In front of the camera near and far, and one behind it.
        let members = [at(0.0, 0.0), at(0.5, -12.0), at(0.0, 6.0)];
        let variants = [HerdVariant { full, coarse }];
        let mut herd = GpuHerd::new(ctx, &renderer, &textures, &look(), &variants, &members);
        // At this image size: the near members are 30-60 px, the far one 8.
        herd.coarse_below = 20.0;
        let camera = Camera::look_at(
            Vec3::new(0.0, 0.4, 2.0) * size,
            Vec3::new(0.0, 0.3, -1.0) * size,
        );
        let stats = herd.update(ctx, &camera, SIZE, 0.5, herd.len());
        let mut scene = FrameScene::new(Camera {
            far: 40.0 * size,
            ..camera
        });
        herd.add_to(&mut scene, true, herd.len());
        let target = OffscreenTarget::new(ctx, SIZE, SIZE).expect("target");
        let frame = renderer
            .render(ctx, &scene, (&target).into())
            .expect("render");
        (stats, frame, target.read_rgba8(ctx).expect("read"))
    });
    assert_eq!(
        (stats.full, stats.coarse),
        (2, 1),
        "near and behind full, far coarse"
    );
    // Each creature is two objects: its skin and its bare eyes and nose.
    assert_eq!(
        frame.culled, 2,
        "the member behind the camera is culled: {frame:?}"
    );
    assert_eq!(frame.drawn, 4, "{frame:?}");
    assert!(
        image.chunks_exact(4).any(|p| p[0] != image[0]),
        "nothing was drawn"
    );
}
