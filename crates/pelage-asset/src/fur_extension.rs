//! The glTF extension `PELAGE_fur`: a character's groom (its maps as PNG images in the file's
//! binary chunk) and its fur preset, carried inside the .glb itself.
//!
//! ```json
//! "extensionsUsed": ["PELAGE_fur"],
//! "extensions": { "PELAGE_fur": {
//!   "version": 1,
//!   "groom": { "lengthMax": 2.0, "uvSet": 0,
//!              "length": { "image": 3 }, "density": { "image": 4 }, "direction": { "image": 5 },
//!              "clump": { "image": 6 }, "color": { "image": 7 } },
//!   "preset": { "name": "built-in fur preset `fox`",
//!               "params": { ... }, "look": { ... }, "dynamics": { ... } } } }
//! ```
//!
//! Every map is optional, as are `groom` and `preset`; the images are ordinary glTF `images`
//! (`bufferView` + `mimeType: image/png`, or a `uri`) that no texture refers to. The extension is
//! listed in `extensionsUsed` and never in `extensionsRequired`: any glTF reader opens the file
//! and draws the character without fur. ARCHITECTURE.md ("The groom in a .glb") gives the
//! schema field by field, what is defaulted and what is refused.
//!
//! [`read_carried`] reads it back (`Ok(None)` when the file carries none); [`with_fur`] makes a
//! new .glb from an existing one with the extension added or replaced: the JSON chunk is
//! rewritten (same content; keys come out sorted and numbers in serde_json's shortest form),
//! the PNGs appended to the binary chunk (4-byte aligned, zero padding, `buffers[0].byteLength`
//! fixed), every other byte of the binary chunk kept. The images of a replaced extension are
//! dropped when they are the last images and buffer views of the file and the end of its
//! binary chunk, as this writer leaves them; else they stay, unreferenced.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use pelage_core::dynamics::FurDynamics;
use pelage_core::fur::FurParams;
use pelage_core::fur_look::FurLook;
use pelage_core::groom::{Groom, MAX_LENGTH_SCALE, MapKind};
use serde_json::{Map, Value, json};

use crate::fur_preset::FurPreset;
use crate::gltf::GlbError;
use crate::groom_maps::{decode_map, encode_map};
use crate::output::write_atomic;

/// The extension's name.
pub const EXTENSION: &str = "PELAGE_fur";
/// The version this pelage writes and reads.
pub const VERSION: u64 = 1;
/// The root's JSON path of the extension, for messages.
const ROOT: &str = "extensions.PELAGE_fur";

/// The fur a file carries.
#[derive(Debug, Clone, PartialEq)]
pub struct CarriedFur {
    /// Its groom (maps may be absent; an empty groom when the extension has none).
    pub groom: Groom,
    /// Its fur preset, if it carries one.
    pub preset: Option<FurPreset>,
}

/// A file whose fur could not be read or written: the file and what is wrong.
#[derive(Debug, thiserror::Error)]
#[error("{}: {problem}", file.display())]
pub struct FurExtError {
    /// The file.
    pub file: PathBuf,
    /// What is wrong.
    pub problem: ExtProblem,
}

/// What is wrong with a file's `PELAGE_fur`, or why it could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ExtProblem {
    /// The file could not be read.
    #[error("cannot read the file: {0}")]
    Read(std::io::Error),
    /// A GLB container that does not hold together.
    #[error("not a valid GLB container: {0}")]
    Glb(#[from] GlbError),
    /// Writing needs a .glb (the images go into its binary chunk).
    #[error("not a GLB file (the fur is written into .glb files only)")]
    NotGlb,
    /// The JSON is not text, not JSON, or not an object.
    #[error("not valid glTF JSON: {0}")]
    Json(String),
    /// A field of the extension (or one it refers to) is missing, of the wrong type or out of
    /// range; `path` is its JSON path (`extensions.PELAGE_fur.groom.density.image`).
    #[error("{path}: {reason}")]
    Field {
        /// Where.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// The file cannot take the images: its first buffer is not the binary chunk, or the
    /// result would pass GLB's 4 GiB.
    #[error("{0}")]
    Unwritable(String),
    /// Writing over the input.
    #[error("is the input: the output must be another file (inputs are never overwritten)")]
    SameFile,
    /// The output could not be written.
    #[error("{0}")]
    Output(#[from] crate::output::OutputError),
}

fn field(path: impl Into<String>, reason: impl Into<String>) -> ExtProblem {
    ExtProblem::Field {
        path: path.into(),
        reason: reason.into(),
    }
}

/// A JSON value's kind, in words.
fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

fn object<'a>(v: &'a Value, path: &str) -> Result<&'a Map<String, Value>, ExtProblem> {
    v.as_object()
        .ok_or_else(|| field(path, format!("{} where an object is expected", kind(v))))
}

