//! Tangent generation with MikkTSpace (the algorithm glTF 2.0 §3.7.2.1 asks for when a mesh
//! has a normal map but no TANGENT attribute), through the `bevy_mikktspace` crate.
//!
//! MikkTSpace works per face corner; pelage keeps one tangent per vertex and never splits or
//! reorders vertices, so a vertex shared by faces whose corners disagree takes the value of the
//! last corner written. Corners MikkTSpace cannot resolve (degenerate UVs) get (1, 0, 0, 1).

use glam::{Vec3, Vec4};

use crate::mesh::Mesh;

/// Why tangents could not be generated.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum TangentError {
    /// The mesh lacks the named attribute.
    #[error("tangent generation needs {0}")]
    Missing(&'static str),
    /// The mesh is invalid.
    #[error(transparent)]
    Mesh(#[from] crate::mesh::MeshError),
}

struct Geometry<'a> {
    mesh: &'a Mesh,
    out: Vec<Vec4>,
}

impl Geometry<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.mesh.indices[face * 3 + vert] as usize
    }
}

impl bevy_mikktspace::Geometry for Geometry<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.indices.len() / 3
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.vertex(face, vert)].to_array()
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.normals[self.vertex(face, vert)].to_array()
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.mesh.uvs[self.vertex(face, vert)].to_array()
    }
    fn set_tangent(&mut self, ts: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
        let v = self.vertex(face, vert);
        self.out[v] = match ts {
            Some(ts) => Vec4::from_array(ts.tangent_encoded()),
            None => Vec4::new(1.0, 0.0, 0.0, 1.0),
        };
    }
}

/// Fills `mesh.tangents` with MikkTSpace tangents (xyz unit tangent, w = handedness +-1).
/// Needs valid indices, normals and UVs; vertices in no triangle get (1, 0, 0, 1).
pub fn generate_tangents(mesh: &mut Mesh) -> Result<(), TangentError> {
    mesh.validate()?;
    let n = mesh.positions.len();
    if mesh.normals.len() != n || n == 0 {
        return Err(TangentError::Missing("normals"));
    }
    if mesh.uvs.len() != n {
        return Err(TangentError::Missing("texture coordinates"));
    }
    let mut g = Geometry {
        mesh,
        out: vec![Vec4::new(1.0, 0.0, 0.0, 1.0); n],
    };
    // The error type has no variants: generation cannot fail once the inputs are valid.
    let _ = bevy_mikktspace::generate_tangents(&mut g);
    let out = g.out;
    mesh.tangents = out
        .into_iter()
        .map(|t| {
            let xyz: Vec3 = t.truncate();
            if xyz.is_finite() && xyz.length_squared() > 0.0 {
                t
            } else {
                Vec4::new(1.0, 0.0, 0.0, 1.0)
            }
        })
        .collect();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    #[test]
    fn flat_quad_tangents_follow_u() {
        let mut m = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
            normals: vec![Vec3::Z; 4],
            uvs: vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y],
            indices: vec![0, 1, 2, 0, 2, 3],
            ..Default::default()
        };
        generate_tangents(&mut m).unwrap();
        for t in &m.tangents {
            assert!((t.truncate() - Vec3::X).length() < 1e-5, "{t}");
            assert_eq!(t.w.abs(), 1.0);
        }
        m.uvs.clear();
        assert_eq!(
            generate_tangents(&mut m),
            Err(TangentError::Missing("texture coordinates"))
        );
    }
}
