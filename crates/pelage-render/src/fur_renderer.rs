//! [`FurRenderer`]: shell-and-fin fur recorded into a render pass that someone else owns.
//!
//! A host program (an engine, a tool, pelage's own [`crate::Renderer`]) makes one for the
//! colour format, depth format and sample count of its pass, makes a [`GpuFur`] per furry mesh
//! from a fur bake and the host's own vertex buffer, and each frame calls
//! [`FurRenderer::prepare`] (camera, light, transforms) before its pass and
//! [`FurRenderer::record`] inside it, after its opaque geometry: fins, then shells innermost
//! first, blended, depth-tested against what the pass drew, depth never written.
//!
//! The vertex buffer holds [`GpuVertex`]es (48 bytes: position, normal,
//! tangent as `vec4<f32>`), in the mesh's vertex order, with `VERTEX | STORAGE` usage (the fins
//! read it as storage). A host that skins on the GPU writes it from its own compute pass, or runs
//! pelage's [`SkinPass`](crate::passes::skin::SkinPass) into it; a host that skins in its vertex
//! shader runs the `SkinPass` once per frame into this buffer for the fur (its own draws are
//! untouched). Shadows are optional: [`FurRenderer::set_shadow_map`] binds a depth texture the
//! host rendered from its light, and [`FurShadow`] says how it maps the world. For fur that
//! shadows fur (and the host's surfaces, through [`FurRenderer::shadow_maps`] in its own frame
//! group), call [`FurRenderer::enable_deep_opacity`] once, where
//! [`crate::passes::deep_opacity::support`] allows, and [`FurRenderer::record_deep_opacity`]
//! each frame after [`FurRenderer::prepare`] and before the pass that draws the fur.
//!
//! Fur that moves: make a [`DynamicsPass`](crate::passes::dynamics::DynamicsPass) and a
//! [`GpuFurSim`](crate::passes::dynamics::GpuFurSim) per fur, call
//! [`GpuFurSim::advance`](crate::passes::dynamics::GpuFurSim::advance) with the scene time each
//! frame and record the pass after skinning: it writes [`GpuFur::tips`], which the shells, fins
//! and casters recorded here bend toward.
//!
//! Nothing here installs a device error handler or reads files; errors surface through the
//! host's own wgpu error handling.

use crate::error::RenderError;
use crate::fur::{FurDesc, FurGeometry, GpuFur};
use crate::gpu_mesh::{GpuVertex, pack_attributes};
use crate::layouts::Layouts;
use crate::layouts::ShadowMaps;
use crate::object_slots::ObjectSlots;
use crate::passes::deep_opacity::DeepOpacity;
use crate::passes::fur::{FinPass, ShellPass};
use crate::passes::raymarch::{RaymarchExits, RaymarchPass};
use crate::passes::strands::StrandPass;
use crate::target::TargetFormat;
use crate::uniforms::FrameUniforms;
use glam::{Mat4, Vec3, Vec4};
use pelage_core::camera::{Camera, DirectionalLight};
use pelage_core::fur_look::{ShellLod, StrandLod};
use pelage_core::scene_graph::FrameStats;
use wgpu::util::DeviceExt;

/// How the world maps into the host's shadow map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FurShadow {
    /// World to the map's clip space (x, y in -1..1, z in 0..1 with smaller = nearer the light).
    pub light_view_proj: Mat4,
    /// One texel of the map, in uv units (1 / map size): the 3x3 PCF footprint.
    pub texel: f32,
    /// Normal offset at lookup, in world units (about 1.5 texels of the map in world units).
    pub normal_offset: f32,
}

/// The camera, light and environment the fur is lit and seen with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FurView {
    /// World to clip space (WebGPU depth 0..1).
    pub view_proj: Mat4,
    /// World to view space.
    pub view: Mat4,
    /// Eye position, world space.
    pub eye: Vec3,
    /// Target size in pixels.
    pub viewport: (u32, u32),
    /// Seconds, for time-varying effects.
    pub time: f32,
    /// Unit vector toward the light, and its linear RGB colour.
    pub light: DirectionalLight,
    /// Hemisphere ambient from above and below, linear RGB.
    pub sky: Vec3,
    /// Ambient from below.
    pub ground: Vec3,
    /// Fog colour (linear RGB) and density per world unit; density 0 = no fog.
    pub fog: Vec4,
    /// The host's shadow map, when [`FurRenderer::set_shadow_map`] bound one.
    pub shadow: Option<FurShadow>,
}

