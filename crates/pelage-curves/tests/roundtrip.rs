//! Writing: a HairSet out as .usda, .usdc and .usdz and read back equal; the layer's metadata;
//! atomic replacement. And, ignored by default, 100,000 hairs of 8 points timed.

mod support;

use std::path::Path;
use std::time::Instant;

use glam::{Vec2, Vec3};
use pelage_curves::{CurvesError, Hair, HairSet, ReadOptions, WriteOptions, read_usd, write_usd};
use support::*;

fn groom(n: usize, points: usize, uv: bool, color: bool) -> HairSet {
    let hairs = (0..n)
        .map(|i| {
            let root = Vec3::new((i % 100) as f32 * 0.01, 0.0, (i / 100) as f32 * 0.01);
            Hair {
                points: (0..points)
                    .map(|j| {
                        root + Vec3::new(
                            0.001 * j as f32,
                            0.01 * j as f32,
                            -0.0003 * (i % 7) as f32,
                        )
                    })
                    .collect(),
                widths: (0..points)
                    .map(|j| 1e-4 * (1.0 - j as f32 / points as f32))
                    .collect(),
                root_uv: uv.then(|| Vec2::new((i % 100) as f32 / 100.0, (i / 100) as f32 / 1000.0)),
                color: color.then(|| Vec3::new(0.3, 0.2 + (i % 5) as f32 * 0.1, 0.1)),
                group: (i % 3) as u32,
                guide: i % 10 == 0,
            }
        })
        .collect();
    HairSet {
        hairs,
        ..HairSet::default()
    }
}

#[track_caller]
fn assert_same(a: &HairSet, b: &HairSet) {
    assert_eq!(a.hairs.len(), b.hairs.len());
    for (i, (x, y)) in a.hairs.iter().zip(&b.hairs).enumerate() {
        assert_eq!(x.points.len(), y.points.len(), "hair {i}");
        for (p, q) in x.points.iter().zip(&y.points) {
            assert!(
                (*p - *q).abs().max_element() <= 1e-6,
                "hair {i}: {p} != {q}"
            );
        }
        for (p, q) in x.widths.iter().zip(&y.widths) {
            assert!((p - q).abs() <= 1e-9, "hair {i}: width {p} != {q}");
        }
        assert_eq!(x.root_uv, y.root_uv, "hair {i}");
        assert_eq!(x.color, y.color, "hair {i}");
        assert_eq!((x.group, x.guide), (y.group, y.guide), "hair {i}");
    }
}

#[test]
fn round_trips_in_every_format() {
    let dir = tempfile::tempdir().unwrap();
    for (uv, color) in [(true, true), (false, false)] {
        let set = groom(50, 5, uv, color);
        for name in ["g.usda", "g.usdc", "g.usdz", "g.usd"] {
            let path = dir.path().join(name);
            write_usd(&path, &set, &WriteOptions::default()).unwrap();
            let back = read_usd(&path, &ReadOptions::default()).unwrap();
            assert_same(&set, &back);
            assert_eq!(back.prims, ["/Groom/Hair"]);
            assert!(back.notes.is_empty(), "{name}: {:?}", back.notes);
        }
    }
}

