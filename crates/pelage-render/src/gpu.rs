//! Layer 0, GPU basics: the device and adapter choice, errors, read-back, render targets, the
//! uniform structs, the bind-group layouts every pipeline shares, samplers and stand-in
//! textures, pipeline helpers and the WGSL sources. Imports no other layer.

pub mod context;
pub mod error;
pub mod layouts;
pub mod pipelines;
pub mod readback;
pub mod samplers;
pub mod shaders;
pub mod target;
pub mod uniforms;
