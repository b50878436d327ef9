//! Exit statuses: 0 on success, 1 on a failure, 2 for a usage error (clap), 3 when no GPU adapter
//! can be had. No adapter is made certain by pointing the Vulkan loader at no driver and keeping
//! the other backends out (WGPU_BACKEND=vulkan), so this needs no GPU at all.

use std::process::Command;

fn pelage() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pelage"))
}

#[test]
fn no_adapter_exits_3_with_advice() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let o = pelage()
        .args(["render", "--mesh", "sphere", "--size", "32x32", "--out"])
        .arg(&out)
        .env("WGPU_BACKEND", "vulkan")
        .env("VK_DRIVER_FILES", "/nonexistent")
        .env("VK_ICD_FILENAMES", "/nonexistent")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{stderr}");
    assert!(stderr.contains("no usable GPU adapter"), "{stderr}");
    assert!(stderr.contains("mesa-vulkan-drivers"), "{stderr}");
    assert!(!out.exists(), "nothing is written without an adapter");
}

#[test]
fn a_usage_error_exits_2_and_a_bad_file_1() {
    let o = pelage()
        .args(["render", "--size", "banana"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("WIDTHxHEIGHT"));
    let o = pelage()
        .args(["info", "/nonexistent/model.glb"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("model.glb"));
}

#[test]
fn headless_runs_print_no_wayland_noise() {
    // What a machine without a desktop session has: neither variable set.
    let o = pelage()
        .arg("adapters")
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(!stderr.contains("XDG_RUNTIME_DIR"), "{stderr}");
}
