//! Bevy's animation of the Khronos Fox, posed through the plugin's skinning, lands where
//! pelage's own glTF animation and skinning put it: within 1e-4 of the model's size at every
//! vertex, at several times of the walk. Bevy runs without a GPU here (no render backend): the
//! scene loads, the animation player poses it, and the plugin rebuilds the joint matrices from
//! `SkinnedMesh` and the joints' global transforms, as it does each frame before drawing.

mod common;

use std::time::Duration;

use bevy::prelude::*;
use bevy_pelage::{Fur, FurFrame, skinning};
use common::fox;

#[derive(Resource)]
struct Clip(Handle<AnimationGraph>, AnimationNodeIndex, f32);

fn seek(
    mut commands: Commands,
    clip: Res<Clip>,
    mut players: Query<(Entity, &mut AnimationPlayer), Added<AnimationPlayer>>,
) {
    for (e, mut player) in &mut players {
        player.play(clip.1).seek_to(clip.2).pause();
        commands
            .entity(e)
            .insert(AnimationGraphHandle(clip.0.clone()));
    }
}

/// The Fox's world-space vertex positions as Bevy poses it at `time` s of clip `clip`.
fn bevy_pose(clip: usize, time: f32) -> Vec<glam::Vec3> {
    let path = fox();
    assert!(
        path.is_file(),
        "{}: the shared Fox is missing (PELAGE_GLTF_ASSETS)",
        path.display()
    );
    let mut app = common::app_without_gpu(path.parent().unwrap());
    app.add_systems(Update, seek);
    let file = "Fox.glb";
    let (graph, node) = AnimationGraph::from_clip(
        app.world()
            .resource::<AssetServer>()
            .load(GltfAssetLabel::Animation(clip).from_asset(file)),
    );
    let graph = app
        .world_mut()
        .resource_mut::<Assets<AnimationGraph>>()
        .add(graph);
    app.insert_resource(Clip(graph, node, time));
    let scene = app
        .world()
        .resource::<AssetServer>()
        .load(GltfAssetLabel::Scene(0).from_asset(file));
    app.world_mut()
        .spawn((WorldAssetRoot(scene), Fur::preset("fox")));
    for _ in 0..400 {
        app.update();
        let frame = app.world().resource::<FurFrame>();
        if let Some(item) = frame.items.first() {
            // One more frame: the paused player has applied its seek.
            let posed = skinning::skin_positions(&item.fur.mesh, &item.joints);
            if frame.ticks_posed >= 3 {
                return posed;
            }
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let world = app.world_mut();
    let meshes = world.query::<&Mesh3d>().iter(world).count();
    let skins = world
        .query::<&bevy::mesh::skinning::SkinnedMesh>()
        .iter(world)
        .count();
    let players = world.query::<&AnimationPlayer>().iter(world).count();
    let loaded = world.resource::<Assets<Mesh>>().len();
    panic!(
        "the Fox never came up posed in Bevy: {meshes} meshes, {skins} skins, {players} players, {loaded} mesh assets"
    );
}

/// The same, through pelage's importer, animation and skinning (`clip` `None`: at rest), and
/// the model's rest diagonal.
fn pelage_pose(clip: Option<usize>, time: f32) -> (Vec<glam::Vec3>, f32) {
    let model = pelage_asset::gltf::import(&fox(), &Default::default()).unwrap();
    let m = model.evaluate(&model.pose(clip, time));
    let node = (model.drawn_nodes().into_iter())
        .find(|&n| model.hierarchy.nodes()[n].skin.is_some())
        .unwrap();
    let n = &model.hierarchy.nodes()[node];
    let mesh = &model.meshes[n.mesh.unwrap()].primitives[0].mesh;
    let mut out = pelage_core::skinning::SkinnedVertices::default();
    pelage_core::skinning::skin(mesh, &m.joints[n.skin.unwrap()], &mut out);
    let rest = pelage_core::model::posed_bounds(&model, &model.pose(None, 0.0)).diagonal();
    (out.positions, rest)
}

#[test]
fn bevy_animation_through_the_plugin_skins_as_pelage_does() {
    // Clip 2 is the Fox's walk; 0 its run.
    for (clip, time) in [(2usize, 0.0f32), (2, 0.3), (0, 0.55)] {
        let b = bevy_pose(clip, time);
        let (p, size) = pelage_pose(Some(clip), time);
        assert_eq!(b.len(), p.len(), "vertex counts");
        let worst = (b.iter().zip(&p))
            .map(|(a, c)| a.distance(*c))
            .fold(0.0f32, f32::max);
        println!(
            "clip {clip} at {time} s: worst vertex {worst:.3e} of a {size:.1} diagonal ({:.2e})",
            worst / size
        );
        assert!(
            worst <= 1e-4 * size,
            "clip {clip} at {time}: {worst} against {size}"
        );
        // And the pose is not the rest pose: the clip moved the Fox.
        let (rest, _) = pelage_pose(None, 0.0);
        let moved = (b.iter().zip(&rest))
            .map(|(a, c)| a.distance(*c))
            .fold(0.0f32, f32::max);
        assert!(
            moved > 0.02 * size,
            "clip {clip} at {time}: moved only {moved}"
        );
    }
}
