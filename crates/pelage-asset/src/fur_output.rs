//! Writing a fur bake's folder: the volume as KTX2, each slice, the fin texture and the preview
//! as PNG, and the resolved preset as TOML.
//!
//! Layout of the folder:
//! - `fur.ktx2`: the volume as a 2D array texture, one layer per slice (innermost first),
//!   RGBA8 UNORM, full box-filtered mip chain;
//! - `slice_00.png` ...: level 0 of each slice;
//! - `fin.png`: the fin texture; `preview.png`: the line-strip preview;
//! - `preset.toml`: every parameter as baked, so the bake can be repeated exactly.
//!
//! Every file is written to a temporary name and renamed into place ([`crate::output`]). An
//! existing folder that holds anything is refused unless `force` is set; a missing or empty
//! folder is fine. This module owns no fur logic: the bake comes from `pelage_core::fur`.

use crate::ktx2_writer::{self, Ktx2Error};
use crate::output::{self, OutputError};
use pelage_core::fur::FurBake;
use std::path::{Path, PathBuf};

/// Why a bake's folder could not be written.
#[derive(Debug, thiserror::Error)]
pub enum FurOutputError {
    /// The folder exists and holds something, and `force` is not set.
    #[error("{dir}: output folder already exists and is not empty (use --force to overwrite)")]
    NotEmpty {
        /// The output folder.
        dir: PathBuf,
    },
    /// The path exists but is a file (or something else that is not a folder).
    #[error("{dir}: exists and is not a folder")]
    NotAFolder {
        /// The output path.
        dir: PathBuf,
    },
    /// The folder could not be inspected or created, or a stale slice PNG could not be removed.
    #[error("{path}: {source}")]
    Io {
        /// The folder or the slice file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The volume could not be encoded as KTX2.
    #[error("{path}: {source}")]
    Ktx2 {
        /// The `fur.ktx2` path.
        path: PathBuf,
        /// Why the encoder refused it.
        source: Ktx2Error,
    },
    /// One of the files could not be encoded or written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// Name of slice `k`'s PNG.
pub fn slice_file_name(k: u32) -> String {
    format!("slice_{k:02}.png")
}

/// Checks that `dir` may receive a bake and creates it if missing. Call it before baking, so a
/// refused folder is reported at once rather than after the work.
pub fn prepare_dir(dir: &Path, force: bool) -> Result<(), FurOutputError> {
    let io = |source| FurOutputError::Io {
        path: dir.to_owned(),
        source,
    };
    match std::fs::metadata(dir) {
        Ok(m) if !m.is_dir() => Err(FurOutputError::NotAFolder {
            dir: dir.to_owned(),
        }),
        Ok(_) => {
            let mut entries = std::fs::read_dir(dir).map_err(io)?;
            if !force && entries.next().is_some() {
                return Err(FurOutputError::NotEmpty {
                    dir: dir.to_owned(),
                });
            }
            Ok(())
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            std::fs::create_dir_all(dir).map_err(io)
        }
        Err(e) => Err(io(e)),
    }
}

/// Writes every file of `bake` into `dir` (checked by [`prepare_dir`] with the same `force`)
/// and returns their paths in the order written.
pub fn write_bake(dir: &Path, bake: &FurBake, force: bool) -> Result<Vec<PathBuf>, FurOutputError> {
    prepare_dir(dir, force)?;
    let v = &bake.volume;
    let mut written = Vec::new();

    let ktx_path = dir.join("fur.ktx2");
    let ktx =
        ktx2_writer::encode_rgba8(v.width, v.height, v.slices, &v.levels).map_err(|source| {
            FurOutputError::Ktx2 {
                path: ktx_path.clone(),
                source,
            }
        })?;
    output::write_atomic(&ktx_path, &ktx)?;
    written.push(ktx_path);

    for k in 0..v.slices {
        let path = dir.join(slice_file_name(k));
        output::write_png_rgba8(&path, v.width, v.height, v.slice(k))?;
        written.push(path);
    }
    // A forced bake with fewer slices than the last one: remove the stale slice files, so the
    // folder never shows slices that are not in fur.ktx2.
    for k in v.slices..1000 {
        let path = dir.join(slice_file_name(k));
        match std::fs::remove_file(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => break,
            Err(source) => return Err(FurOutputError::Io { path, source }),
        }
    }

    for (name, img) in [("fin.png", &bake.fin), ("preview.png", &bake.preview)] {
        let path = dir.join(name);
        output::write_png_rgba8(&path, img.width, img.height, &img.pixels)?;
        written.push(path);
    }

    let path = dir.join("preset.toml");
    let text = format!(
        "# Resolved parameters of this bake (pelage bake).\n{}",
        bake.params.to_toml_string()
    );
    output::write_atomic(&path, text.as_bytes())?;
    written.push(path);
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use pelage_core::fur::{FurParams, bake};

    #[test]
    fn writes_every_file_and_the_volume_reads_back() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("bake");
        let b = bake(&FurParams::small()).unwrap();
        let files = write_bake(&out, &b, false).unwrap();
        assert_eq!(files.len(), 1 + 4 + 3);
        let bytes = std::fs::read(out.join("fur.ktx2")).unwrap();
        let reader = ktx2::Reader::new(&bytes[..]).unwrap();
        assert_eq!(reader.header().layer_count, 4);
        // A full mip chain: 64 x 64 down to 1 x 1.
        assert_eq!(b.params.width, 64);
        assert_eq!(reader.header().level_count, 7);
        for (l, level) in reader.levels().enumerate() {
            assert!(level.data == &b.volume.levels[l][..], "level {l}");
        }
        let slice2 = image::open(out.join("slice_02.png")).unwrap().to_rgba8();
        assert_eq!(slice2.as_raw(), b.volume.slice(2));
        let preset = std::fs::read_to_string(out.join("preset.toml")).unwrap();
        assert_eq!(FurParams::from_toml_str(&preset).unwrap(), b.params);
        let names: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(names.iter().all(|n| !n.contains(".tmp")), "{names:?}");
    }

    #[test]
    fn a_non_empty_folder_needs_force_and_force_removes_stale_slices() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("slice_07.png"), b"old").unwrap();
        let b = bake(&FurParams::small()).unwrap();
        let e = write_bake(dir.path(), &b, false).unwrap_err();
        assert!(e.to_string().contains("--force"), "{e}");
        assert!(!dir.path().join("fur.ktx2").exists());
        // An empty existing folder is fine without force.
        let empty = tempfile::tempdir().unwrap();
        write_bake(empty.path(), &b, false).unwrap();
        // With force: written, and a slice beyond this bake's count from an earlier one goes.
        std::fs::write(dir.path().join("slice_04.png"), b"old").unwrap();
        std::fs::write(dir.path().join("slice_05.png"), b"old").unwrap();
        write_bake(dir.path(), &b, true).unwrap();
        assert!(dir.path().join("fur.ktx2").exists());
        assert!(
            !dir.path().join("slice_04.png").exists() && !dir.path().join("slice_05.png").exists()
        );
    }

    #[test]
    fn a_file_in_the_way_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("taken");
        std::fs::write(&path, b"x").unwrap();
        let e = prepare_dir(&path, true).unwrap_err();
        assert!(
            e.to_string().contains("taken") && e.to_string().contains("not a folder"),
            "{e}"
        );
    }
}
