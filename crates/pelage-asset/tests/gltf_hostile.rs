//! Truncated, malformed and hostile glTF files: each gives an error that names the file and
//! the problem — never a panic, a hang, or an allocation far beyond the file's size.

mod common;

use pelage_asset::gltf::{ImportOptions, import};
use serde_json::{Value, json};
use std::path::Path;

/// Imports `doc`+`bin` written as an embedded .gltf and returns the error text.
fn error_of(dir: &Path, name: &str, doc: Value, bin: &[u8]) -> String {
    let path = common::write_embedded(dir, name, doc, bin);
    error_of_path(&path)
}

fn error_of_path(path: &Path) -> String {
    match import(path, &ImportOptions::default()) {
        Ok(_) => panic!("{} imported, but should not have", path.display()),
        Err(e) => {
            let text = e.to_string();
            let name = path.file_name().unwrap().to_string_lossy();
            assert!(
                text.contains(&*name),
                "error does not name the file: {text}"
            );
            text
        }
    }
}

fn expect(text: &str, needles: &[&str]) {
    for n in needles {
        assert!(text.contains(n), "expected {n:?} in: {text}");
    }
}

fn strip() -> (Value, Vec<u8>) {
    common::skinned_strip()
}

#[test]
fn the_unmodified_strip_imports() {
    let dir = tempfile::tempdir().unwrap();
    let (doc, bin) = strip();
    import(
        &common::write_embedded(dir.path(), "ok.gltf", doc, &bin),
        &ImportOptions::default(),
    )
    .unwrap();
}

#[test]
fn accessor_claiming_two_billion_elements() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    doc["accessors"][0]["count"] = json!(1u64 << 31);
    let e = error_of(dir.path(), "huge.gltf", doc, &bin);
    expect(&e, &["accessor 0", "POSITION"]);
}

#[test]
fn accessor_offset_past_its_view() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    doc["accessors"][1]["byteOffset"] = json!(4000);
    expect(
        &error_of(dir.path(), "offset.gltf", doc, &bin),
        &["accessor 1", "indices"],
    );
}

#[test]
fn buffer_view_past_its_buffer() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    doc["bufferViews"][0]["byteOffset"] = json!(bin.len() - 8);
    expect(
        &error_of(dir.path(), "view.gltf", doc, &bin),
        &["accessor 0"],
    );
}

#[test]
fn buffer_shorter_than_declared() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    doc["buffers"][0]["byteLength"] = json!(bin.len() + 1000);
    expect(
        &error_of(dir.path(), "short.gltf", doc, &bin),
        &["buffer 0", "declares"],
    );
    let (mut doc, bin) = strip();
    doc["buffers"][0]["byteLength"] = json!(1u64 << 40);
    error_of(dir.path(), "short2.gltf", doc, &bin);
}

#[test]
fn stride_smaller_than_element() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    doc["bufferViews"][0]["byteStride"] = json!(4);
    error_of(dir.path(), "stride.gltf", doc, &bin);
}

#[test]
fn index_out_of_range() {
    let dir = tempfile::tempdir().unwrap();
    let (doc, mut bin) = strip();
    let off = doc["bufferViews"][1]["byteOffset"].as_u64().unwrap() as usize;
    bin[off..off + 2].copy_from_slice(&500u16.to_le_bytes());
    expect(
        &error_of(dir.path(), "index.gltf", doc, &bin),
        &["index 500", "mesh 0 primitive 0"],
    );
}

#[test]
fn joint_index_past_the_skin_is_dropped_and_reported() {
    let dir = tempfile::tempdir().unwrap();
    let (doc, mut bin) = strip();
    let off = doc["bufferViews"][2]["byteOffset"].as_u64().unwrap() as usize;
    bin[off] = 7; // vertex 0, influence 0 (weight 1)
    let path = common::write_embedded(dir.path(), "joint.gltf", doc, &bin);
    let m = import(&path, &ImportOptions::default()).unwrap();
    let repairs = m.notes.repairs.join("\n");
    assert!(
        repairs.contains("mesh 0 primitive 0 JOINTS: 1 vertices use joints past the 2"),
        "{repairs}"
    );
    // Vertex 0's only influence was on joint 7: it keeps no weight (and stays at rest).
    assert_eq!(m.meshes[0].primitives[0].mesh.weights[0], [0.0; 4]);
}

#[test]
fn nan_position_and_nan_key() {
    let dir = tempfile::tempdir().unwrap();
    let (doc, mut bin) = strip();
    bin[4..8].copy_from_slice(&f32::NAN.to_le_bytes());
    expect(
        &error_of(dir.path(), "nan.gltf", doc, &bin),
        &["not finite", "accessor 0"],
    );
    let (doc, mut bin) = strip();
    let ibm = doc["accessors"][4]["bufferView"].as_u64().unwrap() as usize;
    let off = doc["bufferViews"][ibm]["byteOffset"].as_u64().unwrap() as usize;
    bin[off..off + 4].copy_from_slice(&f32::INFINITY.to_le_bytes());
    expect(
        &error_of(dir.path(), "nanibm.gltf", doc, &bin),
        &["inverseBindMatrices", "not finite"],
    );
}

