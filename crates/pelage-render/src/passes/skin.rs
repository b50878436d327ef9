//! SkinPass: compute skinning, once per frame, before every other pass. Each [`GpuSkin`] reads
//! a primitive's rest vertices and influences and the skin's joint matrices and writes the
//! posed, world-space vertices into the primitive's [`GpuMesh::vertices`](crate::resources::mesh::GpuMesh), which the shadow,
//! opaque, fin and shell passes all read. Skinning once and reusing the result for every shell
//! is what makes the fur cheap (the 2002 way re-skinned in the vertex shader per shell).

use crate::resources::skin::{GpuSkin, SkinLayout};

const WORKGROUP: u32 = 64;

/// The skinning compute pipeline, shared by every [`GpuSkin`].
#[derive(Debug)]
pub struct SkinPass {
    /// Compute pipeline running `cs_main` of `skin.wgsl`, 64 vertices per workgroup.
    pub pipeline: wgpu::ComputePipeline,
    /// Group 0 of every skin ([`GpuSkin::new`] takes it).
    pub layout: SkinLayout,
}

impl SkinPass {
    /// Compiles the skinning shader and creates its pipeline and bind group layout.
    pub fn new(device: &wgpu::Device) -> SkinPass {
        let layout = SkinLayout::new(device);
        let pipeline = crate::gpu::layouts::compute_pipeline(
            device,
            "SkinPass",
            &crate::gpu::shaders::skin(),
            &layout.0,
        );
        SkinPass { pipeline, layout }
    }

    /// Records one dispatch per skin, all in one compute pass.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, skins: &[&GpuSkin]) {
        if skins.is_empty() {
            return;
        }
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("SkinPass::compute_pass"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.pipeline);
        for s in skins {
            pass.set_bind_group(0, &s.bind_group, &[]);
            pass.dispatch_workgroups(s.vertex_count.div_ceil(WORKGROUP), 1, 1);
        }
    }
}
