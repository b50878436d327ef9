//! RaymarchPass: ray-marched fur (`[look] raymarch`), drawn where the shells would be. Two
//! steps a frame: the exit pass draws the back faces of every ray-marched fur's boundary (the
//! surface at the hair tips) into a single-sample target, keeping per pixel the distance from
//! the eye to the nearest one (depth-tested), where a ray that entered the fur leaves it again
//! (`Rgba16Float`, renderable on GL too: the distance in two halves, a half-float and the
//! remainder, split by masking mantissa bits; GL can neither render `R32Float` here nor read a
//! depth texture by texel);
//! then one draw per fur of the boundary's front faces, whose fragments march their view rays
//! through the volume (raymarch.wgsl: how, and its sources) until the ray is opaque, reaches
//! the skin or leaves the fur. Blended (or alpha-to-coverage) as the shells are, with the same
//! shading variants; the fins, shadow casters and deep opacity map stay the shells' own.

use crate::frame::draws::FurDraws;
use crate::fur::pipelines::blended_pipeline;
use crate::fur::pipelines::fur_pipeline;
use crate::fur::shared::FurFrame;
use crate::fur::shells::ShellPass;
use crate::gpu::layouts::Layouts;
use crate::gpu::layouts::module_and_layout;
use crate::gpu::pipelines::ShadeVariant;
use crate::gpu::pipelines::Variants;
use crate::gpu::target::DEPTH_FORMAT;
use crate::gpu::target::TargetFormat;
use crate::resources::fur::GpuFur;
use crate::resources::mesh::GpuAttributes;
use crate::resources::mesh::GpuVertex;
use pelage_core::scene_graph::FrameStats;

/// The ray-march pipelines.
#[derive(Debug)]
pub struct RaymarchPass {
    /// Blended, one per [`ShadeVariant`].
    pub pipelines: Variants,
    /// Alpha-to-coverage (the look's `alpha_to_coverage` on multisampled targets).
    pub pipelines_a2c: Variants,
    /// The exit pass: back faces of the boundary, the nearest kept (depth-tested); made the
    /// first time a frame ray-marches (one pipeline whatever the shading variant), so that a
    /// renderer that never does needs no float render target.
    exit: Variants,
    /// The exit distances at the uploaded frame's size, while some fur is ray-marched.
    exits: Option<RaymarchExits>,
    /// What the exits' depth clears to: the host's far end (`TargetFormat::far_depth`).
    far_depth: f32,
    /// Each instance's draw group reading `exits` (`None` for fur that is not ray-marched).
    groups: Vec<Option<wgpu::BindGroup>>,
}

/// The exit pass's colour format: the distance as a half-float and the remainder.
pub const EXIT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// The exit pass's target: per pixel, the distance from the eye to the nearest back face of a
/// ray-marched fur's boundary (cleared to 0: none).
#[derive(Debug)]
pub struct RaymarchExits {
    /// Its size, pixels.
    pub size: (u32, u32),
    /// The distances (`EXIT_FORMAT`), read by the march.
    pub view: wgpu::TextureView,
    depth: wgpu::TextureView,
    /// What its depth is cleared to (the far end: 1, or 0 under reversed depth).
    far: f32,
}

impl RaymarchExits {
    /// An exit target of `size` pixels, its depth cleared to `far` (1; 0 for a host with
    /// reversed depth).
    pub fn new(device: &wgpu::Device, size: (u32, u32), far: f32) -> RaymarchExits {
        let extent = wgpu::Extent3d {
            width: size.0.max(1),
            height: size.1.max(1),
            depth_or_array_layers: 1,
        };
        let texture = |label, format, usage| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: extent,
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        RaymarchExits {
            size,
            view: texture(
                "RaymarchExits::distance",
                EXIT_FORMAT,
                attachment | wgpu::TextureUsages::TEXTURE_BINDING,
            ),
            depth: texture("RaymarchExits::depth", DEPTH_FORMAT, attachment),
            far,
        }
    }

    /// Begins the exit pass on this target, cleared.
    pub fn begin_pass<'e>(&self, enc: &'e mut wgpu::CommandEncoder) -> wgpu::RenderPass<'e> {
        enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("RaymarchExits::pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &self.view,
                resolve_target: None,
                depth_slice: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(self.far),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }
}

