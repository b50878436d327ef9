//! glTF nodes, scenes, skins, cameras and KHR_lights_punctual lights (glTF 2.0 §3.5, §3.7.3,
//! §3.10) to pelage-core's hierarchy types.

use glam::{Mat4, Quat, Vec3};
use gltf::accessor::Dimensions;
use pelage_core::scene::{Hierarchy, Light, LightKind, Node, Projection, Scene, SceneCamera};
use pelage_core::skeleton::Skin;
use pelage_core::transform::{LocalTransform, Transform};

use super::accessor::read_f32;
use super::{Context, Problem};

pub(super) struct Converted {
    pub hierarchy: Hierarchy,
    pub scenes: Vec<Scene>,
    pub skins: Vec<Skin>,
    pub cameras: Vec<SceneCamera>,
    pub lights: Vec<Light>,
}

pub(super) fn convert(cx: &Context, warnings: &mut Vec<String>) -> Result<Converted, Problem> {
    let mut nodes = Vec::with_capacity(cx.doc.nodes().len());
    for n in cx.doc.nodes() {
        let invalid = |reason: &str| Problem::Invalid {
            place: format!("node {}", n.index()),
            reason: reason.into(),
        };
        let transform = match n.transform() {
            gltf::scene::Transform::Matrix { matrix } => {
                let m = Mat4::from_cols_array_2d(&matrix);
                if !m.is_finite() {
                    return Err(invalid("matrix is not finite"));
                }
                LocalTransform::Matrix(m)
            }
            gltf::scene::Transform::Decomposed {
                translation,
                rotation,
                scale,
            } => {
                let t = Transform {
                    translation: Vec3::from(translation),
                    rotation: Quat::from_array(rotation),
                    scale: Vec3::from(scale),
                };
                if !(t.translation.is_finite() && t.rotation.is_finite() && t.scale.is_finite()) {
                    return Err(invalid("translation, rotation or scale is not finite"));
                }
                LocalTransform::Trs(t)
            }
        };
        if n.skin().is_some() && n.mesh().is_none() {
            warnings.push(format!(
                "node {} has a skin but no mesh; the skin is unused there",
                n.index()
            ));
        }
        nodes.push(Node {
            name: n.name().map(str::to_owned),
            transform,
            children: n.children().map(|c| c.index()).collect(),
            mesh: n.mesh().map(|m| m.index()),
            skin: n.skin().map(|s| s.index()),
            camera: n.camera().map(|c| c.index()),
            light: n.light().map(|l| l.index()),
        });
    }
    let hierarchy = Hierarchy::new(nodes).map_err(|e| Problem::Invalid {
        place: "node hierarchy".into(),
        reason: e.to_string(),
    })?;
    let scenes = cx
        .doc
        .scenes()
        .map(|s| Scene {
            name: s.name().map(str::to_owned),
            roots: s.nodes().map(|n| n.index()).collect(),
        })
        .collect();
    let mut skins = Vec::new();
    for s in cx.doc.skins() {
        let joints: Vec<usize> = s.joints().map(|j| j.index()).collect();
        let inverse_bind = match s.inverse_bind_matrices() {
            None => vec![Mat4::IDENTITY; joints.len()],
            Some(a) => {
                let m = read_f32::<16>(&a, cx.buffers, &[Dimensions::Mat4], 0.0).map_err(
                    Context::accessor_err(format!("skin {} inverseBindMatrices", s.index())),
                )?;
                if m.len() < joints.len() {
                    return Err(Problem::Invalid {
                        place: format!("skin {}", s.index()),
                        reason: format!(
                            "{} joints but only {} inverse bind matrices",
                            joints.len(),
                            m.len()
                        ),
                    });
                }
                if m.len() > joints.len() {
                    warnings.push(format!(
                        "skin {}: {} inverse bind matrices for {} joints",
                        s.index(),
                        m.len(),
                        joints.len()
                    ));
                }
                m.iter()
                    .take(joints.len())
                    .map(Mat4::from_cols_array)
                    .collect()
            }
        };
        skins.push(Skin {
            name: s.name().map(str::to_owned),
            joints,
            inverse_bind,
            skeleton: s.skeleton().map(|n| n.index()),
        });
    }
    let cameras = cx
        .doc
        .cameras()
        .map(|c| SceneCamera {
            name: c.name().map(str::to_owned),
            projection: match c.projection() {
                gltf::camera::Projection::Perspective(p) => Projection::Perspective {
                    yfov: p.yfov(),
                    aspect_ratio: p.aspect_ratio(),
                    znear: p.znear(),
                    zfar: p.zfar(),
                },
                gltf::camera::Projection::Orthographic(o) => Projection::Orthographic {
                    xmag: o.xmag(),
                    ymag: o.ymag(),
                    znear: o.znear(),
                    zfar: o.zfar(),
                },
            },
        })
        .collect();
    let lights = cx
        .doc
        .lights()
        .into_iter()
        .flatten()
        .map(|l| Light {
            name: l.name().map(str::to_owned),
            kind: match l.kind() {
                gltf::khr_lights_punctual::Kind::Directional => LightKind::Directional,
                gltf::khr_lights_punctual::Kind::Point => LightKind::Point,
                gltf::khr_lights_punctual::Kind::Spot {
                    inner_cone_angle,
                    outer_cone_angle,
                } => LightKind::Spot {
                    inner_cone_angle,
                    outer_cone_angle,
                },
            },
            color: Vec3::from(l.color()),
            intensity: l.intensity(),
            range: l.range(),
        })
        .collect();
    Ok(Converted {
        hierarchy,
        scenes,
        skins,
        cameras,
        lights,
    })
}
