//! The 2002 way of drawing fur, kept for comparison benchmarks only (`pelage bench`): the skin
//! and every shell re-skinned in the vertex shader (4-matrix blend per vertex per draw), one draw
//! call per shell, no compute pre-pass, no fins (which makes the comparison conservative: the
//! modern path draws fins too). It reuses the [`Renderer`]'s uniforms, shadow maps and passes,
//! and draws the same image as [`Renderer::render`] without fins (a GPU test checks it).

use crate::frame::context::FrameContext;
use crate::frame::hooks::Mark;
use crate::frame::hooks::PassKind;
use crate::frame::scene::FrameScene;
use crate::fur::shells::ShellPass;
use crate::gpu::context::GpuContext;
use crate::gpu::error::RenderError;
use crate::gpu::pipelines::ShadeVariant;
use crate::gpu::pipelines::Variants;
use crate::gpu::target::TargetFormat;
use crate::gpu::target::TargetViews;
use crate::passes::mesh::MeshPass;
use crate::renderer::Renderer;
use crate::renderer::{clear_color, record_shadow_maps};
use crate::resources::skin::GpuSkin;
use pelage_core::scene_graph::FrameStats;

/// Pipelines of the 2002 path and the layout of its skin group (group 3).
#[derive(Debug)]
pub struct LegacyRenderer {
    /// Re-skinning surfaces, by deep opacity map (no look).
    mesh: Variants,
    /// Re-skinning shells, one per [`ShadeVariant`].
    shells: Variants,
    skin_layout: wgpu::BindGroupLayout,
}

impl LegacyRenderer {
    /// The 2002-style pipelines for `renderer`'s targets.
    pub fn new(device: &wgpu::Device, renderer: &Renderer) -> LegacyRenderer {
        let vertex_storage = crate::gpu::layouts::vertex_storage_entry;
        let skin_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("LegacyRenderer::skin_layout"),
            entries: &[vertex_storage(0), vertex_storage(1), vertex_storage(2)],
        });
        let target = TargetFormat::new(renderer.settings.color_format);
        let layouts = &renderer.layouts;
        let shells_source = crate::gpu::shaders::legacy_shells();
        let (d, l, s) = (device.clone(), layouts.clone(), skin_layout.clone());
        let mesh = Variants::new(move |v| {
            let source = crate::gpu::shaders::legacy_mesh();
            MeshPass::pipeline(&d, &l, &target, "LegacyRenderer::mesh", source, Some(&s), v)
        });
        let (d, l, s) = (device.clone(), layouts.clone(), skin_layout.clone());
        let shells = Variants::new(move |v| {
            let label = "LegacyRenderer::shells";
            ShellPass::pipeline(
                &d,
                &l,
                &target,
                label,
                &shells_source,
                false,
                Some(&s),
                &v.constants(),
            )
        });
        LegacyRenderer {
            mesh,
            shells,
            skin_layout,
        }
    }

    /// Group 3 for re-skinning `skin` in the vertex shader: its rest vertices, influences and
    /// joint matrices.
    pub fn skin_bind_group(&self, device: &wgpu::Device, skin: &GpuSkin) -> wgpu::BindGroup {
        crate::gpu::layouts::bind_in_order(
            device,
            "LegacyRenderer::skin_bind_group",
            &self.skin_layout,
            &[
                skin.rest.as_entire_binding(),
                skin.influences.as_entire_binding(),
                skin.joints.as_entire_binding(),
            ],
        )
    }

    /// Draws `scene` the 2002 way. `skins[i]` (bind groups from
    /// [`LegacyRenderer::skin_bind_group`], with each skin's vertex count) re-skins
    /// `scene.objects[i]`; objects without one are drawn as they are. `scene.skins` is not run.
    pub fn render(
        &self,
        ctx: &GpuContext,
        renderer: &mut Renderer,
        scene: &FrameScene<'_>,
        skins: &[Option<(&wgpu::BindGroup, u32)>],
        target: TargetViews<'_>,
    ) -> Result<FrameStats, RenderError> {
        let fur = renderer.prepare(ctx, scene, target.buffers);
        let r = &mut *renderer;
        let mut stats = r.list.stats;
        stats.deep_fur_shadows = r.deep_this_frame;
        let frame = FrameContext {
            scene,
            list: &r.list,
            fur: &fur,
            frame_bind_group: &r.frame_bind_group,
            objects: &r.objects,
            default_material: &r.default_material,
            deep_shadows: r.deep_this_frame,
        };
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        r.hooks.begin_frame();
        let hooks = r.hooks.as_mut();
        record_shadow_maps(&r.shadow_pass, &r.fur, hooks, &mut enc, &frame, &mut stats);
        (r.fur).record_deep_opacity(&mut enc, &fur, r.hooks.as_mut(), &mut stats);
        {
            let writes = r.hooks.timestamps(PassKind::Main, true, true);
            let mut pass = (target.buffers).begin_pass(
                &mut enc,
                "LegacyRenderer::main_pass",
                target.resolve,
                clear_color(scene),
                writes,
            );
            pass.set_bind_group(0, frame.frame_bind_group, &[]);
            for item in &frame.list.opaque {
                let i = item.id as usize;
                let o = &scene.objects[i];
                if o.fur.is_some() && !scene.fur.skin {
                    continue;
                }
                match skins.get(i).copied().flatten() {
                    Some((group, vertices)) => {
                        let v = ShadeVariant::new(false, frame.deep_shadows);
                        pass.set_pipeline(self.mesh.get(v));
                        pass.set_bind_group(3, group, &[]);
                        stats.skinned_vertices += vertices as u64;
                    }
                    None => {
                        pass.set_pipeline(r.mesh_pass.select(o.fur.is_some(), frame.deep_shadows))
                    }
                }
                MeshPass::draw_object(&mut pass, &frame, i, &mut stats);
            }
            r.hooks.mark(&mut pass, Mark::BeforeFins);
            r.hooks.mark(&mut pass, Mark::BeforeShells);
            if scene.fur.shells {
                for item in &frame.list.blended {
                    let i = item.id as usize;
                    let (Some(f), Some((group, vertices))) =
                        (scene.objects[i].fur, skins.get(i).copied().flatten())
                    else {
                        continue;
                    };
                    let v = ShadeVariant::new(f.look.kajiya_kay, frame.deep_shadows);
                    pass.set_pipeline(self.shells.get(v));
                    // One draw call per shell, each re-skinning every vertex.
                    ShellPass::bind_fur(&mut pass, f);
                    frame.objects.bind(&mut pass, 2, i);
                    pass.set_bind_group(3, group, &[]);
                    for k in 0..f.look.shells {
                        pass.draw_indexed(0..f.geometry.index_count, 0, k..k + 1);
                    }
                    stats.draw_calls += f.look.shells;
                    stats.skinned_vertices += vertices as u64 * f.look.shells as u64;
                    stats.shells += f.look.shells;
                    stats.triangles += f.triangle_count() * f.look.shells as u64;
                }
            }
            r.hooks.mark(&mut pass, Mark::AfterShells);
            r.line_pass.record(&mut pass, &frame, &mut stats);
        }
        r.hooks.end_frame(&mut enc);
        ctx.queue.submit([enc.finish()]);
        ctx.check()?;
        Ok(stats)
    }
}