impl FurView {
    /// A view through `camera` into a `width` x `height` target, with pelage's default light
    /// and ambient, no fog, no shadow.
    pub fn new(camera: &Camera, width: u32, height: u32) -> FurView {
        let aspect = width.max(1) as f32 / height.max(1) as f32;
        FurView {
            view_proj: camera.view_projection(aspect),
            view: camera.view(),
            eye: camera.eye,
            viewport: (width.max(1), height.max(1)),
            time: 0.0,
            light: DirectionalLight::default(),
            sky: crate::frame::DEFAULT_SKY,
            ground: crate::frame::DEFAULT_GROUND,
            fog: Vec4::ZERO,
            shadow: None,
        }
    }

    /// The frame uniforms of this view (what the fur shaders read at group 0).
    pub fn uniforms(&self) -> FrameUniforms {
        let (w, h) = (self.viewport.0 as f32, self.viewport.1 as f32);
        let (light_view_proj, shadow) = match self.shadow {
            Some(s) => (
                s.light_view_proj,
                Vec4::new(
                    1.0,
                    s.texel,
                    s.normal_offset,
                    uv_per_world(&s.light_view_proj),
                ),
            ),
            None => (Mat4::IDENTITY, Vec4::ZERO),
        };
        let mut u = FrameUniforms {
            view_proj: self.view_proj,
            view: self.view,
            light_view_proj,
            shadow,
            camera_pos: self.eye.extend(self.time),
            light_dir: Vec4::ZERO,
            light_color: Vec4::ZERO,
            sky_color: self.sky.extend(0.0),
            ground_color: self.ground.extend(0.0),
            fog: self.fog,
            viewport: Vec4::new(w, h, 1.0 / w, 1.0 / h),
            fur_shadow: Vec4::ZERO,
            key_spot: Vec4::ZERO,
            key_range: Vec4::ZERO,
            lamps: [bytemuck::Zeroable::zeroed(); crate::uniforms::MAX_LAMPS],
        };
        // The host's map is orthographic: its depth per world unit is the matrix's.
        let depth_per_world =
            (self.shadow).map_or(0.0, |s| s.light_view_proj.row(2).truncate().length());
        u.set_lights(&self.light, None, &[], depth_per_world);
        u
    }
}

/// Shadow-map uv per world unit of an orthographic light (`light_view_proj` maps x to -1..1).
pub fn uv_per_world(light_view_proj: &Mat4) -> f32 {
    0.5 * light_view_proj.row(0).truncate().length()
}

/// One furry object of a frame: its fur and where it stands (identity for vertices skinned into
/// world space).
#[derive(Debug, Clone, Copy)]
pub struct FurInstance<'a> {
    /// The fur.
    pub fur: &'a GpuFur,
    /// Model to world.
    pub transform: Mat4,
    /// How its strands are drawn (its level of detail): the weight (0..1, the share of
    /// strands drawn before thinning; the outer shells and the fins fade by it times the look's
    /// `strand_replace`), the thinning of sub-pixel hairs and the segments; see
    /// [`FurLook::strand_lod`](pelage_core::fur_look::FurLook::strand_lod) and [`fur_pixels`].
    /// [`StrandLod::NONE`] draws none.
    pub strands: StrandLod,
    /// Which of its shells are drawn (the look's `shell_lod`; every shell when it is 0); see
    /// [`FurLook::shell_lod`](pelage_core::fur_look::FurLook::shell_lod). Its shadow casters
    /// follow it: at most as many caster layers as shells drawn.
    pub shells: ShellLod,
    /// Whether its fins are drawn ([`FurLook::fins_at`](pelage_core::fur_look::FurLook::fins_at)).
    pub fins: bool,
}

