//! Samplers and 1x1 stand-in textures bound where a frame has no shadow map or no deep
//! opacity map (a texture cannot be sampled and drawn into at once), and the depth state of
//! every shadow caster.

use crate::gpu::target::DEPTH_FORMAT;

/// Format of the opacity layers.
pub const OPACITY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// Format the fur's nearest depth is kept in for the receivers (a colour texture: GLSL cannot
/// read a depth texture by texel).
pub const NEAREST_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;

/// The sampler every shadow lookup uses: linear comparison (`LessEqual`), so 3x3 PCF taps are
/// themselves filtered.
pub fn comparison_sampler(device: &wgpu::Device) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("shadow::comparison_sampler"),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        compare: Some(wgpu::CompareFunction::LessEqual),
        ..Default::default()
    })
}

/// A 1x1 depth texture standing in for a shadow map where none is bound, or where the map is
/// the one being drawn (a texture cannot be sampled and drawn into at once).
pub fn stand_in_map(device: &wgpu::Device) -> wgpu::TextureView {
    let usage = wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::RENDER_ATTACHMENT;
    crate::gpu::target::square_view(device, "shadow::stand_in_map", 1, DEPTH_FORMAT, usage)
}

/// Depth state of every shadow caster's pipeline: slope-scaled bias against acne (the normal
/// offset in the shaders does the rest).
pub fn caster_depth_state() -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(true),
        depth_compare: Some(wgpu::CompareFunction::LessEqual),
        stencil: Default::default(),
        bias: wgpu::DepthBiasState {
            constant: 2,
            slope_scale: 2.0,
            clamp: 0.0,
        },
    }
}

/// A 1x1 opacity map of no fur, bound where there is no deep opacity map.
pub fn stand_in_opacity(device: &wgpu::Device) -> wgpu::TextureView {
    let usage = wgpu::TextureUsages::TEXTURE_BINDING;
    crate::gpu::target::square_view(device, "deep_opacity::stand_in", 1, OPACITY_FORMAT, usage)
}

/// A 1x1 nearest-depth map, bound where there is no deep opacity map.
pub fn stand_in_depth(device: &wgpu::Device) -> wgpu::TextureView {
    let usage = wgpu::TextureUsages::TEXTURE_BINDING;
    crate::gpu::target::square_view(
        device,
        "deep_opacity::stand_in_depth",
        1,
        NEAREST_FORMAT,
        usage,
    )
}

/// The sampler the opacity map is read with: linear, clamped to the edge.
pub fn linear_sampler(device: &wgpu::Device) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("deep_opacity::linear_sampler"),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    })
}
