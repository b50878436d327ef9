//! The viewer's GPU objects besides the Renderer: the subject (a model on the GPU, with fur),
//! the ground, and the colour target the 3D view is drawn into and shown by egui.

use super::brush::Grooming;
use super::load::{Loaded, clip_names};
use super::overlay::EdgeLists;
use pelage_core::dynamics::FurDynamics;
use pelage_core::fur::FurParams;
use pelage_core::fur_look::FurLook;
use pelage_core::mesh::Aabb;
use pelage_core::model::Model;
use pelage_render::{
    Coat, GpuContext, GpuFurTextures, GpuMaterial, GpuMesh, GpuModel, RenderError, Renderer,
    TargetViews, posed_bounds,
};
use pelage_render::{FrameBuffers, target_texture};

/// A loaded model on the GPU.
#[derive(Debug)]
pub struct Subject {
    pub name: String,
    pub model: Model,
    pub gpu: GpuModel,
    pub edges: EdgeLists,
    /// Bounds at time 0 of the first clip: frames the camera, sizes the fur and the ground.
    pub rest: Aabb,
    pub clips: Vec<String>,
    /// The file it came from (none for the built-in creature).
    pub path: Option<std::path::PathBuf>,
    /// Its groom, the brush's canvas and the undo stack.
    pub grooming: Grooming,
}

impl Subject {
    pub fn new(ctx: &GpuContext, renderer: &Renderer, loaded: Loaded) -> anyhow::Result<Subject> {
        let model = loaded.model;
        // Smoothed normals: fur shells need them on flat-shaded or seamed meshes.
        let gpu = GpuModel::new(ctx, renderer, &model, true);
        if gpu.parts.is_empty() {
            anyhow::bail!("{}: the default scene draws no triangles", loaded.name);
        }
        let clip = (!model.clips.is_empty()).then_some(0);
        let rest = posed_bounds(&model, &model.pose(clip, 0.0));
        if !(rest.min.is_finite() && rest.max.is_finite()) {
            anyhow::bail!("{}: the model has no finite bounds", loaded.name);
        }
        let groom = loaded.carried.map(|c| c.groom).unwrap_or_default();
        let grooming = Grooming::new(&model, groom, &loaded.name);
        Ok(Subject {
            path: loaded.path,
            grooming,
            name: loaded.name,
            edges: EdgeLists::new(&model),
            clips: clip_names(&model),
            rest,
            gpu,
            model,
        })
    }

    /// Fur length in world units for `look`: a fraction of the rest bounds' diagonal, as in
    /// `pelage render` and `pelage demo`.
    pub fn fur_length(&self, look: &FurLook) -> f32 {
        look.length * self.rest.diagonal()
    }

    /// World units per metre for `dynamics`: the rest bounds' diagonal is its body size.
    fn units_per_metre(&self, dynamics: &FurDynamics) -> f32 {
        pelage_render::units_per_metre(&self.rest, dynamics)
    }

    /// (Re)grows the fur from `textures` (after a bake or a model change), with its
    /// simulation (running or not as `dynamics` says).
    #[allow(clippy::too_many_arguments)] // the fur's every input, each named at the call
    pub fn grow_fur(
        &mut self,
        ctx: &GpuContext,
        renderer: &Renderer,
        textures: &GpuFurTextures,
        params: &FurParams,
        look: &FurLook,
        dynamics: &FurDynamics,
    ) {
        let coat = Coat {
            textures,
            params,
            look,
            dynamics,
            groom: self.grooming.coat_groom(),
        };
        if let Err(e) = (self.gpu).dress(ctx, renderer, &self.model, &coat, &self.rest) {
            log::warn!("{e}");
        }
    }

    /// Hands the groom to the grown fur (after a stroke, an undo or a redo): its maps are
    /// uploaded again, nothing is baked.
    pub fn upload_groom(
        &mut self,
        ctx: &GpuContext,
        renderer: &Renderer,
        textures: &GpuFurTextures,
    ) {
        let groom = self.grooming.coat_groom();
        self.gpu
            .set_groom(ctx, renderer, &self.model, textures, groom);
    }

    /// (Re)grows the fur's strands as `look` asks (none for 0), with the hair shapes of `params`.
    pub fn grow_strands(
        &mut self,
        ctx: &GpuContext,
        renderer: &Renderer,
        params: &FurParams,
        look: &FurLook,
    ) {
        let r = self.gpu.grow_strands(
            ctx,
            renderer,
            &self.model,
            params,
            look.strands,
            look.strand_segments,
        );
        if let Err(e) = r {
            log::warn!("{e}");
        }
    }