/// `v` as an index (a whole number >= 0).
fn index(v: &Value, path: &str) -> Result<u64, ExtProblem> {
    v.as_u64().ok_or_else(|| {
        field(
            path,
            format!(
                "{v} is not an index (a whole number from 0); it is {}",
                kind(v)
            ),
        )
    })
}

/// `root[name][i]`, an object, or an error naming `path` (where the index was given).
fn element<'a>(
    root: &'a Value,
    name: &str,
    i: u64,
    path: &str,
) -> Result<&'a Map<String, Value>, ExtProblem> {
    let list = root.get(name).and_then(Value::as_array);
    let count = list.map_or(0, Vec::len);
    let item = list
        .and_then(|l| l.get(usize::try_from(i).ok()?))
        .ok_or_else(|| {
            field(
                path,
                format!(
                    "{i} is out of range ({count} {})",
                    if count == 1 {
                        name.trim_end_matches('s').replace("View", " view")
                    } else {
                        name.replace("View", " view")
                    }
                ),
            )
        })?;
    object(item, &format!("{name}[{i}]"))
}

/// The JSON document and binary chunk of `bytes` (GLB or .gltf text).
fn split(bytes: &[u8]) -> Result<(Value, Option<&[u8]>), ExtProblem> {
    let (text, bin) = if bytes.starts_with(b"glTF") {
        crate::gltf::split_glb(bytes)?
    } else {
        (bytes, None)
    };
    let text = text.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(text);
    let value: Value = serde_json::from_slice(text).map_err(|e| ExtProblem::Json(e.to_string()))?;
    if !value.is_object() {
        return Err(ExtProblem::Json("the document is not a JSON object".into()));
    }
    Ok((value, bin))
}

/// Reads the fur `path` carries (`Ok(None)` when it has no `PELAGE_fur`). External images and
/// buffers of a .gltf are read from its folder.
pub fn read_carried(path: &Path) -> Result<Option<CarriedFur>, FurExtError> {
    let err = |problem| FurExtError {
        file: path.to_owned(),
        problem,
    };
    let bytes = std::fs::read(path).map_err(|e| err(ExtProblem::Read(e)))?;
    let base = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
        _ => PathBuf::from("."),
    };
    read_carried_slice(&bytes, &base, &path.display().to_string()).map_err(err)
}

/// [`read_carried`] of bytes; `base` is where external files are looked up and `name` names
/// the file in the preset's source. Never panics.
pub fn read_carried_slice(
    bytes: &[u8],
    base: &Path,
    name: &str,
) -> Result<Option<CarriedFur>, ExtProblem> {
    let (doc, bin) = split(bytes)?;
    let Some(ext) = doc.get("extensions").and_then(|e| e.get(EXTENSION)) else {
        return Ok(None);
    };
    let ext = object(ext, ROOT)?;
    let version_path = format!("{ROOT}.version");
    match ext.get("version") {
        None => return Err(field(version_path, "missing (this pelage reads version 1)")),
        Some(v) => {
            let n = v.as_u64().ok_or_else(|| {
                field(
                    &version_path,
                    format!("{v} is not a version number; it is {}", kind(v)),
                )
            })?;
            if n != VERSION {
                return Err(field(
                    version_path,
                    format!("version {n}: this pelage reads version {VERSION} only"),
                ));
            }
        }
    }
    let groom = match ext.get("groom") {
        None => Groom::default(),
        Some(g) => read_groom(&doc, bin, base, g)?,
    };
    let preset = match ext.get("preset") {
        None => None,
        Some(p) => Some(read_preset(p, name)?),
    };
    Ok(Some(CarriedFur { groom, preset }))
}

fn read_groom(
    doc: &Value,
    bin: Option<&[u8]>,
    base: &Path,
    g: &Value,
) -> Result<Groom, ExtProblem> {
    let gpath = format!("{ROOT}.groom");
    let g = object(g, &gpath)?;
    let mut groom = Groom::default();
    if let Some(v) = g.get("lengthMax") {
        let path = format!("{gpath}.lengthMax");
        let x = v
            .as_f64()
            .ok_or_else(|| field(&path, format!("{v} is {}, not a number", kind(v))))?;
        let f = x as f32;
        if !(f.is_finite() && (1.0..=MAX_LENGTH_SCALE).contains(&f)) {
            return Err(field(
                path,
                format!("{v} is out of range 1..={MAX_LENGTH_SCALE}"),
            ));
        }
        groom.length_max = f;
    }
    if let Some(v) = g.get("uvSet") {
        let path = format!("{gpath}.uvSet");
        let n = index(v, &path)?;
        if n > 1 {
            return Err(field(
                path,
                format!("{n}: a groom's maps are in texture coordinate set 0 or 1"),
            ));
        }
        groom.tex_coord = n as u32;
    }
    for k in MapKind::ALL {
        let Some(m) = g.get(k.name()) else { continue };
        let mpath = format!("{gpath}.{}", k.name());
        let m = object(m, &mpath)?;
        let ipath = format!("{mpath}.image");
        let i = index(
            m.get("image")
                .ok_or_else(|| field(&ipath, "missing (the index of the map's image)"))?,
            &ipath,
        )?;
        let bytes = image_bytes(doc, bin, base, i, &ipath)?;
        let map = decode_map(&bytes, k).map_err(|p| field(&ipath, format!("images[{i}]: {p}")))?;
        *groom.map_mut(k) = Some(map);
    }
    groom.validate().map_err(|e| field(&gpath, e.to_string()))?;
    Ok(groom)
}

