//! ShellPass and FinPass: the fur. Both blend over the opaque skin with depth test on and depth
//! write off; fins first, then the shells innermost first (NVIDIA's 2007 order), so each shell
//! blends over the ones below it.

use crate::gpu_mesh::{GpuAttributes, GpuVertex};
use crate::layouts::Layouts;
use crate::target::{frame_depth, frame_multisample};

#[allow(clippy::too_many_arguments)] // one descriptor's worth of choices, each named at the call
fn blended_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    color_format: wgpu::TextureFormat,
    cull_mode: Option<wgpu::Face>,
    alpha_to_coverage: bool,
    vs_entry: &str,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vs_entry),
            compilation_options: Default::default(),
            buffers,
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: color_format,
                blend: if alpha_to_coverage {
                    None
                } else {
                    Some(wgpu::BlendState::ALPHA_BLENDING)
                },
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            front_face: wgpu::FrontFace::Ccw,
            cull_mode,
            ..Default::default()
        },
        // Alpha-to-coverage resolves order by depth, so it writes depth; blending must not.
        depth_stencil: frame_depth(alpha_to_coverage, wgpu::CompareFunction::Less),
        multisample: frame_multisample(alpha_to_coverage),
        multiview_mask: None,
        cache: None,
    })
}

/// Shells that cast into the shadow map (at most; spread evenly from the root to the tip, each
/// standing for its share of the shells with its opacity raised to match).
pub const FUR_SHADOW_LAYERS: u32 = 8;

#[derive(Debug)]
pub struct ShellPass {
    pub pipeline: wgpu::RenderPipeline,
    pub pipeline_a2c: wgpu::RenderPipeline,
    /// Depth only, into the shadow map: shells as hashed alpha-tested casters (`vs_shadow`,
    /// `fs_shadow` in shells.wgsl).
    pub shadow_pipeline: wgpu::RenderPipeline,
}

impl ShellPass {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        color_format: wgpu::TextureFormat,
    ) -> ShellPass {
        let source = crate::shaders::shells();
        ShellPass {
            pipeline: Self::pipeline(
                device,
                layouts,
                color_format,
                "ShellPass",
                &source,
                false,
                None,
            ),
            pipeline_a2c: Self::pipeline(
                device,
                layouts,
                color_format,
                "ShellPass::a2c",
                &source,
                true,
                None,
            ),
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
    pub fn pipeline(
        device: &wgpu::Device,
        layouts: &Layouts,
        color_format: wgpu::TextureFormat,
        label: &str,
        source: &str,
        alpha_to_coverage: bool,
        skin_layout: Option<&wgpu::BindGroupLayout>,
    ) -> wgpu::RenderPipeline {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(&format!("{label}::shader")),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(&format!("{label}::layout")),
            bind_group_layouts: &[
                Some(&layouts.frame),
                Some(&layouts.fur),
                Some(&layouts.object),
                skin_layout,
            ],
            immediate_size: 0,
        });
        let buffers = [Some(GpuVertex::LAYOUT), Some(GpuAttributes::LAYOUT)];
        blended_pipeline(
            device,
            &format!("{label}::pipeline"),
            &layout,
            &module,
            &buffers,
            color_format,
            Some(wgpu::Face::Back),
            alpha_to_coverage,
            if skin_layout.is_some() {
                "vs_legacy"
            } else {
                "vs_main"
            },
        )
    }
}

#[derive(Debug)]
pub struct FinPass {
    pub pipeline: wgpu::RenderPipeline,
}

impl FinPass {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        color_format: wgpu::TextureFormat,
    ) -> FinPass {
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
        let pipeline = blended_pipeline(
            device,
            "FinPass::pipeline",
            &layout,
            &module,
            &[],
            color_format,
            None,
            false,
            "vs_main",
        );
        FinPass { pipeline }
    }
}

/// The 2002 way, for comparison benchmarks: opaque skin and shells re-skinned in the vertex
/// shader, one draw call per shell, no compute pre-pass (and no fins, which makes the
/// comparison conservative: the modern path draws fins too).
#[derive(Debug)]
pub struct LegacyPasses {
    pub mesh: wgpu::RenderPipeline,
    pub shells: wgpu::RenderPipeline,
}

impl LegacyPasses {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        skin_layout: &wgpu::BindGroupLayout,
        color_format: wgpu::TextureFormat,
    ) -> LegacyPasses {
        LegacyPasses {
            mesh: crate::passes::mesh::MeshPass::pipeline(
                device,
                layouts,
                color_format,
                "LegacyPasses::mesh",
                crate::shaders::legacy_mesh(),
                Some(skin_layout),
            ),
            shells: ShellPass::pipeline(
                device,
                layouts,
                color_format,
                "LegacyPasses::shells",
                &crate::shaders::legacy_shells(),
                false,
                Some(skin_layout),
            ),
        }
    }
}
