//! FinPass: silhouette fins, one instanced draw of 6 vertices per edge per furry object, drawn
//! before the shells (NVIDIA's 2007 order) so each shell blends over them. Driven by
//! [`crate::fur::FurRenderer`].

use crate::frame::draws::FurDraws;
use crate::fur::pipelines::blended_pipeline;
use crate::fur::shared::FurFrame;
use crate::gpu::layouts::Layouts;
use crate::gpu::pipelines::ShadeVariant;
use crate::gpu::pipelines::Variants;
use crate::gpu::target::TargetFormat;
use crate::resources::fur::GpuFur;
use pelage_core::scene_graph::FrameStats;

/// The fins: one instanced draw of 6 vertices per edge, per furry object.
#[derive(Debug)]
pub struct FinPass {
    /// Blended fins, seen from both sides, one per [`ShadeVariant`].
    pub pipelines: Variants,
}

impl FinPass {
    /// The fin pipeline for `target`.
    pub fn new(device: &wgpu::Device, layouts: &Layouts, target: &TargetFormat) -> FinPass {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("FinPass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::gpu::shaders::fins().into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("FinPass::layout"),
            bind_group_layouts: &[
                Some(&layouts.frame),
                Some(&layouts.fur),
                Some(&layouts.object),
                Some(&layouts.fin_geometry),
            ],
            immediate_size: 0,
        });
        // Fins are seen from both sides.
        let (device, target) = (device.clone(), *target);
        let pipelines = Variants::new(move |v| {
            blended_pipeline(
                &device,
                "FinPass::pipeline",
                &layout,
                &module,
                &[],
                &target,
                wgpu::PrimitiveTopology::TriangleList,
                None,
                false,
                "vs_main",
                &v.constants(),
            )
        });
        FinPass { pipelines }
    }

    /// Records `fur`'s fins, when its look has them, with the pipeline of its look and
    /// `deep_shadows`.
    pub fn record(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        fur: &GpuFur,
        deep_shadows: bool,
        stats: &mut FrameStats,
    ) {
        if !fur.look.fins || fur.fin_count == 0 {
            return;
        }
        let v = ShadeVariant::new(fur.look.kajiya_kay, deep_shadows);
        pass.set_pipeline(self.pipelines.get(v));
        pass.set_bind_group(1, &fur.bind_group, &[]);
        pass.set_bind_group(3, &fur.fin_bind_group, &[]);
        pass.draw(0..6, 0..fur.fin_count);
        stats.draw_calls += 1;
        stats.fins += fur.fin_count as u64;
        stats.triangles += 2 * fur.fin_count as u64;
    }
}

impl FinPass {
    /// The fins of every visible instance that draws them (when `draws.fins`); groups 0 and 2
    /// from `frame`.
    pub fn record_all(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &FurFrame<'_>,
        draws: &FurDraws<'_>,
        stats: &mut FrameStats,
    ) {
        if !draws.fins {
            return;
        }
        pass.set_bind_group(0, frame.group, &[]);
        for &i in &draws.visible {
            let Some(d) = draws.instances.get(i as usize).filter(|d| d.fins) else {
                continue;
            };
            frame.objects.bind(pass, 2, i as usize);
            self.record(pass, d.fur, frame.deep_on, stats);
        }
    }
}
