//! pelage-render: the wgpu renderer.
//!
//! One [`Renderer`] draws a [`Scene`](frame::FrameScene) into either an offscreen texture (read
//! back as RGBA8 for PNG files and golden tests) or a window surface; only the target differs.
//! The frame function in `renderer.rs` reads top to bottom as the pass order. The fur passes
//! are also usable on their own, inside a render pass another program owns: see
//! [`FurRenderer`]. GPU-free data (meshes, cameras, fur parameters) comes from pelage-core;
//! nothing here reads files.

#![warn(missing_docs)]

pub mod context;
pub mod error;
pub mod frame;
pub mod frame_context;
pub mod fur;
pub mod fur_renderer;
pub mod gpu_mesh;
pub mod herd;
pub mod hooks;
pub mod layouts;
pub mod legacy;
pub mod material;
pub mod model;
pub mod object_slots;
pub mod passes;
pub mod profile;
pub mod readback;
pub mod renderer;
pub mod shaders;
pub mod stage;
pub mod target;
pub mod uniforms;

pub use context::{AdapterChoice, GpuContext};
pub use error::RenderError;
pub use frame::{FrameScene, SceneObject};
pub use fur::{FurDesc, FurGeometry, GpuFur, GpuFurTextures};
pub use fur_renderer::{FurDraws, FurInstance, FurRenderer, FurShadow, FurView};
pub use gpu_mesh::{GpuMesh, GpuVertex};
pub use herd::{GpuHerd, HerdStats, HerdVariant};
pub use legacy::LegacyRenderer;
pub use material::{GpuMaterial, ImageRef, MaterialDesc, MaterialMaps, SpecularModel};
pub use model::{GpuModel, material_of, posed_bounds};
pub use passes::dynamics::GpuFurSim;
pub use passes::lines::LineVertex;
pub use passes::probe::FillProbe;
pub use passes::skin::GpuSkin;
pub use pelage_core::scene_graph::FrameStats;
pub use profile::{FrameProfile, ProfileSupport};
pub use renderer::{Renderer, RendererSettings, TargetViews};
pub use stage::Stage;
pub use target::{
    COLOR_FORMAT, DEPTH_FORMAT, OffscreenTarget, SAMPLE_COUNT, TargetFormat, check_size,
};
