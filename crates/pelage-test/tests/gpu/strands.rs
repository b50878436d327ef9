//! Strand fur on the GPU: goldens of strands on the furry sphere and the running Fox; the
//! strands' roots are the skinned surface's points (against CPU skinning); and a camera dolly
//! through the hybrid's cross-fade band changes the fur's mean colour no more from frame to frame
//! than shells alone do (a hard switch at the same distance does: the test can fail).

use glam::{Mat4, Vec3};
use pelage_asset::gltf::{ImportOptions, import};
use pelage_core::camera::Camera;
use pelage_core::fur::strands;
use pelage_core::fur_look::FurLook;
use pelage_core::procedural::Shape;
use pelage_render::{
    FrameScene, GpuContext, GpuFur, GpuFurTextures, GpuMesh, GpuModel, MaterialDesc,
    OffscreenTarget, Renderer, RendererSettings, SceneObject, posed_bounds,
};
use pelage_test::{Tolerance, assert_golden, gltf_assets, shared_fur_bake, with_gpu};

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    golden_strands_on_the_sphere,
    golden_strands_on_the_running_fox,
    strand_roots_follow_the_skinned_surface,
    a_dolly_through_the_hybrid_band_does_not_pop,
    a_dolly_with_the_shell_level_of_detail_stays_close_and_smooth,
);

const SIZE: u32 = 128;

fn look(strands: u32, fade: (f32, f32)) -> FurLook {
    FurLook {
        // Every shell: these images test the technique; the level of detail has its own tests.
        shell_lod: 0.0,
        shells: 8,
        tiling: 2.0,
        length: 0.06,
        strands,
        strand_segments: 4,
        strand_fade_start: fade.0,
        strand_fade_end: fade.1,
        ..Default::default()
    }
}

/// The furry sphere with `look`, seen from `distance` bounds diagonals along `view`.
fn sphere(ctx: &GpuContext, look: &FurLook, view: Vec3, distance: f32) -> Vec<u8> {
    let mesh = Shape::Sphere.build();
    let gpu = GpuMesh::new(&ctx.device, &mesh);
    let mut renderer = Renderer::new(ctx, RendererSettings::default());
    let bake = shared_fur_bake();
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, bake);
    let length = look.length * gpu.bounds.diagonal();
    let tip = Vec3::from(bake.params.tip_color).extend(1.0);
    let mut fur = GpuFur::new(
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
    );
    if look.strands > 0 {
        let s = strands::grow(&mesh, &bake.params, look.strands, look.strand_segments, 5)
            .expect("strands");
        fur.set_strands(&ctx.device, &renderer.layouts, &mesh, Some(&s));
    }
    let material = renderer.material(
        ctx,
        &MaterialDesc {
            base_color: Vec3::from(bake.params.root_color).extend(1.0),
            ..Default::default()
        },
        None,
    );
    let eye = gpu.bounds.center() + view.normalize() * gpu.bounds.diagonal() * distance;
    let mut scene = FrameScene::new(Camera::look_at(eye, gpu.bounds.center()));
    scene.objects.push(SceneObject {
        mesh: &gpu,
        material: Some(&material),
        transform: Mat4::IDENTITY,
        fur: Some(&fur),
        bounds: None,
    });
    let target = OffscreenTarget::new(ctx, SIZE, SIZE).expect("target");
    renderer
        .render_to_rgba8(ctx, &scene, &target)
        .expect("render")
}

fn golden_strands_on_the_sphere() {
    let img = with_gpu(|ctx| sphere(ctx, &look(6000, (0.0, 0.0)), Vec3::new(0.9, 0.55, 1.6), 1.2));
    assert_golden("strands-sphere", SIZE, SIZE, &img, Tolerance::RENDER);
}

struct Fox {
    model: pelage_core::model::Model,
    gpu: GpuModel,
    renderer: Renderer,
    look: FurLook,
}

/// The Fox running at `t` with strands drawn everywhere.
fn fox(ctx: &GpuContext, t: f32) -> Fox {
    let model = import(
        &gltf_assets().join("Fox/Fox.glb"),
        &ImportOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let renderer = Renderer::new(ctx, RendererSettings::default());
    let mut gpu = GpuModel::new(ctx, &renderer, &model, true);
    let pose = model.pose(Some(2), t);
    let bounds = posed_bounds(&model, &pose);
    let bake = shared_fur_bake();
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, bake);
    let look = FurLook {
        length: 0.03,
        tiling: 3.0,
        ..look(8000, (0.0, 0.0))
    };
    gpu.add_fur(
        ctx,
        &renderer,
        &model,
        &textures,
        &look,
        look.length * bounds.diagonal(),
    );
    gpu.grow_strands(ctx, &renderer, &model, &bake.params, look.strands, 4)
        .expect("strands");
    gpu.update(ctx, &model, &pose);
    Fox {
        model,
        gpu,
        renderer,
        look,
    }
}

