//! MeshPass: opaque, lit, depth-tested surfaces (skin, ground, props).

use crate::gpu_mesh::{GpuAttributes, GpuVertex};
use crate::layouts::Layouts;
use crate::target::{frame_depth, frame_multisample};

#[derive(Debug)]
pub struct MeshPass {
    pub pipeline: wgpu::RenderPipeline,
    /// For the skin under fur (`fs_under_fur`: the body's shadow map).
    pub pipeline_under_fur: wgpu::RenderPipeline,
}

impl MeshPass {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        color_format: wgpu::TextureFormat,
    ) -> MeshPass {
        let pipeline = Self::pipeline(
            device,
            layouts,
            color_format,
            "MeshPass",
            crate::shaders::mesh(),
            None,
        );
        let pipeline_under_fur = Self::pipeline_with(
            device,
            layouts,
            color_format,
            "MeshPass::under_fur",
            crate::shaders::mesh(),
            None,
            "fs_under_fur",
        );
        MeshPass {
            pipeline,
            pipeline_under_fur,
        }
    }

    /// The pass's pipeline from `source`; with `skin_layout` it is the 2002-style variant that
    /// re-skins in the vertex shader (entry `vs_legacy`, group 3 = the skin).
    pub fn pipeline(
        device: &wgpu::Device,
        layouts: &Layouts,
        color_format: wgpu::TextureFormat,
        label: &str,
        source: String,
        skin_layout: Option<&wgpu::BindGroupLayout>,
    ) -> wgpu::RenderPipeline {
        Self::pipeline_with(
            device,
            layouts,
            color_format,
            label,
            source,
            skin_layout,
            "fs_main",
        )
    }

    fn pipeline_with(
        device: &wgpu::Device,
        layouts: &Layouts,
        color_format: wgpu::TextureFormat,
        label: &str,
        source: String,
        skin_layout: Option<&wgpu::BindGroupLayout>,
        fragment_entry: &str,
    ) -> wgpu::RenderPipeline {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(&format!("{label}::shader")),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(&format!("{label}::layout")),
            bind_group_layouts: &[
                Some(&layouts.frame),
                Some(&layouts.material),
                Some(&layouts.object),
                skin_layout,
            ],
            immediate_size: 0,
        });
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
                compilation_options: Default::default(),
                buffers: &[Some(GpuVertex::LAYOUT), Some(GpuAttributes::LAYOUT)],
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(fragment_entry),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: color_format,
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
            depth_stencil: frame_depth(true, wgpu::CompareFunction::Less),
            multisample: frame_multisample(false),
            multiview_mask: None,
            cache: None,
        })
    }
}
