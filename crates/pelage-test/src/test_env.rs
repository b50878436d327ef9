//! What the tests read from their environment: whether they run under CI, and where the glTF
//! sample models are. Only `std`, so that pelage-asset's tests can include this file by
//! `#[path]` (they cannot depend on pelage-test, which depends on pelage-asset); everything
//! else reaches it as `pelage_test::in_ci`, `pelage_test::gltf_assets` and
//! `pelage_test::workspace_root`.

use std::path::{Path, PathBuf};

/// True when `CI` is set to anything but empty, `0` or `false`. Under CI a test that lacks what
/// it needs (an adapter, a display) fails instead of being ignored.
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "0" && v != "false")
}

/// Where the Khronos glTF sample models live: `$PELAGE_GLTF_ASSETS` when set and not empty,
/// else `../shared/assets/gltf` beside the workspace root (the folder holding `Cargo.lock`).
/// They are read from there, never copied.
pub fn gltf_assets() -> PathBuf {
    match std::env::var_os("PELAGE_GLTF_ASSETS") {
        Some(p) if !p.is_empty() => PathBuf::from(p),
        _ => workspace_root().join("../shared/assets/gltf"),
    }
}

/// Why the glTF sample models cannot be read, when they cannot: the folder `gltf_assets`
/// names is missing or holds no `Fox/Fox.glb` (they are not in the repository; set
/// `PELAGE_GLTF_ASSETS` to the folder of the Khronos glTF sample models).
pub fn sample_models_missing() -> Option<String> {
    let dir = gltf_assets();
    (!dir.join("Fox/Fox.glb").is_file()).then(|| {
        format!(
            "no glTF sample models at {} (they are not in the repository: set \
             PELAGE_GLTF_ASSETS to the folder of the Khronos glTF sample models, which holds \
             Fox/Fox.glb)",
            dir.display()
        )
    })
}

/// The workspace root: the nearest folder above the including crate's manifest that holds
/// `Cargo.lock` (the same for every crate of the workspace).
pub fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest
        .ancestors()
        .find(|a| a.join("Cargo.lock").is_file())
        .unwrap_or(manifest)
        .to_path_buf()
}
