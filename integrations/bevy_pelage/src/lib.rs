//! pelage fur in Bevy 0.20: [`FurPlugin`] and the [`Fur`] component.
//!
//! Put `Fur::preset("fox")` (any spec `pelage render --fur` takes: a built-in preset or a TOML
//! file) on an entity, typically the `WorldAssetRoot` of a glTF character loaded by Bevy's own
//! loader; every mesh under it grows that fur. `Fur::carried_by("fox-groomed.glb")` grows the
//! fur a file carries instead (`pelage groom`'s PELAGE_fur: its painted maps and preset). Each
//! frame the plugin rebuilds the skin's joint matrices from the mesh's `SkinnedMesh` and its
//! joints' global transforms (Bevy skins in its vertex shader and keeps no skinned positions),
//! runs pelage's compute skinning into the fur's vertex buffer, and draws the fur (shells, fins,
//! strands where the preset grows them) in Bevy's 3D frame between the opaque and the
//! transparent pass, with Bevy's camera, its reversed depth, MSAA and view target format, and
//! the first `DirectionalLight` as the key.
//!
//! The mesh is prepared for fur as pelage prepares its own models (normals welded for the
//! shells, tangents only under a normal-mapped material), and the fur's length is the preset's
//! look length times the mesh's rest diagonal, so the fur is the fur `pelage render` draws (the
//! `fidelity` test compares the two frames). What is not yet carried over from pelage's own
//! frame: the fur dynamics, the ray march, the deep opacity map and shadows (the fur is lit, not
//! shadowed), an ambient light per camera (Bevy's `GlobalAmbientLight` is the fur's sky and
//! ground alike), and more than one camera (the fur's uniforms are written once a view, before
//! any is drawn: the last view's win).
//!
//! Bad input never panics the render world: a preset that does not parse, a file that carries
//! no fur, a mesh without normals or of another topology, joints past the skin, is logged once
//! through Bevy's log (naming the entity and the problem), kept in [`FurPrepared`], and that
//! mesh is drawn without fur; a mesh that is swapped or edited is prepared again.

pub mod skinning;

use std::collections::{HashMap, HashSet};
use std::sync::Arc;

use bevy::core_pipeline::core_3d::{
    CORE_3D_DEPTH_FORMAT, main_opaque_pass_3d, main_transparent_pass_3d,
};
use bevy::core_pipeline::schedule::Core3d;
use bevy::mesh::skinning::{SkinnedMesh, SkinnedMeshInverseBindposes};
use bevy::prelude::*;
use bevy::render::renderer::{RenderContext, RenderDevice, RenderQueue, ViewQuery};
use bevy::render::view::{ExtractedView, Msaa, ViewDepthStencilTexture, ViewTarget};
use bevy::render::{Extract, ExtractSchedule, RenderApp};
use glam::{Mat4 as PMat4, Vec3 as PVec3, Vec4 as PVec4};
use pelage_asset::fur_extension;
use pelage_asset::fur_preset::{self, FurPreset};
use pelage_core::fur::FurBake;
use pelage_core::groom::Groom;
use pelage_core::mesh::{Aabb, Mesh as PMesh};
use pelage_render::{
    FrameStats, FurDesc, FurDraws, FurInstance, FurRenderer, FurView, GpuFur, GpuFurTextures,
    GpuSkin, GpuVertex, NoHooks, SkinPass, TargetFormat,
};

/// How Bevy's light reaches pelage's: pelage's key light colour is the radiance a white
/// Lambertian surface facing it reflects, so a directional light of `illuminance` lux seen
/// through a camera of exposure `exposure` (Bevy's `Exposure::exposure()`) becomes
/// `colour * illuminance * exposure * LIGHT_SCALE`, with `LIGHT_SCALE` = 1 / pi, Bevy's
/// diffuse BRDF's own factor.
pub const LIGHT_SCALE: f32 = std::f32::consts::FRAC_1_PI;

/// Why a bare primitive (fur length zero everywhere) has no fur: not an error, said nowhere.
const BARE: &str = "bare: its vertex alpha (the fur's length) is zero everywhere";

