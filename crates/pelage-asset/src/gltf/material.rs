//! glTF materials, textures, samplers and images (glTF 2.0 §3.8, §3.9) to pelage-core types.
//! Images (PNG, JPEG, GIF, WebP; from buffer views, data URIs or files beside the asset) are
//! decoded to RGBA8 with the `image` crate under explicit size limits and the decode budget.
//!
//! A texture without an image pelage can read (no `source`, the image given only by an
//! extension such as KHR_texture_basisu) keeps `image: None`: it is drawn as if absent.
//!
//! KHR_texture_transform is applied by baking it into the texture coordinates: pelage meshes
//! carry TEXCOORD_0 only, and every map of a pelage material samples it, so each material yields
//! one transform for its primitives' TEXCOORD_0 ([`UvTransform`]). When a material's maps carry
//! different transforms, the base colour's wins (the one a viewer sees) and a warning says so.
//! Only `textureInfo`s are read (base colour, metallic-roughness, emissive); a transform on a
//! normal or occlusion texture is not, and is warned about.

use glam::{Affine2, Vec2, Vec3, Vec4};
use gltf::json::texture::{MagFilter, MinFilter, WrappingMode};
use gltf::json::{self, validation::Checked};
use pelage_core::material::{
    AlphaMode, Filter, Image, Material, Texture, TextureRef, TextureSampler, Wrap,
};

use super::{Context, Log, Problem, buffers, refs};

/// The affine map applied to a material's TEXCOORD_0 (KHR_texture_transform: uv' = T R S uv).
pub(super) type UvTransform = Affine2;

type Converted = (
    Vec<Image>,
    Vec<Texture>,
    Vec<Material>,
    Vec<Option<UvTransform>>,
);

pub(super) fn convert(cx: &Context, log: &mut Log) -> Result<Converted, Problem> {
    let root = cx.root;
    let mut images = Vec::new();
    let mut image_slot = vec![None; root.images.len()];
    if cx.options.load_images {
        for (index, img) in root.images.iter().enumerate() {
            image_slot[index] = Some(images.len());
            images.push(decode(cx, index, img)?);
        }
    }
    let mut textures = Vec::with_capacity(root.textures.len());
    for (t, tex) in root.textures.iter().enumerate() {
        let default = json::texture::Sampler::default();
        let s = match tex.sampler {
            Some(i) => super::get(
                &root.samplers,
                i,
                || format!("textures[{t}].sampler"),
                "sampler",
            )?,
            None => &default,
        };
        let place = format!("samplers[{}]", tex.sampler.map_or(0, |s| s.value()));
        textures.push(Texture {
            name: tex.name.clone(),
            image: if refs::no_source(tex) {
                None
            } else {
                image_slot.get(tex.source.value()).copied().flatten()
            },
            sampler: sampler(s, &place, log),
        });
    }
    let mut materials = Vec::with_capacity(root.materials.len());
    let mut transforms = Vec::with_capacity(root.materials.len());
    for (i, m) in root.materials.iter().enumerate() {
        let (material, transform) = material(i, m, log);
        materials.push(material);
        transforms.push(transform);
    }
    Ok((images, textures, materials, transforms))
}

