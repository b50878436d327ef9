//! glTF 2.0 import: .gltf (external or data-URI buffers and images) and .glb files become a
//! format-neutral [`pelage_core::model::Model`].
//!
//! This module (with its children) is the only place in pelage that names `gltf::` types.
//! The `gltf` crate parses and validates the JSON (object references in range); everything
//! that touches bytes is done here with explicit bounds: buffers are loaded by
//! [`buffers`] (size-checked, confined to the asset's folder), accessors are read by
//! [`accessor`] only after their byte ranges are checked against their views and buffers, and
//! the finished model is checked by [`Model::validate`]. A truncated, malformed or hostile file
//! gives a [`GltfError`] naming the file and the problem — never a panic and never an
//! allocation far beyond the data the file actually holds.
//!
//! Vertex order is kept exactly as in each primitive's POSITION accessor (no welding or
//! reordering), so posed output can be compared vertex by vertex with other implementations.

use std::path::{Path, PathBuf};

use pelage_core::model::{Model, ModelError};

pub mod accessor;
mod animation;
pub mod buffers;
mod material;
mod mesh;
mod scene;

pub use accessor::AccessorError;
pub use buffers::UriError;

/// When to generate missing tangents with MikkTSpace.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TangentPolicy {
    /// Only for primitives whose material has a normal map (what glTF 2.0 §3.7.2.1 asks for).
    #[default]
    WhenNormalMapped,
    /// For every primitive with normals and texture coordinates.
    Always,
    Never,
}

/// Import settings.
#[derive(Debug, Clone)]
pub struct ImportOptions {
    /// Decode images to RGBA8 (off for tools that need only geometry, e.g. `pelage pose`).
    pub load_images: bool,
    pub tangents: TangentPolicy,
    /// Largest asset or external buffer/image file read, in bytes.
    pub max_file_bytes: u64,
    /// Largest decoded image, in pixels along either side.
    pub max_image_side: u32,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            load_images: true,
            tangents: TangentPolicy::default(),
            max_file_bytes: 1 << 31,
            max_image_side: 16384,
        }
    }
}

/// An asset that could not be imported: the file and what is wrong with it.
#[derive(Debug, thiserror::Error)]
#[error("{}: {problem}", file.display())]
pub struct GltfError {
    pub file: PathBuf,
    pub problem: Problem,
}

