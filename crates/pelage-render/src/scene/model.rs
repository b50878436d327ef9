//! A [`Model`] on the GPU: one part per drawn primitive (mesh buffers, optional compute skin,
//! material, optional fur). [`GpuModel::update`] uploads a pose's joint matrices;
//! [`GpuModel::add_to`] puts its objects and skins into a [`FrameScene`].

use crate::frame::scene::FrameScene;
use crate::frame::scene::SceneObject;
use crate::gpu::context::GpuContext;
use crate::gpu::error::RenderError;
use crate::renderer::Renderer;
use crate::resources::fur::GpuFur;
use crate::resources::fur::GpuFurTextures;
use crate::resources::material::GpuMaterial;
use crate::resources::material::ImageRef;
use crate::resources::material::MaterialDesc;
use crate::resources::material::MaterialMaps;
use crate::resources::material::SpecularModel;
use crate::resources::mesh::GpuMesh;
use crate::resources::sim::GpuFurSim;
use crate::resources::skin::GpuSkin;
use glam::{Mat4, Vec3, Vec4};
use pelage_core::animation::Pose;
use pelage_core::dynamics::FurDynamics;
use pelage_core::edges::welded_normals;
use pelage_core::fur_look::FurLook;
use pelage_core::material::{Material, TextureRef};
use pelage_core::mesh::{Aabb, Mesh};
use pelage_core::model::{Model, PoseMatrices};

/// One drawn primitive of one node.
#[derive(Debug)]
pub struct GpuModelPart {
    /// Index of the node in the model's hierarchy.
    pub node: usize,
    /// Index of the node's mesh in [`Model::meshes`].
    pub mesh_index: usize,
    /// Index of the primitive within that mesh.
    pub primitive: usize,
    /// The primitive's buffers; a skinned part's vertices are rewritten by its skin every frame.
    pub mesh: GpuMesh,
    /// Skin index and the compute skinning state, when the primitive is drawn skinned.
    pub skin: Option<(usize, GpuSkin)>,
    /// The primitive's glTF material (see [`material_of`]).
    pub material: GpuMaterial,
    /// Fur grown by [`GpuModel::add_fur`]; None until then.
    pub fur: Option<GpuFur>,
    /// The fur's simulation, made by [`GpuModel::enable_dynamics`].
    pub sim: Option<GpuFurSim>,
    /// Placement: identity for skinned parts (skinning outputs world space), else the node's
    /// world matrix.
    pub transform: Mat4,
}

/// A whole [`Model`] uploaded for drawing, with the pose matrices of its last update.
#[derive(Debug)]
pub struct GpuModel {
    /// One part per drawn primitive with triangles, in node then primitive order.
    pub parts: Vec<GpuModelPart>,
    matrices: PoseMatrices,
    /// The groom of its fur ([`GpuModel::set_groom`]), which strands grown later follow.
    pub(crate) groom: Option<pelage_core::groom::Groom>,
}

/// The image behind a texture slot, when it was loaded.
fn texture_image(model: &Model, slot: Option<TextureRef>) -> Option<ImageRef<'_>> {
    let t = model.textures.get(slot?.texture)?;
    let img = model.images.get(t.image?)?;
    Some(ImageRef {
        width: img.width,
        height: img.height,
        rgba: &img.rgba8,
    })
}

/// The base colour image of a material, when it has one that was loaded.
pub fn base_color_image(model: &Model, material: Option<usize>) -> Option<ImageRef<'_>> {
    texture_image(model, model.materials.get(material?)?.base_color_texture)
}

/// A glTF material as the renderer's description and maps: metallic-roughness onto
/// Blinn-Phong, its normal map with the material's scale (see [`SpecularModel`]).
pub fn material_of(model: &Model, material: Option<usize>) -> (MaterialDesc, MaterialMaps<'_>) {
    let default = Material::default();
    let m = material
        .and_then(|i| model.materials.get(i))
        .unwrap_or(&default);
    let desc = MaterialDesc {
        base_color: m.base_color_factor,
        specular: Vec3::ONE,
        shininess: 1.0,
        normal_scale: m.normal_scale,
        gloss_in_alpha: false,
        model: SpecularModel::MetallicRoughness {
            metallic: m.metallic_factor,
            roughness: m.roughness_factor,
        },
        // The emissive texture is not drawn: its factor alone would light the whole surface.
        emissive: if m.emissive_texture.is_none() {
            m.emissive_factor
        } else {
            Vec3::ZERO
        },
    };
    let maps = MaterialMaps {
        base_color: texture_image(model, m.base_color_texture),
        normal: texture_image(model, m.normal_texture),
        specular: texture_image(model, m.metallic_roughness_texture),
    };
    (desc, maps)
}

