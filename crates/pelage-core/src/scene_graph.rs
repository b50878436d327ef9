//! The scene graph's CPU core: a node hierarchy with world transforms and world-space bounds,
//! whole-object frustum culling, and the per-frame draw list sorted for the passes.
//!
//! It owns [`SceneGraph`] (nodes with a local `Mat4`, children, an optional [`Drawable`] and an
//! optional world-space bounds override for skinned characters), the frustum test and the
//! [`DrawList`] the renderer walks: opaque objects front to back (so early depth rejection saves
//! fill), blended ones (fur shells and fins) back to front (so `SrcAlpha, 1-SrcAlpha` composes
//! correctly between objects). The same culling and sorting serve callers without a graph
//! ([`draw_list_into`] over a flat list of [`Candidate`]s: the renderer's own frame). It also owns
//! [`FrameStats`], the per-frame statistics: the draw list fills the object counts, the renderer
//! completes them with its triangle, draw-call, shell and fin counts.
//!
//! Drawables are named by a plain `u32` id that the renderer maps to its GPU objects, so this
//! module must not depend on wgpu, gltf or image (nor on any renderer type).
//!
//! Clip space is WebGPU's (see [`crate::camera`]): x and y in -w..w, depth z in 0..w.

use crate::mesh::Aabb;
use glam::{Mat4, Vec3, Vec4};
use std::cmp::Ordering;

/// Handle to a node of one [`SceneGraph`]; only `add_node` makes them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(u32);

impl NodeId {
    /// Index of the node in its graph (creation order).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// How an object is composited, which decides its list and its sort direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Blend {
    /// Depth-written surfaces (the skin under the fur, the ground): drawn front to back.
    Opaque,
    /// Alpha-blended, depth write off (fur shells and fins): drawn back to front.
    Blended,
    /// An opaque surface carrying blended layers (a furry body: its skin, then its fur): in
    /// both lists.
    Both,
}

/// What a node draws: the renderer's id for it, its local-space bounds and its blend kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drawable {
    /// The renderer's handle for the GPU objects; opaque to the scene graph.
    pub id: u32,
    /// Bounds in the node's local space (for a furry object, including the fur's length).
    pub bounds: Aabb,
    /// Which lists it goes into and how it is sorted there.
    pub blend: Blend,
}

#[derive(Debug, Clone)]
struct Node {
    parent: Option<NodeId>,
    children: Vec<NodeId>,
    local: Mat4,
    world: Mat4,
    drawable: Option<Drawable>,
    bounds_override: Option<Aabb>,
    /// World-space bounds from the last `update` (the override when one is set).
    world_bounds: Aabb,
}

/// A hierarchy of nodes; see the module docs.
///
/// A node's parent must exist when the node is added, so every parent has a smaller index than
/// its children. `update` is therefore one forward pass over the node array: parents before
/// children with no recursion and no explicit stack, so a 10,000-deep chain costs the same as a
/// flat list.
#[derive(Debug, Clone, Default)]
pub struct SceneGraph {
    nodes: Vec<Node>,
    /// Set by every edit, cleared by `update`; `visible` on stale data is a caller bug.
    dirty: bool,
}

