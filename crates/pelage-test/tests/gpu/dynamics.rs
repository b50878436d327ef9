//! The GPU fur simulation (DynamicsPass) against its CPU reference (pelage-core `dynamics`):
//! the Fox running in a gusty wind for 300 frames, both stepped from the same skinned
//! vertices, agree within a small fraction of a hair's length; no GPU tip goes below its skin;
//! the same frames give the same bytes; and moving fur draws differently from frozen fur.

use glam::Vec3;
use pelage_asset::gltf::{ImportOptions, import};
use pelage_core::dynamics::{CpuFurSim, FurDynamics, HairInput, hair_input};
use pelage_core::fur_look::FurLook;
use pelage_core::model::Model;
use pelage_render::{
    FrameScene, GpuContext, GpuFurTextures, GpuModel, OffscreenTarget, Renderer, RendererSettings,
    posed_bounds,
};
use pelage_test::{gltf_assets, shared_fur_bake, with_gpu};

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    gpu_dynamics_matches_the_cpu_reference_over_300_frames,
    gpu_dynamics_is_deterministic_and_moves_the_drawn_fur,
    gpu_dynamics_survives_extreme_parameters_and_jumps,
);

/// Fur length as a fraction of the Fox's size (its preset's).
const LENGTH: f32 = 0.025;

fn params() -> FurDynamics {
    FurDynamics {
        enabled: true,
        wind: [3.0, 0.0, -1.5],
        gust: 0.8,
        turbulence: 0.6,
        ..Default::default()
    }
}

struct Furry {
    model: Model,
    gpu: GpuModel,
    renderer: Renderer,
    length: f32,
    units_per_metre: f32,
}

/// The Fox with fur and a simulation of `params`.
fn furry_fox(ctx: &GpuContext, params: &FurDynamics) -> Furry {
    let model = import(
        &gltf_assets().join("Fox/Fox.glb"),
        &ImportOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let renderer = Renderer::new(ctx, RendererSettings::default());
    let mut gpu = GpuModel::new(ctx, &renderer, &model, true);
    let diagonal = posed_bounds(&model, &model.pose(Some(2), 0.0)).diagonal();
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, shared_fur_bake());
    let look = FurLook {
        // Every shell: these images test the technique; the level of detail has its own tests.
        shell_lod: 0.0,
        shells: 8,
        comb: [0.0, -1.0, -0.5],
        comb_strength: 0.35,
        ..FurLook::default()
    };
    let length = LENGTH * diagonal;
    gpu.add_fur(ctx, &renderer, &model, &textures, &look, length);
    let units_per_metre = diagonal / params.body_size;
    gpu.enable_dynamics(ctx, &renderer, params, units_per_metre)
        .expect("valid dynamics");
    Furry {
        model,
        gpu,
        renderer,
        length,
        units_per_metre,
    }
}

impl Furry {
    /// Poses the Fox running at `t`, advances and runs the simulation (no drawing).
    fn step(&mut self, ctx: &GpuContext, t: f32) {
        let clip = Some(2);
        let d = self.model.clips[2].duration();
        self.gpu
            .update(ctx, &self.model, &self.model.pose(clip, t.rem_euclid(d)));
        self.gpu.advance_dynamics(ctx, f64::from(t));
        self.gpu
            .simulate(ctx, &mut self.renderer)
            .expect("simulate");
    }

    /// The simulation's inputs this frame, from the GPU's own skinned vertices.
    fn inputs(&self, ctx: &GpuContext, look: &FurLook) -> Vec<HairInput> {
        let part = &self.gpu.parts[0];
        let vertices = part.mesh.read_vertices(ctx).expect("read back");
        let comb = Vec3::from(look.comb).normalize_or_zero();
        (vertices.iter())
            .map(|v| {
                hair_input(
                    Vec3::from_slice(&v.position[..3]),
                    Vec3::from_slice(&v.normal[..3]),
                    1.0,
                    comb,
                    look.comb_strength,
                    self.length,
                    self.units_per_metre,
                )
            })
            .collect()
    }

    fn tips(&self, ctx: &GpuContext) -> Vec<u8> {
        let fur = self.gpu.parts[0].fur.as_ref().expect("fur");
        pelage_render::read_buffer(ctx, &fur.tips, fur.tips.size()).expect("tips")
    }
}

