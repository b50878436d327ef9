//! What ray-marched fur needs of the surface beyond its frame, per vertex: how many world units
//! one unit of uv spans (to turn a ray's travel across the surface into a step through the
//! tiled volume) and the surface's curvature (so that a ray near the silhouette leaves the fur
//! layer as the surface curves away under it, instead of marching on along a flat tangent
//! plane; Oliveira and Policarpo 2005 fit a quadric per vertex for relief-mapped silhouettes,
//! this keeps its normal curvature, one number).

use crate::mesh::Mesh;

/// One vertex's terms for the ray march.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarchTerms {
    /// World units (the mesh's units) one unit of u and one of v span around the vertex
    /// (|dP/du|, |dP/dv| of its triangles, area-weighted).
    pub uv_scale: [f32; 2],
    /// Mean normal curvature at the vertex, 1 / mesh units: positive where the surface curves
    /// away from its normal (a sphere of radius r: 1 / r), negative in hollows.
    pub curvature: f32,
}

/// The ray-march terms of every vertex of `mesh` (its rest pose: skinning bends the surface
/// little against the fur's own length). A vertex no triangle with uv area touches gets the
/// mesh's mean uv scales; a vertex without neighbours curvature 0. Needs the mesh's normals;
/// without uv, the scales are the square root of the mesh's area.
pub fn march_terms(mesh: &Mesh) -> Vec<MarchTerms> {
    let n = mesh.positions.len();
    let mut weight = vec![0.0f64; n];
    let mut along = vec![[0.0f64; 2]; n];
    let mut bend = vec![0.0f64; n];
    let mut edges = vec![0.0f64; n];
    let uv = |i: u32| mesh.uvs.get(i as usize).copied();
    let normal = |i: u32| mesh.normals.get(i as usize).copied();
    for [a, b, c] in mesh.triangles() {
        let area = f64::from(mesh.triangle_area([a, b, c]));
        // [dP/du dP/dv] = [e1 e2] [d1 d2]^-1 from the triangle's edges in world and in uv.
        if let (Some(p), Some(q), Some(r)) = (uv(a), uv(b), uv(c)) {
            let (d1, d2) = (q - p, r - p);
            let det = d1.perp_dot(d2);
            let pos = |i: u32| mesh.positions[i as usize];
            let (e1, e2) = (pos(b) - pos(a), pos(c) - pos(a));
            if det.abs() > 1e-12 && area.is_finite() && area > 0.0 {
                let du = (e1 * d2.y - e2 * d1.y) / det;
                let dv = (e2 * d1.x - e1 * d2.x) / det;
                let (su, sv) = (f64::from(du.length()), f64::from(dv.length()));
                if su.is_finite() && sv.is_finite() {
                    for v in [a, b, c] {
                        weight[v as usize] += area;
                        along[v as usize][0] += area * su;
                        along[v as usize][1] += area * sv;
                    }
                }
            }
        }
        // Each edge once per side: (n_i - n_j) . (p_i - p_j) / |p_i - p_j|^2 is 1 / r on a
        // sphere of radius r, for any edge.
        for (i, j) in [(a, b), (b, c), (c, a)] {
            let (Some(ni), Some(nj)) = (normal(i), normal(j)) else {
                continue;
            };
            let d = mesh.positions[i as usize] - mesh.positions[j as usize];
            let k = f64::from((ni - nj).dot(d) / d.length_squared());
            if k.is_finite() {
                for v in [i, j] {
                    bend[v as usize] += k;
                    edges[v as usize] += 1.0;
                }
            }
        }
    }
    let total: f64 = weight.iter().sum();
    let mean = |k: usize| {
        if total > 0.0 {
            along.iter().map(|s| s[k]).sum::<f64>() / total
        } else {
            f64::from(mesh.area()).sqrt()
        }
    };
    let fallback = [mean(0).max(1e-6), mean(1).max(1e-6)];
    (0..n)
        .map(|v| MarchTerms {
            uv_scale: if weight[v] > 0.0 {
                [
                    (along[v][0] / weight[v]) as f32,
                    (along[v][1] / weight[v]) as f32,
                ]
            } else {
                [fallback[0] as f32, fallback[1] as f32]
            },
            curvature: if edges[v] > 0.0 {
                (bend[v] / edges[v]) as f32
            } else {
                0.0
            },
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::procedural::uv_sphere;

    #[test]
    fn a_sphere_has_curvature_one_over_its_radius() {
        for r in [0.5f32, 2.0] {
            let terms = march_terms(&uv_sphere(r, 32, 16));
            // Away from the poles, where the uv sphere's triangles are regular.
            let mesh = uv_sphere(r, 32, 16);
            let mut worst = 0.0f32;
            for (p, t) in mesh.positions.iter().zip(&terms) {
                if p.y.abs() < 0.7 * r {
                    worst = worst.max((t.curvature * r - 1.0).abs());
                }
            }
            assert!(worst < 1e-3, "radius {r}: curvature off by {worst}");
        }
    }

    #[test]
    fn a_flat_grid_has_no_curvature_and_its_uv_scale() {
        // A 3 x 2 world-unit quad mapped to the unit square: u spans 3, v 2.
        let mut mesh = Mesh {
            positions: vec![
                glam::Vec3::new(0.0, 0.0, 0.0),
                glam::Vec3::new(3.0, 0.0, 0.0),
                glam::Vec3::new(3.0, 2.0, 0.0),
                glam::Vec3::new(0.0, 2.0, 0.0),
            ],
            uvs: vec![
                glam::Vec2::new(0.0, 0.0),
                glam::Vec2::new(1.0, 0.0),
                glam::Vec2::new(1.0, 1.0),
                glam::Vec2::new(0.0, 1.0),
            ],
            indices: vec![0, 1, 2, 0, 2, 3],
            ..Mesh::default()
        };
        mesh.compute_normals();
        for t in march_terms(&mesh) {
            assert_eq!(t.curvature, 0.0);
            assert!((t.uv_scale[0] - 3.0).abs() < 1e-5, "{t:?}");
            assert!((t.uv_scale[1] - 2.0).abs() < 1e-5, "{t:?}");
        }
    }
}
