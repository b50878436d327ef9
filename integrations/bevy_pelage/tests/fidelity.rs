//! The furry Fox drawn by Bevy with the plugin against `pelage render` of the same pose, camera
//! and light, scored by FLIP over the character's footprint.
//!
//! The two frames cannot be equal: the skin under the coat is Bevy's PBR material on the Fox's
//! flat normals in one and pelage's Blinn-Phong on welded normals in the other (the bare Foxes
//! differ by a FLIP of 0.22 over the footprint), and the coat at this size (two shells, the
//! level of detail's choice in both) lets the skin through. So the bar is relative as well as
//! absolute: the furry frames must agree better than the bare ones do, and far better than
//! Bevy's bare Fox agrees with pelage's furry one (0.34), so that the plugin's fur, not only
//! the pose and the framing, is shown to be pelage's fur; and the FLIP must stay under 0.16
//! (measured 0.12 on lavapipe at 128x128; 0.19 before the plugin pushed its shells out along
//! welded normals as pelage does, when the Fox's flat normals cracked the coat open at every
//! edge).
//!
//! `pelage render` is the main workspace's binary: `PELAGE_BIN`, else `target/debug/pelage` of
//! the checkout (`cargo build --workspace` there first; `scripts/bevy` does).

#[allow(dead_code)]
#[path = "../examples/fox.rs"]
mod fox;

use std::path::{Path, PathBuf};
use std::process::Command;

const SIZE: u32 = 128;
/// The camera, in the Fox's centimetres: front right, a little above.
const EYE: [f32; 3] = [150.0, 75.0, 170.0];
const TARGET: [f32; 3] = [0.0, 35.0, 0.0];
const FOV: f32 = 40.0;
const LIGHT: [f32; 3] = [-0.5, 0.8, 0.6];
/// pelage's light colour and ambient (linear); Bevy's lux and brightness follow from them.
const LIGHT_COLOUR: f32 = 1.2;
const AMBIENT: f32 = 0.15;
/// The clip (the Fox's walk) and the time in it.
const CLIP: usize = 2;

fn triple(v: [f32; 3]) -> String {
    format!("{},{},{}", v[0], v[1], v[2])
}

fn pelage_bin() -> PathBuf {
    let bin = std::env::var_os("PELAGE_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/debug/pelage")
        });
    assert!(
        bin.is_file(),
        "{}: no pelage binary (build the main workspace, or set PELAGE_BIN)",
        bin.display()
    );
    bin
}

/// What a frame grows on the Fox.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Coat {
    /// No fur.
    Bare,
    /// The `fox` preset.
    Preset,
    /// The fur the .glb carries (`pelage groom`'s).
    Carried,
}

fn bevy_frame(dir: &Path, asset: &Path, coat: Coat) -> image::RgbaImage {
    let exposure = bevy::camera::Exposure::default().exposure();
    let lux = LIGHT_COLOUR / (exposure * bevy_pelage::LIGHT_SCALE);
    let brightness = AMBIENT / exposure;
    let mut args: Vec<String> = vec![
        "--out".into(),
        dir.display().to_string(),
        "--frames".into(),
        "1".into(),
        "--size".into(),
        format!("{SIZE}x{SIZE}"),
        "--plain".into(),
        "--eye".into(),
        triple(EYE),
        "--target".into(),
        triple(TARGET),
        "--fov".into(),
        FOV.to_string(),
        "--light".into(),
        triple(LIGHT),
        "--light-lux".into(),
        lux.to_string(),
        "--ambient".into(),
        brightness.to_string(),
        "--clip".into(),
        CLIP.to_string(),
        "--asset".into(),
        asset.display().to_string(),
    ];
    match coat {
        Coat::Bare => args.push("--no-fur".into()),
        Coat::Preset => args.extend(["--fur".into(), "fox".into()]),
        Coat::Carried => args.extend(["--fur".into(), "carried".into()]),
    }
    let options = fox::options(&args).expect("the Fox");
    let exit = fox::run(options);
    assert!(exit.is_success(), "{exit:?} ({})", asset.display());
    image::open(dir.join("frame-000.png")).unwrap().to_rgba8()
}

