//! CPU reference skinning (linear blend skinning as glTF 2.0 §3.7.3.1 defines it) and rigid
//! placement of unskinned meshes.
//!
//! Symbols: J_j = jointWorld_j * inverseBind_j (from [`Skin::joint_matrices`]); for a vertex
//! with joints j_i and weights w_i, the skin matrix is M = sum_i (w_i / W) J_{j_i}, W = sum_i w_i
//! (weights that do not sum to 1 are normalised; a vertex whose weights sum to 0 stays at its
//! bind position). Then p' = M p (p as a point), n' = normalize(M^-T n) (the inverse transpose
//! of M's upper 3x3, computed as its cofactor matrix times sign(det)), and
//! t'.xyz = normalize(M t.xyz) with t'.w kept. The transform of the node holding the skinned
//! mesh is not applied: skinned vertices come out in world space.
//!
//! Work is split into fixed-size chunks run on rayon's pool; the GPU skinning pass must agree
//! with this module (it is the reference for its tests).
//!
//! [`Skin::joint_matrices`]: crate::skeleton::Skin::joint_matrices

use glam::{Mat3A, Mat4, Vec3, Vec3A, Vec4};
use rayon::iter::{IntoParallelIterator, ParallelIterator};

use crate::mesh::Mesh;

/// Vertices per rayon task: large enough to amortise scheduling, small enough to balance.
const CHUNK: usize = 4096;

/// Posed vertex attributes in world space, parallel to the source mesh's arrays (normals and
/// tangents are empty where the mesh has none).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SkinnedVertices {
    /// Vertex positions, world space.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, world space.
    pub normals: Vec<Vec3>,
    /// Vertex tangents, world space, with the mesh's handedness in w.
    pub tangents: Vec<Vec4>,
}

/// The normal matrix of `m`'s upper 3x3: the inverse transpose up to a positive factor. For
/// columns a, b, c, cofactor(M) = [b x c, c x a, a x b] = det(M) M^-T; multiplying by
/// sign(det) keeps normals facing outward under mirroring.
fn normal_matrix(m: &Mat3A) -> Mat3A {
    let (a, b, c) = (m.x_axis, m.y_axis, m.z_axis);
    let cof = Mat3A::from_cols(b.cross(c), c.cross(a), a.cross(b));
    if a.dot(b.cross(c)) < 0.0 {
        cof * -1.0
    } else {
        cof
    }
}

/// The normalised blend of the joint matrices for one vertex, or None when its weights sum
/// to zero (or are not finite). Influences with zero weight or a joint past `joints` are
/// skipped (validated meshes have none of the latter).
#[inline]
fn blend(joints: &[Mat4], j: [u16; 4], w: [f32; 4]) -> Option<Mat4> {
    let mut m = Mat4::ZERO;
    let mut sum = 0.0;
    for i in 0..4 {
        if w[i] != 0.0
            && let Some(jm) = joints.get(j[i] as usize)
        {
            m += *jm * w[i];
            sum += w[i];
        }
    }
    if sum > 0.0 && sum.is_finite() {
        Some(if (sum - 1.0).abs() > 1e-7 {
            m * (1.0 / sum)
        } else {
            m
        })
    } else {
        None
    }
}

fn place(
    m: &Mat4,
    start: usize,
    mesh: &Mesh,
    pos: &mut [Vec3],
    nrm: Option<&mut [Vec3]>,
    tan: Option<&mut [Vec4]>,
    i: usize,
) {
    let v = start + i;
    pos[i] = m.transform_point3(mesh.positions[v]);
    let m3 = Mat3A::from_mat4(*m);
    if let Some(nrm) = nrm {
        let n = normal_matrix(&m3) * Vec3A::from(mesh.normals[v]);
        nrm[i] = n.normalize_or_zero().into();
    }
    if let Some(tan) = tan {
        let t = mesh.tangents[v];
        let x = (m3 * Vec3A::from(t.truncate())).normalize_or_zero();
        tan[i] = x.extend(t.w);
    }
}

/// `v` split into `chunks` pieces of [`CHUNK`], or `chunks` Nones when the attribute is absent.
fn optional_chunks<T>(v: &mut [T], wanted: bool, chunks: usize) -> Vec<Option<&mut [T]>> {
    if wanted {
        v.chunks_mut(CHUNK).map(Some).collect()
    } else {
        (0..chunks).map(|_| None).collect()
    }
}