/// The encoded bytes of `images[i]`; `path` is where `i` was given.
fn image_bytes(
    doc: &Value,
    bin: Option<&[u8]>,
    base: &Path,
    i: u64,
    path: &str,
) -> Result<Vec<u8>, ExtProblem> {
    let image = element(doc, "images", i, path)?;
    let ipath = format!("images[{i}]");
    if let Some(mime) = image.get("mimeType")
        && mime.as_str() != Some("image/png")
    {
        return Err(field(
            format!("{ipath}.mimeType"),
            format!("{mime}: a groom map is an image/png"),
        ));
    }
    if let Some(uri) = image.get("uri") {
        let uri = uri
            .as_str()
            .ok_or_else(|| field(format!("{ipath}.uri"), "not a string"))?;
        return crate::gltf::buffers::load_uri(uri, base, 1 << 31)
            .map_err(|e| field(format!("{ipath}.uri"), e.to_string()));
    }
    let vpath = format!("{ipath}.bufferView");
    let v = index(
        image
            .get("bufferView")
            .ok_or_else(|| field(&ipath, "has neither uri nor bufferView"))?,
        &vpath,
    )?;
    let view = element(doc, "bufferViews", v, &vpath)?;
    let view_path = format!("bufferViews[{v}]");
    let b = index(
        view.get("buffer")
            .ok_or_else(|| field(format!("{view_path}.buffer"), "missing"))?,
        &format!("{view_path}.buffer"),
    )?;
    let offset = match view.get("byteOffset") {
        Some(o) => index(o, &format!("{view_path}.byteOffset"))?,
        None => 0,
    };
    let length = index(
        view.get("byteLength")
            .ok_or_else(|| field(format!("{view_path}.byteLength"), "missing"))?,
        &format!("{view_path}.byteLength"),
    )?;
    let bpath = format!("{view_path}.buffer");
    let buffer = element(doc, "buffers", b, &bpath)?;
    let data: Vec<u8> = match buffer.get("uri") {
        None if b == 0 => bin.map(<[u8]>::to_vec).ok_or_else(|| {
            field(
                &bpath,
                "buffer 0 has no uri and the file has no binary chunk",
            )
        })?,
        None => return Err(field(&bpath, format!("buffer {b} has no uri"))),
        Some(uri) => {
            let uri = uri
                .as_str()
                .ok_or_else(|| field(format!("buffers[{b}].uri"), "not a string"))?;
            crate::gltf::buffers::load_uri(uri, base, 1 << 31)
                .map_err(|e| field(format!("buffers[{b}].uri"), e.to_string()))?
        }
    };
    let end = offset.checked_add(length);
    match end {
        Some(end) if end <= data.len() as u64 => Ok(data[offset as usize..end as usize].to_vec()),
        _ => Err(field(
            view_path,
            format!(
                "bytes {offset}..{offset}+{length} run past the end of buffer {b} ({} bytes)",
                data.len()
            ),
        )),
    }
}

fn read_preset(p: &Value, name: &str) -> Result<FurPreset, ExtProblem> {
    let ppath = format!("{ROOT}.preset");
    let p = object(p, &ppath)?;
    for key in p.keys() {
        if !["name", "params", "look", "dynamics"].contains(&key.as_str()) {
            return Err(field(
                format!("{ppath}.{key}"),
                "unknown field (expected name, params, look, dynamics)",
            ));
        }
    }
    fn typed<T: serde::de::DeserializeOwned + Default>(
        p: &Map<String, Value>,
        key: &str,
        ppath: &str,
    ) -> Result<T, ExtProblem> {
        let Some(v) = p.get(key) else {
            return Ok(T::default());
        };
        serde_path_to_error::deserialize(v.clone()).map_err(|e| {
            let inner = e.path().to_string();
            let path = if inner == "." {
                format!("{ppath}.{key}")
            } else {
                format!("{ppath}.{key}.{inner}")
            };
            field(path, e.into_inner().to_string())
        })
    }
    let params: FurParams = typed(p, "params", &ppath)?;
    let look: FurLook = typed(p, "look", &ppath)?;
    let dynamics: FurDynamics = typed(p, "dynamics", &ppath)?;
    params
        .validate()
        .map_err(|e| field(format!("{ppath}.params"), e.to_string()))?;
    look.validate()
        .map_err(|e| field(format!("{ppath}.look"), e.to_string()))?;
    dynamics
        .validate()
        .map_err(|e| field(format!("{ppath}.dynamics"), e.to_string()))?;
    let source = match p.get("name") {
        None => format!("the fur preset carried by {name}"),
        Some(Value::String(s)) => s.clone(),
        Some(v) => {
            return Err(field(
                format!("{ppath}.name"),
                format!("{} where a string is expected", kind(v)),
            ));
        }
    };
    Ok(FurPreset {
        source,
        params,
        look,
        dynamics,
    })
}