fn draw_fox(ctx: &GpuContext, fox: &mut Fox, t: f32, size: u32) -> Vec<u8> {
    let bounds = posed_bounds(&fox.model, &fox.model.pose(Some(2), t));
    let camera = Camera::framing(&bounds, Vec3::new(1.0, 0.3, 0.6), 40f32.to_radians()).zoomed(1.8);
    let mut scene = FrameScene::new(camera);
    fox.gpu.add_to(&mut scene, true);
    let target = OffscreenTarget::new(ctx, size, size).expect("target");
    fox.renderer
        .render_to_rgba8(ctx, &scene, &target)
        .expect("render")
}

fn golden_strands_on_the_running_fox() {
    let img = with_gpu(|ctx| {
        let mut f = fox(ctx, 0.6);
        draw_fox(ctx, &mut f, 0.6, 160)
    });
    // Strands are alpha-to-coverage: the frame stays opaque where they are drawn.
    let see_through = img.chunks(4).filter(|p| p[3] != 255).count();
    assert_eq!(see_through, 0, "pixels with alpha under 1");
    assert_golden("strands-fox-run-0.6", 160, 160, &img, Tolerance::RENDER);
}

/// Every drawn strand's root is the skinned surface's point at its triangle and barycentric
/// coordinates: the GPU's (read back from the strands' compute step) against CPU skinning.
fn strand_roots_follow_the_skinned_surface() {
    with_gpu(|ctx| {
        for t in [0.2f32, 0.7] {
            let mut f = fox(ctx, t);
            draw_fox(ctx, &mut f, t, 96);
            let part = &f.gpu.parts[0];
            let gpu_roots = (part.fur.as_ref().and_then(|x| x.strands.as_ref()))
                .expect("strands")
                .read_roots(ctx)
                .expect("read back");
            // The same strands on the CPU: GpuModel::grow_strands' seed for this part.
            let mesh = &f.model.meshes[part.mesh_index].primitives[part.primitive].mesh;
            let bake = shared_fur_bake();
            let seed = bake.params.seed ^ ((part.node as u64) << 32);
            let cpu = strands::grow(mesh, &bake.params, f.look.strands, 4, seed).expect("grow");
            let pose = f.model.pose(Some(2), t);
            let skinned = &f.model.pose_node(part.node, &f.model.evaluate(&pose))[part.primitive];
            let scale = posed_bounds(&f.model, &pose).diagonal();
            let (mut drawn, mut worst) = (0, 0.0f32);
            for (g, r) in gpu_roots.iter().zip(&cpu.roots) {
                let Some(g) = g else { continue };
                let t3 = r.triangle as usize * 3;
                let p = |k: usize| skinned.positions[mesh.indices[t3 + k] as usize];
                let w = [1.0 - r.bary[0] - r.bary[1], r.bary[0], r.bary[1]];
                let want = p(0) * w[0] + p(1) * w[1] + p(2) * w[2];
                worst = worst.max((*g - want).length() / scale);
                drawn += 1;
            }
            eprintln!(
                "t = {t}: {drawn} of {} strands drawn, roots within {worst:e} of the size",
                cpu.len()
            );
            assert!(drawn > cpu.len() / 10, "only {drawn} strands drawn");
            assert!(
                worst < 1e-4,
                "a root is {worst} of the size off the surface"
            );
        }
    });
}

/// Mean colour of an RGBA8 image.
fn mean(img: &[u8]) -> [f64; 3] {
    let n = (img.len() / 4) as f64;
    let mut m = [0.0; 3];
    for p in img.chunks(4) {
        for c in 0..3 {
            m[c] += f64::from(p[c]) / n;
        }
    }
    m
}

/// The mean colour of each frame of a dolly from four bounds diagonals away to 0.8 of one (16
/// frames, each 10 % nearer), the sphere's silhouette in view throughout.
fn dolly(ctx: &GpuContext, look: &FurLook) -> Vec<[f64; 3]> {
    (0..16)
        .map(|i| {
            let d = 4.0 * 0.9f32.powi(i);
            mean(&sphere(ctx, look, Vec3::new(0.9, 0.55, 1.6), d))
        })
        .collect()
}

