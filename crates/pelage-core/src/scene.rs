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
    /// Name from the source file, if any.
    pub name: Option<String>,
    /// The rest (file) transform; animation overrides it through a [`Pose`](crate::animation::Pose).
    pub transform: LocalTransform,
    /// Indices of the child nodes, in order.
    pub children: Vec<usize>,
    /// Index into [`Model::meshes`](crate::model::Model::meshes).
    pub mesh: Option<usize>,
    /// Index into [`Model::skins`](crate::model::Model::skins); only meaningful with `mesh`.
    pub skin: Option<usize>,
    /// Index into [`Model::cameras`](crate::model::Model::cameras).
    pub camera: Option<usize>,
    /// Index into [`Model::lights`](crate::model::Model::lights).
    pub light: Option<usize>,
}

/// A scene: the roots of the trees it draws.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    /// Name from the source file, if any.
    pub name: Option<String>,
    /// Indices of the root nodes, in order.
    pub roots: Vec<usize>,
}

/// Why a set of nodes is not a forest.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum HierarchyError {
    /// A node lists a child index past the last node.
    #[error("node {node} lists child {child}, but there are only {count} nodes")]
    ChildOutOfRange {
        /// The parent listing the child.
        node: usize,
        /// The child index.
        child: usize,
        /// How many nodes there are.
        count: usize,
    },
    /// Two nodes list the same child.
    #[error("node {child} has more than one parent (nodes {first} and {second})")]
    TwoParents {
        /// The child.
        child: usize,
        /// The first parent found.
        first: usize,
        /// The second parent found.
        second: usize,
    },
    /// The child links form a cycle.
    #[error("node {node} is its own ancestor (the hierarchy has a cycle)")]
    Cycle {
        /// A node on (or below) the cycle.
        node: usize,
    },
    /// A scene root index is past the last node.
    #[error("scene root {root} is not a node (there are {count})")]
    RootOutOfRange {
        /// The root index.
        root: usize,
        /// How many nodes there are.
        count: usize,
    },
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

    /// Every node, indexed by node index.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The parent of `node`; None for a root or an index out of range.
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
