//! Refused and repaired input: each an error naming the file (and the prim), or a note; never a
//! panic.

mod support;

use pelage_curves::{CurvesError, ReadOptions, read_usd, read_usd_bytes, write_usd};
use support::*;

fn linear(counts: &str, points: &str) -> String {
    curves(&format!(
        "    uniform token type = \"linear\"\n    int[] curveVertexCounts = [{counts}]\n    point3f[] points = [{points}]\n"
    ))
}

#[test]
fn not_usd_and_truncated_files() {
    for bytes in [
        &b"hello, not a stage"[..],
        b"#usda 1.0\ndef BasisCurves \"Hair\" {",
        b"",
        b"PXR-USDC\x00\x07",
    ] {
        let e = read_usd_bytes(bytes, "junk.usd", &ReadOptions::default()).unwrap_err();
        assert!(
            matches!(e, CurvesError::Open { .. } | CurvesError::Panicked { .. }),
            "{e:?}"
        );
        assert!(e.to_string().starts_with("junk.usd: "), "{e}");
    }
    // A real crate file cut short, at every length from 0 to its size in steps.
    let set = read(&linear("2", "(0, 0, 0), (0, 1, 0)"));
    let dir = tempfile::tempdir().unwrap();
    for name in ["whole.usdc", "whole.usdz"] {
        let path = dir.path().join(name);
        write_usd(&path, &set, &Default::default()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        for len in (0..bytes.len()).step_by(7) {
            let e = read_usd_bytes(&bytes[..len], "cut.usdc", &ReadOptions::default());
            if let Err(e) = e {
                assert!(e.to_string().contains("cut.usdc"), "{e}");
            }
        }
    }
}

#[test]
fn empty_stage() {
    let e = err(&layer("def Xform \"World\" {}"));
    assert_eq!(e.to_string(), "no BasisCurves prims in test.usda");
}

#[test]
fn counts_that_do_not_match_the_points() {
    let e = err(&linear("2, 2", "(0, 0, 0), (0, 1, 0), (0, 2, 0)"));
    assert!(
        matches!(
            e,
            CurvesError::CountMismatch {
                sum: 4,
                points: 3,
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "test.usda: /Hair: curveVertexCounts sum to 4 but there are 3 points"
    );
}

#[test]
fn zero_and_negative_counts() {
    let e = err(&linear("2, 0", "(0, 0, 0), (0, 1, 0)"));
    assert_eq!(e.to_string(), "test.usda: /Hair: curve 1 has 0 points");
    // A negative count that would balance the sum is still refused.
    let e = err(&linear(
        "-2147483648, 2147483647, 3",
        "(0, 0, 0), (0, 1, 0)",
    ));
    assert!(
        matches!(
            e,
            CurvesError::BadCount {
                curve: 0,
                count: -2147483648,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn curves_too_long_and_too_many_points() {
    let opts = ReadOptions {
        max_points_per_curve: 3,
        ..ReadOptions::default()
    };
    let text = linear("4", "(0, 0, 0), (0, 1, 0), (0, 2, 0), (0, 3, 0)");
    let e = read_with(&text, &opts).unwrap_err();
    assert_eq!(
        e.to_string(),
        "test.usda: /Hair: curve 0 has 4 points, over the limit of 3 a curve"
    );
    // A huge count is refused before anything is sized by it.
    let e = err(&linear("2147483647", "(0, 0, 0), (0, 1, 0)"));
    assert!(matches!(e, CurvesError::CurveTooLong { .. }), "{e:?}");

    let opts = ReadOptions {
        max_points: 3,
        ..ReadOptions::default()
    };
    let e = read_with(&text, &opts).unwrap_err();
    assert_eq!(
        e.to_string(),
        "test.usda: /Hair: 4 points so far, over the limit of 3"
    );
}

#[test]
fn curves_too_short_for_their_basis() {
    let e = err(&curves(
        "    int[] curveVertexCounts = [5]\n    point3f[] points = [(0, 0, 0), (0, 1, 0), (0, 2, 0), (0, 3, 0), (0, 4, 0)]\n",
    ));
    assert_eq!(
        e.to_string(),
        "test.usda: /Hair: curve 0 has 5 points; cubic bezier curves need 3 x segments + 1 (>= 4) points"
    );
    let e = err(&curves(
        "    uniform token basis = \"bspline\"\n    int[] curveVertexCounts = [3]\n    point3f[] points = [(0, 0, 0), (0, 1, 0), (0, 2, 0)]\n",
    ));
    assert!(
        matches!(e, CurvesError::BadCurveLength { count: 3, .. }),
        "{e:?}"
    );
}

#[test]
fn nan_and_infinite_points_drop_their_curves() {
    let set = read(&linear(
        "2, 2, 2",
        "(0, 0, 0), (0, 1, 0), (nan, 0, 0), (0, 1, 0), (0, 0, 0), (0, inf, 0)",
    ));
    assert_eq!(set.hairs.len(), 1);
    has_note(&set, "/Hair: 2 curves with NaN or infinite points dropped");
}

#[test]
fn hermite_nurbs_and_unknown_tokens_are_named() {
    let e = err(&curves(
        "    uniform token basis = \"hermite\"\n    int[] curveVertexCounts = [4]\n    point3f[] points = [(0, 0, 0), (0, 1, 0), (0, 2, 0), (0, 3, 0)]\n",
    ));
    assert_eq!(
        e.to_string(),
        "test.usda: /Hair: basis \"hermite\" is not supported (bezier, bspline, catmullRom)"
    );
    let e = err(&layer(
        "def NurbsCurves \"Hair\"\n{\n    int[] curveVertexCounts = [4]\n    point3f[] points = [(0, 0, 0), (0, 1, 0), (0, 2, 0), (0, 3, 0)]\n}\n",
    ));
    assert_eq!(
        e.to_string(),
        "test.usda: /Hair: NurbsCurves prims are not supported (only BasisCurves)"
    );
    let e = err(&layer("def HermiteCurves \"Hair\" {}"));
    assert!(matches!(e, CurvesError::UnsupportedPrim { .. }), "{e:?}");
    let e = err(&curves(
        "    uniform token wrap = \"sometimes\"\n    int[] curveVertexCounts = [1]\n    point3f[] points = [(0, 0, 0)]\n",
    ));
    assert!(
        e.to_string()
            .contains("wrap \"sometimes\" is not supported"),
        "{e}"
    );
}

#[test]
fn missing_and_mistyped_topology() {
    let e = err(&curves("    int[] curveVertexCounts = [2]\n"));
    assert_eq!(e.to_string(), "test.usda: /Hair: no points");
    let e = err(&curves("    point3f[] points = [(0, 0, 0), (0, 1, 0)]\n"));
    assert_eq!(e.to_string(), "test.usda: /Hair: no curveVertexCounts");
    let e = err(&curves(
        "    float[] curveVertexCounts = [2]\n    point3f[] points = [(0, 0, 0), (0, 1, 0)]\n",
    ));
    assert!(
        matches!(
            e,
            CurvesError::WrongType {
                attr: "curveVertexCounts",
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn file_names_and_missing_files() {
    let dir = tempfile::tempdir().unwrap();
    let e = read_usd(&dir.path().join("hair.abc"), &ReadOptions::default()).unwrap_err();
    assert!(matches!(e, CurvesError::Extension { .. }), "{e:?}");
    let missing = dir.path().join("missing.usda");
    let e = read_usd(&missing, &ReadOptions::default()).unwrap_err();
    assert!(matches!(e, CurvesError::Io { .. }), "{e:?}");
    assert!(e.to_string().contains("missing.usda"), "{e}");
}

#[test]
fn a_panic_in_openusd_becomes_an_error() {
    // Found by fuzz/fuzz_targets/usd_curves: openusd 0.6's crate reader indexes past its token
    // table (usdc/reader.rs:404) on this file.
    let bytes = include_bytes!("data/openusd_panic_paths.usdc");
    let e = read_usd_bytes(bytes, "fuzzed.usdc", &ReadOptions::default()).unwrap_err();
    assert!(matches!(e, CurvesError::Panicked { .. }), "{e:?}");
    assert!(
        e.to_string().starts_with(
            "fuzzed.usdc: the USD reader (openusd) panicked on this file: index out of bounds"
        ),
        "{e}"
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fuzzed.usdc");
    std::fs::write(&path, bytes).unwrap();
    let e = read_usd(&path, &ReadOptions::default()).unwrap_err();
    assert!(matches!(e, CurvesError::Panicked { .. }), "{e:?}");
}
