//! `pelage info` and `pelage pose` as a user runs them: output shape, clip selection by name
//! and index, --out written atomically, and bad input reported with the file name and a
//! non-zero exit status (never a panic).

#[path = "../../../crates/pelage-asset/tests/common/mod.rs"]
mod common;

use serde_json::{Value, json};
use std::path::Path;
use std::process::{Command, Output};

fn main() -> std::process::ExitCode {
    // Run by `pelage_test::harness`: without the glTF sample models the cases that read them
    // are reported as ignored (with `CI=true`, as failed).
    pelage_test::harness::run(
        || pelage_test::harness::cli_probe(env!("CARGO_BIN_EXE_pelage")),
        &[pelage_test::tests!(Nothing:
            info_lists_meshes_skins_clips_and_materials,
            pose_output_shape_and_clip_selection,
            pose_out_writes_the_same_json_to_a_file,
            bad_files_fail_with_the_file_name_and_exit_1,
            info_lists_extensions_ignored_and_repairs,
            info_refuses_a_required_extension_naming_it,
        )],
    )
}

fn pelage(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pelage"))
        .args(args)
        .output()
        .expect("runs pelage")
}

fn os(s: &str) -> &std::ffi::OsStr {
    std::ffi::OsStr::new(s)
}

/// What `pelage info FILE` prints; it must succeed.
fn info_text(file: &std::path::Path) -> String {
    let out = pelage(&[os("info"), file.as_os_str()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn fox() -> std::path::PathBuf {
    pelage_test::gltf_assets().join("Fox/Fox.glb")
}

fn info_lists_meshes_skins_clips_and_materials() {
    let text = info_text(&fox());
    for needle in [
        "576 triangles",
        "1728 vertices",
        "24 joints",
        "Survey",
        "Walk",
        "Run",
        "3.416667",
        "materials",
    ] {
        assert!(text.contains(needle), "{needle:?} missing from:\n{text}");
    }
    let out = pelage(&[
        os("info"),
        os("--json"),
        pelage_test::gltf_assets()
            .join("RecursiveSkeletons/RecursiveSkeletons.glb")
            .as_os_str(),
    ]);
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["skins"].as_array().unwrap().len(), 84);
    assert_eq!(v["joints"], json!(840));
    assert_eq!(v["drawn_triangles"], json!(6384));
}

fn pose_output_shape_and_clip_selection() {
    let out = pelage(&[
        os("pose"),
        fox().as_os_str(),
        os("--clip"),
        os("Walk"),
        os("--time"),
        os("0.25"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["model"], json!("Fox"));
    assert_eq!(v["clip"], json!(1));
    assert_eq!(v["clip_name"], json!("Walk"));
    assert_eq!(v["time"], json!(0.25));
    let nodes = v["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), 1);
    assert_eq!(nodes[0]["skin"], json!(0));
    assert_eq!(
        nodes[0]["primitives"][0]["positions"]
            .as_array()
            .unwrap()
            .len(),
        1728 * 3
    );
    let by_index = pelage(&[
        os("pose"),
        fox().as_os_str(),
        os("--clip"),
        os("1"),
        os("--time"),
        os("0.25"),
    ]);
    assert_eq!(by_index.stdout, out.stdout);
    // --clip without --time is time 0; no --clip is the rest pose with nulls.
    let v: Value = serde_json::from_slice(
        &pelage(&[os("pose"), fox().as_os_str(), os("--clip"), os("0")]).stdout,
    )
    .unwrap();
    assert_eq!(v["time"], json!(0.0));
    let v: Value =
        serde_json::from_slice(&pelage(&[os("pose"), fox().as_os_str()]).stdout).unwrap();
    assert_eq!(
        (v["clip"].clone(), v["clip_name"].clone(), v["time"].clone()),
        (Value::Null, Value::Null, Value::Null)
    );
    let bad = pelage(&[os("pose"), fox().as_os_str(), os("--clip"), os("Dance")]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("Dance"));
}

fn pose_out_writes_the_same_json_to_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pose.json");
    let out = pelage(&[
        os("pose"),
        fox().as_os_str(),
        os("--clip"),
        os("Run"),
        os("--out"),
        path.as_os_str(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty());
    let file: Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    let stdout: Value = serde_json::from_slice(
        &pelage(&[os("pose"), fox().as_os_str(), os("--clip"), os("Run")]).stdout,
    )
    .unwrap();
    assert_eq!(file, stdout);
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary file left"
    );
}

fn fails_naming(path: &Path, cmd: &str) {
    let out = pelage(&[os(cmd), path.as_os_str()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{cmd} {}: {stderr}",
        path.display()
    );
    assert!(
        stderr.contains(&*path.file_name().unwrap().to_string_lossy()),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

fn bad_files_fail_with_the_file_name_and_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = common::skinned_strip();
    doc["accessors"][0]["count"] = json!(1u64 << 31);
    let huge = common::write_embedded(dir.path(), "huge.gltf", doc, &bin);
    let trunc = dir.path().join("trunc.glb");
    std::fs::write(&trunc, &b"glTF\x02\x00\x00\x00\xff\xff\x00\x00"[..]).unwrap();
    let (mut doc, bin) = common::skinned_strip();
    doc["buffers"][0]["uri"] = json!("../../x.bin");
    let path = dir.path().join("escape.gltf");
    std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
    let _ = bin;
    for p in [&huge, &trunc, &path, &dir.path().join("absent.glb")] {
        fails_naming(p, "pose");
        fails_naming(p, "info");
    }
}

fn info_lists_extensions_ignored_and_repairs() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = common::skinned_strip();
    doc["extensionsUsed"] = json!(["KHR_materials_sheen", "KHR_mesh_quantization"]);
    doc["materials"] =
        json!([{"extensions": {"KHR_materials_sheen": {"sheenRoughnessFactor": 0.5}}}]);
    doc["meshes"][0]["primitives"][0]["material"] = json!(0);
    let path = common::write_embedded(dir.path(), "ext.gltf", doc, &bin);
    let text = info_text(&path);
    for needle in [
        "extensions 2 used: KHR_materials_sheen, KHR_mesh_quantization; ignored: KHR_materials_sheen",
        "repairs    2",
        "WEIGHTS: 2 vertices",
        "no NORMAL; computed",
    ] {
        assert!(text.contains(needle), "{needle:?} missing from:\n{text}");
    }
    let out = pelage(&[os("info"), os("--json"), path.as_os_str()]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["extensions_ignored"], json!(["KHR_materials_sheen"]));
    assert_eq!(v["repairs"].as_array().unwrap().len(), 2);
}

fn info_refuses_a_required_extension_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = common::skinned_strip();
    doc["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
    let path = common::write_embedded(dir.path(), "draco.gltf", doc, &bin);
    fails_naming(&path, "info");
    let out = pelage(&[os("info"), path.as_os_str()]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("KHR_draco_mesh_compression"));
}
