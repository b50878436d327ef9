//! GPU copies of [`pelage_core::mesh::Mesh`].
//!
//! Vertex data is split in two buffers: `vertices` holds what skinning changes (position,
//! normal, tangent; 48 bytes a vertex, usable as a storage buffer so that a compute pass can
//! write skinned vertices once per frame for every later pass), `attributes` holds what it does
//! not (UV, colour).

use bytemuck::{Pod, Zeroable};
use pelage_core::mesh::{Aabb, Mesh};
use wgpu::util::DeviceExt;

/// One skinnable vertex as stored on the GPU (WGSL: three `vec4<f32>`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct GpuVertex {
    /// xyz position, w = 1.
    pub position: [f32; 4],
    /// xyz unit normal, w = 0.
    pub normal: [f32; 4],
    /// xyz unit tangent, w = bitangent sign.
    pub tangent: [f32; 4],
}

/// Static per-vertex attributes.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct GpuAttributes {
    /// Texture coordinates: (0, 0) is the top-left corner of a map's image (its first row).
    pub uv: [f32; 2],
    /// Linear RGBA vertex colour: rgb multiplies the base colour, alpha is the local fur length
    /// of furry meshes.
    pub color: [f32; 4],
}

impl GpuVertex {
    /// Vertex buffer layout: position, normal, tangent at shader locations 0, 1, 2.
    pub const LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
        array_stride: size_of::<GpuVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4, 2 => Float32x4],
    };
}

impl GpuAttributes {
    /// Vertex buffer layout: UV at shader location 3, colour at 4.
    pub const LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
        array_stride: size_of::<GpuAttributes>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![3 => Float32x2, 4 => Float32x4],
    };
}

/// Packs a mesh's skinnable attributes; missing normals become +Y, missing tangents a vector
/// perpendicular to the normal.
pub fn pack_vertices(mesh: &Mesh) -> Vec<GpuVertex> {
    (0..mesh.vertex_count())
        .map(|i| {
            let p = mesh.positions[i];
            let n = mesh.normals.get(i).copied().unwrap_or(glam::Vec3::Y);
            let t = mesh
                .tangents
                .get(i)
                .copied()
                .unwrap_or_else(|| n.any_orthonormal_vector().extend(1.0));
            GpuVertex {
                position: [p.x, p.y, p.z, 1.0],
                normal: [n.x, n.y, n.z, 0.0],
                tangent: t.to_array(),
            }
        })
        .collect()
}

/// Packs UVs and colours; missing UVs are 0, missing colours white.
pub fn pack_attributes(mesh: &Mesh) -> Vec<GpuAttributes> {
    (0..mesh.vertex_count())
        .map(|i| GpuAttributes {
            uv: mesh.uvs.get(i).copied().unwrap_or_default().to_array(),
            color: mesh
                .colors
                .get(i)
                .copied()
                .unwrap_or(glam::Vec4::ONE)
                .to_array(),
        })
        .collect()
}

/// A mesh uploaded for drawing.
#[derive(Debug)]
pub struct GpuMesh {
    /// [`GpuVertex`]es in model space, or world space once a skin has written them (`VERTEX`,
    /// `STORAGE`, `COPY_DST`, `COPY_SRC`).
    pub vertices: wgpu::Buffer,
    /// [`GpuAttributes`] (`VERTEX`, and `STORAGE` for the fin pass).
    pub attributes: wgpu::Buffer,
    /// Triangle list of `u32` indices.
    pub indices: wgpu::Buffer,
    /// Number of indices (three per triangle).
    pub index_count: u32,
    /// Number of vertices in `vertices` and `attributes`.
    pub vertex_count: u32,
    /// Bounds of the rest-pose positions in model space.
    pub bounds: Aabb,
}

impl GpuMesh {
    /// Uploads `mesh` as packed by [`pack_vertices`] and [`pack_attributes`].
    pub fn new(device: &wgpu::Device, mesh: &Mesh) -> GpuMesh {
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuMesh::vertices"),
            contents: bytemuck::cast_slice(&pack_vertices(mesh)),
            usage: wgpu::BufferUsages::VERTEX
                | wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
        });
        let attributes = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuMesh::attributes"),
            contents: bytemuck::cast_slice(&pack_attributes(mesh)),
            // Storage too: the fin pass reads UVs and colours by index.
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::STORAGE,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuMesh::indices"),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        GpuMesh {
            vertices,
            attributes,
            indices,
            index_count: mesh.indices.len() as u32,
            vertex_count: mesh.vertex_count() as u32,
            bounds: mesh.bounds(),
        }
    }

    /// A second copy of this mesh whose vertex buffer is its own (a copy of this one's, made
    /// on the GPU by `encoder`), sharing the attributes and indices: for instances of one mesh
    /// that are skinned apart.
    pub fn instance(&self, device: &wgpu::Device, encoder: &mut wgpu::CommandEncoder) -> GpuMesh {
        let vertices = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("GpuMesh::vertices"),
            size: self.vertices.size(),
            usage: self.vertices.usage(),
            mapped_at_creation: false,
        });
        encoder.copy_buffer_to_buffer(&self.vertices, 0, &vertices, 0, self.vertices.size());
        GpuMesh {
            vertices,
            attributes: self.attributes.clone(),
            indices: self.indices.clone(),
            index_count: self.index_count,
            vertex_count: self.vertex_count,
            bounds: self.bounds,
        }
    }

    /// Number of triangles drawn.
    pub fn triangle_count(&self) -> u32 {
        self.index_count / 3
    }
}

impl GpuMesh {
    /// Reads the current vertex buffer back (for tests and checks; blocks on the GPU).
    pub fn read_vertices(
        &self,
        ctx: &crate::gpu::context::GpuContext,
    ) -> Result<Vec<GpuVertex>, crate::gpu::error::RenderError> {
        let size = self.vertex_count as u64 * size_of::<GpuVertex>() as u64;
        let bytes = crate::gpu::readback::read_buffer(ctx, &self.vertices, size)?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }
}
