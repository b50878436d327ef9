//! Layer 2, the frame description: what one frame draws ([`scene::FrameScene`]), the fur it
//! draws and how ([`draws::FurDraws`], [`draws::FurView`]), what the passes read while they
//! record ([`context::FrameContext`]), and the hooks that observe a frame with their profile
//! ([`hooks::FrameHooks`], [`profile::Profiler`]). Imports only the layers below.

pub mod context;
pub mod draws;
pub mod hooks;
pub mod profile;
pub mod scene;