impl RaymarchPass {
    /// The ray-march pipelines for `target`.
    pub fn new(device: &wgpu::Device, layouts: &Layouts, target: &TargetFormat) -> RaymarchPass {
        let source = crate::gpu::shaders::raymarch();
        let groups = [
            Some(&layouts.frame),
            Some(&layouts.fur),
            Some(&layouts.object),
            Some(&layouts.raymarch_draw),
        ];
        let (module, layout) = module_and_layout(device, "RaymarchPass", &source, &groups);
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
                    &v.constants(),
                )
            })
        };
        let (_, exit_layout) = module_and_layout(
            device,
            "RaymarchPass::exit",
            &source,
            &[
                Some(&layouts.frame),
                Some(&layouts.fur),
                Some(&layouts.object),
                Some(&layouts.raymarch),
            ],
        );
        let (device, module) = (device.clone(), module.clone());
        let nearer = target.nearer();
        let exit = Variants::new(move |_| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("RaymarchPass::exit_pipeline"),
                layout: Some(&exit_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(GpuVertex::LAYOUT), Some(GpuAttributes::LAYOUT)],
                },
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_exit"),
                    compilation_options: Default::default(),
                    targets: &[Some(EXIT_FORMAT.into())],
                }),
                primitive: wgpu::PrimitiveState {
                    cull_mode: Some(wgpu::Face::Front),
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    // The nearest back face, in the host's depth order.
                    depth_compare: Some(nearer),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                multiview_mask: None,
                cache: None,
            })
        });
        RaymarchPass {
            pipelines: each(false),
            pipelines_a2c: each(true),
            exit,
            exits: None,
            far_depth: target.far_depth(),
            groups: Vec::new(),
        }
    }

    /// The exit pass's pipeline (made now if it was not yet).
    pub fn exit_pipeline(&self) -> &wgpu::RenderPipeline {
        self.exit.get(ShadeVariant::new(false, false))
    }

    /// The draw's group 3 for `fur` reading `exits`.
    pub fn draw_group(
        device: &wgpu::Device,
        layouts: &Layouts,
        fur: &GpuFur,
        exits: &RaymarchExits,
    ) -> wgpu::BindGroup {
        crate::gpu::layouts::bind_in_order(
            device,
            "RaymarchPass::draw_group",
            &layouts.raymarch_draw,
            &[
                fur.march_terms.as_entire_binding(),
                wgpu::BindingResource::TextureView(&exits.view),
            ],
        )
    }

    /// Records `fur`'s boundary into the exit pass (pipeline
    /// [`RaymarchPass::exit_pipeline`] set, groups 0 and 2
    /// bound by the caller).
    pub fn record_exit(pass: &mut wgpu::RenderPass<'_>, fur: &GpuFur, stats: &mut FrameStats) {
        ShellPass::bind_fur(pass, fur);
        pass.set_bind_group(3, &fur.march_bind_group, &[]);
        pass.draw_indexed(0..fur.geometry.index_count, 0, 0..1);
        stats.draw_calls += 1;
    }

    /// Records `fur`'s ray-marched layer (groups 0 and 2 bound by the caller; `group` from
    /// [`RaymarchPass::draw_group`]), lit as its look says and shadowed by the deep opacity map
    /// when `deep_shadows`.
    pub fn record(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        fur: &GpuFur,
        group: &wgpu::BindGroup,
        deep_shadows: bool,
        stats: &mut FrameStats,
    ) {
        let pipeline = fur_pipeline(&self.pipelines, &self.pipelines_a2c, fur, deep_shadows);
        pass.set_pipeline(pipeline);
        ShellPass::bind_fur(pass, fur);
        pass.set_bind_group(3, group, &[]);
        pass.draw_indexed(0..fur.geometry.index_count, 0, 0..1);
        stats.draw_calls += 1;
        stats.shells += 1;
        stats.triangles += fur.triangle_count();
    }
}

impl RaymarchPass {
    /// Prepare phase: exit distances at `size` (the target's) and each ray-marched instance's
    /// draw group, while some fur of `draws` is ray-marched; nothing held otherwise.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        layouts: &Layouts,
        draws: &FurDraws<'_>,
        size: (u32, u32),
    ) {
        if !draws.instances.iter().any(|d| d.fur.look.raymarch) {
            self.exits = None;
            self.groups.clear();
            return;
        }
        if self.exits.as_ref().is_none_or(|e| e.size != size) {
            self.exits = Some(RaymarchExits::new(device, size, self.far_depth));
        }
        let exits = self.exits.as_ref().expect("made above");
        self.groups = (draws.instances.iter())
            .map(|d| (d.fur.look.raymarch).then(|| Self::draw_group(device, layouts, d.fur, exits)))
            .collect();
    }

    /// Pre-pass phase: the exit pass (the back faces of every ray-marched boundary in view,
    /// their nearest distance per pixel), after skinning and the dynamics and before the pass
    /// that draws the fur; nothing when no fur is ray-marched.
    pub fn record_exits(
        &self,
        enc: &mut wgpu::CommandEncoder,
        frame: &FurFrame<'_>,
        draws: &FurDraws<'_>,
        stats: &mut FrameStats,
    ) {
        let Some(exits) = &self.exits else {
            return;
        };
        let mut pass = exits.begin_pass(enc);
        pass.set_pipeline(self.exit_pipeline());
        pass.set_bind_group(0, frame.group, &[]);
        for &i in &draws.visible {
            let Some(d) = draws.instances.get(i as usize) else {
                continue;
            };
            if d.fur.look.raymarch && draws.shells {
                frame.objects.bind(&mut pass, 2, i as usize);
                Self::record_exit(&mut pass, d.fur, stats);
            }
        }
    }

    /// Instance `i`'s ray-marched layer (the prepare phase made its group), groups 0 and 2
    /// bound by the caller.
    pub fn record_instance(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        i: usize,
        fur: &GpuFur,
        deep_shadows: bool,
        stats: &mut FrameStats,
    ) {
        if let Some(Some(group)) = self.groups.get(i) {
            self.record(pass, fur, group, deep_shadows, stats);
        }
    }
}
