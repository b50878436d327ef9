//! glTF 2.0 import: .gltf (external or data-URI buffers and images) and .glb files become a
//! format-neutral [`pelage_core::model::Model`].
//!
//! This module (with its children) is the only place in pelage that names `gltf::` types, and
//! it uses only the crate's JSON schema types (`gltf::json`), never its document wrapper (whose
//! accessors unwrap indices and enums) nor its validation (which refuses valid files and panics
//! on some invalid ones). The steps:
//! 1. `document`: the GLB container (chunk lengths checked against the bytes) and the JSON,
//!    read leniently: what glTF allows but `gltf::json` cannot represent (KHR_animation_pointer
//!    channels without a node, EXT_texture_webp sources) is rewritten first; a file whose
//!    `extensionsRequired` names an extension pelage cannot apply is refused, naming it.
//! 2. `refs`: every index the file gives is checked against its array, and every enum value,
//!    before anything is looked up; errors name the JSON path (`meshes[0].primitives[1].indices`).
//! 3. Buffers are loaded by [`buffers`] (size-checked, confined to the asset's folder), accessors
//!    are read by [`accessor`] only after their byte ranges are checked, under a decode budget
//!    proportional to the input, and the converters build the model; [`Model::validate`] checks
//!    the result.
//!
//! What the spec calls invalid but has one sensible reading is repaired and recorded in
//! [`pelage_core::model::ImportNotes::repairs`]; anything else is a [`GltfError`] naming the file
//! and the problem. A panic inside a dependency is caught here and reported as an error too
//! (with the panic hook quiet for that thread meanwhile), so no input crashes the caller.
//!
//! Vertex order is kept exactly as in each primitive's POSITION accessor (no welding or
//! reordering), so posed output can be compared vertex by vertex with other implementations.

use std::cell::{Cell, RefCell};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Once;

use gltf::json;
use pelage_core::model::{ImportNotes, Model, ModelError};

pub mod accessor;
mod animation;
pub mod buffers;
mod document;
mod material;
mod mesh;
mod refs;
mod scene;

pub use accessor::AccessorError;
pub use buffers::UriError;
pub(crate) use document::split_glb;
pub use document::{GlbError, SUPPORTED_EXTENSIONS};

/// When to generate missing tangents with MikkTSpace.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TangentPolicy {
    /// Only for primitives whose material has a normal map (what glTF 2.0 §3.7.2.1 asks for).
    #[default]
    WhenNormalMapped,
    /// For every primitive with normals and texture coordinates.
    Always,
    /// Never: primitives keep only the tangents the file gives.
    Never,
}

/// Import settings.
#[derive(Debug, Clone)]
pub struct ImportOptions {
    /// Decode images to RGBA8 (off for tools that need only geometry, e.g. `pelage pose`).
    pub load_images: bool,
    /// Which primitives without a TANGENT attribute get generated tangents.
    pub tangents: TangentPolicy,
    /// Largest asset or external buffer/image file read, in bytes.
    pub max_file_bytes: u64,
    /// Largest decoded image, in pixels along either side.
    pub max_image_side: u32,
}

impl ImportOptions {
    /// For a model that grows fur: tangents for every primitive (MikkTSpace where the file has
    /// none), since the fur's tangent frame lays the groom's comb and orients the hair's
    /// highlight, whether or not the skin is normal mapped.
    pub fn for_fur() -> ImportOptions {
        ImportOptions {
            tangents: TangentPolicy::Always,
            ..ImportOptions::default()
        }
    }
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
    /// The path given to [`import`].
    pub file: PathBuf,
    /// What is wrong with it.
    pub problem: Problem,
}

