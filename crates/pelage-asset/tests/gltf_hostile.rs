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

#[test]
fn required_extension_pelage_cannot_apply() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    doc["extensionsUsed"] = json!(["KHR_draco_mesh_compression", "KHR_mesh_quantization"]);
    doc["extensionsRequired"] = json!(["KHR_mesh_quantization", "KHR_draco_mesh_compression"]);
    expect(
        &error_of(dir.path(), "draco.gltf", doc, &bin),
        &[
            "extensionsRequired[1]",
            "requires extension KHR_draco_mesh_compression",
            "supported: EXT_texture_webp",
        ],
    );
}

#[test]
fn image_with_neither_uri_nor_buffer_view() {
    // Formerly a panic inside the gltf crate (image.rs unwrapping the uri).
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    doc["images"] = json!([{"mimeType": "image/png"}]);
    doc["textures"] = json!([{"source": 0}]);
    expect(
        &error_of(dir.path(), "noimage.gltf", doc, &bin),
        &["images[0]", "neither uri nor bufferView"],
    );
}

#[test]
fn attribute_accessor_past_the_array() {
    // Formerly a panic inside the gltf crate (mesh.rs indexing the POSITION accessor).
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(99);
    expect(
        &error_of(dir.path(), "attr.gltf", doc, &bin),
        &[
            "meshes[0].primitives[0].attributes.POSITION",
            "accessor 99",
            "only 11",
        ],
    );
}

#[test]
fn every_kind_of_index_out_of_range_names_its_json_path() {
    let dir = tempfile::tempdir().unwrap();
    type Edit = fn(&mut Value);
    let cases: &[(&str, Edit)] = &[
        ("scene", |d| d["scene"] = json!(3)),
        ("scenes[0].nodes[0]", |d| {
            d["scenes"][0]["nodes"] = json!([42])
        }),
        ("nodes[0].children[1]", |d| {
            d["nodes"][0]["children"] = json!([1, 40])
        }),
        ("nodes[3].mesh", |d| d["nodes"][3]["mesh"] = json!(9)),
        ("nodes[3].skin", |d| d["nodes"][3]["skin"] = json!(2)),
        ("nodes[3].camera", |d| d["nodes"][3]["camera"] = json!(0)),
        ("nodes[1].extensions.KHR_lights_punctual.light", |d| {
            d["nodes"][1]["extensions"] = json!({"KHR_lights_punctual": {"light": 0}})
        }),
        ("meshes[0].primitives[0].indices", |d| {
            d["meshes"][0]["primitives"][0]["indices"] = json!(77)
        }),
        ("meshes[0].primitives[0].material", |d| {
            d["meshes"][0]["primitives"][0]["material"] = json!(0)
        }),
        ("meshes[0].primitives[0].targets[0].POSITION", |d| {
            d["meshes"][0]["primitives"][0]["targets"] = json!([{"POSITION": 50}])
        }),
        ("skins[0].joints[1]", |d| {
            d["skins"][0]["joints"] = json!([1, 99])
        }),
        ("skins[0].skeleton", |d| {
            d["skins"][0]["skeleton"] = json!(99)
        }),
        ("skins[0].inverseBindMatrices", |d| {
            d["skins"][0]["inverseBindMatrices"] = json!(99)
        }),
        ("animations[0].channels[0].target.node", |d| {
            d["animations"][0]["channels"][0]["target"]["node"] = json!(50)
        }),
        ("animations[0].channels[0].sampler", |d| {
            d["animations"][0]["channels"][0]["sampler"] = json!(5)
        }),
        ("animations[0].samplers[0].input", |d| {
            d["animations"][0]["samplers"][0]["input"] = json!(500)
        }),
        ("animations[0].samplers[0].output", |d| {
            d["animations"][0]["samplers"][0]["output"] = json!(500)
        }),
        ("accessors[0].bufferView", |d| {
            d["accessors"][0]["bufferView"] = json!(60)
        }),
        ("accessors[0].sparse.indices.bufferView", |d| {
            d["accessors"][0]["sparse"] = json!({"count": 1,
                "indices": {"bufferView": 60, "componentType": 5121}, "values": {"bufferView": 0}})
        }),
        ("accessors[0].sparse.values.bufferView", |d| {
            d["accessors"][0]["sparse"] = json!({"count": 1,
                "indices": {"bufferView": 0, "componentType": 5121}, "values": {"bufferView": 60}})
        }),
        ("bufferViews[0].buffer", |d| {
            d["bufferViews"][0]["buffer"] = json!(1)
        }),
        ("images[0].bufferView", |d| {
            d["images"] = json!([{"bufferView": 70, "mimeType": "image/png"}])
        }),
        ("textures[0].source", |d| {
            d["textures"] = json!([{"source": 3}])
        }),
        ("textures[0].sampler", |d| {
            d["textures"] = json!([{"sampler": 3}])
        }),
        (
            "materials[0].pbrMetallicRoughness.baseColorTexture.index",
            |d| {
                d["materials"] =
                    json!([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 4}}}])
            },
        ),
        ("materials[0].normalTexture.index", |d| {
            d["materials"] = json!([{"normalTexture": {"index": 4}}])
        }),
        ("materials[0].occlusionTexture.index", |d| {
            d["materials"] = json!([{"occlusionTexture": {"index": 4}}])
        }),
        ("materials[0].emissiveTexture.index", |d| {
            d["materials"] = json!([{"emissiveTexture": {"index": 4}}])
        }),
    ];
    for (i, (path, edit)) in cases.iter().enumerate() {
        let (mut doc, bin) = strip();
        edit(&mut doc);
        let e = error_of(dir.path(), &format!("ref{i}.gltf"), doc, &bin);
        expect(&e, &[path, "refers to"]);
    }
}

