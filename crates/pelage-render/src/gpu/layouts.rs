//! Every bind group layout, made once in one place. Group 0 = frame/view, 1 = material,
//! 2 = object (dynamic offset into one uniform buffer).

use crate::gpu::uniforms::FrameUniforms;
use crate::gpu::uniforms::FurUniforms;
use crate::gpu::uniforms::MaterialUniforms;
use crate::gpu::uniforms::ObjectUniforms;
use crate::gpu::uniforms::StrandUniforms;

/// The bind group layouts every pipeline is made with (cloned handles share the same layouts).
#[derive(Debug, Clone)]
pub struct Layouts {
    /// Group 0: frame uniforms, shadow map, comparison sampler, the body's shadow map.
    pub frame: wgpu::BindGroupLayout,
    /// Group 1 of opaque surfaces: uniforms, base colour, sampler, normal and specular maps.
    pub material: wgpu::BindGroupLayout,
    /// Group 2: one object's uniforms at a dynamic offset.
    pub object: wgpu::BindGroupLayout,
    /// Group 1 of the fur passes: uniforms, volume (2D array), fin texture, colour map, sampler,
    /// the simulated tip offsets (vertex storage).
    pub fur: wgpu::BindGroupLayout,
    /// Group 3 of the fin pass: skinned vertices, attributes and fin edges as storage.
    pub fin_geometry: wgpu::BindGroupLayout,
    /// Group 3 of the strand draw: strand uniforms, the points the compute step wrote (vertex
    /// storage).
    pub strands: wgpu::BindGroupLayout,
    /// Group 3 of the strands' compute step: strand uniforms, roots, shapes, skinned vertices,
    /// attributes (read), points (written).
    pub strand_expand: wgpu::BindGroupLayout,
    /// Group 3 of the ray-marched fur's exit pass: each vertex's march terms (uv scales,
    /// curvature; vertex storage).
    pub raymarch: wgpu::BindGroupLayout,
    /// Group 3 of the ray-marched fur's draw: the march terms and the exit distances (the
    /// nearest back face of the fur's boundary per pixel).
    pub raymarch_draw: wgpu::BindGroupLayout,
}

/// The stages that shade: the fragment stages, the strands' compute step, which lights their
/// points, and the shells' vertex stage, which evaluates the slowly varying light terms (the
/// light's maps, the fur's colour map and their samplers).
const SHADING: wgpu::ShaderStages = wgpu::ShaderStages::FRAGMENT
    .union(wgpu::ShaderStages::COMPUTE)
    .union(wgpu::ShaderStages::VERTEX);

fn texture_entry(
    binding: u32,
    view_dimension: wgpu::TextureViewDimension,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: SHADING,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension,
            multisampled: false,
        },
        count: None,
    }
}

/// A depth texture read with a comparison sampler (a shadow map), fragment stage.
fn depth_texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: SHADING,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Depth,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A read-only storage buffer seen by the vertex stage (vertex pulling).
pub(crate) fn vertex_storage_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only: true },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A storage buffer of a compute pass.
pub(crate) fn compute_storage_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A uniform buffer of `size` bytes of a compute pass.
pub(crate) fn compute_uniform_entry(binding: u32, size: usize) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        visibility: wgpu::ShaderStages::COMPUTE,
        ..uniform_entry(binding, size, false)
    }
}

/// A compute pipeline of entry point `cs_main` in WGSL `source` over one bind group `layout`.
pub(crate) fn compute_pipeline(
    device: &wgpu::Device,
    label: &str,
    source: &str,
    layout: &wgpu::BindGroupLayout,
) -> wgpu::ComputePipeline {
    let (module, pipeline_layout) = module_and_layout(device, label, source, &[Some(layout)]);
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(&format!("{label}::pipeline")),
        layout: Some(&pipeline_layout),
        module: &module,
        entry_point: Some("cs_main"),
        compilation_options: Default::default(),
        cache: None,
    })
}

/// A uniform buffer every stage reads (the strands' compute step reads the frame, fur and
/// object uniforms too).
fn uniform_entry(binding: u32, size: usize, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT.union(wgpu::ShaderStages::COMPUTE),
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: wgpu::BufferSize::new(size as u64),
        },
        count: None,
    }
}