/// What is wrong with an asset.
#[derive(Debug, thiserror::Error)]
pub enum Problem {
    #[error("cannot read the file: {0}")]
    Read(std::io::Error),
    #[error("file is {size} bytes, more than the {limit}-byte limit")]
    TooLarge { size: u64, limit: u64 },
    #[error("not a valid glTF 2.0 file: {0}")]
    Parse(gltf::Error),
    #[error("buffer {buffer}: {source}")]
    Buffer { buffer: usize, source: UriError },
    #[error("buffer {buffer} declares {declared} bytes but only {actual} are present")]
    BufferLength {
        buffer: usize,
        declared: u64,
        actual: u64,
    },
    #[error("buffer {buffer} has no uri and the file has no GLB binary chunk")]
    MissingBinaryChunk { buffer: usize },
    #[error("{place}: {source}")]
    Accessor {
        place: String,
        source: AccessorError,
    },
    #[error("{place}: {reason}")]
    Invalid { place: String, reason: String },
    #[error("image {image}: {reason}")]
    Image { image: usize, reason: String },
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// Imports a .gltf or .glb file.
pub fn import(path: &Path, options: &ImportOptions) -> Result<Model, GltfError> {
    let err = |problem| GltfError {
        file: path.to_owned(),
        problem,
    };
    let size = std::fs::metadata(path)
        .map_err(|e| err(Problem::Read(e)))?
        .len();
    if size > options.max_file_bytes {
        return Err(err(Problem::TooLarge {
            size,
            limit: options.max_file_bytes,
        }));
    }
    let bytes = std::fs::read(path).map_err(|e| err(Problem::Read(e)))?;
    let base = path.parent().map(Path::to_owned).unwrap_or_default();
    let base = if base.as_os_str().is_empty() {
        PathBuf::from(".")
    } else {
        base
    };
    let mut model = import_slice(&bytes, &base, options).map_err(err)?;
    model.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    Ok(model)
}

/// Imports glTF or GLB bytes; external buffers and images are looked up under `base`.
pub fn import_slice(bytes: &[u8], base: &Path, options: &ImportOptions) -> Result<Model, Problem> {
    let gltf = gltf::Gltf::from_slice(bytes).map_err(Problem::Parse)?;
    check_unvalidated_indices(gltf.document.as_json())?;
    let buffers = load_buffers(&gltf, base, options)?;
    let mut warnings = Vec::new();
    for ext in gltf.extensions_required() {
        if ext != "KHR_lights_punctual" {
            warnings.push(format!(
                "required extension {ext} is not supported; the result may be wrong"
            ));
        }
    }
    let cx = Context {
        doc: &gltf.document,
        buffers: &buffers,
        base,
        options,
    };
    let (images, textures, materials) = material::convert(&cx, &mut warnings)?;
    let meshes = mesh::convert(&cx, &materials, &mut warnings)?;
    let scene = scene::convert(&cx, &mut warnings)?;
    let clips = animation::convert(&cx, &mut warnings)?;
    let model = Model {
        name: None,
        hierarchy: scene.hierarchy,
        scenes: scene.scenes,
        default_scene: gltf.default_scene().map(|s| s.index()),
        meshes,
        skins: scene.skins,
        clips,
        materials,
        textures,
        images,
        cameras: scene.cameras,
        lights: scene.lights,
        warnings,
    };
    model.validate()?;
    Ok(model)
}

/// What the converters share.
struct Context<'a> {
    doc: &'a gltf::Document,
    buffers: &'a [Vec<u8>],
    base: &'a Path,
    options: &'a ImportOptions,
}

impl Context<'_> {
    fn accessor_err(place: impl Into<String>) -> impl FnOnce(AccessorError) -> Problem {
        let place = place.into();
        move |source| Problem::Accessor { place, source }
    }
}

/// Indices the `gltf` crate's validation leaves unchecked (and would `unwrap` on access):
/// animation channel target nodes.
fn check_unvalidated_indices(root: &gltf::json::Root) -> Result<(), Problem> {
    for (a, anim) in root.animations.iter().enumerate() {
        for (c, ch) in anim.channels.iter().enumerate() {
            let node = ch.target.node.value();
            if node >= root.nodes.len() {
                return Err(Problem::Invalid {
                    place: format!("animation {a} channel {c}"),
                    reason: format!(
                        "targets node {node}, but there are only {} nodes",
                        root.nodes.len()
                    ),
                });
            }
        }
    }
    Ok(())
}

fn load_buffers(
    gltf: &gltf::Gltf,
    base: &Path,
    options: &ImportOptions,
) -> Result<Vec<Vec<u8>>, Problem> {
    let mut blob = gltf.blob.clone();
    let mut out = Vec::with_capacity(gltf.buffers().len());
    for b in gltf.buffers() {
        let buffer = b.index();
        let mut data = match b.source() {
            gltf::buffer::Source::Bin => {
                blob.take().ok_or(Problem::MissingBinaryChunk { buffer })?
            }
            gltf::buffer::Source::Uri(uri) => buffers::load_uri(uri, base, options.max_file_bytes)
                .map_err(|source| Problem::Buffer { buffer, source })?,
        };
        let declared = b.length() as u64;
        if (data.len() as u64) < declared {
            return Err(Problem::BufferLength {
                buffer,
                declared,
                actual: data.len() as u64,
            });
        }
        // GLB chunks are padded to 4 bytes; only the declared bytes belong to the buffer.
        data.truncate(declared as usize);
        out.push(data);
    }
    Ok(out)
}
