//! What the viewer shows: the built-in creature or a glTF file, loaded on the CPU. A file that
//! cannot be used comes back as an error for the window to show; nothing here panics on a
//! user's file.

use anyhow::{Context, bail};
use pelage_asset::fur_extension::{self, CarriedFur};
use pelage_asset::gltf::ImportOptions;
use pelage_core::creature::{self, CreatureParams};
use pelage_core::model::Model;
use std::path::{Path, PathBuf};

/// A loaded model and how to name it.
#[derive(Debug)]
pub struct Loaded {
    pub name: String,
    pub model: Model,
    /// True for the built-in creature (its fur preset is `presets/wolf.toml`).
    pub builtin: bool,
    /// The file it came from (none for the creature).
    pub path: Option<PathBuf>,
    /// The groom and fur preset the file carries (its `PELAGE_fur`), if any.
    pub carried: Option<CarriedFur>,
}

/// Loads `path` (.gltf or .glb), or builds the creature when `path` is None. Errors when the
/// file cannot be read or parsed, or draws no triangles.
pub fn load(path: Option<&Path>) -> anyhow::Result<Loaded> {
    let Some(path) = path else {
        let model = creature::build(&CreatureParams::default())
            .context("cannot build the built-in creature")?;
        return Ok(Loaded {
            name: "built-in creature".into(),
            model,
            builtin: true,
            path: None,
            carried: None,
        });
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if !matches!(ext.as_deref(), Some("gltf" | "glb")) {
        bail!(
            "{}: not a glTF file (the viewer opens .gltf and .glb)",
            path.display()
        );
    }
    // Tangents everywhere, as `pelage groom` imports: a comb's direction is in the tangent
    // frame, the same on the canvas strokes paint through and on the GPU.
    let model = pelage_asset::gltf::import(path, &ImportOptions::for_fur())?;
    let carried = fur_extension::read_carried(path)?;
    let drawn: usize = model
        .drawn_nodes()
        .into_iter()
        .filter_map(|n| model.hierarchy.nodes()[n].mesh)
        .flat_map(|m| &model.meshes[m].primitives)
        .map(|p| p.mesh.triangle_count())
        .sum();
    if drawn == 0 {
        bail!("{}: the default scene draws no triangles", path.display());
    }
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into(),
    );
    Ok(Loaded {
        name,
        model,
        builtin: false,
        path: Some(path.to_owned()),
        carried,
    })
}

/// The clip names of `model` for the clip list ("clip N" for unnamed ones).
pub fn clip_names(model: &Model) -> Vec<String> {
    model
        .clips
        .iter()
        .enumerate()
        .map(|(i, c)| c.name.clone().unwrap_or_else(|| format!("clip {i}")))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_files_are_errors_that_name_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("missing.glb");
        let e = format!("{:#}", load(Some(&missing)).unwrap_err());
        assert!(e.contains("missing.glb"), "{e}");

        let garbage = dir.path().join("garbage.glb");
        std::fs::write(&garbage, b"glTF\x02\0\0\0not really a binary glTF").unwrap();
        let e = format!("{:#}", load(Some(&garbage)).unwrap_err());
        assert!(e.contains("garbage.glb"), "{e}");

        let json = dir.path().join("broken.gltf");
        std::fs::write(&json, "{ \"asset\": ").unwrap();
        let e = format!("{:#}", load(Some(&json)).unwrap_err());
        assert!(e.contains("broken.gltf"), "{e}");

        let empty = dir.path().join("empty.gltf");
        std::fs::write(&empty, r#"{"asset":{"version":"2.0"}}"#).unwrap();
        let e = format!("{:#}", load(Some(&empty)).unwrap_err());
        assert!(e.contains("no triangles"), "{e}");

        let png = dir.path().join("picture.png");
        std::fs::write(&png, b"\x89PNG").unwrap();
        let e = format!("{:#}", load(Some(&png)).unwrap_err());
        assert!(e.contains("not a glTF file"), "{e}");
    }

    #[test]
    fn no_path_is_the_builtin_creature_with_its_clips() {
        let l = load(None).unwrap();
        assert!(l.builtin);
        assert!(l.model.triangle_count() > 1000);
        let names = clip_names(&l.model);
        assert!(names.iter().any(|n| n == "walk"), "{names:?}");
    }
}