    /// New dynamics parameters for the grown fur's simulations (live).
    pub fn set_dynamics(
        &mut self,
        ctx: &GpuContext,
        dynamics: &FurDynamics,
    ) -> Result<(), RenderError> {
        let upm = self.units_per_metre(dynamics);
        self.gpu.set_dynamics(ctx, dynamics, upm)
    }

    /// Changes the look of the grown fur (uniforms only).
    pub fn set_look(&mut self, ctx: &GpuContext, look: &FurLook) {
        let length = self.fur_length(look);
        for part in &mut self.gpu.parts {
            if let Some(f) = part.fur.as_mut() {
                f.length = length;
                f.set_shells(&ctx.queue, look);
            }
        }
    }
}

/// A cobblestone square under the subject.
#[derive(Debug)]
pub struct Ground {
    pub mesh: GpuMesh,
    pub material: GpuMaterial,
}

impl Ground {
    pub fn new(ctx: &GpuContext, renderer: &Renderer, size: f32) -> Ground {
        let material = renderer.cobblestone_material(ctx, 256, 8, 7);
        let mesh = GpuMesh::new(&ctx.device, &pelage_core::procedural::ground(size, 16, 6.0));
        Ground { mesh, material }
    }
}

/// The 3D view's target: the renderer's multisampled buffers and a single-sample colour texture
/// in the renderer's format (sRGB-encoded bytes) that egui samples through a second, plain
/// `Rgba8Unorm` view: egui-wgpu expects gamma-encoded texels and does the sRGB maths itself.
#[derive(Debug)]
pub struct ViewTarget {
    pub buffers: FrameBuffers,
    /// The texture the renderer resolves into (sRGB: shaders write linear light).
    color: wgpu::Texture,
    /// Its view.
    pub view: wgpu::TextureView,
    /// Where devices that cannot view an sRGB texture as linear (`VIEW_FORMATS`, missing on
    /// GL) get egui's copy: the same bytes in a texture of egui's format.
    egui_copy: Option<wgpu::Texture>,
    /// The same texels for egui, read as they are stored.
    pub egui_view: wgpu::TextureView,
}

/// The format egui-wgpu takes native textures in.
const EGUI_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

impl ViewTarget {
    pub fn new(ctx: &GpuContext, width: u32, height: u32) -> Result<ViewTarget, RenderError> {
        let buffers = FrameBuffers::new(ctx, width, height, pelage_render::COLOR_FORMAT)?;
        let reinterpret = ctx
            .adapter
            .get_downlevel_capabilities()
            .flags
            .contains(wgpu::DownlevelFlags::VIEW_FORMATS);
        let texture = |label, format, usage, view_formats: &[wgpu::TextureFormat]| {
            target_texture(ctx, label, (width, height), format, 1, usage, view_formats)
        };
        let color = texture(
            "ViewTarget::color",
            pelage_render::COLOR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            if reinterpret { &[EGUI_FORMAT] } else { &[] },
        );
        let view = color.create_view(&Default::default());
        // sRGB and linear formats of the same texels are copy-compatible: where a view cannot
        // reinterpret them, a copy after each frame does.
        let egui_copy = (!reinterpret).then(|| {
            texture(
                "ViewTarget::egui_copy",
                EGUI_FORMAT,
                wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                &[],
            )
        });
        let egui_view = match &egui_copy {
            Some(t) => t.create_view(&Default::default()),
            None => color.create_view(&wgpu::TextureViewDescriptor {
                label: Some("ViewTarget::egui_view"),
                format: Some(EGUI_FORMAT),
                ..Default::default()
            }),
        };
        Ok(ViewTarget {
            buffers,
            color,
            view,
            egui_copy,
            egui_view,
        })
    }

    /// After a frame is rendered: brings egui's copy up to date where there is one.
    pub fn present_to_egui(&self, ctx: &GpuContext) {
        let Some(copy) = &self.egui_copy else {
            return;
        };
        let mut enc = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("ViewTarget::present_to_egui"),
            });
        enc.copy_texture_to_texture(
            self.color.as_image_copy(),
            copy.as_image_copy(),
            self.color.size(),
        );
        ctx.queue.submit([enc.finish()]);
    }

    pub fn size(&self) -> (u32, u32) {
        (self.buffers.width, self.buffers.height)
    }

    pub fn views(&self) -> TargetViews<'_> {
        TargetViews {
            buffers: &self.buffers,
            resolve: &self.view,
        }
    }
}
