//! pelage-render: the wgpu renderer.
//!
//! One [`Renderer`] draws a [`FrameScene`] into either an offscreen texture (read back as RGBA8
//! for PNG files and golden tests) or a window surface; only the target differs. The frame
//! function in `renderer.rs` reads top to bottom as the pass order. The fur is also usable on
//! its own, inside a render pass another program owns: see [`FurRenderer`]. GPU-free data
//! (meshes, cameras, fur parameters) comes from pelage-core; nothing here reads files.
//!
//! The modules are layers, each importing only the ones above it in this list (a test,
//! `tests/layers.rs`, fails on an import that goes the other way):
//!
//! 1. `gpu`: device, errors, read-back, targets, uniforms, shared layouts, samplers,
//!    pipeline helpers, shaders;
//! 2. `resources`: meshes, materials, lines, skinning, fur and strands, simulation state;
//! 3. `frame`: the frame description (scene, fur draws, frame context, hooks and profile);
//! 4. `passes`: the scene passes (skinning, dynamics, shadow, opaque, lines, probe);
//! 5. `fur`: one module per fur technique (shells, fins, strands, ray march, deep opacity)
//!    behind [`FurRenderer`];
//! 6. `renderer`: [`Renderer`] (the frame function) and the 2002 path, [`LegacyRenderer`];
//! 7. `scene`: conveniences: [`GpuModel`] and [`dress`](GpuModel::dress), [`GpuHerd`], [`Stage`].
//!
//! The layers are private; what a program uses is re-exported here.

#![warn(missing_docs)]
// The layers are private modules; docs link into them for readers of the source.
#![allow(rustdoc::private_intra_doc_links)]

pub(crate) mod frame;
pub(crate) mod fur;
pub(crate) mod gpu;
pub(crate) mod passes;
pub(crate) mod renderer;
pub(crate) mod resources;
pub(crate) mod scene;

pub use frame::draws::{FurDraws, FurInstance, FurShadow, FurView, fur_pixels, uv_per_world};
pub use frame::hooks::{FrameHooks, FrameProfile, NoHooks};
pub use frame::profile::ProfileSupport;
pub use frame::scene::{DEFAULT_GROUND, DEFAULT_SKY, FrameScene, FurToggles, SceneObject};
pub use fur::FurRenderer;
pub use fur::deep_opacity::support as deep_opacity_support;
pub use gpu::context::{
    AdapterChoice, GpuContext, ResourceCounts, instance_descriptor, rank_adapters, ranked_adapters,
};
pub use gpu::error::RenderError;
pub use gpu::readback::read_buffer;
pub use gpu::shaders;
pub use gpu::target::{
    COLOR_FORMAT, DEPTH_FORMAT, FrameBuffers, OffscreenTarget, SAMPLE_COUNT, TargetFormat,
    TargetViews, check_size, target_texture,
};
pub use gpu::uniforms::MAX_LAMPS;
pub use passes::dynamics::DynamicsPass;
pub use passes::probe::FillProbe;
pub use passes::skin::SkinPass;
pub use pelage_core::scene_graph::FrameStats;
pub use renderer::legacy::LegacyRenderer;
pub use renderer::{Renderer, RendererSettings};
pub use resources::fur::{FurDesc, FurGeometry, GpuFur, GpuFurTextures};
pub use resources::lines::LineVertex;
pub use resources::material::{GpuMaterial, ImageRef, MaterialDesc, MaterialMaps, SpecularModel};
pub use resources::mesh::{GpuMesh, GpuVertex};
pub use resources::sim::GpuFurSim;
pub use resources::skin::GpuSkin;
pub use resources::strands::GpuStrands;
pub use scene::dress::{Coat, DressError, units_per_metre};
pub use scene::herd::{GpuHerd, HerdStats, HerdVariant};
pub use scene::model::{GpuModel, base_color_image, material_of, posed_bounds};
pub use scene::stage::Stage;

/// The structs the GPU reads, byte for byte as WGSL declares them: exposed so that tests (and a
/// host writing its own shaders) can check their sizes and offsets against the WGSL.
pub mod gpu_types {
    pub use crate::gpu::uniforms::*;
    pub use crate::resources::mesh::{GpuAttributes, GpuVertex};
    pub use crate::resources::skin::{GpuInfluence, SkinParams};
    pub use crate::resources::strands::GpuStrandRoot;
}
