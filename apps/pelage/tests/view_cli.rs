//! CLI tier for `pelage view`: a scripted run under an X display draws the creature and the
//! fur panel and writes a screenshot of the window; a bad file or setting is an error before
//! any window opens. Run by `pelage_test::harness` (`harness = false`): without an adapter or
//! an X display the window cases are reported as ignored (with `CI=true`, as failed).

use std::process::Command;

fn main() -> std::process::ExitCode {
    pelage_test::harness::run(
        || pelage_test::harness::cli_probe(env!("CARGO_BIN_EXE_pelage")),
        &[
            pelage_test::tests!(Display:
                a_scripted_session_edits_saves_and_survives_a_bad_drop,
                a_scripted_groom_paints_a_bald_patch_saves_and_undoes,
                scripted_view_shows_the_creature_and_the_panel,
                scripted_view_runs_on_gl_too,
            ),
            pelage_test::tests!(Nothing:
                a_bad_file_is_an_error_naming_it,
                a_bad_setting_is_an_error_naming_the_key,
            ),
        ],
    )
}

fn pelage() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pelage"))
}

/// Mean absolute difference of two RGBA images over a rectangle, 0-255.
fn mean_diff(
    a: &image::RgbaImage,
    b: &image::RgbaImage,
    x: std::ops::Range<u32>,
    y: std::ops::Range<u32>,
) -> f64 {
    let mut sum = 0u64;
    let mut n = 0u64;
    for yy in y {
        for xx in x.clone() {
            let (p, q) = (a.get_pixel(xx, yy), b.get_pixel(xx, yy));
            for c in 0..3 {
                sum += (p[c] as i32 - q[c] as i32).unsigned_abs() as u64;
            }
            n += 3;
        }
    }
    sum as f64 / n.max(1) as f64
}

