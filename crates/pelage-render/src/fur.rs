//! [`FurRenderer`]: the fur, recorded into passes that someone else owns, in four phases.
//!
//! A host program (an engine, a tool, pelage's own [`crate::renderer::Renderer`]) makes one for
//! the colour format, depth format and sample count of its pass, makes a [`GpuFur`] per furry
//! mesh from a fur bake and the host's own vertex buffer (or lets
//! [`GpuModel::dress`](crate::scene::model::GpuModel::dress) do all of it), and each frame:
//!
//! 1. **prepare** ([`FurRenderer::prepare`]): camera, light and transforms uploaded, the
//!    per-frame groups made;
//! 2. **pre-passes** ([`FurRenderer::record_pre_passes`]), into the encoder after skinning, the
//!    dynamics and the host's own shadow maps, before the pass that draws the fur: the deep
//!    opacity map, the strands' geometry, the ray march's exit distances (each only when some
//!    fur needs it);
//! 3. **shadow casters** ([`FurRenderer::record_shadow_casters`]), into the host's shadow-map
//!    pass when the fur casts hashed shadows there (not needed with the deep opacity map);
//! 4. **record** ([`FurRenderer::record`]), inside the host's colour pass after its opaque
//!    geometry: strands, fins, then the coat (shells, or the ray march, per instance) back to
//!    front, blended, depth-tested against what the pass drew.
//!
//! Each technique is one module owning its pipelines and per-frame state ([`shells`],
//! [`fins`], [`strands`], [`raymarch`], [`deep_opacity`]); this file only sequences them.
//!
//! The vertex buffer holds [`GpuVertex`]es (48 bytes: position, normal, tangent as
//! `vec4<f32>`), in the mesh's vertex order, with `VERTEX | STORAGE` usage (the fins read it as
//! storage). A host that skins on the GPU writes it from its own compute pass, or runs pelage's
//! [`SkinPass`](crate::passes::skin::SkinPass) into it; a host that skins in its vertex shader
//! runs the `SkinPass` once per frame into this buffer for the fur (its own draws are
//! untouched). Shadows are optional: [`FurRenderer::set_shadow_map`] binds a depth texture the
//! host rendered from its light, and [`FurShadow`] says how it maps the world. For fur that
//! shadows fur (and the host's surfaces, through [`FurRenderer::shadow_maps`] in its own frame
//! group), call [`FurRenderer::enable_deep_opacity`] once, where
//! [`deep_opacity::support`] allows.
//!
//! Fur that moves: make a [`DynamicsPass`](crate::passes::dynamics::DynamicsPass) and a
//! [`GpuFurSim`](crate::resources::sim::GpuFurSim) per fur, call
//! [`GpuFurSim::advance`](crate::resources::sim::GpuFurSim::advance) with the scene time each
//! frame and record the pass after skinning: it writes [`GpuFur::tips`], which the shells, fins
//! and casters recorded here bend toward.
//!
//! Nothing here installs a device error handler or reads files; errors surface through the
//! host's own wgpu error handling.

pub mod deep_opacity;
pub mod fins;
pub(crate) mod pipelines;
pub mod raymarch;
pub(crate) mod shared;
pub mod shells;
pub mod strands;

use crate::frame::draws::{FurDraws, FurView};
use crate::frame::hooks::{FrameHooks, Mark, NoHooks, PassKind};
use crate::fur::deep_opacity::DeepOpacity;
use crate::fur::fins::FinPass;
use crate::fur::raymarch::RaymarchPass;
use crate::fur::shared::FurFrame;
use crate::fur::shells::ShellPass;
use crate::fur::strands::StrandPass;
use crate::gpu::error::RenderError;
use crate::gpu::layouts::{Layouts, ShadowMaps};
use crate::gpu::target::TargetFormat;
use crate::gpu::uniforms::{FrameUniforms, ObjectUniforms};
use crate::resources::fur::{FurDesc, FurGeometry, GpuFur};
use crate::resources::mesh::{GpuVertex, pack_attributes};
use crate::resources::object_slots::ObjectSlots;
use glam::Vec4;
use pelage_core::fur_look::StrandLod;
use pelage_core::scene_graph::FrameStats;
use wgpu::util::DeviceExt;

