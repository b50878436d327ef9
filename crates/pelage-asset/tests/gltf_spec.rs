//! Files the glTF 2.0 specification calls valid, and that a strict reader refuses: each loads,
//! with the values the spec gives them, and the model's notes list the extensions it uses and
//! those pelage ignores.

mod common;

use common::{Builder, FLOAT, I8, I16, U8, U16};
use glam::{Mat4, Vec2, Vec3, Vec4};
use pelage_asset::gltf::{ImportOptions, import, import_slice};
use pelage_core::model::Model;
use serde_json::{Value, json};
use std::path::Path;

fn load(doc: &Value, bin: &[u8]) -> Model {
    let dir = tempfile::tempdir().unwrap();
    let path = common::write_embedded(dir.path(), "case.gltf", doc.clone(), bin);
    let m = import(&path, &ImportOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    // The same bytes as GLB load to the same model.
    let mut glb_doc = doc.clone();
    glb_doc["buffers"][0] = json!({"byteLength": bin.len()});
    let g = import_slice(
        &common::glb(&glb_doc, bin),
        Path::new("."),
        &ImportOptions::default(),
    )
    .unwrap_or_else(|e| panic!("as GLB: {e}"));
    assert_eq!(g.meshes, m.meshes);
    m
}

/// One triangle with POSITION (float), plus whatever `extra` adds to the document.
fn triangle(b: &mut Builder) -> Value {
    let pos = b.f32s(&[0., 0., 0., 1., 0., 0., 0., 1., 0.], "VEC3");
    json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": pos}}]}],
    })
}

fn finish(mut doc: Value, b: Builder) -> (Value, Vec<u8>) {
    doc["buffers"] = json!([{"byteLength": b.bin.len()}]);
    doc["bufferViews"] = json!(b.views);
    doc["accessors"] = json!(b.accessors);
    (doc, b.bin)
}

fn positions(m: &Model) -> Vec<Vec3> {
    m.meshes[0].primitives[0].mesh.positions.clone()
}

#[test]
fn texture_without_source_loads_without_an_image() {
    let mut b = Builder::default();
    let mut doc = triangle(&mut b);
    doc["extensionsUsed"] = json!(["KHR_texture_basisu"]);
    doc["images"] = json!([{"uri": "absent.ktx2", "mimeType": "image/ktx2"}]);
    doc["textures"] = json!([{"extensions": {"KHR_texture_basisu": {"source": 0}}}]);
    doc["materials"] = json!([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]);
    doc["meshes"][0]["primitives"][0]["material"] = json!(0);
    let (doc, bin) = finish(doc, b);
    let dir = tempfile::tempdir().unwrap();
    let path = common::write_embedded(dir.path(), "nosource.gltf", doc, &bin);
    let options = ImportOptions {
        load_images: false,
        ..Default::default()
    };
    let m = import(&path, &options).unwrap();
    assert_eq!(m.textures.len(), 1);
    assert_eq!(m.textures[0].image, None);
    assert_eq!(m.notes.extensions_used, ["KHR_texture_basisu"]);
    assert_eq!(m.notes.extensions_ignored, ["KHR_texture_basisu"]);
}

