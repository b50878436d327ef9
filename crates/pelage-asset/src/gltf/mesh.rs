//! glTF meshes and primitives (glTF 2.0 §3.7.2) to [`ModelMesh`]es.
//!
//! Every primitive keeps its POSITION order. Triangle strips and fans become lists over the
//! same vertices; points and lines keep their vertices but no triangles (with a warning).
//! Attributes may be float, or integer / normalized integer (KHR_mesh_quantization), decoded
//! with §3.11's formulas. Missing normals are computed (area-weighted); missing tangents are
//! generated with MikkTSpace as the [`TangentPolicy`] says; a KHR_texture_transform is baked
//! into TEXCOORD_0 (TEXCOORD_1 is read as it is: a groom's second UV set). All JOINTS_n/WEIGHTS_n sets are merged; a vertex with more than four
//! influences keeps the four largest, renormalised to sum 1. Repairs (weights renormalised,
//! normals computed, joints past the skin dropped) are logged.

use glam::{Vec2, Vec3, Vec4};
use gltf::json::accessor::{ComponentType as DataType, Type as Dimensions};
use gltf::json::mesh::{Mode, Semantic};
use gltf::json::validation::Checked;
use pelage_core::material::Material;
use pelage_core::mesh::Mesh;
use pelage_core::model::{Model, ModelMesh, Primitive};

use super::accessor::{read_f32, read_u32};
use super::material::UvTransform;
use super::{Context, Log, Problem, TangentPolicy};

pub(super) fn convert(
    cx: &Context,
    materials: &[Material],
    transforms: &[Option<UvTransform>],
    log: &mut Log,
) -> Result<Vec<ModelMesh>, Problem> {
    let mut out = Vec::with_capacity(cx.root.meshes.len());
    for (mi, m) in cx.root.meshes.iter().enumerate() {
        let mut primitives = Vec::with_capacity(m.primitives.len());
        for (pi, p) in m.primitives.iter().enumerate() {
            primitives.push(primitive(cx, mi, pi, p, materials, transforms, log)?);
        }
        out.push(ModelMesh {
            name: m.name.clone(),
            primitives,
        });
    }
    Ok(out)
}

