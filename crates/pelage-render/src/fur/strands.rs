//! StrandPass: fur as single hairs. A compute step (strands_expand.wgsl, before the colour
//! pass) places every strand on the skinned surface and computes its points and camera-facing
//! ribbon once; the draw (strands.wgsl) reads them. Drawn after the opaque surfaces and before
//! the fins and shells: on multisampled targets the strands are alpha-to-coverage and write
//! depth, so the blended shells and fins drawn after them are hidden where a strand is in front
//! and blend over it where they are (the outer coat over the strands deeper in it). On
//! single-sample targets they blend and write no depth. Strands are drawn toward the
//! silhouette only (`strand_silhouette` in fur_common.wgsl); where the surface faces the eye the
//! shells are the coat, and those strands are culled whole.
//!
//! A [`GpuStrands`] holds one fur's strands ([`pelage_core::fur::strands`]): roots (the three
//! vertices of their triangle, barycentric weights, shape, a random value) and shapes, and the
//! bind group that reads them with the fur's skinned vertices and attributes, so the strands
//! follow skinning and the simulated tips ([`crate::resources::fur::GpuFur::tips`]) exactly as the shells do.
//! How many of them show, how opaque and with how many segments is the object's strand level
//! of detail ([`StrandLod`], in `ObjectUniforms::fur`): the first `share` of the strands (a
//! uniform sample), their sub-pixel coverage scaled up by the thinning, every k-th point.

use crate::frame::draws::{FurDraws, FurInstance};
use crate::fur::pipelines::blended_pipeline;
use crate::fur::shared::FurFrame;
use crate::gpu::layouts::Layouts;
use crate::gpu::layouts::module_and_layout;
use crate::gpu::pipelines::ShadeVariant;
use crate::gpu::pipelines::Variants;
use crate::gpu::target::TargetFormat;
use crate::resources::fur::GpuFur;
use crate::resources::strands::GpuStrands;
use pelage_core::fur_look::StrandLod;
use pelage_core::scene_graph::FrameStats;

/// The strand pipelines.
#[derive(Debug)]
pub struct StrandPass {
    /// One per [`ShadeVariant`]: alpha-to-coverage on multisampled targets, else blended.
    pub pipelines: Variants,
    /// The compute step (`cs_expand`), 64 strands a workgroup, one per [`ShadeVariant`] (it
    /// lights the points).
    pub expand: Variants<wgpu::ComputePipeline>,
}