fn sampler(s: &json::texture::Sampler, place: &str, log: &mut Log) -> TextureSampler {
    let mut wrap = |w: &Checked<WrappingMode>, axis: &str| match w {
        Checked::Valid(WrappingMode::ClampToEdge) => Wrap::ClampToEdge,
        Checked::Valid(WrappingMode::MirroredRepeat) => Wrap::MirroredRepeat,
        Checked::Valid(WrappingMode::Repeat) => Wrap::Repeat,
        Checked::Invalid => {
            log.repair(format!("{place}.{axis}: unknown wrap mode; REPEAT used"));
            Wrap::Repeat
        }
    };
    let wrap_s = wrap(&s.wrap_s, "wrapS");
    let wrap_t = wrap(&s.wrap_t, "wrapT");
    let (min_filter, mipmap) = match s.min_filter {
        None => (Filter::Linear, Some(Filter::Linear)),
        Some(Checked::Valid(f)) => match f {
            MinFilter::Nearest => (Filter::Nearest, None),
            MinFilter::Linear => (Filter::Linear, None),
            MinFilter::NearestMipmapNearest => (Filter::Nearest, Some(Filter::Nearest)),
            MinFilter::LinearMipmapNearest => (Filter::Linear, Some(Filter::Nearest)),
            MinFilter::NearestMipmapLinear => (Filter::Nearest, Some(Filter::Linear)),
            MinFilter::LinearMipmapLinear => (Filter::Linear, Some(Filter::Linear)),
        },
        Some(Checked::Invalid) => {
            log.repair(format!("{place}.minFilter: unknown filter; trilinear used"));
            (Filter::Linear, Some(Filter::Linear))
        }
    };
    let mag_filter = match s.mag_filter {
        Some(Checked::Valid(MagFilter::Nearest)) => Filter::Nearest,
        Some(Checked::Invalid) => {
            log.repair(format!("{place}.magFilter: unknown filter; LINEAR used"));
            Filter::Linear
        }
        _ => Filter::Linear,
    };
    TextureSampler {
        mag_filter,
        min_filter,
        mipmap,
        wrap_s,
        wrap_t,
    }
}

/// A texture transform as an affine map, with its texCoord override; None when it is the
/// identity or not finite (then warned about by the caller).
fn transform_of(info: &json::texture::Info) -> (Option<UvTransform>, Option<u32>) {
    let Some(t) = info
        .extensions
        .as_ref()
        .and_then(|e| e.texture_transform.as_ref())
    else {
        return (None, None);
    };
    let a = Affine2::from_scale_angle_translation(
        Vec2::from(t.scale.0),
        t.rotation.0,
        Vec2::from(t.offset.0),
    );
    let a = (a != Affine2::IDENTITY).then_some(a);
    (a, t.tex_coord)
}

fn material(i: usize, m: &json::Material, log: &mut Log) -> (Material, Option<UvTransform>) {
    let place = format!("materials[{i}]");
    let pbr = &m.pbr_metallic_roughness;
    // (name, info) of every textureInfo, for the transform.
    let infos = [
        ("baseColorTexture", pbr.base_color_texture.as_ref()),
        (
            "metallicRoughnessTexture",
            pbr.metallic_roughness_texture.as_ref(),
        ),
        ("emissiveTexture", m.emissive_texture.as_ref()),
    ];
    let mut chosen: Option<(&str, Option<UvTransform>)> = None;
    for (name, info) in infos {
        let Some(info) = info else { continue };
        let (t, _) = transform_of(info);
        if t.is_some_and(|t| !t.is_finite()) {
            log.repair(format!(
                "{place}.{name}: KHR_texture_transform is not finite; not applied"
            ));
            continue;
        }
        match chosen {
            None => chosen = Some((name, t)),
            Some((first, kept)) if kept != t => log.warn(format!(
                "{place}: {name} has a different KHR_texture_transform from {first}; \
                 pelage bakes one per material, {first}'s"
            )),
            _ => {}
        }
    }
    let tref = |info: &json::texture::Info| TextureRef {
        texture: info.index.value(),
        tex_coord: transform_of(info).1.unwrap_or(info.tex_coord),
    };
    let alpha_mode = match m.alpha_mode {
        Checked::Valid(json::material::AlphaMode::Mask) => AlphaMode::Mask {
            cutoff: m.alpha_cutoff.map_or(0.5, |c| c.0),
        },
        Checked::Valid(json::material::AlphaMode::Blend) => AlphaMode::Blend,
        _ => AlphaMode::Opaque,
    };
    let material = Material {
        name: m.name.clone(),
        base_color_factor: finite4(Vec4::from(pbr.base_color_factor.0), Vec4::ONE, &place, log),
        base_color_texture: pbr.base_color_texture.as_ref().map(tref),
        metallic_factor: finite(pbr.metallic_factor.0, 1.0, &place, log),
        roughness_factor: finite(pbr.roughness_factor.0, 1.0, &place, log),
        metallic_roughness_texture: pbr.metallic_roughness_texture.as_ref().map(tref),
        normal_texture: m.normal_texture.as_ref().map(|n| TextureRef {
            texture: n.index.value(),
            tex_coord: n.tex_coord,
        }),
        normal_scale: m
            .normal_texture
            .as_ref()
            .map_or(1.0, |n| finite(n.scale, 1.0, &place, log)),
        occlusion_texture: m.occlusion_texture.as_ref().map(|o| TextureRef {
            texture: o.index.value(),
            tex_coord: o.tex_coord,
        }),
        emissive_factor: finite4(
            Vec3::from(m.emissive_factor.0).extend(0.0),
            Vec4::ZERO,
            &place,
            log,
        )
        .truncate(),
        emissive_texture: m.emissive_texture.as_ref().map(tref),
        alpha_mode,
        double_sided: m.double_sided,
    };
    (material, chosen.and_then(|(_, t)| t))
}

