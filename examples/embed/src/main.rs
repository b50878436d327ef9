//! A plain wgpu program that draws pelage fur into its own render pass.
//!
//! Everything here belongs to the host: the instance, adapter and device; the sphere's vertex
//! and index buffers; the opaque pipeline and its WGSL; the render pass, with the host's own
//! formats (sRGB colour, `Depth24Plus`, no MSAA). pelage adds one [`FurRenderer`] for those
//! formats, one [`GpuFur`](pelage_render::GpuFur) over the host's vertex buffer, and the
//! renderer's four phases a frame: `prepare` first; `record_shadow_casters` inside the host's
//! shadow-map pass (hashed fur shadows); `record_pre_passes` after the host's shadow map and
//! before its colour pass (the deep opacity map, the strands' geometry, the ray march's exit
//! distances); `record` inside the colour pass after the opaque draws.
//!
//! `fur-in-your-pass [OUT.png] [--no-fur] [--technique shells|strands|raymarch] [--shadows]
//! [--reversed-depth]` writes a 256x256 PNG (default `fur-in-your-pass.png`). `--reversed-depth`
//! makes the host keep its depth reversed (1 near, 0 far, cleared to 0, tested with `Greater`,
//! as Bevy does) and tells the fur so ([`TargetFormat::reversed_depth`]): the picture is the
//! same. `--technique strands` adds single
//! hairs at the outline, `raymarch` marches the coat per pixel instead of slicing it into
//! shells; `--shadows` draws the host's own shadow map from the light, which the fur reads, with
//! the fur shadowing itself through the deep opacity map where the adapter can draw one (else
//! as hashed casters in the host's map).

use glam::{Mat4, Vec3, Vec4};
use pelage_core::camera::Camera;
use pelage_core::fur::{self, FurParams};
use pelage_core::fur_look::FurLook;
use pelage_render::{
    FrameStats, FurDesc, FurDraws, FurInstance, FurRenderer, FurShadow, FurView, GpuFurTextures,
    GpuVertex, NoHooks, TargetFormat,
};
use std::error::Error;
use wgpu::util::DeviceExt;

const SIZE: u32 = 256;
const COLOR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;

