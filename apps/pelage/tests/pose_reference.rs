//! `pelage pose` against an independent implementation of the glTF 2.0 spec
//! (tests/gltf_reference/pose_reference.py, Python standard library, double precision):
//! every Khronos sample model, every clip, at 0, inside, at the end and past the end of the
//! clip, plus the rest pose, and a hand-made file that exercises STEP, CUBICSPLINE, non-unit
//! quaternions, the far hemisphere, unnormalised weights and a mesh node's ignored transform.
//! Positions must agree within 1e-4 of the posed model's bounding-box diagonal.

#[path = "../../../crates/pelage-asset/tests/common/mod.rs"]
mod common;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn main() -> std::process::ExitCode {
    // Run by `pelage_test::harness`: without the glTF sample models the cases that read them
    // are reported as ignored (with `CI=true`, as failed).
    pelage_test::harness::run(
        || pelage_test::harness::cli_probe(env!("CARGO_BIN_EXE_pelage")),
        &[pelage_test::tests!(Nothing:
            every_sample_model_every_clip_matches_the_reference,
            hand_made_strip_matches_the_reference,
        )],
    )
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn python() -> String {
    std::env::var("PYTHON").unwrap_or_else(|_| "python3".into())
}

fn run_json(mut cmd: Command) -> Value {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{cmd:?}: bad JSON: {e}"))
}

fn commands(asset: &Path, clip: Option<usize>, time: Option<f32>) -> (Command, Command) {
    let mut pelage = Command::new(env!("CARGO_BIN_EXE_pelage"));
    pelage.arg("pose").arg(asset);
    let mut reference = Command::new(python());
    reference
        .arg(workspace_root().join("tests/gltf_reference/pose_reference.py"))
        .arg(asset);
    for c in [&mut pelage, &mut reference] {
        if let Some(clip) = clip {
            c.arg("--clip").arg(clip.to_string());
        }
        if let Some(t) = time {
            c.arg("--time").arg(format!("{t}"));
        }
    }
    (pelage, reference)
}

fn positions(v: &Value) -> Vec<Vec<f64>> {
    v["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|n| n["primitives"].as_array().unwrap().iter())
        .map(|p| {
            p["positions"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap_or(f64::NAN))
                .collect()
        })
        .collect()
}

fn diagonal(prims: &[Vec<f64>]) -> f64 {
    let (mut lo, mut hi) = ([f64::MAX; 3], [f64::MIN; 3]);
    for p in prims {
        for v in p.chunks(3) {
            for i in 0..3 {
                lo[i] = lo[i].min(v[i]);
                hi[i] = hi[i].max(v[i]);
            }
        }
    }
    (0..3).map(|i| (hi[i] - lo[i]).powi(2)).sum::<f64>().sqrt()
}

/// Compares one case; returns the worst error relative to the diagonal.
fn compare(label: &str, asset: &Path, clip: Option<usize>, time: Option<f32>) -> f64 {
    let (pelage, reference) = commands(asset, clip, time);
    let (ours, theirs) = std::thread::scope(|s| {
        let a = s.spawn(|| run_json(pelage));
        let b = run_json(reference);
        (a.join().unwrap(), b)
    });
    for key in ["model", "clip", "clip_name"] {
        assert_eq!(ours[key], theirs[key], "{label}: {key}");
    }
    match (ours["time"].as_f64(), theirs["time"].as_f64()) {
        (Some(a), Some(b)) => assert!((a - b).abs() < 1e-6, "{label}: time {a} vs {b}"),
        (a, b) => assert_eq!(a, b, "{label}: time"),
    }
    let shape = |v: &Value| -> Vec<(Value, Value, Value, usize)> {
        v["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| {
                (
                    n["node"].clone(),
                    n["mesh"].clone(),
                    n["skin"].clone(),
                    n["primitives"].as_array().unwrap().len(),
                )
            })
            .collect()
    };
    assert_eq!(shape(&ours), shape(&theirs), "{label}: node list");
    let (a, b) = (positions(&ours), positions(&theirs));
    let diag = diagonal(&b).max(1e-12);
    let mut worst = 0.0f64;
    for (k, (pa, pb)) in a.iter().zip(&b).enumerate() {
        assert_eq!(pa.len(), pb.len(), "{label}: primitive {k} vertex count");
        for (i, (x, y)) in pa.iter().zip(pb).enumerate() {
            let err = (x - y).abs() / diag;
            assert!(
                err <= 1e-4,
                "{label}: primitive {k} coordinate {i}: pelage {x} vs reference {y} (diagonal {diag})"
            );
            worst = worst.max(err);
        }
    }
    worst
}

fn clip_durations(asset: &Path) -> Vec<f32> {
    let mut info = Command::new(env!("CARGO_BIN_EXE_pelage"));
    info.arg("info").arg("--json").arg(asset);
    let v = run_json(info);
    v["clips"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["duration"].as_f64().unwrap() as f32)
        .collect()
}

fn check_asset(asset: &Path) {
    let name = asset.file_name().unwrap().to_string_lossy().into_owned();
    let mut worst = compare(&format!("{name} rest"), asset, None, None);
    for (clip, d) in clip_durations(asset).into_iter().enumerate() {
        for t in [0.0, 0.37 * d, d, d + 0.5] {
            worst = worst.max(compare(
                &format!("{name} clip {clip} t={t}"),
                asset,
                Some(clip),
                Some(t),
            ));
        }
    }
    eprintln!("{name}: worst error {worst:.3e} of the bounding-box diagonal");
}

fn sample_models() -> Vec<PathBuf> {
    let dir = pelage_test::gltf_assets();
    let mut out = Vec::new();
    for e in std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e} (set PELAGE_GLTF_ASSETS)", dir.display()))
    {
        let sub = e.unwrap().path();
        if !sub.is_dir() {
            continue;
        }
        for f in std::fs::read_dir(&sub).unwrap() {
            let f = f.unwrap().path();
            if matches!(f.extension().and_then(|x| x.to_str()), Some("gltf" | "glb")) {
                out.push(f);
            }
        }
    }
    out.sort();
    out
}

fn every_sample_model_every_clip_matches_the_reference() {
    let models = sample_models();
    assert!(
        models.len() >= 7,
        "expected the 7 Khronos sample models, found {models:?}"
    );
    // Two models at a time: each case already runs pelage and Python side by side.
    let models = std::sync::Mutex::new(models);
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let next = models.lock().unwrap().pop();
                    let Some(m) = next else { break };
                    check_asset(&m);
                }
            });
        }
    });
}

fn hand_made_strip_matches_the_reference() {
    let dir = tempfile::tempdir().unwrap();
    let (doc, bin) = common::skinned_strip();
    let asset = common::write_embedded(dir.path(), "strip.gltf", doc, &bin);
    compare("strip rest", &asset, None, None);
    for clip in 0..3 {
        for t in [
            -1.0, 0.0, 0.1, 0.25, 0.3, 0.5, 0.6, 0.75, 1.0, 1.2, 1.5, 9.0,
        ] {
            compare(
                &format!("strip clip {clip} t={t}"),
                &asset,
                Some(clip),
                Some(t),
            );
        }
    }
}