impl<'a> FurInstance<'a> {
    /// `fur` placed by `transform`, its strands drawn as its look says when the fur is `pixels`
    /// long on screen ([`fur_pixels`]).
    pub fn new(fur: &'a GpuFur, transform: Mat4, pixels: f32) -> FurInstance<'a> {
        let strands = match fur.strands.as_ref() {
            Some(s) => fur.look.strand_lod(pixels, s.hair_width),
            None => StrandLod::NONE,
        };
        FurInstance {
            fur,
            transform,
            strands,
            shells: fur.look.shell_lod(pixels),
            fins: fur.look.fins_at(pixels),
        }
    }
}

/// How long fur `length` world units long looks on screen, pixels, seen `distance` away through
/// `view_proj` (its vertical scale) into a target `height` pixels high.
pub fn fur_pixels(view_proj: &Mat4, view: &Mat4, length: f32, distance: f32, height: u32) -> f32 {
    // The projection's vertical scale (1 / tan(fov / 2) for a perspective camera): view_proj
    // = P V, so P = view_proj V^-1.
    let p = *view_proj * view.inverse();
    let scale = p.y_axis.y.abs();
    length * scale * height as f32 * 0.5 / distance.max(1e-6)
}

/// What [`FurRenderer`] draws in one frame: every furry object (all of them cast shadows), the
/// ones in view in drawing order (back to front), and which parts are on.
#[derive(Debug, Clone, Default)]
pub struct FurDraws<'a> {
    /// Every furry object; slot i holds `instances[i]`'s transform.
    pub instances: Vec<FurInstance<'a>>,
    /// Indices into `instances` of the objects to draw, back to front.
    pub visible: Vec<u32>,
    /// Draw the shells.
    pub shells: bool,
    /// Draw the fins.
    pub fins: bool,
    /// Draw the strands (of instances that have them, as their strand weight says).
    pub strands: bool,
    /// Draw shadow casters in [`FurRenderer::record_shadow_casters`] and
    /// [`FurRenderer::record_deep_opacity`].
    pub cast_shadows: bool,
    /// Shadow the fur (and what is under it) by the deep opacity map, where the renderer has one
    /// ([`FurRenderer::enable_deep_opacity`]); off = by the shadow map alone.
    pub deep_shadows: bool,
}