#[test]
fn animation_times_not_increasing() {
    let dir = tempfile::tempdir().unwrap();
    let (doc, mut bin) = strip();
    let view = doc["accessors"][5]["bufferView"].as_u64().unwrap() as usize;
    let off = doc["bufferViews"][view]["byteOffset"].as_u64().unwrap() as usize;
    bin[off + 8..off + 12].copy_from_slice(&0.25f32.to_le_bytes()); // 0, 0.5, 0.25
    expect(
        &error_of(dir.path(), "times.gltf", doc, &bin),
        &["animation 0", "key time 2"],
    );
}

#[test]
fn buffer_uri_outside_the_folder_or_missing() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("asset");
    std::fs::create_dir(&sub).unwrap();
    let (mut doc, bin) = strip();
    std::fs::write(dir.path().join("outside.bin"), &bin).unwrap();
    doc["buffers"][0]["uri"] = json!("../outside.bin");
    let path = sub.join("escape.gltf");
    std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
    expect(&error_of_path(&path), &["outside"]);
    doc["buffers"][0]["uri"] = json!("/etc/passwd");
    std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
    expect(&error_of_path(&path), &["outside"]);
    doc["buffers"][0]["uri"] = json!("missing.bin");
    let path = sub.join("missing.gltf");
    std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
    expect(&error_of_path(&path), &["missing.bin"]);
    // The same buffer beside the file works.
    std::fs::write(sub.join("missing.bin"), &bin).unwrap();
    import(&path, &ImportOptions::default()).unwrap();
}

#[test]
fn bad_base64() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    doc["buffers"][0]["uri"] = json!("data:application/octet-stream;base64,@@@@");
    doc["buffers"][0]["byteLength"] = json!(bin.len());
    let path = dir.path().join("b64.gltf");
    std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
    expect(&error_of_path(&path), &["base64"]);
}

#[test]
fn node_cycles_and_shared_children() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    doc["nodes"][2]["children"] = json!([1]);
    error_of(dir.path(), "cycle.gltf", doc, &bin);
    let (mut doc, bin) = strip();
    doc["nodes"][4]["children"] = json!([2]);
    error_of(dir.path(), "twoparents.gltf", doc, &bin);
}

#[test]
fn references_past_the_arrays() {
    let dir = tempfile::tempdir().unwrap();
    for (i, edit) in [
        |d: &mut Value| d["nodes"][3]["mesh"] = json!(9),
        |d: &mut Value| d["skins"][0]["joints"] = json!([1, 99]),
        |d: &mut Value| d["meshes"][0]["primitives"][0]["indices"] = json!(77),
        |d: &mut Value| d["animations"][0]["channels"][0]["target"]["node"] = json!(50),
        |d: &mut Value| d["scenes"][0]["nodes"] = json!([42]),
    ]
    .into_iter()
    .enumerate()
    {
        let (mut doc, bin) = strip();
        edit(&mut doc);
        error_of(dir.path(), &format!("ref{i}.gltf"), doc, &bin);
    }
}

#[test]
fn truncated_and_garbage_files() {
    let dir = tempfile::tempdir().unwrap();
    let (doc, bin) = strip();
    let path = common::write_embedded(dir.path(), "full.gltf", doc.clone(), &bin);
    let text = std::fs::read(&path).unwrap();
    for cut in [0, 1, 10, text.len() / 2, text.len() - 2] {
        let p = dir.path().join(format!("cut{cut}.gltf"));
        std::fs::write(&p, &text[..cut]).unwrap();
        error_of_path(&p);
    }
    let mut glb_doc = doc;
    glb_doc["buffers"][0] = json!({"byteLength": bin.len()});
    let glb = common::glb(&glb_doc, &bin);
    for cut in [4, 12, 20, glb.len() / 2, glb.len() - 4] {
        let p = dir.path().join(format!("cut{cut}.glb"));
        std::fs::write(&p, &glb[..cut]).unwrap();
        error_of_path(&p);
    }
    // A GLB whose chunk length claims 4 GiB.
    let mut bad = glb.clone();
    bad[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
    let p = dir.path().join("chunk.glb");
    std::fs::write(&p, &bad).unwrap();
    error_of_path(&p);
    let p = dir.path().join("garbage.glb");
    std::fs::write(
        &p,
        (0..4096u32)
            .map(|i| (i.wrapping_mul(2654435761u32) >> 13) as u8)
            .collect::<Vec<_>>(),
    )
    .unwrap();
    error_of_path(&p);
    error_of_path(&dir.path().join("does-not-exist.gltf"));
}

#[test]
fn bufferless_accessor_with_huge_count() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    let a = doc["accessors"].as_array().unwrap().len();
    doc["accessors"]
        .as_array_mut()
        .unwrap()
        .push(json!({"componentType": 5126, "type": "VEC3", "count": 2_000_000_000u64}));
    doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = json!(a);
    // Valid glTF (all zeros), but 24 GB of them: refused before allocating.
    expect(
        &error_of(dir.path(), "zeros.gltf", doc, &bin),
        &["mesh 0 primitive 0 NORMAL", "24000000000", "budget"],
    );
}

#[test]
fn corrupt_embedded_image() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    doc["images"] = json!([{"uri": format!("data:image/png;base64,{}", common::base64(b"\x89PNG\r\n\x1a\nnot really"))}]);
    doc["textures"] = json!([{"source": 0}]);
    expect(&error_of(dir.path(), "image.gltf", doc, &bin), &["image 0"]);
}