#[test]
fn accessors_without_buffer_view_are_zeros_with_sparse_values_on_top() {
    let mut b = Builder::default();
    let mut doc = triangle(&mut b);
    // TEXCOORD_0 without bufferView: all zeros.
    b.accessors
        .push(json!({"componentType": FLOAT, "type": "VEC2", "count": 3}));
    let uv = b.accessors.len() - 1;
    // COLOR_0 without bufferView, vertex 2 set by a sparse value.
    let idx = b.push_view(&2u16.to_le_bytes());
    let val = b.push_view(
        &[0.25f32, 0.5, 0.75]
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect::<Vec<_>>(),
    );
    b.accessors
        .push(json!({"componentType": FLOAT, "type": "VEC3", "count": 3,
        "sparse": {"count": 1, "indices": {"bufferView": idx, "componentType": U16},
                   "values": {"bufferView": val}}}));
    let color = b.accessors.len() - 1;
    // POSITION of a second primitive: stored values, vertex 1 replaced by a sparse value.
    let pos = b.f32s(&[0., 0., 0., 1., 0., 0., 0., 1., 0.], "VEC3");
    let idx = b.push_view(&[1u8]);
    let val = b.push_view(
        &[5f32, 6., 7.]
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect::<Vec<_>>(),
    );
    b.accessors[pos]["sparse"] = json!({"count": 1,
        "indices": {"bufferView": idx, "componentType": U8}, "values": {"bufferView": val}});
    b.accessors[pos]["max"] = json!([5., 6., 7.]);
    doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = json!(uv);
    doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = json!(color);
    doc["meshes"][0]["primitives"]
        .as_array_mut()
        .unwrap()
        .push(json!({"attributes": {"POSITION": pos}}));
    let (doc, bin) = finish(doc, b);
    let m = load(&doc, &bin);
    let p0 = &m.meshes[0].primitives[0].mesh;
    assert_eq!(p0.uvs, vec![Vec2::ZERO; 3]);
    assert_eq!(p0.colors[0].to_array(), [0., 0., 0., 1.]);
    assert_eq!(p0.colors[2].to_array(), [0.25, 0.5, 0.75, 1.]);
    let p1 = &m.meshes[0].primitives[1].mesh;
    assert_eq!(p1.positions[1], Vec3::new(5., 6., 7.));
    assert_eq!(p1.positions[2], Vec3::Y);
}

#[test]
fn skin_whose_inverse_bind_matrices_are_sparse_without_buffer_view() {
    let (mut doc, mut bin) = common::skinned_strip();
    // Replace accessor 4 (the inverse bind matrices) with zeros + sparse: both matrices given.
    let mut b = Builder {
        bin: std::mem::take(&mut bin),
        views: serde_json::from_value(doc["bufferViews"].clone()).unwrap(),
        accessors: serde_json::from_value(doc["accessors"].clone()).unwrap(),
    };
    let idx = b.push_view(&[0u8, 1]);
    let second = Mat4::from_translation(Vec3::new(0., -1., 0.));
    let mats: Vec<u8> = [Mat4::IDENTITY, second]
        .iter()
        .flat_map(|m| m.to_cols_array())
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let val = b.push_view(&mats);
    b.accessors[4] = json!({"componentType": FLOAT, "type": "MAT4", "count": 2,
        "sparse": {"count": 2, "indices": {"bufferView": idx, "componentType": U8},
                   "values": {"bufferView": val}}});
    doc["buffers"][0]["byteLength"] = json!(b.bin.len());
    doc["bufferViews"] = json!(b.views);
    doc["accessors"] = json!(b.accessors);
    let m = load(&doc, &b.bin);
    assert_eq!(m.skins[0].inverse_bind, vec![Mat4::IDENTITY, second]);
    // The same model as with the stored matrices.
    let (doc, bin) = common::skinned_strip();
    assert_eq!(load(&doc, &bin).skins, m.skins);
}

fn set_stride(b: &mut Builder, stride: usize) {
    let last = b.views.len() - 1;
    b.views[last]["byteStride"] = json!(stride);
}

