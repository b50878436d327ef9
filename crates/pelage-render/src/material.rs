//! GPU materials: the uniform block of `MaterialUniforms` and a base colour texture (a 1x1
//! white texture when the material has none).

use crate::layouts::Layouts;
use crate::uniforms::MaterialUniforms;
use glam::{Vec3, Vec4};
use wgpu::util::DeviceExt;

/// CPU description of a surface material for the renderer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialDesc {
    pub base_color: Vec4,
    pub specular: Vec3,
    pub shininess: f32,
}

impl Default for MaterialDesc {
    fn default() -> Self {
        MaterialDesc {
            base_color: Vec4::new(0.8, 0.8, 0.8, 1.0),
            specular: Vec3::splat(0.25),
            shininess: 32.0,
        }
    }
}

/// An RGBA8 image in sRGB encoding, tightly packed, top row first.
#[derive(Debug, Clone, Copy)]
pub struct ImageRef<'a> {
    pub width: u32,
    pub height: u32,
    pub rgba: &'a [u8],
}

/// Uploads an sRGB colour image as a sampled texture; a missing or malformed image (zero size,
/// wrong byte count) becomes 1x1 white, so that multiplying by it changes nothing.
pub fn upload_srgb_image(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    image: Option<ImageRef<'_>>,
) -> wgpu::Texture {
    let white = ImageRef {
        width: 1,
        height: 1,
        rgba: &[255, 255, 255, 255],
    };
    let img = match image {
        Some(i)
            if i.width > 0 && i.height > 0 && i.rgba.len() == (i.width * i.height * 4) as usize =>
        {
            i
        }
        _ => white,
    };
    device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: img.width,
                height: img.height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8UnormSrgb,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        img.rgba,
    )
}

#[derive(Debug)]
pub struct GpuMaterial {
    pub bind_group: wgpu::BindGroup,
    pub uniforms: wgpu::Buffer,
}

impl GpuMaterial {
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        desc: &MaterialDesc,
        base_color: Option<ImageRef<'_>>,
    ) -> GpuMaterial {
        let texture = upload_srgb_image(device, queue, "GpuMaterial::base_color", base_color);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("GpuMaterial::sampler"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let u = MaterialUniforms {
            base_color: desc.base_color,
            specular: desc.specular.extend(desc.shininess),
        };
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuMaterial::uniforms"),
            contents: bytemuck::bytes_of(&u),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let view = texture.create_view(&Default::default());
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("GpuMaterial::bind_group"),
            layout: &layouts.material,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ],
        });
        GpuMaterial {
            bind_group,
            uniforms,
        }
    }
}
