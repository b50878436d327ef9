//! The Renderer: owns the passes and per-frame buffers, and draws a [`FrameScene`] into any
//! target. [`Renderer::render`] reads top to bottom as the pass order; everything a pass needs
//! for the frame is in one [`FrameContext`], and profiling takes part through [`FrameHooks`].

pub mod legacy;

use crate::frame::context::FrameContext;
use crate::frame::draws::FurDraws;
use crate::frame::draws::FurInstance;
use crate::frame::hooks::ComputeKind;
use crate::frame::hooks::FrameHooks;
use crate::frame::hooks::FrameProfile;
use crate::frame::hooks::NoHooks;
use crate::frame::hooks::PassKind;
use crate::frame::profile::Profiler;
use crate::frame::scene::FrameScene;
use crate::fur::FurRenderer;
use crate::gpu::context::GpuContext;
use crate::gpu::error::RenderError;
use crate::gpu::layouts::Layouts;
use crate::gpu::target::FrameBuffers;
use crate::gpu::target::OffscreenTarget;
use crate::gpu::target::TargetFormat;
use crate::gpu::target::TargetViews;
use crate::gpu::uniforms::FrameUniforms;
use crate::gpu::uniforms::LampUniform;
use crate::gpu::uniforms::MAX_LAMPS;
use crate::gpu::uniforms::ShadowUniforms;
use crate::passes::dynamics::DynamicsPass;
use crate::passes::lines::LinePass;
use crate::passes::mesh::MeshPass;
use crate::passes::shadow::ShadowFit;
use crate::passes::shadow::ShadowPass;
use crate::passes::shadow::ShadowView;
use crate::passes::shadow::fit_shadow;
use crate::passes::skin::SkinPass;
use crate::resources::material::GpuMaterial;
use crate::resources::material::MaterialDesc;
use crate::resources::material::MaterialMaps;
use crate::resources::object_slots::ObjectSlots;
use bytemuck::Zeroable;
use glam::Vec4;
use pelage_core::mesh::Aabb;
use pelage_core::scene_graph::{
    Blend, Candidate, DrawList, FrameStats, NodeId, draw_list_into, transform_aabb,
};

/// Choices fixed when the renderer is made.
#[derive(Debug, Clone, Copy)]
pub struct RendererSettings {
    /// Format of the resolve target (offscreen: [`crate::gpu::target::COLOR_FORMAT`]; window: the surface's).
    pub color_format: wgpu::TextureFormat,
}

impl Default for RendererSettings {
    fn default() -> Self {
        RendererSettings {
            color_format: crate::gpu::target::COLOR_FORMAT,
        }
    }
}

/// pelage's frame: skinning, shadow maps, opaque surfaces, fur ([`FurRenderer`]) and overlays.
#[derive(Debug)]
pub struct Renderer {
    /// The bind group layouts everything drawn by this renderer is made with.
    pub layouts: Layouts,
    /// What the renderer was made for.
    pub settings: RendererSettings,
    pub(crate) skin_pass: SkinPass,
    pub(crate) dynamics_pass: DynamicsPass,
    pub(crate) shadow_pass: ShadowPass,
    pub(crate) mesh_pass: MeshPass,
    pub(crate) fur: FurRenderer,
    pub(crate) line_pass: LinePass,
    frame_buffer: wgpu::Buffer,
    pub(crate) frame_bind_group: wgpu::BindGroup,
    pub(crate) objects: ObjectSlots,
    pub(crate) default_material: GpuMaterial,
    /// The frame's draw list, reused frame to frame.
    pub(crate) list: DrawList,
    /// No-ops unless [`Renderer::set_profiling`] installed the profiler.
    pub(crate) hooks: Box<dyn FrameHooks>,
    /// Whether the adapter can draw the deep opacity map, or why not.
    deep_shadows: Result<(), String>,
    /// The last prepared frame uses the deep opacity map.
    pub(crate) deep_this_frame: bool,
}

