//! Per-object uniforms of a frame: one uniform buffer with a slot per object, bound at group 2
//! with a dynamic offset, grown (to the next power of two) when a frame has more objects.

use crate::gpu::layouts::Layouts;
use crate::gpu::uniforms::ObjectUniforms;
use glam::Mat4;

/// One [`ObjectUniforms`] slot per object of the frame, in one buffer.
#[derive(Debug)]
pub struct ObjectSlots {
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    stride: u64,
    capacity: u64,
    label: &'static str,
}

impl ObjectSlots {
    /// Slots for `capacity` objects at first; `label` names the owner.
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        label: &'static str,
        capacity: u64,
    ) -> ObjectSlots {
        let align = device.limits().min_uniform_buffer_offset_alignment as u64;
        let stride = (size_of::<ObjectUniforms>() as u64).div_ceil(align) * align;
        let (buffer, bind_group) = Self::make(device, layouts, label, stride, capacity.max(1));
        ObjectSlots {
            buffer,
            bind_group,
            stride,
            capacity: capacity.max(1),
            label,
        }
    }

    fn make(
        device: &wgpu::Device,
        layouts: &Layouts,
        label: &str,
        stride: u64,
        capacity: u64,
    ) -> (wgpu::Buffer, wgpu::BindGroup) {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: stride * capacity,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: &layouts.object,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(size_of::<ObjectUniforms>() as u64),
                }),
            }],
        });
        (buffer, bind_group)
    }

    /// Writes one slot per transform, slot i for `transforms[i]`, growing the buffer if needed.
    pub fn write(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        transforms: impl ExactSizeIterator<Item = Mat4>,
    ) {
        self.write_uniforms(device, queue, layouts, transforms.map(ObjectUniforms::new));
    }

    /// Writes one slot per object, slot i for `objects[i]`, growing the buffer if needed.
    pub fn write_uniforms(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        objects: impl ExactSizeIterator<Item = ObjectUniforms>,
    ) {
        let n = objects.len() as u64;
        if n > self.capacity {
            self.capacity = n.next_power_of_two();
            (self.buffer, self.bind_group) =
                Self::make(device, layouts, self.label, self.stride, self.capacity);
        }
        if n == 0 {
            return;
        }
        let mut staging = vec![0u8; (self.stride * n) as usize];
        for (i, o) in objects.enumerate() {
            let at = i * self.stride as usize;
            staging[at..at + size_of::<ObjectUniforms>()].copy_from_slice(bytemuck::bytes_of(&o));
        }
        queue.write_buffer(&self.buffer, 0, &staging);
    }

    /// Binds slot `i` at `group` of a compute pass.
    pub fn bind_compute(&self, pass: &mut wgpu::ComputePass<'_>, group: u32, i: usize) {
        pass.set_bind_group(group, &self.bind_group, &[(i as u64 * self.stride) as u32]);
    }

    /// Binds slot `i` at `group`.
    pub fn bind(&self, pass: &mut wgpu::RenderPass<'_>, group: u32, i: usize) {
        pass.set_bind_group(group, &self.bind_group, &[(i as u64 * self.stride) as u32]);
    }
}