fn primitive(
    cx: &Context,
    mi: usize,
    pi: usize,
    p: &gltf::json::mesh::Primitive,
    materials: &[Material],
    transforms: &[Option<UvTransform>],
    log: &mut Log,
) -> Result<Primitive, Problem> {
    let place = |what: &str| {
        format!(
            "mesh {mi} primitive {pi}{}{what}",
            if what.is_empty() { "" } else { " " }
        )
    };
    let invalid = |reason: String| Problem::Invalid {
        place: place(""),
        reason,
    };
    let mut mesh = Mesh::default();
    let mut joint_sets: Vec<(u32, Vec<[u32; 4]>)> = Vec::new();
    let mut weight_sets: Vec<(u32, Vec<[f32; 4]>)> = Vec::new();
    let mut has_position = false;
    for (semantic, a) in &p.attributes {
        let a = a.value();
        let Checked::Valid(semantic) = semantic else {
            log.warn(format!(
                "{}: an attribute with an unknown name is ignored",
                place("")
            ));
            continue;
        };
        match semantic {
            Semantic::Positions => {
                has_position = true;
                mesh.positions = read_f32::<3>(cx, a, &place("POSITION"), &[Dimensions::Vec3], 0.0)?
                    .into_iter()
                    .map(Vec3::from)
                    .collect()
            }
            Semantic::Normals => {
                mesh.normals = read_f32::<3>(cx, a, &place("NORMAL"), &[Dimensions::Vec3], 0.0)?
                    .into_iter()
                    .map(Vec3::from)
                    .collect()
            }
            Semantic::Tangents => {
                mesh.tangents = read_f32::<4>(cx, a, &place("TANGENT"), &[Dimensions::Vec4], 1.0)?
                    .into_iter()
                    .map(Vec4::from)
                    .collect()
            }
            Semantic::TexCoords(0) => {
                mesh.uvs = read_f32::<2>(cx, a, &place("TEXCOORD_0"), &[Dimensions::Vec2], 0.0)?
                    .into_iter()
                    .map(Vec2::from)
                    .collect()
            }
            Semantic::TexCoords(1) => {
                mesh.uvs1 = read_f32::<2>(cx, a, &place("TEXCOORD_1"), &[Dimensions::Vec2], 0.0)?
                    .into_iter()
                    .map(Vec2::from)
                    .collect()
            }
            Semantic::Colors(0) => {
                mesh.colors = read_f32::<4>(
                    cx,
                    a,
                    &place("COLOR_0"),
                    &[Dimensions::Vec3, Dimensions::Vec4],
                    1.0,
                )?
                .into_iter()
                .map(Vec4::from)
                .collect();
                // Colours are 0..1 (§3.7.2.1); float data can hold anything.
                let mut clamped = 0;
                for c in &mut mesh.colors {
                    let fixed = Vec4::from_array(
                        c.to_array()
                            .map(|x| if x.is_nan() { 1.0 } else { x.clamp(0.0, 1.0) }),
                    );
                    if fixed != *c {
                        *c = fixed;
                        clamped += 1;
                    }
                }
                if clamped > 0 {
                    log.repair(format!(
                        "{}: {clamped} colours were outside 0..1; clamped",
                        place("COLOR_0")
                    ));
                }
            }
            Semantic::Joints(set) => {
                let j =
                    read_u32::<4>(cx, a, &place(&format!("JOINTS_{set}")), &[Dimensions::Vec4])?;
                joint_sets.push((*set, j));
            }
            Semantic::Weights(set) => {
                let w = read_f32::<4>(
                    cx,
                    a,
                    &place(&format!("WEIGHTS_{set}")),
                    &[Dimensions::Vec4],
                    0.0,
                )?;
                weight_sets.push((*set, w));
            }
            _ => {}
        }
    }
    let n = mesh.positions.len();
    if !has_position {
        log.warn(format!(
            "{}: no POSITION attribute; nothing to draw",
            place("")
        ));
    }
    for (name, len) in [
        ("NORMAL", mesh.normals.len()),
        ("TANGENT", mesh.tangents.len()),
        ("TEXCOORD_0", mesh.uvs.len()),
        ("TEXCOORD_1", mesh.uvs1.len()),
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
    let renormalised = merge_influences(&mut mesh, joint_sets, weight_sets).map_err(invalid)?;
    if renormalised > 0 {
        log.repair(format!(
            "{}: {renormalised} vertices' weights were negative or did not sum to 1; negative ones set to 0, renormalised",
            place("WEIGHTS")
        ));
    }
    if p.targets.as_ref().is_some_and(|t| !t.is_empty()) {
        log.warn(format!(
            "{}: morph targets are not supported; the base shape is used",
            place("")
        ));
    }

    // Indices, then triangles from the primitive's topology (glTF 2.0 §3.7.2.1).
    let order: Vec<u32> = match p.indices {
        Some(a) => read_u32::<1>(cx, a.value(), &place("indices"), &[Dimensions::Scalar])?
            .into_iter()
            .map(|[i]| i)
            .collect(),
        None => (0..n as u32).collect(),
    };
    // The primitive-restart value (all ones in the index type), which glTF forbids but exporters
    // write: when it lies past the vertices it can only be a restart, read as a strip break
    // (a list's triangles holding it are dropped).
    let restart = p
        .indices
        .and_then(|a| cx.root.accessors.get(a.value()))
        .and_then(|acc| match acc.component_type {
            Checked::Valid(t) => Some(match t.0 {
                DataType::U8 => 0xFF,
                DataType::U16 => 0xFFFF,
                _ => u32::MAX,
            }),
            Checked::Invalid => None,
        })
        .filter(|&r| r as usize >= n);
    let restarts = restart.map_or(0, |r| order.iter().filter(|&&i| i == r).count());
    if let Some((at, &index)) =
        (order.iter().enumerate()).find(|(_, i)| **i as usize >= n && Some(**i) != restart)
    {
        return Err(invalid(format!(
            "index {index} at position {at} is out of range (vertex count {n})"
        )));
    }
    let mode = match p.mode {
        Checked::Valid(m) => m,
        Checked::Invalid => return Err(invalid("mode is not a glTF primitive mode".into())),
    };
    let triangles = match mode {
        Mode::TriangleStrip | Mode::TriangleFan => order.len().saturating_sub(2) * 3,
        _ => order.len(),
    };
    cx.spend(&place("indices"), triangles as u64 * 4)?;
    // Strips and fans restart at each restart value; a list drops the triangles holding one.
    let runs: Vec<&[u32]> = match restart {
        Some(r) if restarts > 0 && mode != Mode::Triangles => order.split(|&i| i == r).collect(),
        _ => vec![&order[..]],
    };
    mesh.indices = match mode {
        Mode::Triangles => {
            if !order.len().is_multiple_of(3) {
                log.warn(format!(
                    "{}: {} indices is not a multiple of 3; the rest is dropped",
                    place(""),
                    order.len()
                ));
            }
            let whole = order.len() / 3 * 3;
            (order[..whole].chunks_exact(3))
                .filter(|t| restart.is_none_or(|r| !t.contains(&r)))
                .flatten()
                .copied()
                .collect()
        }
        Mode::TriangleStrip => (runs.iter())
            .flat_map(|run| {
                (2..run.len()).flat_map(move |i| {
                    // Every other triangle is flipped to keep the winding (§3.7.2.1).
                    if i.is_multiple_of(2) {
                        [run[i - 2], run[i - 1], run[i]]
                    } else {
                        [run[i - 1], run[i - 2], run[i]]
                    }
                })
            })
            .collect(),
        Mode::TriangleFan => (runs.iter())
            .flat_map(|run| (2..run.len()).flat_map(move |i| [run[0], run[i - 1], run[i]]))
            .collect(),
        other => {
            log.warn(format!(
                "{}: mode {other:?} is kept as vertices only (no triangles)",
                place("")
            ));
            Vec::new()
        }
    };
    if restarts > 0 {
        log.repair(format!(
            "{}: {restarts} primitive-restart values ({:#x}, which glTF does not allow); {}",
            place("indices"),
            restart.unwrap_or_default(),
            if mode == Mode::Triangles {
                "the triangles holding them dropped"
            } else {
                "read as breaks between strips"
            }
        ));
    }
    // Triangles that name one vertex twice cover nothing: dropped, and said.
    let before = mesh.indices.len() / 3;
    let kept: Vec<u32> = (mesh.indices.chunks_exact(3))
        .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
        .flatten()
        .copied()
        .collect();
    if kept.len() / 3 < before {
        log.repair(format!(
            "{}: {} degenerate triangles (a vertex named twice) dropped",
            place("indices"),
            before - kept.len() / 3
        ));
        mesh.indices = kept;
    }
    let normals_are_unit = mesh.normals.iter().all(|v| (v.length() - 1.0).abs() < 0.05);
    if !mesh.normals.is_empty() && !normals_are_unit {
        let mut fixed = 0;
        for v in &mut mesh.normals {
            if (v.length() - 1.0).abs() >= 0.05 {
                *v = v.try_normalize().unwrap_or(Vec3::Z);
                fixed += 1;
            }
        }
        log.repair(format!(
            "{}: {fixed} normals were not unit length; normalised",
            place("NORMAL")
        ));
    }
    if mesh.normals.is_empty() && n > 0 {
        mesh.compute_normals();
        log.repair(format!("{}: no NORMAL; computed from the faces", place("")));
    }
    let material = p.material.map(|m| m.value());
    if let Some(t) = material.and_then(|m| transforms.get(m)).copied().flatten() {
        for uv in &mut mesh.uvs {
            *uv = t.transform_point2(*uv);
        }
    }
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
            log.warn(format!(
                "{}: no TEXCOORD_0, so no tangents could be generated",
                place("")
            ));
        } else if let Err(e) = pelage_core::tangents::generate_tangents(&mut mesh) {
            log.warn(format!("{}: tangent generation failed: {e}", place("")));
        }
    }
    Ok(Primitive { mesh, material })
}

