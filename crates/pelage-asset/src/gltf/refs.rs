//! Every index in the document checked against the array it points into, and every enum value
//! checked to be one glTF defines, before any converter looks anything up. Errors name the JSON
//! path of the offending value. This replaces `gltf`'s own validation, which refuses valid
//! files (textures without `source`, accessors without `bufferView`, …) and indexes arrays
//! before checking some indices.
//!
//! Tolerated here (the converters decide what they mean): a texture without `source`, an
//! accessor without `bufferView`, unknown attribute semantics, unknown light types, an unknown
//! sampler filter or wrap mode (repaired to the default), an unknown animation path.

use gltf::json::{self, validation::Checked};

use super::{Log, Problem};

fn check<T>(
    list: &[T],
    index: json::Index<T>,
    what: &'static str,
    path: impl FnOnce() -> String,
) -> Result<(), Problem> {
    if index.value() < list.len() {
        Ok(())
    } else {
        Err(Problem::Index {
            path: path(),
            what,
            index: index.value() as u64,
            count: list.len(),
        })
    }
}

fn valid<T>(value: &Checked<T>, path: impl FnOnce() -> String, what: &str) -> Result<(), Problem> {
    match value {
        Checked::Valid(_) => Ok(()),
        Checked::Invalid => Err(Problem::Invalid {
            place: path(),
            reason: format!("not a valid {what}"),
        }),
    }
}

