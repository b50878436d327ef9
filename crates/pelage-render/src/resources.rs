//! Layer 1, per-object GPU resources: meshes, materials, overlay lines, skinning state, fur
//! (textures, geometry, strands) and the fur simulation's state, and the per-frame object
//! uniform slots. Imports only [`crate::gpu`].

pub mod fur;
pub mod groom;
pub mod lines;
pub mod material;
pub mod mesh;
pub mod object_slots;
pub mod sim;
pub mod skin;
pub mod strands;