/// Fur on this entity's meshes and every mesh below it: a pelage fur preset, or the fur a
/// glTF file carries (its `PELAGE_fur` extension, written by `pelage groom`: the groom's
/// painted maps and, usually, a preset).
#[derive(Component, Debug, Clone, PartialEq, Default)]
pub struct Fur {
    /// A built-in preset (`fox`, `wolf`, `sphere`, a bake preset) or a fur preset TOML file;
    /// `None`: the preset [`Fur::carried`] carries.
    pub preset: Option<String>,
    /// A .glb or .gltf file (a path as the program sees it, not an asset path) whose groom, and
    /// preset unless [`Fur::preset`] is given, the fur takes: the file Bevy's loader loads the
    /// character from, typically.
    pub carried: Option<std::path::PathBuf>,
}

impl Fur {
    /// Fur from the preset `spec` (as `pelage render --fur` takes it).
    pub fn preset(spec: impl Into<String>) -> Fur {
        Fur {
            preset: Some(spec.into()),
            carried: None,
        }
    }

    /// The fur `file` carries (its groom and preset), as `pelage render FILE` grows it.
    pub fn carried_by(file: impl Into<std::path::PathBuf>) -> Fur {
        Fur {
            preset: None,
            carried: Some(file.into()),
        }
    }

    /// This fur with the preset `spec` in place of the one the file carries (its groom stays).
    pub fn with_preset(self, spec: impl Into<String>) -> Fur {
        Fur {
            preset: Some(spec.into()),
            ..self
        }
    }

    /// The preset and the groom this fur grows, read from its files.
    pub fn resolve(&self) -> Result<(FurPreset, Option<Groom>), String> {
        let carried = match &self.carried {
            Some(path) => Some(
                fur_extension::read_carried(path)
                    .map_err(|e| e.to_string())?
                    .ok_or_else(|| format!("{}: carries no fur (no PELAGE_fur)", path.display()))?,
            ),
            None => None,
        };
        let preset = match (&self.preset, &carried) {
            (Some(spec), _) => fur_preset::load(spec).map_err(|e| format!("fur preset: {e}"))?,
            (None, Some(c)) => c.preset.clone().ok_or_else(|| {
                format!(
                    "{}: carries a groom but no fur preset (give one: Fur::with_preset)",
                    self.carried.as_ref().expect("carried").display()
                )
            })?,
            (None, None) => return Err("no fur preset and no file carrying fur".into()),
        };
        Ok((preset, carried.map(|c| c.groom)))
    }
}

/// Draws pelage fur on entities with [`Fur`]. Needs Bevy's render, core pipeline and PBR
/// plugins (`DefaultPlugins`).
pub struct FurPlugin;

impl Plugin for FurPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<FurPrepared>()
            .init_resource::<FurFrame>()
            .add_systems(
                PostUpdate,
                (prepare_fur, pose_fur)
                    .chain()
                    .after(TransformSystems::Propagate),
            );
        let Some(render_app) = app.get_sub_app_mut(RenderApp) else {
            warn!("FurPlugin: no render app (a headless app without rendering): no fur drawn");
            return;
        };
        render_app
            .init_resource::<FurFrame>()
            .init_resource::<FurGpu>()
            .add_systems(ExtractSchedule, extract_fur)
            .add_systems(
                Core3d,
                draw_fur
                    .after(main_opaque_pass_3d)
                    .before(main_transparent_pass_3d),
            );
    }
}

/// A mesh's fur, ready to draw: pelage's copy of the mesh, the preset, its bake, the colour map.
pub struct PreparedFur {
    /// The mesh as pelage reads it (rest pose).
    pub mesh: PMesh,
    /// The preset.
    pub preset: FurPreset,
    /// The groom (painted maps in its UV set), when the fur is a file's.
    pub groom: Option<Groom>,
    /// The preset's bake (volume and fin textures).
    pub bake: FurBake,
    /// Fur length in world units (look length times the rest diagonal).
    pub length: f32,
    /// The material's base colour texture, RGBA8 sRGB, when Bevy kept its pixels.
    pub color_map: Option<(u32, u32, Vec<u8>)>,
    /// The material's base colour factor (linear RGBA).
    pub base_color: PVec4,
}

