//! The deep opacity map (Yuksel & Keyser 2008): how much fur lies between the light and any
//! point, so that fur shadows fur, the skin under it and the ground, with light falling off
//! smoothly through the coat.
//!
//! Two passes from the light, after the body's shadow map: the fur's nearest surface (its
//! outermost shell, depth-tested, its depth written into [`DeepOpacity::nearest_view`]), then every shadow-casting shell
//! layer adds its optical depth -ln(1 - alpha) to the four layers of [`DeepOpacity::opacity_view`]
//! (`Rgba16Float`, additive blending) whose far ends (0.5, 1 and 2 fur lengths behind that surface,
//! then everything) lie behind it. A receiver interpolates the optical depth at its own depth
//! between the layers' ends and is lit by exp(-depth) (`fur_transmittance` in common.wgsl).
//! Optical depth, not opacity, is summed: transmittance through several layers then multiplies
//! exactly, whatever order the fragments arrive in.
//!
//! The opacity target needs a float format that can be rendered to and blended; where the
//! adapter lacks it ([`support`]), the renderer keeps the hashed shell casters of the shadow map
//! (see passes/shadow.rs) and says so.

use crate::frame::draws::FurDraws;
use crate::fur::shared::FurFrame;
use crate::fur::shells::ShellPass;
use crate::gpu::layouts::Layouts;
use crate::gpu::layouts::ShadowMaps;
use crate::gpu::samplers::NEAREST_FORMAT;
use crate::gpu::samplers::OPACITY_FORMAT;
use crate::gpu::target::DEPTH_FORMAT;
use crate::gpu::uniforms::FrameUniforms;
use crate::resources::mesh::GpuAttributes;
use crate::resources::mesh::GpuVertex;
use pelage_core::scene_graph::FrameStats;

/// Side of the deep opacity map in texels (at most the device's limit).
pub const DEEP_OPACITY_SIZE: u32 = 512;

/// Whether a device of `adapter` (with `device_features`) can draw the deep opacity map: `Ok`,
/// or why not (for `pelage adapters` and the frame's report). A device without
/// `TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES` gets only the formats' guaranteed features, and a
/// downlevel one (the GL backend) not even all of those: there the formats must be offered
/// outright.
pub fn support(adapter: &wgpu::Adapter, device_features: wgpu::Features) -> Result<(), String> {
    let specific =
        device_features.contains(wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES);
    if !specific && !adapter.get_downlevel_capabilities().is_webgpu_compliant() {
        return Err(format!(
            "the {:?} backend is downlevel: no float render targets without adapter-specific format features",
            adapter.get_info().backend
        ));
    }
    let features = |format: wgpu::TextureFormat| {
        if specific {
            adapter.get_texture_format_features(format)
        } else {
            format.guaranteed_format_features(device_features)
        }
    };
    let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING;
    let f = features(OPACITY_FORMAT);
    if !f.allowed_usages.contains(usage) {
        return Err(format!("{OPACITY_FORMAT:?} cannot be rendered to"));
    }
    if !f.flags.contains(wgpu::TextureFormatFeatureFlags::BLENDABLE) {
        return Err(format!("{OPACITY_FORMAT:?} cannot be blended"));
    }
    if !f
        .flags
        .contains(wgpu::TextureFormatFeatureFlags::FILTERABLE)
    {
        return Err(format!("{OPACITY_FORMAT:?} cannot be filtered"));
    }
    if !features(NEAREST_FORMAT).allowed_usages.contains(usage) {
        return Err(format!("{NEAREST_FORMAT:?} cannot be rendered to"));
    }
    Ok(())
}