/// A person's session, played through the window's input: open a glTF character, pause,
/// drag the curliness slider (the hairs and the fur change), save the preset and export the
/// bake by typing paths and clicking, drop a broken file (an error shows and the viewer goes
/// on). Then `pelage bake` of the saved preset gives the exported bake byte for byte, and
/// `pelage render --fur` of it draws the curlier fur.
fn a_scripted_session_edits_saves_and_survives_a_bad_drop() {
    let fox = pelage_test::gltf_assets().join("Fox/Fox.glb");
    assert!(fox.is_file(), "missing test model {}", fox.display());
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let broken = d.join("broken.glb");
    std::fs::write(&broken, b"glTF but not really").unwrap();
    let p = |name: &str| d.join(name).to_string_lossy().replace('\\', "/");
    let script = format!(
        r#"
[[step]]
wait = "bake"
[[step]]
click = "Pause"
[[step]]
shows = "Play"
[[step]]
frames = 1
[[step]]
screenshot = "{before}"
[[step]]
drag = {{ widget = "curliness (curl radius)", to = 0.9 }}
[[step]]
wait = "bake"
[[step]]
screenshot = "{after}"
[[step]]
type = {{ widget = "preset path", text = "{preset}" }}
[[step]]
click = "Save"
[[step]]
type = {{ widget = "export path", text = "{export}" }}
[[step]]
click = "Export"
[[step]]
wait = "export"
[[step]]
drop = "{broken}"
[[step]]
expect_error = "broken.glb"
[[step]]
screenshot = "{error}"
[[step]]
resize = [560, 420]
[[step]]
resize = [900, 640]
[[step]]
screenshot = "{resized}"
"#,
        before = p("before.png"),
        after = p("after.png"),
        preset = p("curly.toml"),
        export = p("exported"),
        broken = p("broken.glb"),
        error = p("error.png"),
        resized = p("resized.png"),
    );
    let script_path = d.join("session.toml");
    std::fs::write(&script_path, script).unwrap();
    let o = pelage()
        .arg("view")
        .arg(&fox)
        .args(["--size", "800x600", "--script"])
        .arg(&script_path)
        // A small bake and few shells keep the test quick on a software rasteriser.
        .args([
            "--set",
            "density=3000",
            "--set",
            "width=64",
            "--set",
            "height=64",
            "--set",
            "look.shells=6",
            // The fur moves in a breeze while the session runs.
            "--set",
            "dynamics.enabled=true",
            "--set",
            "dynamics.wind=[1.5, 0.0, 0.0]",
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "stdout: {stdout}\nstderr: {stderr}");

    // The slider moved the curl radius from straight to curly.
    let drag = stdout
        .lines()
        .find(|l| l.contains("dragged \"curliness (curl radius)\""))
        .unwrap_or_else(|| panic!("no drag in the log:\n{stdout}"));
    let after: f64 = drag.rsplit(' ').next().unwrap().parse().unwrap();
    assert!(after > 0.05, "{drag}");

    // The 3D view changed: the tile's hairs and the fur (the clip is paused).
    let before = image::open(d.join("before.png")).unwrap().to_rgba8();
    let curly = image::open(d.join("after.png")).unwrap().to_rgba8();
    let (w, h) = before.dimensions();
    assert_eq!((w, h), curly.dimensions());
    let view_diff = mean_diff(&before, &curly, w / 2..w - 10, 10..h - 120);
    assert!(
        view_diff > 0.5,
        "the view did not change: mean difference {view_diff:.3}"
    );

    // The saved preset holds the new curl, and `pelage bake` of it gives the exported bake.
    let saved: toml::Table = std::fs::read_to_string(d.join("curly.toml"))
        .unwrap()
        .parse()
        .unwrap();
    let curl = saved["params"]["curl_radius"].as_float().unwrap();
    // ... and the dynamics it ran with.
    assert_eq!(
        saved["dynamics"]["enabled"].as_bool(),
        Some(true),
        "{saved}"
    );
    assert_eq!(
        saved["dynamics"]["wind"][0].as_float(),
        Some(1.5),
        "{saved}"
    );
    assert!(
        (curl - after).abs() < 1e-3,
        "saved curl {curl}, slider {after}"
    );
    let rebaked = d.join("rebaked");
    let b = pelage()
        .arg("bake")
        .arg(d.join("curly.toml"))
        .arg("--out")
        .arg(&rebaked)
        .output()
        .unwrap();
    assert!(b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
    let mut names: Vec<_> = std::fs::read_dir(d.join("exported"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    assert!(names.len() >= 3, "exported {names:?}");
    for n in &names {
        let x = std::fs::read(d.join("exported").join(n)).unwrap();
        let y = std::fs::read(rebaked.join(n)).unwrap_or_default();
        assert!(
            x == y,
            "{n:?} differs between the viewer's export and pelage bake"
        );
    }

    // `pelage render --fur` with the saved preset draws the new fur: not the old one.
    let render = |fur: &str, out: &str| {
        let r = pelage()
            .arg("render")
            .arg(&fox)
            .args([
                "--fur", fur, "--size", "128x128", "--shells", "6", "--out", out,
            ])
            .output()
            .unwrap();
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        image::open(out).unwrap().to_rgba8()
    };
    let mut straight = saved.clone();
    straight["params"]
        .as_table_mut()
        .unwrap()
        .insert("curl_radius".into(), 0.0.into());
    std::fs::write(d.join("straight.toml"), toml::to_string(&straight).unwrap()).unwrap();
    let r_curly = render(&p("curly.toml"), &p("curly.png"));
    let r_straight = render(&p("straight.toml"), &p("straight.png"));
    let fur_diff = mean_diff(&r_curly, &r_straight, 0..128, 0..128);
    assert!(
        fur_diff > 0.2,
        "curly and straight fur render alike: {fur_diff:.3}"
    );

    // The dropped broken file: an error in the window, which went on to the last screenshot.
    assert!(
        stdout.contains("the window shows the error") && stdout.contains("broken.glb"),
        "{stdout}"
    );
    let shot = image::open(d.join("error.png")).unwrap().to_rgba8();
    let red = shot
        .pixels()
        .filter(|p| p[0] > 200 && (p[1] as i32 - 110).abs() < 30 && (p[2] as i32 - 90).abs() < 30)
        .count();
    assert!(
        red > 30,
        "no error text in the window ({red} pixels of its colour)"
    );

    // Resized smaller, then larger: the window went on drawing at its new size.
    let resized = image::open(d.join("resized.png")).unwrap().to_rgba8();
    assert_eq!(resized.dimensions(), (900, 640), "{stdout}");
    assert!(stdout.contains("resized the window to 560x420"), "{stdout}");
}

fn scripted_view_shows_the_creature_and_the_panel() {
    scripted_view(None);
}

/// The same through wgpu's GL backend (llvmpipe through EGL), which cannot view the sRGB frame
/// as linear for egui: the viewer copies it instead, and no validation error is raised.
fn scripted_view_runs_on_gl_too() {
    scripted_view(Some("gl"));
}

fn scripted_view(backend: Option<&str>) {
    let dir = tempfile::tempdir().unwrap();
    let shot = dir.path().join("view.png");
    let mut cmd = pelage();
    if let Some(b) = backend {
        cmd.env("WGPU_BACKEND", b);
    }
    let o = cmd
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
    assert!(stdout.contains("drew 3 frames"), "{stdout}");
    assert!(
        !stderr.contains("Validation Error"),
        "wgpu validation errors:\n{stderr}"
    );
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
    let view: Vec<[u8; 3]> = (10..h - 80)
        .flat_map(|y| (w - 300..w - 10).map(move |x| (x, y)))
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
        warm * 20 > view.len(),
        "the creature is not in the view: {warm} warm pixels of {}",
        view.len()
    );
    assert!(
        panel_coloured * 10 < view.len(),
        "the view looks like the panel"
    );
}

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

/// The density map a groomed .glb carries.
fn carried_density(path: &std::path::Path) -> Option<pelage_core::groom::GroomMap> {
    let fur = pelage_asset::fur_extension::read_carried(path)
        .unwrap_or_else(|e| panic!("{e}"))
        .unwrap_or_else(|| panic!("{} carries no fur", path.display()));
    fur.groom.density
}

fn zeros(m: &pelage_core::groom::GroomMap) -> usize {
    m.texels.chunks_exact(4).filter(|t| t[0] == 0).count()
}

/// Grooming in the viewer, by script: two bald patches painted on the Fox (head and tail)
/// through the brush's stroke path, the view changes; "Save .glb" writes a groomed copy whose
/// density map is what `pelage groom` paints for the same strokes; Undo takes the tail patch
/// away again (and Redo brings it back); the saved file opens in the viewer with its groom and
/// preset; a stroke at a node the Fox lacks fails the run naming the step.
fn a_scripted_groom_paints_a_bald_patch_saves_and_undoes() {
    let fox = pelage_test::gltf_assets().join("Fox/Fox.glb");
    assert!(fox.is_file(), "missing test model {}", fox.display());
    let fox_bytes = std::fs::read(&fox).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let p = |name: &str| d.join(name).to_string_lossy().replace('\\', "/");
    let head = r#"{ brush = "density", value = 0.0, at = ["b_Head_05"], radius = 0.15, strength = 1.0, falloff = "constant" }"#;
    let tail = r#"{ brush = "density", value = 0.0, at = ["b_Tail02_013", "b_Tail03_014"], radius = 0.08, falloff = "constant" }"#;
    let script = format!(
        r#"
[[step]]
wait = "bake"
[[step]]
click = "Pause"
[[step]]
frames = 2
[[step]]
screenshot = "{before}"
[[step]]
frames = 2
[[step]]
screenshot = "{again}"
[[step]]
stroke = {head}
[[step]]
stroke = {tail}
[[step]]
frames = 2
[[step]]
screenshot = "{after}"
[[step]]
type = {{ widget = "groom path", text = "{both}" }}
[[step]]
click = "Save .glb"
[[step]]
type = {{ widget = "maps folder", text = "{maps}" }}
[[step]]
click = "Export maps"
[[step]]
click = "Undo"
[[step]]
type = {{ widget = "groom path", text = "{undone}" }}
[[step]]
click = "Save .glb"
[[step]]
click = "Redo"
[[step]]
type = {{ widget = "groom path", text = "{redone}" }}
[[step]]
click = "Save .glb"
[[step]]
click = "paint with the brush"
[[step]]
click = "brush density"
[[step]]
drag_view = {{ from = [0.18, 0.48], to = [0.42, 0.5] }}
[[step]]
type = {{ widget = "groom path", text = "{mouse}" }}
[[step]]
click = "Save .glb"
"#,
        before = p("before.png"),
        again = p("again.png"),
        after = p("after.png"),
        both = p("both.glb"),
        maps = p("maps"),
        undone = p("undone.glb"),
        redone = p("redone.glb"),
        mouse = p("mouse.glb"),
    );
    let script_path = d.join("groom.toml");
    std::fs::write(&script_path, script).unwrap();
    let small = [
        "--set",
        "density=3000",
        "--set",
        "width=64",
        "--set",
        "height=64",
        "--set",
        "look.shells=6",
    ];
    let o = pelage()
        .arg("view")
        .arg(&fox)
        .args(["--size", "720x480", "--script"])
        .arg(&script_path)
        .args(small)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "stdout: {stdout}\nstderr: {stderr}");
    assert!(stdout.contains("painted a density stroke"), "{stdout}");
    assert_eq!(std::fs::read(&fox).unwrap(), fox_bytes, "the input changed");

    // The view: still between the two shots before, changed by the strokes.
    let img = |n: &str| image::open(d.join(n)).unwrap().to_rgba8();
    let (before, again, after) = (img("before.png"), img("again.png"), img("after.png"));
    let (w, h) = before.dimensions();
    let still = mean_diff(&before, &again, w / 2..w - 10, 10..h - 80);
    let painted = mean_diff(&before, &after, w / 2..w - 10, 10..h - 80);
    assert!(
        painted > 0.08 && painted > still * 4.0 + 0.05,
        "the strokes did not change the view: {painted:.3} (unpainted frames differ by {still:.3})"
    );

    // Saved: bald where painted, as `pelage groom` paints the same strokes.
    let both = carried_density(&d.join("both.glb")).expect("a density map");
    let n_both = zeros(&both);
    assert!(n_both > 50, "{n_both} bald texels");
    assert!(
        both.texels.chunks_exact(4).filter(|t| t[0] == 255).count() > n_both,
        "the whole Fox went bald"
    );
    std::fs::write(
        d.join("strokes.toml"),
        format!("stroke = [{head}, {tail}]\n"),
    )
    .unwrap();
    let cli = pelage()
        .arg("groom")
        .arg(&fox)
        .arg("--out")
        .arg(d.join("cli.glb"))
        .arg("--strokes")
        .arg(d.join("strokes.toml"))
        .output()
        .unwrap();
    assert!(
        cli.status.success(),
        "{}",
        String::from_utf8_lossy(&cli.stderr)
    );
    assert_eq!(
        carried_density(&d.join("cli.glb")).as_ref(),
        Some(&both),
        "the viewer's strokes differ from pelage groom's"
    );
    // The exported map is the saved one.
    let exported = pelage_asset::groom_maps::read_map(
        &d.join("maps/density.png"),
        pelage_core::groom::MapKind::Density,
    )
    .unwrap();
    assert_eq!(exported, both);

    // Undo took the tail's patch away, and only it; redo brought it back.
    let undone = carried_density(&d.join("undone.glb")).expect("a density map");
    let n_undone = zeros(&undone);
    assert!(n_undone > 0 && n_undone < n_both, "{n_undone} vs {n_both}");
    for (a, b) in undone
        .texels
        .chunks_exact(4)
        .zip(both.texels.chunks_exact(4))
    {
        assert!(a[0] >= b[0], "undo painted something");
    }
    assert_eq!(carried_density(&d.join("redone.glb")), Some(both.clone()));

    // The mouse: a drag across the Fox's body with the brush on thinned the fur under it
    // (the brush's default: density 0, smooth falloff), and only thinned it.
    let mouse = carried_density(&d.join("mouse.glb")).expect("a density map");
    let thinned = (mouse.texels.chunks_exact(4))
        .zip(both.texels.chunks_exact(4))
        .filter(|(a, b)| {
            assert!(a[0] <= b[0], "the brush thickened the fur");
            a[0] < b[0]
        })
        .count();
    assert!(thinned > 20, "the drag painted {thinned} texels:\n{stdout}");

    // The saved file opens with its groom (and its preset: its shells), and saves it again;
    // a stroke at a node the Fox lacks then fails the run, naming the step.
    let script = format!(
        r#"
[[step]]
wait = "bake"
[[step]]
type = {{ widget = "groom path", text = "{resaved}" }}
[[step]]
click = "Save .glb"
[[step]]
stroke = {{ brush = "clump", value = 0.5, at = ["b_Nose_99"] }}
"#,
        resaved = p("resaved.glb"),
    );
    std::fs::write(&script_path, script).unwrap();
    let o = pelage()
        .arg("view")
        .arg(d.join("both.glb"))
        .args(["--size", "480x320", "--script"])
        .arg(&script_path)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("step 4") && stderr.contains("b_Nose_99"),
        "{stderr}"
    );
    let resaved = pelage_asset::fur_extension::read_carried(&d.join("resaved.glb"))
        .unwrap()
        .unwrap();
    assert_eq!(resaved.groom.density, Some(both));
    assert_eq!(resaved.preset.unwrap().look.shells, 6);
}
