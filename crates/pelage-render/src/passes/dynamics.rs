//! DynamicsPass: fur that moves. One compute dispatch per simulated fur each frame, after
//! skinning and before anything is drawn: every fur vertex's hair tip is a damped spring driven
//! by the skinned surface's motion, gravity and wind (the model and its CPU reference:
//! `pelage_core::dynamics`). It writes each vertex's tip offset into the fur's
//! [`GpuFur::tips`], which the shells, fins and their shadow casters all bend toward, so every
//! representation of the fur shares one motion.
//!
//! A [`GpuFurSim`] is the state of one fur: 64 bytes a vertex on the GPU and a
//! [`SimClock`] on the CPU that turns scene time into fixed sub-steps (the same motion at any
//! frame rate) and resets on jumps. Each frame the host calls [`GpuFurSim::advance`] with the
//! scene time, then records the pass (pelage's [`crate::renderer::Renderer`] does it for the sims in
//! [`crate::frame::scene::FrameScene::fur_sims`]). Without a sim, or with it off, the tips stay zero and the
//! fur is frozen to the skin.

use crate::resources::sim::{GpuFurSim, SimLayout};

const WORKGROUP: u32 = 64;

/// The simulation's compute pipeline, shared by every [`GpuFurSim`].
#[derive(Debug)]
pub struct DynamicsPass {
    /// `cs_main` of dynamics.wgsl, 64 vertices a workgroup.
    pub pipeline: wgpu::ComputePipeline,
    /// Group 0 of every simulation ([`GpuFurSim::new`] takes it).
    pub layout: SimLayout,
}

impl DynamicsPass {
    /// Compiles the simulation shader.
    pub fn new(device: &wgpu::Device) -> DynamicsPass {
        let layout = SimLayout::new(device);
        let pipeline = crate::gpu::layouts::compute_pipeline(
            device,
            "DynamicsPass",
            &crate::gpu::shaders::dynamics(),
            &layout.0,
        );
        DynamicsPass { pipeline, layout }
    }

    /// One dispatch per running sim, all in one compute pass (nothing when none runs).
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, sims: &[&GpuFurSim]) {
        if !sims.iter().any(|s| s.running()) {
            return;
        }
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("DynamicsPass::compute_pass"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.pipeline);
        for s in sims.iter().filter(|s| s.running()) {
            pass.set_bind_group(0, &s.bind_group, &[]);
            pass.dispatch_workgroups(s.vertex_count.div_ceil(WORKGROUP), 1, 1);
        }
    }
}