/// POSITION, NORMAL and TEXCOORD_0 of one triangle in the given component types.
fn quantized(pos: (u32, bool), normal: Option<u32>, uv: (u32, bool)) -> (Value, Vec<u8>) {
    fn enc(component: u32, v: &[f32]) -> Vec<u8> {
        v.iter()
            .flat_map(|&x| match component {
                I8 => vec![x as i8 as u8],
                U8 => vec![x as u8],
                I16 => (x as i16).to_le_bytes().to_vec(),
                U16 => (x as u16).to_le_bytes().to_vec(),
                _ => unreachable!(),
            })
            .collect()
    }
    fn padded(component: u32, v: &[f32], per: usize) -> Vec<u8> {
        // Each element padded to 4 bytes (§3.6.2.4 alignment for vertex attributes).
        let size = if matches!(component, I8 | U8) { 1 } else { 2 };
        let stride = (per * size).div_ceil(4) * 4;
        enc(component, v)
            .chunks(per * size)
            .flat_map(|c| {
                let mut c = c.to_vec();
                c.resize(stride, 0);
                c
            })
            .collect()
    }
    let stride = |component: u32, per: usize| {
        let size = if matches!(component, I8 | U8) { 1 } else { 2 };
        (per * size).div_ceil(4) * 4
    };
    let mut b = Builder::default();
    let big = |c: u32| match c {
        I8 => 127.0,
        U8 => 255.0,
        I16 => 32767.0,
        _ => 65535.0,
    };
    let p = big(pos.0);
    let pv = [0., 0., 0., p, 0., 0., 0., p, 0.];
    let pa = b.accessor(&padded(pos.0, &pv, 3), pos.0, "VEC3", 3);
    set_stride(&mut b, stride(pos.0, 3));
    b.accessors[pa]["normalized"] = json!(pos.1);
    b.accessors[pa]["min"] = json!([0, 0, 0]);
    b.accessors[pa]["max"] = json!([p, p, 0]);
    let mut attributes = json!({"POSITION": pa});
    if let Some(n) = normal {
        let z = big(n);
        let na = b.accessor(
            &padded(n, &[0., 0., z, 0., 0., z, 0., 0., -z], 3),
            n,
            "VEC3",
            3,
        );
        set_stride(&mut b, stride(n, 3));
        b.accessors[na]["normalized"] = json!(true);
        attributes["NORMAL"] = json!(na);
    }
    let u = big(uv.0);
    let ua = b.accessor(&padded(uv.0, &[0., 0., u, 0., 0., u], 2), uv.0, "VEC2", 3);
    set_stride(&mut b, stride(uv.0, 2));
    b.accessors[ua]["normalized"] = json!(uv.1);
    attributes["TEXCOORD_0"] = json!(ua);
    let doc = json!({
        "asset": {"version": "2.0"},
        "extensionsUsed": ["KHR_mesh_quantization"],
        "extensionsRequired": ["KHR_mesh_quantization"],
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": attributes}]}],
    });
    finish(doc, b)
}

#[test]
fn khr_mesh_quantization_every_component_type() {
    for ty in [I8, U8, I16, U16] {
        // Normalized: the far vertices decode to exactly 1.
        let (doc, bin) = quantized((ty, true), None, (ty, true));
        let m = load(&doc, &bin);
        assert_eq!(positions(&m), vec![Vec3::ZERO, Vec3::X, Vec3::Y], "{ty}");
        let uvs = &m.meshes[0].primitives[0].mesh.uvs;
        assert_eq!(uvs, &vec![Vec2::ZERO, Vec2::X, Vec2::Y], "{ty}");
        // Not normalized: the integer values themselves.
        let (doc, bin) = quantized((ty, false), None, (ty, false));
        let m = load(&doc, &bin);
        let big = match ty {
            I8 => 127.0,
            U8 => 255.0,
            I16 => 32767.0,
            _ => 65535.0,
        };
        assert_eq!(positions(&m)[1], Vec3::X * big, "{ty}");
        assert_eq!(m.notes.extensions_used, ["KHR_mesh_quantization"]);
        assert!(m.notes.extensions_ignored.is_empty());
    }
    for n in [I8, I16] {
        let (doc, bin) = quantized((U16, true), Some(n), (U16, true));
        let m = load(&doc, &bin);
        let normals = &m.meshes[0].primitives[0].mesh.normals;
        assert_eq!(normals, &vec![Vec3::Z, Vec3::Z, -Vec3::Z], "{n}");
        assert!(m.notes.repairs.is_empty(), "{:?}", m.notes.repairs);
    }
    // -128 (I8) is -1 too (§3.11: max(c / 127, -1)).
    let (doc, mut bin) = quantized((I8, true), None, (U8, true));
    bin[4] = (-128i8) as u8; // vertex 1, x
    assert_eq!(positions(&load(&doc, &bin))[1], -Vec3::X);
}

/// A 2x2 lossless WebP: red, green / blue, white (alpha 255).
fn tiny_webp() -> Vec<u8> {
    let pixels = [
        255u8, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255,
    ];
    let mut out = Vec::new();
    image::codecs::webp::WebPEncoder::new_lossless(&mut out)
        .encode(&pixels, 2, 2, image::ExtendedColorType::Rgba8)
        .unwrap();
    out
}

