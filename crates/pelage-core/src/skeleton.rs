//! Skins: which nodes act as joints of a skinned mesh and how the mesh was bound to them.
//!
//! glTF 2.0 §3.7.3 (Skins): a skin lists joint nodes and one inverse bind matrix per joint.
//! The joint matrix of joint j is `jointWorld[j] * inverseBind[j]`; a skinned vertex is
//! `sum_i weight_i * jointMatrix[joint_i] * position` (see [`crate::skinning`]). The world
//! transform of the node that holds the skinned mesh is NOT applied (§3.7.3.1).
//! Format-neutral; no file format and no GPU.

use glam::Mat4;

/// A skin: joint nodes and their inverse bind matrices.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Skin {
    /// Name from the source file, if any.
    pub name: Option<String>,
    /// Node indices of the joints; `Mesh::joints` index into this list.
    pub joints: Vec<usize>,
    /// One per joint (identity when the source gave none).
    pub inverse_bind: Vec<Mat4>,
    /// The common root node, if the source names one (informative only; not used by skinning).
    pub skeleton: Option<usize>,
}

/// Why a skin does not fit its node hierarchy.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum SkinError {
    /// The inverse bind matrix count differs from the joint count.
    #[error("skin has {joints} joints but {matrices} inverse bind matrices")]
    MatrixCount {
        /// Number of joints.
        joints: usize,
        /// Number of inverse bind matrices.
        matrices: usize,
    },
    /// A joint refers to a node past the last one.
    #[error("joint {joint} is node {node}, but there are only {count} nodes")]
    JointOutOfRange {
        /// Index of the joint in [`Skin::joints`].
        joint: usize,
        /// The node index it holds.
        node: usize,
        /// How many nodes there are.
        count: usize,
    },
}

impl Skin {
    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }

    /// Checks that every joint is a node and every joint has an inverse bind matrix.
    pub fn validate(&self, node_count: usize) -> Result<(), SkinError> {
        if self.inverse_bind.len() != self.joints.len() {
            return Err(SkinError::MatrixCount {
                joints: self.joints.len(),
                matrices: self.inverse_bind.len(),
            });
        }
        if let Some((joint, &node)) = self
            .joints
            .iter()
            .enumerate()
            .find(|(_, n)| **n >= node_count)
        {
            return Err(SkinError::JointOutOfRange {
                joint,
                node,
                count: node_count,
            });
        }
        Ok(())
    }

    /// The joint matrices `jointWorld[j] * inverseBind[j]` (glTF 2.0 §3.7.3.1) for world
    /// matrices `world` (one per node, from [`crate::scene::Hierarchy::world_matrices`]).
    /// Compute these once per pose and skin; they are what a GPU skinning pass uploads.
    ///
    /// # Panics
    /// If the skin does not [`validate`](Skin::validate) against `world.len()` nodes.
    pub fn joint_matrices(&self, world: &[Mat4], out: &mut Vec<Mat4>) {
        out.clear();
        out.extend(
            self.joints
                .iter()
                .zip(&self.inverse_bind)
                .map(|(&node, ibm)| world[node] * *ibm),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn joint_matrix_is_world_times_inverse_bind() {
        let skin = Skin {
            joints: vec![1],
            inverse_bind: vec![Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0))],
            ..Default::default()
        };
        assert!(skin.validate(2).is_ok());
        assert!(skin.validate(1).is_err());
        let world = [
            Mat4::IDENTITY,
            Mat4::from_translation(Vec3::new(0.0, 3.0, 0.0)),
        ];
        let mut m = Vec::new();
        skin.joint_matrices(&world, &mut m);
        let p = m[0].transform_point3(Vec3::new(0.0, 1.0, 0.0));
        assert!((p - Vec3::new(0.0, 3.0, 0.0)).length() < 1e-6);
    }
}