impl Renderer {
    /// Every pass and per-frame buffer on `ctx`'s device.
    pub fn new(ctx: &GpuContext, settings: RendererSettings) -> Renderer {
        let device = &ctx.device;
        let target = TargetFormat::new(settings.color_format);
        let layouts = Layouts::new(device);
        let shadow_pass = ShadowPass::new(device, &layouts);
        let mut fur = FurRenderer::with_layouts(device, layouts.clone(), target);
        // The fur (and the skin under it) reads the body's map: see ARCHITECTURE.md, Shadows.
        fur.set_shadow_map(device, Some(&shadow_pass.body_view));
        let deep_shadows = crate::fur::deep_opacity::support(&ctx.adapter, device.features());
        if deep_shadows.is_ok() {
            fur.enable_deep_opacity(device);
        }
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("Renderer::frame_uniforms"),
            size: size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_bind_group = layouts.frame_bind_group(
            device,
            "Renderer::frame_bind_group",
            &frame_buffer,
            &fur.shadow_maps(&shadow_pass.view),
        );
        Renderer {
            skin_pass: SkinPass::new(device),
            dynamics_pass: DynamicsPass::new(device),
            mesh_pass: MeshPass::new(device, &layouts, &target),
            line_pass: LinePass::new(device, &layouts, &target),
            objects: ObjectSlots::new(device, &layouts, "Renderer::object_uniforms", 16),
            default_material: GpuMaterial::new(
                device,
                &ctx.queue,
                &layouts,
                &MaterialDesc::default(),
                &MaterialMaps::default(),
            ),
            shadow_pass,
            fur,
            frame_buffer,
            frame_bind_group,
            layouts,
            settings,
            list: DrawList::default(),
            hooks: Box::new(NoHooks),
            deep_shadows,
            deep_this_frame: false,
        }
    }

    /// Whether fur shadows are drawn with the deep opacity map (`Ok`), or why they fall back
    /// to the shadow map's hashed fur casters.
    pub fn deep_shadows(&self) -> Result<(), &str> {
        self.deep_shadows
            .as_ref()
            .map(|_| ())
            .map_err(|e| e.as_str())
    }

    /// Draws one frame of `scene` into `target` and submits it. Errors wgpu reported while
    /// recording or before are returned (see [`GpuContext::check`]).
    pub fn render(
        &mut self,
        ctx: &GpuContext,
        scene: &FrameScene<'_>,
        target: TargetViews<'_>,
    ) -> Result<FrameStats, RenderError> {
        // Culling, sorting and uploads: frame and object uniforms, overlays.
        let fur = self.prepare(ctx, scene, target.buffers);
        let mut stats = self.list.stats;
        stats.deep_fur_shadows = self.deep_this_frame;
        let frame = FrameContext {
            scene,
            list: &self.list,
            fur: &fur,
            frame_bind_group: &self.frame_bind_group,
            objects: &self.objects,
            default_material: &self.default_material,
            deep_shadows: self.deep_this_frame,
        };
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        self.hooks.begin_frame();
        // 1. Skinning, once, for every pass below.
        let skin = &self.skin_pass;
        (self.hooks).compute(ctx, ComputeKind::Skin, &mut enc, &mut |e| {
            skin.record(e, &scene.skins)
        })?;
        stats.skinned_vertices = scene.skins.iter().map(|s| s.vertex_count as u64).sum();
        // 1b. Fur dynamics: the hair tips the fur passes below bend toward (when any runs: a
        // profiler times it apart, and times nothing where nothing runs).
        if scene.fur_sims.iter().any(|s| s.running()) {
            let dynamics = &self.dynamics_pass;
            (self.hooks).compute(ctx, ComputeKind::Dynamics, &mut enc, &mut |e| {
                dynamics.record(e, &scene.fur_sims)
            })?;
        }
        // 2. Shadow maps: depth from the light, skinned vertices and hashed fur casters.
        let hooks = self.hooks.as_mut();
        record_shadow_maps(
            &self.shadow_pass,
            &self.fur,
            hooks,
            &mut enc,
            &frame,
            &mut stats,
        );
        // 2b. The fur's pre-passes: deep opacity map, strands' geometry, ray-march exits.
        (self.fur).record_pre_passes(&mut enc, &fur, self.hooks.as_mut(), &mut stats);
        {
            // 3-6. The colour pass: opaque, strands, fins, shells (innermost first), overlays.
            let writes = self.hooks.timestamps(PassKind::Main, true, true);
            let mut pass = (target.buffers).begin_pass(
                &mut enc,
                "Renderer::main_pass",
                target.resolve,
                clear_color(scene),
                writes,
            );
            self.mesh_pass.record(&mut pass, &frame, &mut stats);
            (self.fur).record_with_hooks(&mut pass, &fur, self.hooks.as_ref(), &mut stats);
            self.line_pass.record(&mut pass, &frame, &mut stats);
        }
        self.hooks.end_frame(&mut enc);
        ctx.queue.submit([enc.finish()]);
        ctx.check()?;
        Ok(stats)
    }

