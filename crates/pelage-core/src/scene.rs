//! The node hierarchy of a model: nodes with local transforms, scenes as lists of root nodes,
//! and world transforms computed from a [`Pose`](crate::animation::Pose).
//!
//! glTF 2.0 §3.5 (Nodes and Hierarchy): nodes form disjoint strict trees; a node's world matrix
//! is its parent's world matrix times its local matrix. [`Hierarchy::new`] checks those
//! invariants once (every index in range, at most one parent, no cycles), so the per-frame code
//! can index without checks. Format-neutral: a procedural creature builds the same types in
//! code. No file format and no GPU here.

use glam::Mat4;

use crate::transform::LocalTransform;

pub mod light;

pub use light::{Light, LightKind, Projection, SceneCamera};

/// One node of the hierarchy.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Node {
    pub name: Option<String>,
    /// The rest (file) transform; animation overrides it through a [`Pose`](crate::animation::Pose).
    pub transform: LocalTransform,
    pub children: Vec<usize>,
    /// Index into [`Model::meshes`](crate::model::Model::meshes).
    pub mesh: Option<usize>,
    /// Index into [`Model::skins`](crate::model::Model::skins); only meaningful with `mesh`.
    pub skin: Option<usize>,
    pub camera: Option<usize>,
    pub light: Option<usize>,
}

/// A scene: the roots of the trees it draws.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    pub name: Option<String>,
    pub roots: Vec<usize>,
}

/// Why a set of nodes is not a forest.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum HierarchyError {
    #[error("node {node} lists child {child}, but there are only {count} nodes")]
    ChildOutOfRange {
        node: usize,
        child: usize,
        count: usize,
    },
    #[error("node {child} has more than one parent (nodes {first} and {second})")]
    TwoParents {
        child: usize,
        first: usize,
        second: usize,
    },
    #[error("node {node} is its own ancestor (the hierarchy has a cycle)")]
    Cycle { node: usize },
    #[error("scene root {root} is not a node (there are {count})")]
    RootOutOfRange { root: usize, count: usize },
}

/// Nodes plus the derived parent links and a parent-before-child order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Hierarchy {
    nodes: Vec<Node>,
    parents: Vec<Option<usize>>,
    /// Every node exactly once, each after its parent.
    order: Vec<usize>,
}

impl Hierarchy {
    /// Validates `nodes` as a forest (glTF 2.0 §3.5.1) and precomputes the traversal order.
    pub fn new(nodes: Vec<Node>) -> Result<Hierarchy, HierarchyError> {
        let count = nodes.len();
        let mut parents: Vec<Option<usize>> = vec![None; count];
        for (node, n) in nodes.iter().enumerate() {
            for &child in &n.children {
                if child >= count {
                    return Err(HierarchyError::ChildOutOfRange { node, child, count });
                }
                if let Some(first) = parents[child] {
                    return Err(HierarchyError::TwoParents {
                        child,
                        first,
                        second: node,
                    });
                }
                parents[child] = Some(node);
            }
        }
        // Breadth-first from every parentless node; a node never reached sits on a cycle.
        let mut order: Vec<usize> = (0..count).filter(|&i| parents[i].is_none()).collect();
        let mut next = 0;
        while next < order.len() {
            let n = order[next];
            order.extend(nodes[n].children.iter().copied());
            next += 1;
        }
        if order.len() != count {
            let mut seen = vec![false; count];
            order.iter().for_each(|&i| seen[i] = true);
            let node = seen.iter().position(|s| !s).unwrap_or(0);
            return Err(HierarchyError::Cycle { node });
        }
        Ok(Hierarchy {
            nodes,
            parents,
            order,
        })
    }

    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    pub fn parent(&self, node: usize) -> Option<usize> {
        self.parents.get(node).copied().flatten()
    }

    /// Checks that scene roots are nodes.
    pub fn check_scene(&self, scene: &Scene) -> Result<(), HierarchyError> {
        match scene.roots.iter().find(|&&r| r >= self.len()) {
            Some(&root) => Err(HierarchyError::RootOutOfRange {
                root,
                count: self.len(),
            }),
            None => Ok(()),
        }
    }

    /// World matrices of every node for the given local transforms (one per node, e.g.
    /// [`Pose::local`](crate::animation::Pose::local)): `world[n] = world[parent] * local[n]`.
    ///
    /// # Panics
    /// If `local.len()` differs from the node count (a programming error, not a file error).
    pub fn world_matrices(&self, local: &[LocalTransform], out: &mut Vec<Mat4>) {
        assert_eq!(
            local.len(),
            self.nodes.len(),
            "one local transform per node"
        );
        out.clear();
        out.resize(self.nodes.len(), Mat4::IDENTITY);
        for &n in &self.order {
            let l = local[n].matrix();
            out[n] = match self.parents[n] {
                Some(p) => out[p] * l,
                None => l,
            };
        }
    }

    /// The nodes of `scene` in depth-first pre-order, children in listed order.
    pub fn traverse(&self, scene: &Scene) -> Vec<usize> {
        let mut out = Vec::new();
        let mut stack: Vec<usize> = scene
            .roots
            .iter()
            .rev()
            .copied()
            .filter(|&r| r < self.len())
            .collect();
        while let Some(n) = stack.pop() {
            out.push(n);
            stack.extend(self.nodes[n].children.iter().rev().copied());
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transform::Transform;
    use glam::Vec3;

    fn node(children: Vec<usize>, t: Vec3) -> Node {
        Node {
            children,
            transform: LocalTransform::Trs(Transform::from_translation(t)),
            ..Default::default()
        }
    }

    #[test]
    fn world_matrices_chain_parents() {
        let h = Hierarchy::new(vec![
            node(vec![1], Vec3::X),
            node(vec![2], Vec3::Y),
            node(vec![], Vec3::Z),
        ])
        .unwrap();
        let local: Vec<_> = h.nodes().iter().map(|n| n.transform).collect();
        let mut w = Vec::new();
        h.world_matrices(&local, &mut w);
        assert!((w[2].transform_point3(Vec3::ZERO) - Vec3::ONE).length() < 1e-6);
    }

    #[test]
    fn cycles_and_double_parents_are_rejected() {
        let cyc = Hierarchy::new(vec![node(vec![1], Vec3::X), node(vec![0], Vec3::X)]);
        assert!(matches!(cyc, Err(HierarchyError::Cycle { .. })));
        let two = Hierarchy::new(vec![
            node(vec![2], Vec3::X),
            node(vec![2], Vec3::X),
            node(vec![], Vec3::X),
        ]);
        assert!(matches!(
            two,
            Err(HierarchyError::TwoParents { child: 2, .. })
        ));
        let oob = Hierarchy::new(vec![node(vec![7], Vec3::X)]);
        assert!(matches!(
            oob,
            Err(HierarchyError::ChildOutOfRange { child: 7, .. })
        ));
        let selfloop = Hierarchy::new(vec![node(vec![0], Vec3::X)]);
        assert!(selfloop.is_err());
    }

    #[test]
    fn traversal_is_depth_first_in_child_order() {
        let h = Hierarchy::new(vec![
            node(vec![2, 1], Vec3::X),
            node(vec![], Vec3::X),
            node(vec![3], Vec3::X),
            node(vec![], Vec3::X),
        ])
        .unwrap();
        assert_eq!(
            h.traverse(&Scene {
                name: None,
                roots: vec![0]
            }),
            vec![0, 2, 3, 1]
        );
    }
}
