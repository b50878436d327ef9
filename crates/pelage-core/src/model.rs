//! A whole character or scene as plain CPU data — nodes, meshes, skins, clips, materials,
//! textures, cameras and lights — and the evaluation path from (model, clip, time) to world
//! matrices, joint matrices and skinned vertices.
//!
//! How to pose a model (the same steps a GPU skinning pass takes, minus the last):
//! 1. [`Model::pose`] (or [`Pose::rest`]/[`Pose::sample`]): local TRS per node at a time.
//! 2. [`Model::evaluate`]: [`PoseMatrices::world`] (one world matrix per node) and
//!    [`PoseMatrices::joints`] (per skin, J_j = jointWorld_j * inverseBind_j).
//! 3. [`Model::pose_node`]: for a node with a mesh, its primitives' vertices in world space —
//!    skinned with its skin's joint matrices (the node's own transform is NOT applied,
//!    glTF 2.0 §3.7.3.1), or placed rigidly by the node's world matrix when it has no skin.
//!
//! [`Model::validate`] checks every cross-reference once, so the steps above index freely.
//! Format-neutral: pelage-asset's glTF importer and procedural code build the same type.

use glam::Mat4;

use crate::animation::{Clip, ClipError, Pose};
use crate::material::{Image, Material, Texture};
use crate::mesh::{Mesh, MeshError};
use crate::scene::{Hierarchy, HierarchyError, Light, Scene, SceneCamera};
use crate::skeleton::{Skin, SkinError};
use crate::skinning::{self, SkinnedVertices};

/// One drawable part of a mesh with its material.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Primitive {
    /// The vertices and indices drawn.
    pub mesh: Mesh,
    /// Index into [`Model::materials`]; None = the default material.
    pub material: Option<usize>,
}

/// A mesh as a list of primitives (glTF 2.0 §3.7.2).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModelMesh {
    /// Name from the source file, if any.
    pub name: Option<String>,
    /// The parts drawn, each with its own material.
    pub primitives: Vec<Primitive>,
}

/// A complete model.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Model {
    /// Name from the source file, if any.
    pub name: Option<String>,
    /// Every node with its local transform and children; all `node` indices point here.
    pub hierarchy: Hierarchy,
    /// Scenes: sets of root nodes (glTF 2.0 §3.5).
    pub scenes: Vec<Scene>,
    /// The scene to show; [`Model::scene`] falls back to scene 0.
    pub default_scene: Option<usize>,
    /// Meshes, referred to by [`Node::mesh`](crate::scene::Node::mesh).
    pub meshes: Vec<ModelMesh>,
    /// Skins, referred to by [`Node::skin`](crate::scene::Node::skin).
    pub skins: Vec<Skin>,
    /// Animation clips; [`Model::pose`] and [`Model::find_clip`] index them.
    pub clips: Vec<Clip>,
    /// Materials, referred to by [`Primitive::material`].
    pub materials: Vec<Material>,
    /// Textures, referred to by [`TextureRef::texture`](crate::material::TextureRef::texture).
    pub textures: Vec<Texture>,
    /// Decoded images, referred to by [`Texture::image`](crate::material::Texture::image).
    pub images: Vec<Image>,
    /// Cameras, referred to by [`Node::camera`](crate::scene::Node::camera).
    pub cameras: Vec<SceneCamera>,
    /// Punctual lights, referred to by [`Node::light`](crate::scene::Node::light).
    pub lights: Vec<Light>,
    /// Things the source did that were tolerated or dropped, for the user to see.
    pub warnings: Vec<String>,
    /// What the importer knows about the source file: extensions, and what it repaired.
    pub notes: ImportNotes,
}

/// What an importer records about the file a [`Model`] came from (empty for procedural models).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ImportNotes {
    /// Every extension the file uses (declared in `extensionsUsed` or found on an object),
    /// sorted.
    pub extensions_used: Vec<String>,
    /// Those of [`ImportNotes::extensions_used`] that pelage does not apply: the model is what
    /// the file looks like without them. Never one the file lists as required.
    pub extensions_ignored: Vec<String>,
    /// Invalid data the importer changed into something sensible, one line each, naming the
    /// place (e.g. "mesh 0 primitive 0 WEIGHTS_0: 12 vertices renormalised to sum 1").
    pub repairs: Vec<String>,
}

