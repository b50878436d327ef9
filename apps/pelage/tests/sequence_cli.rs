//! CLI tier for long sequences: `pelage render --frames A..B` resumes where a run stopped
//! (frames already written with the same settings are kept, not drawn), and `--shard I/N`
//! splits a range so that N runs write together the bytes one run writes, with dynamics too.
//! Run by `pelage_test::harness` (`harness = false`): without an adapter the rendering cases
//! are reported as ignored (with `CI=true`, as failed).

use std::path::Path;
use std::process::{Command, Stdio};

fn main() -> std::process::ExitCode {
    pelage_test::harness::run(
        || pelage_test::harness::cli_probe(env!("CARGO_BIN_EXE_pelage")),
        &[
            pelage_test::tests!(Adapter:
                shards_together_write_the_bytes_one_run_writes,
                a_killed_sequence_resumes_with_the_missing_frames,
                frames_of_other_settings_or_damaged_are_drawn_again,
            ),
            pelage_test::tests!(Nothing:
                bad_shards_are_refused_with_the_reason,
            ),
        ],
    )
}

fn pelage() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pelage"))
}

/// The built-in wolf (exported small), walking with fur dynamics: the fur swings from frame to
/// frame with the body, so a shard that did not simulate the frames it does not draw would
/// draw other bytes (a still body would not show it: the simulation steps at a fixed rate).
fn walking_wolf(dir: &Path) -> Vec<String> {
    let glb = dir.join("wolf.glb");
    run_ok(
        pelage()
            .args(["export-creature", "--detail", "0.3", "--fur", "none"])
            .arg(&glb),
    );
    [
        "render",
        glb.to_str().unwrap(),
        "--fur",
        "wolf",
        "--clip",
        "0",
        "--dynamics",
        "--fur-mode",
        "shells",
        "--shells",
        "6",
        "--size",
        "64x64",
        "--no-shadows",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

fn run_ok(cmd: &mut Command) -> String {
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn frame(dir: &Path, f: u32) -> Vec<u8> {
    std::fs::read(dir.join(format!("frame_{f:05}.png")))
        .unwrap_or_else(|e| panic!("frame {f} in {}: {e}", dir.display()))
}

fn frames_in(dir: &Path) -> usize {
    std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(Result::ok)
                .filter(|e| {
                    let n = e.file_name().to_string_lossy().into_owned();
                    n.starts_with("frame_") && n.ends_with(".png")
                })
                .count()
        })
        .unwrap_or(0)
}

/// One run of frames 0..6 of a walk with fur dynamics, and the same range as two shards run at
/// once: the same bytes, frame by frame (the dynamics simulated alike in both shards).
fn shards_together_write_the_bytes_one_run_writes() {
    let dir = tempfile::tempdir().unwrap();
    let (one, split) = (dir.path().join("one"), dir.path().join("split"));
    let wolf = walking_wolf(dir.path());
    let out = run_ok(
        pelage()
            .args(&wolf)
            .args(["--frames", "0..6", "--out"])
            .arg(&one),
    );
    assert!(out.contains("fur dynamics"), "{out}");
    let shards: Vec<_> = (0..2)
        .map(|i| {
            pelage()
                .args(&wolf)
                .args(["--frames", "0..6", "--shard", &format!("{i}/2"), "--out"])
                .arg(&split)
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for (i, child) in shards.into_iter().enumerate() {
        let o = child.wait_with_output().unwrap();
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success(),
            "shard {i}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(stdout.contains("drew 3 frames"), "shard {i}: {stdout}");
    }
    assert_eq!(frames_in(&split), 6);
    for f in 0..6 {
        assert!(frame(&one, f) == frame(&split, f), "frame {f} differs");
    }
    // The frames are not all alike: the wolf walks.
    assert!(frame(&one, 1) != frame(&one, 5));
    // After the shards, the same command without --shard and with --gif draws nothing again
    // and assembles the animation.
    let out = run_ok(
        pelage()
            .args(&wolf)
            .args(["--frames", "0..6", "--gif", "--out"])
            .arg(&split),
    );
    assert!(
        out.contains("drew 0 frames") && out.contains("kept 6"),
        "{out}"
    );
    assert!(split.join("anim.gif").is_file());
}

/// A run killed part-way, started again, draws only the frames it had not written; what it
/// writes is what one whole run writes.
fn a_killed_sequence_resumes_with_the_missing_frames() {
    let dir = tempfile::tempdir().unwrap();
    let (killed, whole) = (dir.path().join("killed"), dir.path().join("whole"));
    let args = [
        "render",
        "--mesh",
        "torus",
        "--size",
        "32x32",
        "--no-shadows",
    ];
    let mut child = pelage()
        .args(args)
        .args(["--frames", "0..100000", "--out"])
        .arg(&killed)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while frames_in(&killed) < 3 {
        assert!(started.elapsed().as_secs() < 120, "no frames written");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let k = frames_in(&killed) as u32;
    assert!((3..100_000).contains(&k), "{k} frames when killed");
    let before: Vec<Vec<u8>> = (0..k).map(|f| frame(&killed, f)).collect();
    let range = format!("0..{}", k + 2);
    let out = run_ok(
        pelage()
            .args(args)
            .args(["--frames", &range, "--out"])
            .arg(&killed),
    );
    assert!(
        out.contains("drew 2 frames") && out.contains(&format!("kept {k} already written")),
        "{k} written before: {out}"
    );
    run_ok(
        pelage()
            .args(args)
            .args(["--frames", &range, "--out"])
            .arg(&whole),
    );
    for f in 0..k + 2 {
        assert!(frame(&killed, f) == frame(&whole, f), "frame {f} differs");
    }
    for (f, b) in before.iter().enumerate() {
        assert!(*b == frame(&killed, f as u32), "frame {f} was rewritten");
    }
}

/// A frame drawn with other settings, or damaged, is drawn again; `--rerender` draws all.
fn frames_of_other_settings_or_damaged_are_drawn_again() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("seq");
    let base = [
        "render", "--mesh", "cube", "--size", "32x32", "--frames", "0..3",
    ];
    let first = run_ok(pelage().args(base).arg("--out").arg(&out_dir));
    assert!(first.contains("drew 3 frames"), "{first}");
    // Another light: every frame again.
    let other = run_ok(
        pelage()
            .args(base)
            .args(["--light", "1,1,0", "--out"])
            .arg(&out_dir),
    );
    assert!(other.contains("drew 3 frames"), "{other}");
    // A damaged frame (cut short): that one again, with a warning naming it.
    let path = out_dir.join("frame_00001.png");
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    let o = pelage()
        .args(base)
        .args(["--light", "1,1,0", "--out"])
        .arg(&out_dir)
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
    );
    assert!(o.status.success(), "{stderr}");
    assert!(
        stdout.contains("drew 1 frames") && stdout.contains("kept 2"),
        "{stdout}"
    );
    assert!(stderr.contains("frame_00001.png"), "{stderr}");
    assert!(std::fs::read(&path).unwrap() == frame(&out_dir, 1));
    let all = run_ok(
        pelage()
            .args(base)
            .args(["--light", "1,1,0", "--rerender", "--out"])
            .arg(&out_dir),
    );
    assert!(all.contains("drew 3 frames"), "{all}");
}

fn bad_shards_are_refused_with_the_reason() {
    for (args, says) in [
        (
            vec!["--frames", "0..4", "--shard", "2/2"],
            "numbered from 0",
        ),
        (vec!["--frames", "0..4", "--shard", "0/0"], "1..=10000"),
        (
            vec!["--frames", "0..4", "--shard", "one/2"],
            "not a whole number",
        ),
        (vec!["--frames", "0..4", "--shard", "3"], "not I/N"),
        (vec!["--shard", "0/2"], "--frames"),
        (
            vec!["--frames", "0..4", "--shard", "0/2", "--gif"],
            "without --shard",
        ),
        (vec!["--rerender"], "--frames"),
    ] {
        let o = pelage()
            .args(["render", "--mesh", "cube", "--out", "never.png"])
            .args(&args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} was accepted");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}
