//! ShellPass and FinPass: the fur. Both blend over the opaque skin with depth test on and depth
//! write off; fins first, then the shells innermost first (NVIDIA's 2007 order), so each shell
//! blends over the ones below it. Both are driven by [`crate::FurRenderer`], which binds the
//! frame (group 0) and object slots (group 2) before calling them.

use crate::fur::GpuFur;
use crate::gpu_mesh::{GpuAttributes, GpuVertex};
use crate::layouts::{Layouts, module_and_layout};
use crate::target::TargetFormat;
use pelage_core::scene_graph::FrameStats;
use std::sync::OnceLock;

/// Which shading a fur or surface pipeline is specialised for (the `override` constants of
/// common.wgsl): software rasterisers pay for both sides of a branch on a uniform, so each
/// combination is its own pipeline and a frame draws with the one it needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShadeVariant {
    /// The 2002 lighting (Kajiya-Kay) instead of the two-lobe model.
    pub kajiya_kay: bool,
    /// Shadows from the deep opacity map instead of the hashed casters' map.
    pub deep_shadows: bool,
}

impl ShadeVariant {
    /// Every variant, in [`ShadeVariant::index`] order.
    pub const ALL: [ShadeVariant; 4] = [
        ShadeVariant::new(false, false),
        ShadeVariant::new(false, true),
        ShadeVariant::new(true, false),
        ShadeVariant::new(true, true),
    ];

    /// The variant of these choices.
    pub const fn new(kajiya_kay: bool, deep_shadows: bool) -> ShadeVariant {
        ShadeVariant {
            kajiya_kay,
            deep_shadows,
        }
    }

    /// Position in [`ShadeVariant::ALL`].
    pub fn index(self) -> usize {
        usize::from(self.kajiya_kay) * 2 + usize::from(self.deep_shadows)
    }

    /// The pipeline constants that select it.
    pub fn constants(self) -> [(&'static str, f64); 2] {
        [
            ("KAJIYA_KAY", f64::from(u8::from(self.kajiya_kay))),
            ("DEEP_SHADOWS", f64::from(u8::from(self.deep_shadows))),
        ]
    }
}

/// A pipeline per [`ShadeVariant`], each made the first time a frame asks for it (a renderer
/// that never draws the 2002 look never compiles it; the software drivers take a while per
/// pipeline).
pub struct Variants<P = wgpu::RenderPipeline> {
    make: Box<dyn Fn(ShadeVariant) -> P + Send + Sync>,
    made: [OnceLock<P>; 4],
}

impl<P> std::fmt::Debug for Variants<P> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let made: Vec<_> = (ShadeVariant::ALL.iter())
            .filter(|v| self.made[v.index()].get().is_some())
            .collect();
        f.debug_struct("Variants").field("made", &made).finish()
    }
}

impl<P> Variants<P> {
    /// Variants made by `make` when first asked for.
    pub fn new(make: impl Fn(ShadeVariant) -> P + Send + Sync + 'static) -> Variants<P> {
        Variants {
            make: Box::new(make),
            made: Default::default(),
        }
    }

    /// The pipeline of `variant`, made now if it was not yet.
    pub fn get(&self, variant: ShadeVariant) -> &P {
        self.made[variant.index()].get_or_init(|| (self.make)(variant))
    }
}

/// Of a pass's blended and alpha-to-coverage variants, the pipeline `fur`'s look asks for (its
/// lighting model and `alpha_to_coverage`), shadowed by the deep opacity map when `deep`.
pub(crate) fn fur_pipeline<'p>(
    blended: &'p Variants,
    a2c: &'p Variants,
    fur: &GpuFur,
    deep: bool,
) -> &'p wgpu::RenderPipeline {
    let v = ShadeVariant::new(fur.look.kajiya_kay, deep);
    if fur.look.alpha_to_coverage {
        a2c.get(v)
    } else {
        blended.get(v)
    }
}

/// A blended fur pipeline; `alpha_to_coverage` makes it write depth and resolve order by
/// coverage instead of blending.
#[allow(clippy::too_many_arguments)] // one descriptor's worth of choices, each named at the call
pub(crate) fn blended_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    target: &TargetFormat,
    topology: wgpu::PrimitiveTopology,
    cull_mode: Option<wgpu::Face>,
    alpha_to_coverage: bool,
    vs_entry: &str,
    constants: &[(&str, f64)],
) -> wgpu::RenderPipeline {
    let a2c = alpha_to_coverage && target.samples > 1;
    let options = wgpu::PipelineCompilationOptions {
        constants,
        ..Default::default()
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vs_entry),
            compilation_options: options.clone(),
            buffers,
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: options,
            targets: &[Some(wgpu::ColorTargetState {
                format: target.color,
                blend: if a2c {
                    None
                } else {
                    Some(wgpu::BlendState::ALPHA_BLENDING)
                },
                // The fragment's alpha is its coverage under alpha-to-coverage: the samples it
                // covers are opaque, so it keeps the target's alpha (else a resolved image
                // would have see-through hairs).
                write_mask: if a2c {
                    wgpu::ColorWrites::COLOR
                } else {
                    wgpu::ColorWrites::ALL
                },
            })],
        }),
        primitive: wgpu::PrimitiveState {
            topology,
            front_face: wgpu::FrontFace::Ccw,
            cull_mode,
            ..Default::default()
        },
        // Alpha-to-coverage resolves order by depth, so it writes depth; blending must not.
        depth_stencil: target.depth_state(a2c, wgpu::CompareFunction::Less),
        multisample: target.multisample(a2c),
        multiview_mask: None,
        cache: None,
    })
}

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
        let source = crate::shaders::shells();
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
            depth_stencil: Some(crate::passes::shadow::caster_depth_state()),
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
        let layers = Self::shadow_layers(crate::fur::coat_layers(&fur.look)).min(lod.drawn.max(1));
        pass.draw_indexed(0..fur.geometry.index_count, 0, 0..layers);
        stats.draw_calls += 1;
    }
}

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
            source: wgpu::ShaderSource::Wgsl(crate::shaders::fins().into()),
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
