//! Fin edges: every geometric edge of a mesh with the faces on either side, found once on the
//! CPU from welded positions.
//!
//! Welding matters: a UV seam duplicates vertices, and without welding each side of the seam
//! would look like a boundary edge and grow a fin inside the surface. Vertices are welded when
//! their positions are equal after quantising to 1e-6 of the mesh's bounding-box diagonal.

use crate::mesh::Mesh;
use std::collections::HashMap;

/// One fin: an edge (`v0`, `v1`, vertex indices of the first face in its winding order) and
/// the vertex opposite the edge in each adjacent face. For a boundary edge `o1` is
/// [`FinEdge::NONE`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FinEdge {
    /// First vertex of the edge.
    pub v0: u32,
    /// Second vertex of the edge.
    pub v1: u32,
    /// Third vertex of the first face: (v0, v1, o0) winds like that face.
    pub o0: u32,
    /// Third vertex of the second face, in which the edge runs v1 -> v0; NONE on a boundary.
    pub o1: u32,
}

impl FinEdge {
    /// Marks a missing opposite vertex (`o1` of a boundary edge).
    pub const NONE: u32 = u32::MAX;

    /// True when the edge has only one adjacent face.
    pub fn is_boundary(&self) -> bool {
        self.o1 == Self::NONE
    }
}

/// Welded vertex ids: `weld[i]` is the smallest index with the same (quantised) position.
pub fn weld(mesh: &Mesh) -> Vec<u32> {
    let scale = mesh.bounds().diagonal().max(f32::MIN_POSITIVE) * 1e-6;
    let mut first: HashMap<[i64; 3], u32> = HashMap::with_capacity(mesh.vertex_count());
    mesh.positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let key = (*p / scale).round().as_i64vec3().to_array();
            *first.entry(key).or_insert(i as u32)
        })
        .collect()
}

/// All fin edges of `mesh`: interior edges (two faces) and boundary edges (one face). An edge
/// shared by more than two faces (non-manifold) yields one fin per pair of faces met in order.
/// Degenerate triangles (two corners welded together) are skipped.
pub fn fin_edges(mesh: &Mesh) -> Vec<FinEdge> {
    let weld = weld(mesh);
    // Key: welded (low, high). Value: index into `edges` of a fin still waiting for its second
    // face.
    let mut open: HashMap<(u32, u32), usize> = HashMap::with_capacity(mesh.indices.len());
    let mut edges: Vec<FinEdge> = Vec::with_capacity(mesh.indices.len() / 2);
    for [a, b, c] in mesh.triangles() {
        let (wa, wb, wc) = (weld[a as usize], weld[b as usize], weld[c as usize]);
        if wa == wb || wb == wc || wa == wc {
            continue;
        }
        for (v0, v1, o, w0, w1) in [(a, b, c, wa, wb), (b, c, a, wb, wc), (c, a, b, wc, wa)] {
            let key = (w0.min(w1), w0.max(w1));
            match open.remove(&key) {
                Some(i) => edges[i].o1 = o,
                None => {
                    open.insert(key, edges.len());
                    edges.push(FinEdge {
                        v0,
                        v1,
                        o0: o,
                        o1: FinEdge::NONE,
                    });
                }
            }
        }
    }
    edges
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::procedural::{cube, uv_sphere};

    #[test]
    fn a_closed_cube_has_only_interior_edges_across_its_split_faces() {
        // 24 vertices (faces do not share vertices), 12 triangles: 18 geometric edges
        // (12 cube edges + 6 face diagonals), none a boundary once welded.
        let edges = fin_edges(&cube(1.0));
        assert_eq!(edges.len(), 18);
        assert!(edges.iter().all(|e| !e.is_boundary()));
    }

    #[test]
    fn the_sphere_uv_seam_makes_no_boundary() {
        let m = uv_sphere(1.0, 16, 8);
        let edges = fin_edges(&m);
        assert_eq!(edges.iter().filter(|e| e.is_boundary()).count(), 0);
        // Euler: closed genus-0 mesh, V - E + F = 2 over welded vertices.
        let mut welded = weld(&m);
        welded.sort();
        welded.dedup();
        let f = m.triangle_count() as i64;
        let v = welded.len() as i64;
        assert_eq!(v - edges.len() as i64 + f, 2);
    }

    #[test]
    fn an_open_quad_has_four_boundary_edges_and_a_shared_diagonal() {
        let m = Mesh {
            positions: vec![
                glam::Vec3::ZERO,
                glam::Vec3::X,
                glam::Vec3::new(1.0, 0.0, -1.0),
                glam::Vec3::NEG_Z,
            ],
            indices: vec![0, 1, 2, 0, 2, 3],
            ..Default::default()
        };
        let edges = fin_edges(&m);
        assert_eq!(edges.len(), 5);
        assert_eq!(edges.iter().filter(|e| e.is_boundary()).count(), 4);
        let diagonal = edges.iter().find(|e| !e.is_boundary()).unwrap();
        // First face (0,1,2) holds the diagonal as 2 -> 0 with 1 opposite; the second has 3.
        assert_eq!(
            (diagonal.v0, diagonal.v1, diagonal.o0, diagonal.o1),
            (2, 0, 1, 3)
        );
    }
}

/// Normals smoothed across welded vertices: each vertex gets the area-weighted mean of the face
/// normals around its position, whatever seams or flat-shading splits the mesh has. Shells are
/// pushed out along these, so that a flat-shaded or UV-split mesh does not crack open between
/// faces. Welded vertices whose faces cancel (or have none) keep their own normal.
pub fn welded_normals(mesh: &Mesh) -> Vec<glam::Vec3> {
    let weld = weld(mesh);
    let mut acc = vec![glam::Vec3::ZERO; mesh.vertex_count()];
    for [a, b, c] in mesh.triangles() {
        let (pa, pb, pc) = (
            mesh.positions[a as usize],
            mesh.positions[b as usize],
            mesh.positions[c as usize],
        );
        let n = (pb - pa).cross(pc - pa);
        for v in [a, b, c] {
            acc[weld[v as usize] as usize] += n;
        }
    }
    (0..mesh.vertex_count())
        .map(|i| {
            acc[weld[i] as usize]
                .try_normalize()
                .or_else(|| mesh.normals.get(i).copied())
                .unwrap_or(glam::Vec3::Y)
        })
        .collect()
}

#[cfg(test)]
mod smooth_tests {
    use super::*;

    #[test]
    fn a_cube_gets_corner_normals_along_the_diagonals() {
        let m = crate::procedural::cube(2.0);
        for (p, n) in m.positions.iter().zip(welded_normals(&m)) {
            // Each corner's six triangles (two per face, the diagonal split unevenly) average
            // to a vector in the corner's octant, pointing outward.
            assert!(n.dot(p.normalize()) > 0.8, "{p} {n}");
        }
    }
}
