//! The web page's tests, run by `pelage_test::harness` (a test whose need the machine lacks is
//! reported as ignored, never passed; with `CI=true` it fails).
//!
//! - The page's scene and controls on a native device ([`Viewer`] offscreen), no browser.
//! - The built page (`out/web`, from `scripts/web`) in headless Chromium, driven by
//!   `browser/drive.mjs` through Playwright: it must start, draw the creature with its fur
//!   (the canvas matches the same view drawn natively, by FLIP), re-bake from the sliders,
//!   scrub, orbit, zoom and pinch, name a broken file dropped on it, open a .glb from a link,
//!   open a .glb from the file picker, paint a length stroke on it and download it groomed, compile every shader pelage has, and say in words when
//!   the browser has no WebGPU or no adapter for it.

use glam::Vec2;
use pelage_asset::fur_extension::read_carried_slice;
use pelage_core::groom::{Groom, MapKind};
use pelage_render::COLOR_FORMAT;
use pelage_test::harness;
use pelage_test::{flip_compare, gltf_assets, output_dir, tests, with_gpu, workspace_root};
use pelage_web::viewer::{BrushKind, Controls, Viewer};
use std::path::Path;
use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    harness::run(
        harness::gpu_probe,
        &[
            tests!(
                Adapter: viewer_draws_fur_and_its_controls_change_it,
                viewer_opens_gltf_bytes,
                viewer_brushes_paint_the_groom_at_the_pointer,
                viewer_downloads_the_groomed_glb
            ),
            tests!(Browser: page_in_chromium_draws_what_the_engine_draws),
        ],
    )
}

/// The subject's share of the picture: pixels that differ from `other` by more than a few
/// levels in any channel, as a fraction.
fn changed(a: &[u8], b: &[u8]) -> f64 {
    let n = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > 12))
        .count();
    n as f64 / (a.len() / 4) as f64
}

/// A paused viewer at the start of its clip: the view every comparison uses.
fn paused_viewer() -> Viewer {
    let ctx = with_gpu(|ctx| ctx.clone());
    let mut v = Viewer::new(ctx, COLOR_FORMAT).expect("the viewer starts");
    v.set_playing(false);
    v.seek(0.0);
    v
}

/// Two frames (the first makes the pipelines), the second read back.
fn picture(v: &mut Viewer, w: u32, h: u32) -> Vec<u8> {
    v.frame_rgba8(1.0 / 60.0, w, h).expect("a frame");
    v.frame_rgba8(1.0 / 60.0, w, h).expect("a frame")
}

fn viewer_draws_fur_and_its_controls_change_it() {
    let (w, h) = (160, 120);
    let mut v = paused_viewer();
    let start = v.controls();
    let fur = picture(&mut v, w, h);
    let r = v.report();
    assert!(r.shells >= 2 && r.fins > 0, "{r:?}");

    let bare = Controls {
        shells: false,
        fins: false,
        strands: false,
        ..start
    };
    assert!(
        !v.set_controls(bare).unwrap(),
        "switching fur off needs no bake"
    );
    let nofur = picture(&mut v, w, h);
    assert_eq!((v.report().shells, v.report().fins), (0, 0));
    let fur_share = changed(&fur, &nofur);
    assert!(
        fur_share > 0.02,
        "the fur changes {fur_share:.3} of the picture"
    );

    let longer = Controls {
        length: start.length * 2.0,
        ..start
    };
    assert!(
        !v.set_controls(longer).unwrap(),
        "length is a look, not a bake"
    );
    assert_eq!(v.report().bakes, 1);
    let long = picture(&mut v, w, h);
    assert!(
        changed(&fur, &long) > 0.01,
        "longer fur changes the picture"
    );

    let curly = Controls {
        density: start.density / 4,
        curl: 3.0,
        ..longer
    };
    assert!(v.set_controls(curly).unwrap(), "density and curl re-bake");
    assert_eq!(v.report().bakes, 2);
    let rebaked = picture(&mut v, w, h);
    assert!(
        changed(&long, &rebaked) > 0.005,
        "the re-bake changes the picture"
    );
    assert_eq!(v.controls(), curly);
}

fn viewer_opens_gltf_bytes() {
    let mut v = paused_viewer();
    let e = v
        .load_gltf("broken.glb", b"glTF\x02\0\0\0not a glb")
        .unwrap_err();
    assert!(e.contains("broken.glb"), "{e}");
    assert_eq!(
        v.report().subject,
        "built-in creature",
        "a bad file keeps the subject"
    );
    let fox = gltf_assets().join("Fox/Fox.glb");
    let bytes = std::fs::read(&fox).unwrap_or_else(|e| panic!("{}: {e}", fox.display()));
    v.load_gltf("Fox.glb", &bytes).expect("the Fox opens");
    let r = v.report();
    assert_eq!((r.subject.as_str(), r.triangles), ("Fox.glb", 576));
    assert!(r.duration > 0.0, "its clips play");
    let img = picture(&mut v, 96, 72);
    assert!(r.bakes == 2 && img.len() == 96 * 72 * 4);
    assert!(v.report().fins > 0, "the Fox has fur");
}