/// Every mesh entity under a [`Fur`] whose assets have loaded: its prepared fur, or why it is
/// drawn without (also said once through Bevy's log). What an app's UI or a test reads to know
/// why a mesh has no fur.
#[derive(Resource, Default)]
pub struct FurPrepared(HashMap<Entity, Prepared>);

/// The mesh asset a fur was prepared from, and the fur or why there is none.
type Prepared = (AssetId<Mesh>, Result<Arc<PreparedFur>, String>);

impl FurPrepared {
    /// The fur of mesh entity `e`: `Some(Ok(_))` ready, `Some(Err(why))` drawn bare and why,
    /// `None` not (yet) prepared: its assets are loading, or it is under no [`Fur`].
    pub fn get(&self, e: Entity) -> Option<Result<&PreparedFur, &str>> {
        self.0.get(&e).map(|(_, r)| match r {
            Ok(f) => Ok(f.as_ref()),
            Err(why) => Err(why.as_str()),
        })
    }

    /// Every prepared mesh entity and its fur or problem, in no particular order.
    pub fn iter(&self) -> impl Iterator<Item = (Entity, Result<&PreparedFur, &str>)> {
        (self.0.keys()).map(|&e| (e, self.get(e).expect("a key of the map")))
    }
}

/// What the render world draws this frame (a main-world resource, extracted each frame): each
/// furry mesh with this frame's joint matrices, and the key light.
#[derive(Resource, Default, Clone)]
pub struct FurFrame {
    /// The furry meshes, by entity.
    pub items: Vec<FurItem>,
    /// Toward the light (world) and its colour, from the first directional light.
    pub light: Option<(PVec3, PVec3)>,
    /// Bevy's global ambient light as pelage's (colour x brightness x exposure), from above and
    /// below alike.
    pub ambient: Option<PVec3>,
    /// Frames in a row that posed at least one fur (0 while none is ready).
    pub ticks_posed: u32,
}

/// One furry mesh in a frame.
#[derive(Clone)]
pub struct FurItem {
    /// The mesh entity.
    pub entity: Entity,
    /// Its fur.
    pub fur: Arc<PreparedFur>,
    /// World-space joint matrices (`jointWorld * inverseBind`), or the model matrix of a mesh
    /// without a skin as its one joint.
    pub joints: Vec<PMat4>,
}

type MeshEntity<'a> = (
    Entity,
    &'a Mesh3d,
    Option<&'a SkinnedMesh>,
    Option<&'a MeshMaterial3d<StandardMaterial>>,
    &'a GlobalTransform,
);

/// Finds the meshes under each [`Fur`] and prepares their fur once their assets are loaded.
#[allow(clippy::too_many_arguments)]
fn prepare_fur(
    furs: Query<(Entity, &Fur)>,
    children: Query<&Children>,
    meshes: Query<MeshEntity<'_>>,
    mesh_assets: Res<Assets<Mesh>>,
    materials: Res<Assets<StandardMaterial>>,
    images: Res<Assets<Image>>,
    bindposes: Res<Assets<SkinnedMeshInverseBindposes>>,
    globals: Query<&GlobalTransform>,
    mut mesh_events: MessageReader<AssetEvent<Mesh>>,
    mut prepared: ResMut<FurPrepared>,
) {
    // A mesh asset changed in place: the fur of every entity drawing it is prepared again.
    let modified: HashSet<AssetId<Mesh>> = (mesh_events.read())
        .filter_map(|e| match e {
            AssetEvent::Modified { id } => Some(*id),
            _ => None,
        })
        .collect();
    // Fur whose entity left is dropped.
    prepared.0.retain(|e, _| meshes.contains(*e));
    for (root, fur) in &furs {
        for e in std::iter::once(root).chain(children.iter_descendants(root)) {
            let Ok((_, mesh3d, skin, material, global)) = meshes.get(e) else {
                continue;
            };
            if let Some((id, _)) = prepared.0.get(&e) {
                let (changed, edited) = (*id != mesh3d.0.id(), modified.contains(id));
                if !changed && !edited {
                    continue;
                }
                info!(
                    "pelage fur on entity {e}: its mesh {}; the fur is prepared again",
                    if changed { "changed" } else { "was edited" }
                );
                prepared.0.remove(&e);
            }
            let Some(mesh) = mesh_assets.get(&mesh3d.0) else {
                continue;
            };
            let Some(joints) = joints_of(skin, global, &bindposes, &globals) else {
                continue;
            };
            let result = prepare_one(
                mesh,
                skin.is_some(),
                &joints,
                fur,
                material,
                &materials,
                &images,
            );
            match &result {
                Err(problem) if problem == BARE => {}
                Err(problem) => {
                    error!("pelage fur on entity {e}: {problem}; it is drawn without fur")
                }
                Ok(_) => {}
            }
            prepared.0.insert(e, (mesh3d.0.id(), result.map(Arc::new)));
        }
    }
}