#[test]
fn invalid_enum_values_name_their_json_path() {
    let dir = tempfile::tempdir().unwrap();
    type Edit = fn(&mut Value);
    let cases: &[(&str, Edit)] = &[
        ("accessors[0].componentType", |d| {
            d["accessors"][0]["componentType"] = json!(1)
        }),
        ("accessors[0].type", |d| {
            d["accessors"][0]["type"] = json!("VEC7")
        }),
        ("meshes[0].primitives[0].mode", |d| {
            d["meshes"][0]["primitives"][0]["mode"] = json!(9)
        }),
        ("animations[0].samplers[0].interpolation", |d| {
            d["animations"][0]["samplers"][0]["interpolation"] = json!("BOUNCY")
        }),
        ("materials[0].alphaMode", |d| {
            d["materials"] = json!([{"alphaMode": "SOMETIMES"}])
        }),
        ("cameras[0].type", |d| {
            d["cameras"] = json!([{"type": "fisheye"}])
        }),
    ];
    for (i, (path, edit)) in cases.iter().enumerate() {
        let (mut doc, bin) = strip();
        edit(&mut doc);
        let e = error_of(dir.path(), &format!("enum{i}.gltf"), doc, &bin);
        expect(&e, &[path, "not a valid"]);
    }
    // A wrong JSON type is a parse error with its path.
    let (mut doc, bin) = strip();
    doc["accessors"][2]["count"] = json!("six");
    expect(
        &error_of(dir.path(), "type.gltf", doc, &bin),
        &["not valid glTF JSON at accessors[2].count", "invalid type"],
    );
}

#[test]
fn self_cycles_and_nan_transforms() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    doc["nodes"][2]["children"] = json!([2]);
    expect(
        &error_of(dir.path(), "selfcycle.gltf", doc, &bin),
        &["node hierarchy", "node 2"],
    );
    // JSON has no NaN; 1e39 overflows f32 to infinity, and 0 * inf would be NaN.
    let (mut doc, bin) = strip();
    doc["nodes"][1]["translation"] = json!([1e39, 0.0, 0.0]);
    expect(
        &error_of(dir.path(), "inf.gltf", doc, &bin),
        &["node 1", "not finite"],
    );
    let (mut doc, bin) = strip();
    let mut m = vec![json!(1.0); 16];
    m[5] = json!(-1e39);
    doc["nodes"][2]["matrix"] = json!(m);
    expect(
        &error_of(dir.path(), "infmatrix.gltf", doc, &bin),
        &["node 2", "matrix is not finite"],
    );
}