    /// Culls and sorts the scene into the renderer's draw list, uploads the frame and object
    /// uniforms, the shadow map's light and the overlay lines, and returns the frame's fur.
    pub(crate) fn prepare<'a>(
        &mut self,
        ctx: &GpuContext,
        scene: &FrameScene<'a>,
        buffers: &FrameBuffers,
    ) -> FurDraws<'a> {
        let aspect = buffers.aspect();
        let candidates = scene.objects.iter().enumerate().map(|(i, o)| {
            let mut b = o
                .bounds
                .unwrap_or_else(|| transform_aabb(&o.transform, &o.mesh.bounds));
            if let Some(f) = o.fur {
                b = Aabb {
                    min: b.min - glam::Vec3::splat(f.length),
                    max: b.max + glam::Vec3::splat(f.length),
                };
            }
            Candidate {
                id: i as u32,
                node: NodeId::from_index(i),
                bounds: b,
                origin: o.transform.w_axis.truncate(),
                blend: if o.fur.is_some() {
                    Blend::Both
                } else {
                    Blend::Opaque
                },
            }
        });
        let view_proj = scene.camera.view_projection(aspect);
        draw_list_into(candidates, view_proj, scene.camera.eye, &mut self.list);

        let fit = scene
            .shadows
            .map(|b| Self::shadow_fit(scene, &b, aspect, self.shadow_pass.size));
        let mut uniforms =
            Self::frame_uniforms(scene, buffers, fit.as_ref(), self.shadow_pass.size);
        let queue = &ctx.queue;
        if let Some(fit) = fit {
            let u = ShadowUniforms {
                light_view_proj: fit.light_view_proj,
            };
            queue.write_buffer(&self.shadow_pass.uniforms, 0, bytemuck::bytes_of(&u));
        }
        let transforms = scene.objects.iter().map(|o| o.transform);
        (self.objects).write(&ctx.device, queue, &self.layouts, transforms);
        self.line_pass.prepare(&ctx.device, queue, scene.lines);

        // The fur: every furry object casts, the visible ones are drawn back to front.
        // Object i's fur is instance slot_of[i]: one pass, no search per visible object.
        // Its strand weight from how long its fur looks on screen at its bounds' centre.
        let mut instances = Vec::new();
        let mut slot_of = vec![u32::MAX; scene.objects.len()];
        let (view, height) = (scene.camera.view(), buffers.height);
        for (i, o) in scene.objects.iter().enumerate() {
            if let Some(fur) = o.fur {
                slot_of[i] = instances.len() as u32;
                let bounds =
                    (o.bounds).unwrap_or_else(|| transform_aabb(&o.transform, &o.mesh.bounds));
                let centre = bounds.center();
                let at = if centre.is_finite() {
                    centre
                } else {
                    o.transform.w_axis.truncate()
                };
                // The fur's length is in world units already: the shells push out along the
                // world normal after the object's transform, so its scale is not applied again.
                let distance = scene.camera.eye.distance(at);
                let pixels = crate::frame::draws::fur_pixels(
                    &view_proj, &view, fur.length, distance, height,
                );
                instances.push(FurInstance::new(fur, o.transform, pixels));
            }
        }
        let fur = FurDraws {
            instances,
            visible: (self.list.blended.iter())
                .filter_map(|item| slot_of.get(item.id as usize).copied())
                .filter(|&s| s != u32::MAX)
                .collect(),
            shells: scene.fur.shells,
            fins: scene.fur.fins,
            strands: scene.fur.strands,
            cast_shadows: scene.fur.cast_shadows,
            deep_shadows: scene.fur.deep_shadows,
        };
        uniforms.fur_shadow = self.fur.deep_shadow_uniform(&uniforms, &fur);
        self.deep_this_frame = uniforms.fur_shadow.x > 0.5;
        queue.write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(&uniforms));
        self.fur
            .prepare_uniforms(&ctx.device, queue, &uniforms, &fur);
        fur
    }

    /// The frame's shadow map fit (see [`fit_shadow`]).
    fn shadow_fit(scene: &FrameScene<'_>, bounds: &Aabb, aspect: f32, size: u32) -> ShadowFit {
        if let Some(lamp) = &scene.key_lamp {
            return crate::passes::shadow::fit_spot_shadow(lamp.position, bounds, size);
        }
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
        fit: Option<&ShadowFit>,
        shadow_size: u32,
    ) -> FrameUniforms {
        let (w, h) = (buffers.width as f32, buffers.height as f32);
        let (light_view_proj, shadow) = match fit {
            Some(fit) => (
                fit.light_view_proj,
                // Normal offset of about one and a half texels of the map.
                Vec4::new(
                    1.0,
                    1.0 / shadow_size as f32,
                    1.5 * fit.texel,
                    fit.uv_per_world,
                ),
            ),
            None => (glam::Mat4::IDENTITY, Vec4::ZERO),
        };
        // With a lamp for the key light, the directional light shines on unshadowed.
        let lamps: Vec<LampUniform> = (scene
            .key_lamp
            .map(|_| LampUniform::directional(&scene.light)))
        .into_iter()
        .chain(scene.lamps.iter().map(LampUniform::spot))
        .collect();
        let mut u = FrameUniforms {
            light_view_proj,
            shadow,
            view_proj: scene.camera.view_projection(buffers.aspect()),
            view: scene.camera.view(),
            camera_pos: scene.camera.eye.extend(scene.time),
            light_dir: Vec4::ZERO,
            light_color: Vec4::ZERO,
            sky_color: scene.sky.extend(0.0),
            ground_color: scene.ground.extend(0.0),
            fog: scene.fog,
            viewport: Vec4::new(w, h, 1.0 / w, 1.0 / h),
            fur_shadow: Vec4::ZERO,
            key_spot: Vec4::ZERO,
            key_range: Vec4::ZERO,
            lamps: [LampUniform::zeroed(); MAX_LAMPS],
        };
        let depth_per_world = fit.map_or(0.0, |f| f.depth_per_world);
        u.set_lights(
            &scene.light,
            scene.key_lamp.as_ref(),
            &lamps,
            depth_per_world,
        );
        u
    }

    /// Turns frame profiling on or off (off by default): per-pass GPU times from timestamp
    /// queries and fur fragment counts from pipeline statistics, where the device has them
    /// (see [`crate::frame::profile`]). While on, the skin pass is submitted on its own and waited for
    /// (to time it by wall clock), and every frame must be followed by
    /// [`Renderer::read_profile`] before the next one.
    pub fn set_profiling(&mut self, ctx: &GpuContext, on: bool) {
        self.hooks = if on {
            Box::new(Profiler::new(ctx))
        } else {
            Box::new(NoHooks)
        };
    }

    /// Waits for the last frame and returns what the profiler measured (`None` when profiling
    /// is off or no frame was drawn since the last read).
    pub fn read_profile(&mut self, ctx: &GpuContext) -> Result<Option<FrameProfile>, RenderError> {
        self.hooks.read_profile(ctx)
    }

    /// The compute skinning pass, for making [`crate::resources::skin::GpuSkin`]s.
    pub fn skin_pass(&self) -> &SkinPass {
        &self.skin_pass
    }

    /// The fur simulation pass, for making [`crate::resources::sim::GpuFurSim`]s.
    pub fn dynamics_pass(&self) -> &DynamicsPass {
        &self.dynamics_pass
    }

    /// Runs the frame's compute work alone, drawing nothing: skinning, then the fur
    /// simulations (each advanced by its owner first). For pre-rolling a simulation before the
    /// first frame of a render.
    pub fn simulate(
        &mut self,
        ctx: &GpuContext,
        skins: &[&crate::resources::skin::GpuSkin],
        sims: &[&crate::resources::sim::GpuFurSim],
    ) -> Result<(), RenderError> {
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        self.skin_pass.record(&mut enc, skins);
        self.dynamics_pass.record(&mut enc, sims);
        ctx.queue.submit([enc.finish()]);
        ctx.check()
    }

    /// The fur passes this renderer draws with (for fur made outside [`crate::scene::model::GpuModel`]).
    pub fn fur_renderer(&self) -> &FurRenderer {
        &self.fur
    }

    /// Makes a material in this renderer's layouts with (at most) a base colour map.
    pub fn material(
        &self,
        ctx: &GpuContext,
        desc: &MaterialDesc,
        base_color: Option<crate::resources::material::ImageRef<'_>>,
    ) -> GpuMaterial {
        let maps = MaterialMaps {
            base_color,
            ..Default::default()
        };
        self.material_with_maps(ctx, desc, &maps)
    }

    /// The cobblestone street's material (see [`crate::resources::material::cobblestone_material`]).
    pub fn cobblestone_material(
        &self,
        ctx: &GpuContext,
        size: u32,
        stones: u32,
        seed: u64,
    ) -> GpuMaterial {
        crate::resources::material::cobblestone_material(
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

/// The frame's shadow maps, when it has shadows, in the order the fur needs them: each map's
/// opaque casters, and the fur's hashed casters into the full map where the deep opacity map
/// does not take their part (then [`FurRenderer::record_pre_passes`] draws that map next).
pub(crate) fn record_shadow_maps(
    shadow: &ShadowPass,
    fur: &FurRenderer,
    hooks: &mut dyn FrameHooks,
    enc: &mut wgpu::CommandEncoder,
    frame: &FrameContext<'_, '_>,
    stats: &mut FrameStats,
) {
    if frame.scene.shadows.is_none() {
        return;
    }
    let deep = frame.deep_shadows;
    let maps = shadow.maps(!frame.fur.instances.is_empty(), deep);
    // With the deep opacity map, its pass ends the shadow work (the hooks time it so).
    let passes = maps.len() + usize::from(deep);
    for (k, &(view, with_fur)) in maps.iter().enumerate() {
        let writes = hooks.timestamps(PassKind::Shadow, k == 0, k + 1 == passes);
        let mut pass = shadow.begin_pass(enc, view, writes);
        shadow.record_casters(&mut pass, frame, stats);
        if with_fur {
            fur.record_shadow_casters(&mut pass, frame.fur, stats);
        }
    }
}

/// The scene's background as a clear colour.
pub(crate) fn clear_color(scene: &FrameScene<'_>) -> wgpu::Color {
    let c = scene.clear;
    wgpu::Color {
        r: c.x as f64,
        g: c.y as f64,
        b: c.z as f64,
        a: 1.0,
    }
}
