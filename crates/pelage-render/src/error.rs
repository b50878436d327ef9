//! Errors of the renderer. Device loss and uncaptured wgpu errors are collected by the
//! [`GpuContext`](crate::GpuContext) and surface here, never silently ignored.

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
    NoAdapter { tried: String },
    #[error("could not open a device on adapter '{adapter}': {message}")]
    RequestDevice { adapter: String, message: String },
    /// wgpu reported validation or out-of-memory errors outside any error scope.
    #[error("wgpu error: {0}")]
    Gpu(String),
    #[error("the GPU device was lost: {0}")]
    DeviceLost(String),
    #[error("reading the rendered image back failed: {0}")]
    Readback(String),
    #[error("invalid target size {width}x{height}: each side must be 1..={max} (the adapter's largest texture)")]
    TargetSize { width: u32, height: u32, max: u32 },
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
        /// The most allowed ([`crate::target::MAX_TARGET_BYTES`]).
        limit: u64,
    },
    /// A window surface could not be configured or acquired.
    #[error("window surface: {0}")]
    Surface(String),
    /// Buffers or a mesh handed to the fur passes do not fit together.
    #[error("fur geometry: {0}")]
    Geometry(String),
}