fn prepare_one(
    mesh: &Mesh,
    skinned: bool,
    joints: &[PMat4],
    fur: &Fur,
    material: Option<&MeshMaterial3d<StandardMaterial>>,
    materials: &Assets<StandardMaterial>,
    images: &Assets<Image>,
) -> Result<PreparedFur, String> {
    let mut mesh = skinning::pelage_mesh(mesh).map_err(|e| e.to_string())?;
    // Shells are pushed out along normals smoothed across welded vertices, as pelage's own
    // models are: along a flat-shaded mesh's face normals (the Fox's) the coat would crack open
    // at every edge and show the skin in streaks.
    mesh.normals = pelage_core::edges::welded_normals(&mesh);
    if !mesh.colors.is_empty() && mesh.colors.iter().all(|c| c.w <= 0.0) {
        // Vertex alpha is the fur's length: zero everywhere (the creature's eyes and nose) is a
        // bare primitive, as pelage render draws it.
        return Err(BARE.into());
    }
    if !skinned {
        // One joint: the entity's transform, every vertex bound to it.
        mesh.joints = vec![[0; 4]; mesh.vertex_count()];
        mesh.weights = vec![[1.0, 0.0, 0.0, 0.0]; mesh.vertex_count()];
    } else if mesh.joints.is_empty() {
        return Err("it has a skin but no joint indices and weights (JOINTS_0, WEIGHTS_0)".into());
    } else if let Some(j) = (mesh.joints.iter().zip(&mesh.weights))
        .flat_map(|(j, w)| j.iter().zip(w))
        .find(|&(&j, &w)| w > 0.0 && usize::from(j) >= joints.len())
        .map(|(j, _)| *j)
    {
        return Err(format!(
            "a vertex is bound to joint {j} but the skin has {} joints",
            joints.len()
        ));
    }
    let (preset, groom) = fur.resolve()?;
    if let Some(g) = &groom
        && g.tex_coord == 1
        && mesh.uvs1.is_empty()
    {
        return Err("its groom is in UV set 1 (TEXCOORD_1), which the mesh lacks".into());
    }
    let bake = pelage_core::fur::bake(&preset.params).map_err(|e| format!("fur bake: {e}"))?;
    let rest = Aabb::from_points(&skinning::skin_positions(&mesh, joints));
    let length = preset.look.length * rest.diagonal();
    let material = material.and_then(|m| materials.get(&m.0));
    // Tangents as pelage's importer makes them (glTF 2.0 section 3.7.2.1): for a normal-mapped
    // material only. Made for every mesh, they would turn the coat's hair direction face by
    // face on a flat-shaded mesh such as the Fox (seen as streaks across the coat).
    if mesh.tangents.is_empty()
        && !mesh.uvs.is_empty()
        && material.is_some_and(|m| m.normal_map_texture.is_some())
    {
        pelage_core::tangents::generate_tangents(&mut mesh)
            .map_err(|e| format!("tangents: {e}"))?;
    }
    let base_color = material.map_or(PVec4::ONE, |m| {
        let c = m.base_color.to_linear();
        PVec4::new(c.red, c.green, c.blue, c.alpha)
    });
    let color_map = material
        .and_then(|m| m.base_color_texture.as_ref())
        .and_then(|h| images.get(h))
        .and_then(|img| {
            let (w, h) = (img.width(), img.height());
            let data = img.data.as_ref()?;
            (data.len() == (w * h * 4) as usize).then(|| (w, h, data.clone()))
        });
    Ok(PreparedFur {
        mesh,
        preset,
        groom,
        bake,
        length,
        color_map,
        base_color,
    })
}