impl StrandPass {
    /// The strand pipelines for `target`.
    pub fn new(device: &wgpu::Device, layouts: &Layouts, target: &TargetFormat) -> StrandPass {
        let groups = [
            Some(&layouts.frame),
            Some(&layouts.fur),
            Some(&layouts.object),
            Some(&layouts.strands),
        ];
        let (module, layout) = module_and_layout(
            device,
            "StrandPass",
            &crate::gpu::shaders::strands(),
            &groups,
        );
        let (device, target) = (device.clone(), *target);
        let draw_device = device.clone();
        // Ribbons turn to face the camera: both sides are drawn.
        let pipelines = Variants::new(move |v| {
            blended_pipeline(
                &draw_device,
                "StrandPass::pipeline",
                &layout,
                &module,
                &[],
                &target,
                wgpu::PrimitiveTopology::TriangleList,
                None,
                true,
                "vs_main",
                &v.constants(),
            )
        });
        let (module, layout) = module_and_layout(
            &device,
            "StrandPass::expand",
            &crate::gpu::shaders::strands_expand(),
            &[
                Some(&layouts.frame),
                Some(&layouts.fur),
                Some(&layouts.object),
                Some(&layouts.strand_expand),
            ],
        );
        let expand = Variants::new(move |v| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("StrandPass::expand_pipeline"),
                layout: Some(&layout),
                module: &module,
                entry_point: Some("cs_expand"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &v.constants(),
                    ..Default::default()
                },
                cache: None,
            })
        });
        StrandPass { pipelines, expand }
    }

    /// How many of `strands` are drawn at `lod`: its share of them (the first ones, a uniform
    /// sample: their roots are in random order), so a far fur costs as little as it shows and
    /// the coat's edge thickens smoothly as it nears.
    pub fn drawn(strands: &GpuStrands, lod: &StrandLod) -> u32 {
        ((strands.count as f32 * lod.share.clamp(0.0, 1.0)).ceil() as u32).min(strands.count)
    }

    /// Points drawn a strand at `lod`: its segments + 1, at most the strands' own.
    pub fn drawn_points(strands: &GpuStrands, lod: &StrandLod) -> u32 {
        (lod.segments + 1).clamp(2, strands.points.max(2))
    }

    /// Records `fur`'s compute step into a compute pass whose groups 0 (frame) and 2 (the
    /// object, its uniforms made with `lod`) the caller bound: the points of the strands drawn
    /// this frame.
    pub fn record_expand(
        &self,
        pass: &mut wgpu::ComputePass<'_>,
        fur: &GpuFur,
        lod: &StrandLod,
        deep_shadows: bool,
    ) {
        let Some(strands) = fur.strands.as_ref().filter(|s| s.count > 0) else {
            return;
        };
        let n = Self::drawn(strands, lod);
        if n == 0 {
            return;
        }
        let v = ShadeVariant::new(fur.look.kajiya_kay, deep_shadows);
        pass.set_pipeline(self.expand.get(v));
        pass.set_bind_group(1, &fur.bind_group, &[]);
        pass.set_bind_group(3, &strands.expand_bind_group, &[]);
        pass.dispatch_workgroups(n.div_ceil(64), 1, 1);
    }

    /// Records `fur`'s strands drawn at `lod` ([`StrandPass::drawn`],
    /// [`StrandPass::drawn_points`]), when it has some: one triangle list per fur.
    pub fn record(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        fur: &GpuFur,
        lod: &StrandLod,
        stats: &mut FrameStats,
    ) {
        let Some(strands) = fur.strands.as_ref().filter(|s| s.count > 0) else {
            return;
        };
        let n = Self::drawn(strands, lod);
        if n == 0 {
            return;
        }
        let points = Self::drawn_points(strands, lod);
        // The points are lit already: one pipeline serves every shading variant.
        pass.set_pipeline(self.pipelines.get(ShadeVariant::new(false, false)));
        pass.set_bind_group(1, &fur.bind_group, &[]);
        pass.set_bind_group(3, &strands.bind_group, &[]);
        pass.draw(0..n * (points - 1) * 6, 0..1);
        stats.draw_calls += 1;
        stats.strands += u64::from(n);
        stats.triangles += u64::from(n) * u64::from(2 * (points - 1));
    }
}

impl StrandPass {
    /// The strands' compute step for this frame (their points and ribbons, from the skinned
    /// vertices and tips) of every visible instance that draws strands, when `draws.strands`:
    /// after skinning and the dynamics, before the pass that draws them.
    pub fn record_geometry(
        &self,
        enc: &mut wgpu::CommandEncoder,
        frame: &FurFrame<'_>,
        draws: &FurDraws<'_>,
    ) {
        let drawn = |d: &&FurInstance<'_>| d.strands.share > 0.0 && d.fur.strands.is_some();
        if !draws.strands
            || !draws
                .visible
                .iter()
                .filter_map(|&i| draws.instances.get(i as usize))
                .any(|d| drawn(&d))
        {
            return;
        }
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("StrandPass::geometry"),
            timestamp_writes: None,
        });
        pass.set_bind_group(0, frame.group, &[]);
        for &i in &draws.visible {
            let Some(d) = draws.instances.get(i as usize).filter(drawn) else {
                continue;
            };
            frame.objects.bind_compute(&mut pass, 2, i as usize);
            self.record_expand(&mut pass, d.fur, &d.strands, frame.deep_on);
        }
    }

    /// The strands of every visible instance with a strand weight above 0 (when
    /// `draws.strands`; [`StrandPass::record_geometry`] first). Before the fins and shells:
    /// they write depth on multisampled targets.
    pub fn record_all(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &FurFrame<'_>,
        draws: &FurDraws<'_>,
        stats: &mut FrameStats,
    ) {
        if !draws.strands {
            return;
        }
        pass.set_bind_group(0, frame.group, &[]);
        for &i in &draws.visible {
            let Some(d) = draws.instances.get(i as usize) else {
                continue;
            };
            if d.strands.share <= 0.0 {
                continue;
            }
            frame.objects.bind(pass, 2, i as usize);
            self.record(pass, d.fur, &d.strands, stats);
        }
    }
}
