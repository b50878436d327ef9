//! Import of the Khronos sample models and of hand-made files: counts match the assets'
//! README, every model validates, and the importer keeps what the spec says to keep.

mod common;

use glam::Vec3;
use pelage_asset::gltf::{ImportOptions, TangentPolicy, import};
use serde_json::json;

fn load(rel: &str) -> pelage_core::model::Model {
    let path = common::assets_dir().join(rel);
    import(&path, &ImportOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn sample_models_match_their_documented_counts() {
    // (file, triangles per mesh total, vertices, skins, joints total, clips)
    let cases = [
        ("Fox/Fox.glb", 576, 1728, 1, 24, 3),
        ("CesiumMan/CesiumMan.glb", 4672, 3273, 1, 19, 1),
        ("RiggedSimple/RiggedSimple.glb", 188, 160, 1, 2, 1),
        ("RiggedFigure/RiggedFigure.glb", 256, 370, 1, 19, 1),
        ("SimpleSkin/SimpleSkin.gltf", 8, 10, 1, 2, 1),
        (
            "RecursiveSkeletons/RecursiveSkeletons.glb",
            76,
            40,
            84,
            840,
            1,
        ),
        ("Suzanne/Suzanne.gltf", 3936, 11808, 0, 0, 0),
    ];
    for (file, tris, verts, skins, joints, clips) in cases {
        let m = load(file);
        assert_eq!(m.triangle_count(), tris, "{file}");
        assert_eq!(m.vertex_count(), verts, "{file}");
        assert_eq!(m.skins.len(), skins, "{file}");
        assert_eq!(
            m.skins.iter().map(|s| s.joint_count()).sum::<usize>(),
            joints,
            "{file}"
        );
        assert_eq!(m.clips.len(), clips, "{file}");
        assert!(m.validate().is_ok(), "{file}");
        for p in m.meshes.iter().flat_map(|m| &m.primitives) {
            assert_eq!(
                p.mesh.normals.len(),
                p.mesh.vertex_count(),
                "{file}: normals present or computed"
            );
        }
    }
}

#[test]
fn clip_durations_and_names() {
    let fox = load("Fox/Fox.glb");
    let got: Vec<(Option<&str>, f32)> = fox
        .clips
        .iter()
        .map(|c| (c.name.as_deref(), c.duration()))
        .collect();
    let want = [
        (Some("Survey"), 3.416667),
        (Some("Walk"), 0.708333),
        (Some("Run"), 1.158333),
    ];
    for ((gn, gd), (wn, wd)) in got.iter().zip(want) {
        assert_eq!(*gn, wn);
        assert!((gd - wd).abs() < 1e-4, "{gn:?}: {gd}");
    }
    assert!((load("SimpleSkin/SimpleSkin.gltf").clips[0].duration() - 5.5).abs() < 1e-5);
}

#[test]
fn suzanne_materials_textures_and_tangents() {
    let m = load("Suzanne/Suzanne.gltf");
    assert!(!m.materials.is_empty());
    assert!(m.materials[0].base_color_texture.is_some());
    assert!(!m.images.is_empty());
    for img in &m.images {
        assert_eq!(
            img.rgba8.len(),
            img.width as usize * img.height as usize * 4
        );
    }
    let opts = ImportOptions {
        tangents: TangentPolicy::Always,
        load_images: false,
        ..Default::default()
    };
    let m = import(&common::assets_dir().join("Suzanne/Suzanne.gltf"), &opts).unwrap();
    let p = &m.meshes[0].primitives[0].mesh;
    assert_eq!(p.tangents.len(), p.vertex_count());
    assert!(
        p.tangents
            .iter()
            .all(|t| (t.truncate().length() - 1.0).abs() < 1e-3 && t.w.abs() == 1.0)
    );
    assert!(
        m.textures.iter().all(|t| t.image.is_none()),
        "images skipped when asked"
    );
}

#[test]
fn cesium_man_embedded_jpeg_decodes() {
    let m = load("CesiumMan/CesiumMan.glb");
    assert_eq!(m.images.len(), 1);
    assert!(
        m.images[0].width > 0
            && m.images[0].rgba8.len() == (m.images[0].width * m.images[0].height * 4) as usize
    );
}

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
