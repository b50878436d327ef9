//! ShadowPass: the directional light's depth map, drawn after skinning and before anything
//! else, from the same skinned vertex buffers. Sampled with 3x3 PCF by the opaque, fin and shell
//! shaders (`shadow_factor` in common.wgsl); the shells sample it at their own height, which is
//! how the fur self-shadows (see ARCHITECTURE.md).
//!
//! The map is an orthographic box around the scene's bounds, looking down the light. Its centre
//! is snapped to whole texels in light space, so that moving the camera or the character by less
//! than a texel does not make shadow edges shimmer.

use crate::layouts::Layouts;
use crate::target::DEPTH_FORMAT;
use crate::uniforms::ShadowUniforms;
use glam::{Mat4, Vec3};
use pelage_core::mesh::Aabb;

/// Side of the square shadow map, in texels.
pub const SHADOW_MAP_SIZE: u32 = 2048;

#[derive(Debug)]
pub struct ShadowPass {
    pub pipeline: wgpu::RenderPipeline,
    pub view: wgpu::TextureView,
    pub sampler: wgpu::Sampler,
    pub uniforms: wgpu::Buffer,
    pub bind_group: wgpu::BindGroup,
    pub size: u32,
}

/// World to shadow clip space for light direction `to_light` (toward the light) covering
/// `bounds`, snapped to texels of a `size` map. Depth runs 0 (nearest the light) to 1.
pub fn light_view_proj(to_light: Vec3, bounds: &Aabb, size: u32) -> Mat4 {
    let dir = to_light.normalize_or(Vec3::Y);
    let center = if bounds.is_empty() {
        Vec3::ZERO
    } else {
        bounds.center()
    };
    let radius = (bounds.diagonal() * 0.5).max(1e-3);
    let up = if dir.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
    // Light space with its origin at the world origin, so snapping is relative to a fixed grid.
    let view = glam::camera::rh::view::look_at_mat4(Vec3::ZERO, -dir, up);
    let texel = 2.0 * radius / size as f32;
    let c = view.transform_point3(center);
    let snapped = Vec3::new(
        (c.x / texel).round() * texel,
        (c.y / texel).round() * texel,
        c.z,
    );
    // Right-handed view looks down -z: the box spans z in [c.z - r, c.z + r].
    let proj = glam::camera::rh::proj::directx::orthographic(
        snapped.x - radius,
        snapped.x + radius,
        snapped.y - radius,
        snapped.y + radius,
        -(snapped.z + radius),
        -(snapped.z - radius),
    );
    proj * view
}

impl ShadowPass {
    pub fn new(device: &wgpu::Device, layouts: &Layouts) -> ShadowPass {
        let size = SHADOW_MAP_SIZE.min(device.limits().max_texture_dimension_2d);
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("ShadowPass::map"),
            size: wgpu::Extent3d {
                width: size,
                height: size,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("ShadowPass::sampler"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ShadowPass::layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size_of::<ShadowUniforms>() as u64),
                },
                count: None,
            }],
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ShadowPass::uniforms"),
            size: size_of::<ShadowUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("ShadowPass::bind_group"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("ShadowPass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::shadow().into()),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ShadowPass::pipeline_layout"),
            bind_group_layouts: &[Some(&layout), Some(&layouts.object)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("ShadowPass::pipeline"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(crate::gpu_mesh::GpuVertex::LAYOUT)],
            },
            fragment: None,
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::LessEqual),
                stencil: Default::default(),
                // Slope-scaled bias against acne; the normal offset in the shaders does the rest.
                bias: wgpu::DepthBiasState {
                    constant: 2,
                    slope_scale: 2.0,
                    clamp: 0.0,
                },
            }),
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        });
        ShadowPass {
            pipeline,
            view,
            sampler,
            uniforms,
            bind_group,
            size,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bounds() -> Aabb {
        Aabb {
            min: Vec3::new(-2.0, 0.0, -1.0),
            max: Vec3::new(2.0, 3.0, 1.0),
        }
    }

    #[test]
    fn the_bounds_fit_inside_the_map() {
        let m = light_view_proj(Vec3::new(-0.4, 0.8, 0.6), &bounds(), 2048);
        let b = bounds();
        for i in 0..8 {
            let p = Vec3::new(
                if i & 1 == 0 { b.min.x } else { b.max.x },
                if i & 2 == 0 { b.min.y } else { b.max.y },
                if i & 4 == 0 { b.min.z } else { b.max.z },
            );
            let c = m.project_point3(p);
            assert!(
                c.x.abs() <= 1.0 && c.y.abs() <= 1.0 && (0.0..=1.0).contains(&c.z),
                "{p} -> {c}"
            );
        }
    }

    #[test]
    fn a_sub_texel_move_keeps_the_texel_grid() {
        let dir = Vec3::new(-0.4, 0.8, 0.6);
        let a = light_view_proj(dir, &bounds(), 2048);
        let shifted = Aabb {
            min: bounds().min + Vec3::splat(1e-4),
            max: bounds().max + Vec3::splat(1e-4),
        };
        let b = light_view_proj(dir, &shifted, 2048);
        // A fixed world point lands on the same shadow-map position: no shimmer.
        let p = Vec3::new(0.3, 1.0, 0.2);
        let (pa, pb) = (a.project_point3(p), b.project_point3(p));
        assert!(
            (pa.x - pb.x).abs() < 1e-6 && (pa.y - pb.y).abs() < 1e-6,
            "{pa} {pb}"
        );
    }

    #[test]
    fn nearer_the_light_is_smaller_depth() {
        let dir = Vec3::Y;
        let m = light_view_proj(dir, &bounds(), 1024);
        assert!(
            m.project_point3(Vec3::new(0.0, 2.5, 0.0)).z
                < m.project_point3(Vec3::new(0.0, 0.5, 0.0)).z
        );
    }
}
