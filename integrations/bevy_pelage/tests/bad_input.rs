//! Bad input never panics the plugin: a preset that does not parse, a mesh without normals or
//! of another topology, a file that carries no fur, and a mesh that changes under its fur each
//! end as a named problem in `FurPrepared` (and Bevy's log), the app running on. Bevy runs
//! without a GPU here: these are the plugin's main-world steps.

mod common;

use bevy::asset::RenderAssetUsages;
use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;
use bevy_pelage::{Fur, FurPrepared};

fn spawn(app: &mut App, mesh: Mesh, fur: Fur) -> Entity {
    let handle = app.world_mut().resource_mut::<Assets<Mesh>>().add(mesh);
    app.world_mut()
        .spawn((Mesh3d(handle), Transform::default(), fur))
        .id()
}

/// The problem of `e`'s fur after a few frames (`Ok(())` when ready).
fn status(app: &mut App, e: Entity) -> Result<(), String> {
    for _ in 0..5 {
        app.update();
    }
    match app.world().resource::<FurPrepared>().get(e) {
        Some(Ok(_)) => Ok(()),
        Some(Err(why)) => Err(why.to_owned()),
        None => panic!("entity {e} was never prepared"),
    }
}

fn without_normals() -> Mesh {
    let mut m = Mesh::new(PrimitiveTopology::TriangleList, RenderAssetUsages::all());
    m.insert_attribute(
        Mesh::ATTRIBUTE_POSITION,
        vec![[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
    );
    m.insert_indices(Indices::U32(vec![0, 1, 2]));
    m
}

#[test]
fn bad_fur_and_bad_meshes_are_named_problems_not_panics() {
    let dir = tempfile::tempdir().unwrap();
    let mut app = common::app_without_gpu(dir.path());
    let sphere = || Sphere::new(1.0).mesh().ico(2).unwrap();

    let ok = spawn(&mut app, sphere(), Fur::preset("sphere"));
    assert_eq!(status(&mut app, ok), Ok(()));

    let no_preset = spawn(&mut app, sphere(), Fur::preset("no-such-preset"));
    let why = status(&mut app, no_preset).unwrap_err();
    assert!(why.contains("no-such-preset"), "{why}");

    let broken = dir.path().join("broken.toml");
    std::fs::write(&broken, "[look\nshells = 'many'").unwrap();
    let bad_toml = spawn(
        &mut app,
        sphere(),
        Fur::preset(broken.display().to_string()),
    );
    let why = status(&mut app, bad_toml).unwrap_err();
    assert!(why.contains("broken.toml"), "{why}");

    let flat = spawn(&mut app, without_normals(), Fur::preset("sphere"));
    let why = status(&mut app, flat).unwrap_err();
    assert!(why.contains("no normals"), "{why}");

    let mut lines = Mesh::new(PrimitiveTopology::LineList, RenderAssetUsages::all());
    lines.insert_attribute(Mesh::ATTRIBUTE_POSITION, vec![[0.0f32; 3], [1.0, 0.0, 0.0]]);
    lines.insert_attribute(Mesh::ATTRIBUTE_NORMAL, vec![[0.0f32, 1.0, 0.0]; 2]);
    let lines = spawn(&mut app, lines, Fur::preset("sphere"));
    let why = status(&mut app, lines).unwrap_err();
    assert!(why.contains("not a triangle list"), "{why}");

    let glb = dir.path().join("bare.glb");
    std::fs::write(&glb, b"not a glb at all").unwrap();
    let not_glb = spawn(&mut app, sphere(), Fur::carried_by(&glb));
    let why = status(&mut app, not_glb).unwrap_err();
    assert!(why.contains("bare.glb"), "{why}");

    // The mesh under a fur changes: to one without normals (a problem), then edited in place
    // to have them again (fur once more).
    let handle = app
        .world_mut()
        .resource_mut::<Assets<Mesh>>()
        .add(without_normals());
    app.world_mut()
        .entity_mut(ok)
        .insert(Mesh3d(handle.clone()));
    let why = status(&mut app, ok).unwrap_err();
    assert!(why.contains("no normals"), "{why}");
    {
        let mut meshes = app.world_mut().resource_mut::<Assets<Mesh>>();
        let mut m = meshes.get_mut(&handle).unwrap();
        m.insert_attribute(Mesh::ATTRIBUTE_NORMAL, vec![[0.0f32, 0.0, 1.0]; 3]);
    }
    assert_eq!(status(&mut app, ok), Ok(()));

    // An entity that leaves takes its fur with it.
    app.world_mut().entity_mut(flat).despawn();
    app.update();
    assert!(app.world().resource::<FurPrepared>().get(flat).is_none());
}
