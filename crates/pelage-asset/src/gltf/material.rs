//! glTF materials, textures, samplers and images (glTF 2.0 §3.8, §3.9) to pelage-core types.
//! Images (PNG, JPEG; from buffer views, data URIs or files beside the asset) are decoded to
//! RGBA8 with the `image` crate under explicit size limits.

use glam::{Vec3, Vec4};
use gltf::texture::{MagFilter, MinFilter, WrappingMode};
use pelage_core::material::{
    AlphaMode, Filter, Image, Material, Texture, TextureRef, TextureSampler, Wrap,
};

use super::{Context, Problem, buffers};

type Converted = (Vec<Image>, Vec<Texture>, Vec<Material>);

pub(super) fn convert(cx: &Context, warnings: &mut Vec<String>) -> Result<Converted, Problem> {
    let mut images = Vec::new();
    let mut image_slot = vec![None; cx.doc.images().len()];
    if cx.options.load_images {
        for img in cx.doc.images() {
            image_slot[img.index()] = Some(images.len());
            images.push(decode(cx, &img)?);
        }
    }
    let textures = cx
        .doc
        .textures()
        .map(|t| {
            let s = t.sampler();
            let wrap = |w| match w {
                WrappingMode::ClampToEdge => Wrap::ClampToEdge,
                WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
                WrappingMode::Repeat => Wrap::Repeat,
            };
            let (min_filter, mipmap) = match s.min_filter() {
                None => (Filter::Linear, Some(Filter::Linear)),
                Some(MinFilter::Nearest) => (Filter::Nearest, None),
                Some(MinFilter::Linear) => (Filter::Linear, None),
                Some(MinFilter::NearestMipmapNearest) => (Filter::Nearest, Some(Filter::Nearest)),
                Some(MinFilter::LinearMipmapNearest) => (Filter::Linear, Some(Filter::Nearest)),
                Some(MinFilter::NearestMipmapLinear) => (Filter::Nearest, Some(Filter::Linear)),
                Some(MinFilter::LinearMipmapLinear) => (Filter::Linear, Some(Filter::Linear)),
            };
            Texture {
                name: t.name().map(str::to_owned),
                image: image_slot.get(t.source().index()).copied().flatten(),
                sampler: TextureSampler {
                    mag_filter: match s.mag_filter() {
                        Some(MagFilter::Nearest) => Filter::Nearest,
                        _ => Filter::Linear,
                    },
                    min_filter,
                    mipmap,
                    wrap_s: wrap(s.wrap_s()),
                    wrap_t: wrap(s.wrap_t()),
                },
            }
        })
        .collect();
    let tref = |i: gltf::texture::Info| TextureRef {
        texture: i.texture().index(),
        tex_coord: i.tex_coord(),
    };
    let materials = cx
        .doc
        .materials()
        .map(|m| {
            let pbr = m.pbr_metallic_roughness();
            if m.index().is_none() {
                warnings.push("default material used".into());
            }
            let nt = m.normal_texture();
            let ot = m.occlusion_texture();
            Material {
                name: m.name().map(str::to_owned),
                base_color_factor: Vec4::from(pbr.base_color_factor()),
                base_color_texture: pbr.base_color_texture().map(tref),
                metallic_factor: pbr.metallic_factor(),
                roughness_factor: pbr.roughness_factor(),
                metallic_roughness_texture: pbr.metallic_roughness_texture().map(tref),
                normal_texture: nt.as_ref().map(|n| TextureRef {
                    texture: n.texture().index(),
                    tex_coord: n.tex_coord(),
                }),
                normal_scale: nt.as_ref().map_or(1.0, |n| n.scale()),
                occlusion_texture: ot.map(|o| TextureRef {
                    texture: o.texture().index(),
                    tex_coord: o.tex_coord(),
                }),
                emissive_factor: Vec3::from(m.emissive_factor()),
                emissive_texture: m.emissive_texture().map(tref),
                alpha_mode: match m.alpha_mode() {
                    gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
                    gltf::material::AlphaMode::Mask => AlphaMode::Mask {
                        cutoff: m.alpha_cutoff().unwrap_or(0.5),
                    },
                    gltf::material::AlphaMode::Blend => AlphaMode::Blend,
                },
                double_sided: m.double_sided(),
            }
        })
        .collect();
    Ok((images, textures, materials))
}

fn decode(cx: &Context, img: &gltf::Image) -> Result<Image, Problem> {
    let image = img.index();
    let fail = |reason: String| Problem::Image { image, reason };
    let owned;
    let bytes: &[u8] = match img.source() {
        gltf::image::Source::View { view, .. } => {
            let data = cx
                .buffers
                .get(view.buffer().index())
                .ok_or_else(|| fail("buffer not loaded".into()))?;
            let end = view
                .offset()
                .checked_add(view.length())
                .filter(|&e| e <= data.len())
                .ok_or_else(|| {
                    fail(format!(
                        "buffer view {} (offset {}, length {}) exceeds its buffer ({} bytes)",
                        view.index(),
                        view.offset(),
                        view.length(),
                        data.len()
                    ))
                })?;
            &data[view.offset()..end]
        }
        gltf::image::Source::Uri { uri, .. } => {
            owned = buffers::load_uri(uri, cx.base, cx.options.max_file_bytes)
                .map_err(|e| fail(e.to_string()))?;
            &owned
        }
    };
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| fail(format!("cannot identify the format: {e}")))?;
    let side = cx.options.max_image_side;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(side);
    limits.max_image_height = Some(side);
    limits.max_alloc = Some(u64::from(side) * u64::from(side) * 4 + (64 << 20));
    reader.limits(limits);
    let decoded = reader
        .decode()
        .map_err(|e| fail(format!("cannot decode: {e}")))?
        .to_rgba8();
    Ok(Image {
        name: img.name().map(str::to_owned),
        width: decoded.width(),
        height: decoded.height(),
        rgba8: decoded.into_raw(),
    })
}
