//! The level of detail on models it was not tuned on: `pelage render --fur fox` with the default
//! level of detail stays within FLIP 0.02 (`pelage compare`, whole frame) of the same render with
//! `--lod off`, at 256x256, on built-in meshes, on a mesh under a scaled node, and on the Khronos
//! sample models; and a mesh under a node scaled by 1/100 draws the shells and fins its size on
//! screen asks for, as the same mesh at scale 1 does (the fur's length is in world units: the
//! object's scale was once applied to it a second time, so such a model drew 2 shells and no fins
//! and its coat came out blotchy and see-through).
//! Run by `pelage_test::harness` (`harness = false`): without an adapter the cases are reported
//! as ignored (with `CI=true`, as failed); without the sample models, the case that needs them
//! likewise.

use std::path::{Path, PathBuf};
use std::process::Command;

fn main() -> std::process::ExitCode {
    pelage_test::harness::run(
        || pelage_test::harness::cli_probe(env!("CARGO_BIN_EXE_pelage")),
        &[
            pelage_test::tests!(Adapter:
                a_scaled_node_draws_the_shells_its_size_on_screen_asks_for,
                the_level_of_detail_holds_on_built_in_and_scaled_meshes,
                the_level_of_detail_holds_on_the_sample_models,
            ),
            pelage_test::tests!(Nothing:
                compare_refuses_other_sizes_and_broken_files_by_name,
            ),
        ],
    )
}

const SIZE: &str = "256x256";

/// The most FLIP (whole frame) the default level of detail may differ from `--lod off` by.
const MAX_FLIP: f64 = 0.02;

fn pelage() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pelage"))
}

/// Renders `subject` (arguments naming a mesh or an asset) with the fox fur and `extra`; returns
/// what it printed about what it drew ("N shells, M fins, K strands").
fn render(subject: &[&str], extra: &[&str], out: &Path) -> String {
    let o = pelage()
        .arg("render")
        .args(subject)
        .args(["--fur", "fox", "--size", SIZE])
        .args(extra)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "render {subject:?} {extra:?}: {stderr}");
    let all = format!("{stdout}{stderr}");
    let start = all.find("triangles, ").map(|i| i + "triangles, ".len());
    let drawn = start.and_then(|s| all[s..].find(" strands").map(|e| all[s..s + e].to_string()));
    drawn.unwrap_or_else(|| panic!("no counts in {all}"))
}

/// `pelage compare REFERENCE TEST --json`'s whole-frame FLIP.
fn flip(reference: &Path, test: &Path) -> f64 {
    let o = pelage()
        .arg("compare")
        .args([reference, test])
        .arg("--json")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    v["flip"].as_f64().unwrap()
}

/// FLIP of the default level of detail against `--lod off` for `subject`, with both counts.
fn lod_flip(dir: &Path, name: &str, subject: &[&str]) -> (f64, String, String) {
    let (on, off) = (
        dir.join(format!("{name}-lod.png")),
        dir.join(format!("{name}-off.png")),
    );
    let drawn_on = render(subject, &[], &on);
    let drawn_off = render(subject, &["--lod", "off"], &off);
    (flip(&off, &on), drawn_on, drawn_off)
}

fn check_all(dir: &Path, subjects: &[(&str, Vec<String>)]) {
    let mut failed = Vec::new();
    for (name, args) in subjects {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (f, on, off) = lod_flip(dir, name, &args);
        eprintln!("{name}: FLIP {f:.4} (level of detail: {on}; off: {off})");
        if f > MAX_FLIP {
            failed.push(format!(
                "{name}: FLIP {f:.4} > {MAX_FLIP} ({on} against {off})"
            ));
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("; "));
}

/// A UV sphere of `radius` as a .gltf (with its .bin beside it) whose one node holds it scaled
/// by `scale`: the sphere is `radius * scale` across in the world.
fn sphere_gltf(dir: &Path, name: &str, radius: f32, scale: f32) -> PathBuf {
    let (rings, segments) = (24u32, 48u32);
    let (mut pos, mut nrm, mut uv, mut idx) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for r in 0..=rings {
        let v = r as f32 / rings as f32;
        let theta = v * std::f32::consts::PI;
        for s in 0..=segments {
            let u = s as f32 / segments as f32;
            let phi = u * std::f32::consts::TAU;
            let n = [
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            ];
            nrm.extend(n);
            pos.extend(n.map(|c| c * radius));
            uv.extend([u, v]);
        }
    }
    let row = segments + 1;
    for r in 0..rings {
        for s in 0..segments {
            let (a, b) = (r * row + s, (r + 1) * row + s);
            idx.extend([a, a + 1, b, a + 1, b + 1, b].map(|i| i as u16));
        }
    }
    let mut bin = Vec::new();
    for f in pos.iter().chain(&nrm).chain(&uv) {
        bin.extend(f.to_le_bytes());
    }
    for i in &idx {
        bin.extend(i.to_le_bytes());
    }
    let n = (pos.len() / 3) as u32;
    let (pos_bytes, uv_bytes) = (n * 12, n * 8);
    let idx_offset = 2 * pos_bytes + uv_bytes;
    let json = serde_json::json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "scale": [scale, scale, scale]}],
        "meshes": [{"primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
            "indices": 3,
            "material": 0
        }]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.85, 0.1, 1.0]}}],
        "buffers": [{"uri": format!("{name}.bin"), "byteLength": bin.len()}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": pos_bytes},
            {"buffer": 0, "byteOffset": pos_bytes, "byteLength": pos_bytes},
            {"buffer": 0, "byteOffset": 2 * pos_bytes, "byteLength": uv_bytes},
            {"buffer": 0, "byteOffset": idx_offset, "byteLength": idx.len() * 2}
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3",
             "min": [-radius, -radius, -radius], "max": [radius, radius, radius]},
            {"bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": n, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": idx.len(), "type": "SCALAR"}
        ]
    });
    std::fs::write(dir.join(format!("{name}.bin")), bin).unwrap();
    let path = dir.join(format!("{name}.gltf"));
    std::fs::write(&path, serde_json::to_vec_pretty(&json).unwrap()).unwrap();
    path
}

