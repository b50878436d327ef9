//! Import of the Khronos sample models: counts match the assets' README, the importer keeps
//! what the spec says to keep, and the models load with no repair beyond computed normals.
//! The models live beside the checkout, not in it (`PELAGE_GLTF_ASSETS`, else
//! `../shared/assets/gltf`): run by libtest-mimic (`harness = false`) so that without them
//! these tests are reported as ignored with the folder named, and with `CI=true` as failed.

mod common;

use pelage_asset::gltf::{ImportOptions, TangentPolicy, import};

fn main() -> std::process::ExitCode {
    let tests: &[(&str, fn())] = &[
        (
            "sample_models_match_their_documented_counts",
            sample_models_match_their_documented_counts,
        ),
        ("clip_durations_and_names", clip_durations_and_names),
        (
            "suzanne_materials_textures_and_tangents",
            suzanne_materials_textures_and_tangents,
        ),
        (
            "cesium_man_embedded_jpeg_decodes",
            cesium_man_embedded_jpeg_decodes,
        ),
        (
            "sample_models_record_no_repairs_beyond_computed_normals",
            sample_models_record_no_repairs_beyond_computed_normals,
        ),
    ];
    let missing = common::sample_models_missing();
    let trials = (tests.iter())
        .map(|&(name, run)| {
            let missing = missing.clone();
            libtest_mimic::Trial::ignorable_test(name, move || match missing {
                Some(why) if common::in_ci() => {
                    Err(format!("CI is set, so a missing requirement fails the test: {why}").into())
                }
                Some(why) => Ok(libtest_mimic::Completion::ignored_with(why)),
                None => {
                    run();
                    Ok(libtest_mimic::Completion::Completed)
                }
            })
        })
        .collect();
    libtest_mimic::run(&libtest_mimic::Arguments::from_args(), trials).exit_code()
}

fn load(rel: &str) -> pelage_core::model::Model {
    let path = common::assets_dir().join(rel);
    import(&path, &ImportOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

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

fn cesium_man_embedded_jpeg_decodes() {
    let m = load("CesiumMan/CesiumMan.glb");
    assert_eq!(m.images.len(), 1);
    assert!(
        m.images[0].width > 0
            && m.images[0].rgba8.len() == (m.images[0].width * m.images[0].height * 4) as usize
    );
}

fn sample_models_record_no_repairs_beyond_computed_normals() {
    for file in [
        "Fox/Fox.glb",
        "CesiumMan/CesiumMan.glb",
        "SimpleSkin/SimpleSkin.gltf",
    ] {
        let path = common::assets_dir().join(file);
        let m = import(&path, &ImportOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        for r in &m.notes.repairs {
            assert!(r.contains("computed from the faces"), "{file}: {r}");
        }
    }
}
