//! GPU materials: the uniform block of `MaterialUniforms` and three maps: the base colour
//! (sRGB; its alpha can carry gloss), a tangent-space normal map (linear) and a specular map
//! (sRGB colour, or glTF's linear metallic-roughness texture). A missing map is a 1x1 texture
//! that changes nothing: white colour, flat normal (0.5, 0.5, 1), white specular.

use crate::gpu::layouts::Layouts;
use crate::gpu::uniforms::MaterialUniforms;
use glam::{Vec3, Vec4};
use wgpu::util::DeviceExt;

/// How the specular map and factors are read.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum SpecularModel {
    /// Blinn-Phong: `specular` x the specular map's RGB, exponent `shininess` (x gloss).
    #[default]
    Phong,
    /// glTF 2.0 metallic-roughness (spec section 3.9.2) mapped onto Blinn-Phong: the map's green
    /// channel scales `roughness`, blue scales `metallic`. Specular colour = mix(0.04, base,
    /// metallic); exponent 2 / a^2 - 2 with a = roughness^2 (the Blinn-Phong lobe of the same
    /// width as a GGX lobe of that roughness); the diffuse part is dimmed by metalness, not
    /// removed, since no environment reflection stands in for it.
    MetallicRoughness {
        /// Metalness factor, 0..1 (glTF `metallicFactor`); clamped when uploaded.
        metallic: f32,
        /// Perceptual roughness factor, 0..1 (glTF `roughnessFactor`); clamped when uploaded.
        roughness: f32,
    },
}

/// CPU description of a surface material for the renderer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialDesc {
    /// Linear RGBA factor, multiplied with the base colour map and the vertex colour.
    pub base_color: Vec4,
    /// Linear specular colour of [`SpecularModel::Phong`], multiplied with the specular map.
    pub specular: Vec3,
    /// Blinn-Phong exponent of [`SpecularModel::Phong`].
    pub shininess: f32,
    /// Strength of the normal map's tilt (glTF `normalTexture.scale`); 0 ignores the map.
    pub normal_scale: f32,
    /// The base colour texture's alpha is gloss (0..1): it scales the specular term, as in
    /// colour maps whose alpha holds shininess. Off for glTF materials, whose alpha is opacity.
    pub gloss_in_alpha: bool,
    /// How the specular map and factors are read.
    pub model: SpecularModel,
    /// Light the surface gives off (linear RGB), added to what it reflects: lit windows, a
    /// lamp's glass. glTF's `emissiveFactor` where the material has no emissive texture.
    pub emissive: Vec3,
}

impl Default for MaterialDesc {
    fn default() -> Self {
        MaterialDesc {
            base_color: Vec4::new(0.8, 0.8, 0.8, 1.0),
            specular: Vec3::splat(0.25),
            shininess: 32.0,
            normal_scale: 1.0,
            gloss_in_alpha: false,
            model: SpecularModel::Phong,
            emissive: Vec3::ZERO,
        }
    }
}

impl MaterialDesc {
    /// The uniform block this description becomes; without a normal map the scale is 0, which
    /// the shader reads as "keep the geometric normal".
    pub fn uniforms(&self, has_normal_map: bool) -> MaterialUniforms {
        let (mode, pbr) = match self.model {
            SpecularModel::Phong => (0.0, Vec4::ZERO),
            SpecularModel::MetallicRoughness {
                metallic,
                roughness,
            } => (
                1.0,
                Vec4::new(
                    metallic.clamp(0.0, 1.0),
                    roughness.clamp(0.0, 1.0),
                    0.0,
                    0.0,
                ),
            ),
        };
        MaterialUniforms {
            base_color: self.base_color,
            specular: self.specular.extend(self.shininess),
            params: Vec4::new(
                if has_normal_map {
                    self.normal_scale
                } else {
                    0.0
                },
                if self.gloss_in_alpha { 1.0 } else { 0.0 },
                mode,
                0.0,
            ),
            pbr,
            emissive: self.emissive.extend(0.0),
        }
    }
}

/// The maps of a material; `None` = a neutral 1x1 map.
#[derive(Debug, Clone, Copy, Default)]
pub struct MaterialMaps<'a> {
    /// sRGB colour; alpha = gloss when [`MaterialDesc::gloss_in_alpha`].
    pub base_color: Option<ImageRef<'a>>,
    /// Linear tangent-space normals, n * 0.5 + 0.5.
    pub normal: Option<ImageRef<'a>>,
    /// Phong: sRGB specular colour. Metallic-roughness: linear, G roughness, B metalness.
    pub specular: Option<ImageRef<'a>>,
}

/// An RGBA8 image in sRGB encoding, tightly packed, top row first.
#[derive(Debug, Clone, Copy)]
pub struct ImageRef<'a> {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 4` bytes, R, G, B, A per pixel.
    pub rgba: &'a [u8],
}

impl ImageRef<'_> {
    /// Non-empty, with exactly `width * height * 4` bytes.
    pub fn is_valid(&self) -> bool {
        self.width > 0
            && self.height > 0
            && self.rgba.len() as u64 == u64::from(self.width) * u64::from(self.height) * 4
    }
}