fn base_color_factor(model: &Model, material: Option<usize>) -> Vec4 {
    material
        .and_then(|m| model.materials.get(m))
        .map_or(Vec4::ONE, |m| m.base_color_factor)
}

impl GpuModel {
    /// Uploads every drawn primitive. With `smooth_normals` the normals are replaced by
    /// [`welded_normals`] (what fur shells need on flat-shaded or seamed meshes).
    pub fn new(
        ctx: &GpuContext,
        renderer: &Renderer,
        model: &Model,
        smooth_normals: bool,
    ) -> GpuModel {
        let mut parts = Vec::new();
        for node in model.drawn_nodes() {
            let n = &model.hierarchy.nodes()[node];
            let Some(mesh_index) = n.mesh else { continue };
            for (pi, p) in model.meshes[mesh_index].primitives.iter().enumerate() {
                if p.mesh.triangle_count() == 0 {
                    continue;
                }
                let smoothed;
                let cpu_mesh = if smooth_normals {
                    smoothed = Mesh {
                        normals: welded_normals(&p.mesh),
                        ..p.mesh.clone()
                    };
                    &smoothed
                } else {
                    &p.mesh
                };
                let mesh = GpuMesh::new(&ctx.device, cpu_mesh);
                let skin = match n.skin {
                    Some(s) if model.is_skinned(node, p) => {
                        let joints = model.skins[s].joint_count() as u32;
                        Some((
                            s,
                            GpuSkin::new(
                                &ctx.device,
                                &renderer.skin_pass().layout,
                                cpu_mesh,
                                &mesh.vertices,
                                joints,
                            ),
                        ))
                    }
                    _ => None,
                };
                let (desc, maps) = material_of(model, p.material);
                let material = renderer.material_with_maps(ctx, &desc, &maps);
                parts.push(GpuModelPart {
                    node,
                    mesh_index,
                    primitive: pi,
                    mesh,
                    skin,
                    material,
                    fur: None,
                    sim: None,
                    transform: Mat4::IDENTITY,
                });
            }
        }
        GpuModel {
            parts,
            matrices: PoseMatrices::default(),
            groom: None,
        }
    }

    /// Grows fur on every part but the bare ones ([`bare`]): `length` world units at full
    /// length.
    pub fn add_fur(
        &mut self,
        ctx: &GpuContext,
        renderer: &Renderer,
        model: &Model,
        textures: &GpuFurTextures,
        look: &FurLook,
        length: f32,
    ) {
        for part in &mut self.parts {
            let p = &model.meshes[part.mesh_index].primitives[part.primitive];
            if bare(&p.mesh) {
                continue;
            }
            part.fur = Some(GpuFur::new(
                &ctx.device,
                &ctx.queue,
                &renderer.layouts,
                textures,
                look,
                length,
                &p.mesh,
                &part.mesh,
                base_color_image(model, p.material),
                base_color_factor(model, p.material),
            ));
        }
    }

    /// Grows `count` strands of `segments` segments over the furry parts (shared among them by
    /// area) with the hair shapes of `params` (the bake's), roots from `params.seed`; 0 removes
    /// them. Refuses a count or segment count out of range, or parts with no fur to grow on.
    pub fn grow_strands(
        &mut self,
        ctx: &GpuContext,
        renderer: &Renderer,
        model: &Model,
        params: &pelage_core::fur::FurParams,
        count: u32,
        segments: u32,
    ) -> Result<(), pelage_core::fur::strands::StrandError> {
        let meshes: Vec<&Mesh> = (self.parts.iter())
            .map(|p| &model.meshes[p.mesh_index].primitives[p.primitive].mesh)
            .collect();
        let total: f32 = meshes.iter().map(|m| m.area()).sum::<f32>().max(1e-12);
        for (part, mesh) in self.parts.iter_mut().zip(meshes) {
            let Some(fur) = part.fur.as_mut() else {
                continue;
            };
            let n = (count as f32 * mesh.area() / total).round() as u32;
            let strands = if n == 0 {
                None
            } else {
                let seed = params.seed ^ ((part.node as u64) << 32);
                let options = pelage_core::fur::strands::GrowOptions {
                    groom: self.groom.as_ref(),
                    clump_cell: pelage_core::fur::strands::clump_cell(params, fur.length),
                };
                Some(pelage_core::fur::strands::grow_groomed(
                    mesh, params, n, segments, seed, &options,
                )?)
            };
            fur.set_strands(&ctx.device, &renderer.layouts, mesh, strands.as_ref());
        }
        Ok(())
    }

