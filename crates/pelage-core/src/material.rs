//! Materials (glTF 2.0 §3.9, metallic-roughness PBR), textures and decoded images as plain data.
//!
//! Images are tightly packed RGBA8 (sRGB or linear as the material slot implies: base colour
//! is sRGB, normal and metallic-roughness maps are linear); decoding happens in pelage-asset,
//! never here. Sampler enums follow the glTF values; the renderer maps them to its own.

use glam::{Vec3, Vec4};

/// How alpha is interpreted (glTF 2.0 §3.9.4).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum AlphaMode {
    #[default]
    Opaque,
    /// Alpha below `cutoff` is discarded (glTF default cutoff 0.5).
    Mask {
        cutoff: f32,
    },
    Blend,
}

/// A material slot referring to a texture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextureRef {
    /// Index into [`Model::textures`](crate::model::Model::textures).
    pub texture: usize,
    /// Which TEXCOORD_n set; pelage meshes carry set 0 only.
    pub tex_coord: u32,
}

/// Metallic-roughness material.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    pub name: Option<String>,
    /// Linear RGBA multiplier of the base colour texture.
    pub base_color_factor: Vec4,
    pub base_color_texture: Option<TextureRef>,
    pub metallic_factor: f32,
    pub roughness_factor: f32,
    /// Blue = metalness, green = roughness.
    pub metallic_roughness_texture: Option<TextureRef>,
    pub normal_texture: Option<TextureRef>,
    /// Scales the normal map's X and Y.
    pub normal_scale: f32,
    pub occlusion_texture: Option<TextureRef>,
    pub emissive_factor: Vec3,
    pub emissive_texture: Option<TextureRef>,
    pub alpha_mode: AlphaMode,
    pub double_sided: bool,
}

impl Default for Material {
    /// The glTF default material (§3.9.6): white, fully metallic, fully rough, opaque.
    fn default() -> Self {
        Material {
            name: None,
            base_color_factor: Vec4::ONE,
            base_color_texture: None,
            metallic_factor: 1.0,
            roughness_factor: 1.0,
            metallic_roughness_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            occlusion_texture: None,
            emissive_factor: Vec3::ZERO,
            emissive_texture: None,
            alpha_mode: AlphaMode::Opaque,
            double_sided: false,
        }
    }
}

/// A decoded image: `width * height * 4` bytes, rows top to bottom.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Image {
    pub name: Option<String>,
    pub width: u32,
    pub height: u32,
    pub rgba8: Vec<u8>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Filter {
    Nearest,
    #[default]
    Linear,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Wrap {
    ClampToEdge,
    MirroredRepeat,
    #[default]
    Repeat,
}

/// Texture sampling state (glTF 2.0 §3.8.4); `mipmap` is the min filter's mip mode, if any.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TextureSampler {
    pub mag_filter: Filter,
    pub min_filter: Filter,
    pub mipmap: Option<Filter>,
    pub wrap_s: Wrap,
    pub wrap_t: Wrap,
}

/// An image plus how to sample it.
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    pub name: Option<String>,
    /// Index into [`Model::images`](crate::model::Model::images); None when the source image
    /// was not loaded (e.g. images skipped on import).
    pub image: Option<usize>,
    pub sampler: TextureSampler,
}
