//! What painting a groom on a model needs besides the canvas, without a GPU: the furry
//! primitives at rest and at a pose (vertex for vertex the same meshes), the canvas they make,
//! the rest diagonal a brush radius is a fraction of, and the hit test that turns a view's
//! pixel into a stroke point.
//!
//! The hit test casts the pixel's ray against the furry primitives at the *current* pose and
//! carries the hit (triangle and barycentrics) over to the same triangle at rest, where the
//! canvas lies: a moving character can be painted as it is shown. `pelage view`'s groom panel,
//! `pelage groom` and the web page all use these.

use glam::{Mat4, Vec2, Vec3};

use crate::animation::Pose;
use crate::groom::GroomCanvas;
use crate::mesh::Mesh;
use crate::model::{Model, PoseMatrices, bare, posed_bounds};

/// The furry primitives of the default scene at the rest pose, in world space (skinned at rest
/// where skinned), normals welded as the fur's are: what a [`GroomCanvas`] is made of.
pub fn rest_meshes(model: &Model) -> Vec<Mesh> {
    posed_furry_meshes(model, &model.pose(None, 0.0))
}

/// [`rest_meshes`] at `pose`: the same meshes in the same order, vertex for vertex, so that a
/// point found on one (triangle and barycentrics) is found on the other.
pub fn posed_furry_meshes(model: &Model, pose: &Pose) -> Vec<Mesh> {
    let m = model.evaluate(pose);
    let mut out = Vec::new();
    for node in model.drawn_nodes() {
        let n = &model.hierarchy.nodes()[node];
        let Some(mi) = n.mesh else { continue };
        for (pi, p) in model.meshes[mi].primitives.iter().enumerate() {
            if p.mesh.triangle_count() == 0 || bare(&p.mesh) {
                continue;
            }
            out.push(posed_fur_primitive(model, node, pi, &m));
        }
    }
    out
}

/// Primitive `primitive` of `node`'s mesh posed by `matrices` (skinned where skinned), in world
/// space, normals welded as the fur's are: vertex for vertex the primitive.
pub fn posed_fur_primitive(
    model: &Model,
    node: usize,
    primitive: usize,
    matrices: &PoseMatrices,
) -> Mesh {
    let n = &model.hierarchy.nodes()[node];
    let p = &model.meshes[n.mesh.expect("a node with a mesh")].primitives[primitive];
    let welded = Mesh {
        normals: crate::edges::welded_normals(&p.mesh),
        ..p.mesh.clone()
    };
    let mut posed = crate::skinning::SkinnedVertices::default();
    match n.skin {
        Some(s) if model.is_skinned(node, p) => {
            crate::skinning::skin(&welded, &matrices.joints[s], &mut posed)
        }
        _ => crate::skinning::transform_rigid(&welded, &matrices.world[node], &mut posed),
    }
    Mesh {
        positions: posed.positions,
        normals: posed.normals,
        tangents: posed.tangents,
        ..welded
    }
}

/// The model's rest bounding-box diagonal: what a stroke's radius is a fraction of.
pub fn rest_diagonal(model: &Model) -> f32 {
    posed_bounds(model, &model.pose(None, 0.0)).diagonal()
}

/// The canvas of `meshes` (from [`rest_meshes`]) at `width x height` in UV set `tex_coord`
/// (the groom's); an error in words when they cover no texel (`name` names the model).
pub fn canvas(
    meshes: &[Mesh],
    width: u32,
    height: u32,
    tex_coord: u32,
    name: &str,
) -> Result<GroomCanvas, String> {
    if meshes.is_empty() {
        return Err(format!("{name}: no furry primitive to paint on"));
    }
    let parts: Vec<(&Mesh, Mat4)> = meshes.iter().map(|m| (m, Mat4::IDENTITY)).collect();
    let canvas = GroomCanvas::new(&parts, width, height, tex_coord);
    if canvas.covered == 0 {
        return Err(format!(
            "{name}: the furry primitives cover no texel of a {width}x{height} map (no \
             TEXCOORD_{tex_coord}, normals or tangents?)"
        ));
    }
    Ok(canvas)
}

/// A ray's hit on the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// The point on the canvas's rest surface (a stroke point).
    pub rest: Vec3,
    /// The point as shown (at the current pose).
    pub posed: Vec3,
    /// The face's normal there (at the pose), towards the ray's origin.
    pub normal: Vec3,
    /// Ray distance (for the nearest hit).
    pub t: f32,
}

