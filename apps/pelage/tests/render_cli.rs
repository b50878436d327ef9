//! CLI tier for `pelage render` and the top-level command: exit codes, error text, output files.
//! Run by `pelage_test::harness` (`harness = false`): without an adapter the rendering cases
//! are reported as ignored (with `CI=true`, as failed); the others run anywhere.

use std::process::Command;

fn main() -> std::process::ExitCode {
    pelage_test::harness::run(
        || pelage_test::harness::cli_probe(env!("CARGO_BIN_EXE_pelage")),
        &[
            pelage_test::tests!(Adapter:
                render_writes_a_png_of_the_lit_mesh,
                an_unwritable_output_fails_naming_the_file,
                an_absurd_size_is_refused_before_allocating,
                the_reference_and_the_fur_shadow_method_are_reported,
                wind_leans_the_fur_downwind,
                frames_with_gif_write_an_animation,
                fur_modes_draw_strands_or_not,
                raymarch_mode_draws_one_marched_layer,
                an_exported_scene_validates_and_reads_back,
                an_exported_reference_holds_every_hair_the_skin_the_ground_and_the_light,
                a_reference_export_is_refused_without_fur_or_for_frames,
            ),
            pelage_test::tests!(Nothing:
                an_out_of_range_lighting_field_names_it_and_its_range,
                no_adapter_exits_with_a_clear_message,
                a_bad_size_is_rejected_with_the_reason,
                an_out_of_range_wind_names_the_field_and_range,
                help_and_version,
            ),
        ],
    )
}

fn pelage() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pelage"))
}

fn render_writes_a_png_of_the_lit_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("torus.png");
    let o = pelage()
        .args(["render", "--mesh", "torus", "--size", "96x64", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let img = image::open(&out).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (96, 64));
    // The mesh is lit: the torus rim in front of the centre is brighter than the background.
    let lum = |p: &image::Rgba<u8>| p[0] as u32 + p[1] as u32 + p[2] as u32;
    let brightest = img.pixels().map(lum).max().unwrap();
    assert!(brightest > lum(img.get_pixel(0, 0)) + 150, "nothing lit");
    // Nothing else is left in the folder (the temporary name was renamed).
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

/// `pelage render --mesh sphere --no-ground --fur PRESET --size SIZE EXTRA --out OUT`, which
/// must succeed: the image and what it printed.
fn furry_sphere(
    preset: &std::path::Path,
    size: &str,
    extra: &[&str],
    out: &std::path::Path,
) -> (image::RgbaImage, String) {
    let o = pelage()
        .args([
            "render",
            "--mesh",
            "sphere",
            "--no-ground",
            "--size",
            size,
            "--fur",
        ])
        .arg(preset)
        .args(extra)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    (image::open(out).unwrap().to_rgba8(), stdout)
}

/// `--reference` draws 64 shells at twice the size and averages down to the size asked for;
/// `--fur-shadows hashed` and the default say which method the fur's shadows used; by default
/// the level of detail draws fewer shells of fur this short on screen, `--lod off` all.
fn the_reference_and_the_fur_shadow_method_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    let preset = dir.path().join("fur.toml");
    std::fs::write(&preset, "bake = \"guard\"\n[params]\ndensity = 2000\nslices = 8\nwidth = 64\nheight = 64\n[look]\nshells = 4\n").unwrap();
    let run = |extra: &[&str], name: &str| {
        let (img, stdout) = furry_sphere(&preset, "64x48", extra, &dir.path().join(name));
        assert_eq!(img.dimensions(), (64, 48), "{stdout}");
        stdout
    };
    let reference = run(&["--reference"], "reference.png");
    assert!(
        reference.contains("reference: 2x2 supersampled"),
        "{reference}"
    );
    assert!(reference.contains("64 shells"), "{reference}");
    let hashed = run(
        &["--fur-shadows", "hashed", "--kajiya-kay", "--lod", "off"],
        "hashed.png",
    );
    assert!(
        hashed.contains("4 shells") && hashed.contains("hashed fur shadows"),
        "{hashed}"
    );
    let default = run(&[], "default.png");
    assert!(
        default.contains("deep opacity fur shadows")
            || default.contains("hashed fur shadows (no deep opacity map:"),
        "{default}"
    );
    assert!(default.contains(" 2 shells"), "{default}");
}