/// NDC points of a drag from left to right through the view's centre (where the framing puts
/// the subject).
fn across_the_middle() -> Vec<Vec2> {
    (0..=8)
        .map(|i| Vec2::new(-0.2 + 0.05 * i as f32, 0.0))
        .collect()
}

/// Texels of `kind` that differ from the groom's neutral texel (0 when it has no such map).
fn painted(groom: &Groom, kind: MapKind) -> usize {
    let neutral = groom.neutral_texel(kind);
    groom.map(kind).map_or(0, |m| {
        m.texels.chunks_exact(4).filter(|t| **t != neutral).count()
    })
}

fn viewer_brushes_paint_the_groom_at_the_pointer() {
    let (w, h) = (128, 96);
    let mut v = paused_viewer();
    let before = picture(&mut v, w, h);
    assert!(v.groom().is_empty(), "the creature starts ungroomed");

    // Off the subject (a corner of the sky), and with bad input, nothing is painted.
    let corner = [Vec2::new(0.98, 0.98), Vec2::new(0.97, 0.98)];
    assert!(
        !v.brush_stroke(BrushKind::Length, 2.0, 0.1, &corner)
            .unwrap()
    );
    assert!(
        v.brush_stroke(BrushKind::Length, f32::NAN, 0.1, &corner)
            .is_err()
    );
    assert!(!v.brush_move(Vec2::ZERO).unwrap(), "no stroke under way");
    assert!(v.groom().is_empty() && v.report().strokes == 0);

    // Long fur across the middle (a wide brush: the wolf's fur is short, so twice as long
    // shows on few pixels of a picture this small).
    let drag = across_the_middle();
    assert!(v.brush_stroke(BrushKind::Length, 2.0, 0.25, &drag).unwrap());
    let long = painted(v.groom(), MapKind::Length);
    assert!(long > 20, "the length brush painted {long} texels");
    assert_eq!(painted(v.groom(), MapKind::Direction), 0);
    assert_eq!(v.report().strokes, 1);
    let after = picture(&mut v, w, h);
    let share = changed(&before, &after);
    // 0.0069 when written (lavapipe).
    assert!(
        share > 0.003,
        "the longer fur changes {share:.4} of the picture"
    );

    // A comb along the same drag lays the fur: the direction map.
    let length = v.groom().map(MapKind::Length).cloned();
    assert!(v.brush_stroke(BrushKind::Comb, 0.0, 0.08, &drag).unwrap());
    let combed = painted(v.groom(), MapKind::Direction);
    assert!(combed > 20, "the comb painted {combed} texels");
    assert_eq!(
        v.groom().map(MapKind::Length).cloned(),
        length,
        "a comb leaves the length"
    );
    assert_eq!(v.report().strokes, 2);
    // The same drag again paints the same: deterministic.
    let groom = v.groom().clone();
    let mut again = paused_viewer();
    picture(&mut again, w, h);
    again
        .brush_stroke(BrushKind::Length, 2.0, 0.25, &drag)
        .unwrap();
    again
        .brush_stroke(BrushKind::Comb, 0.0, 0.08, &drag)
        .unwrap();
    assert!(
        *again.groom() == groom,
        "the same strokes paint the same groom"
    );
}

fn viewer_downloads_the_groomed_glb() {
    let mut v = paused_viewer();
    assert!(!v.report().downloadable);
    let e = v.groomed_glb().unwrap_err();
    assert!(e.contains("no .glb"), "{e}");

    let fox = gltf_assets().join("Fox/Fox.glb");
    let bytes = std::fs::read(&fox).unwrap_or_else(|e| panic!("{}: {e}", fox.display()));
    v.load_gltf("Fox.glb", &bytes).expect("the Fox opens");
    assert!(v.report().downloadable);
    picture(&mut v, 96, 72);
    assert!(
        v.brush_stroke(BrushKind::Length, 0.3, 0.1, &across_the_middle())
            .unwrap()
    );
    assert!(painted(v.groom(), MapKind::Length) > 0);

    let glb = v.groomed_glb().expect("the groomed .glb");
    let carried = read_carried_slice(&glb, Path::new("."), "groomed.glb")
        .expect("it reads back")
        .expect("it carries fur");
    assert!(carried.groom == *v.groom(), "it carries the painted groom");
    assert!(carried.preset.is_some(), "and the page's preset");
    // The file opens again, groom and all.
    v.load_gltf("groomed.glb", &glb)
        .expect("the groomed .glb opens");
    assert!(*v.groom() == carried.groom);
}

