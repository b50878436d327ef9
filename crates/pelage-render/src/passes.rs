//! One struct per pass, owning its pipeline: new / record. The frame function in
//! `renderer.rs` calls them in pass order.

pub mod deep_opacity;
pub mod dynamics;
pub mod fur;
pub mod lines;
pub mod mesh;
pub mod probe;
pub mod raymarch;
pub mod shadow;
pub mod skin;
pub mod strands;
