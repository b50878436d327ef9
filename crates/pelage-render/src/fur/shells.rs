//! ShellPass: the shells, one instanced draw per furry object (instance k = shell k), innermost
//! first, blended over the opaque skin with depth test on and depth write off; and the shells
//! as shadow casters. Driven by [`crate::fur::FurRenderer`], which binds the frame (group 0)
//! and object slots (group 2) before calling it.

use crate::frame::draws::FurDraws;
use crate::fur::pipelines::blended_pipeline;
use crate::fur::pipelines::fur_pipeline;
use crate::fur::shared::FurFrame;
use crate::gpu::layouts::Layouts;
use crate::gpu::layouts::module_and_layout;
use crate::gpu::pipelines::Variants;
use crate::gpu::target::TargetFormat;
use crate::resources::fur::GpuFur;
use crate::resources::mesh::GpuAttributes;
use crate::resources::mesh::GpuVertex;
use pelage_core::scene_graph::FrameStats;

/// Shells that cast into the shadow map (at most; spread evenly from the root to the tip, each
/// standing for its share of the shells with its opacity raised to match).
pub const FUR_SHADOW_LAYERS: u32 = 8;

/// The shells: one instanced draw per furry object (instance k = shell k), and the shells'
/// shadow casters.
#[derive(Debug)]
pub struct ShellPass {
    /// Blended shells, one per [`ShadeVariant`].
    pub pipelines: Variants,
    /// Alpha-to-coverage shells (depth written; the blended pipeline on single-sample targets),
    /// one per [`ShadeVariant`].
    pub pipelines_a2c: Variants,
    /// Blended shells with the light terms evaluated per vertex ([`GpuFur::light_per_vertex`]).
    pub vertex_lit: Variants,
    /// Alpha-to-coverage shells with the light terms evaluated per vertex.
    pub vertex_lit_a2c: Variants,
    /// Depth only, into a `Depth32Float` shadow map: shells as hashed alpha-tested casters
    /// (`vs_shadow`, `fs_shadow` in shells.wgsl).
    pub shadow_pipeline: wgpu::RenderPipeline,
}