/// The extension's JSON for `fur`, its images numbered from `first_image`, in the order of
/// [`MapKind::ALL`] (the maps it has).
fn extension_json(fur: &CarriedFur, first_image: usize) -> Result<Value, ExtProblem> {
    let mut groom = Map::new();
    groom.insert("lengthMax".into(), json!(fur.groom.length_max));
    groom.insert("uvSet".into(), json!(fur.groom.tex_coord));
    let mut next = first_image;
    for k in MapKind::ALL {
        if fur.groom.map(k).is_some() {
            groom.insert(k.name().into(), json!({ "image": next }));
            next += 1;
        }
    }
    let mut ext = Map::new();
    ext.insert("version".into(), json!(VERSION));
    ext.insert("groom".into(), Value::Object(groom));
    if let Some(p) = &fur.preset {
        let to = |v: Result<Value, serde_json::Error>| {
            v.map_err(|e| ExtProblem::Unwritable(format!("the preset as JSON: {e}")))
        };
        ext.insert(
            "preset".into(),
            json!({
                "name": p.source,
                "params": to(serde_json::to_value(&p.params))?,
                "look": to(serde_json::to_value(&p.look))?,
                "dynamics": to(serde_json::to_value(&p.dynamics))?,
            }),
        );
    }
    Ok(Value::Object(ext))
}

/// The images (indices) a previous `PELAGE_fur` names.
fn old_images(ext: Option<&Value>) -> BTreeSet<u64> {
    let mut out = BTreeSet::new();
    if let Some(g) = ext.and_then(|e| e.get("groom")) {
        for k in MapKind::ALL {
            if let Some(i) = g
                .get(k.name())
                .and_then(|m| m.get("image"))
                .and_then(Value::as_u64)
            {
                out.insert(i);
            }
        }
    }
    out
}

fn u64_of(v: Option<&Value>) -> Option<u64> {
    v.and_then(Value::as_u64)
}

/// Drops the images `old` (and their buffer views and bytes) when they are the tail of
/// `images`, `bufferViews` and the binary chunk, no texture refers to them and nothing else to
/// their views; `bin` is the binary chunk's `byteLength` bytes.
fn drop_old_images(doc: &mut Map<String, Value>, bin: &mut Vec<u8>, old: &BTreeSet<u64>) {
    let images = doc.get("images").and_then(Value::as_array);
    let n_images = images.map_or(0, Vec::len) as u64;
    let k = old.len() as u64;
    if k == 0 || k > n_images || old.iter().copied().ne(n_images - k..n_images) {
        return;
    }
    let used_by_texture = doc
        .get("textures")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .any(|t| {
            let mut sources: Vec<Option<u64>> = vec![u64_of(t.get("source"))];
            if let Some(ext) = t.get("extensions").and_then(Value::as_object) {
                sources.extend(ext.values().map(|e| u64_of(e.get("source"))));
            }
            sources.into_iter().flatten().any(|s| old.contains(&s))
        });
    if used_by_texture {
        return;
    }
    let images = images.map(Vec::as_slice).unwrap_or_default();
    let mut views = BTreeSet::new();
    for &i in old {
        let Some(v) = u64_of(images[i as usize].get("bufferView")) else {
            return;
        };
        views.insert(v);
    }
    let all_views = doc.get("bufferViews").and_then(Value::as_array);
    let n_views = all_views.map_or(0, Vec::len) as u64;
    let kv = views.len() as u64;
    if kv > n_views || views.iter().copied().ne(n_views - kv..n_views) {
        return;
    }
    let all_views = all_views.map(Vec::as_slice).unwrap_or_default();
    let accessor_uses = doc
        .get("accessors")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .any(|a| {
            let sparse = a.get("sparse");
            [
                a.get("bufferView"),
                sparse
                    .and_then(|s| s.get("indices"))
                    .and_then(|s| s.get("bufferView")),
                sparse
                    .and_then(|s| s.get("values"))
                    .and_then(|s| s.get("bufferView")),
            ]
            .into_iter()
            .filter_map(u64_of)
            .any(|v| views.contains(&v))
        });
    if accessor_uses {
        return;
    }
    // Their bytes go only when they are the end of buffer 0.
    let mut start = u64::MAX;
    for &v in &views {
        let view = &all_views[v as usize];
        if u64_of(view.get("buffer")) != Some(0) {
            return;
        }
        start = start.min(u64_of(view.get("byteOffset")).unwrap_or(0));
    }
    let end = views
        .iter()
        .map(|&v| {
            let view = &all_views[v as usize];
            u64_of(view.get("byteOffset")).unwrap_or(0)
                + u64_of(view.get("byteLength")).unwrap_or(0)
        })
        .max()
        .unwrap_or(0);
    if end != bin.len() as u64 || start > end {
        return;
    }
    // The padding before them stays: it may be data of the buffer's own.
    bin.truncate(start as usize);
    for (name, keep) in [("images", n_images - k), ("bufferViews", n_views - kv)] {
        if let Some(list) = doc.get_mut(name).and_then(Value::as_array_mut) {
            list.truncate(keep as usize);
            if list.is_empty() {
                doc.remove(name);
            }
        }
    }
}