    /// Makes every furry part's fur move with `params` (see [`GpuFurSim`]) in a world of
    /// `units_per_metre`; replaces earlier simulations. Refuses parameters out of range.
    pub fn enable_dynamics(
        &mut self,
        ctx: &GpuContext,
        renderer: &Renderer,
        params: &FurDynamics,
        units_per_metre: f32,
    ) -> Result<(), RenderError> {
        for part in &mut self.parts {
            part.sim = match &part.fur {
                Some(fur) => Some(GpuFurSim::new(
                    &ctx.device,
                    &renderer.dynamics_pass().layout,
                    fur,
                    params,
                    units_per_metre,
                )?),
                None => None,
            };
        }
        Ok(())
    }

    /// New dynamics parameters (and world scale) for every simulation, from the next frame on.
    pub fn set_dynamics(
        &mut self,
        ctx: &GpuContext,
        params: &FurDynamics,
        units_per_metre: f32,
    ) -> Result<(), RenderError> {
        for sim in self.parts.iter_mut().filter_map(|p| p.sim.as_mut()) {
            sim.set_params(&ctx.queue, params, units_per_metre)?;
        }
        Ok(())
    }

    /// Makes every simulation start from rest at its next frame (a cut, a clip change).
    pub fn reset_dynamics(&mut self) {
        for sim in self.parts.iter_mut().filter_map(|p| p.sim.as_mut()) {
            sim.reset();
        }
    }

    /// Advances every simulation to scene time `time`, after [`GpuModel::update`] placed the
    /// parts for it; the frame drawn (or [`GpuModel::simulate`]) next runs the step.
    pub fn advance_dynamics(&mut self, ctx: &GpuContext, time: f64) {
        for part in &mut self.parts {
            if let (Some(fur), Some(sim)) = (&part.fur, &mut part.sim) {
                sim.advance(&ctx.queue, fur, time, part.transform);
            }
        }
    }

    /// Skins and simulates without drawing (a pre-roll frame; see [`Renderer::simulate`]).
    pub fn simulate(&self, ctx: &GpuContext, renderer: &mut Renderer) -> Result<(), RenderError> {
        let skins: Vec<&GpuSkin> = self
            .parts
            .iter()
            .filter_map(|p| Some(&p.skin.as_ref()?.1))
            .collect();
        let sims: Vec<&GpuFurSim> = self.parts.iter().filter_map(|p| p.sim.as_ref()).collect();
        renderer.simulate(ctx, &skins, &sims)
    }

