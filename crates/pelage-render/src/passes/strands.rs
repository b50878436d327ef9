//! StrandPass: fur as single hairs. Drawn after the opaque surfaces and before the fins and
//! shells: on multisampled targets the strands are alpha-to-coverage and write depth, so the
//! blended shells and fins drawn after them are hidden where a strand is in front and blend over
//! it where they are (the outer coat over the strands deeper in it). On single-sample targets
//! they blend and write no depth.
//!
//! A [`GpuStrands`] holds one fur's strands ([`pelage_core::fur::strands`]): roots (the three
//! vertices of their triangle, barycentric weights, shape, a random value) and shapes, and the
//! bind group that reads them with the fur's skinned vertices and attributes, so the strands
//! follow skinning and the simulated tips ([`crate::GpuFur::tips`]) exactly as the shells do.
//! How many of them show is the object's strand weight (`ObjectUniforms::fur.x`, the level of
//! detail: 0 draws nothing).

use crate::fur::GpuFur;
use crate::layouts::{Layouts, module_and_layout};
use crate::passes::fur::{ShadeVariant, Variants, blended_pipeline};
use crate::target::TargetFormat;
use bytemuck::{Pod, Zeroable};
use glam::Vec4;
use pelage_core::fur::strands::Strands;
use pelage_core::mesh::Mesh;
use pelage_core::scene_graph::FrameStats;
use wgpu::util::DeviceExt;

/// A strand's root as the GPU reads it (WGSL `StrandRoot`, 32 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct GpuStrandRoot {
    /// The three vertices of its triangle.
    pub vertices: [u32; 3],
    /// Index of its shape.
    pub shape: u32,
    /// Barycentric weights of the second and third vertex.
    pub bary: [f32; 2],
    /// A per-strand random value in 0..1 (brightness variation, as the volume's per-hair value).
    pub random: f32,
    /// Zero.
    pub pad: f32,
}

/// Group 3 of the strand pass, binding 0. Mirrors WGSL `StrandUniforms`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct StrandUniforms {
    /// x points per strand, y width scale, z narrowest drawn width (pixels), w unused.
    pub params: Vec4,
}

/// The narrowest a strand is drawn, pixels: thinner ones are drawn this wide with their
/// coverage in alpha.
pub const MIN_STRAND_PIXELS: f32 = 1.0;

/// One fur's strands on the GPU.
#[derive(Debug)]
pub struct GpuStrands {
    /// Number of strands.
    pub count: u32,
    /// Points per strand.
    pub points: u32,
    uniforms: wgpu::Buffer,
    /// Group 3 of [`StrandPass`].
    pub bind_group: wgpu::BindGroup,
}

impl GpuStrands {
    /// Uploads `strands` grown on `mesh` (the fur's mesh, in its vertex order) for `fur`, drawn
    /// `width` times as wide as the bake's hairs.
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        fur: &GpuFur,
        mesh: &Mesh,
        strands: &Strands,
        width: f32,
    ) -> GpuStrands {
        let roots: Vec<GpuStrandRoot> = (strands.roots.iter().enumerate())
            .map(|(i, r)| {
                let t = r.triangle as usize * 3;
                let v = |k: usize| mesh.indices.get(t + k).copied().unwrap_or(0);
                GpuStrandRoot {
                    vertices: [v(0), v(1), v(2)],
                    shape: r.shape,
                    bary: r.bary,
                    random: (pelage_core::dynamics::noise::hash_u32(i as u32) >> 8) as f32
                        / 16_777_216.0,
                    pad: 0.0,
                }
            })
            .collect();
        let storage = |label, contents: &[u8]| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: wgpu::BufferUsages::STORAGE,
            })
        };
        let root_buffer = storage("GpuStrands::roots", bytemuck::cast_slice(&roots));
        let shapes = storage("GpuStrands::shapes", bytemuck::cast_slice(&strands.shapes));
        let u = StrandUniforms {
            params: Vec4::new(strands.points as f32, width, MIN_STRAND_PIXELS, 0.0),
        };
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuStrands::uniforms"),
            contents: bytemuck::bytes_of(&u),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let bind_group = crate::layouts::bind_in_order(
            device,
            "GpuStrands::bind_group",
            &layouts.strands,
            &[
                uniforms.as_entire_binding(),
                root_buffer.as_entire_binding(),
                shapes.as_entire_binding(),
                fur.geometry.vertices.as_entire_binding(),
                fur.geometry.attributes.as_entire_binding(),
            ],
        );
        GpuStrands {
            count: roots.len() as u32,
            points: strands.points,
            uniforms,
            bind_group,
        }
    }

    /// Draws the strands `width` times as wide as the bake's hairs.
    pub fn set_width(&self, queue: &wgpu::Queue, width: f32) {
        let u = StrandUniforms {
            params: Vec4::new(self.points as f32, width, MIN_STRAND_PIXELS, 0.0),
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
    }
}

/// The strand pipelines.
#[derive(Debug)]
pub struct StrandPass {
    /// One per [`ShadeVariant`]: alpha-to-coverage on multisampled targets, else blended.
    pub pipelines: Variants,
}

impl StrandPass {
    /// The strand pipelines for `target`.
    pub fn new(device: &wgpu::Device, layouts: &Layouts, target: &TargetFormat) -> StrandPass {
        let groups = [
            Some(&layouts.frame),
            Some(&layouts.fur),
            Some(&layouts.object),
            Some(&layouts.strands),
        ];
        let (module, layout) =
            module_and_layout(device, "StrandPass", &crate::shaders::strands(), &groups);
        let (device, target) = (device.clone(), *target);
        // Ribbons turn to face the camera: both sides are drawn.
        let pipelines = Variants::new(move |v| {
            blended_pipeline(
                &device,
                "StrandPass::pipeline",
                &layout,
                &module,
                &[],
                &target,
                wgpu::PrimitiveTopology::TriangleStrip,
                None,
                true,
                "vs_main",
                v,
            )
        });
        StrandPass { pipelines }
    }

    /// Records `fur`'s strands, when it has some: one instanced strip per fur.
    pub fn record(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        fur: &GpuFur,
        deep_shadows: bool,
        stats: &mut FrameStats,
    ) {
        let Some(strands) = fur.strands.as_ref().filter(|s| s.count > 0) else {
            return;
        };
        let v = ShadeVariant::new(fur.look.kajiya_kay, deep_shadows);
        pass.set_pipeline(self.pipelines.get(v));
        pass.set_bind_group(1, &fur.bind_group, &[]);
        pass.set_bind_group(3, &strands.bind_group, &[]);
        pass.draw(0..strands.points * 2, 0..strands.count);
        stats.draw_calls += 1;
        stats.strands += u64::from(strands.count);
        stats.triangles += u64::from(strands.count) * u64::from(2 * (strands.points - 1));
    }
}
