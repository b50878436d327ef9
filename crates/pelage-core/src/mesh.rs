//! Indexed triangle meshes as plain CPU data: the one vertex layout every part of pelage shares.
//!
//! A [`Mesh`] keeps each attribute in its own array (structure of arrays), as glTF stores them;
//! the renderer interleaves or packs them as its passes need. Optional attributes are empty
//! vectors rather than `Option`s so that code can test `is_empty()` and index uniformly.

use glam::{Vec2, Vec3, Vec4};

/// Axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Smallest corner.
    pub min: Vec3,
    /// Largest corner.
    pub max: Vec3,
}

impl Aabb {
    /// The empty box: `min` at +inf, `max` at -inf, so that any point extends it.
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::INFINITY,
        max: Vec3::NEG_INFINITY,
    };

    /// Box around `points`; [`Aabb::EMPTY`] for no points.
    pub fn from_points<'a>(points: impl IntoIterator<Item = &'a Vec3>) -> Aabb {
        points.into_iter().fold(Aabb::EMPTY, |b, p| b.including(*p))
    }

    /// This box grown to contain `p`.
    pub fn including(self, p: Vec3) -> Aabb {
        Aabb {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// The smallest box containing both.
    pub fn union(self, other: Aabb) -> Aabb {
        Aabb {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// True when the box contains no point (`min` exceeds `max` on some axis), as [`Aabb::EMPTY`].
    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    /// True when `p` lies inside or on the box.
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// The middle of the box.
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// Length of the diagonal (0 for an empty box).
    pub fn diagonal(&self) -> f32 {
        if self.is_empty() {
            0.0
        } else {
            (self.max - self.min).length()
        }
    }
}

/// An indexed triangle list with per-vertex attributes.
///
/// Invariants (checked by [`Mesh::validate`]): every non-empty attribute has one entry per
/// position; `indices.len()` is a multiple of 3 and every index is below the vertex count.
/// Tangents are glTF-style: xyz the tangent, w = +-1 the handedness of the bitangent
/// (B = w * N x T).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions in the mesh's local space; their count is the vertex count.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals (empty when absent; see [`Mesh::compute_normals`]).
    pub normals: Vec<Vec3>,
    /// Vertex tangents, xyz and handedness w (empty when absent).
    pub tangents: Vec<Vec4>,
    /// Texture coordinates, set 0 (empty when absent).
    pub uvs: Vec<Vec2>,
    /// Texture coordinates, set 1 (empty when absent): a second UV set, such as one made for
    /// the groom where set 0 mirrors or overlaps islands ([`crate::groom::Groom::tex_coord`]).
    pub uvs1: Vec<Vec2>,
    /// Linear RGBA vertex colours (empty when absent).
    pub colors: Vec<Vec4>,
    /// Joint indices into the skin's joint list, four per vertex (empty when unskinned).
    pub joints: Vec<[u16; 4]>,
    /// Weights matching `joints`, summing to 1 per vertex.
    pub weights: Vec<[f32; 4]>,
    /// Triangle list: three vertex indices per triangle.
    pub indices: Vec<u32>,
}

/// What is wrong with a mesh that breaks its invariants.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum MeshError {
    /// A non-empty attribute has a different count from the positions.
    #[error("attribute {attribute} has {actual} entries, expected {expected} (one per position)")]
    AttributeCount {
        /// The attribute's name ("normals", "uvs", ...).
        attribute: &'static str,
        /// The vertex count.
        expected: usize,
        /// The attribute's count.
        actual: usize,
    },
    /// The index count (carried) is not a multiple of 3.
    #[error("index count {0} is not a multiple of 3")]
    IndexCount(usize),
    /// An index is not below the vertex count.
    #[error("index {index} at position {at} is out of range (vertex count {vertex_count})")]
    IndexOutOfRange {
        /// Its position in [`Mesh::indices`].
        at: usize,
        /// The index.
        index: u32,
        /// The vertex count.
        vertex_count: usize,
    },
    /// A position has a NaN or infinite component.
    #[error("vertex {vertex} has a non-finite position")]
    NonFinite {
        /// The first such vertex.
        vertex: usize,
    },
}

impl Mesh {
    /// Number of vertices (positions).
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles (`indices.len() / 3`).
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Box around the positions, in the mesh's local space.
    pub fn bounds(&self) -> Aabb {
        Aabb::from_points(&self.positions)
    }

    /// Mean length of the triangles' edges (each triangle's three counted; 0 without
    /// triangles).
    pub fn mean_edge_length(&self) -> f32 {
        let p = |i: u32| self.positions.get(i as usize).copied().unwrap_or_default();
        let (mut sum, mut n) = (0.0f64, 0usize);
        for [a, b, c] in self.triangles() {
            let (a, b, c) = (p(a), p(b), p(c));
            sum += f64::from(a.distance(b) + b.distance(c) + c.distance(a));
            n += 3;
        }
        if n == 0 { 0.0 } else { (sum / n as f64) as f32 }
    }

    /// Area of triangle `[a, b, c]` (indices into the positions).
    pub fn triangle_area(&self, [a, b, c]: [u32; 3]) -> f32 {
        let p = |i: u32| self.positions[i as usize];
        0.5 * (p(b) - p(a)).cross(p(c) - p(a)).length()
    }

    /// Total area of the triangles.
    pub fn area(&self) -> f32 {
        self.triangles().map(|t| self.triangle_area(t)).sum()
    }

    /// The texture coordinates of UV set `set` (0 or 1; empty for any other set or when the
    /// mesh has none).
    pub fn uv_set(&self, set: u32) -> &[Vec2] {
        match set {
            0 => &self.uvs,
            1 => &self.uvs1,
            _ => &[],
        }
    }

    /// Iterator over triangles as index triples.
    pub fn triangles(&self) -> impl Iterator<Item = [u32; 3]> + '_ {
        self.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]])
    }

    /// Checks the invariants listed on [`Mesh`].
    pub fn validate(&self) -> Result<(), MeshError> {
        let n = self.positions.len();
        let check = |attribute: &'static str, actual: usize| {
            if actual != 0 && actual != n {
                Err(MeshError::AttributeCount {
                    attribute,
                    expected: n,
                    actual,
                })
            } else {
                Ok(())
            }
        };
        check("normals", self.normals.len())?;
        check("tangents", self.tangents.len())?;
        check("uvs", self.uvs.len())?;
        check("uvs1", self.uvs1.len())?;
        check("colors", self.colors.len())?;
        check("joints", self.joints.len())?;
        check("weights", self.weights.len())?;
        if !self.indices.len().is_multiple_of(3) {
            return Err(MeshError::IndexCount(self.indices.len()));
        }
        if let Some((at, &index)) = self
            .indices
            .iter()
            .enumerate()
            .find(|(_, i)| **i as usize >= n)
        {
            return Err(MeshError::IndexOutOfRange {
                at,
                index,
                vertex_count: n,
            });
        }
        if let Some(vertex) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NonFinite { vertex });
        }
        Ok(())
    }

    /// Smooth vertex normals: the area-weighted sum of adjacent face normals (the cross product
    /// of two edges is twice the face area times its normal, so summing it weights by area).
    /// Vertices touched by no non-degenerate face get +Y.
    pub fn compute_normals(&mut self) {
        let mut acc = vec![Vec3::ZERO; self.positions.len()];
        for [a, b, c] in self.triangles() {
            let (pa, pb, pc) = (
                self.positions[a as usize],
                self.positions[b as usize],
                self.positions[c as usize],
            );
            let n = (pb - pa).cross(pc - pa);
            acc[a as usize] += n;
            acc[b as usize] += n;
            acc[c as usize] += n;
        }
        self.normals = acc
            .into_iter()
            .map(|n| n.try_normalize().unwrap_or(Vec3::Y))
            .collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> Mesh {
        Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, -1.0), Vec3::NEG_Z],
            indices: vec![0, 1, 2, 0, 2, 3],
            ..Default::default()
        }
    }

    #[test]
    fn mean_edge_length_of_a_unit_quad() {
        // Two triangles, each with two unit sides and the diagonal.
        let expect = (2.0 + 2f32.sqrt()) / 3.0;
        assert!((quad().mean_edge_length() - expect).abs() < 1e-6);
        assert_eq!(Mesh::default().mean_edge_length(), 0.0);
    }

    #[test]
    fn normals_of_a_flat_quad_point_up() {
        let mut m = quad();
        m.compute_normals();
        for n in &m.normals {
            assert!((*n - Vec3::Y).length() < 1e-6, "{n}");
        }
    }

    #[test]
    fn validate_catches_bad_indices_and_counts() {
        let mut m = quad();
        assert_eq!(m.validate(), Ok(()));
        m.indices.push(9);
        assert_eq!(m.validate(), Err(MeshError::IndexCount(7)));
        m.indices.extend([0, 1]);
        assert!(matches!(
            m.validate(),
            Err(MeshError::IndexOutOfRange { index: 9, .. })
        ));
        let mut m = quad();
        m.uvs = vec![Vec2::ZERO];
        assert!(matches!(
            m.validate(),
            Err(MeshError::AttributeCount {
                attribute: "uvs",
                ..
            })
        ));
    }

    #[test]
    fn bounds_and_diagonal() {
        let b = quad().bounds();
        assert_eq!(b.min, Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(b.max, Vec3::new(1.0, 0.0, 0.0));
        assert!((b.diagonal() - 2f32.sqrt()).abs() < 1e-6);
        assert!(Aabb::EMPTY.is_empty());
        assert_eq!(Aabb::EMPTY.diagonal(), 0.0);
    }
}
