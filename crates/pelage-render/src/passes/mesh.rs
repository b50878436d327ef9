//! MeshPass: opaque, lit, depth-tested surfaces (skin, ground, props).

use crate::frame::context::FrameContext;
use crate::gpu::layouts::Layouts;
use crate::gpu::layouts::module_and_layout;
use crate::gpu::pipelines::ShadeVariant;
use crate::gpu::pipelines::Variants;
use crate::gpu::target::TargetFormat;
use crate::resources::mesh::GpuAttributes;
use crate::resources::mesh::GpuVertex;
use pelage_core::scene_graph::FrameStats;

/// Opaque surfaces: one draw per visible object, front to back.
#[derive(Debug)]
pub struct MeshPass {
    /// Surfaces read the full shadow map, or (variants with `deep_shadows`) the body's and the
    /// deep opacity map.
    pub pipelines: Variants,
    /// For the skin under fur (`fs_under_fur`: the body's shadow map, and the deep opacity map
    /// in the `deep_shadows` variants).
    pub pipelines_under_fur: Variants,
}

impl MeshPass {
    /// The pass's pipelines for `target`.
    pub fn new(device: &wgpu::Device, layouts: &Layouts, target: &TargetFormat) -> MeshPass {
        let each = |label: &'static str, fragment_entry: &'static str| {
            let (device, layouts, target) = (device.clone(), layouts.clone(), *target);
            Variants::new(move |v| {
                Self::pipeline_with(
                    &device,
                    &layouts,
                    &target,
                    label,
                    crate::gpu::shaders::mesh(),
                    None,
                    fragment_entry,
                    v,
                )
            })
        };
        MeshPass {
            pipelines: each("MeshPass", "fs_main"),
            pipelines_under_fur: each("MeshPass::under_fur", "fs_under_fur"),
        }
    }

    /// The pipeline for an object (`under_fur`: a furry object's skin) in a frame with or
    /// without the deep opacity map.
    pub fn select(&self, under_fur: bool, deep_shadows: bool) -> &wgpu::RenderPipeline {
        let set = if under_fur {
            &self.pipelines_under_fur
        } else {
            &self.pipelines
        };
        set.get(ShadeVariant::new(false, deep_shadows))
    }

    /// The pass's pipeline from `source`; with `skin_layout` it is the 2002-style variant that
    /// re-skins in the vertex shader (entry `vs_legacy`, group 3 = the skin).
    pub fn pipeline(
        device: &wgpu::Device,
        layouts: &Layouts,
        target: &TargetFormat,
        label: &str,
        source: String,
        skin_layout: Option<&wgpu::BindGroupLayout>,
        variant: ShadeVariant,
    ) -> wgpu::RenderPipeline {
        Self::pipeline_with(
            device,
            layouts,
            target,
            label,
            source,
            skin_layout,
            "fs_main",
            variant,
        )
    }

    #[allow(clippy::too_many_arguments)] // one descriptor's worth of choices, each named at the call
    fn pipeline_with(
        device: &wgpu::Device,
        layouts: &Layouts,
        target: &TargetFormat,
        label: &str,
        source: String,
        skin_layout: Option<&wgpu::BindGroupLayout>,
        fragment_entry: &str,
        variant: ShadeVariant,
    ) -> wgpu::RenderPipeline {
        let constants = variant.constants();
        let options = wgpu::PipelineCompilationOptions {
            constants: &constants,
            ..Default::default()
        };
        let groups = [
            Some(&layouts.frame),
            Some(&layouts.material),
            Some(&layouts.object),
            skin_layout,
        ];
        let (module, layout) = module_and_layout(device, label, &source, &groups);
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&format!("{label}::pipeline")),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some(if skin_layout.is_some() {
                    "vs_legacy"
                } else {
                    "vs_main"
                }),
                compilation_options: options.clone(),
                buffers: &[Some(GpuVertex::LAYOUT), Some(GpuAttributes::LAYOUT)],
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(fragment_entry),
                compilation_options: options,
                targets: &[Some(wgpu::ColorTargetState {
                    format: target.color,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                front_face: wgpu::FrontFace::Ccw,
                cull_mode: Some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: target.depth_state(true, target.nearer()),
            multisample: target.multisample(false),
            multiview_mask: None,
            cache: None,
        })
    }

    /// Draws the visible objects front to back (a furry object's skin with
    /// [`MeshPass::pipelines_under_fur`], or not at all when the frame hides it).
    pub fn record(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &FrameContext<'_, '_>,
        stats: &mut FrameStats,
    ) {
        pass.set_bind_group(0, frame.frame_bind_group, &[]);
        for item in &frame.list.opaque {
            let i = item.id as usize;
            let o = &frame.scene.objects[i];
            if o.fur.is_some() && !frame.scene.fur.skin {
                continue;
            }
            pass.set_pipeline(self.select(o.fur.is_some(), frame.deep_shadows));
            Self::draw_object(pass, frame, i, stats);
        }
    }

    /// Binds object `i`'s material, slot and buffers and draws it (the pipeline is set).
    pub fn draw_object(
        pass: &mut wgpu::RenderPass<'_>,
        frame: &FrameContext<'_, '_>,
        i: usize,
        stats: &mut FrameStats,
    ) {
        let o = &frame.scene.objects[i];
        let material = o.material.unwrap_or(frame.default_material);
        pass.set_bind_group(1, &material.bind_group, &[]);
        frame.objects.bind(pass, 2, i);
        pass.set_vertex_buffer(0, o.mesh.vertices.slice(..));
        pass.set_vertex_buffer(1, o.mesh.attributes.slice(..));
        pass.set_index_buffer(o.mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..o.mesh.index_count, 0, 0..1);
        stats.draw_calls += 1;
        stats.triangles += o.mesh.triangle_count() as u64;
    }
}