/// Uploads an sRGB colour image as a sampled texture; a missing or malformed image (zero size,
/// wrong byte count) becomes 1x1 white, so that multiplying by it changes nothing.
pub fn upload_srgb_image(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    image: Option<ImageRef<'_>>,
) -> wgpu::Texture {
    upload_image(
        device,
        queue,
        label,
        image,
        wgpu::TextureFormat::Rgba8UnormSrgb,
        [255; 4],
    )
}

/// Uploads an RGBA8 image in `format`; a missing or malformed image (zero size, wrong byte
/// count) becomes a 1x1 texture of `fallback`.
pub fn upload_image(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    image: Option<ImageRef<'_>>,
    format: wgpu::TextureFormat,
    fallback: [u8; 4],
) -> wgpu::Texture {
    let one = ImageRef {
        width: 1,
        height: 1,
        rgba: &fallback,
    };
    let img = match image {
        Some(i) if i.is_valid() => i,
        _ => one,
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
            format,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        img.rgba,
    )
}

/// A material on the GPU: its uniform buffer and the bind group the opaque pass sets as group 1.
/// A clone shares both.
#[derive(Debug, Clone)]
pub struct GpuMaterial {
    /// Group 1 ([`Layouts::material`]): binding 0 uniforms, 1 base colour map, 2 sampler
    /// (linear, repeat), 3 normal map, 4 specular map.
    pub bind_group: wgpu::BindGroup,
    /// The [`MaterialUniforms`] block (binding 0), `COPY_DST` so that it can be rewritten.
    pub uniforms: wgpu::Buffer,
}

impl GpuMaterial {
    /// Uploads `desc` and `maps`: the base colour as `Rgba8UnormSrgb`, the normal map as
    /// `Rgba8Unorm`, the specular map as sRGB for [`SpecularModel::Phong`] and linear for
    /// [`SpecularModel::MetallicRoughness`]; missing or malformed maps become neutral 1x1 maps.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        desc: &MaterialDesc,
        maps: &MaterialMaps<'_>,
    ) -> GpuMaterial {
        let texture = upload_srgb_image(device, queue, "GpuMaterial::base_color", maps.base_color);
        let normal = upload_image(
            device,
            queue,
            "GpuMaterial::normal",
            maps.normal,
            wgpu::TextureFormat::Rgba8Unorm,
            [128, 128, 255, 255],
        );
        let specular_format = match desc.model {
            SpecularModel::Phong => wgpu::TextureFormat::Rgba8UnormSrgb,
            SpecularModel::MetallicRoughness { .. } => wgpu::TextureFormat::Rgba8Unorm,
        };
        let specular = upload_image(
            device,
            queue,
            "GpuMaterial::specular",
            maps.specular,
            specular_format,
            [255; 4],
        );
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("GpuMaterial::sampler"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let u = desc.uniforms(maps.normal.is_some_and(|i| i.is_valid()));
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuMaterial::uniforms"),
            contents: bytemuck::bytes_of(&u),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let view = texture.create_view(&Default::default());
        let normal_view = normal.create_view(&Default::default());
        let specular_view = specular.create_view(&Default::default());
        let bind_group = crate::gpu::layouts::bind_in_order(
            device,
            "GpuMaterial::bind_group",
            &layouts.material,
            &[
                uniforms.as_entire_binding(),
                wgpu::BindingResource::TextureView(&view),
                wgpu::BindingResource::Sampler(&sampler),
                wgpu::BindingResource::TextureView(&normal_view),
                wgpu::BindingResource::TextureView(&specular_view),
            ],
        );
        GpuMaterial {
            bind_group,
            uniforms,
        }
    }
}

/// The street's material: [`cobblestones`](pelage_core::procedural::cobblestones) colour with
/// gloss in alpha, its generated normal map, Blinn-Phong specular. `size` texels a side (the
/// texture tiles), `stones` a side, deterministic in `seed`.
pub fn cobblestone_material(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    layouts: &Layouts,
    size: u32,
    stones: u32,
    seed: u64,
) -> GpuMaterial {
    use pelage_core::procedural::{cobblestone_normals, cobblestones};
    let color = cobblestones(size, stones, seed);
    let normal = cobblestone_normals(size, stones, seed, 0.04 * size as f32 / stones as f32);
    let image = |rgba| ImageRef {
        width: size,
        height: size,
        rgba,
    };
    GpuMaterial::new(
        device,
        queue,
        layouts,
        &MaterialDesc {
            base_color: Vec4::ONE,
            specular: Vec3::splat(0.35),
            shininess: 40.0,
            normal_scale: 1.0,
            gloss_in_alpha: true,
            model: SpecularModel::Phong,
            emissive: Vec3::ZERO,
        },
        &MaterialMaps {
            base_color: Some(image(&color)),
            normal: Some(image(&normal)),
            specular: None,
        },
    )
}