impl ShellPass {
    /// The shell pipelines for `target`.
    pub fn new(device: &wgpu::Device, layouts: &Layouts, target: &TargetFormat) -> ShellPass {
        let source = crate::gpu::shaders::shells();
        let each = |label: &'static str, a2c: bool, vertex_lit: bool| {
            let (device, layouts, target) = (device.clone(), layouts.clone(), *target);
            let source = source.clone();
            Variants::new(move |v| {
                let [a, b] = v.constants();
                let constants = [a, b, ("LIGHT_PER_VERTEX", f64::from(u8::from(vertex_lit)))];
                Self::pipeline(
                    &device, &layouts, &target, label, &source, a2c, None, &constants,
                )
            })
        };
        ShellPass {
            pipelines: each("ShellPass", false, false),
            pipelines_a2c: each("ShellPass::a2c", true, false),
            vertex_lit: each("ShellPass::vertex_lit", false, true),
            vertex_lit_a2c: each("ShellPass::vertex_lit_a2c", true, true),
            shadow_pipeline: Self::shadow_pipeline(device, layouts, &source),
        }
    }

    fn shadow_pipeline(
        device: &wgpu::Device,
        layouts: &Layouts,
        source: &str,
    ) -> wgpu::RenderPipeline {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("ShellPass::shadow_shader"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ShellPass::shadow_layout"),
            bind_group_layouts: &[
                Some(&layouts.frame),
                Some(&layouts.fur),
                Some(&layouts.object),
            ],
            immediate_size: 0,
        });
        let constants = [("shadow_layers", FUR_SHADOW_LAYERS as f64)];
        let options = wgpu::PipelineCompilationOptions {
            constants: &constants,
            ..Default::default()
        };
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("ShellPass::shadow_pipeline"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_shadow"),
                compilation_options: options.clone(),
                buffers: &[Some(GpuVertex::LAYOUT), Some(GpuAttributes::LAYOUT)],
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_shadow"),
                compilation_options: options,
                targets: &[],
            }),
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(crate::gpu::samplers::caster_depth_state()),
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        })
    }

    /// Shell layers drawn into the shadow map for a fur of `shells` layers.
    pub fn shadow_layers(shells: u32) -> u32 {
        shells.min(FUR_SHADOW_LAYERS)
    }

    /// A shell pipeline from `source`; with `skin_layout` it is the 2002-style variant that
    /// re-skins in the vertex shader (entry `vs_legacy`, group 3 = the skin).
    #[allow(clippy::too_many_arguments)] // one descriptor's worth of choices, each named at the call
    pub fn pipeline(
        device: &wgpu::Device,
        layouts: &Layouts,
        target: &TargetFormat,
        label: &str,
        source: &str,
        alpha_to_coverage: bool,
        skin_layout: Option<&wgpu::BindGroupLayout>,
        constants: &[(&str, f64)],
    ) -> wgpu::RenderPipeline {
        let groups = [
            Some(&layouts.frame),
            Some(&layouts.fur),
            Some(&layouts.object),
            skin_layout,
        ];
        let (module, layout) = module_and_layout(device, label, source, &groups);
        let buffers = [Some(GpuVertex::LAYOUT), Some(GpuAttributes::LAYOUT)];
        blended_pipeline(
            device,
            &format!("{label}::pipeline"),
            &layout,
            &module,
            &buffers,
            target,
            wgpu::PrimitiveTopology::TriangleList,
            Some(wgpu::Face::Back),
            alpha_to_coverage,
            if skin_layout.is_some() {
                "vs_legacy"
            } else {
                "vs_main"
            },
            constants,
        )
    }

    /// Binds `fur`'s material (group 1) and geometry; the caller binds groups 0 and 2.
    pub fn bind_fur(pass: &mut wgpu::RenderPass<'_>, fur: &GpuFur) {
        pass.set_bind_group(1, &fur.bind_group, &[]);
        pass.set_vertex_buffer(0, fur.geometry.vertices.slice(..));
        pass.set_vertex_buffer(1, fur.geometry.attributes.slice(..));
        pass.set_index_buffer(fur.geometry.indices.slice(..), wgpu::IndexFormat::Uint32);
    }

    /// Records `fur`'s shells: one instanced draw, innermost shell first, lit as its look says
    /// and shadowed by the deep opacity map when `deep_shadows`; `lod.drawn` of them (the
    /// object's uniforms carry the rest of `lod`).
    pub fn record(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        fur: &GpuFur,
        lod: &pelage_core::fur_look::ShellLod,
        deep_shadows: bool,
        stats: &mut FrameStats,
    ) {
        let shells = lod.drawn.min(fur.look.shells);
        let pipeline = if fur.light_per_vertex() {
            fur_pipeline(&self.vertex_lit, &self.vertex_lit_a2c, fur, deep_shadows)
        } else {
            fur_pipeline(&self.pipelines, &self.pipelines_a2c, fur, deep_shadows)
        };
        pass.set_pipeline(pipeline);
        Self::bind_fur(pass, fur);
        pass.draw_indexed(0..fur.geometry.index_count, 0, 0..shells);
        stats.draw_calls += 1;
        stats.shells += shells;
        stats.triangles += fur.triangle_count() * shells as u64;
    }

    /// Records `fur`'s shadow casters (pipeline
    /// [`ShellPass::shadow_pipeline`](field@ShellPass::shadow_pipeline) must be set): at most
    /// as many layers as `lod` draws shells (the shader reads the same count from the object's
    /// uniforms), each standing for its share of the coat.
    pub fn record_casters(
        pass: &mut wgpu::RenderPass<'_>,
        fur: &GpuFur,
        lod: &pelage_core::fur_look::ShellLod,
        stats: &mut FrameStats,
    ) {
        Self::bind_fur(pass, fur);
        let layers = Self::shadow_layers(crate::resources::fur::coat_layers(&fur.look))
            .min(lod.drawn.max(1));
        pass.draw_indexed(0..fur.geometry.index_count, 0, 0..layers);
        stats.draw_calls += 1;
    }
}

impl ShellPass {
    /// Every instance's shells as shadow casters (all of them cast, in view or not), when
    /// `draws.cast_shadows` and `draws.shells`; group 0 is `frame.casting`.
    pub fn record_casters_all(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &FurFrame<'_>,
        draws: &FurDraws<'_>,
        stats: &mut FrameStats,
    ) {
        if !(draws.cast_shadows && draws.shells) || draws.instances.is_empty() {
            return;
        }
        pass.set_pipeline(&self.shadow_pipeline);
        pass.set_bind_group(0, frame.casting, &[]);
        for (i, d) in draws.instances.iter().enumerate() {
            frame.objects.bind(pass, 2, i);
            Self::record_casters(pass, d.fur, &d.shells, stats);
        }
    }
}
