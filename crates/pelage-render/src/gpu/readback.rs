//! Reading GPU buffers back to the CPU: the one place that maps a buffer, waits, and turns each
//! failure on the way into a [`RenderError`].

use crate::gpu::context::GpuContext;
use crate::gpu::error::RenderError;

/// Waits for the submitted work, maps `buffer` (which must have `MAP_READ`) and hands its bytes
/// to `read`; unmaps it afterwards. Errors wgpu reported meanwhile are returned.
pub fn map_read<R>(
    ctx: &GpuContext,
    buffer: &wgpu::Buffer,
    read: impl FnOnce(&[u8]) -> R,
) -> Result<R, RenderError> {
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    ctx.wait_idle()?;
    let failed = |e: &dyn std::fmt::Display| RenderError::Readback(e.to_string());
    rx.recv().map_err(|e| failed(&e))?.map_err(|e| failed(&e))?;
    ctx.check()?;
    let data = slice.get_mapped_range().map_err(|e| failed(&e))?;
    let out = read(&data);
    drop(data);
    buffer.unmap();
    Ok(out)
}

/// Copies `size` bytes of `source` (which must have `COPY_SRC`) into a fresh staging buffer and
/// reads them back.
pub fn read_buffer(
    ctx: &GpuContext,
    source: &wgpu::Buffer,
    size: u64,
) -> Result<Vec<u8>, RenderError> {
    let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback::staging"),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut enc = ctx
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback::copy"),
        });
    enc.copy_buffer_to_buffer(source, 0, &staging, 0, size);
    ctx.queue.submit([enc.finish()]);
    map_read(ctx, &staging, <[u8]>::to_vec)
}
