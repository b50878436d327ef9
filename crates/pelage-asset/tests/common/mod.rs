//! Hand-made glTF files for tests: a small builder that packs typed arrays into one buffer
//! (embedded as a base64 data URI or written beside the file) and a skinned, animated
//! two-joint strip to start from. Shared by pelage-asset's and the pelage app's tests.
#![allow(dead_code)]

use serde_json::{Value, json};
use std::path::{Path, PathBuf};

pub const FLOAT: u32 = 5126;
pub const I8: u32 = 5120;
pub const U8: u32 = 5121;
pub const I16: u32 = 5122;
pub const U16: u32 = 5123;
pub const U32: u32 = 5125;

#[path = "../../../pelage-test/src/test_env.rs"]
mod test_env;

/// Where the Khronos sample models live: `pelage_test::gltf_assets`, from the same file (this
/// crate cannot depend on pelage-test, which depends on it).
pub fn assets_dir() -> PathBuf {
    test_env::gltf_assets()
}

/// Whether the CI switch is on (`pelage_test::in_ci`, from the same file).
pub fn in_ci() -> bool {
    test_env::in_ci()
}

/// Why the sample models cannot be read, when they cannot (`test_env::sample_models_missing`).
pub fn sample_models_missing() -> Option<String> {
    test_env::sample_models_missing()
}

pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for i in 0..4 {
            if i <= c.len() {
                s.push(A[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// Accumulates buffer views and accessors over one binary buffer.
#[derive(Default)]
pub struct Builder {
    pub bin: Vec<u8>,
    pub views: Vec<Value>,
    pub accessors: Vec<Value>,
}

impl Builder {
    /// A buffer view over `bytes` (4-byte aligned); returns its index.
    pub fn push_view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.views
            .push(json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len()}));
        self.views.len() - 1
    }

    /// An accessor of `count` elements over `bytes` (already encoded); returns its index.
    pub fn accessor(&mut self, bytes: &[u8], component: u32, ty: &str, count: usize) -> usize {
        let view = self.push_view(bytes);
        self.accessors.push(
            json!({"bufferView": view, "componentType": component, "type": ty, "count": count}),
        );
        self.accessors.len() - 1
    }

    pub fn f32s(&mut self, v: &[f32], ty: &str) -> usize {
        let per = match ty {
            "SCALAR" => 1,
            "VEC2" => 2,
            "VEC3" => 3,
            "VEC4" => 4,
            "MAT4" => 16,
            _ => panic!("{ty}"),
        };
        let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        let a = self.accessor(&bytes, FLOAT, ty, v.len() / per);
        if ty == "VEC3" {
            // POSITION needs min/max.
            let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
            for p in v.chunks(3) {
                for i in 0..3 {
                    lo[i] = lo[i].min(p[i]);
                    hi[i] = hi[i].max(p[i]);
                }
            }
            self.accessors[a]["min"] = json!(lo);
            self.accessors[a]["max"] = json!(hi);
        }
        a
    }

    pub fn u16s(&mut self, v: &[u16], ty: &str) -> usize {
        let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        let per = if ty == "VEC4" { 4 } else { 1 };
        self.accessor(&bytes, U16, ty, v.len() / per)
    }

    pub fn u8s(&mut self, v: &[u8], ty: &str) -> usize {
        let per = if ty == "VEC4" { 4 } else { 1 };
        self.accessor(v, U8, ty, v.len() / per)
    }
}

/// A strip of 6 vertices (two quads stacked along +y) skinned to two joints, plus a mesh-holding
/// node with a non-identity transform (which must be ignored), a rotation clip (LINEAR), a
/// translation clip (CUBICSPLINE) and a scale clip (STEP). Returns the JSON and the buffer.
pub fn skinned_strip() -> (Value, Vec<u8>) {
    let mut b = Builder::default();
    let pos = b.f32s(
        &[
            0., 0., 0., 1., 0., 0., 0., 1., 0., 1., 1., 0., 0., 2., 0., 1., 2., 0.,
        ],
        "VEC3",
    );
    let idx = b.u16s(&[0, 1, 2, 2, 1, 3, 2, 3, 4, 4, 3, 5], "SCALAR");
    let joints = b.u8s(
        &[
            0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0,
        ],
        "VEC4",
    );
    // Weights: not all summing to 1 (the last two sum to 2).
    let weights = b.f32s(
        &[
            1., 0., 0., 0., 1., 0., 0., 0., 0.5, 0.5, 0., 0., 0.25, 0.75, 0., 0., 2., 0., 0., 0.,
            1., 1., 0., 0.,
        ],
        "VEC4",
    );
    let ibm = b.f32s(
        &[
            1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., //
            1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., -1., 0., 1.,
        ],
        "MAT4",
    );
    let t_lin = b.f32s(&[0.0, 0.5, 1.5], "SCALAR");
    let s2 = std::f32::consts::FRAC_1_SQRT_2;
    // Rotations about z; the middle key is not unit length and the last is on the far hemisphere.
    let rot = b.f32s(
        &[
            0.,
            0.,
            0.,
            1.,
            0.,
            0.,
            0.3827 * 1.01,
            0.9239 * 1.01,
            0.,
            0.,
            -s2,
            -s2,
        ],
        "VEC4",
    );
    let t_cub = b.f32s(&[0.0, 1.0], "SCALAR");
    let tra = b.f32s(
        &[
            0., 0., 0., 0., 0., 0., 1., 0., 0., /**/ 0., -2., 0., 0.5, 0.5, 0., 0., 0., 0.,
        ],
        "VEC3",
    );
    let t_step = b.f32s(&[0.0, 0.25, 0.75], "SCALAR");
    let scl = b.f32s(&[1., 1., 1., 1.5, 1., 1., 1., 2., 1.], "VEC3");
    let doc = json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"children": [1, 3], "rotation": [0.0, 0.0, 0.0, 1.0]},
            {"name": "root_joint", "children": [2], "translation": [0.5, 0.0, 0.0]},
            {"name": "tip_joint", "translation": [0.0, 1.0, 0.0]},
            {"name": "skinned", "mesh": 0, "skin": 0, "translation": [10.0, 0.0, 0.0], "scale": [3.0, 3.0, 3.0]},
            {"name": "rigid", "mesh": 0, "translation": [0.0, 0.0, -2.0], "rotation": [0.0, s2, 0.0, s2]}
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": pos, "JOINTS_0": joints, "WEIGHTS_0": weights}, "indices": idx}]}],
        "skins": [{"joints": [1, 2], "inverseBindMatrices": ibm, "skeleton": 1}],
        "animations": [
            {"name": "bend", "samplers": [{"input": t_lin, "output": rot, "interpolation": "LINEAR"}],
             "channels": [{"sampler": 0, "target": {"node": 2, "path": "rotation"}}]},
            {"name": "slide", "samplers": [{"input": t_cub, "output": tra, "interpolation": "CUBICSPLINE"}],
             "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}]},
            {"name": "pump", "samplers": [{"input": t_step, "output": scl, "interpolation": "STEP"}],
             "channels": [{"sampler": 0, "target": {"node": 2, "path": "scale"}}]}
        ],
        "buffers": [{"byteLength": b.bin.len()}],
        "bufferViews": b.views,
        "accessors": b.accessors,
    });
    let mut doc = doc;
    // Put the rigid node in the scene as a second child of the root.
    doc["nodes"][0]["children"] = json!([1, 3, 4]);
    (doc, b.bin)
}

/// Writes `doc` with `bin` embedded as a data URI to `dir/name`; returns the path.
pub fn write_embedded(dir: &Path, name: &str, mut doc: Value, bin: &[u8]) -> PathBuf {
    doc["buffers"][0]["uri"] = json!(format!(
        "data:application/octet-stream;base64,{}",
        base64(bin)
    ));
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_vec_pretty(&doc).unwrap()).unwrap();
    path
}

/// Packs `doc` and `bin` as a GLB (JSON chunk + BIN chunk).
pub fn glb(doc: &Value, bin: &[u8]) -> Vec<u8> {
    let mut json = serde_json::to_vec(doc).unwrap();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut bin = bin.to_vec();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}