fn finite(v: f32, default: f32, place: &str, log: &mut Log) -> f32 {
    if v.is_finite() {
        v
    } else {
        log.repair(format!("{place}: a factor is not finite; {default} used"));
        default
    }
}

fn finite4(v: Vec4, default: Vec4, place: &str, log: &mut Log) -> Vec4 {
    if v.is_finite() {
        v
    } else {
        log.repair(format!(
            "{place}: a colour factor is not finite; {default} used"
        ));
        default
    }
}

fn decode(cx: &Context, image: usize, img: &json::Image) -> Result<Image, Problem> {
    let fail = |reason: String| Problem::Image { image, reason };
    let owned;
    let bytes: &[u8] = match (img.buffer_view, &img.uri) {
        (Some(view), _) => {
            let v = super::get(
                &cx.root.buffer_views,
                view,
                || format!("images[{image}].bufferView"),
                "buffer view",
            )?;
            let data = cx
                .buffers
                .get(v.buffer.value())
                .ok_or_else(|| fail("buffer not loaded".into()))?;
            let start = v.byte_offset.map_or(0, |o| o.0);
            let end = start
                .checked_add(v.byte_length.0)
                .filter(|&e| e <= data.len() as u64)
                .ok_or_else(|| {
                    fail(format!(
                        "buffer view {} (offset {start}, length {}) exceeds its buffer ({} bytes)",
                        view.value(),
                        v.byte_length.0,
                        data.len()
                    ))
                })?;
            &data[start as usize..end as usize]
        }
        (None, Some(uri)) => {
            owned = buffers::load_uri(uri, cx.base, cx.options.max_file_bytes)
                .map_err(|e| fail(e.to_string()))?;
            &owned
        }
        (None, None) => return Err(fail("has neither uri nor bufferView".into())),
    };
    let reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| fail(format!("cannot identify the format: {e}")))?;
    if reader.format().is_none() {
        return Err(fail(format!(
            "not a PNG, JPEG, GIF or WebP image{}",
            img.mime_type
                .as_ref()
                .map(|m| format!(" (mimeType {:?})", m.0))
                .unwrap_or_default()
        )));
    }
    let mut reader = reader;
    let side = cx.options.max_image_side;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(side);
    limits.max_image_height = Some(side);
    let place = format!("images[{image}]");
    // The decoder's own buffers and the RGBA8 copy both come out of the decode budget.
    let left = cx.budget.get();
    limits.max_alloc = Some((u64::from(side) * u64::from(side) * 4 + (64 << 20)).min(left / 2));
    reader.limits(limits);
    let decoded = reader
        .decode()
        .map_err(|e| fail(format!("cannot decode: {e}")))?;
    let rgba_bytes = u64::from(decoded.width()) * u64::from(decoded.height()) * 4;
    cx.spend(&place, rgba_bytes.saturating_mul(2))?;
    let decoded = decoded.to_rgba8();
    Ok(Image {
        name: img.name.clone(),
        width: decoded.width(),
        height: decoded.height(),
        rgba8: decoded.into_raw(),
    })
}
