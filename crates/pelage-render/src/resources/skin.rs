//! Per-primitive skinning state ([`GpuSkin`]): rest vertices, influences, joint matrices and the
//! bind group that writes into the primitive's vertex buffer; skinned by
//! [`crate::passes::skin::SkinPass`].

use crate::resources::mesh::pack_vertices;
use bytemuck::{Pod, Zeroable};
use glam::Mat4;
use pelage_core::mesh::Mesh;
use wgpu::util::DeviceExt;

/// Group 0 of the skinning shader: binding 0 [`SkinParams`] uniform, 1 rest vertices, 2
/// influences, 3 joint matrices (read-only storage), 4 skinned vertices (read-write storage).
/// Made once by [`crate::passes::skin::SkinPass`]; every [`GpuSkin`] is bound with it.
#[derive(Debug, Clone)]
pub struct SkinLayout(pub wgpu::BindGroupLayout);

impl SkinLayout {
    /// The layout on `device`.
    pub fn new(device: &wgpu::Device) -> SkinLayout {
        use crate::gpu::layouts::{compute_storage_entry as storage, compute_uniform_entry};
        SkinLayout(
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("SkinLayout"),
                entries: &[
                    compute_uniform_entry(0, size_of::<SkinParams>()),
                    storage(1, true),
                    storage(2, true),
                    storage(3, true),
                    storage(4, false),
                ],
            }),
        )
    }
}

/// Per-dispatch constants of the skinning shader (WGSL `SkinParams`, group 0 binding 0).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct SkinParams {
    /// Number of vertices to skin; invocations past it return early.
    pub vertex_count: u32,
    /// Number of matrices in the joints buffer (at least 1).
    pub joint_count: u32,
    /// Padding to 16 bytes, always zero.
    pub pad: [u32; 2],
}

/// Joint indices and weights of one vertex (WGSL `Influence`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct GpuInfluence {
    /// Indices of up to four joints into the skin's joint matrices.
    pub joints: [u32; 4],
    /// Weight of each of `joints`, in the same order.
    pub weights: [f32; 4],
}

/// Per-primitive skinning state: rest vertices, influences, joint matrices, and the bind group
/// that writes into the primitive's [`GpuMesh`](crate::resources::mesh::GpuMesh).
#[derive(Debug)]
pub struct GpuSkin {
    /// Rest-pose vertices as [`GpuVertex`](crate::resources::mesh::GpuVertex)es (binding 1, storage).
    pub rest: wgpu::Buffer,
    /// One [`GpuInfluence`] per vertex (binding 2, storage).
    pub influences: wgpu::Buffer,
    /// `joint_count` column-major `Mat4` joint matrices, identity until the first
    /// [`update_joints`](GpuSkin::update_joints) (binding 3, storage, `COPY_DST`).
    pub joints: wgpu::Buffer,
    /// The [`SkinParams`] uniform (binding 0).
    pub params: wgpu::Buffer,
    /// Group 0 of [`crate::passes::skin::SkinPass`]: the four buffers above plus the target vertex buffer
    /// (binding 4).
    pub bind_group: wgpu::BindGroup,
    /// Number of vertices skinned per dispatch.
    pub vertex_count: u32,
    /// Number of joint matrices the joints buffer holds (at least 1).
    pub joint_count: u32,
}

impl GpuSkin {
    /// Skinning of `mesh` (its rest pose, with joints and weights) into `target`, a buffer of
    /// [`GpuVertex`](crate::resources::mesh::GpuVertex)es with `STORAGE` usage (a [`GpuMesh`](crate::resources::mesh::GpuMesh)'s `vertices`, or a
    /// host program's own), for a skin of `joint_count` joints.
    pub fn new(
        device: &wgpu::Device,
        layout: &SkinLayout,
        mesh: &Mesh,
        target: &wgpu::Buffer,
        joint_count: u32,
    ) -> GpuSkin {
        let n = mesh.vertex_count();
        let influences: Vec<GpuInfluence> = (0..n)
            .map(|i| {
                let j = mesh.joints.get(i).copied().unwrap_or([0; 4]);
                let w = mesh.weights.get(i).copied().unwrap_or([0.0; 4]);
                GpuInfluence {
                    joints: j.map(u32::from),
                    weights: w,
                }
            })
            .collect();
        let rest = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuSkin::rest"),
            contents: bytemuck::cast_slice(&pack_vertices(mesh)),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let influences = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuSkin::influences"),
            contents: bytemuck::cast_slice(&influences),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let joint_count = joint_count.max(1);
        let identity = vec![Mat4::IDENTITY; joint_count as usize];
        let joints = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuSkin::joints"),
            contents: bytemuck::cast_slice(&identity),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuSkin::params"),
            contents: bytemuck::bytes_of(&SkinParams {
                vertex_count: n as u32,
                joint_count,
                pad: [0; 2],
            }),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bind_group = crate::gpu::layouts::bind_in_order(
            device,
            "GpuSkin::bind_group",
            &layout.0,
            &[
                params.as_entire_binding(),
                rest.as_entire_binding(),
                influences.as_entire_binding(),
                joints.as_entire_binding(),
                target.as_entire_binding(),
            ],
        );
        GpuSkin {
            rest,
            influences,
            joints,
            params,
            bind_group,
            vertex_count: n as u32,
            joint_count,
        }
    }

    /// A second skin of the same mesh into `target`: the rest pose, influences and parameters
    /// are shared, the joint matrices are its own.
    pub fn instance(
        &self,
        device: &wgpu::Device,
        layout: &SkinLayout,
        target: &wgpu::Buffer,
    ) -> GpuSkin {
        let identity = vec![Mat4::IDENTITY; self.joint_count as usize];
        let joints = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuSkin::joints"),
            contents: bytemuck::cast_slice(&identity),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        let bind_group = crate::gpu::layouts::bind_in_order(
            device,
            "GpuSkin::bind_group",
            &layout.0,
            &[
                self.params.as_entire_binding(),
                self.rest.as_entire_binding(),
                self.influences.as_entire_binding(),
                joints.as_entire_binding(),
                target.as_entire_binding(),
            ],
        );
        GpuSkin {
            rest: self.rest.clone(),
            influences: self.influences.clone(),
            joints,
            params: self.params.clone(),
            bind_group,
            vertex_count: self.vertex_count,
            joint_count: self.joint_count,
        }
    }

    /// Uploads this frame's joint matrices (J_j = jointWorld_j * inverseBind_j). Extra matrices
    /// are ignored; missing ones keep their previous value.
    pub fn update_joints(&self, queue: &wgpu::Queue, joints: &[Mat4]) {
        let n = joints.len().min(self.joint_count as usize);
        if n > 0 {
            queue.write_buffer(&self.joints, 0, bytemuck::cast_slice(&joints[..n]));
        }
    }
}
