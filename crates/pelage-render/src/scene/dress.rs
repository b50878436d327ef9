//! Dressing a model with fur: the one call every program uses ([`GpuModel::dress`]), so that the
//! CLI, the viewer, the web page and an engine plugin put the same fur on the same model. The
//! unit conventions live here: a fur preset's length is a fraction of the subject's rest
//! diagonal, and its dynamics see the subject as `body_size` metres across.

use crate::gpu::context::GpuContext;
use crate::renderer::Renderer;
use crate::resources::fur::GpuFurTextures;
use crate::scene::model::GpuModel;
use pelage_core::dynamics::FurDynamics;
use pelage_core::fur::FurParams;
use pelage_core::fur_look::FurLook;
use pelage_core::groom::Groom;
use pelage_core::mesh::Aabb;
use pelage_core::model::Model;

/// A fur preset on the GPU: what [`GpuModel::dress`] grows. The files behind it (a bake, the
/// look, the dynamics) are read by `pelage_asset::fur_preset`.
#[derive(Debug, Clone, Copy)]
pub struct Coat<'a> {
    /// The bake's volume and fin textures.
    pub textures: &'a GpuFurTextures,
    /// The bake's hair parameters (the strands' shapes and seed).
    pub params: &'a FurParams,
    /// How the fur is drawn; its `length` is a fraction of the subject's rest diagonal.
    pub look: &'a FurLook,
    /// How the fur moves (on when `enabled`).
    pub dynamics: &'a FurDynamics,
    /// The character's groom (painted length, density, direction, clumps, tint), in its UV set
    /// of the furry meshes; `None` grows the preset's fur everywhere alike.
    pub groom: Option<&'a Groom>,
}

impl Coat<'_> {
    /// The fur's full length in world units on a subject whose rest bounds are `rest`.
    pub fn length(&self, rest: &Aabb) -> f32 {
        self.look.length * rest.diagonal()
    }
}

/// World units per metre for the dynamics of a subject whose rest bounds are `rest`: it is
/// `dynamics.body_size` metres across.
pub fn units_per_metre(rest: &Aabb, dynamics: &FurDynamics) -> f32 {
    rest.diagonal() / dynamics.body_size
}

/// What could not be grown by [`GpuModel::dress`] (the fur itself always is).
#[derive(Debug, thiserror::Error)]
pub enum DressError {
    /// The look's strands were refused (count or segments out of range).
    #[error("strands: {0}")]
    Strands(#[from] pelage_core::fur::strands::StrandError),
    /// The dynamics were refused (parameters out of range).
    #[error("fur dynamics: {0}")]
    Dynamics(#[from] crate::gpu::error::RenderError),
}

impl GpuModel {
    /// Grooms the fur of every furry part with `groom` (maps in its UV set, shared by the parts;
    /// `None`: the neutral groom), `textures` the ones the fur was grown with. Strands grown
    /// after it root where its density says; those grown before keep their roots.
    pub fn set_groom(
        &mut self,
        ctx: &GpuContext,
        renderer: &Renderer,
        model: &Model,
        textures: &GpuFurTextures,
        groom: Option<&Groom>,
    ) {
        self.groom = groom.cloned();
        for part in &mut self.parts {
            let mesh = &model.meshes[part.mesh_index].primitives[part.primitive].mesh;
            if let Some(fur) = part.fur.as_mut() {
                fur.set_groom(
                    &ctx.device,
                    &ctx.queue,
                    &renderer.layouts,
                    textures,
                    groom,
                    mesh,
                );
            }
        }
    }

    /// Dresses the model (made with fur slots: `GpuModel::new(.., furry = true)`) with `coat`,
    /// sized to its rest bounds `rest`: fur on every part but the bare ones, [`Coat::length`]
    /// long; the look's strands (none when it grows none; whether they are drawn is the frame's
    /// switch); a simulation per furry part in a world of [`units_per_metre`], running when
    /// the dynamics are enabled (so a viewer can switch it on later with
    /// [`GpuModel::set_dynamics`]). Replaces earlier fur, strands and simulations. Every step
    /// is tried; the first refused one is returned (the fur stays, without what was refused).
    pub fn dress(
        &mut self,
        ctx: &GpuContext,
        renderer: &Renderer,
        model: &Model,
        coat: &Coat<'_>,
        rest: &Aabb,
    ) -> Result<(), DressError> {
        let look = coat.look;
        self.add_fur(ctx, renderer, model, coat.textures, look, coat.length(rest));
        self.set_groom(ctx, renderer, model, coat.textures, coat.groom);
        let strands = if look.strands > 0 {
            let (n, segments) = (look.strands, look.strand_segments);
            self.grow_strands(ctx, renderer, model, coat.params, n, segments)
        } else {
            Ok(())
        };
        let upm = units_per_metre(rest, coat.dynamics);
        let dynamics = self.enable_dynamics(ctx, renderer, coat.dynamics, upm);
        strands?;
        dynamics?;
        Ok(())
    }
}