/// Runs `per_vertex(start, chunk outputs, i)` over all vertices of `mesh` in parallel chunks,
/// sizing `out` to the mesh first.
fn for_each_vertex(
    mesh: &Mesh,
    out: &mut SkinnedVertices,
    per_vertex: impl Fn(usize, &mut [Vec3], Option<&mut [Vec3]>, Option<&mut [Vec4]>, usize) + Sync,
) {
    let n = mesh.positions.len();
    let has_n = mesh.normals.len() == n && n > 0;
    let has_t = mesh.tangents.len() == n && n > 0;
    out.positions.resize(n, Vec3::ZERO);
    out.normals.resize(if has_n { n } else { 0 }, Vec3::ZERO);
    out.tangents.resize(if has_t { n } else { 0 }, Vec4::ZERO);
    let chunks = n.div_ceil(CHUNK);
    let work: Vec<_> = out
        .positions
        .chunks_mut(CHUNK)
        .zip(optional_chunks(&mut out.normals, has_n, chunks))
        .zip(optional_chunks(&mut out.tangents, has_t, chunks))
        .enumerate()
        .collect();
    work.into_par_iter()
        .for_each(|(c, ((pos, mut nrm), mut tan))| {
            let start = c * CHUNK;
            for i in 0..pos.len() {
                per_vertex(start, pos, nrm.as_deref_mut(), tan.as_deref_mut(), i);
            }
        });
}

/// Skins `mesh` with `joint_matrices` (J_j = jointWorld_j * inverseBind_j, one per joint of
/// the skin) into `out`, reusing its allocations. A mesh without joints/weights is copied
/// unchanged (bind space).
pub fn skin(mesh: &Mesh, joint_matrices: &[Mat4], out: &mut SkinnedVertices) {
    let skinned =
        mesh.joints.len() == mesh.positions.len() && mesh.weights.len() == mesh.positions.len();
    for_each_vertex(mesh, out, |start, pos, nrm, tan, i| {
        let v = start + i;
        let m = if skinned {
            blend(joint_matrices, mesh.joints[v], mesh.weights[v])
        } else {
            None
        };
        place(&m.unwrap_or(Mat4::IDENTITY), start, mesh, pos, nrm, tan, i);
    });
}