/// What is wrong with an asset.
#[derive(Debug, thiserror::Error)]
pub enum Problem {
    /// The asset file could not be read (missing, unreadable, no permission).
    #[error("cannot read the file: {0}")]
    Read(std::io::Error),
    /// The asset file is larger than [`ImportOptions::max_file_bytes`].
    #[error("file is {size} bytes, more than the {limit}-byte limit")]
    TooLarge {
        /// The file's size, in bytes.
        size: u64,
        /// The limit, in bytes.
        limit: u64,
    },
    /// The file starts with `glTF` but its GLB container is broken.
    #[error("not a valid GLB container: {0}")]
    Glb(#[from] GlbError),
    /// The JSON (the .gltf file or the GLB JSON chunk) is not text, not JSON, not an object, or
    /// does not match the glTF schema.
    #[error("not valid glTF JSON{}: {message}", at(path))]
    Json {
        /// Where in the document, as a JSON path (`meshes[0].primitives`); empty or `.` for the
        /// document as a whole.
        path: String,
        /// What the JSON reader says.
        message: String,
    },
    /// An index in the JSON points past the end of the array it refers to.
    #[error(
        "{path}: refers to {what} {index}, but there {}",
        if *count == 1 { "is only 1".to_owned() } else { format!("are only {count}") }
    )]
    Index {
        /// The JSON path of the index (`meshes[0].primitives[1].indices`).
        path: String,
        /// What it refers to, in words (`"accessor"`, `"buffer view"`).
        what: &'static str,
        /// The index given.
        index: u64,
        /// How many elements the array has.
        count: usize,
    },
    /// `extensionsRequired` names an extension not in [`SUPPORTED_EXTENSIONS`].
    #[error(
        "{path}: the file requires extension {extension}, which pelage does not support \
         (supported: {})",
        SUPPORTED_EXTENSIONS.join(", ")
    )]
    UnsupportedExtension {
        /// The JSON path of the name (`extensionsRequired[0]`).
        path: String,
        /// The extension's name.
        extension: String,
    },
    /// The `uri` of an entry of `buffers` could not be loaded.
    #[error("buffer {buffer}: {source}")]
    Buffer {
        /// The index in `buffers`.
        buffer: usize,
        /// Why it could not be loaded.
        source: UriError,
    },
    /// A buffer's data is shorter than its `byteLength`.
    #[error("buffer {buffer} declares {declared} bytes but only {actual} are present")]
    BufferLength {
        /// The index in `buffers`.
        buffer: usize,
        /// Its `byteLength`.
        declared: u64,
        /// The bytes actually loaded.
        actual: u64,
    },
    /// A buffer without `uri` that is not the first one, or a first one in a file without a GLB
    /// BIN chunk (glTF 2.0 §4.4.3.3).
    #[error("buffer {buffer} has no uri and the file has no GLB binary chunk")]
    MissingBinaryChunk {
        /// The index in `buffers`.
        buffer: usize,
    },
    /// An accessor could not be read for the use named.
    #[error("{place}: {source}")]
    Accessor {
        /// The use, in words (`mesh 0 primitive 1 POSITION`).
        place: String,
        /// What is wrong with the accessor.
        source: AccessorError,
    },
    /// A value the spec does not allow and that has no one sensible reading: an enum value out
    /// of range, a skin or camera that does not hold together, a node hierarchy with cycles.
    #[error("{place}: {reason}")]
    Invalid {
        /// Where, as a JSON path (`cameras[0].type`) or in words (`node 3`, `skin 0`).
        place: String,
        /// What is wrong.
        reason: String,
    },
    /// An entry of `images` could not be loaded or decoded.
    #[error("image {image}: {reason}")]
    Image {
        /// The index in `images`.
        image: usize,
        /// What went wrong.
        reason: String,
    },
    /// Decoded data would exceed the decode budget: 16 times the input's bytes plus 256 MiB.
    #[error(
        "{place}: decoding would need {needed} more bytes, beyond the {limit}-byte budget for \
         this file (the file repeats or inflates its data far beyond its own size)"
    )]
    Budget {
        /// The use being decoded, in words (as in [`Problem::Accessor`]).
        place: String,
        /// Bytes the read would have taken.
        needed: u64,
        /// The whole budget for this file, in bytes.
        limit: u64,
    },
    /// The importer or a dependency panicked on this file; caught at the import boundary.
    #[error("the importer failed on this file (a defect in pelage, please report it): {message}")]
    Panicked {
        /// The panic's message and location.
        message: String,
    },
    /// The imported model failed [`Model::validate`].
    #[error(transparent)]
    Model(#[from] ModelError),
}

fn at(path: &str) -> String {
    if path.is_empty() || path == "." {
        String::new()
    } else {
        format!(" at {path}")
    }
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
///
/// Never panics: a panic inside a dependency becomes [`Problem::Panicked`].
pub fn import_slice(bytes: &[u8], base: &Path, options: &ImportOptions) -> Result<Model, Problem> {
    guarded(|| import_unguarded(bytes, base, options))
}

thread_local! {
    /// Set while this thread runs an import: the panic hook then records instead of printing.
    static QUIET: Cell<bool> = const { Cell::new(false) };
    static PANIC_MESSAGE: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Runs `f`, turning a panic into [`Problem::Panicked`] with the panic's message and location.
/// The process-wide hook is wrapped once; it stays quiet only on threads inside `guarded`.
fn guarded<T>(f: impl FnOnce() -> Result<T, Problem>) -> Result<T, Problem> {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if QUIET.with(Cell::get) {
                PANIC_MESSAGE.with(|m| *m.borrow_mut() = Some(info.to_string()));
            } else {
                previous(info);
            }
        }));
    });
    let was_quiet = QUIET.with(|q| q.replace(true));
    let result = catch_unwind(AssertUnwindSafe(f));
    QUIET.with(|q| q.set(was_quiet));
    result.unwrap_or_else(|payload| {
        let message = PANIC_MESSAGE
            .with(|m| m.borrow_mut().take())
            .or_else(|| payload.downcast_ref::<&str>().map(|s| (*s).to_owned()))
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_owned());
        Err(Problem::Panicked { message })
    })
}

