//! glTF meshes and primitives (glTF 2.0 §3.7.2) to [`ModelMesh`]es.
//!
//! Every primitive keeps its POSITION order. Triangle strips and fans become lists over the
//! same vertices; points and lines keep their vertices but no triangles (with a warning).
//! Missing normals are computed (area-weighted); missing tangents are generated with
//! MikkTSpace as the [`TangentPolicy`] says. All JOINTS_n/WEIGHTS_n sets are merged; a vertex
//! with more than four influences keeps the four largest, renormalised to sum 1.

use glam::{Vec2, Vec3, Vec4};
use gltf::accessor::Dimensions;
use gltf::mesh::{Mode, Semantic};
use pelage_core::material::Material;
use pelage_core::mesh::Mesh;
use pelage_core::model::{ModelMesh, Primitive};

use super::accessor::{read_f32, read_u32};
use super::{Context, Problem, TangentPolicy};

pub(super) fn convert(
    cx: &Context,
    materials: &[Material],
    warnings: &mut Vec<String>,
) -> Result<Vec<ModelMesh>, Problem> {
    cx.doc
        .meshes()
        .map(|m| {
            let primitives = m
                .primitives()
                .map(|p| primitive(cx, &m, &p, materials, warnings))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(ModelMesh {
                name: m.name().map(str::to_owned),
                primitives,
            })
        })
        .collect()
}

fn primitive(
    cx: &Context,
    m: &gltf::Mesh,
    p: &gltf::Primitive,
    materials: &[Material],
    warnings: &mut Vec<String>,
) -> Result<Primitive, Problem> {
    let place = |what: &str| {
        format!(
            "mesh {} primitive {}{}{what}",
            m.index(),
            p.index(),
            if what.is_empty() { "" } else { " " }
        )
    };
    let invalid = |reason: String| Problem::Invalid {
        place: place(""),
        reason,
    };
    let b = cx.buffers;
    let mut mesh = Mesh::default();
    let mut joint_sets: Vec<(u32, Vec<[u32; 4]>)> = Vec::new();
    let mut weight_sets: Vec<(u32, Vec<[f32; 4]>)> = Vec::new();
    let f3 = |a: &gltf::Accessor, what: &str| {
        read_f32::<3>(a, b, &[Dimensions::Vec3], 0.0).map_err(Context::accessor_err(place(what)))
    };
    for (semantic, a) in p.attributes() {
        match semantic {
            Semantic::Positions => {
                mesh.positions = f3(&a, "POSITION")?.into_iter().map(Vec3::from).collect()
            }
            Semantic::Normals => {
                mesh.normals = f3(&a, "NORMAL")?.into_iter().map(Vec3::from).collect()
            }
            Semantic::Tangents => {
                mesh.tangents = read_f32::<4>(&a, b, &[Dimensions::Vec4], 1.0)
                    .map_err(Context::accessor_err(place("TANGENT")))?
                    .into_iter()
                    .map(Vec4::from)
                    .collect()
            }
            Semantic::TexCoords(0) => {
                mesh.uvs = read_f32::<2>(&a, b, &[Dimensions::Vec2], 0.0)
                    .map_err(Context::accessor_err(place("TEXCOORD_0")))?
                    .into_iter()
                    .map(Vec2::from)
                    .collect()
            }
            Semantic::Colors(0) => {
                mesh.colors = read_f32::<4>(&a, b, &[Dimensions::Vec3, Dimensions::Vec4], 1.0)
                    .map_err(Context::accessor_err(place("COLOR_0")))?
                    .into_iter()
                    .map(Vec4::from)
                    .collect()
            }
            Semantic::Joints(set) => {
                let j = read_u32::<4>(&a, b, &[Dimensions::Vec4])
                    .map_err(Context::accessor_err(place(&format!("JOINTS_{set}"))))?;
                joint_sets.push((set, j));
            }
            Semantic::Weights(set) => {
                let w = read_f32::<4>(&a, b, &[Dimensions::Vec4], 0.0)
                    .map_err(Context::accessor_err(place(&format!("WEIGHTS_{set}"))))?;
                weight_sets.push((set, w));
            }
            _ => {}
        }
    }
    let n = mesh.positions.len();
    if n == 0 && p.get(&Semantic::Positions).is_none() {
        warnings.push(format!(
            "{}: no POSITION attribute; nothing to draw",
            place("")
        ));
    }
    for (name, len) in [
        ("NORMAL", mesh.normals.len()),
        ("TANGENT", mesh.tangents.len()),
        ("TEXCOORD_0", mesh.uvs.len()),
        ("COLOR_0", mesh.colors.len()),
    ]
    .into_iter()
    .chain(joint_sets.iter().map(|(_, j)| ("JOINTS_n", j.len())))
    .chain(weight_sets.iter().map(|(_, w)| ("WEIGHTS_n", w.len())))
    {
        if len != n && len != 0 {
            return Err(invalid(format!(
                "{name} has {len} elements but POSITION has {n}"
            )));
        }
    }
    merge_influences(&mut mesh, joint_sets, weight_sets).map_err(invalid)?;

    // Indices, then triangles from the primitive's topology (glTF 2.0 §3.7.2.1).
    let order: Vec<u32> = match p.indices() {
        Some(a) => read_u32::<1>(&a, b, &[Dimensions::Scalar])
            .map_err(Context::accessor_err(place("indices")))?
            .into_iter()
            .map(|[i]| i)
            .collect(),
        None => (0..n as u32).collect(),
    };
    if let Some((at, &index)) = order.iter().enumerate().find(|(_, i)| **i as usize >= n) {
        return Err(invalid(format!(
            "index {index} at position {at} is out of range (vertex count {n})"
        )));
    }
    mesh.indices = match p.mode() {
        Mode::Triangles => {
            if order.len() % 3 != 0 {
                warnings.push(format!(
                    "{}: {} indices is not a multiple of 3; the rest is dropped",
                    place(""),
                    order.len()
                ));
            }
            let whole = order.len() / 3 * 3;
            order[..whole].to_vec()
        }
        Mode::TriangleStrip => (2..order.len())
            .flat_map(|i| {
                // Every other triangle is flipped to keep the winding (§3.7.2.1).
                if i % 2 == 0 {
                    [order[i - 2], order[i - 1], order[i]]
                } else {
                    [order[i - 1], order[i - 2], order[i]]
                }
            })
            .collect(),
        Mode::TriangleFan => (2..order.len())
            .flat_map(|i| [order[0], order[i - 1], order[i]])
            .collect(),
        other => {
            warnings.push(format!(
                "{}: mode {other:?} is kept as vertices only (no triangles)",
                place("")
            ));
            Vec::new()
        }
    };
    if mesh.normals.is_empty() && n > 0 {
        mesh.compute_normals();
    }
    let material = p.material().index();
    let normal_mapped = material
        .and_then(|i| materials.get(i))
        .is_some_and(|m| m.normal_texture.is_some());
    let want = match cx.options.tangents {
        TangentPolicy::Always => true,
        TangentPolicy::WhenNormalMapped => normal_mapped,
        TangentPolicy::Never => false,
    };
    if want && mesh.tangents.is_empty() && n > 0 {
        if mesh.uvs.is_empty() {
            warnings.push(format!(
                "{}: no TEXCOORD_0, so no tangents could be generated",
                place("")
            ));
        } else if let Err(e) = pelage_core::tangents::generate_tangents(&mut mesh) {
            warnings.push(format!("{}: tangent generation failed: {e}", place("")));
        }
    }
    Ok(Primitive { mesh, material })
}

