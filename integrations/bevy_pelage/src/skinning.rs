//! The fur's skinning from Bevy's skeleton: Bevy skins in its vertex shader and keeps no buffer
//! of skinned positions, so the fur rebuilds the joint matrices from the entity's
//! [`SkinnedMesh`](bevy::mesh::skinning::SkinnedMesh) (its joints' global transforms times the
//! inverse bind matrices, glTF's jointMatrix with the mesh node's own transform left out: pelage
//! skins into world space) and runs pelage's compute skinning into the fur's vertex buffer.
//!
//! Bevy 0.20 uses glam 0.33 and pelage glam 0.34: matrices cross as column arrays.

use bevy::math::Mat4 as BevyMat4;
use glam::{Mat4, Vec2, Vec3, Vec4};
use pelage_core::mesh::Mesh;

/// A Bevy matrix as pelage's.
pub fn mat4(m: &BevyMat4) -> Mat4 {
    Mat4::from_cols_array(&m.to_cols_array())
}

/// The joint matrices of a skin whose joints stand at `joint_globals` (world), bound by
/// `inverse_bindposes`: `J_j = jointWorld_j * inverseBind_j`, so that skinned vertices come out
/// in world space. Joints past the shorter list are left out.
pub fn joint_matrices(joint_globals: &[Mat4], inverse_bindposes: &[Mat4]) -> Vec<Mat4> {
    (joint_globals.iter().zip(inverse_bindposes))
        .map(|(g, ibm)| *g * *ibm)
        .collect()
}

/// Skins `mesh` by `joints` on the CPU, as pelage's compute skinning does (the four weighted
/// joint matrices summed, positions and normals), for tests and for checks of the pose.
pub fn skin_positions(mesh: &Mesh, joints: &[Mat4]) -> Vec<Vec3> {
    (0..mesh.vertex_count())
        .map(|i| {
            let p = mesh.positions[i].extend(1.0);
            let (j, w) = (mesh.joints.get(i), mesh.weights.get(i));
            match (j, w) {
                (Some(j), Some(w)) => {
                    let mut m = Mat4::ZERO;
                    for k in 0..4 {
                        if let Some(joint) = joints.get(j[k] as usize) {
                            m += *joint * w[k];
                        }
                    }
                    (m * p).truncate()
                }
                _ => p.truncate(),
            }
        })
        .collect()
}

/// The centre of the box round a sample of `mesh`'s vertices skinned by `joints` (every 16th
/// vertex): where the fur's distance from the eye is measured for its level of detail.
pub fn skin_positions_centre(mesh: &Mesh, joints: &[Mat4]) -> Vec3 {
    let sample = Mesh {
        positions: mesh.positions.iter().step_by(16).copied().collect(),
        joints: mesh.joints.iter().step_by(16).copied().collect(),
        weights: mesh.weights.iter().step_by(16).copied().collect(),
        ..Default::default()
    };
    pelage_core::mesh::Aabb::from_points(&skin_positions(&sample, joints)).center()
}

/// Why a Bevy mesh cannot carry fur.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// No POSITION attribute, or not three floats.
    #[error("the mesh has no positions (Float32x3)")]
    NoPositions,
    /// No NORMAL attribute (the fur grows along the normals).
    #[error("the mesh has no normals (Float32x3): the fur grows along them")]
    NoNormals,
    /// Not a triangle list.
    #[error("the mesh is not a triangle list")]
    NotTriangles,
    /// An attribute of another length than the positions, or broken indices.
    #[error("the mesh is malformed: {0}")]
    Malformed(String),
}

/// The Bevy mesh as pelage's (positions, normals, the tangents it has, UV sets 0 and 1, colours,
/// joints, weights, triangles). No tangents are made here: the fur's hair direction follows
/// tangents where a mesh has them, so a mesh gets them as pelage's importer gives them (see
/// the plugin's preparation: only under a normal-mapped material, glTF's rule).
pub fn pelage_mesh(m: &bevy::mesh::Mesh) -> Result<Mesh, MeshError> {
    use bevy::mesh::{Indices, PrimitiveTopology, VertexAttributeValues as V};
    if m.primitive_topology() != PrimitiveTopology::TriangleList {
        return Err(MeshError::NotTriangles);
    }
    let f3 = |a| match m.attribute(a) {
        Some(V::Float32x3(v)) => Some(v.iter().map(|p| Vec3::from_array(*p)).collect::<Vec<_>>()),
        _ => None,
    };
    let f2 = |a| match m.attribute(a) {
        Some(V::Float32x2(v)) => v.iter().map(|p| Vec2::from_array(*p)).collect::<Vec<_>>(),
        _ => Vec::new(),
    };
    let f4 = |a| match m.attribute(a) {
        Some(V::Float32x4(v)) => v.iter().map(|p| Vec4::from_array(*p)).collect::<Vec<_>>(),
        _ => Vec::new(),
    };
    let positions = f3(bevy::mesh::Mesh::ATTRIBUTE_POSITION).ok_or(MeshError::NoPositions)?;
    let normals = f3(bevy::mesh::Mesh::ATTRIBUTE_NORMAL).ok_or(MeshError::NoNormals)?;
    let joints = match m.attribute(bevy::mesh::Mesh::ATTRIBUTE_JOINT_INDEX) {
        Some(V::Uint16x4(v)) => v.clone(),
        _ => Vec::new(),
    };
    let weights = match m.attribute(bevy::mesh::Mesh::ATTRIBUTE_JOINT_WEIGHT) {
        Some(V::Float32x4(v)) => v.clone(),
        _ => Vec::new(),
    };
    let indices: Vec<u32> = match m.indices() {
        Some(Indices::U16(i)) => i.iter().map(|&x| u32::from(x)).collect(),
        Some(Indices::U32(i)) => i.clone(),
        None => (0..positions.len() as u32).collect(),
    };
    let mesh = Mesh {
        positions,
        normals,
        tangents: f4(bevy::mesh::Mesh::ATTRIBUTE_TANGENT),
        uvs: f2(bevy::mesh::Mesh::ATTRIBUTE_UV_0),
        uvs1: f2(bevy::mesh::Mesh::ATTRIBUTE_UV_1),
        colors: f4(bevy::mesh::Mesh::ATTRIBUTE_COLOR),
        joints,
        weights,
        indices,
    };
    mesh.validate()
        .map_err(|e| MeshError::Malformed(e.to_string()))?;
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn world_joint_matrices_skin_a_bound_vertex_to_where_its_joint_moved() {
        // One joint bound at x = 1 (inverse bind: translate -1), now at x = 3 and turned 90
        // degrees about y: a vertex at the joint follows it exactly.
        let bind = Mat4::from_translation(Vec3::X);
        let now = Mat4::from_translation(Vec3::new(3.0, 0.0, 0.0))
            * Mat4::from_rotation_y(std::f32::consts::FRAC_PI_2);
        let j = joint_matrices(&[now], &[bind.inverse()]);
        let mesh = Mesh {
            positions: vec![Vec3::X, Vec3::new(2.0, 0.0, 0.0)],
            normals: vec![Vec3::Y; 2],
            joints: vec![[0, 0, 0, 0]; 2],
            weights: vec![[1.0, 0.0, 0.0, 0.0]; 2],
            ..Default::default()
        };
        let p = skin_positions(&mesh, &j);
        assert!(p[0].distance(Vec3::new(3.0, 0.0, 0.0)) < 1e-6, "{}", p[0]);
        // One unit along the bone's x, turned to -z.
        assert!(p[1].distance(Vec3::new(3.0, 0.0, -1.0)) < 1e-6, "{}", p[1]);
    }
}
