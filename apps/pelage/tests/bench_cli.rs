//! `pelage bench --quick --json`: runs every scene on the adapter and reports the derived
//! figures (a smoke test of the benchmark itself; it asserts no timing targets).

//! Run by `pelage_test::harness` (`harness = false`): without an adapter the benchmark case is
//! reported as ignored (with `CI=true`, as failed).

use std::process::Command;

fn main() -> std::process::ExitCode {
    pelage_test::harness::run(
        || pelage_test::harness::cli_probe(env!("CARGO_BIN_EXE_pelage")),
        &[
            pelage_test::tests!(Adapter: bench_quick_json_reports_every_scene),
            pelage_test::tests!(Nothing: bench_rejects_a_missing_asset),
        ],
    )
}

fn bench_quick_json_reports_every_scene() {
    let fox = pelage_test::gltf_assets().join("Fox/Fox.glb");
    let preset = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/fox.toml");
    let wolf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/wolf.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_pelage"))
        .args(["bench", "--quick", "--json", "--size", "64x48", "--asset"])
        .arg(&fox)
        .arg("--fur")
        .arg(&preset)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let scenes = v["scenes"].as_array().expect("scenes");
    assert_eq!(scenes.len(), 31);
    for s in scenes {
        assert!(s["median_ms"].as_f64().unwrap() > 0.0, "{s}");
        assert!(s["min_ms"].as_f64().unwrap() <= s["median_ms"].as_f64().unwrap());
        assert_eq!(s["frames"].as_u64(), Some(4));
    }
    for key in [
        "fur_overhead",
        "speedup_over_2002",
        "probe_pixels_per_second",
        "ms_per_shell",
        "shell_fit_r2",
        "lighting_cost_ms",
        "deep_shadow_cost_ms",
        "lighting_share",
        "dynamics_ms",
        "dynamics_share",
        "groom_share",
        "dynamics_ns_per_vertex",
        "raymarch_over_16_shells",
        "raymarch_over_32_shells",
        "strands_close_ratio",
        "strands_mid_ratio",
        "strands_far_ratio",
        "flip_2002",
        "herd_10_over_1",
        "herd_50_over_1",
    ] {
        assert!(v[key].as_f64().is_some_and(f64::is_finite), "{key}: {v}");
    }
    // Every fur scene at the usual distance, the 2002 path's included, is scored against the
    // reference frame: more shells come closer to it.
    for (i, s) in scenes.iter().enumerate() {
        let flip = s["flip_vs_reference"].as_f64();
        match i {
            1 | 17..=30 => assert!(flip.is_none(), "{s}"),
            _ => assert!(flip.is_some_and(|f| (0.0..1.0).contains(&f)), "{s}"),
        }
    }
    // The level of detail (11..=16) draws fewer of the 64-shell look's shells at a lower rate,
    // and the headline's scene is one of ours no further from the reference than the 2002 way.
    let shells = |i: usize| scenes[i]["shells"].as_u64().unwrap();
    assert!(
        v["lod_shells_per_pixel"].as_f64().unwrap() > 0.0,
        "on by default"
    );
    assert!(
        shells(12) < 64 && shells(13) <= shells(12) && shells(14) <= shells(13),
        "{v}"
    );
    assert!(shells(14) >= 2, "the coarsest level draws 2 shells: {v}");
    if let Some(name) = v["equal_quality_scene"].as_str() {
        let s = scenes
            .iter()
            .find(|s| s["name"] == name)
            .expect("the scene");
        let f = s["flip_vs_reference"].as_f64().unwrap();
        assert!(f <= v["flip_2002"].as_f64().unwrap(), "{s}");
        let x = v["speedup_at_equal_quality"].as_f64().unwrap();
        let ratio = scenes[2]["median_ms"].as_f64().unwrap() / s["median_ms"].as_f64().unwrap();
        assert!((x - ratio).abs() < 1e-9, "{x} vs {ratio}");
    }
    // The herd: 1, 10 and 50 creatures, each with its fur.
    let herd = v["herd"].as_array().expect("herd");
    let counts: Vec<u64> = herd
        .iter()
        .map(|h| h["creatures"].as_u64().unwrap())
        .collect();
    assert_eq!(counts, [1, 10, 50]);
    for h in herd {
        let drawn = h["creatures"].as_u64().unwrap() - h["culled"].as_u64().unwrap();
        let n = h["shells"].as_u64().unwrap();
        assert!(drawn > 0 && n >= 2 * drawn && n < 64 * drawn, "{h}");
    }
    let flip = |i: usize| scenes[i]["flip_vs_reference"].as_f64().unwrap();
    assert!(
        flip(9) < flip(6),
        "64 shells {} vs 8 shells {}",
        flip(9),
        flip(6)
    );
    // The ray march (10) is as dense as the reference's 64 shells: closer to it than 8 shells.
    eprintln!(
        "FLIP: 8 shells {}, 16 {}, ray march {}",
        flip(6),
        flip(7),
        flip(10)
    );
    assert!(
        flip(10) < flip(6),
        "ray march {} vs 8 shells {}",
        flip(10),
        flip(6)
    );
    assert_eq!(v["fur_shadows"].as_str(), Some("deep opacity map"), "{v}");
    // The simulation runs in the dynamics scene (22) only, and on three sphere sizes.
    for (i, s) in scenes.iter().enumerate() {
        let d = s["passes"]["dynamics_wall"].as_f64();
        assert_eq!(d.is_some(), i == 22, "{s}");
    }
    // Far away the hybrid draws no strands: the same work as shells alone, apart from noise.
    assert!(v["strand_count"].as_u64().is_some_and(|n| n > 0), "{v}");
    let scaling = v["dynamics_scaling"].as_array().expect("dynamics_scaling");
    assert_eq!(scaling.len(), 3, "{v}");
    let clock = v["clock"].as_str().expect("clock");
    assert!(clock == "gpu-timestamps" || clock == "wall", "{clock}");
    for s in scenes {
        assert!(s["wall_median_ms"].as_f64().unwrap() > 0.0, "{s}");
    }
    match v["fragment_counter"].as_str() {
        Some("pipeline-statistics") => {
            assert!(v["fur_fragments"].as_u64().unwrap() > 0, "{v}");
            assert!(
                v["fill_efficiency"]
                    .as_f64()
                    .is_some_and(|e| e.is_finite() && e > 0.0),
                "{v}"
            );
            // Scene (2) has no fur.
            assert_eq!(scenes[1]["fur_fragments"].as_u64(), Some(0), "{v}");
        }
        Some("none") => assert!(v["fur_fragments"].is_null() && v["fill_efficiency"].is_null()),
        other => panic!("fragment_counter {other:?}"),
    }
    // The 2002 way draws one call per shell (16), the skin, the ground, and the shadow maps':
    // the body's map (skin, ground) and the full one (skin, ground, the fur's casting shells).
    assert_eq!(scenes[2]["draw_calls"].as_u64(), Some(16 + 2 + 2 + 3));
    // The default subject is the built-in creature; `--lod off` draws every shell everywhere.
    let o = Command::new(env!("CARGO_BIN_EXE_pelage"))
        .args([
            "bench", "--quick", "--json", "--size", "48x32", "--lod", "off", "--fur",
        ])
        .arg(&wolf)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(v["asset"].as_str(), Some("the built-in creature"));
    assert_eq!(v["lod_shells_per_pixel"].as_f64(), Some(0.0));
    let scenes = v["scenes"].as_array().expect("scenes");
    for s in &scenes[11..=16] {
        assert_eq!(s["shells"].as_u64(), Some(16), "{s}");
    }
    let herd = v["herd"].as_array().expect("herd");
    let h = &herd[2];
    let drawn = h["creatures"].as_u64().unwrap() - h["culled"].as_u64().unwrap();
    assert_eq!(h["shells"].as_u64(), Some(16 * drawn), "{h}");
}

fn bench_rejects_a_missing_asset() {
    let o = Command::new(env!("CARGO_BIN_EXE_pelage"))
        .args(["bench", "--quick", "--asset", "/no/such.glb"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/no/such.glb"));
}