/// The joint matrices of a mesh entity: its skin's, or its own transform as the one joint of a
/// mesh without a skin; `None` while the skin's bind poses are not loaded.
fn joints_of(
    skin: Option<&SkinnedMesh>,
    global: &GlobalTransform,
    bindposes: &Assets<SkinnedMeshInverseBindposes>,
    globals: &Query<&GlobalTransform>,
) -> Option<Vec<PMat4>> {
    match skin {
        Some(s) => joint_matrices(s, bindposes, globals),
        None => Some(vec![skinning::mat4(&global.to_matrix())]),
    }
}

/// World-space joint matrices of `skin`; `None` while its bind poses are not loaded.
fn joint_matrices(
    skin: &SkinnedMesh,
    bindposes: &Assets<SkinnedMeshInverseBindposes>,
    globals: &Query<&GlobalTransform>,
) -> Option<Vec<PMat4>> {
    let ibm = bindposes.get(&skin.inverse_bindposes)?;
    let joints: Option<Vec<PMat4>> = (skin.joints.iter())
        .map(|&j| globals.get(j).ok().map(|g| skinning::mat4(&g.to_matrix())))
        .collect();
    let ibm: Vec<PMat4> = ibm.iter().map(skinning::mat4).collect();
    Some(skinning::joint_matrices(&joints?, &ibm))
}

/// This frame's joint matrices of every prepared fur, and the key light.
#[allow(clippy::too_many_arguments)] // a Bevy system: one parameter per query and resource
fn pose_fur(
    prepared: Res<FurPrepared>,
    meshes: Query<MeshEntity<'_>>,
    bindposes: Res<Assets<SkinnedMeshInverseBindposes>>,
    globals: Query<&GlobalTransform>,
    lights: Query<(&DirectionalLight, &GlobalTransform)>,
    cameras: Query<Option<&bevy::camera::Exposure>, With<Camera3d>>,
    ambient: Option<Res<GlobalAmbientLight>>,
    mut frame: ResMut<FurFrame>,
) {
    let exposure = (cameras.iter().next().flatten())
        .copied()
        .unwrap_or_default()
        .exposure();
    frame.items.clear();
    for (&e, (_, fur)) in &prepared.0 {
        let Ok(fur) = fur else { continue };
        let Ok((_, _, skin, _, global)) = meshes.get(e) else {
            continue;
        };
        let Some(joints) = joints_of(skin, global, &bindposes, &globals) else {
            continue;
        };
        frame.items.push(FurItem {
            entity: e,
            fur: fur.clone(),
            joints,
        });
    }
    frame.items.sort_by_key(|i| i.entity);
    frame.ticks_posed = if frame.items.is_empty() {
        0
    } else {
        frame.ticks_posed + 1
    };
    frame.ambient = ambient.map(|a| {
        let c = a.color.to_linear();
        PVec3::new(c.red, c.green, c.blue) * (a.brightness * exposure)
    });
    frame.light = lights.iter().next().map(|(l, g)| {
        let toward = -g.forward().as_vec3();
        let c = l.color.to_linear();
        let s = l.illuminance * exposure * LIGHT_SCALE;
        (
            PVec3::new(toward.x, toward.y, toward.z),
            PVec3::new(c.red, c.green, c.blue) * s,
        )
    });
}

fn extract_fur(mut commands: Commands, frame: Extract<Res<FurFrame>>) {
    commands.insert_resource(frame.clone());
}