impl SceneGraph {
    /// An empty graph.
    pub fn new() -> SceneGraph {
        SceneGraph::default()
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when the graph has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Adds a node under `parent` (a root for `None`) with local transform `local`.
    pub fn add_node(&mut self, parent: Option<NodeId>, local: Mat4) -> NodeId {
        let id = NodeId(u32::try_from(self.nodes.len()).expect("more than u32::MAX nodes"));
        if let Some(p) = parent {
            self.nodes[p.index()].children.push(id);
        }
        self.nodes.push(Node {
            parent,
            children: Vec::new(),
            local,
            world: local,
            drawable: None,
            bounds_override: None,
            world_bounds: Aabb::EMPTY,
        });
        self.dirty = true;
        id
    }

    /// Sets `node`'s transform relative to its parent.
    pub fn set_local(&mut self, node: NodeId, local: Mat4) {
        self.nodes[node.index()].local = local;
        self.dirty = true;
    }

    /// Makes `node` draw `drawable` (replacing any it had).
    pub fn set_drawable(&mut self, node: NodeId, drawable: Drawable) {
        self.nodes[node.index()].drawable = Some(drawable);
        self.dirty = true;
    }

    /// Makes `node` draw nothing.
    pub fn clear_drawable(&mut self, node: NodeId) {
        self.nodes[node.index()].drawable = None;
        self.dirty = true;
    }

    /// World-space bounds to use instead of the transformed local box, or `None` to go back to
    /// the local box. Skinned characters set this each frame: their extent follows the pose, and
    /// the bind-pose box would cull a raised arm.
    pub fn set_world_bounds_override(&mut self, node: NodeId, bounds: Option<Aabb>) {
        self.nodes[node.index()].bounds_override = bounds;
        self.dirty = true;
    }

    /// The parent of `node`; None for a root.
    pub fn parent(&self, node: NodeId) -> Option<NodeId> {
        self.nodes[node.index()].parent
    }

    /// The children of `node`, in the order they were added.
    pub fn children(&self, node: NodeId) -> &[NodeId] {
        &self.nodes[node.index()].children
    }

    /// `node`'s transform relative to its parent.
    pub fn local(&self, node: NodeId) -> Mat4 {
        self.nodes[node.index()].local
    }

    /// World transform as of the last [`SceneGraph::update`].
    pub fn world(&self, node: NodeId) -> Mat4 {
        self.nodes[node.index()].world
    }

    /// What `node` draws, if anything.
    pub fn drawable(&self, node: NodeId) -> Option<&Drawable> {
        self.nodes[node.index()].drawable.as_ref()
    }

    /// World-space bounds as of the last update; `None` for a node with nothing to draw.
    pub fn world_bounds(&self, node: NodeId) -> Option<Aabb> {
        let n = &self.nodes[node.index()];
        n.drawable.map(|_| n.world_bounds)
    }

    /// Recomputes every world transform (parent world * local) and every drawable's world
    /// bounds. One forward pass: parents precede children by construction.
    pub fn update(&mut self) {
        for i in 0..self.nodes.len() {
            let parent_world = self.nodes[i].parent.map(|p| self.nodes[p.index()].world);
            let node = &mut self.nodes[i];
            node.world = match parent_world {
                Some(pw) => pw * node.local,
                None => node.local,
            };
            node.world_bounds = match (node.bounds_override, node.drawable) {
                (Some(b), _) => b,
                (None, Some(d)) => transform_aabb(&node.world, &d.bounds),
                (None, None) => Aabb::EMPTY,
            };
        }
        self.dirty = false;
    }

    /// The objects `view_proj` can see, sorted for drawing from `eye`; see [`DrawList`].
    pub fn visible(&self, view_proj: Mat4, eye: Vec3) -> DrawList {
        let mut list = DrawList::default();
        self.visible_into(view_proj, eye, &mut list);
        list
    }

    /// [`SceneGraph::visible`] into an existing list, reusing its allocations frame to frame.
    pub fn visible_into(&self, view_proj: Mat4, eye: Vec3, list: &mut DrawList) {
        debug_assert!(!self.dirty, "SceneGraph::visible before update()");
        let candidates = self.nodes.iter().enumerate().filter_map(|(i, node)| {
            let d = node.drawable?;
            Some(Candidate {
                id: d.id,
                node: NodeId(i as u32),
                bounds: node.world_bounds,
                origin: node.world.w_axis.truncate(),
                blend: d.blend,
            })
        });
        draw_list_into(candidates, view_proj, eye, list);
    }
}

/// One object offered to [`draw_list_into`]: its id, world bounds and blend kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// The caller's handle, carried into the [`Item`].
    pub id: u32,
    /// The node it belongs to (callers without a graph may use `NodeId::from_index(id)`).
    pub node: NodeId,
    /// World-space bounds; empty or non-finite bounds are never culled.
    pub bounds: Aabb,
    /// Where to measure the distance from when the bounds are unknown (the object's origin).
    pub origin: Vec3,
    /// Which lists it goes into and how it is sorted there.
    pub blend: Blend,
}

impl NodeId {
    /// The handle of the node at `index`, for callers that cull a flat list through
    /// [`draw_list_into`] (the id means nothing to a [`SceneGraph`] then).
    pub fn from_index(index: usize) -> NodeId {
        NodeId(index as u32)
    }
}

