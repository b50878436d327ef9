//! `pelage demo`: frames and the animated GIF are written; bad options fail clearly.
//! Run by `pelage_test::harness` (`harness = false`): without an adapter the rendering case is
//! reported as ignored (with `CI=true`, as failed).

use std::process::Command;

fn main() -> std::process::ExitCode {
    pelage_test::harness::run(
        || pelage_test::harness::cli_probe(env!("CARGO_BIN_EXE_pelage")),
        &[
            pelage_test::tests!(Adapter: demo_writes_frames_and_a_gif, demo_draws_a_herd, demo_draws_a_fox_from_its_parameters),
            pelage_test::tests!(Nothing: demo_rejects_bad_options),
        ],
    )
}

/// The binary, run from the system's temporary folder: outside the repository, so nothing it
/// needs may be read relative to the working directory (its presets are built in).
fn pelage() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_pelage"));
    c.current_dir(std::env::temp_dir());
    c
}

fn demo_writes_frames_and_a_gif() {
    let dir = tempfile::tempdir().unwrap();
    let o = pelage()
        .args([
            "demo", "--frames", "3", "--size", "96x54", "--detail", "0.5", "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    for f in 0..3 {
        let img = image::open(dir.path().join(format!("frame_{f:05}.png")))
            .unwrap()
            .to_rgba8();
        assert_eq!(img.dimensions(), (96, 54));
    }
    let gif = std::fs::read(dir.path().join("demo.gif")).unwrap();
    let decoder = image::codecs::gif::GifDecoder::new(std::io::Cursor::new(gif)).unwrap();
    let frames = image::AnimationDecoder::into_frames(decoder)
        .collect_frames()
        .unwrap();
    assert_eq!(frames.len(), 3);
    // The creature moves: consecutive frames differ.
    assert_ne!(frames[0].buffer().as_raw(), frames[2].buffer().as_raw());
}

fn demo_draws_a_herd() {
    let dir = tempfile::tempdir().unwrap();
    let run = |herd: &str| {
        let o = pelage()
            .args([
                "demo",
                "--frames",
                "1",
                "--size",
                "96x54",
                "--detail",
                "0.25",
                "--no-gif",
                "--fur-mode",
                "shells",
                "--herd",
                herd,
                "--out",
            ])
            .arg(dir.path())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let img = image::open(dir.path().join("frame_00000.png"))
            .unwrap()
            .to_rgba8();
        (
            String::from_utf8_lossy(&o.stdout).into_owned(),
            img.into_raw(),
        )
    };
    let (alone, one) = run("1");
    let (herd, many) = run("6");
    assert!(herd.contains("a herd of 6"), "{herd}");
    assert!(!alone.contains("herd"), "{alone}");
    // The others stand in lanes beside and ahead: the frame differs from the creature alone.
    let differ = one
        .chunks_exact(4)
        .zip(many.chunks_exact(4))
        .filter(|(a, b)| a != b)
        .count();
    assert!(differ > one.len() / 4 / 50, "{differ} pixels differ");
}

/// `--creature presets/creatures/fox.toml` draws the fox: the same frame has more than twice the
/// wolf's red pixels; `--gif-every 2` keeps every second frame in the GIF.
fn demo_draws_a_fox_from_its_parameters() {
    let fox = pelage_test::workspace_root().join("presets/creatures/fox.toml");
    let run = |extra: &[&std::ffi::OsStr]| {
        let dir = tempfile::tempdir().unwrap();
        let o = pelage()
            .args([
                "demo",
                "--frames",
                "3",
                "--size",
                "96x54",
                "--detail",
                "0.5",
                "--gif-every",
                "2",
                "--out",
            ])
            .arg(dir.path())
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let gif = std::fs::read(dir.path().join("demo.gif")).unwrap();
        let decoder = image::codecs::gif::GifDecoder::new(std::io::Cursor::new(gif)).unwrap();
        let frames = image::AnimationDecoder::into_frames(decoder)
            .collect_frames()
            .unwrap();
        assert_eq!(frames.len(), 2, "frames 0 and 2");
        let img = image::open(dir.path().join("frame_00000.png"))
            .unwrap()
            .to_rgb8();
        // Red pixels: a fox's coat under the lamps (the wolf's tawny legs have a few).
        img.pixels()
            .filter(|p| p[0] as f32 > 1.6 * p[2] as f32 && p[0] > 40)
            .count()
    };
    let wolf = run(&[]);
    let fox = run(&["--creature".as_ref(), fox.as_os_str()]);
    assert!(
        fox > 2 * wolf,
        "the fox is not redder: {fox} red pixels against the wolf's {wolf}"
    );
}

fn demo_rejects_bad_options() {
    let o = pelage().args(["demo", "--frames", "0"]).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--frames 0"));
    let o = pelage().args(["demo", "--herd", "0"]).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--herd 0 is out of range 1..=200"));
    let o = pelage()
        .args(["demo", "--creature", "no/such/creature.toml"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no/such/creature.toml"));
    let o = pelage()
        .args(["demo", "--gif-every", "0"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--gif-every 0 is out of range 1..=30"));
    let o = pelage()
        .args(["demo", "--lod", "sometimes"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "a usage error");
    let dir = tempfile::tempdir().unwrap();
    let o = pelage()
        .args(["demo", "--clip", "gallop", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("gallop") && stderr.contains("walk"),
        "{stderr}"
    );
}