/// One fur on the GPU: its skinned vertex buffer, skin, textures and fur.
struct GpuItem {
    fur: Arc<PreparedFur>,
    /// The joints its skin was made for.
    joints: usize,
    skin: GpuSkin,
    _vertices: wgpu::Buffer,
    _textures: GpuFurTextures,
    gpu: GpuFur,
}

/// The render world's fur: a renderer for the view's formats and each mesh's GPU fur.
#[derive(Resource, Default)]
struct FurGpu {
    renderer: Option<(TargetFormat, FurRenderer, SkinPass)>,
    items: HashMap<Entity, GpuItem>,
    /// Meshes whose GPU fur failed (said once), with the fur that failed: fur prepared anew
    /// is tried again.
    failed: HashMap<Entity, Arc<PreparedFur>>,
}

fn gpu_item(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    renderer: &FurRenderer,
    skin_pass: &SkinPass,
    fur: &Arc<PreparedFur>,
    joint_count: u32,
) -> Result<GpuItem, String> {
    let mesh = &fur.mesh;
    let vertices = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("bevy_pelage::vertices"),
        size: (mesh.vertex_count().max(1) * size_of::<GpuVertex>()) as u64,
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::STORAGE,
        mapped_at_creation: false,
    });
    let skin = GpuSkin::new(device, &skin_pass.layout, mesh, &vertices, joint_count);
    let textures = GpuFurTextures::new(device, queue, &fur.bake);
    let color_map = fur
        .color_map
        .as_ref()
        .map(|(w, h, rgba)| pelage_render::ImageRef {
            width: *w,
            height: *h,
            rgba,
        });
    let desc = FurDesc {
        textures: &textures,
        look: &fur.preset.look,
        length: fur.length,
        mesh,
        color_map,
        base_color: fur.base_color,
    };
    let mut gpu = renderer
        .create_fur(device, queue, &desc, &vertices)
        .map_err(|e| e.to_string())?;
    if fur.groom.is_some() {
        gpu.set_groom(
            device,
            queue,
            renderer.layouts(),
            &textures,
            fur.groom.as_ref(),
            mesh,
        );
    }
    let look = &fur.preset.look;
    if look.strands > 0 {
        let params = &fur.bake.params;
        let options = pelage_core::fur::strands::GrowOptions {
            groom: fur.groom.as_ref(),
            clump_cell: pelage_core::fur::strands::clump_cell(params, fur.length),
        };
        let strands = pelage_core::fur::strands::grow_groomed(
            mesh,
            params,
            look.strands,
            look.strand_segments,
            params.seed,
            &options,
        )
        .map_err(|e| format!("strands: {e}"))?;
        gpu.set_strands(device, renderer.layouts(), mesh, Some(&strands));
    }
    Ok(GpuItem {
        fur: fur.clone(),
        joints: joint_count as usize,
        skin,
        _vertices: vertices,
        _textures: textures,
        gpu,
    })
}