/// The fur for one kind of render pass (colour format, depth format, sample count).
#[derive(Debug)]
pub struct FurRenderer {
    layouts: Layouts,
    target: TargetFormat,
    // The techniques, each owning its pipelines and per-frame state.
    shells: ShellPass,
    fins: FinPass,
    strands: StrandPass,
    raymarch: RaymarchPass,
    deep: Option<DeepOpacity>,
    // The frame: uniforms, group 0 for colour draws and for draws into the light's maps,
    // the object slots, and the light's maps bound in them.
    frame_buffer: wgpu::Buffer,
    frame_bind_group: wgpu::BindGroup,
    /// The frame group with 1x1 stand-ins for the shadow maps, for drawing into a shadow map.
    casting_bind_group: wgpu::BindGroup,
    objects: ObjectSlots,
    shadow_sampler: wgpu::Sampler,
    linear_sampler: wgpu::Sampler,
    stand_in: wgpu::TextureView,
    depth_stand_in: wgpu::TextureView,
    opacity_stand_in: wgpu::TextureView,
    /// The host's shadow map (or the stand-in).
    shadow_map: wgpu::TextureView,
    /// The uploaded frame uses the deep opacity map (its pipelines are the deep variants).
    deep_on: bool,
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
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("FurRenderer::frame_uniforms"),
            size: size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let shadow_sampler = crate::gpu::samplers::comparison_sampler(device);
        let linear_sampler = crate::gpu::samplers::linear_sampler(device);
        let depth_stand_in = crate::gpu::samplers::stand_in_depth(device);
        let stand_in = crate::gpu::samplers::stand_in_map(device);
        let opacity_stand_in = crate::gpu::samplers::stand_in_opacity(device);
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
        FurRenderer {
            shells: ShellPass::new(device, &layouts, &target),
            fins: FinPass::new(device, &layouts, &target),
            strands: StrandPass::new(device, &layouts, &target),
            raymarch: RaymarchPass::new(device, &layouts, &target),
            deep: None,
            objects: ObjectSlots::new(device, &layouts, "FurRenderer::object_uniforms", 8),
            layouts,
            target,
            frame_buffer,
            frame_bind_group,
            casting_bind_group,
            shadow_sampler,
            linear_sampler,
            depth_stand_in,
            shadow_map: stand_in.clone(),
            stand_in,
            opacity_stand_in,
            deep_on: false,
        }
    }

    /// Makes the deep opacity map (see [`deep_opacity`]): from now on fur shadows fur, the skin
    /// and (through [`FurRenderer::shadow_maps`]) anything else that reads it. Check
    /// [`deep_opacity::support`] on the adapter first.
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
            fur_opacity: (self.deep.as_ref()).map_or(&self.opacity_stand_in, |d| &d.opacity_view),
            fur_depth: (self.deep.as_ref()).map_or(&self.depth_stand_in, |d| &d.nearest_view),
            linear: &self.linear_sampler,
        }
    }

    fn rebind(&mut self, device: &wgpu::Device) {
        let maps = self.shadow_maps(&self.shadow_map);
        self.frame_bind_group = self.layouts.frame_bind_group(
            device,
            "FurRenderer::frame_bind_group",
            &self.frame_buffer,
            &maps,
        );
        if let Some(deep) = self.deep.as_mut() {
            let samplers = (&self.shadow_sampler, &self.linear_sampler);
            let stand_ins = (&self.stand_in, &self.opacity_stand_in);
            deep.bind(
                device,
                &self.layouts,
                &self.frame_buffer,
                samplers,
                stand_ins,
            );
        }
    }

    /// The `fur_shadow` frame uniform for `draws` seen with `uniforms` (its light and shadow
    /// switch): the deep opacity map's layer spacing, from the longest fur drawn; zero without
    /// the map.
    pub fn deep_shadow_uniform(&self, uniforms: &FrameUniforms, draws: &FurDraws<'_>) -> Vec4 {
        (self.deep.as_ref()).map_or(Vec4::ZERO, |d| d.layer_uniform(uniforms, draws))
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

    fn frame(&self) -> FurFrame<'_> {
        FurFrame {
            group: &self.frame_bind_group,
            casting: &self.casting_bind_group,
            objects: &self.objects,
            deep_on: self.deep_on,
        }
    }

    /// Phase 1, prepare: uploads the view and every instance's uniforms and makes the frame's
    /// per-technique groups; before anything of the frame is recorded.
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
        self.deep_on = self.deep.is_some() && uniforms.fur_shadow.x > 0.5;
        // An instance's strands are drawn only when the frame draws strands at all.
        let strands = |d: &crate::frame::draws::FurInstance<'_>| {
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
                ObjectUniforms::with_strands(d.transform, &lod, replace).with_shells(&d.shells)
            }),
        );
        let size = (uniforms.viewport.x as u32, uniforms.viewport.y as u32);
        self.raymarch.prepare(device, &self.layouts, draws, size);
    }

    /// Phase 2, pre-passes, into `enc` after skinning, the dynamics and the host's shadow maps
    /// and before the pass that draws the fur: the deep opacity map (when the prepared frame
    /// uses it; its second pass gets the hooks' last shadow timestamps), the strands' geometry
    /// for this view, the ray march's exit distances. Each records nothing when no fur needs
    /// it.
    pub fn record_pre_passes(
        &self,
        enc: &mut wgpu::CommandEncoder,
        draws: &FurDraws<'_>,
        hooks: &mut dyn FrameHooks,
        stats: &mut FrameStats,
    ) {
        let frame = self.frame();
        self.record_deep_opacity(enc, draws, hooks, stats);
        self.strands.record_geometry(enc, &frame, draws);
        self.raymarch.record_exits(enc, &frame, draws, stats);
    }

    /// The deep opacity map alone (the first pre-pass), for the 2002 path, which draws no
    /// strands and no ray march.
    pub(crate) fn record_deep_opacity(
        &self,
        enc: &mut wgpu::CommandEncoder,
        draws: &FurDraws<'_>,
        hooks: &mut dyn FrameHooks,
        stats: &mut FrameStats,
    ) {
        if let Some(deep) = self.deep.as_ref().filter(|_| self.deep_on) {
            let writes = hooks.timestamps(PassKind::Shadow, false, true);
            deep.record(enc, &self.frame(), draws, writes, stats);
        }
    }

    /// Phase 3, shadow casters: every instance's shells as hashed alpha-tested casters into a
    /// `Depth32Float` shadow-map pass whose light the prepared view's
    /// [`FurShadow::light_view_proj`](crate::frame::draws::FurShadow::light_view_proj) describes (when `draws.cast_shadows` and `draws.shells`;
    /// a frame with the deep opacity map on needs none).
    pub fn record_shadow_casters(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        draws: &FurDraws<'_>,
        stats: &mut FrameStats,
    ) {
        self.shells
            .record_casters_all(pass, &self.frame(), draws, stats);
    }

    /// Phase 4, record: strands, fins, then the coat (shells or ray march) of the visible
    /// instances, into `pass` (a pass of this renderer's [`TargetFormat`], after the opaque
    /// geometry).
    pub fn record(&self, pass: &mut wgpu::RenderPass<'_>, draws: &FurDraws<'_>) -> FrameStats {
        let mut stats = FrameStats::default();
        self.record_with_hooks(pass, draws, &NoHooks, &mut stats);
        stats
    }

    /// [`FurRenderer::record`] with `hooks` marked between the parts (a profiler's
    /// timestamps and fragment counts) and the counts added to `stats`.
    pub fn record_with_hooks(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        draws: &FurDraws<'_>,
        hooks: &dyn FrameHooks,
        stats: &mut FrameStats,
    ) {
        let frame = self.frame();
        self.strands.record_all(pass, &frame, draws, stats);
        hooks.mark(pass, Mark::BeforeFins);
        self.fins.record_all(pass, &frame, draws, stats);
        hooks.mark(pass, Mark::BeforeShells);
        self.record_coat(pass, &frame, draws, stats);
        hooks.mark(pass, Mark::AfterShells);
    }

    /// The coat, one back-to-front loop over the visible instances (when `draws.shells`): each
    /// draws its shells, or its ray-marched layer where its look says so, so blending order
    /// holds across techniques.
    fn record_coat(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &FurFrame<'_>,
        draws: &FurDraws<'_>,
        stats: &mut FrameStats,
    ) {
        if !draws.shells {
            return;
        }
        pass.set_bind_group(0, frame.group, &[]);
        for &i in &draws.visible {
            let Some(d) = draws.instances.get(i as usize) else {
                continue;
            };
            frame.objects.bind(pass, 2, i as usize);
            if d.fur.look.raymarch {
                (self.raymarch).record_instance(pass, i as usize, d.fur, frame.deep_on, stats);
            } else {
                (self.shells).record(pass, d.fur, &d.shells, frame.deep_on, stats);
            }
        }
    }
}
