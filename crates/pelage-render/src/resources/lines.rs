//! [`LineVertex`]: one end of an overlay line, drawn by [`crate::passes::lines::LinePass`].

use bytemuck::{Pod, Zeroable};
use glam::{Vec3, Vec4};

/// One end of a line: world-space position and linear RGBA colour. Consecutive pairs form
/// a line list.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct LineVertex {
    /// World-space position.
    pub position: [f32; 3],
    /// 1 = drawn over everything (no depth test), 0 = depth-tested.
    pub on_top: u32,
    /// Linear RGBA; alpha blends the line over the frame.
    pub color: [f32; 4],
}

impl LineVertex {
    /// A depth-tested vertex.
    pub fn new(position: Vec3, color: Vec4) -> LineVertex {
        LineVertex {
            position: position.to_array(),
            on_top: 0,
            color: color.to_array(),
        }
    }

    /// A vertex of a line drawn over everything.
    pub fn on_top(position: Vec3, color: Vec4) -> LineVertex {
        LineVertex {
            on_top: 1,
            ..LineVertex::new(position, color)
        }
    }

    /// Vertex buffer layout: position at shader location 0, `on_top` at 1, colour at 2.
    pub const LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
        array_stride: size_of::<LineVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Uint32, 2 => Float32x4],
    };
}