/// Frustum culling and draw order of `candidates` seen through `view_proj` from `eye`, into
/// `list` (its allocations reused): opaque front to back, blended back to front, ties by id then
/// node so the order depends on the scene alone. Fills `objects`, `drawn` and `culled` of
/// `list.stats` and zeroes the rest.
pub fn draw_list_into(
    candidates: impl IntoIterator<Item = Candidate>,
    view_proj: Mat4,
    eye: Vec3,
    list: &mut DrawList,
) {
    list.opaque.clear();
    list.blended.clear();
    list.stats = FrameStats::default();
    let frustum = Frustum::from_view_projection(view_proj);
    for c in candidates {
        list.stats.objects += 1;
        let b = c.bounds;
        // A box we cannot bound (empty or non-finite: e.g. a skinned override not yet
        // computed) is kept, not culled: culling must never hide something visible.
        let known = !b.is_empty() && b.min.is_finite() && b.max.is_finite();
        if known && !frustum.intersects_aabb(&b) {
            list.stats.culled += 1;
            continue;
        }
        list.stats.drawn += 1;
        let center = if known { b.center() } else { c.origin };
        let item = Item {
            id: c.id,
            node: c.node,
            bounds: b,
            distance: eye.distance(center),
        };
        if matches!(c.blend, Blend::Opaque | Blend::Both) {
            list.opaque.push(item);
        }
        if matches!(c.blend, Blend::Blended | Blend::Both) {
            list.blended.push(item);
        }
    }
    list.opaque
        .sort_unstable_by(|a, b| a.distance.total_cmp(&b.distance).then_with(|| tie(a, b)));
    list.blended
        .sort_unstable_by(|a, b| b.distance.total_cmp(&a.distance).then_with(|| tie(a, b)));
}

fn tie(a: &Item, b: &Item) -> Ordering {
    a.id.cmp(&b.id).then(a.node.cmp(&b.node))
}

/// The box around `b`'s eight corners taken through the affine `m`.
pub fn transform_aabb(m: &Mat4, b: &Aabb) -> Aabb {
    if b.is_empty() {
        return Aabb::EMPTY;
    }
    (0..8).fold(Aabb::EMPTY, |acc, i| {
        let corner = Vec3::new(
            if i & 1 == 0 { b.min.x } else { b.max.x },
            if i & 2 == 0 { b.min.y } else { b.max.y },
            if i & 4 == 0 { b.min.z } else { b.max.z },
        );
        acc.including(m.transform_point3(corner))
    })
}

/// One object to draw this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Item {
    /// [`Drawable::id`].
    pub id: u32,
    /// [`Candidate::node`]: the node it belongs to.
    pub node: NodeId,
    /// World-space bounds used for the test.
    pub bounds: Aabb,
    /// Distance from the eye to the bounds' centre: the sort key.
    pub distance: f32,
}

/// Counts of what a frame drew. The draw list fills `objects`, `drawn` and `culled`; the
/// renderer adds the rest as it records its draws.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Objects offered for drawing (nodes with a drawable).
    pub objects: u32,
    /// Objects inside the view frustum.
    pub drawn: u32,
    /// Objects left out because their bounds lie outside the view frustum.
    pub culled: u32,
    /// Triangles submitted (each shell and fin counted).
    pub triangles: u64,
    /// Draw calls recorded, shadow maps included.
    pub draw_calls: u32,
    /// Vertices skinned (by the compute pass, or per draw on the 2002 path).
    pub skinned_vertices: u64,
    /// Shell layers drawn, summed over objects.
    pub shells: u32,
    /// Fin quads drawn.
    pub fins: u64,
    /// Fur strands drawn.
    pub strands: u64,
    /// The fur cast its shadows through the deep opacity map (false: through the shadow map's
    /// hashed casters, or not at all).
    pub deep_fur_shadows: bool,
}

/// What to draw this frame: opaque front to back, blended back to front.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DrawList {
    /// Opaque objects, front to back.
    pub opaque: Vec<Item>,
    /// Blended objects, back to front.
    pub blended: Vec<Item>,
    /// Object counts of this list; the renderer fills the rest.
    pub stats: FrameStats,
}