/// A new GLB: `glb` with `fur` as its `PELAGE_fur` (added, or replacing the one it has), the
/// maps' PNGs appended to its binary chunk. `file` names the input in errors.
pub fn with_fur(glb: &[u8], fur: &CarriedFur) -> Result<Vec<u8>, ExtProblem> {
    if !glb.starts_with(b"glTF") {
        return Err(ExtProblem::NotGlb);
    }
    fur.groom
        .validate()
        .map_err(|e| field(format!("{ROOT}.groom"), e.to_string()))?;
    let (doc, bin) = split(glb)?;
    let Value::Object(mut doc) = doc else {
        return Err(ExtProblem::Json("the document is not a JSON object".into()));
    };
    let first = doc
        .get("buffers")
        .and_then(Value::as_array)
        .and_then(|b| b.first());
    let has_buffer = first.is_some();
    if first.is_some_and(|b| b.get("uri").is_some()) {
        return Err(ExtProblem::Unwritable(
            "buffers[0] is an external file (uri), not the GLB binary chunk the maps are \
             written into"
                .into(),
        ));
    }
    let declared = match first {
        Some(b) => u64_of(b.get("byteLength"))
            .ok_or_else(|| field("buffers[0].byteLength", "missing or not a whole number"))?,
        None => 0,
    };
    let have = bin.map_or(0, <[u8]>::len) as u64;
    if declared > have {
        return Err(field(
            "buffers[0].byteLength",
            format!("{declared} bytes, but the binary chunk holds {have}"),
        ));
    }
    let mut bin: Vec<u8> = bin
        .map(|b| b[..declared as usize].to_vec())
        .unwrap_or_default();
    let old = old_images(doc.get("extensions").and_then(|e| e.get(EXTENSION)));
    drop_old_images(&mut doc, &mut bin, &old);

    let first_image = doc
        .get("images")
        .and_then(Value::as_array)
        .map_or(0, Vec::len);
    let ext = extension_json(fur, first_image)?;
    let mut new_views = Vec::new();
    let mut new_images = Vec::new();
    let mut next_view = doc
        .get("bufferViews")
        .and_then(Value::as_array)
        .map_or(0, Vec::len);
    for k in MapKind::ALL {
        let Some(map) = fur.groom.map(k) else {
            continue;
        };
        let png = encode_map(Path::new(k.name()), map)?;
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        new_views.push(json!({
            "buffer": 0,
            "byteOffset": bin.len(),
            "byteLength": png.len(),
            "name": format!("{EXTENSION} {}", k.name()),
        }));
        new_images.push(json!({
            "bufferView": next_view,
            "mimeType": "image/png",
            "name": format!("{EXTENSION} {}", k.name()),
        }));
        next_view += 1;
        bin.extend_from_slice(&png);
    }
    for (name, items) in [("bufferViews", new_views), ("images", new_images)] {
        if items.is_empty() {
            continue;
        }
        let list = doc.entry(name).or_insert_with(|| Value::Array(Vec::new()));
        let Value::Array(list) = list else {
            return Err(field(name, "not an array"));
        };
        list.extend(items);
    }
    if !bin.is_empty() || has_buffer {
        let buffers = doc
            .entry("buffers")
            .or_insert_with(|| Value::Array(Vec::new()));
        let Value::Array(buffers) = buffers else {
            return Err(field("buffers", "not an array"));
        };
        if buffers.is_empty() {
            buffers.push(json!({}));
        }
        let Value::Object(b0) = &mut buffers[0] else {
            return Err(field("buffers[0]", "not an object"));
        };
        b0.insert("byteLength".into(), json!(bin.len()));
    }
    let exts = doc
        .entry("extensions")
        .or_insert_with(|| Value::Object(Map::new()));
    let Value::Object(exts) = exts else {
        return Err(field("extensions", "not an object"));
    };
    exts.insert(EXTENSION.into(), ext);
    let used = doc
        .entry("extensionsUsed")
        .or_insert_with(|| Value::Array(Vec::new()));
    let Value::Array(used) = used else {
        return Err(field("extensionsUsed", "not an array"));
    };
    if !used.iter().any(|u| u.as_str() == Some(EXTENSION)) {
        used.push(json!(EXTENSION));
    }
    if let Some(Value::Array(req)) = doc.get_mut("extensionsRequired") {
        req.retain(|r| r.as_str() != Some(EXTENSION));
        if req.is_empty() {
            doc.remove("extensionsRequired");
        }
    }
    let json =
        serde_json::to_vec(&Value::Object(doc)).map_err(|e| ExtProblem::Json(e.to_string()))?;
    container(&json, &bin)
}