#[test]
fn ext_texture_webp_image_decodes() {
    let webp = tiny_webp();
    assert_eq!(&webp[..4], b"RIFF");
    let mut b = Builder::default();
    let mut doc = triangle(&mut b);
    let view = b.push_view(&webp);
    doc["extensionsUsed"] = json!(["EXT_texture_webp"]);
    doc["extensionsRequired"] = json!(["EXT_texture_webp"]);
    doc["images"] = json!([{"bufferView": view, "mimeType": "image/webp"}]);
    doc["textures"] = json!([{"extensions": {"EXT_texture_webp": {"source": 0}}}]);
    doc["materials"] = json!([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]);
    doc["meshes"][0]["primitives"][0]["material"] = json!(0);
    let (doc, bin) = finish(doc, b);
    let m = load(&doc, &bin);
    assert_eq!(m.textures[0].image, Some(0));
    let img = &m.images[0];
    assert_eq!((img.width, img.height), (2, 2));
    assert_eq!(&img.rgba8[..8], &[255, 0, 0, 255, 0, 255, 0, 255]);
    assert_eq!(&img.rgba8[12..], &[255, 255, 255, 255]);
    assert!(m.notes.extensions_ignored.is_empty());
}

#[test]
fn khr_texture_transform_is_baked_into_texcoord_0() {
    let mut b = Builder::default();
    let mut doc = triangle(&mut b);
    let uv = b.f32s(&[0., 0., 1., 0., 0., 1.], "VEC2");
    doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = json!(uv);
    doc["meshes"][0]["primitives"][0]["material"] = json!(0);
    doc["extensionsUsed"] = json!(["KHR_texture_transform"]);
    doc["textures"] = json!([{}]);
    let t = json!({"KHR_texture_transform":
        {"offset": [0.5, 0.25], "scale": [2.0, 3.0], "rotation": std::f32::consts::FRAC_PI_2}});
    doc["materials"] = json!([{"pbrMetallicRoughness": {
        "baseColorTexture": {"index": 0, "extensions": t},
        "metallicRoughnessTexture": {"index": 0, "extensions": t}}}]);
    let (doc, bin) = finish(doc, b);
    let m = load(&doc, &bin);
    let got = &m.meshes[0].primitives[0].mesh.uvs;
    // uv' = T R S uv: (1,0) -> S (2,0) -> R (0,2) -> T (0.5, 2.25).
    let want = [
        Vec2::new(0.5, 0.25),
        Vec2::new(0.5, 2.25),
        Vec2::new(-2.5, 0.25),
    ];
    for (g, w) in got.iter().zip(want) {
        assert!((*g - w).length() < 1e-5, "{g} vs {w}");
    }
    assert!(m.notes.extensions_ignored.is_empty());
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);
}