/// The deep opacity map's textures and the pipelines that fill them from the shells.
#[derive(Debug)]
pub struct DeepOpacity {
    /// The depth buffer of the first pass (`Depth32Float`).
    pub depth_view: wgpu::TextureView,
    /// Depth of the fur's nearest surface from the light, as the receivers read it
    /// ([`NEAREST_FORMAT`]).
    pub nearest_view: wgpu::TextureView,
    /// Optical depth in four layers behind it ([`OPACITY_FORMAT`]).
    pub opacity_view: wgpu::TextureView,
    /// Outermost shell, its nearest depth (`vs_outer`, `fs_outer` in shells.wgsl).
    pub outer_pipeline: wgpu::RenderPipeline,
    /// Shell layers adding their optical depth (`vs_shadow`, `fs_opacity`).
    pub opacity_pipeline: wgpu::RenderPipeline,
    /// Side of the maps in texels.
    pub size: u32,
    /// Group 0 of the opacity pass: the frame's uniforms with the fur's nearest surface bound
    /// and stand-ins for the maps being drawn ([`DeepOpacity::bind`]).
    opacity_group: Option<wgpu::BindGroup>,
}

fn texture(
    device: &wgpu::Device,
    label: &str,
    size: u32,
    format: wgpu::TextureFormat,
) -> wgpu::TextureView {
    let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING;
    crate::gpu::target::square_view(device, label, size, format, usage)
}

impl DeepOpacity {
    /// The maps and pipelines, in `layouts` (groups: frame, fur, object).
    pub fn new(device: &wgpu::Device, layouts: &Layouts) -> DeepOpacity {
        let size = DEEP_OPACITY_SIZE.min(device.limits().max_texture_dimension_2d);
        let groups = [
            Some(&layouts.frame),
            Some(&layouts.fur),
            Some(&layouts.object),
        ];
        let (module, layout) = crate::gpu::layouts::module_and_layout(
            device,
            "DeepOpacity",
            &crate::gpu::shaders::shells(),
            &groups,
        );
        let constants = [(
            "shadow_layers",
            crate::fur::shells::FUR_SHADOW_LAYERS as f64,
        )];
        let options = wgpu::PipelineCompilationOptions {
            constants: &constants,
            ..Default::default()
        };
        let buffers = [Some(GpuVertex::LAYOUT), Some(GpuAttributes::LAYOUT)];
        let primitive = wgpu::PrimitiveState {
            cull_mode: None,
            ..Default::default()
        };
        let outer_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("DeepOpacity::outer_pipeline"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_outer"),
                compilation_options: options.clone(),
                buffers: &buffers,
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_outer"),
                compilation_options: options.clone(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: NEAREST_FORMAT,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            primitive,
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::LessEqual),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        });
        let add = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::One,
            operation: wgpu::BlendOperation::Add,
        };
        let opacity_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("DeepOpacity::opacity_pipeline"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_shadow"),
                compilation_options: options.clone(),
                buffers: &buffers,
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_opacity"),
                compilation_options: options,
                targets: &[Some(wgpu::ColorTargetState {
                    format: OPACITY_FORMAT,
                    blend: Some(wgpu::BlendState {
                        color: add,
                        alpha: add,
                    }),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            primitive,
            depth_stencil: None,
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        });
        DeepOpacity {
            depth_view: texture(device, "DeepOpacity::depth", size, DEPTH_FORMAT),
            nearest_view: texture(device, "DeepOpacity::nearest", size, NEAREST_FORMAT),
            opacity_view: texture(device, "DeepOpacity::opacity", size, OPACITY_FORMAT),
            outer_pipeline,
            opacity_pipeline,
            size,
            opacity_group: None,
        }
    }

    /// The depth pass (`outer` = true) or the opacity pass into its map, cleared first.
    pub fn begin_pass<'e>(
        &self,
        enc: &'e mut wgpu::CommandEncoder,
        outer: bool,
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> wgpu::RenderPass<'e> {
        // The depth pass clears the nearest depth to the far plane, the opacity pass to none.
        let (view, clear) = if outer {
            (&self.nearest_view, wgpu::Color::WHITE)
        } else {
            (&self.opacity_view, wgpu::Color::TRANSPARENT)
        };
        let color = [Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(clear),
                store: wgpu::StoreOp::Store,
            },
        })];
        let depth = wgpu::RenderPassDepthStencilAttachment {
            view: &self.depth_view,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        };
        enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(if outer {
                "DeepOpacity::depth_pass"
            } else {
                "DeepOpacity::opacity_pass"
            }),
            color_attachments: &color,
            depth_stencil_attachment: if outer { Some(depth) } else { None },
            timestamp_writes,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }
}

