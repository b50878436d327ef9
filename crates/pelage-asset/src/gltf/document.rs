//! From bytes to `gltf::json::Root`: the GLB container (glTF 2.0 §4.4) with every length checked
//! against the bytes present, and the JSON read leniently.
//!
//! The JSON is read first as a plain `serde_json::Value` (serde_json bounds nesting at 128
//! levels), so that what glTF allows but `gltf::json`'s types cannot hold is rewritten before
//! they see it: animation channels without a target node (KHR_animation_pointer) are dropped,
//! and an EXT_texture_webp source becomes the texture's `source`. Here too the extensions are
//! listed: every name in `extensionsUsed` or on any object's `extensions`, those pelage ignores,
//! and a refusal for a required one it cannot apply.

use std::collections::BTreeSet;

use gltf::json;
use serde_json::Value;

use super::{Log, Problem};

/// Extensions pelage applies (a file may require these):
/// - `KHR_mesh_quantization`: integer and normalized-integer vertex attributes;
/// - `EXT_texture_webp`: WebP images (the `source` in the texture's extension);
/// - `KHR_texture_transform`: baked into TEXCOORD_0 per primitive (see the material module);
/// - `KHR_lights_punctual`: directional, point and spot lights.
pub const SUPPORTED_EXTENSIONS: &[&str] = &[
    "EXT_texture_webp",
    "KHR_lights_punctual",
    "KHR_mesh_quantization",
    "KHR_texture_transform",
    // The groom and fur preset a .glb carries (`fur_extension`, read beside the import).
    "PELAGE_fur",
];

/// A GLB container that does not hold together.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GlbError {
    /// Fewer than 12 bytes: no room for the GLB header (magic, version, length).
    #[error("{actual} bytes is shorter than the 12-byte GLB header")]
    Header {
        /// The file's size, in bytes.
        actual: usize,
    },
    /// The header's version is not 2.
    #[error("GLB version {0}; only version 2 is glTF 2.0")]
    Version(u32),
    /// The header's total length is under 12 or more than the bytes present.
    #[error("header says the file is {declared} bytes, but it is {actual}")]
    Length {
        /// The length in the header, in bytes.
        declared: u64,
        /// The file's size, in bytes.
        actual: usize,
    },
    /// A chunk's 8-byte header or its data runs past the container's end; also a container with
    /// no chunk at all (chunk 0, offset 12).
    #[error(
        "chunk {chunk} at byte {offset}: {needed} bytes needed for its {what}, {available} left"
    )]
    Truncated {
        /// The chunk's position, from 0.
        chunk: usize,
        /// The byte where the chunk starts.
        offset: usize,
        /// What does not fit: `header` or `data`.
        what: &'static str,
        /// Bytes it needs.
        needed: u64,
        /// Bytes left from `offset` to the container's end.
        available: usize,
    },
    /// The first chunk's type is not `JSON`.
    #[error("the first chunk is {found:?}, not JSON")]
    FirstChunk {
        /// Its type, as four characters.
        found: String,
    },
    /// The JSON chunk is not valid UTF-8.
    #[error("the JSON chunk is not UTF-8 text")]
    Utf8,
}

/// The document and what was learnt on the way.
pub(super) struct Parsed {
    pub root: json::Root,
    /// The GLB binary chunk, if any.
    pub bin: Option<Vec<u8>>,
    pub extensions_used: Vec<String>,
    pub extensions_ignored: Vec<String>,
}

