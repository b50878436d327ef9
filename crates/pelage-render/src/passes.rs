//! Layer 3, the scene passes, one struct per pass owning its pipeline (new / record): compute
//! skinning, the fur simulation, the light's shadow maps, opaque surfaces, overlay lines, and
//! the fill-rate probe. The fur's own passes are [`crate::fur`]. The frame function in
//! `renderer/mod.rs` calls them in pass order.

pub mod dynamics;
pub mod lines;
pub mod mesh;
pub mod probe;
pub mod shadow;
pub mod skin;
