//! Pipeline creation without an adapter, on wgpu's no-op backend: every pipeline of every pass
//! is made on a device that draws nothing, and wgpu reports no validation error.
//!
//! What this covers: wgpu's own checks of each shader module (WGSL parse and naga validation)
//! and of each pipeline (bindings against the pipeline layout and its bind group layouts,
//! vertex buffer layouts against the shader inputs, colour targets, depth, multisampling and
//! alpha-to-coverage). What it cannot: the no-op backend translates no shader, so neither
//! naga's backend output (SPIR-V, GLSL) nor override constants (`shadow_layers`) are checked
//! here; the GPU tests cover those on a real adapter.

use pelage_render::FillProbe;
use pelage_render::{
    FurRenderer, GpuContext, LegacyRenderer, Renderer, RendererSettings, TargetFormat,
};

/// A context on the no-op backend, made the way a window toolkit's device is wrapped.
fn noop_context() -> GpuContext {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::NOOP,
        backend_options: wgpu::BackendOptions {
            noop: wgpu::NoopBackendOptions::enabled(),
            ..Default::default()
        },
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let adapter = pollster::block_on(instance.request_adapter(&Default::default()))
        .expect("the no-op backend offers an adapter");
    assert_eq!(adapter.get_info().backend, wgpu::Backend::Noop);
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("noop::device"),
        // As GpuContext asks on a real adapter: the profiling queries where offered (the
        // no-op adapter offers everything, so the probe's query sets are made too).
        required_features: adapter.features() & GpuContext::OPTIONAL_FEATURES,
        required_limits: wgpu::Limits::default(),
        ..Default::default()
    }))
    .expect("no-op device");
    let ctx = GpuContext::from_parts(instance, adapter, device, queue);
    // Without pelage's handler, check() would see nothing: install it, as pelage's programs do.
    ctx.install_error_handler();
    ctx
}

/// Everything a frame can use, for one colour format: the renderer's passes (skin, shadow,
/// opaque and under-fur, fins, shells with and without alpha-to-coverage, fur shadow casters,
/// lines), the 2002-style comparison passes and the fill probe. Kept together so that a change
/// in where a pass lives is one edit here.
fn make_every_pipeline(ctx: &GpuContext, color_format: wgpu::TextureFormat) {
    let renderer = Renderer::new(ctx, RendererSettings { color_format });
    let _legacy = LegacyRenderer::new(&ctx.device, &renderer);
    let _probe = FillProbe::new(&ctx.device, color_format);
    // The embeddable fur passes for a host's pass of other formats: no MSAA (alpha-to-coverage
    // falls back to blending), a 24-bit depth buffer.
    let _host = FurRenderer::new(
        &ctx.device,
        TargetFormat {
            color: color_format,
            depth: wgpu::TextureFormat::Depth24Plus,
            samples: 1,
            reversed_depth: true,
        },
    );
}

#[test]
fn every_pipeline_is_valid_without_an_adapter() {
    let ctx = noop_context();
    // The offscreen target's format and a window surface's.
    for format in [
        pelage_render::COLOR_FORMAT,
        wgpu::TextureFormat::Bgra8UnormSrgb,
    ] {
        make_every_pipeline(&ctx, format);
        ctx.wait_idle().expect("poll");
        if let Err(e) = ctx.check() {
            panic!("pipelines for {format:?}: {e}");
        }
    }
}

/// The check above can fail: a pipeline that does not match its layout is reported through
/// `GpuContext::check` on the no-op device too (the shells' shader with no bind groups).
#[test]
fn a_bad_pipeline_is_reported_on_the_noop_device() {
    let ctx = noop_context();
    let module = ctx
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("noop::shells"),
            source: wgpu::ShaderSource::Wgsl(pelage_render::shaders::shells().into()),
        });
    let layout = ctx
        .device
        .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("noop::empty_layout"),
            bind_group_layouts: &[],
            immediate_size: 0,
        });
    let _ = ctx
        .device
        .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("noop::bad_pipeline"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            fragment: None,
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        });
    ctx.wait_idle().expect("poll");
    let e = ctx
        .check()
        .expect_err("a pipeline without its bind groups is invalid");
    assert!(e.to_string().contains("noop::bad_pipeline"), "{e}");
}