/// Reads a PNG the browser wrote as RGBA8.
fn png(path: &Path) -> (u32, u32, Vec<u8>) {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgba8();
    (img.width(), img.height(), img.into_raw())
}

/// FLIP of the browser's `name` against the native `reference`; the error map and the native
/// picture are left beside the browser's for a look.
fn against_native(dir: &Path, name: &str, reference: &[u8], w: u32, h: u32) -> f32 {
    let (bw, bh, browser) = png(&dir.join(name));
    assert_eq!((bw, bh), (w, h), "{name}: the canvas size");
    let (stats, map) = flip_compare(w, h, reference, &browser, 0.99);
    let native = dir.join(name.replace(".png", "-native.png"));
    let _ = pelage_asset::output::write_png_rgba8(&native, w, h, reference);
    let rgba: Vec<u8> = map
        .chunks_exact(3)
        .flat_map(|p| [p[0], p[1], p[2], 255])
        .collect();
    let diff = dir.join(name.replace(".png", "-flip.png"));
    let _ = pelage_asset::output::write_png_rgba8(&diff, w, h, &rgba);
    eprintln!(
        "{name}: FLIP against the native render: mean {:.4}, 99th percentile {:.3}",
        stats.mean, stats.percentile_value
    );
    stats.mean
}

fn page_in_chromium_draws_what_the_engine_draws() {
    let root = workspace_root();
    let dir = output_dir().join("web");
    let _ = std::fs::remove_dir_all(&dir);
    let fox = gltf_assets().join("Fox/Fox.glb");
    let o = Command::new("node")
        .arg(root.join("apps/pelage-web/browser/drive.mjs"))
        .args(["--dir".as_ref(), root.join("out/web").as_os_str()])
        .args(["--out".as_ref(), dir.as_os_str()])
        .args(["--glb".as_ref(), fox.as_os_str()])
        .args(["--chromium".as_ref(), pelage_test::chromium().as_os_str()])
        .output()
        .expect("node runs");
    let stdout = String::from_utf8_lossy(&o.stdout);
    eprintln!("{stdout}");
    assert!(
        o.status.success(),
        "driving the page failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(
        &std::fs::read(dir.join("report.json")).expect("drive.mjs writes report.json"),
    )
    .expect("report.json is JSON");
    let num = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    assert_eq!(report["state"], "running", "{report:#}");
    assert!(
        report["errors"].is_null(),
        "the page reported {}",
        report["errors"]
    );
    let console = report["console"].as_array().cloned().unwrap_or_default();
    let problems: Vec<_> = console
        .iter()
        .filter_map(|l| l.as_str())
        .filter(|l| l.contains("panicked") || l.contains("wgpu:") || l.starts_with("pageerror"))
        .collect();
    assert!(problems.is_empty(), "the page logged errors: {problems:#?}");
    eprintln!(
        "first furry frame drawn {:.0} ms after the page was opened; a re-bake {:.0} ms",
        num(&report["firstFrameMs"]),
        num(&report["bakeMs"])
    );
    assert!(num(&report["walking"]["time"]) > 0.0, "the clip plays");
    // The status line's frame time is a positive figure from the first frames on.
    let samples = report["statusSamples"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    assert!(samples.len() >= 4, "{report:#}");
    for s in &samples {
        let ms = num(&s["meanFrameMs"]);
        let text = s["text"].as_str().unwrap_or("");
        assert!(ms > 0.0 && ms.is_finite(), "mean frame time {ms}: {s}");
        let line = text.lines().find(|l| l.contains("ms a frame"));
        assert!(
            line.is_none_or(|l| !l.trim_start().starts_with('-')),
            "a negative frame time: {text:?}"
        );
    }
    let paused = &report["paused"];
    assert!(
        num(&paused["shells"]) >= 2.0 && num(&paused["fins"]) > 0.0,
        "{paused}"
    );
    assert_eq!(report["nofur"]["shells"], 0);
    assert_eq!(
        num(&report["rebaked"]["bakes"]),
        num(&paused["bakes"]) + 2.0
    );
    assert_eq!(report["glb"]["subject"], "Fox.glb");
    // A length stroke dragged on the Fox, and its groomed .glb downloaded.
    assert_eq!(report["downloadDisabledForCreature"], true, "{report:#}");
    let brushed = &report["brushed"];
    assert!(num(&brushed["report"]["strokes"]) >= 1.0, "{brushed:#}");
    assert_eq!(
        (&brushed["name"], &brushed["downloads"]),
        (&"Fox-groomed.glb".into(), &1.into())
    );
    let groomed = std::fs::read(dir.join("groomed.glb")).expect("the downloaded .glb");
    let carried = pelage_asset::fur_extension::read_carried_slice(&groomed, Path::new("."), "")
        .expect("the download reads back")
        .expect("it carries fur");
    assert!(
        carried.groom.map(MapKind::Length).is_some() && carried.preset.is_some(),
        "it carries the painted length map and the preset"
    );

    // The canvas, paused at 0 s, against the same view drawn natively.
    let (w, h) = (
        num(&report["canvas"][0]) as u32,
        num(&report["canvas"][1]) as u32,
    );
    let mut v = paused_viewer();
    let start = v.controls();
    let native = picture(&mut v, w, h);
    let flip = against_native(&dir, "fur.png", &native, w, h);
    assert!(
        flip < 0.03,
        "the page's fur differs from the engine's: FLIP {flip:.4}"
    );
    let (_, _, fur) = png(&dir.join("fur.png"));
    let (_, _, nofur) = png(&dir.join("nofur.png"));
    let (_, _, rebaked) = png(&dir.join("rebaked.png"));
    let fur_share = changed(&fur, &nofur);
    assert!(
        fur_share > 0.02,
        "the fur changes {fur_share:.3} of the canvas"
    );
    assert!(
        changed(&fur, &rebaked) > 0.005,
        "the re-bake changes the canvas"
    );

    // Scrubbing, orbiting and zooming each move the picture.
    let scrubbed = num(&report["scrubbed"]["time"]);
    assert!((scrubbed - 0.5).abs() < 0.01, "scrubbed to {scrubbed} s");
    let (_, _, scrub) = png(&dir.join("scrubbed.png"));
    let (_, _, orbit) = png(&dir.join("orbited.png"));
    let (_, _, zoom) = png(&dir.join("zoomed.png"));
    assert!(
        changed(&rebaked, &scrub) > 0.005,
        "the timeline moves the creature"
    );
    assert!(changed(&scrub, &orbit) > 0.05, "a drag turns the camera");
    assert!(changed(&orbit, &zoom) > 0.05, "the wheel zooms");
    let (_, _, pinch) = png(&dir.join("pinched.png"));
    assert!(changed(&zoom, &pinch) > 0.05, "a two-finger pinch zooms");

    // The re-bake through the sliders, natively.
    let curly = Controls {
        density: 4000,
        curl: 3.0,
        ..start
    };
    v.set_controls(curly).expect("the same controls natively");
    let native = picture(&mut v, w, h);
    let flip = against_native(&dir, "rebaked.png", &native, w, h);
    assert!(
        flip < 0.03,
        "the page's re-baked fur differs: FLIP {flip:.4}"
    );

    // Every shader compiles in the browser (its WGSL compiler is stricter than naga).
    let shaders = &report["shaders"];
    assert_eq!(
        num(&shaders["modules"]) as usize,
        pelage_render::shaders::all().len(),
        "{shaders}"
    );
    let failures = shaders["failures"].as_array().map_or(1, Vec::len);
    assert_eq!(failures, 0, "shaders the browser refuses: {shaders:#}");

    // A broken file dropped on the view is named, and the Fox stays.
    let broken = &report["brokenDrop"];
    let message = broken["message"].as_str().unwrap_or_default();
    assert!(message.contains("broken.glb"), "{broken}");
    assert_eq!(
        (&broken["subject"], &broken["state"]),
        (&"Fox.glb".into(), &"running".into())
    );

    // A model from a link, and a link to nothing.
    assert_eq!(
        report["linked"]["subject"], "Fox.glb",
        "{}",
        report["linked"]
    );
    let missing = report["linkedMissing"]["message"]
        .as_str()
        .unwrap_or_default();
    assert!(
        missing.contains("missing.glb") && missing.contains("404"),
        "{missing}"
    );

    // Without WebGPU, or without an adapter for it, the page says so.
    for case in ["nowebgpu", "noadapter"] {
        let r = &report[case];
        assert_eq!(
            (&r["state"], &r["visible"]),
            (&"unsupported".into(), &true.into()),
            "{case}: {r}"
        );
        let message = r["message"].as_str().unwrap_or_default();
        assert!(message.contains("WebGPU"), "{case}: {message}");
    }
    let message = report["noadapter"]["message"].as_str().unwrap_or_default();
    assert!(message.contains("no adapter"), "{message}");
}