/// Places an unskinned mesh by its node's world matrix (same normal/tangent rules as [`skin`]).
pub fn transform_rigid(mesh: &Mesh, world: &Mat4, out: &mut SkinnedVertices) {
    for_each_vertex(mesh, out, |start, pos, nrm, tan, i| {
        place(world, start, mesh, pos, nrm, tan, i)
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Quat;

    fn two_joint_mesh() -> Mesh {
        Mesh {
            positions: vec![
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(0.0, 2.0, 0.0),
                Vec3::new(0.0, 0.0, 3.0),
            ],
            normals: vec![Vec3::X, Vec3::Y, Vec3::Z],
            tangents: vec![Vec4::new(0.0, 1.0, 0.0, -1.0); 3],
            joints: vec![[0, 1, 0, 0], [1, 0, 0, 0], [0, 1, 0, 0]],
            weights: vec![
                [0.25, 0.75, 0.0, 0.0],
                [1.0, 0.0, 0.0, 0.0],
                [1.0, 1.0, 0.0, 0.0],
            ],
            indices: vec![0, 1, 2],
            ..Default::default()
        }
    }

    /// glTF 2.0 §3.7.3.1 written out literally: sum_i w_i (jointWorld_i * inverseBind_i) p.
    fn formula(world: &[Mat4], ibm: &[Mat4], j: [u16; 4], w: [f32; 4], p: Vec3) -> Vec3 {
        let total: f32 = w.iter().sum();
        let mut acc = Vec4::ZERO;
        for i in 0..4 {
            acc += (world[j[i] as usize] * ibm[j[i] as usize] * p.extend(1.0)) * (w[i] / total);
        }
        acc.truncate()
    }

    #[test]
    fn skinning_matches_the_gltf_formula() {
        let mesh = two_joint_mesh();
        let world = [
            Mat4::from_rotation_translation(Quat::from_rotation_z(0.7), Vec3::new(1.0, 2.0, 3.0)),
            Mat4::from_scale_rotation_translation(
                Vec3::new(1.0, 2.0, 0.5),
                Quat::from_rotation_x(-1.1),
                Vec3::Y,
            ),
        ];
        let ibm = [
            Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0)),
            Mat4::from_rotation_y(0.3),
        ];
        let joints: Vec<Mat4> = world.iter().zip(&ibm).map(|(w, b)| *w * *b).collect();
        let mut out = SkinnedVertices::default();
        skin(&mesh, &joints, &mut out);
        for v in 0..3 {
            let e = formula(
                &world,
                &ibm,
                mesh.joints[v],
                mesh.weights[v],
                mesh.positions[v],
            );
            assert!(
                (out.positions[v] - e).length() < 1e-5,
                "vertex {v}: {} vs {e}",
                out.positions[v]
            );
            assert!((out.normals[v].length() - 1.0).abs() < 1e-5);
            assert_eq!(out.tangents[v].w, -1.0);
        }
    }

    #[test]
    fn weights_are_normalised() {
        let mut mesh = two_joint_mesh();
        mesh.weights[2] = [2.0, 2.0, 0.0, 0.0];
        let joints = [
            Mat4::from_translation(Vec3::X),
            Mat4::from_translation(Vec3::NEG_X * 3.0),
        ];
        let mut out = SkinnedVertices::default();
        skin(&mesh, &joints, &mut out);
        // Equal weights: average of +1 and -3 along x = -1.
        assert!(
            (out.positions[2] - Vec3::new(-1.0, 0.0, 3.0)).length() < 1e-6,
            "{}",
            out.positions[2]
        );
        mesh.weights[2] = [0.0; 4];
        skin(&mesh, &joints, &mut out);
        assert_eq!(out.positions[2], mesh.positions[2]);
    }

    #[test]
    fn normals_use_the_inverse_transpose_under_non_uniform_scale() {
        // A 45-degree slope y = x with normal (-1, 1)/sqrt2; stretch x by 2: the surface
        // becomes y = x/2, whose normal is (-1, 2)/sqrt5, not the scaled (-2, 1).
        let mesh = Mesh {
            positions: vec![Vec3::ZERO],
            normals: vec![Vec3::new(-1.0, 1.0, 0.0).normalize()],
            tangents: vec![Vec4::new(1.0, 1.0, 0.0, 1.0).normalize()],
            joints: vec![[0; 4]],
            weights: vec![[1.0, 0.0, 0.0, 0.0]],
            ..Default::default()
        };
        let mut out = SkinnedVertices::default();
        skin(
            &mesh,
            &[Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0))],
            &mut out,
        );
        assert!(
            (out.normals[0] - Vec3::new(-1.0, 2.0, 0.0).normalize()).length() < 1e-6,
            "{}",
            out.normals[0]
        );
        let t = out.tangents[0];
        assert!((t.truncate() - Vec3::new(2.0, 1.0, 0.0).normalize()).length() < 1e-6);
        assert!(
            t.truncate().dot(out.normals[0]).abs() < 1e-6,
            "tangent stays in the surface"
        );
        // Mirroring keeps the normal pointing out of the mirrored surface.
        skin(
            &mesh,
            &[Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0))],
            &mut out,
        );
        assert!((out.normals[0] - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-6);
    }

    #[test]
    fn large_meshes_are_split_into_chunks_consistently() {
        let n = CHUNK * 2 + 17;
        let mesh = Mesh {
            positions: (0..n).map(|i| Vec3::new(i as f32, 0.0, 0.0)).collect(),
            joints: vec![[0; 4]; n],
            weights: vec![[1.0, 0.0, 0.0, 0.0]; n],
            ..Default::default()
        };
        let mut out = SkinnedVertices::default();
        skin(&mesh, &[Mat4::from_translation(Vec3::Y)], &mut out);
        assert!(out.normals.is_empty());
        assert!(
            out.positions
                .iter()
                .enumerate()
                .all(|(i, p)| *p == Vec3::new(i as f32, 1.0, 0.0))
        );
        transform_rigid(&mesh, &Mat4::from_translation(Vec3::Z), &mut out);
        assert_eq!(out.positions[n - 1], Vec3::new((n - 1) as f32, 0.0, 1.0));
    }
}
