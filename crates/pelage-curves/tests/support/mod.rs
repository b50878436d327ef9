//! Shared by the integration tests: text layers in, hairs out.

#![allow(dead_code)]

use glam::{Vec2, Vec3};
use pelage_curves::{CurvesError, HairSet, ReadOptions, read_usd_bytes};

/// A layer in metres, Y up (no unit notes), with `body` as its prims.
pub fn layer(body: &str) -> String {
    format!("#usda 1.0\n(\n    metersPerUnit = 1\n    upAxis = \"Y\"\n)\n\n{body}\n")
}

/// One BasisCurves prim `/Hair` with `attrs`.
pub fn curves(attrs: &str) -> String {
    layer(&format!("def BasisCurves \"Hair\"\n{{\n{attrs}\n}}\n"))
}

pub fn read(text: &str) -> HairSet {
    read_with(text, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

pub fn read_with(text: &str, opts: &ReadOptions) -> Result<HairSet, CurvesError> {
    read_usd_bytes(text.as_bytes(), "test.usda", opts)
}

pub fn read_k(text: &str, k: usize) -> HairSet {
    let opts = ReadOptions {
        samples_per_segment: k,
        ..ReadOptions::default()
    };
    read_with(text, &opts).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

pub fn err(text: &str) -> CurvesError {
    match read_with(text, &ReadOptions::default()) {
        Ok(set) => panic!("read {} hairs, expected an error\n{text}", set.hairs.len()),
        Err(e) => e,
    }
}

#[track_caller]
pub fn close3(a: Vec3, b: Vec3) {
    assert!((a - b).abs().max_element() < 1e-5, "{a} != {b}");
}

#[track_caller]
pub fn close2(a: Vec2, b: Vec2) {
    assert!((a - b).abs().max_element() < 1e-5, "{a} != {b}");
}

#[track_caller]
pub fn close(a: f32, b: f32) {
    assert!(
        (a - b).abs() <= 1e-6 * (1.0 + a.abs().max(b.abs())),
        "{a} != {b}"
    );
}

#[track_caller]
pub fn has_note(set: &HairSet, needle: &str) {
    assert!(
        set.notes.iter().any(|n| n.contains(needle)),
        "no note with {needle:?} in {:#?}",
        set.notes
    );
}
