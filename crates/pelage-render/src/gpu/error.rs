//! Errors of the renderer. Device loss and uncaptured wgpu errors are collected by the
//! [`GpuContext`](crate::gpu::context::GpuContext) and surface here, never silently ignored.

/// Everything that can go wrong while rendering.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No adapter matched; `tried` lists the backends asked for and what was seen.
    #[error(
        "no usable GPU adapter ({tried}).\n\
         pelage needs a Vulkan, Metal, DX12 or OpenGL driver. On a machine without a GPU, install \
         a software driver: on Debian/Ubuntu `apt-get install mesa-vulkan-drivers` (lavapipe, \
         Vulkan) or `libegl-mesa0 libgl1-mesa-dri` (llvmpipe, GL). WGPU_BACKEND and \
         WGPU_ADAPTER_NAME select among adapters; `pelage adapters` lists them."
    )]
    NoAdapter {
        /// The backends asked for and the adapters seen, in words.
        tried: String,
    },
    /// An adapter was chosen but opening a device on it failed.
    #[error("could not open a device on adapter '{adapter}': {message}")]
    RequestDevice {
        /// Name of the adapter.
        adapter: String,
        /// The error wgpu gave.
        message: String,
    },
    /// wgpu reported validation or out-of-memory errors outside any error scope.
    #[error("wgpu error: {0}")]
    Gpu(String),
    /// The device was lost (driver reset, removal) or waiting on it failed; the context is no
    /// longer usable.
    #[error("the GPU device was lost: {0}")]
    DeviceLost(String),
    /// Mapping a buffer for reading back to the CPU failed.
    #[error("reading the rendered image back failed: {0}")]
    Readback(String),
    /// A render target was asked for with a zero or too large side.
    #[error(
        "invalid target size {width}x{height}: each side must be 1..={max} (the adapter's largest texture)"
    )]
    TargetSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// Largest side accepted: [`MAX_TARGET_SIDE`](crate::gpu::target::MAX_TARGET_SIDE) or the
        /// device's 2D texture limit, whichever is smaller.
        max: u32,
    },
    /// A target whose attachments would take more memory than pelage allows one frame.
    #[error(
        "target size {width}x{height} needs {} MiB of attachments (4x MSAA colour and depth), more than the {} MiB limit",
        bytes >> 20,
        limit >> 20
    )]
    TargetMemory {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// What the attachments would take.
        bytes: u64,
        /// The most allowed ([`crate::gpu::target::MAX_TARGET_BYTES`]).
        limit: u64,
    },
    /// A window surface could not be configured or acquired.
    #[error("window surface: {0}")]
    Surface(String),
    /// Buffers or a mesh handed to the fur passes do not fit together.
    #[error("fur geometry: {0}")]
    Geometry(String),
}