/// A cross-reference in a model that points nowhere.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ModelError {
    /// The node hierarchy or a scene is malformed.
    #[error(transparent)]
    Hierarchy(#[from] HierarchyError),
    /// A skin is invalid.
    #[error("skin {skin}: {source}")]
    Skin {
        /// Index of the skin in [`Model::skins`].
        skin: usize,
        /// What is wrong with it.
        source: SkinError,
    },
    /// A clip is invalid.
    #[error("clip {clip}: {source}")]
    Clip {
        /// Index of the clip in [`Model::clips`].
        clip: usize,
        /// What is wrong with it.
        source: ClipError,
    },
    /// A primitive's mesh is invalid.
    #[error("mesh {mesh} primitive {primitive}: {source}")]
    Mesh {
        /// Index of the mesh in [`Model::meshes`].
        mesh: usize,
        /// Index of the primitive in that mesh.
        primitive: usize,
        /// What is wrong with it.
        source: MeshError,
    },
    /// A node's mesh, skin, camera or light index is out of range.
    #[error("node {node} refers to {what} {index}, but there are only {count}")]
    Reference {
        /// The node holding the reference.
        node: usize,
        /// What it refers to: "mesh", "skin", "camera" or "light".
        what: &'static str,
        /// The index it holds.
        index: usize,
        /// How many of that kind the model has.
        count: usize,
    },
    #[error(
        "node {node} skins mesh {mesh} with skin {skin} ({joint_count} joints), but primitive {primitive} \
         vertex {vertex} uses joint {joint}"
    )]
    /// A skinned vertex has non-zero weight on a joint the node's skin does not have.
    Joint {
        /// The node that draws the mesh with the skin.
        node: usize,
        /// Index of the mesh in [`Model::meshes`].
        mesh: usize,
        /// Index of the skin in [`Model::skins`].
        skin: usize,
        /// How many joints the skin has.
        joint_count: usize,
        /// Index of the primitive in the mesh.
        primitive: usize,
        /// Index of the vertex in the primitive.
        vertex: usize,
        /// The joint index it uses (`>= joint_count`).
        joint: u16,
    },
    /// [`Model::default_scene`] is past the end of [`Model::scenes`].
    #[error("default scene {index} does not exist (there are {count})")]
    DefaultScene {
        /// The default scene index.
        index: usize,
        /// How many scenes there are.
        count: usize,
    },
}

/// A clip asked for by a name or index the model does not have.
#[derive(Debug, Clone, thiserror::Error, PartialEq, Eq)]
#[error("no clip {key:?}; the asset has {}: [{}]", clips.len(), clips.join(", "))]
pub struct ClipNotFound {
    /// What was asked for.
    pub key: String,
    /// The clips there are, as "index name".
    pub clips: Vec<String>,
}

/// How a looping clip repeats ([`Model::clip_cycle`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClipCycle {
    /// Seconds a cycle.
    pub duration: f32,
    /// The node the clip moves on each cycle and by how much (its parent's frame), if any.
    pub root_motion: Option<(usize, glam::Vec3)>,
}

/// World and joint matrices of one pose.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PoseMatrices {
    /// One per node.
    pub world: Vec<Mat4>,
    /// One list per skin: jointWorld_j * inverseBind_j for each of its joints.
    pub joints: Vec<Vec<Mat4>>,
}