#[test]
fn glb_chunk_errors_say_what_is_missing() {
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    doc["buffers"][0] = json!({"byteLength": bin.len()});
    let glb = common::glb(&doc, &bin);
    let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    // Cut inside the BIN chunk, with the header's length fixed up to match.
    let mut cut = glb[..glb.len() - 8].to_vec();
    let total = cut.len() as u32;
    cut[8..12].copy_from_slice(&total.to_le_bytes());
    let p = dir.path().join("cutbin.glb");
    std::fs::write(&p, &cut).unwrap();
    expect(&error_of_path(&p), &["GLB", "chunk 1", "data"]);
    // The header claims more than the file holds.
    let p = dir.path().join("short.glb");
    std::fs::write(&p, &glb[..20 + json_len]).unwrap();
    expect(&error_of_path(&p), &["GLB", "header says"]);
    // A BIN chunk shorter than the buffer.
    let (mut doc, bin) = strip();
    doc["buffers"][0] = json!({"byteLength": bin.len() + 64});
    let p = dir.path().join("shortbin.glb");
    std::fs::write(&p, common::glb(&doc, &bin)).unwrap();
    expect(&error_of_path(&p), &["buffer 0 declares"]);
    // First chunk not JSON.
    let mut bad = glb.clone();
    bad[16..20].copy_from_slice(b"BIN\0");
    let p = dir.path().join("order.glb");
    std::fs::write(&p, &bad).unwrap();
    expect(&error_of_path(&p), &["first chunk"]);
}

#[test]
fn huge_counts_are_refused_before_allocating() {
    let dir = tempfile::tempdir().unwrap();
    // A sparse accessor claiming 4 billion replacements over a 12-byte view.
    let (mut doc, bin) = strip();
    doc["accessors"][0]["sparse"] = json!({"count": 4_000_000_000u64,
        "indices": {"bufferView": 1, "componentType": 5125}, "values": {"bufferView": 0}});
    expect(
        &error_of(dir.path(), "sparse.gltf", doc, &bin),
        &["accessor 0", "sparse indices"],
    );
    // Count past u64 in JSON.
    let (mut doc, bin) = strip();
    doc["accessors"][0]["count"] = json!(1e30);
    expect(
        &error_of(dir.path(), "count.gltf", doc, &bin),
        &["accessors[0].count"],
    );
    // The same large accessor read by 200 primitives: past the decode budget.
    let (mut doc, bin) = strip();
    let a = doc["accessors"].as_array().unwrap().len();
    doc["accessors"].as_array_mut().unwrap().push(
        json!({"componentType": 5126, "type": "VEC3", "count": 6,
            "sparse": {"count": 0, "indices": {"bufferView": 1, "componentType": 5121},
                       "values": {"bufferView": 0}}}),
    );
    doc["accessors"][a]["count"] = json!(2_000_000);
    let prim = json!({"attributes": {"POSITION": a}});
    doc["meshes"][0]["primitives"] = json!(vec![prim; 200]);
    expect(
        &error_of(dir.path(), "amplified.gltf", doc, &bin),
        &["POSITION", "budget"],
    );
}

#[test]
fn weights_not_summing_to_one_are_renormalised_and_reported() {
    let dir = tempfile::tempdir().unwrap();
    let (doc, bin) = strip();
    let path = common::write_embedded(dir.path(), "weights.gltf", doc, &bin);
    let m = import(&path, &ImportOptions::default()).unwrap();
    assert!(
        m.notes
            .repairs
            .iter()
            .any(|r| r.contains("WEIGHTS: 2 vertices") && r.contains("renormalised")),
        "{:?}",
        m.notes.repairs
    );
    let w = &m.meshes[0].primitives[0].mesh.weights;
    assert_eq!(w[4], [1.0, 0.0, 0.0, 0.0]);
    assert_eq!(w[5], [0.5, 0.5, 0.0, 0.0]);
}

#[test]
fn scene_roots_repeated_or_not_roots_are_dropped_and_reported() {
    // 100 000 entries naming the same subtree would make every traversal 100 000 times longer.
    let dir = tempfile::tempdir().unwrap();
    let (mut doc, bin) = strip();
    let mut roots = vec![json!(0); 100_000];
    roots.push(json!(2)); // a child of node 1, not a root
    doc["scenes"][0]["nodes"] = json!(roots);
    let path = common::write_embedded(dir.path(), "roots.gltf", doc, &bin);
    let m = import(&path, &ImportOptions::default()).unwrap();
    assert_eq!(m.scenes[0].roots, vec![0]);
    assert_eq!(m.drawn_nodes(), vec![3, 4]);
    assert!(
        m.notes
            .repairs
            .iter()
            .any(|r| r.contains("scenes[0]: 100000 of its nodes repeat or are not root nodes")),
        "{:?}",
        m.notes.repairs
    );
}