/// `--wind 4,0,0` and `--wind -4,0,0` on a furry sphere seen from the front lean its
/// silhouette opposite ways: the fur's coverage moves right, then left, of the still fur's.
fn wind_leans_the_fur_downwind() {
    let dir = tempfile::tempdir().unwrap();
    let preset = dir.path().join("fur.toml");
    std::fs::write(
        &preset,
        "bake = \"guard\"\n[params]\ndensity = 3000\nslices = 8\nwidth = 64\nheight = 64\n\
         [look]\nshells = 8\nlength = 0.08\ntiling = 2.0\n\
         [dynamics]\ngust = 0.0\nturbulence = 0.0\n",
    )
    .unwrap();
    let view = ["--no-shadows", "--view", "0,0,1", "--zoom", "1.6"];
    let run = |extra: &[&str], name: &str| {
        let args: Vec<&str> = view.iter().chain(extra).copied().collect();
        furry_sphere(&preset, "96x96", &args, &dir.path().join(name))
    };
    let (still, text) = run(&["--no-dynamics"], "still.png");
    assert!(!text.contains("fur dynamics"), "{text}");
    let (east, text) = run(&["--wind", "4,0,0"], "east.png");
    assert!(text.contains("fur dynamics"), "{text}");
    let (west, _) = run(&["--wind=-4,0,0"], "west.png");
    // The silhouette's middle: per row, halfway between the first and last pixel that differs
    // from the background, averaged over the rows the subject covers.
    let middle = |img: &image::RgbaImage| {
        let bg = img.get_pixel(0, 0).0;
        let covered = |x: u32, y: u32| {
            let p = img.get_pixel(x, y).0;
            (0..3)
                .map(|c| (p[c] as i32 - bg[c] as i32).abs())
                .sum::<i32>()
                > 24
        };
        let (mut sum, mut rows) = (0.0f64, 0);
        for y in 0..img.height() {
            let xs: Vec<u32> = (0..img.width()).filter(|&x| covered(x, y)).collect();
            if let (Some(a), Some(b)) = (xs.first(), xs.last()) {
                sum += f64::from(a + b) / 2.0;
                rows += 1;
            }
        }
        sum / f64::from(rows.max(1))
    };
    let (s, e, w) = (middle(&still), middle(&east), middle(&west));
    assert!(
        e > s + 1.0 && w < s - 1.0,
        "silhouette middles: west {w:.2}, still {s:.2}, east {e:.2}"
    );
}