/// The GLB container: header, JSON chunk padded with spaces, BIN chunk (when there are bytes)
/// padded with zeros.
fn container(json: &[u8], bin: &[u8]) -> Result<Vec<u8>, ExtProblem> {
    let pad = |n: usize| n.div_ceil(4) * 4;
    let total = 12
        + 8
        + pad(json.len())
        + if bin.is_empty() {
            0
        } else {
            8 + pad(bin.len())
        };
    let total32 = u32::try_from(total).map_err(|_| {
        ExtProblem::Unwritable(format!(
            "the file would be {total} bytes, more than GLB's 4 GiB"
        ))
    })?;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&total32.to_le_bytes());
    out.extend_from_slice(&(pad(json.len()) as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(json);
    out.resize(20 + pad(json.len()), b' ');
    if !bin.is_empty() {
        out.extend_from_slice(&(pad(bin.len()) as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(bin);
        out.resize(total, 0);
    }
    Ok(out)
}

/// Whether `a` and `b` name the same existing file.
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Writes `output`: the .glb `input` with `fur` as its `PELAGE_fur`, atomically. Refuses an
/// `output` that is `input`.
pub fn write_with_fur(input: &Path, output: &Path, fur: &CarriedFur) -> Result<(), FurExtError> {
    if same_file(input, output) {
        return Err(FurExtError {
            file: output.to_owned(),
            problem: ExtProblem::SameFile,
        });
    }
    let err = |problem| FurExtError {
        file: input.to_owned(),
        problem,
    };
    let bytes = std::fs::read(input).map_err(|e| err(ExtProblem::Read(e)))?;
    let out = with_fur(&bytes, fur).map_err(err)?;
    write_atomic(output, &out).map_err(|e| FurExtError {
        file: output.to_owned(),
        problem: ExtProblem::Output(e),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use pelage_core::groom::GroomMap;

    /// A minimal GLB: six bytes of binary data and nothing that uses them.
    fn plain_glb() -> Vec<u8> {
        let json = br#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":6}],"extensionsUsed":["KHR_x"],"extensions":{"KHR_x":{"a":1}}}"#;
        container(json, b"abcdef").unwrap()
    }

    fn map(width: u32, height: u32, seed: u8) -> GroomMap {
        GroomMap {
            width,
            height,
            texels: (0..width * height * 4)
                .map(|i| (i as u8).wrapping_mul(31).wrapping_add(seed))
                .collect(),
        }
    }

    fn fur() -> CarriedFur {
        let mut groom = Groom {
            length_max: 3.5,
            tex_coord: 1,
            ..Groom::default()
        };
        groom.density = Some(map(5, 3, 1));
        groom.direction = Some(map(4, 4, 2));
        groom.color = Some(map(2, 7, 3));
        let mut preset = crate::fur_preset::load("fox").unwrap();
        preset.look.shells = 12;
        preset.dynamics.wind = [1.0, 0.0, -0.5];
        CarriedFur {
            groom,
            preset: Some(preset),
        }
    }

    fn read(bytes: &[u8]) -> Result<Option<CarriedFur>, ExtProblem> {
        read_carried_slice(bytes, Path::new("."), "test.glb")
    }

    /// The JSON and binary chunk of `glb`, the JSON changed by `f`, as a GLB again.
    fn edited(glb: &[u8], f: impl FnOnce(&mut Value)) -> Vec<u8> {
        let (mut doc, bin) = split(glb).unwrap();
        let bin = bin.unwrap_or_default().to_vec();
        f(&mut doc);
        container(&serde_json::to_vec(&doc).unwrap(), &bin).unwrap()
    }

    fn problem(bytes: &[u8]) -> String {
        match read(bytes) {
            Err(e) => e.to_string(),
            Ok(v) => panic!("read: {v:?}"),
        }
    }

    #[test]
    fn a_file_without_the_extension_carries_nothing() {
        assert!(read(&plain_glb()).unwrap().is_none());
    }

    #[test]
    fn round_trip_keeps_maps_byte_for_byte_and_the_preset() {
        let fur = fur();
        let glb = with_fur(&plain_glb(), &fur).unwrap();
        let back = read(&glb).unwrap().expect("carries fur");
        assert_eq!(back.groom, fur.groom);
        let (p, q) = (back.preset.unwrap(), fur.preset.unwrap());
        assert_eq!(p.params, q.params);
        assert_eq!(p.look, q.look);
        assert_eq!(p.dynamics, q.dynamics);
        assert_eq!(p.source, q.source);
        // The container holds together and the old content is all there.
        assert_eq!(
            u32::from_le_bytes(glb[8..12].try_into().unwrap()) as usize,
            glb.len()
        );
        let jl = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
        assert_eq!(jl % 4, 0);
        let bl = u32::from_le_bytes(glb[20 + jl..24 + jl].try_into().unwrap()) as usize;
        assert_eq!(bl % 4, 0);
        assert_eq!(&glb[28 + jl..28 + jl + 6], b"abcdef");
        let (doc, _) = split(&glb).unwrap();
        assert_eq!(doc["extensions"]["KHR_x"]["a"], 1);
        assert_eq!(doc["extensionsUsed"], json!(["KHR_x", "PELAGE_fur"]));
        assert!(doc.get("extensionsRequired").is_none());
        let declared = doc["buffers"][0]["byteLength"].as_u64().unwrap() as usize;
        assert!(declared <= bl && bl - declared < 4, "{declared} of {bl}");
        for v in doc["bufferViews"].as_array().unwrap() {
            assert_eq!(v["byteOffset"].as_u64().unwrap() % 4, 0);
        }
        // Three maps: images 0..3 in the order length, density, direction, clump, color.
        assert_eq!(doc["images"].as_array().unwrap().len(), 3);
        assert_eq!(doc["extensions"][EXTENSION]["groom"]["color"]["image"], 2);
        assert!(
            doc["extensions"][EXTENSION]["groom"]
                .get("length")
                .is_none()
        );
    }

    #[test]
    fn writing_again_replaces_the_extension_and_its_images() {
        let once = with_fur(&plain_glb(), &fur()).unwrap();
        let mut other = fur();
        other.groom.direction = None;
        other.groom.clump = Some(map(3, 3, 9));
        other.preset = None;
        let twice = with_fur(&once, &other).unwrap();
        let back = read(&twice).unwrap().unwrap();
        assert_eq!(back.groom, other.groom);
        assert!(back.preset.is_none());
        let (doc, _) = split(&twice).unwrap();
        assert_eq!(doc["images"].as_array().unwrap().len(), 3);
        assert_eq!(doc["bufferViews"].as_array().unwrap().len(), 3);
        assert_eq!(doc["extensionsUsed"], json!(["KHR_x", "PELAGE_fur"]));
        // Writing the same fur twice gives the same bytes as writing it once.
        assert_eq!(with_fur(&twice, &other).unwrap(), twice);
        assert_eq!(with_fur(&once, &fur()).unwrap(), once);
    }

    #[test]
    fn an_empty_groom_writes_no_images_and_reads_back_empty() {
        let fur = CarriedFur {
            groom: Groom::default(),
            preset: None,
        };
        let glb = with_fur(&plain_glb(), &fur).unwrap();
        let back = read(&glb).unwrap().unwrap();
        assert!(back.groom.is_empty());
        assert_eq!(back.groom.length_max, 2.0);
        // A GLB without any buffer gets the one its maps need.
        let bare = container(br#"{"asset":{"version":"2.0"}}"#, &[]).unwrap();
        let glb = with_fur(&bare, &self::fur()).unwrap();
        assert_eq!(read(&glb).unwrap().unwrap().groom, self::fur().groom);
    }

    #[test]
    fn bad_extension_fields_are_named_by_their_json_path() {
        let glb = with_fur(&plain_glb(), &fur()).unwrap();
        type Edit = Box<dyn FnOnce(&mut Value)>;
        let cases: Vec<(Edit, &str)> = vec![
            (
                Box::new(|d| d["extensions"][EXTENSION]["groom"]["density"]["image"] = json!(7)),
                "extensions.PELAGE_fur.groom.density.image: 7 is out of range (3 images)",
            ),
            (
                Box::new(|d| {
                    d["extensions"][EXTENSION]["groom"]["density"]["image"] = json!("one")
                }),
                "extensions.PELAGE_fur.groom.density.image: \"one\" is not an index",
            ),
            (
                Box::new(|d| d["extensions"][EXTENSION]["groom"]["clump"] = json!({})),
                "extensions.PELAGE_fur.groom.clump.image: missing",
            ),
            (
                Box::new(|d| d["extensions"][EXTENSION]["groom"]["lengthMax"] = json!("long")),
                "extensions.PELAGE_fur.groom.lengthMax: \"long\" is a string, not a number",
            ),
            (
                Box::new(|d| d["extensions"][EXTENSION]["groom"]["lengthMax"] = json!(1e39)),
                "extensions.PELAGE_fur.groom.lengthMax: 1e+39 is out of range 1..=16",
            ),
            (
                Box::new(|d| d["extensions"][EXTENSION]["groom"]["lengthMax"] = json!(0.5)),
                "extensions.PELAGE_fur.groom.lengthMax: 0.5 is out of range",
            ),
            (
                Box::new(|d| d["extensions"][EXTENSION]["groom"]["uvSet"] = json!(2)),
                "extensions.PELAGE_fur.groom.uvSet: 2: a groom's maps are in texture coordinate set 0 or 1",
            ),
            (
                Box::new(|d| d["extensions"][EXTENSION]["version"] = json!(2)),
                "extensions.PELAGE_fur.version: version 2: this pelage reads version 1 only",
            ),
            (
                Box::new(|d| {
                    d["extensions"][EXTENSION]
                        .as_object_mut()
                        .unwrap()
                        .remove("version");
                }),
                "extensions.PELAGE_fur.version: missing",
            ),
            (
                Box::new(|d| d["extensions"][EXTENSION]["groom"] = json!([1])),
                "extensions.PELAGE_fur.groom: an array where an object is expected",
            ),
            (
                Box::new(|d| d["images"][0]["bufferView"] = json!(9)),
                "images[0].bufferView: 9 is out of range (3 buffer views)",
            ),
            (
                Box::new(|d| d["bufferViews"][1]["byteLength"] = json!(1_000_000)),
                "bufferViews[1]: bytes",
            ),
            (
                // The density image's view over the direction map's bytes, shifted: no PNG.
                Box::new(|d| d["bufferViews"][0]["byteOffset"] = json!(2)),
                "extensions.PELAGE_fur.groom.density.image: images[0]: not a PNG image",
            ),
            (
                Box::new(|d| d["images"][0]["mimeType"] = json!("image/jpeg")),
                "images[0].mimeType: \"image/jpeg\": a groom map is an image/png",
            ),
            (
                Box::new(|d| d["extensions"][EXTENSION]["preset"]["look"]["shells"] = json!(500)),
                "extensions.PELAGE_fur.preset.look: fur look: shells = 500 is out of range 1..=64",
            ),
            (
                Box::new(|d| {
                    d["extensions"][EXTENSION]["preset"]["look"]["shells"] = json!("many")
                }),
                "extensions.PELAGE_fur.preset.look.shells: invalid type",
            ),
            (
                Box::new(|d| d["extensions"][EXTENSION]["preset"]["look"]["nope"] = json!(1)),
                "extensions.PELAGE_fur.preset.look.nope: unknown field",
            ),
            (
                Box::new(|d| d["extensions"][EXTENSION]["preset"]["colour"] = json!(1)),
                "extensions.PELAGE_fur.preset.colour: unknown field",
            ),
            (
                Box::new(|d| d["extensions"][EXTENSION]["preset"]["params"]["density"] = json!(0)),
                "extensions.PELAGE_fur.preset.params: ",
            ),
        ];
        for (edit, expected) in cases {
            let e = problem(&edited(&glb, edit));
            assert!(e.contains(expected), "expected {expected:?} in: {e}");
        }
    }

    #[test]
    fn a_map_whose_png_does_not_decode_is_refused() {
        let glb = with_fur(&plain_glb(), &fur()).unwrap();
        // Overwrite the middle of the first map's PNG (after its signature and header).
        let (doc, _) = split(&glb).unwrap();
        let jl = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
        let at = 28 + jl + doc["bufferViews"][0]["byteOffset"].as_u64().unwrap() as usize;
        let len = doc["bufferViews"][0]["byteLength"].as_u64().unwrap() as usize;
        let mut broken = glb.clone();
        for b in &mut broken[at + 33..at + len - 12] {
            *b = 0x5a;
        }
        let e = problem(&broken);
        assert!(
            e.contains(
                "extensions.PELAGE_fur.groom.density.image: images[0]: the PNG does not decode"
            ),
            "{e}"
        );
    }

    #[test]
    fn broken_containers_and_documents_are_errors() {
        assert!(matches!(read(b"glTF\x02\0\0\0"), Err(ExtProblem::Glb(_))));
        assert!(matches!(read(b"[1, 2]"), Err(ExtProblem::Json(_))));
        assert!(matches!(read(b"not json"), Err(ExtProblem::Json(_))));
        assert!(matches!(with_fur(b"{}", &fur()), Err(ExtProblem::NotGlb)));
        let external = container(
            br#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":4,"uri":"x.bin"}]}"#,
            &[],
        )
        .unwrap();
        assert!(matches!(
            with_fur(&external, &fur()),
            Err(ExtProblem::Unwritable(_))
        ));
        let mut bad = fur();
        bad.groom.length_max = f32::NAN;
        let e = with_fur(&plain_glb(), &bad).unwrap_err().to_string();
        assert!(e.contains("lengthMax"), "{e}");
    }

    #[test]
    fn the_output_is_never_the_input() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.glb");
        std::fs::write(&input, plain_glb()).unwrap();
        let same = dir.path().join(".").join("in.glb");
        let e = write_with_fur(&input, &same, &fur())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("in.glb") && e.contains("never overwritten"),
            "{e}"
        );
        assert_eq!(std::fs::read(&input).unwrap(), plain_glb());
        let out = dir.path().join("out.glb");
        write_with_fur(&input, &out, &fur()).unwrap();
        let back = read_carried(&out).unwrap().unwrap();
        assert_eq!(back.groom, fur().groom);
        let e = read_carried(&dir.path().join("missing.glb"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("missing.glb") && e.contains("cannot read"),
            "{e}"
        );
    }
}