/// Merges all JOINTS_n/WEIGHTS_n sets into four influences per vertex: the largest weights
/// (stable for ties: earlier sets first), renormalised to sum 1 when the sum is positive.
fn merge_influences(
    mesh: &mut Mesh,
    mut joints: Vec<(u32, Vec<[u32; 4]>)>,
    mut weights: Vec<(u32, Vec<[f32; 4]>)>,
) -> Result<(), String> {
    if joints.is_empty() && weights.is_empty() {
        return Ok(());
    }
    joints.sort_by_key(|(s, _)| *s);
    weights.sort_by_key(|(s, _)| *s);
    let sets: Vec<u32> = joints.iter().map(|(s, _)| *s).collect();
    if sets != weights.iter().map(|(s, _)| *s).collect::<Vec<_>>() {
        return Err(format!(
            "JOINTS sets {sets:?} do not match WEIGHTS sets {:?}",
            weights.iter().map(|(s, _)| *s).collect::<Vec<_>>()
        ));
    }
    let n = mesh.positions.len();
    mesh.joints = Vec::with_capacity(n);
    mesh.weights = Vec::with_capacity(n);
    let mut influences: Vec<(u32, f32)> = Vec::with_capacity(4 * sets.len());
    for v in 0..n {
        influences.clear();
        for ((_, j), (_, w)) in joints.iter().zip(&weights) {
            influences.extend(j[v].iter().copied().zip(w[v].iter().copied()));
        }
        if influences.len() > 4 {
            influences.sort_by(|a, b| b.1.total_cmp(&a.1));
        }
        let mut jv = [0u16; 4];
        let mut wv = [0f32; 4];
        for (i, &(j, w)) in influences.iter().take(4).enumerate() {
            if w != 0.0 {
                jv[i] = u16::try_from(j)
                    .map_err(|_| format!("vertex {v} uses joint {j}, beyond 65535"))?;
            }
            wv[i] = w;
        }
        let sum: f32 = wv.iter().sum();
        if sum > 0.0 && (sum - 1.0).abs() > 1e-7 {
            wv.iter_mut().for_each(|w| *w /= sum);
        }
        mesh.joints.push(jv);
        mesh.weights.push(wv);
    }
    Ok(())
}
