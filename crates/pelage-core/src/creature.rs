//! The built-in procedural creature: a four-legged, wolf-like character made entirely in code,
//! pelage's stand-in for the Wolfman demo's key-framed character (about 20,000 polygons,
//! dozens of bones, looping clips). [`build`] turns [`CreatureParams`] into an ordinary
//! [`Model`] — nodes, one skinned mesh, a skin with inverse bind matrices, clips and a
//! material — so it is drawn, posed and exported exactly like an imported glTF character.
//!
//! Pipeline: `rig` places the skeleton (47 bones: spine, neck, head, snout, jaw, ears,
//! four legs down to the toes, tail) and tapered capsules along it; `field` blends them into
//! one implicit surface; `polygonize` extracts it with marching tetrahedra (closed and
//! manifold by construction) at a grid spacing calibrated to the triangle budget, then relaxes
//! the vertices back onto the surface; `surface` gives normals, skin weights and the fur maps
//! (vertex colour rgb = coat colour, alpha = local fur length); `uv` charts the surface for
//! tiling fur; `gait` makes the `walk`, `trot` and `idle` clips.
//!
//! Pure CPU and format-neutral: no wgpu, gltf, image or file access here (pelage-asset's GLB
//! writer turns the model into a file). Deterministic: single-threaded, fixed iteration
//! orders, the seed feeding only SplitMix64; the same parameters give the same model bit for
//! bit.

use glam::{Mat4, Vec4};

use crate::material::Material;
use crate::mesh::{Mesh, MeshError};
use crate::model::{Model, ModelError, ModelMesh, Primitive};
use crate::scene::{Hierarchy, HierarchyError, Node, Scene};
use crate::skeleton::Skin;
use crate::tangents::{TangentError, generate_tangents};
use crate::transform::{LocalTransform, Transform};

mod field;
mod gait;
pub mod params;
mod polygonize;
mod rig;
mod surface;
mod uv;

#[cfg(test)]
mod tests;

pub use params::{CreatureParams, ParamError};

