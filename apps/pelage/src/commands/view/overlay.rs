//! Line overlays of the viewer, as world-space line lists for pelage-render's LinePass: the
//! hairs of one fur tile (the designer's live preview, beside the character), the posed
//! mesh's wireframe and the skeleton.

use glam::{Mat4, Vec3, Vec4};
use pelage_core::fur::{FurParams, Hairs};
use pelage_core::mesh::Aabb;
use pelage_core::model::{Model, PoseMatrices};
use pelage_render::LineVertex;
use std::collections::HashSet;

/// Most hairs drawn in the tile preview (evenly picked), so the lines stay readable and cheap.
pub const MAX_PREVIEW_HAIRS: usize = 1500;

/// Where the tile preview stands: the patch's corner on the ground and its side in world units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreviewPlacement {
    pub corner: Vec3,
    pub side: f32,
}

impl PreviewPlacement {
    /// To the right of `bounds` (+X), on its floor, a third of its diagonal wide.
    pub fn beside(bounds: &Aabb) -> PreviewPlacement {
        let d = bounds.diagonal().max(1e-4);
        let side = d * 0.33;
        PreviewPlacement {
            corner: Vec3::new(
                bounds.max.x + d * 0.12,
                bounds.min.y,
                bounds.center().z - side * 0.5,
            ),
            side,
        }
    }
}

/// `bounds` widened to take in the tile preview beside it (for framing the camera).
pub fn with_preview(bounds: &Aabb) -> Aabb {
    let at = PreviewPlacement::beside(bounds);
    bounds.union(Aabb {
        min: at.corner,
        max: at.corner + Vec3::new(at.side, at.side * 0.5, at.side),
    })
}

/// The hairs rooted in a square window of the tile, in true proportions: the window is a few
/// shell heights wide (the whole tile when the fur is tall), tile x/y on world X/Z and height
/// on +Y. Hairs are coloured from `root_color` to `tip_color`; the window's floor and the top
/// shell are outlined.
pub fn hair_lines(hairs: &Hairs, params: &FurParams, at: PreviewPlacement) -> Vec<LineVertex> {
    let window = (params.shell_height * 4.0).clamp(0.02, 1.0);
    let lo = 0.5 - window * 0.5;
    let scale = at.side / window;
    let to_world = |p: Vec3| {
        // Tile space: z = 1 is the top shell, shell_height tile widths up.
        let iso = hairs.to_isotropic(p);
        at.corner + Vec3::new(iso.x - lo, iso.z, iso.y - lo) * scale
    };
    let inside = |p: Vec3| (lo..=lo + window).contains(&p.x) && (lo..=lo + window).contains(&p.y);
    let chosen: Vec<usize> = (0..hairs.len())
        .filter(|&i| hairs.hair(i).0.first().is_some_and(|r| inside(*r)))
        .collect();
    let step = chosen.len().div_ceil(MAX_PREVIEW_HAIRS).max(1);
    let root = Vec3::from(params.root_color).extend(1.0);
    let tip = Vec3::from(params.tip_color).extend(1.0);
    let mut out = Vec::new();
    for &i in chosen.iter().step_by(step) {
        let (points, _) = hairs.hair(i);
        let n = points.len().saturating_sub(1).max(1) as f32;
        for (k, w) in points.windows(2).enumerate() {
            out.push(LineVertex::new(
                to_world(w[0]),
                root.lerp(tip, k as f32 / n),
            ));
            out.push(LineVertex::new(
                to_world(w[1]),
                root.lerp(tip, (k + 1) as f32 / n),
            ));
        }
    }
    let floor = Vec4::new(0.5, 0.5, 0.55, 1.0);
    let top = Vec4::new(0.35, 0.55, 0.8, 0.6);
    square(&mut out, at.corner, at.side, floor);
    square(
        &mut out,
        at.corner + Vec3::Y * params.shell_height * scale,
        at.side,
        top,
    );
    out
}

/// A square in the XZ plane from `corner`, `side` long.
fn square(out: &mut Vec<LineVertex>, corner: Vec3, side: f32, color: Vec4) {
    let c = [
        corner,
        corner + Vec3::X * side,
        corner + Vec3::new(side, 0.0, side),
        corner + Vec3::Z * side,
    ];
    for (k, a) in c.iter().enumerate() {
        out.push(LineVertex::new(*a, color));
        out.push(LineVertex::new(c[(k + 1) % 4], color));
    }
}

/// Each drawn primitive's unique edges (vertex index pairs), computed once per model.
#[derive(Debug, Default)]
pub struct EdgeLists {
    /// (node, primitive, edges)
    parts: Vec<(usize, usize, Vec<[u32; 2]>)>,
}