/// The largest frame-to-frame change of how far `with` differs from `shells` in mean colour:
/// the camera's own motion changes both alike and cancels out; a pop does not.
fn largest_jump(with: &[[f64; 3]], shells: &[[f64; 3]]) -> f64 {
    let diff: Vec<[f64; 3]> = (with.iter().zip(shells))
        .map(|(a, b)| [a[0] - b[0], a[1] - b[1], a[2] - b[2]])
        .collect();
    (diff.windows(2))
        .map(|w| {
            (0..3)
                .map(|c| (w[1][c] - w[0][c]).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// Through the cross-fade band (6 to 18 pixels of fur here, crossed in about ten frames) the
/// strands come in with no step beyond a small share of what they change in all; a hard switch
/// at 12 pixels steps by all of it.
fn a_dolly_through_the_hybrid_band_does_not_pop() {
    with_gpu(|ctx| {
        let shells = dolly(ctx, &look(0, (6.0, 18.0)));
        let hybrid = dolly(ctx, &look(6000, (6.0, 18.0)));
        let switch = dolly(ctx, &look(6000, (12.0, 12.0)));
        // How much the strands change the frame at most (the end of the dolly need not be it:
        // they lighten some pixels and, replacing the outer shells, darken others).
        let total = (hybrid.iter().zip(&shells))
            .flat_map(|(a, b)| (0..3).map(move |c| (a[c] - b[c]).abs()))
            .fold(0.0, f64::max);
        let series: Vec<String> = (hybrid.iter().zip(&switch).zip(&shells))
            .map(|((h, w), s)| format!("{:+.2}/{:+.2}", h[1] - s[1], w[1] - s[1]))
            .collect();
        eprintln!(
            "green difference from shells, hybrid/switch, far to near: {}",
            series.join(" ")
        );
        let (h, s) = (
            largest_jump(&hybrid, &shells),
            largest_jump(&switch, &shells),
        );
        eprintln!(
            "strands change the mean colour by {total:.3} in all; the largest step between frames: hybrid {h:.3}, hard switch {s:.3}"
        );
        assert!(total > 0.5, "the strands hardly show: {total}");
        assert!(h < 0.5 * total, "hybrid steps by {h} of {total}");
        assert!(
            s > 0.9 * total,
            "the hard switch stepped by only {s} of {total}"
        );
    });
}

/// The shells' level of detail (`shell_lod`: a shell per pixel of fur, 32 shells at most, at
/// least `MIN_LOD_SHELLS`) on the same dolly: far away it draws 8 to 16 shells, each standing
/// for those it replaces, and the mean colour stays near that of all 32 shells, with no step
/// between frames beyond a share of that small difference.
fn a_dolly_with_the_shell_level_of_detail_stays_close_and_smooth() {
    let full = FurLook {
        shells: 32,
        ..look(0, (6.0, 18.0))
    };
    let lod = FurLook {
        shell_lod: 1.0,
        ..full.clone()
    };
    // The fur's length on screen over the dolly, as the renderer measures it, spans levels.
    let (all, fewer) = with_gpu(|ctx| (dolly(ctx, &full), dolly(ctx, &lod)));
    let diff: Vec<f64> = (all.iter().zip(&fewer))
        .map(|(a, b)| (0..3).map(|c| (a[c] - b[c]).abs()).fold(0.0, f64::max))
        .collect();
    let jump = largest_jump(&fewer, &all);
    let most = diff.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "mean colour, LOD against 32 shells, far to near: {diff:.3?}; largest step {jump:.3}"
    );
    // The shells drawn over the dolly (the renderer's measure of the fur on screen).
    let drawn: Vec<u32> = (0..16)
        .map(|i| {
            let d = 4.0 * 0.9f32.powi(i);
            let mesh_bounds = Shape::Sphere.build().bounds();
            let diag = mesh_bounds.diagonal();
            let eye = mesh_bounds.center() + Vec3::new(0.9, 0.55, 1.6).normalize() * diag * d;
            let camera = Camera::look_at(eye, mesh_bounds.center());
            let px = pelage_render::fur_pixels(
                &camera.view_projection(1.0),
                &camera.view(),
                lod.length * diag,
                diag * d,
                SIZE,
            );
            lod.shell_lod(px).drawn
        })
        .collect();
    eprintln!("shells drawn, far to near: {drawn:?}");
    assert!(
        drawn[0] <= 8 && drawn[15] >= 16,
        "the dolly does not cross levels: {drawn:?}"
    );
    assert!(most > 0.0, "the level of detail changed nothing");
    assert!(
        most < 1.5,
        "the level of detail moves the mean colour by {most}"
    );
    assert!(jump < 0.5, "a step of {jump} between frames");
}