fn a_scaled_node_draws_the_shells_its_size_on_screen_asks_for() {
    let dir = tempfile::tempdir().unwrap();
    let unit = sphere_gltf(dir.path(), "unit", 1.0, 1.0);
    let scaled = sphere_gltf(dir.path(), "scaled", 100.0, 0.01);
    let a = render(&[unit.to_str().unwrap()], &[], &dir.path().join("unit.png"));
    let b = render(
        &[scaled.to_str().unwrap()],
        &[],
        &dir.path().join("scaled.png"),
    );
    assert_eq!(a, b, "the same sphere in the world, drawn differently");
    let shells: u32 = a.split(' ').next().unwrap().parse().unwrap();
    assert!(shells >= 4 && !a.contains(" 0 fins"), "{a}");
    // And the pictures agree (the bare meshes differ only by rounding).
    let f = flip(&dir.path().join("unit.png"), &dir.path().join("scaled.png"));
    if std::env::var_os("PELAGE_LOD_KEEP").is_some() {
        for n in [
            "unit.png",
            "scaled.png",
            "unit.gltf",
            "unit.bin",
            "scaled.gltf",
            "scaled.bin",
        ] {
            std::fs::copy(dir.path().join(n), std::env::temp_dir().join(n)).unwrap();
        }
    }
    assert!(f < 0.01, "FLIP {f}");
}

fn the_level_of_detail_holds_on_built_in_and_scaled_meshes() {
    let dir = tempfile::tempdir().unwrap();
    let scaled = sphere_gltf(dir.path(), "scaled", 100.0, 0.01);
    let s = |v: &[&str]| v.iter().map(|a| a.to_string()).collect::<Vec<_>>();
    check_all(
        dir.path(),
        &[
            ("sphere", s(&["--mesh", "sphere"])),
            ("torus", s(&["--mesh", "torus"])),
            ("scaled yellow sphere", s(&[scaled.to_str().unwrap()])),
        ],
    );
}

fn the_level_of_detail_holds_on_the_sample_models() {
    let assets = pelage_test::gltf_assets();
    let dir = tempfile::tempdir().unwrap();
    let model = |p: &str| vec![assets.join(p).to_string_lossy().into_owned()];
    check_all(
        dir.path(),
        &[
            ("Suzanne (unskinned)", model("Suzanne/Suzanne.gltf")),
            ("Fox", model("Fox/Fox.glb")),
            ("CesiumMan", model("CesiumMan/CesiumMan.glb")),
            ("RiggedFigure", model("RiggedFigure/RiggedFigure.glb")),
        ],
    );
}

fn compare_refuses_other_sizes_and_broken_files_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b, broken) = (
        dir.path().join("a.png"),
        dir.path().join("b.png"),
        dir.path().join("x.png"),
    );
    image::RgbaImage::new(8, 8).save(&a).unwrap();
    image::RgbaImage::new(8, 6).save(&b).unwrap();
    std::fs::write(&broken, b"\x89PNG\r\n\x1a\nnot a picture").unwrap();
    let run = |x: &Path, y: &Path| pelage().arg("compare").args([x, y]).output().unwrap();
    let o = run(&a, &b);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("b.png is 8x6 but") && err.contains("same size"),
        "{err}"
    );
    let o = run(&a, &broken);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("x.png"), "{err}");
    let o = run(&a, &dir.path().join("missing.png"));
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing.png"));
    // The same picture: FLIP 0.
    let o = run(&a, &a);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("FLIP        0.0000"));
}