fn gpu_dynamics_matches_the_cpu_reference_over_300_frames() {
    with_gpu(|ctx| {
        let p = params();
        let mut fox = furry_fox(ctx, &p);
        let look = fox.gpu.parts[0].fur.as_ref().expect("fur").look.clone();
        let n = fox.gpu.parts[0].mesh.vertex_count as usize;
        let mut cpu = CpuFurSim::new(n);
        let mut worst = 0.0f32;
        let mut moved = 0.0f32;
        for f in 0..300 {
            let t = f as f32 / 30.0;
            fox.step(ctx, t);
            let inputs = fox.inputs(ctx, &look);
            cpu.step(&p, f64::from(t), &inputs);
            if f % 60 != 59 {
                continue;
            }
            let sim = fox.gpu.parts[0].sim.as_ref().expect("sim");
            let gpu = sim.read_state(ctx).expect("state");
            for (i, ((g, c), input)) in gpu.iter().zip(&cpu.hairs).zip(&inputs).enumerate() {
                let d = (g.offset() - c.offset()).length() / input.length;
                worst = worst.max(d);
                moved = moved.max(c.offset().length() / input.length);
                assert!(
                    d < 1e-4,
                    "frame {f}, vertex {i}: GPU {} vs CPU {} ({d} lengths)",
                    g.offset(),
                    c.offset()
                );
                // No tip below its skin's tangent plane (less the clearance).
                let q = input.rest_dir * input.length + g.offset();
                assert!(
                    q.dot(input.normal)
                        >= p.clearance.min(input.rest_dir.dot(input.normal)) * input.length
                            - 1e-4 * input.length,
                    "frame {f}, vertex {i}: tip below the skin"
                );
            }
        }
        eprintln!(
            "GPU vs CPU over 300 frames: worst {worst:e} hair lengths (largest offset {moved:.2})"
        );
        assert!(moved > 0.1, "the fur hardly moved: {moved}");
    });
}

/// Renders the Fox at `t` with its fur's current tips.
fn draw(ctx: &GpuContext, fox: &mut Furry, t: f32, target: &OffscreenTarget) -> Vec<u8> {
    let bounds = posed_bounds(&fox.model, &fox.model.pose(Some(2), t));
    let camera = pelage_core::camera::Camera::framing(&bounds, Vec3::new(1.0, 0.3, 0.4), 0.7);
    let mut scene = FrameScene::new(camera);
    fox.gpu.add_to(&mut scene, true);
    // The simulation already ran for this frame: draw without stepping it again.
    scene.fur_sims.clear();
    fox.renderer
        .render_to_rgba8(ctx, &scene, target)
        .expect("frame")
}

fn gpu_dynamics_is_deterministic_and_moves_the_drawn_fur() {
    with_gpu(|ctx| {
        let run = || {
            let mut fox = furry_fox(ctx, &params());
            for f in 0..45 {
                fox.step(ctx, f as f32 / 30.0);
            }
            fox
        };
        let mut a = run();
        let b = run();
        assert_eq!(
            a.tips(ctx),
            b.tips(ctx),
            "the same frames gave different tips"
        );
        // The same pose drawn with the simulated tips and with the tips zeroed differs.
        let target = OffscreenTarget::new(ctx, 96, 96).expect("target");
        let t = 44.0 / 30.0;
        let moving = draw(ctx, &mut a, t, &target);
        let fur = a.gpu.parts[0].fur.as_ref().expect("fur");
        ctx.queue
            .write_buffer(&fur.tips, 0, &vec![0u8; fur.tips.size() as usize]);
        let frozen = draw(ctx, &mut a, t, &target);
        let changed = (moving.chunks(4).zip(frozen.chunks(4)))
            .filter(|(x, y)| (0..3).any(|c| x[c].abs_diff(y[c]) > 8))
            .count();
        assert!(
            changed > 100,
            "moving fur drew like frozen fur ({changed} pixels differ)"
        );
    });
}

/// The stiffest, least damped, heaviest, windiest fur there may be, its clip jumping about in
/// time: every tip stays finite and within two hair lengths of its rest position (no NaN, no
/// runaway), and a jump starts it again settled (no velocity).
fn gpu_dynamics_survives_extreme_parameters_and_jumps() {
    with_gpu(|ctx| {
        for (stiffness, damping) in [(50.0, 0.0), (0.2, 0.0), (0.2, 4.0)] {
            let p = FurDynamics {
                enabled: true,
                stiffness,
                damping,
                gravity: 10.0,
                inertia: 10.0,
                wind: [50.0, -50.0, 50.0],
                gust: 2.0,
                turbulence: 2.0,
                clearance: 0.9,
                ..Default::default()
            };
            let mut fox = furry_fox(ctx, &p);
            let look = fox.gpu.parts[0].fur.as_ref().expect("fur").look.clone();
            let mut t = 0.0f32;
            for f in 0..40 {
                // Every tenth frame jumps ahead (a cut), the rest run at 60 fps.
                t += if f % 10 == 9 { 3.0 } else { 1.0 / 60.0 };
                fox.step(ctx, t);
            }
            let inputs = fox.inputs(ctx, &look);
            let sim = fox.gpu.parts[0].sim.as_ref().expect("sim");
            let state = sim.read_state(ctx).expect("state");
            for (i, (s, input)) in state.iter().zip(&inputs).enumerate() {
                let o = s.offset();
                assert!(
                    o.is_finite() && s.velocity().is_finite(),
                    "{stiffness} Hz: NaN at {i}"
                );
                assert!(
                    o.length() <= 2.0 * input.length * (1.0 + 1e-4),
                    "{stiffness} Hz: vertex {i} ran away: {o}"
                );
            }
            // A jump now: settled, at rest.
            fox.step(ctx, t + 5.0);
            let sim = fox.gpu.parts[0].sim.as_ref().expect("sim");
            let state = sim.read_state(ctx).expect("state");
            assert!(
                state.iter().all(|s| s.velocity().length() == 0.0),
                "a reset is at rest"
            );
        }
    });
}