/// The nearest hit of the ray from `origin` along `dir` on the furry primitives at the pose
/// whose meshes are `posed` (from [`posed_furry_meshes`]), carried to the same triangle of
/// `rest` (from [`rest_meshes`]). Meshes whose vertex counts differ are skipped.
pub fn hit(posed: &[Mesh], rest: &[Mesh], origin: Vec3, dir: Vec3) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    for (pm, rm) in posed.iter().zip(rest) {
        if pm.positions.len() != rm.positions.len() {
            continue;
        }
        for tri in pm.indices.chunks_exact(3) {
            let ix = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
            let (Some(&a), Some(&b), Some(&c)) = (
                pm.positions.get(ix[0]),
                pm.positions.get(ix[1]),
                pm.positions.get(ix[2]),
            ) else {
                continue;
            };
            let Some((t, u, v)) = ray_triangle(origin, dir, a, b, c) else {
                continue;
            };
            if best.is_some_and(|h| h.t <= t) {
                continue;
            }
            let w = 1.0 - u - v;
            let r = |i: usize| rm.positions[i];
            let rest = r(ix[0]) * w + r(ix[1]) * u + r(ix[2]) * v;
            let n = (b - a).cross(c - a).normalize_or(Vec3::Y);
            best = Some(Hit {
                rest,
                posed: a * w + b * u + c * v,
                normal: if n.dot(dir) > 0.0 { -n } else { n },
                t,
            });
        }
    }
    best
}

/// Möller–Trumbore: the distance along the ray and the barycentrics (of b and c) of its hit on
/// the triangle a b c, either side facing.
pub fn ray_triangle(o: Vec3, d: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<(f32, f32, f32)> {
    let e1 = b - a;
    let e2 = c - a;
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t > 0.0).then_some((t, u, v))
}

/// The ray through the view's pixel at `ndc` (x right, y up, -1..1) of a camera whose
/// world-to-clip matrix is `view_projection`: its origin on the near plane and unit direction.
pub fn pick_ray(view_projection: Mat4, ndc: Vec2) -> Option<(Vec3, Vec3)> {
    let inv = view_projection.inverse();
    let near = inv.project_point3(ndc.extend(0.0));
    let far = inv.project_point3(ndc.extend(1.0));
    let d = far - near;
    (near.is_finite() && d.is_finite() && d.length_squared() > 0.0).then(|| (near, d.normalize()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rays_hit_triangles_inside_and_miss_outside() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        let o = Vec3::new(0.25, 0.25, 1.0);
        let (t, u, v) = ray_triangle(o, -Vec3::Z, a, b, c).unwrap();
        assert!((t - 1.0).abs() < 1e-6 && (u - 0.25).abs() < 1e-6 && (v - 0.25).abs() < 1e-6);
        // From behind too; not behind the origin.
        assert!(ray_triangle(o * Vec3::new(1.0, 1.0, -1.0), Vec3::Z, a, b, c).is_some());
        assert!(ray_triangle(o, Vec3::Z, a, b, c).is_none());
        assert!(ray_triangle(Vec3::new(0.9, 0.9, 1.0), -Vec3::Z, a, b, c).is_none());
    }

    #[test]
    fn the_pick_ray_runs_from_the_eye_through_the_pixel() {
        let cam = crate::camera::Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO);
        let (o, d) = pick_ray(cam.view_projection(1.5), Vec2::ZERO).unwrap();
        assert!((d - -Vec3::Z).length() < 1e-4, "{d}");
        assert!(o.x.abs() < 1e-4 && o.y.abs() < 1e-4 && o.z < 5.0);
        let (_, d) = pick_ray(cam.view_projection(1.5), Vec2::new(1.0, 0.0)).unwrap();
        assert!(d.x > 0.1 && d.y.abs() < 1e-4);
    }

    #[test]
    fn a_hit_at_a_pose_is_carried_to_the_same_triangle_at_rest() {
        let tri = |shift: Vec3| Mesh {
            positions: vec![Vec3::ZERO + shift, Vec3::X + shift, Vec3::Y + shift],
            indices: vec![0, 1, 2],
            ..Mesh::default()
        };
        let (rest, posed) = (tri(Vec3::ZERO), tri(Vec3::new(5.0, 0.0, 0.0)));
        let h = hit(
            std::slice::from_ref(&posed),
            std::slice::from_ref(&rest),
            Vec3::new(5.25, 0.25, 1.0),
            -Vec3::Z,
        )
        .unwrap();
        assert!(
            (h.rest - Vec3::new(0.25, 0.25, 0.0)).length() < 1e-5,
            "{h:?}"
        );
        assert!((h.posed - Vec3::new(5.25, 0.25, 0.0)).length() < 1e-5);
        assert!(h.normal.z > 0.99, "faces the ray's origin: {h:?}");
        // Where the rest mesh does not match vertex for vertex, nothing is hit.
        let short = Mesh {
            positions: vec![Vec3::ZERO],
            ..Mesh::default()
        };
        let o = Vec3::new(5.25, 0.25, 1.0);
        assert!(hit(&[posed], &[short], o, -Vec3::Z).is_none());
    }
}