/// Checks `root`; logs what it repairs in place.
pub(super) fn check_all(root: &json::Root, log: &mut Log) -> Result<(), Problem> {
    let r = root;
    if let Some(s) = r.scene {
        check(&r.scenes, s, "scene", || "scene".into())?;
    }
    for (i, s) in r.scenes.iter().enumerate() {
        for (j, &n) in s.nodes.iter().enumerate() {
            check(&r.nodes, n, "node", || format!("scenes[{i}].nodes[{j}]"))?;
        }
    }
    let lights = r
        .extensions
        .as_ref()
        .and_then(|e| e.khr_lights_punctual.as_ref())
        .map_or(&[][..], |l| &l.lights[..]);
    for (i, n) in r.nodes.iter().enumerate() {
        let p = |f: &str| format!("nodes[{i}].{f}");
        if let Some(c) = n.camera {
            check(&r.cameras, c, "camera", || p("camera"))?;
        }
        if let Some(m) = n.mesh {
            check(&r.meshes, m, "mesh", || p("mesh"))?;
        }
        if let Some(s) = n.skin {
            check(&r.skins, s, "skin", || p("skin"))?;
        }
        for (j, &c) in n.children.iter().flatten().enumerate() {
            check(&r.nodes, c, "node", || p(&format!("children[{j}]")))?;
        }
        if let Some(l) = n
            .extensions
            .as_ref()
            .and_then(|e| e.khr_lights_punctual.as_ref())
        {
            check(lights, l.light, "light", || {
                p("extensions.KHR_lights_punctual.light")
            })?;
        }
    }
    for (i, m) in r.meshes.iter().enumerate() {
        for (j, prim) in m.primitives.iter().enumerate() {
            let p = |f: &str| format!("meshes[{i}].primitives[{j}].{f}");
            for (semantic, &a) in &prim.attributes {
                let name = match semantic {
                    Checked::Valid(s) => s.to_string(),
                    Checked::Invalid => "(unknown semantic)".into(),
                };
                check(&r.accessors, a, "accessor", || {
                    p(&format!("attributes.{name}"))
                })?;
            }
            if let Some(a) = prim.indices {
                check(&r.accessors, a, "accessor", || p("indices"))?;
            }
            if let Some(m) = prim.material {
                check(&r.materials, m, "material", || p("material"))?;
            }
            valid(&prim.mode, || p("mode"), "primitive mode (0 to 6)")?;
            for (k, t) in prim.targets.iter().flatten().enumerate() {
                for (name, a) in [
                    ("POSITION", t.positions),
                    ("NORMAL", t.normals),
                    ("TANGENT", t.tangents),
                ] {
                    if let Some(a) = a {
                        check(&r.accessors, a, "accessor", || {
                            p(&format!("targets[{k}].{name}"))
                        })?;
                    }
                }
            }
        }
    }
    for (i, s) in r.skins.iter().enumerate() {
        let p = |f: &str| format!("skins[{i}].{f}");
        if let Some(a) = s.inverse_bind_matrices {
            check(&r.accessors, a, "accessor", || p("inverseBindMatrices"))?;
        }
        for (j, &n) in s.joints.iter().enumerate() {
            check(&r.nodes, n, "node", || p(&format!("joints[{j}]")))?;
        }
        if let Some(n) = s.skeleton {
            check(&r.nodes, n, "node", || p("skeleton"))?;
        }
    }
    for (i, a) in r.animations.iter().enumerate() {
        for (j, c) in a.channels.iter().enumerate() {
            let p = |f: &str| format!("animations[{i}].channels[{j}].{f}");
            check(&a.samplers, c.sampler, "sampler", || p("sampler"))?;
            check(&r.nodes, c.target.node, "node", || p("target.node"))?;
        }
        for (j, s) in a.samplers.iter().enumerate() {
            let p = |f: &str| format!("animations[{i}].samplers[{j}].{f}");
            check(&r.accessors, s.input, "accessor", || p("input"))?;
            check(&r.accessors, s.output, "accessor", || p("output"))?;
            valid(&s.interpolation, || p("interpolation"), "interpolation")?;
        }
    }
    for (i, a) in r.accessors.iter().enumerate() {
        let p = |f: &str| format!("accessors[{i}].{f}");
        if let Some(v) = a.buffer_view {
            check(&r.buffer_views, v, "buffer view", || p("bufferView"))?;
        }
        valid(&a.component_type, || p("componentType"), "component type")?;
        valid(&a.type_, || p("type"), "accessor type")?;
        if let Some(s) = &a.sparse {
            check(
                &r.buffer_views,
                s.indices.buffer_view,
                "buffer view",
                || p("sparse.indices.bufferView"),
            )?;
            check(&r.buffer_views, s.values.buffer_view, "buffer view", || {
                p("sparse.values.bufferView")
            })?;
            valid(
                &s.indices.component_type,
                || p("sparse.indices.componentType"),
                "sparse index type (5121, 5123 or 5125)",
            )?;
        }
    }
    for (i, v) in r.buffer_views.iter().enumerate() {
        check(&r.buffers, v.buffer, "buffer", || {
            format!("bufferViews[{i}].buffer")
        })?;
    }
    for (i, img) in r.images.iter().enumerate() {
        let p = |f: &str| format!("images[{i}].{f}");
        match (&img.uri, img.buffer_view) {
            (None, None) => {
                return Err(Problem::Invalid {
                    place: format!("images[{i}]"),
                    reason: "has neither uri nor bufferView, so there is no image data".into(),
                });
            }
            (Some(_), Some(_)) => log.repair(format!(
                "images[{i}] has both uri and bufferView (glTF allows one); bufferView used"
            )),
            _ => {}
        }
        if let Some(v) = img.buffer_view {
            check(&r.buffer_views, v, "buffer view", || p("bufferView"))?;
        }
    }
    for (i, t) in r.textures.iter().enumerate() {
        let p = |f: &str| format!("textures[{i}].{f}");
        if let Some(s) = t.sampler {
            check(&r.samplers, s, "sampler", || p("sampler"))?;
        }
        if !no_source(t) {
            check(&r.images, t.source, "image", || p("source"))?;
        }
    }
    for (i, m) in r.materials.iter().enumerate() {
        let p = |f: &str| format!("materials[{i}].{f}");
        let pbr = &m.pbr_metallic_roughness;
        for (name, info) in [
            (
                "pbrMetallicRoughness.baseColorTexture",
                &pbr.base_color_texture,
            ),
            (
                "pbrMetallicRoughness.metallicRoughnessTexture",
                &pbr.metallic_roughness_texture,
            ),
            ("emissiveTexture", &m.emissive_texture),
        ] {
            if let Some(info) = info {
                check(&r.textures, info.index, "texture", || {
                    p(&format!("{name}.index"))
                })?;
            }
        }
        if let Some(n) = &m.normal_texture {
            check(&r.textures, n.index, "texture", || p("normalTexture.index"))?;
        }
        if let Some(o) = &m.occlusion_texture {
            check(&r.textures, o.index, "texture", || {
                p("occlusionTexture.index")
            })?;
        }
        valid(&m.alpha_mode, || p("alphaMode"), "alpha mode")?;
    }
    for (i, c) in r.cameras.iter().enumerate() {
        valid(&c.type_, || format!("cameras[{i}].type"), "camera type")?;
    }
    Ok(())
}

/// Whether a texture gives no `source` (allowed: an extension such as KHR_texture_basisu may
/// supply the image). `gltf::json` marks an absent source with `u32::MAX`.
pub(super) fn no_source(t: &json::Texture) -> bool {
    t.source.value() == u32::MAX as usize
}