#[test]
fn khr_materials_blocks_load_and_are_listed_as_ignored() {
    let mut b = Builder::default();
    let mut doc = triangle(&mut b);
    let exts = [
        ("KHR_materials_clearcoat", json!({"clearcoatFactor": 1.0})),
        (
            "KHR_materials_sheen",
            json!({"sheenColorFactor": [1, 0, 0]}),
        ),
        ("KHR_materials_specular", json!({"specularFactor": 0.5})),
        (
            "KHR_materials_transmission",
            json!({"transmissionFactor": 1}),
        ),
        ("KHR_materials_volume", json!({"thicknessFactor": 1})),
        ("KHR_materials_iridescence", json!({"iridescenceFactor": 1})),
        (
            "KHR_materials_anisotropy",
            json!({"anisotropyStrength": 0.5}),
        ),
        (
            "KHR_materials_pbrSpecularGlossiness",
            json!({"diffuseFactor": [1, 1, 1, 1], "glossinessFactor": 0.5}),
        ),
        ("KHR_materials_ior", json!({"ior": 1.4})),
        ("KHR_materials_unlit", json!({})),
    ];
    let mut ext = serde_json::Map::new();
    for (name, v) in &exts {
        ext.insert((*name).into(), v.clone());
    }
    doc["materials"] = json!([{"extensions": ext, "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1]}}]);
    doc["meshes"][0]["primitives"][0]["material"] = json!(0);
    // KHR_materials_variants: the root list and a primitive's mappings.
    doc["extensions"] = json!({"KHR_materials_variants": {"variants": [{"name": "a"}]}});
    doc["meshes"][0]["primitives"][0]["extensions"] =
        json!({"KHR_materials_variants": {"mappings": [{"material": 0, "variants": [0]}]}});
    let mut used: Vec<&str> = exts.iter().map(|(n, _)| *n).collect();
    used.push("KHR_materials_variants");
    doc["extensionsUsed"] = json!(used);
    let (doc, bin) = finish(doc, b);
    let m = load(&doc, &bin);
    assert_eq!(m.materials[0].base_color_factor.x, 0.5);
    used.sort();
    assert_eq!(m.notes.extensions_used, used);
    assert_eq!(m.notes.extensions_ignored, used);
}

#[test]
fn khr_animation_pointer_channel_is_dropped_the_rest_plays() {
    let (mut doc, bin) = common::skinned_strip();
    doc["extensionsUsed"] = json!(["KHR_animation_pointer"]);
    doc["animations"][0]["channels"]
        .as_array_mut()
        .unwrap()
        .push(json!({"sampler": 0, "target": {"path": "pointer",
            "extensions": {"KHR_animation_pointer": {"pointer": "/nodes/2/rotation"}}}}));
    let m = load(&doc, &bin);
    assert_eq!(m.clips[0].channels.len(), 1);
    assert_eq!(m.notes.extensions_ignored, ["KHR_animation_pointer"]);
    assert!(
        m.warnings
            .iter()
            .any(|w| w.contains("animations[0].channels[1]") && w.contains("KHR_animation_pointer")),
        "{:?}",
        m.warnings
    );
}

#[test]
fn unknown_light_type_is_dropped_known_ones_kept() {
    let mut b = Builder::default();
    let mut doc = triangle(&mut b);
    doc["extensionsUsed"] = json!(["KHR_lights_punctual"]);
    doc["extensions"] = json!({"KHR_lights_punctual": {"lights": [
        {"type": "area", "intensity": 3.0}, {"type": "point", "intensity": 2.0}]}});
    doc["nodes"] = json!([
        {"mesh": 0, "children": [1, 2]},
        {"extensions": {"KHR_lights_punctual": {"light": 0}}},
        {"extensions": {"KHR_lights_punctual": {"light": 1}}}
    ]);
    let (doc, bin) = finish(doc, b);
    let m = load(&doc, &bin);
    assert_eq!(m.lights.len(), 1);
    assert_eq!(m.lights[0].intensity, 2.0);
    assert_eq!(m.hierarchy.nodes()[1].light, None);
    assert_eq!(m.hierarchy.nodes()[2].light, Some(0));
    assert!(m.warnings.iter().any(|w| w.contains("unknown light type")));
}

#[test]
fn unknown_extension_not_required_is_ignored() {
    let mut b = Builder::default();
    let mut doc = triangle(&mut b);
    doc["extensionsUsed"] = json!(["EXT_pelage_test"]);
    doc["nodes"][0]["extensions"] = json!({"EXT_pelage_test": {"anything": [1, {"x": null}]}});
    doc["asset"]["extensions"] = json!({"EXT_undeclared": {}});
    let (doc, bin) = finish(doc, b);
    let m = load(&doc, &bin);
    assert_eq!(
        m.notes.extensions_used,
        ["EXT_pelage_test", "EXT_undeclared"]
    );
    assert_eq!(
        m.notes.extensions_ignored,
        ["EXT_pelage_test", "EXT_undeclared"]
    );
    assert_eq!(
        m.notes.repairs,
        ["mesh 0 primitive 0: no NORMAL; computed from the faces"]
    );
}

#[test]
fn skin_listing_its_own_mesh_node_as_a_joint_poses_finitely() {
    // Node 3 holds the skinned mesh and is also a joint of its own skin: no cycle (a skinned
    // node's transform is not applied to its vertices), so it is valid and poses.
    let (mut doc, bin) = common::skinned_strip();
    doc["skins"][0]["joints"] = json!([1, 3]);
    let m = load(&doc, &bin);
    let pose = m.pose(Some(0), 0.7);
    let mats = m.evaluate(&pose);
    for v in m.pose_node(3, &mats) {
        assert!(v.positions.iter().all(|p| p.is_finite()));
    }
}

/// A quad's four corners with normals (so that no "computed normals" repair joins the list).
fn quad(b: &mut Builder) -> Value {
    let pos = b.f32s(&[0., 0., 0., 1., 0., 0., 0., 1., 0., 1., 1., 0.], "VEC3");
    let nrm = b.f32s(&[0., 0., 1., 0., 0., 1., 0., 0., 1., 0., 0., 1.], "VEC3");
    json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": pos, "NORMAL": nrm}}]}],
    })
}

#[test]
fn primitive_restart_values_are_strip_breaks_or_dropped_and_said() {
    // A strip 0 1 2, restart, 1 2 3 (u16 0xFFFF, past the four vertices): two triangles.
    let mut b = Builder::default();
    let mut doc = quad(&mut b);
    let idx = b.u16s(&[0, 1, 2, 0xFFFF, 1, 3, 2], "SCALAR");
    doc["meshes"][0]["primitives"][0]["indices"] = json!(idx);
    doc["meshes"][0]["primitives"][0]["mode"] = json!(5);
    let (doc, bin) = finish(doc, b);
    let m = load(&doc, &bin);
    assert_eq!(m.meshes[0].primitives[0].mesh.indices, [0, 1, 2, 1, 3, 2]);
    assert_eq!(
        m.notes.repairs,
        [
            "mesh 0 primitive 0 indices: 1 primitive-restart values (0xffff, which glTF does not \
          allow); read as breaks between strips"
        ]
    );
    // In a list, the triangle holding it is dropped.
    let mut b = Builder::default();
    let mut doc = quad(&mut b);
    let idx = b.u8s(&[0, 1, 2, 1, 0xFF, 2, 1, 3, 2], "SCALAR");
    doc["meshes"][0]["primitives"][0]["indices"] = json!(idx);
    let (doc, bin) = finish(doc, b);
    let m = load(&doc, &bin);
    assert_eq!(m.meshes[0].primitives[0].mesh.indices, [0, 1, 2, 1, 3, 2]);
    assert!(
        m.notes.repairs[0].contains("the triangles holding them dropped"),
        "{:?}",
        m.notes.repairs
    );
}

#[test]
fn degenerate_triangles_are_dropped_and_said() {
    let mut b = Builder::default();
    let mut doc = quad(&mut b);
    let idx = b.u16s(&[0, 1, 2, 1, 1, 3, 2, 3, 2, 1, 3, 2], "SCALAR");
    doc["meshes"][0]["primitives"][0]["indices"] = json!(idx);
    let (doc, bin) = finish(doc, b);
    let m = load(&doc, &bin);
    assert_eq!(m.meshes[0].primitives[0].mesh.indices, [0, 1, 2, 1, 3, 2]);
    assert_eq!(
        m.notes.repairs,
        ["mesh 0 primitive 0 indices: 2 degenerate triangles (a vertex named twice) dropped"]
    );
}

#[test]
fn colours_out_of_range_are_clamped_and_said() {
    let mut b = Builder::default();
    let mut doc = quad(&mut b);
    let col = b.f32s(
        &[
            0.5, 0.5, 0.5, 1.0, 2.0, 0.5, 0.5, 1.0, 0.5, -0.25, 0.5, 1.0, 0.5, 0.5, 0.5, 1.5,
        ],
        "VEC4",
    );
    doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = json!(col);
    let (doc, bin) = finish(doc, b);
    let m = load(&doc, &bin);
    let c = &m.meshes[0].primitives[0].mesh.colors;
    assert_eq!(c[1].x, 1.0);
    assert_eq!(c[2].y, 0.0);
    assert_eq!(c[3].w, 1.0);
    assert_eq!(c[0], Vec4::new(0.5, 0.5, 0.5, 1.0));
    assert_eq!(
        m.notes.repairs,
        ["mesh 0 primitive 0 COLOR_0: 3 colours were outside 0..1; clamped"]
    );
}

#[test]
fn normals_not_unit_length_are_normalised_and_said() {
    let mut b = Builder::default();
    let pos = b.f32s(&[0., 0., 0., 1., 0., 0., 0., 1., 0.], "VEC3");
    let nrm = b.f32s(&[0., 0., 2., 0., 0., 1., 0., 0., 0.5], "VEC3");
    let doc = json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": pos, "NORMAL": nrm}}]}],
    });
    let (doc, bin) = finish(doc, b);
    let m = load(&doc, &bin);
    assert!(
        m.meshes[0].primitives[0]
            .mesh
            .normals
            .iter()
            .all(|n| (n.length() - 1.0).abs() < 1e-6)
    );
    assert_eq!(
        m.notes.repairs,
        ["mesh 0 primitive 0 NORMAL: 2 normals were not unit length; normalised"]
    );
}
