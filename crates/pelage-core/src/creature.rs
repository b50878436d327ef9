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

use glam::{Mat4, Vec3, Vec4};

use crate::material::Material;
use crate::mesh::{Mesh, MeshError};
use crate::model::{Model, ModelError, ModelMesh, Primitive};
use crate::scene::{Hierarchy, HierarchyError, Node, Scene};
use crate::skeleton::Skin;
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

pub use params::{Coat, CreatureParams, ParamError};

/// Why no creature could be built.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CreatureError {
    /// A parameter is out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The generated mesh is invalid.
    #[error("creature mesh: {0}")]
    Mesh(#[from] MeshError),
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
    // (Never coarser than at detail 1: thin parts such as the ears vanish from a coarser grid.)
    let coarse = 0.05 * size / p.detail.max(1.0);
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
    let info = surface::attributes(&surface.positions, &field, rig, p.seed, step, &p.coat);
    let parts: Vec<[f32; 10]> = info.iter().map(|v| v.parts).collect();
    let charted = uv::chart(&surface.positions, &surface.indices, &parts, rig);
    let src = |i: &u32| &info[*i as usize];
    // The tangent frame is the groom's: B = cross(N, T) is the way the hair lies, T across it
    // (the same for every copy of a welded vertex, so the shells bent along B open no crack at
    // a chart seam); UVs are in metres along and around the charts, so the tiling fur does not
    // care which way T turns.
    let mesh = Mesh {
        positions: charted
            .source
            .iter()
            .map(|&i| surface.positions[i as usize])
            .collect(),
        normals: charted.source.iter().map(|i| src(i).normal).collect(),
        tangents: (charted.source.iter())
            .map(|i| {
                let v = src(i);
                v.groom
                    .cross(v.normal)
                    .normalize_or(v.normal.any_orthonormal_vector())
                    .extend(1.0)
            })
            .collect(),
        uvs1: uv::atlas(&charted),
        uvs: charted.uvs,
        colors: charted.source.iter().map(|i| src(i).color).collect(),
        joints: charted.source.iter().map(|i| src(i).joints).collect(),
        weights: charted.source.iter().map(|i| src(i).weights).collect(),
        indices: charted.indices,
    };
    mesh.validate()?;
    Ok(Skinned { mesh, step })
}

/// Where a ray from `from` along `dir` leaves the body (the field's zero), by bisection over a
/// step of `reach`; `from` itself where it is already outside.
fn surface_along(field: &field::Field, from: Vec3, dir: Vec3, reach: f32) -> Vec3 {
    let (mut lo, mut hi) = (0.0f32, reach);
    if field.eval(from) >= 0.0 {
        return from;
    }
    for _ in 0..32 {
        let mid = 0.5 * (lo + hi);
        if field.eval(from + dir * mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    from + dir * hi
}

/// The bare, glossy parts the fur does not cover: the eyes (an amber iris round a black pupil,
/// looking along `dir`) and the nose pad, each set into the skin where its socket's ray leaves
/// the body, bound rigidly to the head. Vertex alpha 0 (no fur length): the renderer grows no
/// fur on a primitive whose fur length is zero everywhere.
fn bare_mesh(rig: &rig::Rig, detail: f32) -> Result<Mesh, CreatureError> {
    // As fine as the skin: 16 x 10 quads an eye at detail 1.
    let segments = (16.0 * detail).round().max(8.0) as u32;
    let rings = (10.0 * detail).round().max(6.0) as u32;
    let field = field::Field::new(rig.prims.clone(), 0.1 * rig.size);
    let face = &rig.face;
    let mut mesh = Mesh::default();
    let mut add = |centre: Vec3, look: Vec3, radius: Vec3, colour: &dyn Fn(f32) -> Vec3| {
        let sphere = crate::procedural::uv_sphere(1.0, segments, rings);
        let base = mesh.positions.len() as u32;
        let rot = glam::Quat::from_rotation_arc(Vec3::Z, look);
        for ((p, n), (t, uv)) in (sphere.positions.iter().zip(&sphere.normals))
            .zip(sphere.tangents.iter().zip(&sphere.uvs))
        {
            let q = centre + rot * (*p * radius);
            let normal = (rot * (*n / radius)).normalize();
            mesh.positions.push(q);
            mesh.normals.push(normal);
            mesh.tangents.push((rot * t.truncate()).extend(t.w));
            mesh.uvs.push(*uv);
            mesh.colors.push(colour(normal.dot(look)).extend(0.0));
            mesh.joints.push([rig.head as u16, 0, 0, 0]);
            mesh.weights.push([1.0, 0.0, 0.0, 0.0]);
        }
        mesh.indices.extend(sphere.indices.iter().map(|i| base + i));
    };
    let iris = |facing: f32| {
        if facing > 0.93 {
            Vec3::splat(0.01)
        } else if facing > 0.72 {
            Vec3::new(0.55, 0.33, 0.06)
        } else {
            Vec3::new(0.05, 0.03, 0.02)
        }
    };
    for &(socket, look) in &face.eye_sockets {
        let r = face.eye_radius;
        let at = surface_along(&field, socket, look, 0.2 * rig.size);
        add(at - look * (0.35 * r), look, Vec3::splat(r), &iris);
    }
    let (socket, look) = face.nose_socket;
    let r = face.nose_radius;
    let at = surface_along(&field, socket, look, 0.2 * rig.size);
    add(
        at - look * (0.6 * r),
        look,
        Vec3::new(1.15, 0.8, 1.0) * r,
        &|_| Vec3::splat(0.015),
    );
    mesh.validate()?;
    Ok(mesh)
}

/// Builds the creature for `params`.
pub fn build(params: &CreatureParams) -> Result<Model, CreatureError> {
    params.validate()?;
    let rig = rig::build(params);
    let skinned = skin_mesh(params, &rig)?;
    let bare = bare_mesh(&rig, params.detail)?;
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
        // The coat colour is in the vertex colours (the skin under the fur takes them too).
        base_color_factor: Vec4::ONE,
        metallic_factor: 0.0,
        roughness_factor: 0.85,
        ..Default::default()
    };
    let glossy = Material {
        name: Some("eyes_and_nose".to_owned()),
        base_color_factor: Vec4::ONE,
        metallic_factor: 0.0,
        roughness_factor: 0.22,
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
            primitives: vec![
                Primitive {
                    mesh: skinned.mesh,
                    material: Some(0),
                },
                Primitive {
                    mesh: bare,
                    material: Some(1),
                },
            ],
        }],
        skins: vec![skin],
        clips,
        materials: vec![material, glossy],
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