/// Six planes `(n, d)` with the inside where `n . p + d >= 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frustum {
    /// Left, right, bottom, top, near, far.
    pub planes: [Vec4; 6],
}

impl Frustum {
    /// Gribb & Hartmann, "Fast Extraction of Viewing Frustum Planes from the World-View-Projection
    /// Matrix" (2001), for WebGPU clip space. With rows r0..r3 of `m` and clip = m * p, the
    /// inside is -w <= x <= w, -w <= y <= w and 0 <= z <= w, so the planes are r3 ± r0,
    /// r3 ± r1, r2 (near: depth 0, not r3 + r2 as in OpenGL's -1..1) and r3 - r2 (far).
    /// Planes are normalised so that `n . p + d` is a distance (useful for sphere tests).
    pub fn from_view_projection(m: Mat4) -> Frustum {
        let (r0, r1, r2, r3) = (m.row(0), m.row(1), m.row(2), m.row(3));
        let planes = [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2].map(|p| {
            let len = p.truncate().length();
            if len > 0.0 { p / len } else { p }
        });
        Frustum { planes }
    }

    /// False only when `b` lies entirely outside one plane. Conservative: a box outside the
    /// frustum but across a corner (outside no single plane) is kept, which costs a draw, never
    /// a missing object.
    pub fn intersects_aabb(&self, b: &Aabb) -> bool {
        self.planes.iter().all(|p| {
            let n = p.truncate();
            // The corner furthest along n: if even it is outside, the whole box is.
            let far_corner = Vec3::select(n.cmpge(Vec3::ZERO), b.max, b.min);
            n.dot(far_corner) + p.w >= 0.0
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;

    fn cube(half: f32) -> Aabb {
        Aabb {
            min: Vec3::splat(-half),
            max: Vec3::splat(half),
        }
    }

    /// Eye at +10 z looking at the origin; near 0.1, far 100, 90 degree square view.
    fn camera() -> (Mat4, Vec3) {
        let cam = Camera {
            eye: Vec3::new(0.0, 0.0, 10.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: 90f32.to_radians(),
            near: 0.1,
            far: 100.0,
        };
        (cam.view_projection(1.0), cam.eye)
    }

    fn object(g: &mut SceneGraph, at: Vec3, id: u32, blend: Blend) -> NodeId {
        let n = g.add_node(None, Mat4::from_translation(at));
        g.set_drawable(
            n,
            Drawable {
                id,
                bounds: cube(0.5),
                blend,
            },
        );
        n
    }

    fn ids(items: &[Item]) -> Vec<u32> {
        items.iter().map(|i| i.id).collect()
    }

    #[test]
    fn objects_outside_the_frustum_are_culled_and_counted() {
        let mut g = SceneGraph::new();
        object(&mut g, Vec3::ZERO, 0, Blend::Opaque); // in view
        object(&mut g, Vec3::new(0.0, 0.0, 20.0), 1, Blend::Opaque); // behind the eye
        object(&mut g, Vec3::new(-50.0, 0.0, 0.0), 2, Blend::Opaque); // far left
        object(&mut g, Vec3::new(50.0, 0.0, 0.0), 3, Blend::Blended); // far right
        object(&mut g, Vec3::new(0.0, 50.0, 0.0), 4, Blend::Opaque); // far above
        object(&mut g, Vec3::new(0.0, 0.0, -200.0), 5, Blend::Opaque); // beyond far
        g.update();
        let (vp, eye) = camera();
        let list = g.visible(vp, eye);
        assert_eq!(ids(&list.opaque), vec![0]);
        assert!(list.blended.is_empty());
        assert_eq!(
            list.stats,
            FrameStats {
                objects: 6,
                drawn: 1,
                culled: 5,
                ..FrameStats::default()
            }
        );
    }

    #[test]
    fn objects_straddling_a_plane_are_kept() {
        // With a 90 degree view the right plane at the origin's depth (10 from the eye) is x = 10;
        // the far plane is z = -90; the near plane z = 9.9.
        let mut g = SceneGraph::new();
        object(&mut g, Vec3::new(10.0, 0.0, 0.0), 0, Blend::Opaque); // across the right plane
        object(&mut g, Vec3::new(0.0, 0.0, -90.0), 1, Blend::Opaque); // across the far plane
        object(&mut g, Vec3::new(0.0, 0.0, 10.0), 2, Blend::Opaque); // around the eye
        g.update();
        let (vp, eye) = camera();
        let list = g.visible(vp, eye);
        assert_eq!(list.stats.drawn, 3);
        assert_eq!(list.stats.culled, 0);
    }

    #[test]
    fn frustum_planes_match_the_camera() {
        let (vp, _) = camera();
        let f = Frustum::from_view_projection(vp);
        let near = f.planes[4];
        let far = f.planes[5];
        // Points just inside and outside near (z = 9.9) and far (z = -90).
        let side = |p: Vec4, z: f32| p.truncate().dot(Vec3::new(0.0, 0.0, z)) + p.w;
        assert!(side(near, 9.8) > 0.0 && side(near, 9.95) < 0.0);
        assert!(side(far, -89.0) > 0.0 && side(far, -91.0) < 0.0);
        assert!(
            (side(near, 9.8) - 0.1).abs() < 1e-3,
            "normalised to distances"
        );
    }

    #[test]
    fn children_move_with_their_parents() {
        let mut g = SceneGraph::new();
        let root = g.add_node(None, Mat4::from_translation(Vec3::new(1.0, 0.0, 0.0)));
        let arm = g.add_node(
            Some(root),
            Mat4::from_rotation_z(std::f32::consts::FRAC_PI_2),
        );
        let hand = g.add_node(Some(arm), Mat4::from_translation(Vec3::new(2.0, 0.0, 0.0)));
        g.set_drawable(
            hand,
            Drawable {
                id: 7,
                bounds: cube(0.5),
                blend: Blend::Opaque,
            },
        );
        g.update();
        // hand = T(1,0,0) * Rz(90) * T(2,0,0): the hand sits at (1, 2, 0).
        let p = g.world(hand).transform_point3(Vec3::ZERO);
        assert!(p.abs_diff_eq(Vec3::new(1.0, 2.0, 0.0), 1e-5), "{p}");
        let b = g.world_bounds(hand).unwrap();
        assert!(b.center().abs_diff_eq(Vec3::new(1.0, 2.0, 0.0), 1e-5));
        assert_eq!(g.children(root), &[arm]);
        assert_eq!(g.parent(hand), Some(arm));

        // Moving the root moves the hand after the next update.
        g.set_local(root, Mat4::from_translation(Vec3::new(0.0, 0.0, -5.0)));
        g.update();
        let p = g.world(hand).transform_point3(Vec3::ZERO);
        assert!(p.abs_diff_eq(Vec3::new(0.0, 2.0, -5.0), 1e-5), "{p}");
    }

    #[test]
    fn world_bounds_enclose_the_rotated_box() {
        let m = Mat4::from_rotation_y(std::f32::consts::FRAC_PI_4);
        let b = transform_aabb(&m, &cube(1.0));
        let r = 2f32.sqrt();
        assert!(b.max.abs_diff_eq(Vec3::new(r, 1.0, r), 1e-5), "{b:?}");
        assert!(b.min.abs_diff_eq(-Vec3::new(r, 1.0, r), 1e-5), "{b:?}");
    }

    #[test]
    fn bounds_override_is_used() {
        let mut g = SceneGraph::new();
        // The bind-pose box is far to the left (culled), but the posed character is in view.
        let n = object(&mut g, Vec3::new(-50.0, 0.0, 0.0), 0, Blend::Opaque);
        g.update();
        let (vp, eye) = camera();
        assert_eq!(g.visible(vp, eye).stats.culled, 1);

        g.set_world_bounds_override(n, Some(cube(1.0)));
        g.update();
        assert_eq!(g.world_bounds(n), Some(cube(1.0)));
        let list = g.visible(vp, eye);
        assert_eq!(list.stats.drawn, 1);
        assert!((list.opaque[0].distance - 10.0).abs() < 1e-5);

        g.set_world_bounds_override(n, None);
        g.update();
        assert_eq!(g.visible(vp, eye).stats.culled, 1);
    }

    #[test]
    fn opaque_sorts_front_to_back_and_blended_back_to_front() {
        let mut g = SceneGraph::new();
        // Distances from the eye (z = 10): opaque 2, 12, 5, 8 and 8 (a tie broken by id: 9
        // before 13); blended 30, 8, 5.
        for (id, z, blend) in [
            (10, 8.0, Blend::Opaque),
            (11, -2.0, Blend::Opaque),
            (12, 5.0, Blend::Opaque),
            (20, -20.0, Blend::Blended),
            (21, 2.0, Blend::Blended),
            (22, 5.0, Blend::Blended),
            (13, 2.0, Blend::Opaque),
            (9, 2.0, Blend::Opaque),
        ] {
            object(&mut g, Vec3::new(0.0, 0.0, z), id, blend);
        }
        g.update();
        let (vp, eye) = camera();
        let list = g.visible(vp, eye);
        assert_eq!(ids(&list.opaque), vec![10, 12, 9, 13, 11]);
        assert_eq!(ids(&list.blended), vec![20, 21, 22]);
        let d: Vec<f32> = list.opaque.iter().map(|i| i.distance).collect();
        assert_eq!(d, vec![2.0, 5.0, 8.0, 8.0, 12.0]);
        assert_eq!(list.stats.drawn, 8);
    }

    #[test]
    fn equal_distances_sort_by_id_whatever_the_insertion_order() {
        let (vp, eye) = camera();
        let build = |order: &[u32]| {
            let mut g = SceneGraph::new();
            for &id in order {
                // Four points mirrored about the view axis: exactly the same distance from the
                // eye in f32, so only the id can order them.
                let at = [
                    Vec3::new(3.0, 0.0, 0.0),
                    Vec3::new(-3.0, 0.0, 0.0),
                    Vec3::new(0.0, 3.0, 0.0),
                    Vec3::new(0.0, -3.0, 0.0),
                ][id as usize];
                object(&mut g, at, id, Blend::Blended);
            }
            g.update();
            g.visible(vp, eye)
        };
        let a = build(&[3, 1, 0, 2]);
        let b = build(&[0, 1, 2, 3]);
        assert_eq!(ids(&a.blended), vec![0, 1, 2, 3]);
        assert_eq!(ids(&a.blended), ids(&b.blended));
        // Same scene, same list, frame after frame.
        let mut g = SceneGraph::new();
        for id in 0..50u32 {
            let p = Vec3::new((id % 7) as f32 - 3.0, (id % 5) as f32 - 2.0, -(id as f32));
            let blend = if id % 3 == 0 {
                Blend::Blended
            } else {
                Blend::Opaque
            };
            object(&mut g, p, id, blend);
        }
        g.update();
        let first = g.visible(vp, eye);
        let mut again = DrawList::default();
        for _ in 0..3 {
            g.update();
            g.visible_into(vp, eye, &mut again);
            assert_eq!(first, again);
        }
    }

    #[test]
    fn a_deep_chain_updates_without_recursion() {
        let mut g = SceneGraph::new();
        let step = Mat4::from_translation(Vec3::X);
        let mut last = g.add_node(None, step);
        for _ in 1..10_000 {
            last = g.add_node(Some(last), step);
        }
        g.set_drawable(
            last,
            Drawable {
                id: 1,
                bounds: cube(0.5),
                blend: Blend::Opaque,
            },
        );
        g.update();
        assert_eq!(g.len(), 10_000);
        assert_eq!(
            g.world(last).w_axis.truncate(),
            Vec3::new(10_000.0, 0.0, 0.0)
        );
        let list = g.visible(Mat4::IDENTITY, Vec3::ZERO);
        assert_eq!(list.stats.objects, 1);
    }

    #[test]
    fn unbounded_drawables_are_kept() {
        let mut g = SceneGraph::new();
        let n = g.add_node(None, Mat4::IDENTITY);
        g.set_drawable(
            n,
            Drawable {
                id: 0,
                bounds: Aabb::EMPTY,
                blend: Blend::Blended,
            },
        );
        let hidden = g.add_node(None, Mat4::IDENTITY);
        g.update();
        let (vp, eye) = camera();
        let list = g.visible(vp, eye);
        assert_eq!(list.stats.drawn, 1);
        assert_eq!(
            list.stats.objects, 1,
            "nodes without drawables are not objects"
        );
        assert_eq!(g.world_bounds(hidden), None);
    }
}