/// Why no creature could be built.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CreatureError {
    /// A parameter is out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The generated mesh is invalid.
    #[error("creature mesh: {0}")]
    Mesh(#[from] MeshError),
    /// Tangents could not be generated.
    #[error("creature tangents: {0}")]
    Tangents(#[from] TangentError),
    /// The generated skeleton is not a valid hierarchy.
    #[error("creature skeleton: {0}")]
    Hierarchy(#[from] HierarchyError),
    /// The assembled model is invalid.
    #[error("creature model: {0}")]
    Model(#[from] ModelError),
    /// Polygonising the body gave no triangles.
    #[error("creature surface came out empty (grid spacing {step})")]
    Empty {
        /// The grid spacing used.
        step: f32,
    },
}

/// Name of the node that holds the skinned mesh (the last node).
pub const MESH_NODE_NAME: &str = "wolf";

/// The skin mesh alone, before it is put in a model, with the grid spacing it was made at.
struct Skinned {
    mesh: Mesh,
    step: f32,
}

fn skin_mesh(p: &CreatureParams, rig: &rig::Rig) -> Result<Skinned, CreatureError> {
    let size = rig.size;
    let margin = |step: f32| (3.0 * step).max(0.1 * size);
    // Calibrate the grid: marching tetrahedra give a triangle count close to proportional to
    // area / step^2, so one coarse pass predicts the step for the budget.
    let coarse = 0.05 * size / p.detail;
    let field = field::Field::new(rig.prims.clone(), margin(coarse));
    let trial = polygonize::marching_tetrahedra(&field.sample(coarse));
    let t0 = trial.indices.len() as f32 / 3.0;
    if t0 == 0.0 {
        return Err(CreatureError::Empty { step: coarse });
    }
    let step = coarse * (t0 / p.target_triangles()).sqrt();
    let field = field::Field::new(rig.prims.clone(), margin(step));
    let mut surface = polygonize::marching_tetrahedra(&field.sample(step));
    if surface.indices.is_empty() {
        return Err(CreatureError::Empty { step });
    }
    polygonize::relax(&mut surface, &field, 3, step);
    let info = surface::attributes(&surface.positions, &field, rig, p.seed, step);
    let parts: Vec<[f32; 10]> = info.iter().map(|v| v.parts).collect();
    let charted = uv::chart(&surface.positions, &surface.indices, &parts, rig);
    let src = |i: &u32| &info[*i as usize];
    let mut mesh = Mesh {
        positions: charted
            .source
            .iter()
            .map(|&i| surface.positions[i as usize])
            .collect(),
        normals: charted.source.iter().map(|i| src(i).normal).collect(),
        tangents: Vec::new(),
        uvs: charted.uvs,
        colors: charted.source.iter().map(|i| src(i).color).collect(),
        joints: charted.source.iter().map(|i| src(i).joints).collect(),
        weights: charted.source.iter().map(|i| src(i).weights).collect(),
        indices: charted.indices,
    };
    generate_tangents(&mut mesh)?;
    mesh.validate()?;
    Ok(Skinned { mesh, step })
}

/// Builds the creature for `params`.
pub fn build(params: &CreatureParams) -> Result<Model, CreatureError> {
    params.validate()?;
    let rig = rig::build(params);
    let skinned = skin_mesh(params, &rig)?;
    let n = rig.bones.len();
    let mut nodes: Vec<Node> = rig
        .bones
        .iter()
        .map(|b| Node {
            name: Some(b.name.clone()),
            transform: LocalTransform::Trs(Transform::from_translation(match b.parent {
                Some(p) => b.pos - rig.bones[p].pos,
                None => b.pos,
            })),
            ..Default::default()
        })
        .collect();
    for (i, b) in rig.bones.iter().enumerate() {
        if let Some(p) = b.parent {
            nodes[p].children.push(i);
        }
    }
    nodes.push(Node {
        name: Some(MESH_NODE_NAME.to_owned()),
        mesh: Some(0),
        skin: Some(0),
        ..Default::default()
    });
    let hierarchy = Hierarchy::new(nodes)?;
    let skin = Skin {
        name: Some("wolf_skeleton".to_owned()),
        joints: (0..n).collect(),
        inverse_bind: rig
            .bones
            .iter()
            .map(|b| Mat4::from_translation(-b.pos))
            .collect(),
        skeleton: Some(rig.root),
    };
    let clips = [gait::Gait::Walk, gait::Gait::Trot, gait::Gait::Idle]
        .into_iter()
        .map(|g| gait::clip(&rig, &hierarchy, g, params.fps, params.root_motion))
        .collect();
    let material = Material {
        name: Some("coat".to_owned()),
        // The coat colour is in the vertex colours; the factor is a neutral skin tone.
        base_color_factor: Vec4::new(0.55, 0.5, 0.45, 1.0),
        metallic_factor: 0.0,
        roughness_factor: 0.85,
        ..Default::default()
    };
    let model = Model {
        name: Some("creature".to_owned()),
        hierarchy,
        scenes: vec![Scene {
            name: Some("creature".to_owned()),
            roots: vec![rig.root, n],
        }],
        default_scene: Some(0),
        meshes: vec![ModelMesh {
            name: Some("wolf_skin".to_owned()),
            primitives: vec![Primitive {
                mesh: skinned.mesh,
                material: Some(0),
            }],
        }],
        skins: vec![skin],
        clips,
        materials: vec![material],
        warnings: Vec::new(),
        ..Default::default()
    };
    let _ = skinned.step;
    model.validate()?;
    Ok(model)
}

/// The node that draws the creature's mesh in a model made by [`build`].
pub fn mesh_node(model: &Model) -> Option<usize> {
    model
        .hierarchy
        .nodes()
        .iter()
        .position(|n| n.mesh.is_some() && n.name.as_deref() == Some(MESH_NODE_NAME))
}
