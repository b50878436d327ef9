//! `pelage bake` end to end: the built binary run on small presets in temporary folders.

use std::path::Path;
use std::process::{Command, Output};

fn pelage(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pelage"))
        .args(args)
        .output()
        .expect("run pelage")
}

/// A preset small enough to bake in a moment in a debug build.
fn write_small_preset(dir: &Path) -> String {
    let path = dir.join("small.toml");
    std::fs::write(
        &path,
        "density = 1500\nslices = 4\nwidth = 64\nheight = 64\nfin_width = 64\nfin_height = 32\npreview_size = 64\n",
    )
    .unwrap();
    path.to_string_lossy().into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn bake_writes_the_folder_refuses_to_overwrite_and_force_works() {
    let tmp = tempfile::tempdir().unwrap();
    let preset = write_small_preset(tmp.path());
    let out = tmp.path().join("fur");
    let out_s = out.to_string_lossy().into_owned();

    let o = pelage(&["bake", &preset, "--out", &out_s]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut expected = vec!["fur.ktx2", "fin.png", "preview.png", "preset.toml"];
    let slices = [
        "slice_00.png",
        "slice_01.png",
        "slice_02.png",
        "slice_03.png",
    ];
    expected.extend(slices);
    for name in &expected {
        assert!(out.join(name).is_file(), "{name} missing");
    }
    let ktx = std::fs::read(out.join("fur.ktx2")).unwrap();
    assert_eq!(
        &ktx[12..16],
        &37u32.to_le_bytes(),
        "VK_FORMAT_R8G8B8A8_UNORM"
    );
    let before: Vec<Vec<u8>> = expected
        .iter()
        .map(|n| std::fs::read(out.join(n)).unwrap())
        .collect();

    // Again without --force, with another seed: refused, nothing touched.
    let o = pelage(&["bake", &preset, "--out", &out_s, "--seed", "5"]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(
        err.contains("not empty") && err.contains("--force") && err.contains(&out_s),
        "{err}"
    );
    let after: Vec<Vec<u8>> = expected
        .iter()
        .map(|n| std::fs::read(out.join(n)).unwrap())
        .collect();
    assert!(before == after, "a refused bake changed the folder");

    // With --force: rewritten, and the new seed is in the resolved preset.
    let o = pelage(&["bake", &preset, "--out", &out_s, "--seed", "5", "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let resolved = std::fs::read_to_string(out.join("preset.toml")).unwrap();
    assert!(resolved.contains("seed = 5"), "{resolved}");
    assert_ne!(std::fs::read(out.join("fur.ktx2")).unwrap(), ktx);
}

#[test]
fn missing_preset_file_fails_naming_the_path() {
    let tmp = tempfile::tempdir().unwrap();
    let missing = tmp.path().join("no-such-preset.toml");
    let out = tmp.path().join("out");
    let o = pelage(&[
        "bake",
        &missing.to_string_lossy(),
        "--out",
        &out.to_string_lossy(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains(&*missing.to_string_lossy()),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists(), "nothing is written for a bad preset");
}

#[test]
fn bad_toml_and_bad_values_fail_naming_the_file_and_the_problem() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out").to_string_lossy().into_owned();
    for (name, text, wanted) in [
        ("syntax.toml", "density = = 3\n", "syntax.toml"),
        ("unknown.toml", "densty = 3\n", "densty"),
        (
            "range.toml",
            "slices = 100000\n",
            "`slices` = 100000 is out of range (allowed: 1 to 64)",
        ),
        (
            "huge.toml",
            "density = 1000000000\n",
            "`density` = 1000000000",
        ),
    ] {
        let path = tmp.path().join(name);
        std::fs::write(&path, text).unwrap();
        let o = pelage(&["bake", &path.to_string_lossy(), "--out", &out]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{name}: {err}");
        assert!(err.contains(name) && err.contains(wanted), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
}

#[test]
fn list_prints_the_builtin_presets() {
    let o = pelage(&["bake", "--list"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    for name in ["underfur", "guard", "curly", "wolfman"] {
        assert!(
            text.lines().any(|l| l.starts_with(name)),
            "{name} not listed:\n{text}"
        );
    }
}

#[test]
fn unknown_builtin_name_lists_the_builtins() {
    let o = pelage(&["bake", "wolfmann", "--out", "/nonexistent/never"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("wolfmann")
            && err.contains("built-ins: wolf, fox, sphere, cream, underfur, guard, curly, wolfman"),
        "{err}"
    );
}

#[test]
fn builtin_preset_bakes_by_name() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("wolf");
    let o = pelage(&["bake", "wolfman", "--out", &out.to_string_lossy()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        out.join("slice_07.png").is_file() && !out.join("slice_08.png").exists(),
        "wolfman has 8 slices"
    );
}
