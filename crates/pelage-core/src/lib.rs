//! pelage-core: everything in pelage that needs no GPU, no file format and no window.
//!
//! It owns the plain CPU types (meshes, cameras, lights, skeletons, clips, fur parameters) and
//! the algorithms that act on them (procedural meshes, animation sampling, reference skinning,
//! the fur particle system and its voxel bake). It must not depend on wgpu, gltf, image or
//! winit: the renderer and the asset loaders depend on it, never the other way round.

#![warn(missing_docs)]

pub mod animation;
pub mod camera;
pub mod creature;
pub mod dynamics;
pub mod edges;
pub mod field_table;
pub mod fur;
pub mod fur_look;
pub mod groom;
pub mod groom_pick;
pub mod guides;
pub mod hair_lighting;
pub mod herd;
pub mod material;
pub mod mesh;
pub mod model;
pub mod orbit;
pub mod procedural;
pub mod scene;
pub mod scene_graph;
pub mod skeleton;
pub mod skinning;
pub mod street;
pub mod tangents;
pub mod transform;