impl EdgeLists {
    pub fn new(model: &Model) -> EdgeLists {
        let mut parts = Vec::new();
        for node in model.drawn_nodes() {
            let Some(mesh) = model.hierarchy.nodes()[node].mesh else {
                continue;
            };
            for (pi, p) in model.meshes[mesh].primitives.iter().enumerate() {
                let mut seen = HashSet::new();
                let mut edges = Vec::new();
                for t in p.mesh.indices.chunks_exact(3) {
                    for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                        let e = [a.min(b), a.max(b)];
                        if seen.insert(e) {
                            edges.push(e);
                        }
                    }
                }
                parts.push((node, pi, edges));
            }
        }
        EdgeLists { parts }
    }

    pub fn edge_count(&self) -> usize {
        self.parts.iter().map(|p| p.2.len()).sum()
    }
}

/// The posed mesh's edges (CPU skinning of `matrices`), appended to `out`.
pub fn wireframe(
    model: &Model,
    edges: &EdgeLists,
    matrices: &PoseMatrices,
    color: Vec4,
    out: &mut Vec<LineVertex>,
) {
    let mut node_cache: Option<(usize, Vec<pelage_core::skinning::SkinnedVertices>)> = None;
    for (node, primitive, list) in &edges.parts {
        if node_cache.as_ref().is_none_or(|(n, _)| n != node) {
            node_cache = Some((*node, model.pose_node(*node, matrices)));
        }
        let Some((_, posed)) = &node_cache else {
            continue;
        };
        let Some(v) = posed.get(*primitive) else {
            continue;
        };
        for [a, b] in list {
            if let (Some(pa), Some(pb)) =
                (v.positions.get(*a as usize), v.positions.get(*b as usize))
            {
                out.push(LineVertex::new(*pa, color));
                out.push(LineVertex::new(*pb, color));
            }
        }
    }
}

/// A line from each joint to its parent joint (world positions of `matrices`), drawn over
/// everything, appended to `out`; returns the number of bones.
pub fn skeleton(model: &Model, matrices: &PoseMatrices, out: &mut Vec<LineVertex>) -> usize {
    let mut bones = 0;
    let origin = |m: &Mat4| m.transform_point3(Vec3::ZERO);
    for skin in &model.skins {
        let joints: HashSet<usize> = skin.joints.iter().copied().collect();
        for &j in &skin.joints {
            let Some(parent) = model.hierarchy.parent(j).filter(|p| joints.contains(p)) else {
                continue;
            };
            let (Some(a), Some(b)) = (matrices.world.get(j), matrices.world.get(parent)) else {
                continue;
            };
            out.push(LineVertex::on_top(
                origin(b),
                Vec4::new(1.0, 0.85, 0.2, 1.0),
            ));
            out.push(LineVertex::on_top(
                origin(a),
                Vec4::new(1.0, 0.35, 0.1, 1.0),
            ));
            bones += 1;
        }
    }
    bones
}

#[cfg(test)]
mod tests {
    use super::*;
    use pelage_core::creature::{self, CreatureParams};

    #[test]
    fn hair_lines_stand_on_the_patch_and_are_coloured_root_to_tip() {
        let params = FurParams {
            density: 3000,
            ..FurParams::default()
        };
        let hairs = pelage_core::fur::hairs::generate(&params);
        let at = PreviewPlacement {
            corner: Vec3::new(10.0, 0.0, 0.0),
            side: 2.0,
        };
        let lines = hair_lines(&hairs, &params, at);
        // 8 outline lines plus hair segments, each a pair.
        assert!(lines.len() > 16 && lines.len().is_multiple_of(2));
        let root = lines[0];
        assert!((Vec3::from(root.position).y - 0.0).abs() < 1e-4, "{root:?}");
        assert_eq!(&root.color[..3], &params.root_color[..]);
        for v in &lines {
            let p = Vec3::from(v.position);
            // Hairs may lean past the window a little; never far from it.
            assert!(p.x > 9.0 && p.x < 13.0 && p.y >= -1e-4 && p.y < 3.0, "{p}");
        }
        let hair_vertices = lines.len() - 16;
        assert!(hair_vertices / (2 * params.segments as usize) <= MAX_PREVIEW_HAIRS);
    }

    #[test]
    fn wireframe_and_skeleton_of_the_creature() {
        let model = creature::build(&CreatureParams {
            detail: 0.4,
            ..Default::default()
        })
        .unwrap();
        let m = model.evaluate(&model.pose(Some(0), 0.3));
        let edges = EdgeLists::new(&model);
        let mut out = Vec::new();
        wireframe(&model, &edges, &m, Vec4::ONE, &mut out);
        assert_eq!(out.len(), 2 * edges.edge_count());
        // A closed triangle mesh has 3/2 as many edges as triangles.
        let tris = model.triangle_count();
        assert!(
            edges.edge_count() * 2 >= tris * 3 - 10,
            "{} {tris}",
            edges.edge_count()
        );
        let mut bones = Vec::new();
        let n = skeleton(&model, &m, &mut bones);
        assert!(n >= 20, "{n} bones");
        assert!(bones.iter().all(|v| v.on_top == 1));
    }
}