impl<'a> FurDraws<'a> {
    /// Every instance visible, in the order given (give them back to front), all parts on.
    pub fn new(instances: Vec<FurInstance<'a>>) -> FurDraws<'a> {
        let visible = (0..instances.len() as u32).collect();
        FurDraws {
            instances,
            visible,
            shells: true,
            fins: true,
            strands: true,
            cast_shadows: true,
            deep_shadows: true,
        }
    }

    fn each_visible(&self) -> impl Iterator<Item = (usize, &'a GpuFur)> + '_ {
        self.visible.iter().filter_map(|&i| {
            let i = i as usize;
            Some((i, self.instances.get(i)?.fur))
        })
    }
}

/// Shells and fins for one kind of render pass (colour format, depth format, sample count).
#[derive(Debug)]
pub struct FurRenderer {
    layouts: Layouts,
    target: TargetFormat,
    shells: ShellPass,
    fins: FinPass,
    strands: StrandPass,
    raymarch: RaymarchPass,
    frame_buffer: wgpu::Buffer,
    frame_bind_group: wgpu::BindGroup,
    /// The frame group with 1x1 stand-ins for the shadow maps, for drawing into a shadow map.
    casting_bind_group: wgpu::BindGroup,
    shadow_sampler: wgpu::Sampler,
    linear_sampler: wgpu::Sampler,
    stand_in: wgpu::TextureView,
    depth_stand_in: wgpu::TextureView,
    opacity_stand_in: wgpu::TextureView,
    /// The host's shadow map (or the stand-in).
    shadow_map: wgpu::TextureView,
    deep: Option<DeepOpacity>,
    /// The uploaded frame uses the deep opacity map (its pipelines are the deep variants).
    deep_on: bool,
    /// The frame group of the opacity pass: the fur's nearest surface bound, the rest stand-ins.
    opacity_bind_group: wgpu::BindGroup,
    objects: ObjectSlots,
    /// The ray march's exit distances, at the uploaded frame's size (while some fur is
    /// ray-marched), and each instance's draw group reading them.
    exits: Option<RaymarchExits>,
    march_groups: Vec<Option<wgpu::BindGroup>>,
}

impl FurRenderer {
    /// The fur pipelines for passes of `target`, with their own bind group layouts.
    pub fn new(device: &wgpu::Device, target: TargetFormat) -> FurRenderer {
        Self::with_layouts(device, Layouts::new(device), target)
    }

    /// [`FurRenderer::new`] sharing `layouts` (pelage's renderer shares its own).
    pub fn with_layouts(
        device: &wgpu::Device,
        layouts: Layouts,
        target: TargetFormat,
    ) -> FurRenderer {
        let shells = ShellPass::new(device, &layouts, &target);
        let fins = FinPass::new(device, &layouts, &target);
        let strands = StrandPass::new(device, &layouts, &target);
        let raymarch = RaymarchPass::new(device, &layouts, &target);
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("FurRenderer::frame_uniforms"),
            size: size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let shadow_sampler = crate::passes::shadow::comparison_sampler(device);
        let linear_sampler = crate::passes::deep_opacity::linear_sampler(device);
        let depth_stand_in = crate::passes::deep_opacity::stand_in_depth(device);
        let stand_in = crate::passes::shadow::stand_in_map(device);
        let opacity_stand_in = crate::passes::deep_opacity::stand_in_opacity(device);
        let maps = ShadowMaps {
            shadow: &stand_in,
            comparison: &shadow_sampler,
            body: &stand_in,
            fur_opacity: &opacity_stand_in,
            fur_depth: &depth_stand_in,
            linear: &linear_sampler,
        };
        let bind = |label| layouts.frame_bind_group(device, label, &frame_buffer, &maps);
        let frame_bind_group = bind("FurRenderer::frame_bind_group");
        let casting_bind_group = bind("FurRenderer::casting_bind_group");
        let opacity_bind_group = bind("FurRenderer::opacity_bind_group");
        let objects = ObjectSlots::new(device, &layouts, "FurRenderer::object_uniforms", 8);
        FurRenderer {
            layouts,
            target,
            shells,
            fins,
            strands,
            raymarch,
            exits: None,
            march_groups: Vec::new(),
            frame_buffer,
            frame_bind_group,
            casting_bind_group,
            shadow_sampler,
            linear_sampler,
            depth_stand_in,
            shadow_map: stand_in.clone(),
            stand_in,
            opacity_stand_in,
            deep: None,
            deep_on: false,
            opacity_bind_group,
            objects,
        }
    }

    /// Makes the deep opacity map (see [`crate::passes::deep_opacity`]): from now on fur shadows
    /// fur, the skin and (through [`FurRenderer::shadow_maps`]) anything else that reads it.
    /// Check [`crate::passes::deep_opacity::support`] on the adapter first.
    pub fn enable_deep_opacity(&mut self, device: &wgpu::Device) {
        self.deep = Some(DeepOpacity::new(device, &self.layouts));
        self.rebind(device);
    }

    /// True when [`FurRenderer::enable_deep_opacity`] made the deep opacity map.
    pub fn has_deep_opacity(&self) -> bool {
        self.deep.is_some()
    }

    /// The light's maps as the fur reads them, with `shadow` as the map of every caster (for a
    /// host's own frame bind group, so its surfaces read the same deep opacity map).
    pub fn shadow_maps<'a>(&'a self, shadow: &'a wgpu::TextureView) -> ShadowMaps<'a> {
        ShadowMaps {
            shadow,
            comparison: &self.shadow_sampler,
            body: &self.shadow_map,
            fur_opacity: self
                .deep
                .as_ref()
                .map_or(&self.opacity_stand_in, |d| &d.opacity_view),
            fur_depth: (self.deep.as_ref()).map_or(&self.depth_stand_in, |d| &d.nearest_view),
            linear: &self.linear_sampler,
        }
    }

    fn rebind(&mut self, device: &wgpu::Device) {
        let maps = self.shadow_maps(&self.shadow_map);
        let frame_bind_group = self.layouts.frame_bind_group(
            device,
            "FurRenderer::frame_bind_group",
            &self.frame_buffer,
            &maps,
        );
        let opacity = ShadowMaps {
            shadow: &self.stand_in,
            body: &self.stand_in,
            fur_opacity: &self.opacity_stand_in,
            ..maps
        };
        let opacity_bind_group = self.layouts.frame_bind_group(
            device,
            "FurRenderer::opacity_bind_group",
            &self.frame_buffer,
            &opacity,
        );
        self.frame_bind_group = frame_bind_group;
        self.opacity_bind_group = opacity_bind_group;
    }

    /// The `fur_shadow` frame uniform for `draws` seen with `uniforms` (its light and shadow
    /// switch): the deep opacity map's layer spacing, from the longest fur drawn.
    pub fn deep_shadow_uniform(&self, uniforms: &FrameUniforms, draws: &FurDraws<'_>) -> Vec4 {
        let Some(deep) = &self.deep else {
            return Vec4::ZERO;
        };
        if !(draws.deep_shadows && draws.cast_shadows && draws.shells)
            || uniforms.shadow.x < 0.5
            || draws.instances.is_empty()
        {
            return Vec4::ZERO;
        }
        let longest = (draws.instances.iter())
            .map(|d| {
                let scale = (d.transform.x_axis.truncate().length())
                    .max(d.transform.y_axis.truncate().length())
                    .max(d.transform.z_axis.truncate().length());
                d.fur.length * scale
            })
            .fold(0.0f32, f32::max);
        let z_per_world = uniforms.key_range.w;
        let layer = (longest * z_per_world).max(1e-6);
        Vec4::new(1.0, layer, 1.0 / deep.size as f32, 0.0)
    }

    /// The bind group layouts fur is made with ([`GpuFur::new`] takes them).
    pub fn layouts(&self) -> &Layouts {
        &self.layouts
    }

    /// The kind of pass this renderer records into.
    pub fn target(&self) -> TargetFormat {
        self.target
    }

    /// Binds the depth texture the fur reads its shadow from (a `texture_depth_2d`, compared
    /// with `LessEqual`), or none. The map is mapped by [`FurView::shadow`].
    pub fn set_shadow_map(&mut self, device: &wgpu::Device, map: Option<&wgpu::TextureView>) {
        self.shadow_map = map.unwrap_or(&self.stand_in).clone();
        self.rebind(device);
    }

    /// Fur described by `desc` on the host's `vertices` ([`GpuVertex`] layout, `VERTEX |
    /// STORAGE`, in `desc.mesh`'s vertex order). The UVs, colours and triangles come from
    /// `desc.mesh`.
    pub fn create_fur(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        desc: &FurDesc<'_>,
        vertices: &wgpu::Buffer,
    ) -> Result<GpuFur, RenderError> {
        let needed = desc.mesh.vertex_count() as u64 * size_of::<GpuVertex>() as u64;
        if vertices.size() < needed {
            return Err(RenderError::Geometry(format!(
                "the vertex buffer holds {} bytes, but {} vertices of {} bytes need {needed}",
                vertices.size(),
                desc.mesh.vertex_count(),
                size_of::<GpuVertex>()
            )));
        }
        let usage = wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::STORAGE;
        if !vertices.usage().contains(usage) {
            return Err(RenderError::Geometry(format!(
                "the vertex buffer's usage {:?} lacks VERTEX | STORAGE",
                vertices.usage()
            )));
        }
        if let Some(&i) = desc
            .mesh
            .indices
            .iter()
            .find(|&&i| i as usize >= desc.mesh.vertex_count())
        {
            return Err(RenderError::Geometry(format!(
                "index {i} is past the mesh's {} vertices",
                desc.mesh.vertex_count()
            )));
        }
        desc.look
            .validate()
            .map_err(|e| RenderError::Geometry(e.to_string()))?;
        let attributes = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("FurRenderer::attributes"),
            contents: bytemuck::cast_slice(&pack_attributes(desc.mesh)),
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::STORAGE,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("FurRenderer::indices"),
            contents: bytemuck::cast_slice(&desc.mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let geometry = FurGeometry {
            vertices: vertices.clone(),
            attributes,
            indices,
            index_count: desc.mesh.indices.len() as u32,
        };
        Ok(GpuFur::with_geometry(
            device,
            queue,
            &self.layouts,
            desc,
            geometry,
        ))
    }

    /// Uploads the view and every instance's transform; call before the pass that records.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        view: &FurView,
        draws: &FurDraws<'_>,
    ) {
        let mut uniforms = view.uniforms();
        uniforms.fur_shadow = self.deep_shadow_uniform(&uniforms, draws);
        self.prepare_uniforms(device, queue, &uniforms, draws);
    }

    /// [`FurRenderer::prepare`] from frame uniforms made elsewhere (pelage's renderer).
    pub fn prepare_uniforms(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        uniforms: &FrameUniforms,
        draws: &FurDraws<'_>,
    ) {
        queue.write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(uniforms));
        self.deep_on = uniforms.fur_shadow.x > 0.5;
        // An instance's strands are drawn only when the frame draws strands at all.
        let strands = |d: &FurInstance<'_>| {
            if draws.strands {
                d.strands
            } else {
                StrandLod::NONE
            }
        };
        self.objects.write_uniforms(
            device,
            queue,
            &self.layouts,
            (draws.instances.iter()).map(|d| {
                let lod = strands(d);
                let replace = lod.weight * d.fur.look.strand_replace.clamp(0.0, 1.0);
                crate::uniforms::ObjectUniforms::with_strands(d.transform, &lod, replace)
                    .with_shells(&d.shells)
            }),
        );
        // Ray-marched fur reads the exit distances at the frame's size.
        let marched = draws.instances.iter().any(|d| d.fur.look.raymarch);
        let size = (uniforms.viewport.x as u32, uniforms.viewport.y as u32);
        if !marched {
            self.exits = None;
            self.march_groups.clear();
            return;
        }
        if self.exits.as_ref().is_none_or(|e| e.size != size) {
            self.exits = Some(RaymarchExits::new(device, size));
        }
        let exits = self.exits.as_ref().expect("made above");
        self.march_groups = (draws.instances.iter())
            .map(|d| {
                (d.fur.look.raymarch)
                    .then(|| RaymarchPass::draw_group(device, &self.layouts, d.fur, exits))
            })
            .collect();
    }