const JSON_CHUNK: u32 = 0x4E4F_534A;
const BIN_CHUNK: u32 = 0x004E_4942;

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let b = bytes.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Splits a GLB into its JSON chunk and (first) BIN chunk; other chunk types are skipped
/// (§4.4.3: clients must ignore unknown chunks).
pub fn split_glb(bytes: &[u8]) -> Result<(&[u8], Option<&[u8]>), GlbError> {
    let header = |at| {
        u32_at(bytes, at).ok_or(GlbError::Header {
            actual: bytes.len(),
        })
    };
    let version = header(4)?;
    if version != 2 {
        return Err(GlbError::Version(version));
    }
    let declared = header(8)? as u64;
    if declared > bytes.len() as u64 || declared < 12 {
        return Err(GlbError::Length {
            declared,
            actual: bytes.len(),
        });
    }
    // Trailing bytes beyond the declared length are not part of the container.
    let bytes = &bytes[..declared as usize];
    let mut offset = 12;
    let (mut json, mut bin) = (None, None);
    let mut chunk = 0;
    while offset < bytes.len() {
        let left = bytes.len() - offset;
        let truncated = |what, needed: u64| GlbError::Truncated {
            chunk,
            offset,
            what,
            needed,
            available: left,
        };
        if left < 8 {
            return Err(truncated("header", 8));
        }
        let (Some(length), Some(kind)) = (u32_at(bytes, offset), u32_at(bytes, offset + 4)) else {
            return Err(truncated("header", 8));
        };
        let start = offset + 8;
        if length as u64 > (bytes.len() - start) as u64 {
            return Err(truncated("data", length as u64));
        }
        let data = &bytes[start..start + length as usize];
        match (chunk, kind) {
            (0, JSON_CHUNK) => json = Some(data),
            (0, other) => {
                return Err(GlbError::FirstChunk {
                    found: String::from_utf8_lossy(&other.to_le_bytes()).into_owned(),
                });
            }
            (_, BIN_CHUNK) if bin.is_none() => bin = Some(data),
            _ => {}
        }
        // Chunks start on 4-byte boundaries; a writer that did not pad is tolerated.
        offset = start + length as usize;
        chunk += 1;
    }
    let json = json.ok_or(GlbError::Truncated {
        chunk: 0,
        offset: 12,
        what: "header",
        needed: 8,
        available: 0,
    })?;
    Ok((json, bin))
}

/// Parses a .gltf (JSON) or .glb file.
pub(super) fn parse(bytes: &[u8], log: &mut Log) -> Result<Parsed, Problem> {
    let (text, bin) = if bytes.starts_with(b"glTF") {
        let (json, bin) = split_glb(bytes)?;
        (json, bin.map(<[u8]>::to_vec))
    } else {
        (bytes, None)
    };
    let text = match text.strip_prefix(b"\xEF\xBB\xBF") {
        Some(rest) => {
            log.repair(
                "the JSON starts with a byte order mark, which glTF forbids; skipped".into(),
            );
            rest
        }
        None => text,
    };
    if std::str::from_utf8(text).is_err() {
        return Err(if bin.is_some() {
            Problem::Glb(GlbError::Utf8)
        } else {
            Problem::Json {
                path: String::new(),
                message: "the file is neither GLB nor UTF-8 JSON text".into(),
            }
        });
    }
    let mut value: Value = serde_json::from_slice(text).map_err(|e| Problem::Json {
        path: String::new(),
        message: e.to_string(),
    })?;
    if !value.is_object() {
        return Err(Problem::Json {
            path: String::new(),
            message: "the document is not a JSON object".into(),
        });
    }
    let mut used = BTreeSet::new();
    collect_extensions(&value, &mut used);
    if let Some(list) = value.get("extensionsUsed").and_then(Value::as_array) {
        used.extend(list.iter().filter_map(Value::as_str).map(str::to_owned));
    }
    if let Some(list) = value.get("extensionsRequired").and_then(Value::as_array) {
        for (i, name) in list.iter().enumerate() {
            let Some(name) = name.as_str() else { continue };
            used.insert(name.to_owned());
            if !SUPPORTED_EXTENSIONS.contains(&name) {
                return Err(Problem::UnsupportedExtension {
                    path: format!("extensionsRequired[{i}]"),
                    extension: name.to_owned(),
                });
            }
        }
    }
    rewrite(&mut value, log);
    // Through text again: `gltf::json` keeps some extensions as `RawValue`, which only a
    // text deserializer can produce.
    let text = serde_json::to_vec(&value).map_err(|e| Problem::Json {
        path: String::new(),
        message: e.to_string(),
    })?;
    let de = &mut serde_json::Deserializer::from_slice(&text);
    let root: json::Root = serde_path_to_error::deserialize(de).map_err(|e| {
        // The line and column are those of the rewritten text; the path is what helps.
        let message = e.inner().to_string();
        let message = match message.rsplit_once(" at line ") {
            Some((m, _)) => m.to_owned(),
            None => message,
        };
        Problem::Json {
            path: e.path().to_string(),
            message,
        }
    })?;
    let extensions_ignored = used
        .iter()
        .filter(|e| !SUPPORTED_EXTENSIONS.contains(&e.as_str()))
        .cloned()
        .collect();
    Ok(Parsed {
        root,
        bin,
        extensions_used: used.into_iter().collect(),
        extensions_ignored,
    })
}