fn import_unguarded(bytes: &[u8], base: &Path, options: &ImportOptions) -> Result<Model, Problem> {
    let mut log = Log::default();
    let parsed = document::parse(bytes, &mut log)?;
    let root = &parsed.root;
    refs::check_all(root, &mut log)?;
    let buffers = load_buffers(root, parsed.bin, base, options)?;
    let cx = Context {
        root,
        buffers: &buffers,
        base,
        options,
        budget: Cell::new(decode_budget(bytes.len(), &buffers)),
        budget_limit: decode_budget(bytes.len(), &buffers),
    };
    let (images, textures, materials, transforms) = material::convert(&cx, &mut log)?;
    let meshes = mesh::convert(&cx, &materials, &transforms, &mut log)?;
    let scene = scene::convert(&cx, &mut log)?;
    let clips = animation::convert(&cx, &mut log)?;
    let mut model = Model {
        name: None,
        hierarchy: scene.hierarchy,
        scenes: scene.scenes,
        default_scene: root.scene.map(|s| s.value()),
        meshes,
        skins: scene.skins,
        clips,
        materials,
        textures,
        images,
        cameras: scene.cameras,
        lights: scene.lights,
        warnings: Vec::new(),
        notes: ImportNotes::default(),
    };
    mesh::repair_joints(&mut model, &mut log);
    model.warnings = log.warnings;
    model.notes = ImportNotes {
        extensions_used: parsed.extensions_used,
        extensions_ignored: parsed.extensions_ignored,
        repairs: log.repairs,
    };
    model.validate()?;
    Ok(model)
}

/// What the converters tell the user: things dropped or tolerated, and things repaired.
#[derive(Debug, Default)]
struct Log {
    warnings: Vec<String>,
    repairs: Vec<String>,
}

impl Log {
    fn warn(&mut self, text: String) {
        self.warnings.push(text);
    }
    fn repair(&mut self, text: String) {
        self.repairs.push(text);
    }
}

/// Bytes the converters may allocate for decoded data: 16 times the input (a u8 index becomes a
/// u32, a quantized position three f32s) plus 256 MiB. Bounds what a small file can make us
/// allocate by referring to its data many times or by zero-filled accessors.
fn decode_budget(file_bytes: usize, buffers: &[Vec<u8>]) -> u64 {
    let input = buffers.iter().map(|b| b.len() as u64).sum::<u64>() + file_bytes as u64;
    input.saturating_mul(16).saturating_add(256 << 20)
}

/// What the converters share.
struct Context<'a> {
    root: &'a json::Root,
    buffers: &'a [Vec<u8>],
    base: &'a Path,
    options: &'a ImportOptions,
    /// Bytes of decoded data still allowed (see [`decode_budget`]).
    budget: Cell<u64>,
    budget_limit: u64,
}

impl Context<'_> {
    /// Takes `bytes` from the decode budget, or says why not.
    fn spend(&self, place: &str, bytes: u64) -> Result<(), Problem> {
        let left = self.budget.get();
        if bytes > left {
            return Err(Problem::Budget {
                place: place.to_owned(),
                needed: bytes,
                limit: self.budget_limit,
            });
        }
        self.budget.set(left - bytes);
        Ok(())
    }
}

/// `list[index]`, or [`Problem::Index`] naming `path`. The reference pass ([`refs`]) has
/// already checked every index, so this only keeps lookups free of panics.
fn get<'a, T>(
    list: &'a [T],
    index: json::Index<T>,
    path: impl FnOnce() -> String,
    what: &'static str,
) -> Result<&'a T, Problem> {
    list.get(index.value()).ok_or_else(|| Problem::Index {
        path: path(),
        what,
        index: index.value() as u64,
        count: list.len(),
    })
}

fn load_buffers(
    root: &json::Root,
    mut blob: Option<Vec<u8>>,
    base: &Path,
    options: &ImportOptions,
) -> Result<Vec<Vec<u8>>, Problem> {
    let mut out = Vec::with_capacity(root.buffers.len());
    for (buffer, b) in root.buffers.iter().enumerate() {
        let mut data = match &b.uri {
            // Only the first buffer may be the GLB's binary chunk (glTF 2.0 §4.4.3.3).
            None if buffer == 0 => blob.take().ok_or(Problem::MissingBinaryChunk { buffer })?,
            None => return Err(Problem::MissingBinaryChunk { buffer }),
            Some(uri) => buffers::load_uri(uri, base, options.max_file_bytes)
                .map_err(|source| Problem::Buffer { buffer, source })?,
        };
        let declared = b.byte_length.0;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_inside_the_boundary_becomes_an_error_with_its_location() {
        let r: Result<(), Problem> = guarded(|| {
            let v: Vec<u8> = Vec::new();
            let i = v.len() + 3;
            assert!(v.get(i).is_some(), "index {i} past the end");
            Ok(())
        });
        match r {
            Err(Problem::Panicked { message }) => {
                assert!(message.contains("index 3 past the end"), "{message}");
                assert!(message.contains("gltf.rs"), "{message}");
            }
            other => panic!("{other:?}"),
        }
        // The hook is quiet only inside: outside, the thread is back to normal.
        assert!(!QUIET.with(Cell::get));
    }
}