impl Model {
    /// Checks every index between the parts (see [`ModelError`]).
    pub fn validate(&self) -> Result<(), ModelError> {
        let count = self.hierarchy.len();
        for s in &self.scenes {
            self.hierarchy.check_scene(s)?;
        }
        if let Some(index) = self.default_scene.filter(|&i| i >= self.scenes.len()) {
            return Err(ModelError::DefaultScene {
                index,
                count: self.scenes.len(),
            });
        }
        for (skin, s) in self.skins.iter().enumerate() {
            s.validate(count)
                .map_err(|source| ModelError::Skin { skin, source })?;
        }
        for (clip, c) in self.clips.iter().enumerate() {
            c.validate(count)
                .map_err(|source| ModelError::Clip { clip, source })?;
        }
        for (mesh, m) in self.meshes.iter().enumerate() {
            for (primitive, p) in m.primitives.iter().enumerate() {
                p.mesh.validate().map_err(|source| ModelError::Mesh {
                    mesh,
                    primitive,
                    source,
                })?;
            }
        }
        for (node, n) in self.hierarchy.nodes().iter().enumerate() {
            let check = |what, index: Option<usize>, count: usize| match index {
                Some(index) if index >= count => Err(ModelError::Reference {
                    node,
                    what,
                    index,
                    count,
                }),
                _ => Ok(()),
            };
            check("mesh", n.mesh, self.meshes.len())?;
            check("skin", n.skin, self.skins.len())?;
            check("camera", n.camera, self.cameras.len())?;
            check("light", n.light, self.lights.len())?;
            if let (Some(mesh), Some(skin)) = (n.mesh, n.skin) {
                let joint_count = self.skins[skin].joint_count();
                for (primitive, p) in self.meshes[mesh].primitives.iter().enumerate() {
                    let bad = p
                        .mesh
                        .joints
                        .iter()
                        .zip(&p.mesh.weights)
                        .enumerate()
                        .find_map(|(v, (j, w))| {
                            (0..4)
                                .find(|&i| w[i] != 0.0 && j[i] as usize >= joint_count)
                                .map(|i| (v, j[i]))
                        });
                    if let Some((vertex, joint)) = bad {
                        return Err(ModelError::Joint {
                            node,
                            mesh,
                            skin,
                            joint_count,
                            primitive,
                            vertex,
                            joint,
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// The default scene, else scene 0, else None.
    pub fn scene(&self) -> Option<&Scene> {
        self.default_scene
            .and_then(|i| self.scenes.get(i))
            .or_else(|| self.scenes.first())
    }

    /// Nodes of the shown scene that draw a mesh, depth-first in child order.
    pub fn drawn_nodes(&self) -> Vec<usize> {
        let Some(scene) = self.scene() else {
            return Vec::new();
        };
        self.hierarchy
            .traverse(scene)
            .into_iter()
            .filter(|&n| self.hierarchy.nodes()[n].mesh.is_some())
            .collect()
    }

    /// The rest pose, or clip `clip` sampled at `time` seconds over it.
    ///
    /// # Panics
    /// If `clip` is out of range.
    pub fn pose(&self, clip: Option<usize>, time: f32) -> Pose {
        match clip {
            Some(c) => Pose::sample(&self.hierarchy, &self.clips[c], time),
            None => Pose::rest(&self.hierarchy),
        }
    }

    /// Whether clip `clip` is a loop, and how far it moves its character each cycle: its last
    /// pose is its first (every node's local transform within 0.1 % of the skeleton's extent)
    /// but for at most one node's translation (root motion: a walk that moves on one stride a
    /// cycle). `None` for a clip that does not loop, an out-of-range index or an empty clip.
    pub fn clip_cycle(&self, clip: usize) -> Option<ClipCycle> {
        let c = self.clips.get(clip)?;
        let d = c.duration();
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let (a, b) = (self.pose(Some(clip), 0.0), self.pose(Some(clip), d));
        let world = self.evaluate(&a).world;
        let extent = (world.iter())
            .map(|m| m.w_axis.truncate().length())
            .fold(0.0f32, f32::max)
            .max(1e-6);
        let mut moved = None;
        for (i, (x, y)) in a.local.iter().zip(&b.local).enumerate() {
            let (x, y) = (x.matrix(), y.matrix());
            let same_frame = (x.to_cols_array()[..12].iter().zip(&y.to_cols_array()[..12]))
                .all(|(p, q)| (p - q).abs() <= 1e-3);
            if !same_frame {
                return None;
            }
            let delta = (y.w_axis - x.w_axis).truncate();
            if delta.length() > 1e-3 * extent {
                if moved.is_some() {
                    return None;
                }
                moved = Some((i, delta));
            }
        }
        Some(ClipCycle {
            duration: d,
            root_motion: moved,
        })
    }

    /// Clip `clip` at any time, looped as `cycle` says: sampled at `time` modulo the cycle,
    /// the moving node carried on by a cycle's motion per cycle (before the clip's start, back).
    pub fn pose_looped(&self, clip: usize, cycle: &ClipCycle, time: f32) -> Pose {
        let k = (time / cycle.duration).floor();
        let mut pose = self.pose(Some(clip), time - k * cycle.duration);
        if let Some((node, delta)) = cycle.root_motion
            && let Some(local) = pose.local.get_mut(node)
        {
            local.trs_mut().translation += delta * k;
        }
        pose
    }

    /// The clip named `key` (exact name first), else the clip at index `key`.
    pub fn find_clip(&self, key: &str) -> Result<usize, ClipNotFound> {
        if let Some(i) = self
            .clips
            .iter()
            .position(|c| c.name.as_deref() == Some(key))
        {
            return Ok(i);
        }
        match key.parse::<usize>() {
            Ok(i) if i < self.clips.len() => Ok(i),
            _ => Err(ClipNotFound {
                key: key.to_owned(),
                clips: self
                    .clips
                    .iter()
                    .enumerate()
                    .map(|(i, c)| format!("{i} {}", c.name.as_deref().unwrap_or("(unnamed)")))
                    .collect(),
            }),
        }
    }

    /// World matrices of every node and joint matrices of every skin for `pose`.
    pub fn evaluate(&self, pose: &Pose) -> PoseMatrices {
        let mut out = PoseMatrices::default();
        self.evaluate_into(pose, &mut out);
        out
    }

    /// [`Model::evaluate`] reusing `out`'s allocations (for per-frame use).
    pub fn evaluate_into(&self, pose: &Pose, out: &mut PoseMatrices) {
        self.hierarchy.world_matrices(&pose.local, &mut out.world);
        out.joints.resize_with(self.skins.len(), Vec::new);
        for (skin, m) in self.skins.iter().zip(&mut out.joints) {
            skin.joint_matrices(&out.world, m);
        }
    }

    /// Whether `node`'s mesh is drawn skinned: it has a skin and the primitive has joints.
    pub fn is_skinned(&self, node: usize, primitive: &Primitive) -> bool {
        let n = &self.hierarchy.nodes()[node];
        n.skin.is_some() && !primitive.mesh.joints.is_empty() && !primitive.mesh.weights.is_empty()
    }

    /// World-space vertices of every primitive of `node`'s mesh (empty if it has none).
    pub fn pose_node(&self, node: usize, matrices: &PoseMatrices) -> Vec<SkinnedVertices> {
        let n = &self.hierarchy.nodes()[node];
        let Some(mesh) = n.mesh else {
            return Vec::new();
        };
        self.meshes[mesh]
            .primitives
            .iter()
            .map(|p| {
                let mut out = SkinnedVertices::default();
                match n.skin {
                    Some(skin) if self.is_skinned(node, p) => {
                        skinning::skin(&p.mesh, &matrices.joints[skin], &mut out)
                    }
                    _ => skinning::transform_rigid(&p.mesh, &matrices.world[node], &mut out),
                }
                out
            })
            .collect()
    }

    /// Triangles over every primitive of every mesh (each mesh counted once, not per node).
    pub fn triangle_count(&self) -> usize {
        self.meshes
            .iter()
            .flat_map(|m| &m.primitives)
            .map(|p| p.mesh.triangle_count())
            .sum()
    }

    /// Vertices over every primitive of every mesh (each mesh counted once, not per node).
    pub fn vertex_count(&self) -> usize {
        self.meshes
            .iter()
            .flat_map(|m| &m.primitives)
            .map(|p| p.mesh.vertex_count())
            .sum()
    }
}

/// World-space bounds of `model` posed by `pose` (CPU skinning; for framing a camera).
pub fn posed_bounds(model: &Model, pose: &Pose) -> crate::mesh::Aabb {
    let m = model.evaluate(pose);
    let mut b = crate::mesh::Aabb::EMPTY;
    for node in model.drawn_nodes() {
        for v in model.pose_node(node, &m) {
            b = b.union(crate::mesh::Aabb::from_points(&v.positions));
        }
    }
    b
}

/// Whether `mesh` asks for no fur: it has vertex colours and their alpha (the local fur
/// length) is zero everywhere (eyes, a nose, claws on a furry character).
pub fn bare(mesh: &Mesh) -> bool {
    !mesh.colors.is_empty() && mesh.colors.iter().all(|c| c.w <= 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Node;
    use crate::transform::{LocalTransform, Transform};
    use glam::Vec3;

    /// Node 0 (translated by +10 x) holds the skinned mesh; node 1 is the joint at +1 y.
    fn model() -> Model {
        let nodes = vec![
            Node {
                mesh: Some(0),
                skin: Some(0),
                transform: LocalTransform::Trs(Transform::from_translation(Vec3::X * 10.0)),
                ..Default::default()
            },
            Node {
                transform: LocalTransform::Trs(Transform::from_translation(Vec3::Y)),
                ..Default::default()
            },
        ];
        let mesh = Mesh {
            positions: vec![Vec3::ZERO, Vec3::Z],
            joints: vec![[0; 4]; 2],
            weights: vec![[1.0, 0.0, 0.0, 0.0]; 2],
            ..Default::default()
        };
        Model {
            hierarchy: Hierarchy::new(nodes).unwrap(),
            scenes: vec![Scene {
                name: None,
                roots: vec![0, 1],
            }],
            meshes: vec![ModelMesh {
                name: None,
                primitives: vec![Primitive {
                    mesh,
                    material: None,
                }],
            }],
            skins: vec![Skin {
                joints: vec![1],
                inverse_bind: vec![Mat4::IDENTITY],
                ..Default::default()
            }],
            ..Default::default()
        }
    }

    #[test]
    fn skinned_node_transform_is_not_applied() {
        let m = model();
        m.validate().unwrap();
        let mats = m.evaluate(&m.pose(None, 0.0));
        let v = m.pose_node(0, &mats);
        assert_eq!(v[0].positions, vec![Vec3::Y, Vec3::new(0.0, 1.0, 1.0)]);
        assert_eq!(m.drawn_nodes(), vec![0]);
    }

    #[test]
    fn validate_catches_joint_past_the_skin() {
        let mut m = model();
        m.meshes[0].primitives[0].mesh.joints[1] = [3, 0, 0, 0];
        assert!(matches!(
            m.validate(),
            Err(ModelError::Joint {
                joint: 3,
                vertex: 1,
                ..
            })
        ));
        // A zero-weight influence on a bad joint is harmless.
        m.meshes[0].primitives[0].mesh.weights[1] = [0.0, 1.0, 0.0, 0.0];
        assert!(m.validate().is_ok());
    }
}