    /// The ray march's exit pass (the back faces of every ray-marched boundary in view, their
    /// nearest distance per pixel), into `enc` before the pass that draws the fur, after
    /// skinning and the dynamics; nothing when no fur is ray-marched.
    pub fn record_raymarch_exits(
        &self,
        enc: &mut wgpu::CommandEncoder,
        draws: &FurDraws<'_>,
        stats: &mut FrameStats,
    ) {
        let Some(exits) = &self.exits else {
            return;
        };
        let mut pass = exits.begin_pass(enc);
        pass.set_pipeline(self.raymarch.exit_pipeline());
        pass.set_bind_group(0, &self.frame_bind_group, &[]);
        for (i, fur) in draws.each_visible() {
            if fur.look.raymarch && draws.shells {
                self.objects.bind(&mut pass, 2, i);
                RaymarchPass::record_exit(&mut pass, fur, stats);
            }
        }
    }

    /// Strands, fins, then shells, of the visible instances, into `pass` (a pass of this
    /// renderer's [`TargetFormat`], after the opaque geometry).
    pub fn record(&self, pass: &mut wgpu::RenderPass<'_>, draws: &FurDraws<'_>) -> FrameStats {
        let mut stats = FrameStats::default();
        self.record_strands(pass, draws, &mut stats);
        self.record_fins(pass, draws, &mut stats);
        self.record_shells(pass, draws, &mut stats);
        stats
    }