    /// Another copy of this model to pose and place apart (one of a herd): each part's vertex
    /// buffer, joint matrices, fur uniforms and simulated tips are its own; the attributes,
    /// indices, rest pose, skin weights, materials, fin edges and fur maps (`textures`, the
    /// ones its fur was grown with) are shared. No strands, no dynamics (enable them on the
    /// copy). Pose it with [`GpuModel::update_placed`].
    pub fn instance(
        &self,
        ctx: &GpuContext,
        renderer: &Renderer,
        textures: &GpuFurTextures,
    ) -> GpuModel {
        let mut encoder = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("GpuModel::instance"),
            });
        let parts = (self.parts.iter())
            .map(|p| {
                let mesh = p.mesh.instance(&ctx.device, &mut encoder);
                let skin = (p.skin.as_ref()).map(|(s, skin)| {
                    let copy =
                        skin.instance(&ctx.device, &renderer.skin_pass().layout, &mesh.vertices);
                    (*s, copy)
                });
                let fur = (p.fur.as_ref()).map(|f| {
                    f.instance(
                        &ctx.device,
                        &renderer.layouts,
                        textures,
                        crate::resources::fur::FurGeometry::of(&mesh),
                    )
                });
                GpuModelPart {
                    node: p.node,
                    mesh_index: p.mesh_index,
                    primitive: p.primitive,
                    mesh,
                    skin,
                    material: p.material.clone(),
                    fur,
                    sim: None,
                    transform: p.transform,
                }
            })
            .collect();
        ctx.queue.submit([encoder.finish()]);
        GpuModel {
            parts,
            matrices: PoseMatrices::default(),
            groom: self.groom.clone(),
        }
    }

    /// Uploads `pose`: joint matrices of every skin and placements of rigid parts.
    pub fn update(&mut self, ctx: &GpuContext, model: &Model, pose: &Pose) {
        self.update_placed(ctx, model, pose, Mat4::IDENTITY);
    }

    /// [`GpuModel::update`] with the whole model moved by `placement` (a rigid motion, or one
    /// with a uniform scale): skinned vertices come out in world space already placed, so the
    /// fur's simulation, bounds and shadows need nothing else.
    pub fn update_placed(&mut self, ctx: &GpuContext, model: &Model, pose: &Pose, placement: Mat4) {
        model.evaluate_into(pose, &mut self.matrices);
        if placement != Mat4::IDENTITY {
            for m in
                (self.matrices.world.iter_mut()).chain(self.matrices.joints.iter_mut().flatten())
            {
                *m = placement * *m;
            }
        }
        for part in &mut self.parts {
            match &part.skin {
                Some((s, skin)) => {
                    skin.update_joints(&ctx.queue, &self.matrices.joints[*s]);
                    part.transform = Mat4::IDENTITY;
                }
                None => part.transform = self.matrices.world[part.node],
            }
        }
    }

    /// Adds this model's objects and skinning work to `scene`. `bounds`: the posed model's
    /// world bounds (see [`posed_bounds`]) for culling its skinned parts; None = never culled.
    pub fn add_to<'a>(&'a self, scene: &mut FrameScene<'a>, with_fur: bool) {
        self.add_to_with_bounds(scene, with_fur, None);
    }

    /// [`GpuModel::add_to`] with the posed world bounds for culling and sorting.
    pub fn add_to_with_bounds<'a>(
        &'a self,
        scene: &mut FrameScene<'a>,
        with_fur: bool,
        bounds: Option<Aabb>,
    ) {
        for part in &self.parts {
            if let Some((_, skin)) = &part.skin {
                scene.skins.push(skin);
            }
            if let Some(sim) = part.sim.as_ref().filter(|_| with_fur) {
                scene.fur_sims.push(sim);
            }
            scene.objects.push(SceneObject {
                mesh: &part.mesh,
                material: Some(&part.material),
                transform: part.transform,
                fur: if with_fur { part.fur.as_ref() } else { None },
                // Skinned vertices are in world space: their rest bounds say nothing about where
                // they are, so without posed bounds the part is drawn unculled.
                bounds: if part.skin.is_some() {
                    Some(bounds.unwrap_or(UNBOUNDED))
                } else {
                    bounds
                },
            });
        }
    }

    /// Bounds of the last update's joints (of every skin; of every node when the model has no
    /// skin), in world space, grown by `margin` on every side: with a margin as deep as the
    /// body and its fur, cheap culling bounds for a posed creature (no CPU skinning).
    pub fn skeleton_bounds(&self, model: &Model, margin: f32) -> Aabb {
        let world = &self.matrices.world;
        let mut b = Aabb::EMPTY;
        for skin in &model.skins {
            for &j in &skin.joints {
                if let Some(m) = world.get(j) {
                    b = b.including(m.w_axis.truncate());
                }
            }
        }
        if b.is_empty() {
            for m in world {
                b = b.including(m.w_axis.truncate());
            }
        }
        if b.is_empty() {
            return b;
        }
        Aabb {
            min: b.min - Vec3::splat(margin),
            max: b.max + Vec3::splat(margin),
        }
    }

    /// Number of triangles of all parts (surfaces only, not fur).
    pub fn triangle_count(&self) -> u64 {
        self.parts
            .iter()
            .map(|p| p.mesh.triangle_count() as u64)
            .sum()
    }
}

/// Bounds that every frustum intersects (never culled).
const UNBOUNDED: Aabb = Aabb {
    min: Vec3::splat(-f32::MAX),
    max: Vec3::splat(f32::MAX),
};

// Moved to pelage-core (the groom picking there needs them without a GPU); kept here under
// their old names.
pub use pelage_core::model::{bare, posed_bounds};