impl Layouts {
    /// Makes every layout on `device`.
    pub fn new(device: &wgpu::Device) -> Layouts {
        let frame = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("Layouts::frame"),
            entries: &[
                uniform_entry(0, size_of::<FrameUniforms>(), false),
                depth_texture_entry(1),
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: SHADING,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                    count: None,
                },
                depth_texture_entry(3),
                texture_entry(4, wgpu::TextureViewDimension::D2),
                wgpu::BindGroupLayoutEntry {
                    binding: 5,
                    visibility: SHADING,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 6,
                    visibility: SHADING,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let material = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("Layouts::material"),
            entries: &[
                uniform_entry(0, size_of::<MaterialUniforms>(), false),
                texture_entry(1, wgpu::TextureViewDimension::D2),
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: SHADING,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
                texture_entry(3, wgpu::TextureViewDimension::D2),
                texture_entry(4, wgpu::TextureViewDimension::D2),
            ],
        });
        let object = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("Layouts::object"),
            entries: &[uniform_entry(0, size_of::<ObjectUniforms>(), true)],
        });
        let fur = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("Layouts::fur"),
            entries: &[
                uniform_entry(0, size_of::<FurUniforms>(), false),
                texture_entry(1, wgpu::TextureViewDimension::D2Array),
                texture_entry(2, wgpu::TextureViewDimension::D2),
                texture_entry(3, wgpu::TextureViewDimension::D2),
                wgpu::BindGroupLayoutEntry {
                    binding: 4,
                    visibility: SHADING,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
                // The tips: read by the vertex stages and by the strands' compute step.
                wgpu::BindGroupLayoutEntry {
                    visibility: wgpu::ShaderStages::VERTEX.union(wgpu::ShaderStages::COMPUTE),
                    ..vertex_storage_entry(5)
                },
                // The groom per vertex (comb, length): as the tips.
                wgpu::BindGroupLayoutEntry {
                    visibility: wgpu::ShaderStages::VERTEX.union(wgpu::ShaderStages::COMPUTE),
                    ..vertex_storage_entry(6)
                },
                // The groom's shape and tint maps, read per fragment.
                texture_entry(7, wgpu::TextureViewDimension::D2),
                texture_entry(8, wgpu::TextureViewDimension::D2),
            ],
        });
        let fin_geometry = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("Layouts::fin_geometry"),
            entries: &[
                vertex_storage_entry(0),
                vertex_storage_entry(1),
                vertex_storage_entry(2),
            ],
        });
        let strand_uniforms = uniform_entry(0, size_of::<StrandUniforms>(), false);
        let strands = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("Layouts::strands"),
            entries: &[strand_uniforms, vertex_storage_entry(1)],
        });
        let strand_expand = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("Layouts::strand_expand"),
            entries: &[
                strand_uniforms,
                compute_storage_entry(1, true),
                compute_storage_entry(2, true),
                compute_storage_entry(3, true),
                compute_storage_entry(4, true),
                compute_storage_entry(5, false),
            ],
        });
        let raymarch = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("Layouts::raymarch"),
            entries: &[vertex_storage_entry(0)],
        });
        let raymarch_draw = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("Layouts::raymarch_draw"),
            entries: &[
                vertex_storage_entry(0),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
            ],
        });
        Layouts {
            raymarch,
            raymarch_draw,
            frame,
            material,
            object,
            fur,
            fin_geometry,
            strands,
            strand_expand,
        }
    }

    /// A group 0 bind group: `uniforms` ([`FrameUniforms`]) and the light's maps.
    pub fn frame_bind_group(
        &self,
        device: &wgpu::Device,
        label: &str,
        uniforms: &wgpu::Buffer,
        maps: &ShadowMaps<'_>,
    ) -> wgpu::BindGroup {
        bind_in_order(
            device,
            label,
            &self.frame,
            &[
                uniforms.as_entire_binding(),
                wgpu::BindingResource::TextureView(maps.shadow),
                wgpu::BindingResource::Sampler(maps.comparison),
                wgpu::BindingResource::TextureView(maps.body),
                wgpu::BindingResource::TextureView(maps.fur_opacity),
                wgpu::BindingResource::TextureView(maps.fur_depth),
                wgpu::BindingResource::Sampler(maps.linear),
            ],
        )
    }
}

/// The light's maps a frame bind group holds (group 0, bindings 1-6). Where a map is not
/// there, or is the one being drawn, a 1x1 stand-in takes its place.
#[derive(Debug, Clone, Copy)]
pub struct ShadowMaps<'a> {
    /// Depth of every caster, read by opaque surfaces (binding 1).
    pub shadow: &'a wgpu::TextureView,
    /// The comparison sampler of the depth maps (binding 2).
    pub comparison: &'a wgpu::Sampler,
    /// Depth of the opaque casters only, read by the fur and the skin under it (binding 3).
    pub body: &'a wgpu::TextureView,
    /// The deep opacity map's layers, `Rgba16Float` (binding 4).
    pub fur_opacity: &'a wgpu::TextureView,
    /// Depth of the fur's nearest surface from the light, the deep opacity map's origin
    /// (`R32Float`, binding 5).
    pub fur_depth: &'a wgpu::TextureView,
    /// A linear, clamping sampler for the opacity map (binding 6).
    pub linear: &'a wgpu::Sampler,
}

/// A bind group of `layout` with `resources` at bindings 0, 1, 2, ... in order.
pub fn bind_in_order(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    resources: &[wgpu::BindingResource<'_>],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry<'_>> = (resources.iter().enumerate())
        .map(|(i, r)| wgpu::BindGroupEntry {
            binding: i as u32,
            resource: r.clone(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &entries,
    })
}

/// A shader module from WGSL `source` and a pipeline layout of `groups`, named after `label`.
pub fn module_and_layout(
    device: &wgpu::Device,
    label: &str,
    source: &str,
    groups: &[Option<&wgpu::BindGroupLayout>],
) -> (wgpu::ShaderModule, wgpu::PipelineLayout) {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(&format!("{label}::shader")),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(&format!("{label}::layout")),
        bind_group_layouts: groups,
        immediate_size: 0,
    });
    (module, layout)
}