    /// The strands' compute step for this frame (their points and ribbons, from the skinned
    /// vertices and tips), into `enc` after skinning and the dynamics and before the pass that
    /// draws them ([`FurRenderer::record_strands`]).
    pub fn record_strand_geometry(&self, enc: &mut wgpu::CommandEncoder, draws: &FurDraws<'_>) {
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
            label: Some("FurRenderer::strand_geometry"),
            timestamp_writes: None,
        });
        pass.set_bind_group(0, &self.frame_bind_group, &[]);
        for &i in &draws.visible {
            let Some(d) = draws.instances.get(i as usize).filter(drawn) else {
                continue;
            };
            self.objects.bind_compute(&mut pass, 2, i as usize);
            (self.strands).record_expand(&mut pass, d.fur, &d.strands, self.deep_on);
        }
    }

    /// The strands alone (when `draws.strands`, of the instances with strands and a strand
    /// weight above 0; [`FurRenderer::record_strand_geometry`] first). Before the fins and
    /// shells: they write depth on multisampled targets.
    pub fn record_strands(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        draws: &FurDraws<'_>,
        stats: &mut FrameStats,
    ) {
        if !draws.strands {
            return;
        }
        pass.set_bind_group(0, &self.frame_bind_group, &[]);
        for &i in &draws.visible {
            let Some(d) = draws.instances.get(i as usize) else {
                continue;
            };
            if d.strands.share <= 0.0 {
                continue;
            }
            self.objects.bind(pass, 2, i as usize);
            self.strands.record(pass, d.fur, &d.strands, stats);
        }
    }

    /// The fins alone (when `draws.fins`).
    pub fn record_fins(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        draws: &FurDraws<'_>,
        stats: &mut FrameStats,
    ) {
        if !draws.fins {
            return;
        }
        pass.set_bind_group(0, &self.frame_bind_group, &[]);
        for &i in &draws.visible {
            let Some(d) = draws.instances.get(i as usize).filter(|d| d.fins) else {
                continue;
            };
            self.objects.bind(pass, 2, i as usize);
            self.fins.record(pass, d.fur, self.deep_on, stats);
        }
    }

    /// The shells alone (when `draws.shells`), one instanced draw per object.
    pub fn record_shells(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        draws: &FurDraws<'_>,
        stats: &mut FrameStats,
    ) {
        if !draws.shells {
            return;
        }
        pass.set_bind_group(0, &self.frame_bind_group, &[]);
        for &i in &draws.visible {
            let Some(d) = draws.instances.get(i as usize) else {
                continue;
            };
            self.objects.bind(pass, 2, i as usize);
            if d.fur.look.raymarch {
                // prepare_uniforms made the group of every ray-marched instance.
                if let Some(Some(group)) = self.march_groups.get(i as usize) {
                    self.raymarch
                        .record(pass, d.fur, group, self.deep_on, stats);
                }
            } else {
                (self.shells).record(pass, d.fur, &d.shells, self.deep_on, stats);
            }
        }
    }

    /// Every instance's shells as shadow casters into a `Depth32Float` shadow map pass whose
    /// light the uploaded view's [`FurShadow::light_view_proj`] describes (when
    /// `draws.cast_shadows` and `draws.shells`).
    pub fn record_shadow_casters(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        draws: &FurDraws<'_>,
        stats: &mut FrameStats,
    ) {
        if !(draws.cast_shadows && draws.shells) || draws.instances.is_empty() {
            return;
        }
        pass.set_pipeline(&self.shells.shadow_pipeline);
        pass.set_bind_group(0, &self.casting_bind_group, &[]);
        for (i, d) in draws.instances.iter().enumerate() {
            self.objects.bind(pass, 2, i);
            ShellPass::record_casters(pass, d.fur, &d.shells, stats);
        }
    }

    /// The deep opacity map of every instance (when the renderer has one and the uploaded
    /// uniforms turned it on): two passes from the light, recorded into `enc` before the passes
    /// that read it. The second pass gets `timestamps`.
    pub fn record_deep_opacity(
        &self,
        enc: &mut wgpu::CommandEncoder,
        draws: &FurDraws<'_>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
        stats: &mut FrameStats,
    ) {
        let Some(deep) = &self.deep else {
            return;
        };
        if !(draws.deep_shadows && draws.cast_shadows && draws.shells) {
            return;
        }
        {
            let mut pass = deep.begin_pass(enc, true, None);
            pass.set_pipeline(&deep.outer_pipeline);
            pass.set_bind_group(0, &self.casting_bind_group, &[]);
            for (i, d) in draws.instances.iter().enumerate() {
                self.objects.bind(&mut pass, 2, i);
                ShellPass::bind_fur(&mut pass, d.fur);
                pass.draw_indexed(0..d.fur.geometry.index_count, 0, 0..1);
                stats.draw_calls += 1;
            }
        }
        let mut pass = deep.begin_pass(enc, false, timestamps);
        pass.set_pipeline(&deep.opacity_pipeline);
        pass.set_bind_group(0, &self.opacity_bind_group, &[]);
        for (i, d) in draws.instances.iter().enumerate() {
            self.objects.bind(&mut pass, 2, i);
            ShellPass::record_casters(&mut pass, d.fur, &d.shells, stats);
        }
    }
}
