//! The Renderer: owns the passes and per-frame buffers, and draws a [`FrameScene`] into any
//! target. [`Renderer::render`] reads top to bottom as the pass order.

use crate::context::GpuContext;
use crate::error::RenderError;
use crate::frame::FrameScene;
use crate::layouts::Layouts;
use crate::material::{GpuMaterial, MaterialDesc, MaterialMaps};
use crate::passes::fur::{FinPass, LegacyPasses, ShellPass};
use crate::passes::lines::LinePass;
use crate::passes::mesh::MeshPass;
use crate::passes::shadow::{ShadowFit, ShadowPass, ShadowView, fit_shadow};
use crate::passes::skin::SkinPass;
use crate::profile::{FIN_STATS, FrameProfile, Profiler, SHELL_STATS};
use crate::target::{FrameBuffers, OffscreenTarget};
use crate::uniforms::{FrameUniforms, ObjectUniforms};
use glam::Vec4;
use pelage_core::mesh::Aabb;
use pelage_core::scene_graph::{Frustum, transform_aabb};

/// Choices fixed when the renderer is made.
#[derive(Debug, Clone, Copy)]
pub struct RendererSettings {
    /// Format of the resolve target (offscreen: [`crate::COLOR_FORMAT`]; window: the surface's).
    pub color_format: wgpu::TextureFormat,
}

impl Default for RendererSettings {
    fn default() -> Self {
        RendererSettings {
            color_format: crate::target::COLOR_FORMAT,
        }
    }
}

/// Counts of what a frame drew.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FrameStats {
    pub objects: u32,
    pub triangles: u64,
    pub draw_calls: u32,
    pub skinned_vertices: u64,
    /// Objects left out because their bounds lie outside the view frustum.
    pub culled: u32,
    /// Shell layers drawn (summed over objects).
    pub shells: u32,
    pub fins: u64,
}

/// Where a frame goes: the multisampled buffers and the view they resolve into.
#[derive(Debug, Clone, Copy)]
pub struct TargetViews<'a> {
    pub buffers: &'a FrameBuffers,
    pub resolve: &'a wgpu::TextureView,
}

impl<'a> From<&'a OffscreenTarget> for TargetViews<'a> {
    fn from(t: &'a OffscreenTarget) -> Self {
        TargetViews {
            buffers: &t.buffers,
            resolve: &t.color_view,
        }
    }
}

#[derive(Debug)]
pub struct Renderer {
    pub layouts: Layouts,
    pub settings: RendererSettings,
    skin_pass: SkinPass,
    shadow_pass: ShadowPass,
    mesh_pass: MeshPass,
    fin_pass: FinPass,
    shell_pass: ShellPass,
    line_pass: LinePass,
    /// Made on the first 2002-style frame (comparison benchmarks only).
    legacy: Option<LegacyPasses>,
    frame_buffer: wgpu::Buffer,
    frame_bind_group: wgpu::BindGroup,
    /// The frame bind group with a 1x1 stand-in for the shadow map, for passes that draw into
    /// the shadow map (a texture cannot be sampled and drawn into at once).
    shadow_casting_bind_group: wgpu::BindGroup,
    object_buffer: wgpu::Buffer,
    object_bind_group: wgpu::BindGroup,
    object_stride: u64,
    object_capacity: u64,
    default_material: GpuMaterial,
    /// GPU timing and fragment counts, off unless [`Renderer::set_profiling`] turned them on.
    profiler: Option<Profiler>,
}

