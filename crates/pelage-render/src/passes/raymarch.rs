//! RaymarchPass: ray-marched fur (`[look] raymarch`), drawn where the shells would be. One
//! draw per fur: the fur layer's outer boundary, whose fragments march their view rays through
//! the volume (raymarch.wgsl: how, and its sources). Blended (or alpha-to-coverage) as the
//! shells are, with the same shading variants; the fins, shadow casters and deep opacity map
//! stay the shells' own.

use crate::fur::GpuFur;
use crate::gpu_mesh::{GpuAttributes, GpuVertex};
use crate::layouts::{Layouts, module_and_layout};
use crate::passes::fur::{ShadeVariant, ShellPass, Variants, blended_pipeline};
use crate::target::TargetFormat;
use pelage_core::scene_graph::FrameStats;

/// The ray-march pipelines.
#[derive(Debug)]
pub struct RaymarchPass {
    /// Blended, one per [`ShadeVariant`].
    pub pipelines: Variants,
    /// Alpha-to-coverage (the look's `alpha_to_coverage` on multisampled targets).
    pub pipelines_a2c: Variants,
}

impl RaymarchPass {
    /// The ray-march pipelines for `target`.
    pub fn new(device: &wgpu::Device, layouts: &Layouts, target: &TargetFormat) -> RaymarchPass {
        let groups = [
            Some(&layouts.frame),
            Some(&layouts.fur),
            Some(&layouts.object),
            Some(&layouts.raymarch),
        ];
        let (module, layout) =
            module_and_layout(device, "RaymarchPass", &crate::shaders::raymarch(), &groups);
        let each = |a2c: bool| {
            let (device, target) = (device.clone(), *target);
            let (module, layout) = (module.clone(), layout.clone());
            Variants::new(move |v| {
                blended_pipeline(
                    &device,
                    "RaymarchPass::pipeline",
                    &layout,
                    &module,
                    &[Some(GpuVertex::LAYOUT), Some(GpuAttributes::LAYOUT)],
                    &target,
                    wgpu::PrimitiveTopology::TriangleList,
                    Some(wgpu::Face::Back),
                    a2c,
                    "vs_main",
                    v,
                )
            })
        };
        RaymarchPass {
            pipelines: each(false),
            pipelines_a2c: each(true),
        }
    }

    /// Records `fur`'s ray-marched layer (groups 0 and 2 bound by the caller), lit as its look
    /// says and shadowed by the deep opacity map when `deep_shadows`.
    pub fn record(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        fur: &GpuFur,
        deep_shadows: bool,
        stats: &mut FrameStats,
    ) {
        let v = ShadeVariant::new(fur.look.kajiya_kay, deep_shadows);
        pass.set_pipeline(if fur.look.alpha_to_coverage {
            self.pipelines_a2c.get(v)
        } else {
            self.pipelines.get(v)
        });
        ShellPass::bind_fur(pass, fur);
        pass.set_bind_group(3, &fur.march_bind_group, &[]);
        pass.draw_indexed(0..fur.geometry.index_count, 0, 0..1);
        stats.draw_calls += 1;
        stats.shells += 1;
        stats.triangles += fur.triangle_count();
    }
}