/// The host's own opaque shader: a lit sphere.
const HOST_WGSL: &str = r#"
struct Host { view_proj: mat4x4<f32>, light: vec4<f32>, light_view_proj: mat4x4<f32> };
@group(0) @binding(0) var<uniform> host: Host;
struct In { @location(0) position: vec4<f32>, @location(1) normal: vec4<f32> };
struct Out { @builtin(position) clip: vec4<f32>, @location(0) normal: vec3<f32> };
@vertex fn vs(v: In) -> Out {
    var o: Out;
    o.clip = host.view_proj * vec4<f32>(v.position.xyz, 1.0);
    o.normal = v.normal.xyz;
    return o;
}
@vertex fn vs_light(v: In) -> @builtin(position) vec4<f32> {
    return host.light_view_proj * vec4<f32>(v.position.xyz, 1.0);
}
@fragment fn fs(i: Out) -> @location(0) vec4<f32> {
    let d = max(dot(normalize(i.normal), host.light.xyz), 0.0);
    return vec4<f32>(vec3<f32>(0.22, 0.15, 0.1) * (0.3 + 0.7 * d), 1.0);
}
"#;

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let with_fur = !args.iter().any(|a| a == "--no-fur");
    let shadows = args.iter().any(|a| a == "--shadows");
    let reversed = args.iter().any(|a| a == "--reversed-depth");
    // Reversed depth: clip z' = w - z (1 at the near plane, 0 at the far one).
    let flip = if reversed {
        Mat4::from_cols(
            Vec4::X,
            Vec4::Y,
            Vec4::new(0.0, 0.0, -1.0, 0.0),
            Vec4::new(0.0, 0.0, 1.0, 1.0),
        )
    } else {
        Mat4::IDENTITY
    };
    let technique = match args.iter().position(|a| a == "--technique") {
        Some(i) => args.get(i + 1).map(String::as_str).unwrap_or(""),
        None => "shells",
    };
    if !["shells", "strands", "raymarch"].contains(&technique) {
        return Err(
            format!("--technique takes shells, strands or raymarch, not {technique:?}").into(),
        );
    }
    let out = (args.iter().enumerate())
        .find(|(i, a)| {
            !a.starts_with("--")
                && args
                    .get(i.wrapping_sub(1))
                    .is_none_or(|p| p != "--technique")
        })
        .map(|(_, a)| a.clone())
        .unwrap_or_else(|| "fur-in-your-pass.png".into());

    // The host's device.
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter =
        pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))?;
    let (device, queue) =
        pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor::default()))?;

    // The host's mesh, in its own buffers. The vertex buffer uses pelage's 48-byte layout
    // (position, normal, tangent) and STORAGE usage, so the fur can read it too.
    let mesh = pelage_core::procedural::uv_sphere(1.0, 48, 24);
    let vertices: Vec<GpuVertex> = (0..mesh.vertex_count())
        .map(|i| GpuVertex {
            position: mesh.positions[i].extend(1.0).to_array(),
            normal: mesh.normals[i].extend(0.0).to_array(),
            tangent: mesh.tangents[i].to_array(),
        })
        .collect();
    let vertex_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("host::vertices"),
        contents: bytemuck::cast_slice(&vertices),
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::STORAGE,
    });
    let index_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("host::indices"),
        contents: bytemuck::cast_slice(&mesh.indices),
        usage: wgpu::BufferUsages::INDEX,
    });

    // The host's camera and its opaque pipeline.
    let camera = Camera::look_at(Vec3::new(0.0, 0.6, 3.2), Vec3::ZERO);
    let light = Vec3::new(-0.4, 0.8, 0.6).normalize();
    // The host's light: an orthographic box around the sphere, looking down the light.
    let light_view = glam::camera::rh::view::look_at_mat4(light * 3.0, Vec3::ZERO, Vec3::Y);
    let ortho = glam::camera::rh::proj::directx::orthographic(-1.6, 1.6, -1.6, 1.6, 0.5, 5.5);
    let light_view_proj = ortho * light_view;
    let host_uniforms: [Vec4; 9] = {
        let m = (flip * camera.view_projection(1.0)).to_cols_array_2d();
        let l = light_view_proj.to_cols_array_2d();
        [
            m[0].into(),
            m[1].into(),
            m[2].into(),
            m[3].into(),
            light.extend(0.0),
            l[0].into(),
            l[1].into(),
            l[2].into(),
            l[3].into(),
        ]
    };
    let host_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("host::uniforms"),
        contents: bytemuck::cast_slice(&host_uniforms),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let host_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("host::layout"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    });
    let host_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("host::bind_group"),
        layout: &host_layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: host_buffer.as_entire_binding(),
        }],
    });
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("host::shader"),
        source: wgpu::ShaderSource::Wgsl(HOST_WGSL.into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("host::pipeline_layout"),
        bind_group_layouts: &[Some(&host_layout)],
        immediate_size: 0,
    });
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("host::pipeline"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs"),
            compilation_options: Default::default(),
            buffers: &[Some(GpuVertex::LAYOUT)],
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[Some(COLOR.into())],
        }),
        primitive: wgpu::PrimitiveState {
            cull_mode: Some(wgpu::Face::Back),
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH,
            depth_write_enabled: Some(true),
            depth_compare: Some(if reversed {
                wgpu::CompareFunction::Greater
            } else {
                wgpu::CompareFunction::Less
            }),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    });

    // The host's shadow map: depth from the light, a format the fur can read.
    const SHADOW: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
    const SHADOW_SIZE: u32 = 1024;
    let shadow_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("host::shadow_pipeline"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_light"),
            compilation_options: Default::default(),
            buffers: &[Some(GpuVertex::LAYOUT)],
        },
        fragment: None,
        primitive: Default::default(),
        depth_stencil: Some(wgpu::DepthStencilState {
            format: SHADOW,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::LessEqual),
            stencil: Default::default(),
            bias: wgpu::DepthBiasState {
                constant: 2,
                slope_scale: 2.0,
                clamp: 0.0,
            },
        }),
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    });
    let shadow_map = device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("host::shadow_map"),
            size: wgpu::Extent3d {
                width: SHADOW_SIZE,
                height: SHADOW_SIZE,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: SHADOW,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        })
        .create_view(&Default::default());

    // pelage: a fur renderer for the host's pass, a small bake, fur over the host's buffer.
    let mut fur_renderer = FurRenderer::new(
        &device,
        TargetFormat {
            color: COLOR,
            depth: DEPTH,
            samples: 1,
            reversed_depth: reversed,
        },
    );
    let bake = fur::bake(&FurParams {
        density: 6000,
        slices: 16,
        width: 128,
        height: 128,
        ..FurParams::default()
    })?;
    let textures = GpuFurTextures::new(&device, &queue, &bake);
    let look = FurLook {
        shells: 16,
        tiling: 3.0,
        raymarch: technique == "raymarch",
        strands: if technique == "strands" { 6000 } else { 0 },
        ..FurLook::default()
    };
    let desc = FurDesc {
        textures: &textures,
        look: &look,
        length: 0.12,
        mesh: &mesh,
        color_map: None,
        base_color: Vec4::new(0.75, 0.55, 0.35, 1.0),
    };
    let mut fur = fur_renderer.create_fur(&device, &queue, &desc, &vertex_buffer)?;
    if look.strands > 0 {
        let strands =
            fur::strands::grow(&mesh, &bake.params, look.strands, look.strand_segments, 7)?;
        fur.set_strands(&device, fur_renderer.layouts(), &mesh, Some(&strands));
    }
    // The fur reads the host's shadow map; with the deep opacity map (where the adapter can
    // draw it) the fur also shadows itself and needs no casters in the host's map.
    let deep = shadows && pelage_render::deep_opacity_support(&adapter, device.features()).is_ok();
    if shadows {
        fur_renderer.set_shadow_map(&device, Some(&shadow_map));
    }
    if deep {
        fur_renderer.enable_deep_opacity(&device);
    }

    // One frame: upload the fur's view, then the host's pass with the fur recorded last.
    let mut view = FurView::new(&camera, SIZE, SIZE);
    view.view_proj = flip * view.view_proj;
    view.light.direction = light;
    if shadows {
        view.shadow = Some(FurShadow {
            light_view_proj,
            texel: 1.0 / SHADOW_SIZE as f32,
            normal_offset: 1.5 * 3.2 / SHADOW_SIZE as f32,
        });
    }
    // How long the fur is on screen (its level of detail: how many shells to draw, whether
    // fins): its length seen from the camera's distance to the sphere.
    let pixels = pelage_render::fur_pixels(
        &view.view_proj,
        &view.view,
        desc.length,
        camera.eye.length(),
        SIZE,
    );
    let draws = FurDraws::new(vec![FurInstance::new(&fur, Mat4::IDENTITY, pixels)]);
    // Phase 1: prepare.
    fur_renderer.prepare(&device, &queue, &view, &draws);
    let texture = |format, usage| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: Some("host::target"),
            size: wgpu::Extent3d {
                width: SIZE,
                height: SIZE,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    };
    let color = texture(
        COLOR,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    );
    let depth = texture(DEPTH, wgpu::TextureUsages::RENDER_ATTACHMENT);
    let (color_view, depth_view) = (
        color.create_view(&Default::default()),
        depth.create_view(&Default::default()),
    );
    let mut enc = device.create_command_encoder(&Default::default());
    let mut stats = FrameStats::default();
    if shadows {
        // The host's shadow pass, with phase 3 (the fur's hashed casters) where there is no
        // deep opacity map.
        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("host::shadow_pass"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &shadow_map,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&shadow_pipeline);
        pass.set_bind_group(0, &host_group, &[]);
        pass.set_vertex_buffer(0, vertex_buffer.slice(..));
        pass.set_index_buffer(index_buffer.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.indices.len() as u32, 0, 0..1);
        if with_fur && !deep {
            fur_renderer.record_shadow_casters(&mut pass, &draws, &mut stats);
        }
    }
    if with_fur {
        // Phase 2: the fur's pre-passes (deep opacity map, strands' geometry, ray-march exits).
        fur_renderer.record_pre_passes(&mut enc, &draws, &mut NoHooks, &mut stats);
    }
    {
        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("host::pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &color_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: 0.02,
                        g: 0.03,
                        b: 0.05,
                        a: 1.0,
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(if reversed { 0.0 } else { 1.0 }),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &host_group, &[]);
        pass.set_vertex_buffer(0, vertex_buffer.slice(..));
        pass.set_index_buffer(index_buffer.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.indices.len() as u32, 0, 0..1);
        if with_fur {
            // Phase 4: strands, fins, then the coat, after the host's opaque draws.
            let s = fur_renderer.record(&mut pass, &draws);
            println!(
                "fur ({technique}{}): {} shells, {} fins, {} strands, {} draw calls",
                if deep {
                    ", deep opacity shadows"
                } else if shadows {
                    ", hashed shadows"
                } else {
                    ""
                },
                s.shells,
                s.fins,
                s.strands,
                s.draw_calls + stats.draw_calls
            );
        }
    }

    // Read the image back and write it.
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("host::readback"),
        size: (SIZE * SIZE * 4) as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    enc.copy_texture_to_buffer(
        color.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(SIZE * 4),
                rows_per_image: Some(SIZE),
            },
        },
        color.size(),
    );
    queue.submit([enc.finish()]);
    let slice = readback.slice(..);
    slice.map_async(wgpu::MapMode::Read, |_| {});
    device.poll(wgpu::PollType::wait_indefinitely())?;
    let pixels = slice.get_mapped_range()?.to_vec();
    image::save_buffer(&out, &pixels, SIZE, SIZE, image::ExtendedColorType::Rgba8)?;
    println!("wrote {out}");
    Ok(())
}
