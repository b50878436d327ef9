//! Render targets. Every frame draws into 4x multisampled colour and depth buffers
//! ([`FrameBuffers`]) and resolves into a single-sample view: an offscreen texture that can be
//! read back ([`OffscreenTarget`]) or a window surface's current texture. The passes never know
//! which.

use crate::gpu::context::GpuContext;
use crate::gpu::error::RenderError;

/// The offscreen colour format: sRGB-encoded 8-bit RGBA, so shaders write linear values and the
/// stored bytes are display-ready (what a PNG expects).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// The frame's depth format: 32-bit float, WebGPU depth 0..1, cleared to 1.0 (far) and tested
/// with `Less`.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// MSAA sample count: 4 is the one count every WebGPU adapter supports beside 1.
pub const SAMPLE_COUNT: u32 = 4;

/// The attachments a pipeline draws into: colour format, depth format and sample count. pelage's
/// own frames use [`TargetFormat::new`] (4x MSAA, `Depth32Float`); a host program embedding the
/// fur passes gives its own (see [`crate::fur::FurRenderer`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TargetFormat {
    /// Format of the colour attachment (the multisampled one when `samples` > 1).
    pub color: wgpu::TextureFormat,
    /// Format of the depth attachment; the fur tests depth against it and never writes it
    /// (except with alpha-to-coverage).
    pub depth: wgpu::TextureFormat,
    /// MSAA sample count of both attachments (1 or 4 on every WebGPU adapter).
    pub samples: u32,
    /// The host's depth runs the other way: 1 at the near plane, 0 far (reversed Z, as Bevy
    /// and many engines keep it: cleared to 0, tested with `Greater`). The fur then tests with
    /// `Greater` ([`TargetFormat::nearer`]) and its own depth targets (the ray march's exits)
    /// follow the host's projection.
    pub reversed_depth: bool,
}

impl TargetFormat {
    /// pelage's frame: `color` with [`DEPTH_FORMAT`] and [`SAMPLE_COUNT`] samples.
    pub fn new(color: wgpu::TextureFormat) -> TargetFormat {
        TargetFormat {
            color,
            depth: DEPTH_FORMAT,
            samples: SAMPLE_COUNT,
            reversed_depth: false,
        }
    }

    /// The depth test that passes a fragment nearer than what is drawn: `Less`, or `Greater`
    /// with [`TargetFormat::reversed_depth`].
    pub fn nearer(&self) -> wgpu::CompareFunction {
        if self.reversed_depth {
            wgpu::CompareFunction::Greater
        } else {
            wgpu::CompareFunction::Less
        }
    }

    /// The depth a cleared depth buffer holds: 1 (far), or 0 with reversed depth.
    pub fn far_depth(&self) -> f32 {
        if self.reversed_depth { 0.0 } else { 1.0 }
    }

    /// Depth state of a pipeline drawing into this target's depth buffer.
    pub fn depth_state(
        &self,
        write: bool,
        compare: wgpu::CompareFunction,
    ) -> Option<wgpu::DepthStencilState> {
        Some(wgpu::DepthStencilState {
            format: self.depth,
            depth_write_enabled: Some(write),
            depth_compare: Some(compare),
            stencil: Default::default(),
            bias: Default::default(),
        })
    }

    /// Multisample state of a pipeline drawing into this target. Alpha-to-coverage needs more
    /// than one sample and is left off otherwise.
    pub fn multisample(&self, alpha_to_coverage: bool) -> wgpu::MultisampleState {
        wgpu::MultisampleState {
            count: self.samples,
            alpha_to_coverage_enabled: alpha_to_coverage && self.samples > 1,
            ..Default::default()
        }
    }
}

/// Largest side accepted for a target; also bounded by the device's 2D texture limit.
pub const MAX_TARGET_SIDE: u32 = 16384;

/// Multisampled colour and depth attachments of one size and format.
#[derive(Debug)]
pub struct FrameBuffers {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Colour format of the multisampled attachment (and of the view it resolves into).
    pub format: wgpu::TextureFormat,
    /// View of the [`SAMPLE_COUNT`]-sample colour attachment.
    pub msaa_view: wgpu::TextureView,
    /// View of the [`SAMPLE_COUNT`]-sample [`DEPTH_FORMAT`] attachment.
    pub depth_view: wgpu::TextureView,
}

/// Checks a requested size against [`MAX_TARGET_SIDE`] and the device limit.
pub fn check_size(ctx: &GpuContext, width: u32, height: u32) -> Result<(), RenderError> {
    let max = MAX_TARGET_SIDE.min(ctx.device.limits().max_texture_dimension_2d);
    if width == 0 || height == 0 || width > max || height > max {
        return Err(RenderError::TargetSize { width, height, max });
    }
    let bytes = target_bytes(width, height);
    if bytes > MAX_TARGET_BYTES {
        return Err(RenderError::TargetMemory {
            width,
            height,
            bytes,
            limit: MAX_TARGET_BYTES,
        });
    }
    Ok(())
}

/// Most GPU memory one frame's attachments may take: 1 GiB (a 4x MSAA 8K frame is 0.9 GiB).
/// Past it a size is refused before anything is allocated, instead of failing inside the driver.
pub const MAX_TARGET_BYTES: u64 = 1 << 30;

