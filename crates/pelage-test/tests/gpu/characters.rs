//! Khronos sample characters, skinned on the GPU and rendered without fur at a few times of
//! each clip: they must stay recognisable (golden images).

use glam::Vec3;
use pelage_asset::gltf::{ImportOptions, import};
use pelage_core::camera::Camera;
use pelage_render::{
    FrameScene, GpuModel, OffscreenTarget, Renderer, RendererSettings, posed_bounds,
};
use pelage_test::{Tolerance, assert_golden, gltf_assets, with_gpu};

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    cesium_man_walks,
    rigged_figure_moves,
    fox_survey_walk_and_run,
);

const SIZE: u32 = 128;

fn check(file: &str, name: &str, view: Vec3, times: &[(usize, f32)]) {
    let path = gltf_assets().join(file);
    let model = import(&path, &ImportOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let images = with_gpu(|ctx| {
        let mut renderer = Renderer::new(ctx, RendererSettings::default());
        let mut gpu = GpuModel::new(ctx, &renderer, &model, false);
        let target = OffscreenTarget::new(ctx, SIZE, SIZE).expect("target");
        times
            .iter()
            .map(|&(clip, t)| {
                let pose = model.pose(Some(clip), t);
                gpu.update(ctx, &model, &pose);
                let bounds = posed_bounds(&model, &pose);
                let mut scene =
                    FrameScene::new(Camera::framing(&bounds, view, 40f32.to_radians()).zoomed(1.2));
                gpu.add_to(&mut scene, false);
                renderer
                    .render_to_rgba8(ctx, &scene, &target)
                    .expect("render")
            })
            .collect::<Vec<_>>()
    });
    for (img, (clip, t)) in images.iter().zip(times) {
        assert_golden(
            &format!("{name}-clip{clip}-{t}"),
            SIZE,
            SIZE,
            img,
            Tolerance::RENDER,
        );
    }
}

fn cesium_man_walks() {
    check(
        "CesiumMan/CesiumMan.glb",
        "cesium-man",
        Vec3::new(1.0, 0.3, 1.2),
        &[(0, 0.0), (0, 0.5), (0, 1.25)],
    );
}

fn rigged_figure_moves() {
    check(
        "RiggedFigure/RiggedFigure.glb",
        "rigged-figure",
        Vec3::new(1.0, 0.3, 1.2),
        &[(0, 0.0), (0, 0.6)],
    );
}

fn fox_survey_walk_and_run() {
    check(
        "Fox/Fox.glb",
        "fox",
        Vec3::new(1.0, 0.3, 0.6),
        &[(0, 1.0), (1, 0.3), (2, 0.5)],
    );
}
