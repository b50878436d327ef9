//! GPU compute skinning matches the CPU reference (pelage-core `skinning`) within 1e-5 of the
//! model's size, for Khronos sample characters and for a skin with more joints than any
//! uniform array would hold.

use glam::{Mat4, Quat, Vec3, Vec4};
use pelage_asset::gltf::{ImportOptions, import};
use pelage_core::mesh::Mesh;
use pelage_core::model::Model;
use pelage_core::skinning::{SkinnedVertices, skin};
use pelage_render::{
    FrameScene, GpuMesh, GpuModel, GpuSkin, OffscreenTarget, Renderer, RendererSettings,
};
use pelage_test::{gltf_assets, with_gpu};

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    gpu_skinning_matches_cpu_fox,
    gpu_skinning_matches_cpu_cesium_man,
    gpu_skinning_matches_cpu_rigged_figure,
    gpu_skinning_handles_a_thousand_joints,
);

fn compare(name: &str, cpu: &SkinnedVertices, gpu: &[pelage_render::GpuVertex], scale: f32) {
    assert_eq!(cpu.positions.len(), gpu.len(), "{name}: vertex count");
    let mut worst = 0.0f32;
    for (i, (c, g)) in cpu.positions.iter().zip(gpu).enumerate() {
        let d = (*c - Vec3::from_slice(&g.position[..3])).length();
        worst = worst.max(d);
        assert!(
            d <= 1e-5 * scale,
            "{name}: vertex {i} differs by {d} (scale {scale}): cpu {c} gpu {:?}",
            g.position
        );
        if let Some(n) = cpu.normals.get(i) {
            let gn = Vec3::from_slice(&g.normal[..3]);
            assert!(
                (*n - gn).length() < 1e-4,
                "{name}: normal {i}: cpu {n} gpu {gn}"
            );
        }
        if let Some(t) = cpu.tangents.get(i) {
            let gt = Vec4::from_array(g.tangent);
            assert!(
                (t.truncate() - gt.truncate()).length() < 1e-4 && t.w == gt.w,
                "{name}: tangent {i}"
            );
        }
    }
    eprintln!(
        "{name}: worst position difference {worst:e} ({:e} of the scale)",
        worst / scale
    );
}

fn check_model(file: &str, clip: usize, time: f32) {
    let path = gltf_assets().join(file);
    let model: Model = import(&path, &ImportOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    with_gpu(|ctx| {
        let mut renderer = Renderer::new(ctx, RendererSettings::default());
        let mut gpu = GpuModel::new(ctx, &renderer, &model, false);
        let pose = model.pose(Some(clip), time);
        gpu.update(ctx, &model, &pose);
        let mut scene = FrameScene::new(pelage_core::camera::Camera::look_at(Vec3::Z, Vec3::ZERO));
        gpu.add_to(&mut scene, false);
        let target = OffscreenTarget::new(ctx, 8, 8).expect("target");
        renderer
            .render(ctx, &scene, (&target).into())
            .expect("frame");
        let matrices = model.evaluate(&pose);
        let scale = pelage_render::posed_bounds(&model, &pose).diagonal();
        let mut skinned = 0;
        for part in gpu.parts.iter().filter(|p| p.skin.is_some()) {
            let cpu = &model.pose_node(part.node, &matrices)[part.primitive];
            let read = part.mesh.read_vertices(ctx).expect("read back");
            compare(
                &format!("{file} node {} prim {}", part.node, part.primitive),
                cpu,
                &read,
                scale,
            );
            skinned += 1;
        }
        assert!(skinned > 0, "{file}: nothing skinned");
    });
}

fn gpu_skinning_matches_cpu_fox() {
    check_model("Fox/Fox.glb", 1, 0.4);
}

fn gpu_skinning_matches_cpu_cesium_man() {
    check_model("CesiumMan/CesiumMan.glb", 0, 1.3);
}

fn gpu_skinning_matches_cpu_rigged_figure() {
    check_model("RiggedFigure/RiggedFigure.glb", 0, 0.7);
}

/// 1,000 joints, each moving its own vertex: far past what a uniform array of matrices holds
/// (64 KiB / 64 B = 1,024 at best, 256 on many devices), and still right.
fn gpu_skinning_handles_a_thousand_joints() {
    let n = 1000usize;
    let mut mesh = Mesh::default();
    let mut joints = Vec::new();
    for i in 0..n {
        let p = Vec3::new(i as f32 * 0.01, (i % 7) as f32 * 0.1, 0.0);
        mesh.positions.push(p);
        mesh.normals.push(Vec3::Y);
        let j = i as u16;
        let k = ((i + 1) % n) as u16;
        mesh.joints.push([j, k, 0, 0]);
        mesh.weights.push([0.7, 0.3, 0.0, 0.0]);
        joints.push(Mat4::from_rotation_translation(
            Quat::from_rotation_z(i as f32 * 0.01),
            Vec3::splat(i as f32 * 0.001),
        ));
    }
    mesh.indices = vec![0, 1, 2];
    with_gpu(|ctx| {
        let renderer = Renderer::new(ctx, RendererSettings::default());
        let gpu_mesh = GpuMesh::new(&ctx.device, &mesh);
        let gpu_skin = GpuSkin::new(
            &ctx.device,
            &renderer.skin_pass().layout,
            &mesh,
            &gpu_mesh.vertices,
            n as u32,
        );
        gpu_skin.update_joints(&ctx.queue, &joints);
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        renderer.skin_pass().record(&mut enc, &[&gpu_skin]);
        ctx.queue.submit([enc.finish()]);
        let read = gpu_mesh.read_vertices(ctx).expect("read back");
        let mut cpu = SkinnedVertices::default();
        skin(&mesh, &joints, &mut cpu);
        compare("1000 joints", &cpu, &read, 10.0);
    });
}