/// Drops influences on joints past the skin of a node that skins the mesh (their weight set to
/// 0, the rest renormalised) rather than refusing the file, and logs how many.
pub(super) fn repair_joints(model: &mut Model, log: &mut Log) {
    let mut limits: Vec<Option<usize>> = vec![None; model.meshes.len()];
    for n in model.hierarchy.nodes() {
        if let (Some(mesh), Some(skin)) = (n.mesh, n.skin)
            && let (Some(limit), Some(skin)) = (limits.get_mut(mesh), model.skins.get(skin))
        {
            let count = skin.joint_count();
            *limit = Some(limit.map_or(count, |l| l.min(count)));
        }
    }
    for (m, limit) in limits.into_iter().enumerate() {
        let Some(limit) = limit else { continue };
        for (p, prim) in model.meshes[m].primitives.iter_mut().enumerate() {
            let mesh = &mut prim.mesh;
            let mut fixed = 0;
            for (j, w) in mesh.joints.iter().zip(mesh.weights.iter_mut()) {
                let bad = (0..4).filter(|&i| w[i] != 0.0 && j[i] as usize >= limit);
                let bad: Vec<usize> = bad.collect();
                if bad.is_empty() {
                    continue;
                }
                fixed += 1;
                bad.into_iter().for_each(|i| w[i] = 0.0);
                let sum: f32 = w.iter().sum();
                if sum > 0.0 {
                    w.iter_mut().for_each(|x| *x /= sum);
                }
            }
            if fixed > 0 {
                log.repair(format!(
                    "mesh {m} primitive {p} JOINTS: {fixed} vertices use joints past the \
                     {limit} of their skin; those influences dropped"
                ));
            }
        }
    }
}

/// Merges all JOINTS_n/WEIGHTS_n sets into four influences per vertex: the largest weights
/// (stable for ties: earlier sets first), renormalised to sum 1 when the sum is positive.
fn merge_influences(
    mesh: &mut Mesh,
    mut joints: Vec<(u32, Vec<[u32; 4]>)>,
    mut weights: Vec<(u32, Vec<[f32; 4]>)>,
) -> Result<usize, String> {
    if joints.is_empty() && weights.is_empty() {
        return Ok(0);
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
    let mut renormalised = 0;
    for v in 0..n {
        influences.clear();
        let mut negative = false;
        for ((_, j), (_, w)) in joints.iter().zip(&weights) {
            if let (Some(j), Some(w)) = (j.get(v), w.get(v)) {
                negative |= w.iter().any(|&x| x < 0.0);
                influences.extend(j.iter().copied().zip(w.iter().map(|&x| x.max(0.0))));
            }
        }
        if negative {
            renormalised += 1;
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
            // §3.7.3.2 allows a deviation of about 2e-3 from quantization; more is a repair.
            if (sum - 1.0).abs() > 2e-3 && !negative {
                renormalised += 1;
            }
            wv.iter_mut().for_each(|w| *w /= sum);
        }
        mesh.joints.push(jv);
        mesh.weights.push(wv);
    }
    Ok(renormalised)
}
