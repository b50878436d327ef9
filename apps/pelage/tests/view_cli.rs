//! CLI tier for `pelage view`: a scripted run under an X display draws the creature and the
//! fur panel and writes a screenshot of the window; a bad file or setting is an error before
//! any window opens.

use std::process::Command;

fn pelage() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pelage"))
}

fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "0" && v != "false")
}

/// True when an X display is set; under CI a missing one fails the test rather than skipping.
fn have_display() -> bool {
    if std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty()) {
        return true;
    }
    assert!(
        !in_ci(),
        "CI is set but there is no DISPLAY: run the tests through scripts/test (it starts Xvfb)"
    );
    eprintln!(
        "\n*** SKIPPING the viewer window test: no DISPLAY. Run scripts/test, which starts Xvfb, \
         or set DISPLAY. ***\n"
    );
    false
}

#[test]
fn scripted_view_shows_the_creature_and_the_panel() {
    if !have_display() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let shot = dir.path().join("view.png");
    let o = pelage()
        .args(["view", "--frames", "3", "--size", "640x400", "--screenshot"])
        .arg(&shot)
        // A small bake keeps the test quick on a software rasteriser.
        .args([
            "--set",
            "density=4000",
            "--set",
            "width=64",
            "--set",
            "height=64",
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "stdout: {stdout}\nstderr: {stderr}");
    assert!(stdout.contains("after 3 frames"), "{stdout}");
    let img = image::open(&shot).unwrap().to_rgba8();
    let (w, h) = img.dimensions();
    assert!(w >= 600 && h >= 380, "window screenshot is {w}x{h}");

    // The fur panel on the left: mostly egui's flat panel colour (one grey, r = g = b).
    let panel: Vec<[u8; 3]> = (40..h - 120)
        .flat_map(|y| (4..200).map(move |x| (x, y)))
        .map(|(x, y)| {
            let p = img.get_pixel(x, y);
            [p[0], p[1], p[2]]
        })
        .collect();
    let mut counts = std::collections::HashMap::new();
    for p in &panel {
        *counts.entry(*p).or_insert(0usize) += 1;
    }
    let (mode, n) = counts.iter().max_by_key(|(_, n)| **n).unwrap();
    assert!(
        *n * 2 > panel.len() && mode[0] == mode[1] && mode[1] == mode[2],
        "no flat panel colour on the left: mode {mode:?} covers {n} of {}",
        panel.len()
    );

    // The 3D view on the right: the creature's coat (warm colours: red above blue) over much
    // of it, and little of the panel's colour.
    let view: Vec<[u8; 3]> = (20..h - 140)
        .flat_map(|y| (w - 260..w - 20).map(move |x| (x, y)))
        .map(|(x, y)| {
            let p = img.get_pixel(x, y);
            [p[0], p[1], p[2]]
        })
        .collect();
    let warm = view
        .iter()
        .filter(|p| p[0] as i32 > p[2] as i32 + 12 && p[0] > 40)
        .count();
    let panel_coloured = view.iter().filter(|p| *p == mode).count();
    assert!(
        warm * 10 > view.len(),
        "the creature is not in the view: {warm} warm pixels of {}",
        view.len()
    );
    assert!(
        panel_coloured * 10 < view.len(),
        "the view looks like the panel"
    );
}

#[test]
fn a_bad_file_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.glb");
    std::fs::write(&bad, b"not a glb at all").unwrap();
    let o = pelage()
        .arg("view")
        .arg(&bad)
        .args(["--frames", "1", "--screenshot"])
        .arg(dir.path().join("x.png"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("bad.glb"), "{stderr}");
    assert!(!dir.path().join("x.png").exists());
}

#[test]
fn a_bad_setting_is_an_error_naming_the_key() {
    let o = pelage()
        .args([
            "view",
            "--set",
            "curliness=0.8",
            "--frames",
            "1",
            "--screenshot",
            "x.png",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("curliness"), "{stderr}");
}