#[test]
fn round_trips_through_z_up_centimetres() {
    let dir = tempfile::tempdir().unwrap();
    let set = groom(20, 4, true, true);
    let opts = WriteOptions {
        up_axis_z: true,
        meters_per_unit: 0.01,
        prim_path: "/Fox/Fur/Coat".to_owned(),
    };
    for name in ["z.usda", "z.usdc"] {
        let path = dir.path().join(name);
        write_usd(&path, &set, &opts).unwrap();
        let back = read_usd(&path, &ReadOptions::default()).unwrap();
        assert_eq!(back.prims, ["/Fox/Fur/Coat"]);
        has_note(&back, "upAxis Z turned to Y up");
        has_note(&back, "metersPerUnit 0.01: scaled to metres");
        for (x, y) in set.hairs.iter().zip(&back.hairs) {
            for (p, q) in x.points.iter().zip(&y.points) {
                close3(*p, *q);
            }
            for (p, q) in x.widths.iter().zip(&y.widths) {
                assert!((p - q).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn the_layer_says_what_it_is() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("doc.usda");
    write_usd(&path, &groom(2, 3, true, true), &WriteOptions::default()).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    for needle in [
        "upAxis = \"Y\"",
        "metersPerUnit = 1",
        "defaultPrim = \"Groom\"",
        "pelage-curves",
        "def Xform \"Groom\"",
        "def BasisCurves \"Hair\"",
        "uniform token type = \"linear\"",
        "uniform token wrap = \"nonperiodic\"",
        "int[] curveVertexCounts = [3, 3]",
        "float3[] extent",
        "interpolation = \"vertex\"",
        "float2[] primvars:groom_root_uv",
        "color3f[] primvars:displayColor",
        "color3f[] primvars:groom_color",
        "int[] primvars:groom_group_id = [0, 1]",
        "int[] primvars:groom_guide = [1, 0]",
        "interpolation = \"uniform\"",
    ] {
        assert!(text.contains(needle), "no {needle:?} in\n{text}");
    }
}

#[test]
fn writes_replace_atomically_and_refuse_bad_sets() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("keep.usdc");
    write_usd(&path, &groom(3, 3, false, false), &WriteOptions::default()).unwrap();
    let before = std::fs::read(&path).unwrap();

    let mut bad = groom(3, 3, false, false);
    bad.hairs[1].widths.pop();
    let e = write_usd(&path, &bad, &WriteOptions::default()).unwrap_err();
    assert!(
        e.to_string().contains("hair 1 has 2 widths for 3 points"),
        "{e}"
    );
    bad.hairs[1].widths.push(f32::NAN);
    assert!(matches!(
        write_usd(&path, &bad, &WriteOptions::default()),
        Err(CurvesError::Invalid { .. })
    ));
    let bad_path = WriteOptions {
        prim_path: "Groom".to_owned(),
        ..WriteOptions::default()
    };
    assert!(matches!(
        write_usd(&path, &groom(1, 2, false, false), &bad_path),
        Err(CurvesError::Invalid { .. })
    ));
    assert!(matches!(
        write_usd(
            &dir.path().join("x.abc"),
            &groom(1, 2, false, false),
            &WriteOptions::default()
        ),
        Err(CurvesError::Extension { .. })
    ));
    let e = write_usd(
        &dir.path().join("no/such/dir.usda"),
        &groom(1, 2, false, false),
        &WriteOptions::default(),
    );
    assert!(matches!(e, Err(CurvesError::Io { .. })), "{e:?}");

    assert_eq!(
        std::fs::read(&path).unwrap(),
        before,
        "a failed write leaves the file"
    );
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, ["keep.usdc"], "no temporary files left");
}

fn size(path: &Path) -> f64 {
    std::fs::metadata(path).unwrap().len() as f64 / (1024.0 * 1024.0)
}

/// 100,000 hairs of 8 points (a dense coat), written and read back: about 2.5 s in the dev
/// profile, so not ignored. `cargo test -p pelage-curves --release --test roundtrip hundred --
/// --nocapture` prints the sizes and times.
#[test]
fn hundred_thousand_hairs() {
    let dir = tempfile::tempdir().unwrap();
    let set = groom(100_000, 8, true, true);
    for name in ["big.usdc", "big.usda"] {
        let path = dir.path().join(name);
        let t = Instant::now();
        write_usd(&path, &set, &WriteOptions::default()).unwrap();
        let write = t.elapsed();
        let t = Instant::now();
        let back = read_usd(&path, &ReadOptions::default()).unwrap();
        let read = t.elapsed();
        assert_same(&set, &back);
        println!(
            "{name}: 100000 x 8 points, {:.1} MiB, write {:.2} s, read {:.2} s",
            size(&path),
            write.as_secs_f64(),
            read.as_secs_f64()
        );
    }
}
