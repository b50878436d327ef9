//! One fur's strands on the GPU ([`pelage_core::fur::strands`]): roots (the three vertices of
//! their triangle, barycentric weights, shape, a random value) and shapes, the points the
//! strands' compute step writes, and the bind groups that read them with the fur's skinned
//! vertices and attributes. Drawn by [`crate::fur::strands::StrandPass`].

use crate::gpu::layouts::Layouts;
use crate::gpu::uniforms::StrandUniforms;
use bytemuck::{Pod, Zeroable};
use glam::Vec4;
use pelage_core::fur::strands::Strands;
use pelage_core::mesh::Mesh;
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
    /// Its clump: the index of the strand at the clump's centre (low 24 bits) and how far it is
    /// pulled toward it at the tip (high 8 bits, 0..255 for 0..1).
    pub clump: u32,
}

/// The narrowest a strand is drawn, pixels: thinner ones are drawn this wide with their
/// coverage in alpha.
pub const MIN_STRAND_PIXELS: f32 = pelage_core::fur_look::MIN_STRAND_PIXELS;

/// One fur's strands on the GPU.
#[derive(Debug)]
pub struct GpuStrands {
    /// Number of strands.
    pub count: u32,
    /// Points per strand.
    pub points: u32,
    /// The mean width of a hair at its root, fur lengths (before the look's `strand_width`):
    /// what the level of detail takes for the strands' width on screen.
    pub hair_width: f32,
    uniforms: wgpu::Buffer,
    /// Group 3 of the draw: the points the compute step writes.
    pub bind_group: wgpu::BindGroup,
    /// Group 3 of the compute step.
    pub expand_bind_group: wgpu::BindGroup,
    point_buffer: wgpu::Buffer,
}

/// Bytes the compute step writes per point (WGSL `StrandPoint`).
const POINT_BYTES: u64 = 64;

impl GpuStrands {
    /// Uploads `strands` grown on `mesh` (the fur's mesh, in its vertex order) for a fur whose
    /// skinned vertices and attributes are `geometry` (its vertex and attribute buffers), drawn
    /// `width` times as wide as the bake's hairs.
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        geometry: (&wgpu::Buffer, &wgpu::Buffer),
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
                    clump: strands
                        .clumps
                        .get(i)
                        .copied()
                        .unwrap_or(i as u32)
                        .min(0xff_ffff)
                        | (((strands.clumping.clamp(0.0, 1.0) * 255.0).round() as u32) << 24),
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
        let count = roots.len().max(1) as u64;
        let u = Self::uniforms(strands.points, width, roots.len() as u32);
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuStrands::uniforms"),
            contents: bytemuck::bytes_of(&u),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let written = |label, size| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            })
        };
        let points = written(
            "GpuStrands::points",
            count * u64::from(strands.points) * POINT_BYTES,
        );
        let bind_group = crate::gpu::layouts::bind_in_order(
            device,
            "GpuStrands::bind_group",
            &layouts.strands,
            &[uniforms.as_entire_binding(), points.as_entire_binding()],
        );
        let expand_bind_group = crate::gpu::layouts::bind_in_order(
            device,
            "GpuStrands::expand_bind_group",
            &layouts.strand_expand,
            &[
                uniforms.as_entire_binding(),
                root_buffer.as_entire_binding(),
                shapes.as_entire_binding(),
                geometry.0.as_entire_binding(),
                geometry.1.as_entire_binding(),
                points.as_entire_binding(),
            ],
        );
        let root_radius = |r: &pelage_core::fur::strands::StrandRoot| {
            let at = r.shape as usize * strands.points as usize;
            strands.shapes.get(at).map_or(0.0, |p| f64::from(p[3]))
        };
        let radii: f64 = strands.roots.iter().map(root_radius).sum();
        let hair_width = (2.0 * radii / strands.roots.len().max(1) as f64) as f32;
        GpuStrands {
            count: roots.len() as u32,
            points: strands.points,
            hair_width,
            uniforms,
            bind_group,
            expand_bind_group,
            point_buffer: points,
        }
    }

    /// Reads back the last frame's strand roots (world space), `None` for a strand culled
    /// there (facing the eye, or drawn at weight 0); for tests and tools, waits for the GPU.
    pub fn read_roots(
        &self,
        ctx: &crate::gpu::context::GpuContext,
    ) -> Result<Vec<Option<glam::Vec3>>, crate::gpu::error::RenderError> {
        Ok((self.read_points(ctx)?.into_iter())
            .map(|s| s.map(|p| p[0].0))
            .collect())
    }

    /// Reads back the last frame's strands as drawn: each one's points (world space) with the
    /// ribbon's drawn width there (its coverage taken in: a hair under a pixel wide counts as
    /// its own width), `None` for a strand not drawn; waits for the GPU. Strands past the
    /// frame's share ([`StrandPass::drawn`](crate::fur::strands::StrandPass::drawn)) keep what an earlier frame that drew more of them
    /// wrote: read after a lone frame (as `--export-scene` does), or take that share.
    #[allow(clippy::type_complexity)] // a strand's points and widths, per strand
    pub fn read_points(
        &self,
        ctx: &crate::gpu::context::GpuContext,
    ) -> Result<Vec<Option<Vec<(glam::Vec3, f32)>>>, crate::gpu::error::RenderError> {
        let bytes =
            crate::gpu::readback::read_buffer(ctx, &self.point_buffer, self.point_buffer.size())?;
        let floats: &[f32] = bytemuck::cast_slice(&bytes);
        let point = POINT_BYTES as usize / 4;
        let per_strand = self.points as usize * point;
        Ok((0..self.count as usize)
            .map(|i| {
                let s = &floats[i * per_strand..(i + 1) * per_strand];
                (s[3] > 0.0).then(|| {
                    (s.chunks(point))
                        .map(|p| {
                            let across = glam::Vec3::new(p[4], p[5], p[6]).length();
                            (
                                glam::Vec3::new(p[0], p[1], p[2]),
                                2.0 * across * p[3].min(1.0),
                            )
                        })
                        .collect()
                })
            })
            .collect())
    }

    fn uniforms(points: u32, width: f32, count: u32) -> StrandUniforms {
        StrandUniforms {
            params: Vec4::new(points as f32, width, MIN_STRAND_PIXELS, count as f32),
        }
    }

    /// Draws the strands `width` times as wide as the bake's hairs.
    pub fn set_width(&self, queue: &wgpu::Queue, width: f32) {
        let u = Self::uniforms(self.points, width, self.count);
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
    }
}