/// `--frames A..B --gif` writes the PNG frames and anim.gif of them; `--gif` alone is refused.
fn frames_with_gif_write_an_animation() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("seq");
    let o = pelage()
        .args([
            "render", "--mesh", "cube", "--size", "48x32", "--frames", "0..3", "--gif",
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("anim.gif"));
    let gif = std::fs::read(out.join("anim.gif")).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");
    for f in 0..3 {
        assert!(out.join(format!("frame_{f:05}.png")).is_file());
    }
    let o = pelage()
        .args(["render", "--mesh", "cube", "--size", "48x32", "--gif"])
        .arg("--out")
        .arg(dir.path().join("x.png"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--gif needs --frames"));
}

/// Pixels of `img` unlike its top-left pixel (the background) by more than a little.
fn covered(img: &image::RgbaImage) -> usize {
    let bg = img.get_pixel(0, 0).0;
    (img.pixels())
        .filter(|p| {
            (0..3)
                .map(|c| (p[c] as i32 - bg[c] as i32).abs())
                .sum::<i32>()
                > 24
        })
        .count()
}

/// How far from the picture's centre each of its covered pixels (as `covered` counts them) is.
fn distances(img: &image::RgbaImage) -> Vec<f64> {
    let bg = img.get_pixel(0, 0).0;
    let (cx, cy) = (img.width() as f64 / 2.0, img.height() as f64 / 2.0);
    (img.enumerate_pixels())
        .filter(|(_, _, p)| {
            (0..3)
                .map(|c| (p[c] as i32 - bg[c] as i32).abs())
                .sum::<i32>()
                > 24
        })
        .map(|(x, y, _)| ((x as f64 + 0.5 - cx).powi(2) + (y as f64 + 0.5 - cy).powi(2)).sqrt())
        .collect()
}

/// A small, quick fur preset (8 shells over a 64 x 64 volume of 8 slices) in `dir`.
fn small_fur_preset(dir: &std::path::Path) -> std::path::PathBuf {
    let preset = dir.join("fur.toml");
    std::fs::write(
        &preset,
        "bake = \"guard\"\n[params]\ndensity = 3000\nslices = 8\nwidth = 64\nheight = 64\n\
         [look]\nshells = 8\nlength = 0.08\n",
    )
    .unwrap();
    preset
}

/// `--fur-mode raymarch` draws the fur as one ray-marched layer (the report says 1 shell), a
/// coat at least as wide as the shells' (without fins: the march sees the outline's fur edge-on,
/// the shells only as sheets) and a different picture from theirs.
fn raymarch_mode_draws_one_marched_layer() {
    let dir = tempfile::tempdir().unwrap();
    let preset = small_fur_preset(dir.path());
    let run = |mode: &str| {
        let out = dir.path().join(format!("{mode}.png"));
        furry_sphere(
            &preset,
            "96x96",
            &["--no-fins", "--fur-mode", mode, "--lod", "off"],
            &out,
        )
    };
    let (marched, text) = run("raymarch");
    assert!(
        text.contains(" 1 shells") && text.contains(" 0 strands"),
        "{text}"
    );
    let (shells, text) = run("shells");
    assert!(text.contains(" 8 shells"), "{text}");
    let bare = furry_sphere(
        &preset,
        "96x96",
        &["--no-fur"],
        &dir.path().join("bare.png"),
    )
    .0;
    let covered = |img: &image::RgbaImage| covered(img) as f64;
    let (m, s, b) = (covered(&marched), covered(&shells), covered(&bare));
    assert!(
        m > b * 1.05,
        "no coat beyond the bare sphere: {m} vs {b} pixels"
    );
    assert!(
        m >= 0.95 * s,
        "a narrower coat than the shells': {m} vs {s}"
    );
    assert_ne!(
        marched.as_raw(),
        shells.as_raw(),
        "the same picture as the shells"
    );
}

/// `--fur-mode strands` draws the strands asked for (single hairs past the shells' silhouette:
/// more pixels covered), `shells` none, and the default hybrid draws them only where the fur is
/// large on screen.
fn fur_modes_draw_strands_or_not() {
    let dir = tempfile::tempdir().unwrap();
    let preset = small_fur_preset(dir.path());
    let run = |extra: &[&str], name: &str| {
        let args: Vec<&str> = ["--no-shadows"].iter().chain(extra).copied().collect();
        furry_sphere(&preset, "96x96", &args, &dir.path().join(name))
    };
    let (strands, text) = run(
        &["--fur-mode", "strands", "--strands", "3000"],
        "strands.png",
    );
    // Of the 3000 grown, those the level of detail draws (hairs under a pixel wide are thinned:
    // fewer, each the more opaque).
    let drawn: u32 = (text.split(", "))
        .find_map(|part| part.strip_suffix(" strands")?.parse().ok())
        .unwrap_or_else(|| panic!("no strand count in {text}"));
    assert!((1..=3000).contains(&drawn), "{text}");
    let (shells, text) = run(&["--fur-mode", "shells", "--strands", "3000"], "shells.png");
    assert!(text.contains(" 0 strands"), "{text}");
    // Single hairs stand out past the shells' silhouette: pixels of the strands' picture lie
    // farther from the centre than any the shells cover (the shells' fins make a ring about as
    // many pixels wide as the strands' hairs cover, so the count alone does not tell them apart).
    let edge = distances(&shells).into_iter().fold(0.0, f64::max);
    let past = distances(&strands)
        .into_iter()
        .filter(|&d| d > edge)
        .count();
    assert!(
        past >= 20,
        "{past} pixels of the strands past the shells' edge {edge:.1} px from the centre"
    );
    // Far away (a small image), the hybrid draws none: the fur is a few pixels long.
    let (_, text) = furry_sphere(
        &preset,
        "32x32",
        &["--strands", "3000"],
        &dir.path().join("far.png"),
    );
    assert!(text.contains(" 0 strands"), "{text}");
}

/// `--export-scene` writes the frame as glTF: it reads back with the camera, the light, the
/// mesh and as many line vertices as the strands drawn have segments (two a segment), and the
/// Khronos validator finds no error and no warning in it (with CI=true the validator must be
/// there: scripts/setup installs it).
fn an_exported_scene_validates_and_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join("frame.glb");
    let o = pelage()
        .args([
            "render",
            "--mesh",
            "sphere",
            "--fur",
            "sphere",
            "--fur-mode",
            "strands",
        ])
        .args([
            "--strands",
            "3000",
            "--size",
            "96x96",
            "--no-ground",
            "--out",
        ])
        .arg(dir.path().join("frame.png"))
        .arg("--export-scene")
        .arg(&glb)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let drawn: usize = (stdout.lines())
        .find_map(|l| {
            l.split(" strands as lines")
                .next()?
                .rsplit(", ")
                .next()?
                .parse()
                .ok()
        })
        .unwrap_or_else(|| panic!("no strand count in {stdout}"));
    assert!(drawn > 100, "{stdout}");
    let info = pelage().arg("info").arg(&glb).output().unwrap();
    let info = String::from_utf8_lossy(&info.stdout).into_owned();
    assert!(
        info.contains("cameras    1") && info.contains("lights     1"),
        "{info}"
    );
    let segments = pelage_core::fur_look::FurLook::default().strand_segments as usize;
    assert!(
        info.contains(&format!("{} vertices", drawn * segments * 2)),
        "{drawn} strands of {segments} segments: {info}"
    );
    pelage_test::assert_valid_gltf(&glb);
}

/// A wind component past its range is refused before any rendering, naming the range.
fn an_out_of_range_wind_names_the_field_and_range() {
    let o = pelage()
        .args([
            "render",
            "--mesh",
            "sphere",
            "--wind",
            "80,0,0",
            "--out",
            "unused.png",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("--wind") && stderr.contains("wind") && stderr.contains("-50..=50"),
        "{stderr}"
    );
}

/// A lighting field of the look out of its range is refused, naming the field and the range.
fn an_out_of_range_lighting_field_names_it_and_its_range() {
    let dir = tempfile::tempdir().unwrap();
    let preset = dir.path().join("fur.toml");
    std::fs::write(
        &preset,
        "bake = \"guard\"\n[look]\nhighlight_width = 90.0\n",
    )
    .unwrap();
    let o = pelage()
        .args(["render", "--mesh", "sphere", "--size", "32x32", "--fur"])
        .arg(&preset)
        .arg("--out")
        .arg(dir.path().join("x.png"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("highlight_width") && stderr.contains("1..=45"),
        "{stderr}"
    );
}

fn no_adapter_exits_with_a_clear_message() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    // No build of wgpu here has Metal on Linux, so this backend is always absent.
    let o = pelage()
        .env("WGPU_BACKEND", "metal")
        .args(["render", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    // Exit code 3 with the message (2, clap's usage-error code, is still accepted while the
    // command line moves off it: see `is_no_adapter`).
    assert!(
        pelage_test::harness::is_no_adapter(o.status.code(), &stderr),
        "{:?}: {stderr}",
        o.status.code()
    );
    assert!(stderr.contains("mesa-vulkan-drivers"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.exists());
}

fn a_bad_size_is_rejected_with_the_reason() {
    for (size, why) in [
        ("0x10", "out of range"),
        ("12", "WIDTHxHEIGHT"),
        ("100000x10", "out of range"),
    ] {
        let o = pelage().args(["render", "--size", size]).output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{size}: {stderr}");
        assert!(stderr.contains(why), "{size}: {stderr}");
    }
}

/// 16384x16384 is within every side limit but its 4x MSAA attachments would take 9 GiB: refused
/// up front with the figures, one clear error, no flood of wgpu out-of-memory messages.
fn an_absurd_size_is_refused_before_allocating() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("huge.png");
    let o = pelage()
        .args([
            "render",
            "--mesh",
            "sphere",
            "--size",
            "16384x16384",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("16384x16384") && stderr.contains("MiB limit"),
        "{stderr}"
    );
    assert!(
        !stderr.contains("Out of Memory") && !stderr.contains("wgpu"),
        "{stderr}"
    );
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    assert!(!out.exists());
}

fn an_unwritable_output_fails_naming_the_file() {
    let o = pelage()
        .args([
            "render",
            "--size",
            "8x8",
            "--out",
            "/nonexistent-dir/img.png",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("img.png"), "{stderr}");
}

fn help_and_version() {
    let o = pelage().arg("--help").output().unwrap();
    assert!(o.status.success());
    let s = String::from_utf8_lossy(&o.stdout);
    for sub in ["render", "bake", "info", "pose", "adapters"] {
        assert!(s.contains(sub), "--help lacks {sub}: {s}");
    }
    let o = pelage().arg("--version").output().unwrap();
    assert!(String::from_utf8_lossy(&o.stdout).contains(env!("CARGO_PKG_VERSION")));
    let o = pelage().args(["render", "--help"]).output().unwrap();
    assert!(String::from_utf8_lossy(&o.stdout).contains("--size"));
}

/// `--export-reference`: every hair asked for is placed (the strands' expansion, which places
/// only those toward the silhouette, is run from three far cameras), rooted on the unit sphere
/// and reaching out from it, coloured (not black), with the skin, the ground and its map, the
/// camera at the picture's size and the sun at pi times pelage's light.
fn an_exported_reference_holds_every_hair_the_skin_the_ground_and_the_light() {
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("ref");
    let o = pelage()
        .args([
            "render", "--mesh", "sphere", "--fur", "sphere", "--size", "48x40",
        ])
        .args([
            "--light-color",
            "2,2,1",
            "--reference-hairs",
            "500",
            "--out",
        ])
        .arg(dir.path().join("frame.png"))
        .arg("--export-reference")
        .arg(&reference)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("500 hairs of"), "{stdout}");
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(reference.join("reference.json")).unwrap()).unwrap();
    let hair = &json["hair"];
    assert_eq!(hair["curves"], 500, "{hair}");
    // The bake's density over the sphere's texture area is more than the 500 asked for.
    assert!(hair["groom_hairs"].as_u64().unwrap() > 500, "{hair}");
    let per = hair["points_per_curve"].as_u64().unwrap() as usize;
    assert!(per >= 2);
    let floats = |name: &str| -> Vec<f32> {
        let bytes = std::fs::read(reference.join(name)).unwrap();
        bytes
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
            .collect()
    };
    let positions = floats(hair["positions"]["file"].as_str().unwrap());
    assert_eq!(positions.len(), 500 * per * 3);
    let radius = |i: usize| {
        let p = &positions[i * 3..i * 3 + 3];
        (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()
    };
    for c in 0..500 {
        let (root, tip) = (radius(c * per), radius(c * per + per - 1));
        assert!(
            (root - 1.0).abs() < 0.02,
            "curve {c}: root {root} off the unit sphere"
        );
        assert!(
            tip > root + 0.01,
            "curve {c}: tip {tip} not out from its root {root}"
        );
    }
    let colours = floats(hair["colors"]["file"].as_str().unwrap());
    let mean = colours.iter().sum::<f32>() / colours.len() as f32;
    assert!(
        mean > 0.1 && colours.iter().all(|c| c.is_finite() && *c >= 0.0),
        "mean {mean}"
    );
    let radii = floats(hair["radii"]["file"].as_str().unwrap());
    // Thinned to 500, each hair stands for several and is drawn the wider; tapering to the tip.
    assert!(radii.iter().all(|r| r.is_finite() && *r >= 0.0), "radii");
    for c in 0..500 {
        let (root, tip) = (radii[c * per], radii[c * per + per - 1]);
        assert!(
            root > 0.0 && tip <= root,
            "curve {c}: radius {root} to {tip}"
        );
    }
    assert_eq!(json["meshes"].as_array().unwrap().len(), 1);
    let ground = &json["ground"];
    assert!(
        reference
            .join(ground["base_color_map"].as_str().unwrap())
            .exists(),
        "{ground}"
    );
    assert_eq!(
        (
            json["camera"]["width"].as_u64(),
            json["camera"]["height"].as_u64()
        ),
        (Some(48), Some(40))
    );
    let sun = json["light"]["sun_strength"].as_f64().unwrap();
    assert!((sun - 2.0 * std::f64::consts::PI).abs() < 1e-4, "{sun}");
}

fn a_reference_export_is_refused_without_fur_or_for_frames() {
    let dir = tempfile::tempdir().unwrap();
    let run = |extra: &[&str]| {
        pelage()
            .args(["render", "--mesh", "sphere", "--size", "32x32", "--out"])
            .arg(dir.path().join("x.png"))
            .arg("--export-reference")
            .arg(dir.path().join("ref"))
            .args(extra)
            .output()
            .unwrap()
    };
    let o = run(&[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("needs fur"), "{err}");
    let o = run(&["--fur", "sphere", "--frames", "0..2"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("writes one frame"), "{err}");
    let o = run(&["--fur", "sphere", "--reference-hairs", "0"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("at least one hair"), "{err}");
}