impl Renderer {
    pub fn new(ctx: &GpuContext, settings: RendererSettings) -> Renderer {
        let device = &ctx.device;
        let layouts = Layouts::new(device);
        let skin_pass = SkinPass::new(device);
        let shadow_pass = ShadowPass::new(device, &layouts);
        let mesh_pass = MeshPass::new(device, &layouts, settings.color_format);
        let fin_pass = FinPass::new(device, &layouts, settings.color_format);
        let shell_pass = ShellPass::new(device, &layouts, settings.color_format);
        let line_pass = LinePass::new(device, &layouts, settings.color_format);
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("Renderer::frame_uniforms"),
            size: size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("Renderer::frame_bind_group"),
            layout: &layouts.frame,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: frame_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&shadow_pass.view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&shadow_pass.sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&shadow_pass.body_view),
                },
            ],
        });
        let stand_in = device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("Renderer::shadow_stand_in"),
                size: wgpu::Extent3d {
                    width: 1,
                    height: 1,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: crate::target::DEPTH_FORMAT,
                usage: wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            })
            .create_view(&Default::default());
        let shadow_casting_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("Renderer::shadow_casting_bind_group"),
            layout: &layouts.frame,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: frame_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&stand_in),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&shadow_pass.sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&stand_in),
                },
            ],
        });
        let align = device.limits().min_uniform_buffer_offset_alignment as u64;
        let object_stride = (size_of::<ObjectUniforms>() as u64).div_ceil(align) * align;
        let (object_buffer, object_bind_group) =
            Self::object_slots(device, &layouts, object_stride, 16);
        let default_material = GpuMaterial::new(
            device,
            &ctx.queue,
            &layouts,
            &MaterialDesc::default(),
            &MaterialMaps::default(),
        );
        Renderer {
            layouts,
            settings,
            skin_pass,
            shadow_pass,
            mesh_pass,
            fin_pass,
            shell_pass,
            line_pass,
            legacy: None,
            frame_buffer,
            frame_bind_group,
            shadow_casting_bind_group,
            object_buffer,
            object_bind_group,
            object_stride,
            object_capacity: 16,
            default_material,
            profiler: None,
        }
    }

    /// Turns frame profiling on or off (off by default): per-pass GPU times from timestamp
    /// queries and fur fragment counts from pipeline statistics, where the device has them
    /// (see [`crate::profile`]). While on, the skin pass is submitted on its own and waited for
    /// (to time it by wall clock), and every frame must be followed by
    /// [`Renderer::read_profile`] before the next one.
    pub fn set_profiling(&mut self, ctx: &GpuContext, on: bool) {
        self.profiler = on.then(|| Profiler::new(ctx));
    }

    /// Waits for the last frame and returns what the profiler measured (`None` when profiling
    /// is off or no frame was drawn since the last read).
    pub fn read_profile(&mut self, ctx: &GpuContext) -> Result<Option<FrameProfile>, RenderError> {
        match &mut self.profiler {
            Some(p) => p.read(ctx),
            None => Ok(None),
        }
    }

    fn object_slots(
        device: &wgpu::Device,
        layouts: &Layouts,
        stride: u64,
        capacity: u64,
    ) -> (wgpu::Buffer, wgpu::BindGroup) {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("Renderer::object_uniforms"),
            size: stride * capacity,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("Renderer::object_bind_group"),
            layout: &layouts.object,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(size_of::<ObjectUniforms>() as u64),
                }),
            }],
        });
        (buffer, bind_group)
    }

    /// The compute skinning pass, for making [`crate::GpuSkin`]s.
    pub fn skin_pass(&self) -> &SkinPass {
        &self.skin_pass
    }

    /// Makes a material in this renderer's layouts with (at most) a base colour map.
    pub fn material(
        &self,
        ctx: &GpuContext,
        desc: &MaterialDesc,
        base_color: Option<crate::ImageRef<'_>>,
    ) -> GpuMaterial {
        let maps = MaterialMaps {
            base_color,
            ..Default::default()
        };
        self.material_with_maps(ctx, desc, &maps)
    }

    /// The cobblestone street's material (see [`crate::material::cobblestone_material`]).
    pub fn cobblestone_material(
        &self,
        ctx: &GpuContext,
        size: u32,
        stones: u32,
        seed: u64,
    ) -> GpuMaterial {
        crate::material::cobblestone_material(
            &ctx.device,
            &ctx.queue,
            &self.layouts,
            size,
            stones,
            seed,
        )
    }

    /// Makes a material with colour, normal and specular maps.
    pub fn material_with_maps(
        &self,
        ctx: &GpuContext,
        desc: &MaterialDesc,
        maps: &MaterialMaps<'_>,
    ) -> GpuMaterial {
        GpuMaterial::new(&ctx.device, &ctx.queue, &self.layouts, desc, maps)
    }

    /// The frame's shadow map fit (see [`fit_shadow`]).
    fn shadow_fit(scene: &FrameScene<'_>, bounds: &Aabb, aspect: f32, size: u32) -> ShadowFit {
        fit_shadow(
            scene.light.direction,
            bounds,
            size,
            Some(ShadowView {
                camera: &scene.camera,
                aspect,
                distance: scene.shadow_distance,
            }),
        )
    }

    fn frame_uniforms(
        scene: &FrameScene<'_>,
        buffers: &FrameBuffers,
        shadow_size: u32,
    ) -> FrameUniforms {
        let (w, h) = (buffers.width as f32, buffers.height as f32);
        let (light_view_proj, shadow) = match &scene.shadows {
            Some(b) => {
                let fit = Self::shadow_fit(scene, b, buffers.aspect(), shadow_size);
                (
                    fit.light_view_proj,
                    // Normal offset of about one and a half texels of the map.
                    Vec4::new(1.0, 1.0 / shadow_size as f32, 1.5 * fit.texel, 0.0),
                )
            }
            None => (glam::Mat4::IDENTITY, Vec4::ZERO),
        };
        FrameUniforms {
            light_view_proj,
            shadow,
            view_proj: scene.camera.view_projection(buffers.aspect()),
            view: scene.camera.view(),
            camera_pos: scene.camera.eye.extend(scene.time),
            light_dir: scene
                .light
                .direction
                .normalize_or(glam::Vec3::Y)
                .extend(0.0),
            light_color: scene.light.color.extend(0.0),
            sky_color: scene.sky.extend(0.0),
            ground_color: scene.ground.extend(0.0),
            fog: scene.fog,
            viewport: Vec4::new(w, h, 1.0 / w, 1.0 / h),
        }
    }

    /// Frustum culling of whole objects and draw order: opaque front to back (less overdraw),
    /// blended (fins and shells) back to front (correct compositing between furry objects).
    /// Returns indices into `scene.objects`.
    fn cull_and_sort(
        scene: &FrameScene<'_>,
        aspect: f32,
        stats: &mut FrameStats,
    ) -> (Vec<usize>, Vec<usize>) {
        let frustum = Frustum::from_view_projection(scene.camera.view_projection(aspect));
        let eye = scene.camera.eye;
        let mut visible: Vec<(usize, f32)> = Vec::with_capacity(scene.objects.len());
        for (i, o) in scene.objects.iter().enumerate() {
            let mut b = o
                .bounds
                .unwrap_or_else(|| transform_aabb(&o.transform, &o.mesh.bounds));
            if let Some(f) = o.fur {
                b = Aabb {
                    min: b.min - glam::Vec3::splat(f.length),
                    max: b.max + glam::Vec3::splat(f.length),
                };
            }
            if frustum.intersects_aabb(&b) {
                let d = if b.min.is_finite() && b.max.is_finite() {
                    b.center().distance(eye)
                } else {
                    0.0
                };
                visible.push((i, d));
            } else {
                stats.culled += 1;
            }
        }
        // Stable sorts: equal distances keep the caller's order, so frames are deterministic.
        visible.sort_by(|a, b| a.1.total_cmp(&b.1));
        let opaque = visible.iter().map(|v| v.0).collect();
        let blended = visible
            .iter()
            .rev()
            .filter(|v| scene.objects[v.0].fur.is_some())
            .map(|v| v.0)
            .collect();
        (opaque, blended)
    }

    /// Draws one frame of `scene` into `target` and submits it. Errors wgpu reported while
    /// recording or before are returned (see [`GpuContext::check`]).
    pub fn render(
        &mut self,
        ctx: &GpuContext,
        scene: &FrameScene<'_>,
        target: TargetViews<'_>,
    ) -> Result<FrameStats, RenderError> {
        let mut stats = FrameStats::default();
        let (opaque_order, blended_order) =
            Self::cull_and_sort(scene, target.buffers.aspect(), &mut stats);
        let n = scene.objects.len() as u64;
        if n > self.object_capacity {
            let capacity = n.next_power_of_two();
            (self.object_buffer, self.object_bind_group) =
                Self::object_slots(&ctx.device, &self.layouts, self.object_stride, capacity);
            self.object_capacity = capacity;
        }
        ctx.queue.write_buffer(
            &self.frame_buffer,
            0,
            bytemuck::bytes_of(&Self::frame_uniforms(
                scene,
                target.buffers,
                self.shadow_pass.size,
            )),
        );
        if n > 0 {
            let mut staging = vec![0u8; (self.object_stride * n) as usize];
            for (i, o) in scene.objects.iter().enumerate() {
                let at = i * self.object_stride as usize;
                let u = ObjectUniforms::new(o.transform);
                staging[at..at + size_of::<ObjectUniforms>()]
                    .copy_from_slice(bytemuck::bytes_of(&u));
            }
            ctx.queue.write_buffer(&self.object_buffer, 0, &staging);
        }

        self.line_pass.prepare(&ctx.device, &ctx.queue, scene.lines);

        let mut enc = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("Renderer::frame"),
            });
        let legacy = scene.legacy_2002;
        if legacy && self.legacy.is_none() {
            self.legacy = Some(LegacyPasses::new(
                &ctx.device,
                &self.layouts,
                &self.skin_pass.legacy_layout,
                self.settings.color_format,
            ));
        }
        if let Some(p) = &mut self.profiler {
            p.begin_frame();
        }
        // 1. Skinning, once, for every pass below (the 2002 way re-skins per draw instead).
        if !legacy {
            if let Some(p) = &mut self.profiler {
                // Profiling: the skin pass alone, timed by wall clock.
                let start = std::time::Instant::now();
                let mut skin = ctx
                    .device
                    .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                        label: Some("Renderer::skin_profiled"),
                    });
                self.skin_pass.record(&mut skin, &scene.skins);
                ctx.queue.submit([skin.finish()]);
                ctx.wait_idle()?;
                p.skin_wall_ms = start.elapsed().as_secs_f64() * 1e3;
            } else {
                self.skin_pass.record(&mut enc, &scene.skins);
            }
            stats.skinned_vertices = scene.skins.iter().map(|s| s.vertex_count as u64).sum();
        }
        // 2. Shadow maps: depth from the light, skinned vertices included.
        if let Some(b) = &scene.shadows {
            let fit = Self::shadow_fit(scene, b, target.buffers.aspect(), self.shadow_pass.size);
            let u = crate::uniforms::ShadowUniforms {
                light_view_proj: fit.light_view_proj,
            };
            ctx.queue
                .write_buffer(&self.shadow_pass.uniforms, 0, bytemuck::bytes_of(&u));
            // Two maps when there is fur: the body's (opaque casters, read by the fur) and the
            // full one (the fur's shells cast too, read by every opaque surface).
            let has_fur = scene.objects.iter().any(|o| o.fur.is_some());
            let fur_casts = has_fur && scene.fur.cast_shadows && scene.fur.shells;
            let maps: &[(&wgpu::TextureView, bool)] = if has_fur {
                &[
                    (&self.shadow_pass.body_view, false),
                    (&self.shadow_pass.view, fur_casts),
                ]
            } else {
                &[(&self.shadow_pass.view, false)]
            };
            for (k, &(view, with_fur)) in maps.iter().enumerate() {
                let (first, last) = (k == 0, k + 1 == maps.len());
                let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("ShadowPass::render_pass"),
                    color_attachments: &[],
                    depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                        view,
                        depth_ops: Some(wgpu::Operations {
                            load: wgpu::LoadOp::Clear(1.0),
                            store: wgpu::StoreOp::Store,
                        }),
                        stencil_ops: None,
                    }),
                    timestamp_writes: self
                        .profiler
                        .as_mut()
                        .and_then(|p| p.shadow_span_writes(first, last)),
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_pipeline(&self.shadow_pass.pipeline);
                pass.set_bind_group(0, &self.shadow_pass.bind_group, &[]);
                for (i, o) in scene.objects.iter().enumerate() {
                    pass.set_bind_group(
                        1,
                        &self.object_bind_group,
                        &[(i as u64 * self.object_stride) as u32],
                    );
                    pass.set_vertex_buffer(0, o.mesh.vertices.slice(..));
                    pass.set_index_buffer(o.mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..o.mesh.index_count, 0, 0..1);
                    stats.draw_calls += 1;
                }
                // The fur casts too: a few shells, alpha tested (see shells.wgsl, vs_shadow).
                if with_fur {
                    pass.set_pipeline(&self.shell_pass.shadow_pipeline);
                    pass.set_bind_group(0, &self.shadow_casting_bind_group, &[]);
                    for (i, o) in scene.objects.iter().enumerate() {
                        let Some(fur) = o.fur else { continue };
                        pass.set_bind_group(1, &fur.bind_group, &[]);
                        pass.set_bind_group(
                            2,
                            &self.object_bind_group,
                            &[(i as u64 * self.object_stride) as u32],
                        );
                        pass.set_vertex_buffer(0, o.mesh.vertices.slice(..));
                        pass.set_vertex_buffer(1, o.mesh.attributes.slice(..));
                        pass.set_index_buffer(o.mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                        let layers = ShellPass::shadow_layers(fur.look.shells);
                        pass.draw_indexed(0..o.mesh.index_count, 0, 0..layers);
                        stats.draw_calls += 1;
                    }
                }
            }
        }
        if let Some(p) = &mut self.profiler {
            p.mark_inside();
        }
        {
            let c = scene.clear;
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("Renderer::main_pass"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target.buffers.msaa_view,
                    depth_slice: None,
                    resolve_target: Some(target.resolve),
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: c.x as f64,
                            g: c.y as f64,
                            b: c.z as f64,
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Discard,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.buffers.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: self.profiler.as_mut().and_then(Profiler::main_writes),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.frame_bind_group, &[]);
            let offset = |i: usize| (i as u64 * self.object_stride) as u32;

            // 3. Opaque surfaces (the skin under the fur included).
            for &i in &opaque_order {
                let o = &scene.objects[i];
                if o.fur.is_some() && !scene.fur.skin {
                    continue;
                }
                match (&self.legacy, o.skin) {
                    (Some(l), Some(skin)) if legacy => {
                        pass.set_pipeline(&l.mesh);
                        pass.set_bind_group(3, &skin.legacy_bind_group, &[]);
                        stats.skinned_vertices += skin.vertex_count as u64;
                    }
                    _ if o.fur.is_some() => pass.set_pipeline(&self.mesh_pass.pipeline_under_fur),
                    _ => pass.set_pipeline(&self.mesh_pass.pipeline),
                }
                let material = o.material.unwrap_or(&self.default_material);
                pass.set_bind_group(1, &material.bind_group, &[]);
                pass.set_bind_group(2, &self.object_bind_group, &[offset(i)]);
                pass.set_vertex_buffer(0, o.mesh.vertices.slice(..));
                pass.set_vertex_buffer(1, o.mesh.attributes.slice(..));
                pass.set_index_buffer(o.mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..o.mesh.index_count, 0, 0..1);
                stats.objects += 1;
                stats.draw_calls += 1;
                stats.triangles += o.mesh.triangle_count() as u64;
            }

            let profiler = self.profiler.as_ref();
            if let Some(p) = profiler {
                p.after_opaque(&mut pass);
                p.begin_stats(&mut pass, FIN_STATS);
            }

            // 4. Fins, on silhouettes (faded out elsewhere in the vertex shader).
            if scene.fur.fins && !legacy {
                pass.set_pipeline(&self.fin_pass.pipeline);
                for &i in &blended_order {
                    let o = &scene.objects[i];
                    let Some(fur) = o.fur.filter(|f| f.look.fins && f.fin_count > 0) else {
                        continue;
                    };
                    pass.set_bind_group(1, &fur.bind_group, &[]);
                    pass.set_bind_group(2, &self.object_bind_group, &[offset(i)]);
                    pass.set_bind_group(3, &fur.fin_bind_group, &[]);
                    pass.draw(0..6, 0..fur.fin_count);
                    stats.draw_calls += 1;
                    stats.fins += fur.fin_count as u64;
                    stats.triangles += 2 * fur.fin_count as u64;
                }
            }

            if let Some(p) = profiler {
                p.end_stats(&mut pass);
                p.after_fins(&mut pass);
                p.begin_stats(&mut pass, SHELL_STATS);
            }

            // 5. Shells: one instanced draw per furry object, innermost first.
            if scene.fur.shells {
                for &i in &blended_order {
                    let o = &scene.objects[i];
                    let Some(fur) = o.fur else { continue };
                    pass.set_bind_group(1, &fur.bind_group, &[]);
                    pass.set_bind_group(2, &self.object_bind_group, &[offset(i)]);
                    pass.set_vertex_buffer(0, o.mesh.vertices.slice(..));
                    pass.set_vertex_buffer(1, o.mesh.attributes.slice(..));
                    pass.set_index_buffer(o.mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                    match (&self.legacy, o.skin) {
                        (Some(l), Some(skin)) if legacy => {
                            // One draw call per shell, each re-skinning every vertex.
                            pass.set_pipeline(&l.shells);
                            pass.set_bind_group(3, &skin.legacy_bind_group, &[]);
                            for k in 0..fur.look.shells {
                                pass.draw_indexed(0..o.mesh.index_count, 0, k..k + 1);
                            }
                            stats.draw_calls += fur.look.shells;
                            stats.skinned_vertices +=
                                skin.vertex_count as u64 * fur.look.shells as u64;
                        }
                        _ => {
                            pass.set_pipeline(if fur.look.alpha_to_coverage {
                                &self.shell_pass.pipeline_a2c
                            } else {
                                &self.shell_pass.pipeline
                            });
                            pass.draw_indexed(0..o.mesh.index_count, 0, 0..fur.look.shells);
                            stats.draw_calls += 1;
                        }
                    }
                    stats.shells += fur.look.shells;
                    stats.triangles += o.mesh.triangle_count() as u64 * fur.look.shells as u64;
                }
            }
            if let Some(p) = profiler {
                p.end_stats(&mut pass);
            }

            // 6. Lines (inspection overlays), depth-tested against everything above.
            stats.draw_calls += self.line_pass.record(&mut pass);
        }
        if let Some(p) = &mut self.profiler {
            p.resolve(&mut enc);
        }
        ctx.queue.submit([enc.finish()]);
        ctx.check()?;
        Ok(stats)
    }

    /// Renders into an offscreen target and reads the image back (RGBA8, sRGB, top row first).
    pub fn render_to_rgba8(
        &mut self,
        ctx: &GpuContext,
        scene: &FrameScene<'_>,
        target: &OffscreenTarget,
    ) -> Result<Vec<u8>, RenderError> {
        self.render(ctx, scene, target.into())?;
        target.read_rgba8(ctx)
    }
}
