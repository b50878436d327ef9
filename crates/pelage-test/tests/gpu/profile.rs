//! Frame profiling (`Renderer::set_profiling`): the fur fragment counts are plausible (none
//! without fur, about twice as many with twice the shells, bounded by shells x pixels),
//! per-pass GPU times are present where the device has timestamp queries, and profiling does
//! not change the image. No assertion is made on how long anything takes.

use glam::Vec3;
use pelage_asset::gltf::{ImportOptions, import};
use pelage_core::camera::Camera;
use pelage_core::fur_look::FurLook;
use pelage_render::{
    FrameProfile, FrameScene, GpuContext, GpuFurTextures, GpuModel, OffscreenTarget,
    ProfileSupport, Renderer, RendererSettings, posed_bounds,
};
use pelage_test::{gltf_assets, small_fur_bake, with_gpu};

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    fur_fragment_counts_are_plausible_and_profiling_keeps_the_image,
);

const SIZE: u32 = 96;

/// The furry Fox walking, drawn with `shells` shells (fur off with `fur` false), profiled or
/// not: the image and the profile.
fn profiled_fox(
    ctx: &GpuContext,
    frames: &[(bool, u32, bool)],
) -> Vec<(Vec<u8>, Option<FrameProfile>)> {
    let model = import(
        &gltf_assets().join("Fox/Fox.glb"),
        &ImportOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut renderer = Renderer::new(ctx, RendererSettings::default());
    let mut gpu = GpuModel::new(ctx, &renderer, &model, true);
    let pose = model.pose(Some(1), 0.3);
    let bounds = posed_bounds(&model, &pose);
    let bake = small_fur_bake();
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, &bake);
    let look = FurLook {
        // Every shell: these images test the technique; the level of detail has its own tests.
        shell_lod: 0.0,
        shells: 16,
        length: 0.03,
        tiling: 3.0,
        ..Default::default()
    };
    gpu.add_fur(
        ctx,
        &renderer,
        &model,
        &textures,
        &look,
        look.length * bounds.diagonal(),
    );
    let target = OffscreenTarget::new(ctx, SIZE, SIZE).expect("target");
    let camera = Camera::framing(&bounds, Vec3::new(1.0, 0.3, 0.6), 40f32.to_radians());
    let mut out = Vec::new();
    for &(fur, shells, profiled) in frames {
        for part in &mut gpu.parts {
            if let Some(f) = &mut part.fur {
                let l = FurLook {
                    shells,
                    ..f.look.clone()
                };
                f.set_shells(&ctx.queue, &l);
            }
        }
        renderer.set_profiling(ctx, profiled);
        gpu.update(ctx, &model, &pose);
        let mut scene = FrameScene::new(camera);
        scene.shadows = Some(bounds);
        gpu.add_to(&mut scene, fur);
        renderer
            .render(ctx, &scene, (&target).into())
            .expect("render");
        let profile = renderer.read_profile(ctx).expect("profile");
        out.push((target.read_rgba8(ctx).expect("read"), profile));
    }
    out
}

fn fur_fragment_counts_are_plausible_and_profiling_keeps_the_image() {
    let (features, frames) = with_gpu(|ctx| {
        (
            ProfileSupport::of(ctx),
            profiled_fox(
                ctx,
                &[
                    (true, 16, false),
                    (true, 16, true),
                    (true, 32, true),
                    (false, 16, true),
                ],
            ),
        )
    });
    let [plain, p16, p32, off] = &frames[..] else {
        unreachable!()
    };
    assert!(plain.1.is_none(), "profiling is off by default");
    assert_eq!(plain.0, p16.0, "profiling must not change the image");
    let (a, b, none) = (p16.1.unwrap(), p32.1.unwrap(), off.1.unwrap());

    if features.timestamps {
        for p in [a, b, none] {
            for t in [p.shadow_ms, p.main_ms] {
                assert!(t.is_some_and(f64::is_finite), "{p:?}");
            }
        }
    } else {
        assert_eq!(a.main_ms, None);
    }

    if !features.pipeline_statistics {
        assert_eq!(a.fur_fragments(), None);
        eprintln!("no pipeline-statistics queries on this device: fragment counts not checked");
        return;
    }
    let pixels = (SIZE * SIZE) as u64;
    assert_eq!(
        none.fur_fragments(),
        Some(0),
        "no fur, no fur fragments: {none:?}"
    );
    let (s16, s32) = (a.shell_fragments.unwrap(), b.shell_fragments.unwrap());
    assert!(
        s16 > pixels / 10,
        "the shells cover part of the view: {a:?}"
    );
    // At most twice shells x pixels: the Fox's front faces overlap on screen (legs over the
    // body) and drivers count before the depth test (lavapipe by whole 4x4 blocks).
    assert!(
        s16 <= 2 * 16 * pixels && s32 <= 2 * 32 * pixels,
        "{a:?} {b:?}"
    );
    let ratio = s32 as f64 / s16 as f64;
    assert!(
        (1.7..=2.3).contains(&ratio),
        "32 vs 16 shells: {ratio} ({a:?} {b:?})"
    );
    // The fins are the same in both frames.
    assert_eq!(a.fin_fragments, b.fin_fragments);
    assert!(a.fin_fragments.unwrap() > 0, "{a:?}");
}