/// Draws the fur into the view, after Bevy's opaque pass: skinning, the fur's pre-passes, then
/// a render pass over the view's colour and depth.
#[allow(clippy::too_many_arguments)]
fn draw_fur(
    view: ViewQuery<(
        &ExtractedView,
        &ViewTarget,
        &ViewDepthStencilTexture,
        Option<&Msaa>,
    )>,
    frame: Res<FurFrame>,
    mut gpu: ResMut<FurGpu>,
    device: Res<RenderDevice>,
    queue: Res<RenderQueue>,
    mut ctx: RenderContext,
) {
    if frame.items.is_empty() {
        return;
    }
    let (extracted, target, depth, msaa) = view.into_inner();
    let device = device.wgpu_device();
    let queue: &wgpu::Queue = &queue;
    let format = TargetFormat {
        color: target.main_texture_format(),
        depth: CORE_3D_DEPTH_FORMAT,
        samples: msaa.map_or(1, Msaa::samples),
        reversed_depth: true,
    };
    let FurGpu {
        renderer,
        items,
        failed,
    } = &mut *gpu;
    if renderer.as_ref().is_none_or(|(f, _, _)| *f != format) {
        *renderer = Some((
            format,
            FurRenderer::new(device, format),
            SkinPass::new(device),
        ));
        items.clear();
    }
    let (_, renderer, skin_pass) = renderer.as_mut().expect("made above");
    // Fur whose mesh entity left, or whose fur was prepared anew, is dropped.
    items.retain(|e, item| {
        (frame.items.iter()).any(|i| i.entity == *e && Arc::ptr_eq(&i.fur, &item.fur))
    });
    failed
        .retain(|e, fur| (frame.items.iter()).any(|i| i.entity == *e && Arc::ptr_eq(&i.fur, fur)));
    for item in &frame.items {
        if items.contains_key(&item.entity) || failed.contains_key(&item.entity) {
            continue;
        }
        let joints = item.joints.len() as u32;
        match gpu_item(device, queue, renderer, skin_pass, &item.fur, joints) {
            Ok(g) => {
                items.insert(item.entity, g);
            }
            Err(problem) => {
                error!(
                    "pelage fur on entity {}: {problem}; it is drawn without fur",
                    item.entity
                );
                failed.insert(item.entity, item.fur.clone());
            }
        }
    }
    // The view, as pelage's shaders read it.
    let world_from_view = skinning::mat4(&extracted.world_from_view.to_matrix());
    let view_m = world_from_view.inverse();
    let view_proj = match extracted.clip_from_world {
        Some(m) => skinning::mat4(&m),
        None => skinning::mat4(&extracted.clip_from_view) * view_m,
    };
    let (w, h) = (extracted.viewport.z.max(1), extracted.viewport.w.max(1));
    let eye = world_from_view.w_axis.truncate();
    let mut fur_view = FurView {
        view_proj,
        view: view_m,
        eye,
        viewport: (w, h),
        time: 0.0,
        light: Default::default(),
        sky: pelage_render::DEFAULT_SKY,
        ground: pelage_render::DEFAULT_GROUND,
        fog: PVec4::ZERO,
        shadow: None,
    };
    if let Some(a) = frame.ambient {
        (fur_view.sky, fur_view.ground) = (a, a);
    }
    if let Some((toward, color)) = frame.light {
        fur_view.light.direction = toward.normalize_or(PVec3::Y);
        fur_view.light.color = color;
    }
    let mut instances = Vec::new();
    let mut skins = Vec::new();
    for item in &frame.items {
        let Some(g) = items.get(&item.entity) else {
            continue;
        };
        if item.joints.len() != g.joints {
            // The skin's joints changed under the same mesh: drawn bare until it is prepared
            // again, never with joint matrices of another skin.
            if failed.insert(item.entity, item.fur.clone()).is_none() {
                error!(
                    "pelage fur on entity {}: its skin has {} joints, its fur was made for {}; \
                     it is drawn without fur",
                    item.entity,
                    item.joints.len(),
                    g.joints
                );
            }
            continue;
        }
        g.skin.update_joints(queue, &item.joints);
        skins.push(&g.skin);
        let centre =
            PVec3::from(skinning::skin_positions_centre(&g.fur.mesh, &item.joints).to_array());
        let pixels =
            pelage_render::fur_pixels(&view_proj, &view_m, g.fur.length, centre.distance(eye), h);
        instances.push(FurInstance::new(&g.gpu, PMat4::IDENTITY, pixels));
    }
    if instances.is_empty() {
        return;
    }
    let draws = FurDraws::new(instances);
    renderer.prepare(device, queue, &fur_view, &draws);
    let encoder = ctx.command_encoder();
    skin_pass.record(encoder, &skins);
    let mut stats = FrameStats::default();
    renderer.record_pre_passes(encoder, &draws, &mut NoHooks, &mut stats);
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("bevy_pelage::fur"),
        color_attachments: &[Some(target.get_color_attachment())],
        depth_stencil_attachment: Some(depth.get_attachment(wgpu::StoreOp::Store)),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    renderer.record(&mut pass, &draws);
}
