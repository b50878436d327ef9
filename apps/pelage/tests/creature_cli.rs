//! `pelage export-creature` as a user runs it: a .glb that pelage's own importer and `pelage
//! info` read back (about 20,000 triangles, 40+ bones, walk/trot/idle), the same bytes for the
//! same seed and different ones for another, and bad parameters reported by field and range
//! with a non-zero exit status and no file left behind.

use std::ffi::OsStr;
use std::path::Path;
use std::process::{Command, Output};

fn pelage(args: &[&OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pelage"))
        .args(args)
        .output()
        .expect("runs pelage")
}

fn os(s: &str) -> &OsStr {
    OsStr::new(s)
}

fn export(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![os("export-creature"), out.as_os_str()];
    args.extend(extra.iter().map(|s| os(s)));
    pelage(&args)
}

#[test]
fn exports_a_creature_that_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("wolf.glb");
    let run = export(&out, &[]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let said = String::from_utf8_lossy(&run.stdout);
    assert!(
        said.contains("triangles") && said.contains("walk"),
        "{said}"
    );
    let model = pelage_asset::gltf::import(&out, &Default::default()).unwrap();
    let t = model.triangle_count();
    assert!((16_000..=24_000).contains(&t), "{t} triangles");
    assert!(model.skins[0].joint_count() >= 40);
    let names: Vec<_> = model.clips.iter().filter_map(|c| c.name.clone()).collect();
    assert_eq!(names, ["walk", "trot", "idle"]);
    // `pelage info` sees the same file.
    let info = pelage(&[os("info"), os("--json"), out.as_os_str()]);
    assert!(info.status.success());
    let v: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
    assert_eq!(v["triangles"].as_u64(), Some(t as u64));
    assert_eq!(v["warnings"].as_array().map(Vec::len), Some(0));
    // The Khronos validator finds nothing wrong (the eyes and nose are a second primitive, the
    // tangents the groom's frame).
    pelage_test::assert_valid_gltf(&out);
    // Nor in the fox and the bear cub.
    for variant in ["fox", "bear-cub"] {
        let params =
            pelage_test::workspace_root().join(format!("presets/creatures/{variant}.toml"));
        let file = dir.path().join(format!("{variant}.glb"));
        let run = export(&file, &["--params", params.to_str().unwrap()]);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        pelage_test::assert_valid_gltf(&file);
    }
}

#[test]
fn same_seed_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b, c) = (
        dir.path().join("a.glb"),
        dir.path().join("b.glb"),
        dir.path().join("c.glb"),
    );
    for (path, seed) in [(&a, "5"), (&b, "5"), (&c, "6")] {
        let run = export(path, &["--seed", seed, "--detail", "0.4"]);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
    }
    let read = |p: &Path| std::fs::read(p).unwrap();
    assert!(read(&a) == read(&b), "same seed gave different files");
    assert!(read(&a) != read(&c), "another seed gave the same file");
}

#[test]
fn bad_parameters_name_the_field_and_range() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("wolf.glb");
    let run = export(&out, &["--detail", "9"]);
    assert_eq!(run.status.code(), Some(1));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("`detail` = 9") && err.contains("0.25..=3"),
        "{err}"
    );
    assert!(!out.exists());
    let params = dir.path().join("p.toml");
    std::fs::write(&params, "leg_length = 1.2\nwings = 2\n").unwrap();
    let run = export(&out, &["--params", params.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(1));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("p.toml") && err.contains("wings"), "{err}");
    assert!(!out.exists());
}
