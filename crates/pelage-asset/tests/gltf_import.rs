//! Import of hand-made files: the importer keeps what the spec says to keep (the Khronos sample
//! models are in `sample_models.rs`).

mod common;

use glam::Vec3;
use pelage_asset::gltf::{ImportOptions, import};
use serde_json::json;

#[test]
fn hand_made_strip_imports_in_order_and_glb_matches_gltf() {
    let dir = tempfile::tempdir().unwrap();
    let (doc, bin) = common::skinned_strip();
    let a = import(
        &common::write_embedded(dir.path(), "strip.gltf", doc.clone(), &bin),
        &ImportOptions::default(),
    )
    .unwrap();
    let glb_path = dir.path().join("strip.glb");
    let mut glb_doc = doc;
    glb_doc["buffers"][0] = json!({"byteLength": bin.len()});
    std::fs::write(&glb_path, common::glb(&glb_doc, &bin)).unwrap();
    let b = import(&glb_path, &ImportOptions::default()).unwrap();
    assert_eq!(a.meshes, b.meshes);
    assert_eq!(a.clips, b.clips);
    let mesh = &a.meshes[0].primitives[0].mesh;
    assert_eq!(
        mesh.positions[5],
        Vec3::new(1.0, 2.0, 0.0),
        "POSITION order kept"
    );
    assert_eq!(
        mesh.weights[4],
        [1.0, 0.0, 0.0, 0.0],
        "weights renormalised"
    );
    assert_eq!(a.clips.len(), 3);
    assert_eq!(a.skins[0].skeleton, Some(1));
    assert_eq!(a.drawn_nodes(), vec![3, 4]);
}

#[test]
fn more_than_four_influences_keep_the_four_largest() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, mut bin) = common::skinned_strip();
    let mut b = common::Builder {
        bin: std::mem::take(&mut bin),
        views: serde_json::from_value(doc["bufferViews"].clone()).unwrap(),
        accessors: serde_json::from_value(doc["accessors"].clone()).unwrap(),
    };
    // Vertex 0 gets 8 influences: set 0 weights .1 .1 .1 .1 on joints 0 1 0 1, set 1 weights
    // .3 .05 .2 .05 on joints 1 0 1 0. Largest four: .3 (j1), .2 (j1), then the first two .1s.
    let mut j1 = vec![0u8; 24];
    j1[..4].copy_from_slice(&[1, 0, 1, 0]);
    let mut w1 = vec![0f32; 24];
    w1[..4].copy_from_slice(&[0.3, 0.05, 0.2, 0.05]);
    let ja = b.u8s(&j1, "VEC4");
    let wa = b.f32s(&w1, "VEC4");
    let mut j0 = vec![0u8; 24];
    j0[..4].copy_from_slice(&[0, 1, 0, 1]);
    let mut w0 = vec![0f32; 24];
    w0[..4].copy_from_slice(&[0.1; 4]);
    for v in 1..6 {
        w0[v * 4] = 1.0;
    }
    let jb = b.u8s(&j0, "VEC4");
    let wb = b.f32s(&w0, "VEC4");
    let attrs = &mut doc["meshes"][0]["primitives"][0]["attributes"];
    attrs["JOINTS_0"] = json!(jb);
    attrs["WEIGHTS_0"] = json!(wb);
    attrs["JOINTS_1"] = json!(ja);
    attrs["WEIGHTS_1"] = json!(wa);
    doc["bufferViews"] = json!(b.views);
    doc["accessors"] = json!(b.accessors);
    doc["buffers"][0]["byteLength"] = json!(b.bin.len());
    let m = import(
        &common::write_embedded(dir.path(), "eight.gltf", doc, &b.bin),
        &ImportOptions::default(),
    )
    .unwrap();
    let mesh = &m.meshes[0].primitives[0].mesh;
    assert_eq!(mesh.joints[0], [1, 1, 0, 1]);
    let w = mesh.weights[0];
    let total = 0.3 + 0.2 + 0.1 + 0.1;
    for (got, want) in w
        .iter()
        .zip([0.3 / total, 0.2 / total, 0.1 / total, 0.1 / total])
    {
        assert!((got - want).abs() < 1e-6, "{w:?}");
    }
}
