//! Materials (glTF 2.0 §3.9, metallic-roughness PBR), textures and decoded images as plain data.
//!
//! Images are tightly packed RGBA8 (sRGB or linear as the material slot implies: base colour
//! is sRGB, normal and metallic-roughness maps are linear); decoding happens in pelage-asset,
//! never here. Sampler enums follow the glTF values; the renderer maps them to its own.

use glam::{Vec3, Vec4};

/// How alpha is interpreted (glTF 2.0 §3.9.4).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum AlphaMode {
    /// Alpha is ignored; the surface is fully opaque (the glTF default).
    #[default]
    Opaque,
    /// Alpha below `cutoff` is discarded (glTF default cutoff 0.5).
    Mask {
        /// Alpha threshold, 0..=1.
        cutoff: f32,
    },
    /// Alpha blends the surface over what is behind it.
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
    /// Name from the source file, if any.
    pub name: Option<String>,
    /// Linear RGBA multiplier of the base colour texture.
    pub base_color_factor: Vec4,
    /// sRGB base colour (RGB) and alpha (A), multiplied by `base_color_factor`.
    pub base_color_texture: Option<TextureRef>,
    /// Metalness, 0..=1; multiplies the texture's blue channel.
    pub metallic_factor: f32,
    /// Perceptual roughness, 0..=1; multiplies the texture's green channel.
    pub roughness_factor: f32,
    /// Blue = metalness, green = roughness.
    pub metallic_roughness_texture: Option<TextureRef>,
    /// Linear tangent-space normal map.
    pub normal_texture: Option<TextureRef>,
    /// Scales the normal map's X and Y.
    pub normal_scale: f32,
    /// Ambient occlusion in the red channel, linear.
    pub occlusion_texture: Option<TextureRef>,
    /// Linear RGB emitted light; multiplies the emissive texture.
    pub emissive_factor: Vec3,
    /// sRGB emissive colour, multiplied by `emissive_factor`.
    pub emissive_texture: Option<TextureRef>,
    /// How alpha is interpreted.
    pub alpha_mode: AlphaMode,
    /// Whether back faces are drawn too (no back-face culling).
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
    /// Name from the source file, if any.
    pub name: Option<String>,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Pixels, RGBA8, rows top to bottom, `width * height * 4` bytes.
    pub rgba8: Vec<u8>,
}

/// Texel filter of a sampler (glTF 2.0 §3.8.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Filter {
    /// The nearest texel (or mip level).
    Nearest,
    /// Linear interpolation between texels (or mip levels).
    #[default]
    Linear,
}

/// Texture coordinate wrap mode of a sampler (glTF 2.0 §3.8.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Wrap {
    /// Coordinates outside 0..=1 take the edge texel.
    ClampToEdge,
    /// The texture repeats, mirrored every other time.
    MirroredRepeat,
    /// The texture repeats.
    #[default]
    Repeat,
}

/// Texture sampling state (glTF 2.0 §3.8.4); `mipmap` is the min filter's mip mode, if any.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TextureSampler {
    /// Filter when the texture is magnified.
    pub mag_filter: Filter,
    /// Filter within a mip level when the texture is minified.
    pub min_filter: Filter,
    /// Filter between mip levels; None = no mipmapping.
    pub mipmap: Option<Filter>,
    /// Wrap mode along U (S).
    pub wrap_s: Wrap,
    /// Wrap mode along V (T).
    pub wrap_t: Wrap,
}

/// An image plus how to sample it.
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    /// Name from the source file, if any.
    pub name: Option<String>,
    /// Index into [`Model::images`](crate::model::Model::images); None when the source image
    /// was not loaded (e.g. images skipped on import).
    pub image: Option<usize>,
    /// How to sample it.
    pub sampler: TextureSampler,
}