fn pelage_frame(dir: &Path, asset: &Path, coat: Coat) -> image::RgbaImage {
    let out = dir.join(format!("pelage-{coat:?}.png"));
    let mut cmd = Command::new(pelage_bin());
    cmd.arg("render")
        .arg(asset)
        .args(["--size", &format!("{SIZE}x{SIZE}")])
        .args(["--eye", &triple(EYE), "--target", &triple(TARGET)])
        .args(["--fov", &FOV.to_string(), "--light", &triple(LIGHT)])
        .args(["--light-color", &triple([LIGHT_COLOUR; 3])])
        .args(["--ambient", &triple([AMBIENT; 3])])
        .args(["--clip", &CLIP.to_string(), "--time", "0"])
        .args(["--no-ground", "--no-shadows", "--no-dynamics"])
        .arg("-o")
        .arg(&out);
    match coat {
        Coat::Bare => cmd.arg("--no-fur"),
        Coat::Preset => cmd.args(["--fur", "fox", "--fur-mode", "shells"]),
        // Without --fur, pelage grows the fur the file carries.
        Coat::Carried => cmd.args(["--fur-mode", "shells"]),
    };
    let run = cmd.output().expect("pelage runs");
    assert!(
        run.status.success(),
        "pelage render: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    image::open(&out).unwrap().to_rgba8()
}

/// Mean FLIP of `test` against `reference` over the pixels `mask` holds.
fn flip_over(reference: &image::RgbaImage, test: &image::RgbaImage, mask: &[bool]) -> f32 {
    let rgb =
        |i: &image::RgbaImage| -> Vec<u8> { i.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect() };
    let r = nv_flip::FlipImageRgb8::with_data(SIZE, SIZE, &rgb(reference));
    let t = nv_flip::FlipImageRgb8::with_data(SIZE, SIZE, &rgb(test));
    let err = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec();
    let (sum, n) = (err.iter().zip(mask))
        .filter(|(_, m)| **m)
        .fold((0.0, 0), |(s, n), (e, _)| (s + e, n + 1));
    sum / n.max(1) as f32
}

/// FLIP over the footprint of (furry Bevy vs furry pelage, bare vs bare, bare Bevy vs furry
/// pelage), and Bevy's furry frame.
fn scores(name: &str, asset: &Path, coat: Coat) -> ([f32; 3], image::RgbaImage) {
    let dir = tempfile::tempdir().unwrap();
    let bevy_fur = bevy_frame(&dir.path().join("bevy-fur"), asset, coat);
    let bevy_bare = bevy_frame(&dir.path().join("bevy-bare"), asset, Coat::Bare);
    let pelage_fur = pelage_frame(dir.path(), asset, coat);
    let pelage_bare = pelage_frame(dir.path(), asset, Coat::Bare);
    // The backgrounds are the same colour.
    let (a, b) = (bevy_bare.get_pixel(1, 1), pelage_bare.get_pixel(1, 1));
    assert!(
        (0..3).all(|c| a[c].abs_diff(b[c]) <= 2),
        "backgrounds {a:?} {b:?}"
    );
    // The footprint: where any of the four frames is not background.
    let background = *pelage_bare.get_pixel(1, 1);
    let frames = [&bevy_fur, &bevy_bare, &pelage_fur, &pelage_bare];
    let mask: Vec<bool> = (0..SIZE * SIZE)
        .map(|i| {
            let (x, y) = (i % SIZE, i / SIZE);
            frames
                .iter()
                .any(|f| (0..3).any(|c| f.get_pixel(x, y)[c].abs_diff(background[c]) > 6))
        })
        .collect();
    let covered = mask.iter().filter(|m| **m).count();
    // The same pose and camera: the bare Foxes cover about the same pixels.
    let silhouette = |f: &image::RgbaImage| {
        f.pixels()
            .filter(|p| (0..3).any(|c| p[c].abs_diff(background[c]) > 6))
            .count() as f32
    };
    let (sb, sp) = (silhouette(&bevy_bare), silhouette(&pelage_bare));
    let fur_vs_fur = flip_over(&pelage_fur, &bevy_fur, &mask);
    let bare_vs_bare = flip_over(&pelage_bare, &bevy_bare, &mask);
    let bare_vs_fur = flip_over(&pelage_fur, &bevy_bare, &mask);
    println!(
        "{name}: footprint {covered} px (bare silhouettes: Bevy {sb}, pelage {sp}); FLIP over \
         it: furry Bevy vs furry pelage {fur_vs_fur:.4}, bare vs bare {bare_vs_bare:.4}, bare \
         Bevy vs furry pelage {bare_vs_fur:.4}"
    );
    if std::env::var_os("BEVY_PELAGE_KEEP").is_some() {
        let keep = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/fidelity");
        std::fs::create_dir_all(&keep).unwrap();
        for (what, f) in [
            ("bevy-fur", &bevy_fur),
            ("bevy-bare", &bevy_bare),
            ("pelage-fur", &pelage_fur),
            ("pelage-bare", &pelage_bare),
        ] {
            f.save(keep.join(format!("{name}-{what}.png"))).unwrap();
        }
    }
    assert!(
        covered > (SIZE * SIZE / 30) as usize,
        "{name}: footprint {covered} px"
    );
    assert!(
        (sb - sp).abs() < 0.1 * sp,
        "{name}: silhouettes {sb} and {sp} px"
    );
    ([fur_vs_fur, bare_vs_bare, bare_vs_fur], bevy_fur)
}

/// The bar every comparison passes (see the module's notes).
fn assert_the_same_fur(name: &str, [fur_vs_fur, bare_vs_bare, bare_vs_fur]: [f32; 3]) {
    assert!(
        fur_vs_fur < 0.16,
        "{name}: furry Bevy vs furry pelage: FLIP {fur_vs_fur}"
    );
    assert!(
        fur_vs_fur < bare_vs_bare,
        "{name}: the furry frames ({fur_vs_fur}) agree no better than the bare ones ({bare_vs_bare})"
    );
    assert!(
        fur_vs_fur * 2.0 < bare_vs_fur,
        "{name}: the furry frames ({fur_vs_fur}) agree not much better than a bare one with a \
         furry one ({bare_vs_fur})"
    );
}

#[test]
fn the_fur_in_bevy_is_the_fur_pelage_render_draws() {
    let fox = fox::options(&[])
        .expect("the shared Fox (PELAGE_GLTF_ASSETS)")
        .asset;
    let (s, _) = scores("preset", &fox, Coat::Preset);
    assert_the_same_fur("preset", s);
}

/// The Fox groomed by `pelage groom` (a ruff, the back combed, bald flanks: the repository's
/// example strokes) carries its fur in the .glb; `Fur::carried_by` grows that fur in Bevy as
/// `pelage render` grows it, and the groom shows (the frame is not the preset's).
#[test]
fn the_fur_a_glb_carries_is_grown_in_bevy_as_pelage_grows_it() {
    let fox = fox::options(&[])
        .expect("the shared Fox (PELAGE_GLTF_ASSETS)")
        .asset;
    let dir = tempfile::tempdir().unwrap();
    let groomed = dir.path().join("fox-groomed.glb");
    let strokes =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/groom/fox-strokes.toml");
    let run = Command::new(pelage_bin())
        .arg("groom")
        .arg(&fox)
        .arg("--out")
        .arg(&groomed)
        .args(["--fur", "fox", "--length-max", "3", "--strokes"])
        .arg(&strokes)
        .output()
        .expect("pelage runs");
    assert!(
        run.status.success(),
        "pelage groom: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let (s, groomed_frame) = scores("carried", &groomed, Coat::Carried);
    assert_the_same_fur("carried", s);
    // The groom reached Bevy: its frame is not the preset's.
    let preset_frame = bevy_frame(&dir.path().join("bevy-preset"), &fox, Coat::Preset);
    let changed = (groomed_frame.pixels().zip(preset_frame.pixels()))
        .filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > 12))
        .count();
    println!("the groom changes {changed} pixels of Bevy's frame");
    assert!(changed > 150, "the groom changed only {changed} pixels");
}
