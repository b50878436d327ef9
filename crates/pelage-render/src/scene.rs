//! Layer 6, conveniences over the renderer: a glTF model on the GPU ([`model::GpuModel`]), dressed
//! with a fur preset ([`dress`]), herds of creatures ([`herd::GpuHerd`]), and a subject's
//! surroundings ([`stage::Stage`]).

pub mod dress;
pub mod herd;
pub mod model;
pub mod stage;