impl DeepOpacity {
    /// Makes the opacity pass's group 0 with the frame's uniforms: the fur's nearest surface
    /// bound, `stand_ins` (a depth map, an opacity map) for the maps being drawn, `samplers`
    /// (comparison, linear) as the fur reads them.
    pub fn bind(
        &mut self,
        device: &wgpu::Device,
        layouts: &Layouts,
        frame_buffer: &wgpu::Buffer,
        samplers: (&wgpu::Sampler, &wgpu::Sampler),
        stand_ins: (&wgpu::TextureView, &wgpu::TextureView),
    ) {
        let maps = ShadowMaps {
            shadow: stand_ins.0,
            comparison: samplers.0,
            body: stand_ins.0,
            fur_opacity: stand_ins.1,
            fur_depth: &self.nearest_view,
            linear: samplers.1,
        };
        let group =
            layouts.frame_bind_group(device, "DeepOpacity::opacity_group", frame_buffer, &maps);
        self.opacity_group = Some(group);
    }

    /// The `fur_shadow` frame uniform for `draws` seen with `uniforms` (its light and shadow
    /// switch): the map's layer spacing from the longest fur drawn, or zero (off).
    pub fn layer_uniform(&self, uniforms: &FrameUniforms, draws: &FurDraws<'_>) -> glam::Vec4 {
        if !(draws.deep_shadows && draws.cast_shadows && draws.shells)
            || uniforms.shadow.x < 0.5
            || draws.instances.is_empty()
        {
            return glam::Vec4::ZERO;
        }
        // The fur's length is in world units (the shells push out along the world normal
        // after the object's transform): the transform's scale is not applied to it again.
        let longest = (draws.instances.iter())
            .map(|d| d.fur.length)
            .fold(0.0f32, f32::max);
        let z_per_world = uniforms.key_range.w;
        let layer = (longest * z_per_world).max(1e-6);
        glam::Vec4::new(1.0, layer, 1.0 / self.size as f32, 0.0)
    }

    /// Pre-pass phase: the map of every instance (when the uploaded frame turned it on), two
    /// passes from the light before the passes that read it; the second gets `timestamps`.
    pub fn record(
        &self,
        enc: &mut wgpu::CommandEncoder,
        frame: &FurFrame<'_>,
        draws: &FurDraws<'_>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
        stats: &mut FrameStats,
    ) {
        let Some(opacity_group) = &self.opacity_group else {
            return;
        };
        {
            let mut pass = self.begin_pass(enc, true, None);
            pass.set_pipeline(&self.outer_pipeline);
            pass.set_bind_group(0, frame.casting, &[]);
            for (i, d) in draws.instances.iter().enumerate() {
                frame.objects.bind(&mut pass, 2, i);
                ShellPass::bind_fur(&mut pass, d.fur);
                pass.draw_indexed(0..d.fur.geometry.index_count, 0, 0..1);
                stats.draw_calls += 1;
            }
        }
        let mut pass = self.begin_pass(enc, false, timestamps);
        pass.set_pipeline(&self.opacity_pipeline);
        pass.set_bind_group(0, opacity_group, &[]);
        for (i, d) in draws.instances.iter().enumerate() {
            frame.objects.bind(&mut pass, 2, i);
            ShellPass::record_casters(&mut pass, d.fur, &d.shells, stats);
        }
    }
}