/// Bytes of a target's attachments: 4x multisampled RGBA8 colour and 32-bit depth, and the
/// single-sample resolve.
pub fn target_bytes(width: u32, height: u32) -> u64 {
    let pixels = width as u64 * height as u64;
    pixels * (SAMPLE_COUNT as u64 * (4 + 4) + 4)
}

/// A 2D texture of one mip level: what every target here is made of.
pub fn target_texture(
    ctx: &GpuContext,
    label: &str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    sample_count: u32,
    usage: wgpu::TextureUsages,
    view_formats: &[wgpu::TextureFormat],
) -> wgpu::Texture {
    ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats,
    })
}

/// A view of a `size` x `size` single-sample texture of one mip level: shadow maps, the deep
/// opacity map and their 1x1 stand-ins.
pub fn square_view(
    device: &wgpu::Device,
    label: &str,
    size: u32,
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: size,
                height: size,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
        .create_view(&Default::default())
}

impl FrameBuffers {
    /// Multisampled colour (`format`) and depth attachments of `width` x `height` pixels; fails
    /// with [`RenderError::TargetSize`] for a size [`check_size`] rejects.
    pub fn new(
        ctx: &GpuContext,
        width: u32,
        height: u32,
        format: wgpu::TextureFormat,
    ) -> Result<FrameBuffers, RenderError> {
        check_size(ctx, width, height)?;
        let attachment = |label, format| {
            target_texture(
                ctx,
                label,
                (width, height),
                format,
                SAMPLE_COUNT,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
                &[],
            )
        };
        let msaa = attachment("FrameBuffers::msaa", format);
        let depth = attachment("FrameBuffers::depth", DEPTH_FORMAT);
        Ok(FrameBuffers {
            width,
            height,
            format,
            msaa_view: msaa.create_view(&Default::default()),
            depth_view: depth.create_view(&Default::default()),
        })
    }

    /// Width over height.
    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }

    /// Begins the frame's colour pass: both attachments cleared (colour to `clear`, linear RGB),
    /// resolved into `resolve`, the multisampled contents discarded.
    pub fn begin_pass<'e>(
        &self,
        enc: &'e mut wgpu::CommandEncoder,
        label: &str,
        resolve: &wgpu::TextureView,
        clear: wgpu::Color,
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> wgpu::RenderPass<'e> {
        enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &self.msaa_view,
                depth_slice: None,
                resolve_target: Some(resolve),
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Discard,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }
}

/// An offscreen target: frame buffers plus a single-sample resolve texture that can be copied
/// back to the CPU.
#[derive(Debug)]
pub struct OffscreenTarget {
    /// The multisampled attachments the frame draws into, in [`COLOR_FORMAT`].
    pub buffers: FrameBuffers,
    /// Single-sample [`COLOR_FORMAT`] resolve texture (`RENDER_ATTACHMENT | COPY_SRC`).
    pub color: wgpu::Texture,
    /// View of `color`: the resolve target of the frame's colour pass.
    pub color_view: wgpu::TextureView,
}

impl OffscreenTarget {
    /// An offscreen target of `width` x `height` pixels in [`COLOR_FORMAT`]; fails with
    /// [`RenderError::TargetSize`] for a size [`check_size`] rejects.
    pub fn new(ctx: &GpuContext, width: u32, height: u32) -> Result<OffscreenTarget, RenderError> {
        let buffers = FrameBuffers::new(ctx, width, height, COLOR_FORMAT)?;
        let color = target_texture(
            ctx,
            "OffscreenTarget::color",
            (width, height),
            COLOR_FORMAT,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            &[],
        );
        let color_view = color.create_view(&Default::default());
        Ok(OffscreenTarget {
            buffers,
            color,
            color_view,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.buffers.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.buffers.height
    }

    /// Copies the resolved image back as tightly packed RGBA8 (sRGB-encoded) rows, top row first.
    pub fn read_rgba8(&self, ctx: &GpuContext) -> Result<Vec<u8>, RenderError> {
        let (w, h) = (self.width(), self.height());
        let unpadded = w * 4;
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded = unpadded.div_ceil(align) * align;
        let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("OffscreenTarget::readback"),
            size: padded as u64 * h as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut enc = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("OffscreenTarget::readback"),
            });
        enc.copy_texture_to_buffer(
            self.color.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        ctx.queue.submit([enc.finish()]);
        crate::gpu::readback::map_read(ctx, &buffer, |data| {
            let mut out = Vec::with_capacity((unpadded * h) as usize);
            for row in data.chunks_exact(padded as usize) {
                out.extend_from_slice(&row[..unpadded as usize]);
            }
            out
        })
    }
}

/// Where a frame goes: the multisampled buffers and the view they resolve into.
#[derive(Debug, Clone, Copy)]
pub struct TargetViews<'a> {
    /// Multisampled colour and depth.
    pub buffers: &'a FrameBuffers,
    /// The single-sample view the colour resolves into.
    pub resolve: &'a wgpu::TextureView,
}

impl<'a> From<&'a OffscreenTarget> for TargetViews<'a> {
    fn from(t: &'a OffscreenTarget) -> Self {
        TargetViews {
            buffers: &t.buffers,
            resolve: &t.color_view,
        }
    }
}