/// Every key of every `extensions` object in the document.
fn collect_extensions(value: &Value, out: &mut BTreeSet<String>) {
    match value {
        Value::Object(map) => {
            for (key, v) in map {
                if key == "extensions"
                    && let Value::Object(ext) = v
                {
                    out.extend(ext.keys().cloned());
                }
                collect_extensions(v, out);
            }
        }
        Value::Array(list) => list.iter().for_each(|v| collect_extensions(v, out)),
        _ => {}
    }
}

/// Rewrites what glTF allows but `gltf::json` cannot deserialize.
fn rewrite(doc: &mut Value, log: &mut Log) {
    if let Some(anims) = doc.get_mut("animations").and_then(Value::as_array_mut) {
        for (a, anim) in anims.iter_mut().enumerate() {
            let Some(channels) = anim.get_mut("channels").and_then(Value::as_array_mut) else {
                continue;
            };
            let mut c = 0;
            channels.retain(|ch| {
                let target = ch.get("target");
                let keep = target.is_none_or(|t| t.get("node").is_some());
                if !keep {
                    let pointer = target
                        .and_then(|t| t.get("extensions"))
                        .and_then(|e| e.get("KHR_animation_pointer"))
                        .is_some();
                    log.warn(format!(
                        "animations[{a}].channels[{c}]: targets no node{}; channel ignored",
                        if pointer {
                            " (KHR_animation_pointer)"
                        } else {
                            ""
                        }
                    ));
                }
                c += 1;
                keep
            });
        }
    }
    if let Some(textures) = doc.get_mut("textures").and_then(Value::as_array_mut) {
        for t in textures.iter_mut() {
            let webp = t
                .get("extensions")
                .and_then(|e| e.get("EXT_texture_webp"))
                .and_then(|w| w.get("source"))
                .filter(|s| s.is_u64())
                .cloned();
            if let (Some(source), Some(obj)) = (webp, t.as_object_mut()) {
                // The WebP image is preferred; `source`, when present, is only its fallback.
                obj.insert("source".into(), source);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glb_lengths_are_checked() {
        assert_eq!(split_glb(b"glTF"), Err(GlbError::Header { actual: 4 }));
        let mut glb = b"glTF\x02\0\0\0\x1c\0\0\0".to_vec();
        glb.extend_from_slice(&4u32.to_le_bytes());
        glb.extend_from_slice(b"JSON{}  ");
        glb.extend_from_slice(&[0; 4]);
        assert!(matches!(
            split_glb(&glb),
            Err(GlbError::Truncated { chunk: 1, .. })
        ));
        glb[8] = 24;
        let (json, bin) = split_glb(&glb).unwrap();
        assert_eq!(json, b"{}  ");
        assert_eq!(bin, None);
        glb[8] = 200;
        assert!(matches!(split_glb(&glb), Err(GlbError::Length { .. })));
    }
}
